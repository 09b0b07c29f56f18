/* bvh-sah: the two-level BVH built with binned SAH over all three axes;
 * a node becomes a leaf when that is cheaper than its best split (up to 16
 * items). The bin count is a build option (docs/accelerators.md says how
 * the default was chosen). */
#include "accel/registry.h"
#include "accel/two_level.h"

static void *sah_build(const rtl_geometry *g, const rtl_build_options *opt)
{
    const rtl_bvh_params p = {.method = RTL_SPLIT_SAH, .axis = RTL_AXIS_LONGEST, .bins = opt->sah_bins, .max_leaf = 16,
                              .threads = opt->threads};
    return rtl_two_level_build(g, &p, opt);
}

const rtl_accel_type rtl_accel_bvh_sah = {
    .name = "bvh-sah",
    .description = "two-level BVH built with binned SAH; nearer child first, shadow rays stop at the first hit",
    .build = sah_build,
    .closest = rtl_two_level_closest,
    .any = rtl_two_level_any,
    .stats = rtl_two_level_stats,
    .release = rtl_two_level_release,
    .uses = RTL_USES_LEVELS | RTL_REUSES_TREES,
};
