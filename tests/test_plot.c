/* Example support code: SVG profile plots (escaping, structure, many
 * panels), the mesh-to-PNG helper and the --view/--size parsers. With
 * --xmllint PATH the SVG files are also checked by xmllint (exit 77,
 * skipped, when it is not installed). */
#include "picture.h"
#include "plot.h"

#include "test.h"

static int count_of(const char *hay, const char *needle)
{
    int n = 0;
    size_t l = strlen(needle);
    for (const char *p = strstr(hay, needle); p; p = strstr(p + l, needle)) ++n;
    return n;
}

/* Profiles with a jump (geometric critical point) and a change of loop
 * count (topological), like a leg joining a body. */
typedef struct synth {
    double t[2000], f[2000], fs[2000];
    uint32_t h[2000], c[2000];
} synth;

static void make_profile(synth *s, size_t n, double scale, mdx_profile *p, const char *title)
{
    for (size_t i = 0; i < n; ++i) {
        double t = (double)i / (double)(n - 1) * 3.7;
        s->t[i] = t;
        s->f[i] = scale * ((t < 1.5 ? 0.3 : 1.2) + 0.05 * sin(40.0 * t));
        s->fs[i] = scale * (t < 1.5 ? 0.3 : 1.2);
        s->h[i] = t < 2.5 ? 1u : 2u;
        s->c[i] = 0;
    }
    s->c[(size_t)(1.5 / 3.7 * (double)(n - 1)) + 1] = 1;
    s->c[(size_t)(2.5 / 3.7 * (double)(n - 1)) + 1] = 2;
    memset(p, 0, sizeof *p);
    p->title = title;
    p->count = n;
    p->t = s->t;
    p->f = s->f;
    p->f_smooth = s->fs;
    p->h = s->h;
    p->critical = s->c;
}

static char svg_path[8][512];
static int svg_count;
/* "plot" and "plot_xmllint" run in parallel under ctest -j: each writes
 * its own files, or one would read the other's while it is written */
static const char *svg_prefix = "";

static const char *out_path(const char *name)
{
    snprintf(svg_path[svg_count], sizeof svg_path[0], "%s/%s%s", MDC_TEST_BINARY_DIR, svg_prefix, name);
    return svg_path[svg_count++];
}

TEST(profile_plot_has_panels_axes_legend_and_escaped_text)
{
    static synth s[3];
    mdx_profile p[3];
    mdx_plot_options o;
    char err[256];
    const char *path = out_path("test_plot_profiles.svg");
    unsigned char *text;
    size_t size;
    make_profile(&s[0], 300, 1.0, &p[0], "branch 0 <leg> & \"tail\"");
    make_profile(&s[1], 2000, 1e-4, &p[1], "branch 1: tiny values");
    make_profile(&s[2], 50, 1e6, &p[2], "branch 2: huge values");
    p[2].f_smooth = NULL;
    p[2].h = NULL;
    s[1].f[100] = NAN; /* breaks the line, must not break the file */
    mdx_plot_options_init(&o);
    o.title = "cow.obj: sweep profiles (F = perimeter)";
    ASSERT_EQ(mdx_plot_profiles_svg(path, p, 3, &o, err, sizeof err), 0);
    text = test_read_file(path, &size);
    ASSERT_TRUE(text != NULL);
    ASSERT_TRUE(strstr((char *)text, "branch 0 &lt;leg&gt; &amp; &quot;tail&quot;") != NULL);
    ASSERT_TRUE(strstr((char *)text, "<leg>") == NULL);
    ASSERT_TRUE(strstr((char *)text, "nan") == NULL && strstr((char *)text, "inf") == NULL);
    ASSERT_EQ(count_of((char *)text, "<svg"), 1);
    ASSERT_EQ(count_of((char *)text, "</svg>"), 1);
    ASSERT_EQ(count_of((char *)text, "<g>"), 3); /* one per panel */
    ASSERT_EQ(count_of((char *)text, "<g>") + count_of((char *)text, "<g clip"),
              count_of((char *)text, "</g>"));
    ASSERT_TRUE(strstr((char *)text, "geometric critical point") != NULL);
    ASSERT_TRUE(strstr((char *)text, "topological critical point") != NULL);
    ASSERT_TRUE(strstr((char *)text, "H(t)") != NULL);
    ASSERT_GE(count_of((char *)text, "class=\"cg\""), 4); /* 3 panels + legend */
    ASSERT_GE(count_of((char *)text, "class=\"ct\""), 4);
    ASSERT_GE(count_of((char *)text, "class=\"tl\""), 3 * 6);
    ASSERT_TRUE(size < 400000); /* 2000 samples are thinned, not dumped */
    free(text);
}

TEST(many_branches_become_small_multiples)
{
    static synth s;
    mdx_profile p[14];
    char err[256];
    const char *path = out_path("test_plot_many.svg");
    unsigned char *text;
    size_t size;
    make_profile(&s, 120, 2.0, &p[0], "branch");
    for (int i = 1; i < 14; ++i) p[i] = p[0];
    ASSERT_EQ(mdx_plot_profiles_svg(path, p, 14, NULL, err, sizeof err), 0);
    text = test_read_file(path, &size);
    ASSERT_TRUE(text != NULL);
    ASSERT_EQ(count_of((char *)text, "<g>"), 14);
    /* four columns: width 4 * 380 + 20 */
    ASSERT_TRUE(strstr((char *)text, "width=\"1540.00\"") != NULL);
    free(text);
    ASSERT_EQ(mdx_plot_profiles_svg(out_path("test_plot_empty.svg"), NULL, 0, NULL, err,
                                    sizeof err), 0);
    ASSERT_NE(mdx_plot_profiles_svg("/nonexistent-dir/x.svg", p, 1, NULL, err, sizeof err), 0);
    ASSERT_TRUE(strstr(err, "cannot create") != NULL);
}

TEST(profiles_from_a_decomposition)
{
    mdx_profile *p = NULL;
    size_t n = 99;
    char err[256];
    ASSERT_EQ(mdx_profiles_from_decomp(NULL, &p, &n, err, sizeof err), 0);
    ASSERT_EQ(n, 0);
    ASSERT_TRUE(p == NULL);
    mdx_profiles_free(NULL, 0);
}

TEST(view_and_size_parsers)
{
    double az = 0, el = 0;
    uint32_t w = 0, h = 0;
    ASSERT_EQ(mdx_parse_view("30,20", &az, &el), 0);
    ASSERT_NEAR(az, 30, 0);
    ASSERT_NEAR(el, 20, 0);
    ASSERT_EQ(mdx_parse_view("-45.5,-90", &az, &el), 0);
    ASSERT_NEAR(az, -45.5, 0);
    ASSERT_NEAR(el, -90, 0);
    ASSERT_NE(mdx_parse_view("30", &az, &el), 0);
    ASSERT_NE(mdx_parse_view("30,91", &az, &el), 0);
    ASSERT_NE(mdx_parse_view("30,20,1", &az, &el), 0);
    ASSERT_NE(mdx_parse_view("a,b", &az, &el), 0);
    ASSERT_NE(mdx_parse_view("nan,0", &az, &el), 0);
    ASSERT_NE(mdx_parse_view("1e999,0", &az, &el), 0);
    ASSERT_NE(mdx_parse_view(NULL, &az, &el), 0);
    ASSERT_EQ(mdx_parse_size("1024x768", &w, &h), 0);
    ASSERT_EQ(w, 1024);
    ASSERT_EQ(h, 768);
    ASSERT_EQ(mdx_parse_size("16384X1", &w, &h), 0);
    ASSERT_NE(mdx_parse_size("16385x1", &w, &h), 0);
    ASSERT_NE(mdx_parse_size("0x5", &w, &h), 0);
    ASSERT_NE(mdx_parse_size("12x", &w, &h), 0);
    ASSERT_NE(mdx_parse_size("x12", &w, &h), 0);
    ASSERT_NE(mdx_parse_size("12x12 ", &w, &h), 0);
    ASSERT_NE(mdx_parse_size("-3x4", &w, &h), 0);
    ASSERT_NE(mdx_parse_size("99999999999999999999x4", &w, &h), 0);
}

TEST(mesh_picture_helper_writes_a_png)
{
    /* an octahedron with one label per face */
    const double pos[] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
    const uint32_t tri[] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
    const uint32_t labels[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    const double lp[] = {0, 0, -1, 0, 0, 1, 1, 0, 0};
    const uint32_t seg[] = {0, 1, 1, 2};
    const uint8_t kinds[] = {0, 1};
    mdc_mesh *mesh = NULL;
    mdx_render_options o;
    char err[256], path[512];
    unsigned char *png;
    size_t size;
    ASSERT_STATUS(mdc_mesh_create(pos, MDC_FLOAT64, 6, 0, tri, 8, NULL, &mesh, NULL), MDC_OK);
    mdx_render_options_init(&o);
    o.width = 160;
    o.height = 120;
    o.views = 4;
    snprintf(path, sizeof path, "%s/test_plot_octahedron.png", MDC_TEST_BINARY_DIR);
    ASSERT_EQ(mdx_render_mesh_png(path, mesh, labels, 8, lp, 3, seg, kinds, 2, &o, err, sizeof err), 0);
    png = test_read_file(path, &size);
    ASSERT_TRUE(png != NULL && size > 100 && memcmp(png, "\x89PNG\r\n\x1a\n", 8) == 0);
    free(png);
    ASSERT_NE(mdx_render_mesh_png(path, mesh, labels, 5, NULL, 0, NULL, NULL, 0, &o, err, sizeof err), 0);
    ASSERT_TRUE(strstr(err, "5 labels") != NULL);
    o.have_view = 1;
    o.azimuth = 90;
    o.elevation = 0;
    o.views = 1;
    ASSERT_EQ(mdx_render_mesh_png(path, mesh, NULL, 0, NULL, 0, NULL, NULL, 0, &o, err, sizeof err), 0);
    o.width = 0;
    ASSERT_NE(mdx_render_mesh_png(path, mesh, NULL, 0, NULL, 0, NULL, NULL, 0, &o, err, sizeof err), 0);
    mdc_mesh_free(mesh);
}

static int run_xmllint(const char *tool)
{
    FILE *probe = tool ? fopen(tool, "rb") : NULL;
    int failed = 0, passed = 0;
    if (!probe) {
        printf("xmllint not found: skipped\n");
        return 77;
    }
    fclose(probe);
    svg_count = 0;
    svg_prefix = "xmllint_";
    RUN(profile_plot_has_panels_axes_legend_and_escaped_text);
    RUN(many_branches_become_small_multiples);
    for (int i = 0; i < svg_count; ++i) {
        char cmd[5200];
        snprintf(cmd, sizeof cmd, "\"%s\" --noout \"%s\"", tool, svg_path[i]);
        if (system(cmd) != 0) {
            printf("FAIL xmllint %s\n", svg_path[i]);
            failed++;
        } else {
            printf("ok   xmllint %s\n", svg_path[i]);
            passed++;
        }
    }
    printf("%d passed, %d failed\n", passed, failed);
    return failed || mdc_test_g.failed ? 1 : 0;
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--xmllint") == 0) return run_xmllint(argv[2]);
    RUN(profile_plot_has_panels_axes_legend_and_escaped_text);
    RUN(many_branches_become_small_multiples);
    RUN(profiles_from_a_decomposition);
    RUN(view_and_size_parsers);
    RUN(mesh_picture_helper_writes_a_png);
    return TEST_FINISH();
}
