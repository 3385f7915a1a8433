/* Support code shared by the example programs (not part of the library):
 * SVG plots of sweep profiles in the manner of Figure 9 of Li et al. (I3D
 * 2001). Functions return 0 on success and write a one-line reason to
 * err[0..err_size) on failure. */
#ifndef MDX_PLOT_H
#define MDX_PLOT_H

#include <stddef.h>
#include <stdint.h>

#include <meshdecomp/meshdecomp_experimental.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One branch's profile: `count` samples along the sweep. Arrays other than
 * t and f may be NULL. Non-finite values break the line. */
typedef struct mdx_profile {
    const char *title;        /* panel title (plain text; escaped); NULL ok */
    size_t count;
    const double *t;          /* sweep parameter, increasing */
    const double *f;          /* F(t) */
    const double *f_smooth;   /* smoothed F(t), or NULL */
    const uint32_t *h;        /* H(t): number of loops, or NULL */
    const uint32_t *critical; /* 0 none, 1 geometric, 2 topological, or NULL */
} mdx_profile;

typedef struct mdx_plot_options {
    const char *title;        /* figure title, or NULL */
    const char *f_label;      /* left axis label (default "F(t)") */
    const char *t_label;      /* bottom axis label (default "t") */
    unsigned columns;         /* 0: automatic (1 to 4) */
    unsigned panel_width;     /* pixels per panel (default 380) */
    unsigned panel_height;    /* pixels per panel (default 230) */
} mdx_plot_options;

/* Fills *o with the defaults. */
void mdx_plot_options_init(mdx_plot_options *o);

/* Writes an SVG file with one panel per profile (small multiples): F(t) as
 * a line (the raw F light and F_smooth dark when both are given), H(t) as
 * a step line on a right-hand axis, critical points marked (circles for
 * geometric, triangles for topological), ticks with numbers on every axis,
 * panel titles and one legend for the figure. opt NULL: defaults. */
int mdx_plot_profiles_svg(const char *path, const mdx_profile *profiles, size_t count,
                          const mdx_plot_options *opt, char *err, size_t err_size);

/* Profiles of every swept branch of a decomposition, in peeling order,
 * titled "branch K (N samples)". On success *out (free with
 * mdx_profiles_free) holds *count profiles whose arrays copy the sweep
 * samples. A decomposition without a sweep gives *count = 0. */
int mdx_profiles_from_decomp(const mdc_decomp *decomp, mdx_profile **out, size_t *count,
                             char *err, size_t err_size);
void mdx_profiles_free(mdx_profile *profiles, size_t count);

#ifdef __cplusplus
}
#endif

#endif /* MDX_PLOT_H */
