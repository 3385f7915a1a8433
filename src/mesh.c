/* Mesh model: validation, welding by spatial hashing, removal of degenerate
 * and duplicate triangles, edge adjacency (non-manifold tolerant), pinched
 * vertices, connected parts, orientability and genus.
 *
 * Based on: the preprocessing the paper assumes (Li et al., I3D 2001, end of
 * sec. 3) and the usual half-edge-free adjacency of mesh libraries. */
#include "mesh.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define NONE UINT32_MAX

void mdc_mesh_params_init(mdc_mesh_params *p, size_t struct_size)
{
    mdc_mesh_params d;
    if (!p) return;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.allocator = NULL;
    d.cleanup = 1;
    d.weld_tolerance = 1e-7;
    d.max_vertices = (uint64_t)1 << 28;
    d.max_faces = (uint64_t)1 << 28;
    d.max_polygon_vertices = 65536;
    d.max_line_length = 1u << 20;
    if (struct_size > sizeof d) struct_size = sizeof d;
    if (struct_size < sizeof(size_t)) return;
    memcpy(p, &d, struct_size);
    p->struct_size = struct_size;
}

mdc_status mdc__mesh_params_resolve(mdc_mesh_params *dst, const mdc_mesh_params *src,
                                    mdc_diag *diag)
{
    mdc_status s;
    mdc_mesh_params_init(dst, sizeof *dst);
    s = mdc__params_copy(dst, sizeof *dst, src, diag, "mdc_mesh_params");
    if (s != MDC_OK) return s;
    if (!(dst->weld_tolerance >= 0.0) || !(dst->weld_tolerance <= 1.0))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "weld_tolerance %g is outside [0, 1]", dst->weld_tolerance);
    if (dst->max_vertices > (uint64_t)UINT32_MAX - 1) dst->max_vertices = (uint64_t)UINT32_MAX - 1;
    if (dst->max_faces > (uint64_t)UINT32_MAX - 1) dst->max_faces = (uint64_t)UINT32_MAX - 1;
    if (dst->max_polygon_vertices < 3) dst->max_polygon_vertices = 3;
    if (dst->max_line_length < 16) dst->max_line_length = 16;
    return MDC_OK;
}

void mdc__frame_of(const double *pos, size_t n, mdc__frame *fr)
{
    double lo[3] = {DBL_MAX, DBL_MAX, DBL_MAX}, hi[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
    double half = 0.0;
    int e;
    for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) {
            double v = pos[3 * i + k];
            if (v < lo[k]) lo[k] = v;
            if (v > hi[k]) hi[k] = v;
        }
    if (n == 0)
        for (int k = 0; k < 3; ++k) lo[k] = hi[k] = 0.0;
    for (int k = 0; k < 3; ++k) {
        double h = hi[k] * 0.5 - lo[k] * 0.5;
        fr->center[k] = lo[k] * 0.5 + hi[k] * 0.5;
        if (h > half) half = h;
    }
    if (half > 0.0 && half <= DBL_MAX) {
        (void)frexp(half, &e);
        fr->exp = e;
    } else {
        fr->exp = 0;
    }
}

/* ---- small open-addressing tables of uint32 ids -------------------------- */

typedef struct idtable {
    uint32_t *slot;
    size_t mask;
} idtable;

static int idtable_init(const mdc__alloc *al, idtable *t, size_t expected)
{
    size_t cap = 16;
    while (cap < expected * 2) {
        if (cap > SIZE_MAX / 4) return 0;
        cap *= 2;
    }
    t->slot = (uint32_t *)mdc__malloc_array(al, cap, sizeof(uint32_t));
    if (!t->slot) return 0;
    memset(t->slot, 0xff, cap * sizeof(uint32_t));
    t->mask = cap - 1;
    return 1;
}

/* ---- welding ------------------------------------------------------------- */

/* How far ahead the weld and the duplicate pass fetch their table slots. */
#define WELD_AHEAD 8
#define DUP_AHEAD 8

typedef struct cellkey {
    int64_t c[3];
} cellkey;

/* The weld cell holding point p (cells of side 1/inv, from -2). */
static void cell_of(const double *p, double inv, cellkey *k)
{
    for (int a = 0; a < 3; ++a) k->c[a] = (int64_t)floor((p[a] + 2.0) * inv);
}

static int cell_eq(const cellkey *a, const cellkey *b)
{
    return a->c[0] == b->c[0] && a->c[1] == b->c[1] && a->c[2] == b->c[2];
}

static uint64_t cell_hash(const cellkey *k)
{
    uint64_t h = (uint64_t)k->c[0] * 0x9e3779b97f4a7c15ULL;
    h ^= (uint64_t)k->c[1] * 0xc2b2ae3d27d4eb4fULL;
    h ^= (uint64_t)k->c[2] * 0x165667b19e3779f9ULL;
    return mdc__hash64(h);
}

static uint64_t exact_hash(const double *q)
{
    uint64_t h = 0x243f6a8885a308d3ULL;
    for (int k = 0; k < 3; ++k) {
        double v = q[k] == 0.0 ? 0.0 : q[k]; /* -0 welds with +0 */
        uint64_t b;
        memcpy(&b, &v, sizeof b);
        h = mdc__hash64(h ^ b);
    }
    return h;
}

/* Welds vertices: rep[i] is the representative (lowest index among those it
 * was matched with) of vertex i. Only vertices some triangle uses take part.
 * q holds normalized positions. */
static int weld(const mdc__alloc *al, const double *q, size_t nv, const unsigned char *used,
                double tol, uint32_t *rep)
{
    idtable t;
    uint32_t *next;
    size_t nused = 0;
    for (size_t i = 0; i < nv; ++i) nused += used[i] ? 1 : 0;
    next = (uint32_t *)mdc__malloc_array(al, nv, sizeof(uint32_t));
    if (!next) return 0;
    if (!idtable_init(al, &t, nused)) {
        mdc__free(al, next);
        return 0;
    }
    if (tol <= 0.0) {
        /* exact positions: one representative per distinct position */
        for (size_t i = 0; i < nv; ++i) {
            size_t h;
            rep[i] = (uint32_t)i;
            if (!used[i]) continue;
            h = (size_t)exact_hash(q + 3 * i) & t.mask;
            for (;;) {
                uint32_t r = t.slot[h];
                if (r == NONE) {
                    t.slot[h] = (uint32_t)i;
                    break;
                }
                if (q[3 * r] == q[3 * i] && q[3 * r + 1] == q[3 * i + 1] &&
                    q[3 * r + 2] == q[3 * i + 2]) {
                    rep[i] = r;
                    break;
                }
                h = (h + 1) & t.mask;
            }
        }
    } else {
        /* Cells of 4 * tol: a point within tol of another lies in the same
         * cell or in a neighbour on a side where it is within tol of the
         * border, so most points probe one cell. The table maps a cell to
         * the first representative in it (next[] chains the others); each
         * slot keeps the top bits of the cell's hash beside the vertex, so
         * a probe rarely has to look at the vertex itself. */
        const double h = 4.0 * tol, inv = 1.0 / h, tol2 = tol * tol;
        uint64_t *slot;
        mdc__free(al, t.slot);
        t.slot = NULL;
        slot = (uint64_t *)mdc__malloc_array(al, t.mask + 1, sizeof(uint64_t));
        if (!slot) {
            mdc__free(al, next);
            return 0;
        }
        memset(slot, 0xff, (t.mask + 1) * sizeof(uint64_t));
        for (size_t i = 0; i < nv; ++i) {
            const double *p = q + 3 * i;
            cellkey base;
            int lo[3], hi[3];
            uint32_t best = NONE;
            rep[i] = (uint32_t)i;
            next[i] = NONE;
            if (i + WELD_AHEAD < nv && used[i + WELD_AHEAD]) {
                /* the table is far larger than the caches: ask for the
                 * slot of a vertex further on now, so that its probe
                 * finds it there (only a used vertex: the others may lie
                 * anywhere, and their cells beyond the integers) */
                cellkey ka;
                cell_of(q + 3 * (i + WELD_AHEAD), inv, &ka);
                MDC__PREFETCH(&slot[(size_t)cell_hash(&ka) & t.mask]);
            }
            if (!used[i]) continue;
            for (int k = 0; k < 3; ++k) {
                double x = (p[k] + 2.0) * inv, f = floor(x), frac = x - f;
                base.c[k] = (int64_t)f;
                lo[k] = frac < 0.25 ? -1 : 0;
                hi[k] = frac > 0.75 ? 1 : 0;
            }
            for (int dx = lo[0]; dx <= hi[0]; ++dx)
                for (int dy = lo[1]; dy <= hi[1]; ++dy)
                    for (int dz = lo[2]; dz <= hi[2]; ++dz) {
                        cellkey k = {{base.c[0] + dx, base.c[1] + dy, base.c[2] + dz}};
                        uint64_t hk = cell_hash(&k);
                        size_t sidx = (size_t)hk & t.mask;
                        for (;;) {
                            uint64_t e = slot[sidx];
                            uint32_t r = (uint32_t)e;
                            cellkey kr;
                            if (e == UINT64_MAX) break;
                            if ((e >> 32) == (hk >> 32)) {
                                cell_of(q + 3 * (size_t)r, inv, &kr);
                                if (cell_eq(&kr, &k)) {
                                    for (uint32_t c = r; c != NONE; c = next[c]) {
                                        const double *pc = q + 3 * (size_t)c;
                                        double d0 = pc[0] - p[0], d1 = pc[1] - p[1], d2 = pc[2] - p[2];
                                        if (d0 * d0 + d1 * d1 + d2 * d2 <= tol2 && c < best) best = c;
                                    }
                                    break;
                                }
                            }
                            sidx = (sidx + 1) & t.mask;
                        }
                    }
            if (best != NONE) {
                rep[i] = best;
                continue;
            }
            {
                /* a new representative: into its own cell's chain, which
                 * stays in increasing order */
                uint64_t hk = cell_hash(&base);
                size_t sidx = (size_t)hk & t.mask;
                for (;;) {
                    uint64_t e = slot[sidx];
                    uint32_t r = (uint32_t)e;
                    cellkey kr;
                    if (e == UINT64_MAX) {
                        slot[sidx] = (hk & 0xffffffff00000000ULL) | (uint32_t)i;
                        break;
                    }
                    if ((e >> 32) == (hk >> 32)) {
                        cell_of(q + 3 * (size_t)r, inv, &kr);
                        if (cell_eq(&kr, &base)) {
                            uint32_t c = r;
                            while (next[c] != NONE) c = next[c];
                            next[c] = (uint32_t)i;
                            break;
                        }
                    }
                    sidx = (sidx + 1) & t.mask;
                }
            }
        }
        mdc__free(al, slot);
    }
    mdc__free(al, t.slot);
    mdc__free(al, next);
    return 1;
}

/* ---- the build ----------------------------------------------------------- */

/* The hash of a triangle's sorted vertices, the key of the duplicate table. */
static uint64_t tri_key_hash(const uint32_t *s3)
{
    return mdc__hash64(mdc__hash64(((uint64_t)s3[0] << 32) | s3[1]) ^ s3[2]);
}

static void sort3(const uint32_t *t, uint32_t *o)
{
    uint32_t a = t[0], b = t[1], c = t[2], x;
    if (a > b) { x = a; a = b; b = x; }
    if (b > c) { x = b; b = c; c = x; }
    if (a > b) { x = a; a = b; b = x; }
    o[0] = a; o[1] = b; o[2] = c;
}

static void uf_union(uint32_t *parent, uint32_t a, uint32_t b)
{
    a = mdc__uf_find(parent, a);
    b = mdc__uf_find(parent, b);
    if (a == b) return;
    if (a < b) parent[b] = a;
    else parent[a] = b;
}

static void mesh_release(mdc_mesh *m)
{
    const mdc__alloc al = m->alloc;
    mdc__free(&al, m->pos);
    mdc__free(&al, m->tri);
    mdc__free(&al, m->face_map);
    mdc__free(&al, m->input_face_map);
    mdc__free(&al, m->vertex_map);
    mdc__free(&al, m->edge_v);
    mdc__free(&al, m->face_edge);
    mdc__free(&al, m->edge_face_off);
    mdc__free(&al, m->edge_face);
    mdc__free(&al, m->vert_face_off);
    mdc__free(&al, m->vert_face);
    mdc__free(&al, m->face_part);
    mdc__free(&al, m->parts);
    mdc__free(&al, m);
}

void mdc_mesh_free(mdc_mesh *mesh)
{
    if (mesh) mesh_release(mesh);
}

static double tri_area(const double *pos, const uint32_t *t)
{
    return mdc__tri_area(pos + 3 * (size_t)t[0], pos + 3 * (size_t)t[1], pos + 3 * (size_t)t[2]);
}

/* ---- adjacency ----------------------------------------------------------- */

/* One neighbour entry of a vertex: the other end w of one of its
 * triangles' edges at it. */
typedef struct nbr {
    uint32_t w;
    uint32_t t;     /* triangle */
    uint32_t li;    /* index of t in the vertex's triangle list */
    uint32_t ek;    /* edge index in t (0..2) << 1 | 1 when t runs v -> w */
} nbr;

static int nbr_less(const nbr *a, const nbr *b)
{
    if (a->w != b->w) return a->w < b->w;
    if (a->t != b->t) return a->t < b->t;
    return a->ek < b->ek;
}

/* Sorts a vertex's neighbour entries: insertion sort for the usual handful,
 * heap sort beyond (a hub vertex of a pathological mesh must not go
 * quadratic; heap sort needs no scratch and no recursion). */
static void nbr_sort(nbr *a, size_t n)
{
    if (n <= 24) {
        for (size_t i = 1; i < n; ++i) {
            nbr x = a[i];
            size_t j = i;
            while (j > 0 && nbr_less(&x, &a[j - 1])) {
                a[j] = a[j - 1];
                --j;
            }
            a[j] = x;
        }
        return;
    }
    for (size_t start = n / 2; start-- > 0;) {
        size_t r = start;
        for (;;) {
            size_t c = 2 * r + 1;
            nbr x;
            if (c >= n) break;
            if (c + 1 < n && nbr_less(&a[c], &a[c + 1])) ++c;
            if (!nbr_less(&a[r], &a[c])) break;
            x = a[r];
            a[r] = a[c];
            a[c] = x;
            r = c;
        }
    }
    for (size_t end = n; end-- > 1;) {
        nbr x = a[0];
        size_t r = 0;
        a[0] = a[end];
        a[end] = x;
        for (;;) {
            size_t c = 2 * r + 1;
            if (c >= end) break;
            if (c + 1 < end && nbr_less(&a[c], &a[c + 1])) ++c;
            if (!nbr_less(&a[r], &a[c])) break;
            x = a[r];
            a[r] = a[c];
            a[c] = x;
            r = c;
        }
    }
}

/* Union-find over triangles that also tracks, for each triangle, whether
 * its orientation must flip relative to its root's to agree with it. */
static uint32_t pf_find(uint32_t *par, uint8_t *pty, uint32_t x, uint8_t *px)
{
    uint32_t r = x, y = x;
    uint8_t p = 0, acc;
    while (par[r] != r) {
        p ^= pty[r];
        r = par[r];
    }
    acc = p;
    while (par[y] != y) {
        uint32_t nx = par[y];
        uint8_t py = pty[y];
        par[y] = r;
        pty[y] = acc;
        acc ^= py;
        y = nx;
    }
    *px = p;
    return r;
}

/* Joins triangles a and b with relative flip `rel`; returns 0 when that
 * contradicts what is known (the part cannot be oriented). */
static int pf_union(uint32_t *par, uint8_t *pty, uint32_t a, uint32_t b, uint8_t rel)
{
    uint8_t pa, pb;
    uint32_t ra = pf_find(par, pty, a, &pa), rb = pf_find(par, pty, b, &pb);
    if (ra == rb) return (pa ^ pb) == rel;
    if (ra < rb) {
        par[rb] = ra;
        pty[rb] = (uint8_t)(pa ^ pb ^ rel);
    } else {
        par[ra] = rb;
        pty[ra] = (uint8_t)(pa ^ pb ^ rel);
    }
    return 1;
}

/* Edges, edge -> triangles, statistics, pinched vertices, orientability and
 * parts in one pass over the vertices: each vertex's neighbour entries are
 * gathered from its own triangle list and sorted, which gives in one go the
 * edges it is the smaller end of (numbered by smaller end, then larger), the
 * fans around it, and the orientation relation across each manifold edge.
 * Every access but the per-vertex gather is sequential. */
static mdc_status build_adjacency(mdc_mesh *m, mdc_diag *diag)
{
    const mdc__alloc *al = &m->alloc;
    const size_t nf = m->nf, nv = m->nv;
    size_t ne = 0, cap_e, maxdeg = 0;
    uint32_t *vpar = NULL, *fpar = NULL, *fill = NULL, *ecnt = NULL, *lpar = NULL, *pnum = NULL;
    uint8_t *fpty = NULL, *fbad = NULL;
    nbr *nb = NULL;
    mdc_status st = MDC_ERROR_OUT_OF_MEMORY;

    /* vertex -> triangles, by counting (triangles in increasing order) */
    m->vert_face_off = (uint32_t *)mdc__calloc_array(al, nv + 1, sizeof(uint32_t));
    m->vert_face = (uint32_t *)mdc__malloc_array(al, nf ? nf : 1, 3 * sizeof(uint32_t));
    m->face_edge = (uint32_t *)mdc__malloc_array(al, nf ? nf : 1, 3 * sizeof(uint32_t));
    fill = (uint32_t *)mdc__malloc_array(al, nv + 1, sizeof(uint32_t));
    if (!m->vert_face_off || !m->vert_face || !m->face_edge || !fill) goto done;
    for (size_t i = 0; i < 3 * nf; ++i) m->vert_face_off[m->tri[i] + 1]++;
    for (size_t v = 0; v < nv; ++v) {
        size_t d = m->vert_face_off[v + 1];
        if (d > maxdeg) maxdeg = d;
        m->vert_face_off[v + 1] += m->vert_face_off[v];
    }
    memcpy(fill, m->vert_face_off, nv * sizeof(uint32_t));
    for (size_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            uint32_t v = m->tri[3 * f + (size_t)k];
            /* a triangle with a repeated vertex is listed once per vertex */
            if ((k == 1 && v == m->tri[3 * f]) || (k == 2 && (v == m->tri[3 * f] || v == m->tri[3 * f + 1])))
                continue;
            m->vert_face[fill[v]++] = (uint32_t)f;
        }
    /* close the gaps left by repeated vertices */
    {
        size_t w = 0;
        for (size_t v = 0; v < nv; ++v) {
            size_t b = m->vert_face_off[v], e = fill[v];
            m->vert_face_off[v] = (uint32_t)w;
            for (size_t i = b; i < e; ++i) m->vert_face[w++] = m->vert_face[i];
        }
        m->vert_face_off[nv] = (uint32_t)w;
    }
    mdc__free(al, fill);
    fill = NULL;

    cap_e = nf + nf / 2 + 16;
    m->edge_v = (uint32_t *)mdc__malloc_array(al, cap_e, 2 * sizeof(uint32_t));
    ecnt = (uint32_t *)mdc__malloc_array(al, cap_e, sizeof(uint32_t));
    nb = (nbr *)mdc__malloc_array(al, 2 * maxdeg + 2, sizeof(nbr));
    lpar = (uint32_t *)mdc__malloc_array(al, maxdeg + 1, sizeof(uint32_t));
    vpar = (uint32_t *)mdc__malloc_array(al, nv ? nv : 1, sizeof(uint32_t));
    fpar = (uint32_t *)mdc__malloc_array(al, nf ? nf : 1, sizeof(uint32_t));
    fpty = (uint8_t *)mdc__calloc_array(al, nf ? nf : 1, 1);
    fbad = (uint8_t *)mdc__calloc_array(al, nf ? nf : 1, 1);
    if (!m->edge_v || !ecnt || !nb || !lpar || !vpar || !fpar || !fpty || !fbad) goto done;
    for (size_t v = 0; v < nv; ++v) vpar[v] = (uint32_t)v;
    for (size_t f = 0; f < nf; ++f) fpar[f] = (uint32_t)f;

    for (size_t v = 0; v < nv; ++v) {
        const uint32_t b = m->vert_face_off[v], d = m->vert_face_off[v + 1] - b;
        size_t n = 0, groups = 0;
        if (d == 0) continue;
        for (uint32_t i = 0; i < d; ++i) {
            uint32_t t = m->vert_face[b + i];
            lpar[i] = i;
            for (uint32_t k = 0; k < 3; ++k) {
                uint32_t k1 = k == 2 ? 0 : k + 1, k2 = k == 0 ? 2 : k - 1;
                if (m->tri[3 * (size_t)t + k] != v) continue;
                nb[n].w = m->tri[3 * (size_t)t + k1];
                nb[n].t = t;
                nb[n].li = i;
                nb[n].ek = (k << 1) | 1u;
                ++n;
                nb[n].w = m->tri[3 * (size_t)t + k2];
                nb[n].t = t;
                nb[n].li = i;
                nb[n].ek = k2 << 1;
                ++n;
            }
        }
        nbr_sort(nb, n);
        for (size_t i = 0; i < n;) {
            size_t j = i + 1;
            uint32_t w = nb[i].w;
            while (j < n && nb[j].w == w) ++j;
            /* triangles meeting along the edge (v, w) are one fan at v */
            for (size_t k = i + 1; k < j; ++k) {
                uint32_t x = nb[i].li, y = nb[k].li;
                while (lpar[x] != x) x = lpar[x];
                while (lpar[y] != y) y = lpar[y];
                if (x != y) lpar[x > y ? x : y] = x < y ? x : y;
            }
            if (w >= v) {
                /* v is the smaller end: the edge is made here. A triangle
                 * with a repeated vertex can list it twice (entries are
                 * sorted by triangle within the edge): count triangles. */
                uint32_t c = 1;
                size_t i2 = j;
                for (size_t k = i + 1; k < j; ++k)
                    if (nb[k].t != nb[k - 1].t) {
                        if (c == 1) i2 = k;
                        ++c;
                    }
                if (ne == cap_e) {
                    size_t nc = cap_e + cap_e / 2;
                    uint32_t *a1 = (uint32_t *)mdc__realloc_array(al, m->edge_v, nc, 2 * sizeof(uint32_t));
                    uint32_t *a2;
                    if (!a1) goto done;
                    m->edge_v = a1;
                    a2 = (uint32_t *)mdc__realloc_array(al, ecnt, nc, sizeof(uint32_t));
                    if (!a2) goto done;
                    ecnt = a2;
                    cap_e = nc;
                }
                m->edge_v[2 * ne] = (uint32_t)v;
                m->edge_v[2 * ne + 1] = w;
                ecnt[ne] = c;
                for (size_t k = i; k < j; ++k) m->face_edge[3 * (size_t)nb[k].t + (nb[k].ek >> 1)] = (uint32_t)ne;
                if (w != v) {
                    if (c == 1) m->stats.boundary_edges++;
                    else if (c >= 3) m->stats.nonmanifold_edges++;
                    else {
                        /* two triangles: consistent when they run the edge
                         * oppositely; either way it fixes their relative
                         * orientation */
                        uint8_t same = (uint8_t)((nb[i].ek & 1u) == (nb[i2].ek & 1u));
                        if (same) m->stats.inconsistent_edges++;
                        if (!pf_union(fpar, fpty, nb[i].t, nb[i2].t, same)) fbad[nb[i].t] = 1;
                    }
                }
                ++ne;
            }
            i = j;
        }
        for (uint32_t i = 0; i < d; ++i)
            if (lpar[i] == i) ++groups;
        if (groups > 1) m->stats.nonmanifold_vertices++;
    }
    m->ne = ne;
    m->stats.edges = ne;
    if (ne < cap_e) {
        uint32_t *shrunk = (uint32_t *)mdc__realloc_array(al, m->edge_v, ne ? ne : 1, 2 * sizeof(uint32_t));
        if (shrunk) m->edge_v = shrunk;
    }
    /* edges with three or more triangles make their part non-orientable
     * for this purpose (the orientation is not defined there) */
    if (m->stats.nonmanifold_edges > 0)
        for (size_t f = 0; f < nf; ++f)
            for (int k = 0; k < 3; ++k)
                if (ecnt[m->face_edge[3 * f + (size_t)k]] > 2) fbad[f] = 1;

    /* edge -> triangles, in increasing triangle order */
    m->edge_face_off = (uint32_t *)mdc__malloc_array(al, ne + 1, sizeof(uint32_t));
    m->edge_face = (uint32_t *)mdc__malloc_array(al, nf ? nf : 1, 3 * sizeof(uint32_t));
    if (!m->edge_face_off || !m->edge_face) goto done;
    m->edge_face_off[0] = 0;
    for (size_t e = 0; e < ne; ++e) m->edge_face_off[e + 1] = m->edge_face_off[e] + ecnt[e];
    memcpy(ecnt, m->edge_face_off, ne * sizeof(uint32_t));
    for (size_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            uint32_t e = m->face_edge[3 * f + (size_t)k];
            /* a degenerate triangle lists a repeated edge once */
            if (k > 0 && m->face_edge[3 * f] == e) continue;
            if (k > 1 && m->face_edge[3 * f + 1] == e) continue;
            m->edge_face[ecnt[e]++] = (uint32_t)f;
        }

    /* parts: triangles joined through shared vertices, numbered in order of
     * their lowest triangle */
    m->face_part = (uint32_t *)mdc__malloc_array(al, nf ? nf : 1, sizeof(uint32_t));
    pnum = (uint32_t *)mdc__calloc_array(al, nv ? nv : 1, sizeof(uint32_t));
    if (!m->face_part || !pnum) goto done;
    for (size_t f = 0; f < nf; ++f) {
        /* triangles with a repeated vertex still join their corners */
        uf_union(vpar, m->tri[3 * f], m->tri[3 * f + 1]);
        uf_union(vpar, m->tri[3 * f], m->tri[3 * f + 2]);
    }
    {
        size_t np = 0;
        for (size_t f = 0; f < nf; ++f) {
            uint32_t r = mdc__uf_find(vpar, m->tri[3 * f]);
            if (pnum[r] == 0) pnum[r] = (uint32_t)++np;
            m->face_part[f] = pnum[r] - 1;
        }
        m->nparts = np;
        m->parts = (mdc__part *)mdc__calloc_array(al, np ? np : 1, sizeof(mdc__part));
        if (!m->parts) goto done;
        for (size_t p = 0; p < np; ++p) {
            m->parts[p].closed = 1;
            m->parts[p].orientable = 1;
        }
        for (size_t f = 0; f < nf; ++f) {
            mdc__part *p = &m->parts[m->face_part[f]];
            p->triangles++;
            p->area += tri_area(m->pos, m->tri + 3 * f);
            if (fbad[f]) p->orientable = 0;
        }
        for (size_t v = 0; v < nv; ++v)
            if (m->vert_face_off[v + 1] > m->vert_face_off[v])
                m->parts[m->face_part[m->vert_face[m->vert_face_off[v]]]].vertices++;
        for (size_t e = 0; e < ne; ++e) {
            uint32_t c = m->edge_face_off[e + 1] - m->edge_face_off[e];
            mdc__part *p = &m->parts[m->face_part[m->edge_face[m->edge_face_off[e]]]];
            p->edges++;
            if (c != 2) p->closed = 0;
        }
        for (size_t p = 0; p < np; ++p) {
            mdc__part *pp = &m->parts[p];
            pp->euler = (int64_t)pp->vertices - (int64_t)pp->edges + (int64_t)pp->triangles;
            pp->genus = (pp->closed && pp->orientable && (2 - pp->euler) % 2 == 0 && pp->euler <= 2)
                            ? (2 - pp->euler) / 2 : -1;
            if (pp->closed) m->stats.closed_parts++;
        }
        m->stats.parts = np;
    }
    st = MDC_OK;
done:
    mdc__free(al, fill);
    mdc__free(al, ecnt);
    mdc__free(al, nb);
    mdc__free(al, lpar);
    mdc__free(al, vpar);
    mdc__free(al, fpar);
    mdc__free(al, fpty);
    mdc__free(al, fbad);
    mdc__free(al, pnum);
    if (st != MDC_OK) mdc__fail_simple(diag, st, "out of memory building the mesh adjacency");
    return st;
}

mdc_status mdc__mesh_build(const mdc__alloc *al, const mdc_mesh_params *params,
                           double *pos, size_t nv, uint32_t *tri, size_t nf,
                           mdc_format format, mdc_mesh **out, mdc_diag *diag)
{
    mdc_mesh *m = NULL;
    mdc_status st = MDC_ERROR_OUT_OF_MEMORY;
    unsigned char *used = NULL;
    uint32_t *rep = NULL;
    double *q = NULL;
    mdc__buf degen = {NULL, 0, 0}; /* dropped degenerate faces: f, v0, v1, v2 */
    uint64_t *dslot = NULL;
    size_t dmask = 0;

    if (nf == 0) {
        st = mdc__fail_simple(diag, MDC_ERROR_EMPTY_MESH, "the mesh has no triangles");
        goto fail;
    }
    if ((uint64_t)nv > params->max_vertices) {
        st = mdc__fail_simple(diag, MDC_ERROR_LIMIT_EXCEEDED,
                              "%zu vertices exceed max_vertices %llu", nv,
                              (unsigned long long)params->max_vertices);
        goto fail;
    }
    if ((uint64_t)nf > params->max_faces) {
        st = mdc__fail_simple(diag, MDC_ERROR_LIMIT_EXCEEDED,
                              "%zu triangles exceed max_faces %llu", nf,
                              (unsigned long long)params->max_faces);
        goto fail;
    }
    for (size_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k)
            if (tri[3 * f + k] >= nv) {
                st = mdc__fail(diag, MDC_ERROR_INDEX_OUT_OF_RANGE, MDC_DIAG_NONE, MDC_DIAG_NONE, f,
                               "triangle %zu uses vertex %u but there are %zu vertices", f,
                               tri[3 * f + k], nv);
                goto fail;
            }
    for (size_t i = 0; i < 3 * nv; ++i)
        if (!isfinite(pos[i])) {
            st = mdc__fail_simple(diag, MDC_ERROR_NON_FINITE,
                                  "vertex %zu has a non-finite coordinate", i / 3);
            goto fail;
        }

    m = (mdc_mesh *)mdc__calloc_array(al, 1, sizeof *m);
    if (!m) goto fail;
    m->alloc = *al;
    m->format = format;
    m->input_nv = nv;
    m->input_nf = nf;
    m->stats.struct_size = sizeof m->stats;
    m->stats.input_vertices = nv;
    m->stats.input_faces = nf;

    if (!params->cleanup) {
        m->pos = pos;
        m->tri = tri;
        pos = NULL;
        tri = NULL;
        m->nv = nv;
        m->nf = nf;
        m->face_map = (uint32_t *)mdc__malloc_array(al, nf, sizeof(uint32_t));
        m->input_face_map = (uint32_t *)mdc__malloc_array(al, nf, sizeof(uint32_t));
        m->vertex_map = (uint32_t *)mdc__malloc_array(al, nv ? nv : 1, sizeof(uint32_t));
        if (!m->face_map || !m->input_face_map || !m->vertex_map) goto fail;
        for (size_t f = 0; f < nf; ++f) m->face_map[f] = m->input_face_map[f] = (uint32_t)f;
        for (size_t v = 0; v < nv; ++v) m->vertex_map[v] = (uint32_t)v;
        {
            unsigned char *u = (unsigned char *)mdc__calloc_array(al, nv ? nv : 1, 1);
            if (!u) goto fail;
            for (size_t i = 0; i < 3 * nf; ++i) u[m->tri[i]] = 1;
            for (size_t v = 0; v < nv; ++v) m->stats.unreferenced_vertices += !u[v];
            mdc__free(al, u);
        }
    } else {
        mdc__frame fr;
        double lo[3] = {DBL_MAX, DBL_MAX, DBL_MAX}, hi[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX}, dn = 0.0, tol;
        size_t kept_v = 0, kept_f = 0;
        used = (unsigned char *)mdc__calloc_array(al, nv ? nv : 1, 1);
        rep = (uint32_t *)mdc__malloc_array(al, nv ? nv : 1, sizeof(uint32_t));
        q = (double *)mdc__malloc_array(al, nv ? nv : 1, 3 * sizeof(double));
        m->face_map = (uint32_t *)mdc__malloc_array(al, nf, sizeof(uint32_t));
        m->input_face_map = (uint32_t *)mdc__malloc_array(al, nf, sizeof(uint32_t));
        m->vertex_map = (uint32_t *)mdc__malloc_array(al, nv ? nv : 1, sizeof(uint32_t));
        if (!used || !rep || !q || !m->face_map || !m->input_face_map || !m->vertex_map) goto fail;
        for (size_t i = 0; i < 3 * nf; ++i) used[tri[i]] = 1;
        /* the frame of the used vertices; the tolerance in that frame */
        {
            size_t j = 0;
            for (size_t v = 0; v < nv; ++v)
                if (used[v]) {
                    memcpy(q + 3 * j, pos + 3 * v, 3 * sizeof(double));
                    ++j;
                }
            mdc__frame_of(q, j, &fr);
            for (size_t v = 0; v < nv; ++v) mdc__frame_apply(&fr, pos + 3 * v, q + 3 * v);
            for (size_t v = 0; v < nv; ++v)
                if (used[v])
                    for (int k = 0; k < 3; ++k) {
                        if (q[3 * v + k] < lo[k]) lo[k] = q[3 * v + k];
                        if (q[3 * v + k] > hi[k]) hi[k] = q[3 * v + k];
                    }
            for (int k = 0; k < 3; ++k) dn += (hi[k] - lo[k]) * (hi[k] - lo[k]);
            dn = sqrt(dn);
        }
        tol = params->weld_tolerance * dn;
        if (params->weld_tolerance < 1e-15) tol = 0.0;
        /* tolerance 0 compares the positions as given: the frame's rounding
         * could make two points apart equal */
        if (!weld(al, tol > 0.0 ? q : pos, nv, used, tol, rep)) goto fail;
        for (size_t v = 0; v < nv; ++v)
            if (used[v] && rep[v] != v) m->stats.welded_vertices++;

        /* remap, drop degenerate and duplicate triangles (in place) */
        /* duplicate triangles: a table of kept triangles keyed by their
         * sorted vertices, each slot with the key's hash tag beside it */
        {
            size_t cap = 16;
            while (cap < 2 * nf) cap *= 2;
            dslot = (uint64_t *)mdc__malloc_array(al, cap, sizeof(uint64_t));
            if (!dslot) goto fail;
            memset(dslot, 0xff, cap * sizeof(uint64_t));
            dmask = cap - 1;
        }
        for (size_t f = 0; f < nf; ++f) {
            uint32_t t3[3], s3[3];
            if (f + DUP_AHEAD < nf) {
                /* the slot of a face further on, as in weld() (the faces
                 * ahead are not rewritten yet) */
                uint32_t a3[3], as[3];
                for (int k = 0; k < 3; ++k) a3[k] = rep[tri[3 * (f + DUP_AHEAD) + k]];
                sort3(a3, as);
                MDC__PREFETCH(&dslot[(size_t)tri_key_hash(as) & dmask]);
            }
            for (int k = 0; k < 3; ++k) t3[k] = rep[tri[3 * f + k]];
            m->input_face_map[f] = NONE;
            if (t3[0] == t3[1] || t3[1] == t3[2] || t3[0] == t3[2]) {
                m->stats.dropped_repeated_vertex++;
                if (!mdc__buf_append(al, &degen, (uint32_t[4]){(uint32_t)f, t3[0], t3[1], t3[2]},
                                     4 * sizeof(uint32_t)))
                    goto fail;
                continue;
            }
            {
                const double *a = q + 3 * t3[0], *b = q + 3 * t3[1], *c = q + 3 * t3[2];
                double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
                double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
                double x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2],
                       z = u[0] * w[1] - u[1] * w[0];
                if (x == 0.0 && y == 0.0 && z == 0.0) {
                    m->stats.dropped_zero_area++;
                    if (!mdc__buf_append(al, &degen, (uint32_t[4]){(uint32_t)f, t3[0], t3[1], t3[2]},
                                         4 * sizeof(uint32_t)))
                        goto fail;
                    continue;
                }
            }
            sort3(t3, s3);
            {
                uint64_t hk = tri_key_hash(s3);
                size_t h = (size_t)hk & dmask;
                int dup = 0;
                for (;;) {
                    uint64_t e = dslot[h];
                    uint32_t g = (uint32_t)e, o3[3];
                    if (e == UINT64_MAX) break;
                    if ((e >> 32) == (hk >> 32)) {
                        sort3(tri + 3 * (size_t)g, o3);
                        if (o3[0] == s3[0] && o3[1] == s3[1] && o3[2] == s3[2]) {
                            dup = 1;
                            m->input_face_map[f] = g; /* kept index */
                            break;
                        }
                    }
                    h = (h + 1) & dmask;
                }
                if (dup) {
                    m->stats.dropped_duplicate++;
                    continue;
                }
                /* keep: compact in place (kept_f <= f) */
                for (int k = 0; k < 3; ++k) tri[3 * kept_f + k] = t3[k];
                dslot[h] = (hk & 0xffffffff00000000ULL) | (uint32_t)kept_f;
                m->face_map[kept_f] = (uint32_t)f;
                m->input_face_map[f] = (uint32_t)kept_f;
                ++kept_f;
            }
        }
        mdc__free(al, dslot);
        dslot = NULL;

        /* compact vertices: representatives that a kept triangle uses, in
         * input order */
        memset(used, 0, nv ? nv : 1);
        for (size_t i = 0; i < 3 * kept_f; ++i) used[tri[i]] = 1;
        for (size_t v = 0; v < nv; ++v) {
            m->vertex_map[v] = NONE;
            if (used[v]) {
                m->vertex_map[v] = (uint32_t)kept_v;
                if (kept_v != v) memmove(pos + 3 * kept_v, pos + 3 * v, 3 * sizeof(double));
                ++kept_v;
            }
        }
        {
            /* a welded vertex maps where its representative went */
            for (size_t v = 0; v < nv; ++v)
                if (rep[v] != v) m->vertex_map[v] = m->vertex_map[rep[v]];
        }
        for (size_t i = 0; i < 3 * kept_f; ++i) tri[i] = m->vertex_map[tri[i]];
        {
            /* unreferenced: input vertices that map nowhere */
            for (size_t v = 0; v < nv; ++v) m->stats.unreferenced_vertices += m->vertex_map[v] == NONE;
        }
        m->nv = kept_v;
        m->nf = kept_f;
        m->pos = (double *)mdc__realloc_array(al, pos, kept_v ? kept_v : 1, 3 * sizeof(double));
        if (!m->pos) goto fail;
        pos = NULL;
        m->tri = (uint32_t *)mdc__realloc_array(al, tri, kept_f ? kept_f : 1, 3 * sizeof(uint32_t));
        if (!m->tri) goto fail;
        tri = NULL;
        if (kept_f < nf) {
            uint32_t *fm = (uint32_t *)mdc__realloc_array(al, m->face_map, kept_f ? kept_f : 1, sizeof(uint32_t));
            if (fm) m->face_map = fm;
        }
        mdc__free(al, q);
        q = NULL;
        mdc__free(al, rep);
        rep = NULL;
        mdc__free(al, used);
        used = NULL;
    }
    m->stats.vertices = m->nv;
    m->stats.faces = m->nf;
    for (int k = 0; k < 3; ++k) {
        m->stats.bbox_min[k] = m->nv ? DBL_MAX : 0.0;
        m->stats.bbox_max[k] = m->nv ? -DBL_MAX : 0.0;
    }
    for (size_t v = 0; v < m->nv; ++v)
        for (int k = 0; k < 3; ++k) {
            double x = m->pos[3 * v + k];
            if (x < m->stats.bbox_min[k]) m->stats.bbox_min[k] = x;
            if (x > m->stats.bbox_max[k]) m->stats.bbox_max[k] = x;
        }

    st = build_adjacency(m, diag);
    if (st != MDC_OK) {
        mdc__buf_free(al, &degen);
        mesh_release(m);
        return st;
    }

    /* Degenerate input faces stand for the lowest kept triangle that shares
     * one of their (welded) vertices. */
    {
        const uint32_t *d = (const uint32_t *)degen.data;
        size_t nd = degen.size / (4 * sizeof(uint32_t));
        for (size_t i = 0; i < nd; ++i) {
            uint32_t best = NONE;
            for (int k = 1; k < 4; ++k) {
                uint32_t v = m->vertex_map[d[4 * i + k]];
                if (v != NONE && m->vert_face_off[v + 1] > m->vert_face_off[v]) {
                    uint32_t g = m->vert_face[m->vert_face_off[v]];
                    if (g < best) best = g;
                }
            }
            m->input_face_map[d[4 * i]] = best;
        }
        mdc__buf_free(al, &degen);
    }
    *out = m;
    mdc__diag_ok(diag);
    return MDC_OK;

fail:
    if (st == MDC_ERROR_OUT_OF_MEMORY) mdc__fail_simple(diag, st, "out of memory building the mesh");
    mdc__free(al, used);
    mdc__free(al, rep);
    mdc__free(al, q);
    mdc__free(al, pos);
    mdc__free(al, tri);
    mdc__buf_free(al, &degen);
    mdc__free(al, dslot);
    if (m) {
        m->alloc = *al;
        mesh_release(m);
    }
    return st;
}

/* ---- public API ---------------------------------------------------------- */

mdc_status mdc_mesh_create(const void *positions, mdc_scalar_type type, size_t vertex_count,
                           size_t stride, const uint32_t *indices, size_t triangle_count,
                           const mdc_mesh_params *params, mdc_mesh **out, mdc_diag *diag)
{
    mdc_mesh_params p;
    mdc__alloc al;
    mdc_status s;
    size_t es, n3;
    double *pos;
    uint32_t *tri;
    if (!out) return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "out is NULL");
    s = mdc__mesh_params_resolve(&p, params, diag);
    if (s != MDC_OK) return s;
    if (!mdc__alloc_init(&al, p.allocator))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "allocator lacks a function");
    if (type != MDC_FLOAT32 && type != MDC_FLOAT64)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "unknown scalar type %d", (int)type);
    es = type == MDC_FLOAT32 ? sizeof(float) : sizeof(double);
    if (stride == 0) stride = 3 * es;
    if (stride < 3 * es)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "stride %zu is smaller than one point (%zu bytes)", stride, 3 * es);
    if (triangle_count == 0) return mdc__fail_simple(diag, MDC_ERROR_EMPTY_MESH, "the mesh has no triangles");
    if ((vertex_count && !positions) || !indices)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "positions or indices is NULL");
    if ((uint64_t)vertex_count > p.max_vertices)
        return mdc__fail_simple(diag, MDC_ERROR_LIMIT_EXCEEDED, "%zu vertices exceed max_vertices %llu",
                                vertex_count, (unsigned long long)p.max_vertices);
    if ((uint64_t)triangle_count > p.max_faces)
        return mdc__fail_simple(diag, MDC_ERROR_LIMIT_EXCEEDED, "%zu triangles exceed max_faces %llu",
                                triangle_count, (unsigned long long)p.max_faces);
    if (vertex_count > 1) {
        /* the last point must lie within the address space: a stride whose
         * (vertex_count - 1) * stride wraps would read at a wild address */
        const size_t last = vertex_count - 1;
        if (last > (SIZE_MAX - 3 * es) / stride ||
            last * stride + 3 * es > UINTPTR_MAX - (uintptr_t)positions)
            return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                    "%zu points %zu bytes apart reach beyond the address space", vertex_count,
                                    stride);
    }
    if (!mdc__mul_ok(triangle_count, 3, &n3))
        return mdc__fail_simple(diag, MDC_ERROR_LIMIT_EXCEEDED, "triangle count overflows");
    pos = (double *)mdc__malloc_array(&al, vertex_count ? vertex_count : 1, 3 * sizeof(double));
    tri = (uint32_t *)mdc__malloc_array(&al, n3, sizeof(uint32_t));
    if (!pos || !tri) {
        mdc__free(&al, pos);
        mdc__free(&al, tri);
        return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory copying the mesh");
    }
    for (size_t i = 0; i < vertex_count; ++i) {
        const unsigned char *src = (const unsigned char *)positions + i * stride;
        for (int k = 0; k < 3; ++k) {
            if (type == MDC_FLOAT32) {
                float f;
                memcpy(&f, src + k * sizeof f, sizeof f);
                pos[3 * i + k] = f;
            } else {
                memcpy(&pos[3 * i + k], src + k * sizeof(double), sizeof(double));
            }
        }
    }
    memcpy(tri, indices, n3 * sizeof(uint32_t));
    return mdc__mesh_build(&al, &p, pos, vertex_count, tri, triangle_count, MDC_FORMAT_AUTO, out, diag);
}

size_t mdc_mesh_vertex_count(const mdc_mesh *m) { return m ? m->nv : 0; }
size_t mdc_mesh_triangle_count(const mdc_mesh *m) { return m ? m->nf : 0; }
const double *mdc_mesh_positions(const mdc_mesh *m) { return m ? m->pos : NULL; }
const uint32_t *mdc_mesh_triangles(const mdc_mesh *m) { return m ? m->tri : NULL; }
size_t mdc_mesh_input_vertex_count(const mdc_mesh *m) { return m ? m->input_nv : 0; }
size_t mdc_mesh_input_face_count(const mdc_mesh *m) { return m ? m->input_nf : 0; }
const uint32_t *mdc_mesh_face_map(const mdc_mesh *m) { return m ? m->face_map : NULL; }
const uint32_t *mdc_mesh_input_face_map(const mdc_mesh *m) { return m ? m->input_face_map : NULL; }
const uint32_t *mdc_mesh_vertex_map(const mdc_mesh *m) { return m ? m->vertex_map : NULL; }
mdc_format mdc_mesh_source_format(const mdc_mesh *m) { return m ? m->format : MDC_FORMAT_AUTO; }
size_t mdc_mesh_part_count(const mdc_mesh *m) { return m ? m->nparts : 0; }
const uint32_t *mdc_mesh_triangle_parts(const mdc_mesh *m) { return m ? m->face_part : NULL; }

mdc_status mdc_mesh_get_stats(const mdc_mesh *m, mdc_mesh_stats *stats)
{
    size_t n;
    if (!m || !stats) return MDC_ERROR_INVALID_ARGUMENT;
    n = stats->struct_size;
    if (n < sizeof(size_t)) return MDC_ERROR_STRUCT_SIZE;
    if (n > sizeof *stats) return MDC_ERROR_STRUCT_SIZE;
    memcpy((char *)stats + sizeof(size_t), (const char *)&m->stats + sizeof(size_t), n - sizeof(size_t));
    return MDC_OK;
}

mdc_status mdc_mesh_get_part_info(const mdc_mesh *m, size_t part, mdc_part_info *info)
{
    mdc_part_info full;
    size_t n;
    const mdc__part *p;
    if (!m || !info || part >= m->nparts) return MDC_ERROR_INVALID_ARGUMENT;
    n = info->struct_size;
    if (n < sizeof(size_t) || n > sizeof full) return MDC_ERROR_STRUCT_SIZE;
    p = &m->parts[part];
    memset(&full, 0, sizeof full);
    full.struct_size = n;
    full.triangles = p->triangles;
    full.vertices = p->vertices;
    full.edges = p->edges;
    full.euler_characteristic = p->euler;
    full.closed = p->closed;
    full.orientable = p->orientable;
    full.genus = p->genus;
    full.area = p->area;
    memcpy(info, &full, n);
    return MDC_OK;
}

size_t mdc_mesh_edge_count(const mdc_mesh *m) { return m ? m->ne : 0; }
const uint32_t *mdc_mesh_edges(const mdc_mesh *m) { return m ? m->edge_v : NULL; }
const uint32_t *mdc_mesh_triangle_edges(const mdc_mesh *m) { return m ? m->face_edge : NULL; }
const uint32_t *mdc_mesh_edge_triangles(const mdc_mesh *m, const uint32_t **offsets)
{
    if (!m) return NULL;
    if (offsets) *offsets = m->edge_face_off;
    return m->edge_face;
}
