/* Segmentation files: one non-negative integer label per face, as the
 * Princeton Segmentation Benchmark stores its human segmentations.
 *
 * Based on: X. Chen, A. Golovinskiy, T. Funkhouser, "A Benchmark for 3D
 * Mesh Segmentation", SIGGRAPH 2009 (the .seg layout of its data set). */
#include "io.h"

#include <errno.h>
#include <string.h>

/* Lines of a .seg file hold one short number; this bounds the window that
 * a file of nothing but blanks could otherwise grow. */
#define SEG_MAX_LINE ((size_t)1 << 20)

static mdc_status seg_read(const mdc__alloc *al, mdc__in *in, size_t expected,
                           uint32_t **labels, size_t *count, mdc_diag *diag)
{
    mdc__liner lr;
    uint32_t *a = NULL;
    size_t n = 0, cap = 0;
    mdc_status st = MDC_OK;
    char q[104];
    mdc__liner_init(&lr, in, SEG_MAX_LINE);
    /* a label takes at least two bytes, so the size bounds the count */
    if (expected && (uint64_t)expected <= in->total / 2 + 1) {
        a = (uint32_t *)mdc__malloc_array(al, expected, sizeof(uint32_t));
        if (!a) return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory for labels");
        cap = expected;
    }
    for (;;) {
        const char *b, *e, *p;
        uint64_t v;
        mdc__num r;
        int t = mdc__liner_token(&lr, 0, &b, &e, &st);
        if (t < 0) {
            if (st == MDC_ERROR_LIMIT_EXCEEDED)
                mdc__fail(diag, st, lr.line + 1, MDC_DIAG_NONE, MDC_DIAG_NONE,
                          "line is longer than %u bytes, more than any label needs", (unsigned)SEG_MAX_LINE);
            else
                mdc__in_fail(in, st, lr.line + 1, SEG_MAX_LINE, diag);
            goto fail;
        }
        if (t == 0) break;
        p = b;
        r = *p == '-' ? MDC__NUM_SYNTAX : mdc__parse_uint64(&p, e, &v);
        if (r == MDC__NUM_OK && p != e) r = MDC__NUM_SYNTAX;
        if (r != MDC__NUM_OK || v >= UINT32_MAX) {
            st = mdc__fail(diag, MDC_ERROR_PARSE, lr.line, MDC_DIAG_NONE, n,
                           r == MDC__NUM_SYNTAX ? "label %s is not a non-negative integer"
                                                : "label %s is above 4294967294",
                           mdc__quote(q, b, e));
            goto fail;
        }
        if (expected && n == expected) {
            st = mdc__fail(diag, MDC_ERROR_SIZE_MISMATCH, lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                           "the file has more than the %zu labels expected", expected);
            goto fail;
        }
        if (n == cap) {
            size_t nc = cap < 256 ? 256 : cap + cap / 2;
            uint32_t *g = (uint32_t *)mdc__realloc_array(al, a, nc, sizeof(uint32_t));
            if (!g) {
                st = mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory for labels");
                goto fail;
            }
            a = g;
            cap = nc;
        }
        a[n++] = (uint32_t)v;
    }
    if (expected && n != expected) {
        st = mdc__fail(diag, MDC_ERROR_SIZE_MISMATCH, lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                       "the file has %zu labels; %zu expected", n, expected);
        goto fail;
    }
    if (!a) {
        a = (uint32_t *)mdc__malloc_array(al, 1, sizeof(uint32_t));
        if (!a) return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory for labels");
    } else if (n < cap) {
        uint32_t *g = (uint32_t *)mdc__realloc_array(al, a, n ? n : 1, sizeof(uint32_t));
        if (g) a = g;
    }
    *labels = a;
    *count = n;
    mdc__diag_ok(diag);
    return MDC_OK;
fail:
    mdc__free(al, a);
    return st;
}

mdc_status mdc_seg_read_memory(const void *data, size_t size, size_t expected_count,
                               const mdc_allocator *allocator, uint32_t **labels, size_t *count,
                               mdc_diag *diag)
{
    mdc__alloc al;
    mdc__in in;
    if ((!data && size) || !labels || !count)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "data, labels or count is NULL");
    if (!mdc__alloc_init(&al, allocator))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "allocator lacks a function");
    mdc__in_memory(&in, &al, data, size);
    return seg_read(&al, &in, expected_count, labels, count, diag);
}

mdc_status mdc_seg_read_file(const char *path, size_t expected_count, const mdc_allocator *allocator,
                             uint32_t **labels, size_t *count, mdc_diag *diag)
{
    mdc__alloc al;
    mdc__in in;
    FILE *f;
    long size = -1;
    mdc_status st;
    if (!path || !labels || !count)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "path, labels or count is NULL");
    if (!mdc__alloc_init(&al, allocator))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "allocator lacks a function");
    errno = 0;
    f = fopen(path, "rb");
    if (!f) return mdc__fail_simple(diag, MDC_ERROR_IO, "cannot open the file: %s", mdc__errno_text(errno));
    if (fseek(f, 0, SEEK_END) == 0) size = ftell(f);
    if (size < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return mdc__fail_simple(diag, MDC_ERROR_IO, "cannot learn the size of the file");
    }
    mdc__in_file(&in, &al, f, (uint64_t)size);
    st = seg_read(&al, &in, expected_count, labels, count, diag);
    mdc__in_release(&in);
    fclose(f);
    return st;
}

mdc_status mdc_seg_write(const uint32_t *labels, size_t count, mdc_write_fn write, void *user,
                         mdc_diag *diag)
{
    /* no allocator is given, so the buffer lives on the stack */
    char buf[4096];
    size_t n = 0;
    if ((!labels && count) || !write)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "labels or write is NULL");
    for (size_t i = 0; i < count; ++i) {
        if (n > sizeof buf - 12) {
            if (write(user, buf, n) != 0)
                return mdc__fail_simple(diag, MDC_ERROR_IO, "the output refused a write");
            n = 0;
        }
        n += mdc__format_uint(buf + n, labels[i]);
        buf[n++] = '\n';
    }
    if (n && write(user, buf, n) != 0)
        return mdc__fail_simple(diag, MDC_ERROR_IO, "the output refused a write");
    mdc__diag_ok(diag);
    return MDC_OK;
}

static int file_sink(void *user, const void *data, size_t size)
{
    return fwrite(data, 1, size, (FILE *)user) == size ? 0 : 1;
}

mdc_status mdc_seg_write_file(const char *path, const uint32_t *labels, size_t count, mdc_diag *diag)
{
    FILE *f;
    mdc_status st;
    if (!path) return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "path is NULL");
    if (!labels && count)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "labels is NULL");
    errno = 0;
    f = fopen(path, "wb");
    if (!f) return mdc__fail_simple(diag, MDC_ERROR_IO, "cannot create the file: %s", mdc__errno_text(errno));
    st = mdc_seg_write(labels, count, file_sink, f, diag);
    if (fclose(f) != 0 && st == MDC_OK) st = mdc__fail_simple(diag, MDC_ERROR_IO, "error closing the file");
    if (st != MDC_OK) remove(path);
    return st;
}
