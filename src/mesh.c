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
        fr->scale = ldexp(1.0, -e);
    } else {
        fr->scale = 1.0;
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

typedef struct cellkey {
    int64_t c[3];
} cellkey;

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
         * the first representative in it; next[] chains the others. */
        const double h = 4.0 * tol, tol2 = tol * tol;
        for (size_t i = 0; i < nv; ++i) {
            const double *p = q + 3 * i;
            cellkey base;
            int lo[3], hi[3];
            uint32_t best = NONE;
            rep[i] = (uint32_t)i;
            next[i] = NONE;
            if (!used[i]) continue;
            for (int k = 0; k < 3; ++k) {
                double f = floor((p[k] + 2.0) / h);
                double frac = (p[k] + 2.0) / h - f;
                base.c[k] = (int64_t)f;
                lo[k] = frac < 0.25 ? -1 : 0;
                hi[k] = frac > 0.75 ? 1 : 0;
            }
            for (int dx = lo[0]; dx <= hi[0]; ++dx)
                for (int dy = lo[1]; dy <= hi[1]; ++dy)
                    for (int dz = lo[2]; dz <= hi[2]; ++dz) {
                        cellkey k = {{base.c[0] + dx, base.c[1] + dy, base.c[2] + dz}};
                        size_t s = (size_t)cell_hash(&k) & t.mask;
                        for (;;) {
                            uint32_t r = t.slot[s];
                            const double *pr;
                            int same = 1;
                            if (r == NONE) break;
                            pr = q + 3 * r;
                            for (int a = 0; a < 3; ++a)
                                if ((int64_t)floor((pr[a] + 2.0) / h) != k.c[a]) same = 0;
                            if (same) {
                                for (uint32_t c = r; c != NONE; c = next[c]) {
                                    const double *pc = q + 3 * c;
                                    double d0 = pc[0] - p[0], d1 = pc[1] - p[1], d2 = pc[2] - p[2];
                                    if (d0 * d0 + d1 * d1 + d2 * d2 <= tol2 && c < best) best = c;
                                }
                                break;
                            }
                            s = (s + 1) & t.mask;
                        }
                    }
            if (best != NONE) {
                rep[i] = best;
                continue;
            }
            {
                /* a new representative: insert into its own cell */
                size_t s = (size_t)cell_hash(&base) & t.mask;
                for (;;) {
                    uint32_t r = t.slot[s];
                    const double *pr;
                    int same = 1;
                    if (r == NONE) {
                        t.slot[s] = (uint32_t)i;
                        break;
                    }
                    pr = q + 3 * r;
                    for (int a = 0; a < 3; ++a)
                        if ((int64_t)floor((pr[a] + 2.0) / h) != base.c[a]) same = 0;
                    if (same) {
                        /* append to keep the chain in increasing order */
                        uint32_t c = r;
                        while (next[c] != NONE) c = next[c];
                        next[c] = (uint32_t)i;
                        break;
                    }
                    s = (s + 1) & t.mask;
                }
            }
        }
    }
    mdc__free(al, t.slot);
    mdc__free(al, next);
    return 1;
}

/* ---- the build ----------------------------------------------------------- */

static void sort3(const uint32_t *t, uint32_t *o)
{
    uint32_t a = t[0], b = t[1], c = t[2], x;
    if (a > b) { x = a; a = b; b = x; }
    if (b > c) { x = b; b = c; c = x; }
    if (a > b) { x = a; a = b; b = x; }
    o[0] = a; o[1] = b; o[2] = c;
}

static uint32_t uf_find(uint32_t *parent, uint32_t x)
{
    uint32_t r = x;
    while (parent[r] != r) r = parent[r];
    while (parent[x] != r) {
        uint32_t n = parent[x];
        parent[x] = r;
        x = n;
    }
    return r;
}

static void uf_union(uint32_t *parent, uint32_t a, uint32_t b)
{
    a = uf_find(parent, a);
    b = uf_find(parent, b);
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
    const double *a = pos + 3 * t[0], *b = pos + 3 * t[1], *c = pos + 3 * t[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2], z = u[0] * v[1] - u[1] * v[0];
    return 0.5 * sqrt(x * x + y * y + z * z);
}

/* Edge table, vertex -> triangle lists, statistics, parts. */
static mdc_status build_adjacency(mdc_mesh *m, mdc_diag *diag)
{
    const mdc__alloc *al = &m->alloc;
    const size_t nf = m->nf, nv = m->nv;
    idtable t;
    size_t ne = 0, cap_e;
    uint32_t *parent = NULL;
    uint32_t *cnt = NULL;
    unsigned char *fans = NULL;
    mdc_status st = MDC_ERROR_OUT_OF_MEMORY;

    /* edges, numbered by first use */
    cap_e = nf < 8 ? 24 : nf * 2;
    m->face_edge = (uint32_t *)mdc__malloc_array(al, nf, 3 * sizeof(uint32_t));
    m->edge_v = (uint32_t *)mdc__malloc_array(al, cap_e, 2 * sizeof(uint32_t));
    if (!m->face_edge || !m->edge_v || !idtable_init(al, &t, cap_e)) goto done;
    for (size_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = m->tri[3 * f + k], b = m->tri[3 * f + (k + 1) % 3], x;
            size_t h;
            if (a > b) { x = a; a = b; b = x; }
            h = (size_t)mdc__hash64(((uint64_t)a << 32) | b) & t.mask;
            for (;;) {
                uint32_t e = t.slot[h];
                if (e == NONE) {
                    if (ne == cap_e) {
                        /* more edges than 2 per triangle: grow both */
                        size_t nc = cap_e * 2;
                        uint32_t *nv2 = (uint32_t *)mdc__realloc_array(al, m->edge_v, nc, 2 * sizeof(uint32_t));
                        idtable t2;
                        if (!nv2) goto done_t;
                        m->edge_v = nv2;
                        if (!idtable_init(al, &t2, nc)) goto done_t;
                        for (size_t i = 0; i < ne; ++i) {
                            size_t h2 = (size_t)mdc__hash64(((uint64_t)m->edge_v[2 * i] << 32) |
                                                            m->edge_v[2 * i + 1]) & t2.mask;
                            while (t2.slot[h2] != NONE) h2 = (h2 + 1) & t2.mask;
                            t2.slot[h2] = (uint32_t)i;
                        }
                        mdc__free(al, t.slot);
                        t = t2;
                        cap_e = nc;
                        h = (size_t)mdc__hash64(((uint64_t)a << 32) | b) & t.mask;
                        while (t.slot[h] != NONE) h = (h + 1) & t.mask;
                    }
                    t.slot[h] = (uint32_t)ne;
                    m->edge_v[2 * ne] = a;
                    m->edge_v[2 * ne + 1] = b;
                    m->face_edge[3 * f + k] = (uint32_t)ne;
                    ++ne;
                    break;
                }
                if (m->edge_v[2 * e] == a && m->edge_v[2 * e + 1] == b) {
                    m->face_edge[3 * f + k] = e;
                    break;
                }
                h = (h + 1) & t.mask;
            }
        }
    mdc__free(al, t.slot);
    t.slot = NULL;
    m->ne = ne;
    if (ne < cap_e) {
        uint32_t *shrunk = (uint32_t *)mdc__realloc_array(al, m->edge_v, ne ? ne : 1, 2 * sizeof(uint32_t));
        if (shrunk) m->edge_v = shrunk;
    }

    /* edge -> triangles and vertex -> triangles, by counting */
    m->edge_face_off = (uint32_t *)mdc__calloc_array(al, ne + 1, sizeof(uint32_t));
    m->edge_face = (uint32_t *)mdc__malloc_array(al, nf, 3 * sizeof(uint32_t));
    m->vert_face_off = (uint32_t *)mdc__calloc_array(al, nv + 1, sizeof(uint32_t));
    m->vert_face = (uint32_t *)mdc__malloc_array(al, nf, 3 * sizeof(uint32_t));
    if (!m->edge_face_off || !m->edge_face || !m->vert_face_off || !m->vert_face) goto done;
    for (size_t i = 0; i < 3 * nf; ++i) {
        m->edge_face_off[m->face_edge[i] + 1]++;
        m->vert_face_off[m->tri[i] + 1]++;
    }
    for (size_t e = 0; e < ne; ++e) m->edge_face_off[e + 1] += m->edge_face_off[e];
    for (size_t v = 0; v < nv; ++v) m->vert_face_off[v + 1] += m->vert_face_off[v];
    cnt = (uint32_t *)mdc__calloc_array(al, (ne > nv ? ne : nv) + 1, sizeof(uint32_t));
    if (!cnt) goto done;
    for (size_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            uint32_t e = m->face_edge[3 * f + k];
            m->edge_face[m->edge_face_off[e] + cnt[e]++] = (uint32_t)f;
        }
    memset(cnt, 0, ((ne > nv ? ne : nv) + 1) * sizeof(uint32_t));
    for (size_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            uint32_t v = m->tri[3 * f + k];
            m->vert_face[m->vert_face_off[v] + cnt[v]++] = (uint32_t)f;
        }

    /* edge statistics */
    for (size_t e = 0; e < ne; ++e) {
        uint32_t c = m->edge_face_off[e + 1] - m->edge_face_off[e];
        if (c == 1) m->stats.boundary_edges++;
        else if (c >= 3) m->stats.nonmanifold_edges++;
        else {
            /* two triangles: consistent when they run the edge oppositely */
            uint32_t f0 = m->edge_face[m->edge_face_off[e]], f1 = m->edge_face[m->edge_face_off[e] + 1];
            int d0 = 0, d1 = 0;
            for (int k = 0; k < 3; ++k) {
                if (m->face_edge[3 * f0 + k] == e) d0 = m->tri[3 * f0 + k] == m->edge_v[2 * e];
                if (m->face_edge[3 * f1 + k] == e) d1 = m->tri[3 * f1 + k] == m->edge_v[2 * e];
            }
            if (d0 == d1) m->stats.inconsistent_edges++;
        }
    }
    m->stats.edges = ne;

    /* pinched vertices: the triangles around a vertex form more than one
     * fan when joined through the edges at that vertex */
    {
        uint32_t maxdeg = 0;
        uint32_t *lp = NULL;
        for (size_t v = 0; v < nv; ++v) {
            uint32_t d = m->vert_face_off[v + 1] - m->vert_face_off[v];
            if (d > maxdeg) maxdeg = d;
        }
        lp = (uint32_t *)mdc__malloc_array(al, (size_t)maxdeg + 1, sizeof(uint32_t));
        if (!lp) goto done;
        for (size_t v = 0; v < nv; ++v) {
            uint32_t b = m->vert_face_off[v], d = m->vert_face_off[v + 1] - b, groups = 0;
            if (d <= 1) continue;
            for (uint32_t i = 0; i < d; ++i) lp[i] = i;
            /* edges at v of each incident triangle; join triangles sharing one.
             * Edge lists are short except at pathological hubs; an edge's
             * triangles are found through the edge table, so this is linear
             * in the number of incident corners. */
            for (uint32_t i = 0; i < d; ++i) {
                uint32_t f = m->vert_face[b + i];
                for (int k = 0; k < 3; ++k) {
                    uint32_t e = m->face_edge[3 * f + k];
                    uint32_t ea = m->edge_v[2 * e], eb = m->edge_v[2 * e + 1];
                    if (ea != v && eb != v) continue;
                    /* join f with the first triangle of this edge: all
                     * triangles of e end up in one group */
                    {
                        uint32_t g = m->edge_face[m->edge_face_off[e]];
                        /* locate g among v's triangles (sorted): binary search */
                        uint32_t lo = 0, hi = d;
                        while (lo < hi) {
                            uint32_t mid = lo + (hi - lo) / 2;
                            if (m->vert_face[b + mid] < g) lo = mid + 1;
                            else hi = mid;
                        }
                        if (lo < d && m->vert_face[b + lo] == g) uf_union(lp, i, lo);
                    }
                }
            }
            for (uint32_t i = 0; i < d; ++i)
                if (uf_find(lp, i) == i) ++groups;
            if (groups > 1) m->stats.nonmanifold_vertices++;
        }
        mdc__free(al, lp);
    }

    /* parts: triangles joined through shared vertices */
    parent = (uint32_t *)mdc__malloc_array(al, nv ? nv : 1, sizeof(uint32_t));
    m->face_part = (uint32_t *)mdc__malloc_array(al, nf ? nf : 1, sizeof(uint32_t));
    if (!parent || !m->face_part) goto done;
    for (size_t v = 0; v < nv; ++v) parent[v] = (uint32_t)v;
    for (size_t f = 0; f < nf; ++f) {
        uf_union(parent, m->tri[3 * f], m->tri[3 * f + 1]);
        uf_union(parent, m->tri[3 * f], m->tri[3 * f + 2]);
    }
    /* number parts in order of their lowest triangle; cnt[root] = part + 1 */
    memset(cnt, 0, ((ne > nv ? ne : nv) + 1) * sizeof(uint32_t));
    {
        size_t np = 0;
        for (size_t f = 0; f < nf; ++f) {
            uint32_t r = uf_find(parent, m->tri[3 * f]);
            if (cnt[r] == 0) cnt[r] = (uint32_t)++np;
            m->face_part[f] = cnt[r] - 1;
        }
        m->nparts = np;
        m->parts = (mdc__part *)mdc__calloc_array(al, np ? np : 1, sizeof(mdc__part));
        if (!m->parts) goto done;
        for (size_t f = 0; f < nf; ++f) {
            mdc__part *p = &m->parts[m->face_part[f]];
            p->triangles++;
            p->area += tri_area(m->pos, m->tri + 3 * f);
        }
        for (size_t v = 0; v < nv; ++v)
            if (m->vert_face_off[v + 1] > m->vert_face_off[v])
                m->parts[m->face_part[m->vert_face[m->vert_face_off[v]]]].vertices++;
        for (size_t p = 0; p < np; ++p) m->parts[p].closed = 1;
        for (size_t e = 0; e < ne; ++e) {
            uint32_t c = m->edge_face_off[e + 1] - m->edge_face_off[e];
            mdc__part *p = &m->parts[m->face_part[m->edge_face[m->edge_face_off[e]]]];
            p->edges++;
            if (c != 2) p->closed = 0;
        }
    }

    /* orientability of manifold parts: propagate orientations breadth first */
    fans = (unsigned char *)mdc__calloc_array(al, nf ? nf : 1, 1); /* bit0 seen, bit1 flipped */
    {
        uint32_t *queue = (uint32_t *)mdc__malloc_array(al, nf ? nf : 1, sizeof(uint32_t));
        unsigned char *bad = (unsigned char *)mdc__calloc_array(al, m->nparts ? m->nparts : 1, 1);
        if (!fans || !queue || !bad) {
            mdc__free(al, queue);
            mdc__free(al, bad);
            goto done;
        }
        for (size_t e = 0; e < ne; ++e)
            if (m->edge_face_off[e + 1] - m->edge_face_off[e] > 2)
                bad[m->face_part[m->edge_face[m->edge_face_off[e]]]] = 1;
        for (size_t s = 0; s < nf; ++s) {
            size_t qh = 0, qt = 0;
            if (fans[s] & 1) continue;
            fans[s] = 1;
            queue[qt++] = (uint32_t)s;
            while (qh < qt) {
                uint32_t f = queue[qh++];
                int ff = (fans[f] >> 1) & 1;
                for (int k = 0; k < 3; ++k) {
                    uint32_t e = m->face_edge[3 * f + k];
                    uint32_t o = m->edge_face_off[e];
                    uint32_t g, dirf, dirg;
                    if (m->edge_face_off[e + 1] - o != 2) continue;
                    g = m->edge_face[o] == f ? m->edge_face[o + 1] : m->edge_face[o];
                    dirf = m->tri[3 * f + k] == m->edge_v[2 * e];
                    dirg = 0;
                    for (int j = 0; j < 3; ++j)
                        if (m->face_edge[3 * g + j] == e) dirg = m->tri[3 * g + j] == m->edge_v[2 * e];
                    {
                        /* g must be flipped relative to f iff both run e the same way */
                        int want = ff ^ (dirf == dirg);
                        if (!(fans[g] & 1)) {
                            fans[g] = (unsigned char)(1 | (want << 1));
                            queue[qt++] = g;
                        } else if (((fans[g] >> 1) & 1) != want) {
                            bad[m->face_part[f]] = 1;
                        }
                    }
                }
            }
        }
        for (size_t p = 0; p < m->nparts; ++p) {
            mdc__part *pp = &m->parts[p];
            pp->orientable = !bad[p];
            pp->euler = (int64_t)pp->vertices - (int64_t)pp->edges + (int64_t)pp->triangles;
            pp->genus = (pp->closed && pp->orientable && (2 - pp->euler) % 2 == 0 && pp->euler <= 2)
                            ? (2 - pp->euler) / 2 : -1;
            if (pp->closed) m->stats.closed_parts++;
        }
        m->stats.parts = m->nparts;
        mdc__free(al, queue);
        mdc__free(al, bad);
    }
    st = MDC_OK;
    goto done;
done_t:
    mdc__free(al, t.slot);
done:
    mdc__free(al, parent);
    mdc__free(al, cnt);
    mdc__free(al, fans);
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
        idtable dt;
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
        if (!weld(al, q, nv, used, tol, rep)) goto fail;
        for (size_t v = 0; v < nv; ++v)
            if (used[v] && rep[v] != v) m->stats.welded_vertices++;

        /* remap, drop degenerate and duplicate triangles (in place) */
        if (!idtable_init(al, &dt, nf)) goto fail;
        for (size_t f = 0; f < nf; ++f) {
            uint32_t t3[3], s3[3];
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
                size_t h = (size_t)mdc__hash64(((uint64_t)s3[0] << 42) ^ ((uint64_t)s3[1] << 21) ^
                                               s3[2] ^ ((uint64_t)s3[0] >> 22)) & dt.mask;
                int dup = 0;
                for (;;) {
                    uint32_t g = dt.slot[h], o3[3];
                    if (g == NONE) break;
                    sort3(tri + 3 * g, o3);
                    if (o3[0] == s3[0] && o3[1] == s3[1] && o3[2] == s3[2]) {
                        dup = 1;
                        m->input_face_map[f] = g; /* kept index, fixed below */
                        break;
                    }
                    h = (h + 1) & dt.mask;
                }
                if (dup) {
                    m->stats.dropped_duplicate++;
                    continue;
                }
                /* keep: compact in place (kept_f <= f) */
                for (int k = 0; k < 3; ++k) tri[3 * kept_f + k] = t3[k];
                dt.slot[h] = (uint32_t)kept_f;
                m->face_map[kept_f] = (uint32_t)f;
                m->input_face_map[f] = (uint32_t)kept_f;
                ++kept_f;
            }
        }
        mdc__free(al, dt.slot);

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
