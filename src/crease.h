/* Added stage (not in the paper): crease regions. See crease.c. */
#ifndef MDC_CREASE_H
#define MDC_CREASE_H

#include "mesh.h"

typedef struct mdc__crease_params {
    double angle;        /* radians: a concave edge whose faces' normals
                            differ by more than this is a crease edge */
    double bridge;       /* an open end of a crease curve is bridged to a
                            crease within this many times the curve's
                            length (0: no bridges) */
    double strength;     /* radians: regions of one component whose common
                            boundary folds by less than this on average
                            join again (0: none) */
    double min_area;     /* a region below this share of its part's area
                            joins a region of its own component first */
    double band;         /* a region between a crease and another
                            component lower than this many radii joins
                            that component (0: none) */
} mdc__crease_params;

/* Splits each component of tri_comp (nf entries, ids below *ncomp) into the
 * regions its crease edges enclose: faces of one component joined through
 * edges that are not crease edges. The region holding a component's lowest
 * triangle keeps the component's id; the others get new ids from *ncomp
 * on, in order of their lowest triangle, and *ncomp grows. q: normalized
 * positions. */
mdc_status mdc__crease_regions(const mdc__alloc *al, const mdc_mesh *m, const double *q,
                               const mdc__crease_params *cp, uint32_t *tri_comp, size_t *ncomp,
                               mdc_diag *diag);

/* Merges the bands a crease leaves between itself and another component's
 * border into that component (see crease.c). tri_comp: each triangle's
 * component before the crease regions; region: after them (and after the
 * small ones merged), ids below nreg, rewritten in place. */
mdc_status mdc__crease_bands(const mdc__alloc *al, const mdc_mesh *m, const double *q,
                             const uint32_t *tri_comp, uint32_t *region, size_t nreg, double band,
                             mdc_diag *diag);

#endif /* MDC_CREASE_H */
