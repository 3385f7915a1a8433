/* mkshape: writes a synthetic shape and its ground-truth part labels.
 *
 *   mkshape SHAPE [--faces N] [--seed S] [--jitter J] [--arms K] -o OUT.obj --seg OUT.seg
 *   mkshape --list
 *
 * The mesh goes to -o in the format of its extension (.obj .off .ply
 * .stl); face i of the file is triangle i of the shape, and line i of the
 * --seg file is its part label. Coordinates are written with 17 digits,
 * so reading the file back gives the generated doubles. --list prints one
 * shape per line with its part count ("capsule 1"). On success one line
 * on stdout says what was made and how long generating it took (not
 * writing); on a bad command line or a failure, one line on stderr and
 * exit status 2 or 1.
 *
 * It uses only the public API and links the shared library, as an
 * application would. */
#include "meshdecomp/meshdecomp.h"
#include "meshdecomp/meshdecomp_experimental.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct options {
    const char *shape, *out, *seg;
    mdc_shape_params params;
    int list;
} options;

enum { OPT_FACES, OPT_SEED, OPT_JITTER, OPT_ARMS, OPT_OUT, OPT_SEG, OPT_LIST, OPT_HELP };

/* One row per option; an option that takes a value gets the next
 * argument. */
typedef struct option_row {
    const char *name;
    const char *value; /* NULL: a flag; else the name of its argument */
    int id;
    const char *help;
} option_row;

static const option_row option_table[] = {
    {"--faces", "N", OPT_FACES, "triangles wanted, 100 .. 20000000 (default 10000)"},
    {"--seed", "S", OPT_SEED, "0: canonical pose (default); else a random rigid motion"},
    {"--jitter", "J", OPT_JITTER, "vertex jitter, times the local edge length, 0 .. 0.5"},
    {"--arms", "K", OPT_ARMS, "arms of \"jack\", 1 .. 12 (default 6)"},
    {"-o", "OUT", OPT_OUT, "the mesh: .obj, .off, .ply or .stl"},
    {"--seg", "OUT.seg", OPT_SEG, "one part label per face, in face order"},
    {"--list", NULL, OPT_LIST, "print the shapes and their part counts"},
    {"--help", NULL, OPT_HELP, "print this help"},
};
#define OPTION_COUNT (sizeof option_table / sizeof option_table[0])

static void usage(FILE *to)
{
    fprintf(to, "usage: mkshape SHAPE [options] -o OUT.obj --seg OUT.seg\n"
                "       mkshape --list\n"
                "Writes a synthetic shape with its ground-truth part labels.\n");
    for (size_t i = 0; i < OPTION_COUNT; ++i) {
        char left[64];
        snprintf(left, sizeof left, "%s%s%s", option_table[i].name, option_table[i].value ? " " : "",
                 option_table[i].value ? option_table[i].value : "");
        fprintf(to, "  %-20s %s\n", left, option_table[i].help);
    }
}

static int parse_u64(const char *opt, const char *s, unsigned long long *v)
{
    char *end;
    errno = 0;
    if (s[0] == '-' || s[0] == '\0') goto bad;
    *v = strtoull(s, &end, 10);
    if (errno || *end) goto bad;
    return 0;
bad:
    fprintf(stderr, "mkshape: %s needs a non-negative integer, not \"%s\"\n", opt, s);
    return 2;
}

/* Returns 0, or 2 for a bad command line (after saying why). */
static int apply_option(options *o, const option_row *row, const char *value)
{
    unsigned long long u;
    switch (row->id) {
    case OPT_FACES:
        if (parse_u64(row->name, value, &u)) return 2;
        o->params.target_faces = u;
        break;
    case OPT_SEED:
        if (parse_u64(row->name, value, &u)) return 2;
        o->params.seed = u;
        break;
    case OPT_ARMS:
        if (parse_u64(row->name, value, &u)) return 2;
        if (u > 1000) u = 1000; /* the library says what the range is */
        o->params.arms = (uint32_t)u;
        break;
    case OPT_JITTER: {
        char *end;
        o->params.jitter = strtod(value, &end);
        if (*end || end == value) {
            fprintf(stderr, "mkshape: --jitter needs a number, not \"%s\"\n", value);
            return 2;
        }
        break;
    }
    case OPT_OUT: o->out = value; break;
    case OPT_SEG: o->seg = value; break;
    case OPT_LIST: o->list = 1; break;
    case OPT_HELP:
        usage(stdout);
        exit(0);
    default: break;
    }
    return 0;
}

static int parse_args(int argc, char **argv, options *o)
{
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const option_row *row = NULL;
        if (a[0] != '-' || a[1] == '\0') {
            if (o->shape) {
                fprintf(stderr, "mkshape: one shape at a time (\"%s\" and \"%s\")\n", o->shape, a);
                return 2;
            }
            o->shape = a;
            continue;
        }
        for (size_t k = 0; k < OPTION_COUNT; ++k)
            if (strcmp(a, option_table[k].name) == 0) row = &option_table[k];
        if (!row) {
            fprintf(stderr, "mkshape: unknown option %s (try --help)\n", a);
            return 2;
        }
        if (row->value && i + 1 >= argc) {
            fprintf(stderr, "mkshape: %s needs %s\n", a, row->value);
            return 2;
        }
        if (apply_option(o, row, row->value ? argv[++i] : NULL) != 0) return 2;
    }
    return 0;
}

static double now(void)
{
    struct timespec ts;
    if (timespec_get(&ts, TIME_UTC) != TIME_UTC) return 0.0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int list_shapes(void)
{
    for (size_t i = 0; i < mdc_shape_count(); ++i) {
        mdc_shape_info info;
        info.struct_size = sizeof info;
        if (mdc_shape_get_info(i, &info) != MDC_OK) return 1;
        printf("%s %u\n", info.name, info.parts);
    }
    return 0;
}

int main(int argc, char **argv)
{
    options o;
    mdc_shape *shape = NULL;
    mdc_mesh *mesh = NULL;
    mdc_mesh_params mp;
    mdc_write_params wp;
    mdc_diag d;
    mdc_status st;
    double t0, seconds;
    int rc;

    memset(&o, 0, sizeof o);
    MDC_SHAPE_PARAMS_INIT(&o.params);
    rc = parse_args(argc, argv, &o);
    if (rc) return rc;
    if (o.list) return list_shapes();
    if (!o.shape) {
        usage(stderr);
        return 2;
    }
    if (!o.out && !o.seg) {
        fprintf(stderr, "mkshape: nothing to write: give -o OUT and/or --seg OUT.seg\n");
        return 2;
    }
    t0 = now();
    st = mdc_shape_generate(o.shape, &o.params, &shape, &d);
    seconds = now() - t0;
    if (st != MDC_OK) {
        fprintf(stderr, "mkshape: %s: %s\n", o.shape, d.message);
        return st == MDC_ERROR_INVALID_ARGUMENT ? 2 : 1;
    }
    rc = 1;
    if (o.out) {
        mdc_format fmt = mdc_format_from_path(o.out);
        if (fmt == MDC_FORMAT_AUTO) {
            fprintf(stderr, "mkshape: %s: unknown extension (use .obj .off .ply .stl)\n", o.out);
            rc = 2;
            goto done;
        }
        /* cleanup off: the file's faces are the shape's, one for one */
        MDC_MESH_PARAMS_INIT(&mp);
        mp.cleanup = 0;
        st = mdc_mesh_create(shape->positions, MDC_FLOAT64, shape->vertex_count, 0,
                             shape->triangles, shape->triangle_count, &mp, &mesh, &d);
        if (st != MDC_OK) {
            fprintf(stderr, "mkshape: %s\n", d.message);
            goto done;
        }
        MDC_WRITE_PARAMS_INIT(&wp);
        wp.precision = 17;
        /* OBJ groups would sort the faces by label; the .seg keeps them */
        wp.groups = fmt != MDC_FORMAT_OBJ;
        st = mdc_mesh_write_file(mesh, o.out, fmt, fmt == MDC_FORMAT_OBJ ? NULL : shape->labels,
                                 &wp, &d);
        if (st != MDC_OK) {
            fprintf(stderr, "mkshape: %s: %s\n", o.out, d.message);
            goto done;
        }
    }
    if (o.seg) {
        st = mdc_seg_write_file(o.seg, shape->labels, shape->triangle_count, &d);
        if (st != MDC_OK) {
            fprintf(stderr, "mkshape: %s: %s\n", o.seg, d.message);
            goto done;
        }
    }
    printf("%s: %zu faces, %zu vertices, %u parts, genus %u, generated in %.3f s\n", shape->name,
           shape->triangle_count, shape->vertex_count, shape->part_count, shape->genus, seconds);
    rc = 0;
done:
    mdc_mesh_free(mesh);
    mdc_shape_free(shape);
    return rc;
}
