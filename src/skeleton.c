/* The skeletal tree: skeletal plus virtual edges, with cycles removed by a
 * minimum spanning forest of cost 1/|ATL(u,v)|.
 *
 * Based on: Li et al., I3D 2001, sec. 5 ("Virtual Edge and Skeletal Tree");
 * J. B. Kruskal, "On the shortest spanning subtree of a graph", Proc. AMS
 * 1956; docs/algorithm.md sec. 2 (virtual edges cost more than any
 * skeletal edge, so they only join what skeletal edges do not).
 *
 * One refinement: the minimum spanning tree decides which edge of each
 * cycle goes (a handle of the mesh leaves a cycle), but not where on the
 * cycle that edge lies. When it lies next to a junction, the junction
 * becomes an ordinary vertex of a path and the limb that leaves the cycle
 * there gets no branch of its own. So each cycle is opened instead at the
 * edge farthest (in edges along the cycle) from the junctions on it; the
 * cost decides among equally far edges. */
#include "skeleton.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NONE UINT32_MAX

typedef struct order_item {
    uint32_t rank;  /* 0 skeletal, 1 virtual */
    uint32_t atl;   /* ATL size (skeletal) */
    double len;     /* length (virtual) */
    uint32_t id;
} order_item;

/* Kruskal order: skeletal edges by decreasing ATL size (increasing cost),
 * then virtual edges by increasing length; ties by edge id, so the forest
 * is the same on every run. */
static int order_cmp(const void *pa, const void *pb)
{
    const order_item *a = (const order_item *)pa, *b = (const order_item *)pb;
    if (a->rank != b->rank) return a->rank < b->rank ? -1 : 1;
    if (a->rank == 0 && a->atl != b->atl) return a->atl > b->atl ? -1 : 1;
    if (a->rank == 1 && a->len != b->len) return a->len < b->len ? -1 : 1;
    return a->id < b->id ? -1 : (a->id > b->id ? 1 : 0);
}


/* Tree structure for the cycle re-opening: each node's parent, the edge to
 * it and the depth, per tree rooted at its lowest node. Iterative BFS. */
static int tree_bfs(const mdc__skel *s, const uint8_t *in_tree, const uint32_t *adj_off,
                    const uint32_t *adj, uint32_t *par, uint32_t *pedge, uint32_t *depth,
                    uint32_t *queue)
{
    for (size_t v = 0; v < s->nn; ++v) par[v] = NONE;
    for (size_t r = 0; r < s->nn; ++r) {
        size_t qh = 0, qt = 0;
        if (par[r] != NONE) continue;
        par[r] = (uint32_t)r;
        pedge[r] = NONE;
        depth[r] = 0;
        queue[qt++] = (uint32_t)r;
        while (qh < qt) {
            uint32_t v = queue[qh++];
            for (uint32_t i = adj_off[v]; i < adj_off[v + 1]; ++i) {
                uint32_t e = adj[i], o;
                if (!in_tree[e]) continue;
                o = s->ev[2 * (size_t)e] == v ? s->ev[2 * (size_t)e + 1] : s->ev[2 * (size_t)e];
                if (par[o] != NONE) continue;
                par[o] = v;
                pedge[o] = e;
                depth[o] = depth[v] + 1;
                queue[qt++] = o;
            }
        }
    }
    return 1;
}

static mdc_status open_cycles_away_from_junctions(const mdc__alloc *al, const mdc__skel *s,
                                                  uint8_t *in_tree, mdc_diag *diag)
{
    const size_t nn = s->nn, ne = s->ne;
    const size_t max_cycles = 256; /* handles beyond this keep the MST's choice */
    uint32_t *gdeg, *adj_off, *adj, *par, *pedge, *depth, *queue, *cyc, *cnode, *dist;
    size_t ncyc = 0;
    mdc_status st = MDC_OK;
    if (nn == 0 || ne == 0) return MDC_OK;
    gdeg = (uint32_t *)mdc__calloc_array(al, nn + 1, sizeof(uint32_t));
    adj_off = (uint32_t *)mdc__calloc_array(al, nn + 1, sizeof(uint32_t));
    adj = (uint32_t *)mdc__malloc_array(al, 2 * ne, sizeof(uint32_t));
    par = (uint32_t *)mdc__malloc_array(al, nn, sizeof(uint32_t));
    pedge = (uint32_t *)mdc__malloc_array(al, nn, sizeof(uint32_t));
    depth = (uint32_t *)mdc__malloc_array(al, nn, sizeof(uint32_t));
    queue = (uint32_t *)mdc__malloc_array(al, nn, sizeof(uint32_t));
    cyc = (uint32_t *)mdc__malloc_array(al, nn + 1, sizeof(uint32_t));
    cnode = (uint32_t *)mdc__malloc_array(al, nn + 2, sizeof(uint32_t));
    dist = (uint32_t *)mdc__malloc_array(al, nn + 1, sizeof(uint32_t));
    if (!gdeg || !adj_off || !adj || !par || !pedge || !depth || !queue || !cyc || !cnode || !dist) {
        st = mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory building the skeletal tree");
        goto done;
    }
    for (size_t e = 0; e < ne; ++e) {
        uint32_t a = s->ev[2 * e], b = s->ev[2 * e + 1];
        if (a == b) continue;
        gdeg[a]++;
        gdeg[b]++;
    }
    for (size_t v = 0; v < nn; ++v) adj_off[v + 1] = adj_off[v] + gdeg[v];
    {
        uint32_t *fill = queue; /* reused as a cursor array */
        for (size_t v = 0; v < nn; ++v) fill[v] = adj_off[v];
        for (size_t e = 0; e < ne; ++e) {
            uint32_t a = s->ev[2 * e], b = s->ev[2 * e + 1];
            if (a == b) continue;
            adj[fill[a]++] = (uint32_t)e;
            adj[fill[b]++] = (uint32_t)e;
        }
    }
    for (size_t e = 0; e < ne && ncyc < max_cycles; ++e) {
        uint32_t a = s->ev[2 * e], b = s->ev[2 * e + 1], x, y, best, bestd;
        size_t na = 0, nb2 = 0, len, k;
        if (in_tree[e] || a == b) continue;
        tree_bfs(s, in_tree, adj_off, adj, par, pedge, depth, queue);
        /* the cycle: tree path a .. lca .. b, then e back to a; cyc[] holds
         * its edges in order, cnode[i] the node before edge i */
        x = a;
        y = b;
        while (depth[x] > depth[y]) {
            cnode[na] = x;
            cyc[na++] = pedge[x];
            x = par[x];
        }
        /* the part from b is collected into the tail, reversed later */
        while (depth[y] > depth[x]) {
            dist[nb2++] = pedge[y];
            y = par[y];
        }
        while (x != y) {
            cnode[na] = x;
            cyc[na++] = pedge[x];
            x = par[x];
            dist[nb2++] = pedge[y];
            y = par[y];
        }
        if (par[x] == NONE) continue;
        /* append b's side in order from the lca down to b */
        {
            uint32_t node = x;
            for (size_t i = nb2; i-- > 0;) {
                uint32_t ed = dist[i];
                cnode[na] = node;
                cyc[na++] = ed;
                node = s->ev[2 * (size_t)ed] == node ? s->ev[2 * (size_t)ed + 1] : s->ev[2 * (size_t)ed];
            }
            cnode[na] = node; /* = b */
            cyc[na++] = (uint32_t)e;
        }
        len = na;
        ++ncyc;
        /* distance of each edge to the nearest junction on the cycle: an
         * edge between nodes i and i+1 is min over junctions of the steps */
        {
            int any = 0;
            for (k = 0; k < len; ++k) dist[k] = UINT32_MAX;
            for (k = 0; k < len; ++k)
                if (gdeg[cnode[k]] >= 3) {
                    any = 1;
                    break;
                }
            if (!any) continue;
            /* two passes around the cycle give the cyclic distance */
            {
                uint32_t dcur = UINT32_MAX;
                for (size_t pass = 0; pass < 2; ++pass)
                    for (k = 0; k < len; ++k) {
                        if (gdeg[cnode[k]] >= 3) dcur = 0;
                        else if (dcur != UINT32_MAX) dcur++;
                        if (dcur < dist[k]) dist[k] = dcur;
                    }
                dcur = UINT32_MAX;
                for (size_t pass = 0; pass < 2; ++pass)
                    for (k = len; k-- > 0;) {
                        uint32_t nxt = cnode[(k + 1) % len];
                        if (gdeg[nxt] >= 3) dcur = 0;
                        else if (dcur != UINT32_MAX) dcur++;
                        if (dcur < dist[k]) dist[k] = dcur;
                    }
            }
        }
        best = (uint32_t)e;
        bestd = dist[len - 1];
        for (k = 0; k < len; ++k)
            if (dist[k] > bestd) {
                bestd = dist[k];
                best = cyc[k];
            }
        if (best != e) {
            in_tree[e] = 1;
            in_tree[best] = 0;
        }
    }
done:
    mdc__free(al, gdeg);
    mdc__free(al, adj_off);
    mdc__free(al, adj);
    mdc__free(al, par);
    mdc__free(al, pedge);
    mdc__free(al, depth);
    mdc__free(al, queue);
    mdc__free(al, cyc);
    mdc__free(al, cnode);
    mdc__free(al, dist);
    return st;
}

mdc_status mdc__skeletal_tree(const mdc__alloc *al, const mdc__skel *s, uint8_t *in_tree,
                              mdc_diag *diag)
{
    order_item *items = (order_item *)mdc__malloc_array(al, s->ne ? s->ne : 1, sizeof *items);
    uint32_t *parent = (uint32_t *)mdc__malloc_array(al, s->nn ? s->nn : 1, sizeof(uint32_t));
    if (!items || !parent) {
        mdc__free(al, items);
        mdc__free(al, parent);
        return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory building the skeletal tree");
    }
    for (size_t e = 0; e < s->ne; ++e) {
        const double *a = s->npos + 3 * (size_t)s->ev[2 * e], *b = s->npos + 3 * (size_t)s->ev[2 * e + 1];
        items[e].rank = e < s->nskel ? 0 : 1;
        items[e].atl = s->atl_off[e + 1] - s->atl_off[e];
        items[e].len = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                            (a[2] - b[2]) * (a[2] - b[2]));
        items[e].id = (uint32_t)e;
        in_tree[e] = 0;
    }
    qsort(items, s->ne, sizeof *items, order_cmp);
    for (size_t v = 0; v < s->nn; ++v) parent[v] = (uint32_t)v;
    for (size_t i = 0; i < s->ne; ++i) {
        uint32_t e = items[i].id;
        uint32_t ra = mdc__uf_find(parent, s->ev[2 * (size_t)e]), rb = mdc__uf_find(parent, s->ev[2 * (size_t)e + 1]);
        if (ra == rb) continue;
        parent[ra > rb ? ra : rb] = ra < rb ? ra : rb;
        in_tree[e] = 1;
    }
    mdc__free(al, items);
    mdc__free(al, parent);
    return open_cycles_away_from_junctions(al, s, in_tree, diag);
}
