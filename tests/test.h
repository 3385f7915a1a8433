/* A tiny test harness: TEST(name) functions registered in main() with RUN,
 * ASSERT_* macros that print both values, and a last line
 * "N passed, N failed". A failing assertion ends the current test only. */
#ifndef MDC_TEST_H
#define MDC_TEST_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct mdc_test_state {
    int passed, failed, current_failed;
    const char *current;
} mdc_test_state;

static mdc_test_state mdc_test_g; /* test-process state, not library state */

#define TEST(name) static void name(void)

#define RUN(name)                                                        \
    do {                                                                 \
        mdc_test_g.current = #name;                                      \
        mdc_test_g.current_failed = 0;                                   \
        name();                                                          \
        if (mdc_test_g.current_failed) {                                 \
            mdc_test_g.failed++;                                         \
            printf("FAIL %s\n", #name);                                  \
        } else {                                                         \
            mdc_test_g.passed++;                                         \
            printf("ok   %s\n", #name);                                  \
        }                                                                \
        fflush(stdout);                                                  \
    } while (0)

#define TEST_FINISH()                                                    \
    (printf("%d passed, %d failed\n", mdc_test_g.passed, mdc_test_g.failed), \
     mdc_test_g.failed ? 1 : 0)

#define TEST_FAIL_AT_(...)                                               \
    do {                                                                 \
        printf("  %s:%d: ", __FILE__, __LINE__);                         \
        printf(__VA_ARGS__);                                             \
        printf("\n");                                                    \
        mdc_test_g.current_failed = 1;                                   \
    } while (0)

#define ASSERT_TRUE(c)                                                   \
    do {                                                                 \
        if (!(c)) {                                                      \
            TEST_FAIL_AT_("expected true: %s", #c);                      \
            return;                                                      \
        }                                                                \
    } while (0)

#define ASSERT_EQ(a, b)                                                  \
    do {                                                                 \
        long long a_ = (long long)(a), b_ = (long long)(b);              \
        if (a_ != b_) {                                                  \
            TEST_FAIL_AT_("%s == %s: %lld != %lld", #a, #b, a_, b_);      \
            return;                                                      \
        }                                                                \
    } while (0)

#define ASSERT_NE(a, b)                                                  \
    do {                                                                 \
        long long a_ = (long long)(a), b_ = (long long)(b);              \
        if (a_ == b_) {                                                  \
            TEST_FAIL_AT_("%s != %s: both %lld", #a, #b, a_);             \
            return;                                                      \
        }                                                                \
    } while (0)

#define ASSERT_LE(a, b)                                                  \
    do {                                                                 \
        double a_ = (double)(a), b_ = (double)(b);                       \
        if (!(a_ <= b_)) {                                               \
            TEST_FAIL_AT_("%s <= %s: %.9g > %.9g", #a, #b, a_, b_);        \
            return;                                                      \
        }                                                                \
    } while (0)

#define ASSERT_GE(a, b) ASSERT_LE(b, a)

#define ASSERT_NEAR(a, b, tol)                                           \
    do {                                                                 \
        double a_ = (double)(a), b_ = (double)(b), t_ = (double)(tol);   \
        if (!(fabs(a_ - b_) <= t_)) {                                    \
            TEST_FAIL_AT_("%s ~ %s: %.12g vs %.12g (tol %.3g)", #a, #b, a_, b_, t_); \
            return;                                                      \
        }                                                                \
    } while (0)

#define ASSERT_STATUS(expr, want)                                        \
    do {                                                                 \
        mdc_status s_ = (expr), w_ = (want);                             \
        if (s_ != w_) {                                                  \
            TEST_FAIL_AT_("%s: got %s, want %s", #expr, mdc_status_name(s_), \
                          mdc_status_name(w_));                           \
            return;                                                      \
        }                                                                \
    } while (0)

#define ASSERT_STREQ(a, b)                                               \
    do {                                                                 \
        const char *a_ = (a), *b_ = (b);                                 \
        if (!a_ || !b_ || strcmp(a_, b_) != 0) {                         \
            TEST_FAIL_AT_("%s == %s: \"%s\" vs \"%s\"", #a, #b, a_ ? a_ : "(null)", \
                          b_ ? b_ : "(null)");                            \
            return;                                                      \
        }                                                                \
    } while (0)

/* ---- an allocator that counts, and fails allocation number N ----------- */

typedef struct test_alloc {
    long fail_at;      /* fail the allocation with this 0-based number; -1 never */
    long count;        /* allocations so far (malloc and growing realloc) */
    long live;         /* blocks currently allocated */
    size_t bytes;      /* bytes currently allocated */
    size_t peak;       /* peak of bytes */
} test_alloc;

typedef struct test_block_header {
    size_t size;
    size_t pad; /* keep 16-byte alignment */
} test_block_header;

static void *test_alloc_malloc(void *user, size_t size)
{
    test_alloc *t = (test_alloc *)user;
    test_block_header *h;
    if (t->fail_at >= 0 && t->count++ == t->fail_at) return NULL;
    if (t->fail_at < 0) t->count++;
    h = (test_block_header *)malloc(sizeof *h + size);
    if (!h) return NULL;
    h->size = size;
    t->live++;
    t->bytes += size;
    if (t->bytes > t->peak) t->peak = t->bytes;
    return h + 1;
}

static void test_alloc_free(void *user, void *ptr)
{
    test_alloc *t = (test_alloc *)user;
    test_block_header *h;
    if (!ptr) return;
    h = (test_block_header *)ptr - 1;
    t->live--;
    t->bytes -= h->size;
    free(h);
}

static void *test_alloc_realloc(void *user, void *ptr, size_t size)
{
    test_alloc *t = (test_alloc *)user;
    test_block_header *h, *n;
    size_t old;
    if (!ptr) return test_alloc_malloc(user, size);
    h = (test_block_header *)ptr - 1;
    old = h->size;
    if (t->fail_at >= 0 && t->count++ == t->fail_at) return NULL;
    if (t->fail_at < 0) t->count++;
    n = (test_block_header *)realloc(h, sizeof *n + size);
    if (!n) return NULL;
    n->size = size;
    t->bytes = t->bytes - old + size;
    if (t->bytes > t->peak) t->peak = t->bytes;
    return n + 1;
}

static inline mdc_allocator test_alloc_make(test_alloc *t, long fail_at)
{
    mdc_allocator a;
    memset(t, 0, sizeof *t);
    t->fail_at = fail_at;
    a.malloc_fn = test_alloc_malloc;
    a.realloc_fn = test_alloc_realloc;
    a.free_fn = test_alloc_free;
    a.user = t;
    return a;
}

/* Directory of the source tree's data/ and of ../shared, passed by CMake. */
#ifndef MDC_TEST_DATA_DIR
#define MDC_TEST_DATA_DIR "data"
#endif
#ifndef MDC_TEST_SHARED_DIR
#define MDC_TEST_SHARED_DIR "../shared"
#endif

/* Reads a whole file; NULL when it is missing. Caller frees. */
static inline unsigned char *test_read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    unsigned char *buf = NULL;
    long n;
    if (!f) return NULL;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0) {
        buf = (unsigned char *)malloc((size_t)n + 1);
        if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
            free(buf);
            buf = NULL;
        }
        if (buf) {
            buf[n] = 0;
            *size = (size_t)n;
        }
    }
    fclose(f);
    return buf;
}

/* A growable byte sink for the library's writers (mdc_write_fn): the bytes
 * written so far, and a refusal once more than fail_after bytes would be
 * held (-1: never). Start from test_bytes_new(); free(data) at the end. */
typedef struct test_bytes {
    unsigned char *data;
    size_t size, cap;
    long fail_after;
} test_bytes;

static inline int test_bytes_sink(void *user, const void *data, size_t size)
{
    test_bytes *b = (test_bytes *)user;
    if (b->fail_after >= 0 && b->size + size > (size_t)b->fail_after) return 1;
    if (b->size + size > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        unsigned char *p;
        while (cap < b->size + size) cap *= 2;
        p = (unsigned char *)realloc(b->data, cap);
        if (!p) return 1;
        b->data = p;
        b->cap = cap;
    }
    memcpy(b->data + b->size, data, size);
    b->size += size;
    return 0;
}

static inline test_bytes test_bytes_new(void)
{
    test_bytes b;
    memset(&b, 0, sizeof b);
    b.fail_after = -1;
    return b;
}

#endif /* MDC_TEST_H */
