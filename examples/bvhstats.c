/* bvhstats: what a decomposition buys a collision hierarchy (paper sec. 7).
 *
 *   bvhstats [--bv obb|kdop18|aabb|all] [--leaf N] MESH
 *
 * Builds the top-down tree and the tree whose top levels join the
 * decomposition's components, and prints for each its node count, depth
 * and the sum of all nodes' volumes (boxes, or the true 18-DOP polytopes),
 * with the guided tree's volume as a fraction of the top-down one's. */
#include <meshdecomp/collide.h>
#include <meshdecomp/meshdecomp.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *kind_name(mdc_bv_kind k)
{
    return k == MDC_BV_OBB ? "obb" : k == MDC_BV_KDOP18 ? "kdop18" : "aabb";
}

static int row(const mdc_mesh *m, const mdc_decomp *d, mdc_bv_kind kind, uint32_t leaf)
{
    mdc_bvh_stats s[2];
    for (int g = 0; g < 2; ++g) {
        mdc_bvh_params p;
        mdc_bvh *h = NULL;
        mdc_diag diag;
        MDC_BVH_PARAMS_INIT(&p);
        p.kind = kind;
        p.leaf_size = leaf;
        p.top = g ? MDC_BVH_COMPONENTS : MDC_BVH_TOP_DOWN;
        if (mdc_bvh_build(m, g ? d : NULL, &p, &h, &diag) != MDC_OK) {
            fprintf(stderr, "bvhstats: %s\n", diag.message);
            return 0;
        }
        s[g].struct_size = sizeof s[g];
        mdc_bvh_get_stats(h, &s[g]);
        mdc_bvh_free(h);
        printf("%-7s %-10s %9llu %6u %14.6g %10llu\n", kind_name(kind), g ? "components" : "top-down",
               (unsigned long long)s[g].nodes, s[g].depth, s[g].volume_sum, (unsigned long long)s[g].components);
    }
    printf("%-7s guided/top-down volume sum: %.4f\n", kind_name(kind),
           s[0].volume_sum > 0 ? s[1].volume_sum / s[0].volume_sum : 0.0);
    return 1;
}

int main(int argc, char **argv)
{
    const char *path = NULL, *bv = "all";
    uint32_t leaf = 1;
    mdc_mesh *m = NULL;
    mdc_decomp *d = NULL;
    mdc_diag diag;
    int ok = 1;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--bv") && i + 1 < argc) bv = argv[++i];
        else if (!strcmp(argv[i], "--leaf") && i + 1 < argc) leaf = (uint32_t)strtoul(argv[++i], NULL, 10);
        else if (argv[i][0] != '-' && !path) path = argv[i];
        else {
            fprintf(stderr, "usage: bvhstats [--bv obb|kdop18|aabb|all] [--leaf N] MESH\n");
            return 2;
        }
    }
    if (!path) {
        fprintf(stderr, "usage: bvhstats [--bv obb|kdop18|aabb|all] [--leaf N] MESH\n");
        return 2;
    }
    if (mdc_mesh_read_file(path, MDC_FORMAT_AUTO, NULL, &m, &diag) != MDC_OK) {
        fprintf(stderr, "bvhstats: %s: %s\n", path, diag.message);
        return 1;
    }
    if (mdc_decompose(m, NULL, &d, &diag) != MDC_OK) {
        fprintf(stderr, "bvhstats: decompose: %s\n", diag.message);
        mdc_mesh_free(m);
        return 1;
    }
    printf("%s: %zu triangles, %zu components\n", path, mdc_mesh_triangle_count(m), mdc_decomp_component_count(d));
    printf("%-7s %-10s %9s %6s %14s %10s\n", "bv", "top", "nodes", "depth", "volume_sum", "components");
    if (!strcmp(bv, "obb") || !strcmp(bv, "all")) ok &= row(m, d, MDC_BV_OBB, leaf);
    if (!strcmp(bv, "kdop18") || !strcmp(bv, "all")) ok &= row(m, d, MDC_BV_KDOP18, leaf);
    if (!strcmp(bv, "aabb") || !strcmp(bv, "all")) ok &= row(m, d, MDC_BV_AABB, leaf);
    mdc_decomp_free(d);
    mdc_mesh_free(m);
    return ok ? 0 : 1;
}
