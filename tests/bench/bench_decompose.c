/* mdc_decompose speed and memory (issue 6): the whole pipeline with default
 * parameters on one synthetic shape at 10k, 100k and 1M faces and on the
 * Stanford dragon.
 *
 *   bench_decompose [RUNS] [INPUT...]
 *
 * INPUT is a mesh file, raw:FILE (cleanup off) or shape:NAME:FACES
 * (default shape:animal at 10k,
 * 100k and 1M faces and /tmp/dragon.obj, see bench_contract). The timed runs
 * use the default allocator; "first" is the first of them, whose memory is
 * fresh from the kernel. Memory, from one more run with a counting
 * allocator, is the peak of what mdc_decompose itself allocates (the mesh,
 * made before, is not counted), in bytes per face. */
#include "bench_common.h"

#define MAX_RUNS 32

int main(int argc, char **argv)
{
    static const char *defaults[] = {"shape:animal:10000", "shape:animal:100000", "shape:animal:1000000",
                                     "/tmp/dragon.obj"};
    int runs = argc > 1 ? atoi(argv[1]) : 5;
    const char *const *inputs = argc > 2 ? (const char *const *)argv + 2 : defaults;
    int ninputs = argc > 2 ? argc - 2 : (int)(sizeof defaults / sizeof defaults[0]);
    if (runs < 1 || runs > MAX_RUNS) runs = 5;
    printf("mdc_decompose with default parameters, median of %d runs\n", runs);
    printf("%-22s %9s %8s %8s %8s %8s %8s %8s %8s %10s %6s\n", "mesh", "faces", "total s", "first s",
           "contract", "tree", "branches", "sweep", "comps", "bytes/face", "parts");
    for (int i = 0; i < ninputs; ++i) {
        char label[256];
        mdc_mesh *m = bench_mesh(inputs[i], label, sizeof label);
        double tot[MAX_RUNS], st[MDC_STAGE_COUNT + 1][MAX_RUNS], first;
        size_t nf, peak = 0, parts = 0;
        if (!m) {
            printf("%-22s (missing, skipped)\n", inputs[i]);
            continue;
        }
        nf = mdc_mesh_triangle_count(m);
        for (int r = 0; r <= runs; ++r) {
            bench_counter c;
            mdc_allocator a = bench_allocator(&c);
            mdc_decomp_params p;
            mdc_decomp *d = NULL;
            double t0;
            MDC_DECOMP_PARAMS_INIT(&p);
            /* runs 0 .. runs-1 are timed; the last one counts memory */
            if (r == runs) p.allocator = &a;
            t0 = bench_now();
            if (mdc_decompose(m, &p, &d, NULL) != MDC_OK) {
                printf("%-22s decomposition failed\n", label);
                return 1;
            }
            if (r < runs) {
                tot[r] = bench_now() - t0;
                for (int s = 1; s <= MDC_STAGE_COUNT; ++s) st[s][r] = mdc_decomp_stage_seconds(d, (mdc_stage)s);
            } else {
                peak = c.peak;
            }
            parts = mdc_decomp_component_count(d);
            mdc_decomp_free(d);
        }
        first = tot[0];
        printf("%-22s %9zu %8.3f %8.3f", label, nf, bench_median(tot, runs), first);
        for (int s = 1; s <= MDC_STAGE_COUNT; ++s) printf(" %8.3f", bench_median(st[s], runs));
        printf(" %10.1f %6zu\n", (double)peak / (double)nf, parts);
        mdc_mesh_free(m);
    }
    return 0;
}
