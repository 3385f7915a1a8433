/* Fuzz target: mdc_mesh_create with every argument taken from the bytes:
 * float or double coordinates (any bit pattern), strides (packed, padded,
 * unaligned, too small), vertex and triangle counts, indices in and out of
 * range, cleanup on and off, weld tolerances valid and not, limits, and
 * sometimes one allocation refused. A success must satisfy the mesh
 * invariants (fz_check_mesh) and agree with the input; a failure must
 * leave *out alone, say why, and leak nothing.
 *
 * Layout: a 16-byte header, then the coordinate bytes, then the indices
 * (16 bits each). */
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const double tolerances[] = {0.0, 1e-16, 1e-12, 1e-7, 1e-4, 0.01, 0.5, 1.0, -1e-7, 2.0, NAN};
    fz_bytes b = {data, size};
    const uint8_t flags = fz_u8(&b);
    const mdc_scalar_type type = (flags & 1) ? MDC_FLOAT32 : MDC_FLOAT64;
    const size_t es = type == MDC_FLOAT32 ? sizeof(float) : sizeof(double);
    const uint8_t pad = fz_u8(&b);
    /* 0 (packed), a padded stride, one too small, or an odd one */
    const size_t stride = (pad & 0xc0) == 0 ? 0 : (pad & 0xc0) == 0x40 ? 3 * es - 1 : 3 * es + (pad & 0x3f);
    const size_t nv = fz_u8(&b) | (size_t)(fz_u8(&b) & 0x3) << 8; /* 0 .. 1023 */
    const size_t nf = fz_u8(&b) | (size_t)(fz_u8(&b) & 0x7) << 8; /* 0 .. 2047 */
    const double tol = FZ_PICK(&b, tolerances);
    const uint8_t limits = fz_u8(&b);
    const long fail_at = (flags & 0x30) == 0x30 ? (long)fz_u16(&b) % 64 : -1;
    const size_t sp = stride ? stride : 3 * es;
    const size_t pos_bytes = nv ? (nv - 1) * sp + 3 * es : 0;
    unsigned char *pos;
    uint32_t *idx;
    fz_alloc fa;
    mdc_allocator a = fz_alloc_make(&fa, fail_at, 0);
    mdc_mesh_params p;
    mdc_mesh *m = (mdc_mesh *)&fa;
    mdc_diag d;
    mdc_status st;
    int any_bad_index = 0, any_nonfinite = 0;

    b.p = data + (size < 16 ? size : 16);
    b.n = size < 16 ? 0 : size - 16;
    /* exactly-sized heap copies, so that ASan sees any read past them */
    pos = (unsigned char *)malloc(pos_bytes ? pos_bytes : 1);
    idx = (uint32_t *)malloc(nf ? 3 * nf * sizeof(uint32_t) : 1);
    FZ_CHECK(pos && idx);
    for (size_t i = 0; i < pos_bytes; ++i) pos[i] = fz_u8(&b);
    if (flags & 2) {
        /* small integer coordinates: coincident vertices, zero areas */
        for (size_t v = 0; v < nv; ++v)
            for (int k = 0; k < 3; ++k) {
                unsigned char *at = pos + v * sp + (size_t)k * es;
                int q = at[0] % 5;
                if (type == MDC_FLOAT32) {
                    float x = (float)q;
                    memcpy(at, &x, sizeof x);
                } else {
                    double x = q;
                    memcpy(at, &x, sizeof x);
                }
            }
    }
    for (size_t i = 0; i < 3 * nf; ++i) {
        uint32_t v = fz_u16(&b);
        idx[i] = (flags & 4) || nv == 0 ? v : v % (uint32_t)nv;
        if (idx[i] >= nv) any_bad_index = 1;
    }
    for (size_t v = 0; v < nv; ++v)
        for (int k = 0; k < 3; ++k) {
            const unsigned char *at = pos + v * sp + (size_t)k * es;
            double x;
            if (type == MDC_FLOAT32) {
                float f;
                memcpy(&f, at, sizeof f);
                x = f;
            } else {
                memcpy(&x, at, sizeof x);
            }
            if (!isfinite(x)) any_nonfinite = 1;
        }

    MDC_MESH_PARAMS_INIT(&p);
    p.allocator = &a;
    p.cleanup = (flags >> 3) & 1;
    p.weld_tolerance = tol;
    if (limits & 1) p.max_vertices = limits >> 1;
    if (limits & 2) p.max_faces = limits >> 2;

    st = mdc_mesh_create(nv ? pos : NULL, type, nv, stride, idx, nf, &p, &m, &d);
    fz_check_diag(&d, st);
    fz_check_oom(&fa, st);
    if (fail_at < 0) FZ_CHECK(st != MDC_ERROR_OUT_OF_MEMORY);
    if (st == MDC_OK) {
        const uint32_t *vm = mdc_mesh_vertex_map(m), *tri = mdc_mesh_triangles(m);
        const uint32_t *ifm = mdc_mesh_input_face_map(m);
        const double *mp = mdc_mesh_positions(m);
        FZ_CHECK(nf > 0 && !any_bad_index && !any_nonfinite && sp >= 3 * es);
        FZ_CHECK((limits & 1) == 0 || nv <= (size_t)(limits >> 1));
        FZ_CHECK((limits & 2) == 0 || nf <= (size_t)(limits >> 2));
        FZ_CHECK(tol >= 0.0 && tol <= 1.0);
        FZ_CHECK(mdc_mesh_input_vertex_count(m) == nv && mdc_mesh_input_face_count(m) == nf);
        fz_check_mesh(m, p.cleanup);
        /* without cleanup, and with weld tolerance 0 (only the same
         * position welds), every vertex keeps its coordinates exactly */
        for (size_t v = 0; v < nv; ++v) {
            double x[3];
            for (int k = 0; k < 3; ++k) {
                const unsigned char *at = pos + v * sp + (size_t)k * es;
                if (type == MDC_FLOAT32) {
                    float f;
                    memcpy(&f, at, sizeof f);
                    x[k] = f;
                } else {
                    memcpy(&x[k], at, sizeof(double));
                }
            }
            if (vm[v] == MDC_MESH_NONE) continue;
            if (!p.cleanup || tol < 1e-15)
                for (int k = 0; k < 3; ++k) FZ_CHECK(mp[3 * vm[v] + k] == x[k]);
        }
        /* without cleanup nothing changes */
        if (!p.cleanup) {
            FZ_CHECK(memcmp(tri, idx, 3 * nf * sizeof(uint32_t)) == 0);
            for (size_t f = 0; f < nf; ++f) FZ_CHECK(ifm[f] == f);
        } else {
            /* each kept triangle is an input triangle through the vertex map */
            const uint32_t *fm = mdc_mesh_face_map(m);
            for (size_t t = 0; t < mdc_mesh_triangle_count(m); ++t)
                for (int k = 0; k < 3; ++k) FZ_CHECK(tri[3 * t + k] == vm[idx[3 * fm[t] + k]]);
        }
        mdc_mesh_free(m);
    } else {
        FZ_CHECK(m == (mdc_mesh *)&fa);
        if (nf == 0) FZ_CHECK(st == MDC_ERROR_EMPTY_MESH || st == MDC_ERROR_INVALID_ARGUMENT);
        if (stride && stride < 3 * es) FZ_CHECK(st == MDC_ERROR_INVALID_ARGUMENT);
        if (!(tol >= 0.0 && tol <= 1.0)) FZ_CHECK(st == MDC_ERROR_INVALID_ARGUMENT);
        if (st == MDC_ERROR_INDEX_OUT_OF_RANGE) {
            FZ_CHECK(any_bad_index && d.face < nf);
            FZ_CHECK(idx[3 * d.face] >= nv || idx[3 * d.face + 1] >= nv || idx[3 * d.face + 2] >= nv);
        }
        if (st == MDC_ERROR_NON_FINITE) FZ_CHECK(any_nonfinite);
        if (st == MDC_ERROR_LIMIT_EXCEEDED) FZ_CHECK(limits & 3);
        if (st == MDC_ERROR_OUT_OF_MEMORY) FZ_CHECK(fail_at >= 0);
        /* nothing else may go wrong with good arguments */
        if (!any_bad_index && !any_nonfinite && nf > 0 && !(limits & 3) && tol >= 0.0 && tol <= 1.0 &&
            sp >= 3 * es)
            FZ_CHECK(st == MDC_ERROR_OUT_OF_MEMORY);
    }
    FZ_CHECK(fa.live == 0);
    free(pos);
    free(idx);
    return 0;
}
