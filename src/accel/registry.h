/* The accelerator tables accel.c registers; each is defined in its own file. */
#ifndef RTL_ACCEL_REGISTRY_H
#define RTL_ACCEL_REGISTRY_H

#include "accel/accel.h"

extern const rtl_accel_type rtl_accel_naive;     /* naive.c */
extern const rtl_accel_type rtl_accel_mesh_aabb; /* mesh_aabb.c */
extern const rtl_accel_type rtl_accel_bvh_median; /* bvh_median.c */
extern const rtl_accel_type rtl_accel_bvh_sah;   /* bvh_sah.c */
extern const rtl_accel_type rtl_accel_bvh_lbvh;  /* bvh_lbvh.c */
extern const rtl_accel_type rtl_accel_bvh_sbvh;  /* bvh_sbvh.c */
extern const rtl_accel_type rtl_accel_bvh_wide;  /* bvh_wide.c, on x86-64 */
extern const rtl_accel_type rtl_accel_bvh_wide_sbvh; /* bvh_wide_sbvh.c, on x86-64 */
extern const rtl_accel_type rtl_accel_bvh_wide_q;    /* bvh_wide_q.c, on x86-64 */
extern const rtl_accel_type rtl_accel_grid;      /* grid.c */
extern const rtl_accel_type rtl_accel_kdtree;    /* kdtree.c */
extern const rtl_accel_type rtl_accel_embree;    /* embree.c, when built with Embree */
extern const rtl_accel_type rtl_accel_auto;      /* auto.c */

#endif
