/* Software renderer: camera conventions and exact coverage of an
 * axis-aligned box, the z-buffer, the label palette and recolouring,
 * overlay lines, view grids and bands, and that hostile triangles (off
 * screen, degenerate, 1e30, NaN, Inf) never touch memory outside the image. */
#include "render.h"
#include "test.h"

#include <float.h>

#include <meshdecomp/meshdecomp_experimental.h>

/* A box [-sx, sx] x [-sy, sy] x [-sz, sz], outward-facing triangles. */
static void make_box(double sx, double sy, double sz, double *pos, uint32_t *tri)
{
    static const uint32_t quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                         {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (int i = 0; i < 8; ++i) {
        pos[3 * i] = (i & 4) ? sx : -sx;
        pos[3 * i + 1] = (i & 2) ? sy : -sy;
        pos[3 * i + 2] = (i & 1) ? sz : -sz;
    }
    for (int q = 0; q < 6; ++q) {
        uint32_t *t = tri + 6 * q;
        t[0] = quads[q][0], t[1] = quads[q][1], t[2] = quads[q][2];
        t[3] = quads[q][0], t[4] = quads[q][2], t[5] = quads[q][3];
    }
}

static int is_bg(const mdc_image *im, uint32_t x, uint32_t y)
{
    const unsigned char *p = im->pixels + (size_t)y * im->stride + 4 * (size_t)x;
    return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

/* Checks that the covered pixels are exactly [x0, x1) x [y0, y1) up to one
 * pixel at the border. */
static int covers_rect(const mdc_image *im, double x0, double y0, double x1, double y1)
{
    for (uint32_t y = 0; y < im->height; ++y)
        for (uint32_t x = 0; x < im->width; ++x) {
            double cx = x + 0.5, cy = y + 0.5;
            int inside = cx > x0 + 1 && cx < x1 - 1 && cy > y0 + 1 && cy < y1 - 1;
            int outside = cx < x0 - 1 || cx > x1 + 1 || cy < y0 - 1 || cy > y1 + 1;
            if (inside && is_bg(im, x, y)) {
                printf("  pixel %u,%u should be covered\n", (unsigned)x, (unsigned)y);
                return 0;
            }
            if (outside && !is_bg(im, x, y)) {
                printf("  pixel %u,%u should be background\n", (unsigned)x, (unsigned)y);
                return 0;
            }
        }
    return 1;
}

static void base_params(mdc_render_params *p, uint32_t w, uint32_t h)
{
    MDC_RENDER_PARAMS_INIT(p);
    p->width = w;
    p->height = h;
    p->auto_view = 0;
    p->azimuth = 0.0;
    p->elevation = 0.0;
    p->margin = 0.1;
}

TEST(cube_along_an_axis_covers_the_expected_rectangle)
{
    double pos[24];
    uint32_t tri[36];
    mdc_render_params p;
    mdc_image im;
    make_box(1, 1, 1, pos, tri);
    for (uint32_t ss = 1; ss <= 3; ++ss) {
        base_params(&p, 120, 100);
        p.supersample = ss;
        ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_OK);
        ASSERT_EQ(im.width, 120);
        ASSERT_EQ(im.stride, 480);
        /* margin 10 px of the shorter side: the square is 80 px, centred */
        ASSERT_TRUE(covers_rect(&im, 20, 10, 100, 90));
        mdc_image_free(&im);
        ASSERT_TRUE(im.pixels == NULL);
    }
}

TEST(camera_conventions_follow_azimuth_elevation_and_up)
{
    /* a 4 x 2 x 1 box: seen from +z it is 4 wide and 2 high, from +x 1
     * wide, from the top 4 wide and 1 high */
    double pos[24];
    uint32_t tri[36];
    mdc_render_params p;
    mdc_image im;
    make_box(2, 1, 0.5, pos, tri);
    base_params(&p, 200, 200);
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_OK);
    ASSERT_TRUE(covers_rect(&im, 20, 60, 180, 140)); /* scale 40 px per unit */
    mdc_image_free(&im);
    p.azimuth = 90;
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_OK);
    ASSERT_TRUE(covers_rect(&im, 60, 20, 140, 180)); /* 1 x 2: scale 80 */
    mdc_image_free(&im);
    p.azimuth = 0;
    p.elevation = 90;
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_OK);
    ASSERT_TRUE(covers_rect(&im, 20, 80, 180, 120)); /* 4 x 1 */
    mdc_image_free(&im);
    p.elevation = 0;
    p.up_axis = 2; /* z up: from the front (-y) we see x by z */
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_OK);
    ASSERT_TRUE(covers_rect(&im, 20, 80, 180, 120));
    mdc_image_free(&im);
}

TEST(bands_and_supersampling_leave_no_seams)
{
    /* large enough for several bands at supersample 4 */
    double pos[24];
    uint32_t tri[36];
    mdc_render_params p;
    mdc_image im;
    make_box(1, 1, 1, pos, tri);
    base_params(&p, 1000, 900);
    p.supersample = 4;
    p.outlines = 1;
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_OK);
    ASSERT_TRUE(covers_rect(&im, 140, 90, 860, 810));
    mdc_image_free(&im);
}

TEST(grid_of_views_puts_one_view_in_each_cell)
{
    double pos[24];
    uint32_t tri[36];
    mdc_render_params p;
    mdc_image im;
    make_box(1, 1, 1, pos, tri);
    base_params(&p, 200, 200);
    p.views = 4;
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_OK);
    /* each 100 x 100 cell has a square of side 80 in its middle */
    for (int cy = 0; cy < 2; ++cy)
        for (int cx = 0; cx < 2; ++cx) {
            ASSERT_TRUE(!is_bg(&im, (uint32_t)(100 * cx + 50), (uint32_t)(100 * cy + 50)));
            ASSERT_TRUE(is_bg(&im, (uint32_t)(100 * cx + 5), (uint32_t)(100 * cy + 5)));
        }
    mdc_image_free(&im);
}

static void pixel(const mdc_image *im, uint32_t x, uint32_t y, unsigned char *rgb)
{
    memcpy(rgb, im->pixels + (size_t)y * im->stride + 4 * (size_t)x, 3);
}

static double rgb_dist(const unsigned char *a, const unsigned char *b)
{
    double d = 0;
    for (int k = 0; k < 3; ++k) d += (double)(a[k] - b[k]) * (a[k] - b[k]);
    return sqrt(d);
}

TEST(z_buffer_hides_the_back_triangle_in_any_order)
{
    /* red at z = -1 behind blue at z = +1; the eye looks from +z */
    const double pos[] = {-1, -1, -1, 1, -1, -1, 0, 1, -1, -1, -1, 1, 1, -1, 1, 0, 1, 1};
    const uint32_t red_first[] = {0, 1, 2, 3, 4, 5}, blue_first[] = {3, 4, 5, 0, 1, 2};
    const unsigned char rb[] = {255, 0, 0, 0, 0, 255}, br[] = {0, 0, 255, 255, 0, 0};
    for (int order = 0; order < 2; ++order)
        for (int proj = 0; proj < 2; ++proj) {
            mdc_render_params p;
            mdc_image im;
            unsigned char c[3];
            base_params(&p, 64, 64);
            p.shading = MDC_SHADING_NONE;
            p.projection = proj ? MDC_PROJECTION_PERSPECTIVE : MDC_PROJECTION_ORTHOGRAPHIC;
            p.face_rgb = order ? br : rb;
            ASSERT_STATUS(mdc_render(pos, 6, order ? blue_first : red_first, 2, &p, &im, NULL),
                          MDC_OK);
            pixel(&im, 32, 32, c);
            mdc_image_free(&im);
            ASSERT_EQ(c[0], 0);
            ASSERT_EQ(c[2], 255);
        }
}

TEST(back_faces_are_culled_only_when_asked)
{
    const double pos[] = {-1, -1, 0, 1, -1, 0, 0, 1, 0};
    const uint32_t ccw[] = {0, 1, 2}, cw[] = {0, 2, 1};
    mdc_render_params p;
    mdc_image im;
    base_params(&p, 32, 32);
    p.cull_backfaces = 1;
    ASSERT_STATUS(mdc_render(pos, 3, ccw, 1, &p, &im, NULL), MDC_OK);
    ASSERT_TRUE(!is_bg(&im, 16, 16)); /* counter-clockwise toward the eye: front */
    mdc_image_free(&im);
    ASSERT_STATUS(mdc_render(pos, 3, cw, 1, &p, &im, NULL), MDC_OK);
    ASSERT_TRUE(is_bg(&im, 16, 16));
    mdc_image_free(&im);
    p.cull_backfaces = 0;
    ASSERT_STATUS(mdc_render(pos, 3, cw, 1, &p, &im, NULL), MDC_OK);
    ASSERT_TRUE(!is_bg(&im, 16, 16));
    mdc_image_free(&im);
}

TEST(different_labels_get_clearly_different_colours)
{
    /* a quad of two triangles, labelled 0 and 1, then 5 and 6 */
    const double pos[] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    const uint32_t tri[] = {0, 1, 2, 0, 2, 3};
    const uint32_t labels[][2] = {{0, 1}, {5, 6}, {41, 42}};
    for (int i = 0; i < 3; ++i) {
        mdc_render_params p;
        mdc_image im;
        unsigned char a[3], b[3], want[3];
        base_params(&p, 64, 64);
        p.shading = MDC_SHADING_NONE;
        p.face_labels = labels[i];
        ASSERT_STATUS(mdc_render(pos, 4, tri, 2, &p, &im, NULL), MDC_OK);
        pixel(&im, 44, 44, a); /* below the diagonal: triangle 0 */
        pixel(&im, 20, 20, b);
        mdc_image_free(&im);
        mdc_render_label_color(labels[i][0], want);
        ASSERT_EQ(a[0], want[0]);
        ASSERT_EQ(a[1], want[1]);
        ASSERT_EQ(a[2], want[2]);
        ASSERT_GE(rgb_dist(a, b), 60.0);
    }
}

TEST(palette_separates_neighbouring_labels)
{
    unsigned char c[13][3], a[3], b[3];
    double worst = 1e9;
    for (uint32_t l = 0; l < 12; ++l) mdc_render_label_color(l, c[l]);
    for (int i = 0; i < 12; ++i)
        for (int j = i + 1; j < 12; ++j) {
            double d = rgb_dist(c[i], c[j]);
            if (d < worst) worst = d;
        }
    printf("  smallest distance among the first 12 colours: %.1f\n", worst);
    ASSERT_GE(worst, 35.0);
    worst = 1e9;
    for (uint32_t l = 0; l < 100000; ++l) {
        double d;
        mdc_render_label_color(l, a);
        mdc_render_label_color(l + 1, b);
        d = rgb_dist(a, b);
        if (d < worst) worst = d;
    }
    printf("  smallest distance between labels k and k+1: %.1f\n", worst);
    ASSERT_GE(worst, 60.0);
    mdc_render_label_color(UINT32_MAX, a);
    ASSERT_EQ(a[0], a[1]);
    ASSERT_EQ(a[1], a[2]);
}

/* A w x h grid of quads; the label of each quad is given per cell. */
static void make_grid(int w, int h, double *pos, uint32_t *tri)
{
    for (int y = 0; y <= h; ++y)
        for (int x = 0; x <= w; ++x) {
            double *q = pos + 3 * (y * (w + 1) + x);
            q[0] = x;
            q[1] = y;
            q[2] = 0;
        }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            uint32_t a = (uint32_t)(y * (w + 1) + x), b = a + 1, c = a + (uint32_t)w + 2,
                     d = a + (uint32_t)w + 1;
            uint32_t *t = tri + 6 * (y * w + x);
            t[0] = a, t[1] = b, t[2] = c, t[3] = a, t[4] = c, t[5] = d;
        }
}

TEST(equal_depths_go_to_the_lower_triangle_id_in_every_band)
{
    /* a tall quad drawn twice at the same depth: red as two halves, then
     * blue whole. Every covered pixel is red, in all the bands of a tall
     * supersampled image, though in the lower half's bands the blue quad
     * (listed from the first band on) comes before the red half (listed
     * from the middle). Rows 550 to 5450 are covered. */
    const double pos[] = {-1, -125, 0, 1, -125, 0, 1, 0, 0, -1, 0, 0, 1, 125, 0, -1, 125, 0};
    const uint32_t tri[] = {3, 2, 4, 3, 4, 5, 0, 1, 2, 0, 2, 3, 0, 1, 4, 0, 4, 5};
    const unsigned char rgb[] = {255, 0, 0, 255, 0, 0, 255, 0, 0, 255, 0, 0, 0, 0, 255, 0, 0, 255};
    mdc_render_params p;
    mdc_image im;
    unsigned char c[3];
    base_params(&p, 48, 6000);
    p.shading = MDC_SHADING_NONE;
    p.supersample = 3;
    p.face_rgb = rgb;
    ASSERT_STATUS(mdc_render(pos, 6, tri, 6, &p, &im, NULL), MDC_OK);
    for (uint32_t y = 620; y < 5380; y += 7) {
        pixel(&im, 24, y, c);
        ASSERT_EQ(c[0], 255);
        ASSERT_EQ(c[2], 0);
    }
    mdc_image_free(&im);
}

TEST(pixels_written_at_once_match_the_per_sample_path)
{
    /* A labelled, bumpy grid with outlines: drawn alone, most pixels take
     * the short path to the output; with a line of width 0 (which draws
     * nothing) every pixel goes through the samples. The pictures must be
     * equal, and hold outline pixels for the comparison to mean anything. */
    enum { W = 16, H = 12 };
    double pos[3 * (W + 1) * (H + 1)], lp[6];
    uint32_t tri[6 * W * H], labels[2 * W * H], seg[2] = {0, 1};
    make_grid(W, H, pos, tri);
    for (int i = 0; i < (W + 1) * (H + 1); ++i)
        pos[3 * i + 2] = 0.8 * sin(0.7 * pos[3 * i]) * cos(0.5 * pos[3 * i + 1]);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            labels[2 * (y * W + x)] = labels[2 * (y * W + x) + 1] = (uint32_t)((x / 5) + 4 * (y / 4));
    memcpy(lp, pos, 3 * sizeof *lp);             /* two mesh vertices: the fit */
    memcpy(lp + 3, pos + 3 * W, 3 * sizeof *lp); /* stays the same */
    for (int proj = 0; proj < 2; ++proj) {
        mdc_render_params p;
        mdc_image a, b;
        size_t differ = 0, dark = 0;
        base_params(&p, 200, 150);
        p.azimuth = 25.0;
        p.elevation = 35.0;
        p.supersample = 3;
        p.outlines = 1;
        p.face_labels = labels;
        p.recolor_labels = 1;
        p.projection = proj ? MDC_PROJECTION_PERSPECTIVE : MDC_PROJECTION_ORTHOGRAPHIC;
        ASSERT_STATUS(mdc_render(pos, (W + 1) * (H + 1), tri, 2 * W * H, &p, &a, NULL), MDC_OK);
        p.line_points = lp;
        p.line_point_count = 2;
        p.line_segments = seg;
        p.line_segment_count = 1;
        p.line_style[0].width = 0.0;
        ASSERT_STATUS(mdc_render(pos, (W + 1) * (H + 1), tri, 2 * W * H, &p, &b, NULL), MDC_OK);
        for (uint32_t y = 0; y < a.height; ++y)
            for (uint32_t x = 0; x < a.width; ++x) {
                const unsigned char *pa = a.pixels + (size_t)y * a.stride + 4 * (size_t)x;
                const unsigned char *pb = b.pixels + (size_t)y * b.stride + 4 * (size_t)x;
                differ += memcmp(pa, pb, 4) != 0;
                dark += pa[0] < 60 && pa[1] < 60 && pa[2] < 60;
            }
        mdc_image_free(&a);
        mdc_image_free(&b);
        ASSERT_EQ(differ, (size_t)0);
        ASSERT_GE(dark, (size_t)100);
    }
}

TEST(recolouring_gives_neighbours_different_palette_indices)
{
    enum { W = 12, H = 9 };
    double pos[3 * (W + 1) * (H + 1)];
    uint32_t tri[6 * W * H], labels[2 * W * H], *idx = NULL;
    mdc__alloc al;
    make_grid(W, H, pos, tri);
    /* 3 x 3 cells per label, labels far apart and out of order; label k
     * and k + 1 are never neighbours here, so only recolouring separates
     * the neighbours by palette index */
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            uint32_t l = (uint32_t)((x / 3) * 1000 + (y / 3) * 7 + 100000);
            labels[2 * (y * W + x)] = labels[2 * (y * W + x) + 1] = l;
        }
    labels[0] = labels[1] = UINT32_MAX; /* unlabelled faces stay so */
    ASSERT_TRUE(mdc__alloc_init(&al, NULL));
    ASSERT_TRUE(mdc__recolor_labels(&al, tri, 2 * W * H, labels, &idx));
    ASSERT_EQ(idx[0], UINT32_MAX);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            size_t f = 2 * (size_t)(y * W + x);
            if (labels[f] == UINT32_MAX) continue;
            ASSERT_TRUE(idx[f] < 12);
            ASSERT_EQ(idx[f], idx[f + 1]);
            if (x + 1 < W && labels[f + 2] != labels[f] && labels[f + 2] != UINT32_MAX)
                ASSERT_NE(idx[f], idx[f + 2]);
            if (y + 1 < H && labels[f + 2 * W] != labels[f] && labels[f + 2 * W] != UINT32_MAX)
                ASSERT_NE(idx[f], idx[f + 2 * W]);
        }
    mdc__free(&al, idx);
    {
        /* two labels along a long seam: many shared edges, one neighbour */
        enum { LW = 60 };
        double lpos[3 * (LW + 1) * 3];
        uint32_t ltri[6 * LW * 2], llab[2 * LW * 2];
        make_grid(LW, 2, lpos, ltri);
        for (int f = 0; f < 2 * LW * 2; ++f) llab[f] = f < 2 * LW ? 4u : 9u;
        ASSERT_TRUE(mdc__recolor_labels(&al, ltri, 2 * LW * 2, llab, &idx));
        ASSERT_NE(idx[0], idx[2 * LW]);
        mdc__free(&al, idx);
    }
    {
        /* and in pictures, neighbouring regions differ clearly */
        mdc_render_params p;
        mdc_image im;
        unsigned char a[3], b[3];
        base_params(&p, 240, 180);
        p.margin = 0;
        p.shading = MDC_SHADING_NONE;
        p.face_labels = labels;
        p.recolor_labels = 1;
        ASSERT_STATUS(mdc_render(pos, (W + 1) * (H + 1), tri, 2 * W * H, &p, &im, NULL), MDC_OK);
        for (int cy = 0; cy < 3; ++cy)
            for (int cx = 0; cx + 1 < 4; ++cx) {
                pixel(&im, (uint32_t)(60 * cx + 30), (uint32_t)(60 * cy + 30), a);
                pixel(&im, (uint32_t)(60 * cx + 90), (uint32_t)(60 * cy + 30), b);
                ASSERT_GE(rgb_dist(a, b), 60.0);
            }
        mdc_image_free(&im);
    }
}

TEST(lines_respect_depth_unless_on_top)
{
    /* a quad at z = 0 and a horizontal line behind it at z = -1 */
    const double pos[] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    const uint32_t tri[] = {0, 1, 2, 0, 2, 3};
    const double lp[] = {-0.8, 0, -1, 0.8, 0, -1, -0.8, 0.5, 0.001, 0.8, 0.5, 0.001};
    const uint32_t seg[] = {0, 1, 2, 3};
    const uint8_t kinds[] = {0, 1};
    mdc_render_params p;
    mdc_image im;
    unsigned char c[3], quad[3];
    base_params(&p, 100, 100);
    p.shading = MDC_SHADING_NONE;
    p.line_points = lp;
    p.line_point_count = 4;
    p.line_segments = seg;
    p.line_segment_count = 2;
    p.line_kinds = kinds;
    p.line_style[1].dash = 0; /* solid and wide, so that a pixel on it is all line */
    p.line_style[1].width = 3;
    ASSERT_STATUS(mdc_render(pos, 4, tri, 2, &p, &im, NULL), MDC_OK);
    pixel(&im, 50, 50, c);
    pixel(&im, 50, 70, quad);
    ASSERT_TRUE(rgb_dist(c, quad) < 1.0); /* hidden behind the quad */
    pixel(&im, 50, 30, c);                /* on the surface: shows (blue) */
    ASSERT_TRUE(c[2] > 150 && c[0] < 100);
    mdc_image_free(&im);
    p.line_depth = MDC_LINES_ON_TOP;
    ASSERT_STATUS(mdc_render(pos, 4, tri, 2, &p, &im, NULL), MDC_OK);
    pixel(&im, 50, 50, c);
    ASSERT_TRUE(c[0] > 150 && c[1] < 100); /* red on top */
    mdc_image_free(&im);
    p.line_depth = MDC_LINES_XRAY;
    ASSERT_STATUS(mdc_render(pos, 4, tri, 2, &p, &im, NULL), MDC_OK);
    pixel(&im, 50, 50, c);
    ASSERT_TRUE(c[0] > quad[0] - 1 && rgb_dist(c, quad) > 10 && c[1] > 100); /* faint red */
    mdc_image_free(&im);
}

TEST(rendering_is_deterministic_and_fills_a_caller_buffer)
{
    double pos[24];
    uint32_t tri[36], labels[12];
    mdc_render_params p;
    mdc_image a;
    unsigned char *buf;
    size_t stride = 4 * 70 + 12;
    make_box(1, 0.7, 0.4, pos, tri);
    for (int i = 0; i < 12; ++i) labels[i] = (uint32_t)(i / 2);
    MDC_RENDER_PARAMS_INIT(&p);
    p.width = 70;
    p.height = 50;
    p.supersample = 2;
    p.face_labels = labels;
    p.outlines = 1;
    p.wireframe = 1;
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &a, NULL), MDC_OK);
    buf = (unsigned char *)malloc(stride * 50);
    ASSERT_STATUS(mdc_render_to_buffer(pos, 8, tri, 12, &p, buf, stride, NULL), MDC_OK);
    for (int y = 0; y < 50; ++y)
        ASSERT_TRUE(memcmp(buf + (size_t)y * stride, a.pixels + (size_t)y * a.stride, 4 * 70) == 0);
    free(buf);
    mdc_image_free(&a);
}

TEST(bad_arguments_are_rejected)
{
    double pos[24];
    uint32_t tri[36], bad[3] = {0, 1, 8};
    mdc_render_params p;
    mdc_image im;
    mdc_diag diag;
    unsigned char rgb[36], buf[64];
    uint32_t labels[12] = {0};
    make_box(1, 1, 1, pos, tri);
    memset(&im, 0x5a, sizeof im);
    MDC_RENDER_PARAMS_INIT(&p);
    p.width = 0;
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_ERROR_INVALID_ARGUMENT);
    p.width = MDC_IMAGE_MAX_SIDE + 1;
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_ERROR_LIMIT_EXCEEDED);
    MDC_RENDER_PARAMS_INIT(&p);
    p.views = 0;
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_ERROR_INVALID_ARGUMENT);
    p.views = 17;
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_ERROR_INVALID_ARGUMENT);
    MDC_RENDER_PARAMS_INIT(&p);
    p.supersample = 9;
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_ERROR_INVALID_ARGUMENT);
    MDC_RENDER_PARAMS_INIT(&p);
    p.face_rgb = rgb;
    p.face_labels = labels;
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_ERROR_INVALID_ARGUMENT);
    MDC_RENDER_PARAMS_INIT(&p);
    p.zoom = NAN;
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_ERROR_INVALID_ARGUMENT);
    MDC_RENDER_PARAMS_INIT(&p);
    p.struct_size = sizeof p + 1;
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_ERROR_STRUCT_SIZE);
    ASSERT_STATUS(mdc_render(pos, 8, bad, 1, NULL, &im, &diag), MDC_ERROR_INDEX_OUT_OF_RANGE);
    ASSERT_EQ(diag.face, 0);
    ASSERT_STATUS(mdc_render(NULL, 8, tri, 12, NULL, &im, NULL), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_render(pos, 8, tri, 12, NULL, NULL, NULL), MDC_ERROR_INVALID_ARGUMENT);
    MDC_RENDER_PARAMS_INIT(&p);
    p.width = 4;
    p.height = 4;
    ASSERT_STATUS(mdc_render_to_buffer(pos, 8, tri, 12, &p, buf, 15, NULL),
                  MDC_ERROR_INVALID_ARGUMENT);
    /* *out untouched on failure */
    ASSERT_EQ(im.width, 0x5a5a5a5a);
    /* nothing at all: only the background */
    ASSERT_STATUS(mdc_render(NULL, 0, NULL, 0, &p, &im, NULL), MDC_OK);
    ASSERT_TRUE(is_bg(&im, 1, 1));
    mdc_image_free(&im);
    mdc_image_free(NULL);
    ASSERT_STATUS(mdc_image_create(3, 0, NULL, NULL, &im, NULL), MDC_ERROR_INVALID_ARGUMENT);
}

static uint64_t rs = 0x9e3779b97f4a7c15ULL;
static uint32_t rnd(void)
{
    rs ^= rs << 13;
    rs ^= rs >> 7;
    rs ^= rs << 17;
    return (uint32_t)(rs >> 11);
}

static double hostile_coord(void)
{
    static const double special[] = {1e30, -1e30, 1e300, -1e300, 0.0, 1e-300, 4e9, -4e9};
    uint32_t r = rnd() % 20;
    if (r < 8) return special[r];
    if (r == 8) return NAN;
    if (r == 9) return INFINITY;
    if (r == 10) return -INFINITY;
    if (r == 11) return DBL_MAX;
    return ((double)(rnd() % 20001) - 10000.0) / 1000.0;
}

TEST(hostile_triangles_never_touch_memory_outside_the_image)
{
    enum { NV = 300, NF = 400, GUARD = 64 };
    double *pos = (double *)malloc(sizeof(double) * 3 * NV);
    uint32_t *tri = (uint32_t *)malloc(sizeof(uint32_t) * 3 * NF);
    uint32_t seg[2 * 50];
    uint8_t kinds[50];
    for (int round = 0; round < 60; ++round) {
        mdc_render_params p;
        uint32_t w = 1 + rnd() % 90, h = 1 + rnd() % 70;
        size_t stride = 4 * (size_t)w + (size_t)(rnd() % 3) * 4, total = stride * h + 2 * GUARD;
        unsigned char *mem = (unsigned char *)malloc(total), *px = mem + GUARD;
        mdc_status st;
        memset(mem, 0xa5, total);
        for (int i = 0; i < 3 * NV; ++i)
            pos[i] = round % 3 == 0 ? hostile_coord() : ((double)(rnd() % 2001) - 1000.0) / 100.0;
        if (round % 3 == 1) /* mostly sane, a few vertices far away or broken */
            for (int i = 0; i < 10; ++i) pos[rnd() % (3 * NV)] = hostile_coord();
        for (int i = 0; i < 3 * NF; ++i) tri[i] = rnd() % NV;
        for (int i = 0; i < NF / 10; ++i) tri[3 * (rnd() % NF) + 1] = tri[3 * (rnd() % NF)];
        for (int i = 0; i < 100; ++i) seg[i] = rnd() % NV;
        for (int i = 0; i < 50; ++i) kinds[i] = (uint8_t)(rnd() % 2);
        MDC_RENDER_PARAMS_INIT(&p);
        p.width = w;
        p.height = h;
        p.supersample = 1 + rnd() % 3;
        p.views = 1 + rnd() % 5;
        p.auto_view = (int)(rnd() % 2);
        p.azimuth = (double)(rnd() % 720) - 360.0;
        p.elevation = (double)(rnd() % 181) - 90.0;
        p.projection = rnd() % 2 ? MDC_PROJECTION_PERSPECTIVE : MDC_PROJECTION_ORTHOGRAPHIC;
        p.shading = (mdc_render_shading)(rnd() % 3);
        p.zoom = rnd() % 2 ? 1.0 : pow(10.0, (double)(rnd() % 13) - 6.0);
        p.outlines = (int)(rnd() % 2);
        p.wireframe = (int)(rnd() % 2);
        p.cull_backfaces = (int)(rnd() % 2);
        p.line_points = pos;
        p.line_point_count = NV;
        p.line_segments = seg;
        p.line_segment_count = 50;
        p.line_kinds = kinds;
        p.line_depth = (mdc_render_line_depth)(rnd() % 3);
        p.line_style[0].width = (double)(rnd() % 20);
        st = mdc_render_to_buffer(pos, NV, tri, NF, &p, px, stride, NULL);
        ASSERT_STATUS(st, MDC_OK);
        for (size_t i = 0; i < GUARD; ++i) {
            ASSERT_EQ(mem[i], 0xa5);
            ASSERT_EQ(mem[total - 1 - i], 0xa5);
        }
        for (uint32_t y = 0; y < h; ++y)
            for (size_t i = 4 * (size_t)w; i < stride; ++i) ASSERT_EQ(px[(size_t)y * stride + i], 0xa5);
        free(mem);
    }
    free(pos);
    free(tri);
}

TEST(huge_and_tiny_scenes_still_render)
{
    double pos[24];
    uint32_t tri[36];
    mdc_render_params p;
    mdc_image im;
    for (int e = -300; e <= 300; e += 100) {
        make_box(1, 1, 1, pos, tri);
        for (int i = 0; i < 24; ++i) pos[i] = pos[i] * pow(10.0, e) + 3.0 * pow(10.0, e);
        base_params(&p, 120, 100);
        ASSERT_STATUS(mdc_render(pos, 8, tri, 12, &p, &im, NULL), MDC_OK);
        ASSERT_TRUE(covers_rect(&im, 20, 10, 100, 90));
        mdc_image_free(&im);
    }
}

TEST(allocation_failures_fail_cleanly)
{
    enum { W = 10, H = 8 };
    double pos[3 * (W + 1) * (H + 1)];
    uint32_t tri[6 * W * H], labels[2 * W * H];
    const uint32_t seg[] = {0, 5, 5, 50};
    const uint8_t kinds[] = {0, 1};
    int ok_seen = 0;
    make_grid(W, H, pos, tri);
    for (int i = 0; i < 3 * (W + 1) * (H + 1); i += 3) pos[i + 2] = sin(pos[i]) * cos(pos[i + 1]);
    for (int f = 0; f < 2 * W * H; ++f) labels[f] = (uint32_t)(f / 13);
    for (long n = 0; n < 100 && !ok_seen; ++n) {
        test_alloc t;
        mdc_allocator a = test_alloc_make(&t, n);
        mdc_render_params p;
        mdc_png_params pp;
        mdc_image im;
        mdc_status st;
        MDC_RENDER_PARAMS_INIT(&p);
        p.allocator = &a;
        p.width = 64;
        p.height = 48;
        p.supersample = 2;
        p.face_labels = labels;
        p.recolor_labels = 1;
        p.line_points = pos;
        p.line_point_count = (W + 1) * (H + 1);
        p.line_segments = seg;
        p.line_segment_count = 2;
        p.line_kinds = kinds;
        p.outlines = 1;
        st = mdc_render(pos, (W + 1) * (H + 1), tri, 2 * W * H, &p, &im, NULL);
        if (st == MDC_OK) {
            char path[512];
            MDC_PNG_PARAMS_INIT(&pp);
            pp.allocator = &a;
            snprintf(path, sizeof path, "%s/test_render_alloc.png", MDC_TEST_BINARY_DIR);
            st = mdc_image_write_png(&im, path, &pp, NULL);
            mdc_image_free(&im);
            if (st == MDC_OK) ok_seen = 1;
        }
        if (st != MDC_OK) ASSERT_STATUS(st, MDC_ERROR_OUT_OF_MEMORY);
        ASSERT_EQ(t.live, 0);
    }
    ASSERT_TRUE(ok_seen);
}

int main(void)
{
    RUN(cube_along_an_axis_covers_the_expected_rectangle);
    RUN(camera_conventions_follow_azimuth_elevation_and_up);
    RUN(bands_and_supersampling_leave_no_seams);
    RUN(grid_of_views_puts_one_view_in_each_cell);
    RUN(z_buffer_hides_the_back_triangle_in_any_order);
    RUN(equal_depths_go_to_the_lower_triangle_id_in_every_band);
    RUN(pixels_written_at_once_match_the_per_sample_path);
    RUN(back_faces_are_culled_only_when_asked);
    RUN(different_labels_get_clearly_different_colours);
    RUN(palette_separates_neighbouring_labels);
    RUN(recolouring_gives_neighbours_different_palette_indices);
    RUN(lines_respect_depth_unless_on_top);
    RUN(rendering_is_deterministic_and_fills_a_caller_buffer);
    RUN(bad_arguments_are_rejected);
    RUN(hostile_triangles_never_touch_memory_outside_the_image);
    RUN(huge_and_tiny_scenes_still_render);
    RUN(allocation_failures_fail_cleanly);
    return TEST_FINISH();
}
