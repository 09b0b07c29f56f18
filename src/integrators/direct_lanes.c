/* The direct light's lanes (direct_lanes.h): plain loops over 16 lanes,
 * which GCC's vectoriser runs in the wrappers' sets, as the camera's
 * lanes. This file alone is compiled without errno for the maths and
 * without traps (meson.build), neither of which changes a value: with
 * errno every square root keeps a scalar call beside it for a negative
 * argument (its square roots are of sums of squares), and with traps
 * the division the compiler puts under v3_normalize's condition is not
 * speculated; either keeps the loop scalar on SSE and AVX2. */
#include "integrators/direct_lanes.h"

#include "util/cpu.h"

#define L RTL_DIRECT_LANES
#define INLINE static inline __attribute__((always_inline))

/* The way to the light (rtl_light_way_of), the segment (rtl_spawn_ray at
 * the fixed offset, rtl_shadow_segment), the falloff 1 / d^2 of the
 * intensity and the half vector's cosine (blinn_phong.c's eval, the
 * exact normalisation); and the cosine cos_i. */
INLINE void way_lanes(const rtl_direct_lanes *restrict in, rtl_direct_out *restrict out, rtl_real *restrict cos_i,
                      rtl_real *restrict cos_h, rtl_real e[restrict 3][L])
{
    for (int k = 0; k < L; k++) {
        rtl_real tx = in->at[0][k] - in->p[0][k], ty = in->at[1][k] - in->p[1][k], tz = in->at[2][k] - in->p[2][k];
        rtl_real d2 = tx * tx + ty * ty + tz * tz;
        rtl_real rs = RTL_R(1.0) / rtl_sqrt(d2);
        rtl_real wx = tx * rs, wy = ty * rs, wz = tz * rs;
        rtl_real c = in->n[0][k] * wx + in->n[1][k] * wy + in->n[2][k] * wz;
        cos_i[k] = c;
        rtl_real side = wx * in->ng[0][k] + wy * in->ng[1][k] + wz * in->ng[2][k] >= RTL_R(0.0) ? RTL_R(1.0)
                                                                                               : -RTL_R(1.0);
        rtl_real off = side * in->eps;
        rtl_real ox = in->p[0][k] + in->ng[0][k] * off, oy = in->p[1][k] + in->ng[1][k] * off,
                 oz = in->p[2][k] + in->ng[2][k] * off;
        out->o[0][k] = ox, out->o[1][k] = oy, out->o[2][k] = oz;
        out->d[0][k] = in->at[0][k] - ox, out->d[1][k] = in->at[1][k] - oy, out->d[2][k] = in->at[2][k] - oz;
        rtl_real inv = RTL_R(1.0) / d2;
        e[0][k] = in->intensity[0][k] * inv, e[1][k] = in->intensity[1][k] * inv;
        e[2][k] = in->intensity[2][k] * inv;
        rtl_real hx = wx + in->wo[0][k], hy = wy + in->wo[1][k], hz = wz + in->wo[2][k];
        rtl_real hl = rtl_sqrt(hx * hx + hy * hy + hz * hz);
        /* v3_normalize's 1 / l where l > 0, else the vector as it is (x 1
         * is exact). */
        rtl_real hs = RTL_R(1.0) / (hl > RTL_R(0.0) ? hl : RTL_R(1.0));
        hx = hx * hs, hy = hy * hs, hz = hz * hs;
        rtl_real ch = in->n[0][k] * hx + in->n[1][k] * hy + in->n[2][k] * hz;
        cos_h[k] = RTL_R(0.0) > ch ? RTL_R(0.0) : ch;
    }
}

/* kd cos_i + ks spec, times the falloff, times the weight. */
INLINE void light_lanes(const rtl_direct_lanes *restrict in, rtl_direct_out *restrict out,
                        const rtl_real *restrict cos_i, const rtl_real *restrict spec, rtl_real e[restrict 3][L])
{
    for (int c = 0; c < 3; c++)
        for (int k = 0; k < L; k++)
            out->light[c][k] = in->weight[c][k] * ((in->kd[c][k] * cos_i[k] + in->ks[c][k] * spec[k]) * e[c][k]);
}

INLINE unsigned run(const rtl_direct_lanes *in, unsigned lanes, rtl_direct_out *out)
{
    _Alignas(64) rtl_real cos_i[L], cos_h[L], spec[L], e[3][L];
    way_lanes(in, out, cos_i, cos_h, e);
    unsigned lit = 0;
    for (int k = 0; k < L; k++)
        lit |= (unsigned)(cos_i[k] > RTL_R(0.0)) << k;
    lit &= lanes;
    /* The power lane by lane: the library's powf, for the scalar bytes. */
    for (int k = 0; k < L; k++)
        spec[k] = RTL_R(0.0);
    for (unsigned m = lit & in->ks_on; m; m &= m - 1) {
        int k = __builtin_ctz(m);
        spec[k] = rtl_pow(cos_h[k], in->exponent[k]);
    }
    light_lanes(in, out, cos_i, spec, e);
    return lit;
}

#define RUN_ARGS const rtl_direct_lanes *in, unsigned lanes, rtl_direct_out *out
static unsigned run_sse(RUN_ARGS) { return run(in, lanes, out); }
#if defined(__x86_64__)
RTL_TARGET(RTL_AVX2_FEATURES) static unsigned run_avx2(RUN_ARGS) { return run(in, lanes, out); }
RTL_TARGET(RTL_AVX512_FEATURES) static unsigned run_avx512(RUN_ARGS) { return run(in, lanes, out); }
#else /* no sets but the generic vectors' */
#define run_avx2 run_sse
#define run_avx512 run_sse
#endif

static unsigned (*const run_of[RTL_ISA_COUNT])(RUN_ARGS) = {run_sse, run_avx2, run_avx512};

unsigned rtl_direct_lanes_run(int isa, const rtl_direct_lanes *in, unsigned lanes, rtl_direct_out *out)
{
    return run_of[isa >= 0 && isa < RTL_ISA_COUNT ? isa : RTL_ISA_SSE](in, lanes, out);
}
