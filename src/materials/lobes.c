/* What the specular kinds share: the course's Roughness perturbation of a
 * lobe, and the zero eval and pdf of delta lobes. (Apart from
 * material.c's tables, which list the kinds.) */
#include "materials/bsdf.h"

rtl_vec3 rtl_glossy_dir(const rtl_bsdf *b, rtl_vec3 r, rtl_real u1, rtl_real u2)
{
    if (!b->glossy)
        return r;
    rtl_vec3 u, v;
    v3_basis(v3_normalize(r), &u, &v);
    rtl_real rough = b->roughness;
    return v3_normalize(v3_madd(v3_madd(r, u, rough * (u1 - RTL_R(0.5))), v, rough * (u2 - RTL_R(0.5))));
}

rtl_vec3 rtl_bsdf_no_eval(const rtl_bsdf *b, const rtl_surface *s, rtl_vec3 wi, rtl_real cos_i)
{
    (void)b, (void)s, (void)wi, (void)cos_i;
    return v3(0, 0, 0);
}

rtl_real rtl_bsdf_no_pdf(const rtl_bsdf *b, const rtl_surface *s, rtl_vec3 wi)
{
    (void)b, (void)s, (void)wi;
    return RTL_R(0.0);
}
