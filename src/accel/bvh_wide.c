/* bvh-wide: 8-wide nodes collapsed from the binary SAH tree (the one
 * builder, bvh.c), traversed with SIMD kernels chosen at run time from the
 * CPU (bvh_wide_kernels.c). One tree holds every world-space triangle and
 * every sphere (levels auto: the meshes of a scene are not kept apart);
 * an instance under a transform is an object in a leaf, whose mesh has a
 * tree of its own, shared by all its instances. With levels 2 every
 * instance is such an object, as in bvh-sah's two levels. */
#include <stdlib.h>
#include <string.h>

#include "accel/bounds.h"
#include "accel/bvh.h"
#include "accel/bvh_wide.h"
#include "accel/prim.h"
#include "accel/registry.h"
#include "accel/reuse.h"
#include "accel/top.h"
#include "util/alloc.h"
#include "util/error.h"
#include "util/timer.h"

/* A tree's items before the build (accel/items.h): a triangle (stored
 * index, primitive id (a mesh tree: the stored index), instance
 * (RTL_NO_INST in a mesh tree)), a sphere, or an instance (its mesh, whose
 * tree it enters, in inst). */
typedef rtl_item item;

typedef struct item_list {
    item *items;
    rtl_aabb *boxes;
    uint32_t n, cap;
    uint32_t nobjects; /* the items that are not triangles */
} item_list;

/* Room for extra more items, in huge pages as the build's other arrays (a
 * million items in 4 KiB pages took 55 ms to fault in). */
static int reserve(item_list *l, uint32_t extra)
{
    if (l->n + extra <= l->cap)
        return 1;
    uint32_t cap = l->cap ? l->cap : 1024;
    while (cap < l->n + extra)
        cap *= 2;
    item *items = rtl_grow_large(l->items, l->n * sizeof *items, cap * sizeof *items);
    rtl_aabb *boxes = items ? rtl_grow_large(l->boxes, l->n * sizeof *boxes, cap * sizeof *boxes) : NULL;
    if (items)
        l->items = items;
    if (!boxes)
        return 0;
    l->boxes = boxes, l->cap = cap;
    return 1;
}

/* Mesh m's triangles as items whose ids start at id and belong to inst. */
static int add_triangles(item_list *l, const rtl_geometry *g, const rtl_mesh *m, uint32_t id, uint32_t inst,
                         const rtl_bvh_params *p)
{
    if (!reserve(l, m->count))
        return 0;
    item *items = l->items + l->n;
    rtl_aabb *boxes = l->boxes + l->n;
#pragma omp parallel for num_threads(rtl_bvh_threads(p, m->count)) schedule(static)
    for (uint32_t k = 0; k < m->count; k++) {
        items[k] = (item){RTL_ITEM_TRI, m->first + k, id + k, inst};
        boxes[k] = rtl_tri_box(g, m->first + k);
    }
    l->n += m->count;
    return 1;
}

/* ---- collapsing the binary tree ---------------------------------------- */

typedef struct collapser {
    const rtl_geometry *g;
    const rtl_bvh *bin;
    const item_list *l;
    rtl_wide_tree *t;
    uint32_t *leaf_node; /* each wide leaf's binary leaf */
} collapser;

static void set_lane_triangle(rtl_wide_packet *pk, uint32_t k, const rtl_tri_geom *tg)
{
    const float v0[3] = {tg->v0.x, tg->v0.y, tg->v0.z}, e1[3] = {tg->e1.x, tg->e1.y, tg->e1.z},
                e2[3] = {tg->e2.x, tg->e2.y, tg->e2.z};
    for (int a = 0; a < 3; a++)
        pk->v0[a][k] = v0[a], pk->e1[a][k] = e1[a], pk->e2[a][k] = e2[a];
}

static void set_packet_lane(rtl_wide_packet *pk, uint32_t k, const rtl_tri_geom *tg, const item *it)
{
    set_lane_triangle(pk, k, tg);
    pk->id[k] = it->id;
    pk->inst[k] = it->inst;
    pk->stored[k] = it->index;
}

/* A binary leaf becomes the next wide leaf; its packets and objects are
 * laid out once the walk is done (lay_out_leaves). */
static uint32_t add_leaf(collapser *c, uint32_t bn)
{
    c->leaf_node[c->t->nleaves] = bn;
    return RTL_WIDE_LEAF | c->t->nleaves++;
}

static void set_child_box(rtl_wide_node *w, int k, rtl_aabb b)
{
    w->b[0][k] = b.lo.x, w->b[1][k] = b.hi.x, w->b[2][k] = b.lo.y;
    w->b[3][k] = b.hi.y, w->b[4][k] = b.lo.z, w->b[5][k] = b.hi.z;
}

/* A binary node's area as the collapse weighs it: -1 for a leaf. An
 * inner node's children (one cache line: pairs start at even indices) are
 * fetched now, as the collapse may open it next. */
static float opening_area(const rtl_bvh_node *nodes, uint32_t i)
{
    const rtl_bvh_node *n = &nodes[i];
    if (n->count)
        return -1.0f;
    __builtin_prefetch(&nodes[n->left_or_first]);
    return rtl_aabb_half_area(rtl_bvh_node_box(n));
}

/* Opens the binary subtree at bn into up to 8 children (the largest first,
 * as Embree's collapse does), recursively; returns its child reference. */
static uint32_t collapse(collapser *c, uint32_t bn, uint32_t depth)
{
    const rtl_bvh_node *nodes = c->bin->nodes, *n = &nodes[bn];
    if (depth + 1 > c->t->depth)
        c->t->depth = depth + 1;
    if (n->count)
        return add_leaf(c, bn);
    /* Each kid's area, or -1 for a leaf (never opened), worked out once. */
    uint32_t kids[RTL_WIDE] = {n->left_or_first, n->left_or_first + 1}, nk = 2;
    float area[RTL_WIDE] = {opening_area(nodes, kids[0]), opening_area(nodes, kids[1])};
    while (nk < RTL_WIDE) {
        int best = -1;
        float most = -1.0f;
        for (uint32_t i = 0; i < nk; i++)
            if (area[i] > most)
                most = area[i], best = (int)i;
        if (best < 0)
            break;
        uint32_t l = nodes[kids[best]].left_or_first;
        kids[best] = l, kids[nk] = l + 1;
        area[best] = opening_area(nodes, l), area[nk++] = opening_area(nodes, l + 1);
    }
    uint32_t index = c->t->nnodes++;
    rtl_wide_node *w = &c->t->nodes[index];
    for (uint32_t k = 0; k < RTL_WIDE; k++) {
        if (k < nk) {
            set_child_box(w, (int)k, rtl_bvh_node_box(&nodes[kids[k]]));
            w->child[k] = collapse(c, kids[k], depth + 1);
        } else {
            set_child_box(w, (int)k, rtl_aabb_empty());
            w->child[k] = RTL_WIDE_EMPTY;
        }
    }
    return index;
}

/* Wide leaf i's packets (its triangles four at a time, in the binary
 * leaf's order) and objects, where lay_out_leaves placed them. */
static void fill_leaf(const collapser *c, uint32_t i)
{
    rtl_wide_tree *t = c->t;
    const rtl_wide_leaf *lf = &t->leaves[i];
    const rtl_bvh_node *n = &c->bin->nodes[c->leaf_node[i]];
    rtl_wide_packet *pk = t->packets + lf->first_packet - 1;
    rtl_wide_object *ob = t->objects + lf->first_object;
    uint32_t lane = RTL_PACKET;
    for (uint32_t k = n->left_or_first; k < n->left_or_first + n->count; k++) {
        const item *it = &c->l->items[c->bin->items[k]];
        if (it->kind != RTL_ITEM_TRI) {
            *ob++ = (rtl_wide_object){it->index, it->kind == RTL_ITEM_INSTANCE ? (int32_t)it->inst : -1};
            continue;
        }
        if (lane == RTL_PACKET) {
            memset(++pk, 0, sizeof *pk);
            lane = 0;
        }
        set_packet_lane(pk, lane++, &c->g->tris[it->index], it);
        pk->count = lane;
    }
}

/* fill_leaf's loads miss the cache at random (a leaf's items, then their
 * triangles): the fill prefetches the items of the leaf AHEAD on, and the
 * triangles of the one AHEAD / 2 on, whose items are then in the cache. */
enum { AHEAD = 16 };

static void prefetch_leaf(const collapser *c, uint32_t i, int triangles)
{
    if (i >= c->t->nleaves)
        return;
    const rtl_bvh_node *n = &c->bin->nodes[c->leaf_node[i]];
    for (uint32_t k = n->left_or_first; k < n->left_or_first + n->count; k++) {
        const item *it = &c->l->items[c->bin->items[k]];
        if (!triangles) {
            __builtin_prefetch(it);
        } else if (it->kind == RTL_ITEM_TRI) {
            const rtl_tri_geom *tg = &c->g->tris[it->index];
            __builtin_prefetch(tg);
            __builtin_prefetch((const char *)(tg + 1) - 1);
        }
    }
}

/* The walk's leaves, on every thread: each leaf's packets and objects
 * counted (from the leaf's size alone where every item is a triangle:
 * looking the items up is a pass of cache misses), placed in leaf order,
 * then filled (and their pages first touched, which on this VM is much of
 * the work). 0 on no memory. */
static int lay_out_leaves(collapser *c, int threads)
{
    rtl_wide_tree *t = c->t;
    const rtl_bvh *bin = c->bin;
#pragma omp parallel for num_threads(threads) schedule(static)
    for (uint32_t i = 0; i < t->nleaves; i++) {
        const rtl_bvh_node *n = &bin->nodes[c->leaf_node[i]];
        uint32_t tris = n->count;
        if (c->l->nobjects) {
            tris = 0;
            for (uint32_t k = n->left_or_first; k < n->left_or_first + n->count; k++)
                tris += c->l->items[bin->items[k]].kind == RTL_ITEM_TRI;
        }
        t->leaves[i] = (rtl_wide_leaf){0, (tris + RTL_PACKET - 1) / RTL_PACKET, 0, n->count - tris};
    }
    for (uint32_t i = 0; i < t->nleaves; i++) {
        rtl_wide_leaf *lf = &t->leaves[i];
        lf->first_packet = t->npackets, lf->first_object = t->nobjects;
        t->npackets += lf->npackets, t->nobjects += lf->nobjects;
    }
    t->packets = rtl_alloc_large((size_t)(t->npackets ? t->npackets : 1) * sizeof *t->packets);
    t->objects = malloc((size_t)(t->nobjects ? t->nobjects : 1) * sizeof *t->objects);
    if (!t->packets || !t->objects)
        return 0;
#pragma omp parallel for num_threads(threads) schedule(static)
    for (uint32_t i = 0; i < t->nleaves; i++) {
        prefetch_leaf(c, i + AHEAD, 0);
        prefetch_leaf(c, i + AHEAD / 2, 1);
        fill_leaf(c, i);
    }
    return 1;
}

/* A leaf reference made direct where the leaf is one or two packets and
 * no objects (rtl_wide_leaf_of reads it back); ref otherwise. */
static uint32_t direct_ref(const rtl_wide_tree *t, uint32_t ref)
{
    if (ref == RTL_WIDE_EMPTY || !(ref & RTL_WIDE_LEAF))
        return ref;
    const rtl_wide_leaf *lf = &t->leaves[ref & ~RTL_WIDE_LEAF];
    if (lf->nobjects || lf->npackets < 1 || lf->npackets > 2 || lf->first_packet >= RTL_WIDE_DIRECT_MASK)
        return ref;
    return RTL_WIDE_LEAF | RTL_WIDE_DIRECT | (lf->npackets == 2 ? RTL_WIDE_TWO : 0u) | lf->first_packet;
}

/* Every leaf reference that can be made direct, on every thread. */
static void direct_leaves(rtl_wide_tree *t, int threads)
{
#pragma omp parallel for num_threads(threads) schedule(static)
    for (uint32_t i = 0; i < t->nnodes; i++)
        for (int k = 0; k < RTL_WIDE; k++)
            t->nodes[i].child[k] = direct_ref(t, t->nodes[i].child[k]);
    t->root = direct_ref(t, t->root);
}

/* ---- compressed nodes (bvh-wide-q) ------------------------------------- */

/* A quantised plane as every kernel decodes it: a multiply, then an add
 * (the project builds with -ffp-contract=off: no fused multiply-add). */
static float decode(float origin, float scale, int q) { return origin + (float)q * scale; }

/* The largest q whose plane is at or below x (a lo plane). */
static uint8_t quantise_lo(float origin, float scale, float x)
{
    int q = scale > 0.0f ? (int)floorf((x - origin) / scale) : 0;
    q = q < 0 ? 0 : q > 255 ? 255 : q;
    while (q > 0 && decode(origin, scale, q) > x)
        q--;
    return (uint8_t)q;
}

/* The smallest q whose plane is at or above x (a hi plane); 255 reaches
 * the parent's hi (quantise_node's scale). */
static uint8_t quantise_hi(float origin, float scale, float x)
{
    int q = scale > 0.0f ? (int)ceilf((x - origin) / scale) : 0;
    q = q < 0 ? 0 : q > 255 ? 255 : q;
    while (q < 255 && decode(origin, scale, q) < x)
        q++;
    return (uint8_t)q;
}

static void quantise_node(const rtl_wide_node *n, rtl_wide_qnode *out)
{
    for (int a = 0; a < 3; a++) {
        float lo = INFINITY, hi = -INFINITY;
        for (int k = 0; k < RTL_WIDE; k++)
            if (n->child[k] != RTL_WIDE_EMPTY) {
                lo = n->b[2 * a][k] < lo ? n->b[2 * a][k] : lo;
                hi = n->b[2 * a + 1][k] > hi ? n->b[2 * a + 1][k] : hi;
            }
        float scale = (hi - lo) / 255.0f;
        while (decode(lo, scale, 255) < hi)
            scale = nextafterf(scale, INFINITY);
        out->origin[a] = lo, out->scale[a] = scale;
        for (int k = 0; k < RTL_WIDE; k++) {
            int empty = n->child[k] == RTL_WIDE_EMPTY;
            out->q[2 * a][k] = empty ? 255 : quantise_lo(lo, scale, n->b[2 * a][k]);
            out->q[2 * a + 1][k] = empty ? 0 : quantise_hi(lo, scale, n->b[2 * a + 1][k]);
        }
    }
    memcpy(out->child, n->child, sizeof out->child);
}

/* Replaces t's float nodes by compressed ones. */
static int compress_tree(rtl_wide_tree *t)
{
    if (!t->nnodes)
        return 1;
    rtl_wide_qnode *q = rtl_alloc_large((size_t)t->nnodes * sizeof *q);
    if (!q)
        return 0;
    for (uint32_t i = 0; i < t->nnodes; i++)
        quantise_node(&t->nodes[i], &q[i]);
    free(t->nodes);
    t->nodes = NULL, t->qnodes = q;
    return 1;
}

static void free_tree(rtl_wide_tree *t)
{
    free(t->nodes);
    free(t->qnodes);
    free(t->leaves);
    free(t->packets);
    free(t->objects);
    memset(t, 0, sizeof *t);
}

/* How spatial splits (bvh-wide-sbvh) cut an item list's items: triangles
 * by their pieces, the others by their boxes. */
typedef struct item_parts {
    const rtl_geometry *g;
    const item *items;
} item_parts;

static void item_part(const void *ctx, uint32_t k, rtl_aabb box, int axis, const float *planes, int n, rtl_aabb *out)
{
    const item_parts *ip = ctx;
    if (ip->items[k].kind == RTL_ITEM_TRI)
        rtl_tri_chop_boxes(ip->g, ip->items[k].index, box, axis, planes, n, out);
    else
        rtl_box_chop_boxes(box, axis, planes, n, out);
}

static int build_tree(const rtl_geometry *g, const item_list *l, const rtl_bvh_params *p, int compressed,
                      rtl_wide_tree *t)
{
    rtl_bvh bin;
    memset(t, 0, sizeof *t);
    t->root = RTL_WIDE_EMPTY;
    if (!l->n)
        return 1;
    const item_parts parts = {g, l->items};
    rtl_bvh_params q = *p;
    q.part = item_part, q.part_ctx = &parts;
    if (!rtl_bvh_build(&bin, l->boxes, l->n, &q))
        return 0;
    t->nitems = l->n, t->nrefs = bin.nitems;
    const uint32_t nleaves = (bin.nnodes + 1) / 2; /* a binary tree's */
    t->nodes = rtl_alloc_large((size_t)(bin.nnodes / 2 + 1) * sizeof *t->nodes);
    t->leaves = rtl_alloc_large((size_t)nleaves * sizeof *t->leaves);
    collapser c = {g, &bin, l, t, rtl_alloc_large((size_t)nleaves * sizeof *c.leaf_node)};
    int ok = t->nodes && t->leaves && c.leaf_node;
    if (ok) {
        t->root = collapse(&c, 0, 0);
        t->box = rtl_bvh_node_box(&bin.nodes[0]);
        ok = lay_out_leaves(&c, rtl_bvh_threads(p, l->n));
        if (ok)
            direct_leaves(t, rtl_bvh_threads(p, l->n));
    }
    free(c.leaf_node);
    rtl_bvh_free(&bin);
    ok = ok && (!compressed || compress_tree(t));
    if (!ok)
        free_tree(t);
    return ok;
}

/* ---- the structure ----------------------------------------------------- */

static const rtl_wide_kernels *const kernels[RTL_ISA_COUNT] = {&rtl_wide_sse, &rtl_wide_avx2, &rtl_wide_avx512};

static const rtl_wide_kernels *const kernels_q[RTL_ISA_COUNT] = {&rtl_wide_sse_q, &rtl_wide_avx2_q,
                                                                  &rtl_wide_avx512_q};

typedef struct wide_accel {
    rtl_wide w; /* first: the kernels take the structure as an rtl_wide */
    const rtl_wide_kernels *k;
    unsigned flags; /* RTL_WIDE_* */
} wide_accel;

static const char *name_of(unsigned flags)
{
    return flags & RTL_WIDE_SPATIAL ? "bvh-wide-sbvh" : flags & RTL_WIDE_COMPRESSED ? "bvh-wide-q" : "bvh-wide";
}

void rtl_wide_accel_release(void *impl)
{
    wide_accel *a = impl;
    if (!a)
        return;
    free_tree(&a->w.world);
    for (uint32_t i = 0; a->w.meshes && i < a->w.nmeshes; i++)
        free_tree(&a->w.meshes[i]);
    free(a->w.meshes);
    free(a);
}

static double ref_cost(const wide_accel *a, const rtl_geometry *g, const rtl_wide_tree *t, uint32_t ref, double area,
                       double scale);

static double half_area(rtl_aabb b) { return b.hi.x >= b.lo.x ? rtl_aabb_half_area(b) : 0.0; }

/* A mesh tree's SAH cost relative to its root. */
static double tree_cost(const wide_accel *a, const rtl_geometry *g, const rtl_wide_tree *t)
{
    double root = half_area(t->box);
    return root > 0 ? ref_cost(a, g, t, t->root, 1.0, 1.0 / root) : 0.0;
}

/* The subtree at ref of a mesh tree refitted to g: its lanes' triangles
 * copied anew, each child's box the union of its triangles' (as the
 * collapse of the binary tree made it); returns its box. */
static rtl_aabb refit_ref(rtl_wide_tree *t, const rtl_geometry *g, uint32_t ref)
{
    rtl_aabb b = rtl_aabb_empty();
    if (ref == RTL_WIDE_EMPTY)
        return b;
    if (ref & RTL_WIDE_LEAF) {
        const rtl_wide_leaf leaf = rtl_wide_leaf_of(t, ref), *lf = &leaf;
        for (uint32_t p = lf->first_packet; p < lf->first_packet + lf->npackets; p++)
            for (uint32_t k = 0; k < t->packets[p].count; k++) {
                set_lane_triangle(&t->packets[p], k, &g->tris[t->packets[p].stored[k]]);
                b = rtl_aabb_union(b, rtl_tri_box(g, t->packets[p].stored[k]));
            }
        return b;
    }
    for (int k = 0; k < RTL_WIDE; k++) {
        rtl_aabb c = refit_ref(t, g, t->nodes[ref].child[k]);
        set_child_box(&t->nodes[ref], k, c);
        b = rtl_aabb_union(b, c);
    }
    return b;
}

/* Takes the previous frame's tree of mesh into t, its stored triangles
 * now delta further on; with refit, its boxes and lanes made anew. */
static void take_tree(const rtl_geometry *g, rtl_wide_tree *from, uint32_t delta, int refit, rtl_wide_tree *t)
{
    *t = *from;
    memset(from, 0, sizeof *from);
    from->root = RTL_WIDE_EMPTY;
    for (uint32_t p = 0; p < t->npackets; p++)
        for (uint32_t k = 0; k < t->packets[p].count; k++)
            t->packets[p].id[k] += delta, t->packets[p].stored[k] += delta;
    if (refit)
        t->box = refit_ref(t, g, t->root);
}

/* The previous frame's tree of mesh kept or refitted into t where the
 * policy allows (rtl_reuse); 0: build it. */
/* reuse_tree's tree of one mesh, for the reuse policy. */
typedef struct tree_reuse {
    wide_accel *a;
    const rtl_geometry *g;
    rtl_wide_tree *from, *t;
    uint32_t delta; /* the mesh's first stored triangle, this frame's less the frame before's */
} tree_reuse;

static int reuse_take(void *ctx, int refit)
{
    tree_reuse *u = ctx;
    take_tree(u->g, u->from, u->delta, refit, u->t);
    return 1;
}
static double reuse_cost(void *ctx)
{
    const tree_reuse *u = ctx;
    return tree_cost(u->a, u->g, u->t);
}
static void reuse_drop(void *ctx)
{
    rtl_wide_tree *t = ((tree_reuse *)ctx)->t;
    free_tree(t);
    t->root = RTL_WIDE_EMPTY;
}

/* The frame before's tree of mesh, kept or refitted into t
 * (rtl_reuse_mesh); 0: t is to be built. */
static int reuse_tree(wide_accel *a, const rtl_geometry *g, uint32_t mesh, rtl_reuse *r, rtl_wide_tree *t)
{
    wide_accel *prev = rtl_reuse_prev(r);
    rtl_wide_tree *from = prev && mesh < prev->w.nmeshes ? &prev->w.meshes[mesh] : NULL;
    tree_reuse u = {a, g, from, t, from ? g->meshes[mesh].first - r->prev->geom->meshes[mesh].first : 0};
    const rtl_tree_reuse tr = {from && from->root != RTL_WIDE_EMPTY, from ? from->built_ms : 0.0,
                               from ? from->fresh_cost : 0.0, !(a->flags & (RTL_WIDE_SPATIAL | RTL_WIDE_COMPRESSED)),
                               reuse_take, reuse_cost, reuse_drop};
    return rtl_reuse_mesh(r, g, mesh, &tr, &u) == RTL_REUSE_TAKEN;
}

/* The mesh tree of a transformed (or, with levels 2, any) instance's mesh,
 * built the first time an instance needs it (or taken from the frame
 * before, rtl_reuse); *box its mesh-space bounds. */
static int mesh_tree(wide_accel *a, const rtl_geometry *g, uint32_t mesh, const rtl_bvh_params *p, rtl_reuse *r,
                     rtl_aabb *box)
{
    const rtl_mesh *m = &g->meshes[mesh];
    rtl_wide_tree *t = &a->w.meshes[mesh];
    *box = rtl_mesh_box(g, m);
    if (t->root != RTL_WIDE_EMPTY || reuse_tree(a, g, mesh, r, t))
        return 1; /* another instance built it, or the frame before did */
    double t0 = rtl_now_ms();
    item_list l = {0};
    int ok = add_triangles(&l, g, m, m->first, RTL_NO_INST, p) &&
             build_tree(g, &l, p, a->flags & RTL_WIDE_COMPRESSED, t);
    free(l.items);
    free(l.boxes);
    t->built_ms = rtl_now_ms() - t0;
    t->fresh_cost = ok ? tree_cost(a, g, t) : 0.0;
    return ok;
}

/* The world tree's instances enter their mesh's tree, built here when no
 * instance has yet (or kept from the frame before). */
typedef struct world_meshes {
    wide_accel *a;
    const rtl_geometry *g;
    const rtl_build_options *opt;
    const rtl_bvh_params *p;
} world_meshes;

static int world_mesh_box(void *ctx, uint32_t mesh, rtl_aabb *box)
{
    const world_meshes *w = ctx;
    return mesh_tree(w->a, w->g, mesh, w->p, w->opt->reuse, box);
}

/* The world tree's items (accel/top.h). */
static int world_items(wide_accel *a, const rtl_geometry *g, const rtl_build_options *opt, const rtl_bvh_params *p,
                       item_list *l)
{
    uint64_t n = rtl_top_count(g, opt->levels);
    if (n > UINT32_MAX - l->n || !reserve(l, (uint32_t)n))
        return 0;
    world_meshes w = {a, g, opt, p};
    if (!rtl_top_items(g, opt->levels, p, world_mesh_box, &w, l->items + l->n, l->boxes + l->n))
        return 0;
    l->nobjects += g->nspheres;
    for (uint32_t i = 0; i < g->ninstances; i++)
        l->nobjects += !rtl_top_holds_triangles(g, i, opt->levels);
    l->n += (uint32_t)n;
    return 1;
}

/* Leaves of up to 8 triangles, priced as packets of 4, each at the cost of
 * 2 single tests: an estimate of the packet test's time, not tuned. With
 * spatial, the binary tree is bvh-sbvh's (whose costs are per reference). */
void *rtl_wide_accel_build(const rtl_geometry *g, const rtl_build_options *opt, unsigned flags)
{
    int spatial = flags & RTL_WIDE_SPATIAL;
    rtl_isa isa = opt->simd ? (rtl_isa)(opt->simd - 1) : (rtl_isa)rtl_cpu_best();
    if (!rtl_cpu_has(isa)) {
        rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "%s: this CPU has no %s (simd: use auto or sse)", name_of(flags),
                 rtl_isa_name(isa));
        return NULL;
    }
    const rtl_bvh_params p = {.method = spatial ? RTL_SPLIT_SPATIAL : RTL_SPLIT_SAH, .axis = RTL_AXIS_LONGEST,
                              .bins = opt->sah_bins, .max_leaf = 8, .block = RTL_PACKET, .block_cost = 2.0f,
                              .threads = opt->threads, .thread_order = 1,
                              .budget = opt->sbvh_budget > 0 ? opt->sbvh_budget : RTL_SBVH_BUDGET};
    wide_accel *a = calloc(1, sizeof *a);
    item_list l = {0};
    int ok = a && (a->w.meshes = calloc(g->nmeshes ? g->nmeshes : 1, sizeof *a->w.meshes));
    for (uint32_t m = 0; ok && m < g->nmeshes; m++)
        a->w.meshes[m].root = RTL_WIDE_EMPTY;
    if (a)
        a->w.nmeshes = g->nmeshes, a->w.isa = isa, a->flags = flags;
    if (a)
        a->k = flags & RTL_WIDE_COMPRESSED ? kernels_q[isa] : kernels[isa];
    ok = ok && world_items(a, g, opt, &p, &l) && build_tree(g, &l, &p, flags & RTL_WIDE_COMPRESSED, &a->w.world);
    free(l.items);
    free(l.boxes);
    if (!ok) {
        rtl_wide_accel_release(a);
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory building %s", name_of(flags));
        return NULL;
    }
    return a;
}

int rtl_wide_accel_closest(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q, rtl_hit *hit)
{
    const wide_accel *a = impl;
    return a->k->closest(a, g, r, q, hit);
}

int rtl_wide_accel_any(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q)
{
    const wide_accel *a = impl;
    return a->k->any(a, g, r, q);
}

/* The chosen instruction set's kernels, called straight from the queries. */
void rtl_wide_accel_bind(const void *impl, rtl_queries *out)
{
    const wide_accel *a = impl;
    *out = (rtl_queries){a->k->closest, a->k->any, a->k->closest_n, a->k->any_n};
}

/* The SAH cost model of the statistics and of levels auto: a node's test
 * of its 8 boxes costs 1, as do a packet and a sphere; entering an
 * instance's tree costs INSTANCE_ENTRY more (its ray made anew, the walk
 * set up), which is what makes a tree per mesh dear here: measured on
 * scienceTree and low_poly_smooth, levels 2 traces at half the speed of
 * one tree (docs/accelerators.md). */
enum { INSTANCE_ENTRY = 2 };

/* Child k of node i as the traversal sees it: exact, or decoded. */
static rtl_aabb child_box(const rtl_wide_tree *t, uint32_t i, int k)
{
    if (t->nodes) {
        const rtl_wide_node *n = &t->nodes[i];
        return (rtl_aabb){v3(n->b[0][k], n->b[2][k], n->b[4][k]), v3(n->b[1][k], n->b[3][k], n->b[5][k])};
    }
    const rtl_wide_qnode *n = &t->qnodes[i];
    float b[6];
    for (int r = 0; r < 6; r++)
        b[r] = decode(n->origin[r / 2], n->scale[r / 2], n->q[r][k]);
    return (rtl_aabb){v3(b[0], b[2], b[4]), v3(b[1], b[3], b[5])};
}

/* A leaf reached with probability area (relative to the world's root):
 * its packets and spheres, and each instance's tree, whose own areas are
 * carried to the world by the instance's box. */
static double leaf_cost(const wide_accel *a, const rtl_geometry *g, const rtl_wide_tree *t, const rtl_wide_leaf *lf,
                        double area, double scale)
{
    double c = area * lf->npackets;
    for (uint32_t o = lf->first_object; o < lf->first_object + lf->nobjects; o++) {
        const rtl_wide_object *ob = &t->objects[o];
        if (ob->tree < 0) {
            c += area;
            continue;
        }
        const rtl_wide_tree *m = &a->w.meshes[ob->tree];
        const rtl_instance *in = &g->instances[ob->index];
        double own = half_area(m->box), world = half_area(rtl_instance_box(g, in, m->box));
        c += area * INSTANCE_ENTRY + ref_cost(a, g, m, m->root, own > 0 ? world * scale : 0, own > 0 ? world * scale / own : 0);
    }
    return c;
}

/* The subtree at ref of t, entered with probability area; scale turns
 * t's areas into probabilities. */
static double ref_cost(const wide_accel *a, const rtl_geometry *g, const rtl_wide_tree *t, uint32_t ref, double area,
                       double scale)
{
    if (ref == RTL_WIDE_EMPTY)
        return 0;
    if (ref & RTL_WIDE_LEAF) {
        const rtl_wide_leaf lf = rtl_wide_leaf_of(t, ref);
        return leaf_cost(a, g, t, &lf, area, scale);
    }
    const uint32_t *child = t->nodes ? t->nodes[ref].child : t->qnodes[ref].child;
    double c = area;
    for (int k = 0; k < RTL_WIDE; k++)
        c += ref_cost(a, g, t, child[k], half_area(child_box(t, ref, k)) * scale, scale);
    return c;
}

/* Adds a tree's nodes, leaves, items and bytes to out. */
static void tree_counts(const rtl_wide_tree *t, rtl_accel_stats *out)
{
    uint32_t tris = 0;
    for (uint32_t p = 0; p < t->npackets; p++)
        tris += t->packets[p].count;
    out->nodes += t->nnodes;
    out->leaves += t->nleaves;
    out->mean_leaf_prims += tris + t->nobjects;
    for (uint32_t i = 0; i < t->nleaves; i++) {
        double n = t->leaves[i].nobjects;
        for (uint32_t p = 0; p < t->leaves[i].npackets; p++)
            n += t->packets[t->leaves[i].first_packet + p].count;
        out->max_leaf_prims = n > out->max_leaf_prims ? n : out->max_leaf_prims;
    }
    out->max_depth = t->depth > out->max_depth ? t->depth : out->max_depth;
    double node = t->nodes ? sizeof *t->nodes : sizeof *t->qnodes;
    out->node_bytes += t->nnodes * node;
    out->bytes += t->nnodes * node + (double)t->nleaves * sizeof *t->leaves +
                  (double)t->npackets * sizeof *t->packets + (double)t->nobjects * sizeof *t->objects;
}

void rtl_wide_accel_stats(const void *impl, const rtl_geometry *g, rtl_accel_stats *out)
{
    const wide_accel *a = impl;
    *out = (rtl_accel_stats){0};
    const rtl_wide_tree *w = &a->w.world;
    double root = half_area(w->box);
    out->sah_cost = root > 0 ? ref_cost(a, g, w, w->root, 1.0, 1.0 / root) : 0;
    tree_counts(w, out);
    for (uint32_t m = 0; m < a->w.nmeshes; m++)
        tree_counts(&a->w.meshes[m], out);
    out->mean_leaf_prims = out->leaves ? out->mean_leaf_prims / out->leaves : 0;
    if (a->flags & RTL_WIDE_SPATIAL) {
        double refs = w->nrefs, items = w->nitems;
        for (uint32_t m = 0; m < a->w.nmeshes; m++)
            refs += a->w.meshes[m].nrefs, items += a->w.meshes[m].nitems;
        out->refs_per_prim = items > 0 ? refs / items : 0;
    }
    out->simd_bits = a->w.isa == RTL_ISA_SSE ? 128 : a->w.isa == RTL_ISA_AVX2 ? 256 : 512;
}

static void *wide_build(const rtl_geometry *g, const rtl_build_options *opt) { return rtl_wide_accel_build(g, opt, 0); }

const rtl_accel_type rtl_accel_bvh_wide = {
    .name = "bvh-wide",
    .description = "8-wide BVH collapsed from the SAH tree, SIMD box and triangle tests (AVX-512, AVX2 or SSE)",
    .build = wide_build,
    .closest = rtl_wide_accel_closest,
    .any = rtl_wide_accel_any,
    .stats = rtl_wide_accel_stats,
    .release = rtl_wide_accel_release,
    .bind = rtl_wide_accel_bind,
    .uses = RTL_USES_LEVELS | RTL_USES_SIMD | RTL_REUSES_TREES,
};
