/* Mesh files in and out: the number parser and formatter against the C
 * library, sniffing, every reader on hand-written good and bad files (with
 * the position each error must name), the shared hostile files against
 * their manifest, file input that crosses the read window, limits, round
 * trips through every writer, .seg files, and allocation failure. */
#include "io.h"
#include "meshdecomp/meshdecomp.h"
#include "test.h"

#include <float.h>
#include <locale.h>
#include <math.h>

#define IO_DIR MDC_TEST_SOURCE_DIR "/tests/data/io/"

/* ---- helpers ----------------------------------------------------------------- */

/* A deterministic generator (SplitMix64). */
static uint64_t rng_next(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

typedef struct sink {
    unsigned char *data;
    size_t size, cap;
    int fail_after; /* refuse the call with this number (-1 never) */
    int calls;
} sink;

static int sink_write(void *user, const void *data, size_t n)
{
    sink *s = (sink *)user;
    if (s->fail_after >= 0 && s->calls++ >= s->fail_after) return 1;
    if (s->size + n + 1 > s->cap) {
        size_t c = s->cap ? s->cap * 2 : 4096;
        while (c < s->size + n + 1) c *= 2;
        s->data = (unsigned char *)realloc(s->data, c);
        if (!s->data) return 1;
        s->cap = c;
    }
    memcpy(s->data + s->size, data, n);
    s->size += n;
    s->data[s->size] = 0;
    return 0;
}

static sink sink_make(void)
{
    sink s;
    memset(&s, 0, sizeof s);
    s.fail_after = -1;
    return s;
}

static mdc_mesh *read_path(const char *name, int cleanup, mdc_status *st, mdc_diag *d)
{
    char path[512];
    mdc_mesh_params p;
    mdc_mesh *m = NULL;
    snprintf(path, sizeof path, IO_DIR "%s", name);
    MDC_MESH_PARAMS_INIT(&p);
    p.cleanup = cleanup;
    *st = mdc_mesh_read_file(path, MDC_FORMAT_AUTO, &p, &m, d);
    return m;
}

static int bits_equal(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* |a - b| in units of the last place of b. */
static double ulps(double a, double b)
{
    if (bits_equal(a, b)) return 0.0;
    if (b == 0.0) return a == 0.0 ? 0.0 : 1e300;
    return fabs(a - b) / fabs(nextafter(b, b > 0 ? INFINITY : -INFINITY) - b);
}

static mdc__num parse_str(const char *s, double *x)
{
    const char *p = s;
    mdc__num r = mdc__parse_double(&p, s + strlen(s), x);
    if (r == MDC__NUM_OK && *p) return MDC__NUM_SYNTAX; /* something left over */
    return r;
}

/* ---- numbers ----------------------------------------------------------------- */

TEST(parse_exact_in_the_fast_range)
{
    uint64_t s = 1;
    int forms = 0;
    for (int i = 0; i < 200000; ++i) {
        char buf[64];
        double mine, libc;
        uint64_t m = rng_next(&s) % 1000000000000000ULL; /* < 10^15 */
        int e = (int)(rng_next(&s) % 45) - 22;
        int digits = (int)(rng_next(&s) % 16);
        switch (i % 3) {
        case 0: snprintf(buf, sizeof buf, "%llue%d", (unsigned long long)m, e); break;
        case 1: snprintf(buf, sizeof buf, "-%llu.%0*llu", (unsigned long long)(m / 1000), digits > 3 ? 3 : digits, (unsigned long long)(m % 1000)); break;
        default: snprintf(buf, sizeof buf, "0.%0*llu", digits, (unsigned long long)(m % 1000000)); break;
        }
        ASSERT_EQ(parse_str(buf, &mine), MDC__NUM_OK);
        libc = strtod(buf, NULL);
        if (!bits_equal(mine, libc)) {
            printf("  %s: %.17g vs strtod %.17g\n", buf, mine, libc);
            ASSERT_TRUE(0);
        }
        ++forms;
    }
    ASSERT_EQ(forms, 200000);
}

TEST(parse_within_one_ulp_elsewhere)
{
    uint64_t s = 7;
    int exact = 0, n = 0;
    double worst = 0.0;
    for (int i = 0; i < 200000; ++i) {
        char buf[96], digits[40];
        double mine, libc, u;
        int nd = 16 + (int)(rng_next(&s) % 20), e = (int)(rng_next(&s) % 680) - 360;
        for (int k = 0; k < nd; ++k) digits[k] = (char)('0' + rng_next(&s) % 10);
        digits[0] = (char)('1' + rng_next(&s) % 9);
        digits[nd] = 0;
        if (i & 1) snprintf(buf, sizeof buf, "%.*s.%se%d", 1, digits, digits + 1, e);
        else snprintf(buf, sizeof buf, "%se%d", digits, e);
        libc = strtod(buf, NULL);
        if (isinf(libc)) {
            ASSERT_EQ(parse_str(buf, &mine), MDC__NUM_OVERFLOW);
            continue;
        }
        if (parse_str(buf, &mine) == MDC__NUM_OVERFLOW) {
            /* the only allowed disagreement: 1 ulp below infinity */
            ASSERT_TRUE(libc == DBL_MAX);
            continue;
        }
        u = ulps(mine, libc);
        if (u > worst) worst = u;
        exact += u == 0.0;
        ++n;
        if (!(u <= 1.0)) printf("  %s: %.17g vs strtod %.17g\n", buf, mine, libc);
        ASSERT_LE(u, 1.0);
    }
    printf("  %d of %d correctly rounded, worst %.2f ulp\n", exact, n, worst);
}

TEST(parse_edges_and_refusals)
{
    double x = 1.0;
    const char *p;
    static const char *const nonfinite[] = {"nan", "NaN", "-nan", "inf", "-INF", "Infinity", "+inf"};
    static const char *const syntax[] = {"", "-", "+", ".", "-.", "e5", "1e", "1e+", "1.5e-", "abc",
                                         "--1", "+-1", "1..2"};
    for (size_t i = 0; i < sizeof nonfinite / sizeof nonfinite[0]; ++i)
        ASSERT_EQ(parse_str(nonfinite[i], &x), MDC__NUM_NONFINITE);
    for (size_t i = 0; i < sizeof syntax / sizeof syntax[0]; ++i) {
        if (parse_str(syntax[i], &x) != MDC__NUM_SYNTAX) printf("  accepted '%s'\n", syntax[i]);
        ASSERT_EQ(parse_str(syntax[i], &x), MDC__NUM_SYNTAX);
    }
    /* a hex float stops at the x, so the reader sees garbage after "0" */
    p = "0x1p3";
    ASSERT_EQ(mdc__parse_double(&p, p + 5, &x), MDC__NUM_OK);
    ASSERT_EQ(*p, 'x');
    ASSERT_EQ(parse_str("1e400", &x), MDC__NUM_OVERFLOW);
    ASSERT_EQ(parse_str("-1e99999999999999999999", &x), MDC__NUM_OVERFLOW);
    ASSERT_EQ(parse_str("1e-400", &x), MDC__NUM_OK);
    ASSERT_TRUE(x == 0.0);
    ASSERT_EQ(parse_str("0e99999999", &x), MDC__NUM_OK);
    ASSERT_TRUE(x == 0.0);
    ASSERT_EQ(parse_str("-0", &x), MDC__NUM_OK);
    ASSERT_TRUE(x == 0.0 && signbit(x));
    ASSERT_EQ(parse_str("2.2250738585072014e-308", &x), MDC__NUM_OK);
    ASSERT_TRUE(x == DBL_MIN);
    ASSERT_EQ(parse_str("1.7976931348623157e308", &x), MDC__NUM_OK);
    ASSERT_TRUE(x == DBL_MAX);
    ASSERT_EQ(parse_str("4.9406564584124654e-324", &x), MDC__NUM_OK);
    ASSERT_TRUE(x == nextafter(0.0, 1.0));
    ASSERT_EQ(parse_str("123456789012345678901234567890", &x), MDC__NUM_OK);
    ASSERT_LE(ulps(x, 123456789012345678901234567890.0), 1.0);
    {
        /* 400 zeros before a digit, and 400 digits */
        char big[1024];
        memset(big, '0', sizeof big);
        big[0] = '0';
        big[1] = '.';
        big[402] = '7';
        big[403] = 0;
        ASSERT_EQ(parse_str(big, &x), MDC__NUM_OK);
        ASSERT_TRUE(x == 0.0);
        memset(big, '9', 400);
        big[400] = 0;
        ASSERT_EQ(parse_str(big, &x), MDC__NUM_OVERFLOW);
        memset(big, '3', 300);
        big[300] = 0;
        ASSERT_EQ(parse_str(big, &x), MDC__NUM_OK);
        ASSERT_LE(ulps(x, strtod(big, NULL)), 1.0);
    }
}

TEST(parse_integers)
{
    int64_t v = 0;
    uint64_t u = 0;
    const char *s;
#define INT_CASE(str, want_status)                                                   \
    do {                                                                             \
        s = str;                                                                     \
        ASSERT_EQ(mdc__parse_int64(&s, s + strlen(s), &v), want_status);             \
    } while (0)
    INT_CASE("9223372036854775807", MDC__NUM_OK);
    ASSERT_TRUE(v == INT64_MAX);
    INT_CASE("-9223372036854775808", MDC__NUM_OK);
    ASSERT_TRUE(v == INT64_MIN);
    INT_CASE("9223372036854775808", MDC__NUM_OVERFLOW);
    INT_CASE("-9223372036854775809", MDC__NUM_OVERFLOW);
    INT_CASE("-", MDC__NUM_SYNTAX);
    INT_CASE("+-3", MDC__NUM_SYNTAX);
    INT_CASE("-+3", MDC__NUM_SYNTAX);
    s = "18446744073709551615";
    ASSERT_EQ(mdc__parse_uint64(&s, s + strlen(s), &u), MDC__NUM_OK);
    ASSERT_TRUE(u == UINT64_MAX);
    s = "18446744073709551616";
    ASSERT_EQ(mdc__parse_uint64(&s, s + strlen(s), &u), MDC__NUM_OVERFLOW);
#undef INT_CASE
}

TEST(format_matches_printf_and_round_trips)
{
    uint64_t s = 3;
    int mismatches = 0, past_max = 0;
    for (int i = 0; i < 60000; ++i) {
        char mine[40], libc[64];
        uint64_t bits = rng_next(&s);
        double x, back;
        int prec = 1 + i % 17;
        size_t n;
        memcpy(&x, &bits, sizeof x);
        if (!isfinite(x)) continue;
        if (i % 4 == 0) x = (double)(int64_t)(bits % 2000001) / 1000.0 - 1000.0; /* everyday values */
        n = mdc__format_double(mine, x, prec);
        mine[n] = 0;
        snprintf(libc, sizeof libc, "%.*g", prec, x);
        if (!isfinite(strtod(libc, NULL))) {
            /* printf rounds past DBL_MAX: the writer adds digits instead */
            ASSERT_EQ(parse_str(mine, &back), MDC__NUM_OK);
            ASSERT_TRUE(isfinite(back) && fabs(back - x) <= fabs(strtod(libc, NULL) - x));
            ++past_max;
        } else if (strcmp(mine, libc) != 0) {
            if (mismatches++ < 5) printf("  %.17g at %d: '%s' vs printf '%s'\n", x, prec, mine, libc);
        }
        n = mdc__format_double(mine, x, 17);
        mine[n] = 0;
        ASSERT_EQ(parse_str(mine, &back), MDC__NUM_OK);
        if (!bits_equal(back, x) && !(x == 0.0 && back == 0.0)) {
            printf("  %.17g -> '%s' -> %.17g\n", x, mine, back);
            ASSERT_TRUE(0);
        }
        {
            float f = (float)x;
            if (isfinite(f)) {
                n = mdc__format_double(mine, f, 9);
                mine[n] = 0;
                ASSERT_EQ(parse_str(mine, &back), MDC__NUM_OK);
                ASSERT_TRUE((float)back == f);
            }
        }
    }
    ASSERT_EQ(mismatches, 0);
    printf("  %d values whose printf rounding passes DBL_MAX\n", past_max);
    {
        /* near DBL_MAX: the digits that keep it finite (fuzz_write found
         * "-2e+308" for -1.7e308 at one digit) */
        static const struct {
            double x;
            int prec;
            const char *want;
        } near_max[] = {{-1.7e308, 1, "-1.7e+308"},
                        {1.75e308, 2, "1.75e+308"},
                        {DBL_MAX, 1, "1.79769e+308"},
                        {DBL_MAX, 17, "1.7976931348623157e+308"},
                        {1.5e308, 1, "1.5e+308"}, {1.4e308, 1, "1e+308"}};
        for (size_t i = 0; i < sizeof near_max / sizeof near_max[0]; ++i) {
            char b[40];
            double back;
            size_t n = mdc__format_double(b, near_max[i].x, near_max[i].prec);
            b[n] = 0;
            ASSERT_STREQ(b, near_max[i].want);
            ASSERT_EQ(parse_str(b, &back), MDC__NUM_OK);
        }
    }
    {
        char b[40];
        size_t n = mdc__format_double(b, -0.0, 9);
        b[n] = 0;
        ASSERT_STREQ(b, "-0");
        n = mdc__format_uint(b, 18446744073709551615ULL);
        b[n] = 0;
        ASSERT_STREQ(b, "18446744073709551615");
    }
}

/* ---- formats ----------------------------------------------------------------- */

TEST(format_names_extensions_and_sniffing)
{
    static const char ply_be[] = "ply\nformat binary_big_endian 1.0\nend_header\n";
    static const char ply_crlf[] = "ply\r\nformat ascii 1.0\r\n";
    unsigned char stl[84 + 50];
    ASSERT_STREQ(mdc_format_name(MDC_FORMAT_PLY_BINARY_LE), "ply-binary-le");
    ASSERT_STREQ(mdc_format_name(MDC_FORMAT_STL_BINARY), "stl-binary");
    ASSERT_STREQ(mdc_format_name((mdc_format)99), "unknown");
    ASSERT_EQ(mdc_format_from_path("a/b.OBJ"), MDC_FORMAT_OBJ);
    ASSERT_EQ(mdc_format_from_path("x.off"), MDC_FORMAT_OFF);
    ASSERT_EQ(mdc_format_from_path("x.Ply"), MDC_FORMAT_PLY);
    ASSERT_EQ(mdc_format_from_path("x.stl"), MDC_FORMAT_STL);
    ASSERT_EQ(mdc_format_from_path("x.obj.gz"), MDC_FORMAT_AUTO);
    ASSERT_EQ(mdc_format_from_path("dir.obj/file"), MDC_FORMAT_AUTO);
    ASSERT_EQ(mdc_format_from_path("noext"), MDC_FORMAT_AUTO);
    ASSERT_EQ(mdc_format_from_path(NULL), MDC_FORMAT_AUTO);
    ASSERT_EQ(mdc_format_sniff(ply_be, sizeof ply_be - 1), MDC_FORMAT_PLY_BINARY_BE);
    ASSERT_EQ(mdc_format_sniff(ply_crlf, sizeof ply_crlf - 1), MDC_FORMAT_PLY_ASCII);
    ASSERT_EQ(mdc_format_sniff("ply\n", 4), MDC_FORMAT_PLY);
    ASSERT_EQ(mdc_format_sniff("OFF\n3 1 0\n", 10), MDC_FORMAT_OFF);
    ASSERT_EQ(mdc_format_sniff("# c\nCNOFF 3 1 0\n", 16), MDC_FORMAT_OFF);
    ASSERT_EQ(mdc_format_sniff("\xEF\xBB\xBFv 1 2 3\n", 11), MDC_FORMAT_OBJ);
    ASSERT_EQ(mdc_format_sniff("# hi\n\nmtllib a.mtl\n", 19), MDC_FORMAT_OBJ);
    ASSERT_EQ(mdc_format_sniff("solid x\nfacet normal", 20), MDC_FORMAT_STL_ASCII);
    ASSERT_EQ(mdc_format_sniff("hello world", 11), MDC_FORMAT_AUTO);
    ASSERT_EQ(mdc_format_sniff("", 0), MDC_FORMAT_AUTO);
    ASSERT_EQ(mdc_format_sniff(NULL, 10), MDC_FORMAT_AUTO);
    /* binary STL whose header says "solid": the size decides */
    memset(stl, 0, sizeof stl);
    memcpy(stl, "solid but binary", 16);
    stl[80] = 1;
    ASSERT_EQ(mdc_format_sniff(stl, sizeof stl), MDC_FORMAT_STL_BINARY);
    ASSERT_EQ(mdc_format_sniff(stl, sizeof stl - 1), MDC_FORMAT_STL_BINARY); /* NULs: not text */
}

/* ---- good files -------------------------------------------------------------- */

typedef struct good_case {
    const char *file;
    mdc_format format;
    size_t in_v, in_f, v, f;
    int closed; /* expect one closed part */
    int warns;  /* expect a warning in diag (status MDC_OK) */
} good_case;

static const good_case goods[] = {
    {"good/cube.obj", MDC_FORMAT_OBJ, 8, 12, 8, 12, 1, 0},
    {"good/quads_relative.obj", MDC_FORMAT_OBJ, 8, 12, 8, 12, 1, 0},
    {"good/hexagon.obj", MDC_FORMAT_OBJ, 6, 4, 6, 4, 0, 0},
    {"good/bom_crlf_no_newline.obj", MDC_FORMAT_OBJ, 4, 4, 4, 4, 1, 0},
    {"good/faces_first.obj", MDC_FORMAT_OBJ, 4, 2, 4, 2, 0, 0},
    /* coordinates from 1e-310 to 1e19: relative to that box, the cleanup
     * welds everything small together and nothing is left */
    {"good/numbers.obj", MDC_FORMAT_OBJ, 4, 2, 0, 0, 0, 0},
    {"good/cube.off", MDC_FORMAT_OFF, 8, 12, 8, 12, 1, 0},
    {"good/counts_on_keyword_line.off", MDC_FORMAT_OFF, 4, 4, 4, 4, 1, 0},
    {"good/colours.coff", MDC_FORMAT_OFF, 4, 4, 4, 4, 1, 0},
    {"good/no_keyword.off", MDC_FORMAT_OFF, 4, 4, 4, 4, 1, 0},
    {"good/normals_crlf.off", MDC_FORMAT_OFF, 3, 1, 3, 1, 0, 0},
    {"good/two_counts.off", MDC_FORMAT_OFF, 3, 1, 3, 1, 0, 0},
    {"good/cube_ascii.ply", MDC_FORMAT_PLY_ASCII, 8, 12, 8, 12, 1, 0},
    {"good/cube_le.ply", MDC_FORMAT_PLY_BINARY_LE, 8, 12, 8, 12, 1, 0},
    {"good/cube_be.ply", MDC_FORMAT_PLY_BINARY_BE, 8, 12, 8, 12, 1, 0},
    {"good/cube_ascii.stl", MDC_FORMAT_STL_ASCII, 36, 12, 8, 12, 1, 0},
    {"good/cube_bin.stl", MDC_FORMAT_STL_BINARY, 36, 12, 8, 12, 1, 0},
    {"good/cube_bin_solid.stl", MDC_FORMAT_STL_BINARY, 36, 12, 8, 12, 1, 0},
    {"good/two_solids.stl", MDC_FORMAT_STL_ASCII, 36, 12, 8, 12, 1, 0},
    /* what other tools read and this library once refused (issue 18) */
    {"good/obj_cr_only.obj", MDC_FORMAT_OBJ, 8, 12, 8, 12, 1, 0},
    {"good/obj_line_continuation.obj", MDC_FORMAT_OBJ, 3, 1, 3, 1, 0, 0},
    {"good/obj_continued_statements.obj", MDC_FORMAT_OBJ, 8, 12, 8, 12, 1, 0},
    {"good/obj_comment_2mib.obj", MDC_FORMAT_OBJ, 8, 12, 8, 12, 1, 0},
    {"good/off_one_line.off", MDC_FORMAT_OFF, 8, 12, 8, 12, 1, 0},
    {"good/stl_ascii_missing_endsolid.stl", MDC_FORMAT_STL_ASCII, 3, 1, 3, 1, 0, 1},
};
#define GOOD_COUNT (sizeof goods / sizeof goods[0])

TEST(good_files_read_from_path_and_memory)
{
    for (size_t i = 0; i < GOOD_COUNT; ++i) {
        const good_case *g = &goods[i];
        char path[512];
        mdc_status st;
        mdc_diag d;
        mdc_mesh *m = read_path(g->file, 1, &st, &d), *mm = NULL;
        mdc_mesh_stats s;
        unsigned char *buf;
        size_t size = 0;
        if (st != MDC_OK) printf("  %s: %s (line %lld)\n", g->file, d.message, (long long)d.line);
        ASSERT_STATUS(st, MDC_OK);
        ASSERT_EQ(d.status, MDC_OK);
        if (MDC_DIAG_HAS_WARNING(&d) != g->warns) printf("  %s: diag \"%s\"\n", g->file, d.message);
        ASSERT_EQ(MDC_DIAG_HAS_WARNING(&d), g->warns);
        s.struct_size = sizeof s;
        ASSERT_STATUS(mdc_mesh_get_stats(m, &s), MDC_OK);
        if (mdc_mesh_source_format(m) != g->format) printf("  %s: format %s\n", g->file, mdc_format_name(mdc_mesh_source_format(m)));
        ASSERT_EQ(mdc_mesh_source_format(m), g->format);
        ASSERT_EQ(s.input_vertices, g->in_v);
        ASSERT_EQ(s.input_faces, g->in_f);
        ASSERT_EQ(s.vertices, g->v);
        ASSERT_EQ(s.faces, g->f);
        if (g->closed) {
            ASSERT_EQ(s.parts, 1);
            ASSERT_EQ(s.closed_parts, 1);
            ASSERT_EQ(s.inconsistent_edges, 0);
        }
        /* the same bytes from memory give the same mesh (a file without
         * the OFF keyword is known by its extension only) */
        snprintf(path, sizeof path, IO_DIR "%s", g->file);
        buf = test_read_file(path, &size);
        ASSERT_TRUE(buf != NULL);
        ASSERT_STATUS(mdc_mesh_read_memory(buf, size, mdc_format_from_path(path), NULL, &mm, &d), MDC_OK);
        ASSERT_EQ(MDC_DIAG_HAS_WARNING(&d), g->warns);
        ASSERT_EQ(mdc_mesh_vertex_count(mm), mdc_mesh_vertex_count(m));
        ASSERT_EQ(mdc_mesh_triangle_count(mm), mdc_mesh_triangle_count(m));
        ASSERT_TRUE(memcmp(mdc_mesh_positions(mm), mdc_mesh_positions(m),
                           3 * sizeof(double) * mdc_mesh_vertex_count(m)) == 0);
        ASSERT_TRUE(memcmp(mdc_mesh_triangles(mm), mdc_mesh_triangles(m),
                           3 * sizeof(uint32_t) * mdc_mesh_triangle_count(m)) == 0);
        free(buf);
        mdc_mesh_free(mm);
        mdc_mesh_free(m);
    }
}

TEST(obj_polygons_fan_and_relative_indices)
{
    mdc_status st;
    mdc_diag d;
    mdc_mesh *m = read_path("good/hexagon.obj", 0, &st, &d);
    static const uint32_t fan[12] = {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 5};
    static const uint32_t first_quad[6] = {0, 3, 2, 0, 2, 1};
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_EQ(mdc_mesh_triangle_count(m), 4);
    ASSERT_TRUE(memcmp(mdc_mesh_triangles(m), fan, sizeof fan) == 0);
    mdc_mesh_free(m);
    m = read_path("good/quads_relative.obj", 0, &st, &d);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_TRUE(memcmp(mdc_mesh_triangles(m), first_quad, sizeof first_quad) == 0);
    mdc_mesh_free(m);
    m = read_path("good/faces_first.obj", 0, &st, &d);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_EQ(mdc_mesh_triangles(m)[5], 3);
    mdc_mesh_free(m);
}

TEST(obj_number_forms)
{
    mdc_status st;
    mdc_diag d;
    mdc_mesh *m = read_path("good/numbers.obj", 0, &st, &d);
    const double *p;
    ASSERT_STATUS(st, MDC_OK);
    p = mdc_mesh_positions(m);
    ASSERT_TRUE(p[0] == 1.5 && p[1] == -22.5 && p[2] == 0.5);
    ASSERT_TRUE(p[3] == 1.0 && p[4] == 1e-6 && p[5] == 1e-3);
    ASSERT_TRUE(p[6] == 3.0 && p[7] == 0.0 && signbit(p[7]));
    ASSERT_LE(ulps(p[8], 12345678901234567890.0), 1.0);
    ASSERT_LE(ulps(p[9], strtod("1e-310", NULL)), 1.0);
    ASSERT_TRUE(p[10] == 2.5 && p[11] == -3.75);
    mdc_mesh_free(m);
}

TEST(stl_without_cleanup_keeps_three_vertices_per_facet)
{
    mdc_status st;
    mdc_diag d;
    mdc_mesh *m = read_path("good/cube_bin_solid.stl", 0, &st, &d);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_EQ(mdc_mesh_vertex_count(m), 36);
    ASSERT_EQ(mdc_mesh_triangle_count(m), 12);
    ASSERT_EQ(mdc_mesh_source_format(m), MDC_FORMAT_STL_BINARY);
    mdc_mesh_free(m);
    m = read_path("good/cube_ascii.stl", 0, &st, &d);
    ASSERT_STATUS(st, MDC_OK);
    ASSERT_EQ(mdc_mesh_vertex_count(m), 36);
    mdc_mesh_free(m);
}

TEST(ply_labels_and_odd_types)
{
    /* internal: the reader keeps the face "label" property when asked */
    mdc_mesh_params p;
    mdc__alloc al;
    mdc__soup s;
    mdc_diag d;
    unsigned char *buf;
    size_t size = 0;
    MDC_MESH_PARAMS_INIT(&p);
    ASSERT_STATUS(mdc__mesh_params_resolve(&p, NULL, NULL), MDC_OK);
    ASSERT_TRUE(mdc__alloc_init(&al, NULL));
    buf = test_read_file(IO_DIR "good/cube_le.ply", &size);
    ASSERT_TRUE(buf != NULL);
    memset(&s, 0, sizeof s);
    s.want_labels = 1;
    ASSERT_STATUS(mdc__read_ply(&al, &p, buf, size, &s, &d), MDC_OK);
    ASSERT_EQ(s.nf, 12);
    for (size_t f = 0; f < 12; ++f) ASSERT_EQ(s.labels[f], 10 + f / 2);
    ASSERT_TRUE(s.pos[3 * 6 + 0] == 1.0 && s.pos[3 * 6 + 1] == 1.0 && s.pos[3 * 6 + 2] == 1.0);
    mdc__soup_free(&al, &s);
    free(buf);
}

/* ---- bad files --------------------------------------------------------------- */

#define ANY (UINT64_MAX - 1) /* a position must be given, any value */
#define NONE MDC_DIAG_NONE

typedef struct bad_case {
    const char *file;
    mdc_status status;
    uint64_t line, offset;
    uint32_t max_line;   /* 0: default */
    uint32_t max_poly;   /* 0: default */
} bad_case;

static const bad_case bads[] = {
    {"bad/obj_index_out_of_range.obj", MDC_ERROR_INDEX_OUT_OF_RANGE, 11, NONE, 0, 0},
    {"bad/obj_relative_index_out_of_range.obj", MDC_ERROR_INDEX_OUT_OF_RANGE, 10, NONE, 0, 0},
    {"bad/obj_index_zero.obj", MDC_ERROR_INDEX_OUT_OF_RANGE, 9, NONE, 0, 0},
    {"bad/obj_nan.obj", MDC_ERROR_NON_FINITE, 3, NONE, 0, 0},
    {"bad/obj_inf.obj", MDC_ERROR_NON_FINITE, 2, NONE, 0, 0},
    {"bad/obj_huge_number.obj", MDC_ERROR_NON_FINITE, 3, NONE, 0, 0},
    {"bad/obj_huge_index.obj", MDC_ERROR_INDEX_OUT_OF_RANGE, 4, NONE, 0, 0},
    {"bad/obj_two_vertex_face.obj", MDC_ERROR_PARSE, 4, NONE, 0, 0},
    {"bad/obj_garbage_coordinate.obj", MDC_ERROR_PARSE, 2, NONE, 0, 0},
    {"bad/obj_hex_float.obj", MDC_ERROR_PARSE, 2, NONE, 0, 0},
    {"bad/obj_missing_coordinate.obj", MDC_ERROR_PARSE, 2, NONE, 0, 0},
    {"bad/obj_bad_corner.obj", MDC_ERROR_PARSE, 4, NONE, 0, 0},
    {"bad/obj_empty.obj", MDC_ERROR_EMPTY_MESH, NONE, NONE, 0, 0},
    {"bad/obj_comments_only.obj", MDC_ERROR_EMPTY_MESH, NONE, NONE, 0, 0},
    {"bad/obj_overlong_data_line.obj", MDC_ERROR_LIMIT_EXCEEDED, 4, NONE, 4096, 0},
    {"bad/obj_texcoord_out_of_range.obj", MDC_ERROR_INDEX_OUT_OF_RANGE, 5, NONE, 0, 0},
    {"bad/obj_typo_keyword.obj", MDC_ERROR_PARSE, 2, NONE, 0, 0},
    {"bad/obj_too_many_values.obj", MDC_ERROR_PARSE, 2, NONE, 0, 0},
    {"bad/obj_polygon_limit.obj", MDC_ERROR_LIMIT_EXCEEDED, 9, NONE, 0, 8},
    {"bad/obj_lone_minus.obj", MDC_ERROR_PARSE, 4, NONE, 0, 0},
    {"bad/obj_binary_garbage.obj", MDC_ERROR_PARSE, 1, NONE, 0, 0},
    {"bad/off_truncated_vertices.off", MDC_ERROR_TRUNCATED, ANY, NONE, 0, 0},
    {"bad/off_lying_counts_more.off", MDC_ERROR_PARSE, 9, NONE, 0, 0},
    {"bad/off_count_exceeds_bytes.off", MDC_ERROR_TRUNCATED, 2, NONE, 0, 0},
    {"bad/off_index_out_of_range.off", MDC_ERROR_INDEX_OUT_OF_RANGE, 6, NONE, 0, 0},
    {"bad/off_negative_index.off", MDC_ERROR_INDEX_OUT_OF_RANGE, 6, NONE, 0, 0},
    {"bad/off_two_vertex_face.off", MDC_ERROR_PARSE, 6, NONE, 0, 0},
    {"bad/off_nan.off", MDC_ERROR_NON_FINITE, 4, NONE, 0, 0},
    {"bad/off_bad_keyword.off", MDC_ERROR_PARSE, 1, NONE, 0, 0},
    {"bad/off_4d.off", MDC_ERROR_UNSUPPORTED, 1, NONE, 0, 0},
    {"bad/off_face_lists_fewer.off", MDC_ERROR_PARSE, 6, NONE, 0, 0},
    {"bad/off_missing_counts.off", MDC_ERROR_TRUNCATED, ANY, NONE, 0, 0},
    {"bad/off_binary.off", MDC_ERROR_UNSUPPORTED, 1, NONE, 0, 0},
    {"bad/ply_no_end_header.ply", MDC_ERROR_TRUNCATED, ANY, NONE, 0, 0},
    {"bad/ply_bad_magic.ply", MDC_ERROR_PARSE, 1, NONE, 0, 0},
    {"bad/ply_unknown_type.ply", MDC_ERROR_PARSE, 4, NONE, 0, 0},
    {"bad/ply_float_indices.ply", MDC_ERROR_PARSE, 8, NONE, 0, 0},
    {"bad/ply_ascii_index_out_of_range.ply", MDC_ERROR_INDEX_OUT_OF_RANGE, 13, NONE, 0, 0},
    {"bad/ply_missing_z.ply", MDC_ERROR_PARSE, 3, NONE, 0, 0},
    {"bad/ply_faces_without_vertices.ply", MDC_ERROR_PARSE, 3, NONE, 0, 0},
    {"bad/ply_ascii_count_out_of_type.ply", MDC_ERROR_PARSE, 13, NONE, 0, 0},
    {"bad/ply_ascii_inf.ply", MDC_ERROR_NON_FINITE, 11, NONE, 0, 0},
    {"bad/ply_ascii_truncated.ply", MDC_ERROR_TRUNCATED, ANY, NONE, 0, 0},
    {"bad/ply_ascii_lying_count_more.ply", MDC_ERROR_PARSE, 14, NONE, 0, 0},
    {"bad/ply_version_2.ply", MDC_ERROR_UNSUPPORTED, 2, NONE, 0, 0},
    {"bad/ply_duplicate_property.ply", MDC_ERROR_PARSE, 7, NONE, 0, 0},
    {"bad/ply_le_truncated_in_faces.ply", MDC_ERROR_TRUNCATED, NONE, ANY, 0, 0},
    {"bad/ply_le_count_exceeds_bytes.ply", MDC_ERROR_TRUNCATED, 3, NONE, 0, 0},
    {"bad/ply_le_index_out_of_range.ply", MDC_ERROR_INDEX_OUT_OF_RANGE, NONE, ANY, 0, 0},
    {"bad/ply_be_negative_list_count.ply", MDC_ERROR_PARSE, NONE, ANY, 0, 0},
    {"bad/ply_le_nan.ply", MDC_ERROR_NON_FINITE, NONE, ANY, 0, 0},
    {"bad/ply_le_trailing_data.ply", MDC_ERROR_PARSE, NONE, ANY, 0, 0},
    {"bad/ply_le_two_vertex_face.ply", MDC_ERROR_PARSE, NONE, ANY, 0, 0},
    {"bad/ply_le_huge_list.ply", MDC_ERROR_TRUNCATED, NONE, ANY, 0, 0},
    {"bad/ply_le_vertex_count_2pow32_minus_1.ply", MDC_ERROR_LIMIT_EXCEEDED, 3, NONE, 0, 0},
    {"bad/ply_le_polygon_limit.ply", MDC_ERROR_LIMIT_EXCEEDED, NONE, ANY, 0, 0},
    {"bad/ply_binary_garbage.ply", MDC_ERROR_PARSE, 1, NONE, 0, 0},
    {"bad/stl_count_2pow32_minus_1.stl", MDC_ERROR_TRUNCATED, NONE, 80, 0, 0},
    {"bad/stl_truncated.stl", MDC_ERROR_TRUNCATED, NONE, 80, 0, 0},
    {"bad/stl_extra_bytes.stl", MDC_ERROR_PARSE, NONE, 84 + 50 * 11, 0, 0},
    {"bad/stl_short_header.stl", MDC_ERROR_TRUNCATED, NONE, 0, 0, 0},
    {"bad/stl_nan.stl", MDC_ERROR_NON_FINITE, NONE, 84 + 50 * 3 + 12 + 16, 0, 0},
    {"bad/stl_solid_header_wrong_count.stl", MDC_ERROR_TRUNCATED, NONE, 80, 0, 0},
    {"bad/stl_empty_binary.stl", MDC_ERROR_EMPTY_MESH, NONE, NONE, 0, 0},
    {"bad/stl_ascii_cut_in_facet.stl", MDC_ERROR_TRUNCATED, 12, NONE, 0, 0},
    {"bad/stl_ascii_quad_facet.stl", MDC_ERROR_PARSE, 14, NONE, 0, 0},
    {"bad/stl_ascii_nan.stl", MDC_ERROR_NON_FINITE, 5, NONE, 0, 0},
    {"bad/stl_ascii_two_vertices.stl", MDC_ERROR_PARSE, 6, NONE, 0, 0},
    {"bad/stl_ascii_bad_keyword.stl", MDC_ERROR_PARSE, 5, NONE, 0, 0},
    {"bad/garbage.bin", MDC_ERROR_UNKNOWN_FORMAT, NONE, ANY, 0, 0},
};
#define BAD_COUNT (sizeof bads / sizeof bads[0])

static int position_ok(uint64_t want, uint64_t got)
{
    if (want == (uint64_t)(ANY)) return got != MDC_DIAG_NONE;
    return want == got;
}

static void check_diag(const bad_case *b, mdc_status st, const mdc_diag *d, const char *how, int *bad)
{
    int ok = st == b->status && d->status == st && position_ok(b->line, d->line) &&
             position_ok(b->offset, d->offset) && d->message[0] && !strchr(d->message, '\n');
    if (!ok) {
        printf("  %s (%s): got %s line %lld offset %lld \"%s\"; want %s line %lld offset %lld\n", b->file,
               how, mdc_status_name(st), (long long)d->line, (long long)d->offset, d->message,
               mdc_status_name(b->status), (long long)b->line, (long long)b->offset);
        *bad = 1;
    }
}

TEST(bad_files_fail_precisely)
{
    int failed = 0;
    ASSERT_GE(BAD_COUNT, 40);
    for (size_t i = 0; i < BAD_COUNT; ++i) {
        const bad_case *b = &bads[i];
        char path[512];
        mdc_mesh_params p;
        mdc_mesh *m = NULL;
        mdc_diag d;
        mdc_status st;
        unsigned char *buf;
        size_t size = 0;
        mdc_format fmt;
        MDC_MESH_PARAMS_INIT(&p);
        if (b->max_line) p.max_line_length = b->max_line;
        if (b->max_poly) p.max_polygon_vertices = b->max_poly;
        snprintf(path, sizeof path, IO_DIR "%s", b->file);
        st = mdc_mesh_read_file(path, MDC_FORMAT_AUTO, &p, &m, &d);
        ASSERT_TRUE(m == NULL);
        check_diag(b, st, &d, "file", &failed);
        /* from memory, told the format the extension names */
        buf = test_read_file(path, &size);
        ASSERT_TRUE(buf != NULL);
        fmt = mdc_format_from_path(path);
        st = mdc_mesh_read_memory(buf, size, fmt, &p, &m, &d);
        ASSERT_TRUE(m == NULL);
        check_diag(b, st, &d, "memory", &failed);
        free(buf);
    }
    ASSERT_EQ(failed, 0);
}

TEST(missing_and_unreadable_files)
{
    mdc_mesh *m = NULL;
    mdc_diag d;
    ASSERT_STATUS(mdc_mesh_read_file(IO_DIR "no/such/file.obj", MDC_FORMAT_AUTO, NULL, &m, &d), MDC_ERROR_IO);
    ASSERT_TRUE(strstr(d.message, "no such file") != NULL);
    ASSERT_STATUS(mdc_mesh_read_file(IO_DIR "good", MDC_FORMAT_OBJ, NULL, &m, &d), MDC_ERROR_IO);
    ASSERT_STATUS(mdc_mesh_read_file(NULL, MDC_FORMAT_AUTO, NULL, &m, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_mesh_read_memory(NULL, 4, MDC_FORMAT_AUTO, NULL, &m, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_mesh_read_memory("", 0, MDC_FORMAT_AUTO, NULL, &m, &d), MDC_ERROR_UNKNOWN_FORMAT);
    ASSERT_STATUS(mdc_mesh_read_memory("v 1 2 3\n", 8, (mdc_format)42, NULL, &m, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_TRUE(m == NULL);
}

/* ---- the shared hostile files ------------------------------------------------ */

TEST(shared_hostile_files_match_their_manifest)
{
    char path[8192], line[4096];
    FILE *f;
    int rows = 0, bad = 0;
    snprintf(path, sizeof path, "%s/data/hostile/MANIFEST.tsv", MDC_TEST_SHARED_DIR);
    f = fopen(path, "r");
    if (!f) {
        printf("  skip: %s is missing\n", path);
        return;
    }
    while (fgets(line, sizeof line, f)) {
        char *col[6] = {0};
        int n = 0;
        char *p = line, *e;
        mdc_mesh *m = NULL;
        mdc_diag d;
        mdc_status st;
        if ((e = strpbrk(line, "\r\n")) != NULL) *e = 0;
        while (n < 6) {
            col[n++] = p;
            p = strchr(p, '\t');
            if (!p) break;
            *p++ = 0;
        }
        if (n < 5 || strcmp(col[0], "file") == 0) continue;
        snprintf(path, sizeof path, "%s/data/hostile/%s", MDC_TEST_SHARED_DIR, col[0]);
        st = mdc_mesh_read_file(path, MDC_FORMAT_AUTO, NULL, &m, &d);
        ++rows;
        if (strcmp(col[3], "must-reject-with-error") == 0) {
            if (st == MDC_OK || !d.message[0]) {
                printf("  %s: accepted, must be rejected\n", col[0]);
                bad = 1;
            }
        } else {
            if (st != MDC_OK) {
                printf("  %s: %s: %s\n", col[0], mdc_status_name(st), d.message);
                bad = 1;
            } else {
                if (strcmp(col[3], "load-ok-with-fixups") == 0 &&
                    mdc_mesh_input_face_count(m) != (size_t)strtoull(col[4], NULL, 10)) {
                    printf("  %s: %zu input faces, manifest says %s\n", col[0],
                           mdc_mesh_input_face_count(m), col[4]);
                    bad = 1;
                }
                if (strcmp(mdc_format_name(mdc_mesh_source_format(m)), col[1]) != 0) {
                    printf("  %s: read as %s, manifest says %s\n", col[0],
                           mdc_format_name(mdc_mesh_source_format(m)), col[1]);
                    bad = 1;
                }
            }
        }
        mdc_mesh_free(m);
    }
    fclose(f);
    printf("  %d manifest rows\n", rows);
    ASSERT_EQ(bad, 0);
    ASSERT_GE(rows, 1);
}

/* ---- file input in windows ----------------------------------------------------- */

static const char *tmp_path(const char *name, char *buf, size_t n)
{
    snprintf(buf, n, "%s/mdc_test_io_%s", MDC_TEST_BINARY_DIR, name);
    return buf;
}

static int write_bytes(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    int ok;
    if (!f) return 0;
    ok = fwrite(data, 1, n, f) == n;
    return fclose(f) == 0 && ok;
}

/* A big grid as OBJ text with lines of varied length, so that lines cross
 * every boundary of the 1 MiB read window somewhere. */
static char *big_obj(size_t *size, int w)
{
    size_t cap = (size_t)w * w * 160 + 1024, n = 0;
    char *s = (char *)malloc(cap);
    uint64_t r = 11;
    if (!s) return NULL;
    n += (size_t)snprintf(s + n, cap - n, "# grid\r\nvt 0 0\n");
    for (int y = 0; y <= w; ++y)
        for (int x = 0; x <= w; ++x) {
            int pad = (int)(rng_next(&r) % 40);
            n += (size_t)snprintf(s + n, cap - n, "v %d.%03d %d.%07d %.9g%*s\n", x, (int)(rng_next(&r) % 1000), y,
                                  (int)(rng_next(&r) % 10000000), (double)(rng_next(&r) % 1000) * 1e-3, pad, "");
        }
    for (int y = 0; y < w; ++y)
        for (int x = 0; x < w; ++x) {
            int a = y * (w + 1) + x + 1, b = a + 1, c = a + w + 2, d = a + w + 1;
            if ((x + y) % 3 == 0)
                n += (size_t)snprintf(s + n, cap - n, "f %d/1 %d/1 %d/-1 %d/1\n", a, b, c, d);
            else
                n += (size_t)snprintf(s + n, cap - n, "f %d %d %d\nf -%d %d %d # c\n", a, b, c,
                                      (w + 1) * (w + 1) - a + 1, c, d);
        }
    *size = n;
    return s;
}

TEST(file_windows_read_like_memory)
{
    char path[512];
    size_t size = 0;
    char *text = big_obj(&size, 400);
    mdc_mesh_params p;
    mdc_mesh *a = NULL, *b = NULL;
    mdc_diag d;
    ASSERT_TRUE(text != NULL);
    ASSERT_GE(size, 3u << 20);
    tmp_path("big.obj", path, sizeof path);
    ASSERT_TRUE(write_bytes(path, text, size));
    MDC_MESH_PARAMS_INIT(&p);
    p.cleanup = 0;
    ASSERT_STATUS(mdc_mesh_read_file(path, MDC_FORMAT_AUTO, &p, &a, &d), MDC_OK);
    ASSERT_STATUS(mdc_mesh_read_memory(text, size, MDC_FORMAT_OBJ, &p, &b, &d), MDC_OK);
    ASSERT_EQ(mdc_mesh_vertex_count(a), 401 * 401);
    ASSERT_EQ(mdc_mesh_triangle_count(a), 2 * 400 * 400);
    ASSERT_EQ(mdc_mesh_triangle_count(b), mdc_mesh_triangle_count(a));
    ASSERT_TRUE(memcmp(mdc_mesh_positions(a), mdc_mesh_positions(b), 3 * sizeof(double) * 401 * 401) == 0);
    ASSERT_TRUE(memcmp(mdc_mesh_triangles(a), mdc_mesh_triangles(b), 3 * sizeof(uint32_t) * 2 * 400 * 400) == 0);
    mdc_mesh_free(b);
    b = NULL;
    /* the same mesh through every writer, read back from a file of its own */
    {
        static const mdc_format fmts[] = {MDC_FORMAT_OFF, MDC_FORMAT_PLY_ASCII, MDC_FORMAT_PLY_BINARY_BE,
                                          MDC_FORMAT_STL_ASCII, MDC_FORMAT_STL_BINARY};
        static const char *const ext[] = {"big.off", "big_a.ply", "big_be.ply", "big_a.stl", "big_b.stl"};
        for (size_t i = 0; i < sizeof fmts / sizeof fmts[0]; ++i) {
            char wp[512];
            mdc_write_params w;
            MDC_WRITE_PARAMS_INIT(&w);
            w.precision = 17;
            tmp_path(ext[i], wp, sizeof wp);
            ASSERT_STATUS(mdc_mesh_write_file(a, wp, fmts[i], NULL, &w, &d), MDC_OK);
            ASSERT_STATUS(mdc_mesh_read_file(wp, MDC_FORMAT_AUTO, &p, &b, &d), MDC_OK);
            ASSERT_EQ(mdc_mesh_input_face_count(b), 2 * 400 * 400);
            if (fmts[i] != MDC_FORMAT_STL_ASCII && fmts[i] != MDC_FORMAT_STL_BINARY)
                ASSERT_TRUE(memcmp(mdc_mesh_positions(a), mdc_mesh_positions(b), 3 * sizeof(double) * 401 * 401) == 0);
            mdc_mesh_free(b);
            b = NULL;
            remove(wp);
        }
    }
    mdc_mesh_free(a);
    remove(path);
    free(text);
}

/* Reads text from memory and from a file of its own (which goes through
 * the 1 MiB window) and checks the status, the line of the diagnostic
 * (NONE: not checked) and, on success, the input faces. */
static void read_both(const char *tag, const void *text, size_t n, mdc_format f, const mdc_mesh_params *p,
                      mdc_status want, uint64_t line, size_t faces)
{
    static const char *const ext[] = {"a", "obj", "off", "ply", "ply", "ply", "ply", "stl", "stl", "stl"};
    char path[512], name[64];
    mdc_mesh *m = NULL;
    mdc_diag d;
    snprintf(name, sizeof name, "both_%s.%s", tag, (unsigned)f < 10 ? ext[f] : "x");
    tmp_path(name, path, sizeof path);
    ASSERT_TRUE(write_bytes(path, text, n));
    for (int from_file = 0; from_file < 2; ++from_file) {
        mdc_status st = from_file ? mdc_mesh_read_file(path, f, p, &m, &d)
                                  : mdc_mesh_read_memory(text, n, f, p, &m, &d);
        if (st != want || (line != NONE && d.line != line))
            printf("  %s (%s): %s line %lld \"%s\"\n", tag, from_file ? "file" : "memory", mdc_status_name(st),
                   (long long)d.line, d.message);
        ASSERT_STATUS(st, want);
        ASSERT_EQ(d.status, want);
        if (line != NONE) ASSERT_EQ(d.line, line);
        if (st == MDC_OK) {
            ASSERT_EQ(mdc_mesh_input_face_count(m), faces);
            mdc_mesh_free(m);
            m = NULL;
        } else {
            ASSERT_TRUE(m == NULL);
            ASSERT_TRUE(d.message[0] != '\0');
        }
    }
    remove(path);
}

TEST(long_lines_against_the_limit)
{
    /* A 3 MiB comment line carries no data: it is skipped from a file
     * (longer than the window) and from memory, and the lines after it
     * keep their numbers. A data line as long is refused, at its line,
     * unless the limit is raised. */
    size_t n = (3u << 20) + 512, k = 0;
    char *s = (char *)malloc(n);
    mdc_mesh_params p;
    ASSERT_TRUE(s != NULL);
    k += (size_t)sprintf(s + k, "v 0 0 0\nv 1 0 0\n  #");
    memset(s + k, 'c', 3u << 20);
    k += 3u << 20;
    k += (size_t)sprintf(s + k, "\nv 0 1 0\nf 1 2 3");
    read_both("comment", s, k, MDC_FORMAT_OBJ, NULL, MDC_OK, NONE, 1);
    memcpy(s + k - 7, "f 1 2 x", 7);
    read_both("comment_then_error", s, k, MDC_FORMAT_OBJ, NULL, MDC_ERROR_PARSE, 5, 0);
    /* the same comment in OFF */
    k = (size_t)sprintf(s, "OFF\n#");
    memset(s + k, 'c', 3u << 20);
    k += 3u << 20;
    k += (size_t)sprintf(s + k, "\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    read_both("comment_off", s, k, MDC_FORMAT_OFF, NULL, MDC_OK, NONE, 1);
    memcpy(s + k - 8, "3 0 1 7\n", 8);
    read_both("comment_off_then_error", s, k, MDC_FORMAT_OFF, NULL, MDC_ERROR_INDEX_OUT_OF_RANGE, 7, 0);
    /* and a PLY header comment */
    k = (size_t)sprintf(s, "ply\nformat ascii 1.0\ncomment ");
    memset(s + k, 'c', 3u << 20);
    k += 3u << 20;
    k += (size_t)sprintf(s + k, "\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    read_both("comment_ply", s, k, MDC_FORMAT_PLY, NULL, MDC_OK, NONE, 1);
    memcpy(s + k - 8, "3 0 1 7\n", 8);
    read_both("comment_ply_then_error", s, k, MDC_FORMAT_PLY, NULL, MDC_ERROR_INDEX_OUT_OF_RANGE, 14, 0);
    /* a data line: blanks inside a vertex statement */
    k = (size_t)sprintf(s, "v 0 0 0\nv 1 0 0\nv 0 1");
    memset(s + k, ' ', 3u << 20);
    k += 3u << 20;
    k += (size_t)sprintf(s + k, "0\nf 1 2 3\n");
    read_both("data", s, k, MDC_FORMAT_OBJ, NULL, MDC_ERROR_LIMIT_EXCEEDED, 3, 0);
    MDC_MESH_PARAMS_INIT(&p);
    p.max_line_length = 4u << 20;
    read_both("data_raised", s, k, MDC_FORMAT_OBJ, &p, MDC_OK, NONE, 1);
    /* and in OFF */
    k = (size_t)sprintf(s, "OFF\n3 1 0\n0 0 0\n1 0 0 ");
    memset(s + k, ' ', 3u << 20);
    k += 3u << 20;
    k += (size_t)sprintf(s + k, "\n0 1 0\n3 0 1 2\n");
    read_both("data_off", s, k, MDC_FORMAT_OFF, NULL, MDC_ERROR_LIMIT_EXCEEDED, 4, 0);
    free(s);
}

/* Issue 18: six kinds of file that common tools (MeshLab, Blender,
 * assimp, trimesh) read, and how this library reads them. */
TEST(files_other_tools_read)
{
    mdc_mesh_params p;
    mdc_mesh *m = NULL;
    mdc_diag d;
    MDC_MESH_PARAMS_INIT(&p);
    p.cleanup = 0;

    /* 1. classic Mac line ends: one line per CR, in every text reader,
     * with the line numbers of an error; CRLF files are not changed */
    {
        static const char cr_obj[] = "# mac\rv 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r";
        static const char cr_bad[] = "v 0 0 0\rv 1 0 0\r\rv 0 1 x\rf 1 2 3\r";
        static const char crlf_bad[] = "v 0 0 0\r\nv 1 0 0\r\n\r\nv 0 1 x\r\nf 1 2 3\r\n";
        static const char cr_far[] = "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 9\r";
        static const char cr_off[] = "OFF\r# mac\r3 1 0\r0 0 0\r1 0 0\r0 1 0\r3 0 1 2\r";
        static const char cr_off_bad[] = "OFF\r3 1 0\r0 0 0\r1 0 0\r0 1 q\r3 0 1 2\r";
        static const char cr_stl[] = "solid m\rfacet normal 0 0 1\router loop\rvertex 0 0 0\rvertex 1 0 0\r"
                                     "vertex 0 1 0\rendloop\rendfacet\rendsolid m\r";
        static const char cr_stl_bad[] = "solid m\rfacet normal 0 0 1\router loop\rvertex 0 0 0\rvertex 1 0 0\r"
                                         "vertex 0 1 nan\rendloop\rendfacet\rendsolid m\r";
        read_both("cr_obj", cr_obj, sizeof cr_obj - 1, MDC_FORMAT_AUTO, &p, MDC_OK, NONE, 1);
        read_both("cr_bad", cr_bad, sizeof cr_bad - 1, MDC_FORMAT_OBJ, &p, MDC_ERROR_PARSE, 4, 0);
        read_both("crlf_bad", crlf_bad, sizeof crlf_bad - 1, MDC_FORMAT_OBJ, &p, MDC_ERROR_PARSE, 4, 0);
        read_both("cr_far", cr_far, sizeof cr_far - 1, MDC_FORMAT_OBJ, &p, MDC_ERROR_INDEX_OUT_OF_RANGE, 4, 0);
        read_both("cr_off", cr_off, sizeof cr_off - 1, MDC_FORMAT_AUTO, &p, MDC_OK, NONE, 1);
        read_both("cr_off_bad", cr_off_bad, sizeof cr_off_bad - 1, MDC_FORMAT_OFF, &p, MDC_ERROR_PARSE, 5, 0);
        read_both("cr_stl", cr_stl, sizeof cr_stl - 1, MDC_FORMAT_AUTO, &p, MDC_OK, NONE, 1);
        read_both("cr_stl_bad", cr_stl_bad, sizeof cr_stl_bad - 1, MDC_FORMAT_STL, &p, MDC_ERROR_NON_FINITE, 6, 0);
        ASSERT_EQ(mdc_format_sniff(cr_obj, sizeof cr_obj - 1), MDC_FORMAT_OBJ);
        ASSERT_EQ(mdc_format_sniff(cr_off, sizeof cr_off - 1), MDC_FORMAT_OFF);
    }
    /* a big CR file crosses the window many times and reads as its LF twin */
    {
        size_t size = 0;
        char *text = big_obj(&size, 300), path[512];
        mdc_mesh *a = NULL;
        ASSERT_TRUE(text != NULL);
        ASSERT_GE(size, 2u << 20);
        ASSERT_STATUS(mdc_mesh_read_memory(text, size, MDC_FORMAT_OBJ, &p, &m, &d), MDC_OK);
        for (size_t i = 0; i < size; ++i)
            if (text[i] == '\n') text[i] = '\r';
        tmp_path("big_cr.obj", path, sizeof path);
        ASSERT_TRUE(write_bytes(path, text, size));
        ASSERT_STATUS(mdc_mesh_read_file(path, MDC_FORMAT_AUTO, &p, &a, &d), MDC_OK);
        ASSERT_EQ(mdc_mesh_triangle_count(a), mdc_mesh_triangle_count(m));
        ASSERT_EQ(mdc_mesh_vertex_count(a), mdc_mesh_vertex_count(m));
        ASSERT_TRUE(memcmp(mdc_mesh_positions(a), mdc_mesh_positions(m),
                           3 * sizeof(double) * mdc_mesh_vertex_count(m)) == 0);
        ASSERT_TRUE(memcmp(mdc_mesh_triangles(a), mdc_mesh_triangles(m),
                           3 * sizeof(uint32_t) * mdc_mesh_triangle_count(m)) == 0);
        mdc_mesh_free(a);
        mdc_mesh_free(m);
        m = NULL;
        remove(path);
        free(text);
    }

    /* 2. a backslash at the end of a line continues the statement */
    {
        static const char bad_after[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 \\\n 3 x\n";
        static const char skipped[] = "v 0 0 0\nl 1 \\\n 2\nv 1 0 0\nv 0 1 0\nf 1 2 \\\n3\n";
        static const char at_end[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 \\";
        static const char not_last[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 \\ 3\n";
        static const char in_comment[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\n# \\\nf 1 2 3\n";
        const uint32_t *t;
        ASSERT_STATUS(mdc_mesh_read_file(IO_DIR "good/obj_line_continuation.obj", MDC_FORMAT_AUTO, &p, &m, &d),
                      MDC_OK);
        t = mdc_mesh_triangles(m);
        ASSERT_EQ(mdc_mesh_triangle_count(m), 1);
        ASSERT_EQ(t[0], 0);
        ASSERT_EQ(t[1], 1);
        ASSERT_EQ(t[2], 2);
        mdc_mesh_free(m);
        m = NULL;
        read_both("cont_bad_after", bad_after, sizeof bad_after - 1, MDC_FORMAT_OBJ, &p, MDC_ERROR_PARSE, 5, 0);
        read_both("cont_skipped", skipped, sizeof skipped - 1, MDC_FORMAT_OBJ, &p, MDC_OK, NONE, 1);
        read_both("cont_at_end", at_end, sizeof at_end - 1, MDC_FORMAT_OBJ, &p, MDC_OK, NONE, 1);
        read_both("cont_not_last", not_last, sizeof not_last - 1, MDC_FORMAT_OBJ, &p, MDC_ERROR_PARSE, 4, 0);
        read_both("cont_in_comment", in_comment, sizeof in_comment - 1, MDC_FORMAT_OBJ, &p, MDC_OK, NONE, 1);
    }
    /* continued faces on both sides of every window boundary of a file */
    {
        size_t cap = 3u << 20, n = 0;
        char *text = (char *)malloc(cap + 256);
        int faces = 0;
        ASSERT_TRUE(text != NULL);
        n += (size_t)sprintf(text, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n");
        while (n < cap) {
            n += (size_t)sprintf(text + n, faces % 3 ? "f 1 2 \\\n  3\n" : "f 2 \\ \n4 \\\n 3 # %d\n", faces);
            ++faces;
        }
        read_both("cont_windows", text, n, MDC_FORMAT_OBJ, &p, MDC_OK, NONE, (size_t)faces);
        memcpy(text + n - 3, "-9\n", 3);
        read_both("cont_windows_bad", text, n, MDC_FORMAT_OBJ, &p, MDC_ERROR_INDEX_OUT_OF_RANGE,
                  4 + 7 * (uint64_t)(faces / 3) + 3 * (uint64_t)(faces % 3), 0);
        free(text);
    }

    /* 3. a comment line over max_line_length is skipped (more in
     * long_lines_against_the_limit); a data line over it is not */
    {
        mdc_mesh_params q = p;
        q.max_line_length = 4096;
        ASSERT_STATUS(mdc_mesh_read_file(IO_DIR "good/obj_overlong_comment.obj", MDC_FORMAT_AUTO, &q, &m, &d),
                      MDC_OK);
        ASSERT_EQ(mdc_mesh_input_face_count(m), 1);
        mdc_mesh_free(m);
        m = NULL;
        ASSERT_STATUS(mdc_mesh_read_file(IO_DIR "bad/obj_overlong_data_line.obj", MDC_FORMAT_AUTO, &q, &m, &d),
                      MDC_ERROR_LIMIT_EXCEEDED);
        ASSERT_EQ(d.line, 4);
        ASSERT_STATUS(mdc_mesh_read_file(IO_DIR "good/obj_comment_2mib.obj", MDC_FORMAT_AUTO, &q, &m, &d), MDC_OK);
        ASSERT_EQ(mdc_mesh_input_face_count(m), 12);
        mdc_mesh_free(m);
        m = NULL;
    }

    /* 4. OFF with no line break: a stream of tokens */
    {
        static const char bad_index[] = "OFF 3 1 0 0 0 0 1 0 0 0 1 0 3 0 1 9";
        static const char over_lines[] = "OFF 3 1 0 0 0 0\n1 0 0 # c\n\n0 1 0\n3 0\n1 2";
        static const char coff[] = "COFF 3 1 0 0 0 0 1 1 1 1 1 0 0 1 1 1 1 0 1 0 1 1 1 1 3 0 1 2";
        static const char colour[] = "OFF 3 1 0 0 0 0 1 0 0 0 1 0 3 0 1 2 255 0 0";
        static const char short_[] = "OFF 3 2 0 0 0 0 1 0 0 0 1 0 3 0 1 2 3 0 2";
        const uint32_t *t;
        ASSERT_STATUS(mdc_mesh_read_file(IO_DIR "good/off_one_line.off", MDC_FORMAT_AUTO, &p, &m, &d), MDC_OK);
        t = mdc_mesh_triangles(m);
        ASSERT_EQ(mdc_mesh_triangle_count(m), 12);
        ASSERT_EQ(t[0], 0);
        ASSERT_EQ(t[1], 3);
        ASSERT_EQ(t[2], 2);
        ASSERT_EQ(t[33], 3);
        ASSERT_EQ(t[34], 4);
        ASSERT_EQ(t[35], 7);
        ASSERT_TRUE(mdc_mesh_positions(m)[3 * 6 + 0] == 1.0 && mdc_mesh_positions(m)[3 * 6 + 2] == 1.0);
        mdc_mesh_free(m);
        m = NULL;
        read_both("off_bad_index", bad_index, sizeof bad_index - 1, MDC_FORMAT_OFF, &p,
                  MDC_ERROR_INDEX_OUT_OF_RANGE, 1, 0);
        ASSERT_STATUS(mdc_mesh_read_memory(bad_index, sizeof bad_index - 1, MDC_FORMAT_OFF, &p, &m, &d),
                      MDC_ERROR_INDEX_OUT_OF_RANGE);
        ASSERT_EQ(d.face, 0);
        read_both("off_over_lines", over_lines, sizeof over_lines - 1, MDC_FORMAT_OFF, &p, MDC_OK, NONE, 1);
        read_both("off_coff", coff, sizeof coff - 1, MDC_FORMAT_OFF, &p, MDC_OK, NONE, 1);
        read_both("off_colour", colour, sizeof colour - 1, MDC_FORMAT_OFF, &p, MDC_ERROR_PARSE, 1, 0);
        read_both("off_short", short_, sizeof short_ - 1, MDC_FORMAT_OFF, &p, MDC_ERROR_TRUNCATED, 1, 0);
    }

    /* 5. ASCII STL cut after a whole facet: read, with a warning; cut
     * inside a facet, or before any: an error */
    {
        static const char none[] = "solid x\n";
        ASSERT_STATUS(mdc_mesh_read_file(IO_DIR "good/stl_ascii_missing_endsolid.stl", MDC_FORMAT_AUTO, &p, &m,
                                         &d),
                      MDC_OK);
        ASSERT_EQ(d.status, MDC_OK);
        ASSERT_TRUE(MDC_DIAG_HAS_WARNING(&d));
        ASSERT_EQ(d.line, 8);
        ASSERT_TRUE(strstr(d.message, "endsolid") != NULL);
        ASSERT_EQ(mdc_mesh_input_face_count(m), 1);
        mdc_mesh_free(m);
        m = NULL;
        /* a file with its endsolid leaves no warning behind */
        ASSERT_STATUS(mdc_mesh_read_file(IO_DIR "good/cube_ascii.stl", MDC_FORMAT_AUTO, &p, &m, &d), MDC_OK);
        ASSERT_TRUE(!MDC_DIAG_HAS_WARNING(&d));
        ASSERT_EQ(d.line, NONE);
        mdc_mesh_free(m);
        m = NULL;
        read_both("stl_none", none, sizeof none - 1, MDC_FORMAT_STL, &p, MDC_ERROR_TRUNCATED, 1, 0);
        ASSERT_STATUS(mdc_mesh_read_file(IO_DIR "bad/stl_ascii_cut_in_facet.stl", MDC_FORMAT_AUTO, &p, &m, &d),
                      MDC_ERROR_TRUNCATED);
        ASSERT_EQ(d.line, 12);
    }

    /* 6. an ASCII STL loop of four vertices: refused at the fourth,
     * whatever max_polygon_vertices allows */
    {
        mdc_mesh_params q = p;
        q.max_polygon_vertices = 100;
        ASSERT_STATUS(mdc_mesh_read_file(IO_DIR "bad/stl_ascii_quad_facet.stl", MDC_FORMAT_AUTO, &q, &m, &d),
                      MDC_ERROR_PARSE);
        ASSERT_TRUE(m == NULL);
        ASSERT_EQ(d.line, 14);
        ASSERT_TRUE(strstr(d.message, "triangle") != NULL);
    }
}

/* Minimal records with no final newline are whole files, and a line over
 * max_line_length is reported at its own line, in every text reader. */
TEST(minimal_files_and_long_line_positions)
{
    static const char *minimal[] = {
        "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2",
    };
    static const struct {
        const char *head, *tail;
        mdc_format f;
        uint64_t line;
    } longs[] = {
        {"OFF\n3 1 0\n0 0 0\n1 0 0\n", "\n0 1 0\n3 0 1 2\n", MDC_FORMAT_OFF, 5},
        {"ply\nformat ascii 1.0\nelement vertex 0 ", "\nend_header\n", MDC_FORMAT_PLY_ASCII, 3},
        {"solid x\nfacet normal 0 0 1 ", "\n", MDC_FORMAT_STL_ASCII, 2},
    };
    mdc_mesh *m = NULL;
    mdc_diag d;
    mdc_mesh_params p;
    for (size_t i = 0; i < sizeof minimal / sizeof minimal[0]; ++i) {
        ASSERT_STATUS(mdc_mesh_read_memory(minimal[i], strlen(minimal[i]), MDC_FORMAT_AUTO, NULL, &m, &d), MDC_OK);
        ASSERT_EQ(mdc_mesh_triangle_count(m), 1);
        mdc_mesh_free(m);
        m = NULL;
    }
    MDC_MESH_PARAMS_INIT(&p);
    p.max_line_length = 64;
    for (size_t i = 0; i < sizeof longs / sizeof longs[0]; ++i) {
        char buf[512];
        size_t k = (size_t)snprintf(buf, sizeof buf, "%s", longs[i].head);
        memset(buf + k, '7', 100);
        k += 100;
        k += (size_t)snprintf(buf + k, sizeof buf - k, "%s", longs[i].tail);
        ASSERT_STATUS(mdc_mesh_read_memory(buf, k, longs[i].f, &p, &m, &d), MDC_ERROR_LIMIT_EXCEEDED);
        ASSERT_EQ(d.line, longs[i].line);
    }
    {
        /* a label file's line limit is its own, and named as such */
        size_t n = (2u << 20) + 8;
        char *buf = (char *)malloc(n);
        uint32_t *labels = NULL;
        size_t count = 0;
        ASSERT_TRUE(buf != NULL);
        memcpy(buf, "0\n1\n", 4);
        memset(buf + 4, '1', n - 5);
        buf[n - 1] = '\n';
        ASSERT_STATUS(mdc_seg_read_memory(buf, n, 0, NULL, &labels, &count, &d), MDC_ERROR_LIMIT_EXCEEDED);
        ASSERT_EQ(d.line, 3);
        ASSERT_TRUE(strstr(d.message, "max_line_length") == NULL);
        free(buf);
    }
}

TEST(limits_stop_before_allocating)
{
    mdc_mesh_params p;
    mdc_mesh *m = NULL;
    mdc_diag d;
    unsigned char *buf;
    size_t size = 0;
    static const char *const files[] = {"good/cube.obj", "good/cube.off", "good/cube_ascii.ply",
                                        "good/cube_le.ply", "good/cube_ascii.stl", "good/cube_bin.stl"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) {
        char path[512];
        snprintf(path, sizeof path, IO_DIR "%s", files[i]);
        buf = test_read_file(path, &size);
        ASSERT_TRUE(buf != NULL);
        MDC_MESH_PARAMS_INIT(&p);
        p.max_vertices = 7;
        ASSERT_STATUS(mdc_mesh_read_memory(buf, size, MDC_FORMAT_AUTO, &p, &m, &d), MDC_ERROR_LIMIT_EXCEEDED);
        MDC_MESH_PARAMS_INIT(&p);
        p.max_faces = 11;
        ASSERT_STATUS(mdc_mesh_read_memory(buf, size, MDC_FORMAT_AUTO, &p, &m, &d), MDC_ERROR_LIMIT_EXCEEDED);
        MDC_MESH_PARAMS_INIT(&p);
        p.max_line_length = 16;
        /* binary data has no lines; the only line of cube.off over 16
         * bytes is a comment, which carries no data and is exempt */
        if (i == 1 || i == 3 || i == 5) {
            ASSERT_STATUS(mdc_mesh_read_memory(buf, size, MDC_FORMAT_AUTO, &p, &m, &d), i != 3 ? MDC_OK : MDC_ERROR_LIMIT_EXCEEDED);
            mdc_mesh_free(m);
            m = NULL;
        } else {
            ASSERT_STATUS(mdc_mesh_read_memory(buf, size, MDC_FORMAT_AUTO, &p, &m, &d), MDC_ERROR_LIMIT_EXCEEDED);
            ASSERT_TRUE(d.message[0] != 0);
        }
        free(buf);
    }
}

/* ---- writers ----------------------------------------------------------------- */

/* A bumpy open grid with awkward coordinates and labels by region. */
static mdc_mesh *test_mesh(int w, uint32_t **labels)
{
    size_t nv = (size_t)(w + 1) * (w + 1), nf = (size_t)2 * w * w;
    double *pos = (double *)malloc(nv * 3 * sizeof(double));
    uint32_t *tri = (uint32_t *)malloc(nf * 3 * sizeof(uint32_t));
    mdc_mesh *m = NULL;
    uint64_t r = 5;
    size_t f = 0;
    for (int y = 0; y <= w; ++y)
        for (int x = 0; x <= w; ++x) {
            double *p = pos + 3 * (y * (w + 1) + x);
            p[0] = x * 0.1 + (double)(rng_next(&r) % 1000) * 1e-7;
            p[1] = -y * 1e-3 * 3.0;
            p[2] = sin(x * 0.7) * cos(y * 0.3) * 1e5 + (double)(rng_next(&r) % 7) / 3.0;
        }
    for (int y = 0; y < w; ++y)
        for (int x = 0; x < w; ++x) {
            uint32_t a = (uint32_t)(y * (w + 1) + x), b = a + 1, c = a + (uint32_t)w + 2, d = a + (uint32_t)w + 1;
            uint32_t t[6] = {a, b, c, a, c, d};
            memcpy(tri + 3 * f, t, sizeof t);
            f += 2;
        }
    if (mdc_mesh_create(pos, MDC_FLOAT64, nv, 0, tri, nf, NULL, &m, NULL) != MDC_OK) m = NULL;
    free(pos);
    free(tri);
    if (m && labels) {
        size_t n = mdc_mesh_triangle_count(m);
        *labels = (uint32_t *)malloc(n * sizeof(uint32_t));
        for (size_t i = 0; i < n; ++i) (*labels)[i] = (uint32_t)((i * 7 / n) * 3 + (i % 5 == 0 ? 1000 : 0));
    }
    return m;
}

/* Reads back what a writer wrote, with labels where the format has them. */
static mdc_status read_back(const sink *s, mdc_format f, mdc__soup *out)
{
    mdc_mesh_params p;
    mdc__alloc al;
    mdc__in in;
    mdc__mesh_params_resolve(&p, NULL, NULL);
    mdc__alloc_init(&al, NULL);
    memset(out, 0, sizeof *out);
    out->want_labels = 1;
    mdc__in_memory(&in, &al, s->data, s->size);
    return mdc__read_soup(&al, &p, &in, f, out, NULL);
}

TEST(round_trips_through_every_writer)
{
    uint32_t *labels = NULL;
    mdc_mesh *m = test_mesh(23, &labels);
    const double *pos;
    const uint32_t *tri;
    size_t nv, nf;
    mdc__alloc al;
    static const mdc_format fmts[] = {MDC_FORMAT_OBJ, MDC_FORMAT_OFF, MDC_FORMAT_PLY, MDC_FORMAT_PLY_ASCII,
                                      MDC_FORMAT_PLY_BINARY_LE, MDC_FORMAT_PLY_BINARY_BE,
                                      MDC_FORMAT_STL, MDC_FORMAT_STL_ASCII, MDC_FORMAT_STL_BINARY};
    ASSERT_TRUE(m != NULL);
    mdc__alloc_init(&al, NULL);
    pos = mdc_mesh_positions(m);
    tri = mdc_mesh_triangles(m);
    nv = mdc_mesh_vertex_count(m);
    nf = mdc_mesh_triangle_count(m);
    for (size_t fi = 0; fi < sizeof fmts / sizeof fmts[0]; ++fi)
        for (int prec = 0; prec < 3; ++prec)
            for (int with_labels = 0; with_labels < 2; ++with_labels) {
                const mdc_format fmt = fmts[fi];
                const int stl = fmt == MDC_FORMAT_STL || fmt == MDC_FORMAT_STL_ASCII || fmt == MDC_FORMAT_STL_BINARY;
                const int binary = fmt == MDC_FORMAT_PLY || fmt == MDC_FORMAT_PLY_BINARY_LE ||
                                   fmt == MDC_FORMAT_PLY_BINARY_BE || fmt == MDC_FORMAT_STL ||
                                   fmt == MDC_FORMAT_STL_BINARY;
                static const int precisions[3] = {9, 17, 4};
                mdc_write_params w;
                sink s = sink_make();
                mdc__soup r;
                uint32_t *order = (uint32_t *)malloc(nf * sizeof(uint32_t));
                const uint32_t *lab = with_labels ? labels : NULL;
                mdc_diag d;
                MDC_WRITE_PARAMS_INIT(&w);
                w.precision = precisions[prec];
                ASSERT_STATUS(mdc_mesh_write(m, fmt, lab, &w, sink_write, &s, &d), MDC_OK);
                ASSERT_STATUS(read_back(&s, fmt == MDC_FORMAT_OBJ || fmt == MDC_FORMAT_OFF ? MDC_FORMAT_AUTO : fmt, &r), MDC_OK);
                ASSERT_EQ(r.nf, nf);
                /* OBJ groups reorder the faces: stably by label */
                for (size_t i = 0; i < nf; ++i) order[i] = (uint32_t)i;
                if (fmt == MDC_FORMAT_OBJ && lab) {
                    for (size_t i = 1; i < nf; ++i) { /* insertion sort, stable; small test mesh */
                        uint32_t v = order[i];
                        size_t j = i;
                        while (j > 0 && lab[order[j - 1]] > lab[v]) {
                            order[j] = order[j - 1];
                            --j;
                        }
                        order[j] = v;
                    }
                }
                for (size_t i = 0; i < nf; ++i) {
                    const uint32_t f = order[i];
                    for (int k = 0; k < 3; ++k) {
                        const double *a = pos + 3 * (size_t)tri[3 * f + k];
                        const double *b = stl ? r.pos + 9 * i + 3 * k : r.pos + 3 * (size_t)r.tri[3 * i + k];
                        if (!stl) ASSERT_EQ(r.tri[3 * i + k], tri[3 * f + k]);
                        for (int c = 0; c < 3; ++c) {
                            if (stl && binary) {
                                ASSERT_TRUE(b[c] == (double)(float)a[c]);
                            } else if (binary || precisions[prec] == 17) {
                                ASSERT_TRUE(bits_equal(a[c], b[c]) || (a[c] == 0 && b[c] == 0));
                            } else {
                                double tol = fabs(a[c]) * 6 * pow(10.0, -precisions[prec]);
                                ASSERT_NEAR(b[c], a[c], tol);
                            }
                        }
                    }
                    if (lab && (fmt == MDC_FORMAT_OBJ || (!stl && fmt != MDC_FORMAT_OFF)))
                        ASSERT_EQ(r.labels[i], lab[f]);
                }
                if (fmt == MDC_FORMAT_OFF && lab) {
                    /* the face lines end in the palette colour of the label */
                    const char *t = (const char *)s.data;
                    unsigned char rgb[3];
                    unsigned a0, a1, a2, q0, q1, q2, cnt;
                    size_t f = 0;
                    for (int skip = 0; skip < 3 + (int)nv; ++skip) t = strchr(t, '\n') + 1;
                    for (; f < nf; ++f) {
                        ASSERT_EQ(sscanf(t, "%u %u %u %u %u %u %u", &cnt, &q0, &q1, &q2, &a0, &a1, &a2), 7);
                        mdc__label_color(lab[f], rgb);
                        ASSERT_TRUE(cnt == 3 && a0 == rgb[0] && a1 == rgb[1] && a2 == rgb[2]);
                        t = strchr(t, '\n') + 1;
                    }
                }
                mdc__soup_free(&al, &r);
                free(order);
                free(s.data);
            }
    free(labels);
    mdc_mesh_free(m);
}

TEST(writer_errors)
{
    mdc_mesh *m = test_mesh(3, NULL);
    sink s = sink_make();
    mdc_diag d;
    mdc_write_params w;
    ASSERT_TRUE(m != NULL);
    s.fail_after = 0;
    ASSERT_STATUS(mdc_mesh_write(m, MDC_FORMAT_OBJ, NULL, NULL, sink_write, &s, &d), MDC_ERROR_IO);
    ASSERT_STATUS(mdc_mesh_write(m, MDC_FORMAT_AUTO, NULL, NULL, sink_write, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_mesh_write(NULL, MDC_FORMAT_OBJ, NULL, NULL, sink_write, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_mesh_write(m, MDC_FORMAT_OBJ, NULL, NULL, NULL, &s, &d), MDC_ERROR_INVALID_ARGUMENT);
    ASSERT_STATUS(mdc_mesh_write_file(m, IO_DIR "no/such/dir/x.obj", MDC_FORMAT_AUTO, NULL, NULL, &d), MDC_ERROR_IO);
    ASSERT_STATUS(mdc_mesh_write_file(m, "x.unknown", MDC_FORMAT_AUTO, NULL, NULL, &d), MDC_ERROR_UNKNOWN_FORMAT);
    w.struct_size = sizeof w + 8;
    ASSERT_STATUS(mdc_mesh_write(m, MDC_FORMAT_OBJ, NULL, &w, sink_write, &s, &d), MDC_ERROR_STRUCT_SIZE);
    free(s.data);
    mdc_mesh_free(m);
}

TEST(binary_stl_header_never_says_solid)
{
    mdc_mesh *m = test_mesh(2, NULL);
    sink s = sink_make();
    ASSERT_STATUS(mdc_mesh_write(m, MDC_FORMAT_STL, NULL, NULL, sink_write, &s, NULL), MDC_OK);
    ASSERT_TRUE(memcmp(s.data, "solid", 5) != 0);
    ASSERT_EQ(s.size, 84 + 50 * mdc_mesh_triangle_count(m));
    free(s.data);
    mdc_mesh_free(m);
}

TEST(numbers_ignore_the_locale)
{
    /* a locale with a decimal comma changes printf and strtod, never us */
    static const char *const names[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "ru_RU.UTF-8", "de_DE"};
    const char *got = NULL;
    mdc_mesh *m = NULL, *back = NULL;
    sink s = sink_make();
    mdc_write_params w;
    for (size_t i = 0; i < sizeof names / sizeof names[0] && !got; ++i)
        if (setlocale(LC_NUMERIC, names[i]) && localeconv()->decimal_point[0] == ',') got = names[i];
    if (!got) {
        setlocale(LC_NUMERIC, "C");
        printf("  skip: no locale with a decimal comma is installed\n");
        return;
    }
    printf("  under %s\n", got);
    m = test_mesh(5, NULL);
    MDC_WRITE_PARAMS_INIT(&w);
    w.precision = 17;
    ASSERT_STATUS(mdc_mesh_write(m, MDC_FORMAT_OBJ, NULL, &w, sink_write, &s, NULL), MDC_OK);
    for (const char *l = (const char *)s.data; l; l = strchr(l, '\n') ? strchr(l, '\n') + 1 : NULL)
        if (l[0] == 'v') ASSERT_TRUE(strcspn(l, ",\n") == strcspn(l, "\n")); /* no comma on v lines */
    ASSERT_STATUS(mdc_mesh_read_memory(s.data, s.size, MDC_FORMAT_OBJ, NULL, &back, NULL), MDC_OK);
    setlocale(LC_NUMERIC, "C");
    ASSERT_EQ(mdc_mesh_vertex_count(back), mdc_mesh_vertex_count(m));
    ASSERT_TRUE(memcmp(mdc_mesh_positions(back), mdc_mesh_positions(m),
                       3 * sizeof(double) * mdc_mesh_vertex_count(m)) == 0);
    mdc_mesh_free(back);
    mdc_mesh_free(m);
    free(s.data);
}

/* ---- .seg -------------------------------------------------------------------- */

TEST(seg_files)
{
    uint32_t *l = NULL;
    size_t n = 0;
    mdc_diag d;
    sink s = sink_make();
    static const uint32_t want[6] = {0, 0, 3, 3, 7, 4294967294u};
    char path[512];
    ASSERT_STATUS(mdc_seg_read_file(IO_DIR "good/labels.seg", 0, NULL, &l, &n, &d), MDC_OK);
    ASSERT_EQ(n, 6);
    ASSERT_TRUE(memcmp(l, want, sizeof want) == 0);
    ASSERT_STATUS(mdc_seg_write(l, n, sink_write, &s, &d), MDC_OK);
    ASSERT_STREQ((const char *)s.data, "0\n0\n3\n3\n7\n4294967294\n");
    mdc_free(NULL, l);
    ASSERT_STATUS(mdc_seg_read_memory(s.data, s.size, 6, NULL, &l, &n, &d), MDC_OK);
    mdc_free(NULL, l);
    ASSERT_STATUS(mdc_seg_read_memory(s.data, s.size, 5, NULL, &l, &n, &d), MDC_ERROR_SIZE_MISMATCH);
    ASSERT_STATUS(mdc_seg_read_memory(s.data, s.size, 7, NULL, &l, &n, &d), MDC_ERROR_SIZE_MISMATCH);
    ASSERT_STATUS(mdc_seg_read_memory("", 0, 0, NULL, &l, &n, &d), MDC_OK);
    ASSERT_EQ(n, 0);
    mdc_free(NULL, l);
    ASSERT_STATUS(mdc_seg_read_file(IO_DIR "bad/seg_negative.seg", 0, NULL, &l, &n, &d), MDC_ERROR_PARSE);
    ASSERT_EQ(d.line, 1);
    ASSERT_STATUS(mdc_seg_read_file(IO_DIR "bad/seg_not_integer.seg", 0, NULL, &l, &n, &d), MDC_ERROR_PARSE);
    ASSERT_EQ(d.line, 2);
    ASSERT_STATUS(mdc_seg_read_file(IO_DIR "bad/seg_too_large.seg", 0, NULL, &l, &n, &d), MDC_ERROR_PARSE);
    ASSERT_EQ(d.line, 2);
    ASSERT_STATUS(mdc_seg_read_file(IO_DIR "bad/seg_garbage.seg", 0, NULL, &l, &n, &d), MDC_ERROR_PARSE);
    ASSERT_STATUS(mdc_seg_read_file(IO_DIR "no/such.seg", 0, NULL, &l, &n, &d), MDC_ERROR_IO);
    tmp_path("labels.seg", path, sizeof path);
    ASSERT_STATUS(mdc_seg_write_file(path, want, 6, &d), MDC_OK);
    ASSERT_STATUS(mdc_seg_read_file(path, 6, NULL, &l, &n, &d), MDC_OK);
    ASSERT_TRUE(memcmp(l, want, sizeof want) == 0);
    mdc_free(NULL, l);
    remove(path);
    s.fail_after = 0;
    ASSERT_STATUS(mdc_seg_write(want, 6, sink_write, &s, &d), MDC_ERROR_IO);
    free(s.data);
    {
        /* the benchmark's own segmentations, when present */
        snprintf(path, sizeof path, "%s/data/meshes/seg/psb_ant_81/81_0.seg", MDC_TEST_SHARED_DIR);
        if (mdc_seg_read_file(path, 0, NULL, &l, &n, &d) == MDC_OK) {
            mdc_mesh *m = NULL;
            snprintf(path, sizeof path, "%s/data/meshes/psb_ant_81.obj", MDC_TEST_SHARED_DIR);
            ASSERT_STATUS(mdc_mesh_read_file(path, MDC_FORMAT_AUTO, NULL, &m, &d), MDC_OK);
            ASSERT_EQ(n, mdc_mesh_input_face_count(m));
            mdc_mesh_free(m);
            mdc_free(NULL, l);
        }
    }
}

/* ---- allocation failure ------------------------------------------------------- */

TEST(allocation_failure_while_reading)
{
    static const char *const files[] = {"good/cube.obj", "good/cube.off", "good/cube_ascii.ply",
                                        "good/cube_le.ply", "good/cube_be.ply", "good/cube_ascii.stl",
                                        "good/cube_bin.stl"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) {
        char path[512];
        unsigned char *buf;
        size_t size = 0;
        int from_file;
        snprintf(path, sizeof path, IO_DIR "%s", files[i]);
        buf = test_read_file(path, &size);
        ASSERT_TRUE(buf != NULL);
        for (from_file = 0; from_file < 2; ++from_file)
            for (long n = 0;; ++n) {
                test_alloc t;
                mdc_allocator a = test_alloc_make(&t, n);
                mdc_mesh_params p;
                mdc_mesh *m = NULL;
                mdc_diag d;
                mdc_status st;
                MDC_MESH_PARAMS_INIT(&p);
                p.allocator = &a;
                st = from_file ? mdc_mesh_read_file(path, MDC_FORMAT_AUTO, &p, &m, &d)
                               : mdc_mesh_read_memory(buf, size, MDC_FORMAT_AUTO, &p, &m, &d);
                if (st == MDC_OK) {
                    ASSERT_TRUE(n > 0);
                    mdc_mesh_free(m);
                    ASSERT_EQ(t.live, 0);
                    break;
                }
                ASSERT_STATUS(st, MDC_ERROR_OUT_OF_MEMORY);
                ASSERT_TRUE(m == NULL);
                ASSERT_EQ(t.live, 0);
                ASSERT_TRUE(n < 10000);
            }
        free(buf);
    }
}

TEST(allocation_failure_while_writing)
{
    static const mdc_format fmts[] = {MDC_FORMAT_OBJ, MDC_FORMAT_OFF, MDC_FORMAT_PLY_ASCII,
                                      MDC_FORMAT_PLY_BINARY_LE, MDC_FORMAT_STL_ASCII, MDC_FORMAT_STL};
    uint32_t *labels = NULL;
    mdc_mesh *plain = test_mesh(4, &labels);
    size_t nv, nf;
    ASSERT_TRUE(plain != NULL);
    nv = mdc_mesh_vertex_count(plain);
    nf = mdc_mesh_triangle_count(plain);
    for (size_t i = 0; i < sizeof fmts / sizeof fmts[0]; ++i) {
        test_alloc t;
        mdc_allocator a = test_alloc_make(&t, -1);
        mdc_mesh_params p;
        mdc_mesh *m = NULL;
        long base, live;
        MDC_MESH_PARAMS_INIT(&p);
        p.allocator = &a;
        p.cleanup = 0;
        ASSERT_STATUS(mdc_mesh_create(mdc_mesh_positions(plain), MDC_FLOAT64, nv, 0,
                                      mdc_mesh_triangles(plain), nf, &p, &m, NULL), MDC_OK);
        base = t.count;
        live = t.live;
        for (long n = 0;; ++n) {
            sink s = sink_make();
            mdc_status st;
            t.fail_at = base + n;
            t.count = base;
            st = mdc_mesh_write(m, fmts[i], labels, NULL, sink_write, &s, NULL);
            free(s.data);
            ASSERT_EQ(t.live, live);
            if (st == MDC_OK) break;
            ASSERT_STATUS(st, MDC_ERROR_OUT_OF_MEMORY);
            ASSERT_TRUE(n < 100);
        }
        mdc_mesh_free(m);
        ASSERT_EQ(t.live, 0);
    }
    {
        /* and .seg, which takes the allocator directly */
        static const char seg[] = "1\n2\n3\n4\n";
        for (long n = 0;; ++n) {
            test_alloc t;
            mdc_allocator a = test_alloc_make(&t, n);
            uint32_t *l = NULL;
            size_t cnt = 0;
            mdc_status st = mdc_seg_read_memory(seg, sizeof seg - 1, 4, &a, &l, &cnt, NULL);
            if (st == MDC_OK) {
                mdc_free(&a, l);
                ASSERT_EQ(t.live, 0);
                break;
            }
            ASSERT_STATUS(st, MDC_ERROR_OUT_OF_MEMORY);
            ASSERT_EQ(t.live, 0);
        }
    }
    free(labels);
    mdc_mesh_free(plain);
}

int main(void)
{
    RUN(parse_exact_in_the_fast_range);
    RUN(parse_within_one_ulp_elsewhere);
    RUN(parse_edges_and_refusals);
    RUN(parse_integers);
    RUN(format_matches_printf_and_round_trips);
    RUN(format_names_extensions_and_sniffing);
    RUN(good_files_read_from_path_and_memory);
    RUN(obj_polygons_fan_and_relative_indices);
    RUN(obj_number_forms);
    RUN(stl_without_cleanup_keeps_three_vertices_per_facet);
    RUN(ply_labels_and_odd_types);
    RUN(bad_files_fail_precisely);
    RUN(missing_and_unreadable_files);
    RUN(shared_hostile_files_match_their_manifest);
    RUN(file_windows_read_like_memory);
    RUN(long_lines_against_the_limit);
    RUN(files_other_tools_read);
    RUN(minimal_files_and_long_line_positions);
    RUN(limits_stop_before_allocating);
    RUN(round_trips_through_every_writer);
    RUN(writer_errors);
    RUN(binary_stl_header_never_says_solid);
    RUN(numbers_ignore_the_locale);
    RUN(seg_files);
    RUN(allocation_failure_while_reading);
    RUN(allocation_failure_while_writing);
    return TEST_FINISH();
}
