/* Materials: the parameters every kind shares, and the one entry point the
 * integrator calls. Each kind's shading lives in its own file here. */
#ifndef RTL_MATERIAL_H
#define RTL_MATERIAL_H

#include "math/vec3.h"

typedef enum rtl_material_kind {
    RTL_MAT_BLINN_PHONG, /* no _type */
    RTL_MAT_MIRROR,
    RTL_MAT_CONDUCTOR,
    RTL_MAT_DIELECTRIC
} rtl_material_kind;

typedef struct rtl_material {
    rtl_material_kind kind;
    rtl_vec3 ambient, diffuse, specular, mirror;
    rtl_real phong_exponent;
    rtl_real refraction_index; /* eta; conductors: the real part n */
    rtl_real absorption_index; /* conductors: the imaginary part k */
    rtl_vec3 absorption;    /* dielectrics: Beer's law coefficient per unit length */
    rtl_real roughness;     /* mirrors, conductors, dielectrics: glossy reflection (0: perfect) */
} rtl_material;

#endif
