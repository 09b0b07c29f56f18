/* The items a spatial structure over the whole world is built from: every
 * triangle of an instance without a transform (in world space already),
 * each instance under a transform as one item (its mesh gets a structure
 * of its own, in its own space), and every sphere; with their padded
 * boxes. Shared by the structures that are not binary BVHs (grid, kdtree),
 * whose leaves list items. */
#ifndef RTL_ITEMS_H
#define RTL_ITEMS_H

#include <stdint.h>

#include "geometry/aabb.h"
#include "scene/geometry.h"

typedef enum rtl_item_kind { RTL_ITEM_TRI, RTL_ITEM_SPHERE, RTL_ITEM_INSTANCE } rtl_item_kind;

/* TRI: stored triangle index, id (in a mesh's items: the triangle's place
 * in its mesh), instance; SPHERE: sphere index; INSTANCE: instance index. */
typedef struct rtl_item {
    uint32_t kind, index, id, inst;
} rtl_item;

/* The world's items and boxes (malloc'd; free both), and in needs_mesh[m]
 * (g->nmeshes flags, zeroed by the caller) 1 for each mesh that an
 * instance under a transform draws. 0 when out of memory. */
int rtl_world_items(const rtl_geometry *g, uint8_t *needs_mesh, rtl_item **items, rtl_aabb **boxes, uint32_t *n);

/* Mesh m's triangles as items in its own space (id: place in the mesh). */
int rtl_mesh_items(const rtl_geometry *g, const rtl_mesh *m, rtl_item **items, rtl_aabb **boxes);

#endif
