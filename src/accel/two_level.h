/* The hierarchy bvh-median and bvh-sah share: a top BVH over the world's
 * triangles, the instances under a transform and the spheres, with one
 * BVH per mesh that such instances draw, shared by all of them: a ray
 * enters an instance's space once, then walks the mesh's tree. With
 * levels 2 every mesh has its tree, and the top one holds the instances
 * of meshes (and the file's loose triangles and the spheres), as a
 * classic two-level BVH. The two differ only in the split method. */
#ifndef RTL_TWO_LEVEL_H
#define RTL_TWO_LEVEL_H

#include "accel/bvh.h"

void *rtl_two_level_build(const rtl_geometry *g, const rtl_bvh_params *params, const rtl_build_options *opt);
int rtl_two_level_closest(const void *impl, const rtl_geometry *g, const rtl_ray *ray, const rtl_query *q,
                          rtl_hit *hit);
int rtl_two_level_any(const void *impl, const rtl_geometry *g, const rtl_ray *ray, const rtl_query *q);
void rtl_two_level_stats(const void *impl, const rtl_geometry *g, rtl_accel_stats *out);
void rtl_two_level_release(void *impl);

#endif
