#include "accel/top.h"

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
