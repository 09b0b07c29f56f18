/* bvh-wide-q: bvh-wide with compressed nodes (rtl_wide_qnode in
 * bvh_wide.h): each child box quantised to 8 bits a plane of its parent's,
 * conservatively, so hits stay bit-exact; 104 bytes a node against 224, for
 * trees larger than the caches. */
#include "accel/bvh_wide.h"
#include "accel/registry.h"

static void *wide_q_build(const rtl_geometry *g, const rtl_build_options *opt)
{
    return rtl_wide_accel_build(g, opt, RTL_WIDE_COMPRESSED);
}

const rtl_accel_type rtl_accel_bvh_wide_q = {
    .name = "bvh-wide-q",
    .description = "bvh-wide with child boxes quantised to 8 bits of the parent's (conservative): 104-byte nodes",
    .build = wide_q_build,
    .closest = rtl_wide_accel_closest,
    .any = rtl_wide_accel_any,
    .stats = rtl_wide_accel_stats,
    .release = rtl_wide_accel_release,
    .bind = rtl_wide_accel_bind,
    .uses = RTL_USES_LEVELS | RTL_USES_SIMD | RTL_REUSES_TREES,
    .no_refit = "its boxes are quantised to their parents'",
};
