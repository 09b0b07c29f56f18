/* What vector instructions this CPU has, asked once at run time: the
 * build targets baseline x86-64, and the SIMD kernels (bvh-wide) are
 * chosen from the answer. */
#ifndef RTL_CPU_H
#define RTL_CPU_H

typedef enum rtl_isa { RTL_ISA_SSE, RTL_ISA_AVX2, RTL_ISA_AVX512, RTL_ISA_COUNT } rtl_isa;

/* "sse", "avx2", "avx512". */
const char *rtl_isa_name(rtl_isa isa);

/* 1 when the CPU runs isa (AVX2: with FMA; AVX-512: AVX2 and its F, VL and
 * DQ subsets). Everything is 0 on a machine that is not x86-64, where no SIMD
 * kernel is built. */
int rtl_cpu_has(rtl_isa isa);

/* The widest set the CPU has, or -1 off x86-64. */
int rtl_cpu_best(void);

/* The features a set's code is compiled for: what rtl_cpu_has asks the CPU
 * for, in one list, so that no kernel uses an instruction its check did
 * not ask about. (DQ gives AVX-512 its 64-bit multiplies, the samplers'
 * hashes: without it each was five 32-bit multiplies and shifts. POPCNT
 * counts the kernels' mask bits: GCC's avx2 implies it, clang's does not.) FMA
 * changes no result: the build never contracts (-ffp-contract=off). */
#define RTL_AVX2_FEATURES "avx2,fma,popcnt"
#define RTL_AVX512_FEATURES "avx2,fma,popcnt,avx512f,avx512vl,avx512dq"
/* A function compiled for a set. */
#define RTL_TARGET(features) __attribute__((target(features)))
/* Every function between the two compiled for a set. */
#define RTL_PRAGMA(x) _Pragma(#x)
#ifdef __clang__
#define RTL_TARGET_PUSH(features)                                                                                      \
    RTL_PRAGMA(clang attribute push(__attribute__((target(features))), apply_to = function))
#define RTL_TARGET_POP RTL_PRAGMA(clang attribute pop)
#else
#define RTL_TARGET_PUSH(features) RTL_PRAGMA(GCC push_options) RTL_PRAGMA(GCC target(features))
#define RTL_TARGET_POP RTL_PRAGMA(GCC pop_options)
#endif

#endif
