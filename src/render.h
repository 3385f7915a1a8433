/* Internal interface of the software renderer: recolouring labels so that
 * neighbours differ. The label palette itself, mdc__label_color, lives with
 * the writers (io.h) so that files and pictures colour labels alike. */
#ifndef MDC_RENDER_H
#define MDC_RENDER_H

#include "internal.h"

/* Greedy colouring of the label adjacency graph: labels whose triangles
 * share an edge get different palette indices. Labels are visited in
 * increasing order, and each takes the least used index (the smallest on a
 * tie) among those of at least 12 that no coloured neighbour has. On success *out_labels (caller frees with
 * mdc__free) has triangle_count entries, the palette index for each
 * triangle's label (MDC_MESH_NONE stays MDC_MESH_NONE). Triangles with an
 * index >= vertex_count must have been rejected by the caller. Returns 0 on
 * allocation failure. */
int mdc__recolor_labels(const mdc__alloc *al, const uint32_t *triangles,
                        size_t triangle_count, const uint32_t *labels,
                        uint32_t **out_labels);

#endif /* MDC_RENDER_H */
