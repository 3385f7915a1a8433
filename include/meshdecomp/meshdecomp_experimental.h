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

/* Writes the skeleton as glTF 2.0, `format` MDC_FORMAT_GLB or
 * MDC_FORMAT_GLTF: one node "skeleton" whose mesh has a LINES primitive
 * for the skeletal edges and one for the virtual edges (a kind with no
 * edge is left out; with no edge at all the node has no mesh), each with
 * its own material, over the skeleton vertices in the mesh's coordinates.
 * params: NULL or MDC_WRITE_PARAMS_INIT; only up_axis is read. The output
 * goes to `write` as for mdc_mesh_write. Fails with
 * MDC_ERROR_INVALID_ARGUMENT (NULL decomp or write, another format, a bad
 * up_axis, a coordinate beyond the float range), MDC_ERROR_STRUCT_SIZE,
 * MDC_ERROR_IO (the sink refused) or MDC_ERROR_OUT_OF_MEMORY. */
MDC_API mdc_status mdc_skeleton_write(const mdc_decomp *decomp, mdc_format format,
                                      const mdc_write_params *params,
                                      mdc_write_fn write, void *user, mdc_diag *diag);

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
    /* The last chain of a tree runs from leaf to leaf and is swept from
     * both ends: its second branch has the same edges in reverse and names
     * the first here. MDC_MESH_NONE for every other branch. */
    uint32_t twin;
} mdc_branch_info;

/* Branches in peeling order: branch 0 is swept first. Every tree edge lies
 * in exactly one branch, apart from the twins (see mdc_branch_info.twin). */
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
    double f_other;    /* the other measure (area when F is the perimeter,
                          perimeter when F is the area): the analysis looks
                          at both */
    double gap;        /* share of the outline missing where it crosses
                          already assigned surface (open loops, closed by
                          straight chords), 0 .. 1 */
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
/*
 * Closed, manifold, outward-oriented triangle meshes of known shapes, each
 * triangle labelled with the part a person would name; docs/shapes.md gives
 * every shape's parts, dimensions and why the cuts lie where they do. The
 * same name and parameters give the same triangles and labels on every run
 * and platform (IEEE double arithmetic; positions of a seeded pose may
 * differ in the last bits between C libraries' sin and cos).
 *
 * Names: "capsule", "step", "neck", "bent", "y", "dumbbell", "jack" (see
 * mdc_shape_params.arms), "jack1" .. "jack12", "table", "animal", "hand",
 * "torus", "genus2". mdc_shape_count and mdc_shape_get_info list them.
 */

typedef struct mdc_shape_params {
    size_t struct_size;             /* sizeof(mdc_shape_params) */
    const mdc_allocator *allocator; /* NULL: the C library's malloc */
    /* Triangles wanted, 100 .. 20000000 (default 10000). The result lies
     * within a few percent of it, except that a shape is never made coarser
     * than four edges around its thinnest part: below about 1000 faces some
     * shapes (hand, table, animal) come out larger than asked. */
    uint64_t target_faces;
    /* 0 (default): the canonical pose of docs/shapes.md. Any other value
     * applies a rotation uniform on SO(3) and a translation of up to the
     * bounding-box diagonal per axis; triangles and labels do not change. It
     * also seeds the jitter. */
    uint64_t seed;
    /* Moves each vertex by up to jitter times the mean length of its edges,
     * uniformly in a ball (0 .. 0.5, default 0). Up to about 0.25 no
     * triangle turns over. */
    double jitter;
    /* Arms of "jack", 1 .. 12. 0 (default): 6, or K for "jackK" (giving
     * another nonzero value with "jackK" is an error). */
    uint32_t arms;
} mdc_shape_params;

/* Fills *params with the defaults and sets struct_size. Use the macro. */
MDC_API void mdc_shape_params_init(mdc_shape_params *params, size_t struct_size);
#define MDC_SHAPE_PARAMS_INIT(p) mdc_shape_params_init((p), sizeof(mdc_shape_params))

/* A generated shape. Every field is read-only; the arrays stay valid until
 * mdc_shape_free. Fields may be added at the end in later versions. */
typedef struct mdc_shape {
    const char *name;               /* static: "jack4" also for "jack" with 4 arms */
    size_t vertex_count;
    size_t triangle_count;
    const double *positions;        /* 3 * vertex_count: x y z */
    const uint32_t *triangles;      /* 3 * triangle_count, counter-clockwise
                                       seen from outside */
    const uint32_t *labels;         /* triangle_count parts, 0 .. part_count-1;
                                       each part is one edge-connected region */
    uint32_t part_count;
    const char *const *part_names;  /* part_count static names ("palm", ...) */
    uint32_t genus;
} mdc_shape;

/* Generates shape `name`. params: NULL for the defaults. On success *out is
 * a shape the caller frees with mdc_shape_free. Fails with
 * MDC_ERROR_INVALID_ARGUMENT (unknown name, target_faces, jitter or arms out
 * of range, NULL name or out), MDC_ERROR_STRUCT_SIZE or
 * MDC_ERROR_OUT_OF_MEMORY, with a message in diag. Wrap the arrays with
 * mdc_mesh_create (cleanup 0 keeps triangle i of the shape triangle i of
 * the mesh; cleanup 1 changes nothing either, as no two vertices coincide
 * and no triangle is degenerate). */
MDC_API mdc_status mdc_shape_generate(const char *name, const mdc_shape_params *params,
                                      mdc_shape **out, mdc_diag *diag);

/* Frees a shape with the allocator it was made with. Accepts NULL. */
MDC_API void mdc_shape_free(mdc_shape *shape);

typedef struct mdc_shape_info {
    size_t struct_size;       /* set by the caller: sizeof */
    const char *name;         /* static */
    uint32_t parts;           /* with the default parameters */
    uint32_t genus;
    const char *description;  /* static, one line */
} mdc_shape_info;

/* Number of shapes in the list (each jack count is one shape; the list
 * holds "jack4" and "jack6"). */
MDC_API size_t mdc_shape_count(void);
/* Describes shape `index` (< mdc_shape_count()). Fails with
 * MDC_ERROR_INVALID_ARGUMENT or MDC_ERROR_STRUCT_SIZE. */
MDC_API mdc_status mdc_shape_get_info(size_t index, mdc_shape_info *info);

/* ======================================================================== */
/* Software renderer and PNG writer                                          */
/* (section owned by src/render.c and src/png.c)                             */

/* An RGBA8 image: `height` rows of `width` pixels, the top row first, row y
 * starting at pixels + y * stride, 4 bytes per pixel (R, G, B, A; straight,
 * not premultiplied alpha). An image made by the library owns its pixels,
 * which came from `allocator`; mdc_image_free gives them back. */
typedef struct mdc_image {
    uint32_t width;
    uint32_t height;
    size_t stride;           /* bytes between rows; >= 4 * width */
    unsigned char *pixels;
    mdc_allocator allocator; /* what pixels came from (a copy) */
} mdc_image;

/* Largest width and height the renderer and the PNG writer accept. */
#define MDC_IMAGE_MAX_SIDE 16384u

/* Allocates a width x height image (stride 4 * width), every pixel set to
 * rgba (4 bytes; NULL: transparent black). allocator NULL: the C library's.
 * Fails with MDC_ERROR_INVALID_ARGUMENT (a side of 0, or out NULL),
 * MDC_ERROR_LIMIT_EXCEEDED (a side above MDC_IMAGE_MAX_SIDE) or
 * MDC_ERROR_OUT_OF_MEMORY. *out is written only on success. */
MDC_API mdc_status mdc_image_create(uint32_t width, uint32_t height,
                                    const unsigned char *rgba,
                                    const mdc_allocator *allocator,
                                    mdc_image *out, mdc_diag *diag);

/* Frees the pixels of an image made by the library and zeroes *image.
 * Accepts NULL and an already freed (zeroed) image. */
MDC_API void mdc_image_free(mdc_image *image);

typedef enum mdc_render_shading {
    MDC_SHADING_SMOOTH = 0,  /* per-pixel normals from area-weighted vertex
                                normals */
    MDC_SHADING_FLAT = 1,    /* one normal per triangle */
    MDC_SHADING_NONE = 2     /* unlit: the face colour as given */
} mdc_render_shading;

typedef enum mdc_render_projection {
    MDC_PROJECTION_ORTHOGRAPHIC = 0,
    MDC_PROJECTION_PERSPECTIVE = 1
} mdc_render_projection;

/* How overlay lines meet the surface. */
typedef enum mdc_render_line_depth {
    MDC_LINES_DEPTH_TEST = 0, /* hidden where the surface is in front (with
                                 line_depth_bias of slack) */
    MDC_LINES_XRAY = 1,       /* as DEPTH_TEST, and the hidden parts drawn
                                 faintly (xray_alpha) */
    MDC_LINES_ON_TOP = 2      /* always drawn over the surface */
} mdc_render_line_depth;

/* The look of one kind of overlay line. */
typedef struct mdc_render_line_style {
    unsigned char rgba[4];   /* alpha < 255 blends with what is below */
    double width;            /* output pixels (after supersampling) */
    double dash;             /* dash and gap length in output pixels; 0 solid */
} mdc_render_line_style;

typedef struct mdc_render_params {
    size_t struct_size;               /* sizeof(mdc_render_params) */
    const mdc_allocator *allocator;   /* scratch memory and the result of
                                         mdc_render; NULL: the C library's */
    /* Output size in pixels (default 800 x 600), each at most
     * MDC_IMAGE_MAX_SIDE. mdc_render_to_buffer takes these as the size of
     * the caller's buffer. */
    uint32_t width, height;

    /* Face colours, at most one of the two (NULL: base_rgb everywhere).
     * face_rgb: 3 bytes per triangle. face_labels: one label per triangle,
     * coloured by the palette (mdc_render_label_color). */
    const unsigned char *face_rgb;
    const uint32_t *face_labels;
    /* With face_labels: recolour so that labels whose triangles share an
     * edge get palette colours of different index (greedy colouring of the
     * label adjacency graph in label order, each label taking the least
     * used of at least 12 entries that its neighbours leave free, so that
     * parts apart also tend to differ; deterministic). Default 0: label L
     * gets palette colour L, as in files the library writes. */
    int recolor_labels;
    unsigned char base_rgb[3];        /* default 200 200 205 */
    unsigned char background[4];      /* default 255 255 255 255 */

    mdc_render_shading shading;       /* default MDC_SHADING_SMOOTH */
    int cull_backfaces;               /* default 0: meshes are often not
                                         consistently oriented */
    /* Dark outlines along the silhouette (against the background) and, with
     * labels or face colours, along colour boundaries. Default 0. */
    int outlines;
    unsigned char outline_rgba[4];    /* default 30 30 30 255 */

    /* Wireframe: the edges of the visible triangles, drawn over them. */
    int wireframe;                    /* default 0 */
    unsigned char wire_rgba[4];       /* default 40 40 40 110 */
    double wire_width;                /* output pixels, default 0.75 */

    /* Camera. Azimuth turns about the up axis, 0 looking from +z (for up =
     * +y) toward the centre and 90 from +x; elevation lifts the eye above
     * the horizontal plane, 90 looking straight down. With auto_view
     * (default 1) both are chosen from the bounding box: a three-quarter
     * view 30 degrees off the side that shows the largest area, 20 degrees
     * above it. The scene is always fitted to the view. */
    int auto_view;
    double azimuth, elevation;        /* degrees; used when auto_view == 0 */
    int up_axis;                      /* 0 x, 1 y (default), 2 z */
    mdc_render_projection projection; /* default orthographic */
    double fov_degrees;               /* perspective, vertical; default 30 */
    double margin;                    /* empty border as a fraction of the
                                         shorter viewport side (0.04) */
    double zoom;                      /* scales the fitted view about its
                                         centre (default 1; 2 shows the
                                         middle half, cropping the rest) */
    /* Views: 1 (default) to 16 in a grid of ceil(sqrt(n)) columns, view i
     * turned by i * 360 / n degrees of azimuth from the first. */
    uint32_t views;
    /* Anti-aliasing: render at supersample x the size and average each
     * block (1 = off, the default; 3 looks smooth; at most 8). Memory is
     * bounded: large images are rendered in bands. */
    uint32_t supersample;

    /* Overlay line segments (for a skeleton): segment i joins
     * line_points[line_segments[2i]] and [line_segments[2i + 1]] (3 doubles
     * per point). line_kinds: one entry per segment, 0 or 1, the index of
     * its style (NULL: every segment style 0). Skeleton arrays of the
     * experimental API fit as they are: skeletal edges (kind 0) get style 0,
     * virtual edges (kind 1) style 1. Segments with an index out of range or
     * a non-finite end are skipped. */
    const double *line_points;
    size_t line_point_count;
    const uint32_t *line_segments;
    size_t line_segment_count;
    const uint8_t *line_kinds;
    /* Defaults: style 0 solid red, 2.5 px; style 1 dashed blue, 1.25 px. */
    mdc_render_line_style line_style[2];
    mdc_render_line_depth line_depth; /* default MDC_LINES_DEPTH_TEST */
    /* Depth slack for lines, as a fraction of the scene's depth extent
     * (default 0.005), so that lines lying on the surface show. */
    double line_depth_bias;
    double xray_alpha;                /* MDC_LINES_XRAY, default 0.3 */
} mdc_render_params;

MDC_API void mdc_render_params_init(mdc_render_params *params, size_t struct_size);
#define MDC_RENDER_PARAMS_INIT(p) mdc_render_params_init((p), sizeof(mdc_render_params))

/* Renders a triangle mesh given as raw arrays into a new image.
 *  positions: 3 * vertex_count doubles (x y z).
 *  triangles: 3 * triangle_count vertex indices.
 * The arrays need not be a valid mesh: triangles with a non-finite corner
 * are skipped, degenerate ones draw nothing or a sliver, and any coordinate
 * (1e300 too) is clipped safely; only finite corners of triangles count for
 * the fit. An index >= vertex_count fails with MDC_ERROR_INDEX_OUT_OF_RANGE
 * (diag.face). triangle_count 0 renders the lines (or only the background).
 * On success *out is a new image (params->allocator) that the caller frees
 * with mdc_image_free. Also fails with MDC_ERROR_INVALID_ARGUMENT,
 * MDC_ERROR_LIMIT_EXCEEDED (size), MDC_ERROR_STRUCT_SIZE or
 * MDC_ERROR_OUT_OF_MEMORY. The pixels depend only on the inputs. */
MDC_API mdc_status mdc_render(const double *positions, size_t vertex_count,
                              const uint32_t *triangles, size_t triangle_count,
                              const mdc_render_params *params, mdc_image *out,
                              mdc_diag *diag);

/* As mdc_render, into the caller's RGBA8 buffer of params->width x
 * params->height pixels, row y at pixels + y * stride (stride >= 4 * width).
 * Only the 4 * width bytes of each row are written, and the buffer is not
 * read. On failure the buffer may hold a partial picture. */
MDC_API mdc_status mdc_render_to_buffer(const double *positions, size_t vertex_count,
                                        const uint32_t *triangles,
                                        size_t triangle_count,
                                        const mdc_render_params *params,
                                        unsigned char *pixels, size_t stride,
                                        mdc_diag *diag);

/* The label palette: writes the sRGB colour of `label` to rgb[3]. Hues step
 * by the golden angle in a perceptual colour space (OKLCh) with lightness
 * cycling through three levels, so that labels k and k + 1 always differ
 * clearly and the first dozen colours are all distinct. The PLY and OFF
 * writers colour labels with the same palette. MDC_MESH_NONE gets grey. */
MDC_API void mdc_render_label_color(uint32_t label, unsigned char rgb[3]);

typedef struct mdc_png_params {
    size_t struct_size;               /* sizeof(mdc_png_params) */
    const mdc_allocator *allocator;   /* scratch memory; NULL: the C library's */
    /* 0: stored (uncompressed) deflate blocks; 1 (fastest) to 9 (smallest),
     * default 6: LZ77 with hash chains and, per block, the smaller of fixed
     * and dynamic Huffman codes (or a stored block when that is smaller). */
    int level;
    /* Row filter: -1 (default) chooses per row by the smallest sum of
     * absolute differences; 0 to 4 use that PNG filter on every row. */
    int filter;
    /* Written colour type: 0 (default) RGB when every pixel of an RGBA
     * input is opaque and RGBA otherwise; 3 always RGB (alpha dropped);
     * 4 always as given (RGBA input gives RGBA). */
    int channels;
} mdc_png_params;

MDC_API void mdc_png_params_init(mdc_png_params *params, size_t struct_size);
#define MDC_PNG_PARAMS_INIT(p) mdc_png_params_init((p), sizeof(mdc_png_params))

/* Encodes an 8-bit image as PNG and passes the file to `write` in pieces.
 *  pixels:   height rows, row y at pixels + y * stride, `channels` bytes
 *            per pixel: 3 (RGB) or 4 (RGBA).
 *  width, height: 1 .. MDC_IMAGE_MAX_SIDE.
 * Fails with MDC_ERROR_INVALID_ARGUMENT, MDC_ERROR_LIMIT_EXCEEDED,
 * MDC_ERROR_OUT_OF_MEMORY, MDC_ERROR_STRUCT_SIZE, or MDC_ERROR_IO when
 * `write` returns nonzero. The bytes depend only on the inputs. */
MDC_API mdc_status mdc_png_write(const unsigned char *pixels, uint32_t width,
                                 uint32_t height, size_t stride, int channels,
                                 const mdc_png_params *params, mdc_write_fn write,
                                 void *user, mdc_diag *diag);

/* As mdc_png_write, to a file (created or truncated). */
MDC_API mdc_status mdc_png_write_file(const char *path, const unsigned char *pixels,
                                      uint32_t width, uint32_t height,
                                      size_t stride, int channels,
                                      const mdc_png_params *params, mdc_diag *diag);

/* Writes an image (mdc_render's result) to a PNG file. */
MDC_API mdc_status mdc_image_write_png(const mdc_image *image, const char *path,
                                       const mdc_png_params *params,
                                       mdc_diag *diag);

#ifdef __cplusplus
}
#endif

#endif /* MESHDECOMP_EXPERIMENTAL_H */
