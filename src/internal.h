/* Internal helpers shared by every stage: allocation through the caller's
 * allocator with overflow-checked sizes, diagnostics, parameter-struct
 * versioning. Nothing here is exported: internal non-static symbols carry
 * the mdc__ prefix and hidden visibility. */
#ifndef MDC_INTERNAL_H
#define MDC_INTERNAL_H

#include "meshdecomp/meshdecomp.h"
#include "meshdecomp/meshdecomp_experimental.h"

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#if defined(__GNUC__)
#define MDC__PRINTF(f, a) __attribute__((format(printf, f, a)))
/* for the few hot helpers whose call, at -O2's inlining limits, costs far
 * more than its body (docs/performance.md) */
#define MDC__ALWAYS_INLINE __attribute__((always_inline)) inline
#define MDC__LIKELY(x) __builtin_expect(!!(x), 1)
#define MDC__UNLIKELY(x) __builtin_expect(!!(x), 0)
#else
#define MDC__PRINTF(f, a)
#define MDC__ALWAYS_INLINE inline
#define MDC__LIKELY(x) (x)
#define MDC__UNLIKELY(x) (x)
#endif

/* ---- allocation ---------------------------------------------------------- */

typedef struct mdc__alloc {
    mdc_allocator a;
} mdc__alloc;

/* Copies `user` (or the libc default when NULL). Returns 0 when a given
 * allocator lacks one of its functions. */
int mdc__alloc_init(mdc__alloc *out, const mdc_allocator *user);

void *mdc__malloc(const mdc__alloc *al, size_t size);
void *mdc__realloc(const mdc__alloc *al, void *ptr, size_t size);
void mdc__free(const mdc__alloc *al, void *ptr);
/* count * size bytes, NULL on overflow or failure. count == 0 gives a
 * valid 1-byte allocation so that NULL always means failure. */
void *mdc__malloc_array(const mdc__alloc *al, size_t count, size_t size);
void *mdc__calloc_array(const mdc__alloc *al, size_t count, size_t size);
void *mdc__realloc_array(const mdc__alloc *al, void *ptr, size_t count, size_t size);
/* count elements of size bytes (not zeroed), the first starting on a
 * cache line, so that records of a line's size or a divisor of it never
 * straddle two (the C library puts large blocks 16 bytes past a page
 * boundary). *mem gets the block to pass to mdc__free; NULL on overflow
 * or failure. The block is MDC__LINE bytes longer than the array. */
#define MDC__LINE 64
void *mdc__malloc_lines(const mdc__alloc *al, size_t count, size_t size, void **mem);

/* Overflow-checked arithmetic; return 0 on overflow. */
static inline int mdc__mul_ok(size_t a, size_t b, size_t *out)
{
    if (b != 0 && a > SIZE_MAX / b) return 0;
    *out = a * b;
    return 1;
}
static inline int mdc__add_ok(size_t a, size_t b, size_t *out)
{
    if (a > SIZE_MAX - b) return 0;
    *out = a + b;
    return 1;
}

/* A growable byte buffer (for writers and small lists). */
typedef struct mdc__buf {
    unsigned char *data;
    size_t size;
    size_t cap;
} mdc__buf;

/* Ensures room for `extra` more bytes; 0 on failure. Grows by 1.5x. */
int mdc__buf_reserve(const mdc__alloc *al, mdc__buf *b, size_t extra);
int mdc__buf_append(const mdc__alloc *al, mdc__buf *b, const void *data, size_t n);
void mdc__buf_free(const mdc__alloc *al, mdc__buf *b);

/* ---- diagnostics --------------------------------------------------------- */

/* Fills diag (when not NULL) and returns status. line/offset/face take
 * MDC_DIAG_NONE when not applicable. */
mdc_status mdc__fail(mdc_diag *diag, mdc_status status, uint64_t line,
                     uint64_t offset, uint64_t face, const char *fmt, ...)
    MDC__PRINTF(6, 7);
mdc_status mdc__vfail(mdc_diag *diag, mdc_status status, uint64_t line,
                      uint64_t offset, uint64_t face, const char *fmt, va_list ap)
    MDC__PRINTF(6, 0);
/* Shorthand for errors without a position. */
#define mdc__fail_simple(diag, status, ...) \
    mdc__fail((diag), (status), MDC_DIAG_NONE, MDC_DIAG_NONE, MDC_DIAG_NONE, __VA_ARGS__)
/* Marks diag as success (status MDC_OK, empty message). */
void mdc__diag_ok(mdc_diag *diag);

/* ---- parameter structs --------------------------------------------------- */

/* Copies a caller's parameter struct over `defaults` (already filled with
 * the defaults, `full_size` bytes): the first src->struct_size bytes come
 * from the caller, the rest stay default. Returns MDC_ERROR_STRUCT_SIZE when
 * the caller's struct is larger than this library knows or too small to
 * hold struct_size, MDC_OK otherwise (also for src == NULL). */
mdc_status mdc__params_copy(void *defaults, size_t full_size, const void *src,
                            mdc_diag *diag, const char *what);

/* ---- misc ---------------------------------------------------------------- */

/* Monotonic wall clock in seconds (for stage timings only; results never
 * depend on it). */
double mdc__now(void);

/* Area of the triangle (a, b, c), right for any finite coordinates: where
 * the plain cross product would underflow or overflow, the triangle is
 * scaled by a power of two first (the result may still be 0 or infinite
 * when the area itself lies beyond the double range). */
double mdc__tri_area(const double *a, const double *b, const double *c);

/* A hint to fetch the cache line at p; no effect on results. */
#if defined(__GNUC__)
#define MDC__PREFETCH(p) __builtin_prefetch(p)
#else
#define MDC__PREFETCH(p) ((void)(p))
#endif

/* Deterministic 64-bit mixing hash. */
static inline uint64_t mdc__hash64(uint64_t x)
{
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdULL;
    x ^= x >> 33;
    x *= 0xc4ceb9fe1a85ec53ULL;
    x ^= x >> 33;
    return x;
}

/* Union-find: the root of x in the forest `parent` (a root is its own
 * parent), compressing the path it walked. Iterative, for any depth. */
static inline uint32_t mdc__uf_find(uint32_t *parent, uint32_t x)
{
    uint32_t r = x;
    while (parent[r] != r) r = parent[r];
    while (parent[x] != r) {
        uint32_t n = parent[x];
        parent[x] = r;
        x = n;
    }
    return r;
}

#endif /* MDC_INTERNAL_H */
