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
static inline int rtl_plane_intersect(const rtl_plane_geom *pl, const rtl_ray *r, rtl_real tmin, rtl_real tmax,
                                      rtl_real *t_out)
{
    rtl_real denom = v3_dot(r->d, pl->n);
    if (denom == RTL_R(0.0))
        return 0;
    rtl_real t = v3_dot(v3_sub(pl->p, r->o), pl->n) / denom;
    if (!(t > tmin && t < tmax))
        return 0;
    *t_out = t;
    return 1;
}

#endif
