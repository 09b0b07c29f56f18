/* Bit counts without a library call: the build targets baseline x86-64,
 * where __builtin_popcount is a call to libgcc's __popcountdi2 (27 calls
 * in the library, in the render's and the SSE kernels' hot loops). Code
 * compiled for a set with POPCNT (AVX2 and up: GCC defines __POPCNT__
 * under the kernels' target pragma) takes the instruction. */
#ifndef RTL_BITS_H
#define RTL_BITS_H

static inline int rtl_popcount(unsigned x)
{
#ifdef __POPCNT__
    return __builtin_popcount(x);
#else
    x = x - ((x >> 1) & 0x55555555u);
    x = (x & 0x33333333u) + ((x >> 2) & 0x33333333u);
    return (int)((((x + (x >> 4)) & 0x0f0f0f0fu) * 0x01010101u) >> 24);
#endif
}

#endif
