#include "accel/two_level.h"

#include <stdlib.h>
#include <string.h>

#include "accel/bounds.h"
#include "accel/prim.h"
#include "util/alloc.h"
#include "util/error.h"

/* A mesh's BVH with its triangles copied in leaf order, so that a leaf's
 * triangles are adjacent in memory. */
typedef struct mesh_bvh {
    rtl_bvh bvh;
    rtl_tri_geom *tris;
    uint32_t *prims; /* scene-wide id of each copied triangle */
} mesh_bvh;

typedef struct two_level {
    rtl_bvh top;
    uint32_t *objects; /* top item -> object index */
    mesh_bvh *meshes;  /* per object index; empty for non-meshes */
} two_level;

static int build_mesh(const struct rtl_scene *s, const rtl_object *o, const rtl_bvh_params *p, mesh_bvh *m)
{
    rtl_aabb *boxes = rtl_alloc_large(o->count * sizeof *boxes);
    if (!boxes)
        return 0;
    for (uint32_t k = 0; k < o->count; k++)
        boxes[k] = rtl_prim_box(s, o->first + k);
    int ok = rtl_bvh_build(&m->bvh, boxes, o->count, p);
    free(boxes);
    if (!ok || !(m->tris = rtl_alloc_large(o->count * sizeof *m->tris)) ||
        !(m->prims = rtl_alloc_large(o->count * sizeof *m->prims)))
        return 0;
    for (uint32_t k = 0; k < o->count; k++) {
        m->prims[k] = o->first + m->bvh.items[k];
        m->tris[k] = s->tris[m->prims[k]];
    }
    return 1;
}

void rtl_two_level_release(void *impl)
{
    two_level *tl = impl;
    if (!tl)
        return;
    if (tl->meshes)
        for (uint32_t o = 0; o < tl->top.nitems; o++) {
            mesh_bvh *m = &tl->meshes[tl->objects[o]];
            rtl_bvh_free(&m->bvh);
            free(m->tris);
            free(m->prims);
        }
    rtl_bvh_free(&tl->top);
    free(tl->objects);
    free(tl->meshes);
    free(tl);
}

void *rtl_two_level_build(const struct rtl_scene *s, const rtl_bvh_params *p)
{
    two_level *tl = calloc(1, sizeof *tl);
    uint32_t n = 0;
    for (uint32_t o = 0; o < s->nobjects; o++)
        n += s->objects[o].kind != RTL_OBJ_PLANE && s->objects[o].count > 0;
    rtl_aabb *boxes = malloc((n ? n : 1) * sizeof *boxes);
    int ok = tl && boxes && (tl->objects = malloc((n ? n : 1) * sizeof *tl->objects)) &&
             (tl->meshes = calloc(s->nobjects ? s->nobjects : 1, sizeof *tl->meshes));
    uint32_t k = 0;
    for (uint32_t o = 0; ok && o < s->nobjects; o++) {
        const rtl_object *obj = &s->objects[o];
        if (obj->kind == RTL_OBJ_PLANE || obj->count == 0)
            continue;
        tl->objects[k] = o;
        tl->top.nitems = k + 1; /* so that release frees what was built */
        if (obj->kind == RTL_OBJ_MESH) {
            ok = build_mesh(s, obj, p, &tl->meshes[o]);
            boxes[k] = ok ? rtl_bvh_node_box(&tl->meshes[o].bvh.nodes[0]) : rtl_aabb_empty();
        } else {
            boxes[k] = rtl_object_box(s, obj);
        }
        k++;
    }
    uint32_t *objects = tl ? tl->objects : NULL;
    /* The top tree reorders its items; keep the object table in its order. */
    if (ok && (ok = rtl_bvh_build(&tl->top, boxes, n, p)) && n) {
        uint32_t *sorted = malloc(n * sizeof *sorted);
        if ((ok = sorted != NULL)) {
            for (uint32_t i = 0; i < n; i++)
                sorted[i] = objects[tl->top.items[i]];
            free(objects);
            tl->objects = sorted;
        }
    } else if (tl) {
        tl->top.nitems = k;
    }
    free(boxes);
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
    float t;
} stack_entry;

/* Visits the leaves of bvh that the ray may reach nearer than *tmax,
 * nearer child first, calling leaf(ctx, node) for each; leaf returns 1 to
 * stop (any-hit found) and may lower *tmax (closest hit). The macro keeps
 * one traversal for both trees and both queries while letting the compiler
 * inline each leaf routine. */
#define TRAVERSE(bvh, ri, tmin, tmax, boxes, LEAF)                                                           \
    do {                                                                                                     \
        stack_entry stack_[RTL_BVH_MAX_DEPTH];                                                               \
        int sp_ = 0;                                                                                         \
        uint32_t node_ = 0;                                                                                  \
        (boxes)++;                                                                                           \
        if ((bvh)->nnodes == 0 || rtl_slab((bvh)->nodes[0].lo, (ri), (tmin), *(tmax)) == INFINITY)           \
            break;                                                                                           \
        for (;;) {                                                                                           \
            const rtl_bvh_node *n_ = &(bvh)->nodes[node_];                                                   \
            if (n_->count) {                                                                                 \
                if (LEAF(n_))                                                                                \
                    break;                                                                                   \
            } else {                                                                                         \
                uint32_t a_ = n_->left_or_first, b_ = a_ + 1;                                                \
                float ta_ = rtl_slab((bvh)->nodes[a_].lo, (ri), (tmin), *(tmax));                            \
                float tb_ = rtl_slab((bvh)->nodes[b_].lo, (ri), (tmin), *(tmax));                            \
                (boxes) += 2;                                                                                \
                if (tb_ < ta_) {                                                                             \
                    float tt_ = ta_;                                                                         \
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
                    goto done_;                                                                              \
                --sp_;                                                                                       \
            } while (stack_[sp_].t > *(tmax));                                                               \
            node_ = stack_[sp_].node;                                                                        \
        }                                                                                                    \
    done_:;                                                                                                  \
    } while (0)

typedef struct closest_ctx {
    const struct rtl_scene *s;
    const two_level *tl;
    const rtl_ray *r;
    rtl_ray_inv ri;
    const rtl_query *q;
    rtl_hit *hit;
    int found;
    float tmax; /* the closest hit so far, or q->tmax */
    uint64_t boxes, prims;
} closest_ctx;

static inline void keep(closest_ctx *c, float t, float u, float v, uint32_t prim)
{
    if (rtl_hit_better(t, prim, c->found, c->hit)) {
        *c->hit = (rtl_hit){t, u, v, prim};
        c->found = 1;
        c->tmax = t;
    }
}

/* The leaf loops take the triangle test as a constant (wt), branched on
 * once per leaf, so that each loop compiles without the choice. */
static inline void leaf_closest(closest_ctx *c, const mesh_bvh *m, const rtl_bvh_node *n, const int wt)
{
    for (uint32_t i = n->left_or_first; i < n->left_or_first + n->count; i++) {
        float t, u, v;
        float tmax = c->found ? rtl_next_up(c->tmax) : c->tmax;
        if (rtl_prim_tri(c->s, &m->tris[i], m->prims[i], c->r, c->q, tmax, wt, &t, &u, &v))
            keep(c, t, u, v, m->prims[i]);
    }
    c->prims += n->count;
}

static inline void mesh_leaf_closest(closest_ctx *c, const mesh_bvh *m, const rtl_bvh_node *n)
{
    if (c->q->watertight)
        leaf_closest(c, m, n, 1);
    else
        leaf_closest(c, m, n, 0);
}

static void mesh_closest(closest_ctx *c, const mesh_bvh *m)
{
#define MESH_LEAF(node) (mesh_leaf_closest(c, m, (node)), 0)
    TRAVERSE(&m->bvh, &c->ri, c->q->tmin, &c->tmax, c->boxes, MESH_LEAF);
#undef MESH_LEAF
}

static int top_leaf_closest(closest_ctx *c, const rtl_bvh_node *n)
{
    for (uint32_t i = n->left_or_first; i < n->left_or_first + n->count; i++) {
        uint32_t o = c->tl->objects[i];
        const rtl_object *obj = &c->s->objects[o];
        if (obj->kind == RTL_OBJ_MESH) {
            mesh_closest(c, &c->tl->meshes[o]);
        } else {
            if (rtl_prim_closest(c->s, rtl_object_prim(c->s, obj, 0), c->r, c->q, c->found, c->hit)) {
                c->found = 1;
                c->tmax = c->hit->t;
            }
            c->prims++;
        }
    }
    return 0;
}

int rtl_two_level_closest(const void *impl, const struct rtl_scene *s, const rtl_ray *r, const rtl_query *q,
                          rtl_hit *hit)
{
    closest_ctx c = {s, impl, r, rtl_ray_inv_make(r), q, hit, 0, q->tmax, 0, 0};
#define TOP_LEAF(node) top_leaf_closest(&c, (node))
    TRAVERSE(&c.tl->top, &c.ri, q->tmin, &c.tmax, c.boxes, TOP_LEAF);
#undef TOP_LEAF
    RTL_COUNT(q->counters, box_tests, c.boxes);
    RTL_COUNT(q->counters, prim_tests, c.prims);
    return c.found;
}

typedef struct any_ctx {
    const struct rtl_scene *s;
    const two_level *tl;
    const rtl_ray *r;
    rtl_ray_inv ri;
    const rtl_query *q;
    float tmax;
    uint64_t boxes, prims;
} any_ctx;

static inline int leaf_any(any_ctx *c, const mesh_bvh *m, const rtl_bvh_node *n, const int wt)
{
    for (uint32_t i = n->left_or_first; i < n->left_or_first + n->count; i++) {
        float t, u, v;
        c->prims++;
        if (rtl_prim_tri(c->s, &m->tris[i], m->prims[i], c->r, c->q, c->tmax, wt, &t, &u, &v))
            return 1;
    }
    return 0;
}

static inline int mesh_leaf_any(any_ctx *c, const mesh_bvh *m, const rtl_bvh_node *n)
{
    return c->q->watertight ? leaf_any(c, m, n, 1) : leaf_any(c, m, n, 0);
}

static int mesh_any(any_ctx *c, const mesh_bvh *m)
{
    int hit = 0;
#define MESH_LEAF(node) (hit = mesh_leaf_any(c, m, (node)))
    TRAVERSE(&m->bvh, &c->ri, c->q->tmin, &c->tmax, c->boxes, MESH_LEAF);
#undef MESH_LEAF
    return hit;
}

static int top_leaf_any(any_ctx *c, const rtl_bvh_node *n)
{
    for (uint32_t i = n->left_or_first; i < n->left_or_first + n->count; i++) {
        uint32_t o = c->tl->objects[i];
        const rtl_object *obj = &c->s->objects[o];
        if (obj->kind == RTL_OBJ_MESH ? mesh_any(c, &c->tl->meshes[o])
                                      : (c->prims++, rtl_prim_any(c->s, rtl_object_prim(c->s, obj, 0), c->r, c->q)))
            return 1;
    }
    return 0;
}

int rtl_two_level_any(const void *impl, const struct rtl_scene *s, const rtl_ray *r, const rtl_query *q)
{
    any_ctx c = {s, impl, r, rtl_ray_inv_make(r), q, q->tmax, 0, 0};
    int hit = 0;
#define TOP_LEAF(node) (hit = top_leaf_any(&c, (node)))
    TRAVERSE(&c.tl->top, &c.ri, q->tmin, &c.tmax, c.boxes, TOP_LEAF);
#undef TOP_LEAF
    RTL_COUNT(q->counters, box_tests, c.boxes);
    RTL_COUNT(q->counters, prim_tests, c.prims);
    return hit;
}

/* ---- statistics ------------------------------------------------------- */

void rtl_two_level_stats(const void *impl, const struct rtl_scene *s, rtl_accel_stats *out)
{
    const two_level *tl = impl;
    *out = (rtl_accel_stats){0};
    if (!tl->top.nnodes)
        return;
    double root = rtl_aabb_half_area(rtl_bvh_node_box(&tl->top.nodes[0]));
    /* Top leaves count each object as one item (for a mesh: the test of its
     * root box); each mesh's own tree is added on top, relative to the
     * same root, so the cost is that of the whole two-level structure. */
    rtl_bvh_add_stats(&tl->top, root, out);
    uint32_t top_depth = tl->top.depth, deepest = 0;
    for (uint32_t i = 0; i < tl->top.nitems; i++) {
        uint32_t o = tl->objects[i];
        if (s->objects[o].kind != RTL_OBJ_MESH)
            continue;
        const mesh_bvh *m = &tl->meshes[o];
        rtl_bvh_add_stats(&m->bvh, root, out);
        if (m->bvh.depth > deepest)
            deepest = m->bvh.depth;
        out->bytes += m->bvh.nitems * (double)(sizeof *m->tris + sizeof *m->prims);
    }
    out->max_depth = top_depth + deepest;
    out->bytes += tl->top.nitems * (double)sizeof *tl->objects;
    out->mean_leaf_prims = out->leaves ? out->mean_leaf_prims / out->leaves : 0;
}
