/* Renderer benchmark. Two uses:
 *
 *   bench_render [triangles] [size] [supersample]
 *     a procedurally tessellated torus of about 1M triangles rendered at
 *     1024x1024, median of 5 runs, plus the PNG encoding of the result;
 *   bench_render --mesh MESH [WxH] [runs]
 *     the picture `meshdecomp MESH --render OUT.png` draws (decomposed,
 *     labels recoloured, supersample 3, outlines; 1024x768 by default):
 *     medians of the processor time of `runs` (default 11) renders and PNG
 *     encodes (level 6), after one untimed warm-up of each. */
#include "bench_picture.h"

#include <meshdecomp/meshdecomp_experimental.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int count_sink(void *user, const void *data, size_t size)
{
    (void)data;
    *(size_t *)user += size;
    return 0;
}

static int bench_mesh_picture(int argc, char **argv)
{
    uint32_t w = 1024, h = 768;
    int runs = argc > 4 ? atoi(argv[4]) : 11;
    bench_picture bp;
    char label[256];
    double *rt, *pt;
    size_t bytes = 0;
    mdc_image img;
    mdc_diag d;
    if (argc < 3) return 2;
    if (argc > 3 && sscanf(argv[3], "%ux%u", &w, &h) != 2) return 2;
    if (runs < 1) runs = 1;
    if (!bench_picture_load(&bp, argv[2], w, h, label, sizeof label)) {
        fprintf(stderr, "bench_render: cannot load %s\n", argv[2]);
        return 1;
    }
    rt = (double *)malloc((size_t)runs * sizeof *rt);
    pt = (double *)malloc((size_t)runs * sizeof *pt);
    if (!rt || !pt) return 1;
    for (int r = -1; r < runs; ++r) {
        double t0 = bench_cpu_now();
        if (bench_picture_render(&bp, &img, &d) != MDC_OK) {
            fprintf(stderr, "render: %s\n", d.message);
            return 1;
        }
        if (r >= 0) rt[r] = bench_cpu_now() - t0;
        bytes = 0;
        t0 = bench_cpu_now();
        if (mdc_png_write(img.pixels, img.width, img.height, img.stride, 4, NULL, count_sink,
                          &bytes, &d) != MDC_OK)
            return 1;
        if (r >= 0) pt[r] = bench_cpu_now() - t0;
        mdc_image_free(&img);
    }
    printf("%s at %ux%u (decompose %.3f s): render median %.4f s, png median %.4f s (%zu bytes), "
           "%d runs\n",
           label, (unsigned)w, (unsigned)h, bp.decompose_seconds, bench_median(rt, runs),
           bench_median(pt, runs), bytes, runs);
    free(rt);
    free(pt);
    bench_picture_free(&bp);
    return 0;
}

int main(int argc, char **argv)
{
    size_t want;
    if (argc > 1 && strcmp(argv[1], "--mesh") == 0) return bench_mesh_picture(argc, argv);
    want = argc > 1 ? (size_t)strtoul(argv[1], NULL, 10) : 1000000;
    uint32_t size = argc > 2 ? (uint32_t)strtoul(argv[2], NULL, 10) : 1024;
    uint32_t ss = argc > 3 ? (uint32_t)strtoul(argv[3], NULL, 10) : 1;
    /* a torus grid of nu x nv quads, nu = 2 nv, gives 2 nu nv triangles */
    size_t nv_ring = (size_t)sqrt((double)want / 4.0), nu = 2 * nv_ring, nvert, ntri;
    double *pos;
    uint32_t *tri;
    double times[5], ptimes[5];
    mdc_render_params p;
    mdc_image img;
    mdc_diag diag;
    size_t png_bytes = 0, stored_bytes = 0;
    if (nv_ring < 3) nv_ring = 3, nu = 6;
    nvert = nu * nv_ring;
    ntri = 2 * nvert;
    pos = (double *)malloc(nvert * 3 * sizeof *pos);
    tri = (uint32_t *)malloc(ntri * 3 * sizeof *tri);
    if (!pos || !tri) return 1;
    for (size_t i = 0; i < nu; ++i)
        for (size_t j = 0; j < nv_ring; ++j) {
            double u = 6.283185307179586 * (double)i / (double)nu;
            double v = 6.283185307179586 * (double)j / (double)nv_ring;
            double *q = pos + 3 * (i * nv_ring + j);
            q[0] = (1.0 + 0.4 * cos(v)) * cos(u);
            q[1] = 0.4 * sin(v);
            q[2] = (1.0 + 0.4 * cos(v)) * sin(u);
        }
    for (size_t i = 0; i < nu; ++i)
        for (size_t j = 0; j < nv_ring; ++j) {
            uint32_t a = (uint32_t)(i * nv_ring + j), b = (uint32_t)(((i + 1) % nu) * nv_ring + j),
                     c = (uint32_t)(((i + 1) % nu) * nv_ring + (j + 1) % nv_ring),
                     d = (uint32_t)(i * nv_ring + (j + 1) % nv_ring);
            uint32_t *t = tri + 6 * (i * nv_ring + j);
            t[0] = a, t[1] = b, t[2] = c, t[3] = a, t[4] = c, t[5] = d;
        }
    MDC_RENDER_PARAMS_INIT(&p);
    p.width = p.height = size;
    p.supersample = ss;
    for (int r = 0; r < 5; ++r) {
        double t0 = now();
        if (mdc_render(pos, nvert, tri, ntri, &p, &img, &diag) != MDC_OK) {
            fprintf(stderr, "render: %s\n", diag.message);
            return 1;
        }
        times[r] = now() - t0;
        t0 = now();
        png_bytes = 0;
        if (mdc_png_write(img.pixels, img.width, img.height, img.stride, 4, NULL, count_sink,
                          &png_bytes, &diag) != MDC_OK)
            return 1;
        ptimes[r] = now() - t0;
        if (r == 0) {
            mdc_png_params pp;
            MDC_PNG_PARAMS_INIT(&pp);
            pp.level = 0;
            if (mdc_png_write(img.pixels, img.width, img.height, img.stride, 4, &pp, count_sink,
                              &stored_bytes, &diag) != MDC_OK)
                return 1;
        }
        mdc_image_free(&img);
    }
    qsort(times, 5, sizeof *times, cmp_double);
    qsort(ptimes, 5, sizeof *ptimes, cmp_double);
    printf("render %zu triangles at %ux%u, supersample %u: median %.3f s (min %.3f, max %.3f)\n",
           ntri, (unsigned)size, (unsigned)size, (unsigned)ss, times[2], times[0], times[4]);
    printf("png encode (level 6): median %.3f s, %zu bytes; stored: %zu bytes\n", ptimes[2],
           png_bytes, stored_bytes);
    free(pos);
    free(tri);
    return 0;
}
