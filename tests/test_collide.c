/* Collision (paper sec. 7): the exact triangle test on hand-made cases and
 * against an integer separating-axis reference; queries of every kind,
 * top-down and component-guided, in both modes, against brute force on
 * small meshes and random rigid motions, and over a few hundred steps of a
 * scenario of moving instances; statistics; bad input; allocation failure
 * at every allocation. */
#include "meshdecomp/collide.h"
#include "meshdecomp/meshdecomp_experimental.h"

#include "collide/bvh.h"
#include "test.h"

#include <limits.h>

/* ---- a deterministic generator ----------------------------------------------- */

typedef struct rng {
    uint64_t s;
} rng;

static uint64_t rng_next(rng *r)
{
    r->s += 0x9e3779b97f4a7c15ULL;
    return mdc__hash64(r->s);
}

static double rng_unit(rng *r) /* [0, 1) */
{
    return (double)(rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
}

/* A uniformly random rotation (Shoemake) and translation in [-t, t]^3. */
static void random_xform(rng *r, double t, double x[12])
{
    double u1 = rng_unit(r), u2 = 6.283185307179586 * rng_unit(r), u3 = 6.283185307179586 * rng_unit(r);
    double a = sqrt(1 - u1), b = sqrt(u1);
    double qw = a * sin(u2), qx = a * cos(u2), qy = b * sin(u3), qz = b * cos(u3);
    x[0] = 1 - 2 * (qy * qy + qz * qz), x[1] = 2 * (qx * qy - qz * qw), x[2] = 2 * (qx * qz + qy * qw);
    x[4] = 2 * (qx * qy + qz * qw), x[5] = 1 - 2 * (qx * qx + qz * qz), x[6] = 2 * (qy * qz - qx * qw);
    x[8] = 2 * (qx * qz - qy * qw), x[9] = 2 * (qy * qz + qx * qw), x[10] = 1 - 2 * (qx * qx + qy * qy);
    x[3] = t * (2 * rng_unit(r) - 1);
    x[7] = t * (2 * rng_unit(r) - 1);
    x[11] = t * (2 * rng_unit(r) - 1);
}

static const double identity_x[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};

/* ---- the triangle test ----------------------------------------------------------- */

static int tt(const double t[9], const double u[9])
{
    return mdc__tri_tri(t, t + 3, t + 6, u, u + 3, u + 6);
}

/* The answer must not depend on the order of the triangles or of their
 * corners. */
static int tt_all_orders(const double t[9], const double u[9])
{
    static const int perm[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
    int want = tt(t, u);
    for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b) {
            double p[9], q[9];
            for (int k = 0; k < 3; ++k)
                for (int i = 0; i < 3; ++i) {
                    p[3 * k + i] = t[3 * perm[a][k] + i];
                    q[3 * k + i] = u[3 * perm[b][k] + i];
                }
            if (tt(p, q) != want || tt(q, p) != want) return -1;
        }
    return want;
}

TEST(tritri_hand_made_cases)
{
    static const double base[9] = {0, 0, 0, 2, 0, 0, 0, 2, 0};
    /* touching at a vertex: the apex of a tent touches the base's corner */
    static const double at_vertex[9] = {0, 0, 0, -1, -1, 1, 1, -1, 1};
    /* a vertex touching the interior from above */
    static const double on_face[9] = {0.5, 0.5, 0, 0.5, 0.5, 3, 1.5, 0.5, 3};
    /* the same, lifted by one ulp-ish amount: apart */
    static const double above_face[9] = {0.5, 0.5, 1e-200, 0.5, 0.5, 3, 1.5, 0.5, 3};
    /* along an edge, the other triangle standing up on it */
    static const double on_edge[9] = {0.5, 0, 0, 1.5, 0, 0, 1, 0, 1};
    /* sharing the whole edge, folded */
    static const double shared_edge[9] = {0, 0, 0, 2, 0, 0, 1, -1, 1};
    /* coplanar overlap, coplanar touch at a point, coplanar apart */
    static const double cop_overlap[9] = {1, 1, 0, 3, 1, 0, 1, 3, 0};
    static const double cop_touch[9] = {1, 1, 0, 3, 3, 0, 3, 1, 0};
    static const double cop_apart[9] = {1.01, 1.01, 0, 3, 3, 0, 3, 1, 0};
    static const double cop_inside[9] = {0.2, 0.2, 0, 0.6, 0.2, 0, 0.2, 0.6, 0};
    /* crossing through the middle */
    static const double piercing[9] = {0.5, 0.5, -1, 0.5, 0.5, 1, 3, 3, 0.5};
    /* degenerate: a segment piercing, a segment beside, a point on, a point off */
    static const double seg_pierce[9] = {0.3, 0.3, -1, 0.3, 0.3, 1, 0.3, 0.3, 0};
    static const double seg_beside[9] = {1.5, 1.5, -1, 1.5, 1.5, 1, 1.5, 1.5, 0};
    static const double pt_on[9] = {1, 1, 0, 1, 1, 0, 1, 1, 0};
    static const double pt_off[9] = {1, 1.0000001, 0, 1, 1.0000001, 0, 1, 1.0000001, 0};
    static const double seg_in_plane[9] = {-1, 1, 0, 3, 1, 0, 1, 1, 0};
    static const double seg_a[9] = {0, 0, 0, 2, 2, 0, 1, 1, 0};
    static const double seg_b[9] = {0, 2, 0, 2, 0, 0, 0, 2, 0};
    static const double seg_c[9] = {0, 2, 1, 2, 0, 1, 0, 2, 1};
    ASSERT_EQ(tt_all_orders(base, at_vertex), 1);
    ASSERT_EQ(tt_all_orders(base, on_face), 1);
    ASSERT_EQ(tt_all_orders(base, above_face), 0);
    ASSERT_EQ(tt_all_orders(base, on_edge), 1);
    ASSERT_EQ(tt_all_orders(base, shared_edge), 1);
    ASSERT_EQ(tt_all_orders(base, cop_overlap), 1);
    ASSERT_EQ(tt_all_orders(base, cop_touch), 1);
    ASSERT_EQ(tt_all_orders(base, cop_apart), 0);
    ASSERT_EQ(tt_all_orders(base, cop_inside), 1);
    ASSERT_EQ(tt_all_orders(base, piercing), 1);
    ASSERT_EQ(tt_all_orders(base, seg_pierce), 1);
    ASSERT_EQ(tt_all_orders(base, seg_beside), 0);
    ASSERT_EQ(tt_all_orders(base, pt_on), 1);
    ASSERT_EQ(tt_all_orders(base, pt_off), 0);
    ASSERT_EQ(tt_all_orders(base, seg_in_plane), 1);
    ASSERT_EQ(tt_all_orders(seg_a, seg_b), 1);  /* crossing segments */
    ASSERT_EQ(tt_all_orders(seg_a, seg_c), 0);  /* skew segments */
    ASSERT_EQ(tt_all_orders(pt_on, pt_on), 1);  /* one point twice */
    ASSERT_EQ(tt_all_orders(pt_on, pt_off), 0);
    ASSERT_EQ(tt_all_orders(base, base), 1);    /* coincident */
}

TEST(orient_is_exact_where_floating_point_is_not)
{
    /* three points on the line y = x, shifted by far more than their
     * spacing: the plain determinant rounds, the exact one says 0 */
    double a[2] = {0.5, 0.5}, b[2] = {12.0, 12.0}, c[2] = {24.0, 24.0};
    double a2[2] = {0.5 + 0x1p-52, 0.5};
    ASSERT_EQ(mdc__orient2d(a, b, c), 0);
    ASSERT_NE(mdc__orient2d(a2, b, c), 0);
    ASSERT_EQ(mdc__orient2d(a2, b, c), -mdc__orient2d(b, a2, c));
    {
        double p[3] = {1e-3, 1e-3, 1e-3}, q[3] = {1, 1, 1}, r[3] = {7, 7, 7}, s[3] = {3, 5, 7};
        ASSERT_EQ(mdc__orient3d(p, q, r, s), 0); /* collinear p, q, r */
        p[0] = nextafter(1e-3, 1);
        ASSERT_NE(mdc__orient3d(p, q, r, s), 0);
    }
}

/* The reference: for triangles with small integer corners, not degenerate,
 * the separating axis theorem on the 17 candidate axes in exact 64-bit
 * integer arithmetic. */
static void isub(const long long *a, const long long *b, long long *o)
{
    for (int i = 0; i < 3; ++i) o[i] = a[i] - b[i];
}
static void icross(const long long *a, const long long *b, long long *o)
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}
static long long idot(const long long *a, const long long *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static int sat_int(long long t[3][3], long long u[3][3])
{
    long long et[3][3], eu[3][3], nt[3], nu[3], axes[17][3];
    int na = 0;
    for (int k = 0; k < 3; ++k) {
        isub(t[(k + 1) % 3], t[k], et[k]);
        isub(u[(k + 1) % 3], u[k], eu[k]);
    }
    icross(et[0], et[1], nt);
    icross(eu[0], eu[1], nu);
    memcpy(axes[na++], nt, sizeof nt);
    memcpy(axes[na++], nu, sizeof nu);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) icross(et[i], eu[j], axes[na++]);
    for (int i = 0; i < 3; ++i) icross(et[i], nt, axes[na++]);
    for (int i = 0; i < 3; ++i) icross(eu[i], nu, axes[na++]);
    for (int a = 0; a < na; ++a) {
        long long tmin = LLONG_MAX, tmax = LLONG_MIN, umin = LLONG_MAX, umax = LLONG_MIN;
        if (axes[a][0] == 0 && axes[a][1] == 0 && axes[a][2] == 0) continue;
        for (int k = 0; k < 3; ++k) {
            long long s = idot(axes[a], t[k]), v = idot(axes[a], u[k]);
            if (s < tmin) tmin = s;
            if (s > tmax) tmax = s;
            if (v < umin) umin = v;
            if (v > umax) umax = v;
        }
        if (tmax < umin || umax < tmin) return 0;
    }
    return 1;
}

TEST(tritri_against_integer_sat)
{
    rng r = {17};
    int hits = 0, misses = 0;
    for (int n = 0; n < 60000; ++n) {
        long long t[3][3], u[3][3], e0[3], e1[3], c[3];
        double dt[9], du[9];
        int want, got;
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < 3; ++i) {
                t[k][i] = (long long)(rng_next(&r) % 7) - 3;
                u[k][i] = (long long)(rng_next(&r) % 7) - 3;
            }
        isub(t[1], t[0], e0), isub(t[2], t[0], e1), icross(e0, e1, c);
        if (!c[0] && !c[1] && !c[2]) continue;
        isub(u[1], u[0], e0), isub(u[2], u[0], e1), icross(e0, e1, c);
        if (!c[0] && !c[1] && !c[2]) continue;
        for (int k = 0; k < 9; ++k) {
            dt[k] = (double)t[k / 3][k % 3];
            du[k] = (double)u[k / 3][k % 3];
        }
        want = sat_int(t, u);
        got = tt(dt, du);
        if (got != want) {
            printf("  case %d: got %d want %d\n", n, got, want);
            ASSERT_EQ(got, want);
        }
        if (want) hits++;
        else misses++;
    }
    printf("  %d intersecting, %d apart\n", hits, misses);
    ASSERT_GE(hits, 1000);
    ASSERT_GE(misses, 1000);
}

/* ---- meshes and brute force ------------------------------------------------------- */

static mdc_mesh *shape_mesh(const char *name, uint64_t faces)
{
    mdc_shape_params sp;
    mdc_shape *sh = NULL;
    mdc_mesh *m = NULL;
    MDC_SHAPE_PARAMS_INIT(&sp);
    sp.target_faces = faces;
    if (mdc_shape_generate(name, &sp, &sh, NULL) != MDC_OK) return NULL;
    if (mdc_mesh_create(sh->positions, MDC_FLOAT64, sh->vertex_count, 0, sh->triangles, sh->triangle_count, NULL, &m,
                        NULL) != MDC_OK)
        m = NULL;
    mdc_shape_free(sh);
    return m;
}

/* A random soup of n triangles in the unit cube, some degenerate. */
static mdc_mesh *soup_mesh(rng *r, size_t n)
{
    double *v = (double *)malloc(9 * n * sizeof(double));
    uint32_t *t = (uint32_t *)malloc(3 * n * sizeof(uint32_t));
    mdc_mesh_params mp;
    mdc_mesh *m = NULL;
    for (size_t f = 0; f < n; ++f) {
        double c[3], s = 0.05 + 0.3 * rng_unit(r);
        for (int i = 0; i < 3; ++i) c[i] = rng_unit(r) - 0.5;
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < 3; ++i) v[9 * f + 3 * k + i] = c[i] + s * (rng_unit(r) - 0.5);
        if (f % 11 == 5) /* collinear corners */
            for (int i = 0; i < 3; ++i) v[9 * f + 6 + i] = 0.5 * (v[9 * f + i] + v[9 * f + 3 + i]);
        for (int k = 0; k < 3; ++k) t[3 * f + k] = (uint32_t)(3 * f + (size_t)k);
    }
    MDC_MESH_PARAMS_INIT(&mp);
    mp.cleanup = 0;
    if (mdc_mesh_create(v, MDC_FLOAT64, 3 * n, 0, t, n, &mp, &m, NULL) != MDC_OK) m = NULL;
    free(v);
    free(t);
    return m;
}

static int cmp_contact(const void *x, const void *y)
{
    const mdc_bvh_contact *a = (const mdc_bvh_contact *)x, *b = (const mdc_bvh_contact *)y;
    if (a->tri_a != b->tri_a) return a->tri_a < b->tri_a ? -1 : 1;
    if (a->tri_b != b->tri_b) return a->tri_b < b->tri_b ? -1 : 1;
    return 0;
}

/* Every intersecting pair, sorted; returns the count (list may be NULL). */
static size_t brute(const mdc_mesh *ma, const double xa[12], const mdc_mesh *mb, const double xb[12],
                    mdc_bvh_contact **list)
{
    double R[9], T[3];
    const double *pa = mdc_mesh_positions(ma), *pb = mdc_mesh_positions(mb);
    const uint32_t *ta = mdc_mesh_triangles(ma), *tb = mdc_mesh_triangles(mb);
    size_t na = mdc_mesh_triangle_count(ma), nb = mdc_mesh_triangle_count(mb), n = 0, cap = 16;
    mdc_bvh_contact *out = (mdc_bvh_contact *)malloc(cap * sizeof *out);
    mdc__relative_xform(xa, xb, R, T);
    for (size_t j = 0; j < nb; ++j) {
        double q[9], qlo[3], qhi[3];
        for (int k = 0; k < 3; ++k) mdc__xform_point(R, T, pb + 3 * (size_t)tb[3 * j + k], q + 3 * k);
        for (int c = 0; c < 3; ++c) {
            qlo[c] = fmin(q[c], fmin(q[3 + c], q[6 + c]));
            qhi[c] = fmax(q[c], fmax(q[3 + c], q[6 + c]));
        }
        for (size_t i = 0; i < na; ++i) {
            const double *p0 = pa + 3 * (size_t)ta[3 * i], *p1 = pa + 3 * (size_t)ta[3 * i + 1],
                         *p2 = pa + 3 * (size_t)ta[3 * i + 2];
            int apart = 0;
            /* boxes of the very same coordinates strictly apart: the closed
             * triangles cannot meet (min and max round nothing) */
            for (int c = 0; c < 3; ++c)
                if (fmax(p0[c], fmax(p1[c], p2[c])) < qlo[c] || fmin(p0[c], fmin(p1[c], p2[c])) > qhi[c]) apart = 1;
            if (apart) continue;
            if (mdc__tri_tri(p0, p1, p2, q, q + 3, q + 6)) {
                if (n == cap) out = (mdc_bvh_contact *)realloc(out, (cap *= 2) * sizeof *out);
                out[n].tri_a = (uint32_t)i;
                out[n].tri_b = (uint32_t)j;
                n++;
            }
        }
    }
    qsort(out, n, sizeof *out, cmp_contact);
    if (list) *list = out;
    else free(out);
    return n;
}

/* Queries a against b in both modes and compares with brute force;
 * returns 0 on agreement. */
static int check_query(const mdc_bvh *a, const mdc_mesh *ma, const double xa[12], const mdc_bvh *b,
                       const mdc_mesh *mb, const double xb[12], mdc_bvh_result *res, size_t *nhits)
{
    mdc_bvh_contact *want = NULL, *got;
    size_t nw = brute(ma, xa, mb, xb, &want), ng;
    const mdc_bvh_contact *c;
    mdc_diag dg;
    int bad = 0;
    if (mdc_bvh_collide(a, xa, b, xb, MDC_COLLIDE_ALL, res, &dg) != MDC_OK) {
        printf("  collide: %s\n", dg.message);
        free(want);
        return 1;
    }
    c = mdc_bvh_result_contacts(res, &ng);
    if (ng != nw) {
        printf("  all contacts: %zu, brute force %zu (kind %d)\n", ng, nw, (int)a->kind);
        for (size_t i = 0; i < nw; ++i) {
            int f = 0;
            for (size_t j = 0; j < ng; ++j) f |= c[j].tri_a == want[i].tri_a && c[j].tri_b == want[i].tri_b;
            if (!f) printf("  missing (%u, %u)\n", want[i].tri_a, want[i].tri_b);
        }
        bad = 1;
    } else if (ng) {
        got = (mdc_bvh_contact *)malloc(ng * sizeof *got);
        memcpy(got, c, ng * sizeof *got);
        qsort(got, ng, sizeof *got, cmp_contact);
        if (memcmp(got, want, ng * sizeof *got) != 0) {
            printf("  all contacts differ from brute force\n");
            bad = 1;
        }
        free(got);
    }
    if (!bad) {
        if (mdc_bvh_collide(a, xa, b, xb, MDC_COLLIDE_FIRST, res, &dg) != MDC_OK) bad = 1;
        c = mdc_bvh_result_contacts(res, &ng);
        if (ng != (nw ? 1u : 0u)) {
            printf("  first contact: %zu contacts, brute force %zu\n", ng, nw);
            bad = 1;
        } else if (ng && !bsearch(c, want, nw, sizeof *want, cmp_contact)) {
            printf("  first contact (%u, %u) is not an intersecting pair\n", c->tri_a, c->tri_b);
            bad = 1;
        }
    }
    if (nhits) *nhits += nw ? 1 : 0;
    free(want);
    return bad;
}

static mdc_bvh *build(const mdc_mesh *m, const mdc_decomp *d, mdc_bv_kind kind, mdc_bvh_top top, uint32_t leaf)
{
    mdc_bvh_params p;
    mdc_bvh *h = NULL;
    mdc_diag dg;
    MDC_BVH_PARAMS_INIT(&p);
    p.kind = kind;
    p.top = top;
    p.leaf_size = leaf;
    if (mdc_bvh_build(m, d, &p, &h, &dg) != MDC_OK) {
        printf("  build: %s\n", dg.message);
        return NULL;
    }
    return h;
}

static const mdc_bv_kind kinds[3] = {MDC_BV_OBB, MDC_BV_KDOP18, MDC_BV_AABB};

TEST(queries_match_brute_force_on_soups)
{
    rng r = {5};
    mdc_bvh_result *res = NULL;
    size_t hits = 0, total = 0;
    ASSERT_STATUS(mdc_bvh_result_create(NULL, &res), MDC_OK);
    for (int trial = 0; trial < 12; ++trial) {
        mdc_mesh *ma = soup_mesh(&r, 20 + (size_t)(rng_next(&r) % 60));
        mdc_mesh *mb = soup_mesh(&r, 20 + (size_t)(rng_next(&r) % 60));
        ASSERT_TRUE(ma && mb);
        for (int k = 0; k < 3; ++k)
            for (uint32_t leaf = 1; leaf <= 4; leaf += 3) {
                mdc_bvh *a = build(ma, NULL, kinds[k], MDC_BVH_TOP_DOWN, leaf);
                mdc_bvh *b = build(mb, NULL, kinds[k], MDC_BVH_TOP_DOWN, leaf);
                ASSERT_TRUE(a && b);
                for (int q = 0; q < 8; ++q) {
                    double xa[12], xb[12];
                    random_xform(&r, 0.6, xa);
                    random_xform(&r, 0.6, xb);
                    ASSERT_EQ(check_query(a, ma, xa, b, mb, xb, res, &hits), 0);
                    total++;
                }
                /* the same BVH against itself at one place: everything touches itself */
                ASSERT_EQ(check_query(a, ma, identity_x, a, ma, identity_x, res, NULL), 0);
                mdc_bvh_free(a);
                mdc_bvh_free(b);
            }
        mdc_mesh_free(ma);
        mdc_mesh_free(mb);
    }
    mdc_bvh_result_free(res);
    printf("  %zu of %zu queries collide\n", hits, total);
    ASSERT_GE(hits, total / 5);
    ASSERT_LE(hits, total - total / 10);
}

TEST(guided_queries_match_brute_force)
{
    rng r = {9};
    const char *names[2] = {"hand", "jack4"};
    mdc_bvh_result *res = NULL;
    size_t hits = 0, total = 0;
    ASSERT_STATUS(mdc_bvh_result_create(NULL, &res), MDC_OK);
    for (int s = 0; s < 2; ++s) {
        mdc_mesh *m = shape_mesh(names[s], 600);
        mdc_decomp *d = NULL;
        double ext = 0;
        ASSERT_TRUE(m != NULL);
        ASSERT_STATUS(mdc_decompose(m, NULL, &d, NULL), MDC_OK);
        ASSERT_GE(mdc_decomp_component_count(d), 2);
        for (size_t v = 0; v < 3 * mdc_mesh_vertex_count(m); ++v) ext = fmax(ext, fabs(mdc_mesh_positions(m)[v]));
        for (int k = 0; k < 3; ++k) {
            mdc_bvh *g = build(m, d, kinds[k], MDC_BVH_COMPONENTS, 1);
            mdc_bvh *t = build(m, NULL, kinds[k], MDC_BVH_TOP_DOWN, 1);
            mdc_bvh_stats sg, st;
            ASSERT_TRUE(g && t);
            sg.struct_size = st.struct_size = sizeof sg;
            ASSERT_STATUS(mdc_bvh_get_stats(g, &sg), MDC_OK);
            ASSERT_STATUS(mdc_bvh_get_stats(t, &st), MDC_OK);
            ASSERT_EQ(sg.nodes, 2 * mdc_mesh_triangle_count(m) - 1);
            ASSERT_EQ(st.nodes, 2 * mdc_mesh_triangle_count(m) - 1);
            ASSERT_EQ(sg.components, mdc_decomp_component_count(d));
            ASSERT_EQ(sg.top_nodes, sg.components - 1);
            ASSERT_EQ(st.components, 0);
            for (int q = 0; q < 10; ++q) {
                double xa[12], xb[12];
                random_xform(&r, ext, xa);
                random_xform(&r, ext, xb);
                /* guided against guided, and against top-down */
                ASSERT_EQ(check_query(g, m, xa, g, m, xb, res, &hits), 0);
                ASSERT_EQ(check_query(g, m, xa, t, m, xb, res, NULL), 0);
                total++;
            }
            mdc_bvh_free(g);
            mdc_bvh_free(t);
        }
        mdc_decomp_free(d);
        mdc_mesh_free(m);
    }
    mdc_bvh_result_free(res);
    printf("  %zu of %zu queries collide\n", hits, total);
    ASSERT_GE(hits, 5);
    ASSERT_LE(hits, total - 5);
}

/* ---- a scenario of moving instances ------------------------------------------------ */

TEST(scenario_steps_match_brute_force)
{
    enum { K = 4, STEPS = 300 };
    rng r = {21};
    mdc_mesh *m = shape_mesh("jack4", 300);
    mdc_decomp *d = NULL;
    mdc_bvh *h[3];
    mdc_bvh_result *res = NULL;
    double x[K][12], vel[K][3], spin[K][12], ext = 0.0, side;
    size_t colliding = 0, pairs = 0, mism = 0;
    ASSERT_TRUE(m != NULL);
    ASSERT_STATUS(mdc_decompose(m, NULL, &d, NULL), MDC_OK);
    for (size_t v = 0; v < 3 * mdc_mesh_vertex_count(m); ++v) ext = fmax(ext, fabs(mdc_mesh_positions(m)[v]));
    side = 3.0 * ext;
    for (int k = 0; k < 3; ++k) {
        h[k] = build(m, d, kinds[k], k == 1 ? MDC_BVH_TOP_DOWN : MDC_BVH_COMPONENTS, 1);
        ASSERT_TRUE(h[k] != NULL);
    }
    ASSERT_STATUS(mdc_bvh_result_create(NULL, &res), MDC_OK);
    for (int i = 0; i < K; ++i) {
        random_xform(&r, side, x[i]);
        for (int a = 0; a < 3; ++a) vel[i][a] = 0.02 * side * (2 * rng_unit(&r) - 1);
        /* a small fixed rotation per step: a random axis, 0.05 rad */
        {
            double ax[3] = {rng_unit(&r) - 0.5, rng_unit(&r) - 0.5, rng_unit(&r) - 0.5};
            double l = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]), c = cos(0.05), s = sin(0.05);
            for (int a = 0; a < 3; ++a) ax[a] /= l;
            for (int p = 0; p < 3; ++p)
                for (int q = 0; q < 3; ++q) {
                    double e = (p == q ? c : 0.0) + (1 - c) * ax[p] * ax[q];
                    if (p != q) {
                        int o = 3 - p - q;
                        double sign = ((p + 1) % 3 == q) ? -1.0 : 1.0;
                        e += sign * s * ax[o];
                    }
                    spin[i][4 * p + q] = e;
                }
        }
    }
    for (int step = 0; step < STEPS; ++step) {
        for (int i = 0; i < K; ++i)
            for (int j = i + 1; j < K; ++j) {
                int k = (step + i + j) % 3;
                size_t nb = brute(m, x[i], m, x[j], NULL), n;
                ASSERT_STATUS(mdc_bvh_collide(h[k], x[i], h[k], x[j], MDC_COLLIDE_ALL, res, NULL), MDC_OK);
                mdc_bvh_result_contacts(res, &n);
                if (n != nb) mism++;
                ASSERT_STATUS(mdc_bvh_collide(h[k], x[i], h[k], x[j], MDC_COLLIDE_FIRST, res, NULL), MDC_OK);
                mdc_bvh_result_contacts(res, &n);
                if (n != (nb ? 1u : 0u)) mism++;
                colliding += nb ? 1 : 0;
                pairs++;
            }
        for (int i = 0; i < K; ++i) {
            double R[9];
            for (int p = 0; p < 3; ++p)
                for (int q = 0; q < 3; ++q)
                    R[3 * p + q] = spin[i][4 * p] * x[i][q] + spin[i][4 * p + 1] * x[i][4 + q] +
                                   spin[i][4 * p + 2] * x[i][8 + q];
            /* re-orthonormalize the columns (Gram-Schmidt) */
            for (int c = 0; c < 3; ++c) {
                for (int e = 0; e < c; ++e) {
                    double dt = R[e] * R[c] + R[3 + e] * R[3 + c] + R[6 + e] * R[6 + c];
                    for (int rr = 0; rr < 3; ++rr) R[3 * rr + c] -= dt * R[3 * rr + e];
                }
                {
                    double l = sqrt(R[c] * R[c] + R[3 + c] * R[3 + c] + R[6 + c] * R[6 + c]);
                    for (int rr = 0; rr < 3; ++rr) R[3 * rr + c] /= l;
                }
            }
            for (int p = 0; p < 3; ++p) {
                for (int q = 0; q < 3; ++q) x[i][4 * p + q] = R[3 * p + q];
                x[i][4 * p + 3] += vel[i][p];
                if (fabs(x[i][4 * p + 3]) > side) vel[i][p] = -vel[i][p];
            }
        }
    }
    printf("  %zu of %zu pair-steps collide, %zu mismatches\n", colliding, pairs, mism);
    ASSERT_EQ(mism, 0);
    ASSERT_GE(colliding, pairs / 20);
    ASSERT_LE(colliding, pairs - pairs / 20);
    for (int k = 0; k < 3; ++k) mdc_bvh_free(h[k]);
    mdc_bvh_result_free(res);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
}

/* ---- statistics ---------------------------------------------------------------------- */

TEST(kdop_volume_matches_monte_carlo)
{
    rng r = {3};
    for (int trial = 0; trial < 4; ++trial) {
        double pts[12][3], lo[9], hi[9], box = 1.0, vol, est;
        long inside = 0, n = 400000;
        for (int i = 0; i < 9; ++i) lo[i] = INFINITY, hi[i] = -INFINITY;
        for (int k = 0; k < 12; ++k)
            for (int i = 0; i < 3; ++i) pts[k][i] = rng_unit(&r) * (1.0 + i);
        for (int k = 0; k < 12; ++k)
            for (int i = 0; i < 9; ++i) {
                const double *a = mdc__kdop_axis[i];
                double s = a[0] * pts[k][0] + a[1] * pts[k][1] + a[2] * pts[k][2];
                lo[i] = fmin(lo[i], s);
                hi[i] = fmax(hi[i], s);
            }
        for (int i = 0; i < 3; ++i) box *= hi[i] - lo[i];
        for (long s = 0; s < n; ++s) {
            double p[3];
            int in = 1;
            for (int i = 0; i < 3; ++i) p[i] = lo[i] + rng_unit(&r) * (hi[i] - lo[i]);
            for (int i = 3; i < 9 && in; ++i) {
                const double *a = mdc__kdop_axis[i];
                double t = a[0] * p[0] + a[1] * p[1] + a[2] * p[2];
                if (t < lo[i] || t > hi[i]) in = 0;
            }
            inside += in;
        }
        vol = mdc__kdop_volume(lo, hi, 9);
        est = box * (double)inside / (double)n;
        ASSERT_NEAR(vol, est, 0.01 * box);
        ASSERT_LE(vol, box);
        ASSERT_LE(0.2 * box, vol);
    }
    {
        /* the unit cube's 18-DOP is the cube */
        double lo[9] = {0, 0, 0, 0, -1, 0, -1, 0, -1}, hi[9] = {1, 1, 1, 2, 1, 2, 1, 2, 1};
        ASSERT_NEAR(mdc__kdop_volume(lo, hi, 9), 1.0, 1e-12);
    }
}

TEST(stats_and_guided_volumes)
{
    mdc_mesh *m = shape_mesh("hand", 2000);
    mdc_decomp *d = NULL;
    ASSERT_TRUE(m != NULL);
    ASSERT_STATUS(mdc_decompose(m, NULL, &d, NULL), MDC_OK);
    for (int k = 0; k < 3; ++k) {
        mdc_bvh *t = build(m, NULL, kinds[k], MDC_BVH_TOP_DOWN, 1);
        mdc_bvh *g = build(m, d, kinds[k], MDC_BVH_COMPONENTS, 1);
        mdc_bvh *t4 = build(m, NULL, kinds[k], MDC_BVH_TOP_DOWN, 4);
        mdc_bvh_stats st, sg, s4;
        ASSERT_TRUE(t && g && t4);
        st.struct_size = sg.struct_size = s4.struct_size = sizeof st;
        ASSERT_STATUS(mdc_bvh_get_stats(t, &st), MDC_OK);
        ASSERT_STATUS(mdc_bvh_get_stats(g, &sg), MDC_OK);
        ASSERT_STATUS(mdc_bvh_get_stats(t4, &s4), MDC_OK);
        printf("  kind %d: top-down %llu nodes depth %u volume %.6g; guided depth %u volume %.6g (%llu components)\n",
               k, (unsigned long long)st.nodes, st.depth, st.volume_sum, sg.depth, sg.volume_sum,
               (unsigned long long)sg.components);
        ASSERT_EQ(st.leaves, mdc_mesh_triangle_count(m));
        ASSERT_EQ(st.triangles, mdc_mesh_triangle_count(m));
        ASSERT_LE(s4.nodes, st.nodes / 2);
        ASSERT_GE(st.depth, 11); /* at least log2 of 2000 */
        ASSERT_LE(st.depth, 60);
        ASSERT_TRUE(st.volume_sum > st.root_volume && st.root_volume > 0);
        ASSERT_TRUE(sg.volume_sum > 0);
        mdc_bvh_free(t);
        mdc_bvh_free(g);
        mdc_bvh_free(t4);
    }
    {
        /* the 18-DOP is tighter than the box of the same mesh */
        mdc_bvh *a = build(m, NULL, MDC_BV_AABB, MDC_BVH_TOP_DOWN, 1);
        mdc_bvh *k = build(m, NULL, MDC_BV_KDOP18, MDC_BVH_TOP_DOWN, 1);
        mdc_bvh_stats sa, sk;
        sa.struct_size = sk.struct_size = sizeof sa;
        ASSERT_STATUS(mdc_bvh_get_stats(a, &sa), MDC_OK);
        ASSERT_STATUS(mdc_bvh_get_stats(k, &sk), MDC_OK);
        ASSERT_LE(sk.root_volume, sa.root_volume);
        mdc_bvh_free(a);
        mdc_bvh_free(k);
    }
    mdc_decomp_free(d);
    mdc_mesh_free(m);
}

TEST(deterministic_contacts)
{
    mdc_mesh *m = shape_mesh("jack4", 800);
    mdc_bvh *a, *b;
    mdc_bvh_result *r1 = NULL, *r2 = NULL;
    double xa[12], xb[12];
    rng r = {77};
    const mdc_bvh_contact *c1, *c2;
    size_t n1, n2;
    ASSERT_TRUE(m != NULL);
    a = build(m, NULL, MDC_BV_OBB, MDC_BVH_TOP_DOWN, 1);
    b = build(m, NULL, MDC_BV_OBB, MDC_BVH_TOP_DOWN, 1);
    ASSERT_TRUE(a && b);
    ASSERT_STATUS(mdc_bvh_result_create(NULL, &r1), MDC_OK);
    ASSERT_STATUS(mdc_bvh_result_create(NULL, &r2), MDC_OK);
    random_xform(&r, 0.3, xa);
    random_xform(&r, 0.3, xb);
    ASSERT_STATUS(mdc_bvh_collide(a, xa, a, xb, MDC_COLLIDE_ALL, r1, NULL), MDC_OK);
    ASSERT_STATUS(mdc_bvh_collide(b, xa, b, xb, MDC_COLLIDE_ALL, r2, NULL), MDC_OK);
    c1 = mdc_bvh_result_contacts(r1, &n1);
    c2 = mdc_bvh_result_contacts(r2, &n2);
    ASSERT_GE(n1, 1);
    ASSERT_EQ(n1, n2);
    ASSERT_EQ(memcmp(c1, c2, n1 * sizeof *c1), 0);
    mdc_bvh_result_free(r1);
    mdc_bvh_result_free(r2);
    mdc_bvh_free(a);
    mdc_bvh_free(b);
    mdc_mesh_free(m);
}

/* ---- bad input ------------------------------------------------------------------------- */

TEST(bad_input)
{
    mdc_mesh *m = shape_mesh("jack4", 300), *m2 = shape_mesh("hand", 300), *empty = NULL;
    mdc_decomp *d2 = NULL, *d_early = NULL;
    mdc_bvh *a = NULL, *k = NULL, *out = (mdc_bvh *)&out;
    mdc_bvh_result *res = NULL;
    mdc_bvh_params p;
    mdc_diag dg;
    double x[12];
    ASSERT_TRUE(m && m2);
    ASSERT_STATUS(mdc_decompose(m2, NULL, &d2, NULL), MDC_OK);
    a = build(m, NULL, MDC_BV_OBB, MDC_BVH_TOP_DOWN, 1);
    k = build(m, NULL, MDC_BV_KDOP18, MDC_BVH_TOP_DOWN, 1);
    ASSERT_TRUE(a && k);
    ASSERT_STATUS(mdc_bvh_result_create(NULL, &res), MDC_OK);

    /* transforms */
    memcpy(x, identity_x, sizeof x);
    x[5] = NAN;
    ASSERT_STATUS(mdc_bvh_collide(a, identity_x, a, x, MDC_COLLIDE_FIRST, res, &dg), MDC_ERROR_NON_FINITE);
    ASSERT_TRUE(strstr(dg.message, "xform_b") != NULL);
    memcpy(x, identity_x, sizeof x);
    x[3] = INFINITY;
    ASSERT_STATUS(mdc_bvh_collide(a, x, a, identity_x, MDC_COLLIDE_FIRST, res, &dg), MDC_ERROR_NON_FINITE);
    ASSERT_TRUE(strstr(dg.message, "xform_a") != NULL);
    memcpy(x, identity_x, sizeof x);
    x[0] = 2.0; /* a scale */
    ASSERT_STATUS(mdc_bvh_collide(a, identity_x, a, x, MDC_COLLIDE_ALL, res, &dg), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_TRUE(strstr(dg.message, "orthonormal") != NULL);
    memcpy(x, identity_x, sizeof x);
    x[1] = 0.01; /* a shear */
    ASSERT_STATUS(mdc_bvh_collide(a, identity_x, a, x, MDC_COLLIDE_ALL, res, &dg), MDC_ERROR_INVALID_ARGUMENT);
    memcpy(x, identity_x, sizeof x);
    x[10] = -1.0; /* a mirror */
    ASSERT_STATUS(mdc_bvh_collide(a, identity_x, a, x, MDC_COLLIDE_ALL, res, &dg), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_TRUE(strstr(dg.message, "reflection") != NULL);
    memcpy(x, identity_x, sizeof x);
    x[7] = 1e200;
    ASSERT_STATUS(mdc_bvh_collide(a, identity_x, a, x, MDC_COLLIDE_ALL, res, &dg), MDC_ERROR_UNSUPPORTED);
    /* a rotation off by 1e-9, as a scenario file prints them, is accepted */
    memcpy(x, identity_x, sizeof x);
    x[0] = 1.0 + 1e-9;
    ASSERT_STATUS(mdc_bvh_collide(a, identity_x, a, x, MDC_COLLIDE_FIRST, res, &dg), MDC_OK);
    ASSERT_STATUS(mdc_bvh_collide(a, identity_x, k, identity_x, MDC_COLLIDE_FIRST, res, &dg),
                  MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_bvh_collide(a, identity_x, a, identity_x, (mdc_collide_mode)7, res, &dg),
                  MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_bvh_collide(a, identity_x, a, identity_x, MDC_COLLIDE_FIRST, NULL, &dg),
                  MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_bvh_collide(NULL, identity_x, a, identity_x, MDC_COLLIDE_FIRST, res, &dg),
                  MDC_ERROR_INVALID_ARGUMENT);
    {
        size_t n = 99;
        ASSERT_TRUE(mdc_bvh_result_contacts(res, &n) == NULL);
        ASSERT_EQ(n, 0); /* a failed query leaves no contacts */
    }

    /* builds */
    ASSERT_STATUS(mdc_bvh_build(NULL, NULL, NULL, &out, &dg), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_bvh_build(m, NULL, NULL, NULL, &dg), MDC_ERROR_INVALID_ARGUMENT);
    MDC_BVH_PARAMS_INIT(&p);
    p.top = MDC_BVH_COMPONENTS;
    ASSERT_STATUS(mdc_bvh_build(m, NULL, &p, &out, &dg), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_TRUE(strstr(dg.message, "decomposition") != NULL);
    ASSERT_STATUS(mdc_bvh_build(m, d2, &p, &out, &dg), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_TRUE(strstr(dg.message, "another mesh") != NULL);
    {
        mdc_decomp_params dp;
        MDC_DECOMP_PARAMS_INIT(&dp);
        dp.last_stage = MDC_STAGE_BRANCHES;
        ASSERT_STATUS(mdc_decompose(m, &dp, &d_early, NULL), MDC_OK);
        ASSERT_STATUS(mdc_bvh_build(m, d_early, &p, &out, &dg), MDC_ERROR_INVALID_ARGUMENT);
        ASSERT_TRUE(strstr(dg.message, "before its components") != NULL);
    }
    MDC_BVH_PARAMS_INIT(&p);
    p.kind = (mdc_bv_kind)9;
    ASSERT_STATUS(mdc_bvh_build(m, NULL, &p, &out, &dg), MDC_ERROR_INVALID_ARGUMENT);
    MDC_BVH_PARAMS_INIT(&p);
    p.top = (mdc_bvh_top)5;
    ASSERT_STATUS(mdc_bvh_build(m, NULL, &p, &out, &dg), MDC_ERROR_INVALID_ARGUMENT);
    MDC_BVH_PARAMS_INIT(&p);
    p.leaf_size = 0;
    ASSERT_STATUS(mdc_bvh_build(m, NULL, &p, &out, &dg), MDC_ERROR_INVALID_ARGUMENT);
    p.leaf_size = 65;
    ASSERT_STATUS(mdc_bvh_build(m, NULL, &p, &out, &dg), MDC_ERROR_INVALID_ARGUMENT);
    MDC_BVH_PARAMS_INIT(&p);
    p.struct_size = sizeof p + 8;
    ASSERT_STATUS(mdc_bvh_build(m, NULL, &p, &out, &dg), MDC_ERROR_STRUCT_SIZE);
    {
        /* a mesh whose triangles the cleanup drops, all of them */
        static const double v[9] = {0, 0, 0, 1, 0, 0, 2, 0, 0};
        static const uint32_t t[3] = {0, 1, 2};
        ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 3, 0, t, 1, NULL, &empty, NULL), MDC_OK);
        ASSERT_EQ(mdc_mesh_triangle_count(empty), 0);
        ASSERT_STATUS(mdc_bvh_build(empty, NULL, NULL, &out, &dg), MDC_ERROR_EMPTY_MESH);
        ASSERT_TRUE(dg.message[0] != 0);
    }
    {
        /* coordinates the exact test cannot take */
        static const double v[9] = {0, 0, 0, 1e120, 0, 0, 0, 1, 0};
        static const uint32_t t[3] = {0, 1, 2};
        mdc_mesh *huge = NULL;
        mdc_mesh_params mp;
        MDC_MESH_PARAMS_INIT(&mp);
        mp.cleanup = 0;
        ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 3, 0, t, 1, &mp, &huge, NULL), MDC_OK);
        ASSERT_STATUS(mdc_bvh_build(huge, NULL, NULL, &out, &dg), MDC_ERROR_UNSUPPORTED);
        ASSERT_EQ(dg.face, 0);
        mdc_mesh_free(huge);
    }
    ASSERT_TRUE(out == (mdc_bvh *)&out); /* never set on failure */
    {
        mdc_bvh_stats s;
        s.struct_size = sizeof s + 1;
        ASSERT_STATUS(mdc_bvh_get_stats(a, &s), MDC_ERROR_STRUCT_SIZE);
        ASSERT_STATUS(mdc_bvh_get_stats(NULL, &s), MDC_ERROR_INVALID_ARGUMENT);
    }
    mdc_bvh_free(NULL);
    mdc_bvh_result_free(NULL);
    mdc_bvh_result_free(res);
    mdc_bvh_free(a);
    mdc_bvh_free(k);
    mdc_decomp_free(d2);
    mdc_decomp_free(d_early);
    mdc_mesh_free(empty);
    mdc_mesh_free(m);
    mdc_mesh_free(m2);
}

/* ---- allocation failure ------------------------------------------------------------------ */

TEST(allocation_failure_at_every_allocation)
{
    mdc_mesh *m = shape_mesh("jack4", 300);
    mdc_decomp *d = NULL;
    ASSERT_TRUE(m != NULL);
    ASSERT_STATUS(mdc_decompose(m, NULL, &d, NULL), MDC_OK);
    for (int k = 0; k < 3; ++k)
        for (int top = 0; top < 2; ++top) {
            long n;
            for (n = 0; n < 1000; ++n) {
                test_alloc ta;
                mdc_allocator al = test_alloc_make(&ta, n);
                mdc_bvh_params p;
                mdc_bvh *h = NULL;
                mdc_status s;
                MDC_BVH_PARAMS_INIT(&p);
                p.allocator = &al;
                p.kind = kinds[k];
                p.top = top ? MDC_BVH_COMPONENTS : MDC_BVH_TOP_DOWN;
                s = mdc_bvh_build(m, d, &p, &h, NULL);
                if (s == MDC_OK) {
                    ASSERT_TRUE(h != NULL);
                    mdc_bvh_free(h);
                    ASSERT_EQ(ta.live, 0);
                    break;
                }
                ASSERT_STATUS(s, MDC_ERROR_OUT_OF_MEMORY);
                ASSERT_TRUE(h == NULL);
                ASSERT_EQ(ta.live, 0);
            }
            ASSERT_LE(3, n); /* the build does allocate */
            ASSERT_TRUE(n < 1000);
        }
    {
        /* a result buffer that cannot grow: the query fails cleanly, and
         * succeeds once it can */
        mdc_bvh *h = build(m, NULL, MDC_BV_OBB, MDC_BVH_TOP_DOWN, 1);
        int done = 0;
        ASSERT_TRUE(h != NULL);
        for (long n = 0; n < 100 && !done; ++n) {
            test_alloc ta;
            mdc_allocator al = test_alloc_make(&ta, n);
            mdc_bvh_result *r = NULL;
            mdc_status s = mdc_bvh_result_create(&al, &r);
            if (s == MDC_OK) {
                size_t c;
                s = mdc_bvh_collide(h, identity_x, h, identity_x, MDC_COLLIDE_ALL, r, NULL);
                mdc_bvh_result_contacts(r, &c);
                if (s == MDC_OK) {
                    ASSERT_GE(c, mdc_mesh_triangle_count(m));
                    done = 1;
                } else {
                    ASSERT_STATUS(s, MDC_ERROR_OUT_OF_MEMORY);
                    ASSERT_EQ(c, 0);
                }
                mdc_bvh_result_free(r);
            } else {
                ASSERT_STATUS(s, MDC_ERROR_OUT_OF_MEMORY);
            }
            ASSERT_EQ(ta.live, 0);
        }
        ASSERT_TRUE(done);
        mdc_bvh_free(h);
    }
    mdc_decomp_free(d);
    mdc_mesh_free(m);
}

int main(void)
{
    RUN(tritri_hand_made_cases);
    RUN(orient_is_exact_where_floating_point_is_not);
    RUN(tritri_against_integer_sat);
    RUN(queries_match_brute_force_on_soups);
    RUN(guided_queries_match_brute_force);
    RUN(scenario_steps_match_brute_force);
    RUN(kdop_volume_matches_monte_carlo);
    RUN(stats_and_guided_volumes);
    RUN(deterministic_contacts);
    RUN(bad_input);
    RUN(allocation_failure_at_every_allocation);
    return TEST_FINISH();
}
