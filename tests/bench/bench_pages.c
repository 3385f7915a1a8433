/* What fresh memory costs: the first write to every 4 KiB page of a large
 * block, from plain malloc and from the library's default allocator (which
 * advises transparent huge pages on Linux, src/common.c), and then a second
 * pass over the same pages, which are mapped by then.
 *
 *   bench_pages [RUNS [MIB]]      (defaults: 5 runs of 96 MiB)
 *
 * Each run takes a new block from each allocator in turn and frees it
 * afterwards, so every run touches fresh pages; the medians are printed in
 * microseconds per 4 KiB page. Huge pages are not always there to be had
 * (the kernel may have none free), so the advised figure varies more. */
#include "bench_common.h"
#include "internal.h"

#define MAX_RUNS 32

static double touch(unsigned char *p, size_t n)
{
    double t0 = bench_now();
    for (size_t i = 0; i < n; i += 4096) p[i] = (unsigned char)i;
    return bench_now() - t0;
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 5;
    size_t mib = argc > 2 ? (size_t)atoi(argv[2]) : 96, n, pages;
    double plain[MAX_RUNS], advised[MAX_RUNS], again[MAX_RUNS];
    mdc__alloc al;
    if (runs < 1 || runs > MAX_RUNS) runs = 5;
    if (mib < 8 || mib > 4096) mib = 96;
    n = mib << 20;
    pages = n / 4096;
    if (!mdc__alloc_init(&al, NULL)) return 1;
    for (int r = 0; r < runs; ++r) {
        unsigned char *a = (unsigned char *)malloc(n), *b;
        if (!a) return 1;
        plain[r] = touch(a, n);
        free(a);
        b = (unsigned char *)mdc__malloc(&al, n);
        if (!b) return 1;
        advised[r] = touch(b, n);
        again[r] = touch(b, n);
        mdc__free(&al, b);
    }
    printf("first write to each 4 KiB page of a %zu MiB block, median of %d runs\n", mib, runs);
    printf("%-44s %10.2f us/page\n", "malloc", 1e6 * bench_median(plain, runs) / (double)pages);
    printf("%-44s %10.2f us/page\n", "default allocator (huge pages advised)",
           1e6 * bench_median(advised, runs) / (double)pages);
    printf("%-44s %10.2f us/page\n", "the same pages again (mapped)", 1e6 * bench_median(again, runs) / (double)pages);
    return 0;
}
