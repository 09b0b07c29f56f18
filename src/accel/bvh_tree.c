/* A built BVH's own operations, apart from the builders (bvh.c, and
 * bvh_spatial.c which bvh.c hands spatial splits to): freeing, refitting,
 * statistics, and how many threads a build of n items takes. */
#include "accel/bvh.h"

#include <omp.h>
#include <stdlib.h>
#include <string.h>

int rtl_bvh_threads(const rtl_bvh_params *p, uint32_t n)
{
    return n < RTL_BVH_TASK_ITEMS ? 1 : p->threads > 0 ? p->threads : omp_get_num_procs();
}

static rtl_aabb refit_node(rtl_bvh *bvh, uint32_t i, const rtl_aabb *boxes)
{
    rtl_bvh_node *n = &bvh->nodes[i];
    rtl_aabb b = rtl_aabb_empty();
    if (n->count)
        for (uint32_t k = n->left_or_first; k < n->left_or_first + n->count; k++)
            b = rtl_aabb_union(b, boxes[bvh->items[k]]);
    else
        b = rtl_aabb_union(refit_node(bvh, n->left_or_first, boxes), refit_node(bvh, n->left_or_first + 1, boxes));
    rtl_bvh_node_set_box(n, b);
    return b;
}

void rtl_bvh_refit(rtl_bvh *bvh, const rtl_aabb *boxes)
{
    if (bvh->nnodes)
        refit_node(bvh, 0, boxes);
}

void rtl_bvh_free(rtl_bvh *bvh)
{
    free(bvh->nodes);
    free(bvh->items);
    memset(bvh, 0, sizeof *bvh);
}

void rtl_bvh_add_stats(const rtl_bvh *bvh, double root_half_area, rtl_accel_stats *out)
{
    for (uint32_t i = 0; i < bvh->nnodes; i++) {
        const rtl_bvh_node *n = &bvh->nodes[i];
        double a = root_half_area > 0 ? rtl_aabb_half_area(rtl_bvh_node_box(n)) / root_half_area : 1.0;
        out->nodes++;
        if (n->count) {
            out->leaves++;
            out->mean_leaf_prims += n->count; /* a sum until the caller divides */
            if (n->count > out->max_leaf_prims)
                out->max_leaf_prims = n->count;
            out->sah_cost += a * n->count;
        } else {
            out->sah_cost += a;
        }
    }
    if (bvh->depth > out->max_depth)
        out->max_depth = bvh->depth;
    out->bytes += (double)bvh->nnodes * sizeof(rtl_bvh_node) + (double)bvh->nitems * sizeof(uint32_t);
}
