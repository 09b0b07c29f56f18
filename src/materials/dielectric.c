/* Dielectric: Fresnel-weighted reflection and refraction, total internal
 * reflection, and Beer's law absorption along paths inside the object
 * (applied by rtl_trace() to rays that carry the absorption). Local
 * (Blinn-Phong) light is added only where a ray enters the object: the
 * course's renders add none at hits met from inside, which shows on a
 * glass mesh with ambient or diffuse reflectance (tests/c/test_render.c). */
#include "materials/shading.h"

float rtl_fresnel_dielectric(float cos_i, float eta_i, float eta_t)
{
    float sin2_t = (eta_i / eta_t) * (eta_i / eta_t) * (1.0f - cos_i * cos_i);
    if (sin2_t >= 1.0f)
        return 1.0f;
    float cos_t = sqrtf(1.0f - sin2_t);
    float r_par = (eta_t * cos_i - eta_i * cos_t) / (eta_t * cos_i + eta_i * cos_t);
    float r_perp = (eta_i * cos_i - eta_t * cos_t) / (eta_i * cos_i + eta_t * cos_t);
    return 0.5f * (r_par * r_par + r_perp * r_perp);
}

int rtl_refract(rtl_vec3 wo, rtl_vec3 n, float eta_ratio, rtl_vec3 *dir)
{
    float cos_i = v3_dot(n, wo);
    float sin2_t = eta_ratio * eta_ratio * (1.0f - cos_i * cos_i);
    if (sin2_t >= 1.0f)
        return 0;
    float cos_t = sqrtf(1.0f - sin2_t);
    *dir = v3_madd(v3_scale(v3_neg(wo), eta_ratio), n, eta_ratio * cos_i - cos_t);
    return 1;
}

rtl_vec3 rtl_shade_dielectric(const rtl_tracer *tr, const rtl_surface *s, int depth, rtl_vec3 absorption)
{
    const rtl_material *m = s->material;
    rtl_vec3 c = s->front ? rtl_shade_blinn_phong(tr, s) : v3(0, 0, 0);
    if (depth >= tr->max_depth)
        return c;
    /* s->n faces the incoming ray, so a ray that met the back face is
     * inside: the indices swap and the refracted ray leaves the medium. */
    float eta_i = s->front ? 1.0f : m->refraction_index;
    float eta_t = s->front ? m->refraction_index : 1.0f;
    rtl_vec3 inside = s->front ? m->absorption : v3(0, 0, 0);
    float cos_i = rtl_minf(1.0f, rtl_maxf(0.0f, v3_dot(s->n, s->wo)));
    float fr = rtl_fresnel_dielectric(cos_i, eta_i, eta_t);

    rtl_ray refl = rtl_spawn_ray(tr, s, v3_reflect(v3_neg(s->wo), s->n));
    c = v3_add(c, v3_scale(rtl_trace(tr, &refl, RTL_RAY_REFLECTION, depth + 1, absorption), fr));
    rtl_vec3 dir;
    if (fr >= 1.0f || !rtl_refract(s->wo, s->n, eta_i / eta_t, &dir))
        return c;
    rtl_ray refr = rtl_spawn_ray(tr, s, dir);
    return v3_add(c, v3_scale(rtl_trace(tr, &refr, RTL_RAY_REFRACTION, depth + 1, inside), 1.0f - fr));
}
