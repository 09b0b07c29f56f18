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
static inline int rtl_tri_intersect(const rtl_tri_geom *g, const rtl_ray *r, float tmin, float tmax, float eps,
                                    int cull, float *t_out, float *u_out, float *v_out)
{
    rtl_vec3 p = v3_cross(r->d, g->e2);
    float det = v3_dot(g->e1, p);
    if (det == 0.0f || (cull && det < 0.0f))
        return 0;
    float inv = 1.0f / det;
    rtl_vec3 s = v3_sub(r->o, g->v0);
    float u = v3_dot(s, p) * inv;
    if (u < -eps || u > 1.0f + eps)
        return 0;
    rtl_vec3 q = v3_cross(s, g->e1);
    float v = v3_dot(r->d, q) * inv;
    if (v < -eps || u + v > 1.0f + eps)
        return 0;
    float t = v3_dot(g->e2, q) * inv;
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
    float sx, sy, sz;
} rtl_tri_shear;

static inline rtl_tri_shear rtl_tri_shear_make(const rtl_ray *r)
{
    float ax = fabsf(r->d.x), ay = fabsf(r->d.y), az = fabsf(r->d.z);
    int kz = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
    int kx = kz == 2 ? 0 : kz + 1, ky = kx == 2 ? 0 : kx + 1;
    float dz = v3_comp(r->d, kz);
    if (dz < 0.0f) {
        int k = kx;
        kx = ky, ky = k;
    }
    return (rtl_tri_shear){kx, ky, kz, v3_comp(r->d, kx) / dz, v3_comp(r->d, ky) / dz, 1.0f / dz};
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
                                               const rtl_tri_shear *sh, float tmin, float tmax, int cull,
                                               float *t_out, float *u_out, float *v_out)
{
    rtl_vec3 pa = v3_sub(a, r->o), pb = v3_sub(b, r->o), pc = v3_sub(c, r->o);
    float az = v3_comp(pa, sh->kz), bz = v3_comp(pb, sh->kz), cz = v3_comp(pc, sh->kz);
    float ax = v3_comp(pa, sh->kx) - sh->sx * az, ay = v3_comp(pa, sh->ky) - sh->sy * az;
    float bx = v3_comp(pb, sh->kx) - sh->sx * bz, by = v3_comp(pb, sh->ky) - sh->sy * bz;
    float cx = v3_comp(pc, sh->kx) - sh->sx * cz, cy = v3_comp(pc, sh->ky) - sh->sy * cz;
    float eu = cx * by - cy * bx, ev = ax * cy - ay * cx, ew = bx * ay - by * ax;
    if (eu == 0.0f || ev == 0.0f || ew == 0.0f) {
        eu = (float)((double)cx * by - (double)cy * bx);
        ev = (float)((double)ax * cy - (double)ay * cx);
        ew = (float)((double)bx * ay - (double)by * ax);
    }
    /* All positive: the ray meets the front (e1 x e2 faces it). */
    if (eu < 0.0f || ev < 0.0f || ew < 0.0f) {
        if (cull || eu > 0.0f || ev > 0.0f || ew > 0.0f)
            return 0;
    }
    float det = eu + ev + ew;
    if (det == 0.0f)
        return 0;
    float inv = 1.0f / det;
    float t = (eu * az + ev * bz + ew * cz) * sh->sz * inv;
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
