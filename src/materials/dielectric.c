/* Dielectric: Fresnel-weighted reflection and refraction, and total
 * internal reflection; the integrator applies Beer's law to rays inside
 * (their medium's absorption). Local (Blinn-Phong) light is added only
 * where a ray enters the object (RTL_BSDF_TRANSMITS): the course's
 * renders add none at hits met from inside, which shows on a glass mesh
 * with ambient or diffuse reflectance (tests/c/test_render.c). */
#include "materials/bsdf.h"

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

/* The reflection, then (unless totally reflected) the refraction, both
 * perturbed by one point (u1, u2): one perturbation of the surface a
 * sample, as a microfacet would give both lobes. A glossy reflection
 * starts outside and a glossy refraction inside, as in the course's
 * renders (issue 31's roughness-0.1 plates). */
static int sample(const rtl_bsdf *b, const rtl_surface *s, rtl_medium medium, rtl_real u1, rtl_real u2,
                  rtl_bsdf_sample *out)
{
    /* The ray goes from its own medium into the one the face leads to:
     * the material's inside when met from the side its normal points to,
     * air when met from behind. On a clean solid its own medium is the
     * other side's; a face wound the wrong way inside glass (the wine
     * glass's bowl: docs/scene-format.md) leads from glass into glass, as
     * in the course's references, not from air. The no-normal-flip bug,
     * which takes every hit as met from outside, refracts from air. */
    rtl_medium beyond = s->front ? (rtl_medium){b->absorption, b->eta} : RTL_AIR;
    rtl_real eta_i = b->bugs & RTL_BUG_NO_NORMAL_FLIP ? RTL_R(1.0) : medium.ior, eta_t = beyond.ior;
    rtl_real cos_i = rtl_minf(RTL_R(1.0), rtl_maxf(RTL_R(0.0), v3_dot(s->n, s->wo)));
    rtl_real fr = rtl_fresnel_dielectric(cos_i, eta_i, eta_t);
    const rtl_vec3 white = v3(RTL_R(1.0), RTL_R(1.0), RTL_R(1.0));
    rtl_real glossy = b->glossy ? RTL_R(1.0) : RTL_R(0.0);
    rtl_reflection_lobe(b, s, medium, white, fr, u1, u2, &out[0]);
    rtl_vec3 dir;
    if (fr >= RTL_R(1.0) || !rtl_refract(s->wo, s->n, eta_i / eta_t, &dir))
        return 1;
    out[1] = (rtl_bsdf_sample){rtl_glossy_dir(b, dir, u1, u2), white, RTL_R(1.0) - fr, RTL_R(0.0), -glossy,
                               RTL_RAY_REFRACTION, beyond};
    return 2;
}

const rtl_bsdf_type rtl_bsdf_dielectric = {
    .name = "dielectric",
    .description = "Fresnel-weighted reflection and refraction, Beer's law inside (AbsorptionCoefficient)",
    .flags = RTL_BSDF_SPECULAR | RTL_BSDF_TRANSMITS,
    .stage = RTL_STAGE_DIELECTRIC,
    .eval = rtl_bsdf_no_eval,
    .sample = sample,
    .pdf = rtl_bsdf_no_pdf,
};
