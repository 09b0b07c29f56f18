/* Two passes per frame, each timed on its own: every camera ray (closest
 * hit), then a shadow ray from every hit to every light (any hit). The
 * sampled case (the spp setting above 1) makes spp such frames, frame k
 * of pixel sample k's rays, drawn as a render draws them. With packets
 * (the packet setting, 8 or 16) the same rays go in groups, as
 * embree-bench groups them: camera rays by 4x2 or 4x4 pixel blocks,
 * shadow rays by 8 or 16 consecutive hits in pixel order. */
#include "render/bench.h"

#include <omp.h>
#include <stdlib.h>

#include "util/alloc.h"
#include "util/bits.h"
#include "util/error.h"
#include "util/timer.h"

typedef struct pass_result {
    double primary_ms, shadow_ms;
    long long primary, shadow, hits, occluded;
    unsigned long long checksum;
} pass_result;

/* One frame of camera cam, in the passes Embree's benchmark times
 * (../shared/tools/embree-bench): camera rays to their closest hits; then,
 * untimed, a shadow-ray origin at each hit (NaN x: none); then a shadow
 * ray from each origin to each light. hits[] holds the primary hits. */
/* Pixel i's ray of sample k: through its centre, or as a render draws it
 * (with ps, the thread's sampler). */
static rtl_ray bench_ray(const rtl_camera *cam, const rtl_pixel_plan *pl, rtl_pixel_sampler *ps, long i, uint32_t k)
{
    int x = (int)(i % cam->width), y = (int)(i / cam->width);
    return pl ? rtl_pixel_sample_ray(cam, pl, ps, x, y, k) : rtl_camera_ray(cam, x, y);
}

/* The camera rays of the W-pixel block b (4 wide), into hit[]; returns
 * the hits and adds to *sum as the single-ray pass does. */
static long long primary_block(const rtl_tracer *tr, const rtl_camera *cam, const rtl_pixel_plan *pl,
                               rtl_pixel_sampler *ps, uint32_t k, int w, long b, rtl_hit *hit, unsigned long long *sum)
{
    int bh = w / 4, bx = (cam->width + 3) / 4;
    int x0 = (int)(b % bx) * 4, y0 = (int)(b / bx) * bh;
    rtl_ray rays[RTL_RAYS_MAX];
    rtl_hit hits[RTL_RAYS_MAX];
    long pix[RTL_RAYS_MAX];
    unsigned active = 0;
    for (int j = 0; j < w; j++) {
        int x = x0 + j % 4, y = y0 + j / 4;
        if (x >= cam->width || y >= cam->height)
            continue;
        pix[j] = (long)y * cam->width + x;
        rays[j] = bench_ray(cam, pl, ps, pix[j], k);
        active |= 1u << j;
    }
    unsigned found = rtl_closest_hits(tr, rays, active, RTL_RAY_PRIMARY, hits);
    long long n = 0;
    for (unsigned m = active; m; m &= m - 1) {
        int j = __builtin_ctz(m);
        if (found >> j & 1) {
            hit[pix[j]] = hits[j];
            n++;
            *sum += (unsigned long long)(pix[j] + 1) * (hits[j].prim + 1ull);
        } else {
            hit[pix[j]].prim = RTL_NO_PRIM;
        }
    }
    return n;
}

/* Shadow rays from origins[at[0..n-1]] to every light, w at a time. */
static long long shadow_block(const rtl_tracer *tr, const struct rtl_scene *s, const rtl_camera *cam,
                              const rtl_pixel_plan *pl, rtl_pixel_sampler *ps, uint32_t k, const rtl_vec3 *origins,
                              const long *at, int n, long long *occluded)
{
    rtl_ray rays[RTL_RAYS_MAX];
    rtl_real time[RTL_RAYS_MAX];
    for (int j = 0; j < n; j++)
        time[j] = pl ? bench_ray(cam, pl, ps, at[j], k).time : RTL_R(0.0);
    for (int l = 0; l < s->nlights; l++) {
        for (int j = 0; j < n; j++) {
            rtl_vec3 o = origins[at[j]];
            rays[j] = (rtl_ray){o, v3_sub(rtl_light_centre(&s->lights[l], o), o), time[j]};
        }
        *occluded += rtl_popcount(rtl_occluded_n(tr, rays, (1u << n) - 1, RTL_RAY_SHADOW));
    }
    return (long long)n * (s->nlights);
}

static void frame(const struct rtl_scene *s, const rtl_context *ctx, const rtl_camera *cam, const rtl_render_params *p,
                  const rtl_pixel_plan *pl, uint32_t k, rtl_vec3 *origins, rtl_hit *hit, long *at, pass_result *r)
{
    long n = (long)cam->width * cam->height;
    int threads = rtl_thread_count(p->threads), w = p->packet > 1 ? p->packet : 1;
    /* Few, large chunks: each claim moves a cache line between the cores
     * (~250 ns a hand-over on this VM), and so do the hit records at chunk
     * edges; 64-ray chunks cost bunny a quarter of its two-thread rate.
     * Sixteen chunks per thread still balance the load. */
    long chunk = n / (16L * threads) > 64 ? n / (16L * threads) : 64;
    long long hits = 0, shadow = 0, occluded = 0;
    unsigned long long sum = 0;
    int bh = w > 1 ? w / 4 : 1; /* a block's rows */
    long blocks = (long)((cam->width + 3) / 4) * ((cam->height + bh - 1) / bh);
    long bchunk = chunk / w > 4 ? chunk / w : 4;
    double t0 = rtl_now_ms();
#pragma omp parallel num_threads(threads) reduction(+ : hits, sum)
    {
        const rtl_tracer tr = rtl_tracer_make(s, ctx, p, NULL);
        rtl_pixel_sampler ps = {0};
        if (w > 1) {
#pragma omp for schedule(dynamic, bchunk)
            for (long b = 0; b < blocks; b++)
                hits += primary_block(&tr, cam, pl, &ps, k, w, b, hit, &sum);
        } else {
#pragma omp for schedule(dynamic, chunk)
        for (long i = 0; i < n; i++) {
            rtl_ray ray = bench_ray(cam, pl, &ps, i, k);
            if (rtl_closest_hit(&tr, &ray, RTL_RAY_PRIMARY, &hit[i])) {
                hits++;
                sum += (unsigned long long)(i + 1) * (hit[i].prim + 1ull);
            } else {
                hit[i].prim = RTL_NO_PRIM;
            }
        }
        }
    }
    double t1 = rtl_now_ms();
#pragma omp parallel num_threads(threads)
    {
        const rtl_tracer tr = rtl_tracer_make(s, ctx, p, NULL);
        rtl_pixel_sampler ps = {0};
#pragma omp for schedule(static)
        for (long i = 0; i < n; i++) {
            origins[i].x = NAN;
            if (hit[i].prim == RTL_NO_PRIM)
                continue;
            rtl_ray ray = bench_ray(cam, pl, &ps, i, k);
            rtl_surface sf;
            rtl_surface_at(&tr, &ray, &hit[i], &sf);
            /* Towards the side the ray came from: ng faces the ray. */
            origins[i] = rtl_spawn_ray(&tr, &sf, sf.ng).o;
        }
    }
    long nat = 0;
    for (long i = 0; w > 1 && i < n; i++)
        if (!isnan(origins[i].x))
            at[nat++] = i;
    double t2 = rtl_now_ms();
    if (w > 1) {
        long groups = (nat + w - 1) / w, gchunk = chunk / w > 4 ? chunk / w : 4;
#pragma omp parallel num_threads(threads) reduction(+ : shadow, occluded)
        {
            const rtl_tracer tr = rtl_tracer_make(s, ctx, p, NULL);
            rtl_pixel_sampler ps = {0};
#pragma omp for schedule(dynamic, gchunk)
            for (long g = 0; g < groups; g++)
                shadow += shadow_block(&tr, s, cam, pl, &ps, k, origins, at + g * w,
                                       (int)(nat - g * w < w ? nat - g * w : w), &occluded);
        }
    } else
#pragma omp parallel num_threads(threads) reduction(+ : shadow, occluded)
    {
        const rtl_tracer tr = rtl_tracer_make(s, ctx, p, NULL);
        rtl_pixel_sampler ps = {0};
#pragma omp for schedule(dynamic, chunk)
        for (long i = 0; i < n; i++) {
            if (isnan(origins[i].x))
                continue;
            rtl_real time = pl ? bench_ray(cam, pl, &ps, i, k).time : RTL_R(0.0);
            for (int l = 0; l < s->nlights; l++) {
                occluded += rtl_occluded(&tr, origins[i], rtl_light_centre(&s->lights[l], origins[i]), time,
                                         RTL_RAY_SHADOW);
                shadow++;
            }
        }
    }
    double t3 = rtl_now_ms();
    r->primary_ms += t1 - t0;
    r->shadow_ms += t3 - t2;
    r->primary += n;
    r->shadow += shadow;
    r->hits += hits;
    r->occluded += occluded;
    r->checksum += sum;
}

static rtl_error all_cameras(const struct rtl_scene *s, rtl_context *ctx, int camera, const rtl_render_params *p, rtl_vec3 *origins,
                             rtl_hit *hits, long *at, pass_result *r)
{
    *r = (pass_result){0};
    for (int c = camera < 0 ? 0 : camera; c < (camera < 0 ? s->ncameras : camera + 1); c++) {
        if (atomic_load(&ctx->cancel))
            return rtl_fail(RTL_ERROR_CANCELLED, "%s: benchmark cancelled", s->path);
        const rtl_camera *cam = &s->cameras[c];
        /* Sampled only when asked: by default the rays of Embree's
         * benchmark, one through each pixel's centre. */
        rtl_pixel_plan plan = rtl_pixel_plan_make(cam, p, rtl_geometry_moving(ctx->geom));
        const rtl_pixel_plan *pl = p->spp > 1 ? &plan : NULL;
        for (uint32_t k = 0; k < (pl ? pl->spp : 1); k++)
            frame(s, ctx, cam, p, pl, k, origins, hits, at, r);
    }
    return RTL_ERROR_NONE;
}

rtl_error rtl_bench_run(const struct rtl_scene *s, rtl_context *ctx, int camera, const rtl_render_params *p, double min_seconds,
                        rtl_bench_result *out)
{
    long most = 0;
    for (int c = 0; c < s->ncameras; c++)
        if ((long)s->cameras[c].width * s->cameras[c].height > most)
            most = (long)s->cameras[c].width * s->cameras[c].height;
    rtl_vec3 *origins = rtl_alloc_large((size_t)most * sizeof *origins);
    rtl_hit *hits = rtl_alloc_large((size_t)most * sizeof *hits);
    long *at = rtl_alloc_large((size_t)most * sizeof *at);
    if (!origins || !hits || !at) {
        free(origins);
        free(hits);
        free(at);
        return rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory for the benchmark");
    }
    pass_result warm, f, total = {0};
    rtl_error err = all_cameras(s, ctx, camera, p, origins, hits, at, &warm);
    int frames = 0;
    while (!err && (total.primary_ms + total.shadow_ms) < min_seconds * 1e3) {
        if (!(err = all_cameras(s, ctx, camera, p, origins, hits, at, &f))) {
            total.primary_ms += f.primary_ms;
            total.shadow_ms += f.shadow_ms;
            total.primary += f.primary;
            total.shadow += f.shadow;
            frames++;
        }
    }
    free(origins);
    free(hits);
    free(at);
    if (err)
        return err;
    out->primary_rays = warm.primary;
    out->shadow_rays = warm.shadow;
    out->hits = warm.hits;
    out->occluded = warm.occluded;
    out->checksum = warm.checksum;
    out->frames = frames;
    out->seconds = (total.primary_ms + total.shadow_ms) / 1e3;
    out->primary_mrays = total.primary_ms > 0 ? total.primary / (total.primary_ms * 1e3) : 0;
    out->shadow_mrays = total.shadow_ms > 0 ? total.shadow / (total.shadow_ms * 1e3) : 0;
    return RTL_ERROR_NONE;
}
