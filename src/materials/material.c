#include "materials/shading.h"

rtl_vec3 rtl_shade(const rtl_tracer *tr, const rtl_surface *s, int depth, rtl_vec3 absorption)
{
    /* Below its milestone a material is plain Blinn-Phong. */
    switch (s->material->kind) {
    case RTL_MAT_MIRROR:
        if (tr->stage >= RTL_STAGE_MIRROR)
            return rtl_shade_mirror(tr, s, depth, absorption);
        break;
    case RTL_MAT_CONDUCTOR:
        if (tr->stage >= RTL_STAGE_CONDUCTOR)
            return rtl_shade_conductor(tr, s, depth, absorption);
        break;
    case RTL_MAT_DIELECTRIC:
        if (tr->stage >= RTL_STAGE_DIELECTRIC)
            return rtl_shade_dielectric(tr, s, depth, absorption);
        break;
    case RTL_MAT_BLINN_PHONG: break;
    }
    return rtl_shade_blinn_phong(tr, s);
}
