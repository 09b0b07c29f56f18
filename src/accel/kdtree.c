/* kdtree: an SAH kd-tree over the world's items (accel/items.h), in the
 * manner of pbrt's KdTreeAccel and Wald and Havran (2006): each node
 * splits space at a plane, not its primitives, so a primitive is listed in
 * every leaf its box reaches; the plane is chosen by the surface area
 * heuristic over binned candidate planes, with each box clipped to the
 * node (its part inside the node, not the whole box, is what counts) and
 * a bonus for cutting off empty space. Traversed front to back with a
 * small stack; a leaf's hit ends the walk only when it lies before the
 * leaf's exit. Instances under a transform get a kd-tree per mesh. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "accel/bounds.h"
#include "accel/items.h"
#include "accel/prim.h"
#include "accel/registry.h"
#include "util/error.h"

/* Half the cost off a split that leaves one side empty (pbrt-v3). The
 * step and test costs are settings (kd-traverse-cost, kd-isect-cost),
 * pbrt-v3's 1 and 80 by default. */
#define KD_EMPTY_BONUS RTL_R(0.5)
enum { KD_BINS = 32, KD_MAX_DEPTH = 48, KD_LEAF = 3 };

/* 8 bytes: a split plane and its axis, the above child's index (the below
 * child follows its parent); or a leaf's first reference and count. */
typedef struct kd_node {
    union {
        rtl_real split;
        uint32_t first;
    };
    uint32_t bits; /* low 2: axis, or KD_LEAF; the rest: above child, or count */
} kd_node;

typedef struct kd_tree {
    rtl_aabb box;
    kd_node *nodes;
    uint32_t *refs; /* item indices, leaf by leaf */
    rtl_item *items;
    uint32_t nnodes, cap_nodes, nrefs, cap_refs, nitems, depth;
} kd_tree;

typedef struct kd_accel {
    const rtl_geometry *g;
    rtl_real traverse, isect;
    kd_tree world;
    kd_tree *meshes; /* a tree per mesh that an instance under a transform draws */
    uint32_t nmeshes;
} kd_accel;

static void tree_free(kd_tree *t)
{
    free(t->nodes);
    free(t->refs);
    free(t->items);
    memset(t, 0, sizeof *t);
}

/* The node box b cut at pos on axis a: the part below and the part above. */
static void split_box(rtl_aabb b, int a, rtl_real pos, rtl_aabb *below, rtl_aabb *above)
{
    *below = *above = b;
    rtl_real *hi = a == 0 ? &below->hi.x : a == 1 ? &below->hi.y : &below->hi.z;
    rtl_real *lo = a == 0 ? &above->lo.x : a == 1 ? &above->lo.y : &above->lo.z;
    *hi = *lo = pos;
}

static uint32_t new_node(kd_tree *t)
{
    if (t->nnodes == t->cap_nodes) {
        uint32_t cap = t->cap_nodes ? 2 * t->cap_nodes : 256;
        kd_node *n = realloc(t->nodes, cap * sizeof *n);
        if (!n)
            return UINT32_MAX;
        t->nodes = n, t->cap_nodes = cap;
    }
    return t->nnodes++;
}


/* A plane found for a node: axis -1 when the node has no extent to split. */
typedef struct plane {
    int axis;
    rtl_real pos, cost;
} plane;

/* A reference: an item, with the box of its part inside the node. */
typedef struct kd_ref {
    rtl_aabb box;
    uint32_t id;
} kd_ref;

typedef struct kd_builder {
    kd_tree *t;
    const rtl_geometry *g;
    rtl_real traverse, isect;
    uint32_t max_depth;
} kd_builder;

/* The best binned plane over every axis: each box is clipped to the node
 * and counted in the bin of its low and its high end; a plane between
 * bins has below it the boxes that start before it and above it those
 * that end after it. */
static plane best_plane(const kd_builder *b, rtl_aabb node, const kd_ref *refs, uint32_t n)
{
    plane best = {-1, 0, INFINITY};
    rtl_real inv_area = RTL_R(1.0) / rtl_aabb_half_area(node);
    for (int a = 0; a < 3; a++) {
        rtl_real lo = v3_comp(node.lo, a), ext = v3_comp(node.hi, a) - lo;
        if (!(ext > 0))
            continue;
        uint32_t starts[KD_BINS] = {0}, ends[KD_BINS] = {0};
        rtl_real scale = KD_BINS / ext;
        for (uint32_t i = 0; i < n; i++) {
            const rtl_aabb *bx = &refs[i].box;
            rtl_real l = rtl_maxf(v3_comp(bx->lo, a), lo), h = rtl_minf(v3_comp(bx->hi, a), lo + ext);
            int bl = (int)((l - lo) * scale), bh = (int)((h - lo) * scale);
            starts[bl < 0 ? 0 : bl >= KD_BINS ? KD_BINS - 1 : bl]++;
            ends[bh < 0 ? 0 : bh >= KD_BINS ? KD_BINS - 1 : bh]++;
        }
        uint32_t below = 0, above = n;
        for (int k = 0; k < KD_BINS - 1; k++) {
            below += starts[k];
            above -= ends[k];
            rtl_real pos = lo + (rtl_real)(k + 1) * (ext / KD_BINS);
            rtl_aabb bb, ab;
            split_box(node, a, pos, &bb, &ab);
            rtl_real bonus = below == 0 || above == 0 ? KD_EMPTY_BONUS : RTL_R(0.0);
            rtl_real cost = b->traverse + b->isect * (RTL_R(1.0) - bonus) *
                                           (rtl_aabb_half_area(bb) * inv_area * below + rtl_aabb_half_area(ab) * inv_area * above);
            if (cost < best.cost)
                best = (plane){a, pos, cost};
        }
    }
    return best;
}

/* The boxes of ref r's parts below and above plane p (the split of a
 * primitive at a plane, as Havran's perfect splits: a triangle by its
 * piece on each side, the others by their box), either empty when r
 * cannot be hit on that side. Each side's piece is cut at the plane moved
 * by the triangle's pad to the far side: a leaf lists every triangle
 * that may report a hit inside it, and a hit may lie a pad off the
 * triangle. */
static void parts_of(const kd_builder *b, const kd_ref *r, plane p, rtl_aabb *below, rtl_aabb *above)
{
    const rtl_item *it = &b->t->items[r->id];
    rtl_aabb out[2];
    if (it->kind != RTL_ITEM_TRI) {
        rtl_box_chop_boxes(r->box, p.axis, &p.pos, 1, out);
        *below = out[0], *above = out[1];
        return;
    }
    rtl_real pad = rtl_tri_pad(b->g, it->index), lo = p.pos - pad, hi = p.pos + pad;
    rtl_tri_chop_boxes(b->g, it->index, r->box, p.axis, &hi, 1, out);
    *below = out[0];
    rtl_tri_chop_boxes(b->g, it->index, r->box, p.axis, &lo, 1, out);
    *above = out[1];
}

/* The references of the two sides of plane p: a box wholly on one side
 * goes there; one that reaches the plane goes to each side its part
 * reaches, with that part's box. */
static void split_refs(const kd_builder *b, const kd_ref *refs, uint32_t n, plane p, kd_ref *below, uint32_t *nb,
                       kd_ref *above, uint32_t *na)
{
    *nb = *na = 0;
    for (uint32_t i = 0; i < n; i++) {
        const kd_ref *r = &refs[i];
        rtl_real lo = v3_comp(r->box.lo, p.axis), hi = v3_comp(r->box.hi, p.axis);
        if (hi < p.pos || lo > p.pos) {
            if (hi < p.pos)
                below[(*nb)++] = *r;
            else
                above[(*na)++] = *r;
            continue;
        }
        rtl_aabb bp, ap;
        parts_of(b, r, p, &bp, &ap);
        if (!rtl_aabb_is_empty(bp))
            below[(*nb)++] = (kd_ref){bp, r->id};
        if (!rtl_aabb_is_empty(ap))
            above[(*na)++] = (kd_ref){ap, r->id};
    }
}

/* A leaf listing refs' items. */
static int make_leaf(kd_tree *t, uint32_t node, const kd_ref *refs, uint32_t n)
{
    if (t->nrefs + (uint64_t)n > t->cap_refs) {
        uint64_t cap = t->cap_refs ? 2 * (uint64_t)t->cap_refs : 1024;
        while (cap < t->nrefs + (uint64_t)n)
            cap *= 2;
        if (cap > UINT32_MAX)
            return 0;
        uint32_t *r = realloc(t->refs, cap * sizeof *r);
        if (!r)
            return 0;
        t->refs = r, t->cap_refs = (uint32_t)cap;
    }
    for (uint32_t i = 0; i < n; i++)
        t->refs[t->nrefs + i] = refs[i].id;
    t->nodes[node] = (kd_node){.first = t->nrefs, .bits = n << 2 | KD_LEAF};
    t->nrefs += n;
    return 1;
}

/* Builds the subtree of refs[0..n) in node box nb at node index `node`;
 * bad counts the splits so far that did not lower the cost (a few are
 * allowed, as pbrt does: a later split may pay for them). */
static int build(kd_builder *b, uint32_t node, rtl_aabb nb, const kd_ref *refs, uint32_t n, uint32_t depth, int bad)
{
    if (depth + 1 > b->t->depth)
        b->t->depth = depth + 1;
    rtl_real leaf = b->isect * (rtl_real)n;
    plane p = n > 1 && depth < b->max_depth ? best_plane(b, nb, refs, n) : (plane){-1, 0, 0};
    if (p.axis >= 0 && p.cost > leaf)
        bad++;
    if (p.axis < 0 || (p.cost > 4 * leaf && n < 16) || bad == 3)
        return make_leaf(b->t, node, refs, n);
    kd_ref *below = malloc(n * sizeof *below), *above = malloc(n * sizeof *above);
    if (!below || !above) {
        free(below);
        free(above);
        return 0;
    }
    rtl_aabb bbox, abox;
    uint32_t nbelow, nabove;
    split_box(nb, p.axis, p.pos, &bbox, &abox);
    split_refs(b, refs, n, p, below, &nbelow, above, &nabove);
    uint32_t lo = new_node(b->t);
    int ok = lo != UINT32_MAX && build(b, lo, bbox, below, nbelow, depth + 1, bad);
    free(below);
    uint32_t hi = ok ? new_node(b->t) : UINT32_MAX;
    ok = ok && hi != UINT32_MAX && build(b, hi, abox, above, nabove, depth + 1, bad);
    free(above);
    if (ok)
        b->t->nodes[node] = (kd_node){.split = p.pos, .bits = hi << 2 | (uint32_t)p.axis};
    return ok;
}

/* Takes over items; boxes are theirs. */
static int tree_build(kd_tree *t, const kd_builder *proto, rtl_item *items, const rtl_aabb *boxes, uint32_t n)
{
    memset(t, 0, sizeof *t);
    t->items = items, t->nitems = n;
    t->box = rtl_aabb_empty();
    for (uint32_t i = 0; i < n; i++)
        t->box = rtl_aabb_union(t->box, boxes[i]);
    if (n == 0)
        return 1;
    kd_ref *refs = malloc(n * sizeof *refs);
    if (!refs)
        return 0;
    for (uint32_t i = 0; i < n; i++)
        refs[i] = (kd_ref){boxes[i], i};
    /* pbrt's depth limit, 8 + 1.3 log2 n. */
    kd_builder b = *proto;
    b.t = t;
    b.max_depth = (uint32_t)lround(8 + 1.3 * log2((double)n));
    if (b.max_depth > KD_MAX_DEPTH)
        b.max_depth = KD_MAX_DEPTH;
    int ok = new_node(t) == 0 && build(&b, 0, t->box, refs, n, 0, 0);
    free(refs);
    return ok;
}

typedef struct kd_entry {
    uint32_t node;
    rtl_real tmin, tmax;
} kd_entry;

typedef struct kd_ctx {
    const kd_accel *ka;
    const rtl_geometry *g;
    uint32_t base, inst; /* as the grid's walk: the world's (0, RTL_NO_INST) or an instance's */
} kd_ctx;

/* One step down from inner node n over [*t0, *t1]: the child to visit now,
 * with the other pushed when the ray crosses the plane within the range.
 * A ray in the plane (NaN distance) visits both. */
static uint32_t descend(const kd_tree *t, uint32_t n, const rtl_ray *r, rtl_real *t0, rtl_real *t1, kd_entry *stack,
                        int *sp)
{
    const kd_node *nd = &t->nodes[n];
    int a = (int)(nd->bits & 3);
    rtl_real o = v3_comp(r->o, a), d = v3_comp(r->d, a);
    rtl_real tp = (nd->split - o) / d;
    int below_first = o < nd->split || (o == nd->split && d <= 0);
    uint32_t first = below_first ? n + 1 : nd->bits >> 2, second = below_first ? nd->bits >> 2 : n + 1;
    if (tp != tp) {
        stack[(*sp)++] = (kd_entry){second, *t0, *t1};
        return first;
    }
    if (tp > *t1 || tp <= 0)
        return first;
    if (tp < *t0)
        return second;
    stack[(*sp)++] = (kd_entry){second, tp, *t1};
    *t1 = tp;
    return first;
}

static int tree_closest(const kd_ctx *x, const kd_tree *t, const rtl_ray *r, const rtl_query *q, int found,
                        rtl_hit *best);

static int item_closest(const kd_ctx *x, const rtl_item *it, const rtl_ray *r, const rtl_query *q, int found,
                        rtl_hit *best)
{
    if (it->kind != RTL_ITEM_INSTANCE)
        return rtl_item_closest(x->g, it, x->base, x->inst, r, q, found, best);
    rtl_local l;
    const rtl_instance *in = rtl_item_enter(x->g, it, &r, &q, &l);
    const kd_ctx inner = {x->ka, x->g, in->first, it->index};
    return tree_closest(&inner, &x->ka->meshes[in->mesh], r, q, found, best);
}

/* Front to back; a node that starts beyond the closest hit is skipped, and
 * a leaf's hit before the leaf's exit ends the walk (a primitive whose hit
 * lies in a leaf is listed in it: sides are assigned by padded boxes). */
static int tree_closest(const kd_ctx *x, const kd_tree *t, const rtl_ray *r, const rtl_query *q, int found,
                        rtl_hit *best)
{
    rtl_real t0, t1;
    if (!t->nitems || !rtl_aabb_clip(t->box, r, q->tmin, found ? best->t : q->tmax, &t0, &t1))
        return 0;
    kd_entry stack[KD_MAX_DEPTH + 2];
    int sp = 0, any = 0;
    uint32_t n = 0;
    for (;;) {
        if (!(found && best->t < t0)) {
            RTL_COUNT(q->counters, box_tests, 1);
            if ((t->nodes[n].bits & 3) != KD_LEAF) {
                n = descend(t, n, r, &t0, &t1, stack, &sp);
                continue;
            }
            const kd_node *lf = &t->nodes[n];
            for (uint32_t k = 0; k < lf->bits >> 2; k++)
                if (item_closest(x, &t->items[t->refs[lf->first + k]], r, q, found, best))
                    found = any = 1;
            if (found && best->t <= t1)
                return any;
        }
        if (sp == 0)
            return any;
        --sp;
        n = stack[sp].node, t0 = stack[sp].tmin, t1 = stack[sp].tmax;
    }
}

static int tree_any(const kd_ctx *x, const kd_tree *t, const rtl_ray *r, const rtl_query *q);

static int item_any(const kd_ctx *x, const rtl_item *it, const rtl_ray *r, const rtl_query *q)
{
    if (it->kind != RTL_ITEM_INSTANCE)
        return rtl_item_any(x->g, it, r, q);
    rtl_local l;
    const rtl_instance *in = rtl_item_enter(x->g, it, &r, &q, &l);
    return tree_any(x, &x->ka->meshes[in->mesh], r, q);
}

static int tree_any(const kd_ctx *x, const kd_tree *t, const rtl_ray *r, const rtl_query *q)
{
    rtl_real t0, t1;
    if (!t->nitems || !rtl_aabb_clip(t->box, r, q->tmin, q->tmax, &t0, &t1))
        return 0;
    kd_entry stack[KD_MAX_DEPTH + 2];
    int sp = 0;
    uint32_t n = 0;
    for (;;) {
        RTL_COUNT(q->counters, box_tests, 1);
        if ((t->nodes[n].bits & 3) != KD_LEAF) {
            n = descend(t, n, r, &t0, &t1, stack, &sp);
            continue;
        }
        const kd_node *lf = &t->nodes[n];
        for (uint32_t k = 0; k < lf->bits >> 2; k++)
            if (item_any(x, &t->items[t->refs[lf->first + k]], r, q))
                return 1;
        if (sp == 0)
            return 0;
        --sp;
        n = stack[sp].node, t0 = stack[sp].tmin, t1 = stack[sp].tmax;
    }
}

static int kd_closest(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q, rtl_hit *hit)
{
    const kd_accel *ka = impl;
    const kd_ctx x = {ka, g, 0, RTL_NO_INST};
    return tree_closest(&x, &ka->world, r, q, 0, hit);
}

static int kd_any(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q)
{
    const kd_accel *ka = impl;
    const kd_ctx x = {ka, g, 0, RTL_NO_INST};
    return tree_any(&x, &ka->world, r, q);
}

static void kd_release(void *impl)
{
    kd_accel *ka = impl;
    if (!ka)
        return;
    tree_free(&ka->world);
    for (uint32_t m = 0; m < ka->nmeshes; m++)
        tree_free(&ka->meshes[m]);
    free(ka->meshes);
    free(ka);
}

static int build_space(void *ctx, int32_t mesh, rtl_item *items, const rtl_aabb *boxes, uint32_t n)
{
    kd_accel *ka = ctx;
    const kd_builder proto = {NULL, ka->g, ka->traverse, ka->isect, 0};
    return tree_build(mesh < 0 ? &ka->world : &ka->meshes[mesh], &proto, items, boxes, n);
}

static void *kd_build(const rtl_geometry *g, const rtl_build_options *opt)
{
    kd_accel *ka = calloc(1, sizeof *ka);
    if (!ka || !(ka->meshes = calloc(g->nmeshes ? g->nmeshes : 1, sizeof *ka->meshes))) {
        free(ka);
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory building kdtree");
        return NULL;
    }
    ka->nmeshes = g->nmeshes, ka->g = g;
    ka->traverse = opt->kd_traverse > 0 ? opt->kd_traverse : RTL_KD_TRAVERSE;
    ka->isect = opt->kd_isect > 0 ? opt->kd_isect : RTL_KD_ISECT;
    if (!rtl_build_spaces(g, build_space, ka)) {
        kd_release(ka);
        return NULL;
    }
    return ka;
}

static void add_tree_stats(const kd_tree *t, rtl_accel_stats *out, double *refs, double *items)
{
    for (uint32_t i = 0; i < t->nnodes; i++) {
        if ((t->nodes[i].bits & 3) != KD_LEAF)
            continue;
        uint32_t k = t->nodes[i].bits >> 2;
        out->leaves++;
        out->empty_leaves += k == 0;
        out->max_leaf_prims = k > out->max_leaf_prims ? k : out->max_leaf_prims;
    }
    out->nodes += t->nnodes;
    out->max_depth = t->depth > out->max_depth ? t->depth : out->max_depth;
    out->bytes += (double)t->nnodes * sizeof *t->nodes + (double)t->nrefs * sizeof *t->refs +
                  (double)t->nitems * sizeof *t->items;
    *refs += t->nrefs;
    *items += t->nitems;
}

static void kd_stats(const void *impl, const rtl_geometry *g, rtl_accel_stats *out)
{
    const kd_accel *ka = impl;
    double refs = 0, items = 0;
    *out = (rtl_accel_stats){0};
    add_tree_stats(&ka->world, out, &refs, &items);
    for (uint32_t m = 0; m < ka->nmeshes; m++)
        if (ka->meshes[m].nnodes)
            add_tree_stats(&ka->meshes[m], out, &refs, &items);
    out->mean_leaf_prims = out->leaves ? refs / out->leaves : 0;
    out->refs_per_prim = items ? refs / items : 0;
    (void)g;
}

const rtl_accel_type rtl_accel_kdtree = {
    .name = "kdtree",
    .description = "SAH kd-tree (binned planes, triangles split by their pieces, empty space cut off), front to back",
    .build = kd_build,
    .closest = kd_closest,
    .any = kd_any,
    .stats = kd_stats,
    .release = kd_release,
};
