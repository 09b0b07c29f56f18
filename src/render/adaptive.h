/* Adaptive sampling: rounds over the whole image, each doubling the
 * samples of the pixels still uncertain. */
#ifndef RTL_ADAPTIVE_H
#define RTL_ADAPTIVE_H

#include "render/tiles.h"

/* Renders the camera into img (its samples and variance planes given)
 * under plan's target: every pixel takes plan->min_spp samples; then,
 * round by round, a pixel takes twice its samples (up to plan->spp, the
 * cap) while the standard error of its clamped mean, or of any pixel's
 * within plan->window of it (default 1: the 3 x 3 around it), is above
 * the target. Looking at the neighbours is
 * what keeps a pixel whose first samples all missed a small light or a
 * defocused edge (zero variance, wrong mean) from stopping where its
 * neighbours see the feature. The rounds are the same whatever the
 * threads, so the image depends on the seed alone. Fails on no memory. */
rtl_error rtl_render_adaptive(const struct rtl_scene *scene, rtl_context *ctx, const rtl_render_params *p,
                              const rtl_camera *cam, const rtl_pixel_plan *plan, struct rtl_image *img,
                              rtl_counters *per_thread);

#endif
