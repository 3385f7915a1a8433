/* Mesh improvement for the implicit shapes: isotropic remeshing onto the
 * field, midpoint subdivision, twins, and ground-truth labels that form one
 * connected region per part.
 *
 * Based on: M. Botsch, L. Kobbelt, "A remeshing approach to multiresolution
 * modeling", SGP 2004 (split above 4/3 L, collapse below 4/5 L, flips
 * towards valence 6, tangential smoothing, projection); T. K. Dey,
 * H. Edelsbrunner, S. Guha, D. V. Nekhayev, "Topology preserving edge
 * contraction", Publ. Inst. Math. 66(80), 1999 (the link condition). */
#include "shapes.h"

#include <math.h>
#include <string.h>

MDC__SHAPES_NO_CONTRACT

#define NEXT(h) ((h) % 3 == 2 ? (h) - 2 : (h) + 1)
#define PREV(h) ((h) % 3 == 0 ? (h) + 2 : (h) - 1)
#define NONE UINT32_MAX

/* Collapses that would leave a vertex with more neighbours than this make
 * fans that smoothing cannot repair. */
#define MAX_VALENCE 11

/* ---- twins ------------------------------------------------------------------ */

int mdc__shape_twins(const mdc__alloc *al, const uint32_t *tri, size_t nf, size_t nv,
                     uint32_t *opp)
{
    uint32_t *off, *out;
    size_t nh = 3 * nf;
    int ok = 1;
    off = (uint32_t *)mdc__calloc_array(al, nv + 1, sizeof(uint32_t));
    out = (uint32_t *)mdc__malloc_array(al, nh, sizeof(uint32_t));
    if (!off || !out) {
        mdc__free(al, off);
        mdc__free(al, out);
        return 0;
    }
    for (size_t h = 0; h < nh; ++h) off[tri[h] + 1]++;
    for (size_t v = 0; v < nv; ++v) off[v + 1] += off[v];
    for (size_t h = 0; h < nh; ++h) out[off[tri[h]]++] = (uint32_t)h;
    for (size_t v = nv; v > 0; --v) off[v] = off[v - 1];
    off[0] = 0;
    for (size_t h = 0; h < nh && ok; ++h) {
        uint32_t u = tri[h], w = tri[NEXT(h)];
        opp[h] = NONE;
        for (uint32_t i = off[w]; i < off[w + 1]; ++i) {
            uint32_t g = out[i];
            if (tri[NEXT(g)] == u) {
                if (opp[h] != NONE) ok = -1;
                opp[h] = g;
            }
        }
        if (opp[h] == NONE) ok = -1;
    }
    for (size_t h = 0; h < nh && ok == 1; ++h)
        if (opp[opp[h]] != h) ok = -1;
    mdc__free(al, off);
    mdc__free(al, out);
    return ok;
}

/* ---- the remesher's working mesh ------------------------------------------- */

typedef struct rm {
    const mdc__alloc *al;
    const mdc__scene *sc;
    double *pos, *nrm; /* nrm: the field's unit normal at each vertex */
    uint32_t *tri, *opp, *vhe, *val, *mark;
    unsigned char *fdead, *vdead;
    size_t nv, nf, capv, capf;
    uint32_t stamp;
} rm;

static void rm_free(rm *r)
{
    mdc__free(r->al, r->pos);
    mdc__free(r->al, r->nrm);
    mdc__free(r->al, r->tri);
    mdc__free(r->al, r->opp);
    mdc__free(r->al, r->vhe);
    mdc__free(r->al, r->val);
    mdc__free(r->al, r->mark);
    mdc__free(r->al, r->fdead);
    mdc__free(r->al, r->vdead);
}

#define GROW(ptr, type, n, per)                                                   \
    do {                                                                          \
        type *g_ = (type *)mdc__realloc_array(r->al, (ptr), (n), (per) * sizeof(type)); \
        if (!g_) return 0;                                                        \
        (ptr) = g_;                                                               \
    } while (0)

static int rm_reserve(rm *r, size_t nv, size_t nf)
{
    if (nv > r->capv) {
        size_t c = r->capv + r->capv / 2 + 64;
        if (c < nv) c = nv;
        if (c > UINT32_MAX - 1) return 0;
        GROW(r->pos, double, c, 3);
        GROW(r->nrm, double, c, 3);
        GROW(r->vhe, uint32_t, c, 1);
        GROW(r->val, uint32_t, c, 1);
        GROW(r->mark, uint32_t, c, 1);
        GROW(r->vdead, unsigned char, c, 1);
        r->capv = c;
    }
    if (nf > r->capf) {
        size_t c = r->capf + r->capf / 2 + 64;
        if (c < nf) c = nf;
        if (c > (UINT32_MAX - 3) / 3) return 0;
        GROW(r->tri, uint32_t, c, 3);
        GROW(r->opp, uint32_t, c, 3);
        GROW(r->fdead, unsigned char, c, 1);
        r->capf = c;
    }
    return 1;
}

static int rm_init(rm *r, const mdc__alloc *al, const mdc__scene *sc, const mdc__tmesh *m)
{
    memset(r, 0, sizeof *r);
    r->al = al;
    r->sc = sc;
    if (!rm_reserve(r, m->nv, m->nf)) return 0;
    memcpy(r->pos, m->pos, 3 * m->nv * sizeof(double));
    memcpy(r->tri, m->tri, 3 * m->nf * sizeof(uint32_t));
    r->nv = m->nv;
    r->nf = m->nf;
    if (mdc__shape_twins(al, r->tri, r->nf, r->nv, r->opp) != 1) return 0;
    memset(r->val, 0, r->nv * sizeof(uint32_t));
    memset(r->mark, 0, r->nv * sizeof(uint32_t));
    memset(r->vdead, 0, r->nv);
    memset(r->fdead, 0, r->nf);
    for (size_t h = 0; h < 3 * r->nf; ++h) {
        r->vhe[r->tri[h]] = (uint32_t)h;
        r->val[r->tri[h]]++;
    }
    for (size_t v = 0; v < r->nv; ++v) mdc__scene_normal(sc, r->pos + 3 * v, r->nrm + 3 * v);
    return 1;
}

static void sub3(const double *a, const double *b, double *d)
{
    d[0] = a[0] - b[0];
    d[1] = a[1] - b[1];
    d[2] = a[2] - b[2];
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static double dist2(const double *a, const double *b)
{
    double d[3];
    sub3(a, b, d);
    return dot3(d, d);
}

/* Normal (area-weighted) of triangle (a, b, c). */
static void tri_normal(const double *a, const double *b, const double *c, double *n)
{
    double u[3], v[3];
    sub3(b, a, u);
    sub3(c, a, v);
    cross3(u, v, n);
}

static double he_len2(const rm *r, uint32_t h)
{
    return dist2(r->pos + 3 * r->tri[h], r->pos + 3 * r->tri[NEXT(h)]);
}

static void link(rm *r, uint32_t x, uint32_t y)
{
    r->opp[x] = y;
    r->opp[y] = x;
}

static void set_tri(rm *r, uint32_t f, uint32_t a, uint32_t b, uint32_t c)
{
    r->tri[3 * f] = a;
    r->tri[3 * f + 1] = b;
    r->tri[3 * f + 2] = c;
}

/* The outgoing half-edges of a vertex, in rotation order. */
#define FOR_OUT(r, v, e)                                                          \
    for (uint32_t e##_start = (r)->vhe[v], e = e##_start, e##_n = 0; e##_n == 0 || e != e##_start; \
         e = (r)->opp[PREV(e)], ++e##_n)

/* A triangle is turned over when its normal strays more than about 70
 * degrees from the surface's normal at its corners. */
static int tri_ok(const double *pa, const double *pb, const double *pc, const double *na,
                  const double *nb, const double *nc)
{
    double n[3], s[3] = {na[0] + nb[0] + nc[0], na[1] + nb[1] + nc[1], na[2] + nb[2] + nc[2]};
    tri_normal(pa, pb, pc, n);
    return dot3(n, s) > 0.35 * sqrt(dot3(n, n) * dot3(s, s));
}

static int split(rm *r, uint32_t h)
{
    uint32_t g = r->opp[h], hn = NEXT(h), hp = PREV(h), gn = NEXT(g), gp = PREV(g);
    uint32_t a = r->tri[h], b = r->tri[hn], c = r->tri[hp], d = r->tri[gp];
    uint32_t o_bc = r->opp[hn], o_ca = r->opp[hp], o_ad = r->opp[gn], o_db = r->opp[gp];
    uint32_t f0 = h / 3, f1 = g / 3, f2, f3, m;
    double q[3], nq[3];
    const double *P = r->pos, *N = r->nrm;
    if (c == d) return 1;
    for (int k = 0; k < 3; ++k) q[k] = 0.5 * (P[3 * a + k] + P[3 * b + k]);
    mdc__scene_project(r->sc, q);
    mdc__scene_normal(r->sc, q, nq);
    if (!tri_ok(P + 3 * a, q, P + 3 * c, N + 3 * a, nq, N + 3 * c) ||
        !tri_ok(q, P + 3 * b, P + 3 * c, nq, N + 3 * b, N + 3 * c) ||
        !tri_ok(P + 3 * b, q, P + 3 * d, N + 3 * b, nq, N + 3 * d) ||
        !tri_ok(q, P + 3 * a, P + 3 * d, nq, N + 3 * a, N + 3 * d))
        return 1;
    if (!rm_reserve(r, r->nv + 1, r->nf + 2)) return 0;
    m = (uint32_t)r->nv++;
    f2 = (uint32_t)r->nf++;
    f3 = (uint32_t)r->nf++;
    memcpy(r->pos + 3 * m, q, sizeof q);
    memcpy(r->nrm + 3 * m, nq, sizeof nq);
    set_tri(r, f0, a, m, c);
    set_tri(r, f2, m, b, c);
    set_tri(r, f1, b, m, d);
    set_tri(r, f3, m, a, d);
    link(r, 3 * f0, 3 * f3);
    link(r, 3 * f0 + 1, 3 * f2 + 2);
    link(r, 3 * f0 + 2, o_ca);
    link(r, 3 * f2, 3 * f1);
    link(r, 3 * f2 + 1, o_bc);
    link(r, 3 * f1 + 1, 3 * f3 + 2);
    link(r, 3 * f1 + 2, o_db);
    link(r, 3 * f3 + 1, o_ad);
    r->vhe[a] = 3 * f0;
    r->vhe[b] = 3 * f2 + 1;
    r->vhe[c] = 3 * f0 + 2;
    r->vhe[d] = 3 * f1 + 2;
    r->vhe[m] = 3 * f2;
    r->val[m] = 4;
    r->val[c]++;
    r->val[d]++;
    r->vdead[m] = 0;
    r->mark[m] = 0;
    r->fdead[f2] = r->fdead[f3] = 0;
    return 1;
}

/* Would moving corner v of the faces around it (all but skip0, skip1) to
 * q, where the surface normal is nq, turn any of them over? */
static int folds(const rm *r, uint32_t v, const double *q, const double *nq, uint32_t skip0,
                 uint32_t skip1)
{
    FOR_OUT(r, v, e) {
        uint32_t f = e / 3, x = r->tri[NEXT(e)], y = r->tri[PREV(e)];
        if (f == skip0 || f == skip1) continue;
        if (!tri_ok(q, r->pos + 3 * x, r->pos + 3 * y, nq, r->nrm + 3 * x, r->nrm + 3 * y))
            return 1;
    }
    return 0;
}

static void collapse(rm *r, uint32_t h, double hi2)
{
    uint32_t g = r->opp[h], hn = NEXT(h), hp = PREV(h), gn = NEXT(g), gp = PREV(g);
    uint32_t a = r->tri[h], b = r->tri[hn], c = r->tri[hp], d = r->tri[gp];
    uint32_t f0 = h / 3, f1 = g / 3;
    uint32_t o_bc, o_ca, o_ad, o_db;
    double m[3], nm[3];
    if (c == d || r->val[c] <= 3 || r->val[d] <= 3) return;
    if (r->val[a] + r->val[b] - 4 > MAX_VALENCE || r->val[a] + r->val[b] < 7) return;
    /* link condition: a and b share no neighbour but c and d */
    if (++r->stamp == 0) {
        memset(r->mark, 0, r->nv * sizeof(uint32_t));
        r->stamp = 1;
    }
    FOR_OUT(r, a, e) r->mark[r->tri[NEXT(e)]] = r->stamp;
    FOR_OUT(r, b, e) {
        uint32_t w = r->tri[NEXT(e)];
        if (r->mark[w] == r->stamp && w != c && w != d) return;
    }
    /* the length checks use the chord midpoint: projection moves it by
     * the sag of the chord, far less than their margins */
    for (int k = 0; k < 3; ++k) m[k] = 0.5 * (r->pos[3 * a + k] + r->pos[3 * b + k]);
    FOR_OUT(r, a, e) if (dist2(m, r->pos + 3 * r->tri[NEXT(e)]) > hi2 && r->tri[NEXT(e)] != b) return;
    FOR_OUT(r, b, e) if (dist2(m, r->pos + 3 * r->tri[NEXT(e)]) > hi2 && r->tri[NEXT(e)] != a) return;
    mdc__scene_project(r->sc, m);
    mdc__scene_normal(r->sc, m, nm);
    if (folds(r, a, m, nm, f0, f1) || folds(r, b, m, nm, f0, f1)) return;

    o_bc = r->opp[hn];
    o_ca = r->opp[hp];
    o_ad = r->opp[gn];
    o_db = r->opp[gp];
    FOR_OUT(r, b, e) r->tri[e] = a;
    link(r, o_bc, o_ca);
    link(r, o_ad, o_db);
    r->vhe[a] = o_ca;
    r->vhe[c] = o_bc;
    r->vhe[d] = o_ad;
    memcpy(r->pos + 3 * a, m, sizeof m);
    memcpy(r->nrm + 3 * a, nm, sizeof nm);
    r->fdead[f0] = r->fdead[f1] = 1;
    r->vdead[b] = 1;
    r->val[a] = r->val[a] + r->val[b] - 4;
    r->val[c]--;
    r->val[d]--;
}

static int dev(uint32_t v)
{
    int d = (int)v - 6;
    return d * d;
}

static void flip(rm *r, uint32_t h)
{
    uint32_t g = r->opp[h], hn = NEXT(h), hp = PREV(h), gn = NEXT(g), gp = PREV(g);
    uint32_t a = r->tri[h], b = r->tri[hn], c = r->tri[hp], d = r->tri[gp];
    uint32_t f0 = h / 3, f1 = g / 3, o_bc, o_ca, o_ad, o_db;
    double n0[3], n1[3];
    const double *pa, *pb, *pc, *pd, *N = r->nrm;
    if (c == d || r->val[a] <= 3 || r->val[b] <= 3) return;
    if (dev(r->val[a] - 1) + dev(r->val[b] - 1) + dev(r->val[c] + 1) + dev(r->val[d] + 1) >=
        dev(r->val[a]) + dev(r->val[b]) + dev(r->val[c]) + dev(r->val[d]))
        return;
    FOR_OUT(r, c, e) if (r->tri[NEXT(e)] == d) return;
    pa = r->pos + 3 * a;
    pb = r->pos + 3 * b;
    pc = r->pos + 3 * c;
    pd = r->pos + 3 * d;
    /* no flip across a crease (it would cut the crease off) or into a
     * fold */
    tri_normal(pa, pb, pc, n0);
    tri_normal(pb, pa, pd, n1);
    if (dot3(n0, n1) <= 0.7 * sqrt(dot3(n0, n0) * dot3(n1, n1))) return;
    if (!tri_ok(pa, pd, pc, N + 3 * a, N + 3 * d, N + 3 * c) ||
        !tri_ok(pd, pb, pc, N + 3 * d, N + 3 * b, N + 3 * c))
        return;

    o_bc = r->opp[hn];
    o_ca = r->opp[hp];
    o_ad = r->opp[gn];
    o_db = r->opp[gp];
    set_tri(r, f0, a, d, c);
    set_tri(r, f1, d, b, c);
    link(r, 3 * f0, o_ad);
    link(r, 3 * f0 + 1, 3 * f1 + 2);
    link(r, 3 * f0 + 2, o_ca);
    link(r, 3 * f1, o_db);
    link(r, 3 * f1 + 1, o_bc);
    r->vhe[a] = 3 * f0;
    r->vhe[b] = 3 * f1 + 1;
    r->vhe[c] = 3 * f0 + 2;
    r->vhe[d] = 3 * f1;
    r->val[a]--;
    r->val[b]--;
    r->val[c]++;
    r->val[d]++;
}

/* Gauss-Seidel in index order: each move sees its neighbours' latest
 * positions, so the fold check is exact. */
static void smooth(rm *r, double lambda)
{
    for (size_t v = 0; v < r->nv; ++v) {
        double c[3] = {0, 0, 0}, d[3], q[3], nq[3], t, cnt = 0.0;
        const double *p = r->pos + 3 * v, *n = r->nrm + 3 * v;
        if (r->vdead[v]) continue;
        FOR_OUT(r, (uint32_t)v, e) {
            const double *w = r->pos + 3 * r->tri[NEXT(e)];
            c[0] += w[0];
            c[1] += w[1];
            c[2] += w[2];
            cnt += 1.0;
        }
        for (int k = 0; k < 3; ++k) d[k] = c[k] / cnt - p[k];
        t = dot3(d, n);
        for (int k = 0; k < 3; ++k) q[k] = p[k] + lambda * (d[k] - t * n[k]);
        mdc__scene_project(r->sc, q);
        mdc__scene_normal(r->sc, q, nq);
        if (folds(r, (uint32_t)v, q, nq, NONE, NONE)) continue;
        memcpy(r->pos + 3 * v, q, sizeof q);
        memcpy(r->nrm + 3 * v, nq, sizeof nq);
    }
}

int mdc__shape_remesh(const mdc__alloc *al, const mdc__scene *sc, mdc__tmesh *m, double L,
                      int iterations)
{
    rm r;
    double hi2 = (4.0 / 3.0 * L) * (4.0 / 3.0 * L), lo2 = (0.8 * L) * (0.8 * L);
    int ok = 0;
    if (!rm_init(&r, al, sc, m)) goto done;
    for (int it = 0; it < iterations; ++it) {
        size_t nf0 = r.nf;
        for (size_t f = 0; f < nf0; ++f)
            for (uint32_t k = 0; k < 3 && !r.fdead[f]; ++k) {
                uint32_t h = (uint32_t)(3 * f + k);
                if (he_len2(&r, h) > hi2 && !split(&r, h)) goto done;
            }
        for (size_t f = 0; f < r.nf; ++f)
            for (uint32_t k = 0; k < 3 && !r.fdead[f]; ++k) {
                uint32_t h = (uint32_t)(3 * f + k);
                if (he_len2(&r, h) < lo2) collapse(&r, h, hi2);
            }
        for (size_t f = 0; f < r.nf; ++f)
            for (uint32_t k = 0; k < 3 && !r.fdead[f]; ++k) {
                uint32_t h = (uint32_t)(3 * f + k);
                if (r.opp[h] > h) flip(&r, h);
            }
        smooth(&r, 0.5);
    }
    /* compact: survivors keep their order, so the result depends on the
     * input alone */
    {
        uint32_t *map = r.mark;
        size_t nv = 0, nf = 0;
        for (size_t v = 0; v < r.nv; ++v) map[v] = r.vdead[v] ? NONE : (uint32_t)nv++;
        for (size_t f = 0; f < r.nf; ++f) nf += !r.fdead[f];
        if (!mdc__tmesh_reserve(al, m, nv, nf)) goto done;
        for (size_t v = 0; v < r.nv; ++v)
            if (map[v] != NONE) memcpy(m->pos + 3 * map[v], r.pos + 3 * v, 3 * sizeof(double));
        nf = 0;
        for (size_t f = 0; f < r.nf; ++f)
            if (!r.fdead[f]) {
                for (int k = 0; k < 3; ++k) m->tri[3 * nf + k] = map[r.tri[3 * f + k]];
                ++nf;
            }
        m->nv = nv;
        m->nf = nf;
    }
    ok = 1;
done:
    rm_free(&r);
    return ok;
}

/* ---- subdivision --------------------------------------------------------------- */

int mdc__shape_subdivide(const mdc__alloc *al, const mdc__scene *sc, mdc__tmesh *m)
{
    uint32_t *opp = NULL, *mid = NULL, *tri = NULL;
    size_t nf = m->nf, nv = m->nv, ne = 3 * nf / 2, nh = 3 * nf;
    int ok = 0;
    if (nf > (UINT32_MAX - 3) / 12 || nv + ne > UINT32_MAX - 1) return 0;
    opp = (uint32_t *)mdc__malloc_array(al, nh, sizeof(uint32_t));
    mid = (uint32_t *)mdc__malloc_array(al, nh, sizeof(uint32_t));
    tri = (uint32_t *)mdc__malloc_array(al, 4 * nf, 3 * sizeof(uint32_t));
    if (!opp || !mid || !tri) goto done;
    if (mdc__shape_twins(al, m->tri, nf, nv, opp) != 1) goto done;
    if (!mdc__tmesh_reserve(al, m, nv + ne, nf)) goto done;
    for (size_t h = 0; h < nh; ++h) {
        uint32_t g = opp[h];
        if (g < h) {
            mid[h] = mid[g];
            continue;
        }
        {
            double *p = m->pos + 3 * m->nv;
            const double *a = m->pos + 3 * m->tri[h], *b = m->pos + 3 * m->tri[NEXT(h)];
            for (int k = 0; k < 3; ++k) p[k] = 0.5 * (a[k] + b[k]);
            if (sc) mdc__scene_project(sc, p);
            mid[h] = (uint32_t)m->nv++;
        }
    }
    for (size_t f = 0; f < nf; ++f) {
        uint32_t a = m->tri[3 * f], b = m->tri[3 * f + 1], c = m->tri[3 * f + 2];
        uint32_t ab = mid[3 * f], bc = mid[3 * f + 1], ca = mid[3 * f + 2];
        uint32_t *t = tri + 12 * f;
        t[0] = a, t[1] = ab, t[2] = ca;
        t[3] = ab, t[4] = b, t[5] = bc;
        t[6] = ca, t[7] = bc, t[8] = c;
        t[9] = ab, t[10] = bc, t[11] = ca;
    }
    mdc__free(al, m->tri);
    m->tri = tri;
    m->nf = m->capf = 4 * nf;
    tri = NULL;
    ok = 1;
done:
    mdc__free(al, opp);
    mdc__free(al, mid);
    mdc__free(al, tri);
    return ok;
}

/* ---- labels ------------------------------------------------------------------------ */

static double tri_area(const mdc__tmesh *m, size_t f)
{
    double n[3];
    tri_normal(m->pos + 3 * m->tri[3 * f], m->pos + 3 * m->tri[3 * f + 1],
               m->pos + 3 * m->tri[3 * f + 2], n);
    return 0.5 * sqrt(dot3(n, n));
}

int mdc__shape_label(const mdc__alloc *al, const mdc__scene *sc, const mdc__tmesh *m,
                     uint32_t *labels)
{
    size_t nf = m->nf, nl = 0;
    uint32_t *opp = NULL, *tmp = NULL, *comp = NULL, *stack = NULL, *count = NULL;
    double *area = NULL, *best = NULL;
    uint32_t *bestc = NULL;
    int ok = 0;
    opp = (uint32_t *)mdc__malloc_array(al, nf, 3 * sizeof(uint32_t));
    tmp = (uint32_t *)mdc__malloc_array(al, nf, sizeof(uint32_t));
    comp = (uint32_t *)mdc__malloc_array(al, nf, sizeof(uint32_t));
    stack = (uint32_t *)mdc__malloc_array(al, nf, sizeof(uint32_t));
    area = (double *)mdc__malloc_array(al, nf, sizeof(double));
    if (!opp || !tmp || !comp || !stack || !area) goto done;
    if (mdc__shape_twins(al, m->tri, nf, m->nv, opp) != 1) goto done;
    for (size_t f = 0; f < nf; ++f) {
        double c[3];
        for (int k = 0; k < 3; ++k)
            c[k] = (m->pos[3 * m->tri[3 * f] + k] + m->pos[3 * m->tri[3 * f + 1] + k] +
                    m->pos[3 * m->tri[3 * f + 2] + k]) / 3.0;
        labels[f] = mdc__scene_label(sc, c);
        if (labels[f] + 1 > nl) nl = labels[f] + 1;
    }
    /* a face that sticks into another part's region is a staircase step
     * of the sampled boundary, not a part of the shape */
    for (int pass = 0; pass < 3; ++pass) {
        for (size_t f = 0; f < nf; ++f) {
            uint32_t l0 = labels[opp[3 * f] / 3], l1 = labels[opp[3 * f + 1] / 3],
                     l2 = labels[opp[3 * f + 2] / 3];
            tmp[f] = labels[f];
            if (l0 == l1 && l0 != labels[f]) tmp[f] = l0;
            else if (l1 == l2 && l1 != labels[f]) tmp[f] = l1;
            else if (l0 == l2 && l0 != labels[f]) tmp[f] = l0;
        }
        memcpy(labels, tmp, nf * sizeof(uint32_t));
    }
    for (size_t f = 0; f < nf; ++f) area[f] = tri_area(m, f);
    count = (uint32_t *)mdc__calloc_array(al, nl, sizeof(uint32_t));
    best = (double *)mdc__malloc_array(al, nl, sizeof(double));
    bestc = (uint32_t *)mdc__malloc_array(al, nl, sizeof(uint32_t));
    if (!count || !best || !bestc) goto done;
    /* one region per part: every island but the largest joins the
     * neighbouring part it shares most edges with; each merge joins two
     * adjacent regions, so the number of regions falls until it is nl */
    for (;;) {
        size_t ncomp = 0, moved = 0;
        double *carea;
        for (size_t f = 0; f < nf; ++f) comp[f] = NONE;
        for (size_t f = 0; f < nf; ++f) {
            size_t top = 0;
            if (comp[f] != NONE) continue;
            comp[f] = (uint32_t)ncomp;
            stack[top++] = (uint32_t)f;
            while (top) {
                uint32_t x = stack[--top];
                for (int k = 0; k < 3; ++k) {
                    uint32_t y = opp[3 * x + k] / 3;
                    if (comp[y] == NONE && labels[y] == labels[x]) {
                        comp[y] = (uint32_t)ncomp;
                        stack[top++] = y;
                    }
                }
            }
            ++ncomp;
        }
        carea = (double *)mdc__calloc_array(al, ncomp, sizeof(double));
        if (!carea) goto done;
        for (size_t f = 0; f < nf; ++f) carea[comp[f]] += area[f];
        for (size_t l = 0; l < nl; ++l) {
            best[l] = -1.0;
            bestc[l] = NONE;
        }
        for (size_t f = 0; f < nf; ++f) {
            uint32_t l = labels[f], c = comp[f];
            if (carea[c] > best[l]) {
                best[l] = carea[c];
                bestc[l] = c;
            }
        }
        mdc__free(al, carea);
        /* walk each island once, from its lowest face */
        for (size_t f = 0; f < nf; ++f) {
            uint32_t c = comp[f], l = labels[f], pick = NONE;
            size_t top = 0, members = 0;
            if (c == NONE || bestc[l] == c) continue;
            memset(count, 0, nl * sizeof(uint32_t));
            stack[top++] = (uint32_t)f;
            comp[f] = NONE;
            while (top) {
                uint32_t x = stack[--top];
                tmp[members++] = x;
                for (int k = 0; k < 3; ++k) {
                    uint32_t y = opp[3 * x + k] / 3;
                    if (comp[y] == c) {
                        comp[y] = NONE;
                        stack[top++] = y;
                    } else if (labels[y] != l) {
                        count[labels[y]]++;
                    }
                }
            }
            for (size_t q = 0; q < nl; ++q)
                if (count[q] && (pick == NONE || count[q] > count[pick])) pick = (uint32_t)q;
            if (pick == NONE) continue;
            for (size_t i = 0; i < members; ++i) labels[tmp[i]] = pick;
            ++moved;
        }
        if (!moved) break;
    }
    ok = 1;
done:
    mdc__free(al, opp);
    mdc__free(al, tmp);
    mdc__free(al, comp);
    mdc__free(al, stack);
    mdc__free(al, area);
    mdc__free(al, count);
    mdc__free(al, best);
    mdc__free(al, bestc);
    return ok;
}
