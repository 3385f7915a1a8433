/* Two builds of src/contract.c side by side, in one process, on one mesh:
 * the contraction stage of A and of B run in pairs whose order alternates,
 * after one warm-up pair, and the program prints each one's median and the
 * median of the pairs' B/A ratios with its quartiles. Both see the same
 * memory state and the same machine phase, which a comparison of separate
 * processes on a shared machine does not give. It also says whether the two
 * skeletons are the same, bit for bit.
 *
 * Built by ab_contract.sh (the two builds are its object files, their
 * entry points renamed mdc__contract_A and mdc__contract_B); never by ctest.
 *
 *   ab_contract MESH PAIRS
 * MESH: a file path, raw:PATH or shape:NAME:FACES (bench_mesh). */
#include "bench_common.h"
#include "bench_stage.h"
#include "contract.h"
#include "internal.h"
#include "mesh.h"

mdc_status mdc__contract_A(const mdc__alloc *al, const mdc_mesh *mesh, const double *q,
                           const mdc__progress *progress, mdc__skel *out, mdc_diag *diag);
mdc_status mdc__contract_B(const mdc__alloc *al, const mdc_mesh *mesh, const double *q,
                           const mdc__progress *progress, mdc__skel *out, mdc_diag *diag);
void mdc__skel_free_A(const mdc__alloc *al, mdc__skel *s);
void mdc__skel_free_B(const mdc__alloc *al, mdc__skel *s);

#define MAXPAIRS 200

static uint64_t mix(uint64_t h, const void *p, size_t n)
{
    const unsigned char *c = (const unsigned char *)p;
    for (size_t i = 0; i < n; ++i) {
        h ^= c[i];
        h *= 1099511628211ULL;
    }
    return h;
}

static uint64_t skel_hash(const mdc__skel *s, size_t nf)
{
    uint64_t h = 1469598103934665603ULL;
    h = mix(h, s->npos, s->nn * 3 * sizeof(double));
    h = mix(h, s->npart, s->nn * sizeof(uint32_t));
    h = mix(h, s->ev, s->ne * 2 * sizeof(uint32_t));
    h = mix(h, s->atl_off, (s->ne + 1) * sizeof(uint32_t));
    h = mix(h, s->atl, s->atl_off[s->ne] * sizeof(uint32_t));
    h = mix(h, s->atl_area, s->ne * sizeof(double));
    h = mix(h, s->tri_edge, nf * sizeof(uint32_t));
    return h;
}

int main(int argc, char **argv)
{
    mdc_mesh *m;
    mdc_diag diag;
    char label[256];
    double *q, ta[MAXPAIRS], tb[MAXPAIRS], r[MAXPAIRS];
    uint64_t ha = 0, hb = 0;
    int n;
    if (argc < 3 || (n = atoi(argv[2])) < 1 || n > MAXPAIRS) {
        fprintf(stderr, "usage: ab_contract MESH PAIRS (PAIRS 1..%d)\n", MAXPAIRS);
        return 2;
    }
    if (!(m = bench_mesh(argv[1], label, sizeof label))) {
        fprintf(stderr, "ab_contract: cannot read or make %s\n", argv[1]);
        return 1;
    }
    if (!(q = bench_stage_positions(m))) return 1;
    for (int i = -1; i < n; ++i) {
        double t[2];
        for (int j = 0; j < 2; ++j) {
            const int use_b = j ^ (i & 1); /* A first in even pairs, B first in odd ones */
            mdc__skel s;
            double t0, t1;
            mdc_status st;
            memset(&s, 0, sizeof s);
            t0 = bench_now();
            st = use_b ? mdc__contract_B(&m->alloc, m, q, NULL, &s, &diag)
                       : mdc__contract_A(&m->alloc, m, q, NULL, &s, &diag);
            t1 = bench_now();
            if (st != MDC_OK) {
                fprintf(stderr, "ab_contract: %s\n", diag.message);
                return 1;
            }
            if (use_b) {
                hb = skel_hash(&s, m->nf);
                mdc__skel_free_B(&m->alloc, &s);
            } else {
                ha = skel_hash(&s, m->nf);
                mdc__skel_free_A(&m->alloc, &s);
            }
            t[use_b] = t1 - t0;
        }
        if (i >= 0) {
            ta[i] = t[0];
            tb[i] = t[1];
            r[i] = t[1] / t[0];
        }
    }
    {
        const double ma = bench_median(ta, n), mb = bench_median(tb, n), mr = bench_median(r, n);
        /* bench_median sorted r: its quartiles can be read off */
        printf("%s: pairs %d  A median %.4f s  B median %.4f s  B/A median %.3f (q1 %.3f, q3 %.3f)  skeletons %s\n",
               label, n, ma, mb, mr, r[n / 4], r[3 * n / 4], ha == hb ? "same" : "DIFFER");
    }
    free(q);
    mdc_mesh_free(m);
    return 0;
}
