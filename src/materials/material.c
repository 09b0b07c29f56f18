#include "materials/shading.h"

/* The ray along unit direction r leaving on `side` (rtl_spawn_ray_side),
 * perturbed as the course's Roughness says; unperturbed (and on the side
 * r points to) for a smooth material or before the glossy stage. */
static rtl_ray glossy_ray(const rtl_tracer *tr, const rtl_surface *s, rtl_vec3 r, rtl_real side)
{
    rtl_real rough = s->material->roughness;
    if (!(rough > RTL_R(0.0)) || tr->stage < RTL_STAGE_GLOSSY)
        return rtl_spawn_ray(tr, s, r);
    rtl_vec3 u, v;
    rtl_real xi1, xi2;
    v3_basis(v3_normalize(r), &u, &v);
    rtl_surface_sample(tr, s, RTL_DIM_GLOSSY, &xi1, &xi2);
    rtl_vec3 d = v3_madd(v3_madd(r, u, rough * (xi1 - RTL_R(0.5))), v, rough * (xi2 - RTL_R(0.5)));
    return rtl_spawn_ray_side(tr, s, v3_normalize(d), side);
}

rtl_ray rtl_reflection_ray(const rtl_tracer *tr, const rtl_surface *s)
{
    return glossy_ray(tr, s, v3_reflect(v3_neg(s->wo), s->n), RTL_R(1.0));
}

rtl_ray rtl_refraction_ray(const rtl_tracer *tr, const rtl_surface *s, rtl_vec3 t)
{
    return glossy_ray(tr, s, t, -RTL_R(1.0));
}

rtl_vec3 rtl_shade(const rtl_tracer *tr, const rtl_surface *s, int depth, rtl_medium medium)
{
    /* Below its milestone a material is plain Blinn-Phong. */
    switch (s->material->kind) {
    case RTL_MAT_MIRROR:
        if (tr->stage >= RTL_STAGE_MIRROR)
            return rtl_shade_mirror(tr, s, depth, medium);
        break;
    case RTL_MAT_CONDUCTOR:
        if (tr->stage >= RTL_STAGE_CONDUCTOR)
            return rtl_shade_conductor(tr, s, depth, medium);
        break;
    case RTL_MAT_DIELECTRIC:
        if (tr->stage >= RTL_STAGE_DIELECTRIC)
            return rtl_shade_dielectric(tr, s, depth, medium);
        break;
    case RTL_MAT_BLINN_PHONG: break;
    }
    return rtl_shade_blinn_phong(tr, s);
}
