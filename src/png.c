/* PNG writer with its own zlib encoder: row filters, LZ77 over hash chains
 * with lazy matching, and per block the cheapest of stored, fixed-Huffman
 * and dynamic-Huffman deflate blocks.
 *
 * Based on:
 *  - W3C, "Portable Network Graphics (PNG) Specification (Second Edition)",
 *    2003 (chunks, CRC-32, filters, the Paeth predictor).
 *  - P. Deutsch, J.-L. Gailly, RFC 1950, "ZLIB Compressed Data Format
 *    Specification version 3.3", 1996 (stream header, Adler-32).
 *  - P. Deutsch, RFC 1951, "DEFLATE Compressed Data Format Specification
 *    version 1.3", 1996 (blocks, canonical Huffman codes, length and
 *    distance codes).
 *  - J. Ziv, A. Lempel, "A Universal Algorithm for Sequential Data
 *    Compression", IEEE Trans. IT 23(3), 1977.
 *  - J. van Leeuwen, "On the construction of Huffman trees", ICALP 1976
 *    (two-queue construction from sorted weights); ITU-T T.81 (JPEG) Annex
 *    K.3 (limiting code lengths by moving leaf pairs).
 */
#include "png.h"

#include <stdio.h>
#include <string.h>

/* ---- checksums ------------------------------------------------------------- */

void mdc__crc32_table(uint32_t table[256])
{
    for (uint32_t n = 0; n < 256; ++n) {
        uint32_t c = n;
        for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xedb88320u ^ (c >> 1) : c >> 1;
        table[n] = c;
    }
}

uint32_t mdc__crc32(const uint32_t table[256], uint32_t crc, const void *data, size_t n)
{
    const unsigned char *p = (const unsigned char *)data;
    uint32_t c = crc ^ 0xffffffffu;
    for (size_t i = 0; i < n; ++i) c = table[(c ^ p[i]) & 0xffu] ^ (c >> 8);
    return c ^ 0xffffffffu;
}

uint32_t mdc__adler32(uint32_t adler, const void *data, size_t n)
{
    const unsigned char *p = (const unsigned char *)data;
    uint32_t a = adler & 0xffffu, b = adler >> 16;
    while (n > 0) {
        /* 5552 is the most bytes before b can overflow 32 bits */
        size_t m = n < 5552 ? n : 5552;
        n -= m;
        /* eight bytes a step: b gains a eight times and each byte as
         * often as a holds it, the same sums as byte by byte */
        for (; m >= 8; m -= 8, p += 8) {
            b += 8 * a + 8u * p[0] + 7u * p[1] + 6u * p[2] + 5u * p[3] + 4u * p[4] + 3u * p[5] +
                 2u * p[6] + p[7];
            a += (uint32_t)p[0] + p[1] + p[2] + p[3] + p[4] + p[5] + p[6] + p[7];
        }
        while (m--) {
            a += *p++;
            b += a;
        }
        a %= 65521u;
        b %= 65521u;
    }
    return b << 16 | a;
}

/* ---- deflate ----------------------------------------------------------------- */

#define WSIZE 32768u
#define WMASK (WSIZE - 1u)
#define HBITS 15
#define HSIZE (1u << HBITS)
#define MIN_MATCH 3
#define MAX_MATCH 258
#define BLOCK_SYMBOLS 16384u
#define STORED_MAX 65535u

static const uint16_t len_base[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,
                                      15, 17, 19, 23, 27, 31, 35, 43, 51,  59,
                                      67, 83, 99, 115, 131, 163, 195, 227, 258};
static const uint8_t len_extra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                      2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
static const uint16_t dist_base[30] = {1,    2,    3,    4,    5,    7,     9,     13,
                                       17,   25,   33,   49,   65,   97,    129,   193,
                                       257,  385,  513,  769,  1025, 1537,  2049,  3073,
                                       4097, 6145, 8193, 12289, 16385, 24577};
static const uint8_t dist_extra[30] = {0, 0, 0, 0, 1, 1, 2,  2,  3,  3,  4,  4,  5,  5,  6,
                                       6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
/* the order code-length code lengths are sent in (RFC 1951, 3.2.7) */
static const uint8_t cl_order[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5,
                                     11, 4,  12, 3, 13, 2, 14, 1, 15};

typedef struct sym {
    uint16_t lit_or_len; /* a literal byte, or a match length 3..258 */
    uint16_t dist;       /* 0 for a literal, else 1..32768 */
} sym;

typedef struct huff {
    uint16_t code[288]; /* bit-reversed, ready to send LSB first */
    uint8_t len[288];
} huff;

typedef struct deflater {
    const mdc__alloc *al;
    mdc__buf *out;
    uint64_t acc;
    int nacc;
    int fail;
    const unsigned char *data;
    size_t n;
    int max_chain, nice;
    int max_lazy; /* look for a longer match one byte on only below this length (0: never) */
    int good;     /* ... and with a quarter of the chain from this length on */
    int max_insert; /* positions inside a longer match are not all chained */
    uint32_t *head;    /* HSIZE: newest position + 1 with this hash, 0 none */
    uint32_t *prev;    /* WSIZE: previous position + 1 in the chain */
    uint32_t *head8;   /* HSIZE: newest position + 1 with this hash of 8 bytes, 0 none */
    sym *syms;
    size_t nsyms;
    uint32_t lfreq[286], dfreq[30];
    uint8_t len_sym[MAX_MATCH + 1]; /* match length -> length code - 257 */
    uint8_t dist_sym_lo[256];       /* distance - 1 below 256 -> distance code */
    uint8_t dist_sym_hi[256];       /* (distance - 1) / 128 from 2 -> distance code */
    huff fixed_l, fixed_d;
} deflater;

static void put_bits(deflater *d, uint32_t v, int n)
{
    d->acc |= (uint64_t)v << d->nacc;
    d->nacc += n;
    if (d->nacc >= 32) {
        unsigned char b[4];
        if (!mdc__buf_reserve(d->al, d->out, 4)) {
            d->fail = 1;
            d->nacc = 0;
            d->acc = 0;
            return;
        }
        for (int i = 0; i < 4; ++i) b[i] = (unsigned char)(d->acc >> (8 * i));
        memcpy(d->out->data + d->out->size, b, 4);
        d->out->size += 4;
        d->acc >>= 32;
        d->nacc -= 32;
    }
}

/* Pads to a byte boundary and moves whole bytes to the output. */
static void flush_bits(deflater *d)
{
    while (d->nacc > 0) {
        unsigned char b = (unsigned char)(d->acc & 0xffu);
        if (!mdc__buf_append(d->al, d->out, &b, 1)) d->fail = 1;
        d->acc >>= 8;
        d->nacc = d->nacc > 8 ? d->nacc - 8 : 0;
    }
    d->acc = 0;
}

static uint32_t reverse_bits(uint32_t v, int n)
{
    uint32_t r = 0;
    for (int i = 0; i < n; ++i) r |= ((v >> i) & 1u) << (n - 1 - i);
    return r;
}

/* Canonical codes from lengths (RFC 1951, 3.2.2). */
static void assign_codes(huff *h, int n)
{
    uint32_t count[16] = {0}, next[16];
    uint32_t code = 0;
    for (int i = 0; i < n; ++i) count[h->len[i]]++;
    count[0] = 0;
    for (int b = 1; b < 16; ++b) {
        code = (code + count[b - 1]) << 1;
        next[b] = code;
    }
    for (int i = 0; i < n; ++i)
        if (h->len[i]) h->code[i] = (uint16_t)reverse_bits(next[h->len[i]]++, h->len[i]);
}

/* Huffman code lengths for freq[0..n), none longer than maxbits. Always
 * gives at least two symbols a length, so every code is complete. */
static void build_lengths(const uint32_t *freq, int n, int maxbits, uint8_t *len)
{
    int order[288], m = 0, nn, li, ni;
    uint64_t w[576];
    int parent[576], depth[576];
    uint32_t count[576];
    for (int i = 0; i < n; ++i) {
        len[i] = 0;
        if (freq[i]) order[m++] = i;
    }
    if (m < 2) {
        /* a lone symbol still needs a complete code: pair it with another */
        int a = m ? order[0] : 0, b = a == 0 ? 1 : 0;
        len[a] = len[b] = 1;
        return;
    }
    /* sort by (frequency, symbol): insertion sort, n is at most 288 */
    for (int i = 1; i < m; ++i) {
        int s = order[i], j = i - 1;
        while (j >= 0 && (freq[order[j]] > freq[s] || (freq[order[j]] == freq[s] && order[j] > s))) {
            order[j + 1] = order[j];
            --j;
        }
        order[j + 1] = s;
    }
    for (int i = 0; i < m; ++i) w[i] = freq[order[i]];
    li = 0;
    ni = m;
    nn = m;
    for (int k = 0; k < m - 1; ++k) {
        int pick[2];
        for (int q = 0; q < 2; ++q) {
            if (li < m && (ni >= nn || w[li] <= w[ni]))
                pick[q] = li++;
            else
                pick[q] = ni++;
        }
        w[nn] = w[pick[0]] + w[pick[1]];
        parent[pick[0]] = parent[pick[1]] = nn;
        ++nn;
    }
    depth[nn - 1] = 0;
    for (int i = nn - 2; i >= 0; --i) depth[i] = depth[parent[i]] + 1;
    memset(count, 0, sizeof count);
    for (int i = 0; i < m; ++i) count[depth[i]]++;
    for (int i = m - 1; i > maxbits; --i)
        while (count[i] > 0) {
            int j = i - 2;
            while (count[j] == 0) --j;
            count[i] -= 2;
            count[i - 1] += 1;
            count[j + 1] += 2;
            count[j] -= 1;
        }
    /* the most frequent symbols (at the end of `order`) get the shortest codes */
    {
        int s = m - 1;
        for (int b = 1; b <= maxbits; ++b)
            for (uint32_t c = 0; c < count[b]; ++c) len[order[s--]] = (uint8_t)b;
    }
}

static int dist_code_search(uint32_t dist)
{
    int lo = 0, hi = 29;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (dist_base[mid] <= dist)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

/* The distance code of dist (1 to 32768) from two tables: distances to 256
 * one by one, beyond by 128 (every code from 16 on starts one past a
 * multiple of 128). */
static int dist_code(const deflater *d, uint32_t dist)
{
    uint32_t x = dist - 1;
    return x < 256 ? d->dist_sym_lo[x] : d->dist_sym_hi[x >> 7];
}

static void put_symbols(deflater *d, const huff *lh, const huff *dh)
{
    for (size_t i = 0; i < d->nsyms && !d->fail; ++i) {
        const sym *s = d->syms + i;
        if (s->dist == 0) {
            put_bits(d, lh->code[s->lit_or_len], lh->len[s->lit_or_len]);
        } else {
            int lc = d->len_sym[s->lit_or_len], dc = dist_code(d, s->dist);
            put_bits(d, lh->code[257 + lc], lh->len[257 + lc]);
            if (len_extra[lc]) put_bits(d, (uint32_t)(s->lit_or_len - len_base[lc]), len_extra[lc]);
            put_bits(d, dh->code[dc], dh->len[dc]);
            if (dist_extra[dc]) put_bits(d, (uint32_t)(s->dist - dist_base[dc]), dist_extra[dc]);
        }
    }
    put_bits(d, lh->code[256], lh->len[256]);
}

static uint64_t data_bits(const deflater *d, const uint8_t *ll, const uint8_t *dl)
{
    uint64_t bits = 0;
    for (int i = 0; i < 286; ++i)
        bits += (uint64_t)d->lfreq[i] * (ll[i] + (i >= 257 ? len_extra[i - 257] : 0));
    for (int i = 0; i < 30; ++i) bits += (uint64_t)d->dfreq[i] * (dl[i] + dist_extra[i]);
    return bits;
}

/* The run-length coded code lengths of a dynamic block header. */
typedef struct dyn_header {
    int hlit, hdist, hclen;
    uint8_t rle_sym[286 + 30];
    uint8_t rle_extra[286 + 30];
    int nrle;
    huff cl;
    uint64_t bits;
} dyn_header;

static void make_header(dyn_header *h, const uint8_t *ll, const uint8_t *dl)
{
    uint8_t all[286 + 30];
    uint32_t clfreq[19] = {0};
    int n, i = 0;
    h->hlit = 286;
    while (h->hlit > 257 && ll[h->hlit - 1] == 0) --h->hlit;
    h->hdist = 30;
    while (h->hdist > 1 && dl[h->hdist - 1] == 0) --h->hdist;
    memcpy(all, ll, (size_t)h->hlit);
    memcpy(all + h->hlit, dl, (size_t)h->hdist);
    n = h->hlit + h->hdist;
    h->nrle = 0;
    while (i < n) {
        int v = all[i], r = 1;
        while (i + r < n && all[i + r] == v) ++r;
        i += r;
        if (v == 0) {
            while (r >= 11) {
                int c = r > 138 ? 138 : r;
                h->rle_sym[h->nrle] = 18;
                h->rle_extra[h->nrle++] = (uint8_t)(c - 11);
                r -= c;
            }
            if (r >= 3) {
                h->rle_sym[h->nrle] = 17;
                h->rle_extra[h->nrle++] = (uint8_t)(r - 3);
                r = 0;
            }
        } else {
            h->rle_sym[h->nrle] = (uint8_t)v;
            h->rle_extra[h->nrle++] = 0;
            --r;
            while (r >= 3) {
                int c = r > 6 ? 6 : r;
                h->rle_sym[h->nrle] = 16;
                h->rle_extra[h->nrle++] = (uint8_t)(c - 3);
                r -= c;
            }
        }
        while (r-- > 0) {
            h->rle_sym[h->nrle] = (uint8_t)v;
            h->rle_extra[h->nrle++] = 0;
        }
    }
    for (int k = 0; k < h->nrle; ++k) clfreq[h->rle_sym[k]]++;
    memset(&h->cl, 0, sizeof h->cl);
    build_lengths(clfreq, 19, 7, h->cl.len);
    assign_codes(&h->cl, 19);
    h->hclen = 19;
    while (h->hclen > 4 && h->cl.len[cl_order[h->hclen - 1]] == 0) --h->hclen;
    h->bits = 5 + 5 + 4 + 3 * (uint64_t)h->hclen;
    for (int k = 0; k < h->nrle; ++k) {
        int s = h->rle_sym[k];
        h->bits += h->cl.len[s] + (s == 16 ? 2 : s == 17 ? 3 : s == 18 ? 7 : 0);
    }
}

static void put_stored(deflater *d, const unsigned char *p, size_t n, int final)
{
    do {
        size_t m = n < STORED_MAX ? n : STORED_MAX;
        int last = final && m == n;
        put_bits(d, last ? 1u : 0u, 1);
        put_bits(d, 0, 2);
        flush_bits(d);
        {
            unsigned char h[4];
            h[0] = (unsigned char)(m & 0xffu);
            h[1] = (unsigned char)(m >> 8);
            h[2] = (unsigned char)(~m & 0xffu);
            h[3] = (unsigned char)((~m >> 8) & 0xffu);
            if (!mdc__buf_append(d->al, d->out, h, 4) || !mdc__buf_append(d->al, d->out, p, m))
                d->fail = 1;
        }
        p += m;
        n -= m;
    } while (n > 0 && !d->fail);
}

/* Emits the symbols gathered for data[start, end) as the cheapest block. */
static void flush_block(deflater *d, size_t start, size_t end, int final)
{
    huff lh, dh;
    dyn_header hdr;
    uint64_t dyn_bits, fix_bits, stored_bits;
    size_t raw = end - start;
    d->lfreq[256]++;
    memset(&lh, 0, sizeof lh);
    memset(&dh, 0, sizeof dh);
    build_lengths(d->lfreq, 286, 15, lh.len);
    build_lengths(d->dfreq, 30, 15, dh.len);
    make_header(&hdr, lh.len, dh.len);
    dyn_bits = 3 + hdr.bits + data_bits(d, lh.len, dh.len);
    fix_bits = 3 + data_bits(d, d->fixed_l.len, d->fixed_d.len);
    /* each stored block costs a header, up to 7 bits of padding and LEN/NLEN */
    stored_bits = (uint64_t)((raw + STORED_MAX - 1) / STORED_MAX + (raw == 0)) * (3 + 7 + 32) +
                  8 * (uint64_t)raw;
    if (stored_bits <= dyn_bits && stored_bits <= fix_bits) {
        put_stored(d, d->data + start, raw, final);
    } else if (fix_bits <= dyn_bits) {
        put_bits(d, final ? 1u : 0u, 1);
        put_bits(d, 1, 2);
        put_symbols(d, &d->fixed_l, &d->fixed_d);
    } else {
        assign_codes(&lh, 286);
        assign_codes(&dh, 30);
        put_bits(d, final ? 1u : 0u, 1);
        put_bits(d, 2, 2);
        put_bits(d, (uint32_t)(hdr.hlit - 257), 5);
        put_bits(d, (uint32_t)(hdr.hdist - 1), 5);
        put_bits(d, (uint32_t)(hdr.hclen - 4), 4);
        for (int k = 0; k < hdr.hclen; ++k) put_bits(d, hdr.cl.len[cl_order[k]], 3);
        for (int k = 0; k < hdr.nrle; ++k) {
            int s = hdr.rle_sym[k];
            put_bits(d, hdr.cl.code[s], hdr.cl.len[s]);
            if (s == 16) put_bits(d, hdr.rle_extra[k], 2);
            if (s == 17) put_bits(d, hdr.rle_extra[k], 3);
            if (s == 18) put_bits(d, hdr.rle_extra[k], 7);
        }
        put_symbols(d, &lh, &dh);
    }
    d->nsyms = 0;
    memset(d->lfreq, 0, sizeof d->lfreq);
    memset(d->dfreq, 0, sizeof d->dfreq);
}

/* Positions are chained by their next HASH_BYTES bytes. Four rather than
 * the three of a shortest match: filtered image rows are made of few
 * distinct small differences, whose three-byte chains are long and full
 * of candidates that go no further. */
#define HASH_BYTES 4

static uint32_t hash_at(const unsigned char *p)
{
    uint32_t v = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
    return (v * 2654435761u) >> (32 - HBITS);
}

/* A hash of the next eight bytes, for a second table that holds the newest
 * position of each: a long match far back, which a short chain would not
 * reach, is found there in one probe. Built byte by byte so that the
 * stream is the same on every machine. */
static uint32_t hash8_at(const unsigned char *p)
{
    uint64_t v = (uint64_t)p[0] | (uint64_t)p[1] << 8 | (uint64_t)p[2] << 16 |
                 (uint64_t)p[3] << 24 | (uint64_t)p[4] << 32 | (uint64_t)p[5] << 40 |
                 (uint64_t)p[6] << 48 | (uint64_t)p[7] << 56;
    return (uint32_t)((v * 0x9e3779b97f4a7c15u) >> (64 - HBITS));
}

static void insert(deflater *d, size_t pos)
{
    uint32_t h;
    if (pos + HASH_BYTES > d->n) return;
    h = hash_at(d->data + pos);
    d->prev[pos & WMASK] = d->head[h];
    d->head[h] = (uint32_t)(pos + 1);
    if (pos + 8 <= d->n) d->head8[hash8_at(d->data + pos)] = (uint32_t)(pos + 1);
}

/* Length of the common prefix of a and b, at most maxlen: eight bytes at a
 * time, then byte by byte within the word that differs. */
static int match_length(const unsigned char *a, const unsigned char *b, int maxlen)
{
    int l = 0;
    while (l + 8 <= maxlen) {
        uint64_t x, y;
        memcpy(&x, a + l, 8);
        memcpy(&y, b + l, 8);
        if (x != y) {
#if defined(__GNUC__) && defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
            /* the first differing byte is the lowest set byte of x ^ y */
            l += __builtin_ctzll(x ^ y) >> 3;
            return l < maxlen ? l : maxlen;
#else
            break;
#endif
        }
        l += 8;
    }
    while (l < maxlen && a[l] == b[l]) ++l;
    return l;
}

/* Longest earlier match for data[pos..] within the window, at most
 * `chain` candidates deep; a candidate is compared in full only when it
 * agrees with data[pos..] at the byte that would make it longer than the
 * best so far. */
static int find_match(const deflater *d, size_t pos, int chain, uint32_t *dist)
{
    const unsigned char *cur = d->data + pos;
    size_t avail = d->n - pos;
    int maxlen = avail < MAX_MATCH ? (int)avail : MAX_MATCH, best = 0;
    uint32_t c;
    if (maxlen < HASH_BYTES) return 0;
    if (maxlen >= 8) {
        uint32_t c8 = d->head8[hash8_at(cur)];
        if (c8 != 0 && pos - (c8 - 1) <= WSIZE) {
            int l = match_length(d->data + c8 - 1, cur, maxlen);
            if (l >= MIN_MATCH) {
                best = l;
                *dist = (uint32_t)(pos - (c8 - 1));
                if (l >= d->nice || l == maxlen) return best;
            }
        }
    }
    c = d->head[hash_at(cur)];
    while (c != 0 && chain-- > 0) {
        size_t cp = c - 1, next;
        const unsigned char *cand;
        if (pos - cp > WSIZE) break;
        cand = d->data + cp;
        if (cand[best] == cur[best] && cand[0] == cur[0]) {
            int l = match_length(cand, cur, maxlen);
            if (l > best) {
                best = l;
                *dist = (uint32_t)(pos - cp);
                if (l >= d->nice || l == maxlen) break;
            }
        }
        next = d->prev[cp & WMASK];
        /* a slot reused by a newer position ends the chain */
        if (next == 0 || next - 1 >= cp) break;
        c = (uint32_t)next;
    }
    return best >= MIN_MATCH ? best : 0;
}

static void push_literal(deflater *d, unsigned char b)
{
    d->syms[d->nsyms].lit_or_len = b;
    d->syms[d->nsyms].dist = 0;
    d->nsyms++;
    d->lfreq[b]++;
}

static void push_match(deflater *d, int len, uint32_t dist)
{
    d->syms[d->nsyms].lit_or_len = (uint16_t)len;
    d->syms[d->nsyms].dist = (uint16_t)dist;
    d->nsyms++;
    d->lfreq[257 + d->len_sym[len]]++;
    d->dfreq[dist_code(d, dist)]++;
}

static void init_tables(deflater *d)
{
    for (int lc = 0; lc < 29; ++lc) {
        int top = lc == 28 ? MAX_MATCH : len_base[lc + 1] - 1;
        for (int l = len_base[lc]; l <= top; ++l) d->len_sym[l] = (uint8_t)lc;
    }
    /* 258 has its own code (285) although 227 + 31 reaches it too */
    d->len_sym[MAX_MATCH] = 28;
    for (uint32_t x = 0; x < 256; ++x) {
        d->dist_sym_lo[x] = (uint8_t)dist_code_search(x + 1);
        d->dist_sym_hi[x] = (uint8_t)dist_code_search((x << 7) + 1);
    }
    memset(&d->fixed_l, 0, sizeof d->fixed_l);
    memset(&d->fixed_d, 0, sizeof d->fixed_d);
    for (int i = 0; i < 288; ++i)
        d->fixed_l.len[i] = (uint8_t)(i < 144 ? 8 : i < 256 ? 9 : i < 280 ? 7 : 8);
    for (int i = 0; i < 30; ++i) d->fixed_d.len[i] = 5;
    assign_codes(&d->fixed_l, 288);
    assign_codes(&d->fixed_d, 30);
}

static void deflate_data(deflater *d)
{
    size_t i = 0, start = 0;
    int have = 0, len = 0, len2;
    uint32_t dist = 0, dist2 = 0;
    while (i < d->n && !d->fail) {
        if (!have) len = find_match(d, i, d->max_chain, &dist);
        have = 0;
        insert(d, i);
        if (len >= MIN_MATCH) {
            if (len < d->max_lazy && i + 1 < d->n) {
                len2 = find_match(d, i + 1, len >= d->good ? d->max_chain >> 2 : d->max_chain,
                                  &dist2);
                if (len2 > len) {
                    push_literal(d, d->data[i]);
                    ++i;
                    len = len2;
                    dist = dist2;
                    have = 1;
                    goto next;
                }
            }
            push_match(d, len, dist);
            if (len <= d->max_insert) {
                for (size_t j = i + 1; j < i + (size_t)len; ++j) insert(d, j);
            } else {
                /* a long match (a run of background, mostly): its first and
                 * last positions are enough for the matches after it */
                for (size_t j = i + 1; j < i + (size_t)d->max_insert / 2; ++j) insert(d, j);
                for (size_t j = i + (size_t)len - (size_t)d->max_insert / 2; j < i + (size_t)len; ++j)
                    insert(d, j);
            }
            i += (size_t)len;
        } else {
            push_literal(d, d->data[i]);
            ++i;
        }
    next:
        if (d->nsyms >= BLOCK_SYMBOLS) {
            flush_block(d, start, i, 0);
            start = i;
        }
    }
    flush_block(d, start, d->n, 1);
}

int mdc__zlib_compress(const mdc__alloc *al, const unsigned char *data, size_t n, int level,
                       mdc__buf *out)
{
    /* Per level: candidates walked per chain, the length that ends a
     * search, the length below which the next position is searched too
     * (lazy matching), the length from which that second search walks a
     * quarter of the chain, and the longest match whose positions are all
     * chained. Measured on rendered pictures (docs/rendering.md): the
     * second table of 8-byte hashes finds the long matches a deep chain
     * found, so that level 6 walks 8 candidates where it walked 128. */
    static const int chain_of[10] = {0, 4, 8, 16, 4, 8, 8, 32, 256, 4096};
    static const int nice_of[10] = {0, 16, 32, 64, 64, 128, 128, 258, 258, 258};
    static const int lazy_of[10] = {0, 0, 0, 0, 16, 16, 32, 64, 258, 258};
    static const int good_of[10] = {0, 0, 0, 0, 8, 8, 8, 16, 32, 259};
    static const int insert_of[10] = {0, 16, 16, 32, 16, 16, 16, 64, 258, 258};
    deflater *d;
    unsigned char hdr[2], tail[4];
    uint32_t adler = mdc__adler32(1, data, n);
    int ok;
    if (level < 0) level = 0;
    if (level > 9) level = 9;
    /* CMF: deflate with a 32K window; FLG: the level hint, then the check
     * bits that make the pair a multiple of 31 */
    hdr[0] = 0x78;
    hdr[1] = (unsigned char)((level <= 1 ? 0 : level <= 5 ? 1 : level == 6 ? 2 : 3) << 6);
    hdr[1] = (unsigned char)(hdr[1] + (31 - (hdr[0] * 256u + hdr[1]) % 31) % 31);
    if (!mdc__buf_append(al, out, hdr, 2)) return 0;
    d = (deflater *)mdc__malloc(al, sizeof *d);
    if (!d) return 0;
    memset(d, 0, sizeof *d);
    d->al = al;
    d->out = out;
    d->data = data;
    d->n = n;
    if (level == 0) {
        put_stored(d, data, n, 1);
    } else {
        d->max_chain = chain_of[level];
        d->nice = nice_of[level];
        d->max_lazy = lazy_of[level];
        d->good = good_of[level];
        d->max_insert = insert_of[level];
        init_tables(d);
        d->head = (uint32_t *)mdc__calloc_array(al, HSIZE, sizeof *d->head);
        d->prev = (uint32_t *)mdc__calloc_array(al, WSIZE, sizeof *d->prev);
        d->head8 = (uint32_t *)mdc__calloc_array(al, HSIZE, sizeof *d->head8);
        d->syms = (sym *)mdc__malloc_array(al, BLOCK_SYMBOLS + 2, sizeof *d->syms);
        if (!d->head || !d->prev || !d->head8 || !d->syms)
            d->fail = 1;
        else
            deflate_data(d);
        flush_bits(d);
        mdc__free(al, d->head);
        mdc__free(al, d->prev);
        mdc__free(al, d->head8);
        mdc__free(al, d->syms);
    }
    ok = !d->fail;
    mdc__free(al, d);
    if (!ok) return 0;
    for (int i = 0; i < 4; ++i) tail[i] = (unsigned char)(adler >> (24 - 8 * i));
    return mdc__buf_append(al, out, tail, 4);
}

/* ---- PNG ----------------------------------------------------------------------- */

void mdc_png_params_init(mdc_png_params *p, size_t struct_size)
{
    mdc_png_params d;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.level = 6;
    d.filter = -1;
    d.channels = 0;
    if (!p) return;
    if (struct_size > sizeof d) struct_size = sizeof d;
    memcpy(p, &d, struct_size);
    if (struct_size >= sizeof(size_t)) p->struct_size = struct_size;
}

/* The Paeth predictor, written with selects only (p - a = b - c and so
 * on), so that the compiler can run it over many bytes at once. */
/* The filter heuristic's cost of a filtered row: the sum of its bytes'
 * sizes as signed differences. A row holds at most 4 * 16384 bytes, so
 * the sum fits 32 bits. */
static uint64_t row_cost(const unsigned char *r, size_t n)
{
    uint32_t s = 0;
    for (size_t i = 0; i < n; ++i) {
        int v = (signed char)r[i];
        s += (uint32_t)(v < 0 ? -v : v);
    }
    return s;
}

/* Filters row `cur` (with `prev` above it, zeros for the first row) into
 * out[0..n) with filter type f. One loop per type, with the first pixel
 * (no left neighbour) apart, so that the compiler can keep each loop free
 * of branches and run it over many bytes at once. */
static void filter_row(int f, const unsigned char *restrict cur,
                       const unsigned char *restrict prev, size_t n, size_t bpp,
                       unsigned char *restrict out)
{
    size_t i, m = n < bpp ? n : bpp;
    switch (f) {
    case 0:
        memcpy(out, cur, n);
        break;
    case 1:
        for (i = 0; i < m; ++i) out[i] = cur[i];
        for (; i < n; ++i) out[i] = (unsigned char)(cur[i] - cur[i - bpp]);
        break;
    case 2:
        for (i = 0; i < n; ++i) out[i] = (unsigned char)(cur[i] - prev[i]);
        break;
    case 3:
        for (i = 0; i < m; ++i) out[i] = (unsigned char)(cur[i] - (prev[i] >> 1));
        for (; i < n; ++i) out[i] = (unsigned char)(cur[i] - ((cur[i - bpp] + prev[i]) >> 1));
        break;
    default:
        /* Paeth with no left neighbour predicts the byte above */
        for (i = 0; i < m; ++i) out[i] = (unsigned char)(cur[i] - prev[i]);
        for (; i < n; ++i) {
            /* the Paeth predictor (a if nearest, then b, then c) as two
             * selects, which the compiler turns into vector code */
            int a = cur[i - bpp], b = prev[i], c = prev[i - bpp];
            int pa = b - c, pb = a - c, pc = a + b - 2 * c, pred;
            pa = pa < 0 ? -pa : pa;
            pb = pb < 0 ? -pb : pb;
            pc = pc < 0 ? -pc : pc;
            pred = pb <= pc ? b : c;
            pred = pa <= pb && pa <= pc ? a : pred;
            out[i] = (unsigned char)(cur[i] - pred);
        }
        break;
    }
}

int mdc__png_filter(const mdc__alloc *al, const unsigned char *pixels, uint32_t width,
                    uint32_t height, size_t stride, int channels, int out_channels, int filter,
                    unsigned char *out)
{
    size_t rowbytes = (size_t)width * (size_t)out_channels;
    /* previous row, current row, then five candidate rows */
    unsigned char *scratch = (unsigned char *)mdc__calloc_array(al, rowbytes, 7);
    unsigned char *prev, *cur, *cand;
    if (!scratch) return 0;
    prev = scratch;
    cur = scratch + rowbytes;
    cand = scratch + 2 * rowbytes;
    for (uint32_t y = 0; y < height; ++y) {
        const unsigned char *src = pixels + (size_t)y * stride;
        unsigned char *dst = out + (size_t)y * (rowbytes + 1);
        int best = filter < 0 ? 0 : filter;
        if (out_channels == channels) {
            memcpy(cur, src, rowbytes);
        } else {
            for (uint32_t x = 0; x < width; ++x) {
                cur[3 * (size_t)x] = src[4 * (size_t)x];
                cur[3 * (size_t)x + 1] = src[4 * (size_t)x + 1];
                cur[3 * (size_t)x + 2] = src[4 * (size_t)x + 2];
            }
        }
        if (filter < 0 && y > 0 && memcmp(cur, prev, rowbytes) == 0 &&
            (cur[0] != 0 || memcmp(cur, cur + 1, rowbytes - 1) != 0)) {
            /* a row like the one above and not all zeros (a run of
             * background): Up makes it all zeros, whose cost no filter
             * before it reaches, so it is the heuristic's choice */
            best = 2;
            memset(dst + 1, 0, rowbytes);
        } else if (filter < 0) {
            uint64_t best_cost = UINT64_MAX;
            for (int f = 0; f < 5; ++f) {
                uint64_t cost;
                filter_row(f, cur, prev, rowbytes, (size_t)out_channels, cand + (size_t)f * rowbytes);
                cost = row_cost(cand + (size_t)f * rowbytes, rowbytes);
                if (cost < best_cost) {
                    best_cost = cost;
                    best = f;
                }
            }
            memcpy(dst + 1, cand + (size_t)best * rowbytes, rowbytes);
        } else {
            filter_row(best, cur, prev, rowbytes, (size_t)out_channels, dst + 1);
        }
        dst[0] = (unsigned char)best;
        {
            unsigned char *t = prev;
            prev = cur;
            cur = t;
        }
    }
    mdc__free(al, scratch);
    return 1;
}

static void put32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v >> 24);
    p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8);
    p[3] = (unsigned char)v;
}

static int write_chunk(mdc_write_fn write, void *user, const uint32_t *crc_table,
                       const char *type, const unsigned char *data, size_t n)
{
    unsigned char h[8], c[4];
    uint32_t crc;
    put32(h, (uint32_t)n);
    memcpy(h + 4, type, 4);
    crc = mdc__crc32(crc_table, 0, h + 4, 4);
    crc = mdc__crc32(crc_table, crc, data, n);
    put32(c, crc);
    if (write(user, h, 8)) return 0;
    if (n && write(user, data, n)) return 0;
    return write(user, c, 4) == 0;
}

mdc_status mdc_png_write(const unsigned char *pixels, uint32_t width, uint32_t height,
                         size_t stride, int channels, const mdc_png_params *params,
                         mdc_write_fn write, void *user, mdc_diag *diag)
{
    static const unsigned char signature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    mdc_png_params p;
    mdc__alloc al;
    mdc_status st;
    int out_ch;
    size_t rowbytes, fsize;
    unsigned char *filtered = NULL;
    mdc__buf z = {NULL, 0, 0};
    uint32_t crc_table[256];
    unsigned char ihdr[13];

    MDC_PNG_PARAMS_INIT(&p);
    if ((st = mdc__params_copy(&p, sizeof p, params, diag, "mdc_png_params")) != MDC_OK)
        return st;
    if (!mdc__alloc_init(&al, p.allocator))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "allocator lacks one of its functions");
    if (!pixels || !write)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "pixels or write is NULL");
    if (channels != 3 && channels != 4)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "channels is %d; 3 or 4",
                                channels);
    if (p.level < 0 || p.level > 9 || p.filter < -1 || p.filter > 4 ||
        (p.channels != 0 && p.channels != 3 && p.channels != 4))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "png params: level 0..9, filter -1..4, channels 0, 3 or 4");
    if (width == 0 || height == 0)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "image size %ux%u",
                                (unsigned)width, (unsigned)height);
    if (width > MDC_IMAGE_MAX_SIDE || height > MDC_IMAGE_MAX_SIDE)
        return mdc__fail_simple(diag, MDC_ERROR_LIMIT_EXCEEDED,
                                "image size %ux%u is above the limit %u", (unsigned)width,
                                (unsigned)height, MDC_IMAGE_MAX_SIDE);
    if (stride / (size_t)channels < width)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "stride %zu is below %d * width", stride, channels);
    /* the last row must lie within the address space, or row offsets wrap */
    if (height > 1 && stride > (SIZE_MAX - (size_t)channels * width) / (height - 1))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "stride %zu times %u rows overflows the address space", stride,
                                (unsigned)height);

    out_ch = p.channels == 3 ? 3 : channels;
    if (p.channels == 0 && channels == 4) {
        int opaque = 1;
        for (uint32_t y = 0; y < height && opaque; ++y) {
            const unsigned char *r = pixels + (size_t)y * stride;
            for (uint32_t x = 0; x < width; ++x)
                if (r[4 * (size_t)x + 3] != 255) {
                    opaque = 0;
                    break;
                }
        }
        out_ch = opaque ? 3 : 4;
    }
    /* sizes are below 2^31 thanks to the side limit, so none overflows */
    rowbytes = (size_t)width * (size_t)out_ch;
    fsize = (rowbytes + 1) * height;
    filtered = (unsigned char *)mdc__malloc(&al, fsize);
    if (!filtered ||
        !mdc__png_filter(&al, pixels, width, height, stride, channels, out_ch, p.filter, filtered))
        goto oom;
    if (!mdc__zlib_compress(&al, filtered, fsize, p.level, &z)) goto oom;
    mdc__free(&al, filtered);
    filtered = NULL;

    mdc__crc32_table(crc_table);
    put32(ihdr, width);
    put32(ihdr + 4, height);
    ihdr[8] = 8;                          /* bit depth */
    ihdr[9] = (unsigned char)(out_ch == 4 ? 6 : 2); /* RGBA or RGB */
    ihdr[10] = ihdr[11] = ihdr[12] = 0;   /* deflate, adaptive filters, no interlace */
    if (write(user, signature, 8) || !write_chunk(write, user, crc_table, "IHDR", ihdr, 13))
        goto io;
    for (size_t off = 0; off < z.size; off += (size_t)1 << 16) {
        size_t m = z.size - off < ((size_t)1 << 16) ? z.size - off : (size_t)1 << 16;
        if (!write_chunk(write, user, crc_table, "IDAT", z.data + off, m)) goto io;
    }
    if (!write_chunk(write, user, crc_table, "IEND", NULL, 0)) goto io;
    mdc__buf_free(&al, &z);
    mdc__diag_ok(diag);
    return MDC_OK;
oom:
    mdc__free(&al, filtered);
    mdc__buf_free(&al, &z);
    return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "no memory to encode the PNG");
io:
    mdc__buf_free(&al, &z);
    return mdc__fail_simple(diag, MDC_ERROR_IO, "the write callback failed");
}

static int file_sink(void *user, const void *data, size_t size)
{
    return fwrite(data, 1, size, (FILE *)user) != size;
}

mdc_status mdc_png_write_file(const char *path, const unsigned char *pixels, uint32_t width,
                              uint32_t height, size_t stride, int channels,
                              const mdc_png_params *params, mdc_diag *diag)
{
    FILE *f;
    mdc_status st;
    if (!path) return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "path is NULL");
    f = fopen(path, "wb");
    if (!f) return mdc__fail_simple(diag, MDC_ERROR_IO, "cannot create %s", path);
    st = mdc_png_write(pixels, width, height, stride, channels, params, file_sink, f, diag);
    if (fclose(f) != 0 && st == MDC_OK)
        st = mdc__fail_simple(diag, MDC_ERROR_IO, "cannot finish writing %s", path);
    if (st != MDC_OK) remove(path);
    return st;
}

mdc_status mdc_image_write_png(const mdc_image *image, const char *path,
                               const mdc_png_params *params, mdc_diag *diag)
{
    if (!image || !image->pixels)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "image is NULL or empty");
    return mdc_png_write_file(path, image->pixels, image->width, image->height, image->stride,
                              4, params, diag);
}
