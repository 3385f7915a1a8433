/* Contraction against meshoptimizer's simplifier, side by side (issue 4's
 * goal: contraction with ATLs at least 1.3x faster than meshopt_simplify,
 * quadric edge collapse run to the end, on the same meshes).
 *
 *   bench_meshopt [PAIRS] [INPUT...]
 *
 * INPUT is as in bench_contract (a mesh file, raw:FILE or
 * shape:NAME:FACES); the default list is ../shared/data/meshes/
 * armadillo.obj and /tmp/dragon.obj. Both run on the same mesh: the one
 * this library loaded (welded and cleaned), its triangles as 32-bit
 * indices and its positions as floats for meshoptimizer, and the
 * normalized frame for the contraction, which is what the pipeline gives
 * the stage. meshopt_simplify gets target 0 indices, an error bound of
 * FLT_MAX and no options, so it collapses as far as its topology checks
 * let it; the program prints how many triangles it left.
 *
 * The two run in pairs in one process, their order alternating, after one
 * warm-up pair, so that both see the same machine phase: a shared machine
 * can swing the time of either by 2x between sittings, but much less the
 * ratio of two runs a few milliseconds apart. It prints each median, the
 * faces/s of each, and the median of the pairs' ratios
 * (meshoptimizer's time / the contraction's) with its quartiles.
 *
 * Needs meshoptimizer (Debian: libmeshoptimizer-dev); CMake builds this
 * program only when it finds the library. Never run by ctest. */
#include <float.h>
#include <meshoptimizer.h>

#include "bench_common.h"
#include "bench_stage.h"
#include "contract.h"

#define MAX_PAIRS 200

int main(int argc, char **argv)
{
    static const char *defaults[] = {MDC_BENCH_SHARED "/data/meshes/armadillo.obj", "/tmp/dragon.obj"};
    int pairs = argc > 1 ? atoi(argv[1]) : 10;
    const char *const *inputs = argc > 2 ? (const char *const *)argv + 2 : defaults;
    int ninputs = argc > 2 ? argc - 2 : (int)(sizeof defaults / sizeof defaults[0]);
    if (pairs < 1 || pairs > MAX_PAIRS) pairs = 10;
    printf("contraction with ATLs against meshopt_simplify (meshoptimizer %d.%d) to the end, %d pairs\n",
           MESHOPTIMIZER_VERSION / 1000, MESHOPTIMIZER_VERSION % 1000 / 10, pairs);
    printf("%-22s %9s %9s %9s %11s %11s %9s %15s %9s\n", "mesh", "faces", "mdc ms", "mopt ms", "mdc f/s",
           "mopt f/s", "ratio", "(q1, q3)", "mopt left");
    for (int i = 0; i < ninputs; ++i) {
        char label[256];
        mdc_mesh *m = bench_mesh(inputs[i], label, sizeof label);
        double tm[MAX_PAIRS], to[MAX_PAIRS], r[MAX_PAIRS], *q;
        size_t nf, nv, left = 0;
        unsigned int *idx, *dst;
        float *fpos;
        mdc__alloc al;
        if (!m) {
            printf("%-22s (missing, skipped)\n", inputs[i]);
            continue;
        }
        nf = mdc_mesh_triangle_count(m);
        nv = mdc_mesh_vertex_count(m);
        q = bench_stage_positions(m);
        fpos = (float *)malloc((nv ? nv : 1) * 3 * sizeof(float));
        idx = (unsigned int *)malloc((nf ? nf : 1) * 3 * sizeof(unsigned int));
        dst = (unsigned int *)malloc((nf ? nf : 1) * 3 * sizeof(unsigned int));
        if (!q || !fpos || !idx || !dst) {
            printf("%-22s out of memory\n", label);
            return 1;
        }
        for (size_t v = 0; v < 3 * nv; ++v) fpos[v] = (float)mdc_mesh_positions(m)[v];
        for (size_t t = 0; t < 3 * nf; ++t) idx[t] = mdc_mesh_triangles(m)[t];
        mdc__alloc_init(&al, NULL);
        for (int p = -1; p < pairs; ++p) {
            double t[2];
            for (int j = 0; j < 2; ++j) {
                const int mopt = j ^ (p & 1); /* the contraction first in even pairs */
                double t0 = bench_now();
                if (mopt) {
                    left = meshopt_simplify(dst, idx, 3 * nf, fpos, nv, 3 * sizeof(float), 0, FLT_MAX, 0, NULL) / 3;
                } else {
                    mdc__skel sk;
                    if (mdc__contract(&al, m, q, NULL, &sk, NULL) != MDC_OK) {
                        printf("%-22s contraction failed\n", label);
                        return 1;
                    }
                    mdc__skel_free(&al, &sk);
                }
                t[mopt] = bench_now() - t0;
            }
            if (p >= 0) {
                tm[p] = t[0];
                to[p] = t[1];
                r[p] = t[1] / t[0];
            }
        }
        {
            const double mm = bench_median(tm, pairs), mo = bench_median(to, pairs), mr = bench_median(r, pairs);
            char qs[40];
            /* bench_median sorted r: its quartiles can be read off */
            snprintf(qs, sizeof qs, "(%.3f, %.3f)", r[pairs / 4], r[3 * pairs / 4]);
            printf("%-22s %9zu %9.1f %9.1f %11.0f %11.0f %9.3f %15s %9zu\n", label, nf, 1e3 * mm, 1e3 * mo,
                   (double)nf / mm, (double)nf / mo, mr, qs, left);
        }
        free(q);
        free(fpos);
        free(idx);
        free(dst);
        mdc_mesh_free(m);
    }
    return 0;
}
