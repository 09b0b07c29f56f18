/* sobol: the first two dimensions of the Sobol sequence (a (0, 2)-sequence
 * in base 2) in every 2D dimension, Owen-scrambled, each dimension's point
 * indices shuffled by an Owen scramble of their own (Burley, "Practical
 * Hash-based Owen Scrambling", JCGT 2020): stratified in every power-of-two
 * elementary interval of each 2D dimension, and decorrelated across them. */
#include <pthread.h>

#include "sample/hash.h"

/* A nested uniform (Owen) scramble of the bits of x, highest first: the
 * Laine-Karras style hash of the reversed bits, in which each bit is
 * flipped by a hash of the bits above it alone. */
static inline uint32_t owen_scramble(uint32_t x, uint32_t seed)
{
    x = rtl_reverse_bits(x);
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return rtl_reverse_bits(x);
}

/* Sobol's second dimension: direction numbers from the primitive
 * polynomial x + 1 (v_k = v_{k-1} ^ v_{k-1} >> 1), as bits of a fraction.
 * The map is linear over GF(2), so it is the xor of one table entry per
 * byte of i: four loads instead of a loop over i's 32 bits (the shuffled
 * indices use them all). */
static uint32_t second_bytes[4][256];
static pthread_once_t second_once = PTHREAD_ONCE_INIT;

static void second_bytes_make(void)
{
    uint32_t v[32];
    v[0] = 1u << 31;
    for (int k = 1; k < 32; k++)
        v[k] = v[k - 1] ^ (v[k - 1] >> 1);
    for (int b = 0; b < 4; b++)
        for (uint32_t x = 0; x < 256; x++) {
            uint32_t y = 0;
            for (int j = 0; j < 8; j++)
                if (x >> j & 1)
                    y ^= v[8 * b + j];
            second_bytes[b][x] = y;
        }
}

static inline uint32_t sobol_second(uint32_t i)
{
    return second_bytes[0][i & 0xff] ^ second_bytes[1][i >> 8 & 0xff] ^ second_bytes[2][i >> 16 & 0xff] ^
           second_bytes[3][i >> 24];
}

static rtl_real sobol_1d(const rtl_pixel_sampler *s, uint32_t dim)
{
    uint64_t k = rtl_dim_key(s, dim);
    uint32_t i = owen_scramble(s->index, (uint32_t)k);
    return rtl_unit32(owen_scramble(rtl_reverse_bits(i), (uint32_t)(k >> 32)));
}

static void sobol_2d(const rtl_pixel_sampler *s, uint32_t dim, rtl_real *a, rtl_real *b)
{
    pthread_once(&second_once, second_bytes_make);
    uint64_t k = rtl_dim_key(s, dim), k2 = rtl_mix64(k);
    uint32_t i = owen_scramble(s->index, (uint32_t)k);
    *a = rtl_unit32(owen_scramble(rtl_reverse_bits(i), (uint32_t)(k >> 32)));
    *b = rtl_unit32(owen_scramble(sobol_second(i), (uint32_t)k2));
}

const rtl_sampler_type rtl_sampler_sobol = {
    .name = "sobol",
    .description = "Owen-scrambled Sobol (0,2) points in every 2D dimension, indices shuffled per dimension",
    .get1d = sobol_1d,
    .get2d = sobol_2d,
};
