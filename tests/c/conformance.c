/* Conformance: renders every scene under the course folders (hw1:
 * $RTLAB_COURSE_SCENES, hw2: $RTLAB_COURSE_SCENES_HW2; recursively) and
 * compares each camera's image with ref/<same sub-folder>/<ImageName>.
 *
 * Per image it prints MAE (0-255 units, all channels), the share of pixels
 * whose largest channel difference exceeds 8, and PSNR; an image fails when
 * MAE > 1.0 or more than 1 % of its pixels are off by more than 8.
 *
 * Then the accelerator gate on the same scenes: every other accelerator's
 * image must be byte-identical to the reference accelerator's, with no
 * NaN or infinite sample (nor has the reference's), and on a
 * sample of camera rays and their shadow rays every accelerator must return
 * naive's closest hit (same primitive, same t) and naive's any-hit answer.
 * A scene with transformed or shared instances is also rendered with
 * instances flattened, which must pass the same accuracy gate; each of
 * the transformation bugs must change at least one hw2 image; and on
 * bvh-wide the wavefront render must give the recursive one's bytes and
 * trace the same rays with the same answers (logged at 40 x 30 pixels).
 * Every structure renders on its default path (naive and the other
 * structures without packets a sample at a time, the rest the wavefront
 * way): the two sum a sample's terms in one order.
 *
 * HW3 images are averages of random samples, so they are judged by the
 * noise gate (docs/scene-format.md, "Judging sampled images"): each camera
 * is rendered with seeds 1 and 2 at its own NumSamples (fewer for the
 * images in fewer_samples, whose full count is too slow), and passes when
 * MAE(seed 1, reference) <= 1.25 MAE(seed 1, seed 2) + 0.25, the mean
 * signed difference from the reference is within +-0.3, and at most 0.5 %
 * of 4 x 4 pixel blocks, averaged, are off by more than 8. Their structure
 * gate renders at RTLAB_GATE_SPP samples (every structure, both instance
 * layouts and both motion modes the same bytes as the reference
 * structure's), and samples rays at times across the exposure.
 *
 * HW4 and HW5 have scene files but no references here, and most of their
 * images and PLY files are missing: a scene that names a missing file
 * must be refused naming it, and one that loads (HW4's Perlin textures on
 * inline geometry) must pass the structure gate as HW3's scenes do (every
 * structure, both instance layouts, both motion modes and both render
 * paths the same bytes, the same rays and answers), at the gate's samples.
 * No HW5 scene renders from what is here, so our own HDR scenes
 * (experiments/scenes/hdr: directional, spot and environment lights, tone
 * maps) take the same gate, and so do our scenes of homework 6's BRDFs
 * (experiments/scenes/brdfs) and its path tracer
 * (experiments/scenes/pathtraced: incoherent bounce rays, light samples,
 * MIS, roulette; every structure the same bytes).
 *
 * Environment:
 *   RTLAB_COURSE_SCENES  the hw1 folder; else RTLAB_COURSE_SCENES_DEFAULT,
 *                        which meson sets
 *   RTLAB_COURSE_SCENES_HW2, _HW3, _HW4, _HW5  likewise the hw2 to hw5
 *                        folders (..._HW2_DEFAULT, ...); a
 *                        folder that is absent is skipped with a message, and
 *                        the test is skipped (exit 77) when all are
 *   RTLAB_HW3_SPP        samples per pixel of the HW3 renders instead of
 *                        each camera's (the sanitized build's budget); the
 *                        noise gate is then printed but not applied, the
 *                        references being made at the full count
 *   RTLAB_GATE_SPP       samples per pixel of the HW3 structure gate (2)
 *   RTLAB_ACCEL          accelerator whose renders are compared with the
 *                        references (default bvh-wide)
 *   RTLAB_GATE           1 (default) or 0: run the accelerator gate
 *   RTLAB_MAX_COST       primitive tests above which a structure renders no
 *                        full image of a scene (default 1e10): the rays of the
 *                        reference structure's render at the gate's settings
 *                        times every primitive for naive and mesh-aabb, which
 *                        test them all, and times the structure's tests per
 *                        camera ray on a sample of pixels for the others; the
 *                        ray sample still covers them
 *   RTLAB_RAY_SAMPLE     camera rays per image in the ray sample (default 20000)
 *   RTLAB_CONFORMANCE_OUT  folder to write the renders to (optional)
 */
#define _XOPEN_SOURCE 700
#include <ftw.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "accel/accel.h"
#include "image/image.h"
#include "render/context.h"
#include "render/render.h"
#include "render/trace.h"
#include "rtlab.h"
#include "variants.h"


static const char *root, *ref_accel, *out_dir;
static double max_cost;
static long ray_sample = 20000;
static int gate, failures, passes, pending;
/* How many hw2 images each transformation bug changed, and hw3 images
 * each sampling bug (at the gate's samples). */
static const char *const hw_bugs[2][3] = {{"normals-by-m", "reversed-transforms", "ignore-reset"},
                                         {"time-per-ray", "correlated-samples", "area-light-no-cosine"}};
enum { NBUGS = 3 };
static int bug_changed[2][NBUGS], hw_images[2], in_hw2, in_hw3, unreferenced;
static int hw3_spp, gate_spp = 2;

static void report(int ok) { ok ? passes++ : failures++; }

static rtl_settings *settings_for(const char *accel)
{
    rtl_settings *st = rtl_settings_new();
    if (rtl_settings_set(st, "accel", accel)) {
        fprintf(stderr, "conformance: %s\n", rtl_get_error_message());
        exit(1);
    }
    return st;
}

static unsigned char *read_png(const char *path, int *w, int *h)
{
    png_image img;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path))
        return NULL;
    img.format = PNG_FORMAT_RGB;
    unsigned char *buf = malloc(PNG_IMAGE_SIZE(img));
    if (!buf || !png_image_finish_read(&img, NULL, buf, 0, NULL)) {
        free(buf);
        png_image_free(&img);
        return NULL;
    }
    *w = (int)img.width;
    *h = (int)img.height;
    return buf;
}

/* Pixels with a NaN or infinite channel: what an 8-bit PNG would hide. */
static size_t nonfinite_pixels(const rtl_image *img)
{
    size_t n = 0;
    for (size_t i = 0; i < (size_t)img->width * img->height; i++)
        n += !(isfinite(img->data[3 * i]) && isfinite(img->data[3 * i + 1]) && isfinite(img->data[3 * i + 2]));
    return n;
}

/* With gate_accuracy 0 only NaN fails: the references were made with the
 * course's fixed ShadowRayEpsilon, and the scaled offset moves reflections
 * and shadow edges by a pixel where that epsilon had (docs/stability.md). */
static void compare_with_reference(const char *name, const char *method, const rtl_image *img,
                                   const unsigned char *ref, int gate_accuracy)
{
    /* NaN or infinite samples (each taken as black), and pixels so. */
    size_t npixels = (size_t)img->width * img->height, off = 0,
           nan = nonfinite_pixels(img) + (size_t)rtl_image_nonfinite_samples(img);
    double sum = 0, sq = 0;
    for (size_t i = 0; i < npixels; i++) {
        int worst = 0;
        for (int c = 0; c < 3; c++) {
            int d = abs((int)rtl_to_byte(img->data[3 * i + c]) - (int)ref[3 * i + c]);
            sum += d;
            sq += (double)d * d;
            worst = d > worst ? d : worst;
        }
        off += worst > 8;
    }
    double mae = sum / (3.0 * npixels), off_pct = 100.0 * off / npixels, mse = sq / (3.0 * npixels);
    double psnr = mse > 0 ? 10 * log10(255.0 * 255.0 / mse) : INFINITY;
    int ok = (!gate_accuracy || (mae <= 1.0 && off_pct <= 1.0)) && nan == 0;
    printf("%s  %-36s MAE %6.3f  off>8 %6.2f%%  PSNR %6.2f dB  NaN %zu  %s%s render %8.1f ms\n", !ok ? "FAIL" : gate_accuracy ? "ok  " : "nan0",
           name, mae, off_pct, psnr, nan, ref_accel, method, img->render_ms);
    report(ok);
}

/* The settings of HW3's structure gate: few samples, and `key` = `value`. */
static rtl_settings *gate_settings(const char *accel, const char *key, const char *value)
{
    rtl_settings *st = settings_for(accel);
    char spp[16];
    snprintf(spp, sizeof spp, "%d", gate_spp);
    if (in_hw3)
        rtl_settings_set(st, "spp", spp);
    if (key)
        rtl_settings_set(st, key, value);
    return st;
}

/* The rays a render at the gate's settings traces, each of which naive
 * and mesh-aabb test against every primitive: what their full image costs
 * (a glass or a mirror makes it several times the pixels). */
static double gate_ray_count(rtl_scene *s, int cam)
{
    rtl_settings *st = gate_settings(ref_accel, "stats", "on");
    rtl_image *img = rtl_render(s, cam, st);
    double rays = 0;
    for (int i = 0; img && i < rtl_scene_stat_count(s); i++)
        if (!strncmp(rtl_scene_stat_name(s, i), "render.rays.", 12))
            rays += rtl_scene_stat_value(s, i);
    rtl_image_release(img);
    rtl_settings_release(st);
    return rays;
}

/* The primitive tests a camera ray costs the named structure, on a grid
 * of about 1,000 of the camera's pixels at time 0. */
static double tests_per_ray(rtl_scene *s, int cam, const char *accel)
{
    const rtl_build_options opt = {.split_axis = RTL_AXIS_LONGEST, .sah_bins = 16};
    rtl_accel *acc = rtl_accel_build(rtl_accel_find(accel), s->ctx->geom, &opt);
    const rtl_camera *c = &s->cameras[cam];
    long npix = (long)c->width * c->height, step = npix / 1000 > 0 ? npix / 1000 : 1, n = 0;
    rtl_counters k = {0};
    for (long p = 0; acc && p < npix; p += step, n++) {
        rtl_ray r = rtl_camera_ray(c, (int)(p % c->width), (int)(p / c->width));
        rtl_query q = {.tmin = 0.0f, .tmax = INFINITY, .counters = &k};
        rtl_hit h;
        rtl_accel_closest(acc, &r, &q, &h);
    }
    rtl_accel_release(acc);
    return n ? (double)k.prim_tests / (double)n : 0.0;
}

/* Every other accelerator must produce the same bytes, but for those whose
 * full image would cost more than RTLAB_MAX_COST primitive tests: naive
 * and mesh-aabb priced at every primitive a ray (they test all, or all of
 * every mesh whose box it enters), the others at their tests per camera
 * ray on a sample of pixels (a uniform grid over a small dense mesh in a
 * big room tests thousands: ton_Roosendaal_smooth). For HW3,
 * want is the reference structure's render at the gate's samples, and the
 * other instance layout and motion mode must give it too. */
static void gate_images(rtl_scene *s, int cam, const rtl_image *want)
{
    const char *name = rtl_scene_camera_image_name(s, cam);
    double rays = gate_ray_count(s, cam), cost = rays * (double)rtl_scene_primitive_count(s);
    size_t n = (size_t)want->width * want->height * 3;
    static const char *const hw3_variants[][2] = {{NULL, NULL}, {"instances", "flatten"}, {"motion", "lerp"}};
    double tests = 0; /* the structure's price, found at its first variant */
    for (int a = 0, k = 0; a < rtl_accel_count(); k = in_hw3 && k + 1 < 3 ? k + 1 : (a++, 0)) {
        const char *other = rtl_accel_name(a);
        if (!strcmp(other, "auto"))
            continue;
        /* The reference made want: its other layouts are affordable
         * without a build to price them. */
        if (!k && !strcmp(other, ref_accel)) {
            tests = 0.0;
            continue;
        }
        if (!k)
            tests = !strcmp(other, "naive") || !strcmp(other, "mesh-aabb") ? cost : rays * tests_per_ray(s, cam, other);
        if (tests > max_cost) {
            printf("pend  %-36s %-10s %.1e primitive tests is over RTLAB_MAX_COST (rays sampled below)\n", name,
                   other, tests);
            pending++;
            continue;
        }
        /* Each on its default path: a structure with packets renders the
         * wavefront way, one without a sample at a time, to the same bytes. */
        rtl_settings *st = gate_settings(other, hw3_variants[k][0], hw3_variants[k][1]);
        rtl_image *img = rtl_render(s, cam, st);
        size_t differ = img ? 0 : n;
        for (size_t i = 0; img && i < n; i++)
            differ += rtl_to_byte(img->data[i]) != rtl_to_byte(want->data[i]);
        /* Every structure's render has no NaN or infinite sample either. */
        size_t nan = img ? (size_t)rtl_image_nonfinite_samples(img) + nonfinite_pixels(img) : 0;
        /* Embree's own triangle and sphere tests may decide grazing rays
         * and shared edges the other way: it is held to 0.1 %, not to 0;
         * so is a flattened layout, whose baked triangles round apart. */
        int exact = strcmp(other, "embree") != 0 && k != 1, ok = (exact ? !differ : differ <= n / 1000) && !nan;
        char label[64];
        snprintf(label, sizeof label, "%s%s%s", other, k ? " " : "", k ? hw3_variants[k][1] : "");
        printf("%s  %-36s %-16s %zu of %zu channel values differ from %s, NaN %zu\n",
               !ok ? "FAIL" : differ ? "near" : "same", name, label, differ, n, ref_accel, nan);
        report(ok);
        rtl_image_release(img);
        rtl_settings_release(st);
    }
}

/* Naive's answers on the sampled rays, found once per camera and held
 * against every accelerator and variant: camera rays through a grid of
 * pixels, and a shadow ray from each hit to each point light and to each
 * area light's centre. */
typedef struct sampled {
    long n;
    rtl_ray *rays;
    int *found;
    rtl_hit *hits;
    rtl_vec3 *origins;     /* of the shadow rays, where a camera ray hit */
    unsigned char *blocked; /* n x lights */
} sampled;

/* The shadow rays' targets: each point light, and each area light's centre. */
static int light_count(const rtl_scene *s) { return s->nlights; }

static int sample_naive(rtl_scene *s, int cam, const rtl_accel *naive, sampled *sm)
{
    const rtl_camera *c = &s->cameras[cam];
    long npix = (long)c->width * c->height, step = npix / ray_sample > 0 ? npix / ray_sample : 1;
    long n = (npix + step - 1) / step, nl = light_count(s) > 0 ? light_count(s) : 1;
    *sm = (sampled){n, malloc(n * sizeof *sm->rays), malloc(n * sizeof *sm->found), malloc(n * sizeof *sm->hits),
                    malloc(n * sizeof *sm->origins), malloc(n * nl)};
    if (!sm->rays || !sm->found || !sm->hits || !sm->origins || !sm->blocked)
        return 0;
    const rtl_tracer tr = {.scene = s, .geom = s->ctx->geom, .accel = naive, .stage = RTL_STAGE_GLOSSY};
    /* Each ray on its own: naive tests every primitive, so both cores. */
#pragma omp parallel for schedule(dynamic, 64)
    for (long i = 0; i < n; i++) {
        long p = i * step;
        rtl_query q = {.tmin = 0.0f, .tmax = INFINITY};
        sm->rays[i] = rtl_camera_ray(c, (int)(p % c->width), (int)(p / c->width));
        /* Times across the exposure, where anything moves. */
        sm->rays[i].time = (rtl_real)(i % 101) / RTL_R(101.0);
        if (!(sm->found[i] = rtl_accel_closest(naive, &sm->rays[i], &q, &sm->hits[i])))
            continue;
        rtl_surface sf;
        rtl_surface_at(&tr, &sm->rays[i], &sm->hits[i], &sf);
        rtl_vec3 o = sm->origins[i] = rtl_spawn_ray(&tr, &sf, sf.ng).o;
        for (int l = 0; l < light_count(s); l++) {
            rtl_ray sr = {o, v3_sub(rtl_light_centre(&s->lights[l], o), o), sm->rays[i].time};
            rtl_query sq = {.tmin = 0.0f, .tmax = 1.0f};
            sm->blocked[i * nl + l] = (unsigned char)rtl_accel_any(naive, &sr, &sq);
        }
    }
    return 1;
}

static void sampled_free(sampled *sm)
{
    free(sm->rays);
    free(sm->found);
    free(sm->hits);
    free(sm->origins);
    free(sm->blocked);
}

/* The light a hit is on (an emitter's), or -1. */
static int hit_light(const rtl_scene *s, const rtl_hit *h)
{
    const rtl_geometry *g = s->ctx->geom;
    if (!s->object_light || !g->instance_object)
        return -1;
    if (h->prim < g->ntris)
        return s->object_light[g->instance_object[rtl_geometry_instance_of(g, h->prim)]];
    return h->prim < g->ntris + g->nspheres ? s->object_light[g->sphere_object[h->prim - g->ntris]] : -1;
}

/* The sampled queries on which acc disagrees with naive. Embree is held
 * to agreement, not to the last bit; and not on a segment from a point of
 * an emitter to the point the light's centre stands for on that same
 * emitter: it lies within ShadowRayEpsilon of the emitter's own plane, a
 * grazing segment on which Embree's triangle test and rtlab's part
 * (measured on our lamps scene: 464 such segments of a LightMesh panel
 * seen from below, and 14 closest hits, of 85,086 queries). */
static long gate_variant_rays(const rtl_scene *s, const sampled *sm, const rtl_accel *acc, int exact, long *rays)
{
    long bad = 0, traced = 0, nl = light_count(s) > 0 ? light_count(s) : 1;
#pragma omp parallel for schedule(dynamic, 64) reduction(+ : bad, traced)
    for (long i = 0; i < sm->n; i++) {
        rtl_query q = {.tmin = 0.0f, .tmax = INFINITY};
        rtl_hit got;
        int hit = rtl_accel_closest(acc, &sm->rays[i], &q, &got);
        const rtl_hit *w = &sm->hits[i];
        ++traced;
        if (hit != sm->found[i] || (hit && (w->prim != got.prim || w->t != got.t))) {
            bad++;
            continue;
        }
        for (int l = 0; hit && l < light_count(s); l++) {
            if (!exact && hit_light(s, w) == l)
                continue;
            rtl_vec3 o = sm->origins[i];
            rtl_ray sr = {o, v3_sub(rtl_light_centre(&s->lights[l], o), o), sm->rays[i].time};
            rtl_query sq = {.tmin = 0.0f, .tmax = 1.0f};
            bad += rtl_accel_any(acc, &sr, &sq) != sm->blocked[i * nl + l];
            ++traced;
        }
    }
    *rays += traced;
    return bad;
}

static void gate_rays(rtl_scene *s, int cam)
{
    const rtl_geometry *g = s->ctx->geom;
    const rtl_build_options opt = {.split_axis = RTL_AXIS_LONGEST, .sah_bins = 16};
    rtl_accel *naive = rtl_accel_build(rtl_accel_find("naive"), g, &opt);
    sampled sm = {0};
    if (!naive || !sample_naive(s, cam, naive, &sm)) {
        printf("FAIL  %-36s out of memory for the sampled rays\n", rtl_scene_camera_image_name(s, cam));
        report(0);
        sampled_free(&sm);
        rtl_accel_release(naive);
        return;
    }
    for (int a = 0; a < rtl_accel_type_count(); a++) {
        const rtl_accel_type *t = rtl_accel_type_at(a);
        if (!strcmp(t->name, "naive") || t->choose)
            continue;
        gate_variant v[GATE_MAX_VARIANTS];
        /* Where anything moves, both motion modes. */
        for (int m = 0; m < (rtl_geometry_moving(g) ? 2 : 1); m++)
            for (int k = 0, n = gate_variants(t, opt, v); k < n; k++) {
                v[k].opt.motion = m ? RTL_MOTION_LERP : RTL_MOTION_SWEPT;
                rtl_accel *acc = rtl_accel_build(t, g, &v[k].opt);
                /* Embree has its own triangle test: it is held to agreement, not to
                 * the last bit (docs/accelerators.md). */
                int exact = strcmp(t->name, "embree") != 0;
                long rays = 0, bad = acc ? gate_variant_rays(s, &sm, acc, exact, &rays) : 0;
                int ok = acc && (exact ? bad == 0 : bad <= rays / 1000);
                printf("%s  %-36s %-26s%s %ld of %ld sampled rays disagree with naive\n", ok ? "rays" : "FAIL",
                       rtl_scene_camera_image_name(s, cam), v[k].label, m ? " lerp" : "", bad, rays);
                report(ok);
                rtl_accel_release(acc);
            }
    }
    sampled_free(&sm);
    rtl_accel_release(naive);
}

/* Channel values of a and b that become different bytes. */
static size_t bytes_differ(const rtl_image *a, const rtl_image *b)
{
    size_t n = (size_t)a->width * a->height * 3, d = 0;
    for (size_t i = 0; i < n; i++)
        d += rtl_to_byte(a->data[i]) != rtl_to_byte(b->data[i]);
    return d;
}

/* Instances flattened into world-space triangles: the same image to within
 * the rounding of the two ways of intersecting, so the same accuracy gate. */
static void check_flatten(rtl_scene *s, int cam, const rtl_image *shared, const unsigned char *ref)
{
    const rtl_geometry *g = s->ctx->geom;
    int instanced = g->nmeshes != g->ninstances;
    for (uint32_t i = 0; i < g->ninstances; i++)
        instanced |= g->instances[i].xform >= 0;
    if (!instanced)
        return; /* flatten would lay out the same geometry */
    rtl_settings *st = settings_for(ref_accel);
    rtl_settings_set(st, "instances", "flatten");
    rtl_image *img = rtl_render(s, cam, st);
    if (img) {
        compare_with_reference(rtl_scene_camera_image_name(s, cam), " instances flatten", img, ref, 1);
        printf("      %-36s instances flatten: %zu of %zu channel values differ from shared\n",
               rtl_scene_camera_image_name(s, cam), bytes_differ(img, shared), (size_t)img->width * img->height * 3);
    } else {
        report(0);
    }
    rtl_image_release(img);
    rtl_settings_release(st);
}

/* Which of the homework's bugs (hw 0: hw2's, 1: hw3's) change this image. */
static void check_bugs(rtl_scene *s, int cam, const rtl_image *good, int hw)
{
    hw_images[hw]++;
    for (int b = 0; b < NBUGS; b++) {
        rtl_settings *st = gate_settings(ref_accel, "bug", hw_bugs[hw][b]);
        rtl_image *img = rtl_render(s, cam, st);
        size_t d = img ? bytes_differ(img, good) : 0;
        printf("bug   %-36s %-20s %zu channel values change\n", rtl_scene_camera_image_name(s, cam), hw_bugs[hw][b],
               d);
        bug_changed[hw][b] += d > 0;
        rtl_image_release(img);
        rtl_settings_release(st);
    }
}

static int record_order(const void *a, const void *b) { return memcmp(a, b, sizeof(rtl_ray_record)); }

/* The rays of the camera's render at 40 x 30 (the same window, coarser),
 * one thread, 2 samples for HW3, the given path, sorted; NULL on failure. */
static rtl_ray_log *logged_rays(rtl_scene *s, int cam, rtl_render_path path)
{
    rtl_settings *st = settings_for("bvh-wide");
    rtl_error err = rtl_scene_commit(s, st);
    rtl_settings_release(st);
    rtl_ray_log *log = calloc(1, sizeof *log);
    rtl_image *img = rtl_image_alloc(40, 30);
    rtl_render_params p = {.threads = 1, .cull = RTL_CULL_PRIMARY, .stage = RTL_STAGE_GLOSSY, .max_depth = -1,
                           .spp = in_hw3 ? gate_spp : 0, .seed = 1, .light_samples = 1, .render = path, .log = log};
    rtl_counters c = {0};
    if (err || !log || !img || rtl_render_camera(s, s->ctx, cam, &p, img, &c) || log->failed) {
        if (log)
            free(log->at);
        free(log);
        log = NULL;
    } else {
        qsort(log->at, log->n, sizeof *log->at, record_order);
    }
    rtl_image_release(img);
    return log;
}

/* The wavefront's rays are the recursive path's, each with its answer. */
static void check_render_rays(rtl_scene *s, int cam)
{
    rtl_ray_log *a = logged_rays(s, cam, RTL_RENDER_RECURSIVE), *b = logged_rays(s, cam, RTL_RENDER_WAVEFRONT);
    int ok = a && b && a->n == b->n && !memcmp(a->at, b->at, a->n * sizeof *a->at);
    printf("%s  %-36s wavefront rays   %zu rays at 40x30, %zu by the recursive path: %s\n", ok ? "ok  " : "FAIL",
           rtl_scene_camera_image_name(s, cam), b ? b->n : 0, a ? a->n : 0, ok ? "the same, with the same answers" : "they differ");
    report(ok);
    for (int k = 0; k < 2; k++) {
        rtl_ray_log *l = k ? b : a;
        if (l)
            free(l->at);
        free(l);
    }
}

/* The wavefront render against the recursive one, on bvh-wide (which
 * has packet queries): the same bytes, a sample's terms being added in
 * one order either way; HW3 at the gate's samples. */
static void check_render_paths(rtl_scene *s, int cam)
{
    rtl_image *img[2];
    for (int k = 0; k < 2; k++) {
        rtl_settings *st = gate_settings("bvh-wide", "render", k ? "wavefront" : "recursive");
        img[k] = rtl_render(s, cam, st);
        rtl_settings_release(st);
    }
    size_t n = img[0] && img[1] ? (size_t)img[0]->width * img[0]->height * 3 : 0, differ = 0;
    for (size_t i = 0; i < n; i++)
        differ += rtl_to_byte(img[0]->data[i]) != rtl_to_byte(img[1]->data[i]);
    int ok = n && !differ;
    check_render_rays(s, cam);
    printf("%s  %-36s wavefront        %zu of %zu channel values differ from recursive; render %.1f ms, "
           "recursive %.1f ms\n",
           ok ? "ok  " : "FAIL", rtl_scene_camera_image_name(s, cam), differ, n, n ? img[1]->render_ms : 0.0,
           n ? img[0]->render_ms : 0.0);
    report(ok);
    rtl_image_release(img[0]);
    rtl_image_release(img[1]);
}

/* HW3 images gated at fewer samples than their own, to keep the suite's
 * time: the wine glass's 900 take 2 x 4 minutes, and at 100 the gate
 * still tells its base rendered right (0.36 % of blocks off, passed) from
 * the dark base that refracting from air at wrongly wound faces gave
 * (0.51 %, failed); at 900 it passes too (docs/scene-format.md). */
static const struct {
    const char *image;
    int spp;
} fewer_samples[] = {{"wine_glass.png", 100}};

static int gated_spp(const char *name)
{
    for (size_t i = 0; i < sizeof fewer_samples / sizeof fewer_samples[0]; i++)
        if (!strcmp(name, fewer_samples[i].image))
            return fewer_samples[i].spp;
    return 0;
}

/* The noise gate's three numbers and its verdict, of 8-bit renders with
 * seeds 1 and 2 against the reference (see the top of this file). */
static void noise_gate(const char *name, const rtl_image *a, const rtl_image *b, const unsigned char *ref)
{
    int w = a->width, h = a->height, bw = w / 4, bh = h / 4;
    size_t n = (size_t)w * h * 3, off = 0;
    double mae = 0, noise = 0, bias = 0;
    for (size_t i = 0; i < n; i++) {
        int x = rtl_to_byte(a->data[i]), y = rtl_to_byte(b->data[i]);
        mae += abs(x - ref[i]), noise += abs(x - y), bias += x - ref[i];
    }
    mae /= (double)n, noise /= (double)n, bias /= (double)n;
    for (int by = 0; by < bh; by++)
        for (int bx = 0; bx < bw; bx++) {
            int worst = 0;
            for (int c = 0; c < 3; c++) {
                int d = 0;
                for (int y = 4 * by; y < 4 * by + 4; y++)
                    for (int x = 4 * bx; x < 4 * bx + 4; x++) {
                        size_t i = ((size_t)y * w + x) * 3 + c;
                        d += rtl_to_byte(a->data[i]) - ref[i];
                    }
                worst = abs(d) > worst ? abs(d) : worst;
            }
            off += worst > 8 * 16;
        }
    double blocks = bw && bh ? 100.0 * off / ((double)bw * bh) : 0;
    int ok = mae <= 1.25 * noise + 0.25 && fabs(bias) <= 0.3 && blocks <= 0.5;
    printf("%s  %-36s MAE %6.3f  seeds apart %6.3f  bias %+6.3f  blocks>8 %5.2f%%  render %8.1f ms%s\n",
           hw3_spp ? "info" : ok ? "ok  " : "FAIL", name, mae, noise, bias, blocks, a->render_ms,
           hw3_spp ? " (fewer samples than the reference's: not gated)" : "");
    report(ok || hw3_spp);
}

/* A HW3 camera: the noise gate at the camera's samples (or RTLAB_HW3_SPP),
 * then the structure gate at the gate's. */
static void check_sampled_camera(rtl_scene *s, int cam, const unsigned char *want)
{
    const char *name = rtl_scene_camera_image_name(s, cam);
    char spp[16];
    int few_spp = hw3_spp ? hw3_spp : gated_spp(name);
    snprintf(spp, sizeof spp, "%d", few_spp);
    rtl_image *img[2] = {NULL, NULL};
    for (int k = 0; k < 2; k++) {
        rtl_settings *st = settings_for(ref_accel);
        rtl_settings_set(st, "seed", k ? "2" : "1");
        if (few_spp)
            rtl_settings_set(st, "spp", spp);
        img[k] = rtl_render(s, cam, st);
        rtl_settings_release(st);
    }
    if (img[0] && img[1]) {
        noise_gate(name, img[0], img[1], want);
        if (out_dir) {
            char out[8192];
            snprintf(out, sizeof out, "%s/%s", out_dir, name);
            rtl_image_write(img[0], out);
        }
    } else {
        printf("FAIL  %-36s %s\n", name, rtl_get_error_message());
        report(0);
    }
    rtl_settings *st = gate_settings(ref_accel, NULL, NULL);
    rtl_image *few = gate ? rtl_render(s, cam, st) : NULL;
    if (few) {
        check_render_paths(s, cam);
        gate_images(s, cam, few);
        gate_rays(s, cam);
        check_bugs(s, cam, few, 1);
    }
    rtl_image_release(few);
    rtl_settings_release(st);
    rtl_image_release(img[0]);
    rtl_image_release(img[1]);
}

/* A camera without a reference (HW4, HW5): the reference structure's render at
 * the gate's samples is what every other structure and path must give. */
static void check_unreferenced_camera(rtl_scene *s, int cam)
{
    rtl_settings *st = gate_settings(ref_accel, NULL, NULL);
    rtl_image *img = rtl_render(s, cam, st);
    const char *name = rtl_scene_camera_image_name(s, cam);
    size_t nan = img ? (size_t)rtl_image_nonfinite_samples(img) + nonfinite_pixels(img) : 0;
    printf("%s  %-36s %s, NaN %zu\n", img && !nan ? "ok  " : "FAIL", name, img ? "renders" : rtl_get_error_message(),
           nan);
    report(img && !nan);
    if (img && gate) {
        check_render_paths(s, cam);
        gate_images(s, cam, img);
        gate_rays(s, cam);
    }
    rtl_image_release(img);
    rtl_settings_release(st);
    fflush(stdout);
}

static void check_camera(rtl_scene *s, int cam, const char *rel_dir, const rtl_settings *st)
{
    if (unreferenced) {
        check_unreferenced_camera(s, cam);
        return;
    }
    char ref[8192];
    const char *name = rtl_scene_camera_image_name(s, cam);
    snprintf(ref, sizeof ref, "%s/ref/%s%s%s", root, rel_dir, *rel_dir ? "/" : "", name);
    int w, h;
    unsigned char *want = read_png(ref, &w, &h);
    rtl_image *img = want && !in_hw3 ? rtl_render(s, cam, st) : NULL;
    if (want && in_hw3) {
        if (rtl_scene_camera_width(s, cam) == w && rtl_scene_camera_height(s, cam) == h)
            check_sampled_camera(s, cam, want);
        else
            printf("FAIL  %-36s size differs from the reference\n", name), report(0);
        free(want);
        fflush(stdout);
        return;
    }
    if (!want || !img || w != img->width || h != img->height) {
        printf("FAIL  %-36s %s\n", name,
               !want ? "no reference image" : !img ? rtl_get_error_message() : "size differs from the reference");
        report(0);
    } else {
        compare_with_reference(name, "", img, want, 1);
        /* The robust methods of the stability study: no NaN pixel either. */
        rtl_settings *robust = settings_for(ref_accel);
        rtl_settings_set(robust, "tri-test", "watertight");
        rtl_settings_set(robust, "offset", "scaled");
        rtl_image *img2 = rtl_render(s, cam, robust);
        if (img2)
            compare_with_reference(name, " watertight scaled", img2, want, 0);
        else
            report(0);
        rtl_image_release(img2);
        rtl_settings_release(robust);
        if (out_dir) {
            char out[8192];
            snprintf(out, sizeof out, "%s/%s", out_dir, name);
            rtl_image_write(img, out);
        }
        if (gate) {
            check_render_paths(s, cam);
            gate_images(s, cam, img);
            gate_rays(s, cam);
        }
        check_flatten(s, cam, img, want);
        if (in_hw2)
            check_bugs(s, cam, img, 0);
    }
    fflush(stdout);
    rtl_image_release(img);
    free(want);
}

static int visit(const char *path, const struct stat *sb, int type, struct FTW *ftw)
{
    (void)sb;
    size_t n = strlen(path), nroot = strlen(root);
    if (type != FTW_F || n < 5 || strcmp(path + n - 5, ".json") || strstr(path + nroot, "/ref/"))
        return 0;
    char rel_dir[4096];
    int rel_len = ftw->base > (int)nroot + 1 ? ftw->base - (int)nroot - 2 : 0;
    snprintf(rel_dir, sizeof rel_dir, "%.*s", rel_len, path + nroot + 1);
    rtl_scene *s = rtl_scene_load(path);
    /* A HW4 or HW5 scene whose image or PLY file is missing here:
     * refused, the file named. */
    int refused = !s && unreferenced && strstr(rtl_get_error_message(), "No such file");
    if (!s) {
        printf("%s  %-36s %s\n", refused ? "ok  " : "FAIL", path + nroot + 1, rtl_get_error_message());
        report(refused);
        return 0;
    }
    rtl_settings *st = settings_for(ref_accel);
    for (int c = 0; c < rtl_scene_camera_count(s); c++)
        check_camera(s, c, rel_dir, st);
    rtl_settings_release(st);
    rtl_scene_release(s);
    return 0;
}

/* The folder the environment names for one homework, or NULL. */
static const char *course_folder(const char *var, const char *fallback)
{
    const char *dir = getenv(var);
    if (!dir || !*dir)
        dir = getenv(fallback);
    struct stat sb;
    if (!dir || !*dir || stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
        printf("SKIP: %s: the course scenes are absent (%s=%s); point it at a folder such as "
               "../shared/scenes/course/%s\n",
               var, var, dir ? dir : "", strstr(var, "HW5")   ? "hw5"
               : strstr(var, "HW4") ? "hw4"
               : strstr(var, "HW3") ? "hw3"
               : strstr(var, "HW2") ? "hw2"
                                    : "hw1");
        return NULL;
    }
    return dir;
}

int main(void)
{
    const char *hw1 = course_folder("RTLAB_COURSE_SCENES", "RTLAB_COURSE_SCENES_DEFAULT");
    const char *hw2 = course_folder("RTLAB_COURSE_SCENES_HW2", "RTLAB_COURSE_SCENES_HW2_DEFAULT");
    const char *hw3 = course_folder("RTLAB_COURSE_SCENES_HW3", "RTLAB_COURSE_SCENES_HW3_DEFAULT");
    const char *hw4 = course_folder("RTLAB_COURSE_SCENES_HW4", "RTLAB_COURSE_SCENES_HW4_DEFAULT");
    const char *hw5 = course_folder("RTLAB_COURSE_SCENES_HW5", "RTLAB_COURSE_SCENES_HW5_DEFAULT");
    const char *own_hdr = RTLAB_SOURCE_ROOT "/experiments/scenes/hdr";
    const char *own_brdfs = RTLAB_SOURCE_ROOT "/experiments/scenes/brdfs";
    const char *own_pathtraced = RTLAB_SOURCE_ROOT "/experiments/scenes/pathtraced";
    if (getenv("RTLAB_HW3_SPP"))
        hw3_spp = atoi(getenv("RTLAB_HW3_SPP")) > 0 ? atoi(getenv("RTLAB_HW3_SPP")) : 0;
    if (getenv("RTLAB_GATE_SPP") && atoi(getenv("RTLAB_GATE_SPP")) > 0)
        gate_spp = atoi(getenv("RTLAB_GATE_SPP"));
    /* The fastest structure: every other must give its bytes, so the choice
     * moves no check, and bvh-sah's HW3 renders took twice as long. */
    ref_accel = getenv("RTLAB_ACCEL") ? getenv("RTLAB_ACCEL") : "bvh-wide";
    out_dir = getenv("RTLAB_CONFORMANCE_OUT");
    gate = !getenv("RTLAB_GATE") || strcmp(getenv("RTLAB_GATE"), "0");
    max_cost = getenv("RTLAB_MAX_COST") ? atof(getenv("RTLAB_MAX_COST")) : 1e10;
    if (getenv("RTLAB_RAY_SAMPLE") && atol(getenv("RTLAB_RAY_SAMPLE")) > 0)
        ray_sample = atol(getenv("RTLAB_RAY_SAMPLE"));
    const char *roots[8] = {hw1, hw2, hw3, hw4, hw5, own_hdr, own_brdfs, own_pathtraced};
    for (int r = 0; r < 8; r++) {
        if (!(root = roots[r]))
            continue;
        /* HW4's and HW5's scenes are gated as HW3's are: at the gate's samples. */
        in_hw2 = r == 1, in_hw3 = r >= 2, unreferenced = r >= 3;
        printf("conformance: scenes under %s, reference accelerator %s, gate %s\n", root, ref_accel,
               gate ? "on" : "off");
        if (nftw(root, visit, 16, FTW_PHYS) != 0) {
            perror(root);
            return 1;
        }
    }
    /* Each classic HW2 and HW3 mistake shows on some course image of its homework. */
    for (int hw = 0; hw < 2; hw++)
        for (int b = 0; (hw ? hw3 && gate : hw2 != NULL) && b < NBUGS; b++) {
            printf("%s  bug %-20s changes %d of %d hw%d images\n", bug_changed[hw][b] ? "ok  " : "FAIL",
                   hw_bugs[hw][b], bug_changed[hw][b], hw_images[hw], hw + 2);
            report(bug_changed[hw][b] > 0);
        }
    printf("conformance: %d passed, %d failed, %d pending\n", passes, failures, pending);
    return failures ? 1 : 0;
}
