/* PNG writer benchmark: our deflate against zlib's compress2 on the same
 * filtered rows.
 *
 *   bench_png [MESH [WxH [runs [LEVELS]]]]
 *
 * renders the picture `meshdecomp MESH --render` draws (data/cow.obj at
 * 1024x768 by default), filters its rows as mdc_png_write does, then
 * prints for each of our levels and (when the benchmark was built with
 * zlib) zlib's levels 1, 6 and 9 the median processor time of `runs` (default 11)
 * compressions of those rows and the stream's size (LEVELS: which of ours,
 * as digits, "123456789" by default). Every stream of ours
 * is inflated again by zlib and compared with the rows when zlib is
 * there. */
#include "bench_picture.h"
#include "png.h"

#ifdef MDC_BENCH_ZLIB
#include <zlib.h>
#endif

#ifndef MDC_SOURCE_DIR
#define MDC_SOURCE_DIR "."
#endif

static int bench_count_sink(void *user, const void *data, size_t size)
{
    (void)data;
    *(size_t *)user += size;
    return 0;
}

static double time_ours(const mdc__alloc *al, const unsigned char *rows, size_t n, int level,
                        int runs, size_t *bytes, mdc__buf *keep)
{
    double *t = (double *)malloc((size_t)runs * sizeof *t), med;
    for (int r = -1; r < runs; ++r) {
        mdc__buf z = {NULL, 0, 0};
        double t0 = bench_cpu_now();
        if (!mdc__zlib_compress(al, rows, n, level, &z)) {
            fprintf(stderr, "bench_png: out of memory\n");
            exit(1);
        }
        if (r >= 0) t[r] = bench_cpu_now() - t0;
        *bytes = z.size;
        if (r == runs - 1)
            *keep = z;
        else
            mdc__buf_free(al, &z);
    }
    med = bench_median(t, runs);
    free(t);
    return med;
}

int main(int argc, char **argv)
{
    const char *what = argc > 1 ? argv[1] : MDC_SOURCE_DIR "/data/cow.obj";
    uint32_t w = 1024, h = 768;
    int runs = argc > 3 ? atoi(argv[3]) : 11;
    bench_picture bp;
    char label[256];
    mdc_image img;
    mdc_diag d;
    mdc__alloc al;
    unsigned char *rows;
    size_t n, rowbytes;
    int opaque = 1, ch;
    double *t;
    if (argc > 2 && sscanf(argv[2], "%ux%u", &w, &h) != 2) return 2;
    if (runs < 1) runs = 1;
    if (!bench_picture_load(&bp, what, w, h, label, sizeof label) ||
        bench_picture_render(&bp, &img, &d) != MDC_OK) {
        fprintf(stderr, "bench_png: cannot render %s\n", what);
        return 1;
    }
    mdc__alloc_init(&al, NULL);
    for (size_t i = 3; i < img.stride * img.height; i += 4) opaque &= img.pixels[i] == 255;
    ch = opaque ? 3 : 4;
    rowbytes = (size_t)w * (size_t)ch;
    n = (rowbytes + 1) * h;
    rows = (unsigned char *)malloc(n);
    t = (double *)malloc((size_t)runs * sizeof *t);
    if (!rows || !t) return 1;
    for (int r = -1; r < runs; ++r) {
        double t0 = bench_cpu_now();
        if (!mdc__png_filter(&al, img.pixels, w, h, img.stride, 4, ch, -1, rows)) return 1;
        if (r >= 0) t[r] = bench_cpu_now() - t0;
    }
    printf("%s at %ux%u: %zu bytes of filtered rows (%d channels); filtering median %.4f s\n",
           label, (unsigned)w, (unsigned)h, n, ch, bench_median(t, runs));
    for (int r = -1; r < runs; ++r) {
        size_t bytes = 0;
        double t0 = bench_cpu_now();
        if (mdc_png_write(img.pixels, w, h, img.stride, 4, NULL, bench_count_sink, &bytes, &d) !=
            MDC_OK)
            return 1;
        if (r >= 0) t[r] = bench_cpu_now() - t0;
        if (r == runs - 1)
            printf("mdc_png_write (level 6, filter and deflate): median %.4f s, %zu bytes\n",
                   bench_median(t, runs), bytes);
    }
    printf("%-10s %5s %10s %10s %8s\n", "encoder", "level", "bytes", "seconds", "MB/s");
    for (int level = 1; level <= 9; ++level) {
        size_t bytes = 0;
        if (argc > 4 && !strchr(argv[4], '0' + level)) continue;
        mdc__buf z = {NULL, 0, 0};
        double s = time_ours(&al, rows, n, level, runs, &bytes, &z);
        printf("%-10s %5d %10zu %10.4f %8.1f\n", "mdc", level, bytes, s, (double)n / s / 1e6);
#ifdef MDC_BENCH_ZLIB
        {
            unsigned char *back = (unsigned char *)malloc(n);
            uLongf m = (uLongf)n;
            if (!back || uncompress(back, &m, z.data, (uLong)z.size) != Z_OK || m != n ||
                memcmp(back, rows, n) != 0) {
                fprintf(stderr, "bench_png: zlib does not inflate level %d back to the rows\n",
                        level);
                return 1;
            }
            free(back);
        }
#endif
        mdc__buf_free(&al, &z);
    }
#ifdef MDC_BENCH_ZLIB
    {
        static const int levels[3] = {1, 6, 9};
        uLongf cap = compressBound((uLong)n);
        unsigned char *out = (unsigned char *)malloc(cap);
        if (!out) return 1;
        for (int k = 0; k < 3; ++k) {
            uLongf m = cap;
            for (int r = -1; r < runs; ++r) {
                double t0 = bench_cpu_now();
                m = cap;
                if (compress2(out, &m, rows, (uLong)n, levels[k]) != Z_OK) return 1;
                if (r >= 0) t[r] = bench_cpu_now() - t0;
            }
            {
                double s = bench_median(t, runs);
                printf("%-10s %5d %10lu %10.4f %8.1f\n", "zlib", levels[k], (unsigned long)m, s,
                       (double)n / s / 1e6);
            }
        }
        printf("(zlib %s)\n", zlibVersion());
        free(out);
    }
#else
    printf("(built without zlib: no zlib rows)\n");
#endif
    printf("%d runs each, after one untimed warm-up\n", runs);
    free(t);
    free(rows);
    mdc_image_free(&img);
    bench_picture_free(&bp);
    return 0;
}
