/* Fuzz target: collision queries (collide.h) between two small meshes made
 * from the bytes, with every bounding-volume kind, top-down or with top
 * levels from a decomposition, leaf sizes 1 to 4, and transforms that are
 * rotations made from the bytes or twelve arbitrary numbers (NaN, infinity,
 * scales, shears, mirrors). A query that succeeds must give exactly the
 * pairs the brute-force test of every triangle pair gives (first contact:
 * one of them, or none); a failure must have a status and a message.
 * Sometimes one allocation of the build is refused.
 *
 * Layout: one flag byte, two soups (fuzz_common.h), then the transforms. */
#include "fuzz_common.h"

#include "collide/bvh.h"
#include "meshdecomp/collide.h"

#define MAX_TRIS 48

static int cmp_contact(const void *x, const void *y)
{
    const mdc_bvh_contact *a = (const mdc_bvh_contact *)x, *b = (const mdc_bvh_contact *)y;
    if (a->tri_a != b->tri_a) return a->tri_a < b->tri_a ? -1 : 1;
    if (a->tri_b != b->tri_b) return a->tri_b < b->tri_b ? -1 : 1;
    return 0;
}

static void read_xform(fz_bytes *b, double x[12])
{
    uint8_t how = fz_u8(b);
    if (how % 8 == 7) {
        /* anything at all */
        for (int i = 0; i < 12; ++i) x[i] = fz_u8(b) % 4 ? ((int)fz_u16(b) - 32768) / 8192.0 : fz_special(b);
        return;
    }
    {
        /* a rotation from a quaternion, and a translation */
        double q[4], n = 0.0;
        for (int i = 0; i < 4; ++i) {
            q[i] = ((int)fz_u16(b) - 32768) / 32768.0;
            n += q[i] * q[i];
        }
        if (n < 1e-6) q[0] = 1.0, q[1] = q[2] = q[3] = 0.0, n = 1.0;
        n = sqrt(n);
        for (int i = 0; i < 4; ++i) q[i] /= n;
        x[0] = 1 - 2 * (q[2] * q[2] + q[3] * q[3]), x[1] = 2 * (q[1] * q[2] - q[3] * q[0]),
        x[2] = 2 * (q[1] * q[3] + q[2] * q[0]);
        x[4] = 2 * (q[1] * q[2] + q[3] * q[0]), x[5] = 1 - 2 * (q[1] * q[1] + q[3] * q[3]),
        x[6] = 2 * (q[2] * q[3] - q[1] * q[0]);
        x[8] = 2 * (q[1] * q[3] - q[2] * q[0]), x[9] = 2 * (q[2] * q[3] + q[1] * q[0]),
        x[10] = 1 - 2 * (q[1] * q[1] + q[2] * q[2]);
        for (int i = 0; i < 3; ++i) x[4 * i + 3] = ((int)fz_u16(b) - 32768) / 4096.0;
        if (how & 8) x[3] = x[7] = x[11] = 0.0;
    }
}

static size_t brute(const mdc_mesh *ma, const double xa[12], const mdc_mesh *mb, const double xb[12],
                    mdc_bvh_contact *out)
{
    double R[9], T[3];
    const double *pa = mdc_mesh_positions(ma), *pb = mdc_mesh_positions(mb);
    const uint32_t *ta = mdc_mesh_triangles(ma), *tb = mdc_mesh_triangles(mb);
    size_t na = mdc_mesh_triangle_count(ma), nb = mdc_mesh_triangle_count(mb), n = 0;
    mdc__relative_xform(xa, xb, R, T);
    for (size_t j = 0; j < nb; ++j) {
        double q[9];
        for (int k = 0; k < 3; ++k) mdc__xform_point(R, T, pb + 3 * (size_t)tb[3 * j + k], q + 3 * k);
        for (size_t i = 0; i < na; ++i)
            if (mdc__tri_tri(pa + 3 * (size_t)ta[3 * i], pa + 3 * (size_t)ta[3 * i + 1], pa + 3 * (size_t)ta[3 * i + 2],
                             q, q + 3, q + 6)) {
                out[n].tri_a = (uint32_t)i;
                out[n].tri_b = (uint32_t)j;
                n++;
            }
    }
    qsort(out, n, sizeof *out, cmp_contact);
    return n;
}

static mdc_mesh *make_mesh(fz_bytes *b, int cleanup)
{
    fz_soup *s = (fz_soup *)malloc(sizeof *s);
    mdc_mesh_params mp;
    mdc_mesh *m = NULL;
    FZ_CHECK(s != NULL);
    fz_soup_from_bytes(b, s, 0);
    if (s->nf > MAX_TRIS) s->nf = MAX_TRIS;
    MDC_MESH_PARAMS_INIT(&mp);
    mp.cleanup = cleanup;
    if (mdc_mesh_create(s->pos, MDC_FLOAT64, s->nv, 0, s->tri, s->nf, &mp, &m, NULL) != MDC_OK) m = NULL;
    free(s);
    return m;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const mdc_bv_kind kinds[3] = {MDC_BV_OBB, MDC_BV_KDOP18, MDC_BV_AABB};
    fz_bytes b = {data, size};
    const uint8_t flags = fz_u8(&b);
    const mdc_bv_kind kind = kinds[(flags & 3) % 3];
    const int guided = (flags & 4) != 0, cleanup = (flags & 8) != 0;
    const uint32_t leaf = 1 + ((flags >> 4) & 3);
    const long fail_at = (flags & 0x40) ? (long)(fz_u8(&b) % 32) : -1;
    mdc_mesh *ma = make_mesh(&b, cleanup), *mb = make_mesh(&b, cleanup);
    mdc_decomp *da = NULL, *db = NULL;
    mdc_bvh *ha = NULL, *hb = NULL;
    mdc_bvh_params p;
    mdc_bvh_result *res = NULL;
    mdc_bvh_contact want[MAX_TRIS * MAX_TRIS], *got;
    fz_alloc fa;
    mdc_allocator al = fz_alloc_make(&fa, fail_at, 0);
    mdc_diag d;
    mdc_status st;
    double xa[12], xb[12];
    size_t nw, ng;
    const mdc_bvh_contact *c;

    if (!ma || !mb || mdc_mesh_triangle_count(ma) == 0 || mdc_mesh_triangle_count(mb) == 0) goto done;
    read_xform(&b, xa);
    read_xform(&b, xb);
    if (guided) {
        if (mdc_decompose(ma, NULL, &da, NULL) != MDC_OK || mdc_decompose(mb, NULL, &db, NULL) != MDC_OK) goto done;
    }
    MDC_BVH_PARAMS_INIT(&p);
    p.kind = kind;
    p.top = guided ? MDC_BVH_COMPONENTS : MDC_BVH_TOP_DOWN;
    p.leaf_size = leaf;
    p.allocator = &al;
    ha = (mdc_bvh *)&fa;
    st = mdc_bvh_build(ma, da, &p, &ha, &d);
    fz_check_diag(&d, st);
    fz_check_oom(&fa, st);
    if (st != MDC_OK) {
        FZ_CHECK(ha == (mdc_bvh *)&fa);
        FZ_CHECK(st == MDC_ERROR_OUT_OF_MEMORY || st == MDC_ERROR_UNSUPPORTED);
        FZ_CHECK(fa.live == 0);
        ha = NULL;
        goto done;
    }
    p.allocator = NULL;
    st = mdc_bvh_build(mb, db, &p, &hb, &d);
    fz_check_diag(&d, st);
    if (st != MDC_OK) {
        FZ_CHECK(st == MDC_ERROR_UNSUPPORTED);
        goto done;
    }
    FZ_CHECK(mdc_bvh_result_create(NULL, &res) == MDC_OK);
    st = mdc_bvh_collide(ha, xa, hb, xb, MDC_COLLIDE_ALL, res, &d);
    fz_check_diag(&d, st);
    if (st != MDC_OK) {
        FZ_CHECK(st == MDC_ERROR_NON_FINITE || st == MDC_ERROR_INVALID_ARGUMENT || st == MDC_ERROR_UNSUPPORTED);
        mdc_bvh_result_contacts(res, &ng);
        FZ_CHECK(ng == 0);
        goto done;
    }
    nw = brute(ma, xa, mb, xb, want);
    c = mdc_bvh_result_contacts(res, &ng);
    if (ng != nw) fprintf(stderr, "all contacts: %zu, brute force %zu (kind %d)\n", ng, nw, (int)kind);
    FZ_CHECK(ng == nw);
    if (ng) {
        got = (mdc_bvh_contact *)malloc(ng * sizeof *got);
        FZ_CHECK(got != NULL);
        memcpy(got, c, ng * sizeof *got);
        qsort(got, ng, sizeof *got, cmp_contact);
        FZ_CHECK(memcmp(got, want, ng * sizeof *got) == 0);
        free(got);
    }
    FZ_CHECK(mdc_bvh_collide(ha, xa, hb, xb, MDC_COLLIDE_FIRST, res, &d) == MDC_OK);
    c = mdc_bvh_result_contacts(res, &ng);
    FZ_CHECK(ng == (nw ? 1u : 0u));
    if (ng) FZ_CHECK(bsearch(c, want, nw, sizeof *want, cmp_contact) != NULL);

done:
    mdc_bvh_result_free(res);
    mdc_bvh_free(ha);
    FZ_CHECK(fa.live == 0);
    mdc_bvh_free(hb);
    mdc_decomp_free(da);
    mdc_decomp_free(db);
    mdc_mesh_free(ma);
    mdc_mesh_free(mb);
    return 0;
}
