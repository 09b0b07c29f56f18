#include "accel/reuse.h"

#include <string.h>

void *rtl_reuse_prev(const rtl_reuse *r) { return r && r->prev ? r->prev->impl : NULL; }

/* The stored triangles in Moller-Trumbore form are what a mesh's tree is
 * built from (its boxes, rtl_tri_box, and its leaves' copies), with the
 * scene's epsilon that pads the boxes: equal, the fresh tree would be the
 * kept one, node for node. */
rtl_mesh_change rtl_reuse_compare(const rtl_reuse *r, const rtl_geometry *g, uint32_t k, int has_tree)
{
    const rtl_geometry *old = rtl_reuse_prev(r) ? r->prev->geom : NULL;
    if (!old || !has_tree || k >= old->nmeshes || old->isect_eps != g->isect_eps)
        return RTL_MESH_NEW;
    const rtl_mesh *a = &g->meshes[k], *b = &old->meshes[k];
    if (a->count != b->count || a->loose != b->loose)
        return RTL_MESH_NEW;
    if (!a->count || !memcmp(&g->tris[a->first], &old->tris[b->first], a->count * sizeof *g->tris))
        return RTL_MESH_SAME;
    return RTL_MESH_MOVED;
}

int rtl_reuse_refit_holds(rtl_reuse *r, double cost, double fresh)
{
    double ratio = fresh > 0 ? cost / fresh : 1.0;
    if (ratio > r->worst_refit)
        r->worst_refit = ratio;
    return r->policy == RTL_REBUILD_REFIT && ratio <= r->refit_limit;
}
