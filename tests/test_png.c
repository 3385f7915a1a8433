/* PNG writer: every chunk's CRC and the zlib Adler-32 are checked against
 * independent bit-at-a-time implementations, and every file is decoded by
 * an inflater written here from RFC 1951 (stored, fixed and dynamic
 * blocks) back to the exact pixels. With --pngcheck PATH the files are also
 * handed to pngcheck (exit 77, skipped, when it is not installed). */
#include "png.h"
#include "test.h"

#include <meshdecomp/meshdecomp_experimental.h>

/* ---- independent checksums ---------------------------------------------- */

static uint32_t slow_crc(const unsigned char *p, size_t n)
{
    uint32_t c = 0xffffffffu;
    for (size_t i = 0; i < n; ++i) {
        c ^= p[i];
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return ~c;
}

static uint32_t slow_adler(const unsigned char *p, size_t n)
{
    uint32_t a = 1, b = 0;
    for (size_t i = 0; i < n; ++i) {
        a = (a + p[i]) % 65521u;
        b = (b + a) % 65521u;
    }
    return b << 16 | a;
}

/* ---- a small inflater ------------------------------------------------------ */

typedef struct inf {
    const unsigned char *p;
    size_t n, pos;
    uint32_t acc;
    int nacc;
    int err;
    unsigned char *out;
    size_t size, cap;
    int blocks[3]; /* stored, fixed, dynamic */
} inf;

typedef struct hcode {
    short count[16];
    short sym[320];
} hcode;

static int bits(inf *s, int n)
{
    uint32_t v;
    while (s->nacc < n) {
        if (s->pos >= s->n) {
            s->err = 1;
            return 0;
        }
        s->acc |= (uint32_t)s->p[s->pos++] << s->nacc;
        s->nacc += 8;
    }
    v = s->acc & ((1u << n) - 1u);
    s->acc >>= n;
    s->nacc -= n;
    return (int)v;
}

static void emit(inf *s, unsigned char b)
{
    if (s->size == s->cap) {
        s->cap = s->cap ? 2 * s->cap : 4096;
        s->out = (unsigned char *)realloc(s->out, s->cap);
        if (!s->out) {
            s->err = 1;
            s->cap = s->size = 0;
            return;
        }
    }
    s->out[s->size++] = b;
}

/* Builds a canonical code; returns 0 when the lengths over-subscribe. */
static int hbuild(hcode *h, const unsigned char *len, int n)
{
    short offs[16];
    int left = 1;
    memset(h->count, 0, sizeof h->count);
    for (int i = 0; i < n; ++i) h->count[len[i]]++;
    h->count[0] = 0;
    for (int b = 1; b < 16; ++b) {
        left = 2 * left - h->count[b];
        if (left < 0) return 0;
    }
    offs[1] = 0;
    for (int b = 1; b < 15; ++b) offs[b + 1] = (short)(offs[b] + h->count[b]);
    for (int i = 0; i < n; ++i)
        if (len[i]) h->sym[offs[len[i]]++] = (short)i;
    return 1;
}

/* Reads one symbol a bit at a time: codes are sent most significant bit
 * first, and at each length the codes in use are the next `count` values. */
static int hdecode(inf *s, const hcode *h)
{
    int code = 0, first = 0, index = 0;
    for (int b = 1; b < 16; ++b) {
        code |= bits(s, 1);
        if (s->err) return -1;
        if (code - first < h->count[b]) return h->sym[index + code - first];
        index += h->count[b];
        first = (first + h->count[b]) << 1;
        code <<= 1;
    }
    s->err = 1;
    return -1;
}

static const short lbase[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
static const short lext[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                               2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
static const short dbase[30] = {1,    2,    3,    4,    5,    7,    9,    13,    17,    25,
                                33,   49,   65,   97,   129,  193,  257,  385,   513,   769,
                                1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
static const short dext[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                               6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};

static void codes(inf *s, const hcode *lc, const hcode *dc)
{
    for (;;) {
        int sym = hdecode(s, lc);
        if (s->err) return;
        if (sym < 256) {
            emit(s, (unsigned char)sym);
        } else if (sym == 256) {
            return;
        } else {
            int len, d, dist;
            sym -= 257;
            if (sym >= 29) {
                s->err = 1;
                return;
            }
            len = lbase[sym] + bits(s, lext[sym]);
            d = hdecode(s, dc);
            if (s->err || d < 0 || d >= 30) {
                s->err = 1;
                return;
            }
            dist = dbase[d] + bits(s, dext[d]);
            if ((size_t)dist > s->size) {
                s->err = 1;
                return;
            }
            while (len-- > 0 && !s->err) emit(s, s->out[s->size - (size_t)dist]);
        }
    }
}

static void inflate_all(inf *s)
{
    static const unsigned char order[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5,
                                            11, 4,  12, 3, 13, 2, 14, 1, 15};
    int last;
    do {
        int type;
        last = bits(s, 1);
        type = bits(s, 2);
        if (s->err) return;
        if (type == 0) {
            unsigned len, nlen;
            s->acc = 0;
            s->nacc = 0; /* drop to the byte boundary */
            if (s->pos + 4 > s->n) {
                s->err = 1;
                return;
            }
            len = s->p[s->pos] | (unsigned)s->p[s->pos + 1] << 8;
            nlen = s->p[s->pos + 2] | (unsigned)s->p[s->pos + 3] << 8;
            s->pos += 4;
            if ((len ^ 0xffffu) != nlen || s->pos + len > s->n) {
                s->err = 1;
                return;
            }
            for (unsigned i = 0; i < len; ++i) emit(s, s->p[s->pos + i]);
            s->pos += len;
            s->blocks[0]++;
        } else if (type == 1) {
            unsigned char l[320];
            hcode lc, dc;
            for (int i = 0; i < 288; ++i) l[i] = (unsigned char)(i < 144 ? 8 : i < 256 ? 9 : i < 280 ? 7 : 8);
            hbuild(&lc, l, 288);
            for (int i = 0; i < 30; ++i) l[i] = 5;
            hbuild(&dc, l, 30);
            codes(s, &lc, &dc);
            s->blocks[1]++;
        } else if (type == 2) {
            unsigned char l[320], cl[19];
            hcode lc, dc, cc;
            int nlen = bits(s, 5) + 257, ndist = bits(s, 5) + 1, ncode = bits(s, 4) + 4, i = 0;
            memset(cl, 0, sizeof cl);
            for (int k = 0; k < ncode; ++k) cl[order[k]] = (unsigned char)bits(s, 3);
            if (s->err || !hbuild(&cc, cl, 19)) {
                s->err = 1;
                return;
            }
            while (i < nlen + ndist) {
                int sym = hdecode(&*s, &cc), rep = 0, val = 0;
                if (s->err) return;
                if (sym < 16) {
                    l[i++] = (unsigned char)sym;
                    continue;
                }
                if (sym == 16) {
                    if (i == 0) {
                        s->err = 1;
                        return;
                    }
                    val = l[i - 1];
                    rep = 3 + bits(s, 2);
                } else if (sym == 17) {
                    rep = 3 + bits(s, 3);
                } else {
                    rep = 11 + bits(s, 7);
                }
                if (i + rep > nlen + ndist) {
                    s->err = 1;
                    return;
                }
                while (rep--) l[i++] = (unsigned char)val;
            }
            if (l[256] == 0 || !hbuild(&lc, l, nlen) || !hbuild(&dc, l + nlen, ndist)) {
                s->err = 1;
                return;
            }
            codes(s, &lc, &dc);
            s->blocks[2]++;
        } else {
            s->err = 1;
            return;
        }
    } while (!last && !s->err);
}

/* ---- decoding a PNG ------------------------------------------------------------ */

typedef struct decoded {
    uint32_t w, h;
    int channels;
    unsigned char *px; /* w * h * channels */
    int blocks[3];
    int chunks;
} decoded;

static uint32_t be32(const unsigned char *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static int paeth(int a, int b, int c)
{
    int p = a + b - c, pa = abs(p - a), pb = abs(p - b), pc = abs(p - c);
    return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

/* Returns NULL on success, else what was wrong. */
static const char *decode_png(const unsigned char *f, size_t n, decoded *out)
{
    static const unsigned char sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    unsigned char *idat = NULL;
    size_t nidat = 0, pos = 8, stride;
    int seen_end = 0;
    inf s;
    memset(out, 0, sizeof *out);
    if (n < 8 || memcmp(f, sig, 8) != 0) return "bad signature";
    while (pos + 12 <= n && !seen_end) {
        uint32_t len = be32(f + pos);
        const unsigned char *type = f + pos + 4, *data = f + pos + 8;
        if (pos + 12 + len > n) return "chunk runs past the end";
        if (slow_crc(type, len + 4) != be32(data + len)) return "bad chunk CRC";
        out->chunks++;
        if (!memcmp(type, "IHDR", 4)) {
            if (len != 13 || pos != 8) return "bad IHDR";
            out->w = be32(data);
            out->h = be32(data + 4);
            if (data[8] != 8 || (data[9] != 2 && data[9] != 6) || data[10] || data[11] || data[12])
                return "unexpected IHDR fields";
            out->channels = data[9] == 6 ? 4 : 3;
        } else if (!memcmp(type, "IDAT", 4)) {
            idat = (unsigned char *)realloc(idat, nidat + len + 1);
            memcpy(idat + nidat, data, len);
            nidat += len;
        } else if (!memcmp(type, "IEND", 4)) {
            if (len != 0) return "bad IEND";
            seen_end = 1;
        } else {
            return "unexpected chunk";
        }
        pos += 12 + len;
    }
    if (!seen_end || pos != n) return "no IEND at the end";
    if (!idat || nidat < 6) return "no IDAT";
    if ((idat[0] & 15) != 8 || (idat[0] >> 4) > 7 || (idat[0] * 256u + idat[1]) % 31 != 0 ||
        (idat[1] & 32))
        return "bad zlib header";
    memset(&s, 0, sizeof s);
    s.p = idat + 2;
    s.n = nidat - 6;
    inflate_all(&s);
    if (s.err) {
        free(s.out);
        free(idat);
        return "inflate failed";
    }
    if (s.pos != s.n) {
        free(s.out);
        free(idat);
        return "data after the last block";
    }
    memcpy(out->blocks, s.blocks, sizeof s.blocks);
    if (slow_adler(s.out, s.size) != be32(idat + nidat - 4)) {
        free(s.out);
        free(idat);
        return "bad Adler-32";
    }
    free(idat);
    stride = (size_t)out->w * (size_t)out->channels;
    if (s.size != (stride + 1) * out->h) {
        free(s.out);
        return "wrong amount of image data";
    }
    out->px = (unsigned char *)malloc(stride * out->h + 1);
    for (uint32_t y = 0; y < out->h; ++y) {
        const unsigned char *r = s.out + (size_t)y * (stride + 1);
        unsigned char *o = out->px + (size_t)y * stride;
        const unsigned char *up = y ? o - stride : NULL;
        int ft = r[0], bpp = out->channels;
        if (ft > 4) {
            free(s.out);
            return "bad filter type";
        }
        for (size_t i = 0; i < stride; ++i) {
            int a = i >= (size_t)bpp ? o[i - (size_t)bpp] : 0, b = up ? up[i] : 0,
                c = (up && i >= (size_t)bpp) ? up[i - (size_t)bpp] : 0, pred = 0;
            pred = ft == 1 ? a : ft == 2 ? b : ft == 3 ? (a + b) / 2 : ft == 4 ? paeth(a, b, c) : 0;
            o[i] = (unsigned char)(r[1 + i] + pred);
        }
    }
    free(s.out);
    return NULL;
}

/* ---- helpers ------------------------------------------------------------------- */

typedef struct membuf {
    unsigned char *p;
    size_t n, cap;
    int fail_after; /* fail the call with this number; -1 never */
    int calls;
} membuf;

static int mem_sink(void *user, const void *data, size_t size)
{
    membuf *m = (membuf *)user;
    if (m->fail_after >= 0 && m->calls++ == m->fail_after) return 1;
    if (m->n + size > m->cap) {
        m->cap = (m->n + size) * 2;
        m->p = (unsigned char *)realloc(m->p, m->cap);
    }
    memcpy(m->p + m->n, data, size);
    m->n += size;
    return 0;
}

static uint64_t rng_state = 88172645463325252ULL;
static uint32_t rnd(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (uint32_t)(rng_state >> 11);
}

enum { PAT_NOISE, PAT_GRADIENT, PAT_BLOCKS, PAT_FLAT };

static unsigned char *make_image(uint32_t w, uint32_t h, int ch, size_t stride, int pattern)
{
    unsigned char *px = (unsigned char *)malloc(stride * h + 1);
    memset(px, 0xcd, stride * h);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x)
            for (int k = 0; k < ch; ++k) {
                unsigned char *o = px + (size_t)y * stride + (size_t)x * (size_t)ch + (size_t)k;
                switch (pattern) {
                case PAT_NOISE: *o = (unsigned char)rnd(); break;
                case PAT_GRADIENT: *o = (unsigned char)(x * 3 + y * (unsigned)(k + 1) + (k == 3 ? 200 : 0)); break;
                case PAT_BLOCKS: *o = (unsigned char)(((x / 7) ^ (y / 5)) * 37u + (unsigned)k * 50u); break;
                default: *o = (unsigned char)(k == 3 ? 255 : 90 + k); break;
                }
            }
    return px;
}

/* Encodes, decodes and compares; returns the decoded image's info. */
static int roundtrip(const unsigned char *px, uint32_t w, uint32_t h, size_t stride, int ch,
                     const mdc_png_params *p, decoded *d, size_t *bytes)
{
    membuf m = {NULL, 0, 0, -1, 0};
    mdc_diag diag;
    const char *err;
    int want_ch;
    if (mdc_png_write(px, w, h, stride, ch, p, mem_sink, &m, &diag) != MDC_OK) {
        printf("  write failed: %s\n", diag.message);
        free(m.p);
        return 0;
    }
    if (bytes) *bytes = m.n;
    err = decode_png(m.p, m.n, d);
    free(m.p);
    if (err) {
        printf("  decode: %s\n", err);
        return 0;
    }
    if (d->w != w || d->h != h) return 0;
    want_ch = d->channels;
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            const unsigned char *a = px + (size_t)y * stride + (size_t)x * (size_t)ch;
            const unsigned char *b = d->px + ((size_t)y * w + x) * (size_t)want_ch;
            for (int k = 0; k < 3; ++k)
                if (a[k] != b[k]) {
                    printf("  pixel %u,%u channel %d: %d vs %d\n", (unsigned)x, (unsigned)y, k, a[k], b[k]);
                    return 0;
                }
            if (want_ch == 4 && (ch == 4 ? a[3] : 255) != b[3]) return 0;
            if (want_ch == 3 && ch == 4 && a[3] != 255 && (!p || p->channels != 3)) return 0;
        }
    return 1;
}

/* ---- tests ------------------------------------------------------------------- */

TEST(checksums_match_independent_code)
{
    uint32_t table[256];
    unsigned char buf[10000];
    mdc__crc32_table(table);
    for (size_t i = 0; i < sizeof buf; ++i) buf[i] = (unsigned char)rnd();
    ASSERT_EQ(mdc__crc32(table, 0, "123456789", 9), 0xcbf43926u);
    ASSERT_EQ(mdc__adler32(1, "Wikipedia", 9), 0x11e60398u);
    ASSERT_EQ(mdc__crc32(table, 0, buf, sizeof buf), slow_crc(buf, sizeof buf));
    ASSERT_EQ(mdc__adler32(1, buf, sizeof buf), slow_adler(buf, sizeof buf));
    /* continuing a checksum equals one pass */
    ASSERT_EQ(mdc__crc32(table, mdc__crc32(table, 0, buf, 777), buf + 777, sizeof buf - 777),
              slow_crc(buf, sizeof buf));
    ASSERT_EQ(mdc__adler32(mdc__adler32(1, buf, 6000), buf + 6000, sizeof buf - 6000),
              slow_adler(buf, sizeof buf));
    memset(buf, 255, sizeof buf); /* the worst case for Adler's deferred modulo */
    ASSERT_EQ(mdc__adler32(1, buf, sizeof buf), slow_adler(buf, sizeof buf));
}

TEST(every_level_filter_and_pattern_round_trips)
{
    static const uint32_t sizes[][2] = {{1, 1}, {2, 3}, {37, 23}, {64, 1}, {1, 50}, {129, 77}};
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; ++si)
        for (int pat = 0; pat < 4; ++pat)
            for (int ch = 3; ch <= 4; ++ch) {
                uint32_t w = sizes[si][0], h = sizes[si][1];
                size_t stride = (size_t)w * (size_t)ch + (size_t)(si % 3) * 5;
                unsigned char *px = make_image(w, h, ch, stride, pat);
                for (int level = 0; level <= 9; level += (level < 2 ? 1 : 3))
                    for (int filter = -1; filter <= 4; ++filter) {
                        mdc_png_params p;
                        decoded d;
                        int ok;
                        MDC_PNG_PARAMS_INIT(&p);
                        p.level = level;
                        p.filter = filter;
                        ok = roundtrip(px, w, h, stride, ch, &p, &d, NULL);
                        free(d.px);
                        if (!ok) printf("  size %ux%u pattern %d ch %d level %d filter %d\n",
                                        (unsigned)w, (unsigned)h, pat, ch, level, filter);
                        if (!ok) free(px);
                        ASSERT_TRUE(ok);
                        if (level == 0) ASSERT_EQ(d.blocks[1] + d.blocks[2], 0);
                    }
                free(px);
            }
}

TEST(large_images_use_several_blocks_of_every_kind)
{
    /* noise gives many literal-only blocks; the gradient dynamic blocks */
    uint32_t w = 400, h = 300;
    unsigned char *noise = make_image(w, h, 4, 4 * (size_t)w, PAT_NOISE);
    unsigned char *grad = make_image(w, h, 4, 4 * (size_t)w, PAT_BLOCKS);
    decoded d;
    size_t stored_bytes = 0, bytes = 0;
    mdc_png_params p;
    int total[3] = {0, 0, 0};
    MDC_PNG_PARAMS_INIT(&p);
    p.filter = 0;
    ASSERT_TRUE(roundtrip(noise, w, h, 4 * (size_t)w, 4, &p, &d, &bytes));
    for (int k = 0; k < 3; ++k) total[k] += d.blocks[k];
    free(d.px);
    ASSERT_TRUE(d.blocks[0] + d.blocks[1] + d.blocks[2] >= 2);
    ASSERT_TRUE(roundtrip(grad, w, h, 4 * (size_t)w, 4, NULL, &d, &bytes));
    for (int k = 0; k < 3; ++k) total[k] += d.blocks[k];
    free(d.px);
    ASSERT_TRUE(d.blocks[2] >= 1);
    p.level = 0;
    ASSERT_TRUE(roundtrip(grad, w, h, 4 * (size_t)w, 4, &p, &d, &stored_bytes));
    free(d.px);
    ASSERT_TRUE(bytes * 10 < stored_bytes);
    /* a tiny image is cheapest with the fixed code */
    {
        unsigned char one[4] = {10, 20, 30, 255};
        ASSERT_TRUE(roundtrip(one, 1, 1, 4, 4, NULL, &d, NULL));
        for (int k = 0; k < 3; ++k) total[k] += d.blocks[k];
        free(d.px);
    }
    ASSERT_TRUE(total[0] >= 1);
    ASSERT_TRUE(total[1] >= 1);
    ASSERT_TRUE(total[2] >= 1);
    free(noise);
    free(grad);
}

TEST(repeats_beyond_long_matches_are_found_at_every_level)
{
    /* 40 rows of noise, then the same 40 again and again: each repeat is
     * 40 rows back (24,040 bytes), inside what was itself matched, and
     * positions inside long matches are not all chained. At every level
     * the stream must still find the repeats (the file well under a third
     * of the stored one) and decode to the same rows */
    uint32_t w = 200, h = 200;
    size_t stride = 3 * (size_t)w, stored = 0;
    unsigned char *px = make_image(w, 40, 3, stride, PAT_NOISE), *img = (unsigned char *)malloc(stride * h);
    mdc_png_params p;
    decoded d;
    ASSERT_TRUE(img != NULL);
    for (uint32_t y = 0; y < h; ++y) memcpy(img + y * stride, px + (y % 40) * stride, stride);
    MDC_PNG_PARAMS_INIT(&p);
    p.filter = 0;
    p.level = 0;
    ASSERT_TRUE(roundtrip(img, w, h, stride, 3, &p, &d, &stored));
    free(d.px);
    for (int level = 1; level <= 9; ++level) {
        size_t bytes = 0;
        p.level = level;
        ASSERT_TRUE(roundtrip(img, w, h, stride, 3, &p, &d, &bytes));
        free(d.px);
        if (bytes * 3 >= stored) printf("  level %d: %zu bytes of %zu stored\n", level, bytes, stored);
        ASSERT_TRUE(bytes * 3 < stored);
    }
    free(px);
    free(img);
}

TEST(colour_type_follows_alpha)
{
    unsigned char *px = make_image(20, 10, 4, 80, PAT_FLAT);
    decoded d;
    mdc_png_params p;
    ASSERT_TRUE(roundtrip(px, 20, 10, 80, 4, NULL, &d, NULL));
    ASSERT_EQ(d.channels, 3); /* every pixel opaque: RGB */
    free(d.px);
    px[4 * 13 + 3] = 7;
    ASSERT_TRUE(roundtrip(px, 20, 10, 80, 4, NULL, &d, NULL));
    ASSERT_EQ(d.channels, 4);
    free(d.px);
    MDC_PNG_PARAMS_INIT(&p);
    p.channels = 3;
    ASSERT_TRUE(roundtrip(px, 20, 10, 80, 4, &p, &d, NULL));
    ASSERT_EQ(d.channels, 3);
    free(d.px);
    px[4 * 13 + 3] = 255;
    p.channels = 4;
    ASSERT_TRUE(roundtrip(px, 20, 10, 80, 4, &p, &d, NULL));
    ASSERT_EQ(d.channels, 4);
    free(d.px);
    free(px);
}

TEST(output_is_deterministic)
{
    unsigned char *px = make_image(90, 60, 4, 360, PAT_BLOCKS);
    membuf a = {NULL, 0, 0, -1, 0}, b = {NULL, 0, 0, -1, 0};
    ASSERT_STATUS(mdc_png_write(px, 90, 60, 360, 4, NULL, mem_sink, &a, NULL), MDC_OK);
    ASSERT_STATUS(mdc_png_write(px, 90, 60, 360, 4, NULL, mem_sink, &b, NULL), MDC_OK);
    ASSERT_EQ(a.n, b.n);
    ASSERT_TRUE(memcmp(a.p, b.p, a.n) == 0);
    free(a.p);
    free(b.p);
    free(px);
}

TEST(bad_arguments_and_sink_failures)
{
    unsigned char px[64] = {0};
    mdc_png_params p;
    mdc_diag diag;
    membuf m = {NULL, 0, 0, -1, 0};
    ASSERT_STATUS(mdc_png_write(NULL, 2, 2, 8, 4, NULL, mem_sink, &m, NULL), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_png_write(px, 2, 2, 8, 4, NULL, NULL, &m, NULL), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_png_write(px, 0, 2, 8, 4, NULL, mem_sink, &m, NULL), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_png_write(px, 2, 2, 7, 4, NULL, mem_sink, &m, NULL), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_png_write(px, 2, 2, 8, 2, NULL, mem_sink, &m, NULL), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_png_write(px, MDC_IMAGE_MAX_SIDE + 1, 1, SIZE_MAX, 4, NULL, mem_sink, &m, &diag),
                  MDC_ERROR_LIMIT_EXCEEDED);
    MDC_PNG_PARAMS_INIT(&p);
    p.level = 10;
    ASSERT_STATUS(mdc_png_write(px, 2, 2, 8, 4, &p, mem_sink, &m, NULL), MDC_ERROR_INVALID_ARGUMENT);
    p.level = 6;
    p.struct_size = sizeof p + 8;
    ASSERT_STATUS(mdc_png_write(px, 2, 2, 8, 4, &p, mem_sink, &m, NULL), MDC_ERROR_STRUCT_SIZE);
    for (int k = 0; k < 6; ++k) {
        membuf f = {NULL, 0, 0, k, 0};
        ASSERT_STATUS(mdc_png_write(px, 2, 2, 8, 4, NULL, mem_sink, &f, &diag), MDC_ERROR_IO);
        free(f.p);
    }
    ASSERT_EQ(m.n, 0);
    ASSERT_STATUS(mdc_png_write_file("/nonexistent-dir/x.png", px, 2, 2, 8, 4, NULL, &diag),
                  MDC_ERROR_IO);
}

TEST(allocation_failures_fail_cleanly)
{
    unsigned char *px = make_image(150, 120, 4, 600, PAT_BLOCKS);
    int ok_seen = 0;
    for (long n = 0; n < 200 && !ok_seen; ++n) {
        test_alloc t;
        mdc_allocator a = test_alloc_make(&t, n);
        mdc_png_params p;
        membuf m = {NULL, 0, 0, -1, 0};
        mdc_status st;
        MDC_PNG_PARAMS_INIT(&p);
        p.allocator = &a;
        st = mdc_png_write(px, 150, 120, 600, 4, &p, mem_sink, &m, NULL);
        free(m.p);
        ASSERT_EQ(t.live, 0);
        if (st == MDC_OK)
            ok_seen = 1;
        else
            ASSERT_STATUS(st, MDC_ERROR_OUT_OF_MEMORY);
    }
    ASSERT_TRUE(ok_seen);
    free(px);
}

/* Writes a few files and runs pngcheck on each; 77 when it is missing. */
static int run_pngcheck(const char *tool)
{
    char path[512], cmd[1200];
    FILE *probe = tool ? fopen(tool, "rb") : NULL;
    int failed = 0;
    if (!probe) {
        printf("pngcheck not found: skipped\n");
        return 77;
    }
    fclose(probe);
    for (int i = 0; i < 4; ++i) {
        uint32_t w = i == 0 ? 1 : 100 + 37 * (uint32_t)i, h = i == 0 ? 1 : 80;
        int ch = i % 2 ? 3 : 4;
        unsigned char *px = make_image(w, h, ch, (size_t)w * (size_t)ch, i % 4);
        mdc_png_params p;
        MDC_PNG_PARAMS_INIT(&p);
        p.level = i == 3 ? 0 : 3 * i;
        if (i == 2) px[3] = 100; /* keep an alpha channel */
        snprintf(path, sizeof path, "%s/test_png_%d.png", MDC_TEST_BINARY_DIR, i);
        if (mdc_png_write_file(path, px, w, h, (size_t)w * (size_t)ch, ch, &p, NULL) != MDC_OK) {
            printf("FAIL cannot write %s\n", path);
            failed++;
        } else {
            snprintf(cmd, sizeof cmd, "\"%s\" -q \"%s\"", tool, path);
            if (system(cmd) != 0) {
                printf("FAIL pngcheck %s\n", path);
                failed++;
            } else {
                printf("ok   pngcheck %s\n", path);
            }
        }
        free(px);
    }
    printf("%d passed, %d failed\n", 4 - failed, failed);
    return failed ? 1 : 0;
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--pngcheck") == 0) return run_pngcheck(argv[2]);
    RUN(checksums_match_independent_code);
    RUN(every_level_filter_and_pattern_round_trips);
    RUN(large_images_use_several_blocks_of_every_kind);
    RUN(repeats_beyond_long_matches_are_found_at_every_level);
    RUN(colour_type_follows_alpha);
    RUN(output_is_deterministic);
    RUN(bad_arguments_and_sink_failures);
    RUN(allocation_failures_fail_cleanly);
    return TEST_FINISH();
}
