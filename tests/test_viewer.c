/* The page of meshdecomp --html (examples/support/viewer.c and viewer.html).
 *
 *   test_viewer                       the page holds the library's .glb
 *                                     byte for byte and loads nothing
 *                                     from elsewhere
 *   test_viewer --chromium PATH       opens the cow's page in headless
 *                                     Chromium, takes a screenshot and
 *                                     checks that the part colours are
 *                                     where the mesh is; exits 77 (ctest's
 *                                     skip) when PATH is empty
 */
#if !defined(_WIN32) && !defined(_POSIX_C_SOURCE)
#define _POSIX_C_SOURCE 200809L /* getpid: a fresh Chromium profile per run */
#endif

#include "meshdecomp/meshdecomp.h"
#include "meshdecomp/meshdecomp_experimental.h"
#include "png_decode.h"
#include "test.h"
#include "viewer.h"

#include <unistd.h>

static char g_chromium[1024]; /* test-process setting, not library state */

/* the byte sink of test.h, under the short names this file uses */
typedef test_bytes bytes;
#define bytes_sink test_bytes_sink

typedef struct cow {
    mdc_mesh *mesh;
    mdc_decomp *dc;
    uint32_t *labels; /* per kept triangle */
} cow;

static int cow_open(cow *c)
{
    size_t nf;
    const uint32_t *in, *map;
    memset(c, 0, sizeof *c);
    if (mdc_mesh_read_file(MDC_TEST_DATA_DIR "/cow.obj", MDC_FORMAT_AUTO, NULL, &c->mesh, NULL) != MDC_OK ||
        mdc_decompose(c->mesh, NULL, &c->dc, NULL) != MDC_OK)
        return 0;
    nf = mdc_mesh_triangle_count(c->mesh);
    in = mdc_decomp_face_labels(c->dc);
    map = mdc_mesh_face_map(c->mesh);
    c->labels = (uint32_t *)malloc(nf * sizeof *c->labels);
    if (!c->labels) return 0;
    for (size_t t = 0; t < nf; ++t) c->labels[t] = in[map[t]];
    return 1;
}

static void cow_close(cow *c)
{
    free(c->labels);
    mdc_decomp_free(c->dc);
    mdc_mesh_free(c->mesh);
}

static int b64val(int ch)
{
    if (ch >= 'A' && ch <= 'Z') return ch - 'A';
    if (ch >= 'a' && ch <= 'z') return ch - 'a' + 26;
    if (ch >= '0' && ch <= '9') return ch - '0' + 52;
    if (ch == '+') return 62;
    if (ch == '/') return 63;
    return -1;
}

/* The bytes base64-encoded in the script element with this id. */
static unsigned char *script_bytes(const char *page, const char *id, size_t *n)
{
    char open[128];
    const char *s, *e;
    unsigned char *out;
    uint32_t acc = 0;
    int bits = 0;
    snprintf(open, sizeof open, "<script id=\"%s\" type=\"application/octet-stream\">", id);
    s = strstr(page, open);
    if (!s) return NULL;
    s += strlen(open);
    e = strstr(s, "</script>");
    if (!e) return NULL;
    out = (unsigned char *)malloc((size_t)(e - s) + 1);
    *n = 0;
    for (; out && s < e && *s != '='; ++s) {
        int v = b64val((unsigned char)*s);
        if (v < 0) continue; /* line breaks */
        acc = acc << 6 | (uint32_t)v;
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out[(*n)++] = (unsigned char)(acc >> bits);
        }
    }
    return out;
}

static void page_path(char *out, size_t size, const char *name)
{
    snprintf(out, size, "%s/tests/%s", MDC_TEST_BINARY_DIR, name);
}

TEST(page_holds_the_glb_and_nothing_from_elsewhere)
{
    static const char *const outside[] = {"src=", "href=", "http:", "https:", "@import", "url(", "fetch(",
                                          "XMLHttpRequest", "import("};
    cow c;
    char path[1100], err[256];
    unsigned char *page, *glb = NULL, *skel = NULL;
    size_t size = 0, n = 0, sn = 0;
    bytes want = test_bytes_new(), want_skel = test_bytes_new();
    ASSERT_TRUE(cow_open(&c));
    page_path(path, sizeof path, "viewer_cow_page.html");
    ASSERT_EQ(mdx_viewer_write_html(path, c.mesh, c.labels, c.dc, "cow <&> \"test\"", 1, err, sizeof err), 0);
    page = test_read_file(path, &size);
    ASSERT_TRUE(page != NULL);
    for (size_t i = 0; i < sizeof outside / sizeof outside[0]; ++i) {
        if (strstr((const char *)page, outside[i])) TEST_FAIL_AT_("the page holds %s", outside[i]);
    }
    /* the title is escaped, and no marker is left */
    ASSERT_TRUE(strstr((const char *)page, "cow &lt;&amp;&gt; &quot;test&quot;") != NULL);
    ASSERT_TRUE(strstr((const char *)page, "@MDC_") == NULL);
    /* the embedded files are the library's, byte for byte */
    ASSERT_STATUS(mdc_mesh_write(c.mesh, MDC_FORMAT_GLB, c.labels, NULL, bytes_sink, &want, NULL), MDC_OK);
    ASSERT_STATUS(mdc_skeleton_write(c.dc, MDC_FORMAT_GLB, NULL, bytes_sink, &want_skel, NULL), MDC_OK);
    glb = script_bytes((const char *)page, "mesh-glb", &n);
    skel = script_bytes((const char *)page, "skeleton-glb", &sn);
    ASSERT_TRUE(glb != NULL && skel != NULL);
    ASSERT_EQ(n, want.size);
    ASSERT_TRUE(memcmp(glb, want.data, n) == 0);
    ASSERT_EQ(sn, want_skel.size);
    ASSERT_TRUE(memcmp(skel, want_skel.data, sn) == 0);
    /* a path that cannot be created fails with a reason */
    ASSERT_EQ(mdx_viewer_write_html(MDC_TEST_BINARY_DIR "/no/such/dir/x.html", c.mesh, c.labels, c.dc, NULL, 1,
                                    err, sizeof err),
              1);
    ASSERT_TRUE(err[0] != 0);
    free(glb);
    free(skel);
    free(want.data);
    free(want_skel.data);
    free(page);
    cow_close(&c);
}

static int near_rgb(const uint8_t *p, const unsigned char *rgb, int tol)
{
    for (int k = 0; k < 3; ++k)
        if (abs((int)p[k] - (int)rgb[k]) > tol) return 0;
    return 1;
}

TEST(screenshot_shows_the_part_colours_where_the_mesh_is)
{
    const unsigned char background[3] = {0xf4, 0xf4, 0xf2};
    cow c;
    char page[1100], shot[1100], profile[1100], cmd[8192], err[256];
    unsigned char *png;
    uint8_t *px;
    size_t size = 0, nc;
    uint32_t w = 0, h = 0;
    int ch = 0, rc;
    const char *why = NULL;
    size_t n_bg = 0, n_part = 0, n_other = 0, count[64];
    unsigned char col[64][3];
    ASSERT_TRUE(cow_open(&c));
    nc = mdc_decomp_component_count(c.dc);
    ASSERT_TRUE(nc >= 4 && nc <= 64);
    for (size_t k = 0; k < nc; ++k) {
        mdc_render_label_color((uint32_t)k, col[k]);
        count[k] = 0;
    }
    page_path(page, sizeof page, "viewer_cow.html");
    page_path(shot, sizeof shot, "viewer_cow.png");
    snprintf(profile, sizeof profile, "%s/tests/viewer_profile_%ld", MDC_TEST_BINARY_DIR, (long)getpid());
    ASSERT_EQ(mdx_viewer_write_html(page, c.mesh, c.labels, c.dc, "cow", 1, err, sizeof err), 0);
    remove(shot);
    /* #flat: unlit colours and no panel, so that pixels are palette colours;
     * a fresh profile, nothing fetched, WebGL on the CPU (SwiftShader) */
    snprintf(cmd, sizeof cmd,
             "rm -rf '%s' && '%s' --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
             "--disable-background-networking --disable-component-update --disable-sync "
             "--enable-unsafe-swiftshader --use-angle=swiftshader --user-data-dir='%s' --window-size=800,600 "
             "--screenshot='%s' 'file://%s#flat' >/dev/null 2>&1; rm -rf '%s'",
             profile, g_chromium, profile, shot, page, profile);
    rc = system(cmd);
    (void)rc;
    png = test_read_file(shot, &size);
    if (!png) TEST_FAIL_AT_("Chromium wrote no screenshot: %s", cmd);
    ASSERT_TRUE(png != NULL);
    px = pd_png(png, size, &w, &h, &ch, &why);
    if (!px) TEST_FAIL_AT_("the screenshot does not decode: %s", why);
    ASSERT_TRUE(px != NULL);
    ASSERT_TRUE(w >= 400 && h >= 300);
    for (size_t i = 0; i < (size_t)w * h; ++i) {
        const uint8_t *p = px + i * (size_t)ch;
        size_t k;
        if (near_rgb(p, background, 1)) {
            ++n_bg;
            continue;
        }
        for (k = 0; k < nc && !near_rgb(p, col[k], 2); ++k) continue;
        if (k < nc) {
            ++count[k];
            ++n_part;
        } else {
            ++n_other;
        }
    }
    printf("  %ux%u: %zu background, %zu in part colours, %zu other pixels\n", (unsigned)w, (unsigned)h, n_bg,
           n_part, n_other);
    /* the mesh fills a fair share of the picture, nearly all of it in the
     * colours of its parts (only the panel-free flat view is drawn) */
    ASSERT_TRUE(n_part > (size_t)w * h / 10);
    ASSERT_TRUE(n_bg > (size_t)w * h / 5);
    ASSERT_TRUE(n_other * 50 < n_part);
    /* the body is the largest part on screen, and at least four parts
     * show (the body and the legs in front, at least; a part behind
     * another from this side may not) */
    {
        size_t shown = 0;
        for (size_t k = 0; k < nc; ++k) {
            printf("  component %zu: %zu pixels\n", k, count[k]);
            shown += count[k] >= 30;
            if (k) ASSERT_TRUE(count[0] > count[k]);
        }
        ASSERT_GE(shown, 4);
    }
    /* the view is centred on the mesh's box: the middle pixel is the body */
    {
        const uint8_t *mid = px + ((size_t)(h / 2) * w + w / 2) * (size_t)ch;
        ASSERT_TRUE(near_rgb(mid, col[0], 2));
    }
    free(px);
    free(png);
    cow_close(&c);
}

int main(int argc, char **argv)
{
    if (argc >= 3 && strcmp(argv[1], "--chromium") == 0) {
        if (!argv[2][0] || strstr(argv[2], "NOTFOUND")) {
            printf("skip: chromium is not installed (.ci/run installs it)\n");
            return 77;
        }
        snprintf(g_chromium, sizeof g_chromium, "%s", argv[2]);
        RUN(screenshot_shows_the_part_colours_where_the_mesh_is);
        return TEST_FINISH();
    }
    RUN(page_holds_the_glb_and_nothing_from_elsewhere);
    return TEST_FINISH();
}
