/* Conductor: a mirror whose reflectance follows the Fresnel equations for
 * a complex index of refraction (RefractionIndex n, AbsorptionIndex k),
 * tinted by MirrorReflectance. */
#include "materials/shading.h"

rtl_real rtl_fresnel_conductor(rtl_real cos_i, rtl_real n, rtl_real k)
{
    rtl_real c2 = cos_i * cos_i, nk2 = n * n + k * k, two_nc = RTL_R(2.0) * n * cos_i;
    rtl_real rs = (nk2 - two_nc + c2) / (nk2 + two_nc + c2);
    rtl_real rp = (nk2 * c2 - two_nc + RTL_R(1.0)) / (nk2 * c2 + two_nc + RTL_R(1.0));
    return RTL_R(0.5) * (rs + rp);
}

rtl_vec3 rtl_shade_conductor(const rtl_tracer *tr, const rtl_surface *s, int depth, rtl_medium medium)
{
    const rtl_material *m = s->material;
    rtl_vec3 c = rtl_shade_blinn_phong(tr, s);
    if (depth >= tr->max_depth)
        return c;
    rtl_real cos_i = rtl_maxf(RTL_R(0.0), v3_dot(s->n, s->wo));
    rtl_real fr = rtl_fresnel_conductor(cos_i, m->refraction_index, m->absorption_index);
    rtl_ray r = rtl_reflection_ray(tr, s);
    return v3_add(c, rtl_bounce(tr, &r, RTL_RAY_REFLECTION, depth + 1, medium, m->mirror, fr));
}
