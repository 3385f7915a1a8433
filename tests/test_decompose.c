/* mdc_decompose end to end: the quality gates on the ground-truth shapes
 * (exact part counts, Rand Index on the animal and the hand, invariance
 * under rotation and tessellation), the PSB models when present, and the
 * contract of the results (labels per input face, components, progress,
 * determinism). */
#include "meshdecomp/meshdecomp.h"
#include "meshdecomp/meshdecomp_experimental.h"
#include "test.h"

#include <float.h>
#include <math.h>

typedef struct gate {
    const char *name;
    uint32_t parts;
} gate;

/* Issue 6's exact part counts at about 10k faces. */
static const gate count_gates[] = {
    {"capsule", 1}, {"step", 2}, {"neck", 2}, {"bent", 1}, {"dumbbell", 3},
    {"y", 3},       {"jack4", 5}, {"jack6", 7}, {"table", 5},
};
#define NGATES (sizeof count_gates / sizeof count_gates[0])

typedef struct run {
    size_t components;
    double ri;
    mdc_shape *shape;
    mdc_mesh *mesh;
    mdc_decomp *decomp;
} run;

static void run_free(run *r)
{
    mdc_decomp_free(r->decomp);
    mdc_mesh_free(r->mesh);
    mdc_shape_free(r->shape);
    memset(r, 0, sizeof *r);
}

/* Decomposes a synthetic shape and scores it against its ground truth. */
static int run_shape(const char *name, uint64_t faces, uint64_t seed, run *r)
{
    mdc_shape_params sp;
    mdc_seg_metrics sm;
    memset(r, 0, sizeof *r);
    MDC_SHAPE_PARAMS_INIT(&sp);
    sp.target_faces = faces;
    sp.seed = seed;
    if (mdc_shape_generate(name, &sp, &r->shape, NULL) != MDC_OK) return 0;
    if (mdc_mesh_create(r->shape->positions, MDC_FLOAT64, r->shape->vertex_count, 0,
                        r->shape->triangles, r->shape->triangle_count, NULL, &r->mesh, NULL) != MDC_OK)
        return 0;
    if (mdc_decompose(r->mesh, NULL, &r->decomp, NULL) != MDC_OK) return 0;
    r->components = mdc_decomp_component_count(r->decomp);
    sm.struct_size = sizeof sm;
    if (mdc_seg_compare(r->mesh, mdc_decomp_face_labels(r->decomp), r->shape->labels, &sm, NULL) != MDC_OK)
        return 0;
    r->ri = sm.rand_index;
    return 1;
}

TEST(exact_part_counts)
{
    int bad = 0;
    for (size_t i = 0; i < NGATES; ++i) {
        run r;
        ASSERT_TRUE(run_shape(count_gates[i].name, 10000, 0, &r));
        printf("  %-8s %zu parts (want %u), RI %.4f\n", count_gates[i].name, r.components,
               count_gates[i].parts, r.ri);
        if (r.components != count_gates[i].parts) bad = 1;
        run_free(&r);
    }
    ASSERT_TRUE(!bad);
}

TEST(rand_index_on_animal_and_hand)
{
    static const char *names[] = {"animal", "hand"};
    for (size_t i = 0; i < 2; ++i) {
        run r;
        ASSERT_TRUE(run_shape(names[i], 10000, 0, &r));
        printf("  %s: %zu parts (ground truth %u), RI %.4f\n", names[i], r.components, r.shape->part_count, r.ri);
        ASSERT_LE(r.ri, 0.05);
        run_free(&r);
    }
}

TEST(part_counts_survive_rotation)
{
    /* five random rigid motions of every gated shape, and of the animal and
     * the hand: the number of parts never changes */
    static const char *extra[] = {"animal", "hand"};
    for (size_t i = 0; i < NGATES + 2; ++i) {
        const char *name = i < NGATES ? count_gates[i].name : extra[i - NGATES];
        run base;
        ASSERT_TRUE(run_shape(name, 10000, 0, &base));
        for (uint64_t seed = 1; seed <= 5; ++seed) {
            run r;
            ASSERT_TRUE(run_shape(name, 10000, seed, &r));
            if (r.components != base.components)
                printf("  %s seed %llu: %zu parts, unrotated %zu\n", name, (unsigned long long)seed,
                       r.components, base.components);
            ASSERT_EQ(r.components, base.components);
            run_free(&r);
        }
        run_free(&base);
    }
}

TEST(rand_index_agrees_across_tessellations)
{
    /* each gated shape (and the animal and the hand) at 10k and 100k
     * faces: their Rand Index errors against ground truth differ by at
     * most 0.05 */
    static const char *extra[] = {"animal", "hand"};
    for (size_t i = 0; i < NGATES + 2; ++i) {
        const char *name = i < NGATES ? count_gates[i].name : extra[i - NGATES];
        run a, b;
        ASSERT_TRUE(run_shape(name, 10000, 0, &a));
        ASSERT_TRUE(run_shape(name, 100000, 0, &b));
        printf("  %-8s RI %.4f at %zu faces, %.4f at %zu faces\n", name, a.ri,
               mdc_mesh_triangle_count(a.mesh), b.ri, mdc_mesh_triangle_count(b.mesh));
        ASSERT_LE(fabs(a.ri - b.ri), 0.05);
        run_free(&a);
        run_free(&b);
    }
}

TEST(psb_models)
{
    /* the four PSB models against all their human segmentations, with the
     * default parameters: mean RI at most 0.15, no model above 0.25 */
    static const char *models[] = {"psb_ant_81", "psb_bird_244", "psb_plier_201", "psb_table_141"};
    double sum = 0.0;
    int n = 0;
    for (size_t i = 0; i < 4; ++i) {
        char path[1024];
        mdc_mesh_params mp;
        mdc_mesh *m = NULL;
        mdc_decomp *d = NULL;
        uint32_t *refs[32];
        size_t nr = 0;
        mdc_seg_metrics mean;
        snprintf(path, sizeof path, "%s/data/meshes/%s.obj", MDC_TEST_SHARED_DIR, models[i]);
        MDC_MESH_PARAMS_INIT(&mp);
        mp.cleanup = 0; /* face i of the .seg files is face i of the file */
        if (mdc_mesh_read_file(path, MDC_FORMAT_AUTO, &mp, &m, NULL) != MDC_OK) continue;
        for (int k = 0; k < 32; ++k) {
            size_t cnt;
            snprintf(path, sizeof path, "%s/data/meshes/seg/%s/%s_%d.seg", MDC_TEST_SHARED_DIR, models[i],
                     strrchr(models[i], '_') + 1, k);
            if (mdc_seg_read_file(path, mdc_mesh_input_face_count(m), NULL, &refs[nr], &cnt, NULL) == MDC_OK)
                ++nr;
        }
        ASSERT_TRUE(nr >= 10);
        ASSERT_STATUS(mdc_decompose(m, NULL, &d, NULL), MDC_OK);
        mean.struct_size = sizeof mean;
        ASSERT_STATUS(mdc_seg_compare_many(m, mdc_decomp_face_labels(d), (const uint32_t *const *)refs, nr,
                                           NULL, &mean, NULL),
                      MDC_OK);
        printf("  %-14s %2zu parts, mean over %zu humans: RI %.4f HD %.4f CD %.4f\n", models[i],
               mdc_decomp_component_count(d), nr, mean.rand_index, mean.hamming, mean.cut_discrepancy);
        ASSERT_LE(mean.rand_index, 0.25);
        sum += mean.rand_index;
        ++n;
        for (size_t k = 0; k < nr; ++k) mdc_free(NULL, refs[k]);
        mdc_decomp_free(d);
        mdc_mesh_free(m);
    }
    if (n == 0) {
        printf("  skip: no PSB model under %s/data/meshes\n", MDC_TEST_SHARED_DIR);
        return;
    }
    printf("  mean RI over %d models: %.4f\n", n, sum / n);
    ASSERT_LE(sum / n, 0.15);
}

/* ---- the contract of the results ----------------------------------------- */

static int count_calls(void *user, mdc_stage stage, double fraction)
{
    int *c = (int *)user;
    (void)stage;
    if (!(fraction >= 0.0 && fraction <= 1.0)) c[1] = 1;
    c[0]++;
    return 0;
}

/* Cancels at call number c[1] (1-based), counting in c[0]. */
static int cancel_at(void *user, mdc_stage stage, double fraction)
{
    int *c = (int *)user;
    (void)stage;
    (void)fraction;
    return ++c[0] == c[1];
}

TEST(results_are_consistent)
{
    run r;
    const uint32_t *labels, *off, *faces;
    size_t nin, nc;
    double area = 0.0;
    ASSERT_TRUE(run_shape("animal", 4000, 3, &r));
    nin = mdc_mesh_input_face_count(r.mesh);
    nc = mdc_decomp_component_count(r.decomp);
    labels = mdc_decomp_face_labels(r.decomp);
    faces = mdc_decomp_component_faces(r.decomp, &off);
    ASSERT_TRUE(labels && faces && off);
    ASSERT_EQ(off[0], 0);
    ASSERT_EQ(off[nc], nin);
    for (size_t f = 0; f < nin; ++f) ASSERT_TRUE(labels[f] < nc);
    for (size_t c = 0; c < nc; ++c) {
        mdc_component_info ci;
        ci.struct_size = sizeof ci;
        ASSERT_STATUS(mdc_decomp_get_component(r.decomp, c, &ci), MDC_OK);
        ASSERT_EQ(ci.faces, off[c + 1] - off[c]);
        for (uint32_t i = off[c]; i < off[c + 1]; ++i) {
            ASSERT_EQ(labels[faces[i]], c);
            if (i > off[c]) ASSERT_TRUE(faces[i] > faces[i - 1]);
        }
        for (int k = 0; k < 3; ++k) {
            ASSERT_TRUE(ci.bbox_min[k] <= ci.centroid[k] && ci.centroid[k] <= ci.bbox_max[k]);
        }
        area += ci.area;
        /* components are numbered by their lowest input face */
        if (c > 0) ASSERT_TRUE(faces[off[c]] > faces[off[c - 1]]);
    }
    {
        mdc_part_info pi;
        pi.struct_size = sizeof pi;
        mdc_mesh_get_part_info(r.mesh, 0, &pi);
        ASSERT_NEAR(area, pi.area, 1e-9 * pi.area);
    }
    ASSERT_TRUE(mdc_decomp_stage_seconds(r.decomp, MDC_STAGE_CONTRACT) >= 0.0);
    run_free(&r);
}

TEST(deterministic_labels)
{
    run a, b;
    ASSERT_TRUE(run_shape("hand", 6000, 11, &a));
    ASSERT_TRUE(run_shape("hand", 6000, 11, &b));
    ASSERT_EQ(a.components, b.components);
    ASSERT_TRUE(memcmp(mdc_decomp_face_labels(a.decomp), mdc_decomp_face_labels(b.decomp),
                       mdc_mesh_input_face_count(a.mesh) * sizeof(uint32_t)) == 0);
    {
        size_t n1, n2;
        const mdc_sweep_sample *s1 = mdc_decomp_sweep_samples(a.decomp, 0, &n1);
        const mdc_sweep_sample *s2 = mdc_decomp_sweep_samples(b.decomp, 0, &n2);
        ASSERT_EQ(n1, n2);
        ASSERT_TRUE(n1 == 0 || memcmp(s1, s2, n1 * sizeof *s1) == 0);
    }
    run_free(&a);
    run_free(&b);
}

TEST(progress_and_stages)
{
    mdc_shape *sh = NULL;
    mdc_mesh *m = NULL;
    mdc_decomp *d = NULL;
    mdc_decomp_params dp;
    mdc_shape_params sp;
    int calls[2] = {0, 0};
    MDC_SHAPE_PARAMS_INIT(&sp);
    sp.target_faces = 3000;
    ASSERT_STATUS(mdc_shape_generate("jack4", &sp, &sh, NULL), MDC_OK);
    ASSERT_STATUS(mdc_mesh_create(sh->positions, MDC_FLOAT64, sh->vertex_count, 0, sh->triangles,
                                  sh->triangle_count, NULL, &m, NULL),
                  MDC_OK);
    MDC_DECOMP_PARAMS_INIT(&dp);
    dp.progress = count_calls;
    dp.progress_user = calls;
    ASSERT_STATUS(mdc_decompose(m, &dp, &d, NULL), MDC_OK);
    ASSERT_TRUE(calls[0] >= 5); /* at least one per stage */
    ASSERT_EQ(calls[1], 0);     /* fractions in [0, 1] */
    mdc_decomp_free(d);
    /* a cancel at any report, the last of a stage included, stops the call
     * and leaves nothing behind */
    {
        const int total = calls[0];
        for (int k = 1; k <= total; ++k) {
            int c[2] = {0, 0};
            mdc_diag dg;
            c[1] = k;
            dp.progress = cancel_at;
            dp.progress_user = c;
            d = NULL;
            ASSERT_STATUS(mdc_decompose(m, &dp, &d, &dg), MDC_ERROR_CANCELLED);
            ASSERT_TRUE(d == NULL);
            ASSERT_TRUE(dg.message[0] != 0);
        }
    }
    /* stopping after the branches: skeleton and branches, no components */
    dp.progress = NULL;
    dp.last_stage = MDC_STAGE_BRANCHES;
    ASSERT_STATUS(mdc_decompose(m, &dp, &d, NULL), MDC_OK);
    ASSERT_TRUE(mdc_decomp_branch_count(d) > 0);
    ASSERT_EQ(mdc_decomp_component_count(d), 0);
    ASSERT_TRUE(mdc_decomp_face_labels(d) == NULL);
    mdc_decomp_free(d);
    /* bad parameters are refused with a message */
    {
        mdc_diag dg;
        MDC_DECOMP_PARAMS_INIT(&dp);
        dp.smoothing_width = 4;
        ASSERT_STATUS(mdc_decompose(m, &dp, &d, &dg), MDC_ERROR_INVALID_ARGUMENT);
        ASSERT_TRUE(dg.message[0] != 0);
        MDC_DECOMP_PARAMS_INIT(&dp);
        dp.struct_size = sizeof dp + 16;
        ASSERT_STATUS(mdc_decompose(m, &dp, &d, &dg), MDC_ERROR_STRUCT_SIZE);
        /* an older, shorter struct is fine: the rest are defaults */
        MDC_DECOMP_PARAMS_INIT(&dp);
        dp.struct_size = offsetof(mdc_decomp_params, advance);
        ASSERT_STATUS(mdc_decompose(m, &dp, &d, &dg), MDC_OK);
        mdc_decomp_free(d);
    }
    mdc_mesh_free(m);
    mdc_shape_free(sh);
}

TEST(labels_cover_dropped_faces)
{
    /* a cube given with a duplicate and a degenerate face: cleanup drops
     * them, and each still gets a label (the one of the face it stands
     * next to); a mesh of only degenerate faces is one component */
    static const double v[9 * 3] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1, 0.5, 0, 0};
    static const uint32_t t[14 * 3] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 1, 2, 6,
                                       1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7, 0, 2, 1, 0, 8, 1};
    mdc_mesh *m = NULL;
    mdc_decomp *d = NULL;
    const uint32_t *l;
    ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 9, 0, t, 14, NULL, &m, NULL), MDC_OK);
    ASSERT_EQ(mdc_mesh_triangle_count(m), 12);
    ASSERT_STATUS(mdc_decompose(m, NULL, &d, NULL), MDC_OK);
    l = mdc_decomp_face_labels(d);
    ASSERT_EQ(l[12], l[0]); /* the duplicate of face 0 */
    ASSERT_TRUE(l[13] < mdc_decomp_component_count(d));
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    {
        double z[8 * 3];
        for (int i = 0; i < 24; ++i) z[i] = 1.0;
        ASSERT_STATUS(mdc_mesh_create(z, MDC_FLOAT64, 8, 0, t, 12, NULL, &m, NULL), MDC_OK);
        ASSERT_STATUS(mdc_decompose(m, NULL, &d, NULL), MDC_OK);
        ASSERT_EQ(mdc_decomp_component_count(d), 1);
        for (int f = 0; f < 12; ++f) ASSERT_EQ(mdc_decomp_face_labels(d)[f], 0);
        mdc_decomp_free(d);
        mdc_mesh_free(m);
    }
}

static double tri_area3(const double *p, const uint32_t *t)
{
    const double *a = p + 3 * (size_t)t[0], *b = p + 3 * (size_t)t[1], *c = p + 3 * (size_t)t[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2], z = u[0] * w[1] - u[1] * w[0];
    return 0.5 * sqrt(x * x + y * y + z * z);
}

/* Share of the split mesh's label-boundary edges whose two ends lie on a
 * plane where the sweep cut (within tol). */
static double boundary_on_planes(const mdc_decomp *d, const double *pos, size_t nv, const uint32_t *tri,
                                 const uint32_t *lab, size_t nf, double tol)
{
    mdc_mesh *sm = NULL;
    const uint32_t *eoff, *etri, *edges;
    size_t on = 0, all = 0;
    mdc_mesh_params mp;
    MDC_MESH_PARAMS_INIT(&mp);
    mp.cleanup = 0;
    if (mdc_mesh_create(pos, MDC_FLOAT64, nv, 0, tri, nf, &mp, &sm, NULL) != MDC_OK) return -1.0;
    etri = mdc_mesh_edge_triangles(sm, &eoff);
    edges = mdc_mesh_edges(sm);
    for (size_t e = 0; e < mdc_mesh_edge_count(sm); ++e) {
        const uint32_t *ef = etri + eoff[e], *ev = edges + 2 * e;
        int hit = 0;
        if (eoff[e + 1] - eoff[e] != 2 || lab[ef[0]] == lab[ef[1]]) continue;
        ++all;
        for (size_t b = 0; b < mdc_decomp_branch_count(d) && !hit; ++b) {
            size_t ns;
            const mdc_sweep_sample *s = mdc_decomp_sweep_samples(d, b, &ns);
            for (size_t i = 0; i < ns && !hit; ++i) {
                int both = 1;
                if (!s[i].critical) continue;
                for (int k = 0; k < 2; ++k) {
                    const double *x = pos + 3 * (size_t)ev[k];
                    double dd = (x[0] - s[i].point[0]) * s[i].normal[0] + (x[1] - s[i].point[1]) * s[i].normal[1] +
                                (x[2] - s[i].point[2]) * s[i].normal[2];
                    if (fabs(dd) > tol) both = 0;
                }
                hit = both;
            }
        }
        on += (size_t)hit;
    }
    mdc_mesh_free(sm);
    return all ? (double)on / (double)all : 1.0;
}

TEST(split_cut_triangles)
{
    static const char *names[] = {"step", "dumbbell", "jack4", "animal"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
        run r;
        mdc_decomp *d = NULL;
        mdc_decomp_params dp;
        mdc_split_mesh sm;
        mdc_mesh *cut = NULL;
        mdc_mesh_params mp;
        mdc_mesh_stats s0, s1;
        double *piece_area;
        size_t split_faces = 0, grazed = 0;
        double on_split, on_plain, diag2 = 0.0;
        ASSERT_TRUE(run_shape(names[i], 10000, 0, &r));
        sm.struct_size = sizeof sm;
        /* not asked for: not there */
        ASSERT_STATUS(mdc_decomp_get_split_mesh(r.decomp, &sm), MDC_ERROR_INVALID_ARGUMENT);
        /* the split is of the sweep's planar cuts: the paper's method alone,
         * whose component boundaries all come from cutting planes (a crease
         * boundary follows mesh edges and needs no split) */
        MDC_DECOMP_PARAMS_INIT(&dp);
        dp.paper_only = 1;
        mdc_decomp_free(r.decomp);
        r.decomp = NULL;
        ASSERT_STATUS(mdc_decompose(r.mesh, &dp, &r.decomp, NULL), MDC_OK);
        r.components = mdc_decomp_component_count(r.decomp);
        dp.split_cut_triangles = 1;
        ASSERT_STATUS(mdc_decompose(r.mesh, &dp, &d, NULL), MDC_OK);
        ASSERT_STATUS(mdc_decomp_get_split_mesh(d, &sm), MDC_OK);
        /* the per-input-face results do not change */
        ASSERT_EQ(mdc_decomp_component_count(d), r.components);
        ASSERT_TRUE(memcmp(mdc_decomp_face_labels(d), mdc_decomp_face_labels(r.decomp),
                           mdc_mesh_input_face_count(r.mesh) * sizeof(uint32_t)) == 0);
        /* the mesh's own vertices come first, unchanged */
        ASSERT_TRUE(sm.vertex_count >= mdc_mesh_vertex_count(r.mesh));
        ASSERT_TRUE(memcmp(sm.positions, mdc_mesh_positions(r.mesh),
                           3 * mdc_mesh_vertex_count(r.mesh) * sizeof(double)) == 0);
        ASSERT_TRUE(sm.triangle_count > mdc_mesh_triangle_count(r.mesh)); /* the planes cut something */
        /* conforming, same winding, same topology */
        MDC_MESH_PARAMS_INIT(&mp);
        mp.cleanup = 0;
        ASSERT_STATUS(mdc_mesh_create(sm.positions, MDC_FLOAT64, sm.vertex_count, 0, sm.triangles,
                                      sm.triangle_count, &mp, &cut, NULL),
                      MDC_OK);
        s0.struct_size = s1.struct_size = sizeof s0;
        ASSERT_STATUS(mdc_mesh_get_stats(r.mesh, &s0), MDC_OK);
        ASSERT_STATUS(mdc_mesh_get_stats(cut, &s1), MDC_OK);
        ASSERT_EQ(s1.boundary_edges, s0.boundary_edges);
        ASSERT_EQ(s1.nonmanifold_edges, 0);
        ASSERT_EQ(s1.inconsistent_edges, 0);
        ASSERT_EQ(s1.closed_parts, s0.closed_parts);
        ASSERT_EQ((int64_t)s1.vertices - (int64_t)s1.edges + (int64_t)s1.faces,
                  (int64_t)s0.vertices - (int64_t)s0.edges + (int64_t)s0.faces);
        mdc_mesh_free(cut);
        /* the pieces of each input face cover it exactly; pieces of faces
         * that were not cut keep the face's label */
        piece_area = (double *)calloc(mdc_mesh_input_face_count(r.mesh), sizeof(double));
        ASSERT_TRUE(piece_area != NULL);
        for (size_t t = 0; t < sm.triangle_count; ++t) {
            ASSERT_TRUE(sm.input_faces[t] < mdc_mesh_input_face_count(r.mesh));
            ASSERT_TRUE(sm.labels[t] < mdc_decomp_component_count(d));
            piece_area[sm.input_faces[t]] += tri_area3(sm.positions, sm.triangles + 3 * t);
        }
        for (size_t t = 0; t < mdc_mesh_triangle_count(r.mesh); ++t) {
            uint32_t f = mdc_mesh_face_map(r.mesh)[t];
            double a = tri_area3(mdc_mesh_positions(r.mesh), mdc_mesh_triangles(r.mesh) + 3 * t);
            ASSERT_NEAR(piece_area[f], a, 1e-9 * a + 1e-300);
        }
        for (size_t t = 0, prev = SIZE_MAX, n = 0; t <= sm.triangle_count; ++t) {
            /* runs of pieces of one face: a face in one piece keeps its label */
            if (t == sm.triangle_count || sm.input_faces[t] != prev) {
                if (n == 1 && sm.labels[t - 1] != mdc_decomp_face_labels(d)[prev]) ++grazed;
                if (n > 1) ++split_faces;
                if (t == sm.triangle_count) break;
                prev = sm.input_faces[t];
                n = 0;
            }
            ++n;
        }
        free(piece_area);
        /* a face the plane only grazed may change sides whole; there are
         * few of them */
        ASSERT_TRUE(grazed <= split_faces);
        /* the component boundaries now lie on the cut planes */
        for (int k = 0; k < 3; ++k) {
            double e = s0.bbox_max[k] - s0.bbox_min[k];
            diag2 += e * e;
        }
        on_split = boundary_on_planes(d, sm.positions, sm.vertex_count, sm.triangles, sm.labels,
                                      sm.triangle_count, 1e-9 * sqrt(diag2));
        {
            /* the same measure on the unsplit mesh and labels */
            uint32_t *lab = (uint32_t *)malloc(mdc_mesh_triangle_count(r.mesh) * sizeof(uint32_t));
            ASSERT_TRUE(lab != NULL);
            for (size_t t = 0; t < mdc_mesh_triangle_count(r.mesh); ++t)
                lab[t] = mdc_decomp_face_labels(d)[mdc_mesh_face_map(r.mesh)[t]];
            on_plain = boundary_on_planes(d, mdc_mesh_positions(r.mesh), mdc_mesh_vertex_count(r.mesh),
                                          mdc_mesh_triangles(r.mesh), lab, mdc_mesh_triangle_count(r.mesh),
                                          1e-9 * sqrt(diag2));
            free(lab);
        }
        printf("  %-8s %zu -> %zu triangles (%zu faces cut, %zu grazed), boundary edges on a cut plane: "
               "%.3f split, %.3f not\n",
               names[i], mdc_mesh_triangle_count(r.mesh), sm.triangle_count, split_faces, grazed, on_split,
               on_plain);
        ASSERT_TRUE(on_split >= 0.9);
        ASSERT_TRUE(on_split > on_plain);
        mdc_decomp_free(d);
        run_free(&r);
    }
}

/* The normalized frame makes the decomposition blind to scale: a copy
 * scaled by a power of two gives the same labels bit for bit, and its
 * areas and centroids scale with it; a mesh a few subnormals wide still
 * decomposes. */
TEST(scale_invariance)
{
    static const int exps[] = {-500, 500, -1060};
    run r;
    ASSERT_TRUE(run_shape("jack4", 3000, 0, &r));
    for (size_t i = 0; i < sizeof exps / sizeof exps[0]; ++i) {
        const size_t nv = r.shape->vertex_count;
        double *p = (double *)malloc(3 * nv * sizeof(double));
        mdc_mesh *m = NULL;
        mdc_decomp *d = NULL;
        mdc_diag dg;
        ASSERT_TRUE(p != NULL);
        for (size_t k = 0; k < 3 * nv; ++k) p[k] = ldexp(r.shape->positions[k], exps[i]);
        ASSERT_STATUS(mdc_mesh_create(p, MDC_FLOAT64, nv, 0, r.shape->triangles, r.shape->triangle_count, NULL,
                                      &m, &dg),
                      MDC_OK);
        ASSERT_STATUS(mdc_decompose(m, NULL, &d, &dg), MDC_OK);
        if (exps[i] > -1000) {
            ASSERT_EQ(mdc_decomp_component_count(d), r.components);
            ASSERT_TRUE(memcmp(mdc_decomp_face_labels(d), mdc_decomp_face_labels(r.decomp),
                               r.shape->triangle_count * sizeof(uint32_t)) == 0);
            for (size_t c = 0; c < r.components; ++c) {
                mdc_component_info a, b;
                a.struct_size = b.struct_size = sizeof a;
                ASSERT_STATUS(mdc_decomp_get_component(r.decomp, c, &a), MDC_OK);
                ASSERT_STATUS(mdc_decomp_get_component(d, c, &b), MDC_OK);
                ASSERT_NEAR(b.area, ldexp(a.area, 2 * exps[i]), 1e-12 * b.area);
                for (int k = 0; k < 3; ++k)
                    ASSERT_NEAR(b.centroid[k], ldexp(a.centroid[k], exps[i]), ldexp(1e-12, exps[i]));
            }
        } else {
            /* subnormal coordinates have lost most of their bits: only ask
             * for a sound result */
            const uint32_t *l = mdc_decomp_face_labels(d);
            ASSERT_TRUE(mdc_decomp_component_count(d) >= 1);
            for (size_t f = 0; f < r.shape->triangle_count; ++f) ASSERT_TRUE(l[f] < mdc_decomp_component_count(d));
            for (size_t c = 0; c < mdc_decomp_component_count(d); ++c) {
                mdc_component_info a;
                a.struct_size = sizeof a;
                ASSERT_STATUS(mdc_decomp_get_component(d, c, &a), MDC_OK);
                ASSERT_TRUE(a.area >= 0.0 && a.area < 1e-300);
                for (int k = 0; k < 3; ++k) ASSERT_TRUE(a.centroid[k] >= a.bbox_min[k] && a.centroid[k] <= a.bbox_max[k]);
            }
        }
        printf("  scaled by 2^%d: %zu components\n", exps[i], mdc_decomp_component_count(d));
        mdc_decomp_free(d);
        mdc_mesh_free(m);
        free(p);
    }
    run_free(&r);
}

/* The limbs of a real mesh, by where they are: the faces in each of the
 * `nq` regions (in[f] = region, or -1) must lie mostly (90%) in one
 * component, the regions' components must differ, and none may be the
 * component of the body region (body[f] nonzero). Returns 0 on success,
 * else a line number to report. */
/* share: the least fraction of each limb's faces its best component must
 * hold (the paper's sweep alone cuts a leg once, at the body; the crease
 * stage may cut it again at a joint or a hoof). */
static int limbs_separate(const mdc_decomp *d, const int *in, const uint8_t *body, size_t nf, int nq,
                          double share)
{
    const uint32_t *l = mdc_decomp_face_labels(d);
    const size_t nc = mdc_decomp_component_count(d);
    uint32_t best[8];
    size_t *count = (size_t *)calloc(nc * (size_t)(nq + 1), sizeof(size_t));
    size_t total[9] = {0};
    int bad = 0;
    if (!count || nq > 8) {
        free(count);
        return __LINE__;
    }
    for (size_t f = 0; f < nf; ++f) {
        int q = body[f] ? nq : in[f];
        if (q < 0) continue;
        count[(size_t)q * nc + l[f]]++;
        total[q]++;
    }
    for (int q = 0; q <= nq; ++q) {
        size_t bi = 0;
        for (size_t c = 1; c < nc; ++c)
            if (count[(size_t)q * nc + c] > count[(size_t)q * nc + bi]) bi = c;
        if (q < nq) {
            best[q] = (uint32_t)bi;
            if ((double)count[(size_t)q * nc + bi] < share * (double)total[q]) bad = __LINE__;
        } else {
            for (int r = 0; r < nq; ++r)
                if (best[r] == bi) bad = __LINE__;
        }
    }
    for (int q = 0; q < nq; ++q)
        for (int r = q + 1; r < nq; ++r)
            if (best[q] == best[r]) bad = __LINE__;
    free(count);
    return bad;
}

/* The cow's four legs and the man's two legs are parts of their own: the
 * sweep looks past a first piece too small to stand (hooves, toes)
 * instead of stopping at it. With the paper's method alone each leg is one
 * component (90% of its faces); with the added stages each leg's largest
 * component holds most of it, and no leg shares it with another or with
 * the body. */
TEST(limbs_of_real_meshes)
{
    static const struct {
        const char *dir, *name;
        int up, side, depth; /* axes */
        double below;        /* leg faces: centroid below this share of the height */
        int nq;              /* 4: by the signs along side and depth; 2: along side */
    } cases[] = {
        {MDC_TEST_DATA_DIR, "cow", 1, 0, 2, 0.22, 4},
        {MDC_TEST_SHARED_DIR "/data/meshes", "man", 2, 0, 1, 0.35, 2},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        char path[512];
        mdc_mesh *m = NULL;
        mdc_decomp *d = NULL;
        mdc_mesh_stats st;
        const double *p;
        const uint32_t *tri, *fm;
        size_t nf, nin;
        int *in, why;
        uint8_t *body;
        double lo, hi, mid_side = 0.0, mid_depth = 0.0;
        snprintf(path, sizeof path, "%s/%s.obj", cases[i].dir, cases[i].name);
        if (mdc_mesh_read_file(path, MDC_FORMAT_AUTO, NULL, &m, NULL) != MDC_OK) {
            printf("  skip: no %s\n", path);
            continue;
        }
        st.struct_size = sizeof st;
        ASSERT_STATUS(mdc_mesh_get_stats(m, &st), MDC_OK);
        lo = st.bbox_min[cases[i].up];
        hi = st.bbox_max[cases[i].up];
        p = mdc_mesh_positions(m);
        tri = mdc_mesh_triangles(m);
        fm = mdc_mesh_face_map(m);
        nf = mdc_mesh_triangle_count(m);
        nin = mdc_mesh_input_face_count(m);
        in = (int *)malloc(nin * sizeof(int));
        body = (uint8_t *)calloc(nin, 1);
        ASSERT_TRUE(in && body);
        for (size_t f = 0; f < nin; ++f) in[f] = -1;
        /* the legs split at the middle of the lower faces' extent */
        {
            double smin = DBL_MAX, smax = -DBL_MAX, dmin = DBL_MAX, dmax = -DBL_MAX;
            for (size_t t = 0; t < nf; ++t) {
                double c[3] = {0, 0, 0};
                for (int k = 0; k < 3; ++k)
                    for (int a = 0; a < 3; ++a) c[a] += p[3 * (size_t)tri[3 * t + k] + a] / 3.0;
                if (c[cases[i].up] > lo + cases[i].below * (hi - lo)) continue;
                if (c[cases[i].side] < smin) smin = c[cases[i].side];
                if (c[cases[i].side] > smax) smax = c[cases[i].side];
                if (c[cases[i].depth] < dmin) dmin = c[cases[i].depth];
                if (c[cases[i].depth] > dmax) dmax = c[cases[i].depth];
            }
            mid_side = 0.5 * (smin + smax);
            mid_depth = 0.5 * (dmin + dmax);
        }
        for (size_t t = 0; t < nf; ++t) {
            double c[3] = {0, 0, 0}, h;
            for (int k = 0; k < 3; ++k)
                for (int a = 0; a < 3; ++a) c[a] += p[3 * (size_t)tri[3 * t + k] + a] / 3.0;
            h = (c[cases[i].up] - lo) / (hi - lo);
            if (h > 0.5 && h < 0.7) body[fm[t]] = 1;
            if (h > cases[i].below) continue;
            in[fm[t]] = (c[cases[i].side] > mid_side) + (cases[i].nq == 4 ? 2 * (c[cases[i].depth] > mid_depth) : 0);
        }
        for (int paper = 1; paper >= 0; --paper) {
            mdc_decomp_params dp;
            MDC_DECOMP_PARAMS_INIT(&dp);
            dp.paper_only = paper;
            ASSERT_STATUS(mdc_decompose(m, &dp, &d, NULL), MDC_OK);
            why = limbs_separate(d, in, body, nin, cases[i].nq, paper ? 0.9 : 0.5);
            printf("  %s (%s): %zu components, legs %s\n", cases[i].name, paper ? "paper only" : "all stages",
                   mdc_decomp_component_count(d), why ? "not separate" : "each their own part");
            if (why) printf("  (limbs_separate line %d)\n", why);
            ASSERT_EQ(why, 0);
            mdc_decomp_free(d);
            d = NULL;
        }
        free(in);
        free(body);
        mdc_mesh_free(m);
    }
}

/* A terraced block: an n x n grid of cells whose top is at height 1, but
 * at 2 over the middle half of each side, with a flat bottom at 0 and
 * walls, closed and wound outwards (flip: every face the other way). A
 * raised square with a concave crease all round its foot and no limb: the
 * skeleton tells nothing, the crease tells the two parts. */
static mdc_mesh *terrace(int n, int flip)
{
    const int w = n + 1;
    const size_t nv = 2 * (size_t)w * (size_t)w, nf = 4 * (size_t)n * (size_t)n + 8 * (size_t)n;
    double *p = (double *)malloc(3 * nv * sizeof(double));
    uint32_t *t = (uint32_t *)malloc(3 * nf * sizeof(uint32_t));
    size_t k = 0;
    mdc_mesh *m = NULL;
    if (!p || !t) goto done;
#define TOP(i, j) ((uint32_t)((i) * w + (j)))
#define BOT(i, j) ((uint32_t)(w * w + (i) * w + (j)))
#define TRI(a, b, c)                                   \
    do {                                               \
        t[3 * k] = (a);                                \
        t[3 * k + 1] = flip ? (c) : (b);               \
        t[3 * k + 2] = flip ? (b) : (c);               \
        ++k;                                           \
    } while (0)
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
            int raised = 4 * i >= n && 4 * i <= 3 * n && 4 * j >= n && 4 * j <= 3 * n;
            double *a = p + 3 * TOP(i, j), *b = p + 3 * BOT(i, j);
            a[0] = b[0] = (double)i / n * 4.0;
            a[1] = b[1] = (double)j / n * 4.0;
            a[2] = raised ? 2.0 : 1.0;
            b[2] = 0.0;
        }
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            TRI(TOP(i, j), TOP(i + 1, j), TOP(i + 1, j + 1));
            TRI(TOP(i, j), TOP(i + 1, j + 1), TOP(i, j + 1));
            TRI(BOT(i, j), BOT(i + 1, j + 1), BOT(i + 1, j));
            TRI(BOT(i, j), BOT(i, j + 1), BOT(i + 1, j + 1));
        }
    /* walls: each top border edge a -> b, as the top faces run it */
    for (int i = 0; i < n; ++i) {
        uint32_t e[4][4] = {{TOP(i, 0), TOP(i + 1, 0), BOT(i, 0), BOT(i + 1, 0)},
                            {TOP(n, i), TOP(n, i + 1), BOT(n, i), BOT(n, i + 1)},
                            {TOP(i + 1, n), TOP(i, n), BOT(i + 1, n), BOT(i, n)},
                            {TOP(0, i + 1), TOP(0, i), BOT(0, i + 1), BOT(0, i)}};
        for (int s = 0; s < 4; ++s) {
            TRI(e[s][1], e[s][0], e[s][2]);
            TRI(e[s][1], e[s][2], e[s][3]);
        }
    }
#undef TOP
#undef BOT
#undef TRI
    if (mdc_mesh_create(p, MDC_FLOAT64, nv, 0, t, k, NULL, &m, NULL) != MDC_OK) m = NULL;
done:
    free(p);
    free(t);
    return m;
}

/* The share of the raised faces (centroid above 1.5) that the raised
 * faces' most common component holds, and whether that component holds
 * faces of the base (centroid below 0.5) too. */
static double raised_share(const mdc_mesh *m, const uint32_t *l, size_t nc, int *shared_with_base)
{
    const double *p = mdc_mesh_positions(m);
    const uint32_t *t = mdc_mesh_triangles(m);
    size_t *count = (size_t *)calloc(nc, sizeof(size_t)), raised = 0, best = 0;
    *shared_with_base = 1;
    if (!count) return 0.0;
    for (size_t f = 0; f < mdc_mesh_triangle_count(m); ++f) {
        double z = (p[3 * (size_t)t[3 * f] + 2] + p[3 * (size_t)t[3 * f + 1] + 2] + p[3 * (size_t)t[3 * f + 2] + 2]) / 3.0;
        if (z > 1.5) {
            count[l[f]]++;
            raised++;
        }
    }
    for (size_t c = 1; c < nc; ++c)
        if (count[c] > count[best]) best = c;
    *shared_with_base = 0;
    for (size_t f = 0; f < mdc_mesh_triangle_count(m); ++f) {
        double z = (p[3 * (size_t)t[3 * f] + 2] + p[3 * (size_t)t[3 * f + 1] + 2] + p[3 * (size_t)t[3 * f + 2] + 2]) / 3.0;
        if (z < 0.5 && l[f] == best) *shared_with_base = 1;
    }
    {
        double share = raised ? (double)count[best] / (double)raised : 0.0;
        free(count);
        return share;
    }
}

/* The crease stage cuts the terrace's raised square from its base, at two
 * densities and either winding, with the same labels both ways; with the
 * stage off (paper_only, or crease_angle 0) the labels are those of the
 * paper's method, bit for bit; an angle beyond every fold cuts nothing. */
TEST(crease_regions_cut_a_terrace)
{
    static const int sizes[] = {24, 40};
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; ++i) {
        mdc_mesh *m = terrace(sizes[i], 0), *mf = terrace(sizes[i], 1);
        mdc_decomp *d = NULL, *df = NULL, *dp0 = NULL, *da0 = NULL, *dbig = NULL;
        mdc_decomp_params p;
        int shared = 1;
        double share;
        ASSERT_TRUE(m != NULL && mf != NULL);
        ASSERT_STATUS(mdc_decompose(m, NULL, &d, NULL), MDC_OK);
        share = raised_share(m, mdc_decomp_face_labels(d), mdc_decomp_component_count(d), &shared);
        printf("  terrace %d: %zu triangles, %zu components; the raised square's component holds %.3f of "
               "it%s\n",
               sizes[i], mdc_mesh_triangle_count(m), mdc_decomp_component_count(d), share,
               shared ? " and some of the base" : ", none of the base");
        ASSERT_TRUE(share > 0.95);
        ASSERT_EQ(shared, 0);
        /* winding does not matter */
        ASSERT_STATUS(mdc_decompose(mf, NULL, &df, NULL), MDC_OK);
        ASSERT_EQ(mdc_decomp_component_count(df), mdc_decomp_component_count(d));
        ASSERT_TRUE(memcmp(mdc_decomp_face_labels(d), mdc_decomp_face_labels(df),
                           mdc_mesh_input_face_count(m) * sizeof(uint32_t)) == 0);
        /* the two ways to turn the stage off agree */
        MDC_DECOMP_PARAMS_INIT(&p);
        p.paper_only = 1;
        ASSERT_STATUS(mdc_decompose(m, &p, &dp0, NULL), MDC_OK);
        MDC_DECOMP_PARAMS_INIT(&p);
        p.crease_angle = 0.0;
        ASSERT_STATUS(mdc_decompose(m, &p, &da0, NULL), MDC_OK);
        {
            int sh0 = 0;
            double s0 = raised_share(m, mdc_decomp_face_labels(dp0), mdc_decomp_component_count(dp0), &sh0);
            printf("  terrace %d, paper only: %zu components, %.3f of the raised square in one%s\n", sizes[i],
                   mdc_decomp_component_count(dp0), s0, sh0 ? " with some of the base" : "");
        }
        ASSERT_EQ(mdc_decomp_component_count(dp0), mdc_decomp_component_count(da0));
        ASSERT_TRUE(memcmp(mdc_decomp_face_labels(dp0), mdc_decomp_face_labels(da0),
                           mdc_mesh_input_face_count(m) * sizeof(uint32_t)) == 0);
        /* folds are at most 90 degrees here, scaled at most 8 times */
        MDC_DECOMP_PARAMS_INIT(&p);
        p.crease_angle = 180.0;
        ASSERT_STATUS(mdc_decompose(m, &p, &dbig, NULL), MDC_OK);
        ASSERT_EQ(mdc_decomp_component_count(dbig), mdc_decomp_component_count(dp0));
        /* out of range */
        MDC_DECOMP_PARAMS_INIT(&p);
        p.crease_angle = -1.0;
        ASSERT_STATUS(mdc_decompose(m, &p, &dbig, NULL), MDC_ERROR_INVALID_ARGUMENT);
        p.crease_angle = 6.0;
        p.crease_bridge = NAN;
        ASSERT_STATUS(mdc_decompose(m, &p, &dbig, NULL), MDC_ERROR_INVALID_ARGUMENT);
        p.crease_bridge = 1.0;
        p.crease_band = 1e9;
        ASSERT_STATUS(mdc_decompose(m, &p, &dbig, NULL), MDC_ERROR_INVALID_ARGUMENT);
        mdc_decomp_free(d);
        mdc_decomp_free(df);
        mdc_decomp_free(dp0);
        mdc_decomp_free(da0);
        mdc_decomp_free(dbig);
        mdc_mesh_free(m);
        mdc_mesh_free(mf);
    }
}

int main(void)
{
    RUN(exact_part_counts);
    RUN(rand_index_on_animal_and_hand);
    RUN(part_counts_survive_rotation);
    RUN(rand_index_agrees_across_tessellations);
    RUN(psb_models);
    RUN(results_are_consistent);
    RUN(deterministic_labels);
    RUN(progress_and_stages);
    RUN(labels_cover_dropped_faces);
    RUN(split_cut_triangles);
    RUN(scale_invariance);
    RUN(limbs_of_real_meshes);
    RUN(crease_regions_cut_a_terrace);
    return TEST_FINISH();
}
