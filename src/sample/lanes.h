/* The samplers' arithmetic on 16 lanes at once, written with GCC's vector
 * extensions so that one source serves every instruction set: the
 * functions here are inlined into wrappers compiled for SSE2 (every
 * x86-64), AVX2 and AVX-512, chosen at run time (util/cpu.h), as
 * bvh-wide's kernels are. Each lane does the scalar code's operations in
 * its order, so a lane's value is the scalar value. Internal to
 * src/sample. */
#ifndef RTL_SAMPLE_LANES_H
#define RTL_SAMPLE_LANES_H

#include <stdint.h>

#include "math/real.h"
#include "sample/hash.h"

/* Every function here taking or returning lanes is always inlined: a
 * 64-byte vector is passed in a zmm register by a function compiled for
 * AVX-512 and in memory by one compiled without, so an out-of-line copy
 * called from another set's wrapper reads garbage (the sanitizer build,
 * which inlines less, crashed so). Never passed across a call, the ABI
 * GCC warns of is never used. */
#define RTL_LANES_INLINE __attribute__((always_inline))
#pragma GCC diagnostic ignored "-Wpsabi"

enum { RTL_LANES = 16, RTL_LANES_ALL = (1 << RTL_LANES) - 1 };

typedef uint32_t rtl_u32v __attribute__((vector_size(4 * RTL_LANES)));
typedef int32_t rtl_i32v __attribute__((vector_size(4 * RTL_LANES)));
typedef uint64_t rtl_u64v __attribute__((vector_size(4 * RTL_LANES))); /* half the lanes */
typedef rtl_real rtl_realv __attribute__((vector_size(sizeof(rtl_real) * RTL_LANES)));

/* Kensler's permutation's steps (rtl_permute), on a uint32_t or on lanes:
 * each invertible modulo w + 1 (xor with a shift of itself,
 * multiplication by an odd number, xor and addition of a constant, all
 * masked). (1 | key >> 27) * 0x6935fa69 is two multiplications in one:
 * multiplication modulo 2^32 is associative. */
#define RTL_PERMUTE_STEPS(i, key, w)                                                                                   \
    do {                                                                                                               \
        (i) ^= (key), (i) *= 0xe170893du, (i) ^= (key) >> 16, (i) ^= ((i) & (w)) >> 4, (i) ^= (key) >> 8;             \
        (i) *= 0x0929eb3fu, (i) ^= (key) >> 23, (i) ^= ((i) & (w)) >> 1, (i) *= (1u | (key) >> 27) * 0x6935fa69u;      \
        (i) ^= ((i) & (w)) >> 11, (i) *= 0x74dcb303u, (i) ^= ((i) & (w)) >> 2, (i) *= 0x9e501cc3u;                     \
        (i) ^= ((i) & (w)) >> 2, (i) *= 0xc860a3dfu, (i) &= (w), (i) ^= (i) >> 5;                                      \
    } while (0)

/* The smallest 2^k - 1 at or above n - 1. */
static inline uint32_t rtl_permute_mask(uint32_t n)
{
    uint32_t w = n > 1 ? n - 1 : 0;
    w |= w >> 1, w |= w >> 2, w |= w >> 4, w |= w >> 8, w |= w >> 16;
    return w;
}

/* All ones in the lanes where x < y, for x and y below 2^31 (the samplers'
 * counts are at most 2^21: render.c), from a subtraction's sign: GCC 12
 * lowers a comparison of vectors wider than the target's registers
 * (AVX2's 8 lanes, SSE's 4) one lane at a time, through the stack, where
 * it splits sums and shifts into whole registers; the comparisons were a
 * third of the stratified sampler's instructions on AVX2 (callgrind). */
static inline RTL_LANES_INLINE rtl_i32v rtl_lanes_below(rtl_u32v x, uint32_t y) { return (rtl_i32v)(x - y) >> 31; }

/* All ones in the lanes whose bit of `lanes` is set, with no comparison
 * (rtl_lanes_below): a set bit's value plus 2^31 - 1 has the sign bit. */
static inline RTL_LANES_INLINE rtl_i32v rtl_lanes_of(unsigned lanes)
{
    const rtl_u32v bit = {1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096, 8192, 16384, 32768};
    return (rtl_i32v)((bit & lanes) + 0x7fffffffu) >> 31;
}

static inline RTL_LANES_INLINE int rtl_lanes_any(rtl_i32v m)
{
    rtl_u64v q = (rtl_u64v)m;
    uint64_t r = 0;
    for (int k = 0; k < RTL_LANES / 2; k++)
        r |= q[k];
    return r != 0;
}

/* rtl_permute(i[k], n, key[k]) in the lanes of `todo` (n > 1, i < n
 * there); the others' values are left unspecified. A lane's walk goes on
 * until it lands below n; only the lanes asked for are walked, since the
 * walk from beyond n may never land. */
static inline RTL_LANES_INLINE rtl_u32v rtl_permute_lanes(rtl_u32v i, rtl_u32v key, uint32_t n, rtl_i32v todo)
{
    const uint32_t w = rtl_permute_mask(n);
    rtl_u32v got = i;
    while (rtl_lanes_any(todo)) {
        RTL_PERMUTE_STEPS(i, key, w);
        rtl_i32v land = rtl_lanes_below(i, n) & todo;
        got = (got & ~(rtl_u32v)land) | (i & (rtl_u32v)land);
        todo &= ~land;
    }
    got += key & (n - 1); /* the rotation, as rtl_permute's */
    got -= ~(rtl_u32v)rtl_lanes_below(got, n) & n;
    got -= ~(rtl_u32v)rtl_lanes_below(got, n) & n;
    return got;
}

/* SplitMix64's finaliser (hash.h's rtl_mix64) on 8 lanes. */
static inline RTL_LANES_INLINE rtl_u64v rtl_mix64_lanes(rtl_u64v x)
{
    RTL_MIX64_STEPS(x);
    return x;
}

/* The low 32 bits of 16 64-bit lanes, lanes 0-7 from lo, 8-15 from hi. */
static inline RTL_LANES_INLINE rtl_u32v rtl_lanes_low32(rtl_u64v lo, rtl_u64v hi)
{
    return __builtin_shufflevector((rtl_u32v)lo, (rtl_u32v)hi, 0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28,
                                   30);
}

/* hash.h's rtl_unit24 of 16 hashes: their top 24 bits as a fraction. */
static inline RTL_LANES_INLINE rtl_realv rtl_unit24_lanes(rtl_u64v lo, rtl_u64v hi)
{
    rtl_i32v top = (rtl_i32v)rtl_lanes_low32(lo >> 40, hi >> 40);
    return __builtin_convertvector(top, rtl_realv) * (RTL_R(1.0) / RTL_R(16777216.0));
}

#endif
