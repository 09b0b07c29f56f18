/* Rays and hit records shared by every intersection routine and accelerator. */
#ifndef RTL_RAY_H
#define RTL_RAY_H

#include <stdint.h>

#include "math/vec3.h"

typedef struct rtl_ray {
    rtl_vec3 o; /* origin */
    rtl_vec3 d; /* direction, not necessarily unit length */
} rtl_ray;

/* prim is a scene-wide primitive id (see scene/scene.h); u, v are the
 * barycentric coordinates of v1 and v2 for triangles, unused otherwise. */
typedef struct rtl_hit {
    float t, u, v;
    uint32_t prim;
} rtl_hit;

#define RTL_NO_PRIM UINT32_MAX

static inline rtl_vec3 rtl_ray_at(const rtl_ray *r, float t) { return v3_madd(r->o, r->d, t); }

#endif
