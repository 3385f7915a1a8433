/* The contraction's edge queue (src/contract.c: the buckets' entries with
 * their stale ones, the sorted run, the lazy heap), driven directly: under
 * random updates, removals and pops, every pop must be the live edge of
 * least key, which a plain scan over all edges finds; an edge that left a
 * bucket and came back, or was pushed on the heap twice, must not come out
 * twice. The skeleton tests see the queue only
 * through its results; this test sees its order. It also runs whole
 * contractions with no room for the corner arena to grow, so that its
 * compaction (on every mesh) and growth (on all but one here), which the
 * library's room makes rare, run, and checks that the skeleton comes out
 * bit for bit the same.
 *
 * The file includes contract.c to reach its static functions; it then
 * defines mdc__contract itself, so the library's copy is not linked. */
#include "contract.c"

#include "bench/bench_stage.h"
#include "meshdecomp/meshdecomp_experimental.h"

#include "test.h"

#include <stdio.h>
#include <stdlib.h>

typedef struct qfix {
    mdc__alloc al;
    cstate s;
    uint8_t *live;
} qfix;

static uint64_t next_rand(uint64_t *x)
{
    *x ^= *x << 13;
    *x ^= *x >> 7;
    *x ^= *x << 17;
    return *x;
}

/* Edge e joins slots 2e and 2e+1; slot 2e+1 sits at distance len along x. */
static void set_length(cstate *s, uint32_t e, double len)
{
    s->P[2 * (size_t)e + 1].pos[0] = s->P[2 * (size_t)e].pos[0] + len;
}

/* A length: mode 0 spreads over four octaves (a few edges per bucket,
 * sorted by insertion); mode 1 repeats 16 close values per octave exactly
 * (ties, which break by id, in buckets large enough for the radix sort);
 * mode 2 packs distinct lengths into a few buckets (radix sort on length
 * bytes and id bytes); mode 3 spreads over 2^-40 to 2^8, past both ends
 * of the buckets that MODE3_LMAX gives (shorter keys are in the heap from
 * the start, longer ones clamped). */
#define MODE3_LMAX 4.0f
static double pick_length(uint64_t *x, int mode)
{
    uint64_t r = next_rand(x);
    double base = (double)(1u << (r % 4));
    if (mode == 3) return ldexp(1.0 + (double)((r >> 8) % 1000003) / 1000003.0, (int)(r % 48) - 40);
    if (mode == 1) return base * (1.0 + (double)((r >> 8) % 16) / 4096.0);
    if (mode == 2) return 1.0 + 0.01 * (double)((r >> 8) % 1000003) / 1000003.0;
    return base * (1.0 + (double)((r >> 8) % 1000003) / 1000003.0);
}

static int fix_init(qfix *f, uint32_t ne, uint64_t *x, int mode)
{
    cstate *s = &f->s;
    memset(f, 0, sizeof *f);
    if (!mdc__alloc_init(&f->al, NULL)) return 0;
    s->al = &f->al;
    s->ne = ne;
    s->nv = 2 * (size_t)ne;
    s->P = (vhot *)calloc(s->nv, sizeof(vhot));
    s->E = (cedge *)calloc(ne, sizeof(cedge));
    s->V = (vrec *)calloc(s->nv, sizeof(vrec)); /* no corners: the pipeline reads them */
    s->pool = (uint32_t *)calloc(16, sizeof(uint32_t));
    s->T = (ctri *)calloc(1, sizeof(ctri));
    s->q.bk = (qbucket *)malloc(NBUCKET * sizeof(qbucket));
    f->live = (uint8_t *)calloc(ne, 1);
    if (!s->P || !s->E || !s->V || !s->pool || !s->T || !s->q.bk || !f->live) return 0;
    /* buckets from 2^-16 up to 2^16, where modes 0 to 2 start;
     * a length that grows past the last bucket is clamped to it (and ties
     * there, by id) */
    q_init(s, mode == 3 ? MODE3_LMAX : 65536.0f);
    for (uint32_t e = 0; e < ne; ++e) {
        set_length(s, e, pick_length(x, mode)); /* slot 2e stays at the origin */
        s->E[e].v[0] = 2 * e;
        s->E[e].v[1] = 2 * e + 1;
        s->E[e].ls = 1; /* live */
        f->live[e] = 1;
        if (!q_place(s, edge_key(s, e))) return 0;
    }
    return 1;
}

static void fix_free(qfix *f)
{
    free(f->s.P);
    free(f->s.E);
    free(f->s.V);
    free(f->s.pool);
    free(f->s.T);
    free(f->s.q.bk);
    free(f->live);
    mdc__free(&f->al, f->s.q.chunk);
    mdc__free(&f->al, f->s.q.key);
    mdc__free(&f->al, f->s.q.run);
    mdc__free(&f->al, f->s.q.tmp);
}

/* Pops until empty; after each pop, changes a few live edges (longer,
 * shorter, below the least key, unchanged) or removes one. Returns the
 * number of pops, or -1 at the first pop that is not the least live key
 * (*bad gets the pop's index). */
static long drain(qfix *f, uint64_t *x, int mode, long *bad)
{
    cstate *s = &f->s;
    long pops = 0;
    for (;;) {
        int oom = 0;
        uint64_t best = UINT64_MAX;
        uint32_t e;
        for (uint32_t i = 0; i < s->ne; ++i)
            if (f->live[i]) {
                uint64_t k = edge_key(s, i);
                if (k < best) best = k;
            }
        e = q_pop(s, &oom);
        if (oom) return -1;
        if (e == NONE) return best == UINT64_MAX ? pops : (*bad = pops, -1);
        if (best == UINT64_MAX || e != (uint32_t)best) {
            *bad = pops;
            return -1;
        }
        f->live[e] = 0;
        ++pops;
        prefetch_ahead(s); /* reads the run's records */
        for (int j = 0; j < 4; ++j) {
            uint32_t g = (uint32_t)(next_rand(x) % s->ne);
            uint64_t r = next_rand(x) % 16;
            double len = s->P[2 * (size_t)g + 1].pos[0] - s->P[2 * (size_t)g].pos[0];
            if (!f->live[g]) continue;
            if (r == 0) {
                /* as the library takes an edge out: by its state */
                SET_STATE(s->E[g], EDGE_MERGED);
                f->live[g] = 0;
                continue;
            }
            if (r < 8) len *= 1.0 + (double)(next_rand(x) % 97) / 256.0; /* longer */
            else if (r < 13) len *= 1.0 - (double)(next_rand(x) % 97) / 256.0; /* shorter */
            else if (r < 15) len = pick_length(x, mode) / 64.0; /* below everything */
            /* r == 15: unchanged */
            set_length(s, g, len);
            if (!q_update(s, edge_key(s, g))) return -1;
        }
    }
}

static void run_case(uint32_t ne, uint64_t seed, int mode)
{
    qfix f;
    uint64_t x = seed;
    long bad = -1, pops;
    if (!fix_init(&f, ne, &x, mode)) {
        fix_free(&f);
        TEST_FAIL_AT_("setup failed (out of memory)");
        return;
    }
    if (mode == 3 && ne >= 300) {
        /* the case is what it says: keys below the first bucket, in the
         * heap before any pop, and lengths clamped to the last bucket's */
        uint32_t clamped = 0, lbits;
        const float lmax = MODE3_LMAX;
        memcpy(&lbits, &lmax, sizeof lbits);
        for (uint32_t e = 0; e < ne; ++e) clamped += (uint32_t)(edge_key(&f.s, e) >> 32) == lbits;
        if (f.s.q.size == 0 || clamped == 0) {
            fix_free(&f);
            TEST_FAIL_AT_("%u edges: %zu keys in the heap, %u clamped", ne, f.s.q.size, clamped);
            return;
        }
    }
    pops = drain(&f, &x, mode, &bad);
    fix_free(&f);
    if (pops < 0) {
        TEST_FAIL_AT_("%u edges, seed %llu, mode %d: pop %ld is not the least live key", ne,
                      (unsigned long long)seed, mode, bad);
        return;
    }
    if (pops < 1) TEST_FAIL_AT_("%u edges: no pops", ne);
}

/* Small buckets (insertion sort), large ones (radix sort), distinct
 * lengths, exact ties and lengths past both ends of the buckets
 * (pick_length's modes). */
TEST(pops_come_in_key_order)
{
    static const uint32_t sizes[] = {1, 7, 40, 300, 3000};
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; ++i)
        for (int mode = 0; mode < 4; ++mode) {
            run_case(sizes[i], 0x9e3779b97f4a7c15ULL + i * 7919 + (uint64_t)mode, mode);
            if (mdc_test_g.current_failed) return;
        }
}

/* Every edge of one length: one bucket, whose radix sort skips every
 * length byte and orders by id alone. */
TEST(one_length_orders_by_id)
{
    qfix f;
    uint64_t x = 12345;
    uint32_t prev = 0;
    int first = 1, oom = 0;
    ASSERT_TRUE(fix_init(&f, 2000, &x, 1));
    for (uint32_t e = 0; e < f.s.ne; ++e) {
        set_length(&f.s, e, 1.5);
        ASSERT_TRUE(q_update(&f.s, edge_key(&f.s, e)));
    }
    for (;;) {
        uint32_t e = q_pop(&f.s, &oom);
        if (e == NONE) break;
        if (!first && e <= prev) {
            fix_free(&f);
            TEST_FAIL_AT_("edge %u popped after %u", e, prev);
            return;
        }
        prev = e;
        first = 0;
    }
    fix_free(&f);
    ASSERT_EQ(oom, 0);
    ASSERT_EQ(prev, 1999);
}

/* Runs the contraction of m with the library's arena room and with none;
 * the two skeletons must be equal bit for bit, and the second must have
 * compacted its arena (*grows counts the times it also had to grow).
 * Returns 0 after reporting a failure. */
static int same_without_room(const char *what, const mdc_mesh *m, size_t *grows)
{
    mdc__alloc al;
    mdc__skel a, b;
    double *q = bench_stage_positions(m);
    int ok = 0;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    if (!q || !mdc__alloc_init(&al, NULL)) goto done;
    if (contract_run(&al, m, q, NULL, &a, NULL, 4) != MDC_OK || contract_run(&al, m, q, NULL, &b, NULL, 0) != MDC_OK) {
        TEST_FAIL_AT_("%s: contraction failed", what);
        goto done;
    }
    if (b.arena_compactions == 0) {
        TEST_FAIL_AT_("%s: with no room, the arena was never compacted", what);
        goto done;
    }
    *grows += b.arena_grows;
    if (a.nn != b.nn || a.ne != b.ne || a.nskel != b.nskel || a.contractions != b.contractions ||
        memcmp(a.npos, b.npos, a.nn * 3 * sizeof(double)) != 0 ||
        memcmp(a.npart, b.npart, a.nn * sizeof(uint32_t)) != 0 ||
        memcmp(a.ev, b.ev, a.ne * 2 * sizeof(uint32_t)) != 0 ||
        memcmp(a.atl_off, b.atl_off, (a.ne + 1) * sizeof(uint32_t)) != 0 ||
        memcmp(a.atl, b.atl, a.atl_off[a.ne] * sizeof(uint32_t)) != 0 ||
        memcmp(a.tri_edge, b.tri_edge, m->nf * sizeof(uint32_t)) != 0 ||
        memcmp(a.atl_area, b.atl_area, a.ne * sizeof(double)) != 0) {
        TEST_FAIL_AT_("%s: the skeleton depends on the arena's room (%zu grows)", what, b.arena_grows);
        goto done;
    }
    ok = 1;
done:
    mdc__skel_free(&al, &a);
    mdc__skel_free(&al, &b);
    free(q);
    return ok;
}

/* Synthetic shapes and the meshes in data/. */
TEST(arena_room_changes_nothing)
{
    static const char *shapes[] = {"capsule", "jack6", "table", "animal", "hand", "torus", "genus2"};
    static const char *files[] = {"cow.obj", "hand.obj", "elephant.obj", "fandisk.obj", "cactus.obj"};
    char path[1024];
    size_t grows = 0;
    for (size_t i = 0; i < sizeof shapes / sizeof shapes[0]; ++i) {
        mdc_shape_params sp;
        mdc_shape *sh = NULL;
        mdc_mesh *m = NULL;
        MDC_SHAPE_PARAMS_INIT(&sp);
        sp.target_faces = 6000;
        ASSERT_EQ(mdc_shape_generate(shapes[i], &sp, &sh, NULL), MDC_OK);
        if (mdc_mesh_create(sh->positions, MDC_FLOAT64, sh->vertex_count, 3 * sizeof(double), sh->triangles,
                            sh->triangle_count, NULL, &m, NULL) != MDC_OK) {
            mdc_shape_free(sh);
            TEST_FAIL_AT_("%s: mesh not made", shapes[i]);
            return;
        }
        mdc_shape_free(sh);
        if (!same_without_room(shapes[i], m, &grows)) {
            mdc_mesh_free(m);
            return;
        }
        mdc_mesh_free(m);
    }
    for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) {
        mdc_mesh *m = NULL;
        snprintf(path, sizeof path, "%s/%s", MDC_TEST_DATA_DIR, files[i]);
        ASSERT_EQ(mdc_mesh_read_file(path, MDC_FORMAT_AUTO, NULL, &m, NULL), MDC_OK);
        if (!same_without_room(files[i], m, &grows)) {
            mdc_mesh_free(m);
            return;
        }
        mdc_mesh_free(m);
    }
    /* compaction alone makes room on some meshes; growth must run on some */
    ASSERT_TRUE(grows > 0);
}

/* A mesh above the stage's limit fails before anything is read or
 * allocated: the mesh record claims the triangles, and holds no arrays. */
TEST(too_many_triangles_is_refused)
{
    mdc_mesh m;
    mdc__alloc al;
    mdc__skel r;
    mdc_diag d;
    memset(&m, 0, sizeof m);
    memset(&r, 0, sizeof r);
    ASSERT_TRUE(mdc__alloc_init(&al, NULL));
    m.nf = (size_t)LIVE_MASK + 1;
    ASSERT_EQ(contract_run(&al, &m, NULL, NULL, &r, &d, 4), MDC_ERROR_LIMIT_EXCEEDED);
    ASSERT_EQ(d.status, MDC_ERROR_LIMIT_EXCEEDED);
    ASSERT_TRUE(strstr(d.message, "536870911") != NULL);
    m.nf = 0; /* the limit itself is fine: an empty mesh contracts */
    ASSERT_EQ(contract_run(&al, &m, NULL, NULL, &r, &d, 4), MDC_OK);
    mdc__skel_free(&al, &r);
}

int main(void)
{
    RUN(pops_come_in_key_order);
    RUN(one_length_orders_by_id);
    RUN(arena_room_changes_nothing);
    RUN(too_many_triangles_is_refused);
    return TEST_FINISH();
}
