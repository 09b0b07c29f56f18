#include "geometry/clip.h"

static inline void swap(rtl_vec3 *a, rtl_vec3 *b)
{
    rtl_vec3 t = *a;
    *a = *b;
    *b = t;
}

/* The point of segment pq (p below q on axis) at x on axis. */
static inline rtl_vec3 at_plane(rtl_vec3 p, rtl_vec3 q, int axis, rtl_real x)
{
    rtl_real s = (x - v3_comp(p, axis)) / (v3_comp(q, axis) - v3_comp(p, axis));
    rtl_vec3 r = v3_add(p, v3_scale(v3_sub(q, p), s));
    return axis == 0 ? v3(x, r.y, r.z) : axis == 1 ? v3(r.x, x, r.z) : v3(r.x, r.y, x);
}

void rtl_tri_chop(rtl_vec3 a, rtl_vec3 b, rtl_vec3 c, int axis, const rtl_real *planes, int n, rtl_aabb *out)
{
    /* Corners in order along the axis: a plane strictly between the first
     * and the last crosses the long edge ac and one of the short ones. */
    if (v3_comp(a, axis) > v3_comp(b, axis))
        swap(&a, &b);
    if (v3_comp(b, axis) > v3_comp(c, axis))
        swap(&b, &c);
    if (v3_comp(a, axis) > v3_comp(b, axis))
        swap(&a, &b);
    const rtl_vec3 v[3] = {a, b, c};
    const rtl_real xa = v3_comp(a, axis), xb = v3_comp(b, axis), xc = v3_comp(c, axis);
    rtl_aabb below = rtl_aabb_empty(); /* the crossing of the slab's lower plane */
    for (int k = 0; k <= n; k++) {
        rtl_real lo = k > 0 ? planes[k - 1] : -INFINITY, hi = k < n ? planes[k] : INFINITY;
        rtl_aabb box = below, above = rtl_aabb_empty();
        for (int i = 0; i < 3; i++) {
            rtl_real x = v3_comp(v[i], axis);
            if (x >= lo && x <= hi) /* on a plane: in both slabs */
                box = rtl_aabb_grow(box, v[i]);
        }
        if (k < n && xa < hi && hi < xc) {
            rtl_vec3 p = at_plane(a, c, axis, hi);
            rtl_vec3 q = hi < xb ? at_plane(a, b, axis, hi) : hi > xb ? at_plane(b, c, axis, hi) : b;
            above = rtl_aabb_grow(rtl_aabb_grow(above, p), q);
        }
        out[k] = rtl_aabb_union(box, above);
        below = above;
    }
}
