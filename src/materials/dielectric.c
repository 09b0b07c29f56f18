/* Dielectric: Fresnel-weighted reflection and refraction, total internal
 * reflection, and Beer's law absorption along paths inside the object
 * (applied by rtl_trace_surface() to rays whose medium absorbs). Local
 * (Blinn-Phong) light is added only where a ray enters the object: the
 * course's renders add none at hits met from inside, which shows on a
 * glass mesh with ambient or diffuse reflectance (tests/c/test_render.c). */
#include "materials/shading.h"

rtl_real rtl_fresnel_dielectric(rtl_real cos_i, rtl_real eta_i, rtl_real eta_t)
{
    rtl_real sin2_t = (eta_i / eta_t) * (eta_i / eta_t) * (RTL_R(1.0) - cos_i * cos_i);
    if (sin2_t >= RTL_R(1.0))
        return RTL_R(1.0);
    rtl_real cos_t = rtl_sqrt(RTL_R(1.0) - sin2_t);
    rtl_real r_par = (eta_t * cos_i - eta_i * cos_t) / (eta_t * cos_i + eta_i * cos_t);
    rtl_real r_perp = (eta_i * cos_i - eta_t * cos_t) / (eta_i * cos_i + eta_t * cos_t);
    return RTL_R(0.5) * (r_par * r_par + r_perp * r_perp);
}

int rtl_refract(rtl_vec3 wo, rtl_vec3 n, rtl_real eta_ratio, rtl_vec3 *dir)
{
    rtl_real cos_i = v3_dot(n, wo);
    rtl_real sin2_t = eta_ratio * eta_ratio * (RTL_R(1.0) - cos_i * cos_i);
    if (sin2_t >= RTL_R(1.0))
        return 0;
    rtl_real cos_t = rtl_sqrt(RTL_R(1.0) - sin2_t);
    *dir = v3_madd(v3_scale(v3_neg(wo), eta_ratio), n, eta_ratio * cos_i - cos_t);
    return 1;
}

rtl_vec3 rtl_shade_dielectric(const rtl_tracer *tr, const rtl_surface *s, int depth, rtl_medium medium)
{
    const rtl_material *m = s->material;
    rtl_vec3 c = s->front ? rtl_shade_blinn_phong(tr, s) : v3(0, 0, 0);
    if (depth >= tr->max_depth)
        return c;
    /* The ray goes from its own medium into the one the face leads to:
     * the material's inside when met from the side its normal points to,
     * air when met from behind. On a clean solid its own medium is the
     * other side's; a face wound the wrong way inside glass (the wine
     * glass's bowl: docs/scene-format.md) leads from glass into glass, as
     * in the course's references, not from air. The no-normal-flip bug,
     * which takes every hit as met from outside, refracts from air. */
    rtl_medium beyond = s->front ? (rtl_medium){m->absorption, m->refraction_index} : RTL_AIR;
    rtl_real eta_i = tr->bugs & RTL_BUG_NO_NORMAL_FLIP ? RTL_R(1.0) : medium.ior, eta_t = beyond.ior;
    rtl_real cos_i = rtl_minf(RTL_R(1.0), rtl_maxf(RTL_R(0.0), v3_dot(s->n, s->wo)));
    rtl_real fr = rtl_fresnel_dielectric(cos_i, eta_i, eta_t);

    rtl_ray refl = rtl_reflection_ray(tr, s);
    const rtl_vec3 white = v3(RTL_R(1.0), RTL_R(1.0), RTL_R(1.0));
    c = v3_add(c, rtl_bounce(tr, &refl, RTL_RAY_REFLECTION, depth + 1, medium, white, fr));
    rtl_vec3 dir;
    if (fr >= RTL_R(1.0) || !rtl_refract(s->wo, s->n, eta_i / eta_t, &dir))
        return c;
    rtl_ray refr = rtl_refraction_ray(tr, s, dir);
    return v3_add(c, rtl_bounce(tr, &refr, RTL_RAY_REFRACTION, depth + 1, beyond, white, RTL_R(1.0) - fr));
}
