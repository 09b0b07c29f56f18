/* Four reals operated on at once: SSE on x86-64 (which every such CPU
 * has) for float, plain C elsewhere and for double (rtl_real, the
 * precision setting's double core). For the builders' inner loops over
 * boxes, where x, y, z (and a fourth lane that is ignored) go together. */
#ifndef RTL_FLOAT4_H
#define RTL_FLOAT4_H

#include <stdint.h>

#include "math/real.h"

#if defined(__SSE2__) && !defined(RTL_DOUBLE)
#include <emmintrin.h>

typedef __m128 rtl_f4;

static inline rtl_f4 f4_load(const float *p) { return _mm_loadu_ps(p); }
static inline void f4_store(float *p, rtl_f4 a) { _mm_storeu_ps(p, a); }
static inline rtl_f4 f4_set1(float x) { return _mm_set1_ps(x); }
static inline rtl_f4 f4_add(rtl_f4 a, rtl_f4 b) { return _mm_add_ps(a, b); }
static inline rtl_f4 f4_sub(rtl_f4 a, rtl_f4 b) { return _mm_sub_ps(a, b); }
static inline rtl_f4 f4_mul(rtl_f4 a, rtl_f4 b) { return _mm_mul_ps(a, b); }
static inline rtl_f4 f4_min(rtl_f4 a, rtl_f4 b) { return _mm_min_ps(a, b); }
static inline rtl_f4 f4_max(rtl_f4 a, rtl_f4 b) { return _mm_max_ps(a, b); }

/* Each lane clamped to [0, hi] (NaN: 0) and truncated to an integer. */
static inline void f4_bins(rtl_f4 a, int32_t hi, int32_t out[4])
{
    __m128 c = _mm_min_ps(_mm_max_ps(a, _mm_setzero_ps()), _mm_set1_ps((float)hi));
    _mm_storeu_si128((__m128i *)out, _mm_cvttps_epi32(c));
}

#else

typedef struct rtl_f4 {
    rtl_real v[4];
} rtl_f4;

static inline rtl_f4 f4_load(const rtl_real *p) { return (rtl_f4){{p[0], p[1], p[2], p[3]}}; }
static inline void f4_store(rtl_real *p, rtl_f4 a)
{
    for (int k = 0; k < 4; k++)
        p[k] = a.v[k];
}
static inline rtl_f4 f4_set1(rtl_real x) { return (rtl_f4){{x, x, x, x}}; }
#define RTL_F4_OP(name, expr)                                                                                          \
    static inline rtl_f4 name(rtl_f4 a, rtl_f4 b)                                                                      \
    {                                                                                                                  \
        rtl_f4 r;                                                                                                      \
        for (int k = 0; k < 4; k++) {                                                                                  \
            rtl_real x = a.v[k], y = b.v[k];                                                                              \
            r.v[k] = (expr);                                                                                           \
        }                                                                                                              \
        return r;                                                                                                      \
    }
RTL_F4_OP(f4_add, x + y)
RTL_F4_OP(f4_sub, x - y)
RTL_F4_OP(f4_mul, x * y)
/* As MINPS and MAXPS: the second operand when either is NaN. */
RTL_F4_OP(f4_min, x < y ? x : y)
RTL_F4_OP(f4_max, x > y ? x : y)
#undef RTL_F4_OP

static inline void f4_bins(rtl_f4 a, int32_t hi, int32_t out[4])
{
    for (int k = 0; k < 4; k++) {
        rtl_real x = a.v[k] > RTL_R(0.0) ? a.v[k] : RTL_R(0.0);
        out[k] = (int32_t)(x < (rtl_real)hi ? x : (rtl_real)hi);
    }
}

#endif

#endif
