/* The wave: a set of samples traced a bounce at a time instead of a path
 * at a time. Every camera ray of the wave goes first; each hit is shaded
 * with the tracer's queues set (render/queue.h), so that the shading
 * queues its shadow segments and its reflected and refracted rays with
 * the weight they carry to the sample's colour; the shadow segments then
 * go grouped by light, and the next bounce's rays a kind at a time, until
 * no ray is left. The sampler is a function of (pixel, sample, dimension)
 * alone, so a ray drawn later is the ray a path at a time draws.
 *
 * The integrator (integrators/integrator.h) shades each hit and fills the
 * queues; the wave traces them, its queues one after another, then the
 * shadow segments by light.
 *
 * Both render paths are waves, so that a sample's terms are added in one
 * order whichever path renders it: the wavefront render's waves are a 4x4
 * block's samples, 8 at a time, traced in packets; the recursive render's
 * (rtl_pixel_add_samples) are one sample, traced a ray at a time. A
 * sample's colour is the sum of its terms in the order its own paths
 * queued them (each bounce's paths queue by queue, then its shadow
 * segments by light), which the other samples of the wave do not
 * change: the same bytes come out of either path and every structure. */
#include <stdlib.h>

#include "integrators/integrator.h"
#include "render/wavefront.h"
#include "sample/strata.h"
#include "util/alloc.h"

/* A block wave: a 4x4 block's pixels times WAVE_SAMPLES sample indices,
 * the slot of pixel j's sample i0 + k being k * BLOCK + j, so that a
 * camera packet is one sample index of the whole block. */
enum { BW = 4, BLOCK = RTL_RAYS_MAX, BH = BLOCK / BW, WAVE_SAMPLES = 8, SLOTS = BLOCK * WAVE_SAMPLES };

struct rtl_wave {
    uint32_t slots;          /* samples in flight at most */
    int single;              /* rays one at a time, not in packets */
    rtl_pixel_sampler *ps;   /* per slot */
    rtl_strata *strata;      /* the slots' permutation tables, or NULL */
    rtl_vec3 *colour;        /* per slot */
    rtl_path_list now[RTL_QUEUES_MAX]; /* this bounce's rays, by queue (the queues' next, swapped in) */
    rtl_shadow_list grouped; /* the queue's shadow segments, grouped by key */
    size_t *per_key;         /* nkeys + 1 counts */
    uint32_t nkeys;
    int nq; /* the integrator's queues (the camera rays' at least) */
    rtl_queues q;
};

/* A sample's colour as it is added: each channel clamped to the path
 * tracer's SampleMaxVal, where it has one (fireflies traded for bias). */
static rtl_vec3 clamped(const rtl_tracer *tr, rtl_vec3 c)
{
    rtl_real m = tr->path.max_val;
    if (!(m > RTL_R(0.0)))
        return c;
    return v3(rtl_minf(c.x, m), rtl_minf(c.y, m), rtl_minf(c.z, m));
}

/* What path p sends back, c, weighed, into its sample. */
static void add_light(rtl_wave *w, const rtl_path *p, rtl_vec3 c)
{
    w->colour[p->slot] = v3_add(w->colour[p->slot], v3_mul(p->weight, c));
}

/* Shades path p, found hit or not, and adds what it sends back. */
static void shade_path(rtl_tracer *tr, rtl_wave *w, const rtl_path *p, const rtl_hit *hit)
{
    tr->sampler = &w->ps[p->slot];
    add_light(w, p, tr->integrator->shade(tr, &w->q, p, hit));
}

/* The hits of paths[0..n) (one queue), found alone or in packets of 16,
 * each then shaded in order. */
static void trace_paths(rtl_tracer *tr, rtl_wave *w, const rtl_path *paths, size_t n)
{
    if (w->single) {
        for (size_t i = 0; i < n; i++) {
            rtl_hit hit;
            int found = rtl_closest_hit(tr, &paths[i].ray, paths[i].kind, &hit);
            shade_path(tr, w, &paths[i], found ? &hit : NULL);
        }
        return;
    }
    for (size_t b = 0; b < n; b += RTL_RAYS_MAX) {
        int k = n - b < RTL_RAYS_MAX ? (int)(n - b) : RTL_RAYS_MAX;
        rtl_ray rays[RTL_RAYS_MAX];
        rtl_hit hits[RTL_RAYS_MAX];
        for (int j = 0; j < k; j++)
            rays[j] = paths[b + j].ray;
        unsigned active = (1u << k) - 1; /* k <= RTL_RAYS_MAX = 16 */
        unsigned found = rtl_closest_hits(tr, rays, active, paths[b].kind, hits);
        if (tr->integrator->shade_n) {
            rtl_pixel_sampler *samplers[RTL_RAYS_MAX];
            rtl_vec3 c[RTL_RAYS_MAX];
            for (int j = 0; j < k; j++)
                samplers[j] = &w->ps[paths[b + j].slot];
            tr->integrator->shade_n(tr, &w->q, &paths[b], hits, found, k, samplers, c);
            for (int j = 0; j < k; j++)
                add_light(w, &paths[b + j], c[j]);
            continue;
        }
        for (int j = 0; j < k; j++)
            shade_path(tr, w, &paths[b + j], found >> j & 1 ? &hits[j] : NULL);
    }
}

/* The queue's shadow segments grouped by light (a stable counting sort
 * by key), or, with no memory to sort them into, in their order. Keys
 * in order already (one light's segments) are their own grouping: no
 * copies. */
static const rtl_shadow *grouped(rtl_wave *w)
{
    const rtl_shadow_list *in = &w->q.shadows;
    rtl_shadow_list *g = &w->grouped;
    size_t i = 1;
    while (i < in->n && in->at[i - 1].key <= in->at[i].key)
        i++;
    if (i >= in->n)
        return in->at;
    if (g->cap < in->n) {
        rtl_shadow *at = realloc(g->at, in->cap * sizeof *at);
        if (!at)
            return in->at; /* still right, in shorter packets */
        g->at = at, g->cap = in->cap;
    }
    for (uint32_t k = 0; k <= w->nkeys; k++)
        w->per_key[k] = 0;
    for (size_t i = 0; i < in->n; i++)
        w->per_key[in->at[i].key + 1]++;
    for (uint32_t k = 0; k < w->nkeys; k++)
        w->per_key[k + 1] += w->per_key[k];
    for (size_t i = 0; i < in->n; i++)
        g->at[w->per_key[in->at[i].key]++] = in->at[i];
    return g->at;
}

/* The queue's shadow segments by light, in packets of one light each
 * (or, tested already by the shading, unblocked); an unblocked one adds
 * its light to its sample. */
static void trace_shadows(const rtl_tracer *tr, rtl_wave *w)
{
    size_t n = w->q.shadows.n;
    const rtl_shadow *at = n ? grouped(w) : NULL;
    for (size_t b = 0; b < n;) {
        rtl_ray rays[RTL_RAYS_MAX];
        int k = 0;
        for (; k < RTL_RAYS_MAX && b + (size_t)k < n && at[b + k].key == at[b].key; k++)
            rays[k] = at[b + k].seg;
        unsigned blocked = w->q.shadows_tested ? 0 : rtl_occluded_n(tr, rays, (1u << k) - 1, at[b].kind);
        for (int j = 0; j < k; j++)
            if (!(blocked >> j & 1))
                w->colour[at[b + j].slot] = v3_add(w->colour[at[b + j].slot], at[b + j].light);
        b += (size_t)k;
    }
    w->q.shadows.n = 0;
}

/* The wave's camera rays (w->now[0], their colours cleared) and every
 * ray they lead to, a bounce at a time. */
static void run_paths(rtl_tracer *tr, rtl_wave *w)
{
    int nq = w->nq;
    for (;;) {
        for (int k = 0; k < nq; k++)
            trace_paths(tr, w, w->now[k].at, w->now[k].n);
        trace_shadows(tr, w);
        int more = 0;
        for (int k = 0; k < nq; k++)
            more |= w->q.next[k].n > 0;
        if (!more)
            break;
        for (int k = 0; k < nq; k++) {
            rtl_path_list t = w->now[k];
            w->now[k] = w->q.next[k];
            w->q.next[k] = t;
            w->q.next[k].n = 0;
        }
    }
}

/* Starts slot's sample with camera ray r, queued. */
static void start_sample(rtl_wave *w, uint32_t slot, rtl_ray r)
{
    const rtl_vec3 white = v3(RTL_R(1.0), RTL_R(1.0), RTL_R(1.0)), clear = v3(0, 0, 0);
    w->colour[slot] = clear;
    w->now[0].at[w->now[0].n++] = (rtl_path){r, white, RTL_AIR, slot, 0, RTL_RAY_PRIMARY, RTL_R(0.0), clear, clear};
}

/* Samples i0 .. i1-1 of the pixels of the block at (bx, by) in `pixels`,
 * a bounce at a time, added to their sums in sample order. */
static void run_block(rtl_tracer *tr, rtl_wave *w, const rtl_camera *cam, const rtl_pixel_plan *pl, int bx, int by,
                      unsigned pixels, uint32_t i0, uint32_t i1, rtl_pixel_sums *sums)
{
    _Static_assert((int)BLOCK <= (int)RTL_CAMERA_LANES, "a block's camera rays are one batch");
    int xs[BLOCK], ys[BLOCK];
    for (int j = 0; j < BLOCK; j++)
        xs[j] = bx + j % BW, ys[j] = by + j / BW;
    for (int k = 0; k < w->nq; k++)
        w->now[k].n = 0;
    for (uint32_t i = i0; i < i1; i++) {
        rtl_ray rays[BLOCK];
        rtl_pixel_sample_rays(cam, pl, &w->ps[(i - i0) * BLOCK], pixels, xs, ys, i, rays);
        for (unsigned m = pixels; m; m &= m - 1) {
            int j = __builtin_ctz(m);
            start_sample(w, (i - i0) * BLOCK + (uint32_t)j, rays[j]);
        }
    }
    run_paths(tr, w);
    for (uint32_t i = i0; i < i1; i++)
        for (unsigned m = pixels; m; m &= m - 1)
            rtl_pixel_add(&sums[__builtin_ctz(m)], clamped(tr, w->colour[(i - i0) * BLOCK + (uint32_t)__builtin_ctz(m)]),
                          pl->moments);
}

void rtl_wave_free(rtl_wave *w)
{
    if (!w)
        return;
    free(w->ps), free(w->colour);
    for (int k = 0; k < RTL_QUEUES_MAX; k++)
        free(w->now[k].at);
    free(w->grouped.at), free(w->per_key);
    rtl_strata_free(w->strata);
    rtl_queues_free(&w->q);
    free(w);
}

/* n zeroed items in cache lines of their own: each thread writes its
 * wave's for every ray, and a line shared with another thread's small
 * block made a wave of one 1.5x slower on two threads. */
static void *own_lines(size_t n, size_t size) { return rtl_calloc_large(1, (n * size + 63) & ~(size_t)63); }

rtl_wave *rtl_wave_new(const rtl_tracer *tr, const rtl_pixel_plan *pl, int flags)
{
    int block = flags & RTL_WAVE_BLOCK;
    const struct rtl_scene *sc = tr->scene;
    rtl_wave *w = own_lines(1, sizeof *w);
    if (!w)
        return NULL;
    w->slots = block ? SLOTS : 1;
    w->single = !block;
    w->q.shadows_tested = !block;
    w->nkeys = (uint32_t)sc->nlights;
    w->ps = own_lines(w->slots, sizeof *w->ps);
    w->colour = own_lines(w->slots, sizeof *w->colour);
    w->per_key = own_lines((size_t)w->nkeys + 1, sizeof *w->per_key);
    /* Room for the camera rays in both lists, which swap with the queue's
     * (and for a few bounces' rays of a wave of one). */
    size_t cap = w->slots < 64 ? 64 : w->slots;
    int ok = w->ps && w->colour && w->per_key;
    w->nq = tr->integrator->queues > 1 ? tr->integrator->queues : 1;
    for (int k = 0; k < w->nq; k++) {
        w->now[k] = (rtl_path_list){own_lines(cap, sizeof(rtl_path)), 0, cap};
        w->q.next[k] = (rtl_path_list){own_lines(cap, sizeof(rtl_path)), 0, cap};
        ok = ok && w->now[k].at && w->q.next[k].at;
    }
    if (!ok) {
        rtl_wave_free(w);
        return NULL;
    }
    /* Without memory for tables the samplers walk their permutations. */
    w->strata = flags & RTL_WAVE_STRATA ? rtl_strata_new(pl->isa) : NULL;
    for (uint32_t k = 0; k < w->slots; k++)
        w->ps[k].strata = w->strata;
    return w;
}

rtl_wave *rtl_wave_for_tile(const rtl_tracer *tr, const rtl_pixel_plan *pl, int flags)
{
    if (tr->wave && *tr->wave)
        return *tr->wave;
    rtl_wave *w = rtl_wave_new(tr, pl, flags);
    if (tr->wave)
        *tr->wave = w;
    return w;
}

void rtl_wave_done(const rtl_tracer *tr, rtl_wave *w)
{
    if (!tr->wave)
        rtl_wave_free(w);
}

void rtl_pixel_add_samples(const rtl_tracer *tr, rtl_wave *w, const rtl_camera *cam, const rtl_pixel_plan *pl, int x,
                           int y, uint32_t upto, rtl_pixel_sums *ps)
{
    if (!w) { /* no memory for a wave: depth first, whose sums may round apart */
        for (uint32_t i = ps->n; i < upto; i++) {
            rtl_path p = {rtl_pixel_sample_ray(cam, pl, tr->sampler, x, y, i), v3(RTL_R(1.0), RTL_R(1.0), RTL_R(1.0)),
                          RTL_AIR, 0, 0, RTL_RAY_PRIMARY, RTL_R(0.0), v3(0, 0, 0), v3(0, 0, 0)};
            rtl_pixel_add(ps, clamped(tr, rtl_integrator_radiance(tr, &p)), pl->moments);
        }
        return;
    }
    rtl_tracer t = *tr;
    for (uint32_t i = ps->n; i < upto; i++) {
        for (int k = 0; k < w->nq; k++)
            w->now[k].n = 0;
        start_sample(w, 0, rtl_pixel_sample_ray(cam, pl, &w->ps[0], x, y, i));
        run_paths(&t, w);
        rtl_pixel_add(ps, clamped(tr, w->colour[0]), pl->moments);
    }
}

void rtl_wavefront_tile(const rtl_tracer *tr, const rtl_camera *cam, const rtl_pixel_plan *pl, int x0, int y0, int x1,
                        int y1, void *img)
{
    rtl_wave *w = rtl_wave_for_tile(tr, pl, RTL_WAVE_BLOCK | RTL_WAVE_STRATA);
    rtl_tracer t = *tr;
    for (int by = y0; by < y1; by += BH)
        for (int bx = x0; bx < x1; bx += BW) {
            rtl_pixel_sums sums[BLOCK] = {0};
            unsigned pixels = 0;
            for (int j = 0; j < BLOCK; j++)
                pixels |= (unsigned)(bx + j % BW < x1 && by + j / BW < y1) << j;
            for (uint32_t i0 = 0; w && i0 < pl->spp; i0 += WAVE_SAMPLES)
                run_block(&t, w, cam, pl, bx, by, pixels, i0,
                          pl->spp - i0 < WAVE_SAMPLES ? pl->spp : i0 + WAVE_SAMPLES, sums);
            for (unsigned m = pixels; m; m &= m - 1) {
                int j = __builtin_ctz(m);
                if (!w)
                    rtl_pixel_add_samples(tr, NULL, cam, pl, bx + j % BW, by + j / BW, pl->spp, &sums[j]);
                rtl_pixel_store(img, bx + j % BW, by + j / BW, &sums[j]);
            }
        }
    rtl_wave_done(tr, w);
}
