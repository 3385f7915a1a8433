// Both public headers compile as C++ and link from a C++ program.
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
    std::printf("C++: %zu components, %zu skeleton edges: %s\n", mdc_decomp_component_count(dc),
                mdc_skeleton_edge_count(dc), ok ? "ok" : "FAIL");
    mdc_decomp_free(dc);
    mdc_mesh_free(m);
    return ok ? 0 : 1;
}
