/* bvh-lbvh: the hierarchy of bvh-sah built as a linear BVH (Lauterbach et
 * al. 2009): items sorted along a 30-bit Morton curve of their centroids,
 * split top-down where the codes first differ, leaves of up to 4 items.
 * Built in O(n) against the SAH's O(n log n), and traced slower: the
 * build-time against trace-time row of the ablation. */
#include "accel/registry.h"
#include "accel/two_level.h"

static void *lbvh_build(const rtl_geometry *g, const rtl_build_options *opt)
{
    const rtl_bvh_params p = {.method = RTL_SPLIT_MORTON, .max_leaf = 4, .threads = opt->threads};
    return rtl_two_level_build(g, &p, opt);
}

const rtl_accel_type rtl_accel_bvh_lbvh = {
    .name = "bvh-lbvh",
    .description = "BVH over a Morton-code sort of the items (linear BVH): the fastest build, slower rays",
    .build = lbvh_build,
    .closest = rtl_two_level_closest,
    .any = rtl_two_level_any,
    .stats = rtl_two_level_stats,
    .release = rtl_two_level_release,
    .uses = RTL_USES_LEVELS | RTL_REUSES_TREES,
};
