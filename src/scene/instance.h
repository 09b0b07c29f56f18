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

static inline rtl_ray rtl_xform_ray(const rtl_xform *x, const rtl_ray *r)
{
    return (rtl_ray){rtl_affine_point(&x->to_object, r->o), rtl_affine_dir(&x->to_object, r->d)};
}

#endif
