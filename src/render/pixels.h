/* A pixel's samples: what they draw (the plan), the camera ray of each,
 * and their sums, mean and variance into the image. */
#ifndef RTL_PIXELS_RENDER_H
#define RTL_PIXELS_RENDER_H

#include "image/image.h"
#include "render/params.h"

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
    int isa; /* the instruction set of the camera's and the samplers' lanes and tables: the CPU's best, once */
    int moments; /* what the pixels' sums keep beyond their sum (rtl_pixel_moments) */
} rtl_pixel_plan;

rtl_pixel_plan rtl_pixel_plan_make(const rtl_camera *cam, const rtl_render_params *p, int moving);

/* The camera ray of pixel (x, y)'s sample i, with ps started on it (the
 * sample's later dimensions are drawn from ps). */
rtl_ray rtl_pixel_sample_ray(const rtl_camera *cam, const rtl_pixel_plan *pl, rtl_pixel_sampler *ps, int x, int y,
                             uint32_t i);

/* The camera rays of sample i of the pixels of `lanes` (bit k: pixel
 * (x[k], y[k]), ps[k] started on it), each the ray rtl_pixel_sample_ray
 * gives it, the samplers' values (rtl_sample_2d_n) and the camera's
 * arithmetic in SIMD lanes. All RTL_CAMERA_LANES of x, y and ps are read,
 * those outside `lanes` not used. */
void rtl_pixel_sample_rays(const rtl_camera *cam, const rtl_pixel_plan *pl, rtl_pixel_sampler *ps, unsigned lanes,
                           const int *x, const int *y, uint32_t i, rtl_ray *out);

/* What a pixel's samples sum to: the colour (in rtl_real, the mean's own
 * arithmetic), and in double the sums and squares of the colour and of
 * its value clamped to 0..255, for the variance and the adaptive test. */
typedef struct rtl_pixel_sums {
    rtl_vec3 sum;
    double s1[3], s2[3], c1[3], c2[3];
    uint32_t n;
    uint32_t nonfinite; /* samples that were NaN or infinite, taken as black */
} rtl_pixel_sums;

/* What a pixel's sums keep beyond their sum and count: the moments of the
 * variance plane (a sampled render's) and those of the clamped values
 * (adaptive sampling's test). At one sample a pixel neither is read, and
 * their twelve double sums were 5 % of a render's instructions (hw1
 * simple, callgrind). */
enum rtl_pixel_moments { RTL_MOMENTS_NONE, RTL_MOMENTS_VARIANCE, RTL_MOMENTS_CLAMPED };

/* One more sample, of colour c, into ps, with the moments a plan's
 * `moments` asks for; a NaN or infinite one is counted and taken as
 * black, as pbrt does, so that one bad sample neither turns the pixel's
 * mean into NaN nor goes unseen. */
void rtl_pixel_add(rtl_pixel_sums *ps, rtl_vec3 c, int moments);

/* Whether the standard error of the pixel's clamped mean is above target
 * (levels of 255) in some channel. */
int rtl_pixel_above(const rtl_pixel_sums *ps, float target);

/* The pixel's mean into img, with its count and variance where img keeps
 * them. */
void rtl_pixel_store(struct rtl_image *img, int x, int y, const rtl_pixel_sums *ps);

#endif
