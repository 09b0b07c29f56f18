#include "accel/prim.h"

int rtl_prim_tri_watertight(const rtl_geometry *g, uint32_t t, const rtl_ray *r, const rtl_query *q, rtl_real tmax,
                            rtl_real *t_out, rtl_real *u, rtl_real *v)
{
    const uint32_t *vi = g->tri_info[t].vi;
    return rtl_tri_intersect_watertight(g->vertices[vi[0]], g->vertices[vi[1]], g->vertices[vi[2]], r, &q->shear,
                                        q->tmin, tmax, q->cull, t_out, u, v);
}

int rtl_prim_closest(const rtl_geometry *g, uint32_t id, const rtl_ray *r, const rtl_query *q, int found,
                     rtl_hit *best)
{
    if (id >= g->ntris)
        return rtl_sphere_closest(g, id - g->ntris, r, q, found, best);
    uint32_t i = rtl_geometry_instance_of(g, id);
    const rtl_instance *in = &g->instances[i];
    rtl_local l;
    rtl_instance_space(g, in->xform, &r, &q, &l);
    return rtl_tri_closest(g, rtl_instance_stored(g, in, id), id, i, r, q, found, best);
}
