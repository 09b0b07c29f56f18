/* Top-down BVH construction: object median (bvh-median), binned SAH with
 * SAH-driven leaves (bvh-sah, bvh-wide), O(n log n), or the linear BVH's
 * splits of items sorted along a Morton curve (bvh-lbvh), O(n), on every core:
 * a subtree of TASK_ITEMS items or more is built as an OpenMP task. Nodes
 * are numbered as the threads take them, then renumbered in the order a
 * sequential build gives them: the tree does not depend on the thread
 * count. */
#include "accel/bvh.h"

#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "accel/morton.h"
#include "math/float4.h"
#include "util/alloc.h"
#include "util/cpu.h"

enum { MAX_BINS = 64, WIDE_NODE = 4096, TASK_ITEMS = RTL_BVH_TASK_ITEMS };

/* The builder partitions these records in place, so that every pass over
 * a node's items reads memory in order. 32 bytes: lo and hi load as four
 * floats each (the fourth lane, item or pad, is carried and ignored). */
typedef struct ref {
    rtl_real lo[3];
    uint32_t item;
    rtl_real hi[3];
    uint32_t pad;
} ref;

/* A box as four-rtl_real lanes (x, y, z, ignored). */
typedef struct box4 {
    _Alignas(16) rtl_real lo[4];
    rtl_real hi[4];
} box4;

static inline box4 box4_empty(void)
{
    return (box4){{INFINITY, INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY, -INFINITY}};
}

static inline void box4_grow(box4 *b, rtl_f4 lo, rtl_f4 hi)
{
    f4_store(b->lo, f4_min(f4_load(b->lo), lo));
    f4_store(b->hi, f4_max(f4_load(b->hi), hi));
}

/* Half the surface area of a box in two registers. */
static inline rtl_real f4_half_area(rtl_f4 lo, rtl_f4 hi)
{
    rtl_real d[4];
    f4_store(d, f4_sub(hi, lo));
    return d[0] >= 0 ? d[0] * d[1] + d[1] * d[2] + d[2] * d[0] : RTL_R(0.0);
}

static inline rtl_real box4_half_area(const box4 *b) { return f4_half_area(f4_load(b->lo), f4_load(b->hi)); }

/* A run of refs, with the bounds of their boxes and of their centroids;
 * centroids are doubled (lo + hi), which bins as well and saves a multiply. */
typedef struct range {
    uint32_t first, count;
    box4 box, cbox;
} range;

/* A thread's run of free nodes, on a cache line of its own, and the
 * pairs it took and the deepest of them (the tree's size and depth when
 * the nodes keep the threads' order). */
typedef struct cursor {
    uint32_t next, end, pairs, depth;
    char pad[48];
} cursor;

typedef struct builder {
    ref *refs;
    rtl_bvh_node *nodes; /* in the order the threads take them */
    cursor *cursors;     /* per thread */
    uint32_t taken;      /* nodes handed out as runs, atomically */
    const rtl_bvh_params *p;
    int avx2; /* bins grown with AVX2 (the same bins) */
} builder;

/* Node pairs a thread takes at once: one atomic add per run rather than
 * per node, which two threads splitting small nodes would fight over.
 * Pairs start at even indices, each on one cache line of the nodes (the
 * root at 0, 1 unused): a node's children are read together. */
enum { RUN_PAIRS = 512, FIRST_PAIR = 2 };

/* A pair of nodes at depth + 1. */
static uint32_t take_pair(builder *b, uint32_t depth)
{
    cursor *c = &b->cursors[omp_get_thread_num()];
    c->pairs++;
    c->depth = depth + 2 > c->depth ? depth + 2 : c->depth;
    if (c->next == c->end) {
        c->next = __atomic_fetch_add(&b->taken, 2 * RUN_PAIRS, __ATOMIC_RELAXED);
        c->end = c->next + 2 * RUN_PAIRS;
    }
    uint32_t pair = c->next;
    c->next += 2;
    return pair;
}

static inline rtl_f4 ref_centroid2(const ref *r) { return f4_add(f4_load(r->lo), f4_load(r->hi)); }

static void measure(const builder *b, range *r)
{
    r->box = r->cbox = box4_empty();
    for (uint32_t i = r->first; i < r->first + r->count; i++) {
        const ref *rf = &b->refs[i];
        box4_grow(&r->box, f4_load(rf->lo), f4_load(rf->hi));
        rtl_f4 c = ref_centroid2(rf);
        box4_grow(&r->cbox, c, c);
    }
}

static void swap_refs(ref *a, ref *b)
{
    ref t = *a;
    *a = *b;
    *b = t;
}

static int longest_axis(const box4 *b)
{
    rtl_real x = b->hi[0] - b->lo[0], y = b->hi[1] - b->lo[1], z = b->hi[2] - b->lo[2];
    return x >= y && x >= z ? 0 : y >= z ? 1 : 2;
}

/* Quickselect with a three-way partition: puts the k-th smallest centroid
 * (on axis) at items[k] and the smaller ones before it, in expected O(n);
 * runs of equal keys (all centroids equal) end it at once. */
static void select_kth(builder *b, uint32_t lo, uint32_t hi, uint32_t k, int axis)
{
    ref *rf = b->refs;
    while (hi - lo > 1) {
        const ref *mid = &rf[lo + (hi - lo) / 2];
        rtl_real pivot = mid->lo[axis] + mid->hi[axis];
        uint32_t lt = lo, gt = hi, i = lo;
        while (i < gt) {
            rtl_real c = rf[i].lo[axis] + rf[i].hi[axis];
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

/* The random axis of a node drawn from the seed and the node's place, not
 * from a sequence, so that tasks in any order draw the same axes. */
static int random_axis(uint64_t seed, const range *r)
{
    uint64_t x = seed ^ ((uint64_t)r->first << 32 | r->count);
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return (int)((x ^ (x >> 31)) % 3);
}

static uint32_t split_median(builder *b, const range *r)
{
    int axis = b->p->axis == RTL_AXIS_RANDOM ? random_axis(b->p->seed, r) : longest_axis(&r->cbox);
    uint32_t mid = r->first + r->count / 2;
    select_kth(b, r->first, r->first + r->count, mid, axis);
    return mid - r->first;
}

/* How a node's centroids fall into bins: bin = (c - lo) * scale, clamped. */
typedef struct binning {
    int nbins;
    rtl_real lo[4], scale[4]; /* scale 0: the axis is not binned */
} binning;

static inline int bin_on(const binning *bn, const ref *rf, int axis)
{
    rtl_real x = (rf->lo[axis] + rf->hi[axis] - bn->lo[axis]) * bn->scale[axis];
    x = x > RTL_R(0.0) ? x : RTL_R(0.0);
    return (int)(x < (rtl_real)(bn->nbins - 1) ? x : (rtl_real)(bn->nbins - 1));
}

/* A bin's bounds as (-lo, hi), so that one maximum of eight lanes grows
 * both halves where the CPU has AVX: max(-a, -b) is -min(a, b) exactly,
 * zeros' signs and NaN included (either picks its second operand unless
 * the first is strictly beyond it), so the bins are the same either way. */
typedef struct bin_box {
    _Alignas(32) rtl_real nlo[4];
    rtl_real hi[4];
} bin_box;

static inline rtl_f4 f4_neg(rtl_f4 a) { return f4_sub(f4_set1(RTL_R(-0.0)), a); }

typedef struct bins {
    bin_box box[3][MAX_BINS];
    uint32_t count[3][MAX_BINS];
} bins;

/* Nodes of more refs than these bin them into two or four sets of bins. */
enum { TWO_SETS_FROM = 64, FOUR_SETS_FROM = 128 };

/* fill_bins_sse, and fill_bins_avx2 where the build targets x86-64 with
 * float reals (accel/bvh_bins.h). */
#define BINS(name) name##_sse
#define BINS_AVX 0
#include "accel/bvh_bins.h"
#undef BINS
#undef BINS_AVX
#if defined(__x86_64__) && !defined(RTL_DOUBLE)
#define HAVE_AVX2_BINS 1
RTL_TARGET_PUSH(RTL_AVX2_FEATURES)
#include <immintrin.h>
#define BINS(name) name##_avx2
#define BINS_AVX 1
#include "accel/bvh_bins.h"
#undef BINS
#undef BINS_AVX
RTL_TARGET_POP
#else
#define HAVE_AVX2_BINS 0
#endif

typedef struct split {
    rtl_real cost;
    int axis, plane; /* left: bins [0, plane) */
} split;

/* The cheapest plane of one axis's bins, swept from the right for areas
 * and counts, then from the left. */
static void best_plane(const builder *b, const bins *bs, int a, int nbins, rtl_real parent, split *best)
{
    rtl_real right_area[MAX_BINS];
    uint32_t right_cnt[MAX_BINS];
    box4 acc = box4_empty();
    rtl_f4 lo = f4_load(acc.lo), hi = f4_load(acc.hi);
    uint32_t n = 0;
    for (int i = nbins - 1; i > 0; i--) {
        lo = f4_min(lo, f4_neg(f4_load(bs->box[a][i].nlo))), hi = f4_max(hi, f4_load(bs->box[a][i].hi));
        n += bs->count[a][i];
        right_area[i] = f4_half_area(lo, hi);
        right_cnt[i] = n;
    }
    lo = f4_load(acc.lo), hi = f4_load(acc.hi);
    n = 0;
    split mine = *best;
    for (int i = 0; i < nbins - 1; i++) {
        lo = f4_min(lo, f4_neg(f4_load(bs->box[a][i].nlo))), hi = f4_max(hi, f4_load(bs->box[a][i].hi));
        n += bs->count[a][i];
        if (!n || !right_cnt[i + 1])
            continue;
        rtl_real cost = RTL_R(1.0) + (f4_half_area(lo, hi) * rtl_bvh_items_cost(b->p, n) +
                             right_area[i + 1] * rtl_bvh_items_cost(b->p, right_cnt[i + 1])) / parent;
        if (cost < mine.cost)
            mine = (split){cost, a, i + 1};
    }
    *best = mine;
}

/* Partitions r by the split, measuring both sides as it goes. (A Lomuto
 * partition without branches, the bounds fed through masks, measured
 * slower: neighbouring refs mostly go the same way, and the branch
 * predicts them.) */
static uint32_t partition(builder *b, const range *r, const binning *bn, const split *sp, range *left, range *right)
{
    ref *rf = b->refs;
    uint32_t i = r->first, j = r->first + r->count;
    box4 lb = box4_empty(), lc = box4_empty(), rb = box4_empty(), rc = box4_empty();
    while (i < j) {
        rtl_f4 lo = f4_load(rf[i].lo), hi = f4_load(rf[i].hi), c = f4_add(lo, hi);
        if (bin_on(bn, &rf[i], sp->axis) < sp->plane) {
            box4_grow(&lb, lo, hi), box4_grow(&lc, c, c);
            i++;
        } else {
            box4_grow(&rb, lo, hi), box4_grow(&rc, c, c);
            swap_refs(&rf[i], &rf[--j]);
        }
    }
    left->box = lb, left->cbox = lc, right->box = rb, right->cbox = rc;
    return i - r->first;
}

/* A node of this many refs or fewer is partitioned without branches. */
enum { SMALL_NODE = 32 };

/* partition for a small node, whose refs, unlike a big node's runs, go
 * either way at random, so that a branch on each mispredicts: each ref is
 * written to the end of both sides' lists, and the side it goes to keeps
 * it. The left refs come first, each side in its old order (not
 * partition's order: a leaf's items in another order, the same tree). */
static uint32_t partition_small(builder *b, const range *r, const binning *bn, const split *sp, range *left,
                                range *right)
{
    ref sides[2][SMALL_NODE];
    ref *rf = b->refs + r->first;
    uint32_t n[2] = {0, 0};
    box4 box[2] = {box4_empty(), box4_empty()}, cbox[2] = {box4_empty(), box4_empty()};
    for (uint32_t i = 0; i < r->count; i++) {
        uint32_t k = bin_on(bn, &rf[i], sp->axis) >= sp->plane;
        rtl_f4 lo = f4_load(rf[i].lo), hi = f4_load(rf[i].hi), c = f4_add(lo, hi);
        box4_grow(&box[k], lo, hi), box4_grow(&cbox[k], c, c);
        sides[0][n[0]] = rf[i];
        sides[1][n[1]] = rf[i];
        n[0] += k ^ 1u, n[1] += k;
    }
    for (uint32_t i = 0; i < n[0]; i++)
        rf[i] = sides[0][i];
    for (uint32_t i = 0; i < n[1]; i++)
        rf[n[0] + i] = sides[1][i];
    *left = (range){r->first, n[0], box[0], cbox[0]};
    *right = (range){r->first + n[0], n[1], box[1], cbox[1]};
    return n[0];
}

/* A box with no NaN, its lo not above its hi, and a finite centroid. */
static int ref_ordinary(const ref *rf)
{
    int ok = 1;
    for (int a = 0; a < 3; a++) {
        rtl_real c = rf->lo[a] + rf->hi[a];
        ok &= rf->lo[a] <= rf->hi[a] && c - c == RTL_R(0.0);
    }
    return ok;
}

/* Two refs: the node nearly half of all splits are tried on (the 1M
 * sphere's), most of them to become leaves. split_sah bins them in two bins,
 * one ref a bin on every axis it bins, at one cost on each (the sum's two
 * terms commute), so the first such axis wins, the lower centroid left:
 * this is its answer without the bins, the same tree. -1: ask split_sah
 * (a box it would treat otherwise). */
static int split_pair(builder *b, const range *r, range *left, range *right)
{
    ref *rf = b->refs + r->first;
    if (b->p->max_leaf < 2 || !ref_ordinary(&rf[0]) || !ref_ordinary(&rf[1]))
        return -1;
    int axis = 0;
    for (rtl_real ext; axis < 3; axis++) /* split_sah's test of a binned axis */
        if ((ext = r->cbox.hi[axis] - r->cbox.lo[axis]) > 0 && RTL_R(2.0) / ext != RTL_R(0.0))
            break;
    if (axis == 3)
        return 0;
    if (rf[1].lo[axis] + rf[1].hi[axis] < rf[0].lo[axis] + rf[0].hi[axis])
        swap_refs(&rf[0], &rf[1]);
    range sides[2] = {{.first = r->first, .count = 1}, {.first = r->first + 1, .count = 1}};
    measure(b, &sides[0]);
    measure(b, &sides[1]);
    rtl_real one = rtl_bvh_items_cost(b->p, 1);
    rtl_real cost = RTL_R(1.0) + (box4_half_area(&sides[0].box) * one + box4_half_area(&sides[1].box) * one) /
                                     box4_half_area(&r->box);
    if (!(cost < INFINITY) || cost >= rtl_bvh_items_cost(b->p, 2))
        return 0;
    *left = sides[0], *right = sides[1];
    return 1;
}

/* Whether no split of a small node can cost less than its leaf, proved
 * without the bins (Embree makes leaves of its block size unbinned; this
 * keeps the tree the same): the children's boxes hold the largest ref's
 * box and at least the smallest's, and each child costs at least one
 * item, so 1 + (A_max + A_min) c1 / A bounds every plane's cost from
 * below, in the sweep's own float operations, each monotone for boxes
 * with lo <= hi. Tried only where it can hold (c_n - 1 <= c1: bvh-wide's
 * nodes up to a packet, 53 % of its small nodes on the 1M sphere). */
static int leaf_by_bound(const builder *b, const range *r)
{
    const rtl_real c1 = rtl_bvh_items_cost(b->p, 1), cn = rtl_bvh_items_cost(b->p, r->count);
    if (r->count > (uint32_t)b->p->max_leaf || cn - RTL_R(1.0) > c1)
        return 0;
    const ref *rf = b->refs + r->first;
    rtl_real amax = RTL_R(0.0), amin = INFINITY;
    int ok = 1;
    for (uint32_t i = 0; i < r->count; i++) {
        rtl_real a = f4_half_area(f4_load(rf[i].lo), f4_load(rf[i].hi));
        amax = a > amax ? a : amax, amin = a < amin ? a : amin;
        ok &= ref_ordinary(&rf[i]);
    }
    return ok && RTL_R(1.0) + (amax * c1 + amin * c1) / box4_half_area(&r->box) >= cn;
}

/* Binned SAH on all three axes, but for nodes above WIDE_NODE items only
 * on the longest centroid axis, which is nearly always where the best
 * split of a big node lies and costs a third of the time (the top levels
 * are most of a build). Returns the left count of the best split, having
 * partitioned the range and measured both sides, or 0 to make a leaf.
 * Costs: traversal 1, intersection 1 per item (or per block). */
static uint32_t split_sah(builder *b, const range *r, range *left, range *right)
{
    if (r->count == 2) {
        int k = split_pair(b, r, left, right);
        if (k >= 0)
            return (uint32_t)k;
    }
    if (r->count <= SMALL_NODE && leaf_by_bound(b, r))
        return 0;
    binning bn = {.nbins = b->p->bins < 2 ? 2 : b->p->bins > MAX_BINS ? MAX_BINS : b->p->bins};
    /* A node of n items has at most n - 1 distinct splits: more bins than
     * items only lengthen the sweep, which dominates the many small nodes.
     * (Embree's 4 + n / 20 bins measured no faster, and its trees costlier.) */
    if ((uint32_t)bn.nbins > r->count)
        bn.nbins = r->count < 2 ? 2 : (int)r->count;
    int only = r->count > WIDE_NODE ? longest_axis(&r->cbox) : -1;
    for (int a = 0; a < 4; a++) {
        rtl_real ext = a < 3 ? r->cbox.hi[a] - (bn.lo[a] = r->cbox.lo[a]) : RTL_R(0.0);
        bn.scale[a] = ext > 0 && (only < 0 || a == only) ? bn.nbins / ext : RTL_R(0.0);
        if (a == 3)
            bn.lo[a] = RTL_R(0.0);
    }
    bins bs[4];
    int a0 = only < 0 ? 0 : only, a1 = only < 0 ? 3 : only + 1;
#if HAVE_AVX2_BINS
    if (b->avx2)
        fill_bins_avx2(b->refs, r, &bn, a0, a1, bs);
    else
#endif
        fill_bins_sse(b->refs, r, &bn, a0, a1, bs);
    split best = {INFINITY, -1, 0};
    rtl_real parent = box4_half_area(&r->box);
    for (int a = a0; a < a1; a++)
        if (bn.scale[a] != RTL_R(0.0))
            best_plane(b, bs, a, bn.nbins, parent, &best);
    if (best.axis < 0 || (best.cost >= rtl_bvh_items_cost(b->p, r->count) && r->count <= (uint32_t)b->p->max_leaf)) {
        if (best.axis >= 0 || r->count <= (uint32_t)b->p->max_leaf)
            return 0;
        /* No plane separates the centroids (all equal): halve by index. */
        *left = (range){.first = r->first, .count = r->count / 2};
        *right = (range){.first = r->first + r->count / 2, .count = r->count - r->count / 2};
        measure(b, left);
        measure(b, right);
        return left->count;
    }
    if (r->count <= SMALL_NODE)
        return partition_small(b, r, &bn, &best, left, right);
    uint32_t nleft = partition(b, r, &bn, &best, left, right);
    left->first = r->first, left->count = nleft;
    right->first = r->first + nleft, right->count = r->count - nleft;
    return nleft;
}

/* How a node splits (0: a leaf), with its children's ranges measured. */
static uint32_t choose(builder *b, const range *r, uint32_t depth, range *left, range *right)
{
    int leaf_ok = r->count <= (uint32_t)b->p->max_leaf;
    if (r->count <= 1 || (b->p->method == RTL_SPLIT_MEDIAN && leaf_ok))
        return 0;
    uint32_t nleft;
    if (depth + 1 >= RTL_BVH_MAX_DEPTH - 1) {
        if (leaf_ok)
            return 0;
        nleft = r->count / 2; /* keep the stack bounded */
    } else if (b->p->method == RTL_SPLIT_SAH) {
        return split_sah(b, r, left, right);
    } else {
        nleft = split_median(b, r);
    }
    *left = (range){.first = r->first, .count = nleft};
    *right = (range){.first = r->first + nleft, .count = r->count - nleft};
    measure(b, left);
    measure(b, right);
    return nleft;
}

static void set_box(rtl_bvh_node *n, const box4 *b)
{
    memcpy(n->lo, b->lo, sizeof n->lo);
    memcpy(n->hi, b->hi, sizeof n->hi);
}

static void build_node(builder *b, uint32_t index, range r, uint32_t depth)
{
    rtl_bvh_node *node = &b->nodes[index];
    set_box(node, &r.box);
    range lr, rr;
    uint32_t nleft = choose(b, &r, depth, &lr, &rr);
    if (nleft == 0 || nleft == r.count) {
        node->left_or_first = r.first;
        node->count = r.count;
        return;
    }
    uint32_t pair = take_pair(b, depth);
    node->left_or_first = pair;
    node->count = 0;
    if (r.count >= TASK_ITEMS) {
#pragma omp task default(none) firstprivate(b, pair, lr, depth)
        build_node(b, pair, lr, depth + 1);
    } else {
        build_node(b, pair, lr, depth + 1);
    }
    build_node(b, pair + 1, rr, depth + 1);
}

/* ---- the linear BVH: items in Morton order, split where the codes do --- */

/* The subtree of sorted refs [first, first + count) at node index, boxes
 * filled in on the way back up; returns its box. Leaves of up to max_leaf
 * items, as soon as they are that small: there is no cost to weigh. */
static box4 build_morton(builder *b, const uint32_t *codes, uint32_t index, uint32_t first, uint32_t count,
                         uint32_t depth)
{
    rtl_bvh_node *node = &b->nodes[index];
    if (count <= (uint32_t)b->p->max_leaf) {
        range r = {.first = first, .count = count};
        measure(b, &r);
        set_box(node, &r.box);
        node->left_or_first = first;
        node->count = count;
        return r.box;
    }
    /* 30 bits of code, then halving equal codes, stay far above the
     * depth limit short of 2^32 items; the limit is kept all the same. */
    uint32_t nleft = depth + 1 >= RTL_BVH_MAX_DEPTH - 1 ? count / 2 : rtl_morton_split(codes, first, count);
    uint32_t pair = take_pair(b, depth);
    node->left_or_first = pair;
    node->count = 0;
    box4 lb, rb;
    if (count >= TASK_ITEMS) {
#pragma omp task default(none) shared(lb) firstprivate(b, codes, pair, first, nleft, depth)
        lb = build_morton(b, codes, pair, first, nleft, depth + 1);
        rb = build_morton(b, codes, pair + 1, first + nleft, count - nleft, depth + 1);
#pragma omp taskwait
    } else {
        lb = build_morton(b, codes, pair, first, nleft, depth + 1);
        rb = build_morton(b, codes, pair + 1, first + nleft, count - nleft, depth + 1);
    }
    box4_grow(&lb, f4_load(rb.lo), f4_load(rb.hi));
    set_box(node, &lb);
    return lb;
}

/* The refs in the Morton order of their centroids, and those codes: the
 * centroids' box, a code each, a radix sort of (code, item), the refs
 * laid out in that order. 0 on no memory. */
static int start_morton(builder *b, const rtl_aabb *boxes, uint32_t n, int threads, uint32_t *codes)
{
    uint32_t *items = rtl_alloc_large(n * sizeof *items), *tmp = rtl_alloc_large(2 * (size_t)n * sizeof *tmp);
    int ok = items && tmp;
    box4 cbox = box4_empty();
#pragma omp parallel num_threads(threads) if (ok)
    {
        box4 mine = box4_empty();
#pragma omp for schedule(static)
        for (uint32_t i = 0; i < n; i++) {
            rtl_vec3 c = v3_add(boxes[i].lo, boxes[i].hi);
            const rtl_real f[4] = {c.x, c.y, c.z, RTL_R(0.0)};
            box4_grow(&mine, f4_load(f), f4_load(f));
        }
#pragma omp critical
        box4_grow(&cbox, f4_load(mine.lo), f4_load(mine.hi));
#pragma omp barrier
        rtl_real lo[3], inv[3];
        for (int a = 0; a < 3; a++) {
            rtl_real ext = cbox.hi[a] - cbox.lo[a];
            lo[a] = cbox.lo[a], inv[a] = ext > 0 ? RTL_R(1.0) / ext : RTL_R(0.0);
        }
#pragma omp for schedule(static)
        for (uint32_t i = 0; i < n; i++) {
            rtl_vec3 c = v3_add(boxes[i].lo, boxes[i].hi);
            codes[i] = rtl_morton3((c.x - lo[0]) * inv[0], (c.y - lo[1]) * inv[1], (c.z - lo[2]) * inv[2]);
            items[i] = i;
        }
    }
    ok = ok && rtl_radix_sort(codes, items, n, RTL_MORTON_BITS, threads, tmp, tmp + n);
#pragma omp parallel for num_threads(threads) schedule(static) if (ok)
    for (uint32_t i = 0; i < n; i++) {
        const rtl_aabb *a = &boxes[items[i]];
        b->refs[i] = (ref){{a->lo.x, a->lo.y, a->lo.z}, items[i], {a->hi.x, a->hi.y, a->hi.z}, 0};
    }
    free(items);
    free(tmp);
    return ok;
}

/* Where node s of the build goes in the order a sequential build gives
 * (a node's pair, then its left subtree's, then its right's), node d of
 * it: order[d] is {s, d's left child} (the pair keeps together). *next is
 * the next free index; returns the subtree's depth. */
_Static_assert(sizeof(struct ref) >= 2 * 2 * sizeof(uint32_t), "the walk's order fits where the refs were");
typedef struct placed {
    uint32_t from, left;
} placed;

static uint32_t place(const rtl_bvh_node *src, placed *order, uint32_t s, uint32_t d, uint32_t *next)
{
    order[d].from = s;
    if (src[s].count)
        return 1;
    uint32_t l = *next;
    *next += 2;
    order[d].left = l;
    uint32_t dl = place(src, order, src[s].left_or_first, l, next);
    uint32_t dr = place(src, order, src[s].left_or_first + 1, l + 1, next);
    return 1 + (dl > dr ? dl : dr);
}

/* The finished tree: its items, then its nodes in place's order, copied
 * on every thread (the copy is the first touch of the tree's pages). The
 * walk's order goes where the refs were: 8 bytes a node, at most 2n - 1
 * nodes, in 32 n bytes. */
static int finish(builder *b, rtl_bvh *bvh, uint32_t n, int threads)
{
#pragma omp parallel for num_threads(threads) schedule(static)
    for (uint32_t i = 0; i < n; i++)
        bvh->items[i] = b->refs[i].item;
    if (b->p->thread_order) {
        bvh->nitems = n, bvh->nnodes = 1, bvh->depth = 1;
        for (int t = 0; t < threads; t++) {
            bvh->nnodes += 2 * b->cursors[t].pairs;
            bvh->depth = b->cursors[t].depth > bvh->depth ? b->cursors[t].depth : bvh->depth;
        }
        bvh->nodes = b->nodes, b->nodes = NULL;
        return 1;
    }
    placed *order = (placed *)b->refs;
    uint32_t next = 1;
    bvh->depth = place(b->nodes, order, 0, 0, &next);
    bvh->nitems = n, bvh->nnodes = next;
    if (!(bvh->nodes = rtl_alloc_large((size_t)next * sizeof *bvh->nodes)))
        return 0;
#pragma omp parallel for num_threads(threads) schedule(static)
    for (uint32_t d = 0; d < next; d++) {
        bvh->nodes[d] = b->nodes[order[d].from];
        if (!bvh->nodes[d].count)
            bvh->nodes[d].left_or_first = order[d].left;
    }
    return 1;
}

/* The refs and the root's range, on every thread. */
static void start(builder *b, const rtl_aabb *boxes, uint32_t n, int threads, range *root)
{
    root->first = 0, root->count = n;
    root->box = root->cbox = box4_empty();
#pragma omp parallel num_threads(threads)
    {
        box4 box = box4_empty(), cbox = box4_empty();
#pragma omp for schedule(static)
        for (uint32_t i = 0; i < n; i++) {
            const rtl_aabb *a = &boxes[i];
            b->refs[i] = (ref){{a->lo.x, a->lo.y, a->lo.z}, i, {a->hi.x, a->hi.y, a->hi.z}, 0};
            rtl_f4 lo = f4_load(b->refs[i].lo), hi = f4_load(b->refs[i].hi), c = f4_add(lo, hi);
            box4_grow(&box, lo, hi);
            box4_grow(&cbox, c, c);
        }
#pragma omp critical
        {
            box4_grow(&root->box, f4_load(box.lo), f4_load(box.hi));
            box4_grow(&root->cbox, f4_load(cbox.lo), f4_load(cbox.hi));
        }
    }
}

int rtl_bvh_build(rtl_bvh *bvh, const rtl_aabb *boxes, uint32_t n, const rtl_bvh_params *p)
{
    memset(bvh, 0, sizeof *bvh);
    if (n == 0)
        return 1;
    if (p->method == RTL_SPLIT_SPATIAL)
        return rtl_bvh_build_spatial(bvh, boxes, n, p);
    int threads = rtl_bvh_threads(p, n);
    size_t capacity = 2 * (size_t)n + (size_t)threads * 2 * RUN_PAIRS;
    builder b = {rtl_alloc_large(n * sizeof(ref)), rtl_alloc_large(capacity * sizeof(rtl_bvh_node)),
                 calloc((size_t)threads, sizeof(cursor)), FIRST_PAIR, p,
                 HAVE_AVX2_BINS && !p->sse_bins && rtl_cpu_has(RTL_ISA_AVX2)};
    bvh->items = rtl_alloc_large(n * sizeof *bvh->items);
    int ok = b.refs && b.nodes && b.cursors && bvh->items;
    if (ok && p->method == RTL_SPLIT_MORTON) {
        uint32_t *codes = rtl_alloc_large(n * sizeof *codes);
        ok = codes && start_morton(&b, boxes, n, threads, codes);
        if (ok) {
#pragma omp parallel num_threads(threads)
#pragma omp single
            build_morton(&b, codes, 0, 0, n, 0);
        }
        free(codes);
    } else if (ok) {
        range root;
        start(&b, boxes, n, threads, &root);
#pragma omp parallel num_threads(threads)
#pragma omp single
        build_node(&b, 0, root, 0);
    }
    ok = ok && finish(&b, bvh, n, threads);
    free(b.refs);
    free(b.nodes);
    free(b.cursors);
    if (!ok)
        rtl_bvh_free(bvh);
    return ok;
}
