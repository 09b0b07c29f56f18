/* bvh-wide's traversal kernels, compiled six times from one source
 * (bvh_wide_kernel.h): for SSE2, which every x86-64 has, and for AVX2 and
 * AVX-512, which the build does not assume, each over float nodes and over
 * compressed ones (bvh-wide-q); bvh_wide.c picks one at run time from
 * what the CPU reports. */
#include <immintrin.h>
#include <string.h>

#include "accel/bvh_wide.h"
#include "accel/prim.h"
#include "util/bits.h"
#include "util/cpu.h"

#define WIDE_512 0
#define WIDE_Q 0
#define WIDE_AVX 0
#define KERNEL(name) name##_sse
#include "accel/bvh_wide_kernel.h"
#undef KERNEL
#undef WIDE_AVX
const rtl_wide_kernels rtl_wide_sse = {"sse", closest_sse, any_sse, closest_n_sse, any_n_sse};
#undef WIDE_Q
#define WIDE_Q 1
#define WIDE_AVX 0
#define KERNEL(name) name##_sse_q
#include "accel/bvh_wide_kernel.h"
#undef KERNEL
#undef WIDE_AVX
#undef WIDE_Q
const rtl_wide_kernels rtl_wide_sse_q = {"sse", closest_sse_q, any_sse_q, closest_n_sse_q, any_n_sse_q};

RTL_TARGET_PUSH(RTL_AVX2_FEATURES)
#define WIDE_AVX 1
#define WIDE_Q 0
#define KERNEL(name) name##_avx2
#include "accel/bvh_wide_kernel.h"
#undef KERNEL
#undef WIDE_Q
#define WIDE_Q 1
#define KERNEL(name) name##_avx2_q
#include "accel/bvh_wide_kernel.h"
#undef KERNEL
#undef WIDE_Q
#undef WIDE_AVX
RTL_TARGET_POP
const rtl_wide_kernels rtl_wide_avx2 = {"avx2", closest_avx2, any_avx2, closest_n_avx2, any_n_avx2};
const rtl_wide_kernels rtl_wide_avx2_q = {"avx2", closest_avx2_q, any_avx2_q, closest_n_avx2_q, any_n_avx2_q};

/* The AVX2 kernels again with AVX-512's encoding: 32 vector registers and
 * masked compares for the compiler to use. */
RTL_TARGET_PUSH(RTL_AVX512_FEATURES)
#undef WIDE_512
#define WIDE_512 1
#define WIDE_AVX 1
#define WIDE_Q 0
#define KERNEL(name) name##_avx512
#include "accel/bvh_wide_kernel.h"
#undef KERNEL
#undef WIDE_Q
#define WIDE_Q 1
#define KERNEL(name) name##_avx512_q
#include "accel/bvh_wide_kernel.h"
#undef KERNEL
#undef WIDE_Q
#undef WIDE_AVX
#undef WIDE_512
RTL_TARGET_POP
const rtl_wide_kernels rtl_wide_avx512 = {"avx512", closest_avx512, any_avx512, closest_n_avx512, any_n_avx512};
const rtl_wide_kernels rtl_wide_avx512_q = {"avx512", closest_avx512_q, any_avx512_q, closest_n_avx512_q, any_n_avx512_q};
