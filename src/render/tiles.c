#include "render/tiles.h"

#include <omp.h>
#include <string.h>

#include "integrators/integrator.h"
#include "render/wavefront.h"

/* 32x32 tiles: each claim of a tile moves a cache line between the cores,
 * and 16x16 ones made bunny_with_plane's two-thread render 5 % slower. */
enum { TILE = 32 };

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
        rtl_wave *wave = NULL;
        tr.sampler = &sampler;
        tr.wave = &wave;
        tr.camera = cam;
        tr.footprint_scale = pl && pl->jitter && pl->spp > 1 ? RTL_R(1.0) / rtl_sqrt((rtl_real)pl->spp) : RTL_R(1.0);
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
        rtl_wave_free(wave);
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
                        .texture_filter = p->texture_filter,
                        .light_samples = p->light_samples > 1 ? p->light_samples : 1,
                        .light_opt = {p->stage, p->bugs, p->env_sampler},
                        .path = p->path,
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
