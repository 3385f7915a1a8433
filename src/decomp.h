/* The decomposition handle shared by the pipeline stages. */
#ifndef MDC_DECOMP_H
#define MDC_DECOMP_H

#include "skeleton.h"

/* Per-branch sweep record (sweep.c). */
typedef struct mdc__sweeps {
    uint32_t *sample_off;      /* nb + 1 */
    mdc_sweep_sample *samples; /* in the mesh's coordinates */
    size_t nsamples;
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
};

/* Converts a normalized-frame point back to mesh coordinates. */
static inline void mdc__frame_unapply(const mdc__frame *fr, const double *q, double *p)
{
    p[0] = q[0] / fr->scale + fr->center[0];
    p[1] = q[1] / fr->scale + fr->center[1];
    p[2] = q[2] / fr->scale + fr->center[2];
}

#endif /* MDC_DECOMP_H */
