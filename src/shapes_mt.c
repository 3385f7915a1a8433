/* Marching tetrahedra on a body-centred cubic lattice: the zero set of a
 * scene's field as a closed, manifold, outward-oriented triangle mesh.
 *
 * Based on: G. M. Treece, R. W. Prager, A. H. Gee, "Regularised marching
 * tetrahedra: improved iso-surface extraction", Computers & Graphics 23(4),
 * 1999 (marching tetrahedra has no ambiguous case, so the surface is always
 * manifold); the body-centred cubic tetrahedralisation as used by F. Labelle
 * and J. R. Shewchuk, "Isosurface stuffing", SIGGRAPH 2007 (congruent,
 * nearly regular tetrahedra: every tetrahedron joins the centres of two
 * face-adjacent cubes to an edge of their shared face). */
#include "shapes.h"

#include <math.h>
#include <string.h>

MDC__SHAPES_NO_CONTRACT

/* Cells per block edge: one field sample per block decides, by the
 * Lipschitz bound, whether the block can hold surface at all. */
#define BLOCK 8

/* Lattice values closer to zero than this fraction of h are pushed away
 * from it, so that no crossing lies nearer than about a tenth of an edge to
 * a lattice point: no zero-area triangle, no sample exactly on the surface
 * (zero counts as outside). The sign never changes. */
#define PUSH 0.1

typedef struct vslot {
    uint64_t k0, k1;
    uint32_t v;
} vslot;

typedef struct mt {
    const mdc__alloc *al;
    const mdc__scene *sc;
    mdc__tmesh *out;
    double lo[3], h;
    int64_t n[3];      /* cells per axis */
    uint64_t dy, dz;   /* strides of the doubled-coordinate point key */
    vslot *slot;
    size_t mask, used;
} mt;

static uint64_t point_key(const mt *g, const int64_t *X)
{
    return ((uint64_t)X[0] * g->dy + (uint64_t)X[1]) * g->dz + (uint64_t)X[2];
}

static size_t slot_of(const mt *g, uint64_t k0, uint64_t k1)
{
    return (size_t)(mdc__hash64(k0 * 0x9e3779b97f4a7c15ULL ^ mdc__hash64(k1)) & g->mask);
}

static int grow_table(mt *g)
{
    size_t cap = (g->mask + 1) * 2, i;
    vslot *s;
    if (cap < g->mask + 1) return 0;
    s = (vslot *)mdc__malloc_array(g->al, cap, sizeof *s);
    if (!s) return 0;
    for (i = 0; i < cap; ++i) s[i].v = UINT32_MAX;
    {
        vslot *old = g->slot;
        size_t oldcap = g->mask + 1;
        g->slot = s;
        g->mask = cap - 1;
        for (i = 0; i < oldcap; ++i)
            if (old[i].v != UINT32_MAX) {
                size_t j = slot_of(g, old[i].k0, old[i].k1);
                while (s[j].v != UINT32_MAX) j = (j + 1) & g->mask;
                s[j] = old[i];
            }
        mdc__free(g->al, old);
    }
    return 1;
}

typedef struct lpoint {
    int64_t X[3]; /* doubled lattice coordinates */
    double f;
} lpoint;

/* The vertex on lattice edge (a, b); created on first use. The position is
 * computed from the endpoints in key order, so it does not depend on which
 * tetrahedron asks first. UINT32_MAX on failure. */
static uint32_t edge_vertex(mt *g, const lpoint *a, const lpoint *b)
{
    uint64_t ka = point_key(g, a->X), kb = point_key(g, b->X);
    size_t j;
    if (ka > kb) {
        const lpoint *t = a;
        uint64_t tk = ka;
        a = b;
        b = t;
        ka = kb;
        kb = tk;
    }
    j = slot_of(g, ka, kb);
    while (g->slot[j].v != UINT32_MAX) {
        if (g->slot[j].k0 == ka && g->slot[j].k1 == kb) return g->slot[j].v;
        j = (j + 1) & g->mask;
    }
    if (g->out->nv >= UINT32_MAX - 1) return UINT32_MAX;
    if (!mdc__tmesh_reserve(g->al, g->out, g->out->nv + 1, g->out->nf)) return UINT32_MAX;
    {
        double t = a->f / (a->f - b->f);
        double *p = g->out->pos + 3 * g->out->nv;
        for (int k = 0; k < 3; ++k) {
            double pa = g->lo[k] + 0.5 * g->h * (double)a->X[k];
            double pb = g->lo[k] + 0.5 * g->h * (double)b->X[k];
            p[k] = pa + t * (pb - pa);
        }
    }
    g->slot[j].k0 = ka;
    g->slot[j].k1 = kb;
    g->slot[j].v = (uint32_t)g->out->nv++;
    if (++g->used * 2 > g->mask + 1 && !grow_table(g)) return UINT32_MAX;
    return (uint32_t)(g->out->nv - 1);
}

static int emit(mt *g, const lpoint *p, int a0, int b0, int a1, int b1, int a2, int b2)
{
    uint32_t v0 = edge_vertex(g, &p[a0], &p[b0]);
    uint32_t v1 = v0 == UINT32_MAX ? v0 : edge_vertex(g, &p[a1], &p[b1]);
    uint32_t v2 = v1 == UINT32_MAX ? v1 : edge_vertex(g, &p[a2], &p[b2]);
    uint32_t *t;
    if (v2 == UINT32_MAX) return 0;
    if (!mdc__tmesh_reserve(g->al, g->out, g->out->nv, g->out->nf + 1)) return 0;
    t = g->out->tri + 3 * g->out->nf++;
    t[0] = v0;
    t[1] = v1;
    t[2] = v2;
    return 1;
}

/* Even permutations of (0,1,2,3) that start with each vertex (single
 * inside or outside vertex) and that start with each pair (two inside). */
static const int lead1[4][4] = {{0, 1, 2, 3}, {1, 0, 3, 2}, {2, 0, 1, 3}, {3, 0, 2, 1}};

/* One positively oriented tetrahedron: triangles face the positive side. */
static int tet(mt *g, const lpoint *p)
{
    int mask = 0, count = 0;
    for (int i = 0; i < 4; ++i)
        if (p[i].f < 0.0) {
            mask |= 1 << i;
            ++count;
        }
    if (count == 0 || count == 4) return 1;
    if (count == 1 || count == 3) {
        int lone = 0;
        const int *o;
        for (int i = 0; i < 4; ++i)
            if (((mask >> i) & 1) == (count == 1)) lone = i;
        o = lead1[lone];
        /* the section is a shrunken copy of the face opposite the lone
         * vertex; reversed when the lone vertex is the outside one */
        if (count == 1) return emit(g, p, o[0], o[1], o[0], o[2], o[0], o[3]);
        return emit(g, p, o[0], o[1], o[0], o[3], o[0], o[2]);
    }
    {
        int a, b, c, d;
        switch (mask) {
        case 0x3: a = 0, b = 1, c = 2, d = 3; break;
        case 0xc: a = 2, b = 3, c = 0, d = 1; break;
        case 0x5: a = 0, b = 2, c = 3, d = 1; break;
        case 0xa: a = 1, b = 3, c = 2, d = 0; break;
        case 0x9: a = 0, b = 3, c = 1, d = 2; break;
        default: a = 1, b = 2, c = 0, d = 3; break; /* 0x6 */
        }
        /* inside a, b: the quad (ac, ad, bd, bc) faces c and d; its
         * diagonal is fixed, remeshing improves it */
        return emit(g, p, a, c, a, d, b, d) && emit(g, p, a, c, b, d, b, c);
    }
}

static double pushed(double f, double delta)
{
    if (f >= 0.0) return f < delta ? delta : f;
    return f > -delta ? -delta : f;
}

int mdc__shape_marching_tets(const mdc__alloc *al, const mdc__scene *sc, double h,
                             mdc__tmesh *out)
{
    mt g;
    double *cv = NULL, *ce = NULL;
    const size_t side = BLOCK + 1, per = side * side * side;
    int64_t nb[3];
    int ok = 0;

    memset(&g, 0, sizeof g);
    g.al = al;
    g.sc = sc;
    g.out = out;
    g.h = h;
    out->nv = out->nf = 0;
    for (int k = 0; k < 3; ++k) {
        /* two cells of margin: the outermost samples are all outside */
        double ext = sc->hi[k] - sc->lo[k] + 4.0 * h;
        g.n[k] = (int64_t)ceil(ext / h);
        if (g.n[k] < 1) g.n[k] = 1;
        if (g.n[k] > ((int64_t)1 << 20)) return 0;
        g.lo[k] = 0.5 * (sc->lo[k] + sc->hi[k]) - 0.5 * h * (double)g.n[k];
        nb[k] = (g.n[k] + BLOCK - 1) / BLOCK;
    }
    g.dy = (uint64_t)(2 * g.n[1] + 1);
    g.dz = (uint64_t)(2 * g.n[2] + 1);
    g.mask = 4095;
    g.slot = (vslot *)mdc__malloc_array(al, g.mask + 1, sizeof(vslot));
    cv = (double *)mdc__malloc_array(al, per, sizeof(double));
    ce = (double *)mdc__malloc_array(al, per, sizeof(double));
    if (!g.slot || !cv || !ce) goto done;
    for (size_t i = 0; i <= g.mask; ++i) g.slot[i].v = UINT32_MAX;

    for (int64_t bz = 0; bz < nb[2]; ++bz)
        for (int64_t by = 0; by < nb[1]; ++by)
            for (int64_t bx = 0; bx < nb[0]; ++bx) {
                int64_t c0[3] = {bx * BLOCK, by * BLOCK, bz * BLOCK};
                double q[3], delta = PUSH * h;
                /* the block uses corners up to c0 + BLOCK and centres up
                 * to c0 + BLOCK + 1/2: a cube of side BLOCK + 1 cells */
                for (int k = 0; k < 3; ++k)
                    q[k] = g.lo[k] + h * ((double)c0[k] + 0.5 * (BLOCK + 1));
                if (fabs(mdc__scene_eval(sc, q)) > 1.01 * (BLOCK + 1) * h * 0.8660254037844387 + 0.01 * h)
                    continue;
                for (size_t lz = 0; lz < side; ++lz)
                    for (size_t ly = 0; ly < side; ++ly)
                        for (size_t lx = 0; lx < side; ++lx) {
                            size_t li = (lz * side + ly) * side + lx;
                            int64_t i = c0[0] + (int64_t)lx, j = c0[1] + (int64_t)ly,
                                    k = c0[2] + (int64_t)lz;
                            double p[3];
                            cv[li] = ce[li] = 1.0;
                            if (i <= g.n[0] && j <= g.n[1] && k <= g.n[2]) {
                                p[0] = g.lo[0] + h * (double)i;
                                p[1] = g.lo[1] + h * (double)j;
                                p[2] = g.lo[2] + h * (double)k;
                                cv[li] = pushed(mdc__scene_eval(sc, p), delta);
                            }
                            if (i < g.n[0] && j < g.n[1] && k < g.n[2]) {
                                p[0] = g.lo[0] + h * ((double)i + 0.5);
                                p[1] = g.lo[1] + h * ((double)j + 0.5);
                                p[2] = g.lo[2] + h * ((double)k + 0.5);
                                ce[li] = pushed(mdc__scene_eval(sc, p), delta);
                            }
                        }
                for (size_t lz = 0; lz < BLOCK; ++lz)
                    for (size_t ly = 0; ly < BLOCK; ++ly)
                        for (size_t lx = 0; lx < BLOCK; ++lx) {
                            size_t l[3] = {lx, ly, lz};
                            int64_t c[3] = {c0[0] + (int64_t)lx, c0[1] + (int64_t)ly,
                                            c0[2] + (int64_t)lz};
                            if (c[0] >= g.n[0] || c[1] >= g.n[1] || c[2] >= g.n[2]) continue;
                            for (int a = 0; a < 3; ++a) {
                                int b = (a + 1) % 3, e = (a + 2) % 3;
                                /* face corners in counter-clockwise (b, e)
                                 * order: the tetrahedra come out positive */
                                static const int cb[4] = {0, 1, 1, 0}, ccn[4] = {0, 0, 1, 1};
                                lpoint pt[4];
                                size_t ln[3] = {l[0], l[1], l[2]};
                                if (c[a] + 1 >= g.n[a]) continue;
                                ln[a] += 1;
                                for (int k = 0; k < 3; ++k) {
                                    pt[0].X[k] = 2 * c[k] + 1;
                                    pt[1].X[k] = 2 * c[k] + 1 + (k == a ? 2 : 0);
                                }
                                pt[0].f = ce[(l[2] * side + l[1]) * side + l[0]];
                                pt[1].f = ce[(ln[2] * side + ln[1]) * side + ln[0]];
                                for (int s = 0; s < 4; ++s) {
                                    int s1 = (s + 1) & 3;
                                    size_t m0[3], m1[3];
                                    for (int k = 0; k < 3; ++k) m0[k] = m1[k] = l[k];
                                    m0[a] += 1;
                                    m1[a] += 1;
                                    m0[b] += (size_t)cb[s];
                                    m0[e] += (size_t)ccn[s];
                                    m1[b] += (size_t)cb[s1];
                                    m1[e] += (size_t)ccn[s1];
                                    for (int k = 0; k < 3; ++k) {
                                        pt[2].X[k] = 2 * (c0[k] + (int64_t)m0[k]);
                                        pt[3].X[k] = 2 * (c0[k] + (int64_t)m1[k]);
                                    }
                                    pt[2].f = cv[(m0[2] * side + m0[1]) * side + m0[0]];
                                    pt[3].f = cv[(m1[2] * side + m1[1]) * side + m1[0]];
                                    if (!tet(&g, pt)) goto done;
                                }
                            }
                        }
            }
    ok = 1;
done:
    mdc__free(al, g.slot);
    mdc__free(al, cv);
    mdc__free(al, ce);
    return ok;
}
