/* The pipeline behind mdc_decompose: normalized frame, contraction,
 * skeletal tree, branches, sweep, components; and the accessors of the
 * finished handle.
 *
 * Based on: Li et al., I3D 2001, sec. 3 ("Proposed Framework"). */
#include "decomp.h"

#include "sweep.h"

#include <math.h>
#include <string.h>

#define NONE UINT32_MAX

void mdc_decomp_params_init(mdc_decomp_params *p, size_t struct_size)
{
    mdc_decomp_params d;
    if (!p) return;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.allocator = NULL;
    d.progress = NULL;
    d.progress_user = NULL;
    d.last_stage = MDC_STAGE_COMPONENTS;
    d.advance = MDC_ADVANCE_VERTEX;
    d.fixed_step = 1.0;
    d.measure = MDC_MEASURE_PERIMETER;
    d.smoothing = MDC_SMOOTH_MEDIAN;
    d.smoothing_width = 5;
    d.max_turn_degrees = 5.0;
    d.critical_jump = 0.5;
    d.noise_threshold = 0.02;
    d.split_cut_triangles = 0;
    d.min_component_area = 0.01;
    d.paper_only = 0;
    d.crease_angle = 5.0;
    d.crease_bridge = 1.0;
    d.crease_strength = 0.0;
    d.crease_band = 1.0;
    if (struct_size > sizeof d) struct_size = sizeof d;
    if (struct_size < sizeof(size_t)) return;
    memcpy(p, &d, struct_size);
    p->struct_size = struct_size;
}

static mdc_status check_params(const mdc_decomp_params *p, mdc_diag *diag)
{
    if (p->last_stage < MDC_STAGE_CONTRACT || p->last_stage > MDC_STAGE_COMPONENTS)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "last_stage %d is not a stage",
                                (int)p->last_stage);
    if (p->advance != MDC_ADVANCE_VERTEX && p->advance != MDC_ADVANCE_FIXED)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "unknown advance mode %d", (int)p->advance);
    if (p->measure != MDC_MEASURE_PERIMETER && p->measure != MDC_MEASURE_AREA)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "unknown measure %d", (int)p->measure);
    if (p->smoothing != MDC_SMOOTH_NONE && p->smoothing != MDC_SMOOTH_MEDIAN &&
        p->smoothing != MDC_SMOOTH_GAUSSIAN)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "unknown smoothing %d", (int)p->smoothing);
    if (p->smoothing_width < 1 || p->smoothing_width > 101 || p->smoothing_width % 2 == 0)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "smoothing_width %u must be odd and in [1, 101]", p->smoothing_width);
    if (!(p->fixed_step > 0.0 && p->fixed_step <= 1000.0))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "fixed_step %g is outside (0, 1000]",
                                p->fixed_step);
    if (!(p->max_turn_degrees >= 0.0 && p->max_turn_degrees <= 90.0))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "max_turn_degrees %g is outside [0, 90]",
                                p->max_turn_degrees);
    if (!(p->critical_jump > 0.0 && p->critical_jump <= 100.0))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "critical_jump %g is outside (0, 100]",
                                p->critical_jump);
    if (!(p->noise_threshold >= 0.0 && p->noise_threshold < 1.0))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "noise_threshold %g is outside [0, 1)",
                                p->noise_threshold);
    if (!(p->min_component_area >= 0.0 && p->min_component_area < 1.0))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "min_component_area %g is outside [0, 1)",
                                p->min_component_area);
    if (!(p->crease_angle >= 0.0 && p->crease_angle <= 180.0))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "crease_angle %g is outside [0, 180]",
                                p->crease_angle);
    if (!(p->crease_bridge >= 0.0 && p->crease_bridge <= 100.0))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "crease_bridge %g is outside [0, 100]",
                                p->crease_bridge);
    if (!(p->crease_strength >= 0.0 && p->crease_strength <= 180.0))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "crease_strength %g is outside [0, 180]",
                                p->crease_strength);
    if (!(p->crease_band >= 0.0 && p->crease_band <= 100.0))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "crease_band %g is outside [0, 100]",
                                p->crease_band);
    return MDC_OK;
}

void mdc_decomp_free(mdc_decomp *d)
{
    mdc__alloc al;
    if (!d) return;
    al = d->alloc;
    mdc__free(&al, d->q);
    mdc__skel_free(&al, &d->skel);
    mdc__free(&al, d->skel_pos);
    mdc__free(&al, d->skel_kind);
    mdc__free(&al, d->skel_atl);
    mdc__free(&al, d->in_tree);
    mdc__branches_free(&al, &d->br);
    mdc__free(&al, d->sw.sample_off);
    mdc__free(&al, d->sw.samples);
    mdc__free(&al, d->sw.cut_plane);
    mdc__free(&al, d->split_pos);
    mdc__free(&al, d->split_tri);
    mdc__free(&al, d->split_label);
    mdc__free(&al, d->split_face);
    mdc__free(&al, d->tri_comp);
    mdc__free(&al, d->labels);
    mdc__free(&al, d->comp_off);
    mdc__free(&al, d->comp_faces);
    mdc__free(&al, d->comp);
    mdc__free(&al, d);
}

/* Skeleton arrays in the forms the API lends out. */
static mdc_status publish_skeleton(mdc_decomp *d, mdc_diag *diag)
{
    const mdc__alloc *al = &d->alloc;
    const mdc__skel *s = &d->skel;
    const size_t natl = s->atl_off[s->ne];
    d->skel_pos = (double *)mdc__malloc_array(al, s->nn ? s->nn : 1, 3 * sizeof(double));
    d->skel_kind = (uint8_t *)mdc__malloc_array(al, s->ne ? s->ne : 1, 1);
    d->skel_atl = (uint32_t *)mdc__malloc_array(al, natl ? natl : 1, sizeof(uint32_t));
    if (!d->skel_pos || !d->skel_kind || !d->skel_atl)
        return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory publishing the skeleton");
    for (size_t i = 0; i < s->nn; ++i) mdc__frame_unapply(&d->frame, s->npos + 3 * i, d->skel_pos + 3 * i);
    for (size_t e = 0; e < s->ne; ++e)
        d->skel_kind[e] = (uint8_t)(e < s->nskel ? MDC_SKELETON_EDGE_SKELETAL : MDC_SKELETON_EDGE_VIRTUAL);
    for (size_t i = 0; i < natl; ++i) d->skel_atl[i] = d->mesh->face_map[s->atl[i]];
    return MDC_OK;
}

typedef struct stage_timer {
    mdc_decomp *d;
    double t0;
} stage_timer;

static void stage_begin(stage_timer *t, mdc_decomp *d)
{
    t->d = d;
    t->t0 = mdc__now();
}

static void stage_end(stage_timer *t, mdc_stage stage)
{
    t->d->seconds[stage] = mdc__now() - t->t0;
    t->d->last_done = (int)stage;
}

mdc_status mdc_decompose(const mdc_mesh *mesh, const mdc_decomp_params *params, mdc_decomp **out,
                         mdc_diag *diag)
{
    mdc_decomp_params p;
    mdc__alloc al;
    mdc_decomp *d;
    mdc_status st;
    mdc__progress prog;
    stage_timer tm;

    if (!mesh || !out) return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "mesh or out is NULL");
    mdc_decomp_params_init(&p, sizeof p);
    st = mdc__params_copy(&p, sizeof p, params, diag, "mdc_decomp_params");
    if (st != MDC_OK) return st;
    st = check_params(&p, diag);
    if (st != MDC_OK) return st;
    if (p.allocator) {
        if (!mdc__alloc_init(&al, p.allocator))
            return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "allocator lacks a function");
    } else {
        al = mesh->alloc;
    }
    d = (mdc_decomp *)mdc__calloc_array(&al, 1, sizeof *d);
    if (!d) return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory");
    d->alloc = al;
    d->mesh = mesh;
    d->params = p;
    d->params.allocator = NULL; /* the copy must not point at caller memory */
    prog.fn = p.progress;
    prog.user = p.progress_user;

    d->q = (double *)mdc__malloc_array(&al, mesh->nv ? mesh->nv : 1, 3 * sizeof(double));
    if (!d->q) {
        st = mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory");
        goto fail;
    }
    mdc__frame_of(mesh->pos, mesh->nv, &d->frame);
    for (size_t v = 0; v < mesh->nv; ++v) mdc__frame_apply(&d->frame, mesh->pos + 3 * v, d->q + 3 * v);

    stage_begin(&tm, d);
    st = mdc__contract(&al, mesh, d->q, &prog, &d->skel, diag);
    if (st != MDC_OK) goto fail;
    st = publish_skeleton(d, diag);
    if (st != MDC_OK) goto fail;
    stage_end(&tm, MDC_STAGE_CONTRACT);
    if (p.last_stage == MDC_STAGE_CONTRACT) goto done;

    stage_begin(&tm, d);
    if (mdc__report(&prog, MDC_STAGE_TREE, 0.0)) goto cancelled;
    d->in_tree = (uint8_t *)mdc__malloc_array(&al, d->skel.ne ? d->skel.ne : 1, 1);
    if (!d->in_tree) {
        st = mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory");
        goto fail;
    }
    st = mdc__skeletal_tree(&al, &d->skel, d->in_tree, diag);
    if (st != MDC_OK) goto fail;
    if (mdc__report(&prog, MDC_STAGE_TREE, 1.0)) goto cancelled;
    stage_end(&tm, MDC_STAGE_TREE);
    if (p.last_stage == MDC_STAGE_TREE) goto done;

    stage_begin(&tm, d);
    if (mdc__report(&prog, MDC_STAGE_BRANCHES, 0.0)) goto cancelled;
    st = mdc__branches_build(&al, &d->skel, d->in_tree, &d->br, diag);
    if (st != MDC_OK) goto fail;
    if (mdc__report(&prog, MDC_STAGE_BRANCHES, 1.0)) goto cancelled;
    stage_end(&tm, MDC_STAGE_BRANCHES);
    if (p.last_stage == MDC_STAGE_BRANCHES) goto done;

    stage_begin(&tm, d);
    st = mdc__sweep_all(d, &prog, diag);
    if (st != MDC_OK) goto fail;
    stage_end(&tm, MDC_STAGE_SWEEP);
    if (p.last_stage == MDC_STAGE_SWEEP) goto done;

    stage_begin(&tm, d);
    st = mdc__components_finish(d, &prog, diag);
    if (st != MDC_OK) goto fail;
    stage_end(&tm, MDC_STAGE_COMPONENTS);

done:
    *out = d;
    mdc__diag_ok(diag);
    return MDC_OK;
cancelled:
    st = mdc__fail_simple(diag, MDC_ERROR_CANCELLED, "cancelled by the progress callback");
fail:
    mdc_decomp_free(d);
    return st;
}

/* ---- accessors ----------------------------------------------------------- */

size_t mdc_decomp_component_count(const mdc_decomp *d) { return d && d->labels ? d->ncomp : 0; }

const uint32_t *mdc_decomp_face_labels(const mdc_decomp *d) { return d ? d->labels : NULL; }

const uint32_t *mdc_decomp_component_faces(const mdc_decomp *d, const uint32_t **offsets)
{
    if (!d || !d->comp_off) {
        if (offsets) *offsets = NULL;
        return NULL;
    }
    if (offsets) *offsets = d->comp_off;
    return d->comp_faces;
}

mdc_status mdc_decomp_get_component(const mdc_decomp *d, size_t c, mdc_component_info *info)
{
    size_t n;
    mdc_component_info full;
    if (!d || !info || c >= d->ncomp) return MDC_ERROR_INVALID_ARGUMENT;
    n = info->struct_size;
    if (n < sizeof(size_t) || n > sizeof full) return MDC_ERROR_STRUCT_SIZE;
    full = d->comp[c];
    full.struct_size = n;
    memcpy(info, &full, n);
    return MDC_OK;
}

mdc_status mdc_decomp_get_split_mesh(const mdc_decomp *d, mdc_split_mesh *out)
{
    mdc_split_mesh full;
    size_t n;
    if (!d || !out || !d->split_tri) return MDC_ERROR_INVALID_ARGUMENT;
    n = out->struct_size;
    if (n < sizeof(size_t) || n > sizeof full) return MDC_ERROR_STRUCT_SIZE;
    full.struct_size = n;
    full.vertex_count = d->split_nv;
    full.positions = d->split_pos;
    full.triangle_count = d->split_nf;
    full.triangles = d->split_tri;
    full.labels = d->split_label;
    full.input_faces = d->split_face;
    memcpy(out, &full, n);
    return MDC_OK;
}

double mdc_decomp_stage_seconds(const mdc_decomp *d, mdc_stage stage)
{
    if (!d || stage < MDC_STAGE_CONTRACT || stage > MDC_STAGE_COMPONENTS) return 0.0;
    return d->seconds[stage];
}

size_t mdc_skeleton_vertex_count(const mdc_decomp *d) { return d ? d->skel.nn : 0; }
const double *mdc_skeleton_positions(const mdc_decomp *d) { return d ? d->skel_pos : NULL; }
size_t mdc_skeleton_edge_count(const mdc_decomp *d) { return d ? d->skel.ne : 0; }
const uint32_t *mdc_skeleton_edges(const mdc_decomp *d) { return d ? d->skel.ev : NULL; }
const uint8_t *mdc_skeleton_edge_kinds(const mdc_decomp *d) { return d ? d->skel_kind : NULL; }
const uint32_t *mdc_skeleton_vertex_parts(const mdc_decomp *d) { return d ? d->skel.npart : NULL; }
const uint8_t *mdc_skeleton_tree_edges(const mdc_decomp *d) { return d ? d->in_tree : NULL; }

const uint32_t *mdc_skeleton_atl(const mdc_decomp *d, const uint32_t **offsets)
{
    if (!d) {
        if (offsets) *offsets = NULL;
        return NULL;
    }
    if (offsets) *offsets = d->skel.atl_off;
    return d->skel_atl;
}

size_t mdc_decomp_branch_count(const mdc_decomp *d) { return d ? d->br.nb : 0; }

mdc_status mdc_decomp_get_branch(const mdc_decomp *d, size_t b, mdc_branch_info *info)
{
    mdc_branch_info full;
    size_t n;
    if (!d || !info || b >= d->br.nb) return MDC_ERROR_INVALID_ARGUMENT;
    n = info->struct_size;
    if (n < sizeof(size_t) || n > sizeof full) return MDC_ERROR_STRUCT_SIZE;
    memset(&full, 0, sizeof full);
    full.struct_size = n;
    full.leaf = d->br.leaf[b];
    full.end = d->br.end[b];
    full.edge_count = d->br.edge_off[b + 1] - d->br.edge_off[b];
    full.part = d->br.part[b];
    full.round = d->br.round[b];
    full.twin = d->br.twin[b];
    full.weight = mdc__frame_area(&d->frame, d->br.weight[b]);
    full.length = mdc__frame_length(&d->frame, d->br.length[b]);
    memcpy(info, &full, n);
    return MDC_OK;
}

const uint32_t *mdc_decomp_branch_edges(const mdc_decomp *d, const uint32_t **offsets)
{
    if (!d || !d->br.edge_off) {
        if (offsets) *offsets = NULL;
        return NULL;
    }
    if (offsets) *offsets = d->br.edge_off;
    return d->br.edges;
}

const uint32_t *mdc_decomp_branch_vertices(const mdc_decomp *d, const uint32_t **offsets)
{
    if (!d || !d->br.vert_off) {
        if (offsets) *offsets = NULL;
        return NULL;
    }
    if (offsets) *offsets = d->br.vert_off;
    return d->br.verts;
}

const mdc_sweep_sample *mdc_decomp_sweep_samples(const mdc_decomp *d, size_t b, size_t *count)
{
    if (count) *count = 0;
    if (!d || !d->sw.sample_off || b >= d->br.nb) return NULL;
    if (count) *count = d->sw.sample_off[b + 1] - d->sw.sample_off[b];
    if (d->sw.sample_off[b + 1] == d->sw.sample_off[b]) return NULL;
    return d->sw.samples + d->sw.sample_off[b];
}
