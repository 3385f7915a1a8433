/* Internal interface of the PNG writer: the zlib encoder and checksums, so
 * that tests can drive them on their own. */
#ifndef MDC_PNG_H
#define MDC_PNG_H

#include "internal.h"

/* CRC-32 (ISO 3309, as PNG and gzip use it) of data[0..n), continuing from
 * `crc` (0 to start). table: 256 entries from mdc__crc32_table. */
void mdc__crc32_table(uint32_t table[256]);
uint32_t mdc__crc32(const uint32_t table[256], uint32_t crc, const void *data, size_t n);

/* Adler-32 (RFC 1950) of data[0..n), continuing from `adler` (1 to start). */
uint32_t mdc__adler32(uint32_t adler, const void *data, size_t n);

/* Appends a zlib stream (RFC 1950) of data[0..n) to *out. level 0 writes
 * stored blocks only; 1 to 9 trade speed for size. Returns 0 on allocation
 * failure (with *out holding a partial stream that the caller frees). */
int mdc__zlib_compress(const mdc__alloc *al, const unsigned char *data, size_t n, int level,
                       mdc__buf *out);

/* PNG scanline filtering: writes height rows of 1 + width * out_channels
 * bytes to out (a filter type byte, then the filtered row), reading rows of
 * `channels` (3 or 4) bytes a pixel `stride` apart; out_channels 3 with
 * channels 4 drops alpha. filter -1 picks per row the type with the
 * smallest sum of absolute differences (the lowest type on a tie), 0 to 4
 * uses that type for every row. Returns 0 on allocation failure. */
int mdc__png_filter(const mdc__alloc *al, const unsigned char *pixels, uint32_t width,
                    uint32_t height, size_t stride, int channels, int out_channels, int filter,
                    unsigned char *out);

#endif /* MDC_PNG_H */
