/* OFF (Object File Format): the reader (the OFF, COFF, NOFF, CNOFF, STOFF
 * family, counts on the keyword line or after it, comments, polygons with
 * optional colours) and the writer (per-face colours by label).
 *
 * Based on: "OFF files", Geomview manual, section 4.2.7 (OOGL file
 * formats). Records are read a line each, which is what every writer does
 * and what keeps the variable number of colour values unambiguous. A file
 * whose counts line goes on with more values is read as the stream of
 * tokens the format also allows (all of it on one line, say): a vertex is
 * then exactly the values its keyword names, a face its count and
 * indices. */
#include "io.h"

#include <stdarg.h>
#include <string.h>

typedef struct off {
    mdc__liner lr;
    mdc_diag *diag;
} off;

static mdc_status off_fail(off *o, mdc_status code, uint64_t face, const char *fmt, ...)
    MDC__PRINTF(4, 5);

static mdc_status off_fail(off *o, mdc_status code, uint64_t face, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    mdc__vfail(o->diag, code, o->lr.line, MDC_DIAG_NONE, face, fmt, ap);
    va_end(ap);
    return code;
}

/* The next line with something on it, comments removed. Returns 1, 0 at
 * the end, or -1 with the diagnostic filled. */
static int off_line(off *o, const char **ls, const char **le, mdc_status *st)
{
    for (;;) {
        const char *c;
        int r = mdc__liner_next(&o->lr, ls, le, st);
        if (r < 0) {
            mdc__in_fail(o->lr.in, *st, o->lr.line + 1, o->lr.max_line, o->diag);
            return -1;
        }
        if (r == 0) return 0;
        c = (const char *)memchr(*ls, '#', (size_t)(*le - *ls));
        if (c) *le = c;
        *ls = mdc__skip_blanks(*ls, *le);
        if (*ls < *le) return 1;
    }
}

/* Checks that [p, e) holds only numbers (colours, normals, texture
 * coordinates that the reader does not keep). */
static mdc_status off_rest(off *o, const char *p, const char *e, const char *what)
{
    char q[104];
    for (;;) {
        const char *t;
        double x;
        mdc__num r;
        p = mdc__skip_blanks(p, e);
        if (p == e) return MDC_OK;
        t = p;
        r = mdc__parse_double(&p, e, &x);
        if (r == MDC__NUM_OK && p < e && !mdc__is_blank((unsigned char)*p)) r = MDC__NUM_SYNTAX;
        if (r != MDC__NUM_OK)
            return off_fail(o, mdc__num_status(r), MDC_DIAG_NONE, "%s %s is not %s number", what,
                            mdc__quote(q, t, mdc__token_end(t, e)),
                            r == MDC__NUM_SYNTAX ? "a" : "a finite");
    }
}

/* An unsigned integer token that must end at a blank or the line end. */
static int off_uint(const char **p, const char *e, uint64_t *v)
{
    const char *s = mdc__skip_blanks(*p, e);
    if (s < e && *s == '-') return 0;
    if (mdc__parse_uint64(&s, e, v) != MDC__NUM_OK) return 0;
    if (s < e && !mdc__is_blank((unsigned char)*s)) return 0;
    *p = s;
    return 1;
}

/* Next token of the stream, crossing lines: 1, 0 at the end, or -1 with
 * the diagnostic filled. */
static int off_token(off *o, const char **tb, const char **te, mdc_status *st)
{
    int r = mdc__liner_token(&o->lr, '#', tb, te, st);
    if (r < 0) mdc__in_fail(o->lr.in, *st, o->lr.line + 1, o->lr.max_line, o->diag);
    return r;
}

/* The records as one stream of tokens, from where the counts ended: each
 * vertex takes 3 + `extra` numbers, each face its count and indices. */
/* A face's vertex count against the limits, before its triangles are made. */
static mdc_status face_count_ok(off *o, const mdc_mesh_params *pr, const mdc__soup *s, uint64_t n)
{
    if (n < 3)
        return off_fail(o, MDC_ERROR_PARSE, s->nf, "a face needs at least 3 vertices; this one has %llu",
                        (unsigned long long)n);
    if (n > pr->max_polygon_vertices)
        return off_fail(o, MDC_ERROR_LIMIT_EXCEEDED, s->nf,
                        "a face has %llu vertices, more than max_polygon_vertices (%u)",
                        (unsigned long long)n, (unsigned)pr->max_polygon_vertices);
    if ((uint64_t)s->nf + (n - 2) > pr->max_faces)
        return off_fail(o, MDC_ERROR_LIMIT_EXCEEDED, MDC_DIAG_NONE, "more triangles than max_faces (%llu)",
                        (unsigned long long)pr->max_faces);
    return MDC_OK;
}

/* Corner k (index v) of a face, fan-triangulated from its first corner:
 * from the third corner on, each adds a triangle (room is made already). */
static void fan_corner(mdc__soup *s, uint64_t k, uint32_t v, uint32_t *a, uint32_t *b)
{
    if (k == 0) {
        *a = v;
    } else if (k == 1) {
        *b = v;
    } else {
        uint32_t *tr = s->tri + 3 * s->nf++;
        tr[0] = *a;
        tr[1] = *b;
        tr[2] = v;
        *b = v;
    }
}

static mdc_status off_stream(const mdc__alloc *al, const mdc_mesh_params *pr, off *o,
                             mdc__soup *s, uint64_t nv, uint64_t nf, int extra)
{
    const char *tb, *te, *p;
    mdc_status st = MDC_OK;
    char q[104];
    int r;
    for (uint64_t i = 0; i < nv; ++i) {
        double *dst = s->pos + 3 * i;
        for (int k = 0; k < 3 + extra; ++k) {
            double x;
            mdc__num n;
            r = off_token(o, &tb, &te, &st);
            if (r < 0) return st;
            if (r == 0)
                return off_fail(o, MDC_ERROR_TRUNCATED, MDC_DIAG_NONE,
                                "the file ends after %llu of %llu vertices", (unsigned long long)i,
                                (unsigned long long)nv);
            p = tb;
            n = mdc__parse_double(&p, te, &x);
            if (n == MDC__NUM_OK && p != te) n = MDC__NUM_SYNTAX;
            if (n != MDC__NUM_OK)
                return off_fail(o, mdc__num_status(n), MDC_DIAG_NONE, "%s %s of vertex %llu is not %s number",
                                k < 3 ? "coordinate" : "vertex value", mdc__quote(q, tb, te),
                                (unsigned long long)i, n == MDC__NUM_SYNTAX ? "a" : "a finite");
            if (k < 3) dst[k] = x;
        }
        s->nv++;
    }
    for (uint64_t i = 0; i < nf; ++i) {
        uint64_t n;
        uint32_t a = 0, b = 0;
        r = off_token(o, &tb, &te, &st);
        if (r < 0) return st;
        if (r == 0)
            return off_fail(o, MDC_ERROR_TRUNCATED, MDC_DIAG_NONE, "the file ends after %llu of %llu faces",
                            (unsigned long long)i, (unsigned long long)nf);
        p = tb;
        if (*p == '-' || mdc__parse_uint64(&p, te, &n) != MDC__NUM_OK || p != te)
            return off_fail(o, MDC_ERROR_PARSE, s->nf, "expected a face's vertex count, found %s",
                            mdc__quote(q, tb, te));
        st = face_count_ok(o, pr, s, n);
        if (st != MDC_OK) return st;
        {
            /* room for the triangles the bytes left can hold, not for
             * what the count claims */
            const uint64_t at = mdc__in_offset(o->lr.in, te);
            const uint64_t left = at < o->lr.in->total ? o->lr.in->total - at : 0;
            const uint64_t fit = (left + 1) / 2, m = n < fit ? n : fit;
            const size_t more = m > 2 ? (size_t)(m - 2) : 0;
            if (!mdc__soup_grow_f(al, s, s->nf + more, s->nf + more + (size_t)(nf - i - 1)))
                return off_fail(o, MDC_ERROR_OUT_OF_MEMORY, MDC_DIAG_NONE, "out of memory for faces");
        }
        for (uint64_t k = 0; k < n; ++k) {
            int64_t v = -1;
            mdc__num nr;
            r = off_token(o, &tb, &te, &st);
            if (r < 0) return st;
            if (r == 0)
                return off_fail(o, MDC_ERROR_TRUNCATED, s->nf, "the file ends inside face %llu of %llu",
                                (unsigned long long)i, (unsigned long long)nf);
            p = tb;
            nr = mdc__parse_int64(&p, te, &v);
            if (nr == MDC__NUM_SYNTAX || p != te)
                return off_fail(o, MDC_ERROR_PARSE, s->nf, "vertex index %s is not an integer",
                                mdc__quote(q, tb, te));
            if (nr != MDC__NUM_OK || v < 0 || (uint64_t)v >= nv)
                return off_fail(o, MDC_ERROR_INDEX_OUT_OF_RANGE, s->nf,
                                "vertex index %s is out of range: the file has %llu vertices",
                                mdc__quote(q, tb, te), (unsigned long long)nv);
            fan_corner(s, k, (uint32_t)v, &a, &b);
        }
    }
    r = off_token(o, &tb, &te, &st);
    if (r < 0) return st;
    if (r > 0)
        return off_fail(o, MDC_ERROR_PARSE, MDC_DIAG_NONE,
                        "unexpected %s after the %llu faces the counts declare (a file of one "
                        "stream of values has no face colours)",
                        mdc__quote(q, tb, te), (unsigned long long)nf);
    return MDC_OK;
}

static mdc_status off_read(const mdc__alloc *al, const mdc_mesh_params *pr, off *o,
                           mdc__soup *s)
{
    const char *ls, *le, *p, *t;
    mdc_status st = MDC_OK;
    uint64_t nv, nf, ne, need, left;
    char q[104];
    int r, extra = 0, stream = 0;

    /* keyword, then the counts on its line or on the next one */
    r = off_line(o, &ls, &le, &st);
    if (r < 0) return st;
    if (r == 0)
        return mdc__fail(o->diag, MDC_ERROR_PARSE, MDC_DIAG_NONE, 0, MDC_DIAG_NONE,
                         "the file is empty or holds only comments");
    p = ls;
    t = mdc__token_end(p, le);
    if (mdc__is_off_keyword(p, t)) {
        for (const char *k = p; k < t - 3; ++k)
            if (*k == '4' || *k == 'n')
                return off_fail(o, MDC_ERROR_UNSUPPORTED, MDC_DIAG_NONE,
                                "%s: only 3-dimensional OFF is supported", mdc__quote(q, p, t));
        /* what each vertex holds beyond x y z, for a stream of values:
         * texture coordinates (ST), a colour RGBA (C), a normal (N) */
        for (const char *k = p; k < t - 3; ++k) extra += *k == 'S' ? 2 : *k == 'C' ? 4 : *k == 'N' ? 3 : 0;
        p = mdc__skip_blanks(t, le);
        t = mdc__token_end(p, le);
        if (mdc__token_is(p, t, "binary"))
            return off_fail(o, MDC_ERROR_UNSUPPORTED, MDC_DIAG_NONE, "binary OFF is not supported");
        if (p == le) {
            r = off_line(o, &ls, &le, &st);
            if (r < 0) return st;
            if (r == 0)
                return off_fail(o, MDC_ERROR_TRUNCATED, MDC_DIAG_NONE,
                                "the file ends before the vertex and face counts");
            p = ls;
        }
    } else if (!((unsigned)(*p - '0') < 10)) {
        /* the keyword is optional, so a first line of counts is accepted */
        return off_fail(o, MDC_ERROR_PARSE, MDC_DIAG_NONE,
                        "the file starts with %s, not with OFF or the counts", mdc__quote(q, p, t));
    }
    ne = 0;
    if (!off_uint(&p, le, &nv) || !off_uint(&p, le, &nf) ||
        (mdc__skip_blanks(p, le) < le && !off_uint(&p, le, &ne)))
        return off_fail(o, MDC_ERROR_PARSE, MDC_DIAG_NONE,
                        "expected the counts \"vertices faces edges\", found %s",
                        mdc__quote(q, ls, le));
    /* the records follow on the counts line: a stream of values */
    stream = mdc__skip_blanks(p, le) < le;
    if (nv > pr->max_vertices)
        return off_fail(o, MDC_ERROR_LIMIT_EXCEEDED, MDC_DIAG_NONE,
                        "%llu vertices exceed max_vertices (%llu)", (unsigned long long)nv,
                        (unsigned long long)pr->max_vertices);
    if (nf > pr->max_faces)
        return off_fail(o, MDC_ERROR_LIMIT_EXCEEDED, MDC_DIAG_NONE,
                        "%llu faces exceed max_faces (%llu)", (unsigned long long)nf,
                        (unsigned long long)pr->max_faces);
    /* the smallest vertex line is "0 0 0\n", the smallest face "3 0 0 0\n";
     * the last line may lack its newline */
    need = nv * 6 + nf * 8;
    if (need > 0) --need;
    left = mdc__liner_remaining(&o->lr);
    if (stream) {
        /* a separator before the first record */
        const uint64_t at = mdc__in_offset(o->lr.in, p);
        left = at < o->lr.in->total ? o->lr.in->total - at - 1 : 0;
    }
    if (need > left)
        return off_fail(o, MDC_ERROR_TRUNCATED, MDC_DIAG_NONE,
                        "the counts declare %llu vertices and %llu faces (at least %llu bytes) "
                        "but %llu bytes follow",
                        (unsigned long long)nv, (unsigned long long)nf, (unsigned long long)need,
                        (unsigned long long)left);
    if (!mdc__soup_grow_v(al, s, (size_t)nv, (size_t)nv) ||
        (nf && !mdc__soup_grow_f(al, s, (size_t)nf, (size_t)nf)))
        return off_fail(o, MDC_ERROR_OUT_OF_MEMORY, MDC_DIAG_NONE, "out of memory for the mesh");
    if (stream) {
        o->lr.tp = p;
        o->lr.te = le;
        return off_stream(al, pr, o, s, nv, nf, extra);
    }

    for (uint64_t i = 0; i < nv; ++i) {
        double *dst = s->pos + 3 * i;
        r = off_line(o, &ls, &le, &st);
        if (r < 0) return st;
        if (r == 0)
            return off_fail(o, MDC_ERROR_TRUNCATED, MDC_DIAG_NONE,
                            "the file ends after %llu of %llu vertices", (unsigned long long)i,
                            (unsigned long long)nv);
        p = ls;
        for (int k = 0; k < 3; ++k) {
            mdc__num n;
            p = mdc__skip_blanks(p, le);
            if (p == le)
                return off_fail(o, MDC_ERROR_PARSE, MDC_DIAG_NONE,
                                "vertex %llu has %d coordinate%s; 3 needed", (unsigned long long)i, k,
                                k == 1 ? "" : "s");
            t = p;
            n = mdc__parse_double(&p, le, &dst[k]);
            if (n == MDC__NUM_OK && p < le && !mdc__is_blank((unsigned char)*p)) n = MDC__NUM_SYNTAX;
            if (n != MDC__NUM_OK)
                return off_fail(o, mdc__num_status(n), MDC_DIAG_NONE, "coordinate %s is not %s number",
                                mdc__quote(q, t, mdc__token_end(t, le)),
                                n == MDC__NUM_SYNTAX ? "a" : "a finite");
        }
        st = off_rest(o, p, le, "vertex value");
        if (st != MDC_OK) return st;
        s->nv++;
    }

    for (uint64_t i = 0; i < nf; ++i) {
        uint64_t n;
        uint32_t a = 0, b = 0;
        r = off_line(o, &ls, &le, &st);
        if (r < 0) return st;
        if (r == 0)
            return off_fail(o, MDC_ERROR_TRUNCATED, MDC_DIAG_NONE,
                            "the file ends after %llu of %llu faces", (unsigned long long)i,
                            (unsigned long long)nf);
        p = ls;
        if (!off_uint(&p, le, &n))
            return off_fail(o, MDC_ERROR_PARSE, s->nf, "expected a face's vertex count, found %s",
                            mdc__quote(q, ls, mdc__token_end(ls, le)));
        st = face_count_ok(o, pr, s, n);
        if (st != MDC_OK) return st;
        {
            /* room for the triangles the line can hold (an index and a
             * blank each), not for what the count claims: a count of 65536
             * on a short line must not allocate for 65534 triangles */
            const uint64_t fit = ((uint64_t)(le - p) + 1) / 2, m = n < fit ? n : fit;
            const size_t more = m > 2 ? (size_t)(m - 2) : 0;
            if (!mdc__soup_grow_f(al, s, s->nf + more, s->nf + more + (size_t)(nf - i - 1)))
                return off_fail(o, MDC_ERROR_OUT_OF_MEMORY, MDC_DIAG_NONE, "out of memory for faces");
        }
        for (uint64_t k = 0; k < n; ++k) {
            int64_t v = -1;
            mdc__num nr;
            p = mdc__skip_blanks(p, le);
            t = p;
            if (p == le)
                return off_fail(o, MDC_ERROR_PARSE, s->nf,
                                "the face declares %llu vertices but lists %llu",
                                (unsigned long long)n, (unsigned long long)k);
            nr = mdc__parse_int64(&p, le, &v);
            if (nr == MDC__NUM_SYNTAX || (p < le && !mdc__is_blank((unsigned char)*p)))
                return off_fail(o, MDC_ERROR_PARSE, s->nf, "vertex index %s is not an integer",
                                mdc__quote(q, t, mdc__token_end(t, le)));
            if (nr != MDC__NUM_OK || v < 0 || (uint64_t)v >= nv)
                return off_fail(o, MDC_ERROR_INDEX_OUT_OF_RANGE, s->nf,
                                "vertex index %s is out of range: the file has %llu vertices",
                                mdc__quote(q, t, mdc__token_end(t, le)), (unsigned long long)nv);
            fan_corner(s, k, (uint32_t)v, &a, &b);
        }
        st = off_rest(o, p, le, "face colour value");
        if (st != MDC_OK) return st;
    }

    /* more records than the counts declare would be dropped silently */
    r = off_line(o, &ls, &le, &st);
    if (r < 0) return st;
    if (r > 0)
        return off_fail(o, MDC_ERROR_PARSE, MDC_DIAG_NONE,
                        "unexpected %s after the %llu faces the counts declare",
                        mdc__quote(q, ls, le), (unsigned long long)nf);
    (void)ne;
    return MDC_OK;
}

mdc_status mdc__read_off_in(const mdc__alloc *al, const mdc_mesh_params *params, mdc__in *in,
                            mdc__soup *out, mdc_diag *diag)
{
    off o;
    mdc_status st;
    memset(&o, 0, sizeof o);
    mdc__liner_init(&o.lr, in, params->max_line_length);
    o.lr.comment = '#';
    o.diag = diag;
    out->format = MDC_FORMAT_OFF;
    st = mdc__in_text_begin(in);
    if (st != MDC_OK)
        mdc__in_fail(in, st, 1, params->max_line_length, diag);
    else
        st = off_read(al, params, &o, out);
    mdc__in_text_end(in);
    if (st != MDC_OK) mdc__soup_free(al, out);
    return st;
}

/* ---- writer ------------------------------------------------------------------ */

mdc_status mdc__write_off(const mdc_mesh *m, const uint32_t *labels, const mdc__wopts *w,
                          mdc__out *o, mdc_diag *diag)
{
    (void)diag;
    mdc__out_str(o, "OFF\n# libmeshdecomp " MDC_VERSION_STRING "\n");
    mdc__out_uint(o, m->nv);
    mdc__out_str(o, " ");
    mdc__out_uint(o, m->nf);
    mdc__out_str(o, " 0\n");
    for (size_t v = 0; v < m->nv; ++v) {
        char line[3 * 32 + 4];
        size_t n = 0;
        for (int k = 0; k < 3; ++k) {
            if (k) line[n++] = ' ';
            n += mdc__format_double(line + n, m->pos[3 * v + k], w->precision);
        }
        line[n++] = '\n';
        mdc__out_put(o, line, n);
    }
    for (size_t f = 0; f < m->nf; ++f) {
        char line[6 * 12 + 8];
        size_t n = 0;
        line[n++] = '3';
        for (int k = 0; k < 3; ++k) {
            line[n++] = ' ';
            n += mdc__format_uint(line + n, m->tri[3 * f + k]);
        }
        if (w->groups) {
            unsigned char rgb[3];
            mdc__label_color(labels[f], rgb);
            for (int k = 0; k < 3; ++k) {
                line[n++] = ' ';
                n += mdc__format_uint(line + n, rgb[k]);
            }
        }
        line[n++] = '\n';
        mdc__out_put(o, line, n);
    }
    return MDC_OK;
}
