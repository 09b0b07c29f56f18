/* What one render is asked to do: the settings a render path reads,
 * taken from rtl_settings once per render (api/rtlab.c). */
#ifndef RTL_PARAMS_H
#define RTL_PARAMS_H

#include "render/trace.h"

/* The render setting: a sample at a time, its rays traced one at a time,
 * or a pixel block's samples together, their rays in packets; both a
 * bounce at a time, so that a sample sums its terms in one order either
 * way (wavefront.c). */
typedef enum rtl_render_path { RTL_RENDER_RECURSIVE, RTL_RENDER_WAVEFRONT } rtl_render_path;

typedef struct rtl_render_params {
    int threads; /* 0: one per core */
    rtl_cull_mode cull;
    int stats; /* count rays and tests */
    rtl_stage stage;
    unsigned bugs;
    rtl_tri_test tri_test;
    rtl_offset_mode offset;
    int max_depth; /* cap on the scene's MaxRecursionDepth; -1: none */
    int fast;      /* fast-math: approximate pow and normalisation in shading */
    int texture_filter; /* 0: each image texture's own; 1 + rtl_filter: that one for all */
    int env_sampler;    /* 0: each environment's Sampler; 1 + rtl_env_sampler: that one for all */
    /* The path tracer's settings in place of every camera's (0: the
     * camera's; else 1 + the choice: uniform / importance, off / on, off /
     * balance / power), and its numbers (-1: the camera's). */
    int bsdf_sampling, nee, mis, roulette;
    int min_depth, splitting;
    float sample_max;
    /* What the camera being rendered gets of them (render.c resolves). */
    rtl_path_options path;
    int spp;       /* samples per pixel for every camera; <= 0: each camera's NumSamples */
    const rtl_sampler_type *sampler; /* NULL: stratified */
    uint32_t seed; /* of every random number (sample/sampler.h) */
    float adaptive;    /* standard-error target of adaptive sampling; 0: off */
    int adaptive_min;  /* samples a pixel takes before its first test */
    int adaptive_window; /* a pixel samples on while one within this many pixels is uncertain */
    int light_samples; /* shadow rays per area light per hit; <= 1: one */
    int packet;        /* rays a packet query takes (1, 8 or 16): the benchmark's */
    int render;        /* rtl_render_path */
    const struct rtl_integrator *integrator; /* NULL: the default (whitted) */
    rtl_ray_log *log;  /* NULL, or every ray the render traces (tests; on one thread) */
    /* x0, y0, x1, y1: only the camera's pixels [x0, x1) x [y0, y1), into
     * an image of that size (rtl_render_region); all zero: every pixel. */
    int window[4];
} rtl_render_params;

#endif
