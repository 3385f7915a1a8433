/*
 * libmeshdecomp collision - bounding volume hierarchies over a mesh, built
 * top-down or with their top levels taken from a decomposition, and exact
 * collision queries between two of them.
 *
 * This header is part of the stable API (docs/abi.md) and follows the
 * conventions of meshdecomp.h: status codes, mdc_diag, size-first parameter
 * structs filled by an _INIT macro, opaque handles whose _free accepts NULL,
 * results lent as const arrays. docs/collision.md describes the hierarchies
 * and the measurements.
 *
 * Based on: Li, Toon, Tan, Huang, "Decomposing Polygon Meshes for
 * Interactive Applications", I3D 2001, sec. 7 (component-guided top levels);
 * Gottschalk, Lin, Manocha, "OBBTree", SIGGRAPH 1996 (RAPID);
 * Klosowski, Held, Mitchell, Sowizral, Zikan, "Efficient Collision
 * Detection Using Bounding Volume Hierarchies of k-DOPs", IEEE TVCG 1998
 * (QuickCD).
 *
 * Threads: a finished mdc_bvh is immutable. Any number of threads may query
 * the same BVHs at once, each with its own mdc_bvh_result.
 */
#ifndef MESHDECOMP_COLLIDE_H
#define MESHDECOMP_COLLIDE_H

#include "meshdecomp.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mdc_bvh mdc_bvh;

/* The bounding volume of every node. */
typedef enum mdc_bv_kind {
    MDC_BV_OBB = 0,    /* oriented boxes, fitted and split as RAPID does */
    MDC_BV_KDOP18 = 1, /* 18-DOPs (axes x, y, z, x+-y, x+-z, y+-z), QuickCD */
    MDC_BV_AABB = 2    /* axis-aligned boxes, built as the 18-DOPs */
} mdc_bv_kind;

/* Where the top levels come from. */
typedef enum mdc_bvh_top {
    MDC_BVH_TOP_DOWN = 0,   /* the whole tree top-down from the mesh alone */
    MDC_BVH_COMPONENTS = 1  /* one volume per component of a decomposition;
                               the pair with the smallest joint volume is
                               joined until one root is left (sec. 7);
                               top-down below each component */
} mdc_bvh_top;

typedef struct mdc_bvh_params {
    size_t struct_size;             /* sizeof(mdc_bvh_params) */
    const mdc_allocator *allocator; /* NULL: the mesh's allocator */
    mdc_bv_kind kind;               /* default MDC_BV_OBB */
    mdc_bvh_top top;                /* default MDC_BVH_TOP_DOWN */
    uint32_t leaf_size;             /* most triangles in a leaf, 1 .. 64;
                                       default 1 (as RAPID and QuickCD) */
} mdc_bvh_params;

/* Fills *params with the defaults and sets struct_size. Use the macro. */
MDC_API void mdc_bvh_params_init(mdc_bvh_params *params, size_t struct_size);
#define MDC_BVH_PARAMS_INIT(p) mdc_bvh_params_init((p), sizeof(mdc_bvh_params))

/* Builds a hierarchy over the triangles of `mesh` (the kept triangles,
 * mdc_mesh_triangles' order; contacts name them by that index). The BVH
 * copies what it needs: the mesh and decomposition may be freed after.
 *  decomp: NULL, or a decomposition of this same mesh; needed (and only
 *          read) when params->top is MDC_BVH_COMPONENTS.
 * Fails with MDC_ERROR_INVALID_ARGUMENT (NULL mesh or out, an unknown kind
 * or top, leaf_size out of range, MDC_BVH_COMPONENTS without a
 * decomposition, a decomposition of another mesh or one stopped before its
 * components), MDC_ERROR_STRUCT_SIZE (params), MDC_ERROR_EMPTY_MESH (no
 * triangles), MDC_ERROR_UNSUPPORTED (a coordinate beyond 1e100 in
 * magnitude, where the exact tests could overflow), MDC_ERROR_LIMIT_EXCEEDED
 * (2^30 triangles or more) or MDC_ERROR_OUT_OF_MEMORY. Sets *out only on
 * success. */
MDC_API mdc_status mdc_bvh_build(const mdc_mesh *mesh, const mdc_decomp *decomp,
                                 const mdc_bvh_params *params, mdc_bvh **out,
                                 mdc_diag *diag);

/* Frees a BVH. Accepts NULL. */
MDC_API void mdc_bvh_free(mdc_bvh *bvh);

typedef struct mdc_bvh_stats {
    size_t struct_size;   /* set by the caller: sizeof */
    mdc_bv_kind kind;
    mdc_bvh_top top;
    uint64_t triangles;   /* triangles the tree holds */
    uint64_t nodes;       /* all nodes, leaves included */
    uint64_t leaves;
    uint32_t depth;       /* edges on the longest root-to-leaf path */
    uint64_t components;  /* component subtrees (0 for top-down) */
    uint64_t top_nodes;   /* nodes above the component subtrees */
    /* Sum of all nodes' volumes, in the mesh's units cubed: boxes' volumes
     * for OBB and AABB, the true polytope volume for the 18-DOP. */
    double volume_sum;
    double root_volume;
} mdc_bvh_stats;

/* Fills *stats. For the 18-DOP the volume sum is computed here, a
 * half-space intersection per node (about 10 us each): call it once, not
 * per query. Fails with MDC_ERROR_INVALID_ARGUMENT (NULL) or
 * MDC_ERROR_STRUCT_SIZE (stats->struct_size unknown). */
MDC_API mdc_status mdc_bvh_get_stats(const mdc_bvh *bvh, mdc_bvh_stats *stats);

/* ------------------------------------------------------------------------ */
/* Queries. */

typedef enum mdc_collide_mode {
    MDC_COLLIDE_FIRST = 0, /* stop at the first intersecting triangle pair */
    MDC_COLLIDE_ALL = 1    /* every intersecting triangle pair */
} mdc_collide_mode;

/* One intersecting pair: a triangle of the first BVH, one of the second. */
typedef struct mdc_bvh_contact {
    uint32_t tri_a;
    uint32_t tri_b;
} mdc_bvh_contact;

/* A caller-owned, reusable result buffer. It holds the contacts of the last
 * query and the scratch the traversal needs; it grows through its allocator
 * and never shrinks, so that repeated queries allocate nothing once it is
 * large enough. One buffer serves one query at a time. */
typedef struct mdc_bvh_result mdc_bvh_result;

/* Creates an empty result buffer. allocator NULL: the C library's. Fails
 * with MDC_ERROR_INVALID_ARGUMENT (NULL out, an allocator lacking a
 * function) or MDC_ERROR_OUT_OF_MEMORY. */
MDC_API mdc_status mdc_bvh_result_create(const mdc_allocator *allocator,
                                         mdc_bvh_result **out);

/* Frees a result buffer. Accepts NULL. */
MDC_API void mdc_bvh_result_free(mdc_bvh_result *result);

/* The contacts of the last successful query, in traversal order (the same
 * for the same input, on every run); *count gets their number (0 or 1 in
 * first-contact mode). Valid until the next query or free. */
MDC_API const mdc_bvh_contact *mdc_bvh_result_contacts(const mdc_bvh_result *result,
                                                       size_t *count);

/* Bounding-volume tests and triangle-pair tests the last query made. */
MDC_API void mdc_bvh_result_tests(const mdc_bvh_result *result, uint64_t *bv_tests,
                                  uint64_t *leaf_tests);

/* Tests the triangles of `a`, placed by `xform_a`, against those of `b`,
 * placed by `xform_b`. A transform is 12 doubles, row-major [R | t]: it maps
 * a mesh point p to R p + t. R must be a rotation: orthonormal to 1e-6 with
 * determinant +1. a and b must be of the same kind and may be the same BVH.
 * The triangle test is closed (touching counts) and exact on the
 * coordinates it is given: b's vertices carried into a's frame by the
 * relative transform, rounded once; coplanar and degenerate triangles are
 * handled. Returns MDC_OK with the contacts in `result` (the previous ones
 * are dropped), or fails with MDC_ERROR_INVALID_ARGUMENT (NULL argument,
 * unknown mode, BVHs of different kinds, a matrix that is not a rotation),
 * MDC_ERROR_NON_FINITE (NaN or infinity in a transform),
 * MDC_ERROR_UNSUPPORTED (a translation beyond 1e100 in magnitude) or
 * MDC_ERROR_OUT_OF_MEMORY (the buffer could not grow; it then holds no
 * contacts). Reads the BVHs only. */
MDC_API mdc_status mdc_bvh_collide(const mdc_bvh *a, const double xform_a[12],
                                   const mdc_bvh *b, const double xform_b[12],
                                   mdc_collide_mode mode, mdc_bvh_result *result,
                                   mdc_diag *diag);

#ifdef __cplusplus
}
#endif

#endif /* MESHDECOMP_COLLIDE_H */
