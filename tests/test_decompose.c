/* mdc_decompose end to end: the quality gates on the ground-truth shapes
 * (exact part counts, Rand Index on the animal and the hand, invariance
 * under rotation and tessellation), the PSB models when present, and the
 * contract of the results (labels per input face, components, progress,
 * determinism). */
#include "meshdecomp/meshdecomp.h"
#include "meshdecomp/meshdecomp_experimental.h"
#include "test.h"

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
    return TEST_FINISH();
}
