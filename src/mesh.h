/* The mesh model shared by every stage: validated triangles, the maps back
 * to the input, edge adjacency that tolerates non-manifold edges, parts. */
#ifndef MDC_MESH_H
#define MDC_MESH_H

#include "internal.h"

#include <math.h>

typedef struct mdc__part {
    uint64_t triangles, vertices, edges;
    int64_t euler;
    int closed, orientable;
    int64_t genus;
    double area;
} mdc__part;

struct mdc_mesh {
    mdc__alloc alloc;
    mdc_format format;

    size_t nv, nf;          /* after cleanup */
    double *pos;            /* 3 * nv */
    uint32_t *tri;          /* 3 * nf */

    size_t input_nv, input_nf;
    uint32_t *face_map;       /* nf: kept triangle -> input face */
    uint32_t *input_face_map; /* input_nf: input face -> representative kept
                                 triangle or MDC_MESH_NONE */
    uint32_t *vertex_map;     /* input_nv: input vertex -> vertex or NONE */

    /* Edges: edge_v[2e] < edge_v[2e+1]; numbered in order of first use by
     * triangle corners. face_edge[3f+k] is the edge (tri[3f+k], tri[3f+(k+1)%3]).
     * edge_face CSR lists the triangles of each edge in increasing order. */
    size_t ne;
    uint32_t *edge_v;
    uint32_t *face_edge;
    uint32_t *edge_face_off; /* ne + 1 */
    uint32_t *edge_face;     /* 3 * nf */

    /* Vertex -> triangles CSR (triangles in increasing order). */
    uint32_t *vert_face_off; /* nv + 1 */
    uint32_t *vert_face;     /* 3 * nf */

    uint32_t *face_part;     /* nf */
    size_t nparts;
    mdc__part *parts;

    mdc_mesh_stats stats;
};

/* Builds a mesh from arrays the call takes ownership of (they are freed on
 * failure too; on success they may be kept or freed). pos has 3*nv doubles,
 * tri has 3*nf indices. `params` has been completed already (never NULL).
 * Validates indices and coordinates, cleans up when asked, builds the
 * adjacency. */
mdc_status mdc__mesh_build(const mdc__alloc *al, const mdc_mesh_params *params,
                           double *pos, size_t nv, uint32_t *tri, size_t nf,
                           mdc_format format, mdc_mesh **out, mdc_diag *diag);

/* Completes *dst from the caller's params (NULL = defaults). */
mdc_status mdc__mesh_params_resolve(mdc_mesh_params *dst, const mdc_mesh_params *src,
                                    mdc_diag *diag);

/* Whether triangle tv has three distinct vertices: those with a repeated
 * one (kept only when the mesh is not cleaned) have no area and no edge of
 * their own, and the stages leave them out. */
static inline int mdc__tri_distinct(const uint32_t *tv)
{
    return tv[0] != tv[1] && tv[1] != tv[2] && tv[0] != tv[2];
}

/* A frame that maps positions into [-1, 1]^3 without overflow or loss of
 * scale invariance: q = (p - center) * 2^-exp. The power of two is applied
 * with ldexp, never stored as a factor: a mesh a few subnormals wide needs
 * 2^1062, which no double holds. */
typedef struct mdc__frame {
    double center[3];
    int exp;
} mdc__frame;

/* Computes the frame of the bounding box of n points (3 doubles each). */
void mdc__frame_of(const double *pos, size_t n, mdc__frame *fr);

static inline void mdc__frame_apply(const mdc__frame *fr, const double *p, double *q)
{
    q[0] = ldexp(p[0] - fr->center[0], -fr->exp);
    q[1] = ldexp(p[1] - fr->center[1], -fr->exp);
    q[2] = ldexp(p[2] - fr->center[2], -fr->exp);
}

/* A normalized-frame point back in mesh coordinates. */
static inline void mdc__frame_unapply(const mdc__frame *fr, const double *q, double *p)
{
    p[0] = ldexp(q[0], fr->exp) + fr->center[0];
    p[1] = ldexp(q[1], fr->exp) + fr->center[1];
    p[2] = ldexp(q[2], fr->exp) + fr->center[2];
}

/* A normalized-frame length and area in mesh units. */
static inline double mdc__frame_length(const mdc__frame *fr, double x) { return ldexp(x, fr->exp); }
static inline double mdc__frame_area(const mdc__frame *fr, double a) { return ldexp(a, 2 * fr->exp); }

#endif /* MDC_MESH_H */
