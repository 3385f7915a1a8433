/* OBJ load throughput and memory.
 *
 *   bench_load [FILE] [RUNS]     (default /tmp/dragon.obj, 5 runs)
 *
 * The file is read once first so that it sits in the page cache. Each run
 * then loads it through mdc_mesh_read_file with the default allocator, as
 * a caller who passes none gets it; the medians are printed in MB/s and
 * faces/s, with the reader (file to arrays) and the mesh build (welding,
 * cleanup, adjacency) also timed on their own, and a plain fgets + strtof
 * loop as a reference point. One more run of each, with a counting
 * allocator, gives peak memory, compared with what the result holds: the
 * mesh's arrays for the whole load, the positions and triangles for the
 * reader alone.
 *
 * Prepare the dragon with
 *   gzip -dc ../shared/data/meshes/dragon_vrip.obj.gz > /tmp/dragon.obj */
#include "bench_common.h"
#include "io.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define MAX_RUNS 64

/* ---- helpers ----------------------------------------------------------------- */

/* The median of n values, leaving them in run order for print_runs. */
static double median(const double *v, int n)
{
    double s[MAX_RUNS];
    memcpy(s, v, (size_t)n * sizeof *s);
    return bench_median(s, n);
}

static double cpu_now(void) { return (double)clock() / CLOCKS_PER_SEC; }

static void print_runs(const char *what, const double *v, int n)
{
    printf("    %-28s", what);
    for (int i = 0; i < n; ++i) printf(" %7.1f", v[i] * 1e3);
    printf("  ms\n");
}

/* The reference the issue quotes: fgets, strtof, growing arrays. */
static int baseline(const char *path, size_t *faces)
{
    FILE *f = fopen(path, "r");
    char line[4096];
    float *v = NULL;
    unsigned *t = NULL;
    size_t nv = 0, nf = 0, cv = 0, cf = 0;
    if (!f) return 0;
    while (fgets(line, sizeof line, f)) {
        char *p = line, *e;
        if (line[0] == 'v' && line[1] == ' ') {
            if (nv + 3 > cv) {
                cv = cv ? cv * 2 : 4096;
                v = (float *)realloc(v, cv * sizeof *v);
                if (!v) break;
            }
            ++p;
            for (int k = 0; k < 3; ++k) {
                v[nv++] = strtof(p, &e);
                p = e;
            }
        } else if (line[0] == 'f' && line[1] == ' ') {
            if (nf + 3 > cf) {
                cf = cf ? cf * 2 : 4096;
                t = (unsigned *)realloc(t, cf * sizeof *t);
                if (!t) break;
            }
            ++p;
            for (int k = 0; k < 3; ++k) {
                t[nf++] = (unsigned)strtoul(p, &e, 10) - 1;
                p = e;
            }
        }
    }
    fclose(f);
    free(v);
    free(t);
    *faces = nf / 3;
    return 1;
}

/* The cost of touching fresh memory for the first time, which a load pays
 * for every page of its arrays. */
static double first_touch_us_per_page(void)
{
    const size_t n = (size_t)64 << 20;
    double t0, t1;
    volatile unsigned char *p = (volatile unsigned char *)malloc(n);
    if (!p) return 0.0;
    t0 = mdc__now();
    for (size_t i = 0; i < n; i += 4096) p[i] = 1;
    t1 = mdc__now();
    free((void *)p);
    return (t1 - t0) * 1e6 / (double)(n / 4096);
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "/tmp/dragon.obj";
    int runs = argc > 2 ? atoi(argv[2]) : 5;
    double load[MAX_RUNS], load_cpu[MAX_RUNS], rd[MAX_RUNS], bld[MAX_RUNS], base[MAX_RUNS];
    size_t peak_load = 0, mesh_bytes = 0, peak_read = 0, soup_bytes = 0, faces = 0, verts = 0;
    size_t base_faces = 0;
    double mb;
    mdc_mesh_params p;
    FILE *f;
    long size;

    if (runs < 1) runs = 1;
    if (runs > MAX_RUNS) runs = MAX_RUNS;
    f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "bench_load: cannot open %s\n"
                        "  gzip -dc ../shared/data/meshes/dragon_vrip.obj.gz > /tmp/dragon.obj\n", path);
        return 1;
    }
    {
        /* into the page cache */
        static char buf[1 << 16];
        while (fread(buf, 1, sizeof buf, f) == sizeof buf) continue;
    }
    fseek(f, 0, SEEK_END);
    size = ftell(f);
    fclose(f);
    mb = (double)size / 1e6;

    for (int r = 0; r <= runs; ++r) {
        bench_counter c;
        mdc_allocator a = bench_allocator(&c);
        mdc_mesh *m = NULL;
        mdc_diag d;
        double t0, t1, c0, c1;
        mdc_status st;
        MDC_MESH_PARAMS_INIT(&p);
        /* runs 0 .. runs-1 are timed; the last one counts memory */
        if (r == runs) p.allocator = &a;
        c0 = cpu_now();
        t0 = mdc__now();
        st = mdc_mesh_read_file(path, MDC_FORMAT_AUTO, &p, &m, &d);
        t1 = mdc__now();
        c1 = cpu_now();
        if (st != MDC_OK) {
            fprintf(stderr, "bench_load: %s: %s\n", path, d.message);
            return 1;
        }
        if (r < runs) {
            load[r] = t1 - t0;
            load_cpu[r] = c1 - c0;
        } else {
            peak_load = c.peak;
            mesh_bytes = c.bytes; /* what the finished mesh holds */
        }
        faces = mdc_mesh_input_face_count(m);
        verts = mdc_mesh_input_vertex_count(m);
        mdc_mesh_free(m);
    }
    for (int r = 0; r <= runs; ++r) {
        bench_counter c;
        mdc_allocator a = bench_allocator(&c);
        mdc__alloc al;
        mdc__soup s;
        mdc_mesh *m = NULL;
        mdc_diag d;
        double t0, t1, t2;
        MDC_MESH_PARAMS_INIT(&p);
        if (r == runs) p.allocator = &a;
        mdc__mesh_params_resolve(&p, &p, NULL);
        mdc__alloc_init(&al, r == runs ? &a : NULL);
        memset(&s, 0, sizeof s);
        t0 = mdc__now();
        if (mdc__read_file_soup(&al, &p, path, MDC_FORMAT_AUTO, &s, &d) != MDC_OK) return 1;
        mdc__soup_shrink(&al, &s);
        t1 = mdc__now();
        if (r == runs) peak_read = c.peak;
        soup_bytes = s.nv * 3 * sizeof(double) + s.nf * 3 * sizeof(uint32_t);
        if (mdc__mesh_build(&al, &p, s.pos, s.nv, s.tri, s.nf, s.format, &m, &d) != MDC_OK) return 1;
        t2 = mdc__now();
        if (r < runs) {
            rd[r] = t1 - t0;
            bld[r] = t2 - t1;
        }
        mdc_mesh_free(m);
    }
    for (int r = 0; r < runs; ++r) {
        double t0 = mdc__now();
        if (!baseline(path, &base_faces)) return 1;
        base[r] = mdc__now() - t0;
    }

    printf("bench_load: %s, %.1f MB, %zu vertices, %zu faces, %d runs, medians\n", path, mb, verts,
           faces, runs);
    printf("  load (read + mesh build with cleanup)  %8.1f ms  %7.1f MB/s  %6.2f M faces/s  (cpu %.1f ms)\n",
           median(load, runs) * 1e3, mb / median(load, runs), (double)faces / median(load, runs) / 1e6,
           median(load_cpu, runs) * 1e3);
    printf("  reader alone (file -> arrays)          %8.1f ms  %7.1f MB/s  %6.2f M faces/s\n",
           median(rd, runs) * 1e3, mb / median(rd, runs), (double)faces / median(rd, runs) / 1e6);
    printf("  mesh build alone (mesh.c)              %8.1f ms\n", median(bld, runs) * 1e3);
    printf("  reference: fgets + strtof loop         %8.1f ms  %7.1f MB/s  (%zu faces)\n",
           median(base, runs) * 1e3, mb / median(base, runs), base_faces);
    printf("  peak memory, whole load    %8.1f MB = %.2f x the mesh's arrays (%.1f MB)\n",
           (double)peak_load / 1e6, (double)peak_load / (double)mesh_bytes, (double)mesh_bytes / 1e6);
    printf("  peak memory, reader alone  %8.1f MB = %.2f x positions + triangles (%.1f MB)\n",
           (double)peak_read / 1e6, (double)peak_read / (double)soup_bytes, (double)soup_bytes / 1e6);
    printf("  first touch of fresh memory here: %.2f us per 4 KiB page\n", first_touch_us_per_page());
    printf("  every run:\n");
    print_runs("load", load, runs);
    print_runs("reader", rd, runs);
    print_runs("mesh build", bld, runs);
    print_runs("fgets + strtof", base, runs);
    return 0;
}
