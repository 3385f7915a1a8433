/* The glTF writer (src/io_gltf.c): a small glTF reader of its own, for
 * these tests only, reads every file back and checks that the positions,
 * the triangles and the part each triangle is in are those given; then
 * the layout glTF asks for (index types by vertex count, min/max, unit
 * normals), the up axis, determinism, and every way it can fail.
 *
 *   test_gltf                          the tests
 *   test_gltf --emit DIR [DRAGON.obj]  writes the files the validator test
 *                                      checks (tests/gltf/validate.mjs)
 *   test_gltf --no-node                exits 77: ctest's skip, when node
 *                                      is not installed
 */
#include "meshdecomp/meshdecomp.h"
#include "meshdecomp/meshdecomp_experimental.h"
#include "test.h"

#include <stddef.h>

/* the byte sink of test.h, under the short names this file uses */
typedef test_bytes bytes;
#define bytes_sink test_bytes_sink
#define bytes_new test_bytes_new

/* ---- a JSON reader for the files written here ---------------------------------- */

enum { J_NULL, J_BOOL, J_NUM, J_STR, J_ARR, J_OBJ };

typedef struct jv {
    int type;
    double num;
    const char *s; /* strings and keys: raw text, no escapes in our files */
    size_t len;
    const char *key;
    size_t key_len;
    int first, next; /* children as a list: first child, next sibling (-1: none) */
    int count;
} jv;

typedef struct jdoc {
    jv *v;
    int n, cap;
    const char *p, *end;
    int bad;
} jdoc;

static void jskip(jdoc *d)
{
    while (d->p < d->end && (*d->p == ' ' || *d->p == '\n' || *d->p == '\r' || *d->p == '\t')) ++d->p;
}

static int jnew(jdoc *d, int type)
{
    if (d->n == d->cap) {
        int cap = d->cap ? 2 * d->cap : 256;
        jv *v = (jv *)realloc(d->v, (size_t)cap * sizeof *v);
        if (!v) {
            d->bad = 1;
            return -1;
        }
        d->v = v;
        d->cap = cap;
    }
    memset(&d->v[d->n], 0, sizeof d->v[d->n]);
    d->v[d->n].type = type;
    d->v[d->n].first = d->v[d->n].next = -1;
    return d->n++;
}

static int jstring(jdoc *d, const char **s, size_t *len)
{
    const char *b;
    if (d->p >= d->end || *d->p != '"') return 0;
    b = ++d->p;
    while (d->p < d->end && *d->p != '"') {
        if (*d->p == '\\') return 0; /* the writer escapes nothing: none expected */
        ++d->p;
    }
    if (d->p >= d->end) return 0;
    *s = b;
    *len = (size_t)(d->p - b);
    ++d->p;
    return 1;
}

static int jparse(jdoc *d, int depth);

static int jlist(jdoc *d, int self, char close, int keyed, int depth)
{
    int last = -1;
    jskip(d);
    if (d->p < d->end && *d->p == close) {
        ++d->p;
        return 1;
    }
    for (;;) {
        const char *k = NULL;
        size_t kl = 0;
        int c;
        jskip(d);
        if (keyed) {
            if (!jstring(d, &k, &kl)) return 0;
            jskip(d);
            if (d->p >= d->end || *d->p++ != ':') return 0;
        }
        c = jparse(d, depth + 1);
        if (c < 0) return 0;
        d->v[c].key = k;
        d->v[c].key_len = kl;
        if (last < 0) d->v[self].first = c;
        else d->v[last].next = c;
        last = c;
        d->v[self].count++;
        jskip(d);
        if (d->p < d->end && *d->p == ',') {
            ++d->p;
            continue;
        }
        if (d->p < d->end && *d->p == close) {
            ++d->p;
            return 1;
        }
        return 0;
    }
}

static int jparse(jdoc *d, int depth)
{
    int i;
    jskip(d);
    if (d->p >= d->end || depth > 64) return -1;
    if (*d->p == '{' || *d->p == '[') {
        int obj = *d->p++ == '{';
        i = jnew(d, obj ? J_OBJ : J_ARR);
        if (i < 0 || !jlist(d, i, obj ? '}' : ']', obj, depth)) return -1;
        return i;
    }
    if (*d->p == '"') {
        i = jnew(d, J_STR);
        if (i < 0 || !jstring(d, &d->v[i].s, &d->v[i].len)) return -1;
        return i;
    }
    if (d->end - d->p >= 4 && memcmp(d->p, "null", 4) == 0) {
        d->p += 4;
        return jnew(d, J_NULL);
    }
    if (d->end - d->p >= 4 && memcmp(d->p, "true", 4) == 0) {
        d->p += 4;
        i = jnew(d, J_BOOL);
        if (i >= 0) d->v[i].num = 1;
        return i;
    }
    {
        char tmp[64];
        size_t n = 0;
        char *e;
        while (d->p < d->end && n < sizeof tmp - 1 && strchr("+-0123456789.eE", *d->p)) tmp[n++] = *d->p++;
        tmp[n] = 0;
        if (!n) return -1;
        i = jnew(d, J_NUM);
        if (i < 0) return -1;
        d->v[i].num = strtod(tmp, &e);
        return *e ? -1 : i;
    }
}

/* Member `key` of object o, or -1. */
static int jget(const jdoc *d, int o, const char *key)
{
    size_t kl = strlen(key);
    if (o < 0 || d->v[o].type != J_OBJ) return -1;
    for (int c = d->v[o].first; c >= 0; c = d->v[c].next)
        if (d->v[c].key_len == kl && memcmp(d->v[c].key, key, kl) == 0) return c;
    return -1;
}
/* Element i of array a, or -1. */
static int jat(const jdoc *d, int a, int i)
{
    int c;
    if (a < 0 || d->v[a].type != J_ARR) return -1;
    for (c = d->v[a].first; c >= 0 && i > 0; c = d->v[c].next) --i;
    return c;
}
static double jnum(const jdoc *d, int v) { return v >= 0 && d->v[v].type == J_NUM ? d->v[v].num : -1.0; }
static int jstr_is(const jdoc *d, int v, const char *s)
{
    return v >= 0 && d->v[v].type == J_STR && d->v[v].len == strlen(s) && memcmp(d->v[v].s, s, d->v[v].len) == 0;
}

/* ---- the glTF file: JSON and binary buffer ------------------------------------- */

typedef struct gltf {
    jdoc j;
    int root;
    unsigned char *bin; /* the buffer, owned */
    size_t bin_size;
    char *json;         /* owned copy of the JSON text */
} gltf;

static uint32_t le32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static int b64val(int c)
{
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
}

static void gltf_free(gltf *g)
{
    free(g->j.v);
    free(g->bin);
    free(g->json);
    memset(g, 0, sizeof *g);
}

/* Parses a .glb or a .gltf with an embedded buffer; 0 when malformed. */
static int gltf_parse(const unsigned char *data, size_t size, gltf *g)
{
    size_t jlen;
    const unsigned char *jtext;
    memset(g, 0, sizeof *g);
    if (size >= 12 && memcmp(data, "glTF", 4) == 0) {
        if (le32(data + 4) != 2 || le32(data + 8) != size || size < 20) return 0;
        jlen = le32(data + 12);
        if (memcmp(data + 16, "JSON", 4) != 0 || jlen % 4 || 20 + jlen > size) return 0;
        jtext = data + 20;
        if (20 + jlen < size) {
            const unsigned char *c = data + 20 + jlen;
            size_t blen;
            if (size - 20 - jlen < 8 || memcmp(c + 4, "BIN\0", 4) != 0) return 0;
            blen = le32(c);
            if (blen % 4 || 28 + jlen + blen != size) return 0;
            g->bin = (unsigned char *)malloc(blen ? blen : 1);
            if (!g->bin) return 0;
            memcpy(g->bin, c + 8, blen);
            g->bin_size = blen;
        }
    } else {
        jtext = data;
        jlen = size;
    }
    g->json = (char *)malloc(jlen + 1);
    if (!g->json) return 0;
    memcpy(g->json, jtext, jlen);
    g->json[jlen] = 0;
    g->j.p = g->json;
    g->j.end = g->json + jlen;
    g->root = jparse(&g->j, 0);
    jskip(&g->j);
    if (g->root < 0 || g->j.p != g->j.end) return 0;
    {
        int buf = jat(&g->j, jget(&g->j, g->root, "buffers"), 0);
        int uri = jget(&g->j, buf, "uri");
        if (uri >= 0) {
            static const char pre[] = "data:application/octet-stream;base64,";
            const char *s = g->j.v[uri].s;
            size_t n = g->j.v[uri].len, k = 0;
            uint32_t acc = 0;
            int bits = 0;
            if (g->bin || n < sizeof pre - 1 || memcmp(s, pre, sizeof pre - 1) != 0) return 0;
            g->bin = (unsigned char *)malloc(n);
            if (!g->bin) return 0;
            for (size_t i = sizeof pre - 1; i < n && s[i] != '='; ++i) {
                int v = b64val((unsigned char)s[i]);
                if (v < 0) return 0;
                acc = acc << 6 | (uint32_t)v;
                bits += 6;
                if (bits >= 8) {
                    bits -= 8;
                    g->bin[k++] = (unsigned char)(acc >> bits);
                }
            }
            g->bin_size = k;
        }
        if (buf >= 0 && (size_t)jnum(&g->j, jget(&g->j, buf, "byteLength")) != g->bin_size) return 0;
    }
    return 1;
}

/* The bytes of accessor a: *count elements of *ncomp components of
 * *ctype; NULL when the accessor does not fit its view or buffer. */
static const unsigned char *accessor(const gltf *g, int a, size_t *count, int *ctype, int *ncomp)
{
    const jdoc *d = &g->j;
    int acc = jat(d, jget(d, g->root, "accessors"), a);
    int view = jat(d, jget(d, g->root, "bufferViews"), (int)jnum(d, jget(d, acc, "bufferView")));
    size_t off, len, esize;
    if (acc < 0 || view < 0) return NULL;
    *count = (size_t)jnum(d, jget(d, acc, "count"));
    *ctype = (int)jnum(d, jget(d, acc, "componentType"));
    *ncomp = jstr_is(d, jget(d, acc, "type"), "VEC3") ? 3 : 1;
    off = (size_t)jnum(d, jget(d, view, "byteOffset"));
    len = (size_t)jnum(d, jget(d, view, "byteLength"));
    esize = *ctype == 5123 ? 2 : 4;
    if (off % 4 || len != *count * esize * (size_t)*ncomp || off + len > g->bin_size) return NULL;
    return g->bin + off;
}

static float f32_at(const unsigned char *p, size_t i)
{
    uint32_t u = le32(p + 4 * i);
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

static uint32_t index_at(const unsigned char *p, int ctype, size_t i)
{
    return ctype == 5123 ? (uint32_t)p[2 * i] | (uint32_t)p[2 * i + 1] << 8 : le32(p + 4 * i);
}

/* ---- the round trip ------------------------------------------------------------------ */

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return x < y ? -1 : x > y;
}

static size_t nkids_expected(const uint32_t *labels, size_t nf, size_t ndistinct)
{
    if (!nf) return 0;
    return labels ? ndistinct : 1;
}

/* Checks a written mesh file against the mesh and labels (per kept
 * triangle, or NULL): each child of the root is one label in increasing
 * order, holding exactly the triangles of that label in mesh order, with
 * the same corner positions (as float32) and vertices shared as in the
 * mesh; accessors keep min/max and index types as glTF asks. Returns the
 * number of nodes, or -1 after a failed assertion. */
static int check_mesh_file(const unsigned char *data, size_t size, const mdc_mesh *m, const uint32_t *labels)
{
    gltf g;
    const jdoc *d;
    int nodes, root, kids, nkids, result = -1;
    size_t nf = mdc_mesh_triangle_count(m), done = 0, nv = mdc_mesh_vertex_count(m);
    const double *pos = mdc_mesh_positions(m);
    const uint32_t *tri = mdc_mesh_triangles(m);
    uint32_t *seen = (uint32_t *)malloc((nv ? nv : 1) * sizeof *seen);
    uint32_t *distinct = (uint32_t *)malloc((nf ? nf : 1) * sizeof *distinct);
    size_t ndistinct = 0;
    int ok = gltf_parse(data, size, &g);
    d = &g.j;
    if (!seen || !distinct || !ok) {
        TEST_FAIL_AT_("the file does not parse as glTF");
        goto out;
    }
    /* node c holds the c-th smallest label */
    if (labels && nf) {
        memcpy(distinct, labels, nf * sizeof *distinct);
        qsort(distinct, nf, sizeof *distinct, cmp_u32);
        for (size_t i = 0; i < nf; ++i)
            if (i == 0 || distinct[i] != distinct[ndistinct - 1]) distinct[ndistinct++] = distinct[i];
    }
    kids = jget(d, jat(d, jget(d, g.root, "nodes"), 0), "children");
    if (nkids_expected(labels, nf, ndistinct) != (size_t)(kids >= 0 ? d->v[kids].count : 0)) {
        TEST_FAIL_AT_("the root has not one child per label");
        goto out;
    }
    nodes = jget(d, g.root, "nodes");
    root = jat(d, nodes, (int)jnum(d, jat(d, jget(d, jat(d, jget(d, g.root, "scenes"), 0), "nodes"), 0)));
    kids = jget(d, root, "children");
    nkids = kids >= 0 ? d->v[kids].count : 0;
    if (!jstr_is(d, jget(d, jget(d, g.root, "asset"), "version"), "2.0") || root < 0) {
        TEST_FAIL_AT_("no asset version 2.0 or no root node");
        goto out;
    }
    for (int c = 0; c < nkids; ++c) {
        int node = jat(d, nodes, (int)jnum(d, jat(d, kids, c)));
        int mesh = jat(d, jget(d, g.root, "meshes"), (int)jnum(d, jget(d, node, "mesh")));
        int prim = jat(d, jget(d, mesh, "primitives"), 0);
        int attr = jget(d, prim, "attributes");
        int pa = (int)jnum(d, jget(d, attr, "POSITION")), na = (int)jnum(d, jget(d, attr, "NORMAL"));
        int ia = (int)jnum(d, jget(d, prim, "indices"));
        int acc_json = jat(d, jget(d, g.root, "accessors"), pa);
        size_t np, nn, ni;
        int pt, pc, nt, nc, it, ic;
        const unsigned char *P = accessor(&g, pa, &np, &pt, &pc), *N = accessor(&g, na, &nn, &nt, &nc);
        const unsigned char *I = accessor(&g, ia, &ni, &it, &ic);
        uint32_t label = labels && (size_t)c < ndistinct ? distinct[c] : MDC_MESH_NONE;
        char name[40];
        float lo[3], hi[3];
        if (!P || !N || !I || pt != 5126 || pc != 3 || nt != 5126 || nn != np || ni % 3 || ic != 1 ||
            jnum(d, jget(d, prim, "mode")) != 4) {
            TEST_FAIL_AT_("node %d: missing or malformed accessors", c);
            goto out;
        }
        /* 16-bit indices exactly when every index and the restart value fit */
        if (it != (np <= 65535 ? 5123 : 5125)) {
            TEST_FAIL_AT_("node %d: %zu vertices with index type %d", c, np, it);
            goto out;
        }
        if (!labels) snprintf(name, sizeof name, "mesh");
        else if (label == MDC_MESH_NONE) snprintf(name, sizeof name, "unlabelled");
        else snprintf(name, sizeof name, "component_%u", (unsigned)label);
        if (!jstr_is(d, jget(d, node, "name"), name)) {
            TEST_FAIL_AT_("node %d is not named %s", c, name);
            goto out;
        }
        for (size_t v = 0; v < nv; ++v) seen[v] = UINT32_MAX;
        {
            size_t k = 0;
            for (size_t t = 0; t < nf; ++t) {
                if (labels && labels[t] != label) continue;
                if (3 * k >= ni) {
                    TEST_FAIL_AT_("node %s holds %zu triangles, fewer than its label", name, ni / 3);
                    goto out;
                }
                for (int q = 0; q < 3; ++q) {
                    uint32_t li = index_at(I, it, 3 * k + q), v = tri[3 * t + q];
                    if (li >= np) {
                        TEST_FAIL_AT_("node %s: index %u of %zu vertices", name, (unsigned)li, np);
                        goto out;
                    }
                    /* one glTF vertex per mesh vertex within a node */
                    if (seen[v] == UINT32_MAX) seen[v] = li;
                    if (seen[v] != li) {
                        TEST_FAIL_AT_("node %s: mesh vertex %u written twice", name, (unsigned)v);
                        goto out;
                    }
                    for (int x = 0; x < 3; ++x)
                        if (f32_at(P, 3 * (size_t)li + (size_t)x) != (float)pos[3 * (size_t)v + (size_t)x]) {
                            TEST_FAIL_AT_("node %s: triangle %zu corner %d moved", name, t, q);
                            goto out;
                        }
                }
                ++k;
            }
            if (3 * k != ni || k == 0) {
                TEST_FAIL_AT_("node %s holds %zu triangles, its label %zu", name, ni / 3, k);
                goto out;
            }
            done += k;
            if ((size_t)jnum(d, jget(d, jget(d, node, "extras"), "faces")) != k) {
                TEST_FAIL_AT_("node %s: extras.faces is not %zu", name, k);
                goto out;
            }
        }
        for (size_t i = 0; i < np; ++i) {
            double len = 0;
            for (int x = 0; x < 3; ++x) {
                float f = f32_at(P, 3 * i + (size_t)x), n = f32_at(N, 3 * i + (size_t)x);
                if (i == 0 || f < lo[x]) lo[x] = f;
                if (i == 0 || f > hi[x]) hi[x] = f;
                len += (double)n * n;
            }
            if (fabs(len - 1.0) > 1e-5) {
                TEST_FAIL_AT_("node %s: normal %zu has length %g", name, i, sqrt(len));
                goto out;
            }
        }
        for (int x = 0; x < 3; ++x)
            if (jnum(d, jat(d, jget(d, acc_json, "min"), x)) != lo[x] ||
                jnum(d, jat(d, jget(d, acc_json, "max"), x)) != hi[x]) {
                TEST_FAIL_AT_("node %s: min/max of axis %d differ from the data", name, x);
                goto out;
            }
        /* the material's colour is the palette's, in linear light */
        {
            int mat = jat(d, jget(d, g.root, "materials"), (int)jnum(d, jget(d, prim, "material")));
            int f = jget(d, jget(d, mat, "pbrMetallicRoughness"), "baseColorFactor");
            unsigned char rgb[3];
            mdc_render_label_color(label, rgb);
            for (int x = 0; x < 3; ++x) {
                double s = rgb[x] / 255.0, lin = s <= 0.04045 ? s / 12.92 : pow((s + 0.055) / 1.055, 2.4);
                if (fabs(jnum(d, jat(d, f, x)) - lin) > 1e-6) {
                    TEST_FAIL_AT_("node %s: colour %d is %g, the palette's %g", name, x, jnum(d, jat(d, f, x)), lin);
                    goto out;
                }
            }
        }
    }
    if (done != nf) {
        TEST_FAIL_AT_("the nodes hold %zu triangles of %zu", done, nf);
        goto out;
    }
    result = nkids;
out:
    free(seen);
    free(distinct);
    gltf_free(&g);
    return result;
}

/* ---- meshes ------------------------------------------------------------------------- */

static mdc_mesh *read_data(const char *name)
{
    char path[1024];
    mdc_mesh *m = NULL;
    snprintf(path, sizeof path, "%s/%s", MDC_TEST_DATA_DIR, name);
    if (mdc_mesh_read_file(path, MDC_FORMAT_AUTO, NULL, &m, NULL) != MDC_OK) return NULL;
    return m;
}

/* Labels per kept triangle from a decomposition; caller frees. */
static uint32_t *kept_labels(const mdc_mesh *m, const mdc_decomp *dc)
{
    size_t nf = mdc_mesh_triangle_count(m);
    const uint32_t *in = mdc_decomp_face_labels(dc), *map = mdc_mesh_face_map(m);
    uint32_t *l = (uint32_t *)malloc((nf ? nf : 1) * sizeof *l);
    for (size_t t = 0; l && t < nf; ++t) l[t] = in[map[t]];
    return l;
}

/* A w x h grid of squares in the xz plane, two triangles each. */
static mdc_mesh *grid(size_t w, size_t h)
{
    size_t nv = (w + 1) * (h + 1), nf = 2 * w * h;
    double *p = (double *)malloc(3 * nv * sizeof *p);
    uint32_t *t = (uint32_t *)malloc(3 * nf * sizeof *t);
    mdc_mesh *m = NULL;
    if (p && t) {
        for (size_t j = 0; j <= h; ++j)
            for (size_t i = 0; i <= w; ++i) {
                double *q = p + 3 * (j * (w + 1) + i);
                q[0] = (double)i / (double)w;
                q[1] = 0.01 * sin((double)i + (double)j);
                q[2] = (double)j / (double)w;
            }
        for (size_t j = 0, k = 0; j < h; ++j)
            for (size_t i = 0; i < w; ++i) {
                uint32_t a = (uint32_t)(j * (w + 1) + i), b = a + 1, c = a + (uint32_t)(w + 1), e = c + 1;
                uint32_t q[6] = {a, c, b, b, c, e};
                memcpy(t + 6 * k++, q, sizeof q);
            }
        if (mdc_mesh_create(p, MDC_FLOAT64, nv, 0, t, nf, NULL, &m, NULL) != MDC_OK) m = NULL;
    }
    free(p);
    free(t);
    return m;
}

static int write_mem(const mdc_mesh *m, mdc_format f, const uint32_t *labels, const mdc_write_params *wp,
                     bytes *out, mdc_diag *d)
{
    *out = bytes_new();
    return mdc_mesh_write(m, f, labels, wp, bytes_sink, out, d);
}

/* ---- tests ---------------------------------------------------------------------------- */

TEST(formats_by_name)
{
    ASSERT_EQ(mdc_format_from_path("a/b.glb"), MDC_FORMAT_GLB);
    ASSERT_EQ(mdc_format_from_path("B.GLTF"), MDC_FORMAT_GLTF);
    ASSERT_EQ(mdc_format_from_path("x.gltf.gz"), MDC_FORMAT_AUTO);
    ASSERT_STREQ(mdc_format_name(MDC_FORMAT_GLB), "glb");
    ASSERT_STREQ(mdc_format_name(MDC_FORMAT_GLTF), "gltf");
    /* the enum only grows: the old values keep their numbers */
    ASSERT_EQ(MDC_FORMAT_STL_BINARY, 9);
    ASSERT_EQ(MDC_FORMAT_GLB, 10);
    ASSERT_EQ(MDC_FORMAT_GLTF, 11);
}

TEST(cow_round_trip_both_encodings)
{
    mdc_mesh *m = read_data("cow.obj");
    mdc_decomp *dc = NULL;
    uint32_t *labels;
    bytes glb, txt;
    gltf a, b;
    size_t nc;
    ASSERT_TRUE(m != NULL);
    ASSERT_STATUS(mdc_decompose(m, NULL, &dc, NULL), MDC_OK);
    labels = kept_labels(m, dc);
    nc = mdc_decomp_component_count(dc);
    ASSERT_TRUE(nc > 1);
    ASSERT_STATUS(write_mem(m, MDC_FORMAT_GLB, labels, NULL, &glb, NULL), MDC_OK);
    ASSERT_STATUS(write_mem(m, MDC_FORMAT_GLTF, labels, NULL, &txt, NULL), MDC_OK);
    ASSERT_EQ(check_mesh_file(glb.data, glb.size, m, labels), nc);
    ASSERT_EQ(check_mesh_file(txt.data, txt.size, m, labels), nc);
    /* both encodings hold the same buffer */
    ASSERT_TRUE(gltf_parse(glb.data, glb.size, &a));
    ASSERT_TRUE(gltf_parse(txt.data, txt.size, &b));
    ASSERT_EQ(a.bin_size, b.bin_size);
    ASSERT_TRUE(memcmp(a.bin, b.bin, a.bin_size) == 0);
    /* the node's extras carry the component's area as the library has it
     * (the cow's cleanup drops nothing, so the faces are the same) */
    {
        int nodes = jget(&a.j, a.root, "nodes");
        for (size_t c = 0; c < nc; ++c) {
            mdc_component_info ci;
            int ex = jget(&a.j, jat(&a.j, nodes, (int)c + 1), "extras");
            ci.struct_size = sizeof ci;
            ASSERT_STATUS(mdc_decomp_get_component(dc, c, &ci), MDC_OK);
            ASSERT_EQ(jnum(&a.j, jget(&a.j, ex, "component")), c);
            ASSERT_EQ(jnum(&a.j, jget(&a.j, ex, "faces")), ci.faces);
            ASSERT_NEAR(jnum(&a.j, jget(&a.j, ex, "area")), ci.area, 1e-6 * ci.area);
        }
    }
    gltf_free(&a);
    gltf_free(&b);
    free(glb.data);
    free(txt.data);
    free(labels);
    mdc_decomp_free(dc);
    mdc_mesh_free(m);
}

TEST(same_input_same_bytes)
{
    mdc_mesh *m = read_data("hand.obj");
    mdc_decomp *dc = NULL;
    uint32_t *labels;
    bytes x, y;
    ASSERT_TRUE(m != NULL);
    ASSERT_STATUS(mdc_decompose(m, NULL, &dc, NULL), MDC_OK);
    labels = kept_labels(m, dc);
    for (int f = MDC_FORMAT_GLB; f <= MDC_FORMAT_GLTF; ++f) {
        ASSERT_STATUS(write_mem(m, (mdc_format)f, labels, NULL, &x, NULL), MDC_OK);
        ASSERT_STATUS(write_mem(m, (mdc_format)f, labels, NULL, &y, NULL), MDC_OK);
        ASSERT_EQ(x.size, y.size);
        ASSERT_TRUE(memcmp(x.data, y.data, x.size) == 0);
        free(x.data);
        free(y.data);
    }
    free(labels);
    mdc_decomp_free(dc);
    mdc_mesh_free(m);
}

TEST(no_labels_and_unlabelled)
{
    mdc_mesh *m = read_data("fandisk.obj");
    size_t nf;
    uint32_t *labels;
    bytes b;
    ASSERT_TRUE(m != NULL);
    nf = mdc_mesh_triangle_count(m);
    ASSERT_STATUS(write_mem(m, MDC_FORMAT_GLB, NULL, NULL, &b, NULL), MDC_OK);
    ASSERT_EQ(check_mesh_file(b.data, b.size, m, NULL), 1);
    free(b.data);
    /* labels with gaps, and MDC_MESH_NONE last */
    labels = (uint32_t *)malloc(nf * sizeof *labels);
    ASSERT_TRUE(labels != NULL);
    for (size_t t = 0; t < nf; ++t) labels[t] = t % 3 == 0 ? MDC_MESH_NONE : t % 3 == 1 ? 7u : 300u;
    ASSERT_STATUS(write_mem(m, MDC_FORMAT_GLTF, labels, NULL, &b, NULL), MDC_OK);
    ASSERT_EQ(check_mesh_file(b.data, b.size, m, labels), 3);
    free(b.data);
    free(labels);
    mdc_mesh_free(m);
}

TEST(one_triangle_and_empty)
{
    const double p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const double q[9] = {0, 0, 0, 1, 0, 0, 2, 0, 0}; /* no area: cleanup drops it */
    const uint32_t t[3] = {0, 1, 2};
    const uint32_t zero = 0;
    mdc_mesh *m = NULL, *e = NULL;
    mdc_decomp *dc = NULL;
    bytes b;
    gltf g;
    ASSERT_STATUS(mdc_mesh_create(p, MDC_FLOAT64, 3, 0, t, 1, NULL, &m, NULL), MDC_OK);
    ASSERT_STATUS(write_mem(m, MDC_FORMAT_GLB, &zero, NULL, &b, NULL), MDC_OK);
    ASSERT_EQ(check_mesh_file(b.data, b.size, m, &zero), 1);
    free(b.data);
    ASSERT_STATUS(mdc_mesh_create(q, MDC_FLOAT64, 3, 0, t, 1, NULL, &e, NULL), MDC_OK);
    ASSERT_EQ(mdc_mesh_triangle_count(e), 0);
    ASSERT_STATUS(mdc_decompose(e, NULL, &dc, NULL), MDC_OK);
    for (int f = MDC_FORMAT_GLB; f <= MDC_FORMAT_GLTF; ++f) {
        ASSERT_STATUS(write_mem(e, (mdc_format)f, NULL, NULL, &b, NULL), MDC_OK);
        ASSERT_EQ(check_mesh_file(b.data, b.size, e, NULL), 0);
        /* nothing to hold: no buffer, no mesh, no accessor */
        ASSERT_TRUE(gltf_parse(b.data, b.size, &g));
        ASSERT_EQ(jget(&g.j, g.root, "buffers"), -1);
        ASSERT_EQ(jget(&g.j, g.root, "meshes"), -1);
        ASSERT_EQ(g.bin_size, 0);
        gltf_free(&g);
        free(b.data);
    }
    mdc_decomp_free(dc);
    mdc_mesh_free(e);
    mdc_mesh_free(m);
}

TEST(past_65535_vertices_32_bit_indices)
{
    mdc_mesh *m = grid(300, 300); /* 90601 vertices */
    size_t nf;
    uint32_t *labels;
    bytes b;
    gltf g;
    ASSERT_TRUE(m != NULL);
    nf = mdc_mesh_triangle_count(m);
    labels = (uint32_t *)malloc(nf * sizeof *labels);
    ASSERT_TRUE(labels != NULL);
    /* a strip of 10 rows (small: 16-bit) and the rest (32-bit) */
    for (size_t t = 0; t < nf; ++t) labels[t] = t < 2 * 300 * 10 ? 1u : 0u;
    ASSERT_STATUS(write_mem(m, MDC_FORMAT_GLB, labels, NULL, &b, NULL), MDC_OK);
    ASSERT_EQ(check_mesh_file(b.data, b.size, m, labels), 2);
    ASSERT_TRUE(gltf_parse(b.data, b.size, &g));
    {
        int acc = jget(&g.j, g.root, "accessors");
        ASSERT_EQ(jnum(&g.j, jget(&g.j, jat(&g.j, acc, 2), "componentType")), 5125);
        ASSERT_EQ(jnum(&g.j, jget(&g.j, jat(&g.j, acc, 5), "componentType")), 5123);
    }
    gltf_free(&g);
    free(b.data);
    free(labels);
    mdc_mesh_free(m);
}

TEST(up_axis_is_a_rotation_of_the_parent)
{
    mdc_mesh *m = read_data("cow.obj");
    mdc_write_params wp;
    bytes b;
    gltf g;
    mdc_diag d;
    ASSERT_TRUE(m != NULL);
    for (int up = 0; up < 3; ++up) {
        int rot;
        double qx, qz;
        MDC_WRITE_PARAMS_INIT(&wp);
        wp.up_axis = up;
        ASSERT_STATUS(write_mem(m, MDC_FORMAT_GLB, NULL, &wp, &b, NULL), MDC_OK);
        ASSERT_EQ(check_mesh_file(b.data, b.size, m, NULL), 1); /* positions as read */
        ASSERT_TRUE(gltf_parse(b.data, b.size, &g));
        rot = jget(&g.j, jat(&g.j, jget(&g.j, g.root, "nodes"), 0), "rotation");
        if (up == 1) {
            ASSERT_EQ(rot, -1);
        } else {
            /* the rotation takes the up axis to +Y: for z, a -90 degree turn
             * about x; for x, +90 degrees about z */
            qx = jnum(&g.j, jat(&g.j, rot, 0));
            qz = jnum(&g.j, jat(&g.j, rot, 2));
            ASSERT_NEAR(jnum(&g.j, jat(&g.j, rot, 3)), sqrt(0.5), 1e-15);
            ASSERT_NEAR(up == 2 ? qx : qz, up == 2 ? -sqrt(0.5) : sqrt(0.5), 1e-15);
            ASSERT_EQ(up == 2 ? qz : qx, 0);
        }
        gltf_free(&g);
        free(b.data);
    }
    /* an older, shorter struct without up_axis: +Y */
    MDC_WRITE_PARAMS_INIT(&wp);
    wp.up_axis = 2;
    wp.struct_size = offsetof(mdc_write_params, up_axis);
    ASSERT_STATUS(write_mem(m, MDC_FORMAT_GLB, NULL, &wp, &b, NULL), MDC_OK);
    ASSERT_TRUE(gltf_parse(b.data, b.size, &g));
    ASSERT_EQ(jget(&g.j, jat(&g.j, jget(&g.j, g.root, "nodes"), 0), "rotation"), -1);
    gltf_free(&g);
    free(b.data);
    MDC_WRITE_PARAMS_INIT(&wp);
    wp.up_axis = 3;
    ASSERT_STATUS(write_mem(m, MDC_FORMAT_GLTF, NULL, &wp, &b, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_EQ(b.size, 0);
    ASSERT_TRUE(strstr(d.message, "up_axis") != NULL);
    free(b.data);
    mdc_mesh_free(m);
}

TEST(failures_are_precise)
{
    const double p[9] = {0, 0, 0, 1e39, 0, 0, 0, 1, 0};
    const uint32_t t[3] = {0, 1, 2};
    mdc_mesh *big = NULL, *m = read_data("cow.obj");
    mdc_mesh_params mp;
    mdc_diag d;
    bytes b;
    ASSERT_TRUE(m != NULL);
    /* beyond float32: refused before any byte goes out (no cleanup, whose
     * weld would join the two small corners of this huge triangle) */
    MDC_MESH_PARAMS_INIT(&mp);
    mp.cleanup = 0;
    ASSERT_STATUS(mdc_mesh_create(p, MDC_FLOAT64, 3, 0, t, 1, &mp, &big, NULL), MDC_OK);
    ASSERT_STATUS(write_mem(big, MDC_FORMAT_GLB, NULL, NULL, &b, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_EQ(b.size, 0);
    ASSERT_EQ(d.face, 0);
    ASSERT_TRUE(strstr(d.message, "32-bit") != NULL);
    free(b.data);
    /* a sink that refuses, at the start and in the middle of the buffer */
    for (long after = 0; after < 100000; after += 30000) {
        b = bytes_new();
        b.fail_after = after;
        ASSERT_STATUS(mdc_mesh_write(m, MDC_FORMAT_GLTF, NULL, NULL, bytes_sink, &b, &d), MDC_ERROR_IO);
        free(b.data);
    }
    /* glTF is not read */
    {
        bytes g;
        mdc_mesh *r = NULL;
        ASSERT_STATUS(write_mem(m, MDC_FORMAT_GLB, NULL, NULL, &g, NULL), MDC_OK);
        ASSERT_STATUS(mdc_mesh_read_memory(g.data, g.size, MDC_FORMAT_GLB, NULL, &r, &d), MDC_ERROR_UNSUPPORTED);
        ASSERT_TRUE(r == NULL);
        ASSERT_STATUS(mdc_mesh_read_memory(g.data, g.size, MDC_FORMAT_AUTO, NULL, &r, &d),
                      MDC_ERROR_UNKNOWN_FORMAT);
        free(g.data);
    }
    mdc_mesh_free(big);
    mdc_mesh_free(m);
}

TEST(allocation_failure_each_call)
{
    mdc_mesh *m = read_data("cow.obj"), *mine = NULL;
    mdc_mesh_params mp;
    mdc_allocator al;
    test_alloc ta;
    uint32_t *labels;
    size_t nf;
    long calls;
    ASSERT_TRUE(m != NULL);
    nf = mdc_mesh_triangle_count(m);
    labels = (uint32_t *)malloc(nf * sizeof *labels);
    ASSERT_TRUE(labels != NULL);
    for (size_t t = 0; t < nf; ++t) labels[t] = (uint32_t)(t % 5);
    al = test_alloc_make(&ta, -1);
    MDC_MESH_PARAMS_INIT(&mp);
    mp.allocator = &al;
    ASSERT_STATUS(mdc_mesh_create(mdc_mesh_positions(m), MDC_FLOAT64, mdc_mesh_vertex_count(m), 0,
                                  mdc_mesh_triangles(m), nf, &mp, &mine, NULL),
                  MDC_OK);
    {
        long before = ta.count;
        bytes b;
        ASSERT_STATUS(write_mem(mine, MDC_FORMAT_GLB, labels, NULL, &b, NULL), MDC_OK);
        free(b.data);
        calls = ta.count - before;
    }
    ASSERT_TRUE(calls >= 8);
    for (long k = 0; k < calls; ++k) {
        long live = ta.live;
        bytes b;
        mdc_diag d;
        ta.fail_at = ta.count + k;
        ASSERT_STATUS(write_mem(mine, k % 2 ? MDC_FORMAT_GLTF : MDC_FORMAT_GLB, labels, NULL, &b, &d),
                      MDC_ERROR_OUT_OF_MEMORY);
        ASSERT_EQ(b.size, 0);
        ASSERT_EQ(ta.live, live);
        free(b.data);
        ta.fail_at = -1;
    }
    free(labels);
    mdc_mesh_free(mine);
    ASSERT_EQ(ta.live, 0);
    mdc_mesh_free(m);
}

TEST(skeleton_as_lines)
{
    mdc_mesh *m = read_data("cow.obj");
    mdc_decomp *dc = NULL;
    mdc_diag d;
    bytes b;
    gltf g;
    size_t ne;
    const uint32_t *ev;
    const uint8_t *kind;
    ASSERT_TRUE(m != NULL);
    ASSERT_STATUS(mdc_decompose(m, NULL, &dc, NULL), MDC_OK);
    ne = mdc_skeleton_edge_count(dc);
    ev = mdc_skeleton_edges(dc);
    kind = mdc_skeleton_edge_kinds(dc);
    for (int f = MDC_FORMAT_GLB; f <= MDC_FORMAT_GLTF; ++f) {
        int prims, k = 0, p = 0;
        b = bytes_new();
        ASSERT_STATUS(mdc_skeleton_write(dc, (mdc_format)f, NULL, bytes_sink, &b, NULL), MDC_OK);
        ASSERT_TRUE(gltf_parse(b.data, b.size, &g));
        prims = jget(&g.j, jat(&g.j, jget(&g.j, g.root, "meshes"), 0), "primitives");
        ASSERT_TRUE(prims >= 0);
        /* skeletal edges, then virtual ones, each kind in its own
         * primitive, in the library's order, over the skeleton vertices */
        for (int want = 0; want < 2; ++want) {
            size_t n = 0, cnt, np;
            int ct, nc, pt, pc;
            int prim = jat(&g.j, prims, p);
            const unsigned char *I = accessor(&g, (int)jnum(&g.j, jget(&g.j, prim, "indices")), &cnt, &ct, &nc);
            const unsigned char *P =
                accessor(&g, (int)jnum(&g.j, jget(&g.j, jget(&g.j, prim, "attributes"), "POSITION")), &np, &pt, &pc);
            for (size_t e = 0; e < ne; ++e) n += (kind[e] != 0) == want;
            if (!n) continue;
            ASSERT_TRUE(I != NULL && P != NULL);
            ASSERT_EQ(jnum(&g.j, jget(&g.j, prim, "mode")), 1);
            ASSERT_EQ(np, mdc_skeleton_vertex_count(dc));
            ASSERT_EQ(cnt, 2 * n);
            ASSERT_EQ(f32_at(P, 3), (float)mdc_skeleton_positions(dc)[3]);
            k = 0;
            for (size_t e = 0; e < ne; ++e)
                if ((kind[e] != 0) == want) {
                    ASSERT_EQ(index_at(I, ct, (size_t)k), ev[2 * e]);
                    ASSERT_EQ(index_at(I, ct, (size_t)k + 1), ev[2 * e + 1]);
                    k += 2;
                }
            ++p;
        }
        ASSERT_EQ(g.j.v[prims].count, p);
        ASSERT_TRUE(p >= 1);
        gltf_free(&g);
        free(b.data);
    }
    b = bytes_new();
    ASSERT_STATUS(mdc_skeleton_write(dc, MDC_FORMAT_OBJ, NULL, bytes_sink, &b, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_skeleton_write(NULL, MDC_FORMAT_GLB, NULL, bytes_sink, &b, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_EQ(b.size, 0);
    free(b.data);
    mdc_decomp_free(dc);
    mdc_mesh_free(m);
}

/* ---- --emit: the files the validator checks ------------------------------------------ */

static int save(const char *dir, const char *name, const bytes *b)
{
    char path[2048];
    FILE *f;
    int bad;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    f = fopen(path, "wb");
    if (!f) return 1;
    bad = fwrite(b->data, 1, b->size, f) != b->size;
    bad |= fclose(f) != 0;
    printf("%s %zu bytes\n", path, b->size);
    return bad;
}

/* Writes NAME.glb, NAME.gltf and NAME_skeleton.glb for a decomposed mesh
 * (and NAME_split.glb with split cut triangles when split is set). */
static int emit_decomposed(const char *dir, const char *name, mdc_mesh *m, int split)
{
    mdc_decomp_params dp;
    mdc_decomp *dc = NULL;
    uint32_t *labels = NULL;
    char file[512];
    int bad = 0;
    bytes b;
    MDC_DECOMP_PARAMS_INIT(&dp);
    dp.split_cut_triangles = split;
    if (mdc_decompose(m, &dp, &dc, NULL) != MDC_OK) return 1;
    if (split) {
        mdc_split_mesh sm;
        mdc_mesh_params mp;
        mdc_mesh *cut = NULL;
        sm.struct_size = sizeof sm;
        MDC_MESH_PARAMS_INIT(&mp);
        mp.cleanup = 0;
        bad = mdc_decomp_get_split_mesh(dc, &sm) != MDC_OK ||
              mdc_mesh_create(sm.positions, MDC_FLOAT64, sm.vertex_count, 0, sm.triangles, sm.triangle_count, &mp,
                              &cut, NULL) != MDC_OK;
        if (!bad) {
            snprintf(file, sizeof file, "%s_split.glb", name);
            bad = write_mem(cut, MDC_FORMAT_GLB, sm.labels, NULL, &b, NULL) != MDC_OK || save(dir, file, &b);
            free(b.data);
        }
        mdc_mesh_free(cut);
        mdc_decomp_free(dc);
        return bad;
    }
    labels = kept_labels(m, dc);
    for (int f = MDC_FORMAT_GLB; !bad && f <= MDC_FORMAT_GLTF; ++f) {
        snprintf(file, sizeof file, "%s.%s", name, f == MDC_FORMAT_GLB ? "glb" : "gltf");
        bad = write_mem(m, (mdc_format)f, labels, NULL, &b, NULL) != MDC_OK || save(dir, file, &b);
        free(b.data);
    }
    if (!bad) {
        mdc_write_params wp;
        MDC_WRITE_PARAMS_INIT(&wp);
        wp.up_axis = 2;
        snprintf(file, sizeof file, "%s_skeleton.glb", name);
        b = bytes_new();
        bad = mdc_skeleton_write(dc, MDC_FORMAT_GLB, &wp, bytes_sink, &b, NULL) != MDC_OK || save(dir, file, &b);
        free(b.data);
    }
    free(labels);
    mdc_decomp_free(dc);
    return bad;
}

static int emit(const char *dir, const char *dragon)
{
    static const char *const data[] = {"cactus", "cow", "elephant", "fandisk", "hand"};
    const double p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const double q[9] = {0, 0, 0, 1, 0, 0, 2, 0, 0};
    const uint32_t t[3] = {0, 1, 2};
    mdc_mesh *m = NULL;
    int bad = 0;
    for (size_t i = 0; !bad && i < sizeof data / sizeof data[0]; ++i) {
        char file[64];
        snprintf(file, sizeof file, "%s.obj", data[i]);
        m = read_data(file);
        bad = !m || emit_decomposed(dir, data[i], m, 0) || (i == 1 && emit_decomposed(dir, data[i], m, 1));
        mdc_mesh_free(m);
    }
    if (!bad) {
        bad = mdc_mesh_create(p, MDC_FLOAT64, 3, 0, t, 1, NULL, &m, NULL) != MDC_OK ||
              emit_decomposed(dir, "one_triangle", m, 0);
        mdc_mesh_free(m);
        m = NULL;
    }
    if (!bad) { /* the empty decomposition: cleanup leaves no triangle */
        bad = mdc_mesh_create(q, MDC_FLOAT64, 3, 0, t, 1, NULL, &m, NULL) != MDC_OK ||
              emit_decomposed(dir, "empty", m, 0);
        mdc_mesh_free(m);
        m = NULL;
    }
    if (!bad) {
        m = grid(300, 300);
        bad = !m || emit_decomposed(dir, "grid_90601_vertices", m, 0);
        mdc_mesh_free(m);
        m = NULL;
    }
    if (!bad && dragon) {
        bad = mdc_mesh_read_file(dragon, MDC_FORMAT_AUTO, NULL, &m, NULL) != MDC_OK ||
              emit_decomposed(dir, "dragon", m, 0);
        mdc_mesh_free(m);
    }
    if (bad) fprintf(stderr, "test_gltf --emit: could not write the files into %s\n", dir);
    return bad;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "--no-node") == 0) {
        printf("skip: node is not installed (.ci/run installs nodejs and npm)\n");
        return 77;
    }
    if (argc >= 3 && strcmp(argv[1], "--emit") == 0) return emit(argv[2], argc >= 4 ? argv[3] : NULL);
    RUN(formats_by_name);
    RUN(cow_round_trip_both_encodings);
    RUN(same_input_same_bytes);
    RUN(no_labels_and_unlabelled);
    RUN(one_triangle_and_empty);
    RUN(past_65535_vertices_32_bit_indices);
    RUN(up_axis_is_a_rotation_of_the_parent);
    RUN(failures_are_precise);
    RUN(allocation_failure_each_call);
    RUN(skeleton_as_lines);
    return TEST_FINISH();
}
