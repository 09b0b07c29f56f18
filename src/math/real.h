/* rtl_real: the type of every coordinate, distance and colour the
 * renderer computes with. float, or double where the core is compiled
 * with RTL_DOUBLE (librtlab_double, what the precision setting's "double"
 * runs): one source, two builds, as pbrt's Float. Literals are written
 * RTL_R(0.5) and maths functions rtl_sqrt() and the like, so that the
 * float build is token for token what it was written as. */
#ifndef RTL_REAL_H
#define RTL_REAL_H

#include <float.h>
#include <math.h>
#include <stdint.h>

#ifdef RTL_DOUBLE
typedef double rtl_real;
typedef uint64_t rtl_real_bits; /* a real's bits as an integer */
#define RTL_R(x) x
#define RTL_REAL_MAX DBL_MAX
#define RTL_REAL_EPSILON DBL_EPSILON
#define RTL_REAL_NAME "double"
#define RTL_REAL_FN(name) name
#else
typedef float rtl_real;
typedef uint32_t rtl_real_bits;
#define RTL_R(x) x##f
#define RTL_REAL_MAX FLT_MAX
#define RTL_REAL_EPSILON FLT_EPSILON
#define RTL_REAL_NAME "float"
#define RTL_REAL_FN(name) name##f
#endif

#define rtl_sqrt RTL_REAL_FN(sqrt)
#define rtl_fabs RTL_REAL_FN(fabs)
#define rtl_pow RTL_REAL_FN(pow)
#define rtl_exp RTL_REAL_FN(exp)
#define rtl_log RTL_REAL_FN(log)
#define rtl_log2 RTL_REAL_FN(log2)
#define rtl_exp2 RTL_REAL_FN(exp2)
#define rtl_floor RTL_REAL_FN(floor)
#define rtl_ceil RTL_REAL_FN(ceil)
#define rtl_round RTL_REAL_FN(round)
#define rtl_lround RTL_REAL_FN(lround)
#define rtl_trunc RTL_REAL_FN(trunc)
#define rtl_fmin RTL_REAL_FN(fmin)
#define rtl_fmax RTL_REAL_FN(fmax)
#define rtl_tan RTL_REAL_FN(tan)
#define rtl_sin RTL_REAL_FN(sin)
#define rtl_cos RTL_REAL_FN(cos)
#define rtl_atan RTL_REAL_FN(atan)
#define rtl_acos RTL_REAL_FN(acos)
#define rtl_atan2 RTL_REAL_FN(atan2)
#define rtl_copysign RTL_REAL_FN(copysign)
#define rtl_nextafter RTL_REAL_FN(nextafter)

/* floor(x) as an integer, without libm's call (the build targets baseline
 * x86-64, which has no rounding instruction, so floor is a call): a
 * truncation, one less below zero; the same value wherever (long)floor(x)
 * is defined. For lattice and texel indices. */
static inline long rtl_floor_long(double x)
{
    long i = (long)x;
    return (double)i > x ? i - 1 : i;
}

#endif
