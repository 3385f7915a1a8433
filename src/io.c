/* Mesh files in and out: format names and sniffing, the chunked byte
 * source and the line and token layers the text readers share, the
 * locale-independent number parser and formatter, reading a file or a
 * buffer into a mesh, the writer entry points, and the label palette.
 *
 * Based on: W. D. Clinger, "How to Read Floating Point Numbers Accurately",
 * PLDI 1990 (the exact fast path); T. J. Dekker, "A Floating-Point
 * Technique for Extending the Available Precision", Numer. Math. 18, 1971
 * (double-double products for the other cases); B. Ottosson, "A
 * perceptual color space for image processing" (OKLab), 2020, for the
 * palette. */
#include "io.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <string.h>

/* ---- format names ---------------------------------------------------------- */

const char *mdc_format_name(mdc_format format)
{
    switch (format) {
    case MDC_FORMAT_AUTO: return "auto";
    case MDC_FORMAT_OBJ: return "obj";
    case MDC_FORMAT_OFF: return "off";
    case MDC_FORMAT_PLY: return "ply";
    case MDC_FORMAT_PLY_ASCII: return "ply-ascii";
    case MDC_FORMAT_PLY_BINARY_LE: return "ply-binary-le";
    case MDC_FORMAT_PLY_BINARY_BE: return "ply-binary-be";
    case MDC_FORMAT_STL: return "stl";
    case MDC_FORMAT_STL_ASCII: return "stl-ascii";
    case MDC_FORMAT_STL_BINARY: return "stl-binary";
    case MDC_FORMAT_GLB: return "glb";
    case MDC_FORMAT_GLTF: return "gltf";
    }
    return "unknown";
}

static int lower(int c) { return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c; }

int mdc__token_is(const char *b, const char *e, const char *word)
{
    while (b < e && *word) {
        if (lower((unsigned char)*b) != *word) return 0;
        ++b;
        ++word;
    }
    return b == e && *word == '\0';
}

mdc_format mdc_format_from_path(const char *path)
{
    const char *dot = NULL, *s;
    if (!path) return MDC_FORMAT_AUTO;
    for (s = path; *s; ++s) {
        if (*s == '.') dot = s;
        else if (*s == '/' || *s == '\\') dot = NULL;
    }
    if (!dot) return MDC_FORMAT_AUTO;
    if (mdc__token_is(dot + 1, s, "obj")) return MDC_FORMAT_OBJ;
    if (mdc__token_is(dot + 1, s, "off")) return MDC_FORMAT_OFF;
    if (mdc__token_is(dot + 1, s, "ply")) return MDC_FORMAT_PLY;
    if (mdc__token_is(dot + 1, s, "stl")) return MDC_FORMAT_STL;
    if (mdc__token_is(dot + 1, s, "glb")) return MDC_FORMAT_GLB;
    if (mdc__token_is(dot + 1, s, "gltf")) return MDC_FORMAT_GLTF;
    return MDC_FORMAT_AUTO;
}

/* ---- sniffing ---------------------------------------------------------------- */

int mdc__is_off_keyword(const char *b, const char *e)
{
    if (e - b >= 2 && b[0] == 'S' && b[1] == 'T') b += 2;
    if (b < e && *b == 'C') ++b;
    if (b < e && *b == 'N') ++b;
    if (b < e && *b == '4') ++b;
    if (b < e && *b == 'n') ++b;
    return e - b == 3 && memcmp(b, "OFF", 3) == 0;
}

static int is_obj_keyword(const char *b, const char *e)
{
    static const char *const words[] = {"v", "vt", "vn", "vp", "f", "l", "p", "o",
                                        "g", "s", "usemtl", "mtllib"};
    for (size_t i = 0; i < sizeof words / sizeof words[0]; ++i) {
        size_t n = strlen(words[i]);
        if ((size_t)(e - b) == n && memcmp(b, words[i], n) == 0) return 1;
    }
    return 0;
}

/* A file that begins with "solid" is ASCII STL unless control bytes show
 * that the word was only the start of a binary header. */
int mdc__looks_textual(const unsigned char *d, size_t n)
{
    if (n > 1024) n = 1024;
    for (size_t i = 0; i < n; ++i) {
        unsigned char c = d[i];
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\v' && c != '\f') return 0;
    }
    return 1;
}

mdc_format mdc__sniff(const unsigned char *d, size_t n, uint64_t total)
{
    size_t i = 0;
    const char *b, *e, *t;
    if (!d) return MDC_FORMAT_AUTO;
    if (n >= 3 && d[0] == 0xEF && d[1] == 0xBB && d[2] == 0xBF) i = 3;
    if (n - i >= 4 && memcmp(d + i, "ply", 3) == 0) {
        const char *q = mdc__skip_blanks((const char *)d + i + 3, (const char *)d + n);
        if (q < (const char *)d + n && *q == '\n') {
            /* the encoding is on the "format" line, normally the second */
            const char *end = (const char *)d + n;
            for (const char *ln = q + 1; ln < end;) {
                const char *nl = memchr(ln, '\n', (size_t)(end - ln));
                const char *le = nl ? nl : end;
                const char *w = mdc__skip_blanks(ln, le), *we = mdc__token_end(w, le);
                if (mdc__token_is(w, we, "format")) {
                    const char *v = mdc__skip_blanks(we, le), *ve = mdc__token_end(v, le);
                    if (mdc__token_is(v, ve, "ascii")) return MDC_FORMAT_PLY_ASCII;
                    if (mdc__token_is(v, ve, "binary_little_endian")) return MDC_FORMAT_PLY_BINARY_LE;
                    if (mdc__token_is(v, ve, "binary_big_endian")) return MDC_FORMAT_PLY_BINARY_BE;
                    break;
                }
                if (mdc__token_is(w, we, "end_header") || !nl) break;
                ln = nl + 1;
            }
            return MDC_FORMAT_PLY;
        }
    }
    if (n >= 84 && total >= 84) {
        uint64_t count = (uint64_t)d[80] | (uint64_t)d[81] << 8 | (uint64_t)d[82] << 16 |
                         (uint64_t)d[83] << 24;
        if (84 + 50 * count == total) return MDC_FORMAT_STL_BINARY;
    }
    /* the first token of the first line that is not blank or a comment */
    b = (const char *)d + i;
    e = (const char *)d + n;
    for (;;) {
        while (b < e && (mdc__is_blank((unsigned char)*b) || *b == '\n')) ++b;
        if (b < e && *b == '#') {
            /* to the line end, LF or a classic Mac CR */
            while (b < e && *b != '\n' && *b != '\r') ++b;
            if (b == e) return MDC_FORMAT_AUTO;
            continue;
        }
        break;
    }
    if (b == e) return MDC_FORMAT_AUTO;
    t = mdc__token_end(b, e);
    if (mdc__is_off_keyword(b, t)) return MDC_FORMAT_OFF;
    if (mdc__token_is(b, t, "solid"))
        return mdc__looks_textual(d, n) ? MDC_FORMAT_STL_ASCII
                                   : (n >= 84 ? MDC_FORMAT_STL_BINARY : MDC_FORMAT_AUTO);
    if (is_obj_keyword(b, t)) return MDC_FORMAT_OBJ;
    return MDC_FORMAT_AUTO;
}

mdc_format mdc_format_sniff(const void *data, size_t size)
{
    return mdc__sniff((const unsigned char *)data, size, size);
}

/* ---- byte source ------------------------------------------------------------- */

const unsigned char mdc__blank[256] = {[' '] = 1, ['\t'] = 1, ['\r'] = 1, ['\v'] = 1, ['\f'] = 1};

static const unsigned char no_bytes[1] = {0};

void mdc__in_memory(mdc__in *in, const mdc__alloc *al, const void *data, size_t size)
{
    memset(in, 0, sizeof *in);
    in->al = al;
    in->base = in->p = data ? (const unsigned char *)data : no_bytes;
    in->end = in->p + (data ? size : 0);
    in->total = data ? size : 0;
    in->eof = 1;
}

void mdc__in_file(mdc__in *in, const mdc__alloc *al, FILE *f, uint64_t total)
{
    memset(in, 0, sizeof *in);
    in->al = al;
    in->base = in->p = in->end = no_bytes;
    in->total = total;
    in->f = f;
}

void mdc__in_release(mdc__in *in)
{
    mdc__free(in->al, in->buf);
    in->buf = NULL;
    in->cap = 0;
}

static void cr_to_lf(unsigned char *p, size_t n)
{
    unsigned char *e = p + n;
    while ((p = (unsigned char *)memchr(p, '\r', (size_t)(e - p))) != NULL) *p++ = '\n';
}

mdc_status mdc__in_fill(mdc__in *in, size_t want)
{
    size_t have = (size_t)(in->end - in->p);
    if (have >= want || in->eof) return MDC_OK;
    /* slide the unread bytes to the front of the window */
    in->base_off += (uint64_t)(in->p - in->base);
    if (in->buf && have && in->p != in->buf) memmove(in->buf, in->p, have);
    if (want > in->cap || !in->buf) {
        size_t cap = in->cap ? in->cap + in->cap / 2 : MDC__IN_CHUNK;
        unsigned char *nb;
        /* a small file needs a window no larger than itself; the floor
         * keeps growth geometric when the size was wrong (a file that
         * grows, or one that reports 0 bytes and has more) */
        if (!in->buf && in->total < (uint64_t)cap) cap = (size_t)in->total + 1;
        if (cap < 4096) cap = 4096;
        if (cap < want) cap = want;
        nb = (unsigned char *)mdc__realloc(in->al, in->buf, cap);
        if (!nb) return MDC_ERROR_OUT_OF_MEMORY;
        in->buf = nb;
        in->cap = cap;
    }
    in->base = in->p = in->buf;
    in->end = in->buf + have;
    /* each read fills the whole free part of the window: few, large reads */
    while (have < want && !in->eof) {
        size_t got;
        if (in->f) {
            got = fread(in->buf + have, 1, in->cap - have, in->f);
            if (got == 0) {
                if (ferror(in->f)) return MDC_ERROR_IO;
                in->eof = 1;
            }
        } else {
            got = (size_t)(in->src_end - in->src);
            if (got > in->cap - have) got = in->cap - have;
            memcpy(in->buf + have, in->src, got);
            in->src += got;
            if (in->src == in->src_end) in->eof = 1;
        }
        if (in->cr) cr_to_lf(in->buf + have, got);
        have += got;
        in->end = in->buf + have;
    }
    return MDC_OK;
}

mdc_status mdc__in_lines(mdc__in *in, size_t max_line, const char **b, const char **e)
{
    return mdc__in_lines_ex(in, max_line, 0, 0, b, e, NULL);
}

/* 1 when the line that ends with the '\n' at q[-1] ends in a backslash
 * (blanks may follow it), not looking before p. */
static int continued(const unsigned char *p, const unsigned char *q)
{
    --q;
    while (q > p && mdc__is_blank(q[-1])) --q;
    return q > p && q[-1] == '\\';
}

static int is_comment_line(const mdc__in *in, const unsigned char *p, const unsigned char *e,
                           char comment)
{
    if (mdc__in_offset(in, p) == 0 && e - p >= 3 && memcmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3;
    while (p < e && mdc__is_blank(*p)) ++p;
    if (comment == MDC__COMMENT_PLY) {
        static const char *const words[2] = {"comment", "obj_info"};
        for (int i = 0; i < 2; ++i) {
            size_t n = strlen(words[i]);
            if ((size_t)(e - p) >= n && memcmp(p, words[i], n) == 0 &&
                ((size_t)(e - p) == n || mdc__is_blank(p[n]) || p[n] == '\n'))
                return 1;
        }
        return 0;
    }
    return p < e && *p == (unsigned char)comment;
}

/* Skips the comment line at in->p, through its '\n', reading as far as it
 * goes and keeping none of it. */
static mdc_status skip_line(mdc__in *in)
{
    for (;;) {
        const unsigned char *nl = (const unsigned char *)memchr(in->p, '\n', (size_t)(in->end - in->p));
        mdc_status st;
        if (nl) {
            in->p = nl + 1;
            return MDC_OK;
        }
        in->p = in->end;
        if (in->eof) return MDC_OK;
        st = mdc__in_fill(in, 1);
        if (st != MDC_OK) return st;
    }
}

mdc_status mdc__in_lines_ex(mdc__in *in, size_t max_line, char comment, int join,
                            const char **b, const char **e, uint64_t *skipped)
{
    for (;;) {
        const unsigned char *q = in->end;
        size_t have;
        mdc_status st;
        while (q > in->p && q[-1] != '\n') --q;
        /* a continued line and its continuation stay in one block */
        while (join && q > in->p && continued(in->p, q)) {
            --q;
            while (q > in->p && q[-1] != '\n') --q;
        }
        if (q > in->p || in->eof) {
            *b = (const char *)in->p;
            *e = (const char *)(q > in->p ? q : in->end);
            return MDC_OK;
        }
        have = (size_t)(in->end - in->p);
        if (have > max_line) {
            if (!comment || !is_comment_line(in, in->p, in->end, comment))
                return MDC_ERROR_LIMIT_EXCEEDED;
            st = skip_line(in);
            if (st != MDC_OK) return st;
            if (skipped) ++*skipped;
            continue;
        }
        st = mdc__in_fill(in, have + 1);
        if (st != MDC_OK) return st;
    }
}

mdc_status mdc__in_text_begin(mdc__in *in)
{
    const unsigned char *nl, *cr;
    mdc_status st = mdc__in_fill(in, 4096);
    if (st != MDC_OK) return st;
    nl = (const unsigned char *)memchr(in->p, '\n', (size_t)(in->end - in->p));
    cr = (const unsigned char *)memchr(in->p, '\r', (size_t)((nl ? nl : in->end) - in->p));
    /* a '\r' at the end of the window may be the first half of "\r\n" */
    if (!cr || (cr + 1 == in->end ? !in->eof : cr[1] == '\n')) return MDC_OK;
    in->cr = 1;
    if (in->f || in->buf) {
        /* file input: the window is ours to change */
        cr_to_lf(in->buf + (in->p - in->buf), (size_t)(in->end - in->p));
        return MDC_OK;
    }
    in->base_off = mdc__in_offset(in, in->p);
    in->src = in->p;
    in->src_end = in->end;
    in->base = in->p = in->end = no_bytes;
    in->eof = in->src == in->src_end;
    return MDC_OK;
}

void mdc__in_text_end(mdc__in *in)
{
    if (!in->src) return;
    mdc__in_release(in);
    in->base = in->p = in->end = no_bytes;
}

mdc_status mdc__in_fail(const mdc__in *in, mdc_status st, uint64_t line, size_t max_line,
                       mdc_diag *diag)
{
    uint64_t off = line == MDC_DIAG_NONE ? mdc__in_offset(in, in->end) : MDC_DIAG_NONE;
    switch (st) {
    case MDC_ERROR_IO:
        return mdc__fail(diag, st, line, off, MDC_DIAG_NONE, "read error after byte %llu",
                         (unsigned long long)mdc__in_offset(in, in->end));
    case MDC_ERROR_LIMIT_EXCEEDED:
        return mdc__fail(diag, st, line, off, MDC_DIAG_NONE,
                         "line is longer than max_line_length (%zu bytes)", max_line);
    default: break;
    }
    return mdc__fail(diag, st, line, off, MDC_DIAG_NONE, "out of memory reading the input");
}

/* ---- lines and tokens -------------------------------------------------------- */

void mdc__liner_init(mdc__liner *lr, mdc__in *in, size_t max_line)
{
    memset(lr, 0, sizeof *lr);
    lr->in = in;
    lr->max_line = max_line;
}

int mdc__liner_next(mdc__liner *lr, const char **ls, const char **le, mdc_status *st)
{
    const char *s, *nl, *end;
    lr->tp = lr->te = NULL;
    if (lr->b == lr->e) {
        if (lr->b) lr->in->p = (const unsigned char *)lr->b;
        *st = mdc__in_lines_ex(lr->in, lr->max_line, lr->comment, 0, &lr->b, &lr->e, &lr->line);
        if (*st != MDC_OK) return -1;
        if (lr->b == lr->e) return 0;
        if (mdc__in_offset(lr->in, lr->b) == 0 && lr->e - lr->b >= 3 &&
            memcmp(lr->b, "\xEF\xBB\xBF", 3) == 0)
            lr->b += 3;
    }
    s = lr->b;
    nl = (const char *)memchr(s, '\n', (size_t)(lr->e - s));
    end = nl ? nl : lr->e;
    lr->b = nl ? nl + 1 : lr->e;
    /* counted only once it is read: callers report line + 1 for a line
     * that fails, whether it is too long or could not be read */
    if ((size_t)(end - s) > lr->max_line &&
        !(lr->comment && is_comment_line(lr->in, (const unsigned char *)s, (const unsigned char *)end,
                                         lr->comment))) {
        *st = MDC_ERROR_LIMIT_EXCEEDED;
        return -1;
    }
    lr->line++;
    if (end > s && end[-1] == '\r') --end;
    *ls = s;
    *le = end;
    return 1;
}

int mdc__liner_token(mdc__liner *lr, char comment, const char **tb, const char **te,
                     mdc_status *st)
{
    for (;;) {
        const char *p;
        if (!lr->tp || lr->tp >= lr->te) {
            const char *ls, *le;
            int r = mdc__liner_next(lr, &ls, &le, st);
            if (r <= 0) return r;
            if (comment) {
                const char *c = (const char *)memchr(ls, comment, (size_t)(le - ls));
                if (c) le = c;
            }
            if (ls == le) continue;
            lr->tp = ls;
            lr->te = le;
        }
        p = mdc__skip_blanks(lr->tp, lr->te);
        if (p == lr->te) {
            lr->tp = lr->te;
            continue;
        }
        *tb = p;
        *te = lr->tp = mdc__token_end(p, lr->te);
        return 1;
    }
}

const char *mdc__quote(char *out, const char *b, const char *e)
{
    static const char hex[] = "0123456789abcdef";
    size_t n = 0, i = 0;
    out[n++] = '\'';
    for (; b + i < e && i < 24; ++i) {
        unsigned char c = (unsigned char)b[i];
        if (c >= 0x20 && c < 0x7f && c != '\'' && c != '\\') {
            out[n++] = (char)c;
        } else {
            out[n++] = '\\';
            out[n++] = 'x';
            out[n++] = hex[c >> 4];
            out[n++] = hex[c & 15];
        }
    }
    if (b + i < e) {
        memcpy(out + n, "...", 3);
        n += 3;
    }
    out[n++] = '\'';
    out[n] = '\0';
    return out;
}

/* ---- numbers ----------------------------------------------------------------- */

/* 10^n = (hi + lo) * 2^e2 with hi in [1, 2), hi the nearest double to the
 * mantissa and lo the nearest double to the rest: exact rational arithmetic
 * gave these digits. */
typedef struct pow10_dd {
    double hi, lo;
    int e2;
} pow10_dd;

static const pow10_dd pow10_small[32] = {
    {0x1.0000000000000p+0, 0.0, 0},
    {0x1.4000000000000p+0, 0.0, 3},
    {0x1.9000000000000p+0, 0.0, 6},
    {0x1.f400000000000p+0, 0.0, 9},
    {0x1.3880000000000p+0, 0.0, 13},
    {0x1.86a0000000000p+0, 0.0, 16},
    {0x1.e848000000000p+0, 0.0, 19},
    {0x1.312d000000000p+0, 0.0, 23},
    {0x1.7d78400000000p+0, 0.0, 26},
    {0x1.dcd6500000000p+0, 0.0, 29},
    {0x1.2a05f20000000p+0, 0.0, 33},
    {0x1.74876e8000000p+0, 0.0, 36},
    {0x1.d1a94a2000000p+0, 0.0, 39},
    {0x1.2309ce5400000p+0, 0.0, 43},
    {0x1.6bcc41e900000p+0, 0.0, 46},
    {0x1.c6bf526340000p+0, 0.0, 49},
    {0x1.1c37937e08000p+0, 0.0, 53},
    {0x1.6345785d8a000p+0, 0.0, 56},
    {0x1.bc16d674ec800p+0, 0.0, 59},
    {0x1.158e460913d00p+0, 0.0, 63},
    {0x1.5af1d78b58c40p+0, 0.0, 66},
    {0x1.b1ae4d6e2ef50p+0, 0.0, 69},
    {0x1.0f0cf064dd592p+0, 0.0, 73},
    {0x1.52d02c7e14af6p+0, 0x1.0000000000000p-53, 76},
    {0x1.a784379d99db4p+0, 0x1.0000000000000p-55, 79},
    {0x1.08b2a2c280291p+0, -0x1.b000000000000p-54, 83},
    {0x1.4adf4b7320335p+0, -0x1.1c00000000000p-54, 86},
    {0x1.9d971e4fe8402p+0, -0x1.8c00000000000p-56, 89},
    {0x1.027e72f1f1281p+0, 0x1.8440000000000p-55, 93},
    {0x1.431e0fae6d721p+0, 0x1.f2a8000000000p-54, 96},
    {0x1.93e5939a08ceap+0, -0x1.215c000000000p-55, 99},
    {0x1.f8def8808b024p+0, 0x1.4b26800000000p-54, 102},
};

/* 10^(32 q) for q = -12 .. 10 */
static const pow10_dd pow10_big[23] = {
    {0x1.4d0dc7d162361p+0, 0x1.5e236e7fff57ap-57, -1276},
    {0x1.9a8542268de6ap+0, -0x1.05fedb15081b4p-56, -1170},
    {0x1.fa01712e8f047p+0, 0x1.a1124161312abp-56, -1064},
    {0x1.37d99cc506d59p+0, -0x1.44588e4c035e8p-54, -957},
    {0x1.8062864ac6f43p+0, 0x1.39fa911155ff0p-55, -851},
    {0x1.d9ca79d89462ap+0, -0x1.425b0740a9caep-55, -745},
    {0x1.23ff06eea847ap+0, -0x1.fcc24e7cae5cfp-54, -638},
    {0x1.67e9c127b6e74p+0, 0x1.26b3da42cecadp-56, -532},
    {0x1.bba08cf8c979dp+0, -0x1.afa9c1a60497dp-54, -426},
    {0x1.116805effaeaap+0, 0x1.cd88ede5810c7p-54, -319},
    {0x1.50ffd44f4a73dp+0, 0x1.a53f2398d747bp-55, -213},
    {0x1.9f623d5a8a733p+0, -0x1.a2cc10f3892d4p-54, -107},
    {0x1.0000000000000p+0, 0.0, 0},
    {0x1.3b8b5b5056e17p+0, -0x1.3107f00000000p-54, 106},
    {0x1.84f03e93ff9f5p+0, -0x1.2ac340948e389p-55, 212},
    {0x1.df67562d8b363p+0, -0x1.ae9d180b58861p-54, 318},
    {0x1.27748f9301d32p+0, -0x1.901cc86649e4ap-54, 425},
    {0x1.6c2d4256ffcc3p+0, -0x1.56a2119e533adp-57, 531},
    {0x1.c0e1ef1a724ebp+0, -0x1.4abd220ed605cp-54, 637},
    {0x1.14a52dffc6799p+0, 0x1.2f82bd6b70d9ap-55, 744},
    {0x1.54fdd7f73bf3cp+0, -0x1.7222446fe4670p-55, 850},
    {0x1.a44df832b8d46p+0, -0x1.ce31f3444e400p-57, 956},
    {0x1.03085e53e599cp+0, 0x1.baf3508ac1807p-54, 1063},
};

const double mdc__exact_pow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                       1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

typedef struct dd {
    double hi, lo;
} dd;

/* (a.hi + a.lo) * (b.hi + b.lo) to about 2^-104 relative, normalized. */
static dd dd_mul(dd a, dd b)
{
    double p = a.hi * b.hi;
    double err = fma(a.hi, b.hi, -p) + (a.hi * b.lo + a.lo * b.hi);
    dd r;
    r.hi = p + err;
    r.lo = err - (r.hi - p);
    return r;
}

/* m * 10^e10 as a double-double mantissa and a binary exponent. e10 must
 * lie in [-384, 351]. */
static dd scale_pow10(dd m, int e10, int *e2)
{
    int q = (e10 >= 0 ? e10 : e10 - 31) / 32; /* floor */
    int r = e10 - 32 * q;
    const pow10_dd *s = &pow10_small[r], *g = &pow10_big[q + 12];
    dd a = {s->hi, s->lo}, c = {g->hi, g->lo};
    *e2 = s->e2 + g->e2;
    return dd_mul(dd_mul(m, a), c);
}

static int match_word(const char *p, const char *end, const char *w)
{
    while (*w) {
        if (p == end || lower((unsigned char)*p) != *w) return 0;
        ++p;
        ++w;
    }
    return 1;
}

mdc__num mdc__parse_double_full(const char **pp, const char *end, double *out)
{
    const char *p = *pp;
    int neg = 0, any = 0, nd = 0;
    uint64_t m = 0;
    int64_t e10 = 0, ex = 0, mag;
    double v;

    if (p < end && (*p == '+' || *p == '-')) {
        neg = *p == '-';
        ++p;
    }
    for (; p < end && (unsigned)(*p - '0') < 10; ++p) {
        unsigned d = (unsigned)(*p - '0');
        any = 1;
        if (m == 0 && d == 0) continue;
        if (nd < 19) {
            m = m * 10 + d;
            ++nd;
        } else {
            ++e10; /* a digit beyond what m holds still scales the value */
        }
    }
    if (p < end && *p == '.') {
        for (++p; p < end && (unsigned)(*p - '0') < 10; ++p) {
            unsigned d = (unsigned)(*p - '0');
            any = 1;
            if (m == 0 && d == 0) {
                --e10;
            } else if (nd < 19) {
                m = m * 10 + d;
                ++nd;
                --e10;
            }
        }
    }
    if (!any) {
        if (match_word(p, end, "nan") || match_word(p, end, "inf")) return MDC__NUM_NONFINITE;
        return MDC__NUM_SYNTAX;
    }
    if (p < end && (*p == 'e' || *p == 'E')) {
        int eneg = 0, edig = 0;
        ++p;
        if (p < end && (*p == '+' || *p == '-')) {
            eneg = *p == '-';
            ++p;
        }
        for (; p < end && (unsigned)(*p - '0') < 10; ++p) {
            edig = 1;
            if (ex < 1000000) ex = ex * 10 + (*p - '0');
        }
        if (!edig) return MDC__NUM_SYNTAX;
        if (eneg) ex = -ex;
    }
    *pp = p;
    if (m == 0) {
        *out = neg ? -0.0 : 0.0;
        return MDC__NUM_OK;
    }
    e10 += ex;
    mag = e10 + nd; /* the value lies in [10^(mag-1), 10^mag) */
    if (mag > 310) return MDC__NUM_OVERFLOW;
    if (mag < -324) {
        *out = neg ? -0.0 : 0.0;
        return MDC__NUM_OK;
    }
#if FLT_EVAL_METHOD == 0
    if (nd <= 15 && e10 >= -22 && e10 <= 22) {
        /* both operands are exact, so the one rounding is IEEE's own */
        v = (double)m;
        v = e10 < 0 ? v / mdc__exact_pow10[-e10] : v * mdc__exact_pow10[e10];
        *out = neg ? -v : v;
        return MDC__NUM_OK;
    }
#endif
    {
        dd dm, r;
        int e2;
        uint64_t u;
        dm.hi = (double)m;
        u = (uint64_t)dm.hi;
        dm.lo = m >= u ? (double)(m - u) : -(double)(u - m);
        r = scale_pow10(dm, (int)e10, &e2);
        v = ldexp(r.hi, e2);
    }
    if (isinf(v)) return MDC__NUM_OVERFLOW;
    *out = neg ? -v : v;
    return MDC__NUM_OK;
}

mdc__num mdc__parse_uint64(const char **pp, const char *end, uint64_t *out)
{
    const char *p = *pp;
    uint64_t v = 0;
    int any = 0, over = 0;
    if (p < end && *p == '+') ++p;
    for (; p < end && (unsigned)(*p - '0') < 10; ++p) {
        unsigned d = (unsigned)(*p - '0');
        any = 1;
        if (v > (UINT64_MAX - d) / 10) over = 1;
        else v = v * 10 + d;
    }
    if (!any) return MDC__NUM_SYNTAX;
    *pp = p;
    if (over) return MDC__NUM_OVERFLOW;
    *out = v;
    return MDC__NUM_OK;
}

mdc__num mdc__parse_int64(const char **pp, const char *end, int64_t *out)
{
    const char *p = *pp;
    int neg = 0;
    uint64_t v;
    mdc__num r;
    if (p < end && (*p == '-' || *p == '+')) {
        neg = *p == '-';
        ++p;
    }
    if (p < end && *p == '+') return MDC__NUM_SYNTAX;
    r = mdc__parse_uint64(&p, end, &v);
    if (r != MDC__NUM_OK) {
        if (r == MDC__NUM_OVERFLOW) *pp = p;
        return r;
    }
    *pp = p;
    if (v > (uint64_t)INT64_MAX + (uint64_t)neg) return MDC__NUM_OVERFLOW;
    *out = neg ? (v == (uint64_t)INT64_MAX + 1 ? INT64_MIN : -(int64_t)v) : (int64_t)v;
    return MDC__NUM_OK;
}

mdc_status mdc__num_status(mdc__num n)
{
    switch (n) {
    case MDC__NUM_OK: return MDC_OK;
    case MDC__NUM_NONFINITE:
    case MDC__NUM_OVERFLOW: return MDC_ERROR_NON_FINITE;
    case MDC__NUM_SYNTAX: break;
    }
    return MDC_ERROR_PARSE;
}

size_t mdc__format_uint(char *out, uint64_t v)
{
    char tmp[20];
    size_t n = 0, i;
    do {
        tmp[n++] = (char)('0' + v % 10);
        v /= 10;
    } while (v);
    for (i = 0; i < n; ++i) out[i] = tmp[n - 1 - i];
    return n;
}

static const uint64_t pow10_u64[18] = {1ULL,
                                       10ULL,
                                       100ULL,
                                       1000ULL,
                                       10000ULL,
                                       100000ULL,
                                       1000000ULL,
                                       10000000ULL,
                                       100000000ULL,
                                       1000000000ULL,
                                       10000000000ULL,
                                       100000000000ULL,
                                       1000000000000ULL,
                                       10000000000000ULL,
                                       100000000000000ULL,
                                       1000000000000000ULL,
                                       10000000000000000ULL,
                                       100000000000000000ULL};

/* round(f * 2^e2 * 10^t), half to even, for results below 2^60. */
static uint64_t scaled_round(double f, int e2, int t)
{
    dd m = {f, 0.0}, r;
    int s2;
    double hi, lo, fl, frac;
    uint64_t n;
    r = scale_pow10(m, t, &s2);
    hi = ldexp(r.hi, e2 + s2);
    lo = ldexp(r.lo, e2 + s2);
    fl = floor(hi);
    frac = (hi - fl) + lo;
    n = (uint64_t)fl;
    while (frac >= 1.0) {
        ++n;
        frac -= 1.0;
    }
    while (frac < 0.0 && n > 0) {
        --n;
        frac += 1.0;
    }
    if (frac > 0.5 || (frac == 0.5 && (n & 1))) ++n;
    return n;
}

size_t mdc__format_double(char *out, double v, int prec)
{
    char dig[20];
    char *o = out;
    int e2, k, d;
    uint64_t n = 0;
    double f;
    if (prec < 1) prec = 1;
    if (prec > 17) prec = 17;
    if (signbit(v)) {
        *o++ = '-';
        v = -v;
    }
    if (v == 0.0 || !isfinite(v)) {
        *o++ = '0';
        return (size_t)(o - out);
    }
    f = frexp(v, &e2); /* v = f * 2^e2, f in [0.5, 1) */
    k = (int)floor((double)(e2 - 1) * 0.30102999566398120);
    for (;;) {
        for (int guard = 0; guard < 6; ++guard) {
            n = scaled_round(f, e2, prec - 1 - k);
            if (n >= pow10_u64[prec]) ++k;
            else if (n < pow10_u64[prec - 1]) --k;
            else break;
        }
        /* A value near DBL_MAX must not round up past it to a number no
         * reader can hold (1.7976931348623157e308 is the largest 17-digit
         * string that reads back finite): add digits until it does not. */
        if (prec >= 17 || k < 308 || (k == 308 && n * pow10_u64[17 - prec] <= 17976931348623157ULL)) break;
        ++prec;
        k = (int)floor((double)(e2 - 1) * 0.30102999566398120);
    }
    for (int i = prec - 1; i >= 0; --i) {
        dig[i] = (char)('0' + n % 10);
        n /= 10;
    }
    d = prec;
    while (d > 1 && dig[d - 1] == '0') --d;
    if (k < -4 || k >= prec) {
        int ak = k < 0 ? -k : k;
        *o++ = dig[0];
        if (d > 1) {
            *o++ = '.';
            memcpy(o, dig + 1, (size_t)(d - 1));
            o += d - 1;
        }
        *o++ = 'e';
        *o++ = k < 0 ? '-' : '+';
        if (ak >= 100) *o++ = (char)('0' + ak / 100);
        *o++ = (char)('0' + ak / 10 % 10);
        *o++ = (char)('0' + ak % 10);
    } else if (k >= 0) {
        memcpy(o, dig, (size_t)k + 1);
        o += k + 1;
        if (d > k + 1) {
            *o++ = '.';
            memcpy(o, dig + k + 1, (size_t)(d - k - 1));
            o += d - k - 1;
        }
    } else {
        *o++ = '0';
        *o++ = '.';
        for (int i = 0; i < -k - 1; ++i) *o++ = '0';
        memcpy(o, dig, (size_t)d);
        o += d;
    }
    return (size_t)(o - out);
}

/* ---- soup -------------------------------------------------------------------- */

void mdc__soup_warn(mdc__soup *s, uint64_t line, const char *fmt, ...)
{
    va_list ap;
    if (s->warn[0]) return;
    va_start(ap, fmt);
    if (vsnprintf(s->warn, sizeof s->warn, fmt, ap) < 0) snprintf(s->warn, sizeof s->warn, "warning");
    va_end(ap);
    s->warn_line = line;
}

void mdc__soup_free(const mdc__alloc *al, mdc__soup *s)
{
    mdc__free(al, s->pos);
    mdc__free(al, s->tri);
    mdc__free(al, s->labels);
    s->pos = NULL;
    s->tri = NULL;
    s->labels = NULL;
    s->nv = s->nf = s->cap_v = s->cap_f = 0;
}

/* The next capacity: 1.5x, or the hint when it lands between need and
 * that. A hint is trusted once: if it proves short, the next step is a
 * plain 1.5x, so a run of low estimates cannot make growth quadratic. */
static size_t grown(size_t cap, size_t need, size_t hint, unsigned char *hinted)
{
    size_t c = cap + cap / 2;
    if (c < 256) c = 256;
    if (!*hinted && hint >= need && hint < c) {
        c = hint;
        *hinted = 1;
    } else {
        *hinted = 0;
    }
    if (c < need) c = need;
    return c;
}

int mdc__soup_grow_v(const mdc__alloc *al, mdc__soup *s, size_t need, size_t hint)
{
    size_t c;
    double *p;
    if (need <= s->cap_v) return 1;
    c = grown(s->cap_v, need, hint, &s->hinted_v);
    p = (double *)mdc__realloc_array(al, s->pos, c, 3 * sizeof(double));
    if (!p) return 0;
    s->pos = p;
    s->cap_v = c;
    return 1;
}

int mdc__soup_grow_f(const mdc__alloc *al, mdc__soup *s, size_t need, size_t hint)
{
    size_t c;
    uint32_t *t;
    if (need <= s->cap_f) return 1;
    c = grown(s->cap_f, need, hint, &s->hinted_f);
    if (s->want_labels) {
        uint32_t *l = (uint32_t *)mdc__realloc_array(al, s->labels, c, sizeof(uint32_t));
        if (!l) return 0;
        s->labels = l;
    }
    t = (uint32_t *)mdc__realloc_array(al, s->tri, c, 3 * sizeof(uint32_t));
    if (!t) return 0;
    s->tri = t;
    s->cap_f = c;
    return 1;
}

void mdc__soup_shrink(const mdc__alloc *al, mdc__soup *s)
{
    if (s->pos && s->nv < s->cap_v) {
        double *p = (double *)mdc__realloc_array(al, s->pos, s->nv ? s->nv : 1, 3 * sizeof(double));
        if (p) {
            s->pos = p;
            s->cap_v = s->nv ? s->nv : 1;
        }
    }
    if (s->tri && s->nf < s->cap_f) {
        size_t c = s->nf ? s->nf : 1;
        uint32_t *t = (uint32_t *)mdc__realloc_array(al, s->tri, c, 3 * sizeof(uint32_t));
        if (!t) return;
        s->tri = t;
        s->cap_f = c; /* labels, if their shrink fails, only keep more room */
        if (s->labels) {
            uint32_t *l = (uint32_t *)mdc__realloc_array(al, s->labels, c, sizeof(uint32_t));
            if (l) s->labels = l;
        }
    }
}

/* ---- reading ----------------------------------------------------------------- */

mdc_status mdc__read_soup(const mdc__alloc *al, const mdc_mesh_params *params, mdc__in *in,
                          mdc_format format, mdc__soup *out, mdc_diag *diag)
{
    if (format == MDC_FORMAT_AUTO) {
        mdc_status st = mdc__in_fill(in, 4096);
        if (st != MDC_OK)
            return mdc__fail(diag, st, MDC_DIAG_NONE, 0, MDC_DIAG_NONE,
                             st == MDC_ERROR_IO ? "read error" : "out of memory reading the file");
        format = mdc__sniff(in->p, (size_t)(in->end - in->p), in->total);
        if (format == MDC_FORMAT_AUTO)
            return mdc__fail(diag, MDC_ERROR_UNKNOWN_FORMAT, MDC_DIAG_NONE, 0, MDC_DIAG_NONE,
                             in->end == in->p ? "the input is empty"
                                            : "the content is not OBJ, OFF, PLY or STL");
    }
    switch (format) {
    case MDC_FORMAT_OBJ: return mdc__read_obj_in(al, params, in, out, diag);
    case MDC_FORMAT_OFF: return mdc__read_off_in(al, params, in, out, diag);
    case MDC_FORMAT_PLY:
    case MDC_FORMAT_PLY_ASCII:
    case MDC_FORMAT_PLY_BINARY_LE:
    case MDC_FORMAT_PLY_BINARY_BE: return mdc__read_ply_in(al, params, in, out, diag);
    case MDC_FORMAT_STL:
    case MDC_FORMAT_STL_ASCII:
    case MDC_FORMAT_STL_BINARY: return mdc__read_stl_in(al, params, in, format, out, diag);
    case MDC_FORMAT_GLB:
    case MDC_FORMAT_GLTF:
        return mdc__fail_simple(diag, MDC_ERROR_UNSUPPORTED, "glTF is written, not read (read OBJ, OFF, PLY or STL)");
    case MDC_FORMAT_AUTO: break;
    }
    return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "unknown format value %d", (int)format);
}

const char *mdc__errno_text(int e)
{
    switch (e) {
#ifdef ENOENT
    case ENOENT: return "no such file or directory";
#endif
#ifdef EACCES
    case EACCES: return "permission denied";
#endif
#ifdef EISDIR
    case EISDIR: return "is a directory";
#endif
#ifdef ENOTDIR
    case ENOTDIR: return "a component of the path is not a directory";
#endif
#ifdef ENAMETOOLONG
    case ENAMETOOLONG: return "file name too long";
#endif
#ifdef EMFILE
    case EMFILE: return "too many open files";
#endif
    default: break;
    }
    return "the system refused";
}

/* A stream whose size cannot be learnt is read whole, since checks of
 * header counts against the bytes present need the size. */
static mdc_status slurp(const mdc__alloc *al, FILE *f, mdc__buf *b, mdc_diag *diag)
{
    for (;;) {
        size_t got;
        if (!mdc__buf_reserve(al, b, MDC__IN_CHUNK))
            return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory reading the file");
        got = fread(b->data + b->size, 1, MDC__IN_CHUNK, f);
        b->size += got;
        if (got == 0) {
            if (ferror(f))
                return mdc__fail(diag, MDC_ERROR_IO, MDC_DIAG_NONE, b->size, MDC_DIAG_NONE,
                                 "read error");
            return MDC_OK;
        }
    }
}

mdc_status mdc__read_file_soup(const mdc__alloc *al, const mdc_mesh_params *params,
                               const char *path, mdc_format format, mdc__soup *out,
                               mdc_diag *diag)
{
    FILE *f;
    long size = -1;
    mdc__in in;
    mdc__buf whole = {NULL, 0, 0};
    mdc_status st;
    errno = 0;
    f = fopen(path, "rb");
    if (!f)
        return mdc__fail_simple(diag, MDC_ERROR_IO, "cannot open the file: %s", mdc__errno_text(errno));
    if (format == MDC_FORMAT_AUTO) format = mdc_format_from_path(path);
    if (fseek(f, 0, SEEK_END) == 0) size = ftell(f);
    if (size >= 0 && fseek(f, 0, SEEK_SET) == 0) {
        mdc__in_file(&in, al, f, (uint64_t)size);
        st = mdc__read_soup(al, params, &in, format, out, diag);
        mdc__in_release(&in);
    } else {
        clearerr(f);
        st = slurp(al, f, &whole, diag);
        if (st == MDC_OK) {
            mdc__in_memory(&in, al, whole.data, whole.size);
            st = mdc__read_soup(al, params, &in, format, out, diag);
        }
        mdc__buf_free(al, &whole);
    }
    fclose(f);
    return st;
}

/* Hands a soup to the mesh build, which owns the arrays from here on. */
static mdc_status build(const mdc__alloc *al, const mdc_mesh_params *params, mdc__soup *s,
                        mdc_mesh **out, mdc_diag *diag)
{
    mdc_status st;
    mdc__free(al, s->labels);
    s->labels = NULL;
    if (s->nf == 0) {
        mdc__soup_free(al, s);
        return mdc__fail_simple(diag, MDC_ERROR_EMPTY_MESH, "the file has no faces");
    }
    mdc__soup_shrink(al, s);
    st = mdc__mesh_build(al, params, s->pos, s->nv, s->tri, s->nf, s->format, out, diag);
    /* the build cleared diag on success: the reader's warning goes in now */
    if (st == MDC_OK && s->warn[0])
        mdc__fail(diag, MDC_OK, s->warn_line, MDC_DIAG_NONE, MDC_DIAG_NONE, "%s", s->warn);
    return st;
}

mdc_status mdc_mesh_read_file(const char *path, mdc_format format, const mdc_mesh_params *params,
                              mdc_mesh **out, mdc_diag *diag)
{
    mdc_mesh_params p;
    mdc__alloc al;
    mdc__soup s;
    mdc_status st;
    if (!path || !out) return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "path or out is NULL");
    st = mdc__mesh_params_resolve(&p, params, diag);
    if (st != MDC_OK) return st;
    if (!mdc__alloc_init(&al, p.allocator))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "allocator lacks a function");
    memset(&s, 0, sizeof s);
    st = mdc__read_file_soup(&al, &p, path, format, &s, diag);
    if (st != MDC_OK) return st;
    return build(&al, &p, &s, out, diag);
}

mdc_status mdc_mesh_read_memory(const void *data, size_t size, mdc_format format,
                                const mdc_mesh_params *params, mdc_mesh **out, mdc_diag *diag)
{
    mdc_mesh_params p;
    mdc__alloc al;
    mdc__soup s;
    mdc__in in;
    mdc_status st;
    if ((!data && size) || !out)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "data or out is NULL");
    st = mdc__mesh_params_resolve(&p, params, diag);
    if (st != MDC_OK) return st;
    if (!mdc__alloc_init(&al, p.allocator))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "allocator lacks a function");
    memset(&s, 0, sizeof s);
    mdc__in_memory(&in, &al, data, size);
    st = mdc__read_soup(&al, &p, &in, format, &s, diag);
    if (st != MDC_OK) return st;
    return build(&al, &p, &s, out, diag);
}

/* The memory forms of the readers, for fuzz targets and tests. */
mdc_status mdc__read_obj(const mdc__alloc *al, const mdc_mesh_params *params,
                         const unsigned char *data, size_t size, mdc__soup *out, mdc_diag *diag)
{
    mdc__in in;
    mdc__in_memory(&in, al, data, size);
    return mdc__read_obj_in(al, params, &in, out, diag);
}

mdc_status mdc__read_off(const mdc__alloc *al, const mdc_mesh_params *params,
                         const unsigned char *data, size_t size, mdc__soup *out, mdc_diag *diag)
{
    mdc__in in;
    mdc__in_memory(&in, al, data, size);
    return mdc__read_off_in(al, params, &in, out, diag);
}

mdc_status mdc__read_ply(const mdc__alloc *al, const mdc_mesh_params *params,
                         const unsigned char *data, size_t size, mdc__soup *out, mdc_diag *diag)
{
    mdc__in in;
    mdc__in_memory(&in, al, data, size);
    return mdc__read_ply_in(al, params, &in, out, diag);
}

mdc_status mdc__read_stl(const mdc__alloc *al, const mdc_mesh_params *params,
                         const unsigned char *data, size_t size, mdc__soup *out, mdc_diag *diag)
{
    mdc__in in;
    mdc__in_memory(&in, al, data, size);
    return mdc__read_stl_in(al, params, &in, MDC_FORMAT_STL, out, diag);
}

/* ---- writing ----------------------------------------------------------------- */

int mdc__out_init(mdc__out *o, const mdc__alloc *al, mdc_write_fn fn, void *user)
{
    memset(o, 0, sizeof *o);
    o->al = al;
    o->fn = fn;
    o->user = user;
    o->buf = (unsigned char *)mdc__malloc(al, MDC__OUT_CAP);
    if (!o->buf) return 0;
    o->cap = MDC__OUT_CAP;
    return 1;
}

static void out_flush(mdc__out *o)
{
    if (o->n && !o->failed && o->fn(o->user, o->buf, o->n) != 0) o->failed = 1;
    o->n = 0;
}

void mdc__out_put(mdc__out *o, const void *data, size_t n)
{
    const unsigned char *s = (const unsigned char *)data;
    while (n) {
        size_t k;
        if (o->n == o->cap) out_flush(o);
        k = o->cap - o->n;
        if (k > n) k = n;
        memcpy(o->buf + o->n, s, k);
        o->n += k;
        s += k;
        n -= k;
    }
}

void mdc__out_double(mdc__out *o, double v, int precision)
{
    char tmp[32];
    mdc__out_put(o, tmp, mdc__format_double(tmp, v, precision));
}

void mdc__out_uint(mdc__out *o, uint64_t v)
{
    char tmp[20];
    mdc__out_put(o, tmp, mdc__format_uint(tmp, v));
}

void mdc__out_abandon(mdc__out *o)
{
    mdc__free(o->al, o->buf);
    o->buf = NULL;
}

mdc_status mdc__out_finish(mdc__out *o, mdc_diag *diag)
{
    out_flush(o);
    mdc__out_abandon(o);
    if (o->failed) return mdc__fail_simple(diag, MDC_ERROR_IO, "the output refused a write");
    return MDC_OK;
}

void mdc_write_params_init(mdc_write_params *p, size_t struct_size)
{
    mdc_write_params d;
    if (!p) return;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.groups = 1;
    d.precision = 9;
    d.up_axis = 1;
    if (struct_size > sizeof d) struct_size = sizeof d;
    if (struct_size < sizeof(size_t)) return;
    memcpy(p, &d, struct_size);
    p->struct_size = struct_size;
}

mdc_status mdc_mesh_write(const mdc_mesh *mesh, mdc_format format, const uint32_t *labels,
                          const mdc_write_params *params, mdc_write_fn write, void *user,
                          mdc_diag *diag)
{
    mdc_write_params wp;
    mdc__wopts w;
    mdc__out o;
    mdc_status st;
    if (!mesh || !write)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "mesh or write is NULL");
    mdc_write_params_init(&wp, sizeof wp);
    st = mdc__params_copy(&wp, sizeof wp, params, diag, "mdc_write_params");
    if (st != MDC_OK) return st;
    w.groups = labels && wp.groups;
    w.precision = wp.precision <= 0 ? 9 : wp.precision > 17 ? 17 : wp.precision;
    w.up_axis = wp.up_axis;
    switch (format) {
    case MDC_FORMAT_OBJ:
    case MDC_FORMAT_OFF:
    case MDC_FORMAT_PLY:
    case MDC_FORMAT_PLY_ASCII:
    case MDC_FORMAT_PLY_BINARY_LE:
    case MDC_FORMAT_PLY_BINARY_BE:
    case MDC_FORMAT_STL:
    case MDC_FORMAT_STL_ASCII:
    case MDC_FORMAT_STL_BINARY:
    case MDC_FORMAT_GLB:
    case MDC_FORMAT_GLTF: break;
    case MDC_FORMAT_AUTO:
    default:
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "cannot write format %d (give a concrete format)", (int)format);
    }
    if (!mdc__out_init(&o, &mesh->alloc, write, user))
        return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory for the output buffer");
    switch (format) {
    case MDC_FORMAT_OBJ: st = mdc__write_obj(mesh, labels, &w, &o, diag); break;
    case MDC_FORMAT_OFF: st = mdc__write_off(mesh, labels, &w, &o, diag); break;
    case MDC_FORMAT_STL:
    case MDC_FORMAT_STL_ASCII:
    case MDC_FORMAT_STL_BINARY: st = mdc__write_stl(mesh, format, &w, &o, diag); break;
    case MDC_FORMAT_GLB:
    case MDC_FORMAT_GLTF: st = mdc__write_gltf(mesh, format, labels, &w, &o, diag); break;
    default: st = mdc__write_ply(mesh, format, labels, &w, &o, diag); break;
    }
    if (st != MDC_OK) {
        mdc__out_abandon(&o);
        return st;
    }
    st = mdc__out_finish(&o, diag);
    if (st == MDC_OK) mdc__diag_ok(diag);
    return st;
}

static int file_sink(void *user, const void *data, size_t size)
{
    return fwrite(data, 1, size, (FILE *)user) == size ? 0 : 1;
}

mdc_status mdc_mesh_write_file(const mdc_mesh *mesh, const char *path, mdc_format format,
                               const uint32_t *labels, const mdc_write_params *params,
                               mdc_diag *diag)
{
    FILE *f;
    mdc_status st;
    if (!mesh || !path)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "mesh or path is NULL");
    if (format == MDC_FORMAT_AUTO) format = mdc_format_from_path(path);
    if (format == MDC_FORMAT_AUTO)
        return mdc__fail_simple(diag, MDC_ERROR_UNKNOWN_FORMAT,
                                "cannot tell the format from the extension (.obj .off .ply .stl .glb .gltf)");
    errno = 0;
    f = fopen(path, "wb");
    if (!f)
        return mdc__fail_simple(diag, MDC_ERROR_IO, "cannot create the file: %s", mdc__errno_text(errno));
    st = mdc_mesh_write(mesh, format, labels, params, file_sink, f, diag);
    if (fclose(f) != 0 && st == MDC_OK)
        st = mdc__fail_simple(diag, MDC_ERROR_IO, "error closing the file");
    /* leave no half-written file behind */
    if (st != MDC_OK) remove(path);
    return st;
}

/* ---- palette ----------------------------------------------------------------- */

static double srgb_encode(double c)
{
    if (c <= 0.0031308) return 12.92 * c;
    return 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

/* OKLab to linear sRGB; returns 1 when the colour is inside the gamut. */
static int oklab_to_linear(double L, double a, double b, double rgb[3])
{
    double l = L + 0.3963377774 * a + 0.2158037573 * b;
    double m = L - 0.1055613458 * a - 0.0638541728 * b;
    double s = L - 0.0894841775 * a - 1.2914855480 * b;
    l = l * l * l;
    m = m * m * m;
    s = s * s * s;
    rgb[0] = 4.0767416621 * l - 3.3077115913 * m + 0.2309699292 * s;
    rgb[1] = -1.2684380046 * l + 2.6097574011 * m - 0.3413193965 * s;
    rgb[2] = -0.0041960863 * l - 0.7034186147 * m + 1.7076147010 * s;
    for (int k = 0; k < 3; ++k)
        if (rgb[k] < -1e-9 || rgb[k] > 1.0 + 1e-9) return 0;
    return 1;
}

void mdc__label_color(uint32_t label, unsigned char rgb[3])
{
    /* Golden-angle hue steps put consecutive labels about 138 degrees
     * apart and keep the first dozen hues spread out; three lightness
     * levels separate the hues that do come close. Chroma is lowered only
     * as far as the sRGB gamut needs, so every colour is as vivid as its
     * hue allows at its lightness. This is the scheme the renderer was
     * first written with; it moved here so that files and pictures agree. */
    static const double lightness[3] = {0.74, 0.60, 0.82};
    double hue, L, c_lo = 0.0, c_hi = 0.16, lin[3];
    if (label == MDC_MESH_NONE) {
        rgb[0] = rgb[1] = rgb[2] = 160;
        return;
    }
    hue = fmod(0.5 + (double)label * 2.39996322972865332, 6.283185307179586);
    L = lightness[label % 3];
    if (!oklab_to_linear(L, c_hi * cos(hue), c_hi * sin(hue), lin)) {
        for (int it = 0; it < 24; ++it) {
            double c = 0.5 * (c_lo + c_hi);
            if (oklab_to_linear(L, c * cos(hue), c * sin(hue), lin))
                c_lo = c;
            else
                c_hi = c;
        }
        (void)oklab_to_linear(L, c_lo * cos(hue), c_lo * sin(hue), lin);
    }
    for (int k = 0; k < 3; ++k) {
        double v = srgb_encode(lin[k] < 0.0 ? 0.0 : lin[k] > 1.0 ? 1.0 : lin[k]);
        rgb[k] = (unsigned char)(v * 255.0 + 0.5);
    }
}
