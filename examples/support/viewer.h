/* The page of meshdecomp --html: one self-contained HTML file that shows a
 * decomposed mesh in a browser, offline, with a WebGL viewer of this
 * project's own (examples/support/viewer.html). The mesh and its
 * components are embedded as the .glb that mdc_mesh_write writes, the
 * skeleton as the .glb of mdc_skeleton_write, both base64. docs/viewer.md
 * says what the page does. Not part of the library: a page for a person
 * is an application's business, as the SVG plots are. */
#ifndef MDX_VIEWER_H
#define MDX_VIEWER_H

#include <stddef.h>
#include <stdint.h>

#include <meshdecomp/meshdecomp_experimental.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Writes the page to `path`.
 *  mesh:    the mesh as written (a split mesh with --split-cut-triangles).
 *  labels:  one per kept triangle of `mesh`, or NULL (one grey part).
 *  decomp:  its skeleton is embedded when not NULL.
 *  title:   shown in the page (HTML-escaped here); NULL: "mesh".
 *  up_axis: 0 x, 1 y, 2 z: the input axis that is up.
 * Returns 0, or 1 with a one-line reason in err[0..err_size). On failure
 * the partial file is removed. */
int mdx_viewer_write_html(const char *path, const mdc_mesh *mesh, const uint32_t *labels,
                          const mdc_decomp *decomp, const char *title, int up_axis, char *err,
                          size_t err_size);

#ifdef __cplusplus
}
#endif

#endif /* MDX_VIEWER_H */
