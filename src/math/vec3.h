/* Three-component vectors of rtl_real (math/real.h): the one vector type
 * of rtlab.
 * Everything is static inline because these sit on the per-ray path. */
#ifndef RTL_VEC3_H
#define RTL_VEC3_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "math/real.h"

typedef struct rtl_vec3 {
    rtl_real x, y, z;
} rtl_vec3;

static inline rtl_vec3 v3(rtl_real x, rtl_real y, rtl_real z) { return (rtl_vec3){x, y, z}; }
static inline rtl_vec3 v3_add(rtl_vec3 a, rtl_vec3 b) { return v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline rtl_vec3 v3_sub(rtl_vec3 a, rtl_vec3 b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline rtl_vec3 v3_mul(rtl_vec3 a, rtl_vec3 b) { return v3(a.x * b.x, a.y * b.y, a.z * b.z); }
static inline rtl_vec3 v3_scale(rtl_vec3 a, rtl_real s) { return v3(a.x * s, a.y * s, a.z * s); }
static inline rtl_vec3 v3_neg(rtl_vec3 a) { return v3(-a.x, -a.y, -a.z); }
static inline rtl_real v3_dot(rtl_vec3 a, rtl_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline rtl_real v3_len(rtl_vec3 a) { return rtl_sqrt(v3_dot(a, a)); }
static inline rtl_vec3 v3_cross(rtl_vec3 a, rtl_vec3 b)
{
    return v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
/* a + b * s, the shape of every ray-point and offset computation. */
static inline rtl_vec3 v3_madd(rtl_vec3 a, rtl_vec3 b, rtl_real s)
{
    return v3(a.x + b.x * s, a.y + b.y * s, a.z + b.z * s);
}
/* A zero vector stays zero instead of turning into NaN. */
static inline rtl_vec3 v3_normalize(rtl_vec3 a)
{
    rtl_real l = v3_len(a);
    return l > RTL_R(0.0) ? v3_scale(a, RTL_R(1.0) / l) : a;
}
/* min and max as compare-and-select, which compile to single minss/maxss
 * instructions (fminf/fmaxf are library calls without -ffast-math). When
 * a is NaN the comparison is false and b is returned. */
static inline rtl_real rtl_minf(rtl_real a, rtl_real b) { return a < b ? a : b; }
static inline rtl_real rtl_maxf(rtl_real a, rtl_real b) { return a > b ? a : b; }
static inline rtl_vec3 v3_min(rtl_vec3 a, rtl_vec3 b)
{
    return v3(rtl_minf(a.x, b.x), rtl_minf(a.y, b.y), rtl_minf(a.z, b.z));
}
static inline rtl_vec3 v3_max(rtl_vec3 a, rtl_vec3 b)
{
    return v3(rtl_maxf(a.x, b.x), rtl_maxf(a.y, b.y), rtl_maxf(a.z, b.z));
}
static inline rtl_real v3_comp(rtl_vec3 a, int axis) { return axis == 0 ? a.x : axis == 1 ? a.y : a.z; }
static inline int v3_isfinite(rtl_vec3 a) { return isfinite(a.x) && isfinite(a.y) && isfinite(a.z); }
/* A real's bits as an integer and back: reals of one sign are ordered as
 * their bits are, so adding k to the bits steps k reals away from 0. The
 * float pair serves math/fast.h's bit tricks whatever rtl_real is. memcpy
 * compiles to a register move. */
#define RTL_PUN(name, From, To)                                                                                        \
    static inline To name(From x)                                                                                      \
    {                                                                                                                  \
        To y;                                                                                                          \
        memcpy(&y, &x, sizeof y);                                                                                      \
        return y;                                                                                                      \
    }
RTL_PUN(rtl_real_to_bits, rtl_real, rtl_real_bits)
RTL_PUN(rtl_bits_to_real, rtl_real_bits, rtl_real)
RTL_PUN(rtl_float_bits, float, uint32_t)
RTL_PUN(rtl_bits_float, uint32_t, float)
#undef RTL_PUN
/* The next real above t >= 0 (nextafter(t, INFINITY) without the libm
 * call): lets "t <= best" be tested as "t < next_up(best)". */
static inline rtl_real rtl_next_up(rtl_real t)
{
    if (!(t < INFINITY))
        return t;
    return t == RTL_R(0.0) ? rtl_bits_to_real(1u) : rtl_bits_to_real(rtl_real_to_bits(t) + 1u);
}

/* Mirror direction d about unit normal n. */
/* Two unit vectors u, v with (u, v, n) orthonormal, for unit n: the
 * course's construction (n with its smallest-magnitude component set to 1,
 * crossed with n), which fixes how an area light's square and a glossy
 * lobe's offsets turn about n. */
static inline void v3_basis(rtl_vec3 n, rtl_vec3 *u, rtl_vec3 *v)
{
    rtl_vec3 a = v3(rtl_fabs(n.x), rtl_fabs(n.y), rtl_fabs(n.z)), np = n;
    if (a.x <= a.y && a.x <= a.z)
        np.x = RTL_R(1.0);
    else if (a.y <= a.z)
        np.y = RTL_R(1.0);
    else
        np.z = RTL_R(1.0);
    *u = v3_normalize(v3_cross(n, np));
    *v = v3_cross(n, *u);
}

static inline rtl_vec3 v3_reflect(rtl_vec3 d, rtl_vec3 n) { return v3_madd(d, n, -RTL_R(2.0) * v3_dot(d, n)); }

#endif
