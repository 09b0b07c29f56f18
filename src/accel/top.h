/* The world's top level, as every structure over the whole world holds it
 * (the grid and the kd-tree through items.c, the binary BVHs in
 * two_level.c, bvh-wide): an instance drawn without a transform lends its
 * triangles to the world, where they are in world space already, unless
 * the levels are 2 (every Mesh a tree of its own; a file's loose
 * Triangles stay in the world); an instance under a transform is one item,
 * whose mesh has a structure of its own in its own space; then every
 * sphere. Each structure lays the items out its own way; which items there
 * are, and in what order, is decided here alone. */
#ifndef RTL_TOP_H
#define RTL_TOP_H

#include <stdint.h>

#include "accel/bvh.h"
#include "accel/items.h"

typedef enum rtl_top_kind {
    RTL_TOP_TRIANGLES, /* instance i's triangles, each an item of the world */
    RTL_TOP_INSTANCE,  /* instance i, one item */
    RTL_TOP_SPHERE     /* sphere i */
} rtl_top_kind;

/* Whether instance i's triangles are items of the world themselves. */
int rtl_top_holds_triangles(const rtl_geometry *g, uint32_t i, rtl_levels levels);

/* How many items the world holds. */
uint64_t rtl_top_count(const rtl_geometry *g, rtl_levels levels);

/* fn for every entry of the world in order (each instance, then each
 * sphere), until it returns 0; returns 0 then, else 1. */
typedef int (*rtl_top_fn)(void *ctx, rtl_top_kind kind, uint32_t i);
int rtl_top_each(const rtl_geometry *g, rtl_levels levels, rtl_top_fn fn, void *ctx);

/* The box of mesh's structure in its own space (the structure built
 * first if it is not yet); 0 when it cannot be. */
typedef int (*rtl_top_mesh_box_fn)(void *ctx, uint32_t mesh, rtl_aabb *box);

/* The world's rtl_top_count items and their boxes, in rtl_top_each's
 * order, into items and boxes: {RTL_ITEM_TRI, stored, id, instance},
 * {RTL_ITEM_INSTANCE, instance, 0, mesh} boxed by mesh_box carried to the
 * world, {RTL_ITEM_SPHERE, sphere}. A mesh's triangles are boxed on the
 * threads p gives a loop over them (p NULL: one). 0 when mesh_box fails. */
int rtl_top_items(const rtl_geometry *g, rtl_levels levels, const rtl_bvh_params *p, rtl_top_mesh_box_fn mesh_box,
                  void *ctx, rtl_item *items, rtl_aabb *boxes);

#endif
