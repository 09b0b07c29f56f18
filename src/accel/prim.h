/* One bounded primitive against a ray, by scene-wide id: what every
 * accelerator's innermost loop (or leaf) calls. */
#ifndef RTL_PRIM_H
#define RTL_PRIM_H

#include "scene/scene.h"

/* Hit with tmin < t < tmax: fills hit, returns 1. */
static inline int rtl_prim_intersect(const struct rtl_scene *s, uint32_t prim, const rtl_ray *r, float tmin,
                                     float tmax, rtl_hit *hit)
{
    float t, u = 0.0f, v = 0.0f;
    int ok = prim < s->ntris ? rtl_tri_intersect(&s->tris[prim], r, tmin, tmax, s->isect_eps, &t, &u, &v)
                             : rtl_sphere_intersect(&s->spheres[prim - s->ntris], r, tmin, tmax, &t);
    if (ok)
        *hit = (rtl_hit){t, u, v, prim};
    return ok;
}

#endif
