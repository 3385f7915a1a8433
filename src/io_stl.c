/* STL (stereolithography): the reader of ASCII and binary files, which
 * tells them apart by the size a binary header implies before it trusts
 * the word "solid", and the writer of both. STL shares no vertices: each
 * facet gives three, and the mesh cleanup welds them.
 *
 * Based on: 3D Systems, "StereoLithography Interface Specification", 1989
 * (section 6.5: the ASCII and binary layouts). */
#include "io.h"

#include <math.h>
#include <stdarg.h>
#include <string.h>

/* ---- binary ------------------------------------------------------------------ */

static uint32_t le32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static float lef32(const unsigned char *p)
{
    uint32_t u = le32(p);
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

static mdc_status stl_binary(const mdc__alloc *al, const mdc_mesh_params *pr, mdc__in *in,
                             mdc__soup *s, mdc_diag *diag)
{
    uint64_t count, need;
    mdc_status st;
    s->format = MDC_FORMAT_STL_BINARY;
    st = mdc__in_fill(in, 84);
    if (st != MDC_OK) return mdc__in_fail(in, st, MDC_DIAG_NONE, 0, diag);
    if (in->end - in->p < 84)
        return mdc__fail(diag, MDC_ERROR_TRUNCATED, MDC_DIAG_NONE, 0, MDC_DIAG_NONE,
                         "a binary STL starts with 84 bytes of header; the file has %llu",
                         (unsigned long long)(in->end - in->p));
    count = le32(in->p + 80);
    need = 84 + 50 * count;
    if (need > in->total)
        return mdc__fail(diag, MDC_ERROR_TRUNCATED, MDC_DIAG_NONE, 80, MDC_DIAG_NONE,
                         "the header declares %llu triangles (%llu bytes) but the file has %llu bytes",
                         (unsigned long long)count, (unsigned long long)need,
                         (unsigned long long)in->total);
    if (need < in->total)
        return mdc__fail(diag, MDC_ERROR_PARSE, MDC_DIAG_NONE, need, MDC_DIAG_NONE,
                         "%llu bytes follow the %llu triangles the header declares",
                         (unsigned long long)(in->total - need), (unsigned long long)count);
    if (count > pr->max_faces)
        return mdc__fail(diag, MDC_ERROR_LIMIT_EXCEEDED, MDC_DIAG_NONE, 80, MDC_DIAG_NONE,
                         "%llu triangles exceed max_faces (%llu)", (unsigned long long)count,
                         (unsigned long long)pr->max_faces);
    if (3 * count > pr->max_vertices)
        return mdc__fail(diag, MDC_ERROR_LIMIT_EXCEEDED, MDC_DIAG_NONE, 80, MDC_DIAG_NONE,
                         "%llu triangles need %llu vertices, more than max_vertices (%llu)",
                         (unsigned long long)count, (unsigned long long)(3 * count),
                         (unsigned long long)pr->max_vertices);
    in->p += 84;
    if (count == 0) return MDC_OK;
    if (!mdc__soup_grow_v(al, s, (size_t)(3 * count), (size_t)(3 * count)) ||
        !mdc__soup_grow_f(al, s, (size_t)count, (size_t)count))
        return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory for the mesh");
    for (uint64_t f = 0; f < count; ++f) {
        double *dst = s->pos + 9 * f;
        uint32_t *t = s->tri + 3 * f;
        if (in->end - in->p < 50) {
            st = mdc__in_fill(in, 50);
            if (st != MDC_OK) return mdc__in_fail(in, st, MDC_DIAG_NONE, 0, diag);
            if (in->end - in->p < 50)
                return mdc__fail(diag, MDC_ERROR_TRUNCATED, MDC_DIAG_NONE, mdc__in_offset(in, in->p),
                                 MDC_DIAG_NONE, "the file ends inside triangle %llu",
                                 (unsigned long long)f);
        }
        /* the normal (first 12 bytes) is recomputed from the vertices
         * wherever it matters, so it is not read */
        for (int k = 0; k < 9; ++k) {
            double x = lef32(in->p + 12 + 4 * k);
            if (!isfinite(x))
                return mdc__fail(diag, MDC_ERROR_NON_FINITE, MDC_DIAG_NONE,
                                 mdc__in_offset(in, in->p + 12 + 4 * k), f,
                                 "triangle %llu has a NaN or infinite coordinate", (unsigned long long)f);
            dst[k] = x;
        }
        t[0] = (uint32_t)(3 * f);
        t[1] = (uint32_t)(3 * f + 1);
        t[2] = (uint32_t)(3 * f + 2);
        in->p += 50;
    }
    s->nv = (size_t)(3 * count);
    s->nf = (size_t)count;
    return MDC_OK;
}

/* ---- ascii ------------------------------------------------------------------- */

typedef struct stl {
    const mdc__alloc *al;
    const mdc_mesh_params *pr;
    mdc__liner lr;
    mdc__soup *s;
    mdc_diag *diag;
    const char *tb, *te; /* the token last read */
} stl;

static mdc_status stl_fail(stl *S, mdc_status code, const char *fmt, ...) MDC__PRINTF(3, 4);

static mdc_status stl_fail(stl *S, mdc_status code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    mdc__vfail(S->diag, code, S->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE, fmt, ap);
    va_end(ap);
    return code;
}

/* Next token; at the end of the input it is empty. */
static mdc_status stl_next(stl *S)
{
    mdc_status st = MDC_OK;
    int r = mdc__liner_token(&S->lr, 0, &S->tb, &S->te, &st);
    if (r < 0) return mdc__in_fail(S->lr.in, st, S->lr.line + 1, S->lr.max_line, S->diag);
    if (r == 0) S->tb = S->te = NULL;
    return MDC_OK;
}

static mdc_status stl_expect(stl *S, const char *word)
{
    char q[104];
    mdc_status st = stl_next(S);
    if (st != MDC_OK) return st;
    if (!S->tb)
        return stl_fail(S, MDC_ERROR_TRUNCATED, "the file ends where '%s' should follow", word);
    if (!mdc__token_is(S->tb, S->te, word))
        return stl_fail(S, MDC_ERROR_PARSE, "expected '%s', found %s", word, mdc__quote(q, S->tb, S->te));
    return MDC_OK;
}

/* Three numbers; coordinates must be finite, normals need not be. */
static mdc_status stl_triple(stl *S, double *out, int coordinate)
{
    char q[104];
    for (int k = 0; k < 3; ++k) {
        const char *p;
        mdc__num r;
        double x = 0.0;
        mdc_status st = stl_next(S);
        if (st != MDC_OK) return st;
        if (!S->tb) return stl_fail(S, MDC_ERROR_TRUNCATED, "the file ends inside a facet");
        p = S->tb;
        r = mdc__parse_double(&p, S->te, &x);
        if (r == MDC__NUM_OK && p != S->te) r = MDC__NUM_SYNTAX;
        if (r != MDC__NUM_OK && (coordinate || r == MDC__NUM_SYNTAX))
            return stl_fail(S, mdc__num_status(r), "%s is not %s number", mdc__quote(q, S->tb, S->te),
                            r == MDC__NUM_SYNTAX ? "a" : "a finite");
        if (out) out[k] = x;
    }
    return MDC_OK;
}

/* The rest of the line after "solid" or "endsolid" is a name. */
static void skip_line(stl *S) { S->lr.tp = S->lr.te; }

static size_t vert_hint(const stl *S)
{
    uint64_t left = mdc__liner_remaining(&S->lr), done = S->lr.in->total - left;
    double est;
    if (S->s->nv < 4096 || done == 0) return 0;
    est = (double)S->s->nv * (double)S->lr.in->total / (double)done * 1.05 + 4096.0;
    return est < (double)(SIZE_MAX / 32) ? (size_t)est : 0;
}

static mdc_status stl_facet(stl *S)
{
    mdc__soup *s = S->s;
    char q[104];
    size_t base = s->nv, k = 0;
    mdc_status st = stl_next(S);
    if (st != MDC_OK) return st;
    /* "facet normal nx ny nz"; a few writers leave the normal out */
    if (S->tb && mdc__token_is(S->tb, S->te, "normal")) {
        st = stl_triple(S, NULL, 0);
        if (st != MDC_OK) return st;
        st = stl_expect(S, "outer");
    } else if (!S->tb || !mdc__token_is(S->tb, S->te, "outer")) {
        return S->tb ? stl_fail(S, MDC_ERROR_PARSE, "expected 'normal' or 'outer', found %s",
                                mdc__quote(q, S->tb, S->te))
                     : stl_fail(S, MDC_ERROR_TRUNCATED, "the file ends inside a facet");
    }
    if (st != MDC_OK) return st;
    st = stl_expect(S, "loop");
    if (st != MDC_OK) return st;
    for (;;) {
        st = stl_next(S);
        if (st != MDC_OK) return st;
        if (!S->tb) return stl_fail(S, MDC_ERROR_TRUNCATED, "the file ends inside a facet");
        if (mdc__token_is(S->tb, S->te, "endloop")) break;
        if (!mdc__token_is(S->tb, S->te, "vertex"))
            return stl_fail(S, MDC_ERROR_PARSE, "expected 'vertex' or 'endloop', found %s",
                            mdc__quote(q, S->tb, S->te));
        /* the format defines a facet as a triangle: a fourth vertex is
         * malformed, whatever a fan of it would give */
        if (++k > 3)
            return stl_fail(S, MDC_ERROR_PARSE,
                            "a facet loop has a fourth vertex: an STL facet is a triangle "
                            "(write polygons to OBJ, OFF or PLY)");
        if ((uint64_t)s->nv >= S->pr->max_vertices)
            return stl_fail(S, MDC_ERROR_LIMIT_EXCEEDED, "more vertices than max_vertices (%llu)",
                            (unsigned long long)S->pr->max_vertices);
        if (!mdc__soup_grow_v(S->al, s, s->nv + 1, vert_hint(S)))
            return stl_fail(S, MDC_ERROR_OUT_OF_MEMORY, "out of memory for vertices");
        st = stl_triple(S, s->pos + 3 * s->nv, 1);
        if (st != MDC_OK) return st;
        s->nv++;
    }
    if (k < 3)
        return stl_fail(S, MDC_ERROR_PARSE, "a facet needs 3 vertices; this one has %zu", k);
    if ((uint64_t)s->nf + 1 > S->pr->max_faces)
        return stl_fail(S, MDC_ERROR_LIMIT_EXCEEDED, "more triangles than max_faces (%llu)",
                        (unsigned long long)S->pr->max_faces);
    if (!mdc__soup_grow_f(S->al, s, s->nf + 1, vert_hint(S) / 3))
        return stl_fail(S, MDC_ERROR_OUT_OF_MEMORY, "out of memory for faces");
    {
        uint32_t *t = s->tri + 3 * s->nf++;
        t[0] = (uint32_t)base;
        t[1] = (uint32_t)(base + 1);
        t[2] = (uint32_t)(base + 2);
    }
    return stl_expect(S, "endfacet");
}

static mdc_status stl_ascii(const mdc__alloc *al, const mdc_mesh_params *pr, mdc__in *in,
                            mdc__soup *s, mdc_diag *diag)
{
    stl S;
    char q[104];
    mdc_status st;
    memset(&S, 0, sizeof S);
    S.al = al;
    S.pr = pr;
    S.s = s;
    S.diag = diag;
    mdc__liner_init(&S.lr, in, pr->max_line_length);
    s->format = MDC_FORMAT_STL_ASCII;
    st = stl_expect(&S, "solid");
    if (st != MDC_OK) return st;
    skip_line(&S);
    for (;;) {
        st = stl_next(&S);
        if (st != MDC_OK) return st;
        if (!S.tb) {
            /* A file cut right after a whole facet: other readers take
             * the facets, and so do we, with a warning. A cut inside a
             * facet is still an error (stl_facet). */
            if (s->nf == 0) return stl_fail(&S, MDC_ERROR_TRUNCATED, "the file ends before 'endsolid'");
            mdc__soup_warn(s, S.lr.line,
                           "the file ends without 'endsolid'; the %zu whole facets before the end were read",
                           s->nf);
            return MDC_OK;
        }
        if (mdc__token_is(S.tb, S.te, "facet")) {
            st = stl_facet(&S);
            if (st != MDC_OK) return st;
        } else if (mdc__token_is(S.tb, S.te, "endsolid")) {
            skip_line(&S);
            /* several solids may follow one another */
            st = stl_next(&S);
            if (st != MDC_OK) return st;
            if (!S.tb) return MDC_OK;
            if (!mdc__token_is(S.tb, S.te, "solid"))
                return stl_fail(&S, MDC_ERROR_PARSE, "unexpected %s after 'endsolid'",
                                mdc__quote(q, S.tb, S.te));
            skip_line(&S);
        } else {
            return stl_fail(&S, MDC_ERROR_PARSE, "expected 'facet' or 'endsolid', found %s",
                            mdc__quote(q, S.tb, S.te));
        }
    }
}

mdc_status mdc__read_stl_in(const mdc__alloc *al, const mdc_mesh_params *params, mdc__in *in,
                            mdc_format format, mdc__soup *out, mdc_diag *diag)
{
    mdc_status st;
    if (format != MDC_FORMAT_STL_ASCII && format != MDC_FORMAT_STL_BINARY) {
        st = mdc__in_fill(in, 1024);
        if (st != MDC_OK) return mdc__in_fail(in, st, MDC_DIAG_NONE, 0, diag);
        /* the size test of the sniffer comes first: a binary header may
         * begin with "solid" */
        format = mdc__sniff(in->p, (size_t)(in->end - in->p), in->total) == MDC_FORMAT_STL_ASCII
                     ? MDC_FORMAT_STL_ASCII
                     : MDC_FORMAT_STL_BINARY;
    }
    out->format = format;
    if (format == MDC_FORMAT_STL_ASCII) {
        st = mdc__in_text_begin(in);
        if (st != MDC_OK)
            mdc__in_fail(in, st, 1, params->max_line_length, diag);
        else
            st = stl_ascii(al, params, in, out, diag);
        mdc__in_text_end(in);
    } else {
        st = stl_binary(al, params, in, out, diag);
    }
    if (st != MDC_OK) mdc__soup_free(al, out);
    return st;
}

/* ---- writer ------------------------------------------------------------------ */

static void facet_normal(const double *a, const double *b, const double *c, double *n)
{
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double len;
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
    len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len > 0.0 && isfinite(len))
        for (int k = 0; k < 3; ++k) n[k] /= len;
    else
        n[0] = n[1] = n[2] = 0.0;
}

static void put_le32(unsigned char *p, uint32_t u)
{
    p[0] = (unsigned char)u;
    p[1] = (unsigned char)(u >> 8);
    p[2] = (unsigned char)(u >> 16);
    p[3] = (unsigned char)(u >> 24);
}

static void put_f32(unsigned char *p, double x)
{
    float f = (float)x;
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    put_le32(p, u);
}

static void put_triple(mdc__out *o, const char *lead, const double *x, int precision)
{
    mdc__out_str(o, lead);
    for (int k = 0; k < 3; ++k) {
        mdc__out_str(o, " ");
        mdc__out_double(o, x[k], precision);
    }
    mdc__out_str(o, "\n");
}

mdc_status mdc__write_stl(const mdc_mesh *m, mdc_format format, const mdc__wopts *w,
                          mdc__out *o, mdc_diag *diag)
{
    if (format == MDC_FORMAT_STL_ASCII) {
        mdc__out_str(o, "solid libmeshdecomp\n");
        for (size_t f = 0; f < m->nf; ++f) {
            const uint32_t *t = m->tri + 3 * f;
            double n[3];
            facet_normal(m->pos + 3 * (size_t)t[0], m->pos + 3 * (size_t)t[1], m->pos + 3 * (size_t)t[2], n);
            put_triple(o, "facet normal", n, w->precision);
            mdc__out_str(o, "outer loop\n");
            for (int k = 0; k < 3; ++k) put_triple(o, "vertex", m->pos + 3 * (size_t)t[k], w->precision);
            mdc__out_str(o, "endloop\nendfacet\n");
        }
        mdc__out_str(o, "endsolid libmeshdecomp\n");
        return MDC_OK;
    }
    /* A coordinate that rounds beyond the largest float would be written
     * as infinity, which no reader (ours included) accepts: refuse the
     * mesh before anything reaches the sink. */
    for (size_t i = 0; i < 3 * m->nf; ++i)
        for (int k = 0; k < 3; ++k)
            if (fabs(m->pos[3 * (size_t)m->tri[i] + k]) >= 0x1.ffffffp127)
                return mdc__fail(diag, MDC_ERROR_INVALID_ARGUMENT, MDC_DIAG_NONE, MDC_DIAG_NONE, i / 3,
                                 "vertex %u has the coordinate %g, beyond the range of the 32-bit floats "
                                 "of binary STL (write ASCII STL, PLY, OBJ or OFF)",
                                 (unsigned)m->tri[i], m->pos[3 * (size_t)m->tri[i] + k]);
    {
        /* the header must not begin with "solid", or readers that trust
         * the word would take the file for ASCII */
        unsigned char head[84];
        static const char text[] = "binary STL written by libmeshdecomp " MDC_VERSION_STRING;
        memset(head, ' ', 80);
        memcpy(head, text, sizeof text - 1);
        put_le32(head + 80, (uint32_t)m->nf);
        mdc__out_put(o, head, sizeof head);
    }
    for (size_t f = 0; f < m->nf; ++f) {
        const uint32_t *t = m->tri + 3 * f;
        unsigned char rec[50];
        double n[3];
        facet_normal(m->pos + 3 * (size_t)t[0], m->pos + 3 * (size_t)t[1], m->pos + 3 * (size_t)t[2], n);
        for (int k = 0; k < 3; ++k) put_f32(rec + 4 * k, n[k]);
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k) put_f32(rec + 12 + 12 * c + 4 * k, m->pos[3 * (size_t)t[c] + k]);
        rec[48] = rec[49] = 0;
        mdc__out_put(o, rec, sizeof rec);
    }
    return MDC_OK;
}
