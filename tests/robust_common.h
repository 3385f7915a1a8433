/* What the robustness tests share (test_robust.c, test_failure.c,
 * test_threads.c): meshes built from the synthetic shapes, checks that a
 * decomposition is sensible, and selection of tests by name on the
 * command line (so that ctest can give each slow case its own entry and
 * timeout). Include after test.h. */
#ifndef MDC_ROBUST_COMMON_H
#define MDC_ROBUST_COMMON_H

#include "meshdecomp/meshdecomp.h"
#include "meshdecomp/meshdecomp_experimental.h"
#include "test.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- choosing tests ------------------------------------------------------- */

/* With no name on the command line every default test runs; with names,
 * exactly those (default or not). */
typedef struct rb_select {
    int argc;
    char **argv;
} rb_select;

static rb_select rb_sel_g; /* test-process state, not library state */

static inline int rb_named(const char *name)
{
    for (int i = 1; i < rb_sel_g.argc; ++i)
        if (strcmp(rb_sel_g.argv[i], name) == 0) return 1;
    return 0;
}
static inline int rb_any_named(void) { return rb_sel_g.argc > 1; }
/* A default test: runs with no names given, or when named. */
#define RUN_DEFAULT(name)                                \
    do {                                                 \
        if (!rb_any_named() || rb_named(#name)) RUN(name); \
    } while (0)
/* A test that runs only when named (slow cases with their own ctest entry,
 * and reproducers of open bugs that fail until they are fixed). */
#define RUN_NAMED(name)                  \
    do {                                 \
        if (rb_named(#name)) RUN(name);  \
    } while (0)

/* Wall clock for the messages of slow cases (never asserted on). */
#include <time.h>
static inline double rb_now(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- meshes ---------------------------------------------------------------- */

/* A growable triangle soup. */
typedef struct rb_soup {
    double *v;
    uint32_t *t;
    size_t nv, nf, cv, cf;
} rb_soup;

static inline uint32_t rb_vert(rb_soup *s, double x, double y, double z)
{
    if (s->nv == s->cv) {
        s->cv = s->cv ? 2 * s->cv : 64;
        s->v = (double *)realloc(s->v, 3 * s->cv * sizeof(double));
        if (!s->v) abort();
    }
    s->v[3 * s->nv] = x;
    s->v[3 * s->nv + 1] = y;
    s->v[3 * s->nv + 2] = z;
    return (uint32_t)s->nv++;
}

static inline void rb_tri(rb_soup *s, uint32_t a, uint32_t b, uint32_t c)
{
    if (s->nf == s->cf) {
        s->cf = s->cf ? 2 * s->cf : 64;
        s->t = (uint32_t *)realloc(s->t, 3 * s->cf * sizeof(uint32_t));
        if (!s->t) abort();
    }
    s->t[3 * s->nf] = a;
    s->t[3 * s->nf + 1] = b;
    s->t[3 * s->nf + 2] = c;
    s->nf++;
}

static inline void rb_soup_free(rb_soup *s)
{
    free(s->v);
    free(s->t);
    memset(s, 0, sizeof *s);
}

/* An axis-aligned box [x0, x0 + sx] x ... with outward triangles. */
static inline void rb_box(rb_soup *s, double x0, double y0, double z0, double sx, double sy, double sz)
{
    static const int q[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
    uint32_t b = (uint32_t)s->nv;
    for (int i = 0; i < 8; ++i) {
        const int cx = (i == 1 || i == 2 || i == 5 || i == 6), cy = (i == 2 || i == 3 || i == 6 || i == 7),
                  cz = i >= 4;
        rb_vert(s, x0 + cx * sx, y0 + cy * sy, z0 + cz * sz);
    }
    for (int f = 0; f < 6; ++f) {
        rb_tri(s, b + (uint32_t)q[f][0], b + (uint32_t)q[f][1], b + (uint32_t)q[f][2]);
        rb_tri(s, b + (uint32_t)q[f][0], b + (uint32_t)q[f][2], b + (uint32_t)q[f][3]);
    }
}

static inline mdc_mesh *rb_mesh(const rb_soup *s, int cleanup, double weld, mdc_status *st)
{
    mdc_mesh_params p;
    mdc_mesh *m = NULL;
    MDC_MESH_PARAMS_INIT(&p);
    p.cleanup = cleanup;
    p.weld_tolerance = weld;
    *st = mdc_mesh_create(s->v, MDC_FLOAT64, s->nv, 0, s->t, s->nf, &p, &m, NULL);
    return m;
}

static inline mdc_shape *rb_shape(const char *name, uint64_t faces)
{
    mdc_shape_params sp;
    mdc_shape *sh = NULL;
    MDC_SHAPE_PARAMS_INIT(&sp);
    sp.target_faces = faces;
    if (mdc_shape_generate(name, &sp, &sh, NULL) != MDC_OK) return NULL;
    return sh;
}

/* A shape as a soup (to be changed or scaled). */
static inline void rb_soup_of_shape(const mdc_shape *sh, rb_soup *s)
{
    memset(s, 0, sizeof *s);
    for (size_t v = 0; v < sh->vertex_count; ++v)
        rb_vert(s, sh->positions[3 * v], sh->positions[3 * v + 1], sh->positions[3 * v + 2]);
    for (size_t f = 0; f < sh->triangle_count; ++f)
        rb_tri(s, sh->triangles[3 * f], sh->triangles[3 * f + 1], sh->triangles[3 * f + 2]);
}

/* ---- a sensible decomposition ------------------------------------------------ */

/* What any decomposition that finished must satisfy: every input face
 * labelled below the component count; components as CSR agreeing with the
 * labels; no empty component; every component within one part of the mesh
 * (the input faces that stand for no kept triangle aside); at least one
 * component per part. Returns 1 when all holds, else prints why. */
static inline int rb_sensible(const mdc_mesh *m, const mdc_decomp *d)
{
    const size_t inf = mdc_mesh_input_face_count(m), nc = mdc_decomp_component_count(d);
    const uint32_t *lab = mdc_decomp_face_labels(d), *off = NULL, *items = mdc_decomp_component_faces(d, &off);
    const uint32_t *ifm = mdc_mesh_input_face_map(m), *parts = mdc_mesh_triangle_parts(m);
    const size_t np = mdc_mesh_part_count(m);
    unsigned char *part_seen = (unsigned char *)calloc(np + 1, 1);
    int ok = 1;
#define RB_WHY_(cond, ...)               \
    if (!(cond)) {                       \
        printf("  not sensible: ");      \
        printf(__VA_ARGS__);             \
        printf("\n");                    \
        ok = 0;                          \
        goto out;                        \
    }
    RB_WHY_(part_seen != NULL, "out of memory");
    RB_WHY_(nc >= 1 && lab && items && off, "%zu components, labels %p", nc, (const void *)lab);
    for (size_t f = 0; f < inf; ++f) RB_WHY_(lab[f] < nc, "face %zu has label %u of %zu", f, lab[f], nc);
    RB_WHY_(off[0] == 0 && off[nc] == inf, "offsets end at %u, %zu faces", off[nc], inf);
    for (size_t c = 0; c < nc; ++c) {
        mdc_component_info ci;
        ci.struct_size = sizeof ci;
        RB_WHY_(mdc_decomp_get_component(d, c, &ci) == MDC_OK, "no info for component %zu", c);
        RB_WHY_(off[c + 1] > off[c], "component %zu is empty", c);
        RB_WHY_(ci.faces == off[c + 1] - off[c], "component %zu: %llu faces, %u listed", c,
                (unsigned long long)ci.faces, off[c + 1] - off[c]);
        for (uint32_t k = off[c]; k < off[c + 1]; ++k) {
            const uint32_t f = items[k];
            RB_WHY_(f < inf && lab[f] == c, "component %zu lists face %u labelled %u", c, f, f < inf ? lab[f] : 0);
            if (ifm[f] == MDC_MESH_NONE) continue;
            RB_WHY_(parts[ifm[f]] == ci.part, "component %zu (part %u) holds face %u of part %u", c, ci.part, f,
                    parts[ifm[f]]);
        }
        if (ci.part < np) part_seen[ci.part] = 1;
    }
    for (size_t p = 0; p < np; ++p) RB_WHY_(part_seen[p], "part %zu has no component", p);
out:
#undef RB_WHY_
    free(part_seen);
    return ok;
}

/* Decomposes with the defaults; NULL (and *st) on failure. */
static inline mdc_decomp *rb_decompose(const mdc_mesh *m, mdc_status *st)
{
    mdc_decomp *d = NULL;
    mdc_diag diag;
    *st = mdc_decompose(m, NULL, &d, &diag);
    if (*st != MDC_OK) printf("  mdc_decompose: %s: %s\n", mdc_status_name(*st), diag.message);
    return d;
}

#endif /* MDC_ROBUST_COMMON_H */
