/* The shading point: a hit on the scene prepared for shading, filled in
 * one place (render/trace.c's rtl_surface_at) and read by integrators,
 * BSDFs and lights; and the medium a ray crosses to reach it. */
#ifndef RTL_SURFACE_H
#define RTL_SURFACE_H

#include <stdint.h>

#include "materials/material.h"
#include "math/vec3.h"

/* The medium a ray travels through: air (RTL_AIR) or a dielectric's
 * inside, the one it last refracted into. A dielectric's hit refracts
 * from the ray's medium into the one the face leads to (its material's
 * when met from the side its normal points to, air when met from
 * behind), so that a mesh with a face wound the wrong way inside glass
 * (the wine glass's bowl) bends a ray from glass into glass, not from air;
 * and Beer's law takes the medium's coefficient over the distance. */
typedef struct rtl_medium {
    rtl_vec3 absorption; /* Beer's law coefficient per unit length */
    rtl_real ior;        /* refraction index */
} rtl_medium;
#define RTL_AIR ((rtl_medium){{RTL_R(0.0), RTL_R(0.0), RTL_R(0.0)}, RTL_R(1.0)})

typedef struct rtl_surface {
    rtl_vec3 p;     /* the hit point */
    rtl_vec3 n;     /* unit shading normal, on the side the ray came from */
    rtl_vec3 ng;    /* unit geometric normal, on the side the ray came from */
    int front;      /* the ray met the side the geometry's normal points to */
    rtl_vec3 wo;    /* unit direction back towards the ray's origin */
    /* The object (its index in the scene), in scenes with textures or
     * emitters (unset in others). Then textured objects only (frame NULL
     * otherwise, the rest unset): its own frame (where
     * procedural textures are looked up), the texture coordinates, the
     * point's world derivatives along them (the tangent frame of normal
     * and bump maps), and along the image's x and y: how far the point
     * moves on the surface from one pixel to the next (the footprint
     * trilinear filtering needs; zero without a camera). */
    uint32_t object;
    const struct rtl_xform *frame;
    rtl_real u, v;
    rtl_vec3 dpdu, dpdv;
    rtl_vec3 dpdx, dpdy;
    uint32_t prim;     /* the primitive id hit (triangles, then spheres, then planes) */
    int32_t mesh;      /* its mesh, -1 for spheres and planes */
    int32_t instance;  /* its instance (a mesh's placement), -1 for spheres and planes */
    const rtl_material *material;
    rtl_real size;     /* the primitive's largest coordinate magnitude (scaled offsets only) */
    rtl_real time;     /* the ray's, which the rays it spawns keep */
    int depth;         /* bounces before this hit (0: a camera ray's) */
} rtl_surface;

#endif
