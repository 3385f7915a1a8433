/* Shared pieces of the benchmarks: a counting allocator, a clock, medians,
 * loading meshes from the shared data or generating shapes. Benchmarks are
 * run by hand; they print medians and never fail for being slow. */
#ifndef MDC_BENCH_COMMON_H
#define MDC_BENCH_COMMON_H

#include "meshdecomp/meshdecomp.h"
#include "meshdecomp/meshdecomp_experimental.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct bench_counter {
    size_t bytes, peak;
} bench_counter;

typedef struct bench_block {
    size_t size;
    size_t pad; /* keeps the payload 16-byte aligned */
} bench_block;

static void *bench_malloc(void *user, size_t n)
{
    bench_counter *c = (bench_counter *)user;
    bench_block *b = (bench_block *)malloc(sizeof *b + n);
    if (!b) return NULL;
    b->size = n;
    c->bytes += n;
    if (c->bytes > c->peak) c->peak = c->bytes;
    return b + 1;
}

static void *bench_realloc(void *user, void *p, size_t n)
{
    bench_counter *c = (bench_counter *)user;
    bench_block *b, *nb;
    size_t old;
    if (!p) return bench_malloc(user, n);
    b = (bench_block *)p - 1;
    old = b->size;
    nb = (bench_block *)realloc(b, sizeof *nb + n);
    if (!nb) return NULL;
    nb->size = n;
    c->bytes = c->bytes - old + n;
    if (c->bytes > c->peak) c->peak = c->bytes;
    return nb + 1;
}

static void bench_free(void *user, void *p)
{
    bench_counter *c = (bench_counter *)user;
    bench_block *b;
    if (!p) return;
    b = (bench_block *)p - 1;
    c->bytes -= b->size;
    free(b);
}

static inline mdc_allocator bench_allocator(bench_counter *c)
{
    mdc_allocator a;
    memset(c, 0, sizeof *c);
    a.malloc_fn = bench_malloc;
    a.realloc_fn = bench_realloc;
    a.free_fn = bench_free;
    a.user = c;
    return a;
}

static inline double bench_now(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int bench_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

/* Median of n values (sorts them). */
static inline double bench_median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, bench_cmp);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* A mesh from "shape:NAME:FACES" or from a file path; NULL when missing. */
static inline mdc_mesh *bench_mesh(const char *what, char *label, size_t label_size)
{
    mdc_mesh *m = NULL;
    mdc_diag d;
    if (strncmp(what, "shape:", 6) == 0) {
        char name[64];
        unsigned long long faces = 10000;
        const char *colon = strchr(what + 6, ':');
        mdc_shape_params sp;
        mdc_shape *sh = NULL;
        size_t len = colon ? (size_t)(colon - (what + 6)) : strlen(what + 6);
        if (len >= sizeof name) return NULL;
        memcpy(name, what + 6, len);
        name[len] = 0;
        if (colon) faces = strtoull(colon + 1, NULL, 10);
        MDC_SHAPE_PARAMS_INIT(&sp);
        sp.target_faces = faces;
        if (mdc_shape_generate(name, &sp, &sh, &d) != MDC_OK) return NULL;
        if (mdc_mesh_create(sh->positions, MDC_FLOAT64, sh->vertex_count, 0, sh->triangles,
                            sh->triangle_count, NULL, &m, &d) != MDC_OK)
            m = NULL;
        mdc_shape_free(sh);
        snprintf(label, label_size, "%s %zu", name, m ? mdc_mesh_triangle_count(m) : (size_t)0);
        return m;
    }
    {
        /* raw:PATH reads the file with cleanup off (the dragon as given:
         * 151 open parts; cleaned, its duplicated seam vertices weld) */
        mdc_mesh_params mp;
        const int raw = strncmp(what, "raw:", 4) == 0;
        const char *path = raw ? what + 4 : what, *base = strrchr(path, '/');
        MDC_MESH_PARAMS_INIT(&mp);
        mp.cleanup = !raw;
        if (mdc_mesh_read_file(path, MDC_FORMAT_AUTO, &mp, &m, &d) != MDC_OK) return NULL;
        snprintf(label, label_size, "%s%s %zu", raw ? "raw " : "", base ? base + 1 : path, mdc_mesh_triangle_count(m));
    }
    return m;
}

#endif /* MDC_BENCH_COMMON_H */
