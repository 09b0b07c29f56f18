#include "accel/items.h"

#include <stdlib.h>

#include "accel/bounds.h"
#include "accel/top.h"
#include "util/alloc.h"
#include "util/error.h"

static int alloc_items(uint64_t n, rtl_item **items, rtl_aabb **boxes)
{
    *items = malloc((n ? n : 1) * sizeof **items);
    *boxes = rtl_alloc_large((n ? n : 1) * sizeof **boxes);
    return *items && *boxes;
}

/* An instance's mesh gets a structure of its own (noted in needs_mesh),
 * and its box for now is its triangles'. */
typedef struct mesh_need {
    const rtl_geometry *g;
    uint8_t *needs_mesh;
} mesh_need;

static int need_mesh(void *ctx, uint32_t mesh, rtl_aabb *box)
{
    const mesh_need *n = ctx;
    n->needs_mesh[mesh] = 1;
    *box = rtl_mesh_box(n->g, &n->g->meshes[mesh]);
    return 1;
}

/* The world's items and boxes, and needs_mesh[m] set for each mesh that an
 * instance under a transform draws: every untransformed instance's
 * triangles are the world's own (levels 1: these structures have no tree
 * per mesh to put them in). */
static int world_items(const rtl_geometry *g, uint8_t *needs_mesh, rtl_item **items, rtl_aabb **boxes, uint32_t *n)
{
    uint64_t count = rtl_top_count(g, RTL_LEVELS_1);
    if (!alloc_items(count, items, boxes))
        return 0;
    mesh_need need = {g, needs_mesh};
    rtl_top_items(g, RTL_LEVELS_1, NULL, need_mesh, &need, *items, *boxes);
    *n = (uint32_t)count;
    return 1;
}

static int mesh_items(const rtl_geometry *g, const rtl_mesh *m, rtl_item **items, rtl_aabb **boxes)
{
    if (!alloc_items(m->count, items, boxes))
        return 0;
    for (uint32_t t = 0; t < m->count; t++) {
        (*boxes)[t] = rtl_tri_box(g, m->first + t);
        (*items)[t] = (rtl_item){RTL_ITEM_TRI, m->first + t, t, RTL_NO_INST};
    }
    return 1;
}

/* Hands items to build (which takes them) when they were gathered, else
 * frees them; frees the boxes either way. */
static int hand_over(int gathered, rtl_space_build_fn build, void *ctx, int32_t mesh, rtl_item *items, rtl_aabb *boxes,
                     uint32_t n)
{
    int ok = gathered ? build(ctx, mesh, items, boxes, n) : (free(items), 0);
    free(boxes);
    return ok;
}

int rtl_build_spaces(const rtl_geometry *g, rtl_space_build_fn build, void *ctx)
{
    uint8_t *needs = calloc(g->nmeshes ? g->nmeshes : 1, 1);
    rtl_item *items = NULL;
    rtl_aabb *boxes = NULL;
    uint32_t n = 0;
    int ok = needs != NULL;
    if (ok) {
        int gathered = world_items(g, needs, &items, &boxes, &n); /* before items is read */
        ok = hand_over(gathered, build, ctx, -1, items, boxes, n);
    }
    for (uint32_t m = 0; ok && m < g->nmeshes; m++)
        if (needs[m]) {
            items = NULL, boxes = NULL;
            int gathered = mesh_items(g, &g->meshes[m], &items, &boxes);
            ok = hand_over(gathered, build, ctx, (int32_t)m, items, boxes, g->meshes[m].count);
        }
    free(needs);
    if (!ok && rtl_get_error() == RTL_ERROR_NONE)
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory building the structure");
    return ok;
}
