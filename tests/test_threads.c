/* Threads (issue 7, section 4): the library has no global mutable state
 * and a finished handle is immutable, so
 *  - threads decomposing different meshes at once get, bit for bit, what
 *    one thread gets alone;
 *  - threads reading one finished mesh and decomposition at once (labels,
 *    skeleton, tree, branches, components, sweep samples, statistics,
 *    metrics) all read the same;
 *  - a long tube decomposes in a thread with a small stack (no recursion
 *    whose depth grows with the input).
 *  - threads querying the same BVHs at once (collide.h) each get what one
 *    thread gets alone.
 * Built with -DMDC_SANITIZE=thread (clang) in .ci/run, where
 * ThreadSanitizer must report nothing. C11 <threads.h> where the C library
 * has it; the small stack needs POSIX threads (C11 threads cannot size a
 * stack), which this test only uses. */
#include "robust_common.h"

#include "meshdecomp/collide.h"

/* ThreadSanitizer (clang 14, glibc 2.36) intercepts pthread_create but not
 * thrd_create, whose threads then crash on their first instrumented call:
 * under it, POSIX threads are used instead. */
#if defined(__SANITIZE_THREAD__)
#define MDC_TEST_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define MDC_TEST_TSAN 1
#endif
#endif
#if !defined(__STDC_NO_THREADS__) && !defined(MDC_TEST_TSAN)
#include <threads.h>
#define HAVE_C11_THREADS 1
#else
#define HAVE_C11_THREADS 0
#endif
#if defined(__unix__) || defined(__APPLE__)
#include <pthread.h>
#define HAVE_PTHREADS 1
#else
#define HAVE_PTHREADS 0
#endif

/* A portable thread start: C11 when present, else POSIX. */
typedef int (*job_fn)(void *);

typedef struct job_thread {
#if HAVE_C11_THREADS
    thrd_t t;
#elif HAVE_PTHREADS
    pthread_t t;
    job_fn fn;
    void *arg;
    int rc;
#endif
} job_thread;

#if !HAVE_C11_THREADS && HAVE_PTHREADS
static void *posix_start(void *p)
{
    job_thread *j = (job_thread *)p;
    j->rc = j->fn(j->arg);
    return NULL;
}
#endif

static int job_start(job_thread *j, job_fn fn, void *arg)
{
#if HAVE_C11_THREADS
    return thrd_create(&j->t, fn, arg) == thrd_success;
#elif HAVE_PTHREADS
    j->fn = fn;
    j->arg = arg;
    return pthread_create(&j->t, NULL, posix_start, j) == 0;
#else
    (void)j;
    (void)fn;
    (void)arg;
    return 0;
#endif
}

static int job_join(job_thread *j)
{
#if HAVE_C11_THREADS
    int rc = 0;
    return thrd_join(j->t, &rc) == thrd_success ? rc : -1;
#elif HAVE_PTHREADS
    return pthread_join(j->t, NULL) == 0 ? j->rc : -1;
#else
    (void)j;
    return -1;
#endif
}

/* ---- everything a decomposition says, copied out ----------------------------- */

typedef struct snapshot {
    size_t nc, nn, ne, nb, nsamples, ninput;
    uint32_t *labels;
    double *skel_pos;
    uint32_t *skel_edges;
    uint32_t *atl_off, *atl;
    uint8_t *tree;
    mdc_component_info *comps;
    mdc_branch_info *branches;
    mdc_sweep_sample *samples;
} snapshot;

static void *dup_or_die(const void *p, size_t n)
{
    void *q = malloc(n ? n : 1);
    if (!q) abort();
    if (n) memcpy(q, p, n);
    return q;
}

static void snap_take(const mdc_mesh *m, const mdc_decomp *d, snapshot *s)
{
    const uint32_t *off = NULL, *atl;
    memset(s, 0, sizeof *s);
    s->ninput = mdc_mesh_input_face_count(m);
    s->nc = mdc_decomp_component_count(d);
    s->nn = mdc_skeleton_vertex_count(d);
    s->ne = mdc_skeleton_edge_count(d);
    s->nb = mdc_decomp_branch_count(d);
    s->labels = (uint32_t *)dup_or_die(mdc_decomp_face_labels(d), s->ninput * sizeof(uint32_t));
    s->skel_pos = (double *)dup_or_die(mdc_skeleton_positions(d), 3 * s->nn * sizeof(double));
    s->skel_edges = (uint32_t *)dup_or_die(mdc_skeleton_edges(d), 2 * s->ne * sizeof(uint32_t));
    atl = mdc_skeleton_atl(d, &off);
    s->atl_off = (uint32_t *)dup_or_die(off, (s->ne + 1) * sizeof(uint32_t));
    s->atl = (uint32_t *)dup_or_die(atl, off[s->ne] * sizeof(uint32_t));
    s->tree = (uint8_t *)dup_or_die(mdc_skeleton_tree_edges(d), s->ne);
    s->comps = (mdc_component_info *)calloc(s->nc + 1, sizeof *s->comps);
    s->branches = (mdc_branch_info *)calloc(s->nb + 1, sizeof *s->branches);
    if (!s->comps || !s->branches) abort();
    for (size_t c = 0; c < s->nc; ++c) {
        s->comps[c].struct_size = sizeof s->comps[c];
        mdc_decomp_get_component(d, c, &s->comps[c]);
    }
    for (size_t b = 0; b < s->nb; ++b) {
        size_t n = 0;
        const mdc_sweep_sample *smp = mdc_decomp_sweep_samples(d, b, &n);
        s->branches[b].struct_size = sizeof s->branches[b];
        mdc_decomp_get_branch(d, b, &s->branches[b]);
        s->samples = (mdc_sweep_sample *)realloc(s->samples, (s->nsamples + n + 1) * sizeof *s->samples);
        if (!s->samples) abort();
        if (n) memcpy(s->samples + s->nsamples, smp, n * sizeof *smp);
        s->nsamples += n;
    }
}

static void snap_free(snapshot *s)
{
    free(s->labels);
    free(s->skel_pos);
    free(s->skel_edges);
    free(s->atl_off);
    free(s->atl);
    free(s->tree);
    free(s->comps);
    free(s->branches);
    free(s->samples);
    memset(s, 0, sizeof *s);
}

/* Bit for bit (doubles compared as bytes). */
static int snap_equal(const snapshot *a, const snapshot *b)
{
    return a->nc == b->nc && a->nn == b->nn && a->ne == b->ne && a->nb == b->nb && a->nsamples == b->nsamples &&
           a->ninput == b->ninput && memcmp(a->labels, b->labels, a->ninput * sizeof(uint32_t)) == 0 &&
           memcmp(a->skel_pos, b->skel_pos, 3 * a->nn * sizeof(double)) == 0 &&
           memcmp(a->skel_edges, b->skel_edges, 2 * a->ne * sizeof(uint32_t)) == 0 &&
           memcmp(a->atl_off, b->atl_off, (a->ne + 1) * sizeof(uint32_t)) == 0 &&
           memcmp(a->atl, b->atl, a->atl_off[a->ne] * sizeof(uint32_t)) == 0 &&
           memcmp(a->tree, b->tree, a->ne) == 0 &&
           memcmp(a->comps, b->comps, a->nc * sizeof *a->comps) == 0 &&
           memcmp(a->branches, b->branches, a->nb * sizeof *a->branches) == 0 &&
           memcmp(a->samples, b->samples, a->nsamples * sizeof *a->samples) == 0;
}

/* ---- several decompositions at once ------------------------------------------ */

typedef struct decomp_job {
    const mdc_shape *shape;
    int rounds;
    snapshot want; /* made by one thread alone, before */
    int ok;
} decomp_job;

static int decompose_shape(const mdc_shape *sh, snapshot *out)
{
    mdc_mesh *m = NULL;
    mdc_decomp *d = NULL;
    if (mdc_mesh_create(sh->positions, MDC_FLOAT64, sh->vertex_count, 0, sh->triangles, sh->triangle_count, NULL, &m,
                        NULL) != MDC_OK)
        return 0;
    if (mdc_decompose(m, NULL, &d, NULL) != MDC_OK) {
        mdc_mesh_free(m);
        return 0;
    }
    snap_take(m, d, out);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    return 1;
}

static int decomp_worker(void *arg)
{
    decomp_job *j = (decomp_job *)arg;
    j->ok = 1;
    for (int r = 0; r < j->rounds; ++r) {
        snapshot got;
        if (!decompose_shape(j->shape, &got)) {
            j->ok = 0;
            break;
        }
        if (!snap_equal(&got, &j->want)) j->ok = 0;
        snap_free(&got);
    }
    return 0;
}

TEST(threads_decompose_different_meshes_at_once)
{
    static const char *const names[] = {"hand", "jack4", "dumbbell", "y"};
    enum { N = sizeof names / sizeof names[0] };
    mdc_shape *shapes[N];
    decomp_job jobs[N];
    job_thread th[N];
    for (int i = 0; i < N; ++i) {
        shapes[i] = rb_shape(names[i], 2000);
        ASSERT_TRUE(shapes[i] != NULL);
        memset(&jobs[i], 0, sizeof jobs[i]);
        jobs[i].shape = shapes[i];
        jobs[i].rounds = 3;
        ASSERT_TRUE(decompose_shape(shapes[i], &jobs[i].want));
    }
    for (int i = 0; i < N; ++i) ASSERT_TRUE(job_start(&th[i], decomp_worker, &jobs[i]));
    for (int i = 0; i < N; ++i) ASSERT_EQ(job_join(&th[i]), 0);
    for (int i = 0; i < N; ++i) {
        if (!jobs[i].ok) printf("  %s: a thread got another result\n", names[i]);
        ASSERT_TRUE(jobs[i].ok);
        snap_free(&jobs[i].want);
        mdc_shape_free(shapes[i]);
    }
}

/* ---- one finished handle, many readers ---------------------------------------- */

typedef struct read_job {
    const mdc_mesh *m;
    const mdc_decomp *d;
    const snapshot *want;
    const uint32_t *ref; /* ground truth for the metrics */
    mdc_seg_metrics want_metrics;
    int rounds;
    int ok;
} read_job;

static int read_worker(void *arg)
{
    read_job *j = (read_job *)arg;
    j->ok = 1;
    for (int r = 0; r < j->rounds; ++r) {
        snapshot got;
        mdc_mesh_stats st;
        mdc_seg_metrics sm;
        snap_take(j->m, j->d, &got);
        if (!snap_equal(&got, j->want)) j->ok = 0;
        snap_free(&got);
        st.struct_size = sizeof st;
        if (mdc_mesh_get_stats(j->m, &st) != MDC_OK || st.faces != mdc_mesh_triangle_count(j->m)) j->ok = 0;
        for (size_t p = 0; p < mdc_mesh_part_count(j->m); ++p) {
            mdc_part_info pi;
            pi.struct_size = sizeof pi;
            if (mdc_mesh_get_part_info(j->m, p, &pi) != MDC_OK) j->ok = 0;
        }
        /* the metrics allocate through the mesh's allocator and read it */
        sm.struct_size = sizeof sm;
        if (mdc_seg_compare(j->m, mdc_decomp_face_labels(j->d), j->ref, &sm, NULL) != MDC_OK ||
            memcmp(&sm, &j->want_metrics, sizeof sm) != 0)
            j->ok = 0;
    }
    return 0;
}

TEST(threads_read_one_finished_handle)
{
    enum { N = 4 };
    mdc_shape *sh = rb_shape("hand", 2000);
    mdc_mesh *m = NULL;
    mdc_decomp *d = NULL;
    snapshot want;
    read_job jobs[N];
    job_thread th[N];
    mdc_seg_metrics sm;
    ASSERT_TRUE(sh != NULL);
    ASSERT_STATUS(mdc_mesh_create(sh->positions, MDC_FLOAT64, sh->vertex_count, 0, sh->triangles, sh->triangle_count,
                                  NULL, &m, NULL),
                  MDC_OK);
    ASSERT_STATUS(mdc_decompose(m, NULL, &d, NULL), MDC_OK);
    snap_take(m, d, &want);
    sm.struct_size = sizeof sm;
    ASSERT_STATUS(mdc_seg_compare(m, mdc_decomp_face_labels(d), sh->labels, &sm, NULL), MDC_OK);
    for (int i = 0; i < N; ++i) {
        jobs[i].m = m;
        jobs[i].d = d;
        jobs[i].want = &want;
        jobs[i].ref = sh->labels;
        jobs[i].want_metrics = sm;
        jobs[i].rounds = 20;
        jobs[i].ok = 0;
    }
    for (int i = 0; i < N; ++i) ASSERT_TRUE(job_start(&th[i], read_worker, &jobs[i]));
    for (int i = 0; i < N; ++i) ASSERT_EQ(job_join(&th[i]), 0);
    for (int i = 0; i < N; ++i) ASSERT_TRUE(jobs[i].ok);
    snap_free(&want);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    mdc_shape_free(sh);
}

/* ---- collision queries on shared BVHs ------------------------------------------- */

enum { BVH_QUERIES = 24 };

typedef struct bvh_job {
    const mdc_bvh *h[2];
    const double (*x)[12];
    const size_t (*want)[2];
    int ok;
} bvh_job;

/* Query q places the two copies at x[2q] and x[2q+1]. */
static void bvh_placements(double (*x)[12])
{
    for (int q = 0; q < 2 * BVH_QUERIES; ++q) {
        double a = 0.37 * q, c = cos(a), s = sin(a);
        double r[12] = {c, -s, 0, 0.02 * (q % 7), s, c, 0, 0.015 * (q % 5), 0, 0, 1, 0.01 * (q % 3)};
        memcpy(x[q], r, sizeof r);
    }
}

static int bvh_worker(void *arg)
{
    bvh_job *j = (bvh_job *)arg;
    mdc_bvh_result *r = NULL;
    j->ok = mdc_bvh_result_create(NULL, &r) == MDC_OK;
    for (int round = 0; round < 3 && j->ok; ++round)
        for (int q = 0; q < BVH_QUERIES; ++q)
            for (int k = 0; k < 2; ++k) {
                size_t n = 0;
                if (mdc_bvh_collide(j->h[k], j->x[2 * q], j->h[k], j->x[2 * q + 1], MDC_COLLIDE_ALL, r, NULL) !=
                    MDC_OK)
                    j->ok = 0;
                mdc_bvh_result_contacts(r, &n);
                if (n != j->want[q][k]) j->ok = 0;
            }
    mdc_bvh_result_free(r);
    return 0;
}

TEST(threads_query_shared_bvhs)
{
    enum { N = 4 };
    mdc_shape *sh = rb_shape("hand", 2000);
    mdc_mesh *m = NULL;
    mdc_decomp *d = NULL;
    mdc_bvh *h[2] = {NULL, NULL};
    mdc_bvh_params bp;
    mdc_bvh_result *r = NULL;
    double x[2 * BVH_QUERIES][12];
    size_t want[BVH_QUERIES][2], hits = 0;
    bvh_job jobs[N];
    job_thread th[N];
    ASSERT_TRUE(sh != NULL);
    ASSERT_STATUS(mdc_mesh_create(sh->positions, MDC_FLOAT64, sh->vertex_count, 0, sh->triangles, sh->triangle_count,
                                  NULL, &m, NULL),
                  MDC_OK);
    ASSERT_STATUS(mdc_decompose(m, NULL, &d, NULL), MDC_OK);
    MDC_BVH_PARAMS_INIT(&bp);
    bp.top = MDC_BVH_COMPONENTS;
    ASSERT_STATUS(mdc_bvh_build(m, d, &bp, &h[0], NULL), MDC_OK);
    MDC_BVH_PARAMS_INIT(&bp);
    bp.kind = MDC_BV_KDOP18;
    ASSERT_STATUS(mdc_bvh_build(m, NULL, &bp, &h[1], NULL), MDC_OK);
    bvh_placements(x);
    ASSERT_STATUS(mdc_bvh_result_create(NULL, &r), MDC_OK);
    for (int q = 0; q < BVH_QUERIES; ++q)
        for (int k = 0; k < 2; ++k) {
            ASSERT_STATUS(mdc_bvh_collide(h[k], x[2 * q], h[k], x[2 * q + 1], MDC_COLLIDE_ALL, r, NULL), MDC_OK);
            mdc_bvh_result_contacts(r, &want[q][k]);
            hits += want[q][k] ? 1 : 0;
        }
    mdc_bvh_result_free(r);
    ASSERT_GE(hits, 4);
    for (int i = 0; i < N; ++i) {
        jobs[i].h[0] = h[0];
        jobs[i].h[1] = h[1];
        jobs[i].x = (const double(*)[12])x;
        jobs[i].want = (const size_t(*)[2])want;
        jobs[i].ok = 0;
    }
    for (int i = 0; i < N; ++i) ASSERT_TRUE(job_start(&th[i], bvh_worker, &jobs[i]));
    for (int i = 0; i < N; ++i) ASSERT_EQ(job_join(&th[i]), 0);
    for (int i = 0; i < N; ++i) ASSERT_TRUE(jobs[i].ok);
    mdc_bvh_free(h[0]);
    mdc_bvh_free(h[1]);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    mdc_shape_free(sh);
}

/* ---- a long input on a small stack ---------------------------------------------- */

#if HAVE_PTHREADS
typedef struct deep_job {
    const rb_soup *s;
    mdc_status st;
    size_t nc, nn;
} deep_job;

static void *deep_worker(void *arg)
{
    deep_job *j = (deep_job *)arg;
    mdc_mesh *m = NULL;
    mdc_decomp *d = NULL;
    j->st = mdc_mesh_create(j->s->v, MDC_FLOAT64, j->s->nv, 0, j->s->t, j->s->nf, NULL, &m, NULL);
    if (j->st == MDC_OK) j->st = mdc_decompose(m, NULL, &d, NULL);
    j->nc = mdc_decomp_component_count(d);
    j->nn = mdc_skeleton_vertex_count(d);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    return NULL;
}
#endif

/* A tube of 30000 rings of 6 (360k triangles, a skeleton of thousands of
 * nodes along one path), decomposed on a 128 KiB stack: a traversal that
 * recursed once per node, edge or triangle would need far more. */
TEST(long_tube_on_a_small_stack)
{
#if HAVE_PTHREADS
    enum { RINGS = 30000, SEG = 6 };
    rb_soup s;
    pthread_attr_t attr;
    pthread_t t;
    deep_job j;
    memset(&s, 0, sizeof s);
    for (int r = 0; r < RINGS; ++r)
        for (int k = 0; k < SEG; ++k) {
            const double a = 6.283185307179586 * k / SEG, rad = 1.0 + 0.3 * sin(r * 0.05);
            rb_vert(&s, r * 0.5, rad * cos(a), rad * sin(a));
        }
    rb_vert(&s, -0.5, 0, 0);
    rb_vert(&s, RINGS * 0.5, 0, 0);
    for (uint32_t r = 0; r + 1 < RINGS; ++r)
        for (uint32_t k = 0; k < SEG; ++k) {
            const uint32_t a = r * SEG + k, c = r * SEG + (k + 1) % SEG;
            rb_tri(&s, a, c, c + SEG);
            rb_tri(&s, a, c + SEG, a + SEG);
        }
    for (uint32_t k = 0; k < SEG; ++k) {
        rb_tri(&s, RINGS * SEG, (k + 1) % SEG, k);
        rb_tri(&s, RINGS * SEG + 1, (RINGS - 1) * SEG + k, (RINGS - 1) * SEG + (k + 1) % SEG);
    }
    memset(&j, 0, sizeof j);
    j.s = &s;
    ASSERT_EQ(pthread_attr_init(&attr), 0);
    ASSERT_EQ(pthread_attr_setstacksize(&attr, 128 * 1024), 0);
    ASSERT_EQ(pthread_create(&t, &attr, deep_worker, &j), 0);
    ASSERT_EQ(pthread_join(t, NULL), 0);
    pthread_attr_destroy(&attr);
    printf("  %zu triangles: %s, %zu skeleton nodes, %zu components\n", s.nf, mdc_status_name(j.st), j.nn, j.nc);
    ASSERT_STATUS(j.st, MDC_OK);
    ASSERT_GE(j.nc, 1);
    rb_soup_free(&s);
#else
    printf("  skip: no POSIX threads to size a stack\n");
#endif
}

int main(int argc, char **argv)
{
    rb_sel_g.argc = argc;
    rb_sel_g.argv = argv;
#if !HAVE_C11_THREADS && !HAVE_PTHREADS
    printf("skip: no threads\n");
    return 77;
#endif
    RUN_DEFAULT(threads_decompose_different_meshes_at_once);
    RUN_DEFAULT(threads_read_one_finished_handle);
    RUN_DEFAULT(threads_query_shared_bvhs);
    RUN_DEFAULT(long_tube_on_a_small_stack);
    return TEST_FINISH();
}
