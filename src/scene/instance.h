/* Instances: a mesh drawn under a transform, the way Embree and OptiX
 * scenes draw one bottom-level structure many times. The ray goes into the
 * mesh's space (o and d by M^-1, d not renormalised, so t is the same
 * number in both spaces and stays a world-space ray parameter); hit
 * points come out by M and normals by M^-T. */
#ifndef RTL_INSTANCE_H
#define RTL_INSTANCE_H

#include <stdint.h>

#include "geometry/ray.h"
#include "math/mat4.h"

typedef struct rtl_xform {
    rtl_affine to_object; /* M^-1: world rays into the mesh's space */
    rtl_affine to_world;  /* M: points out */
    rtl_affine normals;   /* M^-T: normals out (M itself under the normals-by-m bug) */
    /* World-space bound on how far the rtl_real round trip through M^-1 and
     * M can move a point (accel/bounds.h pads world boxes by it). */
    rtl_real error;
    /* MotionBlur: the world-space translation the object makes over the
     * exposure; at time t it stands at M followed by t * motion. moving:
     * motion is not zero (a static object pays nothing for it). */
    rtl_vec3 motion;
    int moving;
} rtl_xform;

/* One drawn Mesh, Triangle or MeshInstance. Its triangles are primitive
 * ids [first, first + count of mesh); without a transform the mesh is
 * stored where it is drawn (world space). */
typedef struct rtl_instance {
    uint32_t mesh;     /* index into the geometry's meshes */
    uint32_t material; /* index into the scene's materials */
    uint32_t first;
    int32_t xform;     /* index into the geometry's xforms; -1: none */
} rtl_instance;

/* A world ray in the object's space at the ray's time. A moving object
 * moved by t * motion is the same as the ray moved back by it. Always
 * inlined: bvh-wide's kernels call it for every ray of a packet that
 * enters an instance, and when GCC put it out of line there (once the
 * hybrid walk was added) the calls were 7.6 % of cornellbox_boxes_dynamic's
 * instructions (callgrind, 2 samples). */
static inline __attribute__((always_inline)) rtl_ray rtl_xform_ray(const rtl_xform *x, const rtl_ray *r)
{
    rtl_vec3 o = x->moving ? v3_madd(r->o, x->motion, -r->time) : r->o;
    return (rtl_ray){rtl_affine_point(&x->to_object, o), rtl_affine_dir(&x->to_object, r->d), r->time};
}

/* A point of the object's space in the world at time t, and back. */
static inline rtl_vec3 rtl_xform_point_out(const rtl_xform *x, rtl_vec3 p, rtl_real t)
{
    rtl_vec3 w = rtl_affine_point(&x->to_world, p);
    return x->moving ? v3_madd(w, x->motion, t) : w;
}
static inline rtl_vec3 rtl_xform_point_in(const rtl_xform *x, rtl_vec3 w, rtl_real t)
{
    return rtl_affine_point(&x->to_object, x->moving ? v3_madd(w, x->motion, -t) : w);
}

#endif
