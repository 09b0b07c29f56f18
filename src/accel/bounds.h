/* Boxes around primitives and objects, padded so that no hit the exact
 * intersection routine reports can fall outside the box that contains it. */
#ifndef RTL_BOUNDS_H
#define RTL_BOUNDS_H

#include "geometry/aabb.h"
#include "scene/scene.h"

/* Moller-Trumbore accepts points up to IntersectionTestEpsilon times an
 * edge outside a triangle, and float rounding moves t a little; the pad
 * covers both, relative to the triangle's size and to its distance from
 * the origin. */
static inline rtl_aabb rtl_pad_box(rtl_aabb b, float rel)
{
    rtl_vec3 ext = v3_sub(b.hi, b.lo);
    float size = rtl_maxf(ext.x, rtl_maxf(ext.y, ext.z));
    rtl_vec3 mag = v3_max(v3(fabsf(b.lo.x), fabsf(b.lo.y), fabsf(b.lo.z)), v3(fabsf(b.hi.x), fabsf(b.hi.y), fabsf(b.hi.z)));
    float m = rtl_maxf(mag.x, rtl_maxf(mag.y, mag.z));
    float pad = size * rel + m * 1e-6f + 1e-30f;
    return (rtl_aabb){v3_sub(b.lo, v3(pad, pad, pad)), v3_add(b.hi, v3(pad, pad, pad))};
}

static inline rtl_aabb rtl_prim_box(const struct rtl_scene *s, uint32_t prim)
{
    rtl_aabb b;
    if (prim < s->ntris) {
        const rtl_tri_geom *g = &s->tris[prim];
        b = rtl_aabb_grow(rtl_aabb_grow((rtl_aabb){g->v0, g->v0}, v3_add(g->v0, g->e1)), v3_add(g->v0, g->e2));
        return rtl_pad_box(b, 2.0f * s->isect_eps + 1e-5f);
    }
    const rtl_sphere_geom *sp = &s->spheres[prim - s->ntris];
    rtl_vec3 r = v3(sp->r, sp->r, sp->r);
    return rtl_pad_box((rtl_aabb){v3_sub(sp->c, r), v3_add(sp->c, r)}, 1e-5f);
}

/* The scene-wide primitive id of an object's k-th primitive (triangle
 * objects and meshes count in triangles, spheres in spheres). */
static inline uint32_t rtl_object_prim(const struct rtl_scene *s, const rtl_object *o, uint32_t k)
{
    return o->kind == RTL_OBJ_SPHERE ? s->ntris + o->first + k : o->first + k;
}

static inline rtl_aabb rtl_object_box(const struct rtl_scene *s, const rtl_object *o)
{
    rtl_aabb b = rtl_aabb_empty();
    for (uint32_t k = 0; k < o->count; k++)
        b = rtl_aabb_union(b, rtl_prim_box(s, rtl_object_prim(s, o, k)));
    return b;
}

#endif
