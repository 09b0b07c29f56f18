/* The two-level hierarchy bvh-median and bvh-sah share: a top BVH over the
 * geometry's instances (and loose triangles and spheres) and one BVH per
 * mesh over its triangles, shared by every instance that draws the mesh:
 * a ray enters an instance's space once, then walks the mesh's tree. They
 * differ only in the split method. */
#ifndef RTL_TWO_LEVEL_H
#define RTL_TWO_LEVEL_H

#include "accel/bvh.h"

void *rtl_two_level_build(const rtl_geometry *g, const rtl_bvh_params *params);
int rtl_two_level_closest(const void *impl, const rtl_geometry *g, const rtl_ray *ray, const rtl_query *q,
                          rtl_hit *hit);
int rtl_two_level_any(const void *impl, const rtl_geometry *g, const rtl_ray *ray, const rtl_query *q);
void rtl_two_level_stats(const void *impl, const rtl_geometry *g, rtl_accel_stats *out);
void rtl_two_level_release(void *impl);

#endif
