/* meshinfo: what a mesh file holds and what the cleanup made of it.
 *
 *   meshinfo [--json] [--no-cleanup] FILE...
 *   meshinfo --render OUT.png [--view AZ,EL] [--size WxH] [--views N] FILE
 *
 * For each file: its format, the vertices and faces as read and after
 * cleanup, what the cleanup did, boundary and non-manifold counts,
 * connected parts with the genus of the closed ones, and the bounding box.
 * A .seg file (one label per face) gives its label count, as input_faces,
 * and how many distinct labels it holds.
 * --json prints one JSON object per file per line instead. A file that
 * cannot be read gives one line on stderr, naming the file, the position
 * and the reason, and the exit status is 1 (2 for a bad command line).
 * --render also draws the mesh, plain, to a PNG file.
 *
 * It uses only the public API and links the shared library, as an
 * application would. */
#include "meshdecomp/meshdecomp.h"
#include "picture.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- command line ---------------------------------------------------------- */

typedef struct options {
    int json;
    int no_cleanup;
    const char *render;
    mdx_render_options view;
} options;

enum { OPT_JSON, OPT_NO_CLEANUP, OPT_RENDER, OPT_VIEW, OPT_SIZE, OPT_VIEWS, OPT_HELP };

/* One row per option; an option that takes a value sets `value` and gets
 * the next argument. New options add a row and a case in apply_option. */
typedef struct option_row {
    const char *name;
    const char *value; /* NULL: a flag; else the name of its argument */
    int id;
    const char *help;
} option_row;

static const option_row option_table[] = {
    {"--json", NULL, OPT_JSON, "print one JSON object per file per line"},
    {"--no-cleanup", NULL, OPT_NO_CLEANUP, "keep the triangles exactly as read (no welding, no dropping)"},
    {"--render", "OUT.png", OPT_RENDER, "draw the mesh (one FILE only) to a PNG file"},
    {"--view", "AZ,EL", OPT_VIEW, "camera azimuth and elevation in degrees (default: three-quarter)"},
    {"--size", "WxH", OPT_SIZE, "picture size in pixels (default 1024x768)"},
    {"--views", "N", OPT_VIEWS, "N views around the mesh in a grid, 1 to 16"},
    {"--help", NULL, OPT_HELP, "print this help"},
};
#define OPTION_COUNT (sizeof option_table / sizeof option_table[0])

static void usage(FILE *to)
{
    fprintf(to, "usage: meshinfo [options] FILE...\n"
                "Reads OBJ, OFF, PLY and STL files and prints what they hold.\n");
    for (size_t i = 0; i < OPTION_COUNT; ++i) {
        char left[64];
        snprintf(left, sizeof left, "%s%s%s", option_table[i].name, option_table[i].value ? " " : "",
                 option_table[i].value ? option_table[i].value : "");
        fprintf(to, "  %-20s %s\n", left, option_table[i].help);
    }
}

/* Returns 0, or 2 for a bad command line (after saying why). */
static int apply_option(options *o, const option_row *row, const char *value)
{
    unsigned long n;
    char *end;
    switch (row->id) {
    case OPT_JSON: o->json = 1; break;
    case OPT_NO_CLEANUP: o->no_cleanup = 1; break;
    case OPT_RENDER: o->render = value; break;
    case OPT_VIEW:
        if (mdx_parse_view(value, &o->view.azimuth, &o->view.elevation)) goto bad;
        o->view.have_view = 1;
        break;
    case OPT_SIZE:
        if (mdx_parse_size(value, &o->view.width, &o->view.height)) goto bad;
        break;
    case OPT_VIEWS:
        n = strtoul(value, &end, 10);
        if (value[0] < '0' || value[0] > '9' || *end || n < 1 || n > 16) goto bad;
        o->view.views = (uint32_t)n;
        break;
    case OPT_HELP:
        usage(stdout);
        exit(0);
    default: break;
    }
    return 0;
bad:
    fprintf(stderr, "meshinfo: %s: bad value '%s' (try --help)\n", row->name, value);
    return 2;
}

/* Moves the file names to the front of argv; returns their count, or -1
 * for a bad command line. */
static int parse_args(int argc, char **argv, options *o)
{
    int files = 0, only_files = 0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const option_row *row = NULL;
        if (only_files || a[0] != '-' || a[1] == '\0') {
            argv[files++] = argv[i];
            continue;
        }
        if (strcmp(a, "--") == 0) {
            only_files = 1;
            continue;
        }
        for (size_t k = 0; k < OPTION_COUNT; ++k)
            if (strcmp(a, option_table[k].name) == 0) row = &option_table[k];
        if (!row) {
            fprintf(stderr, "meshinfo: unknown option %s (try --help)\n", a);
            return -1;
        }
        if (row->value && i + 1 >= argc) {
            fprintf(stderr, "meshinfo: %s needs %s\n", a, row->value);
            return -1;
        }
        if (apply_option(o, row, row->value ? argv[++i] : NULL) != 0) return -1;
    }
    return files;
}

/* ---- output ------------------------------------------------------------------ */

static void json_string(FILE *out, const char *s)
{
    fputc('"', out);
    for (; *s; ++s) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') fprintf(out, "\\%c", c);
        else if (c < 0x20) fprintf(out, "\\u%04x", c);
        else fputc(c, out);
    }
    fputc('"', out);
}

/* The genus of each closed part, at most `cap` of them, into g; returns
 * how many closed parts there are. */
static size_t closed_genera(const mdc_mesh *m, long long *g, size_t cap)
{
    size_t n = 0, parts = mdc_mesh_part_count(m);
    for (size_t p = 0; p < parts; ++p) {
        mdc_part_info pi;
        pi.struct_size = sizeof pi;
        if (mdc_mesh_get_part_info(m, p, &pi) != MDC_OK || !pi.closed) continue;
        if (n < cap) g[n] = (long long)pi.genus;
        ++n;
    }
    return n;
}

#define GENUS_CAP 1000

static void print_json(const char *path, const mdc_mesh *m, const mdc_mesh_stats *s)
{
    static long long g[GENUS_CAP];
    size_t ng = closed_genera(m, g, GENUS_CAP);
    printf("{\"file\":");
    json_string(stdout, path);
    printf(",\"format\":\"%s\"", mdc_format_name(mdc_mesh_source_format(m)));
    printf(",\"input_vertices\":%llu,\"input_faces\":%llu", (unsigned long long)s->input_vertices,
           (unsigned long long)s->input_faces);
    printf(",\"vertices\":%llu,\"faces\":%llu,\"edges\":%llu", (unsigned long long)s->vertices,
           (unsigned long long)s->faces, (unsigned long long)s->edges);
    printf(",\"welded\":%llu,\"unreferenced\":%llu", (unsigned long long)s->welded_vertices,
           (unsigned long long)s->unreferenced_vertices);
    printf(",\"dropped_repeated_vertex\":%llu,\"dropped_zero_area\":%llu,\"dropped_duplicate\":%llu",
           (unsigned long long)s->dropped_repeated_vertex, (unsigned long long)s->dropped_zero_area,
           (unsigned long long)s->dropped_duplicate);
    printf(",\"boundary_edges\":%llu,\"nonmanifold_edges\":%llu,\"nonmanifold_vertices\":%llu",
           (unsigned long long)s->boundary_edges, (unsigned long long)s->nonmanifold_edges,
           (unsigned long long)s->nonmanifold_vertices);
    printf(",\"inconsistent_edges\":%llu", (unsigned long long)s->inconsistent_edges);
    printf(",\"parts\":%llu,\"closed_parts\":%llu", (unsigned long long)s->parts,
           (unsigned long long)s->closed_parts);
    printf(",\"genus\":[");
    for (size_t i = 0; i < ng && i < GENUS_CAP; ++i) printf("%s%lld", i ? "," : "", g[i]);
    printf("]");
    if (ng > GENUS_CAP) printf(",\"genus_truncated\":true");
    printf(",\"bbox\":[[%.17g,%.17g,%.17g],[%.17g,%.17g,%.17g]]}\n", s->bbox_min[0], s->bbox_min[1],
           s->bbox_min[2], s->bbox_max[0], s->bbox_max[1], s->bbox_max[2]);
}

static void print_text(const char *path, const mdc_mesh *m, const mdc_mesh_stats *s)
{
    static long long g[GENUS_CAP];
    size_t ng = closed_genera(m, g, GENUS_CAP);
    printf("%s\n", path);
    printf("  format          %s\n", mdc_format_name(mdc_mesh_source_format(m)));
    printf("  as read         %llu vertices, %llu faces (triangles after fan triangulation)\n",
           (unsigned long long)s->input_vertices, (unsigned long long)s->input_faces);
    printf("  cleanup         %llu vertices welded, %llu unreferenced; dropped %llu faces with a "
           "repeated vertex, %llu of zero area, %llu duplicates\n",
           (unsigned long long)s->welded_vertices, (unsigned long long)s->unreferenced_vertices,
           (unsigned long long)s->dropped_repeated_vertex, (unsigned long long)s->dropped_zero_area,
           (unsigned long long)s->dropped_duplicate);
    printf("  mesh            %llu vertices, %llu faces, %llu edges\n", (unsigned long long)s->vertices,
           (unsigned long long)s->faces, (unsigned long long)s->edges);
    printf("  boundary        %llu edges\n", (unsigned long long)s->boundary_edges);
    printf("  non-manifold    %llu edges, %llu vertices\n", (unsigned long long)s->nonmanifold_edges,
           (unsigned long long)s->nonmanifold_vertices);
    printf("  orientation     %llu inconsistent edges\n", (unsigned long long)s->inconsistent_edges);
    printf("  parts           %llu (%llu closed)", (unsigned long long)s->parts,
           (unsigned long long)s->closed_parts);
    if (ng) {
        printf("; genus of the closed parts:");
        for (size_t i = 0; i < ng && i < 20; ++i) {
            if (g[i] >= 0) printf(" %lld", g[i]);
            else printf(" -");
        }
        if (ng > 20) printf(" ...");
    }
    printf("\n");
    printf("  bounding box    [%.9g %.9g %.9g] .. [%.9g %.9g %.9g]\n", s->bbox_min[0], s->bbox_min[1],
           s->bbox_min[2], s->bbox_max[0], s->bbox_max[1], s->bbox_max[2]);
}

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

static int is_seg(const char *path)
{
    size_t n = strlen(path);
    return n >= 4 && (strcmp(path + n - 4, ".seg") == 0 || strcmp(path + n - 4, ".SEG") == 0);
}

/* A segmentation: its labels, one per face. Returns the status. */
static mdc_status seg_info(const char *path, int json, mdc_diag *d)
{
    uint32_t *l = NULL;
    size_t n = 0, distinct = 0;
    uint32_t largest = 0;
    mdc_status st = mdc_seg_read_file(path, 0, NULL, &l, &n, d);
    if (st != MDC_OK) return st;
    qsort(l, n, sizeof *l, cmp_u32);
    for (size_t i = 0; i < n; ++i) distinct += i == 0 || l[i] != l[i - 1];
    if (n) largest = l[n - 1];
    if (json) {
        printf("{\"file\":");
        json_string(stdout, path);
        printf(",\"format\":\"seg\",\"input_faces\":%zu,\"labels\":%zu,\"distinct_labels\":%zu,"
               "\"largest_label\":%lu}\n", n, n, distinct, (unsigned long)largest);
    } else {
        printf("%s\n  format          seg\n  labels          %zu (one per face), %zu distinct, "
               "largest %lu\n", path, n, distinct, (unsigned long)largest);
    }
    mdc_free(NULL, l);
    return MDC_OK;
}

/* One line on stderr: file, position, message, status. */
static void report(const char *path, mdc_status st, const mdc_diag *d)
{
    char where[64] = "";
    if (d->line != MDC_DIAG_NONE) snprintf(where, sizeof where, ":%llu", (unsigned long long)d->line);
    else if (d->offset != MDC_DIAG_NONE)
        snprintf(where, sizeof where, ": byte %llu", (unsigned long long)d->offset);
    fprintf(stderr, "meshinfo: %s%s: %s (%s)\n", path, where,
            d->message[0] ? d->message : mdc_status_string(st), mdc_status_name(st));
}

int main(int argc, char **argv)
{
    options o;
    mdc_mesh_params p;
    int files, failed = 0;
    memset(&o, 0, sizeof o);
    mdx_render_options_init(&o.view);
    files = parse_args(argc, argv, &o);
    if (files < 0) return 2;
    if (o.render && files != 1) {
        fprintf(stderr, "meshinfo: --render draws one FILE, got %d\n", files);
        return 2;
    }
    if (files == 0) {
        usage(stderr);
        return 2;
    }
    MDC_MESH_PARAMS_INIT(&p);
    if (o.no_cleanup) p.cleanup = 0;
    for (int i = 0; i < files; ++i) {
        mdc_mesh *m = NULL;
        mdc_diag d;
        mdc_mesh_stats s;
        mdc_status st;
        if (is_seg(argv[i])) {
            st = seg_info(argv[i], o.json, &d);
            if (st != MDC_OK) {
                report(argv[i], st, &d);
                failed = 1;
            }
            fflush(stdout);
            continue;
        }
        st = mdc_mesh_read_file(argv[i], MDC_FORMAT_AUTO, &p, &m, &d);
        if (st != MDC_OK) {
            report(argv[i], st, &d);
            failed = 1;
            continue;
        }
        /* the file was read, but the reader has something to say (an ASCII
         * STL whose endsolid is missing): one line, and exit 0 */
        if (MDC_DIAG_HAS_WARNING(&d)) {
            if (d.line != MDC_DIAG_NONE)
                fprintf(stderr, "meshinfo: %s:%lld: warning: %s\n", argv[i], (long long)d.line, d.message);
            else
                fprintf(stderr, "meshinfo: %s: warning: %s\n", argv[i], d.message);
        }
        s.struct_size = sizeof s;
        if (mdc_mesh_get_stats(m, &s) == MDC_OK) {
            if (o.json) print_json(argv[i], m, &s);
            else print_text(argv[i], m, &s);
        }
        if (o.render) {
            char err[256];
            if (mdx_render_mesh_png(o.render, m, NULL, 0, NULL, 0, NULL, NULL, 0, &o.view, err, sizeof err)) {
                fprintf(stderr, "meshinfo: %s\n", err);
                failed = 1;
            }
        }
        mdc_mesh_free(m);
        fflush(stdout);
    }
    return failed;
}
