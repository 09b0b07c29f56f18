/* Integrators: how the light arriving along a camera ray is computed, one
 * file per integrator in this folder, registered by name in
 * integrator.c and chosen by the "integrator" setting (pbrt-v4's
 * Integrator). An integrator owns the recursion: at each hit it asks the
 * BSDF (materials/bsdf.h) and the lights (lights/light.h) what they do,
 * and puts the rays that follow, with the weight each carries, on the
 * wave's queues (render/queue.h), or traces them at once where there are
 * no queues. Adding one is one file here and one line of the table in
 * integrator.c. */
#ifndef RTL_INTEGRATOR_H
#define RTL_INTEGRATOR_H

#include "render/queue.h"

typedef struct rtl_integrator {
    const char *name;
    const char *description; /* one line, for --list-integrators */
    /* The queues its paths go to (at most RTL_QUEUES_MAX), traced one
     * after the other in each bounce of a wave; 0: it spawns none. */
    int queues;
    /* Sampler dimensions a bounce draws before its lights' (the
     * bounce's layout: these, then each light's, sample/sampler.h). */
    int bounce_dims;
    /* Whether it runs on the wavefront render (a block's paths in
     * packets); otherwise that render falls back to the recursive one. */
    int wavefront;
    /* The radiance path p's ray brings back from its closest hit (NULL:
     * none), as it stands now: the rays it leads to are queued on q, each
     * weighed by what p->weight and this hit give it, and their light is
     * added to the sample's colour later; with q NULL (or no room) they
     * are traced at once and their light is in what is returned. */
    rtl_vec3 (*shade)(const rtl_tracer *tr, rtl_queues *q, const rtl_path *p, const rtl_hit *hit);
    /* Optional (NULL: shade one path at a time): shade for the n paths
     * of a packet (n at most RTL_RAYS_MAX), path k's hit hits[k] where
     * bit k of found is set, its sample's sampler samplers[k] (which
     * tr->sampler is to be while its path is worked on); out[k] what shade
     * returns for it, the same values, each path's rays queued in the
     * paths' order. So that an integrator can take a step for every path
     * before the next step, where one path's chains of dependent
     * operations would wait on each other. */
    void (*shade_n)(rtl_tracer *tr, rtl_queues *q, const rtl_path *paths, const rtl_hit *hits, unsigned found, int n,
                    rtl_pixel_sampler *const *samplers, rtl_vec3 *out);
} rtl_integrator;

int rtl_integrator_type_count(void);
const rtl_integrator *rtl_integrator_at(int index);
/* NULL for an unknown name. */
const rtl_integrator *rtl_integrator_find(const char *name);
/* The default (whitted). */
const rtl_integrator *rtl_integrator_default(void);

/* The radiance along p's ray, depth first: its closest hit, then
 * tr->integrator's shade with no queues. (Here, not in integrator.c, so
 * that an integrator calling it does not call back into its table.) */
static inline rtl_vec3 rtl_integrator_radiance(const rtl_tracer *tr, const rtl_path *p)
{
    rtl_hit h;
    int found = rtl_closest_hit(tr, &p->ray, p->kind, &h);
    return tr->integrator->shade(tr, NULL, p, found ? &h : NULL);
}

extern const rtl_integrator rtl_integrator_whitted, rtl_integrator_path, rtl_integrator_normals;

#endif
