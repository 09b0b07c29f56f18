/* Ray-triangle intersection (Moller-Trumbore). Inline: every accelerator
 * calls it in its innermost loop. */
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

/* Unnormalised geometric normal: e1 x e2, length twice the area. */
static inline rtl_vec3 rtl_tri_normal(const rtl_tri_geom *g) { return v3_cross(g->e1, g->e2); }

#endif
