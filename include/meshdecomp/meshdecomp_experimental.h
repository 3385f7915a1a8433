/*
 * libmeshdecomp experimental API: stage-by-stage access to the pipeline,
 * synthetic shapes with ground truth, and a software renderer.
 *
 * Unlike meshdecomp.h, what is declared here may change between minor
 * versions (see docs/abi.md). The conventions of meshdecomp.h apply.
 */
#ifndef MESHDECOMP_EXPERIMENTAL_H
#define MESHDECOMP_EXPERIMENTAL_H

#include "meshdecomp.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ======================================================================== */
/* Mesh adjacency                                                            */

/* Number of undirected edges of the mesh. */
MDC_API size_t mdc_mesh_edge_count(const mdc_mesh *mesh);
/* 2 * edge_count vertex indices, the smaller first. */
MDC_API const uint32_t *mdc_mesh_edges(const mdc_mesh *mesh);
/* The triangles of each edge, CSR over edges (increasing triangle order). */
MDC_API const uint32_t *mdc_mesh_edge_triangles(const mdc_mesh *mesh,
                                                const uint32_t **offsets);
/* 3 * triangle_count edge indices: edge k of triangle t joins corners k
 * and (k + 1) % 3. */
MDC_API const uint32_t *mdc_mesh_triangle_edges(const mdc_mesh *mesh);

/* ======================================================================== */
/* Skeleton (paper sec. 4 and 5): available once MDC_STAGE_CONTRACT has run. */

typedef enum mdc_skeleton_edge_kind {
    MDC_SKELETON_EDGE_SKELETAL = 0, /* an edge left with no triangle */
    MDC_SKELETON_EDGE_VIRTUAL = 1   /* joins a moved vertex to where it was */
} mdc_skeleton_edge_kind;

/* Skeleton vertices: the frozen endpoints of skeletal and virtual edges. */
MDC_API size_t mdc_skeleton_vertex_count(const mdc_decomp *decomp);
/* 3 * vertex_count doubles, in the mesh's coordinates. */
MDC_API const double *mdc_skeleton_positions(const mdc_decomp *decomp);
/* Skeletal and virtual edges; skeletal edges first, each group in the
 * order contraction created them. */
MDC_API size_t mdc_skeleton_edge_count(const mdc_decomp *decomp);
/* 2 * edge_count skeleton vertex indices. */
MDC_API const uint32_t *mdc_skeleton_edges(const mdc_decomp *decomp);
/* edge_count kinds (mdc_skeleton_edge_kind as uint8_t). */
MDC_API const uint8_t *mdc_skeleton_edge_kinds(const mdc_decomp *decomp);
/* The associated triangle list of each edge as INPUT face indices, CSR over
 * edges, increasing within an edge. Virtual edges have empty ATLs. Every
 * kept triangle lies in exactly one ATL. */
MDC_API const uint32_t *mdc_skeleton_atl(const mdc_decomp *decomp,
                                         const uint32_t **offsets);
/* edge_count flags: 1 when the edge belongs to the skeletal tree (the
 * minimum spanning forest, cost 1/|ATL|, virtual edges costing more than
 * any skeletal edge). Available once MDC_STAGE_TREE has run. */
MDC_API const uint8_t *mdc_skeleton_tree_edges(const mdc_decomp *decomp);
/* vertex_count entries: the mesh part each skeleton vertex belongs to. */
MDC_API const uint32_t *mdc_skeleton_vertex_parts(const mdc_decomp *decomp);

/* ======================================================================== */
/* Branches (paper sec. 5): available once MDC_STAGE_BRANCHES has run.       */

typedef struct mdc_branch_info {
    size_t struct_size;   /* set by the caller: sizeof */
    uint32_t leaf;        /* skeleton vertex the branch starts at */
    uint32_t end;         /* skeleton vertex it ends at (a junction, or the
                             other leaf when the tree is a path) */
    uint32_t edge_count;
    uint32_t part;        /* mesh part */
    uint32_t round;       /* peeling round; 0 for the first */
    double weight;        /* surface area of the union of its edges' ATLs */
    double length;        /* sum of its edge lengths */
} mdc_branch_info;

/* Branches in peeling order: branch 0 is swept first. */
MDC_API size_t mdc_decomp_branch_count(const mdc_decomp *decomp);
MDC_API mdc_status mdc_decomp_get_branch(const mdc_decomp *decomp, size_t branch,
                                         mdc_branch_info *info);
/* Skeleton edges of each branch from its leaf on, CSR over branches. */
MDC_API const uint32_t *mdc_decomp_branch_edges(const mdc_decomp *decomp,
                                                const uint32_t **offsets);
/* Skeleton vertices of each branch from its leaf on (edge_count + 1 per
 * branch), CSR over branches. */
MDC_API const uint32_t *mdc_decomp_branch_vertices(const mdc_decomp *decomp,
                                                   const uint32_t **offsets);

/* ======================================================================== */
/* Sweep diagnostics (paper sec. 6): available once MDC_STAGE_SWEEP has run. */

typedef struct mdc_sweep_sample {
    double t;          /* arc length of the plane's reference point path */
    double f;          /* F(t): perimeter or area of the cross-section */
    double f_smooth;   /* F after smoothing */
    uint32_t h;        /* H(t): number of loops of the cross-section */
    uint32_t critical; /* nonzero at a critical point: 1 geometry, 2 topology */
    double point[3];   /* reference point of the plane */
    double normal[3];  /* plane normal */
} mdc_sweep_sample;

/* The samples of one branch's sweep (in peeling order, like the branches).
 * *count receives the number of samples; NULL when the branch was not
 * swept. */
MDC_API const mdc_sweep_sample *mdc_decomp_sweep_samples(const mdc_decomp *decomp,
                                                          size_t branch,
                                                          size_t *count);

/* ======================================================================== */
/* Synthetic shapes with ground-truth part labels                            */
/* (section owned by src/shapes.c)                                           */

/* ======================================================================== */
/* Software renderer and PNG writer                                          */
/* (section owned by src/render.c and src/png.c)                             */

#ifdef __cplusplus
}
#endif

#endif /* MESHDECOMP_EXPERIMENTAL_H */
