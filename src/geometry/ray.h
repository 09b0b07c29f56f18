/* Rays and hit records shared by every intersection routine and accelerator. */
#ifndef RTL_RAY_H
#define RTL_RAY_H

#include <stdint.h>

#include "math/vec3.h"

typedef struct rtl_ray {
    rtl_vec3 o;    /* origin */
    rtl_vec3 d;    /* direction, not necessarily unit length */
    rtl_real time; /* in the exposure, [0, 1): where moving objects stand; every ray a ray spawns keeps it */
} rtl_ray;

/* prim is a scene-wide primitive id (see scene/geometry.h); u, v are the
 * barycentric coordinates of v1 and v2 for triangles, unused otherwise;
 * inst is the instance that drew a triangle (which the structure knows when
 * it finds the hit, as Embree reports instID), RTL_NO_INST otherwise. */
typedef struct rtl_hit {
    rtl_real t, u, v;
    uint32_t prim;
    uint32_t inst;
} rtl_hit;

#define RTL_NO_PRIM UINT32_MAX
#define RTL_NO_INST UINT32_MAX

static inline rtl_vec3 rtl_ray_at(const rtl_ray *r, rtl_real t) { return v3_madd(r->o, r->d, t); }

/* One coordinate of rtl_offset_scaled(): moved by 256 units in the last
 * place, away from the surface; within size/32 of zero, where ulps shrink
 * faster than the point's error does, by a fixed size/65536 instead. */
static inline rtl_real rtl_offset_coord(rtl_real p, rtl_real n, rtl_real size)
{
    int32_t k = (int32_t)(RTL_R(256.0) * n);
    rtl_real stepped = rtl_bits_to_real(rtl_real_to_bits(p) + (rtl_real_bits)(int64_t)(p < RTL_R(0.0) ? -k : k));
    return rtl_fabs(p) < size * (RTL_R(1.0) / RTL_R(32.0)) ? p + n * size * (RTL_R(1.0) / RTL_R(65536.0)) : stepped;
}

/* p moved off its surface along the unit normal n (pointing to the side
 * the new ray leaves on) by an amount that scales with p: Waechter and
 * Binder, "A Fast and Robust Method for Avoiding Self-Intersection" (Ray
 * Tracing Gems, 2019). Their constants assume a primitive of about unit
 * size; `size` (the largest coordinate magnitude of the primitive hit)
 * scales the near-zero band, so that the offset holds at any scene scale.
 * It assumes p was computed on the surface (barycentrics, not o + t d), so
 * that its error is a few ulps of the primitive's coordinates. */
static inline rtl_vec3 rtl_offset_scaled(rtl_vec3 p, rtl_vec3 n, rtl_real size)
{
    return v3(rtl_offset_coord(p.x, n.x, size), rtl_offset_coord(p.y, n.y, size), rtl_offset_coord(p.z, n.z, size));
}

#endif
