/* quality: runs decomposers over every synthetic shape and every PSB model
 * available and scores them with the benchmark metrics: against the shape's
 * ground-truth parts, and against the mean over a PSB model's humans.
 *
 *   quality [--decomposer NAME]... [--faces N[,N...]] [--seed S]
 *           [--shapes NAME[,NAME...]] [--psb-dir DIR]... [--no-psb]
 *           [--no-shapes] [--param NAME=VALUE]... [--cv GRID]
 *           [--max-ri X] [--max-ri-mean X] [--psb-ri-mean LO:HI]
 *           [--max-category-ri X] [--shapes-ri-mean LO:HI] [--exact-parts]
 *           [--require-psb] [--json] [--list]
 *
 * PSB folders are read in either layout (tests/quality/qcommon.h); the
 * table then has a row per model, a row per category (the mean over its
 * models) and the means over models and over categories. --cv GRID scores
 * leave-one-category-out cross-validation over a grid of parameter sets:
 * for each category, the set with the least mean RI over the models of the
 * other categories is chosen, and scores the held-out category's models.
 *
 * Thresholds make it a test: any one missed prints a FAIL line on stderr
 * and the exit status is 1. Public API only. */
#include "qcommon.h"

#include "meshdecomp/meshdecomp_experimental.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ---- decomposers ---------------------------------------------------------- */

/* A decomposer writes one label per input face of the mesh. */
typedef mdc_status (*decomposer_fn)(const mdc_mesh *mesh, const mdc_decomp_params *params,
                                    uint32_t *labels, mdc_diag *diag);

typedef struct decomposer {
    const char *name;
    decomposer_fn fn;
    const char *about;
} decomposer;

static mdc_status decompose_one(const mdc_mesh *mesh, const mdc_decomp_params *params,
                                uint32_t *labels, mdc_diag *diag)
{
    (void)diag;
    (void)params;
    memset(labels, 0, mdc_mesh_input_face_count(mesh) * sizeof *labels);
    return MDC_OK;
}

static mdc_status decompose_parts(const mdc_mesh *mesh, const mdc_decomp_params *params,
                                  uint32_t *labels, mdc_diag *diag)
{
    const uint32_t *rep = mdc_mesh_input_face_map(mesh), *part = mdc_mesh_triangle_parts(mesh);
    (void)diag;
    (void)params;
    for (size_t f = 0; f < mdc_mesh_input_face_count(mesh); ++f)
        labels[f] = rep[f] == MDC_MESH_NONE ? 0 : part[rep[f]];
    return MDC_OK;
}

/* The library's decomposer, with its default parameters unless --param
 * or --cv set some. */
static mdc_status decompose_li2001(const mdc_mesh *mesh, const mdc_decomp_params *params,
                                   uint32_t *labels, mdc_diag *diag)
{
    mdc_decomp *dc = NULL;
    const uint32_t *l;
    mdc_status st = mdc_decompose(mesh, params, &dc, diag);
    if (st != MDC_OK) return st;
    l = mdc_decomp_face_labels(dc);
    if (l) memcpy(labels, l, mdc_mesh_input_face_count(mesh) * sizeof *labels);
    else memset(labels, 0, mdc_mesh_input_face_count(mesh) * sizeof *labels);
    mdc_decomp_free(dc);
    return MDC_OK;
}

/* The decomposers this harness knows. A new one is one line here (and, for
 * one that is not a plain function yet, a small adapter above). */
static const decomposer decomposers[] = {
    {"one", decompose_one, "every face in one segment"},
    {"parts", decompose_parts, "one segment per connected part"},
    {"li2001", decompose_li2001, "mdc_decompose (default parameters unless --param)"},
};
#define DECOMPOSER_COUNT (sizeof decomposers / sizeof decomposers[0])

/* ---- parameters ----------------------------------------------------------- */

/* The fields of mdc_decomp_params that --param and --cv may set. */
typedef struct param_field {
    const char *name;
    size_t offset;
    int kind; /* 0 double, 1 uint32_t, 2 int, 3 enum (int-sized) */
} param_field;

#define PF(name, kind) {#name, offsetof(mdc_decomp_params, name), kind}
static const param_field param_fields[] = {
    PF(fixed_step, 0),         PF(smoothing_width, 1),   PF(max_turn_degrees, 0),
    PF(critical_jump, 0),      PF(noise_threshold, 0),   PF(min_component_area, 0),
    PF(split_cut_triangles, 2), PF(advance, 3),          PF(measure, 3),
    PF(smoothing, 3),          PF(paper_only, 2),        PF(crease_angle, 0),
    PF(crease_bridge, 0),      PF(crease_strength, 0),
    PF(crease_band, 0),
};
#undef PF
#define PARAM_FIELD_COUNT (sizeof param_fields / sizeof param_fields[0])

/* Sets one "name=value" on p; 0 on an unknown name or a bad value. */
static int param_set(mdc_decomp_params *p, const char *s, size_t len)
{
    char buf[128], *eq, *e;
    double x;
    if (len >= sizeof buf) return 0;
    memcpy(buf, s, len);
    buf[len] = '\0';
    eq = strchr(buf, '=');
    if (!eq) return 0;
    *eq = '\0';
    x = strtod(eq + 1, &e);
    if (e == eq + 1 || *e != '\0' || !isfinite(x)) return 0;
    for (size_t i = 0; i < PARAM_FIELD_COUNT; ++i) {
        char *field;
        if (strcmp(param_fields[i].name, buf) != 0) continue;
        field = (char *)p + param_fields[i].offset;
        switch (param_fields[i].kind) {
        case 0: memcpy(field, &x, sizeof x); break;
        case 1: {
            uint32_t u = (uint32_t)(x < 0 ? 0 : x > 4e9 ? 4e9 : x);
            memcpy(field, &u, sizeof u);
            break;
        }
        default: {
            int v = (int)(x < -1e9 ? -1e9 : x > 1e9 ? 1e9 : x);
            memcpy(field, &v, sizeof v);
            break;
        }
        }
        return 1;
    }
    return 0;
}

/* Applies a comma list of name=value to p. */
static int params_apply(mdc_decomp_params *p, const char *list)
{
    while (*list) {
        const char *e = strchr(list, ',');
        size_t len = e ? (size_t)(e - list) : strlen(list);
        if (len && !param_set(p, list, len)) return 0;
        if (!e) break;
        list = e + 1;
    }
    return 1;
}

/* ---- results -------------------------------------------------------------- */

typedef struct row {
    char group[8];  /* "shape" or "psb" */
    char name[64];
    char category[32];
    size_t faces;
    uint32_t expected, found;
    double ri, hd, cd, gce, lce;
    double seconds; /* decomposer time */
} row;

typedef struct rows {
    row *v;
    size_t n, cap;
} rows;

static row *rows_add(rows *r)
{
    if (r->n == r->cap) {
        size_t cap = r->cap ? 2 * r->cap : 64;
        row *v = (row *)realloc(r->v, cap * sizeof *v);
        if (!v) return NULL;
        r->v = v;
        r->cap = cap;
    }
    memset(&r->v[r->n], 0, sizeof r->v[0]);
    return &r->v[r->n++];
}

typedef struct means {
    size_t n, ncd;
    double ri, hd, cd, gce, lce, found, expected, seconds;
} means;

/* Means over the rows of `group` (and of `category`, unless NULL). */
static means means_of(const rows *r, const char *group, const char *category)
{
    means m;
    memset(&m, 0, sizeof m);
    for (size_t i = 0; i < r->n; ++i) {
        const row *x = &r->v[i];
        if (strcmp(x->group, group) != 0) continue;
        if (category && strcmp(x->category, category) != 0) continue;
        m.ri += x->ri;
        m.hd += x->hd;
        m.gce += x->gce;
        m.lce += x->lce;
        m.found += x->found;
        m.expected += x->expected;
        m.seconds += x->seconds;
        if (!isnan(x->cd)) {
            m.cd += x->cd;
            m.ncd++;
        }
        m.n++;
    }
    if (m.n) {
        double n = (double)m.n;
        m.ri /= n;
        m.hd /= n;
        m.gce /= n;
        m.lce /= n;
        m.found /= n;
        m.expected /= n;
    } else {
        m.ri = m.hd = m.gce = m.lce = m.found = m.expected = NAN;
    }
    m.cd = m.ncd ? m.cd / (double)m.ncd : NAN;
    return m;
}

/* The distinct categories of the psb rows, in first-seen order. */
static size_t categories_of(const rows *r, const char **out, size_t cap)
{
    size_t n = 0;
    for (size_t i = 0; i < r->n; ++i) {
        size_t k;
        if (strcmp(r->v[i].group, "psb") != 0) continue;
        for (k = 0; k < n; ++k)
            if (strcmp(out[k], r->v[i].category) == 0) break;
        if (k == n && n < cap) out[n++] = r->v[i].category;
    }
    return n;
}

/* The mean over categories of the category means. */
static double category_mean_ri(const rows *r)
{
    const char *cats[256];
    size_t n = categories_of(r, cats, 256);
    double s = 0;
    for (size_t k = 0; k < n; ++k) s += means_of(r, "psb", cats[k]).ri;
    return n ? s / (double)n : NAN;
}

/* ---- options -------------------------------------------------------------- */

#define MAX_PSB_DIRS 8

typedef struct options {
    int use[DECOMPOSER_COUNT];
    uint64_t faces[16];
    size_t nfaces;
    uint64_t seed;
    const char *shapes; /* comma list or NULL: all */
    const char *psb_dirs[MAX_PSB_DIRS];
    size_t npsb_dirs;
    const char *cv; /* ';'-separated parameter sets, or NULL */
    mdc_decomp_params params;
    int psb, run_shapes, json, exact_parts, require_psb, skip_without_psb;
    double max_ri, max_ri_mean, max_category_ri;
    double psb_lo, psb_hi, shapes_lo, shapes_hi;
} options;

static void usage(FILE *f)
{
    fputs("usage: quality [options]\n"
          "  --decomposer NAME    run this decomposer (repeatable; default: all)\n"
          "  --faces N[,N...]     synthetic shape sizes in triangles (default 10000)\n"
          "  --seed S             shape pose seed (default 0: canonical pose)\n"
          "  --shapes A,B,...     only these shapes (default: every shape)\n"
          "  --psb-dir DIR        a PSB folder, either layout (repeatable; default\n"
          "                       ../shared/data/meshes)\n"
          "  --no-psb, --no-shapes\n"
          "  --param NAME=VALUE   set a field of mdc_decomp_params (repeatable; comma\n"
          "                       lists too): ",
          f);
    for (size_t i = 0; i < PARAM_FIELD_COUNT; ++i)
        fprintf(f, "%s%s", param_fields[i].name, i + 1 < PARAM_FIELD_COUNT ? ", " : "\n");
    fputs("  --cv GRID            leave-one-category-out cross-validation over the\n"
          "                       parameter sets of GRID, ';'-separated, each a comma\n"
          "                       list of NAME=VALUE (an empty set is the defaults)\n"
          "  --max-ri X           fail when a row's RI exceeds X\n"
          "  --max-ri-mean X      fail when a group's mean RI exceeds X\n"
          "  --psb-ri-mean LO:HI  fail unless the PSB mean RI lies in [LO, HI]\n"
          "  --max-category-ri X  fail when a PSB category's mean RI exceeds X\n"
          "  --shapes-ri-mean LO:HI  the same for the synthetic shapes\n"
          "  --exact-parts        fail when a shape's found parts differ from expected\n"
          "  --require-psb        fail when no PSB model is found (default: skip)\n"
          "  --skip-without-psb   exit 77 (a skipped test) when no PSB model is found\n"
          "  --json               one JSON object instead of the table\n"
          "  --list               list decomposers and shapes, then exit\n",
          f);
}

static int parse_double(const char *s, double *out)
{
    char *e;
    double x = strtod(s, &e);
    if (e == s || *e != '\0' || !isfinite(x)) return 0;
    *out = x;
    return 1;
}

static int parse_range(const char *s, double *lo, double *hi)
{
    char buf[128];
    char *colon;
    if (strlen(s) >= sizeof buf) return 0;
    strcpy(buf, s);
    colon = strchr(buf, ':');
    if (!colon) return 0;
    *colon = '\0';
    return parse_double(buf, lo) && parse_double(colon + 1, hi) && *lo <= *hi;
}

static int parse_faces(const char *s, options *o)
{
    o->nfaces = 0;
    while (*s) {
        char *e;
        unsigned long long x = strtoull(s, &e, 10);
        if (e == s || (*e != ',' && *e != '\0') || x == 0 || o->nfaces == 16) return 0;
        o->faces[o->nfaces++] = x;
        s = *e ? e + 1 : e;
    }
    return o->nfaces > 0;
}

static int in_list(const char *list, const char *name)
{
    size_t n = strlen(name);
    const char *p = list;
    while (*p) {
        const char *e = strchr(p, ',');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len == n && strncmp(p, name, n) == 0) return 1;
        if (!e) break;
        p = e + 1;
    }
    return 0;
}

/* ---- running -------------------------------------------------------------- */

static double now(void)
{
    struct timespec ts;
    if (timespec_get(&ts, TIME_UTC) != TIME_UTC) return 0.0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Runs one decomposer on `mesh` and scores it against refs; fills r. */
static int score(const decomposer *dc, const mdc_decomp_params *params, const mdc_mesh *mesh,
                 const uint32_t *const *refs, size_t nref, row *r, char *err, size_t err_size)
{
    size_t n = mdc_mesh_input_face_count(mesh);
    uint32_t *labels = (uint32_t *)calloc(n ? n : 1, sizeof *labels);
    mdc_seg_metrics mean;
    mdc_diag d;
    mdc_status st;
    double t0;
    if (!labels) {
        snprintf(err, err_size, "out of memory");
        return 0;
    }
    t0 = now();
    st = dc->fn(mesh, params, labels, &d);
    r->seconds = now() - t0;
    if (st != MDC_OK) {
        snprintf(err, err_size, "decomposer %s: %s", dc->name, d.message);
        free(labels);
        return 0;
    }
    mean.struct_size = sizeof mean;
    st = mdc_seg_compare_many(mesh, labels, refs, nref, NULL, &mean, &d);
    free(labels);
    if (st != MDC_OK) {
        snprintf(err, err_size, "metrics: %s", d.message);
        return 0;
    }
    r->faces = n;
    r->found = mean.test_segments;
    r->expected = mean.ref_segments;
    r->ri = mean.rand_index;
    r->hd = mean.hamming;
    r->cd = mean.cut_discrepancy;
    r->gce = mean.gce;
    r->lce = mean.lce;
    return 1;
}

static int run_shapes(const decomposer *dc, const options *o, rows *out, size_t *expected_rows,
                      char *err, size_t err_size)
{
    for (size_t k = 0; k < o->nfaces; ++k)
        for (size_t i = 0; i < mdc_shape_count(); ++i) {
            mdc_shape_info info;
            mdc_shape_params sp;
            mdc_shape *shape = NULL;
            mdc_mesh_params mp;
            mdc_mesh *mesh = NULL;
            mdc_diag d;
            const uint32_t *refs[1];
            row *r;
            int ok;
            info.struct_size = sizeof info;
            if (mdc_shape_get_info(i, &info) != MDC_OK) {
                snprintf(err, err_size, "shape %zu: no info", i);
                return 0;
            }
            if (o->shapes && !in_list(o->shapes, info.name)) continue;
            ++*expected_rows;
            MDC_SHAPE_PARAMS_INIT(&sp);
            sp.target_faces = o->faces[k];
            sp.seed = o->seed;
            if (mdc_shape_generate(info.name, &sp, &shape, &d) != MDC_OK) {
                snprintf(err, err_size, "shape %s at %llu faces: %s", info.name,
                         (unsigned long long)o->faces[k], d.message);
                return 0;
            }
            MDC_MESH_PARAMS_INIT(&mp);
            mp.cleanup = 0; /* triangle i of the mesh is triangle i of the shape */
            if (mdc_mesh_create(shape->positions, MDC_FLOAT64, shape->vertex_count, 0,
                                shape->triangles, shape->triangle_count, &mp, &mesh, &d) != MDC_OK) {
                snprintf(err, err_size, "shape %s: mesh: %s", info.name, d.message);
                mdc_shape_free(shape);
                return 0;
            }
            r = rows_add(out);
            refs[0] = shape->labels;
            ok = r != NULL;
            if (ok) {
                strcpy(r->group, "shape");
                snprintf(r->name, sizeof r->name, "%s", shape->name);
                ok = score(dc, &o->params, mesh, refs, 1, r, err, err_size);
                r->expected = shape->part_count;
            } else {
                snprintf(err, err_size, "out of memory");
            }
            mdc_mesh_free(mesh);
            mdc_shape_free(shape);
            if (!ok) return 0;
        }
    return 1;
}

/* Scores dc on every model of the PSB folders; params NULL: o->params. */
static int run_psb(const decomposer *dc, const options *o, const mdc_decomp_params *params,
                   rows *out, char *err, size_t err_size)
{
    for (size_t di = 0; di < o->npsb_dirs; ++di) {
        psb_set set;
        if (psb_set_open(o->psb_dirs[di], &set, err, err_size) < 0) return 0;
        for (size_t i = 0; i < set.n; ++i) {
            psb_model pm;
            row *r;
            int ok;
            if (psb_load_entry(&set.v[i], &pm, err, err_size) < 0) {
                psb_set_close(&set);
                return 0;
            }
            r = rows_add(out);
            ok = r != NULL;
            if (ok) {
                strcpy(r->group, "psb");
                snprintf(r->name, sizeof r->name, "%s", pm.name);
                snprintf(r->category, sizeof r->category, "%s", pm.category);
                ok = score(dc, params ? params : &o->params, pm.mesh,
                           (const uint32_t *const *)pm.humans, pm.human_count, r, err, err_size);
            } else {
                snprintf(err, err_size, "out of memory");
            }
            psb_free(&pm);
            if (!ok) {
                psb_set_close(&set);
                return 0;
            }
        }
        psb_set_close(&set);
    }
    return 1;
}

/* ---- output --------------------------------------------------------------- */

static void print_num(double x, int json)
{
    if (json) {
        if (isnan(x)) printf("null");
        else printf("%.6f", x);
    } else {
        if (isnan(x)) printf(" %8s", "-");
        else printf(" %8.4f", x);
    }
}

static void print_metrics(double ri, double hd, double cd, double gce, double lce)
{
    print_num(ri, 0);
    print_num(hd, 0);
    print_num(cd, 0);
    print_num(gce, 0);
    print_num(lce, 0);
}

static void print_table(const decomposer *dc, const rows *r)
{
    const char *groups[2] = {"shape", "psb"};
    const char *cats[256];
    size_t ncat = categories_of(r, cats, 256);
    printf("decomposer %s (%s)\n", dc->name, dc->about);
    printf("%-6s %-16s %-10s %8s %8s %6s %8s %8s %8s %8s %8s\n", "group", "name", "category",
           "faces", "expected", "found", "RI", "HD", "CD", "GCE", "LCE");
    for (int g = 0; g < 2; ++g) {
        means m = means_of(r, groups[g], NULL);
        if (m.n == 0) continue;
        for (size_t i = 0; i < r->n; ++i) {
            const row *x = &r->v[i];
            if (strcmp(x->group, groups[g]) != 0) continue;
            printf("%-6s %-16s %-10s %8zu %8u %6u", x->group, x->name, x->category, x->faces,
                   (unsigned)x->expected, (unsigned)x->found);
            print_metrics(x->ri, x->hd, x->cd, x->gce, x->lce);
            printf("\n");
        }
        printf("%-6s %-27s %8s %8.1f %6.1f", "mean", g == 0 ? "shapes" : "psb models", "",
               m.expected, m.found);
        print_metrics(m.ri, m.hd, m.cd, m.gce, m.lce);
        printf("   (%zu rows, %.2f s)\n", m.n, m.seconds);
    }
    if (ncat > 1) {
        double s[5] = {0, 0, 0, 0, 0}, ncd = 0;
        printf("\n%-6s %-27s %8s %8s %6s %8s %8s %8s %8s %8s\n", "", "category", "models",
               "humans", "found", "RI", "HD", "CD", "GCE", "LCE");
        for (size_t k = 0; k < ncat; ++k) {
            means m = means_of(r, "psb", cats[k]);
            printf("%-6s %-27s %8zu %8.1f %6.1f", "cat", cats[k], m.n, m.expected, m.found);
            print_metrics(m.ri, m.hd, m.cd, m.gce, m.lce);
            printf("\n");
            s[0] += m.ri;
            s[1] += m.hd;
            if (!isnan(m.cd)) {
                s[2] += m.cd;
                ncd += 1;
            }
            s[3] += m.gce;
            s[4] += m.lce;
        }
        printf("%-6s %-27s %8zu %8s %6s", "mean", "over categories", ncat, "", "");
        print_metrics(s[0] / (double)ncat, s[1] / (double)ncat, ncd ? s[2] / ncd : NAN,
                      s[3] / (double)ncat, s[4] / (double)ncat);
        printf("\n");
    }
}

static void print_json(const decomposer *dc, const rows *r, int first)
{
    const char *groups[2] = {"shape", "psb"};
    printf("%s\n  {\"decomposer\": ", first ? "" : ",");
    json_string(stdout, dc->name);
    printf(", \"rows\": [");
    for (size_t i = 0; i < r->n; ++i) {
        const row *x = &r->v[i];
        printf("%s\n    {\"group\": \"%s\", \"name\": ", i ? "," : "", x->group);
        json_string(stdout, x->name);
        printf(", \"category\": ");
        json_string(stdout, x->category);
        printf(", \"faces\": %zu, \"expected\": %u, \"found\": %u, \"RI\": ", x->faces,
               (unsigned)x->expected, (unsigned)x->found);
        print_num(x->ri, 1);
        printf(", \"HD\": ");
        print_num(x->hd, 1);
        printf(", \"CD\": ");
        print_num(x->cd, 1);
        printf(", \"GCE\": ");
        print_num(x->gce, 1);
        printf(", \"LCE\": ");
        print_num(x->lce, 1);
        printf(", \"seconds\": %.4f}", x->seconds);
    }
    printf("],\n   \"means\": {");
    for (int g = 0; g < 2; ++g) {
        means m = means_of(r, groups[g], NULL);
        printf("%s\"%s\": {\"rows\": %zu, \"RI\": ", g ? ", " : "", g == 0 ? "shapes" : "psb", m.n);
        print_num(m.ri, 1);
        printf(", \"HD\": ");
        print_num(m.hd, 1);
        printf(", \"CD\": ");
        print_num(m.cd, 1);
        printf(", \"GCE\": ");
        print_num(m.gce, 1);
        printf(", \"LCE\": ");
        print_num(m.lce, 1);
        printf("}");
    }
    printf(", \"psb_categories_RI\": ");
    print_num(category_mean_ri(r), 1);
    printf("}}");
}

/* ---- cross-validation ------------------------------------------------------ */

/* Leave-one-category-out over the parameter sets of o->cv: prints, for each
 * held-out category, the set chosen on the others and the held-out score,
 * then the cross-validated means. Returns 0 on failure (message in err). */
static int run_cv(const decomposer *dc, const options *o, char *err, size_t err_size)
{
    rows grid[64];
    const char *specs[64];
    size_t spec_len[64], nset = 0;
    const char *p = o->cv;
    const char *cats[256];
    size_t ncat;
    double total = 0, cat_total = 0;
    size_t total_n = 0;
    int ok = 1;
    for (;;) {
        const char *e = strchr(p, ';');
        if (nset == 64) {
            snprintf(err, err_size, "--cv: more than 64 parameter sets");
            return 0;
        }
        specs[nset] = p;
        spec_len[nset++] = e ? (size_t)(e - p) : strlen(p);
        if (!e) break;
        p = e + 1;
    }
    memset(grid, 0, sizeof grid);
    for (size_t s = 0; s < nset && ok; ++s) {
        mdc_decomp_params prm = o->params;
        char spec[512];
        if (spec_len[s] >= sizeof spec) {
            snprintf(err, err_size, "--cv: parameter set %zu too long", s);
            ok = 0;
            break;
        }
        memcpy(spec, specs[s], spec_len[s]);
        spec[spec_len[s]] = '\0';
        if (!params_apply(&prm, spec)) {
            snprintf(err, err_size, "--cv: bad parameter set '%s'", spec);
            ok = 0;
            break;
        }
        ok = run_psb(dc, o, &prm, &grid[s], err, err_size);
        if (ok)
            printf("cv set %-2zu %-40s mean RI %.4f over %zu models, %.4f over categories\n", s,
                   spec[0] ? spec : "(defaults)", means_of(&grid[s], "psb", NULL).ri,
                   grid[s].n, category_mean_ri(&grid[s]));
    }
    if (!ok) {
        for (size_t s = 0; s < nset; ++s) free(grid[s].v);
        return 0;
    }
    ncat = categories_of(&grid[0], cats, 256);
    for (size_t k = 0; k < ncat; ++k) {
        size_t best = 0;
        double best_ri = INFINITY;
        means held;
        for (size_t s = 0; s < nset; ++s) {
            /* the mean over the models of every other category */
            double sum = 0;
            size_t n = 0;
            for (size_t i = 0; i < grid[s].n; ++i) {
                if (strcmp(grid[s].v[i].category, cats[k]) == 0) continue;
                sum += grid[s].v[i].ri;
                ++n;
            }
            if (n && sum / (double)n < best_ri) {
                best_ri = sum / (double)n;
                best = s;
            }
        }
        held = means_of(&grid[best], "psb", cats[k]);
        printf("cv held out %-10s chose set %-2zu (train RI %.4f): held-out RI %.4f over %zu\n",
               cats[k], best, best_ri, held.ri, held.n);
        total += held.ri * (double)held.n;
        total_n += held.n;
        cat_total += held.ri;
    }
    printf("cv mean RI %.4f over %zu models, %.4f over %zu categories\n",
           total_n ? total / (double)total_n : NAN, total_n,
           ncat ? cat_total / (double)ncat : NAN, ncat);
    for (size_t s = 0; s < nset; ++s) free(grid[s].v);
    return 1;
}

/* ---- thresholds ----------------------------------------------------------- */

static int check(const decomposer *dc, const options *o, const rows *r)
{
    int failures = 0;
    means ms = means_of(r, "shape", NULL), mp = means_of(r, "psb", NULL);
    const char *cats[256];
    size_t ncat = categories_of(r, cats, 256);
    for (size_t i = 0; i < r->n; ++i) {
        const row *x = &r->v[i];
        if (x->ri > o->max_ri) {
            fprintf(stderr, "FAIL %s: %s %s: RI %.4f > %.4f\n", dc->name, x->group, x->name, x->ri,
                    o->max_ri);
            ++failures;
        }
        if (o->exact_parts && strcmp(x->group, "shape") == 0 && x->found != x->expected) {
            fprintf(stderr, "FAIL %s: shape %s (%zu faces): found %u parts, expected %u\n",
                    dc->name, x->name, x->faces, (unsigned)x->found, (unsigned)x->expected);
            ++failures;
        }
    }
    for (size_t k = 0; k < ncat; ++k) {
        means m = means_of(r, "psb", cats[k]);
        if (m.ri > o->max_category_ri) {
            fprintf(stderr, "FAIL %s: category %s: mean RI %.4f > %.4f\n", dc->name, cats[k],
                    m.ri, o->max_category_ri);
            ++failures;
        }
    }
    if (ms.n && ms.ri > o->max_ri_mean) {
        fprintf(stderr, "FAIL %s: shapes mean RI %.4f > %.4f\n", dc->name, ms.ri, o->max_ri_mean);
        ++failures;
    }
    if (mp.n && mp.ri > o->max_ri_mean) {
        fprintf(stderr, "FAIL %s: psb mean RI %.4f > %.4f\n", dc->name, mp.ri, o->max_ri_mean);
        ++failures;
    }
    if (ms.n && !(ms.ri >= o->shapes_lo && ms.ri <= o->shapes_hi)) {
        fprintf(stderr, "FAIL %s: shapes mean RI %.4f outside [%.4f, %.4f]\n", dc->name, ms.ri,
                o->shapes_lo, o->shapes_hi);
        ++failures;
    }
    if (mp.n && !(mp.ri >= o->psb_lo && mp.ri <= o->psb_hi)) {
        fprintf(stderr, "FAIL %s: psb mean RI %.4f outside [%.4f, %.4f]\n", dc->name, mp.ri,
                o->psb_lo, o->psb_hi);
        ++failures;
    }
    if (o->psb && mp.n == 0 && o->require_psb) {
        fprintf(stderr, "FAIL %s: no PSB model in the PSB folders\n", dc->name);
        ++failures;
    }
    return failures;
}

int main(int argc, char **argv)
{
    options o;
    int any_use = 0, failures = 0, first = 1, list = 0;
    char err[1024];

    memset(&o, 0, sizeof o);
    o.faces[0] = 10000;
    o.nfaces = 1;
    o.psb = o.run_shapes = 1;
    o.max_ri = o.max_ri_mean = o.max_category_ri = INFINITY;
    o.psb_lo = o.shapes_lo = -INFINITY;
    o.psb_hi = o.shapes_hi = INFINITY;
    MDC_DECOMP_PARAMS_INIT(&o.params);
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int ok = 1, takes = 1;
        if (strcmp(a, "--decomposer") == 0 && v) {
            size_t k;
            for (k = 0; k < DECOMPOSER_COUNT; ++k)
                if (strcmp(decomposers[k].name, v) == 0) break;
            ok = k < DECOMPOSER_COUNT;
            if (ok) o.use[k] = any_use = 1;
        } else if (strcmp(a, "--faces") == 0 && v) {
            ok = parse_faces(v, &o);
        } else if (strcmp(a, "--seed") == 0 && v) {
            char *e;
            o.seed = strtoull(v, &e, 10);
            ok = e != v && *e == '\0';
        } else if (strcmp(a, "--shapes") == 0 && v) {
            o.shapes = v;
        } else if (strcmp(a, "--psb-dir") == 0 && v) {
            ok = o.npsb_dirs < MAX_PSB_DIRS;
            if (ok) o.psb_dirs[o.npsb_dirs++] = v;
        } else if (strcmp(a, "--param") == 0 && v) {
            ok = params_apply(&o.params, v);
        } else if (strcmp(a, "--cv") == 0 && v) {
            o.cv = v;
        } else if (strcmp(a, "--max-ri") == 0 && v) {
            ok = parse_double(v, &o.max_ri);
        } else if (strcmp(a, "--max-ri-mean") == 0 && v) {
            ok = parse_double(v, &o.max_ri_mean);
        } else if (strcmp(a, "--max-category-ri") == 0 && v) {
            ok = parse_double(v, &o.max_category_ri);
        } else if (strcmp(a, "--psb-ri-mean") == 0 && v) {
            ok = parse_range(v, &o.psb_lo, &o.psb_hi);
        } else if (strcmp(a, "--shapes-ri-mean") == 0 && v) {
            ok = parse_range(v, &o.shapes_lo, &o.shapes_hi);
        } else {
            takes = 0;
            if (strcmp(a, "--no-psb") == 0) o.psb = 0;
            else if (strcmp(a, "--no-shapes") == 0) o.run_shapes = 0;
            else if (strcmp(a, "--exact-parts") == 0) o.exact_parts = 1;
            else if (strcmp(a, "--require-psb") == 0) o.require_psb = 1;
            else if (strcmp(a, "--skip-without-psb") == 0) o.skip_without_psb = 1;
            else if (strcmp(a, "--json") == 0) o.json = 1;
            else if (strcmp(a, "--list") == 0) list = 1;
            else if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
                usage(stdout);
                return 0;
            } else {
                fprintf(stderr, "quality: unknown or incomplete option %s\n", a);
                usage(stderr);
                return 2;
            }
        }
        if (!ok) {
            fprintf(stderr, "quality: bad value for %s: %s\n", a, v);
            return 2;
        }
        i += takes;
    }
    if (o.npsb_dirs == 0) o.psb_dirs[o.npsb_dirs++] = "../shared/data/meshes";
    if (list) {
        for (size_t k = 0; k < DECOMPOSER_COUNT; ++k)
            printf("decomposer %s: %s\n", decomposers[k].name, decomposers[k].about);
        for (size_t i = 0; i < mdc_shape_count(); ++i) {
            mdc_shape_info info;
            info.struct_size = sizeof info;
            if (mdc_shape_get_info(i, &info) == MDC_OK)
                printf("shape %s: %u parts\n", info.name, (unsigned)info.parts);
        }
        return 0;
    }
    if (o.cv) { /* the library's decomposer only */
        if (!run_cv(&decomposers[DECOMPOSER_COUNT - 1], &o, err, sizeof err)) {
            fprintf(stderr, "quality: %s\n", err);
            return 1;
        }
        return 0;
    }
    if (!any_use)
        for (size_t k = 0; k < DECOMPOSER_COUNT; ++k) o.use[k] = 1;

    if (o.json) printf("{\"decomposers\": [");
    for (size_t k = 0; k < DECOMPOSER_COUNT; ++k) {
        rows r;
        size_t expected_rows = 0, got_rows;
        if (!o.use[k]) continue;
        memset(&r, 0, sizeof r);
        if ((o.run_shapes && !run_shapes(&decomposers[k], &o, &r, &expected_rows, err, sizeof err)) ||
            (o.psb && !run_psb(&decomposers[k], &o, NULL, &r, err, sizeof err))) {
            fprintf(stderr, "quality: %s\n", err);
            free(r.v);
            return 1;
        }
        got_rows = means_of(&r, "shape", NULL).n;
        if (got_rows != expected_rows || (o.run_shapes && got_rows == 0)) {
            fprintf(stderr, "FAIL %s: %zu shape rows, expected %zu\n", decomposers[k].name,
                    got_rows, expected_rows);
            ++failures;
        }
        if (o.json) print_json(&decomposers[k], &r, first);
        else print_table(&decomposers[k], &r);
        if (!o.json && o.psb && means_of(&r, "psb", NULL).n == 0)
            printf("(no PSB model in the PSB folders: skipped)\n");
        if (o.psb && o.skip_without_psb && means_of(&r, "psb", NULL).n == 0) {
            free(r.v);
            return 77;
        }
        first = 0;
        failures += check(&decomposers[k], &o, &r);
        free(r.v);
    }
    if (o.json) printf("]}\n");
    if (failures) fprintf(stderr, "quality: %d threshold(s) missed\n", failures);
    return failures ? 1 : 0;
}
