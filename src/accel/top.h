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

#include "accel/accel.h"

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

#endif
