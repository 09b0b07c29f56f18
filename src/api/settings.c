/* Each setting is a key, a parser that validates a string into the
 * struct, and a default; the CLI and the Python harness both pass strings
 * through here, so validation lives in this one place. */
#include "api/settings.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "integrators/integrator.h"
#include "util/error.h"

static rtl_error set_accel(struct rtl_settings *s, const char *v)
{
    const rtl_accel_type *t = rtl_accel_find(v);
    if (!t)
        return RTL_ERROR_INVALID_ARGUMENT;
    s->accel = t;
    snprintf(s->accel_str, sizeof s->accel_str, "%s", t->name);
    return RTL_ERROR_NONE;
}

static rtl_error set_threads(struct rtl_settings *s, const char *v)
{
    char *end;
    long n = strtol(v, &end, 10);
    if (end == v || *end || n < 0 || n > 1024)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "threads: '%s' is not a thread count (0 = all cores, or 1..1024)",
                        v);
    s->render.threads = (int)n;
    snprintf(s->threads_str, sizeof s->threads_str, "%ld", n);
    return RTL_ERROR_NONE;
}

/* A value from a fixed list: stores its index and its name. */
static rtl_error set_choice(const char *key, const char *const *names, const char *v, int *out, char *str, size_t n)
{
    char valid[128] = "";
    for (int i = 0; names[i]; i++) {
        if (!strcmp(v, names[i])) {
            *out = i;
            snprintf(str, n, "%s", v);
            return RTL_ERROR_NONE;
        }
        strncat(valid, i ? ", " : "", sizeof valid - strlen(valid) - 1);
        strncat(valid, names[i], sizeof valid - strlen(valid) - 1);
    }
    return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "%s: '%s' is not one of: %s", key, v, valid);
}

static rtl_error set_stage(struct rtl_settings *s, const char *v)
{
    const char *names[RTL_STAGE_COUNT + 1];
    for (int i = 0; i < RTL_STAGE_COUNT; i++)
        names[i] = rtl_stages[i].name;
    names[RTL_STAGE_COUNT] = NULL;
    int i;
    rtl_error err = set_choice("stage", names, v, &i, s->stage_str, sizeof s->stage_str);
    if (!err)
        s->render.stage = (rtl_stage)i;
    return err;
}

/* "scene" (each camera's Tonemap), "none" (none: clamped radiance), or
 * an operator in place of every camera's, with its TMOOptions, Saturation
 * and Gamma after colons where not the defaults: "photographic",
 * "filmic:0.18:1", "aces:0.18:1:1:2.2". */
static rtl_error set_tonemap(struct rtl_settings *s, const char *v)
{
    static const char *const lower[RTL_TMOS] = {"photographic", "filmic", "aces"};
    const char *usage = "tonemap: '%s' is not scene, none or photographic | filmic | aces[:key[:burn[:saturation"
                        "[:gamma]]]]";
    char name[16];
    size_t len = strcspn(v, ":");
    if (len >= sizeof name)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, usage, v);
    memcpy(name, v, len), name[len] = '\0';
    if (!strcmp(v, "scene") || !strcmp(v, "none")) {
        s->tonemap_mode = !strcmp(v, "none");
        snprintf(s->tonemap_str, sizeof s->tonemap_str, "%s", v);
        return RTL_ERROR_NONE;
    }
    int k = 0;
    while (k < RTL_TMOS && strcmp(lower[k], name))
        k++;
    double val[4] = {0.18, 0, 1, 2.2};
    const char *at = v + len;
    for (int i = 0; k < RTL_TMOS && *at == ':' && i < 4; i++) {
        char *end;
        val[i] = strtod(at + 1, &end);
        if (end == at + 1)
            k = RTL_TMOS;
        at = end;
    }
    if (k == RTL_TMOS || *at || !(val[0] > 0) || !(val[1] >= 0 && val[1] <= 100) || !(val[3] > 0))
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, usage, v);
    s->tonemap_mode = 2;
    s->tonemap = (rtl_tonemap){(rtl_tmo)k, (rtl_real)val[0], (rtl_real)val[1], (rtl_real)val[2], (rtl_real)val[3], ""};
    snprintf(s->tonemap.extension, sizeof s->tonemap.extension, "_%s.png", lower[k]);
    snprintf(s->tonemap_str, sizeof s->tonemap_str, "%s", v);
    return RTL_ERROR_NONE;
}

/* "none", or bug names separated by commas. */
static rtl_error set_bugs(struct rtl_settings *s, const char *v)
{
    unsigned bugs = 0;
    char list[sizeof s->bugs_str];
    if (snprintf(list, sizeof list, "%s", v) >= (int)sizeof list)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "bug: '%.40s...' is too long", v);
    for (char *save, *name = strtok_r(list, ",", &save); name; name = strtok_r(NULL, ",", &save)) {
        int found = -1;
        for (int i = 0; i < RTL_BUG_KINDS && found < 0; i++)
            found = !strcmp(name, rtl_bugs[i].name) ? i : -1;
        if (found < 0 && strcmp(name, "none")) {
            char valid[512] = "none";
            for (int i = 0; i < RTL_BUG_KINDS; i++) {
                strncat(valid, ", ", sizeof valid - strlen(valid) - 1);
                strncat(valid, rtl_bugs[i].name, sizeof valid - strlen(valid) - 1);
            }
            return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "bug: '%s' is not one of: %s", name, valid);
        }
        if (found >= 0)
            bugs |= 1u << found;
    }
    s->render.bugs = bugs;
    snprintf(s->bugs_str, sizeof s->bugs_str, "%s", bugs ? v : "none");
    return RTL_ERROR_NONE;
}

/* "scene" (its MaxRecursionDepth), or a cap below it. */
static rtl_error set_max_depth(struct rtl_settings *s, const char *v)
{
    char *end;
    long n = strtol(v, &end, 10);
    if (!strcmp(v, "scene"))
        n = -1;
    else if (end == v || *end || n < 0 || n > 1000)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "max-depth: '%s' is not 'scene' or a depth (0..1000)", v);
    s->render.max_depth = (int)n;
    snprintf(s->max_depth_str, sizeof s->max_depth_str, "%s", n < 0 ? "scene" : v);
    return RTL_ERROR_NONE;
}

/* A whole number in [lo, hi], or `word` for -1 (when word is not NULL). */
static rtl_error set_count(const char *key, const char *word, long long lo, long long hi, const char *v, long long *out,
                           char *str)
{
    char *end;
    long long n = strtoll(v, &end, 10);
    if (word && !strcmp(v, word))
        n = -1;
    else if (end == v || *end || n < lo || n > hi)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "%s: '%s' is not %s%s%s%lld..%lld", key, v, word ? "'" : "",
                        word ? word : "", word ? "' or " : "", lo, hi);
    *out = n;
    snprintf(str, 16, "%s", n < 0 ? word : v);
    return RTL_ERROR_NONE;
}

/* One name of a registry of n (at most 15) whose i-th is name_of(i): its
 * index into *index. */
static rtl_error set_named(const char *key, int n, const char *(*name_of)(int), const char *v, int *index, char *str)
{
    const char *names[16];
    n = n < 15 ? n : 15;
    for (int i = 0; i < n; i++)
        names[i] = name_of(i);
    names[n] = NULL;
    return set_choice(key, names, v, index, str, 16);
}

static const char *sampler_name(int i) { return rtl_sampler_type_at(i)->name; }
static const char *integrator_name(int i) { return rtl_integrator_at(i)->name; }

static rtl_error set_sampler(struct rtl_settings *s, const char *v)
{
    int i;
    rtl_error err = set_named("sampler", rtl_sampler_type_count(), sampler_name, v, &i, s->sampler_str);
    if (!err)
        s->render.sampler = rtl_sampler_type_at(i);
    return err;
}

static rtl_error set_integrator(struct rtl_settings *s, const char *v)
{
    if (!strcmp(v, "scene")) { /* each camera's Renderer */
        s->render.integrator = NULL;
        snprintf(s->integrator_str, sizeof s->integrator_str, "scene");
        return RTL_ERROR_NONE;
    }
    int i;
    rtl_error err = set_named("integrator", rtl_integrator_type_count(), integrator_name, v, &i, s->integrator_str);
    if (!err)
        s->render.integrator = rtl_integrator_at(i);
    return err;
}

/* "scene" (every camera's SampleMaxVal), 0 (no clamp) or a positive bound. */
static rtl_error set_sample_max(struct rtl_settings *s, const char *v)
{
    char *end;
    double x = strtod(v, &end);
    if (!strcmp(v, "scene"))
        x = -1;
    else if (end == v || *end || !(x >= 0 && x <= 1e30))
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "sample-max: '%s' is not 'scene' or a bound (0: none)", v);
    s->render.sample_max = (float)x;
    snprintf(s->sample_max_str, sizeof s->sample_max_str, "%s", x < 0 ? "scene" : v);
    return RTL_ERROR_NONE;
}

static rtl_error set_seed(struct rtl_settings *s, const char *v)
{
    long long n = 0;
    rtl_error err = set_count("seed", NULL, 0, 4294967295ll, v, &n, s->seed_str);
    if (!err)
        s->render.seed = (uint32_t)n;
    return err;
}

static rtl_error set_sah_bins(struct rtl_settings *s, const char *v)
{
    char *end;
    long n = strtol(v, &end, 10);
    if (end == v || *end || n < 2 || n > 64)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "sah-bins: '%s' is not a bin count (2..64)", v);
    s->sah_bins = (int)n;
    snprintf(s->sah_bins_str, sizeof s->sah_bins_str, "%ld", n);
    return RTL_ERROR_NONE;
}

/* A number in [lo, hi], stored as a float and as given. */
static rtl_error set_real(const char *key, const char *what, double lo, double hi, const char *v, float *out, char *str)
{
    char *end;
    double x = strtod(v, &end);
    if (end == v || *end || !(x >= lo && x <= hi))
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "%s: '%s' is not %s (%g..%g)", key, v, what, lo, hi);
    *out = (float)x;
    snprintf(str, 16, "%g", x);
    return RTL_ERROR_NONE;
}

/* Lists for the settings that take one of a few names, in enum order. */
static const char *const cull_names[] = {"none", "primary", "all", NULL};
static const char *const split_axis_names[] = {"longest", "random", NULL};
static const char *const off_on_names[] = {"off", "on", NULL};
static const char *const tri_test_names[] = {"mt", "watertight", NULL};
static const char *const offset_names[] = {"fixed", "scaled", NULL};
static const char *const instances_names[] = {"shared", "flatten", NULL};
static const char *const levels_names[] = {"auto", "1", "2", NULL};
static const char *const simd_names[] = {"auto", "sse", "avx2", "avx512", NULL};
static const char *const precision_names[] = {"float", "double", NULL};
static const char *const motion_names[] = {"swept", "lerp", NULL};
static const char *const packet_names[] = {"1", "8", "16", NULL};
static const char *const render_names[] = {"recursive", "wavefront", NULL};
static const char *const rebuild_names[] = {"full", "changed", "refit", NULL};
static const char *const texture_filter_names[] = {"scene", "nearest", "bilinear", "trilinear", NULL};
static const char *const env_sampler_names[] = {"scene", "cosine", "uniform", "importance", NULL};
static const char *const scene_off_on_names[] = {"scene", "off", "on", NULL};
static const char *const bsdf_sampling_names[] = {"scene", "uniform", "importance", NULL};
static const char *const mis_names[] = {"scene", "off", "balance", "power", NULL};

#define FIELD(name) offsetof(struct rtl_settings, name)
/* A setting the render path reads: its value in rtl_settings.render. */
#define RENDER(name) offsetof(struct rtl_settings, render.name)
/* at_: where the value goes (FIELD or RENDER); field: its name, whose
 * string form is field_str. */
#define CHOICE_AT(key_, names, at_, field, dflt_, doc_)                                                          \
    {.key = key_, .choices = names, .value_offset = at_, .str_offset = FIELD(field##_str), .dflt = dflt_,          \
     .doc = doc_}
#define CHOICE(key_, names, field, dflt_, doc_) CHOICE_AT(key_, names, FIELD(field), field, dflt_, doc_)
#define PARSED(key_, fn, field, dflt_, doc_)                                                                 \
    {.key = key_, .set = fn, .str_offset = FIELD(field), .dflt = dflt_, .doc = doc_}
#define COUNT_AT(key_, at_, field, dflt_, lo_, hi_, doc_)                                                     \
    {.key = key_, .value_offset = at_, .str_offset = FIELD(field##_str), .dflt = dflt_, .whole = 1, .lo = lo_,     \
     .hi = hi_, .doc = doc_}
#define COUNT(key_, field, dflt_, lo_, hi_, doc_) COUNT_AT(key_, FIELD(field), field, dflt_, lo_, hi_, doc_)
/* The same, or "scene" for -1: the camera's (or scene's) own value. */
#define COUNT_OR_SCENE(key_, at_, field, lo_, hi_, doc_)                                                          \
    {.key = key_, .value_offset = at_, .str_offset = FIELD(field##_str), .dflt = "scene", .whole = 1,              \
     .word = "scene", .lo = lo_, .hi = hi_, .doc = doc_}
#define REAL_AT(key_, at_, field, dflt_, what_, lo_, hi_, doc_)                                                 \
    {.key = key_, .value_offset = at_, .str_offset = FIELD(field##_str), .dflt = dflt_, .what = what_, .lo = lo_,  \
     .hi = hi_, .doc = doc_}
#define REAL(key_, field, dflt_, what_, lo_, hi_, doc_) REAL_AT(key_, FIELD(field), field, dflt_, what_, lo_, hi_, doc_)

static const struct setting {
    const char *key;
    rtl_error (*set)(struct rtl_settings *, const char *); /* NULL: one of choices, or a number */
    const char *const *choices;
    size_t value_offset, str_offset;
    const char *dflt;
    /* A number (set and choices NULL): what it is, and its range; whole:
     * an int in [lo, hi] (what unused). */
    int whole;
    const char *word; /* a whole number's other value, for -1 (NULL: none) */
    const char *what;
    double lo, hi;
    /* Its values and what it does: the documentation of rtlab.h, --help
     * and the harness come from (or are checked against) this. */
    const char *doc;
} table[] = {
    PARSED("accel", set_accel, accel_str, "auto",
        "a name from rtl_accel_name()"),
    PARSED("threads", set_threads, threads_str, "0",
        "0 (all cores) or a count"),
    CHOICE_AT("cull", cull_names, RENDER(cull), cull, "primary",
        "none | primary | all: skip triangles facing away from camera rays only, or from every ray; the "
        "course's references cull camera rays"),
    CHOICE("split-axis", split_axis_names, split_axis, "longest",
        "longest | random (bvh-median)"),
    PARSED("sah-bins", set_sah_bins, sah_bins_str, "16",
        "2..64 (bvh-sah, bvh-wide)"),
    REAL("grid-lambda", grid_lambda, "4", "a cell density", 0.01, 1000,
        "0.01..1000: the grid's cells per primitive, about"),
    REAL("sbvh-budget", sbvh_budget, "1", "a share of extra references", 0.01, 4,
        "0.01..4: bvh-sbvh's extra references (pieces of cut triangles), at most, per primitive"),
    REAL("kd-traverse-cost", kd_traverse, "1", "a cost", 1e-3, 1e4,
        "0.001..10000: the kd-tree's SAH cost of a traversal step"),
    REAL("kd-isect-cost", kd_isect, "80", "a cost", 1e-3, 1e4,
        "0.001..10000: the kd-tree's SAH cost of a primitive test"),
    REAL("frames", frames, "1", "a frame count", 1, 1e6,
        "1..1000000: renders the committed structure will serve (a sequence's length); auto weighs its build "
        "against all their rays"),
    PARSED("max-depth", set_max_depth, max_depth_str, "scene",
        "scene | 0..1000: recursion cap below the scene's MaxRecursionDepth"),
    COUNT_OR_SCENE("spp", RENDER(spp), spp, 1, 1048576,
        "scene | 1..1048576: samples per pixel for every camera, in place of each camera's NumSamples"),
    PARSED("seed", set_seed, seed_str, "1",
        "0..4294967295: of every random number a render draws; an image depends on it alone (not on threads "
        "or order)"),
    PARSED("sampler", set_sampler, sampler_str, "stratified",
        "a name from rtl_sampler_name(): how each dimension's values are placed (stratified, independent, "
        "halton, sobol)"),
    PARSED("integrator", set_integrator, integrator_str, "scene",
        "scene (each camera's Renderer: RayTracing is whitted, PathTracing path) | a name from "
        "rtl_integrator_name(): what computes the light along a ray (whitted, the course's ray tracer; path, "
        "its path tracer; normals, the shading normal as colour)"),
    CHOICE_AT("bsdf-sampling", bsdf_sampling_names, RENDER(bsdf_sampling), bsdf_sampling, "scene",
        "scene (each camera's RendererParams: ImportanceSampling or not) | uniform (over the hemisphere) | "
        "importance (each BRDF's own): how the path tracer draws its bounces"),
    CHOICE_AT("nee", scene_off_on_names, RENDER(nee), nee, "scene",
        "scene (RendererParams: NextEventEstimation) | off | on: the path tracer samples emitters and "
        "environments at each hit (lights no ray can meet it always samples)"),
    CHOICE_AT("mis", mis_names, RENDER(mis), mis, "scene",
        "scene (RendererParams: MIS_BALANCE, MIS_POWER) | off | balance | power: with nee, light found both "
        "ways weighed by this heuristic (off: a bounce ray that meets a sampled light adds nothing)"),
    CHOICE_AT("roulette", scene_off_on_names, RENDER(roulette), roulette, "scene",
        "scene (RendererParams: RussianRoulette) | off | on: past min-depth a path ends with the chance its "
        "throughput gives, its survivors reweighed"),
    COUNT_OR_SCENE("min-depth", RENDER(min_depth), min_depth, 0, 1000,
        "scene (each camera's MinRecursionDepth) | 0..1000: bounces the path tracer's roulette leaves alone"),
    COUNT_OR_SCENE("splitting", RENDER(splitting), splitting, 1, 1024,
        "scene (each camera's SplittingFactor) | 1..1024: rays the path tracer sends on from the first hit"),
    PARSED("sample-max", set_sample_max, sample_max_str, "scene",
        "scene (each camera's SampleMaxVal) | 0 (none) | a bound: each path-traced sample's channels clamped to "
        "it (biased, less noise)"),
    REAL_AT("adaptive", RENDER(adaptive), adaptive, "0", "a standard-error target in levels of 255 (0: off)", 0, 255,
        "0..255: 0, or the target of adaptive sampling: a pixel stops once the standard error of its mean "
        "(each channel's, clamped samples, 0..255 units) is at most this; the sample count is the cap (0: "
        "off)"),
    COUNT_AT("adaptive-min", RENDER(adaptive_min), adaptive_min, "16", 1, 1048576,
        "1..1048576: samples every pixel takes before the first test (then rounds that double the count)"),
    COUNT_AT("adaptive-window", RENDER(adaptive_window), adaptive_window, "1", 0, 8,
        "0..8: a pixel samples on while one within this many pixels is above the target (0: its own test alone)"),
    COUNT_AT("light-samples", RENDER(light_samples), light_samples, "1", 1, 1024,
        "1..1024: shadow rays to each area light per hit, averaged"),
    CHOICE("packet", packet_names, packet, "1",
        "1 | 8 | 16: rays a benchmark query takes at a time (rtlab bench): single rays, or packets over 4x2 "
        "or 4x4 pixel blocks and as many shadow rays"),
    CHOICE_AT("render", render_names, RENDER(render), render, "wavefront",
        "wavefront: a pixel block's samples traced a bounce at a time, each kind of ray in packets | "
        "recursive: a sample at a time, its rays one at a time; both sum a sample's terms in one order, so "
        "the same bytes (wavefront needs a structure with packet queries and no adaptive sampling; else "
        "recursive)"),
    CHOICE("motion", motion_names, motion, "swept",
        "swept | lerp: how the binary BVHs' top level bounds moving objects: a box over the whole exposure, "
        "or boxes at time 0 and 1 interpolated at the ray's time (the other structures always sweep)"),
    CHOICE_AT("fast-math", off_on_names, RENDER(fast), fast_math, "off",
        "off | on: approximate pow (the Phong exponent) and normalisations on the shading path; hits are unchanged"),
    CHOICE_AT("texture-filter", texture_filter_names, RENDER(texture_filter), texture_filter, "scene",
        "scene (each image texture's Interpolation) | nearest | bilinear | trilinear: every image texture "
        "looked up this way instead"),
    CHOICE_AT("env-sampler", env_sampler_names, RENDER(env_sampler), env_sampler, "scene",
        "scene (each environment light's Sampler) | cosine | uniform | importance (by the image's luminance): "
        "how every environment light draws its directions"),
    PARSED("tonemap", set_tonemap, tonemap_str, "scene",
        "scene (each camera's Tonemap) | none (radiance clamped, as without one) | photographic | filmic | aces"
        ", with :key:burn:saturation:gamma where not 0.18:0:1:2.2: the one tone map of every camera's LDR "
        "image"),
    REAL("scale", scale, "1", "a resolution scale", 0.01, 1,
        "0.01..1: trace scale x the camera's resolution, resampled (bilinear) to its size: a preview; "
        "rtl_render only"),
    CHOICE("precision", precision_names, precision, "float",
        "float | double: the whole path (rays, intersections, structures, shading) in double, by "
        "librtlab_double, the core compiled with rtl_real = double; it has every structure but bvh-wide's and"
        " embree (float kernels)"),
    CHOICE_AT("stats", off_on_names, RENDER(stats), stats, "off",
        "off | on: count rays and tests"),
    PARSED("stage", set_stage, stage_str, "mis",
        "a name from rtl_stage_name(): stop shading at that course milestone (mis, the last: all of them)"),
    PARSED("bug", set_bugs, bugs_str, "none",
        "none, or names from rtl_bug_name() joined by commas: classic mistakes"),
    CHOICE_AT("tri-test", tri_test_names, RENDER(tri_test), tri_test, "mt",
        "mt (Moller-Trumbore, edges widened by IntersectionTestEpsilon) | watertight (Woop, Benthin and Wald "
        "2013: no ray slips between triangles sharing an edge, no epsilon)"),
    CHOICE_AT("offset", offset_names, RENDER(offset), offset, "fixed",
        "fixed: secondary rays start ShadowRayEpsilon off the surface | scaled: the hit point rebuilt on the "
        "surface, moved by ulps of its size"),
    CHOICE("instances", instances_names, instances, "shared",
        "shared: a mesh that MeshInstances draw is stored once, and rays enter each instance's space | "
        "flatten: every instance baked into world-space triangles"),
    CHOICE("levels", levels_names, levels, "auto",
        "auto: one tree over the world's triangles, or a tree per mesh where its SAH cost is lower (an "
        "instance under a transform keeps its mesh's tree either way) | 1: the instances baked (as flatten), "
        "one tree | 2: a tree per mesh under a tree of instances (bvh-median, bvh-sah, bvh-wide); in a "
        "sequence (frames above 1) rebuilt per mesh, auto is 2"),
    CHOICE("rebuild", rebuild_names, rebuild, "changed",
        "a scene loaded by rtl_scene_load_next whose geometry changed: changed (keep the tree of each mesh "
        "whose triangles are the same, build the rest) | refit (as changed, and refit the tree of a mesh "
        "whose vertices alone moved) | full (build everything); the images are the same under each"),
    REAL("refit-limit", refit_limit, "1.3", "a factor of a fresh tree's SAH cost", 1, 100,
        "1..100: rebuild a refitted tree once its SAH cost passes this times its cost when built"),
    CHOICE("simd", simd_names, simd, "auto",
        "auto (the widest the CPU has) | sse | avx2 | avx512: bvh-wide's kernels; one the CPU lacks fails the"
        " commit"),
    CHOICE("allow-unsupported", off_on_names, allow_unsupported, "off",
        "off | on: render a scene that uses elements rtlab does not implement, without them"),
};
#define CHOICE_STR_IS_16(field) _Static_assert(sizeof(((struct rtl_settings *)0)->field) == 16, #field " size")
CHOICE_STR_IS_16(cull_str);
CHOICE_STR_IS_16(texture_filter_str);
CHOICE_STR_IS_16(env_sampler_str);
CHOICE_STR_IS_16(bsdf_sampling_str);
CHOICE_STR_IS_16(nee_str);
CHOICE_STR_IS_16(mis_str);
CHOICE_STR_IS_16(roulette_str);
CHOICE_STR_IS_16(split_axis_str);
CHOICE_STR_IS_16(stats_str);
CHOICE_STR_IS_16(tri_test_str);
CHOICE_STR_IS_16(offset_str);
CHOICE_STR_IS_16(instances_str);
CHOICE_STR_IS_16(levels_str);
CHOICE_STR_IS_16(simd_str);
CHOICE_STR_IS_16(allow_unsupported_str);
CHOICE_STR_IS_16(grid_lambda_str);
CHOICE_STR_IS_16(sbvh_budget_str);
CHOICE_STR_IS_16(kd_traverse_str);
CHOICE_STR_IS_16(kd_isect_str);
CHOICE_STR_IS_16(frames_str);
CHOICE_STR_IS_16(fast_math_str);
CHOICE_STR_IS_16(scale_str);
CHOICE_STR_IS_16(precision_str);
CHOICE_STR_IS_16(motion_str);
CHOICE_STR_IS_16(spp_str);
CHOICE_STR_IS_16(min_depth_str);
CHOICE_STR_IS_16(splitting_str);
CHOICE_STR_IS_16(seed_str);
CHOICE_STR_IS_16(sampler_str);
CHOICE_STR_IS_16(integrator_str);
CHOICE_STR_IS_16(adaptive_str);
CHOICE_STR_IS_16(adaptive_min_str);
CHOICE_STR_IS_16(adaptive_window_str);
CHOICE_STR_IS_16(light_samples_str);
CHOICE_STR_IS_16(packet_str);
CHOICE_STR_IS_16(render_str);
CHOICE_STR_IS_16(rebuild_str);
CHOICE_STR_IS_16(refit_limit_str);

enum { NKEYS = sizeof table / sizeof table[0] };

static rtl_error set_one(struct rtl_settings *s, const struct setting *t, const char *v)
{
    if (t->set)
        return t->set(s, v);
    if (t->whole) {
        long long n = 0;
        rtl_error err = set_count(t->key, t->word, (long long)t->lo, (long long)t->hi, v, &n, (char *)s + t->str_offset);
        if (!err)
            *(int *)((char *)s + t->value_offset) = (int)n;
        return err;
    }
    if (!t->choices) /* every number's string field is 16 bytes too */
        return set_real(t->key, t->what, t->lo, t->hi, v, (float *)((char *)s + t->value_offset),
                        (char *)s + t->str_offset);
    /* Every choice's string field is 16 bytes (settings.h). */
    return set_choice(t->key, t->choices, v, (int *)((char *)s + t->value_offset), (char *)s + t->str_offset, 16);
}

const char *rtl_settings_key(int i) { return i >= 0 && i < NKEYS ? table[i].key : NULL; }

int rtl_setting_count(void) { return NKEYS; }
const char *rtl_setting_name(int i) { return i >= 0 && i < NKEYS ? table[i].key : NULL; }
const char *rtl_setting_default(int i) { return i >= 0 && i < NKEYS ? table[i].dflt : NULL; }
const char *rtl_setting_description(int i) { return i >= 0 && i < NKEYS ? table[i].doc : NULL; }

void rtl_settings_init_defaults(struct rtl_settings *s)
{
    memset(s, 0, sizeof *s);
    for (int i = 0; i < NKEYS; i++)
        set_one(s, &table[i], table[i].dflt);
}

rtl_settings *rtl_settings_new(void)
{
    rtl_error_clear();
    struct rtl_settings *s = malloc(sizeof *s);
    if (!s) {
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory for settings");
        return NULL;
    }
    rtl_settings_init_defaults(s);
    return s;
}

rtl_error rtl_settings_set(rtl_settings *s, const char *key, const char *value)
{
    rtl_error_clear();
    if (!s || !key || !value)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "rtl_settings_set: NULL argument");
    char valid[1024] = "";
    for (int i = 0; i < NKEYS; i++) {
        if (!strcmp(key, table[i].key)) {
            struct rtl_settings copy = *s;
            rtl_error err = set_one(&copy, &table[i], value);
            if (!err)
                *s = copy;
            return err;
        }
        strncat(valid, i ? ", " : "", sizeof valid - strlen(valid) - 1);
        strncat(valid, table[i].key, sizeof valid - strlen(valid) - 1);
    }
    return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "unknown setting '%s' (valid: %s)", key, valid);
}

const char *rtl_settings_get(const rtl_settings *s, const char *key)
{
    if (!s || !key)
        return NULL;
    for (int i = 0; i < NKEYS; i++)
        if (!strcmp(key, table[i].key))
            return (const char *)s + table[i].str_offset;
    return NULL;
}

void rtl_settings_release(rtl_settings *s) { free(s); }
