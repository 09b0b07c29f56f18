/* The render loop: image tiles over a pool of threads. */
#ifndef RTL_RENDER_H
#define RTL_RENDER_H

#include "image/image.h"
#include "render/trace.h"

/* Traces every pixel of the camera into img (sized to match). threads 0
 * means one per core. Every pixel is computed by the same code from the
 * same inputs whichever thread takes its tile, so the image does not
 * depend on the thread count. Fails only when cancelled. */
rtl_error rtl_render_camera(struct rtl_scene *scene, const rtl_accel *accel, int camera, int threads,
                            struct rtl_image *img);

#endif
