#include "sample/sampler.h"

/* SplitMix64's finaliser (Steele, Lea and Flood): every input bit moves
 * every output bit, and it is a bijection, so distinct inputs never
 * collide before they are mixed into one another. */
static inline uint64_t mix64(uint64_t x)
{
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ull;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

static inline uint64_t dim_key(const rtl_pixel_sampler *s, uint32_t dim)
{
    return mix64(s->key ^ (((uint64_t)(s->correlated ? 0 : dim) + 1) * 0x9e3779b97f4a7c15ull));
}

/* 24 bits: the most a float holds below 1, and the same value in both
 * precisions, so that float and double renders draw the same samples. */
static inline rtl_real unit(uint64_t h) { return (rtl_real)(h >> 40) * (RTL_R(1.0) / RTL_R(16777216.0)); }

/* x / d for x < 2^21 and d <= 2^21 with magic = floor(2^42 / d) + 1:
 * the error x (magic - 2^42 / d) / 2^42 stays below 1/d. */
static inline uint32_t div_by(uint32_t x, uint64_t magic) { return (uint32_t)(((uint64_t)x * magic) >> 42); }
static inline uint64_t magic_of(uint32_t d) { return ((uint64_t)1 << 42) / d + 1; }

void rtl_sampler_start(rtl_pixel_sampler *s, uint64_t seed, uint64_t pixel, uint32_t spp, uint32_t index)
{
    spp = spp ? spp : 1;
    /* The same counts every sample of a pixel: worked out once. */
    if (s->spp != spp || !s->root_magic) {
        uint32_t root = 0;
        while ((root + 1) * (root + 1) <= spp)
            root++;
        s->spp = spp;
        s->root = root * root == spp ? root : 0;
        s->root_magic = magic_of(root ? root : 1);
        s->inv_spp = RTL_R(1.0) / (rtl_real)spp;
        s->inv_root = RTL_R(1.0) / (rtl_real)root;
    }
    s->key = mix64(mix64(seed + 0x632be59bd9b4e019ull) ^ pixel);
    s->index = index;
    s->correlated = 0;
    s->spawned = 0;
}

uint32_t rtl_permute(uint32_t i, uint32_t n, uint32_t key)
{
    if (n <= 1)
        return 0;
    uint32_t w0 = n - 1;
    uint32_t w = w0;
    w |= w >> 1, w |= w >> 2, w |= w >> 4, w |= w >> 8, w |= w >> 16;
    do {
        /* Each step is invertible modulo w + 1: xor with a shift of
         * itself, multiplication by an odd number, xor and addition of a
         * constant, all masked. */
        i ^= key;
        i *= 0xe170893du;
        i ^= key >> 16;
        i ^= (i & w) >> 4;
        i ^= key >> 8;
        i *= 0x0929eb3fu;
        i ^= key >> 23;
        i ^= (i & w) >> 1;
        i *= 1u | key >> 27;
        i *= 0x6935fa69u;
        i ^= (i & w) >> 11;
        i *= 0x74dcb303u;
        i ^= (i & w) >> 2;
        i *= 0x9e501cc3u;
        i ^= (i & w) >> 2;
        i *= 0xc860a3dfu;
        i &= w;
        i ^= i >> 5;
    } while (i >= n);
    /* A rotation by key (mod n) on top; i + (key & w) < 3n. */
    i += key & w0;
    i = i >= n ? i - n : i;
    return i >= n ? i - n : i;
}

rtl_real rtl_sample_1d(const rtl_pixel_sampler *s, uint32_t dim)
{
    uint64_t k = dim_key(s, dim);
    uint32_t stratum = rtl_permute(s->index, s->spp, (uint32_t)k);
    rtl_real jitter = unit(mix64(k + s->index));
    return ((rtl_real)stratum + jitter) * s->inv_spp;
}

void rtl_sample_2d(const rtl_pixel_sampler *s, uint32_t dim, rtl_real *a, rtl_real *b)
{
    uint64_t k = dim_key(s, dim);
    /* Both jitters from one hash: its top 24 bits and the 24 below them. */
    uint64_t h = mix64(k + s->index);
    rtl_real ja = unit(h), jb = unit(h << 24);
    if (s->root) {
        uint32_t cell = rtl_permute(s->index, s->spp, (uint32_t)k), row = div_by(cell, s->root_magic);
        *a = ((rtl_real)(cell - row * s->root) + ja) * s->inv_root;
        *b = ((rtl_real)row + jb) * s->inv_root;
        return;
    }
    *a = ((rtl_real)rtl_permute(s->index, s->spp, (uint32_t)k) + ja) * s->inv_spp;
    *b = ((rtl_real)rtl_permute(s->index, s->spp, (uint32_t)(k >> 32)) + jb) * s->inv_spp;
}

rtl_real rtl_sample_hash(uint64_t key, uint64_t index, uint32_t dim)
{
    return unit(mix64(mix64(key ^ index) + dim));
}
