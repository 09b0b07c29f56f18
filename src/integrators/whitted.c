/* The Whitted integrator of the course (homeworks 1-3): at each hit the
 * ambient term and each light's BRDF term behind a shadow ray, then the
 * material's specular lobes (mirror, conductor, dielectric, perturbed by
 * Roughness) followed up to the recursion limit; Beer's law on the rays
 * inside a dielectric. Its paths queue by lobe: reflected rays, then
 * refracted ones; a bounce draws one sampler dimension of its own (the
 * glossy point), then the lights'. */
#include "integrators/direct.h"
#include "textures/decal.h"

enum { QUEUE_REFLECTED, QUEUE_REFRACTED, QUEUES };
enum { DIM_GLOSSY, DIMS };

/* The course's local light: ambient, then the BRDF term of every light
 * whose stage is reached. */
static rtl_vec3 local_light(const rtl_shading *h)
{
    const struct rtl_scene *sc = h->tr->scene;
    rtl_vec3 c = v3_mul(h->b->ka, sc->ambient_light);
    if (h->tr->stage < RTL_STAGE_DIFFUSE)
        return c;
    for (int i = 0; i < sc->nlights; i++)
        if ((int)h->tr->stage >= sc->lights[i].type->stage)
            c = v3_add(c, rtl_light_of(h, &sc->lights[i], i, DIMS, NULL));
    return c;
}

/* A lobe's ray, whose radiance the hit adds scaled by its weight and
 * share: queued with that weight (then 0), or traced now. */
static rtl_vec3 follow(const rtl_shading *h, const rtl_bsdf_sample *lobe)
{
    const rtl_tracer *tr = h->tr;
    rtl_ray r = lobe->side == RTL_R(0.0) ? rtl_spawn_ray(tr, h->s, lobe->wi)
                                         : rtl_spawn_ray_side(tr, h->s, lobe->wi, lobe->side);
    const rtl_vec3 weight = h->q ? v3_mul(h->weight, v3_scale(lobe->weight, lobe->share)) : v3(1, 1, 1);
    rtl_path *queued = h->q ? rtl_queue_path(h->q, lobe->kind == RTL_RAY_REFRACTION ? QUEUE_REFRACTED : QUEUE_REFLECTED)
                            : NULL;
    rtl_path next, *out = queued ? queued : &next;
    rtl_path_set(out, r, weight, lobe->medium, h->slot, h->s->depth + 1, lobe->kind, RTL_R(0.0), h->s->p, h->s->n);
    if (queued)
        return v3(0, 0, 0);
    /* No queue, or no room in it: the whole subtree now, its own rays not queued. */
    return v3_scale(v3_mul(lobe->weight, rtl_integrator_radiance(tr, &next)), lobe->share);
}

/* A hit of BSDF b shaded: local light, its own light, its lobes; the
 * lights' points drawn already where drawn_lights says (rtl_shading).
 * Inlined into each caller, so that shade_surface's constant "none"
 * folds away the test of each light sample (as the weigh argument of
 * rtl_light_of does). */
static inline __attribute__((always_inline)) rtl_vec3 shade_bsdf(const rtl_tracer *tr, rtl_queues *q,
                                                                 const rtl_path *p, rtl_surface *s,
                                                                 const rtl_bsdf *b, rtl_vec3 weight,
                                                                 const rtl_light_sample *drawn,
                                                                 unsigned drawn_lights)
{
    const rtl_shading h = {tr, q, s, b, p->slot, weight, RTL_R(1.0), drawn, drawn_lights};
    rtl_vec3 c = b->local ? local_light(&h) : v3(0, 0, 0);
    /* An emitter's own light (homework 6), from either side. */
    const rtl_vec3 e = s->material->emission;
    if (e.x != RTL_R(0.0) || e.y != RTL_R(0.0) || e.z != RTL_R(0.0))
        c = v3_add(c, e);
    if (!b->specular || s->depth >= tr->max_depth)
        return c;
    rtl_real u1 = RTL_R(0.5), u2 = RTL_R(0.5);
    if (b->glossy)
        rtl_surface_sample(tr, s, DIM_GLOSSY, &u1, &u2);
    rtl_bsdf_sample lobes[RTL_BSDF_SAMPLES];
    int n = b->specular->sample(b, s, p->medium, u1, u2, lobes);
    for (int i = 0; i < n; i++)
        c = v3_add(c, follow(&h, &lobes[i]));
    return c;
}

static void bsdf_of(const rtl_tracer *tr, rtl_surface *s, rtl_bsdf *b)
{
    const rtl_bsdf_options o = {tr->stage, tr->fast, tr->bugs, tr->scene, tr->texture_filter};
    rtl_bsdf_at(s, &o, b);
}

static rtl_vec3 shade_surface(const rtl_tracer *tr, rtl_queues *q, const rtl_path *p, rtl_surface *s,
                              rtl_vec3 weight)
{
    rtl_bsdf b;
    bsdf_of(tr, s, &b);
    return b.replaced ? b.replacement : shade_bsdf(tr, q, p, s, &b, weight, NULL, 0);
}

static rtl_vec3 shade(const rtl_tracer *tr, rtl_queues *q, const rtl_path *p, const rtl_hit *hit)
{
    rtl_vec3 behind;
    if (!hit)
        return p->depth == 0 && rtl_texture_background(tr->scene, tr->camera, &p->ray, &behind)
                   ? behind
                   : rtl_lights_escaped(tr->scene, &p->ray, &tr->light_opt);
    return rtl_shade_hit(tr, q, p, hit, shade_surface);
}

/* shade for a packet's paths, a step at a time where a sampled light
 * lights them: every hit's shading point and BSDF; then the lights'
 * points of all the hits that take local light, drawn in the sampler's
 * lanes (a hit's own point waited on its draw, square root and
 * divisions before its shading could go on: here the hits' chains
 * overlap); then each hit shaded, in order. Without one, each path
 * shaded alone (drawing a delta light's point first gained nothing and
 * cost the batch's copies: spheres_dof 3 % slower). */
static void shade_n(rtl_tracer *tr, rtl_queues *q, const rtl_path *paths, const rtl_hit *hits, unsigned found, int n,
                    rtl_pixel_sampler *const *samplers, rtl_vec3 *out)
{
    unsigned lights = rtl_lights_drawn(tr);
    if (!lights) {
        for (int k = 0; k < n; k++) {
            tr->sampler = samplers[k];
            out[k] = shade(tr, q, &paths[k], found >> k & 1 ? &hits[k] : NULL);
        }
        return;
    }
    rtl_surface s[RTL_RAYS_MAX];
    rtl_bsdf b[RTL_RAYS_MAX];
    rtl_vec3 kept[RTL_RAYS_MAX];
    rtl_light_sample drawn[RTL_RAYS_MAX][RTL_DRAWN_MAX];
    unsigned todo = 0, lit = 0;
    for (int k = 0; k < n; k++) {
        tr->sampler = samplers[k];
        if (!(found >> k & 1) || tr->stage == RTL_STAGE_HIT) {
            out[k] = shade(tr, q, &paths[k], found >> k & 1 ? &hits[k] : NULL);
            continue;
        }
        kept[k] = rtl_hit_point(tr, &paths[k], &hits[k], &s[k]);
        bsdf_of(tr, &s[k], &b[k]);
        if (b[k].replaced) {
            out[k] = v3_mul(b[k].replacement, kept[k]);
            continue;
        }
        todo |= 1u << k;
        lit |= (unsigned)(b[k].local && tr->stage >= RTL_STAGE_DIFFUSE) << k;
    }
    for (unsigned m = lit ? lights : 0; m; m &= m - 1) {
        int i = __builtin_ctz(m);
        rtl_light_draw_n(tr, s, &tr->scene->lights[i], lit, n, DIMS, samplers, &drawn[0][i], RTL_DRAWN_MAX);
    }
    for (unsigned m = todo; m; m &= m - 1) {
        int k = __builtin_ctz(m);
        tr->sampler = samplers[k];
        rtl_vec3 c = shade_bsdf(tr, q, &paths[k], &s[k], &b[k], v3_mul(paths[k].weight, kept[k]), drawn[k],
                                lit >> k & 1 ? lights : 0);
        out[k] = v3_mul(c, kept[k]);
    }
}

const rtl_integrator rtl_integrator_whitted = {
    .name = "whitted",
    .description = "the course's ray tracer: local light behind shadow rays, then mirror, conductor and "
                   "dielectric lobes up to MaxRecursionDepth",
    .queues = QUEUES,
    .bounce_dims = DIMS,
    .wavefront = 1,
    .shade = shade,
    .shade_n = shade_n,
};
