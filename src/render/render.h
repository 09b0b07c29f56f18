/* The render loop: image tiles over a pool of threads. */
#ifndef RTL_RENDER_H
#define RTL_RENDER_H

#include "image/image.h"
#include "render/context.h"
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

/* The tracer a thread of a render with these parameters uses: the
 * scene's lights and materials, the context's committed geometry and
 * accelerator. */
rtl_tracer rtl_tracer_make(const struct rtl_scene *scene, const rtl_context *ctx, const rtl_render_params *p,
                           rtl_counters *counters);

/* Traces every pixel of the camera into img, at img's size: the camera's,
 * or smaller (the scale setting), the same window sampled more coarsely.
 * A pixel is the mean of its samples (equal weights, a box filter), each
 * drawn from (seed, pixel, sample) alone (sample/sampler.h); one sample is
 * the ray through the pixel's centre. Under p->adaptive, rounds over the
 * whole image (render/adaptive.h) give each pixel the first of the
 * cap's samples. A sampled render fills
 * img's samples and variance planes (allocated here). Every pixel is computed by the same
 * code from the same inputs whichever thread takes its tile, so the image
 * does not depend on the thread count or the tile order. Fails when
 * cancelled or out of memory. With
 * p->stats, the threads' counters are summed into *counters. Progress
 * and the cancel flag are the context's. */
rtl_error rtl_render_camera(const struct rtl_scene *scene, rtl_context *ctx, int camera, const rtl_render_params *p,
                            struct rtl_image *img, rtl_counters *counters);

/* The samples a pixel of camera cam takes under p. */
int rtl_render_spp(const rtl_camera *cam, const rtl_render_params *p);

/* What a camera's pixel samples draw: the stages before a dimension's
 * leave it at its domain's centre (time 0). moving: the geometry moves. */
typedef struct rtl_pixel_plan {
    const rtl_sampler_type *sampler;
    uint32_t spp; /* the cap, under adaptive sampling */
    uint32_t seed;
    int jitter, lens, time, correlated;
    float adaptive;    /* the target; 0: every pixel takes spp */
    uint32_t min_spp;  /* adaptive: the first round's */
    int window;        /* adaptive: the neighbourhood's radius (0: the pixel alone) */
} rtl_pixel_plan;

rtl_pixel_plan rtl_pixel_plan_make(const rtl_camera *cam, const rtl_render_params *p, int moving);

/* The camera ray of pixel (x, y)'s sample i, with ps started on it (the
 * sample's later dimensions are drawn from ps). */
rtl_ray rtl_pixel_sample_ray(const rtl_camera *cam, const rtl_pixel_plan *pl, rtl_pixel_sampler *ps, int x, int y,
                             uint32_t i);

/* What a pixel's samples sum to: the colour (in rtl_real, the mean's own
 * arithmetic), and in double the sums and squares of the colour and of
 * its value clamped to 0..255, for the variance and the adaptive test. */
typedef struct rtl_pixel_sums {
    rtl_vec3 sum;
    double s1[3], s2[3], c1[3], c2[3];
    uint32_t n;
    uint32_t nonfinite; /* samples that were NaN or infinite, taken as black */
} rtl_pixel_sums;

/* One more sample, of colour c, into ps; a NaN or infinite one is counted
 * and taken as black, as pbrt does, so that one bad sample neither turns
 * the pixel's mean into NaN nor goes unseen. */
void rtl_pixel_add(rtl_pixel_sums *ps, rtl_vec3 c);

/* Samples in flight, traced a bounce at a time (render/wavefront.c): a
 * thread's, for a tile at a time. block: a 4x4 pixel block's samples, 8
 * sample indices at a time, their rays in packets (the wavefront render);
 * else one sample, its rays one at a time (the recursive render); with
 * the queues tr's integrator uses. NULL on no memory. */
typedef struct rtl_wave rtl_wave;
rtl_wave *rtl_wave_new(const rtl_tracer *tr, int block);
void rtl_wave_free(rtl_wave *w);

/* Traces pixel (x, y)'s samples ps->n .. upto-1 into ps, a sample at a
 * time through w (made with block 0), each sample's terms summed as the
 * wavefront render sums them. w NULL (no memory for one): each path depth
 * first, whose sums may round a level apart. */
void rtl_pixel_add_samples(const rtl_tracer *tr, rtl_wave *w, const rtl_camera *cam, const rtl_pixel_plan *pl, int x,
                           int y, uint32_t upto, rtl_pixel_sums *ps);

/* Whether the standard error of the pixel's clamped mean is above target
 * (levels of 255) in some channel. */
int rtl_pixel_above(const rtl_pixel_sums *ps, float target);

/* The pixel's mean into img, with its count and variance where img keeps
 * them. */
void rtl_pixel_store(struct rtl_image *img, int x, int y, const rtl_pixel_sums *ps);

/* Work on the pixels [x0, x1) x [y0, y1) of a tile, by a thread's tracer. */
typedef void (*rtl_tile_fn)(const rtl_tracer *tr, const rtl_camera *cam, const rtl_pixel_plan *pl, int x0, int y0,
                            int x1, int y1, void *arg);

/* The uniform render's tile (every pixel's every sample) the wavefront
 * way (render/wavefront.c): a 4x4 pixel block's samples a batch at a
 * time, each bounce's rays of a kind traced in packets, then their
 * shadow segments grouped by light. The same rays as the recursive path,
 * with the same hits, and each sample's colour the same sum of the same
 * terms: the same bytes. */
void rtl_wavefront_tile(const rtl_tracer *tr, const rtl_camera *cam, const rtl_pixel_plan *pl, int x0, int y0, int x1,
                        int y1, void *img);

/* fn on every tile of the camera's image, over the threads of p (each
 * with its tracer and sampler, counting into per_thread[thread] when not
 * NULL); a tile done adds one to the context's progress, and a cancelled
 * render skips the rest. */
void rtl_render_tiles(const struct rtl_scene *scene, rtl_context *ctx, const rtl_render_params *p,
                      const rtl_camera *cam, const rtl_pixel_plan *pl, rtl_counters *per_thread, rtl_tile_fn fn,
                      void *arg);

/* The tiles of the camera's image (of its region, under p->window). */
long rtl_tile_count(const rtl_camera *cam, const rtl_render_params *p);

/* Threads a parallel region should use for a `threads` setting. */
int rtl_thread_count(int threads);

/* Sums per-thread counters into total. */
void rtl_counters_sum(rtl_counters *total, const rtl_counters *per_thread, int n);

#endif
