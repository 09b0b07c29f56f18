/* Direct light at a hit, as the integrators in this folder share it: a
 * point each light gives for this sample, the BRDF's light from it, and
 * the shadow segment that tests it, queued on the wave's queues or
 * tested at once. Inline, so that each integrator's constant arguments
 * (its dimensions, no weighing) fold away: the ray tracer's shading runs
 * as it did before the path tracer shared it. */
#ifndef RTL_DIRECT_H
#define RTL_DIRECT_H

#include "integrators/integrator.h"
#include "materials/bsdf.h"

/* The way from the surface to a light point at `at`: its unit direction,
 * squared distance and cosine; 0 when the light is behind the surface,
 * where it lights neither term. */
typedef struct rtl_light_way {
    rtl_vec3 wi;
    rtl_real d2, cos_theta;
} rtl_light_way;

static inline int rtl_light_way_of(const rtl_tracer *tr, const rtl_surface *s, rtl_vec3 at, rtl_light_way *w)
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
static inline rtl_ray rtl_shadow_segment(const rtl_tracer *tr, const rtl_surface *s, rtl_vec3 at,
                                         const rtl_light_way *w)
{
    rtl_ray shadow = rtl_spawn_ray(tr, s, w->wi);
    rtl_vec3 from = tr->bugs & RTL_BUG_NO_SHADOW_EPSILON ? s->p : shadow.o;
    return (rtl_ray){from, v3_sub(at, from), shadow.time};
}

/* Lights whose points a queue's hits can have drawn together, before
 * each hit is shaded (rtl_lights_drawn). */
enum { RTL_DRAWN_MAX = 4 };

/* What a hit shades into: its BSDF, the path's sample and the weight its
 * queued light carries; and light i's point for it where bit i of
 * drawn_lights says it was drawn already (drawn[i]). */
typedef struct rtl_shading {
    const rtl_tracer *tr;
    rtl_queues *q;
    const rtl_surface *s;
    const rtl_bsdf *b;
    uint32_t slot;
    rtl_vec3 weight;
    rtl_real bounce_pdf_scale; /* the path tracer's: see path.c */
    const rtl_light_sample *drawn;
    unsigned drawn_lights;
    int lights_queued; /* every light's segment queued already (the ray tracer's lanes, whitted.c) */
} rtl_shading;

/* The factor light sample wi of light l, drawn with solid-angle pdf
 * pdf_light (parts of them a hit: rtl_light_of), is weighed by: the path
 * tracer's against its bounce rays; NULL, none. An argument, not a field
 * of the shading, so that the ray tracer's NULL is a constant the
 * compiler folds away (as a field it was a load and a branch per light
 * sample, and cornellbox_area 7 % slower). */
typedef rtl_real (*rtl_light_weigh)(const rtl_shading *h, const rtl_light *l, rtl_vec3 wi, rtl_real pdf_light);

/* The BRDF's light from a point at `at` sending `intensity` (W/sr: falls
 * off as 1/d^2), drawn with solid-angle pdf pdf_light (what a weigh
 * reads), unless the segment to it is blocked. With queues the
 * segment is queued with its light times share (the part of the returned
 * light the caller keeps), keyed by the light, and nothing is returned
 * now. */
static inline rtl_vec3 rtl_light_from(const rtl_shading *h, rtl_vec3 at, rtl_vec3 intensity, rtl_ray_kind kind,
                                      uint32_t key, rtl_real share, rtl_real pdf_light, rtl_light_weigh weigh)
{
    const rtl_tracer *tr = h->tr;
    rtl_light_way w;
    if (!rtl_light_way_of(tr, h->s, at, &w))
        return v3(0, 0, 0);
    rtl_real factor = RTL_R(1.0);
    if (weigh) {
        factor = weigh(h, &tr->scene->lights[key], w.wi, pdf_light);
        if (!(factor > RTL_R(0.0)))
            return v3(0, 0, 0);
    }
    int shadows = tr->stage >= RTL_STAGE_SHADOWS;
    int now = !h->q || h->q->shadows_tested; /* the segment tested here, not later */
    rtl_ray seg = {0};
    if (shadows) {
        seg = rtl_shadow_segment(tr, h->s, at, &w);
        if (now && rtl_occluded(tr, seg.o, at, seg.time, kind))
            return v3(0, 0, 0);
    }
    /* The weight folds into the falloff (factor / d^2 is 1 / d^2 exactly
     * for the ray tracer's 1): scaling the light after the BRDF's product
     * made the compiler store it and read it back across two stores, a
     * store-forwarding stall that cost cornellbox_area 7 %. */
    rtl_vec3 e = v3_scale(intensity, factor / w.d2);
    rtl_vec3 f = h->b->brdf->eval(h->b, h->s, w.wi, w.cos_theta);
#if defined(__x86_64__) && defined(__GNUC__)
    /* The BRDF's three channels in registers of their own: left to itself
     * the compiler stored the returned pair (x, y) and z apart and read
     * (y, z) back as one, a store-forwarding stall on every light sample
     * (15 % of this function's time on cornellbox_brushed_metal). */
    __asm__("" : "+x"(f.x), "+x"(f.y), "+x"(f.z));
#endif
    rtl_vec3 light = v3_mul(f, e);
    rtl_shadow *sh = shadows && h->q ? rtl_queue_shadow(h->q) : NULL;
    if (sh) {
        sh->seg.o = seg.o, sh->seg.d = seg.d, sh->seg.time = seg.time;
        sh->light = v3_mul(h->weight, v3_scale(light, share));
        sh->slot = h->slot, sh->key = key, sh->kind = kind;
        return v3(0, 0, 0);
    }
    if (shadows && h->q) {
        if (!now && rtl_occluded(tr, seg.o, at, seg.time, kind)) /* no room in the queue: now */
            return v3(0, 0, 0);
    }
    return light;
}

/* The point light l gives hit s for part k of `parts` of this sample's
 * point of its dimension (the integrator's `dims` first; the centre
 * before the area-light stage). */
static inline rtl_light_sample rtl_light_draw(const rtl_tracer *tr, const rtl_surface *s, const rtl_light *l,
                                              uint32_t parts, uint32_t k, uint32_t dims)
{
    rtl_real u1 = RTL_R(0.5), u2 = RTL_R(0.5);
    if (l->type->dims && tr->stage >= RTL_STAGE_AREA)
        rtl_surface_sample_part(tr, s, dims + l->dim, parts, k, &u1, &u2);
    return l->type->sample(l, s->p, s->n, u1, u2, &tr->light_opt);
}

/* rtl_light_draw (one part) for the hits s[k] of `lanes` among a packet
 * of n, their samples' samplers samplers[k], into out[k * stride]: the
 * draws in the sampler's lanes where the packet is whole and its
 * samplers one array from samplers[0] (rtl_sample_2d_n reads all 16) and
 * the hits at one depth (a packet of camera rays), then the points one
 * after another. */
static inline void rtl_light_draw_n(rtl_tracer *tr, const rtl_surface *s, const rtl_light *l, unsigned lanes, int n,
                                    uint32_t dims, rtl_pixel_sampler *const *samplers, rtl_light_sample *out,
                                    int stride)
{
    _Static_assert(RTL_RAYS_MAX == 16, "rtl_sample_2d_n's lanes");
    rtl_real u1[RTL_RAYS_MAX], u2[RTL_RAYS_MAX];
    int k0 = __builtin_ctz(lanes), along = n == RTL_RAYS_MAX && l->type->dims && tr->stage >= RTL_STAGE_AREA;
    for (int k = 0; along && k < n; k++)
        along = samplers[k] == samplers[0] + k;
    for (unsigned m = lanes; m; m &= m - 1)
        along &= s[__builtin_ctz(m)].depth == s[k0].depth;
    if (along)
        rtl_sample_2d_n(samplers[0], lanes, rtl_dim_bounce(s[k0].depth, dims + l->dim, tr->bounce_dims), u1, u2);
    for (unsigned m = lanes; m; m &= m - 1) {
        int k = __builtin_ctz(m);
        tr->sampler = samplers[k];
        out[k * stride] = along ? l->type->sample(l, s[k].p, s[k].n, u1[k], u2[k], &tr->light_opt)
                                : rtl_light_draw(tr, &s[k], l, 1, 0, dims);
    }
}

/* Part k of `parts` of light i's light: its point (rtl_light_draw, or
 * drawn already), weighed as weigh says. */
static inline rtl_vec3 rtl_light_part(const rtl_shading *h, const rtl_light *l, int i, uint32_t parts, uint32_t k,
                                      uint32_t dims, rtl_light_weigh weigh)
{
    const rtl_tracer *tr = h->tr;
    rtl_light_sample ls = parts == 1 && i < RTL_DRAWN_MAX && (h->drawn_lights >> i & 1u)
                              ? h->drawn[i]
                              : rtl_light_draw(tr, h->s, l, parts, k, dims);
    rtl_ray_kind kind = l->type->flags & RTL_LIGHT_DELTA ? RTL_RAY_SHADOW : RTL_RAY_AREA_SHADOW;
    return rtl_light_from(h, rtl_vec3_of(ls.at), rtl_vec3_of(ls.intensity), kind, (uint32_t)i,
                          RTL_R(1.0) / (rtl_real)parts, rtl_lanes4_w(ls.intensity), weigh);
}

/* The light samples a hit takes of light l: light_samples for a sampled
 * one from the area-light stage on, else one. */
static inline uint32_t rtl_light_parts(const rtl_tracer *tr, const rtl_light *l)
{
    return l->type->dims && tr->stage >= RTL_STAGE_AREA && tr->light_samples > 1 ? (uint32_t)tr->light_samples : 1;
}

/* Light i's light: a delta light's one point, or the mean of its parts,
 * the parts of one sample (the pixel's samples' parts stratified
 * together). */
static inline rtl_vec3 rtl_light_of(const rtl_shading *h, const rtl_light *l, int i, uint32_t dims,
                                    rtl_light_weigh weigh)
{
    uint32_t parts = rtl_light_parts(h->tr, l);
    if (parts == 1)
        return rtl_light_part(h, l, i, 1, 0, dims, weigh);
    rtl_vec3 sum = v3(0, 0, 0);
    for (uint32_t k = 0; k < parts; k++)
        sum = v3_add(sum, rtl_light_part(h, l, i, parts, k, dims, weigh));
    return v3_scale(sum, RTL_R(1.0) / (rtl_real)parts);
}

/* The sampled lights (an area light's point is a chain of a square root
 * and two divisions, a delta light's a copy) whose point a hit draws
 * one of, among the first RTL_DRAWN_MAX, as bits: what a packet's hits
 * gain by drawing together first. */
static inline unsigned rtl_lights_drawn(const rtl_tracer *tr)
{
    const struct rtl_scene *sc = tr->scene;
    unsigned m = 0;
    for (int i = 0; i < sc->nlights && i < RTL_DRAWN_MAX; i++) {
        const rtl_light *l = &sc->lights[i];
        if (l->type->dims && tr->stage >= RTL_STAGE_AREA && (int)tr->stage >= l->type->stage &&
            rtl_light_parts(tr, l) == 1)
            m |= 1u << i;
    }
    return m;
}

/* Path p's shading point at its hit, at the path's depth; returns what
 * Beer's law keeps of the light over the distance p's ray travelled
 * inside its medium ((1, 1, 1) outside one, where x 1 changes nothing). */
static inline rtl_vec3 rtl_hit_point(const rtl_tracer *tr, const rtl_path *p, const rtl_hit *hit, rtl_surface *s)
{
    rtl_surface_at(tr, &p->ray, hit, s);
    s->depth = p->depth;
    rtl_vec3 a = p->medium.absorption;
    if (a.x == RTL_R(0.0) && a.y == RTL_R(0.0) && a.z == RTL_R(0.0))
        return v3(RTL_R(1.0), RTL_R(1.0), RTL_R(1.0));
    rtl_real dist = hit->t * v3_len(p->ray.d);
    return v3(rtl_exp(-a.x * dist), rtl_exp(-a.y * dist), rtl_exp(-a.z * dist));
}

/* What an integrator does with a hit's shading point: the light it
 * sends back along p's ray, its queued rays weighed by `weight`. */
typedef rtl_vec3 (*rtl_surface_shader)(const rtl_tracer *tr, rtl_queues *q, const rtl_path *p, rtl_surface *s,
                                       rtl_vec3 weight);

/* A hit shaded by `shade`: white at the hit stage, else its shading point
 * at the path's depth, under Beer's law over the distance p's ray
 * travelled inside its medium (of all the light the hit sends back, so
 * also of what its queued rays bring). */
static inline rtl_vec3 rtl_shade_hit(const rtl_tracer *tr, rtl_queues *q, const rtl_path *p, const rtl_hit *hit,
                                     rtl_surface_shader shade)
{
    if (tr->stage == RTL_STAGE_HIT)
        return v3(RTL_R(255.0), RTL_R(255.0), RTL_R(255.0));
    rtl_surface s;
    rtl_vec3 kept = rtl_hit_point(tr, p, hit, &s);
    return v3_mul(shade(tr, q, p, &s, v3_mul(p->weight, kept)), kept);
}

#endif
