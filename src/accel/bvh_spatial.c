/* The spatial-split BVH build (Stich, Friedrich and Dietrich, "Spatial
 * Splits in Bounding Volume Hierarchies", HPG 2009), for bvh-sbvh. Each
 * node weighs the binned SAH object split against a spatial split: a plane
 * that cuts the items straddling it into a piece on each side (each piece
 * bounded by the item's part in that side, rtl_bvh_params.part), so that
 * long thin triangles stop inflating the boxes of both children. Spatial
 * splits are tried only where the object split's children overlap (by
 * more than ALPHA of the root's area, the paper's test), a straddling item
 * is kept whole on one side when that is cheaper (the paper's
 * unsplitting), and the extra references stay within budget x n, which
 * each node hands on to its children in proportion to their sizes, so the
 * tree does not depend on the order in which tasks run.
 *
 * Costs are those of the binned builder (traversal 1; a test 1 per
 * reference, or per block of them for bvh-wide's packets).
 *
 * The output is the binary BVH every hierarchy walks, with an item listed
 * in as many leaves as it has pieces; a walk that meets it twice computes
 * the same hit twice, which rtl_hit_better keeps once. */
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "accel/bvh.h"
#include "util/alloc.h"

enum { BINS = 32, TASK_REFS = 4096 };
#define ALPHA RTL_R(1e-5)

/* A reference: an item, or a piece of one, with the box of that piece. */
typedef struct sref {
    rtl_aabb box;
    uint32_t item;
} sref;

/* The tree as it is built, a node at a time by any thread; flattened into
 * an rtl_bvh at the end. A leaf has count > 0 (or is the empty root). */
typedef struct snode {
    rtl_aabb box;
    struct snode *kid[2];
    uint32_t *items;
    uint32_t count;
} snode;

typedef struct sbuilder {
    const rtl_bvh_params *p;
    rtl_real root_area;
    int failed; /* set atomically when memory runs out */
} sbuilder;

/* A plane for a node: left of it the bins [0, plane) of axis. */
typedef struct cand {
    rtl_real cost;
    int axis, plane, spatial;
    rtl_real lo, scale; /* the binning: bin = (x - lo) * scale, */
    int nb;          /* of nb bins */
    rtl_aabb lbox, rbox;
    uint32_t nl, nr;
} cand;

/* Bins of one axis: their boxes, and how many references start in each
 * and end in each (the same for an object split, which bins centroids). */
typedef struct binset {
    rtl_aabb box[BINS];
    uint32_t enter[BINS], exit[BINS];
} binset;

static void binset_clear(binset *bs, int nb)
{
    for (int i = 0; i < nb; i++)
        bs->box[i] = rtl_aabb_empty();
    memset(bs->enter, 0, (size_t)nb * sizeof bs->enter[0]);
    memset(bs->exit, 0, (size_t)nb * sizeof bs->exit[0]);
}

static inline int bin_of(rtl_real x, const cand *c)
{
    rtl_real f = (x - c->lo) * c->scale;
    return f <= RTL_R(0.0) ? 0 : f >= (rtl_real)(c->nb - 1) ? c->nb - 1 : (int)f;
}


/* The candidate's two boxes, from its bins. */
static void cand_boxes(const binset *bs, cand *c)
{
    c->lbox = c->rbox = rtl_aabb_empty();
    for (int i = 0; i < c->nb; i++) {
        rtl_aabb *side = i < c->plane ? &c->lbox : &c->rbox;
        *side = rtl_aabb_union(*side, bs->box[i]);
    }
}

/* The cheapest plane between the bins (cost: traversal 1, a test 1 per
 * reference, relative to the parent's area) that adds at most max_dups
 * references to the node's n; fills best, with its boxes, when it is
 * cheaper than best->cost. */
static void sweep(const rtl_bvh_params *p, const binset *bs, rtl_real parent, uint32_t n_node, uint32_t max_dups,
                  cand *best, cand proto)
{
    rtl_real rarea[BINS];
    uint32_t rcount[BINS], n = 0;
    rtl_aabb acc = rtl_aabb_empty();
    const int nb = proto.nb;
    for (int i = nb - 1; i > 0; i--) {
        acc = rtl_aabb_union(acc, bs->box[i]);
        n += bs->exit[i];
        rarea[i] = rtl_aabb_half_area(acc), rcount[i] = n;
    }
    acc = rtl_aabb_empty();
    n = 0;
    const rtl_real was = best->cost;
    for (int i = 0; i < nb - 1; i++) {
        acc = rtl_aabb_union(acc, bs->box[i]);
        n += bs->enter[i];
        if (!n || !rcount[i + 1] || n + rcount[i + 1] - n_node > max_dups)
            continue;
        rtl_real cost = RTL_R(1.0) + (rtl_aabb_half_area(acc) * rtl_bvh_items_cost(p, n) +
                             rarea[i + 1] * rtl_bvh_items_cost(p, rcount[i + 1])) / parent;
        if (cost < best->cost) {
            *best = proto;
            best->cost = cost, best->plane = i + 1, best->nl = n, best->nr = rcount[i + 1];
        }
    }
    if (best->cost < was)
        cand_boxes(bs, best);
}

static inline rtl_vec3 centroid(const sref *r) { return v3_scale(v3_add(r->box.lo, r->box.hi), RTL_R(0.5)); }

static void object_split(const rtl_bvh_params *p, const sref *refs, uint32_t n, rtl_aabb cbox, rtl_real parent,
                         cand *best)
{
    /* n references have at most n - 1 distinct planes between them. */
    const int nb = n >= BINS ? BINS : n < 2 ? 2 : (int)n;
    for (int a = 0; a < 3; a++) {
        rtl_real lo = v3_comp(cbox.lo, a), ext = v3_comp(cbox.hi, a) - lo;
        if (!(ext > 0))
            continue;
        binset bs;
        binset_clear(&bs, nb);
        cand proto = {.axis = a, .lo = lo, .scale = nb / ext, .nb = nb};
        for (uint32_t i = 0; i < n; i++) {
            int k = bin_of(v3_comp(centroid(&refs[i]), a), &proto);
            bs.box[k] = rtl_aabb_union(bs.box[k], refs[i].box);
            bs.enter[k]++, bs.exit[k]++;
        }
        sweep(p, &bs, parent, n, 0, best, proto);
    }
}

/* The plane between bins k - 1 and k of a candidate's binning. */
static inline rtl_real plane_at(const cand *c, int k) { return c->lo + (rtl_real)k / c->scale; }

static void spatial_split(const sbuilder *b, const sref *refs, uint32_t n, rtl_aabb nbox, rtl_real parent,
                          uint32_t allowance, cand *best)
{
    /* A reference of a small node spans most of its bins, each a piece
     * to cut: fewer bins there, where fewer planes can matter. */
    const int nb = n >= BINS ? BINS : n < 8 ? 8 : (int)n;
    for (int a = 0; a < 3; a++) {
        rtl_real lo = v3_comp(nbox.lo, a), ext = v3_comp(nbox.hi, a) - lo;
        if (!(ext > 0))
            continue;
        binset bs;
        binset_clear(&bs, nb);
        cand proto = {.axis = a, .spatial = 1, .lo = lo, .scale = nb / ext, .nb = nb};
        for (uint32_t i = 0; i < n; i++) {
            const sref *r = &refs[i];
            int b0 = bin_of(v3_comp(r->box.lo, a), &proto);
            int b1 = bin_of(v3_comp(r->box.hi, a), &proto);
            bs.enter[b0]++, bs.exit[b1]++;
            if (b0 == b1) {
                bs.box[b0] = rtl_aabb_union(bs.box[b0], r->box);
                continue;
            }
            rtl_real planes[BINS];
            rtl_aabb pieces[BINS + 1];
            for (int k = b0 + 1; k <= b1; k++)
                planes[k - b0 - 1] = plane_at(&proto, k);
            b->p->part(b->p->part_ctx, r->item, r->box, a, planes, b1 - b0, pieces);
            for (int k = b0; k <= b1; k++)
                if (!rtl_aabb_is_empty(pieces[k - b0]))
                    bs.box[k] = rtl_aabb_union(bs.box[k], pieces[k - b0]);
        }
        sweep(b->p, &bs, parent, n, allowance, best, proto);
    }
}

/* A side being filled by a partition. */
typedef struct side {
    sref *refs;
    uint32_t n;
    rtl_aabb box;
} side;

static inline void put(side *s, rtl_aabb box, uint32_t item)
{
    s->refs[s->n++] = (sref){box, item};
    s->box = rtl_aabb_union(s->box, box);
}

static void object_partition(const sref *refs, uint32_t n, const cand *c, side *l, side *r)
{
    for (uint32_t i = 0; i < n; i++)
        put(bin_of(v3_comp(centroid(&refs[i]), c->axis), c) < c->plane ? l : r, refs[i].box, refs[i].item);
}

/* The spatial partition, cutting a straddling reference in two while the
 * allowance lasts and that is cheaper than keeping it whole on either
 * side; returns the pieces added. */
static uint32_t spatial_partition(const sbuilder *b, const sref *refs, uint32_t n, const cand *c, uint32_t allowance,
                                  side *l, side *r)
{
    const int a = c->axis;
    const rtl_real pos = plane_at(c, c->plane), al = rtl_aabb_half_area(c->lbox), ar = rtl_aabb_half_area(c->rbox);
    uint32_t added = 0;
    for (uint32_t i = 0; i < n; i++) {
        const sref *rf = &refs[i];
        int b0 = bin_of(v3_comp(rf->box.lo, a), c), b1 = bin_of(v3_comp(rf->box.hi, a), c);
        if (b1 < c->plane || b0 >= c->plane) {
            put(b1 < c->plane ? l : r, rf->box, rf->item);
            continue;
        }
        rtl_aabb pieces[2];
        b->p->part(b->p->part_ctx, rf->item, rf->box, a, &pos, 1, pieces);
        rtl_aabb lp = pieces[0], rp = pieces[1];
        if (rtl_aabb_is_empty(lp) || rtl_aabb_is_empty(rp)) {
            int left = rtl_aabb_is_empty(rp) && !rtl_aabb_is_empty(lp);
            put(left ? l : r, left ? lp : rtl_aabb_is_empty(rp) ? rf->box : rp, rf->item);
            continue;
        }
        rtl_real split = al * (rtl_real)c->nl + ar * (rtl_real)c->nr;
        rtl_real whole_l = rtl_aabb_half_area(rtl_aabb_union(c->lbox, rf->box)) * (rtl_real)c->nl + ar * (rtl_real)(c->nr - 1);
        rtl_real whole_r = al * (rtl_real)(c->nl - 1) + rtl_aabb_half_area(rtl_aabb_union(c->rbox, rf->box)) * (rtl_real)c->nr;
        if (added < allowance && split < whole_l && split < whole_r) {
            put(l, lp, rf->item), put(r, rp, rf->item);
            added++;
        } else {
            put(whole_l <= whole_r ? l : r, rf->box, rf->item);
        }
    }
    return added;
}

static snode *build(sbuilder *b, sref *refs, uint32_t n, rtl_aabb box, uint32_t depth, uint32_t allowance);

static snode *fail(sbuilder *b, snode *node, sref *refs)
{
    __atomic_store_n(&b->failed, 1, __ATOMIC_RELAXED);
    free(node);
    free(refs);
    return NULL;
}

static snode *leaf(sbuilder *b, snode *node, sref *refs, uint32_t n)
{
    node->count = n;
    node->items = malloc((n ? n : 1) * sizeof *node->items);
    if (!node->items)
        return fail(b, node, refs);
    for (uint32_t i = 0; i < n; i++)
        node->items[i] = refs[i].item;
    free(refs);
    return node;
}

/* The split of a node: the cheaper of the object split (also left in
 * *obj) and, where the object split's children overlap, the spatial one
 * whose pieces fit the allowance; cost INFINITY when no plane separates
 * anything. */
static cand choose(const sbuilder *b, const sref *refs, uint32_t n, rtl_aabb box, uint32_t allowance, cand *obj)
{
    rtl_aabb cbox = rtl_aabb_empty();
    for (uint32_t i = 0; i < n; i++)
        cbox = rtl_aabb_grow(cbox, centroid(&refs[i]));
    rtl_real parent = rtl_aabb_half_area(box);
    parent = parent > 0 ? parent : RTL_R(1.0);
    cand best = {.cost = INFINITY, .axis = -1};
    object_split(b->p, refs, n, cbox, parent, &best);
    *obj = best;
    rtl_real overlap = best.axis < 0 ? INFINITY : rtl_aabb_half_area(rtl_aabb_intersect(best.lbox, best.rbox));
    if (allowance > 0 && b->p->part && overlap > ALPHA * b->root_area)
        spatial_split(b, refs, n, box, parent, allowance, &best);
    return best;
}

/* Builds the subtree over refs (which it frees) in box. */
static snode *build(sbuilder *b, sref *refs, uint32_t n, rtl_aabb box, uint32_t depth, uint32_t allowance)
{
    snode *node = calloc(1, sizeof *node);
    if (!node || __atomic_load_n(&b->failed, __ATOMIC_RELAXED))
        return fail(b, node, refs);
    node->box = box;
    const uint32_t max_leaf = (uint32_t)b->p->max_leaf;
    int deep = depth + 1 >= RTL_BVH_MAX_DEPTH - 1;
    cand c = {.cost = INFINITY, .axis = -1}, obj = c;
    if (n > 1 && !deep)
        c = choose(b, refs, n, box, allowance, &obj);
    if (n <= max_leaf && (c.axis < 0 || c.cost >= rtl_bvh_items_cost(b->p, n)))
        return leaf(b, node, refs, n);
    side l = {malloc(n * sizeof(sref)), 0, rtl_aabb_empty()};
    side r = {malloc(n * sizeof(sref)), 0, rtl_aabb_empty()}; /* a reference puts at most one piece on each side */
    if (!l.refs || !r.refs) {
        free(l.refs), free(r.refs);
        return fail(b, node, refs);
    }
    uint32_t added = 0;
    if (c.axis >= 0 && c.spatial) {
        added = spatial_partition(b, refs, n, &c, allowance, &l, &r);
        /* Pieces kept whole move boxes from what the bins said: keep the
         * split only if it still beats the object split. */
        rtl_real parent = rtl_aabb_half_area(box) > 0 ? rtl_aabb_half_area(box) : RTL_R(1.0);
        rtl_real cost = RTL_R(1.0) + (rtl_aabb_half_area(l.box) * rtl_bvh_items_cost(b->p, l.n) +
                             rtl_aabb_half_area(r.box) * rtl_bvh_items_cost(b->p, r.n)) / parent;
        if (obj.axis >= 0 && cost > obj.cost) {
            c = obj, added = 0;
            l.n = r.n = 0, l.box = r.box = rtl_aabb_empty();
        }
    }
    if (c.axis >= 0 && !c.spatial)
        object_partition(refs, n, &c, &l, &r);
    if (!l.n || !r.n) {
        /* No plane (all centroids equal, or too deep): halve by index. */
        l.n = r.n = 0, added = 0;
        l.box = r.box = rtl_aabb_empty();
        for (uint32_t i = 0; i < n; i++)
            put(i < n / 2 ? &l : &r, refs[i].box, refs[i].item);
    }
    free(refs);
    uint32_t rest = allowance - added;
    uint32_t lshare = (uint32_t)((uint64_t)rest * l.n / (l.n + r.n));
    if (n >= TASK_REFS) {
#pragma omp task default(none) firstprivate(b, node, l, depth, lshare)
        node->kid[0] = build(b, l.refs, l.n, l.box, depth + 1, lshare);
    } else {
        node->kid[0] = build(b, l.refs, l.n, l.box, depth + 1, lshare);
    }
    node->kid[1] = build(b, r.refs, r.n, r.box, depth + 1, rest - lshare);
    return node;
}

static void count_tree(const snode *s, uint32_t *nodes, uint64_t *refs)
{
    ++*nodes;
    *refs += s->count;
    if (s->kid[0])
        count_tree(s->kid[0], nodes, refs), count_tree(s->kid[1], nodes, refs);
}

/* Writes s at node d, its pair of children at the next free index, then
 * their subtrees (the order rtl_bvh_build numbers nodes in); returns the
 * subtree's depth. */
static uint32_t flatten(const snode *s, rtl_bvh *bvh, uint32_t d, uint32_t *next)
{
    rtl_bvh_node *n = &bvh->nodes[d];
    memcpy(n->lo, &s->box.lo, sizeof n->lo);
    memcpy(n->hi, &s->box.hi, sizeof n->hi);
    if (!s->kid[0]) {
        n->left_or_first = bvh->nitems, n->count = s->count;
        memcpy(bvh->items + bvh->nitems, s->items, s->count * sizeof *s->items);
        bvh->nitems += s->count;
        return 1;
    }
    uint32_t l = *next;
    *next += 2;
    n->left_or_first = l, n->count = 0;
    uint32_t dl = flatten(s->kid[0], bvh, l, next), dr = flatten(s->kid[1], bvh, l + 1, next);
    return 1 + (dl > dr ? dl : dr);
}

static void free_tree(snode *s)
{
    if (!s)
        return;
    free_tree(s->kid[0]);
    free_tree(s->kid[1]);
    free(s->items);
    free(s);
}

int rtl_bvh_build_spatial(rtl_bvh *bvh, const rtl_aabb *boxes, uint32_t n, const rtl_bvh_params *p)
{
    memset(bvh, 0, sizeof *bvh);
    double extra = p->budget > 0 ? (double)p->budget * n : 0.0;
    uint32_t allowance = extra < (double)(UINT32_MAX - n) ? (uint32_t)extra : UINT32_MAX - n;
    sref *refs = malloc((n ? n : 1) * sizeof *refs);
    if (!refs)
        return 0;
    rtl_aabb root = rtl_aabb_empty();
    for (uint32_t i = 0; i < n; i++) {
        refs[i] = (sref){boxes[i], i};
        root = rtl_aabb_union(root, boxes[i]);
    }
    sbuilder b = {p, rtl_aabb_half_area(root), 0};
    snode *tree = NULL;
#pragma omp parallel num_threads(rtl_bvh_threads(p, n))
#pragma omp single
    tree = build(&b, refs, n, root, 0, allowance);
    uint32_t nnodes = 0;
    uint64_t nrefs = 0;
    int ok = tree && !b.failed;
    if (ok)
        count_tree(tree, &nnodes, &nrefs);
    ok = ok && nrefs <= UINT32_MAX && (bvh->nodes = rtl_alloc_large((size_t)nnodes * sizeof *bvh->nodes)) &&
         (bvh->items = rtl_alloc_large((nrefs ? nrefs : 1) * sizeof *bvh->items));
    if (ok) {
        uint32_t next = 1;
        bvh->nnodes = nnodes;
        bvh->depth = flatten(tree, bvh, 0, &next);
    }
    free_tree(tree);
    if (!ok)
        rtl_bvh_free(bvh);
    return ok;
}
