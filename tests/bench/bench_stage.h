/* For the programs that call the contraction stage itself (bench_contract,
 * bench_meshopt, ab_contract and the test contract_queue): the mesh's
 * positions in the normalized frame the pipeline gives the stage. */
#ifndef MDC_BENCH_STAGE_H
#define MDC_BENCH_STAGE_H

#include "mesh.h"

#include <stdlib.h>

/* A malloc'd copy of m's positions in its normalized frame (3 * nv
 * doubles); NULL when memory ran out. */
static inline double *bench_stage_positions(const mdc_mesh *m)
{
    const size_t nv = mdc_mesh_vertex_count(m);
    const double *pos = mdc_mesh_positions(m);
    double *q = (double *)malloc((nv ? nv : 1) * 3 * sizeof(double));
    mdc__frame fr;
    if (!q) return NULL;
    mdc__frame_of(pos, nv, &fr);
    for (size_t v = 0; v < nv; ++v) mdc__frame_apply(&fr, pos + 3 * v, q + 3 * v);
    return q;
}

#endif /* MDC_BENCH_STAGE_H */
