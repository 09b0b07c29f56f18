#include "accel/two_level.h"

#include <stdlib.h>
#include <string.h>

#include "accel/bounds.h"
#include "accel/prim.h"
#include "accel/reuse.h"
#include "accel/top.h"
#include "util/alloc.h"
#include "util/error.h"
#include "util/timer.h"

/* A mesh's BVH with its triangles copied in leaf order, so that a leaf's
 * triangles are adjacent in memory. Built once per mesh, however many
 * instances draw it. */
typedef struct mesh_bvh {
    rtl_bvh bvh;
    rtl_tri_geom *tris;
    uint32_t *prims; /* stored index of each copied triangle */
    /* For a sequence (rtl_reuse): what building it took, and its SAH cost
     * (relative to its root) then, which refits are held against. */
    double built_ms, fresh_cost;
} mesh_bvh;

/* What one slot of the top tree's leaves holds, laid out in leaf order
 * so that a top leaf reads its items in one run: an instance of a mesh
 * (m set), a world-space triangle or a sphere. */
typedef struct top_item {
    const mesh_bvh *m; /* NULL: a triangle or a sphere */
    int32_t xform;     /* instance of a mesh: its transform, or -1 */
    uint32_t inst;     /* mesh or triangle: its instance; sphere: RTL_NO_INST */
    uint32_t index;    /* mesh: first id - mesh first (mod 2^32); triangle: its stored index; sphere: its index */
    uint32_t id;       /* triangle: its primitive id */
} top_item;

/* The top tree's leaves: items, and for a triangle item its copy, so that
 * a leaf's triangles are adjacent in memory as in a mesh's tree. */
typedef struct two_level {
    rtl_bvh top;
    /* --motion lerp, over geometry that moves: per top node, its box at
     * time 1 less its box at time 0 (the node's own); NULL: every box is
     * swept over the exposure. */
    rtl_bvh_node *top_delta;
    top_item *items;   /* per top leaf slot */
    rtl_tri_geom *tris; /* per top leaf slot; set for triangle items */
    mesh_bvh *meshes;  /* per geometry mesh; empty for meshes whose triangles are top items */
    uint32_t nmeshes;
    rtl_levels levels;
    int spatial; /* built with spatial splits: items may be listed more than once */
} two_level;

/* What spatial splits cut a mesh's triangles (item k: its k-th) and the
 * top tree's items (triangles by their clipped parts, the others by box)
 * with. */
typedef struct mesh_parts {
    const rtl_geometry *g;
    uint32_t first;
} mesh_parts;

static void mesh_part(const void *ctx, uint32_t item, rtl_aabb box, int axis, const rtl_real *planes, int n,
                      rtl_aabb *out)
{
    const mesh_parts *mp = ctx;
    rtl_tri_chop_boxes(mp->g, mp->first + item, box, axis, planes, n, out);
}

typedef struct top_parts {
    const rtl_geometry *g;
    const rtl_item *items;
    const rtl_aabb *boxes;
} top_parts;

/* The boxes of mesh's triangles, which its tree is built (or refitted) over. */
static rtl_aabb *mesh_item_boxes(const rtl_geometry *g, const rtl_mesh *mesh, const rtl_bvh_params *p)
{
    rtl_aabb *boxes = rtl_alloc_large((mesh->count ? mesh->count : 1) * sizeof *boxes);
    if (!boxes)
        return NULL;
#pragma omp parallel for num_threads(rtl_bvh_threads(p, mesh->count)) schedule(static)
    for (uint32_t k = 0; k < mesh->count; k++)
        boxes[k] = rtl_tri_box(g, mesh->first + k);
    return boxes;
}

static double mesh_cost(const mesh_bvh *m)
{
    rtl_accel_stats st = {0};
    if (!m->bvh.nnodes)
        return 0.0;
    rtl_bvh_add_stats(&m->bvh, rtl_aabb_half_area(rtl_bvh_node_box(&m->bvh.nodes[0])), &st);
    return st.sah_cost;
}

static int build_mesh(const rtl_geometry *g, const rtl_mesh *mesh, const rtl_bvh_params *p, mesh_bvh *m)
{
    double t0 = rtl_now_ms();
    rtl_aabb *boxes = mesh_item_boxes(g, mesh, p);
    if (!boxes)
        return 0;
    int threads = rtl_bvh_threads(p, mesh->count);
    const mesh_parts parts = {g, mesh->first};
    rtl_bvh_params mp = *p;
    mp.part = mesh_part, mp.part_ctx = &parts;
    int ok = rtl_bvh_build(&m->bvh, boxes, mesh->count, &mp);
    free(boxes);
    const uint32_t refs = m->bvh.nitems;
    if (!ok || !(m->tris = rtl_alloc_large((refs ? refs : 1) * sizeof *m->tris)) ||
        !(m->prims = rtl_alloc_large((refs ? refs : 1) * sizeof *m->prims)))
        return 0;
#pragma omp parallel for num_threads(threads) schedule(static)
    for (uint32_t k = 0; k < refs; k++) {
        m->prims[k] = mesh->first + m->bvh.items[k];
        m->tris[k] = g->tris[m->prims[k]];
    }
    m->built_ms = rtl_now_ms() - t0;
    m->fresh_cost = mesh_cost(m);
    return 1;
}

static void free_mesh(mesh_bvh *m)
{
    rtl_bvh_free(&m->bvh);
    free(m->tris);
    free(m->prims);
    memset(m, 0, sizeof *m);
}

/* Takes the previous frame's tree of mesh into m, its stored triangles
 * now from first; with refit, its boxes and copies made anew from g. */
static int take_mesh(const rtl_geometry *g, const rtl_mesh *mesh, const rtl_bvh_params *p, mesh_bvh *from,
                     int refit, mesh_bvh *m)
{
    *m = *from;
    memset(from, 0, sizeof *from);
    rtl_aabb *boxes = refit ? mesh_item_boxes(g, mesh, p) : NULL;
    if (refit && !boxes)
        return 0;
    if (refit)
        rtl_bvh_refit(&m->bvh, boxes);
    free(boxes);
#pragma omp parallel for num_threads(rtl_bvh_threads(p, m->bvh.nitems)) schedule(static)
    for (uint32_t k = 0; k < m->bvh.nitems; k++) {
        m->prims[k] = mesh->first + m->bvh.items[k];
        if (refit)
            m->tris[k] = g->tris[m->prims[k]];
    }
    return 1;
}

/* Mesh k's tree: the previous frame's kept or refitted where the policy
 * allows (rtl_reuse), else built; counted in r. */
/* mesh_tree's tree of mesh k, for the reuse policy. */
typedef struct mesh_reuse {
    const rtl_geometry *g;
    const rtl_bvh_params *p;
    uint32_t k;
    mesh_bvh *from, *m;
} mesh_reuse;

static int reuse_take(void *ctx, int refit)
{
    mesh_reuse *u = ctx;
    return take_mesh(u->g, &u->g->meshes[u->k], u->p, u->from, refit, u->m);
}
static double reuse_cost(void *ctx) { return mesh_cost(((mesh_reuse *)ctx)->m); }
static void reuse_drop(void *ctx) { free_mesh(((mesh_reuse *)ctx)->m); }

/* Mesh k's tree: the frame before's kept or refitted (rtl_reuse_mesh),
 * or built. */
static int mesh_tree(two_level *tl, const rtl_geometry *g, uint32_t k, const rtl_bvh_params *p, rtl_reuse *r)
{
    two_level *prev = rtl_reuse_prev(r);
    mesh_bvh *m = &tl->meshes[k], *from = prev && k < prev->nmeshes ? &prev->meshes[k] : NULL;
    mesh_reuse u = {g, p, k, from, m};
    const rtl_tree_reuse t = {from && from->bvh.nnodes, from ? from->built_ms : 0.0, from ? from->fresh_cost : 0.0,
                              !tl->spatial, reuse_take, reuse_cost, reuse_drop};
    rtl_reuse_result got = rtl_reuse_mesh(r, g, k, &t, &u);
    return got == RTL_REUSE_TAKEN || (got == RTL_REUSE_BUILD && build_mesh(g, &g->meshes[k], p, m));
}

void rtl_two_level_release(void *impl)
{
    two_level *tl = impl;
    if (!tl)
        return;
    for (uint32_t i = 0; tl->meshes && i < tl->nmeshes; i++)
        free_mesh(&tl->meshes[i]);
    rtl_bvh_free(&tl->top);
    free(tl->top_delta);
    free(tl->items);
    free(tl->tris);
    free(tl->meshes);
    free(tl);
}

/* The top tree's instances enter their mesh's tree, built here when no
 * instance has yet (or kept from the frame before); its root box is the
 * instance's. */
typedef struct top_meshes {
    two_level *tl;
    const rtl_geometry *g;
    const rtl_bvh_params *p;
    const rtl_build_options *opt;
} top_meshes;

static int top_mesh_box(void *ctx, uint32_t mesh, rtl_aabb *box)
{
    const top_meshes *t = ctx;
    mesh_bvh *m = &t->tl->meshes[mesh];
    if (!m->bvh.nnodes && !mesh_tree(t->tl, t->g, mesh, t->p, t->opt->reuse))
        return 0;
    *box = rtl_bvh_node_box(&m->bvh.nodes[0]);
    return 1;
}

/* A top item (accel/top.h) as a leaf slot holds it: an instance with its
 * mesh's tree and transform at hand. */
static top_item top_item_of(const two_level *tl, const rtl_geometry *g, const rtl_item *it)
{
    if (it->kind == RTL_ITEM_TRI)
        return (top_item){NULL, -1, it->inst, it->index, it->id};
    if (it->kind == RTL_ITEM_SPHERE)
        return (top_item){NULL, -1, RTL_NO_INST, it->index, 0};
    const rtl_instance *in = &g->instances[it->index];
    return (top_item){&tl->meshes[in->mesh], in->xform, it->index, in->first - g->meshes[in->mesh].first, 0};
}

static void top_part(const void *ctx, uint32_t item, rtl_aabb box, int axis, const rtl_real *planes, int n,
                     rtl_aabb *out)
{
    const top_parts *tp = ctx;
    const rtl_item *it = &tp->items[item];
    if (it->kind == RTL_ITEM_TRI)
        rtl_tri_chop_boxes(tp->g, it->index, box, axis, planes, n, out);
    else
        rtl_box_chop_boxes(box, axis, planes, n, out);
}

/* The top tree's leaf slots in leaf order, with their triangles' copies. */
static int lay_out_top(two_level *tl, const rtl_geometry *g, const rtl_bvh_params *p, const rtl_item *items)
{
    const uint32_t n = tl->top.nitems;
    if (!(tl->items = rtl_alloc_large((n ? n : 1) * sizeof *tl->items)) ||
        !(tl->tris = rtl_alloc_large((n ? n : 1) * sizeof *tl->tris)))
        return 0;
#pragma omp parallel for num_threads(rtl_bvh_threads(p, n)) schedule(static)
    for (uint32_t k = 0; k < n; k++) {
        tl->items[k] = top_item_of(tl, g, &items[tl->top.items[k]]);
        if (!tl->items[k].m && tl->items[k].inst != RTL_NO_INST)
            tl->tris[k] = g->tris[tl->items[k].index];
    }
    return 1;
}

/* Item k's padded boxes at time 0 and 1 (--motion lerp). */
static void item_ends(const rtl_geometry *g, const two_level *tl, uint32_t k, rtl_aabb *b0, rtl_aabb *b1)
{
    const top_item *it = &tl->items[k];
    if (it->m && it->xform >= 0) {
        const rtl_xform *x = &g->xforms[it->xform];
        rtl_box_ends(x, rtl_xform_box_at0(x, rtl_bvh_node_box(&it->m->bvh.nodes[0])), b0, b1);
    } else if (it->m) {
        *b0 = *b1 = rtl_bvh_node_box(&it->m->bvh.nodes[0]);
    } else if (it->inst != RTL_NO_INST) {
        *b0 = *b1 = rtl_tri_box(g, it->index);
    } else if (g->sphere_xform[it->index] >= 0) {
        const rtl_xform *x = &g->xforms[g->sphere_xform[it->index]];
        rtl_box_ends(x, rtl_sphere_box_at0(&g->spheres[it->index], x), b0, b1);
    } else {
        *b0 = *b1 = rtl_sphere_box(g, it->index);
    }
}

/* Refits node i of the top tree (built over swept boxes, which keep its
 * topology) to its items at time 0, its delta to them at time 1. */
static void refit_ends(const rtl_geometry *g, two_level *tl, uint32_t i, rtl_aabb *b0, rtl_aabb *b1)
{
    rtl_bvh_node *n = &tl->top.nodes[i];
    *b0 = *b1 = rtl_aabb_empty();
    if (n->count) {
        for (uint32_t k = n->left_or_first; k < n->left_or_first + n->count; k++) {
            rtl_aabb a0, a1;
            item_ends(g, tl, k, &a0, &a1);
            *b0 = rtl_aabb_union(*b0, a0), *b1 = rtl_aabb_union(*b1, a1);
        }
    } else {
        for (uint32_t c = 0; c < 2; c++) {
            rtl_aabb a0, a1;
            refit_ends(g, tl, n->left_or_first + c, &a0, &a1);
            *b0 = rtl_aabb_union(*b0, a0), *b1 = rtl_aabb_union(*b1, a1);
        }
    }
    rtl_bvh_node_set_box(n, *b0);
    rtl_bvh_node_set_box(&tl->top_delta[i], (rtl_aabb){v3_sub(b1->lo, b0->lo), v3_sub(b1->hi, b0->hi)});
}

/* --motion lerp: the top level made time-aware, when anything moves. */
static int make_lerp(const rtl_geometry *g, two_level *tl)
{
    if (!rtl_geometry_moving(g) || !tl->top.nnodes)
        return 1;
    if (!(tl->top_delta = rtl_alloc_large(tl->top.nnodes * sizeof *tl->top_delta)))
        return 0;
    rtl_aabb b0, b1;
    refit_ends(g, tl, 0, &b0, &b1);
    return 1;
}

void *rtl_two_level_build(const rtl_geometry *g, const rtl_bvh_params *p, const rtl_build_options *opt)
{
    rtl_levels levels = opt->levels;
    two_level *tl = calloc(1, sizeof *tl);
    uint32_t n = (uint32_t)rtl_top_count(g, levels);
    rtl_aabb *boxes = rtl_alloc_large((n ? n : 1) * sizeof *boxes);
    rtl_item *items = rtl_alloc_large((n ? n : 1) * sizeof *items);
    int ok = tl && boxes && items && (tl->meshes = calloc(g->nmeshes ? g->nmeshes : 1, sizeof *tl->meshes));
    if (tl)
        tl->nmeshes = g->nmeshes, tl->levels = levels, tl->spatial = p->method == RTL_SPLIT_SPATIAL;
    top_meshes meshes = {tl, g, p, opt};
    ok = ok && rtl_top_items(g, levels, p, top_mesh_box, &meshes, items, boxes);
    const top_parts parts = {g, items, boxes};
    rtl_bvh_params tp = *p;
    tp.part = top_part, tp.part_ctx = &parts;
    ok = ok && rtl_bvh_build(&tl->top, boxes, n, &tp) && lay_out_top(tl, g, p, items) &&
         (opt->motion != RTL_MOTION_LERP || make_lerp(g, tl));
    free(boxes);
    free(items);
    if (!ok) {
        rtl_two_level_release(tl);
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory building the BVH");
        return NULL;
    }
    return tl;
}

/* ---- traversal ------------------------------------------------------- */

typedef struct stack_entry {
    uint32_t node;
    rtl_real t;
} stack_entry;

/* Visits the leaves of bvh that the ray may reach nearer than *tmax,
 * nearer child first, calling leaf(ctx, node) for each; leaf returns 1 to
 * stop (any-hit found) and may lower *tmax (closest hit). SLAB(bvh, i, ri,
 * tmin, tmax) is node i's slab test: its box (NODE_SLAB), or its box at
 * the ray's time (LERP_SLAB). The macro keeps one traversal for both
 * trees, both queries and both kinds of box while letting the compiler
 * inline each leaf routine and box test. */
/* One label per use: a function may walk its tree in two ways. */
#define TRAVERSE_CAT_(a, b) a##b
#define TRAVERSE_LABEL_(line) TRAVERSE_CAT_(traverse_done_, line)
#define TRAVERSE_DONE_ TRAVERSE_LABEL_(__LINE__)
#define TRAVERSE(bvh, ri, tmin, tmax, boxes, LEAF, SLAB)                                                       \
    do {                                                                                                     \
        stack_entry stack_[RTL_BVH_MAX_DEPTH];                                                               \
        int sp_ = 0;                                                                                         \
        uint32_t node_ = 0;                                                                                  \
        (boxes)++;                                                                                           \
        if ((bvh)->nnodes == 0 || SLAB(bvh, 0, ri, tmin, *(tmax)) == INFINITY)                          \
            break;                                                                                           \
        for (;;) {                                                                                           \
            const rtl_bvh_node *n_ = &(bvh)->nodes[node_];                                                   \
            if (n_->count) {                                                                                 \
                if (LEAF(n_))                                                                                \
                    break;                                                                                   \
            } else {                                                                                         \
                uint32_t a_ = n_->left_or_first, b_ = a_ + 1;                                                \
                rtl_real ta_ = SLAB(bvh, a_, ri, tmin, *(tmax));                                                \
                rtl_real tb_ = SLAB(bvh, b_, ri, tmin, *(tmax));                                                \
                (boxes) += 2;                                                                                \
                if (tb_ < ta_) {                                                                             \
                    rtl_real tt_ = ta_;                                                                         \
                    ta_ = tb_, tb_ = tt_;                                                                    \
                    a_ = b_, b_ = a_ - 1;                                                                    \
                }                                                                                            \
                if (ta_ != INFINITY) {                                                                       \
                    if (tb_ != INFINITY)                                                                     \
                        stack_[sp_++] = (stack_entry){b_, tb_};                                              \
                    node_ = a_;                                                                              \
                    continue;                                                                                \
                }                                                                                            \
            }                                                                                                \
            /* Pop, skipping subtrees that now lie beyond the closest hit. */                               \
            do {                                                                                             \
                if (sp_ == 0)                                                                                \
                    goto TRAVERSE_DONE_;                                                                              \
                --sp_;                                                                                       \
            } while (stack_[sp_].t > *(tmax));                                                               \
            node_ = stack_[sp_].node;                                                                        \
        }                                                                                                    \
    TRAVERSE_DONE_:;                                                                                                  \
    } while (0)

#define NODE_SLAB(bvh, i, ri, tmin, tmax) rtl_slab((bvh)->nodes[i].lo, (ri), (tmin), (tmax))
/* Expects the query's context as c, whose tl and r it reads. */
#define LERP_SLAB(bvh, i, ri, tmin, tmax) lerp_slab(c->tl, (i), c->r->time, (ri), (tmin), (tmax))

/* --motion lerp: top node i's box at time t, interpolated between its
 * boxes at time 0 (the node's) and 1 (node + delta), as Embree's motion
 * blur BVH does: tight at every time where a swept box covers all. */
static inline rtl_real lerp_slab(const struct two_level *tl, uint32_t i, rtl_real t, const rtl_ray_inv *ri,
                                 rtl_real tmin, rtl_real tmax)
{
    const rtl_bvh_node *n = &tl->top.nodes[i], *d = &tl->top_delta[i];
    const rtl_real b[8] = {n->lo[0] + t * d->lo[0], n->lo[1] + t * d->lo[1], n->lo[2] + t * d->lo[2], 0,
                           n->hi[0] + t * d->hi[0], n->hi[1] + t * d->hi[1], n->hi[2] + t * d->hi[2], 0};
    return rtl_slab(b, ri, tmin, tmax);
}

/* A mesh walked for one instance: the ray in the mesh's space (with its
 * slab form), and what turns a stored index into the instance's id. */
typedef struct walk {
    const mesh_bvh *m;
    const rtl_ray *r;
    const rtl_query *q;
    const rtl_ray_inv *ri;
    uint32_t id_delta, inst;
} walk;

/* The ray carried into an instance's space, and its slab form. */
typedef struct local_ray {
    rtl_local l;
    rtl_ray_inv ri;
} local_ray;

/* The world ray (r, ri, q) walks an instance without a transform as it
 * is; otherwise the carried ray is made in lr. */
static inline walk walk_make(const rtl_geometry *g, const top_item *it, const rtl_ray *r, const rtl_ray_inv *ri,
                             const rtl_query *q, local_ray *lr)
{
    if (it->xform >= 0) {
        rtl_instance_space(g, it->xform, &r, &q, &lr->l);
        lr->ri = rtl_ray_inv_make(r);
        ri = &lr->ri;
    }
    return (walk){it->m, r, q, ri, it->index, it->inst};
}

typedef struct closest_ctx {
    const rtl_geometry *g;
    const two_level *tl;
    const rtl_ray *r; /* world space */
    rtl_ray_inv ri;
    const rtl_query *q;
    rtl_hit *hit;
    int found;
    rtl_real tmax; /* the closest hit so far, or q->tmax */
    uint64_t boxes, prims;
} closest_ctx;

static inline void keep(closest_ctx *c, rtl_real t, rtl_real u, rtl_real v, uint32_t prim, uint32_t inst)
{
    if (rtl_hit_better(t, prim, c->found, c->hit)) {
        *c->hit = (rtl_hit){t, u, v, prim, inst};
        c->found = 1;
        c->tmax = t;
    }
}

/* The leaf loops take the triangle test as a constant (wt), branched on
 * once per leaf, so that each loop compiles without the choice. The walk's
 * fields are read into locals first: a store into the hit could otherwise
 * alias them and reload them for every triangle. */
static inline void leaf_closest(closest_ctx *c, const walk *w, const rtl_bvh_node *n, const int wt)
{
    const rtl_tri_geom *tris = w->m->tris;
    const uint32_t *prims = w->m->prims, delta = w->id_delta, inst = w->inst;
    const rtl_ray *r = w->r;
    const rtl_query *q = w->q;
    for (uint32_t i = n->left_or_first; i < n->left_or_first + n->count; i++) {
        rtl_real t, u, v;
        rtl_real tmax = c->found ? rtl_next_up(c->tmax) : c->tmax;
        if (rtl_prim_tri(c->g, &tris[i], prims[i], r, q, tmax, wt, &t, &u, &v))
            keep(c, t, u, v, prims[i] + delta, inst);
    }
    c->prims += n->count;
}

static inline void mesh_leaf_closest(closest_ctx *c, const walk *w, const rtl_bvh_node *n)
{
    if (w->q->watertight)
        leaf_closest(c, w, n, 1);
    else
        leaf_closest(c, w, n, 0);
}

static void mesh_closest(closest_ctx *c, const walk *w)
{
    const rtl_ray_inv *ri = w->ri;
#define MESH_LEAF(node) (mesh_leaf_closest(c, w, (node)), 0)
    TRAVERSE(&w->m->bvh, ri, w->q->tmin, &c->tmax, c->boxes, MESH_LEAF, NODE_SLAB);
#undef MESH_LEAF
}

/* As leaf_closest, for the top tree's mixed items. */
static inline void top_items_closest(closest_ctx *c, const rtl_bvh_node *n, const int wt)
{
    const rtl_geometry *g = c->g;
    const rtl_query *q = c->q;
    const rtl_ray *r = c->r;
    for (uint32_t i = n->left_or_first; i < n->left_or_first + n->count; i++) {
        const top_item *it = &c->tl->items[i];
        c->prims += !it->m;
        if (it->m) {
            local_ray lr;
            walk w = walk_make(g, it, r, &c->ri, q, &lr);
            mesh_closest(c, &w);
        } else if (it->inst != RTL_NO_INST) {
            rtl_real t, u, v, tmax = c->found ? rtl_next_up(c->tmax) : c->tmax;
            if (rtl_prim_tri(g, &c->tl->tris[i], it->index, r, q, tmax, wt, &t, &u, &v))
                keep(c, t, u, v, it->id, it->inst);
        } else if (rtl_sphere_closest(g, it->index, r, q, c->found, c->hit)) {
            c->found = 1, c->tmax = c->hit->t;
        }
    }
}

static int top_leaf_closest(closest_ctx *c, const rtl_bvh_node *n)
{
    if (c->q->watertight)
        top_items_closest(c, n, 1);
    else
        top_items_closest(c, n, 0);
    return 0;
}

int rtl_two_level_closest(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q,
                          rtl_hit *hit)
{
    closest_ctx cc = {g, impl, r, rtl_ray_inv_make(r), q, hit, 0, q->tmax, 0, 0}, *c = &cc;
#define TOP_LEAF(node) top_leaf_closest(c, (node))
    if (c->tl->top_delta)
        TRAVERSE(&c->tl->top, &c->ri, q->tmin, &c->tmax, c->boxes, TOP_LEAF, LERP_SLAB);
    else
        TRAVERSE(&c->tl->top, &c->ri, q->tmin, &c->tmax, c->boxes, TOP_LEAF, NODE_SLAB);
#undef TOP_LEAF
    RTL_COUNT(q->counters, box_tests, c->boxes);
    RTL_COUNT(q->counters, prim_tests, c->prims);
    return c->found;
}

typedef struct any_ctx {
    const rtl_geometry *g;
    const two_level *tl;
    const rtl_ray *r;
    rtl_ray_inv ri;
    const rtl_query *q;
    rtl_real tmax;
    uint64_t boxes, prims;
} any_ctx;

static inline int leaf_any(any_ctx *c, const walk *w, const rtl_bvh_node *n, const int wt)
{
    const rtl_tri_geom *tris = w->m->tris;
    const uint32_t *prims = w->m->prims;
    const rtl_ray *r = w->r;
    const rtl_query *q = w->q;
    for (uint32_t i = n->left_or_first; i < n->left_or_first + n->count; i++) {
        rtl_real t, u, v;
        c->prims++;
        if (rtl_prim_tri(c->g, &tris[i], prims[i], r, q, c->tmax, wt, &t, &u, &v))
            return 1;
    }
    return 0;
}

static inline int mesh_leaf_any(any_ctx *c, const walk *w, const rtl_bvh_node *n)
{
    return w->q->watertight ? leaf_any(c, w, n, 1) : leaf_any(c, w, n, 0);
}

static int mesh_any(any_ctx *c, const walk *w)
{
    int hit = 0;
    const rtl_ray_inv *ri = w->ri;
#define MESH_LEAF(node) (hit = mesh_leaf_any(c, w, (node)))
    TRAVERSE(&w->m->bvh, ri, w->q->tmin, &c->tmax, c->boxes, MESH_LEAF, NODE_SLAB);
#undef MESH_LEAF
    return hit;
}

static inline int top_items_any(any_ctx *c, const rtl_bvh_node *n, const int wt)
{
    const rtl_geometry *g = c->g;
    const rtl_query *q = c->q;
    const rtl_ray *r = c->r;
    for (uint32_t i = n->left_or_first; i < n->left_or_first + n->count; i++) {
        const top_item *it = &c->tl->items[i];
        int hit;
        if (it->m) {
            local_ray lr;
            walk w = walk_make(g, it, r, &c->ri, q, &lr);
            hit = mesh_any(c, &w);
        } else {
            rtl_real t, u, v;
            c->prims++;
            hit = it->inst == RTL_NO_INST ? rtl_sphere_any(g, it->index, r, q)
                                          : rtl_prim_tri(g, &c->tl->tris[i], it->index, r, q, c->tmax, wt, &t, &u, &v);
        }
        if (hit)
            return 1;
    }
    return 0;
}

static int top_leaf_any(any_ctx *c, const rtl_bvh_node *n)
{
    return c->q->watertight ? top_items_any(c, n, 1) : top_items_any(c, n, 0);
}

int rtl_two_level_any(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q)
{
    any_ctx cc = {g, impl, r, rtl_ray_inv_make(r), q, q->tmax, 0, 0}, *c = &cc;
    int hit = 0;
#define TOP_LEAF(node) (hit = top_leaf_any(c, (node)))
    if (c->tl->top_delta)
        TRAVERSE(&c->tl->top, &c->ri, q->tmin, &c->tmax, c->boxes, TOP_LEAF, LERP_SLAB);
    else
        TRAVERSE(&c->tl->top, &c->ri, q->tmin, &c->tmax, c->boxes, TOP_LEAF, NODE_SLAB);
#undef TOP_LEAF
    RTL_COUNT(q->counters, box_tests, c->boxes);
    RTL_COUNT(q->counters, prim_tests, c->prims);
    return hit;
}

/* ---- statistics ------------------------------------------------------- */

void rtl_two_level_stats(const void *impl, const rtl_geometry *g, rtl_accel_stats *out)
{
    const two_level *tl = impl;
    *out = (rtl_accel_stats){0};
    if (!tl->top.nnodes)
        return;
    double root = rtl_aabb_half_area(rtl_bvh_node_box(&tl->top.nodes[0]));
    /* Top leaves count each item as one (for an instance: the test of its
     * mesh's root box). Each mesh tree's cost is added once per instance
     * that walks it, scaled from its own root to the instance's world box
     * relative to the top root, so the cost is that of the whole two-level
     * structure; its nodes and bytes count once, however many instances
     * share it. */
    rtl_bvh_add_stats(&tl->top, root, out);
    out->bytes += tl->top.nitems * (double)(sizeof *tl->items + sizeof *tl->tris);
    uint32_t deepest = 0;
    double refs = tl->top.nitems, items = (double)rtl_top_count(g, tl->levels);
    for (uint32_t i = 0; i < g->ninstances; i++) {
        const rtl_instance *in = &g->instances[i];
        const mesh_bvh *m = &tl->meshes[in->mesh];
        if (rtl_top_holds_triangles(g, i, tl->levels) || !m->bvh.nnodes)
            continue;
        rtl_accel_stats sub = {0};
        double own = rtl_aabb_half_area(rtl_bvh_node_box(&m->bvh.nodes[0]));
        rtl_aabb world = rtl_instance_box(g, in, rtl_bvh_node_box(&m->bvh.nodes[0]));
        rtl_bvh_add_stats(&m->bvh, own, &sub);
        out->sah_cost += (root > 0 ? rtl_aabb_half_area(world) / root : 1.0) * sub.sah_cost;
        deepest = m->bvh.depth > deepest ? m->bvh.depth : deepest;
    }
    for (uint32_t k = 0; k < tl->nmeshes; k++) {
        const mesh_bvh *m = &tl->meshes[k];
        if (!m->bvh.nnodes)
            continue;
        rtl_accel_stats sub = {0};
        rtl_bvh_add_stats(&m->bvh, 1.0, &sub);
        out->nodes += sub.nodes;
        out->leaves += sub.leaves;
        out->mean_leaf_prims += sub.mean_leaf_prims;
        out->max_leaf_prims = sub.max_leaf_prims > out->max_leaf_prims ? sub.max_leaf_prims : out->max_leaf_prims;
        out->bytes += sub.bytes + m->bvh.nitems * (double)(sizeof *m->tris + sizeof *m->prims);
        refs += m->bvh.nitems, items += g->meshes[k].count;
    }
    if (tl->spatial)
        out->refs_per_prim = items > 0 ? refs / items : 0;
    out->max_depth = tl->top.depth + deepest;
    out->mean_leaf_prims = out->leaves ? out->mean_leaf_prims / out->leaves : 0;
}
