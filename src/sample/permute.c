/* Kensler's permutation (sampler.h's rtl_permute), which the samplers
 * shuffle their strata and digits with: apart from sampler.c, whose table
 * lists them. */
#include "sample/sampler.h"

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
