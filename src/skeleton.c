/* The skeletal tree: skeletal plus virtual edges, with cycles removed by a
 * minimum spanning forest of cost 1/|ATL(u,v)|.
 *
 * Based on: Li et al., I3D 2001, sec. 5 ("Virtual Edge and Skeletal Tree");
 * J. B. Kruskal, "On the shortest spanning subtree of a graph", Proc. AMS
 * 1956; ../shared/paper/READING.md sec. 2 (virtual edges cost more than any
 * skeletal edge, so they only join what skeletal edges do not). */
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

static uint32_t find(uint32_t *p, uint32_t x)
{
    uint32_t r = x;
    while (p[r] != r) r = p[r];
    while (p[x] != r) {
        uint32_t n = p[x];
        p[x] = r;
        x = n;
    }
    return r;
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
        uint32_t ra = find(parent, s->ev[2 * (size_t)e]), rb = find(parent, s->ev[2 * (size_t)e + 1]);
        if (ra == rb) continue;
        parent[ra > rb ? ra : rb] = ra < rb ? ra : rb;
        in_tree[e] = 1;
    }
    mdc__free(al, items);
    mdc__free(al, parent);
    return MDC_OK;
}
