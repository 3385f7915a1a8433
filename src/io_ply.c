/* PLY (Stanford polygon file format): the reader (ascii, binary little and
 * big endian; vertex x y z of any scalar type; face vertex_indices or
 * vertex_index as a list of any integer count and index types; any other
 * element or property skipped) and the writer (per-face label and colour).
 *
 * Based on: G. Turk, "The PLY Polygon File Format", 1994, and the property
 * names MeshLab and Blender read (red green blue on faces). */
#include "io.h"

#include <math.h>
#include <stdarg.h>
#include <string.h>

enum { T_I8 = 1, T_U8, T_I16, T_U16, T_I32, T_U32, T_F32, T_F64 };
static const unsigned char tsize[9] = {0, 1, 1, 2, 2, 4, 4, 4, 8};

enum { ROLE_NONE, ROLE_X, ROLE_Y, ROLE_Z, ROLE_INDICES, ROLE_LABEL };
enum { ENC_ASCII, ENC_LE, ENC_BE };
enum { KIND_OTHER, KIND_VERTEX, KIND_FACE };

typedef struct ply_prop {
    unsigned char type;       /* scalar type, or the item type of a list */
    unsigned char count_type; /* 0 for a scalar */
    unsigned char role;
} ply_prop;

typedef struct ply_elem {
    uint64_t count;
    size_t first, n; /* its properties */
    int kind;
    uint64_t line;   /* of its "element" line */
    char name[32];
} ply_elem;

typedef struct ply {
    const mdc__alloc *al;
    const mdc_mesh_params *pr;
    mdc__in *in;
    mdc__soup *s;
    mdc_diag *diag;
    mdc__liner lr;
    int enc;
    mdc__buf props, elems;
    uint64_t nv, nf;
    const ply_elem *cur; /* the element being read, for messages */
    uint64_t rec;
} ply;

static mdc_status ply_fail(ply *P, mdc_status code, uint64_t line, uint64_t offset, uint64_t face,
                           const char *fmt, ...) MDC__PRINTF(6, 7);

static mdc_status ply_fail(ply *P, mdc_status code, uint64_t line, uint64_t offset, uint64_t face,
                           const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    mdc__vfail(P->diag, code, line, offset, face, fmt, ap);
    va_end(ap);
    return code;
}

static int type_of(const char *b, const char *e)
{
    static const struct {
        const char *name;
        int type;
    } names[] = {{"char", T_I8},     {"int8", T_I8},     {"uchar", T_U8},   {"uint8", T_U8},
                 {"short", T_I16},   {"int16", T_I16},   {"ushort", T_U16}, {"uint16", T_U16},
                 {"int", T_I32},     {"int32", T_I32},   {"uint", T_U32},   {"uint32", T_U32},
                 {"float", T_F32},   {"float32", T_F32}, {"double", T_F64}, {"float64", T_F64}};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
        size_t n = strlen(names[i].name);
        if ((size_t)(e - b) == n && memcmp(b, names[i].name, n) == 0) return names[i].type;
    }
    return 0;
}

static int is_int_type(int t) { return t >= T_I8 && t <= T_U32; }

static int word_is(const char *b, const char *e, const char *w)
{
    size_t n = strlen(w);
    return (size_t)(e - b) == n && memcmp(b, w, n) == 0;
}

/* ---- header ------------------------------------------------------------------ */

static int next_word(const char **p, const char *e, const char **wb, const char **we)
{
    *wb = mdc__skip_blanks(*p, e);
    *we = mdc__token_end(*wb, e);
    *p = *we;
    return *wb < *we;
}

static mdc_status ply_header(ply *P)
{
    const char *ls, *le, *p, *w, *we;
    char q[104];
    mdc_status st = MDC_OK;
    int r, have_format = 0;
    ply_elem *el = NULL;
    int seen_vertex = 0, seen_face = 0;

    r = mdc__liner_next(&P->lr, &ls, &le, &st);
    if (r < 0) return mdc__in_fail(P->in, st, P->lr.line + 1, P->lr.max_line, P->diag);
    p = ls;
    if (r == 0 || !next_word(&p, le, &w, &we) || !word_is(w, we, "ply") || next_word(&p, le, &w, &we))
        return ply_fail(P, MDC_ERROR_PARSE, 1, MDC_DIAG_NONE, MDC_DIAG_NONE,
                        "the file does not start with the line \"ply\"");
    for (;;) {
        r = mdc__liner_next(&P->lr, &ls, &le, &st);
        if (r < 0) return mdc__in_fail(P->in, st, P->lr.line + 1, P->lr.max_line, P->diag);
        if (r == 0)
            return ply_fail(P, MDC_ERROR_TRUNCATED, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                            "the file ends inside the header (no end_header)");
        p = ls;
        if (!next_word(&p, le, &w, &we)) continue;
        if (word_is(w, we, "comment") || word_is(w, we, "obj_info")) continue;
        if (word_is(w, we, "end_header")) {
            P->lr.comment = 0; /* the data has no comments */
            break;
        }
        if (word_is(w, we, "format")) {
            const char *v, *ve;
            if (have_format)
                return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                "a second format line");
            have_format = 1;
            next_word(&p, le, &w, &we);
            if (word_is(w, we, "ascii")) P->enc = ENC_ASCII;
            else if (word_is(w, we, "binary_little_endian")) P->enc = ENC_LE;
            else if (word_is(w, we, "binary_big_endian")) P->enc = ENC_BE;
            else
                return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                "unknown PLY format %s", mdc__quote(q, w, we));
            if (!next_word(&p, le, &v, &ve) || !(word_is(v, ve, "1.0") || word_is(v, ve, "1")))
                return ply_fail(P, MDC_ERROR_UNSUPPORTED, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                "PLY version %s is not 1.0", mdc__quote(q, v, ve));
        } else if (word_is(w, we, "element")) {
            ply_elem ne;
            const char *n, *ne_, *c, *ce;
            uint64_t count = 0;
            mdc__num cr = MDC__NUM_SYNTAX;
            const char *cb;
            memset(&ne, 0, sizeof ne);
            if (next_word(&p, le, &n, &ne_) && next_word(&p, le, &c, &ce)) {
                cb = c;
                cr = mdc__parse_uint64(&c, ce, &count);
                if (cr == MDC__NUM_OVERFLOW)
                    return ply_fail(P, MDC_ERROR_LIMIT_EXCEEDED, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                    "element count %s does not fit in 64 bits", mdc__quote(q, cb, ce));
            }
            if (cr != MDC__NUM_OK || c != ce || next_word(&p, le, &w, &we))
                return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                "expected \"element <name> <count>\", found %s", mdc__quote(q, ls, le));
            ne.count = count;
            ne.first = P->props.size / sizeof(ply_prop);
            ne.line = P->lr.line;
            ne.kind = word_is(n, ne_, "vertex") ? KIND_VERTEX : word_is(n, ne_, "face") ? KIND_FACE : KIND_OTHER;
            {
                size_t len = (size_t)(ne_ - n) < sizeof ne.name - 1 ? (size_t)(ne_ - n) : sizeof ne.name - 1;
                memcpy(ne.name, n, len);
            }
            if (!mdc__buf_append(P->al, &P->elems, &ne, sizeof ne))
                return ply_fail(P, MDC_ERROR_OUT_OF_MEMORY, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                "out of memory for the header");
            el = (ply_elem *)(void *)P->elems.data + P->elems.size / sizeof(ply_elem) - 1;
            if (ne.kind != KIND_OTHER) {
                int *seen = ne.kind == KIND_VERTEX ? &seen_vertex : &seen_face;
                if (*seen)
                    return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                    "a second '%s' element", ne.name);
                *seen = 1;
            }
        } else if (word_is(w, we, "property")) {
            ply_prop pp;
            const char *t, *te, *n, *ne_;
            int is_list;
            memset(&pp, 0, sizeof pp);
            if (!el)
                return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                "a property before any element");
            next_word(&p, le, &t, &te);
            is_list = word_is(t, te, "list");
            if (is_list) {
                next_word(&p, le, &t, &te);
                pp.count_type = (unsigned char)type_of(t, te);
                if (!pp.count_type || !is_int_type(pp.count_type))
                    return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                    "list count type %s is not an integer type", mdc__quote(q, t, te));
                next_word(&p, le, &t, &te);
            }
            pp.type = (unsigned char)type_of(t, te);
            if (!pp.type)
                return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                "unknown property type %s", mdc__quote(q, t, te));
            if (!next_word(&p, le, &n, &ne_) || next_word(&p, le, &w, &we))
                return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                "expected \"property <type> <name>\", found %s", mdc__quote(q, ls, le));
            if (el->kind == KIND_VERTEX && (word_is(n, ne_, "x") || word_is(n, ne_, "y") || word_is(n, ne_, "z"))) {
                if (is_list)
                    return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                    "vertex coordinate %s is a list", mdc__quote(q, n, ne_));
                pp.role = (unsigned char)(ROLE_X + (*n - 'x'));
            } else if (el->kind == KIND_FACE && is_list &&
                       (word_is(n, ne_, "vertex_indices") || word_is(n, ne_, "vertex_index"))) {
                if (!is_int_type(pp.type))
                    return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                    "face vertex indices must be integers");
                pp.role = ROLE_INDICES;
            } else if (el->kind == KIND_FACE && !is_list && word_is(n, ne_, "label") &&
                       is_int_type(pp.type)) {
                pp.role = ROLE_LABEL;
            }
            if (pp.role != ROLE_NONE) {
                const ply_prop *all = (const ply_prop *)(const void *)P->props.data;
                for (size_t i = el->first; i < el->first + el->n; ++i)
                    if (all[i].role == pp.role)
                        return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                        "property %s appears twice", mdc__quote(q, n, ne_));
            }
            if (!mdc__buf_append(P->al, &P->props, &pp, sizeof pp))
                return ply_fail(P, MDC_ERROR_OUT_OF_MEMORY, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                "out of memory for the header");
            el->n++;
        } else {
            return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                            "unexpected %s in the header", mdc__quote(q, w, we));
        }
    }
    if (!have_format)
        return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                        "the header has no format line");

    /* what the mesh needs, now that every element is in place */
    {
        const ply_elem *els = (const ply_elem *)(const void *)P->elems.data;
        const ply_prop *all = (const ply_prop *)(const void *)P->props.data;
        size_t ne = P->elems.size / sizeof(ply_elem);
        int roles[6] = {0, 0, 0, 0, 0, 0};
        const ply_elem *vert = NULL, *face = NULL;
        for (size_t i = 0; i < ne; ++i) {
            if (els[i].kind == KIND_VERTEX) vert = &els[i];
            if (els[i].kind == KIND_FACE) face = &els[i];
            for (size_t k = els[i].first; k < els[i].first + els[i].n; ++k) roles[all[k].role] = 1;
        }
        if (face && !vert)
            return ply_fail(P, MDC_ERROR_PARSE, face->line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                            "faces but no vertex element");
        if (vert && !(roles[ROLE_X] && roles[ROLE_Y] && roles[ROLE_Z]))
            return ply_fail(P, MDC_ERROR_PARSE, vert->line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                            "the vertex element lacks one of x, y, z");
        if (face && !roles[ROLE_INDICES])
            return ply_fail(P, MDC_ERROR_PARSE, face->line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                            "the face element has no vertex_indices list");
        P->nv = vert ? vert->count : 0;
        P->nf = face ? face->count : 0;
        if (P->nv > P->pr->max_vertices)
            return ply_fail(P, MDC_ERROR_LIMIT_EXCEEDED, vert->line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                            "%llu vertices exceed max_vertices (%llu)", (unsigned long long)P->nv,
                            (unsigned long long)P->pr->max_vertices);
        if (P->nf > P->pr->max_faces)
            return ply_fail(P, MDC_ERROR_LIMIT_EXCEEDED, face->line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                            "%llu faces exceed max_faces (%llu)", (unsigned long long)P->nf,
                            (unsigned long long)P->pr->max_faces);
        /* Every record takes some bytes: in binary its scalars and list
         * counts (a face list at least 3 indices), in ascii at least two
         * characters per value. The counts must fit what follows. */
        {
            uint64_t have = mdc__liner_remaining(&P->lr), need = 0;
            for (size_t i = 0; i < ne; ++i) {
                uint64_t rec = 0;
                for (size_t k = els[i].first; k < els[i].first + els[i].n; ++k) {
                    const ply_prop *pp = &all[k];
                    if (P->enc == ENC_ASCII)
                        rec += pp->role == ROLE_INDICES ? 8 : 2;
                    else if (pp->count_type)
                        rec += tsize[pp->count_type] + (pp->role == ROLE_INDICES ? 3u * tsize[pp->type] : 0u);
                    else
                        rec += tsize[pp->type];
                }
                /* (in ascii the file's last value may lack its separator) */
                if ((rec && els[i].count > (UINT64_MAX - need) / rec) ||
                    need + rec * els[i].count > have + (P->enc == ENC_ASCII ? 1u : 0u))
                    return ply_fail(P, MDC_ERROR_TRUNCATED, els[i].line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                    "element '%s' declares %llu records, more than the %llu bytes "
                                    "that follow can hold",
                                    els[i].name, (unsigned long long)els[i].count,
                                    (unsigned long long)have);
                need += rec * els[i].count;
            }
        }
    }
    return MDC_OK;
}

/* ---- binary data ------------------------------------------------------------- */

static int bin_need(ply *P, size_t n, mdc_status *st)
{
    mdc__in *in = P->in;
    if ((size_t)(in->end - in->p) >= n) return 1;
    *st = mdc__in_fill(in, n);
    if (*st != MDC_OK) {
        mdc__in_fail(in, *st, MDC_DIAG_NONE, 0, P->diag);
        return 0;
    }
    if ((size_t)(in->end - in->p) >= n) return 1;
    *st = ply_fail(P, MDC_ERROR_TRUNCATED, MDC_DIAG_NONE, mdc__in_offset(in, in->p), MDC_DIAG_NONE,
                   "the data ends inside record %llu of element '%s'", (unsigned long long)P->rec,
                   P->cur->name);
    return 0;
}

static uint64_t bin_bits(const unsigned char *p, int size, int be)
{
    uint64_t u = 0;
    if (be)
        for (int i = 0; i < size; ++i) u = u << 8 | p[i];
    else
        for (int i = size - 1; i >= 0; --i) u = u << 8 | p[i];
    return u;
}

/* An integer of an integer type (sign-extended). */
static int64_t bin_int(const unsigned char *p, int type, int be)
{
    uint64_t u = bin_bits(p, tsize[type], be);
    switch (type) {
    case T_I8: return (int64_t)u - ((u & 0x80u) ? 0x100 : 0);
    case T_I16: return (int64_t)u - ((u & 0x8000u) ? 0x10000 : 0);
    case T_I32: return (int64_t)u - ((u & 0x80000000u) ? (int64_t)0x100000000LL : 0);
    default: return (int64_t)u;
    }
}

static double bin_num(const unsigned char *p, int type, int be)
{
    if (type == T_F32) {
        uint32_t u = (uint32_t)bin_bits(p, 4, be);
        float f;
        memcpy(&f, &u, sizeof f);
        return f;
    }
    if (type == T_F64) {
        uint64_t u = bin_bits(p, 8, be);
        double d;
        memcpy(&d, &u, sizeof d);
        return d;
    }
    return (double)bin_int(p, type, be);
}

static mdc_status bin_skip(ply *P, uint64_t bytes)
{
    mdc_status st = MDC_OK;
    if (bytes > mdc__in_remaining(P->in))
        return ply_fail(P, MDC_ERROR_TRUNCATED, MDC_DIAG_NONE, mdc__in_offset(P->in, P->in->p),
                        MDC_DIAG_NONE, "a list in record %llu of element '%s' runs past the end",
                        (unsigned long long)P->rec, P->cur->name);
    while (bytes) {
        size_t have = (size_t)(P->in->end - P->in->p);
        if (have == 0) {
            if (!bin_need(P, 1, &st)) return st;
            continue;
        }
        if ((uint64_t)have > bytes) have = (size_t)bytes;
        P->in->p += have;
        bytes -= have;
    }
    return MDC_OK;
}

static mdc_status emit_tris(ply *P, uint64_t n, uint64_t faces_left)
{
    mdc__soup *s = P->s;
    if ((uint64_t)s->nf + (n - 2) > P->pr->max_faces)
        return ply_fail(P, MDC_ERROR_LIMIT_EXCEEDED, P->enc == ENC_ASCII ? P->lr.line : MDC_DIAG_NONE,
                        P->enc == ENC_ASCII ? MDC_DIAG_NONE : mdc__in_offset(P->in, P->in->p),
                        MDC_DIAG_NONE, "more triangles than max_faces (%llu)",
                        (unsigned long long)P->pr->max_faces);
    {
        /* Room for the triangles the bytes left can hold, not for what the
         * count claims. Binary lists were checked against the bytes
         * already; in ASCII an index takes a digit and a blank at least. */
        uint64_t m = n;
        size_t more;
        if (P->enc == ENC_ASCII) {
            /* from the next token on: the rest of this line counts too */
            const mdc__liner *lr = &P->lr;
            const uint64_t at = lr->tp ? mdc__in_offset(lr->in, lr->tp) : mdc__in_offset(lr->in, lr->in->p);
            const uint64_t left = lr->tp && at < lr->in->total ? lr->in->total - at : mdc__liner_remaining(lr);
            const uint64_t fit = (left + 1) / 2;
            if (m > fit) m = fit;
        }
        more = m > 2 ? (size_t)(m - 2) : 0;
        if (!mdc__soup_grow_f(P->al, s, s->nf + more, s->nf + more + (size_t)faces_left))
            return ply_fail(P, MDC_ERROR_OUT_OF_MEMORY, MDC_DIAG_NONE, MDC_DIAG_NONE, MDC_DIAG_NONE,
                            "out of memory for faces");
    }
    return MDC_OK;
}

static mdc_status bin_elem(ply *P, const ply_elem *el, const ply_prop *props)
{
    const int be = P->enc == ENC_BE;
    mdc__in *in = P->in;
    mdc__soup *s = P->s;
    mdc_status st = MDC_OK;
    P->cur = el;
    for (uint64_t r = 0; r < el->count; ++r) {
        uint32_t label = MDC_MESH_NONE;
        size_t first_tri = s->nf;
        P->rec = r;
        for (size_t k = 0; k < el->n; ++k) {
            const ply_prop *pp = &props[k];
            const int sz = tsize[pp->type];
            if (!pp->count_type) {
                if (!bin_need(P, (size_t)sz, &st)) return st;
                if (pp->role >= ROLE_X && pp->role <= ROLE_Z) {
                    double x = bin_num(in->p, pp->type, be);
                    if (!isfinite(x))
                        return ply_fail(P, MDC_ERROR_NON_FINITE, MDC_DIAG_NONE, mdc__in_offset(in, in->p),
                                        MDC_DIAG_NONE, "vertex %llu has a NaN or infinite coordinate",
                                        (unsigned long long)r);
                    s->pos[3 * r + (pp->role - ROLE_X)] = x;
                } else if (pp->role == ROLE_LABEL) {
                    int64_t v = bin_int(in->p, pp->type, be);
                    label = v >= 0 && v < (int64_t)MDC_MESH_NONE ? (uint32_t)v : MDC_MESH_NONE;
                }
                in->p += sz;
            } else {
                const int cs = tsize[pp->count_type];
                uint64_t at, n;
                int64_t c;
                if (!bin_need(P, (size_t)cs, &st)) return st;
                at = mdc__in_offset(in, in->p);
                c = bin_int(in->p, pp->count_type, be);
                in->p += cs;
                if (c < 0)
                    return ply_fail(P, MDC_ERROR_PARSE, MDC_DIAG_NONE, at, MDC_DIAG_NONE,
                                    "record %llu of element '%s' has a negative list length %lld",
                                    (unsigned long long)r, el->name, (long long)c);
                n = (uint64_t)c;
                if (pp->role != ROLE_INDICES) {
                    st = bin_skip(P, n * (uint64_t)sz);
                    if (st != MDC_OK) return st;
                    continue;
                }
                if (n < 3)
                    return ply_fail(P, MDC_ERROR_PARSE, MDC_DIAG_NONE, at, s->nf,
                                    "face %llu has %llu vertices; at least 3 needed",
                                    (unsigned long long)r, (unsigned long long)n);
                if (n > P->pr->max_polygon_vertices)
                    return ply_fail(P, MDC_ERROR_LIMIT_EXCEEDED, MDC_DIAG_NONE, at, s->nf,
                                    "face %llu has %llu vertices, more than max_polygon_vertices (%u)",
                                    (unsigned long long)r, (unsigned long long)n,
                                    (unsigned)P->pr->max_polygon_vertices);
                if (n * (uint64_t)sz > mdc__in_remaining(in))
                    return ply_fail(P, MDC_ERROR_TRUNCATED, MDC_DIAG_NONE, at, s->nf,
                                    "face %llu lists %llu vertices but the data ends first",
                                    (unsigned long long)r, (unsigned long long)n);
                st = emit_tris(P, n, el->count - r - 1);
                if (st != MDC_OK) return st;
                {
                    uint32_t a = 0, b = 0;
                    for (uint64_t i = 0; i < n; ++i) {
                        int64_t v;
                        if (!bin_need(P, (size_t)sz, &st)) return st;
                        v = bin_int(in->p, pp->type, be);
                        if (v < 0 || (uint64_t)v >= P->nv)
                            return ply_fail(P, MDC_ERROR_INDEX_OUT_OF_RANGE, MDC_DIAG_NONE,
                                            mdc__in_offset(in, in->p), s->nf,
                                            "face %llu uses vertex %lld but there are %llu",
                                            (unsigned long long)r, (long long)v,
                                            (unsigned long long)P->nv);
                        in->p += sz;
                        if (i == 0) {
                            a = (uint32_t)v;
                        } else if (i == 1) {
                            b = (uint32_t)v;
                        } else {
                            uint32_t *t = s->tri + 3 * s->nf++;
                            t[0] = a;
                            t[1] = b;
                            t[2] = (uint32_t)v;
                            b = (uint32_t)v;
                        }
                    }
                }
            }
        }
        if (s->want_labels && el->kind == KIND_FACE)
            for (size_t t = first_tri; t < s->nf; ++t) s->labels[t] = label;
    }
    return MDC_OK;
}

/* ---- ascii data -------------------------------------------------------------- */

static mdc_status asc_token(ply *P, const char **tb, const char **te)
{
    mdc_status st = MDC_OK;
    int r = mdc__liner_token(&P->lr, 0, tb, te, &st);
    if (r < 0) return mdc__in_fail(P->in, st, P->lr.line + 1, P->lr.max_line, P->diag);
    if (r == 0)
        return ply_fail(P, MDC_ERROR_TRUNCATED, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                        "the file ends inside record %llu of element '%s'", (unsigned long long)P->rec,
                        P->cur->name);
    return MDC_OK;
}

static mdc_status asc_int(ply *P, int type, int64_t *v)
{
    static const int64_t lo[9] = {0, -128, 0, -32768, 0, -2147483647 - 1, 0, 0, 0};
    static const int64_t hi[9] = {0, 127, 255, 32767, 65535, 2147483647, 4294967295LL, 0, 0};
    const char *b, *e, *p;
    char q[104];
    mdc_status st = asc_token(P, &b, &e);
    if (st != MDC_OK) return st;
    p = b;
    if (mdc__parse_int64(&p, e, v) != MDC__NUM_OK || p != e || *v < lo[type] || *v > hi[type])
        return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                        "%s is not an integer of the declared type (element '%s')",
                        mdc__quote(q, b, e), P->cur->name);
    return MDC_OK;
}

static mdc_status asc_value(ply *P, int type, int coordinate, double *x)
{
    const char *b, *e, *p;
    char q[104];
    mdc__num r;
    mdc_status st;
    if (is_int_type(type)) {
        int64_t v;
        st = asc_int(P, type, &v);
        *x = (double)v;
        return st;
    }
    st = asc_token(P, &b, &e);
    if (st != MDC_OK) return st;
    p = b;
    r = mdc__parse_double(&p, e, x);
    if (r == MDC__NUM_OK && p != e) r = MDC__NUM_SYNTAX;
    /* a NaN in a property nobody reads is no reason to refuse the file */
    if (r != MDC__NUM_OK && (coordinate || r == MDC__NUM_SYNTAX))
        return ply_fail(P, mdc__num_status(r), P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                        "%s is not %s number (element '%s')", mdc__quote(q, b, e),
                        r == MDC__NUM_SYNTAX ? "a" : "a finite", P->cur->name);
    return MDC_OK;
}

static mdc_status asc_elem(ply *P, const ply_elem *el, const ply_prop *props)
{
    mdc__soup *s = P->s;
    mdc_status st;
    P->cur = el;
    for (uint64_t r = 0; r < el->count; ++r) {
        uint32_t label = MDC_MESH_NONE;
        size_t first_tri = s->nf;
        P->rec = r;
        for (size_t k = 0; k < el->n; ++k) {
            const ply_prop *pp = &props[k];
            if (!pp->count_type) {
                double x;
                st = asc_value(P, pp->type, pp->role >= ROLE_X && pp->role <= ROLE_Z, &x);
                if (st != MDC_OK) return st;
                if (pp->role >= ROLE_X && pp->role <= ROLE_Z) s->pos[3 * r + (pp->role - ROLE_X)] = x;
                else if (pp->role == ROLE_LABEL)
                    label = x >= 0 && x < (double)MDC_MESH_NONE ? (uint32_t)x : MDC_MESH_NONE;
            } else {
                int64_t c;
                uint64_t n;
                st = asc_int(P, pp->count_type, &c);
                if (st != MDC_OK) return st;
                if (c < 0)
                    return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                    "negative list length %lld", (long long)c);
                n = (uint64_t)c;
                if (pp->role != ROLE_INDICES) {
                    uint64_t left = mdc__liner_remaining(&P->lr);
                    if (P->lr.tp) left += (uint64_t)(P->lr.te - P->lr.tp);
                    if (n * 2 > left)
                        return ply_fail(P, MDC_ERROR_TRUNCATED, P->lr.line, MDC_DIAG_NONE,
                                        MDC_DIAG_NONE, "a list of %llu values runs past the end",
                                        (unsigned long long)n);
                    for (uint64_t i = 0; i < n; ++i) {
                        double x;
                        st = asc_value(P, pp->type, 0, &x);
                        if (st != MDC_OK) return st;
                    }
                    continue;
                }
                if (n < 3)
                    return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, s->nf,
                                    "face %llu has %llu vertices; at least 3 needed",
                                    (unsigned long long)r, (unsigned long long)n);
                if (n > P->pr->max_polygon_vertices)
                    return ply_fail(P, MDC_ERROR_LIMIT_EXCEEDED, P->lr.line, MDC_DIAG_NONE, s->nf,
                                    "face %llu has %llu vertices, more than max_polygon_vertices (%u)",
                                    (unsigned long long)r, (unsigned long long)n,
                                    (unsigned)P->pr->max_polygon_vertices);
                st = emit_tris(P, n, el->count - r - 1);
                if (st != MDC_OK) return st;
                {
                    uint32_t a = 0, b = 0;
                    for (uint64_t i = 0; i < n; ++i) {
                        int64_t v;
                        st = asc_int(P, pp->type, &v);
                        if (st != MDC_OK) return st;
                        if (v < 0 || (uint64_t)v >= P->nv)
                            return ply_fail(P, MDC_ERROR_INDEX_OUT_OF_RANGE, P->lr.line, MDC_DIAG_NONE,
                                            s->nf, "face %llu uses vertex %lld but there are %llu",
                                            (unsigned long long)r, (long long)v,
                                            (unsigned long long)P->nv);
                        if (i == 0) {
                            a = (uint32_t)v;
                        } else if (i == 1) {
                            b = (uint32_t)v;
                        } else {
                            uint32_t *t = s->tri + 3 * s->nf++;
                            t[0] = a;
                            t[1] = b;
                            t[2] = (uint32_t)v;
                            b = (uint32_t)v;
                        }
                    }
                }
            }
        }
        if (s->want_labels && el->kind == KIND_FACE)
            for (size_t t = first_tri; t < s->nf; ++t) s->labels[t] = label;
    }
    return MDC_OK;
}

/* ---- reader ------------------------------------------------------------------ */

static mdc_status ply_read(ply *P)
{
    mdc_status st = ply_header(P);
    const ply_elem *els;
    const ply_prop *props;
    size_t ne;
    if (st != MDC_OK) return st;
    P->s->format = P->enc == ENC_ASCII ? MDC_FORMAT_PLY_ASCII
                   : P->enc == ENC_LE  ? MDC_FORMAT_PLY_BINARY_LE
                                       : MDC_FORMAT_PLY_BINARY_BE;
    if (!mdc__soup_grow_v(P->al, P->s, (size_t)P->nv, (size_t)P->nv) ||
        (P->nf && !mdc__soup_grow_f(P->al, P->s, (size_t)P->nf, (size_t)P->nf)))
        return ply_fail(P, MDC_ERROR_OUT_OF_MEMORY, MDC_DIAG_NONE, MDC_DIAG_NONE, MDC_DIAG_NONE,
                        "out of memory for the mesh");
    P->s->nv = (size_t)P->nv;
    els = (const ply_elem *)(const void *)P->elems.data;
    props = (const ply_prop *)(const void *)P->props.data;
    ne = P->elems.size / sizeof(ply_elem);
    if (P->enc != ENC_ASCII) P->in->p = (const unsigned char *)P->lr.b; /* just after end_header */
    for (size_t i = 0; i < ne; ++i) {
        if (els[i].n == 0) continue; /* records without properties hold no bytes */
        st = P->enc == ENC_ASCII ? asc_elem(P, &els[i], props + els[i].first)
                                 : bin_elem(P, &els[i], props + els[i].first);
        if (st != MDC_OK) return st;
    }
    /* data beyond what the header declares means the counts lie */
    if (P->enc == ENC_ASCII) {
        const char *b, *e;
        char q[104];
        int r = mdc__liner_token(&P->lr, 0, &b, &e, &st);
        if (r < 0) return mdc__in_fail(P->in, st, P->lr.line + 1, P->lr.max_line, P->diag);
        if (r > 0)
            return ply_fail(P, MDC_ERROR_PARSE, P->lr.line, MDC_DIAG_NONE, MDC_DIAG_NONE,
                            "unexpected %s after the last element the header declares",
                            mdc__quote(q, b, e));
    } else {
        mdc__in *in = P->in;
        for (;;) {
            if (in->p == in->end) {
                st = mdc__in_fill(in, 1);
                if (st != MDC_OK) return mdc__in_fail(in, st, MDC_DIAG_NONE, 0, P->diag);
                if (in->p == in->end) break;
            }
            for (; in->p < in->end; ++in->p) {
                unsigned char c = *in->p;
                if (c != 0 && c != '\n' && c != '\r' && c != ' ' && c != '\t')
                    return ply_fail(P, MDC_ERROR_PARSE, MDC_DIAG_NONE, mdc__in_offset(in, in->p),
                                    MDC_DIAG_NONE,
                                    "%llu bytes follow the last element the header declares",
                                    (unsigned long long)mdc__in_remaining(in));
            }
        }
    }
    return MDC_OK;
}

mdc_status mdc__read_ply_in(const mdc__alloc *al, const mdc_mesh_params *params, mdc__in *in,
                            mdc__soup *out, mdc_diag *diag)
{
    ply P;
    mdc_status st;
    memset(&P, 0, sizeof P);
    P.al = al;
    P.pr = params;
    P.in = in;
    P.s = out;
    P.diag = diag;
    mdc__liner_init(&P.lr, in, params->max_line_length);
    P.lr.comment = MDC__COMMENT_PLY; /* in the header */
    out->format = MDC_FORMAT_PLY;
    st = ply_read(&P);
    mdc__buf_free(al, &P.props);
    mdc__buf_free(al, &P.elems);
    if (st != MDC_OK) mdc__soup_free(al, out);
    return st;
}

/* ---- writer ------------------------------------------------------------------ */

static void put_bits(unsigned char *p, uint64_t u, int size, int be)
{
    for (int i = 0; i < size; ++i) {
        int shift = be ? 8 * (size - 1 - i) : 8 * i;
        p[i] = (unsigned char)(u >> shift);
    }
}

mdc_status mdc__write_ply(const mdc_mesh *m, mdc_format format, const uint32_t *labels,
                          const mdc__wopts *w, mdc__out *o, mdc_diag *diag)
{
    const int ascii = format == MDC_FORMAT_PLY_ASCII, be = format == MDC_FORMAT_PLY_BINARY_BE;
    (void)diag;
    mdc__out_str(o, "ply\nformat ");
    mdc__out_str(o, ascii ? "ascii" : be ? "binary_big_endian" : "binary_little_endian");
    mdc__out_str(o, " 1.0\ncomment libmeshdecomp " MDC_VERSION_STRING "\nelement vertex ");
    mdc__out_uint(o, m->nv);
    mdc__out_str(o, "\nproperty double x\nproperty double y\nproperty double z\nelement face ");
    mdc__out_uint(o, m->nf);
    mdc__out_str(o, "\nproperty list uchar uint vertex_indices\n");
    if (labels)
        mdc__out_str(o, "property uint label\nproperty uchar red\nproperty uchar green\n"
                        "property uchar blue\n");
    mdc__out_str(o, "end_header\n");
    for (size_t v = 0; v < m->nv; ++v) {
        unsigned char rec[3 * 32 + 4];
        size_t n = 0;
        for (int k = 0; k < 3; ++k) {
            double x = m->pos[3 * v + k];
            if (ascii) {
                if (k) rec[n++] = ' ';
                n += mdc__format_double((char *)rec + n, x, w->precision);
            } else {
                uint64_t u;
                memcpy(&u, &x, sizeof u);
                put_bits(rec + n, u, 8, be);
                n += 8;
            }
        }
        if (ascii) rec[n++] = '\n';
        mdc__out_put(o, rec, n);
    }
    for (size_t f = 0; f < m->nf; ++f) {
        unsigned char rec[8 * 12 + 8], rgb[3];
        size_t n = 0;
        if (ascii) {
            rec[n++] = '3';
            for (int k = 0; k < 3; ++k) {
                rec[n++] = ' ';
                n += mdc__format_uint((char *)rec + n, m->tri[3 * f + k]);
            }
            if (labels) {
                mdc__label_color(labels[f], rgb);
                rec[n++] = ' ';
                n += mdc__format_uint((char *)rec + n, labels[f]);
                for (int k = 0; k < 3; ++k) {
                    rec[n++] = ' ';
                    n += mdc__format_uint((char *)rec + n, rgb[k]);
                }
            }
            rec[n++] = '\n';
        } else {
            rec[n++] = 3;
            for (int k = 0; k < 3; ++k) {
                put_bits(rec + n, m->tri[3 * f + k], 4, be);
                n += 4;
            }
            if (labels) {
                mdc__label_color(labels[f], rgb);
                put_bits(rec + n, labels[f], 4, be);
                n += 4;
                memcpy(rec + n, rgb, 3);
                n += 3;
            }
        }
        mdc__out_put(o, rec, n);
    }
    return MDC_OK;
}
