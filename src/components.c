/* Components: what the sweep left unassigned becomes components by
 * connectivity, components below the size threshold merge into the
 * neighbour they share the longest boundary with, and every result is
 * reported per input face.
 *
 * Based on: Li et al., I3D 2001, sec. 6 ("Component Extraction");
 * docs/algorithm.md sec. 5 (leftovers by connectivity). */
#include "sweep.h"

#include "heap.h"
#include "crease.h"
#include "split.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define NONE UINT32_MAX
/* area / boundary^2 below which a component is a sliver (a band lower than
 * a quarter of its radius) */
#define SLIVER (1.0 / (32.0 * 3.14159265358979323846))

typedef struct cstate {
    const mdc__alloc *al;
    const mdc_mesh *m;
    size_t nc;
    uint32_t *parent;   /* union-find over components */
    uint32_t *head;     /* first triangle of each component root */
    uint32_t *tail;
    uint32_t *next;     /* nf: next triangle of the same component */
    double *area;       /* per component root (normalized frame) */
    double *part_area;  /* per part of the mesh (normalized frame) */
    uint32_t *part;     /* per component */
} cstate;

static double tri_area(const double *pos, const uint32_t *tv)
{
    const double *a = pos + 3 * (size_t)tv[0], *b = pos + 3 * (size_t)tv[1], *c = pos + 3 * (size_t)tv[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2], z = u[0] * w[1] - u[1] * w[0];
    return 0.5 * sqrt(x * x + y * y + z * z);
}

/* Lengths and areas that decisions rest on are taken in the normalized
 * frame (d->q), where they neither overflow nor underflow. */
static double edge_len(const double *q, const mdc_mesh *m, uint32_t e)
{
    const double *a = q + 3 * (size_t)m->edge_v[2 * (size_t)e], *b = q + 3 * (size_t)m->edge_v[2 * (size_t)e + 1];
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

static uint64_t area_key(double a, uint32_t c)
{
    float f = (float)a;
    uint32_t bits;
    if (!(f >= 0.0f)) f = 0.0f;
    memcpy(&bits, &f, sizeof bits);
    return mdc__heap_key(bits, c);
}

/* Merges every component below its part's threshold, and every sliver,
 * into the neighbour it shares the longest boundary with, smallest first. */
static int merge_small(cstate *cs, mdc_decomp *d, double rel)
{
    const mdc_mesh *m = cs->m;
    mdc__heap h;
    double *acc = NULL;
    uint32_t *touched = NULL, *estamp = NULL;
    size_t ntouched = 0;
    int ok = 0;
    if (cs->nc < 2) return 1;
    if (!mdc__heap_init(cs->al, &h, cs->nc)) return 0;
    acc = (double *)mdc__calloc_array(cs->al, cs->nc, sizeof(double));
    touched = (uint32_t *)mdc__malloc_array(cs->al, cs->nc, sizeof(uint32_t));
    estamp = (uint32_t *)mdc__malloc_array(cs->al, m->ne ? m->ne : 1, sizeof(uint32_t));
    if (!acc || !touched || !estamp) goto done;
    memset(estamp, 0xff, (m->ne ? m->ne : 1) * sizeof(uint32_t));
    /* every component is looked at once, smallest first: small ones merge,
     * and so do slivers (see below) of any size */
    for (size_t c = 0; c < cs->nc; ++c)
        if (cs->head[c] != NONE) mdc__heap_append(&h, area_key(cs->area[c], (uint32_t)c));
    mdc__heap_build(&h);
    while (h.size > 0) {
        uint32_t c = mdc__heap_pop(&h, NULL), best = NONE;
        double bl = -1.0, boundary = 0.0, thr = rel * cs->part_area[cs->part[c]];
        ntouched = 0;
        /* boundary lengths to each neighbouring component */
        for (uint32_t t = cs->head[c]; t != NONE; t = cs->next[t])
            for (int k = 0; k < 3; ++k) {
                uint32_t e = m->face_edge[3 * (size_t)t + k];
                double l = -1.0;
                /* an edge is counted once per component: with many
                 * triangles on one edge, once per pair would be quadratic */
                if (estamp[e] == c) continue;
                estamp[e] = c;
                for (uint32_t i = m->edge_face_off[e]; i < m->edge_face_off[e + 1]; ++i) {
                    uint32_t g = m->edge_face[i], o;
                    o = mdc__uf_find(cs->parent, d->tri_comp[g]);
                    if (o == c) continue;
                    if (l < 0) l = edge_len(d->q, m, e);
                    if (acc[o] == 0.0) touched[ntouched++] = o;
                    acc[o] += l + 1e-300;
                }
            }
        for (size_t i = 0; i < ntouched; ++i) {
            uint32_t o = touched[i];
            boundary += acc[o];
            if (acc[o] > bl || (acc[o] == bl && o < best)) {
                bl = acc[o];
                best = o;
            }
        }
        for (size_t i = 0; i < ntouched; ++i) acc[touched[i]] = 0.0;
        if (best == NONE) continue; /* alone in its part */
        /* A sliver: a band between two nearby cuts, which two sweeps make
         * when they find the same narrowing from both sides. Its area is
         * small against the square of its boundary: a band of height h
         * round a tube of radius r has area / boundary^2 = h / (8 pi r),
         * so below SLIVER it is lower than a quarter of its radius. */
        if (!(cs->area[c] < thr) && !(cs->area[c] < SLIVER * boundary * boundary)) continue;
        /* c joins best: relabel c's triangles lazily through the union-find */
        cs->parent[c] = best;
        cs->next[cs->tail[best]] = cs->head[c];
        cs->tail[best] = cs->tail[c];
        cs->head[c] = cs->tail[c] = NONE;
        cs->area[best] += cs->area[c];
        if (mdc__heap_contains(&h, best)) mdc__heap_update(&h, area_key(cs->area[best], best));
        if (d->comp[best].branch == NONE && d->comp[c].branch != NONE) {
            /* keep the sweep's record when a leftover absorbs a swept part */
            d->comp[best].branch = d->comp[c].branch;
            d->comp[best].t_begin = d->comp[c].t_begin;
            d->comp[best].t_end = d->comp[c].t_end;
        }
    }
    ok = 1;
done:
    mdc__heap_free(cs->al, &h);
    mdc__free(cs->al, acc);
    mdc__free(cs->al, touched);
    mdc__free(cs->al, estamp);
    return ok;
}

/* (Re)builds the per-component lists and areas of cs from d->tri_comp,
 * whose ids are below cs->nc. */
static int cs_build(cstate *cs, mdc_decomp *d)
{
    const mdc__alloc *al = cs->al;
    const mdc_mesh *m = cs->m;
    const size_t nf = m->nf;
    cs->parent = (uint32_t *)mdc__malloc_array(al, cs->nc ? cs->nc : 1, sizeof(uint32_t));
    cs->head = (uint32_t *)mdc__malloc_array(al, cs->nc ? cs->nc : 1, sizeof(uint32_t));
    cs->tail = (uint32_t *)mdc__malloc_array(al, cs->nc ? cs->nc : 1, sizeof(uint32_t));
    cs->next = (uint32_t *)mdc__malloc_array(al, nf ? nf : 1, sizeof(uint32_t));
    cs->area = (double *)mdc__calloc_array(al, cs->nc ? cs->nc : 1, sizeof(double));
    cs->part = (uint32_t *)mdc__malloc_array(al, cs->nc ? cs->nc : 1, sizeof(uint32_t));
    cs->part_area = (double *)mdc__calloc_array(al, m->nparts ? m->nparts : 1, sizeof(double));
    if (!cs->parent || !cs->head || !cs->tail || !cs->next || !cs->area || !cs->part || !cs->part_area)
        return 0;
    for (size_t c = 0; c < cs->nc; ++c) {
        cs->parent[c] = (uint32_t)c;
        cs->head[c] = cs->tail[c] = NONE;
        cs->part[c] = 0;
    }
    for (size_t t = nf; t-- > 0;) {
        uint32_t c = d->tri_comp[t];
        double a = tri_area(d->q, m->tri + 3 * t);
        cs->next[t] = cs->head[c];
        cs->head[c] = (uint32_t)t;
        if (cs->tail[c] == NONE) cs->tail[c] = (uint32_t)t;
        cs->area[c] += a;
        cs->part_area[m->face_part[t]] += a;
        cs->part[c] = m->face_part[t];
    }
    return 1;
}

static void cs_release(cstate *cs)
{
    mdc__free(cs->al, cs->parent);
    mdc__free(cs->al, cs->head);
    mdc__free(cs->al, cs->tail);
    mdc__free(cs->al, cs->next);
    mdc__free(cs->al, cs->area);
    mdc__free(cs->al, cs->part_area);
    mdc__free(cs->al, cs->part);
    cs->parent = cs->head = cs->tail = cs->next = cs->part = NULL;
    cs->area = cs->part_area = NULL;
}

mdc_status mdc__components_finish(mdc_decomp *d, const mdc__progress *prog, mdc_diag *diag)
{
    const mdc__alloc *al = &d->alloc;
    const mdc_mesh *m = d->mesh;
    const size_t nf = m->nf, ninput = m->input_nf;
    cstate cs;
    uint32_t *stack = NULL, *newid = NULL, *fill = NULL, *made = NULL, *origin = NULL;
    uint8_t *edone = NULL;
    double *wsum = NULL;
    size_t nsweep = d->ncomp, nleft = 0, nfinal = 0, extra = 0;
    mdc_component_info *comp = NULL;
    mdc_status st = MDC_ERROR_OUT_OF_MEMORY;

    memset(&cs, 0, sizeof cs);
    cs.al = al;
    cs.m = m;
    if (mdc__report(prog, MDC_STAGE_COMPONENTS, 0.0))
        return mdc__fail_simple(diag, MDC_ERROR_CANCELLED, "cancelled by the progress callback");

    /* leftovers by connectivity (through edges), numbered after the sweep's */
    stack = (uint32_t *)mdc__malloc_array(al, nf ? nf : 1, sizeof(uint32_t));
    edone = (uint8_t *)mdc__calloc_array(al, m->ne ? m->ne : 1, 1);
    if (!stack || !edone) goto done;
    {
        /* each edge's triangles are looked at once: an edge that many
         * triangles share (copies, with cleanup off) would otherwise be
         * scanned once per triangle */
        uint32_t next_id = (uint32_t)nsweep;
        for (size_t s0 = 0; s0 < nf; ++s0) {
            size_t sp = 0;
            if (d->tri_comp[s0] != NONE) continue;
            d->tri_comp[s0] = next_id;
            stack[sp++] = (uint32_t)s0;
            while (sp > 0) {
                uint32_t t = stack[--sp];
                for (int k = 0; k < 3; ++k) {
                    uint32_t e = m->face_edge[3 * (size_t)t + k];
                    if (edone[e]) continue;
                    edone[e] = 1;
                    for (uint32_t i = m->edge_face_off[e]; i < m->edge_face_off[e + 1]; ++i) {
                        uint32_t g = m->edge_face[i];
                        if (d->tri_comp[g] != NONE) continue;
                        d->tri_comp[g] = next_id;
                        stack[sp++] = g;
                    }
                }
            }
            ++next_id;
            ++nleft;
        }
    }
    cs.nc = nsweep + nleft;
    {
        mdc_component_info *c2 = (mdc_component_info *)mdc__realloc_array(al, d->comp, cs.nc ? cs.nc : 1,
                                                                         sizeof(mdc_component_info));
        if (!c2) goto done;
        d->comp = c2;
        for (size_t c = nsweep; c < cs.nc; ++c) {
            memset(&d->comp[c], 0, sizeof d->comp[c]);
            d->comp[c].branch = NONE;
        }
    }
    if (!cs_build(&cs, d)) goto done;
    if (mdc__report(prog, MDC_STAGE_COMPONENTS, 0.3)) {
        st = MDC_ERROR_CANCELLED;
        goto done;
    }
    if (!merge_small(&cs, d, d->params.min_component_area)) goto done;
    if (!d->params.paper_only && d->params.crease_angle > 0.0) {
        /* added stage: crease regions split the components (crease.c),
         * then the small ones merge again */
        mdc__crease_params cp;
        size_t nc = cs.nc;
        mdc_component_info *c2;
        cp.angle = d->params.crease_angle * (3.14159265358979323846 / 180.0);
        cp.bridge = d->params.crease_bridge;
        cp.strength = d->params.crease_strength * (3.14159265358979323846 / 180.0);
        cp.band = d->params.crease_band;
        cp.min_area = d->params.min_component_area;
        for (size_t t = 0; t < nf; ++t) d->tri_comp[t] = mdc__uf_find(cs.parent, d->tri_comp[t]);
        if (cp.band > 0.0) {
            origin = (uint32_t *)mdc__malloc_array(al, nf ? nf : 1, sizeof(uint32_t));
            if (!origin) goto done;
            if (nf) memcpy(origin, d->tri_comp, nf * sizeof(uint32_t));
        }
        st = mdc__crease_regions(al, m, d->q, &cp, d->tri_comp, &nc, diag);
        if (st != MDC_OK) goto done;
        st = MDC_ERROR_OUT_OF_MEMORY;
        c2 = (mdc_component_info *)mdc__realloc_array(al, d->comp, nc ? nc : 1, sizeof(mdc_component_info));
        if (!c2) goto done;
        d->comp = c2;
        for (size_t c = cs.nc; c < nc; ++c) {
            memset(&d->comp[c], 0, sizeof d->comp[c]);
            d->comp[c].branch = NONE;
        }
        cs_release(&cs);
        cs.nc = nc;
        if (!cs_build(&cs, d)) goto done;
        if (!merge_small(&cs, d, d->params.min_component_area)) goto done;
        if (origin) {
            for (size_t t = 0; t < nf; ++t) d->tri_comp[t] = mdc__uf_find(cs.parent, d->tri_comp[t]);
            st = mdc__crease_bands(al, m, d->q, origin, d->tri_comp, nc, cp.band, diag);
            if (st != MDC_OK) goto done;
            st = MDC_ERROR_OUT_OF_MEMORY;
            cs_release(&cs);
            if (!cs_build(&cs, d)) goto done;
        }
    }
    if (mdc__report(prog, MDC_STAGE_COMPONENTS, 0.6)) {
        st = MDC_ERROR_CANCELLED;
        goto done;
    }

    /* final numbering: by the lowest input face of each component */
    newid = (uint32_t *)mdc__malloc_array(al, cs.nc ? cs.nc : 1, sizeof(uint32_t));
    if (!newid) goto done;
    memset(newid, 0xff, (cs.nc ? cs.nc : 1) * sizeof(uint32_t));
    if (d->params.split_cut_triangles) {
        /* the split needs to know which sweep cut made each triangle's component */
        made = (uint32_t *)mdc__malloc_array(al, nf ? nf : 1, sizeof(uint32_t));
        if (!made) goto done;
        if (nf) memcpy(made, d->tri_comp, nf * sizeof(uint32_t));
    }
    for (size_t t = 0; t < nf; ++t) {
        uint32_t r = mdc__uf_find(cs.parent, d->tri_comp[t]);
        if (newid[r] == NONE) newid[r] = (uint32_t)nfinal++;
        d->tri_comp[t] = r;
    }
    for (size_t f = 0; f < ninput; ++f)
        if (m->input_face_map[f] == NONE) {
            extra = 1;
            break;
        }
    comp = (mdc_component_info *)mdc__calloc_array(al, nfinal + extra, sizeof(mdc_component_info));
    d->labels = (uint32_t *)mdc__malloc_array(al, ninput ? ninput : 1, sizeof(uint32_t));
    d->comp_off = (uint32_t *)mdc__calloc_array(al, nfinal + extra + 1, sizeof(uint32_t));
    d->comp_faces = (uint32_t *)mdc__malloc_array(al, ninput ? ninput : 1, sizeof(uint32_t));
    fill = (uint32_t *)mdc__malloc_array(al, nfinal + extra + 1, sizeof(uint32_t));
    wsum = (double *)mdc__calloc_array(al, nfinal + extra, sizeof(double));
    if (!comp || !d->labels || !d->comp_off || !d->comp_faces || !fill || !wsum) goto done;
    for (size_t c = 0; c < cs.nc; ++c) {
        uint32_t r = mdc__uf_find(cs.parent, (uint32_t)c), id = newid[r];
        if (r != c || id == NONE) continue;
        comp[id].branch = d->comp[c].branch;
        comp[id].t_begin = d->comp[c].t_begin;
        comp[id].t_end = d->comp[c].t_end;
        comp[id].part = cs.part[c];
        for (int k = 0; k < 3; ++k) {
            comp[id].bbox_min[k] = DBL_MAX;
            comp[id].bbox_max[k] = -DBL_MAX;
        }
    }
    if (extra) {
        mdc_component_info *x = &comp[nfinal];
        x->branch = NONE;
        x->part = MDC_MESH_NONE;
    }
    for (size_t f = 0; f < ninput; ++f) {
        uint32_t t = m->input_face_map[f];
        uint32_t id = t == NONE ? (uint32_t)nfinal : newid[d->tri_comp[t]];
        d->labels[f] = id;
        d->comp_off[id + 1]++;
        comp[id].faces++;
    }
    /* areas in mesh units; centroids weighted by normalized areas, which
     * stay finite whatever the mesh's size */
    for (size_t t = 0; t < nf; ++t) {
        uint32_t id = newid[d->tri_comp[t]];
        mdc_component_info *x = &comp[id];
        const uint32_t *tv = m->tri + 3 * t;
        double aq = tri_area(d->q, tv);
        x->area += mdc__tri_area(m->pos + 3 * (size_t)tv[0], m->pos + 3 * (size_t)tv[1], m->pos + 3 * (size_t)tv[2]);
        wsum[id] += aq;
        for (int k = 0; k < 3; ++k) {
            double cen = (d->q[3 * (size_t)tv[0] + k] + d->q[3 * (size_t)tv[1] + k] + d->q[3 * (size_t)tv[2] + k]) / 3.0;
            x->centroid[k] += aq * cen;
            for (int j = 0; j < 3; ++j) {
                double v = m->pos[3 * (size_t)tv[j] + k];
                if (v < x->bbox_min[k]) x->bbox_min[k] = v;
                if (v > x->bbox_max[k]) x->bbox_max[k] = v;
            }
        }
    }
    for (size_t c = 0; c < nfinal + extra; ++c) {
        double cq[3];
        comp[c].struct_size = sizeof comp[c];
        for (int k = 0; k < 3; ++k)
            if (comp[c].bbox_min[k] > comp[c].bbox_max[k]) comp[c].bbox_min[k] = comp[c].bbox_max[k] = 0.0;
        if (wsum[c] > 0.0) {
            for (int k = 0; k < 3; ++k) cq[k] = comp[c].centroid[k] / wsum[c];
            mdc__frame_unapply(&d->frame, cq, comp[c].centroid);
            /* rounding must not put it outside the box */
            for (int k = 0; k < 3; ++k) {
                if (comp[c].centroid[k] < comp[c].bbox_min[k]) comp[c].centroid[k] = comp[c].bbox_min[k];
                if (comp[c].centroid[k] > comp[c].bbox_max[k]) comp[c].centroid[k] = comp[c].bbox_max[k];
            }
        } else {
            for (int k = 0; k < 3; ++k)
                comp[c].centroid[k] = comp[c].bbox_min[k] * 0.5 + comp[c].bbox_max[k] * 0.5;
        }
    }
    for (size_t c = 0; c < nfinal + extra; ++c) d->comp_off[c + 1] += d->comp_off[c];
    memcpy(fill, d->comp_off, (nfinal + extra + 1) * sizeof(uint32_t));
    for (size_t f = 0; f < ninput; ++f) d->comp_faces[fill[d->labels[f]]++] = (uint32_t)f;
    for (size_t t = 0; t < nf; ++t) d->tri_comp[t] = newid[d->tri_comp[t]];
    if (made) {
        st = mdc__split_cut_triangles(d, made, d->tri_comp, diag);
        if (st != MDC_OK) goto done;
        st = MDC_ERROR_OUT_OF_MEMORY;
    }

    mdc__free(al, d->comp);
    d->comp = comp;
    comp = NULL;
    d->ncomp = nfinal + extra;
    st = MDC_OK;
done:
    mdc__free(al, stack);
    mdc__free(al, edone);
    mdc__free(al, newid);
    mdc__free(al, made);
    mdc__free(al, origin);
    mdc__free(al, fill);
    mdc__free(al, wsum);
    mdc__free(al, comp);
    cs_release(&cs);
    if (st == MDC_ERROR_CANCELLED) return mdc__fail_simple(diag, st, "cancelled by the progress callback");
    if (st == MDC_ERROR_OUT_OF_MEMORY) return mdc__fail_simple(diag, st, "out of memory building the components");
    if (st != MDC_OK) return st; /* the split said why */
    /* a cancel at the last report counts too; the caller frees what was built */
    if (mdc__report(prog, MDC_STAGE_COMPONENTS, 1.0))
        return mdc__fail_simple(diag, MDC_ERROR_CANCELLED, "cancelled by the progress callback");
    return MDC_OK;
}
