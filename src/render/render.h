/* The render of one camera: the uniform or adaptive render over the
 * tiles (tiles.h), each tile rendered the recursive or the wavefront way
 * (wavefront.h). */
#ifndef RTL_RENDER_H
#define RTL_RENDER_H

#include "render/tiles.h"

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

#endif
