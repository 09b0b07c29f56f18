#include "accel/morton.h"

#include <omp.h>
#include <stdlib.h>
#include <string.h>

/* The 10 bits of v spread to every third bit. */
static uint32_t spread(uint32_t v)
{
    v &= 0x3ff;
    v = (v | v << 16) & 0x030000ff;
    v = (v | v << 8) & 0x0300f00f;
    v = (v | v << 4) & 0x030c30c3;
    v = (v | v << 2) & 0x09249249;
    return v;
}

static uint32_t cell(rtl_real x)
{
    rtl_real c = x * RTL_R(1024.0);
    return c > RTL_R(0.0) ? (c < RTL_R(1023.0) ? (uint32_t)c : 1023u) : 0u; /* NaN: 0 */
}

uint32_t rtl_morton3(rtl_real x, rtl_real y, rtl_real z)
{
    return spread(cell(x)) << 2 | spread(cell(y)) << 1 | spread(cell(z));
}

enum { DIGIT = 10, BUCKETS = 1 << DIGIT };

/* One stable pass on digit `shift`: every thread counts its own slice,
 * the slices' offsets are laid out bucket by bucket, thread by thread,
 * and every thread scatters its slice in order. */
static void pass(const uint32_t *keys, const uint32_t *values, uint32_t *out_keys, uint32_t *out_values, uint32_t n,
                 int shift, int threads, uint32_t *offsets)
{
#pragma omp parallel num_threads(threads)
    {
        int t = omp_get_thread_num(), nt = omp_get_num_threads();
        uint32_t lo = (uint32_t)((uint64_t)n * t / nt), hi = (uint32_t)((uint64_t)n * (t + 1) / nt);
        uint32_t *mine = offsets + (size_t)t * BUCKETS;
        memset(mine, 0, BUCKETS * sizeof *mine);
        for (uint32_t i = lo; i < hi; i++)
            mine[keys[i] >> shift & (BUCKETS - 1)]++;
#pragma omp barrier
#pragma omp single
        {
            uint32_t sum = 0;
            for (int b = 0; b < BUCKETS; b++)
                for (int s = 0; s < nt; s++) {
                    uint32_t c = offsets[(size_t)s * BUCKETS + b];
                    offsets[(size_t)s * BUCKETS + b] = sum;
                    sum += c;
                }
        }
        for (uint32_t i = lo; i < hi; i++) {
            uint32_t at = mine[keys[i] >> shift & (BUCKETS - 1)]++;
            out_keys[at] = keys[i];
            out_values[at] = values[i];
        }
    }
}

int rtl_radix_sort(uint32_t *keys, uint32_t *values, uint32_t n, int bits, int threads, uint32_t *tmp_keys,
                   uint32_t *tmp_values)
{
    uint32_t *offsets = malloc((size_t)threads * BUCKETS * sizeof *offsets);
    if (!offsets)
        return 0;
    uint32_t *k[2] = {keys, tmp_keys}, *v[2] = {values, tmp_values};
    int from = 0;
    for (int shift = 0; shift < bits; shift += DIGIT, from ^= 1)
        pass(k[from], v[from], k[from ^ 1], v[from ^ 1], n, shift, threads, offsets);
    if (from) {
        memcpy(keys, tmp_keys, n * sizeof *keys);
        memcpy(values, tmp_values, n * sizeof *values);
    }
    free(offsets);
    return 1;
}

uint32_t rtl_morton_split(const uint32_t *codes, uint32_t first, uint32_t count)
{
    uint32_t a = codes[first], z = codes[first + count - 1];
    if (a == z)
        return count / 2;
    uint32_t bit = 1u << (31 - __builtin_clz(a ^ z));
    /* Codes below the split have the bit clear, and all share the bits above it. */
    uint32_t lo = first, hi = first + count - 1; /* codes[lo] clear, codes[hi] set */
    while (hi - lo > 1) {
        uint32_t mid = lo + (hi - lo) / 2;
        if (codes[mid] & bit)
            hi = mid;
        else
            lo = mid;
    }
    return hi - first;
}
