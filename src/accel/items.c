#include "accel/items.h"

#include <stdlib.h>

#include "accel/bounds.h"
#include "util/alloc.h"

static int alloc_items(uint64_t n, rtl_item **items, rtl_aabb **boxes)
{
    *items = malloc((n ? n : 1) * sizeof **items);
    *boxes = rtl_alloc_large((n ? n : 1) * sizeof **boxes);
    return *items && *boxes;
}

int rtl_world_items(const rtl_geometry *g, uint8_t *needs_mesh, rtl_item **items, rtl_aabb **boxes, uint32_t *n)
{
    uint64_t count = g->nspheres;
    for (uint32_t i = 0; i < g->ninstances; i++)
        count += g->instances[i].xform < 0 ? g->meshes[g->instances[i].mesh].count : 1;
    if (!alloc_items(count, items, boxes))
        return 0;
    uint32_t k = 0;
    for (uint32_t i = 0; i < g->ninstances; i++) {
        const rtl_instance *in = &g->instances[i];
        const rtl_mesh *m = &g->meshes[in->mesh];
        if (in->xform >= 0) {
            needs_mesh[in->mesh] = 1;
            (*boxes)[k] = rtl_instance_box(g, in, rtl_mesh_box(g, m));
            (*items)[k++] = (rtl_item){RTL_ITEM_INSTANCE, i, 0, 0};
            continue;
        }
        for (uint32_t t = 0; t < m->count; t++) {
            (*boxes)[k] = rtl_tri_box(g, m->first + t);
            (*items)[k++] = (rtl_item){RTL_ITEM_TRI, m->first + t, in->first + t, i};
        }
    }
    for (uint32_t s = 0; s < g->nspheres; s++) {
        (*boxes)[k] = rtl_sphere_box(g, s);
        (*items)[k++] = (rtl_item){RTL_ITEM_SPHERE, s, 0, 0};
    }
    *n = k;
    return 1;
}

int rtl_mesh_items(const rtl_geometry *g, const rtl_mesh *m, rtl_item **items, rtl_aabb **boxes)
{
    if (!alloc_items(m->count, items, boxes))
        return 0;
    for (uint32_t t = 0; t < m->count; t++) {
        (*boxes)[t] = rtl_tri_box(g, m->first + t);
        (*items)[t] = (rtl_item){RTL_ITEM_TRI, m->first + t, t, RTL_NO_INST};
    }
    return 1;
}
