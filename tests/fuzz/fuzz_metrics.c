/* Fuzz target: the segmentation metrics, mdc_seg_compare and
 * mdc_seg_compare_many, on a small mesh (a changed synthetic shape or a
 * raw soup) with two labelings from the bytes (few labels, any uint32, the
 * shape's own parts with noise, one label). Checks what docs/metrics.md
 * promises: errors in [0, 1] (cut discrepancy >= 0), NaN only where
 * documented, 0 for identical labelings, results unchanged bit for bit
 * when labels are renamed, Rand index and cut discrepancy exactly
 * symmetric and Rm and Rf exchanged exactly when test and ref are, the
 * many-reference form equal bit for bit to single comparisons, and clean
 * failure with one allocation refused. */
#include "fuzz_common.h"

static fz_shape_cache g_shapes[16]; /* test-process cache, not library state */

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0 || (isnan(a) && isnan(b)); }

static int same_metrics(const mdc_seg_metrics *a, const mdc_seg_metrics *b)
{
    return same_bits(a->rand_index, b->rand_index) && same_bits(a->hamming, b->hamming) &&
           same_bits(a->hamming_rm, b->hamming_rm) && same_bits(a->hamming_rf, b->hamming_rf) &&
           same_bits(a->cut_discrepancy, b->cut_discrepancy) && same_bits(a->gce, b->gce) &&
           same_bits(a->lce, b->lce) && a->test_segments == b->test_segments &&
           a->ref_segments == b->ref_segments;
}

static void print_metrics(const char *what, const mdc_seg_metrics *r)
{
    fprintf(stderr, "%s: ri %.17g hd %.17g rm %.17g rf %.17g cd %.17g gce %.17g lce %.17g segs %u %u\n", what,
            r->rand_index, r->hamming, r->hamming_rm, r->hamming_rf, r->cut_discrepancy, r->gce, r->lce,
            (unsigned)r->test_segments, (unsigned)r->ref_segments);
}

static void check_range(const mdc_seg_metrics *r)
{
    const double one = 1.0 + 1e-12;
    FZ_CHECK(r->rand_index >= 0.0 && r->rand_index <= one);
    FZ_CHECK(r->gce >= 0.0 && r->gce <= one);
    FZ_CHECK(r->lce >= 0.0 && r->lce <= one && r->lce <= r->gce + 1e-12);
    /* NaN when the total area is zero or overflows */
    if (!isnan(r->hamming)) {
        FZ_CHECK(r->hamming_rm >= 0.0 && r->hamming_rm <= one);
        FZ_CHECK(r->hamming_rf >= 0.0 && r->hamming_rf <= one);
        FZ_CHECK(r->hamming >= 0.0 && r->hamming <= one);
    }
    FZ_CHECK(isnan(r->cut_discrepancy) || r->cut_discrepancy >= 0.0);
    FZ_CHECK(r->test_segments >= 1 && r->ref_segments >= 1);
}

/* A bijection of uint32: relabelling keeps which faces share a label. */
static uint32_t rename_label(uint32_t x, uint32_t key) { return (x ^ key) * 0x9e3779b1u; }

static mdc_status compare(const mdc_mesh *m, const uint32_t *t, const uint32_t *r, mdc_seg_metrics *out)
{
    mdc_diag d;
    mdc_status st;
    out->struct_size = sizeof *out;
    st = mdc_seg_compare(m, t, r, out, &d);
    fz_check_diag(&d, st);
    return st;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_bytes b = {data, size};
    const uint8_t kind = fz_u8(&b), flags = fz_u8(&b);
    const uint8_t mode_t = fz_u8(&b), mode_r = fz_u8(&b);
    const uint32_t key = fz_u32(&b);
    fz_mesh fm;
    fz_soup *soup = NULL;
    fz_alloc fa;
    mdc_allocator a = fz_alloc_make(&fa, -1, 0);
    mdc_mesh_params mp;
    mdc_mesh *m = NULL;
    uint32_t *lab[4] = {NULL, NULL, NULL, NULL}; /* test, ref, renamed test, renamed ref */
    size_t inf, nf;
    mdc_seg_metrics r, r2;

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
    inf = mdc_mesh_input_face_count(m);
    nf = mdc_mesh_triangle_count(m);

    for (int k = 0; k < 2; ++k) {
        const uint8_t mode = k ? mode_r : mode_t;
        const uint32_t few = 1 + mode / 8 % 8;
        lab[k] = (uint32_t *)malloc(inf * sizeof(uint32_t));
        lab[k + 2] = (uint32_t *)malloc(inf * sizeof(uint32_t));
        FZ_CHECK(lab[k] && lab[k + 2]);
        for (size_t f = 0; f < inf; ++f) {
            switch (mode % 5) {
            case 0: lab[k][f] = fz_u8(&b) % few; break;
            case 1: lab[k][f] = fz_u32(&b); break;
            case 2: /* the shape's parts, some faces changed */
                lab[k][f] = fm.labels ? fm.labels[f] : 0;
                if (fz_u8(&b) < 16) lab[k][f] = fz_u8(&b) % few;
                break;
            case 3: lab[k][f] = 7; break;
            default: lab[k][f] = (uint32_t)f; break; /* one segment per face */
            }
            lab[k + 2][f] = rename_label(lab[k][f], key + (uint32_t)k);
        }
    }
    if (flags & 2) {
        /* identical labelings */
        memcpy(lab[1], lab[0], inf * sizeof(uint32_t));
        for (size_t f = 0; f < inf; ++f) lab[3][f] = rename_label(lab[1][f], key + 1);
    }

    if (compare(m, lab[0], lab[1], &r) != MDC_OK) {
        FZ_CHECK(nf == 0);
        goto done;
    }
    FZ_CHECK(nf > 0);
    check_range(&r);
    FZ_CHECK(r.test_segments <= nf && r.ref_segments <= nf);
    if (flags & 2) {
        FZ_CHECK(r.rand_index == 0.0 && r.gce == 0.0 && r.lce == 0.0);
        FZ_CHECK(isnan(r.hamming) || (r.hamming == 0.0 && r.hamming_rm == 0.0 && r.hamming_rf == 0.0));
        FZ_CHECK(isnan(r.cut_discrepancy) || r.cut_discrepancy == 0.0);
    }
    /* renaming either side changes nothing */
    FZ_CHECK(compare(m, lab[2], lab[3], &r2) == MDC_OK);
    if (!same_metrics(&r, &r2)) {
        print_metrics("labels ", &r);
        print_metrics("renamed", &r2);
    }
    FZ_CHECK(same_metrics(&r, &r2));
    /* exchanging test and ref */
    FZ_CHECK(compare(m, lab[1], lab[0], &r2) == MDC_OK);
    FZ_CHECK(same_bits(r.rand_index, r2.rand_index) && same_bits(r.cut_discrepancy, r2.cut_discrepancy));
    FZ_CHECK(same_bits(r.hamming_rm, r2.hamming_rf) && same_bits(r.hamming_rf, r2.hamming_rm));
    FZ_CHECK(r.test_segments == r2.ref_segments && r.ref_segments == r2.test_segments);
    FZ_CHECK(fabs(r.gce - r2.gce) <= 1e-12 && fabs(r.lce - r2.lce) <= 1e-12);
    {
        /* several references: each bit for bit a single comparison */
        const uint32_t *refs[3] = {lab[1], lab[0], lab[3]};
        mdc_seg_metrics per[3], mean, single;
        mdc_diag d;
        for (int k = 0; k < 3; ++k) per[k].struct_size = sizeof per[k];
        mean.struct_size = sizeof mean;
        FZ_CHECK(mdc_seg_compare_many(m, lab[0], refs, 3, per, &mean, &d) == MDC_OK);
        for (int k = 0; k < 3; ++k) {
            FZ_CHECK(compare(m, lab[0], refs[k], &single) == MDC_OK);
            FZ_CHECK(same_metrics(&per[k], &single));
        }
        check_range(&mean);
        FZ_CHECK(same_metrics(&per[0], &per[2])); /* the renamed ref */
        FZ_CHECK(per[1].rand_index == 0.0); /* the test against itself */
    }
    if (flags & 4) {
        /* one allocation refused: out of memory, nothing written, no leak */
        const long before = fa.count, live = fa.live;
        mdc_seg_metrics untouched;
        mdc_status st;
        memset(&untouched, 0xab, sizeof untouched);
        untouched.struct_size = sizeof untouched;
        r2 = untouched;
        fa.fail_at = before + fz_u8(&b) % 8;
        st = mdc_seg_compare(m, lab[0], lab[1], &r2, NULL);
        FZ_CHECK(st == MDC_OK || st == MDC_ERROR_OUT_OF_MEMORY);
        if (st == MDC_OK) FZ_CHECK(same_metrics(&r, &r2));
        else FZ_CHECK(fa.failed && memcmp(&r2, &untouched, sizeof r2) == 0);
        FZ_CHECK(fa.live == live);
        fa.fail_at = -1;
    }
done:
    for (int k = 0; k < 4; ++k) free(lab[k]);
    mdc_mesh_free(m);
    FZ_CHECK(fa.live == 0);
    if (soup) free(soup);
    else fz_mesh_free(&fm);
    return 0;
}
