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
 * (the kernel may have none free), so the advised figure varies more.
 *
 * Then the latency of memory itself, in a 128 MiB block (huge pages
 * advised): a chase where each load's address comes from the load before
 * it, and as many independent loads at random addresses. */
#include "bench_common.h"
#include "internal.h"

#define MAX_RUNS 32

static uint64_t xorshift(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

/* ns per load of a dependent chase and of independent random loads. */
static int latency(const mdc__alloc *al, double *chase_ns, double *indep_ns)
{
    const size_t m = ((size_t)128 << 20) / sizeof(uint64_t), loads = 2000000;
    uint64_t *x = (uint64_t *)mdc__malloc(al, m * sizeof(uint64_t)), s = 88172645463325252ull, c = 0, sum = 0;
    double t0;
    if (!x) return 0;
    /* one random cycle through every slot (Sattolo's shuffle) */
    for (size_t i = 0; i < m; ++i) x[i] = i;
    for (size_t i = m - 1; i > 0; --i) {
        size_t j = (size_t)(xorshift(&s) % i);
        uint64_t t = x[i];
        x[i] = x[j];
        x[j] = t;
    }
    t0 = bench_now();
    for (size_t k = 0; k < loads; ++k) c = x[c];
    *chase_ns = 1e9 * (bench_now() - t0) / (double)loads;
    t0 = bench_now();
    for (size_t k = 0; k < loads; ++k) sum += x[xorshift(&s) % m];
    *indep_ns = 1e9 * (bench_now() - t0) / (double)loads;
    mdc__free(al, x);
    return (c ^ sum) != 1; /* keeps both loops; never false in practice */
}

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
    {
        double chase[MAX_RUNS], indep[MAX_RUNS];
        for (int r = 0; r < runs; ++r)
            if (!latency(&al, &chase[r], &indep[r])) return 1;
        printf("memory latency in 128 MiB, median of %d runs\n", runs);
        printf("%-44s %10.1f ns/load\n", "dependent loads (a random chase)", bench_median(chase, runs));
        printf("%-44s %10.1f ns/load\n", "independent random loads", bench_median(indep, runs));
    }
    return 0;
}
