/* A program that uses libmeshdecomp the way an application would: only the
 * installed header and library. It builds a small dumbbell-like mesh (two
 * tetrahedra joined by an edge-sharing strip would be too small to cut, so
 * it only checks that the pipeline runs), decomposes it and prints the
 * component count. Exit status 0 on success. */
#include <meshdecomp/collide.h>
#include <meshdecomp/meshdecomp.h>

#include <stdio.h>

int main(void)
{
    static const double v[8 * 3] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    static const uint32_t t[12 * 3] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                       1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
    mdc_mesh *m = NULL;
    mdc_decomp *d = NULL;
    mdc_diag diag;
    mdc_status s;
    if (mdc_version_number() != MDC_VERSION_NUMBER) {
        fprintf(stderr, "header %d and library %u disagree\n", MDC_VERSION_NUMBER, mdc_version_number());
        return 1;
    }
    s = mdc_mesh_create(v, MDC_FLOAT64, 8, 0, t, 12, NULL, &m, &diag);
    if (s != MDC_OK) {
        fprintf(stderr, "mesh: %s\n", diag.message);
        return 1;
    }
    s = mdc_decompose(m, NULL, &d, &diag);
    if (s != MDC_OK) {
        fprintf(stderr, "decompose: %s\n", diag.message);
        mdc_mesh_free(m);
        return 1;
    }
    printf("libmeshdecomp %s: %zu component(s), %s\n", mdc_version_string(),
           mdc_decomp_component_count(d), mdc_status_string(MDC_OK));
    if (mdc_decomp_component_count(d) < 1 || mdc_decomp_face_labels(d) == NULL) return 1;
    {
        /* collide.h: the cube touches itself */
        static const double at[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
        mdc_bvh *h = NULL;
        mdc_bvh_result *r = NULL;
        size_t n = 0;
        if (mdc_bvh_build(m, NULL, NULL, &h, &diag) != MDC_OK || mdc_bvh_result_create(NULL, &r) != MDC_OK ||
            mdc_bvh_collide(h, at, h, at, MDC_COLLIDE_FIRST, r, &diag) != MDC_OK) {
            fprintf(stderr, "bvh: %s\n", diag.message);
            return 1;
        }
        mdc_bvh_result_contacts(r, &n);
        mdc_bvh_result_free(r);
        mdc_bvh_free(h);
        if (n != 1) return 1;
    }
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    return 0;
}
