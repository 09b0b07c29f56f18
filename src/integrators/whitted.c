/* The Whitted integrator of the course (homeworks 1-3): at each hit the
 * ambient term and each light's BRDF term behind a shadow ray, then the
 * material's specular lobes (mirror, conductor, dielectric, perturbed by
 * Roughness) followed up to the recursion limit; Beer's law on the rays
 * inside a dielectric. Its paths queue by lobe: reflected rays, then
 * refracted ones; a bounce draws one sampler dimension of its own (the
 * glossy point), then the lights'. */
#include "integrators/direct.h"
#include "integrators/direct_lanes.h"
#include "textures/decal.h"
#include "util/bits.h"

enum { QUEUE_REFLECTED, QUEUE_REFRACTED, QUEUES };
enum { DIM_GLOSSY, DIMS };

/* The course's local light: ambient, then the BRDF term of every light
 * whose stage is reached. */
static rtl_vec3 local_light(const rtl_shading *h)
{
    const struct rtl_scene *sc = h->tr->scene;
    rtl_vec3 c = v3_mul(h->b->ka, sc->ambient_light);
    if (h->tr->stage < RTL_STAGE_DIFFUSE || h->lights_queued)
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
 * lights' points drawn already where drawn_lights says, or their
 * segments queued already (`queued`: rtl_shading).
 * Inlined into each caller, so that shade_surface's constant "none"
 * folds away the test of each light sample (as the weigh argument of
 * rtl_light_of does). */
static inline __attribute__((always_inline)) rtl_vec3 shade_bsdf(const rtl_tracer *tr, rtl_queues *q,
                                                                 const rtl_path *p, rtl_surface *s,
                                                                 const rtl_bsdf *b, rtl_vec3 weight,
                                                                 const rtl_light_sample *drawn,
                                                                 unsigned drawn_lights, int queued)
{
    const rtl_shading h = {tr, q, s, b, p->slot, weight, RTL_R(1.0), drawn, drawn_lights, queued};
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
    return b.replaced ? b.replacement : shade_bsdf(tr, q, p, s, &b, weight, NULL, 0, 0);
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

/* A packet's direct light in lanes (direct_lanes.h): each light's
 * segment and light for every hit at once, then queued hit by hit in the
 * lights' order, as each hit's shading would queue them. At most
 * LANE_LIGHTS lights, and only for a packet of LANES_MIN specular hits
 * or more: the copies in and out are the same for a packet of one
 * (without the minimum, hw1's simple took 31.8 ms for 29.0 on two
 * threads; spheres_dof, whose packets are full, the same). */
enum { LANE_LIGHTS = 4, LANES_MIN = 8 };
typedef struct lane_lights {
    rtl_direct_out out[LANE_LIGHTS];
    unsigned front[LANE_LIGHTS];    /* the hits light i is in front of */
    rtl_ray_kind kind[LANE_LIGHTS]; /* light i's segments' */
    unsigned taken;                 /* the lights at their stage */
} lane_lights;

/* Whether every material is the course's Blinn-Phong with a specular
 * term: where the lanes pay. A hit's half vector and power are the
 * longest chain of its scalar light (two square roots and three
 * divisions where a diffuse hit has one and two), and that is what the
 * lanes shorten; on diffuse hits their copies in and out cost more than
 * they save (cornellbox_area 4-7 % slower with every Blinn-Phong hit in
 * lanes), and in a scene of a few specular materials (the Cornell boxes)
 * a packet rarely has enough specular hits to fill them, while its
 * shading in a batch costs 3 % (cornellbox_brushed_metal). */
static int all_specular(const struct rtl_scene *sc)
{
    for (int m = 0; m < sc->nmaterials; m++) {
        const rtl_material *mat = &sc->materials[m];
        rtl_vec3 ks = mat->specular_reflectance;
        if (mat->brdf != &rtl_bsdf_blinn_phong || (ks.x == RTL_R(0.0) && ks.y == RTL_R(0.0) && ks.z == RTL_R(0.0)))
            return 0;
    }
    return 1;
}

/* The lights a hit takes, as bits, where the lanes work them out: 0
 * where they would not pay, or where a light takes several samples or a
 * setting changes the segment or the BRDF (fast-math, the scaled offset,
 * the bugs of the shadow epsilon and of a time per ray): those hits are
 * shaded one at a time. */
static unsigned lights_laned(const rtl_tracer *tr)
{
    const struct rtl_scene *sc = tr->scene;
    if (tr->fast || tr->stage < RTL_STAGE_SHADOWS || tr->offset != RTL_OFFSET_FIXED ||
        tr->bugs & (RTL_BUG_NO_SHADOW_EPSILON | RTL_BUG_TIME_PER_RAY) || sc->nlights > LANE_LIGHTS ||
        !all_specular(sc))
        return 0;
    unsigned taken = 0;
    for (int i = 0; i < sc->nlights; i++) {
        if ((int)tr->stage < sc->lights[i].type->stage)
            continue;
        if (rtl_light_parts(tr, &sc->lights[i]) != 1)
            return 0;
        taken |= 1u << i;
    }
    return taken;
}

/* The segments of lights `taken` (lights_laned) for the hits of `lit`
 * whose BRDF is the course's Blinn-Phong with its specular term on, into
 * *ll; each light's point drawn already where drawn_lights says, else
 * drawn here as rtl_light_part draws it. Returns the hits done, which
 * then take no light of their own; none where fewer than LANES_MIN are,
 * or the queue has no room for their segments. */
static unsigned lights_in_lanes(rtl_tracer *tr, rtl_queues *q, const rtl_path *paths, const rtl_surface *s,
                                const rtl_bsdf *b, const rtl_vec3 *kept, unsigned lit,
                                rtl_pixel_sampler *const *samplers, rtl_light_sample drawn[][RTL_DRAWN_MAX],
                                unsigned drawn_lights, unsigned taken, lane_lights *ll)
{
    const struct rtl_scene *sc = tr->scene;
    unsigned lanes = 0;
    for (unsigned m = lit; m; m &= m - 1) {
        int k = __builtin_ctz(m);
        lanes |= (unsigned)(b[k].brdf == &rtl_bsdf_blinn_phong && b[k].lobe_ks) << k;
    }
    int nlanes = rtl_popcount(lanes);
    if (nlanes < LANES_MIN || !rtl_queue_shadows_room(q, (size_t)nlanes * (size_t)sc->nlights))
        return 0;
    ll->taken = taken;
    /* The lanes not done hold the first hit's values: every lane computes on a hit. */
    int from[RTL_DIRECT_LANES], k0 = __builtin_ctz(lanes);
    for (int k = 0; k < RTL_DIRECT_LANES; k++)
        from[k] = lanes >> k & 1 ? k : k0;
    rtl_direct_lanes in;
    in.eps = sc->shadow_eps;
    in.ks_on = (1u << RTL_DIRECT_LANES) - 1; /* every lane's hit has its specular term on */
#define LANE(field, k, v) (in.field[0][k] = (v).x, in.field[1][k] = (v).y, in.field[2][k] = (v).z)
    for (int k = 0; k < RTL_DIRECT_LANES; k++) {
        const rtl_surface *h = &s[from[k]];
        const rtl_bsdf *f = &b[from[k]];
        LANE(p, k, h->p), LANE(n, k, h->n), LANE(ng, k, h->ng), LANE(wo, k, h->wo);
        LANE(kd, k, f->kd), LANE(ks, k, f->ks), LANE(weight, k, v3_mul(paths[from[k]].weight, kept[from[k]]));
        in.exponent[k] = f->exponent;
    }
    for (unsigned m = taken; m; m &= m - 1) {
        int i = __builtin_ctz(m);
        const rtl_light *l = &sc->lights[i];
        /* The points of the hits done, drawn once each; the other lanes copy the first's. */
        for (unsigned d = lanes; d; d &= d - 1) {
            int k = __builtin_ctz(d);
            rtl_light_sample ls;
            if (i < RTL_DRAWN_MAX && drawn_lights >> i & 1)
                ls = drawn[k][i];
            else
                tr->sampler = samplers[k], ls = rtl_light_draw(tr, &s[k], l, 1, 0, DIMS);
            LANE(at, k, rtl_vec3_of(ls.at)), LANE(intensity, k, rtl_vec3_of(ls.intensity));
        }
        for (unsigned d = ~lanes & ((1u << RTL_DIRECT_LANES) - 1); d; d &= d - 1)
            for (int c = 0, k = __builtin_ctz(d); c < 3; c++)
                in.at[c][k] = in.at[c][k0], in.intensity[c][k] = in.intensity[c][k0];
        ll->front[i] = rtl_direct_lanes_run(samplers[k0]->isa, &in, lanes, &ll->out[i]);
        ll->kind[i] = l->type->flags & RTL_LIGHT_DELTA ? RTL_RAY_SHADOW : RTL_RAY_AREA_SHADOW;
    }
#undef LANE
    return lanes;
}

/* Hit k's segments from lights_in_lanes, queued in the lights' order (as
 * its shading would queue them). */
static void queue_lanes(rtl_queues *q, const rtl_path *p, const rtl_surface *s, int k, const lane_lights *ll)
{
    for (unsigned m = ll->taken; m; m &= m - 1) {
        int i = __builtin_ctz(m);
        if (!(ll->front[i] >> k & 1))
            continue;
        const rtl_direct_out *o = &ll->out[i];
        rtl_shadow *sh = rtl_queue_shadow(q); /* room made by lights_in_lanes */
        sh->seg.o = v3(o->o[0][k], o->o[1][k], o->o[2][k]);
        sh->seg.d = v3(o->d[0][k], o->d[1][k], o->d[2][k]);
        sh->seg.time = s->time;
        sh->light = v3(o->light[0][k], o->light[1][k], o->light[2][k]);
        sh->slot = p->slot, sh->key = (uint32_t)i, sh->kind = ll->kind[i];
    }
}

/* The hits of `todo` shaded in order (shade_n), the segments of those of
 * `laned` queued from the lanes first. Inlined, so that the copy without
 * lanes folds their test away. */
static inline __attribute__((always_inline)) void
shade_each(rtl_tracer *tr, rtl_queues *q, const rtl_path *paths, rtl_surface *s, const rtl_bsdf *b,
           const rtl_vec3 *kept, rtl_pixel_sampler *const *samplers, rtl_light_sample drawn[][RTL_DRAWN_MAX],
           unsigned todo, unsigned lit, unsigned lights, unsigned laned, const lane_lights *ll, rtl_vec3 *out)
{
    for (unsigned m = todo; m; m &= m - 1) {
        int k = __builtin_ctz(m);
        tr->sampler = samplers[k];
        if (laned >> k & 1)
            queue_lanes(q, &paths[k], &s[k], k, ll);
        rtl_vec3 c = shade_bsdf(tr, q, &paths[k], &s[k], &b[k], v3_mul(paths[k].weight, kept[k]), drawn[k],
                                lit >> k & 1 ? lights : 0, laned >> k & 1);
        out[k] = v3_mul(c, kept[k]);
    }
}

/* shade_each with the packet's light in lanes, where lights_in_lanes
 * takes it (returns 1; else 0 and nothing is shaded). Out of line, with
 * the lanes' 4.6 KiB on its own frame: the packets that shade without
 * them (every packet of most scenes) run the code they ran before. */
static __attribute__((noinline)) int shade_in_lanes(rtl_tracer *tr, rtl_queues *q, const rtl_path *paths,
                                                    rtl_surface *s, const rtl_bsdf *b, const rtl_vec3 *kept,
                                                    rtl_pixel_sampler *const *samplers,
                                                    rtl_light_sample drawn[][RTL_DRAWN_MAX], unsigned todo,
                                                    unsigned lit, unsigned lights, unsigned taken, rtl_vec3 *out)
{
    lane_lights ll;
    unsigned laned = lights_in_lanes(tr, q, paths, s, b, kept, lit, samplers, drawn, lights, taken, &ll);
    if (!laned)
        return 0;
    shade_each(tr, q, paths, s, b, kept, samplers, drawn, todo, lit, lights, laned, &ll, out);
    return 1;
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
    unsigned lights = rtl_lights_drawn(tr), laned_lights = lights_laned(tr);
    if (!lights && !laned_lights) {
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
    if (!(lit && laned_lights &&
          shade_in_lanes(tr, q, paths, s, b, kept, samplers, drawn, todo, lit, lights, laned_lights, out)))
        shade_each(tr, q, paths, s, b, kept, samplers, drawn, todo, lit, lights, 0, NULL, out);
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
