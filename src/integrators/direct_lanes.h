/* The ray tracer's direct light of a packet's hits from one light, in
 * SIMD lanes: for each hit k its light point's way (unit direction,
 * distance, cosine), the shadow segment to it, and the course's
 * Blinn-Phong light through it (materials/blinn_phong.c's eval), as
 * rtl_light_from makes them without a weigh, the segment spawned at the
 * scene's fixed offset. Each lane does the scalar code's operations in
 * its order, so every value is the scalar one (its power is the same
 * powf, lane by lane). Compiled for SSE2, AVX2 and AVX-512, chosen at run
 * time as the samplers' lanes are. */
#ifndef RTL_DIRECT_LANES_H
#define RTL_DIRECT_LANES_H

#include "math/real.h"

enum { RTL_DIRECT_LANES = 16 };

/* Structures of arrays, a lane a hit: [channel][lane]. */
typedef struct rtl_direct_lanes {
    /* The hits: point, shading and geometric normals, wo; their BRDFs'
     * kd, ks and exponent (ks_on: the lanes whose specular term is on),
     * and the weight their queued light carries. */
    _Alignas(64) rtl_real p[3][RTL_DIRECT_LANES];
    _Alignas(64) rtl_real n[3][RTL_DIRECT_LANES];
    _Alignas(64) rtl_real ng[3][RTL_DIRECT_LANES];
    _Alignas(64) rtl_real wo[3][RTL_DIRECT_LANES];
    _Alignas(64) rtl_real kd[3][RTL_DIRECT_LANES];
    _Alignas(64) rtl_real ks[3][RTL_DIRECT_LANES];
    _Alignas(64) rtl_real weight[3][RTL_DIRECT_LANES];
    _Alignas(64) rtl_real exponent[RTL_DIRECT_LANES];
    unsigned ks_on;
    rtl_real eps; /* the scene's shadow epsilon */
    /* Each hit's light point and what it sends (W/sr). */
    _Alignas(64) rtl_real at[3][RTL_DIRECT_LANES];
    _Alignas(64) rtl_real intensity[3][RTL_DIRECT_LANES];
} rtl_direct_lanes;

/* What the light gives each hit: its shadow segment (origin o, o + d the
 * light point) and the light it adds where that is not blocked, weighed. */
typedef struct rtl_direct_out {
    _Alignas(64) rtl_real o[3][RTL_DIRECT_LANES];
    _Alignas(64) rtl_real d[3][RTL_DIRECT_LANES];
    _Alignas(64) rtl_real light[3][RTL_DIRECT_LANES];
} rtl_direct_out;

/* The lanes' light in *out, with instruction set isa (rtl_isa); returns
 * the lanes of `lanes` the light is in front of (cos theta > 0), the only
 * ones whose out values are set. */
unsigned rtl_direct_lanes_run(int isa, const rtl_direct_lanes *in, unsigned lanes, rtl_direct_out *out);

#endif
