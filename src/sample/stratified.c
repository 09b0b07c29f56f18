/* stratified: jittered strata, shuffled per dimension (the course's
 * sampler and the default). Sample i lies in stratum perm_d(i) of
 * dimension d, perm_d a random permutation of the pixel's strata
 * (rtl_permute), jittered within it: a square count takes a sqrt(N) x
 * sqrt(N) grid in 2D, any other N strata along each axis (a Latin
 * hypercube). */
#include "sample/hash.h"
#include "sample/strata.h"

/* x / d for x < 2^21 and d <= 2^21, with magic = floor(2^42 / d) + 1
 * (rtl_pixel_sampler.root_magic): the error x (magic - 2^42 / d) / 2^42
 * stays below 1/d. */
static inline uint32_t div_by(uint32_t x, uint64_t magic) { return (uint32_t)(((uint64_t)x * magic) >> 42); }

static rtl_real stratified_1d(const rtl_pixel_sampler *s, uint32_t dim)
{
    uint64_t k = rtl_dim_key(s, dim);
    uint32_t stratum = rtl_strata_permute(s->strata, s->index, s->spp, (uint32_t)k);
    return ((rtl_real)stratum + rtl_unit24(rtl_mix64(k + s->index))) * s->inv_spp;
}

static void stratified_2d(const rtl_pixel_sampler *s, uint32_t dim, rtl_real *a, rtl_real *b)
{
    uint64_t k = rtl_dim_key(s, dim);
    /* Both jitters from one hash: its top 24 bits and the 24 below them. */
    uint64_t h = rtl_mix64(k + s->index);
    rtl_real ja = rtl_unit24(h), jb = rtl_unit24(h << 24);
    if (s->root) {
        uint32_t cell = rtl_strata_permute(s->strata, s->index, s->spp, (uint32_t)k), row = div_by(cell, s->root_magic);
        *a = ((rtl_real)(cell - row * s->root) + ja) * s->inv_root;
        *b = ((rtl_real)row + jb) * s->inv_root;
        return;
    }
    *a = ((rtl_real)rtl_strata_permute(s->strata, s->index, s->spp, (uint32_t)k) + ja) * s->inv_spp;
    *b = ((rtl_real)rtl_strata_permute(s->strata, s->index, s->spp, (uint32_t)(k >> 32)) + jb) * s->inv_spp;
}

const rtl_sampler_type rtl_sampler_stratified = {
    .name = "stratified",
    .description = "jittered strata, shuffled per dimension (sqrt(N) x sqrt(N) in 2D; the course's; default)",
    .get1d = stratified_1d,
    .get2d = stratified_2d,
};
