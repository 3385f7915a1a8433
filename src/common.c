/* Version, status text, allocation, diagnostics and parameter versioning:
 * the plumbing every stage shares. */
#if defined(__linux__) && !defined(_DEFAULT_SOURCE)
#define _DEFAULT_SOURCE /* madvise */
#endif
#include "internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <float.h>
#include <math.h>
#include <string.h>
#include <time.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

unsigned mdc_version_number(void) { return MDC_VERSION_NUMBER; }

const char *mdc_version_string(void) { return MDC_VERSION_STRING; }

const char *mdc_status_string(mdc_status status)
{
    switch (status) {
#define MDC_STATUS_TEXT_(name, value, text) \
    case name: return text;
        MDC_STATUS_LIST(MDC_STATUS_TEXT_)
#undef MDC_STATUS_TEXT_
    default: break;
    }
    return "unknown status";
}

const char *mdc_status_name(mdc_status status)
{
    switch (status) {
#define MDC_STATUS_NAME_(name, value, text) \
    case name: return #name;
        MDC_STATUS_LIST(MDC_STATUS_NAME_)
#undef MDC_STATUS_NAME_
    default: break;
    }
    return "MDC_STATUS_UNKNOWN";
}

const char *mdc_stage_name(mdc_stage stage)
{
    switch (stage) {
    case MDC_STAGE_CONTRACT: return "contract";
    case MDC_STAGE_TREE: return "tree";
    case MDC_STAGE_BRANCHES: return "branches";
    case MDC_STAGE_SWEEP: return "sweep";
    case MDC_STAGE_COMPONENTS: return "components";
    }
    return "unknown";
}

/* ---- allocation ---------------------------------------------------------- */

/* Large blocks of the default allocator ask Linux for transparent huge
 * pages. The first touch of a fresh 4 KiB page costs about 12 us on the
 * virtual machines we measure on, and a stage that builds 100 MB of records
 * pays that 25000 times; with 2 MiB pages it pays it 50 times (see
 * docs/performance.md). Only the whole 2 MiB pages inside the block are
 * advised, so nothing outside it is touched; the hint changes no byte, and
 * where the kernel declines it (THP off, no huge page free) nothing changes
 * but speed. A caller who wants none of this passes its own allocator. */
#define HUGE_HINT_MIN ((size_t)4 << 20)
#define HUGE_PAGE ((uintptr_t)2 << 20)

static void huge_hint(void *p, size_t size)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    uintptr_t a, b;
    if (!p || size < HUGE_HINT_MIN) return;
    a = ((uintptr_t)p + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1);
    b = ((uintptr_t)p + size) & ~(HUGE_PAGE - 1);
    if (b > a) (void)madvise((void *)a, (size_t)(b - a), MADV_HUGEPAGE);
#else
    (void)p;
    (void)size;
#endif
}

static void *default_malloc(void *user, size_t size)
{
    void *p;
    (void)user;
    p = malloc(size);
    huge_hint(p, size);
    return p;
}

static void *default_realloc(void *user, void *ptr, size_t size)
{
    void *p;
    (void)user;
    p = realloc(ptr, size);
    huge_hint(p, size);
    return p;
}

static void default_free(void *user, void *ptr)
{
    (void)user;
    free(ptr);
}

int mdc__alloc_init(mdc__alloc *out, const mdc_allocator *user)
{
    if (user == NULL) {
        out->a.malloc_fn = default_malloc;
        out->a.realloc_fn = default_realloc;
        out->a.free_fn = default_free;
        out->a.user = NULL;
        return 1;
    }
    if (!user->malloc_fn || !user->realloc_fn || !user->free_fn) return 0;
    out->a = *user;
    return 1;
}

void *mdc__malloc(const mdc__alloc *al, size_t size)
{
    return al->a.malloc_fn(al->a.user, size ? size : 1);
}

void *mdc__realloc(const mdc__alloc *al, void *ptr, size_t size)
{
    return al->a.realloc_fn(al->a.user, ptr, size ? size : 1);
}

void mdc__free(const mdc__alloc *al, void *ptr)
{
    if (ptr) al->a.free_fn(al->a.user, ptr);
}

void *mdc__malloc_array(const mdc__alloc *al, size_t count, size_t size)
{
    size_t n;
    if (!mdc__mul_ok(count, size, &n)) return NULL;
    return mdc__malloc(al, n);
}

void *mdc__malloc_lines(const mdc__alloc *al, size_t count, size_t size, void **mem)
{
    size_t n;
    void *p;
    *mem = NULL;
    if (!mdc__mul_ok(count ? count : 1, size, &n) || !mdc__add_ok(n, MDC__LINE, &n)) return NULL;
    p = mdc__malloc(al, n);
    if (!p) return NULL;
    *mem = p;
    return (void *)(((uintptr_t)p + MDC__LINE - 1) & ~(uintptr_t)(MDC__LINE - 1));
}

void *mdc__calloc_array(const mdc__alloc *al, size_t count, size_t size)
{
    size_t n;
    void *p;
    if (!mdc__mul_ok(count, size, &n)) return NULL;
    p = mdc__malloc(al, n);
    if (p) memset(p, 0, n);
    return p;
}

void *mdc__realloc_array(const mdc__alloc *al, void *ptr, size_t count, size_t size)
{
    size_t n;
    if (!mdc__mul_ok(count, size, &n)) return NULL;
    return mdc__realloc(al, ptr, n);
}

void mdc_free(const mdc_allocator *allocator, void *ptr)
{
    mdc__alloc al;
    if (!ptr) return;
    if (!mdc__alloc_init(&al, allocator)) return;
    mdc__free(&al, ptr);
}

int mdc__buf_reserve(const mdc__alloc *al, mdc__buf *b, size_t extra)
{
    size_t need, cap;
    unsigned char *p;
    if (!mdc__add_ok(b->size, extra, &need)) return 0;
    if (need <= b->cap) return 1;
    cap = b->cap < 256 ? 256 : b->cap;
    while (cap < need) {
        size_t next = cap + cap / 2;
        if (next <= cap) {
            cap = need;
            break;
        }
        cap = next;
    }
    p = (unsigned char *)mdc__realloc(al, b->data, cap);
    if (!p) return 0;
    b->data = p;
    b->cap = cap;
    return 1;
}

int mdc__buf_append(const mdc__alloc *al, mdc__buf *b, const void *data, size_t n)
{
    if (!mdc__buf_reserve(al, b, n)) return 0;
    if (n) memcpy(b->data + b->size, data, n);
    b->size += n;
    return 1;
}

void mdc__buf_free(const mdc__alloc *al, mdc__buf *b)
{
    mdc__free(al, b->data);
    b->data = NULL;
    b->size = b->cap = 0;
}

/* ---- diagnostics --------------------------------------------------------- */

mdc_status mdc__vfail(mdc_diag *diag, mdc_status status, uint64_t line,
                      uint64_t offset, uint64_t face, const char *fmt, va_list ap)
{
    if (diag) {
        diag->status = status;
        diag->line = line;
        diag->offset = offset;
        diag->face = face;
        if (fmt) {
            int n = vsnprintf(diag->message, sizeof diag->message, fmt, ap);
            if (n < 0) diag->message[0] = '\0';
        } else {
            snprintf(diag->message, sizeof diag->message, "%s", mdc_status_string(status));
        }
        /* keep the message on one line */
        for (char *c = diag->message; *c; ++c)
            if (*c == '\n' || *c == '\r') *c = ' ';
    }
    return status;
}

mdc_status mdc__fail(mdc_diag *diag, mdc_status status, uint64_t line,
                     uint64_t offset, uint64_t face, const char *fmt, ...)
{
    va_list ap;
    mdc_status s;
    va_start(ap, fmt);
    s = mdc__vfail(diag, status, line, offset, face, fmt, ap);
    va_end(ap);
    return s;
}

void mdc__diag_ok(mdc_diag *diag)
{
    if (!diag) return;
    diag->status = MDC_OK;
    diag->line = diag->offset = diag->face = MDC_DIAG_NONE;
    diag->message[0] = '\0';
}

/* ---- parameter structs --------------------------------------------------- */

mdc_status mdc__params_copy(void *defaults, size_t full_size, const void *src,
                            mdc_diag *diag, const char *what)
{
    size_t given;
    if (!src) return MDC_OK;
    memcpy(&given, src, sizeof given);
    if (given < sizeof(size_t))
        return mdc__fail_simple(diag, MDC_ERROR_STRUCT_SIZE,
                                "%s.struct_size is %zu; use the _INIT macro", what, given);
    if (given > full_size)
        return mdc__fail_simple(diag, MDC_ERROR_STRUCT_SIZE,
                                "%s.struct_size is %zu but this library (%s) knows %zu bytes",
                                what, given, MDC_VERSION_STRING, full_size);
    memcpy(defaults, src, given);
    memcpy(defaults, &full_size, sizeof full_size);
    return MDC_OK;
}

double mdc__now(void)
{
    struct timespec ts;
    if (timespec_get(&ts, TIME_UTC) != TIME_UTC) return 0.0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cross_half_norm(const double *u, const double *v)
{
    double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2], z = u[0] * v[1] - u[1] * v[0];
    return 0.5 * sqrt(x * x + y * y + z * z);
}

double mdc__tri_area(const double *a, const double *b, const double *c)
{
    double u[3], v[3], r, m = 0.0, big = 0.0;
    int e, halved = 0;
    for (int k = 0; k < 3; ++k) {
        u[k] = b[k] - a[k];
        v[k] = c[k] - a[k];
    }
    r = cross_half_norm(u, v);
    /* the plain formula is exact enough between these bounds */
    if (r > 1e-250 && r < 1e250) return r;
    for (int k = 0; k < 3; ++k) big = fmax(big, fmax(fabs(a[k]), fmax(fabs(b[k]), fabs(c[k]))));
    if (!(big <= DBL_MAX)) return r;
    if (big > 0x1p1020) {
        /* differences of such coordinates can overflow: halve first */
        halved = 1;
        for (int k = 0; k < 3; ++k) {
            u[k] = b[k] * 0.5 - a[k] * 0.5;
            v[k] = c[k] * 0.5 - a[k] * 0.5;
        }
    }
    for (int k = 0; k < 3; ++k) m = fmax(m, fmax(fabs(u[k]), fabs(v[k])));
    if (!(m > 0.0)) return 0.0;
    (void)frexp(m, &e);
    for (int k = 0; k < 3; ++k) {
        u[k] = ldexp(u[k], -e);
        v[k] = ldexp(v[k], -e);
    }
    return ldexp(cross_half_norm(u, v), 2 * e + 2 * halved);
}
