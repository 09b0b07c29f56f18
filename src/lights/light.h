/* Lights: one interface, one file per kind in this folder, registered by
 * name in light.c (pbrt-v4's Light). A scene's lights are one table
 * (rtl_scene.lights), in the registry's order of kinds and each kind in
 * the file's order; nothing outside this folder knows a light's kind. A
 * shading point asks a light for a point (or direction) to light it from
 * and what arrives from there; an escaped ray asks the lights what it
 * sees (rtl_lights_escaped). Adding a kind is one file here and one line
 * of the table in light.c. */
#ifndef RTL_LIGHT_H
#define RTL_LIGHT_H

#include <stdint.h>

#include "geometry/ray.h"
#include "math/vec3.h"

/* Four lanes in one register: a light sample crosses the call in these, as
 * whole registers, because three separately stored floats read back two
 * at a time (as the compiler reads a vec3) stall store forwarding, which
 * cost the HW3 scenes 5-8 % of their render time. */
#ifndef RTL_DOUBLE
typedef float rtl_lanes4 __attribute__((vector_size(16)));
static inline rtl_lanes4 rtl_lanes4_with(rtl_vec3 v, rtl_real w) { return (rtl_lanes4){v.x, v.y, v.z, w}; }
static inline rtl_vec3 rtl_vec3_of(rtl_lanes4 l) { return v3(l[0], l[1], l[2]); }
static inline rtl_real rtl_lanes4_w(rtl_lanes4 l) { return l[3]; }
#else /* doubles: four would not fit an SSE register, and this is not the fast path */
typedef struct rtl_lanes4 {
    rtl_vec3 v;
    rtl_real w;
} rtl_lanes4;
static inline rtl_lanes4 rtl_lanes4_with(rtl_vec3 v, rtl_real w) { return (rtl_lanes4){v, w}; }
static inline rtl_vec3 rtl_vec3_of(rtl_lanes4 l) { return l.v; }
static inline rtl_real rtl_lanes4_w(rtl_lanes4 l) { return l.w; }
#endif
/* x, y, z and a fourth lane of 0. */
static inline rtl_lanes4 rtl_lanes4_of(rtl_vec3 v) { return rtl_lanes4_with(v, RTL_R(0.0)); }

enum { RTL_LIGHT_TRI_REALS = 12 }; /* an emitting mesh's triangle in rtl_light.tris */

struct rtl_scene;
struct rtl_geometry;
struct rtl_mipmap;
struct rtl_distribution2d;
struct rtl_mat4;
struct rtl_json;
struct cJSON;

/* The kind is a single point (or direction): no area to sample, one
 * shadow ray says all. */
#define RTL_LIGHT_DELTA 1u
/* At no finite distance (a direction, an environment): its shadow rays
 * end past all geometry (rtl_light.far). Escaped rays see the kinds with
 * an `escaped` function. */
#define RTL_LIGHT_INFINITE 2u
/* Made from an emitting object (LightMesh, LightSphere), not read from
 * Scene.Lights: its kind has no parse, and the object parser adds it. */
#define RTL_LIGHT_OBJECT 4u

typedef struct rtl_light rtl_light;

/* What a render asks of every light: its milestone stage (a kind lights
 * nothing before its own, rtl_light_type.stage), the teaching bugs
 * (rtl_bug bits, render/milestones.h), and the environment sampler the
 * env-sampler setting puts in place of the scene's (0: the scene's; else
 * 1 + an rtl_env_sampler). The tracer holds one for the whole render. */
typedef struct rtl_light_options {
    int stage;
    unsigned bugs;
    int env_sampler;
} rtl_light_options;

/* How an environment picks its directions (SphericalDirectionalLight's
 * Sampler, and rtlab's importance sampling by the image's luminance). */
typedef enum rtl_env_sampler { RTL_ENV_COSINE, RTL_ENV_UNIFORM, RTL_ENV_IMPORTANCE, RTL_ENV_SAMPLERS } rtl_env_sampler;

/* A point a light chose to light a shading point from, and the light it
 * sends there as the intensity (W/sr) of a point light standing at it,
 * already divided by the pdf: the irradiance it gives is intensity x cos
 * / d^2 whatever the kind. The fourth lane of `intensity` (rtl_lanes4_w)
 * is the pdf by solid angle at the shading point of the direction drawn,
 * which multiple importance sampling weighs against the BSDF's; 0 for a
 * delta light, whose one point no other strategy finds. (In intensity's
 * lane, not at's: the pdf is a division, and in at's lane it held back
 * the shadow ray, which needs at first: cornellbox_area 7 % slower.) */
typedef struct rtl_light_sample {
    rtl_lanes4 at, intensity; /* x, y, z; intensity's fourth lane the pdf, at's unused */
} rtl_light_sample;

typedef struct rtl_light_type {
    const char *key;         /* its element under Scene.Lights */
    const char *description; /* one line, for the documentation */
    unsigned flags;          /* RTL_LIGHT_DELTA, RTL_LIGHT_INFINITE */
    /* The milestone stage (rtl_stage) from which it lights anything. */
    int stage;
    /* 2D sampler dimensions a shading point draws for it (0: none); the
     * point (u1, u2) it takes is the centre (1/2, 1/2) until the
     * area-light stage. */
    int dims;
    /* Reads one element at path into *out (its type set); 0 with the
     * error given through p. Runs after Scene.Textures (an environment
     * names an image). */
    int (*parse)(struct rtl_json *p, const struct cJSON *item, const char *path, rtl_light *out);
    /* A point to light p (of shading normal n) from, for (u1, u2) in
     * [0, 1)^2, and in *intensity the light it sends to p as the intensity
     * (W/sr) of a point light standing there, already divided by the pdf,
     * so that the irradiance it gives is intensity x cos / d^2 whatever
     * the kind; the options' bugs may get it wrong as a student would.
     * (The point comes back in registers: a struct written here and read
     * there cost spheres_dof 3 % in store-forwarding stalls.) */
    rtl_light_sample (*sample)(const rtl_light *l, rtl_vec3 p, rtl_vec3 n, rtl_real u1, rtl_real u2,
                               const rtl_light_options *o);
    /* The pdf by solid angle with which sample, asked at p (of shading
     * normal n), draws the direction towards `at`, a point of the light
     * whose unit normal there is nl (a ray from p met it there, or sample
     * chose it; kinds that know their normal, or have none, ignore nl); 1
     * for a delta light. What multiple importance sampling weighs a
     * BSDF-sampled ray that meets the light by (integrators/path.c). */
    rtl_real (*pdf)(const rtl_light *l, rtl_vec3 p, rtl_vec3 n, rtl_vec3 at, rtl_vec3 nl, const rtl_light_options *o);
    /* The radiance an escaped ray along r sees of it; NULL for the kinds
     * no ray sees. */
    rtl_vec3 (*escaped)(const rtl_light *l, const rtl_ray *r, const rtl_light_options *o);
    /* Frees what parse allocated (NULL: nothing). */
    void (*release)(rtl_light *l);
} rtl_light_type;

/* A light of any kind: each kind reads the fields it needs. */
struct rtl_light {
    const rtl_light_type *type;
    rtl_vec3 position;  /* point, spot: where it stands; area: the square's centre; emitters: the centroid, the centre */
    rtl_vec3 intensity; /* point, spot: W/sr */
    rtl_vec3 radiance;  /* area: of each side; directional: the irradiance it gives a surface facing it */
    rtl_vec3 normal, u, v; /* area: facing, and the edges' directions (v3_basis of the normal) */
    rtl_vec3 direction; /* directional: the way its light travels; spot: its axis (both unit);
                         * environment: straight down (rtl_light_centre) */
    rtl_real size;      /* area: the edge */
    /* spot: the cosines of the falloff and coverage half-angles; [1]: of
     * the full angles, which the spot-full-angle bug takes for halves */
    rtl_real cos_falloff[2], cos_coverage[2];
    /* infinite kinds: a distance from any point of the geometry past all
     * of it, where a shadow ray to them ends (rtl_lights_place) */
    rtl_real far;
    /* environment: its image (the scene's), mapping, sampler and, for
     * importance sampling, the distribution of its texels' light */
    const struct rtl_mipmap *image;
    int mapping;
    rtl_env_sampler sampler;
    /* environment: the texels' distribution; emitting mesh: its
     * triangles' by area */
    struct rtl_distribution2d *dist;
    /* emitting mesh: its triangles in world space (RTL_LIGHT_TRI_REALS
     * each: the three corners, then the unit normal, worked out once
     * rather than at every sample) and their area; emitting sphere: its
     * world centre is `position`, its radius `size`; both: how far off
     * the emitter a shadow ray to it ends (the scene's ShadowRayEpsilon) */
    rtl_real *tris;
    uint32_t ntris;
    rtl_real area, eps;
    uint32_t dim;       /* its first sampler dimension among a bounce's lights (rtl_lights_index) */
};

/* The pdf of a delta light (point, spot, directional): 1, its one point
 * taken with certainty. */
static inline rtl_real rtl_light_delta_pdf(const rtl_light *l, rtl_vec3 p, rtl_vec3 n, rtl_vec3 at, rtl_vec3 nl,
                                           const rtl_light_options *o)
{
    (void)l, (void)p, (void)n, (void)at, (void)nl, (void)o;
    return RTL_R(1.0);
}

int rtl_light_type_count(void);
const rtl_light_type *rtl_light_type_at(int index);

/* After the table is read: each light's dim, and the dimensions a
 * bounce's lights take in all (sample/sampler.h's rtl_dim_bounce). */
int rtl_lights_index(rtl_light *lights, int n);

/* The point a shadow ray from p that stands for light l aims at
 * (benchmarks and conformance): a point or spot light's position, an area
 * light's centre; for an infinite light the point `far` back along its
 * direction (an environment's: straight down, light from overhead); for
 * an emitter the point ShadowRayEpsilon off its centre (a mesh's
 * centroid) or surface (a sphere's) towards p. */
static inline rtl_vec3 rtl_light_centre(const rtl_light *l, rtl_vec3 p)
{
    if (l->type->flags & RTL_LIGHT_INFINITE)
        return v3_madd(p, l->direction, -l->far);
    if (l->type->flags & RTL_LIGHT_OBJECT) {
        rtl_vec3 to_p = v3_sub(p, l->position);
        rtl_real d = v3_len(to_p);
        return d > l->size + l->eps ? v3_madd(l->position, to_p, (l->size + l->eps) / d) : l->position;
    }
    return l->position;
}

/* What an escaped ray sees: the radiance along it of the lights rays see
 * (an environment, from its stage on), or without any, the scene's
 * background colour. */
rtl_vec3 rtl_lights_escaped(const struct rtl_scene *s, const rtl_ray *r, const rtl_light_options *o);

/* Sets each infinite light's far distance from the geometry's world box
 * where it is not set yet (a scene's first commit; a sequence's frame
 * that took the layout of the one before). */
void rtl_lights_place(struct rtl_scene *s, const struct rtl_geometry *g);

/* The kinds, for the table in light.c. */
extern const rtl_light_type rtl_light_point, rtl_light_area, rtl_light_directional, rtl_light_spot,
    rtl_light_environment, rtl_light_mesh, rtl_light_sphere;

/* An emitting object's light (rtl_light_mesh for a LightMesh or an
 * instance of one, rtl_light_sphere for a LightSphere): its world-space
 * geometry at time 0 (m, its object's matrix) and its radiance; 0 with a
 * message (in *why) where it cannot be one: no memory, no area, a sphere
 * under a scaling that is not uniform. */
int rtl_light_of_mesh(rtl_light *l, const struct rtl_scene *s, uint32_t object, const struct rtl_mat4 *m,
                      const char **why);
int rtl_light_of_sphere(rtl_light *l, const struct rtl_scene *s, uint32_t object, const struct rtl_mat4 *m,
                        const char **why);

#endif
