/* Perfect mirror: Blinn-Phong plus MirrorReflectance times the reflection. */
#include "materials/shading.h"

rtl_vec3 rtl_shade_mirror(const rtl_tracer *tr, const rtl_surface *s, int depth, rtl_medium medium)
{
    rtl_vec3 c = rtl_shade_blinn_phong(tr, s);
    if (depth >= tr->max_depth)
        return c;
    rtl_ray r = rtl_reflection_ray(tr, s);
    return v3_add(c, rtl_bounce(tr, &r, RTL_RAY_REFLECTION, depth + 1, medium, s->material->mirror, RTL_R(1.0)));
}
