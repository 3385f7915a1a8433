/* Distance-field scenes of the implicit synthetic shapes: primitives with a
 * part label, their smooth union, labels by nearest primitive, projection.
 *
 * Based on: exact signed distances of capsules, rounded boxes and tori and
 * the polynomial smooth minimum (I. Quilez, "Smooth minimum", 2013; the
 * distance functions of J. C. Hart, "Sphere tracing", The Visual Computer
 * 12(10), 1996). Every distance is exact and the smooth minimum of
 * 1-Lipschitz functions is 1-Lipschitz, which lets the lattice skip blocks. */
#include "shapes.h"

#include <math.h>
#include <string.h>

MDC__SHAPES_NO_CONTRACT

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static double prim_dist(const mdc__prim *q, const double *p)
{
    double d[3];
    switch (q->kind) {
    case MDC__PRIM_CAPSULE: {
        double ab[3], ap[3], t = 0.0, ll;
        for (int k = 0; k < 3; ++k) {
            ab[k] = q->b[k] - q->a[k];
            ap[k] = p[k] - q->a[k];
        }
        ll = dot3(ab, ab);
        if (ll > 0.0) {
            t = dot3(ap, ab) / ll;
            t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
        }
        for (int k = 0; k < 3; ++k) d[k] = ap[k] - t * ab[k];
        return sqrt(dot3(d, d)) - q->r;
    }
    case MDC__PRIM_RBOX: {
        double out = 0.0, in = -1e300;
        for (int k = 0; k < 3; ++k) {
            double e = fabs(p[k] - q->a[k]) - (q->b[k] - q->r);
            if (e > 0.0) out += e * e;
            if (e > in) in = e;
        }
        return sqrt(out) + (in < 0.0 ? in : 0.0) - q->r;
    }
    case MDC__PRIM_TORUS: {
        double x = p[0] - q->a[0], y = p[1] - q->a[1], z = p[2] - q->a[2];
        double rho = sqrt(x * x + y * y) - q->b[0];
        return sqrt(rho * rho + z * z) - q->r;
    }
    case MDC__PRIM_ARC: {
        double c[3], x, y, w2, best;
        for (int k = 0; k < 3; ++k) c[k] = p[k] - q->a[k];
        x = dot3(c, q->u);
        y = dot3(c, q->v);
        if (x >= 0.0 && y >= 0.0) {
            double rho = sqrt(x * x + y * y) - q->b[0];
            w2 = dot3(c, c) - x * x - y * y;
            if (w2 < 0.0) w2 = 0.0;
            return sqrt(rho * rho + w2) - q->r;
        }
        /* outside the quarter the nearest arc point is an end */
        for (int k = 0; k < 3; ++k) d[k] = c[k] - q->b[0] * q->u[k];
        best = dot3(d, d);
        for (int k = 0; k < 3; ++k) d[k] = c[k] - q->b[0] * q->v[k];
        if (dot3(d, d) < best) best = dot3(d, d);
        return sqrt(best) - q->r;
    }
    }
    return 1e300;
}

static double smin(double a, double b, double k)
{
    double h;
    if (k <= 0.0) return a < b ? a : b;
    h = k - fabs(a - b);
    if (h <= 0.0) return a < b ? a : b;
    h /= k;
    return (a < b ? a : b) - h * h * k * 0.25;
}

double mdc__scene_eval(const mdc__scene *sc, const double *p)
{
    double f = prim_dist(&sc->prim[0], p);
    for (size_t i = 1; i < sc->count; ++i) f = smin(f, prim_dist(&sc->prim[i], p), sc->prim[i].blend);
    return f;
}

uint32_t mdc__scene_label(const mdc__scene *sc, const double *p)
{
    double best = prim_dist(&sc->prim[0], p);
    uint32_t label = sc->prim[0].label;
    for (size_t i = 1; i < sc->count; ++i) {
        double d = prim_dist(&sc->prim[i], p);
        if (d < best) {
            best = d;
            label = sc->prim[i].label;
        }
    }
    return label;
}

/* Forward differences from a value already known: the shapes are about
 * unit size, so one fixed step far above rounding and far below any radius
 * of curvature serves all of them. */
#define GRAD_STEP 1e-7

static void gradient(const mdc__scene *sc, const double *p, double f, double *g)
{
    for (int k = 0; k < 3; ++k) {
        double a[3] = {p[0], p[1], p[2]};
        a[k] += GRAD_STEP;
        g[k] = (mdc__scene_eval(sc, a) - f) / GRAD_STEP;
    }
}

void mdc__scene_normal(const mdc__scene *sc, const double *p, double *n)
{
    double l;
    gradient(sc, p, mdc__scene_eval(sc, p), n);
    l = sqrt(dot3(n, n));
    if (l > 0.0)
        for (int k = 0; k < 3; ++k) n[k] /= l;
}

void mdc__scene_project(const mdc__scene *sc, double *p)
{
    for (int it = 0; it < 4; ++it) {
        double f = mdc__scene_eval(sc, p), g[3], gg;
        if (fabs(f) < 1e-10) return;
        gradient(sc, p, f, g);
        gg = dot3(g, g);
        if (!(gg > 1e-12)) return;
        for (int k = 0; k < 3; ++k) p[k] -= f * g[k] / gg;
    }
}

/* ---- the scenes ------------------------------------------------------------ */

static mdc__prim *add(mdc__scene *sc, mdc__prim_kind kind, uint32_t label, double r, double blend)
{
    mdc__prim *q = &sc->prim[sc->count++];
    memset(q, 0, sizeof *q);
    q->kind = kind;
    q->label = label;
    q->r = r;
    q->blend = blend;
    return q;
}

static void set3(double *d, double x, double y, double z)
{
    d[0] = x;
    d[1] = y;
    d[2] = z;
}

static void capsule(mdc__scene *sc, uint32_t label, double ax, double ay, double az, double bx,
                    double by, double bz, double r, double blend)
{
    mdc__prim *q = add(sc, MDC__PRIM_CAPSULE, label, r, blend);
    set3(q->a, ax, ay, az);
    set3(q->b, bx, by, bz);
}

/* Rounds a direction computed with sin/cos to a 2^-30 grid, so that the last
 * bits of a libm cannot move a lattice sign. */
static double quantize(double x) { return floor(x * 1073741824.0 + 0.5) / 1073741824.0; }

static void jack_direction(uint32_t k, uint32_t i, double *d)
{
    static const double s3 = 0.57735026918962576; /* 1/sqrt(3) */
    static const double c30 = 0.86602540378443865;
    switch (k) {
    case 1: set3(d, 0, 0, 1); return;
    case 2: set3(d, 0, 0, i ? -1 : 1); return;
    case 3:
    case 5:
        if (k == 5 && i >= 3) {
            set3(d, 0, 0, i == 3 ? 1 : -1);
            return;
        }
        if (i == 0) set3(d, 1, 0, 0);
        else set3(d, -0.5, i == 1 ? c30 : -c30, 0);
        return;
    case 4: {
        static const double t[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
        set3(d, t[i][0] * s3, t[i][1] * s3, t[i][2] * s3);
        return;
    }
    case 6: {
        static const double t[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},
                                       {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        set3(d, t[i][0], t[i][1], t[i][2]);
        return;
    }
    default: {
        /* a Fibonacci spiral spreads any count evenly */
        double z = 1.0 - (2.0 * i + 1.0) / k, rho = sqrt(1.0 - z * z);
        double phi = 2.39996322972865332 * i, l;
        set3(d, rho * cos(phi), rho * sin(phi), z);
        l = sqrt(dot3(d, d));
        for (int c = 0; c < 3; ++c) d[c] = quantize(d[c] / l);
        return;
    }
    }
}

static void bounds(mdc__scene *sc)
{
    double blend = 0.0;
    for (int k = 0; k < 3; ++k) {
        sc->lo[k] = 1e300;
        sc->hi[k] = -1e300;
    }
    for (size_t i = 0; i < sc->count; ++i) {
        const mdc__prim *q = &sc->prim[i];
        double lo[3], hi[3];
        for (int k = 0; k < 3; ++k) {
            switch (q->kind) {
            case MDC__PRIM_CAPSULE:
                lo[k] = (q->a[k] < q->b[k] ? q->a[k] : q->b[k]) - q->r;
                hi[k] = (q->a[k] > q->b[k] ? q->a[k] : q->b[k]) + q->r;
                break;
            case MDC__PRIM_RBOX:
                lo[k] = q->a[k] - q->b[k];
                hi[k] = q->a[k] + q->b[k];
                break;
            case MDC__PRIM_TORUS: {
                double e = k == 2 ? q->r : q->b[0] + q->r;
                lo[k] = q->a[k] - e;
                hi[k] = q->a[k] + e;
                break;
            }
            default: /* MDC__PRIM_ARC */
                lo[k] = q->a[k] - q->b[0] - q->r;
                hi[k] = q->a[k] + q->b[0] + q->r;
                break;
            }
            if (lo[k] < sc->lo[k]) sc->lo[k] = lo[k];
            if (hi[k] > sc->hi[k]) sc->hi[k] = hi[k];
        }
        if (q->blend > blend) blend = q->blend;
    }
    /* a smooth union bulges by at most a quarter of its radius */
    for (int k = 0; k < 3; ++k) {
        sc->lo[k] -= blend * 0.25;
        sc->hi[k] += blend * 0.25;
    }
}

int mdc__shape_scene(const char *name, uint32_t arms, mdc__scene *sc)
{
    memset(sc, 0, sizeof *sc);
    if (strcmp(name, "bent") == 0) {
        /* straight, quarter turn of axis radius 0.6, straight; radius 0.25 */
        mdc__prim *q;
        capsule(sc, 0, 0, 0, -1.0, 0, 0, 0, 0.25, 0.0);
        q = add(sc, MDC__PRIM_ARC, 0, 0.25, 0.0);
        set3(q->a, 0.6, 0, 0);
        q->b[0] = 0.6;
        set3(q->u, -1, 0, 0);
        set3(q->v, 0, 0, 1);
        capsule(sc, 0, 0.6, 0, 0.6, 1.6, 0, 0.6, 0.25, 0.0);
        sc->feature = 0.25;
    } else if (strcmp(name, "y") == 0) {
        /* arms 35 degrees either side of the trunk's axis; the trunk's
         * hidden end reaches up to the crotch, so the trunk's label ends
         * there and not at the arms' meeting point below it */
        static const double s35 = 0.57357643635104609, c35 = 0.81915204428899179;
        capsule(sc, 0, 0, 0, 0, 0, 0, 1.05, 0.22, 0.0);
        capsule(sc, 1, 0, 0, 1.0, 0.95 * s35, 0, 1.0 + 0.95 * c35, 0.2, 0.05);
        capsule(sc, 2, 0, 0, 1.0, -0.95 * s35, 0, 1.0 + 0.95 * c35, 0.2, 0.05);
        sc->feature = 0.2;
    } else if (strcmp(name, "jack") == 0) {
        /* a ball of radius 0.5, arms of radius 0.14 reaching 1.25 out */
        capsule(sc, 0, 0, 0, 0, 0, 0, 0, 0.5, 0.0);
        for (uint32_t i = 0; i < arms; ++i) {
            double d[3];
            jack_direction(arms, i, d);
            capsule(sc, i + 1, 0, 0, 0, 1.25 * d[0], 1.25 * d[1], 1.25 * d[2], 0.14, 0.06);
        }
        sc->feature = 0.14;
    } else if (strcmp(name, "table") == 0) {
        /* a 1.6 x 1.0 x 0.16 top centred at height 0.75 on legs of radius
         * 0.07; the legs' hidden ends stay inside the top */
        static const double sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1};
        mdc__prim *q = add(sc, MDC__PRIM_RBOX, 0, 0.05, 0.0);
        set3(q->a, 0, 0, 0.75);
        set3(q->b, 0.8, 0.5, 0.08);
        for (uint32_t i = 0; i < 4; ++i)
            capsule(sc, i + 1, 0.66 * sx[i], 0.36 * sy[i], 0.74, 0.66 * sx[i], 0.36 * sy[i], 0.07,
                    0.07, 0.04);
        sc->feature = 0.07;
    } else if (strcmp(name, "animal") == 0) {
        /* x forward, y left, z up; legs stand on z = 0 */
        capsule(sc, 0, -0.55, 0, 0.9, 0.55, 0, 0.9, 0.32, 0.0);              /* body */
        capsule(sc, 1, 0.5, 0.19, 0.8, 0.5, 0.19, 0.09, 0.09, 0.08);         /* front left */
        capsule(sc, 2, 0.5, -0.19, 0.8, 0.5, -0.19, 0.09, 0.09, 0.08);       /* front right */
        capsule(sc, 3, -0.5, 0.19, 0.8, -0.5, 0.19, 0.09, 0.09, 0.08);       /* hind left */
        capsule(sc, 4, -0.5, -0.19, 0.8, -0.5, -0.19, 0.09, 0.09, 0.08);     /* hind right */
        capsule(sc, 5, 0.62, 0, 1.0, 0.95, 0, 1.38, 0.11, 0.1);              /* neck */
        capsule(sc, 6, 0.93, 0, 1.5, 1.18, 0, 1.45, 0.18, 0.05);             /* head */
        capsule(sc, 7, -0.78, 0, 0.98, -1.22, 0, 1.22, 0.075, 0.05);         /* tail */
        sc->feature = 0.075;
    } else if (strcmp(name, "hand") == 0) {
        /* palm 0.92 x 0.26 x 1.0 around the origin, fingers up (+z), thumb
         * on the +x side; finger i leaves the palm at x0 tilted by angle */
        static const double x0[4] = {0.375, 0.125, -0.125, -0.375};
        static const double sn[4] = {0.17364817766693035, 0.05233595624294383,
                                     -0.06975647374412530, -0.19080899537654481};
        static const double cs[4] = {0.98480775301220806, 0.99862953475457387,
                                     0.99756405025982425, 0.98162718344766398};
        static const double len[4] = {0.85, 0.95, 0.88, 0.72};
        static const double rad[4] = {0.085, 0.09, 0.085, 0.075};
        mdc__prim *q = add(sc, MDC__PRIM_RBOX, 0, 0.1, 0.0);
        set3(q->a, 0, 0, 0);
        set3(q->b, 0.46, 0.13, 0.5);
        /* thumb: out of the +x side, 40 degrees above horizontal, a little
         * towards the palm's front (-y) */
        capsule(sc, 1, 0.3, 0, -0.2, 0.3 + 0.7 * 0.7513, -0.7 * 0.1958, -0.2 + 0.7 * 0.6303, 0.1, 0.07);
        for (uint32_t i = 0; i < 4; ++i)
            capsule(sc, i + 2, x0[i], 0, 0.4, x0[i] + len[i] * sn[i], 0, 0.4 + len[i] * cs[i],
                    rad[i], 0.05);
        sc->feature = 0.075;
    } else if (strcmp(name, "genus2") == 0) {
        /* spectacles: two rings in the xy plane joined by a bridge */
        mdc__prim *q = add(sc, MDC__PRIM_TORUS, 0, 0.14, 0.0);
        set3(q->a, -0.95, 0, 0);
        q->b[0] = 0.5;
        q = add(sc, MDC__PRIM_TORUS, 2, 0.14, 0.0);
        set3(q->a, 0.95, 0, 0);
        q->b[0] = 0.5;
        capsule(sc, 1, -0.45, 0, 0, 0.45, 0, 0, 0.09, 0.06);
        sc->feature = 0.09;
        sc->genus = 2;
    } else {
        return 0;
    }
    /* a tube of four edges around its thinnest part is the coarsest that
     * still reads as a tube */
    {
        double rmin = 1e300;
        for (size_t i = 0; i < sc->count; ++i)
            if (sc->prim[i].r < rmin && sc->prim[i].kind != MDC__PRIM_RBOX) rmin = sc->prim[i].r;
        if (rmin > sc->feature) rmin = sc->feature;
        sc->max_edge = 6.283185307179586 * rmin / 4.0;
    }
    bounds(sc);
    return 1;
}
