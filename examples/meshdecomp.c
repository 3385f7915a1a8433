/* meshdecomp: decompose a triangle mesh into the parts a person sees and
 * write what came out.
 *
 *   meshdecomp [options] INPUT
 *
 * Outputs: the mesh coloured by component (-o), one label per input face
 * (--seg), the skeleton as OBJ lines (--skeleton), a JSON report (--json),
 * the sweep profiles as CSV (--profile) and as an SVG plot (--plot), and a
 * PNG picture (--render). Without any of them it prints a short summary.
 * Every field of mdc_decomp_params is a long option; --help lists them with
 * the library's defaults, read from MDC_DECOMP_PARAMS_INIT so that they
 * cannot drift from the library.
 *
 * It links the shared library and the examples' support library (pictures
 * and plots), as an application would.
 */
#if !defined(_WIN32) && !defined(_POSIX_C_SOURCE)
#define _POSIX_C_SOURCE 200809L /* isatty, fileno: progress only on a terminal */
#endif

#include "meshdecomp/meshdecomp.h"
#include "meshdecomp/meshdecomp_experimental.h"
#include "picture.h"
#include "plot.h"
#include "viewer.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#if defined(_WIN32)
#include <io.h>
#define MDX_ISATTY(f) _isatty(_fileno(f))
#elif defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#define MDX_ISATTY(f) isatty(fileno(f))
#else
#define MDX_ISATTY(f) 0
#endif

#if defined(__GNUC__)
#define MDX_PRINTF_(f, a) __attribute__((format(printf, f, a)))
#else
#define MDX_PRINTF_(f, a)
#endif

/* Exit statuses: 1 for input that cannot be used (a file, a mesh, an option
 * value), 2 for a command line of the wrong shape. */
enum { EXIT_BAD_INPUT = 1, EXIT_USAGE = 2 };

/* Runs shorter than this print nothing on stderr. */
#define QUIET_SECONDS 1.0

static double now_seconds(void)
{
    struct timespec ts;
    if (timespec_get(&ts, TIME_UTC) != TIME_UTC) return (double)clock() / CLOCKS_PER_SEC;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- command line -------------------------------------------------------- */

enum color_by { COLOR_COMPONENT, COLOR_BRANCH, COLOR_NONE };

typedef struct options {
    const char *input;
    const char *out_mesh;
    const char *out_seg;
    const char *out_skeleton;
    const char *out_json;
    const char *out_profile;
    const char *out_plot;
    const char *out_render;
    const char *render_labels; /* --render-labels: a .seg to colour by */
    const char *out_html;
    mdx_render_options render;
    int skeleton_overlay;
    int color_by;
    int quiet;
    mdc_format format;
    mdc_mesh_params mesh;
    mdc_decomp_params decomp;
} options;

enum {
    OPT_HEADING,
    OPT_OUT,
    OPT_SEG,
    OPT_SKELETON,
    OPT_JSON,
    OPT_PROFILE,
    OPT_PLOT,
    OPT_RENDER,
    OPT_HTML,
    OPT_VIEW,
    OPT_SIZE,
    OPT_VIEWS,
    OPT_UP,
    OPT_OVERLAY,
    OPT_COLOR_BY,
    OPT_RENDER_LABELS,
    OPT_LAST_STAGE,
    OPT_ADVANCE,
    OPT_FIXED_STEP,
    OPT_MEASURE,
    OPT_SMOOTHING,
    OPT_SMOOTHING_WIDTH,
    OPT_MAX_TURN,
    OPT_CRITICAL_JUMP,
    OPT_NOISE,
    OPT_SPLIT,
    OPT_MIN_AREA,
    OPT_PAPER_ONLY,
    OPT_CREASE_ANGLE,
    OPT_CREASE_BRIDGE,
    OPT_CREASE_STRENGTH,
    OPT_CREASE_BAND,
    OPT_NO_CLEANUP,
    OPT_WELD,
    OPT_FORMAT,
    OPT_QUIET,
    OPT_VERSION,
    OPT_HELP
};

/* One row per option; an option that takes a value names it in `value` and
 * gets the next argument (or what follows '=' in --name=value). Rows with
 * id OPT_HEADING are headings of the help. */
typedef struct option_row {
    const char *name;
    const char *value; /* NULL: a flag; else the name of its argument */
    int id;
    const char *help;
} option_row;

static const option_row option_table[] = {
    {NULL, NULL, OPT_HEADING, "Outputs (none given: a summary on stdout):"},
    {"-o", "OUT", OPT_OUT, "the mesh coloured by component: .ply (face colours and a label property), .obj "
                           "(g component_K groups), .off (face colours), .stl (geometry only), .glb or .gltf (a node, mesh "
                           "and material per component; --up names the up axis)"},
    {"--seg", "OUT.seg", OPT_SEG, "one component label per input face, 0-based, in input face order"},
    {"--skeleton", "OUT.obj", OPT_SKELETON,
     "the skeleton: v and l lines in groups skeletal, virtual and tree (the tree edges again), in the "
     "mesh's coordinates; .glb or .gltf: LINES, skeletal and virtual edges apart"},
    {"--json", "OUT.json", OPT_JSON, "counts, components, branches, timings and parameters ('-': stdout)"},
    {"--profile", "OUT.csv", OPT_PROFILE,
     "the sweep samples as CSV, columns branch,t,F,H,critical and then F_smooth, "
     "f_other, gap, the plane's point px,py,pz and normal nx,ny,nz ('-': stdout)"},
    {"--plot", "OUT.svg", OPT_PLOT, "F(t) of each branch with its critical points and H(t)"},
    {NULL, NULL, OPT_HEADING, "Pictures:"},
    {"--render", "OUT.png", OPT_RENDER, "a picture of the input, coloured as --color-by says"},
    {"--html", "OUT.html", OPT_HTML,
     "one self-contained page that shows the parts in a browser, offline: turn, zoom, point at a part, "
     "hide it or show it alone, show the skeleton"},
    {"--color-by", "KIND", OPT_COLOR_BY,
     "component (default), branch (the branch whose ATL holds each face; one more colour for the "
     "faces of skeleton edges in no branch) or none"},
    {"--render-labels", "IN.seg", OPT_RENDER_LABELS,
     "colour the picture by these labels (one per input face, as --seg writes them, or a human "
     "segmentation of the benchmark) instead of the components"},
    {"--skeleton-overlay", NULL, OPT_OVERLAY, "draw the skeleton over the picture (skeletal solid, virtual dashed)"},
    {"--view", "AZ,EL", OPT_VIEW, "camera azimuth and elevation in degrees (default: a three-quarter view)"},
    {"--views", "N", OPT_VIEWS, "N views around the up axis in a grid, 1 to 16 (default 1)"},
    {"--size", "WxH", OPT_SIZE, "picture size in pixels (default 1024x768)"},
    {"--up", "AXIS", OPT_UP, "x, y (default) or z: the mesh's up axis"},
    {NULL, NULL, OPT_HEADING, "Decomposition (every field of mdc_decomp_params):"},
    {"--last-stage", "STAGE", OPT_LAST_STAGE, "stop after contract, tree, branches, sweep or components"},
    {"--advance", "MODE", OPT_ADVANCE, "sweep plane advance: vertex (to the nearest vertex) or fixed"},
    {"--fixed-step", "X", OPT_FIXED_STEP, "step of --advance fixed, times the median edge length"},
    {"--measure", "M", OPT_MEASURE, "F(t) is the cross-section's perimeter or area"},
    {"--smoothing", "S", OPT_SMOOTHING, "smoothing of F: none, median or gaussian"},
    {"--smoothing-width", "N", OPT_SMOOTHING_WIDTH, "smoothing window in samples, odd"},
    {"--max-turn-degrees", "X", OPT_MAX_TURN, "largest turn of the sweep plane per step"},
    {"--critical-jump", "X", OPT_CRITICAL_JUMP, "relative change of F that counts as a change of geometry"},
    {"--noise-threshold", "X", OPT_NOISE, "derivative noise floor, relative to F's own scale"},
    {"--split-cut-triangles", NULL, OPT_SPLIT,
     "split the triangles the cutting plane crosses (else they join the new component); -o then writes the "
     "split mesh, whose component boundaries lie on the cutting planes (--seg stays per input face)"},
    {"--min-component-area", "X", OPT_MIN_AREA, "merge components below this fraction of their part's area"},
    {"--paper-only", NULL, OPT_PAPER_ONLY, "the paper's method alone: every added stage off"},
    {"--crease-angle", "DEG", OPT_CREASE_ANGLE,
     "crease regions: concave edges folding more than this bound parts (0: off)"},
    {"--crease-bridge", "X", OPT_CREASE_BRIDGE,
     "an open crease end joins a crease within X times its curve's length"},
    {"--crease-strength", "DEG", OPT_CREASE_STRENGTH,
     "crease regions whose common border folds less than this on average join again"},
    {"--crease-band", "X", OPT_CREASE_BAND,
     "a crease region lower than X of its radii, beside another cut, joins its neighbour"},
    {NULL, NULL, OPT_HEADING, "Reading the mesh:"},
    {"--format", "F", OPT_FORMAT,
     "obj, off, ply, stl or auto (by extension, else by content); also ply-ascii, ply-binary-le, "
     "ply-binary-be, stl-ascii, stl-binary"},
    {"--no-cleanup", NULL, OPT_NO_CLEANUP, "keep the triangles exactly as read (no welding, no dropping)"},
    {"--weld-tolerance", "X", OPT_WELD, "weld vertices closer than X times the bounding-box diagonal"},
    {NULL, NULL, OPT_HEADING, "Other:"},
    {"--quiet", NULL, OPT_QUIET, "nothing on stderr but errors"},
    {"--version", NULL, OPT_VERSION, "print the library's version"},
    {"--help", NULL, OPT_HELP, "print this help"},
};
#define OPTION_COUNT (sizeof option_table / sizeof option_table[0])

static const char *const advance_names[] = {"vertex", "fixed"};
static const char *const measure_names[] = {"perimeter", "area"};
static const char *const smoothing_names[] = {"none", "median", "gaussian"};
static const char *const color_names[] = {"component", "branch", "none"};
static const char *const up_names[] = {"x", "y", "z"};
#define NAME_COUNT(a) (sizeof(a) / sizeof(a)[0])

static const char *name_of(const char *const *names, size_t n, int v)
{
    return v >= 0 && (size_t)v < n ? names[v] : "unknown";
}

/* The default an option takes, as text, from the library's own defaults;
 * NULL when there is nothing to show. */
static const char *default_text(int id, const mdc_decomp_params *d, const mdc_mesh_params *m, char *buf,
                                size_t size)
{
    switch (id) {
    case OPT_LAST_STAGE: return mdc_stage_name(d->last_stage);
    case OPT_ADVANCE: return name_of(advance_names, NAME_COUNT(advance_names), (int)d->advance);
    case OPT_MEASURE: return name_of(measure_names, NAME_COUNT(measure_names), (int)d->measure);
    case OPT_SMOOTHING: return name_of(smoothing_names, NAME_COUNT(smoothing_names), (int)d->smoothing);
    case OPT_FIXED_STEP: snprintf(buf, size, "%g", d->fixed_step); return buf;
    case OPT_SMOOTHING_WIDTH: snprintf(buf, size, "%lu", (unsigned long)d->smoothing_width); return buf;
    case OPT_MAX_TURN: snprintf(buf, size, "%g", d->max_turn_degrees); return buf;
    case OPT_CRITICAL_JUMP: snprintf(buf, size, "%g", d->critical_jump); return buf;
    case OPT_NOISE: snprintf(buf, size, "%g", d->noise_threshold); return buf;
    case OPT_SPLIT: return d->split_cut_triangles ? "on" : "off";
    case OPT_MIN_AREA: snprintf(buf, size, "%g", d->min_component_area); return buf;
    case OPT_PAPER_ONLY: return d->paper_only ? "on" : "off";
    case OPT_CREASE_ANGLE: snprintf(buf, size, "%g", d->crease_angle); return buf;
    case OPT_CREASE_BRIDGE: snprintf(buf, size, "%g", d->crease_bridge); return buf;
    case OPT_CREASE_STRENGTH: snprintf(buf, size, "%g", d->crease_strength); return buf;
    case OPT_CREASE_BAND: snprintf(buf, size, "%g", d->crease_band); return buf;
    case OPT_NO_CLEANUP: return m->cleanup ? "cleanup on" : "cleanup off";
    case OPT_WELD: snprintf(buf, size, "%g", m->weld_tolerance); return buf;
    case OPT_FORMAT: return "auto";
    default: return NULL;
    }
}

#define HELP_INDENT 26
#define HELP_WIDTH 79

/* Help text from column HELP_INDENT on, broken at blanks to fit HELP_WIDTH. */
static void put_wrapped(FILE *to, const char *s)
{
    int col = HELP_INDENT;
    while (*s) {
        size_t w = strcspn(s, " ");
        if (col > HELP_INDENT && col + 1 + (int)w > HELP_WIDTH) {
            fprintf(to, "\n%*s", HELP_INDENT, "");
            col = HELP_INDENT;
        } else if (col > HELP_INDENT) {
            fputc(' ', to);
            ++col;
        }
        fprintf(to, "%.*s", (int)w, s);
        col += (int)w;
        s += w;
        while (*s == ' ') ++s;
    }
    fputc('\n', to);
}

static void usage(FILE *to)
{
    mdc_decomp_params d;
    mdc_mesh_params m;
    MDC_DECOMP_PARAMS_INIT(&d);
    MDC_MESH_PARAMS_INIT(&m);
    fprintf(to, "usage: meshdecomp [options] INPUT\n"
                "Decomposes a triangle mesh (OBJ, OFF, PLY, STL) into components, after Li\n"
                "et al., \"Decomposing Polygon Meshes for Interactive Applications\" (I3D 2001).\n");
    for (size_t i = 0; i < OPTION_COUNT; ++i) {
        const option_row *r = &option_table[i];
        char left[64], buf[64], text[512];
        const char *def;
        if (r->id == OPT_HEADING) {
            fprintf(to, "\n%s\n", r->help);
            continue;
        }
        snprintf(left, sizeof left, "%s%s%s", r->name, r->value ? " " : "", r->value ? r->value : "");
        def = default_text(r->id, &d, &m, buf, sizeof buf);
        snprintf(text, sizeof text, "%s%s%s%s", r->help, def ? " (default " : "", def ? def : "", def ? ")" : "");
        fprintf(to, "  %-*s", HELP_INDENT - 2, left);
        put_wrapped(to, text);
    }
    fprintf(to, "\nOptions with a value also take the form --name=value.\n"
                "Progress: when the run takes longer than a second, a line on stderr shows\n"
                "the stage at work while stderr is a terminal, and ends as a one-line\n"
                "summary; when stderr is not a terminal only that summary is printed.\n"
                "Shorter runs, and --quiet, print nothing there but errors.\n"
                "Exit status: 0 done; 1 a file, mesh or option value that cannot be used\n"
                "(one line on stderr names it, with the line or byte offset the library\n"
                "found); 2 a bad command line (unknown option, missing value, no INPUT).\n");
}

/* One line on stderr; returns `status`, so that callers can return it. */
static int complain(int status, const char *fmt, ...) MDX_PRINTF_(2, 3);
static int complain(int status, const char *fmt, ...)
{
    va_list ap;
    fputs("meshdecomp: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    return status;
}

/* A whole, finite number. */
static int parse_number(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return end == s || *end != '\0' || errno == ERANGE || !isfinite(*v);
}

/* Decimal digits only, at most `max`. */
static int parse_count(const char *s, unsigned long max, unsigned long *v)
{
    unsigned long n = 0;
    const char *p = s;
    for (; *p >= '0' && *p <= '9'; ++p) {
        n = n * 10 + (unsigned long)(*p - '0');
        if (n > max) return 1;
    }
    if (p == s || *p != '\0') return 1;
    *v = n;
    return 0;
}

static int parse_name(const char *s, const char *const *names, size_t n, int *v)
{
    for (size_t i = 0; i < n; ++i)
        if (strcmp(s, names[i]) == 0) {
            *v = (int)i;
            return 0;
        }
    return 1;
}

static int parse_stage(const char *s, mdc_stage *v)
{
    for (int k = MDC_STAGE_CONTRACT; k <= MDC_STAGE_COMPONENTS; ++k)
        if (strcmp(s, mdc_stage_name((mdc_stage)k)) == 0) {
            *v = (mdc_stage)k;
            return 0;
        }
    return 1;
}

static int parse_format(const char *s, mdc_format *v)
{
    for (int k = MDC_FORMAT_AUTO; k <= MDC_FORMAT_STL_BINARY; ++k)
        if (strcmp(s, mdc_format_name((mdc_format)k)) == 0) {
            *v = (mdc_format)k;
            return 0;
        }
    return 1;
}

/* Returns 0, or the exit status for a value that cannot be used (after
 * saying why). */
static int apply_option(options *o, const option_row *row, const char *v)
{
    double x;
    unsigned long n;
    int k;
    const char *what = "a number";
    switch (row->id) {
    case OPT_OUT: o->out_mesh = v; return 0;
    case OPT_SEG: o->out_seg = v; return 0;
    case OPT_SKELETON: o->out_skeleton = v; return 0;
    case OPT_JSON: o->out_json = v; return 0;
    case OPT_PROFILE: o->out_profile = v; return 0;
    case OPT_PLOT: o->out_plot = v; return 0;
    case OPT_RENDER: o->out_render = v; return 0;
    case OPT_RENDER_LABELS: o->render_labels = v; return 0;
    case OPT_HTML: o->out_html = v; return 0;
    case OPT_OVERLAY: o->skeleton_overlay = 1; return 0;
    case OPT_SPLIT: o->decomp.split_cut_triangles = 1; return 0;
    case OPT_PAPER_ONLY: o->decomp.paper_only = 1; return 0;
    case OPT_NO_CLEANUP: o->mesh.cleanup = 0; return 0;
    case OPT_QUIET: o->quiet = 1; return 0;
    case OPT_VERSION:
        printf("meshdecomp %s\n", mdc_version_string());
        exit(0);
    case OPT_HELP:
        usage(stdout);
        exit(0);
    case OPT_VIEW:
        what = "AZ,EL in degrees, elevation in [-90, 90]";
        if (mdx_parse_view(v, &o->render.azimuth, &o->render.elevation)) break;
        o->render.have_view = 1;
        return 0;
    case OPT_SIZE:
        what = "WxH in pixels";
        if (mdx_parse_size(v, &o->render.width, &o->render.height)) break;
        return 0;
    case OPT_VIEWS:
        what = "a count from 1 to 16";
        if (parse_count(v, 16, &n) || n == 0) break;
        o->render.views = (uint32_t)n;
        return 0;
    case OPT_UP:
        what = "x, y or z";
        if (parse_name(v, up_names, NAME_COUNT(up_names), &o->render.up_axis)) break;
        return 0;
    case OPT_COLOR_BY:
        what = "component, branch or none";
        if (parse_name(v, color_names, NAME_COUNT(color_names), &o->color_by)) break;
        return 0;
    case OPT_LAST_STAGE:
        what = "contract, tree, branches, sweep or components";
        if (parse_stage(v, &o->decomp.last_stage)) break;
        return 0;
    case OPT_ADVANCE:
        what = "vertex or fixed";
        if (parse_name(v, advance_names, NAME_COUNT(advance_names), &k)) break;
        o->decomp.advance = (mdc_sweep_advance)k;
        return 0;
    case OPT_MEASURE:
        what = "perimeter or area";
        if (parse_name(v, measure_names, NAME_COUNT(measure_names), &k)) break;
        o->decomp.measure = (mdc_sweep_measure)k;
        return 0;
    case OPT_SMOOTHING:
        what = "none, median or gaussian";
        if (parse_name(v, smoothing_names, NAME_COUNT(smoothing_names), &k)) break;
        o->decomp.smoothing = (mdc_smoothing)k;
        return 0;
    case OPT_SMOOTHING_WIDTH:
        what = "a whole number of samples";
        if (parse_count(v, UINT32_MAX, &n)) break;
        o->decomp.smoothing_width = (uint32_t)n;
        return 0;
    case OPT_FORMAT:
        what = "obj, off, ply, stl or auto";
        if (parse_format(v, &o->format)) break;
        return 0;
    case OPT_FIXED_STEP:
    case OPT_MAX_TURN:
    case OPT_CRITICAL_JUMP:
    case OPT_NOISE:
    case OPT_MIN_AREA:
    case OPT_CREASE_ANGLE:
    case OPT_CREASE_BRIDGE:
    case OPT_CREASE_STRENGTH:
    case OPT_CREASE_BAND:
    case OPT_WELD:
        /* ranges are the library's to check: mdc_decompose names the field */
        if (parse_number(v, &x)) break;
        if (row->id == OPT_FIXED_STEP) o->decomp.fixed_step = x;
        else if (row->id == OPT_MAX_TURN) o->decomp.max_turn_degrees = x;
        else if (row->id == OPT_CRITICAL_JUMP) o->decomp.critical_jump = x;
        else if (row->id == OPT_NOISE) o->decomp.noise_threshold = x;
        else if (row->id == OPT_MIN_AREA) o->decomp.min_component_area = x;
        else if (row->id == OPT_CREASE_ANGLE) o->decomp.crease_angle = x;
        else if (row->id == OPT_CREASE_BRIDGE) o->decomp.crease_bridge = x;
        else if (row->id == OPT_CREASE_STRENGTH) o->decomp.crease_strength = x;
        else if (row->id == OPT_CREASE_BAND) o->decomp.crease_band = x;
        else o->mesh.weld_tolerance = x;
        return 0;
    default: return 0;
    }
    return complain(EXIT_BAD_INPUT, "%s: '%s' is not %s", row->name, v, what);
}

/* Returns 0, or the exit status (after saying why). */
static int parse_args(int argc, char **argv, options *o)
{
    int only_files = 0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i], *value = NULL, *eq;
        const option_row *row = NULL;
        size_t len;
        int st;
        if (only_files || a[0] != '-' || a[1] == '\0') {
            if (o->input) return complain(EXIT_USAGE, "one INPUT only, got %s and %s (try --help)", o->input, a);
            o->input = a;
            continue;
        }
        if (strcmp(a, "--") == 0) {
            only_files = 1;
            continue;
        }
        eq = a[1] == '-' ? strchr(a, '=') : NULL;
        len = eq ? (size_t)(eq - a) : strlen(a);
        for (size_t k = 0; k < OPTION_COUNT; ++k) {
            const char *name = option_table[k].name;
            if (name && strlen(name) == len && strncmp(a, name, len) == 0) row = &option_table[k];
        }
        if (!row) return complain(EXIT_USAGE, "unknown option %.*s (try --help)", (int)len, a);
        if (eq && !row->value) return complain(EXIT_USAGE, "%s takes no value", row->name);
        if (row->value) {
            if (eq) value = eq + 1;
            else if (i + 1 < argc) value = argv[++i];
            else return complain(EXIT_USAGE, "%s needs %s", row->name, row->value);
        }
        st = apply_option(o, row, value);
        if (st) return st;
    }
    if (!o->input) return complain(EXIT_USAGE, "no INPUT given (try --help)");
    return 0;
}

/* The outputs that need a stage beyond --last-stage, and names that
 * cannot work, are refused before the decomposition runs. */
static int check_outputs(const options *o)
{
    const mdc_stage last = o->decomp.last_stage;
    struct {
        const char *path, *option;
        mdc_stage needs;
    } need[] = {
        {o->out_mesh, "-o", MDC_STAGE_COMPONENTS},
        {o->out_seg, "--seg", MDC_STAGE_COMPONENTS},
        {o->out_html, "--html", MDC_STAGE_COMPONENTS},
        {o->out_profile, "--profile", MDC_STAGE_SWEEP},
        {o->out_plot, "--plot", MDC_STAGE_SWEEP},
        {o->out_render && o->color_by == COLOR_COMPONENT ? o->out_render : NULL, "--render --color-by component",
         MDC_STAGE_COMPONENTS},
        {o->out_render && o->color_by == COLOR_BRANCH ? o->out_render : NULL, "--render --color-by branch",
         MDC_STAGE_BRANCHES},
    };
    for (size_t i = 0; i < sizeof need / sizeof need[0]; ++i)
        if (need[i].path && last < need[i].needs)
            return complain(EXIT_BAD_INPUT, "%s needs the %s stage, but --last-stage is %s", need[i].option,
                            mdc_stage_name(need[i].needs), mdc_stage_name(last));
    if (o->out_mesh && mdc_format_from_path(o->out_mesh) == MDC_FORMAT_AUTO)
        return complain(EXIT_BAD_INPUT, "-o %s: the extension names no format (.ply, .obj, .off, .stl, .glb or .gltf)",
                        o->out_mesh);
    if (o->out_json && o->out_profile && strcmp(o->out_json, "-") == 0 && strcmp(o->out_profile, "-") == 0)
        return complain(EXIT_USAGE, "--json and --profile cannot both write to stdout");
    return 0;
}

/* ---- progress ------------------------------------------------------------ */

typedef struct progress {
    double start;     /* when the run began */
    double last_draw; /* when the line was last drawn */
    int tty;          /* stderr is a terminal */
    int quiet;
    int drawn_len;    /* length of the line on the screen, 0 for none */
    char what[80];    /* what that line shows */
} progress;

/* Draws "meshdecomp: WHAT NN%" over the previous line (fraction < 0: no
 * percentage). The first second stays silent, so that quick runs print
 * nothing; after that the line is redrawn at most ten times a second, and
 * at once when WHAT changes. */
static void progress_show(progress *p, const char *what, double fraction)
{
    char line[128];
    double t = now_seconds();
    int n, same;
    if (p->quiet || !p->tty || t - p->start < QUIET_SECONDS) return;
    same = strncmp(p->what, what, sizeof p->what - 1) == 0; /* a long WHAT is cut short */
    if (p->drawn_len && same && t - p->last_draw < 0.1) return;
    if (fraction >= 0.0)
        n = snprintf(line, sizeof line, "meshdecomp: %s %d%%", what, (int)(fraction * 100.0));
    else
        n = snprintf(line, sizeof line, "meshdecomp: %s", what);
    if (n < 0) return;
    if (n >= (int)sizeof line) n = (int)sizeof line - 1;
    fprintf(stderr, "\r%s%*s", line, p->drawn_len > n ? p->drawn_len - n : 0, "");
    fflush(stderr);
    p->drawn_len = n;
    p->last_draw = t;
    snprintf(p->what, sizeof p->what, "%s", what);
}

static int on_progress(void *user, mdc_stage stage, double fraction)
{
    progress_show((progress *)user, mdc_stage_name(stage), fraction);
    return 0;
}

/* Blanks the progress line, so that an error line stands alone. */
static void progress_clear(progress *p)
{
    if (!p->drawn_len) return;
    fprintf(stderr, "\r%*s\r", p->drawn_len, "");
    p->drawn_len = 0;
}

/* Ends the progress line with `summary` when the run was long enough to
 * deserve one. */
static void progress_finish(progress *p, const char *summary)
{
    int n = (int)strlen(summary);
    if (p->quiet || now_seconds() - p->start < QUIET_SECONDS) return;
    if (p->drawn_len) fputc('\r', stderr);
    fprintf(stderr, "meshdecomp: %s%*s\n", summary, p->drawn_len > n + 12 ? p->drawn_len - n - 12 : 0, "");
    p->drawn_len = 0;
}

/* ---- the run ------------------------------------------------------------- */

typedef struct run {
    const options *o;
    progress prog;
    const mdc_mesh *mesh;
    const mdc_decomp *decomp;
    double t_load, t_decompose, t_outputs;
    mdc_write_params write; /* glTF: up_axis from --up */
} run;

static int fail(run *r, int status, const char *fmt, ...) MDX_PRINTF_(3, 4);
static int fail(run *r, int status, const char *fmt, ...)
{
    va_list ap;
    progress_clear(&r->prog);
    fputs("meshdecomp: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    return status;
}

/* A library failure about `path`: its position when the library gave one. */
static int fail_diag(run *r, const char *path, mdc_status st, const mdc_diag *d)
{
    char where[64] = "";
    if (d->line != MDC_DIAG_NONE) snprintf(where, sizeof where, ":%llu", (unsigned long long)d->line);
    else if (d->offset != MDC_DIAG_NONE)
        snprintf(where, sizeof where, ": byte %llu", (unsigned long long)d->offset);
    else if (d->face != MDC_DIAG_NONE)
        snprintf(where, sizeof where, ": face %llu", (unsigned long long)d->face);
    return fail(r, EXIT_BAD_INPUT, "%s%s: %s (%s)", path, where, d->message[0] ? d->message : mdc_status_string(st),
                mdc_status_name(st));
}

/* A failure of reading or decomposing: the parameters, not the file, are at
 * fault for MDC_ERROR_INVALID_ARGUMENT, and the message names the field. */
static int fail_run(run *r, mdc_status st, const mdc_diag *d)
{
    if (st == MDC_ERROR_INVALID_ARGUMENT)
        return fail(r, EXIT_BAD_INPUT, "bad option value: %s (%s)", d->message, mdc_status_name(st));
    return fail_diag(r, r->o->input, st, d);
}

/* Opens an output for writing text; "-" is stdout. */
static FILE *open_out(const char *path)
{
    if (strcmp(path, "-") == 0) return stdout;
    return fopen(path, "w");
}

/* Closes what open_out gave; returns 0 when every byte got out. */
static int close_out(FILE *f, const char *path)
{
    int bad = ferror(f);
    if (f == stdout) return fflush(f) != 0 || bad;
    bad = fclose(f) != 0 || bad;
    if (bad) remove(path);
    return bad;
}

static int fail_write(run *r, const char *path)
{
    const char *why = errno ? strerror(errno) : "write error";
    return fail(r, EXIT_BAD_INPUT, "%s: cannot write the file: %s", path, why);
}

/* A failure the support library described; its text may name the file
 * already. */
static int fail_support(run *r, const char *path, const char *err)
{
    if (strstr(err, path)) return fail(r, EXIT_BAD_INPUT, "%s", err);
    return fail(r, EXIT_BAD_INPUT, "%s: %s", path, err);
}

/* A double as %.*g when finite, else the text `none` (JSON null, an empty
 * CSV field), so that no output holds "nan" or "inf". */
static void put_num(FILE *f, double v, int digits, const char *none)
{
    if (isfinite(v)) fprintf(f, "%.*g", digits, v);
    else fputs(none, f);
}

/* ---- -o and --seg -------------------------------------------------------- */

/* With --split-cut-triangles: the split mesh, each piece with its own label. */
static int write_split_mesh(run *r, const char *path, const mdc_split_mesh *sm)
{
    mdc_mesh_params mp;
    mdc_mesh *cut = NULL;
    mdc_diag d;
    mdc_status st;
    MDC_MESH_PARAMS_INIT(&mp);
    mp.cleanup = 0; /* keep every piece, in order, so that the labels line up */
    st = mdc_mesh_create(sm->positions, MDC_FLOAT64, sm->vertex_count, 0, sm->triangles, sm->triangle_count, &mp,
                         &cut, &d);
    if (st == MDC_OK) st = mdc_mesh_write_file(cut, path, MDC_FORMAT_AUTO, sm->labels, &r->write, &d);
    mdc_mesh_free(cut);
    return st == MDC_OK ? 0 : fail_diag(r, path, st, &d);
}

static int write_mesh(run *r, const char *path)
{
    const mdc_mesh *m = r->mesh;
    const uint32_t *in_labels = mdc_decomp_face_labels(r->decomp), *map = mdc_mesh_face_map(m);
    size_t nf = mdc_mesh_triangle_count(m);
    uint32_t *labels = (uint32_t *)malloc((nf ? nf : 1) * sizeof *labels);
    mdc_diag d;
    mdc_status st;
    mdc_split_mesh sm;
    sm.struct_size = sizeof sm;
    if (mdc_decomp_get_split_mesh(r->decomp, &sm) == MDC_OK) {
        free(labels);
        return write_split_mesh(r, path, &sm);
    }
    if (!labels) return fail(r, EXIT_BAD_INPUT, "%s: out of memory", path);
    /* the writers colour kept triangles; each takes its input face's label */
    for (size_t t = 0; t < nf; ++t) labels[t] = in_labels[map[t]];
    st = mdc_mesh_write_file(m, path, MDC_FORMAT_AUTO, labels, &r->write, &d);
    free(labels);
    return st == MDC_OK ? 0 : fail_diag(r, path, st, &d);
}

static int write_seg(run *r, const char *path)
{
    mdc_diag d;
    mdc_status st = mdc_seg_write_file(path, mdc_decomp_face_labels(r->decomp),
                                       mdc_mesh_input_face_count(r->mesh), &d);
    return st == MDC_OK ? 0 : fail_diag(r, path, st, &d);
}

/* ---- --skeleton ---------------------------------------------------------- */

static void put_lines(FILE *f, const uint32_t *ev, const uint8_t *kind, const uint8_t *tree, size_t ne,
                      int want_kind)
{
    for (size_t e = 0; e < ne; ++e) {
        if (want_kind >= 0 ? kind[e] != want_kind : !tree[e]) continue;
        fprintf(f, "l %lu %lu\n", (unsigned long)ev[2 * e] + 1, (unsigned long)ev[2 * e + 1] + 1);
    }
}

/* Text on one line: a control character in a file name would end the
 * comment it is written in. */
static void put_one_line(FILE *f, const char *s)
{
    for (; *s; ++s) fputc((unsigned char)*s < 0x20 ? '?' : *s, f);
}

static int file_sink(void *user, const void *data, size_t size)
{
    return fwrite(data, 1, size, (FILE *)user) == size ? 0 : 1;
}

/* --skeleton OUT.glb / OUT.gltf: the library's glTF skeleton writer. */
static int write_skeleton_gltf(run *r, const char *path, mdc_format format)
{
    mdc_diag d;
    mdc_status st;
    FILE *f;
    errno = 0;
    f = fopen(path, "wb");
    if (!f) return fail_write(r, path);
    st = mdc_skeleton_write(r->decomp, format, &r->write, file_sink, f, &d);
    if (fclose(f) != 0 && st == MDC_OK) return fail_write(r, path);
    if (st != MDC_OK) remove(path);
    return st == MDC_OK ? 0 : fail_diag(r, path, st, &d);
}

static int write_skeleton(run *r, const char *path)
{
    const mdc_decomp *dc = r->decomp;
    size_t nv = mdc_skeleton_vertex_count(dc), ne = mdc_skeleton_edge_count(dc), nskel = 0, ntree = 0;
    const double *pos = mdc_skeleton_positions(dc);
    const uint32_t *ev = mdc_skeleton_edges(dc);
    const uint8_t *kind = mdc_skeleton_edge_kinds(dc), *tree = mdc_skeleton_tree_edges(dc);
    FILE *f;
    mdc_format format = mdc_format_from_path(path);
    if (format == MDC_FORMAT_GLB || format == MDC_FORMAT_GLTF) return write_skeleton_gltf(r, path, format);
    for (size_t e = 0; e < ne; ++e) {
        nskel += kind[e] == MDC_SKELETON_EDGE_SKELETAL;
        ntree += tree && tree[e];
    }
    errno = 0;
    f = fopen(path, "w");
    if (!f) return fail_write(r, path);
    fputs("# skeleton of ", f);
    put_one_line(f, r->o->input);
    fprintf(f, " by meshdecomp %s: %zu vertices, %zu skeletal and %zu virtual edges", mdc_version_string(), nv,
            nskel, ne - nskel);
    if (tree) fprintf(f, ", %zu in the skeletal tree (group tree repeats them)", ntree);
    fputs("\n# the mesh's coordinates: open it beside the mesh\n", f);
    for (size_t v = 0; v < nv; ++v)
        fprintf(f, "v %.9g %.9g %.9g\n", pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]);
    /* the groups are written even when empty, so that readers find both */
    fputs("g skeletal\n", f);
    put_lines(f, ev, kind, tree, ne, MDC_SKELETON_EDGE_SKELETAL);
    fputs("g virtual\n", f);
    put_lines(f, ev, kind, tree, ne, MDC_SKELETON_EDGE_VIRTUAL);
    if (tree) {
        fputs("g tree\n", f);
        put_lines(f, ev, kind, tree, ne, -1);
    }
    return close_out(f, path) ? fail_write(r, path) : 0;
}

/* ---- --profile ----------------------------------------------------------- */

static int write_profile(run *r, const char *path)
{
    size_t nb = mdc_decomp_branch_count(r->decomp);
    FILE *f;
    errno = 0;
    f = open_out(path);
    if (!f) return fail_write(r, path);
    fputs("branch,t,F,H,critical,F_smooth,f_other,gap,px,py,pz,nx,ny,nz\n", f);
    for (size_t b = 0; b < nb; ++b) {
        size_t n = 0;
        const mdc_sweep_sample *s = mdc_decomp_sweep_samples(r->decomp, b, &n);
        for (size_t i = 0; s && i < n; ++i) {
            const double rest[] = {s[i].f_smooth, s[i].f_other, s[i].gap, s[i].point[0], s[i].point[1],
                                   s[i].point[2], s[i].normal[0], s[i].normal[1], s[i].normal[2]};
            fprintf(f, "%zu,", b);
            put_num(f, s[i].t, 9, "");
            fputc(',', f);
            put_num(f, s[i].f, 9, "");
            fprintf(f, ",%lu,%lu", (unsigned long)s[i].h, (unsigned long)s[i].critical);
            for (size_t k = 0; k < sizeof rest / sizeof rest[0]; ++k) {
                fputc(',', f);
                put_num(f, rest[k], 9, "");
            }
            fputc('\n', f);
        }
    }
    return close_out(f, path) ? fail_write(r, path) : 0;
}

/* ---- --plot -------------------------------------------------------------- */

static int write_plot(run *r, const char *path)
{
    mdx_profile *pr = NULL;
    mdx_plot_options po;
    size_t n = 0;
    char err[256], title[256];
    int bad;
    if (mdx_profiles_from_decomp(r->decomp, &pr, &n, err, sizeof err))
        return fail(r, EXIT_BAD_INPUT, "%s: %s", path, err);
    mdx_plot_options_init(&po);
    snprintf(title, sizeof title, "%s: sweep profiles of %zu branches", r->o->input, n);
    po.title = title;
    bad = mdx_plot_profiles_svg(path, pr, n, &po, err, sizeof err);
    mdx_profiles_free(pr, n);
    return bad ? fail_support(r, path, err) : 0;
}

/* ---- --render ------------------------------------------------------------ */

/* One label per input face: the branch whose edges' ATLs hold it, or the
 * branch count for faces of skeleton edges in no branch (edges the
 * skeletal tree dropped). A twin branch repeats its first's edges, which
 * keep the first's label. NULL when out of memory. */
static uint32_t *branch_labels(const mdc_decomp *dc, size_t nin)
{
    size_t ne = mdc_skeleton_edge_count(dc), nb = mdc_decomp_branch_count(dc);
    const uint32_t *boff = NULL, *bedge = mdc_decomp_branch_edges(dc, &boff);
    const uint32_t *aoff = NULL, *atl = mdc_skeleton_atl(dc, &aoff);
    uint32_t *edge_branch = (uint32_t *)malloc((ne ? ne : 1) * sizeof *edge_branch);
    uint32_t *labels = (uint32_t *)malloc((nin ? nin : 1) * sizeof *labels);
    if (!edge_branch || !labels) {
        free(edge_branch);
        free(labels);
        return NULL;
    }
    for (size_t e = 0; e < ne; ++e) edge_branch[e] = (uint32_t)nb;
    for (size_t b = 0; bedge && b < nb; ++b)
        for (uint32_t k = boff[b]; k < boff[b + 1]; ++k)
            if (bedge[k] < ne && edge_branch[bedge[k]] == nb) edge_branch[bedge[k]] = (uint32_t)b;
    for (size_t f = 0; f < nin; ++f) labels[f] = (uint32_t)nb;
    for (size_t e = 0; atl && e < ne; ++e)
        for (uint32_t k = aoff[e]; k < aoff[e + 1]; ++k)
            if (atl[k] < nin) labels[atl[k]] = edge_branch[e];
    free(edge_branch);
    return labels;
}

static int write_render(run *r, const char *path)
{
    const options *o = r->o;
    const mdc_decomp *dc = r->decomp;
    size_t nin = mdc_mesh_input_face_count(r->mesh);
    uint32_t *owned = NULL;
    const uint32_t *labels = NULL;
    char err[256];
    int bad;
    if (o->render_labels) {
        mdc_diag d;
        uint32_t *read = NULL;
        size_t count = 0;
        if (mdc_seg_read_file(o->render_labels, nin, NULL, &read, &count, &d) != MDC_OK)
            return fail(r, EXIT_BAD_INPUT, "%s:%lld: %s", o->render_labels, (long long)d.line, d.message);
        bad = mdx_render_mesh_png(path, r->mesh, read, nin, NULL, 0, NULL, NULL, 0, &o->render, err, sizeof err);
        mdc_free(NULL, read);
        return bad ? fail_support(r, path, err) : 0;
    }
    if (o->color_by == COLOR_COMPONENT) {
        labels = mdc_decomp_face_labels(dc);
    } else if (o->color_by == COLOR_BRANCH) {
        owned = branch_labels(dc, nin);
        if (!owned) return fail(r, EXIT_BAD_INPUT, "%s: out of memory", path);
        labels = owned;
    }
    if (o->skeleton_overlay)
        bad = mdx_render_mesh_png(path, r->mesh, labels, labels ? nin : 0, mdc_skeleton_positions(dc),
                                  mdc_skeleton_vertex_count(dc), mdc_skeleton_edges(dc),
                                  mdc_skeleton_edge_kinds(dc), mdc_skeleton_edge_count(dc), &o->render, err,
                                  sizeof err);
    else
        bad = mdx_render_mesh_png(path, r->mesh, labels, labels ? nin : 0, NULL, 0, NULL, NULL, 0, &o->render,
                                  err, sizeof err);
    free(owned);
    return bad ? fail_support(r, path, err) : 0;
}

/* ---- --json -------------------------------------------------------------- */

static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; ++s) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
        else if (c < 0x20 || c == 0x7f) fprintf(f, "\\u%04x", c);
        else fputc(c, f);
    }
    fputc('"', f);
}

static void json_num(FILE *f, double v) { put_num(f, v, 9, "null"); }

static void json_vec3(FILE *f, const double *v)
{
    fputc('[', f);
    for (int k = 0; k < 3; ++k) {
        if (k) fputc(',', f);
        json_num(f, v[k]);
    }
    fputc(']', f);
}

static void json_index(FILE *f, uint32_t v)
{
    if (v == MDC_MESH_NONE) fputs("null", f);
    else fprintf(f, "%lu", (unsigned long)v);
}

static void json_counts(FILE *f, const run *r)
{
    const mdc_decomp *dc = r->decomp;
    size_t ne = mdc_skeleton_edge_count(dc), nskel = 0, ntree = 0;
    const uint8_t *kind = mdc_skeleton_edge_kinds(dc), *tree = mdc_skeleton_tree_edges(dc);
    for (size_t e = 0; e < ne; ++e) {
        nskel += kind[e] == MDC_SKELETON_EDGE_SKELETAL;
        ntree += tree && tree[e];
    }
    fprintf(f, "  \"counts\": {\"input_faces\": %zu, \"input_vertices\": %zu, \"kept_faces\": %zu, "
               "\"kept_vertices\": %zu, \"parts\": %zu,\n",
            mdc_mesh_input_face_count(r->mesh), mdc_mesh_input_vertex_count(r->mesh),
            mdc_mesh_triangle_count(r->mesh), mdc_mesh_vertex_count(r->mesh), mdc_mesh_part_count(r->mesh));
    fprintf(f, "    \"skeleton_vertices\": %zu, \"skeleton_edges\": %zu, \"skeletal_edges\": %zu, "
               "\"virtual_edges\": %zu,\n",
            mdc_skeleton_vertex_count(dc), ne, nskel, ne - nskel);
    fprintf(f, "    \"tree_edges\": %zu, \"branches\": %zu, \"components\": %zu},\n", ntree,
            mdc_decomp_branch_count(dc), mdc_decomp_component_count(dc));
}

static void json_components(FILE *f, const run *r)
{
    size_t nc = mdc_decomp_component_count(r->decomp);
    fputs("  \"components\": [", f);
    for (size_t c = 0; c < nc; ++c) {
        mdc_component_info ci;
        ci.struct_size = sizeof ci;
        if (mdc_decomp_get_component(r->decomp, c, &ci) != MDC_OK) continue;
        fprintf(f, "%s\n    {\"id\": %zu, \"faces\": %llu, \"area\": ", c ? "," : "", c,
                (unsigned long long)ci.faces);
        json_num(f, ci.area);
        fputs(", \"centroid\": ", f);
        json_vec3(f, ci.centroid);
        fputs(", \"bbox\": [", f);
        json_vec3(f, ci.bbox_min);
        fputc(',', f);
        json_vec3(f, ci.bbox_max);
        fprintf(f, "], \"part\": %lu, \"branch\": ", (unsigned long)ci.part);
        json_index(f, ci.branch);
        fputs(", \"t_begin\": ", f);
        json_num(f, ci.t_begin);
        fputs(", \"t_end\": ", f);
        json_num(f, ci.t_end);
        fputc('}', f);
    }
    fputs(nc ? "\n  ],\n" : "],\n", f);
}

static void json_branches(FILE *f, const run *r)
{
    size_t nb = mdc_decomp_branch_count(r->decomp);
    fputs("  \"branches\": [", f);
    for (size_t b = 0; b < nb; ++b) {
        mdc_branch_info bi;
        size_t n = 0, crit = 0;
        const mdc_sweep_sample *s = mdc_decomp_sweep_samples(r->decomp, b, &n);
        bi.struct_size = sizeof bi;
        if (mdc_decomp_get_branch(r->decomp, b, &bi) != MDC_OK) continue;
        for (size_t i = 0; s && i < n; ++i) crit += s[i].critical != 0;
        fprintf(f, "%s\n    {\"id\": %zu, \"leaf\": %lu, \"end\": %lu, \"edges\": %lu, \"part\": %lu, "
                   "\"round\": %lu, \"weight\": ",
                b ? "," : "", b, (unsigned long)bi.leaf, (unsigned long)bi.end, (unsigned long)bi.edge_count,
                (unsigned long)bi.part, (unsigned long)bi.round);
        json_num(f, bi.weight);
        fputs(", \"length\": ", f);
        json_num(f, bi.length);
        fputs(", \"twin\": ", f);
        json_index(f, bi.twin);
        fprintf(f, ", \"samples\": %zu, \"critical_points\": %zu}", s ? n : 0, crit);
    }
    fputs(nb ? "\n  ],\n" : "],\n", f);
}

static void json_timings(FILE *f, const run *r, double total)
{
    fputs("  \"timings\": {\"load\": ", f);
    json_num(f, r->t_load);
    for (int s = MDC_STAGE_CONTRACT; s <= MDC_STAGE_COMPONENTS; ++s) {
        fprintf(f, ", \"%s\": ", mdc_stage_name((mdc_stage)s));
        json_num(f, mdc_decomp_stage_seconds(r->decomp, (mdc_stage)s));
    }
    fputs(", \"decompose\": ", f);
    json_num(f, r->t_decompose);
    fputs(", \"outputs\": ", f);
    json_num(f, r->t_outputs);
    fputs(", \"total\": ", f);
    json_num(f, total);
    fputs("},\n", f);
}

static void json_params(FILE *f, const options *o)
{
    const mdc_decomp_params *p = &o->decomp;
    fprintf(f, "  \"params\": {\"struct_size\": %zu, \"allocator\": null, \"progress\": %s, "
               "\"progress_user\": null,\n",
            p->struct_size, p->progress ? "\"stderr\"" : "null");
    fprintf(f, "    \"last_stage\": \"%s\", \"advance\": \"%s\", \"fixed_step\": ", mdc_stage_name(p->last_stage),
            name_of(advance_names, NAME_COUNT(advance_names), (int)p->advance));
    json_num(f, p->fixed_step);
    fprintf(f, ", \"measure\": \"%s\", \"smoothing\": \"%s\", \"smoothing_width\": %lu,\n",
            name_of(measure_names, NAME_COUNT(measure_names), (int)p->measure),
            name_of(smoothing_names, NAME_COUNT(smoothing_names), (int)p->smoothing),
            (unsigned long)p->smoothing_width);
    fputs("    \"max_turn_degrees\": ", f);
    json_num(f, p->max_turn_degrees);
    fputs(", \"critical_jump\": ", f);
    json_num(f, p->critical_jump);
    fputs(", \"noise_threshold\": ", f);
    json_num(f, p->noise_threshold);
    fprintf(f, ", \"split_cut_triangles\": %s, \"min_component_area\": ", p->split_cut_triangles ? "true" : "false");
    json_num(f, p->min_component_area);
    fprintf(f, ",\n    \"paper_only\": %s, \"crease_angle\": ", p->paper_only ? "true" : "false");
    json_num(f, p->crease_angle);
    fputs(", \"crease_bridge\": ", f);
    json_num(f, p->crease_bridge);
    fputs(", \"crease_strength\": ", f);
    json_num(f, p->crease_strength);
    fputs(", \"crease_band\": ", f);
    json_num(f, p->crease_band);
    fputs("},\n", f);
    fprintf(f, "  \"mesh_params\": {\"format\": \"%s\", \"cleanup\": %s, \"weld_tolerance\": ",
            mdc_format_name(o->format), o->mesh.cleanup ? "true" : "false");
    json_num(f, o->mesh.weld_tolerance);
    fprintf(f, ", \"max_vertices\": %llu, \"max_faces\": %llu}\n", (unsigned long long)o->mesh.max_vertices,
            (unsigned long long)o->mesh.max_faces);
}

static int write_json(run *r, const char *path, double total)
{
    FILE *f;
    errno = 0;
    f = open_out(path);
    if (!f) return fail_write(r, path);
    fprintf(f, "{\n  \"program\": \"meshdecomp\", \"version\": \"%s\", \"input\": ", mdc_version_string());
    json_string(f, r->o->input);
    fprintf(f, ", \"format\": \"%s\",\n", mdc_format_name(mdc_mesh_source_format(r->mesh)));
    json_counts(f, r);
    json_components(f, r);
    json_branches(f, r);
    json_timings(f, r, total);
    json_params(f, r->o);
    fputs("}\n", f);
    return close_out(f, path) ? fail_write(r, path) : 0;
}

/* ---- the summary --------------------------------------------------------- */

static void print_summary(const run *r, double total)
{
    const mdc_decomp *dc = r->decomp;
    size_t nc = mdc_decomp_component_count(dc);
    printf("%s: %zu faces (%zu kept after cleanup), %zu part%s\n", r->o->input, mdc_mesh_input_face_count(r->mesh),
           mdc_mesh_triangle_count(r->mesh), mdc_mesh_part_count(r->mesh),
           mdc_mesh_part_count(r->mesh) == 1 ? "" : "s");
    printf("skeleton: %zu vertices, %zu edges; %zu branches\n", mdc_skeleton_vertex_count(dc),
           mdc_skeleton_edge_count(dc), mdc_decomp_branch_count(dc));
    if (r->o->decomp.last_stage < MDC_STAGE_COMPONENTS)
        printf("components: not made (--last-stage %s)\n", mdc_stage_name(r->o->decomp.last_stage));
    else
        printf("components: %zu\n", nc);
    if (nc) printf("  %5s %8s %12s %7s\n", "#", "faces", "area", "branch");
    for (size_t c = 0; c < nc; ++c) {
        mdc_component_info ci;
        ci.struct_size = sizeof ci;
        if (mdc_decomp_get_component(dc, c, &ci) != MDC_OK) continue;
        printf("  %5zu %8llu %12.6g ", c, (unsigned long long)ci.faces, ci.area);
        if (ci.branch == MDC_MESH_NONE) printf("%7s\n", "-");
        else printf("%7lu\n", (unsigned long)ci.branch);
    }
    printf("seconds: load %.3f", r->t_load);
    for (int s = MDC_STAGE_CONTRACT; s <= MDC_STAGE_COMPONENTS; ++s)
        printf(", %s %.3f", mdc_stage_name((mdc_stage)s), mdc_decomp_stage_seconds(dc, (mdc_stage)s));
    printf(", total %.3f\n", total);
}

/* ---- --html -------------------------------------------------------------- */

/* The page shows what -o writes: the split mesh with --split-cut-triangles. */
static int write_html(run *r, const char *path)
{
    const mdc_mesh *m = r->mesh;
    mdc_mesh *cut = NULL;
    uint32_t *labels = NULL;
    const uint32_t *use;
    mdc_split_mesh sm;
    char err[512];
    int bad;
    sm.struct_size = sizeof sm;
    if (mdc_decomp_get_split_mesh(r->decomp, &sm) == MDC_OK) {
        mdc_mesh_params mp;
        mdc_diag d;
        mdc_status st;
        MDC_MESH_PARAMS_INIT(&mp);
        mp.cleanup = 0;
        st = mdc_mesh_create(sm.positions, MDC_FLOAT64, sm.vertex_count, 0, sm.triangles, sm.triangle_count, &mp,
                             &cut, &d);
        if (st != MDC_OK) return fail_diag(r, path, st, &d);
        m = cut;
        use = sm.labels;
    } else {
        const uint32_t *in = mdc_decomp_face_labels(r->decomp), *map = mdc_mesh_face_map(m);
        size_t nf = mdc_mesh_triangle_count(m);
        labels = (uint32_t *)malloc((nf ? nf : 1) * sizeof *labels);
        if (!labels) return fail(r, EXIT_BAD_INPUT, "%s: out of memory", path);
        for (size_t t = 0; t < nf; ++t) labels[t] = in[map[t]];
        use = labels;
    }
    bad = mdx_viewer_write_html(path, m, use, r->decomp, r->o->input, r->o->render.up_axis, err, sizeof err);
    free(labels);
    mdc_mesh_free(cut);
    return bad ? fail_support(r, path, err) : 0;
}

/* ---- main ---------------------------------------------------------------- */

/* Every requested output, JSON last so that it can time the others. */
static int write_outputs(run *r)
{
    const options *o = r->o;
    struct {
        const char *path;
        int (*write)(run *, const char *);
    } out[] = {
        {o->out_mesh, write_mesh},
        {o->out_seg, write_seg},
        {o->out_skeleton, write_skeleton},
        {o->out_profile, write_profile},
        {o->out_plot, write_plot},
        {o->out_render, write_render},
        {o->out_html, write_html},
    };
    double t0 = now_seconds();
    for (size_t i = 0; i < sizeof out / sizeof out[0]; ++i) {
        char what[64];
        int st;
        if (!out[i].path) continue;
        snprintf(what, sizeof what, "writing %s", out[i].path);
        progress_show(&r->prog, what, -1.0);
        st = out[i].write(r, out[i].path);
        if (st) return st;
    }
    r->t_outputs = now_seconds() - t0;
    if (o->out_json) return write_json(r, o->out_json, now_seconds() - r->prog.start);
    if (!o->out_mesh && !o->out_seg && !o->out_skeleton && !o->out_profile && !o->out_plot && !o->out_render &&
        !o->out_html)
        print_summary(r, now_seconds() - r->prog.start);
    return 0;
}

int main(int argc, char **argv)
{
    options o;
    run r;
    mdc_mesh *mesh = NULL;
    mdc_decomp *decomp = NULL;
    mdc_diag d;
    mdc_status st;
    double t;
    int status;
    char summary[512];

    memset(&o, 0, sizeof o);
    memset(&r, 0, sizeof r);
    r.prog.start = now_seconds();
    MDC_MESH_PARAMS_INIT(&o.mesh);
    MDC_DECOMP_PARAMS_INIT(&o.decomp);
    mdx_render_options_init(&o.render);
    o.color_by = COLOR_COMPONENT;
    o.format = MDC_FORMAT_AUTO;
    status = parse_args(argc, argv, &o);
    if (!status) status = check_outputs(&o);
    if (status) return status;
    r.o = &o;
    MDC_WRITE_PARAMS_INIT(&r.write);
    r.write.up_axis = o.render.up_axis;
    r.prog.quiet = o.quiet;
    r.prog.tty = MDX_ISATTY(stderr);
    o.decomp.progress = on_progress;
    o.decomp.progress_user = &r.prog;

    st = mdc_mesh_read_file(o.input, o.format, &o.mesh, &mesh, &d);
    if (st != MDC_OK) return fail_run(&r, st, &d);
    if (MDC_DIAG_HAS_WARNING(&d) && !o.quiet) {
        /* read, with something to say (an ASCII STL without endsolid) */
        if (d.line != MDC_DIAG_NONE)
            fprintf(stderr, "meshdecomp: %s:%lld: warning: %s\n", o.input, (long long)d.line, d.message);
        else
            fprintf(stderr, "meshdecomp: %s: warning: %s\n", o.input, d.message);
    }
    r.mesh = mesh;
    r.t_load = now_seconds() - r.prog.start;

    t = now_seconds();
    st = mdc_decompose(mesh, &o.decomp, &decomp, &d);
    if (st != MDC_OK) {
        status = fail_run(&r, st, &d);
        mdc_mesh_free(mesh);
        return status;
    }
    r.decomp = decomp;
    r.t_decompose = now_seconds() - t;

    status = write_outputs(&r);
    if (!status) {
        char made[64];
        if (o.decomp.last_stage < MDC_STAGE_COMPONENTS)
            snprintf(made, sizeof made, "up to the %s stage", mdc_stage_name(o.decomp.last_stage));
        else
            snprintf(made, sizeof made, "%zu components", mdc_decomp_component_count(decomp));
        snprintf(summary, sizeof summary, "%s: %zu faces, %s in %.2f s (load %.2f, decompose %.2f, outputs %.2f)",
                 o.input, mdc_mesh_input_face_count(mesh), made, now_seconds() - r.prog.start, r.t_load,
                 r.t_decompose, r.t_outputs);
        progress_finish(&r.prog, summary);
    }
    mdc_decomp_free(decomp);
    mdc_mesh_free(mesh);
    return status;
}
