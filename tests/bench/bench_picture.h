/* The picture `meshdecomp MESH --render OUT.png` draws, for the render and
 * PNG benchmarks: the mesh decomposed with the default parameters, coloured
 * by component with recoloured labels, supersample 3, outlines, smooth
 * shading, the automatic view (examples/support/picture.c sets the same
 * parameters). */
#ifndef MDC_BENCH_PICTURE_H
#define MDC_BENCH_PICTURE_H

#include "bench_common.h"

/* Processor time of this process in seconds: the figures of these two
 * benchmarks are medians of it rather than of wall time, which on a shared
 * machine also counts the time other programs hold the cores. */
static inline double bench_cpu_now(void) { return (double)clock() / CLOCKS_PER_SEC; }

typedef struct bench_picture {
    mdc_mesh *mesh;
    mdc_decomp *decomp;
    uint32_t *labels; /* per kept triangle */
    mdc_render_params params;
    double decompose_seconds;
} bench_picture;

/* Loads and decomposes `what` (bench_mesh's syntax) and fills the render
 * parameters for a width x height picture; 0 on failure. */
static inline int bench_picture_load(bench_picture *bp, const char *what, uint32_t width,
                                     uint32_t height, char *label, size_t label_size)
{
    mdc_diag d;
    size_t nf;
    const uint32_t *face_labels, *map;
    double t0;
    memset(bp, 0, sizeof *bp);
    bp->mesh = bench_mesh(what, label, label_size);
    if (!bp->mesh) return 0;
    t0 = bench_now();
    if (mdc_decompose(bp->mesh, NULL, &bp->decomp, &d) != MDC_OK) {
        fprintf(stderr, "%s: %s\n", what, d.message);
        return 0;
    }
    bp->decompose_seconds = bench_now() - t0;
    nf = mdc_mesh_triangle_count(bp->mesh);
    face_labels = mdc_decomp_face_labels(bp->decomp);
    map = mdc_mesh_face_map(bp->mesh);
    bp->labels = (uint32_t *)malloc((nf ? nf : 1) * sizeof *bp->labels);
    if (!bp->labels) return 0;
    for (size_t t = 0; t < nf; ++t) bp->labels[t] = face_labels[map[t]];
    MDC_RENDER_PARAMS_INIT(&bp->params);
    bp->params.width = width;
    bp->params.height = height;
    bp->params.supersample = 3;
    bp->params.outlines = 1;
    bp->params.face_labels = bp->labels;
    bp->params.recolor_labels = 1;
    bp->params.line_depth = MDC_LINES_XRAY;
    return 1;
}

static inline mdc_status bench_picture_render(const bench_picture *bp, mdc_image *img,
                                              mdc_diag *d)
{
    return mdc_render(mdc_mesh_positions(bp->mesh), mdc_mesh_vertex_count(bp->mesh),
                      mdc_mesh_triangles(bp->mesh), mdc_mesh_triangle_count(bp->mesh),
                      &bp->params, img, d);
}

static inline void bench_picture_free(bench_picture *bp)
{
    free(bp->labels);
    mdc_decomp_free(bp->decomp);
    mdc_mesh_free(bp->mesh);
    memset(bp, 0, sizeof *bp);
}

#endif /* MDC_BENCH_PICTURE_H */
