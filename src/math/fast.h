/* The fast-math setting's approximations, for the shading path only (the
 * profile of a Whitted render puts powf and the normalisations there: 4 %
 * and most of blinn_phong's and surface_at's own time on hw1's
 * cornellbox_recursive, spheres and bunny_with_plane). They trade a
 * relative error of about 2e-3 (1e-2 for a Phong exponent of 100) for
 * fewer cycles. Camera rays and intersection tests keep the exact
 * arithmetic; secondary rays follow the approximate normals. */
#ifndef RTL_FAST_H
#define RTL_FAST_H

#include "math/vec3.h"

/* 1/sqrt(x) for x > 0: the integer estimate of the float's bits (Lomont's
 * constant) and one Newton step, relative error below 2e-3. */
static inline float rtl_fast_rsqrt(float x)
{
    float y = rtl_bits_float(0x5f375a86u - (rtl_float_bits(x) >> 1));
    return y * (1.5f - 0.5f * x * y * y);
}

static inline rtl_vec3 v3_normalize_fast(rtl_vec3 a)
{
    float d = v3_dot(a, a);
    return d > 0.0f ? v3_scale(a, rtl_fast_rsqrt(d)) : a;
}

/* log2(x) for x > 0: the exponent from the bits, the mantissa m's log as
 * (m - 1) times a cubic, fitted on [1, 2) (absolute error below 2e-4). */
static inline float rtl_fast_log2(float x)
{
    uint32_t b = rtl_float_bits(x);
    float e = (float)((int32_t)(b >> 23) - 127);
    float m = rtl_bits_float((b & 0x007fffffu) | 0x3f800000u);
    return e + (m - 1.0f) * (2.5245783f + m * (-1.5782660f + m * (0.57653028f - 0.084294656f * m)));
}

/* 2^x: the integer part into the exponent bits, the fraction's power as
 * 1 + f times a quadratic, fitted on [0, 1) (relative error below 1.3e-4).
 * Underflows to 0. */
static inline float rtl_fast_exp2(float x)
{
    if (x < -126.0f)
        return 0.0f;
    if (x > 127.0f)
        return INFINITY;
    float fl = floorf(x), f = x - fl;
    float p = 1.0f + f * (0.69542833f + f * (0.22694686f + f * 0.077374738f));
    return rtl_bits_float(rtl_float_bits(p) + ((uint32_t)(int32_t)fl << 23));
}

/* x^e for x >= 0 (0 for x <= 0, as the specular term needs). */
static inline float rtl_fast_pow(float x, float e)
{
    if (!(x > 0.0f))
        return e == 0.0f ? 1.0f : 0.0f; /* as powf */
    return rtl_fast_exp2(e * rtl_fast_log2(x));
}

#endif
