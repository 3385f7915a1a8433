/* split_cut_triangles: the mesh with the triangles the sweep planes cut
 * split along them (paper sec. 6, "Component Extraction"). */
#ifndef MDC_SPLIT_H
#define MDC_SPLIT_H

#include "decomp.h"

/* Builds d->split_*: label[t] is the final component of kept triangle t,
 * made[t] the component the sweep (or the connectivity pass) put it in,
 * whose closing plane is d->sw.cut_plane[6 made[t]] when made[t] is below
 * d->sw.ncut. */
mdc_status mdc__split_cut_triangles(mdc_decomp *d, const uint32_t *made, const uint32_t *label,
                                    mdc_diag *diag);

#endif /* MDC_SPLIT_H */
