/* Waves: samples traced a bounce at a time (wavefront.c), the way both
 * render paths trace them. */
#ifndef RTL_WAVEFRONT_H
#define RTL_WAVEFRONT_H

#include "render/tiles.h"

/* Samples in flight, traced a bounce at a time (render/wavefront.c): a
 * thread's, for a tile at a time, with the queues tr's integrator uses.
 * RTL_WAVE_BLOCK: a 4x4 pixel block's samples, 8 sample indices at a
 * time, their rays in packets (the wavefront render); else one sample,
 * its rays one at a time (the recursive render). RTL_WAVE_STRATA: its
 * samplers keep permutation tables (sample/strata.h), for a caller that
 * draws each pixel's samples together, filled in the SIMD set of the
 * render's pixel plan pl (the one choice its samplers' and camera's
 * lanes use). NULL on no memory. */
typedef struct rtl_wave rtl_wave;
enum { RTL_WAVE_BLOCK = 1, RTL_WAVE_STRATA = 2 };
rtl_wave *rtl_wave_new(const rtl_tracer *tr, const rtl_pixel_plan *pl, int flags);
void rtl_wave_free(rtl_wave *w);

/* The wave for a tile: the one the thread kept from its last tile (the
 * tracer's `wave`, which rtl_render_tiles frees), or a new one made with
 * flags, kept there; without a slot, a new one that rtl_wave_done frees.
 * Making one a tile, its arrays zeroed and its tables set up, was 1.6 %
 * of spheres_dof's instructions (docs/performance.md, item 12). */
rtl_wave *rtl_wave_for_tile(const rtl_tracer *tr, const rtl_pixel_plan *pl, int flags);
void rtl_wave_done(const rtl_tracer *tr, rtl_wave *w);

/* Traces pixel (x, y)'s samples ps->n .. upto-1 into ps, a sample at a
 * time through w (made without RTL_WAVE_BLOCK), each sample's terms summed as the
 * wavefront render sums them. w NULL (no memory for one): each path depth
 * first, whose sums may round a level apart. */
void rtl_pixel_add_samples(const rtl_tracer *tr, rtl_wave *w, const rtl_camera *cam, const rtl_pixel_plan *pl, int x,
                           int y, uint32_t upto, rtl_pixel_sums *ps);

/* The uniform render's tile (every pixel's every sample) the wavefront
 * way (render/wavefront.c): a 4x4 pixel block's samples a batch at a
 * time, each bounce's rays of a kind traced in packets, then their
 * shadow segments grouped by light. The same rays as the recursive path,
 * with the same hits, and each sample's colour the same sum of the same
 * terms: the same bytes. */
void rtl_wavefront_tile(const rtl_tracer *tr, const rtl_camera *cam, const rtl_pixel_plan *pl, int x0, int y0, int x1,
                        int y1, void *img);

#endif
