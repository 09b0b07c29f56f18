/* Ray-triangle intersection, two ways: Moller-Trumbore (the course's test
 * and the default) and the watertight test of Woop, Benthin and Wald
 * (JCGT 2013), chosen per query with the "tri-test" setting. Inline: every
 * accelerator calls them in its innermost loop. */
#ifndef RTL_TRIANGLE_H
#define RTL_TRIANGLE_H

#include "geometry/ray.h"

/* A triangle prepared for intersection: a vertex and the two edges from it. */
typedef struct rtl_tri_geom {
    rtl_vec3 v0, e1, e2;
} rtl_tri_geom;

static inline rtl_tri_geom rtl_tri_geom_make(rtl_vec3 a, rtl_vec3 b, rtl_vec3 c)
{
    return (rtl_tri_geom){a, v3_sub(b, a), v3_sub(c, a)};
}

/* Hit when tmin < t < tmax and the barycentrics are inside the triangle
 * widened by `eps` (the scene's IntersectionTestEpsilon), which closes
 * the hairline cracks between neighbouring triangles. A zero-area
 * triangle (det == 0) never hits. With cull, neither does a triangle
 * whose normal (e1 x e2) faces away from the ray: det = -d.(e1 x e2). */
static inline int rtl_tri_intersect(const rtl_tri_geom *g, const rtl_ray *r, rtl_real tmin, rtl_real tmax, rtl_real eps,
                                    int cull, rtl_real *t_out, rtl_real *u_out, rtl_real *v_out)
{
    rtl_vec3 p = v3_cross(r->d, g->e2);
    rtl_real det = v3_dot(g->e1, p);
    if (det == RTL_R(0.0) || (cull && det < RTL_R(0.0)))
        return 0;
    rtl_real inv = RTL_R(1.0) / det;
    rtl_vec3 s = v3_sub(r->o, g->v0);
    rtl_real u = v3_dot(s, p) * inv;
    if (u < -eps || u > RTL_R(1.0) + eps)
        return 0;
    rtl_vec3 q = v3_cross(s, g->e1);
    rtl_real v = v3_dot(r->d, q) * inv;
    if (v < -eps || u + v > RTL_R(1.0) + eps)
        return 0;
    rtl_real t = v3_dot(g->e2, q) * inv;
    if (!(t > tmin && t < tmax))
        return 0;
    *t_out = t;
    *u_out = u;
    *v_out = v;
    return 1;
}

/* The per-ray half of the watertight test: the axes that put the ray's
 * largest direction component on z (x and y swapped when it is negative,
 * so winding is kept), and the shear that maps the ray onto +z. */
typedef struct rtl_tri_shear {
    int kx, ky, kz;
    rtl_real sx, sy, sz;
} rtl_tri_shear;

static inline rtl_tri_shear rtl_tri_shear_make(const rtl_ray *r)
{
    rtl_real ax = rtl_fabs(r->d.x), ay = rtl_fabs(r->d.y), az = rtl_fabs(r->d.z);
    int kz = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
    int kx = kz == 2 ? 0 : kz + 1, ky = kx == 2 ? 0 : kx + 1;
    rtl_real dz = v3_comp(r->d, kz);
    if (dz < RTL_R(0.0)) {
        int k = kx;
        kx = ky, ky = k;
    }
    return (rtl_tri_shear){kx, ky, kz, v3_comp(r->d, kx) / dz, v3_comp(r->d, ky) / dz, RTL_R(1.0) / dz};
}

/* The watertight test on the triangle's own vertices a, b, c (not on
 * precomputed edges: rounding an edge would let two triangles that share
 * it see different lines). In the ray's sheared frame the edge functions
 * of a shared edge are computed from the same two points in the same
 * order, so a ray through the edge is inside at least one of the two
 * triangles; exact zeros are redone in double so that the sign is right.
 * There is no epsilon: the test needs none, and ignores the scene's
 * IntersectionTestEpsilon. u, v and cull mean what they do above. */
static inline int rtl_tri_intersect_watertight(rtl_vec3 a, rtl_vec3 b, rtl_vec3 c, const rtl_ray *r,
                                               const rtl_tri_shear *sh, rtl_real tmin, rtl_real tmax, int cull,
                                               rtl_real *t_out, rtl_real *u_out, rtl_real *v_out)
{
    rtl_vec3 pa = v3_sub(a, r->o), pb = v3_sub(b, r->o), pc = v3_sub(c, r->o);
    rtl_real az = v3_comp(pa, sh->kz), bz = v3_comp(pb, sh->kz), cz = v3_comp(pc, sh->kz);
    rtl_real ax = v3_comp(pa, sh->kx) - sh->sx * az, ay = v3_comp(pa, sh->ky) - sh->sy * az;
    rtl_real bx = v3_comp(pb, sh->kx) - sh->sx * bz, by = v3_comp(pb, sh->ky) - sh->sy * bz;
    rtl_real cx = v3_comp(pc, sh->kx) - sh->sx * cz, cy = v3_comp(pc, sh->ky) - sh->sy * cz;
    rtl_real eu = cx * by - cy * bx, ev = ax * cy - ay * cx, ew = bx * ay - by * ax;
    if (eu == RTL_R(0.0) || ev == RTL_R(0.0) || ew == RTL_R(0.0)) {
        eu = (rtl_real)((double)cx * by - (double)cy * bx);
        ev = (rtl_real)((double)ax * cy - (double)ay * cx);
        ew = (rtl_real)((double)bx * ay - (double)by * ax);
    }
    /* All positive: the ray meets the front (e1 x e2 faces it). */
    if (eu < RTL_R(0.0) || ev < RTL_R(0.0) || ew < RTL_R(0.0)) {
        if (cull || eu > RTL_R(0.0) || ev > RTL_R(0.0) || ew > RTL_R(0.0))
            return 0;
    }
    rtl_real det = eu + ev + ew;
    if (det == RTL_R(0.0))
        return 0;
    rtl_real inv = RTL_R(1.0) / det;
    rtl_real t = (eu * az + ev * bz + ew * cz) * sh->sz * inv;
    if (!(t > tmin && t < tmax))
        return 0;
    *t_out = t;
    *u_out = ev * inv;
    *v_out = ew * inv;
    return 1;
}

/* Unnormalised geometric normal: e1 x e2, length twice the area. */
static inline rtl_vec3 rtl_tri_normal(const rtl_tri_geom *g) { return v3_cross(g->e1, g->e2); }

#endif
