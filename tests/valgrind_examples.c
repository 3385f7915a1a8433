/* Runs every example program under valgrind memcheck on a data mesh and
 * requires 0 errors and 0 bytes in use at exit (issue 7, section 4).
 *
 *   valgrind_examples VALGRIND WORKDIR DATA_MESH MESHINFO MESHDECOMP MKSHAPE SEGCOMPARE
 *
 * Exits 77 (ctest's SKIP_RETURN_CODE) when VALGRIND is not a program, 0
 * when every run is clean, 1 otherwise, printing the offending log. A
 * program, not a script, so that the skip code needs no shell. */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static const char *g_valgrind, *g_work;

static int clean_log(const char *log)
{
    FILE *f = fopen(log, "r");
    char line[1024];
    int errors_ok = 0, heap_ok = 0;
    if (!f) return 0;
    while (fgets(line, sizeof line, f)) {
        if (strstr(line, "ERROR SUMMARY: 0 errors")) errors_ok = 1;
        if (strstr(line, "in use at exit: 0 bytes in 0 blocks") || strstr(line, "All heap blocks were freed"))
            heap_ok = 1;
    }
    fclose(f);
    return errors_ok && heap_ok;
}

static void print_file(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[1024];
    if (!f) return;
    while (fgets(line, sizeof line, f)) fputs(line, stdout);
    fclose(f);
}

/* Runs `args` (a program and its arguments, NULL-terminated) under
 * valgrind; `name` names the log. Returns 1 when the program exited 0 and
 * valgrind found nothing. */
static int run(const char *name, const char *const *args)
{
    char cmd[8192], log[1024], out[1024];
    size_t n;
    int rc;
    snprintf(log, sizeof log, "%s/%s.valgrind.log", g_work, name);
    snprintf(out, sizeof out, "%s/%s.out", g_work, name);
    n = (size_t)snprintf(cmd, sizeof cmd,
                         "'%s' --tool=memcheck --leak-check=full --show-leak-kinds=all "
                         "--errors-for-leak-kinds=all --error-exitcode=99 --log-file='%s'",
                         g_valgrind, log);
    for (const char *const *a = args; *a && n < sizeof cmd; ++a) n += (size_t)snprintf(cmd + n, sizeof cmd - n, " '%s'", *a);
    if (n >= sizeof cmd - 64) {
        printf("%s: command too long\n", name);
        return 0;
    }
    snprintf(cmd + n, sizeof cmd - n, " >'%s' 2>&1", out);
    rc = system(cmd);
    rc = rc == -1 ? -1 : WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
    if (rc == 0 && clean_log(log)) {
        printf("ok   %s\n", name);
        return 1;
    }
    printf("FAIL %s: exit %d\n---- output\n", name, rc);
    print_file(out);
    printf("---- %s\n", log);
    print_file(log);
    return 0;
}

int main(int argc, char **argv)
{
    char png[1024], ply[1024], seg[1024], json[1024], skel[1024], cap[1024], capseg[1024], decseg[1024];
    const char *mesh, *meshinfo, *meshdecomp, *mkshape, *segcompare;
    int ok = 1;
    if (argc != 8) {
        fprintf(stderr, "usage: %s VALGRIND WORKDIR DATA_MESH MESHINFO MESHDECOMP MKSHAPE SEGCOMPARE\n", argv[0]);
        return 2;
    }
    g_valgrind = argv[1];
    g_work = argv[2];
    mesh = argv[3];
    meshinfo = argv[4];
    meshdecomp = argv[5];
    mkshape = argv[6];
    segcompare = argv[7];
    if (access(g_valgrind, X_OK) != 0) {
        printf("skip: valgrind is not installed (%s)\n", g_valgrind);
        return 77;
    }
    if (access(mesh, R_OK) != 0) {
        printf("skip: %s is missing\n", mesh);
        return 77;
    }
    mkdir(g_work, 0777);
    snprintf(png, sizeof png, "%s/picture.png", g_work);
    snprintf(ply, sizeof ply, "%s/decomposed.ply", g_work);
    snprintf(seg, sizeof seg, "%s/decomposed.seg", g_work);
    snprintf(json, sizeof json, "%s/decomposed.json", g_work);
    snprintf(skel, sizeof skel, "%s/skeleton.obj", g_work);
    snprintf(cap, sizeof cap, "%s/capsule.obj", g_work);
    snprintf(capseg, sizeof capseg, "%s/capsule.seg", g_work);
    snprintf(decseg, sizeof decseg, "%s/capsule_decomposed.seg", g_work);
    {
        const char *a[] = {meshinfo, "--json", mesh, NULL};
        ok &= run("meshinfo_json", a);
    }
    {
        const char *a[] = {meshinfo, "--render", png, "--size", "96x72", mesh, NULL};
        ok &= run("meshinfo_render", a);
    }
    {
        const char *a[] = {meshdecomp, "--quiet", "-o", ply, "--seg", seg, "--json", json, "--skeleton", skel,
                           "--render", png, "--size", "96x72", mesh, NULL};
        ok &= run("meshdecomp", a);
    }
    {
        const char *a[] = {mkshape, "capsule", "--faces", "300", "-o", cap, "--seg", capseg, NULL};
        ok &= run("mkshape", a);
    }
    {
        const char *a[] = {meshdecomp, "--quiet", "--seg", decseg, cap, NULL};
        ok &= run("meshdecomp_capsule", a);
    }
    {
        const char *a[] = {segcompare, "--json", cap, decseg, capseg, capseg, NULL}; /* two references */
        ok &= run("segcompare", a);
    }
    printf("%s\n", ok ? "every program clean" : "valgrind found problems");
    return ok ? 0 : 1;
}
