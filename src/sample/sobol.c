/* sobol: the first two dimensions of the Sobol sequence (a (0, 2)-sequence
 * in base 2) in every 2D dimension, Owen-scrambled, each dimension's point
 * indices shuffled by an Owen scramble of their own (Burley, "Practical
 * Hash-based Owen Scrambling", JCGT 2020): stratified in every power-of-two
 * elementary interval of each 2D dimension, and decorrelated across them. */
#include "sample/hash.h"

static inline uint32_t reverse_bits(uint32_t x)
{
    x = (x >> 16) | (x << 16);
    x = ((x & 0xff00ff00u) >> 8) | ((x & 0x00ff00ffu) << 8);
    x = ((x & 0xf0f0f0f0u) >> 4) | ((x & 0x0f0f0f0fu) << 4);
    x = ((x & 0xccccccccu) >> 2) | ((x & 0x33333333u) << 2);
    return ((x & 0xaaaaaaaau) >> 1) | ((x & 0x55555555u) << 1);
}

/* A nested uniform (Owen) scramble of the bits of x, highest first: the
 * Laine-Karras style hash of the reversed bits, in which each bit is
 * flipped by a hash of the bits above it alone. */
static inline uint32_t owen_scramble(uint32_t x, uint32_t seed)
{
    x = reverse_bits(x);
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return reverse_bits(x);
}

/* Sobol's second dimension: direction numbers from the primitive
 * polynomial x + 1 (v_k = v_{k-1} ^ v_{k-1} >> 1), as bits of a fraction. */
static inline uint32_t sobol_second(uint32_t i)
{
    uint32_t x = 0;
    for (uint32_t v = 1u << 31; i; i >>= 1, v ^= v >> 1)
        if (i & 1)
            x ^= v;
    return x;
}

static rtl_real sobol_1d(const rtl_pixel_sampler *s, uint32_t dim)
{
    uint64_t k = rtl_dim_key(s, dim);
    uint32_t i = owen_scramble(s->index, (uint32_t)k);
    return rtl_unit32(owen_scramble(reverse_bits(i), (uint32_t)(k >> 32)));
}

static void sobol_2d(const rtl_pixel_sampler *s, uint32_t dim, rtl_real *a, rtl_real *b)
{
    uint64_t k = rtl_dim_key(s, dim), k2 = rtl_mix64(k);
    uint32_t i = owen_scramble(s->index, (uint32_t)k);
    *a = rtl_unit32(owen_scramble(reverse_bits(i), (uint32_t)(k >> 32)));
    *b = rtl_unit32(owen_scramble(sobol_second(i), (uint32_t)k2));
}

const rtl_sampler_type rtl_sampler_sobol = {
    .name = "sobol",
    .description = "Owen-scrambled Sobol (0,2) points in every 2D dimension, indices shuffled per dimension",
    .get1d = sobol_1d,
    .get2d = sobol_2d,
};
