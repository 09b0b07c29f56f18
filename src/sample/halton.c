/* halton: the Halton points of bases 2 and 3 (bases 2 for 1D dimensions)
 * in every dimension, each digit scrambled by a random permutation per
 * digit position, pixel and dimension (pbrt's PermuteDigits), and the
 * pixel's point indices shuffled per dimension so that dimensions are
 * decorrelated ("padded", as pbrt's padded samplers): every dimension gets
 * the best-distributed bases instead of the large primes a plain Halton
 * sequence gives its later dimensions. */
#include "sample/hash.h"

/* The radical inverse of i < n in base b, digit k permuted by rtl_permute
 * keyed by (key, k), over the digits that tell n points apart; below them
 * a uniform jitter stands for the permuted zeros a full-precision scramble
 * would give (they are uniform too), at the cost of one hash. */
static rtl_real scrambled_radical_inverse(uint32_t i, uint32_t n, uint32_t b, uint64_t key)
{
    double inv = 1.0 / b, scale = inv, v = 0.0;
    const uint64_t point = rtl_mix64(key ^ ((uint64_t)i + 1) * 0x5851f42d4c957f2dull);
    for (uint32_t k = 0, span = 1; span < n || k == 0; k++, span *= b, scale *= inv) {
        uint32_t digit = i % b;
        i /= b;
        v += scale * rtl_permute(digit, b, (uint32_t)rtl_mix64(key + k));
    }
    v += scale * b * (double)rtl_unit24(point);
    rtl_real r = (rtl_real)v;
    return r < RTL_R(1.0) ? r : RTL_R(1.0) - RTL_REAL_EPSILON / RTL_R(2.0);
}

static rtl_real halton_1d(const rtl_pixel_sampler *s, uint32_t dim)
{
    uint64_t k = rtl_dim_key(s, dim);
    return scrambled_radical_inverse(rtl_permute(s->index, s->spp, (uint32_t)k), s->spp, 2, k);
}

static void halton_2d(const rtl_pixel_sampler *s, uint32_t dim, rtl_real *a, rtl_real *b)
{
    uint64_t k = rtl_dim_key(s, dim);
    uint32_t i = rtl_permute(s->index, s->spp, (uint32_t)k);
    *a = scrambled_radical_inverse(i, s->spp, 2, rtl_mix64(k + 1));
    *b = scrambled_radical_inverse(i, s->spp, 3, rtl_mix64(k + 2));
}

const rtl_sampler_type rtl_sampler_halton = {
    .name = "halton",
    .description = "Halton points of bases 2 and 3, digits randomly permuted, padded per dimension",
    .get1d = halton_1d,
    .get2d = halton_2d,
};
