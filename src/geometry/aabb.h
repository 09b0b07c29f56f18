/* Axis-aligned boxes and the ray-box slab test the hierarchies use. */
#ifndef RTL_AABB_H
#define RTL_AABB_H

#include "geometry/ray.h"

typedef struct rtl_aabb {
    rtl_vec3 lo, hi;
} rtl_aabb;

static inline rtl_aabb rtl_aabb_empty(void)
{
    return (rtl_aabb){v3(INFINITY, INFINITY, INFINITY), v3(-INFINITY, -INFINITY, -INFINITY)};
}
static inline rtl_aabb rtl_aabb_union(rtl_aabb a, rtl_aabb b)
{
    return (rtl_aabb){v3_min(a.lo, b.lo), v3_max(a.hi, b.hi)};
}
static inline rtl_aabb rtl_aabb_grow(rtl_aabb a, rtl_vec3 p) { return (rtl_aabb){v3_min(a.lo, p), v3_max(a.hi, p)}; }
/* The common part; empty (lo above hi on some axis) when there is none. */
static inline rtl_aabb rtl_aabb_intersect(rtl_aabb a, rtl_aabb b)
{
    return (rtl_aabb){v3_max(a.lo, b.lo), v3_min(a.hi, b.hi)};
}
static inline int rtl_aabb_is_empty(rtl_aabb a) { return !(a.lo.x <= a.hi.x && a.lo.y <= a.hi.y && a.lo.z <= a.hi.z); }
/* a grown by d on every side. */
static inline rtl_aabb rtl_aabb_expand(rtl_aabb a, rtl_real d)
{
    return (rtl_aabb){v3_sub(a.lo, v3(d, d, d)), v3_add(a.hi, v3(d, d, d))};
}
static inline rtl_vec3 rtl_aabb_centre(rtl_aabb a) { return v3_scale(v3_add(a.lo, a.hi), RTL_R(0.5)); }
/* Half the surface area: all the SAH needs is ratios of areas. */
static inline rtl_real rtl_aabb_half_area(rtl_aabb a)
{
    rtl_vec3 d = v3_sub(a.hi, a.lo);
    if (!(d.x >= 0 && d.y >= 0 && d.z >= 0))
        return RTL_R(0.0);
    return d.x * d.y + d.y * d.z + d.z * d.x;
}

/* What the slab test needs of a ray, computed once per ray. A zero
 * direction component gives an infinite inverse (of the zero's sign); the
 * near plane of each axis is chosen by that sign, so 0 * inf = NaN arises
 * only for an origin exactly on a slab plane, and the interval updates
 * below (compare, then select) skip a NaN: a ray on a face counts as
 * inside, which is the conservative answer. */
typedef struct rtl_ray_inv {
    rtl_vec3 o, inv;
    int near[3], far[3]; /* rtl_real offsets of each axis's near and far plane in a node */
} rtl_ray_inv;

static inline rtl_ray_inv rtl_ray_inv_make(const rtl_ray *r)
{
    rtl_ray_inv ri;
    ri.o = r->o;
    ri.inv = v3(RTL_R(1.0) / r->d.x, RTL_R(1.0) / r->d.y, RTL_R(1.0) / r->d.z);
    const int neg[3] = {signbit(r->d.x) != 0, signbit(r->d.y) != 0, signbit(r->d.z) != 0};
    for (int a = 0; a < 3; a++) {
        ri.near[a] = 4 * neg[a] + a;
        ri.far[a] = 4 * (1 - neg[a]) + a;
    }
    return ri;
}

/* Slab test against a box stored as lo at b[0..2] and hi at b[4..6] (the
 * BVH node layout: bounds and an index interleaved). Returns the entry
 * distance, or INFINITY when the ray misses the box within [tmin, tmax]. */
static inline rtl_real rtl_slab(const rtl_real *b, const rtl_ray_inv *r, rtl_real tmin, rtl_real tmax)
{
    rtl_real tx0 = (b[r->near[0]] - r->o.x) * r->inv.x, tx1 = (b[r->far[0]] - r->o.x) * r->inv.x;
    rtl_real ty0 = (b[r->near[1]] - r->o.y) * r->inv.y, ty1 = (b[r->far[1]] - r->o.y) * r->inv.y;
    rtl_real tz0 = (b[r->near[2]] - r->o.z) * r->inv.z, tz1 = (b[r->far[2]] - r->o.z) * r->inv.z;
    /* rtl_maxf(x, t) keeps t when x is NaN. */
    rtl_real t0 = rtl_maxf(tz0, rtl_maxf(ty0, rtl_maxf(tx0, tmin)));
    rtl_real t1 = rtl_minf(tz1, rtl_minf(ty1, rtl_minf(tx1, tmax)));
    return t0 <= t1 ? t0 : INFINITY;
}

/* The same for an rtl_aabb. */
static inline rtl_real rtl_aabb_slab(const rtl_aabb *a, const rtl_ray_inv *r, rtl_real tmin, rtl_real tmax)
{
    const rtl_real b[8] = {a->lo.x, a->lo.y, a->lo.z, 0, a->hi.x, a->hi.y, a->hi.z, 0};
    return rtl_slab(b, r, tmin, tmax);
}

/* The part [*t0, *t1] of [tmin, tmax] in which ray r is inside box b, by
 * exact division (no inverse: the grid and the kd-tree walk from these
 * distances, once per ray, so they need no speed, only that a ray along a
 * face is inside); 0 when there is none. */
static inline int rtl_aabb_clip(rtl_aabb b, const rtl_ray *r, rtl_real tmin, rtl_real tmax, rtl_real *t0, rtl_real *t1)
{
    for (int a = 0; a < 3; a++) {
        rtl_real o = v3_comp(r->o, a), d = v3_comp(r->d, a), lo = v3_comp(b.lo, a), hi = v3_comp(b.hi, a);
        if (d == RTL_R(0.0)) {
            if (o < lo || o > hi)
                return 0;
            continue;
        }
        rtl_real ta = (lo - o) / d, tb = (hi - o) / d;
        tmin = rtl_maxf(tmin, rtl_minf(ta, tb));
        tmax = rtl_minf(tmax, rtl_maxf(ta, tb));
    }
    *t0 = tmin, *t1 = tmax;
    return tmin <= tmax;
}

#endif
