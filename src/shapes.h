/* Synthetic shapes: the plain structs and mdc__shape_* stages behind
 * mdc_shape_generate (surfaces of revolution, distance-field scenes, marching
 * tetrahedra, remeshing, subdivision, label cleanup), so that a test can
 * drive each stage directly. */
#ifndef MDC_SHAPES_H
#define MDC_SHAPES_H

#include "internal.h"

/* Topology decisions (lattice signs, flips, collapses, labels) must come out
 * the same on every IEEE-754 platform; a fused multiply-add would change the
 * last bits of the field. GCC does not contract in ISO C mode (-std=c11) and
 * does not know the pragma; clang contracts by default and honours it. */
#if defined(__clang__)
#define MDC__SHAPES_NO_CONTRACT _Pragma("STDC FP_CONTRACT OFF")
#else
#define MDC__SHAPES_NO_CONTRACT
#endif

/* A triangle mesh under construction: 3 doubles per vertex, 3 indices per
 * triangle, counter-clockwise seen from outside. */
typedef struct mdc__tmesh {
    double *pos;
    uint32_t *tri;
    size_t nv, nf;
    size_t capv, capf;
} mdc__tmesh;

void mdc__tmesh_free(const mdc__alloc *al, mdc__tmesh *m);
/* Makes room for nv vertices and nf triangles in total; 0 on failure. */
int mdc__tmesh_reserve(const mdc__alloc *al, mdc__tmesh *m, size_t nv, size_t nf);

/* ---- distance-field scenes ----------------------------------------------- */

typedef enum mdc__prim_kind {
    MDC__PRIM_CAPSULE = 0, /* segment a-b, radius r (a == b: a ball) */
    MDC__PRIM_RBOX = 1,    /* centre a, outer half extents b, corner radius r */
    MDC__PRIM_TORUS = 2,   /* centre a, axis z, major radius b[0], tube r */
    MDC__PRIM_ARC = 3      /* quarter circle centre a, radius b[0], from
                              a + b[0] u to a + b[0] v, tube radius r */
} mdc__prim_kind;

typedef struct mdc__prim {
    mdc__prim_kind kind;
    uint32_t label;  /* ground-truth part */
    double a[3], b[3], u[3], v[3];
    double r;
    double blend;    /* smooth-union radius with the primitives before it */
} mdc__prim;

#define MDC__SCENE_MAX_PRIMS 16

/* A field that is the smooth union of exact signed distances, hence
 * 1-Lipschitz: negative inside, positive outside. */
typedef struct mdc__scene {
    mdc__prim prim[MDC__SCENE_MAX_PRIMS];
    size_t count;
    double lo[3], hi[3]; /* box holding the surface with the blends */
    /* Smallest radius or gap that the lattice must resolve for the surface
     * to keep its topology, and the longest edge that still leaves the
     * thinnest part a tube of at least four edges around. */
    double feature;
    double max_edge;
    int genus;
} mdc__scene;

/* Builds the scene of an implicit shape ("bent", "y", "jack", "table",
 * "animal", "hand", "genus2"); arms is the jack's arm count. Returns 0 for
 * another name. */
int mdc__shape_scene(const char *name, uint32_t arms, mdc__scene *sc);
double mdc__scene_eval(const mdc__scene *sc, const double *p);
/* The part whose primitive is nearest (smallest signed distance); ties go
 * to the earlier primitive, so bodies, listed first, win them. */
uint32_t mdc__scene_label(const mdc__scene *sc, const double *p);
/* Moves p onto the zero set by Newton steps along the gradient. */
void mdc__scene_project(const mdc__scene *sc, double *p);
/* Unit outward normal (normalised gradient) at p. */
void mdc__scene_normal(const mdc__scene *sc, const double *p, double *n);

/* ---- stages --------------------------------------------------------------- */

/* Marching tetrahedra over a body-centred cubic lattice of spacing h
 * covering sc->lo..hi, visiting only blocks the Lipschitz bound cannot rule
 * out. The result is closed, manifold and outward oriented. 0 on failure. */
int mdc__shape_marching_tets(const mdc__alloc *al, const mdc__scene *sc, double h,
                             mdc__tmesh *out);

/* Isotropic remeshing towards edge length L (split, collapse, valence flips,
 * tangential smoothing with projection onto the field), `iterations`
 * rounds. Keeps the topology. 0 on failure. */
int mdc__shape_remesh(const mdc__alloc *al, const mdc__scene *sc, mdc__tmesh *m, double L,
                      int iterations);

/* Splits every triangle into four at its edge midpoints; with sc, the new
 * vertices are projected onto the field. 0 on failure. */
int mdc__shape_subdivide(const mdc__alloc *al, const mdc__scene *sc, mdc__tmesh *m);

/* opp[3f+k]: the half-edge running the other way along edge k of triangle f
 * (the edge from corner k to corner k+1). Returns 0 on allocation failure,
 * -1 when the mesh is not a closed, consistently oriented manifold. */
int mdc__shape_twins(const mdc__alloc *al, const uint32_t *tri, size_t nf, size_t nv,
                     uint32_t *opp);

/* Labels every triangle by mdc__scene_label at its centroid, then makes the
 * labelling a person would draw: lone faces take the label of two agreeing
 * neighbours, and every part is left as one edge-connected region (smaller
 * islands join the neighbour they share most edges with). 0 on failure. */
int mdc__shape_label(const mdc__alloc *al, const mdc__scene *sc, const mdc__tmesh *m,
                     uint32_t *labels);

/* Surfaces of revolution ("capsule", "step", "neck", "dumbbell", "torus"):
 * fills m and labels (allocated here) for about target_faces triangles.
 * Returns 1, 0 on allocation failure, -1 for another name. */
int mdc__shape_revolution(const mdc__alloc *al, const char *name, double target_faces,
                          mdc__tmesh *m, uint32_t **labels);

#endif /* MDC_SHAPES_H */
