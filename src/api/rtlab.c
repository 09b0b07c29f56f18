/* The public API (include/rtlab.h): argument checks, error records and
 * timings around the modules that do the work. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "accel/accel.h"
#include "api/settings.h"
#include "api/stats.h"
#include "image/image.h"
#include "image/tonemap.h"
#include "integrators/integrator.h"
#include "parse/ply.h"
#include "parse/scene_json.h"
#include "render/bench.h"
#include "render/context.h"
#include "render/heatmap.h"
#include "render/rays.h"
#include "util/cpu.h"
#include "util/error.h"
#include "util/timer.h"

/* precision double: librtlab routes a scene's commits and renders to its
 * twin in librtlab_double (api/precision.h); the getters then answer for
 * the twin. The double core itself has no such routing. */
#include "api/precision.h"

#define RTL_STR_(x) #x
#define RTL_STR(x) RTL_STR_(x)

#ifndef RTL_VERSION_STRING
#define RTL_VERSION_STRING "0.0.0"
#endif

const char *rtl_version(void) { return RTL_VERSION_STRING; }

#ifndef RTL_BUILD_INFO
#define RTL_BUILD_INFO ""
#endif

static char build_info[256];

/* The SIMD word is the CPU's, so the text is made once at run time. */
static void make_build_info(void)
{
#ifdef RTL_HAVE_EMBREE
#define RTL_EMBREE_WORD "embree=yes"
#else
#define RTL_EMBREE_WORD "embree=no"
#endif
/* Numeric version macros: __VERSION__ has spaces under clang, and says gcc
 * for neither compiler. */
#ifdef __clang__
#define RTL_COMPILER_WORD                                                                                              \
    "compiler=clang-" RTL_STR(__clang_major__) "." RTL_STR(__clang_minor__) "." RTL_STR(__clang_patchlevel__)
#else
#define RTL_COMPILER_WORD "compiler=gcc-" RTL_STR(__GNUC__) "." RTL_STR(__GNUC_MINOR__) "." RTL_STR(__GNUC_PATCHLEVEL__)
#endif
#ifdef RTL_HAVE_WIDE
    const char *simd = rtl_isa_name((rtl_isa)rtl_cpu_best());
#else
    const char *simd = "none";
#endif
    snprintf(build_info, sizeof build_info, "%s simd=%s", RTL_COMPILER_WORD " " RTL_EMBREE_WORD
             " stats=" RTL_STR(RTL_STATS) " " RTL_BUILD_INFO, simd);
}

const char *rtl_build_info(void)
{
    static pthread_once_t once = PTHREAD_ONCE_INIT;
    pthread_once(&once, make_build_info);
    return build_info;
}

int rtl_accel_count(void) { return rtl_accel_type_count(); }

const char *rtl_accel_name(int i)
{
    const rtl_accel_type *t = rtl_accel_type_at(i);
    return t ? t->name : NULL;
}

const char *rtl_accel_description(int i)
{
    const rtl_accel_type *t = rtl_accel_type_at(i);
    return t ? t->description : NULL;
}

int rtl_sampler_count(void) { return rtl_sampler_type_count(); }
const char *rtl_sampler_name(int i) { return rtl_sampler_type_at(i) ? rtl_sampler_type_at(i)->name : NULL; }
const char *rtl_sampler_description(int i)
{
    return rtl_sampler_type_at(i) ? rtl_sampler_type_at(i)->description : NULL;
}

int rtl_integrator_count(void) { return rtl_integrator_type_count(); }
const char *rtl_integrator_name(int i) { return rtl_integrator_at(i) ? rtl_integrator_at(i)->name : NULL; }
const char *rtl_integrator_description(int i)
{
    return rtl_integrator_at(i) ? rtl_integrator_at(i)->description : NULL;
}

int rtl_stage_count(void) { return RTL_STAGE_COUNT; }
const char *rtl_stage_name(int i) { return i >= 0 && i < RTL_STAGE_COUNT ? rtl_stages[i].name : NULL; }
const char *rtl_stage_description(int i) { return i >= 0 && i < RTL_STAGE_COUNT ? rtl_stages[i].description : NULL; }
int rtl_bug_count(void) { return RTL_BUG_KINDS; }
const char *rtl_bug_name(int i) { return i >= 0 && i < RTL_BUG_KINDS ? rtl_bugs[i].name : NULL; }
const char *rtl_bug_description(int i) { return i >= 0 && i < RTL_BUG_KINDS ? rtl_bugs[i].description : NULL; }

static rtl_scene *load(const char *path, rtl_file_cache *cache)
{
    rtl_error_clear();
    if (!path) {
        rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "rtl_scene_load: NULL path");
        return NULL;
    }
    double t0 = rtl_now_ms();
    struct rtl_scene *s = rtl_scene_read_json_cached(path, cache);
    if (!s)
        return NULL;
    s->parse_ms = rtl_now_ms() - t0;
    if (!(s->ctx = rtl_context_new())) {
        rtl_scene_destroy(s);
        return NULL;
    }
    return s;
}

rtl_scene *rtl_scene_load(const char *path) { return load(path, NULL); }

/* Field by field where structs have padding, so that equal scenes
 * compare equal whatever their padding bytes hold. */
static int same_objects(const rtl_scene *a, const rtl_scene *b)
{
    if (a->nobjects != b->nobjects || a->nmeshes != b->nmeshes)
        return 0;
    for (uint32_t i = 0; i < a->nobjects; i++) {
        const rtl_object *x = &a->objects[i], *y = &b->objects[i];
        if (x->kind != y->kind || x->material != y->material || x->shape != y->shape || x->first != y->first ||
            x->xf_first != y->xf_first || x->xf_count != y->xf_count || x->base != y->base || x->reset != y->reset ||
            x->motion.x != y->motion.x || x->motion.y != y->motion.y || x->motion.z != y->motion.z)
            return 0;
    }
    for (uint32_t i = 0; i < a->nmeshes; i++) {
        const rtl_mesh *x = &a->meshes[i], *y = &b->meshes[i];
        if (x->first != y->first || x->count != y->count || x->smooth != y->smooth || x->loose != y->loose)
            return 0;
    }
    return 1;
}

#define SAME_ARRAY(a, b, arr, n) ((a)->n == (b)->n && (!(a)->n || !memcmp((a)->arr, (b)->arr, (a)->n * sizeof *(a)->arr)))

/* Whether the objects' Transformations lists name the same matrices.
 * Only the entries that they name count: a camera's or a light's own
 * (composed when the scene is read) change no geometry, and a camera
 * orbit changes nothing else from frame to frame. */
static int same_object_transforms(const rtl_scene *a, const rtl_scene *b)
{
    if (!SAME_ARRAY(a, b, xf_list, nxf_list))
        return 0;
    for (uint32_t i = 0; i < a->nxf_list; i++)
        if (memcmp(&a->transforms[a->xf_list[i]], &b->transforms[b->xf_list[i]], sizeof *a->transforms))
            return 0;
    return 1;
}

/* Whether two loaded scenes lay out to the same geometry: everything
 * rtl_geometry_build reads. */
static int same_geometry(const rtl_scene *a, const rtl_scene *b)
{
    return a->isect_eps == b->isect_eps && a->ntris == b->ntris && SAME_ARRAY(a, b, vertices, nvertices) &&
           SAME_ARRAY(a, b, tri_info, nstored) && SAME_ARRAY(a, b, normals, nnormals) &&
           SAME_ARRAY(a, b, spheres, nspheres) && SAME_ARRAY(a, b, planes, nplanes) && same_object_transforms(a, b) &&
           same_objects(a, b);
}

rtl_scene *rtl_scene_load_next(rtl_scene *prev, const char *path)
{
    /* The sequence's PLY files travel from scene to scene. */
    rtl_file_cache *cache = prev && prev->file_cache ? prev->file_cache : rtl_file_cache_new();
    rtl_scene *s = load(path, cache);
    if (!s) {
        if (!prev || cache != prev->file_cache)
            rtl_file_cache_free(cache);
        return NULL;
    }
    s->file_cache = cache;
    if (prev)
        prev->file_cache = NULL;
#ifndef RTL_DOUBLE
    if (!rtl_twin_next(prev, s)) {
        rtl_scene_release(s);
        return NULL;
    }
#endif
    if (!prev)
        return s;
    if (!prev->ctx->geom || !same_geometry(prev, s)) {
        /* What the next build may take trees from (rebuild changed, refit). */
        rtl_context_pass_on(prev->ctx, s->ctx);
        return s;
    }
    /* The contexts trade places: prev keeps a fresh, empty one. */
    rtl_context *fresh = s->ctx;
    s->ctx = prev->ctx, prev->ctx = fresh;
    s->reused = 1;
    s->reused_ms = prev->reused ? prev->reused_ms : s->ctx->layout_ms + s->ctx->build_ms;
    /* Counters of prev's last render are not the new scene's, nor are
     * the mesh trees its build kept: this scene built nothing. */
    s->ctx->have_render_counters = 0;
    s->ctx->have_reuse = 0;
    rtl_stats_update(s->ctx);
    return s;
}

int rtl_scene_reused(const rtl_scene *s)
{
    IF_TWIN(s, rtl_double.scene_reused(s->twin));
    return s ? s->reused : 0;
}

double rtl_scene_reused_ms(const rtl_scene *s)
{
    IF_TWIN(s, rtl_double.scene_reused_ms(s->twin));
    return s ? s->reused_ms : 0.0;
}
double rtl_scene_ply_saved_ms(const rtl_scene *s) { return s ? s->ply_saved_ms : 0.0; }

void rtl_scene_release(rtl_scene *s)
{
    if (!s)
        return;
    rtl_file_cache_free(s->file_cache);
    rtl_context_free(s->ctx);
#ifndef RTL_DOUBLE
    if (s->twin)
        rtl_double.scene_release(s->twin);
#endif
    rtl_scene_destroy(s);
}

int rtl_scene_unsupported_count(const rtl_scene *s) { return s ? s->nunsupported : 0; }

const char *rtl_scene_unsupported(const rtl_scene *s, int i)
{
    return s && i >= 0 && i < s->nunsupported ? s->unsupported[i] : NULL;
}

long long rtl_scene_primitive_count(const rtl_scene *s) { return s ? (long long)rtl_scene_nprims(s) : 0; }

double rtl_scene_parse_ms(const rtl_scene *s) { return s ? s->parse_ms : 0.0; }

int rtl_scene_image_texture_count(const rtl_scene *s)
{
    int n = 0;
    for (int i = 0; s && i < s->ntextures; i++)
        n += s->textures[i].type == &rtl_texture_image;
    return n;
}

int rtl_scene_max_recursion_depth(const rtl_scene *s) { return s ? s->max_depth : 0; }

int rtl_scene_light_count(const rtl_scene *s, const char *kind)
{
    int n = 0;
    for (int i = 0; s && i < s->nlights; i++)
        n += !kind || !strcmp(s->lights[i].type->key, kind);
    return n;
}

int rtl_scene_area_light_count(const rtl_scene *s)
{
    int n = 0;
    for (int i = 0; s && i < s->nlights; i++)
        n += !(s->lights[i].type->flags & RTL_LIGHT_DELTA); /* what light-samples multiplies */
    return n;
}

double rtl_scene_build_ms(const rtl_scene *s)
{
    IF_TWIN(s, rtl_double.scene_build_ms(s->twin));
    return s ? s->ctx->build_ms : 0.0;
}

double rtl_scene_layout_ms(const rtl_scene *s)
{
    IF_TWIN(s, rtl_double.scene_layout_ms(s->twin));
    return s ? s->ctx->layout_ms : 0.0;
}

int rtl_scene_camera_count(const rtl_scene *s) { return s ? s->ncameras : 0; }

static const rtl_camera *camera_at(const rtl_scene *s, int i)
{
    return s && i >= 0 && i < s->ncameras ? &s->cameras[i] : NULL;
}

int rtl_scene_camera_find(const rtl_scene *s, const char *id)
{
    for (int i = 0; s && id && i < s->ncameras; i++)
        if (!strcmp(s->cameras[i].id, id))
            return i;
    return -1;
}

const char *rtl_scene_camera_id(const rtl_scene *s, int i)
{
    const rtl_camera *c = camera_at(s, i);
    return c ? c->id : NULL;
}

const char *rtl_scene_camera_image_name(const rtl_scene *s, int i)
{
    const rtl_camera *c = camera_at(s, i);
    return c ? c->image_name : NULL;
}

int rtl_scene_camera_width(const rtl_scene *s, int i)
{
    const rtl_camera *c = camera_at(s, i);
    return c ? c->width : 0;
}

int rtl_scene_camera_height(const rtl_scene *s, int i)
{
    const rtl_camera *c = camera_at(s, i);
    return c ? c->height : 0;
}

int rtl_scene_camera_samples(const rtl_scene *s, int i)
{
    const rtl_camera *c = camera_at(s, i);
    return c ? c->num_samples : 0;
}

int rtl_scene_camera_path_tracing(const rtl_scene *s, int i)
{
    const rtl_camera *c = camera_at(s, i);
    return c ? c->path_tracing : 0;
}

double rtl_scene_progress(const rtl_scene *s)
{
    if (!s)
        return 0.0;
    IF_TWIN(s, rtl_double.scene_progress(s->twin));
    long total = atomic_load(&s->ctx->progress_total);
    long done = atomic_load(&s->ctx->progress_done);
    return total > 0 ? (double)done / (double)total : 0.0;
}

void rtl_scene_cancel(rtl_scene *s)
{
    if (!s)
        return;
    atomic_store(&s->ctx->cancel, 1);
#ifndef RTL_DOUBLE
    if (s->twin) /* a signal handler may call this: only flags are set */
        rtl_double.scene_cancel(s->twin);
#endif
}

/* A scene with elements rtlab does not implement renders only when the
 * settings allow it (the CLI then prints each as a warning). */
static rtl_error check_supported(const rtl_scene *s, const struct rtl_settings *st)
{
    if (!s->nunsupported || st->allow_unsupported)
        return RTL_ERROR_NONE;
    if (s->nunsupported == 1)
        return rtl_fail(RTL_ERROR_UNSUPPORTED, "%s; allow-unsupported renders without it", s->unsupported[0]);
    return rtl_fail(RTL_ERROR_UNSUPPORTED, "%s (and %d more unsupported); allow-unsupported renders without them",
                    s->unsupported[0], s->nunsupported - 1);
}

/* The layout the settings ask for (bugs: those that apply, which ray
 * queries without a picture leave out); rebuilt only when it changes,
 * with the accelerator over it. */
static rtl_error commit_geometry(rtl_scene *s, const struct rtl_settings *st, unsigned bugs)
{
    rtl_context *ctx = s->ctx;
    /* One level over everything means instances baked: one mechanism. */
    const rtl_geometry_options opt = {st->instances || st->levels == RTL_LEVELS_1, bugs & RTL_BUGS_GEOMETRY};
    char key[sizeof ctx->geom_key];
    snprintf(key, sizeof key, "%d/%u", opt.flatten, opt.bugs);
    if (ctx->geom && !strcmp(key, ctx->geom_key))
        return RTL_ERROR_NONE;
    rtl_context_drop(ctx, 1);
    double t0 = rtl_now_ms();
    if (!(ctx->geom = rtl_geometry_build(s, &opt)))
        return rtl_get_error();
    ctx->layout_ms = rtl_now_ms() - t0;
    snprintf(ctx->geom_key, sizeof ctx->geom_key, "%s", key);
    return RTL_ERROR_NONE;
}

/* About the rays the structure will serve: a render of every camera
 * traces one per sample of each pixel and a shadow ray per light, and a
 * sequence renders `frames` such scenes on it (auto weighs the build
 * against them). */
static double render_rays(const rtl_scene *s, const struct rtl_settings *st)
{
    double samples = 0;
    for (int c = 0; c < s->ncameras; c++)
        samples += (double)s->cameras[c].width * s->cameras[c].height *
                   (st->render.spp > 0 ? st->render.spp : s->cameras[c].num_samples);
    return samples * (1 + s->nlights) * st->frames;
}

/* The settings that decide what the accelerator looks like; a commit with
 * the same key reuses the structure already built. */
static rtl_error commit(rtl_scene *s, const struct rtl_settings *st, unsigned bugs)
{
    rtl_error err = check_supported(s, st);
    if (err || (err = commit_geometry(s, st, bugs)))
        return err;
    rtl_lights_place(s, s->ctx->geom);
    rtl_context *ctx = s->ctx;
    /* frames and spp change only what a policy (auto) picks, not a structure. */
    char key[sizeof ctx->accel_key];
    /* A sequence rebuilt per mesh keeps meshes apart (levels auto: 2). */
    const int sequence = st->rebuild != RTL_REBUILD_FULL && st->frames > 1;
    snprintf(key, sizeof key, "%s/%s/%d/%s/%s/%s/%s/%s/%s/%s/%s/%s/%s/%s/%d/%s", st->accel->name, st->split_axis_str,
             st->sah_bins, st->tri_test_str, st->levels_str, st->simd_str, st->grid_lambda_str, st->sbvh_budget_str,
             st->kd_traverse_str, st->kd_isect_str, st->accel->choose ? st->frames_str : "",
             st->accel->choose ? st->spp_str : "", st->accel->choose ? st->render_str : "", st->motion_str, sequence,
             ctx->geom_key);
    if (ctx->accel && !strcmp(key, ctx->accel_key))
        return RTL_ERROR_NONE;
    rtl_context_drop(ctx, 0);
    /* The frame before's trees, where it was built the same way. */
    rtl_reuse reuse = {ctx->prev_accel && !strcmp(key, ctx->prev_key) ? ctx->prev_accel : NULL,
                       (rtl_rebuild)st->rebuild, st->refit_limit, .sequence = sequence};
    const int per_mesh = st->rebuild != RTL_REBUILD_FULL && (reuse.prev || sequence);
    if (!per_mesh || !reuse.prev)
        rtl_context_drop_prev(ctx); /* nothing to take: its memory is the new build's */
    const rtl_build_options opt = {st->split_axis, st->sah_bins, st->render.tri_test == RTL_TRI_WATERTIGHT, st->levels,
                                   st->simd, st->render.threads, render_rays(s, st), st->grid_lambda, st->sbvh_budget,
                                   st->kd_traverse, st->kd_isect, (rtl_motion_mode)st->motion,
                                   st->render.render == RTL_RENDER_WAVEFRONT, per_mesh ? &reuse : NULL};
    double t0 = rtl_now_ms();
    ctx->accel = rtl_accel_build(st->accel, ctx->geom, &opt);
    ctx->build_ms = rtl_now_ms() - t0;
    rtl_context_drop_prev(ctx);
    ctx->reuse = reuse, ctx->have_reuse = per_mesh;
    rtl_stats_update(ctx);
    if (!ctx->accel)
        return rtl_get_error();
    snprintf(ctx->accel_key, sizeof ctx->accel_key, "%s", key);
    return RTL_ERROR_NONE;
}

const char *rtl_scene_accel_note(const rtl_scene *s)
{
    IF_TWIN(s, rtl_double.scene_accel_note(s->twin));
    return s && s->ctx->accel ? s->ctx->accel->note : "";
}

static const struct rtl_settings *settings_or_defaults(const rtl_settings *st, struct rtl_settings *local)
{
    if (st)
        return st;
    rtl_settings_init_defaults(local);
    return local;
}

/* ---- tone maps ------------------------------------------------------- */

/* The tone maps camera's LDR images take under st: the tonemap
 * setting's one, none, or the camera's; none before the tonemap stage. */
static const rtl_tonemap *tonemaps_of(const rtl_scene *s, int camera, const struct rtl_settings *st, int *n)
{
    *n = 0;
    if (!s || camera < 0 || camera >= s->ncameras || st->render.stage < RTL_STAGE_TONEMAP || st->tonemap_mode == 1)
        return NULL;
    if (st->tonemap_mode == 2)
        return *n = 1, &st->tonemap;
    *n = s->cameras[camera].ntonemaps;
    return s->cameras[camera].tonemaps;
}

int rtl_scene_camera_tonemap_count(const rtl_scene *s, int camera, const rtl_settings *settings)
{
    struct rtl_settings local;
    int n;
    tonemaps_of(s, camera, settings_or_defaults(settings, &local), &n);
    return n;
}

const char *rtl_scene_camera_tonemap_extension(const rtl_scene *s, int camera, const rtl_settings *settings, int index)
{
    struct rtl_settings local;
    int n;
    tonemaps_of(s, camera, settings_or_defaults(settings, &local), &n);
    if (index < 0 || index >= n)
        return NULL;
    /* The setting's (only where settings were given) or the camera's. */
    return settings && settings->tonemap_mode == 2 ? settings->tonemap.extension
                                                   : s->cameras[camera].tonemaps[index].extension;
}

rtl_image *rtl_image_tonemap(const rtl_image *image, const rtl_scene *s, int camera, const rtl_settings *settings,
                       int index)
{
    rtl_error_clear();
    struct rtl_settings local;
    const struct rtl_settings *st = settings_or_defaults(settings, &local);
    int n;
    const rtl_tonemap *tm = tonemaps_of(s, camera, st, &n);
    if (!image || index < 0 || index >= n) {
        rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "rtl_image_tonemap: no image, or no tone map %d of camera %d (it has %d)",
                 index, camera, n);
        return NULL;
    }
    rtl_image *out = rtl_image_alloc(image->width, image->height);
    if (out && !rtl_tonemap_apply(&tm[index], image, out, st->render.bugs)) {
        rtl_image_release(out);
        return NULL;
    }
    if (out)
        out->x0 = image->x0, out->y0 = image->y0;
    return out;
}

rtl_error rtl_image_write_camera(const rtl_image *image, const rtl_scene *s, int camera, const rtl_settings *settings,
                                 const char *path)
{
    int n = rtl_scene_camera_tonemap_count(s, camera, settings);
    size_t len = path ? strlen(path) : 0;
    int exr = len >= 4 && !strcasecmp(path + len - 4, ".exr");
    if (!n || exr) {
        rtl_error err = rtl_image_write(image, path);
        for (int i = 0; i < n && !err; i++) {
            char to[4096];
            if (snprintf(to, sizeof to, "%.*s%s", (int)(len - 4), path,
                         rtl_scene_camera_tonemap_extension(s, camera, settings, i)) >= (int)sizeof to)
                return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "%s: path too long for its tone maps", path);
            rtl_image *ldr = rtl_image_tonemap(image, s, camera, settings, i);
            err = ldr ? rtl_image_write(ldr, to) : rtl_get_error();
            rtl_image_release(ldr);
        }
        return err;
    }
    rtl_image *ldr = rtl_image_tonemap(image, s, camera, settings, 0);
    rtl_error err = ldr ? rtl_image_write(ldr, path) : rtl_get_error();
    rtl_image_release(ldr);
    return err;
}

/* What a render reads: the settings' own (filled in place by the table),
 * with the benchmark's packet width. */
static rtl_render_params render_params(const struct rtl_settings *st)
{
    rtl_render_params p = st->render;
    p.packet = st->packet == 2 ? 16 : st->packet == 1 ? 8 : 1;
    return p;
}

/* Ray queries without a picture (heatmap, bench) follow the full
 * renderer's rules: no milestone stage or teaching bug applies. */
static rtl_render_params query_params(const struct rtl_settings *st, int stats)
{
    rtl_render_params p = render_params(st);
    p.stats = stats, p.stage = RTL_STAGE_FULL, p.bugs = 0, p.fast = 0;
    return p;
}

#ifndef RTL_DOUBLE
/* precision double: s's twin and the double core's copy of st (NULL, with
 * the error recorded, when either cannot be had); from here on the
 * scene's getters answer for the twin. */
static void *twin_begin(rtl_scene *s, const struct rtl_settings *st, void **twin)
{
    if (!(*twin = rtl_twin(s)))
        return NULL;
    void *d = rtl_twin_settings(st);
    s->twin_active = d != NULL;
    return d;
}

static rtl_error twin_end(void *d, int failed)
{
    rtl_error err = failed ? rtl_twin_fail() : RTL_ERROR_NONE;
    rtl_twin_settings_release(d);
    return err;
}
#define TWIN_ROUTE(s, st, failed, call_on_twin)                                                                        \
    do {                                                                                                               \
        if ((st)->precision) {                                                                                         \
            void *twin, *d = twin_begin(s, st, &twin);                                                                 \
            if (!d)                                                                                                    \
                return failed;                                                                                         \
            call_on_twin;                                                                                              \
        }                                                                                                              \
        (s)->twin_active = 0;                                                                                          \
    } while (0)
#else
#define TWIN_ROUTE(s, st, failed, call_on_twin) ((void)0)
#endif

rtl_error rtl_scene_commit(rtl_scene *s, const rtl_settings *settings)
{
    rtl_error_clear();
    if (!s)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "rtl_scene_commit: NULL scene");
    struct rtl_settings local;
    const struct rtl_settings *st = settings_or_defaults(settings, &local);
    TWIN_ROUTE(s, st, rtl_get_error(), {
        rtl_error e = rtl_double.scene_commit(twin, d);
        return twin_end(d, e != RTL_ERROR_NONE);
    });
    return commit(s, st, st->render.bugs);
}

/* Mean, min and max of the samples img's pixels took (1 without a record). */
static void samples_per_pixel(const struct rtl_image *img, double out[3])
{
    out[0] = out[1] = out[2] = 1.0;
    if (!img->samples)
        return;
    size_t n = (size_t)img->width * img->height;
    double sum = 0, lo = img->samples[0], hi = lo;
    for (size_t i = 0; i < n; i++) {
        double v = img->samples[i];
        sum += v, lo = v < lo ? v : lo, hi = v > hi ? v : hi;
    }
    out[0] = sum / (double)n, out[1] = lo, out[2] = hi;
}

/* Why the region win (x0, y0, x1, y1) of camera cam cannot be rendered
 * under st, or NULL. */
static const char *region_refused(const rtl_camera *cam, const struct rtl_settings *st, const int *win)
{
    if (win[0] < 0 || win[1] < 0 || win[0] >= win[2] || win[1] >= win[3] || win[2] > cam->width ||
        win[3] > cam->height)
        return "the region is empty or outside the camera's image";
    if (st->scale < RTL_R(1.0))
        return "not with scale below 1 (a pixel resampled from its neighbours)";
    if (st->render.adaptive > 0.0f)
        return "not with adaptive sampling (a pixel samples while its neighbours are uncertain)";
    return NULL;
}

/* rtl_render, or with win (x0, y0, x1, y1) rtl_render_region. */
static rtl_image *render(rtl_scene *s, int camera, const rtl_settings *settings, const int *win)
{
    const char *fn = win ? "rtl_render_region" : "rtl_render";
    rtl_error_clear();
    if (!s || !camera_at(s, camera)) {
        rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "%s: %s", fn, s ? "camera index out of range" : "NULL scene");
        return NULL;
    }
    struct rtl_settings local;
    const struct rtl_settings *st = settings_or_defaults(settings, &local);
    const rtl_camera *cam = &s->cameras[camera];
    const char *why = win ? region_refused(cam, st, win) : NULL;
    if (why) {
        rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "%s: %d %d %d %d: %s", fn, win[0], win[1], win[2], win[3], why);
        return NULL;
    }
    TWIN_ROUTE(s, st, NULL, {
        rtl_image *img = win ? rtl_double.render_region(twin, camera, d, win[0], win[1], win[2], win[3])
                             : rtl_double.render(twin, camera, d);
        twin_end(d, !img);
        return img;
    });
    if (commit(s, st, st->render.bugs))
        return NULL;
    /* scale < 1: fewer pixels traced, then resampled to the camera's. */
    int w = win ? win[2] - win[0] : cam->width, h = win ? win[3] - win[1] : cam->height;
    if (st->scale < RTL_R(1.0)) {
        w = (int)rtl_lround((rtl_real)w * st->scale), h = (int)rtl_lround((rtl_real)h * st->scale);
        w = w > 0 ? w : 1, h = h > 0 ? h : 1;
    }
    struct rtl_image *img = rtl_image_alloc(w, h);
    if (!img)
        return NULL;
    rtl_render_params p = render_params(st);
    if (win)
        memcpy(p.window, win, sizeof p.window);
    double t0 = rtl_now_ms();
    rtl_counters counters = {0};
    if (rtl_render_camera(s, s->ctx, camera, &p, img, &counters)) {
        rtl_image_release(img);
        return NULL;
    }
    if (st->render.stats)
        samples_per_pixel(img, s->ctx->render_spp);
    if (!win && (w != cam->width || h != cam->height)) {
        struct rtl_image *full = rtl_image_resized(img, cam->width, cam->height);
        rtl_image_release(img);
        if (!(img = full))
            return NULL;
    }
    img->render_ms = rtl_now_ms() - t0;
    if (st->render.stats) {
        s->ctx->render_counters = counters;
        s->ctx->render_nonfinite = img->nonfinite;
        s->ctx->have_render_counters = 1;
        rtl_stats_update(s->ctx);
    }
    return img;
}

rtl_image *rtl_render(rtl_scene *s, int camera, const rtl_settings *settings)
{
    return render(s, camera, settings, NULL);
}

rtl_image *rtl_render_region(rtl_scene *s, int camera, const rtl_settings *settings, int x0, int y0, int x1, int y1)
{
    const int win[4] = {x0, y0, x1, y1};
    return render(s, camera, settings, win);
}

rtl_image *rtl_render_heatmap(rtl_scene *s, int camera, const rtl_settings *settings, const char *what, double *top)
{
    rtl_error_clear();
    int nodes = what && !strcmp(what, "nodes"), tests = what && !strcmp(what, "tests");
    int spp = what && !strcmp(what, "spp");
    if (!s || !camera_at(s, camera) || !top || !(nodes || tests || spp)) {
        rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "rtl_render_heatmap: %s",
                 !(nodes || tests || spp) ? "what must be nodes, tests or spp" : "NULL argument or camera out of range");
        return NULL;
    }
    if (spp) {
        /* The counts of a real render, with every setting it would take. */
        rtl_image *render = rtl_render(s, camera, settings);
        rtl_image *img = render ? rtl_heatmap_of_samples(render, top) : NULL;
        rtl_image_release(render);
        return img;
    }
    struct rtl_settings local;
    const struct rtl_settings *st = settings_or_defaults(settings, &local);
    TWIN_ROUTE(s, st, NULL, {
        rtl_image *img = rtl_double.render_heatmap(twin, camera, d, what, top);
        twin_end(d, !img);
        return img;
    });
    if (commit(s, st, 0))
        return NULL;
    const rtl_render_params p = query_params(st, 1);
    return rtl_heatmap_render(s, s->ctx, camera, &p, nodes ? RTL_HEAT_NODES : RTL_HEAT_TESTS, top);
}

rtl_error rtl_bench(rtl_scene *s, int camera, const rtl_settings *settings, double min_seconds,
                    rtl_bench_result *result)
{
    rtl_error_clear();
    if (!s || !result || camera < -1 || camera >= s->ncameras)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "rtl_bench: NULL argument or camera out of range");
    struct rtl_settings local;
    const struct rtl_settings *st = settings_or_defaults(settings, &local);
    TWIN_ROUTE(s, st, rtl_get_error(), {
        rtl_error e = rtl_double.bench(twin, camera, d, min_seconds, result);
        return twin_end(d, e != RTL_ERROR_NONE);
    });
    rtl_error err = commit(s, st, 0);
    if (err)
        return err;
    const rtl_render_params p = query_params(st, 0);
    *result = (rtl_bench_result){0};
    result->build_ms = s->ctx->build_ms;
    result->threads = rtl_thread_count(st->render.threads);
    return rtl_bench_run(s, s->ctx, camera, &p, min_seconds, result);
}

rtl_error rtl_bench_rays(rtl_scene *s, const rtl_settings *settings, const char *path, double min_seconds,
                         rtl_bench_rays_result *result)
{
    rtl_error_clear();
    if (!s || !path || !result)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "rtl_bench_rays: NULL argument");
    struct rtl_settings local;
    const struct rtl_settings *st = settings_or_defaults(settings, &local);
    if (st->precision)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "rtl_bench_rays: ray files are float rays (precision float)");
    rtl_error err = commit(s, st, 0);
    if (err)
        return err;
    const rtl_render_params p = query_params(st, 0);
    *result = (rtl_bench_rays_result){0};
    result->threads = rtl_thread_count(st->render.threads);
    return rtl_rays_bench(s, s->ctx, &p, path, min_seconds, result);
}

rtl_error rtl_bench_write_rays(rtl_scene *s, int camera, const rtl_settings *settings, const char *kind,
                               const char *path)
{
    rtl_error_clear();
    if (!s || !kind || !path || camera < 0 || camera >= s->ncameras)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "rtl_bench_write_rays: NULL argument or camera out of range");
    struct rtl_settings local;
    const struct rtl_settings *st = settings_or_defaults(settings, &local);
    if (st->precision)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "rtl_bench_write_rays: ray files are float rays (precision float)");
    rtl_error err = commit(s, st, 0);
    if (err)
        return err;
    const rtl_render_params p = query_params(st, 0);
    return rtl_rays_write(s, s->ctx, camera, &p, kind, path);
}
