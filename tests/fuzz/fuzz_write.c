/* Fuzz target: every writer. A mesh (a changed synthetic shape, or a raw
 * soup with extreme coordinates) and labels (none, few, any uint32,
 * MDC_MESH_NONE) come from the bytes; the mesh is written to memory
 * through mdc_mesh_write in each format and read back by the library's
 * reader of that format, and what comes back must be what was written:
 *  - positions within the written precision (half a unit in the last
 *    written digit, plus the reader's one ulp beyond 15 digits; at
 *    precision 17 exactly, as docs/formats.md promises), exactly in binary
 *    PLY, and as floats in binary STL;
 *  - triangles the same, in label order for OBJ with groups, and three
 *    fresh vertices per facet for STL;
 *  - labels where the format carries them (OBJ groups, PLY "label").
 * Some runs refuse one allocation or make the sink refuse a write: the
 * writer must then fail with out of memory or an I/O error and leak
 * nothing. glTF, which the library does not read, is checked for its
 * container (the GLB header and chunk lengths, a .gltf that is one JSON
 * object), for the same bytes on a second write, and for the same
 * failures; tests/test_gltf.c reads it back. */
#include "fuzz_common.h"
#include "io.h"

static fz_shape_cache g_shapes[16]; /* test-process cache, not library state */

/* The larger of the two gaps next to |x| (they differ at powers of two). */
static double ulp_of(double x)
{
    double up, down;
    x = fabs(x);
    if (x == 0.0) return 0.0;
    up = nextafter(x, INFINITY) - x;
    down = x - nextafter(x, 0.0);
    return isfinite(up) && up > down ? up : down;
}

static int close_enough(double got, double want, int prec)
{
    double err, bound;
    if (got == want) return 1;
    if (!isfinite(got)) return 0;
    err = fabs(got - want);
    if (prec >= 17) return 0; /* docs/formats.md: 17 digits round-trip every double exactly */
    bound = 0.5 * pow(10.0, 1 - prec) * fabs(want);
    return err <= bound * (1.0 + 1e-9) + 2.0 * ulp_of(want);
}

static uint32_t *order_by_label(const uint32_t *labels, size_t n)
{
    /* stable, as the OBJ writer orders its groups (insertion: the meshes
     * here are small) */
    uint32_t *o = (uint32_t *)malloc((n ? n : 1) * sizeof(uint32_t));
    FZ_CHECK(o != NULL);
    for (size_t i = 0; i < n; ++i) {
        size_t j = i;
        while (j > 0 && labels[o[j - 1]] > labels[i]) {
            o[j] = o[j - 1];
            --j;
        }
        o[j] = (uint32_t)i;
    }
    return o;
}

static void check_round_trip(const mdc_mesh *m, mdc_format format, const uint32_t *labels, int groups,
                             int prec, const fz_sink *out)
{
    const size_t nv = mdc_mesh_vertex_count(m), nf = mdc_mesh_triangle_count(m);
    const double *pos = mdc_mesh_positions(m);
    const uint32_t *tri = mdc_mesh_triangles(m);
    mdc__alloc al;
    mdc_mesh_params p;
    mdc__soup s;
    mdc__in in;
    mdc_diag d;
    mdc_status st;
    const mdc_format read_as = format == MDC_FORMAT_PLY ? MDC_FORMAT_PLY_BINARY_LE
                               : format == MDC_FORMAT_STL ? MDC_FORMAT_STL_BINARY
                                                          : format;
    const int is_stl = read_as == MDC_FORMAT_STL_ASCII || read_as == MDC_FORMAT_STL_BINARY;
    FZ_CHECK(mdc__alloc_init(&al, NULL));
    FZ_CHECK(mdc__mesh_params_resolve(&p, NULL, NULL) == MDC_OK);
    memset(&s, 0, sizeof s);
    s.want_labels = 1;
    /* the sniffer knows what was written (a file of no triangles may be
     * nothing but comments) */
    if (nf > 0) {
        mdc_format sn = mdc_format_sniff(out->data, out->size);
        if (sn != read_as)
            fprintf(stderr, "wrote %s (%zu bytes), sniffed %s\n", mdc_format_name(format), out->size,
                    mdc_format_name(sn));
        FZ_CHECK(sn == read_as);
    }
    mdc__in_memory(&in, &al, out->data, out->size);
    st = mdc__read_soup(&al, &p, &in, read_as, &s, &d);
    if (st == MDC_ERROR_EMPTY_MESH && nf == 0) return; /* a file of no facets */
    if (st != MDC_OK) fprintf(stderr, "reading back %s: %s\n", mdc_format_name(format), d.message);
    FZ_CHECK(st == MDC_OK);
    FZ_CHECK(s.format == read_as);
    FZ_CHECK(s.nf == nf);
    if (is_stl) {
        FZ_CHECK(s.nv == 3 * nf);
        for (size_t f = 0; f < nf; ++f)
            for (int c = 0; c < 3; ++c) {
                FZ_CHECK(s.tri[3 * f + c] == 3 * f + (size_t)c);
                for (int k = 0; k < 3; ++k) {
                    const double want = pos[3 * (size_t)tri[3 * f + c] + k], got = s.pos[3 * (3 * f + c) + k];
                    if (read_as == MDC_FORMAT_STL_BINARY) FZ_CHECK(got == (double)(float)want);
                    else FZ_CHECK(close_enough(got, want, prec));
                }
            }
    } else {
        uint32_t *ord = NULL;
        const int obj_groups = read_as == MDC_FORMAT_OBJ && labels && groups;
        const int binary = read_as == MDC_FORMAT_PLY_BINARY_LE || read_as == MDC_FORMAT_PLY_BINARY_BE;
        FZ_CHECK(s.nv == nv);
        for (size_t i = 0; i < 3 * nv; ++i) {
            if (binary) FZ_CHECK(memcmp(&s.pos[i], &pos[i], sizeof(double)) == 0);
            else FZ_CHECK(close_enough(s.pos[i], pos[i], prec));
        }
        if (obj_groups) ord = order_by_label(labels, nf);
        for (size_t k = 0; k < nf; ++k) {
            const size_t f = ord ? ord[k] : k;
            FZ_CHECK(memcmp(s.tri + 3 * k, tri + 3 * f, 3 * sizeof(uint32_t)) == 0);
            if (s.labels && read_as != MDC_FORMAT_OFF) { /* OFF carries colours, no labels */
                uint32_t want = MDC_MESH_NONE;
                if (labels && (obj_groups || read_as == MDC_FORMAT_PLY_ASCII || binary)) want = labels[f];
                if (s.labels[k] != want)
                    fprintf(stderr, "%s: face %zu read back label %u, wrote %u\n", mdc_format_name(format), k,
                            s.labels[k], want);
                FZ_CHECK(s.labels[k] == want);
            }
        }
        free(ord);
    }
    mdc__soup_free(&al, &s);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const mdc_format formats[] = {MDC_FORMAT_OBJ,           MDC_FORMAT_OFF,
                                         MDC_FORMAT_PLY,           MDC_FORMAT_PLY_ASCII,
                                         MDC_FORMAT_PLY_BINARY_LE, MDC_FORMAT_PLY_BINARY_BE,
                                         MDC_FORMAT_STL,           MDC_FORMAT_STL_ASCII,
                                         MDC_FORMAT_STL_BINARY};
    static const int precisions[] = {9, 17, 0, 1, 2, 5, 6, 8, 12, 15, 16, 18, -1, 100};
    fz_bytes b = {data, size};
    const uint8_t kind = fz_u8(&b), flags = fz_u8(&b), lmode = fz_u8(&b);
    fz_mesh fm;
    fz_soup *soup = NULL;
    fz_alloc fa;
    mdc_allocator a = fz_alloc_make(&fa, -1, 0);
    mdc_mesh_params mp;
    mdc_write_params wp;
    mdc_mesh *m = NULL;
    uint32_t *labels = NULL;
    size_t nf;
    int beyond_float = 0; /* a used coordinate that no float holds */

    memset(&fm, 0, sizeof fm);
    if (kind & 1) {
        const mdc_shape *sh = fz_shape(g_shapes, sizeof g_shapes / sizeof g_shapes[0], FZ_PICK(&b, fz_fast_shapes),
                                       (kind & 2) ? 300 : 100);
        if (!sh || !fz_mesh_from_shape(sh, &fm)) return 0;
        fz_mesh_perturb(&b, &fm);
    } else {
        soup = fz_soup_view(&b, &fm);
    }
    MDC_MESH_PARAMS_INIT(&mp);
    mp.allocator = &a;
    mp.cleanup = flags & 1;
    if (fm.nf == 0) goto done;
    if (mdc_mesh_create(fm.pos, MDC_FLOAT64, fm.nv, 0, fm.tri, fm.nf, &mp, &m, NULL) != MDC_OK) goto done;
    nf = mdc_mesh_triangle_count(m);
    {
        const double *pos = mdc_mesh_positions(m);
        const uint32_t *tri = mdc_mesh_triangles(m);
        for (size_t i = 0; i < 3 * nf; ++i)
            for (int k = 0; k < 3; ++k) beyond_float |= fabs(pos[3 * (size_t)tri[i] + k]) >= 0x1.ffffffp127;
    }

    if (lmode % 4) {
        labels = (uint32_t *)malloc((nf ? nf : 1) * sizeof(uint32_t));
        FZ_CHECK(labels != NULL);
        for (size_t f = 0; f < nf; ++f) {
            switch (lmode % 4) {
            case 1: labels[f] = fz_u8(&b) % 4; break;
            case 2: labels[f] = fz_u8(&b) == 0 ? MDC_MESH_NONE : fz_u8(&b); break;
            default: labels[f] = fz_u32(&b); break;
            }
        }
    }
    MDC_WRITE_PARAMS_INIT(&wp);
    wp.groups = (flags >> 1) & 1;
    wp.precision = FZ_PICK(&b, precisions);

    for (size_t i = 0; i < sizeof formats / sizeof formats[0]; ++i) {
        const mdc_format f = formats[i];
        const int prec = wp.precision <= 0 ? 9 : wp.precision > 17 ? 17 : wp.precision;
        fz_sink sk;
        mdc_diag d;
        mdc_status st;
        memset(&sk, 0, sizeof sk);
        sk.fail_at = -1;
        /* only the formats the flags select, the first always */
        if (i && !((flags >> 2) & (1u << (i % 6)))) continue;
        st = mdc_mesh_write(m, f, labels, &wp, fz_sink_write, &sk, &d);
        fz_check_diag(&d, st);
        if ((f == MDC_FORMAT_STL || f == MDC_FORMAT_STL_BINARY) && beyond_float) {
            /* binary STL cannot hold the mesh: refused, nothing written */
            FZ_CHECK(st == MDC_ERROR_INVALID_ARGUMENT && sk.size == 0);
            free(sk.data);
            continue;
        }
        FZ_CHECK(st == MDC_OK);
        check_round_trip(m, f, labels, wp.groups, prec, &sk);
        if (lmode & 0x80) {
            /* a sink that refuses one write */
            fz_sink bad;
            memset(&bad, 0, sizeof bad);
            bad.fail_at = sk.calls ? (long)(fz_u8(&b) % sk.calls) : 0;
            FZ_CHECK(mdc_mesh_write(m, f, labels, &wp, fz_sink_write, &bad, &d) == MDC_ERROR_IO);
            fz_check_diag(&d, MDC_ERROR_IO);
            free(bad.data);
        }
        if (lmode & 0x40) {
            /* one allocation of the writer refused */
            fz_sink other;
            const long before = fa.count, live = fa.live;
            memset(&other, 0, sizeof other);
            other.fail_at = -1;
            fa.fail_at = before + fz_u8(&b) % 3;
            st = mdc_mesh_write(m, f, labels, &wp, fz_sink_write, &other, &d);
            fz_check_diag(&d, st);
            FZ_CHECK(st == MDC_OK || st == MDC_ERROR_OUT_OF_MEMORY);
            if (st == MDC_OK) FZ_CHECK(other.size == sk.size && memcmp(other.data, sk.data, sk.size) == 0);
            else FZ_CHECK(fa.failed);
            FZ_CHECK(fa.live == live);
            fa.fail_at = -1;
            fa.failed = 0;
            free(other.data);
        }
        free(sk.data);
    }
    for (int f = MDC_FORMAT_GLB; f <= MDC_FORMAT_GLTF; ++f) {
        fz_sink sk, again;
        mdc_diag d;
        mdc_status st;
        memset(&sk, 0, sizeof sk);
        memset(&again, 0, sizeof again);
        sk.fail_at = again.fail_at = -1;
        wp.up_axis = (int)(flags >> 6) % 3;
        st = mdc_mesh_write(m, (mdc_format)f, labels, &wp, fz_sink_write, &sk, &d);
        fz_check_diag(&d, st);
        if (beyond_float) {
            FZ_CHECK(st == MDC_ERROR_INVALID_ARGUMENT && sk.size == 0);
            free(sk.data);
            continue;
        }
        FZ_CHECK(st == MDC_OK);
        if (f == MDC_FORMAT_GLB) {
            const unsigned char *g = sk.data;
            uint32_t jl;
            FZ_CHECK(sk.size >= 20 && memcmp(g, "glTF", 4) == 0);
            FZ_CHECK((uint32_t)(g[8] | g[9] << 8 | g[10] << 16 | (uint32_t)g[11] << 24) == sk.size);
            jl = (uint32_t)(g[12] | g[13] << 8 | g[14] << 16 | (uint32_t)g[15] << 24);
            FZ_CHECK(jl % 4 == 0 && 20 + (size_t)jl <= sk.size && memcmp(g + 16, "JSON", 4) == 0);
            if (20 + (size_t)jl < sk.size) {
                const unsigned char *c = g + 20 + jl;
                FZ_CHECK(sk.size - 20 - jl >= 8 && memcmp(c + 4, "BIN", 4) == 0);
                FZ_CHECK((size_t)(c[0] | c[1] << 8 | c[2] << 16 | (uint32_t)c[3] << 24) + 28 + jl == sk.size);
            }
        } else {
            FZ_CHECK(sk.size > 2 && sk.data[0] == '{' && sk.data[sk.size - 2] == '}' && sk.data[sk.size - 1] == '\n');
        }
        FZ_CHECK(mdc_mesh_write(m, (mdc_format)f, labels, &wp, fz_sink_write, &again, &d) == MDC_OK);
        FZ_CHECK(again.size == sk.size && memcmp(again.data, sk.data, sk.size) == 0);
        free(again.data);
        if (lmode & 0x80) {
            fz_sink bad;
            memset(&bad, 0, sizeof bad);
            bad.fail_at = sk.calls ? (long)(fz_u8(&b) % sk.calls) : 0;
            FZ_CHECK(mdc_mesh_write(m, (mdc_format)f, labels, &wp, fz_sink_write, &bad, &d) == MDC_ERROR_IO);
            free(bad.data);
        }
        if (lmode & 0x40) {
            fz_sink other;
            const long before = fa.count, live = fa.live;
            memset(&other, 0, sizeof other);
            other.fail_at = -1;
            fa.fail_at = before + fz_u8(&b) % 8;
            st = mdc_mesh_write(m, (mdc_format)f, labels, &wp, fz_sink_write, &other, &d);
            fz_check_diag(&d, st);
            FZ_CHECK(st == MDC_OK || st == MDC_ERROR_OUT_OF_MEMORY);
            if (st == MDC_OK) FZ_CHECK(other.size == sk.size && memcmp(other.data, sk.data, sk.size) == 0);
            else FZ_CHECK(fa.failed && other.size == 0);
            FZ_CHECK(fa.live == live);
            fa.fail_at = -1;
            fa.failed = 0;
            free(other.data);
        }
        free(sk.data);
    }
    mdc_mesh_free(m);
    FZ_CHECK(fa.live == 0);
done:
    free(labels);
    if (soup) free(soup);
    else fz_mesh_free(&fm);
    return 0;
}
