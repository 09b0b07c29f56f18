/* What a sequence's next build may keep of the frame before's mesh trees
 * (rtl_reuse, accel.h): the comparison that decides it and the
 * bookkeeping of what was kept, shared by the structures that keep trees
 * (two_level.c, bvh_wide.c). */
#ifndef RTL_REUSE_H
#define RTL_REUSE_H

#include "accel/accel.h"

typedef enum rtl_mesh_change {
    RTL_MESH_NEW,   /* no tree of it to take, or other triangles: build */
    RTL_MESH_SAME,  /* the same stored triangles: keep its tree */
    RTL_MESH_MOVED, /* as many triangles, moved: refit its tree, if the policy says so */
} rtl_mesh_change;

/* The previous frame's structure (rtl_accel_build offers only one of the
 * type being built), or NULL. */
void *rtl_reuse_prev(const rtl_reuse *r);

/* How geometry mesh k of g compares with mesh k of the previous frame's
 * geometry, whose structure has a tree of it (has_tree). */
rtl_mesh_change rtl_reuse_compare(const rtl_reuse *r, const rtl_geometry *g, uint32_t k, int has_tree);

/* Whether a refitted tree of SAH cost `cost` may stand for a fresh one,
 * its cost when built being `fresh` (the ratio noted in r). */
int rtl_reuse_refit_holds(rtl_reuse *r, double cost, double fresh);

#endif
