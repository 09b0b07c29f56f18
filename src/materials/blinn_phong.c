/* Blinn-Phong with point lights and area lights, behind hard shadow rays:
 * the course's local model, and the base term of every other material. */
#include "materials/shading.h"
#include "render/queue.h"

/* The way from the surface to a light point at `at`: its unit direction,
 * squared distance and cosine; 0 when the light is behind the surface,
 * where it lights neither term. */
typedef struct light_way {
    rtl_vec3 wi;
    rtl_real d2, cos_theta;
} light_way;

static int light_way_of(const rtl_tracer *tr, const rtl_surface *s, rtl_vec3 at, light_way *w)
{
    rtl_vec3 to_light = v3_sub(at, s->p);
    w->d2 = v3_dot(to_light, to_light);
    w->wi = v3_scale(to_light, rtl_shading_rsqrt(tr, w->d2));
    w->cos_theta = v3_dot(s->n, w->wi);
    return w->cos_theta > RTL_R(0.0);
}

/* The shadow segment to it, as rtl_occluded traces it: one spawned ray
 * gives its origin and its time (the time-per-ray bug draws one time a
 * spawned ray, not two). */
static rtl_ray shadow_segment(const rtl_tracer *tr, const rtl_surface *s, rtl_vec3 at, const light_way *w)
{
    rtl_ray shadow = rtl_spawn_ray(tr, s, w->wi);
    rtl_vec3 from = tr->bugs & RTL_BUG_NO_SHADOW_EPSILON ? s->p : shadow.o;
    return (rtl_ray){from, v3_sub(at, from), shadow.time};
}

/* The diffuse and specular light arriving from a point at `at` of
 * intensity `intensity` (W/sr: falls off as 1/d^2), unless the segment to
 * it is blocked. Under the wavefront (tr->defer) the segment is queued
 * with its light times share (the part of the returned light the caller
 * keeps), keyed by the light (key) to trace with the other segments to
 * it, and nothing is returned now. */
static rtl_vec3 light_from(const rtl_tracer *tr, const rtl_surface *s, rtl_vec3 at, rtl_vec3 intensity,
                           rtl_ray_kind kind, uint32_t key, rtl_real share)
{
    const rtl_material *m = s->material;
    light_way w;
    if (!light_way_of(tr, s, at, &w))
        return v3(0, 0, 0);
    int shadows = tr->stage >= RTL_STAGE_SHADOWS;
    int now = !tr->defer || tr->defer->shadows_tested; /* the segment tested here, not later */
    rtl_ray seg = {0};
    if (shadows) {
        seg = shadow_segment(tr, s, at, &w);
        if (now && rtl_occluded(tr, seg.o, at, seg.time, kind))
            return v3(0, 0, 0);
    }
    rtl_vec3 e = v3_scale(intensity, RTL_R(1.0) / w.d2);
    rtl_real spec = RTL_R(0.0);
    /* A material without specular reflectance skips the half vector and
     * the power: ks x (n.h)^p is exactly 0 for it (the power is at most 1). */
    if (tr->stage >= RTL_STAGE_SPECULAR && (m->specular.x != RTL_R(0.0) || m->specular.y != RTL_R(0.0) ||
                                            m->specular.z != RTL_R(0.0))) {
        rtl_vec3 h = rtl_shading_normalize(tr, v3_add(w.wi, s->wo));
        rtl_real cos_h = rtl_maxf(RTL_R(0.0), v3_dot(s->n, h));
        spec = tr->fast ? rtl_fast_pow(cos_h, m->phong_exponent) : rtl_pow(cos_h, m->phong_exponent);
    }
    rtl_vec3 light = v3_mul(v3_add(v3_scale(m->diffuse, w.cos_theta), v3_scale(m->specular, spec)), e);
    if (shadows && tr->defer) {
        if (rtl_queue_shadow(tr->defer, &seg, kind, key, v3_scale(light, share)))
            return v3(0, 0, 0);
        if (!now && rtl_occluded(tr, seg.o, at, seg.time, kind)) /* no room in the queue: now */
            return v3(0, 0, 0);
    }
    return light;
}

/* Point k of `parts` of area light a for this sample (the centre before
 * the area-light stage), and its intensity as a point light: Radiance *
 * Size^2 * |cos theta_light| (the course's rule: the square lights both
 * of its sides). */
static rtl_vec3 area_point(const rtl_tracer *tr, const rtl_surface *s, const rtl_area_light *a, int i, uint32_t parts,
                           uint32_t k, rtl_vec3 *intensity)
{
    rtl_real xi1 = RTL_R(0.5), xi2 = RTL_R(0.5);
    if (tr->stage >= RTL_STAGE_AREA)
        rtl_surface_sample_part(tr, s, RTL_DIM_AREA + (uint32_t)i, parts, k, &xi1, &xi2);
    rtl_vec3 at = v3_madd(v3_madd(a->position, a->u, (xi1 - RTL_R(0.5)) * a->size), a->v, (xi2 - RTL_R(0.5)) * a->size);
    rtl_vec3 to_surface = v3_sub(s->p, at);
    rtl_real d = v3_len(to_surface);
    rtl_real cos_l = tr->bugs & RTL_BUG_AREA_LIGHT_NO_COSINE ? RTL_R(1.0)
                     : d > RTL_R(0.0)                     ? rtl_fabs(v3_dot(a->normal, to_surface)) / d
                                                          : RTL_R(0.0);
    *intensity = v3_scale(a->radiance, a->size * a->size * cos_l);
    return at;
}

static rtl_vec3 area_point_from(const rtl_tracer *tr, const rtl_surface *s, const rtl_area_light *a, int i,
                                uint32_t parts, uint32_t k)
{
    rtl_vec3 intensity, at = area_point(tr, s, a, i, parts, k, &intensity);
    return light_from(tr, s, at, intensity, RTL_RAY_AREA_SHADOW, (uint32_t)(tr->scene->nlights + i),
                      RTL_R(1.0) / (rtl_real)parts);
}

/* Area light i's light: the mean of light_samples shadow rays to it, the
 * parts of one sample (the pixel's samples' parts stratified together),
 * or one at the centre before the area-light stage: they would agree. */
static rtl_vec3 area_light_from(const rtl_tracer *tr, const rtl_surface *s, const rtl_area_light *a, int i)
{
    uint32_t parts = tr->stage >= RTL_STAGE_AREA && tr->light_samples > 1 ? (uint32_t)tr->light_samples : 1;
    if (parts == 1)
        return area_point_from(tr, s, a, i, 1, 0);
    rtl_vec3 sum = v3(0, 0, 0);
    for (uint32_t k = 0; k < parts; k++)
        sum = v3_add(sum, area_point_from(tr, s, a, i, parts, k));
    return v3_scale(sum, RTL_R(1.0) / (rtl_real)parts);
}

rtl_vec3 rtl_shade_blinn_phong(const rtl_tracer *tr, const rtl_surface *s)
{
    const struct rtl_scene *sc = tr->scene;
    rtl_vec3 c = v3_mul(s->material->ambient, sc->ambient_light);
    if (tr->stage < RTL_STAGE_DIFFUSE)
        return c;
    for (int i = 0; i < sc->nlights; i++)
        c = v3_add(c, light_from(tr, s, sc->lights[i].position, sc->lights[i].intensity, RTL_RAY_SHADOW,
                                 (uint32_t)i, RTL_R(1.0)));
    for (int i = 0; i < sc->nareas; i++)
        c = v3_add(c, area_light_from(tr, s, &sc->area_lights[i], i));
    return c;
}
