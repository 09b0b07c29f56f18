/* The items a spatial structure over the whole world is built from: every
 * triangle of an instance without a transform (in world space already),
 * each instance under a transform as one item (its mesh gets a structure
 * of its own, in its own space), and every sphere; with their padded
 * boxes. Shared by the structures that are not binary BVHs (grid, kdtree),
 * whose leaves list items. */
#ifndef RTL_ITEMS_H
#define RTL_ITEMS_H

#include <stdint.h>

#include "accel/prim.h"
#include "geometry/aabb.h"
#include "scene/geometry.h"

typedef enum rtl_item_kind { RTL_ITEM_TRI, RTL_ITEM_SPHERE, RTL_ITEM_INSTANCE } rtl_item_kind;

/* TRI: stored triangle index, id (in a mesh's items: the triangle's place
 * in its mesh), instance; SPHERE: sphere index; INSTANCE: instance index,
 * and its mesh in inst. */
typedef struct rtl_item {
    uint32_t kind, index, id, inst;
} rtl_item;

/* Builds one structure over the items of a space: the world's (mesh -1),
 * or mesh m's triangles in its own space (id: place in the mesh). It takes
 * over items, built or not; boxes stay the caller's. Returns 0 on failure,
 * after rtl_fail() where the reason is its own. */
typedef int (*rtl_space_build_fn)(void *ctx, int32_t mesh, rtl_item *items, const rtl_aabb *boxes, uint32_t n);

/* Calls build for the world, then for each mesh that an instance under a
 * transform draws (the meshes whose structure instances share). 0 when a
 * build fails or memory runs out (then with an out-of-memory error unless
 * the build gave its own). */
int rtl_build_spaces(const rtl_geometry *g, rtl_space_build_fn build, void *ctx);

/* A triangle or sphere item against r, as rtl_tri_closest: in a mesh's
 * structure, base is the instance's first primitive id and inst the
 * instance; in the world's, base 0 and inst RTL_NO_INST (the item's own). */
static inline int rtl_item_closest(const rtl_geometry *g, const rtl_item *it, uint32_t base, uint32_t inst,
                                   const rtl_ray *r, const rtl_query *q, int found, rtl_hit *best)
{
    RTL_COUNT(q->counters, prim_tests, 1);
    if (it->kind == RTL_ITEM_TRI)
        return rtl_tri_closest(g, it->index, base + it->id, inst == RTL_NO_INST ? it->inst : inst, r, q, found, best);
    return rtl_sphere_closest(g, it->index, r, q, found, best);
}

static inline int rtl_item_any(const rtl_geometry *g, const rtl_item *it, const rtl_ray *r, const rtl_query *q)
{
    RTL_COUNT(q->counters, prim_tests, 1);
    return it->kind == RTL_ITEM_TRI ? rtl_tri_any(g, it->index, r, q) : rtl_sphere_any(g, it->index, r, q);
}

/* An instance item: points *r and *q at the ray and query of its mesh's
 * space (kept in l) and returns the instance. */
static inline const rtl_instance *rtl_item_enter(const rtl_geometry *g, const rtl_item *it, const rtl_ray **r,
                                                 const rtl_query **q, rtl_local *l)
{
    const rtl_instance *in = &g->instances[it->index];
    rtl_instance_space(g, in->xform, r, q, l);
    return in;
}

#endif
