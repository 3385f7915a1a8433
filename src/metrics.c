/* Segmentation metrics of the Princeton benchmark between per-face labelings.
 *
 * Based on:
 *  - X. Chen, A. Golovinskiy, T. Funkhouser, "A Benchmark for 3D Mesh
 *    Segmentation", ACM SIGGRAPH 2009 (the five metrics and the weightings
 *    of its evaluator);
 *  - W. M. Rand, "Objective Criteria for the Evaluation of Clustering
 *    Methods", J. American Statistical Association, 1971 (Rand index);
 *  - Q. Huang, B. Dom, "Quantitative Methods of Evaluating Image
 *    Segmentation", ICIP 1995 (Hamming distance, missing and false-alarm
 *    rates);
 *  - D. Martin, C. Fowlkes, D. Tal, J. Malik, "A Database of Human Segmented
 *    Natural Images and its Application to Evaluating Segmentation
 *    Algorithms", ICCV 2001 (global and local consistency error);
 *  - E. W. Dijkstra, "A Note on Two Problems in Connexion with Graphs",
 *    Numerische Mathematik, 1959 (distances to the cuts).
 *
 * Every sum runs in a fixed order (triangle, segment, pair or vertex order)
 * and segments are numbered by first appearance, so results are bit-identical
 * run to run and under any renaming of the labels. docs/metrics.md gives the
 * definitions and where they differ from the benchmark's own code. */
#include "mesh.h"

#include <math.h>
#include <string.h>

#define NONE UINT32_MAX
#define SETTLED (UINT32_MAX - 1)

/* What every reference of one call shares: triangle areas, the mean radius
 * and the vertex graph along mesh edges. */
typedef struct geom {
    double *area;      /* nf */
    double total_area;
    double mean_radius;
    size_t *adj_off;   /* nv + 1 */
    uint32_t *adj_to;  /* 2 * ne: the other end of each edge at a vertex */
    double *adj_len;   /* 2 * ne: its Euclidean length */
} geom;

/* One labeling of the kept triangles, its segments and its cut. */
typedef struct labeling {
    uint32_t *id;            /* nf: segment, numbered by first appearance */
    uint32_t k;              /* segments */
    uint32_t *count;         /* triangles per segment (nf allocated) */
    double *seg_area;        /* area per segment (nf allocated) */
    unsigned char *cut_mark; /* nv: 1 for a cut vertex */
    uint32_t *cut;           /* the cut vertices, increasing */
    size_t ncut;
} labeling;

/* Scratch reused by every reference. */
typedef struct work {
    uint32_t *a, *b, *c;     /* nf each: sort buffers */
    uint32_t *cnt;           /* nf + 1: counting-sort buckets */
    double *best_t, *best_r; /* nf: largest overlap per segment */
    double *dist_t, *dist_r; /* nv: distance to the test / the ref cut */
    uint32_t *heap, *hpos;   /* nv: indexed binary heap */
} work;

/* ---- geometry and graph -------------------------------------------------- */

static void build_geom(const mdc_mesh *m, geom *g)
{
    const double *p = m->pos;
    double cx = 0.0, cy = 0.0, cz = 0.0, a_sum = 0.0, r_sum = 0.0;

    for (size_t f = 0; f < m->nf; ++f) {
        const double *a = p + 3 * m->tri[3 * f], *b = p + 3 * m->tri[3 * f + 1],
                     *c = p + 3 * m->tri[3 * f + 2];
        double ar = mdc__tri_area(a, b, c);
        g->area[f] = ar;
        a_sum += ar;
        cx += ar * (a[0] + b[0] + c[0]) / 3.0;
        cy += ar * (a[1] + b[1] + c[1]) / 3.0;
        cz += ar * (a[2] + b[2] + c[2]) / 3.0;
    }
    g->total_area = a_sum;
    g->mean_radius = 0.0;
    if (a_sum > 0.0) {
        cx /= a_sum;
        cy /= a_sum;
        cz /= a_sum;
        for (size_t f = 0; f < m->nf; ++f) {
            const double *a = p + 3 * m->tri[3 * f], *b = p + 3 * m->tri[3 * f + 1],
                         *c = p + 3 * m->tri[3 * f + 2];
            double dx = (a[0] + b[0] + c[0]) / 3.0 - cx;
            double dy = (a[1] + b[1] + c[1]) / 3.0 - cy;
            double dz = (a[2] + b[2] + c[2]) / 3.0 - cz;
            r_sum += g->area[f] * sqrt(dx * dx + dy * dy + dz * dz);
        }
        g->mean_radius = r_sum / a_sum;
    }

    /* vertex -> (neighbour, length) CSR; neighbours in edge order */
    memset(g->adj_off, 0, (m->nv + 1) * sizeof(size_t));
    for (size_t e = 0; e < m->ne; ++e) {
        g->adj_off[m->edge_v[2 * e] + 1]++;
        g->adj_off[m->edge_v[2 * e + 1] + 1]++;
    }
    for (size_t v = 0; v < m->nv; ++v) g->adj_off[v + 1] += g->adj_off[v];
    for (size_t e = 0; e < m->ne; ++e) {
        uint32_t va = m->edge_v[2 * e], vb = m->edge_v[2 * e + 1];
        const double *a = p + 3 * (size_t)va, *b = p + 3 * (size_t)vb;
        double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
        double len = sqrt(dx * dx + dy * dy + dz * dz);
        /* adj_off[v] is used as the fill cursor and restored below */
        g->adj_to[g->adj_off[va]] = vb;
        g->adj_len[g->adj_off[va]++] = len;
        g->adj_to[g->adj_off[vb]] = va;
        g->adj_len[g->adj_off[vb]++] = len;
    }
    for (size_t v = m->nv; v > 0; --v) g->adj_off[v] = g->adj_off[v - 1];
    g->adj_off[0] = 0;
}

/* ---- labelings ----------------------------------------------------------- */

/* Numbers the distinct labels of the kept triangles 0..k-1 in order of first
 * appearance. Labels may be any uint32, so a stable LSD radix sort (not an
 * array indexed by label) brings equal labels together: O(N) for any
 * values, with no hash that crafted labels could make collide. */
static void compact_labels(const mdc_mesh *m, const geom *g, const uint32_t *labels,
                           labeling *L, work *w)
{
    const size_t n = m->nf;
    const uint32_t *fm = m->face_map;
    uint32_t *src = w->a, *dst = w->b, *grp = w->c, *tmp, ngroups = 0, k = 0;
    size_t hist[256];

    for (size_t t = 0; t < n; ++t) src[t] = (uint32_t)t;
    for (unsigned shift = 0; shift < 32; shift += 8) {
        size_t sum = 0;
        memset(hist, 0, sizeof hist);
        for (size_t t = 0; t < n; ++t) hist[(labels[fm[t]] >> shift) & 255u]++;
        if (hist[(labels[fm[0]] >> shift) & 255u] == n) continue; /* nothing to move */
        for (size_t b = 0; b < 256; ++b) {
            size_t c = hist[b];
            hist[b] = sum;
            sum += c;
        }
        for (size_t i = 0; i < n; ++i) {
            uint32_t t = src[i];
            dst[hist[(labels[fm[t]] >> shift) & 255u]++] = t;
        }
        tmp = src;
        src = dst;
        dst = tmp;
    }
    for (size_t i = 0; i < n; ++i) {
        if (i > 0 && labels[fm[src[i]]] != labels[fm[src[i - 1]]]) ++ngroups;
        grp[src[i]] = ngroups;
    }
    ++ngroups;
    for (uint32_t j = 0; j < ngroups; ++j) dst[j] = NONE;
    for (size_t t = 0; t < n; ++t) {
        uint32_t gi = grp[t];
        if (dst[gi] == NONE) dst[gi] = k++;
        L->id[t] = dst[gi];
    }
    L->k = k;
    memset(L->count, 0, (size_t)k * sizeof(uint32_t));
    for (uint32_t j = 0; j < k; ++j) L->seg_area[j] = 0.0;
    for (size_t t = 0; t < n; ++t) {
        L->count[L->id[t]]++;
        L->seg_area[L->id[t]] += g->area[t];
    }
}

/* Cut vertices: the ends of edges whose triangles do not all carry one
 * label. Boundary edges never cut; a non-manifold edge cuts when any two of
 * its triangles differ. */
static void find_cut(const mdc_mesh *m, labeling *L)
{
    memset(L->cut_mark, 0, m->nv);
    for (size_t e = 0; e < m->ne; ++e) {
        uint32_t b = m->edge_face_off[e], end = m->edge_face_off[e + 1], l0;
        if (end - b < 2) continue;
        l0 = L->id[m->edge_face[b]];
        for (uint32_t i = b + 1; i < end; ++i)
            if (L->id[m->edge_face[i]] != l0) {
                L->cut_mark[m->edge_v[2 * e]] = 1;
                L->cut_mark[m->edge_v[2 * e + 1]] = 1;
                break;
            }
    }
    L->ncut = 0;
    for (size_t v = 0; v < m->nv; ++v)
        if (L->cut_mark[v]) L->cut[L->ncut++] = (uint32_t)v;
}

/* ---- multi-source Dijkstra ------------------------------------------------ */

/* Heap order: distance, then vertex number, so that the order of pops does
 * not depend on the order of pushes. */
static int heap_before(const double *d, uint32_t a, uint32_t b)
{
    return d[a] < d[b] || (d[a] == d[b] && a < b);
}

static void heap_up(uint32_t *h, uint32_t *pos, const double *d, size_t i)
{
    uint32_t v = h[i];
    while (i > 0) {
        size_t parent = (i - 1) / 2;
        if (!heap_before(d, v, h[parent])) break;
        h[i] = h[parent];
        pos[h[i]] = (uint32_t)i;
        i = parent;
    }
    h[i] = v;
    pos[v] = (uint32_t)i;
}

static void heap_down(uint32_t *h, uint32_t *pos, const double *d, size_t n, size_t i)
{
    uint32_t v = h[i];
    for (;;) {
        size_t c = 2 * i + 1;
        if (c >= n) break;
        if (c + 1 < n && heap_before(d, h[c + 1], h[c])) ++c;
        if (!heap_before(d, h[c], v)) break;
        h[i] = h[c];
        pos[h[i]] = (uint32_t)i;
        i = c;
    }
    h[i] = v;
    pos[v] = (uint32_t)i;
}

/* Shortest distances along mesh edges from the nearest of the `nsrc`
 * sources (increasing vertex numbers) into dist; INFINITY where no path
 * leads. With `target` given, stops once its `ntarget` marked vertices are
 * settled: a settled distance is final, so those entries equal the full
 * run's (the others are then not meaningful). */
static void distances(const mdc_mesh *m, const geom *g, const uint32_t *src, size_t nsrc,
                      const unsigned char *target, size_t ntarget, double *dist,
                      uint32_t *heap, uint32_t *pos)
{
    size_t n = 0, settled = 0;
    for (size_t v = 0; v < m->nv; ++v) {
        dist[v] = INFINITY;
        pos[v] = NONE;
    }
    /* equal keys in increasing vertex order already form a heap */
    for (size_t i = 0; i < nsrc; ++i) {
        dist[src[i]] = 0.0;
        heap[n] = src[i];
        pos[src[i]] = (uint32_t)n;
        ++n;
    }
    while (n > 0) {
        uint32_t v = heap[0];
        double dv = dist[v];
        if (--n > 0) {
            heap[0] = heap[n];
            heap_down(heap, pos, dist, n, 0);
        }
        pos[v] = SETTLED;
        if (target && target[v] && ++settled == ntarget) break;
        for (size_t e = g->adj_off[v]; e < g->adj_off[v + 1]; ++e) {
            uint32_t wv = g->adj_to[e];
            double nd;
            if (pos[wv] == SETTLED) continue;
            nd = dv + g->adj_len[e];
            if (nd < dist[wv]) {
                dist[wv] = nd;
                if (pos[wv] == NONE) {
                    heap[n] = wv;
                    pos[wv] = (uint32_t)n;
                    ++n;
                }
                heap_up(heap, pos, dist, pos[wv]);
            }
        }
    }
}

/* ---- the metrics ---------------------------------------------------------- */

/* n choose 2, exact in 64 bits for any n below 2^32. */
static uint64_t pairs_of(uint64_t n)
{
    return (n % 2 == 0) ? (n / 2) * (n - 1) : n * ((n - 1) / 2);
}

static void compare_one(const mdc_mesh *m, const geom *g, const labeling *T, labeling *R,
                        work *w, mdc_seg_metrics *out)
{
    const size_t n = m->nf;
    uint32_t *o1 = w->a, *o2 = w->b, *cnt = w->cnt;
    uint64_t same = 0, pt = 0, pr = 0;
    double s12 = 0.0, s21 = 0.0, smin = 0.0, rm = 0.0, rf = 0.0;

    /* Triangles ordered by (test segment, ref segment), triangle order
     * within: two stable counting sorts. Each run is one overlap n_ij. */
    memset(cnt, 0, ((size_t)R->k + 1) * sizeof(uint32_t));
    for (size_t t = 0; t < n; ++t) cnt[R->id[t] + 1]++;
    for (uint32_t j = 0; j < R->k; ++j) cnt[j + 1] += cnt[j];
    for (size_t t = 0; t < n; ++t) o1[cnt[R->id[t]]++] = (uint32_t)t;
    memset(cnt, 0, ((size_t)T->k + 1) * sizeof(uint32_t));
    for (size_t t = 0; t < n; ++t) cnt[T->id[t] + 1]++;
    for (uint32_t i = 0; i < T->k; ++i) cnt[i + 1] += cnt[i];
    for (size_t i = 0; i < n; ++i) o2[cnt[T->id[o1[i]]]++] = o1[i];

    for (uint32_t i = 0; i < T->k; ++i) w->best_t[i] = 0.0;
    for (uint32_t j = 0; j < R->k; ++j) w->best_r[j] = 0.0;
    for (size_t i = 0; i < n;) {
        uint32_t a = T->id[o2[i]], b = R->id[o2[i]];
        size_t j = i;
        double ov = 0.0, e12, e21, nij;
        while (j < n && T->id[o2[j]] == a && R->id[o2[j]] == b) ov += g->area[o2[j++]];
        same += pairs_of(j - i);
        if (ov > w->best_t[a]) w->best_t[a] = ov;
        if (ov > w->best_r[b]) w->best_r[b] = ov;
        nij = (double)(j - i);
        e12 = (double)(T->count[a] - (j - i)) / (double)T->count[a];
        e21 = (double)(R->count[b] - (j - i)) / (double)R->count[b];
        s12 += nij * e12;
        s21 += nij * e21;
        smin += nij * (e12 < e21 ? e12 : e21);
        i = j;
    }

    memset(out, 0, sizeof *out);
    out->struct_size = sizeof *out;
    out->test_segments = T->k;
    out->ref_segments = R->k;

    /* Rand index error as an exact integer count of disagreeing pairs:
     * pairs together in one labeling but not in the other. */
    for (uint32_t i = 0; i < T->k; ++i) pt += pairs_of(T->count[i]);
    for (uint32_t j = 0; j < R->k; ++j) pr += pairs_of(R->count[j]);
    out->rand_index = n > 1 ? (double)((pt - same) + (pr - same)) / (double)pairs_of(n) : 0.0;

    /* Hamming: each term is a segment's area minus an overlap summed over a
     * subset of its triangles in the same order, so it is >= 0 exactly and
     * 0 exactly for equal labelings (no cancellation against the total). */
    if (g->total_area > 0.0) {
        for (uint32_t j = 0; j < R->k; ++j) rm += R->seg_area[j] - w->best_r[j];
        for (uint32_t i = 0; i < T->k; ++i) rf += T->seg_area[i] - w->best_t[i];
        rm /= g->total_area;
        rf /= g->total_area;
        if (rm > 1.0) rm = 1.0;
        if (rf > 1.0) rf = 1.0;
    } else {
        rm = rf = NAN;
    }
    out->hamming_rm = rm;
    out->hamming_rf = rf;
    out->hamming = 0.5 * (rm + rf);

    /* The benchmark scores the trivial labelings (one segment, or one per
     * triangle) as 0; the formulas give 0 there too, this keeps it exact. */
    if (T->k == 1 || R->k == 1 || T->k == n || R->k == n) {
        out->gce = out->lce = 0.0;
    } else {
        out->gce = (s12 < s21 ? s12 : s21) / (double)n;
        out->lce = smin / (double)n;
    }

    out->cut_discrepancy = NAN;
    if (T->ncut > 0 && R->ncut > 0 && g->mean_radius > 0.0) {
        double sum_t = 0.0, sum_r = 0.0, total;
        distances(m, g, R->cut, R->ncut, T->cut_mark, T->ncut, w->dist_r, w->heap, w->hpos);
        for (size_t i = 0; i < T->ncut; ++i) sum_t += w->dist_r[T->cut[i]];
        for (size_t i = 0; i < R->ncut; ++i) sum_r += w->dist_t[R->cut[i]];
        total = sum_t + sum_r;
        if (isfinite(total))
            out->cut_discrepancy = total / (double)(T->ncut + R->ncut) / g->mean_radius;
    }
}

/* ---- allocation ----------------------------------------------------------- */

typedef struct state {
    geom g;
    labeling t, r;
    work w;
    mdc_seg_metrics *res;
} state;

static void state_free(const mdc__alloc *al, state *s)
{
    void *p[] = {s->g.area, s->g.adj_off, s->g.adj_to, s->g.adj_len,
                 s->t.id, s->t.count, s->t.seg_area, s->t.cut_mark, s->t.cut,
                 s->r.id, s->r.count, s->r.seg_area, s->r.cut_mark, s->r.cut,
                 s->w.a, s->w.b, s->w.c, s->w.cnt, s->w.best_t, s->w.best_r,
                 s->w.dist_t, s->w.dist_r, s->w.heap, s->w.hpos, s->res};
    for (size_t i = 0; i < sizeof p / sizeof p[0]; ++i) mdc__free(al, p[i]);
}

static int labeling_alloc(const mdc__alloc *al, const mdc_mesh *m, labeling *L)
{
    L->id = (uint32_t *)mdc__malloc_array(al, m->nf, sizeof(uint32_t));
    L->count = (uint32_t *)mdc__malloc_array(al, m->nf, sizeof(uint32_t));
    L->seg_area = (double *)mdc__malloc_array(al, m->nf, sizeof(double));
    L->cut_mark = (unsigned char *)mdc__malloc_array(al, m->nv, 1);
    L->cut = (uint32_t *)mdc__malloc_array(al, m->nv, sizeof(uint32_t));
    return L->id && L->count && L->seg_area && L->cut_mark && L->cut;
}

static int state_alloc(const mdc__alloc *al, const mdc_mesh *m, size_t nref, state *s)
{
    size_t nf = m->nf, nv = m->nv, nadj, nf1, nv1;
    int ok;
    memset(s, 0, sizeof *s);
    if (!mdc__mul_ok(m->ne, 2, &nadj) || !mdc__add_ok(nf, 1, &nf1) || !mdc__add_ok(nv, 1, &nv1))
        return 0;
    s->g.area = (double *)mdc__malloc_array(al, nf, sizeof(double));
    s->g.adj_off = (size_t *)mdc__malloc_array(al, nv1, sizeof(size_t));
    s->g.adj_to = (uint32_t *)mdc__malloc_array(al, nadj, sizeof(uint32_t));
    s->g.adj_len = (double *)mdc__malloc_array(al, nadj, sizeof(double));
    ok = s->g.area && s->g.adj_off && s->g.adj_to && s->g.adj_len;
    ok = ok && labeling_alloc(al, m, &s->t) && labeling_alloc(al, m, &s->r);
    if (!ok) return 0;
    s->w.a = (uint32_t *)mdc__malloc_array(al, nf, sizeof(uint32_t));
    s->w.b = (uint32_t *)mdc__malloc_array(al, nf, sizeof(uint32_t));
    s->w.c = (uint32_t *)mdc__malloc_array(al, nf, sizeof(uint32_t));
    s->w.cnt = (uint32_t *)mdc__malloc_array(al, nf1, sizeof(uint32_t));
    s->w.best_t = (double *)mdc__malloc_array(al, nf, sizeof(double));
    s->w.best_r = (double *)mdc__malloc_array(al, nf, sizeof(double));
    s->w.dist_t = (double *)mdc__malloc_array(al, nv, sizeof(double));
    s->w.dist_r = (double *)mdc__malloc_array(al, nv, sizeof(double));
    s->w.heap = (uint32_t *)mdc__malloc_array(al, nv, sizeof(uint32_t));
    s->w.hpos = (uint32_t *)mdc__malloc_array(al, nv, sizeof(uint32_t));
    s->res = (mdc_seg_metrics *)mdc__malloc_array(al, nref, sizeof(mdc_seg_metrics));
    return s->w.a && s->w.b && s->w.c && s->w.cnt && s->w.best_t && s->w.best_r &&
           s->w.dist_t && s->w.dist_r && s->w.heap && s->w.hpos && s->res;
}

/* ---- public API ----------------------------------------------------------- */

static size_t read_struct_size(const void *p)
{
    size_t n;
    memcpy(&n, p, sizeof n);
    return n;
}

static int struct_size_ok(size_t n)
{
    return n >= sizeof(size_t) && n <= sizeof(mdc_seg_metrics);
}

/* Copies the first `size` bytes of a full result, keeping the caller's
 * struct_size, so that callers built against an older, smaller struct get
 * exactly the fields they know. */
static void store(void *dst, size_t size, const mdc_seg_metrics *full)
{
    mdc_seg_metrics r = *full;
    r.struct_size = size;
    memcpy(dst, &r, size);
}

static mdc_status compare(const mdc_mesh *m, const uint32_t *test, const uint32_t *const *refs,
                          size_t nref, void *per_ref, mdc_seg_metrics *mean, mdc_diag *diag)
{
    const mdc__alloc *al;
    size_t stride = 0, mean_size = 0;
    state s;

    if (!m || !test || !refs || nref == 0 || (!per_ref && !mean))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "mesh, test, refs and an output must be given (ref_count > 0)");
    for (size_t r = 0; r < nref; ++r)
        if (!refs[r])
            return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "reference %zu is NULL", r);
    if (per_ref) {
        stride = read_struct_size(per_ref);
        if (!struct_size_ok(stride))
            return mdc__fail_simple(diag, MDC_ERROR_STRUCT_SIZE,
                                    "mdc_seg_metrics.struct_size is %zu; this library knows %zu bytes",
                                    stride, sizeof(mdc_seg_metrics));
        /* an array of structs has the caller's sizeof as its stride */
        for (size_t r = 1; r < nref; ++r)
            if (read_struct_size((const char *)per_ref + r * stride) != stride)
                return mdc__fail_simple(diag, MDC_ERROR_STRUCT_SIZE,
                                        "per_ref[%zu].struct_size differs from per_ref[0]'s", r);
    }
    if (mean) {
        mean_size = mean->struct_size;
        if (!struct_size_ok(mean_size))
            return mdc__fail_simple(diag, MDC_ERROR_STRUCT_SIZE,
                                    "mdc_seg_metrics.struct_size is %zu; this library knows %zu bytes",
                                    mean_size, sizeof(mdc_seg_metrics));
    }
    if (m->nf == 0)
        return mdc__fail_simple(diag, MDC_ERROR_EMPTY_MESH, "the mesh has no triangles");

    al = &m->alloc;
    if (!state_alloc(al, m, nref, &s)) {
        state_free(al, &s);
        return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory comparing segmentations");
    }

    build_geom(m, &s.g);
    compact_labels(m, &s.g, test, &s.t, &s.w);
    find_cut(m, &s.t);
    /* the test's distance field serves every reference */
    if (s.t.ncut > 0) distances(m, &s.g, s.t.cut, s.t.ncut, NULL, 0, s.w.dist_t, s.w.heap, s.w.hpos);
    for (size_t r = 0; r < nref; ++r) {
        compact_labels(m, &s.g, refs[r], &s.r, &s.w);
        find_cut(m, &s.r);
        compare_one(m, &s.g, &s.t, &s.r, &s.w, &s.res[r]);
    }

    if (per_ref)
        for (size_t r = 0; r < nref; ++r) store((char *)per_ref + r * stride, stride, &s.res[r]);
    if (mean) {
        mdc_seg_metrics mu;
        double cd = 0.0;
        size_t ncd = 0;
        uint64_t segs = 0;
        memset(&mu, 0, sizeof mu);
        for (size_t r = 0; r < nref; ++r) {
            const mdc_seg_metrics *x = &s.res[r];
            mu.rand_index += x->rand_index;
            mu.hamming += x->hamming;
            mu.hamming_rm += x->hamming_rm;
            mu.hamming_rf += x->hamming_rf;
            mu.gce += x->gce;
            mu.lce += x->lce;
            segs += x->ref_segments;
            if (!isnan(x->cut_discrepancy)) {
                cd += x->cut_discrepancy;
                ++ncd;
            }
        }
        mu.rand_index /= (double)nref;
        mu.hamming /= (double)nref;
        mu.hamming_rm /= (double)nref;
        mu.hamming_rf /= (double)nref;
        mu.gce /= (double)nref;
        mu.lce /= (double)nref;
        mu.cut_discrepancy = ncd ? cd / (double)ncd : NAN;
        mu.test_segments = s.t.k;
        mu.ref_segments = (uint32_t)((segs + nref / 2) / nref);
        store(mean, mean_size, &mu);
    }
    state_free(al, &s);
    mdc__diag_ok(diag);
    return MDC_OK;
}

mdc_status mdc_seg_compare(const mdc_mesh *mesh, const uint32_t *test, const uint32_t *ref,
                           mdc_seg_metrics *out, mdc_diag *diag)
{
    const uint32_t *refs[1];
    refs[0] = ref;
    if (!out) return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "out is NULL");
    return compare(mesh, test, ref ? refs : NULL, 1, out, NULL, diag);
}

mdc_status mdc_seg_compare_many(const mdc_mesh *mesh, const uint32_t *test,
                                const uint32_t *const *refs, size_t ref_count,
                                mdc_seg_metrics *per_ref, mdc_seg_metrics *mean, mdc_diag *diag)
{
    return compare(mesh, test, refs, ref_count, per_ref, mean, diag);
}
