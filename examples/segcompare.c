/* segcompare: score a segmentation of a mesh against one or more reference
 * segmentations with the Princeton Segmentation Benchmark metrics.
 *
 *   segcompare [--json] MESH TEST.seg REF.seg [REF.seg ...]
 *
 * Text output, one "NAME value" per line: "mesh", "faces", "test",
 * "test_segments"; per reference "ref FILE", "segments K" and the seven
 * metrics RI HD Rm Rf CD GCE LCE; then "mean N" (N references) and the
 * seven means. An undefined cut discrepancy prints as "nan" (JSON: null).
 * The mesh is read with cleanup off, so that face i of the file is label i
 * of every .seg file, as the benchmark numbers them. Only the public API is
 * used. */
#include "meshdecomp/meshdecomp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const metric_names[7] = {"RI", "HD", "Rm", "Rf", "CD", "GCE", "LCE"};

static void metric_values(const mdc_seg_metrics *m, double v[7])
{
    v[0] = m->rand_index;
    v[1] = m->hamming;
    v[2] = m->hamming_rm;
    v[3] = m->hamming_rf;
    v[4] = m->cut_discrepancy;
    v[5] = m->gce;
    v[6] = m->lce;
}

static void print_value(FILE *out, double x, int json)
{
    if (isfinite(x)) fprintf(out, "%.9g", x);
    else fputs(json ? "null" : "nan", out);
}

static void print_text_block(FILE *out, const mdc_seg_metrics *m)
{
    double v[7];
    metric_values(m, v);
    for (int i = 0; i < 7; ++i) {
        fprintf(out, "%s ", metric_names[i]);
        print_value(out, v[i], 0);
        fputc('\n', out);
    }
}

static void print_json_string(FILE *out, const char *s)
{
    fputc('"', out);
    for (const unsigned char *c = (const unsigned char *)s; *c; ++c) {
        if (*c == '"' || *c == '\\') fprintf(out, "\\%c", *c);
        else if (*c < 0x20) fprintf(out, "\\u%04x", *c);
        else fputc(*c, out);
    }
    fputc('"', out);
}

static void print_json_metrics(FILE *out, const mdc_seg_metrics *m)
{
    double v[7];
    metric_values(m, v);
    for (int i = 0; i < 7; ++i) {
        fprintf(out, "%s\"%s\": ", i ? ", " : "", metric_names[i]);
        print_value(out, v[i], 1);
    }
}

static void usage(FILE *out)
{
    fputs("usage: segcompare [--json] MESH TEST.seg REF.seg [REF.seg ...]\n"
          "  Compares TEST against each REF (one label per face of MESH) and\n"
          "  prints RI HD Rm Rf CD GCE LCE for each, then their mean.\n",
          out);
}

/* Reports a failed call on one line: "segcompare: FILE[:LINE]: message". */
static int fail(const char *file, mdc_status st, const mdc_diag *d)
{
    fprintf(stderr, "segcompare: %s", file);
    if (d->line != MDC_DIAG_NONE) fprintf(stderr, ":%llu", (unsigned long long)d->line);
    fprintf(stderr, ": %s\n", d->message[0] ? d->message : mdc_status_string(st));
    return 1;
}

int main(int argc, char **argv)
{
    const char *paths[3 + 4096];
    size_t npaths = 0, nref, nfaces;
    int json = 0, rc = 1;
    mdc_mesh_params mp;
    mdc_mesh *mesh = NULL;
    mdc_diag d;
    mdc_status st;
    uint32_t **labels = NULL;
    mdc_seg_metrics *per = NULL, mean;

    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--json") == 0) {
            json = 1;
        } else if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] == '-' && argv[i][1] == '-' && argv[i][2] != '\0') {
            fprintf(stderr, "segcompare: unknown option %s\n", argv[i]);
            return 2;
        } else {
            if (npaths == sizeof paths / sizeof paths[0]) {
                fprintf(stderr, "segcompare: too many files (at most %zu references)\n",
                        sizeof paths / sizeof paths[0] - 2);
                return 2;
            }
            paths[npaths++] = argv[i];
        }
    }
    if (npaths < 3) {
        usage(stderr);
        return 2;
    }
    nref = npaths - 2;

    MDC_MESH_PARAMS_INIT(&mp);
    mp.cleanup = 0;
    st = mdc_mesh_read_file(paths[0], MDC_FORMAT_AUTO, &mp, &mesh, &d);
    if (st != MDC_OK) return fail(paths[0], st, &d);
    nfaces = mdc_mesh_input_face_count(mesh);

    labels = (uint32_t **)calloc(nref + 1, sizeof *labels);
    per = (mdc_seg_metrics *)calloc(nref, sizeof *per);
    if (!labels || !per) {
        fprintf(stderr, "segcompare: out of memory\n");
        goto done;
    }
    for (size_t i = 0; i <= nref; ++i) {
        size_t count = 0;
        st = mdc_seg_read_file(paths[1 + i], nfaces, NULL, &labels[i], &count, &d);
        if (st != MDC_OK) {
            fail(paths[1 + i], st, &d);
            goto done;
        }
    }
    for (size_t i = 0; i < nref; ++i) per[i].struct_size = sizeof per[i];
    mean.struct_size = sizeof mean;
    st = mdc_seg_compare_many(mesh, labels[0], (const uint32_t *const *)(labels + 1), nref, per,
                              &mean, &d);
    if (st != MDC_OK) {
        fail(paths[0], st, &d);
        goto done;
    }

    if (json) {
        printf("{\"mesh\": ");
        print_json_string(stdout, paths[0]);
        printf(", \"faces\": %zu, \"test\": ", nfaces);
        print_json_string(stdout, paths[1]);
        printf(", \"test_segments\": %u,\n \"refs\": [", (unsigned)mean.test_segments);
        for (size_t i = 0; i < nref; ++i) {
            printf("%s\n  {\"file\": ", i ? "," : "");
            print_json_string(stdout, paths[2 + i]);
            printf(", \"segments\": %u, ", (unsigned)per[i].ref_segments);
            print_json_metrics(stdout, &per[i]);
            printf("}");
        }
        printf("],\n \"mean\": {\"refs\": %zu, ", nref);
        print_json_metrics(stdout, &mean);
        printf("}}\n");
    } else {
        printf("mesh %s\nfaces %zu\n", paths[0], nfaces);
        printf("test %s\ntest_segments %u\n", paths[1], (unsigned)mean.test_segments);
        for (size_t i = 0; i < nref; ++i) {
            printf("ref %s\nsegments %u\n", paths[2 + i], (unsigned)per[i].ref_segments);
            print_text_block(stdout, &per[i]);
        }
        printf("mean %zu\n", nref);
        print_text_block(stdout, &mean);
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "segcompare: cannot write the output\n");
        goto done;
    }
    rc = 0;

done:
    if (labels)
        for (size_t i = 0; i <= nref; ++i) mdc_free(NULL, labels[i]);
    free(labels);
    free(per);
    mdc_mesh_free(mesh);
    return rc;
}
