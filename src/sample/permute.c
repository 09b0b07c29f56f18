/* Kensler's permutation (sampler.h's rtl_permute), which the samplers
 * shuffle their strata and digits with: apart from sampler.c, whose table
 * lists them. */
#include "sample/sampler.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "util/cpu.h"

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

/* ---- every index at once ------------------------------------------------ */

/* rtl_permute's steps on 16 or 8 lanes: the same 32-bit arithmetic, so the
 * same values. The walk goes on in every lane until the last lands below
 * n; a lane's first landing is kept, and the lanes past n are never
 * walked (the walk from i < n comes back to i, but one from beyond n may
 * cycle above n for ever). (1 | key >> 27) * 0x6935fa69 is one
 * multiplier: multiplication modulo 2^32 is associative. */
#if defined(__x86_64__)
#define STEPS(MUL, XOR, AND, SHR, SET1)                                                                              \
    i = XOR(i, vkey), i = MUL(i, SET1(0xe170893du)), i = XOR(i, SET1(key >> 16)), i = XOR(i, SHR(AND(i, vw), 4)),  \
    i = XOR(i, SET1(key >> 8)), i = MUL(i, SET1(0x0929eb3fu)), i = XOR(i, SET1(key >> 23)),                         \
    i = XOR(i, SHR(AND(i, vw), 1)), i = MUL(i, SET1((1u | key >> 27) * 0x6935fa69u)),                               \
    i = XOR(i, SHR(AND(i, vw), 11)), i = MUL(i, SET1(0x74dcb303u)), i = XOR(i, SHR(AND(i, vw), 2)),                 \
    i = MUL(i, SET1(0x9e501cc3u)), i = XOR(i, SHR(AND(i, vw), 2)), i = MUL(i, SET1(0xc860a3dfu)), i = AND(i, vw),   \
    i = XOR(i, SHR(i, 5))

#define SET1_512(x) _mm512_set1_epi32((int)(x))
__attribute__((target("avx512f"))) static void fill_avx512(uint32_t n, uint32_t key, uint32_t w, uint32_t *out)
{
    const __m512i vkey = SET1_512(key), vw = SET1_512(w), vn = SET1_512(n), rot = SET1_512(key & (n - 1));
    const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    for (uint32_t i0 = 0; i0 < n; i0 += 16) {
        __m512i i = _mm512_add_epi32(SET1_512(i0), lane), got = i;
        __mmask16 todo = _mm512_cmplt_epu32_mask(i, vn); /* a lane past n might never land */
        while (todo) {
            STEPS(_mm512_mullo_epi32, _mm512_xor_si512, _mm512_and_si512, _mm512_srli_epi32, SET1_512);
            __mmask16 land = _mm512_mask_cmplt_epu32_mask(todo, i, vn);
            got = _mm512_mask_mov_epi32(got, land, i);
            todo &= (__mmask16)~land;
        }
        got = _mm512_add_epi32(got, rot);
        got = _mm512_mask_sub_epi32(got, _mm512_cmpge_epu32_mask(got, vn), got, vn);
        got = _mm512_mask_sub_epi32(got, _mm512_cmpge_epu32_mask(got, vn), got, vn);
        _mm512_storeu_si512((void *)(out + i0), got);
    }
}

#define SET1_256(x) _mm256_set1_epi32((int)(x))
/* Values stay below 2^31 (n <= 2^21), so signed compares serve. */
__attribute__((target("avx2"))) static void fill_avx2(uint32_t n, uint32_t key, uint32_t w, uint32_t *out)
{
    const __m256i vkey = SET1_256(key), vw = SET1_256(w), vn = SET1_256(n), rot = SET1_256(key & (n - 1));
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    for (uint32_t i0 = 0; i0 < n; i0 += 8) {
        __m256i i = _mm256_add_epi32(SET1_256(i0), lane), got = i, todo = _mm256_cmpgt_epi32(vn, i);
        while (!_mm256_testz_si256(todo, todo)) {
            STEPS(_mm256_mullo_epi32, _mm256_xor_si256, _mm256_and_si256, _mm256_srli_epi32, SET1_256);
            __m256i land = _mm256_and_si256(todo, _mm256_cmpgt_epi32(vn, i));
            got = _mm256_blendv_epi8(got, i, land);
            todo = _mm256_andnot_si256(land, todo);
        }
        got = _mm256_add_epi32(got, rot);
        got = _mm256_sub_epi32(got, _mm256_andnot_si256(_mm256_cmpgt_epi32(vn, got), vn));
        got = _mm256_sub_epi32(got, _mm256_andnot_si256(_mm256_cmpgt_epi32(vn, got), vn));
        _mm256_storeu_si256((__m256i *)(out + i0), got);
    }
}
#endif

int rtl_permute_fill(int isa, uint32_t n, uint32_t key, uint32_t *out)
{
    uint32_t w = n > 1 ? n - 1 : 0;
    w |= w >> 1, w |= w >> 2, w |= w >> 4, w |= w >> 8, w |= w >> 16;
#if defined(__x86_64__)
    if (n > 1 && isa == RTL_ISA_AVX512 && rtl_cpu_has(RTL_ISA_AVX512))
        return fill_avx512(n, key, w, out), RTL_ISA_AVX512;
    if (n > 1 && isa >= RTL_ISA_AVX2 && rtl_cpu_has(RTL_ISA_AVX2))
        return fill_avx2(n, key, w, out), RTL_ISA_AVX2;
#endif
    for (uint32_t i = 0; i < n; i++)
        out[i] = rtl_permute(i, n, key);
    return RTL_ISA_SSE;
}
