/* Stages 2 and 3 (paper sec. 5): the skeletal tree, and branches with their
 * peeling order. */
#ifndef MDC_SKELETON_H
#define MDC_SKELETON_H

#include "contract.h"

/* Marks in in_tree (skel->ne flags) the edges of the minimum spanning forest
 * of skeletal + virtual edges, cost 1/|ATL|, virtual edges last. */
mdc_status mdc__skeletal_tree(const mdc__alloc *al, const mdc__skel *skel, uint8_t *in_tree,
                              mdc_diag *diag);

typedef struct mdc__branches {
    size_t nb;
    uint32_t *leaf, *end, *part, *round; /* nb each */
    uint32_t *twin;                      /* nb: for the second sweep of a
                                            leaf-to-leaf chain, the branch it
                                            reverses; NONE otherwise */
    double *weight, *length;             /* nb each */
    uint32_t *edge_off, *edges;          /* CSR: skeleton edges from the leaf */
    uint32_t *vert_off, *verts;          /* CSR: skeleton vertices from the leaf */
} mdc__branches;

/* Peels the skeletal forest into branches, lightest first (see branches.c). */
mdc_status mdc__branches_build(const mdc__alloc *al, const mdc__skel *skel, const uint8_t *in_tree,
                               mdc__branches *out, mdc_diag *diag);
void mdc__branches_free(const mdc__alloc *al, mdc__branches *b);

#endif /* MDC_SKELETON_H */
