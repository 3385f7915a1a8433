/* Software renderer: z-buffered rasterization of raw triangle arrays into an
 * RGBA8 image, with a label palette, overlay lines, outlines, view grids and
 * supersampling.
 *
 * Based on:
 *  - J. Pineda, "A Parallel Algorithm for Polygon Rasterization", SIGGRAPH
 *    1988 (edge functions over a clamped bounding box).
 *  - C. A. Burns, W. A. Hunt, "The Visibility Buffer: A Cache-Friendly
 *    Approach to Deferred Shading", JCGT 2(2), 2013 (rasterize triangle ids,
 *    shade each sample once).
 *  - B. T. Phong, "Illumination for Computer Generated Pictures", CACM 18(6),
 *    1975; J. F. Blinn, "Models of Light Reflection for Computer Synthesized
 *    Pictures", SIGGRAPH 1977.
 *  - IEC 61966-2-1 (sRGB transfer function), so that shading happens in
 *    linear light.
 */
#include "render.h"
#include "io.h" /* mdc__label_color: the palette the writers use too */

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NONE_ID UINT32_MAX
/* Samples per band buffer: bounds scratch memory (12 bytes a sample) for
 * any image size and supersampling factor. */
#define BAND_SAMPLES ((size_t)1 << 20)
#define MAX_VIEWS 16u
#define MAX_SUPERSAMPLE 8u
#define TILE_W 32 /* samples of a band row per tile of raster_band() */
#define MAX_LINE_WIDTH 256.0
/* recolouring draws on at least this many palette entries */
#define PALETTE_MIN 12u

/* ---- palette ------------------------------------------------------------- */

static double srgb_encode(double c)
{
    if (c <= 0.0031308) return 12.92 * c;
    return 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

static double srgb_decode(double c)
{
    if (c <= 0.04045) return c / 12.92;
    return pow((c + 0.055) / 1.055, 2.4);
}

void mdc_render_label_color(uint32_t label, unsigned char rgb[3])
{
    if (rgb) mdc__label_color(label, rgb);
}

/* ---- label recolouring ---------------------------------------------------- */

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/* Index of v in the sorted array a[n] (v must be present). */
static size_t find_u32(const uint32_t *a, size_t n, uint32_t v)
{
    size_t lo = 0, hi = n;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (a[mid] <= v)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

int mdc__recolor_labels(const mdc__alloc *al, const uint32_t *tri, size_t nf,
                        const uint32_t *labels, uint32_t **out_labels)
{
    uint32_t *uniq = NULL, *out = NULL, *color = NULL;
    uint64_t *slot_key = NULL, *pairs = NULL;
    uint32_t *slot_lab = NULL, *stamp = NULL, *vlab = NULL;
    unsigned char *vstate = NULL; /* per vertex: 0 no label yet, 1 one label, 2 more */
    size_t *adj_off = NULL, *uses = NULL;
    size_t nu = 0, npairs = 0, cap = 0, mask, nslots, ne, maxdeg = 0, ncolors, nvert = 0;
    int ok = 0;

    uniq = (uint32_t *)mdc__malloc_array(al, nf, sizeof *uniq);
    out = (uint32_t *)mdc__malloc_array(al, nf, sizeof *out);
    if (!uniq || !out) goto done;
    /* the distinct labels, sorted: a radix sort (bytes from the lowest,
     * `out` as its second buffer) costs a few passes where qsort cost
     * log2(nf) compares a label */
    {
        uint32_t *src = uniq, *dst = out;
        size_t n = 0;
        /* a run of equal labels (faces of a part often come together)
         * adds one entry: sorting then removing repeats is unchanged */
        for (size_t f = 0; f < nf; ++f)
            if (labels[f] != UINT32_MAX && (n == 0 || uniq[n - 1] != labels[f])) uniq[n++] = labels[f];
        for (int shift = 0; shift < 32; shift += 8) {
            size_t count[257] = {0};
            uint32_t *tmp;
            for (size_t i = 0; i < n; ++i) count[((src[i] >> shift) & 0xffu) + 1]++;
            for (int b = 0; b < 256; ++b) count[b + 1] += count[b];
            for (size_t i = 0; i < n; ++i) dst[count[(src[i] >> shift) & 0xffu]++] = src[i];
            tmp = src;
            src = dst;
            dst = tmp;
        }
        /* four passes leave the sorted labels back in uniq */
        for (size_t i = 0; i < n; ++i)
            if (nu == 0 || uniq[nu - 1] != uniq[i]) uniq[nu++] = uniq[i];
    }

    /* Only an edge whose two ends each touch triangles of two labels can
     * join two labels: the others are left out of the edge table, which
     * on a mesh of few parts is then a small fraction of its edges. */
    if (!mdc__mul_ok(nf, 3, &ne)) goto done;
    for (size_t i = 0; i < ne; ++i)
        if (tri[i] >= nvert) nvert = (size_t)tri[i] + 1;
    vlab = (uint32_t *)mdc__malloc_array(al, nvert ? nvert : 1, sizeof *vlab);
    vstate = (unsigned char *)mdc__calloc_array(al, nvert ? nvert : 1, 1);
    if (!vlab || !vstate) goto done;
    for (size_t f = 0; f < nf; ++f) {
        uint32_t lab = labels[f];
        if (lab == UINT32_MAX) continue;
        for (int k = 0; k < 3; ++k) {
            uint32_t v = tri[3 * f + (size_t)k];
            if (vstate[v] == 0) {
                vstate[v] = 1;
                vlab[v] = lab;
            } else if (vlab[v] != lab) {
                vstate[v] = 2;
            }
        }
    }
    ne = 0;
    for (size_t f = 0; f < nf; ++f) {
        if (labels[f] == UINT32_MAX) continue;
        for (int k = 0; k < 3; ++k) {
            uint32_t a = tri[3 * f + (size_t)k], b = tri[3 * f + (size_t)(k + 1) % 3];
            if (a != b && vstate[a] == 2 && vstate[b] == 2) ++ne;
        }
    }

    /* Edges to labels through an open-addressing table keyed by the sorted
     * vertex pair; an edge seen again with another label joins the two. */
    nslots = 16;
    while (nslots < 2 * ne) {
        if (nslots > SIZE_MAX / 4) goto done;
        nslots *= 2;
    }
    mask = nslots - 1;
    slot_key = (uint64_t *)mdc__malloc_array(al, nslots, sizeof *slot_key);
    slot_lab = (uint32_t *)mdc__malloc_array(al, nslots, sizeof *slot_lab);
    if (!slot_key || !slot_lab) goto done;
    for (size_t i = 0; i < nslots; ++i) slot_key[i] = UINT64_MAX;
    for (size_t f = 0; f < nf; ++f) {
        uint32_t lab = labels[f];
        if (lab == UINT32_MAX) continue;
        for (int k = 0; k < 3; ++k) {
            uint32_t a = tri[3 * f + (size_t)k], b = tri[3 * f + (size_t)(k + 1) % 3];
            uint64_t key;
            size_t h;
            if (a == b || vstate[a] != 2 || vstate[b] != 2) continue;
            key = a < b ? ((uint64_t)a << 32 | b) : ((uint64_t)b << 32 | a);
            h = (size_t)mdc__hash64(key) & mask;
            while (slot_key[h] != UINT64_MAX && slot_key[h] != key) h = (h + 1) & mask;
            if (slot_key[h] == UINT64_MAX) {
                slot_key[h] = key;
                slot_lab[h] = lab;
            } else if (slot_lab[h] != lab) {
                uint64_t x = find_u32(uniq, nu, lab), y = find_u32(uniq, nu, slot_lab[h]);
                if (npairs + 2 > cap) {
                    size_t ncap = cap ? cap * 2 : 256;
                    uint64_t *np = (uint64_t *)mdc__realloc_array(al, pairs, ncap, sizeof *np);
                    if (!np) goto done;
                    pairs = np;
                    cap = ncap;
                }
                pairs[npairs++] = x << 32 | y;
                pairs[npairs++] = y << 32 | x;
            }
        }
    }
    mdc__free(al, slot_key);
    slot_key = NULL;
    mdc__free(al, slot_lab);
    slot_lab = NULL;
    if (npairs) {
        /* one entry per neighbour: degrees then bound the palette */
        size_t k = 1;
        qsort(pairs, npairs, sizeof *pairs, cmp_u64);
        for (size_t i = 1; i < npairs; ++i)
            if (pairs[i] != pairs[k - 1]) pairs[k++] = pairs[i];
        npairs = k;
    }

    adj_off = (size_t *)mdc__calloc_array(al, nu + 1, sizeof *adj_off);
    color = (uint32_t *)mdc__malloc_array(al, nu ? nu : 1, sizeof *color);
    stamp = (uint32_t *)mdc__malloc_array(al, nu + PALETTE_MIN + 1, sizeof *stamp);
    uses = (size_t *)mdc__calloc_array(al, nu + PALETTE_MIN + 1, sizeof *uses);
    if (!adj_off || !color || !stamp || !uses) goto done;
    for (size_t i = 0; i < npairs; ++i) adj_off[(pairs[i] >> 32) + 1]++;
    for (size_t i = 0; i < nu; ++i) {
        if (adj_off[i + 1] > maxdeg) maxdeg = adj_off[i + 1];
        adj_off[i + 1] += adj_off[i];
    }
    /* Enough entries that every label has a free one; at least the first
     * dozen, whose colours are the most distinct. Among the entries no
     * coloured neighbour has, take the least used so far: parts that do
     * not touch (the legs of an animal) then get different colours too,
     * not only neighbours. */
    ncolors = maxdeg + 1 > PALETTE_MIN ? maxdeg + 1 : PALETTE_MIN;
    for (size_t i = 0; i < ncolors; ++i) stamp[i] = UINT32_MAX;
    for (size_t u = 0; u < nu; ++u) {
        size_t best = SIZE_MAX;
        for (size_t i = adj_off[u]; i < adj_off[u + 1]; ++i) {
            uint32_t v = (uint32_t)(pairs[i] & 0xffffffffu);
            if (v < u) stamp[color[v]] = (uint32_t)u;
        }
        for (size_t c = 0; c < ncolors; ++c)
            if (stamp[c] != (uint32_t)u && (best == SIZE_MAX || uses[c] < uses[best])) best = c;
        color[u] = (uint32_t)best;
        uses[best]++;
    }
    {
        uint32_t last = UINT32_MAX, last_color = UINT32_MAX;
        for (size_t f = 0; f < nf; ++f) {
            if (labels[f] != UINT32_MAX && labels[f] != last) {
                last = labels[f];
                last_color = color[find_u32(uniq, nu, last)];
            }
            out[f] = labels[f] == UINT32_MAX ? UINT32_MAX : last_color;
        }
    }
    *out_labels = out;
    out = NULL;
    ok = 1;
done:
    mdc__free(al, uniq);
    mdc__free(al, out);
    mdc__free(al, color);
    mdc__free(al, adj_off);
    mdc__free(al, stamp);
    mdc__free(al, uses);
    mdc__free(al, slot_key);
    mdc__free(al, slot_lab);
    mdc__free(al, pairs);
    mdc__free(al, vlab);
    mdc__free(al, vstate);
    return ok;
}

/* ---- images -------------------------------------------------------------- */

static mdc_status check_size(uint32_t w, uint32_t h, mdc_diag *diag)
{
    if (w == 0 || h == 0)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "image size %ux%u has a zero side", (unsigned)w, (unsigned)h);
    if (w > MDC_IMAGE_MAX_SIDE || h > MDC_IMAGE_MAX_SIDE)
        return mdc__fail_simple(diag, MDC_ERROR_LIMIT_EXCEEDED,
                                "image size %ux%u is above the limit %u", (unsigned)w,
                                (unsigned)h, MDC_IMAGE_MAX_SIDE);
    return MDC_OK;
}

mdc_status mdc_image_create(uint32_t width, uint32_t height, const unsigned char *rgba,
                            const mdc_allocator *allocator, mdc_image *out,
                            mdc_diag *diag)
{
    mdc__alloc al;
    mdc_status st;
    unsigned char *px;
    size_t stride, bytes;
    if (!out) return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "out is NULL");
    if (!mdc__alloc_init(&al, allocator))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "allocator lacks one of its functions");
    if ((st = check_size(width, height, diag)) != MDC_OK) return st;
    stride = (size_t)width * 4;
    if (!mdc__mul_ok(stride, height, &bytes) ||
        !(px = (unsigned char *)mdc__malloc(&al, bytes)))
        return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "no memory for a %ux%u image",
                                (unsigned)width, (unsigned)height);
    for (size_t i = 0; i < bytes; i += 4) {
        px[i + 0] = rgba ? rgba[0] : 0;
        px[i + 1] = rgba ? rgba[1] : 0;
        px[i + 2] = rgba ? rgba[2] : 0;
        px[i + 3] = rgba ? rgba[3] : 0;
    }
    out->width = width;
    out->height = height;
    out->stride = stride;
    out->pixels = px;
    out->allocator = al.a;
    mdc__diag_ok(diag);
    return MDC_OK;
}

void mdc_image_free(mdc_image *image)
{
    if (!image) return;
    if (image->pixels && image->allocator.free_fn)
        image->allocator.free_fn(image->allocator.user, image->pixels);
    memset(image, 0, sizeof *image);
}

/* ---- parameters ------------------------------------------------------------ */

static void set4(unsigned char *d, int r, int g, int b, int a)
{
    d[0] = (unsigned char)r;
    d[1] = (unsigned char)g;
    d[2] = (unsigned char)b;
    d[3] = (unsigned char)a;
}

void mdc_render_params_init(mdc_render_params *p, size_t struct_size)
{
    mdc_render_params d;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.width = 800;
    d.height = 600;
    d.base_rgb[0] = 200;
    d.base_rgb[1] = 200;
    d.base_rgb[2] = 205;
    set4(d.background, 255, 255, 255, 255);
    d.shading = MDC_SHADING_SMOOTH;
    set4(d.outline_rgba, 30, 30, 30, 255);
    set4(d.wire_rgba, 40, 40, 40, 110);
    d.wire_width = 0.75;
    d.auto_view = 1;
    d.azimuth = 30.0;
    d.elevation = 20.0;
    d.up_axis = 1;
    d.projection = MDC_PROJECTION_ORTHOGRAPHIC;
    d.fov_degrees = 30.0;
    d.margin = 0.04;
    d.zoom = 1.0;
    d.views = 1;
    d.supersample = 1;
    set4(d.line_style[0].rgba, 215, 25, 28, 255);
    d.line_style[0].width = 2.5;
    d.line_style[0].dash = 0.0;
    set4(d.line_style[1].rgba, 30, 90, 220, 255);
    d.line_style[1].width = 1.25;
    d.line_style[1].dash = 4.0;
    d.line_depth = MDC_LINES_DEPTH_TEST;
    d.line_depth_bias = 0.005;
    d.xray_alpha = 0.3;
    if (!p) return;
    if (struct_size > sizeof d) struct_size = sizeof d;
    memcpy(p, &d, struct_size);
    if (struct_size >= sizeof(size_t)) p->struct_size = struct_size;
}

static int finite_in(double v, double lo, double hi) { return v >= lo && v <= hi; }

static mdc_status check_params(const mdc_render_params *p, mdc_diag *diag)
{
    mdc_status st = check_size(p->width, p->height, diag);
    if (st != MDC_OK) return st;
#define BAD_(cond, ...) \
    if (cond) return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, __VA_ARGS__)
    BAD_(p->face_rgb && p->face_labels, "give face_rgb or face_labels, not both");
    BAD_(p->views < 1 || p->views > MAX_VIEWS, "views is %u; 1 to %u", (unsigned)p->views,
         MAX_VIEWS);
    BAD_(p->supersample < 1 || p->supersample > MAX_SUPERSAMPLE, "supersample is %u; 1 to %u",
         (unsigned)p->supersample, MAX_SUPERSAMPLE);
    BAD_(p->shading != MDC_SHADING_SMOOTH && p->shading != MDC_SHADING_FLAT &&
             p->shading != MDC_SHADING_NONE,
         "unknown shading %d", (int)p->shading);
    BAD_(p->projection != MDC_PROJECTION_ORTHOGRAPHIC &&
             p->projection != MDC_PROJECTION_PERSPECTIVE,
         "unknown projection %d", (int)p->projection);
    BAD_(p->line_depth != MDC_LINES_DEPTH_TEST && p->line_depth != MDC_LINES_XRAY &&
             p->line_depth != MDC_LINES_ON_TOP,
         "unknown line_depth %d", (int)p->line_depth);
    BAD_(p->up_axis < 0 || p->up_axis > 2, "up_axis is %d; 0, 1 or 2", p->up_axis);
    BAD_(!p->auto_view && (!finite_in(p->azimuth, -1e6, 1e6) || !finite_in(p->elevation, -90, 90)),
         "azimuth must be finite and elevation in [-90, 90]");
    BAD_(!finite_in(p->fov_degrees, 1.0, 170.0), "fov_degrees must be in [1, 170]");
    BAD_(!finite_in(p->margin, 0.0, 0.45), "margin must be in [0, 0.45]");
    BAD_(!finite_in(p->zoom, 1e-6, 1e6), "zoom must be in [1e-6, 1e6]");
    BAD_(!finite_in(p->wire_width, 0.0, MAX_LINE_WIDTH), "wire_width must be in [0, 256]");
    BAD_(!finite_in(p->line_depth_bias, 0.0, 1.0), "line_depth_bias must be in [0, 1]");
    BAD_(!finite_in(p->xray_alpha, 0.0, 1.0), "xray_alpha must be in [0, 1]");
    for (int s = 0; s < 2; ++s)
        BAD_(!finite_in(p->line_style[s].width, 0.0, MAX_LINE_WIDTH) ||
                 !finite_in(p->line_style[s].dash, 0.0, 1e6),
             "line_style[%d]: width must be in [0, 256] and dash in [0, 1e6]", s);
    BAD_(p->line_segment_count && (!p->line_segments || !p->line_points),
         "line_segments or line_points is NULL");
#undef BAD_
    return MDC_OK;
}

/* ---- the renderer ---------------------------------------------------------- */

typedef struct view {
    double right[3], up[3], back[3]; /* camera basis in world coordinates */
    int persp;
    double eye;                      /* perspective: eye distance from the centre */
    double scale, cx, cy;            /* screen = centre of viewport + scale * (p - c) */
    int vx0, vy0, vx1, vy1;          /* viewport in samples */
    double dist_lo, dist_hi;         /* range of eye distances of the scene */
} view;

typedef struct ctx {
    const mdc_render_params *p;
    mdc__alloc al;
    const double *pos;
    size_t nv;
    const uint32_t *tri;
    size_t nf;
    int k;                     /* supersampling factor */
    uint32_t sw, sh;           /* image size in samples */
    double center[3], norm;    /* q = (p - center) * norm, q within [-1, 1] */
    unsigned char *vok;        /* nv: finite and used by a triangle */
    double *scr;               /* nv * 3: screen x, y (samples), depth key */
    double *vnormal;           /* nv * 3 (smooth shading) */
    uint32_t *palette_index;   /* nf: recoloured labels, or NULL */
    unsigned char *face_color; /* nf * 3 when faces are coloured, or NULL */
    int line_ok;               /* any finite line point */
    /* band buffers */
    int bx0, by0, bw, bh;      /* band rectangle in samples */
    int cy0, cy1;              /* the band's own rows, without the halo */
    uint32_t *order;           /* nf: triangles by first band */
    uint32_t *active;          /* nf: triangles of the current band */
    size_t *band_off;          /* bands + 1: each band's run of `order` */
    size_t *band_next;         /* bands: filling cursors */
    uint32_t *tri_key;         /* nf: colour key of each triangle (outlines), or NULL */
    uint32_t *pkey;            /* per pixel of a band and a row above and below it: */
    float *pzlo, *pzhi;        /* see pixel_stats() */
    unsigned char *pdone;      /* per pixel of a band: already in the output */
    unsigned char *puni;       /* per pixel, as pkey: its k * k samples hold one id */
    int *rlo, *rhi;            /* per sample row of the band: the first and last
                                * column (from bx0) a triangle's span reached */
    float *tmax;               /* per TILE_W samples of a band row: their farthest
                                * depth once the front faces are drawn */
    int tiles;                 /* tiles per band row */
    struct tri_shade *tscache; /* TS_CACHE prepared triangles (shade_band) */
    int *dlo, *dhi;            /* per buffer row: the columns that may hold
                                * writes since they were last cleared */
    float *z;
    uint32_t *id;
    unsigned char *rgba;       /* 4 per sample */
    float lin_of_srgb[256];
    unsigned char srgb_of_lin[4097];
    double light[3], half[3];
} ctx;

static void to_norm(const ctx *c, const double *p, double *q)
{
    q[0] = (p[0] - c->center[0]) * c->norm;
    q[1] = (p[1] - c->center[1]) * c->norm;
    q[2] = (p[2] - c->center[2]) * c->norm;
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static int is_finite3(const double *p)
{
    return isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
}

/* View-space coordinates of a normalized point: x right, y up, and the
 * distance from the eye along the view direction. */
static void view_coords(const view *v, const double *q, double *x, double *y, double *dist)
{
    double vz = dot3(v->back, q);
    *x = dot3(v->right, q);
    *y = dot3(v->up, q);
    if (v->persp) {
        double d = v->eye - vz;
        *dist = d;
        *x /= d;
        *y /= d;
    } else {
        *dist = -vz;
    }
}

/* The depth key stored in the z-buffer: smaller is nearer, and affine in
 * screen space so that it interpolates linearly across a triangle. */
static double depth_key(const view *v, double dist) { return v->persp ? -1.0 / dist : dist; }
static double key_dist(const view *v, double key) { return v->persp ? -1.0 / key : key; }

static void setup_basis(view *v, int up_axis, double az_deg, double el_deg)
{
    double r[3] = {0, 0, 0}, u[3] = {0, 0, 0}, f[3];
    double az = az_deg * (3.14159265358979323846 / 180.0);
    double el = el_deg * (3.14159265358979323846 / 180.0);
    double ca = cos(az), sa = sin(az), ce = cos(el), se = sin(el);
    u[up_axis] = 1.0;
    r[up_axis == 0 ? 1 : 0] = 1.0;
    /* f = r x u completes a right-handed frame (r, u, f) */
    f[0] = r[1] * u[2] - r[2] * u[1];
    f[1] = r[2] * u[0] - r[0] * u[2];
    f[2] = r[0] * u[1] - r[1] * u[0];
    for (int i = 0; i < 3; ++i) {
        double h = sa * r[i] + ca * f[i]; /* horizontal direction to the eye */
        double rt = ca * r[i] - sa * f[i];
        v->back[i] = ce * h + se * u[i];
        v->right[i] = rt;
        v->up[i] = -se * h + ce * u[i];
    }
}

/* Chooses the view for one cell of the grid, fits the scene into its
 * viewport and computes the screen position of every usable vertex. */
static void setup_view(ctx *c, view *v, uint32_t index, const double *ext)
{
    const mdc_render_params *p = c->p;
    uint32_t n = p->views, cols = 1, rows, col, row;
    double az = p->azimuth, el = p->elevation;
    double xlo = DBL_MAX, xhi = -DBL_MAX, ylo = DBL_MAX, yhi = -DBL_MAX;
    double dlo = DBL_MAX, dhi = -DBL_MAX, xr, yr, m, vw, vh, s;
    while (cols * cols < n) ++cols;
    rows = (n + cols - 1) / cols;
    col = index % cols;
    row = index / cols;
    v->vx0 = (int)(p->width * col / cols) * c->k;
    v->vx1 = (int)(p->width * (col + 1) / cols) * c->k;
    v->vy0 = (int)(p->height * row / rows) * c->k;
    v->vy1 = (int)(p->height * (row + 1) / rows) * c->k;

    if (p->auto_view) {
        /* look at the side with the larger silhouette, 30 degrees off it */
        int ri = p->up_axis == 0 ? 1 : 0, fi = 3 - p->up_axis - ri;
        az = ext[ri] >= ext[fi] ? 30.0 : 60.0;
        el = 20.0;
    }
    az += 360.0 * index / n;
    setup_basis(v, p->up_axis, az, el);
    v->persp = p->projection == MDC_PROJECTION_PERSPECTIVE;
    /* normalized points lie in the unit cube: radius sqrt(3) at most */
    v->eye = 1.7320508075688772 / sin(0.5 * p->fov_degrees * (3.14159265358979323846 / 180.0)) +
             1e-3;

    for (size_t i = 0; i < c->nv; ++i) {
        double q[3], x, y, d;
        if (!c->vok[i]) continue;
        to_norm(c, c->pos + 3 * i, q);
        view_coords(v, q, &x, &y, &d);
        c->scr[3 * i] = x;
        c->scr[3 * i + 1] = y;
        c->scr[3 * i + 2] = d;
        if (x < xlo) xlo = x;
        if (x > xhi) xhi = x;
        if (y < ylo) ylo = y;
        if (y > yhi) yhi = y;
        if (d < dlo) dlo = d;
        if (d > dhi) dhi = d;
    }
    for (size_t i = 0; i < p->line_point_count; ++i) {
        double q[3], x, y, d;
        if (!is_finite3(p->line_points + 3 * i)) continue;
        to_norm(c, p->line_points + 3 * i, q);
        view_coords(v, q, &x, &y, &d);
        if (x < xlo) xlo = x;
        if (x > xhi) xhi = x;
        if (y < ylo) ylo = y;
        if (y > yhi) yhi = y;
        if (d < dlo) dlo = d;
        if (d > dhi) dhi = d;
    }
    if (xlo > xhi) xlo = xhi = ylo = yhi = dlo = dhi = 0.0;
    v->dist_lo = dlo;
    v->dist_hi = dhi;
    vw = v->vx1 - v->vx0;
    vh = v->vy1 - v->vy0;
    m = p->margin * (vw < vh ? vw : vh);
    xr = xhi - xlo;
    yr = yhi - ylo;
    if (xr > 0 && yr > 0) {
        double sx = (vw - 2 * m) / xr, sy = (vh - 2 * m) / yr;
        s = sx < sy ? sx : sy;
    } else if (xr > 0) {
        s = (vw - 2 * m) / xr;
    } else if (yr > 0) {
        s = (vh - 2 * m) / yr;
    } else {
        s = 1.0;
    }
    if (!(s > 0)) s = 1.0;
    v->scale = s * p->zoom;
    v->cx = 0.5 * xlo + 0.5 * xhi;
    v->cy = 0.5 * ylo + 0.5 * yhi;
    for (size_t i = 0; i < c->nv; ++i) {
        if (!c->vok[i]) continue;
        c->scr[3 * i] = v->vx0 + 0.5 * vw + v->scale * (c->scr[3 * i] - v->cx);
        c->scr[3 * i + 1] = v->vy0 + 0.5 * vh - v->scale * (c->scr[3 * i + 1] - v->cy);
        c->scr[3 * i + 2] = depth_key(v, c->scr[3 * i + 2]);
    }
}

static void project_point(const ctx *c, const view *v, const double *p, double *out)
{
    double q[3], x, y, d;
    to_norm(c, p, q);
    view_coords(v, q, &x, &y, &d);
    out[0] = v->vx0 + 0.5 * (v->vx1 - v->vx0) + v->scale * (x - v->cx);
    out[1] = v->vy0 + 0.5 * (v->vy1 - v->vy0) - v->scale * (y - v->cy);
    out[2] = depth_key(v, d);
}

/* Clamps [lo, hi] (real sample coordinates of a span, inclusive centres)
 * to integer sample indices within [a, b); returns 0 when empty. Works in
 * doubles and converts only values known to be in range, so that huge or
 * non-finite coordinates cannot overflow. */
static int clamp_span(double lo, double hi, int a, int b, int *i0, int *i1)
{
    double f0, f1;
    int c0, c1;
    if (!(lo <= hi)) return 0;
    f0 = lo - 0.5;
    f1 = hi - 0.5;
    /* ceil(f0) < b and floor(f1) >= a, for integers a and b */
    if (!(f0 <= (double)(b - 1)) || !(f1 >= (double)a)) return 0;
    if (f0 < (double)a) f0 = (double)a;
    if (f1 > (double)(b - 1)) f1 = (double)(b - 1);
    /* ceil and floor by truncation, the values being in range now: the
     * library calls cost more than the rest of a small triangle's setup */
    c0 = (int)f0;
    if ((double)c0 < f0) ++c0;
    c1 = (int)f1;
    if ((double)c1 > f1) --c1;
    if (c0 > c1) return 0;
    *i0 = c0;
    *i1 = c1;
    return 1;
}

static double min3(double a, double b, double c) { return a < b ? (a < c ? a : c) : (b < c ? b : c); }
static double max3(double a, double b, double c) { return a > b ? (a > c ? a : c) : (b > c ? b : c); }

/* Narrows [*lo, *hi] (sample columns) to the columns where g * px + w0 >=
 * -slack can hold, px being the column's centre minus ax (inv_g = 1 / g);
 * the bounds are widened by a sample so that rounding cannot cut a sample
 * the test per sample would keep. NaN and infinite bounds leave them as
 * they are. */
static void span_limit(double g, double inv_g, double w0, double ax, double *lo, double *hi)
{
    double t = (-1e-9 - w0) * inv_g + ax - 0.5;
    if (g > 0.0) {
        if (t - 1.0 > *lo) *lo = t - 1.0;
    } else if (g < 0.0) {
        if (t + 1.0 < *hi) *hi = t + 1.0;
    }
}

/* Writes triangle `id` into the band's depth and id buffers where it is
 * nearer than what is there; of two equal depths the lower id wins, so
 * that the result does not depend on the order triangles come in. */
static void raster_triangle(ctx *c, const double *a, const double *b, const double *d,
                            uint32_t id, int cull, int pass)
{
    double area, inv, ax, ay, bx, by, dx, dy;
    int x0, x1, y0, y1, xs, xe;
    double e1x, e1y, e2x, e2y, za, dzb, dzd, px, wb, wd, i1, i2, i3;
    ax = a[0]; ay = a[1]; bx = b[0]; by = b[1]; dx = d[0]; dy = d[1];
    area = (bx - ax) * (dy - ay) - (by - ay) * (dx - ax);
    /* zero, NaN and infinite areas draw nothing */
    if (!(fabs(area) > 0.0) || !(fabs(area) < DBL_MAX)) return;
    /* y points down, so a triangle counter-clockwise toward the eye has a
     * negative area here */
    if (cull && area > 0.0) return;
    /* front faces in pass 0, back faces in pass 1 (see raster_band) */
    if ((area > 0.0) != (pass == 1)) return;
    if (!clamp_span(min3(ax, bx, dx), max3(ax, bx, dx), c->bx0, c->bx0 + c->bw, &x0, &x1))
        return;
    if (!clamp_span(min3(ay, by, dy), max3(ay, by, dy), c->by0, c->by0 + c->bh, &y0, &y1))
        return;
    za = a[2];
    if (!isfinite(za) || !isfinite(b[2]) || !isfinite(d[2])) return;
    dzb = b[2] - za;
    dzd = d[2] - za;
    inv = 1.0 / area;
    /* barycentric weights of corners b and d are affine in the sample
     * position; these are their derivatives */
    e1x = (dy - ay) * inv;
    e1y = -(dx - ax) * inv;
    e2x = -(by - ay) * inv;
    e2y = (bx - ax) * inv;
    i1 = 1.0 / e1x;
    i2 = 1.0 / e2x;
    i3 = -1.0 / (e1x + e2x);
    for (int y = y0; y <= y1; ++y) {
        double py = y + 0.5 - ay, wb0 = e1y * py, wd0 = e2y * py, lo = x0, hi = x1;
        float *zrow = c->z + (size_t)(y - c->by0) * (size_t)c->bw;
        uint32_t *irow = c->id + (size_t)(y - c->by0) * (size_t)c->bw;
        /* the columns the three edge tests can pass, so that the loop
         * below visits the triangle's span rather than its bounding box */
        span_limit(e1x, i1, wb0, ax, &lo, &hi);
        span_limit(e2x, i2, wd0, ax, &lo, &hi);
        span_limit(-(e1x + e2x), i3, 1.0 - wb0 - wd0, ax, &lo, &hi);
        /* lo and hi lie in [x0, x1] now: round them inwards */
        if (!(lo <= hi)) continue;
        xs = (int)lo;
        if ((double)xs < lo) ++xs;
        xe = (int)hi;
        if (xs > xe) continue;
        if (xs - c->bx0 < c->rlo[y - c->by0]) c->rlo[y - c->by0] = xs - c->bx0;
        if (xe - c->bx0 > c->rhi[y - c->by0]) c->rhi[y - c->by0] = xe - c->bx0;
        px = xs + 0.5 - ax;
        wb = e1x * px + wb0;
        wd = e2x * px + wd0;
        if (pass == 1) {
            /* The depth is affine along the row: its least over the span
             * is at an end. Where it is (with a margin far above the
             * rounding of the steps and of float) beyond the farthest
             * depth of every tile the span meets, no sample can pass the
             * depth test, and the row is skipped. */
            double pe = xe + 0.5 - ax;
            double z0 = za + wb * dzb + wd * dzd;
            double z1 = za + (e1x * pe + wb0) * dzb + (e2x * pe + wd0) * dzd;
            double zl = z0 < z1 ? z0 : z1;
            double lim = zl - 1e-5 * (fabs(zl) + fabs(dzb) + fabs(dzd));
            const float *tm = c->tmax + (size_t)(y - c->by0) * (size_t)c->tiles;
            int t0 = (xs - c->bx0) / TILE_W, t1 = (xe - c->bx0) / TILE_W, hidden = 1;
            for (int t = t0; t <= t1 && hidden; ++t) hidden = (double)tm[t] < lim;
            if (hidden) continue;
        }
        for (int i = xs - c->bx0, iend = xe - c->bx0; i <= iend; ++i, wb += e1x, wd += e2x) {
            /* a small negative slack closes hairline cracks between
             * neighbours without visibly growing triangles */
            if (wb >= -1e-9 && wd >= -1e-9 && wb + wd <= 1.0 + 1e-9) {
                float z = (float)(za + wb * dzb + wd * dzd);
                if (z < zrow[i] || (z == zrow[i] && id < irow[i] && z < FLT_MAX)) {
                    zrow[i] = z;
                    irow[i] = id;
                }
            }
        }
    }
}

/* Draws triangles list[0..n) (0..n without a list) into the band: the
 * front faces, then the farthest depth of each tile, then the back faces,
 * whose rows behind every tile they meet are skipped (on a closed mesh,
 * nearly all of them). The depth test's order does not matter (equal
 * depths go to the lower id), so the band is the same as drawn in any
 * order. */
static void raster_band(ctx *c, const uint32_t *list, size_t n)
{
    const uint32_t *tri = c->tri;
    int cull = c->p->cull_backfaces;
    c->tiles = (c->bw + TILE_W - 1) / TILE_W;
    for (int pass = 0; pass < (cull ? 1 : 2); ++pass) {
        if (pass == 1) {
            for (int r = 0; r < c->bh; ++r) {
                const float *z = c->z + (size_t)r * (size_t)c->bw;
                float *tm = c->tmax + (size_t)r * (size_t)c->tiles;
                for (int t = 0; t < c->tiles; ++t) {
                    int x0 = t * TILE_W, x1 = x0 + TILE_W < c->bw ? x0 + TILE_W : c->bw, x;
                    float m[8], mm = -FLT_MAX;
                    if (x1 <= c->rlo[r] || x0 > c->rhi[r]) {
                        tm[t] = FLT_MAX; /* no span reached it: all FLT_MAX */
                        continue;
                    }
                    /* eight running maxima side by side, which the
                     * compiler keeps in vector registers */
                    for (int j = 0; j < 8; ++j) m[j] = -FLT_MAX;
                    for (x = x0; x + 8 <= x1; x += 8)
                        for (int j = 0; j < 8; ++j) m[j] = z[x + j] > m[j] ? z[x + j] : m[j];
                    for (; x < x1; ++x) mm = z[x] > mm ? z[x] : mm;
                    for (int j = 0; j < 8; ++j) mm = m[j] > mm ? m[j] : mm;
                    tm[t] = mm;
                }
            }
        }
        for (size_t i = 0; i < n; ++i) {
            uint32_t f = list ? list[i] : (uint32_t)i;
            const uint32_t *t = tri + 3 * (size_t)f;
            raster_triangle(c, c->scr + 3 * (size_t)t[0], c->scr + 3 * (size_t)t[1],
                            c->scr + 3 * (size_t)t[2], f, cull, pass);
        }
    }
}

/* ---- shading ----------------------------------------------------------------- */

static const unsigned char *face_rgb(const ctx *c, uint32_t t)
{
    if (c->p->face_rgb) return c->p->face_rgb + 3 * (size_t)t;
    if (c->face_color) return c->face_color + 3 * (size_t)t;
    return c->p->base_rgb;
}

static unsigned char lin_to_srgb8(const ctx *c, double v)
{
    if (!(v > 0.0)) return 0;
    if (v >= 1.0) return 255;
    return c->srgb_of_lin[(int)(v * 4096.0 + 0.5)];
}

static void blend(unsigned char *dst, const unsigned char *rgb, double alpha)
{
    for (int k = 0; k < 3; ++k) {
        double v = dst[k] + (rgb[k] - dst[k]) * alpha;
        dst[k] = (unsigned char)(v + 0.5);
    }
}

static void cross_of(const ctx *c, uint32_t t, double *n)
{
    double q0[3], q1[3], q2[3], e1[3], e2[3];
    const uint32_t *f = c->tri + 3 * (size_t)t;
    to_norm(c, c->pos + 3 * (size_t)f[0], q0);
    to_norm(c, c->pos + 3 * (size_t)f[1], q1);
    to_norm(c, c->pos + 3 * (size_t)f[2], q2);
    for (int k = 0; k < 3; ++k) {
        e1[k] = q1[k] - q0[k];
        e2[k] = q2[k] - q0[k];
    }
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
}

static int normalize3(double *n)
{
    double l = sqrt(dot3(n, n));
    if (!(l > 0.0) || !isfinite(l)) return 0;
    n[0] /= l;
    n[1] /= l;
    n[2] /= l;
    return 1;
}

/* Distance in samples from (x, y) to the line through a and b. */
static double edge_distance(const double *a, const double *b, double x, double y)
{
    double ex = b[0] - a[0], ey = b[1] - a[1], l = sqrt(ex * ex + ey * ey);
    if (!(l > 0.0)) return DBL_MAX;
    return fabs(ex * (y - a[1]) - ey * (x - a[0])) / l;
}

/* What shading needs of one triangle, computed once for the run of samples
 * it covers. */
typedef struct tri_shade {
    uint32_t t;
    const uint32_t *f;
    const double *s0, *s1, *s2; /* screen corners */
    double area;
    double nw[3];               /* unit face normal in the world, toward the eye */
    double base[3];             /* face colour in linear light */
    unsigned char flat[3];      /* the sample colour with the face normal */
    /* orthographic smooth shading: the barycentric weights of corners 1
     * and 2 as planes in screen space (w = x * [0] + y * [1] + [2]), and
     * the normal at corner 0, its differences to corners 1 and 2 (turned
     * toward the eye) and the face normal, in view coordinates */
    int planes;
    double wb_plane[3], wd_plane[3];
    double n0v[3], dn1v[3], dn2v[3], nwv[3];
} tri_shade;

/* Colour under the lights of a unit normal in view coordinates. */
static void light_view(const ctx *c, const tri_shade *ts, const double *n, unsigned char *out)
{
    double nd, diff, spec, amb = 0.16, kd = 0.84;
    nd = dot3(n, c->light);
    diff = 0.7 * (nd > 0.0 ? nd : 0.0) + 0.3 * (n[2] > 0.0 ? n[2] : 0.0);
    nd = dot3(n, c->half);
    spec = nd > 0.0 ? nd : 0.0;
    spec *= spec; /* ^2 */
    spec *= spec; /* ^4 */
    spec *= spec; /* ^8 */
    spec *= spec; /* ^16 */
    spec *= spec; /* ^32 */
    spec *= 0.10;
    for (int k = 0; k < 3; ++k) out[k] = lin_to_srgb8(c, ts->base[k] * (amb + kd * diff) + spec);
}

static void to_view(const view *v, const double *w, double *n)
{
    n[0] = dot3(v->right, w);
    n[1] = dot3(v->up, w);
    n[2] = dot3(v->back, w);
}

static void light_rgb(const ctx *c, const view *v, const tri_shade *ts, const double *nw,
                      unsigned char *out)
{
    double n[3];
    to_view(v, nw, n);
    light_view(c, ts, n, out);
}

static void prepare_triangle(const ctx *c, const view *v, uint32_t t, tri_shade *ts)
{
    const unsigned char *rgb = face_rgb(c, t);
    ts->t = t;
    ts->f = c->tri + 3 * (size_t)t;
    ts->s0 = c->scr + 3 * (size_t)ts->f[0];
    ts->s1 = c->scr + 3 * (size_t)ts->f[1];
    ts->s2 = c->scr + 3 * (size_t)ts->f[2];
    ts->area = (ts->s1[0] - ts->s0[0]) * (ts->s2[1] - ts->s0[1]) -
               (ts->s1[1] - ts->s0[1]) * (ts->s2[0] - ts->s0[0]);
    for (int k = 0; k < 3; ++k) ts->base[k] = c->lin_of_srgb[rgb[k]];
    if (c->p->shading == MDC_SHADING_NONE) {
        memcpy(ts->flat, rgb, 3);
        return;
    }
    cross_of(c, t, ts->nw);
    if (!normalize3(ts->nw)) {
        ts->nw[0] = v->back[0];
        ts->nw[1] = v->back[1];
        ts->nw[2] = v->back[2];
    } else if (ts->area > 0.0) { /* a back face: light its other side */
        ts->nw[0] = -ts->nw[0];
        ts->nw[1] = -ts->nw[1];
        ts->nw[2] = -ts->nw[2];
    }
    if (c->p->shading == MDC_SHADING_FLAT || !c->vnormal) light_rgb(c, v, ts, ts->nw, ts->flat);
    ts->planes = c->p->shading == MDC_SHADING_SMOOTH && c->vnormal && !v->persp;
    if (ts->planes) {
        const double *s0 = ts->s0, *s1 = ts->s1, *s2 = ts->s2;
        const double *m0 = c->vnormal + 3 * (size_t)ts->f[0], *m1 = c->vnormal + 3 * (size_t)ts->f[1],
                     *m2 = c->vnormal + 3 * (size_t)ts->f[2];
        double sign = ts->area > 0.0 ? -1.0 : 1.0, d1[3], d2[3], a0[3];
        ts->wb_plane[0] = (s2[1] - s0[1]) / ts->area;
        ts->wb_plane[1] = -(s2[0] - s0[0]) / ts->area;
        ts->wb_plane[2] = -(s0[0] * ts->wb_plane[0] + s0[1] * ts->wb_plane[1]);
        ts->wd_plane[0] = -(s1[1] - s0[1]) / ts->area;
        ts->wd_plane[1] = (s1[0] - s0[0]) / ts->area;
        ts->wd_plane[2] = -(s0[0] * ts->wd_plane[0] + s0[1] * ts->wd_plane[1]);
        for (int k = 0; k < 3; ++k) {
            a0[k] = sign * m0[k];
            d1[k] = sign * (m1[k] - m0[k]);
            d2[k] = sign * (m2[k] - m0[k]);
        }
        to_view(v, a0, ts->n0v);
        to_view(v, d1, ts->dn1v);
        to_view(v, d2, ts->dn2v);
        to_view(v, ts->nw, ts->nwv);
    }
}

/* Colour of triangle ts at the sample position (sx, sy). */
static void shade_at(const ctx *c, const view *v, const tri_shade *ts, double sx, double sy,
                     unsigned char *out)
{
    const double *s0 = ts->s0, *s1 = ts->s1, *s2 = ts->s2;
    if (c->p->shading != MDC_SHADING_SMOOTH || !c->vnormal) {
        memcpy(out, ts->flat, 3);
    } else if (ts->planes) {
        /* the weights are affine in screen space: the normal is the
         * corners' blend, whose scale the normalization drops */
        double wb = ts->wb_plane[0] * sx + ts->wb_plane[1] * sy + ts->wb_plane[2];
        double wd = ts->wd_plane[0] * sx + ts->wd_plane[1] * sy + ts->wd_plane[2], n[3], l;
        for (int k = 0; k < 3; ++k) n[k] = ts->n0v[k] + wb * ts->dn1v[k] + wd * ts->dn2v[k];
        l = sqrt(dot3(n, n));
        if (l > 0.0 && isfinite(l)) {
            double inv = 1.0 / l;
            n[0] *= inv;
            n[1] *= inv;
            n[2] *= inv;
        }
        if (l > 0.0 && isfinite(l) && dot3(n, ts->nwv) > 0.2)
            light_view(c, ts, n, out);
        else
            light_view(c, ts, ts->nwv, out);
    } else {
        const uint32_t *f = ts->f;
        double area = ts->area;
        double wb = ((sx - s0[0]) * (s2[1] - s0[1]) - (sy - s0[1]) * (s2[0] - s0[0])) / area;
        double wd = ((s1[0] - s0[0]) * (sy - s0[1]) - (s1[1] - s0[1]) * (sx - s0[0])) / area;
        double w[3], ns[3] = {0, 0, 0}, sum;
        w[0] = 1.0 - wb - wd;
        w[1] = wb;
        w[2] = wd;
        if (v->persp) { /* perspective-correct: weight by 1 / distance */
            w[0] /= key_dist(v, s0[2]);
            w[1] /= key_dist(v, s1[2]);
            w[2] /= key_dist(v, s2[2]);
        }
        sum = w[0] + w[1] + w[2];
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 3; ++k) ns[k] += w[i] / sum * c->vnormal[3 * (size_t)f[i] + (size_t)k];
        if (area > 0.0) {
            ns[0] = -ns[0];
            ns[1] = -ns[1];
            ns[2] = -ns[2];
        }
        /* where neighbours disagree on orientation the vertex normal can
         * point away from the face: keep the face's own */
        if (normalize3(ns) && dot3(ns, ts->nw) > 0.2)
            light_rgb(c, v, ts, ns, out);
        else
            light_rgb(c, v, ts, ts->nw, out);
    }
    out[3] = 255;
}

/* The wireframe over one sample of triangle ts. */
static void wire_sample(const ctx *c, const tri_shade *ts, int x, int y, unsigned char *out)
{
    const mdc_render_params *p = c->p;
    double sx = x + 0.5, sy = y + 0.5, hw = 0.5 * p->wire_width * c->k, dmin, a;
    dmin = edge_distance(ts->s0, ts->s1, sx, sy);
    a = edge_distance(ts->s1, ts->s2, sx, sy);
    if (a < dmin) dmin = a;
    a = edge_distance(ts->s2, ts->s0, sx, sy);
    if (a < dmin) dmin = a;
    a = hw + 0.5 - dmin;
    if (a > 0.0) blend(out, p->wire_rgba, (a > 1.0 ? 1.0 : a) * p->wire_rgba[3] / 255.0);
}

static uint32_t color_key(const ctx *c, uint32_t t)
{
    const unsigned char *rgb = face_rgb(c, t);
    return (uint32_t)rgb[0] << 16 | (uint32_t)rgb[1] << 8 | rgb[2];
}

#define NO_KEY UINT32_MAX      /* a pixel with a background sample */
#define MIXED_KEY 0xfffffffeu  /* a pixel whose samples have different colours */

/* Whether a covered sample lies on an outline: next to the background or
 * in front of a depth jump within rs samples along its row or column, or
 * (with face colours) within rb samples of another colour, inside the
 * band. */
static int on_outline(const ctx *c, const view *v, int bx, int by, int rs, int rb,
                      double jump)
{
    static const int dir[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    size_t i = (size_t)by * (size_t)c->bw + (size_t)bx;
    uint32_t t = c->id[i], key = c->tri_key ? c->tri_key[t] : 0;
    int rmax = rs > rb ? rs : rb;
    double dist = key_dist(v, c->z[i]);
    for (int r = 1; r <= rmax; ++r)
        for (int d = 0; d < 4; ++d) {
            int nx = bx + dir[d][0] * r, ny = by + dir[d][1] * r;
            size_t j;
            uint32_t u;
            if (nx < 0 || ny < 0 || nx >= c->bw || ny >= c->bh) continue;
            j = (size_t)ny * (size_t)c->bw + (size_t)nx;
            u = c->id[j];
            if (r <= rs) {
                if (u == NONE_ID) return 1;
                if (key_dist(v, c->z[j]) - dist > jump) return 1;
            }
            if (r <= rb && c->tri_key && u != NONE_ID && u != t && c->tri_key[u] != key) return 1;
        }
    return 0;
}

/* Per pixel of the band's rows [sy0 - k, sy1 + k) that lie in the band:
 * the colour key its samples share (NO_KEY with a background sample,
 * MIXED_KEY when they differ; 0 for all without face colours) and the
 * least and largest depth keys of its samples. Row r of the arrays is the
 * pixel row starting at sample row sy0 + (r - 1) k. */
/* The pixels [*a, *b] of the pixel row whose samples start at band row by
 * (inside the band) that some triangle's span reached; the others hold
 * the background only. */
static void pixel_reach(const ctx *c, int by, int *a, int *b)
{
    int lo = c->bw, hi = -1;
    for (int j = 0; j < c->k; ++j) {
        lo = c->rlo[by + j] < lo ? c->rlo[by + j] : lo;
        hi = c->rhi[by + j] > hi ? c->rhi[by + j] : hi;
    }
    *a = lo / c->k;
    *b = hi < 0 ? -1 : hi / c->k;
}

/* Also the flag `puni`: whether the pixel's k * k samples hold one id. */
static void pixel_stats(ctx *c, int sy0, int sy1)
{
    int k = c->k, pw = c->bw / k, nrows = (sy1 - sy0) / k + 2;
    size_t bw = (size_t)c->bw;
    for (int r = 0; r < nrows; ++r) {
        int sy = sy0 + (r - 1) * k, pa, pb;
        uint32_t *key = c->pkey + (size_t)r * (size_t)pw;
        float *zlo = c->pzlo + (size_t)r * (size_t)pw, *zhi = c->pzhi + (size_t)r * (size_t)pw;
        unsigned char *uni = c->puni + (size_t)r * (size_t)pw;
        if (sy < c->by0 || sy + k > c->by0 + c->bh) {
            for (int px = 0; px < pw; ++px) key[px] = NO_KEY;
            continue;
        }
        pixel_reach(c, sy - c->by0, &pa, &pb);
        for (int px = 0; px < pw; ++px) {
            const uint32_t *ids = c->id + (size_t)(sy - c->by0) * bw + (size_t)px * (size_t)k;
            const float *zs = c->z + (ids - c->id);
            uint32_t kk0 = 0, t0 = ids[0];
            float lo = FLT_MAX, hi = -FLT_MAX;
            int bg = 0, mixed = 0, same = 1;
            if (px < pa || px > pb) {
                /* no span reached these samples: all background */
                key[px] = NO_KEY;
                zlo[px] = FLT_MAX;
                zhi[px] = -FLT_MAX;
                uni[px] = 1;
                continue;
            }
            if (k == 3) {
                /* the examples' supersampling, unrolled */
                const uint32_t *r1 = ids + bw, *r2 = ids + 2 * bw;
                same = (ids[1] == t0) & (ids[2] == t0) & (r1[0] == t0) & (r1[1] == t0) &
                       (r1[2] == t0) & (r2[0] == t0) & (r2[1] == t0) & (r2[2] == t0);
            } else {
                for (int j = 0; j < k; ++j)
                    for (int i = 0; i < k; ++i) same &= ids[(size_t)j * bw + (size_t)i] == t0;
            }
            uni[px] = (unsigned char)same;
            if (same) {
                /* what the loop below gives for k * k samples of t0 */
                if (t0 == NONE_ID) {
                    key[px] = NO_KEY;
                } else {
                    for (int j = 0; j < k; ++j)
                        for (int i = 0; i < k; ++i) {
                            float z = zs[(size_t)j * bw + (size_t)i];
                            lo = z < lo ? z : lo;
                            hi = z > hi ? z : hi;
                        }
                    key[px] = c->tri_key ? c->tri_key[t0] : 0;
                }
                zlo[px] = lo;
                zhi[px] = hi;
                continue;
            }
            for (int j = 0; j < k; ++j)
                for (int i = 0; i < k; ++i) {
                    size_t o = (size_t)j * (size_t)c->bw + (size_t)i;
                    uint32_t t = ids[o], kt;
                    float z = zs[o];
                    if (t == NONE_ID) {
                        bg = 1;
                        continue;
                    }
                    kt = c->tri_key ? c->tri_key[t] : 0;
                    if (i == 0 && j == 0) kk0 = kt;
                    mixed |= kt != kk0;
                    lo = z < lo ? z : lo;
                    hi = z > hi ? z : hi;
                }
            key[px] = bg ? NO_KEY : mixed ? MIXED_KEY : kk0;
            zlo[px] = lo;
            zhi[px] = hi;
        }
    }
}

/* Whether no sample of pixel (px, row r of the stats) can lie on an
 * outline: it and the pixels around it have one colour and no background,
 * and no depth in them exceeds its least by more than the jump. The
 * samples an outline test reaches (rs, rb <= k) lie in those pixels. At
 * the edges of the viewport the answer is no, and the samples are tested
 * one by one. */
static int pixel_interior(const ctx *c, const view *v, int px, int r, int pw, double jump)
{
    uint32_t key = c->pkey[(size_t)r * (size_t)pw + (size_t)px];
    float hi = -FLT_MAX;
    if (key == NO_KEY || key == MIXED_KEY) return 0;
    for (int dr = -1; dr <= 1; ++dr) {
        const uint32_t *kr = c->pkey + (size_t)(r + dr) * (size_t)pw;
        const float *zr = c->pzhi + (size_t)(r + dr) * (size_t)pw;
        if (px == 0 || px + 1 >= pw) return 0;
        for (int dx = -1; dx <= 1; ++dx) {
            if (kr[px + dx] != key) return 0;
            hi = zr[px + dx] > hi ? zr[px + dx] : hi;
        }
    }
    return !(key_dist(v, hi) - key_dist(v, c->pzlo[(size_t)r * (size_t)pw + (size_t)px]) > jump);
}

/* A cache of prepared triangles, in the band scratch: a pixel row meets
 * some tens of triangles, and the rows below it the same ones (256 slots
 * prepare each of the cow's triangles about once per band, 8 did it eight
 * times). What a slot holds does not depend on what it held before, so
 * the picture does not depend on the cache. */
#define TS_CACHE 256u

static const tri_shade *cached_triangle(const ctx *c, const view *v, tri_shade *cache,
                                        uint32_t t)
{
    tri_shade *ts = cache + (t & (TS_CACHE - 1u));
    if (ts->t != t) prepare_triangle(c, v, t, ts);
    return ts;
}

/* Shades the band's rows [sy0, sy1) (samples, multiples of k from the
 * viewport's top): each triangle is shaded once per output pixel, at the
 * centroid of the samples it covers there, and that colour goes to those
 * samples; outlines and the wireframe are then applied per sample. With
 * supersample 1 this is shading per sample. A pixel all of one triangle
 * and away from any outline (most of them) is written to the output at
 * once, unless lines or the wireframe are to be drawn over its samples;
 * downsample() then leaves it alone. */
static void shade_band(ctx *c, const view *v, int sy0, int sy1, unsigned char *pixels,
                       size_t stride)
{
    const mdc_render_params *p = c->p;
    int k = c->k, rs = 0, rb = 0, pw = c->bw / c->k;
    int outlines = p->outlines && p->outline_rgba[3];
    int wire = p->wireframe && p->wire_rgba[3];
    int direct = !wire && !p->line_segment_count;
    double jump = 0.04 * (v->dist_hi - v->dist_lo);
    double oalpha = p->outline_rgba[3] / 255.0;
    tri_shade *cache = c->tscache;
    size_t bw = (size_t)c->bw;
    if (outlines) {
        rs = (int)(0.9 * k + 0.5);
        rb = (int)(0.35 * k + 0.5);
        if (rs < 1) rs = 1;
        if (rb < 1) rb = 1;
        pixel_stats(c, sy0, sy1);
    }
    for (unsigned i = 0; i < TS_CACHE; ++i) cache[i].t = NONE_ID;
    for (int sy = sy0; sy < sy1; sy += k) {
        int by = sy - c->by0, prow = (sy - sy0) / k;
        unsigned char *done = c->pdone + (size_t)prow * (size_t)pw;
        const unsigned char *puni = c->puni + (size_t)(prow + 1) * (size_t)pw;
        int pa, pb, px0 = 0, px1 = pw - 1;
        unsigned char *out = pixels + (size_t)(sy / k) * stride + 4 * (size_t)(c->bx0 / k);
        pixel_reach(c, by, &pa, &pb);
        if (direct) {
            /* no span reached the pixels outside [pa, pb]: the output
             * already holds the background there */
            memset(done, 1, (size_t)pw);
            px0 = pa;
            px1 = pb < pw - 1 ? pb : pw - 1;
        }
        for (int px = px0, bx = px0 * k; px <= px1; ++px, bx += k) {
            /* the distinct triangles of this pixel's samples */
            uint32_t gid[MAX_SUPERSAMPLE * MAX_SUPERSAMPLE];
            double gx[MAX_SUPERSAMPLE * MAX_SUPERSAMPLE], gy[MAX_SUPERSAMPLE * MAX_SUPERSAMPLE];
            unsigned gn[MAX_SUPERSAMPLE * MAX_SUPERSAMPLE];
            unsigned char gc[MAX_SUPERSAMPLE * MAX_SUPERSAMPLE][4];
            unsigned char sg[MAX_SUPERSAMPLE * MAX_SUPERSAMPLE];
            const uint32_t *ids = c->id + (size_t)by * bw + (size_t)bx;
            uint32_t t0 = ids[0];
            int ng = 0, uniform = 1, interior;
            if (outlines) {
                uniform = puni[px];
            } else {
                for (int j = 0; j < k && uniform; ++j)
                    for (int i = 0; i < k; ++i)
                        if (ids[(size_t)j * bw + (size_t)i] != t0) {
                            uniform = 0;
                            break;
                        }
            }
            done[px] = 0;
            if (uniform && t0 == NONE_ID && direct) {
                /* the output already holds the background */
                done[px] = 1;
                continue;
            }
            interior = !outlines || pixel_interior(c, v, px, prow + 1, pw, jump);
            if (uniform && t0 != NONE_ID && interior && direct) {
                shade_at(c, v, cached_triangle(c, v, cache, t0), c->bx0 + bx + 0.5 * k, sy + 0.5 * k,
                         out + 4 * (size_t)(px));
                done[px] = 1;
                continue;
            }
            if (uniform) {
                /* one group whose centroid is the pixel's centre */
                if (t0 != NONE_ID) {
                    gid[0] = t0;
                    gx[0] = gy[0] = 0.5 * (k - 1);
                    gn[0] = 1;
                    ng = 1;
                }
                memset(sg, 0, sizeof sg);
            } else {
                for (int j = 0; j < k; ++j)
                    for (int i = 0; i < k; ++i) {
                        uint32_t t = ids[(size_t)j * bw + (size_t)i];
                        int g = 0;
                        if (t == NONE_ID) continue;
                        while (g < ng && gid[g] != t) ++g;
                        if (g == ng) {
                            gid[g] = t;
                            gx[g] = gy[g] = 0.0;
                            gn[g] = 0;
                            ++ng;
                        }
                        gx[g] += i;
                        gy[g] += j;
                        gn[g]++;
                        sg[j * k + i] = (unsigned char)g;
                    }
            }
            for (int g = 0; g < ng; ++g) {
                const tri_shade *ts = cached_triangle(c, v, cache, gid[g]);
                double cx = c->bx0 + bx + 0.5 + gx[g] / gn[g];
                double cy = sy + 0.5 + gy[g] / gn[g];
                shade_at(c, v, ts, cx, cy, gc[g]);
            }
            for (int j = 0; j < k; ++j)
                for (int i = 0; i < k; ++i) {
                    size_t si = (size_t)(by + j) * bw + (size_t)(bx + i);
                    unsigned char *o = c->rgba + 4 * si;
                    if (c->id[si] == NONE_ID) {
                        memcpy(o, p->background, 4);
                        continue;
                    }
                    memcpy(o, gc[sg[j * k + i]], 4);
                    if (wire)
                        wire_sample(c, cached_triangle(c, v, cache, c->id[si]), c->bx0 + bx + i,
                                    sy + j, o);
                    if (outlines && !interior && on_outline(c, v, bx + i, by + j, rs, rb, jump))
                        blend(o, p->outline_rgba, oalpha);
                }
        }
    }
}

/* ---- overlay lines ---------------------------------------------------------- */

static void draw_segment(ctx *c, const view *v, const double *a, const double *b,
                         const mdc_render_line_style *st, double bias)
{
    const mdc_render_params *p = c->p;
    double hw = 0.5 * st->width * c->k, reach = hw + 1.0;
    double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy, len = sqrt(len2);
    double nx = 0.0, ny = 0.0, dash = st->dash * c->k;
    double alpha0 = st->rgba[3] / 255.0;
    int y0, y1;
    if (!(hw > 0.0) || !(len < 1e9)) return; /* off any sane screen */
    if (len > 0.0) {
        nx = -dy / len;
        ny = dx / len;
    }
    /* the band's own rows only: the halo's are not shaded or output */
    if (!clamp_span((a[1] < b[1] ? a[1] : b[1]) - reach, (a[1] > b[1] ? a[1] : b[1]) + reach,
                    c->cy0, c->cy1, &y0, &y1))
        return;
    for (int y = y0; y <= y1; ++y) {
        double yc = y + 0.5, lo, hi;
        int x0, x1;
        lo = (a[0] < b[0] ? a[0] : b[0]) - reach;
        hi = (a[0] > b[0] ? a[0] : b[0]) + reach;
        if (fabs(nx) > 1e-12) {
            /* the strip |n . (s - a)| <= reach crosses this row in an interval */
            double u0 = (-reach - ny * (yc - a[1])) / nx + a[0];
            double u1 = (reach - ny * (yc - a[1])) / nx + a[0];
            if (u0 > u1) {
                double tmp = u0;
                u0 = u1;
                u1 = tmp;
            }
            if (u0 > lo) lo = u0;
            if (u1 < hi) hi = u1;
        }
        if (!clamp_span(lo, hi, c->bx0, c->bx0 + c->bw, &x0, &x1)) continue;
        for (int x = x0; x <= x1; ++x) {
            double xc = x + 0.5, u = 0.0, px, py, dist, cover, alpha, key;
            size_t i = (size_t)(y - c->by0) * (size_t)c->bw + (size_t)(x - c->bx0);
            int hidden = 0;
            if (len2 > 0.0) {
                u = ((xc - a[0]) * dx + (yc - a[1]) * dy) / len2;
                if (u < 0.0) u = 0.0;
                if (u > 1.0) u = 1.0;
            }
            px = a[0] + u * dx - xc;
            py = a[1] + u * dy - yc;
            dist = sqrt(px * px + py * py);
            cover = hw + 0.5 - dist;
            if (cover <= 0.0) continue;
            if (cover > 1.0) cover = 1.0;
            if (dash > 0.0 && fmod(u * len, 2.0 * dash) >= dash) continue;
            key = a[2] + u * (b[2] - a[2]);
            if (p->line_depth != MDC_LINES_ON_TOP && c->id[i] != NONE_ID &&
                key_dist(v, key) - bias > key_dist(v, c->z[i]))
                hidden = 1;
            if (hidden && p->line_depth == MDC_LINES_DEPTH_TEST) continue;
            alpha = alpha0 * cover * (hidden ? p->xray_alpha : 1.0);
            if (alpha > 0.0) blend(c->rgba + 4 * i, st->rgba, alpha);
            if (c->rgba[4 * i + 3] < 255) {
                double na = c->rgba[4 * i + 3] + (255 - c->rgba[4 * i + 3]) * alpha;
                c->rgba[4 * i + 3] = (unsigned char)(na + 0.5);
            }
        }
    }
}

static void draw_lines(ctx *c, const view *v)
{
    const mdc_render_params *p = c->p;
    double bias = p->line_depth_bias * (v->dist_hi - v->dist_lo);
    /* virtual (style 1) first, so the skeletal lines stay on top */
    for (int pass = 1; pass >= 0; --pass)
        for (size_t s = 0; s < p->line_segment_count; ++s) {
            int kind = p->line_kinds ? (p->line_kinds[s] ? 1 : 0) : 0;
            uint32_t ia = p->line_segments[2 * s], ib = p->line_segments[2 * s + 1];
            double a[3], b[3];
            if (kind != pass) continue;
            if (ia >= p->line_point_count || ib >= p->line_point_count) continue;
            if (!is_finite3(p->line_points + 3 * (size_t)ia) ||
                !is_finite3(p->line_points + 3 * (size_t)ib))
                continue;
            project_point(c, v, p->line_points + 3 * (size_t)ia, a);
            project_point(c, v, p->line_points + 3 * (size_t)ib, b);
            if (!is_finite3(a) || !is_finite3(b)) continue;
            draw_segment(c, v, a, b, &p->line_style[kind], bias);
        }
}

/* ---- driver ------------------------------------------------------------------ */

/* Averages each k x k block of the band rows [sy0, sy1) (samples, multiples
 * of k) into the output, weighting colour by alpha so that edges against a
 * transparent background do not darken. */
static void downsample(const ctx *c, int sy0, int sy1, unsigned char *pixels, size_t stride)
{
    int k = c->k, kk = k * k;
    size_t ox = (size_t)(c->bx0 / k);
    for (int sy = sy0; sy < sy1; sy += k) {
        unsigned char *row = pixels + (size_t)(sy / k) * stride;
        const unsigned char *done = c->pdone + (size_t)((sy - sy0) / k) * (size_t)(c->bw / k);
        /* px counts the pixels (the viewport starts at a multiple of k):
         * no division per pixel */
        int pa = 0, pb = c->bw / k - 1;
        if (!c->p->wireframe && !c->p->line_segment_count) {
            /* shade_band() wrote the pixels outside [pa, pb] */
            pixel_reach(c, sy - c->by0, &pa, &pb);
            pb = pb < c->bw / k - 1 ? pb : c->bw / k - 1;
        }
        for (int px = pa, sx = c->bx0 + pa * k; px <= pb; sx += k, ++px) {
            unsigned sum[4] = {0, 0, 0, 0};
            unsigned char *o = row + 4 * (ox + (size_t)px);
            const unsigned char *s0 =
                c->rgba + 4 * ((size_t)(sy - c->by0) * (size_t)c->bw + (size_t)(sx - c->bx0));
            int same = 1;
            if (done[px]) continue;
            /* k * k equal samples average to themselves: copy them (a
             * transparent one keeps the background's colour, as below) */
            for (int j = 0; j < k && same; ++j)
                same = memcmp(s0, s0 + 4 * (size_t)j * (size_t)c->bw, 4) == 0 &&
                       (k == 1 || memcmp(s0 + 4 * (size_t)j * (size_t)c->bw, s0 + 4 * (size_t)j * (size_t)c->bw + 4,
                                         4 * (size_t)(k - 1)) == 0);
            if (same && s0[3] != 0) {
                memcpy(o, s0, 4);
                continue;
            }
            for (int j = 0; j < k; ++j) {
                const unsigned char *s =
                    c->rgba + 4 * ((size_t)(sy + j - c->by0) * (size_t)c->bw + (size_t)(sx - c->bx0));
                for (int i = 0; i < k; ++i, s += 4) {
                    sum[0] += (unsigned)s[0] * s[3];
                    sum[1] += (unsigned)s[1] * s[3];
                    sum[2] += (unsigned)s[2] * s[3];
                    sum[3] += s[3];
                }
            }
            if (sum[3] == 0) {
                memcpy(o, c->p->background, 3);
                o[3] = 0;
            } else {
                for (int q = 0; q < 3; ++q) o[q] = (unsigned char)((sum[q] + sum[3] / 2) / sum[3]);
                o[3] = (unsigned char)((sum[3] + (unsigned)kk / 2) / (unsigned)kk);
            }
        }
    }
}

static void ctx_free(ctx *c)
{
    mdc__free(&c->al, c->vok);
    mdc__free(&c->al, c->scr);
    mdc__free(&c->al, c->vnormal);
    mdc__free(&c->al, c->palette_index);
    mdc__free(&c->al, c->face_color);
    mdc__free(&c->al, c->z);
    mdc__free(&c->al, c->id);
    mdc__free(&c->al, c->rgba);
    mdc__free(&c->al, c->order);
    mdc__free(&c->al, c->active);
    mdc__free(&c->al, c->band_off);
    mdc__free(&c->al, c->band_next);
    mdc__free(&c->al, c->tri_key);
    mdc__free(&c->al, c->pkey);
    mdc__free(&c->al, c->pzlo);
    mdc__free(&c->al, c->pzhi);
    mdc__free(&c->al, c->pdone);
    mdc__free(&c->al, c->puni);
    mdc__free(&c->al, c->rlo);
    mdc__free(&c->al, c->rhi);
    mdc__free(&c->al, c->tmax);
    mdc__free(&c->al, c->tscache);
    mdc__free(&c->al, c->dlo);
    mdc__free(&c->al, c->dhi);
}

/* The bands [*b0, *b1] (of `rows` sample rows each, from the viewport's
 * top, widened by the halo) that triangle f can touch in view v; 0 when it
 * cannot touch the viewport at all. */
static int tri_bands(const ctx *c, const view *v, size_t f, int rows, int halo, int nbands,
                     int *b0, int *b1)
{
    const uint32_t *t = c->tri + 3 * f;
    const double *a = c->scr + 3 * (size_t)t[0], *b = c->scr + 3 * (size_t)t[1],
                 *d = c->scr + 3 * (size_t)t[2];
    int y0, y1;
    /* off the viewport's columns: a cheap test, the raster clamps */
    if (!(max3(a[0], b[0], d[0]) >= v->vx0 && min3(a[0], b[0], d[0]) < v->vx1) ||
        !clamp_span(min3(a[1], b[1], d[1]), max3(a[1], b[1], d[1]), v->vy0, v->vy1, &y0, &y1))
        return 0;
    *b0 = y0 - halo - v->vy0 < 0 ? 0 : (y0 - halo - v->vy0) / rows;
    *b1 = (y1 + halo - v->vy0) / rows;
    if (*b1 >= nbands) *b1 = nbands - 1;
    return 1;
}

static void bbox_add(double *lo, double *hi, const double *q)
{
    for (int k = 0; k < 3; ++k) {
        if (q[k] < lo[k]) lo[k] = q[k];
        if (q[k] > hi[k]) hi[k] = q[k];
    }
}

static mdc_status render_core(ctx *c, unsigned char *pixels, size_t stride, mdc_diag *diag)
{
    const mdc_render_params *p = c->p;
    double lo[3] = {DBL_MAX, DBL_MAX, DBL_MAX}, hi[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
    double half = 0.0, ext[3];
    size_t n3, max_band_w = 0, band_cap, max_bands, band_rows_cap = 0;
    int any = 0, halo, band_rows;

    c->k = (int)p->supersample;
    c->sw = p->width * p->supersample;
    c->sh = p->height * p->supersample;
    for (size_t f = 0; f < c->nf; ++f)
        for (int k = 0; k < 3; ++k)
            if (c->tri[3 * f + (size_t)k] >= c->nv)
                return mdc__fail(diag, MDC_ERROR_INDEX_OUT_OF_RANGE, MDC_DIAG_NONE, MDC_DIAG_NONE,
                                 f, "triangle %zu uses vertex %lu of %zu", f,
                                 (unsigned long)c->tri[3 * f + (size_t)k], c->nv);

    c->vok = (unsigned char *)mdc__calloc_array(&c->al, c->nv, 1);
    if (!mdc__mul_ok(c->nv, 3, &n3)) goto oom;
    c->scr = (double *)mdc__malloc_array(&c->al, n3, sizeof(double));
    if (!c->vok || !c->scr) goto oom;
    for (size_t f = 0; f < c->nf; ++f) {
        const uint32_t *t = c->tri + 3 * f;
        if (is_finite3(c->pos + 3 * (size_t)t[0]) && is_finite3(c->pos + 3 * (size_t)t[1]) &&
            is_finite3(c->pos + 3 * (size_t)t[2]))
            c->vok[t[0]] = c->vok[t[1]] = c->vok[t[2]] = 1;
    }
    for (size_t i = 0; i < c->nv; ++i)
        if (c->vok[i]) {
            bbox_add(lo, hi, c->pos + 3 * i);
            any = 1;
        }
    for (size_t i = 0; i < p->line_point_count; ++i)
        if (is_finite3(p->line_points + 3 * i)) {
            bbox_add(lo, hi, p->line_points + 3 * i);
            any = 1;
        }
    if (!any)
        for (int k = 0; k < 3; ++k) lo[k] = hi[k] = 0.0;
    /* halves first: hi - lo can overflow for coordinates near DBL_MAX */
    for (int k = 0; k < 3; ++k) {
        double h = hi[k] * 0.5 - lo[k] * 0.5;
        c->center[k] = lo[k] * 0.5 + hi[k] * 0.5;
        ext[k] = h;
        if (h > half) half = h;
    }
    if (half > 0.0) {
        int e;
        (void)frexp(half, &e);
        c->norm = ldexp(1.0, -e); /* a power of two: scaling is exact */
    } else {
        c->norm = 1.0;
    }

    if (p->shading == MDC_SHADING_SMOOTH) {
        c->vnormal = (double *)mdc__calloc_array(&c->al, n3, sizeof(double));
        if (!c->vnormal) goto oom;
        for (size_t f = 0; f < c->nf; ++f) {
            const uint32_t *t = c->tri + 3 * f;
            double n[3];
            /* vok: the corner is finite (a triangle with three finite
             * corners uses it), though this triangle may have another */
            if (!c->vok[t[0]] || !c->vok[t[1]] || !c->vok[t[2]]) continue;
            cross_of(c, (uint32_t)f, n);
            for (int i = 0; i < 3; ++i)
                for (int k = 0; k < 3; ++k) c->vnormal[3 * (size_t)t[i] + (size_t)k] += n[k];
        }
    }

    if (p->face_labels && c->nf) {
        const uint32_t *lab = p->face_labels;
        uint32_t cache_key[64];
        unsigned char cache_rgb[64][3];
        if (p->recolor_labels) {
            if (!mdc__recolor_labels(&c->al, c->tri, c->nf, p->face_labels, &c->palette_index))
                goto oom;
            lab = c->palette_index;
        }
        c->face_color = (unsigned char *)mdc__malloc_array(&c->al, c->nf, 3);
        if (!c->face_color) goto oom;
        for (int i = 0; i < 64; ++i) cache_key[i] = UINT32_MAX;
        for (size_t f = 0; f < c->nf; ++f) {
            uint32_t l = lab[f], h = (uint32_t)(mdc__hash64(l) & 63);
            unsigned char *o = c->face_color + 3 * f;
            if (l == UINT32_MAX) {
                memcpy(o, p->base_rgb, 3);
                continue;
            }
            if (cache_key[h] != l) {
                cache_key[h] = l;
                mdc__label_color(l, cache_rgb[h]);
            }
            memcpy(o, cache_rgb[h], 3);
        }
    }

    for (int i = 0; i < 256; ++i) c->lin_of_srgb[i] = (float)srgb_decode(i / 255.0);
    for (int i = 0; i <= 4096; ++i)
        c->srgb_of_lin[i] = (unsigned char)(srgb_encode(i / 4096.0) * 255.0 + 0.5);
    c->light[0] = -0.45;
    c->light[1] = 0.55;
    c->light[2] = 0.70;
    (void)normalize3(c->light);
    c->half[0] = c->light[0];
    c->half[1] = c->light[1];
    c->half[2] = c->light[2] + 1.0;
    (void)normalize3(c->half);

    /* Band buffers, sized for the widest viewport; rows beyond the band
     * (the halo) let outlines see across band boundaries. */
    halo = p->outlines ? c->k + 1 : 0;
    {
        uint32_t cols = 1;
        while (cols * cols < p->views) ++cols;
        for (uint32_t col = 0; col < cols; ++col) {
            size_t w = (size_t)(p->width * (col + 1) / cols - p->width * col / cols) * (size_t)c->k;
            if (w > max_band_w) max_band_w = w;
        }
    }
    {
        size_t rows_out = BAND_SAMPLES / (max_band_w * (size_t)c->k), rows;
        if (rows_out < 1) rows_out = 1;
        if (rows_out > p->height) rows_out = p->height;
        rows = rows_out * (size_t)c->k + 2 * (size_t)halo;
        if (!mdc__mul_ok(rows, max_band_w, &band_cap)) goto oom;
        band_rows = (int)(rows_out * (size_t)c->k);
        max_bands = (size_t)(c->sh / (uint32_t)band_rows) + 2;
        c->z = (float *)mdc__malloc_array(&c->al, band_cap, sizeof(float));
        c->id = (uint32_t *)mdc__malloc_array(&c->al, band_cap, sizeof(uint32_t));
        c->rgba = (unsigned char *)mdc__malloc_array(&c->al, band_cap, 4);
        c->order = (uint32_t *)mdc__malloc_array(&c->al, c->nf ? c->nf : 1, sizeof(uint32_t));
        c->active = (uint32_t *)mdc__malloc_array(&c->al, c->nf ? c->nf : 1, sizeof(uint32_t));
        c->band_off = (size_t *)mdc__malloc_array(&c->al, max_bands + 1, sizeof(size_t));
        c->band_next = (size_t *)mdc__malloc_array(&c->al, max_bands, sizeof(size_t));
        {
            /* pixels of a band, with a pixel row above and one below */
            size_t pw = max_band_w / (size_t)c->k, pixel_cap = (rows_out + 2) * pw;
            c->pkey = (uint32_t *)mdc__malloc_array(&c->al, pixel_cap, sizeof(uint32_t));
            c->pzlo = (float *)mdc__malloc_array(&c->al, pixel_cap, sizeof(float));
            c->pzhi = (float *)mdc__malloc_array(&c->al, pixel_cap, sizeof(float));
            c->pdone = (unsigned char *)mdc__malloc_array(&c->al, pixel_cap, 1);
            c->puni = (unsigned char *)mdc__malloc_array(&c->al, pixel_cap, 1);
            c->rlo = (int *)mdc__malloc_array(&c->al, rows, sizeof(int));
            c->rhi = (int *)mdc__malloc_array(&c->al, rows, sizeof(int));
            c->dlo = (int *)mdc__malloc_array(&c->al, rows, sizeof(int));
            c->dhi = (int *)mdc__malloc_array(&c->al, rows, sizeof(int));
            band_rows_cap = rows;
            c->tscache = (struct tri_shade *)mdc__malloc_array(&c->al, TS_CACHE, sizeof(struct tri_shade));
            c->tmax = (float *)mdc__malloc_array(&c->al, rows, (max_band_w + TILE_W - 1) / TILE_W * sizeof(float));
        }
        if (p->outlines && (p->face_rgb || c->face_color) && c->nf) {
            c->tri_key = (uint32_t *)mdc__malloc_array(&c->al, c->nf, sizeof(uint32_t));
            if (!c->tri_key) goto oom;
            for (size_t f = 0; f < c->nf; ++f) c->tri_key[f] = color_key(c, (uint32_t)f);
        }
        if (!c->z || !c->id || !c->rgba || !c->order || !c->active || !c->band_off ||
            !c->band_next || !c->pkey || !c->pzlo || !c->pzhi || !c->pdone ||
            !c->puni || !c->rlo || !c->rhi || !c->tmax || !c->tscache ||
            !c->dlo || !c->dhi)
            goto oom;

        for (uint32_t y = 0; y < p->height; ++y) {
            unsigned char *row = pixels + (size_t)y * stride;
            for (uint32_t x = 0; x < p->width; ++x) memcpy(row + 4 * (size_t)x, p->background, 4);
        }
        for (uint32_t vi = 0; vi < p->views; ++vi) {
            view v;
            int nbands, b0, b1, one_band;
            size_t na = 0;
            memset(&v, 0, sizeof v);
            for (size_t i = 0; i < c->nv; ++i)
                if (!c->vok[i]) c->scr[3 * i] = c->scr[3 * i + 1] = c->scr[3 * i + 2] = NAN;
            setup_view(c, &v, vi, ext);
            for (size_t r = 0; r < band_rows_cap; ++r) {
                c->dlo[r] = 0;
                c->dhi[r] = (int)max_band_w;
            }
            if (v.vx1 <= v.vx0 || v.vy1 <= v.vy0) continue;
            /* Each triangle is listed under the first band it can touch
             * (a counting sort, so triangles keep their order), and joins
             * the active list there until its last band: a band visits the
             * triangles that reach it, not all of them. */
            nbands = (v.vy1 - v.vy0 + band_rows - 1) / band_rows;
            memset(c->band_off, 0, ((size_t)nbands + 1) * sizeof *c->band_off);
            one_band = nbands == 1;
            /* `active` holds each triangle's first band until the lists
             * are built (bands number at most the height, below 2^16) */
            for (size_t f = 0; f < c->nf && !one_band; ++f) {
                c->active[f] = UINT32_MAX;
                if (tri_bands(c, &v, f, band_rows, halo, nbands, &b0, &b1)) {
                    c->active[f] = (uint32_t)b0;
                    c->band_off[b0 + 1]++;
                }
            }
            for (int b = 0; b < nbands; ++b) {
                c->band_off[b + 1] += c->band_off[b];
                c->band_next[b] = c->band_off[b];
            }
            for (size_t f = 0; f < c->nf && !one_band; ++f)
                if (c->active[f] != UINT32_MAX) c->order[c->band_next[c->active[f]]++] = (uint32_t)f;
            for (int b = 0; b < nbands; ++b) {
                int y0 = v.vy0 + b * band_rows, y1 = y0 + band_rows;
                size_t keep = 0;
                if (y1 > v.vy1) y1 = v.vy1;
                c->bx0 = v.vx0;
                c->bw = v.vx1 - v.vx0;
                c->by0 = y0 - halo < v.vy0 ? v.vy0 : y0 - halo;
                c->bh = (y1 + halo > v.vy1 ? v.vy1 : y1 + halo) - c->by0;
                c->cy0 = y0;
                c->cy1 = y1;
                /* clear what earlier bands of the view may have written
                 * (within their spans), or all of it first */
                for (int r = 0; r < c->bh; ++r) {
                    float *zr = c->z + (size_t)r * (size_t)c->bw;
                    uint32_t *ir = c->id + (size_t)r * (size_t)c->bw;
                    int e = c->dhi[r] < c->bw - 1 ? c->dhi[r] : c->bw - 1;
                    for (int x = c->dlo[r]; x <= e; ++x) {
                        zr[x] = FLT_MAX;
                        ir[x] = NONE_ID;
                    }
                    c->rlo[r] = c->bw;
                    c->rhi[r] = -1;
                }
                for (size_t i = c->band_off[b]; i < c->band_off[b + 1] && !one_band; ++i)
                    c->active[na++] = c->order[i];
                /* one band (most pictures): every triangle, no lists */
                raster_band(c, one_band ? NULL : c->active, one_band ? c->nf : na);
                for (int r = 0; r < c->bh; ++r) {
                    c->dlo[r] = c->rlo[r];
                    c->dhi[r] = c->rhi[r];
                }
                for (size_t i = 0; i < na; ++i) {
                    uint32_t f = c->active[i];
                    if (tri_bands(c, &v, f, band_rows, halo, nbands, &b0, &b1) && b1 > b)
                        c->active[keep++] = f;
                }
                na = keep;
                shade_band(c, &v, y0, y1, pixels, stride);
                if (p->line_segment_count) draw_lines(c, &v);
                downsample(c, y0, y1, pixels, stride);
            }
        }
    }
    mdc__diag_ok(diag);
    return MDC_OK;
oom:
    return mdc__fail_simple(diag, MDC_ERROR_OUT_OF_MEMORY, "no memory for rendering");
}

static mdc_status render_start(ctx *c, mdc_render_params *rp, const double *positions,
                               size_t vertex_count, const uint32_t *triangles,
                               size_t triangle_count, const mdc_render_params *params,
                               mdc_diag *diag)
{
    mdc_status st;
    memset(c, 0, sizeof *c);
    mdc_render_params_init(rp, sizeof *rp);
    if ((st = mdc__params_copy(rp, sizeof *rp, params, diag, "mdc_render_params")) != MDC_OK)
        return st;
    if ((st = check_params(rp, diag)) != MDC_OK) return st;
    if (!mdc__alloc_init(&c->al, rp->allocator))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "allocator lacks one of its functions");
    if ((vertex_count && !positions) || (triangle_count && !triangles))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "positions or triangles is NULL");
    if (triangle_count >= UINT32_MAX)
        return mdc__fail_simple(diag, MDC_ERROR_LIMIT_EXCEEDED, "%zu triangles; at most %lu",
                                triangle_count, (unsigned long)UINT32_MAX - 1);
    c->p = rp;
    c->pos = positions;
    c->nv = vertex_count;
    c->tri = triangles;
    c->nf = triangle_count;
    return MDC_OK;
}

mdc_status mdc_render_to_buffer(const double *positions, size_t vertex_count,
                                const uint32_t *triangles, size_t triangle_count,
                                const mdc_render_params *params, unsigned char *pixels,
                                size_t stride, mdc_diag *diag)
{
    mdc_render_params rp;
    ctx c;
    mdc_status st = render_start(&c, &rp, positions, vertex_count, triangles, triangle_count,
                                 params, diag);
    if (st != MDC_OK) return st;
    if (!pixels || stride / 4 < rp.width)
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "pixels is NULL or stride %zu is below 4 * width", stride);
    /* the last row must lie within the address space, or row offsets wrap */
    if (rp.height > 1 && stride > (SIZE_MAX - 4 * (size_t)rp.width) / (rp.height - 1))
        return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT,
                                "stride %zu times %u rows overflows the address space", stride,
                                (unsigned)rp.height);
    st = render_core(&c, pixels, stride, diag);
    ctx_free(&c);
    return st;
}

mdc_status mdc_render(const double *positions, size_t vertex_count, const uint32_t *triangles,
                      size_t triangle_count, const mdc_render_params *params, mdc_image *out,
                      mdc_diag *diag)
{
    mdc_render_params rp;
    mdc_image img;
    ctx c;
    mdc_status st = render_start(&c, &rp, positions, vertex_count, triangles, triangle_count,
                                 params, diag);
    if (st != MDC_OK) return st;
    if (!out) return mdc__fail_simple(diag, MDC_ERROR_INVALID_ARGUMENT, "out is NULL");
    st = mdc_image_create(rp.width, rp.height, NULL, rp.allocator, &img, diag);
    if (st != MDC_OK) return st;
    st = render_core(&c, img.pixels, img.stride, diag);
    ctx_free(&c);
    if (st != MDC_OK) {
        mdc_image_free(&img);
        return st;
    }
    *out = img;
    return MDC_OK;
}
