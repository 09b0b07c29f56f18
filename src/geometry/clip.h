/* A triangle cut into the slabs between parallel planes: what a spatial
 * split (bvh-sbvh) and a kd-tree's split of a primitive (Havran's
 * "perfect split") cut triangles with, so that a long thin triangle is
 * listed by the bounds of its pieces, not its whole box. */
#ifndef RTL_CLIP_H
#define RTL_CLIP_H

#include "geometry/aabb.h"

/* out[k] (k = 0..n) = the bounds of the part of triangle abc between
 * planes[k - 1] and planes[k] of axis (planes ascending; -inf before the
 * first, +inf after the last), or an empty box where it has none: its
 * corners in the slab and its edges' crossings of the slab's planes. In
 * rtl_real: a crossing may be off by a few ulps, which callers pad. O(n). */
void rtl_tri_chop(rtl_vec3 a, rtl_vec3 b, rtl_vec3 c, int axis, const rtl_real *planes, int n, rtl_aabb *out);

#endif
