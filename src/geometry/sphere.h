/* Ray-sphere intersection. */
#ifndef RTL_SPHERE_H
#define RTL_SPHERE_H

#include "geometry/ray.h"

typedef struct rtl_sphere_geom {
    rtl_vec3 c;
    float r;
} rtl_sphere_geom;

/* Nearest root in (tmin, tmax); the far root counts when the near one
 * is behind tmin, which is how rays leaving a dielectric sphere hit it. */
static inline int rtl_sphere_intersect(const rtl_sphere_geom *s, const rtl_ray *r, float tmin, float tmax,
                                       float *t_out)
{
    rtl_vec3 oc = v3_sub(r->o, s->c);
    float a = v3_dot(r->d, r->d);
    float b = v3_dot(oc, r->d);
    float c = v3_dot(oc, oc) - s->r * s->r;
    float disc = b * b - a * c;
    if (!(disc >= 0.0f) || a == 0.0f)
        return 0;
    float sq = sqrtf(disc);
    float t = (-b - sq) / a;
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
