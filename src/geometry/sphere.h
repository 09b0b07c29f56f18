/* Ray-sphere intersection. */
#ifndef RTL_SPHERE_H
#define RTL_SPHERE_H

#include "geometry/ray.h"

typedef struct rtl_sphere_geom {
    rtl_vec3 c;
    rtl_real r;
} rtl_sphere_geom;

/* Nearest root in (tmin, tmax); the far root counts when the near one
 * is behind tmin, which is how rays leaving a dielectric sphere hit it. */
static inline int rtl_sphere_intersect(const rtl_sphere_geom *s, const rtl_ray *r, rtl_real tmin, rtl_real tmax,
                                       rtl_real *t_out)
{
    rtl_vec3 oc = v3_sub(r->o, s->c);
    rtl_real a = v3_dot(r->d, r->d);
    rtl_real b = v3_dot(oc, r->d);
    rtl_real c = v3_dot(oc, oc) - s->r * s->r;
    rtl_real disc = b * b - a * c;
    if (!(disc >= RTL_R(0.0)) || a == RTL_R(0.0))
        return 0;
    rtl_real sq = rtl_sqrt(disc);
    rtl_real t = (-b - sq) / a;
    if (!(t > tmin)) {
        t = (-b + sq) / a;
        if (!(t > tmin))
            return 0;
    }
    if (!(t < tmax))
        return 0;
    *t_out = t;
    return 1;
}

#endif
