/* Synthetic shapes with ground-truth part labels: the registry, parameters,
 * the implicit-shape pipeline (lattice, remesh, subdivide, label), and the
 * seeded pose and jitter.
 *
 * Based on: K. Shoemake, "Uniform random rotations", Graphics Gems III,
 * 1992 (a rotation uniform on SO(3) from three uniform numbers); S. Vigna's
 * SplitMix64 generator (G. L. Steele, D. Lea, C. H. Flood, "Fast splittable
 * pseudorandom number generators", OOPSLA 2014); and the stages listed in
 * shapes_rev.c, shapes_field.c, shapes_mt.c and shapes_remesh.c. */
#include "shapes.h"

#include <math.h>
#include <string.h>

MDC__SHAPES_NO_CONTRACT

#define MIN_FACES 100u
#define MAX_FACES 20000000u
#define MAX_ARMS 12u
#define MAX_JITTER 0.5

/* The implicit shapes are remeshed at no more than this many faces and
 * then subdivided 1:4, which keeps a million faces at a second. */
#define BASE_MAX 65536.0
/* Faces per (area / L^2) after remeshing to edge length L (measured: the
 * equilateral ideal is 4 / sqrt(3) = 2.31; remeshed meshes come out a
 * little finer). */
#define KAPPA 2.2
/* Lattice spacing in units of L (see implicit_shape). */
#define LATTICE 2.0
#define REMESH_ROUNDS 6
/* Lattice spacings across the thinnest radius or gap. */
#define FEATURE_SAMPLES 2.0

/* ---- growing triangle meshes --------------------------------------------------- */

void mdc__tmesh_free(const mdc__alloc *al, mdc__tmesh *m)
{
    mdc__free(al, m->pos);
    mdc__free(al, m->tri);
    memset(m, 0, sizeof *m);
}

int mdc__tmesh_reserve(const mdc__alloc *al, mdc__tmesh *m, size_t nv, size_t nf)
{
    if (nv > m->capv) {
        size_t c = m->capv + m->capv / 2 + 256;
        double *p;
        if (c < nv) c = nv;
        p = (double *)mdc__realloc_array(al, m->pos, c, 3 * sizeof(double));
        if (!p) return 0;
        m->pos = p;
        m->capv = c;
    }
    if (nf > m->capf) {
        size_t c = m->capf + m->capf / 2 + 256;
        uint32_t *t;
        if (c < nf) c = nf;
        t = (uint32_t *)mdc__realloc_array(al, m->tri, c, 3 * sizeof(uint32_t));
        if (!t) return 0;
        m->tri = t;
        m->capf = c;
    }
    return 1;
}

static int tmesh_copy(const mdc__alloc *al, const mdc__tmesh *src, mdc__tmesh *dst)
{
    if (!mdc__tmesh_reserve(al, dst, src->nv, src->nf)) return 0;
    memcpy(dst->pos, src->pos, 3 * src->nv * sizeof(double));
    memcpy(dst->tri, src->tri, 3 * src->nf * sizeof(uint32_t));
    dst->nv = src->nv;
    dst->nf = src->nf;
    return 1;
}

static double tmesh_area(const mdc__tmesh *m)
{
    double a = 0.0;
    for (size_t f = 0; f < m->nf; ++f) {
        const double *p = m->pos + 3 * m->tri[3 * f], *q = m->pos + 3 * m->tri[3 * f + 1],
                     *r = m->pos + 3 * m->tri[3 * f + 2];
        double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
        double v[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
        double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                       u[0] * v[1] - u[1] * v[0]};
        a += 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
    return a;
}

/* ---- the registry ------------------------------------------------------------------ */

static const char *const names_capsule[] = {"capsule"};
static const char *const names_step[] = {"narrow", "wide"};
static const char *const names_neck[] = {"bottom", "top"};
static const char *const names_bent[] = {"tube"};
static const char *const names_y[] = {"trunk", "arm_plus_x", "arm_minus_x"};
static const char *const names_dumbbell[] = {"ball_bottom", "bar", "ball_top"};
static const char *const names_jack[] = {"ball", "arm1", "arm2",  "arm3",  "arm4",  "arm5", "arm6",
                                         "arm7", "arm8", "arm9", "arm10", "arm11", "arm12"};
static const char *const jack_names[] = {"jack1", "jack2", "jack3",  "jack4",  "jack5", "jack6",
                                         "jack7", "jack8", "jack9", "jack10", "jack11", "jack12"};
static const char *const names_table[] = {"top", "leg1", "leg2", "leg3", "leg4"};
static const char *const names_animal[] = {"body",           "leg_front_left", "leg_front_right",
                                           "leg_hind_left",  "leg_hind_right", "neck",
                                           "head",           "tail"};
static const char *const names_hand[] = {"palm", "thumb", "index", "middle", "ring", "little"};
static const char *const names_torus[] = {"torus"};
static const char *const names_genus2[] = {"ring_minus_x", "bridge", "ring_plus_x"};

typedef struct entry {
    const char *name;
    uint32_t parts;
    uint32_t genus;
    int implicit;
    const char *const *part_names;
    const char *description;
} entry;

static const entry registry[] = {
    {"capsule", 1, 0, 0, names_capsule, "a cylinder with hemispherical caps"},
    {"step", 2, 0, 0, names_step, "a cylinder whose radius steps from r to 2r half-way"},
    {"neck", 2, 0, 0, names_neck, "a capsule-ended tube with a narrow neck half-way"},
    {"bent", 1, 0, 1, names_bent, "a capsule-ended tube whose axis turns 90 degrees"},
    {"y", 3, 0, 1, names_y, "a tube splitting into two arms"},
    {"dumbbell", 3, 0, 0, names_dumbbell, "two balls joined by a filleted bar"},
    {"jack4", 5, 0, 1, names_jack, "a ball with 4 arms (tetrahedral)"},
    {"jack6", 7, 0, 1, names_jack, "a ball with 6 arms (along the axes)"},
    {"table", 5, 0, 1, names_table, "a slab top on four legs"},
    {"animal", 8, 0, 1, names_animal, "a four-legged animal: body, legs, neck, head, tail"},
    {"hand", 6, 0, 1, names_hand, "a palm with four fingers and a thumb"},
    {"torus", 1, 1, 0, names_torus, "a ring"},
    {"genus2", 3, 2, 1, names_genus2, "spectacles: two rings joined by a bridge"},
};
#define REGISTRY_COUNT (sizeof registry / sizeof registry[0])
/* Every jack, whatever its arm count, is this entry's shape. */
#define JACK (&registry[7])

size_t mdc_shape_count(void) { return REGISTRY_COUNT; }

mdc_status mdc_shape_get_info(size_t index, mdc_shape_info *info)
{
    mdc_shape_info full;
    size_t n;
    if (!info || index >= REGISTRY_COUNT) return MDC_ERROR_INVALID_ARGUMENT;
    n = info->struct_size;
    if (n < sizeof(size_t) || n > sizeof full) return MDC_ERROR_STRUCT_SIZE;
    memset(&full, 0, sizeof full);
    full.struct_size = n;
    full.name = registry[index].name;
    full.parts = registry[index].parts;
    full.genus = registry[index].genus;
    full.description = registry[index].description;
    memcpy(info, &full, n);
    return MDC_OK;
}

void mdc_shape_params_init(mdc_shape_params *p, size_t struct_size)
{
    mdc_shape_params d;
    if (!p) return;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.allocator = NULL;
    d.target_faces = 10000;
    d.seed = 0;
    d.jitter = 0.0;
    d.arms = 0;
    if (struct_size > sizeof d) struct_size = sizeof d;
    if (struct_size < sizeof(size_t)) return;
    memcpy(p, &d, struct_size);
    p->struct_size = struct_size;
}

/* "jack" and "jackK" are one shape with K arms; every other name is looked
 * up as it is. Returns the registry entry, or NULL. */
static const entry *lookup(const char *name, uint32_t *arms_from_name)
{
    *arms_from_name = 0;
    if (strncmp(name, "jack", 4) == 0) {
        const char *d = name + 4;
        uint32_t k = 0;
        if (*d == '\0') return JACK;
        if (*d == '0') return NULL;
        for (; *d; ++d) {
            if (*d < '0' || *d > '9' || k > 1000) return NULL;
            k = 10 * k + (uint32_t)(*d - '0');
        }
        *arms_from_name = k;
        return JACK;
    }
    for (size_t i = 0; i < REGISTRY_COUNT; ++i)
        if (strcmp(registry[i].name, name) == 0) return &registry[i];
    return NULL;
}

/* ---- implicit shapes -------------------------------------------------------------- */

static int implicit_shape(const mdc__alloc *al, const mdc__scene *sc, double target,
                          mdc__tmesh *out, uint32_t **labels_out)
{
    mdc__tmesh lat = {0}, work = {0}, best = {0};
    double base = target, h0 = sc->feature / FEATURE_SAMPLES, L, best_err = 1e300;
    int levels = 0, ok = 0;
    uint32_t *labels = NULL;

    while (base > BASE_MAX) {
        base *= 0.25;
        ++levels;
    }
    /* the feature lattice resolves every part; its area sets the edge
     * length for the faces asked */
    if (!mdc__shape_marching_tets(al, sc, h0, &lat)) goto done;
    L = sqrt(KAPPA * tmesh_area(&lat) / base);
    if (L > sc->max_edge) L = sc->max_edge;
    /* marching tetrahedra at spacing h makes about 1.4 (h / L)^2 times the
     * faces wanted: a coarser lattice leaves less for remeshing to undo */
    if (LATTICE * L < h0 && !mdc__shape_marching_tets(al, sc, LATTICE * L, &lat)) goto done;
    for (int round = 0; round < 3; ++round) {
        double err, got;
        /* a correction starts from the best mesh so far, which is already
         * near the density wanted: cheaper than the lattice again */
        if (!tmesh_copy(al, round ? &best : &lat, &work) ||
            !mdc__shape_remesh(al, sc, &work, L, REMESH_ROUNDS))
            goto done;
        got = (double)work.nf;
        err = fabs(got / base - 1.0);
        if (err < best_err) {
            mdc__tmesh t = best;
            best = work;
            work = t;
            best_err = err;
        }
        if (err <= 0.04 || L >= sc->max_edge) break;
        /* faces go as 1 / L^2 */
        L *= sqrt(got / base);
        if (L > sc->max_edge) L = sc->max_edge;
    }
    for (int i = 0; i < levels; ++i)
        if (!mdc__shape_subdivide(al, sc, &best)) goto done;
    labels = (uint32_t *)mdc__malloc_array(al, best.nf, sizeof(uint32_t));
    if (!labels || !mdc__shape_label(al, sc, &best, labels)) goto done;
    *out = best;
    memset(&best, 0, sizeof best);
    *labels_out = labels;
    labels = NULL;
    ok = 1;
done:
    mdc__tmesh_free(al, &lat);
    mdc__tmesh_free(al, &work);
    mdc__tmesh_free(al, &best);
    mdc__free(al, labels);
    return ok;
}

/* ---- pose and jitter ------------------------------------------------------------------ */

static uint64_t splitmix(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static double uniform01(uint64_t *s) { return (double)(splitmix(s) >> 11) * (1.0 / 9007199254740992.0); }

static int jitter(const mdc__alloc *al, mdc__tmesh *m, double amount, uint64_t seed)
{
    double *len = (double *)mdc__calloc_array(al, m->nv, 2 * sizeof(double));
    uint64_t s = mdc__hash64(seed ^ 0x6a09e667f3bcc908ULL);
    if (!len) return 0;
    for (size_t f = 0; f < m->nf; ++f)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = m->tri[3 * f + k], b = m->tri[3 * f + (k + 1) % 3];
            const double *p = m->pos + 3 * a, *q = m->pos + 3 * b;
            double d = sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                            (p[2] - q[2]) * (p[2] - q[2]));
            len[2 * a] += d;
            len[2 * a + 1] += 1.0;
            len[2 * b] += d;
            len[2 * b + 1] += 1.0;
        }
    for (size_t v = 0; v < m->nv; ++v) {
        double d[3], r2, scale = len[2 * v + 1] > 0.0 ? amount * len[2 * v] / len[2 * v + 1] : 0.0;
        do {
            for (int k = 0; k < 3; ++k) d[k] = 2.0 * uniform01(&s) - 1.0;
            r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        } while (r2 > 1.0);
        for (int k = 0; k < 3; ++k) m->pos[3 * v + k] += scale * d[k];
    }
    mdc__free(al, len);
    return 1;
}

static void pose(mdc__tmesh *m, uint64_t seed)
{
    const double two_pi = 6.283185307179586;
    uint64_t s = mdc__hash64(seed ^ 0xbb67ae8584caa73bULL);
    double u1 = uniform01(&s), u2 = uniform01(&s), u3 = uniform01(&s);
    double a = sqrt(1.0 - u1), b = sqrt(u1);
    double x = a * sin(two_pi * u2), y = a * cos(two_pi * u2);
    double z = b * sin(two_pi * u3), w = b * cos(two_pi * u3);
    double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
                   2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                   2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, diag = 0.0, t[3];
    for (size_t v = 0; v < m->nv; ++v)
        for (int k = 0; k < 3; ++k) {
            if (m->pos[3 * v + k] < lo[k]) lo[k] = m->pos[3 * v + k];
            if (m->pos[3 * v + k] > hi[k]) hi[k] = m->pos[3 * v + k];
        }
    for (int k = 0; k < 3; ++k) diag += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    diag = sqrt(diag);
    for (int k = 0; k < 3; ++k) t[k] = (2.0 * uniform01(&s) - 1.0) * diag;
    for (size_t v = 0; v < m->nv; ++v) {
        double *p = m->pos + 3 * v, q[3];
        for (int k = 0; k < 3; ++k) q[k] = R[3 * k] * p[0] + R[3 * k + 1] * p[1] + R[3 * k + 2] * p[2];
        for (int k = 0; k < 3; ++k) p[k] = q[k] + t[k];
    }
}

/* ---- generation ------------------------------------------------------------------------ */

typedef struct shape_impl {
    mdc_shape pub; /* first, so the handle converts both ways */
    mdc__alloc al;
    double *pos;
    uint32_t *tri, *labels;
} shape_impl;

mdc_status mdc_shape_generate(const char *name, const mdc_shape_params *params, mdc_shape **out,
                              mdc_diag *diag)
{
    mdc_shape_params p;
    mdc__alloc al;
    mdc__tmesh m = {0};
    uint32_t *labels = NULL, arms_name, arms;
    const entry *e;
    shape_impl *s;
    mdc_status st;

    if (!name || !out)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "name and out must not be NULL");
    mdc_shape_params_init(&p, sizeof p);
    st = mdc__params_copy(&p, sizeof p, params, diag, "mdc_shape_params");
    if (st != MDC_OK) return st;
    e = lookup(name, &arms_name);
    if (!e) {
        char known[160];
        size_t n = 0;
        known[0] = '\0';
        for (size_t i = 0; i < REGISTRY_COUNT && n + 12 < sizeof known; ++i) {
            size_t l = strlen(registry[i].name);
            if (i) known[n++] = ' ';
            memcpy(known + n, registry[i].name, l + 1);
            n += l;
        }
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "unknown shape \"%.40s\"; known: %s (and jackK, K = 1..%u)", name,
                                known, MAX_ARMS);
    }
    if (p.target_faces < MIN_FACES || p.target_faces > MAX_FACES)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "target_faces %llu is outside [%u, %u]",
                                (unsigned long long)p.target_faces, MIN_FACES, MAX_FACES);
    if (!(p.jitter >= 0.0 && p.jitter <= MAX_JITTER))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "jitter %g is outside [0, %g]",
                                p.jitter, MAX_JITTER);
    arms = e == JACK ? 6 : 0;
    if (e == JACK) {
        if (arms_name && p.arms && arms_name != p.arms)
            return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                    "shape \"%.40s\" has %u arms but params.arms is %u", name,
                                    arms_name, p.arms);
        if (arms_name) arms = arms_name;
        else if (p.arms) arms = p.arms;
        if (arms < 1 || arms > MAX_ARMS)
            return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                    "a jack has 1 to %u arms, not %u", MAX_ARMS, arms);
    }
    if (!mdc__alloc_init(&al, p.allocator))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "the allocator lacks one of its functions");

    if (!e->implicit) {
        if (mdc__shape_revolution(&al, e->name, (double)p.target_faces, &m, &labels) != 1) goto oom;
    } else {
        mdc__scene sc;
        mdc__shape_scene(arms ? "jack" : e->name, arms, &sc);
        if (!implicit_shape(&al, &sc, (double)p.target_faces, &m, &labels)) goto oom;
    }
    if (p.jitter > 0.0 && !jitter(&al, &m, p.jitter, p.seed)) goto oom;
    if (p.seed != 0) pose(&m, p.seed);

    s = (shape_impl *)mdc__calloc_array(&al, 1, sizeof *s);
    if (!s) goto oom;
    s->al = al;
    s->pos = m.pos;
    s->tri = m.tri;
    s->labels = labels;
    s->pub.vertex_count = m.nv;
    s->pub.triangle_count = m.nf;
    s->pub.positions = m.pos;
    s->pub.triangles = m.tri;
    s->pub.labels = labels;
    s->pub.part_count = arms ? arms + 1 : e->parts;
    s->pub.genus = e->genus;
    s->pub.part_names = e->part_names;
    s->pub.name = arms ? jack_names[arms - 1] : e->name;
    *out = &s->pub;
    mdc__diag_ok(diag);
    return MDC_OK;
oom:
    mdc__tmesh_free(&al, &m);
    mdc__free(&al, labels);
    return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "out of memory generating \"%.40s\"",
                            name);
}

void mdc_shape_free(mdc_shape *shape)
{
    shape_impl *s = (shape_impl *)shape;
    mdc__alloc al;
    if (!s) return;
    al = s->al;
    mdc__free(&al, s->pos);
    mdc__free(&al, s->tri);
    mdc__free(&al, s->labels);
    mdc__free(&al, s);
}
