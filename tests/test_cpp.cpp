// The public headers compile as C++ and link from a C++ program.
#include <meshdecomp/collide.h>
#include <meshdecomp/meshdecomp.h>
#include <meshdecomp/meshdecomp_experimental.h>

#include <cstdio>
#include <vector>

int main()
{
    std::vector<float> v = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    std::vector<uint32_t> t = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};
    mdc_mesh_params p;
    MDC_MESH_PARAMS_INIT(&p);
    mdc_mesh *m = nullptr;
    mdc_diag d;
    if (mdc_mesh_create(v.data(), MDC_FLOAT32, 4, 0, t.data(), 4, &p, &m, &d) != MDC_OK) {
        std::printf("%s\n", d.message);
        return 1;
    }
    mdc_decomp *dc = nullptr;
    if (mdc_decompose(m, nullptr, &dc, &d) != MDC_OK) {
        std::printf("%s\n", d.message);
        return 1;
    }
    int ok = mdc_decomp_component_count(dc) == 1 && mdc_skeleton_edge_count(dc) > 0;
    // collide.h: a tetrahedron touches itself, and misses a copy moved away
    {
        mdc_bvh_params bp;
        MDC_BVH_PARAMS_INIT(&bp);
        bp.top = MDC_BVH_COMPONENTS;
        mdc_bvh *h = nullptr;
        mdc_bvh_result *r = nullptr;
        const double at[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
        const double away[12] = {1, 0, 0, 5, 0, 1, 0, 0, 0, 0, 1, 0};
        size_t n1 = 0, n2 = 9;
        if (mdc_bvh_build(m, dc, &bp, &h, &d) != MDC_OK || mdc_bvh_result_create(nullptr, &r) != MDC_OK) {
            std::printf("bvh: %s\n", d.message);
            return 1;
        }
        if (mdc_bvh_collide(h, at, h, at, MDC_COLLIDE_ALL, r, &d) != MDC_OK) return 1;
        mdc_bvh_result_contacts(r, &n1);
        if (mdc_bvh_collide(h, at, h, away, MDC_COLLIDE_FIRST, r, &d) != MDC_OK) return 1;
        mdc_bvh_result_contacts(r, &n2);
        ok = ok && n1 >= 4 && n2 == 0;
        std::printf("C++: %zu contacts in place, %zu apart\n", n1, n2);
        mdc_bvh_result_free(r);
        mdc_bvh_free(h);
    }
    std::printf("C++: %zu components, %zu skeleton edges: %s\n", mdc_decomp_component_count(dc),
                mdc_skeleton_edge_count(dc), ok ? "ok" : "FAIL");
    mdc_decomp_free(dc);
    mdc_mesh_free(m);
    return ok ? 0 : 1;
}
