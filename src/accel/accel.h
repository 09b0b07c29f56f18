/* Accelerators: one table of function pointers per structure (one file
 * each in this folder), registered by name in accel.c.
 *
 * An accelerator answers two queries over the scene's bounded primitives
 * (triangles and spheres): the closest hit, and whether anything is hit at
 * all (shadow rays). Planes are unbounded and stay outside every structure:
 * rtl_accel_closest() and rtl_accel_any() test them beside the accelerator,
 * so no implementation deals with them. */
#ifndef RTL_ACCEL_H
#define RTL_ACCEL_H

#include "geometry/ray.h"

struct rtl_scene;

typedef struct rtl_accel_type {
    const char *name;
    const char *description; /* one line, for --list-accels */
    /* Returns the structure, or NULL after rtl_fail(). */
    void *(*build)(const struct rtl_scene *scene);
    /* Closest bounded primitive with tmin < t < tmax; fills hit and
     * returns 1, or returns 0 and leaves hit alone. */
    int (*closest)(const void *impl, const struct rtl_scene *scene, const rtl_ray *ray, float tmin, float tmax,
                   rtl_hit *hit);
    /* 1 as soon as any bounded primitive has tmin < t < tmax. */
    int (*any)(const void *impl, const struct rtl_scene *scene, const rtl_ray *ray, float tmin, float tmax);
    void (*release)(void *impl);
} rtl_accel_type;

typedef struct rtl_accel {
    const rtl_accel_type *type;
    void *impl;
} rtl_accel;

int rtl_accel_type_count(void);
const rtl_accel_type *rtl_accel_type_at(int index);

/* NULL, after rtl_fail() with a message listing the valid names, for an
 * unknown name. */
const rtl_accel_type *rtl_accel_find(const char *name);

rtl_accel *rtl_accel_build(const rtl_accel_type *type, const struct rtl_scene *scene);
void rtl_accel_release(rtl_accel *accel);

/* The queries the renderer uses: the accelerator plus the planes. */
int rtl_accel_closest(const rtl_accel *accel, const struct rtl_scene *scene, const rtl_ray *ray, float tmin,
                      float tmax, rtl_hit *hit);
int rtl_accel_any(const rtl_accel *accel, const struct rtl_scene *scene, const rtl_ray *ray, float tmin, float tmax);

#endif
