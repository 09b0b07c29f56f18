/* 4x4 matrices for the scene's transformations. They are parsed, composed
 * and inverted in double, once at load and commit; the per-ray path uses
 * them rounded to rtl_real as 3x4 affine maps (rtl_affine). Column vectors:
 * p' = M p, so "apply A, then B" is B·A. */
#ifndef RTL_MAT4_H
#define RTL_MAT4_H

#include "math/vec3.h"

typedef struct rtl_mat4 {
    double m[4][4]; /* m[row][column] */
} rtl_mat4;

rtl_mat4 rtl_mat4_identity(void);
rtl_mat4 rtl_mat4_mul(const rtl_mat4 *a, const rtl_mat4 *b); /* a·b */
rtl_mat4 rtl_mat4_translate(double x, double y, double z);
rtl_mat4 rtl_mat4_scale(double x, double y, double z);
/* Rotation by deg degrees about the axis (ax, ay, az) through the origin,
 * counter-clockwise looking down the axis; the axis need not be unit. */
rtl_mat4 rtl_mat4_rotate(double deg, double ax, double ay, double az);
rtl_mat4 rtl_mat4_transpose(const rtl_mat4 *a);

/* Inverse of an affine matrix (bottom row 0 0 0 1); 0 when the linear
 * part is singular or the result is not finite. */
int rtl_mat4_invert(const rtl_mat4 *a, rtl_mat4 *inv);

/* Determinant of the upper-left 3x3 (the linear part). */
double rtl_mat4_det3(const rtl_mat4 *a);

int rtl_mat4_is_affine(const rtl_mat4 *a);
int rtl_mat4_is_identity(const rtl_mat4 *a);

/* Scale s when the linear part is s times a rotation (a similarity: it
 * maps spheres to spheres), else 0. */
double rtl_mat4_similarity_scale(const rtl_mat4 *a);

/* The largest absolute row sum of the linear part (the infinity norm). */
double rtl_mat4_norm3(const rtl_mat4 *a);

/* Points (with the translation) and directions (without), in double,
 * rounded to rtl_real. */
rtl_vec3 rtl_mat4_point(const rtl_mat4 *a, rtl_vec3 p);
rtl_vec3 rtl_mat4_dir(const rtl_mat4 *a, rtl_vec3 d);

/* An affine map in rtl_real, for the per-ray path: rows of the 3x4 top of a
 * rtl_mat4. Inline: instances apply one to every ray that reaches them. */
typedef struct rtl_affine {
    rtl_real m[3][4];
} rtl_affine;

rtl_affine rtl_affine_from(const rtl_mat4 *a);

static inline rtl_vec3 rtl_affine_dir(const rtl_affine *a, rtl_vec3 d)
{
    return v3(a->m[0][0] * d.x + a->m[0][1] * d.y + a->m[0][2] * d.z,
              a->m[1][0] * d.x + a->m[1][1] * d.y + a->m[1][2] * d.z,
              a->m[2][0] * d.x + a->m[2][1] * d.y + a->m[2][2] * d.z);
}

static inline rtl_vec3 rtl_affine_point(const rtl_affine *a, rtl_vec3 p)
{
    return v3_add(rtl_affine_dir(a, p), v3(a->m[0][3], a->m[1][3], a->m[2][3]));
}

#endif
