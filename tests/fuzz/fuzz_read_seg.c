/* Fuzz target: .seg label files. Whatever is read with no expected count
 * must read the same with the count expected, fail with
 * MDC_ERROR_SIZE_MISMATCH with any other count, and come back unchanged
 * through mdc_seg_write; a failed read hands out nothing and leaks
 * nothing, also with one allocation refused. */
#include "fuzz_read.h"

static mdc_status seg_read(const uint8_t *data, size_t size, size_t expected, long fail_at,
                           uint32_t **labels, size_t *count, long *allocs)
{
    fz_alloc fa;
    mdc_allocator a = fz_alloc_make(&fa, fail_at, 64 * size + ((size_t)1 << 20));
    mdc_diag d;
    mdc_status st;
    uint32_t *got = (uint32_t *)&fa;
    size_t n = 12345;
    fa.why = "64 bytes per input byte plus 1 MiB";
    st = mdc_seg_read_memory(data, size, expected, &a, &got, &n, &d);
    fz_check_diag(&d, st);
    fz_check_oom(&fa, st);
    if (allocs) *allocs = fa.count;
    if (st != MDC_OK) {
        FZ_CHECK(got == (uint32_t *)&fa && n == 12345);
        FZ_CHECK(fa.live == 0);
        return st;
    }
    FZ_CHECK(fa.live == 1);
    for (size_t i = 0; i < n; ++i) FZ_CHECK(got[i] < UINT32_MAX);
    if (expected) FZ_CHECK(n == expected);
    /* hand the labels over in plain malloc memory */
    *count = n;
    *labels = (uint32_t *)malloc(n ? n * sizeof(uint32_t) : 1);
    FZ_CHECK(*labels != NULL);
    if (n) memcpy(*labels, got, n * sizeof(uint32_t));
    mdc_free(&a, got);
    FZ_CHECK(fa.live == 0);
    return st;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    uint32_t *l = NULL, *l2 = NULL;
    size_t n = 0, n2 = 0;
    long allocs = 0;
    mdc_status st = seg_read(data, size, 0, -1, &l, &n, &allocs);
    const uint64_t h = fz_hash_bytes(data, size);
    if (st == MDC_OK) {
        fz_sink sk;
        FZ_CHECK(seg_read(data, size, n + 1, -1, &l2, &n2, NULL) == MDC_ERROR_SIZE_MISMATCH);
        if (n > 1) FZ_CHECK(seg_read(data, size, n - 1, -1, &l2, &n2, NULL) == MDC_ERROR_SIZE_MISMATCH);
        if (n > 0) {
            FZ_CHECK(seg_read(data, size, n, -1, &l2, &n2, NULL) == MDC_OK);
            FZ_CHECK(n2 == n && memcmp(l, l2, n * sizeof(uint32_t)) == 0);
            free(l2);
            l2 = NULL;
        }
        /* written and read back: the same labels */
        memset(&sk, 0, sizeof sk);
        sk.fail_at = -1;
        FZ_CHECK(mdc_seg_write(l, n, fz_sink_write, &sk, NULL) == MDC_OK);
        FZ_CHECK(seg_read(sk.data, sk.size, 0, -1, &l2, &n2, NULL) == MDC_OK);
        FZ_CHECK(n2 == n && (n == 0 || memcmp(l, l2, n * sizeof(uint32_t)) == 0));
        free(l2);
        l2 = NULL;
        if (sk.calls > 0) {
            /* a sink that refuses: an I/O error */
            fz_sink bad;
            memset(&bad, 0, sizeof bad);
            bad.fail_at = (long)(h % (uint64_t)sk.calls);
            FZ_CHECK(mdc_seg_write(l, n, fz_sink_write, &bad, NULL) == MDC_ERROR_IO);
            free(bad.data);
        }
        free(sk.data);
    }
    if (allocs > 0) {
        /* one allocation refused */
        mdc_status st2 = seg_read(data, size, 0, (long)(h % (uint64_t)allocs), &l2, &n2, NULL);
        FZ_CHECK(st2 == st || st2 == MDC_ERROR_OUT_OF_MEMORY);
        if (st2 == MDC_OK) free(l2);
    }
    free(l);
    return 0;
}
