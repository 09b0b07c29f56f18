/* rtlab: render the cameras of a scene file. A thin client of librtlab:
 * it maps options onto settings, shows progress and prints timings. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <getopt.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "rtlab.h"
#include "scene_args.h"
#include "video.h"

typedef struct options {
    const char *scene;         /* bench's, or the one being rendered */
    char *const *scenes;       /* every scene to render, in order */
    int nscenes;
    const char *video;         /* --video: the frames assembled here */
    const char *dask;          /* --dask: the scheduler the run is handed to */
    /* The settings given, in order, for --dask to pass on. */
    const char *given[96][2];
    int ngiven;
    double fps;
    /* The images written, in order (--video's frames, and repeats warned
     * of): NUL-ended, one after another in one growing block, name_at[i]
     * where the i-th starts. One block, not a string apiece: a long
     * sequence's small strings, each left among a frame's freed arrays,
     * kept the heap from shrinking (peak resident 34 MB after 300 deform
     * frames, against 12 MB without them). */
    char *names;
    size_t names_len, names_cap, *name_at;
    int nframes, cap_frames;
    const char *output_dir;
    const char *camera;
    int exr, quiet, stats;
    char last_note[320]; /* the accelerator's note last printed */
    const char *heatmap; /* NULL, "nodes" or "tests" */
    double bench_seconds;
    int bench_all; /* bench --accel all */
    const char *rays;              /* bench --rays: a RAY1 file to time */
    const char *write_kind, *write_path; /* bench --write-rays KIND FILE */
} options;

static rtl_scene *volatile current_scene;
static volatile sig_atomic_t interrupted;

static void on_signal(int sig)
{
    (void)sig;
    interrupted = 1;
    if (current_scene)
        rtl_scene_cancel(current_scene);
}

static void usage(FILE *f)
{
    fprintf(f, "usage: rtlab [options] scene.json|folder [more ...]\n"
               "Renders every camera of a METU CENG 795 scene to its ImageName; several scenes (an\n"
               "animation's frames; a folder: its .json files, frame9 before frame10) in one run,\n"
               "reusing the geometry and structure of the one before when they are the same.\n\n"
               "       rtlab bench [--accel NAME|all] [--threads N] [--cull MODE] [--tri-test TEST]\n"
               "                   [--instances MODE] [--levels N] [--simd ISA] [--packet W] [--seconds S] scene.json\n"
               "Bench traces without shading and prints one line of ray throughput per accelerator.\n\n"
               "  --accel NAME       acceleration structure (see --list-accels; default auto)\n"
               "  --cull MODE        back-face culling: none, primary (camera rays) or all (default primary)\n"
               "  --split-axis AXIS  bvh-median split axis: longest or random (default longest)\n"
               "  --sah-bins N       bvh-sah bins per axis, 2..64 (default 16)\n"
               "  --grid-lambda L    grid cells per primitive, about (default 4)\n"
               "  --sbvh-budget B    bvh-sbvh extra references, at most B x the primitives (default 1)\n"
               "  --kd-traverse-cost C, --kd-isect-cost C\n"
               "                     kdtree SAH costs of a step and a test (default 1 and 80)\n"
               "  --tri-test TEST    ray-triangle test: mt (Moller-Trumbore, default) or watertight\n"
               "  --offset MODE      secondary-ray origins: fixed (ShadowRayEpsilon, default) or scaled\n"
               "                     (a few ulps of the hit point: holds at any scene scale)\n"
               "  --max-depth N      cap the recursion at N bounces, below the scene's MaxRecursionDepth\n"
               "                     (default scene)\n"
               "  --spp N            samples per pixel for every camera, overriding NumSamples (default\n"
               "                     scene: each camera's NumSamples)\n"
               "  --sampler NAME     how each sampled dimension's values are placed (see --list-samplers;\n"
               "                     default stratified)\n"
               "  --integrator NAME  what computes the light along each ray (see --list-integrators;\n"
               "                     default scene: each camera's Renderer, whitted or path)\n"               "  --adaptive T       adaptive sampling: a pixel stops once the standard error of its mean\n"
               "                     is at most T levels of 255 (0, the default: off); the sample count\n"
               "                     is the cap\n"
               "  --adaptive-min N   samples every pixel takes before its first test (default 16)\n"
               "  --adaptive-window R  a pixel samples on while one within R pixels is above the target\n"
               "                     (default 1: the 3x3 around it; 0: its own test alone)\n"
               "  --light-samples K  shadow rays to each area light per hit (default 1)\n"
               "  --render PATH      wavefront (a 4x4 pixel block's samples traced a bounce at a time,\n"
               "                     each kind of ray in packets; default) or recursive (a sample at a\n"
               "                     time, its rays one at a time): the same rays, the same bytes\n"
               "  --seed S           of every random number a render draws, 0..4294967295 (default 1):\n"
               "                     the same seed gives the same image on any thread count\n"
               "  --motion MODE      moving objects' boxes: swept (each box covers the whole exposure;\n"
               "                     default) or lerp (top-level boxes at time 0 and 1, interpolated)\n"
               "  --fast-math on     approximate pow and normalisation in shading (default off)\n"
               "  --texture-filter F every image texture looked up nearest, bilinear or trilinear\n"
               "                     (default scene: each texture's Interpolation)\n"
               "  --env-sampler S    every environment light's directions drawn cosine, uniform or\n"
               "                     importance (by the image's luminance; default scene: its Sampler)\n"
               "  path tracing (a PathTracing camera, or --integrator path), each in place of the\n"
               "  camera's RendererParams, MinRecursionDepth, SplittingFactor, SampleMaxVal:\n"
               "  --bsdf-sampling S  uniform (over the hemisphere) or importance (each BRDF's own)\n"
               "  --nee on|off       next-event estimation: emitters and environments sampled at each hit\n"
               "  --mis M            off, balance or power: light found both ways, weighed\n"
               "  --roulette on|off  Russian roulette past --min-depth N bounces\n"
               "  --splitting N      rays the first hit sends on (1..1024)\n"
               "  --sample-max V     each sample's channels clamped to V (0: none)\n"
               "  --tonemap T        photographic, filmic or aces[:key[:burn[:saturation[:gamma]]]] in\n"
               "                     place of every camera's Tonemap, or none (default scene)\n"
               "  --scale S          trace S x the resolution (0 < S <= 1), resampled bilinearly to the\n"
               "                     camera's: a preview (default 1)\n"
               "  --precision P      float (default) or double: rays, intersections, structures and\n"
               "                     shading in double (a second build of the core; no bvh-wide, embree)\n"
               "  --instances MODE   shared (a mesh stored once, rays enter each instance; default) or\n"
               "                     flatten (every instance baked into world-space triangles)\n"
               "  --levels N         hierarchies: auto (one tree over the world's triangles, or a tree\n"
               "                     per mesh where the SAH finds that cheaper; default), 1 (instances\n"
               "                     baked, one tree) or 2 (a tree per mesh under a tree of instances)\n"
               "  --rebuild POLICY   a sequence's next frame: changed (keep each unchanged mesh's tree,\n"
               "                     build the others' and the top level; default), refit (as changed,\n"
               "                     but refit the tree of a mesh whose vertices alone moved) or full\n"
               "  --refit-limit F    rebuild a refitted tree once its SAH cost passes F x its cost when\n"
               "                     built (default 1.3)\n"
               "  --simd ISA         bvh-wide kernels: auto (the widest this CPU has; default), sse,\n"
               "                     avx2 or avx512\n"
               "  --allow-unsupported  render a scene that uses what rtlab does not implement, without\n"
               "                     it, with a warning for each such element\n"
               "  --stats            print accelerator and ray statistics after each camera\n"
               "  --stage NAME       stop shading at a course milestone (see --list-stages; default glossy)\n"
               "  --bug NAMES        reproduce classic mistakes, comma-separated (see --list-bugs)\n"
               "  --heatmap WHAT     write NAME-heatmap-WHAT.png instead: BVH nodes (nodes) or primitive\n"
               "                     tests (tests) per camera ray, or samples per pixel of the render\n"
               "                     (spp), false colour with a scale\n"
               "  -t, --threads N    render threads (default: all cores)\n"
               "  -o, --output DIR   folder for the images (default: current folder)\n"
               "  --camera ID        render only the camera with this _id\n"
               "  --exr              write linear float OpenEXR instead of PNG\n"
               "  --quiet            print errors only\n"
               "  --dask ADDRESS     hand the run to a Dask cluster (python3 -m rtlab.distributed): a\n"
               "                     sequence's frames in runs of consecutive frames, one scene in bands\n"
               "                     of rows; the same images (docs/cluster.md)\n"
               "  --video FILE       also assemble the images, in order, into FILE (.mp4 or .gif) with\n"
               "                     ffmpeg; the images stay\n"
               "  --fps N            --video's frame rate (default 30)\n"
               "  --list-accels      list the acceleration structures\n"
               "  --list-stages      list the milestones --stage takes\n"
               "  --list-bugs        list the mistakes --bug reproduces\n"
               "  --list-samplers    list the samplers --sampler chooses from\n"
               "  --list-integrators list the integrators --integrator chooses from\n"
               "  --seconds S        bench: time at least S seconds per accelerator (default 1)\n"
               "  --packet W         bench: trace in packets of W rays, 1 (single rays, default), 8 or 16\n"
               "  --rays FILE        bench: also time a RAY1 ray file's rays (embree-bench's format), single\n"
               "                     and in packets of 8 and 16 (rays_mrays=, rays8_mrays=, rays16_mrays=)\n"
               "  --write-rays K F   bench: first write camera 1's rays of kind K (primary, shadow, or\n"
               "                     diffuse: one cosine bounce from each hit) to the RAY1 file F\n"
               "                     (camera rays over 4x2 or 4x4 pixel blocks, shadow rays W hits at a time)\n"
               "  --version, --help\n");
}

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/* ---- progress bar: a thread that polls the library -------------------- */

typedef struct progress {
    rtl_scene *scene;
    volatile int done;
    int shown;
} progress;

static void *progress_main(void *arg)
{
    progress *p = arg;
    double t0 = now_ms();
    while (!p->done) {
        struct timespec nap = {0, 100 * 1000 * 1000};
        nanosleep(&nap, NULL);
        double elapsed = (now_ms() - t0) / 1e3, f = rtl_scene_progress(p->scene);
        if (elapsed < 1.0 || p->done)
            continue; /* short renders get no bar */
        int width = 40, filled = (int)(f * width);
        double eta = f > 0 ? elapsed * (1 - f) / f : 0;
        fprintf(stderr, "\r[%.*s%*s] %3.0f%%  %.0fs elapsed, ETA %.0fs ", filled,
                "########################################", width - filled, "", f * 100, elapsed, eta);
        p->shown = 1;
    }
    if (p->shown)
        fprintf(stderr, "\r%*s\r", 80, "");
    return NULL;
}

static rtl_image *render_with_progress(rtl_scene *scene, int cam, const rtl_settings *st, int quiet)
{
    progress p = {scene, 0, 0};
    pthread_t th;
    int bar = !quiet && isatty(STDERR_FILENO) && pthread_create(&th, NULL, progress_main, &p) == 0;
    rtl_image *img = rtl_render(scene, cam, st);
    if (bar) {
        p.done = 1;
        pthread_join(th, NULL);
    }
    return img;
}

/* ---- statistics, grouped like pbrt's --stats ------------------------- */

static void print_stats(const rtl_scene *scene, const rtl_settings *st)
{
    printf("Statistics (%s, cull %s):\n", rtl_settings_get(st, "accel"), rtl_settings_get(st, "cull"));
    char group[40] = "";
    for (int i = 0; i < rtl_scene_stat_count(scene); i++) {
        const char *name = rtl_scene_stat_name(scene, i), *dot = strchr(name, '.');
        size_t glen = dot ? (size_t)(dot - name) : 0;
        if (strncmp(group, name, glen) || group[glen]) {
            snprintf(group, sizeof group, "%.*s", (int)glen, name);
            printf("  %s\n", !strcmp(group, "accel")      ? "Acceleration structure"
                              : !strcmp(group, "geometry") ? "Geometry"
                                                           : "Render");
        }
        char label[48];
        snprintf(label, sizeof label, "%s", dot ? dot + 1 : name);
        for (char *c = label; *c; c++)
            if (*c == '_' || *c == '.')
                *c = ' ';
        double v = rtl_scene_stat_value(scene, i);
        if (v == (double)(long long)v && fabs(v) < 1e15)
            printf("    %-28s %14lld\n", label, (long long)v);
        else
            printf("    %-28s %14.3f\n", label, v);
    }
}

/* ---- one camera ------------------------------------------------------- */

static int output_path(const options *o, const char *image_name, char *out, size_t n)
{
    char name[512];
    snprintf(name, sizeof name, "%s", image_name);
    if (o->exr) {
        char *dot = strrchr(name, '.');
        if (dot)
            *dot = '\0';
        strncat(name, ".exr", sizeof name - strlen(name) - 1);
    }
    return snprintf(out, n, "%s/%s", o->output_dir, name) < (int)n;
}

static int add_frame(options *o, const char *path);

static int heatmap_camera(options *o, rtl_scene *scene, int cam, const rtl_settings *st)
{
    char name[512], path[4096];
    snprintf(name, sizeof name, "%s", rtl_scene_camera_image_name(scene, cam));
    char *dot = strrchr(name, '.');
    if (dot)
        *dot = '\0';
    if (snprintf(path, sizeof path, "%s/%s-heatmap-%s.png", o->output_dir, name, o->heatmap) >= (int)sizeof path) {
        fprintf(stderr, "rtlab: output path too long\n");
        return 1;
    }
    double top;
    rtl_image *img = rtl_render_heatmap(scene, cam, st, o->heatmap, &top);
    if (!img || rtl_image_write(img, path)) {
        fprintf(stderr, "rtlab: %s\n", rtl_get_error_message());
        rtl_image_release(img);
        return 1;
    }
    if (!add_frame(o, path)) {
        fprintf(stderr, "rtlab: out of memory\n");
        rtl_image_release(img);
        return 1;
    }
    if (!o->quiet)
        printf("%s: %s, colour bar 0..%.0f (%s)\n", path,
               !strcmp(o->heatmap, "nodes")   ? "ray-box tests per camera ray"
               : !strcmp(o->heatmap, "tests") ? "ray-primitive tests per camera ray"
                                              : "samples per pixel",
               top, rtl_settings_get(st, "accel"));
    rtl_image_release(img);
    return 0;
}

/* Keeps path as the next image written (--video's frames, in order). A
 * path written before is an image replaced: said, since a sequence whose
 * frames share an ImageName keeps only its last. 0 on no memory. */
static int add_frame(options *o, const char *path)
{
    for (int i = 0; i < o->nframes; i++)
        if (!strcmp(o->names + o->name_at[i], path)) {
            fprintf(stderr, "rtlab: warning: %s: %s writes this image again, over an earlier scene's\n", path,
                    o->scene);
            break;
        }
    size_t len = strlen(path) + 1;
    if (o->nframes == o->cap_frames) {
        int cap = o->cap_frames ? 2 * o->cap_frames : 64;
        size_t *at = realloc(o->name_at, (size_t)cap * sizeof *at);
        if (!at)
            return 0;
        o->name_at = at, o->cap_frames = cap;
    }
    if (o->names_len + len > o->names_cap) {
        size_t cap = o->names_cap ? 2 * o->names_cap : 4096;
        while (cap < o->names_len + len)
            cap *= 2;
        char *names = realloc(o->names, cap);
        if (!names)
            return 0;
        o->names = names, o->names_cap = cap;
    }
    memcpy(o->names + o->names_len, path, len);
    o->name_at[o->nframes++] = o->names_len;
    o->names_len += len;
    return 1;
}

/* The value of the scene's statistic name, or -1 where it has none. */
static double stat_of(const rtl_scene *scene, const char *name)
{
    for (int i = 0; i < rtl_scene_stat_count(scene); i++)
        if (!strcmp(rtl_scene_stat_name(scene, i), name))
            return rtl_scene_stat_value(scene, i);
    return -1;
}

/* What the commit built: all of it, or (a sequence's frame) which mesh
 * trees it kept from the frame before. */
static void describe_build(const rtl_scene *scene, char *out, size_t n)
{
    int len = snprintf(out, n, "layout %.1f ms, build %.1f ms", rtl_scene_layout_ms(scene), rtl_scene_build_ms(scene));
    double trees = stat_of(scene, "accel.trees_kept") + stat_of(scene, "accel.trees_rebuilt") +
                   stat_of(scene, "accel.trees_refitted");
    if (trees > 0 && len > 0 && (size_t)len < n)
        snprintf(out + len, n - (size_t)len, " (mesh trees: %g kept, %g rebuilt, %g refitted)",
                 stat_of(scene, "accel.trees_kept"), stat_of(scene, "accel.trees_rebuilt"),
                 stat_of(scene, "accel.trees_refitted"));
}

/* The tone-mapped images written beside (or in place of) the render. */
static void say_tonemaps(const options *o, const rtl_scene *scene, int cam, const rtl_settings *st, const char *path)
{
    int n = rtl_scene_camera_tonemap_count(scene, cam, st);
    size_t len = strlen(path);
    int exr = len >= 4 && !strcasecmp(path + len - 4, ".exr");
    for (int i = 0; i < n && !o->quiet; i++) {
        if (exr)
            printf("%.*s%s: ", (int)(len - 4), path, rtl_scene_camera_tonemap_extension(scene, cam, st, i));
        else
            printf("%s: ", path);
        printf("tone map %d of %d (tonemap %s)\n", i + 1, n, rtl_settings_get(st, "tonemap"));
        if (!exr)
            break;
    }
}

static int render_camera(options *o, rtl_scene *scene, int cam, const rtl_settings *st)
{
    if (o->heatmap)
        return heatmap_camera(o, scene, cam, st);
    char path[4096];
    if (!output_path(o, rtl_scene_camera_image_name(scene, cam), path, sizeof path)) {
        fprintf(stderr, "rtlab: output path too long\n");
        return 1;
    }
    rtl_image *img = render_with_progress(scene, cam, st, o->quiet);
    if (!img) {
        fprintf(stderr, "rtlab: %s\n", interrupted ? "interrupted; no image written" : rtl_get_error_message());
        return interrupted ? 130 : 1;
    }
    /* Not what the scene says: refused, unless asked for (then warned of,
     * under --quiet too). */
    long long bad = rtl_image_nonfinite_samples(img);
    if (bad > 0 && strcmp(rtl_settings_get(st, "allow-unsupported"), "on")) {
        fprintf(stderr, "rtlab: %s: %lld samples came out NaN or infinite; no image written (allow-unsupported "
                        "writes it, with them taken as black)\n", path, bad);
        rtl_image_release(img);
        return 1;
    }
    if (bad > 0)
        fprintf(stderr, "rtlab: warning: %s: %lld samples came out NaN or infinite (taken as black)\n", path, bad);
    double t0 = now_ms();
    rtl_error err = rtl_image_write_camera(img, scene, cam, st, path);
    double write_ms = now_ms() - t0;
    if (err)
        fprintf(stderr, "rtlab: %s\n", rtl_get_error_message());
    else if (!add_frame(o, path)) {
        fprintf(stderr, "rtlab: out of memory\n");
        err = RTL_ERROR_OUT_OF_MEMORY;
    }
    char built[160] = "geometry and structure reused";
    if (!rtl_scene_reused(scene))
        describe_build(scene, built, sizeof built);
    if (!err && !o->quiet)
        printf("%s: camera %s %dx%d, %lld primitives, parse %.1f ms, %s, render %.1f ms, write %.1f ms\n", path,
               rtl_scene_camera_id(scene, cam), rtl_image_width(img), rtl_image_height(img),
               rtl_scene_primitive_count(scene), rtl_scene_parse_ms(scene), built, rtl_image_render_ms(img),
               write_ms);
    if (!err)
        say_tonemaps(o, scene, cam, st, path);
    if (!err && o->stats)
        print_stats(scene, st);
    rtl_image_release(img);
    return err ? 1 : 0;
}

/* Every camera (or the one asked for) of a loaded scene. */
static int run_scene(options *o, rtl_scene *scene, const rtl_settings *st)
{
    /* Unsupported elements stop the commit below, unless allowed: then each
     * is a warning, printed even under --quiet, since the image is not
     * what the scene says. */
    int allowed = !strcmp(rtl_settings_get(st, "allow-unsupported"), "on");
    for (int i = 0; allowed && i < rtl_scene_unsupported_count(scene); i++)
        fprintf(stderr, "rtlab: warning: %s; rendered without it\n", rtl_scene_unsupported(scene, i));
    int first = 0, last = rtl_scene_camera_count(scene) - 1;
    if (o->camera) {
        if ((first = last = rtl_scene_camera_find(scene, o->camera)) < 0) {
            fprintf(stderr, "rtlab: %s: no camera with _id '%s'\n", o->scene, o->camera);
            return 1;
        }
    }
    current_scene = scene;
    int status = rtl_scene_commit(scene, st) ? 1 : 0;
    if (status)
        fprintf(stderr, "rtlab: %s\n", rtl_get_error_message());
    else if (!o->quiet && !rtl_scene_reused(scene) && *rtl_scene_accel_note(scene) &&
             strcmp(o->last_note, rtl_scene_accel_note(scene))) {
        /* A sequence's frames mostly say the same: once is enough. */
        fprintf(stderr, "rtlab: %s\n", rtl_scene_accel_note(scene));
        snprintf(o->last_note, sizeof o->last_note, "%s", rtl_scene_accel_note(scene));
    }
    for (int c = first; c <= last && !status; c++)
        status = render_camera(o, scene, c, st);
    current_scene = NULL;
    return status;
}

/* On a terminal, where a sequence stands: frames done, their rate, and
 * the time left at that rate; erased before the next output. */
static void sequence_progress(const options *o, int done, double t0, int erase)
{
    if (o->quiet || o->nscenes < 2 || !isatty(STDERR_FILENO))
        return;
    if (erase) {
        fputs("\r\033[K", stderr);
        return;
    }
    double s = (now_ms() - t0) / 1e3, rate = s > 0 ? done / s : 0;
    fprintf(stderr, "\r\033[Kframe %d of %d, %.1f per second, %.0f s left", done, o->nscenes, rate,
            rate > 0 ? (o->nscenes - done) / rate : 0.0);
}

/* The scenes in order, each loaded as the next of the one before (which
 * hands over its geometry and structure when they are the same). */
static int run(options *o, const rtl_settings *st)
{
    char why[512];
    if (o->video && (o->exr ? snprintf(why, sizeof why, "--video: needs PNG images, not --exr") > 0
                            : video_check(o->video, why, sizeof why))) {
        fprintf(stderr, "rtlab: %s\n", why);
        return 1;
    }
    struct stat sb;
    if (stat(o->output_dir, &sb) != 0 && mkdir(o->output_dir, 0777) != 0) {
        fprintf(stderr, "rtlab: %s: cannot create output folder: %s\n", o->output_dir, strerror(errno));
        return 1;
    }
    double t0 = now_ms(), saved = 0, ply_saved = 0, trees[3] = {0}, trees_saved = 0;
    static const char *const tree_stats[3] = {"accel.trees_kept", "accel.trees_rebuilt", "accel.trees_refitted"};
    int status = 0, reused = 0, done = 0, per_mesh = 0;
    rtl_scene *prev = NULL;
    for (int i = 0; i < o->nscenes && !status && !interrupted; i++) {
        o->scene = o->scenes[i];
        rtl_scene *scene = rtl_scene_load_next(prev, o->scene);
        rtl_scene_release(prev);
        prev = scene;
        if (!scene) {
            fprintf(stderr, "rtlab: %s\n", rtl_get_error_message());
            status = 1;
            break;
        }
        sequence_progress(o, done, t0, 1);
        status = run_scene(o, scene, st);
        done += !status;
        sequence_progress(o, done, t0, 0);
        reused += rtl_scene_reused(scene);
        saved += rtl_scene_reused_ms(scene);
        if (!rtl_scene_reused(scene) && stat_of(scene, "accel.trees_kept") >= 0) {
            per_mesh = 1;
            for (int k = 0; k < 3; k++)
                trees[k] += stat_of(scene, tree_stats[k]);
            trees_saved += stat_of(scene, "accel.trees_saved_ms");
        }
        ply_saved += rtl_scene_ply_saved_ms(scene);
    }
    rtl_scene_release(prev);
    sequence_progress(o, done, t0, 1);
    if (!status && !interrupted && o->video) {
        char **frames = malloc(((size_t)o->nframes + 1) * sizeof *frames);
        for (int i = 0; frames && i < o->nframes; i++)
            frames[i] = o->names + o->name_at[i];
        if (!frames) {
            fprintf(stderr, "rtlab: out of memory\n");
            status = 1;
        } else if (video_write(o->video, frames, o->nframes, o->fps, why, sizeof why)) {
            fprintf(stderr, "rtlab: %s\n", why);
            status = 1;
        } else if (!o->quiet) {
            printf("%s: %d frames at %g per second\n", o->video, o->nframes, o->fps);
        }
        free(frames);
    }
    free(o->names);
    free(o->name_at);
    if (o->nscenes > 1 && !o->quiet) {
        double s = (now_ms() - t0) / 1e3;
        printf("%d of %d scenes in %.2f s (%.1f per second); geometry and structure reused for %d, saving %.1f ms "
               "of layout and build; PLY files not read again, saving %.1f ms of parsing",
               done, o->nscenes, s, s > 0 ? done / s : 0.0, reused, saved, ply_saved);
        if (per_mesh && trees[0] + trees[1] + trees[2] > 0)
            printf("; mesh trees kept %g, rebuilt %g, refitted %g, saving %.1f ms of build", trees[0], trees[1],
                   trees[2], trees_saved);
        putchar('\n');
    }
    return interrupted && !status ? 130 : status;
}

/* ---- rtlab bench ------------------------------------------------------ */

/* The vector instructions the committed accelerator's kernels run on. */
static const char *simd_used(const rtl_scene *scene)
{
    double bits = stat_of(scene, "accel.simd_bits");
    return bits == 512 ? "avx512" : bits == 256 ? "avx2" : bits == 128 ? "sse" : "none";
}

static int bench_one(const options *o, rtl_scene *scene, rtl_settings *st, const char *accel)
{
    if (rtl_settings_set(st, "accel", accel)) {
        fprintf(stderr, "rtlab: %s\n", rtl_get_error_message());
        return 1;
    }
    rtl_bench_result r;
    if (rtl_bench(scene, -1, st, o->bench_seconds, &r)) {
        fprintf(stderr, "rtlab: %s\n", interrupted ? "interrupted" : rtl_get_error_message());
        return interrupted ? 130 : 1;
    }
    const char *base = strrchr(o->scene, '/') ? strrchr(o->scene, '/') + 1 : o->scene;
    int len = strlen(base) > 5 && !strcmp(base + strlen(base) - 5, ".json") ? (int)strlen(base) - 5 : (int)strlen(base);
    /* The sampled case says its samples; the default line is unchanged. */
    const char *spp = rtl_settings_get(st, "spp");
    int sampled = strcmp(spp, "scene") && strcmp(spp, "1");
    const char *packet = rtl_settings_get(st, "packet");
    int packets = strcmp(packet, "1");
    rtl_bench_rays_result rr = {0};
    if (o->rays && rtl_bench_rays(scene, st, o->rays, o->bench_seconds, &rr)) {
        fprintf(stderr, "rtlab: %s\n", interrupted ? "interrupted" : rtl_get_error_message());
        return interrupted ? 130 : 1;
    }
    char rays[256] = "";
    if (o->rays)
        snprintf(rays, sizeof rays, " rays=%lld rays_mrays=%.3f rays8_mrays=%.3f rays16_mrays=%.3f rays_hits=%lld",
                 rr.rays, rr.single_mrays, rr.packet8_mrays, rr.packet16_mrays, rr.hits);
    printf("bench scene=%.*s accel=%s threads=%d cull=%s tri_test=%s instances=%s levels=%s simd=%s prims=%lld "
           "%s%s%s%s%s%sbuild_ms=%.2f primary_mrays=%.3f shadow_mrays=%.3f hits=%lld checksum=%llu occluded=%lld%s\n",
           len, base, accel, r.threads, rtl_settings_get(st, "cull"), rtl_settings_get(st, "tri-test"),
           rtl_settings_get(st, "instances"), rtl_settings_get(st, "levels"), simd_used(scene),
           rtl_scene_primitive_count(scene), sampled ? "spp=" : "", sampled ? spp : "", sampled ? " " : "",
           packets ? "packet=" : "", packets ? packet : "", packets ? " " : "",
           r.build_ms, r.primary_mrays, r.shadow_mrays, r.hits, r.checksum, r.occluded, rays);
    fflush(stdout);
    return 0;
}

static int bench(const options *o, rtl_settings *st)
{
    rtl_scene *scene = rtl_scene_load(o->scene);
    if (!scene) {
        fprintf(stderr, "rtlab: %s\n", rtl_get_error_message());
        return 1;
    }
    current_scene = scene;
    int status = 0;
    if (o->write_kind && rtl_bench_write_rays(scene, 0, st, o->write_kind, o->write_path)) {
        fprintf(stderr, "rtlab: %s\n", rtl_get_error_message());
        status = 1;
    } else if (o->write_kind && !o->quiet)
        printf("%s: the %s rays of camera %s (RAY1)\n", o->write_path, o->write_kind, rtl_scene_camera_id(scene, 0));
    if (status) {
    } else if (o->bench_all) {
        for (int i = 0; i < rtl_accel_count() && !status; i++)
            if (strcmp(rtl_accel_name(i), "auto"))
                status = bench_one(o, scene, st, rtl_accel_name(i));
    } else {
        char accel[64];
        snprintf(accel, sizeof accel, "%s", rtl_settings_get(st, "accel"));
        status = bench_one(o, scene, st, accel);
    }
    current_scene = NULL;
    rtl_scene_release(scene);
    return status;
}

/* --list-accels, --list-stages, --list-bugs: one line of name and
 * description per entry of one of the library's lists. */
/* Names in a column as wide as the longest, then their descriptions. */
static void list(int (*count)(void), const char *(*name)(int), const char *(*description)(int))
{
    int width = 0;
    for (int i = 0; i < count(); i++)
        width = (int)strlen(name(i)) > width ? (int)strlen(name(i)) : width;
    for (int i = 0; i < count(); i++)
        printf("%-*s  %s\n", width, name(i), description(i));
}

static int set(options *o, rtl_settings *st, const char *key, const char *value)
{
    if (rtl_settings_set(st, key, value) != RTL_ERROR_NONE) {
        fprintf(stderr, "rtlab: %s\n", rtl_get_error_message());
        return 0;
    }
    if (o->ngiven == (int)(sizeof o->given / sizeof o->given[0])) {
        fprintf(stderr, "rtlab: %s: too many settings\n", key);
        return 0;
    }
    o->given[o->ngiven][0] = key, o->given[o->ngiven++][1] = value;
    return 1;
}

/* --dask: the run handed to the Python harness, `python3 -m
 * rtlab.distributed` (python/rtlab/distributed.py), with the settings
 * given and the scenes; returns only when that cannot start. The harness
 * is looked for in this checkout first, and loads this program's library. */
static int hand_to_dask(const options *o)
{
    static const char *const not_with[] = {"--video", "--heatmap", "--exr", "--camera"};
    const int used[] = {!!o->video, !!o->heatmap, o->exr, !!o->camera};
    for (size_t i = 0; i < sizeof used / sizeof used[0]; i++)
        if (used[i]) {
            fprintf(stderr, "rtlab: --dask: not with %s\n", not_with[i]);
            return 1;
        }
    char **args = calloc((size_t)(8 + 2 * o->ngiven + o->nscenes), sizeof *args);
    char (*pairs)[512] = calloc((size_t)o->ngiven + 1, sizeof *pairs);
    if (!args || !pairs) {
        fprintf(stderr, "rtlab: out of memory\n");
        return 1;
    }
    int n = 0;
    args[n++] = RTLAB_PYTHON, args[n++] = "-m", args[n++] = "rtlab.distributed";
    args[n++] = "--dask", args[n++] = (char *)o->dask, args[n++] = "-o", args[n++] = (char *)o->output_dir;
    for (int i = 0; i < o->ngiven; i++) {
        snprintf(pairs[i], sizeof pairs[i], "%s=%s", o->given[i][0], o->given[i][1]);
        args[n++] = "--setting", args[n++] = pairs[i];
    }
    for (int i = 0; i < o->nscenes; i++)
        args[n++] = o->scenes[i];
    char exe[4096], lib[4200], path[8192];
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len > 0) {
        exe[len] = '\0';
        char *slash = strrchr(exe, '/');
        if (slash)
            *slash = '\0';
        snprintf(lib, sizeof lib, "%s/librtlab.so", exe);
        if (access(lib, R_OK) == 0 && !getenv("RTLAB_LIBRARY"))
            setenv("RTLAB_LIBRARY", lib, 1);
    }
    const char *pp = getenv("PYTHONPATH");
    snprintf(path, sizeof path, "%s%s%s", RTLAB_PYTHON_DIR, pp && *pp ? ":" : "", pp ? pp : "");
    setenv("PYTHONPATH", path, 1);
    fflush(stdout);
    execv(RTLAB_PYTHON, args);
    fprintf(stderr, "rtlab: --dask: cannot run %s: %s\n", RTLAB_PYTHON, strerror(errno));
    return 1;
}

int main(int argc, char **argv)
{
    enum {
        OPT_ACCEL = 256, OPT_CAMERA, OPT_EXR, OPT_QUIET, OPT_LIST_ACCELS, OPT_VERSION, OPT_HELP,
        OPT_SETTING, OPT_STATS, OPT_SECONDS, OPT_HEATMAP, OPT_LIST_STAGES, OPT_LIST_BUGS,
        OPT_ALLOW_UNSUPPORTED, OPT_VIDEO, OPT_FPS, OPT_LIST_SAMPLERS, OPT_LIST_INTEGRATORS, OPT_DASK, OPT_RAYS,
        OPT_WRITE_RAYS
    };
    /* An OPT_SETTING flag sets the setting of its own name (settings.c
     * validates it). */
    static const struct option longopts[] = {
        {"accel", required_argument, NULL, OPT_ACCEL},   {"threads", required_argument, NULL, 't'},
        {"output", required_argument, NULL, 'o'},        {"camera", required_argument, NULL, OPT_CAMERA},
        {"exr", no_argument, NULL, OPT_EXR},             {"quiet", no_argument, NULL, OPT_QUIET},
        {"list-accels", no_argument, NULL, OPT_LIST_ACCELS}, {"version", no_argument, NULL, OPT_VERSION},
        {"help", no_argument, NULL, OPT_HELP},           {"cull", required_argument, NULL, OPT_SETTING},
        {"split-axis", required_argument, NULL, OPT_SETTING}, {"sah-bins", required_argument, NULL, OPT_SETTING},
        {"grid-lambda", required_argument, NULL, OPT_SETTING}, {"sbvh-budget", required_argument, NULL, OPT_SETTING},
        {"kd-traverse-cost", required_argument, NULL, OPT_SETTING},
        {"kd-isect-cost", required_argument, NULL, OPT_SETTING},
        {"max-depth", required_argument, NULL, OPT_SETTING}, {"fast-math", required_argument, NULL, OPT_SETTING},
        {"scale", required_argument, NULL, OPT_SETTING}, {"precision", required_argument, NULL, OPT_SETTING},
        {"stats", no_argument, NULL, OPT_STATS},         {"seconds", required_argument, NULL, OPT_SECONDS},
        {"stage", required_argument, NULL, OPT_SETTING}, {"bug", required_argument, NULL, OPT_SETTING},
        {"heatmap", required_argument, NULL, OPT_HEATMAP}, {"list-stages", no_argument, NULL, OPT_LIST_STAGES},
        {"list-bugs", no_argument, NULL, OPT_LIST_BUGS}, {"tri-test", required_argument, NULL, OPT_SETTING},
        {"offset", required_argument, NULL, OPT_SETTING}, {"instances", required_argument, NULL, OPT_SETTING},
        {"allow-unsupported", no_argument, NULL, OPT_ALLOW_UNSUPPORTED},
        {"levels", required_argument, NULL, OPT_SETTING}, {"simd", required_argument, NULL, OPT_SETTING},
        {"video", required_argument, NULL, OPT_VIDEO},   {"fps", required_argument, NULL, OPT_FPS},
        {"spp", required_argument, NULL, OPT_SETTING},   {"seed", required_argument, NULL, OPT_SETTING},
        {"motion", required_argument, NULL, OPT_SETTING}, {"sampler", required_argument, NULL, OPT_SETTING},
        {"list-samplers", no_argument, NULL, OPT_LIST_SAMPLERS},
        {"integrator", required_argument, NULL, OPT_SETTING},
        {"list-integrators", no_argument, NULL, OPT_LIST_INTEGRATORS},
        {"adaptive", required_argument, NULL, OPT_SETTING}, {"adaptive-min", required_argument, NULL, OPT_SETTING},
        {"adaptive-window", required_argument, NULL, OPT_SETTING},
        {"light-samples", required_argument, NULL, OPT_SETTING},
        {"packet", required_argument, NULL, OPT_SETTING}, {"render", required_argument, NULL, OPT_SETTING},
        {"dask", required_argument, NULL, OPT_DASK},
        {"rays", required_argument, NULL, OPT_RAYS}, {"write-rays", required_argument, NULL, OPT_WRITE_RAYS},
        {"rebuild", required_argument, NULL, OPT_SETTING}, {"refit-limit", required_argument, NULL, OPT_SETTING},
        {"texture-filter", required_argument, NULL, OPT_SETTING},
        {"env-sampler", required_argument, NULL, OPT_SETTING}, {"tonemap", required_argument, NULL, OPT_SETTING},
        {"bsdf-sampling", required_argument, NULL, OPT_SETTING}, {"nee", required_argument, NULL, OPT_SETTING},
        {"mis", required_argument, NULL, OPT_SETTING}, {"roulette", required_argument, NULL, OPT_SETTING},
        {"min-depth", required_argument, NULL, OPT_SETTING}, {"splitting", required_argument, NULL, OPT_SETTING},
        {"sample-max", required_argument, NULL, OPT_SETTING},
        {NULL, 0, NULL, 0},
    };
    options o = {.output_dir = ".", .bench_seconds = 1.0, .fps = 30};
    rtl_settings *st = rtl_settings_new();
    if (!st)
        return 1;
    int is_bench = argc > 1 && !strcmp(argv[1], "bench");
    if (is_bench) {
        argv[1] = argv[0];
        argv++;
        argc--;
    }
    int c, ok = 1, at = 0;
    while (ok && (c = getopt_long(argc, argv, "t:o:h", longopts, &at)) != -1) {
        switch (c) {
        case OPT_SETTING: ok = set(&o, st, longopts[at].name, optarg); break;
        case OPT_ACCEL:
            if (is_bench && !strcmp(optarg, "all"))
                o.bench_all = 1;
            else
                ok = set(&o, st, "accel", optarg);
            break;
        case OPT_HEATMAP:
            o.heatmap = optarg;
            if (strcmp(optarg, "nodes") && strcmp(optarg, "tests") && strcmp(optarg, "spp")) {
                fprintf(stderr, "rtlab: --heatmap: '%s' is not one of: nodes, tests, spp\n", optarg);
                ok = 0;
            }
            break;
        case OPT_LIST_STAGES:
            list(rtl_stage_count, rtl_stage_name, rtl_stage_description);
            rtl_settings_release(st);
            return 0;
        case OPT_LIST_BUGS:
            list(rtl_bug_count, rtl_bug_name, rtl_bug_description);
            rtl_settings_release(st);
            return 0;
        case OPT_LIST_SAMPLERS:
            list(rtl_sampler_count, rtl_sampler_name, rtl_sampler_description);
            rtl_settings_release(st);
            return 0;
        case OPT_LIST_INTEGRATORS:
            list(rtl_integrator_count, rtl_integrator_name, rtl_integrator_description);
            rtl_settings_release(st);
            return 0;
        case OPT_ALLOW_UNSUPPORTED: ok = set(&o, st, "allow-unsupported", "on"); break;
        case OPT_STATS: ok = set(&o, st, "stats", "on"); o.stats = 1; break;
        case OPT_SECONDS:
            o.bench_seconds = atof(optarg);
            if (!(o.bench_seconds >= 0 && o.bench_seconds < 1e6)) {
                fprintf(stderr, "rtlab: --seconds: '%s' is not a duration\n", optarg);
                ok = 0;
            }
            break;
        case 't': ok = set(&o, st, "threads", optarg); break;
        case 'o': o.output_dir = optarg; break;
        case OPT_CAMERA: o.camera = optarg; break;
        case OPT_VIDEO: o.video = optarg; break;
        case OPT_DASK: o.dask = optarg; break;
        case OPT_RAYS: o.rays = optarg; break;
        case OPT_WRITE_RAYS: /* KIND, then the file as the next word */
            o.write_kind = optarg;
            if (optind >= argc) {
                fprintf(stderr, "rtlab: --write-rays: give a kind (primary, shadow, diffuse) and a file\n");
                ok = 0;
            } else
                o.write_path = argv[optind++];
            break;
        case OPT_FPS:
            o.fps = atof(optarg);
            if (!(o.fps > 0 && o.fps <= 1000)) {
                fprintf(stderr, "rtlab: --fps: '%s' is not a frame rate (0..1000]\n", optarg);
                ok = 0;
            }
            break;
        case OPT_EXR: o.exr = 1; break;
        case OPT_QUIET: o.quiet = 1; break;
        case OPT_LIST_ACCELS:
            list(rtl_accel_count, rtl_accel_name, rtl_accel_description);
            rtl_settings_release(st);
            return 0;
        case OPT_VERSION: printf("rtlab %s\n", rtl_version()); rtl_settings_release(st); return 0;
        case 'h':
        case OPT_HELP: usage(stdout); rtl_settings_release(st); return 0;
        default: ok = 0;
        }
    }
    if (ok && (optind >= argc || (is_bench && optind != argc - 1))) {
        usage(stderr);
        ok = 0;
    }
    int status = 1;
    if (ok) {
        o.scene = argv[optind];
        char err[4200], **scenes = NULL;
        if (is_bench) {
            o.scenes = argv + optind, o.nscenes = 1;
        } else if ((scenes = scene_args_expand(argv + optind, argc - optind, &o.nscenes, err, sizeof err))) {
            o.scenes = scenes;
        } else {
            fprintf(stderr, "rtlab: %s\n", err);
            ok = 0;
        }
        /* Each frame that reuses the structure is more rays it serves:
         * auto weighs its build against the whole sequence's. */
        char frames[16];
        snprintf(frames, sizeof frames, "%d", o.nscenes);
        if (ok && !is_bench && o.nscenes > 1)
            ok = set(&o, st, "frames", frames);
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigaction(SIGINT, &sa, NULL);
        sigaction(SIGTERM, &sa, NULL);
        if (ok && o.dask && is_bench)
            fprintf(stderr, "rtlab: --dask: not with bench\n");
        else if (ok && o.dask)
            status = hand_to_dask(&o);
        else if (ok)
            status = is_bench ? bench(&o, st) : run(&o, st);
        scene_args_free(scenes);
    }
    rtl_settings_release(st);
    return status;
}
