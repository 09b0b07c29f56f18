/* Perfect mirror: MirrorReflectance times the reflection (perturbed by
 * Roughness), beside the material's BRDF. */
#include "materials/bsdf.h"

static int sample(const rtl_bsdf *b, const rtl_surface *s, rtl_medium medium, rtl_real u1, rtl_real u2,
                  rtl_bsdf_sample *out)
{
    rtl_vec3 r = rtl_glossy_dir(b, v3_reflect(v3_neg(s->wo), s->n), u1, u2);
    *out = (rtl_bsdf_sample){r, b->mirror, RTL_R(1.0), RTL_R(0.0), b->glossy ? RTL_R(1.0) : RTL_R(0.0),
                             RTL_RAY_REFLECTION, medium};
    return 1;
}

const rtl_bsdf_type rtl_bsdf_mirror = {
    .name = "mirror",
    .description = "perfect (or Roughness-perturbed) reflection tinted by MirrorReflectance",
    .flags = RTL_BSDF_SPECULAR,
    .stage = RTL_STAGE_MIRROR,
    .eval = rtl_bsdf_no_eval,
    .sample = sample,
    .pdf = rtl_bsdf_no_pdf,
};
