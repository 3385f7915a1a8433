/* Mesh files in and out: the byte source every reader pulls from (a memory
 * buffer, or a file read in chunks so that a big file is never held whole),
 * lines and tokens on top of it, locale-independent numbers, the polygon
 * soup a reader produces, the readers and writers of each format, and the
 * label palette. Readers take untrusted input: every count is checked
 * against the bytes present and the limits before it drives an allocation. */
#ifndef MDC_IO_H
#define MDC_IO_H

#include "internal.h"
#include "mesh.h"

#include <float.h>
#include <stdio.h>

/* ---- byte source ----------------------------------------------------------- */

/* The unread bytes available now are [p, end). Memory input has them all at
 * once; file input keeps a window of at most `cap` bytes that mdc__in_fill
 * and mdc__in_lines slide forward. Pointers into the window stay valid until
 * the next call that may refill it. */
typedef struct mdc__in {
    const mdc__alloc *al;
    const unsigned char *p;    /* next unread byte */
    const unsigned char *end;  /* end of the bytes available now */
    const unsigned char *base; /* window start; input offset base_off */
    uint64_t base_off;
    uint64_t total;            /* bytes in the whole input */
    FILE *f;                   /* NULL: memory input */
    unsigned char *buf;        /* file input: the window's storage */
    size_t cap;
    int eof;                   /* nothing lies beyond end */
    /* Classic Mac text (mdc__in_text_begin): every '\r' enters the window
     * as '\n'. A memory source is then copied through a window as a file
     * is, from [src, src_end). */
    int cr;
    const unsigned char *src, *src_end;
} mdc__in;

/* The window of file input: big enough that reads are few, small beside
 * the arrays of any mesh worth streaming. It grows only for longer lines. */
#define MDC__IN_CHUNK ((size_t)1 << 20)

void mdc__in_memory(mdc__in *in, const mdc__alloc *al, const void *data, size_t size);
/* `total` is the file's size (the position of f must be 0). The window is
 * allocated on the first fill. */
void mdc__in_file(mdc__in *in, const mdc__alloc *al, FILE *f, uint64_t total);
void mdc__in_release(mdc__in *in);


/* Makes at least `want` bytes available at p unless the input ends first.
 * Returns MDC_OK (check end - p), MDC_ERROR_IO or MDC_ERROR_OUT_OF_MEMORY. */
mdc_status mdc__in_fill(mdc__in *in, size_t want);

/* Gives a block [*b, *e) of whole lines starting at p: it ends just after a
 * '\n', or at the end of the input (the last line may lack its '\n'). An
 * empty block means the input is exhausted. A line longer than max_line
 * bytes (without its '\n') gives MDC_ERROR_LIMIT_EXCEEDED; the caller
 * advances p past what it consumed. */
mdc_status mdc__in_lines(mdc__in *in, size_t max_line, const char **b, const char **e);

/* As mdc__in_lines, with two options of text formats. `comment` (0 for
 * none): a line whose first byte that is not a blank (or a BOM at offset
 * 0) is `comment` is a comment line, and one longer than max_line is
 * skipped instead of refused, however long; *skipped counts the lines so
 * skipped (it may be NULL when comment is 0). `join`: a line ending in a
 * backslash (blanks may follow it) continues on the next line, so a block
 * never ends between the two. */
#define MDC__COMMENT_PLY '\001' /* `comment`: lines of the PLY words comment, obj_info */
mdc_status mdc__in_lines_ex(mdc__in *in, size_t max_line, char comment, int join,
                            const char **b, const char **e, uint64_t *skipped);

/* Text readers call this before the first line: when the first line end
 * of the input is a lone '\r' (classic Mac OS), every '\r' reads as '\n'
 * from here on (a "\r\n" later in such a file gives an empty line more).
 * It looks only as far as the window reaches (1 MiB of a file).
 * mdc__in_text_end frees what the switch allocated; call it on every way
 * out once begin has returned. MDC_OK, MDC_ERROR_IO or
 * MDC_ERROR_OUT_OF_MEMORY. */
mdc_status mdc__in_text_begin(mdc__in *in);
void mdc__in_text_end(mdc__in *in);

/* Reports a status that mdc__in_fill or mdc__in_lines returned: at `line`
 * of a text, or (line MDC_DIAG_NONE) at the offset the window reached. */
mdc_status mdc__in_fail(const mdc__in *in, mdc_status st, uint64_t line, size_t max_line,
                       mdc_diag *diag);

static inline uint64_t mdc__in_offset(const mdc__in *in, const void *ptr)
{
    return in->base_off + (uint64_t)((const unsigned char *)ptr - in->base);
}
/* Bytes from p to the end of the input, including those not read yet. */
static inline uint64_t mdc__in_remaining(const mdc__in *in)
{
    uint64_t at = mdc__in_offset(in, in->p);
    return at < in->total ? in->total - at : 0;
}

/* ---- lines and tokens ------------------------------------------------------ */

/* Line by line over a source: a UTF-8 BOM at offset 0 is skipped, '\n' ends
 * a line and a '\r' before it is dropped. */
typedef struct mdc__liner {
    mdc__in *in;
    const char *b, *e; /* rest of the current block */
    uint64_t line;     /* 1-based number of the line last returned */
    size_t max_line;
    char comment;        /* 0, the comment character, or MDC__COMMENT_PLY:
                          * comment lines are exempt from max_line
                          * (mdc__in_lines_ex) */
    const char *tp, *te; /* tokens: rest of the current line */
} mdc__liner;

void mdc__liner_init(mdc__liner *lr, mdc__in *in, size_t max_line);
/* Next line in [*ls, *le) (no '\n', no final '\r'). Returns 1, or 0 at the
 * end of the input, or -1 with *st set (position: lr->line + 1). */
int mdc__liner_next(mdc__liner *lr, const char **ls, const char **le, mdc_status *st);
/* Bytes from the current position of the liner to the end of the input. */
static inline uint64_t mdc__liner_remaining(const mdc__liner *lr)
{
    uint64_t at = lr->b ? mdc__in_offset(lr->in, lr->b) : mdc__in_offset(lr->in, lr->in->p);
    return at < lr->in->total ? lr->in->total - at : 0;
}
/* Next white-space separated token, crossing lines; `comment` (e.g. '#',
 * or 0 for none) ends a line early. Returns 1 with the token in [*tb, *te)
 * and lr->line its line, 0 at the end, -1 with *st set. */
int mdc__liner_token(mdc__liner *lr, char comment, const char **tb, const char **te,
                     mdc_status *st);

/* 1 for the blanks within a line: space, \t, \r, \v, \f. */
extern const unsigned char mdc__blank[256];
static inline int mdc__is_blank(int c) { return mdc__blank[(unsigned char)c]; }
static inline const char *mdc__skip_blanks(const char *p, const char *e)
{
    while (p < e && mdc__is_blank((unsigned char)*p)) ++p;
    return p;
}
static inline const char *mdc__token_end(const char *p, const char *e)
{
    while (p < e && !mdc__is_blank((unsigned char)*p) && *p != '\n') ++p;
    return p;
}
/* 1 when [b, e) equals `word`, ignoring ASCII case. */
int mdc__token_is(const char *b, const char *e, const char *word);

/* Prints up to 24 bytes of [b, e) into out (104 bytes) for a message,
 * escaping what is not printable ASCII. */
const char *mdc__quote(char *out, const char *b, const char *e);

/* ---- numbers --------------------------------------------------------------- */

typedef enum mdc__num {
    MDC__NUM_OK = 0,
    MDC__NUM_SYNTAX,    /* not a number */
    MDC__NUM_NONFINITE, /* "nan", "inf", "infinity" */
    MDC__NUM_OVERFLOW   /* a number beyond the type's range */
} mdc__num;

/* Parses a decimal floating-point number at *p (not past end): optional
 * sign, digits with an optional '.', optional exponent. Independent of the
 * locale. Exact (correctly rounded) for up to 15 significant digits and a
 * decimal exponent within +-22, within one ulp otherwise. Hex floats, NaN
 * and infinities are refused. On MDC__NUM_OK *p is moved past the number;
 * the caller checks what follows. mdc__parse_double is the whole parser;
 * the inline form handles the common short numbers itself. */
mdc__num mdc__parse_double_full(const char **p, const char *end, double *out);

extern const double mdc__exact_pow10[23];

static inline mdc__num mdc__parse_double(const char **pp, const char *end, double *out)
{
#if FLT_EVAL_METHOD == 0
    const char *p = *pp, *ds;
    uint64_t m = 0;
    int neg = 0;
    ptrdiff_t nd, frac = 0;
    double v;
    if (p < end && (*p == '-' || *p == '+')) {
        neg = *p == '-';
        ++p;
    }
    ds = p;
    while (p < end && (unsigned)(*p - '0') < 10) m = m * 10 + (unsigned)(*p++ - '0');
    nd = p - ds;
    if (p < end && *p == '.') {
        const char *fs = ++p;
        while (p < end && (unsigned)(*p - '0') < 10) m = m * 10 + (unsigned)(*p++ - '0');
        frac = p - fs;
        nd += frac;
    }
    /* up to 15 digits (leading zeros included) and no exponent: one exact
     * division by an exact power of ten, so the result is correctly
     * rounded; anything else goes to the full parser */
    if (nd > 0 && nd <= 15 && frac <= 22 && (p == end || (*p != 'e' && *p != 'E'))) {
        v = (double)m;
        if (frac) v /= mdc__exact_pow10[frac];
        *out = neg ? -v : v;
        *pp = p;
        return MDC__NUM_OK;
    }
#endif
    return mdc__parse_double_full(pp, end, out);
}
/* Optional sign then decimal digits; MDC__NUM_OVERFLOW beyond int64. */
mdc__num mdc__parse_int64(const char **p, const char *end, int64_t *out);
/* Decimal digits (an optional '+'); MDC__NUM_OVERFLOW beyond uint64. */
mdc__num mdc__parse_uint64(const char **p, const char *end, uint64_t *out);

/* Writes v with `precision` (1..17) significant digits in the shortest of
 * fixed and exponent notation, as printf's %.*g does in the C locale but
 * whatever the locale; trailing zeros dropped. v must be finite. out needs
 * 32 bytes; returns the length (no NUL is written). */
size_t mdc__format_double(char *out, double v, int precision);
/* Decimal digits of v into out (20 bytes); returns the length. */
size_t mdc__format_uint(char *out, uint64_t v);

/* ---- what a reader produces ------------------------------------------------ */

typedef struct mdc__soup {
    double *pos; /* 3 * nv */
    size_t nv, cap_v;
    uint32_t *tri; /* 3 * nf, after fan triangulation */
    size_t nf, cap_f;
    /* When want_labels is set, readers that know per-face labels (OBJ
     * "g component_K" groups, PLY's face "label" property) fill one per
     * triangle, MDC_MESH_NONE where there is none. */
    int want_labels;
    uint32_t *labels;
    mdc_format format; /* what was actually read (PLY and STL encodings) */
    unsigned char hinted_v, hinted_f; /* the last growth followed a hint */
    /* A warning of a read that succeeded (empty: none), which
     * mdc_mesh_read_file and _memory put in diag with status MDC_OK. */
    uint64_t warn_line;
    char warn[MDC_DIAG_MESSAGE_SIZE];
} mdc__soup;

/* Sets the soup's warning (the first one given is kept). */
void mdc__soup_warn(mdc__soup *s, uint64_t line, const char *fmt, ...) MDC__PRINTF(3, 4);

void mdc__soup_free(const mdc__alloc *al, mdc__soup *s);
/* Room for `need` vertices (triangles) in all. `hint` is an estimate of
 * the final count (0 when there is none) that keeps the last growth step
 * from overshooting; growth is otherwise by 1.5x. Return 0 on failure. */
int mdc__soup_grow_v(const mdc__alloc *al, mdc__soup *s, size_t need, size_t hint);
int mdc__soup_grow_f(const mdc__alloc *al, mdc__soup *s, size_t need, size_t hint);
/* Gives back unused capacity (a failing realloc is harmless here). */
void mdc__soup_shrink(const mdc__alloc *al, mdc__soup *s);

/* ---- readers --------------------------------------------------------------- */
/* Each reader fills *out (zeroed by the caller, want_labels as wished) from
 * a source; `params` is complete (mdc__mesh_params_resolve). On failure the
 * soup's arrays are freed and diag says where. The _in forms read from any
 * source; the others read a memory buffer, for the fuzz targets. */

mdc_status mdc__read_obj_in(const mdc__alloc *al, const mdc_mesh_params *params, mdc__in *in,
                            mdc__soup *out, mdc_diag *diag);
mdc_status mdc__read_off_in(const mdc__alloc *al, const mdc_mesh_params *params, mdc__in *in,
                            mdc__soup *out, mdc_diag *diag);
mdc_status mdc__read_ply_in(const mdc__alloc *al, const mdc_mesh_params *params, mdc__in *in,
                            mdc__soup *out, mdc_diag *diag);
/* `format`: MDC_FORMAT_STL decides by the content; _ASCII or _BINARY insist. */
mdc_status mdc__read_stl_in(const mdc__alloc *al, const mdc_mesh_params *params, mdc__in *in,
                            mdc_format format, mdc__soup *out, mdc_diag *diag);

mdc_status mdc__read_obj(const mdc__alloc *al, const mdc_mesh_params *params,
                         const unsigned char *data, size_t size, mdc__soup *out, mdc_diag *diag);
mdc_status mdc__read_off(const mdc__alloc *al, const mdc_mesh_params *params,
                         const unsigned char *data, size_t size, mdc__soup *out, mdc_diag *diag);
mdc_status mdc__read_ply(const mdc__alloc *al, const mdc_mesh_params *params,
                         const unsigned char *data, size_t size, mdc__soup *out, mdc_diag *diag);
mdc_status mdc__read_stl(const mdc__alloc *al, const mdc_mesh_params *params,
                         const unsigned char *data, size_t size, mdc__soup *out, mdc_diag *diag);

/* Reads a source in `format` (AUTO sniffs the bytes at in->p). */
mdc_status mdc__read_soup(const mdc__alloc *al, const mdc_mesh_params *params, mdc__in *in,
                          mdc_format format, mdc__soup *out, mdc_diag *diag);
/* Opens a file and reads it into a soup, the format chosen as
 * mdc_mesh_read_file does. Used by mdc_mesh_read_file and the benchmark. */
mdc_status mdc__read_file_soup(const mdc__alloc *al, const mdc_mesh_params *params,
                               const char *path, mdc_format format, mdc__soup *out,
                               mdc_diag *diag);

/* Static text for an errno value of fopen (C11 knows no thread-safe
 * strerror). */
const char *mdc__errno_text(int e);

/* Sniffs `avail` bytes at the start of an input of `total` bytes. */
mdc_format mdc__sniff(const unsigned char *data, size_t avail, uint64_t total);

/* 1 for [ST][C][N][4][n]OFF, the header keywords of the OFF family. */
int mdc__is_off_keyword(const char *b, const char *e);

/* 1 when the first bytes (up to 1 KiB) hold no control character other
 * than white space: how a "solid" header tells ASCII from binary STL. */
int mdc__looks_textual(const unsigned char *data, size_t size);

/* The status a reader reports for a number that did not parse. */
mdc_status mdc__num_status(mdc__num n);

/* ---- writers --------------------------------------------------------------- */

/* A buffered sink. Writers put bytes and check `failed` at the end. */
typedef struct mdc__out {
    const mdc__alloc *al;
    unsigned char *buf;
    size_t n, cap;
    mdc_write_fn fn;
    void *user;
    int failed; /* the sink refused a write */
} mdc__out;

#define MDC__OUT_CAP ((size_t)1 << 16)

/* 0 when the buffer cannot be allocated. */
int mdc__out_init(mdc__out *o, const mdc__alloc *al, mdc_write_fn fn, void *user);
void mdc__out_put(mdc__out *o, const void *data, size_t n);
static inline void mdc__out_str(mdc__out *o, const char *s)
{
    size_t n = 0;
    while (s[n]) ++n;
    mdc__out_put(o, s, n);
}
void mdc__out_double(mdc__out *o, double v, int precision);
void mdc__out_uint(mdc__out *o, uint64_t v);
/* Frees the buffer without writing what it holds (a writer failed). */
void mdc__out_abandon(mdc__out *o);
/* Flushes and frees; returns MDC_OK or MDC_ERROR_IO (diag filled). */
mdc_status mdc__out_finish(mdc__out *o, mdc_diag *diag);

/* Resolved writer settings. */
typedef struct mdc__wopts {
    int groups;
    int precision; /* 1..17 */
    int up_axis;   /* glTF: the input axis that is up (0 x, 1 y, 2 z); checked by the writer */
} mdc__wopts;

mdc_status mdc__write_obj(const mdc_mesh *m, const uint32_t *labels, const mdc__wopts *w,
                          mdc__out *o, mdc_diag *diag);
mdc_status mdc__write_off(const mdc_mesh *m, const uint32_t *labels, const mdc__wopts *w,
                          mdc__out *o, mdc_diag *diag);
mdc_status mdc__write_ply(const mdc_mesh *m, mdc_format format, const uint32_t *labels,
                          const mdc__wopts *w, mdc__out *o, mdc_diag *diag);
mdc_status mdc__write_stl(const mdc_mesh *m, mdc_format format, const mdc__wopts *w,
                          mdc__out *o, mdc_diag *diag);
/* GLB or GLTF (src/io_gltf.c). */
mdc_status mdc__write_gltf(const mdc_mesh *m, mdc_format format, const uint32_t *labels,
                           const mdc__wopts *w, mdc__out *o, mdc_diag *diag);

/* The colour of a label in every writer and in the renderer: sRGB, vivid,
 * consecutive labels far apart; MDC_MESH_NONE gets a neutral grey. */
void mdc__label_color(uint32_t label, unsigned char rgb[3]);

#endif /* MDC_IO_H */
