#include "render/rays.h"

#include <errno.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sample/sampler.h"
#include "sample/warp.h"
#include "util/alloc.h"
#include "util/bits.h"
#include "util/error.h"
#include "util/timer.h"

typedef struct ray_file {
    uint32_t n, kind;
    float *rec; /* 8 floats a ray */
} ray_file;

static rtl_error read_file(const char *path, ray_file *f)
{
    FILE *in = fopen(path, "rb");
    if (!in)
        return rtl_fail(RTL_ERROR_IO, "%s: %s", path, strerror(errno));
    char magic[4];
    uint32_t head[2];
    rtl_error err = RTL_ERROR_NONE;
    if (fread(magic, 1, 4, in) != 4 || memcmp(magic, "RAY1", 4) || fread(head, 4, 2, in) != 2)
        err = rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "%s: not a RAY1 ray file", path);
    else if (head[1] > 1)
        err = rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "%s: byte 8: kind %u is neither 0 (closest) nor 1 (any hit)", path,
                       head[1]);
    else if (!(f->rec = rtl_alloc_large((size_t)head[0] * 8 * sizeof(float)) ) && head[0])
        err = rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "%s: out of memory for %u rays", path, head[0]);
    else if (fread(f->rec, sizeof(float) * 8, head[0], in) != head[0])
        err = rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "%s: the header says %u rays but the file holds fewer", path, head[0]);
    fclose(in);
    f->n = head[0], f->kind = head[1];
    if (err) {
        free(f->rec);
        f->rec = NULL;
    }
    return err;
}

/* Record i as the ray rtlab traces: from o + tnear d, along d (closest:
 * hits up to tfar count) or to o + tfar d (any hit: a closed segment). */
static rtl_ray ray_of(const ray_file *f, long i, rtl_real *span)
{
    const float *r = f->rec + (size_t)i * 8;
    rtl_vec3 o = v3(r[0], r[1], r[2]), d = v3(r[3], r[4], r[5]);
    *span = r[7] - r[6];
    rtl_ray ray = {v3_madd(o, d, r[6]), d, 0};
    if (f->kind == 1)
        ray.d = v3_scale(d, isfinite(*span) ? *span : RTL_R(1e30));
    return ray;
}

/* The hits of rays [at, at + w) of the file, w at a time (1: single). */
static long long trace_group(const rtl_tracer *tr, const ray_file *f, long at, int w)
{
    rtl_ray rays[RTL_RAYS_MAX];
    rtl_real span[RTL_RAYS_MAX];
    int m = (long)f->n - at < w ? (int)((long)f->n - at) : w;
    for (int j = 0; j < m; j++)
        rays[j] = ray_of(f, at + j, &span[j]);
    unsigned active = m == 32 ? 0xffffffffu : (1u << m) - 1;
    if (f->kind == 1) {
        if (w == 1)
            return rtl_occluded(tr, rays[0].o, v3_add(rays[0].o, rays[0].d), 0, RTL_RAY_SHADOW);
        return rtl_popcount(rtl_occluded_n(tr, rays, active, RTL_RAY_SHADOW));
    }
    rtl_hit hits[RTL_RAYS_MAX];
    /* A secondary kind: the cull setting's default culls camera rays
     * alone, and Embree's benchmark culls nothing. */
    unsigned found = w == 1 ? (unsigned)rtl_closest_hit(tr, &rays[0], RTL_RAY_REFLECTION, &hits[0])
                            : rtl_closest_hits(tr, rays, active, RTL_RAY_REFLECTION, hits);
    long long n = 0;
    for (int j = 0; j < m; j++)
        n += (found >> j & 1) && hits[j].t <= span[j];
    return n;
}

/* One pass over the file in groups of w: its ms and the rays that hit. */
static double pass(const struct rtl_scene *s, const rtl_context *ctx, const rtl_render_params *p, const ray_file *f,
                   int w, long long *hits)
{
    int threads = rtl_thread_count(p->threads);
    long groups = ((long)f->n + w - 1) / w;
    long chunk = groups / (16L * threads) > 16 ? groups / (16L * threads) : 16;
    long long n = 0;
    double t0 = rtl_now_ms();
#pragma omp parallel num_threads(threads) reduction(+ : n)
    {
        const rtl_tracer tr = rtl_tracer_make(s, ctx, p, NULL);
#pragma omp for schedule(dynamic, chunk)
        for (long g = 0; g < groups; g++)
            n += trace_group(&tr, f, g * w, w);
    }
    *hits = n;
    return rtl_now_ms() - t0;
}

rtl_error rtl_rays_bench(const struct rtl_scene *s, rtl_context *ctx, const rtl_render_params *p, const char *path,
                         double min_seconds, rtl_bench_rays_result *out)
{
    ray_file f = {0};
    rtl_error err = read_file(path, &f);
    if (err)
        return err;
    static const int widths[3] = {1, 8, 16};
    double *mrays[3] = {&out->single_mrays, &out->packet8_mrays, &out->packet16_mrays};
    out->rays = f.n;
    for (int k = 0; k < 3 && !err; k++) {
        long long hits, warm_hits;
        pass(s, ctx, p, &f, widths[k], &warm_hits); /* the warm-up */
        if (k == 0)
            out->hits = warm_hits;
        else if (warm_hits != out->hits)
            err = rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "%s: packets of %d found %lld hits, single rays %lld", path, widths[k],
                           warm_hits, out->hits);
        double ms = 0;
        long long rays = 0;
        while (!err && (ms < min_seconds * 1e3 || rays == 0)) {
            if (atomic_load(&ctx->cancel))
                err = rtl_fail(RTL_ERROR_CANCELLED, "%s: benchmark cancelled", s->path);
            ms += pass(s, ctx, p, &f, widths[k], &hits);
            rays += f.n;
        }
        *mrays[k] = ms > 0 ? (double)rays / (ms * 1e3) : 0;
        out->seconds += ms / 1e3;
    }
    free(f.rec);
    return err;
}

/* ---- writing ------------------------------------------------------------ */

static void put(float *rec, rtl_vec3 o, rtl_vec3 d, float tnear, float tfar)
{
    const float r[8] = {(float)o.x, (float)o.y, (float)o.z, (float)d.x, (float)d.y, (float)d.z, tnear, tfar};
    memcpy(rec, r, sizeof r);
}

/* Pixel i's ray's records into rec (at most `per` of them; their count
 * returned): its own, or from its hit a shadow ray to each light, or one
 * cosine-weighted bounce about the normal facing the ray (directions
 * from the pixel's hash: the same file on every run). */
static int records(const rtl_tracer *tr, const struct rtl_scene *s, const rtl_camera *cam, long i, int kind, float *rec)
{
    rtl_ray ray = rtl_camera_ray(cam, (int)(i % cam->width), (int)(i / cam->width));
    if (kind == 0) {
        put(rec, ray.o, ray.d, 0, INFINITY);
        return 1;
    }
    rtl_hit hit;
    if (!rtl_closest_hit(tr, &ray, RTL_RAY_PRIMARY, &hit))
        return 0;
    rtl_surface sf;
    rtl_surface_at(tr, &ray, &hit, &sf);
    rtl_vec3 o = rtl_spawn_ray(tr, &sf, sf.ng).o;
    if (kind == 1) {
        for (int l = 0; l < s->nlights; l++)
            put(rec + 8 * l, o, v3_sub(rtl_light_centre(&s->lights[l], o), o), 0, 1);
        return s->nlights;
    }
    rtl_real u1 = rtl_sample_hash(0x52415931u, (uint64_t)i, 0), u2 = rtl_sample_hash(0x52415931u, (uint64_t)i, 1);
    put(rec, o, rtl_warp_to_normal(sf.ng, rtl_warp_cosine_hemisphere(u1, u2)), 0, INFINITY);
    return 1;
}

rtl_error rtl_rays_write(const struct rtl_scene *s, rtl_context *ctx, int camera, const rtl_render_params *p,
                         const char *kind, const char *path)
{
    static const char *const kinds[] = {"primary", "shadow", "diffuse"};
    int k = 0;
    while (k < 3 && strcmp(kinds[k], kind))
        k++;
    if (k == 3)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "write-rays: '%s' is not primary, shadow or diffuse", kind);
    const rtl_camera *cam = &s->cameras[camera];
    long n = (long)cam->width * cam->height;
    int per = k == 1 ? (s->nlights > 0 ? s->nlights : 1) : 1;
    float *rec = rtl_alloc_large((size_t)n * per * 8 * sizeof *rec);
    int *count = calloc((size_t)n, sizeof *count);
    if (!rec || !count) {
        free(rec), free(count);
        return rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory for %ld rays", n * per);
    }
#pragma omp parallel num_threads(rtl_thread_count(p->threads))
    {
        const rtl_tracer tr = rtl_tracer_make(s, ctx, p, NULL);
#pragma omp for schedule(static)
        for (long i = 0; i < n; i++)
            count[i] = records(&tr, s, cam, i, k, rec + (size_t)i * per * 8);
    }
    char tmp[4096];
    rtl_error err = RTL_ERROR_NONE;
    FILE *out = snprintf(tmp, sizeof tmp, "%s.tmp", path) < (int)sizeof tmp ? fopen(tmp, "wb") : NULL;
    if (!out)
        err = rtl_fail(RTL_ERROR_IO, "%s: cannot create it: %s", path, strerror(errno));
    uint32_t total = 0;
    for (long i = 0; i < n; i++)
        total += (uint32_t)count[i];
    const uint32_t head[2] = {total, k == 1 ? 1u : 0u};
    if (!err && (fwrite("RAY1", 1, 4, out) != 4 || fwrite(head, 4, 2, out) != 2))
        err = rtl_fail(RTL_ERROR_IO, "%s: write failed", path);
    for (long i = 0; !err && i < n; i++)
        if (count[i] && fwrite(rec + (size_t)i * per * 8, sizeof(float) * 8, (size_t)count[i], out) != (size_t)count[i])
            err = rtl_fail(RTL_ERROR_IO, "%s: write failed", path);
    if (out && fclose(out) && !err)
        err = rtl_fail(RTL_ERROR_IO, "%s: write failed", path);
    if (!err && rename(tmp, path))
        err = rtl_fail(RTL_ERROR_IO, "%s: cannot rename the finished file into place: %s", path, strerror(errno));
    if (err && out)
        unlink(tmp);
    free(rec), free(count);
    return err;
}
