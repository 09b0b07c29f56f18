/* Morton codes and the radix sort that orders items along them: the
 * linear BVH's build (Karras 2012; Lauterbach et al. 2009), in bvh.c. */
#ifndef RTL_MORTON_H
#define RTL_MORTON_H

#include <stdint.h>

#include "math/real.h"

enum { RTL_MORTON_BITS = 30 };

/* The 30-bit code of the cell of a 1024^3 grid that holds (x, y, z), each
 * in [0, 1] (clamped): the bits of the three cell indices interleaved. */
uint32_t rtl_morton3(rtl_real x, rtl_real y, rtl_real z);

/* Sorts n (key, value) pairs by the low `bits` bits of key, stably (equal
 * keys keep their order, so the result does not depend on the thread
 * count), on `threads` threads; tmp_keys and tmp_values hold n each.
 * 0 on no memory. */
int rtl_radix_sort(uint32_t *keys, uint32_t *values, uint32_t n, int bits, int threads, uint32_t *tmp_keys,
                   uint32_t *tmp_values);

/* Where sorted codes[first, first + count) split: the first index whose
 * code has the highest bit in which the range's codes differ, or the
 * middle when they are all equal. Returns the count on the left. */
uint32_t rtl_morton_split(const uint32_t *codes, uint32_t first, uint32_t count);

#endif
