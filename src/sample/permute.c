/* Kensler's permutation (sampler.h's rtl_permute), which the samplers
 * shuffle their strata and digits with, one index at a time and every
 * index at once (rtl_permute_fill): apart from sampler.c, whose table
 * lists the samplers. */
#include "sample/lanes.h"
#include "sample/sampler.h"
#include "util/cpu.h"

uint32_t rtl_permute(uint32_t i, uint32_t n, uint32_t key)
{
    if (n <= 1)
        return 0;
    const uint32_t w = rtl_permute_mask(n);
    do
        RTL_PERMUTE_STEPS(i, key, w);
    while (i >= n);
    /* A rotation by key (mod n) on top; i + (key & (n - 1)) < 2n. */
    i += key & (n - 1);
    i = i >= n ? i - n : i;
    return i >= n ? i - n : i;
}

/* ---- every index at once ------------------------------------------------ */

static inline RTL_LANES_INLINE void fill_lanes(uint32_t n, uint32_t key, uint32_t *out)
{
    rtl_u32v lane, keys;
    for (int k = 0; k < RTL_LANES; k++)
        lane[k] = (uint32_t)k, keys[k] = key;
    for (uint32_t i0 = 0; i0 < n; i0 += RTL_LANES) {
        rtl_u32v i = lane + i0;
        rtl_u32v got = rtl_permute_lanes(i, keys, n, rtl_lanes_below(i, n));
        __builtin_memcpy(out + i0, &got, sizeof got);
    }
}

/* One wrapper per instruction set, the same source in each. */
static void fill_sse(uint32_t n, uint32_t key, uint32_t *out) { fill_lanes(n, key, out); }
#if defined(__x86_64__)
RTL_TARGET(RTL_AVX2_FEATURES) static void fill_avx2(uint32_t n, uint32_t key, uint32_t *out)
{
    fill_lanes(n, key, out);
}
RTL_TARGET(RTL_AVX512_FEATURES) static void fill_avx512(uint32_t n, uint32_t key, uint32_t *out)
{
    fill_lanes(n, key, out);
}
#endif

int rtl_permute_fill(int isa, uint32_t n, uint32_t key, uint32_t *out)
{
    if (n <= 1) {
        out[0] = 0;
        return RTL_ISA_SSE;
    }
#if defined(__x86_64__)
    if (isa >= RTL_ISA_AVX512 && rtl_cpu_has(RTL_ISA_AVX512))
        return fill_avx512(n, key, out), RTL_ISA_AVX512;
    if (isa >= RTL_ISA_AVX2 && rtl_cpu_has(RTL_ISA_AVX2))
        return fill_avx2(n, key, out), RTL_ISA_AVX2;
#else
    (void)isa;
#endif
    fill_sse(n, key, out);
    return RTL_ISA_SSE;
}
