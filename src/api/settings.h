/* Render settings behind the rtl_settings handle. */
#ifndef RTL_SETTINGS_H
#define RTL_SETTINGS_H

#include "accel/accel.h"
#include "image/tonemap.h"
#include "render/params.h"
#include "rtlab.h"

struct rtl_settings {
    /* What a render reads of the settings, filled in place by the table
     * (settings.c): the render path takes these as they are. */
    rtl_render_params render;
    const rtl_accel_type *accel;
    /* Settings chosen from a list hold the index of their value, which is
     * the enum named in the comment. */
    int split_axis; /* rtl_split_axis */
    int sah_bins;
    float grid_lambda;
    float sbvh_budget;
    float kd_traverse, kd_isect;
    float frames; /* renders the structure is to serve (auto weighs its build by them) */
    int packet;     /* 0: single rays, 1: packets of 8, 2: of 16 (bench) */
    int motion;     /* rtl_motion_mode */
    float scale;    /* of the resolution rendered, resampled to the camera's */
    int precision;  /* 0 float, 1 double (librtlab_double) */
    int instances;  /* 0 shared, 1 flatten */
    int levels;     /* rtl_levels */
    int rebuild;    /* rtl_rebuild: a sequence's next frame */
    float refit_limit; /* rebuild refit: a refitted tree's SAH cost at most this times its cost when built */
    int simd;       /* 0 auto, else 1 + rtl_isa */
    int allow_unsupported; /* 0 off, 1 on */
    /* The tonemap setting: 0 each camera's Tonemap, 1 none, 2 `tonemap`
     * in place of every camera's. */
    int tonemap_mode;
    rtl_tonemap tonemap;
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
    char texture_filter_str[16];
    char env_sampler_str[16];
    char bsdf_sampling_str[16];
    char nee_str[16];
    char mis_str[16];
    char roulette_str[16];
    char min_depth_str[16];
    char splitting_str[16];
    char sample_max_str[16];
    char tonemap_str[64];
    char scale_str[16];
    char precision_str[16];
    char stats_str[16];
    char stage_str[16];
    char bugs_str[400];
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
