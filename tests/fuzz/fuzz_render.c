/* Fuzz target: the software renderer and the PNG writer on small images.
 * Raw arrays from the bytes (coordinates of any value, NaN and 1e300
 * included, indices sometimes out of range), every render parameter
 * (valid, and now and then not), overlay lines with bad indices and
 * non-finite ends; then mdc_render_to_buffer into a padded buffer (which
 * must write only the pixels of each row and the same pixels), and the
 * picture through mdc_png_write with any level, filter and channel
 * setting, decoded again by png_decode.h and compared pixel for pixel.
 * Some runs refuse one allocation or make the sink refuse a write. */
#include "fuzz_common.h"
#include "png_decode.h"

static double pick_or(fz_bytes *b, double lo, double hi)
{
    /* inside [lo, hi] mostly; sometimes a special value (NaN, huge) */
    const uint8_t k = fz_u8(b);
    if (k < 8) return fz_special(b);
    return lo + (hi - lo) * fz_unit(b);
}

static int params_valid(const mdc_render_params *p)
{
    const int ok_view = p->auto_view || (p->azimuth >= -1e6 && p->azimuth <= 1e6 && p->elevation >= -90.0 &&
                                         p->elevation <= 90.0);
    return p->width >= 1 && p->height >= 1 && p->width <= MDC_IMAGE_MAX_SIDE &&
           p->height <= MDC_IMAGE_MAX_SIDE && !(p->face_rgb && p->face_labels) && p->views >= 1 &&
           p->views <= 16 && p->supersample >= 1 && p->supersample <= 8 && (unsigned)p->shading <= 2 &&
           (unsigned)p->projection <= 1 && (unsigned)p->line_depth <= 2 && p->up_axis >= 0 &&
           p->up_axis <= 2 && ok_view && p->fov_degrees >= 1.0 && p->fov_degrees <= 170.0 &&
           p->margin >= 0.0 && p->margin <= 0.45 && p->zoom >= 1e-6 && p->zoom <= 1e6 &&
           p->wire_width >= 0.0 && p->wire_width <= 256.0 && p->line_depth_bias >= 0.0 &&
           p->line_depth_bias <= 1.0 && p->xray_alpha >= 0.0 && p->xray_alpha <= 1.0 &&
           p->line_style[0].width >= 0.0 && p->line_style[0].width <= 256.0 && p->line_style[0].dash >= 0.0 &&
           p->line_style[0].dash <= 1e6 && p->line_style[1].width >= 0.0 && p->line_style[1].width <= 256.0 &&
           p->line_style[1].dash >= 0.0 && p->line_style[1].dash <= 1e6;
}

static void check_png(const mdc_image *img, fz_bytes *b)
{
    fz_alloc fa;
    mdc_png_params pp;
    fz_sink sk;
    mdc_diag d;
    mdc_status st;
    const int in_ch = (fz_u8(b) & 1) ? 3 : 4;
    unsigned char *src = img->pixels, *rgb = NULL;
    size_t stride = img->stride;
    MDC_PNG_PARAMS_INIT(&pp);
    pp.level = fz_u8(b) % 11;
    if (fz_u8(b) == 0) pp.level = -1; /* -1 and 10 are refused */
    pp.filter = (int)(fz_u8(b) % 7) - 1;                  /* 5 is refused */
    pp.channels = (int)FZ_PICK(b, ((const int[]){0, 3, 4, 0, 2}));
    if (in_ch == 3) {
        /* the same picture as packed RGB rows with some padding */
        stride = 3 * (size_t)img->width + fz_u8(b) % 5;
        rgb = (unsigned char *)malloc(stride * img->height);
        FZ_CHECK(rgb != NULL);
        memset(rgb, 0x5a, stride * img->height);
        for (uint32_t y = 0; y < img->height; ++y)
            for (uint32_t x = 0; x < img->width; ++x)
                memcpy(rgb + y * stride + 3 * (size_t)x, img->pixels + y * img->stride + 4 * (size_t)x, 3);
        src = rgb;
    }
    memset(&sk, 0, sizeof sk);
    sk.fail_at = -1;
    st = mdc_png_write(src, img->width, img->height, stride, in_ch, &pp, fz_sink_write, &sk, &d);
    fz_check_diag(&d, st);
    if (pp.level < 0 || pp.level > 9 || pp.filter > 4 || pp.channels == 2) {
        FZ_CHECK(st == MDC_ERROR_INVALID_ARGUMENT);
    } else {
        uint32_t w = 0, h = 0;
        int ch = 0;
        const char *why;
        uint8_t *px;
        int opaque = 1;
        FZ_CHECK(st == MDC_OK);
        px = pd_png(sk.data, sk.size, &w, &h, &ch, &why);
        if (!px) {
            /* FZ_DUMP_PNG=file keeps the file that did not decode */
            const char *dump = getenv("FZ_DUMP_PNG");
            FILE *f = dump ? fopen(dump, "wb") : NULL;
            fprintf(stderr, "png: %s\n", why);
            if (f) {
                fwrite(sk.data, 1, sk.size, f);
                fclose(f);
            }
        }
        FZ_CHECK(px != NULL && w == img->width && h == img->height);
        if (in_ch == 4)
            for (uint32_t y = 0; y < h; ++y)
                for (uint32_t x = 0; x < w; ++x) opaque &= src[y * stride + 4 * (size_t)x + 3] == 255;
        /* the colour type: RGB when asked, or when every pixel is opaque
         * and nothing was asked; RGBA otherwise (for RGBA input) */
        if (in_ch == 3 || pp.channels == 3 || (pp.channels == 0 && opaque)) FZ_CHECK(ch == 3);
        else FZ_CHECK(ch == 4);
        for (uint32_t y = 0; y < h; ++y)
            for (uint32_t x = 0; x < w; ++x)
                FZ_CHECK(memcmp(px + ((size_t)y * w + x) * (size_t)ch, src + y * stride + (size_t)x * (size_t)in_ch,
                                (size_t)ch) == 0);
        free(px);
        if (sk.calls > 0 && (fz_u8(b) & 1)) {
            fz_sink bad;
            memset(&bad, 0, sizeof bad);
            bad.fail_at = (long)(fz_u8(b) % sk.calls);
            FZ_CHECK(mdc_png_write(src, img->width, img->height, stride, in_ch, &pp, fz_sink_write, &bad, &d) ==
                     MDC_ERROR_IO);
            free(bad.data);
        }
        {
            /* one allocation refused */
            mdc_allocator a = fz_alloc_make(&fa, (long)(fz_u8(b) % 4), 0);
            fz_sink other;
            memset(&other, 0, sizeof other);
            other.fail_at = -1;
            pp.allocator = &a;
            st = mdc_png_write(src, img->width, img->height, stride, in_ch, &pp, fz_sink_write, &other, &d);
            FZ_CHECK(st == MDC_OK || st == MDC_ERROR_OUT_OF_MEMORY);
            if (st == MDC_OK) FZ_CHECK(other.size == sk.size && memcmp(other.data, sk.data, sk.size) == 0);
            fz_check_oom(&fa, st);
            FZ_CHECK(fa.live == 0);
            free(other.data);
        }
    }
    free(sk.data);
    free(rgb);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_bytes b = {data, size};
    const uint8_t f1 = fz_u8(&b), f2 = fz_u8(&b), f3 = fz_u8(&b);
    fz_soup *soup = (fz_soup *)malloc(sizeof *soup);
    mdc_render_params rp;
    unsigned char *face_rgb = NULL;
    uint32_t *face_labels = NULL;
    double lp[3 * 16];
    uint32_t ls[2 * 24];
    uint8_t lk[24];
    size_t nlp, nls;
    mdc_image img;
    mdc_diag d;
    mdc_status st;
    fz_alloc fa;
    mdc_allocator a;
    int bad_index = 0;

    FZ_CHECK(soup != NULL);
    fz_soup_from_bytes(&b, soup, 1);
    for (size_t i = 0; i < 3 * soup->nf; ++i) bad_index |= soup->tri[i] >= soup->nv;

    MDC_RENDER_PARAMS_INIT(&rp);
    rp.width = 1 + fz_u8(&b) % 40;
    rp.height = 1 + fz_u8(&b) % 40;
    if ((f1 & 0x0f) == 0x0f) {
        /* sizes the call must refuse */
        if (f1 & 0x10) rp.width = 0;
        else rp.height = MDC_IMAGE_MAX_SIDE + 1;
    }
    switch (f1 >> 6) {
    case 1:
        face_rgb = (unsigned char *)malloc(3 * soup->nf);
        FZ_CHECK(face_rgb != NULL);
        for (size_t i = 0; i < 3 * soup->nf; ++i) face_rgb[i] = fz_u8(&b);
        rp.face_rgb = face_rgb;
        break;
    case 2:
    case 3:
        face_labels = (uint32_t *)malloc(soup->nf * sizeof(uint32_t));
        FZ_CHECK(face_labels != NULL);
        for (size_t i = 0; i < soup->nf; ++i) face_labels[i] = (f1 >> 6) == 2 ? fz_u8(&b) % 6 : fz_u32(&b);
        rp.face_labels = face_labels;
        rp.recolor_labels = f2 & 1;
        if ((f1 & 0x30) == 0x30 && face_rgb == NULL) {
            /* both colourings: refused */
            face_rgb = (unsigned char *)calloc(3 * soup->nf, 1);
            FZ_CHECK(face_rgb != NULL);
            rp.face_rgb = face_rgb;
        }
        break;
    default: break;
    }
    rp.shading = (mdc_render_shading)(fz_u8(&b) % 3);
    rp.cull_backfaces = (f2 >> 1) & 1;
    rp.outlines = (f2 >> 2) & 1;
    rp.wireframe = (f2 >> 3) & 1;
    rp.wire_width = pick_or(&b, 0.0, 4.0);
    rp.auto_view = !((f2 >> 4) & 1);
    rp.azimuth = pick_or(&b, -720.0, 720.0);
    rp.elevation = pick_or(&b, -90.0, 90.0);
    rp.up_axis = fz_u8(&b) % 3;
    rp.projection = (mdc_render_projection)((f2 >> 5) & 1);
    rp.fov_degrees = pick_or(&b, 1.0, 170.0);
    rp.margin = pick_or(&b, 0.0, 0.45);
    rp.zoom = pick_or(&b, 0.1, 8.0);
    rp.views = 1 + fz_u8(&b) % 9;
    rp.supersample = 1 + fz_u8(&b) % 3;
    if ((f3 & 7) == 7) {
        /* values the call must refuse */
        switch (fz_u8(&b) % 4) {
        case 0: rp.views = 17; break;
        case 1: rp.supersample = (f3 & 8) ? 0 : 9; break;
        case 2: rp.up_axis = 3; break;
        default: rp.shading = (mdc_render_shading)3; break;
        }
    }
    /* overlay lines: points may be non-finite, segments may point anywhere */
    nlp = fz_u8(&b) % 17;
    nls = fz_u8(&b) % 25;
    for (size_t i = 0; i < 3 * nlp; ++i) lp[i] = fz_u8(&b) < 16 ? fz_special(&b) : (fz_u8(&b) % 16) - 8.0;
    for (size_t i = 0; i < 2 * nls; ++i) ls[i] = fz_u8(&b) % 20;
    for (size_t i = 0; i < nls; ++i) lk[i] = fz_u8(&b) % 2;
    if (nls) {
        rp.line_points = lp;
        rp.line_point_count = nlp;
        rp.line_segments = ls;
        rp.line_segment_count = nls;
        rp.line_kinds = (f3 & 0x10) ? lk : NULL;
        rp.line_style[0].width = pick_or(&b, 0.0, 6.0);
        rp.line_style[1].dash = pick_or(&b, 0.0, 8.0);
        rp.line_depth = (mdc_render_line_depth)(fz_u8(&b) % 3);
        rp.line_depth_bias = pick_or(&b, 0.0, 0.1);
        rp.xray_alpha = pick_or(&b, 0.0, 1.0);
    }
    a = fz_alloc_make(&fa, (f3 & 0x60) == 0x60 ? (long)(fz_u8(&b) % 8) : -1, 0);
    rp.allocator = &a;

    memset(&img, 0, sizeof img);
    st = mdc_render(soup->pos, soup->nv, soup->tri, soup->nf, &rp, &img, &d);
    fz_check_diag(&d, st);
    fz_check_oom(&fa, st);
    if (!params_valid(&rp)) {
        FZ_CHECK(st == MDC_ERROR_INVALID_ARGUMENT || st == MDC_ERROR_LIMIT_EXCEEDED);
        FZ_CHECK(img.pixels == NULL);
    } else if (st == MDC_OK) {
        FZ_CHECK(!bad_index);
        FZ_CHECK(img.width == rp.width && img.height == rp.height && img.stride >= 4 * (size_t)img.width);
        {
            /* the same picture into a caller's padded buffer, whose padding
             * must stay as it was */
            const size_t stride = 4 * (size_t)rp.width + 8;
            unsigned char *buf = (unsigned char *)malloc(stride * rp.height);
            FZ_CHECK(buf != NULL);
            memset(buf, 0xa5, stride * rp.height);
            rp.allocator = NULL;
            FZ_CHECK(mdc_render_to_buffer(soup->pos, soup->nv, soup->tri, soup->nf, &rp, buf, stride, NULL) ==
                     MDC_OK);
            for (uint32_t y = 0; y < rp.height; ++y) {
                FZ_CHECK(memcmp(buf + y * stride, img.pixels + y * img.stride, 4 * (size_t)rp.width) == 0);
                for (size_t k = 4 * (size_t)rp.width; k < stride; ++k) FZ_CHECK(buf[y * stride + k] == 0xa5);
            }
            free(buf);
        }
        check_png(&img, &b);
        mdc_image_free(&img);
        FZ_CHECK(img.pixels == NULL);
    } else if (st == MDC_ERROR_INDEX_OUT_OF_RANGE) {
        FZ_CHECK(bad_index && d.face < soup->nf);
    } else {
        FZ_CHECK(st == MDC_ERROR_OUT_OF_MEMORY);
    }
    FZ_CHECK(fa.live == 0);
    free(face_rgb);
    free(face_labels);
    free(soup);
    return 0;
}
