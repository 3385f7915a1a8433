/* glTF 2.0: the writer of binary .glb files and of text .gltf files whose
 * buffer is embedded as a base64 data URI. With labels, every label is a
 * node of its own (component_K) with its own mesh and material, under one
 * parent node, so that an editor or an engine can move, hide or replace one
 * part; the skeleton is written as LINES primitives. glTF is only written:
 * the library reads no glTF.
 *
 * Based on: The Khronos Group, "glTF 2.0 Specification", version 2.0.1,
 * 2021 (accessors, buffer views, the GLB container, data URIs). */
#include "decomp.h"
#include "io.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

enum {
    GL_UNSIGNED_SHORT = 5123,
    GL_UNSIGNED_INT = 5125,
    GL_FLOAT = 5126,
    GL_ARRAY_BUFFER = 34962,
    GL_ELEMENT_ARRAY_BUFFER = 34963
};

/* Largest magnitude that rounds to a finite float. */
#define F32_LIMIT 0x1.ffffffp127

/* ---- JSON text in memory ------------------------------------------------------- */

typedef struct jtext {
    const mdc__alloc *al;
    mdc__buf b;
    int failed;
} jtext;

static void jput(jtext *j, const char *s, size_t n)
{
    if (!j->failed && !mdc__buf_append(j->al, &j->b, s, n)) j->failed = 1;
}
static void js(jtext *j, const char *s) { jput(j, s, strlen(s)); }
static void ju(jtext *j, uint64_t v)
{
    char t[20];
    jput(j, t, mdc__format_uint(t, v));
}
/* Extras (area, bounding box) follow mdc_write_params.precision. */
static void jdp(jtext *j, double v, int precision)
{
    char t[32];
    jput(j, t, mdc__format_double(t, v, precision));
}
static void jvec(jtext *j, const double *v, int precision)
{
    js(j, "[");
    for (int k = 0; k < 3; ++k) {
        if (k) js(j, ",");
        jdp(j, v[k], precision);
    }
    js(j, "]");
}

/* ---- buffer views and accessors ------------------------------------------------ */

/* One accessor per buffer view, each view 4-byte aligned and tightly
 * packed: no strides, no interleaving, nothing for a reader to guess. */
typedef struct view {
    uint64_t offset, length;
    uint64_t count;   /* elements */
    int ctype;        /* GL_FLOAT, GL_UNSIGNED_SHORT, GL_UNSIGNED_INT */
    int vec3;         /* VEC3 or SCALAR */
    int target;
    int minmax;       /* write min and max (positions) */
    float min[3], max[3];
} view;

static uint64_t pad4(uint64_t n) { return (n + 3) & ~(uint64_t)3; }

/* Appends a view of count elements at *end and moves *end past it. */
static void add_view(view *v, uint64_t *end, uint64_t count, int ctype, int vec3, int target)
{
    uint64_t esize = ctype == GL_UNSIGNED_SHORT ? 2 : 4;
    memset(v, 0, sizeof *v);
    v->offset = *end;
    v->count = count;
    v->ctype = ctype;
    v->vec3 = vec3;
    v->target = target;
    v->length = count * esize * (vec3 ? 3 : 1);
    *end = pad4(*end + v->length);
}

static void json_views(jtext *j, const view *v, size_t n)
{
    js(j, ",\"accessors\":[");
    for (size_t i = 0; i < n; ++i) {
        js(j, i ? ",{\"bufferView\":" : "{\"bufferView\":");
        ju(j, i);
        js(j, ",\"componentType\":");
        ju(j, (uint64_t)v[i].ctype);
        js(j, ",\"count\":");
        ju(j, v[i].count);
        js(j, v[i].vec3 ? ",\"type\":\"VEC3\"" : ",\"type\":\"SCALAR\"");
        if (v[i].minmax) {
            /* 17 digits: every double, and so every float, reads back
             * exactly, which min and max need (validators compare them
             * with the data bit for bit) */
            double lo[3], hi[3];
            for (int k = 0; k < 3; ++k) {
                lo[k] = v[i].min[k];
                hi[k] = v[i].max[k];
            }
            js(j, ",\"min\":");
            jvec(j, lo, 17);
            js(j, ",\"max\":");
            jvec(j, hi, 17);
        }
        js(j, "}");
    }
    js(j, "],\"bufferViews\":[");
    for (size_t i = 0; i < n; ++i) {
        js(j, i ? ",{\"buffer\":0,\"byteOffset\":" : "{\"buffer\":0,\"byteOffset\":");
        ju(j, v[i].offset);
        js(j, ",\"byteLength\":");
        ju(j, v[i].length);
        js(j, ",\"target\":");
        ju(j, (uint64_t)v[i].target);
        js(j, "}");
    }
    js(j, "]");
}

/* The root node's rotation turns the input's up axis to +Y, glTF's up, so
 * that the accessors keep the coordinates exactly as read. */
static void json_up(jtext *j, int up_axis)
{
    if (up_axis == 0) js(j, ",\"rotation\":[0,0,0.70710678118654757,0.70710678118654757]");
    if (up_axis == 2) js(j, ",\"rotation\":[-0.70710678118654757,0,0,0.70710678118654757]");
}

static const char *const up_name[3] = {"x", "y", "z"};

/* ---- binary data ------------------------------------------------------------------ */

/* The binary chunk as it is produced, raw (.glb) or base64 (.gltf). */
typedef struct bin {
    mdc__out *o;
    int base64;
    size_t n;
    uint64_t total;
    unsigned char buf[3 * 1024];
} bin;

static void bin_flush(bin *b, int last)
{
    static const char digits[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    char text[4 * 1024];
    size_t n = b->n, k = 0, i = 0;
    if (!b->base64) {
        mdc__out_put(b->o, b->buf, n);
        b->n = 0;
        return;
    }
    for (; i + 3 <= n; i += 3) {
        uint32_t w = (uint32_t)b->buf[i] << 16 | (uint32_t)b->buf[i + 1] << 8 | b->buf[i + 2];
        text[k++] = digits[w >> 18];
        text[k++] = digits[(w >> 12) & 63];
        text[k++] = digits[(w >> 6) & 63];
        text[k++] = digits[w & 63];
    }
    if (last && i < n) {
        uint32_t w = (uint32_t)b->buf[i] << 16 | (i + 1 < n ? (uint32_t)b->buf[i + 1] << 8 : 0);
        text[k++] = digits[w >> 18];
        text[k++] = digits[(w >> 12) & 63];
        text[k++] = i + 1 < n ? digits[(w >> 6) & 63] : '=';
        text[k++] = '=';
        i = n;
    }
    mdc__out_put(b->o, text, k);
    /* keep the bytes that do not fill a group of three for the next call */
    memmove(b->buf, b->buf + i, n - i);
    b->n = n - i;
}

static void bin_put(bin *b, const void *data, size_t n)
{
    const unsigned char *s = (const unsigned char *)data;
    b->total += n;
    while (n) {
        size_t k = sizeof b->buf - b->n;
        if (k > n) k = n;
        memcpy(b->buf + b->n, s, k);
        b->n += k;
        s += k;
        n -= k;
        if (b->n == sizeof b->buf) bin_flush(b, 0);
    }
}

static void put_le32(unsigned char *p, uint32_t u)
{
    p[0] = (unsigned char)u;
    p[1] = (unsigned char)(u >> 8);
    p[2] = (unsigned char)(u >> 16);
    p[3] = (unsigned char)(u >> 24);
}

static void bin_u32(bin *b, uint32_t u)
{
    unsigned char t[4];
    put_le32(t, u);
    bin_put(b, t, 4);
}

static void bin_f32(bin *b, float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    bin_u32(b, u);
}

static void bin_index(bin *b, uint32_t i, int wide)
{
    unsigned char t[2];
    if (wide) {
        bin_u32(b, i);
        return;
    }
    t[0] = (unsigned char)i;
    t[1] = (unsigned char)(i >> 8);
    bin_put(b, t, 2);
}

static void bin_align(bin *b)
{
    static const unsigned char zero[3] = {0, 0, 0};
    bin_put(b, zero, (size_t)(pad4(b->total) - b->total));
}

/* ---- the file around the JSON and the binary chunk ----------------------------- */

typedef void (*emit_fn)(void *user, bin *b);

/* Writes the JSON (complete but for the buffers and the closing brace) and
 * the binary data of bin_length bytes that emit produces. */
static mdc_status finish(jtext *j, int glb, uint64_t bin_length, emit_fn emit, void *user,
                         mdc__out *o, mdc_diag *diag)
{
    bin b;
    if (bin_length) {
        js(j, ",\"buffers\":[{\"byteLength\":");
        ju(j, bin_length);
        if (!glb) js(j, ",\"uri\":\"data:application/octet-stream;base64,");
    }
    if (glb) {
        js(j, bin_length ? "}]}" : "}");
        jput(j, "   ", (4 - j->b.size % 4) % 4); /* the JSON chunk is padded with spaces */
    }
    if (j->failed) return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory for the glTF JSON");
    if (glb) {
        unsigned char head[20];
        uint64_t total = 12 + 8 + (uint64_t)j->b.size + (bin_length ? 8 + bin_length : 0);
        if (total > UINT32_MAX)
            return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                    "the mesh needs %llu bytes, beyond the 4 GiB a .glb file can hold",
                                    (unsigned long long)total);
        memcpy(head, "glTF", 4);
        put_le32(head + 4, 2);
        put_le32(head + 8, (uint32_t)total);
        put_le32(head + 12, (uint32_t)j->b.size);
        memcpy(head + 16, "JSON", 4);
        mdc__out_put(o, head, sizeof head);
        mdc__out_put(o, j->b.data, j->b.size);
        if (!bin_length) return MDC_OK;
        put_le32(head, (uint32_t)bin_length);
        memcpy(head + 4, "BIN\0", 4);
        mdc__out_put(o, head, 8);
    } else {
        mdc__out_put(o, j->b.data, j->b.size);
    }
    memset(&b, 0, offsetof(bin, buf));
    b.o = o;
    b.base64 = !glb;
    if (bin_length) {
        emit(user, &b);
        bin_flush(&b, 1);
    }
    if (!glb) mdc__out_str(o, bin_length ? "\"}]}\n" : "}\n");
    return MDC_OK;
}

static void json_head(jtext *j)
{
    js(j, "{\"asset\":{\"version\":\"2.0\",\"generator\":\"libmeshdecomp " MDC_VERSION_STRING "\"}");
    js(j, ",\"scene\":0,\"scenes\":[{\"nodes\":[0]}]");
}

/* A material: `rgb` is the palette's sRGB colour, baseColorFactor wants
 * linear light. Not metallic, fairly rough, both sides lit (decomposed
 * meshes are often open, and a part's cut is open). */
static void json_material(jtext *j, const char *name, uint64_t number, int numbered,
                          const unsigned char rgb[3])
{
    js(j, "{\"name\":\"");
    js(j, name);
    if (numbered) ju(j, number);
    js(j, "\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[");
    for (int k = 0; k < 3; ++k) {
        double c = rgb[k] / 255.0, lin = c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
        char t[32];
        jput(j, t, mdc__format_double(t, lin, 9));
        js(j, ",");
    }
    js(j, "1],\"metallicFactor\":0,\"roughnessFactor\":0.8},\"doubleSided\":true}");
}

static void json_rgb(jtext *j, const unsigned char rgb[3])
{
    js(j, ",\"color\":[");
    for (int k = 0; k < 3; ++k) {
        if (k) js(j, ",");
        ju(j, rgb[k]);
    }
    js(j, "]");
}

/* ---- the mesh ---------------------------------------------------------------------- */

typedef struct group {
    uint32_t label;
    size_t first, count; /* its triangles: ord[first .. first + count) */
    size_t nv;           /* vertices they use */
    double area, lo[3], hi[3];
} group;

typedef struct mesh_job {
    const mdc_mesh *m;
    const uint32_t *ord;  /* triangles in group order; NULL: 0..nf-1 */
    group *g;
    size_t ng;
    uint32_t *owner, *local, *vlist; /* nv each */
    float *normal;                   /* 3 * nv */
    view *v;                         /* 3 per group */
} mesh_job;

static uint32_t tri_at(const mesh_job *mj, size_t i) { return mj->ord ? mj->ord[i] : (uint32_t)i; }

/* Numbers the vertices of group gi in order of first use (local[v], and
 * vlist the other way); returns how many. Pass 1 (layout) and pass 2
 * (bytes) both call it, so they agree. */
static size_t number_group(mesh_job *mj, size_t gi)
{
    const group *g = &mj->g[gi];
    size_t n = 0;
    for (size_t i = g->first; i < g->first + g->count; ++i) {
        const uint32_t *t = mj->m->tri + 3 * (size_t)tri_at(mj, i);
        for (int k = 0; k < 3; ++k)
            if (mj->owner[t[k]] != (uint32_t)gi) {
                mj->owner[t[k]] = (uint32_t)gi;
                mj->local[t[k]] = (uint32_t)n;
                mj->vlist[n++] = t[k];
            }
    }
    return n;
}

static void emit_mesh(void *user, bin *b)
{
    mesh_job *mj = (mesh_job *)user;
    const double *pos = mj->m->pos;
    for (size_t v = 0; v < mj->m->nv; ++v) mj->owner[v] = UINT32_MAX;
    for (size_t gi = 0; gi < mj->ng; ++gi) {
        const group *g = &mj->g[gi];
        size_t n = number_group(mj, gi);
        int wide = mj->v[3 * gi + 2].ctype == GL_UNSIGNED_INT;
        for (size_t i = 0; i < n; ++i)
            for (int k = 0; k < 3; ++k) bin_f32(b, (float)pos[3 * (size_t)mj->vlist[i] + k]);
        for (size_t i = 0; i < n; ++i)
            for (int k = 0; k < 3; ++k) bin_f32(b, mj->normal[3 * (size_t)mj->vlist[i] + k]);
        for (size_t i = g->first; i < g->first + g->count; ++i) {
            const uint32_t *t = mj->m->tri + 3 * (size_t)tri_at(mj, i);
            for (int k = 0; k < 3; ++k) bin_index(b, mj->local[t[k]], wide);
        }
        bin_align(b);
    }
}

/* Vertex normals: the sum of the (doubled) areas times the unit normals of
 * the triangles around each vertex, over the whole mesh, so that shading
 * runs on smoothly across a cut. A vertex whose triangles have no area
 * gets `up`, so that every normal is a unit vector as glTF requires. */
static void vertex_normals(const mdc_mesh *m, double *acc, float *out, int up_axis)
{
    memset(acc, 0, 3 * m->nv * sizeof *acc);
    for (size_t f = 0; f < m->nf; ++f) {
        const uint32_t *t = m->tri + 3 * f;
        const double *a = m->pos + 3 * (size_t)t[0], *b = m->pos + 3 * (size_t)t[1],
                     *c = m->pos + 3 * (size_t)t[2];
        double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < 3; ++i) acc[3 * (size_t)t[k] + i] += n[i];
    }
    for (size_t v = 0; v < m->nv; ++v) {
        double *n = acc + 3 * v, big = 0.0, len = 0.0;
        for (int i = 0; i < 3; ++i)
            if (fabs(n[i]) > big) big = fabs(n[i]);
        if (big > 0.0 && isfinite(big)) {
            for (int i = 0; i < 3; ++i) len += (n[i] / big) * (n[i] / big);
            len = sqrt(len) * big;
        }
        for (int i = 0; i < 3; ++i)
            out[3 * v + i] = len > 0.0 && isfinite(len) ? (float)(n[i] / len) : (float)(i == up_axis);
    }
}

/* Triangles stably by label: a least-significant-byte radix sort. */
static int sort_by_label(const mdc__alloc *al, const uint32_t *labels, size_t n, uint32_t **out)
{
    uint32_t *a = (uint32_t *)mdc__malloc_array(al, n, sizeof *a);
    uint32_t *b = (uint32_t *)mdc__malloc_array(al, n, sizeof *b);
    if (!a || !b) {
        mdc__free(al, a);
        mdc__free(al, b);
        return 0;
    }
    for (size_t i = 0; i < n; ++i) a[i] = (uint32_t)i;
    for (int shift = 0; shift < 32; shift += 8) {
        size_t count[257];
        uint32_t *t;
        memset(count, 0, sizeof count);
        for (size_t i = 0; i < n; ++i) count[((labels[i] >> shift) & 255) + 1]++;
        for (int k = 0; k < 256; ++k) count[k + 1] += count[k];
        for (size_t i = 0; i < n; ++i) b[count[(labels[a[i]] >> shift) & 255]++] = a[i];
        t = a;
        a = b;
        b = t;
    }
    mdc__free(al, b);
    *out = a;
    return 1;
}

static void json_group_node(jtext *j, const group *g, size_t gi, int labelled, int precision)
{
    unsigned char rgb[3];
    mdc__label_color(labelled ? g->label : MDC_MESH_NONE, rgb);
    js(j, ",{\"name\":\"");
    if (!labelled) {
        js(j, "mesh");
    } else if (g->label == MDC_MESH_NONE) {
        js(j, "unlabelled");
    } else {
        js(j, "component_");
        ju(j, g->label);
    }
    js(j, "\",\"mesh\":");
    ju(j, gi);
    js(j, ",\"extras\":{");
    if (labelled) {
        js(j, "\"component\":");
        if (g->label == MDC_MESH_NONE) js(j, "null");
        else ju(j, g->label);
        js(j, ",");
    }
    js(j, "\"faces\":");
    ju(j, g->count);
    js(j, ",\"vertices\":");
    ju(j, g->nv);
    js(j, ",\"area\":");
    jdp(j, g->area, precision);
    js(j, ",\"bbox_min\":");
    jvec(j, g->lo, precision);
    js(j, ",\"bbox_max\":");
    jvec(j, g->hi, precision);
    json_rgb(j, rgb);
    js(j, "}}");
}

mdc_status mdc__write_gltf(const mdc_mesh *m, mdc_format format, const uint32_t *labels,
                           const mdc__wopts *w, mdc__out *o, mdc_diag *diag)
{
    const mdc__alloc *al = &m->alloc;
    mesh_job mj;
    jtext j;
    double *acc = NULL;
    uint64_t end = 0;
    mdc_status st = MDC_OK;
    int labelled = labels != NULL;
    if (w->up_axis < 0 || w->up_axis > 2)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "up_axis is %d; it must be 0 (x), 1 (y) or 2 (z)", w->up_axis);
    /* glTF positions are 32-bit floats: refuse what would become infinite
     * before any byte reaches the sink */
    for (size_t i = 0; i < 3 * m->nf; ++i)
        for (int k = 0; k < 3; ++k)
            if (fabs(m->pos[3 * (size_t)m->tri[i] + k]) >= F32_LIMIT)
                return mdc__fail(diag, MDC_ERROR_INVALID_ARGUMENT, MDC_DIAG_NONE, MDC_DIAG_NONE, i / 3,
                                 "vertex %u has the coordinate %g, beyond the range of the 32-bit floats "
                                 "of glTF (write PLY, OBJ or OFF)",
                                 (unsigned)m->tri[i], m->pos[3 * (size_t)m->tri[i] + k]);
    memset(&mj, 0, sizeof mj);
    memset(&j, 0, sizeof j);
    j.al = al;
    mj.m = m;
    if (m->nf) {
        size_t ng = 1;
        if (labelled && !sort_by_label(al, labels, m->nf, (uint32_t **)&mj.ord)) goto oom;
        for (size_t i = 1; labelled && i < m->nf; ++i) ng += labels[mj.ord[i]] != labels[mj.ord[i - 1]];
        mj.g = (group *)mdc__calloc_array(al, ng, sizeof *mj.g);
        mj.v = (view *)mdc__malloc_array(al, 3 * ng, sizeof *mj.v);
        mj.owner = (uint32_t *)mdc__malloc_array(al, m->nv, sizeof *mj.owner);
        mj.local = (uint32_t *)mdc__malloc_array(al, m->nv, sizeof *mj.local);
        mj.vlist = (uint32_t *)mdc__malloc_array(al, m->nv, sizeof *mj.vlist);
        mj.normal = (float *)mdc__malloc_array(al, m->nv, 3 * sizeof *mj.normal);
        acc = (double *)mdc__malloc_array(al, m->nv, 3 * sizeof *acc);
        if (!mj.g || !mj.v || !mj.owner || !mj.local || !mj.vlist || !mj.normal || !acc) goto oom;
        vertex_normals(m, acc, mj.normal, w->up_axis);
        mdc__free(al, acc);
        acc = NULL;
        mj.ng = ng;
        ng = 0;
        for (size_t i = 0; i < m->nf; ++i) {
            if (i == 0 || (labelled && labels[mj.ord[i]] != labels[mj.ord[i - 1]])) {
                mj.g[ng].label = labelled ? labels[mj.ord[i]] : MDC_MESH_NONE;
                mj.g[ng++].first = i;
            }
            mj.g[ng - 1].count++;
        }
        for (size_t v = 0; v < m->nv; ++v) mj.owner[v] = UINT32_MAX;
        for (size_t gi = 0; gi < mj.ng; ++gi) {
            group *g = &mj.g[gi];
            view *pv = &mj.v[3 * gi];
            size_t n = number_group(&mj, gi);
            g->nv = n;
            add_view(pv, &end, n, GL_FLOAT, 1, GL_ARRAY_BUFFER);
            add_view(pv + 1, &end, n, GL_FLOAT, 1, GL_ARRAY_BUFFER);
            /* 65535 is the primitive restart value, which indices must not hold */
            add_view(pv + 2, &end, 3 * (uint64_t)g->count, n <= 65535 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT, 0,
                     GL_ELEMENT_ARRAY_BUFFER);
            pv->minmax = 1;
            for (size_t i = 0; i < n; ++i) {
                const double *p = m->pos + 3 * (size_t)mj.vlist[i];
                for (int k = 0; k < 3; ++k) {
                    float f = (float)p[k];
                    if (i == 0 || f < pv->min[k]) pv->min[k] = f;
                    if (i == 0 || f > pv->max[k]) pv->max[k] = f;
                    if (i == 0 || p[k] < g->lo[k]) g->lo[k] = p[k];
                    if (i == 0 || p[k] > g->hi[k]) g->hi[k] = p[k];
                }
            }
            for (size_t i = g->first; i < g->first + g->count; ++i) {
                const uint32_t *t = m->tri + 3 * (size_t)tri_at(&mj, i);
                g->area += mdc__tri_area(m->pos + 3 * (size_t)t[0], m->pos + 3 * (size_t)t[1],
                                         m->pos + 3 * (size_t)t[2]);
            }
        }
    }

    json_head(&j);
    js(&j, ",\"nodes\":[{\"name\":\"");
    js(&j, labelled ? "components" : "libmeshdecomp");
    js(&j, "\"");
    if (mj.ng) {
        js(&j, ",\"children\":[");
        for (size_t gi = 0; gi < mj.ng; ++gi) {
            if (gi) js(&j, ",");
            ju(&j, gi + 1);
        }
        js(&j, "]");
    }
    json_up(&j, w->up_axis);
    js(&j, ",\"extras\":{\"up_axis\":\"");
    js(&j, up_name[w->up_axis]);
    js(&j, "\",\"triangles\":");
    ju(&j, m->nf);
    if (labelled) {
        js(&j, ",\"components\":");
        ju(&j, mj.ng);
    }
    js(&j, "}}");
    for (size_t gi = 0; gi < mj.ng; ++gi) json_group_node(&j, &mj.g[gi], gi, labelled, w->precision);
    js(&j, "]");
    if (mj.ng) {
        js(&j, ",\"meshes\":[");
        for (size_t gi = 0; gi < mj.ng; ++gi) {
            if (gi) js(&j, ",");
            js(&j, "{\"primitives\":[{\"attributes\":{\"POSITION\":");
            ju(&j, 3 * gi);
            js(&j, ",\"NORMAL\":");
            ju(&j, 3 * gi + 1);
            js(&j, "},\"indices\":");
            ju(&j, 3 * gi + 2);
            js(&j, ",\"material\":");
            ju(&j, gi);
            js(&j, ",\"mode\":4}]}");
        }
        js(&j, "],\"materials\":[");
        for (size_t gi = 0; gi < mj.ng; ++gi) {
            const group *g = &mj.g[gi];
            unsigned char rgb[3];
            mdc__label_color(labelled ? g->label : MDC_MESH_NONE, rgb);
            if (gi) js(&j, ",");
            if (!labelled) json_material(&j, "mesh", 0, 0, rgb);
            else if (g->label == MDC_MESH_NONE) json_material(&j, "unlabelled", 0, 0, rgb);
            else json_material(&j, "component_", g->label, 1, rgb);
        }
        js(&j, "]");
        json_views(&j, mj.v, 3 * mj.ng);
    }
    st = finish(&j, format == MDC_FORMAT_GLB, end, emit_mesh, &mj, o, diag);
    goto done;
oom:
    st = mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory preparing the glTF file");
done:
    mdc__buf_free(al, &j.b);
    mdc__free(al, acc);
    mdc__free(al, (void *)mj.ord);
    mdc__free(al, mj.g);
    mdc__free(al, mj.v);
    mdc__free(al, mj.owner);
    mdc__free(al, mj.local);
    mdc__free(al, mj.vlist);
    mdc__free(al, mj.normal);
    return st;
}

/* ---- the skeleton -------------------------------------------------------------------- */

typedef struct lines_job {
    const double *pos;
    size_t nv, ne;
    const uint32_t *ev;
    const uint8_t *kind;
    uint64_t count[2]; /* skeletal, virtual */
    int wide;
} lines_job;

static void emit_lines(void *user, bin *b)
{
    const lines_job *lj = (const lines_job *)user;
    for (size_t i = 0; i < 3 * lj->nv; ++i) bin_f32(b, (float)lj->pos[i]);
    for (int want = 0; want < 2; ++want) {
        for (size_t e = 0; e < lj->ne; ++e)
            if ((lj->kind[e] != MDC_SKELETON_EDGE_SKELETAL) == want) {
                bin_index(b, lj->ev[2 * e], lj->wide);
                bin_index(b, lj->ev[2 * e + 1], lj->wide);
            }
        bin_align(b);
    }
}

mdc_status mdc_skeleton_write(const mdc_decomp *decomp, mdc_format format, const mdc_write_params *params,
                              mdc_write_fn write, void *user, mdc_diag *diag)
{
    static const unsigned char colour[2][3] = {{20, 20, 24}, {230, 40, 40}};
    static const char *const kind_name[2] = {"skeletal", "virtual"};
    mdc_write_params wp;
    lines_job lj;
    view v[3];
    size_t nview = 0;
    uint64_t end = 0;
    const mdc__alloc *al;
    jtext j;
    mdc__out o;
    mdc_status st;
    int prims = 0;
    if (!decomp || !write)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "decomp or write is NULL");
    if (format != MDC_FORMAT_GLB && format != MDC_FORMAT_GLTF)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "cannot write a skeleton in format %d (MDC_FORMAT_GLB or MDC_FORMAT_GLTF)",
                                (int)format);
    mdc_write_params_init(&wp, sizeof wp);
    st = mdc__params_copy(&wp, sizeof wp, params, diag, "mdc_write_params");
    if (st != MDC_OK) return st;
    if (wp.up_axis < 0 || wp.up_axis > 2)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "up_axis is %d; it must be 0 (x), 1 (y) or 2 (z)", wp.up_axis);
    al = &decomp->alloc;
    memset(&lj, 0, sizeof lj);
    lj.pos = mdc_skeleton_positions(decomp);
    lj.nv = mdc_skeleton_vertex_count(decomp);
    lj.ne = mdc_skeleton_edge_count(decomp);
    lj.ev = mdc_skeleton_edges(decomp);
    lj.kind = mdc_skeleton_edge_kinds(decomp);
    lj.wide = lj.nv > 65535;
    if (!lj.pos || !lj.ev || !lj.kind) lj.nv = lj.ne = 0;
    for (size_t i = 0; i < 3 * lj.nv; ++i)
        if (fabs(lj.pos[i]) >= F32_LIMIT)
            return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                    "skeleton vertex %zu has the coordinate %g, beyond the range of the "
                                    "32-bit floats of glTF", i / 3, lj.pos[i]);
    for (size_t e = 0; e < lj.ne; ++e) lj.count[lj.kind[e] != MDC_SKELETON_EDGE_SKELETAL]++;
    if (lj.ne) {
        add_view(&v[nview], &end, lj.nv, GL_FLOAT, 1, GL_ARRAY_BUFFER);
        v[nview].minmax = 1;
        for (size_t i = 0; i < lj.nv; ++i)
            for (int k = 0; k < 3; ++k) {
                float f = (float)lj.pos[3 * i + k];
                if (i == 0 || f < v[0].min[k]) v[0].min[k] = f;
                if (i == 0 || f > v[0].max[k]) v[0].max[k] = f;
            }
        ++nview;
        for (int k = 0; k < 2; ++k)
            if (lj.count[k]) {
                add_view(&v[nview++], &end, 2 * lj.count[k], lj.wide ? GL_UNSIGNED_INT : GL_UNSIGNED_SHORT, 0,
                         GL_ELEMENT_ARRAY_BUFFER);
                ++prims;
            }
    }
    memset(&j, 0, sizeof j);
    j.al = al;
    json_head(&j);
    js(&j, ",\"nodes\":[{\"name\":\"skeleton\"");
    if (prims) js(&j, ",\"mesh\":0");
    json_up(&j, wp.up_axis);
    js(&j, ",\"extras\":{\"up_axis\":\"");
    js(&j, up_name[wp.up_axis]);
    js(&j, "\",\"vertices\":");
    ju(&j, lj.nv);
    js(&j, ",\"skeletal_edges\":");
    ju(&j, lj.count[0]);
    js(&j, ",\"virtual_edges\":");
    ju(&j, lj.count[1]);
    js(&j, "}}]");
    if (prims) {
        int acc = 1, mat = 0;
        js(&j, ",\"meshes\":[{\"name\":\"skeleton\",\"primitives\":[");
        for (int k = 0; k < 2; ++k) {
            if (!lj.count[k]) continue;
            if (acc > 1) js(&j, ",");
            js(&j, "{\"attributes\":{\"POSITION\":0},\"indices\":");
            ju(&j, (uint64_t)acc++);
            js(&j, ",\"material\":");
            ju(&j, (uint64_t)mat++);
            js(&j, ",\"mode\":1,\"extras\":{\"kind\":\"");
            js(&j, kind_name[k]);
            js(&j, "\"}}");
        }
        js(&j, "]}],\"materials\":[");
        mat = 0;
        for (int k = 0; k < 2; ++k) {
            if (!lj.count[k]) continue;
            if (mat++) js(&j, ",");
            json_material(&j, kind_name[k], 0, 0, colour[k]);
        }
        js(&j, "]");
        json_views(&j, v, nview);
    }
    if (!mdc__out_init(&o, al, write, user)) {
        mdc__buf_free(al, &j.b);
        return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory for the output buffer");
    }
    st = finish(&j, format == MDC_FORMAT_GLB, end, emit_lines, &lj, &o, diag);
    mdc__buf_free(al, &j.b);
    if (st != MDC_OK) {
        mdc__out_abandon(&o);
        return st;
    }
    st = mdc__out_finish(&o, diag);
    if (st == MDC_OK) mdc__diag_ok(diag);
    return st;
}
