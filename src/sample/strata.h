/* A thread's permutation tables: rtl_permute(i, n, key) for every i < n of
 * a (key, n) worked out at once in SIMD lanes (rtl_permute_fill) and kept,
 * so that a pixel's samples, drawn one after another, each read their
 * stratum instead of walking the permutation: the same values, the walk's
 * multiplications done 16 at a time. Worth it where a pixel's samples run
 * together (a tile's pixels, all their samples); not where they come a
 * few at a time across the image (adaptive rounds), which pass NULL. */
#ifndef RTL_STRATA_H
#define RTL_STRATA_H

#include <stddef.h>
#include <stdint.h>

#include "sample/sampler.h"

/* 64 sets of 4 tables: a block's 16 pixels draw a few dimensions each,
 * and one table per set (direct-mapped) made two pixels' dimensions
 * that met in a set refill each other at every draw (spheres_dof: a fill
 * per 6 draws, 5 % slower than no tables at all). Counts under 5 walk:
 * cornellbox_area at 4 samples rendered 8 % slower with tables, at 5 and
 * 6 samples 2 % faster, at 8 and 9 3-4 % faster (sampling.md). */
enum { RTL_STRATA_WAYS = 4, RTL_STRATA_SETS = 64, RTL_STRATA_MIN_N = 5, RTL_STRATA_DIMS = 8 };

typedef struct rtl_strata_entry {
    uint32_t key, n, cap;
    uint32_t *perm; /* rtl_permute(i, n, key) at i; cap entries */
} rtl_strata_entry;

typedef struct rtl_strata {
    int isa; /* the SIMD set rtl_permute_fill uses (rtl_isa) */
    rtl_strata_entry e[RTL_STRATA_SETS][RTL_STRATA_WAYS];
    uint8_t victim[RTL_STRATA_SETS]; /* the way a set's next fill takes (round robin) */
} rtl_strata;

/* Tables filled in SIMD set isa (rtl_isa); NULL without memory (the
 * samplers then walk each permutation). */
rtl_strata *rtl_strata_new(int isa);
void rtl_strata_free(rtl_strata *st);

/* A table of set `set` filled for (key, n); NULL without memory for it. */
const uint32_t *rtl_strata_fill(rtl_strata *st, uint32_t set, uint32_t key, uint32_t n);

/* The tables sampler s draws dimension dim from: its own for the first
 * RTL_STRATA_DIMS dimensions, none (the walk) past them. A block's 16
 * pixels take 128 of the 256 tables so; a path tracer's deeper bounces,
 * each drawn a few times before its table was evicted, refilled them at
 * every draw: walking past dimension 8 made the HW6 Cornell box 4 %
 * faster at 64 samples and the HW3 scenes no slower (sampling.md). */
static inline rtl_strata *rtl_strata_for(const rtl_pixel_sampler *s, uint32_t dim)
{
    return dim < RTL_STRATA_DIMS ? s->strata : NULL;
}

/* rtl_permute(i, n, key), from st's table of (key, n) (filled first when
 * it holds another). st NULL, a small n, or i outside [0, n): walked. */
static inline uint32_t rtl_strata_permute(rtl_strata *st, uint32_t i, uint32_t n, uint32_t key)
{
    if (!st || n < RTL_STRATA_MIN_N || i >= n)
        return rtl_permute(i, n, key);
    uint32_t set = ((key ^ n * 0x85ebca6bu) * 0x9e3779b1u) >> 26;
    for (int w = 0; w < RTL_STRATA_WAYS; w++)
        if (st->e[set][w].key == key && st->e[set][w].n == n)
            return st->e[set][w].perm[i];
    const uint32_t *perm = rtl_strata_fill(st, set, key, n);
    return perm ? perm[i] : rtl_permute(i, n, key);
}

#endif
