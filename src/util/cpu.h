/* What vector instructions this CPU has, asked once at run time: the
 * build targets baseline x86-64, and the SIMD kernels (bvh-wide) are
 * chosen from the answer. */
#ifndef RTL_CPU_H
#define RTL_CPU_H

typedef enum rtl_isa { RTL_ISA_SSE, RTL_ISA_AVX2, RTL_ISA_AVX512, RTL_ISA_COUNT } rtl_isa;

/* "sse", "avx2", "avx512". */
const char *rtl_isa_name(rtl_isa isa);

/* 1 when the CPU runs isa (AVX2: with FMA; AVX-512: AVX2 and its F and VL
 * subsets). Everything is 0 on a machine that is not x86-64, where no SIMD
 * kernel is built. */
int rtl_cpu_has(rtl_isa isa);

/* The widest set the CPU has, or -1 off x86-64. */
int rtl_cpu_best(void);

#endif
