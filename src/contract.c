/* Length-ordered edge contraction: collapses the shortest edge that still
 * has live triangles to its midpoint until no triangle is left, keeping the
 * associated triangle list (ATL) of every edge, freezing skeletal edges and
 * recording virtual edges.
 *
 * Based on: X. Li, T. W. Toon, T. S. Tan, Z. Huang, "Decomposing Polygon
 * Meshes for Interactive Applications", I3D 2001, sec. 4, sec. 5 (virtual
 * edges) and Appendix A; H. Hoppe, "Progressive Meshes", SIGGRAPH 1996 (edge
 * collapse); ../shared/paper/READING.md sec. 1 for the open points.
 *
 * Data layout. Vertex slots are the mesh's vertices; contracting (u, v)
 * moves the surviving slot u to the midpoint and retires v. A frozen vertex
 * (an endpoint of a skeletal edge) is a separate skeleton vertex ("node")
 * created at the moment of freezing, so a slot can move on after its node
 * was made: that is exactly the paper's "the skeletal edge keeps u where it
 * is and the mesh goes on with w", with a virtual edge (w, node) recorded.
 * Each slot has singly linked lists of its edge ends and triangle corners;
 * entries of dead edges and triangles are unlinked lazily, the next time the
 * list is walked, so every entry is removed once. ATLs and the lists of
 * pending virtual edges are circular lists held by their tail, so two of
 * them join in O(1). One contraction costs O(deg u + deg v) list steps and
 * as many heap updates: O(n log n) for bounded degree. */
#include "contract.h"

#include "heap.h"

#include <math.h>
#include <string.h>

#define NONE UINT32_MAX

enum { EDGE_LIVE = 0, EDGE_SKELETAL = 1, EDGE_DEAD = 2 };

typedef struct cstate {
    const mdc__alloc *al;
    size_t nv, nf, ne;
    size_t bytes, peak;

    double *pos;      /* 3 nv: slot positions */
    uint32_t *chead;  /* nv: first corner of the slot's corner list */
    uint32_t *ccount; /* nv: live corners */
    uint32_t *ehead;  /* nv: first edge end of the slot's edge list */
    uint32_t *node;   /* nv: skeleton vertex the slot is frozen as, or NONE */
    uint32_t *vpend;  /* nv: tail of the slot's pending virtual edges */
    uint32_t *mark;   /* nv: scratch, edge from the surviving slot */
    uint32_t *vpart;  /* nv: mesh part */

    uint32_t *ctv;    /* 3 nf: slot of each corner */
    uint32_t *cnext;  /* 3 nf */
    uint8_t *tdead;   /* nf */
    uint32_t *anext;  /* nf: ATL links */

    uint32_t *ev;     /* 2 ne: slot at each end; end x belongs to edge x/2 */
    uint32_t *enext;  /* 2 ne */
    uint32_t *elive;  /* ne: live triangles */
    uint32_t *eatl;   /* ne: ATL tail */
    uint8_t *estate;  /* ne */
    mdc__heap heap;

    double *npos;     /* nodes */
    uint32_t *npart;
    size_t nn, ncap;
    uint32_t *sk;     /* skeletal edges: node a, node b, edge id */
    size_t nsk, skcap;
    uint32_t *vv;     /* virtual edges: node a, node b (NONE while pending) */
    uint32_t *vnext;
    size_t nvv, vcap;
    uint32_t *dying;  /* scratch: merged edges of the dying triangles */
    size_t ndying, dcap;
} cstate;

static void *track_alloc(cstate *s, size_t count, size_t size)
{
    void *p = mdc__malloc_array(s->al, count ? count : 1, size);
    if (p) {
        s->bytes += (count ? count : 1) * size;
        if (s->bytes > s->peak) s->peak = s->bytes;
    }
    return p;
}

/* Grows a tracked array from *cap to at least need elements (1.5x). */
static int track_grow(cstate *s, void **p, size_t *cap, size_t need, size_t size)
{
    size_t nc;
    void *q;
    if (need <= *cap) return 1;
    nc = *cap < 64 ? 64 : *cap + *cap / 2;
    if (nc < need) nc = need;
    q = mdc__realloc_array(s->al, *p, nc, size);
    if (!q) return 0;
    s->bytes += (nc - *cap) * size;
    if (s->bytes > s->peak) s->peak = s->bytes;
    *p = q;
    *cap = nc;
    return 1;
}

/* Joins two circular lists given by their tails; returns the new tail. */
static uint32_t ring_join(uint32_t *next, uint32_t a, uint32_t b)
{
    uint32_t t;
    if (a == NONE) return b;
    if (b == NONE) return a;
    t = next[a];
    next[a] = next[b];
    next[b] = t;
    return b;
}

static uint64_t edge_key(const cstate *s, uint32_t e)
{
    const double *a = s->pos + 3 * (size_t)s->ev[2 * (size_t)e];
    const double *b = s->pos + 3 * (size_t)s->ev[2 * (size_t)e + 1];
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    /* a nonnegative float's bits order like its value; rounding the length
     * to float makes near-equal lengths (rounding noise of rotated or
     * rescaled copies of a mesh) tie exactly, and ties break by edge id */
    float len = (float)sqrt(dx * dx + dy * dy + dz * dz);
    uint32_t bits;
    memcpy(&bits, &len, sizeof bits);
    return mdc__heap_key(bits, e);
}

/* Grows two parallel tracked arrays to hold one more element. */
static int grow_pair(cstate *s, void **p1, size_t size1, void **p2, size_t size2, size_t n,
                     size_t *cap)
{
    size_t nc;
    void *a, *b;
    if (n < *cap) return 1;
    nc = *cap < 64 ? 64 : *cap + *cap / 2;
    a = mdc__realloc_array(s->al, *p1, nc, size1);
    if (!a) return 0;
    *p1 = a;
    b = mdc__realloc_array(s->al, *p2, nc, size2);
    if (!b) return 0;
    *p2 = b;
    s->bytes += (nc - *cap) * (size1 + size2);
    if (s->bytes > s->peak) s->peak = s->bytes;
    *cap = nc;
    return 1;
}

static int new_node(cstate *s, uint32_t v)
{
    if (!grow_pair(s, (void **)&s->npos, 3 * sizeof(double), (void **)&s->npart, sizeof(uint32_t),
                   s->nn, &s->ncap))
        return 0;
    memcpy(s->npos + 3 * s->nn, s->pos + 3 * (size_t)v, 3 * sizeof(double));
    s->npart[s->nn] = s->vpart[v];
    s->node[v] = (uint32_t)s->nn++;
    return 1;
}

/* Freezes slot v: gives it a skeleton vertex at its current position and
 * resolves the virtual edges waiting for it. */
static int freeze(cstate *s, uint32_t v)
{
    if (s->node[v] == NONE && !new_node(s, v)) return 0;
    if (s->vpend[v] != NONE) {
        uint32_t tail = s->vpend[v], x = tail;
        do {
            x = s->vnext[x];
            s->vv[2 * (size_t)x + 1] = s->node[v];
        } while (x != tail);
        s->vpend[v] = NONE;
    }
    return 1;
}

/* Records a virtual edge from skeleton vertex `from` to wherever slot w
 * will be frozen. */
static int add_pending(cstate *s, uint32_t w, uint32_t from)
{
    uint32_t id;
    if (!grow_pair(s, (void **)&s->vv, 2 * sizeof(uint32_t), (void **)&s->vnext, sizeof(uint32_t),
                   s->nvv, &s->vcap))
        return 0;
    id = (uint32_t)s->nvv++;
    s->vv[2 * (size_t)id] = from;
    s->vv[2 * (size_t)id + 1] = NONE;
    s->vnext[id] = id;
    s->vpend[w] = ring_join(s->vnext, s->vpend[w], id);
    return 1;
}

static int add_skeletal(cstate *s, uint32_t e, uint32_t u, uint32_t x)
{
    if (!freeze(s, u) || !freeze(s, x)) return 0;
    if (!track_grow(s, (void **)&s->sk, &s->skcap, 3 * (s->nsk + 1), sizeof(uint32_t))) return 0;
    s->sk[3 * s->nsk] = s->node[u];
    s->sk[3 * s->nsk + 1] = s->node[x];
    s->sk[3 * s->nsk + 2] = e;
    s->nsk++;
    return 1;
}

static int setup(cstate *s, const mdc_mesh *m, const double *q)
{
    const size_t nv = m->nv, nf = m->nf, ne = m->ne;
    s->nv = nv;
    s->nf = nf;
    s->ne = ne;
    s->pos = (double *)track_alloc(s, nv, 3 * sizeof(double));
    s->chead = (uint32_t *)track_alloc(s, nv, sizeof(uint32_t));
    s->ccount = (uint32_t *)track_alloc(s, nv, sizeof(uint32_t));
    s->ehead = (uint32_t *)track_alloc(s, nv, sizeof(uint32_t));
    s->node = (uint32_t *)track_alloc(s, nv, sizeof(uint32_t));
    s->vpend = (uint32_t *)track_alloc(s, nv, sizeof(uint32_t));
    s->mark = (uint32_t *)track_alloc(s, nv, sizeof(uint32_t));
    s->vpart = (uint32_t *)track_alloc(s, nv, sizeof(uint32_t));
    s->ctv = (uint32_t *)track_alloc(s, nf, 3 * sizeof(uint32_t));
    s->cnext = (uint32_t *)track_alloc(s, nf, 3 * sizeof(uint32_t));
    s->tdead = (uint8_t *)track_alloc(s, nf, 1);
    s->anext = (uint32_t *)track_alloc(s, nf, sizeof(uint32_t));
    s->ev = (uint32_t *)track_alloc(s, ne, 2 * sizeof(uint32_t));
    s->enext = (uint32_t *)track_alloc(s, ne, 2 * sizeof(uint32_t));
    s->elive = (uint32_t *)track_alloc(s, ne, sizeof(uint32_t));
    s->eatl = (uint32_t *)track_alloc(s, ne, sizeof(uint32_t));
    s->estate = (uint8_t *)track_alloc(s, ne, 1);
    if (!s->pos || !s->chead || !s->ccount || !s->ehead || !s->node || !s->vpend || !s->mark ||
        !s->vpart || !s->ctv || !s->cnext || !s->tdead || !s->anext || !s->ev || !s->enext ||
        !s->elive || !s->eatl || !s->estate)
        return 0;
    if (!mdc__heap_init(s->al, &s->heap, ne)) return 0;
    s->bytes += (ne ? ne : 1) * (sizeof(uint64_t) + sizeof(uint32_t));
    if (s->bytes > s->peak) s->peak = s->bytes;

    memcpy(s->pos, q, nv * 3 * sizeof(double));
    memset(s->chead, 0xff, nv * sizeof(uint32_t));
    memset(s->ccount, 0, nv * sizeof(uint32_t));
    memset(s->ehead, 0xff, nv * sizeof(uint32_t));
    memset(s->node, 0xff, nv * sizeof(uint32_t));
    memset(s->vpend, 0xff, nv * sizeof(uint32_t));
    memset(s->mark, 0xff, nv * sizeof(uint32_t));
    memset(s->vpart, 0, nv * sizeof(uint32_t));
    memset(s->elive, 0, ne * sizeof(uint32_t));
    memset(s->eatl, 0xff, ne * sizeof(uint32_t));
    memcpy(s->ev, m->edge_v, ne * 2 * sizeof(uint32_t));

    /* Triangles with a repeated vertex (only in uncleaned meshes) have no
     * area and no edge of their own to collapse onto: they stay out. */
    for (size_t t = nf; t-- > 0;) {
        const uint32_t *tv = m->tri + 3 * t;
        int valid = tv[0] != tv[1] && tv[1] != tv[2] && tv[0] != tv[2];
        s->tdead[t] = (uint8_t)!valid;
        for (int k = 2; k >= 0; --k) {
            size_t c = 3 * t + (size_t)k;
            s->ctv[c] = tv[k];
            s->cnext[c] = NONE;
            if (!valid) continue;
            s->cnext[c] = s->chead[tv[k]];
            s->chead[tv[k]] = (uint32_t)c;
            s->ccount[tv[k]]++;
            s->elive[m->face_edge[c]]++;
            s->vpart[tv[k]] = m->face_part[t];
        }
    }
    for (size_t e = ne; e-- > 0;) {
        if (s->elive[e] == 0) {
            s->estate[e] = EDGE_DEAD;
            s->enext[2 * e] = s->enext[2 * e + 1] = NONE;
            continue;
        }
        s->estate[e] = EDGE_LIVE;
        for (int j = 1; j >= 0; --j) {
            size_t x = 2 * e + (size_t)j;
            s->enext[x] = s->ehead[s->ev[x]];
            s->ehead[s->ev[x]] = (uint32_t)x;
        }
    }
    for (size_t e = 0; e < ne; ++e)
        if (s->estate[e] == EDGE_LIVE) mdc__heap_append(&s->heap, edge_key(s, (uint32_t)e));
    mdc__heap_build(&s->heap);
    return 1;
}

/* Contracts edge e0. Returns the number of triangles that died, or -1 when
 * memory ran out. */
static long contract_edge(cstate *s, uint32_t e0)
{
    uint32_t a = s->ev[2 * (size_t)e0], b = s->ev[2 * (size_t)e0 + 1], u, v;
    uint32_t first, last, prev, x, nx;
    uint32_t kept = 0;
    long died = 0;

    /* the slot whose corners we relabel is the one with fewer of them */
    if (s->ccount[a] < s->ccount[b] || (s->ccount[a] == s->ccount[b] && a > b)) {
        u = b;
        v = a;
    } else {
        u = a;
        v = b;
    }

    /* 1. virtual edges: a frozen endpoint stays, the mesh goes on with w */
    if (s->node[u] != NONE) {
        uint32_t n = s->node[u];
        s->node[u] = NONE;
        if (!add_pending(s, u, n)) return -1;
    }
    if (s->node[v] != NONE) {
        uint32_t n = s->node[v];
        s->node[v] = NONE;
        if (!add_pending(s, u, n)) return -1;
    }
    s->vpend[u] = ring_join(s->vnext, s->vpend[u], s->vpend[v]);
    s->vpend[v] = NONE;

    /* 2. mark u's live neighbours with the edge leading to them */
    prev = NONE;
    for (x = s->ehead[u]; x != NONE; x = nx) {
        nx = s->enext[x];
        if (s->estate[x >> 1] != EDGE_LIVE) {
            if (prev == NONE) s->ehead[u] = nx;
            else s->enext[prev] = nx;
            continue;
        }
        s->mark[s->ev[x ^ 1]] = x >> 1;
        prev = x;
    }

    /* 3. v's edges: merge (v,x) into an existing (u,x), else relabel */
    first = last = NONE;
    for (x = s->ehead[v]; x != NONE; x = nx) {
        uint32_t e = x >> 1, o, f;
        nx = s->enext[x];
        if (s->estate[e] != EDGE_LIVE || e == e0) continue;
        o = s->ev[x ^ 1];
        f = s->mark[o];
        if (f != NONE) {
            s->elive[f] += s->elive[e];
            s->eatl[f] = ring_join(s->anext, s->eatl[f], s->eatl[e]);
            s->eatl[e] = NONE;
            s->estate[e] = EDGE_DEAD;
            mdc__heap_remove(&s->heap, e);
            continue;
        }
        s->ev[x] = u;
        s->mark[o] = e;
        s->enext[x] = NONE;
        if (last == NONE) first = x;
        else s->enext[last] = x;
        last = x;
    }
    if (last != NONE) {
        s->enext[last] = s->ehead[u];
        s->ehead[u] = first;
    }
    s->ehead[v] = NONE;

    /* 4. v's corners: triangles holding u die onto the merged edge (u,x);
     * the rest are relabelled to u */
    s->ndying = 0;
    first = last = NONE;
    for (x = s->chead[v]; x != NONE; x = nx) {
        uint32_t t = x / 3, k = x % 3, y1, y2;
        nx = s->cnext[x];
        if (s->tdead[t]) continue;
        y1 = s->ctv[3 * t + (k + 1) % 3];
        y2 = s->ctv[3 * t + (k + 2) % 3];
        if (y1 == u || y2 == u) {
            uint32_t o = y1 == u ? y2 : y1, f = s->mark[o];
            s->tdead[t] = 1;
            s->elive[f] -= 2;
            s->elive[e0] -= 1;
            s->anext[t] = t;
            s->eatl[f] = ring_join(s->anext, s->eatl[f], t);
            s->ccount[u]--;
            s->ccount[o]--;
            if (!track_grow(s, (void **)&s->dying, &s->dcap, s->ndying + 1, sizeof(uint32_t)))
                return -1;
            s->dying[s->ndying++] = f;
            ++died;
            continue;
        }
        s->ctv[x] = u;
        s->cnext[x] = NONE;
        if (last == NONE) first = x;
        else s->cnext[last] = x;
        last = x;
        ++kept;
    }
    if (last != NONE) {
        s->cnext[last] = s->chead[u];
        s->chead[u] = first;
    }
    s->chead[v] = NONE;
    s->ccount[u] += kept;
    s->ccount[v] = 0;

    /* 5. move u to the midpoint; hand ATL(u,v), which collapsed onto the
     * point, to the dying triangles' edge that is now shortest */
    for (int k = 0; k < 3; ++k)
        s->pos[3 * (size_t)u + k] = 0.5 * (s->pos[3 * (size_t)u + k] + s->pos[3 * (size_t)v + k]);
    if (s->eatl[e0] != NONE && s->ndying > 0) {
        uint32_t best = s->dying[0];
        uint64_t bk = edge_key(s, best) >> 32;
        for (size_t i = 1; i < s->ndying; ++i) {
            uint32_t f = s->dying[i];
            uint64_t k = edge_key(s, f) >> 32;
            if (k < bk || (k == bk && f < best)) {
                best = f;
                bk = k;
            }
        }
        s->eatl[best] = ring_join(s->anext, s->eatl[best], s->eatl[e0]);
        s->eatl[e0] = NONE;
    }
    s->estate[e0] = EDGE_DEAD;
    mdc__heap_remove(&s->heap, e0);
    s->mark[v] = NONE;

    /* 6. u's edges: new lengths; those left without triangles are skeletal */
    prev = NONE;
    for (x = s->ehead[u]; x != NONE; x = nx) {
        uint32_t e = x >> 1, o;
        nx = s->enext[x];
        if (s->estate[e] != EDGE_LIVE) {
            if (prev == NONE) s->ehead[u] = nx;
            else s->enext[prev] = nx;
            continue;
        }
        o = s->ev[x ^ 1];
        s->mark[o] = NONE;
        if (s->elive[e] == 0) {
            s->estate[e] = EDGE_SKELETAL;
            mdc__heap_remove(&s->heap, e);
            if (!add_skeletal(s, e, u, o)) return -1;
            if (prev == NONE) s->ehead[u] = nx;
            else s->enext[prev] = nx;
            continue;
        }
        mdc__heap_update(&s->heap, edge_key(s, e));
        prev = x;
    }
    return died;
}

static void state_free(cstate *s)
{
    const mdc__alloc *al = s->al;
    void *arrays[] = {s->pos,  s->chead, s->ccount, s->ehead, s->node,   s->vpend, s->mark,
                      s->vpart, s->ctv,  s->cnext,  s->tdead, s->anext,  s->ev,    s->enext,
                      s->elive, s->eatl, s->estate, s->npos,  s->npart,  s->sk,    s->vv,
                      s->vnext, s->dying};
    for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; ++i) mdc__free(al, arrays[i]);
    mdc__heap_free(al, &s->heap);
}

void mdc__skel_free(const mdc__alloc *al, mdc__skel *s)
{
    mdc__free(al, s->npos);
    mdc__free(al, s->npart);
    mdc__free(al, s->ev);
    mdc__free(al, s->atl_off);
    mdc__free(al, s->atl);
    mdc__free(al, s->tri_edge);
    mdc__free(al, s->atl_area);
    memset(s, 0, sizeof *s);
}

static double tri_area(const double *q, const uint32_t *t)
{
    const double *a = q + 3 * (size_t)t[0], *b = q + 3 * (size_t)t[1], *c = q + 3 * (size_t)t[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2], z = u[0] * w[1] - u[1] * w[0];
    return 0.5 * sqrt(x * x + y * y + z * z);
}

mdc_status mdc__contract(const mdc__alloc *al, const mdc_mesh *m, const double *q,
                         const mdc__progress *progress, mdc__skel *out, mdc_diag *diag)
{
    cstate s;
    mdc__skel r;
    size_t alive = 0, done = 0, next_report;
    const size_t report_every = 1u << 15;
    uint64_t contractions = 0;
    mdc_status st = MDC_ERROR_OUT_OF_MEMORY;

    memset(&s, 0, sizeof s);
    memset(&r, 0, sizeof r);
    s.al = al;
    if (!setup(&s, m, q)) goto fail;
    for (size_t t = 0; t < m->nf; ++t) alive += !s.tdead[t];
    next_report = report_every;
    if (mdc__report(progress, MDC_STAGE_CONTRACT, 0.0)) {
        st = MDC_ERROR_CANCELLED;
        goto fail;
    }

    while (s.heap.size > 0) {
        uint32_t e0 = mdc__heap_pop(&s.heap, NULL);
        long died = contract_edge(&s, e0);
        if (died < 0) goto fail;
        done += (size_t)died;
        ++contractions;
        if (contractions >= next_report) {
            next_report += report_every;
            if (mdc__report(progress, MDC_STAGE_CONTRACT, alive ? (double)done / (double)alive : 1.0)) {
                st = MDC_ERROR_CANCELLED;
                goto fail;
            }
        }
    }
    /* Slots still waiting for a node would leave virtual edges dangling;
     * contraction always freezes them through their last skeletal edge, so
     * this only guards the invariant. */
    for (size_t v = 0; v < s.nv; ++v)
        if (s.vpend[v] != NONE && !freeze(&s, (uint32_t)v)) goto fail;

    /* gather: nodes, skeletal then virtual edges, ATLs in triangle order */
    r.nn = s.nn;
    r.nskel = s.nsk;
    r.ne = s.nsk + s.nvv;
    r.contractions = contractions;
    r.npos = (double *)mdc__malloc_array(al, r.nn ? r.nn : 1, 3 * sizeof(double));
    r.npart = (uint32_t *)mdc__malloc_array(al, r.nn ? r.nn : 1, sizeof(uint32_t));
    r.ev = (uint32_t *)mdc__malloc_array(al, r.ne ? r.ne : 1, 2 * sizeof(uint32_t));
    r.atl_off = (uint32_t *)mdc__calloc_array(al, r.ne + 1, sizeof(uint32_t));
    r.tri_edge = (uint32_t *)mdc__malloc_array(al, m->nf ? m->nf : 1, sizeof(uint32_t));
    r.atl = (uint32_t *)mdc__malloc_array(al, m->nf ? m->nf : 1, sizeof(uint32_t));
    r.atl_area = (double *)mdc__calloc_array(al, r.ne ? r.ne : 1, sizeof(double));
    if (!r.npos || !r.npart || !r.ev || !r.atl_off || !r.tri_edge || !r.atl || !r.atl_area) goto fail;
    s.bytes += r.nn * 28 + r.ne * 20 + m->nf * 8;
    if (s.bytes > s.peak) s.peak = s.bytes;
    if (r.nn) {
        memcpy(r.npos, s.npos, r.nn * 3 * sizeof(double));
        memcpy(r.npart, s.npart, r.nn * sizeof(uint32_t));
    }
    memset(r.tri_edge, 0xff, m->nf * sizeof(uint32_t));
    for (size_t i = 0; i < s.nsk; ++i) {
        uint32_t tail = s.eatl[s.sk[3 * i + 2]], x = tail;
        r.ev[2 * i] = s.sk[3 * i];
        r.ev[2 * i + 1] = s.sk[3 * i + 1];
        if (tail == NONE) continue;
        do {
            x = s.anext[x];
            r.tri_edge[x] = (uint32_t)i;
        } while (x != tail);
    }
    for (size_t i = 0; i < s.nvv; ++i) {
        r.ev[2 * (s.nsk + i)] = s.vv[2 * i];
        r.ev[2 * (s.nsk + i) + 1] = s.vv[2 * i + 1];
    }
    r.peak_bytes = s.peak;
    state_free(&s);
    memset(&s, 0, sizeof s);
    s.al = al;
    for (size_t t = 0; t < m->nf; ++t)
        if (r.tri_edge[t] != NONE) {
            r.atl_off[r.tri_edge[t] + 1]++;
            r.atl_area[r.tri_edge[t]] += tri_area(q, m->tri + 3 * t);
        }
    for (size_t e = 0; e < r.ne; ++e) r.atl_off[e + 1] += r.atl_off[e];
    {
        /* fill in triangle order: each list comes out sorted */
        uint32_t *fill = (uint32_t *)mdc__malloc_array(al, r.ne ? r.ne : 1, sizeof(uint32_t));
        if (!fill) goto fail;
        memcpy(fill, r.atl_off, r.ne * sizeof(uint32_t));
        for (size_t t = 0; t < m->nf; ++t)
            if (r.tri_edge[t] != NONE) r.atl[fill[r.tri_edge[t]]++] = (uint32_t)t;
        mdc__free(al, fill);
    }
    *out = r;
    (void)mdc__report(progress, MDC_STAGE_CONTRACT, 1.0);
    return MDC_OK;

fail:
    state_free(&s);
    mdc__skel_free(al, &r);
    if (st == MDC_ERROR_CANCELLED)
        return mdc__fail_simple(diag, st, "cancelled during contraction");
    return mdc__fail_simple(diag, st, "out of memory during contraction");
}
