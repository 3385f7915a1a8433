/* Fuzz target: mdc_mesh_read_memory with MDC_FORMAT_AUTO, the path an
 * application takes for bytes of unknown kind. What it reads must be what
 * the sniffed format's reader reads (the same status, the same mesh), and
 * bytes that sniff as nothing must fail with MDC_ERROR_UNKNOWN_FORMAT. */
#include "fuzz_read.h"

static int same_mesh(const mdc_mesh *a, const mdc_mesh *b)
{
    const size_t nv = mdc_mesh_vertex_count(a), nf = mdc_mesh_triangle_count(a);
    return nv == mdc_mesh_vertex_count(b) && nf == mdc_mesh_triangle_count(b) &&
           mdc_mesh_input_face_count(a) == mdc_mesh_input_face_count(b) &&
           memcmp(mdc_mesh_positions(a), mdc_mesh_positions(b), 3 * nv * sizeof(double)) == 0 &&
           memcmp(mdc_mesh_triangles(a), mdc_mesh_triangles(b), 3 * nf * sizeof(uint32_t)) == 0 &&
           mdc_mesh_source_format(a) == mdc_mesh_source_format(b);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const mdc_format sniffed = mdc_format_sniff(data, size);
    fz_alloc fa;
    mdc_allocator a = fz_alloc_make(&fa, -1, 64 * size + ((size_t)1 << 20));
    mdc_mesh_params p;
    mdc_mesh *m = NULL, *m2 = NULL;
    mdc_diag d;
    mdc_status st, st2;

    fa.why = "64 bytes per input byte plus 1 MiB";
    MDC_MESH_PARAMS_INIT(&p);
    p.allocator = &a;
    FZ_CHECK(sniffed >= MDC_FORMAT_AUTO && sniffed <= MDC_FORMAT_STL_BINARY);
    {
        /* the same verdict on a copy of exactly `size` bytes, where ASan
         * sees any read past the end */
        uint8_t *copy = (uint8_t *)malloc(size ? size : 1);
        FZ_CHECK(copy != NULL);
        if (size) memcpy(copy, data, size);
        FZ_CHECK(mdc_format_sniff(copy, size) == sniffed);
        free(copy);
    }
    st = mdc_mesh_read_memory(data, size, MDC_FORMAT_AUTO, &p, &m, &d);
    fz_check_diag(&d, st);
    FZ_CHECK(st != MDC_ERROR_OUT_OF_MEMORY);
    if (sniffed == MDC_FORMAT_AUTO) {
        FZ_CHECK(st == MDC_ERROR_UNKNOWN_FORMAT && m == NULL);
    } else {
        st2 = mdc_mesh_read_memory(data, size, sniffed, &p, &m2, NULL);
        FZ_CHECK(st2 == st);
        if (st == MDC_OK) {
            fz_check_mesh(m, 1);
            FZ_CHECK(fz_format_fits(sniffed, mdc_mesh_source_format(m)));
            FZ_CHECK(same_mesh(m, m2));
        } else {
            FZ_CHECK(m == NULL && m2 == NULL);
        }
    }
    mdc_mesh_free(m);
    mdc_mesh_free(m2);
    FZ_CHECK(fa.live == 0);
    return 0;
}
