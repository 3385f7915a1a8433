/* Skeleton stages: length-ordered contraction (Appendix A of the paper
 * rebuilt), ATL invariants, the skeletal tree and branch peeling. */
#include "meshdecomp/meshdecomp.h"
#include "meshdecomp/meshdecomp_experimental.h"
#include "test.h"

#include "contract.h"
#include "skeleton.h"

/* ---- Appendix A ------------------------------------------------------------
 * The appendix's figure is lost; its text survives: five triangles 0..4,
 * contracted in the order (v5,v6)->v9, (v2,v3)->v10, (v4,v7)->v11,
 * (v8,v9)->v12, with ATL(8,9)={2}, ATL(2,9)={3} after (b), ATL(9,10)={3,4}
 * after (c), ATL(9,11)={0} after (d), and skeletal edges v9v10 and v11v12
 * with ATL(11,12)={0,1,2} after (e). Section 5 adds that triangles
 * v5v6v8 and v5v2v6 share (v5,v6) and go to v12 and v9, giving the virtual
 * edge (v12,v9).
 *
 * What the text fixes: triangle 2 = (5,6,8) and triangle 3 = (5,2,6);
 * triangle 4 holds 2, 3 and one of 5/6 (it dies with (2,3) onto (9,10));
 * triangle 0 holds 4, 7 and one of 5/6 (it dies with (4,7) onto (9,11));
 * triangle 1 holds 8, one of 5/6 and one of 4/7 (it dies with (8,9)).
 * What the figure left open, chosen here: 4 = (2,3,5), 0 = (6,4,7),
 * 1 = (6,8,4), and the coordinates below, picked so that the four
 * contractions come in the appendix's order (edge lengths 0.3, 0.6, 0.9 and
 * then |v8 v9| = 1.2 < |v9 v11| = 1.35). Five triangles in a disk need only
 * seven vertices: v0 and v1 belong to no numbered triangle, so they stay as
 * unused vertices here (the mesh is built without cleanup to keep the
 * paper's vertex numbers). */
static const double app_v[9 * 3] = {
    -2.0, 2.0, 0,  /* v0, unused */
    2.0, 2.0, 0,   /* v1, unused */
    -1.0, -0.2, 0, /* v2 */
    -1.0, 0.4, 0,  /* v3 */
    1.5, 0.5, 0,   /* v4 */
    0.0, 0.0, 0,   /* v5 */
    0.3, 0.0, 0,   /* v6 */
    1.5, -0.4, 0,  /* v7 */
    0.15, 1.2, 0,  /* v8 */
};
static const uint32_t app_t[5 * 3] = {
    6, 4, 7, /* 0 */
    6, 8, 4, /* 1 */
    5, 6, 8, /* 2 */
    5, 2, 6, /* 3 */
    2, 3, 5, /* 4 */
};

static int near2(const double *p, double x, double y) { return fabs(p[0] - x) < 1e-12 && fabs(p[1] - y) < 1e-12; }

/* index of the skeleton vertex at (x, y), or -1 */
static int find_vertex(const mdc_decomp *d, double x, double y)
{
    const double *p = mdc_skeleton_positions(d);
    for (size_t i = 0; i < mdc_skeleton_vertex_count(d); ++i)
        if (near2(p + 3 * i, x, y)) return (int)i;
    return -1;
}

TEST(appendix_a)
{
    mdc_mesh_params mp;
    mdc_decomp_params dp;
    mdc_mesh *m = NULL;
    mdc_decomp *d = NULL;
    const uint32_t *ev, *atl, *off;
    const uint8_t *kind;
    int v9, v10, v11, v12;
    MDC_MESH_PARAMS_INIT(&mp);
    mp.cleanup = 0;
    ASSERT_STATUS(mdc_mesh_create(app_v, MDC_FLOAT64, 9, 0, app_t, 5, &mp, &m, NULL), MDC_OK);
    MDC_DECOMP_PARAMS_INIT(&dp);
    dp.last_stage = MDC_STAGE_BRANCHES;
    ASSERT_STATUS(mdc_decompose(m, &dp, &d, NULL), MDC_OK);
    /* v9 = mid(v5,v6), v10 = mid(v2,v3), v11 = mid(v4,v7), v12 = mid(v8,v9) */
    v9 = find_vertex(d, 0.15, 0.0);
    v10 = find_vertex(d, -1.0, 0.1);
    v11 = find_vertex(d, 1.5, 0.05);
    v12 = find_vertex(d, 0.15, 0.6);
    ASSERT_TRUE(v9 >= 0 && v10 >= 0 && v11 >= 0 && v12 >= 0);
    ASSERT_EQ(mdc_skeleton_vertex_count(d), 4);
    ASSERT_EQ(mdc_skeleton_edge_count(d), 3);
    ev = mdc_skeleton_edges(d);
    kind = mdc_skeleton_edge_kinds(d);
    atl = mdc_skeleton_atl(d, &off);
    /* skeletal v9v10 with ATL {3,4}, then v11v12 with {0,1,2}, then the
     * virtual edge (v12, v9) */
    ASSERT_EQ(kind[0], MDC_SKELETON_EDGE_SKELETAL);
    ASSERT_TRUE(((int)ev[0] == v9 && (int)ev[1] == v10) || ((int)ev[0] == v10 && (int)ev[1] == v9));
    ASSERT_EQ(off[1] - off[0], 2);
    ASSERT_EQ(atl[off[0]], 3);
    ASSERT_EQ(atl[off[0] + 1], 4);
    ASSERT_EQ(kind[1], MDC_SKELETON_EDGE_SKELETAL);
    ASSERT_TRUE(((int)ev[2] == v11 && (int)ev[3] == v12) || ((int)ev[2] == v12 && (int)ev[3] == v11));
    ASSERT_EQ(off[2] - off[1], 3);
    ASSERT_EQ(atl[off[1]], 0);
    ASSERT_EQ(atl[off[1] + 1], 1);
    ASSERT_EQ(atl[off[1] + 2], 2);
    ASSERT_EQ(kind[2], MDC_SKELETON_EDGE_VIRTUAL);
    ASSERT_TRUE(((int)ev[4] == v12 && (int)ev[5] == v9) || ((int)ev[4] == v9 && (int)ev[5] == v12));
    ASSERT_EQ(off[3] - off[2], 0);
    /* the skeletal tree is the path v10 - v9 - v12 - v11: one branch */
    {
        const uint8_t *tr = mdc_skeleton_tree_edges(d);
        mdc_branch_info bi;
        ASSERT_TRUE(tr[0] && tr[1] && tr[2]);
        /* a path: one branch, and its twin from the other leaf */
        ASSERT_EQ(mdc_decomp_branch_count(d), 2);
        bi.struct_size = sizeof bi;
        ASSERT_STATUS(mdc_decomp_get_branch(d, 0, &bi), MDC_OK);
        ASSERT_EQ(bi.edge_count, 3);
        ASSERT_TRUE(((int)bi.leaf == v10 && (int)bi.end == v11) || ((int)bi.leaf == v11 && (int)bi.end == v10));
        /* area of all five triangles */
        ASSERT_TRUE(bi.weight > 0.0);
    }
    mdc_decomp_free(d);
    mdc_mesh_free(m);
}

/* ---- invariants ---------------------------------------------------------- */

/* Checks on a finished skeleton: every kept triangle in exactly one ATL,
 * tree edges form one tree per mesh part (connected, acyclic), skeleton
 * vertices inside the bounding box, branches cover the tree once. Returns
 * a description of the first failure, or NULL. */
static const char *check_invariants(const mdc_mesh *m, const mdc_decomp *d)
{
    static char msg[256]; /* test-only; the tests run on one thread */
    size_t nf = mdc_mesh_triangle_count(m), nin = mdc_mesh_input_face_count(m);
    size_t nn = mdc_skeleton_vertex_count(d), ne = mdc_skeleton_edge_count(d);
    const uint32_t *off, *atl = mdc_skeleton_atl(d, &off), *ev = mdc_skeleton_edges(d);
    const uint32_t *fm = mdc_mesh_face_map(m), *vpart = mdc_skeleton_vertex_parts(d);
    const uint8_t *tr = mdc_skeleton_tree_edges(d);
    const double *sp = mdc_skeleton_positions(d);
    mdc_mesh_stats st;
    unsigned char *count = (unsigned char *)calloc(nin ? nin : 1, 1);
    uint32_t *uf = (uint32_t *)malloc((nn ? nn : 1) * sizeof(uint32_t));
    size_t tree_edges = 0, roots = 0;
    const char *fail = NULL;
    st.struct_size = sizeof st;
    mdc_mesh_get_stats(m, &st);
    for (size_t e = 0; e < ne; ++e)
        for (uint32_t i = off[e]; i < off[e + 1]; ++i)
            if (count[atl[i]]++ > 0) {
                snprintf(msg, sizeof msg, "input face %u in two ATLs", atl[i]);
                fail = msg;
                goto out;
            }
    for (size_t t = 0; t < nf; ++t)
        if (count[fm[t]] != 1) {
            snprintf(msg, sizeof msg, "kept triangle %zu (input %u) in %d ATLs", t, fm[t], count[fm[t]]);
            fail = msg;
            goto out;
        }
    for (size_t i = 0; i < nn; ++i)
        for (int k = 0; k < 3; ++k) {
            double span = st.bbox_max[k] - st.bbox_min[k], tol = 1e-9 * (span > 0 ? span : 1);
            if (sp[3 * i + k] < st.bbox_min[k] - tol || sp[3 * i + k] > st.bbox_max[k] + tol) {
                snprintf(msg, sizeof msg, "skeleton vertex %zu outside the bounding box", i);
                fail = msg;
                goto out;
            }
        }
    /* acyclic: union-find never joins an already joined pair */
    for (size_t i = 0; i < nn; ++i) uf[i] = (uint32_t)i;
    for (size_t e = 0; e < ne; ++e) {
        uint32_t a, b;
        if (!tr[e]) continue;
        ++tree_edges;
        a = ev[2 * e];
        b = ev[2 * e + 1];
        if (vpart[a] != vpart[b]) {
            fail = "a tree edge joins two mesh parts";
            goto out;
        }
        while (uf[a] != a) a = uf[a];
        while (uf[b] != b) b = uf[b];
        if (a == b) {
            fail = "the tree has a cycle";
            goto out;
        }
        uf[a] = b;
    }
    /* connected per part: exactly one root per part that has skeleton */
    {
        size_t np = mdc_mesh_part_count(m);
        unsigned char *seen = (unsigned char *)calloc(np ? np : 1, 1);
        for (size_t i = 0; i < nn; ++i)
            if (uf[i] == i) {
                ++roots;
                if (seen[vpart[i]]++) {
                    free(seen);
                    snprintf(msg, sizeof msg, "part %u has two skeletal trees", vpart[i]);
                    fail = msg;
                    goto out;
                }
            }
        free(seen);
        if (nn && tree_edges + roots != nn) {
            fail = "tree edge count does not match a forest";
            goto out;
        }
    }
    /* branches cover every tree edge exactly once */
    {
        const uint32_t *boff, *be = mdc_decomp_branch_edges(d, &boff);
        size_t nb = mdc_decomp_branch_count(d), total = 0;
        unsigned char *used = (unsigned char *)calloc(ne ? ne : 1, 1);
        for (size_t b = 0; b < nb; ++b) {
            mdc_branch_info bi;
            bi.struct_size = sizeof bi;
            mdc_decomp_get_branch(d, b, &bi);
            if (bi.twin != MDC_MESH_NONE) {
                /* the same chain from its other leaf */
                uint32_t tw = bi.twin, n1 = boff[b + 1] - boff[b];
                if (tw >= b || boff[tw + 1] - boff[tw] != n1) {
                    free(used);
                    fail = "a twin branch does not mirror an earlier branch";
                    goto out;
                }
                for (uint32_t i = 0; i < n1; ++i)
                    if (be[boff[b] + i] != be[boff[tw + 1] - 1 - i]) {
                        free(used);
                        fail = "a twin branch is not its twin reversed";
                        goto out;
                    }
                continue;
            }
            for (uint32_t i = boff[b]; i < boff[b + 1]; ++i) {
                if (!tr[be[i]] || used[be[i]]++) {
                    free(used);
                    fail = "a branch edge is not a tree edge or is in two branches";
                    goto out;
                }
                ++total;
            }
        }
        free(used);
        if (total != tree_edges) {
            fail = "branches do not cover the tree";
            goto out;
        }
    }
out:
    free(count);
    free(uf);
    return fail;
}

static mdc_decomp *skeletonize(const mdc_mesh *m)
{
    mdc_decomp_params dp;
    mdc_decomp *d = NULL;
    MDC_DECOMP_PARAMS_INIT(&dp);
    dp.last_stage = MDC_STAGE_BRANCHES;
    if (mdc_decompose(m, &dp, &d, NULL) != MDC_OK) return NULL;
    return d;
}

TEST(invariants_on_appendix_and_cube)
{
    static const double cube_v[8 * 3] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,
                                         0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    static const uint32_t cube_t[12 * 3] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                            1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
    mdc_mesh *m = NULL;
    mdc_decomp *d;
    const char *why;
    ASSERT_STATUS(mdc_mesh_create(cube_v, MDC_FLOAT64, 8, 0, cube_t, 12, NULL, &m, NULL), MDC_OK);
    d = skeletonize(m);
    ASSERT_TRUE(d != NULL);
    why = check_invariants(m, d);
    if (why) printf("  %s\n", why);
    ASSERT_TRUE(why == NULL);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
}

TEST(invariants_with_repeated_vertices)
{
    /* cleanup 0 keeps triangles with a repeated vertex: next to a cube, one
     * of only its own vertices far away, and a chain of two reaching out
     * from the cube. Every kept triangle still lies in exactly one ATL, and
     * the whole pipeline runs. */
    static const double v[11 * 3] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1,
                                      1, 1, 1, 0, 1, 1, 5, 5, 5, 2, 2, 2, 3, 3, 3};
    static const uint32_t t[17 * 3] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                       1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7,
                                       0, 0, 1, 8, 8, 8, 6, 6, 9, 9, 10, 10, 2, 2, 2};
    mdc_mesh_params mp;
    mdc_mesh *m = NULL;
    mdc_decomp *d;
    const char *why;
    MDC_MESH_PARAMS_INIT(&mp);
    mp.cleanup = 0;
    ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 11, 0, t, 17, &mp, &m, NULL), MDC_OK);
    ASSERT_EQ(mdc_mesh_triangle_count(m), 17);
    d = skeletonize(m);
    ASSERT_TRUE(d != NULL);
    why = check_invariants(m, d);
    if (why) printf("  %s\n", why);
    ASSERT_TRUE(why == NULL);
    mdc_decomp_free(d);
    ASSERT_STATUS(mdc_decompose(m, NULL, &d, NULL), MDC_OK);
    for (int f = 0; f < 17; ++f) ASSERT_TRUE(mdc_decomp_face_labels(d)[f] < mdc_decomp_component_count(d));
    mdc_decomp_free(d);
    mdc_mesh_free(m);
}

TEST(deterministic)
{
    /* two runs on the same mesh give the same skeleton, bit for bit */
    mdc_mesh *m = NULL;
    mdc_decomp *a, *b;
    ASSERT_STATUS(mdc_mesh_create(app_v, MDC_FLOAT64, 9, 0, app_t, 5, NULL, &m, NULL), MDC_OK);
    a = skeletonize(m);
    b = skeletonize(m);
    ASSERT_TRUE(a && b);
    ASSERT_EQ(mdc_skeleton_vertex_count(a), mdc_skeleton_vertex_count(b));
    ASSERT_TRUE(memcmp(mdc_skeleton_positions(a), mdc_skeleton_positions(b),
                       3 * sizeof(double) * mdc_skeleton_vertex_count(a)) == 0);
    ASSERT_TRUE(memcmp(mdc_skeleton_edges(a), mdc_skeleton_edges(b),
                       2 * sizeof(uint32_t) * mdc_skeleton_edge_count(a)) == 0);
    mdc_decomp_free(a);
    mdc_decomp_free(b);
    mdc_mesh_free(m);
}


/* ---- synthetic shapes and real meshes -------------------------------------- */

static mdc_mesh *shape_mesh(const char *name, uint64_t faces, uint64_t seed, mdc_shape **keep)
{
    mdc_shape_params sp;
    mdc_shape *sh = NULL;
    mdc_mesh *m = NULL;
    MDC_SHAPE_PARAMS_INIT(&sp);
    sp.target_faces = faces;
    sp.seed = seed;
    if (mdc_shape_generate(name, &sp, &sh, NULL) != MDC_OK) return NULL;
    if (mdc_mesh_create(sh->positions, MDC_FLOAT64, sh->vertex_count, 0, sh->triangles,
                        sh->triangle_count, NULL, &m, NULL) != MDC_OK)
        m = NULL;
    if (keep) *keep = sh;
    else mdc_shape_free(sh);
    return m;
}

TEST(invariants_on_every_shape)
{
    for (size_t i = 0; i < mdc_shape_count(); ++i) {
        mdc_shape_info si;
        mdc_mesh *m;
        mdc_decomp *d;
        const char *why;
        si.struct_size = sizeof si;
        ASSERT_STATUS(mdc_shape_get_info(i, &si), MDC_OK);
        m = shape_mesh(si.name, 3000, 7, NULL);
        ASSERT_TRUE(m != NULL);
        d = skeletonize(m);
        ASSERT_TRUE(d != NULL);
        why = check_invariants(m, d);
        if (why) printf("  %s: %s\n", si.name, why);
        ASSERT_TRUE(why == NULL);
        mdc_decomp_free(d);
        mdc_mesh_free(m);
    }
}

TEST(invariants_on_bundled_meshes)
{
    static const char *files[] = {"cow.obj", "hand.obj", "elephant.obj", "cactus.obj", "fandisk.obj"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) {
        char path[1024];
        mdc_mesh *m = NULL;
        mdc_decomp *d;
        const char *why;
        snprintf(path, sizeof path, "%s/%s", MDC_TEST_DATA_DIR, files[i]);
        ASSERT_STATUS(mdc_mesh_read_file(path, MDC_FORMAT_AUTO, NULL, &m, NULL), MDC_OK);
        d = skeletonize(m);
        ASSERT_TRUE(d != NULL);
        why = check_invariants(m, d);
        if (why) printf("  %s: %s\n", files[i], why);
        ASSERT_TRUE(why == NULL);
        if (strcmp(files[i], "elephant.obj") == 0) {
            /* genus 3: the skeleton graph has cycles, the tree has none */
            size_t ne = mdc_skeleton_edge_count(d), tree = 0;
            const uint8_t *tr = mdc_skeleton_tree_edges(d);
            for (size_t e = 0; e < ne; ++e) tree += tr[e];
            ASSERT_TRUE(tree < ne);
            ASSERT_EQ(tree + 1, mdc_skeleton_vertex_count(d));
        }
        mdc_decomp_free(d);
        mdc_mesh_free(m);
    }
}

TEST(invariants_on_shared_meshes)
{
    static const char *files[] = {"psb_ant_81.obj", "psb_bird_244.obj", "psb_plier_201.obj",
                                  "psb_table_141.obj", "teapot.obj", "rocker-arm.obj"};
    int found = 0;
    for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) {
        char path[1024];
        mdc_mesh *m = NULL;
        mdc_decomp *d;
        const char *why;
        FILE *f;
        snprintf(path, sizeof path, "%s/data/meshes/%s", MDC_TEST_SHARED_DIR, files[i]);
        f = fopen(path, "rb");
        if (!f) continue;
        fclose(f);
        ++found;
        ASSERT_STATUS(mdc_mesh_read_file(path, MDC_FORMAT_AUTO, NULL, &m, NULL), MDC_OK);
        d = skeletonize(m);
        ASSERT_TRUE(d != NULL);
        why = check_invariants(m, d);
        if (why) printf("  %s: %s\n", files[i], why);
        ASSERT_TRUE(why == NULL);
        mdc_decomp_free(d);
        mdc_mesh_free(m);
    }
    if (!found) printf("  skip: %s/data/meshes not present\n", MDC_TEST_SHARED_DIR);
}

TEST(cylinder_skeleton_on_axis)
{
    /* capsule: radius 0.5 about the z axis, straight for z in [0, 2] (see
     * docs/shapes.md). Away from the ends (a radius in from each), the
     * skeleton (its vertices and points along its edges) stays within 15%
     * of the radius from the axis, at several resolutions. */
    static const uint64_t sizes[] = {3000, 10000, 30000};
    const double r = 0.5;
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; ++si) {
        mdc_mesh *m = shape_mesh("capsule", sizes[si], 0, NULL);
        mdc_decomp *d;
        const double *p;
        const uint32_t *ev;
        size_t inner = 0, ne;
        double worst = 0.0;
        ASSERT_TRUE(m != NULL);
        d = skeletonize(m);
        ASSERT_TRUE(d != NULL);
        p = mdc_skeleton_positions(d);
        ev = mdc_skeleton_edges(d);
        ne = mdc_skeleton_edge_count(d);
        for (size_t e = 0; e < ne; ++e)
            for (int k = 0; k <= 10; ++k) {
                const double *a = p + 3 * (size_t)ev[2 * e], *b = p + 3 * (size_t)ev[2 * e + 1];
                double w = k / 10.0, x = a[0] + (b[0] - a[0]) * w, y = a[1] + (b[1] - a[1]) * w;
                double z = a[2] + (b[2] - a[2]) * w, off = sqrt(x * x + y * y);
                if (z < r || z > 2.0 - r) continue;
                ++inner;
                if (off > worst) worst = off;
            }
        printf("  %llu faces: %zu skeleton points in the middle, at most %.4f (%.1f%% of r) off the axis\n",
               (unsigned long long)sizes[si], inner, worst, 100.0 * worst / r);
        ASSERT_TRUE(inner >= 1);
        ASSERT_LE(worst, 0.15 * r);
        mdc_decomp_free(d);
        mdc_mesh_free(m);
    }
}

/* Branches whose leaf lies out on an arm of a jack (ball radius 0.5, arms
 * radius 0.14 reaching 1.25 from the centre). Returns how many there are;
 * *spurious_area receives the ATL area of all the other branches as a
 * fraction of the surface. */
static int long_branches(const mdc_mesh *m, const mdc_decomp *d, double *spurious_area,
                         const double *centre)
{
    size_t nb = mdc_decomp_branch_count(d);
    const double *p = mdc_skeleton_positions(d);
    double total = 0.0, spurious = 0.0;
    int n = 0;
    mdc_part_info pi;
    pi.struct_size = sizeof pi;
    mdc_mesh_get_part_info(m, 0, &pi);
    total = pi.area;
    for (size_t b = 0; b < nb; ++b) {
        mdc_branch_info bi;
        const double *x;
        double dist;
        bi.struct_size = sizeof bi;
        mdc_decomp_get_branch(d, b, &bi);
        x = p + 3 * (size_t)bi.leaf;
        dist = sqrt((x[0] - centre[0]) * (x[0] - centre[0]) + (x[1] - centre[1]) * (x[1] - centre[1]) +
                    (x[2] - centre[2]) * (x[2] - centre[2]));
        if (dist > 0.5 + 2 * 0.14 && bi.length > 0.4) ++n;
        else if (bi.twin == MDC_MESH_NONE) spurious += bi.weight;
    }
    *spurious_area = spurious / total;
    return n;
}

TEST(jack_has_one_long_branch_per_arm)
{
    static const char *names[] = {"jack4", "jack6"};
    static const int arms[] = {4, 6};
    const double centre[3] = {0, 0, 0};
    for (int k = 0; k < 2; ++k) {
        double spurious;
        mdc_mesh *m = shape_mesh(names[k], 10000, 0, NULL);
        mdc_decomp *d;
        int n;
        ASSERT_TRUE(m != NULL);
        d = skeletonize(m);
        ASSERT_TRUE(d != NULL);
        n = long_branches(m, d, &spurious, centre);
        printf("  %s: %d long branches, spurious ATL area %.4f of the surface\n", names[k], n, spurious);
        ASSERT_EQ(n, arms[k]);
        /* what the other branches hold is a small part of the ball */
        ASSERT_LE(spurious, 0.10);
        mdc_decomp_free(d);
        mdc_mesh_free(m);
    }
}

TEST(long_branches_survive_rotation_and_renumbering)
{
    const double origin[3] = {0, 0, 0};
    double spurious;
    mdc_shape *sh = NULL;
    mdc_mesh *m = shape_mesh("jack6", 10000, 0, &sh);
    mdc_decomp *d;
    int base;
    ASSERT_TRUE(m != NULL);
    d = skeletonize(m);
    base = long_branches(m, d, &spurious, origin);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    ASSERT_EQ(base, 6);
    /* rotated and moved: the centre moves with the shape; find it as the
     * mean of the vertices (the jack is symmetric) */
    for (uint64_t seed = 1; seed <= 5; ++seed) {
        mdc_shape *rs = NULL;
        double c[3] = {0, 0, 0};
        mdc_mesh *rm = shape_mesh("jack6", 10000, seed, &rs);
        ASSERT_TRUE(rm != NULL);
        for (size_t v = 0; v < rs->vertex_count; ++v)
            for (int k = 0; k < 3; ++k) c[k] += rs->positions[3 * v + k] / (double)rs->vertex_count;
        d = skeletonize(rm);
        ASSERT_TRUE(d != NULL);
        ASSERT_EQ(long_branches(rm, d, &spurious, c), base);
        mdc_decomp_free(d);
        mdc_mesh_free(rm);
        mdc_shape_free(rs);
    }
    /* vertices renumbered by a fixed permutation, triangles reversed */
    {
        size_t nv = sh->vertex_count, nf = sh->triangle_count;
        uint32_t *perm = (uint32_t *)malloc(nv * sizeof(uint32_t));
        double *pos = (double *)malloc(nv * 3 * sizeof(double));
        uint32_t *tri = (uint32_t *)malloc(nf * 3 * sizeof(uint32_t));
        uint64_t x = 88172645463325252ULL;
        mdc_mesh *pm = NULL;
        for (size_t i = 0; i < nv; ++i) perm[i] = (uint32_t)i;
        for (size_t i = nv; i-- > 1;) {
            size_t j;
            uint32_t t;
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            j = (size_t)(x % (i + 1));
            t = perm[i];
            perm[i] = perm[j];
            perm[j] = t;
        }
        for (size_t i = 0; i < nv; ++i) memcpy(pos + 3 * perm[i], sh->positions + 3 * i, 3 * sizeof(double));
        for (size_t f = 0; f < nf; ++f)
            for (int k = 0; k < 3; ++k) tri[3 * (nf - 1 - f) + k] = perm[sh->triangles[3 * f + k]];
        ASSERT_STATUS(mdc_mesh_create(pos, MDC_FLOAT64, nv, 0, tri, nf, NULL, &pm, NULL), MDC_OK);
        d = skeletonize(pm);
        ASSERT_TRUE(d != NULL);
        ASSERT_EQ(long_branches(pm, d, &spurious, origin), base);
        mdc_decomp_free(d);
        mdc_mesh_free(pm);
        free(perm);
        free(pos);
        free(tri);
    }
    mdc_shape_free(sh);
}

TEST(allocation_failure_loop)
{
    mdc_mesh *m = shape_mesh("y", 800, 0, NULL);
    long n;
    ASSERT_TRUE(m != NULL);
    for (n = 0;; ++n) {
        test_alloc ta;
        mdc_allocator a = test_alloc_make(&ta, n);
        mdc_decomp_params dp;
        mdc_decomp *d = NULL;
        mdc_status st;
        MDC_DECOMP_PARAMS_INIT(&dp);
        dp.allocator = &a;
        dp.last_stage = MDC_STAGE_BRANCHES;
        st = mdc_decompose(m, &dp, &d, NULL);
        if (st == MDC_OK) {
            mdc_decomp_free(d);
            ASSERT_EQ(ta.live, 0);
            break;
        }
        ASSERT_STATUS(st, MDC_ERROR_OUT_OF_MEMORY);
        ASSERT_TRUE(d == NULL);
        ASSERT_EQ(ta.live, 0);
    }
    printf("  %ld allocations\n", n);
    mdc_mesh_free(m);
}

int main(void)
{
    RUN(appendix_a);
    RUN(invariants_on_appendix_and_cube);
    RUN(invariants_with_repeated_vertices);
    RUN(deterministic);
    RUN(invariants_on_every_shape);
    RUN(invariants_on_bundled_meshes);
    RUN(invariants_on_shared_meshes);
    RUN(cylinder_skeleton_on_axis);
    RUN(jack_has_one_long_branch_per_arm);
    RUN(long_branches_survive_rotation_and_renumbering);
    RUN(allocation_failure_loop);
    return TEST_FINISH();
}
