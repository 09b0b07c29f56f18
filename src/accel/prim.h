/* One bounded primitive against a ray, and the step of a ray into an
 * instance's space: what every accelerator's innermost loop (or leaf)
 * calls, so that all of them compute the same numbers. */
#ifndef RTL_PRIM_H
#define RTL_PRIM_H

#include "accel/query.h"
#include "scene/geometry.h"

/* Whether a hit at t on prim should replace best (found or not): closer,
 * or as close with a lower id, so that every traversal order agrees. */
static inline int rtl_hit_better(rtl_real t, uint32_t prim, int found, const rtl_hit *best)
{
    return !found || t < best->t || (t == best->t && prim < best->prim);
}

/* The ray and query of one instance space. */
typedef struct rtl_local {
    rtl_ray ray;
    rtl_query q;
} rtl_local;

/* Points *r and *q at the ray and query that instance space x (an index
 * into g->xforms; -1: none, nothing changes) is tested with, kept in l:
 * the ray carried by M^-1 and, for the watertight test, its shear. */
static inline void rtl_instance_space(const rtl_geometry *g, int32_t x, const rtl_ray **r, const rtl_query **q,
                                      rtl_local *l)
{
    if (x < 0)
        return;
    l->ray = rtl_xform_ray(&g->xforms[x], *r);
    l->q = **q;
    if (l->q.watertight)
        l->q.shear = rtl_tri_shear_make(&l->ray);
    *r = &l->ray;
    *q = &l->q;
}

/* The watertight test of stored triangle t, on its exact vertices, read by
 * index as pbrt's triangles do: rebuilding them from an rtl_tri_geom's
 * edges would round them differently in each triangle that shares them.
 * Out of line (accel.c), so that it does not crowd the inlined
 * Moller-Trumbore loop of the default. */
int rtl_prim_tri_watertight(const rtl_geometry *g, uint32_t t, const rtl_ray *r, const rtl_query *q, rtl_real tmax,
                            rtl_real *t_out, rtl_real *u, rtl_real *v);

/* The triangle test watertight names (q->watertight, or a constant where
 * a caller has branched once for a whole leaf) on stored triangle t, whose
 * Moller-Trumbore form is tg (the geometry's, or an accelerator's copy). */
static inline int rtl_prim_tri(const rtl_geometry *g, const rtl_tri_geom *tg, uint32_t t, const rtl_ray *r,
                               const rtl_query *q, rtl_real tmax, const int watertight, rtl_real *t_out, rtl_real *u, rtl_real *v)
{
    if (watertight)
        return rtl_prim_tri_watertight(g, t, r, q, tmax, t_out, u, v);
    return rtl_tri_intersect(tg, r, q->tmin, tmax, g->isect_eps, q->cull, t_out, u, v);
}

/* Tests stored triangle t (r in its mesh's space) with tmin < t <= best,
 * reporting a hit as primitive id of instance inst; keeps it in best when
 * it is better (rtl_hit_better). Returns 1 when best changed. */
static inline int rtl_tri_closest(const rtl_geometry *g, uint32_t t, uint32_t id, uint32_t inst, const rtl_ray *r,
                                  const rtl_query *q, int found, rtl_hit *best)
{
    rtl_real tmax = found ? rtl_next_up(best->t) : q->tmax, th, u = RTL_R(0.0), v = RTL_R(0.0);
    if (!rtl_prim_tri(g, &g->tris[t], t, r, q, tmax, q->watertight, &th, &u, &v) || !rtl_hit_better(th, id, found, best))
        return 0;
    *best = (rtl_hit){th, u, v, id, inst};
    return 1;
}

static inline int rtl_tri_any(const rtl_geometry *g, uint32_t t, const rtl_ray *r, const rtl_query *q)
{
    rtl_real th, u, v;
    return rtl_prim_tri(g, &g->tris[t], t, r, q, q->tmax, q->watertight, &th, &u, &v);
}

/* Sphere i (primitive id ntris + i), an ellipsoid intersected in its own
 * space when it has a transform; same contract as rtl_tri_closest. */
static inline int rtl_sphere_closest(const rtl_geometry *g, uint32_t i, const rtl_ray *r, const rtl_query *q,
                                     int found, rtl_hit *best)
{
    rtl_local l;
    rtl_instance_space(g, g->sphere_xform[i], &r, &q, &l);
    rtl_real tmax = found ? rtl_next_up(best->t) : q->tmax, t;
    uint32_t id = g->ntris + i;
    if (!rtl_sphere_intersect(&g->spheres[i], r, q->tmin, tmax, &t) || !rtl_hit_better(t, id, found, best))
        return 0;
    *best = (rtl_hit){t, RTL_R(0.0), RTL_R(0.0), id, RTL_NO_INST};
    return 1;
}

static inline int rtl_sphere_any(const rtl_geometry *g, uint32_t i, const rtl_ray *r, const rtl_query *q)
{
    rtl_local l;
    rtl_instance_space(g, g->sphere_xform[i], &r, &q, &l);
    rtl_real t;
    return rtl_sphere_intersect(&g->spheres[i], r, q->tmin, q->tmax, &t);
}

/* Every triangle of instance i against world ray r, carried into the
 * instance's space once: the inner loops of naive and mesh-aabb. */
static inline int rtl_instance_closest(const rtl_geometry *g, uint32_t i, const rtl_ray *r, const rtl_query *q,
                                       int found, rtl_hit *best)
{
    const rtl_instance *in = &g->instances[i];
    const rtl_mesh *m = &g->meshes[in->mesh];
    rtl_local l;
    rtl_instance_space(g, in->xform, &r, &q, &l);
    for (uint32_t k = 0; k < m->count; k++)
        found |= rtl_tri_closest(g, m->first + k, in->first + k, i, r, q, found, best);
    return found;
}

/* 1 at the first triangle of instance i hit; *tests counts those tested. */
static inline int rtl_instance_any(const rtl_geometry *g, uint32_t i, const rtl_ray *r, const rtl_query *q,
                                   uint64_t *tests)
{
    const rtl_instance *in = &g->instances[i];
    const rtl_mesh *m = &g->meshes[in->mesh];
    rtl_local l;
    rtl_instance_space(g, in->xform, &r, &q, &l);
    for (uint32_t k = 0; k < m->count; k++) {
        ++*tests;
        if (rtl_tri_any(g, m->first + k, r, q))
            return 1;
    }
    return 0;
}

/* Any bounded primitive by id, r in world space: the slow general path
 * (it looks the instance up), for accelerators that find the primitive by
 * other means and recompute the hit with rtlab's arithmetic (embree). */
int rtl_prim_closest(const rtl_geometry *g, uint32_t id, const rtl_ray *r, const rtl_query *q, int found,
                     rtl_hit *best);

#endif
