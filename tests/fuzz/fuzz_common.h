/* What the fuzz targets share: typed values taken from the fuzz bytes, an
 * allocator that counts, fails allocation number N and refuses single
 * allocations that the input cannot justify, checks that abort with a
 * message (so that libFuzzer and the replay driver both report them), and
 * the invariants every mesh and decomposition must satisfy.
 *
 * Everything here is static inline: each target is one translation unit
 * and uses only part of it. */
#ifndef MDC_FUZZ_COMMON_H
#define MDC_FUZZ_COMMON_H

#include "meshdecomp/meshdecomp.h"
#include "meshdecomp/meshdecomp_experimental.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* ---- checks ---------------------------------------------------------------- */

static inline void fz_fail_(const char *file, int line, const char *what)
{
    fprintf(stderr, "%s:%d: check failed: %s\n", file, line, what);
    abort();
}
#define FZ_CHECK(c)                                  \
    do {                                             \
        if (!(c)) fz_fail_(__FILE__, __LINE__, #c);  \
    } while (0)

/* A failed call must say so in diag, with a message for a human. */
static inline void fz_check_diag(const mdc_diag *d, mdc_status st)
{
    FZ_CHECK(d->status == st);
    if (st != MDC_OK) FZ_CHECK(d->message[0] != 0);
    FZ_CHECK(memchr(d->message, 0, sizeof d->message) != NULL);
}

/* ---- values from the bytes --------------------------------------------------- */

/* Once the bytes run out every value is 0, so a short input still decodes
 * to something complete. */
typedef struct fz_bytes {
    const uint8_t *p;
    size_t n;
} fz_bytes;

static inline uint8_t fz_u8(fz_bytes *b)
{
    if (!b->n) return 0;
    b->n--;
    return *b->p++;
}
static inline uint32_t fz_u16(fz_bytes *b)
{
    uint32_t lo = fz_u8(b);
    return lo | (uint32_t)fz_u8(b) << 8;
}
static inline uint32_t fz_u32(fz_bytes *b)
{
    uint32_t lo = fz_u16(b);
    return lo | fz_u16(b) << 16;
}
static inline uint64_t fz_u64(fz_bytes *b)
{
    uint64_t lo = fz_u32(b);
    return lo | (uint64_t)fz_u32(b) << 32;
}
/* [0, 1] in steps of 1/65535. */
static inline double fz_unit(fz_bytes *b) { return fz_u16(b) / 65535.0; }
static inline double fz_f64(fz_bytes *b)
{
    uint64_t u = fz_u64(b);
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}
static inline float fz_f32(fz_bytes *b)
{
    uint32_t u = fz_u32(b);
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}
/* One of n values. */
#define FZ_PICK(b, table) ((table)[fz_u8(b) % (sizeof(table) / sizeof((table)[0]))])

/* Coordinates that break geometry code: zeros, signs, huge, tiny,
 * subnormal, float limits, and the non-finite ones. */
static inline double fz_special(fz_bytes *b)
{
    static const double v[] = {0.0, -0.0, 1.0, -1.0, 0.5, 1e-9, 1e-300, 5e-324, 2.2250738585072014e-308,
                               1e30, -1e30, 3.4028234663852886e38, -3.4028234663852886e38,
                               1.7976931348623157e308, -1.7976931348623157e308, 1e300, 1e6, 1e-6,
                               1.0 + 1e-15, 0.1, NAN, INFINITY, -INFINITY};
    return FZ_PICK(b, v);
}

/* ---- allocator --------------------------------------------------------------- */

typedef struct fz_alloc {
    long count;        /* allocations so far (malloc and realloc) */
    long fail_at;      /* fail the allocation with this number; -1 never */
    int failed;        /* an allocation was refused */
    long live;         /* blocks held */
    size_t bytes, peak;
    size_t max_single; /* abort on any single allocation above it; 0 none */
    const char *why;   /* what max_single stands for, for the message */
} fz_alloc;

typedef struct fz_block {
    size_t size;
    size_t pad; /* 16-byte alignment of what follows */
} fz_block;

static inline int fz_alloc_refuse(fz_alloc *a, size_t size)
{
    if (a->max_single && size > a->max_single) {
        fprintf(stderr, "allocation of %zu bytes exceeds %zu (%s)\n", size, a->max_single,
                a->why ? a->why : "the limit");
        abort();
    }
    if (a->fail_at >= 0 && a->count == a->fail_at) {
        a->count++;
        a->failed = 1;
        return 1;
    }
    a->count++;
    return size > ((size_t)1 << 40); /* more than any machine: refuse, do not ask */
}

static inline void *fz_malloc(void *user, size_t size)
{
    fz_alloc *a = (fz_alloc *)user;
    fz_block *h;
    if (fz_alloc_refuse(a, size)) return NULL;
    h = (fz_block *)malloc(sizeof *h + size);
    if (!h) return NULL;
    h->size = size;
    a->live++;
    a->bytes += size;
    if (a->bytes > a->peak) a->peak = a->bytes;
    return h + 1;
}

static inline void fz_free(void *user, void *ptr)
{
    fz_alloc *a = (fz_alloc *)user;
    fz_block *h;
    if (!ptr) return;
    h = (fz_block *)ptr - 1;
    a->live--;
    a->bytes -= h->size;
    free(h);
}

static inline void *fz_realloc(void *user, void *ptr, size_t size)
{
    fz_alloc *a = (fz_alloc *)user;
    fz_block *h, *n;
    size_t old;
    if (!ptr) return fz_malloc(user, size);
    if (fz_alloc_refuse(a, size)) return NULL;
    h = (fz_block *)ptr - 1;
    old = h->size;
    n = (fz_block *)realloc(h, sizeof *n + size);
    if (!n) return NULL;
    n->size = size;
    a->bytes = a->bytes - old + size;
    if (a->bytes > a->peak) a->peak = a->bytes;
    return n + 1;
}

static inline mdc_allocator fz_alloc_make(fz_alloc *a, long fail_at, size_t max_single)
{
    mdc_allocator al;
    memset(a, 0, sizeof *a);
    a->fail_at = fail_at;
    a->max_single = max_single;
    al.malloc_fn = fz_malloc;
    al.realloc_fn = fz_realloc;
    al.free_fn = fz_free;
    al.user = a;
    return al;
}

/* After a call made with a failing allocator: it failed with out of
 * memory only if an allocation was refused (a refused allocation may be
 * harmless: arrays that only give back spare room). */
static inline void fz_check_oom(const fz_alloc *a, mdc_status st)
{
    if (st == MDC_ERROR_OUT_OF_MEMORY) FZ_CHECK(a->failed);
}

/* ---- a memory sink ------------------------------------------------------------- */

typedef struct fz_sink {
    unsigned char *data;
    size_t size, cap;
    long calls;
    long fail_at; /* refuse the call with this number; -1 never */
} fz_sink;

static inline int fz_sink_write(void *user, const void *data, size_t n)
{
    fz_sink *s = (fz_sink *)user;
    FZ_CHECK(n > 0 && data != NULL);
    if (s->fail_at >= 0 && s->calls == s->fail_at) {
        s->calls++;
        return 1;
    }
    s->calls++;
    if (s->size + n > s->cap) {
        size_t c = s->cap ? s->cap : 4096;
        unsigned char *d;
        while (c < s->size + n) c *= 2;
        d = (unsigned char *)realloc(s->data, c);
        FZ_CHECK(d != NULL);
        s->data = d;
        s->cap = c;
    }
    memcpy(s->data + s->size, data, n);
    s->size += n;
    return 0;
}

/* ---- mesh invariants ------------------------------------------------------------ */

/* What every mesh the library creates must satisfy, whatever it came from. */
static inline void fz_check_mesh(const mdc_mesh *m, int cleanup)
{
    const size_t nv = mdc_mesh_vertex_count(m), nf = mdc_mesh_triangle_count(m);
    const size_t inv = mdc_mesh_input_vertex_count(m), inf = mdc_mesh_input_face_count(m);
    const double *pos = mdc_mesh_positions(m);
    const uint32_t *tri = mdc_mesh_triangles(m), *fm = mdc_mesh_face_map(m);
    const uint32_t *ifm = mdc_mesh_input_face_map(m), *vm = mdc_mesh_vertex_map(m);
    const uint32_t *parts = mdc_mesh_triangle_parts(m);
    const size_t np = mdc_mesh_part_count(m), ne = mdc_mesh_edge_count(m);
    const uint32_t *ev = mdc_mesh_edges(m), *te = mdc_mesh_triangle_edges(m), *eoff = NULL;
    const uint32_t *et = mdc_mesh_edge_triangles(m, &eoff);
    mdc_mesh_stats s;
    uint64_t tri_sum = 0;

    FZ_CHECK(nf <= inf && nv <= inv && inf > 0);
    FZ_CHECK(pos && tri && fm && ifm && vm);
    s.struct_size = sizeof s;
    FZ_CHECK(mdc_mesh_get_stats(m, &s) == MDC_OK);
    FZ_CHECK(s.vertices == nv && s.faces == nf && s.input_faces == inf && s.input_vertices == inv);
    FZ_CHECK(s.edges == ne && s.parts == np && s.closed_parts <= np);
    FZ_CHECK(s.boundary_edges + s.nonmanifold_edges <= ne);
    for (size_t i = 0; i < 3 * nv; ++i) FZ_CHECK(isfinite(pos[i]));
    for (size_t f = 0; f < nf; ++f) {
        for (int k = 0; k < 3; ++k) FZ_CHECK(tri[3 * f + k] < nv);
        if (cleanup)
            FZ_CHECK(tri[3 * f] != tri[3 * f + 1] && tri[3 * f + 1] != tri[3 * f + 2] &&
                     tri[3 * f] != tri[3 * f + 2]);
        FZ_CHECK(fm[f] < inf);
        if (f) FZ_CHECK(fm[f] > fm[f - 1]);
        FZ_CHECK(ifm[fm[f]] == f); /* a kept face stands for itself */
        FZ_CHECK(parts[f] < np);
    }
    for (size_t i = 0; i < inf; ++i) FZ_CHECK(ifm[i] == MDC_MESH_NONE || ifm[i] < nf);
    for (size_t v = 0; v < inv; ++v) FZ_CHECK(vm[v] == MDC_MESH_NONE || vm[v] < nv);
    if (!cleanup) {
        FZ_CHECK(nf == inf && nv == inv);
    } else {
        /* every input face is kept or dropped for one reason, and every
         * vertex left is used by a kept triangle */
        unsigned char *used = (unsigned char *)calloc(nv ? nv : 1, 1);
        FZ_CHECK(used != NULL);
        FZ_CHECK(s.dropped_repeated_vertex + s.dropped_zero_area + s.dropped_duplicate + nf == inf);
        for (size_t i = 0; i < 3 * nf; ++i) used[tri[i]] = 1;
        for (size_t v = 0; v < nv; ++v) FZ_CHECK(used[v]);
        free(used);
    }
    /* edges: both ends in range, smaller first, triangle lists in CSR.
     * A triangle with a repeated vertex (kept only without cleanup) has
     * corners joined by no proper edge; what the adjacency lists for them
     * is not specified, so only the ranges are checked then. */
    {
        int repeated = 0;
        for (size_t f = 0; f < nf; ++f)
            repeated |= tri[3 * f] == tri[3 * f + 1] || tri[3 * f + 1] == tri[3 * f + 2] ||
                        tri[3 * f] == tri[3 * f + 2];
        FZ_CHECK(ev && te && et && eoff);
        FZ_CHECK(eoff[0] == 0);
        if (!repeated) FZ_CHECK(eoff[ne] == 3 * nf);
        for (size_t e = 0; e < ne; ++e) {
            FZ_CHECK(ev[2 * e] <= ev[2 * e + 1] && ev[2 * e + 1] < nv);
            if (!repeated) FZ_CHECK(ev[2 * e] < ev[2 * e + 1] && eoff[e + 1] > eoff[e]);
            FZ_CHECK(eoff[e + 1] >= eoff[e]);
            for (uint32_t i = eoff[e]; i < eoff[e + 1]; ++i) {
                FZ_CHECK(et[i] < nf);
                if (i > eoff[e]) FZ_CHECK(et[i] >= et[i - 1]);
            }
        }
        for (size_t f = 0; f < nf; ++f)
            for (int k = 0; k < 3; ++k) {
                uint32_t e = te[3 * f + k], a = tri[3 * f + k], b = tri[3 * f + (k + 1) % 3];
                FZ_CHECK(e < ne);
                if (a == b) continue;
                FZ_CHECK((ev[2 * e] == a && ev[2 * e + 1] == b) || (ev[2 * e] == b && ev[2 * e + 1] == a));
            }
    }
    for (size_t p = 0; p < np; ++p) {
        mdc_part_info pi;
        pi.struct_size = sizeof pi;
        FZ_CHECK(mdc_mesh_get_part_info(m, p, &pi) == MDC_OK);
        FZ_CHECK(pi.triangles > 0);
        tri_sum += pi.triangles;
        if (pi.genus >= 0) FZ_CHECK(pi.closed && pi.orientable);
    }
    FZ_CHECK(tri_sum == nf);
}

/* ---- meshes from the bytes -------------------------------------------------------- */

/* A raw triangle soup decoded from the bytes: small, with coordinates that
 * are small integers (so that vertices coincide and triangles degenerate),
 * arbitrary bit patterns, or special values. Indices may lie out of range
 * when `allow_bad` is set. */
typedef struct fz_soup {
    double pos[3 * 256];
    uint32_t tri[3 * 512];
    size_t nv, nf;
} fz_soup;

static inline void fz_soup_from_bytes(fz_bytes *b, fz_soup *s, int allow_bad)
{
    const uint8_t mode = fz_u8(b);
    s->nv = 1 + fz_u8(b) % 255;
    s->nf = 1 + fz_u16(b) % 511;
    for (size_t i = 0; i < 3 * s->nv; ++i) {
        switch (mode % 4) {
        case 0: s->pos[i] = (double)(int)(fz_u8(b) % 8); break;
        case 1: s->pos[i] = ((int)fz_u16(b) - 32768) / 256.0; break;
        case 2: s->pos[i] = fz_u8(b) % 8 ? (double)(fz_u8(b) % 16) : fz_special(b); break;
        default: s->pos[i] = (double)fz_f32(b); break;
        }
        if (!allow_bad && !isfinite(s->pos[i])) s->pos[i] = 0.0;
    }
    for (size_t i = 0; i < 3 * s->nf; ++i) {
        uint32_t v = s->nv <= 256 ? fz_u8(b) : fz_u16(b);
        s->tri[i] = allow_bad && v >= s->nv && (mode & 0x80) ? v : v % (uint32_t)s->nv;
    }
}

/* The shapes that build in well under a millisecond (surfaces of
 * revolution); the others take a tenth of a second and more, too slow to
 * make for every input. */
static const char *const fz_fast_shapes[] = {"capsule", "step", "neck", "dumbbell", "torus"};

/* A copy of a generated shape as a soup the target may change. */
typedef struct fz_mesh {
    double *pos;
    uint32_t *tri;
    uint32_t *labels; /* ground truth per triangle, or NULL */
    size_t nv, nf;
} fz_mesh;

static inline void fz_mesh_free(fz_mesh *m)
{
    free(m->pos);
    free(m->tri);
    free(m->labels);
    memset(m, 0, sizeof *m);
}

static inline int fz_mesh_from_shape(const mdc_shape *sh, fz_mesh *m)
{
    memset(m, 0, sizeof *m);
    m->nv = sh->vertex_count;
    m->nf = sh->triangle_count;
    m->pos = (double *)malloc(3 * m->nv * sizeof(double));
    m->tri = (uint32_t *)malloc(3 * m->nf * sizeof(uint32_t) + 3 * 64 * sizeof(uint32_t));
    m->labels = (uint32_t *)malloc(m->nf * sizeof(uint32_t) + 64 * sizeof(uint32_t));
    if (!m->pos || !m->tri || !m->labels) {
        fz_mesh_free(m);
        return 0;
    }
    memcpy(m->pos, sh->positions, 3 * m->nv * sizeof(double));
    memcpy(m->tri, sh->triangles, 3 * m->nf * sizeof(uint32_t));
    memcpy(m->labels, sh->labels, m->nf * sizeof(uint32_t));
    return 1;
}

/* A soup made from the bytes (finite coordinates, indices in range), and
 * `view` pointing at its arrays: the caller frees the soup, never the
 * view. */
static inline fz_soup *fz_soup_view(fz_bytes *b, fz_mesh *view)
{
    fz_soup *s = (fz_soup *)malloc(sizeof *s);
    FZ_CHECK(s != NULL);
    fz_soup_from_bytes(b, s, 0);
    memset(view, 0, sizeof *view);
    view->pos = s->pos;
    view->tri = s->tri;
    view->nv = s->nv;
    view->nf = s->nf;
    return s;
}

/* Changes a shape as scanners and exporters do: up to 16 edits, each
 * dropping, repeating, flipping or pinching triangles, moving or merging
 * vertices, or scaling and moving the whole. Keeps every index in range.
 * Room for 64 more triangles was allocated by fz_mesh_from_shape. */
static inline void fz_mesh_perturb(fz_bytes *b, fz_mesh *m)
{
    const unsigned edits = fz_u8(b) % 17;
    size_t added = 0;
    for (unsigned i = 0; i < edits && m->nf > 0 && m->nv > 0; ++i) {
        const uint8_t op = fz_u8(b);
        const size_t f = fz_u16(b) % m->nf, v = fz_u16(b) % m->nv;
        uint32_t *t = m->tri + 3 * f;
        switch (op % 10) {
        case 0: /* drop a triangle: a hole */
            memmove(t, t + 3, (m->nf - f - 1) * 3 * sizeof(uint32_t));
            memmove(m->labels + f, m->labels + f + 1, (m->nf - f - 1) * sizeof(uint32_t));
            m->nf--;
            break;
        case 1: /* repeat a triangle, maybe reversed */
        case 5: /* a triangle with a repeated vertex */
            if (added < 64) {
                uint32_t *n = m->tri + 3 * m->nf;
                n[0] = t[0];
                n[1] = op % 10 == 5 ? t[0] : (op & 16) ? t[2] : t[1];
                n[2] = (op & 16) ? t[1] : t[2];
                m->labels[m->nf] = m->labels[f];
                m->nf++;
                added++;
            }
            break;
        case 2: { /* flip one triangle */
            uint32_t x = t[1];
            t[1] = t[2];
            t[2] = x;
            break;
        }
        case 3: { /* move a vertex by up to 1/8 of the first coordinate's size */
            double s = fabs(m->pos[0]) + 1.0;
            for (int k = 0; k < 3; ++k) m->pos[3 * v + k] += ((int)fz_u8(b) - 128) / 1024.0 * s;
            break;
        }
        case 4: /* merge one corner into another vertex: pinches, non-manifold edges */
            t[fz_u8(b) % 3] = (uint32_t)v;
            break;
        case 6: { /* scale: a power of two, or any factor */
            double s = (op & 16) ? ldexp(1.0, (int)(fz_u8(b) % 64) - 32) : fz_unit(b) * 1e3 + 1e-3;
            for (size_t k = 0; k < 3 * m->nv; ++k) m->pos[k] *= s;
            break;
        }
        case 7: { /* move far away */
            double d = ldexp(1.0, (int)(fz_u8(b) % 40));
            for (size_t k = 0; k < 3 * m->nv; ++k) m->pos[k] += d * (k % 3 == 0 ? 1.0 : -0.5);
            break;
        }
        case 8: /* flatten one axis */
            for (size_t k = fz_u8(b) % 3; k < 3 * m->nv; k += 3) m->pos[k] = 0.0;
            break;
        default: /* move every vertex a little */
            for (size_t k = 0; k < 3 * m->nv; ++k) m->pos[k] += ((int)fz_u8(b) - 128) * 1e-6;
            break;
        }
    }
}

/* Shapes are made once per process: the same name and count always give
 * the same triangles, so keeping them changes no result. */
typedef struct fz_shape_cache {
    const char *name;
    uint64_t faces;
    mdc_shape *shape;
} fz_shape_cache;

static inline const mdc_shape *fz_shape(fz_shape_cache *cache, size_t n, const char *name, uint64_t faces)
{
    mdc_shape_params sp;
    for (size_t i = 0; i < n; ++i) {
        if (cache[i].shape && cache[i].faces == faces && strcmp(cache[i].name, name) == 0)
            return cache[i].shape;
        if (!cache[i].shape) {
            MDC_SHAPE_PARAMS_INIT(&sp);
            sp.target_faces = faces;
            if (mdc_shape_generate(name, &sp, &cache[i].shape, NULL) != MDC_OK) return NULL;
            cache[i].name = name;
            cache[i].faces = faces;
            return cache[i].shape;
        }
    }
    return NULL;
}

#endif /* MDC_FUZZ_COMMON_H */
