#include "render/render.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "integrators/integrator.h"
#include "render/adaptive.h"
#include "util/error.h"

/* 32x32 tiles: each claim of a tile moves a cache line between the cores,
 * and 16x16 ones made bunny_with_plane's two-thread render 5 % slower. */
enum { TILE = 32 };

int rtl_render_spp(const rtl_camera *cam, const rtl_render_params *p)
{
    return p->spp > 0 ? p->spp : cam->num_samples;
}

rtl_pixel_plan rtl_pixel_plan_make(const rtl_camera *cam, const rtl_render_params *p, int moving)
{
    rtl_pixel_plan pl = {.sampler = p->sampler,
                         .spp = (uint32_t)rtl_render_spp(cam, p),
                         .seed = p->seed,
                         .correlated = !!(p->bugs & RTL_BUG_CORRELATED_SAMPLES)};
    pl.jitter = pl.spp > 1 && p->stage >= RTL_STAGE_JITTERED;
    pl.lens = cam->aperture > RTL_R(0.0) && p->stage >= RTL_STAGE_DOF;
    pl.time = moving && p->stage >= RTL_STAGE_MOTION;
    pl.adaptive = pl.spp > 1 ? p->adaptive : 0.0f;
    pl.min_spp = p->adaptive_min > 0 ? (uint32_t)p->adaptive_min : 1;
    pl.window = p->adaptive_window > 0 ? p->adaptive_window : 0;
    return pl;
}

rtl_ray rtl_pixel_sample_ray(const rtl_camera *cam, const rtl_pixel_plan *pl, rtl_pixel_sampler *ps, int x, int y,
                             uint32_t i)
{
    rtl_sampler_start(ps, pl->seed, (uint64_t)y * (uint64_t)cam->width + (uint64_t)x, pl->spp, i);
    ps->type = pl->sampler;
    ps->correlated = pl->correlated;
    rtl_real px = RTL_R(0.5), py = RTL_R(0.5), lu = RTL_R(0.5), lv = RTL_R(0.5), t = RTL_R(0.0);
    if (pl->jitter)
        rtl_sample_2d(ps, RTL_DIM_PIXEL, &px, &py);
    if (pl->lens)
        rtl_sample_2d(ps, RTL_DIM_LENS, &lu, &lv);
    if (pl->time)
        t = rtl_sample_1d(ps, RTL_DIM_TIME);
    return rtl_camera_ray_at(cam, (rtl_real)x + px, (rtl_real)y + py, lu, lv, t);
}

void rtl_pixel_add(rtl_pixel_sums *ps, rtl_vec3 c)
{
    if (!(isfinite(c.x) && isfinite(c.y) && isfinite(c.z))) {
        ps->nonfinite++;
        c = v3(0, 0, 0);
    }
    ps->sum = ps->n ? v3_add(ps->sum, c) : c;
    const rtl_real v[3] = {c.x, c.y, c.z};
    for (int k = 0; k < 3; k++) {
        double x = (double)v[k], cl = x < 0.0 ? 0.0 : x > 255.0 ? 255.0 : x;
        ps->s1[k] += x, ps->s2[k] += x * x;
        ps->c1[k] += cl, ps->c2[k] += cl * cl;
    }
    ps->n++;
}

/* The sample variance over n of sums s1, s2 of n values: the variance of
 * their mean. */
static double mean_variance(double s1, double s2, uint32_t n)
{
    if (n < 2)
        return 0.0;
    double v = (s2 - s1 * s1 / n) / (n - 1);
    return v > 0.0 ? v / n : 0.0;
}

int rtl_pixel_above(const rtl_pixel_sums *ps, float target)
{
    double t2 = (double)target * (double)target;
    for (int k = 0; k < 3; k++)
        if (mean_variance(ps->c1[k], ps->c2[k], ps->n) > t2)
            return 1;
    return 0;
}

void rtl_pixel_store(struct rtl_image *img, int x, int y, const rtl_pixel_sums *ps)
{
    rtl_vec3 c = ps->n == 1 ? ps->sum : v3_scale(ps->sum, RTL_R(1.0) / (rtl_real)ps->n);
    size_t at = (size_t)(y - img->y0) * img->width + (x - img->x0);
    float *px = img->data + at * 3;
    px[0] = (float)c.x;
    px[1] = (float)c.y;
    px[2] = (float)c.z;
    if (ps->nonfinite)
        __atomic_fetch_add(&img->nonfinite, (unsigned long long)ps->nonfinite, __ATOMIC_RELAXED);
    if (img->samples) {
        img->samples[at] = (float)ps->n;
        for (int k = 0; k < 3; k++)
            img->variance[at * 3 + k] = (float)mean_variance(ps->s1[k], ps->s2[k], ps->n);
    }
}

/* A tile of the uniform render: every pixel's every sample, a sample at
 * a time. */
static void uniform_tile(const rtl_tracer *tr, const rtl_camera *cam, const rtl_pixel_plan *pl, int x0, int y0,
                         int x1, int y1, void *img)
{
    rtl_wave *w = rtl_wave_new(tr, 0);
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            rtl_pixel_sums ps = {0};
            rtl_pixel_add_samples(tr, w, cam, pl, x, y, pl->spp, &ps);
            rtl_pixel_store(img, x, y, &ps);
        }
    rtl_wave_free(w);
}

/* The tiles' rows and columns [c0, c1) x [r0, r1) that cover the image's
 * pixels (a region's only, under p->window). */
static void tile_span(const rtl_camera *cam, const rtl_render_params *p, int *c0, int *r0, int *c1, int *r1)
{
    const int *w = p->window;
    int whole = !w[2];
    *c0 = whole ? 0 : w[0] / TILE, *r0 = whole ? 0 : w[1] / TILE;
    *c1 = ((whole ? cam->width : w[2]) + TILE - 1) / TILE, *r1 = ((whole ? cam->height : w[3]) + TILE - 1) / TILE;
}

long rtl_tile_count(const rtl_camera *cam, const rtl_render_params *p)
{
    int c0, r0, c1, r1;
    tile_span(cam, p, &c0, &r0, &c1, &r1);
    return (long)(c1 - c0) * (r1 - r0);
}

void rtl_render_tiles(const struct rtl_scene *scene, rtl_context *ctx, const rtl_render_params *p,
                      const rtl_camera *cam, const rtl_pixel_plan *pl, rtl_counters *per_thread, rtl_tile_fn fn,
                      void *arg)
{
    int c0, r0, c1, r1;
    tile_span(cam, p, &c0, &r0, &c1, &r1);
    const int *win = p->window, whole = !win[2];
    int tiles_x = c1 - c0;
    long ntiles = rtl_tile_count(cam, p);
#pragma omp parallel num_threads(p->log ? 1 : rtl_thread_count(p->threads))
    {
        rtl_pixel_sampler sampler = {0};
        rtl_tracer tr = rtl_tracer_make(scene, ctx, p, per_thread ? &per_thread[omp_get_thread_num()] : NULL);
        tr.sampler = &sampler;
        /* Dynamic scheduling: tiles differ a lot in cost (sky vs. glass). */
#pragma omp for schedule(dynamic, 1)
        for (long t = 0; t < ntiles; t++) {
            if (atomic_load_explicit(&ctx->cancel, memory_order_relaxed))
                continue;
            int x0 = (c0 + (int)(t % tiles_x)) * TILE, y0 = (r0 + (int)(t / tiles_x)) * TILE;
            int x1 = x0 + TILE < cam->width ? x0 + TILE : cam->width, y1 = y0 + TILE < cam->height ? y0 + TILE : cam->height;
            if (!whole) /* the tile's part in the region */
                x0 = x0 > win[0] ? x0 : win[0], y0 = y0 > win[1] ? y0 : win[1], x1 = x1 < win[2] ? x1 : win[2],
                y1 = y1 < win[3] ? y1 : win[3];
            fn(&tr, cam, pl, x0, y0, x1, y1, arg);
            atomic_fetch_add_explicit(&ctx->progress_done, 1, memory_order_relaxed);
        }
    }
}

int rtl_thread_count(int threads) { return threads > 0 ? threads : omp_get_num_procs(); }

rtl_tracer rtl_tracer_make(const struct rtl_scene *scene, const rtl_context *ctx, const rtl_render_params *p,
                           rtl_counters *counters)
{
    const rtl_integrator *in = p->integrator ? p->integrator : rtl_integrator_default();
    return (rtl_tracer){.scene = scene,
                        .integrator = in,
                        .bounce_dims = in->bounce_dims + scene->light_dims,
                        .geom = ctx->geom,
                        .accel = ctx->accel,
                        .cull = p->cull,
                        .counters = counters,
                        .stage = p->stage,
                        .bugs = p->bugs,
                        .tri_test = p->tri_test,
                        .offset = p->offset,
                        .max_depth = p->max_depth >= 0 && p->max_depth < scene->max_depth ? p->max_depth
                                                                                            : scene->max_depth,
                        .fast = p->fast,
                        .light_samples = p->light_samples > 1 ? p->light_samples : 1,
                        .log = p->log};
}

void rtl_counters_sum(rtl_counters *total, const rtl_counters *per_thread, int n)
{
    memset(total, 0, sizeof *total);
    for (int t = 0; t < n; t++) {
        for (int k = 0; k < RTL_RAY_KINDS; k++)
            total->rays[k] += per_thread[t].rays[k];
        total->box_tests += per_thread[t].box_tests;
        total->prim_tests += per_thread[t].prim_tests;
    }
}

rtl_error rtl_render_camera(const struct rtl_scene *scene, rtl_context *ctx, int camera, const rtl_render_params *p,
                            struct rtl_image *img, rtl_counters *counters)
{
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
