/* Render settings behind the rtl_settings handle. */
#ifndef RTL_SETTINGS_H
#define RTL_SETTINGS_H

#include "accel/accel.h"
#include "render/trace.h"
#include "rtlab.h"

struct rtl_settings {
    const rtl_accel_type *accel;
    int threads; /* 0: all cores */
    /* Settings chosen from a list hold the index of their value, which is
     * the enum named in the comment. */
    int cull;       /* rtl_cull_mode */
    int split_axis; /* rtl_split_axis */
    int sah_bins;
    float grid_lambda;
    float sbvh_budget;
    float kd_traverse, kd_isect;
    float frames; /* renders the structure is to serve (auto weighs its build by them) */
    int max_depth;  /* recursion cap; -1: the scene's MaxRecursionDepth */
    int spp;        /* samples per pixel; -1: each camera's NumSamples */
    const rtl_sampler_type *sampler;
    const struct rtl_integrator *integrator;
    uint32_t seed;  /* of every random number a render draws */
    float adaptive; /* the standard-error target; 0: uniform sampling */
    int adaptive_min; /* samples before the first test */
    int adaptive_window; /* a pixel samples on while any within this many pixels is uncertain */
    int light_samples; /* shadow rays per area light per hit */
    int packet;     /* 0: single rays, 1: packets of 8, 2: of 16 (bench) */
    int render;     /* rtl_render_path */
    int motion;     /* rtl_motion_mode */
    int fast_math;  /* 0 off, 1 on */
    float scale;    /* of the resolution rendered, resampled to the camera's */
    int precision;  /* 0 float, 1 double (librtlab_double) */
    int stats;      /* 0 off, 1 on */
    rtl_stage stage;
    unsigned bugs;
    int tri_test;   /* rtl_tri_test */
    int offset;     /* rtl_offset_mode */
    int instances;  /* 0 shared, 1 flatten */
    int levels;     /* rtl_levels */
    int rebuild;    /* rtl_rebuild: a sequence's next frame */
    float refit_limit; /* rebuild refit: a refitted tree's SAH cost at most this times its cost when built */
    int simd;       /* 0 auto, else 1 + rtl_isa */
    int allow_unsupported; /* 0 off, 1 on */
    /* String forms, returned by rtl_settings_get(). */
    char accel_str[64];
    char threads_str[16];
    char cull_str[16];
    char split_axis_str[16];
    char sah_bins_str[16];
    char grid_lambda_str[16];
    char sbvh_budget_str[16];
    char kd_traverse_str[16];
    char kd_isect_str[16];
    char frames_str[16];
    char max_depth_str[16];
    char spp_str[16];
    char sampler_str[16];
    char integrator_str[16];
    char seed_str[16];
    char adaptive_str[16];
    char adaptive_min_str[16];
    char adaptive_window_str[16];
    char light_samples_str[16];
    char packet_str[16];
    char render_str[16];
    char motion_str[16];
    char fast_math_str[16];
    char scale_str[16];
    char precision_str[16];
    char stats_str[16];
    char stage_str[16];
    char bugs_str[192];
    char tri_test_str[16];
    char offset_str[16];
    char instances_str[16];
    char levels_str[16];
    char rebuild_str[16];
    char refit_limit_str[16];
    char simd_str[16];
    char allow_unsupported_str[16];
};

/* Fills s with the defaults (what rtl_settings_new() returns). */
void rtl_settings_init_defaults(struct rtl_settings *s);

/* The keys, in table order (NULL past the end): what a copy of the
 * settings into the other precision's core walks. */
const char *rtl_settings_key(int index);

#endif
