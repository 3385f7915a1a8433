/* Robustness (issue 7, docs/robustness.md), sections 2 and 3:
 *  - limits: files whose headers lie never drive an allocation the bytes
 *    cannot justify; size arithmetic that would overflow is refused; every
 *    limit of mdc_mesh_params is enforced by every reader;
 *  - pathological meshes (a vertex of 100k triangles, a million copies of
 *    one triangle, coincident vertices, a 1e-9 sliver) finish with an
 *    answer or a clear error; each has its own ctest entry whose timeout
 *    is the only measure of time (nothing here asserts on time);
 *  - geometry and topology trouble: every case of the issue either
 *    decomposes sensibly (robust_common.h) or fails with the precise
 *    error; and labels do not depend on the mesh's scale, position or
 *    winding.
 * Run with test names to run only those; RUN_NAMED tests (the slow
 * pathological meshes) run only when named, each from its ctest entry. */
#include "robust_common.h"

#include <limits.h>

/* ---- an allocator that refuses any single allocation above a cap ---------- */

typedef struct cap_alloc {
    size_t cap;      /* refuse a request above this */
    size_t largest;  /* the largest request seen */
    long refused;
    long live;
} cap_alloc;

typedef struct cap_block {
    size_t size, pad;
} cap_block;

static void *cap_malloc(void *user, size_t n)
{
    cap_alloc *c = (cap_alloc *)user;
    cap_block *b;
    if (n > c->largest) c->largest = n;
    if (n > c->cap) {
        c->refused++;
        return NULL;
    }
    b = (cap_block *)malloc(sizeof *b + n);
    if (!b) return NULL;
    b->size = n;
    c->live++;
    return b + 1;
}

static void *cap_realloc(void *user, void *p, size_t n)
{
    cap_alloc *c = (cap_alloc *)user;
    cap_block *b;
    if (!p) return cap_malloc(user, n);
    if (n > c->largest) c->largest = n;
    if (n > c->cap) {
        c->refused++;
        return NULL;
    }
    b = (cap_block *)realloc((cap_block *)p - 1, sizeof *b + n);
    if (!b) return NULL;
    b->size = n;
    return b + 1;
}

static void cap_free(void *user, void *p)
{
    cap_alloc *c = (cap_alloc *)user;
    if (!p) return;
    c->live--;
    free((cap_block *)p - 1);
}

static mdc_allocator cap_make(cap_alloc *c, size_t cap)
{
    mdc_allocator a = {cap_malloc, cap_realloc, cap_free, c};
    memset(c, 0, sizeof *c);
    c->cap = cap;
    return a;
}

/* Reads a buffer as a file would be read (in memory), through an allocator
 * capped at `cap` bytes per allocation. */
static mdc_status read_capped(const void *data, size_t size, mdc_format f, size_t cap, cap_alloc *c,
                              mdc_diag *d)
{
    mdc_allocator a = cap_make(c, cap);
    mdc_mesh_params p;
    mdc_mesh *m = NULL;
    mdc_status st;
    MDC_MESH_PARAMS_INIT(&p);
    p.allocator = &a;
    st = mdc_mesh_read_memory(data, size, f, &p, &m, d);
    mdc_mesh_free(m);
    return st;
}

/* ---- 2. limits --------------------------------------------------------------- */

/* Files whose counts claim far more than their bytes hold: the readers
 * must say so (truncated, or a limit) before allocating for the claim. An
 * allocator refusing anything above 64 KiB proves that nothing was
 * allocated for the claimed counts. */
TEST(lying_headers_allocate_nothing_for_the_lie)
{
    static const char off_counts[] = "OFF\n200000000 100000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    static const char off_polygon[] = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n60000 0 1 2\n";
    static const char ply_vertices[] = "ply\nformat ascii 1.0\nelement vertex 200000000\nproperty float x\n"
                                       "property float y\nproperty float z\nelement face 1\n"
                                       "property list uchar int vertex_indices\nend_header\n0 0 0\n";
    static const char ply_faces_head[] = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                                       "property float x\nproperty float y\nproperty float z\n"
                                       "element face 250000000\nproperty list uchar int vertex_indices\n"
                                       "end_header\n";
    static const char ply_uint_list[] = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                        "property float y\nproperty float z\nelement face 1\n"
                                        "property list uint int vertex_indices\nend_header\n"
                                        "0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n";
    static const char ply_polygon[] = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                      "property float y\nproperty float z\nelement face 1\n"
                                      "property list ushort int vertex_indices\nend_header\n"
                                      "0 0 0\n1 0 0\n0 1 0\n60000 0 1 2\n";
    static const char obj_far_index[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 200000000\n";
    /* binary: three vertices of zeros, then nothing of the faces */
    unsigned char ply_faces_le[sizeof ply_faces_head - 1 + 36];
    const struct {
        const char *name;
        const void *data;
        size_t size;
        mdc_format format;
    } files[] = {
        {"off counts", off_counts, sizeof off_counts - 1, MDC_FORMAT_OFF},
        {"off polygon", off_polygon, sizeof off_polygon - 1, MDC_FORMAT_OFF},
        {"ply vertices", ply_vertices, sizeof ply_vertices - 1, MDC_FORMAT_PLY},
        {"ply faces", ply_faces_le, sizeof ply_faces_le, MDC_FORMAT_PLY},
        {"ply polygon", ply_polygon, sizeof ply_polygon - 1, MDC_FORMAT_PLY},
        {"ply uint list", ply_uint_list, sizeof ply_uint_list - 1, MDC_FORMAT_PLY},
        {"obj index", obj_far_index, sizeof obj_far_index - 1, MDC_FORMAT_OBJ},
    };
    unsigned char stl[84 + 50];
    memcpy(ply_faces_le, ply_faces_head, sizeof ply_faces_head - 1);
    memset(ply_faces_le + sizeof ply_faces_head - 1, 0, 36);
    memset(stl, 0, sizeof stl);
    memcpy(stl, "binary", 6);
    stl[80] = 0xff; /* 2^31 - 1 triangles, one present */
    stl[81] = 0xff;
    stl[82] = 0xff;
    stl[83] = 0x7f;
    for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) {
        cap_alloc c;
        mdc_diag d;
        mdc_status st = read_capped(files[i].data, files[i].size, files[i].format, 65536, &c, &d);
        printf("  %-14s %-28s largest allocation %zu: %s\n", files[i].name, mdc_status_name(st), c.largest,
               d.message);
        ASSERT_NE(st, MDC_OK);
        ASSERT_NE(st, MDC_ERROR_OUT_OF_MEMORY);
        ASSERT_EQ(c.refused, 0);
        ASSERT_EQ(c.live, 0);
    }
    {
        cap_alloc c;
        mdc_diag d;
        mdc_status st = read_capped(stl, sizeof stl, MDC_FORMAT_STL_BINARY, 65536, &c, &d);
        printf("  %-14s %-28s largest allocation %zu: %s\n", "stl count", mdc_status_name(st), c.largest,
               d.message);
        ASSERT_STATUS(st, MDC_ERROR_TRUNCATED);
        ASSERT_EQ(c.refused, 0);
    }
    {
        /* .seg: an expected count of a billion labels with three present */
        cap_alloc c;
        mdc_allocator a = cap_make(&c, 65536);
        uint32_t *labels = NULL;
        size_t n = 0;
        ASSERT_STATUS(mdc_seg_read_memory("0\n1\n2\n", 6, 1000000000, &a, &labels, &n, NULL),
                      MDC_ERROR_SIZE_MISMATCH);
        ASSERT_EQ(c.refused, 0);
        ASSERT_TRUE(labels == NULL);
    }
}

/* Every hostile file (tests/hostile and, when present, ../shared's), read
 * with single allocations capped at 64 bytes per file byte plus 2 MiB:
 * no file gets out of memory, so no count drove an unjustified allocation
 * (the fuzz targets check the same bound on every input they make). */
static int hostile_dir(const char *dir, int *files)
{
    char manifest[1024], line[4096];
    FILE *f;
    snprintf(manifest, sizeof manifest, "%s/MANIFEST.tsv", dir);
    f = fopen(manifest, "r");
    if (!f) return -1;
    while (fgets(line, sizeof line, f)) {
        char path[1024 + sizeof line], *tab = strchr(line, '\t');
        unsigned char *data;
        size_t size = 0;
        if (!tab || strncmp(line, "file\t", 5) == 0) continue;
        *tab = 0;
        snprintf(path, sizeof path, "%s/%s", dir, line);
        data = test_read_file(path, &size);
        if (!data) continue;
        if (strstr(line, ".seg") == NULL) {
            cap_alloc c;
            mdc_status st = read_capped(data, size, mdc_format_from_path(line), 64 * size + ((size_t)2 << 20), &c,
                                        NULL);
            if (st == MDC_ERROR_OUT_OF_MEMORY || c.refused || c.live) {
                printf("  %s: %s, largest allocation %zu for %zu bytes\n", line, mdc_status_name(st), c.largest,
                       size);
                free(data);
                fclose(f);
                return 0;
            }
            ++*files;
        }
        free(data);
    }
    fclose(f);
    return 1;
}

TEST(hostile_files_allocate_what_their_bytes_justify)
{
    int files = 0;
    ASSERT_EQ(hostile_dir(MDC_TEST_SOURCE_DIR "/tests/hostile", &files), 1);
    if (hostile_dir(MDC_TEST_SHARED_DIR "/data/hostile", &files) < 0) printf("  skip: ../shared has no hostile files\n");
    printf("  %d files\n", files);
    ASSERT_GE(files, 100);
}

/* Counts and strides whose products overflow are refused before anything
 * is read or allocated (the arrays passed are far smaller than claimed:
 * reading them would crash). */
TEST(size_arithmetic_overflow_is_refused)
{
    const double v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const uint32_t t[3] = {0, 1, 2};
    mdc_mesh_params p;
    mdc_mesh *m = NULL;
    mdc_diag d;
    MDC_MESH_PARAMS_INIT(&p);
    /* limits clamp at 2^32 - 2 whatever is asked */
    p.max_vertices = UINT64_MAX;
    p.max_faces = UINT64_MAX;
    ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, SIZE_MAX, 0, t, 1, &p, &m, &d), MDC_ERROR_LIMIT_EXCEEDED);
    ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 3, 0, t, SIZE_MAX / 3 + 1, &p, &m, &d), MDC_ERROR_LIMIT_EXCEEDED);
    ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 3, 0, t, SIZE_MAX, &p, &m, &d), MDC_ERROR_LIMIT_EXCEEDED);
    ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, (size_t)1 << 33, 0, t, 1, &p, &m, &d), MDC_ERROR_LIMIT_EXCEEDED);
    ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 3, 0, t, (size_t)1 << 33, &p, &m, &d), MDC_ERROR_LIMIT_EXCEEDED);
    ASSERT_TRUE(m == NULL);
    {
        /* the renderer and the PNG writer: rows beyond the address space */
        mdc_render_params rp;
        unsigned char px[4 * 4] = {0};
        MDC_RENDER_PARAMS_INIT(&rp);
        rp.width = 1;
        rp.height = 3;
        ASSERT_STATUS(mdc_render(v, 3, t, SIZE_MAX, &rp, &(mdc_image){0}, &d), MDC_ERROR_LIMIT_EXCEEDED);
        ASSERT_STATUS(mdc_render_to_buffer(v, 3, t, 1, &rp, px, SIZE_MAX / 2, &d), MDC_ERROR_INVALID_ARGUMENT);
        ASSERT_STATUS(mdc_png_write(px, 1, 3, SIZE_MAX / 2, 4, NULL, NULL, NULL, &d), MDC_ERROR_INVALID_ARGUMENT);
        ASSERT_STATUS(mdc_image_create(MDC_IMAGE_MAX_SIDE + 1, 1, NULL, NULL, &(mdc_image){0}, &d),
                      MDC_ERROR_LIMIT_EXCEEDED);
    }
}

/* A sink into a growing buffer. */
typedef struct membuf {
    unsigned char *p;
    size_t n;
} membuf;

static int membuf_write(void *user, const void *data, size_t n)
{
    membuf *b = (membuf *)user;
    unsigned char *q = (unsigned char *)realloc(b->p, b->n + n);
    if (!q) return 1;
    memcpy(q + b->n, data, n);
    b->p = q;
    b->n += n;
    return 0;
}

static int sink_null(void *user, const void *data, size_t n)
{
    (void)user;
    (void)data;
    (void)n;
    return 0;
}

/* The PNG writer with a stride whose last row would wrap around. */
TEST(png_stride_overflow_is_refused)
{
    unsigned char px[16] = {0};
    mdc_diag d;
    ASSERT_STATUS(mdc_png_write(px, 1, 3, SIZE_MAX / 2, 4, NULL, sink_null, NULL, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_png_write(px, 1, 2, SIZE_MAX - 2, 3, NULL, sink_null, NULL, &d), MDC_ERROR_INVALID_ARGUMENT);
    /* a stride that fits is fine */
    ASSERT_STATUS(mdc_png_write(px, 1, 2, 8, 4, NULL, sink_null, NULL, &d), MDC_OK);
}

/* A stride whose (vertex_count - 1) * stride overflows is refused before
 * any point is read (it once read point 1 at a wild address). */
TEST(mesh_create_stride_overflow_is_refused)
{
    const double v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const uint32_t t[3] = {0, 1, 2};
    mdc_mesh *m = NULL;
    ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 3, SIZE_MAX / 2 + 1, t, 1, NULL, &m, NULL),
                  MDC_ERROR_INVALID_ARGUMENT);
}

/* Each limit of mdc_mesh_params, through each reader and mdc_mesh_create:
 * MDC_ERROR_LIMIT_EXCEEDED, and the same files read with the defaults. */
static mdc_status read_limited(const char *data, size_t size, mdc_format f, int which, uint64_t value,
                               mdc_diag *d)
{
    mdc_mesh_params p;
    mdc_mesh *m = NULL;
    mdc_status st;
    MDC_MESH_PARAMS_INIT(&p);
    switch (which) {
    case 0: p.max_vertices = value; break;
    case 1: p.max_faces = value; break;
    case 2: p.max_polygon_vertices = (uint32_t)value; break;
    case 3: p.max_line_length = (uint32_t)value; break;
    default: break;
    }
    st = mdc_mesh_read_memory(data, size, f, &p, &m, d);
    mdc_mesh_free(m);
    return st;
}

TEST(parameter_limits_are_enforced)
{
    /* a hexagon (one polygon of 6, fan-triangulated to 4 triangles) with a
     * comment line and a vertex line of 40 bytes or more, in each text
     * format (comment lines are exempt from the line limit, data lines are
     * not) */
    static const char obj[] = "# a comment line that is forty bytes long\n"
                              "v 0.000000000000000000000000000000000000 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 2 0\nv -1 1 0\nf 1 2 3 4 5 6\n";
    static const char off[] = "OFF\n# a comment line that is forty bytes long\n6 1 0\n"
                              "0.000000000000000000000000000000000000 0 0\n1 0 0\n2 1 0\n1 2 0\n0 2 0\n-1 1 0\n6 0 1 2 3 4 5\n";
    static const char ply[] = "ply\nformat ascii 1.0\ncomment a comment line that is forty bytes\n"
                              "element vertex 6\nproperty double x\nproperty double y\n"
                              "property double z\nelement face 1\nproperty list uchar int vertex_indices\n"
                              "end_header\n0.000000000000000000000000000000000000 0 0\n1 0 0\n2 1 0\n1 2 0\n0 2 0\n-1 1 0\n6 0 1 2 3 4 5\n";
    static const char stl[] = "solid a name that makes this line forty bytes\n"
                              "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                              "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\n"
                              "vertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n";
    const struct {
        const char *name, *data;
        size_t size;
        mdc_format f;
        uint64_t nv, nf; /* what the file holds: vertices, triangles */
        int polygon;     /* largest polygon, or 0 when the format has none */
    } files[] = {
        {"obj", obj, sizeof obj - 1, MDC_FORMAT_OBJ, 6, 4, 6},
        {"off", off, sizeof off - 1, MDC_FORMAT_OFF, 6, 4, 6},
        {"ply", ply, sizeof ply - 1, MDC_FORMAT_PLY, 6, 4, 6},
        {"stl", stl, sizeof stl - 1, MDC_FORMAT_STL_ASCII, 6, 2, 3},
    };
    for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) {
        mdc_diag d;
        ASSERT_STATUS(read_limited(files[i].data, files[i].size, files[i].f, -1, 0, &d), MDC_OK);
        /* at the limit: fine; one below: refused */
        ASSERT_STATUS(read_limited(files[i].data, files[i].size, files[i].f, 0, files[i].nv, &d), MDC_OK);
        ASSERT_STATUS(read_limited(files[i].data, files[i].size, files[i].f, 0, files[i].nv - 1, &d),
                      MDC_ERROR_LIMIT_EXCEEDED);
        ASSERT_STATUS(read_limited(files[i].data, files[i].size, files[i].f, 1, files[i].nf, &d), MDC_OK);
        ASSERT_STATUS(read_limited(files[i].data, files[i].size, files[i].f, 1, files[i].nf - 1, &d),
                      MDC_ERROR_LIMIT_EXCEEDED);
        /* polygons: 3 is the smallest limit there is (lower values mean 3) */
        if (files[i].polygon > 3) {
            ASSERT_STATUS(read_limited(files[i].data, files[i].size, files[i].f, 2, (uint64_t)files[i].polygon, &d),
                          MDC_OK);
            ASSERT_STATUS(read_limited(files[i].data, files[i].size, files[i].f, 2,
                                       (uint64_t)files[i].polygon - 1, &d),
                          MDC_ERROR_LIMIT_EXCEEDED);
        }
        {
            /* lines: the longest that carries data passes at its length and
             * fails one below (comment lines are exempt from the limit) */
            size_t longest = 0, run = 0, start = 0;
            for (size_t k = 0; k <= files[i].size; ++k) {
                if (k < files[i].size && files[i].data[k] != '\n') {
                    ++run;
                    continue;
                }
                {
                    const char *ln = (const char *)files[i].data + start;
                    int comment = run > 0 && (ln[0] == '#' || (run >= 8 && strncmp(ln, "comment ", 8) == 0) ||
                                              (run >= 9 && strncmp(ln, "obj_info ", 9) == 0));
                    if (!comment && run > longest) longest = run;
                }
                run = 0;
                start = k + 1;
            }
            ASSERT_GE(longest, 40);
            ASSERT_STATUS(read_limited(files[i].data, files[i].size, files[i].f, 3, longest, &d), MDC_OK);
            ASSERT_STATUS(read_limited(files[i].data, files[i].size, files[i].f, 3, longest - 1, &d),
                          MDC_ERROR_LIMIT_EXCEEDED);
            ASSERT_NE(d.line, MDC_DIAG_NONE);
        }
    }
    {
        /* binary formats (written by the library): the counts against the
         * limits; and mdc_mesh_create */
        const double v[18] = {0, 0, 0, 1, 0, 0, 2, 1, 0, 1, 2, 0, 0, 2, 0, -1, 1, 0};
        const uint32_t t[12] = {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 5};
        const mdc_format fmt[3] = {MDC_FORMAT_PLY_BINARY_LE, MDC_FORMAT_PLY_BINARY_BE, MDC_FORMAT_STL_BINARY};
        const uint64_t nv[3] = {6, 6, 12}; /* STL: three vertices per facet */
        mdc_mesh *m = NULL;
        mdc_mesh_params p;
        mdc_diag d;
        MDC_MESH_PARAMS_INIT(&p);
        ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 6, 0, t, 4, &p, &m, &d), MDC_OK);
        for (int k = 0; k < 3; ++k) {
            membuf b = {NULL, 0};
            ASSERT_STATUS(mdc_mesh_write(m, fmt[k], NULL, NULL, membuf_write, &b, &d), MDC_OK);
            ASSERT_STATUS(read_limited((const char *)b.p, b.n, fmt[k], -1, 0, &d), MDC_OK);
            ASSERT_STATUS(read_limited((const char *)b.p, b.n, fmt[k], 0, nv[k], &d), MDC_OK);
            ASSERT_STATUS(read_limited((const char *)b.p, b.n, fmt[k], 0, nv[k] - 1, &d), MDC_ERROR_LIMIT_EXCEEDED);
            ASSERT_STATUS(read_limited((const char *)b.p, b.n, fmt[k], 1, 3, &d), MDC_ERROR_LIMIT_EXCEEDED);
            free(b.p);
        }
        mdc_mesh_free(m);
        m = NULL;
        p.max_vertices = 5;
        ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 6, 0, t, 4, &p, &m, &d), MDC_ERROR_LIMIT_EXCEEDED);
        p.max_vertices = 6;
        p.max_faces = 3;
        ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 6, 0, t, 4, &p, &m, &d), MDC_ERROR_LIMIT_EXCEEDED);
        ASSERT_TRUE(m == NULL);
    }
}

/* ---- 2. pathological meshes (each its own ctest entry) ---------------------- */

/* Creates the mesh (cleanup, weld), decomposes it, and checks that it
 * either gives a sensible result or fails with an error other than out of
 * memory; prints the times (not asserted: ctest's timeout is the measure). */
static int run_pathological(const char *what, const rb_soup *s, int cleanup, double weld)
{
    mdc_status st;
    double t0 = rb_now(), t1, t2;
    mdc_mesh *m = rb_mesh(s, cleanup, weld, &st);
    mdc_decomp *d = NULL;
    int ok = 1;
    t1 = rb_now();
    if (st != MDC_OK) {
        printf("  %s: mdc_mesh_create: %s\n", what, mdc_status_name(st));
        return st != MDC_ERROR_OUT_OF_MEMORY;
    }
    d = rb_decompose(m, &st);
    t2 = rb_now();
    if (st == MDC_OK) ok = rb_sensible(m, d);
    else ok = st != MDC_ERROR_OUT_OF_MEMORY;
    printf("  %s: %zu of %zu triangles kept, %zu parts; create %.2f s, decompose %.2f s: %s, %zu components\n",
           what, mdc_mesh_triangle_count(m), mdc_mesh_input_face_count(m), mdc_mesh_part_count(m), t1 - t0,
           t2 - t1, mdc_status_name(st), mdc_decomp_component_count(d));
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    return ok;
}

#define FAN 100000

/* A disc of 100k triangles around one vertex: open, the centre in all. */
TEST(fan_open_100k)
{
    rb_soup s;
    memset(&s, 0, sizeof s);
    rb_vert(&s, 0, 0, 0);
    for (int i = 0; i < FAN; ++i) {
        const double a = 6.283185307179586 * i / FAN;
        rb_vert(&s, cos(a), sin(a), 0);
    }
    for (uint32_t i = 0; i < FAN; ++i) rb_tri(&s, 0, 1 + i, 1 + (i + 1) % FAN);
    ASSERT_TRUE(run_pathological("disc fan", &s, 1, 1e-7));
    ASSERT_TRUE(run_pathological("disc fan, no cleanup", &s, 0, 0));
    rb_soup_free(&s);
}

/* A closed cone: apex and base centre each in 100k triangles. */
TEST(fan_closed_100k)
{
    rb_soup s;
    memset(&s, 0, sizeof s);
    rb_vert(&s, 0, 0, 1);
    rb_vert(&s, 0, 0, 0);
    for (int i = 0; i < FAN; ++i) {
        const double a = 6.283185307179586 * i / FAN;
        rb_vert(&s, cos(a), sin(a), 0);
    }
    for (uint32_t i = 0; i < FAN; ++i) {
        rb_tri(&s, 0, 2 + i, 2 + (i + 1) % FAN);
        rb_tri(&s, 1, 2 + (i + 1) % FAN, 2 + i);
    }
    ASSERT_TRUE(run_pathological("cone", &s, 1, 1e-7));
    rb_soup_free(&s);
}

/* A million copies of one triangle. */
static void copies(rb_soup *s)
{
    memset(s, 0, sizeof *s);
    rb_vert(s, 0, 0, 0);
    rb_vert(s, 1, 0, 0);
    rb_vert(s, 0, 1, 0);
    for (int i = 0; i < 1000000; ++i) rb_tri(s, 0, 1, 2);
}

TEST(copies_1e6_cleanup)
{
    rb_soup s;
    mdc_status st;
    mdc_mesh *m;
    copies(&s);
    m = rb_mesh(&s, 1, 1e-7, &st);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_EQ(mdc_mesh_triangle_count(m), 1);
    ASSERT_EQ(mdc_mesh_input_face_map(m)[999999], 0);
    mdc_mesh_free(m);
    ASSERT_TRUE(run_pathological("1e6 copies", &s, 1, 1e-7));
    rb_soup_free(&s);
}

TEST(copies_1e6_no_cleanup)
{
    rb_soup s;
    copies(&s);
    ASSERT_TRUE(run_pathological("1e6 copies, no cleanup", &s, 0, 0));
    rb_soup_free(&s);
}

/* 30000 vertices at one point, 10000 triangles of three different ones. */
TEST(coincident_vertices)
{
    rb_soup s;
    mdc_status st;
    mdc_mesh *m;
    mdc_decomp *d;
    memset(&s, 0, sizeof s);
    for (int i = 0; i < 30000; ++i) rb_vert(&s, 0.25, -3, 7);
    for (uint32_t i = 0; i < 10000; ++i) rb_tri(&s, 3 * i, 3 * i + 1, 3 * i + 2);
    /* cleanup welds them all: no triangle is left, and the decomposition
     * is one component of every input face, as documented */
    m = rb_mesh(&s, 1, 1e-7, &st);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_EQ(mdc_mesh_triangle_count(m), 0);
    d = rb_decompose(m, &st);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_EQ(mdc_decomp_component_count(d), 1);
    for (size_t f = 0; f < 10000; ++f) ASSERT_EQ(mdc_decomp_face_labels(d)[f], 0);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    ASSERT_TRUE(run_pathological("coincident, no cleanup", &s, 0, 0));
    rb_soup_free(&s);
}

/* A slab 1 x 1 x 1e-9 of 2 x 80 x 80 grid squares and its rim. */
static void sliver(rb_soup *s)
{
    const int n = 80;
    memset(s, 0, sizeof *s);
    for (int z = 0; z < 2; ++z)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) rb_vert(s, (double)i / n, (double)j / n, z ? 1e-9 : 0.0);
    for (uint32_t z = 0; z < 2; ++z)
        for (uint32_t j = 0; j < (uint32_t)n; ++j)
            for (uint32_t i = 0; i < (uint32_t)n; ++i) {
                const uint32_t o = z * (uint32_t)((n + 1) * (n + 1)), a = o + j * (n + 1) + i, b = a + 1,
                               c = a + (n + 1), e = c + 1;
                if (z) {
                    rb_tri(s, a, b, e);
                    rb_tri(s, a, e, c);
                } else {
                    rb_tri(s, a, e, b);
                    rb_tri(s, a, c, e);
                }
            }
    {
        /* the rim: walk the border of the grid, joining bottom and top */
        const uint32_t top = (uint32_t)((n + 1) * (n + 1));
        uint32_t ring[4 * 80], k = 0;
        for (int i = 0; i < n; ++i) ring[k++] = (uint32_t)i;
        for (int j = 0; j < n; ++j) ring[k++] = (uint32_t)(j * (n + 1) + n);
        for (int i = n; i > 0; --i) ring[k++] = (uint32_t)(n * (n + 1) + i);
        for (int j = n; j > 0; --j) ring[k++] = (uint32_t)(j * (n + 1));
        for (uint32_t r = 0; r < k; ++r) {
            const uint32_t a = ring[r], b = ring[(r + 1) % k];
            rb_tri(s, a, b, b + top);
            rb_tri(s, a, b + top, a + top);
        }
    }
}

TEST(sliver_cleanup)
{
    rb_soup s;
    mdc_status st;
    mdc_mesh *m;
    sliver(&s);
    /* the default weld (1e-7 of the diagonal) welds the faces together:
     * what is left is flat and has no rim */
    m = rb_mesh(&s, 1, 1e-7, &st);
    ASSERT_STATUS(st, MDC_OK);
    printf("  welded: %zu of %zu vertices, %zu of %zu triangles\n", mdc_mesh_vertex_count(m),
           mdc_mesh_input_vertex_count(m), mdc_mesh_triangle_count(m), mdc_mesh_input_face_count(m));
    ASSERT_LE(mdc_mesh_vertex_count(m), 81 * 81);
    mdc_mesh_free(m);
    ASSERT_TRUE(run_pathological("sliver, default weld", &s, 1, 1e-7));
    rb_soup_free(&s);
}

TEST(sliver_no_weld)
{
    rb_soup s;
    mdc_status st;
    mdc_mesh *m;
    mdc_mesh_stats ms;
    sliver(&s);
    m = rb_mesh(&s, 1, 0.0, &st);
    ASSERT_STATUS(st, MDC_OK);
    ms.struct_size = sizeof ms;
    mdc_mesh_get_stats(m, &ms);
    /* nothing welds: a closed slab */
    ASSERT_EQ(ms.vertices, 2 * 81 * 81);
    ASSERT_EQ(ms.boundary_edges, 0);
    ASSERT_EQ(ms.closed_parts, 1);
    mdc_mesh_free(m);
    ASSERT_TRUE(run_pathological("sliver, weld 0", &s, 1, 0.0));
    ASSERT_TRUE(run_pathological("sliver, no cleanup", &s, 0, 0.0));
    rb_soup_free(&s);
}

/* ---- 3. geometry and topology trouble ----------------------------------------- */

static mdc_mesh_stats stats_of(const mdc_mesh *m)
{
    mdc_mesh_stats s;
    s.struct_size = sizeof s;
    mdc_mesh_get_stats(m, &s);
    return s;
}

/* Number of components whose kept triangles do not form one piece
 * (joined through shared vertices); reported, not asserted: nothing in
 * the header promises connected components. */
static size_t disconnected_components(const mdc_mesh *m, const mdc_decomp *d)
{
    const size_t nf = mdc_mesh_triangle_count(m), nv = mdc_mesh_vertex_count(m);
    const uint32_t *tri = mdc_mesh_triangles(m), *fm = mdc_mesh_face_map(m), *lab = mdc_decomp_face_labels(d);
    const size_t nc = mdc_decomp_component_count(d);
    uint32_t *parent = (uint32_t *)malloc((nv + 1) * sizeof(uint32_t));
    size_t bad = 0;
    if (!parent) abort();
    for (size_t c = 0; c < nc && c < 500; ++c) {
        uint32_t first = UINT32_MAX;
        for (size_t v = 0; v < nv; ++v) parent[v] = (uint32_t)v;
        for (size_t t = 0; t < nf; ++t) {
            if (lab[fm[t]] != c) continue;
            for (int k = 1; k < 3; ++k) {
                uint32_t a = tri[3 * t], b = tri[3 * t + k];
                while (parent[a] != a) a = parent[a];
                while (parent[b] != b) b = parent[b];
                if (a != b) parent[a > b ? a : b] = a < b ? a : b;
            }
        }
        for (size_t t = 0; t < nf; ++t) {
            uint32_t a;
            if (lab[fm[t]] != c) continue;
            a = tri[3 * t];
            while (parent[a] != a) a = parent[a];
            if (first == UINT32_MAX) {
                first = a;
            } else if (a != first) {
                ++bad;
                break;
            }
        }
    }
    free(parent);
    return bad;
}

/* Decomposes and checks the result is sensible; returns the decomposition
 * (NULL on failure, with the test failed). */
static mdc_decomp *decompose_sensibly(const mdc_mesh *m)
{
    mdc_status st;
    mdc_decomp *d = rb_decompose(m, &st);
    if (st != MDC_OK) return NULL;
    if (!rb_sensible(m, d)) {
        mdc_decomp_free(d);
        return NULL;
    }
    {
        size_t bad = disconnected_components(m, d);
        if (bad) printf("  %zu of %zu components are not in one piece\n", bad, mdc_decomp_component_count(d));
    }
    return d;
}

TEST(nonmanifold_edge_and_vertex)
{
    rb_soup s;
    mdc_status st;
    mdc_mesh *m;
    mdc_decomp *d;
    mdc_mesh_stats ms;
    memset(&s, 0, sizeof s);
    /* a box with a fin on one edge: that edge has three triangles */
    rb_box(&s, 0, 0, 0, 1, 1, 1);
    rb_tri(&s, 0, 1, rb_vert(&s, 0.5, -1, -1));
    /* and a second box touching the first at a corner only */
    rb_box(&s, 1, 1, 1, 1, 1, 1);
    m = rb_mesh(&s, 1, 1e-7, &st);
    ASSERT_STATUS(st, MDC_OK);
    ms = stats_of(m);
    ASSERT_EQ(ms.nonmanifold_edges, 1);
    ASSERT_GE(ms.nonmanifold_vertices, 1);
    ASSERT_EQ(ms.parts, 1); /* parts join through shared vertices */
    d = decompose_sensibly(m);
    ASSERT_TRUE(d != NULL);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    rb_soup_free(&s);
}

TEST(closed_parts_sharing_an_edge_or_a_vertex)
{
    for (int shared = 0; shared < 2; ++shared) {
        rb_soup s;
        mdc_status st;
        mdc_mesh *m;
        mdc_decomp *d;
        mdc_mesh_stats ms;
        memset(&s, 0, sizeof s);
        rb_box(&s, 0, 0, 0, 1, 1, 1);
        /* the second box shares the edge x = y = 1, or the corner (1,1,1) */
        if (shared == 0) rb_box(&s, 1, 1, 0, 1, 1, 1);
        else rb_box(&s, 1, 1, 1, 1, 1, 1);
        m = rb_mesh(&s, 1, 1e-7, &st);
        ASSERT_STATUS(st, MDC_OK);
        ms = stats_of(m);
        ASSERT_EQ(ms.parts, 1);
        /* an edge of four triangles; or a vertex whose triangles form two
         * fans (the ends of a shared edge are joined through it) */
        ASSERT_EQ(ms.nonmanifold_edges, shared == 0 ? 1 : 0);
        ASSERT_EQ(ms.nonmanifold_vertices, shared == 0 ? 0 : 1);
        ASSERT_EQ(ms.boundary_edges, 0);
        d = decompose_sensibly(m);
        ASSERT_TRUE(d != NULL);
        printf("  two boxes sharing %s: %zu components\n", shared ? "a vertex" : "an edge",
               mdc_decomp_component_count(d));
        mdc_decomp_free(d);
        mdc_mesh_free(m);
        rb_soup_free(&s);
    }
}

TEST(open_meshes)
{
    /* a 30 x 30 grid, and a capsule with its two caps removed */
    rb_soup s;
    mdc_status st;
    mdc_mesh *m;
    mdc_decomp *d;
    mdc_shape *sh = rb_shape("capsule", 2000);
    memset(&s, 0, sizeof s);
    for (int j = 0; j <= 30; ++j)
        for (int i = 0; i <= 30; ++i) rb_vert(&s, i, j, 0.1 * sin(i) * cos(j));
    for (uint32_t j = 0; j < 30; ++j)
        for (uint32_t i = 0; i < 30; ++i) {
            uint32_t a = j * 31 + i;
            rb_tri(&s, a, a + 1, a + 32);
            rb_tri(&s, a, a + 32, a + 31);
        }
    m = rb_mesh(&s, 1, 1e-7, &st);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_EQ(stats_of(m).boundary_edges, 120);
    d = decompose_sensibly(m);
    ASSERT_TRUE(d != NULL);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    rb_soup_free(&s);
    ASSERT_TRUE(sh != NULL);
    {
        /* keep the triangles whose centroid lies in the middle 60% of the
         * capsule's long axis (x) */
        double lo = DBL_MAX, hi = -DBL_MAX;
        for (size_t v = 0; v < sh->vertex_count; ++v) {
            if (sh->positions[3 * v] < lo) lo = sh->positions[3 * v];
            if (sh->positions[3 * v] > hi) hi = sh->positions[3 * v];
        }
        memset(&s, 0, sizeof s);
        for (size_t v = 0; v < sh->vertex_count; ++v)
            rb_vert(&s, sh->positions[3 * v], sh->positions[3 * v + 1], sh->positions[3 * v + 2]);
        for (size_t f = 0; f < sh->triangle_count; ++f) {
            const uint32_t *t = sh->triangles + 3 * f;
            double cx = (sh->positions[3 * t[0]] + sh->positions[3 * t[1]] + sh->positions[3 * t[2]]) / 3.0;
            if (cx > lo + 0.2 * (hi - lo) && cx < hi - 0.2 * (hi - lo)) rb_tri(&s, t[0], t[1], t[2]);
        }
        m = rb_mesh(&s, 1, 1e-7, &st);
        ASSERT_STATUS(st, MDC_OK);
        ASSERT_GE(stats_of(m).boundary_edges, 8);
        d = decompose_sensibly(m);
        ASSERT_TRUE(d != NULL);
        mdc_decomp_free(d);
        mdc_mesh_free(m);
        rb_soup_free(&s);
    }
    mdc_shape_free(sh);
}

TEST(many_connected_parts)
{
    /* 400 tetrahedra in a 20 x 20 grid */
    rb_soup s;
    mdc_status st;
    mdc_mesh *m;
    mdc_decomp *d;
    memset(&s, 0, sizeof s);
    for (int j = 0; j < 20; ++j)
        for (int i = 0; i < 20; ++i) {
            uint32_t a = rb_vert(&s, 2 * i, 2 * j, 0), b = rb_vert(&s, 2 * i + 1, 2 * j, 0),
                     c = rb_vert(&s, 2 * i, 2 * j + 1, 0), e = rb_vert(&s, 2 * i, 2 * j, 1);
            rb_tri(&s, a, c, b);
            rb_tri(&s, a, b, e);
            rb_tri(&s, b, c, e);
            rb_tri(&s, a, e, c);
        }
    m = rb_mesh(&s, 1, 1e-7, &st);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_EQ(mdc_mesh_part_count(m), 400);
    ASSERT_EQ(stats_of(m).closed_parts, 400);
    d = decompose_sensibly(m);
    ASSERT_TRUE(d != NULL);
    ASSERT_GE(mdc_decomp_component_count(d), 400);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    rb_soup_free(&s);
}

TEST(single_triangle_and_no_triangles)
{
    const double v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const uint32_t t[6] = {0, 1, 2, 0, 0, 1};
    mdc_mesh *m = NULL;
    mdc_decomp *d;
    mdc_diag diag;
    mdc_status st;
    /* one triangle: one component */
    ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 3, 0, t, 1, NULL, &m, &diag), MDC_OK);
    d = decompose_sensibly(m);
    ASSERT_TRUE(d != NULL);
    ASSERT_EQ(mdc_decomp_component_count(d), 1);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    m = NULL;
    /* no triangles: an error, from arrays and from files */
    ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 3, 0, t, 0, NULL, &m, &diag), MDC_ERROR_EMPTY_MESH);
    ASSERT_STATUS(mdc_mesh_read_memory("v 0 0 0\nv 1 0 0\n", 16, MDC_FORMAT_OBJ, NULL, &m, &diag),
                  MDC_ERROR_EMPTY_MESH);
    ASSERT_STATUS(mdc_mesh_read_memory("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", 28, MDC_FORMAT_OFF, NULL, &m, &diag),
                  MDC_ERROR_EMPTY_MESH);
    ASSERT_STATUS(mdc_mesh_read_memory("solid x\nendsolid x\n", 19, MDC_FORMAT_STL, NULL, &m, &diag),
                  MDC_ERROR_EMPTY_MESH);
    ASSERT_TRUE(m == NULL);
    /* triangles that cleanup drops to nothing: a mesh of no triangles,
     * decomposed into one component of every input face */
    ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 3, 0, t + 3, 1, NULL, &m, &diag), MDC_OK);
    ASSERT_EQ(mdc_mesh_triangle_count(m), 0);
    d = rb_decompose(m, &st);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_EQ(mdc_decomp_component_count(d), 1);
    ASSERT_EQ(mdc_decomp_face_labels(d)[0], 0);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
}

/* A strip of n quads around a circle, its ends glued with a half turn
 * (Moebius), or a closed tube whose ends are glued with a reflection
 * (a Klein bottle, as a figure-eight immersion). */
static void moebius(rb_soup *s, int n)
{
    memset(s, 0, sizeof *s);
    for (int i = 0; i < n; ++i) {
        const double u = 6.283185307179586 * i / n;
        for (int k = 0; k < 2; ++k) {
            const double w = k ? 0.3 : -0.3;
            rb_vert(s, (1 + w * cos(u / 2)) * cos(u), (1 + w * cos(u / 2)) * sin(u), w * sin(u / 2));
        }
    }
    for (uint32_t i = 0; i < (uint32_t)n; ++i) {
        const uint32_t a = 2 * i, b = a + 1;
        /* the last quad joins the first with its sides exchanged */
        const uint32_t c = i + 1 < (uint32_t)n ? a + 2 : 1, e = i + 1 < (uint32_t)n ? a + 3 : 0;
        rb_tri(s, a, c, e);
        rb_tri(s, a, e, b);
    }
}

static void klein(rb_soup *s, int nu, int nv)
{
    memset(s, 0, sizeof *s);
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double u = 6.283185307179586 * i / nu, v = 6.283185307179586 * j / nv, r = 3.0;
            const double a = r + cos(u / 2) * sin(v) - sin(u / 2) * sin(2 * v);
            rb_vert(s, a * cos(u), a * sin(u), sin(u / 2) * sin(v) + cos(u / 2) * sin(2 * v));
        }
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            /* across u = 2 pi the parameter v comes back as -v */
            const int i2 = (i + 1) % nu, flip = i + 1 == nu;
            const int j2 = (j + 1) % nv;
            const uint32_t a = (uint32_t)(i * nv + j), b = (uint32_t)(i * nv + j2);
            const uint32_t c = (uint32_t)(i2 * nv + (flip ? (nv - j) % nv : j));
            const uint32_t e = (uint32_t)(i2 * nv + (flip ? (nv - j2) % nv : j2));
            rb_tri(s, a, c, e);
            rb_tri(s, a, e, b);
        }
}

TEST(moebius_and_klein_bottle)
{
    rb_soup s;
    mdc_status st;
    mdc_mesh *m;
    mdc_decomp *d;
    mdc_part_info pi;
    moebius(&s, 120);
    m = rb_mesh(&s, 1, 1e-7, &st);
    ASSERT_STATUS(st, MDC_OK);
    pi.struct_size = sizeof pi;
    ASSERT_STATUS(mdc_mesh_get_part_info(m, 0, &pi), MDC_OK);
    ASSERT_EQ(mdc_mesh_part_count(m), 1);
    ASSERT_EQ(pi.orientable, 0);
    ASSERT_EQ(pi.closed, 0);
    ASSERT_EQ(pi.euler_characteristic, 0);
    d = decompose_sensibly(m);
    ASSERT_TRUE(d != NULL);
    printf("  Moebius strip: %zu components\n", mdc_decomp_component_count(d));
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    rb_soup_free(&s);

    /* the figure-eight immersion meets itself along a circle (v = 0 and
     * v = pi): without cleanup, so that those vertices stay apart */
    klein(&s, 80, 24);
    m = rb_mesh(&s, 0, 0, &st);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_STATUS(mdc_mesh_get_part_info(m, 0, &pi), MDC_OK);
    ASSERT_EQ(mdc_mesh_part_count(m), 1);
    ASSERT_EQ(pi.closed, 1);
    ASSERT_EQ(pi.orientable, 0);
    ASSERT_EQ(pi.euler_characteristic, 0);
    ASSERT_EQ(pi.genus, -1);
    d = decompose_sensibly(m);
    ASSERT_TRUE(d != NULL);
    printf("  Klein bottle: %zu components\n", mdc_decomp_component_count(d));
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    rb_soup_free(&s);
}

/* Labels of a shape decomposed as given, to compare changed copies with. */
static uint32_t *labels_of(const rb_soup *s, int cleanup, size_t *nc)
{
    mdc_status st;
    mdc_mesh *m = rb_mesh(s, cleanup, 1e-7, &st);
    mdc_decomp *d = m ? rb_decompose(m, &st) : NULL;
    uint32_t *l = NULL;
    if (d) {
        l = (uint32_t *)malloc(mdc_mesh_input_face_count(m) * sizeof(uint32_t));
        if (l) memcpy(l, mdc_decomp_face_labels(d), mdc_mesh_input_face_count(m) * sizeof(uint32_t));
        *nc = mdc_decomp_component_count(d);
    }
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    return l;
}

TEST(inconsistent_orientation)
{
    mdc_shape *sh = rb_shape("dumbbell", 2000);
    rb_soup s;
    mdc_status st;
    mdc_mesh *m;
    mdc_decomp *d;
    uint32_t *want;
    size_t nc = 0, same = 0;
    ASSERT_TRUE(sh != NULL);
    rb_soup_of_shape(sh, &s);
    want = labels_of(&s, 1, &nc);
    ASSERT_TRUE(want != NULL);
    /* flip every third triangle */
    for (size_t f = 0; f < s.nf; f += 3) {
        uint32_t x = s.t[3 * f + 1];
        s.t[3 * f + 1] = s.t[3 * f + 2];
        s.t[3 * f + 2] = x;
    }
    m = rb_mesh(&s, 1, 1e-7, &st);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_GE(stats_of(m).inconsistent_edges, 100);
    {
        mdc_part_info pi;
        pi.struct_size = sizeof pi;
        mdc_mesh_get_part_info(m, 0, &pi);
        ASSERT_EQ(pi.orientable, 1); /* a consistent orientation exists */
    }
    d = decompose_sensibly(m);
    ASSERT_TRUE(d != NULL);
    for (size_t f = 0; f < s.nf; ++f) same += mdc_decomp_face_labels(d)[f] == want[f];
    printf("  %zu of %zu faces labelled as in the consistent mesh (%zu vs %zu components)\n", same, s.nf,
           mdc_decomp_component_count(d), nc);
    /* the sweep orients its loops by their walk, not by the winding */
    ASSERT_EQ(same, s.nf);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    free(want);
    rb_soup_free(&s);
    mdc_shape_free(sh);
}

TEST(duplicated_and_degenerate_faces)
{
    mdc_shape *sh = rb_shape("dumbbell", 2000);
    rb_soup s;
    mdc_status st;
    mdc_mesh *m;
    mdc_decomp *d;
    mdc_mesh_stats ms;
    size_t n0;
    ASSERT_TRUE(sh != NULL);
    rb_soup_of_shape(sh, &s);
    n0 = s.nf;
    /* 10 duplicates, 10 reversed duplicates, 10 with a repeated vertex,
     * 10 of zero area (two new points on a line along x through a vertex:
     * y and z equal, so the area is exactly 0) */
    for (size_t k = 0; k < 10; ++k) {
        const uint32_t *t = s.t + 3 * (k * 97 % n0);
        const uint32_t a = t[0], b = t[1], c = t[2];
        const double x = s.v[3 * a], y = s.v[3 * a + 1], z = s.v[3 * a + 2];
        uint32_t p1, p2;
        rb_tri(&s, a, b, c);
        rb_tri(&s, c, b, a);
        rb_tri(&s, a, a, b);
        p1 = rb_vert(&s, x + 0.01, y, z);
        p2 = rb_vert(&s, x + 0.02, y, z);
        rb_tri(&s, a, p1, p2);
    }
    m = rb_mesh(&s, 1, 1e-7, &st);
    ASSERT_STATUS(st, MDC_OK);
    ms = stats_of(m);
    ASSERT_EQ(ms.dropped_duplicate, 20);
    ASSERT_EQ(ms.dropped_repeated_vertex, 10);
    ASSERT_EQ(ms.dropped_zero_area, 10);
    ASSERT_EQ(ms.faces, n0);
    d = decompose_sensibly(m);
    ASSERT_TRUE(d != NULL);
    {
        /* a duplicate has the label of its kept copy; a degenerate face
         * that of the kept triangle standing for it */
        const uint32_t *lab = mdc_decomp_face_labels(d), *ifm = mdc_mesh_input_face_map(m);
        const uint32_t *fm = mdc_mesh_face_map(m);
        for (size_t f = n0; f < s.nf; ++f) {
            ASSERT_NE(ifm[f], MDC_MESH_NONE);
            ASSERT_EQ(lab[f], lab[fm[ifm[f]]]);
        }
        for (size_t k = 0; k < 10; ++k) ASSERT_EQ(lab[n0 + 4 * k], lab[k * 97 % n0]);
    }
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    /* and without cleanup: duplicates and degenerate triangles are kept */
    m = rb_mesh(&s, 0, 0, &st);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_EQ(mdc_mesh_triangle_count(m), s.nf);
    d = decompose_sensibly(m);
    ASSERT_TRUE(d != NULL);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    rb_soup_free(&s);
    mdc_shape_free(sh);
}

/* A shape scaled so that its largest coordinate is `big`, given as
 * doubles or as floats. */
static mdc_mesh *scaled_mesh(const mdc_shape *sh, double big, int as_float, mdc_status *st)
{
    double maxc = 0.0;
    mdc_mesh *m = NULL;
    mdc_mesh_params p;
    MDC_MESH_PARAMS_INIT(&p);
    for (size_t i = 0; i < 3 * sh->vertex_count; ++i)
        if (fabs(sh->positions[i]) > maxc) maxc = fabs(sh->positions[i]);
    if (as_float) {
        float *f = (float *)malloc(3 * sh->vertex_count * sizeof(float));
        if (!f) abort();
        for (size_t i = 0; i < 3 * sh->vertex_count; ++i) f[i] = (float)(sh->positions[i] / maxc * big);
        *st = mdc_mesh_create(f, MDC_FLOAT32, sh->vertex_count, 0, sh->triangles, sh->triangle_count, &p, &m, NULL);
        free(f);
    } else {
        double *v = (double *)malloc(3 * sh->vertex_count * sizeof(double));
        if (!v) abort();
        for (size_t i = 0; i < 3 * sh->vertex_count; ++i) v[i] = sh->positions[i] / maxc * big;
        *st = mdc_mesh_create(v, MDC_FLOAT64, sh->vertex_count, 0, sh->triangles, sh->triangle_count, &p, &m, NULL);
        free(v);
    }
    return m;
}

TEST(huge_coordinates)
{
    /* near 1e30, near FLT_MAX (as floats and as doubles), and near 1e300
     * (areas overflow to infinity there) */
    static const double bigs[] = {1e30, 0.99 * FLT_MAX, 1e300};
    mdc_shape *sh = rb_shape("dumbbell", 2000);
    ASSERT_TRUE(sh != NULL);
    for (size_t i = 0; i < sizeof bigs / sizeof bigs[0]; ++i)
        for (int as_float = 0; as_float < 2; ++as_float) {
            mdc_status st;
            mdc_mesh *m;
            mdc_decomp *d;
            if (as_float && bigs[i] > FLT_MAX) continue;
            m = scaled_mesh(sh, bigs[i], as_float, &st);
            ASSERT_STATUS(st, MDC_OK);
            ASSERT_EQ(mdc_mesh_triangle_count(m), sh->triangle_count);
            d = decompose_sensibly(m);
            ASSERT_TRUE(d != NULL);
            printf("  largest coordinate %g as %s: %zu components\n", bigs[i], as_float ? "float" : "double",
                   mdc_decomp_component_count(d));
            mdc_decomp_free(d);
            mdc_mesh_free(m);
        }
    mdc_shape_free(sh);
}

TEST(nan_and_inf_are_errors)
{
    const double inf = INFINITY;
    const double vals[3] = {NAN, INFINITY, -INFINITY};
    const uint32_t t[3] = {0, 1, 2};
    (void)inf;
    for (int k = 0; k < 3; ++k) {
        double v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
        float f[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
        mdc_mesh *m = NULL;
        mdc_diag d;
        v[4] = vals[k];
        f[4] = (float)vals[k];
        ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 3, 0, t, 1, NULL, &m, &d), MDC_ERROR_NON_FINITE);
        ASSERT_TRUE(d.message[0] != 0);
        ASSERT_STATUS(mdc_mesh_create(f, MDC_FLOAT32, 3, 0, t, 1, NULL, &m, &d), MDC_ERROR_NON_FINITE);
        ASSERT_TRUE(m == NULL);
    }
    {
        /* any vertex, used or not (as the header says) */
        const double v[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, NAN, 0, 0};
        mdc_mesh *m = NULL;
        ASSERT_STATUS(mdc_mesh_create(v, MDC_FLOAT64, 4, 0, t, 1, NULL, &m, NULL), MDC_ERROR_NON_FINITE);
    }
    {
        /* in files: every reader */
        static const char *const files[] = {
            "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n",
            "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 -inf\n0 1 0\n3 0 1 2\n",
            "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1e999 0 0\nvertex 0 1 0\n"
            "endloop\nendfacet\nendsolid s\n"};
        for (size_t i = 0; i < 4; ++i) {
            mdc_mesh *m = NULL;
            mdc_diag d;
            ASSERT_STATUS(mdc_mesh_read_memory(files[i], strlen(files[i]), MDC_FORMAT_AUTO, NULL, &m, &d),
                          MDC_ERROR_NON_FINITE);
            ASSERT_NE(d.line, MDC_DIAG_NONE);
        }
    }
}

/* The same shape scaled and moved: the same labels. */
static uint32_t *labels_with(const rb_soup *s, mdc_sweep_advance advance, size_t *nc)
{
    mdc_status st;
    mdc_mesh *m = rb_mesh(s, 1, 1e-7, &st);
    mdc_decomp_params p;
    mdc_decomp *d = NULL;
    uint32_t *l = NULL;
    MDC_DECOMP_PARAMS_INIT(&p);
    p.advance = advance;
    if (m && mdc_decompose(m, &p, &d, NULL) == MDC_OK) {
        l = (uint32_t *)malloc(mdc_mesh_input_face_count(m) * sizeof(uint32_t));
        if (l) memcpy(l, mdc_decomp_face_labels(d), mdc_mesh_input_face_count(m) * sizeof(uint32_t));
        *nc = mdc_decomp_component_count(d);
    }
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    return l;
}

static size_t faces_that_differ(const mdc_shape *sh, double scale, double offset, mdc_sweep_advance advance)
{
    rb_soup s;
    uint32_t *a, *b;
    size_t na = 0, nb = 0, differ = 0;
    rb_soup_of_shape(sh, &s);
    a = labels_with(&s, advance, &na);
    for (size_t i = 0; i < 3 * s.nv; ++i) s.v[i] = s.v[i] * scale + offset;
    b = labels_with(&s, advance, &nb);
    if (!a || !b || na != nb) differ = s.nf;
    else
        for (size_t f = 0; f < s.nf; ++f) differ += a[f] != b[f];
    free(a);
    free(b);
    rb_soup_free(&s);
    return differ;
}

static const char *const scale_shapes[] = {"dumbbell", "y", "jack4", "hand"};

/* Powers of two scale every coordinate exactly and the normalized frame
 * (a power-of-two scale about the box centre) undoes them exactly: the
 * labels are the same bit for bit, with every setting. */
TEST(labels_do_not_depend_on_power_of_two_scale)
{
    static const double scales[] = {0x1p-20, 0x1p40, 0x1p-1000, 0x1p1000};
    for (size_t i = 0; i < sizeof scale_shapes / sizeof scale_shapes[0]; ++i) {
        mdc_shape *sh = rb_shape(scale_shapes[i], 2000);
        ASSERT_TRUE(sh != NULL);
        for (size_t k = 0; k < sizeof scales / sizeof scales[0]; ++k)
            for (int adv = 0; adv < 2; ++adv)
                ASSERT_EQ(faces_that_differ(sh, scales[k], 0.0, adv ? MDC_ADVANCE_FIXED : MDC_ADVANCE_VERTEX), 0);
        mdc_shape_free(sh);
    }
}

/* Other scales (1e-6, 1e6, 3) and a far translation (+1e6) round every
 * coordinate anew, by half an ulp. With the fixed-step sweep the labels
 * do not change. With the default vertex advance they do, in a few faces
 * near the cuts (printed): the plane is put exactly through the vertex it
 * advanced to, so at every step that vertex's signed distance is zero up
 * to rounding and which side it counts on is decided by the last bit
 * (docs/robustness.md). */
TEST(labels_do_not_depend_on_scale_with_fixed_steps)
{
    static const struct {
        double scale, offset;
        const char *what;
    } cases[] = {{1e-6, 0, "x 1e-6"}, {1e6, 0, "x 1e6"}, {3, 0, "x 3"}, {1, 1e6, "+ 1e6"}, {1e6, 1e6, "x 1e6 + 1e6"}};
    for (size_t i = 0; i < sizeof scale_shapes / sizeof scale_shapes[0]; ++i) {
        mdc_shape *sh = rb_shape(scale_shapes[i], 2000);
        ASSERT_TRUE(sh != NULL);
        for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
            size_t fixed = faces_that_differ(sh, cases[k].scale, cases[k].offset, MDC_ADVANCE_FIXED);
            size_t vertex = faces_that_differ(sh, cases[k].scale, cases[k].offset, MDC_ADVANCE_VERTEX);
            printf("  %-8s %-12s faces that change: fixed steps %zu, vertex advance %zu of %zu\n", scale_shapes[i],
                   cases[k].what, fixed, vertex, sh->triangle_count);
            ASSERT_EQ(fixed, 0);
        }
        mdc_shape_free(sh);
    }
}

/* The promise for the default settings: the vertex advance keeps
 * the plane a scale-relative margin off the vertex it steps to. */
TEST(labels_do_not_depend_on_scale_vertex_advance)
{
    for (size_t i = 0; i < sizeof scale_shapes / sizeof scale_shapes[0]; ++i) {
        mdc_shape *sh = rb_shape(scale_shapes[i], 2000);
        ASSERT_TRUE(sh != NULL);
        ASSERT_EQ(faces_that_differ(sh, 1e-6, 0.0, MDC_ADVANCE_VERTEX), 0);
        ASSERT_EQ(faces_that_differ(sh, 1e6, 0.0, MDC_ADVANCE_VERTEX), 0);
        ASSERT_EQ(faces_that_differ(sh, 1.0, 1e6, MDC_ADVANCE_VERTEX), 0);
        mdc_shape_free(sh);
    }
}

int main(int argc, char **argv)
{
    rb_sel_g.argc = argc;
    rb_sel_g.argv = argv;
    RUN_DEFAULT(lying_headers_allocate_nothing_for_the_lie);
    RUN_DEFAULT(hostile_files_allocate_what_their_bytes_justify);
    RUN_DEFAULT(size_arithmetic_overflow_is_refused);
    RUN_DEFAULT(png_stride_overflow_is_refused);
    RUN_DEFAULT(parameter_limits_are_enforced);
    RUN_DEFAULT(nonmanifold_edge_and_vertex);
    RUN_DEFAULT(closed_parts_sharing_an_edge_or_a_vertex);
    RUN_DEFAULT(open_meshes);
    RUN_DEFAULT(many_connected_parts);
    RUN_DEFAULT(single_triangle_and_no_triangles);
    RUN_DEFAULT(moebius_and_klein_bottle);
    RUN_DEFAULT(inconsistent_orientation);
    RUN_DEFAULT(duplicated_and_degenerate_faces);
    RUN_DEFAULT(huge_coordinates);
    RUN_DEFAULT(nan_and_inf_are_errors);
    RUN_DEFAULT(labels_do_not_depend_on_power_of_two_scale);
    RUN_DEFAULT(labels_do_not_depend_on_scale_with_fixed_steps);
    RUN_DEFAULT(labels_do_not_depend_on_scale_vertex_advance);
    RUN_DEFAULT(mesh_create_stride_overflow_is_refused);
    /* the pathological meshes: each has its own ctest entry */
    RUN_NAMED(fan_closed_100k);
    RUN_NAMED(copies_1e6_cleanup);
    RUN_NAMED(coincident_vertices);
    RUN_NAMED(sliver_cleanup);
    RUN_NAMED(sliver_no_weld);
    RUN_NAMED(fan_open_100k);
    RUN_NAMED(copies_1e6_no_cleanup);
    return TEST_FINISH();
}
