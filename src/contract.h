/* Stage 1 (paper sec. 4): length-ordered edge contraction with associated
 * triangle lists, skeletal edges and virtual edges. */
#ifndef MDC_CONTRACT_H
#define MDC_CONTRACT_H

#include "mesh.h"

/* The raw skeleton that contraction leaves. Positions are in the frame the
 * caller gave the vertex positions in. */
typedef struct mdc__skel {
    size_t nn;          /* skeleton vertices (frozen contraction vertices) */
    double *npos;       /* 3 * nn */
    uint32_t *npart;    /* nn: mesh part */
    size_t ne;          /* edges: skeletal [0, nskel), then virtual */
    size_t nskel;
    uint32_t *ev;       /* 2 * ne skeleton vertex indices */
    uint32_t *atl_off;  /* ne + 1; virtual edges have empty lists */
    uint32_t *atl;      /* kept triangle indices, increasing per edge */
    uint32_t *tri_edge; /* nf: the edge whose ATL holds each triangle
                           (triangles with a repeated vertex, possible only
                           when the mesh was not cleaned, join a neighbour's:
                           see adopt_degenerate) */
    double *atl_area;   /* ne: surface area of each ATL */
    uint64_t contractions;
    size_t peak_bytes;  /* working memory the stage held at its peak */
    size_t arena_grows; /* times the corner arena had to grow (tests) */
    size_t arena_compactions; /* times it was compacted (tests) */
} mdc__skel;

typedef struct mdc__progress {
    mdc_progress_fn fn;
    void *user;
} mdc__progress;

/* Calls the progress callback; returns nonzero when it asks to cancel. */
static inline int mdc__report(const mdc__progress *p, mdc_stage stage, double fraction)
{
    return p && p->fn ? p->fn(p->user, stage, fraction) != 0 : 0;
}

/* Contracts the mesh whose vertex positions are q (3 * mesh->nv doubles,
 * usually the normalized frame) until no triangle is left. */
mdc_status mdc__contract(const mdc__alloc *al, const mdc_mesh *mesh, const double *q,
                         const mdc__progress *progress, mdc__skel *out, mdc_diag *diag);

void mdc__skel_free(const mdc__alloc *al, mdc__skel *s);

#endif /* MDC_CONTRACT_H */
