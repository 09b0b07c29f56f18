/* bvh-median: the two-level BVH split at the object median, on the longest
 * centroid axis or (--split-axis random) a random one, as first attempts
 * often do; leaves of up to 4 items. */
#include "accel/registry.h"
#include "accel/two_level.h"

static void *median_build(const rtl_geometry *g, const rtl_build_options *opt)
{
    const rtl_bvh_params p = {.method = RTL_SPLIT_MEDIAN, .axis = opt->split_axis, .max_leaf = 4, .seed = 0x5eed,
                              .threads = opt->threads};
    return rtl_two_level_build(g, &p, opt);
}

const rtl_accel_type rtl_accel_bvh_median = {
    .name = "bvh-median",
    .description = "two-level BVH (instances, then each mesh's triangles) split at the object median",
    .build = median_build,
    .closest = rtl_two_level_closest,
    .any = rtl_two_level_any,
    .stats = rtl_two_level_stats,
    .release = rtl_two_level_release,
    .uses = RTL_USES_LEVELS | RTL_REUSES_TREES,
};
