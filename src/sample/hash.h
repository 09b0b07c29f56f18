/* The hashing every sampler draws from: a pure function of its inputs. */
#ifndef RTL_SAMPLE_HASH_H
#define RTL_SAMPLE_HASH_H

#include <stdint.h>

#include "sample/sampler.h"

/* SplitMix64's finaliser (Steele, Lea and Flood): every input bit moves
 * every output bit, and it is a bijection, so distinct inputs never
 * collide before they are mixed into one another. Its steps on a
 * uint64_t or on lanes (sample/lanes.h). */
#define RTL_MIX64_STEPS(x)                                                                                            \
    ((x) ^= (x) >> 30, (x) *= 0xbf58476d1ce4e5b9ull, (x) ^= (x) >> 27, (x) *= 0x94d049bb133111ebull, (x) ^= (x) >> 31)

static inline uint64_t rtl_mix64(uint64_t x)
{
    RTL_MIX64_STEPS(x);
    return x;
}

/* What the key of a dimension of a pixel's samples hashes; under the
 * correlated-samples bug every dimension has dimension 0's. */
static inline uint64_t rtl_dim_salt(int correlated, uint32_t dim)
{
    return ((uint64_t)(correlated ? 0 : dim) + 1) * 0x9e3779b97f4a7c15ull;
}
static inline uint64_t rtl_dim_seed(const rtl_pixel_sampler *s, uint32_t dim)
{
    return s->key ^ rtl_dim_salt(s->correlated, dim);
}

/* The key of a dimension of a pixel's samples. */
static inline uint64_t rtl_dim_key(const rtl_pixel_sampler *s, uint32_t dim) { return rtl_mix64(rtl_dim_seed(s, dim)); }

/* x's bits in reverse order: a base-2 radical inverse as a fraction's bits. */
static inline uint32_t rtl_reverse_bits(uint32_t x)
{
    x = (x >> 16) | (x << 16);
    x = ((x & 0xff00ff00u) >> 8) | ((x & 0x00ff00ffu) << 8);
    x = ((x & 0xf0f0f0f0u) >> 4) | ((x & 0x0f0f0f0fu) << 4);
    x = ((x & 0xccccccccu) >> 2) | ((x & 0x33333333u) << 2);
    return ((x & 0xaaaaaaaau) >> 1) | ((x & 0x55555555u) << 1);
}

/* The top 24 bits of h in [0, 1): the most a float holds below 1, and the
 * same value in both precisions, so that float and double renders draw
 * the same samples. */
static inline rtl_real rtl_unit24(uint64_t h) { return (rtl_real)(h >> 40) * (RTL_R(1.0) / RTL_R(16777216.0)); }

/* A 32-bit fraction (bits of the binary point's right) in [0, 1), rounded
 * down to 24 bits as rtl_unit24. */
static inline rtl_real rtl_unit32(uint32_t x) { return rtl_unit24((uint64_t)x << 32); }

#endif
