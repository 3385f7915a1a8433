/* The mesh model: validation errors, welding, cleanup, adjacency, parts,
 * genus, the maps back to the input, and allocation failure. */
#include "meshdecomp/meshdecomp.h"
#include "meshdecomp/meshdecomp_experimental.h"
#include "test.h"

/* A unit cube: 8 vertices, 12 outward-facing triangles. */
static const double cube_v[8 * 3] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,
                                     0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
static const uint32_t cube_t[12 * 3] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                        1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};

static mdc_mesh *make(const double *v, size_t nv, const uint32_t *t, size_t nf, int cleanup,
                      mdc_status *st)
{
    mdc_mesh_params p;
    mdc_mesh *m = NULL;
    MDC_MESH_PARAMS_INIT(&p);
    p.cleanup = cleanup;
    *st = mdc_mesh_create(v, MDC_FLOAT64, nv, 0, t, nf, &p, &m, NULL);
    return m;
}

TEST(cube_is_closed_genus0)
{
    mdc_status st;
    mdc_mesh *m = make(cube_v, 8, cube_t, 12, 1, &st);
    mdc_mesh_stats s;
    mdc_part_info pi;
    ASSERT_STATUS(st, MDC_OK);
    s.struct_size = sizeof s;
    ASSERT_STATUS(mdc_mesh_get_stats(m, &s), MDC_OK);
    ASSERT_EQ(s.vertices, 8);
    ASSERT_EQ(s.faces, 12);
    ASSERT_EQ(s.edges, 18);
    ASSERT_EQ(s.boundary_edges, 0);
    ASSERT_EQ(s.nonmanifold_edges, 0);
    ASSERT_EQ(s.nonmanifold_vertices, 0);
    ASSERT_EQ(s.inconsistent_edges, 0);
    ASSERT_EQ(s.parts, 1);
    ASSERT_EQ(s.closed_parts, 1);
    pi.struct_size = sizeof pi;
    ASSERT_STATUS(mdc_mesh_get_part_info(m, 0, &pi), MDC_OK);
    ASSERT_EQ(pi.euler_characteristic, 2);
    ASSERT_EQ(pi.genus, 0);
    ASSERT_TRUE(pi.orientable);
    ASSERT_NEAR(pi.area, 6.0, 1e-12);
    ASSERT_NEAR(s.bbox_max[2], 1.0, 0);
    mdc_mesh_free(m);
}

TEST(errors_are_precise)
{
    mdc_status st;
    uint32_t bad[3] = {0, 1, 8};
    double nanv[9] = {0, 0, 0, 1, 0, 0, 0, NAN, 0};
    uint32_t t3[3] = {0, 1, 2};
    mdc_diag d;
    mdc_mesh *m = NULL;
    ASSERT_STATUS(mdc_mesh_create(cube_v, MDC_FLOAT64, 8, 0, bad, 1, NULL, &m, &d),
                  MDC_ERROR_INDEX_OUT_OF_RANGE);
    ASSERT_EQ(d.face, 0);
    ASSERT_TRUE(m == NULL);
    ASSERT_STATUS(mdc_mesh_create(nanv, MDC_FLOAT64, 3, 0, t3, 1, NULL, &m, &d), MDC_ERROR_NON_FINITE);
    ASSERT_STATUS(mdc_mesh_create(cube_v, MDC_FLOAT64, 8, 0, cube_t, 0, NULL, &m, &d), MDC_ERROR_EMPTY_MESH);
    ASSERT_STATUS(mdc_mesh_create(cube_v, MDC_FLOAT64, 8, 8, cube_t, 12, NULL, &m, &d),
                  MDC_ERROR_INVALID_ARGUMENT);
    {
        mdc_mesh_params p;
        MDC_MESH_PARAMS_INIT(&p);
        p.max_faces = 11;
        ASSERT_STATUS(mdc_mesh_create(cube_v, MDC_FLOAT64, 8, 0, cube_t, 12, &p, &m, &d),
                      MDC_ERROR_LIMIT_EXCEEDED);
        p.struct_size = sizeof p + 8;
        ASSERT_STATUS(mdc_mesh_create(cube_v, MDC_FLOAT64, 8, 0, cube_t, 12, &p, &m, &d),
                      MDC_ERROR_STRUCT_SIZE);
    }
    (void)st;
    ASSERT_TRUE(m == NULL);
}

TEST(weld_and_cleanup)
{
    /* the cube with each triangle given its own three vertices, slightly
     * displaced (1e-9), plus a duplicate, a reversed duplicate, a triangle
     * with a repeated vertex and a zero-area one */
    double v[12 * 3 * 3 + 3];
    uint32_t t[16 * 3];
    size_t nv = 0, nf = 0;
    mdc_status st;
    mdc_mesh *m;
    mdc_mesh_stats s;
    for (int f = 0; f < 12; ++f) {
        for (int k = 0; k < 3; ++k) {
            const double *p = cube_v + 3 * cube_t[3 * f + k];
            v[3 * nv] = p[0] + 1e-9 * (f % 3);
            v[3 * nv + 1] = p[1];
            v[3 * nv + 2] = p[2] - 1e-9 * (f % 2);
            t[3 * nf + k] = (uint32_t)nv++;
        }
        ++nf;
    }
    /* duplicate of face 0 and a reversed duplicate of face 1 */
    t[3 * nf] = t[0]; t[3 * nf + 1] = t[1]; t[3 * nf + 2] = t[2]; ++nf;
    t[3 * nf] = t[5]; t[3 * nf + 1] = t[4]; t[3 * nf + 2] = t[3]; ++nf;
    /* repeated vertex */
    t[3 * nf] = t[0]; t[3 * nf + 1] = t[0]; t[3 * nf + 2] = t[7]; ++nf;
    /* zero area: three collinear points, the third new */
    v[3 * nv] = 0.5; v[3 * nv + 1] = 0; v[3 * nv + 2] = 0;
    t[3 * nf] = t[0]; /* (0,0,0) */
    t[3 * nf + 1] = (uint32_t)nv++;
    t[3 * nf + 2] = t[2]; /* face 0 is (0,2,1): its third vertex is (1,0,0) */
    ++nf;
    m = make(v, nv, t, nf, 1, &st);
    ASSERT_STATUS(st, MDC_OK);
    s.struct_size = sizeof s;
    mdc_mesh_get_stats(m, &s);
    ASSERT_EQ(s.input_vertices, 37);
    ASSERT_EQ(s.input_faces, 16);
    ASSERT_EQ(s.vertices, 8);
    ASSERT_EQ(s.faces, 12);
    ASSERT_EQ(s.welded_vertices, 28);
    ASSERT_EQ(s.dropped_duplicate, 2);
    ASSERT_EQ(s.dropped_repeated_vertex, 1);
    ASSERT_EQ(s.dropped_zero_area, 1);
    ASSERT_EQ(s.unreferenced_vertices, 1);
    ASSERT_EQ(s.boundary_edges, 0);
    ASSERT_EQ(s.closed_parts, 1);
    {
        const uint32_t *fm = mdc_mesh_face_map(m), *ifm = mdc_mesh_input_face_map(m);
        for (int f = 0; f < 12; ++f) ASSERT_EQ(fm[f], f);
        ASSERT_EQ(ifm[12], 0);
        ASSERT_EQ(ifm[13], 1);
        ASSERT_TRUE(ifm[14] != MDC_MESH_NONE);
        ASSERT_TRUE(ifm[15] != MDC_MESH_NONE);
        ASSERT_EQ(mdc_mesh_vertex_map(m)[36], MDC_MESH_NONE);
    }
    mdc_mesh_free(m);
    /* without cleanup nothing is merged: 12 separate triangles + 4 */
    m = make(v, nv, t, nf, 0, &st);
    ASSERT_STATUS(st, MDC_OK);
    mdc_mesh_get_stats(m, &s);
    ASSERT_EQ(s.faces, 16);
    ASSERT_EQ(s.vertices, 37);
    mdc_mesh_free(m);
}

TEST(weld_tolerance_is_relative)
{
    /* two triangles sharing an edge whose copies are 1e-3 apart on a mesh
     * of diagonal ~1.7e6: welded at tolerance 1e-7 (0.17) */
    double s = 1e6;
    double v[] = {0, 0, 0, s, 0, 0, 0, s, 0, s + 1e-3, 0, 0, 0, s + 1e-3, 0, s, s, s};
    uint32_t t[] = {0, 1, 2, 4, 3, 5};
    mdc_status st;
    mdc_mesh *m = make(v, 6, t, 2, 1, &st);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_EQ(mdc_mesh_vertex_count(m), 4);
    ASSERT_EQ(mdc_mesh_edge_count(m), 5);
    mdc_mesh_free(m);
}

/* Unused vertices take no part in the weld and may lie anywhere finite:
 * their cells lie beyond the integers (fuzz_mesh_create found the weld
 * computing them, undefined behaviour that UBSan reports). Several of
 * them, interleaved with the used ones, at 1e300 of a unit triangle. */
TEST(weld_ignores_far_unused_vertices)
{
    double v[3 * 40];
    uint32_t t[3 * 4];
    mdc_status st;
    mdc_mesh *m;
    for (int i = 0; i < 40; ++i) {
        const int used = i % 10 == 0;
        v[3 * i] = used ? (double)(i / 10) : (i % 2 ? 1e300 : -1e300);
        v[3 * i + 1] = used ? (double)((i / 10) % 2) : 7e299;
        v[3 * i + 2] = used ? (double)(i / 20) : -3e300;
    }
    for (int k = 0; k < 4; ++k) {
        t[3 * k] = (uint32_t)(10 * k);
        t[3 * k + 1] = (uint32_t)(10 * ((k + 1) % 4));
        t[3 * k + 2] = (uint32_t)(10 * ((k + 2) % 4));
    }
    m = make(v, 40, t, 4, 1, &st);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_EQ(mdc_mesh_triangle_count(m), 4);
    mdc_mesh_free(m);
}

TEST(nonmanifold_and_pinched)
{
    /* three triangles on one edge (0,1); and a bowtie at vertex 5 */
    double v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1,
                  5, 0, 0, 6, 0, 0, 6, 1, 0, 4, 0, 0, 4, -1, 0};
    uint32_t t[] = {0, 1, 2, 1, 0, 3, 0, 1, 4, 5, 6, 7, 5, 8, 9};
    mdc_status st;
    mdc_mesh_stats s;
    mdc_mesh *m = make(v, 10, t, 5, 1, &st);
    ASSERT_STATUS(st, MDC_OK);
    s.struct_size = sizeof s;
    mdc_mesh_get_stats(m, &s);
    ASSERT_EQ(s.nonmanifold_edges, 1);
    ASSERT_EQ(s.nonmanifold_vertices, 1);
    ASSERT_EQ(s.parts, 2);
    ASSERT_EQ(s.closed_parts, 0);
    mdc_mesh_free(m);
}

TEST(torus_genus1)
{
    /* a 6x4 quad torus */
    enum { U = 6, V = 4 };
    double v[U * V * 3];
    uint32_t t[U * V * 6];
    size_t nf = 0;
    mdc_status st;
    mdc_mesh *m;
    mdc_part_info pi;
    for (int i = 0; i < U; ++i)
        for (int j = 0; j < V; ++j) {
            double a = 2 * 3.14159265358979 * i / U, b = 2 * 3.14159265358979 * j / V;
            double r = 2 + 0.5 * cos(b);
            v[3 * (i * V + j)] = r * cos(a);
            v[3 * (i * V + j) + 1] = r * sin(a);
            v[3 * (i * V + j) + 2] = 0.5 * sin(b);
        }
    for (int i = 0; i < U; ++i)
        for (int j = 0; j < V; ++j) {
            uint32_t a = (uint32_t)(i * V + j), b = (uint32_t)(((i + 1) % U) * V + j);
            uint32_t c = (uint32_t)(((i + 1) % U) * V + (j + 1) % V), d = (uint32_t)(i * V + (j + 1) % V);
            t[3 * nf] = a; t[3 * nf + 1] = b; t[3 * nf + 2] = c; ++nf;
            t[3 * nf] = a; t[3 * nf + 1] = c; t[3 * nf + 2] = d; ++nf;
        }
    m = make(v, U * V, t, nf, 1, &st);
    ASSERT_STATUS(st, MDC_OK);
    pi.struct_size = sizeof pi;
    mdc_mesh_get_part_info(m, 0, &pi);
    ASSERT_EQ(pi.euler_characteristic, 0);
    ASSERT_EQ(pi.genus, 1);
    ASSERT_TRUE(pi.closed);
    mdc_mesh_free(m);
}

TEST(inconsistent_orientation_is_reported)
{
    uint32_t t[12 * 3];
    mdc_status st;
    mdc_mesh_stats s;
    mdc_mesh *m;
    mdc_part_info pi;
    memcpy(t, cube_t, sizeof t);
    /* flip triangle 0 */
    t[1] = cube_t[2];
    t[2] = cube_t[1];
    m = make(cube_v, 8, t, 12, 1, &st);
    ASSERT_STATUS(st, MDC_OK);
    s.struct_size = sizeof s;
    mdc_mesh_get_stats(m, &s);
    ASSERT_EQ(s.inconsistent_edges, 3);
    pi.struct_size = sizeof pi;
    mdc_mesh_get_part_info(m, 0, &pi);
    ASSERT_TRUE(pi.orientable); /* it can be oriented, it just is not */
    mdc_mesh_free(m);
}

TEST(float_input_with_stride)
{
    float v[8 * 4];
    mdc_mesh *m = NULL;
    for (int i = 0; i < 8; ++i) {
        for (int k = 0; k < 3; ++k) v[4 * i + k] = (float)cube_v[3 * i + k];
        v[4 * i + 3] = -1.0f;
    }
    ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT32, 8, 4 * sizeof(float), cube_t, 12, NULL, &m, NULL), MDC_OK);
    ASSERT_EQ(mdc_mesh_vertex_count(m), 8);
    ASSERT_NEAR(mdc_mesh_positions(m)[3 * 6 + 2], 1.0, 0);
    mdc_mesh_free(m);
}

TEST(all_coincident_vertices)
{
    double v[8 * 3];
    mdc_status st;
    mdc_mesh *m;
    for (int i = 0; i < 24; ++i) v[i] = 3.25;
    m = make(v, 8, cube_t, 12, 1, &st);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_EQ(mdc_mesh_triangle_count(m), 0);
    ASSERT_EQ(mdc_mesh_input_face_count(m), 12);
    for (int f = 0; f < 12; ++f) ASSERT_EQ(mdc_mesh_input_face_map(m)[f], MDC_MESH_NONE);
    mdc_mesh_free(m);
}

/* The adjacency agrees with itself: every corner edge joins that corner's
 * two vertices and lists the triangle, every edge lists exactly the
 * triangles that use it, once each, in increasing order; the vertex lists
 * likewise. */
static int adjacency_consistent(const mdc_mesh *m)
{
    const size_t nf = mdc_mesh_triangle_count(m), nv = mdc_mesh_vertex_count(m), ne = mdc_mesh_edge_count(m);
    const uint32_t *tri = mdc_mesh_triangles(m), *fe = mdc_mesh_triangle_edges(m), *ev = mdc_mesh_edges(m);
    const uint32_t *eoff, *et = mdc_mesh_edge_triangles(m, &eoff);
    size_t uses = 0;
    if (eoff[0] != 0) return 0;
    for (size_t e = 0; e < ne; ++e) {
        if (ev[2 * e] > ev[2 * e + 1] || ev[2 * e + 1] >= nv) return 0;
        if (eoff[e + 1] <= eoff[e]) return 0; /* an edge no triangle uses */
        for (uint32_t i = eoff[e]; i < eoff[e + 1]; ++i) {
            uint32_t t = et[i];
            int found = 0;
            if (t >= nf || (i > eoff[e] && et[i - 1] >= t)) return 0;
            for (int k = 0; k < 3; ++k) found |= fe[3 * t + k] == e;
            if (!found) return 0;
        }
    }
    for (size_t t = 0; t < nf; ++t)
        for (int k = 0; k < 3; ++k) {
            uint32_t e = fe[3 * t + k], a = tri[3 * t + k], b = tri[3 * t + (k + 1) % 3], found = 0;
            if (e >= ne) return 0;
            if (!((ev[2 * e] == a && ev[2 * e + 1] == b) || (ev[2 * e] == b && ev[2 * e + 1] == a))) return 0;
            for (uint32_t i = eoff[e]; i < eoff[e + 1]; ++i) found |= et[i] == t;
            if (!found) return 0;
            /* count each distinct edge of the triangle once */
            if ((k > 0 && fe[3 * t] == e) || (k > 1 && fe[3 * t + 1] == e)) continue;
            ++uses;
        }
    return uses == eoff[ne];
}

TEST(adjacency_with_repeated_vertices)
{
    /* cleanup off keeps triangles with a repeated vertex, duplicates and a
     * triangle of one vertex; the adjacency must still be exact */
    static const double v[5 * 3] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
    static const uint32_t t[11 * 3] = {0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2, 0, 0, 1, 1, 1, 0,
                                       2, 2, 2, 0, 1, 2, 4, 4, 3, 3, 4, 3, 1, 2, 4};
    mdc_status st;
    mdc_mesh *m = make(v, 5, t, 11, 0, &st);
    mdc_mesh_stats s;
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_TRUE(adjacency_consistent(m));
    s.struct_size = sizeof s;
    ASSERT_STATUS(mdc_mesh_get_stats(m, &s), MDC_OK);
    ASSERT_EQ(s.faces, 11);
    mdc_mesh_free(m);
    /* and on ordinary meshes */
    m = make(cube_v, 8, cube_t, 12, 1, &st);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_TRUE(adjacency_consistent(m));
    mdc_mesh_free(m);
}

TEST(allocation_failure_loop)
{
    long n;
    for (n = 0;; ++n) {
        test_alloc ta;
        mdc_allocator a = test_alloc_make(&ta, n);
        mdc_mesh_params p;
        mdc_mesh *m = NULL;
        mdc_status st;
        MDC_MESH_PARAMS_INIT(&p);
        p.allocator = &a;
        st = mdc_mesh_create(cube_v, MDC_FLOAT64, 8, 0, cube_t, 12, &p, &m, NULL);
        if (st == MDC_OK) {
            mdc_mesh_free(m);
            ASSERT_EQ(ta.live, 0);
            break;
        }
        ASSERT_STATUS(st, MDC_ERROR_OUT_OF_MEMORY);
        ASSERT_TRUE(m == NULL);
        ASSERT_EQ(ta.live, 0);
    }
    ASSERT_TRUE(n > 5);
}

int main(void)
{
    RUN(cube_is_closed_genus0);
    RUN(errors_are_precise);
    RUN(weld_and_cleanup);
    RUN(weld_tolerance_is_relative);
    RUN(nonmanifold_and_pinched);
    RUN(torus_genus1);
    RUN(inconsistent_orientation_is_reported);
    RUN(float_input_with_stride);
    RUN(all_coincident_vertices);
    RUN(weld_ignores_far_unused_vertices);
    RUN(adjacency_with_repeated_vertices);
    RUN(allocation_failure_loop);
    return TEST_FINISH();
}
