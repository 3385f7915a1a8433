/* Support code shared by the example programs (not part of the library):
 * render a mesh, optionally coloured by labels and with skeleton lines, to
 * a PNG file, and parse the "az,el" and "WxH" option values of --render.
 * Functions return 0 on success and write a one-line reason to
 * err[0..err_size) on failure. */
#ifndef MDX_PICTURE_H
#define MDX_PICTURE_H

#include <stddef.h>
#include <stdint.h>

#include <meshdecomp/meshdecomp_experimental.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mdx_render_options {
    uint32_t width, height;   /* default 1024 x 768 */
    uint32_t views;           /* 1 (default) to 16, in a grid */
    int have_view;            /* 0 (default): automatic three-quarter view */
    double azimuth, elevation;/* degrees, when have_view */
    uint32_t supersample;     /* default 3 */
    int outlines;             /* silhouettes and label boundaries (1) */
    int wireframe;            /* mesh edges (0) */
    /* 1 (default): neighbouring labels get different palette colours
     * (greedy colouring); 0: label L gets palette colour L, as in the PLY
     * and OFF files the library writes. */
    int recolor;
    int flat;                 /* flat instead of smooth shading (0) */
    int perspective;          /* perspective instead of orthographic (0) */
    int up_axis;              /* 0 x, 1 y (default), 2 z: which way is up */
    /* MDC_LINES_XRAY (default): lines hidden by the surface are drawn
     * faintly, so that a skeleton inside the mesh shows. */
    mdc_render_line_depth line_depth;
} mdx_render_options;

/* Fills *o with the defaults. */
void mdx_render_options_init(mdx_render_options *o);

/* Renders `mesh` to a PNG file.
 *  labels: NULL, or label_count labels: one per input face
 *          (mdc_mesh_input_face_count, as mdc_decomp_face_labels gives) or
 *          one per kept triangle (mdc_mesh_triangle_count).
 *  line_*: optional segments drawn over the mesh (e.g. the skeleton:
 *          mdc_skeleton_positions, mdc_skeleton_vertex_count,
 *          mdc_skeleton_edges, mdc_skeleton_edge_kinds,
 *          mdc_skeleton_edge_count); line_kinds may be NULL.
 * opt NULL: defaults. */
int mdx_render_mesh_png(const char *path, const mdc_mesh *mesh, const uint32_t *labels,
                        size_t label_count, const double *line_points, size_t line_point_count,
                        const uint32_t *line_segments, const uint8_t *line_kinds,
                        size_t line_segment_count, const mdx_render_options *opt, char *err,
                        size_t err_size);

/* Parses "az,el" (degrees, e.g. "30,20" or "-45.5,10"); elevation must be
 * in [-90, 90]. Returns 0 on success. */
int mdx_parse_view(const char *s, double *azimuth, double *elevation);

/* Parses "WxH" (e.g. "1024x768"; 'X' works too), each side 1 to
 * MDC_IMAGE_MAX_SIDE. Returns 0 on success. */
int mdx_parse_size(const char *s, uint32_t *width, uint32_t *height);

#ifdef __cplusplus
}
#endif

#endif /* MDX_PICTURE_H */
