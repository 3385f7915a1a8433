/* Segmentation metrics: hand-derived values on tiny meshes, invariances,
 * errors, allocation failure, and agreement with the benchmark's values on
 * the PSB meshes of the shared data folder. */
#include "meshdecomp/meshdecomp.h"
#include "test.h"

#include <stddef.h>

#define TOL 1e-12

/* ---- meshes ------------------------------------------------------------- */

/* The regular octahedron with vertices at +-1 on the axes:
 *   0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z.
 * Face o (0..7) is the octant with sx < 0 when bit 0 of o is set, sy < 0
 * for bit 1, sz < 0 for bit 2. Every face is an equilateral triangle of
 * side sqrt(2), so all areas are equal (sqrt(3)/2) and every face centroid
 * (+-1, +-1, +-1)/3 lies at sqrt(3)/3 from the centre: the mean radius is
 * exactly 1/sqrt(3). Every edge has length sqrt(2) and every vertex is
 * adjacent to the four vertices other than its opposite. */
static const double octa_v[6 * 3] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};

static void octa_faces(uint32_t *t)
{
    for (uint32_t o = 0; o < 8; ++o) {
        uint32_t x = (o & 1) ? 1 : 0, y = (o & 2) ? 3 : 2, z = (o & 4) ? 5 : 4;
        int odd = ((o & 1) + ((o >> 1) & 1) + ((o >> 2) & 1)) & 1;
        t[3 * o] = x;
        t[3 * o + 1] = odd ? z : y; /* outward orientation */
        t[3 * o + 2] = odd ? y : z;
    }
}

static mdc_mesh *make_mesh(const double *v, size_t nv, const uint32_t *t, size_t nf, int cleanup,
                           const mdc_allocator *al)
{
    mdc_mesh_params p;
    mdc_mesh *m = NULL;
    MDC_MESH_PARAMS_INIT(&p);
    p.cleanup = cleanup;
    p.allocator = al;
    if (mdc_mesh_create(v, MDC_FLOAT64, nv, 0, t, nf, &p, &m, NULL) != MDC_OK) return NULL;
    return m;
}

static mdc_mesh *make_octa(void)
{
    uint32_t t[8 * 3];
    octa_faces(t);
    return make_mesh(octa_v, 6, t, 8, 1, NULL);
}

/* A strip of two rectangles in the plane z = 0, the second twice as wide:
 *   v3(0,1) v4(1,1)         v5(3,1)
 *   v0(0,0) v1(1,0)         v2(3,0)
 * t0 = (0,1,4) and t1 = (0,4,3) have area 1/2, t2 = (1,2,5) and
 * t3 = (1,5,4) have area 1; total area 3. Interior edges: 0-4 (t0|t1),
 * 1-4 (t0|t3), 1-5 (t2|t3). */
static const double strip_v[6 * 3] = {0, 0, 0, 1, 0, 0, 3, 0, 0, 0, 1, 0, 1, 1, 0, 3, 1, 0};
static const uint32_t strip_t[4 * 3] = {0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4};

static mdc_mesh *make_strip(void) { return make_mesh(strip_v, 6, strip_t, 4, 1, NULL); }

/* A square grid of n x n unit cells, two triangles each, with a bump so
 * that it is not flat (edge lengths then vary). */
static mdc_mesh *make_grid(uint32_t n, const mdc_allocator *al)
{
    size_t nv = (size_t)(n + 1) * (n + 1), nf = (size_t)2 * n * n;
    double *v = (double *)malloc(nv * 3 * sizeof(double));
    uint32_t *t = (uint32_t *)malloc(nf * 3 * sizeof(uint32_t));
    mdc_mesh *m;
    for (uint32_t j = 0; j <= n; ++j)
        for (uint32_t i = 0; i <= n; ++i) {
            double *p = v + 3 * ((size_t)j * (n + 1) + i);
            p[0] = i;
            p[1] = j;
            p[2] = 0.1 * (double)((i * 7 + j * 3) % 5);
        }
    for (uint32_t j = 0; j < n; ++j)
        for (uint32_t i = 0; i < n; ++i) {
            uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
            uint32_t *q = t + 6 * ((size_t)j * n + i);
            q[0] = a, q[1] = b, q[2] = c, q[3] = a, q[4] = c, q[5] = d;
        }
    m = make_mesh(v, nv, t, nf, 0, al);
    free(v);
    free(t);
    return m;
}

static uint64_t lcg(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return *s >> 33;
}

static mdc_seg_metrics cmp(const mdc_mesh *m, const uint32_t *test, const uint32_t *ref)
{
    mdc_seg_metrics r;
    mdc_status s;
    memset(&r, 0xab, sizeof r);
    r.struct_size = sizeof r;
    s = mdc_seg_compare(m, test, ref, &r, NULL);
    if (s != MDC_OK) r.rand_index = -1.0; /* makes the caller's asserts fail */
    return r;
}

#define ASSERT_ALL_ZERO(r)                   \
    do {                                     \
        ASSERT_NEAR((r).rand_index, 0, 0);   \
        ASSERT_NEAR((r).hamming, 0, 0);      \
        ASSERT_NEAR((r).hamming_rm, 0, 0);   \
        ASSERT_NEAR((r).hamming_rf, 0, 0);   \
        ASSERT_NEAR((r).gce, 0, 0);          \
        ASSERT_NEAR((r).lce, 0, 0);          \
    } while (0)

/* Labels of the octahedron's faces. */
static const uint32_t octa_top[8] = {0, 0, 0, 0, 1, 1, 1, 1};   /* by sz */
static const uint32_t octa_xhalf[8] = {0, 1, 0, 1, 0, 1, 0, 1}; /* by sx */
static const uint32_t octa_check[8] = {0, 1, 1, 0, 1, 0, 0, 1}; /* parity */
static const uint32_t octa_one[8] = {5, 5, 5, 5, 5, 5, 5, 5};

/* ---- hand-derived cases --------------------------------------------------- */

TEST(identical_labelings_score_zero)
{
    mdc_mesh *m = make_octa();
    mdc_seg_metrics r;
    ASSERT_TRUE(m != NULL);
    r = cmp(m, octa_top, octa_top);
    ASSERT_ALL_ZERO(r);
    /* the cuts coincide: every cut vertex is at distance 0 from the other cut */
    ASSERT_NEAR(r.cut_discrepancy, 0, 0);
    ASSERT_EQ(r.test_segments, 2);
    ASSERT_EQ(r.ref_segments, 2);
    r = cmp(m, octa_check, octa_check);
    ASSERT_ALL_ZERO(r);
    ASSERT_NEAR(r.cut_discrepancy, 0, 0);
    ASSERT_EQ(r.test_segments, 2);
    mdc_mesh_free(m);
}

TEST(renamed_labels_score_zero)
{
    /* the top/bottom split with other names, including the extremes of uint32 */
    static const uint32_t a[8] = {UINT32_MAX, UINT32_MAX, UINT32_MAX, UINT32_MAX, 0, 0, 0, 0};
    static const uint32_t b[8] = {7, 7, 7, 7, 0x80000000u, 0x80000000u, 0x80000000u, 0x80000000u};
    mdc_mesh *m = make_octa();
    mdc_seg_metrics r;
    ASSERT_TRUE(m != NULL);
    r = cmp(m, a, octa_top);
    ASSERT_ALL_ZERO(r);
    ASSERT_NEAR(r.cut_discrepancy, 0, 0);
    r = cmp(m, a, b);
    ASSERT_ALL_ZERO(r);
    ASSERT_EQ(r.test_segments, 2);
    mdc_mesh_free(m);
}

TEST(one_segment_against_two_halves)
{
    /* test: one segment; ref: top (faces 0-3) and bottom (4-7). N = 8, 28 pairs.
     * RI: test joins all 28 pairs, ref joins 2 C(4,2) = 12, both join the 12:
     *     (28 + 12 - 2 * 12) / 28 = 16/28 = 4/7.
     * Rm: each ref half's best test segment covers it: 0.
     * Rf: the one test segment (area 8a) overlaps its best half by 4a: 1/2.
     * HD = 1/4. GCE = LCE = 0 (one segment is a trivial case).
     * CD: the test has no cut: undefined (NaN). */
    mdc_mesh *m = make_octa();
    mdc_seg_metrics r;
    ASSERT_TRUE(m != NULL);
    r = cmp(m, octa_one, octa_top);
    ASSERT_NEAR(r.rand_index, 4.0 / 7.0, TOL);
    ASSERT_NEAR(r.hamming_rm, 0.0, TOL);
    ASSERT_NEAR(r.hamming_rf, 0.5, TOL);
    ASSERT_NEAR(r.hamming, 0.25, TOL);
    ASSERT_NEAR(r.gce, 0, 0);
    ASSERT_NEAR(r.lce, 0, 0);
    ASSERT_TRUE(isnan(r.cut_discrepancy));
    ASSERT_EQ(r.test_segments, 1);
    ASSERT_EQ(r.ref_segments, 2);
    /* swapped: Rm and Rf trade places, the rest is symmetric */
    r = cmp(m, octa_top, octa_one);
    ASSERT_NEAR(r.rand_index, 4.0 / 7.0, TOL);
    ASSERT_NEAR(r.hamming_rm, 0.5, TOL);
    ASSERT_NEAR(r.hamming_rf, 0.0, TOL);
    ASSERT_TRUE(isnan(r.cut_discrepancy));
    mdc_mesh_free(m);
}

TEST(crossing_halves)
{
    /* test: top/bottom (by sz); ref: by sx. Every (sz, sx) overlap holds 2 faces.
     * RI = (12 + 12 - 2 * 4 C(2,2)) / 28 = 16/28 = 4/7.
     * Rm = Rf = sum over the 2 segments of (4 - 2) faces / 8 = 1/2; HD = 1/2.
     * E12 = E21 = 1 - 2/4 = 1/2 on every face: GCE = LCE = 1/2.
     * CD: test cut = equator {0,1,2,3}, ref cut = {2,3,4,5}. Test's cut to the
     * ref's: 0 for 2 and 3, sqrt(2) for 0 and 1 (one edge to 2); the ref's to
     * the test's: 0 for 2 and 3, sqrt(2) for 4 and 5. Pooled mean
     * 4 sqrt(2) / 8 = sqrt(2)/2; divided by the mean radius 1/sqrt(3):
     * CD = sqrt(6)/2. */
    mdc_mesh *m = make_octa();
    mdc_seg_metrics r;
    ASSERT_TRUE(m != NULL);
    r = cmp(m, octa_top, octa_xhalf);
    ASSERT_NEAR(r.rand_index, 4.0 / 7.0, TOL);
    ASSERT_NEAR(r.hamming_rm, 0.5, TOL);
    ASSERT_NEAR(r.hamming_rf, 0.5, TOL);
    ASSERT_NEAR(r.hamming, 0.5, TOL);
    ASSERT_NEAR(r.gce, 0.5, TOL);
    ASSERT_NEAR(r.lce, 0.5, TOL);
    ASSERT_NEAR(r.cut_discrepancy, sqrt(6.0) / 2.0, TOL);
    mdc_mesh_free(m);
}

TEST(checkerboard)
{
    /* Faces across an edge differ in one sign, so parity labels cut all 12
     * edges and every vertex is a cut vertex. Against top/bottom each
     * (parity, sz) overlap holds 2 faces: RI = 4/7, Rm = Rf = HD = 1/2,
     * GCE = LCE = 1/2 as for crossing halves.
     * CD: the checkerboard's 6 cut vertices to the equator {0,1,2,3}: 0 for
     * those four, sqrt(2) for the poles 4 and 5; the equator to the
     * checkerboard's cut: 0. (2 sqrt(2) / 10) * sqrt(3) = sqrt(6)/5. */
    mdc_mesh *m = make_octa();
    mdc_seg_metrics r;
    ASSERT_TRUE(m != NULL);
    r = cmp(m, octa_check, octa_top);
    ASSERT_NEAR(r.rand_index, 4.0 / 7.0, TOL);
    ASSERT_NEAR(r.hamming, 0.5, TOL);
    ASSERT_NEAR(r.gce, 0.5, TOL);
    ASSERT_NEAR(r.lce, 0.5, TOL);
    ASSERT_NEAR(r.cut_discrepancy, sqrt(6.0) / 5.0, TOL);
    mdc_mesh_free(m);
}

TEST(labels_are_not_components)
{
    /* Label 0 = faces with sx == sz: octants {0,2} and {5,7}, two edge-connected
     * pairs that only touch at the vertices +-y: one label, two pieces.
     * ref: 0 for {0,2}, 1 for {5,7}, 2 for the other four faces.
     * The test has 2 segments (not 3). Pairs: test 2 C(4,2) = 12, ref
     * 1 + 1 + 6 = 8, overlaps C(2,2) + C(2,2) + C(4,2) = 8:
     * RI = (12 + 8 - 16) / 28 = 1/7.
     * Rm: every ref segment lies inside one test segment: 0.
     * Rf: test segment 0 (4 faces) overlaps its best ref segment by 2: 2/8.
     * E21 = 0 everywhere (ref refines test): GCE = LCE = 0. */
    static const uint32_t test[8] = {0, 1, 0, 1, 1, 0, 1, 0};
    static const uint32_t ref[8] = {0, 2, 0, 2, 2, 1, 2, 1};
    mdc_mesh *m = make_octa();
    mdc_seg_metrics r;
    ASSERT_TRUE(m != NULL);
    r = cmp(m, test, ref);
    ASSERT_EQ(r.test_segments, 2);
    ASSERT_EQ(r.ref_segments, 3);
    ASSERT_NEAR(r.rand_index, 1.0 / 7.0, TOL);
    ASSERT_NEAR(r.hamming_rm, 0.0, TOL);
    ASSERT_NEAR(r.hamming_rf, 0.25, TOL);
    ASSERT_NEAR(r.gce, 0.0, TOL);
    ASSERT_NEAR(r.lce, 0.0, TOL);
    mdc_mesh_free(m);
}

TEST(hamming_is_area_weighted_and_asymmetric)
{
    /* strip: t0, t1 area 1/2; t2, t3 area 1; A = 3.
     * test {t0}, {t1}, {t2,t3}; ref {t0,t1}, {t2,t3}: the test refines the ref.
     * Rm: ref {t0,t1} (area 1) keeps its best overlap 1/2, loses 1/2; ref
     *     {t2,t3} loses nothing: Rm = (1/2) / 3 = 1/6 (by face counts it
     *     would be 1/4).
     * Rf: every test segment lies in one ref segment: 0. HD = 1/12.
     * RI over faces: 6 pairs; test joins 1, ref 2, both 1: (1 + 2 - 2)/6 = 1/6.
     * GCE = LCE = 0 (a refinement). */
    static const uint32_t test[4] = {0, 1, 2, 2};
    static const uint32_t ref[4] = {0, 0, 1, 1};
    mdc_mesh *m = make_strip();
    mdc_seg_metrics r;
    ASSERT_TRUE(m != NULL);
    r = cmp(m, test, ref);
    ASSERT_NEAR(r.hamming_rm, 1.0 / 6.0, TOL);
    ASSERT_NEAR(r.hamming_rf, 0.0, TOL);
    ASSERT_NEAR(r.hamming, 1.0 / 12.0, TOL);
    ASSERT_NEAR(r.rand_index, 1.0 / 6.0, TOL);
    ASSERT_NEAR(r.gce, 0.0, TOL);
    ASSERT_NEAR(r.lce, 0.0, TOL);
    r = cmp(m, ref, test);
    ASSERT_NEAR(r.hamming_rm, 0.0, TOL);
    ASSERT_NEAR(r.hamming_rf, 1.0 / 6.0, TOL);
    mdc_mesh_free(m);
}

TEST(consistency_errors_differ)
{
    /* strip, test A = {t0,t1,t2}, B = {t3}; ref C = {t0,t1}, D = {t2,t3}.
     * Overlaps: (A,C) 2 faces, (A,D) 1, (B,D) 1.
     * E12 = 1 - n/|A or B|: 1/3, 2/3, 0;  E21 = 1 - n/|C or D|: 0, 1/2, 1/2.
     * sum E12 = 2/3 + 2/3 + 0 = 4/3; sum E21 = 0 + 1/2 + 1/2 = 1.
     * GCE = min(4/3, 1) / 4 = 1/4; LCE = (2*0 + 1/2 + 0) / 4 = 1/8.
     * RI = (C(3,2) + 2 C(2,2) - 2 C(2,2)) / 6 = 3/6 = 1/2.
     * Hamming (areas (A,C) 1, (A,D) 1, (B,D) 1): Rm = (0 + (2 - 1)) / 3 = 1/3,
     * Rf = ((2 - 1) + 0) / 3 = 1/3.
     * CD: test cuts 1-4 (t0|t3) and 1-5 (t2|t3): vertices {1,4,5}; ref cuts
     * 1-4 only: {1,4}; the distance of 5 to {1,4} is the edge 5-4 of length 2,
     * all others 0: CD = (2/5) / R, with R the strip's mean radius. */
    static const uint32_t test[4] = {0, 0, 0, 1};
    static const uint32_t ref[4] = {0, 0, 1, 1};
    mdc_mesh *m = make_strip();
    mdc_seg_metrics r;
    double R;
    ASSERT_TRUE(m != NULL);
    r = cmp(m, test, ref);
    ASSERT_NEAR(r.gce, 0.25, TOL);
    ASSERT_NEAR(r.lce, 0.125, TOL);
    ASSERT_NEAR(r.rand_index, 0.5, TOL);
    ASSERT_NEAR(r.hamming_rm, 1.0 / 3.0, TOL);
    ASSERT_NEAR(r.hamming_rf, 1.0 / 3.0, TOL);
    {
        /* R by hand: centroids t0 (2/3,1/3), t1 (1/3,2/3), t2 (7/3,1/3),
         * t3 (5/3,2/3); areas 1/2, 1/2, 1, 1; area-weighted centre
         * ((1/3 + 1/6 + 7/3 + 5/3)/3, (1/6 + 1/3 + 1/3 + 2/3)/3) = (3/2, 1/2). */
        const double c[4][2] = {{2.0 / 3, 1.0 / 3}, {1.0 / 3, 2.0 / 3}, {7.0 / 3, 1.0 / 3}, {5.0 / 3, 2.0 / 3}};
        const double a[4] = {0.5, 0.5, 1, 1};
        R = 0;
        for (int i = 0; i < 4; ++i) R += a[i] * hypot(c[i][0] - 1.5, c[i][1] - 0.5);
        R /= 3.0;
    }
    ASSERT_NEAR(r.cut_discrepancy, 0.4 / R, TOL);
    mdc_mesh_free(m);
}

TEST(cut_discrepancy_nan_when_unreachable)
{
    /* two separate squares; the test cuts only the first, the ref only the
     * second: no path joins the cuts. */
    static const double v[8 * 3] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,
                                    5, 0, 0, 6, 0, 0, 6, 1, 0, 5, 1, 0};
    static const uint32_t t[4 * 3] = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
    static const uint32_t test[4] = {0, 1, 2, 2};
    static const uint32_t ref[4] = {0, 0, 1, 2};
    mdc_mesh *m = make_mesh(v, 8, t, 4, 1, NULL);
    mdc_seg_metrics r;
    ASSERT_TRUE(m != NULL);
    r = cmp(m, test, ref);
    ASSERT_TRUE(isnan(r.cut_discrepancy));
    ASSERT_TRUE(r.rand_index > 0);
    /* both cut the first square: defined again */
    r = cmp(m, test, test);
    ASSERT_NEAR(r.cut_discrepancy, 0, 0);
    mdc_mesh_free(m);
}

TEST(labels_follow_input_faces_through_cleanup)
{
    /* The octahedron with a duplicate of face 0 appended (face 8) and a
     * degenerate face (face 9): cleanup drops them, so whatever labels they
     * carry, the result is the clean octahedron's. */
    uint32_t t[10 * 3];
    uint32_t test[10], ref[10];
    mdc_mesh *m, *clean = make_octa();
    mdc_seg_metrics a, b;
    octa_faces(t);
    t[24] = t[0], t[25] = t[1], t[26] = t[2];
    t[27] = 0, t[28] = 0, t[29] = 4;
    m = make_mesh(octa_v, 6, t, 10, 1, NULL);
    ASSERT_TRUE(m != NULL && clean != NULL);
    ASSERT_EQ(mdc_mesh_triangle_count(m), 8);
    memcpy(test, octa_top, sizeof octa_top);
    memcpy(ref, octa_xhalf, sizeof octa_xhalf);
    test[8] = 99, test[9] = 98, ref[8] = 97, ref[9] = 1;
    a = cmp(m, test, ref);
    b = cmp(clean, octa_top, octa_xhalf);
    ASSERT_TRUE(memcmp(&a, &b, sizeof a) == 0);
    ASSERT_EQ(a.test_segments, 2);
    mdc_mesh_free(m);
    mdc_mesh_free(clean);
}

/* ---- invariances ---------------------------------------------------------- */

static void random_labels(uint32_t *l, size_t n, uint32_t k, uint64_t seed, uint32_t stripes)
{
    /* blocks of `stripes` consecutive faces share a label, so that there are
     * sizeable segments and long cuts, with random noise */
    for (size_t i = 0; i < n; ++i) {
        uint32_t base = (uint32_t)((i / stripes) % k);
        l[i] = (lcg(&seed) % 8 == 0) ? (uint32_t)(lcg(&seed) % k) : base;
    }
}

TEST(symmetry_and_renaming)
{
    enum { G = 24 };
    const size_t n = 2 * G * G;
    mdc_mesh *m = make_grid(G, NULL);
    uint32_t *a = (uint32_t *)malloc(n * sizeof(uint32_t)), *b = (uint32_t *)malloc(n * sizeof(uint32_t));
    uint32_t *pa = (uint32_t *)malloc(n * sizeof(uint32_t));
    mdc_seg_metrics ab, ba, pab;
    ASSERT_TRUE(m != NULL && a && b && pa);
    random_labels(a, n, 5, 1, 100);
    random_labels(b, n, 7, 2, 70);
    /* a bijection of uint32 (odd multiplier) renames every label */
    for (size_t i = 0; i < n; ++i) pa[i] = a[i] * 2654435761u + 12345u;
    ab = cmp(m, a, b);
    ba = cmp(m, b, a);
    pab = cmp(m, pa, b);
    ASSERT_TRUE(ab.rand_index > 0.05 && ab.gce > 0.01 && ab.cut_discrepancy > 0.0);
    /* RI and CD are symmetric exactly (integer counts; two sums added) */
    ASSERT_TRUE(ab.rand_index == ba.rand_index);
    ASSERT_TRUE(ab.cut_discrepancy == ba.cut_discrepancy);
    /* Rm and Rf trade places exactly: the same overlaps in the same order */
    ASSERT_TRUE(ab.hamming_rm == ba.hamming_rf);
    ASSERT_TRUE(ab.hamming_rf == ba.hamming_rm);
    ASSERT_TRUE(ab.hamming_rm != ab.hamming_rf);
    ASSERT_NEAR(ab.gce, ba.gce, 1e-14);
    ASSERT_NEAR(ab.lce, ba.lce, 1e-14);
    ASSERT_EQ(ab.test_segments, ba.ref_segments);
    /* segments are numbered by first appearance: renaming changes no bit */
    ASSERT_TRUE(memcmp(&ab, &pab, sizeof ab) == 0);
    /* and every metric lies in its range */
    ASSERT_TRUE(ab.rand_index <= 1 && ab.hamming <= 1 && ab.lce <= ab.gce && ab.gce <= 1);
    free(a);
    free(b);
    free(pa);
    mdc_mesh_free(m);
}

TEST(deterministic_run_to_run)
{
    enum { G = 16 };
    const size_t n = 2 * G * G;
    mdc_mesh *m = make_grid(G, NULL);
    uint32_t *a = (uint32_t *)malloc(n * sizeof(uint32_t)), *b = (uint32_t *)malloc(n * sizeof(uint32_t));
    mdc_seg_metrics r1, r2;
    ASSERT_TRUE(m != NULL && a && b);
    random_labels(a, n, 4, 11, 30);
    random_labels(b, n, 6, 12, 50);
    r1 = cmp(m, a, b);
    for (int i = 0; i < 3; ++i) {
        r2 = cmp(m, a, b);
        ASSERT_TRUE(memcmp(&r1, &r2, sizeof r1) == 0);
    }
    free(a);
    free(b);
    mdc_mesh_free(m);
}

TEST(compare_many_matches_single_and_means)
{
    const uint32_t *refs[4] = {octa_xhalf, octa_one, octa_check, octa_top};
    mdc_seg_metrics per[4], mean;
    mdc_mesh *m = make_octa();
    ASSERT_TRUE(m != NULL);
    for (int i = 0; i < 4; ++i) per[i].struct_size = sizeof per[i];
    mean.struct_size = sizeof mean;
    ASSERT_STATUS(mdc_seg_compare_many(m, octa_top, refs, 4, per, &mean, NULL), MDC_OK);
    for (int i = 0; i < 4; ++i) {
        mdc_seg_metrics one = cmp(m, octa_top, refs[i]);
        ASSERT_TRUE(memcmp(&one, &per[i], sizeof one) == 0);
    }
    /* RI: 4/7, 4/7, 4/7, 0 -> 3/7. CD over the three defined (the one-segment
     * ref has no cut): (sqrt(6)/2 + sqrt(6)/5 + 0) / 3 = 7 sqrt(6) / 30. */
    ASSERT_NEAR(mean.rand_index, 3.0 / 7.0, TOL);
    ASSERT_NEAR(mean.cut_discrepancy, 7.0 * sqrt(6.0) / 30.0, TOL);
    /* Rm against the one-segment ref is 1/2 (its one segment keeps half),
     * Rf is 0 (each test half lies inside it), as in one_segment_... swapped */
    ASSERT_NEAR(mean.hamming_rm, (0.5 + 0.5 + 0.5 + 0.0) / 4, TOL);
    ASSERT_NEAR(mean.hamming_rf, (0.5 + 0.0 + 0.5 + 0.0) / 4, TOL);
    ASSERT_NEAR(mean.gce, (0.5 + 0 + 0.5 + 0) / 4, TOL);
    ASSERT_EQ(mean.test_segments, 2);
    ASSERT_EQ(mean.ref_segments, 2); /* (2 + 1 + 2 + 2) / 4 rounded */
    /* mean only */
    ASSERT_STATUS(mdc_seg_compare_many(m, octa_top, refs, 2, NULL, &mean, NULL), MDC_OK);
    ASSERT_NEAR(mean.cut_discrepancy, sqrt(6.0) / 2.0, TOL);
    /* no reference with a cut: NaN */
    refs[0] = octa_one;
    ASSERT_STATUS(mdc_seg_compare_many(m, octa_top, refs, 2, NULL, &mean, NULL), MDC_OK);
    ASSERT_TRUE(isnan(mean.cut_discrepancy));
    mdc_mesh_free(m);
}

/* ---- errors and struct versions ------------------------------------------ */

TEST(errors)
{
    mdc_mesh *m = make_octa(), *empty;
    mdc_seg_metrics r, per[2];
    const uint32_t *refs[2] = {octa_top, NULL};
    mdc_diag d;
    ASSERT_TRUE(m != NULL);
    memset(&r, 0x5a, sizeof r);
    r.struct_size = sizeof r;
    ASSERT_STATUS(mdc_seg_compare(NULL, octa_top, octa_top, &r, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_EQ(d.status, MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_TRUE(d.message[0] != '\0');
    ASSERT_STATUS(mdc_seg_compare(m, NULL, octa_top, &r, NULL), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_seg_compare(m, octa_top, NULL, &r, NULL), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_seg_compare(m, octa_top, octa_top, NULL, NULL), MDC_ERROR_INVALID_ARGUMENT);
    r.struct_size = 0;
    ASSERT_STATUS(mdc_seg_compare(m, octa_top, octa_top, &r, &d), MDC_ERROR_STRUCT_SIZE);
    r.struct_size = sizeof r + 8;
    ASSERT_STATUS(mdc_seg_compare(m, octa_top, octa_top, &r, NULL), MDC_ERROR_STRUCT_SIZE);
    /* failures leave the output untouched */
    ASSERT_EQ(r.struct_size, sizeof r + 8);
    ASSERT_EQ(r.test_segments, 0x5a5a5a5a);
    r.struct_size = sizeof r;

    ASSERT_STATUS(mdc_seg_compare_many(m, octa_top, refs, 0, &r, NULL, NULL), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_seg_compare_many(m, octa_top, NULL, 1, &r, NULL, NULL), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_seg_compare_many(m, octa_top, refs, 2, NULL, &r, NULL), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_seg_compare_many(m, octa_top, refs, 1, NULL, NULL, NULL), MDC_ERROR_INVALID_ARGUMENT);
    refs[1] = octa_xhalf;
    per[0].struct_size = sizeof per[0];
    per[1].struct_size = 0; /* forgotten */
    ASSERT_STATUS(mdc_seg_compare_many(m, octa_top, refs, 2, per, NULL, &d), MDC_ERROR_STRUCT_SIZE);
    per[1].struct_size = sizeof per[1];
    ASSERT_STATUS(mdc_seg_compare_many(m, octa_top, refs, 2, per, NULL, &d), MDC_OK);
    ASSERT_EQ(d.status, MDC_OK);

    /* a mesh whose every triangle cleanup dropped */
    {
        double v[6 * 3];
        uint32_t t[8 * 3];
        for (int i = 0; i < 18; ++i) v[i] = 2.5;
        octa_faces(t);
        empty = make_mesh(v, 6, t, 8, 1, NULL);
        ASSERT_TRUE(empty != NULL);
        ASSERT_EQ(mdc_mesh_triangle_count(empty), 0);
        ASSERT_STATUS(mdc_seg_compare(empty, octa_top, octa_top, &r, NULL), MDC_ERROR_EMPTY_MESH);
        mdc_mesh_free(empty);
    }
    mdc_mesh_free(m);
}

/* What a caller built against a header whose struct ended after `hamming`
 * would pass: the library writes only those fields and honours the
 * caller's array stride. */
typedef struct old_metrics {
    size_t struct_size;
    double rand_index;
    double hamming;
} old_metrics;

TEST(older_smaller_struct)
{
    const uint32_t *refs[2] = {octa_xhalf, octa_top};
    old_metrics old[3];
    mdc_mesh *m = make_octa();
    ASSERT_TRUE(m != NULL);
    ASSERT_EQ(sizeof(old_metrics), offsetof(mdc_seg_metrics, hamming_rm));
    memset(old, 0x77, sizeof old);
    old[0].struct_size = old[1].struct_size = sizeof(old_metrics);
    ASSERT_STATUS(mdc_seg_compare_many(m, octa_top, refs, 2, (mdc_seg_metrics *)(void *)old,
                                       NULL, NULL),
                  MDC_OK);
    ASSERT_NEAR(old[0].rand_index, 4.0 / 7.0, TOL);
    ASSERT_NEAR(old[0].hamming, 0.5, TOL);
    ASSERT_NEAR(old[1].rand_index, 0.0, 0);
    ASSERT_EQ(old[1].struct_size, sizeof(old_metrics));
    /* nothing written past the caller's two structs */
    for (size_t i = 0; i < sizeof old[2]; ++i) ASSERT_EQ(((const unsigned char *)&old[2])[i], 0x77);
    mdc_mesh_free(m);
}

TEST(allocation_failure_loop)
{
    enum { G = 6 };
    const size_t n = 2 * G * G;
    uint32_t a[2 * G * G], b[2 * G * G], c[2 * G * G];
    const uint32_t *refs[2] = {b, c};
    mdc_seg_metrics want[2], got[2], mean;
    test_alloc ta;
    mdc_allocator al = test_alloc_make(&ta, -1);
    mdc_mesh *m = make_grid(G, &al);
    long k;
    ASSERT_TRUE(m != NULL);
    random_labels(a, n, 3, 5, 10);
    random_labels(b, n, 4, 6, 12);
    random_labels(c, n, 2, 7, 20);
    want[0].struct_size = want[1].struct_size = sizeof want[0];
    mean.struct_size = sizeof mean;
    ASSERT_STATUS(mdc_seg_compare_many(m, a, refs, 2, want, &mean, NULL), MDC_OK);
    for (k = 0;; ++k) {
        long live = ta.live;
        mdc_status st;
        ta.fail_at = k;
        ta.count = 0;
        memset(got, 0, sizeof got);
        got[0].struct_size = got[1].struct_size = sizeof got[0];
        st = mdc_seg_compare_many(m, a, refs, 2, got, &mean, NULL);
        ASSERT_EQ(ta.live, live);
        if (st == MDC_OK) {
            ASSERT_TRUE(memcmp(got, want, sizeof got) == 0);
            break;
        }
        ASSERT_STATUS(st, MDC_ERROR_OUT_OF_MEMORY);
        /* nothing written on failure */
        ASSERT_EQ(got[0].test_segments, 0);
    }
    ASSERT_TRUE(k > 10);
    ta.fail_at = -1;
    mdc_mesh_free(m);
    ASSERT_EQ(ta.live, 0);
}

/* ---- the PSB meshes: agreement with the benchmark's evaluator -------------- */

/* The shared meshes with cleanup off, so that triangle i is line i of the
 * .seg files. */
static mdc_mesh *load_obj(const char *path)
{
    mdc_mesh_params p;
    mdc_mesh *m = NULL;
    MDC_MESH_PARAMS_INIT(&p);
    p.cleanup = 0;
    if (mdc_mesh_read_file(path, MDC_FORMAT_AUTO, &p, &m, NULL) != MDC_OK) return NULL;
    return m;
}

/* n labels, or NULL; free with mdc_free(NULL, ...). */
static uint32_t *load_seg(const char *path, size_t n)
{
    uint32_t *l = NULL;
    size_t count = 0;
    if (mdc_seg_read_file(path, n, NULL, &l, &count, NULL) != MDC_OK) return NULL;
    return l;
}

/* Values from ../shared/tools/segeval (python3), which matches the
 * benchmark's evaluator; each row was computed by
 *   segeval --json psb_M.obj seg/psb_M/M_A.seg seg/psb_M/M_B.seg [...]
 * run in ../shared/data/meshes, and copied with %.17g. `refs` lists the
 * humans used as references; with several, the row is segeval's "mean". */
typedef struct psb_case {
    const char *mesh;
    int test;      /* human number, or -1 for the one-segment labeling */
    int refs[16];  /* human numbers, ended by -1 */
    double ri, hd, rm, rf, cd, gce, lce; /* cd NaN: segeval's null */
    int test_segments;
} psb_case;

static const psb_case psb_cases[] = {
    /* segeval --json psb_ant_81.obj seg/psb_ant_81/81_0.seg seg/psb_ant_81/81_1.seg */
    {"psb_ant_81", 0, {1, -1},
     0.0088309874855234168, 0.02189475167583543, 0.02189475167583543, 0.02189475167583543,
     0.035067729280498769, 0.039662654283068942, 0.024450619814449778, 11},
    /* segeval --json psb_bird_244.obj seg/psb_bird_244/244_0.seg seg/psb_bird_244/244_1.seg */
    {"psb_bird_244", 0, {1, -1},
     0.18356154528603211, 0.25050245613466032, 0.4302774610117473, 0.070727451257573348,
     0.39238572887018253, 0.10725471262359609, 0.095140671578072294, 9},
    /* segeval --json psb_plier_201.obj seg/psb_plier_201/201_0.seg seg/psb_plier_201/201_1.seg */
    {"psb_plier_201", 0, {1, -1},
     0.026716599589344841, 0.058345221052510964, 0.058345221052510964, 0.058345221052510964,
     0.076013247026073913, 0.082919880970815901, 0.055345805657280304, 5},
    /* segeval --json psb_table_141.obj seg/psb_table_141/141_0.seg seg/psb_table_141/141_1.seg */
    {"psb_table_141", 0, {1, -1},
     0.10363627245099409, 0.036659155755925821, 0.06451703633898323, 0.0088012751728684044,
     0.41998022709052207, 0.01647051586790875, 0.016155290815440416, 9},
    /* yes 0 | head -8970 > one.seg
     * segeval --json psb_plier_201.obj one.seg seg/psb_plier_201/201_{0..12}.seg  (mean) */
    {"psb_plier_201", -1, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, -1},
     0.74687340913722311, 0.33553618351462844, 0, 0.67107236702925688, NAN, 0, 0, 1},
    /* segeval --json psb_bird_244.obj seg/psb_bird_244/244_3.seg
     *         seg/psb_bird_244/244_{0,1,2,4,5,6,7,8,9,10,11,12,13}.seg  (mean) */
    {"psb_bird_244", 3, {0, 1, 2, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, -1},
     0.044222391880250109, 0.059338227747265132, 0.056881830842395523, 0.061794624652134734,
     0.086525451368120759, 0.048427169044527082, 0.029807611922468388, 0},
};

static const char *psb_number(const char *mesh)
{
    const char *u = strrchr(mesh, '_');
    return u ? u + 1 : mesh;
}

static uint32_t *load_human(const char *mesh, int k, size_t n)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/data/meshes/seg/%s/%s_%d.seg", MDC_TEST_SHARED_DIR, mesh,
             psb_number(mesh), k);
    return load_seg(path, n);
}

TEST(psb_agrees_with_segeval)
{
    char path[1024];
    int checked = 0;
    snprintf(path, sizeof path, "%s/data/meshes/psb_ant_81.obj", MDC_TEST_SHARED_DIR);
    {
        FILE *f = fopen(path, "rb");
        if (!f) {
            printf("  skip: %s is missing\n", path);
            return;
        }
        fclose(f);
    }
    for (size_t c = 0; c < sizeof psb_cases / sizeof psb_cases[0]; ++c) {
        const psb_case *pc = &psb_cases[c];
        mdc_mesh *m;
        uint32_t *test, *refs[16];
        const uint32_t *crefs[16];
        size_t n, nref = 0;
        mdc_seg_metrics mean;
        snprintf(path, sizeof path, "%s/data/meshes/%s.obj", MDC_TEST_SHARED_DIR, pc->mesh);
        m = load_obj(path);
        ASSERT_TRUE(m != NULL);
        n = mdc_mesh_input_face_count(m);
        ASSERT_EQ(mdc_mesh_triangle_count(m), n);
        if (pc->test >= 0) {
            test = load_human(pc->mesh, pc->test, n);
        } else {
            test = (uint32_t *)calloc(n, sizeof(uint32_t));
        }
        ASSERT_TRUE(test != NULL);
        while (pc->refs[nref] >= 0) {
            refs[nref] = load_human(pc->mesh, pc->refs[nref], n);
            ASSERT_TRUE(refs[nref] != NULL);
            crefs[nref] = refs[nref];
            ++nref;
        }
        mean.struct_size = sizeof mean;
        ASSERT_STATUS(mdc_seg_compare_many(m, test, crefs, nref, NULL, &mean, NULL), MDC_OK);
        ASSERT_NEAR(mean.rand_index, pc->ri, 1e-6);
        ASSERT_NEAR(mean.hamming, pc->hd, 1e-6);
        ASSERT_NEAR(mean.hamming_rm, pc->rm, 1e-6);
        ASSERT_NEAR(mean.hamming_rf, pc->rf, 1e-6);
        if (isnan(pc->cd)) ASSERT_TRUE(isnan(mean.cut_discrepancy));
        else ASSERT_NEAR(mean.cut_discrepancy, pc->cd, 1e-6);
        ASSERT_NEAR(mean.gce, pc->gce, 1e-6);
        ASSERT_NEAR(mean.lce, pc->lce, 1e-6);
        if (pc->test_segments) ASSERT_EQ(mean.test_segments, pc->test_segments);
        for (size_t r = 0; r < nref; ++r) mdc_free(NULL, refs[r]);
        if (pc->test >= 0) mdc_free(NULL, test);
        else free(test);
        mdc_mesh_free(m);
        ++checked;
    }
    ASSERT_EQ(checked, sizeof psb_cases / sizeof psb_cases[0]);
}

int main(void)
{
    RUN(identical_labelings_score_zero);
    RUN(renamed_labels_score_zero);
    RUN(one_segment_against_two_halves);
    RUN(crossing_halves);
    RUN(checkerboard);
    RUN(labels_are_not_components);
    RUN(hamming_is_area_weighted_and_asymmetric);
    RUN(consistency_errors_differ);
    RUN(cut_discrepancy_nan_when_unreachable);
    RUN(labels_follow_input_faces_through_cleanup);
    RUN(symmetry_and_renaming);
    RUN(deterministic_run_to_run);
    RUN(compare_many_matches_single_and_means);
    RUN(errors);
    RUN(older_smaller_struct);
    RUN(allocation_failure_loop);
    RUN(psb_agrees_with_segeval);
    return TEST_FINISH();
}
