/* Boxes around primitives, meshes and instances, padded so that no hit the
 * exact intersection routine reports can fall outside the box that
 * contains it. */
#ifndef RTL_BOUNDS_H
#define RTL_BOUNDS_H

#include "geometry/aabb.h"
#include "geometry/clip.h"
#include "scene/geometry.h"

/* Moller-Trumbore accepts points up to IntersectionTestEpsilon times an
 * edge outside a triangle, and rtl_real rounding moves t a little; the pad
 * covers both, relative to the box's size and to its distance from the
 * origin, plus `abs` (an instance's transform error). */
static inline rtl_real rtl_pad_of(rtl_aabb b, rtl_real rel, rtl_real abs)
{
    rtl_vec3 ext = v3_sub(b.hi, b.lo);
    rtl_real size = rtl_maxf(ext.x, rtl_maxf(ext.y, ext.z));
    rtl_vec3 mag = v3_max(v3(rtl_fabs(b.lo.x), rtl_fabs(b.lo.y), rtl_fabs(b.lo.z)), v3(rtl_fabs(b.hi.x), rtl_fabs(b.hi.y), rtl_fabs(b.hi.z)));
    rtl_real m = rtl_maxf(mag.x, rtl_maxf(mag.y, mag.z));
    return size * rel + m * RTL_R(1e-6) + abs + RTL_R(1e-30);
}

static inline rtl_aabb rtl_pad_box(rtl_aabb b, rtl_real rel, rtl_real abs) { return rtl_aabb_expand(b, rtl_pad_of(b, rel, abs)); }

/* The pad of a triangle's box: its hits' margin (above). */
#define RTL_TRI_PAD_REL(g) (RTL_R(2.0) * (g)->isect_eps + RTL_R(1e-5))

static inline rtl_aabb rtl_tri_exact_box(const rtl_tri_geom *tg)
{
    return rtl_aabb_grow(rtl_aabb_grow((rtl_aabb){tg->v0, tg->v0}, v3_add(tg->v0, tg->e1)), v3_add(tg->v0, tg->e2));
}

/* Stored triangle t, in its mesh's space. */
static inline rtl_aabb rtl_tri_box(const rtl_geometry *g, uint32_t t)
{
    return rtl_pad_box(rtl_tri_exact_box(&g->tris[t]), RTL_TRI_PAD_REL(g), RTL_R(0.0));
}

/* b and b moved by the whole of x's motion: every place a moving object
 * takes during the exposure lies in it (a translation sweeps a box
 * linearly). A static x's box is b itself. */
static inline rtl_aabb rtl_sweep_box(const rtl_xform *x, rtl_aabb b)
{
    return x->moving ? rtl_aabb_union(b, (rtl_aabb){v3_add(b.lo, x->motion), v3_add(b.hi, x->motion)}) : b;
}

/* m's image under x at time 0 (a mesh box carried to the world): its
 * eight corners, unpadded. */
static inline rtl_aabb rtl_xform_box_at0(const rtl_xform *x, rtl_aabb m)
{
    rtl_aabb b = rtl_aabb_empty();
    for (int c = 0; c < 8; c++)
        b = rtl_aabb_grow(b, rtl_affine_point(&x->to_world, v3(c & 1 ? m.hi.x : m.lo.x, c & 2 ? m.hi.y : m.lo.y,
                                                                c & 4 ? m.hi.z : m.lo.z)));
    return b;
}

/* The world box of m's image under x over the whole exposure, padded by
 * the transform's error. */
static inline rtl_aabb rtl_xform_box(const rtl_xform *x, rtl_aabb m)
{
    return rtl_pad_box(rtl_sweep_box(x, rtl_xform_box_at0(x, m)), RTL_R(1e-5), x->error);
}

/* A box at time 0 (a) of something that moves by x, padded for the
 * exposure: *b0 at time 0, *b1 at time 1 (the same when x is static),
 * each by the pad of the swept box, so that a box interpolated between
 * them holds the object wherever the ray's time puts it (--motion lerp). */
static inline void rtl_box_ends(const rtl_xform *x, rtl_aabb a, rtl_aabb *b0, rtl_aabb *b1)
{
    rtl_real pad = rtl_pad_of(rtl_sweep_box(x, a), RTL_R(1e-5), x->error);
    *b0 = rtl_aabb_expand(a, pad);
    *b1 = x->moving ? rtl_aabb_expand((rtl_aabb){v3_add(a.lo, x->motion), v3_add(a.hi, x->motion)}, pad) : *b0;
}

/* An ellipsoid's unpadded box at time 0: see rtl_sphere_box. */
static inline rtl_aabb rtl_sphere_box_at0(const rtl_sphere_geom *sp, const rtl_xform *x)
{
    const rtl_real(*m)[4] = x->to_world.m;
    rtl_vec3 c = rtl_affine_point(&x->to_world, sp->c);
    rtl_vec3 h = v3(sp->r * rtl_sqrt(m[0][0] * m[0][0] + m[0][1] * m[0][1] + m[0][2] * m[0][2]),
                    sp->r * rtl_sqrt(m[1][0] * m[1][0] + m[1][1] * m[1][1] + m[1][2] * m[1][2]),
                    sp->r * rtl_sqrt(m[2][0] * m[2][0] + m[2][1] * m[2][1] + m[2][2] * m[2][2]));
    return (rtl_aabb){v3_sub(c, h), v3_add(c, h)};
}

/* Sphere i in world space; an ellipsoid's box from its matrix: the centre
 * moved by M, each half-extent r times the length of a row of M's linear
 * part (the tight box of a transformed sphere). */
static inline rtl_aabb rtl_sphere_box(const rtl_geometry *g, uint32_t i)
{
    const rtl_sphere_geom *sp = &g->spheres[i];
    if (g->sphere_xform[i] < 0) {
        rtl_vec3 r = v3(sp->r, sp->r, sp->r);
        return rtl_pad_box((rtl_aabb){v3_sub(sp->c, r), v3_add(sp->c, r)}, RTL_R(1e-5), RTL_R(0.0));
    }
    const rtl_xform *x = &g->xforms[g->sphere_xform[i]];
    return rtl_pad_box(rtl_sweep_box(x, rtl_sphere_box_at0(sp, x)), RTL_R(1e-5), x->error);
}

/* Mesh m's box in its own space. */
static inline rtl_aabb rtl_mesh_box(const rtl_geometry *g, const rtl_mesh *m)
{
    rtl_aabb b = rtl_aabb_empty();
    for (uint32_t t = m->first; t < m->first + m->count; t++)
        b = rtl_aabb_union(b, rtl_tri_box(g, t));
    return b;
}

/* Instance in's world box, given its mesh's box (from rtl_mesh_box, or a
 * tree's root). */
static inline rtl_aabb rtl_instance_box(const rtl_geometry *g, const rtl_instance *in, rtl_aabb mesh_box)
{
    return in->xform < 0 ? mesh_box : rtl_xform_box(&g->xforms[in->xform], mesh_box);
}

/* The pad of stored triangle t's box (rtl_tri_box). */
static inline rtl_real rtl_tri_pad(const rtl_geometry *g, uint32_t t)
{
    return rtl_pad_of(rtl_tri_exact_box(&g->tris[t]), RTL_TRI_PAD_REL(g), RTL_R(0.0));
}

/* Stored triangle t, known to lie in box, cut at planes (rtl_tri_chop):
 * out[k] the box of its piece in slab k, padded as its box is and cut to
 * box, or empty. A hit the test may report lies within the pad of some
 * piece, so the pieces' boxes together cover what rtl_tri_box covers. */
static inline void rtl_tri_chop_boxes(const rtl_geometry *g, uint32_t t, rtl_aabb box, int axis, const rtl_real *planes,
                                      int n, rtl_aabb *out)
{
    const rtl_tri_geom *tg = &g->tris[t];
    rtl_real pad = rtl_tri_pad(g, t);
    rtl_tri_chop(tg->v0, v3_add(tg->v0, tg->e1), v3_add(tg->v0, tg->e2), axis, planes, n, out);
    for (int k = 0; k <= n; k++)
        if (!rtl_aabb_is_empty(out[k]))
            out[k] = rtl_aabb_intersect(rtl_aabb_expand(out[k], pad), box);
}

/* The same for a primitive known only by its padded box (a sphere, an
 * instance): the box cut into the slabs, each with the box's margin. */
static inline void rtl_box_chop_boxes(rtl_aabb box, int axis, const rtl_real *planes, int n, rtl_aabb *out)
{
    rtl_real m = rtl_pad_of(box, RTL_R(1e-5), RTL_R(0.0));
    for (int k = 0; k <= n; k++) {
        rtl_aabb b = box;
        rtl_real *l = axis == 0 ? &b.lo.x : axis == 1 ? &b.lo.y : &b.lo.z;
        rtl_real *h = axis == 0 ? &b.hi.x : axis == 1 ? &b.hi.y : &b.hi.z;
        if (k > 0)
            *l = rtl_maxf(*l, planes[k - 1] - m);
        if (k < n)
            *h = rtl_minf(*h, planes[k] + m);
        out[k] = b;
    }
}

#endif
