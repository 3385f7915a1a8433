/* Bounding volumes of the collision hierarchies (paper sec. 7): RAPID's
 * oriented boxes (area-weighted moments, Jacobi axes, the 15-axis
 * separating test), the 18-DOP's true polytope volume, and the cheap
 * conservative re-bounding of a moving k-DOP in the other one's frame.
 *
 * Based on: Gottschalk, Lin, Manocha, "OBBTree: A Hierarchical Structure
 * for Rapid Interference Detection", SIGGRAPH 1996; Klosowski et al.,
 * "Efficient Collision Detection Using Bounding Volume Hierarchies of
 * k-DOPs", IEEE TVCG 4(1), 1998. */
#include "bvh.h"

#include <math.h>
#include <string.h>

const double mdc__kdop_axis[MDC__KDOP_AXES][3] = {
    {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {1, -1, 0}, {1, 0, 1}, {1, 0, -1}, {0, 1, 1}, {0, 1, -1},
};

/* ---- moments and axes ------------------------------------------------------ */

double mdc__tri_moment(const double *p, const double *q, const double *r, double min_area,
                       mdc__moment *out)
{
    double area = mdc__tri_area(p, q, r);
    double m[3];
    for (int i = 0; i < 3; ++i) m[i] = (p[i] + q[i] + r[i]) / 3.0;
    if (area > 0.0 && isfinite(area)) {
        double f = area / 12.0;
        int k = 0;
        out->A = area;
        for (int i = 0; i < 3; ++i) {
            out->m[i] = area * m[i];
            for (int j = i; j < 3; ++j)
                out->s[k++] = f * (9.0 * m[i] * m[j] + p[i] * p[j] + q[i] * q[j] + r[i] * r[j]);
        }
    } else {
        /* RAPID's rule for a zero-area triangle: the smallest non-zero area
         * as its weight, the plain sum of outer products */
        int k = 0;
        out->A = min_area;
        for (int i = 0; i < 3; ++i) {
            out->m[i] = min_area * m[i];
            for (int j = i; j < 3; ++j) out->s[k++] = p[i] * p[j] + q[i] * q[j] + r[i] * r[j];
        }
        area = 0.0;
    }
    return area;
}

void mdc__moment_add(mdc__moment *acc, const mdc__moment *m)
{
    acc->A += m->A;
    for (int i = 0; i < 3; ++i) acc->m[i] += m->m[i];
    for (int i = 0; i < 6; ++i) acc->s[i] += m->s[i];
}

/* Cyclic Jacobi on a symmetric 3x3; v gets the eigenvectors as columns.
 * Returns 0 when 30 sweeps do not reach a diagonal matrix. */
static int jacobi3(double a[3][3], double v[3][3])
{
    memset(v, 0, 9 * sizeof(double));
    v[0][0] = v[1][1] = v[2][2] = 1.0;
    for (int sweep = 0; sweep < 30; ++sweep) {
        double diag = fmax(fabs(a[0][0]), fmax(fabs(a[1][1]), fabs(a[2][2])));
        double off = fabs(a[0][1]) + fabs(a[0][2]) + fabs(a[1][2]);
        if (off == 0.0 || off <= 1e-15 * diag) return 1;
        for (int p = 0; p < 2; ++p)
            for (int q = p + 1; q < 3; ++q) {
                double apq = a[p][q], theta, t, c, s;
                if (apq == 0.0) continue;
                theta = (a[q][q] - a[p][p]) / (2.0 * apq);
                if (fabs(theta) > 1e150)
                    t = 0.5 / theta;
                else
                    t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                c = 1.0 / sqrt(t * t + 1.0);
                s = t * c;
                /* a = J^T a J, v = v J, with J the rotation in plane (p, q) */
                for (int k = 0; k < 3; ++k) {
                    double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 3; ++k) {
                    double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for (int k = 0; k < 3; ++k) {
                    double vkp = v[k][p], vkq = v[k][q];
                    v[k][p] = c * vkp - s * vkq;
                    v[k][q] = s * vkp + c * vkq;
                }
            }
    }
    return 0;
}

static void identity(double R[9])
{
    memset(R, 0, 9 * sizeof(double));
    R[0] = R[4] = R[8] = 1.0;
}

void mdc__moment_axes(const mdc__moment *m, double R[9])
{
    double c[3][3], v[3][3];
    int k = 0, big = 0;
    if (!(m->A > 0.0)) {
        identity(R);
        return;
    }
    for (int i = 0; i < 3; ++i)
        for (int j = i; j < 3; ++j) {
            c[i][j] = c[j][i] = m->s[k] - m->m[i] * m->m[j] / m->A;
            ++k;
        }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (!isfinite(c[i][j])) {
                identity(R);
                return;
            }
    if (!jacobi3(c, v)) {
        identity(R);
        return;
    }
    /* only the largest-eigenvalue axis moves to column 0, as RAPID does */
    for (int i = 1; i < 3; ++i)
        if (c[i][i] > c[big][big]) big = i;
    for (int r = 0; r < 3; ++r) {
        double col[3] = {v[r][0], v[r][1], v[r][2]};
        if (big != 0) {
            double t = col[0];
            col[0] = col[big];
            col[big] = t;
        }
        R[3 * r + 0] = col[0];
        R[3 * r + 1] = col[1];
        R[3 * r + 2] = col[2];
    }
}

void mdc__obb_extents(const double R[9], const double *pts, size_t count, double margin,
                      double c[3], double d[3])
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    double mid[3];
    for (size_t k = 0; k < count; ++k) {
        const double *p = pts + 3 * k;
        for (int i = 0; i < 3; ++i) {
            double s = R[i] * p[0] + R[3 + i] * p[1] + R[6 + i] * p[2];
            if (s < lo[i]) lo[i] = s;
            if (s > hi[i]) hi[i] = s;
        }
    }
    for (int i = 0; i < 3; ++i) {
        mid[i] = 0.5 * (lo[i] + hi[i]);
        d[i] = 0.5 * (hi[i] - lo[i]) + margin;
    }
    for (int r = 0; r < 3; ++r) c[r] = R[3 * r] * mid[0] + R[3 * r + 1] * mid[1] + R[3 * r + 2] * mid[2];
}

static double norm3(const double *v)
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

void mdc__obb_of_triangle(const double *tri9, double margin, double R[9], double c[3], double d[3])
{
    const double *p = tri9, *q = tri9 + 3, *r = tri9 + 6;
    double e[3][3], len[3], a0[3], a1[3], a2[3], nl;
    int big = 0;
    for (int i = 0; i < 3; ++i) {
        e[0][i] = q[i] - p[i];
        e[1][i] = r[i] - q[i];
        e[2][i] = p[i] - r[i];
    }
    for (int k = 0; k < 3; ++k) len[k] = norm3(e[k]);
    for (int k = 1; k < 3; ++k)
        if (len[k] > len[big]) big = k;
    a2[0] = e[0][1] * e[1][2] - e[0][2] * e[1][1];
    a2[1] = e[0][2] * e[1][0] - e[0][0] * e[1][2];
    a2[2] = e[0][0] * e[1][1] - e[0][1] * e[1][0];
    nl = norm3(a2);
    if (!(len[big] > 0.0) || !isfinite(len[big])) {
        /* all three corners at one point: the axes of the frame */
        identity(R);
        mdc__obb_extents(R, tri9, 3, margin, c, d);
        return;
    }
    for (int i = 0; i < 3; ++i) a0[i] = e[big][i] / len[big];
    if (!(nl > 1e-12 * len[big] * len[big]) || !isfinite(nl)) {
        /* (nearly) collinear corners: the rounded normal means nothing; any
         * axes orthogonal to the longest edge */
        double t[3] = {0, 0, 0};
        int k = fabs(a0[0]) <= fabs(a0[1]) ? (fabs(a0[0]) <= fabs(a0[2]) ? 0 : 2) : (fabs(a0[1]) <= fabs(a0[2]) ? 1 : 2);
        t[k] = 1.0;
        a2[0] = a0[1] * t[2] - a0[2] * t[1];
        a2[1] = a0[2] * t[0] - a0[0] * t[2];
        a2[2] = a0[0] * t[1] - a0[1] * t[0];
        nl = norm3(a2);
    }
    {
        /* exactly orthogonal to a0 up to rounding, whatever the cross
         * product's cancellation */
        double dp = a2[0] * a0[0] + a2[1] * a0[1] + a2[2] * a0[2];
        for (int i = 0; i < 3; ++i) a2[i] -= dp * a0[i];
        nl = norm3(a2);
    }
    for (int i = 0; i < 3; ++i) a2[i] /= nl;
    a1[0] = a2[1] * a0[2] - a2[2] * a0[1];
    a1[1] = a2[2] * a0[0] - a2[0] * a0[2];
    a1[2] = a2[0] * a0[1] - a2[1] * a0[0];
    for (int rr = 0; rr < 3; ++rr) {
        R[3 * rr + 0] = a0[rr];
        R[3 * rr + 1] = a1[rr];
        R[3 * rr + 2] = a2[rr];
    }
    mdc__obb_extents(R, tri9, 3, margin, c, d);
}

/* ---- the separating axis test ---------------------------------------------- */

int mdc__obb_overlap(const double a[3], const double b[3], const double R[9], const double T[3])
{
    /* |R| + eps guards the edge-edge axes of nearly parallel edges, whose
     * cross products round to nothing (RAPID's 1e-6) */
    const double eps = 1e-6;
    double A[9], t, s;
    for (int i = 0; i < 9; ++i) A[i] = fabs(R[i]) + eps;
#define Rm(i, j) R[3 * (i) + (j)]
#define Am(i, j) A[3 * (i) + (j)]
    /* A0, B0, A1, A2, B1, B2 (RAPID's order) */
    if (fabs(T[0]) > a[0] + b[0] * Am(0, 0) + b[1] * Am(0, 1) + b[2] * Am(0, 2)) return 0;
    s = T[0] * Rm(0, 0) + T[1] * Rm(1, 0) + T[2] * Rm(2, 0);
    if (fabs(s) > b[0] + a[0] * Am(0, 0) + a[1] * Am(1, 0) + a[2] * Am(2, 0)) return 0;
    if (fabs(T[1]) > a[1] + b[0] * Am(1, 0) + b[1] * Am(1, 1) + b[2] * Am(1, 2)) return 0;
    if (fabs(T[2]) > a[2] + b[0] * Am(2, 0) + b[1] * Am(2, 1) + b[2] * Am(2, 2)) return 0;
    s = T[0] * Rm(0, 1) + T[1] * Rm(1, 1) + T[2] * Rm(2, 1);
    if (fabs(s) > b[1] + a[0] * Am(0, 1) + a[1] * Am(1, 1) + a[2] * Am(2, 1)) return 0;
    s = T[0] * Rm(0, 2) + T[1] * Rm(1, 2) + T[2] * Rm(2, 2);
    if (fabs(s) > b[2] + a[0] * Am(0, 2) + a[1] * Am(1, 2) + a[2] * Am(2, 2)) return 0;
    /* A_i x B_j, (i, i1, i2) and (j, j1, j2) cyclic */
    for (int i = 0; i < 3; ++i) {
        int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
        for (int j = 0; j < 3; ++j) {
            int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            t = T[i2] * Rm(i1, j) - T[i1] * Rm(i2, j);
            if (fabs(t) > a[i1] * Am(i2, j) + a[i2] * Am(i1, j) + b[j1] * Am(i, j2) + b[j2] * Am(i, j1))
                return 0;
        }
    }
#undef Rm
#undef Am
    return 1;
}

/* ---- k-DOP volume ---------------------------------------------------------- */

#define POLY_MAX 32

/* Clips the convex polygon (n points) to m . x <= e. */
static int clip(double (*pts)[3], int n, const double *m, double e, double (*out)[3])
{
    int k = 0;
    for (int i = 0; i < n; ++i) {
        const double *u = pts[i], *v = pts[(i + 1) % n];
        double du = m[0] * u[0] + m[1] * u[1] + m[2] * u[2] - e;
        double dv = m[0] * v[0] + m[1] * v[1] + m[2] * v[2] - e;
        if (du <= 0.0 && k < POLY_MAX) memcpy(out[k++], u, sizeof out[0]);
        if ((du < 0.0 && dv > 0.0) || (du > 0.0 && dv < 0.0)) {
            double t = du / (du - dv);
            if (k < POLY_MAX)
                for (int j = 0; j < 3; ++j) out[k][j] = u[j] + t * (v[j] - u[j]);
            if (k < POLY_MAX) ++k;
        }
    }
    return k;
}

double mdc__kdop_volume(const double *lo, const double *hi, int naxes)
{
    double ref[3], span = 0.0, vol = 0.0;
    double m[2 * MDC__KDOP_AXES][3], e[2 * MDC__KDOP_AXES];
    int np = 2 * naxes;
    for (int i = 0; i < 3; ++i) {
        if (!(hi[i] >= lo[i])) return 0.0;
        ref[i] = 0.5 * (lo[i] + hi[i]);
        span = fmax(span, hi[i] - lo[i]);
    }
    if (naxes == 3) return (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
    /* planes m . x <= e around ref */
    for (int i = 0; i < naxes; ++i) {
        const double *n = mdc__kdop_axis[i];
        double nr = n[0] * ref[0] + n[1] * ref[1] + n[2] * ref[2];
        for (int j = 0; j < 3; ++j) {
            m[i][j] = n[j];
            m[naxes + i][j] = -n[j];
        }
        e[i] = hi[i] - nr;
        e[naxes + i] = -(lo[i] - nr);
        if (!(hi[i] >= lo[i])) return 0.0;
    }
    if (!(span > 0.0)) return 0.0;
    for (int f = 0; f < np; ++f) {
        double poly[2][POLY_MAX][3], len = norm3(m[f]), nrm[3], u[3], v[3], p0[3], L = 4.0 * span;
        double area[3] = {0, 0, 0}, a;
        int n = 4, cur = 0;
        for (int j = 0; j < 3; ++j) nrm[j] = m[f][j] / len;
        /* an in-plane basis */
        if (fabs(nrm[0]) < 0.6) {
            u[0] = 0, u[1] = nrm[2], u[2] = -nrm[1];
        } else {
            u[0] = -nrm[2], u[1] = 0, u[2] = nrm[0];
        }
        a = norm3(u);
        for (int j = 0; j < 3; ++j) u[j] /= a;
        v[0] = nrm[1] * u[2] - nrm[2] * u[1];
        v[1] = nrm[2] * u[0] - nrm[0] * u[2];
        v[2] = nrm[0] * u[1] - nrm[1] * u[0];
        for (int j = 0; j < 3; ++j) p0[j] = nrm[j] * (e[f] / len);
        for (int j = 0; j < 3; ++j) {
            poly[0][0][j] = p0[j] + L * (u[j] + v[j]);
            poly[0][1][j] = p0[j] + L * (-u[j] + v[j]);
            poly[0][2][j] = p0[j] + L * (-u[j] - v[j]);
            poly[0][3][j] = p0[j] + L * (u[j] - v[j]);
        }
        for (int g = 0; g < np && n > 0; ++g) {
            if (g == f) continue;
            n = clip(poly[cur], n, m[g], e[g], poly[1 - cur]);
            cur = 1 - cur;
        }
        if (n < 3) continue;
        for (int i = 1; i + 1 < n; ++i) {
            double *o = poly[cur][0], *b = poly[cur][i], *c = poly[cur][i + 1];
            double x[3] = {b[0] - o[0], b[1] - o[1], b[2] - o[2]};
            double y[3] = {c[0] - o[0], c[1] - o[1], c[2] - o[2]};
            area[0] += x[1] * y[2] - x[2] * y[1];
            area[1] += x[2] * y[0] - x[0] * y[2];
            area[2] += x[0] * y[1] - x[1] * y[0];
        }
        vol += 0.5 * norm3(area) * (e[f] / len) / 3.0;
    }
    return vol > 0.0 ? vol : 0.0;
}

/* ---- re-bounding a moving k-DOP -------------------------------------------- */

/* Index of direction s_i e_i + s_j e_j (i < j) among the 2 * 9 support
 * directions (axis k as k, its opposite as 9 + k). */
static int diag_index(int i, int si, int j, int sj)
{
    int pair = (i == 0 && j == 1) ? 0 : (i == 0 ? 1 : 2);
    int base = 3 + 2 * pair;
    int axis = (si == sj) ? base : base + 1;
    return si > 0 ? axis : MDC__KDOP_AXES + axis;
}

static int axis_index(int i, int s)
{
    return s > 0 ? i : MDC__KDOP_AXES + i;
}

static void decompose_dir(int naxes, const double u[3], uint8_t idx[MDC__REBOUND_TERMS],
                          double w[MDC__REBOUND_TERMS])
{
    int s[3], o[3] = {0, 1, 2};
    double a[3];
    for (int i = 0; i < 3; ++i) {
        s[i] = u[i] >= 0.0 ? 1 : -1;
        a[i] = fabs(u[i]);
    }
    if (naxes == 3) {
        /* the box: sum of |u_i| times the support along +-e_i; the indices
         * of the 3-axis kind use 3 for the opposite */
        for (int i = 0; i < 3; ++i) {
            idx[i] = (uint8_t)(s[i] > 0 ? i : 3 + i);
            w[i] = a[i];
        }
        idx[3] = 0;
        w[3] = 0.0;
        return;
    }
    /* sort the components by size: a[o0] >= a[o1] >= a[o2] */
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2 - i; ++j)
            if (a[o[j]] < a[o[j + 1]]) {
                int t = o[j];
                o[j] = o[j + 1];
                o[j + 1] = t;
            }
    {
        int p = o[0], q = o[1], r = o[2];
        double A = a[p], B = a[q], C = a[r];
        /* u = (A-B) s_p e_p + (B-C)(s_p e_p + s_q e_q) + C (s_p e_p + s_q e_q + s_r e_r),
         * the last written as half the sum of the three diagonals */
        idx[0] = (uint8_t)axis_index(p, s[p]);
        w[0] = A - B;
        idx[1] = (uint8_t)(p < q ? diag_index(p, s[p], q, s[q]) : diag_index(q, s[q], p, s[p]));
        w[1] = (B - C) + 0.5 * C;
        idx[2] = (uint8_t)(p < r ? diag_index(p, s[p], r, s[r]) : diag_index(r, s[r], p, s[p]));
        w[2] = 0.5 * C;
        idx[3] = (uint8_t)(q < r ? diag_index(q, s[q], r, s[r]) : diag_index(r, s[r], q, s[q]));
        w[3] = 0.5 * C;
    }
}

void mdc__rebound_init(mdc__rebound *rb, int naxes, const double R[9], const double T[3])
{
    rb->naxes = naxes;
    for (int i = 0; i < naxes; ++i) {
        const double *n = mdc__kdop_axis[i];
        double u[3], mu[3];
        /* u = R^T n: the fixed axis seen in the moving frame */
        for (int j = 0; j < 3; ++j) {
            u[j] = R[j] * n[0] + R[3 + j] * n[1] + R[6 + j] * n[2];
            mu[j] = -u[j];
        }
        decompose_dir(naxes, u, rb->idx[i], rb->w[i]);
        {
            double w2[MDC__REBOUND_TERMS];
            decompose_dir(naxes, mu, rb->nidx[i], w2);
            /* the decomposition of -u mirrors that of u: same weights */
            (void)w2;
        }
        rb->off[i] = n[0] * T[0] + n[1] * T[1] + n[2] * T[2];
    }
}
