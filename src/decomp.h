/* The decomposition handle shared by the pipeline stages. */
#ifndef MDC_DECOMP_H
#define MDC_DECOMP_H

#include "skeleton.h"

/* Per-branch sweep record (sweep.c). */
typedef struct mdc__sweeps {
    uint32_t *sample_off;      /* nb + 1 */
    mdc_sweep_sample *samples; /* in the mesh's coordinates */
    size_t nsamples;
    /* The plane that closed each component the sweep cut out (the first
     * ncut components): point and normal, 6 doubles each, in the
     * normalized frame; the normal points away from the component. */
    double *cut_plane;
    size_t ncut;
} mdc__sweeps;

struct mdc_decomp {
    mdc__alloc alloc;
    const mdc_mesh *mesh;
    mdc_decomp_params params;
    mdc__frame frame;       /* normalized frame all stages compute in */
    double *q;              /* 3 * nv normalized vertex positions */
    double seconds[MDC_STAGE_COUNT + 1];
    int last_done;          /* last stage that ran */

    /* contraction and tree */
    mdc__skel skel;
    double *skel_pos;       /* 3 * nn, mesh coordinates */
    uint8_t *skel_kind;     /* ne */
    uint32_t *skel_atl;     /* ATL items as input faces */
    uint8_t *in_tree;       /* ne */

    /* branches */
    mdc__branches br;

    /* sweep */
    mdc__sweeps sw;

    /* components */
    size_t ncomp;
    uint32_t *tri_comp;     /* nf: component of each kept triangle */
    uint32_t *labels;       /* input_nf */
    uint32_t *comp_off;     /* ncomp + 1 */
    uint32_t *comp_faces;   /* input faces */
    mdc_component_info *comp;

    /* split_cut_triangles: the mesh with cut triangles split (split.c) */
    size_t split_nv, split_nf;
    double *split_pos;      /* 3 * split_nv, mesh coordinates */
    uint32_t *split_tri;    /* 3 * split_nf */
    uint32_t *split_label;  /* split_nf */
    uint32_t *split_face;   /* split_nf: input face */
};

#endif /* MDC_DECOMP_H */
