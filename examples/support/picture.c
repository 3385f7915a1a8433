/* Renders a mesh with labels and skeleton lines to a PNG file through the
 * library's experimental renderer, and parses the --view and --size values
 * the example programs accept.
 *
 * Based on: X. Li, T. W. Toon, T. S. Tan, Z. Huang, "Decomposing Polygon
 * Meshes for Interactive Applications", I3D 2001 (skeletal and virtual
 * edges, shown in two styles as in its figures).
 */
#include "picture.h"
#include "errmsg.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mdx_render_options_init(mdx_render_options *o)
{
    memset(o, 0, sizeof *o);
    o->width = 1024;
    o->height = 768;
    o->views = 1;
    o->azimuth = 30.0;
    o->elevation = 20.0;
    o->supersample = 3;
    o->up_axis = 1;
    o->outlines = 1;
    o->recolor = 1;
    o->line_depth = MDC_LINES_XRAY;
}

int mdx_render_mesh_png(const char *path, const mdc_mesh *mesh, const uint32_t *labels,
                        size_t label_count, const double *line_points, size_t line_point_count,
                        const uint32_t *line_segments, const uint8_t *line_kinds,
                        size_t line_segment_count, const mdx_render_options *opt, char *err,
                        size_t err_size)
{
    mdx_render_options o;
    mdc_render_params p;
    mdc_image img;
    mdc_diag diag;
    mdc_status st;
    size_t nf = mesh ? mdc_mesh_triangle_count(mesh) : 0;
    uint32_t *tri_labels = NULL;
    if (opt)
        o = *opt;
    else
        mdx_render_options_init(&o);
    if (!path || !mesh) {
        mdx_set_err(err, err_size, "no path or no mesh");
        return 1;
    }
    MDC_RENDER_PARAMS_INIT(&p);
    p.width = o.width;
    p.height = o.height;
    p.views = o.views;
    p.auto_view = !o.have_view;
    p.azimuth = o.azimuth;
    p.elevation = o.elevation;
    p.supersample = o.supersample;
    p.outlines = o.outlines;
    p.wireframe = o.wireframe;
    p.shading = o.flat ? MDC_SHADING_FLAT : MDC_SHADING_SMOOTH;
    p.projection = o.perspective ? MDC_PROJECTION_PERSPECTIVE : MDC_PROJECTION_ORTHOGRAPHIC;
    p.line_depth = o.line_depth;
    p.up_axis = o.up_axis;
    if (labels) {
        if (label_count == nf) {
            p.face_labels = labels;
        } else if (label_count == mdc_mesh_input_face_count(mesh)) {
            /* labels per input face: each kept triangle takes its face's */
            const uint32_t *map = mdc_mesh_face_map(mesh);
            tri_labels = (uint32_t *)malloc((nf ? nf : 1) * sizeof *tri_labels);
            if (!tri_labels) {
                mdx_set_err(err, err_size, "out of memory");
                return 1;
            }
            for (size_t t = 0; t < nf; ++t) tri_labels[t] = labels[map[t]];
            p.face_labels = tri_labels;
        } else {
            mdx_set_err(err, err_size, "%zu labels for a mesh of %zu triangles (%zu input faces)",
                    label_count, nf, mdc_mesh_input_face_count(mesh));
            return 1;
        }
        p.recolor_labels = o.recolor;
    }
    if (line_segment_count && line_points && line_segments) {
        p.line_points = line_points;
        p.line_point_count = line_point_count;
        p.line_segments = line_segments;
        p.line_segment_count = line_segment_count;
        p.line_kinds = line_kinds;
        /* the skeleton is the subject when it is drawn: make it bolder */
        p.line_style[0].width = 3.0;
        p.line_style[1].width = 1.5;
        p.xray_alpha = 0.6;
        if (p.face_labels) {
            /* the default red is close to the palette's first colour, which
             * the largest part often gets: over labels, draw it near black */
            static const unsigned char dark[4] = {30, 30, 30, 255};
            memcpy(p.line_style[0].rgba, dark, sizeof dark);
        }
    }
    st = mdc_render(mdc_mesh_positions(mesh), mdc_mesh_vertex_count(mesh),
                    mdc_mesh_triangles(mesh), nf, &p, &img, &diag);
    free(tri_labels);
    if (st != MDC_OK) {
        mdx_set_err(err, err_size, "render: %s", diag.message);
        return 1;
    }
    st = mdc_image_write_png(&img, path, NULL, &diag);
    mdc_image_free(&img);
    if (st != MDC_OK) {
        mdx_set_err(err, err_size, "%s: %s", path, diag.message);
        return 1;
    }
    return 0;
}

/* strtod that accepts only a whole, finite number ending at `stop`. */
static int parse_double(const char *s, const char **end, double *v)
{
    char *e;
    errno = 0;
    *v = strtod(s, &e);
    if (e == s || errno == ERANGE || !isfinite(*v)) return 1;
    *end = e;
    return 0;
}

int mdx_parse_view(const char *s, double *azimuth, double *elevation)
{
    const char *e;
    double az, el;
    if (!s || parse_double(s, &e, &az) || *e != ',') return 1;
    if (parse_double(e + 1, &e, &el) || *e != '\0') return 1;
    if (el < -90.0 || el > 90.0 || az < -1e6 || az > 1e6) return 1;
    *azimuth = az;
    *elevation = el;
    return 0;
}

static int parse_side(const char *s, const char **end, uint32_t *v)
{
    unsigned long n = 0;
    const char *p = s;
    while (*p >= '0' && *p <= '9') {
        n = n * 10 + (unsigned long)(*p - '0');
        if (n > MDC_IMAGE_MAX_SIDE) return 1;
        ++p;
    }
    if (p == s || n == 0) return 1;
    *v = (uint32_t)n;
    *end = p;
    return 0;
}

int mdx_parse_size(const char *s, uint32_t *width, uint32_t *height)
{
    const char *e;
    uint32_t w, h;
    if (!s || parse_side(s, &e, &w) || (*e != 'x' && *e != 'X')) return 1;
    if (parse_side(e + 1, &e, &h) || *e != '\0') return 1;
    *width = w;
    *height = h;
    return 0;
}
