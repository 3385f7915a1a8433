/* Surfaces of revolution (capsule, step, neck, dumbbell, torus) tessellated
 * ring by ring with near-equilateral triangles and exact sharp corners.
 *
 * Based on: the generalized cylinders of T. O. Binford, "Visual perception
 * by computer", IEEE Conf. Systems and Control, 1971 (a profile r(t) swept
 * along an axis); rings of 2 pi r / h vertices spaced h sqrt(3)/2 along the
 * profile, staggered by half a step, give equilateral triangles on the
 * sides, polar-disk rings on flat caps and a valence-5 or 6 pole; the zip
 * between rings of different counts is the greedy merge of R. Fuchs,
 * Z. M. Kedem, S. P. Uselton, "Optimal surface reconstruction from planar
 * contours", CACM 20(10), 1977, taken in angle order. */
#include "shapes.h"

#include <math.h>
#include <string.h>

MDC__SHAPES_NO_CONTRACT

#define TWO_PI 6.283185307179586
#define NECK_TABLE 512
#define MAX_PIECES 12

typedef enum piece_kind { SEG, ARC, NECK } piece_kind;

/* A piece of the profile in the (z, rho) half-plane. */
typedef struct piece {
    piece_kind kind;
    uint32_t label;
    int corner;      /* a ring must lie at the piece's start */
    double p0[2], p1[2];     /* SEG: ends; NECK: z range in p0[0], p1[0] */
    double c[2], r, t0, t1;  /* ARC: c + r (cos t, sin t), t from t0 to t1 */
    double len;
    double cum[NECK_TABLE + 1]; /* NECK: arc length at uniform z steps */
} piece;

typedef struct profile {
    piece pc[MAX_PIECES];
    size_t n;
    int closed; /* a loop (torus) rather than pole to pole */
    /* NECK: rho = R (1 - a (1 - u^2)^2), u = (z - zc) / w */
    double neck_R, neck_a, neck_zc, neck_w;
} profile;

typedef struct sample {
    double z, rho;
    uint32_t label; /* of the interval that starts here */
    uint32_t count; /* ring vertices (1 at a pole) */
    uint32_t first; /* index of its first vertex */
} sample;

/* Lengths and ring radii are rounded to a 2^-30 grid before they decide a
 * count, so that the last bits of sin and cos cannot change the topology. */
static double quantize(double x) { return floor(x * 1073741824.0 + 0.5) / 1073741824.0; }

static double neck_rho(const profile *pf, double z)
{
    double u = (z - pf->neck_zc) / pf->neck_w, b;
    if (u <= -1.0 || u >= 1.0) return pf->neck_R;
    b = 1.0 - u * u;
    return pf->neck_R * (1.0 - pf->neck_a * b * b);
}

static piece *add_piece(profile *pf, piece_kind kind, uint32_t label, int corner)
{
    piece *p = &pf->pc[pf->n++];
    memset(p, 0, sizeof *p);
    p->kind = kind;
    p->label = label;
    p->corner = corner;
    return p;
}

static void seg(profile *pf, uint32_t label, int corner, double z0, double r0, double z1, double r1)
{
    piece *p = add_piece(pf, SEG, label, corner);
    p->p0[0] = z0;
    p->p0[1] = r0;
    p->p1[0] = z1;
    p->p1[1] = r1;
    p->len = quantize(sqrt((z1 - z0) * (z1 - z0) + (r1 - r0) * (r1 - r0)));
}

static void arc(profile *pf, uint32_t label, int corner, double cz, double cr, double r, double t0,
                double t1)
{
    piece *p = add_piece(pf, ARC, label, corner);
    p->c[0] = cz;
    p->c[1] = cr;
    p->r = r;
    p->t0 = t0;
    p->t1 = t1;
    p->len = quantize(fabs(t1 - t0) * r);
}

static void neck(profile *pf, uint32_t label, int corner, double z0, double z1)
{
    piece *p = add_piece(pf, NECK, label, corner);
    double prev_r = neck_rho(pf, z0), acc = 0.0, dz = (z1 - z0) / NECK_TABLE;
    p->p0[0] = z0;
    p->p1[0] = z1;
    p->cum[0] = 0.0;
    for (int i = 1; i <= NECK_TABLE; ++i) {
        double r = neck_rho(pf, z0 + dz * i);
        acc += sqrt(dz * dz + (r - prev_r) * (r - prev_r));
        p->cum[i] = acc;
        prev_r = r;
    }
    p->len = quantize(acc);
}

static void piece_point(const profile *pf, const piece *p, double s, double *z, double *rho)
{
    double u = p->len > 0.0 ? s / p->len : 0.0;
    u = u < 0.0 ? 0.0 : u > 1.0 ? 1.0 : u;
    *z = *rho = 0.0;
    switch (p->kind) {
    case SEG:
        *z = p->p0[0] + u * (p->p1[0] - p->p0[0]);
        *rho = p->p0[1] + u * (p->p1[1] - p->p0[1]);
        return;
    case ARC: {
        double t = p->t0 + u * (p->t1 - p->t0);
        *z = p->c[0] + p->r * cos(t);
        *rho = p->c[1] + p->r * sin(t);
        return;
    }
    case NECK: {
        double target = u * p->cum[NECK_TABLE], f;
        int lo = 0, hi = NECK_TABLE;
        while (hi - lo > 1) {
            int mid = (lo + hi) / 2;
            if (p->cum[mid] <= target) lo = mid;
            else hi = mid;
        }
        f = p->cum[hi] > p->cum[lo] ? (target - p->cum[lo]) / (p->cum[hi] - p->cum[lo]) : 0.0;
        *z = p->p0[0] + (p->p1[0] - p->p0[0]) * ((double)lo + f) / NECK_TABLE;
        *rho = neck_rho(pf, *z);
        return;
    }
    }
}

/* Builds the profile of a shape; 0 for an unknown name. Dimensions are in
 * docs/shapes.md. */
static int make_profile(const char *name, profile *pf)
{
    const double pi = 3.141592653589793, half = 1.5707963267948966;
    memset(pf, 0, sizeof *pf);
    if (strcmp(name, "capsule") == 0) {
        /* radius 0.5, straight part 2 */
        arc(pf, 0, 1, 0.0, 0.0, 0.5, pi, half);
        seg(pf, 0, 0, 0.0, 0.5, 2.0, 0.5);
        arc(pf, 0, 0, 2.0, 0.0, 0.5, half, 0.0);
    } else if (strcmp(name, "step") == 0) {
        /* radius 0.5 over z in [0, 2], then radius 1 over [2, 4]: the flat
         * annulus at z = 2 is the bottom of the wide part */
        seg(pf, 0, 1, 0.0, 0.0, 0.0, 0.5);
        seg(pf, 0, 1, 0.0, 0.5, 2.0, 0.5);
        seg(pf, 1, 1, 2.0, 0.5, 2.0, 1.0);
        seg(pf, 1, 1, 2.0, 1.0, 4.0, 1.0);
        seg(pf, 1, 1, 4.0, 1.0, 4.0, 0.0);
    } else if (strcmp(name, "neck") == 0) {
        /* radius 0.5 over z in [0, 4], narrowing to 0.2 at z = 2 */
        pf->neck_R = 0.5;
        pf->neck_a = 0.6;
        pf->neck_zc = 2.0;
        pf->neck_w = 0.7;
        arc(pf, 0, 1, 0.0, 0.0, 0.5, pi, half);
        seg(pf, 0, 0, 0.0, 0.5, 1.3, 0.5);
        neck(pf, 0, 0, 1.3, 2.0);
        neck(pf, 1, 1, 2.0, 2.7);
        seg(pf, 1, 0, 2.7, 0.5, 4.0, 0.5);
        arc(pf, 1, 0, 4.0, 0.0, 0.5, half, 0.0);
    } else if (strcmp(name, "dumbbell") == 0) {
        /* balls of radius 0.5 centred at z = -1 and 1, a bar of radius
         * 0.18 with fillets of radius 0.12; each ball ends half-way round
         * its fillet, in the crease a person cuts along */
        const double R = 0.5, rb = 0.18, rf = 0.12, zc = 1.0;
        double dz = sqrt((R + rf) * (R + rf) - (rb + rf) * (rb + rf));
        double tb = atan2(rb + rf, dz); /* ball angle of the tangent point */
        double zf = -zc + dz;           /* fillet centre (bottom) */
        double f0 = tb - pi, f1 = -half, fm = 0.5 * (f0 + f1);
        /* the top fillet mirrors the bottom one: angle t becomes pi - t */
        double tm = -0.5 * (half + tb);
        arc(pf, 0, 1, -zc, 0.0, R, pi, tb);
        arc(pf, 0, 0, zf, rb + rf, rf, f0, fm);
        arc(pf, 1, 1, zf, rb + rf, rf, fm, f1);
        seg(pf, 1, 0, zf, rb, -zf, rb);
        arc(pf, 1, 0, -zf, rb + rf, rf, -half, tm);
        arc(pf, 2, 1, -zf, rb + rf, rf, tm, -tb);
        arc(pf, 2, 0, zc, 0.0, R, pi - tb, 0.0);
    } else if (strcmp(name, "torus") == 0) {
        /* major radius 1, tube radius 0.35 */
        arc(pf, 0, 1, 0.0, 1.0, 0.35, half, half - TWO_PI);
        pf->closed = 1;
    } else {
        return 0;
    }
    return 1;
}

/* Samples the profile: groups of pieces between forced rings are divided
 * evenly by arc length, about ds apart. Fills s (when not NULL) and returns
 * the number of samples. */
static size_t sample_profile(const profile *pf, double ds, sample *s)
{
    size_t count = 0, g0 = 0;
    while (g0 < pf->n) {
        size_t g1 = g0 + 1;
        double len = pf->pc[g0].len, at = 0.0;
        uint64_t steps;
        size_t pi = g0;
        while (g1 < pf->n && !pf->pc[g1].corner) len += pf->pc[g1++].len;
        steps = (uint64_t)floor(len / ds + 0.5);
        if (steps < 1) steps = 1;
        for (uint64_t i = 0; i < steps; ++i) {
            double target = len * (double)i / (double)steps;
            while (pi + 1 < g1 && at + pf->pc[pi].len <= target) at += pf->pc[pi++].len;
            if (s) {
                piece_point(pf, &pf->pc[pi], target - at, &s[count].z, &s[count].rho);
                s[count].label = pf->pc[pi].label;
            }
            ++count;
        }
        g0 = g1;
    }
    if (!pf->closed) {
        /* the end pole */
        if (s) {
            const piece *p = &pf->pc[pf->n - 1];
            piece_point(pf, p, p->len, &s[count].z, &s[count].rho);
            s[count].label = p->label;
        }
        ++count;
    }
    return count;
}

static uint32_t ring_count(double rho, double h)
{
    double n = floor(TWO_PI * quantize(rho) / h + 0.5);
    return n < 3.0 ? 3u : (uint32_t)n;
}

/* Faces for spacing h, without building anything. */
static double count_faces(const profile *pf, double h, sample *s, size_t ns)
{
    double faces = 0.0;
    for (size_t i = 0; i < ns; ++i) s[i].count = (!pf->closed && (i == 0 || i + 1 == ns)) ? 1 : ring_count(s[i].rho, h);
    for (size_t i = 0; i + 1 < ns + (size_t)pf->closed; ++i) {
        const sample *a = &s[i], *b = &s[(i + 1) % ns];
        faces += (a->count == 1 || b->count == 1) ? (double)(a->count + b->count - 1)
                                                  : (double)(a->count + b->count);
    }
    return faces;
}

int mdc__shape_revolution(const mdc__alloc *al, const char *name, double target_faces,
                          mdc__tmesh *m, uint32_t **labels_out)
{
    profile *pf;
    sample *s = NULL;
    uint32_t *labels = NULL;
    double area = 0.0, h, best_h, best_err = 1e300;
    size_t ns = 0, nv = 0, nf = 0;
    int ok = 0;
    const double c30 = 0.8660254037844386;

    pf = (profile *)mdc__malloc(al, sizeof *pf);
    if (!pf) return 0;
    if (!make_profile(name, pf)) {
        mdc__free(al, pf);
        return -1;
    }
    /* Pappus: the area is 2 pi times the integral of rho along the profile */
    for (size_t i = 0; i < pf->n; ++i) {
        const piece *p = &pf->pc[i];
        for (int k = 0; k < 64; ++k) {
            double z, r0, r1;
            piece_point(pf, p, p->len * k / 64.0, &z, &r0);
            piece_point(pf, p, p->len * (k + 1) / 64.0, &z, &r1);
            area += TWO_PI * 0.5 * (r0 + r1) * p->len / 64.0;
        }
    }
    /* equilateral triangles of side h have area h^2 sqrt(3)/4 */
    h = sqrt(area / (target_faces * c30 * 0.5));
    best_h = h;
    for (int it = 0; it < 12; ++it) {
        double faces;
        ns = sample_profile(pf, h * c30, NULL);
        mdc__free(al, s);
        s = (sample *)mdc__malloc_array(al, ns, sizeof *s);
        if (!s) goto done;
        sample_profile(pf, h * c30, s);
        faces = count_faces(pf, h, s, ns);
        if (fabs(faces - target_faces) < best_err) {
            best_err = fabs(faces - target_faces);
            best_h = h;
        }
        h *= sqrt(faces / target_faces);
    }
    h = quantize(best_h);
    ns = sample_profile(pf, h * c30, NULL);
    mdc__free(al, s);
    s = (sample *)mdc__malloc_array(al, ns, sizeof *s);
    if (!s) goto done;
    sample_profile(pf, h * c30, s);
    nf = (size_t)count_faces(pf, h, s, ns);
    for (size_t i = 0; i < ns; ++i) {
        s[i].first = (uint32_t)nv;
        nv += s[i].count;
    }
    labels = (uint32_t *)mdc__malloc_array(al, nf, sizeof(uint32_t));
    if (!labels || !mdc__tmesh_reserve(al, m, nv, nf)) goto done;
    m->nv = nv;
    m->nf = 0;
    for (size_t i = 0; i < ns; ++i) {
        /* stagger neighbouring rings by half a step */
        double phase = (i & 1) ? 0.5 : 0.0;
        for (uint32_t j = 0; j < s[i].count; ++j) {
            double* p = m->pos + 3 * (s[i].first + j);
            if (s[i].count == 1) {
                p[0] = p[1] = 0.0;
            } else {
                double t = TWO_PI * ((double)j + phase) / (double)s[i].count;
                p[0] = s[i].rho * cos(t);
                p[1] = s[i].rho * sin(t);
            }
            p[2] = s[i].z;
        }
    }
    for (size_t i = 0; i + 1 < ns + (size_t)pf->closed; ++i) {
        const sample *A = &s[i], *B = &s[(i + 1) % ns];
        uint32_t na = A->count, nb = B->count, *t;
        uint64_t pa = (i & 1), pb = ((i + 1) % ns) & 1; /* doubled phases */
        if (na == 1) {
            for (uint32_t j = 0; j < nb; ++j) {
                t = m->tri + 3 * m->nf;
                t[0] = A->first;
                t[1] = B->first + (j + 1) % nb;
                t[2] = B->first + j;
                labels[m->nf++] = A->label;
            }
            continue;
        }
        if (nb == 1) {
            for (uint32_t j = 0; j < na; ++j) {
                t = m->tri + 3 * m->nf;
                t[0] = A->first + j;
                t[1] = A->first + (j + 1) % na;
                t[2] = B->first;
                labels[m->nf++] = A->label;
            }
            continue;
        }
        {
            uint32_t ia = 0, ib = 0;
            while (ia < na || ib < nb) {
                /* compare the angles of the next vertices exactly, in
                 * integers: (ia + 1 + phase_a) / na against the same of b */
                int advance_a = ib == nb ||
                                (ia < na && (2 * (uint64_t)(ia + 1) + pa) * nb <
                                                (2 * (uint64_t)(ib + 1) + pb) * na);
                t = m->tri + 3 * m->nf;
                if (advance_a) {
                    t[0] = A->first + ia % na;
                    t[1] = A->first + (ia + 1) % na;
                    t[2] = B->first + ib % nb;
                    ++ia;
                } else {
                    t[0] = A->first + ia % na;
                    t[1] = B->first + (ib + 1) % nb;
                    t[2] = B->first + ib % nb;
                    ++ib;
                }
                labels[m->nf++] = A->label;
            }
        }
    }
    *labels_out = labels;
    labels = NULL;
    ok = 1;
done:
    mdc__free(al, pf);
    mdc__free(al, s);
    mdc__free(al, labels);
    return ok;
}
