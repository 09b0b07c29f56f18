/* Random numbers for sampled rendering (distribution ray tracing): a pure
 * function of (seed, pixel, sample index, dimension), never a stream, so
 * that an image depends on its seed alone, whichever thread renders a
 * pixel and in whatever order (pbrt-v4's hashed samplers work so). The
 * renderer asks for a dimension by what it places (the pixel, the lens,
 * the time, a bounce's light point or glossy direction) and never sees
 * which sampler answers: stratified (stratified.c, the default),
 * independent, halton, sobol. */
#ifndef RTL_SAMPLER_H
#define RTL_SAMPLER_H

#include <stdint.h>

#include "math/real.h"

/* The dimensions a sample asks for, by what they place. A bounce's
 * dimensions follow the fixed ones (rtl_dim_bounce). */
enum {
    RTL_DIM_PIXEL,  /* 2D: where in the pixel */
    RTL_DIM_LENS,   /* 2D: where on the aperture */
    RTL_DIM_TIME,   /* 1D: when in the exposure */
    RTL_DIM_BOUNCE, /* first bounce dimension */
};

struct rtl_pixel_sampler;

/* A sampler: how the values of a sample's dimensions are placed. One file
 * each in this folder, registered by name in sampler.c, chosen by the
 * "sampler" setting. Every one is a pure function of (seed, pixel, sample
 * index, dimension), so an image depends on the seed alone. */
typedef struct rtl_sampler_type {
    const char *name;
    const char *description; /* one line, for --list-samplers */
    rtl_real (*get1d)(const struct rtl_pixel_sampler *s, uint32_t dim);
    void (*get2d)(const struct rtl_pixel_sampler *s, uint32_t dim, rtl_real *a, rtl_real *b);
    /* Optional: the same for the samplers s[k] of the bits k of lanes at
     * once (rtl_sample_1d_n), each value the one get1d / get2d gives. */
    void (*get1d_n)(const struct rtl_pixel_sampler *s, unsigned lanes, uint32_t dim, rtl_real *v);
    void (*get2d_n)(const struct rtl_pixel_sampler *s, unsigned lanes, uint32_t dim, rtl_real *a, rtl_real *b);
} rtl_sampler_type;

int rtl_sampler_type_count(void);
const rtl_sampler_type *rtl_sampler_type_at(int index);
/* NULL for an unknown name. */
const rtl_sampler_type *rtl_sampler_find(const char *name);

/* One pixel's sample being drawn. */
typedef struct rtl_pixel_sampler {
    const rtl_sampler_type *type; /* NULL: stratified */
    uint64_t key;   /* the hash of (seed, pixel) */
    uint64_t seed, pixel; /* what key was made of (rtl_sampler_start) */
    uint32_t spp;   /* samples of the pixel */
    uint32_t root;  /* sqrt(spp) when spp is square, else 0 */
    uint32_t index; /* this sample's */
    /* Division by root as a multiplication (exact for these sizes), and
     * reciprocals: the sampler runs for every dimension of every sample. */
    uint64_t root_magic;
    rtl_real inv_spp, inv_root;
    int correlated; /* the correlated-samples bug: every dimension asks dimension 0 */
    uint32_t spawned; /* rays the time-per-ray bug has drawn a time for in this sample */
    struct rtl_strata *strata; /* the thread's permutation tables (sample/strata.h); NULL: walked each time */
    int isa; /* the SIMD set (rtl_isa) of the *_n draws' lanes: the pixel plan's; 0 (SSE) runs anywhere */
} rtl_pixel_sampler;

/* rtl_sampler_start's work for a new pixel or sample count: the key and
 * what depends on spp alone. */
void rtl_sampler_restart(rtl_pixel_sampler *s, uint64_t seed, uint64_t pixel, uint32_t spp);

/* Starts pixel `pixel`'s sample `index` of `spp`. s is zeroed (and its
 * type set) before its first start: it keeps its key and what depends on
 * spp alone from one sample of a pixel to the next (root_magic, never 0
 * once made, says they are made). Inline: it runs for every sample, and
 * out of line its call was most of it (brushed_metal: 51 instructions a
 * sample, two hashes of its key among them). */
static inline void rtl_sampler_start(rtl_pixel_sampler *s, uint64_t seed, uint64_t pixel, uint32_t spp,
                                     uint32_t index)
{
    spp = spp ? spp : 1;
    if (s->spp != spp || !s->root_magic || s->seed != seed || s->pixel != pixel)
        rtl_sampler_restart(s, seed, pixel, spp);
    s->index = index;
    s->correlated = 0;
    s->spawned = 0;
}

/* Sample k of `parts` within s's sample: the sample s->index * parts + k
 * of s->spp * parts, so that the parts of all the pixel's samples are
 * placed together (the light samples of a hit: K x N of them stratified
 * as one set, not K sets of N). s->spp * parts must stay at most 2^21. */
void rtl_sampler_split(const rtl_pixel_sampler *s, uint32_t parts, uint32_t k, rtl_pixel_sampler *out);

/* The dimension of bounce `depth`'s slot when a bounce draws `per_bounce`
 * of them (the integrator's, then its lights': render/trace.h). */
static inline uint32_t rtl_dim_bounce(int depth, uint32_t slot, int per_bounce)
{
    return RTL_DIM_BOUNCE + (uint32_t)depth * (uint32_t)per_bounce + slot;
}

/* This sample's value of 1D dimension dim, in [0, 1). */
rtl_real rtl_sample_1d(const rtl_pixel_sampler *s, uint32_t dim);

/* This sample's point of 2D dimension dim, in [0, 1)^2. */
void rtl_sample_2d(const rtl_pixel_sampler *s, uint32_t dim, rtl_real *a, rtl_real *b);

/* v[k] = rtl_sample_1d(&s[k], dim) for the bits k of lanes, and a[k], b[k]
 * as rtl_sample_2d, k < 16; all of s[0..15] readable, one sampler type.
 * Where the lanes draw one sample index of one count, as a wave's camera
 * rays do, the stratified sampler draws them in SIMD lanes (AVX-512,
 * AVX2, SSE, as the CPU has: sample/lanes.h); else one at a time. */
void rtl_sample_1d_n(const rtl_pixel_sampler *s, unsigned lanes, uint32_t dim, rtl_real *v);
void rtl_sample_2d_n(const rtl_pixel_sampler *s, unsigned lanes, uint32_t dim, rtl_real *a, rtl_real *b);

extern const rtl_sampler_type rtl_sampler_stratified, rtl_sampler_independent, rtl_sampler_halton,
    rtl_sampler_sobol;

/* A value in [0, 1) from a hash of (seed, index, dim) alone, not
 * stratified: what the time-per-ray bug draws for every spawned ray. */
rtl_real rtl_sample_hash(uint64_t key, uint64_t index, uint32_t dim);

/* i's place in a random permutation of [0, n) chosen by key (Kensler,
 * "Correlated Multi-Jittered Sampling", 2013): a bijection of the
 * smallest power of two above n, walked until it lands below n. */
uint32_t rtl_permute(uint32_t i, uint32_t n, uint32_t key);

/* out[i] = rtl_permute(i, n, key) for every i < n, in SIMD lanes where
 * the CPU has isa (RTL_ISA_*: AVX-512 16 at a time, AVX2 8; SSE, or a
 * CPU without the set asked for, one at a time). out holds n rounded up
 * to 16: the lanes past n are written too. Returns the set it used. */
int rtl_permute_fill(int isa, uint32_t n, uint32_t key, uint32_t *out);

#endif
