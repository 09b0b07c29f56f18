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

/* A structure's own operations on its tree of one mesh, for
 * rtl_reuse_mesh: the frame before's tree (whether there is one, what
 * building it took, its SAH cost then), whether this structure refits its
 * trees, and how it takes that tree over, prices and drops it. */
typedef struct rtl_tree_reuse {
    int has_prev;
    double prev_built_ms, prev_fresh_cost;
    int can_refit;
    /* Takes the frame before's tree, refitted to this frame's vertices
     * when refit; 0 on no memory. */
    int (*take)(void *ctx, int refit);
    double (*cost)(void *ctx); /* the taken tree's SAH cost, as fresh_cost is priced */
    void (*drop)(void *ctx);   /* frees the taken tree: it decayed */
} rtl_tree_reuse;

typedef enum rtl_reuse_result {
    RTL_REUSE_FAILED, /* out of memory */
    RTL_REUSE_TAKEN,  /* kept or refitted: the tree is in place */
    RTL_REUSE_BUILD,  /* the caller builds it (counted as rebuilt) */
} rtl_reuse_result;

/* The keep / refit / rebuild policy for mesh k of a sequence's frame
 * (the rebuild and refit-limit settings), and its bookkeeping in r: the
 * same tree kept, a moved one refitted while its cost holds, else built
 * anew. r NULL (no sequence): build. */
rtl_reuse_result rtl_reuse_mesh(rtl_reuse *r, const rtl_geometry *g, uint32_t k, const rtl_tree_reuse *t, void *ctx);

#endif
