/* Synthetic shapes: every shape closed, manifold, outward, of the genus and
 * part count it claims, near the face count asked, well shaped, labelled in
 * connected regions; determinism, seeded poses and jitter, parameter
 * errors, allocation failure, and the stages driven directly. */
#include "meshdecomp/meshdecomp.h"
#include "meshdecomp/meshdecomp_experimental.h"
#include "shapes.h"
#include "test.h"

/* ---- helpers --------------------------------------------------------------- */

static mdc_shape *gen(const char *name, uint64_t faces, uint64_t seed, double jitter)
{
    mdc_shape_params p;
    mdc_shape *s = NULL;
    mdc_diag d;
    MDC_SHAPE_PARAMS_INIT(&p);
    p.target_faces = faces;
    p.seed = seed;
    p.jitter = jitter;
    if (mdc_shape_generate(name, &p, &s, &d) != MDC_OK) {
        printf("  generate %s: %s\n", name, d.message);
        return NULL;
    }
    return s;
}

static double signed_volume(const mdc_shape *s)
{
    double v = 0.0;
    for (size_t f = 0; f < s->triangle_count; ++f) {
        const double *a = s->positions + 3 * s->triangles[3 * f],
                     *b = s->positions + 3 * s->triangles[3 * f + 1],
                     *c = s->positions + 3 * s->triangles[3 * f + 2];
        v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
              a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
    }
    return v;
}

static double len3(const double *a, const double *b)
{
    double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
    return sqrt(x * x + y * y + z * z);
}

typedef struct quality {
    double min_angle;   /* degrees */
    double edge_cv;     /* standard deviation / mean of edge lengths */
    size_t folds;       /* edges whose two faces turn by more than 107 degrees */
} quality;

static void face_normal(const double *pos, const uint32_t *t, double *n)
{
    const double *a = pos + 3 * t[0], *b = pos + 3 * t[1], *c = pos + 3 * t[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]}, l;
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
    l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; ++k) n[k] /= l;
}

static quality measure(const mdc_shape *s, const mdc_mesh *m)
{
    quality q = {180.0, 0.0, 0};
    double sum = 0.0, sq = 0.0, n = 0.0;
    const uint32_t *off, *et = mdc_mesh_edge_triangles(m, &off);
    for (size_t f = 0; f < s->triangle_count; ++f) {
        const uint32_t *t = s->triangles + 3 * f;
        double L[3];
        for (int k = 0; k < 3; ++k) {
            L[k] = len3(s->positions + 3 * t[k], s->positions + 3 * t[(k + 1) % 3]);
            sum += L[k];
            sq += L[k] * L[k];
            n += 1.0;
        }
        for (int k = 0; k < 3; ++k) {
            double a = L[k], b = L[(k + 1) % 3], c = L[(k + 2) % 3];
            double cs = (a * a + b * b - c * c) / (2.0 * a * b);
            double ang = acos(cs > 1.0 ? 1.0 : cs < -1.0 ? -1.0 : cs) * 57.29577951308232;
            if (ang < q.min_angle) q.min_angle = ang;
        }
    }
    q.edge_cv = sqrt(sq / n - (sum / n) * (sum / n)) / (sum / n);
    for (size_t e = 0; e < mdc_mesh_edge_count(m); ++e) {
        double n0[3], n1[3];
        if (off[e + 1] - off[e] != 2) continue;
        face_normal(mdc_mesh_positions(m), mdc_mesh_triangles(m) + 3 * et[off[e]], n0);
        face_normal(mdc_mesh_positions(m), mdc_mesh_triangles(m) + 3 * et[off[e] + 1], n1);
        if (n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2] < -0.3) q.folds++;
    }
    return q;
}

/* Number of edge-connected regions of each label, summed. */
static size_t label_regions(const mdc_shape *s, const mdc_mesh *m)
{
    const uint32_t *off, *et = mdc_mesh_edge_triangles(m, &off), *te = mdc_mesh_triangle_edges(m);
    size_t nf = s->triangle_count, regions = 0;
    uint32_t *seen = (uint32_t *)calloc(nf, sizeof(uint32_t)), *stack = (uint32_t *)malloc(nf * 4);
    for (size_t f = 0; f < nf; ++f) {
        size_t top = 0;
        if (seen[f]) continue;
        ++regions;
        seen[f] = 1;
        stack[top++] = (uint32_t)f;
        while (top) {
            uint32_t x = stack[--top];
            for (int k = 0; k < 3; ++k) {
                uint32_t e = te[3 * x + k];
                for (uint32_t i = off[e]; i < off[e + 1]; ++i) {
                    uint32_t y = et[i];
                    if (!seen[y] && s->labels[y] == s->labels[x]) {
                        seen[y] = 1;
                        stack[top++] = y;
                    }
                }
            }
        }
    }
    free(seen);
    free(stack);
    return regions;
}

typedef struct limits {
    double face_tolerance; /* relative */
    double min_angle;
    double edge_cv;
    size_t folds;
} limits;

/* Everything the library's own checks and a person's eye ask of a shape. */
static void check_shape(const mdc_shape *s, uint64_t target, uint32_t genus, uint32_t parts,
                        const limits *lim)
{
    mdc_mesh_params mp;
    mdc_mesh *m = NULL;
    mdc_mesh_stats st;
    mdc_part_info pi;
    quality q;
    size_t *count;
    int ok = 0;
    MDC_MESH_PARAMS_INIT(&mp);
    mp.cleanup = 1;
    ASSERT_STATUS(mdc_mesh_create(s->positions, MDC_FLOAT64, s->vertex_count, 0, s->triangles,
                                  s->triangle_count, &mp, &m, NULL),
                  MDC_OK);
    st.struct_size = sizeof st;
    pi.struct_size = sizeof pi;
    if (mdc_mesh_get_stats(m, &st) != MDC_OK || mdc_mesh_get_part_info(m, 0, &pi) != MDC_OK) {
        mdc_mesh_free(m);
        ASSERT_TRUE(0);
    }
    q = measure(s, m);
    count = (size_t *)calloc(s->part_count, sizeof(size_t));
    for (size_t f = 0; f < s->triangle_count; ++f)
        if (s->labels[f] < s->part_count) count[s->labels[f]]++;
    do {
        size_t present = 0, regions;
        if (fabs((double)s->triangle_count / (double)target - 1.0) > lim->face_tolerance) {
            printf("  %s: %zu faces for %llu\n", s->name, s->triangle_count,
                   (unsigned long long)target);
            break;
        }
        if (st.faces != s->triangle_count || st.vertices != s->vertex_count ||
            st.boundary_edges || st.nonmanifold_edges || st.nonmanifold_vertices ||
            st.inconsistent_edges || st.parts != 1 || st.closed_parts != 1 ||
            st.welded_vertices || st.dropped_repeated_vertex || st.dropped_zero_area ||
            st.dropped_duplicate || st.unreferenced_vertices) {
            printf("  %s: not a clean closed manifold (boundary %llu, non-manifold %llu/%llu, "
                   "inconsistent %llu, parts %llu, welded %llu)\n",
                   s->name, (unsigned long long)st.boundary_edges,
                   (unsigned long long)st.nonmanifold_edges,
                   (unsigned long long)st.nonmanifold_vertices,
                   (unsigned long long)st.inconsistent_edges, (unsigned long long)st.parts,
                   (unsigned long long)st.welded_vertices);
            break;
        }
        if (pi.genus != (int64_t)genus || s->genus != genus) {
            printf("  %s: genus %lld, want %u\n", s->name, (long long)pi.genus, genus);
            break;
        }
        if (!(signed_volume(s) > 0.0)) {
            printf("  %s: not outward (volume %g)\n", s->name, signed_volume(s));
            break;
        }
        if (s->part_count != parts) {
            printf("  %s: %u parts, want %u\n", s->name, s->part_count, parts);
            break;
        }
        for (size_t f = 0; f < s->triangle_count; ++f)
            if (s->labels[f] >= s->part_count) present = SIZE_MAX;
        for (uint32_t l = 0; l < s->part_count && present != SIZE_MAX; ++l) present += count[l] > 0;
        if (present != s->part_count) {
            printf("  %s: labels out of range or a part without faces\n", s->name);
            break;
        }
        regions = label_regions(s, m);
        if (regions != s->part_count) {
            printf("  %s: %zu label regions for %u parts\n", s->name, regions, s->part_count);
            break;
        }
        if (q.min_angle < lim->min_angle || q.edge_cv > lim->edge_cv || q.folds > lim->folds) {
            printf("  %s at %zu: min angle %.1f, edge cv %.3f, folds %zu\n", s->name,
                   s->triangle_count, q.min_angle, q.edge_cv, q.folds);
            break;
        }
        ok = 1;
    } while (0);
    free(count);
    mdc_mesh_free(m);
    ASSERT_TRUE(ok);
}

/* check_shape fails through ASSERT_*, which returns from it only; the
 * wrapper frees the shape and ends the test. */
#define CHECK_SHAPE(s, target, genus, parts, lim)                                 \
    do {                                                                           \
        int ok_ = 0;                                                               \
        int failed_before_ = mdc_test_g.current_failed;                            \
        mdc_test_g.current_failed = 0;                                             \
        check_shape((s), (target), (genus), (parts), (lim));                       \
        ok_ = !mdc_test_g.current_failed;                                          \
        mdc_test_g.current_failed |= failed_before_;                               \
        if (!ok_) {                                                                \
            mdc_shape_free(s);                                                     \
            return;                                                                \
        }                                                                          \
    } while (0)

static const limits lim_1k = {0.15, 5.0, 0.2, 2};
static const limits lim_10k = {0.15, 15.0, 0.15, 0};

/* ---- tests ------------------------------------------------------------------- */

TEST(list_names_shapes_once)
{
    size_t n = mdc_shape_count();
    ASSERT_EQ(n, 13);
    for (size_t i = 0; i < n; ++i) {
        mdc_shape_info a;
        a.struct_size = sizeof a;
        ASSERT_STATUS(mdc_shape_get_info(i, &a), MDC_OK);
        ASSERT_TRUE(a.name && a.description && a.parts >= 1);
        for (size_t j = 0; j < i; ++j) {
            mdc_shape_info b;
            b.struct_size = sizeof b;
            ASSERT_STATUS(mdc_shape_get_info(j, &b), MDC_OK);
            ASSERT_TRUE(strcmp(a.name, b.name) != 0);
        }
    }
    {
        mdc_shape_info a;
        a.struct_size = sizeof a;
        ASSERT_STATUS(mdc_shape_get_info(n, &a), MDC_ERROR_INVALID_ARGUMENT);
        ASSERT_STATUS(mdc_shape_get_info(0, NULL), MDC_ERROR_INVALID_ARGUMENT);
        a.struct_size = sizeof a + 8;
        ASSERT_STATUS(mdc_shape_get_info(0, &a), MDC_ERROR_STRUCT_SIZE);
        /* an older, smaller struct gets only the fields it has */
        a.struct_size = sizeof(size_t) + sizeof(const char *);
        a.parts = 12345;
        ASSERT_STATUS(mdc_shape_get_info(0, &a), MDC_OK);
        ASSERT_STREQ(a.name, "capsule");
        ASSERT_EQ(a.parts, 12345);
    }
}

TEST(the_part_counts_the_quality_gates_use)
{
    static const struct {
        const char *name;
        uint32_t parts, genus;
    } want[] = {{"capsule", 1, 0}, {"step", 2, 0},   {"neck", 2, 0},  {"bent", 1, 0},
                {"y", 3, 0},       {"dumbbell", 3, 0}, {"jack4", 5, 0}, {"jack6", 7, 0},
                {"table", 5, 0},   {"animal", 8, 0}, {"hand", 6, 0},  {"torus", 1, 1},
                {"genus2", 3, 2}};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; ++i) {
        mdc_shape_info a;
        a.struct_size = sizeof a;
        ASSERT_STATUS(mdc_shape_get_info(i, &a), MDC_OK);
        ASSERT_STREQ(a.name, want[i].name);
        ASSERT_EQ(a.parts, want[i].parts);
        ASSERT_EQ(a.genus, want[i].genus);
    }
}

static void run_all_at(uint64_t target, const limits *lim)
{
    for (size_t i = 0; i < mdc_shape_count(); ++i) {
        mdc_shape_info a;
        mdc_shape *s;
        a.struct_size = sizeof a;
        ASSERT_STATUS(mdc_shape_get_info(i, &a), MDC_OK);
        s = gen(a.name, target, 0, 0.0);
        ASSERT_TRUE(s != NULL);
        ASSERT_STREQ(s->name, a.name);
        for (uint32_t l = 0; l < s->part_count; ++l) ASSERT_TRUE(s->part_names[l] != NULL);
        CHECK_SHAPE(s, target, a.genus, a.parts, lim);
        mdc_shape_free(s);
    }
}

TEST(every_shape_at_1k) { run_all_at(1000, &lim_1k); }

TEST(every_shape_at_10k) { run_all_at(10000, &lim_10k); }

/* The labels of one shape at two resolutions cover the same areas: ground
 * truth that does not depend on tessellation. */
static void part_areas(const mdc_shape *s, double *frac)
{
    double total = 0.0;
    for (uint32_t l = 0; l < s->part_count; ++l) frac[l] = 0.0;
    for (size_t f = 0; f < s->triangle_count; ++f) {
        double n[3], a;
        const double *p = s->positions + 3 * s->triangles[3 * f],
                     *q = s->positions + 3 * s->triangles[3 * f + 1],
                     *r = s->positions + 3 * s->triangles[3 * f + 2];
        double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
        double v[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
        n[0] = u[1] * v[2] - u[2] * v[1];
        n[1] = u[2] * v[0] - u[0] * v[2];
        n[2] = u[0] * v[1] - u[1] * v[0];
        a = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        frac[s->labels[f]] += a;
        total += a;
    }
    for (uint32_t l = 0; l < s->part_count; ++l) frac[l] /= total;
}

TEST(animal_at_100k_matches_10k)
{
    mdc_shape *big = gen("animal", 100000, 0, 0.0), *small;
    double fb[8], fs[8];
    ASSERT_TRUE(big != NULL);
    CHECK_SHAPE(big, 100000, 0, 8, &lim_10k);
    small = gen("animal", 10000, 0, 0.0);
    if (!small) mdc_shape_free(big);
    ASSERT_TRUE(small != NULL);
    part_areas(big, fb);
    part_areas(small, fs);
    mdc_shape_free(big);
    mdc_shape_free(small);
    for (int l = 0; l < 8; ++l) ASSERT_NEAR(fb[l], fs[l], 0.01);
}

TEST(every_jack_from_1_to_12_arms)
{
    for (uint32_t k = 1; k <= 12; ++k) {
        mdc_shape_params p;
        mdc_shape *s = NULL;
        char name[16];
        MDC_SHAPE_PARAMS_INIT(&p);
        p.target_faces = 1000;
        p.arms = k;
        ASSERT_STATUS(mdc_shape_generate("jack", &p, &s, NULL), MDC_OK);
        snprintf(name, sizeof name, "jack%u", k);
        ASSERT_STREQ(s->name, name);
        CHECK_SHAPE(s, 1000, 0, k + 1, &lim_1k);
        mdc_shape_free(s);
    }
}

static uint64_t fnv(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = (const unsigned char *)data;
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
    return h;
}

static uint64_t topology_hash(const mdc_shape *s)
{
    uint64_t h = 0xcbf29ce484222325ULL;
    /* hashed as little-endian numbers, not host bytes */
    for (size_t i = 0; i < 3 * s->triangle_count; ++i) {
        unsigned char b[4] = {(unsigned char)s->triangles[i], (unsigned char)(s->triangles[i] >> 8),
                              (unsigned char)(s->triangles[i] >> 16),
                              (unsigned char)(s->triangles[i] >> 24)};
        h = fnv(h, b, 4);
    }
    for (size_t i = 0; i < s->triangle_count; ++i) {
        unsigned char b = (unsigned char)s->labels[i];
        h = fnv(h, &b, 1);
    }
    return h;
}

/* The triangles and labels are pinned: a change to the generator that
 * moves them must update these values on purpose (the failure prints the
 * new ones), as it changes every result measured on the shapes. */
TEST(same_bytes_every_run)
{
    static const struct {
        const char *name;
        uint64_t hash;
    } golden[] = {{"capsule", 0x99e7a3993c3573abULL},
                  {"step", 0x59fc2c3e97835b87ULL},
                  {"animal", 0x14b6277901388e1dULL},
                  {"hand", 0x00b4a0b4dc05584eULL},
                  {"genus2", 0x3ac41fc10bd1af81ULL}};
    int all_ok = 1;
    for (size_t i = 0; i < sizeof golden / sizeof golden[0]; ++i) {
        mdc_shape *a = gen(golden[i].name, 1000, 0, 0.0), *b = gen(golden[i].name, 1000, 0, 0.0);
        uint64_t h;
        int same;
        ASSERT_TRUE(a && b);
        same = a->vertex_count == b->vertex_count && a->triangle_count == b->triangle_count &&
               memcmp(a->positions, b->positions, 3 * a->vertex_count * sizeof(double)) == 0 &&
               memcmp(a->triangles, b->triangles, 3 * a->triangle_count * sizeof(uint32_t)) == 0 &&
               memcmp(a->labels, b->labels, a->triangle_count * sizeof(uint32_t)) == 0;
        h = topology_hash(a);
        mdc_shape_free(a);
        mdc_shape_free(b);
        ASSERT_TRUE(same);
        if (h != golden[i].hash) {
            printf("  %s: topology hash 0x%016llxULL, pinned 0x%016llxULL\n", golden[i].name,
                   (unsigned long long)h, (unsigned long long)golden[i].hash);
            all_ok = 0;
        }
    }
    ASSERT_TRUE(all_ok);
}

/* A seed moves the shape rigidly: the same triangles and labels, the same
 * edge lengths and volume, somewhere else. */
TEST(seed_is_a_rigid_motion)
{
    const char *names[2] = {"capsule", "hand"};
    for (int n = 0; n < 2; ++n) {
        mdc_shape *a = gen(names[n], 1000, 0, 0.0), *b = gen(names[n], 1000, 7, 0.0);
        double worst = 0.0, moved = 0.0, va, vb;
        int same;
        ASSERT_TRUE(a && b);
        same = a->triangle_count == b->triangle_count && a->vertex_count == b->vertex_count &&
               memcmp(a->triangles, b->triangles, 3 * a->triangle_count * sizeof(uint32_t)) == 0 &&
               memcmp(a->labels, b->labels, a->triangle_count * sizeof(uint32_t)) == 0;
        if (same)
            for (size_t f = 0; f < a->triangle_count; ++f)
                for (int k = 0; k < 3; ++k) {
                    uint32_t i = a->triangles[3 * f + k], j = a->triangles[3 * f + (k + 1) % 3];
                    double la = len3(a->positions + 3 * i, a->positions + 3 * j);
                    double lb = len3(b->positions + 3 * i, b->positions + 3 * j);
                    if (fabs(la - lb) > worst) worst = fabs(la - lb);
                    if (len3(a->positions + 3 * i, b->positions + 3 * i) > moved)
                        moved = len3(a->positions + 3 * i, b->positions + 3 * i);
                }
        va = signed_volume(a);
        vb = signed_volume(b);
        mdc_shape_free(a);
        mdc_shape_free(b);
        ASSERT_TRUE(same);
        ASSERT_LE(worst, 1e-12);
        ASSERT_GE(moved, 0.1);
        ASSERT_NEAR(va, vb, 1e-9 * fabs(va));
    }
}

/* Rotations are uniform on SO(3): the image of the capsule's axis is
 * uniform on the sphere, so its mean is near zero and each squared
 * coordinate averages 1/3. */
TEST(seeded_rotations_spread_evenly)
{
    double mean[3] = {0, 0, 0}, sq[3] = {0, 0, 0};
    const int n = 400;
    for (int i = 1; i <= n; ++i) {
        mdc_shape *s = gen("capsule", 100, (uint64_t)i, 0.0);
        const double *lo, *hi;
        double d[3], l;
        ASSERT_TRUE(s != NULL);
        /* the first vertex is the bottom pole and the last the top one */
        lo = s->positions;
        hi = s->positions + 3 * (s->vertex_count - 1);
        for (int k = 0; k < 3; ++k) d[k] = hi[k] - lo[k];
        l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        mdc_shape_free(s);
        ASSERT_NEAR(l, 3.0, 1e-9);
        for (int k = 0; k < 3; ++k) {
            mean[k] += d[k] / l / n;
            sq[k] += d[k] * d[k] / (l * l) / n;
        }
    }
    for (int k = 0; k < 3; ++k) {
        /* standard errors: 1/sqrt(3n) = 0.029 and about 0.015 */
        ASSERT_NEAR(mean[k], 0.0, 0.12);
        ASSERT_NEAR(sq[k], 1.0 / 3.0, 0.06);
    }
}

TEST(jitter_moves_vertices_within_bounds)
{
    mdc_shape *a = gen("hand", 1000, 0, 0.0), *b = gen("hand", 1000, 0, 0.2),
              *c = gen("hand", 1000, 3, 0.2);
    double *mean = NULL, *cnt = NULL, worst = 0.0, moved = 0.0;
    int same;
    ASSERT_TRUE(a && b && c);
    same = a->triangle_count == b->triangle_count &&
           memcmp(a->triangles, b->triangles, 3 * a->triangle_count * sizeof(uint32_t)) == 0 &&
           memcmp(a->labels, b->labels, a->triangle_count * sizeof(uint32_t)) == 0;
    if (same) {
        mean = (double *)calloc(a->vertex_count, sizeof(double));
        cnt = (double *)calloc(a->vertex_count, sizeof(double));
        for (size_t f = 0; f < a->triangle_count; ++f)
            for (int k = 0; k < 3; ++k) {
                uint32_t i = a->triangles[3 * f + k], j = a->triangles[3 * f + (k + 1) % 3];
                double l = len3(a->positions + 3 * i, a->positions + 3 * j);
                mean[i] += l;
                cnt[i] += 1.0;
                mean[j] += l;
                cnt[j] += 1.0;
            }
        for (size_t v = 0; v < a->vertex_count; ++v) {
            double d = len3(a->positions + 3 * v, b->positions + 3 * v) / (mean[v] / cnt[v]);
            if (d > worst) worst = d;
            moved += d / (double)a->vertex_count;
        }
        free(mean);
        free(cnt);
    }
    mdc_shape_free(a);
    ASSERT_TRUE(same);
    {
        int ok = 0, failed_before = mdc_test_g.current_failed;
        mdc_test_g.current_failed = 0;
        check_shape(b, 1000, 0, 6, &(limits){0.15, 0.5, 0.3, 20});
        ok = !mdc_test_g.current_failed;
        mdc_test_g.current_failed = failed_before;
        mdc_shape_free(b);
        mdc_shape_free(c);
        ASSERT_TRUE(ok);
    }
    ASSERT_LE(worst, 0.2 + 1e-12);
    /* uniform in a ball: the mean distance is 3/4 of the radius */
    ASSERT_NEAR(moved, 0.75 * 0.2, 0.02);
}

TEST(parameters_are_checked)
{
    mdc_shape_params p;
    mdc_shape *s = (mdc_shape *)&p; /* must stay untouched on failure */
    mdc_shape *const sentinel = s;
    mdc_diag d;
    mdc_allocator bad = {NULL, NULL, NULL, NULL};
    MDC_SHAPE_PARAMS_INIT(&p);
    ASSERT_STATUS(mdc_shape_generate("sphere", &p, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_TRUE(strstr(d.message, "sphere") != NULL && strstr(d.message, "capsule") != NULL);
    ASSERT_TRUE(s == sentinel);
    ASSERT_STATUS(mdc_shape_generate(NULL, &p, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_shape_generate("capsule", &p, NULL, &d), MDC_ERROR_INVALID_ARGUMENT);
    p.target_faces = 99;
    ASSERT_STATUS(mdc_shape_generate("capsule", &p, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_TRUE(strstr(d.message, "99") != NULL);
    p.target_faces = 20000001;
    ASSERT_STATUS(mdc_shape_generate("capsule", &p, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    MDC_SHAPE_PARAMS_INIT(&p);
    p.jitter = -0.1;
    ASSERT_STATUS(mdc_shape_generate("capsule", &p, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    p.jitter = 0.6;
    ASSERT_STATUS(mdc_shape_generate("capsule", &p, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    p.jitter = NAN;
    ASSERT_STATUS(mdc_shape_generate("capsule", &p, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    MDC_SHAPE_PARAMS_INIT(&p);
    p.arms = 13;
    ASSERT_STATUS(mdc_shape_generate("jack", &p, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    p.arms = 6;
    ASSERT_STATUS(mdc_shape_generate("jack4", &p, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    p.arms = 0;
    ASSERT_STATUS(mdc_shape_generate("jack13", &p, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_shape_generate("jack0", &p, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_shape_generate("jack04", &p, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_shape_generate("jackx", &p, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_shape_generate("jack99999999999", &p, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    p.allocator = &bad;
    ASSERT_STATUS(mdc_shape_generate("capsule", &p, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    MDC_SHAPE_PARAMS_INIT(&p);
    p.struct_size = sizeof p + 8;
    ASSERT_STATUS(mdc_shape_generate("capsule", &p, &s, &d), MDC_ERROR_STRUCT_SIZE);
    p.struct_size = 0;
    ASSERT_STATUS(mdc_shape_generate("capsule", &p, &s, &d), MDC_ERROR_STRUCT_SIZE);
    ASSERT_TRUE(s == sentinel);
    mdc_shape_free(NULL);

    /* NULL params: the defaults, 10000 faces; an older struct that ends
     * before jitter: the rest default */
    ASSERT_STATUS(mdc_shape_generate("capsule", NULL, &s, &d), MDC_OK);
    ASSERT_EQ(d.status, MDC_OK);
    ASSERT_NEAR((double)s->triangle_count, 10000.0, 500.0);
    mdc_shape_free(s);
    MDC_SHAPE_PARAMS_INIT(&p);
    p.target_faces = 500;
    p.jitter = 0.4; /* beyond struct_size: ignored */
    p.struct_size = offsetof(mdc_shape_params, jitter);
    ASSERT_STATUS(mdc_shape_generate("jack4", &p, &s, &d), MDC_OK);
    ASSERT_NEAR((double)s->triangle_count, 500.0, 75.0);
    ASSERT_EQ(s->part_count, 5);
    mdc_shape_free(s);
}

/* Every allocation failure, at every point, frees everything and reports
 * out of memory; the first run that is allowed every allocation succeeds. */
static void alloc_loop(const char *name, uint64_t faces)
{
    long n;
    for (n = 0; n < 100000; ++n) {
        test_alloc t;
        mdc_allocator a = test_alloc_make(&t, n);
        mdc_shape_params p;
        mdc_shape *s = NULL;
        mdc_status st;
        MDC_SHAPE_PARAMS_INIT(&p);
        p.allocator = &a;
        p.target_faces = faces;
        p.seed = 5;
        p.jitter = 0.1;
        st = mdc_shape_generate(name, &p, &s, NULL);
        if (st == MDC_OK) {
            ASSERT_TRUE(s->triangle_count > 0);
            mdc_shape_free(s);
            ASSERT_EQ(t.live, 0);
            break;
        }
        ASSERT_STATUS(st, MDC_ERROR_OUT_OF_MEMORY);
        ASSERT_EQ(t.live, 0);
    }
    ASSERT_TRUE(n > 3);
}

TEST(allocation_failure_revolution) { alloc_loop("dumbbell", 200); }

TEST(allocation_failure_implicit) { alloc_loop("y", 100); }

/* ---- stages driven directly ---------------------------------------------------- */

TEST(step_has_a_flat_annulus_at_the_step)
{
    mdc_shape *s = gen("step", 4000, 0, 0.0);
    size_t annulus = 0, wrong = 0;
    ASSERT_TRUE(s != NULL);
    for (size_t f = 0; f < s->triangle_count; ++f) {
        const uint32_t *t = s->triangles + 3 * f;
        double n[3];
        if (s->positions[3 * t[0] + 2] != 2.0 || s->positions[3 * t[1] + 2] != 2.0 ||
            s->positions[3 * t[2] + 2] != 2.0)
            continue;
        face_normal(s->positions, t, n);
        ++annulus;
        if (n[2] > -0.999999 || s->labels[f] != 1) ++wrong;
    }
    mdc_shape_free(s);
    ASSERT_GE(annulus, 100);
    ASSERT_EQ(wrong, 0);
}

TEST(twins_reject_what_is_not_closed)
{
    static const uint32_t tet[12] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};
    static const uint32_t flipped[12] = {0, 1, 2, 0, 1, 3, 1, 2, 3, 0, 3, 2};
    uint32_t opp[12];
    mdc__alloc al;
    ASSERT_TRUE(mdc__alloc_init(&al, NULL));
    ASSERT_EQ(mdc__shape_twins(&al, tet, 4, 4, opp), 1);
    for (int h = 0; h < 12; ++h) ASSERT_EQ(opp[opp[h]], h);
    ASSERT_EQ(mdc__shape_twins(&al, tet, 3, 4, opp), -1);
    ASSERT_EQ(mdc__shape_twins(&al, flipped, 4, 4, opp), -1);
}

/* Marching tetrahedra on a ball: closed, outward, and the volume of the
 * ball to within the lattice's resolution. */
TEST(marching_tetrahedra_on_a_ball)
{
    mdc__scene sc;
    mdc__tmesh m = {0};
    mdc__alloc al;
    uint32_t *opp;
    double vol = 0.0;
    ASSERT_TRUE(mdc__alloc_init(&al, NULL));
    memset(&sc, 0, sizeof sc);
    sc.count = 1;
    sc.prim[0].kind = MDC__PRIM_CAPSULE;
    sc.prim[0].r = 1.0;
    for (int k = 0; k < 3; ++k) {
        sc.lo[k] = -1.0;
        sc.hi[k] = 1.0;
    }
    ASSERT_TRUE(mdc__shape_marching_tets(&al, &sc, 0.05, &m));
    opp = (uint32_t *)malloc(3 * m.nf * sizeof(uint32_t));
    ASSERT_EQ(mdc__shape_twins(&al, m.tri, m.nf, m.nv, opp), 1);
    free(opp);
    for (size_t f = 0; f < m.nf; ++f) {
        const double *a = m.pos + 3 * m.tri[3 * f], *b = m.pos + 3 * m.tri[3 * f + 1],
                     *c = m.pos + 3 * m.tri[3 * f + 2];
        vol += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
    }
    ASSERT_EQ((long long)(m.nv - m.nf / 2), 2); /* Euler: genus 0 */
    mdc__tmesh_free(&al, &m);
    ASSERT_NEAR(vol, 4.18879020478639, 0.02 * 4.18879020478639);
}

int main(void)
{
    RUN(list_names_shapes_once);
    RUN(the_part_counts_the_quality_gates_use);
    RUN(every_shape_at_1k);
    RUN(every_shape_at_10k);
    RUN(animal_at_100k_matches_10k);
    RUN(every_jack_from_1_to_12_arms);
    RUN(same_bytes_every_run);
    RUN(seed_is_a_rigid_motion);
    RUN(seeded_rotations_spread_evenly);
    RUN(jitter_moves_vertices_within_bounds);
    RUN(parameters_are_checked);
    RUN(allocation_failure_revolution);
    RUN(allocation_failure_implicit);
    RUN(step_has_a_flat_annulus_at_the_step);
    RUN(twins_reject_what_is_not_closed);
    RUN(marching_tetrahedra_on_a_ball);
    return TEST_FINISH();
}
