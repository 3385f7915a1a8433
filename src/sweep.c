/* Space sweeping: a plane travels along each branch from its leaf, the
 * cross-section it cuts from the still unassigned surface is tracked
 * through adjacency, its outline gives F(t) (perimeter or area) and H(t)
 * (number of loops), the plane turns towards the natural axis of the
 * volume, and the part between consecutive critical points of the profile
 * becomes a component.
 *
 * Based on: Li et al., I3D 2001, sec. 3 (critical points, components) and
 * sec. 6 (sweep plane movement, cross-section, orientation n_s, F and T);
 * docs/algorithm.md sec. 4 for the open points; docs/algorithm.md
 * for what was chosen and the measurements behind it.
 *
 * The profile is analysed once the branch's sweep ends, with windows on
 * both sides of each sample, rather than from past samples only: the sweep
 * has to go some way past a critical point to see it anyway, and centred
 * windows place the cut where the change happens instead of a few samples
 * late. */
#include "sweep.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NONE UINT32_MAX
#define MAX_STEPS_PER_LENGTH 1536.0
#define FRONT_WORK 32.0
#ifndef VERTEX_MARGIN
#define VERTEX_MARGIN 1e-3
#endif
#ifndef SKIP_SHARE
#define SKIP_SHARE 0.5
#endif
#define PI 3.14159265358979323846
/* A limb cut off at a junction forked the tube there when its cross-
 * section was at least this share of the section the sweep through the
 * junction meets: the arms of a Y are ~1, a leg on a body ~0.2-0.4. */
#define FORK_RATIO 0.6
/* The first piece a branch cuts off may be at most this many times the
 * area of the branch's own ATLs. */
#define PIECE_SHARE 4.0

/* ---- small helpers ------------------------------------------------------- */

typedef struct vec32 {
    uint32_t *v;
    size_t n, cap;
} vec32;

static int vec_push(const mdc__alloc *al, vec32 *a, uint32_t x)
{
    if (a->n == a->cap) {
        size_t nc = a->cap < 64 ? 64 : a->cap + a->cap / 2;
        uint32_t *p = (uint32_t *)mdc__realloc_array(al, a->v, nc, sizeof(uint32_t));
        if (!p) return 0;
        a->v = p;
        a->cap = nc;
    }
    a->v[a->n++] = x;
    return 1;
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const double *a, const double *b, double *o)
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static double norm3(const double *a) { return sqrt(dot3(a, a)); }

static int normalize3(double *a)
{
    double l = norm3(a);
    if (!(l > 0.0) || !isfinite(l)) return 0;
    a[0] /= l;
    a[1] /= l;
    a[2] /= l;
    return 1;
}

static void tri_normal(const double *q, const uint32_t *tv, double *n)
{
    const double *a = q + 3 * (size_t)tv[0], *b = q + 3 * (size_t)tv[1], *c = q + 3 * (size_t)tv[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    cross3(u, w, n);
    if (!normalize3(n)) n[0] = n[1] = n[2] = 0.0;
}

static double tri_area(const double *q, const uint32_t *tv)
{
    double n[3];
    const double *a = q + 3 * (size_t)tv[0], *b = q + 3 * (size_t)tv[1], *c = q + 3 * (size_t)tv[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    cross3(u, w, n);
    return 0.5 * norm3(n);
}

/* ---- the critical-point analysis ---------------------------------------- */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

static void smooth(const mdc__crit_params *cp, const double *f, size_t n, double *out, double *win)
{
    const size_t w = cp->smoothing_width, hw = w / 2;
    if (cp->smoothing == MDC_SMOOTH_NONE || w <= 1) {
        memcpy(out, f, n * sizeof(double));
        return;
    }
    for (size_t i = 0; i < n; ++i) {
        size_t lo = i >= hw ? i - hw : 0, hi = i + hw < n ? i + hw : n - 1, m = hi - lo + 1;
        if (cp->smoothing == MDC_SMOOTH_MEDIAN) {
            memcpy(win, f + lo, m * sizeof(double));
            qsort(win, m, sizeof(double), cmp_double);
            out[i] = m % 2 ? win[m / 2] : 0.5 * (win[m / 2 - 1] + win[m / 2]);
        } else {
            /* Gaussian with sigma = w / 4, truncated to the window */
            double sum = 0.0, ws = 0.0, sg = (double)w / 4.0;
            for (size_t j = lo; j <= hi; ++j) {
                double x = ((double)j - (double)i) / sg, g = exp(-0.5 * x * x);
                sum += g * f[j];
                ws += g;
            }
            out[i] = sum / ws;
        }
    }
}

/* Linear interpolation of y at x over increasing xs. */
static double interp(const double *xs, const double *ys, size_t n, double x)
{
    size_t lo = 0, hi = n - 1;
    if (x <= xs[0]) return ys[0];
    if (x >= xs[n - 1]) return ys[n - 1];
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (xs[mid] <= x) lo = mid;
        else hi = mid;
    }
    if (xs[hi] == xs[lo]) return ys[lo];
    return ys[lo] + (ys[hi] - ys[lo]) * (x - xs[lo]) / (xs[hi] - xs[lo]);
}

typedef struct trans {
    uint32_t cut;
    int sign;
} trans;

/* The significant steep transitions of one profile g (the log of a length:
 * log P, or log sqrt(A)) whose local radius is rho. Writes them to out in
 * order of their cut; returns how many. */
static size_t transitions(const double *t, const double *g, const double *rho, const double *gap,
                          size_t n, double ljump, double *slope, trans *out)
{
    const double steep = 0.5; /* relative change of radius per radius travelled */
    /* where a transition starts: the size within 15% of the thin side's
     * level (well above the noise of a flat profile, well below any jump) */
    const double knee = log(1.15);
    size_t cap_end = 0, end_cap = n, nt = 0;

    /* slope of the log size per local radius, over a window of one radius */
    for (size_t i = 0; i < n; ++i) {
        double hw = 0.5 * rho[i];
        double a = interp(t, g, n, t[i] - hw), b = interp(t, g, n, t[i] + hw);
        double span = (t[i] + hw < t[n - 1] ? t[i] + hw : t[n - 1]) - (t[i] - hw > t[0] ? t[i] - hw : t[0]);
        slope[i] = span > 0 ? (b - a) / span * rho[i] : 0.0;
    }
    /* The cap: near the start the section grows from a point to the first
     * cross-section of the part, and nothing there is a critical point. The
     * profile means something once the plane has travelled one local
     * radius, which for a round end is where it reaches full width. The
     * far end closes the same way. */
    while (cap_end < n && t[cap_end] - t[0] < rho[cap_end]) ++cap_end;
    while (end_cap > cap_end && t[n - 1] - t[end_cap - 1] < rho[end_cap - 1]) --end_cap;

    for (size_t i = cap_end; i < n;) {
        size_t j, a, b, steepest, cut;
        int sign;
        double base, far, mag, lim;
        if (fabs(slope[i]) < steep) {
            ++i;
            continue;
        }
        /* the steep core of a transition; its steepest point comes from a
         * window a tenth as wide, which finds where a sharp step is (the
         * wide window sees a step from a radius away on both sides) */
        sign = slope[i] > 0 ? 1 : -1;
        j = i;
        while (j + 1 < n && slope[j + 1] * sign >= steep) ++j;
        steepest = i;
        {
            double best = -DBL_MAX;
            for (size_t k = i; k <= j; ++k) {
                double hw = 0.05 * rho[k];
                double d = (interp(t, g, n, t[k] + hw) - interp(t, g, n, t[k] - hw)) * sign;
                if (d > best) {
                    best = d;
                    steepest = k;
                }
            }
        }
        /* the level on the thin side (before a rise, after a fall) and the
         * level one local radius into the thick side; the cut goes at the
         * knee, walking from the steepest point to where the size is back
         * near the thin side's level */
        if (sign > 0) {
            int growing = 1;
            /* a rise that has gone on since the start is a tapering end (a
             * cone, a wing tip) still growing out of its tip, not a cut */
            for (size_t k = cap_end; k < i && growing; ++k)
                if (slope[k] < 0.25 * steep) growing = 0;
            if (growing) {
                i = j + 1;
                continue;
            }
            a = i;
            while (a > cap_end && t[a] > t[i] - rho[i]) --a;
            base = g[a];
            for (size_t k = a; k <= i; ++k)
                if (g[k] < base) base = g[k];
            b = j;
            far = g[j];
            while (b + 1 < n && t[b + 1] <= t[j] + rho[j]) {
                ++b;
                if (g[b] > far) far = g[b];
            }
            mag = far - base;
            lim = base + (0.25 * mag < knee ? 0.25 * mag : knee);
            cut = steepest;
            while (cut > a && g[cut] > lim) --cut;
        } else {
            b = j;
            while (b + 1 < n && t[b + 1] < t[j] + rho[j]) ++b;
            base = g[b];
            for (size_t k = j; k <= b; ++k)
                if (g[k] < base) base = g[k];
            a = i;
            far = g[i];
            while (a > cap_end && t[a - 1] >= t[i] - rho[i]) {
                --a;
                if (g[a] > far) far = g[a];
            }
            mag = far - base;
            lim = base + (0.25 * mag < knee ? 0.25 * mag : knee);
            cut = steepest;
            while (cut < b && g[cut] > lim) ++cut;
        }
        /* A fall near the end is the far end's cap closing, and a fall
         * where the outline opens is the sweep running into surface that
         * is already assigned: neither is a narrowing of the shape. */
        if (sign < 0 && gap) {
            /* only the fall itself counts: the outline opening past the
             * narrowest point (limbs cut off beyond a neck) does not make
             * the neck less real */
            double gmax = 0.0;
            for (size_t k = a; k <= cut; ++k)
                if (gap[k] > gmax) gmax = gap[k];
            if (gmax >= 0.15) {
                i = j + 1;
                continue;
            }
        }
        /* a fall whose thin side ends the profile within a radius and a
         * half is the sweep reaching what was cut before it (the same neck
         * from its other side), not a part of its own */
        if (sign < 0 && t[n - 1] - t[cut] < 1.5 * rho[cut]) {
            i = j + 1;
            continue;
        }
        if (mag >= ljump && cut >= cap_end && (sign > 0 || cut < end_cap) &&
            (nt == 0 || cut > out[nt - 1].cut)) {
            out[nt].cut = (uint32_t)cut;
            out[nt].sign = sign;
            ++nt;
        }
        i = j + 1;
    }
    return nt;
}

/* Prepares the log size and local radius of a smoothed measure. */
static void log_profile(const double *fs, const uint32_t *h, size_t n, int is_area, double noise,
                        double *g, double *rho)
{
    double fmax = 0.0, floor_f;
    for (size_t i = 0; i < n; ++i)
        if (fs[i] > fmax) fmax = fs[i];
    /* values below the noise floor carry no shape: clamp before the log */
    floor_f = (fmax > 0 ? fmax : 1.0) * (noise > 1e-6 ? noise : 1e-6);
    for (size_t i = 0; i < n; ++i) {
        double f = fs[i] > floor_f ? fs[i] : floor_f, k = h[i] > 1 ? (double)h[i] : 1.0;
        if (is_area) {
            g[i] = 0.5 * log(f);
            rho[i] = sqrt(f / (PI * k));
        } else {
            g[i] = log(f);
            rho[i] = f / (2.0 * PI * k);
        }
    }
}

size_t mdc__critical_points(const mdc__crit_params *cp, const double *t, const double *f,
                            const double *f2, const uint32_t *h, const double *gap, size_t n,
                            const uint32_t *forks, const double *fork_size, size_t nforks,
                            double *fs, uint32_t *cuts, uint32_t *kinds, int *entered,
                            double *scratch)
{
    /* scratch: 8 n doubles and 2 n transitions (4 doubles' worth) */
    double *g1 = scratch, *r1 = scratch + n, *g2 = scratch + 2 * n, *r2 = scratch + 3 * n;
    double *fs2 = scratch + 4 * n, *slope = scratch + 5 * n, *win = scratch + 6 * n;
    trans *tr = (trans *)(scratch + 8 * n);
    const double ljump = log(1.0 + cp->jump);
    const int area1 = cp->measure == MDC_MEASURE_AREA;
    size_t n1, n2, ncut = 0;
    int last_sign = 0;

    *entered = 0;
    if (n < 3) {
        if (n) memcpy(fs, f, n * sizeof(double));
        return 0;
    }
    smooth(cp, f, n, fs, win);
    log_profile(fs, h, n, area1, cp->noise, g1, r1);
    n1 = transitions(t, g1, r1, gap, n, ljump, slope, tr);
    n2 = 0;
    if (f2) {
        /* The other measure sees what this one misses: along a wing the
         * perimeter hardly changes at the root while the area jumps, and a
         * flat part can change its area without its perimeter. */
        smooth(cp, f2, n, fs2, win);
        log_profile(fs2, h, n, !area1, cp->noise, g2, r2);
        n2 = transitions(t, g2, r2, gap, n, ljump, slope, tr + n1);
    }
    if (forks) {
        /* Topology (T(t) = 0) where the sweep passes a junction at which
         * an earlier branch cut off a limb whose cross-section was at least
         * FORK_RATIO of the section here: the tube forked there (a Y), as
         * opposed to a thin limb leaving a body (a leg), where the section
         * stays one. */
        size_t nt0 = n1 + n2;
        for (size_t k = 0; k < nforks; ++k) {
            uint32_t at = forks[2 * k];
            double limb = fork_size[k], before, after;
            if (at == 0 || at >= n) continue;
            /* the sections met before the junction and one radius past it:
             * a fork has three tubes of comparable size (a Y); a thin one
             * leaving a thick tube (a bridge off a ring) is not one */
            before = fs[at - 1];
            after = interp(t, fs, n, t[at] + r1[at - 1]);
            if (area1) {
                limb = sqrt(limb);
                before = sqrt(before);
                after = sqrt(after > 0 ? after : 0);
            }
            if (!(limb >= FORK_RATIO * before) || !(after >= FORK_RATIO * before) ||
                !(after >= FORK_RATIO * limb))
                continue;
            {
                /* The plane passes the junction's skeleton vertex somewhere
                 * inside the fork. The fork starts where the section swells
                 * out of the tube's level on the way to its widest (the
                 * crotch): walk back from the widest point of the last
                 * three radii to a quarter of the swell. */
                double r = r1[at - 1], base = DBL_MAX, peak = -DBL_MAX, lim;
                size_t kk = at - 1, pk = at - 1;
                for (size_t q = at; q-- > 0 && t[at - 1] - t[q] <= 3.0 * r;)
                    if (fs[q] > peak) {
                        peak = fs[q];
                        pk = q;
                    }
                for (size_t q = pk + 1; q-- > 0 && t[pk] - t[q] <= 3.0 * r;)
                    if (t[pk] - t[q] >= r && fs[q] < base) base = fs[q];
                if (base < DBL_MAX && peak > base) {
                    lim = base + 0.25 * (peak - base);
                    kk = pk;
                    while (kk > 0 && t[pk] - t[kk] < 3.0 * r && fs[kk] > lim) --kk;
                }
                tr[nt0].cut = (uint32_t)kk;
            }
            tr[nt0].sign = 2;
            ++nt0;
        }
        /* insert them into the second list, which must stay sorted */
        for (size_t q = n1 + n2; q < nt0; ++q) {
            trans x = tr[q];
            size_t k = q;
            while (k > n1 && tr[k - 1].cut > x.cut) {
                tr[k] = tr[k - 1];
                --k;
            }
            tr[k] = x;
        }
        n2 = nt0 - n1;
    }
    {
        /* merge the two lists by cut; of two cuts within one radius keep
         * the earlier */
        size_t i = 0, j = n1, end2 = n1 + n2;
        trans *all = tr + end2; /* room: n */
        size_t na = 0;
        while (i < n1 || j < end2) {
            trans x;
            if (j >= end2 || (i < n1 && tr[i].cut <= tr[j].cut)) x = tr[i++];
            else x = tr[j++];
            if (x.cut < cp->min_cut) continue;
            if (na > 0 && t[x.cut] - t[all[na - 1].cut] < r1[all[na - 1].cut] && x.sign == all[na - 1].sign)
                continue;
            all[na++] = x;
        }
        for (size_t k = 0; k < na; ++k) {
            const trans x = all[k];
            if (x.sign == 1 && ncut > 0 && last_sign < 0 &&
                t[x.cut] - t[cuts[ncut - 1]] < 2.0 * r1[cuts[ncut - 1]]) {
                /* a fall and a rise within two radii: one neck, cut at its
                 * narrowest */
                size_t lo = cuts[ncut - 1], best = lo;
                for (size_t q = lo; q <= x.cut; ++q)
                    if (fs[q] < fs[best]) best = q;
                cuts[ncut - 1] = (uint32_t)best;
                *entered = 1;
                if (!cp->past_necks) return ncut;
                last_sign = 0;
                continue;
            }
            if (ncut == 0 || x.cut > cuts[ncut - 1]) {
                cuts[ncut] = x.cut;
                kinds[ncut] = x.sign == 2 ? 2 : 1;
                ++ncut;
                last_sign = x.sign;
            }
            /* entering a larger part: what follows is for the branches
             * that continue through it */
            if (x.sign > 0) {
                *entered = 1;
                return ncut;
            }
        }
    }
    return ncut;
}

/* ---- the sweep ----------------------------------------------------------- */

#define VISIT_TAKEN UINT32_MAX

/* One piece of a cross-section loop: the plane's crossing of a triangle,
 * from where the walk entered it to where it left. */
typedef struct seg {
    uint32_t tri;
    double a[3], b[3];
} seg;

/* What the sweep keeps per triangle, in one 64-byte record on a cache line
 * of its own: the front, the loops and the flood look at several of these
 * fields for every triangle they meet, and at the triangle's vertices,
 * edges and neighbours, which are copied here from the mesh so that one
 * triangle is one cache miss where the mesh's arrays made it five or six. */
typedef struct trec {
    uint32_t v[3];     /* vertices, as m->tri */
    uint32_t e[3];     /* edge k joins v[k] and v[k+1], as m->face_edge */
    uint32_t nb[3];    /* the other triangle of edge k, NB_NONE when there is
                          none, NB_MANY when edge_face must be read */
    uint32_t stamp;    /* the sweep that reached it */
    uint32_t secstamp; /* step at which a loop walk used it */
    double area;
    uint8_t nbelow;    /* vertices below the plane when last looked at */
    uint8_t valid;     /* three distinct vertices */
    uint8_t assigned;  /* d->tri_comp[t] != NONE, kept in step with it */
} trec;

#define NB_NONE UINT32_MAX
#define NB_MANY (UINT32_MAX - 1) /* max_faces keeps triangle ids below it */

typedef struct sstate {
    mdc_decomp *d;
    const mdc_mesh *m;
    const double *q;
    const mdc__alloc *al;
    uint32_t cur;         /* stamp of the current sweep */
    uint32_t step;        /* stamp of the current step, for edge records */
    trec *tr;             /* nf, on cache lines (mdc__malloc_lines) */
    void *tr_mem;         /* what was allocated for tr */
    double pe[3];         /* the plane's point when it last turned */
    double shift;         /* how far it moved along its normal since */
    double *tnorm;        /* 3 nf: unit triangle normals */
    double *part_area;    /* per mesh part, normalized frame */
    /* edges shared by many triangles (only without cleanup): an edge's
     * triangles are reached once per step, and loop walks resume their
     * scan of an edge's triangles where they left it. (An edge of two
     * triangles needs no stamp: a second look within one step comes from
     * the other triangle, which is in the sweep then, and finds the first
     * in the sweep too.) */
    uint32_t *reach_stamp; /* ne, only when some edge is NB_MANY */
    uint32_t rstep;
    uint32_t *ecur, *ecur_step; /* ne each, only when some edge has 3+ triangles */
    seg *segs;            /* one loop in walking order */
    size_t nseg, cseg;
    vec32 front, nfront, stack;
    /* what the current sweep reached, in order, with what extract() needs
     * of each triangle so that it reads this array and not the records */
    struct visit {
        uint32_t tri;
        uint32_t front_at; /* sample at which it was reached; VISIT_TAKEN
                              once assigned */
        double area;
    } *vis;
    size_t nvis, cvis;
    double visited_area;  /* surface the current sweep has reached */
    double flood_cap;     /* the flood of wholly-below triangles stops here */
    double near_c[3];     /* centre of the last cross-section */
    double near_r2;       /* squared reach of the flood around it */
    double median_edge;
    /* samples of the current branch */
    double *st, *sf, *sf2, *sg, *sp, *sn, *sfs;
    uint32_t *sh;
    size_t ns, cs;
    /* junctions: the cross-section of the limb cut off there (0: none),
     * and where the current sweep passed the junctions on its path */
    double *limb;         /* nn */
    uint32_t *fork_at;    /* 2 per checkpoint: sample, skeleton vertex */
    double *fork_size;
    size_t nfork, cfork;
    /* components */
    uint32_t *comp_branch;
    double *comp_t0, *comp_t1;
    double *comp_plane;   /* 6 per component: the closing plane's point, normal */
    size_t ncomp, ccomp;
    /* all samples, for the handle */
    mdc__buf all;
} sstate;

static int grow(const mdc__alloc *al, void **p, size_t *cap, size_t need, size_t size)
{
    size_t nc;
    void *q;
    if (need <= *cap) return 1;
    nc = *cap < 64 ? 64 : *cap + *cap / 2;
    if (nc < need) nc = need;
    q = mdc__realloc_array(al, *p, nc, size);
    if (!q) return 0;
    *p = q;
    *cap = nc;
    return 1;
}

/* Triangle g joins the current sweep at `sample`. */
static int visit(sstate *s, uint32_t g, uint32_t sample)
{
    trec *r = &s->tr[g];
    if (!grow(s->al, (void **)&s->vis, &s->cvis, s->nvis + 1, sizeof *s->vis)) return 0;
    r->stamp = s->cur;
    s->vis[s->nvis].tri = g;
    s->vis[s->nvis].front_at = sample;
    s->vis[s->nvis].area = r->area;
    s->nvis++;
    s->visited_area += r->area;
    return 1;
}

static int push_sample(sstate *s, double t, double f, double f2, uint32_t h, double gap,
                       const double *pt, const double *nn)
{
    if (s->ns == s->cs) {
        size_t c = s->cs, need = s->ns + 1;
        size_t cc;
        cc = c;
        if (!grow(s->al, (void **)&s->st, &cc, need, sizeof(double))) return 0;
        cc = c;
        if (!grow(s->al, (void **)&s->sf, &cc, need, sizeof(double))) return 0;
        cc = c;
        if (!grow(s->al, (void **)&s->sf2, &cc, need, sizeof(double))) return 0;
        cc = c;
        if (!grow(s->al, (void **)&s->sg, &cc, need, sizeof(double))) return 0;
        cc = c;
        if (!grow(s->al, (void **)&s->sfs, &cc, need, sizeof(double))) return 0;
        cc = c;
        if (!grow(s->al, (void **)&s->sh, &cc, need, sizeof(uint32_t))) return 0;
        cc = c;
        if (!grow(s->al, (void **)&s->sp, &cc, need, 3 * sizeof(double))) return 0;
        cc = c;
        if (!grow(s->al, (void **)&s->sn, &cc, need, 3 * sizeof(double))) return 0;
        s->cs = cc;
    }
    s->st[s->ns] = t;
    s->sf[s->ns] = f;
    s->sf2[s->ns] = f2;
    s->sh[s->ns] = h;
    s->sg[s->ns] = gap;
    memcpy(s->sp + 3 * s->ns, pt, 3 * sizeof(double));
    memcpy(s->sn + 3 * s->ns, nn, 3 * sizeof(double));
    s->ns++;
    return 1;
}

/* Signed distances of a triangle's vertices to the plane (normal n);
 * returns how many are strictly below it. The distance is taken from the
 * plane as it was when it last turned, less the distance it moved along
 * its normal since, so that it does not depend on how the plane's point
 * was rounded at each step. It is computed afresh at every look: a cache
 * of it per vertex (tried) cost a dependent load and a store on every
 * look, for the few multiplications it saved. */
static int classify(sstate *s, uint32_t t, const double *n, double *dv)
{
    const trec *r = &s->tr[t];
    int below = 0;
    for (int k = 0; k < 3; ++k) {
        uint32_t v = r->v[k];
        const double *x = s->q + 3 * (size_t)v;
        double dd[3] = {x[0] - s->pe[0], x[1] - s->pe[1], x[2] - s->pe[2]};
        dv[k] = dot3(dd, n) - s->shift;
        below += dv[k] < 0.0;
    }
    return below;
}

/* The plane turned, or was put through point p. */
static void plane_changed(sstate *s, const double *p)
{
    memcpy(s->pe, p, sizeof s->pe);
    s->shift = 0.0;
}

/* A triangle that joins the sweep has its neighbours looked at when one
 * of its vertices goes below the plane, a few steps on: fetch their
 * records now, while there is other work to do. */
static void fetch_neighbours(const sstate *s, uint32_t g)
{
    const trec *r = &s->tr[g];
    for (int k = 0; k < 3; ++k)
        if (r->nb[k] < NB_MANY) MDC__PREFETCH(&s->tr[r->nb[k]]);
}

/* Reaches the neighbours of triangle t across its edges: those with a
 * vertex below the plane join the front, or the swept region when wholly
 * below (and then their neighbours are looked at too). */
static int reach_neighbours(sstate *s, uint32_t t0, const double *n, uint32_t sample)
{
    const mdc_mesh *m = s->m;
    s->stack.n = 0;
    if (!vec_push(s->al, &s->stack, t0)) return 0;
    while (s->stack.n > 0) {
        uint32_t t = s->stack.v[--s->stack.n];
        for (int k = 0; k < 3; ++k) {
            uint32_t one = s->tr[t].nb[k], i, end;
            if (one == NB_NONE) continue;
            if (one != NB_MANY) {
                /* the edge's one other triangle */
                i = 0;
                end = 1;
            } else {
                uint32_t e = s->tr[t].e[k];
                /* what lies across an edge depends only on the plane,
                 * which holds still during a step: look once */
                if (s->reach_stamp[e] == s->rstep) continue;
                s->reach_stamp[e] = s->rstep;
                i = m->edge_face_off[e];
                end = m->edge_face_off[e + 1];
            }
            for (; i < end; ++i) {
                uint32_t g = one != NB_MANY ? one : m->edge_face[i];
                double dv[3];
                int below;
                if (g == t || s->tr[g].stamp == s->cur || s->tr[g].assigned || !s->tr[g].valid) continue;
                below = classify(s, g, n, dv);
                if (below == 0) continue;
                if (below == 3) {
                    /* A plane that left a thin branch for a thick body
                     * would flood the body's whole half-space in one step;
                     * the sweep ends within a few steps of that anyway
                     * (see the stop rule), so the flood stops at its cap. */
                    if (s->visited_area > s->flood_cap) continue;
                    /* Only what the moving section has passed is swept:
                     * behind a plane that turned along a curved part (a
                     * ring, a bend) lies surface it never crossed, which a
                     * flood of the whole half-space would take. */
                    const uint32_t *tv = m->tri + 3 * (size_t)g;
                    double best = DBL_MAX;
                    for (int c = 0; c < 3; ++c) {
                        const double *x = s->q + 3 * (size_t)tv[c];
                        double dd[3] = {x[0] - s->near_c[0], x[1] - s->near_c[1], x[2] - s->near_c[2]};
                        double d2 = dot3(dd, dd);
                        if (d2 < best) best = d2;
                    }
                    if (best > s->near_r2) continue;
                }
                if (!visit(s, g, sample)) return 0;
                s->tr[g].nbelow = (uint8_t)below;
                fetch_neighbours(s, g);
                /* wholly below: swept, and its neighbours looked at too;
                 * else it joins the front */
                if (!vec_push(s->al, below == 3 ? &s->stack : &s->nfront, g)) return 0;
            }
        }
    }
    return 1;
}

typedef struct section {
    double f;           /* the chosen measure: perimeter or area */
    double f2;          /* the other one */
    uint32_t h;         /* significant loops */
    double gap;         /* fraction of the outline missing (open loops) */
    double centroid[3];
    double ns[3];       /* orientation estimate, aligned with n; zero if none */
} section;

/* Where the plane crosses triangle t: 0 when it does not straddle it;
 * otherwise the two crossed edges (0, 1 or 2 within t) and their crossing
 * points. */
static int tri_cut(sstate *s, uint32_t t, const double *n, int e[2], double pt[2][3])
{
    const trec *r = &s->tr[t];
    double dv[3];
    int below = classify(s, t, n, dv), nce = 0;
    if (below == 0 || below == 3) return 0;
    for (int k = 0; k < 3 && nce < 2; ++k) {
        int k2 = (k + 1) % 3;
        if ((dv[k] < 0.0) != (dv[k2] < 0.0)) {
            const double *x = s->q + 3 * (size_t)r->v[k];
            const double *y = s->q + 3 * (size_t)r->v[k2];
            double w = dv[k] / (dv[k] - dv[k2]);
            for (int c = 0; c < 3; ++c) pt[nce][c] = x[c] + (y[c] - x[c]) * w;
            e[nce++] = k;
        }
    }
    return nce == 2;
}

/* The unassigned triangle on the other side of t's edge k that no loop
 * has used in this step, or NONE. */
static uint32_t across(sstate *s, uint32_t t, int k)
{
    const mdc_mesh *m = s->m;
    uint32_t one = s->tr[t].nb[k], e, i, end;
    if (one == NB_NONE) return NONE;
    if (one != NB_MANY) {
        const trec *r = &s->tr[one];
        return !r->assigned && r->valid && r->secstamp != s->step ? one : NONE;
    }
    e = s->tr[t].e[k];
    i = m->edge_face_off[e];
    end = m->edge_face_off[e + 1];
    /* Of a shared edge's triangles, those passed over so far in this step
     * stay passed over (used by a loop, assigned, or the one walked from,
     * which a loop has used): resume after them. */
    const int many = s->ecur && end - i > 2;
    if (many && s->ecur_step[e] == s->step) i = s->ecur[e];
    for (; i < end; ++i) {
        uint32_t g = m->edge_face[i];
        const trec *r = &s->tr[g];
        if (g != t && !r->assigned && r->valid && r->secstamp != s->step) break;
    }
    if (many) {
        s->ecur_step[e] = s->step;
        s->ecur[e] = i;
    }
    return i < end ? m->edge_face[i] : NONE;
}

static int edge_of(const sstate *s, uint32_t t, uint32_t e)
{
    const uint32_t *fe = s->tr[t].e;
    return fe[0] == e || fe[1] == e || fe[2] == e;
}

/* The positions of a front triangle's vertices, asked for a few
 * triangles before the pass over the front gets to it. */
#define FRONT_AHEAD 8
static void fetch_vertices(const sstate *s, uint32_t t)
{
    const trec *r = &s->tr[t];
    for (int k = 0; k < 3; ++k) MDC__PREFETCH(s->q + 3 * (size_t)r->v[k]);
}

/* A triangle a loop walked into joins the sweep if it was not in it. */
static int adopt(sstate *s, uint32_t g, uint32_t sample)
{
    if (s->tr[g].stamp == s->cur) return 1;
    if (!visit(s, g, sample)) return 0;
    s->tr[g].nbelow = 1; /* it straddles the plane; its neighbours get a look next step */
    fetch_neighbours(s, g);
    return vec_push(s->al, &s->nfront, g);
}

/* Walks from triangle `from` through its edge `via` (0, 1 or 2) while the plane keeps
 * crossing unassigned triangles, appending segments (forward) or
 * collecting them for prepending (backward). Returns 1 when the walk came
 * back to `start` (a closed loop), 0 when it ended open, -1 on no memory. */
static int walk(sstate *s, uint32_t start, uint32_t from, int via, const double *via_pt,
                const double *n, uint32_t sample, int forward)
{
    double cur_pt[3];
    memcpy(cur_pt, via_pt, sizeof cur_pt);
    for (;;) {
        uint32_t g = across(s, from, via), via_e = s->tr[from].e[via];
        int ge[2], k;
        double gp[2][3];
        seg *sg;
        if (g == NONE) return from != start && edge_of(s, start, via_e) ? 1 : 0;
        s->tr[g].secstamp = s->step;
        if (!tri_cut(s, g, n, ge, gp)) return 0; /* cannot happen: g holds the crossed edge */
        if (!adopt(s, g, sample)) return -1;
        k = s->tr[g].e[ge[0]] == via_e ? 1 : 0;
        if (!grow(s->al, (void **)&s->segs, &s->cseg, s->nseg + 1, sizeof(seg))) return -1;
        sg = &s->segs[s->nseg++];
        sg->tri = g;
        MDC__PREFETCH(s->tnorm + 3 * (size_t)g); /* for seg_normal */
        if (forward) {
            memcpy(sg->a, cur_pt, sizeof sg->a);
            memcpy(sg->b, gp[k], sizeof sg->b);
        } else {
            memcpy(sg->a, gp[k], sizeof sg->a);
            memcpy(sg->b, cur_pt, sizeof sg->b);
        }
        memcpy(cur_pt, gp[k], sizeof cur_pt);
        from = g;
        via = ge[k];
    }
}

/* The normal of a segment's triangle, turned to the same side of the loop
 * as the loop's other normals: to the left of the walking direction in the
 * plane. n_s then does not depend on how each triangle happens to be
 * wound (a mesh with inconsistent orientation gives the same labels). */
static void seg_normal(const sstate *s, const seg *sg, const double *n, double *out)
{
    double d[3] = {sg->b[0] - sg->a[0], sg->b[1] - sg->a[1], sg->b[2] - sg->a[2]}, left[3];
    memcpy(out, s->tnorm + 3 * (size_t)sg->tri, 3 * sizeof(double));
    cross3(n, d, left);
    if (dot3(out, left) < 0.0) {
        out[0] = -out[0];
        out[1] = -out[1];
        out[2] = -out[2];
    }
}

/* Cuts the front with the plane and measures the loops of the cut, walked
 * through adjacency over unassigned triangles. */
static int cross_section(sstate *s, const double *p, const double *n, mdc_sweep_measure measure,
                         uint32_t sample, section *out)
{
    const mdc_mesh *m = s->m;
    double total = 0.0, total2 = 0.0, gaps = 0.0, cw = 0.0, outline = 0.0;
    double lens[64];
    size_t nloops = 0, nstart = s->front.n;
    memset(out, 0, sizeof *out);
    s->step++;
    if (s->step == 0) {
        /* the stamp wrapped: forget every old mark */
        for (size_t t = 0; t < m->nf; ++t) s->tr[t].secstamp = 0;
        if (s->ecur_step) memset(s->ecur_step, 0, m->ne * sizeof(uint32_t));
        s->step = 1;
    }
    for (size_t i = 0; i < nstart; ++i) {
        uint32_t t0 = s->front.v[i];
        int e0[2];
        double p0[2][3], len = 0.0, area2[3] = {0, 0, 0}, nsum[3] = {0, 0, 0}, cen[3] = {0, 0, 0};
        size_t nfwd, no;
        int closed;
        if (s->tr[t0].secstamp == s->step || s->tr[t0].assigned) continue;
        if (!tri_cut(s, t0, n, e0, p0)) continue;
        s->tr[t0].secstamp = s->step;
        /* backward part first (collected reversed), then t0, then forward */
        s->nseg = 0;
        closed = walk(s, t0, t0, e0[0], p0[0], n, sample, 0);
        if (closed < 0) return 0;
        {
            /* reverse the backward part into walking order */
            for (size_t a = 0, b = s->nseg; a + 1 < b; ++a, --b) {
                seg tmp = s->segs[a];
                s->segs[a] = s->segs[b - 1];
                s->segs[b - 1] = tmp;
            }
        }
        if (!grow(s->al, (void **)&s->segs, &s->cseg, s->nseg + 1, sizeof(seg))) return 0;
        s->segs[s->nseg].tri = t0;
        memcpy(s->segs[s->nseg].a, p0[0], sizeof p0[0]);
        memcpy(s->segs[s->nseg].b, p0[1], sizeof p0[1]);
        s->nseg++;
        nfwd = s->nseg;
        if (!closed) {
            int r = walk(s, t0, t0, e0[1], p0[1], n, sample, 1);
            if (r < 0) return 0;
        }
        (void)nfwd;
        no = s->nseg;
        {
            /* each segment's normal serves twice: with the one before it
             * and with the one after */
            double n1[3], n2[3], nfirst[3];
            seg_normal(s, &s->segs[0], n, n1);
            memcpy(nfirst, n1, sizeof nfirst);
            for (size_t k = 0; k < no; ++k) {
                const seg *sg = &s->segs[k];
                double dd[3] = {sg->b[0] - sg->a[0], sg->b[1] - sg->a[1], sg->b[2] - sg->a[2]};
                double l = norm3(dd), c3[3];
                len += l;
                for (int c = 0; c < 3; ++c) cen[c] += l * 0.5 * (sg->a[c] + sg->b[c]);
                cross3(sg->a, sg->b, c3);
                for (int c = 0; c < 3; ++c) area2[c] += c3[c];
                if (k + 1 < no || (closed && no > 1)) {
                    double x[3];
                    if (k + 1 < no) seg_normal(s, &s->segs[k + 1], n, n2);
                    else memcpy(n2, nfirst, sizeof n2);
                    cross3(n1, n2, x);
                    for (int c = 0; c < 3; ++c) nsum[c] += x[c];
                    memcpy(n1, n2, sizeof n1);
                }
            }
        }
        if (!closed) {
            const double *st0 = s->segs[0].a, *en = s->segs[no - 1].b;
            double dd[3] = {st0[0] - en[0], st0[1] - en[1], st0[2] - en[2]}, c3[3];
            gaps += norm3(dd);
            cross3(en, st0, c3); /* close the polygon with the chord */
            for (int c = 0; c < 3; ++c) area2[c] += c3[c];
        }
        /* each loop's n_s points along n, whichever way it was walked */
        if (dot3(nsum, n) < 0) {
            nsum[0] = -nsum[0];
            nsum[1] = -nsum[1];
            nsum[2] = -nsum[2];
        }
        if (closed)
            for (int c = 0; c < 3; ++c) out->ns[c] += nsum[c];
        {
            double area = 0.5 * fabs(dot3(area2, n));
            double meas = measure == MDC_MEASURE_AREA ? area : len;
            total += meas;
            total2 += measure == MDC_MEASURE_AREA ? len : area;
            if (nloops < 64) lens[nloops] = meas;
        }
        outline += len;
        for (int c = 0; c < 3; ++c) out->centroid[c] += cen[c];
        cw += len;
        ++nloops;
    }
    out->f = total;
    out->f2 = total2;
    for (size_t i = 0; i < nloops && i < 64; ++i)
        if (lens[i] >= 0.05 * total) out->h++;
    if (nloops > 64) out->h += (uint32_t)(nloops - 64);
    out->gap = outline + gaps > 0 ? gaps / (outline + gaps) : 0.0;
    if (cw > 0)
        for (int c = 0; c < 3; ++c) out->centroid[c] /= cw;
    else
        memcpy(out->centroid, p, sizeof out->centroid);
    /* triangles the walks adopted joined the front */
    for (size_t i = 0; i < s->nfront.n; ++i)
        if (!vec_push(s->al, &s->front, s->nfront.v[i])) return 0;
    s->nfront.n = 0;
    return 1;
}

/* Turns n towards ns by a bounded angle. */
static void turn_towards(double *n, const double *ns_in, double max_turn)
{
    double ns[3] = {ns_in[0], ns_in[1], ns_in[2]}, c, ang, turn, perp[3], pl;
    if (!normalize3(ns)) return;
    c = dot3(n, ns);
    if (c > 1.0) c = 1.0;
    if (c < -1.0) c = -1.0;
    ang = acos(c);
    if (!(ang > 1e-12)) return;
    turn = 0.5 * ang;
    if (turn > max_turn) turn = max_turn;
    for (int k = 0; k < 3; ++k) perp[k] = ns[k] - c * n[k];
    pl = norm3(perp);
    if (!(pl > 1e-15)) return;
    for (int k = 0; k < 3; ++k) n[k] = cos(turn) * n[k] + sin(turn) * perp[k] / pl;
    normalize3(n);
}

/* The median edge length, or -1 when its histogram cannot be allocated
 * (an approximation would make the labels depend on memory pressure). */
static double median_edge_length(const mdc__alloc *al, const mdc_mesh *m, const double *q)
{
    /* median by a histogram of log lengths: O(E) */
    size_t ne = m->ne, nb = 4096;
    double lo = DBL_MAX, hi = 0.0, med = 0.0;
    uint32_t *hist;
    if (ne == 0) return 0.0;
    for (size_t e = 0; e < ne; ++e) {
        const double *a = q + 3 * (size_t)m->edge_v[2 * e], *b = q + 3 * (size_t)m->edge_v[2 * e + 1];
        double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]}, l = norm3(d);
        if (l > 0 && l < lo) lo = l;
        if (l > hi) hi = l;
    }
    if (!(hi > 0.0)) return 0.0;
    if (!(lo < hi)) return hi;
    hist = (uint32_t *)mdc__calloc_array(al, nb, sizeof(uint32_t));
    if (!hist) return -1.0;
    {
        double llo = log(lo), span = log(hi) - llo;
        size_t acc = 0;
        for (size_t e = 0; e < ne; ++e) {
            const double *a = q + 3 * (size_t)m->edge_v[2 * e], *b = q + 3 * (size_t)m->edge_v[2 * e + 1];
            double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]}, l = norm3(d);
            size_t bin = l > 0 ? (size_t)((log(l) - llo) / span * (double)(nb - 1)) : 0;
            if (bin >= nb) bin = nb - 1;
            hist[bin]++;
        }
        for (size_t i = 0; i < nb; ++i) {
            acc += hist[i];
            if (acc * 2 >= ne) {
                med = exp(llo + span * ((double)i + 0.5) / (double)(nb - 1));
                break;
            }
        }
    }
    mdc__free(al, hist);
    return med;
}

/* Median of the first n values (copied into the sample scratch). */
static double median_of(sstate *s, const double *v, size_t n)
{
    double med;
    if (n == 0) return 0.0;
    memcpy(s->sfs, v, n * sizeof(double));
    qsort(s->sfs, n, sizeof(double), cmp_double);
    med = s->sfs[n / 2];
    return med;
}

static int add_component(sstate *s, uint32_t branch, double t0, double t1, uint32_t cut)
{
    if (s->ncomp == s->ccomp) {
        size_t c = s->ccomp, cc;
        cc = c;
        if (!grow(s->al, (void **)&s->comp_branch, &cc, s->ncomp + 1, sizeof(uint32_t))) return 0;
        cc = c;
        if (!grow(s->al, (void **)&s->comp_t0, &cc, s->ncomp + 1, sizeof(double))) return 0;
        cc = c;
        if (!grow(s->al, (void **)&s->comp_t1, &cc, s->ncomp + 1, sizeof(double))) return 0;
        cc = c;
        if (!grow(s->al, (void **)&s->comp_plane, &cc, s->ncomp + 1, 6 * sizeof(double))) return 0;
        s->ccomp = cc;
    }
    memcpy(s->comp_plane + 6 * s->ncomp, s->sp + 3 * (size_t)cut, 3 * sizeof(double));
    memcpy(s->comp_plane + 6 * s->ncomp + 3, s->sn + 3 * (size_t)cut, 3 * sizeof(double));
    s->comp_branch[s->ncomp] = branch;
    s->comp_t0[s->ncomp] = t0;
    s->comp_t1[s->ncomp] = t1;
    s->ncomp++;
    return 1;
}

/* Sweeps branch b. Returns 0 when memory ran out. */
static int sweep_branch(sstate *s, uint32_t b)
{
    mdc_decomp *d = s->d;
    const mdc_mesh *m = s->m;
    const mdc__skel *sk = &d->skel;
    const mdc__branches *br = &d->br;
    const mdc_decomp_params *pp = &d->params;
    uint32_t leaf = br->leaf[b], seedt = NONE;
    double n[3], p[3], seed_d = DBL_MAX, t = 0.0, budget, t_stop = -1.0, area_stop = 0.0, part_area;
    const double *lp = sk->npos + 3 * (size_t)leaf, *ep = sk->npos + 3 * (size_t)br->end[b];
    size_t max_steps = 4 * (size_t)m->nf + 1000, nsteps = 0;
    uint32_t sample = 0;

    s->ns = 0;
    s->front.n = 0;
    s->nvis = 0;
    s->visited_area = 0.0;
    s->cur++;

    /* initial normal: along the first edge that has length */
    n[0] = n[1] = n[2] = 0.0;
    for (uint32_t i = br->vert_off[b] + 1; i < br->vert_off[b + 1]; ++i) {
        const double *x = sk->npos + 3 * (size_t)br->verts[i];
        double dd[3] = {x[0] - lp[0], x[1] - lp[1], x[2] - lp[2]};
        if (normalize3(dd)) {
            memcpy(n, dd, sizeof n);
            break;
        }
    }
    if (n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0) return 1;

    /* seed: the unassigned triangle of the branch's ATLs lying furthest
     * behind the plane through the leaf, preferring the first edges */
    plane_changed(s, lp);
    for (uint32_t i = br->edge_off[b]; i < br->edge_off[b + 1] && seedt == NONE; ++i) {
        uint32_t e = br->edges[i];
        for (uint32_t j = sk->atl_off[e]; j < sk->atl_off[e + 1]; ++j) {
            uint32_t tt = sk->atl[j];
            double dv[3], mn;
            if (s->tr[tt].assigned || !s->tr[tt].valid) continue;
            classify(s, tt, n, dv);
            mn = dv[0] < dv[1] ? (dv[0] < dv[2] ? dv[0] : dv[2]) : (dv[1] < dv[2] ? dv[1] : dv[2]);
            if (mn < seed_d || (mn == seed_d && tt < seedt)) {
                seed_d = mn;
                seedt = tt;
            }
        }
    }
    if (seedt == NONE) return 1;
    part_area = s->part_area[m->face_part[seedt]] + 1e-300;
    /* junctions on the path where an earlier branch cut a limb off */
    s->nfork = 0;
    for (uint32_t i = br->vert_off[b] + 1; i + 1 < br->vert_off[b + 1]; ++i) {
        uint32_t v = br->verts[i];
        if (!(s->limb[v] > 0.0)) continue;
        if (s->nfork == s->cfork) {
            size_t c1 = s->cfork, c2 = s->cfork;
            if (!grow(s->al, (void **)&s->fork_at, &c1, s->nfork + 1, 2 * sizeof(uint32_t))) return 0;
            if (!grow(s->al, (void **)&s->fork_size, &c2, s->nfork + 1, sizeof(double))) return 0;
            s->cfork = c1 < c2 ? c1 : c2;
        }
        s->fork_at[2 * s->nfork] = 0; /* not passed yet */
        s->fork_at[2 * s->nfork + 1] = v;
        s->fork_size[s->nfork] = s->limb[v];
        s->nfork++;
    }
    /* the plane starts at the seed's lowest vertex */
    for (int c = 0; c < 3; ++c) p[c] = lp[c] + seed_d * n[c];
    plane_changed(s, p);
    if (!visit(s, seedt, 0)) return 0;
    s->tr[seedt].nbelow = 0;
    if (!vec_push(s->al, &s->front, seedt)) return 0;
    budget = 4.0 * br->weight[b] + 1e-300;
    s->flood_cap = 5.0 * budget; /* what the stop rule's area bound allows at least */
    /* no bound until the first cross-section: the cap's first step may
     * reach a ring far wider than anything known yet */
    memcpy(s->near_c, p, sizeof s->near_c);
    s->near_r2 = DBL_MAX;
    if (!push_sample(s, 0.0, 0.0, 0.0, 0, 0.0, p, n)) return 0;

    while (s->front.n > 0 && nsteps++ < max_steps) {
        double delta = DBL_MAX;
        section sec;
        /* 1. advance the plane */
        if (pp->advance == MDC_ADVANCE_FIXED) {
            delta = pp->fixed_step * s->median_edge;
        } else {
            /* the nearest vertex above; a floor keeps a plane that turned
             * about its centre from crawling over vertices it just left */
            double floor_step = 0.25 * (s->median_edge > 0 ? s->median_edge : 1e-9);
            /* and at most MAX_STEPS_PER_LENGTH steps per branch length: a
             * fan of thin triangles round one vertex puts a rim vertex a
             * hair above the plane at every step, and every step looks at
             * the whole front */
            if (br->length[b] / MAX_STEPS_PER_LENGTH > floor_step) floor_step = br->length[b] / MAX_STEPS_PER_LENGTH;
            /* and a step no shorter than the branch length times the
             * front's share of the part's area over FRONT_WORK: the work
             * of a branch, steps times front, stays within FRONT_WORK
             * times the part's triangles. A tube's front is a ring of a
             * few edges' width and never reaches this floor (it would
             * need FRONT_WORK below about 6); a fan, whose every triangle
             * touches its centre and so stays in the front, does. */
            {
                double fa = 0.0, fl;
                for (size_t i = 0; i < s->front.n; ++i) fa += s->tr[s->front.v[i]].area;
                fl = br->length[b] * fa / (FRONT_WORK * part_area);
                if (fl > floor_step) floor_step = fl;
            }
            for (size_t i = 0; i < s->front.n; ++i) {
                double dv[3];
                if (i + FRONT_AHEAD < s->front.n) fetch_vertices(s, s->front.v[i + FRONT_AHEAD]);
                classify(s, s->front.v[i], n, dv);
                for (int k = 0; k < 3; ++k) {
                    double c = dv[k] > floor_step ? dv[k] : DBL_MAX;
                    delta = c < delta ? c : delta;
                }
            }
            if (delta == DBL_MAX) delta = floor_step;
            /* just past that vertex, not through it: a vertex on the plane
             * would fall below or above by rounding, and so by the mesh's
             * scale and position (labels must not depend on them) */
            else delta += VERTEX_MARGIN * s->median_edge;
        }
        if (!(delta > 0.0)) delta = 1e-9;
        for (int c = 0; c < 3; ++c) p[c] += delta * n[c];
        s->shift += delta; /* the plane moved along its normal */
        t += delta;
        ++sample;

        /* 2. the front moves: wholly-below triangles are swept, their and
         * the front's unassigned neighbours with a vertex below join */
        if (++s->rstep == 0) {
            if (s->reach_stamp) memset(s->reach_stamp, 0, m->ne * sizeof(uint32_t));
            s->rstep = 1;
        }
        s->nfront.n = 0;
        for (size_t i = 0; i < s->front.n; ++i) {
            uint32_t tt = s->front.v[i];
            double dv[3];
            int below = classify(s, tt, n, dv);
            if (below < 3 && !vec_push(s->al, &s->nfront, tt)) return 0;
            /* A neighbour can only have been left out while none of its
             * vertices was below; one of this triangle's going below is
             * what can change that, so only then look again. */
            if (below > s->tr[tt].nbelow && !reach_neighbours(s, tt, n, sample)) return 0;
            s->tr[tt].nbelow = (uint8_t)below;
        }
        {
            vec32 tmp = s->front;
            s->front = s->nfront;
            s->nfront = tmp;
        }
        /* the junctions the plane has now passed */
        for (size_t k = 0; k < s->nfork; ++k)
            if (s->fork_at[2 * k] == 0) {
                const double *x = sk->npos + 3 * (size_t)s->fork_at[2 * k + 1];
                double dd[3] = {x[0] - p[0], x[1] - p[1], x[2] - p[2]};
                if (dot3(dd, n) < 0.0) s->fork_at[2 * k] = (uint32_t)s->ns;
            }
        /* 3. the cross-section */
        s->nfront.n = 0;
        if (!cross_section(s, p, n, pp->measure, sample, &sec)) return 0;
        if (!push_sample(s, t, sec.f, sec.f2, sec.h, sec.gap, sec.centroid, n)) return 0;

        /* the flood may reach three local radii around this section */
        if (sec.f > 0) {
            double r = pp->measure == MDC_MEASURE_AREA ? sqrt(sec.f2 > 0 ? sec.f2 : 0) : sec.f;
            double reach;
            r /= 2.0 * PI * (sec.h > 1 ? (double)sec.h : 1.0);
            reach = 3.0 * r;
            if (reach < 3.0 * s->median_edge) reach = 3.0 * s->median_edge;
            memcpy(s->near_c, sec.centroid, sizeof s->near_c);
            s->near_r2 = reach * reach;
        }
        /* 4. orientation: towards the natural axis of the volume, bounded */
        if (sec.ns[0] != 0.0 || sec.ns[1] != 0.0 || sec.ns[2] != 0.0) {
            double max_turn = pp->max_turn_degrees * PI / 180.0;
            double step_frac = s->median_edge > 0 ? delta / s->median_edge : 1.0;
            if (step_frac < 1.0) max_turn *= step_frac;
            turn_towards(n, sec.ns, max_turn);
            /* keep the plane through the section's centre */
            if (sec.f > 0) memcpy(p, sec.centroid, sizeof p);
            plane_changed(s, p);
        }

        /* 5. stop: the branch is done when its end is behind the plane, or
         * the sweep has covered far more than the branch's own surface.
         * It then goes on for four radii of its typical cross-section, so
         * that the profile shows what lies just past that point. */
        if (t_stop < 0.0) {
            double de[3] = {ep[0] - p[0], ep[1] - p[1], ep[2] - p[2]};
            if ((dot3(de, n) < 0.0 && t > 0.5 * br->length[b]) || s->visited_area > budget) {
                double med = median_of(s, s->sf, s->ns);
                double r = pp->measure == MDC_MEASURE_AREA ? sqrt(med / PI) : med / (2.0 * PI);
                t_stop = t + 4.0 * r + 2.0 * s->median_edge;
                area_stop = 4.0 * s->visited_area + budget;
                s->flood_cap = area_stop;
            }
        } else if (t >= t_stop || s->visited_area > area_stop) {
            break;
        }
    }
    return 1;
}

/* Turns the profile of branch b into components. */
static int extract(sstate *s, uint32_t b, double *scratch_d, uint32_t *cuts, uint32_t *kinds)
{
    mdc_decomp *d = s->d;
    mdc__crit_params cp;
    size_t nc;
    uint32_t prev = 0;
    int entered = 0, retried = 0;
    uint32_t last_min_cut = 0;
    cp.measure = d->params.measure;
    cp.smoothing = d->params.smoothing;
    cp.smoothing_width = d->params.smoothing_width;
    cp.jump = d->params.critical_jump;
    cp.noise = d->params.noise_threshold;
    cp.min_cut = 0;
    cp.past_necks = d->br.twin[b] != NONE;
    {
        /* keep the junctions the sweep passed, as (sample, vertex) */
        size_t w = 0;
        for (size_t k = 0; k < s->nfork; ++k)
            if (s->fork_at[2 * k] != 0) {
                s->fork_at[2 * w] = s->fork_at[2 * k];
                s->fork_at[2 * w + 1] = s->fork_at[2 * k + 1];
                s->fork_size[w] = s->fork_size[k];
                ++w;
            }
        s->nfork = w;
        /* fork_at holds pairs; the analysis reads the samples at even slots */
    }
    for (;;) {
        /* A branch's first piece is the part its own ATLs stand for: a
         * piece far larger than that comes from a short branch in the
         * middle of something big (a spur of a sheet's medial tree) whose
         * plane wandered across it. Such a branch cuts nothing. A first
         * piece too small to stand as a component (it would be merged)
         * is a detail of the part's end (toes before a foot, fingers
         * before a hand): the analysis looks past it, since stopping
         * there would lose the cut where the limb meets the body. */
        double area = 0.0;
        nc = mdc__critical_points(&cp, s->st, s->sf, s->sf2, s->sh, s->sg, s->ns, s->fork_at, s->fork_size,
                                  s->nfork, s->sfs, cuts, kinds, &entered, scratch_d);
        if (nc == 0) break;
        /* (no triangle the sweep reached is assigned before the loop
         * below) */
        for (size_t i = 0; i < s->nvis; ++i)
            if (s->vis[i].front_at <= cuts[0]) area += s->vis[i].area;
        if (cp.min_cut > 0 && area > 0.5 * s->part_area[d->br.part[b]]) {
            /* looking past the small piece found no limb, only most of
             * the part: the small piece was where this branch's part
             * starts after all */
            cp.min_cut = last_min_cut;
            retried = 1;
            continue;
        }
        if (area > PIECE_SHARE * d->br.weight[b]) {
            nc = 0;
            break;
        }
        if (retried || area >= SKIP_SHARE * d->params.min_component_area * s->part_area[d->br.part[b]]) break;
        last_min_cut = cp.min_cut;
        cp.min_cut = cuts[0] + 1;
    }
    for (size_t j = 0; j < nc; ++j) {
        uint32_t c = cuts[j], id = (uint32_t)s->ncomp;
        size_t count = 0;
        for (size_t i = 0; i < s->nvis; ++i)
            if (s->vis[i].front_at <= c) {
                uint32_t tt = s->vis[i].tri;
                d->tri_comp[tt] = id;
                s->tr[tt].assigned = 1;
                s->vis[i].front_at = VISIT_TAKEN;
                ++count;
            }
        if (count == 0) continue;
        if (!add_component(s, b, s->st[prev], s->st[c], c)) return 0;
        prev = c;
    }
    /* A branch that ran into a larger part left a limb at its junction:
     * remember how big the limb's cross-section was, for the fork test of
     * the branches that pass through that junction later. */
    if (entered && nc > 0) {
        uint32_t j = d->br.end[b];
        double size = s->sfs[cuts[nc - 1]];
        if (size > s->limb[j]) s->limb[j] = size;
    }
    /* mark the critical samples for the diagnostics */
    for (size_t i = 0; i < s->ns; ++i) kinds[s->ns + i] = 0;
    for (size_t j = 0; j < nc; ++j) kinds[s->ns + cuts[j]] = kinds[j];
    return 1;
}

static int save_samples(sstate *s, const uint32_t *crit)
{
    mdc_decomp *d = s->d;
    for (size_t i = 0; i < s->ns; ++i) {
        mdc_sweep_sample smp;
        double dir[3];
        memset(&smp, 0, sizeof smp);
        smp.t = mdc__frame_length(&d->frame, s->st[i]);
        if (d->params.measure == MDC_MEASURE_AREA) {
            smp.f = mdc__frame_area(&d->frame, s->sf[i]);
            smp.f_smooth = mdc__frame_area(&d->frame, s->sfs[i]);
            smp.f_other = mdc__frame_length(&d->frame, s->sf2[i]);
        } else {
            smp.f = mdc__frame_length(&d->frame, s->sf[i]);
            smp.f_smooth = mdc__frame_length(&d->frame, s->sfs[i]);
            smp.f_other = mdc__frame_area(&d->frame, s->sf2[i]);
        }
        smp.h = s->sh[i];
        smp.gap = s->sg[i];
        smp.critical = crit[i];
        mdc__frame_unapply(&d->frame, s->sp + 3 * i, smp.point);
        memcpy(dir, s->sn + 3 * i, sizeof dir);
        memcpy(smp.normal, dir, sizeof dir);
        if (!mdc__buf_append(s->al, &s->all, &smp, sizeof smp)) return 0;
    }
    return 1;
}

static void sstate_free(sstate *s)
{
    const mdc__alloc *al = s->al;
    void *a[] = {s->tr_mem,
                 s->segs, s->front.v, s->nfront.v, s->stack.v, s->vis, s->st,
                 s->sf, s->sf2, s->sg, s->sp, s->sn, s->sfs, s->sh, s->comp_branch, s->comp_t0,
                 s->comp_t1, s->comp_plane, s->limb, s->fork_at, s->fork_size, s->tnorm, s->part_area,
                 s->reach_stamp, s->ecur, s->ecur_step};
    for (size_t i = 0; i < sizeof a / sizeof a[0]; ++i) mdc__free(al, a[i]);
    mdc__buf_free(al, &s->all);
}

mdc_status mdc__sweep_all(mdc_decomp *d, const mdc__progress *prog, mdc_diag *diag)
{
    const mdc__alloc *al = &d->alloc;
    const mdc_mesh *m = d->mesh;
    sstate s;
    double *scratch_d = NULL;
    uint32_t *cuts = NULL, *kinds = NULL;
    size_t cscratch = 0;
    mdc_status st = MDC_ERROR_OUT_OF_MEMORY;

    memset(&s, 0, sizeof s);
    s.d = d;
    s.m = m;
    s.q = d->q;
    s.al = al;
    d->tri_comp = (uint32_t *)mdc__malloc_array(al, m->nf ? m->nf : 1, sizeof(uint32_t));
    s.tr = (trec *)mdc__malloc_lines(al, m->nf, sizeof(trec), &s.tr_mem);
    s.limb = (double *)mdc__calloc_array(al, d->skel.nn ? d->skel.nn : 1, sizeof(double));
    s.tnorm = (double *)mdc__malloc_array(al, m->nf ? m->nf : 1, 3 * sizeof(double));
    s.part_area = (double *)mdc__calloc_array(al, m->nparts ? m->nparts : 1, sizeof(double));
    if (m->stats.nonmanifold_edges > 0) {
        s.ecur = (uint32_t *)mdc__malloc_array(al, m->ne, sizeof(uint32_t));
        s.ecur_step = (uint32_t *)mdc__calloc_array(al, m->ne, sizeof(uint32_t));
        if (!s.ecur || !s.ecur_step) goto done;
    }
    d->sw.sample_off = (uint32_t *)mdc__calloc_array(al, d->br.nb + 1, sizeof(uint32_t));
    if (!d->tri_comp || !s.tr || !s.limb || !s.tnorm || !s.part_area || !d->sw.sample_off)
        goto done;
    memset(d->tri_comp, 0xff, (m->nf ? m->nf : 1) * sizeof(uint32_t));
    for (size_t t = 0; t < m->nf; ++t) {
        const uint32_t *tv = m->tri + 3 * t;
        trec *r = &s.tr[t];
        r->stamp = r->secstamp = 0;
        r->nbelow = r->assigned = 0;
        r->valid = (uint8_t)mdc__tri_distinct(tv);
        r->area = tri_area(d->q, tv);
        s.part_area[m->face_part[t]] += r->area;
        tri_normal(d->q, tv, s.tnorm + 3 * t);
        for (int k = 0; k < 3; ++k) {
            uint32_t e = m->face_edge[3 * t + k], i = m->edge_face_off[e], end = m->edge_face_off[e + 1];
            r->v[k] = tv[k];
            r->e[k] = e;
            r->nb[k] = NB_NONE;
            /* an edge of two triangles, one of them t: the other */
            if (end - i == 2 && (m->edge_face[i] == t) != (m->edge_face[i + 1] == t))
                r->nb[k] = m->edge_face[i] == t ? m->edge_face[i + 1] : m->edge_face[i];
            else if (end - i >= 2)
                r->nb[k] = NB_MANY;
            if (r->nb[k] == NB_MANY && !s.reach_stamp) {
                s.reach_stamp = (uint32_t *)mdc__calloc_array(al, m->ne, sizeof(uint32_t));
                if (!s.reach_stamp) goto done;
            }
        }
    }
    s.median_edge = median_edge_length(al, m, d->q);
    if (s.median_edge < 0.0) goto done;
    s.step = 0;

    for (size_t b = 0; b < d->br.nb; ++b) {
        if (mdc__report(prog, MDC_STAGE_SWEEP, d->br.nb ? (double)b / (double)d->br.nb : 1.0)) {
            st = MDC_ERROR_CANCELLED;
            goto done;
        }
        if (!sweep_branch(&s, (uint32_t)b)) goto done;
        if (s.ns > 0) {
            if (s.ns * 2 > cscratch) {
                size_t nc = s.ns * 2;
                double *a = (double *)mdc__realloc_array(al, scratch_d, nc, 6 * sizeof(double));
                uint32_t *c1, *c2;
                if (!a) goto done;
                scratch_d = a;
                c1 = (uint32_t *)mdc__realloc_array(al, cuts, nc, sizeof(uint32_t));
                if (!c1) goto done;
                cuts = c1;
                c2 = (uint32_t *)mdc__realloc_array(al, kinds, nc, sizeof(uint32_t));
                if (!c2) goto done;
                kinds = c2;
                cscratch = nc;
            }
            if (!extract(&s, (uint32_t)b, scratch_d, cuts, kinds)) goto done;
            if (!save_samples(&s, kinds + s.ns)) goto done;
        }
        d->sw.sample_off[b + 1] = (uint32_t)(s.all.size / sizeof(mdc_sweep_sample));
    }
    d->sw.nsamples = s.all.size / sizeof(mdc_sweep_sample);
    d->sw.samples = (mdc_sweep_sample *)s.all.data;
    s.all.data = NULL;
    s.all.size = s.all.cap = 0;
    /* hand the component table over */
    d->ncomp = s.ncomp;
    d->comp = (mdc_component_info *)mdc__calloc_array(al, s.ncomp ? s.ncomp : 1, sizeof(mdc_component_info));
    if (!d->comp) goto done;
    for (size_t c = 0; c < s.ncomp; ++c) {
        d->comp[c].branch = s.comp_branch[c];
        d->comp[c].t_begin = mdc__frame_length(&d->frame, s.comp_t0[c]);
        d->comp[c].t_end = mdc__frame_length(&d->frame, s.comp_t1[c]);
    }
    d->sw.ncut = s.ncomp;
    d->sw.cut_plane = s.comp_plane;
    s.comp_plane = NULL;
    st = MDC_OK;
done:
    mdc__free(al, scratch_d);
    mdc__free(al, cuts);
    mdc__free(al, kinds);
    sstate_free(&s);
    if (st == MDC_ERROR_CANCELLED) return mdc__fail_simple(diag, st, "cancelled during the sweep");
    if (st != MDC_OK) return mdc__fail_simple(diag, st, "out of memory during the sweep");
    if (mdc__report(prog, MDC_STAGE_SWEEP, 1.0))
        return mdc__fail_simple(diag, MDC_ERROR_CANCELLED, "cancelled during the sweep");
    return MDC_OK;
}
