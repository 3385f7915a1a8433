/*
 * libmeshdecomp - decompose triangle meshes into the parts a person sees.
 *
 * This header is the reference manual of the stable API. Everything declared
 * here keeps its meaning and its binary layout within a major version; see
 * docs/abi.md. Stage-by-stage access that may still change lives in
 * meshdecomp_experimental.h.
 *
 * Based on: X. Li, T. W. Toon, T. S. Tan, Z. Huang, "Decomposing Polygon
 * Meshes for Interactive Applications", ACM I3D 2001.
 *
 * Conventions used throughout:
 *  - Every fallible call returns mdc_status; MDC_OK is 0. On failure, output
 *    pointers are left untouched (constructors set *out only on success) and,
 *    when a non-NULL mdc_diag is given, it is filled with a human-readable
 *    message and the position of the problem.
 *  - Parameter structs start with `size_t struct_size`. Fill them with the
 *    matching MDC_..._INIT(&p) macro, which sets struct_size and every
 *    default; then change the fields you care about. Passing NULL instead of
 *    a parameter struct means "all defaults".
 *  - Handles are opaque. Every _free function accepts NULL. A finished handle
 *    is immutable: any number of threads may call its const accessors at
 *    once. The library has no global mutable state; every function is
 *    reentrant.
 *  - Arrays returned by accessors are owned by the handle and stay valid
 *    until the handle is freed. Lists of lists are CSR: offsets[n+1] plus
 *    items, the items of list i being items[offsets[i] .. offsets[i+1]-1].
 *  - All memory is obtained through the allocator given at creation.
 */
#ifndef MESHDECOMP_H
#define MESHDECOMP_H

#include <stddef.h>
#include <stdint.h>

/* ------------------------------------------------------------------------ */
/* Version. The header is the single source of the version: CMake reads it. */

#define MDC_VERSION_MAJOR 0
#define MDC_VERSION_MINOR 1
#define MDC_VERSION_PATCH 0
#define MDC_VERSION_NUMBER \
    (MDC_VERSION_MAJOR * 10000 + MDC_VERSION_MINOR * 100 + MDC_VERSION_PATCH)
#define MDC_VERSION_STRING "0.1.0"

#if defined(_WIN32) && defined(MDC_SHARED_BUILD)
#define MDC_API __declspec(dllexport)
#elif defined(_WIN32) && defined(MDC_SHARED)
#define MDC_API __declspec(dllimport)
#elif defined(__GNUC__) && __GNUC__ >= 4
#define MDC_API __attribute__((visibility("default")))
#else
#define MDC_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Returns MDC_VERSION_NUMBER of the library actually linked. */
MDC_API unsigned mdc_version_number(void);
/* Returns MDC_VERSION_STRING of the library actually linked (static text). */
MDC_API const char *mdc_version_string(void);

/* ------------------------------------------------------------------------ */
/* Status codes. The numbers are pinned forever: a code is never renumbered
 * and a retired code is never reused. */

#define MDC_STATUS_LIST(X)                                                      \
    X(MDC_OK, 0, "success")                                                     \
    X(MDC_ERROR_INVALID_ARGUMENT, 1, "invalid argument")                       \
    X(MDC_ERROR_OUT_OF_MEMORY, 2, "out of memory")                             \
    X(MDC_ERROR_STRUCT_SIZE, 3, "parameter struct is newer than this library") \
    X(MDC_ERROR_IO, 4, "input/output error")                                   \
    X(MDC_ERROR_UNKNOWN_FORMAT, 5, "unknown or unsupported file format")       \
    X(MDC_ERROR_PARSE, 6, "malformed file")                                    \
    X(MDC_ERROR_TRUNCATED, 7, "data ends before what its header declares")     \
    X(MDC_ERROR_INDEX_OUT_OF_RANGE, 8, "vertex index out of range")            \
    X(MDC_ERROR_NON_FINITE, 9, "coordinate is NaN or infinite")                \
    X(MDC_ERROR_LIMIT_EXCEEDED, 10, "count exceeds a configured limit")        \
    X(MDC_ERROR_EMPTY_MESH, 11, "mesh has no triangles")                       \
    X(MDC_ERROR_CANCELLED, 12, "cancelled by the progress callback")           \
    X(MDC_ERROR_SIZE_MISMATCH, 13, "array length does not match the mesh")     \
    X(MDC_ERROR_UNSUPPORTED, 14, "feature of the input is not supported")

typedef enum mdc_status {
#define MDC_STATUS_ENUM_(name, value, text) name = value,
    MDC_STATUS_LIST(MDC_STATUS_ENUM_)
#undef MDC_STATUS_ENUM_
    MDC_STATUS_COUNT_ /* not a status; one past the largest */
} mdc_status;

/* Returns static English text for a status ("success", "malformed file",
 * ...). Never NULL: an unknown value gives "unknown status". */
MDC_API const char *mdc_status_string(mdc_status status);

/* Returns the enumerator's name as static text ("MDC_ERROR_PARSE"). */
MDC_API const char *mdc_status_name(mdc_status status);

/* ------------------------------------------------------------------------ */
/* Diagnostics: where and why a call failed, or what a call that succeeded
 * warns about. After a failure, status is the status returned. After a
 * success, status is MDC_OK and message is empty, unless the call has a
 * warning to give (something in the input it read past): then message
 * holds it, and line, offset and face say where, as for an error.
 * MDC_DIAG_HAS_WARNING tells the two apart. Only the mesh readers warn so
 * far (docs/formats.md lists when); a warning never changes the result. */

#define MDC_DIAG_NONE UINT64_MAX
#define MDC_DIAG_MESSAGE_SIZE 256
/* 1 when d (a filled mdc_diag *) holds the warning of a call that succeeded. */
#define MDC_DIAG_HAS_WARNING(d) ((d)->status == MDC_OK && (d)->message[0] != '\0')

typedef struct mdc_diag {
    mdc_status status; /* the status the call returned */
    uint64_t line;     /* 1-based line in a text file, or MDC_DIAG_NONE */
    uint64_t offset;   /* byte offset in the input, or MDC_DIAG_NONE */
    uint64_t face;     /* input face index (0-based), or MDC_DIAG_NONE */
    char message[MDC_DIAG_MESSAGE_SIZE]; /* one line, NUL-terminated */
} mdc_diag;

/* ------------------------------------------------------------------------ */
/* Allocator. All three functions must be given. realloc_fn(user, NULL, n)
 * must behave as malloc_fn; free_fn(user, NULL) must do nothing. A function
 * that returns NULL makes the calling operation fail cleanly with
 * MDC_ERROR_OUT_OF_MEMORY, freeing whatever it had allocated. The allocator
 * struct is copied: it need not outlive the call that receives it, but
 * `user` must outlive every handle created with it.
 *
 * Where a NULL allocator is accepted, the default is the C library's
 * malloc, realloc and free. On Linux it also advises transparent huge pages
 * (madvise MADV_HUGEPAGE) for the whole 2 MiB pages inside each block of
 * 4 MiB or more: on the virtual machines we measure on, the first touch of
 * a 4 KiB page costs about 12 us, which is a third of the time of a large
 * contraction (docs/performance.md). The advice changes no result and no
 * byte outside the block; pass your own allocator to avoid it. */

typedef struct mdc_allocator {
    void *(*malloc_fn)(void *user, size_t size);
    void *(*realloc_fn)(void *user, void *ptr, size_t size);
    void (*free_fn)(void *user, void *ptr);
    void *user;
} mdc_allocator;

/* Frees memory that a function documented as "caller frees with mdc_free"
 * handed out. `allocator` must be the allocator it was made with (NULL for
 * the default one). Accepts ptr == NULL. */
MDC_API void mdc_free(const mdc_allocator *allocator, void *ptr);

/* ------------------------------------------------------------------------ */
/* File formats. */

typedef enum mdc_format {
    MDC_FORMAT_AUTO = 0,          /* reading: sniff the content */
    MDC_FORMAT_OBJ = 1,           /* Wavefront OBJ */
    MDC_FORMAT_OFF = 2,           /* Object File Format */
    MDC_FORMAT_PLY = 3,           /* reading: any PLY; writing: binary LE */
    MDC_FORMAT_PLY_ASCII = 4,
    MDC_FORMAT_PLY_BINARY_LE = 5,
    MDC_FORMAT_PLY_BINARY_BE = 6,
    MDC_FORMAT_STL = 7,           /* reading: either STL; writing: binary */
    MDC_FORMAT_STL_ASCII = 8,
    MDC_FORMAT_STL_BINARY = 9,
    MDC_FORMAT_GLB = 10,          /* glTF 2.0 binary (.glb); written, not read */
    MDC_FORMAT_GLTF = 11          /* glTF 2.0 text (.gltf), buffer embedded; written, not read */
} mdc_format;

/* Returns a short static name ("obj", "ply-binary-le", "auto", ...), or
 * "unknown" for a value that is not an mdc_format. */
MDC_API const char *mdc_format_name(mdc_format format);

/* Returns the format implied by a path's extension (.obj .off .ply .stl
 * .glb .gltf, case-insensitive), or MDC_FORMAT_AUTO when the extension is not one of
 * them. The path is not opened. */
MDC_API mdc_format mdc_format_from_path(const char *path);

/* Sniffs the format of the first `size` bytes of a file: OBJ, OFF, PLY
 * (with its encoding; plain MDC_FORMAT_PLY when the format line lies beyond
 * the bytes given, names no known encoding, or follows end_header), ASCII
 * or binary STL. A binary STL is recognised when
 * 84 + 50 * its triangle count equals `size`, which is tried before the
 * word "solid" is trusted. Returns MDC_FORMAT_AUTO when nothing matches
 * (an OFF file without its optional keyword is known by its extension
 * only). */
MDC_API mdc_format mdc_format_sniff(const void *data, size_t size);

/* ------------------------------------------------------------------------ */
/* The mesh: a triangle mesh, validated, optionally cleaned, with adjacency. */

typedef struct mdc_mesh mdc_mesh;

typedef enum mdc_scalar_type {
    MDC_FLOAT32 = 1,
    MDC_FLOAT64 = 2
} mdc_scalar_type;

typedef struct mdc_mesh_params {
    size_t struct_size;               /* sizeof(mdc_mesh_params) */
    const mdc_allocator *allocator;   /* NULL: the C library's malloc */
    /* Cleanup (default 1): weld vertices closer than weld_tolerance, then
     * drop triangles with a repeated vertex, zero-area triangles and
     * duplicate triangles (same three vertices in any order). With 0 the
     * triangles are kept exactly as given. */
    int cleanup;
    /* Weld distance relative to the bounding-box diagonal (default 1e-7).
     * 0 welds only vertices at exactly the same position. */
    double weld_tolerance;
    /* Limits, checked before anything is allocated for them. */
    uint64_t max_vertices;            /* default 1 << 28 */
    uint64_t max_faces;               /* triangles, default 1 << 28 */
    uint32_t max_polygon_vertices;    /* per face in a file, default 65536 */
    uint32_t max_line_length;         /* bytes per text line, default 1 MiB */
} mdc_mesh_params;

/* Fills *params with the defaults and sets struct_size. Use the macro. */
MDC_API void mdc_mesh_params_init(mdc_mesh_params *params, size_t struct_size);
#define MDC_MESH_PARAMS_INIT(p) mdc_mesh_params_init((p), sizeof(mdc_mesh_params))

/* Creates a mesh from caller arrays, which are copied.
 *  positions: vertex_count points; each point is three consecutive values of
 *             `type`, and point i starts at byte i * stride of positions.
 *  stride:    bytes between points; 0 means tightly packed (3 * scalar size).
 *  indices:   3 * triangle_count vertex indices, 0-based.
 * Fails with MDC_ERROR_INDEX_OUT_OF_RANGE (diag.face = the triangle),
 * MDC_ERROR_NON_FINITE (a NaN or infinite coordinate of any vertex, used
 * or not), MDC_ERROR_LIMIT_EXCEEDED (counts above the limits),
 * MDC_ERROR_EMPTY_MESH (triangle_count == 0), MDC_ERROR_INVALID_ARGUMENT
 * (NULL arrays, bad stride or type, a weld_tolerance outside its range),
 * MDC_ERROR_STRUCT_SIZE (params) or MDC_ERROR_OUT_OF_MEMORY. When
 * cleanup drops every triangle the mesh is still created, with no triangles:
 * the decomposition of such a mesh is one component. */
MDC_API mdc_status mdc_mesh_create(const void *positions, mdc_scalar_type type,
                                   size_t vertex_count, size_t stride,
                                   const uint32_t *indices, size_t triangle_count,
                                   const mdc_mesh_params *params, mdc_mesh **out,
                                   mdc_diag *diag);

/* Reads a mesh from a file. `format` MDC_FORMAT_AUTO picks the format by the
 * path's extension when it has a known one, and else by sniffing the content.
 * Any PLY value reads whatever encoding the header declares; MDC_FORMAT_STL
 * tells ASCII from binary by the content, STL_ASCII and STL_BINARY insist.
 * Polygons are fan-triangulated: face (a,b,c,d) gives (a,b,c), (a,c,d). Each
 * resulting triangle is one "input face". STL shares no vertices: each facet
 * gives three, which the cleanup welds (with cleanup 0 they stay apart).
 * A file is read in windows of 1 MiB (larger only for a longer line), never
 * whole; input whose size cannot be learnt (a pipe) is read whole. Fails
 * with MDC_ERROR_INVALID_ARGUMENT (NULL path or out, an unknown format
 * value, bad params), MDC_ERROR_STRUCT_SIZE (params),
 * MDC_ERROR_IO (cannot open or read), MDC_ERROR_UNKNOWN_FORMAT,
 * MDC_ERROR_PARSE, MDC_ERROR_TRUNCATED (a count in a header that the bytes
 * cannot hold, or data that stops early), MDC_ERROR_INDEX_OUT_OF_RANGE,
 * MDC_ERROR_NON_FINITE (NaN, infinity, or a number beyond the double
 * range), MDC_ERROR_LIMIT_EXCEEDED (max_vertices, max_faces,
 * max_polygon_vertices, max_line_length), MDC_ERROR_UNSUPPORTED (binary or
 * 4D OFF, PLY other than 1.0), MDC_ERROR_EMPTY_MESH (no faces) or
 * MDC_ERROR_OUT_OF_MEMORY. Errors carry the 1-based line (text, and the
 * header of a binary PLY) or the byte offset (binary) in diag. On success
 * diag may hold a warning (MDC_DIAG_HAS_WARNING): an ASCII STL that ends
 * after a whole facet without "endsolid" is read, and says so. Numbers are
 * read independently of the locale. docs/formats.md lists what each reader
 * accepts and refuses. */
MDC_API mdc_status mdc_mesh_read_file(const char *path, mdc_format format,
                                      const mdc_mesh_params *params,
                                      mdc_mesh **out, mdc_diag *diag);

/* Reads a mesh from memory; as mdc_mesh_read_file, but MDC_FORMAT_AUTO
 * always sniffs. The buffer is parsed in place, not copied, and not kept. */
MDC_API mdc_status mdc_mesh_read_memory(const void *data, size_t size,
                                        mdc_format format,
                                        const mdc_mesh_params *params,
                                        mdc_mesh **out, mdc_diag *diag);

/* Frees a mesh. Accepts NULL. */
MDC_API void mdc_mesh_free(mdc_mesh *mesh);

/* Vertices after cleanup. */
MDC_API size_t mdc_mesh_vertex_count(const mdc_mesh *mesh);
/* Triangles after cleanup. */
MDC_API size_t mdc_mesh_triangle_count(const mdc_mesh *mesh);
/* 3 * vertex_count doubles, x y z per vertex. */
MDC_API const double *mdc_mesh_positions(const mdc_mesh *mesh);
/* 3 * triangle_count vertex indices. */
MDC_API const uint32_t *mdc_mesh_triangles(const mdc_mesh *mesh);
/* Vertices and triangles as given (after fan triangulation of a file). */
MDC_API size_t mdc_mesh_input_vertex_count(const mdc_mesh *mesh);
MDC_API size_t mdc_mesh_input_face_count(const mdc_mesh *mesh);
/* triangle_count entries: the input face each kept triangle came from.
 * Strictly increasing. */
MDC_API const uint32_t *mdc_mesh_face_map(const mdc_mesh *mesh);
/* input_face_count entries: for each input face, the kept triangle that
 * stands for it: itself when kept, the kept copy for a duplicate, and for a
 * degenerate triangle a kept triangle that shares a vertex with it (the
 * lowest-numbered), or MDC_MESH_NONE when it touches no kept triangle. */
MDC_API const uint32_t *mdc_mesh_input_face_map(const mdc_mesh *mesh);
/* input_vertex_count entries: the vertex each input vertex became, or
 * MDC_MESH_NONE when no kept triangle uses it. */
MDC_API const uint32_t *mdc_mesh_vertex_map(const mdc_mesh *mesh);
#define MDC_MESH_NONE UINT32_MAX

/* The format a mesh was read from (MDC_FORMAT_AUTO for mdc_mesh_create). */
MDC_API mdc_format mdc_mesh_source_format(const mdc_mesh *mesh);

/* What validation, cleanup and the adjacency build found. */
typedef struct mdc_mesh_stats {
    size_t struct_size;               /* set by the caller: sizeof */
    uint64_t input_vertices;
    uint64_t input_faces;             /* triangles, after fan triangulation */
    uint64_t vertices;                /* after cleanup */
    uint64_t faces;                   /* after cleanup */
    uint64_t welded_vertices;         /* input vertices merged into another */
    uint64_t unreferenced_vertices;   /* input vertices no kept face uses */
    uint64_t dropped_repeated_vertex; /* triangles with a repeated index */
    uint64_t dropped_zero_area;       /* triangles of zero area */
    uint64_t dropped_duplicate;       /* triangles equal to an earlier one */
    uint64_t edges;
    uint64_t boundary_edges;          /* edges of exactly one triangle */
    uint64_t nonmanifold_edges;       /* edges of three or more triangles */
    uint64_t nonmanifold_vertices;    /* vertices whose triangles form more
                                         than one fan (pinched vertices) */
    uint64_t inconsistent_edges;      /* manifold edges whose two triangles
                                         run it in the same direction */
    uint64_t parts;                   /* connected through shared vertices */
    uint64_t closed_parts;            /* parts with no boundary and no
                                         non-manifold edge */
    double bbox_min[3];
    double bbox_max[3];
} mdc_mesh_stats;

/* Fills *stats. Set stats->struct_size = sizeof(mdc_mesh_stats) first. */
MDC_API mdc_status mdc_mesh_get_stats(const mdc_mesh *mesh, mdc_mesh_stats *stats);

/* Connected parts (triangles joined through shared vertices), numbered in
 * order of their lowest triangle. */
MDC_API size_t mdc_mesh_part_count(const mdc_mesh *mesh);
/* triangle_count entries: the part of each triangle. */
MDC_API const uint32_t *mdc_mesh_triangle_parts(const mdc_mesh *mesh);

typedef struct mdc_part_info {
    size_t struct_size;        /* set by the caller: sizeof */
    uint64_t triangles;
    uint64_t vertices;
    uint64_t edges;
    int64_t euler_characteristic; /* V - E + F */
    int closed;                /* no boundary and no non-manifold edge */
    int orientable;            /* a consistent orientation exists (manifold
                                  parts only; 0 otherwise) */
    int64_t genus;             /* (2 - chi) / 2 for closed orientable manifold
                                  parts, -1 otherwise */
    double area;
} mdc_part_info;

/* Fills *info for part `part` (< mdc_mesh_part_count). */
MDC_API mdc_status mdc_mesh_get_part_info(const mdc_mesh *mesh, size_t part,
                                          mdc_part_info *info);

/* ------------------------------------------------------------------------ */
/* Writers. Labels, when given, have one entry per kept triangle of the mesh
 * (mdc_mesh_triangle_count). */

typedef struct mdc_write_params {
    size_t struct_size;               /* sizeof(mdc_write_params) */
    /* OBJ: one "g component_K" group per label (default 1 when labels are
     * given). PLY: per-face "label" and "red green blue" properties (always
     * when labels are given). OFF: per-face colours (default 1). */
    int groups;
    /* Significant digits for text formats (default 9: exact for float32,
     * 17 is exact for float64; 0 or less means 9, more than 17 means 17).
     * Numbers are written the same in every locale. A number within a
     * rounding of DBL_MAX gets the digits it needs not to round past it,
     * so every written file reads back. Binary PLY stores doubles and is
     * always exact; binary STL stores floats. */
    int precision;
    /* glTF: which input axis is up, 0 x, 1 y (default) or 2 z. The
     * positions are written as read; the parent node turns this axis to
     * +Y, glTF's up. Other formats ignore it. */
    int up_axis;
} mdc_write_params;

MDC_API void mdc_write_params_init(mdc_write_params *params, size_t struct_size);
#define MDC_WRITE_PARAMS_INIT(p) mdc_write_params_init((p), sizeof(mdc_write_params))

/* Output sink: called with consecutive pieces of the file; returns 0 on
 * success, nonzero to abort (the writer then returns MDC_ERROR_IO). */
typedef int (*mdc_write_fn)(void *user, const void *data, size_t size);

/* Writes the mesh in `format` (OBJ, OFF, PLY_ASCII, PLY_BINARY_LE,
 * PLY_BINARY_BE, PLY = binary LE, STL_ASCII, STL_BINARY, STL = binary,
 * GLB, GLTF). labels may be NULL; STL carries none. glTF gives each label
 * a node "component_K" under one parent node, with its own mesh (float32
 * positions and normals, 16- or 32-bit indices) and material (the label's
 * colour); docs/formats.md says what else it holds. Colours come from one fixed
 * palette (the renderer's), so files and pictures agree. OBJ groups list
 * the faces label by label in increasing label order, each group in face
 * order. A binary STL header never begins with "solid". The same mesh,
 * labels and params give the same bytes. Fails with
 * MDC_ERROR_INVALID_ARGUMENT (also a used coordinate beyond the float
 * range in binary STL or glTF, or an up_axis other than 0, 1, 2 for glTF), MDC_ERROR_STRUCT_SIZE (params), MDC_ERROR_IO
 * (the sink refused) or MDC_ERROR_OUT_OF_MEMORY (through the mesh's
 * allocator). */
MDC_API mdc_status mdc_mesh_write(const mdc_mesh *mesh, mdc_format format,
                                  const uint32_t *labels,
                                  const mdc_write_params *params,
                                  mdc_write_fn write, void *user, mdc_diag *diag);

/* As mdc_mesh_write, to a file. MDC_FORMAT_AUTO: by the path's extension
 * (MDC_ERROR_UNKNOWN_FORMAT when it names no format). On failure the
 * partial file is removed. */
MDC_API mdc_status mdc_mesh_write_file(const mdc_mesh *mesh, const char *path,
                                       mdc_format format, const uint32_t *labels,
                                       const mdc_write_params *params,
                                       mdc_diag *diag);

/* ------------------------------------------------------------------------ */
/* Segmentation files (.seg, as the Princeton Segmentation Benchmark): one
 * non-negative integer label per face, separated by white space. */

/* Reads labels from memory. On success *labels is an array of *count
 * entries that the caller frees with mdc_free(allocator, *labels).
 * expected_count: when nonzero, a file with another number of labels fails
 * with MDC_ERROR_SIZE_MISMATCH. Labels above UINT32_MAX - 1, negative or
 * non-integer values fail with MDC_ERROR_PARSE (diag.line); a line longer
 * than 1 MiB fails with MDC_ERROR_LIMIT_EXCEEDED. */
MDC_API mdc_status mdc_seg_read_memory(const void *data, size_t size,
                                       size_t expected_count,
                                       const mdc_allocator *allocator,
                                       uint32_t **labels, size_t *count,
                                       mdc_diag *diag);
/* As mdc_seg_read_memory, from a file, read whole: MDC_ERROR_IO also when
 * its size cannot be learnt (a pipe). */
MDC_API mdc_status mdc_seg_read_file(const char *path, size_t expected_count,
                                     const mdc_allocator *allocator,
                                     uint32_t **labels, size_t *count,
                                     mdc_diag *diag);
/* Writes one label per line. Allocates nothing. */
MDC_API mdc_status mdc_seg_write(const uint32_t *labels, size_t count,
                                 mdc_write_fn write, void *user, mdc_diag *diag);
MDC_API mdc_status mdc_seg_write_file(const char *path, const uint32_t *labels,
                                      size_t count, mdc_diag *diag);

/* ------------------------------------------------------------------------ */
/* Segmentation metrics (Chen, Golovinskiy, Funkhouser, "A Benchmark for 3D
 * Mesh Segmentation", SIGGRAPH 2009), with the weightings of the benchmark's
 * own evaluator. All are errors: 0 means identical, larger is worse.
 * docs/metrics.md has the formulas and the human reference values.
 *
 * Labels have one entry per INPUT face (mdc_mesh_input_face_count), any
 * uint32 values. The metrics are computed on the kept triangles (dropped
 * degenerate and duplicate faces carry no area and are left out; their
 * labels are not read). Labels are labels: two regions with one label are
 * one segment. Results are deterministic (bit-identical run to run) and do
 * not change when the labels of either labeling are renamed. */

typedef struct mdc_seg_metrics {
    size_t struct_size;       /* set by the caller: sizeof */
    double rand_index;        /* 1 - Rand index over triangle pairs (face
                                 counts; denominator N(N-1)/2) */
    double hamming;           /* (rm + rf) / 2, area weighted */
    double hamming_rm;        /* missing rate (reference as ground truth):
                                 area of each ref segment outside its best
                                 overlapping test segment, over the total */
    double hamming_rf;        /* false-alarm rate: the same with test and
                                 ref exchanged */
    double cut_discrepancy;   /* mean distance along mesh edges between the
                                 two cuts over the mean radius; NaN when
                                 either labeling has no cut or a cut vertex
                                 cannot reach the other cut */
    double gce;               /* global consistency error (face counts) */
    double lce;               /* local consistency error (face counts) */
    uint32_t test_segments;   /* distinct labels among the kept triangles */
    uint32_t ref_segments;
} mdc_seg_metrics;

/* Compares `test` against `ref` (each mdc_mesh_input_face_count labels).
 * out->struct_size must be set; fields beyond it are not written. Fails with
 * MDC_ERROR_INVALID_ARGUMENT (a NULL pointer), MDC_ERROR_STRUCT_SIZE,
 * MDC_ERROR_EMPTY_MESH (no kept triangles) or MDC_ERROR_OUT_OF_MEMORY
 * (memory comes from the mesh's allocator); *out is written only on
 * success. A mesh of zero total area gives NaN Hamming values. */
MDC_API mdc_status mdc_seg_compare(const mdc_mesh *mesh, const uint32_t *test,
                                   const uint32_t *ref, mdc_seg_metrics *out,
                                   mdc_diag *diag);

/* Compares `test` against each of ref_count (>= 1) references, sharing the
 * work that depends on the mesh and on `test` alone. per_ref (NULL, or an
 * array of ref_count structs, each with struct_size set to the same value)
 * receives each result, equal bit for bit to mdc_seg_compare's; *mean
 * (NULL, or struct_size set) their mean: cut discrepancy is the mean over
 * the references where it is defined (NaN when it is defined for none),
 * ref_segments the rounded mean. At least one of per_ref and mean must be
 * given. Errors as mdc_seg_compare; nothing is written on failure. */
MDC_API mdc_status mdc_seg_compare_many(const mdc_mesh *mesh, const uint32_t *test,
                                        const uint32_t *const *refs,
                                        size_t ref_count,
                                        mdc_seg_metrics *per_ref,
                                        mdc_seg_metrics *mean, mdc_diag *diag);

/* ------------------------------------------------------------------------ */
/* Decomposition: skeleton, skeletal tree, branches, sweep, components. */

typedef struct mdc_decomp mdc_decomp;

/* Pipeline stages, in order (sections 4 to 6 of the paper). */
typedef enum mdc_stage {
    MDC_STAGE_CONTRACT = 1,   /* length-ordered edge contraction, ATLs */
    MDC_STAGE_TREE = 2,       /* virtual edges + MST: the skeletal tree */
    MDC_STAGE_BRANCHES = 3,   /* branches and their peeling order */
    MDC_STAGE_SWEEP = 4,      /* plane sweep, F(t), H(t), critical points */
    MDC_STAGE_COMPONENTS = 5  /* components, small-part merge, labels */
} mdc_stage;
#define MDC_STAGE_COUNT 5

/* Returns "contract", "tree", "branches", "sweep", "components", or "unknown". */
MDC_API const char *mdc_stage_name(mdc_stage stage);

/* Progress callback: fraction in [0, 1] of the stage. Return nonzero to
 * cancel: the call then returns MDC_ERROR_CANCELLED and creates nothing. */
typedef int (*mdc_progress_fn)(void *user, mdc_stage stage, double fraction);

typedef enum mdc_sweep_advance {
    MDC_ADVANCE_VERTEX = 0,   /* to the nearest vertex above the plane */
    MDC_ADVANCE_FIXED = 1     /* by a step from the edge-length distribution */
} mdc_sweep_advance;

typedef enum mdc_sweep_measure {
    MDC_MEASURE_PERIMETER = 0,
    MDC_MEASURE_AREA = 1
} mdc_sweep_measure;

typedef enum mdc_smoothing {
    MDC_SMOOTH_NONE = 0,
    MDC_SMOOTH_MEDIAN = 1,
    MDC_SMOOTH_GAUSSIAN = 2
} mdc_smoothing;

typedef struct mdc_decomp_params {
    size_t struct_size;               /* sizeof(mdc_decomp_params) */
    const mdc_allocator *allocator;   /* NULL: the mesh's allocator */
    mdc_progress_fn progress;         /* NULL: none */
    void *progress_user;
    /* Run the pipeline up to and including this stage (default
     * MDC_STAGE_COMPONENTS). Results of later stages are then empty. */
    mdc_stage last_stage;
    /* Sweep (section 6). Defaults are documented in docs/algorithm.md with
     * the measurements that chose them. */
    mdc_sweep_advance advance;        /* default MDC_ADVANCE_VERTEX */
    double fixed_step;                /* MDC_ADVANCE_FIXED: step as a multiple
                                         of the median edge length (1.0) */
    mdc_sweep_measure measure;        /* default MDC_MEASURE_PERIMETER */
    mdc_smoothing smoothing;          /* default MDC_SMOOTH_MEDIAN */
    uint32_t smoothing_width;         /* samples, odd, default 5 */
    double max_turn_degrees;          /* plane turn per step, default 5 */
    double critical_jump;             /* relative change of F that counts as
                                         a real change of geometry (0.5) */
    double noise_threshold;           /* derivative noise floor, relative to
                                         F's own scale (0.02) */
    int split_cut_triangles;          /* nonzero: also build the mesh with
                                         the triangles cut by the sweep
                                         planes split along them, see
                                         mdc_decomp_get_split_mesh (default
                                         0: a cut triangle joins the new
                                         component, and only that) */
    double min_component_area;        /* merge components below this fraction
                                         of the part's area (0.01) */
    /* Stages added to the paper's method, each with its own fields below
     * (docs/algorithm.md section 6: what each does, and the cross-validated
     * figures that chose the defaults). Crease regions: after the paper's
     * components, the concave creases of each component (the minima rule:
     * people cut where a surface folds inwards) split it into the regions
     * that closed crease loops enclose. */
    int paper_only;                   /* nonzero: the paper's method alone,
                                         every added stage off, so that its
                                         figures can be reproduced
                                         (default 0) */
    double crease_angle;              /* degrees (default 5; 0: off; at most
                                         180): a concave edge whose faces'
                                         normals differ by more than this, as
                                         a mesh of 16k triangles over the
                                         same surface would show it, is a
                                         crease edge */
    double crease_bridge;             /* an open end of a crease curve is
                                         joined by the shortest path to a
                                         crease within this many times the
                                         curve's length (default 1; 0: no
                                         bridges; at most 100) */
    double crease_strength;           /* degrees: two crease regions of one
                                         component join again when their
                                         common boundary folds inwards by
                                         less than this on average (default
                                         0: never; at most 180) */
    double crease_band;               /* a crease region that lies between a
                                         crease and another component, lower
                                         than this many of its radii, joins
                                         that component: the crease replaces
                                         the nearby sweep cut (default 1;
                                         0: never; at most 100) */
} mdc_decomp_params;

MDC_API void mdc_decomp_params_init(mdc_decomp_params *params, size_t struct_size);
#define MDC_DECOMP_PARAMS_INIT(p) mdc_decomp_params_init((p), sizeof(mdc_decomp_params))

/* Decomposes a mesh. The mesh must outlive the decomposition. Fails with
 * MDC_ERROR_CANCELLED, MDC_ERROR_OUT_OF_MEMORY, MDC_ERROR_INVALID_ARGUMENT,
 * or MDC_ERROR_LIMIT_EXCEEDED for a mesh of more than 2^29 - 1 triangles
 * (the contraction counts an edge's triangles in 29 bits; max_faces above
 * that can load such a mesh, not decompose it); a mesh without triangles
 * gives one component holding every input face. */
MDC_API mdc_status mdc_decompose(const mdc_mesh *mesh, const mdc_decomp_params *params,
                                 mdc_decomp **out, mdc_diag *diag);

/* Frees a decomposition. Accepts NULL. */
MDC_API void mdc_decomp_free(mdc_decomp *decomp);

/* Number of components (0 when last_stage stopped before them). */
MDC_API size_t mdc_decomp_component_count(const mdc_decomp *decomp);

/* input_face_count labels in 0 .. component_count-1, one per input face.
 * NULL when last_stage stopped before the components. */
MDC_API const uint32_t *mdc_decomp_face_labels(const mdc_decomp *decomp);

/* The input faces of each component, CSR: *offsets gets component_count+1
 * entries; returns the items (input face indices, increasing per
 * component). */
MDC_API const uint32_t *mdc_decomp_component_faces(const mdc_decomp *decomp,
                                                    const uint32_t **offsets);

typedef struct mdc_component_info {
    size_t struct_size;        /* set by the caller: sizeof */
    uint64_t faces;            /* input faces */
    double area;
    double centroid[3];        /* area-weighted */
    double bbox_min[3];
    double bbox_max[3];
    uint32_t part;             /* connected part of the mesh */
    /* The branch whose sweep cut this component out, and its interval
     * [t_begin, t_end] along the sweep (arc length from the branch's leaf).
     * branch is MDC_MESH_NONE for what was left when the tree was empty. */
    uint32_t branch;
    double t_begin;
    double t_end;
} mdc_component_info;

MDC_API mdc_status mdc_decomp_get_component(const mdc_decomp *decomp, size_t component,
                                            mdc_component_info *info);

/* The mesh with cut triangles split, when split_cut_triangles was set.
 *
 * A component the sweep cuts out takes every triangle its closing plane
 * has reached, so by default its boundary is the ring of triangles that
 * straddle the plane, and the labels above (per input face) follow that.
 * The split mesh cuts those triangles along the plane instead: the piece
 * on the component's side keeps its label, the piece beyond takes the
 * label of the component beyond. It is the kept (cleaned) mesh with new
 * vertices: positions 0 .. mdc_mesh_vertex_count()-1 are the mesh's own,
 * the cut points follow. It stays conforming (a cut edge is cut at one
 * point for every triangle around it; a triangle that only borders a cut
 * edge is split there and keeps its label) and keeps each triangle's
 * winding. A cut within 0.1% of an edge's end is not made: the end counts
 * as lying on the plane, and a triangle the plane only grazes that way
 * goes whole to the side its centroid lies on. Labels are those of
 * mdc_decomp_face_labels' components; the per-input-face results are not
 * changed by the split. Triangles follow the kept triangles' order, the
 * pieces of one triangle together.
 * Every array is owned by the decomposition. */
typedef struct mdc_split_mesh {
    size_t struct_size;          /* set by the caller: sizeof */
    size_t vertex_count;
    const double *positions;     /* 3 * vertex_count, the mesh's coordinates */
    size_t triangle_count;
    const uint32_t *triangles;   /* 3 * triangle_count vertex indices */
    const uint32_t *labels;      /* component of each triangle */
    const uint32_t *input_faces; /* input face each triangle is a piece of */
} mdc_split_mesh;

/* Fails with MDC_ERROR_INVALID_ARGUMENT when decomp or out is NULL, or the
 * decomposition was made without split_cut_triangles or stopped before its
 * components; MDC_ERROR_STRUCT_SIZE when out->struct_size is unknown. */
MDC_API mdc_status mdc_decomp_get_split_mesh(const mdc_decomp *decomp, mdc_split_mesh *out);

/* Wall-clock seconds a stage took (0 for stages not run). */
MDC_API double mdc_decomp_stage_seconds(const mdc_decomp *decomp, mdc_stage stage);

#ifdef __cplusplus
}
#endif

#endif /* MESHDECOMP_H */
