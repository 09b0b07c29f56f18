/* bvh-sbvh: the two-level BVH of bvh-sah with spatial splits (Stich,
 * Friedrich and Dietrich 2009; the builder is bvh_spatial.c): where an
 * object split's children would overlap, a plane may cut the triangles
 * that straddle it instead, each piece bounded by the triangle's part on
 * its side, up to sbvh-budget x n extra references. Slower to build than
 * bvh-sah, and faster to trace where long thin triangles lie across the
 * scene. */
#include "accel/registry.h"
#include "accel/two_level.h"

static void *sbvh_build(const rtl_geometry *g, const rtl_build_options *opt)
{
    const rtl_bvh_params p = {.method = RTL_SPLIT_SPATIAL, .max_leaf = 16, .threads = opt->threads,
                              .budget = opt->sbvh_budget > 0 ? opt->sbvh_budget : RTL_SBVH_BUDGET};
    return rtl_two_level_build(g, &p, opt);
}

const rtl_accel_type rtl_accel_bvh_sbvh = {
    .name = "bvh-sbvh",
    .description = "two-level SAH BVH with spatial splits (up to sbvh-budget x N extra references)",
    .build = sbvh_build,
    .closest = rtl_two_level_closest,
    .any = rtl_two_level_any,
    .stats = rtl_two_level_stats,
    .release = rtl_two_level_release,
    .uses = RTL_USES_LEVELS | RTL_REUSES_TREES,
    .no_refit = "its leaves hold clipped parts of triangles",
};
