/* stratified: jittered strata, shuffled per dimension (the course's
 * sampler and the default). Sample i lies in stratum perm_d(i) of
 * dimension d, perm_d a random permutation of the pixel's strata
 * (rtl_permute), jittered within it: a square count takes a sqrt(N) x
 * sqrt(N) grid in 2D, any other N strata along each axis (a Latin
 * hypercube). */
#include <string.h>

#include "sample/hash.h"
#include "sample/lanes.h"
#include "sample/strata.h"
#include "util/cpu.h"

/* x / d for x < 2^21 and d <= 2^21, with magic = floor(2^42 / d) + 1
 * (rtl_pixel_sampler.root_magic): the error x (magic - 2^42 / d) / 2^42
 * stays below 1/d. */
static inline uint32_t div_by(uint32_t x, uint64_t magic) { return (uint32_t)(((uint64_t)x * magic) >> 42); }

static rtl_real stratified_1d(const rtl_pixel_sampler *s, uint32_t dim)
{
    uint64_t k = rtl_dim_key(s, dim);
    uint32_t stratum = rtl_strata_permute(rtl_strata_for(s, dim), s->index, s->spp, (uint32_t)k);
    return ((rtl_real)stratum + rtl_unit24(rtl_mix64(k + s->index))) * s->inv_spp;
}

static void stratified_2d(const rtl_pixel_sampler *s, uint32_t dim, rtl_real *a, rtl_real *b)
{
    uint64_t k = rtl_dim_key(s, dim);
    /* Both jitters from one hash: its top 24 bits and the 24 below them. */
    uint64_t h = rtl_mix64(k + s->index);
    rtl_real ja = rtl_unit24(h), jb = rtl_unit24(h << 24);
    if (s->root) {
        uint32_t cell = rtl_strata_permute(rtl_strata_for(s, dim), s->index, s->spp, (uint32_t)k), row = div_by(cell, s->root_magic);
        *a = ((rtl_real)(cell - row * s->root) + ja) * s->inv_root;
        *b = ((rtl_real)row + jb) * s->inv_root;
        return;
    }
    *a = ((rtl_real)rtl_strata_permute(rtl_strata_for(s, dim), s->index, s->spp, (uint32_t)k) + ja) * s->inv_spp;
    *b = ((rtl_real)rtl_strata_permute(rtl_strata_for(s, dim), s->index, s->spp, (uint32_t)(k >> 32)) + jb) * s->inv_spp;
}

/* ---- 16 pixels' samples at once ---------------------------------------- */

/* The lanes' keys of dimension dim (rtl_dim_key), 8 to a half, where the
 * lanes agree on `correlated` (lanes_isa). Each half is built as one
 * vector: written a lane at a time, the keys went through the stack,
 * whose small stores a wide load cannot be forwarded from. */
static inline RTL_LANES_INLINE void dim_keys(const rtl_pixel_sampler *s, int correlated, uint32_t dim,
                                                           rtl_u64v *lo, rtl_u64v *hi)
{
    const uint64_t salt = rtl_dim_salt(correlated, dim);
    typedef uint64_t u64x2 __attribute__((vector_size(16)));
    typedef uint64_t u64x4 __attribute__((vector_size(32)));
#define PAIR(o) ((u64x2){s[o].key, s[o + 1].key})
#define QUAD(o) __builtin_shufflevector(PAIR(o), PAIR(o + 2), 0, 1, 2, 3)
#define KEYS(o) ((rtl_u64v)__builtin_shufflevector((u64x4)QUAD(o), (u64x4)QUAD(o + 4), 0, 1, 2, 3, 4, 5, 6, 7))
    *lo = rtl_mix64_lanes(KEYS(0) ^ salt), *hi = rtl_mix64_lanes(KEYS(RTL_LANES / 2) ^ salt);
#undef KEYS
#undef QUAD
#undef PAIR
}

/* rtl_permute(index, n, key) in the lanes of todo (0 where n <= 1). */
static inline RTL_LANES_INLINE rtl_u32v permute_index(uint32_t index, uint32_t n, rtl_u32v key,
                                                                    rtl_i32v todo)
{
    rtl_u32v i = {0};
    return n > 1 ? rtl_permute_lanes(i + index, key, n, todo) : i;
}

/* stratified_2d of each lane, as its scalar code does it. */
static inline RTL_LANES_INLINE void lanes_2d(const rtl_pixel_sampler *s, unsigned lanes, uint32_t dim,
                                                           rtl_real *a, rtl_real *b)
{
    const rtl_pixel_sampler *s0 = &s[__builtin_ctz(lanes)];
    rtl_u64v klo, khi;
    dim_keys(s, s0->correlated, dim, &klo, &khi);
    rtl_u64v hlo = rtl_mix64_lanes(klo + s0->index), hhi = rtl_mix64_lanes(khi + s0->index);
    rtl_realv ja = rtl_unit24_lanes(hlo, hhi), jb = rtl_unit24_lanes(hlo << 24, hhi << 24), va, vb;
    rtl_i32v todo = rtl_lanes_of(lanes);
    rtl_u32v cell = permute_index(s0->index, s0->spp, rtl_lanes_low32(klo, khi), todo);
    if (s0->root) {
        rtl_u64v clo = __builtin_convertvector(__builtin_shufflevector(cell, cell, 0, 1, 2, 3, 4, 5, 6, 7), rtl_u64v);
        rtl_u64v chi =
            __builtin_convertvector(__builtin_shufflevector(cell, cell, 8, 9, 10, 11, 12, 13, 14, 15), rtl_u64v);
        rtl_u32v row = rtl_lanes_low32((clo * s0->root_magic) >> 42, (chi * s0->root_magic) >> 42); /* div_by */
        va = (__builtin_convertvector((rtl_i32v)(cell - row * s0->root), rtl_realv) + ja) * s0->inv_root;
        vb = (__builtin_convertvector((rtl_i32v)row, rtl_realv) + jb) * s0->inv_root;
    } else {
        rtl_u32v other = permute_index(s0->index, s0->spp, rtl_lanes_low32(klo >> 32, khi >> 32), todo);
        va = (__builtin_convertvector((rtl_i32v)cell, rtl_realv) + ja) * s0->inv_spp;
        vb = (__builtin_convertvector((rtl_i32v)other, rtl_realv) + jb) * s0->inv_spp;
    }
    if (lanes == RTL_LANES_ALL) { /* a whole packet: two vector stores */
        memcpy(a, &va, sizeof va), memcpy(b, &vb, sizeof vb);
        return;
    }
    for (unsigned m = lanes; m; m &= m - 1) {
        int k = __builtin_ctz(m);
        a[k] = va[k], b[k] = vb[k];
    }
}

/* stratified_1d of each lane. */
static inline RTL_LANES_INLINE void lanes_1d(const rtl_pixel_sampler *s, unsigned lanes, uint32_t dim,
                                                           rtl_real *v)
{
    const rtl_pixel_sampler *s0 = &s[__builtin_ctz(lanes)];
    rtl_u64v klo, khi;
    dim_keys(s, s0->correlated, dim, &klo, &khi);
    rtl_u32v stratum = permute_index(s0->index, s0->spp, rtl_lanes_low32(klo, khi), rtl_lanes_of(lanes));
    rtl_realv j = rtl_unit24_lanes(rtl_mix64_lanes(klo + s0->index), rtl_mix64_lanes(khi + s0->index));
    rtl_realv vv = (__builtin_convertvector((rtl_i32v)stratum, rtl_realv) + j) * s0->inv_spp;
    if (lanes == RTL_LANES_ALL) {
        memcpy(v, &vv, sizeof vv);
        return;
    }
    for (unsigned m = lanes; m; m &= m - 1) {
        int k = __builtin_ctz(m);
        v[k] = vv[k];
    }
}

/* One wrapper per instruction set, the same source in each. */
static void lanes_2d_sse(const rtl_pixel_sampler *s, unsigned lanes, uint32_t dim, rtl_real *a, rtl_real *b)
{
    lanes_2d(s, lanes, dim, a, b);
}
static void lanes_1d_sse(const rtl_pixel_sampler *s, unsigned lanes, uint32_t dim, rtl_real *v)
{
    lanes_1d(s, lanes, dim, v);
}
#if defined(__x86_64__)
#define AVX2 RTL_TARGET(RTL_AVX2_FEATURES)
#define AVX512 RTL_TARGET(RTL_AVX512_FEATURES)
AVX2 static void lanes_2d_avx2(const rtl_pixel_sampler *s, unsigned lanes, uint32_t dim, rtl_real *a, rtl_real *b)
{
    lanes_2d(s, lanes, dim, a, b);
}
AVX2 static void lanes_1d_avx2(const rtl_pixel_sampler *s, unsigned lanes, uint32_t dim, rtl_real *v)
{
    lanes_1d(s, lanes, dim, v);
}
AVX512 static void lanes_2d_avx512(const rtl_pixel_sampler *s, unsigned lanes, uint32_t dim, rtl_real *a, rtl_real *b)
{
    lanes_2d(s, lanes, dim, a, b);
}
AVX512 static void lanes_1d_avx512(const rtl_pixel_sampler *s, unsigned lanes, uint32_t dim, rtl_real *v)
{
    lanes_1d(s, lanes, dim, v);
}
#else /* no sets but the generic vectors' */
#define lanes_2d_avx2 lanes_2d_sse
#define lanes_1d_avx2 lanes_1d_sse
#define lanes_2d_avx512 lanes_2d_sse
#define lanes_1d_avx512 lanes_1d_sse
#endif

/* The lanes can go together when they draw one sample index of one count
 * under one correlated-samples setting (a wave's camera rays do), in the set their sampler was given. -1: one
 * lane at a time. */
static int lanes_isa(const rtl_pixel_sampler *s, unsigned lanes)
{
    const rtl_pixel_sampler *s0 = &s[__builtin_ctz(lanes)];
    if (s0->index >= s0->spp)
        return -1;
    for (unsigned m = lanes; m; m &= m - 1) {
        const rtl_pixel_sampler *t = &s[__builtin_ctz(m)];
        if (t->index != s0->index || t->spp != s0->spp || t->correlated != s0->correlated)
            return -1;
    }
    return s0->isa;
}

/* The wrappers by instruction set (rtl_isa's order). */
static void (*const lanes_2d_of[RTL_ISA_COUNT])(const rtl_pixel_sampler *, unsigned, uint32_t, rtl_real *,
                                                 rtl_real *) = {lanes_2d_sse, lanes_2d_avx2, lanes_2d_avx512};
static void (*const lanes_1d_of[RTL_ISA_COUNT])(const rtl_pixel_sampler *, unsigned, uint32_t,
                                                 rtl_real *) = {lanes_1d_sse, lanes_1d_avx2, lanes_1d_avx512};

static void stratified_2d_n(const rtl_pixel_sampler *s, unsigned lanes, uint32_t dim, rtl_real *a, rtl_real *b)
{
    int isa = lanes ? lanes_isa(s, lanes) : -1;
    if (isa >= 0) {
        lanes_2d_of[isa](s, lanes, dim, a, b);
        return;
    }
    for (unsigned m = lanes; m; m &= m - 1) {
        int k = __builtin_ctz(m);
        stratified_2d(&s[k], dim, &a[k], &b[k]);
    }
}

static void stratified_1d_n(const rtl_pixel_sampler *s, unsigned lanes, uint32_t dim, rtl_real *v)
{
    int isa = lanes ? lanes_isa(s, lanes) : -1;
    if (isa >= 0) {
        lanes_1d_of[isa](s, lanes, dim, v);
        return;
    }
    for (unsigned m = lanes; m; m &= m - 1) {
        int k = __builtin_ctz(m);
        v[k] = stratified_1d(&s[k], dim);
    }
}

const rtl_sampler_type rtl_sampler_stratified = {
    .name = "stratified",
    .description = "jittered strata, shuffled per dimension (sqrt(N) x sqrt(N) in 2D; the course's; default)",
    .get1d = stratified_1d,
    .get2d = stratified_2d,
    .get1d_n = stratified_1d_n,
    .get2d_n = stratified_2d_n,
};
