/* Collision queries between two hierarchies (paper sec. 7 measures these):
 * iterative, depth-first traversal of box pairs, RAPID's composition of
 * parent-relative transforms for the OBB, the conservative re-bounding of
 * the moving k-DOP for the 18-DOP and the AABB, the exact triangle test at
 * the leaves; and the caller's reusable result buffer.
 *
 * Based on: Gottschalk, Lin, Manocha, SIGGRAPH 1996 (the tandem traversal);
 * Klosowski et al., IEEE TVCG 1998 (k-DOPs of a moving object). */
#include "bvh.h"

#include <math.h>
#include <string.h>

struct mdc_bvh_result {
    mdc__alloc alloc;
    mdc_bvh_contact *contacts;
    size_t ncontacts, cap;
    void *stack; /* traversal scratch, kept between queries */
    size_t stack_bytes;
    uint64_t bv_tests, leaf_tests;
};

mdc_status mdc_bvh_result_create(const mdc_allocator *allocator, mdc_bvh_result **out)
{
    mdc__alloc al;
    mdc_bvh_result *r;
    if (!out) return MDC_ERROR_INVALID_ARGUMENT;
    if (!mdc__alloc_init(&al, allocator)) return MDC_ERROR_INVALID_ARGUMENT;
    r = (mdc_bvh_result *)mdc__calloc_array(&al, 1, sizeof *r);
    if (!r) return MDC_ERROR_OUT_OF_MEMORY;
    r->alloc = al;
    *out = r;
    return MDC_OK;
}

void mdc_bvh_result_free(mdc_bvh_result *r)
{
    mdc__alloc al;
    if (!r) return;
    al = r->alloc;
    mdc__free(&al, r->contacts);
    mdc__free(&al, r->stack);
    mdc__free(&al, r);
}

const mdc_bvh_contact *mdc_bvh_result_contacts(const mdc_bvh_result *r, size_t *count)
{
    if (count) *count = r ? r->ncontacts : 0;
    if (!r || r->ncontacts == 0) return NULL;
    return r->contacts;
}

void mdc_bvh_result_tests(const mdc_bvh_result *r, uint64_t *bv_tests, uint64_t *leaf_tests)
{
    if (bv_tests) *bv_tests = r ? r->bv_tests : 0;
    if (leaf_tests) *leaf_tests = r ? r->leaf_tests : 0;
}

static int push_contact(mdc_bvh_result *r, uint32_t ta, uint32_t tb)
{
    if (r->ncontacts == r->cap) {
        size_t cap = r->cap ? r->cap + r->cap / 2 : 64;
        mdc_bvh_contact *c = (mdc_bvh_contact *)mdc__realloc_array(&r->alloc, r->contacts, cap, sizeof *c);
        if (!c) return 0;
        r->contacts = c;
        r->cap = cap;
    }
    r->contacts[r->ncontacts].tri_a = ta;
    r->contacts[r->ncontacts].tri_b = tb;
    r->ncontacts++;
    return 1;
}

/* ---- transforms ------------------------------------------------------------ */

void mdc__relative_xform(const double xa[12], const double xb[12], double R[9], double T[3])
{
    double d[3] = {xb[3] - xa[3], xb[7] - xa[7], xb[11] - xa[11]};
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) R[3 * i + j] = xa[i] * xb[j] + xa[4 + i] * xb[4 + j] + xa[8 + i] * xb[8 + j];
        T[i] = xa[i] * d[0] + xa[4 + i] * d[1] + xa[8 + i] * d[2];
    }
}

mdc_status mdc__check_xform(const double x[12], const char *which, mdc_diag *diag)
{
    double worst = 0.0, det;
    for (int i = 0; i < 12; ++i)
        if (!isfinite(x[i]))
            return mdc__fail_simple(diag, MDC_ERROR_NON_FINITE, "%s: entry %d (row %d, column %d) is %g", which, i,
                                    i / 4, i % 4, x[i]);
    for (int i = 0; i < 3; ++i)
        if (!(fabs(x[4 * i + 3]) <= 1e100))
            return mdc__fail_simple(diag, MDC_ERROR_UNSUPPORTED,
                                    "%s: translation %g is beyond 1e100 in magnitude", which, x[4 * i + 3]);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double s = x[i] * x[j] + x[4 + i] * x[4 + j] + x[8 + i] * x[8 + j] - (i == j ? 1.0 : 0.0);
            if (fabs(s) > worst) worst = fabs(s);
        }
    det = x[0] * (x[5] * x[10] - x[6] * x[9]) - x[1] * (x[4] * x[10] - x[6] * x[8]) +
          x[2] * (x[4] * x[9] - x[5] * x[8]);
    if (!(worst <= 1e-6))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "%s: the 3x3 part is not orthonormal (R^T R differs from I by %g, more than 1e-6)",
                                which, worst);
    if (!(det > 0.0))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "%s: the 3x3 part is a reflection (determinant %g), not a rotation", which, det);
    return MDC_OK;
}

/* ---- leaves ---------------------------------------------------------------- */

/* Every triangle pair of two leaves; returns 0 when the buffer cannot
 * grow, 2 when first-contact mode is done, 1 otherwise. */
static int leaf_pair(const mdc_bvh *a, uint32_t fa, uint32_t ca, const mdc_bvh *b, uint32_t fb, uint32_t cb,
                     const double R[9], const double T[3], int first_only, mdc_bvh_result *r)
{
    for (uint32_t j = 0; j < cb; ++j) {
        const double *tb = b->tri + 9 * (size_t)(fb + j);
        double q[9];
        mdc__xform_point(R, T, tb, q);
        mdc__xform_point(R, T, tb + 3, q + 3);
        mdc__xform_point(R, T, tb + 6, q + 6);
        for (uint32_t i = 0; i < ca; ++i) {
            const double *ta = a->tri + 9 * (size_t)(fa + i);
            r->leaf_tests++;
            if (mdc__tri_tri(ta, ta + 3, ta + 6, q, q + 3, q + 6)) {
                if (!push_contact(r, a->tri_id[fa + i], b->tri_id[fb + j])) return 0;
                if (first_only) return 2;
            }
        }
    }
    return 1;
}

/* ---- OBB ------------------------------------------------------------------- */

typedef struct obb_item {
    uint32_t a, b;
    double R[9]; /* box b's frame in box a's */
    double T[3];
} obb_item;

static mdc_status collide_obb(const mdc_bvh *A, const mdc_bvh *B, const double R[9], const double T[3],
                              int first_only, mdc_bvh_result *r)
{
    const mdc__obb_node *na = (const mdc__obb_node *)A->nodes, *nb = (const mdc__obb_node *)B->nodes;
    obb_item *st = (obb_item *)r->stack;
    size_t top = 0;
    /* the roots: R_box = Ra0^T (R Rb0), T_box = Ra0^T (R cb0 + T - ca0) */
    {
        double M[9], t[3];
        const mdc__obb_node *a0 = &na[0], *b0 = &nb[0];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                M[3 * i + j] = R[3 * i] * b0->R[j] + R[3 * i + 1] * b0->R[3 + j] + R[3 * i + 2] * b0->R[6 + j];
        mdc__xform_point(R, T, b0->c, t);
        for (int i = 0; i < 3; ++i) t[i] -= a0->c[i];
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j)
                st[0].R[3 * i + j] = a0->R[i] * M[j] + a0->R[3 + i] * M[3 + j] + a0->R[6 + i] * M[6 + j];
            st[0].T[i] = a0->R[i] * t[0] + a0->R[3 + i] * t[1] + a0->R[6 + i] * t[2];
        }
        st[0].a = 0;
        st[0].b = 0;
        top = 1;
    }
    while (top > 0) {
        const obb_item *it = &st[--top];
        const mdc__obb_node *x = &na[it->a], *y = &nb[it->b];
        r->bv_tests++;
        if (!mdc__obb_overlap(x->d, y->d, it->R, it->T)) continue;
        if (x->count && y->count) {
            int k = leaf_pair(A, x->right_or_first, x->count, B, y->right_or_first, y->count, R, T, first_only, r);
            if (k == 0) return MDC_ERROR_OUT_OF_MEMORY;
            if (k == 2) return MDC_OK;
            continue;
        }
        {
            obb_item cur = *it; /* the slot is overwritten by the pushes */
            if (y->count || (!x->count && x->d[0] > y->d[0])) {
                /* into a's children: first, then second on top (visited first) */
                uint32_t ch[2] = {cur.a + 1, x->right_or_first};
                for (int k = 0; k < 2; ++k) {
                    const mdc__obb_node *c = &na[ch[k]];
                    obb_item *o = &st[top++];
                    double dt[3] = {cur.T[0] - c->c[0], cur.T[1] - c->c[1], cur.T[2] - c->c[2]};
                    o->a = ch[k];
                    o->b = cur.b;
                    for (int i = 0; i < 3; ++i) {
                        for (int j = 0; j < 3; ++j)
                            o->R[3 * i + j] = c->R[i] * cur.R[j] + c->R[3 + i] * cur.R[3 + j] + c->R[6 + i] * cur.R[6 + j];
                        o->T[i] = c->R[i] * dt[0] + c->R[3 + i] * dt[1] + c->R[6 + i] * dt[2];
                    }
                }
            } else {
                uint32_t ch[2] = {cur.b + 1, y->right_or_first};
                for (int k = 0; k < 2; ++k) {
                    const mdc__obb_node *c = &nb[ch[k]];
                    obb_item *o = &st[top++];
                    o->a = cur.a;
                    o->b = ch[k];
                    for (int i = 0; i < 3; ++i) {
                        for (int j = 0; j < 3; ++j)
                            o->R[3 * i + j] = cur.R[3 * i] * c->R[j] + cur.R[3 * i + 1] * c->R[3 + j] +
                                              cur.R[3 * i + 2] * c->R[6 + j];
                        o->T[i] = cur.R[3 * i] * c->c[0] + cur.R[3 * i + 1] * c->c[1] + cur.R[3 * i + 2] * c->c[2] +
                                  cur.T[i];
                    }
                }
            }
        }
    }
    return MDC_OK;
}

/* ---- k-DOP and AABB -------------------------------------------------------- */

typedef struct pair_item {
    uint32_t a, b;
} pair_item;

/* The node layouts differ only in the number of axes; NAX is 9 or 3. */
#define DEFINE_KDOP_COLLIDE(NAME, NODE, NAX)                                                              \
    static mdc_status NAME(const mdc_bvh *A, const mdc_bvh *B, const double R[9], const double T[3],       \
                           int first_only, mdc_bvh_result *r)                                              \
    {                                                                                                      \
        const NODE *na = (const NODE *)A->nodes, *nb = (const NODE *)B->nodes;                             \
        pair_item *st = (pair_item *)r->stack;                                                             \
        size_t top = 0;                                                                                    \
        mdc__rebound rb;                                                                                   \
        mdc__rebound_init(&rb, NAX, R, T);                                                                 \
        st[top].a = 0, st[top].b = 0, ++top;                                                               \
        while (top > 0) {                                                                                  \
            pair_item it = st[--top];                                                                      \
            const NODE *x = &na[it.a], *y = &nb[it.b];                                                     \
            double h[2 * NAX];                                                                             \
            int apart = 0;                                                                                 \
            r->bv_tests++;                                                                                 \
            for (int i = 0; i < NAX; ++i) {                                                                \
                h[i] = y->hi[i];                                                                           \
                h[NAX + i] = -y->lo[i];                                                                    \
            }                                                                                              \
            for (int i = 0; i < NAX && !apart; ++i) {                                                      \
                double up = rb.off[i], dn = -rb.off[i];                                                    \
                for (int k = 0; k < (NAX == 3 ? 3 : MDC__REBOUND_TERMS); ++k) {                            \
                    up += rb.w[i][k] * h[rb.idx[i][k]];                                        \
                    dn += rb.w[i][k] * h[rb.nidx[i][k]];                                       \
                }                                                                                          \
                /* dn bounds -(n_i . x) from above */                                                      \
                if (up < x->lo[i] || -dn > x->hi[i]) apart = 1;                                            \
            }                                                                                              \
            if (apart) continue;                                                                           \
            if (x->count && y->count) {                                                                    \
                int k = leaf_pair(A, x->right_or_first, x->count, B, y->right_or_first, y->count, R, T,    \
                                  first_only, r);                                                          \
                if (k == 0) return MDC_ERROR_OUT_OF_MEMORY;                                                \
                if (k == 2) return MDC_OK;                                                                 \
                continue;                                                                                  \
            }                                                                                              \
            {                                                                                              \
                double sx = (x->hi[0] - x->lo[0]) + (x->hi[1] - x->lo[1]) + (x->hi[2] - x->lo[2]);         \
                double sy = (y->hi[0] - y->lo[0]) + (y->hi[1] - y->lo[1]) + (y->hi[2] - y->lo[2]);         \
                if (y->count || (!x->count && sx > sy)) {                                                  \
                    st[top].a = it.a + 1, st[top].b = it.b, ++top;                                         \
                    st[top].a = x->right_or_first, st[top].b = it.b, ++top;                                \
                } else {                                                                                   \
                    st[top].a = it.a, st[top].b = it.b + 1, ++top;                                         \
                    st[top].a = it.a, st[top].b = y->right_or_first, ++top;                                \
                }                                                                                          \
            }                                                                                              \
        }                                                                                                  \
        return MDC_OK;                                                                                     \
    }

DEFINE_KDOP_COLLIDE(collide_kdop, mdc__kdop_node, 9)
DEFINE_KDOP_COLLIDE(collide_aabb, mdc__aabb_node, 3)

/* ---- the entry point ------------------------------------------------------- */

mdc_status mdc_bvh_collide(const mdc_bvh *a, const double xa[12], const mdc_bvh *b, const double xb[12],
                           mdc_collide_mode mode, mdc_bvh_result *r, mdc_diag *diag)
{
    double R[9], T[3];
    size_t need, item;
    mdc_status st;
    if (!a || !b || !xa || !xb || !r)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "a BVH, a transform or the result is NULL");
    r->ncontacts = 0;
    r->bv_tests = r->leaf_tests = 0;
    if (mode != MDC_COLLIDE_FIRST && mode != MDC_COLLIDE_ALL)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "unknown collide mode %d", (int)mode);
    if (a->kind != b->kind)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "the BVHs are of different kinds (%d and %d)", (int)a->kind, (int)b->kind);
    st = mdc__check_xform(xa, "xform_a", diag);
    if (st != MDC_OK) return st;
    st = mdc__check_xform(xb, "xform_b", diag);
    if (st != MDC_OK) return st;
    /* the stack never holds more than one pair per level descended, plus one */
    item = a->kind == MDC_BV_OBB ? sizeof(obb_item) : sizeof(pair_item);
    need = ((size_t)a->stats.depth + (size_t)b->stats.depth + 2) * item;
    if (need > r->stack_bytes) {
        void *s = mdc__realloc(&r->alloc, r->stack, need);
        if (!s) return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory for the traversal stack");
        r->stack = s;
        r->stack_bytes = need;
    }
    mdc__relative_xform(xa, xb, R, T);
    if (a->kind == MDC_BV_OBB)
        st = collide_obb(a, b, R, T, mode == MDC_COLLIDE_FIRST, r);
    else if (a->kind == MDC_BV_KDOP18)
        st = collide_kdop(a, b, R, T, mode == MDC_COLLIDE_FIRST, r);
    else
        st = collide_aabb(a, b, R, T, mode == MDC_COLLIDE_FIRST, r);
    if (st != MDC_OK) {
        r->ncontacts = 0;
        return mdc__fail_simple(diag, st, "out of memory for the contacts");
    }
    mdc__diag_ok(diag);
    return MDC_OK;
}
