/* Branches of the skeletal tree and their sweep order: repeatedly take the
 * lightest leaf branch (a leaf-to-junction chain weighted by the surface
 * area of its ATLs), remove it, and let the chains it leaves re-form.
 *
 * Based on: Li et al., I3D 2001, sec. 5 ("Branch", "Ordering of Branch");
 * docs/algorithm.md sec. 3 (exact ATL areas instead of length x
 * mean perimeter; peeling).
 *
 * The forest is kept as chains: maximal paths whose inner vertices have
 * degree 2. Removing a leaf chain lowers the degree of its junction; when
 * that degree reaches 2 the two chains there join into one (a union-find
 * over chain ids, so no chain is walked more than when it is finally
 * peeled). Vertex adjacency is a doubly linked list of edge ends, so even
 * a junction of 100k chains loses each one in O(1). The lightest leaf chain
 * comes from an indexed heap. Total: O(E log E). */
#include "skeleton.h"

#include "heap.h"

#include <math.h>
#include <string.h>

#define NONE UINT32_MAX

typedef struct chain {
    uint32_t end[2];     /* end vertices */
    double endw[2];      /* weight of the original chain at each end */
    double w;            /* ATL area */
    uint32_t round;
} chain;

typedef struct bstate {
    const mdc__alloc *al;
    const mdc__skel *s;
    size_t nn, ne;
    uint32_t *head;      /* nn: first remaining tree-edge end at the vertex */
    uint32_t *next, *prev; /* 2 ne: doubly linked ends; end x is edge x/2 */
    uint32_t *deg;       /* nn */
    uint32_t *echain;    /* ne: chain an edge was first put in */
    chain *ch;
    uint32_t *cparent;
    size_t nch, chcap;
    mdc__heap heap;
} bstate;

static uint32_t end_vertex(const bstate *b, uint32_t x) { return b->s->ev[x]; }

static void unlink_end(bstate *b, uint32_t x)
{
    uint32_t v = end_vertex(b, x);
    if (b->prev[x] != NONE) b->next[b->prev[x]] = b->next[x];
    else b->head[v] = b->next[x];
    if (b->next[x] != NONE) b->prev[b->next[x]] = b->prev[x];
    b->deg[v]--;
}

static uint64_t chain_key(const bstate *b, uint32_t c)
{
    float w = (float)b->ch[c].w;
    uint32_t bits;
    if (!(w >= 0.0f)) w = 0.0f;
    memcpy(&bits, &w, sizeof bits);
    return mdc__heap_key(bits, c);
}

static int is_leaf_chain(const bstate *b, uint32_t c)
{
    return b->deg[b->ch[c].end[0]] == 1 || b->deg[b->ch[c].end[1]] == 1;
}

void mdc__branches_free(const mdc__alloc *al, mdc__branches *br)
{
    mdc__free(al, br->leaf);
    mdc__free(al, br->end);
    mdc__free(al, br->part);
    mdc__free(al, br->round);
    mdc__free(al, br->twin);
    mdc__free(al, br->weight);
    mdc__free(al, br->length);
    mdc__free(al, br->edge_off);
    mdc__free(al, br->edges);
    mdc__free(al, br->vert_off);
    mdc__free(al, br->verts);
    memset(br, 0, sizeof *br);
}

static double edge_len(const mdc__skel *s, uint32_t e)
{
    const double *a = s->npos + 3 * (size_t)s->ev[2 * (size_t)e], *c = s->npos + 3 * (size_t)s->ev[2 * (size_t)e + 1];
    double dx = a[0] - c[0], dy = a[1] - c[1], dz = a[2] - c[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

mdc_status mdc__branches_build(const mdc__alloc *al, const mdc__skel *s, const uint8_t *in_tree,
                               mdc__branches *out, mdc_diag *diag)
{
    bstate b;
    mdc__branches r;
    size_t ntree = 0, nb = 0, ne_out = 0;
    uint8_t *seen = NULL;
    mdc_status st = MDC_ERROR_OUT_OF_MEMORY;

    memset(&b, 0, sizeof b);
    memset(&r, 0, sizeof r);
    b.al = al;
    b.s = s;
    b.nn = s->nn;
    b.ne = s->ne;
    for (size_t e = 0; e < s->ne; ++e) ntree += in_tree[e] != 0;

    b.head = (uint32_t *)mdc__malloc_array(al, b.nn ? b.nn : 1, sizeof(uint32_t));
    b.deg = (uint32_t *)mdc__calloc_array(al, b.nn ? b.nn : 1, sizeof(uint32_t));
    b.next = (uint32_t *)mdc__malloc_array(al, b.ne ? b.ne : 1, 2 * sizeof(uint32_t));
    b.prev = (uint32_t *)mdc__malloc_array(al, b.ne ? b.ne : 1, 2 * sizeof(uint32_t));
    b.echain = (uint32_t *)mdc__malloc_array(al, b.ne ? b.ne : 1, sizeof(uint32_t));
    seen = (uint8_t *)mdc__calloc_array(al, b.ne ? b.ne : 1, 1);
    /* every merge retires two chains and makes one: at most 2 * ntree ids */
    b.chcap = 2 * ntree + 1;
    b.ch = (chain *)mdc__malloc_array(al, b.chcap, sizeof(chain));
    b.cparent = (uint32_t *)mdc__malloc_array(al, b.chcap, sizeof(uint32_t));
    r.leaf = (uint32_t *)mdc__malloc_array(al, 2 * ntree + 1, sizeof(uint32_t));
    r.end = (uint32_t *)mdc__malloc_array(al, 2 * ntree + 1, sizeof(uint32_t));
    r.part = (uint32_t *)mdc__malloc_array(al, 2 * ntree + 1, sizeof(uint32_t));
    /* a leaf-to-leaf chain is listed twice (once per leaf), so there are
     * at most one branch per edge plus one per tree */
    r.round = (uint32_t *)mdc__malloc_array(al, 2 * ntree + 1, sizeof(uint32_t));
    r.twin = (uint32_t *)mdc__malloc_array(al, 2 * ntree + 1, sizeof(uint32_t));
    r.weight = (double *)mdc__malloc_array(al, 2 * ntree + 1, sizeof(double));
    r.length = (double *)mdc__malloc_array(al, 2 * ntree + 1, sizeof(double));
    r.edge_off = (uint32_t *)mdc__malloc_array(al, 2 * ntree + 2, sizeof(uint32_t));
    r.edges = (uint32_t *)mdc__malloc_array(al, 2 * ntree + 1, sizeof(uint32_t));
    r.vert_off = (uint32_t *)mdc__malloc_array(al, 2 * ntree + 2, sizeof(uint32_t));
    r.verts = (uint32_t *)mdc__malloc_array(al, 4 * ntree + 1, sizeof(uint32_t));
    if (!b.head || !b.deg || !b.next || !b.prev || !b.echain || !seen || !b.ch || !b.cparent ||
        !r.leaf || !r.end || !r.part || !r.round || !r.twin || !r.weight || !r.length || !r.edge_off ||
        !r.edges || !r.vert_off || !r.verts)
        goto done;
    if (!mdc__heap_init(al, &b.heap, b.chcap)) goto done;
    memset(b.head, 0xff, (b.nn ? b.nn : 1) * sizeof(uint32_t));
    for (size_t e = s->ne; e-- > 0;) {
        b.echain[e] = NONE;
        for (int j = 0; j < 2; ++j) {
            uint32_t x = (uint32_t)(2 * e + (size_t)j), v;
            b.next[x] = b.prev[x] = NONE;
            if (!in_tree[e]) continue;
            v = s->ev[x];
            b.next[x] = b.head[v];
            if (b.head[v] != NONE) b.prev[b.head[v]] = x;
            b.head[v] = x;
            b.deg[v]++;
        }
    }

    /* initial chains, from every vertex of degree other than 2 */
    for (size_t v0 = 0; v0 < b.nn; ++v0) {
        if (b.deg[v0] == 2 || b.deg[v0] == 0) continue;
        for (uint32_t x0 = b.head[v0]; x0 != NONE; x0 = b.next[x0]) {
            uint32_t x = x0, v, c;
            double w = 0.0;
            if (seen[x0 >> 1]) continue;
            c = (uint32_t)b.nch++;
            for (;;) {
                uint32_t e = x >> 1;
                seen[e] = 1;
                b.echain[e] = c;
                w += s->atl_area[e];
                v = end_vertex(&b, x ^ 1);
                if (b.deg[v] != 2) break;
                /* continue through v along its other edge */
                x = b.head[v] == (x ^ 1) ? b.next[b.head[v]] : b.head[v];
            }
            b.ch[c].end[0] = (uint32_t)v0;
            b.ch[c].end[1] = v;
            b.ch[c].w = w;
            b.ch[c].endw[0] = b.ch[c].endw[1] = w;
            b.ch[c].round = 0;
            b.cparent[c] = c;
        }
    }
    for (size_t c = 0; c < b.nch; ++c)
        if (is_leaf_chain(&b, (uint32_t)c)) mdc__heap_push(&b.heap, chain_key(&b, (uint32_t)c));

    r.edge_off[0] = r.vert_off[0] = 0;
    while (b.heap.size > 0) {
        uint32_t c = mdc__heap_pop(&b.heap, NULL);
        chain *cc = &b.ch[c];
        uint32_t start, cur, j;
        double len = 0.0;
        if (!is_leaf_chain(&b, c)) continue; /* cannot happen; keeps the loop safe */
        /* start at a leaf end; on a leaf-to-leaf path, at the end whose own
         * original chain is lighter (the smaller part goes first) */
        if (b.deg[cc->end[0]] == 1 && b.deg[cc->end[1]] == 1)
            j = cc->endw[1] < cc->endw[0] ? 1 : 0;
        else
            j = b.deg[cc->end[0]] == 1 ? 0 : 1;
        start = cc->end[j];
        cur = start;
        r.leaf[nb] = start;
        r.part[nb] = s->npart[start];
        r.round[nb] = cc->round;
        r.weight[nb] = cc->w;
        r.verts[r.vert_off[nb]] = start;
        r.twin[nb] = NONE;
        {
            size_t nvtx = r.vert_off[nb] + 1;
            for (;;) {
                /* the edge we came by is unlinked: cur's remaining edge
                 * is the way on */
                uint32_t x = b.head[cur], o;
                if (x == NONE) break;
                o = end_vertex(&b, x ^ 1);
                r.edges[ne_out++] = x >> 1;
                len += edge_len(s, x >> 1);
                r.verts[nvtx++] = o;
                unlink_end(&b, x);
                unlink_end(&b, x ^ 1);
                cur = o;
                if (b.deg[cur] != 1) break; /* junction (now one lower) or leaf (now 0) */
            }
            r.vert_off[nb + 1] = (uint32_t)nvtx;
        }
        r.end[nb] = cur;
        r.length[nb] = len;
        r.twin[nb] = NONE;
        r.edge_off[nb + 1] = (uint32_t)ne_out;
        ++nb;
        if (b.deg[cur] == 0) {
            /* The last chain of its tree ran from leaf to leaf. A sweep
             * from one leaf stops where it enters a larger part, so the
             * chain is also swept from its other leaf: every leaf starts
             * one sweep, as the paper's "as many branches as leaves". */
            uint32_t k = (uint32_t)(nb - 1), eb = r.edge_off[k], ee = r.edge_off[k + 1];
            uint32_t vb = r.vert_off[k], vend = r.vert_off[k + 1], nvtx = vend;
            r.leaf[nb] = cur;
            r.end[nb] = start;
            r.part[nb] = r.part[k];
            r.round[nb] = r.round[k];
            r.weight[nb] = r.weight[k];
            r.length[nb] = r.length[k];
            r.twin[nb] = k;
            for (uint32_t i = ee; i-- > eb;) r.edges[ne_out++] = r.edges[i];
            for (uint32_t i = vend; i-- > vb;) r.verts[nvtx++] = r.verts[i];
            r.edge_off[nb + 1] = (uint32_t)ne_out;
            r.vert_off[nb + 1] = nvtx;
            ++nb;
        }

        /* the junction lost a chain: join the two left, or make a leaf */
        if (b.deg[cur] == 2) {
            uint32_t x1 = b.head[cur], x2 = b.next[x1];
            uint32_t c1 = mdc__uf_find(b.cparent, b.echain[x1 >> 1]), c2 = mdc__uf_find(b.cparent, b.echain[x2 >> 1]);
            uint32_t n = (uint32_t)b.nch++;
            chain *a1 = &b.ch[c1], *a2 = &b.ch[c2], *nc = &b.ch[n];
            int k1 = a1->end[0] == cur ? 1 : 0, k2 = a2->end[0] == cur ? 1 : 0;
            nc->end[0] = a1->end[k1];
            nc->endw[0] = a1->endw[k1];
            nc->end[1] = a2->end[k2];
            nc->endw[1] = a2->endw[k2];
            nc->w = a1->w + a2->w;
            nc->round = (a1->round > a2->round ? a1->round : a2->round) + 1;
            b.cparent[n] = n;
            b.cparent[c1] = n;
            b.cparent[c2] = n;
            mdc__heap_remove(&b.heap, c1);
            mdc__heap_remove(&b.heap, c2);
            if (is_leaf_chain(&b, n)) mdc__heap_push(&b.heap, chain_key(&b, n));
        } else if (b.deg[cur] == 1) {
            uint32_t c1 = mdc__uf_find(b.cparent, b.echain[b.head[cur] >> 1]);
            if (!mdc__heap_contains(&b.heap, c1)) mdc__heap_push(&b.heap, chain_key(&b, c1));
        }
    }
    r.nb = nb;
    *out = r;
    memset(&r, 0, sizeof r);
    st = MDC_OK;
done:
    mdc__free(al, b.head);
    mdc__free(al, b.deg);
    mdc__free(al, b.next);
    mdc__free(al, b.prev);
    mdc__free(al, b.echain);
    mdc__free(al, b.ch);
    mdc__free(al, b.cparent);
    mdc__free(al, seen);
    mdc__heap_free(al, &b.heap);
    mdc__branches_free(al, &r);
    if (st != MDC_OK) return mdc__fail_simple(diag, st, "out of memory ordering branches");
    return st;
}
