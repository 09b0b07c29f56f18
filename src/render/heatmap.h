/* rtlab --heatmap: a false-colour picture of what each camera ray cost,
 * or of the samples each pixel took. */
#ifndef RTL_HEATMAP_H
#define RTL_HEATMAP_H

#include "render/render.h"

typedef enum rtl_heat_kind { RTL_HEAT_NODES, RTL_HEAT_TESTS } rtl_heat_kind;

/* Counts per camera ray (closest hit only) the box tests (nodes visited)
 * or primitive tests, maps them to colour and draws a labelled colour bar
 * on the right. Needs the counters (a build with stats). *top gets the
 * count at the top of the bar. */
struct rtl_image *rtl_heatmap_render(const struct rtl_scene *scene, const rtl_context *ctx, int camera,
                                     const rtl_render_params *p, rtl_heat_kind kind, double *top);

/* The same picture of a sampled render's samples per pixel (the adaptive
 * setting's record); fails for a render of one sample a pixel. */
struct rtl_image *rtl_heatmap_of_samples(const struct rtl_image *render, double *top);

#endif
