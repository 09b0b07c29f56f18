/* Perfect mirror: MirrorReflectance times the reflection (perturbed by
 * Roughness), beside the material's BRDF. */
#include "materials/bsdf.h"

static int sample(const rtl_bsdf *b, const rtl_surface *s, rtl_medium medium, rtl_real u1, rtl_real u2,
                  rtl_bsdf_sample *out)
{
    rtl_reflection_lobe(b, s, medium, b->mirror, RTL_R(1.0), u1, u2, out);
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
