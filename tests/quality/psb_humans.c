/* psb_humans: the reference values of the PSB metrics on the shared
 * models: each human segmentation against the model's other humans
 * (leave-one-out mean over them, then the mean over the humans), and the
 * one-segment labeling against all humans; per model and over the models.
 *
 *   psb_humans [--psb-dir DIR] [--json] [--check]
 *
 * --check exits 1 unless the four-model means agree with the values
 * recorded in docs/metrics.md (RI 0.0661 for humans, 0.6833 for one
 * segment, within 0.002): a change to the metrics or to the readers that
 * moves these numbers must be explained there. It exits 77 (skipped) when
 * no model is present. */
#include "qcommon.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { M_RI, M_HD, M_RM, M_RF, M_CD, M_GCE, M_LCE, M_COUNT };
static const char *const metric_names[M_COUNT] = {"RI", "HD", "Rm", "Rf", "CD", "GCE", "LCE"};

static void to_array(const mdc_seg_metrics *m, double v[M_COUNT])
{
    v[M_RI] = m->rand_index;
    v[M_HD] = m->hamming;
    v[M_RM] = m->hamming_rm;
    v[M_RF] = m->hamming_rf;
    v[M_CD] = m->cut_discrepancy;
    v[M_GCE] = m->gce;
    v[M_LCE] = m->lce;
}

/* Means that skip NaN (cut discrepancy is undefined for one segment). */
typedef struct acc {
    double sum[M_COUNT];
    size_t n[M_COUNT];
} acc;

static void acc_add(acc *a, const double v[M_COUNT])
{
    for (int i = 0; i < M_COUNT; ++i)
        if (!isnan(v[i])) {
            a->sum[i] += v[i];
            a->n[i]++;
        }
}

static void acc_mean(const acc *a, double v[M_COUNT])
{
    for (int i = 0; i < M_COUNT; ++i) v[i] = a->n[i] ? a->sum[i] / (double)a->n[i] : NAN;
}

static void print_row(const char *label, const char *what, size_t humans, const double v[M_COUNT],
                      int json, int first)
{
    if (json) {
        printf("%s\n  {\"model\": ", first ? "" : ",");
        json_string(stdout, label);
        printf(", \"labeling\": \"%s\", \"humans\": %zu", what, humans);
        for (int i = 0; i < M_COUNT; ++i) {
            if (isnan(v[i])) printf(", \"%s\": null", metric_names[i]);
            else printf(", \"%s\": %.6f", metric_names[i], v[i]);
        }
        printf("}");
    } else {
        printf("%-14s %-7s %6zu", label, what, humans);
        for (int i = 0; i < M_COUNT; ++i) {
            if (isnan(v[i])) printf(" %8s", "-");
            else printf(" %8.4f", v[i]);
        }
        printf("\n");
    }
}

static void usage(FILE *f)
{
    fputs("usage: psb_humans [--psb-dir DIR] [--json] [--check]\n"
          "  DIR holds psb_*.obj and seg/<model>/*.seg (default ../shared/data/meshes)\n",
          f);
}

int main(int argc, char **argv)
{
    const char *dir = "../shared/data/meshes";
    int json = 0, check = 0, first = 1, rc = 0;
    size_t models = 0;
    acc all_h, all_o;
    double vh[M_COUNT], vo[M_COUNT];

    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--psb-dir") == 0 && i + 1 < argc) dir = argv[++i];
        else if (strcmp(argv[i], "--json") == 0) json = 1;
        else if (strcmp(argv[i], "--check") == 0) check = 1;
        else if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            return 0;
        } else {
            fprintf(stderr, "psb_humans: unknown argument %s\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    memset(&all_h, 0, sizeof all_h);
    memset(&all_o, 0, sizeof all_o);
    if (json) {
        printf("{\"psb_dir\": ");
        json_string(stdout, dir);
        printf(", \"rows\": [");
    }
    else {
        printf("%-14s %-7s %6s", "model", "test", "humans");
        for (int i = 0; i < M_COUNT; ++i) printf(" %8s", metric_names[i]);
        printf("\n");
    }
    for (size_t k = 0; k < psb_model_count(); ++k) {
        psb_model pm;
        char err[512];
        int got = psb_load(dir, psb_model_name(k), &pm, err, sizeof err);
        const uint32_t *refs[PSB_MAX_HUMANS];
        mdc_seg_metrics mean;
        mdc_diag d;
        acc model_h;
        uint32_t *one;
        if (got == 0) continue;
        if (got < 0) {
            fprintf(stderr, "psb_humans: %s\n", err);
            return 1;
        }
        memset(&model_h, 0, sizeof model_h);
        mean.struct_size = sizeof mean;
        for (size_t h = 0; h < pm.human_count; ++h) {
            size_t n = 0;
            double v[M_COUNT];
            for (size_t r = 0; r < pm.human_count; ++r)
                if (r != h) refs[n++] = pm.humans[r];
            if (mdc_seg_compare_many(pm.mesh, pm.humans[h], refs, n, NULL, &mean, &d) != MDC_OK) {
                fprintf(stderr, "psb_humans: %s: %s\n", pm.name, d.message);
                psb_free(&pm);
                return 1;
            }
            to_array(&mean, v);
            acc_add(&model_h, v);
        }
        one = (uint32_t *)calloc(pm.faces, sizeof *one);
        for (size_t r = 0; r < pm.human_count; ++r) refs[r] = pm.humans[r];
        if (!one || mdc_seg_compare_many(pm.mesh, one, refs, pm.human_count, NULL, &mean, &d) != MDC_OK) {
            fprintf(stderr, "psb_humans: %s: %s\n", pm.name, one ? d.message : "out of memory");
            free(one);
            psb_free(&pm);
            return 1;
        }
        free(one);
        acc_mean(&model_h, vh);
        to_array(&mean, vo);
        print_row(pm.name, "humans", pm.human_count, vh, json, first);
        print_row(pm.name, "one", pm.human_count, vo, json, 0);
        first = 0;
        acc_add(&all_h, vh);
        acc_add(&all_o, vo);
        ++models;
        psb_free(&pm);
    }
    acc_mean(&all_h, vh);
    acc_mean(&all_o, vo);
    if (models > 0) {
        print_row("mean", "humans", models, vh, json, first);
        print_row("mean", "one", models, vo, json, 0);
    }
    if (json) printf("],\n \"models\": %zu}\n", models);
    else if (models == 0) printf("no PSB model found in %s\n", dir);

    if (check) {
        if (models == 0) {
            printf("skip: no PSB model in %s\n", dir);
            return 77;
        }
        if (models != psb_model_count()) {
            fprintf(stderr, "psb_humans: --check needs all %zu models in %s (found %zu)\n",
                    psb_model_count(), dir, models);
            rc = 1;
        } else if (!(fabs(vh[M_RI] - 0.0661) <= 0.002) || !(fabs(vo[M_RI] - 0.6833) <= 0.002)) {
            fprintf(stderr,
                    "psb_humans: mean RI humans %.4f (want 0.0661), one segment %.4f (want 0.6833)\n",
                    vh[M_RI], vo[M_RI]);
            rc = 1;
        }
    }
    return rc;
}
