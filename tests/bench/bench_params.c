/* Parameter sensitivity (issue 6: "every parameter has a documented
 * default, chosen from measurements"): for each setting, how many of the
 * nine part-count gates hold at 10k faces, the mean Rand Index error on the
 * gated shapes plus the animal and the hand, and the mean and worst RI on
 * the four PSB models against all their human segmentations. One row per
 * setting, as a Markdown table (docs/algorithm.md quotes it).
 *
 *   bench_params              (PSB models from MDC_BENCH_SHARED/data/meshes;
 *                              without them the PSB columns are n/a) */
#include "meshdecomp/meshdecomp.h"
#include "meshdecomp/meshdecomp_experimental.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef MDC_BENCH_SHARED
#define MDC_BENCH_SHARED "../shared"
#endif
static const char *gates[] = {"capsule", "step", "neck", "bent", "dumbbell", "y", "jack4", "jack6", "table"};
static const unsigned want[] = {1, 2, 2, 1, 3, 3, 5, 7, 5};
static const char *others[] = {"animal", "hand"};
static const char *psb[] = {"psb_ant_81", "psb_bird_244", "psb_plier_201", "psb_table_141"};
static const char *psbid[] = {"81", "244", "201", "141"};
static mdc_mesh *shapes_m[11];
static mdc_shape *shapes_s[11];
static mdc_mesh *psb_m[4];
static uint32_t *psb_ref[4][16];
static int psb_nref[4];
static int have_psb;
static void eval(const char *label, const mdc_decomp_params *dp)
{
    int ok = 0;
    double ri = 0, psbri = 0, worst = 0;
    for (int i = 0; i < 11; i++) {
        mdc_decomp *d;
        if (mdc_decompose(shapes_m[i], dp, &d, NULL)) {
            printf("fail\n");
            return;
        }
        mdc_seg_metrics sm;
        sm.struct_size = sizeof sm;
        mdc_seg_compare(shapes_m[i], mdc_decomp_face_labels(d), shapes_s[i]->labels, &sm, NULL);
        ri += sm.rand_index;
        if (i < 9 && mdc_decomp_component_count(d) == want[i]) ok++;
        mdc_decomp_free(d);
    }
    for (int i = 0; i < 4 && have_psb; i++) {
        mdc_decomp *d;
        if (mdc_decompose(psb_m[i], dp, &d, NULL)) {
            printf("fail\n");
            return;
        }
        mdc_seg_metrics mean;
        mean.struct_size = sizeof mean;
        mdc_seg_compare_many(psb_m[i], mdc_decomp_face_labels(d), (const uint32_t *const *)psb_ref[i],
                             psb_nref[i], NULL, &mean, NULL);
        psbri += mean.rand_index;
        if (mean.rand_index > worst) worst = mean.rand_index;
        mdc_decomp_free(d);
    }
    if (have_psb)
        printf("| %s | %d/9 | %.4f | %.4f | %.3f |\n", label, ok, ri / 11, psbri / 4, worst);
    else
        printf("| %s | %d/9 | %.4f | n/a | n/a |\n", label, ok, ri / 11);
    fflush(stdout);
}
int main(void)
{
    for (int i = 0; i < 11; i++) {
        mdc_shape_params sp;
        MDC_SHAPE_PARAMS_INIT(&sp);
        sp.target_faces = 10000;
        mdc_shape_generate(i < 9 ? gates[i] : others[i - 9], &sp, &shapes_s[i], NULL);
        mdc_mesh_create(shapes_s[i]->positions, MDC_FLOAT64, shapes_s[i]->vertex_count, 0,
                        shapes_s[i]->triangles, shapes_s[i]->triangle_count, NULL, &shapes_m[i], NULL);
    }
    for (int i = 0; i < 4; i++) {
        char p[512];
        mdc_mesh_params mp;
        MDC_MESH_PARAMS_INIT(&mp);
        mp.cleanup = 0;
        snprintf(p, sizeof p, "%s/data/meshes/%s.obj", MDC_BENCH_SHARED, psb[i]);
        if (mdc_mesh_read_file(p, MDC_FORMAT_AUTO, &mp, &psb_m[i], NULL) != MDC_OK) break;
        if (i == 3) have_psb = 1;
        for (int k = 0; k < 16; k++) {
            snprintf(p, sizeof p, "%s/data/meshes/seg/%s/%s_%d.seg", MDC_BENCH_SHARED, psb[i], psbid[i], k);
            size_t n;
            if (mdc_seg_read_file(p, mdc_mesh_input_face_count(psb_m[i]), NULL, &psb_ref[i][psb_nref[i]], &n,
                                  NULL) == MDC_OK)
                psb_nref[i]++;
        }
    }
    mdc_decomp_params dp;
    printf("| setting | gates | shapes RI | PSB RI | worst PSB |\n|---|---|---|---|---|\n");
    MDC_DECOMP_PARAMS_INIT(&dp);
    eval("defaults", &dp);
    double js[] = {0.3, 0.4, 0.7, 1.0};
    for (int i = 0; i < 4; i++) {
        MDC_DECOMP_PARAMS_INIT(&dp);
        dp.critical_jump = js[i];
        char l[64];
        snprintf(l, 64, "critical_jump %.1f", js[i]);
        eval(l, &dp);
    }
    double ns[] = {0.005, 0.01, 0.05};
    for (int i = 0; i < 3; i++) {
        MDC_DECOMP_PARAMS_INIT(&dp);
        dp.noise_threshold = ns[i];
        char l[64];
        snprintf(l, 64, "noise_threshold %.3f", ns[i]);
        eval(l, &dp);
    }
    double ts[] = {2, 10, 20};
    for (int i = 0; i < 3; i++) {
        MDC_DECOMP_PARAMS_INIT(&dp);
        dp.max_turn_degrees = ts[i];
        char l[64];
        snprintf(l, 64, "max_turn_degrees %.0f", ts[i]);
        eval(l, &dp);
    }
    double ms[] = {0.003, 0.005, 0.02, 0.04};
    for (int i = 0; i < 4; i++) {
        MDC_DECOMP_PARAMS_INIT(&dp);
        dp.min_component_area = ms[i];
        char l[64];
        snprintf(l, 64, "min_component_area %.3f", ms[i]);
        eval(l, &dp);
    }
    MDC_DECOMP_PARAMS_INIT(&dp);
    dp.smoothing = MDC_SMOOTH_NONE;
    eval("smoothing none", &dp);
    MDC_DECOMP_PARAMS_INIT(&dp);
    dp.smoothing_width = 3;
    eval("median width 3", &dp);
    MDC_DECOMP_PARAMS_INIT(&dp);
    dp.smoothing_width = 9;
    eval("median width 9", &dp);
    MDC_DECOMP_PARAMS_INIT(&dp);
    dp.smoothing = MDC_SMOOTH_GAUSSIAN;
    eval("gaussian width 5", &dp);
    MDC_DECOMP_PARAMS_INIT(&dp);
    dp.measure = MDC_MEASURE_AREA;
    eval("measure area", &dp);
    double fs[] = {0.5, 1.0, 2.0};
    for (int i = 0; i < 3; i++) {
        MDC_DECOMP_PARAMS_INIT(&dp);
        dp.advance = MDC_ADVANCE_FIXED;
        dp.fixed_step = fs[i];
        char l[64];
        snprintf(l, 64, "fixed step %.1f edge", fs[i]);
        eval(l, &dp);
    }
    MDC_DECOMP_PARAMS_INIT(&dp);
    dp.split_cut_triangles = 1;
    eval("split_cut_triangles 1", &dp);
    return 0;
}
