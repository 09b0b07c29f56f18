#include "accel/top.h"

#include "accel/bounds.h"

int rtl_top_holds_triangles(const rtl_geometry *g, uint32_t i, rtl_levels levels)
{
    const rtl_instance *in = &g->instances[i];
    return in->xform < 0 && (levels != RTL_LEVELS_2 || g->meshes[in->mesh].loose);
}

uint64_t rtl_top_count(const rtl_geometry *g, rtl_levels levels)
{
    uint64_t n = g->nspheres;
    for (uint32_t i = 0; i < g->ninstances; i++)
        n += rtl_top_holds_triangles(g, i, levels) ? g->meshes[g->instances[i].mesh].count : 1;
    return n;
}

int rtl_top_each(const rtl_geometry *g, rtl_levels levels, rtl_top_fn fn, void *ctx)
{
    for (uint32_t i = 0; i < g->ninstances; i++)
        if (!fn(ctx, rtl_top_holds_triangles(g, i, levels) ? RTL_TOP_TRIANGLES : RTL_TOP_INSTANCE, i))
            return 0;
    for (uint32_t i = 0; i < g->nspheres; i++)
        if (!fn(ctx, RTL_TOP_SPHERE, i))
            return 0;
    return 1;
}

/* What rtl_top_items fills, entry by entry. */
typedef struct top_fill {
    const rtl_geometry *g;
    const rtl_bvh_params *p;
    rtl_top_mesh_box_fn mesh_box;
    void *ctx;
    rtl_item *items;
    rtl_aabb *boxes;
    uint32_t n;
} top_fill;

static int fill(void *ctx, rtl_top_kind kind, uint32_t i)
{
    top_fill *f = ctx;
    const rtl_geometry *g = f->g;
    if (kind == RTL_TOP_SPHERE) {
        f->items[f->n] = (rtl_item){RTL_ITEM_SPHERE, i, 0, 0};
        f->boxes[f->n++] = rtl_sphere_box(g, i);
        return 1;
    }
    const rtl_instance *in = &g->instances[i];
    const rtl_mesh *m = &g->meshes[in->mesh];
    if (kind == RTL_TOP_INSTANCE) {
        rtl_aabb box;
        if (!f->mesh_box(f->ctx, in->mesh, &box))
            return 0;
        f->items[f->n] = (rtl_item){RTL_ITEM_INSTANCE, i, 0, in->mesh};
        f->boxes[f->n++] = rtl_instance_box(g, in, box);
        return 1;
    }
    rtl_item *items = f->items + f->n;
    rtl_aabb *boxes = f->boxes + f->n;
#pragma omp parallel for num_threads(f->p ? rtl_bvh_threads(f->p, m->count) : 1) schedule(static)
    for (uint32_t k = 0; k < m->count; k++) {
        items[k] = (rtl_item){RTL_ITEM_TRI, m->first + k, in->first + k, i};
        boxes[k] = rtl_tri_box(g, m->first + k);
    }
    f->n += m->count;
    return 1;
}

int rtl_top_items(const rtl_geometry *g, rtl_levels levels, const rtl_bvh_params *p, rtl_top_mesh_box_fn mesh_box,
                  void *ctx, rtl_item *items, rtl_aabb *boxes)
{
    top_fill f = {g, p, mesh_box, ctx, items, boxes, 0};
    return rtl_top_each(g, levels, fill, &f);
}
