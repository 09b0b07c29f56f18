/* One bounded primitive against a ray, by scene-wide id: what every
 * accelerator's innermost loop (or leaf) calls. */
#ifndef RTL_PRIM_H
#define RTL_PRIM_H

#include "accel/accel.h"
#include "scene/scene.h"

/* Whether a hit at t on prim should replace best (found or not): closer,
 * or as close with a lower id, so that every traversal order agrees. */
static inline int rtl_hit_better(float t, uint32_t prim, int found, const rtl_hit *best)
{
    return !found || t < best->t || (t == best->t && prim < best->prim);
}

/* The watertight test of triangle prim, on its exact vertices, read by
 * index as pbrt's triangles do: rebuilding them from an rtl_tri_geom's
 * edges would round them differently in each triangle that shares them.
 * Out of line (accel.c), so that it does not crowd the inlined
 * Moller-Trumbore loop of the default. */
int rtl_prim_tri_watertight(const struct rtl_scene *s, uint32_t prim, const rtl_ray *r, const rtl_query *q, float tmax,
                            float *t, float *u, float *v);

/* The triangle test watertight names (q->watertight, or a constant where
 * a caller has branched once for a whole leaf) on triangle prim, whose
 * Moller-Trumbore form is g (the scene's, or an accelerator's copy). */
static inline int rtl_prim_tri(const struct rtl_scene *s, const rtl_tri_geom *g, uint32_t prim, const rtl_ray *r,
                               const rtl_query *q, float tmax, const int watertight, float *t, float *u, float *v)
{
    if (watertight)
        return rtl_prim_tri_watertight(s, prim, r, q, tmax, t, u, v);
    return rtl_tri_intersect(g, r, q->tmin, tmax, s->isect_eps, q->cull, t, u, v);
}

/* Tests prim with tmin < t <= tmax and keeps it in best when it is better
 * (rtl_hit_better). Returns 1 when best changed. */
static inline int rtl_prim_closest(const struct rtl_scene *s, uint32_t prim, const rtl_ray *r, const rtl_query *q,
                                   int found, rtl_hit *best)
{
    float tmax = found ? rtl_next_up(best->t) : q->tmax;
    float t, u = 0.0f, v = 0.0f;
    int ok = prim < s->ntris ? rtl_prim_tri(s, &s->tris[prim], prim, r, q, tmax, q->watertight, &t, &u, &v)
                             : rtl_sphere_intersect(&s->spheres[prim - s->ntris], r, q->tmin, tmax, &t);
    if (!ok || !rtl_hit_better(t, prim, found, best))
        return 0;
    *best = (rtl_hit){t, u, v, prim};
    return 1;
}

/* Any-hit test of one primitive in (tmin, tmax). */
static inline int rtl_prim_any(const struct rtl_scene *s, uint32_t prim, const rtl_ray *r, const rtl_query *q)
{
    float t, u, v;
    return prim < s->ntris ? rtl_prim_tri(s, &s->tris[prim], prim, r, q, q->tmax, q->watertight, &t, &u, &v)
                           : rtl_sphere_intersect(&s->spheres[prim - s->ntris], r, q->tmin, q->tmax, &t);
}

#endif
