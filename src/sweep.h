/* Stages 4 and 5 (paper sec. 6): plane sweep along the branches, critical
 * points, and components. */
#ifndef MDC_SWEEP_H
#define MDC_SWEEP_H

#include "decomp.h"

/* Sweeps every branch in peeling order, extracting components between
 * consecutive critical points; fills d->sw, d->tri_comp and the list of
 * components made so far. */
mdc_status mdc__sweep_all(mdc_decomp *d, const mdc__progress *prog, mdc_diag *diag);

/* Turns what the sweep left unassigned into components by connectivity,
 * merges components below the size threshold, numbers components by their
 * lowest input face and builds the per-input-face results. */
mdc_status mdc__components_finish(mdc_decomp *d, const mdc__progress *prog, mdc_diag *diag);

/* The critical-point analysis of one profile, on its own so that tests can
 * feed it synthetic profiles. t, f, f2 and h have n samples (t
 * increasing): f is the chosen measure of the cross-section, f2 the other
 * one (area when f is the perimeter and the reverse; may be NULL); gap is
 * the fraction of the cross-section's outline that crosses already
 * assigned surface (may be NULL). Writes the smoothed f to f_smooth (n
 * entries) and the cut sample indices, increasing, to cuts (at most n);
 * kinds[i] receives 1 (geometry) or 2 (topology) for each cut. Returns the
 * number of cuts. The analysis stops at the first cut where the profile
 * enters a larger part, and *entered tells whether it did. forks holds
 * nforks pairs (sample at which the plane passed a junction where an
 * earlier branch cut off a limb, the junction's skeleton vertex), and
 * fork_size the measure of each limb's cross-section: a limb of a size
 * comparable to the section met at the junction makes a topology cut
 * there (a fork). scratch holds 12 n doubles. */
typedef struct mdc__crit_params {
    mdc_sweep_measure measure;
    mdc_smoothing smoothing;
    uint32_t smoothing_width;
    double jump;      /* relative change of F that is a real change */
    double noise;     /* relative noise floor of F */
    uint32_t min_cut; /* transitions that would cut before this sample are
                         passed over (0: none) */
    int past_necks;   /* nonzero: a neck does not end the analysis (the last
                         sweep of a part, which no later branch continues) */
} mdc__crit_params;

size_t mdc__critical_points(const mdc__crit_params *cp, const double *t, const double *f,
                            const double *f2, const uint32_t *h, const double *gap, size_t n,
                            const uint32_t *forks, const double *fork_size, size_t nforks,
                            double *f_smooth, uint32_t *cuts, uint32_t *kinds, int *entered,
                            double *scratch);

#endif /* MDC_SWEEP_H */
