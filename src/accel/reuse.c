#include "accel/reuse.h"

#include <string.h>

#include "util/timer.h"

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

rtl_reuse_result rtl_reuse_mesh(rtl_reuse *r, const rtl_geometry *g, uint32_t k, const rtl_tree_reuse *t, void *ctx)
{
    rtl_mesh_change change = rtl_reuse_compare(r, g, k, t->has_prev);
    if (change == RTL_MESH_SAME) {
        r->kept++, r->saved_ms += t->prev_built_ms;
        return t->take(ctx, 0) ? RTL_REUSE_TAKEN : RTL_REUSE_FAILED;
    }
    if (change == RTL_MESH_MOVED && r->policy == RTL_REBUILD_REFIT && t->can_refit) {
        double t0 = rtl_now_ms();
        if (!t->take(ctx, 1))
            return RTL_REUSE_FAILED;
        if (rtl_reuse_refit_holds(r, t->cost(ctx), t->prev_fresh_cost)) {
            r->refitted++, r->saved_ms += t->prev_built_ms - (rtl_now_ms() - t0);
            return RTL_REUSE_TAKEN;
        }
        t->drop(ctx);
    }
    if (r)
        r->rebuilt++;
    return RTL_REUSE_BUILD;
}

int rtl_reuse_refit_holds(rtl_reuse *r, double cost, double fresh)
{
    double ratio = fresh > 0 ? cost / fresh : 1.0;
    if (ratio > r->worst_refit)
        r->worst_refit = ratio;
    return r->policy == RTL_REBUILD_REFIT && ratio <= r->refit_limit;
}
