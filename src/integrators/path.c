/* The path tracer of homework 6 (Kajiya 1986; the estimators as pbrt-v4's
 * PathIntegrator and Veach's thesis give them): at each hit its emission
 * (an emitter's, from either side), the ambient term, light from each
 * light, and one ray onward, drawn from the BSDF, that carries the path.
 *
 * Where light is found:
 *  - lights no ray can meet (point, spot, directional, the course's
 *    AreaLight) are sampled at every hit: nothing else finds them;
 *  - emitters and environments are met by the bounce rays, and, with
 *    next-event estimation, also sampled at every hit. Both at once
 *    would count their light twice: without multiple importance sampling
 *    a bounce ray that meets one then adds nothing; with it each is
 *    weighed by the balance (or power) heuristic of the two pdfs, both
 *    by solid angle at the shading point (Veach 1997, 9.2).
 *
 * The bounce: a specular material's delta lobes (mirror, conductor,
 * dielectric, perturbed by Roughness) or the BRDF, one of them chosen by
 * the luminance of what each reflects; the BRDF by its own importance
 * sampling (ImportanceSampling) or uniformly over the hemisphere. Past
 * MinRecursionDepth bounces, Russian roulette ends a path with the chance
 * its throughput gives (pbrt's rule), the survivors divided by it; no path
 * takes more than MaxRecursionDepth bounces. The first hit sends
 * SplittingFactor rays on, each 1/N of its light.
 *
 * Every term goes on the wave's queues (render/wavefront.c) weighed by
 * the path's throughput: shadow segments, and the bounce ray on the one
 * queue, so that both render paths trace the bounce rays of a wave
 * together (in packets on the wavefront). A bounce draws two sampler
 * dimensions of its own (the direction; the lobe's choice and the
 * roulette), then the lights'. */
#include "integrators/direct.h"
#include "sample/warp.h"
#include "textures/decal.h"

enum { QUEUE_BOUNCE, QUEUES };
enum { DIM_DIRECTION, DIM_CHOICE, DIMS };

static rtl_real luminance(rtl_vec3 c) { return RTL_R(0.2126) * c.x + RTL_R(0.7152) * c.y + RTL_R(0.0722) * c.z; }
static rtl_real max_channel(rtl_vec3 c) { return rtl_maxf(c.x, rtl_maxf(c.y, c.z)); }

static int nee_on(const rtl_tracer *tr) { return tr->path.nee && tr->stage >= RTL_STAGE_PT_NEE; }
static int mis_on(const rtl_tracer *tr) { return tr->path.mis != RTL_MIS_NONE && tr->stage >= RTL_STAGE_PT_MIS; }

/* Interactions a light path may have on its way to the eye: one at the
 * direct stage, two at one bounce, then MaxRecursionDepth bounces after
 * the first hit (whose hits are lit, as the ray tracer's reflections). */
static int interactions(const rtl_tracer *tr)
{
    int full = tr->max_depth + 1;
    return tr->stage < RTL_STAGE_PT_BOUNCE ? 1 : tr->stage < RTL_STAGE_PT_PATHS && full > 2 ? 2 : full;
}

/* Whether bounce rays can meet the light (an emitter; an environment). */
static int met_by_rays(const rtl_light *l) { return (l->type->flags & RTL_LIGHT_OBJECT) || l->type->escaped; }

/* The heuristic's weight of the strategy of pdf a against the other's b. */
static rtl_real heuristic(const rtl_tracer *tr, rtl_real a, rtl_real b)
{
    if (tr->path.mis == RTL_MIS_POWER)
        a *= a, b *= b;
    return a + b > RTL_R(0.0) ? a / (a + b) : RTL_R(0.0);
}

/* The pdf a light sample's pdf is weighed as: times the hit's samples of
 * it (Veach's n_i p_i). */
static rtl_real light_pdf_scaled(const rtl_tracer *tr, const rtl_light *l, rtl_real pdf)
{
    return pdf * (rtl_real)rtl_light_parts(tr, l);
}

/* The weight of light a bounce ray brings from light l, met after a
 * bounce of pdf p->pdf: all of it after a camera ray or a delta lobe, or
 * where nothing samples the light; none where light samples alone count;
 * else the heuristic's share against the light's pdf there. */
static rtl_real met_weight(const rtl_tracer *tr, const rtl_path *p, const rtl_light *l, rtl_vec3 at, rtl_vec3 nl)
{
    if (!(p->pdf > RTL_R(0.0)) || !nee_on(tr) || (tr->bugs & RTL_BUG_MIS_DOUBLE_COUNT))
        return RTL_R(1.0);
    if (!mis_on(tr))
        return RTL_R(0.0);
    rtl_real pl = l->type->pdf(l, p->from_p, p->from_n, at, nl, &tr->light_opt);
    return heuristic(tr, p->pdf, light_pdf_scaled(tr, l, pl));
}

/* The pdf with which this hit's bounce draws wi (its share of the choice
 * and the splitting in h->bounce_pdf_scale). */
static rtl_real bounce_pdf(const rtl_shading *h, rtl_vec3 wi)
{
    if (!(v3_dot(h->s->n, wi) > RTL_R(0.0)))
        return RTL_R(0.0);
    rtl_real pdf = h->tr->path.importance ? h->b->brdf->pdf(h->b, h->s, wi) : RTL_INV_2PI;
    return pdf * h->bounce_pdf_scale;
}

/* A light sample's weight (direct.h's rtl_light_weigh). */
static rtl_real weigh(const rtl_shading *h, const rtl_light *l, rtl_vec3 wi, rtl_real pdf_light)
{
    const rtl_tracer *tr = h->tr;
    if (!met_by_rays(l))
        return RTL_R(1.0);
    if (!nee_on(tr))
        return RTL_R(0.0);
    if (!mis_on(tr) || (tr->bugs & RTL_BUG_MIS_DOUBLE_COUNT) || !(h->bounce_pdf_scale > RTL_R(0.0)))
        return RTL_R(1.0);
    return heuristic(tr, light_pdf_scaled(tr, l, pdf_light), bounce_pdf(h, wi));
}

/* What an escaped ray brings: the background image behind a camera ray,
 * the environments (each weighed as met_weight says), or without any the
 * background colour, which no light samples. */
static rtl_vec3 escaped(const rtl_tracer *tr, const rtl_path *p)
{
    const struct rtl_scene *sc = tr->scene;
    rtl_vec3 behind;
    if (p->depth == 0 && rtl_texture_background(sc, tr->camera, &p->ray, &behind))
        return behind;
    if (!sc->ninfinite)
        return sc->background;
    rtl_vec3 c = v3(0, 0, 0);
    int seen = 0;
    for (int i = 0; i < sc->nlights; i++) {
        const rtl_light *l = &sc->lights[i];
        if (!l->type->escaped || (int)tr->stage < l->type->stage)
            continue;
        rtl_real w = met_weight(tr, p, l, v3_add(p->from_p, p->ray.d), v3(0, 0, 0));
        c = v3_madd(c, l->type->escaped(l, &p->ray, &tr->light_opt), w), seen = 1;
    }
    return seen ? c : sc->background;
}

/* The hit's own light: an emitter's Radiance, weighed against its light
 * samples. */
static rtl_vec3 emitted(const rtl_tracer *tr, const rtl_path *p, const rtl_surface *s)
{
    rtl_vec3 e = s->material->emission;
    if (e.x == RTL_R(0.0) && e.y == RTL_R(0.0) && e.z == RTL_R(0.0))
        return e;
    int32_t li = tr->scene->object_light ? tr->scene->object_light[s->object] : -1;
    return li < 0 ? e : v3_scale(e, met_weight(tr, p, &tr->scene->lights[li], s->p, s->ng));
}

/* Every light's light at the hit, and the ambient term. */
static rtl_vec3 direct_light(const rtl_shading *h)
{
    const struct rtl_scene *sc = h->tr->scene;
    rtl_vec3 c = v3_mul(h->b->ka, sc->ambient_light);
    for (int i = 0; i < sc->nlights; i++)
        if ((int)h->tr->stage >= sc->lights[i].type->stage)
            c = v3_add(c, rtl_light_of(h, &sc->lights[i], i, DIMS, weigh));
    return c;
}

/* The bounce's choice between the delta lobes and the BRDF: the lobes
 * (drawn for the sample's direction) and the chance of each side. */
typedef struct bounce_choice {
    rtl_bsdf_sample lobes[RTL_BSDF_SAMPLES];
    int nlobes;
    rtl_real lobe_lum[RTL_BSDF_SAMPLES], specular; /* the chance of the lobes' side */
    rtl_real u1, u2; /* the sample's direction point, which the BRDF's side draws from too */
} bounce_choice;

static void choose(const rtl_shading *h, rtl_medium medium, rtl_real u1, rtl_real u2, bounce_choice *c)
{
    const rtl_bsdf *b = h->b;
    rtl_real ws = RTL_R(0.0), wb = RTL_R(0.0);
    c->u1 = u1, c->u2 = u2;
    c->nlobes = b->specular ? b->specular->sample(b, h->s, medium, u1, u2, c->lobes) : 0;
    for (int i = 0; i < c->nlobes; i++)
        ws += c->lobe_lum[i] = rtl_maxf(RTL_R(0.0), luminance(c->lobes[i].weight) * c->lobes[i].share);
    if (b->local)
        wb = rtl_maxf(RTL_R(0.0), luminance(b->kd)) + (b->lobe_ks ? rtl_maxf(RTL_R(0.0), luminance(b->ks)) : 0);
    c->specular = ws + wb > RTL_R(0.0) ? ws / (ws + wb) : RTL_R(0.0);
    if (ws + wb <= RTL_R(0.0))
        c->specular = -RTL_R(1.0); /* neither reflects anything: no bounce */
}

/* The BRDF's direction for (u1, u2), as the options say: into *out, 0
 * where none (below the surface). */
static int brdf_bounce(const rtl_shading *h, rtl_medium medium, rtl_real u1, rtl_real u2, rtl_bsdf_sample *out)
{
    const rtl_tracer *tr = h->tr;
    if (tr->path.importance) {
        if (!h->b->brdf->sample(h->b, h->s, medium, u1, u2, out))
            return 0;
        if (tr->bugs & RTL_BUG_PDF_MISSING_COS) /* pdf / cos taken for the pdf */
            out->weight = v3_scale(out->weight, v3_dot(h->s->n, out->wi));
        return 1;
    }
    rtl_vec3 wi = rtl_warp_to_normal(h->s->n, rtl_warp_uniform_hemisphere(u1, u2));
    rtl_real c = v3_dot(h->s->n, wi);
    if (!(c > RTL_R(0.0)))
        return 0;
    rtl_vec3 f = h->b->brdf->eval(h->b, h->s, wi, c);
    *out = (rtl_bsdf_sample){wi, v3_scale(f, RTL_R(1.0) / RTL_INV_2PI), RTL_R(1.0), RTL_INV_2PI, RTL_R(0.0),
                             RTL_RAY_REFLECTION, medium};
    return 1;
}

/* The ray onward for this sample's part k of n (the splitting), its
 * throughput factor into *bw: 2 where it is queued (written into the
 * queue's slot in place: built here and copied, it stalled store
 * forwarding), 1 where it is in *next to be traced now (no queue, or no
 * room in it), 0 where the path ends here. */
static int bounce(const rtl_shading *h, const bounce_choice *ch, rtl_medium medium, uint32_t n, uint32_t k,
                  rtl_path *next, rtl_vec3 *bw)
{
    const rtl_tracer *tr = h->tr;
    const rtl_surface *s = h->s;
    rtl_real pick = RTL_R(0.5), rr = RTL_R(0.5);
    rtl_surface_sample_part(tr, s, DIM_CHOICE, n, k, &pick, &rr);
    rtl_bsdf_sample lobe;
    rtl_real pdf;
    if (pick < ch->specular) { /* a delta lobe, by its share of the lobes' light */
        rtl_real all = ch->lobe_lum[0] + (ch->nlobes > 1 ? ch->lobe_lum[1] : RTL_R(0.0));
        int j = ch->nlobes > 1 && pick / ch->specular * all >= ch->lobe_lum[0];
        rtl_real chance = ch->specular * ch->lobe_lum[j] / all;
        if (!(chance > RTL_R(0.0)))
            return 0;
        lobe = ch->lobes[j];
        lobe.weight = v3_scale(lobe.weight, lobe.share / chance);
        pdf = RTL_R(0.0);
    } else {
        if (!brdf_bounce(h, medium, ch->u1, ch->u2, &lobe))
            return 0;
        rtl_real chance = RTL_R(1.0) - ch->specular;
        lobe.weight = v3_scale(lobe.weight, RTL_R(1.0) / chance);
        pdf = lobe.pdf * h->bounce_pdf_scale;
    }
    /* Russian roulette on the throughput the path would carry on. */
    rtl_vec3 t = v3_mul(h->weight, lobe.weight);
    if (tr->path.roulette && s->depth >= tr->path.min_depth && tr->stage >= RTL_STAGE_PT_PATHS) {
        rtl_real survive = rtl_minf(RTL_R(1.0), max_channel(t));
        if (!(rr < survive))
            return 0;
        if (!(tr->bugs & RTL_BUG_RR_NO_REWEIGHT))
            lobe.weight = v3_scale(lobe.weight, RTL_R(1.0) / survive);
    }
    *bw = v3_scale(lobe.weight, RTL_R(1.0) / (rtl_real)n);
    rtl_ray r = lobe.side == RTL_R(0.0) ? rtl_spawn_ray(tr, s, lobe.wi) : rtl_spawn_ray_side(tr, s, lobe.wi, lobe.side);
    rtl_path *queued = h->q ? rtl_queue_path(h->q, QUEUE_BOUNCE) : NULL, *out = queued ? queued : next;
    rtl_path_set(out, r, v3_mul(h->weight, *bw), lobe.medium, h->slot, s->depth + 1, lobe.kind, pdf, s->p, s->n);
    return queued ? 2 : 1;
}

/* The rays onward, queued with their throughput, or traced now: what they
 * bring (0 when queued). */
static rtl_vec3 onward(const rtl_shading *h, const bounce_choice *ch, rtl_medium medium, uint32_t n)
{
    const rtl_tracer *tr = h->tr;
    rtl_vec3 c = v3(0, 0, 0);
    for (uint32_t k = 0; k < n; k++) {
        bounce_choice split;
        if (n > 1) { /* each split ray its own direction, so its own lobes */
            rtl_real u1, u2;
            rtl_surface_sample_part(tr, h->s, DIM_DIRECTION, n, k, &u1, &u2);
            choose(h, medium, u1, u2, &split);
        }
        rtl_path next;
        rtl_vec3 bw;
        if (bounce(h, n > 1 ? &split : ch, medium, n, k, &next, &bw) != 1)
            continue; /* ended, or queued */
        c = v3_add(c, v3_mul(bw, rtl_integrator_radiance(tr, &next)));
    }
    return c;
}

static rtl_vec3 shade_surface(const rtl_tracer *tr, rtl_queues *q, const rtl_path *p, rtl_surface *s,
                              rtl_vec3 weight)
{
    rtl_bsdf b;
    const rtl_bsdf_options o = {tr->stage, tr->fast, tr->bugs, tr->scene, tr->texture_filter};
    rtl_bsdf_at(s, &o, &b);
    if (b.replaced)
        return b.replacement;
    rtl_vec3 c = emitted(tr, p, s);
    if (s->depth >= interactions(tr))
        return c;
    rtl_shading h = {tr, q, s, &b, p->slot, weight, RTL_R(0.0), NULL, 0, 0};
    rtl_real u1 = RTL_R(0.5), u2 = RTL_R(0.5);
    rtl_surface_sample(tr, s, DIM_DIRECTION, &u1, &u2);
    bounce_choice ch;
    choose(&h, p->medium, u1, u2, &ch);
    uint32_t n = s->depth == 0 ? (uint32_t)tr->path.splitting : 1;
    /* What the light samples' weighing takes the bounce's pdf to be: the
     * BRDF's times its share of the choice, times the n rays of a split
     * (Veach's n_i p_i). */
    if (ch.specular >= RTL_R(0.0))
        h.bounce_pdf_scale = (RTL_R(1.0) - ch.specular) * (rtl_real)n;
    if (b.local)
        c = v3_add(c, direct_light(&h));
    if (ch.specular < RTL_R(0.0))
        return c;
    return v3_add(c, onward(&h, &ch, p->medium, n));
}

static rtl_vec3 shade(const rtl_tracer *tr, rtl_queues *q, const rtl_path *p, const rtl_hit *hit)
{
    if (!hit)
        return escaped(tr, p);
    return rtl_shade_hit(tr, q, p, hit, shade_surface);
}

const rtl_integrator rtl_integrator_path = {
    .name = "path",
    .description = "the course's path tracer (homework 6): BSDF-sampled bounces, light samples, next-event "
                   "estimation, MIS, Russian roulette, splitting, as each camera's RendererParams say",
    .queues = QUEUES,
    .bounce_dims = DIMS,
    .wavefront = 1,
    .shade = shade,
};
