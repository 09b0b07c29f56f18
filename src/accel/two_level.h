/* The two-level hierarchy bvh-median and bvh-sah share: a top BVH over the
 * scene's bounded objects (meshes, loose triangles, spheres) and one BVH
 * per mesh over its triangles. They differ only in the split method. */
#ifndef RTL_TWO_LEVEL_H
#define RTL_TWO_LEVEL_H

#include "accel/bvh.h"

void *rtl_two_level_build(const struct rtl_scene *scene, const rtl_bvh_params *params);
int rtl_two_level_closest(const void *impl, const struct rtl_scene *scene, const rtl_ray *ray, const rtl_query *q,
                          rtl_hit *hit);
int rtl_two_level_any(const void *impl, const struct rtl_scene *scene, const rtl_ray *ray, const rtl_query *q);
void rtl_two_level_stats(const void *impl, const struct rtl_scene *scene, rtl_accel_stats *out);
void rtl_two_level_release(void *impl);

#endif
