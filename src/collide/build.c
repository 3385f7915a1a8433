/* Building the collision hierarchies: top-down as RAPID (OBB) and QuickCD
 * (18-DOP, and the AABB baseline the same way), or with top levels from a
 * decomposition's components, joined pairwise by smallest joint volume
 * (paper sec. 7); then laid out in preorder with parent-relative boxes.
 *
 * Based on: Li et al., I3D 2001, sec. 7 ("Hierarchy Building");
 * Gottschalk, Lin, Manocha, SIGGRAPH 1996; Klosowski et al., IEEE TVCG
 * 1998. docs/collision.md lists the rules and where we chose. */
#include "bvh.h"

#include "../decomp.h"
#include "../mesh.h"

#include <math.h>
#include <string.h>

#define NONE UINT32_MAX
#define MAX_LEAF_SIZE 64

void mdc_bvh_params_init(mdc_bvh_params *p, size_t struct_size)
{
    mdc_bvh_params d;
    if (!p) return;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.allocator = NULL;
    d.kind = MDC_BV_OBB;
    d.top = MDC_BVH_TOP_DOWN;
    d.leaf_size = 1;
    if (struct_size > sizeof d) struct_size = sizeof d;
    if (struct_size < sizeof(size_t)) return;
    memcpy(p, &d, struct_size);
    p->struct_size = struct_size;
}

/* A node of the tree under construction, volumes in the mesh frame. */
typedef struct tnode {
    double v[18]; /* OBB: R[9], c[3], d[3]; k-DOP: lo[9], hi[9]; AABB: lo[3], hi[3] */
    uint32_t left, right; /* NONE for a leaf */
    uint32_t first, count;
} tnode;

typedef struct builder {
    const mdc__alloc *al;
    mdc_bv_kind kind;
    int naxes;         /* 3 or 9 for the k-DOP kinds */
    uint32_t leaf_size;
    size_t nf;
    const double *tri; /* 9 per mesh triangle */
    double *cen;       /* 3 per mesh triangle */
    mdc__moment *mom;  /* per mesh triangle, OBB only */
    uint32_t *order;   /* the triangles; each node owns a range */
    tnode *nodes;
    size_t nnodes, cap;
    double margin;
} builder;

static uint32_t new_node(builder *b)
{
    tnode *n = &b->nodes[b->nnodes];
    memset(n, 0, sizeof *n);
    n->left = n->right = NONE;
    return (uint32_t)b->nnodes++;
}

static double node_volume(const builder *b, const tnode *n)
{
    if (b->kind == MDC_BV_OBB) return 8.0 * n->v[12] * n->v[13] * n->v[14];
    if (b->kind == MDC_BV_AABB) return mdc__kdop_volume(n->v, n->v + 3, 3);
    return mdc__kdop_volume(n->v, n->v + 9, 9);
}

/* ---- fitting --------------------------------------------------------------- */

/* Box with axes R around the triangles of `ids`, possibly two lists. */
static void obb_extents_ids(const builder *b, const double R[9], const uint32_t *ids, size_t n,
                            double *c, double *d, double lo[3], double hi[3], int init)
{
    if (init)
        for (int i = 0; i < 3; ++i) lo[i] = INFINITY, hi[i] = -INFINITY;
    for (size_t k = 0; k < n; ++k) {
        const double *t = b->tri + 9 * (size_t)ids[k];
        for (int v = 0; v < 3; ++v) {
            const double *p = t + 3 * v;
            for (int i = 0; i < 3; ++i) {
                double s = R[i] * p[0] + R[3 + i] * p[1] + R[6 + i] * p[2];
                if (s < lo[i]) lo[i] = s;
                if (s > hi[i]) hi[i] = s;
            }
        }
    }
    if (c) {
        double mid[3];
        for (int i = 0; i < 3; ++i) {
            mid[i] = 0.5 * (lo[i] + hi[i]);
            d[i] = 0.5 * (hi[i] - lo[i]) + b->margin;
        }
        for (int r = 0; r < 3; ++r)
            c[r] = R[3 * r] * mid[0] + R[3 * r + 1] * mid[1] + R[3 * r + 2] * mid[2];
    }
}

static void kdop_bounds_ids(const builder *b, const uint32_t *ids, size_t n, double *lo, double *hi)
{
    int na = b->naxes;
    for (int i = 0; i < na; ++i) lo[i] = INFINITY, hi[i] = -INFINITY;
    for (size_t k = 0; k < n; ++k) {
        const double *t = b->tri + 9 * (size_t)ids[k];
        for (int v = 0; v < 3; ++v) {
            const double *p = t + 3 * v;
            for (int i = 0; i < na; ++i) {
                const double *ax = mdc__kdop_axis[i];
                double s = ax[0] * p[0] + ax[1] * p[1] + ax[2] * p[2];
                if (s < lo[i]) lo[i] = s;
                if (s > hi[i]) hi[i] = s;
            }
        }
    }
    /* widened so that no rounding of the queries' re-bounding drops a
     * contact: the diagonal axes have length sqrt(2) */
    for (int i = 0; i < na; ++i) {
        lo[i] -= 2.0 * b->margin;
        hi[i] += 2.0 * b->margin;
    }
}

/* Fits node n to its range; for the OBB also returns the range's moments. */
static void fit_node(builder *b, tnode *n, mdc__moment *sum)
{
    const uint32_t *ids = b->order + n->first;
    if (b->kind == MDC_BV_OBB) {
        double lo[3], hi[3];
        memset(sum, 0, sizeof *sum);
        for (uint32_t k = 0; k < n->count; ++k) mdc__moment_add(sum, &b->mom[ids[k]]);
        if (n->count == 1) {
            mdc__obb_of_triangle(b->tri + 9 * (size_t)ids[0], b->margin, n->v, n->v + 9, n->v + 12);
            return;
        }
        mdc__moment_axes(sum, n->v);
        obb_extents_ids(b, n->v, ids, n->count, n->v + 9, n->v + 12, lo, hi, 1);
    } else {
        kdop_bounds_ids(b, ids, n->count, n->v, n->v + b->naxes);
    }
}

/* Splits node n's range; returns the size of the first part (0 < k < n).
 * RAPID: through the area-weighted mean along the box's major axis.
 * QuickCD: through the centroids' mean along the coordinate axis where
 * they vary most. Both fall back to halves when one side is empty. */
static uint32_t split_range(builder *b, const tnode *n, const mdc__moment *sum)
{
    uint32_t *ids = b->order + n->first;
    uint32_t cnt = n->count, i = 0, j;
    double axis[3], cut;
    if (cnt == 2) return 1;
    if (b->kind == MDC_BV_OBB) {
        axis[0] = n->v[0], axis[1] = n->v[3], axis[2] = n->v[6];
        cut = (axis[0] * sum->m[0] + axis[1] * sum->m[1] + axis[2] * sum->m[2]) / sum->A;
    } else {
        double mean[3] = {0, 0, 0}, var[3] = {0, 0, 0};
        int best = 0;
        for (uint32_t k = 0; k < cnt; ++k)
            for (int a = 0; a < 3; ++a) mean[a] += b->cen[3 * (size_t)ids[k] + a];
        for (int a = 0; a < 3; ++a) mean[a] /= (double)cnt;
        for (uint32_t k = 0; k < cnt; ++k)
            for (int a = 0; a < 3; ++a) {
                double e = b->cen[3 * (size_t)ids[k] + a] - mean[a];
                var[a] += e * e;
            }
        for (int a = 1; a < 3; ++a)
            if (var[a] > var[best]) best = a;
        axis[0] = axis[1] = axis[2] = 0.0;
        axis[best] = 1.0;
        cut = mean[best];
    }
    /* in-place partition: what lies strictly below the cut goes first */
    for (j = 0; j < cnt; ++j) {
        const double *c = b->cen + 3 * (size_t)ids[j];
        if (axis[0] * c[0] + axis[1] * c[1] + axis[2] * c[2] < cut) {
            uint32_t t = ids[i];
            ids[i] = ids[j];
            ids[j] = t;
            ++i;
        }
    }
    if (i == 0 || i == cnt) return cnt / 2;
    return i;
}

/* Builds the subtree over order[first .. first+count-1]; returns its root.
 * `stack` has room for the tree's pending nodes (at most count). */
static uint32_t build_topdown(builder *b, uint32_t first, uint32_t count, uint32_t *stack)
{
    size_t top = 0;
    uint32_t root = new_node(b);
    b->nodes[root].first = first;
    b->nodes[root].count = count;
    stack[top++] = root;
    while (top > 0) {
        uint32_t ni = stack[--top], k, l, r;
        tnode *n = &b->nodes[ni];
        mdc__moment sum;
        fit_node(b, n, &sum);
        if (n->count <= b->leaf_size) continue;
        k = split_range(b, n, &sum);
        l = new_node(b);
        r = new_node(b);
        n = &b->nodes[ni];
        n->left = l;
        n->right = r;
        b->nodes[l].first = n->first;
        b->nodes[l].count = k;
        b->nodes[r].first = n->first + k;
        b->nodes[r].count = n->count - k;
        stack[top++] = r;
        stack[top++] = l;
    }
    return root;
}

/* ---- component-guided top levels ------------------------------------------- */

typedef struct guide {
    uint32_t *comp_first, *comp_count; /* ranges of order[] per component */
    uint32_t *comp_next;               /* components of one top node, chained */
    mdc__moment *comp_mom;
} guide;

/* The volume of the node joining active nodes whose component chains start
 * at ha and hb; fills `out` with that volume's bounds when not NULL. */
static double joint_volume(builder *b, const guide *g, const tnode *na, const tnode *nb, uint32_t ha,
                           uint32_t hb, tnode *out)
{
    tnode tmp;
    tnode *t = out ? out : &tmp;
    if (b->kind == MDC_BV_OBB) {
        mdc__moment sum;
        double lo[3], hi[3];
        int init = 1;
        memset(&sum, 0, sizeof sum);
        for (uint32_t h = ha; h != NONE; h = g->comp_next[h]) mdc__moment_add(&sum, &g->comp_mom[h]);
        for (uint32_t h = hb; h != NONE; h = g->comp_next[h]) mdc__moment_add(&sum, &g->comp_mom[h]);
        mdc__moment_axes(&sum, t->v);
        for (int pass = 0; pass < 2; ++pass)
            for (uint32_t h = pass ? hb : ha; h != NONE; h = g->comp_next[h]) {
                obb_extents_ids(b, t->v, b->order + g->comp_first[h], g->comp_count[h], NULL, NULL, lo,
                                hi, init);
                init = 0;
            }
        {
            double mid[3];
            for (int i = 0; i < 3; ++i) {
                mid[i] = 0.5 * (lo[i] + hi[i]);
                t->v[12 + i] = 0.5 * (hi[i] - lo[i]) + b->margin;
            }
            for (int r = 0; r < 3; ++r)
                t->v[9 + r] = t->v[3 * r] * mid[0] + t->v[3 * r + 1] * mid[1] + t->v[3 * r + 2] * mid[2];
        }
    } else {
        int na_ = b->naxes;
        for (int i = 0; i < na_; ++i) {
            t->v[i] = fmin(na->v[i], nb->v[i]);
            t->v[na_ + i] = fmax(na->v[na_ + i], nb->v[na_ + i]);
        }
    }
    return node_volume(b, t);
}

/* The component roots `roots` (nc of them) joined pairwise by smallest
 * joint volume; returns the root. Ties go to the lowest pair of slots. */
static mdc_status join_components(builder *b, guide *g, uint32_t *roots, size_t nc, uint32_t *root,
                                  size_t *top_nodes)
{
    double *cost = NULL;
    uint32_t *head = NULL, *tail = NULL;
    size_t n = nc, cells;
    if (nc == 1) {
        *root = roots[0];
        *top_nodes = 0;
        return MDC_OK;
    }
    if (!mdc__mul_ok(nc, nc, &cells)) return MDC_ERROR_OUT_OF_MEMORY;
    cost = (double *)mdc__malloc_array(b->al, cells, sizeof *cost);
    head = (uint32_t *)mdc__malloc_array(b->al, nc, sizeof *head);
    tail = (uint32_t *)mdc__malloc_array(b->al, nc, sizeof *tail);
    if (!cost || !head || !tail) {
        mdc__free(b->al, cost);
        mdc__free(b->al, head);
        mdc__free(b->al, tail);
        return MDC_ERROR_OUT_OF_MEMORY;
    }
    for (size_t i = 0; i < nc; ++i) {
        head[i] = tail[i] = (uint32_t)i;
        g->comp_next[i] = NONE;
    }
#define COST(i, j) cost[(i) < (j) ? (i) * nc + (j) : (j) * nc + (i)]
    for (size_t i = 0; i < nc; ++i)
        for (size_t j = i + 1; j < nc; ++j)
            cost[i * nc + j] =
                joint_volume(b, g, &b->nodes[roots[i]], &b->nodes[roots[j]], head[i], head[j], NULL);
    *top_nodes = 0;
    while (n > 1) {
        size_t bi = 0, bj = 1;
        double best = INFINITY;
        uint32_t p;
        int found = 0;
        for (size_t i = 0; i < n; ++i)
            for (size_t j = i + 1; j < n; ++j)
                if (!found || cost[i * nc + j] < best) {
                    best = cost[i * nc + j];
                    bi = i, bj = j;
                    found = 1;
                }
        p = new_node(b);
        joint_volume(b, g, &b->nodes[roots[bi]], &b->nodes[roots[bj]], head[bi], head[bj], &b->nodes[p]);
        b->nodes[p].left = roots[bi];
        b->nodes[p].right = roots[bj];
        ++*top_nodes;
        /* slot bi becomes the new node; the last slot moves into bj */
        g->comp_next[tail[bi]] = head[bj];
        tail[bi] = tail[bj];
        roots[bi] = p;
        --n;
        if (bj != n) {
            roots[bj] = roots[n];
            head[bj] = head[n];
            tail[bj] = tail[n];
            for (size_t i = 0; i < n; ++i)
                if (i != bj) COST(i, bj) = COST(i, n);
        }
        for (size_t i = 0; i < n; ++i)
            if (i != bi)
                COST(i, bi) = joint_volume(b, g, &b->nodes[roots[i]], &b->nodes[roots[bi]], head[i], head[bi], NULL);
    }
#undef COST
    *root = roots[0];
    mdc__free(b->al, cost);
    mdc__free(b->al, head);
    mdc__free(b->al, tail);
    return MDC_OK;
}

/* ---- layout ---------------------------------------------------------------- */

static void mat_tmul(const double A[9], const double B[9], double out[9]) /* A^T B */
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            out[3 * i + j] = A[i] * B[j] + A[3 + i] * B[3 + j] + A[6 + i] * B[6 + j];
}

typedef struct lay_item {
    uint32_t t;      /* temporary node */
    uint32_t parent; /* final index of the parent, NONE for the root */
    uint32_t depth;
    uint32_t is_right;
} lay_item;

static mdc_status layout(builder *b, uint32_t root, mdc_bvh *h)
{
    size_t nn = b->nnodes, esz, top = 0, next = 0;
    lay_item *st;
    uint32_t *tfin; /* final index -> temporary node */
    void *mem;
    unsigned char *base;
    esz = b->kind == MDC_BV_OBB ? sizeof(mdc__obb_node)
                                : (b->kind == MDC_BV_KDOP18 ? sizeof(mdc__kdop_node) : sizeof(mdc__aabb_node));
    st = (lay_item *)mdc__malloc_array(b->al, nn + 1, sizeof *st);
    tfin = (uint32_t *)mdc__malloc_array(b->al, nn + 1, sizeof *tfin);
    base = (unsigned char *)mdc__malloc_lines(b->al, nn, esz, &mem);
    if (!st || !tfin || !base) {
        mdc__free(b->al, st);
        mdc__free(b->al, tfin);
        if (base) mdc__free(b->al, mem);
        return MDC_ERROR_OUT_OF_MEMORY;
    }
    h->stats.nodes = 0;
    h->stats.leaves = 0;
    h->stats.depth = 0;
    h->stats.volume_sum = 0.0;
    h->stats.root_volume = node_volume(b, &b->nodes[root]);
    st[top].t = root, st[top].parent = NONE, st[top].depth = 0, st[top].is_right = 0;
    ++top;
    while (top > 0) {
        lay_item it = st[--top];
        const tnode *n = &b->nodes[it.t];
        uint32_t fi = (uint32_t)next++;
        int leaf = n->left == NONE;
        uint32_t rof = leaf ? n->first : 0, cnt = leaf ? n->count : 0;
        tfin[fi] = it.t;
        if (it.is_right) {
            if (b->kind == MDC_BV_OBB) ((mdc__obb_node *)base)[it.parent].right_or_first = fi;
            else if (b->kind == MDC_BV_KDOP18) ((mdc__kdop_node *)base)[it.parent].right_or_first = fi;
            else ((mdc__aabb_node *)base)[it.parent].right_or_first = fi;
        }
        if (b->kind == MDC_BV_OBB) {
            mdc__obb_node *o = &((mdc__obb_node *)base)[fi];
            if (it.parent == NONE) {
                memcpy(o->R, n->v, 9 * sizeof(double));
                memcpy(o->c, n->v + 9, 3 * sizeof(double));
            } else {
                const tnode *p = &b->nodes[tfin[it.parent]];
                double dc[3];
                mat_tmul(p->v, n->v, o->R);
                for (int i = 0; i < 3; ++i) dc[i] = n->v[9 + i] - p->v[9 + i];
                for (int i = 0; i < 3; ++i)
                    o->c[i] = p->v[i] * dc[0] + p->v[3 + i] * dc[1] + p->v[6 + i] * dc[2];
            }
            memcpy(o->d, n->v + 12, 3 * sizeof(double));
            o->right_or_first = rof;
            o->count = cnt;
        } else if (b->kind == MDC_BV_KDOP18) {
            mdc__kdop_node *o = &((mdc__kdop_node *)base)[fi];
            memcpy(o->lo, n->v, 9 * sizeof(double));
            memcpy(o->hi, n->v + 9, 9 * sizeof(double));
            o->right_or_first = rof;
            o->count = cnt;
        } else {
            mdc__aabb_node *o = &((mdc__aabb_node *)base)[fi];
            memcpy(o->lo, n->v, 3 * sizeof(double));
            memcpy(o->hi, n->v + 3, 3 * sizeof(double));
            o->right_or_first = rof;
            o->count = cnt;
        }
        h->stats.nodes++;
        /* the 18-DOP's polytope volumes cost more than the build itself:
         * mdc_bvh_get_stats computes them when asked */
        if (b->kind != MDC_BV_KDOP18) h->stats.volume_sum += node_volume(b, n);
        if (it.depth > h->stats.depth) h->stats.depth = it.depth;
        if (leaf) {
            h->stats.leaves++;
            continue;
        }
        st[top].t = n->right, st[top].parent = fi, st[top].depth = it.depth + 1, st[top].is_right = 1;
        ++top;
        st[top].t = n->left, st[top].parent = fi, st[top].depth = it.depth + 1, st[top].is_right = 0;
        ++top;
    }
    mdc__free(b->al, st);
    mdc__free(b->al, tfin);
    h->nodes_mem = mem;
    h->nodes = base;
    h->nnodes = next;
    return MDC_OK;
}

/* ---- the entry point ------------------------------------------------------- */

static mdc_status check(const mdc_mesh *mesh, const mdc_decomp *decomp, const mdc_bvh_params *p,
                        mdc_diag *diag)
{
    if (p->kind != MDC_BV_OBB && p->kind != MDC_BV_KDOP18 && p->kind != MDC_BV_AABB)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "unknown bounding volume kind %d",
                                (int)p->kind);
    if (p->top != MDC_BVH_TOP_DOWN && p->top != MDC_BVH_COMPONENTS)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "unknown top-level rule %d", (int)p->top);
    if (p->leaf_size < 1 || p->leaf_size > MAX_LEAF_SIZE)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "leaf_size %u is outside [1, %d]",
                                p->leaf_size, MAX_LEAF_SIZE);
    if (mesh->nf == 0) return mdc__fail_simple(diag, MDC_ERROR_EMPTY_MESH, "the mesh has no triangles");
    if (mesh->nf >= ((size_t)1 << 30))
        return mdc__fail_simple(diag, MDC_ERROR_LIMIT_EXCEEDED, "%zu triangles; a BVH holds fewer than 2^30",
                                mesh->nf);
    if (p->top == MDC_BVH_COMPONENTS) {
        if (!decomp)
            return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                    "component-guided top levels need a decomposition (decomp is NULL)");
        if (decomp->mesh != mesh)
            return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                    "the decomposition was made from another mesh");
        if (mdc_decomp_component_count(decomp) == 0 || !mdc_decomp_face_labels(decomp))
            return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                    "the decomposition stopped before its components");
    }
    for (size_t f = 0; f < mesh->nf; ++f)
        for (int k = 0; k < 3; ++k) {
            const double *q = mesh->pos + 3 * (size_t)mesh->tri[3 * f + k];
            for (int i = 0; i < 3; ++i)
                if (!(fabs(q[i]) <= 1e100))
                    return mdc__fail(diag, MDC_ERROR_UNSUPPORTED, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                     mesh->face_map ? mesh->face_map[f] : f,
                                     "coordinate %g of triangle %zu is beyond 1e100 in magnitude; the exact "
                                     "triangle test could overflow",
                                     q[i], f);
        }
    return MDC_OK;
}

static void builder_free(builder *b)
{
    mdc__free(b->al, b->cen);
    mdc__free(b->al, b->mom);
    mdc__free(b->al, b->nodes);
}

mdc_status mdc_bvh_build(const mdc_mesh *mesh, const mdc_decomp *decomp, const mdc_bvh_params *params,
                         mdc_bvh **out, mdc_diag *diag)
{
    mdc_bvh_params p;
    mdc__alloc al;
    mdc_bvh *h;
    mdc_status st;
    builder b;
    uint32_t *stack = NULL, root = 0;
    guide g;
    uint32_t *roots = NULL;
    size_t nf, ncomp = 0, top_nodes = 0;
    double scale = 0.0, min_area = INFINITY;

    if (!mesh || !out) return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "mesh or out is NULL");
    mdc_bvh_params_init(&p, sizeof p);
    st = mdc__params_copy(&p, sizeof p, params, diag, "mdc_bvh_params");
    if (st != MDC_OK) return st;
    st = check(mesh, decomp, &p, diag);
    if (st != MDC_OK) return st;
    if (p.allocator) {
        if (!mdc__alloc_init(&al, p.allocator))
            return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "allocator lacks a function");
    } else {
        al = mesh->alloc;
    }
    nf = mesh->nf;
    memset(&g, 0, sizeof g);
    memset(&b, 0, sizeof b);
    h = (mdc_bvh *)mdc__calloc_array(&al, 1, sizeof *h);
    if (!h) return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory");
    h->alloc = al;
    b.al = &h->alloc;
    h->kind = p.kind;
    h->top = p.top;
    h->ntri = nf;
    b.kind = p.kind;
    b.naxes = p.kind == MDC_BV_KDOP18 ? 9 : 3;
    b.leaf_size = p.leaf_size;
    b.nf = nf;
    b.cap = 2 * nf;
    h->tri = (double *)mdc__malloc_array(b.al, nf, 9 * sizeof(double));
    h->tri_id = (uint32_t *)mdc__malloc_array(b.al, nf, sizeof(uint32_t));
    b.cen = (double *)mdc__malloc_array(b.al, nf, 3 * sizeof(double));
    b.order = (uint32_t *)mdc__malloc_array(b.al, nf, sizeof(uint32_t));
    b.nodes = (tnode *)mdc__malloc_array(b.al, b.cap, sizeof(tnode));
    stack = (uint32_t *)mdc__malloc_array(b.al, nf + 1, sizeof(uint32_t));
    if (p.kind == MDC_BV_OBB) b.mom = (mdc__moment *)mdc__malloc_array(b.al, nf, sizeof(mdc__moment));
    if (!h->tri || !h->tri_id || !b.cen || !b.order || !b.nodes || !stack || (p.kind == MDC_BV_OBB && !b.mom)) {
        st = mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory");
        goto fail;
    }
    /* the triangles in mesh order for now (h->tri is rewritten in leaf
     * order at the end; b.tri reads this copy) */
    {
        double *tri = (double *)mdc__malloc_array(b.al, nf, 9 * sizeof(double));
        if (!tri) {
            st = mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory");
            goto fail;
        }
        for (size_t f = 0; f < nf; ++f)
            for (int k = 0; k < 3; ++k) {
                const double *q = mesh->pos + 3 * (size_t)mesh->tri[3 * f + k];
                for (int i = 0; i < 3; ++i) {
                    tri[9 * f + 3 * k + i] = q[i];
                    scale = fmax(scale, fabs(q[i]));
                }
            }
        b.tri = tri;
    }
    /* every volume is widened by this much, far above the rounding of the
     * transforms composed on the way down and far below anything visible */
    b.margin = 1e-9 * scale;
    for (size_t f = 0; f < nf; ++f) {
        const double *t = b.tri + 9 * f;
        for (int i = 0; i < 3; ++i) b.cen[3 * f + i] = (t[i] + t[3 + i] + t[6 + i]) / 3.0;
        b.order[f] = (uint32_t)f;
    }
    if (p.kind == MDC_BV_OBB) {
        for (size_t f = 0; f < nf; ++f) {
            double a = mdc__tri_area(b.tri + 9 * f, b.tri + 9 * f + 3, b.tri + 9 * f + 6);
            if (a > 0.0 && a < min_area) min_area = a;
        }
        if (!isfinite(min_area)) min_area = 1.0;
        for (size_t f = 0; f < nf; ++f)
            mdc__tri_moment(b.tri + 9 * f, b.tri + 9 * f + 3, b.tri + 9 * f + 6, min_area, &b.mom[f]);
    }

    if (p.top == MDC_BVH_TOP_DOWN) {
        root = build_topdown(&b, 0, (uint32_t)nf, stack);
    } else {
        const uint32_t *labels = mdc_decomp_face_labels(decomp);
        size_t nc = mdc_decomp_component_count(decomp);
        uint32_t *cnt;
        g.comp_first = (uint32_t *)mdc__calloc_array(b.al, nc, sizeof(uint32_t));
        g.comp_count = (uint32_t *)mdc__calloc_array(b.al, nc, sizeof(uint32_t));
        g.comp_next = (uint32_t *)mdc__malloc_array(b.al, nc, sizeof(uint32_t));
        g.comp_mom = (mdc__moment *)mdc__calloc_array(b.al, nc, sizeof(mdc__moment));
        roots = (uint32_t *)mdc__malloc_array(b.al, nc, sizeof(uint32_t));
        if (!g.comp_first || !g.comp_count || !g.comp_next || !g.comp_mom || !roots) {
            st = mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory");
            goto fail;
        }
        cnt = g.comp_count;
        /* the kept triangles by component, in increasing order within one */
        for (size_t f = 0; f < nf; ++f) {
            uint32_t in = mesh->face_map ? mesh->face_map[f] : (uint32_t)f;
            uint32_t l = labels[in];
            if (l >= nc) {
                st = mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                      "the decomposition labels face %u with %u of %zu components", in, l, nc);
                goto fail;
            }
            cnt[l]++;
        }
        {
            uint32_t acc = 0;
            for (size_t c = 0; c < nc; ++c) {
                g.comp_first[c] = acc;
                acc += cnt[c];
            }
            /* comp_next serves as the fill cursor for now */
            for (size_t c = 0; c < nc; ++c) g.comp_next[c] = g.comp_first[c];
            for (size_t f = 0; f < nf; ++f) {
                uint32_t l = labels[mesh->face_map ? mesh->face_map[f] : (uint32_t)f];
                b.order[g.comp_next[l]++] = (uint32_t)f;
            }
        }
        /* one subtree per non-empty component; compact the component list */
        for (size_t c = 0; c < nc; ++c) {
            if (cnt[c] == 0) continue;
            g.comp_first[ncomp] = g.comp_first[c];
            g.comp_count[ncomp] = cnt[c];
            ncomp++;
        }
        for (size_t c = 0; c < ncomp; ++c) {
            memset(&g.comp_mom[c], 0, sizeof g.comp_mom[c]);
            if (b.mom)
                for (uint32_t k = 0; k < g.comp_count[c]; ++k)
                    mdc__moment_add(&g.comp_mom[c], &b.mom[b.order[g.comp_first[c] + k]]);
            roots[c] = build_topdown(&b, g.comp_first[c], g.comp_count[c], stack);
        }
        st = join_components(&b, &g, roots, ncomp, &root, &top_nodes);
        if (st != MDC_OK) {
            st = mdc__fail_simple(diag, st, "out of memory");
            goto fail;
        }
    }
    st = layout(&b, root, h);
    if (st != MDC_OK) {
        st = mdc__fail_simple(diag, st, "out of memory");
        goto fail;
    }
    for (size_t k = 0; k < nf; ++k) {
        memcpy(h->tri + 9 * k, b.tri + 9 * (size_t)b.order[k], 9 * sizeof(double));
        h->tri_id[k] = b.order[k];
    }
    h->stats.struct_size = sizeof h->stats;
    h->stats.kind = p.kind;
    h->stats.top = p.top;
    h->stats.triangles = nf;
    h->stats.components = ncomp;
    h->stats.top_nodes = top_nodes;
    st = MDC_OK;

fail:
    mdc__free(b.al, (void *)b.tri);
    mdc__free(b.al, b.order);
    mdc__free(b.al, stack);
    mdc__free(b.al, roots);
    mdc__free(b.al, g.comp_first);
    mdc__free(b.al, g.comp_count);
    mdc__free(b.al, g.comp_next);
    mdc__free(b.al, g.comp_mom);
    builder_free(&b);
    if (st != MDC_OK) {
        mdc_bvh_free(h);
        return st;
    }
    mdc__diag_ok(diag);
    *out = h;
    return MDC_OK;
}

void mdc_bvh_free(mdc_bvh *h)
{
    mdc__alloc al;
    if (!h) return;
    al = h->alloc;
    mdc__free(&al, h->tri);
    mdc__free(&al, h->tri_id);
    mdc__free(&al, h->nodes_mem);
    mdc__free(&al, h);
}

mdc_status mdc_bvh_get_stats(const mdc_bvh *h, mdc_bvh_stats *out)
{
    mdc_bvh_stats full;
    size_t n;
    if (!h || !out) return MDC_ERROR_INVALID_ARGUMENT;
    n = out->struct_size;
    if (n < sizeof(size_t) || n > sizeof full) return MDC_ERROR_STRUCT_SIZE;
    full = h->stats;
    if (h->kind == MDC_BV_KDOP18) {
        const mdc__kdop_node *k = (const mdc__kdop_node *)h->nodes;
        full.volume_sum = 0.0;
        for (size_t i = 0; i < h->nnodes; ++i) full.volume_sum += mdc__kdop_volume(k[i].lo, k[i].hi, 9);
    }
    full.struct_size = n;
    memcpy(out, &full, n);
    return MDC_OK;
}
