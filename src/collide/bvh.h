/* Internal structures of the collision part (paper sec. 7): the node
 * layouts of the three kinds of hierarchy, the bounding-volume helpers of
 * volumes.c, the exact triangle test of tritri.c. This folder includes
 * ../internal.h, ../mesh.h and ../decomp.h only. */
#ifndef MDC_COLLIDE_BVH_H
#define MDC_COLLIDE_BVH_H

#include "../internal.h"
#include "meshdecomp/collide.h"

/* Nodes are stored in preorder: a node's first child is the next node; its
 * second child is node `right`. A leaf has count >= 1 triangles starting at
 * `first` of the BVH's triangle arrays; an inner node has count 0. */

/* An OBB node: orientation (columns are the box axes) and centre relative
 * to the parent box's frame (the root's to the mesh frame), half-sizes.
 * 128 bytes, two cache lines. */
typedef struct mdc__obb_node {
    double R[9];
    double c[3];
    double d[3];
    uint32_t right_or_first;
    uint32_t count;
} mdc__obb_node;

/* A k-DOP node (k/2 = MDC__KDOP_AXES slabs, or 3 for the AABB kind),
 * bounds along unnormalized axes in the mesh frame. */
#define MDC__KDOP_AXES 9
typedef struct mdc__kdop_node {
    double lo[MDC__KDOP_AXES];
    double hi[MDC__KDOP_AXES];
    uint32_t right_or_first;
    uint32_t count;
} mdc__kdop_node;

typedef struct mdc__aabb_node {
    double lo[3];
    double hi[3];
    uint32_t right_or_first;
    uint32_t count;
} mdc__aabb_node;

struct mdc_bvh {
    mdc__alloc alloc;
    mdc_bv_kind kind;
    mdc_bvh_top top;
    size_t ntri;
    size_t nnodes;
    void *nodes_mem;  /* block to free */
    void *nodes;      /* mdc__obb_node, mdc__kdop_node or mdc__aabb_node */
    double *tri;      /* 9 * ntri: the vertices of each triangle in leaf order */
    uint32_t *tri_id; /* ntri: mesh triangle index, leaf order */
    mdc_bvh_stats stats;
};

/* The 9 axes of the 18-DOP, unnormalized: x, y, z, x+y, x-y, x+z, x-z,
 * y+z, y-z. The AABB uses the first three. */
extern const double mdc__kdop_axis[MDC__KDOP_AXES][3];

/* ---- volumes.c ----------------------------------------------------------- */

/* Area-weighted triangle moments (RAPID): weight A, A * centroid, and the
 * six distinct entries of the second moment S (xx, xy, xz, yy, yz, zz). */
typedef struct mdc__moment {
    double A;
    double m[3];
    double s[6];
} mdc__moment;

/* Moments of one triangle; a zero-area triangle gets `min_area` as weight
 * and the plain sum of its vertices' outer products. Returns its area. */
double mdc__tri_moment(const double *p, const double *q, const double *r, double min_area,
                       mdc__moment *out);
void mdc__moment_add(mdc__moment *acc, const mdc__moment *m);
/* The axes (columns of R, the largest-eigenvalue one first) of a moment
 * sum, by cyclic Jacobi; the identity when it does not converge. */
void mdc__moment_axes(const mdc__moment *m, double R[9]);
/* Box with axes R around the given vertices (3 doubles each, `count`
 * points at `pts`): centre c (mesh frame) and half-sizes d, widened by
 * `margin`. */
void mdc__obb_extents(const double R[9], const double *pts, size_t count, double margin,
                      double c[3], double d[3]);
/* RAPID's leaf box of one triangle: longest edge, normal, their cross. */
void mdc__obb_of_triangle(const double *tri9, double margin, double R[9], double c[3],
                          double d[3]);
/* Separating-axis test of box (a) against box (b) whose frame in a's frame
 * is (R, T): nonzero when the boxes overlap or touch. */
int mdc__obb_overlap(const double a[3], const double b[3], const double R[9], const double T[3]);

/* Volume of the polytope {x : lo_i <= axis_i . x <= hi_i} for the first
 * `naxes` (3 or 9) of mdc__kdop_axis. */
double mdc__kdop_volume(const double *lo, const double *hi, int naxes);

/* How a moving k-DOP is re-bounded in the other one's frame: for each axis
 * n_i of the fixed frame, the upper bound of n_i . (R p + T) over the moving
 * DOP is sum_k w[i][k] * h[idx[i][k]] + n_i . T, h being the moving DOP's
 * support values (hi[0..n-1], then -lo[0..n-1]); the lower bound uses the
 * mirrored indices. A nonnegative combination of the DOP's own directions
 * bounds its support from above (it is sublinear), so the bound is
 * conservative. Computed once per query from R. */
#define MDC__REBOUND_TERMS 4
typedef struct mdc__rebound {
    int naxes;
    uint8_t idx[MDC__KDOP_AXES][MDC__REBOUND_TERMS];
    uint8_t nidx[MDC__KDOP_AXES][MDC__REBOUND_TERMS];
    double w[MDC__KDOP_AXES][MDC__REBOUND_TERMS];
    double off[MDC__KDOP_AXES]; /* n_i . T */
} mdc__rebound;
void mdc__rebound_init(mdc__rebound *rb, int naxes, const double R[9], const double T[3]);

/* ---- tritri.c ------------------------------------------------------------ */

/* Exact signs of the usual determinants: orient3d(a,b,c,d) > 0 when d lies
 * below the plane of a, b, c seen counter-clockwise (Shewchuk's sign);
 * orient2d on (x, y) pairs. Adaptive: a floating filter, then exact
 * expansion arithmetic. */
int mdc__orient3d(const double *a, const double *b, const double *c, const double *d);
int mdc__orient2d(const double *a, const double *b, const double *c);
/* Closed triangle-triangle intersection, exact on the given coordinates;
 * any triangle may be degenerate (a segment or a point). */
int mdc__tri_tri(const double *p0, const double *p1, const double *p2, const double *q0,
                 const double *q1, const double *q2);

/* ---- traverse.c ---------------------------------------------------------- */

/* The transform carrying b's mesh frame into a's: R = Ra^T Rb,
 * T = Ra^T (tb - ta); the one the query and a brute-force check share. */
void mdc__relative_xform(const double xa[12], const double xb[12], double R[9], double T[3]);
static inline void mdc__xform_point(const double R[9], const double T[3], const double *p,
                                    double *out)
{
    out[0] = R[0] * p[0] + R[1] * p[1] + R[2] * p[2] + T[0];
    out[1] = R[3] * p[0] + R[4] * p[1] + R[5] * p[2] + T[1];
    out[2] = R[6] * p[0] + R[7] * p[1] + R[8] * p[2] + T[2];
}
/* Checks a 3x4 transform; MDC_OK or the status the query returns. */
mdc_status mdc__check_xform(const double x[12], const char *which, mdc_diag *diag);

#endif /* MDC_COLLIDE_BVH_H */
