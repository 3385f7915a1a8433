/* The body of the reader targets: the bytes are a file. They are read the
 * way mdc_mesh_read_memory reads them (mdc__read_soup over a memory
 * source, with the default limits), what the reader produced is checked,
 * the mesh is built from it, and then everything is done again with one
 * allocation refused, which must fail cleanly.
 *
 * Header counts must never drive an allocation that the bytes cannot
 * justify: the allocator aborts on any single allocation above 64 bytes
 * per input byte plus 1 MiB (the largest honest ratio, a PLY face of four
 * bytes growing into the mesh's edge table, stays below 32). */
#ifndef MDC_FUZZ_READ_H
#define MDC_FUZZ_READ_H

#include "fuzz_common.h"
#include "io.h"

static inline uint64_t fz_hash_bytes(const uint8_t *d, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ULL;
    for (size_t i = 0; i < n; ++i) h = (h ^ d[i]) * 0x100000001b3ULL;
    return h;
}

/* 1 when `got` is what a reader of `asked` may report having read. */
static inline int fz_format_fits(mdc_format asked, mdc_format got)
{
    switch (asked) {
    case MDC_FORMAT_PLY:
        return got == MDC_FORMAT_PLY_ASCII || got == MDC_FORMAT_PLY_BINARY_LE ||
               got == MDC_FORMAT_PLY_BINARY_BE;
    case MDC_FORMAT_STL: return got == MDC_FORMAT_STL_ASCII || got == MDC_FORMAT_STL_BINARY;
    default: return got == asked;
    }
}

/* One read: returns its status; *count receives the allocations made. */
static inline mdc_status fz_read_once(const uint8_t *data, size_t size, mdc_format format, int cleanup,
                                      long fail_at, long *count)
{
    fz_alloc fa;
    mdc_allocator a = fz_alloc_make(&fa, fail_at, 64 * size + ((size_t)1 << 20));
    mdc__alloc al;
    mdc_mesh_params p;
    mdc__soup s;
    mdc__in in;
    mdc_diag d;
    mdc_status st;
    mdc_mesh *m = (mdc_mesh *)&fa; /* must stay untouched on failure */

    fa.why = "64 bytes per input byte plus 1 MiB";
    FZ_CHECK(mdc__alloc_init(&al, &a));
    FZ_CHECK(mdc__mesh_params_resolve(&p, NULL, NULL) == MDC_OK);
    p.allocator = &a;
    p.cleanup = cleanup;
    memset(&s, 0, sizeof s);
    s.want_labels = 1;
    mdc__in_memory(&in, &al, data, size);
    /* the internal readers fill diag only when they fail */
    memset(&d, 0, sizeof d);
    st = mdc__read_soup(&al, &p, &in, format, &s, &d);
    fz_check_diag(&d, st);
    if (st != MDC_OK) {
        FZ_CHECK(s.pos == NULL && s.tri == NULL && s.labels == NULL);
    } else {
        FZ_CHECK(fz_format_fits(format == MDC_FORMAT_AUTO ? s.format : format, s.format));
        FZ_CHECK(s.nv <= p.max_vertices && s.nf <= p.max_faces);
        FZ_CHECK(s.nv <= s.cap_v && s.nf <= s.cap_f);
        for (size_t i = 0; i < 3 * s.nv; ++i) FZ_CHECK(isfinite(s.pos[i]));
        for (size_t i = 0; i < 3 * s.nf; ++i) FZ_CHECK(s.tri[i] < s.nv);
        FZ_CHECK(s.nf == 0 || s.labels != NULL);
        /* as mdc_mesh_read_memory goes on: the labels are not needed */
        mdc__free(&al, s.labels);
        s.labels = NULL;
        if (s.nf == 0) {
            mdc__soup_free(&al, &s);
            st = MDC_ERROR_EMPTY_MESH;
        } else {
            mdc__soup_shrink(&al, &s);
            st = mdc__mesh_build(&al, &p, s.pos, s.nv, s.tri, s.nf, s.format, &m, &d);
            fz_check_diag(&d, st);
            if (st == MDC_OK) {
                fz_check_mesh(m, cleanup);
                FZ_CHECK(mdc_mesh_source_format(m) == s.format);
                mdc_mesh_free(m);
            } else {
                FZ_CHECK(m == (mdc_mesh *)&fa);
            }
        }
    }
    if (fail_at < 0) FZ_CHECK(st != MDC_ERROR_OUT_OF_MEMORY);
    fz_check_oom(&fa, st);
    FZ_CHECK(fa.live == 0 && fa.bytes == 0);
    if (count) *count = fa.count;
    return st;
}

static inline void fz_read(const uint8_t *data, size_t size, mdc_format format)
{
    const uint64_t h = fz_hash_bytes(data, size);
    const int cleanup = (int)(h & 1);
    long count = 0;
    mdc_status st = fz_read_once(data, size, format, cleanup, -1, &count), st2;
    if (count > 0) {
        /* a refused allocation: the same outcome, or out of memory */
        st2 = fz_read_once(data, size, format, cleanup, (long)((h >> 1) % (uint64_t)count), NULL);
        FZ_CHECK(st2 == st || st2 == MDC_ERROR_OUT_OF_MEMORY);
    }
}

/* The sniffing path, mdc_mesh_read_memory with MDC_FORMAT_AUTO: what it
 * reads must be what the sniffed format's reader reads (the same status,
 * the same mesh), and bytes that sniff as nothing must fail with
 * MDC_ERROR_UNKNOWN_FORMAT. */
static inline int fz_same_mesh(const mdc_mesh *a, const mdc_mesh *b)
{
    const size_t nv = mdc_mesh_vertex_count(a), nf = mdc_mesh_triangle_count(a);
    return nv == mdc_mesh_vertex_count(b) && nf == mdc_mesh_triangle_count(b) &&
           mdc_mesh_input_face_count(a) == mdc_mesh_input_face_count(b) &&
           memcmp(mdc_mesh_positions(a), mdc_mesh_positions(b), 3 * nv * sizeof(double)) == 0 &&
           memcmp(mdc_mesh_triangles(a), mdc_mesh_triangles(b), 3 * nf * sizeof(uint32_t)) == 0 &&
           mdc_mesh_source_format(a) == mdc_mesh_source_format(b);
}

static inline void fz_read_auto(const uint8_t *data, size_t size)
{
    const mdc_format sniffed = mdc_format_sniff(data, size);
    fz_alloc fa;
    mdc_allocator a = fz_alloc_make(&fa, -1, 64 * size + ((size_t)1 << 20));
    mdc_mesh_params p;
    mdc_mesh *m = NULL, *m2 = NULL;
    mdc_diag d;
    mdc_status st, st2;

    fa.why = "64 bytes per input byte plus 1 MiB";
    MDC_MESH_PARAMS_INIT(&p);
    p.allocator = &a;
    FZ_CHECK(sniffed >= MDC_FORMAT_AUTO && sniffed <= MDC_FORMAT_STL_BINARY);
    {
        /* the same verdict on a copy of exactly `size` bytes, where ASan
         * sees any read past the end */
        uint8_t *copy = (uint8_t *)malloc(size ? size : 1);
        FZ_CHECK(copy != NULL);
        if (size) memcpy(copy, data, size);
        FZ_CHECK(mdc_format_sniff(copy, size) == sniffed);
        free(copy);
    }
    st = mdc_mesh_read_memory(data, size, MDC_FORMAT_AUTO, &p, &m, &d);
    fz_check_diag(&d, st);
    FZ_CHECK(st != MDC_ERROR_OUT_OF_MEMORY);
    if (sniffed == MDC_FORMAT_AUTO) {
        FZ_CHECK(st == MDC_ERROR_UNKNOWN_FORMAT && m == NULL);
    } else {
        st2 = mdc_mesh_read_memory(data, size, sniffed, &p, &m2, NULL);
        FZ_CHECK(st2 == st);
        if (st == MDC_OK) {
            fz_check_mesh(m, 1);
            FZ_CHECK(fz_format_fits(sniffed, mdc_mesh_source_format(m)));
            FZ_CHECK(fz_same_mesh(m, m2));
        } else {
            FZ_CHECK(m == NULL && m2 == NULL);
        }
    }
    mdc_mesh_free(m);
    mdc_mesh_free(m2);
    FZ_CHECK(fa.live == 0);
}

#endif /* MDC_FUZZ_READ_H */
