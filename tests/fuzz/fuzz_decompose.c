/* Fuzz target: the whole pipeline, mdc_decompose, on small meshes (at most
 * about 2000 triangles) and parameters taken from the bytes. The meshes
 * are one of
 *  - a synthetic shape (made once per process) changed by up to 16 edits
 *    (holes, repeated, flipped and pinched triangles, moved and merged
 *    vertices, scaling, far translation, flattening);
 *  - a tube around a bent axis whose radius profile comes from the bytes
 *    (radius 0 pinches it), closed or open;
 *  - a raw triangle soup (fz_soup_from_bytes).
 * Each run checks everything the header promises of the result at the
 * stage it stopped: labels for every input face below the component count,
 * components as CSR agreeing with the labels and lying in one mesh part,
 * every kept triangle in exactly one ATL, tree edges covered by branches,
 * progress fractions in [0, 1] with stages in order. Some runs cancel at a
 * progress call, refuse one allocation, or decompose twice and compare. */
#include "fuzz_common.h"

typedef struct progress_log {
    long calls;
    long cancel_at; /* return nonzero at this call; -1 never */
    int last_stage;
    int cancelled;
} progress_log;

static int on_progress(void *user, mdc_stage stage, double fraction)
{
    progress_log *p = (progress_log *)user;
    FZ_CHECK(stage >= MDC_STAGE_CONTRACT && stage <= MDC_STAGE_COMPONENTS);
    FZ_CHECK(fraction >= 0.0 && fraction <= 1.0);
    FZ_CHECK((int)stage >= p->last_stage); /* stages in order */
    FZ_CHECK(!p->cancelled); /* no call after a cancel */
    p->last_stage = (int)stage;
    if (p->cancel_at >= 0 && p->calls++ == p->cancel_at) {
        p->cancelled = 1;
        return 1;
    }
    if (p->cancel_at < 0) p->calls++;
    return 0;
}

/* A closed tube of `rings` rings of `seg` vertices around an axis bent in
 * a plane, radii from the bytes, capped by one vertex at each end. */
static int make_tube(fz_bytes *b, fz_mesh *m)
{
    const size_t rings = 2 + fz_u8(b) % 39, seg = 3 + fz_u8(b) % 22;
    const double bend = (fz_u8(b) % 64) / 20.0;
    const int open = fz_u8(b) & 1;
    size_t v = 0, f = 0;
    memset(m, 0, sizeof *m);
    m->nv = rings * seg + 2;
    m->nf = 2 * seg * (rings - 1) + (open ? 0 : 2 * seg);
    m->pos = (double *)malloc(3 * m->nv * sizeof(double));
    m->tri = (uint32_t *)malloc((3 * m->nf + 3 * 64) * sizeof(uint32_t));
    m->labels = (uint32_t *)malloc((m->nf + 64) * sizeof(uint32_t));
    if (!m->pos || !m->tri || !m->labels) {
        fz_mesh_free(m);
        return 0;
    }
    for (size_t r = 0; r < rings; ++r) {
        const double t = (double)r / (double)(rings - 1);
        const double radius = (fz_u8(b) % 32) / 16.0;
        const double ang = bend * (t - 0.5), len = 4.0 * (double)rings / 10.0;
        const double cx = bend > 0 ? len / bend * sin(ang) : len * (t - 0.5);
        const double cy = bend > 0 ? len / bend * (1.0 - cos(ang)) : 0.0;
        for (size_t s = 0; s < seg; ++s) {
            const double a = 6.283185307179586 * (double)s / (double)seg;
            /* the ring lies in the plane normal to the axis */
            m->pos[3 * v] = cx - radius * cos(a) * sin(ang);
            m->pos[3 * v + 1] = cy + radius * cos(a) * cos(ang);
            m->pos[3 * v + 2] = radius * sin(a);
            ++v;
        }
    }
    for (int k = 0; k < 2; ++k) {
        /* the caps, a little beyond the end rings */
        const double t = k ? 1.05 : -0.05, ang = bend * (t - 0.5), len = 4.0 * (double)rings / 10.0;
        m->pos[3 * v] = bend > 0 ? len / bend * sin(ang) : len * (t - 0.5);
        m->pos[3 * v + 1] = bend > 0 ? len / bend * (1.0 - cos(ang)) : 0.0;
        m->pos[3 * v + 2] = 0.0;
        ++v;
    }
    for (size_t r = 0; r + 1 < rings; ++r)
        for (size_t s = 0; s < seg; ++s) {
            const uint32_t a = (uint32_t)(r * seg + s), c = (uint32_t)(r * seg + (s + 1) % seg);
            const uint32_t a2 = a + (uint32_t)seg, c2 = c + (uint32_t)seg;
            uint32_t *t = m->tri + 3 * f;
            t[0] = a; t[1] = c; t[2] = c2;
            t[3] = a; t[4] = c2; t[5] = a2;
            m->labels[f] = m->labels[f + 1] = (uint32_t)r;
            f += 2;
        }
    if (!open)
        for (size_t s = 0; s < seg; ++s) {
            const uint32_t first = (uint32_t)(rings * seg), last = first + 1;
            uint32_t *t = m->tri + 3 * f;
            t[0] = first; t[1] = (uint32_t)((s + 1) % seg); t[2] = (uint32_t)s;
            t[3] = last; t[4] = (uint32_t)((rings - 1) * seg + s);
            t[5] = (uint32_t)((rings - 1) * seg + (s + 1) % seg);
            m->labels[f] = 0;
            m->labels[f + 1] = (uint32_t)(rings - 1);
            f += 2;
        }
    FZ_CHECK(f == m->nf);
    return 1;
}

static void decomp_params(fz_bytes *b, mdc_decomp_params *p)
{
    static const double steps[] = {1.0, 0.25, 0.5, 2.0, 10.0, 1000.0, 1e-3, 0.0, -1.0};
    static const double turns[] = {5.0, 0.0, 1.0, 15.0, 45.0, 90.0, 91.0};
    static const double jumps[] = {0.5, 0.1, 0.01, 1.0, 5.0, 100.0, 0.0};
    static const double noise[] = {0.02, 0.0, 0.001, 0.1, 0.5, 0.999, 1.0};
    static const double areas[] = {0.01, 0.0, 0.001, 0.05, 0.2, 0.5, 0.99, 1.0};
    const uint8_t f = fz_u8(b);
    MDC_DECOMP_PARAMS_INIT(p);
    if (!(f & 1)) return; /* the defaults, half of the time */
    p->last_stage = (mdc_stage)(1 + fz_u8(b) % 5);
    p->advance = (f & 2) ? MDC_ADVANCE_FIXED : MDC_ADVANCE_VERTEX;
    p->fixed_step = FZ_PICK(b, steps);
    p->measure = (f & 4) ? MDC_MEASURE_AREA : MDC_MEASURE_PERIMETER;
    p->smoothing = (mdc_smoothing)(fz_u8(b) % 3);
    p->smoothing_width = 1 + 2 * (fz_u8(b) % 8);
    p->max_turn_degrees = FZ_PICK(b, turns);
    p->critical_jump = FZ_PICK(b, jumps);
    p->noise_threshold = FZ_PICK(b, noise);
    p->split_cut_triangles = (f >> 3) & 1;
    p->min_component_area = FZ_PICK(b, areas);
    {
        /* the crease stage's fields from bits already read, so that the
         * bytes the corpus's inputs give later fields stay where they were */
        static const double angles[] = {5.0, 0.0, 1.0, 2.0, 10.0, 30.0, 90.0, 180.0};
        static const double bridges[] = {1.0, 0.0, 0.5, 100.0};
        static const double bands[] = {1.0, 0.0, 4.0, 100.0};
        p->paper_only = (f >> 4) & 1;
        p->crease_angle = angles[(f >> 5) & 7];
        p->crease_bridge = bridges[(f >> 1) & 3];
        p->crease_band = bands[(f >> 2) & 3];
        p->crease_strength = (f & 0x40) ? 8.0 : 0.0;
    }
    if ((f & 0xe0) == 0xe0) {
        /* now and then, a value the call must refuse */
        switch (fz_u8(b) % 5) {
        case 0: p->last_stage = (mdc_stage)(fz_u8(b) % 2 ? 0 : 6); break;
        case 1: p->smoothing_width = 2 * fz_u8(b); break;
        case 2: p->advance = (mdc_sweep_advance)7; break;
        case 3: p->smoothing = (mdc_smoothing)3; break;
        default: p->critical_jump = NAN; break;
        }
    }
}

static int params_valid(const mdc_decomp_params *p)
{
    return p->last_stage >= MDC_STAGE_CONTRACT && p->last_stage <= MDC_STAGE_COMPONENTS &&
           (p->advance == MDC_ADVANCE_VERTEX || p->advance == MDC_ADVANCE_FIXED) &&
           (p->measure == MDC_MEASURE_PERIMETER || p->measure == MDC_MEASURE_AREA) &&
           (unsigned)p->smoothing <= MDC_SMOOTH_GAUSSIAN && p->smoothing_width >= 1 &&
           p->smoothing_width <= 101 && p->smoothing_width % 2 == 1 && p->fixed_step > 0.0 &&
           p->fixed_step <= 1000.0 && p->max_turn_degrees >= 0.0 && p->max_turn_degrees <= 90.0 &&
           p->critical_jump > 0.0 && p->critical_jump <= 100.0 && p->noise_threshold >= 0.0 &&
           p->noise_threshold < 1.0 && p->min_component_area >= 0.0 && p->min_component_area < 1.0;
}

/* Everything the header promises of a finished decomposition. */
static void check_decomp(const mdc_mesh *m, const mdc_decomp *d, mdc_stage last)
{
    const size_t nf = mdc_mesh_triangle_count(m), inf = mdc_mesh_input_face_count(m);
    const uint32_t *fm = mdc_mesh_face_map(m), *ifm = mdc_mesh_input_face_map(m);
    const uint32_t *parts = mdc_mesh_triangle_parts(m);
    const size_t nn = mdc_skeleton_vertex_count(d), ne = mdc_skeleton_edge_count(d);
    const uint32_t *ev = mdc_skeleton_edges(d), *aoff = NULL, *atl = mdc_skeleton_atl(d, &aoff);
    const uint8_t *kind = mdc_skeleton_edge_kinds(d);
    const double *sp = mdc_skeleton_positions(d);
    unsigned char *seen = (unsigned char *)calloc(inf + 1, 1);
    FZ_CHECK(seen != NULL);

    /* contraction: every kept triangle in exactly one ATL */
    FZ_CHECK(nn == 0 || (sp && ev && kind));
    FZ_CHECK(aoff && aoff[0] == 0 && aoff[ne] == nf);
    for (size_t e = 0; e < ne; ++e) {
        FZ_CHECK(ev[2 * e] < nn && ev[2 * e + 1] < nn);
        FZ_CHECK(kind[e] == MDC_SKELETON_EDGE_SKELETAL || kind[e] == MDC_SKELETON_EDGE_VIRTUAL);
        FZ_CHECK(aoff[e + 1] >= aoff[e]);
        if (kind[e] == MDC_SKELETON_EDGE_VIRTUAL) FZ_CHECK(aoff[e + 1] == aoff[e]);
        if (e && kind[e] == MDC_SKELETON_EDGE_SKELETAL) FZ_CHECK(kind[e - 1] == MDC_SKELETON_EDGE_SKELETAL);
        for (uint32_t i = aoff[e]; i < aoff[e + 1]; ++i) {
            FZ_CHECK(atl[i] < inf);
            if (i > aoff[e]) FZ_CHECK(atl[i] > atl[i - 1]);
            FZ_CHECK(ifm[atl[i]] < nf && fm[ifm[atl[i]]] == atl[i]); /* a kept triangle */
            FZ_CHECK(!seen[atl[i]]);
            seen[atl[i]] = 1;
        }
    }
    free(seen);
    if (last == MDC_STAGE_CONTRACT) {
        FZ_CHECK(mdc_decomp_component_count(d) == 0 && mdc_decomp_face_labels(d) == NULL);
        return;
    }

    /* tree and branches */
    {
        const uint8_t *tree = mdc_skeleton_tree_edges(d);
        FZ_CHECK(tree != NULL || ne == 0);
        for (size_t e = 0; e < ne; ++e) FZ_CHECK(tree[e] == 0 || tree[e] == 1);
        if (last >= MDC_STAGE_BRANCHES) {
            const size_t nb = mdc_decomp_branch_count(d);
            const uint32_t *eo = NULL, *vo = NULL;
            const uint32_t *be = mdc_decomp_branch_edges(d, &eo), *bv = mdc_decomp_branch_vertices(d, &vo);
            uint32_t *cover = (uint32_t *)calloc(ne + 1, sizeof(uint32_t));
            FZ_CHECK(cover != NULL);
            if (nb) FZ_CHECK(be && bv && eo && vo);
            for (size_t i = 0; i < nb; ++i) {
                mdc_branch_info bi;
                bi.struct_size = sizeof bi;
                FZ_CHECK(mdc_decomp_get_branch(d, i, &bi) == MDC_OK);
                FZ_CHECK(bi.edge_count == eo[i + 1] - eo[i]);
                FZ_CHECK(vo[i + 1] - vo[i] == bi.edge_count + 1);
                FZ_CHECK(bi.leaf < nn && bi.end < nn && bv[vo[i]] == bi.leaf);
                FZ_CHECK(bi.twin == MDC_MESH_NONE || bi.twin < nb);
                for (uint32_t k = eo[i]; k < eo[i + 1]; ++k) {
                    FZ_CHECK(be[k] < ne && tree[be[k]]);
                    /* consecutive vertices are joined by the edge between them */
                    {
                        const uint32_t a = bv[vo[i] + (k - eo[i])], c = bv[vo[i] + (k - eo[i]) + 1];
                        FZ_CHECK((ev[2 * be[k]] == a && ev[2 * be[k] + 1] == c) ||
                                 (ev[2 * be[k]] == c && ev[2 * be[k] + 1] == a));
                    }
                    if (bi.twin == MDC_MESH_NONE) cover[be[k]]++;
                }
                if (last >= MDC_STAGE_SWEEP) {
                    size_t ns = 0;
                    const mdc_sweep_sample *s = mdc_decomp_sweep_samples(d, i, &ns);
                    FZ_CHECK(ns == 0 || s != NULL);
                    for (size_t k = 0; k < ns; ++k) FZ_CHECK(s[k].critical <= 2);
                }
            }
            /* every tree edge in exactly one branch, apart from the twins */
            for (size_t e = 0; e < ne; ++e) FZ_CHECK(cover[e] == (tree[e] ? 1u : 0u));
            free(cover);
        }
    }
    if (last < MDC_STAGE_COMPONENTS) {
        FZ_CHECK(mdc_decomp_face_labels(d) == NULL && mdc_decomp_component_count(d) == 0);
        return;
    }

    /* components */
    {
        const size_t nc = mdc_decomp_component_count(d);
        const uint32_t *lab = mdc_decomp_face_labels(d), *off = NULL;
        const uint32_t *items = mdc_decomp_component_faces(d, &off);
        uint64_t total = 0;
        FZ_CHECK(nc >= 1 && lab && items && off);
        for (size_t i = 0; i < inf; ++i) FZ_CHECK(lab[i] < nc);
        FZ_CHECK(off[0] == 0 && off[nc] == inf);
        for (size_t c = 0; c < nc; ++c) {
            mdc_component_info ci;
            ci.struct_size = sizeof ci;
            FZ_CHECK(mdc_decomp_get_component(d, c, &ci) == MDC_OK);
            FZ_CHECK(off[c + 1] > off[c]); /* no empty component */
            FZ_CHECK(ci.faces == off[c + 1] - off[c]);
            total += ci.faces;
            for (uint32_t k = off[c]; k < off[c + 1]; ++k) {
                const uint32_t f = items[k];
                FZ_CHECK(f < inf && lab[f] == c);
                if (k > off[c]) FZ_CHECK(f > items[k - 1]);
                /* a component lies in one part of the mesh */
                if (nf && ifm[f] != MDC_MESH_NONE) FZ_CHECK(parts[ifm[f]] == ci.part);
            }
            /* the input faces that stand for no kept triangle (degenerate
             * ones touching none) form a component of no part */
            if (ci.part == MDC_MESH_NONE)
                for (uint32_t k = off[c]; k < off[c + 1]; ++k) FZ_CHECK(ifm[items[k]] == MDC_MESH_NONE);
            else
                FZ_CHECK(ci.part < mdc_mesh_part_count(m));
        }
        FZ_CHECK(total == inf);
        FZ_CHECK(mdc_decomp_get_component(d, nc, NULL) == MDC_ERROR_INVALID_ARGUMENT);
    }
}

static fz_shape_cache g_shapes[64]; /* test-process cache, not library state */

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const shapes[] = {"capsule", "step",  "neck",  "bent",  "y",     "dumbbell", "jack",
                                         "jack1",   "jack4", "table", "animal", "hand", "torus",   "genus2"};
    static const uint64_t counts[] = {100, 300, 1000, 2000};
    fz_bytes b = {data, size};
    const uint8_t kind = fz_u8(&b), flags = fz_u8(&b);
    fz_mesh fm;
    fz_soup *soup = NULL;
    mdc_mesh_params mp;
    mdc_decomp_params dp;
    mdc_mesh *m = NULL;
    mdc_decomp *d = (mdc_decomp *)&fm;
    mdc_diag diag;
    mdc_status st;
    progress_log log = {0, -1, 0, 0};
    fz_alloc fa;
    mdc_allocator a;
    const long fail_at = (flags & 0x30) == 0x30 ? (long)fz_u16(&b) : -1;

    memset(&fm, 0, sizeof fm);
    switch (kind % 4) {
    case 0:
    case 1: {
        const char *name = FZ_PICK(&b, shapes);
        /* the shapes made from implicit surfaces take a second and more to
         * make under the sanitizers: one size of each */
        const int slow = strncmp(name, "jack", 4) == 0 || strcmp(name, "table") == 0 ||
                         strcmp(name, "animal") == 0 || strcmp(name, "hand") == 0 || strcmp(name, "genus2") == 0;
        const uint64_t faces = counts[fz_u8(&b) % 4];
        const mdc_shape *sh = fz_shape(g_shapes, sizeof g_shapes / sizeof g_shapes[0], name, slow ? 300 : faces);
        if (!sh || !fz_mesh_from_shape(sh, &fm)) return 0;
        fz_mesh_perturb(&b, &fm);
        break;
    }
    case 2:
        if (!make_tube(&b, &fm)) return 0;
        fz_mesh_perturb(&b, &fm);
        break;
    default:
        soup = fz_soup_view(&b, &fm);
        break;
    }
    if (fm.nf == 0) goto done;

    MDC_MESH_PARAMS_INIT(&mp);
    mp.cleanup = !(flags & 1);
    mp.weld_tolerance = (flags & 2) ? 0.0 : 1e-7;
    st = mdc_mesh_create(fm.pos, MDC_FLOAT64, fm.nv, 0, fm.tri, fm.nf, &mp, &m, &diag);
    if (st != MDC_OK) {
        FZ_CHECK(st == MDC_ERROR_NON_FINITE);
        goto done;
    }

    decomp_params(&b, &dp);
    if (flags & 4) {
        dp.progress = on_progress;
        dp.progress_user = &log;
        if (flags & 8) log.cancel_at = fz_u8(&b);
    }
    a = fz_alloc_make(&fa, fail_at, 0);
    dp.allocator = &a;
    st = mdc_decompose(m, &dp, &d, &diag);
    fz_check_diag(&diag, st);
    fz_check_oom(&fa, st);
    if (!params_valid(&dp)) {
        FZ_CHECK(st == MDC_ERROR_INVALID_ARGUMENT);
    } else if (st == MDC_OK) {
        FZ_CHECK(!log.cancelled);
        check_decomp(m, d, dp.last_stage);
        if (flags & 0x40) {
            /* the same input gives the same labels, bit for bit */
            mdc_decomp *d2 = NULL;
            dp.progress = NULL;
            dp.allocator = NULL;
            FZ_CHECK(mdc_decompose(m, &dp, &d2, NULL) == MDC_OK);
            FZ_CHECK(mdc_decomp_component_count(d2) == mdc_decomp_component_count(d));
            if (mdc_decomp_face_labels(d))
                FZ_CHECK(memcmp(mdc_decomp_face_labels(d), mdc_decomp_face_labels(d2),
                                mdc_mesh_input_face_count(m) * sizeof(uint32_t)) == 0);
            FZ_CHECK(mdc_skeleton_edge_count(d2) == mdc_skeleton_edge_count(d));
            mdc_decomp_free(d2);
        }
        mdc_decomp_free(d);
    } else {
        FZ_CHECK(d == (mdc_decomp *)&fm);
        if (st == MDC_ERROR_CANCELLED) FZ_CHECK(log.cancelled);
        else FZ_CHECK(st == MDC_ERROR_OUT_OF_MEMORY && fail_at >= 0);
    }
    FZ_CHECK(fa.live == 0);
done:
    mdc_mesh_free(m);
    if (soup) free(soup);
    else fz_mesh_free(&fm);
    return 0;
}
