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
 *   ab_contract SHAPE PAIRS FACES */
#include "contract.h"
#include "internal.h"
#include "mesh.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

static uint64_t skel_hash(const mdc__skel *s)
{
    uint64_t h = 1469598103934665603ULL;
    h = mix(h, s->npos, s->nn * 3 * sizeof(double));
    h = mix(h, s->npart, s->nn * sizeof(uint32_t));
    h = mix(h, s->ev, s->ne * 2 * sizeof(uint32_t));
    h = mix(h, s->atl_off, (s->ne + 1) * sizeof(uint32_t));
    h = mix(h, s->atl, s->atl_off[s->ne] * sizeof(uint32_t));
    return h;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

int main(int argc, char **argv)
{
    mdc_mesh *m = NULL;
    mdc_shape *sh = NULL;
    mdc_diag diag;
    mdc__frame fr;
    double *q, ta[MAXPAIRS], tb[MAXPAIRS], r[MAXPAIRS];
    uint64_t ha = 0, hb = 0;
    int n;
    if (argc < 3 || (n = atoi(argv[2])) < 1 || n > MAXPAIRS) {
        fprintf(stderr, "usage: ab_contract MESH PAIRS | SHAPE PAIRS FACES (PAIRS 1..%d)\n", MAXPAIRS);
        return 2;
    }
    if (argc > 3) {
        mdc_shape_params sp;
        MDC_SHAPE_PARAMS_INIT(&sp);
        sp.target_faces = (size_t)atol(argv[3]);
        if (mdc_shape_generate(argv[1], &sp, &sh, &diag) ||
            mdc_mesh_create(sh->positions, MDC_FLOAT64, sh->vertex_count, 0, sh->triangles,
                            sh->triangle_count, NULL, &m, &diag)) {
            fprintf(stderr, "ab_contract: %s\n", diag.message);
            return 1;
        }
    } else if (mdc_mesh_read_file(argv[1], MDC_FORMAT_AUTO, NULL, &m, &diag)) {
        fprintf(stderr, "ab_contract: %s\n", diag.message);
        return 1;
    }
    q = (double *)malloc((m->nv ? m->nv : 1) * 3 * sizeof(double));
    if (!q) return 1;
    mdc__frame_of(m->pos, m->nv, &fr);
    for (size_t v = 0; v < m->nv; ++v) mdc__frame_apply(&fr, m->pos + 3 * v, q + 3 * v);
    for (int i = -1; i < n; ++i) {
        double t[2];
        for (int j = 0; j < 2; ++j) {
            const int use_b = j ^ (i & 1); /* A first in even pairs, B first in odd ones */
            mdc__skel s;
            double t0, t1;
            mdc_status st;
            memset(&s, 0, sizeof s);
            t0 = mdc__now();
            st = use_b ? mdc__contract_B(&m->alloc, m, q, NULL, &s, &diag)
                       : mdc__contract_A(&m->alloc, m, q, NULL, &s, &diag);
            t1 = mdc__now();
            if (st != MDC_OK) {
                fprintf(stderr, "ab_contract: %s\n", diag.message);
                return 1;
            }
            if (use_b) {
                hb = skel_hash(&s);
                mdc__skel_free_B(&m->alloc, &s);
            } else {
                ha = skel_hash(&s);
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
    qsort(ta, (size_t)n, sizeof(double), cmp_double);
    qsort(tb, (size_t)n, sizeof(double), cmp_double);
    qsort(r, (size_t)n, sizeof(double), cmp_double);
    printf("pairs %d  A median %.4f s  B median %.4f s  B/A median %.3f (q1 %.3f, q3 %.3f)  skeletons %s\n",
           n, ta[n / 2], tb[n / 2], r[n / 2], r[n / 4], r[3 * n / 4], ha == hb ? "same" : "DIFFER");
    free(q);
    mdc_mesh_free(m);
    if (sh) mdc_shape_free(sh);
    return 0;
}
