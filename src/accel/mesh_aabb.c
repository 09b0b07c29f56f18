/* mesh-aabb: naive, except that a mesh's triangles are tested only when the
 * ray hits the mesh's bounding box: the first optimisation of the course. */
#include <stdlib.h>

#include "accel/bounds.h"
#include "accel/prim.h"
#include "accel/registry.h"
#include "util/error.h"

typedef struct mesh_aabb {
    rtl_aabb *boxes; /* per object; only meshes' are used */
} mesh_aabb;

static void *mesh_aabb_build(const struct rtl_scene *s, const rtl_build_options *opt)
{
    (void)opt;
    mesh_aabb *m = calloc(1, sizeof *m);
    if (m && s->nobjects && !(m->boxes = malloc(s->nobjects * sizeof *m->boxes))) {
        free(m);
        m = NULL;
    }
    if (!m) {
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory building mesh-aabb");
        return NULL;
    }
    for (uint32_t o = 0; o < s->nobjects; o++)
        m->boxes[o] = rtl_object_box(s, &s->objects[o]);
    return m;
}

/* Whether the ray can meet object o: only meshes are culled by their box. */
static int may_hit(const mesh_aabb *m, const struct rtl_scene *s, uint32_t o, const rtl_ray_inv *ri, float tmin,
                   float tmax, uint64_t *boxes)
{
    if (s->objects[o].kind != RTL_OBJ_MESH)
        return 1;
    (*boxes)++;
    return rtl_aabb_slab(&m->boxes[o], ri, tmin, tmax) != INFINITY;
}

static int mesh_aabb_closest(const void *impl, const struct rtl_scene *s, const rtl_ray *r, const rtl_query *q,
                             rtl_hit *hit)
{
    const mesh_aabb *m = impl;
    rtl_ray_inv ri = rtl_ray_inv_make(r);
    uint64_t boxes = 0, prims = 0;
    int found = 0;
    for (uint32_t o = 0; o < s->nobjects; o++) {
        const rtl_object *obj = &s->objects[o];
        if (obj->kind == RTL_OBJ_PLANE || !may_hit(m, s, o, &ri, q->tmin, found ? hit->t : q->tmax, &boxes))
            continue;
        for (uint32_t k = 0; k < obj->count; k++)
            found |= rtl_prim_closest(s, rtl_object_prim(s, obj, k), r, q, found, hit);
        prims += obj->count;
    }
    RTL_COUNT(q->counters, box_tests, boxes);
    RTL_COUNT(q->counters, prim_tests, prims);
    return found;
}

static int mesh_aabb_any(const void *impl, const struct rtl_scene *s, const rtl_ray *r, const rtl_query *q)
{
    const mesh_aabb *m = impl;
    rtl_ray_inv ri = rtl_ray_inv_make(r);
    uint64_t boxes = 0, prims = 0;
    int hit = 0;
    for (uint32_t o = 0; o < s->nobjects && !hit; o++) {
        const rtl_object *obj = &s->objects[o];
        if (obj->kind == RTL_OBJ_PLANE || !may_hit(m, s, o, &ri, q->tmin, q->tmax, &boxes))
            continue;
        for (uint32_t k = 0; k < obj->count && !hit; k++, prims++)
            hit = rtl_prim_any(s, rtl_object_prim(s, obj, k), r, q);
    }
    RTL_COUNT(q->counters, box_tests, boxes);
    RTL_COUNT(q->counters, prim_tests, prims);
    return hit;
}

static void mesh_aabb_stats(const void *impl, const struct rtl_scene *s, rtl_accel_stats *out)
{
    const mesh_aabb *m = impl;
    *out = (rtl_accel_stats){0};
    rtl_aabb all = rtl_aabb_empty();
    for (uint32_t o = 0; o < s->nobjects; o++)
        if (s->objects[o].kind != RTL_OBJ_PLANE)
            all = rtl_aabb_union(all, m->boxes[o]);
    /* Each mesh is a node over one leaf of its triangles; loose primitives
     * are tested by every ray. */
    double root = rtl_aabb_half_area(all);
    for (uint32_t o = 0; o < s->nobjects; o++) {
        const rtl_object *obj = &s->objects[o];
        if (obj->kind == RTL_OBJ_PLANE)
            continue;
        if (obj->kind == RTL_OBJ_MESH) {
            double a = root > 0 ? rtl_aabb_half_area(m->boxes[o]) / root : 1;
            out->nodes++;
            out->leaves++;
            out->sah_cost += 1 + a * obj->count;
            out->max_leaf_prims = obj->count > out->max_leaf_prims ? obj->count : out->max_leaf_prims;
            out->mean_leaf_prims += obj->count;
        } else {
            out->sah_cost += obj->count;
        }
    }
    out->mean_leaf_prims = out->leaves ? out->mean_leaf_prims / out->leaves : 0;
    out->max_depth = out->nodes ? 1 : 0;
    out->bytes = (double)s->nobjects * sizeof(rtl_aabb);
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
