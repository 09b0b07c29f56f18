/* The Whitted integrator: find the closest hit, hand it to its material,
 * which may call back for shadow, reflection and refraction rays. */
#ifndef RTL_TRACE_H
#define RTL_TRACE_H

#include "accel/accel.h"
#include "scene/scene.h"

/* What every ray of one render shares; read-only while rendering. */
typedef struct rtl_tracer {
    const struct rtl_scene *scene;
    const rtl_accel *accel;
} rtl_tracer;

/* A hit, prepared for shading. */
typedef struct rtl_surface {
    rtl_vec3 p;     /* the hit point */
    rtl_vec3 n;     /* unit shading normal, on the side the ray came from */
    rtl_vec3 ng;    /* unit geometric normal, on the side the ray came from */
    int front;      /* the ray met the side the geometry's normal points to */
    rtl_vec3 wo;    /* unit direction back towards the ray's origin */
    const rtl_material *material;
} rtl_surface;

/* Radiance arriving along ray. depth counts the bounces so far (0 for
 * camera rays). absorption is the Beer's law coefficient of the medium
 * the ray travels through (zero outside dielectrics). */
rtl_vec3 rtl_trace(const rtl_tracer *tr, const rtl_ray *ray, int depth, rtl_vec3 absorption);

/* Whether anything blocks the segment from `from` to `to`. */
int rtl_occluded(const rtl_tracer *tr, rtl_vec3 from, rtl_vec3 to);

/* A secondary ray leaving the surface along dir, its origin moved by the
 * scene's ShadowRayEpsilon to the side of the normal dir points to. */
rtl_ray rtl_spawn_ray(const rtl_tracer *tr, const rtl_surface *s, rtl_vec3 dir);

#endif
