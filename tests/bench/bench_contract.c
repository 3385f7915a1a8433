/* Contraction speed and memory (issue 4): length-ordered edge contraction
 * with ATLs on one synthetic shape at 10k, 100k and 1M faces, on the
 * 52k-face armadillo and on the 871k-face Stanford dragon.
 *
 *   bench_contract [RUNS] [INPUT...]
 *
 * INPUT is a mesh file, raw:FILE (read with cleanup off) or
 * shape:NAME:FACES; the default list is
 * shape:animal:10000, shape:animal:100000, shape:animal:1000000,
 * ../shared/data/meshes/armadillo.obj and /tmp/dragon.obj (make it with
 * gzip -dc ../shared/data/meshes/dragon_vrip.obj.gz > /tmp/dragon.obj);
 * missing inputs are skipped. Each run calls the stage itself
 * (mdc__contract) on the mesh in the normalized frame. The timed runs use
 * the default allocator, as a caller who passes none gets it: the median
 * time gives faces/s, and the first run, whose memory is fresh from the
 * kernel rather than reused from the runs before, is shown as well. One
 * more run with a counting allocator gives the stage's peak working
 * memory, in bytes/face. */
#include "bench_common.h"
#include "bench_stage.h"

#include "contract.h"

#define MAX_RUNS 32

int main(int argc, char **argv)
{
    static const char *defaults[] = {"shape:animal:10000", "shape:animal:100000", "shape:animal:1000000",
                                     MDC_BENCH_SHARED "/data/meshes/armadillo.obj", "/tmp/dragon.obj"};
    int runs = argc > 1 ? atoi(argv[1]) : 5;
    const char *const *inputs = argc > 2 ? (const char *const *)argv + 2 : defaults;
    int ninputs = argc > 2 ? argc - 2 : (int)(sizeof defaults / sizeof defaults[0]);
    double prev_rate = 0.0;
    if (runs < 1 || runs > MAX_RUNS) runs = 5;
    printf("contraction with ATLs, median of %d runs\n", runs);
    printf("%-22s %10s %10s %10s %12s %12s %10s\n", "mesh", "faces", "ms", "first ms", "faces/s", "bytes/face",
           "skel edges");
    for (int i = 0; i < ninputs; ++i) {
        char label[256];
        mdc_mesh *m = bench_mesh(inputs[i], label, sizeof label);
        double t[MAX_RUNS], med, first, *q;
        size_t nf, peak = 0, edges = 0;
        mdc__alloc al;
        if (!m) {
            printf("%-22s (missing, skipped)\n", inputs[i]);
            continue;
        }
        nf = mdc_mesh_triangle_count(m);
        if (!(q = bench_stage_positions(m))) {
            printf("%-22s out of memory\n", label);
            return 1;
        }
        for (int r = 0; r <= runs; ++r) {
            bench_counter c;
            mdc_allocator a = bench_allocator(&c);
            mdc__skel sk;
            double t0;
            /* runs 0 .. runs-1 are timed; the last one counts memory */
            mdc__alloc_init(&al, r < runs ? NULL : &a);
            t0 = bench_now();
            if (mdc__contract(&al, m, q, NULL, &sk, NULL) != MDC_OK) {
                printf("%-22s contraction failed\n", label);
                return 1;
            }
            if (r < runs) t[r] = bench_now() - t0;
            else peak = c.peak;
            edges = sk.ne;
            mdc__skel_free(&al, &sk);
        }
        first = t[0];
        med = bench_median(t, runs);
        printf("%-22s %10zu %10.1f %10.1f %12.0f %12.1f %10zu\n", label, nf, 1e3 * med, 1e3 * first,
               (double)nf / med, (double)peak / (double)nf, edges);
        if (prev_rate > 0.0) printf("%-22s faces/s relative to the previous line: %.2f\n", "", ((double)nf / med) / prev_rate);
        prev_rate = (double)nf / med;
        free(q);
        mdc_mesh_free(m);
    }
    return 0;
}
