/* Blinn-Phong with point lights and hard shadows: the course's local model,
 * and the base term of every other material. */
#include "materials/shading.h"

rtl_vec3 rtl_shade_blinn_phong(const rtl_tracer *tr, const rtl_surface *s)
{
    const struct rtl_scene *sc = tr->scene;
    const rtl_material *m = s->material;
    rtl_vec3 c = v3_mul(m->ambient, sc->ambient_light);
    if (tr->stage < RTL_STAGE_DIFFUSE)
        return c;
    for (int i = 0; i < sc->nlights; i++) {
        const rtl_point_light *l = &sc->lights[i];
        rtl_vec3 to_light = v3_sub(l->position, s->p);
        rtl_real d2 = v3_dot(to_light, to_light);
        rtl_vec3 wi = v3_scale(to_light, rtl_shading_rsqrt(tr, d2));
        rtl_real cos_theta = v3_dot(s->n, wi);
        /* A light behind the surface lights neither term. */
        if (cos_theta <= RTL_R(0.0))
            continue;
        if (tr->stage >= RTL_STAGE_SHADOWS) {
            rtl_vec3 from = tr->bugs & RTL_BUG_NO_SHADOW_EPSILON ? s->p : rtl_spawn_ray(tr, s, wi).o;
            if (rtl_occluded(tr, from, l->position))
                continue;
        }
        rtl_vec3 e = v3_scale(l->intensity, RTL_R(1.0) / d2);
        rtl_vec3 h = rtl_shading_normalize(tr, v3_add(wi, s->wo));
        rtl_real cos_h = rtl_maxf(RTL_R(0.0), v3_dot(s->n, h)), spec = RTL_R(0.0);
        if (tr->stage >= RTL_STAGE_SPECULAR)
            spec = tr->fast ? rtl_fast_pow(cos_h, m->phong_exponent) : rtl_pow(cos_h, m->phong_exponent);
        c = v3_add(c, v3_mul(v3_add(v3_scale(m->diffuse, cos_theta), v3_scale(m->specular, spec)), e));
    }
    return c;
}
