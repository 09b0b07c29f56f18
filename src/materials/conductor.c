/* Conductor: a mirror whose reflectance follows the Fresnel equations for
 * a complex index of refraction (RefractionIndex n, AbsorptionIndex k),
 * tinted by MirrorReflectance. */
#include "materials/bsdf.h"

rtl_real rtl_fresnel_conductor(rtl_real cos_i, rtl_real n, rtl_real k)
{
    rtl_real c2 = cos_i * cos_i, nk2 = n * n + k * k, two_nc = RTL_R(2.0) * n * cos_i;
    rtl_real rs = (nk2 - two_nc + c2) / (nk2 + two_nc + c2);
    rtl_real rp = (nk2 * c2 - two_nc + RTL_R(1.0)) / (nk2 * c2 + two_nc + RTL_R(1.0));
    return RTL_R(0.5) * (rs + rp);
}

static int sample(const rtl_bsdf *b, const rtl_surface *s, rtl_medium medium, rtl_real u1, rtl_real u2,
                  rtl_bsdf_sample *out)
{
    rtl_real cos_i = rtl_maxf(RTL_R(0.0), v3_dot(s->n, s->wo));
    rtl_real fr = rtl_fresnel_conductor(cos_i, b->eta, b->k);
    rtl_reflection_lobe(b, s, medium, b->mirror, fr, u1, u2, out);
    return 1;
}

const rtl_bsdf_type rtl_bsdf_conductor = {
    .name = "conductor",
    .description = "reflection weighted by the conductor Fresnel term of n + ik, tinted by MirrorReflectance",
    .flags = RTL_BSDF_SPECULAR,
    .stage = RTL_STAGE_CONDUCTOR,
    .eval = rtl_bsdf_no_eval,
    .sample = sample,
    .pdf = rtl_bsdf_no_pdf,
};
