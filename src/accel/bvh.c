/* Top-down BVH construction: object median (bvh-median) or binned SAH
 * with SAH-driven leaves (bvh-sah). O(n log n); no allocation per node. */
#include "accel/bvh.h"

#include <stdlib.h>
#include <string.h>

#include "util/alloc.h"

enum { MAX_BINS = 64, WIDE_NODE = 4096 };

/* The builder partitions these records in place, so that every pass over
 * a node's items reads memory in order (items hold only indices). */
typedef struct ref {
    rtl_aabb box;
    uint32_t item;
} ref;

typedef struct builder {
    rtl_bvh *bvh;
    ref *refs;
    const rtl_bvh_params *p;
    uint64_t rng;
} builder;

/* One coordinate of rtl_aabb_centre(r->box), without the other two. */
static inline float centroid(const ref *r, int axis)
{
    return 0.5f * (v3_comp(r->box.lo, axis) + v3_comp(r->box.hi, axis));
}

typedef struct range {
    uint32_t first, count;
    rtl_aabb box, cbox; /* of the items' boxes, of their centroids */
} range;

static void set_box(rtl_bvh_node *n, rtl_aabb b)
{
    n->lo[0] = b.lo.x, n->lo[1] = b.lo.y, n->lo[2] = b.lo.z;
    n->hi[0] = b.hi.x, n->hi[1] = b.hi.y, n->hi[2] = b.hi.z;
}

static void measure(const builder *b, range *r)
{
    r->box = r->cbox = rtl_aabb_empty();
    for (uint32_t i = r->first; i < r->first + r->count; i++) {
        r->box = rtl_aabb_union(r->box, b->refs[i].box);
        r->cbox = rtl_aabb_grow(r->cbox, rtl_aabb_centre(b->refs[i].box));
    }
}

static void swap_refs(ref *a, ref *b)
{
    ref t = *a;
    *a = *b;
    *b = t;
}

static int longest_axis(rtl_vec3 e) { return e.x >= e.y && e.x >= e.z ? 0 : e.y >= e.z ? 1 : 2; }

/* Quickselect with a three-way partition: puts the k-th smallest centroid
 * (on axis) at items[k] and the smaller ones before it, in expected O(n);
 * runs of equal keys (all centroids equal) end it at once. */
static void select_kth(builder *b, uint32_t lo, uint32_t hi, uint32_t k, int axis)
{
    ref *rf = b->refs;
    while (hi - lo > 1) {
        float pivot = centroid(&rf[lo + (hi - lo) / 2], axis);
        uint32_t lt = lo, gt = hi, i = lo;
        while (i < gt) {
            float c = centroid(&rf[i], axis);
            if (c < pivot)
                swap_refs(&rf[i++], &rf[lt++]);
            else if (c > pivot)
                swap_refs(&rf[i], &rf[--gt]);
            else
                i++;
        }
        if (k < lt)
            hi = lt;
        else if (k >= gt)
            lo = gt;
        else
            return;
    }
}

static uint32_t split_median(builder *b, const range *r)
{
    rtl_vec3 ext = v3_sub(r->cbox.hi, r->cbox.lo);
    int axis;
    if (b->p->axis == RTL_AXIS_RANDOM) {
        b->rng = b->rng * 6364136223846793005ull + 1442695040888963407ull;
        axis = (int)((b->rng >> 33) % 3);
    } else {
        axis = longest_axis(ext);
    }
    uint32_t mid = r->first + r->count / 2;
    select_kth(b, r->first, r->first + r->count, mid, axis);
    return mid - r->first;
}

static int bin_of(float c, float lo, float scale, int nbins)
{
    int i = (int)((c - lo) * scale);
    return i < 0 ? 0 : i >= nbins ? nbins - 1 : i;
}

/* The SAH cost of intersecting n items: n, or by blocks. */
static inline float items_cost(const rtl_bvh_params *p, uint32_t n)
{
    return p->block > 1 ? (float)((n + (uint32_t)p->block - 1) / (uint32_t)p->block) * p->block_cost : (float)n;
}

/* Binned SAH, binned in one pass over the items: on all three axes, but
 * for nodes above WIDE_NODE items only on the longest centroid axis, which
 * is nearly always where the best split of a big node lies and costs a
 * third of the time (the top levels are most of a build). Returns the left
 * count of the best split, having partitioned the range, or 0 to make a
 * leaf. Costs: traversal 1, intersection 1 per item. */
static uint32_t split_sah(builder *b, const range *r)
{
    int nbins = b->p->bins < 2 ? 2 : b->p->bins > MAX_BINS ? MAX_BINS : b->p->bins;
    /* A node of n items has at most n - 1 distinct splits: more bins than
     * items only lengthen the sweep, which dominates the many small nodes. */
    if ((uint32_t)nbins > r->count)
        nbins = r->count < 2 ? 2 : (int)r->count;
    float lo[3], scale[3];
    rtl_aabb bb[3][MAX_BINS];
    uint32_t cnt[3][MAX_BINS] = {{0}};
    int only = r->count > WIDE_NODE ? longest_axis(v3_sub(r->cbox.hi, r->cbox.lo)) : -1;
    for (int a = 0; a < 3; a++) {
        float ext = v3_comp(r->cbox.hi, a) - (lo[a] = v3_comp(r->cbox.lo, a));
        scale[a] = ext > 0 && (only < 0 || a == only) ? nbins / ext : 0.0f; /* 0: not binned */
        for (int i = 0; i < nbins; i++)
            bb[a][i] = rtl_aabb_empty();
    }
    for (uint32_t i = r->first; i < r->first + r->count; i++) {
        const ref *rf = &b->refs[i];
        for (int a = 0; a < 3; a++) {
            if (scale[a] == 0.0f)
                continue;
            int k = bin_of(centroid(rf, a), lo[a], scale[a], nbins);
            bb[a][k] = rtl_aabb_union(bb[a][k], rf->box);
            cnt[a][k]++;
        }
    }
    float best_cost = INFINITY, parent = rtl_aabb_half_area(r->box);
    int best_axis = -1, best_plane = 0;
    for (int a = 0; a < 3; a++) {
        if (scale[a] == 0.0f)
            continue;
        /* Sweep from the right for areas and counts, then from the left. */
        float right_area[MAX_BINS];
        uint32_t right_cnt[MAX_BINS];
        rtl_aabb acc = rtl_aabb_empty();
        uint32_t n = 0;
        for (int i = nbins - 1; i > 0; i--) {
            acc = rtl_aabb_union(acc, bb[a][i]);
            n += cnt[a][i];
            right_area[i] = rtl_aabb_half_area(acc);
            right_cnt[i] = n;
        }
        acc = rtl_aabb_empty();
        n = 0;
        for (int i = 0; i < nbins - 1; i++) {
            acc = rtl_aabb_union(acc, bb[a][i]);
            n += cnt[a][i];
            if (!n || !right_cnt[i + 1])
                continue;
            float cost = 1.0f + (rtl_aabb_half_area(acc) * items_cost(b->p, n) +
                                 right_area[i + 1] * items_cost(b->p, right_cnt[i + 1])) / parent;
            if (cost < best_cost) {
                best_cost = cost;
                best_axis = a;
                best_plane = i + 1;
            }
        }
    }
    if (best_axis < 0 || (best_cost >= items_cost(b->p, r->count) && r->count <= (uint32_t)b->p->max_leaf))
        return best_axis < 0 && r->count > (uint32_t)b->p->max_leaf ? r->count / 2 : 0;
    uint32_t i = r->first, j = r->first + r->count;
    while (i < j) {
        if (bin_of(centroid(&b->refs[i], best_axis), lo[best_axis], scale[best_axis], nbins) < best_plane)
            i++;
        else
            swap_refs(&b->refs[i], &b->refs[--j]);
    }
    return i - r->first;
}

static void build_node(builder *b, uint32_t index, range r, uint32_t depth)
{
    rtl_bvh *bvh = b->bvh;
    rtl_bvh_node *node = &bvh->nodes[index];
    set_box(node, r.box);
    if (depth + 1 > bvh->depth)
        bvh->depth = depth + 1;
    uint32_t nleft = 0;
    int leaf_ok = r.count <= (uint32_t)b->p->max_leaf;
    if (r.count > 1 && !(b->p->method == RTL_SPLIT_MEDIAN && leaf_ok)) {
        if (depth + 1 >= RTL_BVH_MAX_DEPTH - 1)
            nleft = leaf_ok ? 0 : r.count / 2; /* keep the stack bounded */
        else
            nleft = b->p->method == RTL_SPLIT_MEDIAN ? split_median(b, &r) : split_sah(b, &r);
    }
    if (nleft == 0 || nleft == r.count) {
        node->left_or_first = r.first;
        node->count = r.count;
        return;
    }
    uint32_t left = bvh->nnodes;
    bvh->nnodes += 2;
    node->left_or_first = left;
    node->count = 0;
    range lr = {.first = r.first, .count = nleft}, rr = {.first = r.first + nleft, .count = r.count - nleft};
    measure(b, &lr);
    measure(b, &rr);
    build_node(b, left, lr, depth + 1);
    build_node(b, left + 1, rr, depth + 1);
}

int rtl_bvh_build(rtl_bvh *bvh, const rtl_aabb *boxes, uint32_t n, const rtl_bvh_params *p)
{
    memset(bvh, 0, sizeof *bvh);
    if (n == 0)
        return 1;
    builder b = {bvh, rtl_alloc_large(n * sizeof(ref)), p, p->seed};
    bvh->items = rtl_alloc_large(n * sizeof *bvh->items);
    bvh->nodes = rtl_alloc_large(2 * (size_t)n * sizeof *bvh->nodes);
    if (!b.refs || !bvh->items || !bvh->nodes) {
        free(b.refs);
        rtl_bvh_free(bvh);
        return 0;
    }
    for (uint32_t i = 0; i < n; i++)
        b.refs[i] = (ref){boxes[i], i};
    bvh->nitems = n;
    bvh->nnodes = 1;
    range root = {.first = 0, .count = n};
    measure(&b, &root);
    build_node(&b, 0, root, 0);
    for (uint32_t i = 0; i < n; i++)
        bvh->items[i] = b.refs[i].item;
    free(b.refs);
    return 1;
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
