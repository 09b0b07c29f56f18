/* The wavefront render (render setting wavefront): a pixel block's
 * samples are traced a bounce at a time instead of a path at a time.
 * Every camera ray of the wave goes first, in packets; each hit is shaded
 * with the tracer's queues set (render/queue.h), so that the shading
 * queues its shadow segments and its reflected and refracted rays with
 * the weight they carry to the sample's colour; the shadow segments then
 * go in packets of one light each, and the next bounce's rays in packets
 * of one kind each, until no ray is left. The sampler is a function of
 * (pixel, sample, dimension) alone, so a ray drawn later is the ray the
 * recursive path draws. */
#include <stdlib.h>

#include "render/queue.h"
#include "render/render.h"

/* A wave: a 4x4 block's pixels times WAVE_SAMPLES sample indices, the
 * slot of pixel j's sample i0 + k being k * BLOCK + j, so that a camera
 * packet is one sample index of the whole block. */
enum { BW = 4, BLOCK = RTL_RAYS_MAX, BH = BLOCK / BW, WAVE_SAMPLES = 8, SLOTS = BLOCK * WAVE_SAMPLES };

typedef struct wave {
    rtl_pixel_sampler ps[SLOTS];
    rtl_vec3 colour[SLOTS];
    rtl_path_list now[2];    /* this bounce's rays, by kind (queues' next, swapped in) */
    rtl_shadow_list grouped; /* the queue's shadow segments, grouped by key */
    size_t *per_key;         /* nkeys + 1 counts */
    rtl_queues q;
} wave;

/* The hits of paths[0..n), found in packets of 16 (one kind), each then
 * shaded, what it sends back weighed into its sample. */
static void trace_paths(rtl_tracer *tr, wave *w, const rtl_path *paths, size_t n)
{
    for (size_t b = 0; b < n; b += RTL_RAYS_MAX) {
        int k = n - b < RTL_RAYS_MAX ? (int)(n - b) : RTL_RAYS_MAX;
        rtl_ray rays[RTL_RAYS_MAX];
        rtl_hit hits[RTL_RAYS_MAX];
        for (int j = 0; j < k; j++)
            rays[j] = paths[b + j].ray;
        unsigned active = (1u << k) - 1; /* k <= RTL_RAYS_MAX = 16 */
        unsigned found = rtl_closest_hits(tr, rays, active, paths[b].kind, hits);
        for (int j = 0; j < k; j++) {
            const rtl_path *p = &paths[b + j];
            tr->sampler = &w->ps[p->slot];
            w->q.weight = p->weight, w->q.slot = p->slot;
            rtl_vec3 c = rtl_trace_hit(tr, &p->ray, found >> j & 1 ? &hits[j] : NULL, p->depth, p->absorption);
            w->colour[p->slot] = v3_add(w->colour[p->slot], v3_mul(p->weight, c));
        }
    }
}

/* The queue's shadow segments grouped by light (a stable counting sort
 * by key), or, with no memory to sort them into, in their order. */
static const rtl_shadow *grouped(wave *w, uint32_t nkeys)
{
    const rtl_shadow_list *in = &w->q.shadows;
    rtl_shadow_list *g = &w->grouped;
    if (g->cap < in->n) {
        rtl_shadow *at = realloc(g->at, in->cap * sizeof *at);
        if (!at)
            return in->at; /* still right, in shorter packets */
        g->at = at, g->cap = in->cap;
    }
    for (uint32_t k = 0; k <= nkeys; k++)
        w->per_key[k] = 0;
    for (size_t i = 0; i < in->n; i++)
        w->per_key[in->at[i].key + 1]++;
    for (uint32_t k = 0; k < nkeys; k++)
        w->per_key[k + 1] += w->per_key[k];
    for (size_t i = 0; i < in->n; i++)
        g->at[w->per_key[in->at[i].key]++] = in->at[i];
    return g->at;
}

/* The queue's shadow segments, traced in packets of one light each; an
 * unblocked one adds its light to its sample. */
static void trace_shadows(const rtl_tracer *tr, wave *w, uint32_t nkeys)
{
    size_t n = w->q.shadows.n;
    const rtl_shadow *at = n ? grouped(w, nkeys) : NULL;
    for (size_t b = 0; b < n;) {
        rtl_ray rays[RTL_RAYS_MAX];
        int k = 0;
        for (; k < RTL_RAYS_MAX && b + (size_t)k < n && at[b + k].key == at[b].key; k++)
            rays[k] = at[b + k].seg;
        unsigned blocked = rtl_occluded_n(tr, rays, (1u << k) - 1, at[b].kind);
        for (int j = 0; j < k; j++)
            if (!(blocked >> j & 1))
                w->colour[at[b + j].slot] = v3_add(w->colour[at[b + j].slot], at[b + j].light);
        b += (size_t)k;
    }
    w->q.shadows.n = 0;
}

/* Samples i0 .. i1-1 of the pixels of the block at (bx, by) in `pixels`,
 * a bounce at a time, added to their sums in sample order. */
static void run_wave(rtl_tracer *tr, wave *w, const rtl_camera *cam, const rtl_pixel_plan *pl, int bx, int by,
                     unsigned pixels, uint32_t i0, uint32_t i1, rtl_pixel_sums *sums)
{
    const rtl_vec3 white = v3(RTL_R(1.0), RTL_R(1.0), RTL_R(1.0)), clear = v3(0, 0, 0);
    uint32_t nkeys = (uint32_t)(tr->scene->nlights + tr->scene->nareas);
    rtl_path_list *first = &w->now[0];
    first->n = 0, w->now[1].n = 0;
    for (uint32_t i = i0; i < i1; i++)
        for (unsigned m = pixels; m; m &= m - 1) {
            int j = __builtin_ctz(m);
            uint32_t slot = (i - i0) * BLOCK + (uint32_t)j;
            rtl_ray r = rtl_pixel_sample_ray(cam, pl, &w->ps[slot], bx + j % BW, by + j / BW, i);
            w->colour[slot] = clear;
            first->at[first->n++] = (rtl_path){r, white, clear, slot, 0, RTL_RAY_PRIMARY};
        }
    for (;;) {
        for (int k = 0; k < 2; k++)
            trace_paths(tr, w, w->now[k].at, w->now[k].n);
        trace_shadows(tr, w, nkeys);
        if (!w->q.next[0].n && !w->q.next[1].n)
            break;
        for (int k = 0; k < 2; k++) {
            rtl_path_list t = w->now[k];
            w->now[k] = w->q.next[k];
            w->q.next[k] = t;
            w->q.next[k].n = 0;
        }
    }
    for (uint32_t i = i0; i < i1; i++)
        for (unsigned m = pixels; m; m &= m - 1)
            rtl_pixel_add(&sums[__builtin_ctz(m)], w->colour[(i - i0) * BLOCK + (uint32_t)__builtin_ctz(m)]);
}

static void wave_free(wave *w)
{
    if (!w)
        return;
    free(w->now[0].at), free(w->now[1].at), free(w->grouped.at), free(w->per_key);
    rtl_queues_free(&w->q);
    free(w);
}

/* A wave with room for its camera rays in both lists (which swap with
 * the queue's), or NULL. */
static wave *wave_new(const struct rtl_scene *sc)
{
    wave *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    w->per_key = calloc((size_t)(sc->nlights + sc->nareas) + 1, sizeof *w->per_key);
    for (int k = 0; k < 2; k++) {
        w->now[k] = (rtl_path_list){malloc(SLOTS * sizeof(rtl_path)), 0, SLOTS};
        w->q.next[k] = (rtl_path_list){malloc(SLOTS * sizeof(rtl_path)), 0, SLOTS};
    }
    if (!w->per_key || !w->now[0].at || !w->now[1].at || !w->q.next[0].at || !w->q.next[1].at) {
        wave_free(w);
        return NULL;
    }
    return w;
}

void rtl_wavefront_tile(const rtl_tracer *tr, const rtl_camera *cam, const rtl_pixel_plan *pl, int x0, int y0, int x1,
                        int y1, void *img)
{
    wave *w = wave_new(tr->scene);
    rtl_tracer t = *tr;
    t.defer = w ? &w->q : NULL;
    for (int by = y0; by < y1; by += BH)
        for (int bx = x0; bx < x1; bx += BW) {
            rtl_pixel_sums sums[BLOCK] = {0};
            unsigned pixels = 0;
            for (int j = 0; j < BLOCK; j++)
                pixels |= (unsigned)(bx + j % BW < x1 && by + j / BW < y1) << j;
            for (uint32_t i0 = 0; w && i0 < pl->spp; i0 += WAVE_SAMPLES)
                run_wave(&t, w, cam, pl, bx, by, pixels, i0, pl->spp - i0 < WAVE_SAMPLES ? pl->spp : i0 + WAVE_SAMPLES,
                         sums);
            for (unsigned m = pixels; m; m &= m - 1) {
                int j = __builtin_ctz(m);
                if (!w) /* no memory for a wave: the recursive way */
                    rtl_pixel_add_samples(tr, cam, pl, bx + j % BW, by + j / BW, pl->spp, &sums[j]);
                rtl_pixel_store(img, bx + j % BW, by + j / BW, &sums[j]);
            }
        }
    wave_free(w);
}
