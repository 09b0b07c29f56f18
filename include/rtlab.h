/* rtlab.h: the public C API of librtlab, a Whitted ray tracer for the
 * METU CENG 795 scene format whose acceleration structure is chosen at run
 * time.
 *
 * Life cycle (modelled on Embree's rtcore.h):
 *
 *     rtl_scene *scene = rtl_scene_load("scene.json");     // parse
 *     rtl_settings *s = rtl_settings_new();                // defaults
 *     rtl_settings_set(s, "accel", "naive");
 *     rtl_image *img = rtl_render(scene, 0, s);            // build + trace
 *     rtl_image_write(img, "out.png");                     // atomic write
 *     rtl_image_release(img); rtl_settings_release(s); rtl_scene_release(scene);
 *
 * Errors: a function that fails returns NULL, or an rtl_error other than
 * RTL_ERROR_NONE, and records a code and a one-line message that
 * rtl_get_error() and rtl_get_error_message() return. The record is kept
 * per thread and is overwritten by the next failure on that thread only.
 *
 * Threads: handles are independent. Different scenes, settings and images
 * may be used from different threads at once (each render then runs its
 * own team of render threads; the images are those each gives alone: a
 * test renders four scenes in four threads, under ThreadSanitizer too).
 * One handle is used by one thread at a time: rtl_scene_commit,
 * rtl_render and the other calls on a scene change it and must not overlap
 * on it, except rtl_scene_progress and rtl_scene_cancel, which may be
 * called from another thread while rtl_render runs; settings may be read
 * by renders on several threads at once but not changed meanwhile. The
 * rtl_accel_*, rtl_sampler_*, rtl_stage_*, rtl_bug_* and version and
 * build-info functions may be called from any thread at any time.
 *
 * The ABI is plain C: handles are opaque pointers, arguments are scalars,
 * strings and pointers, no struct is passed by value and nothing calls
 * back, so Python's ctypes can drive every function. */
#ifndef RTLAB_H
#define RTLAB_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(RTLAB_BUILDING_LIBRARY)
#define RTL_API __attribute__((visibility("default")))
#else
#define RTL_API
#endif

typedef enum rtl_error {
    RTL_ERROR_NONE = 0,
    RTL_ERROR_INVALID_ARGUMENT = 1, /* a NULL handle, an unknown setting or value */
    RTL_ERROR_INVALID_SCENE = 2,    /* the scene or a PLY file it names is malformed */
    RTL_ERROR_IO = 3,               /* a file could not be opened, read or written */
    RTL_ERROR_OUT_OF_MEMORY = 4,
    RTL_ERROR_CANCELLED = 5,        /* rtl_scene_cancel() stopped a render */
    RTL_ERROR_UNSUPPORTED = 6       /* the scene uses what rtlab does not implement (rtl_scene_unsupported) */
} rtl_error;

/* ---- library ---------------------------------------------------------- */

/* "MAJOR.MINOR.PATCH" of the library actually loaded. */
RTL_API const char *rtl_version(void);

/* How this library was built, as "key=value" words: compiler, embree,
 * stats, buildtype, native, and simd (the widest vector instructions of
 * this CPU that bvh-wide's kernels use: avx512, avx2, sse, or none off
 * x86-64), for results files that must say what was measured. */
RTL_API const char *rtl_build_info(void);

/* Code of the last failure on the calling thread (RTL_ERROR_NONE if none). */
RTL_API rtl_error rtl_get_error(void);

/* Message of the last failure on the calling thread, "" if none. For scene
 * errors it names the file and the place in it, e.g.
 * "scene.json: Scene.Objects.Mesh[3].Faces._data: vertex index 91 out of range (1..90)". */
RTL_API const char *rtl_get_error_message(void);

/* Accelerators compiled into this library, in registry order. name is what
 * the "accel" setting takes; description is one line for --list-accels.
 * Both return NULL for an index out of range. */
RTL_API int rtl_accel_count(void);
RTL_API const char *rtl_accel_name(int index);
RTL_API const char *rtl_accel_description(int index);

/* The course's milestones (the "stage" setting), in order, each adding to
 * the one before, and the classic mistakes the "bug" setting reproduces;
 * description is one line for --list-stages and --list-bugs. */
RTL_API int rtl_stage_count(void);
RTL_API const char *rtl_stage_name(int index);
RTL_API const char *rtl_stage_description(int index);
RTL_API int rtl_bug_count(void);
RTL_API const char *rtl_bug_name(int index);
RTL_API const char *rtl_bug_description(int index);

/* The samplers the "sampler" setting names, for --list-samplers. */
RTL_API int rtl_sampler_count(void);
RTL_API const char *rtl_sampler_name(int index);
RTL_API const char *rtl_sampler_description(int index);

/* The integrators the "integrator" setting names, for --list-integrators. */
RTL_API int rtl_integrator_count(void);
RTL_API const char *rtl_integrator_name(int index);
RTL_API const char *rtl_integrator_description(int index);

/* ---- settings --------------------------------------------------------- */

/* A set of named render settings; a fresh one holds the defaults. The
 * list is the table of src/api/settings.c, which rtl_setting_name() and
 * the rest below give at run time; generated by
 * `python3 -m rtlab.settings_doc --write include/rtlab.h` (and checked by
 * tests/python/test_settings.py):
 *
 * (settings)
 *   accel = "auto"
 *       a name from rtl_accel_name()
 *   threads = "0"
 *       0 (all cores) or a count
 *   cull = "primary"
 *       none | primary | all: skip triangles facing away from camera rays
 *       only, or from every ray; the course's references cull camera rays
 *   split-axis = "longest"
 *       longest | random (bvh-median)
 *   sah-bins = "16"
 *       2..64 (bvh-sah, bvh-wide)
 *   grid-lambda = "4"
 *       0.01..1000: the grid's cells per primitive, about
 *   sbvh-budget = "1"
 *       0.01..4: bvh-sbvh's extra references (pieces of cut triangles), at
 *       most, per primitive
 *   kd-traverse-cost = "1"
 *       0.001..10000: the kd-tree's SAH cost of a traversal step
 *   kd-isect-cost = "80"
 *       0.001..10000: the kd-tree's SAH cost of a primitive test
 *   frames = "1"
 *       1..1000000: renders the committed structure will serve (a
 *       sequence's length); auto weighs its build against all their rays
 *   max-depth = "scene"
 *       scene | 0..1000: recursion cap below the scene's MaxRecursionDepth
 *   spp = "scene"
 *       scene | 1..1048576: samples per pixel for every camera, in place
 *       of each camera's NumSamples
 *   seed = "1"
 *       0..4294967295: of every random number a render draws; an image
 *       depends on it alone (not on threads or order)
 *   sampler = "stratified"
 *       a name from rtl_sampler_name(): how each dimension's values are
 *       placed (stratified, independent, halton, sobol)
 *   integrator = "scene"
 *       scene (each camera's Renderer: RayTracing is whitted, PathTracing
 *       path) | a name from rtl_integrator_name(): what computes the light
 *       along a ray (whitted, the course's ray tracer; path, its path
 *       tracer; normals, the shading normal as colour)
 *   bsdf-sampling = "scene"
 *       scene (each camera's RendererParams: ImportanceSampling or not) |
 *       uniform (over the hemisphere) | importance (each BRDF's own): how
 *       the path tracer draws its bounces
 *   nee = "scene"
 *       scene (RendererParams: NextEventEstimation) | off | on: the path
 *       tracer samples emitters and environments at each hit (lights no
 *       ray can meet it always samples)
 *   mis = "scene"
 *       scene (RendererParams: MIS_BALANCE, MIS_POWER) | off | balance |
 *       power: with nee, light found both ways weighed by this heuristic
 *       (off: a bounce ray that meets a sampled light adds nothing)
 *   roulette = "scene"
 *       scene (RendererParams: RussianRoulette) | off | on: past min-depth
 *       a path ends with the chance its throughput gives, its survivors
 *       reweighed
 *   min-depth = "scene"
 *       scene (each camera's MinRecursionDepth) | 0..1000: bounces the
 *       path tracer's roulette leaves alone
 *   splitting = "scene"
 *       scene (each camera's SplittingFactor) | 1..1024: rays the path
 *       tracer sends on from the first hit
 *   sample-max = "scene"
 *       scene (each camera's SampleMaxVal) | 0 (none) | a bound: each
 *       path-traced sample's channels clamped to it (biased, less noise)
 *   adaptive = "0"
 *       0..255: 0, or the target of adaptive sampling: a pixel stops once
 *       the standard error of its mean (each channel's, clamped samples,
 *       0..255 units) is at most this; the sample count is the cap (0:
 *       off)
 *   adaptive-min = "16"
 *       1..1048576: samples every pixel takes before the first test (then
 *       rounds that double the count)
 *   adaptive-window = "1"
 *       0..8: a pixel samples on while one within this many pixels is
 *       above the target (0: its own test alone)
 *   light-samples = "1"
 *       1..1024: shadow rays to each area light per hit, averaged
 *   packet = "1"
 *       1 | 8 | 16: rays a benchmark query takes at a time (rtlab bench):
 *       single rays, or packets over 4x2 or 4x4 pixel blocks and as many
 *       shadow rays
 *   render = "wavefront"
 *       wavefront: a pixel block's samples traced a bounce at a time, each
 *       kind of ray in packets | recursive: a sample at a time, its rays
 *       one at a time; both sum a sample's terms in one order, so the same
 *       bytes (wavefront needs a structure with packet queries and no
 *       adaptive sampling; else recursive)
 *   motion = "swept"
 *       swept | lerp: how the binary BVHs' top level bounds moving
 *       objects: a box over the whole exposure, or boxes at time 0 and 1
 *       interpolated at the ray's time (the other structures always sweep)
 *   fast-math = "off"
 *       off | on: approximate pow (the Phong exponent) and normalisations
 *       on the shading path; hits are unchanged
 *   texture-filter = "scene"
 *       scene (each image texture's Interpolation) | nearest | bilinear |
 *       trilinear: every image texture looked up this way instead
 *   env-sampler = "scene"
 *       scene (each environment light's Sampler) | cosine | uniform |
 *       importance (by the image's luminance): how every environment light
 *       draws its directions
 *   tonemap = "scene"
 *       scene (each camera's Tonemap) | none (radiance clamped, as without
 *       one) | photographic | filmic | aces, with
 *       :key:burn:saturation:gamma where not 0.18:0:1:2.2: the one tone
 *       map of every camera's LDR image
 *   scale = "1"
 *       0.01..1: trace scale x the camera's resolution, resampled
 *       (bilinear) to its size: a preview; rtl_render only
 *   precision = "float"
 *       float | double: the whole path (rays, intersections, structures,
 *       shading) in double, by librtlab_double, the core compiled with
 *       rtl_real = double; it has every structure but bvh-wide's and
 *       embree (float kernels)
 *   stats = "off"
 *       off | on: count rays and tests
 *   stage = "mis"
 *       a name from rtl_stage_name(): stop shading at that course
 *       milestone (mis, the last: all of them)
 *   bug = "none"
 *       none, or names from rtl_bug_name() joined by commas: classic
 *       mistakes
 *   tri-test = "mt"
 *       mt (Moller-Trumbore, edges widened by IntersectionTestEpsilon) |
 *       watertight (Woop, Benthin and Wald 2013: no ray slips between
 *       triangles sharing an edge, no epsilon)
 *   offset = "fixed"
 *       fixed: secondary rays start ShadowRayEpsilon off the surface |
 *       scaled: the hit point rebuilt on the surface, moved by ulps of its
 *       size
 *   instances = "shared"
 *       shared: a mesh that MeshInstances draw is stored once, and rays
 *       enter each instance's space | flatten: every instance baked into
 *       world-space triangles
 *   levels = "auto"
 *       auto: one tree over the world's triangles, or a tree per mesh
 *       where its SAH cost is lower (an instance under a transform keeps
 *       its mesh's tree either way) | 1: the instances baked (as flatten),
 *       one tree | 2: a tree per mesh under a tree of instances
 *       (bvh-median, bvh-sah, bvh-wide); in a sequence (frames above 1)
 *       rebuilt per mesh, auto is 2
 *   rebuild = "changed"
 *       a scene loaded by rtl_scene_load_next whose geometry changed:
 *       changed (keep the tree of each mesh whose triangles are the same,
 *       build the rest) | refit (as changed, and refit the tree of a mesh
 *       whose vertices alone moved) | full (build everything); the images
 *       are the same under each
 *   refit-limit = "1.3"
 *       1..100: rebuild a refitted tree once its SAH cost passes this
 *       times its cost when built
 *   simd = "auto"
 *       auto (the widest the CPU has) | sse | avx2 | avx512: bvh-wide's
 *       kernels; one the CPU lacks fails the commit
 *   allow-unsupported = "off"
 *       off | on: render a scene that uses elements rtlab does not
 *       implement, without them
 * (end of settings)
 *
 * Values are strings so the CLI and the Python harness pass options
 * through unchanged and so later settings do not change the ABI. */
typedef struct rtl_settings rtl_settings;

/* The settings' table: each key, its default and a line on its values
 * and what it does (index 0 .. rtl_setting_count() - 1; NULL past it). */
RTL_API int rtl_setting_count(void);
RTL_API const char *rtl_setting_name(int index);
RTL_API const char *rtl_setting_default(int index);
RTL_API const char *rtl_setting_description(int index);

RTL_API rtl_settings *rtl_settings_new(void);

/* Validates and stores one setting. An unknown key or an invalid value fails
 * with RTL_ERROR_INVALID_ARGUMENT and a message that lists the valid ones;
 * the settings are then unchanged. */
RTL_API rtl_error rtl_settings_set(rtl_settings *settings, const char *key, const char *value);

/* The current value of a setting (owned by settings), NULL for an unknown key. */
RTL_API const char *rtl_settings_get(const rtl_settings *settings, const char *key);

RTL_API void rtl_settings_release(rtl_settings *settings);

/* ---- scenes ----------------------------------------------------------- */

/* A scene is what its file says (cameras, lights, materials, objects) and
 * a render context: what commits and renders made of it (the laid-out
 * geometry, the built accelerator, statistics, progress and the cancel
 * flag). Renders read the scene and write only its context; the context
 * is what rtl_scene_load_next() hands from one scene to the next. */
typedef struct rtl_scene rtl_scene;

/* Parses a scene file and the PLY files it names. NULL on failure. An
 * element or attribute the renderer does not implement (or does not know:
 * a misspelt key) is not a load error: it is listed below, and commits and
 * renders fail with RTL_ERROR_UNSUPPORTED naming it unless the
 * allow-unsupported setting is on. A key whose value cannot change the
 * image (NumSamples 1) is accepted. */
RTL_API rtl_scene *rtl_scene_load(const char *path);

/* The next scene of a sequence (an animation's frames, a sweep over camera
 * or light parameters): loads path as rtl_scene_load() does, reading again
 * only the PLY files whose path, size or modification time changed, and,
 * when its geometry (vertices, meshes, objects and their materials,
 * transformations, IntersectionTestEpsilon) is exactly prev's, takes over
 * prev's render context, so that its first commit with the same settings
 * lays out and builds nothing (the statistics of prev's renders stay
 * behind). Cameras, lights and materials are the new file's; the images
 * are byte for byte those of loading path alone. prev (may be NULL) stays
 * valid with an empty context; the caller releases it. */
RTL_API rtl_scene *rtl_scene_load_next(rtl_scene *prev, const char *path);

/* 1 when the scene took over its predecessor's geometry; the
 * milliseconds of layout and build that saved (the predecessor's). */
RTL_API int rtl_scene_reused(const rtl_scene *scene);
RTL_API double rtl_scene_reused_ms(const rtl_scene *scene);

/* Milliseconds of PLY reading the sequence saved this scene: the first
 * read of each PLY file it took from the one before, less the copy. */
RTL_API double rtl_scene_ply_saved_ms(const rtl_scene *scene);

RTL_API void rtl_scene_release(rtl_scene *scene);

/* What the scene uses that rtlab does not implement, one line each, e.g.
 * "scene.json: Scene.Lights.AreaLight: not supported: area lights (AreaLight)". */
RTL_API int rtl_scene_unsupported_count(const rtl_scene *scene);
RTL_API const char *rtl_scene_unsupported(const rtl_scene *scene, int index);

/* Primitives: triangles (of meshes, loose triangles and mesh instances),
 * spheres and planes. */
RTL_API long long rtl_scene_primitive_count(const rtl_scene *scene);

/* The scene's MaxRecursionDepth (what the max-depth setting caps). */
RTL_API int rtl_scene_max_recursion_depth(const rtl_scene *scene);

/* The scene's sampled lights: AreaLights and environments
 * (SphericalDirectionalLight), what the light-samples setting multiplies. */
RTL_API int rtl_scene_area_light_count(const rtl_scene *scene);
/* The scene's lights of one kind, by its element name under Scene.Lights
 * ("PointLight", "SpotLight", ...); NULL: every light. */
RTL_API int rtl_scene_light_count(const rtl_scene *scene, const char *kind);

/* The scene's image textures (what the texture-filter setting changes). */
RTL_API int rtl_scene_image_texture_count(const rtl_scene *scene);

/* Wall-clock milliseconds spent in rtl_scene_load (JSON and PLY). */
RTL_API double rtl_scene_parse_ms(const rtl_scene *scene);

/* Cameras, indexed 0 .. count-1 in file order. The image name is the base
 * name of the camera's ImageName: a scene cannot direct output elsewhere. */
RTL_API int rtl_scene_camera_count(const rtl_scene *scene);
RTL_API int rtl_scene_camera_find(const rtl_scene *scene, const char *id); /* -1: none */
RTL_API const char *rtl_scene_camera_id(const rtl_scene *scene, int camera);
RTL_API const char *rtl_scene_camera_image_name(const rtl_scene *scene, int camera);
RTL_API int rtl_scene_camera_width(const rtl_scene *scene, int camera);
RTL_API int rtl_scene_camera_height(const rtl_scene *scene, int camera);
/* NumSamples: the samples per pixel the camera asks for (1 when absent). */
RTL_API int rtl_scene_camera_samples(const rtl_scene *scene, int camera);
/* Renderer: 1 for a PathTracing camera (rendered by the path integrator
 * unless the integrator setting names another), 0 for RayTracing. */
RTL_API int rtl_scene_camera_path_tracing(const rtl_scene *scene, int camera);

/* Lays out the geometry (instances shared or flattened, transformation
 * bugs) and builds the accelerator the settings name over it (a no-op when
 * both are already built with the same settings). rtl_render() commits on
 * its own; call this to time the build apart from the render. */
RTL_API rtl_error rtl_scene_commit(rtl_scene *scene, const rtl_settings *settings);

/* Milliseconds the last real build of the accelerator took, and the last
 * layout of the geometry under it (a commit that changes neither takes
 * neither). */
RTL_API double rtl_scene_build_ms(const rtl_scene *scene);
RTL_API double rtl_scene_layout_ms(const rtl_scene *scene);

/* A line about the committed accelerator's choice ("auto chose bvh-sah:
 * ..."), "" when there is nothing to say. */
RTL_API const char *rtl_scene_accel_note(const rtl_scene *scene);

/* Statistics, as name/value pairs: "accel.*" describe the committed
 * accelerator (build_ms, nodes, leaves, max_depth, mean_leaf_items,
 * max_leaf_items, bytes, sah_cost, and simd_bits where its kernels are
 * vector code: 128 sse, 256 avx2, 512 avx512; a mesh's tree counts once
 * however many instances share it); "geometry.*" the committed layout (triangles,
 * stored_triangles, meshes, transformed_instances, bytes); "render.*" the
 * last render made with stats on (rays.primary, rays.shadow,
 * rays.reflection, rays.refraction, rays.area_shadow, box_tests,
 * prim_tests, box_tests_per_ray, prim_tests_per_ray, and
 * samples_per_pixel.mean, .min, .max). Names are owned by the scene and
 * valid until its next commit or render. */
RTL_API int rtl_scene_stat_count(const rtl_scene *scene);
RTL_API const char *rtl_scene_stat_name(const rtl_scene *scene, int index);
RTL_API double rtl_scene_stat_value(const rtl_scene *scene, int index);

/* Fraction in [0,1] of the render in progress (or the last one) done.
 * Safe to call from another thread while rtl_render() runs. */
RTL_API double rtl_scene_progress(const rtl_scene *scene);

/* Asks a render in progress on this scene to stop; rtl_render() then fails
 * with RTL_ERROR_CANCELLED. Only sets a flag, so a signal handler may call it. */
RTL_API void rtl_scene_cancel(rtl_scene *scene);

/* ---- rendering and images --------------------------------------------- */

typedef struct rtl_image rtl_image;

/* Renders one camera with the given settings (NULL: defaults). The result
 * is independent of the thread count, bit for bit. NULL on failure. */
RTL_API rtl_image *rtl_render(rtl_scene *scene, int camera, const rtl_settings *settings);

/* The pixels [x0, x1) x [y0, y1) of rtl_render's image alone, in an image
 * of (x1 - x0) x (y1 - y0): each the value it has in the whole image, so
 * that parts rendered apart (on a cluster) put together are the whole.
 * Fails for a region outside the camera's image, or under scale below 1
 * or adaptive sampling, whose pixels depend on their neighbours'. */
RTL_API rtl_image *rtl_render_region(rtl_scene *scene, int camera, const rtl_settings *settings, int x0, int y0,
                                     int x1, int y1);

RTL_API int rtl_image_width(const rtl_image *image);
RTL_API int rtl_image_height(const rtl_image *image);

/* width*height*3 floats, RGB, top row first, in the scene's radiance units
 * (the course's 0..255 scale, not clamped). Owned by the image and valid
 * until rtl_image_release(); the caller may read and write it. */
RTL_API float *rtl_image_data(rtl_image *image);

/* Milliseconds of tracing and shading that produced the image. */
RTL_API double rtl_image_render_ms(const rtl_image *image);

/* Samples of the render whose radiance came out NaN or infinite (a
 * degenerate triangle's normal, a division by zero). Each is counted and
 * taken as black rather than left to turn its pixel black or white
 * unseen; a correct render has none. */
RTL_API long long rtl_image_nonfinite_samples(const rtl_image *image);

/* A sampled render's per-pixel record (NULL for one sample a pixel, or a
 * heat map): samples, width*height counts (under the adaptive setting
 * they differ); variance, width*height*3, the variance of each channel's
 * mean (sample variance / count, in 0..255 units squared; 0 where a pixel
 * took one sample). Owned by the image, like its data. */
RTL_API float *rtl_image_samples(const rtl_image *image);
RTL_API float *rtl_image_variance(const rtl_image *image);

/* A black image of width x height (sampled: with zeroed samples and
 * variance planes), to fill through rtl_image_data and the planes above
 * and write with rtl_image_write: parts rendered apart (rtl_render_region)
 * put together and written as one render's own file, the same bytes.
 * NULL for a size outside 1..65535 or on no memory. */
RTL_API rtl_image *rtl_image_new(int width, int height, int sampled);

/* Writes the image to path: OpenEXR (linear 32-bit float RGB, value/255,
 * so 1.0 is PNG white; a sampled render adds the channels "samples" and
 * "variance.R/G/B", the latter over 255^2) when path ends in ".exr", else
 * 8-bit PNG (clamped to [0,255] and truncated, as the course's references
 * are). The data goes to a temporary file in the same folder
 * that is renamed over path only when complete, so an existing image is
 * never left half-written. An EXR's chunks are compressed by an OpenMP
 * team of the default size (OMP_NUM_THREADS), the same file as one
 * thread writes. */
RTL_API rtl_error rtl_image_write(const rtl_image *image, const char *path);

RTL_API void rtl_image_release(rtl_image *image);

/* ---- tone maps -------------------------------------------------------- */

/* The tone maps a camera's LDR images take under these settings (NULL:
 * the defaults): its Tonemap list (homework 5), or the tonemap setting's
 * one in place of it, or none (the tonemap setting "none", or a milestone
 * stage before "tonemap"). With none, an image is written as it always
 * is (rtl_image_write). With some, a camera whose ImageName is .exr
 * writes the linear image there and each tone map's image beside it,
 * named by the ImageName's stem and the tone map's extension; an LDR
 * ImageName gets the first tone map's image. */
RTL_API int rtl_scene_camera_tonemap_count(const rtl_scene *scene, int camera, const rtl_settings *settings);
/* Tone map index's file suffix ("_phot.png"); NULL when there is no such
 * tone map. Owned by the scene or the settings. */
RTL_API const char *rtl_scene_camera_tonemap_extension(const rtl_scene *scene, int camera, const rtl_settings *settings,
                                          int index);
/* A new image of image's radiance under tone map index (its values
 * 0..255, as rtl_image_write's PNG stores them; no sample planes); NULL
 * when there is no such tone map, or on no memory. The operators and
 * their sources: docs/scene-format.md, "Tone mapping". */
RTL_API rtl_image *rtl_image_tonemap(const rtl_image *image, const rtl_scene *scene, int camera,
                                     const rtl_settings *settings, int index);
/* Writes camera's render at path as rtlab does: rtl_image_write's file
 * when the camera has no tone map under these settings; else, for an
 * .exr path, that file and each tone map's image beside it (the path
 * without ".exr", then the tone map's extension), and for an LDR path the
 * first tone map's image. Each file is written whole or not at all. */
RTL_API rtl_error rtl_image_write_camera(const rtl_image *image, const rtl_scene *scene, int camera,
                                         const rtl_settings *settings, const char *path);

/* A false-colour image of what each camera ray's closest-hit query cost:
 * what = "nodes" (ray-box tests: BVH nodes visited) or "tests" (ray-
 * primitive tests); or, what = "spp", of the samples each pixel of a real
 * render under these settings took (adaptive sampling's record; fails for
 * one sample a pixel). A colour bar on the right is labelled 0, half and
 * *top, the count at its top (the most any ray or pixel took). Values are 0..255
 * colours; write it with rtl_image_write(). */
RTL_API rtl_image *rtl_render_heatmap(rtl_scene *scene, int camera, const rtl_settings *settings, const char *what,
                                      double *top);

/* ---- benchmark -------------------------------------------------------- */

/* What rtl_bench() measured: ray throughput without shading. hits counts
 * camera rays that hit anything in one frame; checksum is the sum over
 * those rays of (pixel index + 1) * (primitive id + 1), modulo 2^64, so two
 * accelerators that agree on every hit give the same checksum; occluded
 * counts the shadow rays of one frame that something blocks. */
typedef struct rtl_bench_result {
    double build_ms;
    double primary_mrays, shadow_mrays; /* millions of rays per second */
    long long primary_rays, shadow_rays; /* per frame */
    long long hits;
    unsigned long long checksum;
    int threads;    /* threads the frames ran on */
    int frames;     /* timed frames, after one warm-up frame */
    double seconds; /* time of the timed frames */
    long long occluded;
} rtl_bench_result;

/* Commits the settings' accelerator, then traces frames of one camera
 * (camera >= 0) or of every camera (camera == -1): a closest-hit ray
 * through each pixel centre, then from each hit one shadow ray to each
 * point light and each area light's centre (offset by ShadowRayEpsilon
 * towards the side the ray came from). With the spp setting above 1, a
 * frame is spp such passes, pass k of each pixel's sample k as a render
 * draws it (jittered, through the lens, at its time). Only the rays are timed, as in Embree's own benchmark: the
 * shadow-ray origins are computed between the two timed passes. One
 * warm-up frame, then frames until min_seconds have passed. */
RTL_API rtl_error rtl_bench(rtl_scene *scene, int camera, const rtl_settings *settings, double min_seconds,
                            rtl_bench_result *result);

/* What rtl_bench_rays measured on a ray file's rays: their count, how
 * many hit (closest: a hit within tfar; any hit: blocked), and millions
 * of rays a second traced one at a time and in packets of 8 and 16
 * consecutive rays. */
typedef struct rtl_bench_rays_result {
    long long rays, hits;
    double single_mrays, packet8_mrays, packet16_mrays;
    int threads;
    double seconds;
} rtl_bench_rays_result;

/* Commits the settings' accelerator, then traces every ray of the RAY1
 * file at path (embree-bench's format: "RAY1", uint32 count, uint32 kind
 * 0 closest / 1 any hit, then 8 float32 a ray: ox oy oz dx dy dz tnear
 * tfar), one warm-up pass and then passes for at least min_seconds, one
 * at a time, then in packets of 8 and of 16, each the same hits: the
 * throughput of identical rays in rtlab and in Embree. */
RTL_API rtl_error rtl_bench_rays(rtl_scene *scene, const rtl_settings *settings, const char *path, double min_seconds,
                                 rtl_bench_rays_result *result);

/* Writes camera's rays of one kind to a RAY1 file at path: "primary"
 * (each pixel centre's), "shadow" (from each primary hit to each light,
 * any hit) or "diffuse" (from each primary hit one direction
 * cosine-weighted about the normal facing the ray: incoherent rays). */
RTL_API rtl_error rtl_bench_write_rays(rtl_scene *scene, int camera, const rtl_settings *settings, const char *kind,
                                       const char *path);

#ifdef __cplusplus
}
#endif

#endif
