/* Wavefront OBJ: the reader (v and f statements, fan triangulation of
 * polygons, relative indices) and the writer (optionally one group per
 * label).
 *
 * Based on: "Object Files (.obj)", Advanced Visualizer Manual, Wavefront
 * Technologies, appendix B1 (the statement set; the reader keeps v and f,
 * counts vt and vn to check the indices that refer to them, and ignores
 * everything else). */
#include "io.h"

#include <stdarg.h>
#include <string.h>

typedef struct obj {
    const mdc__alloc *al;
    const mdc_mesh_params *pr;
    mdc__in *in;
    mdc__soup *s;
    mdc_diag *diag;
    uint64_t line;
    uint64_t nvt, nvn;
    /* Positive indices may point forward (some exporters write faces
     * first); they are checked at the end against the final counts. */
    uint64_t max_ref[3], max_ref_line[3];
    uint64_t face_bytes;   /* bytes of f lines read, to predict the rest */
    int faces_seen;
    uint32_t label;        /* of the current "g component_K" group */
} obj;

static mdc_status obj_fail(obj *o, mdc_status code, uint64_t face, const char *fmt, ...)
    MDC__PRINTF(4, 5);

static mdc_status obj_fail(obj *o, mdc_status code, uint64_t face, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    mdc__vfail(o->diag, code, o->line, MDC_DIAG_NONE, face, fmt, ap);
    va_end(ap);
    return code;
}

static int at_eol(const char *p, const char *e) { return p == e || *p == '\n' || *p == '#'; }

static int is_alpha(int c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }

/* A backslash that ends a line (blanks may follow it) continues the
 * statement on the next line, as the OBJ format defines. Returns where the
 * statement goes on, or NULL when p is not such a backslash. The block
 * never ends between the two lines (mdc__in_lines_ex joins them). */
static const char *obj_continued(obj *o, const char *p, const char *e)
{
    const char *q;
    if (p >= e || *p != '\\') return NULL;
    q = mdc__skip_blanks(p + 1, e);
    if (q == e) return q; /* the last line of the input */
    if (*q != '\n') return NULL;
    o->line++;
    return q + 1;
}

/* An estimate of the triangles still to come, so that the last growth of
 * the triangle array lands near the final count instead of up to 1.5x. */
static size_t tri_hint(const obj *o, const char *at)
{
    uint64_t done = mdc__in_offset(o->in, at), rest;
    double per, est;
    if (o->s->nf < 4096 || o->face_bytes == 0 || done >= o->in->total) return 0;
    rest = o->in->total - done;
    per = (double)o->face_bytes / (double)o->s->nf;
    est = (double)o->s->nf + (double)rest / per * 1.03 + 4096.0;
    return est < (double)(SIZE_MAX / 16) ? (size_t)est : 0;
}

/* Digits with an optional '-'. A value too large to be any index is
 * clamped; the range check then rejects it. Returns 0 when no digit. */
static int obj_int(const char **pp, const char *e, int64_t *out)
{
    const char *p = *pp;
    int neg = 0;
    uint64_t v = 0;
    if (p < e && *p == '-') {
        neg = 1;
        ++p;
    }
    if (p == e || (unsigned)(*p - '0') >= 10) return 0;
    do {
        if (v < ((uint64_t)1 << 40)) v = v * 10 + (unsigned)(*p - '0');
        ++p;
    } while (p < e && (unsigned)(*p - '0') < 10);
    *pp = p;
    *out = neg ? -(int64_t)v : (int64_t)v;
    return 1;
}

/* Resolves an index of kind k (0 v, 1 vt, 2 vn) against `have` items read
 * so far into a 0-based index. */
static mdc_status obj_resolve(obj *o, int k, int64_t v, uint64_t have, uint64_t limit,
                              uint32_t *idx)
{
    static const char *const what[3] = {"vertex", "texture coordinate", "normal"};
    if (v > 0) {
        if ((uint64_t)v > limit)
            return obj_fail(o, MDC_ERROR_INDEX_OUT_OF_RANGE, o->s->nf,
                            "%s index %lld is beyond any possible %s count (limit %llu)", what[k],
                            (long long)v, what[k], (unsigned long long)limit);
        if ((uint64_t)v > have && (uint64_t)v > o->max_ref[k]) {
            o->max_ref[k] = (uint64_t)v;
            o->max_ref_line[k] = o->line;
        }
        *idx = (uint32_t)(v - 1);
        return MDC_OK;
    }
    if (v == 0)
        return obj_fail(o, MDC_ERROR_INDEX_OUT_OF_RANGE, o->s->nf,
                        "%s index 0 is not valid: OBJ counts from 1", what[k]);
    if ((uint64_t)(-v) > have)
        return obj_fail(o, MDC_ERROR_INDEX_OUT_OF_RANGE, o->s->nf,
                        "relative %s index %lld reaches before the first %s (%llu defined so far)",
                        what[k], (long long)v, what[k], (unsigned long long)have);
    *idx = (uint32_t)(have - (uint64_t)(-v));
    return MDC_OK;
}

static mdc_status obj_vertex(obj *o, const char **pp, const char *e)
{
    mdc__soup *s = o->s;
    const char *p = *pp;
    double *dst;
    int extra = 0;
    char q[104];
    if (s->nv == s->cap_v) {
        if ((uint64_t)s->nv >= o->pr->max_vertices)
            return obj_fail(o, MDC_ERROR_LIMIT_EXCEEDED, MDC_DIAG_NONE,
                            "more vertices than max_vertices (%llu)",
                            (unsigned long long)o->pr->max_vertices);
        if (!mdc__soup_grow_v(o->al, s, s->nv + 1, 0))
            return obj_fail(o, MDC_ERROR_OUT_OF_MEMORY, MDC_DIAG_NONE, "out of memory for vertices");
    }
    if ((uint64_t)s->nv >= o->pr->max_vertices)
        return obj_fail(o, MDC_ERROR_LIMIT_EXCEEDED, MDC_DIAG_NONE,
                        "more vertices than max_vertices (%llu)",
                        (unsigned long long)o->pr->max_vertices);
    dst = s->pos + 3 * s->nv;
    for (int k = 0;;) {
        const char *t;
        double x;
        mdc__num r;
        p = mdc__skip_blanks(p, e);
        if (at_eol(p, e)) {
            if (k < 3)
                return obj_fail(o, MDC_ERROR_PARSE, MDC_DIAG_NONE,
                                "a vertex needs x y z; this one has %d value%s", k, k == 1 ? "" : "s");
            break;
        }
        t = p;
        r = mdc__parse_double(&p, e, &x);
        if (r == MDC__NUM_OK && !at_eol(p, e) && !mdc__is_blank((unsigned char)*p) && *p != '\\')
            r = MDC__NUM_SYNTAX;
        if (r != MDC__NUM_OK) {
            const char *next = r == MDC__NUM_SYNTAX ? obj_continued(o, t, e) : NULL;
            if (next) {
                p = next;
                continue;
            }
            return obj_fail(o, mdc__num_status(r), MDC_DIAG_NONE,
                            r == MDC__NUM_SYNTAX ? "%s is not a number" : "%s is not a finite number",
                            mdc__quote(q, t, mdc__token_end(t, e)));
        }
        if (k < 3) {
            dst[k] = x;
        } else if (++extra > 4) {
            /* w, or a colour: more than that is not a vertex statement */
            return obj_fail(o, MDC_ERROR_PARSE, MDC_DIAG_NONE, "a vertex line has more than 7 values");
        }
        ++k;
    }
    s->nv++;
    *pp = p;
    return MDC_OK;
}

/* One corner of a face: v, v/vt, v//vn or v/vt/vn. */
static mdc_status obj_corner(obj *o, const char **pp, const char *e, uint32_t *vi)
{
    const char *p = *pp, *t = p;
    int64_t v;
    uint32_t ignored;
    mdc_status st;
    char q[104];
    if (!obj_int(&p, e, &v)) goto bad;
    if (v >= (int64_t)1 << 40 || v <= -((int64_t)1 << 40))
        return obj_fail(o, MDC_ERROR_INDEX_OUT_OF_RANGE, o->s->nf,
                        "vertex index %s is beyond any possible vertex count",
                        mdc__quote(q, t, mdc__token_end(t, e)));
    st = obj_resolve(o, 0, v, o->s->nv, o->pr->max_vertices, vi);
    if (st != MDC_OK) return st;
    if (p < e && *p == '/') {
        ++p;
        if (p < e && *p != '/') {
            if (!obj_int(&p, e, &v)) goto bad;
            st = obj_resolve(o, 1, v, o->nvt, (uint64_t)INT64_MAX, &ignored);
            if (st != MDC_OK) return st;
        }
        if (p < e && *p == '/') {
            ++p;
            if (!obj_int(&p, e, &v)) goto bad;
            st = obj_resolve(o, 2, v, o->nvn, (uint64_t)INT64_MAX, &ignored);
            if (st != MDC_OK) return st;
        } else if (p[-1] == '/') {
            goto bad; /* "7/" */
        }
    }
    if (!at_eol(p, e) && !mdc__is_blank((unsigned char)*p) && *p != '\\') goto bad;
    *pp = p;
    return MDC_OK;
bad:
    return obj_fail(o, MDC_ERROR_PARSE, MDC_DIAG_NONE,
                    "%s is not a face vertex (v, v/vt, v//vn or v/vt/vn)",
                    mdc__quote(q, t, mdc__token_end(t, e)));
}

static mdc_status obj_face(obj *o, const char **pp, const char *e, const char *ls)
{
    mdc__soup *s = o->s;
    const char *p = *pp;
    uint32_t a = 0, b = 0, c;
    uint64_t count = 0;
    if (!o->faces_seen) {
        /* vertices usually all come first: give back their spare room
         * once, before the triangles grow */
        o->faces_seen = 1;
        mdc__soup_shrink(o->al, s);
    }
    for (;;) {
        mdc_status st;
        p = mdc__skip_blanks(p, e);
        if (at_eol(p, e)) break;
        {
            /* the common corner: a plain index of a vertex already read */
            const char *t = p;
            uint64_t v = 0;
            while (p < e && (unsigned)(*p - '0') < 10 && p - t < 10) v = v * 10 + (unsigned)(*p++ - '0');
            if (p > t && v >= 1 && v <= s->nv && (at_eol(p, e) || mdc__is_blank((unsigned char)*p))) {
                c = (uint32_t)(v - 1);
            } else {
                const char *next = obj_continued(o, t, e);
                if (next) {
                    p = next;
                    continue;
                }
                p = t;
                st = obj_corner(o, &p, e, &c);
                if (st != MDC_OK) return st;
            }
        }
        if (++count > o->pr->max_polygon_vertices)
            return obj_fail(o, MDC_ERROR_LIMIT_EXCEEDED, s->nf,
                            "a face has more than max_polygon_vertices (%u) vertices",
                            (unsigned)o->pr->max_polygon_vertices);
        if (count == 1) {
            a = c;
        } else if (count == 2) {
            b = c;
        } else {
            uint32_t *t;
            if ((uint64_t)s->nf >= o->pr->max_faces)
                return obj_fail(o, MDC_ERROR_LIMIT_EXCEEDED, MDC_DIAG_NONE,
                                "more triangles than max_faces (%llu)",
                                (unsigned long long)o->pr->max_faces);
            if (s->nf == s->cap_f && !mdc__soup_grow_f(o->al, s, s->nf + 1, tri_hint(o, ls)))
                return obj_fail(o, MDC_ERROR_OUT_OF_MEMORY, MDC_DIAG_NONE, "out of memory for faces");
            t = s->tri + 3 * s->nf;
            t[0] = a;
            t[1] = b;
            t[2] = c;
            if (s->want_labels) s->labels[s->nf] = o->label;
            s->nf++;
            b = c;
        }
    }
    if (count < 3)
        return obj_fail(o, MDC_ERROR_PARSE, s->nf,
                        "a face needs at least 3 vertices; this one has %llu",
                        (unsigned long long)count);
    *pp = p;
    return MDC_OK;
}

/* "g component_K": the label K, for reading back what the writer wrote. */
static void obj_group(obj *o, const char *p, const char *e)
{
    const char *t = mdc__skip_blanks(p, e), *te = mdc__token_end(t, e);
    uint64_t v;
    o->label = MDC_MESH_NONE;
    if (te - t > 10 && memcmp(t, "component_", 10) == 0) {
        const char *d = t + 10;
        if (mdc__parse_uint64(&d, te, &v) == MDC__NUM_OK && d == te && v < MDC_MESH_NONE)
            o->label = (uint32_t)v;
    }
}

static int known_keyword(const char *b, const char *e)
{
    static const char *const words[] = {
        "vp",     "l",      "p",       "o",    "g",     "s",      "usemtl",     "mtllib",
        "cstype", "deg",    "bmat",    "step", "curv",  "curv2",  "surf",       "parm",
        "trim",   "hole",   "scrv",    "sp",   "end",   "con",    "mg",         "bevel",
        "c_interp", "d_interp", "lod", "maplib", "usemap", "shadow_obj", "trace_obj", "ctech",
        "stech",  "call",   "csh",     "res"};
    for (size_t i = 0; i < sizeof words / sizeof words[0]; ++i) {
        size_t n = strlen(words[i]);
        if ((size_t)(e - b) == n && memcmp(b, words[i], n) == 0) return 1;
    }
    return 0;
}

static const char *line_end(const char *p, const char *e)
{
    const char *nl = (const char *)memchr(p, '\n', (size_t)(e - p));
    return nl ? nl : e;
}

/* The end of a statement that is skipped: its line, and the lines that
 * continue it (a backslash before a '#' does not count). */
static const char *statement_end(obj *o, const char *p, const char *e)
{
    for (;;) {
        const char *nl = line_end(p, e), *q = nl;
        while (q > p && mdc__is_blank((unsigned char)q[-1])) --q;
        if (nl == e || q == p || q[-1] != '\\' || memchr(p, '#', (size_t)(q - p))) return nl;
        o->line++;
        p = nl + 1;
    }
}

/* 1 when the line at p holds only a comment (after blanks). */
static int comment_line(const char *p, const char *e)
{
    p = mdc__skip_blanks(p, e);
    return p < e && *p == '#';
}

static mdc_status obj_block(obj *o, const char *p, const char *e)
{
    while (p < e) {
        const char *ls = p;
        mdc_status st = MDC_OK;
        o->line++;
        p = mdc__skip_blanks(p, e);
        if (p < e && *p == 'v' && p + 1 < e && mdc__is_blank((unsigned char)p[1])) {
            ++p;
            st = obj_vertex(o, &p, e);
        } else if (p < e && *p == 'f' && p + 1 < e && mdc__is_blank((unsigned char)p[1])) {
            ++p;
            st = obj_face(o, &p, e, ls);
            o->face_bytes += (uint64_t)(p - ls) + 1; /* with its '\n' */
        } else if (p < e && *p != '\n' && *p != '#') {
            const char *k = p;
            char q[104];
            while (p < e && (is_alpha((unsigned char)*p) || (unsigned)(*p - '0') < 10)) ++p;
            if (k == p || !is_alpha((unsigned char)*k) || !(at_eol(p, e) || mdc__is_blank((unsigned char)*p)))
                return obj_fail(o, MDC_ERROR_PARSE, MDC_DIAG_NONE, "%s is not an OBJ statement",
                                mdc__quote(q, k, mdc__token_end(k, e)));
            if (p - k == 2 && k[0] == 'v' && k[1] == 't') {
                o->nvt++;
            } else if (p - k == 2 && k[0] == 'v' && k[1] == 'n') {
                o->nvn++;
            } else if (p - k == 1 && k[0] == 'f') {
                /* "f" with nothing after it */
                return obj_fail(o, MDC_ERROR_PARSE, o->s->nf,
                                "a face needs at least 3 vertices; this one has 0");
            } else if (p - k == 1 && k[0] == 'v') {
                return obj_fail(o, MDC_ERROR_PARSE, MDC_DIAG_NONE,
                                "a vertex needs x y z; this one has 0 values");
            } else if (p - k == 1 && k[0] == 'g' && o->s->want_labels) {
                obj_group(o, p, line_end(p, e));
            } else {
                int letters = 1;
                for (const char *c = k; c < p; ++c)
                    if (!is_alpha((unsigned char)*c)) letters = 0;
                /* unknown statements of letters are extensions; a digit
                 * in one ("v1") is a typo that would lose a vertex */
                if (!letters && !known_keyword(k, p))
                    return obj_fail(o, MDC_ERROR_PARSE, MDC_DIAG_NONE, "%s is not an OBJ statement",
                                    mdc__quote(q, k, mdc__token_end(k, e)));
            }
            p = statement_end(o, p, e);
        }
        if (st != MDC_OK) return st;
        if (p < e && *p == '#') p = line_end(p, e);
        /* a comment carries no data: only the lines that do are limited */
        if ((size_t)(p - ls) > o->pr->max_line_length && !comment_line(ls, p))
            return obj_fail(o, MDC_ERROR_LIMIT_EXCEEDED, MDC_DIAG_NONE,
                            "line is longer than max_line_length (%u bytes)",
                            (unsigned)o->pr->max_line_length);
        if (p < e) ++p; /* the '\n' */
    }
    return MDC_OK;
}

mdc_status mdc__read_obj_in(const mdc__alloc *al, const mdc_mesh_params *params, mdc__in *in,
                            mdc__soup *out, mdc_diag *diag)
{
    obj o;
    mdc_status st = MDC_OK;
    memset(&o, 0, sizeof o);
    o.al = al;
    o.pr = params;
    o.in = in;
    o.s = out;
    o.diag = diag;
    o.label = MDC_MESH_NONE;
    out->format = MDC_FORMAT_OBJ;
    st = mdc__in_text_begin(in);
    if (st != MDC_OK) mdc__in_fail(in, st, 1, params->max_line_length, diag);
    while (st == MDC_OK) {
        const char *b, *e;
        st = mdc__in_lines_ex(in, params->max_line_length, '#', 1, &b, &e, &o.line);
        if (st != MDC_OK) {
            mdc__in_fail(in, st, o.line + 1, params->max_line_length, diag);
            break;
        }
        if (b == e) break;
        if (mdc__in_offset(in, b) == 0 && e - b >= 3 && memcmp(b, "\xEF\xBB\xBF", 3) == 0) b += 3;
        st = obj_block(&o, b, e);
        if (st != MDC_OK) break;
        in->p = (const unsigned char *)e;
    }
    if (st == MDC_OK) {
        static const char *const what[3] = {"vertex", "texture coordinate", "normal"};
        const uint64_t have[3] = {out->nv, o.nvt, o.nvn};
        for (int k = 0; k < 3 && st == MDC_OK; ++k)
            if (o.max_ref[k] > have[k]) {
                o.line = o.max_ref_line[k];
                st = obj_fail(&o, MDC_ERROR_INDEX_OUT_OF_RANGE, MDC_DIAG_NONE,
                              "%s index %llu is out of range: the file has %llu", what[k],
                              (unsigned long long)o.max_ref[k], (unsigned long long)have[k]);
            }
    }
    mdc__in_text_end(in);
    if (st != MDC_OK) mdc__soup_free(al, out);
    return st;
}

/* ---- writer ------------------------------------------------------------------ */

/* Face order for the groups: stable by label, by a least-significant-byte
 * radix sort (linear, no recursion). Returns NULL when out of memory. */
static uint32_t *order_by_label(const mdc__alloc *al, const uint32_t *labels, size_t n)
{
    uint32_t *a = (uint32_t *)mdc__malloc_array(al, n, sizeof(uint32_t));
    uint32_t *b = (uint32_t *)mdc__malloc_array(al, n, sizeof(uint32_t));
    if (!a || !b) {
        mdc__free(al, a);
        mdc__free(al, b);
        return NULL;
    }
    for (size_t i = 0; i < n; ++i) a[i] = (uint32_t)i;
    for (int shift = 0; shift < 32; shift += 8) {
        size_t count[257];
        uint32_t *t;
        memset(count, 0, sizeof count);
        for (size_t i = 0; i < n; ++i) count[((labels[i] >> shift) & 255) + 1]++;
        if (count[((labels[0] >> shift) & 255) + 1] == n) continue; /* one bucket: no-op */
        for (int k = 0; k < 256; ++k) count[k + 1] += count[k];
        for (size_t i = 0; i < n; ++i) {
            uint32_t f = a[i];
            b[count[(labels[f] >> shift) & 255]++] = f;
        }
        t = a;
        a = b;
        b = t;
    }
    mdc__free(al, b);
    return a;
}

static void put_face(mdc__out *o, const uint32_t *t)
{
    char line[3 * 12 + 4];
    size_t n = 0;
    line[n++] = 'f';
    for (int k = 0; k < 3; ++k) {
        line[n++] = ' ';
        n += mdc__format_uint(line + n, (uint64_t)t[k] + 1);
    }
    line[n++] = '\n';
    mdc__out_put(o, line, n);
}

mdc_status mdc__write_obj(const mdc_mesh *m, const uint32_t *labels, const mdc__wopts *w,
                          mdc__out *o, mdc_diag *diag)
{
    mdc__out_str(o, "# libmeshdecomp " MDC_VERSION_STRING "\n# ");
    mdc__out_uint(o, m->nv);
    mdc__out_str(o, " vertices, ");
    mdc__out_uint(o, m->nf);
    mdc__out_str(o, " triangles\n");
    for (size_t v = 0; v < m->nv; ++v) {
        char line[3 * 32 + 4];
        size_t n = 0;
        line[n++] = 'v';
        for (int k = 0; k < 3; ++k) {
            line[n++] = ' ';
            n += mdc__format_double(line + n, m->pos[3 * v + k], w->precision);
        }
        line[n++] = '\n';
        mdc__out_put(o, line, n);
    }
    if (!w->groups || m->nf == 0) {
        for (size_t f = 0; f < m->nf; ++f) put_face(o, m->tri + 3 * f);
        return MDC_OK;
    }
    {
        uint32_t *ord = order_by_label(&m->alloc, labels, m->nf);
        if (!ord) return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory ordering faces");
        for (size_t i = 0; i < m->nf; ++i) {
            uint32_t f = ord[i];
            if (i == 0 || labels[f] != labels[ord[i - 1]]) {
                if (labels[f] == MDC_MESH_NONE) {
                    mdc__out_str(o, "g unlabelled\n");
                } else {
                    mdc__out_str(o, "g component_");
                    mdc__out_uint(o, labels[f]);
                    mdc__out_str(o, "\n");
                }
            }
            put_face(o, m->tri + 3 * (size_t)f);
        }
        mdc__free(&m->alloc, ord);
    }
    return MDC_OK;
}
