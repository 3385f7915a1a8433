/* A plain main() for the fuzz targets, for builds without libFuzzer (gcc):
 * runs LLVMFuzzerTestOneInput once on each file named on the command line
 * and on every regular file in each directory named (in name order, not
 * descending further), as libFuzzer replays a corpus. A finding aborts the
 * process, as it would under libFuzzer. Exits 0 when every input ran, 1
 * when an argument cannot be read, 2 when no argument is given.
 *
 * Each input is copied into a buffer of exactly its size, so that a
 * sanitizer build sees a read past its end. */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int run_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    uint8_t *buf = NULL;
    size_t size = 0, cap = 0;
    if (!f) {
        fprintf(stderr, "replay: cannot open %s\n", path);
        return 0;
    }
    for (;;) {
        size_t got;
        if (size == cap) {
            size_t nc = cap ? cap * 2 : 65536;
            uint8_t *nb = (uint8_t *)realloc(buf, nc);
            if (!nb) {
                fprintf(stderr, "replay: out of memory reading %s\n", path);
                free(buf);
                fclose(f);
                return 0;
            }
            buf = nb;
            cap = nc;
        }
        got = fread(buf + size, 1, cap - size, f);
        size += got;
        if (got == 0) break;
    }
    if (ferror(f)) {
        fprintf(stderr, "replay: read error in %s\n", path);
        free(buf);
        fclose(f);
        return 0;
    }
    fclose(f);
    {
        /* exactly `size` bytes (malloc(0) may return NULL: keep one) */
        uint8_t *exact = (uint8_t *)malloc(size ? size : 1);
        if (!exact) {
            free(buf);
            return 0;
        }
        if (size) memcpy(exact, buf, size);
        free(buf);
        LLVMFuzzerTestOneInput(exact, size);
        free(exact);
    }
    return 1;
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Runs the regular files of a directory; returns how many, or -1. */
static long run_dir(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    char **names = NULL;
    size_t n = 0, cap = 0;
    long done = 0;
    if (!d) {
        fprintf(stderr, "replay: cannot open directory %s\n", dir);
        return -1;
    }
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue; /* ".", "..", and hidden files */
        if (n == cap) {
            size_t nc = cap ? cap * 2 : 64;
            char **nn = (char **)realloc(names, nc * sizeof *nn);
            if (!nn) break;
            names = nn;
            cap = nc;
        }
        names[n] = (char *)malloc(strlen(dir) + strlen(e->d_name) + 2);
        if (!names[n]) break;
        sprintf(names[n], "%s/%s", dir, e->d_name);
        ++n;
    }
    closedir(d);
    if (n) qsort(names, n, sizeof *names, by_name);
    for (size_t i = 0; i < n; ++i) {
        struct stat st;
        if (stat(names[i], &st) == 0 && S_ISREG(st.st_mode)) {
            if (!run_file(names[i])) done = -1;
            else if (done >= 0) ++done;
        }
        free(names[i]);
    }
    free(names);
    return done;
}

int main(int argc, char **argv)
{
    long total = 0;
    int bad = 0;
    if (argc < 2) {
        fprintf(stderr, "usage: %s FILE_OR_DIRECTORY...\n", argv[0]);
        return 2;
    }
    for (int i = 1; i < argc; ++i) {
        struct stat st;
        if (argv[i][0] == '-') continue; /* libFuzzer flags: not for a replay */
        if (stat(argv[i], &st) != 0) {
            fprintf(stderr, "replay: no such file or directory: %s\n", argv[i]);
            bad = 1;
        } else if (S_ISDIR(st.st_mode)) {
            long k = run_dir(argv[i]);
            if (k < 0) bad = 1;
            else total += k;
            printf("%s: %ld inputs\n", argv[i], k < 0 ? 0 : k);
        } else if (run_file(argv[i])) {
            ++total;
        } else {
            bad = 1;
        }
    }
    printf("replayed %ld inputs\n", total);
    return bad;
}
