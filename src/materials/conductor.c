/* Conductor: a mirror whose reflectance follows the Fresnel equations for
 * a complex index of refraction (RefractionIndex n, AbsorptionIndex k),
 * tinted by MirrorReflectance. */
#include "materials/shading.h"

float rtl_fresnel_conductor(float cos_i, float n, float k)
{
    float c2 = cos_i * cos_i, nk2 = n * n + k * k, two_nc = 2.0f * n * cos_i;
    float rs = (nk2 - two_nc + c2) / (nk2 + two_nc + c2);
    float rp = (nk2 * c2 - two_nc + 1.0f) / (nk2 * c2 + two_nc + 1.0f);
    return 0.5f * (rs + rp);
}

rtl_vec3 rtl_shade_conductor(const rtl_tracer *tr, const rtl_surface *s, int depth, rtl_vec3 absorption)
{
    const rtl_material *m = s->material;
    rtl_vec3 c = rtl_shade_blinn_phong(tr, s);
    if (depth >= tr->max_depth)
        return c;
    float cos_i = rtl_maxf(0.0f, v3_dot(s->n, s->wo));
    float fr = rtl_fresnel_conductor(cos_i, m->refraction_index, m->absorption_index);
    rtl_ray r = rtl_spawn_ray(tr, s, v3_reflect(v3_neg(s->wo), s->n));
    return v3_add(c, v3_scale(v3_mul(m->mirror, rtl_trace(tr, &r, RTL_RAY_REFLECTION, depth + 1, absorption)), fr));
}
