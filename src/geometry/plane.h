/* Ray-plane intersection. Planes are unbounded, so no hierarchy holds
 * them: accel/accel.c tests them beside whatever accelerator is in use. */
#ifndef RTL_PLANE_H
#define RTL_PLANE_H

#include "geometry/ray.h"

typedef struct rtl_plane_geom {
    rtl_vec3 p; /* a point on the plane */
    rtl_vec3 n; /* unit normal */
} rtl_plane_geom;

/* A ray parallel to the plane (d.n == 0) misses it, even if it lies in it. */
static inline int rtl_plane_intersect(const rtl_plane_geom *pl, const rtl_ray *r, float tmin, float tmax,
                                      float *t_out)
{
    float denom = v3_dot(r->d, pl->n);
    if (denom == 0.0f)
        return 0;
    float t = v3_dot(v3_sub(pl->p, r->o), pl->n) / denom;
    if (!(t > tmin && t < tmax))
        return 0;
    *t_out = t;
    return 1;
}

#endif
