/* mesh-aabb: naive, except that a mesh's triangles are tested only when the
 * ray hits the world box of the instance that draws them: the first
 * optimisation of the course. */
#include <stdlib.h>

#include "accel/bounds.h"
#include "accel/prim.h"
#include "accel/registry.h"
#include "util/error.h"

typedef struct mesh_aabb {
    rtl_aabb *boxes; /* per instance, world space; only meshes' are used */
} mesh_aabb;

static void *mesh_aabb_build(const rtl_geometry *g, const rtl_build_options *opt)
{
    (void)opt;
    mesh_aabb *m = calloc(1, sizeof *m);
    if (m && !(m->boxes = malloc((g->ninstances ? g->ninstances : 1) * sizeof *m->boxes))) {
        free(m);
        m = NULL;
    }
    if (!m) {
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory building mesh-aabb");
        return NULL;
    }
    for (uint32_t i = 0; i < g->ninstances; i++) {
        const rtl_instance *in = &g->instances[i];
        m->boxes[i] = rtl_instance_box(g, in, rtl_mesh_box(g, &g->meshes[in->mesh]));
    }
    return m;
}

/* Whether the ray can meet instance i: only meshes are culled by their box. */
static int may_hit(const mesh_aabb *m, const rtl_geometry *g, uint32_t i, const rtl_ray_inv *ri, rtl_real tmin,
                   rtl_real tmax, uint64_t *boxes)
{
    if (g->meshes[g->instances[i].mesh].loose)
        return 1;
    (*boxes)++;
    return rtl_aabb_slab(&m->boxes[i], ri, tmin, tmax) != INFINITY;
}

static int mesh_aabb_closest(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q,
                             rtl_hit *hit)
{
    const mesh_aabb *m = impl;
    rtl_ray_inv ri = rtl_ray_inv_make(r);
    uint64_t boxes = 0, prims = g->nspheres;
    int found = 0;
    for (uint32_t i = 0; i < g->ninstances; i++) {
        if (!may_hit(m, g, i, &ri, q->tmin, found ? hit->t : q->tmax, &boxes))
            continue;
        found = rtl_instance_closest(g, i, r, q, found, hit);
        prims += g->meshes[g->instances[i].mesh].count;
    }
    for (uint32_t i = 0; i < g->nspheres; i++)
        found |= rtl_sphere_closest(g, i, r, q, found, hit);
    RTL_COUNT(q->counters, box_tests, boxes);
    RTL_COUNT(q->counters, prim_tests, prims);
    return found;
}

static int mesh_aabb_any(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q)
{
    const mesh_aabb *m = impl;
    rtl_ray_inv ri = rtl_ray_inv_make(r);
    uint64_t boxes = 0, prims = 0;
    int hit = 0;
    for (uint32_t i = 0; i < g->ninstances && !hit; i++)
        if (may_hit(m, g, i, &ri, q->tmin, q->tmax, &boxes))
            hit = rtl_instance_any(g, i, r, q, &prims);
    for (uint32_t i = 0; i < g->nspheres && !hit; i++, prims++)
        hit = rtl_sphere_any(g, i, r, q);
    RTL_COUNT(q->counters, box_tests, boxes);
    RTL_COUNT(q->counters, prim_tests, prims);
    return hit;
}

static void mesh_aabb_stats(const void *impl, const rtl_geometry *g, rtl_accel_stats *out)
{
    const mesh_aabb *m = impl;
    *out = (rtl_accel_stats){0};
    rtl_aabb all = rtl_aabb_empty();
    for (uint32_t i = 0; i < g->ninstances; i++)
        all = rtl_aabb_union(all, m->boxes[i]);
    for (uint32_t i = 0; i < g->nspheres; i++)
        all = rtl_aabb_union(all, rtl_sphere_box(g, i));
    /* Each mesh is a node over one leaf of its triangles; loose primitives
     * are tested by every ray. */
    double root = rtl_aabb_half_area(all);
    for (uint32_t i = 0; i < g->ninstances; i++) {
        const rtl_mesh *mesh = &g->meshes[g->instances[i].mesh];
        if (!mesh->loose) {
            double a = root > 0 ? rtl_aabb_half_area(m->boxes[i]) / root : 1;
            out->nodes++;
            out->leaves++;
            out->sah_cost += 1 + a * mesh->count;
            out->max_leaf_prims = mesh->count > out->max_leaf_prims ? mesh->count : out->max_leaf_prims;
            out->mean_leaf_prims += mesh->count;
        } else {
            out->sah_cost += mesh->count;
        }
    }
    out->sah_cost += g->nspheres;
    out->mean_leaf_prims = out->leaves ? out->mean_leaf_prims / out->leaves : 0;
    out->max_depth = out->nodes ? 1 : 0;
    out->bytes = (double)g->ninstances * sizeof(rtl_aabb);
}

static void mesh_aabb_release(void *impl)
{
    mesh_aabb *m = impl;
    if (m)
        free(m->boxes);
    free(m);
}

const rtl_accel_type rtl_accel_mesh_aabb = {
    .name = "mesh-aabb",
    .description = "naive, but a mesh's triangles only when the ray hits the mesh's bounding box",
    .build = mesh_aabb_build,
    .closest = mesh_aabb_closest,
    .any = mesh_aabb_any,
    .stats = mesh_aabb_stats,
    .release = mesh_aabb_release,
};
