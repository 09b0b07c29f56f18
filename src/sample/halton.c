/* halton: the Halton points of bases 2 and 3 (base 2 for 1D dimensions)
 * in every dimension, each digit scrambled by a random permutation per
 * digit position, pixel and dimension (pbrt's PermuteDigits), and the
 * pixel's point indices shuffled per dimension so that dimensions are
 * decorrelated ("padded", as pbrt's padded samplers): every dimension gets
 * the best-distributed bases instead of the large primes a plain Halton
 * sequence gives its later dimensions. Only the digits that tell a pixel's
 * n points apart are permuted; below them a uniform jitter stands for the
 * permuted zeros a full-precision scramble would give (they are uniform
 * too). */
#include "sample/hash.h"
#include "sample/strata.h"

/* Base 2: a permutation of a binary digit is an xor with a random bit, so
 * the k digits are the reversed index xor k random bits. */
static rtl_real scrambled_base2(uint32_t i, uint32_t n, uint64_t key, uint64_t point)
{
    uint32_t k = 1;
    while (k < 31 && (1u << k) < n)
        k++;
    uint32_t digits = (rtl_reverse_bits(i) >> (32 - k)) ^ ((uint32_t)key & ((1u << k) - 1));
    return ((rtl_real)digits + rtl_unit24(point)) / (rtl_real)(1u << k);
}

/* Base 3: digit j's permutation is one of the six of {0, 1, 2}, chosen by
 * three bits of one hash. */
static rtl_real scrambled_base3(uint32_t i, uint32_t n, uint64_t key, uint64_t point)
{
    static const unsigned char perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    double v = 0.0, scale = 1.0 / 3.0;
    uint32_t span = 1;
    for (uint32_t j = 0; j < 20 && (span < n || j == 0); j++, span *= 3, scale /= 3.0) {
        v += scale * perms[(key >> (3 * j)) % 6][i % 3];
        i /= 3;
    }
    v += scale * 3.0 * (double)rtl_unit24(point);
    rtl_real r = (rtl_real)v;
    return r < RTL_R(1.0) ? r : RTL_R(1.0) - RTL_REAL_EPSILON / RTL_R(2.0);
}

static rtl_real halton_1d(const rtl_pixel_sampler *s, uint32_t dim)
{
    uint64_t k = rtl_dim_key(s, dim);
    uint32_t i = rtl_strata_permute(rtl_strata_for(s, dim), s->index, s->spp, (uint32_t)k);
    return scrambled_base2(i, s->spp, rtl_mix64(k + 1), rtl_mix64(k + s->index));
}

static void halton_2d(const rtl_pixel_sampler *s, uint32_t dim, rtl_real *a, rtl_real *b)
{
    uint64_t k = rtl_dim_key(s, dim);
    uint32_t i = rtl_strata_permute(rtl_strata_for(s, dim), s->index, s->spp, (uint32_t)k);
    uint64_t point = rtl_mix64(k + s->index);
    *a = scrambled_base2(i, s->spp, rtl_mix64(k + 1), point);
    *b = scrambled_base3(i, s->spp, rtl_mix64(k + 2), point << 24);
}

const rtl_sampler_type rtl_sampler_halton = {
    .name = "halton",
    .description = "Halton points of bases 2 and 3, digits randomly permuted, padded per dimension",
    .get1d = halton_1d,
    .get2d = halton_2d,
};
