/* The exact, closed triangle-triangle test of the collision queries
 * (paper sec. 7 needs one at the leaves), built on exact orientation
 * predicates.
 *
 * Based on: J. R. Shewchuk, "Adaptive Precision Floating-Point Arithmetic
 * and Fast Robust Geometric Predicates", DCG 1997 (expansion arithmetic and
 * the filter bounds of orient2d/orient3d, written anew here).
 *
 * Two closed triangles that do not lie in one plane meet exactly when an
 * edge of one meets the other: their intersection is a segment or point on
 * the line where the planes meet, and its ends lie on edges. So the test is
 * a plane-side rejection, then six segment-triangle tests, each a few
 * orientation signs. Sets in one plane meet exactly when their projections
 * onto all three coordinate planes meet (one of the projections is one-to-
 * one on the plane); that settles the coplanar cases, degenerate triangles
 * included, with orient2d alone. Every decision is a sign of an exactly
 * evaluated determinant, so touching counts and nothing depends on
 * rounding. */
#include "bvh.h"

#include <math.h>

/* ---- expansion arithmetic ------------------------------------------------ */

/* An expansion is a sum of doubles of increasing magnitude that do not
 * overlap; its sign is the sign of its last (largest) component. */
#define EXP_MAX 224

static void two_sum(double a, double b, double *x, double *y)
{
    double s = a + b, bv = s - a, av = s - bv;
    *x = s;
    *y = (a - av) + (b - bv);
}

static void two_diff(double a, double b, double *x, double *y)
{
    double s = a - b, bv = a - s, av = s + bv;
    *x = s;
    *y = (a - av) + (bv - b);
}

static void two_prod(double a, double b, double *x, double *y)
{
    double p = a * b;
    *x = p;
    *y = fma(a, b, -p);
}

/* h = e + b; returns the length of h (h may not alias e). */
static int grow(int elen, const double *e, double b, double *h)
{
    double q = b, hh;
    int k = 0;
    for (int i = 0; i < elen; ++i) {
        two_sum(q, e[i], &q, &hh);
        if (hh != 0.0) h[k++] = hh;
    }
    if (q != 0.0 || k == 0) h[k++] = q;
    return k;
}

/* h = e + f, by growing e with each component of f. */
static int exp_sum(int elen, const double *e, int flen, const double *f, double *h)
{
    double tmp[EXP_MAX];
    const double *src = e;
    int n = elen;
    if (flen == 0) {
        for (int i = 0; i < elen; ++i) h[i] = e[i];
        return elen;
    }
    for (int j = 0; j < flen; ++j) {
        double *dst = ((flen - j) % 2 == 1) ? h : tmp;
        n = grow(n, src, f[j], dst);
        src = dst;
    }
    return n;
}

/* h = e * b. */
static int scale(int elen, const double *e, double b, double *h)
{
    double q, hh, p1, p0, s;
    int k = 0;
    two_prod(e[0], b, &q, &hh);
    if (hh != 0.0) h[k++] = hh;
    for (int i = 1; i < elen; ++i) {
        two_prod(e[i], b, &p1, &p0);
        two_sum(q, p0, &s, &hh);
        if (hh != 0.0) h[k++] = hh;
        two_sum(p1, s, &q, &hh);
        if (hh != 0.0) h[k++] = hh;
    }
    if (q != 0.0 || k == 0) h[k++] = q;
    return k;
}

/* h = e * f (both short). */
static int exp_mul(int elen, const double *e, int flen, const double *f, double *h)
{
    double acc[EXP_MAX], part[EXP_MAX], next[EXP_MAX];
    int n = 0;
    for (int j = 0; j < flen; ++j) {
        int m = scale(elen, e, f[j], part);
        n = exp_sum(n, acc, m, part, next);
        for (int i = 0; i < n; ++i) acc[i] = next[i];
    }
    if (n == 0) {
        h[0] = 0.0;
        return 1;
    }
    for (int i = 0; i < n; ++i) h[i] = acc[i];
    return n;
}

static int exp_sign(int n, const double *e)
{
    for (int i = n - 1; i >= 0; --i) {
        if (e[i] > 0.0) return 1;
        if (e[i] < 0.0) return -1;
    }
    return 0;
}

static void negate(int n, double *e)
{
    for (int i = 0; i < n; ++i) e[i] = -e[i];
}

/* (a1 * b1 - a2 * b2) of 2-component expansions. */
static int minor2(const double *a1, const double *b1, const double *a2, const double *b2, double *h)
{
    double p[16], q[16];
    int np = exp_mul(2, a1, 2, b1, p);
    int nq = exp_mul(2, a2, 2, b2, q);
    negate(nq, q);
    return exp_sum(np, p, nq, q, h);
}

static int orient3d_exact(const double *a, const double *b, const double *c, const double *d)
{
    double ad[3][2], bd[3][2], cd[3][2];
    double m[40], t1[EXP_MAX], t2[EXP_MAX], t3[EXP_MAX], s12[EXP_MAX], s[EXP_MAX];
    int nm, n1, n2, n3, n12, ns;
    for (int i = 0; i < 3; ++i) {
        two_diff(a[i], d[i], &ad[i][1], &ad[i][0]);
        two_diff(b[i], d[i], &bd[i][1], &bd[i][0]);
        two_diff(c[i], d[i], &cd[i][1], &cd[i][0]);
    }
    /* adx (bdy cdz - bdz cdy) + bdx (cdy adz - cdz ady) + cdx (ady bdz - adz bdy) */
    nm = minor2(bd[1], cd[2], bd[2], cd[1], m);
    n1 = exp_mul(nm, m, 2, ad[0], t1);
    nm = minor2(cd[1], ad[2], cd[2], ad[1], m);
    n2 = exp_mul(nm, m, 2, bd[0], t2);
    nm = minor2(ad[1], bd[2], ad[2], bd[1], m);
    n3 = exp_mul(nm, m, 2, cd[0], t3);
    n12 = exp_sum(n1, t1, n2, t2, s12);
    ns = exp_sum(n12, s12, n3, t3, s);
    return exp_sign(ns, s);
}

int mdc__orient3d(const double *a, const double *b, const double *c, const double *d)
{
    double adx = a[0] - d[0], ady = a[1] - d[1], adz = a[2] - d[2];
    double bdx = b[0] - d[0], bdy = b[1] - d[1], bdz = b[2] - d[2];
    double cdx = c[0] - d[0], cdy = c[1] - d[1], cdz = c[2] - d[2];
    double bc = bdy * cdz - bdz * cdy, ca = cdy * adz - cdz * ady, ab = ady * bdz - adz * bdy;
    double det = adx * bc + bdx * ca + cdx * ab;
    double perm = fabs(adx) * (fabs(bdy * cdz) + fabs(bdz * cdy)) +
                  fabs(bdx) * (fabs(cdy * adz) + fabs(cdz * ady)) +
                  fabs(cdx) * (fabs(ady * bdz) + fabs(adz * bdy));
    /* Shewchuk's bound is (7 + 56 eps) eps * perm; a little more here. The
     * analysis needs no underflow, hence the floor on perm. */
    double bound = 1e-15 * perm;
    if (perm > 1e-280 && fabs(det) > bound) return det > 0.0 ? 1 : -1;
    if (perm == 0.0 && adx == 0.0 && ady == 0.0 && adz == 0.0) return 0;
    return orient3d_exact(a, b, c, d);
}

static int orient2d_exact(const double *a, const double *b, const double *c)
{
    double ac[2][2], bc[2][2], h[40];
    two_diff(a[0], c[0], &ac[0][1], &ac[0][0]);
    two_diff(a[1], c[1], &ac[1][1], &ac[1][0]);
    two_diff(b[0], c[0], &bc[0][1], &bc[0][0]);
    two_diff(b[1], c[1], &bc[1][1], &bc[1][0]);
    return exp_sign(minor2(ac[0], bc[1], ac[1], bc[0], h), h);
}

int mdc__orient2d(const double *a, const double *b, const double *c)
{
    double l = (a[0] - c[0]) * (b[1] - c[1]);
    double r = (a[1] - c[1]) * (b[0] - c[0]);
    double det = l - r;
    double perm = fabs(l) + fabs(r);
    if (perm > 1e-290 && fabs(det) > 5e-16 * perm) return det > 0.0 ? 1 : -1;
    return orient2d_exact(a, b, c);
}

/* ---- planar tests ---------------------------------------------------------- */

/* p on the closed segment ab, given that the three are collinear. */
static int on_segment2(const double *a, const double *b, const double *p)
{
    return fmin(a[0], b[0]) <= p[0] && p[0] <= fmax(a[0], b[0]) && fmin(a[1], b[1]) <= p[1] &&
           p[1] <= fmax(a[1], b[1]);
}

/* Closed segments ab and cd of the plane, either possibly a point. */
static int seg_seg2(const double *a, const double *b, const double *c, const double *d)
{
    int o1 = mdc__orient2d(a, b, c), o2 = mdc__orient2d(a, b, d);
    int o3 = mdc__orient2d(c, d, a), o4 = mdc__orient2d(c, d, b);
    if (o1 * o2 < 0 && o3 * o4 < 0) return 1;
    if (o1 == 0 && on_segment2(a, b, c)) return 1;
    if (o2 == 0 && on_segment2(a, b, d)) return 1;
    if (o3 == 0 && on_segment2(c, d, a)) return 1;
    if (o4 == 0 && on_segment2(c, d, b)) return 1;
    return 0;
}

/* p inside the closed triangle abc of positive or negative area. A
 * degenerate abc answers 0; its edges are tested by the caller. */
static int in_tri2(const double *a, const double *b, const double *c, const double *p)
{
    int s1 = mdc__orient2d(a, b, p), s2 = mdc__orient2d(b, c, p), s3 = mdc__orient2d(c, a, p);
    int pos = s1 > 0 || s2 > 0 || s3 > 0, neg = s1 < 0 || s2 < 0 || s3 < 0;
    if (pos && neg) return 0;
    return pos || neg;
}

/* Closed planar triangles (any of them degenerate). */
static int tri_tri2(double t[3][2], double u[3][2])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (seg_seg2(t[i], t[(i + 1) % 3], u[j], u[(j + 1) % 3])) return 1;
    return in_tri2(t[0], t[1], t[2], u[0]) || in_tri2(u[0], u[1], u[2], t[0]);
}

/* Two sets of points known to lie in one plane: triangles (or segments
 * given as (p, q, q)) meet iff their projections meet on all three
 * coordinate planes. */
static int coplanar_meet(const double *p0, const double *p1, const double *p2, const double *q0,
                         const double *q1, const double *q2)
{
    const double *p[3] = {p0, p1, p2}, *q[3] = {q0, q1, q2};
    for (int drop = 0; drop < 3; ++drop) {
        int x = drop == 0 ? 1 : 0, y = drop == 2 ? 1 : 2;
        double t[3][2], u[3][2];
        for (int i = 0; i < 3; ++i) {
            t[i][0] = p[i][x];
            t[i][1] = p[i][y];
            u[i][0] = q[i][x];
            u[i][1] = q[i][y];
        }
        if (!tri_tri2(t, u)) return 0;
    }
    return 1;
}

/* ---- spatial tests --------------------------------------------------------- */

/* Collinear (or coincident) corners: zero exact area in all projections. */
static int degenerate(const double *a, const double *b, const double *c)
{
    double pa[2], pb[2], pc[2];
    for (int drop = 0; drop < 3; ++drop) {
        int x = drop == 0 ? 1 : 0, y = drop == 2 ? 1 : 2;
        pa[0] = a[x], pa[1] = a[y], pb[0] = b[x], pb[1] = b[y], pc[0] = c[x], pc[1] = c[y];
        if (mdc__orient2d(pa, pb, pc) != 0) return 0;
    }
    return 1;
}

/* Closed segment pq against the closed non-degenerate triangle abc. */
static int seg_tri(const double *p, const double *q, const double *a, const double *b, const double *c)
{
    int o1 = mdc__orient3d(a, b, c, p), o2 = mdc__orient3d(a, b, c, q);
    int s1, s2, s3, pos, neg;
    if (o1 * o2 > 0) return 0;
    if (o1 == 0 && o2 == 0) return coplanar_meet(p, q, q, a, b, c);
    /* pq reaches the plane; its line passes inside iff it passes no two
     * edges on opposite sides */
    s1 = mdc__orient3d(p, q, a, b);
    s2 = mdc__orient3d(p, q, b, c);
    s3 = mdc__orient3d(p, q, c, a);
    pos = s1 > 0 || s2 > 0 || s3 > 0;
    neg = s1 < 0 || s2 < 0 || s3 < 0;
    return !(pos && neg);
}

/* Closed segments in space, either possibly a point. */
static int seg_seg3(const double *p, const double *q, const double *r, const double *s)
{
    if (mdc__orient3d(p, q, r, s) != 0) return 0;
    return coplanar_meet(p, q, q, r, s, s);
}

int mdc__tri_tri(const double *p0, const double *p1, const double *p2, const double *q0,
                 const double *q1, const double *q2)
{
    const double *p[3] = {p0, p1, p2}, *q[3] = {q0, q1, q2};
    int dp = degenerate(p0, p1, p2), dq = degenerate(q0, q1, q2);
    if (!dp && !dq) {
        int a0 = mdc__orient3d(p0, p1, p2, q0), a1 = mdc__orient3d(p0, p1, p2, q1),
            a2 = mdc__orient3d(p0, p1, p2, q2);
        int b0, b1, b2;
        if (a0 == a1 && a1 == a2 && a0 != 0) return 0;
        if (a0 == 0 && a1 == 0 && a2 == 0) return coplanar_meet(p0, p1, p2, q0, q1, q2);
        b0 = mdc__orient3d(q0, q1, q2, p0);
        b1 = mdc__orient3d(q0, q1, q2, p1);
        b2 = mdc__orient3d(q0, q1, q2, p2);
        if (b0 == b1 && b1 == b2 && b0 != 0) return 0;
        for (int i = 0; i < 3; ++i)
            if (seg_tri(q[i], q[(i + 1) % 3], p0, p1, p2)) return 1;
        for (int i = 0; i < 3; ++i)
            if (seg_tri(p[i], p[(i + 1) % 3], q0, q1, q2)) return 1;
        return 0;
    }
    if (dp && !dq) {
        for (int i = 0; i < 3; ++i)
            if (seg_tri(p[i], p[(i + 1) % 3], q0, q1, q2)) return 1;
        return 0;
    }
    if (!dp && dq) {
        for (int i = 0; i < 3; ++i)
            if (seg_tri(q[i], q[(i + 1) % 3], p0, p1, p2)) return 1;
        return 0;
    }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (seg_seg3(p[i], p[(i + 1) % 3], q[j], q[(j + 1) % 3])) return 1;
    return 0;
}
