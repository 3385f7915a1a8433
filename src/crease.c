/* Crease regions: an added stage, after the paper's components.
 *
 * People cut a shape where its surface folds inwards: the minima rule of
 * Hoffman and Richards ("Parts of recognition", Cognition 18, 1984) says
 * that part boundaries run along loops of negative minimum principal
 * curvature, which on a mesh are its concave edges. The paper's sweep
 * finds parts from the cross-section along the skeleton and cuts them
 * with planes; a body without limbs (a bust on its base, a vase's lip and
 * foot, a machine part's blocks) has no branch to sweep, and there the
 * concave creases are what tells the parts apart.
 *
 * An edge is a crease edge when its two triangles fold inwards (the far
 * vertex of one lies above the other's plane) by more than an angle.
 * Inside each component, the faces joined through edges that are not
 * crease edges form one region: a region is what a closed crease loop
 * encloses. A crease that does not close joins its two sides, so it cuts
 * nothing; the small regions that noise encloses are merged back by the
 * components' size threshold.
 *
 * A crease round the base of a part rarely closes by itself: where the
 * part meets the body at a shallow angle the fold fades for a stretch.
 * So each open end of a crease curve is bridged, by the shortest path
 * over the mesh, to the nearest crease vertex that is not just the curve
 * coming back (another curve, the far part of its own curve, or the
 * component's border, which is a cut already), when that vertex is
 * within `bridge` times the curve's own length. A dent's short curve
 * finds nothing near enough and stays open. */
#include "crease.h"

#include "heap.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NONE UINT32_MAX
/* The density folds are measured at (fold_angle), and the most a fine
 * mesh's angles are scaled up by (noise on a scan a hundred times finer
 * must not become creases everywhere). */
#define REF_TRIANGLES 16384.0
#define MAX_SCALE 8.0
/* the most vertices one bridging search settles */
#define MAX_VISIT 1024
/* the shortest crease curve whose ends are bridged, in reference spacings */
#define MIN_CURVE 1.0
/* all bridging searches together settle at most this many vertices per
 * mesh vertex (a noisy scan has an end at every other vertex) */
#define BUDGET 4
/* the longest bridge, in reference spacings (fold_angle) */
#define RCAP 4.0

static void face_normal(const double *q, const uint32_t *tv, double *n)
{
    const double *a = q + 3 * (size_t)tv[0], *b = q + 3 * (size_t)tv[1], *c = q + 3 * (size_t)tv[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double l;
    n[0] = u[1] * w[2] - u[2] * w[1];
    n[1] = u[2] * w[0] - u[0] * w[2];
    n[2] = u[0] * w[1] - u[1] * w[0];
    l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (l > 0.0) {
        n[0] /= l;
        n[1] /= l;
        n[2] /= l;
    }
}

/* The vertex of triangle tv that is neither a nor b. */
static uint32_t far_vertex(const uint32_t *tv, uint32_t a, uint32_t b)
{
    for (int k = 0; k < 3; ++k)
        if (tv[k] != a && tv[k] != b) return tv[k];
    return tv[0];
}

/* The inward fold of edge e in radians, as a mesh of REF_TRIANGLES
 * triangles over the same surface would show it: the angle between its two
 * triangles' normals where they fold inwards (0 where they fold outwards,
 * or for an edge without exactly two triangles of one component), times
 * the reference spacing over the distance between the two triangles'
 * centroids. Across a smooth bend the angle grows with the spacing, so a
 * coarse and a fine mesh of one shape give the same folds; a sharp crease
 * stays a crease at any density. href holds each part's reference
 * spacing. */
static double fold_angle(const mdc_mesh *m, const double *q, const double *normal, const uint32_t *tri_comp,
                         const double *href, uint32_t e)
{
    uint32_t f, g, a, b, cg;
    const double *pa;
    double d, dot;
    if (m->edge_face_off[e + 1] - m->edge_face_off[e] != 2) return 0;
    f = m->edge_face[m->edge_face_off[e]];
    g = m->edge_face[m->edge_face_off[e] + 1];
    if (tri_comp[f] != tri_comp[g]) return 0;
    if (!mdc__tri_distinct(m->tri + 3 * (size_t)f) || !mdc__tri_distinct(m->tri + 3 * (size_t)g)) return 0;
    dot = normal[3 * (size_t)f] * normal[3 * (size_t)g] + normal[3 * (size_t)f + 1] * normal[3 * (size_t)g + 1] +
          normal[3 * (size_t)f + 2] * normal[3 * (size_t)g + 2];
    if (!(dot < 1.0)) return 0;
    a = m->edge_v[2 * (size_t)e];
    b = m->edge_v[2 * (size_t)e + 1];
    cg = far_vertex(m->tri + 3 * (size_t)g, a, b);
    pa = q + 3 * (size_t)a;
    d = normal[3 * (size_t)f] * (q[3 * (size_t)cg] - pa[0]) + normal[3 * (size_t)f + 1] * (q[3 * (size_t)cg + 1] - pa[1]) +
        normal[3 * (size_t)f + 2] * (q[3 * (size_t)cg + 2] - pa[2]);
    /* the far vertex of g above f's plane: a fold inwards */
    if (!(d > 0.0)) return 0.0;
    {
        const uint32_t *tf = m->tri + 3 * (size_t)f, *tg = m->tri + 3 * (size_t)g;
        double h2 = 0.0, scale;
        for (int k = 0; k < 3; ++k) {
            double x = (q[3 * (size_t)tf[0] + k] + q[3 * (size_t)tf[1] + k] + q[3 * (size_t)tf[2] + k] -
                        q[3 * (size_t)tg[0] + k] - q[3 * (size_t)tg[1] + k] - q[3 * (size_t)tg[2] + k]) / 3.0;
            h2 += x * x;
        }
        scale = h2 > 0.0 ? href[m->face_part[f]] / sqrt(h2) : MAX_SCALE;
        if (scale > MAX_SCALE) scale = MAX_SCALE;
        return acos(dot < -1.0 ? -1.0 : dot) * scale;
    }
}

/* Vertex v's neighbours through the edges of its triangles. Calls
 * visit(ctx, edge, other end) for each edge once per triangle. */
typedef struct bridge_state {
    const mdc_mesh *m;
    const double *q;
    const uint32_t *tri_comp;
    uint8_t *crease;
    uint32_t *cdeg;      /* crease edges at each vertex */
    uint32_t *curve;     /* union-find over vertices through crease edges */
    const double *unit;  /* per part: the unit of distances (qdist) */
    uint32_t *elen;      /* per edge: its length in units */
    const uint32_t *vpart; /* per vertex: its part */
    uint32_t *curve_len; /* per curve root */
    uint32_t *dist;      /* Dijkstra distance, valid where stamp == run */
    uint32_t *pred;      /* edge the path came through */
    uint32_t *stamp;
    uint32_t *cd;        /* distance along the own curve, valid where cstamp == run */
    uint32_t *cstamp;
    uint32_t *queue;
    mdc__heap heap;
    uint32_t run;
} bridge_state;

/* Distances of the bridging search are whole numbers of a unit, a 64th of
 * the part's reference spacing, summed exactly: a regular mesh has many
 * paths of equal length, and the rounding noise of a scaled or moved copy
 * must not choose among them (ties go by vertex id, in the order the heap
 * pops them). */
static uint32_t qdist(const double *q, const double *unit, const uint32_t *vpart, uint32_t a, uint32_t b)
{
    double dx = q[3 * (size_t)a] - q[3 * (size_t)b], dy = q[3 * (size_t)a + 1] - q[3 * (size_t)b + 1],
           dz = q[3 * (size_t)a + 2] - q[3 * (size_t)b + 2];
    double x = sqrt(dx * dx + dy * dy + dz * dz) / unit[vpart[a]];
    return x < 1e6 ? (uint32_t)(x + 0.5) : 1000000u;
}

static uint64_t dist_key(uint32_t x, uint32_t v) { return mdc__heap_key(x, v); }

/* Whether vertex v touches a triangle of another component than c. */
static int on_border(const bridge_state *b, uint32_t v, uint32_t c)
{
    const mdc_mesh *m = b->m;
    for (uint32_t i = m->vert_face_off[v]; i < m->vert_face_off[v + 1]; ++i)
        if (b->tri_comp[m->vert_face[i]] != c) return 1;
    return 0;
}

/* Distances along the crease curve from endpoint v, up to `limit` and
 * MAX_VISIT vertices (a vertex not reached counts as far along the curve). */
static size_t curve_distances(bridge_state *b, uint32_t v, uint32_t limit)
{
    const mdc_mesh *m = b->m;
    size_t qh = 0, qt = 0;
    b->cstamp[v] = b->run;
    b->cd[v] = 0;
    b->queue[qt++] = v;
    while (qh < qt && qh < MAX_VISIT) {
        uint32_t x = b->queue[qh++];
        for (uint32_t i = m->vert_face_off[x]; i < m->vert_face_off[x + 1]; ++i) {
            uint32_t f = m->vert_face[i];
            for (int k = 0; k < 3; ++k) {
                uint32_t e = m->face_edge[3 * (size_t)f + k], y, nd;
                if (!b->crease[e]) continue;
                y = m->edge_v[2 * (size_t)e] == x ? m->edge_v[2 * (size_t)e + 1]
                    : m->edge_v[2 * (size_t)e + 1] == x ? m->edge_v[2 * (size_t)e] : NONE;
                if (y == NONE) continue;
                nd = b->cd[x] + b->elen[e];
                if (nd > limit) continue;
                if (b->cstamp[y] == b->run && b->cd[y] <= nd) continue;
                if (b->cstamp[y] != b->run && qt < m->nv) b->queue[qt++] = y;
                b->cstamp[y] = b->run;
                b->cd[y] = nd;
            }
        }
    }
    return qh;
}

/* Bridges the open end v of a crease curve of component c; marks the path's
 * edges as crease edges. max_visit bounds the search. */
static size_t bridge_end(bridge_state *b, uint32_t v, uint32_t c, uint32_t radius, size_t max_visit)
{
    const mdc_mesh *m = b->m;
    uint32_t own = mdc__uf_find(b->curve, v), target = NONE;
    size_t visited = 0;
    ++b->run;
    visited = curve_distances(b, v, 3 * radius);
    b->stamp[v] = b->run;
    b->dist[v] = 0;
    b->pred[v] = NONE;
    mdc__heap_push(&b->heap, dist_key(0, v));
    while (b->heap.size > 0) {
        uint32_t x = mdc__heap_pop(&b->heap, NULL);
        uint32_t dx = b->dist[x];
        if (x != v) {
            int is_target = 0;
            if (on_border(b, x, c)) is_target = 1;
            else if (b->cdeg[x] > 0) {
                if (mdc__uf_find(b->curve, x) != own) is_target = 1;
                /* its own curve, coming back: only when the way round is
                 * much longer than the way across */
                else if (b->cstamp[x] != b->run || b->cd[x] > 3 * dx) is_target = 1;
            }
            if (is_target) {
                target = x;
                break;
            }
        }
        if (++visited > 2 * max_visit) break;
        for (uint32_t i = m->vert_face_off[x]; i < m->vert_face_off[x + 1]; ++i) {
            uint32_t f = m->vert_face[i];
            if (b->tri_comp[f] != c) continue;
            for (int k = 0; k < 3; ++k) {
                uint32_t e = m->face_edge[3 * (size_t)f + k], y, nd;
                y = m->edge_v[2 * (size_t)e] == x ? m->edge_v[2 * (size_t)e + 1]
                    : m->edge_v[2 * (size_t)e + 1] == x ? m->edge_v[2 * (size_t)e] : NONE;
                if (y == NONE) continue;
                nd = dx + b->elen[e];
                if (nd > radius) continue;
                if (b->stamp[y] == b->run) {
                    if (b->dist[y] <= nd) continue;
                    b->dist[y] = nd;
                    b->pred[y] = e;
                    if (mdc__heap_contains(&b->heap, y)) mdc__heap_update(&b->heap, dist_key(nd, y));
                    continue; /* settled already */
                }
                b->stamp[y] = b->run;
                b->dist[y] = nd;
                b->pred[y] = e;
                mdc__heap_push(&b->heap, dist_key(nd, y));
            }
        }
    }
    while (b->heap.size > 0) (void)mdc__heap_pop(&b->heap, NULL);
    if (target == NONE) return visited;
    for (uint32_t x = target; x != v;) {
        uint32_t e = b->pred[x];
        if (e == NONE) break;
        b->crease[e] = 1;
        x = m->edge_v[2 * (size_t)e] == x ? m->edge_v[2 * (size_t)e + 1] : m->edge_v[2 * (size_t)e];
    }
    return visited;
}

static int u64_cmp(const void *x, const void *y)
{
    uint64_t a = *(const uint64_t *)x, b = *(const uint64_t *)y;
    return a < b ? -1 : a > b;
}

/* Bridges every open end of the crease curves (see the top of the file). */
static int bridge_all(const mdc__alloc *al, const mdc_mesh *m, const double *q, const uint32_t *tri_comp,
                      const double *unit, const uint32_t *vpart, uint8_t *crease, double ratio)
{
    const size_t nv = m->nv;
    bridge_state b;
    uint64_t *ends = NULL; /* (longest curve first, vertex) */
    size_t nends = 0, budget = BUDGET * nv;
    int ok = 0;
    memset(&b, 0, sizeof b);
    b.m = m;
    b.q = q;
    b.tri_comp = tri_comp;
    b.crease = crease;
    b.unit = unit;
    b.vpart = vpart;
    b.cdeg = (uint32_t *)mdc__calloc_array(al, nv, sizeof(uint32_t));
    b.curve = (uint32_t *)mdc__malloc_array(al, nv, sizeof(uint32_t));
    b.curve_len = (uint32_t *)mdc__calloc_array(al, nv, sizeof(uint32_t));
    b.dist = (uint32_t *)mdc__malloc_array(al, nv, sizeof(uint32_t));
    b.pred = (uint32_t *)mdc__malloc_array(al, nv, sizeof(uint32_t));
    b.stamp = (uint32_t *)mdc__calloc_array(al, nv, sizeof(uint32_t));
    b.cd = (uint32_t *)mdc__malloc_array(al, nv, sizeof(uint32_t));
    b.cstamp = (uint32_t *)mdc__calloc_array(al, nv, sizeof(uint32_t));
    b.queue = (uint32_t *)mdc__malloc_array(al, nv, sizeof(uint32_t));
    b.elen = (uint32_t *)mdc__malloc_array(al, m->ne ? m->ne : 1, sizeof(uint32_t));
    ends = (uint64_t *)mdc__malloc_array(al, nv, sizeof(uint64_t));
    if (!b.cdeg || !b.curve || !b.curve_len || !b.dist || !b.pred || !b.stamp || !b.cd || !b.cstamp ||
        !b.queue || !b.elen || !ends || !mdc__heap_init(al, &b.heap, nv))
        goto done;
    for (size_t e = 0; e < m->ne; ++e)
        b.elen[e] = qdist(q, unit, vpart, m->edge_v[2 * e], m->edge_v[2 * e + 1]);
    for (size_t v = 0; v < nv; ++v) b.curve[v] = (uint32_t)v;
    for (size_t e = 0; e < m->ne; ++e) {
        uint32_t a, c, ra, rc;
        if (!crease[e]) continue;
        a = m->edge_v[2 * e];
        c = m->edge_v[2 * e + 1];
        b.cdeg[a]++;
        b.cdeg[c]++;
        ra = mdc__uf_find(b.curve, a);
        rc = mdc__uf_find(b.curve, c);
        if (ra != rc) {
            if (rc < ra) {
                uint32_t t = ra;
                ra = rc;
                rc = t;
            }
            b.curve[rc] = ra;
            b.curve_len[ra] += b.curve_len[rc];
        }
        b.curve_len[ra] += b.elen[e];
    }
    /* the open ends of curves of at least MIN_CURVE spacings (a shorter one
     * is a dent, or noise), longest curve first, then by vertex: where a
     * noisy mesh has more ends than the search budget allows, the longest
     * creases are the ones bridged */
    for (size_t v = 0; v < nv; ++v) {
        uint32_t len;
        if (b.cdeg[v] != 1) continue;
        len = b.curve_len[mdc__uf_find(b.curve, (uint32_t)v)];
        if (len < (uint32_t)(MIN_CURVE * 64.0)) continue;
        ends[nends++] = ((uint64_t)(UINT32_MAX - len) << 32) | (uint64_t)v;
    }
    if (nends) qsort(ends, nends, sizeof *ends, u64_cmp);
    /* the ends are listed first, then bridged: a bridge made earlier must
     * not make later ends look closed */
    for (size_t i = 0; i < nends && budget > 0; ++i) {
        uint32_t v = (uint32_t)(ends[i] & UINT32_MAX), c = NONE;
        double radius = ratio * (double)b.curve_len[mdc__uf_find(b.curve, v)];
        double cap = RCAP * 64.0; /* in units: RCAP reference spacings */
        size_t used;
        for (uint32_t j = m->vert_face_off[v]; j < m->vert_face_off[v + 1]; ++j) {
            uint32_t f = m->vert_face[j];
            for (int k = 0; k < 3; ++k)
                if (crease[m->face_edge[3 * (size_t)f + k]]) c = tri_comp[f];
        }
        if (c == NONE) continue;
        if (cap < radius) radius = cap;
        used = bridge_end(&b, v, c, radius < 1e6 ? (uint32_t)radius : 1000000u, MAX_VISIT);
        budget = used < budget ? budget - used : 0;
    }
    ok = 1;
done:
    mdc__heap_free(al, &b.heap);
    mdc__free(al, b.cdeg);
    mdc__free(al, b.curve);
    mdc__free(al, b.curve_len);
    mdc__free(al, b.dist);
    mdc__free(al, b.pred);
    mdc__free(al, b.stamp);
    mdc__free(al, b.cd);
    mdc__free(al, b.cstamp);
    mdc__free(al, b.queue);
    mdc__free(al, b.elen);
    mdc__free(al, ends);
    return ok;
}

/* One boundary edge between two regions of one component. */
typedef struct bedge {
    uint32_t a, b, e; /* regions a < b, edge */
    float fold;
} bedge;

static int bedge_cmp(const void *x, const void *y)
{
    const bedge *p = (const bedge *)x, *r = (const bedge *)y;
    if (p->a != r->a) return p->a < r->a ? -1 : 1;
    if (p->b != r->b) return p->b < r->b ? -1 : 1;
    return p->e < r->e ? -1 : p->e > r->e;
}

static double edge_length(const mdc_mesh *m, const double *q, uint32_t e)
{
    const double *pa = q + 3 * (size_t)m->edge_v[2 * (size_t)e], *pb = q + 3 * (size_t)m->edge_v[2 * (size_t)e + 1];
    double dx = pa[0] - pb[0], dy = pa[1] - pb[1], dz = pa[2] - pb[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* The borders between regions: for every manifold edge whose two triangles
 * lie in two regions (of one component unless all_components), the edge
 * both ways, (a, b) and (b, a), sorted by regions then edge. fold: each
 * edge's fold, or NULL to mark instead whether the two triangles were of
 * one component (1) or not (0). Returns 0 when out of memory. */
static int collect_borders(const mdc__alloc *al, const mdc_mesh *m, const uint32_t *tri_comp,
                           const uint32_t *region, const float *fold, int all_components, bedge **out,
                           size_t *count)
{
    size_t nb = 0, cap = 0;
    bedge *be = NULL;
    for (size_t e = 0; e < m->ne; ++e) {
        uint32_t f, g;
        if (m->edge_face_off[e + 1] - m->edge_face_off[e] != 2) continue;
        f = m->edge_face[m->edge_face_off[e]];
        g = m->edge_face[m->edge_face_off[e] + 1];
        if (region[f] == region[g] || (!all_components && tri_comp[f] != tri_comp[g])) continue;
        if (nb + 2 > cap) {
            size_t nc = cap ? 2 * cap : 256;
            bedge *b2 = (bedge *)mdc__realloc_array(al, be, nc, sizeof(bedge));
            if (!b2) {
                mdc__free(al, be);
                return 0;
            }
            be = b2;
            cap = nc;
        }
        be[nb].a = region[f];
        be[nb].b = region[g];
        be[nb].e = (uint32_t)e;
        be[nb].fold = fold ? fold[e] : tri_comp[f] == tri_comp[g] ? 1.0f : 0.0f;
        be[nb + 1] = be[nb];
        be[nb + 1].a = region[g];
        be[nb + 1].b = region[f];
        nb += 2;
    }
    if (nb) qsort(be, nb, sizeof *be, bedge_cmp);
    *out = be;
    *count = nb;
    return 1;
}

/* Renumbers regions after unions (roots are the least id of their set):
 * a component's own id (below ncomp) stays where its first region holds
 * it, the others follow from ncomp in order of their lowest triangle. */
static void renumber(uint32_t *parent, uint32_t *region, size_t nf, uint32_t *newid, size_t nreg, size_t ncomp,
                     size_t *next)
{
    memset(newid, 0xff, nreg * sizeof(uint32_t));
    *next = ncomp;
    for (size_t t = 0; t < nf; ++t) {
        uint32_t r = mdc__uf_find(parent, region[t]);
        if (newid[r] == NONE) newid[r] = r < ncomp ? r : (uint32_t)(*next)++;
        region[t] = newid[r];
    }
}

/* Joins the regions of one component whose common boundary folds inwards
 * by less than `strength` on average (length-weighted; bridged edges
 * count with their own fold, usually none): a weak crease. Regions are
 * renumbered: the first of each component keeps the component's id, the
 * others follow from ncomp in order of their lowest triangle. */
static mdc_status merge_weak(const mdc__alloc *al, const mdc_mesh *m, const double *q, const float *fold,
                             const uint32_t *tri_comp, uint32_t *region, size_t ncomp, size_t *next,
                             double strength)
{
    const size_t nf = m->nf;
    size_t nb = 0, nreg = *next;
    bedge *be = NULL;
    uint32_t *parent = NULL, *newid = NULL;
    mdc_status st = MDC_ERROR_OUT_OF_MEMORY;
    if (!collect_borders(al, m, tri_comp, region, fold, 0, &be, &nb)) goto done;
    parent = (uint32_t *)mdc__malloc_array(al, nreg, sizeof(uint32_t));
    newid = (uint32_t *)mdc__malloc_array(al, nreg, sizeof(uint32_t));
    if (!parent || !newid) goto done;
    for (size_t r = 0; r < nreg; ++r) parent[r] = (uint32_t)r;
    for (size_t i = 0; i < nb;) {
        size_t j = i;
        double len = 0.0, sum = 0.0;
        for (; j < nb && be[j].a == be[i].a && be[j].b == be[i].b; ++j) {
            double l = edge_length(m, q, be[j].e);
            len += l;
            sum += l * (double)be[j].fold;
        }
        /* each pair is listed both ways; one is enough */
        if (be[i].a < be[i].b && len > 0.0 && sum < strength * len) {
            uint32_t ra = mdc__uf_find(parent, be[i].a), rb = mdc__uf_find(parent, be[i].b);
            if (ra != rb) {
                if (rb < ra) parent[ra] = rb;
                else parent[rb] = ra;
            }
        }
        i = j;
    }
    renumber(parent, region, nf, newid, nreg, ncomp, next);
    st = MDC_OK;
done:
    mdc__free(al, be);
    mdc__free(al, parent);
    mdc__free(al, newid);
    if (st == MDC_ERROR_OUT_OF_MEMORY) return mdc__fail_simple(NULL, st, "out of memory");
    return st;
}

/* Merges the bands that a crease leaves between itself and a nearby cut
 * into the neighbour they share the longest border with: a sweep's planar
 * cut near a crease loop, or the two edges of a wide fillet, make two cuts
 * where a person draws one part boundary. A region is a band when some of
 * its border is a crease (it borders another region of the component it
 * was cut from) and its area is below `band` times the square of its
 * whole border over 8 pi: a band of height h round a tube of radius r has
 * two borders of length 2 pi r, so area / border^2 = h / (8 pi r), and
 * `band` is the height in radii. */
mdc_status mdc__crease_bands(const mdc__alloc *al, const mdc_mesh *m, const double *q,
                             const uint32_t *tri_comp, uint32_t *region, size_t nreg, double band,
                             mdc_diag *diag)
{
    const size_t nf = m->nf;
    size_t nb = 0;
    bedge *be = NULL; /* (region, neighbour region) both ways, with the edge */
    uint32_t *parent = NULL, *best = NULL;
    double *area = NULL, *own = NULL, *other = NULL, *bestlen = NULL;
    mdc_status st = MDC_ERROR_OUT_OF_MEMORY;
    if (nf == 0 || nreg == 0) return MDC_OK;
    parent = (uint32_t *)mdc__malloc_array(al, nreg, sizeof(uint32_t));
    best = (uint32_t *)mdc__malloc_array(al, nreg, sizeof(uint32_t));
    area = (double *)mdc__calloc_array(al, nreg, sizeof(double));
    own = (double *)mdc__calloc_array(al, nreg, sizeof(double));
    other = (double *)mdc__calloc_array(al, nreg, sizeof(double));
    bestlen = (double *)mdc__calloc_array(al, nreg, sizeof(double));
    if (!parent || !best || !area || !own || !other || !bestlen) goto done;
    for (size_t t = 0; t < nf; ++t) {
        const uint32_t *tv = m->tri + 3 * t;
        area[region[t]] += mdc__tri_area(q + 3 * (size_t)tv[0], q + 3 * (size_t)tv[1], q + 3 * (size_t)tv[2]);
    }
    if (!collect_borders(al, m, tri_comp, region, NULL, 1, &be, &nb)) goto done;
    for (size_t r = 0; r < nreg; ++r) {
        parent[r] = (uint32_t)r;
        best[r] = NONE;
    }
    for (size_t i = 0; i < nb;) {
        size_t j = i;
        double len_own = 0.0, len_other = 0.0;
        /* merged fragments mix the two kinds of border between one pair */
        for (; j < nb && be[j].a == be[i].a && be[j].b == be[i].b; ++j) {
            double l = edge_length(m, q, be[j].e);
            if (be[j].fold > 0.5f) len_own += l;
            else len_other += l;
        }
        own[be[i].a] += len_own;
        other[be[i].a] += len_other;
        if (len_own + len_other > bestlen[be[i].a]) {
            bestlen[be[i].a] = len_own + len_other;
            best[be[i].a] = be[i].b;
        }
        i = j;
    }
    for (size_t r = 0; r < nreg; ++r) {
        double border = own[r] + other[r];
        uint32_t ra, rb;
        if (best[r] == NONE || !(own[r] > 0.0)) continue;
        if (!(area[r] < band * border * border / (8.0 * 3.14159265358979323846))) continue;
        ra = mdc__uf_find(parent, (uint32_t)r);
        rb = mdc__uf_find(parent, best[r]);
        if (ra != rb) parent[ra] = rb;
    }
    for (size_t t = 0; t < nf; ++t) region[t] = mdc__uf_find(parent, region[t]);
    st = MDC_OK;
done:
    mdc__free(al, be);
    mdc__free(al, parent);
    mdc__free(al, best);
    mdc__free(al, area);
    mdc__free(al, own);
    mdc__free(al, other);
    mdc__free(al, bestlen);
    if (st == MDC_ERROR_OUT_OF_MEMORY) return mdc__fail_simple(diag, st, "out of memory merging crease bands");
    return st;
}

/* Whether triangle tv runs from a to b along one of its sides. */
static int runs(const uint32_t *tv, uint32_t a, uint32_t b)
{
    return (tv[0] == a && tv[1] == b) || (tv[1] == a && tv[2] == b) || (tv[2] == a && tv[0] == b);
}

/* Turns the normals outwards, whatever the winding of the input: the
 * triangles joined through manifold edges are wound alike (breadth first,
 * in triangle order), and each such patch is turned so that the volume it
 * encloses is positive. A concave fold is then one that folds inwards,
 * as a person sees it, even where the file winds faces the other way. */
static int orient_normals(const mdc__alloc *al, const mdc_mesh *m, const double *q, double *normal)
{
    const size_t nf = m->nf;
    if (m->stats.inconsistent_edges == 0 && m->stats.nonmanifold_edges == 0 &&
        m->stats.nonmanifold_vertices == 0) {
        /* every part is one patch wound alike already: one pass in triangle
         * order sums each part's volume */
        double *vol = (double *)mdc__calloc_array(al, m->nparts ? m->nparts : 1, sizeof(double));
        if (!vol) return 0;
        for (size_t f = 0; f < nf; ++f) {
            const uint32_t *tf = m->tri + 3 * f;
            const double *a = q + 3 * (size_t)tf[0], *b = q + 3 * (size_t)tf[1], *c = q + 3 * (size_t)tf[2];
            vol[m->face_part[f]] += a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
                                    a[2] * (b[0] * c[1] - b[1] * c[0]);
        }
        for (size_t t = 0; t < nf; ++t)
            if (vol[m->face_part[t]] < 0.0)
                for (int k = 0; k < 3; ++k) normal[3 * t + k] = -normal[3 * t + k];
        mdc__free(al, vol);
        return 1;
    }
    int8_t *flip = (int8_t *)mdc__calloc_array(al, nf, 1); /* 0 unseen, 1 kept, -1 turned */
    uint32_t *queue = (uint32_t *)mdc__malloc_array(al, nf, sizeof(uint32_t));
    if (!flip || !queue) {
        mdc__free(al, flip);
        mdc__free(al, queue);
        return 0;
    }
    for (size_t s0 = 0; s0 < nf; ++s0) {
        size_t qh = 0, qt = 0;
        double vol = 0.0;
        if (flip[s0]) continue;
        flip[s0] = 1;
        queue[qt++] = (uint32_t)s0;
        while (qh < qt) {
            uint32_t f = queue[qh++];
            const uint32_t *tf = m->tri + 3 * (size_t)f;
            const double *a = q + 3 * (size_t)tf[0], *b = q + 3 * (size_t)tf[1], *c = q + 3 * (size_t)tf[2];
            vol += flip[f] * (a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
                              a[2] * (b[0] * c[1] - b[1] * c[0]));
            for (int k = 0; k < 3; ++k) {
                uint32_t e = m->face_edge[3 * (size_t)f + k], g, ea, eb;
                if (m->edge_face_off[e + 1] - m->edge_face_off[e] != 2) continue;
                g = m->edge_face[m->edge_face_off[e]];
                if (g == f) g = m->edge_face[m->edge_face_off[e] + 1];
                if (flip[g]) continue;
                ea = m->edge_v[2 * (size_t)e];
                eb = m->edge_v[2 * (size_t)e + 1];
                /* wound alike, the two run along their edge in opposite directions */
                flip[g] = (int8_t)(runs(tf, ea, eb) == runs(m->tri + 3 * (size_t)g, ea, eb) ? -flip[f] : flip[f]);
                queue[qt++] = g;
            }
        }
        if (vol < 0.0)
            for (size_t i = 0; i < qt; ++i) flip[queue[i]] = (int8_t)-flip[queue[i]];
    }
    for (size_t t = 0; t < nf; ++t)
        if (flip[t] < 0)
            for (int k = 0; k < 3; ++k) normal[3 * t + k] = -normal[3 * t + k];
    mdc__free(al, flip);
    mdc__free(al, queue);
    return 1;
}

static int area_cmp(const void *x, const void *y)
{
    const double *a = (const double *)x, *b = (const double *)y;
    if (a[0] != b[0]) return a[0] < b[0] ? -1 : 1;
    return a[1] < b[1] ? -1 : a[1] > b[1];
}

/* Joins each crease region below min_area of its part to the region of its
 * own component it shares the longest border with, smallest first: a
 * crease that cuts a limb into pieces too small to stand must give the
 * limb back, not let its pieces drift one by one into the body across the
 * sweep's cut. Regions ids are then as merge_weak leaves them. */
static mdc_status merge_tiny(const mdc__alloc *al, const mdc_mesh *m, const double *q, const uint32_t *tri_comp,
                             uint32_t *region, size_t ncomp, size_t *next, double min_area)
{
    const size_t nf = m->nf;
    size_t nb = 0, nreg = *next, npair = 0;
    bedge *be = NULL;
    uint32_t *parent = NULL, *newid = NULL, *pair_off = NULL;
    double *area = NULL, *part_area = NULL, *order = NULL, *pair_len = NULL;
    uint32_t *pair_b = NULL;
    mdc_status st = MDC_ERROR_OUT_OF_MEMORY;
    parent = (uint32_t *)mdc__malloc_array(al, nreg, sizeof(uint32_t));
    newid = (uint32_t *)mdc__malloc_array(al, nreg, sizeof(uint32_t));
    pair_off = (uint32_t *)mdc__calloc_array(al, nreg + 1, sizeof(uint32_t));
    area = (double *)mdc__calloc_array(al, nreg, sizeof(double));
    order = (double *)mdc__malloc_array(al, nreg, 2 * sizeof(double));
    part_area = (double *)mdc__calloc_array(al, m->nparts ? m->nparts : 1, sizeof(double));
    if (!parent || !newid || !pair_off || !area || !order || !part_area) goto done;
    for (size_t t = 0; t < nf; ++t) {
        const uint32_t *tv = m->tri + 3 * t;
        double a = mdc__tri_area(q + 3 * (size_t)tv[0], q + 3 * (size_t)tv[1], q + 3 * (size_t)tv[2]);
        area[region[t]] += a;
        part_area[m->face_part[t]] += a;
    }
    if (!collect_borders(al, m, tri_comp, region, NULL, 0, &be, &nb)) goto done;
    /* the pairs of each region with their border lengths, CSR by region */
    pair_b = (uint32_t *)mdc__malloc_array(al, nb ? nb : 1, sizeof(uint32_t));
    pair_len = (double *)mdc__malloc_array(al, nb ? nb : 1, sizeof(double));
    if (!pair_b || !pair_len) goto done;
    for (size_t i = 0; i < nb;) {
        size_t j = i;
        double len = 0.0;
        for (; j < nb && be[j].a == be[i].a && be[j].b == be[i].b; ++j) len += edge_length(m, q, be[j].e);
        pair_b[npair] = be[i].b;
        pair_len[npair] = len;
        pair_off[be[i].a + 1]++;
        ++npair;
        i = j;
    }
    for (size_t r = 0; r < nreg; ++r) pair_off[r + 1] += pair_off[r];
    for (size_t r = 0; r < nreg; ++r) {
        parent[r] = (uint32_t)r;
        order[2 * r] = area[r];
        order[2 * r + 1] = (double)r;
    }
    qsort(order, nreg, 2 * sizeof(double), area_cmp);
    {
        /* a region's part: that of any of its triangles */
        uint32_t *rpart = newid;
        memset(rpart, 0, nreg * sizeof(uint32_t)); /* ids without triangles: merged away before */
        for (size_t t = 0; t < nf; ++t) rpart[region[t]] = m->face_part[t];
        for (size_t k = 0; k < nreg; ++k) {
            uint32_t r = (uint32_t)order[2 * k + 1], root = mdc__uf_find(parent, r), best = NONE;
            double bl = -1.0;
            if (!(area[root] < min_area * part_area[rpart[r]])) continue;
            for (uint32_t i = pair_off[r]; i < pair_off[r + 1]; ++i) {
                uint32_t o = mdc__uf_find(parent, pair_b[i]);
                if (o == root) continue;
                if (pair_len[i] > bl || (pair_len[i] == bl && o < best)) {
                    bl = pair_len[i];
                    best = o;
                }
            }
            if (best == NONE) continue;
            /* the lower id stays the root, so a component keeps its own id */
            if (best < root) {
                parent[root] = best;
                area[best] += area[root];
            } else {
                parent[best] = root;
                area[root] += area[best];
            }
        }
    }
    renumber(parent, region, nf, newid, nreg, ncomp, next);
    st = MDC_OK;
done:
    mdc__free(al, be);
    mdc__free(al, parent);
    mdc__free(al, newid);
    mdc__free(al, pair_off);
    mdc__free(al, pair_b);
    mdc__free(al, pair_len);
    mdc__free(al, area);
    mdc__free(al, order);
    mdc__free(al, part_area);
    return st;
}

mdc_status mdc__crease_regions(const mdc__alloc *al, const mdc_mesh *m, const double *q,
                               const mdc__crease_params *cp, uint32_t *tri_comp, size_t *ncomp,
                               mdc_diag *diag)
{
    const size_t nf = m->nf;
    double *normal = NULL;
    uint8_t *crease = NULL;
    float *fold = NULL;
    double *href = NULL;
    uint32_t *region = NULL, *stack = NULL, *first = NULL, *estamp = NULL;
    size_t next = *ncomp;
    mdc_status st = MDC_ERROR_OUT_OF_MEMORY;

    if (nf == 0 || !(cp->angle > 0.0)) return MDC_OK;
    normal = (double *)mdc__malloc_array(al, nf, 3 * sizeof(double));
    crease = (uint8_t *)mdc__calloc_array(al, m->ne ? m->ne : 1, 1);
    fold = (float *)mdc__malloc_array(al, m->ne ? m->ne : 1, sizeof(float));
    href = (double *)mdc__calloc_array(al, m->nparts ? m->nparts : 1, sizeof(double));
    region = (uint32_t *)mdc__malloc_array(al, nf, sizeof(uint32_t));
    estamp = (uint32_t *)mdc__malloc_array(al, m->ne ? m->ne : 1, sizeof(uint32_t));
    stack = (uint32_t *)mdc__malloc_array(al, nf, sizeof(uint32_t));
    first = (uint32_t *)mdc__malloc_array(al, *ncomp ? *ncomp : 1, sizeof(uint32_t));
    if (!normal || !crease || !fold || !href || !region || !estamp || !stack || !first) goto done;
    memset(estamp, 0xff, (m->ne ? m->ne : 1) * sizeof(uint32_t));
    for (size_t t = 0; t < nf; ++t) {
        const uint32_t *tv = m->tri + 3 * t;
        face_normal(q, tv, normal + 3 * t);
        href[m->face_part[t]] += mdc__tri_area(q + 3 * (size_t)tv[0], q + 3 * (size_t)tv[1], q + 3 * (size_t)tv[2]);
    }
    /* the spacing of REF_TRIANGLES equilateral triangles over the part:
     * their centroids lie sqrt(4 A / (sqrt(3) n)) / sqrt(3) apart */
    for (size_t p = 0; p < m->nparts; ++p) href[p] = sqrt(4.0 * href[p] / (sqrt(3.0) * REF_TRIANGLES)) / sqrt(3.0);
    if (!orient_normals(al, m, q, normal)) goto done;
    for (size_t e = 0; e < m->ne; ++e) {
        fold[e] = (float)fold_angle(m, q, normal, tri_comp, href, (uint32_t)e);
        crease[e] = (uint8_t)(fold[e] > cp->angle);
    }
    if (cp->bridge > 0.0) {
        uint32_t *vpart = (uint32_t *)mdc__calloc_array(al, m->nv ? m->nv : 1, sizeof(uint32_t));
        double *unit = (double *)mdc__malloc_array(al, m->nparts ? m->nparts : 1, sizeof(double));
        int ok = vpart && unit;
        if (ok) {
            for (size_t t = 0; t < nf; ++t)
                for (int k = 0; k < 3; ++k) vpart[m->tri[3 * t + k]] = m->face_part[t];
            for (size_t p = 0; p < m->nparts; ++p) unit[p] = href[p] > 0.0 ? href[p] / 64.0 : 1.0;
            ok = bridge_all(al, m, q, tri_comp, unit, vpart, crease, cp->bridge);
        }
        mdc__free(al, vpart);
        mdc__free(al, unit);
        if (!ok) goto done;
    }
    memset(region, 0xff, nf * sizeof(uint32_t));
    memset(first, 0xff, (*ncomp ? *ncomp : 1) * sizeof(uint32_t));
    /* regions in order of their lowest triangle; the first region of each
     * component keeps its id */
    for (size_t s0 = 0; s0 < nf; ++s0) {
        uint32_t c = tri_comp[s0], id;
        size_t sp = 0;
        if (region[s0] != NONE) continue;
        if (c >= *ncomp) { /* not a component of the sweep: leave it */
            region[s0] = c;
            continue;
        }
        if (first[c] == NONE) {
            first[c] = (uint32_t)s0;
            id = c;
        } else {
            if (next >= NONE - 1) {
                st = mdc__fail_simple(diag, MDC_ERROR_LIMIT_EXCEEDED, "too many crease regions");
                goto done;
            }
            id = (uint32_t)next++;
        }
        region[s0] = id;
        stack[sp++] = (uint32_t)s0;
        while (sp > 0) {
            uint32_t t = stack[--sp];
            for (int k = 0; k < 3; ++k) {
                uint32_t e = m->face_edge[3 * (size_t)t + k];
                /* an edge's triangles are looked at once per region: an
                 * edge that many share (copies, cleanup off) would be
                 * scanned once per triangle */
                if (crease[e] || estamp[e] == id) continue;
                estamp[e] = id;
                for (uint32_t i = m->edge_face_off[e]; i < m->edge_face_off[e + 1]; ++i) {
                    uint32_t g = m->edge_face[i];
                    if (region[g] != NONE || tri_comp[g] != c) continue;
                    region[g] = id;
                    stack[sp++] = g;
                }
            }
        }
    }
    if (cp->min_area > 0.0 && next > *ncomp) {
        st = merge_tiny(al, m, q, tri_comp, region, *ncomp, &next, cp->min_area);
        if (st != MDC_OK) goto done;
    }
    if (cp->strength > 0.0 && next > *ncomp) {
        st = merge_weak(al, m, q, fold, tri_comp, region, *ncomp, &next, cp->strength);
        if (st != MDC_OK) goto done;
        st = MDC_ERROR_OUT_OF_MEMORY;
    }
    memcpy(tri_comp, region, nf * sizeof(uint32_t));
    *ncomp = next;
    st = MDC_OK;
done:
    mdc__free(al, normal);
    mdc__free(al, crease);
    mdc__free(al, fold);
    mdc__free(al, href);
    mdc__free(al, region);
    mdc__free(al, estamp);
    mdc__free(al, stack);
    mdc__free(al, first);
    if (st == MDC_ERROR_OUT_OF_MEMORY) return mdc__fail_simple(diag, st, "out of memory finding crease regions");
    return st;
}
