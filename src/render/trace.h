/* Scene queries for the integrators (integrators/integrator.h): the
 * closest hit (planes included) and occlusion, one ray or a packet; the
 * shading point of a hit; the rays a hit spawns and the sample values it
 * draws. What a render's rays share is the tracer. */
#ifndef RTL_TRACE_H
#define RTL_TRACE_H

#include "accel/accel.h"
#include "math/fast.h"
#include "render/milestones.h"
#include "sample/sampler.h"
#include "scene/scene.h"
#include "scene/surface.h"

typedef enum rtl_cull_mode { RTL_CULL_NONE, RTL_CULL_PRIMARY, RTL_CULL_ALL } rtl_cull_mode;

/* The "tri-test" setting. */
typedef enum rtl_tri_test { RTL_TRI_MT, RTL_TRI_WATERTIGHT } rtl_tri_test;

/* The "offset" setting: where secondary rays start. FIXED moves the hit
 * point o + t d by the scene's ShadowRayEpsilon along the normal (the
 * course's rule); SCALED puts the point back on the surface and moves it
 * by a few ulps, in proportion to the primitive's coordinates
 * (rtl_offset_scaled), which holds at any scene scale. */
typedef enum rtl_offset_mode { RTL_OFFSET_FIXED, RTL_OFFSET_SCALED } rtl_offset_mode;

/* What the rays of one render share. Each thread has its own copy, which
 * differs only in where its counters go. */
typedef struct rtl_tracer {
    const struct rtl_scene *scene; /* lights, materials, epsilons */
    const rtl_geometry *geom;      /* what the rays meet (its context's) */
    const rtl_accel *accel;
    rtl_cull_mode cull;
    rtl_counters *counters; /* NULL: statistics off */
    rtl_stage stage;        /* RTL_STAGE_FULL: the full renderer */
    unsigned bugs;          /* rtl_bug bits; 0 normally */
    rtl_tri_test tri_test;
    rtl_offset_mode offset;
    int max_depth; /* the scene's MaxRecursionDepth, or the max-depth setting's cap below it */
    int fast;      /* fast-math (math/fast.h) on the shading path */
    int texture_filter; /* the texture-filter setting: 0, or 1 + the rtl_filter every image takes */
    int light_samples; /* shadow rays per area light per hit (>= 1) */
    /* The sample being traced (its thread's): the random numbers of area
     * lights and glossy bounces. NULL: none (ray queries without a
     * picture), and those take the centre of their domain. */
    rtl_pixel_sampler *sampler;
    const struct rtl_integrator *integrator; /* what shades the hits (integrators/integrator.h) */
    int bounce_dims; /* sampler dimensions of a bounce: the integrator's, then the lights' */
    struct rtl_ray_log *log; /* NULL, or every ray traced, with its answer */
    /* The camera of the render (NULL: none), whose pixels give a
     * texture's footprint at a hit (trace.c's footprint), and the share of
     * a pixel one sample stands for: 1/sqrt(spp) where the samples are
     * spread over the pixel (pbrt's ScaleDifferentials), else 1. */
    const rtl_camera *camera;
    rtl_real footprint_scale;
    rtl_light_options light_opt; /* what every light is asked with: stage, bugs, env-sampler */
    rtl_path_options path; /* the path tracer's estimators (integrators/path.c), the camera's */
    /* NULL, or where the thread keeps its wave from one tile to the next,
     * on either render path (rtl_wave_for_tile; render/tiles.c frees it):
     * made once a render, not once a tile, its pages faulted in and zeroed
     * once. */
    struct rtl_wave **wave;
} rtl_tracer;

/* A ray traced and what it found: the closest hit (found 1, hit set) or
 * whether a shadow segment is blocked (found, hit zero). Zeroed before it
 * is filled, so that records compare with memcmp. */
typedef struct rtl_ray_record {
    rtl_ray ray;
    rtl_ray_kind kind;
    int found;
    rtl_hit hit;
} rtl_ray_record;

/* The rays of a render, for tests that compare two ways of rendering the
 * same rays (one thread only: nothing orders two threads' appends).
 * failed: a record was lost for want of memory. */
typedef struct rtl_ray_log {
    rtl_ray_record *at;
    size_t n, cap;
    int failed;
} rtl_ray_log;

/* 1/sqrt(x) and unit vectors the way the shading path makes them:
 * exactly, or with fast-math by the approximate reciprocal square root. */
static inline rtl_real rtl_shading_rsqrt(const rtl_tracer *tr, rtl_real x)
{
    return tr->fast ? rtl_fast_rsqrt((float)x) : RTL_R(1.0) / rtl_sqrt(x);
}
static inline rtl_vec3 rtl_shading_normalize(const rtl_tracer *tr, rtl_vec3 v)
{
    return tr->fast ? v3_normalize_fast(v) : v3_normalize(v);
}

/* The closest hit along ray, with the culling and counting its kind gets. */
int rtl_closest_hit(const rtl_tracer *tr, const rtl_ray *ray, rtl_ray_kind kind, rtl_hit *hit);

/* The hit prepared for shading: point, normals turned towards the ray,
 * material. */
void rtl_surface_at(const rtl_tracer *tr, const rtl_ray *ray, const rtl_hit *hit, rtl_surface *s);

/* Whether anything blocks the segment from `from` to `to`, `to` included,
 * with objects where they stand at `time`; kind: RTL_RAY_SHADOW (to a point
 * light) or RTL_RAY_AREA_SHADOW, for the statistics. */
int rtl_occluded(const rtl_tracer *tr, rtl_vec3 from, rtl_vec3 to, rtl_real time, rtl_ray_kind kind);

/* The same for a packet (accel/accel.h): rays[i] for each bit i of active,
 * at most RTL_RAYS_MAX; a bit of the result for each ray that hit. A
 * shadow ray of the packet is the segment o to o + d, as rtl_occluded
 * makes it. Each ray gets the answer it gets alone. */
unsigned rtl_closest_hits(const rtl_tracer *tr, const rtl_ray *rays, unsigned active, rtl_ray_kind kind,
                          rtl_hit *hits);
unsigned rtl_occluded_n(const rtl_tracer *tr, const rtl_ray *rays, unsigned active, rtl_ray_kind kind);

/* The time of a ray the surface spawns: the surface's (its ray's), or,
 * under the time-per-ray bug, a new one (rtl_spawn_time_drawn). */
rtl_real rtl_spawn_time_drawn(const rtl_tracer *tr);
static inline rtl_real rtl_spawn_time(const rtl_tracer *tr, const rtl_surface *s)
{
    if (!(tr->bugs & RTL_BUG_TIME_PER_RAY) || !tr->sampler)
        return s->time;
    return rtl_spawn_time_drawn(tr);
}

/* This sample's point of bounce dimension slot (sample/sampler.h) at the
 * surface's depth, or the centre (0.5, 0.5) without a sampler: the
 * integrator's slots first, then each light's at bounce_dims of the
 * integrator + its dim. */
void rtl_surface_sample(const rtl_tracer *tr, const rtl_surface *s, uint32_t slot, rtl_real *a, rtl_real *b);

/* The same for part k of `parts` of the sample (rtl_sampler_split): a
 * hit's k-th light sample of an area light. */
void rtl_surface_sample_part(const rtl_tracer *tr, const rtl_surface *s, uint32_t slot, uint32_t parts, uint32_t k,
                             rtl_real *a, rtl_real *b);

/* The ray along dir leaving on side (+1: the side of s->ng, -1: the
 * other), its origin moved off the surface as tr->offset says. Inline:
 * called, the direction went through the stack and back two floats at a
 * time, a store-forwarding stall on every spawned ray (4-7 % of a
 * mirrored Cornell box's time). */
static inline rtl_ray rtl_spawn_on(const rtl_tracer *tr, const rtl_surface *s, rtl_vec3 dir, rtl_real side)
{
    rtl_real time = rtl_spawn_time(tr, s);
    if (tr->offset == RTL_OFFSET_SCALED)
        return (rtl_ray){rtl_offset_scaled(s->p, v3_scale(s->ng, side), s->size), dir, time};
    return (rtl_ray){v3_madd(s->p, s->ng, side * tr->scene->shadow_eps), dir, time};
}

/* A secondary ray leaving the surface along dir, its origin moved to the
 * side of the geometric normal that dir points to, as tr->offset says. */
static inline rtl_ray rtl_spawn_ray(const rtl_tracer *tr, const rtl_surface *s, rtl_vec3 dir)
{
    return rtl_spawn_on(tr, s, dir, v3_dot(dir, s->ng) >= RTL_R(0.0) ? RTL_R(1.0) : -RTL_R(1.0));
}

/* The same, its origin on the given side whatever dir is (+1: the side the
 * surface was met from, -1: the other): a glossy ray's, which the
 * perturbation may tip across the surface. The course's renders start a
 * glossy reflection outside all the same, so that it meets the surface
 * again (measured on cornellbox_brushed_metal, whose roughness-5
 * conductor is 1-2 levels too dark otherwise), and a rough refraction
 * inside. */
static inline rtl_ray rtl_spawn_ray_side(const rtl_tracer *tr, const rtl_surface *s, rtl_vec3 dir, rtl_real side)
{
    return rtl_spawn_on(tr, s, dir, side);
}

#endif
