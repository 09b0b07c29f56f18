/* bvh-wide-sbvh: bvh-wide's 8-wide nodes and SIMD kernels over bvh-sbvh's
 * tree (spatial splits within sbvh-budget x N extra references) instead of
 * bvh-sah's: what spatial splits buy the fastest traversal, as Embree's
 * high-quality build gives its own. */
#include "accel/bvh_wide.h"
#include "accel/registry.h"

static void *wide_sbvh_build(const rtl_geometry *g, const rtl_build_options *opt) { return rtl_wide_accel_build(g, opt, RTL_WIDE_SPATIAL); }

const rtl_accel_type rtl_accel_bvh_wide_sbvh = {
    .name = "bvh-wide-sbvh",
    .description = "bvh-wide collapsed from the spatial-split tree of bvh-sbvh (up to sbvh-budget x N extra references)",
    .build = wide_sbvh_build,
    .closest = rtl_wide_accel_closest,
    .any = rtl_wide_accel_any,
    .stats = rtl_wide_accel_stats,
    .release = rtl_wide_accel_release,
    .bind = rtl_wide_accel_bind,
    .uses = RTL_USES_LEVELS | RTL_USES_SIMD | RTL_REUSES_TREES,
    .no_refit = "its leaves hold clipped parts of triangles",
};
