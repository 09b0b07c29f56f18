/* The bounding volume hierarchy bvh-median, bvh-sah, bvh-lbvh and (before
 * its collapse) bvh-wide build: a flat array of 32-byte nodes, root at 0,
 * the two children of an interior node next to each other, built once over
 * an array of item boxes. One builder; the split method is a parameter. */
#ifndef RTL_BVH_H
#define RTL_BVH_H

#include <stdint.h>

#include "accel/accel.h"
#include "geometry/aabb.h"

/* Leaf when count > 0: items [first, first + count) of rtl_bvh.items.
 * Interior when count == 0: children at left and left + 1. lo and hi sit
 * at rtl_real offsets 0 and 4, the layout rtl_slab() reads. */
typedef struct rtl_bvh_node {
    rtl_real lo[3];
    uint32_t left_or_first;
    rtl_real hi[3];
    uint32_t count;
} rtl_bvh_node;

typedef enum rtl_split_method { RTL_SPLIT_MEDIAN, RTL_SPLIT_SAH, RTL_SPLIT_MORTON, RTL_SPLIT_SPATIAL } rtl_split_method;

/* Item i, known to lie in box, cut at planes (ascending) of axis: out[k]
 * the box of its piece between planes k - 1 and k, or empty
 * (rtl_tri_chop_boxes, rtl_box_chop_boxes): how spatial splits cut items. */
typedef void (*rtl_bvh_part_fn)(const void *ctx, uint32_t item, rtl_aabb box, int axis, const rtl_real *planes, int n,
                                rtl_aabb *out);

typedef struct rtl_bvh_params {
    rtl_split_method method;
    rtl_split_axis axis; /* median: the longest centroid axis, or a random one */
    int bins;            /* SAH: bins per axis */
    int max_leaf;        /* median: leaf size; SAH: largest leaf it may keep */
    uint64_t seed;       /* RTL_AXIS_RANDOM; fixed so that builds repeat */
    /* SAH: items are intersected in blocks of `block` (a power of two) at
     * `block_cost` a block (bvh-wide's packets); 0: one at a time at cost 1. */
    int block;
    rtl_real block_cost;
    int threads; /* building threads; 0: all cores */
    /* Spatial: items are cut by part(part_ctx, ...), into at most
     * budget x n extra references. */
    rtl_bvh_part_fn part;
    const void *part_ctx;
    rtl_real budget;
    /* Not spatial: 1 keeps the nodes in the order the threads took them,
     * with unused slots among them, for a tree that is only walked from
     * its root (bvh-wide collapses it): no renumbering pass and no second
     * copy of the nodes. nnodes still counts the tree's nodes. */
    int thread_order;
    /* SAH: 1 bins with SSE alone where the CPU has AVX2 (the same tree
     * either way; for the tests that say so). */
    int sse_bins;
} rtl_bvh_params;

typedef struct rtl_bvh {
    rtl_bvh_node *nodes;
    uint32_t nnodes;
    uint32_t *items; /* item indices in leaf order; with spatial splits an
                        item may be listed in several leaves */
    uint32_t nitems; /* references: the item count, or more after spatial splits */
    uint32_t depth;
} rtl_bvh;

/* Deepest tree the builder makes; traversal stacks are this deep. Below
 * it, a subtree that would go deeper is split at the index median. */
enum { RTL_BVH_MAX_DEPTH = 64 };

/* The SAH cost of intersecting n items: n, or by blocks. */
static inline rtl_real rtl_bvh_items_cost(const rtl_bvh_params *p, uint32_t n)
{
    /* A shift, not a division: the SAH sweep prices every plane twice. */
    return p->block > 1 ? (rtl_real)((n + (uint32_t)p->block - 1) >> __builtin_ctz((unsigned)p->block)) * p->block_cost
                        : (rtl_real)n;
}

/* A subtree of this many items or more is built as a task of its own. */
enum { RTL_BVH_TASK_ITEMS = 8192 };

/* The threads a build's loop over n items runs on: one for few items,
 * where starting threads costs more than it saves. */
int rtl_bvh_threads(const rtl_bvh_params *p, uint32_t n);

/* Builds over n boxes (n may be 0: an empty tree). 0 on no memory. */
int rtl_bvh_build(rtl_bvh *bvh, const rtl_aabb *boxes, uint32_t n, const rtl_bvh_params *p);
void rtl_bvh_free(rtl_bvh *bvh);

/* Every node's box recomputed from boxes (per item, as the build took
 * them), the topology kept: the refit of a tree whose items moved. A
 * node's box is the union of its items' or its children's, as the build
 * makes it, so a tree refitted to the boxes it was built over is itself.
 * Not for spatial splits, whose leaves hold clipped parts of items. */
void rtl_bvh_refit(rtl_bvh *bvh, const rtl_aabb *boxes);

/* The spatial-split build (bvh_spatial.c), which rtl_bvh_build calls for
 * RTL_SPLIT_SPATIAL. */
int rtl_bvh_build_spatial(rtl_bvh *bvh, const rtl_aabb *boxes, uint32_t n, const rtl_bvh_params *p);

/* Adds this tree's nodes, leaves, depth and leaf sizes to out; SAH cost
 * is added relative to root_half_area, with leaf_cost(item) the cost of
 * intersecting one item (1 for a primitive). */
void rtl_bvh_add_stats(const rtl_bvh *bvh, double root_half_area, rtl_accel_stats *out);

static inline rtl_aabb rtl_bvh_node_box(const rtl_bvh_node *n)
{
    return (rtl_aabb){v3(n->lo[0], n->lo[1], n->lo[2]), v3(n->hi[0], n->hi[1], n->hi[2])};
}

static inline void rtl_bvh_node_set_box(rtl_bvh_node *n, rtl_aabb b)
{
    n->lo[0] = b.lo.x, n->lo[1] = b.lo.y, n->lo[2] = b.lo.z;
    n->hi[0] = b.hi.x, n->hi[1] = b.hi.y, n->hi[2] = b.hi.z;
}

#endif
