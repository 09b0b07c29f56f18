/* The render loop's threads: a camera's image in tiles over OpenMP
 * threads, each with its own tracer and counters. */
#ifndef RTL_TILES_H
#define RTL_TILES_H

#include "render/context.h"
#include "render/pixels.h"

/* The tracer a thread of a render with these parameters uses: the
 * scene's lights and materials, the context's committed geometry and
 * accelerator. */
rtl_tracer rtl_tracer_make(const struct rtl_scene *scene, const rtl_context *ctx, const rtl_render_params *p,
                           rtl_counters *counters);

/* Work on the pixels [x0, x1) x [y0, y1) of a tile, by a thread's tracer. */
typedef void (*rtl_tile_fn)(const rtl_tracer *tr, const rtl_camera *cam, const rtl_pixel_plan *pl, int x0, int y0,
                            int x1, int y1, void *arg);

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
