/* Failure paths (issue 7, section 4), over the whole pipeline on a small
 * synthetic shape:
 *  - allocation number N fails, for every N until the run needs no more:
 *    each run returns MDC_ERROR_OUT_OF_MEMORY (or succeeds, when only an
 *    allocation that gives back spare room was refused, and then with the
 *    same result), leaves *out untouched, and leaks nothing;
 *  - the progress callback cancels at call k, for every k: the call
 *    returns MDC_ERROR_CANCELLED at once, creates nothing, leaks nothing.
 * Both for mdc_mesh_create + mdc_decompose, with the defaults and with
 * other settings, and for the file path (read, decompose, write, compare). */
#include "robust_common.h"

/* Not a status of the library: a call that failed but handed out a result
 * or a diagnostic that disagrees with its status. */
#define BROKEN ((mdc_status)1000)

#define UNTOUCHED ((void *)&untouched_marker)
static const int untouched_marker = 0; /* an address no result can have */

typedef struct result {
    size_t nc;
    uint32_t *labels;
    size_t n;
} result;

static void result_free(result *r)
{
    free(r->labels);
    memset(r, 0, sizeof *r);
}

/* One run of create + decompose with allocation `fail_at` refused (-1:
 * none). Returns the status; *allocs gets the allocations made, *live
 * the blocks left after everything was freed; *r the labels on success. */
static mdc_status run_pipeline(const mdc_shape *sh, const mdc_decomp_params *dp_in, long fail_at, long *allocs,
                               long *live, result *r)
{
    test_alloc ta;
    mdc_allocator a = test_alloc_make(&ta, fail_at);
    mdc_mesh_params mp;
    mdc_decomp_params dp = *dp_in;
    mdc_mesh *m = (mdc_mesh *)UNTOUCHED;
    mdc_decomp *d = (mdc_decomp *)UNTOUCHED;
    mdc_diag diag;
    mdc_status st;
    MDC_MESH_PARAMS_INIT(&mp);
    mp.allocator = &a;
    st = mdc_mesh_create(sh->positions, MDC_FLOAT64, sh->vertex_count, 0, sh->triangles, sh->triangle_count, &mp,
                         &m, &diag);
    if (st != MDC_OK) {
        if (m != (mdc_mesh *)UNTOUCHED) st = BROKEN; /* a result on failure */
        goto out;
    }
    dp.allocator = NULL; /* the mesh's */
    st = mdc_decompose(m, &dp, &d, &diag);
    if (st != MDC_OK) {
        if (d != (mdc_decomp *)UNTOUCHED) st = BROKEN;
    } else if (r) {
        r->n = mdc_mesh_input_face_count(m);
        r->nc = mdc_decomp_component_count(d);
        r->labels = (uint32_t *)malloc(r->n * sizeof(uint32_t));
        if (r->labels) memcpy(r->labels, mdc_decomp_face_labels(d), r->n * sizeof(uint32_t));
    }
    if (st == MDC_OK) mdc_decomp_free(d);
    mdc_mesh_free(m);
out:
    *allocs = ta.count;
    *live = ta.live;
    if (st != MDC_OK && st != BROKEN && st != diag.status) st = BROKEN;
    return st;
}

/* Every N: out of memory or success, nothing handed out on failure, no
 * leak. A success must give the same labels: a refused allocation that
 * only gives back room changes nothing, and no stage may fall back to an
 * approximation when memory is short (the sweep's median edge length once
 * did). */
static int alloc_loop(const char *what, const mdc_shape *sh, const mdc_decomp_params *dp)
{
    result want, got;
    long total = 0, live = 0, oom = 0, same = 0;
    memset(&want, 0, sizeof want);
    if (run_pipeline(sh, dp, -1, &total, &live, &want) != MDC_OK || live != 0 || !want.labels) {
        printf("  %s: the run without failures failed\n", what);
        result_free(&want);
        return 0;
    }
    for (long n = 0; n < total; ++n) {
        long allocs = 0;
        mdc_status st;
        memset(&got, 0, sizeof got);
        st = run_pipeline(sh, dp, n, &allocs, &live, &got);
        if (live != 0) {
            printf("  %s: failing allocation %ld of %ld leaks %ld blocks (%s)\n", what, n, total, live,
                   mdc_status_name(st));
            result_free(&got);
            result_free(&want);
            return 0;
        }
        if (st == MDC_ERROR_OUT_OF_MEMORY) {
            ++oom;
        } else if (st == MDC_OK && got.nc == want.nc && memcmp(got.labels, want.labels, want.n * 4) == 0) {
            ++same; /* a refused shrink, harmless */
        } else {
            printf("  %s: failing allocation %ld of %ld gives %s%s\n", what, n, total,
                   st == BROKEN ? "a result or a diag that disagrees" : mdc_status_name(st),
                   st == MDC_OK ? " with other labels" : "");
            result_free(&got);
            result_free(&want);
            return 0;
        }
        result_free(&got);
    }
    printf("  %s: %ld allocations; %ld failures out of memory, %ld harmless\n", what, total, oom, same);
    result_free(&want);
    return oom > 0;
}

static mdc_decomp_params params_default(void)
{
    mdc_decomp_params p;
    MDC_DECOMP_PARAMS_INIT(&p);
    return p;
}

static mdc_decomp_params params_other(void)
{
    mdc_decomp_params p;
    MDC_DECOMP_PARAMS_INIT(&p);
    p.advance = MDC_ADVANCE_FIXED;
    p.measure = MDC_MEASURE_AREA;
    p.smoothing = MDC_SMOOTH_GAUSSIAN;
    p.split_cut_triangles = 1;
    p.min_component_area = 0.05;
    return p;
}

TEST(allocation_failure_every_n)
{
    static const char *const names[] = {"dumbbell", "jack4"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
        mdc_shape *sh = rb_shape(names[i], 300);
        mdc_decomp_params a = params_default(), b = params_other();
        char what[64];
        ASSERT_TRUE(sh != NULL);
        snprintf(what, sizeof what, "%s (%zu faces), defaults", names[i], sh->triangle_count);
        ASSERT_TRUE(alloc_loop(what, sh, &a));
        snprintf(what, sizeof what, "%s, fixed steps, area, split", names[i]);
        ASSERT_TRUE(alloc_loop(what, sh, &b));
        mdc_shape_free(sh);
    }
}


/* The file path: OBJ in memory -> mesh -> decomposition -> OBJ with groups
 * and .seg out -> metrics against the shape's parts, allocation N failing. */
typedef struct grow {
    unsigned char *p;
    size_t n;
} grow;

static int grow_write(void *user, const void *data, size_t n)
{
    grow *g = (grow *)user;
    unsigned char *q = (unsigned char *)realloc(g->p, g->n + n);
    if (!q) return 1;
    memcpy(q + g->n, data, n);
    g->p = q;
    g->n += n;
    return 0;
}

static mdc_status file_pipeline(const grow *obj, const uint32_t *ref, long fail_at, long *allocs, long *live,
                                double *ri)
{
    test_alloc ta;
    mdc_allocator a = test_alloc_make(&ta, fail_at);
    mdc_mesh_params mp;
    mdc_mesh *m = (mdc_mesh *)UNTOUCHED;
    mdc_decomp *d = (mdc_decomp *)UNTOUCHED;
    mdc_status st;
    grow out = {NULL, 0};
    MDC_MESH_PARAMS_INIT(&mp);
    mp.allocator = &a;
    st = mdc_mesh_read_memory(obj->p, obj->n, MDC_FORMAT_AUTO, &mp, &m, NULL);
    if (st != MDC_OK) {
        if (m != (mdc_mesh *)UNTOUCHED) st = BROKEN;
        goto out;
    }
    st = mdc_decompose(m, NULL, &d, NULL);
    if (st != MDC_OK) {
        if (d != (mdc_decomp *)UNTOUCHED) st = BROKEN;
        mdc_mesh_free(m);
        goto out;
    }
    {
        /* the writer takes labels per kept triangle */
        const size_t nf = mdc_mesh_triangle_count(m);
        uint32_t *kl = (uint32_t *)malloc((nf ? nf : 1) * sizeof(uint32_t));
        mdc_seg_metrics sm;
        if (!kl) abort();
        for (size_t t = 0; t < nf; ++t) kl[t] = mdc_decomp_face_labels(d)[mdc_mesh_face_map(m)[t]];
        st = mdc_mesh_write(m, MDC_FORMAT_OBJ, kl, NULL, grow_write, &out, NULL);
        free(kl);
        if (st == MDC_OK) st = mdc_seg_write(mdc_decomp_face_labels(d), mdc_mesh_input_face_count(m), grow_write, &out, NULL);
        if (st == MDC_OK) {
            sm.struct_size = sizeof sm;
            sm.rand_index = -1.0;
            st = mdc_seg_compare(m, mdc_decomp_face_labels(d), ref, &sm, NULL);
            if (st == MDC_OK) *ri = sm.rand_index;
            else if (sm.rand_index != -1.0) st = BROKEN; /* written on failure */
        }
    }
    mdc_decomp_free(d);
    mdc_mesh_free(m);
out:
    free(out.p);
    *allocs = ta.count;
    *live = ta.live;
    return st;
}

TEST(allocation_failure_through_files)
{
    mdc_shape *sh = rb_shape("y", 300);
    mdc_mesh *m = NULL;
    grow obj = {NULL, 0};
    long total = 0, live = 0, oom = 0;
    double want = -1, got;
    ASSERT_TRUE(sh != NULL);
    ASSERT_STATUS(mdc_mesh_create(sh->positions, MDC_FLOAT64, sh->vertex_count, 0, sh->triangles, sh->triangle_count,
                                  NULL, &m, NULL),
                  MDC_OK);
    ASSERT_STATUS(mdc_mesh_write(m, MDC_FORMAT_OBJ, NULL, NULL, grow_write, &obj, NULL), MDC_OK);
    mdc_mesh_free(m);
    ASSERT_STATUS(file_pipeline(&obj, sh->labels, -1, &total, &live, &want), MDC_OK);
    ASSERT_EQ(live, 0);
    for (long n = 0; n < total; ++n) {
        long allocs;
        mdc_status st;
        got = -1;
        st = file_pipeline(&obj, sh->labels, n, &allocs, &live, &got);
        if (live != 0 || !(st == MDC_ERROR_OUT_OF_MEMORY || st == MDC_OK))
            printf("  failing allocation %ld of %ld: %s, %ld blocks left\n", n, total, mdc_status_name(st), live);
        ASSERT_EQ(live, 0);
        ASSERT_TRUE(st == MDC_ERROR_OUT_OF_MEMORY || st == MDC_OK);
        /* a success must give the same result */
        if (st == MDC_OK && got != want)
            printf("  failing allocation %ld of %ld succeeds with Rand index %.17g, not %.17g\n", n, total, got, want);
        ASSERT_TRUE(st != MDC_OK || got == want);
        oom += st == MDC_ERROR_OUT_OF_MEMORY;
    }
    printf("  %ld allocations, %ld failures out of memory (Rand index against the parts %.4f)\n", total, oom, want);
    free(obj.p);
    mdc_shape_free(sh);
}

/* ---- cancellation -------------------------------------------------------------- */

typedef struct canceller {
    long calls;
    long cancel_at;
    long after_cancel; /* calls made after returning nonzero */
    int cancelled;
    double last_fraction;
    mdc_stage last_stage;
} canceller;

static int cancel_cb(void *user, mdc_stage stage, double fraction)
{
    canceller *c = (canceller *)user;
    if (c->cancelled) c->after_cancel++;
    c->last_stage = stage;
    c->last_fraction = fraction;
    if (c->calls++ == c->cancel_at) {
        c->cancelled = 1;
        return 1;
    }
    return 0;
}

static int cancel_loop(const char *what, const mdc_shape *sh, const mdc_decomp_params *dp_in)
{
    test_alloc ta;
    mdc_allocator a = test_alloc_make(&ta, -1);
    mdc_mesh_params mp;
    mdc_mesh *m = NULL;
    mdc_decomp_params dp = *dp_in;
    canceller c;
    long total;
    int ends = 0;
    MDC_MESH_PARAMS_INIT(&mp);
    mp.allocator = &a;
    if (mdc_mesh_create(sh->positions, MDC_FLOAT64, sh->vertex_count, 0, sh->triangles, sh->triangle_count, &mp, &m,
                        NULL) != MDC_OK)
        return 0;
    dp.progress = cancel_cb;
    dp.progress_user = &c;
    {
        /* count the calls */
        mdc_decomp *d = NULL;
        memset(&c, 0, sizeof c);
        c.cancel_at = -1;
        if (mdc_decompose(m, &dp, &d, NULL) != MDC_OK) return 0;
        mdc_decomp_free(d);
        total = c.calls;
    }
    for (long k = 0; k < total; ++k) {
        mdc_decomp *d = (mdc_decomp *)UNTOUCHED;
        mdc_diag diag;
        const long before = ta.live;
        mdc_status st;
        memset(&c, 0, sizeof c);
        c.cancel_at = k;
        st = mdc_decompose(m, &dp, &d, &diag);
        ends += c.last_fraction == 1.0;
        if (st != MDC_ERROR_CANCELLED || d != (mdc_decomp *)UNTOUCHED || ta.live != before || c.after_cancel ||
            diag.status != MDC_ERROR_CANCELLED) {
            printf("  %s: cancel at call %ld of %ld (stage %s, %.3f): %s, %ld calls after, %ld blocks leaked\n",
                   what, k, total, mdc_stage_name(c.last_stage), c.last_fraction, mdc_status_name(st), c.after_cancel,
                   ta.live - before);
            if (st == MDC_OK && d != (mdc_decomp *)UNTOUCHED) mdc_decomp_free(d);
            mdc_mesh_free(m);
            return 0;
        }
    }
    printf("  %s: %ld progress calls, each cancels (%d of them a stage's last report)\n", what, total, ends);
    mdc_mesh_free(m);
    return ta.live == 0 && total > 0;
}

TEST(cancel_at_every_progress_call)
{
    static const char *const names[] = {"dumbbell", "jack4", "hand"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
        mdc_shape *sh = rb_shape(names[i], 300);
        mdc_decomp_params a = params_default(), b = params_other();
        ASSERT_TRUE(sh != NULL);
        ASSERT_TRUE(cancel_loop(names[i], sh, &a));
        ASSERT_TRUE(cancel_loop(names[i], sh, &b));
        mdc_shape_free(sh);
    }
}

int main(int argc, char **argv)
{
    rb_sel_g.argc = argc;
    rb_sel_g.argv = argv;
    RUN_DEFAULT(allocation_failure_every_n);
    RUN_DEFAULT(allocation_failure_through_files);
    RUN_DEFAULT(cancel_at_every_progress_call);
    return TEST_FINISH();
}
