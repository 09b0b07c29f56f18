#include "render/render.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "integrators/integrator.h"
#include "render/adaptive.h"
#include "render/wavefront.h"
#include "util/error.h"

/* A tile of the uniform render: every pixel's every sample, a sample at
 * a time. */
static void uniform_tile(const rtl_tracer *tr, const rtl_camera *cam, const rtl_pixel_plan *pl, int x0, int y0,
                         int x1, int y1, void *img)
{
    rtl_wave *w = rtl_wave_for_tile(tr, pl, RTL_WAVE_STRATA);
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            rtl_pixel_sums ps = {0};
            rtl_pixel_add_samples(tr, w, cam, pl, x, y, pl->spp, &ps);
            rtl_pixel_store(img, x, y, &ps);
        }
    rtl_wave_done(tr, w);
}

/* The camera's path tracer, each setting that is not "scene" in place of
 * its key (render/params.h). */
static rtl_path_options path_options(const rtl_camera *cam, const rtl_render_params *p)
{
    rtl_path_options o = cam->path;
    if (p->bsdf_sampling)
        o.importance = p->bsdf_sampling == 2;
    if (p->nee)
        o.nee = p->nee == 2;
    if (p->mis)
        o.mis = (rtl_mis)(p->mis - 1);
    if (p->roulette)
        o.roulette = p->roulette == 2;
    if (p->min_depth >= 0)
        o.min_depth = p->min_depth;
    if (p->splitting > 0)
        o.splitting = p->splitting;
    if (p->sample_max >= 0)
        o.max_val = (rtl_real)p->sample_max;
    if (o.splitting < 1)
        o.splitting = 1;
    return o;
}

rtl_error rtl_render_camera(const struct rtl_scene *scene, rtl_context *ctx, int camera, const rtl_render_params *given,
                            struct rtl_image *img, rtl_counters *counters)
{
    /* The integrator the camera's Renderer names, unless the setting names
     * one; the stages before homework 6's render a path-tracing camera as
     * the ray tracer would (its contact sheet starts from that image). */
    rtl_render_params resolved = *given;
    const rtl_render_params *p = &resolved;
    if (!resolved.integrator && scene->cameras[camera].path_tracing && given->stage >= RTL_STAGE_PT_DIRECT)
        resolved.integrator = &rtl_integrator_path;
    resolved.path = path_options(&scene->cameras[camera], given);
    rtl_camera bugged = scene->cameras[camera];
    if (p->bugs & RTL_BUG_UNNORMALIZED_U)
        bugged.u = bugged.u_raw;
    /* The same window, sampled at the image's size; a region is part of
     * the camera's own image. */
    if (!p->window[2])
        bugged.width = img->width, bugged.height = img->height;
    else
        img->x0 = p->window[0], img->y0 = p->window[1];
    const rtl_camera *cam = &bugged;
    int threads = rtl_thread_count(p->threads);
    rtl_counters *per_thread = p->stats ? calloc((size_t)threads, sizeof *per_thread) : NULL;
    if (p->stats && !per_thread)
        return rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory for statistics");
    atomic_store(&ctx->progress_done, 0);
    atomic_store(&ctx->progress_total, rtl_tile_count(cam, p));
    const rtl_pixel_plan plan = rtl_pixel_plan_make(cam, p, rtl_geometry_moving(ctx->geom));
    rtl_error err = RTL_ERROR_NONE;
    /* A hit's light samples are parts of its sample (rtl_sampler_split). */
    if ((uint64_t)plan.spp * (uint64_t)(p->light_samples > 1 ? p->light_samples : 1) > (1u << 21))
        err = rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "light-samples: %d x %u samples a pixel is more than 2097152",
                       p->light_samples, plan.spp);
    else if (plan.spp > 1 && !rtl_image_alloc_samples(img))
        err = rtl_get_error();
    else if (plan.adaptive > 0.0f && plan.min_spp < plan.spp)
        err = rtl_render_adaptive(scene, ctx, p, cam, &plan, img, per_thread);
    else
        /* The wavefront pays only where the structure answers packets as
         * packets: naive's one ray at a time measured 4 % slower (hw1
         * simple) with camera packets alone. */
        rtl_render_tiles(scene, ctx, p, cam, &plan, per_thread,
                         p->render == RTL_RENDER_WAVEFRONT && ctx->accel->q.closest_n &&
                                 (!p->integrator || p->integrator->wavefront)
                             ? rtl_wavefront_tile
                             : uniform_tile,
                         img);
    if (per_thread)
        rtl_counters_sum(counters, per_thread, threads);
    free(per_thread);
    if (atomic_exchange(&ctx->cancel, 0))
        return rtl_fail(RTL_ERROR_CANCELLED, "%s: render cancelled", scene->path);
    return err;
}
