/* Cut triangles split along the sweep plane (split_cut_triangles).
 *
 * A component the sweep cuts out takes every triangle the plane has
 * reached, so its boundary is the jagged ring of triangles that straddle
 * the closing plane. With split_cut_triangles the straddling triangles are
 * cut along that plane instead: the piece on the component's side stays
 * with it, the piece beyond goes to the component on the other side, and
 * the result is a new mesh whose component boundaries lie on the planes.
 * The new mesh stays conforming: an edge is cut at one point, shared by
 * every triangle around it, and a triangle that only borders a cut edge is
 * split at that point without changing its label.
 *
 * Based on: Li et al., I3D 2001, sec. 6 ("Component Extraction": the
 * triangles cut by the plane are either put in the new component or
 * split). */
#include "split.h"

#include <math.h>
#include <string.h>

#define NONE UINT32_MAX
/* a cut closer than this fraction of an edge to one of its ends would
 * leave a sliver: the end counts as lying on the plane */
#define MIN_EDGE_FRACTION 1e-3

static double plane_dist(const double *plane, const double *q)
{
    return (q[0] - plane[0]) * plane[3] + (q[1] - plane[1]) * plane[4] + (q[2] - plane[2]) * plane[5];
}

/* The point at fraction u from a to b, kept inside the segment's box so
 * that no rounding leaves it (or makes it overflow). */
static void lerp_point(const double *a, const double *b, double u, double *out)
{
    for (int k = 0; k < 3; ++k) {
        double lo = a[k] < b[k] ? a[k] : b[k], hi = a[k] < b[k] ? b[k] : a[k];
        double x = (1.0 - u) * a[k] + u * b[k];
        if (!(x >= lo)) x = lo;
        if (x > hi) x = hi;
        out[k] = x;
    }
}

typedef struct emitter {
    uint32_t *tri;
    uint32_t *label;
    uint32_t *face;
    size_t n;
} emitter;

static void emit(emitter *e, uint32_t a, uint32_t b, uint32_t c, uint32_t label, uint32_t face)
{
    e->tri[3 * e->n] = a;
    e->tri[3 * e->n + 1] = b;
    e->tri[3 * e->n + 2] = c;
    e->label[e->n] = label;
    e->face[e->n] = face;
    e->n++;
}

static double dist2(const double *pos, uint32_t a, uint32_t b)
{
    const double *x = pos + 3 * (size_t)a, *y = pos + 3 * (size_t)b;
    double dx = x[0] - y[0], dy = x[1] - y[1], dz = x[2] - y[2];
    return dx * dx + dy * dy + dz * dz;
}

/* Label of a piece: the side of the triangle's own plane its centroid lies
 * on, when the triangle is one the plane cut; its label otherwise. */
typedef struct piece_rule {
    const double *plane; /* NULL: keep `below` */
    const double *q;     /* normalized positions of every split vertex */
    uint32_t below, beyond;
} piece_rule;

static uint32_t piece_label(const piece_rule *r, uint32_t a, uint32_t b, uint32_t c)
{
    double cen[3];
    if (!r->plane) return r->below;
    for (int k = 0; k < 3; ++k)
        cen[k] = (r->q[3 * (size_t)a + k] + r->q[3 * (size_t)b + k] + r->q[3 * (size_t)c + k]) / 3.0;
    return plane_dist(r->plane, cen) > 0.0 ? r->beyond : r->below;
}

/* Triangulates triangle (v0 v1 v2) with the cut points p[k] on its edges
 * (v_k, v_k+1) (NONE: not cut), keeping its winding. */
static void emit_pieces(emitter *e, const uint32_t *v, const uint32_t *p, const piece_rule *r,
                        const double *pos, uint32_t face)
{
    int ncut = (p[0] != NONE) + (p[1] != NONE) + (p[2] != NONE);
    if (ncut == 0) {
        emit(e, v[0], v[1], v[2], piece_label(r, v[0], v[1], v[2]), face);
    } else if (ncut == 1) {
        int k = p[0] != NONE ? 0 : p[1] != NONE ? 1 : 2;
        uint32_t a = v[k], b = v[(k + 1) % 3], c = v[(k + 2) % 3], x = p[k];
        emit(e, a, x, c, piece_label(r, a, x, c), face);
        emit(e, x, b, c, piece_label(r, x, b, c), face);
    } else if (ncut == 2) {
        /* the corner between the two cut edges is cut off; the quad left
         * is split along its shorter diagonal */
        int k = p[0] == NONE ? 1 : p[1] == NONE ? 2 : 0; /* edges k, k+1 are cut */
        uint32_t a = v[k], b = v[(k + 1) % 3], c = v[(k + 2) % 3];
        uint32_t x = p[k], y = p[(k + 1) % 3];
        emit(e, x, b, y, piece_label(r, x, b, y), face);
        if (dist2(pos, a, y) <= dist2(pos, x, c)) {
            emit(e, a, x, y, piece_label(r, a, x, y), face);
            emit(e, a, y, c, piece_label(r, a, y, c), face);
        } else {
            emit(e, a, x, c, piece_label(r, a, x, c), face);
            emit(e, x, y, c, piece_label(r, x, y, c), face);
        }
    } else {
        uint32_t a = v[0], b = v[1], c = v[2], x = p[0], y = p[1], z = p[2];
        emit(e, a, x, z, piece_label(r, a, x, z), face);
        emit(e, x, b, y, piece_label(r, x, b, y), face);
        emit(e, z, y, c, piece_label(r, z, y, c), face);
        emit(e, x, y, z, piece_label(r, x, y, z), face);
    }
}

mdc_status mdc__split_cut_triangles(mdc_decomp *d, const uint32_t *made, const uint32_t *label,
                                    mdc_diag *diag)
{
    const mdc__alloc *al = &d->alloc;
    const mdc_mesh *m = d->mesh;
    const size_t nf = m->nf, nv = m->nv, ne = m->ne;
    uint32_t *edge_pt = NULL;   /* ne: split vertex of the edge, or NONE */
    double *edge_u = NULL;      /* ne: where along (edge_v[2e], edge_v[2e+1]) */
    uint32_t *own = NULL;       /* nf: beyond label of a triangle its plane cut, or NONE */
    double *q = NULL;           /* normalized positions of all split vertices */
    emitter em;
    size_t npt = 0, nout = 0;
    mdc_status st = MDC_ERROR_OUT_OF_MEMORY;

    memset(&em, 0, sizeof em);
    edge_pt = (uint32_t *)mdc__malloc_array(al, ne ? ne : 1, sizeof(uint32_t));
    edge_u = (double *)mdc__malloc_array(al, ne ? ne : 1, sizeof(double));
    own = (uint32_t *)mdc__malloc_array(al, nf ? nf : 1, sizeof(uint32_t));
    if (!edge_pt || !edge_u || !own) goto done;
    memset(edge_pt, 0xff, (ne ? ne : 1) * sizeof(uint32_t));
    memset(own, 0xff, (nf ? nf : 1) * sizeof(uint32_t));

    /* 1. the triangles each closing plane cuts, and the edges it cuts */
    for (size_t t = 0; t < nf; ++t) {
        const uint32_t *tv = m->tri + 3 * t;
        uint32_t c = made[t], target = NONE;
        const double *plane;
        double dv[3];
        int beyond = 0, below = 0;
        if (c >= d->sw.ncut) continue;
        if (tv[0] == tv[1] || tv[1] == tv[2] || tv[0] == tv[2]) continue;
        plane = d->sw.cut_plane + 6 * (size_t)c;
        for (int k = 0; k < 3; ++k) {
            dv[k] = plane_dist(plane, d->q + 3 * (size_t)tv[k]);
            if (dv[k] > 0.0) ++beyond;
            else if (dv[k] < 0.0) ++below;
        }
        if (beyond == 0 || below == 0) continue;
        /* the component beyond: the first other label around a vertex
         * beyond the plane. None means the plane's far side is this
         * component too (it folds back), and nothing is cut. */
        for (int k = 0; k < 3 && target == NONE; ++k) {
            uint32_t v = tv[k];
            if (!(dv[k] > 0.0)) continue;
            for (uint32_t i = m->vert_face_off[v]; i < m->vert_face_off[v + 1]; ++i) {
                uint32_t g = m->vert_face[i];
                if (label[g] != label[t]) {
                    target = label[g];
                    break;
                }
            }
        }
        if (target == NONE) continue;
        own[t] = target;
        for (int k = 0; k < 3; ++k) {
            uint32_t e = m->face_edge[3 * t + (size_t)k];
            uint32_t a = m->edge_v[2 * (size_t)e], b = m->edge_v[2 * (size_t)e + 1];
            double da = plane_dist(plane, d->q + 3 * (size_t)a), db = plane_dist(plane, d->q + 3 * (size_t)b);
            double u;
            if (edge_pt[e] != NONE) continue; /* an earlier plane cut it */
            if (!((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0))) continue;
            u = da / (da - db);
            if (!(u >= MIN_EDGE_FRACTION && u <= 1.0 - MIN_EDGE_FRACTION)) continue;
            edge_pt[e] = 0; /* numbered below, in edge order */
            edge_u[e] = u;
        }
    }
    /* 2. the cut points, numbered after the mesh's vertices in edge order */
    for (size_t e = 0; e < ne; ++e)
        if (edge_pt[e] != NONE) {
            if (nv + npt >= NONE) {
                st = mdc__fail_simple(diag, MDC_ERROR_LIMIT_EXCEEDED, "splitting the cut triangles needs more than %u vertices",
                                      (unsigned)(NONE - 1));
                goto done;
            }
            edge_pt[e] = (uint32_t)(nv + npt++);
        }
    d->split_nv = nv + npt;
    d->split_pos = (double *)mdc__malloc_array(al, d->split_nv ? d->split_nv : 1, 3 * sizeof(double));
    q = (double *)mdc__malloc_array(al, d->split_nv ? d->split_nv : 1, 3 * sizeof(double));
    if (!d->split_pos || !q) goto done;
    if (nv) {
        memcpy(d->split_pos, m->pos, nv * 3 * sizeof(double));
        memcpy(q, d->q, nv * 3 * sizeof(double));
    }
    for (size_t e = 0; e < ne; ++e) {
        uint32_t x = edge_pt[e], a, b;
        if (x == NONE) continue;
        a = m->edge_v[2 * e];
        b = m->edge_v[2 * e + 1];
        lerp_point(m->pos + 3 * (size_t)a, m->pos + 3 * (size_t)b, edge_u[e], d->split_pos + 3 * (size_t)x);
        lerp_point(d->q + 3 * (size_t)a, d->q + 3 * (size_t)b, edge_u[e], q + 3 * (size_t)x);
    }
    /* 3. the pieces: a triangle with c cut edges becomes c + 1 triangles */
    for (size_t t = 0; t < nf; ++t) {
        size_t cuts = 0;
        for (int k = 0; k < 3; ++k) cuts += edge_pt[m->face_edge[3 * t + (size_t)k]] != NONE;
        nout += cuts + 1;
    }
    if (nout >= NONE) {
        st = mdc__fail_simple(diag, MDC_ERROR_LIMIT_EXCEEDED, "splitting the cut triangles makes more than %u triangles",
                              (unsigned)(NONE - 1));
        goto done;
    }
    em.tri = (uint32_t *)mdc__malloc_array(al, nout ? nout : 1, 3 * sizeof(uint32_t));
    em.label = (uint32_t *)mdc__malloc_array(al, nout ? nout : 1, sizeof(uint32_t));
    em.face = (uint32_t *)mdc__malloc_array(al, nout ? nout : 1, sizeof(uint32_t));
    if (!em.tri || !em.label || !em.face) goto done;
    for (size_t t = 0; t < nf; ++t) {
        const uint32_t *tv = m->tri + 3 * t;
        uint32_t p[3];
        piece_rule r;
        for (int k = 0; k < 3; ++k) p[k] = edge_pt[m->face_edge[3 * t + (size_t)k]];
        r.q = q;
        r.below = label[t];
        r.beyond = own[t];
        r.plane = own[t] != NONE ? d->sw.cut_plane + 6 * (size_t)made[t] : NULL;
        emit_pieces(&em, tv, p, &r, d->split_pos, m->face_map[t]);
    }
    d->split_nf = em.n;
    d->split_tri = em.tri;
    d->split_label = em.label;
    d->split_face = em.face;
    em.tri = em.label = em.face = NULL;
    st = MDC_OK;
done:
    mdc__free(al, edge_pt);
    mdc__free(al, edge_u);
    mdc__free(al, own);
    mdc__free(al, q);
    mdc__free(al, em.tri);
    mdc__free(al, em.label);
    mdc__free(al, em.face);
    if (st == MDC_ERROR_OUT_OF_MEMORY) return mdc__fail_simple(diag, st, "out of memory splitting the cut triangles");
    return st;
}
