/* collidebench: replays a collide-scenario v1 file (K moving copies of one
 * model, docs/collision.md) with libmeshdecomp's BVHs and prints its RESULT
 * line, and optionally the pair log.
 *
 *   collidebench MODEL.obj SCENARIO.scn --bv obb|kdop18|aabb
 *                --top topdown|components --mode first|all
 *                [--steps N] [--pairs FILE] [--build-reps N] [--leaf N]
 *
 * The model is read with cleanup off, so that triangle i is the i-th
 * triangle of the OBJ after fan splitting, and centred on the midpoint of
 * its vertices' box, as the scenario format says. Every step tests every
 * pair i < j (no broad phase). Only the queries are timed (CPU time of the
 * process); reading, decomposing and building are reported apart: BUILD
 * gives the median of --build-reps builds. */
#define _POSIX_C_SOURCE 199309L
#include "meshdecomp/collide.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double cpu_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return 1e3 * (double)ts.tv_sec + 1e-6 * (double)ts.tv_nsec;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp_d);
    return n ? (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2])) : 0.0;
}

static void usage(void)
{
    fprintf(stderr, "usage: collidebench MODEL.obj SCENARIO.scn --bv obb|kdop18|aabb --top topdown|components\n"
                    "                    --mode first|all [--steps N] [--pairs FILE] [--build-reps N] [--leaf N]\n");
    exit(2);
}

typedef struct scenario {
    char name[256];
    size_t K, steps, model_triangles;
    double center[3];
    int have_center;
    double *x; /* steps * K * 12 */
} scenario;

/* Reads the whole scenario file; returns 0 on failure with a message. */
static int read_scenario(const char *path, size_t max_steps, scenario *sc)
{
    FILE *f = fopen(path, "r");
    char line[4096];
    size_t step = 0, inst = 0;
    const char *base = strrchr(path, '/');
    memset(sc, 0, sizeof *sc);
    base = base ? base + 1 : path;
    snprintf(sc->name, sizeof sc->name, "%s", base);
    if (strchr(sc->name, '.')) *strrchr(sc->name, '.') = 0;
    if (!f) {
        fprintf(stderr, "cannot open %s\n", path);
        return 0;
    }
    if (!fgets(line, sizeof line, f) || strncmp(line, "collide-scenario 1", 18) != 0) {
        fprintf(stderr, "%s: not a collide-scenario 1 file\n", path);
        fclose(f);
        return 0;
    }
    while (fgets(line, sizeof line, f)) {
        char key[64];
        if (line[0] == '#') continue;
        if (strncmp(line, "end_header", 10) == 0) break;
        if (sscanf(line, "%63s", key) != 1) continue;
        if (!strcmp(key, "instances")) sc->K = (size_t)strtoull(line + 9, NULL, 10);
        else if (!strcmp(key, "steps")) sc->steps = (size_t)strtoull(line + 5, NULL, 10);
        else if (!strcmp(key, "model_triangles")) sc->model_triangles = (size_t)strtoull(line + 15, NULL, 10);
        else if (!strcmp(key, "model_center"))
            sc->have_center = sscanf(line + 12, "%lf %lf %lf", &sc->center[0], &sc->center[1], &sc->center[2]) == 3;
    }
    if (sc->K < 2 || sc->steps < 1) {
        fprintf(stderr, "%s: header lacks instances or steps\n", path);
        fclose(f);
        return 0;
    }
    if (max_steps && max_steps < sc->steps) sc->steps = max_steps;
    sc->x = (double *)malloc(sc->steps * sc->K * 12 * sizeof(double));
    if (!sc->x) {
        fclose(f);
        return 0;
    }
    while (step < sc->steps && fgets(line, sizeof line, f)) {
        char *p = line, *e;
        double *x;
        if (line[0] == 's') {
            inst = 0;
            continue;
        }
        if (line[0] == '#' || line[0] == '\n') continue;
        if (inst >= sc->K) {
            fprintf(stderr, "%s: more than %zu instance lines in step %zu\n", path, sc->K, step);
            fclose(f);
            return 0;
        }
        x = sc->x + (step * sc->K + inst) * 12;
        for (int k = 0; k < 12; ++k) {
            x[k] = strtod(p, &e);
            if (e == p) {
                fprintf(stderr, "%s: step %zu instance %zu: expected 12 numbers\n", path, step, inst);
                fclose(f);
                return 0;
            }
            p = e;
        }
        if (++inst == sc->K) ++step;
    }
    fclose(f);
    if (step < sc->steps) {
        fprintf(stderr, "%s: only %zu complete steps\n", path, step);
        return 0;
    }
    return 1;
}

int main(int argc, char **argv)
{
    const char *model = NULL, *scn = NULL, *pairs_path = NULL, *bv = NULL, *top = NULL, *mode_s = NULL;
    size_t max_steps = 0, build_reps = 1;
    uint32_t leaf = 1;
    mdc_mesh_params mp;
    mdc_mesh *raw = NULL, *mesh = NULL;
    mdc_decomp *dec = NULL;
    mdc_bvh *h = NULL;
    mdc_bvh_params bp;
    mdc_bvh_stats bs;
    mdc_bvh_result *res = NULL;
    mdc_diag dg;
    mdc_collide_mode mode;
    scenario sc;
    FILE *pairs = NULL;
    double *pos, lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY}, c[3];
    double decomp_ms = 0.0, *build_ms, *step_ms, total_ms = 0.0;
    size_t nv, colliding_total = 0, pair_count;
    unsigned long long contacts = 0, bv_tests = 0, leaf_tests = 0;
    uint32_t *hit_i, *hit_j;

    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--bv") && i + 1 < argc) bv = argv[++i];
        else if (!strcmp(argv[i], "--top") && i + 1 < argc) top = argv[++i];
        else if (!strcmp(argv[i], "--mode") && i + 1 < argc) mode_s = argv[++i];
        else if (!strcmp(argv[i], "--steps") && i + 1 < argc) max_steps = (size_t)strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--pairs") && i + 1 < argc) pairs_path = argv[++i];
        else if (!strcmp(argv[i], "--build-reps") && i + 1 < argc) build_reps = (size_t)strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--leaf") && i + 1 < argc) leaf = (uint32_t)strtoul(argv[++i], NULL, 10);
        else if (argv[i][0] == '-') usage();
        else if (!model) model = argv[i];
        else if (!scn) scn = argv[i];
        else usage();
    }
    if (!model || !scn || !bv || !top || !mode_s || build_reps < 1) usage();
    MDC_BVH_PARAMS_INIT(&bp);
    bp.leaf_size = leaf;
    if (!strcmp(bv, "obb")) bp.kind = MDC_BV_OBB;
    else if (!strcmp(bv, "kdop18")) bp.kind = MDC_BV_KDOP18;
    else if (!strcmp(bv, "aabb")) bp.kind = MDC_BV_AABB;
    else usage();
    if (!strcmp(top, "topdown")) bp.top = MDC_BVH_TOP_DOWN;
    else if (!strcmp(top, "components")) bp.top = MDC_BVH_COMPONENTS;
    else usage();
    if (!strcmp(mode_s, "first")) mode = MDC_COLLIDE_FIRST;
    else if (!strcmp(mode_s, "all")) mode = MDC_COLLIDE_ALL;
    else usage();

    /* the model, centred */
    MDC_MESH_PARAMS_INIT(&mp);
    mp.cleanup = 0;
    if (mdc_mesh_read_file(model, MDC_FORMAT_AUTO, &mp, &raw, &dg) != MDC_OK) {
        fprintf(stderr, "%s: %s\n", model, dg.message);
        return 1;
    }
    nv = mdc_mesh_vertex_count(raw);
    pos = (double *)malloc(3 * nv * sizeof(double));
    if (!pos) return 1;
    memcpy(pos, mdc_mesh_positions(raw), 3 * nv * sizeof(double));
    for (size_t v = 0; v < nv; ++v)
        for (int i = 0; i < 3; ++i) lo[i] = fmin(lo[i], pos[3 * v + i]), hi[i] = fmax(hi[i], pos[3 * v + i]);
    for (int i = 0; i < 3; ++i) c[i] = 0.5 * (lo[i] + hi[i]);
    for (size_t v = 0; v < nv; ++v)
        for (int i = 0; i < 3; ++i) pos[3 * v + i] -= c[i];
    if (mdc_mesh_create(pos, MDC_FLOAT64, nv, 0, mdc_mesh_triangles(raw), mdc_mesh_triangle_count(raw), &mp, &mesh,
                        &dg) != MDC_OK) {
        fprintf(stderr, "%s: %s\n", model, dg.message);
        return 1;
    }
    free(pos);
    mdc_mesh_free(raw);

    if (!read_scenario(scn, max_steps, &sc)) return 1;
    if (sc.model_triangles && sc.model_triangles != mdc_mesh_triangle_count(mesh)) {
        fprintf(stderr, "%s has %zu triangles, the scenario says %zu\n", model, mdc_mesh_triangle_count(mesh),
                sc.model_triangles);
        return 1;
    }
    if (sc.have_center)
        for (int i = 0; i < 3; ++i)
            if (fabs(sc.center[i] - c[i]) > 1e-6 * (1.0 + fabs(c[i])))
                fprintf(stderr, "warning: model centre %.9g differs from the scenario's %.9g\n", c[i], sc.center[i]);

    if (bp.top == MDC_BVH_COMPONENTS) {
        double t0 = cpu_ms();
        if (mdc_decompose(mesh, NULL, &dec, &dg) != MDC_OK) {
            fprintf(stderr, "decompose: %s\n", dg.message);
            return 1;
        }
        decomp_ms = cpu_ms() - t0;
    }
    build_ms = (double *)malloc(build_reps * sizeof(double));
    for (size_t r = 0; r < build_reps; ++r) {
        double t0 = cpu_ms();
        mdc_bvh_free(h);
        h = NULL;
        if (mdc_bvh_build(mesh, dec, &bp, &h, &dg) != MDC_OK) {
            fprintf(stderr, "build: %s\n", dg.message);
            return 1;
        }
        build_ms[r] = cpu_ms() - t0;
    }
    bs.struct_size = sizeof bs;
    mdc_bvh_get_stats(h, &bs);
    printf("BUILD system=libmeshdecomp bv=%s top=%s model=%s triangles=%llu components=%llu decompose_ms=%.1f "
           "build_ms_med=%.2f nodes=%llu depth=%u volume_sum=%.6g root_volume=%.6g\n",
           bv, top, model, (unsigned long long)bs.triangles, (unsigned long long)bs.components, decomp_ms,
           median(build_ms, build_reps), (unsigned long long)bs.nodes, bs.depth, bs.volume_sum, bs.root_volume);
    fflush(stdout);

    if (mdc_bvh_result_create(NULL, &res) != MDC_OK) return 1;
    if (pairs_path && !(pairs = fopen(pairs_path, "w"))) {
        fprintf(stderr, "cannot write %s\n", pairs_path);
        return 1;
    }
    pair_count = sc.K * (sc.K - 1) / 2;
    hit_i = (uint32_t *)malloc(pair_count * sizeof(uint32_t));
    hit_j = (uint32_t *)malloc(pair_count * sizeof(uint32_t));
    step_ms = (double *)malloc(sc.steps * sizeof(double));
    if (!hit_i || !hit_j || !step_ms) return 1;
    for (size_t s = 0; s < sc.steps; ++s) {
        const double *x = sc.x + s * sc.K * 12;
        size_t nh = 0;
        double t0 = cpu_ms(), dt;
        for (size_t i = 0; i < sc.K; ++i)
            for (size_t j = i + 1; j < sc.K; ++j) {
                size_t n;
                uint64_t bt, lt;
                if (mdc_bvh_collide(h, x + 12 * i, h, x + 12 * j, mode, res, &dg) != MDC_OK) {
                    fprintf(stderr, "step %zu pair %zu-%zu: %s\n", s, i, j, dg.message);
                    return 1;
                }
                mdc_bvh_result_contacts(res, &n);
                mdc_bvh_result_tests(res, &bt, &lt);
                bv_tests += bt;
                leaf_tests += lt;
                contacts += n;
                if (n) {
                    hit_i[nh] = (uint32_t)i;
                    hit_j[nh] = (uint32_t)j;
                    nh++;
                }
            }
        dt = cpu_ms() - t0;
        step_ms[s] = dt;
        total_ms += dt;
        colliding_total += nh;
        if (pairs) {
            fprintf(pairs, "s %zu %zu", s, nh);
            for (size_t k = 0; k < nh; ++k) fprintf(pairs, " %u-%u", hit_i[k], hit_j[k]);
            fputc('\n', pairs);
        }
    }
    if (pairs) fclose(pairs);
    {
        double mx = 0.0, mean = total_ms / (double)sc.steps;
        for (size_t s = 0; s < sc.steps; ++s) mx = fmax(mx, step_ms[s]);
        printf("RESULT system=libmeshdecomp-%s-%s mode=%s scenario=%s K=%zu steps=%zu ms_per_step=%.4f "
               "step_ms_med=%.4f step_ms_max=%.4f pairs_tested=%zu colliding_pairs_per_step=%.4f contacts=%llu "
               "bv_tests=%llu leaf_tests=%llu\n",
               bv, top, mode_s, sc.name, sc.K, sc.steps, mean, median(step_ms, sc.steps), mx, pair_count * sc.steps,
               (double)colliding_total / (double)sc.steps, contacts, bv_tests, leaf_tests);
    }
    free(hit_i);
    free(hit_j);
    free(step_ms);
    free(build_ms);
    free(sc.x);
    mdc_bvh_result_free(res);
    mdc_bvh_free(h);
    mdc_decomp_free(dec);
    mdc_mesh_free(mesh);
    return 0;
}
