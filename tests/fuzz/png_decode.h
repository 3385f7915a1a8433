/* A small PNG decoder for checking the library's encoder, written for the
 * fuzz target from the specifications: PNG (ISO/IEC 15948, 8-bit RGB and
 * RGBA, no interlace), zlib (RFC 1950) and deflate (RFC 1951: stored,
 * fixed and dynamic Huffman blocks, canonical codes decoded a bit at a
 * time). Every CRC and the Adler-32 are checked. It is strict where the
 * encoder must be and slow where it does not matter. */
#ifndef MDC_FUZZ_PNG_DECODE_H
#define MDC_FUZZ_PNG_DECODE_H

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct pd_bits {
    const uint8_t *in;
    size_t n, at;
    uint32_t buf;
    int cnt;
    int bad;
    uint8_t *out;
    size_t outn, outcap;
} pd_bits;

static inline uint32_t pd_get(pd_bits *s, int need)
{
    uint32_t v = s->buf;
    while (s->cnt < need) {
        if (s->at >= s->n) {
            s->bad = 1;
            return 0;
        }
        v |= (uint32_t)s->in[s->at++] << s->cnt;
        s->cnt += 8;
    }
    s->buf = need < 32 ? v >> need : 0;
    s->cnt -= need;
    return need < 32 ? v & ((1u << need) - 1) : v;
}

typedef struct pd_huff {
    uint16_t count[16];   /* codes of each length */
    uint16_t symbol[320]; /* symbols in canonical order */
} pd_huff;

/* 0 for a usable code (complete, or incomplete as deflate allows for one
 * distance code), -1 when over-subscribed. */
static inline int pd_build(pd_huff *h, const uint8_t *len, int n)
{
    uint16_t offs[16];
    int left = 1;
    memset(h->count, 0, sizeof h->count);
    for (int i = 0; i < n; ++i) h->count[len[i]]++;
    h->count[0] = 0;
    for (int l = 1; l < 16; ++l) {
        left = left * 2 - h->count[l];
        if (left < 0) return -1;
    }
    offs[1] = 0;
    for (int l = 1; l < 15; ++l) offs[l + 1] = (uint16_t)(offs[l] + h->count[l]);
    for (int i = 0; i < n; ++i)
        if (len[i]) h->symbol[offs[len[i]]++] = (uint16_t)i;
    return 0;
}

static inline int pd_decode(pd_bits *s, const pd_huff *h)
{
    int code = 0, first = 0, index = 0;
    for (int l = 1; l < 16; ++l) {
        code |= (int)pd_get(s, 1);
        if (s->bad) return -1;
        if (code - h->count[l] < first) return h->symbol[index + (code - first)];
        index += h->count[l];
        first = (first + h->count[l]) << 1;
        code <<= 1;
    }
    return -1;
}

static inline int pd_put(pd_bits *s, uint8_t c)
{
    if (s->outn == s->outcap) return 0; /* more than the image holds */
    s->out[s->outn++] = c;
    return 1;
}

static inline int pd_codes(pd_bits *s, const pd_huff *lc, const pd_huff *dc)
{
    static const uint16_t lbase[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                       31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
    static const uint8_t lextra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                       2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
    static const uint16_t dbase[30] = {1,   2,   3,   4,   5,   7,    9,    13,   17,   25,
                                       33,  49,  65,  97,  129, 193,  257,  385,  513,  769,
                                       1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
    static const uint8_t dextra[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                       6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
    for (;;) {
        int sym = pd_decode(s, lc);
        if (sym < 0) return 0;
        if (sym < 256) {
            if (!pd_put(s, (uint8_t)sym)) return 0;
        } else if (sym == 256) {
            return 1;
        } else {
            size_t len, dist;
            sym -= 257;
            if (sym >= 29) return 0;
            len = lbase[sym] + pd_get(s, lextra[sym]);
            sym = pd_decode(s, dc);
            if (sym < 0 || sym >= 30) return 0;
            dist = dbase[sym] + pd_get(s, dextra[sym]);
            if (s->bad || dist > s->outn) return 0;
            while (len--)
                if (!pd_put(s, s->out[s->outn - dist])) return 0;
        }
    }
}

/* Inflates a zlib stream into out (cap bytes); returns the bytes made, or
 * (size_t)-1 when the stream is broken or does not fit. */
static inline size_t pd_inflate(const uint8_t *z, size_t n, uint8_t *out, size_t cap)
{
    pd_bits s;
    int last;
    uint32_t a = 1, b2 = 0, want;
    if (n < 6 || (z[0] & 0x0f) != 8 || (z[0] >> 4) > 7 || ((unsigned)z[0] * 256 + z[1]) % 31 != 0 ||
        (z[1] & 0x20))
        return (size_t)-1;
    memset(&s, 0, sizeof s);
    s.in = z + 2;
    s.n = n - 6;
    s.out = out;
    s.outcap = cap;
    do {
        uint32_t type;
        last = (int)pd_get(&s, 1);
        type = pd_get(&s, 2);
        if (s.bad) return (size_t)-1;
        if (type == 0) {
            uint32_t len, nlen;
            s.buf = 0;
            s.cnt = 0;
            if (s.at + 4 > s.n) return (size_t)-1;
            len = s.in[s.at] | (uint32_t)s.in[s.at + 1] << 8;
            nlen = s.in[s.at + 2] | (uint32_t)s.in[s.at + 3] << 8;
            s.at += 4;
            if ((len ^ 0xffff) != nlen || s.at + len > s.n) return (size_t)-1;
            while (len--)
                if (!pd_put(&s, s.in[s.at++])) return (size_t)-1;
        } else if (type == 1) {
            uint8_t len[288 + 30];
            pd_huff lc, dc;
            for (int i = 0; i < 288; ++i) len[i] = i < 144 ? 8 : i < 256 ? 9 : i < 280 ? 7 : 8;
            for (int i = 0; i < 30; ++i) len[288 + i] = 5;
            pd_build(&lc, len, 288);
            pd_build(&dc, len + 288, 30);
            if (!pd_codes(&s, &lc, &dc)) return (size_t)-1;
        } else if (type == 2) {
            static const uint8_t order[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};
            uint8_t len[320];
            pd_huff lc, dc, cc;
            const int nlen = (int)pd_get(&s, 5) + 257, ndist = (int)pd_get(&s, 5) + 1;
            const int ncode = (int)pd_get(&s, 4) + 4;
            int i = 0;
            if (s.bad || nlen > 286 || ndist > 30) return (size_t)-1;
            memset(len, 0, sizeof len);
            for (int k = 0; k < ncode; ++k) len[order[k]] = (uint8_t)pd_get(&s, 3);
            if (pd_build(&cc, len, 19) != 0) return (size_t)-1;
            while (i < nlen + ndist) {
                int sym = pd_decode(&s, &cc), rep;
                uint8_t v = 0;
                if (sym < 0) return (size_t)-1;
                if (sym < 16) {
                    len[i++] = (uint8_t)sym;
                    continue;
                }
                if (sym == 16) {
                    if (i == 0) return (size_t)-1;
                    v = len[i - 1];
                    rep = 3 + (int)pd_get(&s, 2);
                } else if (sym == 17) {
                    rep = 3 + (int)pd_get(&s, 3);
                } else {
                    rep = 11 + (int)pd_get(&s, 7);
                }
                if (i + rep > nlen + ndist) return (size_t)-1;
                while (rep--) len[i++] = v;
            }
            if (len[256] == 0) return (size_t)-1; /* no end-of-block code */
            if (pd_build(&lc, len, nlen) != 0 || pd_build(&dc, len + nlen, ndist) != 0) return (size_t)-1;
            if (!pd_codes(&s, &lc, &dc)) return (size_t)-1;
        } else {
            return (size_t)-1;
        }
        if (s.bad) return (size_t)-1;
    } while (!last);
    /* the Adler-32 of what came out, right after the deflate data */
    for (size_t i = 0; i < s.outn; ++i) {
        a = (a + out[i]) % 65521;
        b2 = (b2 + a) % 65521;
    }
    if (s.at != s.n) return (size_t)-1; /* bytes between the end and the checksum */
    want = (uint32_t)z[n - 4] << 24 | (uint32_t)z[n - 3] << 16 | (uint32_t)z[n - 2] << 8 | z[n - 1];
    if (want != (b2 << 16 | a)) return (size_t)-1;
    return s.outn;
}

static inline uint32_t pd_be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static inline uint32_t pd_crc(const uint8_t *p, size_t n)
{
    uint32_t c = 0xffffffffu;
    for (size_t i = 0; i < n; ++i) {
        c ^= p[i];
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1)));
    }
    return c ^ 0xffffffffu;
}

static inline int pd_paeth(int a, int b, int c)
{
    int p = a + b - c, pa = abs(p - a), pb = abs(p - b), pc = abs(p - c);
    return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

/* Decodes a whole PNG file: returns NULL and sets *why, or the pixels
 * (height rows of width * *channels bytes, caller frees). */
static inline uint8_t *pd_png(const uint8_t *f, size_t n, uint32_t *w, uint32_t *h, int *channels,
                              const char **why)
{
    static const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    uint8_t *z = NULL, *raw = NULL, *px = NULL;
    size_t zn = 0, at = 8, rowbytes, rawn;
    int seen_ihdr = 0, seen_iend = 0, ch = 0;
    *why = NULL;
    if (n < 8 || memcmp(f, sig, 8) != 0) {
        *why = "no PNG signature";
        return NULL;
    }
    while (at + 12 <= n && !seen_iend) {
        const uint32_t len = pd_be32(f + at);
        const uint8_t *type = f + at + 4, *body = f + at + 8;
        if (len > n - at - 12) {
            *why = "chunk runs past the end";
            goto fail;
        }
        if (pd_crc(type, 4 + (size_t)len) != pd_be32(body + len)) {
            *why = "bad chunk CRC";
            goto fail;
        }
        if (memcmp(type, "IHDR", 4) == 0) {
            if (seen_ihdr || len != 13 || body[8] != 8 || (body[9] != 2 && body[9] != 6) || body[10] ||
                body[11] || body[12]) {
                *why = "IHDR is not 8-bit RGB or RGBA without interlace";
                goto fail;
            }
            *w = pd_be32(body);
            *h = pd_be32(body + 4);
            ch = body[9] == 2 ? 3 : 4;
            seen_ihdr = 1;
        } else if (memcmp(type, "IDAT", 4) == 0) {
            uint8_t *nz;
            if (!seen_ihdr) {
                *why = "IDAT before IHDR";
                goto fail;
            }
            nz = (uint8_t *)realloc(z, zn + len + 1);
            if (!nz) {
                *why = "out of memory";
                goto fail;
            }
            z = nz;
            memcpy(z + zn, body, len);
            zn += len;
        } else if (memcmp(type, "IEND", 4) == 0) {
            seen_iend = 1;
        } else if (!(type[0] & 0x20)) {
            *why = "unknown critical chunk";
            goto fail;
        }
        at += 12 + (size_t)len;
    }
    if (!seen_ihdr || !seen_iend || at != n || *w == 0 || *h == 0) {
        *why = "missing IHDR or IEND, or bytes after IEND";
        goto fail;
    }
    rowbytes = (size_t)*w * (size_t)ch;
    rawn = (rowbytes + 1) * *h;
    raw = (uint8_t *)malloc(rawn + 1);
    px = (uint8_t *)malloc(rowbytes * *h);
    if (!raw || !px) {
        *why = "out of memory";
        goto fail;
    }
    if (pd_inflate(z, zn, raw, rawn) != rawn) {
        *why = "the zlib stream is broken or of the wrong length";
        goto fail;
    }
    for (uint32_t y = 0; y < *h; ++y) {
        const uint8_t ft = raw[y * (rowbytes + 1)], *r = raw + y * (rowbytes + 1) + 1;
        uint8_t *o = px + y * rowbytes;
        const uint8_t *up = y ? o - rowbytes : NULL;
        if (ft > 4) {
            *why = "unknown row filter";
            goto fail;
        }
        for (size_t x = 0; x < rowbytes; ++x) {
            const int a = x >= (size_t)ch ? o[x - ch] : 0, b = up ? up[x] : 0;
            const int c = up && x >= (size_t)ch ? up[x - ch] : 0;
            int v = r[x];
            switch (ft) {
            case 1: v += a; break;
            case 2: v += b; break;
            case 3: v += (a + b) / 2; break;
            case 4: v += pd_paeth(a, b, c); break;
            default: break;
            }
            o[x] = (uint8_t)v;
        }
    }
    free(z);
    free(raw);
    *channels = ch;
    return px;
fail:
    free(z);
    free(raw);
    free(px);
    return NULL;
}

#endif /* MDC_FUZZ_PNG_DECODE_H */
