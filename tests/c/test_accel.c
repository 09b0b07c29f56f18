/* The accelerator correctness gate: every structure returns naive's
 * closest hit (same primitive, same t) and naive's any-hit answer, on
 * random rays against random scenes and on the builder's edge cases; and
 * the slab test is right where IEEE arithmetic makes it easy to get wrong. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "accel/accel.h"
#include "accel/bounds.h"
#include "accel/bvh.h"
#include "accel/morton.h"
#include "math/mat4.h"
#include "variants.h"
#include "rtlab.h"
#include "scene/scene.h"
#include "util/bits.h"
#include "util/cpu.h"

/* ---- scenes made in memory ------------------------------------------- */

static uint64_t rng_state;
static float frand(float lo, float hi)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * (float)((rng_state >> 40) & 0xffffff) / (float)0xffffff;
}

typedef void (*tri_fn)(uint32_t i, rtl_vec3 v[3]);

/* Scenes are built as the parser would leave them (objects in their own
 * space, transformation lists), then laid out by rtl_geometry_build(), so
 * the gate runs on the real layout. Capacities are fixed and generous. */
enum { CAP_TRIS = 4096, CAP_OBJECTS = 512, CAP_XF = 1024 };

static struct rtl_scene *scene_new(void)
{
    struct rtl_scene *s = calloc(1, sizeof *s);
    s->isect_eps = 1e-6f;
    s->shadow_eps = 1e-3f;
    s->nmaterials = 1;
    s->materials = calloc(1, sizeof *s->materials);
    s->vertices = malloc(3 * CAP_TRIS * sizeof *s->vertices);
    s->tri_info = calloc(CAP_TRIS, sizeof *s->tri_info);
    s->meshes = calloc(CAP_OBJECTS, sizeof *s->meshes);
    s->objects = calloc(CAP_OBJECTS, sizeof *s->objects);
    s->spheres = calloc(CAP_OBJECTS, sizeof *s->spheres);
    s->transforms = malloc(CAP_XF * sizeof *s->transforms);
    s->xf_list = malloc(CAP_XF * sizeof *s->xf_list);
    return s;
}

static rtl_object *add_object(struct rtl_scene *s, rtl_object_kind kind, uint32_t shape)
{
    assert_true(s->nobjects < CAP_OBJECTS);
    rtl_object *o = &s->objects[s->nobjects++];
    *o = (rtl_object){kind, 0, shape, 0, s->nxf_list, 0, -1, 0, {0, 0, 0}, {0, 0, 0, 0}, 0, 0};
    return o;
}

/* A mesh (or, loose, a Triangle) of n triangles from tri(first + i, v). */
static uint32_t add_mesh(struct rtl_scene *s, uint32_t first, uint32_t n, int loose, tri_fn tri)
{
    assert_true(s->nstored + n <= CAP_TRIS);
    rtl_mesh *m = &s->meshes[s->nmeshes];
    *m = (rtl_mesh){s->nstored, n, 0, (uint8_t)loose};
    for (uint32_t i = 0; i < n; i++) {
        rtl_vec3 v[3];
        tri(first + i, v);
        rtl_tri_info *ti = &s->tri_info[s->nstored++];
        for (int k = 0; k < 3; k++) {
            s->vertices[s->nvertices] = v[k];
            ti->vi[k] = s->nvertices++;
        }
        ti->mesh = s->nmeshes;
    }
    add_object(s, loose ? RTL_OBJ_TRIANGLE : RTL_OBJ_MESH, s->nmeshes);
    return s->nmeshes++;
}

/* Appends m to the last object's transformation list. */
static void add_transform(struct rtl_scene *s, rtl_mat4 m)
{
    assert_true(s->ntransforms < CAP_XF);
    s->transforms[s->ntransforms] = m;
    s->xf_list[s->nxf_list++] = s->ntransforms++;
    s->objects[s->nobjects - 1].xf_count++;
}

static void add_sphere(struct rtl_scene *s, rtl_vec3 c, float r)
{
    s->spheres[s->nspheres] = (rtl_sphere_geom){c, r};
    add_object(s, RTL_OBJ_SPHERE, s->nspheres++);
}

/* Primitive ids in object order, as the parser numbers them. */
static rtl_geometry *lay_out(struct rtl_scene *s, int flatten)
{
    s->ntris = 0;
    for (uint32_t o = 0; o < s->nobjects; o++)
        if (s->objects[o].kind <= RTL_OBJ_INSTANCE) {
            s->objects[o].first = s->ntris;
            s->ntris += s->meshes[s->objects[o].shape].count;
        }
    assert_true(rtl_scene_smooth_normals(s));
    const rtl_geometry_options opt = {flatten, 0};
    rtl_geometry *g = rtl_geometry_build(s, &opt);
    assert_non_null(g);
    return g;
}

/* A scene of ntris triangles (the first ones in nmeshes meshes, the rest
 * loose) and nspheres spheres, none transformed; tri(i, v) gives vertex v
 * of triangle i. */
static struct rtl_scene *make_scene(uint32_t ntris, uint32_t nmeshes, uint32_t nloose, uint32_t nspheres, tri_fn tri)
{
    struct rtl_scene *s = scene_new();
    uint32_t meshed = ntris - nloose, per = nmeshes ? (meshed + nmeshes - 1) / nmeshes : 0;
    for (uint32_t i = 0; i < meshed; i += per)
        add_mesh(s, i, meshed - i < per ? meshed - i : per, 0, tri);
    for (uint32_t i = meshed; i < ntris; i++)
        add_mesh(s, i, 1, 1, tri);
    for (uint32_t i = 0; i < nspheres; i++)
        add_sphere(s, v3(frand(-4, 4), frand(-4, 4), frand(-4, 4)), frand(0.05f, 0.8f));
    return s;
}

/* A random affine transform: a rotation, a scale of 0.3..2 per axis that
 * may mirror, and a translation. */
static void add_random_transform(struct rtl_scene *s)
{
    add_transform(s, rtl_mat4_rotate(frand(-180, 180), frand(-1, 1), frand(-1, 1), frand(0.1f, 1)));
    float sx = frand(0.3f, 2), sy = frand(0.3f, 2), sz = frand(0.3f, 2);
    add_transform(s, rtl_mat4_scale(frand(0, 1) < 0.25f ? -sx : sx, sy, sz));
    add_transform(s, rtl_mat4_translate(frand(-3, 3), frand(-3, 3), frand(-3, 3)));
}

static void add_instance(struct rtl_scene *s, uint32_t base_object, int reset)
{
    rtl_object *o = add_object(s, RTL_OBJ_INSTANCE, s->objects[base_object].shape);
    o->base = (int32_t)base_object;
    o->reset = (uint8_t)reset;
    add_random_transform(s);
}

static void random_tri(uint32_t i, rtl_vec3 v[3]);

/* nmeshes meshes of per triangles, each transformed and drawn again by
 * ncopies instances (some resetting, some of another instance); loose
 * transformed triangles; spheres under random transforms (ellipsoids) and
 * under uniform scales (spheres again). */
static struct rtl_scene *make_instanced_scene(uint32_t nmeshes, uint32_t per, uint32_t ncopies)
{
    struct rtl_scene *s = scene_new();
    for (uint32_t m = 0; m < nmeshes; m++) {
        add_mesh(s, m * per, per, 0, random_tri);
        add_random_transform(s);
    }
    for (uint32_t i = 0; i < 10; i++) {
        add_mesh(s, 0, 1, 1, random_tri);
        add_random_transform(s);
    }
    for (uint32_t m = 0; m < nmeshes; m++)
        for (uint32_t c = 0; c < ncopies; c++)
            add_instance(s, c % 3 == 2 ? s->nobjects - 1 : m, c % 2);
    for (uint32_t i = 0; i < 12; i++) {
        add_sphere(s, v3(frand(-2, 2), frand(-2, 2), frand(-2, 2)), frand(0.2f, 0.8f));
        if (i % 2) {
            add_random_transform(s);
        } else {
            float k = frand(0.5f, 2);
            add_transform(s, rtl_mat4_scale(k, k, k));
        }
    }
    return s;
}

static void random_tri(uint32_t i, rtl_vec3 v[3])
{
    (void)i;
    rtl_vec3 c = v3(frand(-5, 5), frand(-5, 5), frand(-5, 5));
    for (int k = 0; k < 3; k++)
        v[k] = v3_add(c, v3(frand(-1, 1), frand(-1, 1), frand(-1, 1)));
}

/* A closed-ish sheet of right triangles sharing edges: rays hit exactly on
 * shared edges often, where ties between two triangles decide the hit. */
static void grid_tri(uint32_t i, rtl_vec3 v[3])
{
    uint32_t cell = i / 2, x = cell % 20, y = cell / 20;
    rtl_vec3 a = v3((float)x, (float)y, 0), b = v3(x + 1.0f, (float)y, 0), c = v3(x + 1.0f, y + 1.0f, 0),
             d = v3((float)x, y + 1.0f, 0);
    if (i % 2) {
        v[0] = a, v[1] = b, v[2] = c;
    } else {
        v[0] = a, v[1] = c, v[2] = d;
    }
}

static void same_tri(uint32_t i, rtl_vec3 v[3])
{
    (void)i;
    v[0] = v3(-1, -1, 0), v[1] = v3(1, -1, 0), v[2] = v3(0, 1, 0);
}

static void flat_tri(uint32_t i, rtl_vec3 v[3])
{
    /* All in the plane z = 1: every box has zero extent in z. */
    float x = (float)(i % 10), y = (float)(i / 10);
    v[0] = v3(x, y, 1), v[1] = v3(x + 0.9f, y, 1), v[2] = v3(x, y + 0.9f, 1);
}

static void degenerate_tri(uint32_t i, rtl_vec3 v[3])
{
    random_tri(i, v);
    if (i % 3 == 0) /* zero area: collinear */
        v[2] = v3_add(v[0], v3_scale(v3_sub(v[1], v[0]), 2.0f));
    if (i % 3 == 1) /* a point */
        v[1] = v[2] = v[0];
}

/* ---- the gate --------------------------------------------------------- */

static rtl_ray random_ray(void)
{
    rtl_vec3 o = v3(frand(-8, 8), frand(-8, 8), frand(-8, 8));
    rtl_vec3 target = v3(frand(-5, 5), frand(-5, 5), frand(-5, 5));
    return (rtl_ray){o, v3_sub(target, o), 0};
}

/* Rays aimed at grid vertices and edges from above. */
static rtl_ray grid_ray(void)
{
    float x = (float)(int)frand(0, 20), y = (float)(int)frand(0, 20);
    if (frand(0, 1) < 0.5f)
        x += 0.5f; /* on an edge */
    return (rtl_ray){v3(x + frand(-0.3f, 0.3f), y, 5), v3(frand(-0.3f, 0.3f) * 0, 0, -1), 0};
}

/* A random ray at a random time of the exposure. */
static rtl_ray timed_ray(void)
{
    rtl_ray r = random_ray();
    r.time = frand(0, 1);
    return r;
}

static const rtl_build_options opt_longest = {.split_axis = RTL_AXIS_LONGEST, .sah_bins = 16};
static const rtl_build_options opt_random = {.split_axis = RTL_AXIS_RANDOM, .sah_bins = 16};

/* ---- naive's answers ---------------------------------------------------
 * A gate's rays and naive's answers on them, worked out once for every
 * structure and variant checked on them: naive's queries, made again for
 * each, were 87 % of this file's time (perf). */

/* Packets: the last 16 rays as they came (incoherent) and a ray's
 * coherent neighbours, every PACKET_EVERY rays; a structure without
 * packet queries (one ray at a time, accel.c) takes the incoherent ones
 * every SPARSE_EVERY rays only. */
enum { PACKET_EVERY = 2 * RTL_RAYS_MAX, SPARSE_EVERY = 16 * RTL_RAYS_MAX };

typedef struct gate_ray {
    rtl_ray r;
    float tmax;
    int found[2], any[2]; /* [watertight] */
    rtl_hit want[2];
} gate_ray;

typedef struct gate_packet {
    rtl_ray rays[RTL_RAYS_MAX];
    rtl_query q;
    unsigned active, found, any;
    rtl_hit want[RTL_RAYS_MAX];
    int at;       /* the ray it came with */
    int coherent; /* 16 rays about one, else 16 as they came */
} gate_packet;

typedef struct gate_rays {
    int n, npackets, cull, hits;
    gate_ray *rays;
    gate_packet *packets;
} gate_rays;

/* The query of a gate's ray, without or with the watertight test. */
static rtl_query gate_query(const rtl_ray *r, float tmax, int cull, int wt)
{
    rtl_query q = {.tmin = 0.0f, .tmax = tmax, .cull = cull, .watertight = wt};
    if (wt)
        q.shear = rtl_tri_shear_make(r);
    return q;
}

/* 16 rays about r, as a pixel block's camera rays or a tile's shadow rays
 * are: nearby origins, nearby directions (signs mostly shared), and, for
 * a ray with a time, times of their own. */
static void coherent_packet(const rtl_ray *r, rtl_ray *out)
{
    float spread = frand(0, 1) < 0.5f ? 0.0f : 0.3f, len = v3_len(r->d);
    for (int j = 0; j < RTL_RAYS_MAX; j++) {
        out[j] = *r;
        out[j].o = v3_add(r->o, v3(frand(-spread, spread), frand(-spread, spread), frand(-spread, spread)));
        out[j].d = v3_add(r->d, v3_scale(v3(frand(-1, 1), frand(-1, 1), frand(-1, 1)), 0.05f * len));
        if (r->time != 0.0f)
            out[j].time = frand(0, 1);
    }
}

/* A packet of rays sharing q, a random subset of them active, with
 * naive's answers a ray at a time. */
static void packet_answers(const rtl_accel *naive, const rtl_ray *rays, const rtl_query *q, int at, int coherent,
                           gate_packet *p)
{
    memcpy(p->rays, rays, sizeof p->rays);
    p->q = *q, p->at = at, p->coherent = coherent;
    p->active = (unsigned)(frand(0, 1) * 65536.0f) | (frand(0, 1) < 0.5f ? 0xffffu : 1u);
    p->active &= (1u << RTL_RAYS_MAX) - 1;
    p->found = p->any = 0;
    for (int j = 0; j < RTL_RAYS_MAX; j++)
        if (p->active >> j & 1) {
            p->found |= (unsigned)rtl_accel_closest(naive, &rays[j], q, &p->want[j]) << j;
            p->any |= (unsigned)rtl_accel_any(naive, &rays[j], q) << j;
        }
}

/* nrays rays of `ray` (any tmax, or a random one), the packets made of
 * them, and naive's answers on both. */
static gate_rays gate_rays_make(const rtl_accel *naive, int nrays, rtl_ray (*ray)(void), int cull)
{
    gate_rays g = {nrays, 0, cull, 0, calloc((size_t)nrays + 1, sizeof(gate_ray)),
                   calloc((size_t)(2 * (nrays / PACKET_EVERY + 1)), sizeof(gate_packet))};
    assert_true(g.rays && g.packets);
    rtl_ray last[RTL_RAYS_MAX];
    for (int i = 0; i < nrays; i++) {
        gate_ray *x = &g.rays[i];
        x->r = ray();
        x->tmax = frand(0, 1) < 0.5f ? INFINITY : frand(0.1f, 20.0f);
        for (int wt = 0; wt < 2; wt++) {
            rtl_query q = gate_query(&x->r, x->tmax, cull, wt);
            x->found[wt] = rtl_accel_closest(naive, &x->r, &q, &x->want[wt]);
            x->any[wt] = rtl_accel_any(naive, &x->r, &q);
        }
        g.hits += x->found[0];
        last[i % RTL_RAYS_MAX] = x->r;
        rtl_query q = gate_query(&x->r, x->tmax, cull, 0);
        if (i % PACKET_EVERY == RTL_RAYS_MAX - 1)
            packet_answers(naive, last, &q, i, 0, &g.packets[g.npackets++]);
        if (i % PACKET_EVERY == 0) {
            rtl_ray near[RTL_RAYS_MAX];
            coherent_packet(&x->r, near);
            packet_answers(naive, near, &q, i, 1, &g.packets[g.npackets++]);
        }
    }
    return g;
}

static void gate_rays_free(gate_rays *g)
{
    free(g->rays);
    free(g->packets);
}

/* The structure's packet queries on p against naive's answers. */
static void gate_packet_check(const rtl_accel *acc, const gate_packet *p, const char *label)
{
    rtl_hit got[RTL_RAYS_MAX];
    unsigned found = rtl_accel_closest_n(acc, p->rays, p->active, &p->q, got);
    unsigned any = rtl_accel_any_n(acc, p->rays, p->active, &p->q);
    if ((found | any) & ~p->active)
        fail_msg("%s packet at ray %d: a ray outside the packet answered", label, p->at);
    for (int j = 0; j < RTL_RAYS_MAX; j++) {
        if (!(p->active >> j & 1))
            continue;
        const rtl_hit *want = &p->want[j];
        int w = p->found >> j & 1, h = found >> j & 1;
        if (w != h || (w && (want->prim != got[j].prim || want->t != got[j].t || want->inst != got[j].inst)))
            fail_msg("%s packet at ray %d, lane %d: naive %s prim %u t %.9g, got %s prim %u t %.9g", label, p->at, j,
                     w ? "hit" : "miss", want->prim, want->t, h ? "hit" : "miss", got[j].prim, got[j].t);
        if ((p->any >> j & 1) != (any >> j & 1))
            fail_msg("%s packet at ray %d, lane %d: any-hit differs from naive", label, p->at, j);
    }
}

/* Checks one accelerator against naive's answers on a gate's rays, each
 * with both triangle tests (every structure must match naive with
 * either), and on its packets; returns how many rays hit anything. */
static int gate_built(const rtl_accel *acc, const gate_rays *g, const gate_variant *v)
{
    for (int i = 0; i < g->n; i++) {
        const gate_ray *x = &g->rays[i];
        for (int wt = 0; wt < 2; wt++) {
            rtl_query q = gate_query(&x->r, x->tmax, g->cull, wt);
            rtl_hit got = {0, 0, 0, RTL_NO_PRIM, RTL_NO_INST};
            const rtl_hit *want = &x->want[wt];
            int w = x->found[wt], h = rtl_accel_closest(acc, &x->r, &q, &got);
            if (w != h || (w && (want->prim != got.prim || want->t != got.t)))
                fail_msg("%s%s ray %d: naive %s prim %u t %.9g, got %s prim %u t %.9g", v->label,
                         wt ? " watertight" : "", i, w ? "hit" : "miss", want->prim, want->t, h ? "hit" : "miss",
                         got.prim, got.t);
            if (x->any[wt] != rtl_accel_any(acc, &x->r, &q))
                fail_msg("%s%s ray %d: any-hit differs from naive", v->label, wt ? " watertight" : "", i);
        }
    }
    for (int k = 0; k < g->npackets; k++) {
        const gate_packet *p = &g->packets[k];
        if (acc->q.closest_n || (!p->coherent && p->at % SPARSE_EVERY == RTL_RAYS_MAX - 1))
            gate_packet_check(acc, p, v->label);
    }
    return g->hits;
}

/* gate_built on one accelerator of naive's answers made here. */
static int gate_with_naive(const rtl_accel *naive, const rtl_accel *acc, const gate_variant *v, int nrays,
                           rtl_ray (*ray)(void), int cull)
{
    gate_rays g = gate_rays_make(naive, nrays, ray, cull);
    int hits = gate_built(acc, &g, v);
    gate_rays_free(&g);
    return hits;
}

/* Checks every registered accelerator but naive (and the auto policy),
 * under every variant of its options, against naive on the same nrays
 * rays; returns how many of them hit anything. */
static int gate(const rtl_geometry *g, int nrays, rtl_ray (*ray)(void), int cull, const rtl_build_options *opt)
{
    rtl_accel *naive = rtl_accel_build(rtl_accel_find("naive"), g, opt);
    assert_non_null(naive);
    gate_rays answers = gate_rays_make(naive, nrays, ray, cull);
    rtl_accel_release(naive);
    for (int a = 0; a < rtl_accel_type_count(); a++) {
        const rtl_accel_type *t = rtl_accel_type_at(a);
        if (!strcmp(t->name, "naive") || t->choose || !strcmp(t->name, "embree"))
            continue;
        gate_variant v[GATE_MAX_VARIANTS];
        for (int k = 0, n = gate_variants(t, *opt, v); k < n; k++) {
            rtl_accel *acc = rtl_accel_build(t, g, &v[k].opt);
            if (!acc)
                fail_msg("%s: %s", v[k].label, rtl_get_error_message());
            gate_built(acc, &answers, &v[k]);
            rtl_accel_release(acc);
        }
    }
    int hits = answers.hits;
    gate_rays_free(&answers);
    return hits;
}

/* The gate on s as rtl_geometry_build lays it out. */
static int gate_scene(struct rtl_scene *s, int nrays, rtl_ray (*ray)(void), int cull, const rtl_build_options *opt)
{
    rtl_geometry *g = lay_out(s, 0);
    int hits = gate(g, nrays, ray, cull, opt);
    rtl_geometry_free(g);
    return hits;
}

static void every_accelerator_matches_naive_on_random_soups(void **state)
{
    (void)state;
    for (uint64_t seed = 1; seed <= 4; seed++) {
        rng_state = seed;
        struct rtl_scene *s = make_scene(600, 5, 40, 30, random_tri);
        assert_true(gate_scene(s, 4000, random_ray, 0, &opt_longest) > 500);
        rtl_scene_destroy(s);
    }
}

/* A ray from among the spheres of a_leaf_s_spheres_hit_together_as_alone,
 * often inside one or two of them (their far root). */
static rtl_ray inner_ray(void)
{
    rtl_vec3 o = v3(frand(-1, 1), frand(-1, 1), frand(-1, 1));
    return (rtl_ray){o, v3(frand(-1, 1), frand(-1, 1), frand(-1, 1)), 0};
}

/* bvh-wide tests a leaf's spheres without a transform together, up to
 * four in one SIMD pass: two to six overlapping and nested spheres, few
 * and close enough that leaves hold runs of them for the batches of 2, 3
 * and 4 (the test fails with the fourth lane loading the third sphere),
 * rays from outside and from inside them, hit as naive hits them one at
 * a time. */
static void a_leaf_s_spheres_hit_together_as_alone(void **state)
{
    (void)state;
    for (uint32_t n = 2; n <= 6; n++) {
        rng_state = 40 + n;
        struct rtl_scene *s = make_scene(0, 0, 0, 0, random_tri);
        for (uint32_t i = 0; i < n; i++)
            add_sphere(s, v3(frand(-1, 1), frand(-1, 1), frand(-1, 1)), frand(0.3f, 1.5f));
        assert_true(gate_scene(s, 1000, random_ray, 0, &opt_longest) > 50);
        assert_true(gate_scene(s, 600, inner_ray, 0, &opt_longest) > 300);
        rtl_scene_destroy(s);
    }
}

static void random_split_axis_matches_naive(void **state)
{
    (void)state;
    rng_state = 99;
    struct rtl_scene *s = make_scene(500, 3, 20, 10, random_tri);
    gate_scene(s, 3000, random_ray, 0, &opt_random);
    rtl_scene_destroy(s);
}

static void culling_matches_naive_with_culling(void **state)
{
    (void)state;
    rng_state = 7;
    struct rtl_scene *s = make_scene(500, 4, 20, 10, random_tri);
    gate_scene(s, 3000, random_ray, 1, &opt_longest);
    rtl_scene_destroy(s);
}

static void ties_on_shared_edges_resolve_like_naive(void **state)
{
    (void)state;
    rng_state = 3;
    struct rtl_scene *s = make_scene(800, 4, 0, 0, grid_tri);
    assert_true(gate_scene(s, 4000, grid_ray, 0, &opt_longest) > 3000);
    rtl_scene_destroy(s);
}

static void builder_handles_all_centroids_equal(void **state)
{
    (void)state;
    rng_state = 11;
    struct rtl_scene *s = make_scene(200, 1, 50, 0, same_tri);
    gate_scene(s, 1000, random_ray, 0, &opt_longest);
    rtl_scene_destroy(s);
}

static void builder_handles_zero_extent_boxes(void **state)
{
    (void)state;
    rng_state = 12;
    struct rtl_scene *s = make_scene(100, 2, 10, 0, flat_tri);
    gate_scene(s, 2000, random_ray, 0, &opt_longest);
    rtl_scene_destroy(s);
}

static void builder_handles_degenerate_triangles(void **state)
{
    (void)state;
    rng_state = 13;
    struct rtl_scene *s = make_scene(300, 3, 30, 0, degenerate_tri);
    gate_scene(s, 2000, random_ray, 0, &opt_longest);
    rtl_scene_destroy(s);
}

static void builder_handles_one_triangle(void **state)
{
    (void)state;
    rng_state = 14;
    struct rtl_scene *s = make_scene(1, 0, 1, 0, random_tri);
    gate_scene(s, 2000, random_ray, 0, &opt_longest);
    rtl_scene_destroy(s);
}

static void builder_handles_one_triangle_meshes(void **state)
{
    (void)state;
    rng_state = 15;
    struct rtl_scene *s = make_scene(20, 20, 0, 3, random_tri);
    gate_scene(s, 2000, random_ray, 0, &opt_longest);
    rtl_scene_destroy(s);
}

static void empty_scene_is_never_hit(void **state)
{
    (void)state;
    rng_state = 16;
    struct rtl_scene *s = make_scene(0, 0, 0, 0, random_tri);
    assert_int_equal(gate_scene(s, 100, random_ray, 0, &opt_longest), 0);
    rtl_scene_destroy(s);
}

static void every_accelerator_matches_naive_through_transformed_instances(void **state)
{
    (void)state;
    for (uint64_t seed = 41; seed <= 43; seed++) {
        rng_state = seed;
        struct rtl_scene *s = make_instanced_scene(4, 60, 5);
        rtl_geometry *g = lay_out(s, 0);
        assert_true(g->nxforms > 20 && g->nstored < g->ntris);
        assert_true(gate(g, 3000, random_ray, 0, &opt_longest) > 500);
        rtl_geometry_free(g);
        rtl_scene_destroy(s);
    }
}

static void culling_through_instances_matches_naive(void **state)
{
    (void)state;
    rng_state = 44;
    struct rtl_scene *s = make_instanced_scene(3, 50, 4);
    rtl_geometry *g = lay_out(s, 0);
    gate(g, 3000, random_ray, 1, &opt_longest);
    rtl_geometry_free(g);
    rtl_scene_destroy(s);
}

static void flattened_instances_agree_with_shared_ones(void **state)
{
    (void)state;
    rng_state = 45;
    struct rtl_scene *s = make_instanced_scene(4, 60, 5);
    rtl_geometry *shared = lay_out(s, 0), *flat = lay_out(s, 1);
    assert_int_equal(flat->nxforms, 12 / 2); /* only the ellipsoids keep a transform */
    rtl_accel *a = rtl_accel_build(rtl_accel_find("bvh-sah"), shared, &opt_longest);
    rtl_accel *b = rtl_accel_build(rtl_accel_find("bvh-sah"), flat, &opt_longest);
    int hits = 0, differ = 0;
    for (int i = 0; i < 4000; i++) {
        rtl_ray r = random_ray();
        rtl_query q = {.tmin = 0.0f, .tmax = INFINITY};
        rtl_hit x, y;
        int hx = rtl_accel_closest(a, &r, &q, &x), hy = rtl_accel_closest(b, &r, &q, &y);
        hits += hx;
        /* The same primitive id in both layouts, t to within rounding:
         * baking changes the arithmetic, not the answer. */
        differ += hx != hy || (hx && (x.prim != y.prim || fabsf(x.t - y.t) > 1e-4f * x.t));
    }
    assert_true(hits > 1000);
    assert_true(differ <= 4000 / 500);
    rtl_accel_release(a);
    rtl_accel_release(b);
    rtl_geometry_free(shared);
    rtl_geometry_free(flat);
    rtl_scene_destroy(s);
}

/* Gives every third object of s (meshes, loose triangles, instances and
 * spheres alike) a random MotionBlur. */
static void set_moving(struct rtl_scene *s)
{
    for (uint32_t o = 0; o < s->nobjects; o += 3)
        s->objects[o].motion = v3(frand(-2, 2), frand(-2, 2), frand(-2, 2));
}

static void every_accelerator_matches_naive_with_moving_objects(void **state)
{
    (void)state;
    for (int flatten = 0; flatten < 2; flatten++) {
        rng_state = 51 + (uint64_t)flatten;
        struct rtl_scene *s = make_instanced_scene(4, 50, 4);
        set_moving(s);
        rtl_geometry *g = lay_out(s, flatten);
        assert_true(rtl_geometry_moving(g));
        assert_true(gate(g, 1500, timed_ray, 0, &opt_longest) > 250);
        rtl_geometry_free(g);
        rtl_scene_destroy(s);
    }
}

static void every_accelerator_matches_naive_with_moving_objects_lerped(void **state)
{
    (void)state;
    rng_state = 55;
    struct rtl_scene *s = make_scene(400, 4, 20, 20, random_tri);
    set_moving(s);
    rtl_geometry *g = lay_out(s, 0);
    rtl_build_options opt = opt_longest;
    opt.motion = RTL_MOTION_LERP;
    assert_true(gate(g, 1500, timed_ray, 1, &opt) > 250);
    rtl_geometry_free(g);
    rtl_scene_destroy(s);
}

/* A moving sphere stands at its place plus time x motion: a ray down the
 * z axis meets a sphere moved from x = -1 to x = 1 only mid-exposure. */
/* ---- a sequence's next frame (rtl_reuse) ------------------------------- */

/* Moves every corner of scene mesh m's triangles by up to d (the count kept). */
static void jitter_mesh(struct rtl_scene *s, uint32_t m, float d)
{
    const rtl_mesh *sm = &s->meshes[m];
    for (uint32_t t = sm->first; t < sm->first + sm->count; t++)
        for (int k = 0; k < 3; k++) {
            rtl_vec3 *v = &s->vertices[s->tri_info[t].vi[k]];
            *v = v3_add(*v, v3(frand(-d, d), frand(-d, d), frand(-d, d)));
        }
}

/* type over g as a sequence's frame after prev (NULL: the first). */
static rtl_accel *next_frame(const rtl_accel_type *t, const rtl_geometry *g, rtl_accel *prev, rtl_rebuild policy,
                             double limit, rtl_reuse *r)
{
    *r = (rtl_reuse){prev, policy, limit, .sequence = 1};
    rtl_build_options opt = opt_longest;
    opt.reuse = r;
    rtl_accel *a = rtl_accel_build(t, g, &opt);
    if (!a)
        fail_msg("%s: %s", t->name, rtl_get_error_message());
    return a;
}

static void refitted_trees_find_what_naive_finds(void **state)
{
    (void)state;
    for (int i = 0; i < rtl_accel_type_count(); i++) {
        const rtl_accel_type *t = rtl_accel_type_at(i);
        if (!(t->uses & RTL_REUSES_TREES))
            continue;
        rng_state = 71;
        struct rtl_scene *s = make_scene(600, 5, 40, 30, random_tri);
        rtl_geometry *g1 = lay_out(s, 0);
        rtl_reuse r1, r2;
        rtl_accel *a1 = next_frame(t, g1, NULL, RTL_REBUILD_REFIT, 1e9, &r1);
        assert_int_equal(r1.rebuilt, 5);
        jitter_mesh(s, 1, 0.3f);
        jitter_mesh(s, 3, 0.3f);
        rtl_geometry *g2 = lay_out(s, 0);
        rtl_accel *a2 = next_frame(t, g2, a1, RTL_REBUILD_REFIT, 1e9, &r2);
        rtl_accel_release(a1);
        rtl_geometry_free(g1);
        assert_int_equal(r2.kept, 3);
        assert_int_equal(r2.refitted, t->no_refit ? 0 : 2);
        assert_int_equal(r2.rebuilt, t->no_refit ? 2 : 0);
        gate_variant v = {opt_longest, ""};
        snprintf(v.label, sizeof v.label, "%s refitted", t->name);
        rtl_accel *naive = rtl_accel_build(rtl_accel_find("naive"), g2, &opt_longest);
        assert_true(gate_with_naive(naive, a2, &v, 3000, random_ray, 0) > 300);
        rtl_accel_release(naive);
        rtl_accel_release(a2);
        rtl_geometry_free(g2);
        rtl_scene_destroy(s);
    }
}

static void a_kept_tree_is_the_tree_a_fresh_build_makes(void **state)
{
    (void)state;
    rng_state = 72;
    const rtl_accel_type *t = rtl_accel_find("bvh-sah");
    struct rtl_scene *s = make_scene(600, 5, 40, 30, random_tri);
    rtl_geometry *g1 = lay_out(s, 0);
    rtl_reuse r1, r2, r3;
    rtl_accel *a1 = next_frame(t, g1, NULL, RTL_REBUILD_CHANGED, 1e9, &r1);
    jitter_mesh(s, 0, 0.3f);
    rtl_geometry *g2 = lay_out(s, 0);
    rtl_accel *kept = next_frame(t, g2, a1, RTL_REBUILD_CHANGED, 1e9, &r2);
    rtl_accel *fresh = next_frame(t, g2, NULL, RTL_REBUILD_CHANGED, 1e9, &r3);
    assert_int_equal(r2.kept, 4);
    assert_int_equal(r2.rebuilt, 1);
    assert_int_equal(r2.refitted, 0);
    rtl_accel_stats a, b;
    t->stats(kept->impl, g2, &a);
    t->stats(fresh->impl, g2, &b);
    assert_true(a.sah_cost == b.sah_cost && a.nodes == b.nodes && a.bytes == b.bytes);
    rtl_accel_release(a1), rtl_accel_release(kept), rtl_accel_release(fresh);
    rtl_geometry_free(g1), rtl_geometry_free(g2);
    rtl_scene_destroy(s);
}

/* Scattered triangles make a refitted tree's boxes overlap: its cost
 * grows far past the fresh one's. */
static void a_refit_past_the_limit_is_rebuilt(void **state)
{
    (void)state;
    const rtl_accel_type *t = rtl_accel_find("bvh-sah");
    for (int loose = 0; loose < 2; loose++) {
        rng_state = 73;
        struct rtl_scene *s = make_scene(600, 5, 40, 30, random_tri);
        rtl_geometry *g1 = lay_out(s, 0);
        rtl_reuse r1, r2;
        rtl_accel *a1 = next_frame(t, g1, NULL, RTL_REBUILD_REFIT, 1.5, &r1);
        jitter_mesh(s, 2, loose ? 0.001f : 6.0f);
        rtl_geometry *g2 = lay_out(s, 0);
        rtl_accel *a2 = next_frame(t, g2, a1, RTL_REBUILD_REFIT, 1.5, &r2);
        assert_int_equal(r2.refitted, loose ? 1 : 0);
        assert_int_equal(r2.rebuilt, loose ? 0 : 1);
        rtl_accel_release(a1), rtl_accel_release(a2);
        rtl_geometry_free(g1), rtl_geometry_free(g2);
        rtl_scene_destroy(s);
    }
}

static void an_instance_that_only_moved_keeps_its_mesh_tree(void **state)
{
    (void)state;
    rng_state = 74;
    struct rtl_scene *s = make_instanced_scene(4, 60, 5);
    rtl_geometry *g1 = lay_out(s, 0);
    rtl_reuse r1, r2;
    const rtl_accel_type *t = rtl_accel_find("bvh-sah");
    rtl_accel *a1 = next_frame(t, g1, NULL, RTL_REBUILD_CHANGED, 1e9, &r1);
    const rtl_object *inst = &s->objects[s->nobjects - 13]; /* an instance: 12 spheres follow */
    assert_int_equal(inst->kind, RTL_OBJ_INSTANCE);
    s->transforms[s->xf_list[inst->xf_first + inst->xf_count - 1]] = rtl_mat4_translate(0.5f, -1, 2);
    rtl_geometry *g2 = lay_out(s, 0);
    rtl_accel *a2 = next_frame(t, g2, a1, RTL_REBUILD_CHANGED, 1e9, &r2);
    assert_true(r1.rebuilt >= 4);
    assert_int_equal(r2.kept, r1.rebuilt);
    assert_int_equal(r2.rebuilt, 0);
    rtl_accel_release(a1);
    rtl_geometry_free(g1);
    gate_variant v = {opt_longest, "bvh-sah moved instance"};
    rtl_accel *naive = rtl_accel_build(rtl_accel_find("naive"), g2, &opt_longest);
    assert_true(gate_with_naive(naive, a2, &v, 2000, random_ray, 0) > 200);
    rtl_accel_release(naive), rtl_accel_release(a2);
    rtl_geometry_free(g2);
    rtl_scene_destroy(s);
}

static void a_structure_without_mesh_trees_is_built_whole(void **state)
{
    (void)state;
    rng_state = 75;
    struct rtl_scene *s = make_scene(300, 3, 0, 0, random_tri);
    rtl_geometry *g = lay_out(s, 0);
    rtl_reuse r;
    rtl_accel *a = next_frame(rtl_accel_find("grid"), g, NULL, RTL_REBUILD_REFIT, 1.5, &r);
    assert_true(r.whole);
    assert_non_null(strstr(a->note, "built whole"));
    rtl_accel *b = next_frame(rtl_accel_find("bvh-sbvh"), g, NULL, RTL_REBUILD_REFIT, 1.5, &r);
    assert_false(r.whole);
    assert_non_null(strstr(b->note, "cannot refit"));
    rtl_accel_release(a), rtl_accel_release(b);
    rtl_geometry_free(g);
    rtl_scene_destroy(s);
}

static void a_moving_sphere_stands_where_its_time_puts_it(void **state)
{
    (void)state;
    struct rtl_scene *s = scene_new();
    add_sphere(s, v3(-1, 0, 0), 0.25f);
    s->objects[0].motion = v3(2, 0, 0);
    rtl_geometry *g = lay_out(s, 0);
    for (int a = 0; a < rtl_accel_type_count(); a++) {
        const rtl_accel_type *t = rtl_accel_type_at(a);
        if (t->choose)
            continue;
        rtl_accel *acc = rtl_accel_build(t, g, &opt_longest);
        assert_non_null(acc);
        rtl_query q = {.tmin = 0.0f, .tmax = INFINITY};
        rtl_hit h;
        for (int k = 0; k <= 4; k++) {
            rtl_ray r = {v3(0, 0, 5), v3(0, 0, -1), 0.25f * (float)k};
            int hit = rtl_accel_closest(acc, &r, &q, &h);
            if (hit != (k == 2))
                fail_msg("%s: time %g %s", t->name, r.time, hit ? "hit" : "missed");
        }
        rtl_accel_release(acc);
    }
    rtl_geometry_free(g);
    rtl_scene_destroy(s);
}

/* Embree has its own (watertight) triangle test, so it is held to
 * agreement with naive on nearly every ray, not to the last bit. */
static void embree_agrees_with_naive(void **state)
{
    (void)state;
    const rtl_accel_type *t = NULL;
    for (int a = 0; a < rtl_accel_type_count(); a++)
        if (!strcmp(rtl_accel_type_at(a)->name, "embree"))
            t = rtl_accel_type_at(a);
    if (!t)
        skip(); /* built without Embree */
    rng_state = 31;
    struct rtl_scene *s = make_scene(2000, 4, 50, 20, random_tri);
    set_moving(s); /* through Embree's own motion blur */
    rtl_geometry *g = lay_out(s, 0);
    rtl_accel *naive = rtl_accel_build(rtl_accel_find("naive"), g, &opt_longest), *e = rtl_accel_build(t, g, &opt_longest);
    assert_non_null(e);
    int bad = 0, hits = 0, n = 5000;
    for (int i = 0; i < n; i++) {
        rtl_ray r = timed_ray();
        int cull = i % 2;
        rtl_query q = {.tmin = 0.0f, .tmax = INFINITY, .cull = cull};
        rtl_hit w, h;
        int hw = rtl_accel_closest(naive, &r, &q, &w), hg = rtl_accel_closest(e, &r, &q, &h);
        bad += hw != hg || (hw && (w.prim != h.prim || fabsf(w.t - h.t) > 1e-6f * w.t));
        bad += rtl_accel_any(naive, &r, &q) != rtl_accel_any(e, &r, &q);
        hits += hw;
    }
    assert_true(hits > 1000);
    assert_true(bad <= n / 1000);
    rtl_accel_release(e);
    rtl_accel_release(naive);
    rtl_geometry_free(g);
    rtl_scene_destroy(s);
}

/* ---- the structure itself -------------------------------------------- */

static void bvh_leaves_cover_every_item_once(void **state)
{
    (void)state;
    rng_state = 21;
    enum { N = 5000 };
    rtl_aabb *boxes = malloc(N * sizeof *boxes);
    for (int i = 0; i < N; i++) {
        rtl_vec3 c = v3(frand(-10, 10), frand(-10, 10), frand(-10, 10));
        boxes[i] = (rtl_aabb){v3_sub(c, v3(0.1f, 0.1f, 0.1f)), v3_add(c, v3(0.1f, 0.1f, 0.1f))};
    }
    const rtl_split_method methods[] = {RTL_SPLIT_MEDIAN, RTL_SPLIT_SAH, RTL_SPLIT_MORTON};
    for (int m = 0; m < 3; m++) {
        rtl_bvh_params p = {.method = methods[m], .axis = RTL_AXIS_LONGEST, .bins = 16, .max_leaf = m == 1 ? 16 : 4,
                            .seed = 1};
        rtl_bvh bvh;
        assert_true(rtl_bvh_build(&bvh, boxes, N, &p));
        char *seen = calloc(N, 1);
        uint32_t leaves = 0;
        for (uint32_t i = 0; i < bvh.nnodes; i++) {
            const rtl_bvh_node *n = &bvh.nodes[i];
            if (!n->count)
                continue;
            leaves++;
            assert_true(n->count <= (uint32_t)p.max_leaf);
            for (uint32_t k = n->left_or_first; k < n->left_or_first + n->count; k++) {
                uint32_t it = bvh.items[k];
                assert_false(seen[it]);
                seen[it] = 1;
                /* A leaf's box holds its items' boxes. */
                assert_true(boxes[it].lo.x >= n->lo[0] && boxes[it].hi.z <= n->hi[2]);
            }
        }
        assert_int_equal(bvh.nnodes, 2 * leaves - 1);
        assert_true(bvh.depth <= RTL_BVH_MAX_DEPTH);
        for (int i = 0; i < N; i++)
            assert_true(seen[i]);
        free(seen);
        rtl_bvh_free(&bvh);
    }
    free(boxes);
}

static rtl_aabb random_box(float size)
{
    rtl_vec3 c = v3(frand(-10, 10), frand(-10, 10), frand(-10, 10));
    rtl_vec3 h = v3(frand(0.01f, size), frand(0.01f, size), frand(0.01f, size));
    return (rtl_aabb){v3_sub(c, h), v3_add(c, h)};
}

static uint32_t subtree_items(const rtl_bvh *bvh, uint32_t i)
{
    const rtl_bvh_node *n = &bvh->nodes[i];
    return n->count ? n->count : subtree_items(bvh, n->left_or_first) + subtree_items(bvh, n->left_or_first + 1);
}

/* Two items, with the leaf cost of a block of 4 at 2 (bvh-wide's) or one
 * at 1 a piece (bvh-sah's): split when 1 + (A0 c1 + A1 c1) / A is below
 * the cost c2 of both in one leaf, the lower centroid on the first axis
 * where they differ going left. */
static void sah_splits_a_pair_when_its_cost_says_so(void **state)
{
    (void)state;
    rng_state = 41;
    int splits = 0, leaves = 0;
    for (int trial = 0; trial < 2000; trial++) {
        int blocks = trial % 2;
        rtl_aabb boxes[2] = {random_box(trial % 3 ? 2.0f : 12.0f), random_box(2.0f)};
        if (trial % 7 == 0) /* centroids equal on x: y decides */
            boxes[1].lo.x = boxes[0].lo.x, boxes[1].hi.x = boxes[0].hi.x;
        rtl_bvh_params p = {.method = RTL_SPLIT_SAH, .bins = 16, .max_leaf = 8, .block = blocks ? 4 : 0,
                            .block_cost = 2.0f, .threads = 1};
        double c1 = blocks ? 2.0 : 1.0, c2 = 2.0; /* both in one block, or two at 1 */
        double a = rtl_aabb_half_area(rtl_aabb_union(boxes[0], boxes[1]));
        double cost = 1.0 + (rtl_aabb_half_area(boxes[0]) * c1 + rtl_aabb_half_area(boxes[1]) * c1) / a;
        if (fabs(cost - c2) < 1e-4)
            continue; /* too near to call in doubles */
        rtl_bvh bvh;
        assert_true(rtl_bvh_build(&bvh, boxes, 2, &p));
        if (cost >= c2) {
            assert_int_equal(bvh.nnodes, 1);
            leaves++;
        } else {
            assert_int_equal(bvh.nnodes, 3);
            int axis = boxes[0].lo.x + boxes[0].hi.x != boxes[1].lo.x + boxes[1].hi.x ? 0 : 1;
            float c0 = axis ? boxes[0].lo.y + boxes[0].hi.y : boxes[0].lo.x + boxes[0].hi.x;
            float c1v = axis ? boxes[1].lo.y + boxes[1].hi.y : boxes[1].lo.x + boxes[1].hi.x;
            uint32_t lower = c1v < c0;
            assert_int_equal(bvh.items[bvh.nodes[1].left_or_first], lower);
            assert_true(bvh.nodes[1].lo[0] == boxes[lower].lo.x && bvh.nodes[1].hi[2] == boxes[lower].hi.z);
            splits++;
        }
        rtl_bvh_free(&bvh);
    }
    assert_true(splits > 300 && leaves > 300);
}

/* The SAH cost of a leaf of n items: n at 1, or blocks of `block` at
 * block_cost (bvh-wide's packets). */
static float leaf_cost(uint32_t n, int block, float block_cost)
{
    return block ? (float)((n + (uint32_t)block - 1) / (uint32_t)block) * block_cost : (float)n;
}

/* The root's split as binned SAH defines it, worked out plainly: 16 bins
 * (fewer for fewer items) over the doubled centroids' box on each axis (on
 * the longest alone above 4096 items), every plane priced 1 + (AL cL + AR
 * cR) / A, the first cheapest taken. cost INFINITY: no plane. */
typedef struct plain_split {
    float cost;
    uint32_t left;
    rtl_aabb box;
} plain_split;

static plain_split plain_binned_split(const rtl_aabb *boxes, uint32_t n, int block, float block_cost)
{
    float clo[3] = {INFINITY, INFINITY, INFINITY}, chi[3] = {-INFINITY, -INFINITY, -INFINITY};
    rtl_aabb all = rtl_aabb_empty();
    for (uint32_t i = 0; i < n; i++) {
        const float c[3] = {boxes[i].lo.x + boxes[i].hi.x, boxes[i].lo.y + boxes[i].hi.y,
                            boxes[i].lo.z + boxes[i].hi.z};
        for (int a = 0; a < 3; a++)
            clo[a] = fminf(clo[a], c[a]), chi[a] = fmaxf(chi[a], c[a]);
        all = rtl_aabb_union(all, boxes[i]);
    }
    int nb = n < 16 ? (int)n : 16, longest = 0;
    for (int a = 1; a < 3; a++)
        longest = chi[a] - clo[a] > chi[longest] - clo[longest] ? a : longest;
    float parent = rtl_aabb_half_area(all);
    plain_split best = {INFINITY, 0, rtl_aabb_empty()};
    for (int a = 0; a < 3; a++) {
        if ((n > 4096 && a != longest) || !(chi[a] > clo[a]))
            continue;
        float scale = (float)nb / (chi[a] - clo[a]);
        rtl_aabb bin[16];
        uint32_t cnt[16] = {0};
        for (int k = 0; k < nb; k++)
            bin[k] = rtl_aabb_empty();
        for (uint32_t i = 0; i < n; i++) {
            const float c = a == 0 ? boxes[i].lo.x + boxes[i].hi.x
                            : a == 1 ? boxes[i].lo.y + boxes[i].hi.y : boxes[i].lo.z + boxes[i].hi.z;
            float x = fminf(fmaxf((c - clo[a]) * scale, 0.0f), (float)(nb - 1));
            int k = (int)x;
            bin[k] = rtl_aabb_union(bin[k], boxes[i]), cnt[k]++;
        }
        for (int plane = 1; plane < nb; plane++) {
            rtl_aabb l = rtl_aabb_empty(), r = rtl_aabb_empty();
            uint32_t nl = 0, nr = 0;
            for (int k = 0; k < nb; k++) {
                if (k < plane)
                    l = rtl_aabb_union(l, bin[k]), nl += cnt[k];
                else
                    r = rtl_aabb_union(r, bin[k]), nr += cnt[k];
            }
            if (!nl || !nr)
                continue;
            float cost = 1.0f + (rtl_aabb_half_area(l) * leaf_cost(nl, block, block_cost) +
                                 rtl_aabb_half_area(r) * leaf_cost(nr, block, block_cost)) /
                                    parent;
            if (cost < best.cost)
                best = (plain_split){cost, nl, l};
        }
    }
    return best;
}

/* The builder bins big nodes into several sets of bins at once: it must
 * find the plain binned split's plane. */
static void sah_root_split_is_the_plain_binned_one(void **state)
{
    (void)state;
    rng_state = 43;
    const uint32_t sizes[] = {48, 100, 300, 2000, 6000};
    for (int t = 0; t < 5; t++) {
        uint32_t n = sizes[t];
        rtl_aabb *boxes = malloc(n * sizeof *boxes);
        for (uint32_t i = 0; i < n; i++) {
            /* clustered along x, as a mesh's neighbours are, every fourth
             * large (binned in a set of its own, where there are sets) */
            boxes[i] = random_box(i % 4 == 3 ? 4.0f : 0.3f);
            boxes[i].lo.x = boxes[i].lo.x * 0.1f + (float)(i % 97) * 0.2f;
            boxes[i].hi.x = boxes[i].lo.x + (i % 4 == 3 ? 3.0f : 0.25f);
        }
        plain_split best = plain_binned_split(boxes, n, 0, 1.0f);
        rtl_bvh_params p = {.method = RTL_SPLIT_SAH, .bins = 16, .max_leaf = 16, .threads = 1};
        rtl_bvh bvh;
        assert_true(rtl_bvh_build(&bvh, boxes, n, &p));
        assert_true(bvh.nnodes > 1);
        assert_int_equal(subtree_items(&bvh, 1), best.left);
        assert_true(bvh.nodes[1].lo[0] == best.box.lo.x && bvh.nodes[1].hi[0] == best.box.hi.x &&
                    bvh.nodes[1].lo[1] == best.box.lo.y && bvh.nodes[1].hi[2] == best.box.hi.z);
        rtl_bvh_free(&bvh);
        free(boxes);
    }
}

/* A node small enough to be a leaf is one exactly when no binned plane
 * costs less than its leaf, whether the builder bins it or proves it
 * without bins (nodes up to a packet, with bvh-wide's costs): boxes near
 * each other, where no split pays, and in two clusters apart, where one
 * does. */
static void a_small_node_is_a_leaf_exactly_when_binned_sah_says_so(void **state)
{
    (void)state;
    rng_state = 47;
    int splits = 0, leaves = 0;
    for (int trial = 0; trial < 3000; trial++) {
        int blocks = trial % 4 != 0;
        uint32_t n = 3 + (uint32_t)trial % (blocks ? 6 : 2);
        float apart = (float)(trial % 5) * 1.2f, spread = trial % 3 ? 0.2f : 1.0f;
        rtl_aabb boxes[8];
        for (uint32_t i = 0; i < n; i++) {
            rtl_vec3 c = v3(frand(-spread, spread) + (i % 2 ? apart : 0.0f), frand(-spread, spread),
                            frand(-spread, spread));
            rtl_vec3 h = v3(frand(0.1f, 0.6f), frand(0.1f, 0.6f), frand(0.1f, 0.6f));
            boxes[i] = (rtl_aabb){v3_sub(c, h), v3_add(c, h)};
        }
        plain_split best = plain_binned_split(boxes, n, blocks ? 4 : 0, 2.0f);
        float leaf = leaf_cost(n, blocks ? 4 : 0, 2.0f);
        if (fabsf(best.cost - leaf) < 1e-4f)
            continue; /* too near to call */
        rtl_bvh_params p = {.method = RTL_SPLIT_SAH, .bins = 16, .max_leaf = 8, .block = blocks ? 4 : 0,
                            .block_cost = 2.0f, .threads = 1};
        rtl_bvh bvh;
        assert_true(rtl_bvh_build(&bvh, boxes, n, &p));
        if (best.cost >= leaf) {
            assert_int_equal(bvh.nnodes, 1);
            leaves += n <= 4 && blocks;
        } else {
            assert_true(bvh.nnodes > 1);
            assert_int_equal(subtree_items(&bvh, 1), best.left);
            splits += n <= 4 && blocks;
        }
        rtl_bvh_free(&bvh);
    }
    assert_true(splits > 100 && leaves > 100);
}

/* Spatial splits of items known by their boxes (ctx: the boxes). */
static void box_part(const void *ctx, uint32_t item, rtl_aabb box, int axis, const float *planes, int n, rtl_aabb *out)
{
    (void)ctx, (void)item;
    rtl_box_chop_boxes(box, axis, planes, n, out);
}

/* Subtrees are built by whichever thread is free, yet the tree, its
 * numbering and its item order are those of a sequential build (and with
 * spatial splits, its references too). */
static void bvh_is_the_same_on_any_thread_count(void **state)
{
    (void)state;
    rng_state = 23;
    enum { N = 60000 }; /* several subtrees large enough to be tasks */
    rtl_aabb *boxes = malloc(N * sizeof *boxes);
    for (int i = 0; i < N; i++) {
        rtl_vec3 c = v3(frand(-10, 10), frand(-10, 10), frand(-10, 10));
        boxes[i] = (rtl_aabb){v3_sub(c, v3(0.05f, 0.05f, 0.05f)), v3_add(c, v3(0.05f, 0.05f, 0.05f))};
    }
    const rtl_split_method methods[] = {RTL_SPLIT_MEDIAN, RTL_SPLIT_SAH, RTL_SPLIT_MORTON, RTL_SPLIT_SPATIAL};
    for (int m = 0; m < 4; m++) {
        rtl_bvh bvh[3];
        for (int t = 0; t < 3; t++) {
            rtl_bvh_params p = {.method = methods[m], .axis = RTL_AXIS_RANDOM, .bins = 16,
                                .max_leaf = m == 1 || m == 3 ? 16 : 4, .seed = 1, .threads = t + 1,
                                .part = box_part, .part_ctx = boxes, .budget = 1};
            assert_true(rtl_bvh_build(&bvh[t], boxes, N, &p));
        }
        assert_true(m == 3 ? bvh[0].nitems > N : bvh[0].nitems == N);
        for (int t = 1; t < 3; t++) {
            assert_int_equal(bvh[t].nnodes, bvh[0].nnodes);
            assert_int_equal(bvh[t].depth, bvh[0].depth);
            assert_int_equal(bvh[t].nitems, bvh[0].nitems);
            assert_memory_equal(bvh[t].nodes, bvh[0].nodes, bvh[0].nnodes * sizeof *bvh[0].nodes);
            assert_memory_equal(bvh[t].items, bvh[0].items, bvh[0].nitems * sizeof *bvh[0].items);
        }
        for (int t = 0; t < 3; t++)
            rtl_bvh_free(&bvh[t]);
    }
    free(boxes);
}

/* Node a of tree x and node b of tree y hold the same subtree: the same
 * boxes, the same splits, the same items in each leaf. */
static void assert_same_subtree(const rtl_bvh *x, uint32_t a, const rtl_bvh *y, uint32_t b)
{
    const rtl_bvh_node *na = &x->nodes[a], *nb = &y->nodes[b];
    assert_memory_equal(na->lo, nb->lo, sizeof na->lo);
    assert_memory_equal(na->hi, nb->hi, sizeof na->hi);
    assert_int_equal(na->count, nb->count);
    if (na->count) {
        assert_memory_equal(&x->items[na->left_or_first], &y->items[nb->left_or_first], na->count * sizeof *x->items);
        return;
    }
    assert_same_subtree(x, na->left_or_first, y, nb->left_or_first);
    assert_same_subtree(x, na->left_or_first + 1, y, nb->left_or_first + 1);
}

/* A tree left in the order the threads took its nodes (bvh-wide's, which
 * only walks it) is the sequential build's tree, walked from the root, of
 * the same size and depth. */
static void a_tree_in_the_threads_order_is_the_sequential_tree(void **state)
{
    (void)state;
    rng_state = 29;
    enum { N = 60000 };
    rtl_aabb *boxes = malloc(N * sizeof *boxes);
    for (int i = 0; i < N; i++)
        boxes[i] = random_box(0.05f);
    const rtl_split_method methods[] = {RTL_SPLIT_MEDIAN, RTL_SPLIT_SAH, RTL_SPLIT_MORTON};
    for (int m = 0; m < 3; m++) {
        rtl_bvh_params p = {.method = methods[m], .axis = RTL_AXIS_LONGEST, .bins = 16, .max_leaf = 8,
                            .block = 4, .block_cost = 2.0f, .threads = 1};
        rtl_bvh seq;
        assert_true(rtl_bvh_build(&seq, boxes, N, &p));
        for (int t = 1; t <= 3; t++) {
            rtl_bvh_params q = p;
            q.threads = t, q.thread_order = 1;
            rtl_bvh bvh;
            assert_true(rtl_bvh_build(&bvh, boxes, N, &q));
            assert_int_equal(bvh.nnodes, seq.nnodes);
            assert_int_equal(bvh.depth, seq.depth);
            assert_same_subtree(&bvh, 0, &seq, 0);
            rtl_bvh_free(&bvh);
        }
        rtl_bvh_free(&seq);
    }
    free(boxes);
}

/* The SAH tree binned with AVX2 (bins as (-lo, hi), one 8-lane maximum)
 * is the tree binned with SSE, node for node and item for item: on boxes
 * of every size, flat ones, ones at signed zeros and ones with NaN. */
static void sah_bins_the_same_tree_with_avx2_and_sse(void **state)
{
    (void)state;
    if (!rtl_cpu_has(RTL_ISA_AVX2))
        skip();
    rng_state = 31;
    enum { N = 30000 };
    rtl_aabb *boxes = malloc(N * sizeof *boxes);
    for (int i = 0; i < N; i++) {
        boxes[i] = random_box(i % 7 ? 0.02f : 0.5f);
        if (i % 101 == 0)
            boxes[i].hi = boxes[i].lo; /* flat */
        if (i % 211 == 0)
            boxes[i].lo.x = -0.0f, boxes[i].hi.x = 0.0f, boxes[i].lo.y = 0.0f, boxes[i].hi.y = 0.0f;
        if (i % 997 == 0)
            boxes[i].lo.z = NAN;
    }
    for (int block = 0; block <= 4; block += 4) {
        rtl_bvh_params p = {.method = RTL_SPLIT_SAH, .bins = 16, .max_leaf = 8, .block = block,
                            .block_cost = block ? 2.0f : 0.0f, .threads = 2};
        rtl_bvh avx2, sse;
        assert_true(rtl_bvh_build(&avx2, boxes, N, &p));
        p.sse_bins = 1;
        assert_true(rtl_bvh_build(&sse, boxes, N, &p));
        assert_int_equal(avx2.nnodes, sse.nnodes);
        assert_int_equal(avx2.depth, sse.depth);
        assert_memory_equal(avx2.nodes, sse.nodes, sse.nnodes * sizeof *sse.nodes);
        assert_memory_equal(avx2.items, sse.items, sse.nitems * sizeof *sse.items);
        rtl_bvh_free(&avx2);
        rtl_bvh_free(&sse);
    }
    free(boxes);
}

static void morton_code_interleaves_x_y_z_from_the_top(void **state)
{
    (void)state;
    assert_int_equal(rtl_morton3(0, 0, 0), 0);
    /* The top cell of x alone: x's bits at 29, 26, ..., 2. */
    assert_int_equal(rtl_morton3(1, 0, 0), 0x24924924u);
    assert_int_equal(rtl_morton3(0, 1, 0), 0x12492492u);
    assert_int_equal(rtl_morton3(0, 0, 1), 0x09249249u);
    assert_int_equal(rtl_morton3(0.5f, 0, 0), 1u << 29);
    assert_int_equal(rtl_morton3(-1.0f, NAN, 2.0f), 0x09249249u); /* clamped; NaN: 0 */
}

static void radix_sort_orders_by_key_and_keeps_ties_in_order(void **state)
{
    (void)state;
    enum { N = 20000 };
    uint32_t *k = malloc(4 * N * sizeof *k), *v = k + N, *tk = v + N, *tv = tk + N;
    for (int threads = 1; threads <= 3; threads++) {
        for (uint32_t i = 0; i < N; i++)
            k[i] = (i * 2654435761u) % 5000, v[i] = i; /* many ties */
        assert_true(rtl_radix_sort(k, v, N, 30, threads, tk, tv));
        for (uint32_t i = 1; i < N; i++)
            assert_true(k[i - 1] < k[i] || (k[i - 1] == k[i] && v[i - 1] < v[i]));
    }
    free(k);
}

static void morton_split_falls_where_the_top_differing_bit_sets(void **state)
{
    (void)state;
    const uint32_t codes[] = {1, 2, 3, 8, 9, 12};
    assert_int_equal(rtl_morton_split(codes, 0, 6), 3); /* bit 3: from 8 on */
    assert_int_equal(rtl_morton_split(codes, 0, 3), 1); /* bit 1: from 2 on */
    const uint32_t same[] = {7, 7, 7, 7, 7};
    assert_int_equal(rtl_morton_split(same, 0, 5), 2); /* equal codes: halved */
}

static const char *auto_pick(struct rtl_scene *s, double rays)
{
    rtl_geometry *g = lay_out(s, 0);
    const rtl_build_options opt = {.sah_bins = 16, .rays = rays};
    char note[320];
    const char *name = rtl_accel_find("auto")->choose(g, &opt, note, sizeof note)->name;
    assert_non_null(strstr(note, name));
    rtl_geometry_free(g);
    rtl_scene_destroy(s);
    return name;
}

/* auto: naive for a few primitives that are mostly not triangles, the
 * linear BVH when the build would outweigh the rays, the fastest tracer
 * otherwise. */
static void auto_weighs_the_build_against_the_rays(void **state)
{
    (void)state;
    rng_state = 31;
    assert_string_equal(auto_pick(make_scene(2, 1, 0, 5, random_tri), 1e6), "naive");
    assert_string_not_equal(auto_pick(make_scene(12, 1, 0, 2, random_tri), 1e6), "naive");
    assert_string_equal(auto_pick(make_scene(3000, 2, 0, 0, random_tri), 4000), "bvh-lbvh");
    const char *tracer = auto_pick(make_scene(3000, 2, 0, 0, random_tri), 1e6);
    assert_true(!strcmp(tracer, "bvh-wide") || !strcmp(tracer, "bvh-sah"));
    assert_string_equal(auto_pick(make_scene(3000, 2, 0, 0, random_tri), 0), tracer); /* rays unknown */
}

static rtl_accel_stats stats_of(const char *accel, rtl_geometry *g, rtl_build_options opt)
{
    rtl_accel *a = rtl_accel_build(rtl_accel_find(accel), g, &opt);
    assert_non_null(a);
    rtl_accel_stats st;
    a->type->stats(a->impl, g, &st);
    rtl_accel_release(a);
    return st;
}

static void sah_tree_costs_less_than_median_tree(void **state)
{
    (void)state;
    rng_state = 22;
    struct rtl_scene *s = make_scene(3000, 2, 0, 0, random_tri);
    rtl_geometry *g = lay_out(s, 0);
    rtl_accel_stats med = stats_of("bvh-median", g, opt_longest), sah = stats_of("bvh-sah", g, opt_longest);
    assert_true(sah.sah_cost < med.sah_cost);
    assert_true(sah.nodes > 0 && sah.leaves > 0 && sah.bytes > 0 && sah.max_depth > 1);
    rtl_geometry_free(g);
    rtl_scene_destroy(s);
}

static rtl_accel_stats grid_stats_of(rtl_geometry *g, float lambda)
{
    rtl_build_options opt = opt_longest;
    opt.grid_lambda = lambda;
    return stats_of("grid", g, opt);
}

/* About lambda cells per primitive, whatever lambda, and every primitive
 * listed in at least one cell. */
static void grid_cells_follow_lambda(void **state)
{
    (void)state;
    rng_state = 41;
    struct rtl_scene *s = make_scene(4000, 1, 0, 0, random_tri);
    rtl_geometry *g = lay_out(s, 0);
    for (float lambda = 1; lambda <= 16; lambda *= 4) {
        rtl_accel_stats st = grid_stats_of(g, lambda);
        assert_true(st.nodes > lambda * 4000 / 2 && st.nodes < lambda * 4000 * 2);
        assert_true(st.refs_per_prim >= 1);
    }
    rtl_geometry_free(g);
    rtl_scene_destroy(s);
}

/* A mesh of one flat layer: the flat axis gets one cell, not none. */
static void grid_of_flat_geometry_has_one_cell_across(void **state)
{
    (void)state;
    rng_state = 43;
    struct rtl_scene *s = make_scene(500, 1, 0, 0, flat_tri);
    rtl_geometry *g = lay_out(s, 0);
    rtl_accel_stats st = grid_stats_of(g, 4);
    assert_true(st.nodes >= 1 && st.nodes < 4 * 500 * 2);
    assert_true(gate(g, 2000, random_ray, 0, &opt_longest));
    rtl_geometry_free(g);
    rtl_scene_destroy(s);
}

/* The kd-tree splits space: a primitive may sit in several leaves, and
 * the depth stays within pbrt's 8 + 1.3 log2 n. */
static void kdtree_splits_space_within_its_depth_limit(void **state)
{
    (void)state;
    rng_state = 47;
    struct rtl_scene *s = make_scene(3000, 1, 0, 0, random_tri);
    rtl_geometry *g = lay_out(s, 0);
    rtl_accel_stats st = stats_of("kdtree", g, opt_longest);
    assert_true(st.leaves > 1 && st.nodes == 2 * st.leaves - 1);
    assert_true(st.refs_per_prim > 1.0);
    assert_true(st.max_depth <= 1 + lround(8 + 1.3 * log2(3000.0)));
    rtl_geometry_free(g);
    rtl_scene_destroy(s);
}

/* Long thin triangles across the scene's diagonal, side by side: every
 * box of them spans the scene (what spatial splits are for). */
static void sliver_tri(uint32_t i, rtl_vec3 v[3])
{
    float o = (float)i * 0.05f;
    v[0] = v3(o, 0, 0);
    v[1] = v3(o + 10.0f, 10.0f, 10.0f);
    v[2] = v3(o + 10.02f, 10.0f, 10.0f);
}

/* Where boxes of long diagonal triangles overlap, bvh-sbvh cuts them into
 * pieces: more references than triangles, a far lower SAH cost than
 * bvh-sah, and still naive's hits. */
static void sbvh_cuts_long_thin_triangles(void **state)
{
    (void)state;
    struct rtl_scene *s = make_scene(400, 1, 0, 0, sliver_tri);
    rtl_geometry *g = lay_out(s, 0);
    rtl_accel_stats sah = stats_of("bvh-sah", g, opt_longest), sbvh = stats_of("bvh-sbvh", g, opt_longest);
    assert_true(sbvh.refs_per_prim > 1.0 && sbvh.sah_cost < 0.6 * sah.sah_cost);
    assert_true(gate(g, 4000, random_ray, 0, &opt_longest));
    rtl_geometry_free(g);
    rtl_scene_destroy(s);
}

/* The duplication budget bounds the extra references; a budget too small
 * to cut the straddlers of any plane (here, half the slivers) cuts
 * nothing. */
static void sbvh_stays_within_its_budget(void **state)
{
    (void)state;
    struct rtl_scene *s = make_scene(400, 1, 0, 0, sliver_tri);
    rtl_geometry *g = lay_out(s, 0);
    const float budgets[] = {0.05f, 0.5f, 1.0f, 4.0f};
    for (int i = 0; i < 4; i++) {
        rtl_build_options opt = opt_longest;
        opt.sbvh_budget = budgets[i];
        rtl_accel_stats st = stats_of("bvh-sbvh", g, opt);
        assert_true(st.refs_per_prim >= 1.0 && st.refs_per_prim <= 1.0 + budgets[i] + 1e-6);
        assert_true(i < 2 ? st.refs_per_prim == 1.0 : st.refs_per_prim > 1.0);
    }
    rtl_geometry_free(g);
    rtl_scene_destroy(s);
}

/* A dearer primitive test makes the kd-tree split further: the costs are
 * its settings, not constants. */
static void kdtree_costs_shape_the_tree(void **state)
{
    (void)state;
    rng_state = 53;
    struct rtl_scene *s = make_scene(3000, 1, 0, 0, random_tri);
    rtl_geometry *g = lay_out(s, 0);
    rtl_build_options cheap = opt_longest, dear = opt_longest;
    cheap.kd_isect = 2, dear.kd_isect = 200;
    rtl_accel_stats a = stats_of("kdtree", g, cheap), b = stats_of("kdtree", g, dear);
    assert_true(b.leaves > a.leaves);
    assert_true(gate(g, 2000, random_ray, 0, &cheap));
    rtl_geometry_free(g);
    rtl_scene_destroy(s);
}

static void bvh_node_is_32_bytes(void **state)
{
    (void)state;
    assert_int_equal(sizeof(rtl_bvh_node), 32);
}

/* ---- the slab test ---------------------------------------------------- */

static const float unit_box[8] = {-1, -1, -1, 0, 1, 1, 1, 0};

static float slab(rtl_vec3 o, rtl_vec3 d)
{
    rtl_ray r = {o, d, 0};
    rtl_ray_inv ri = rtl_ray_inv_make(&r);
    return rtl_slab(unit_box, &ri, 0.0f, INFINITY);
}

static void slab_hits_along_an_axis_with_zero_components(void **state)
{
    (void)state;
    assert_float_equal(slab(v3(0, 0, -5), v3(0, 0, 1)), 4.0f, 1e-6f);
    assert_float_equal(slab(v3(0, 0, 5), v3(-0.0f, 0.0f, -1)), 4.0f, 1e-6f);
}

static void slab_misses_a_parallel_ray_outside_the_slab(void **state)
{
    (void)state;
    assert_true(slab(v3(0, 2, -5), v3(0, 0, 1)) == INFINITY);
    assert_true(slab(v3(-2, 0, -5), v3(-0.0f, 0, 1)) == INFINITY);
}

static void slab_ray_on_a_face_gives_no_nan(void **state)
{
    (void)state;
    /* o.y is on the face y = 1 and d.y = 0: (1 - 1) * inf is NaN. */
    float t = slab(v3(0, 1, -5), v3(0, 0, 1));
    assert_false(isnan(t));
    assert_float_equal(t, 4.0f, 1e-6f);
}

static void slab_origin_inside_enters_at_tmin(void **state)
{
    (void)state;
    assert_float_equal(slab(v3(0.2f, 0.3f, 0.1f), v3(1, 2, 3)), 0.0f, 0);
    assert_float_equal(slab(v3(0, 0, 0), v3(0, 0, 1)), 0.0f, 0);
}

static void slab_box_behind_the_ray_is_missed(void **state)
{
    (void)state;
    assert_true(slab(v3(0, 0, 5), v3(0, 0, 1)) == INFINITY);
}

/* The packets' lane masks are counted without libgcc's call: every mask
 * of 16 lanes, and wider words, as the compiler's count. */
static void popcount_counts_every_bit_of_a_mask(void **state)
{
    (void)state;
    for (unsigned m = 0; m < 1u << 16; m++)
        assert_int_equal(rtl_popcount(m), __builtin_popcount(m));
    uint64_t x = 0x9e3779b97f4a7c15ull;
    for (int i = 0; i < 1 << 16; i++) {
        x = x * 6364136223846793005ull + 1442695040888963407ull;
        unsigned w = (unsigned)(x >> 32);
        assert_int_equal(rtl_popcount(w), __builtin_popcount(w));
    }
    assert_int_equal(rtl_popcount(0xffffffffu), 32);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_accelerator_matches_naive_on_random_soups),
        cmocka_unit_test(popcount_counts_every_bit_of_a_mask),
        cmocka_unit_test(a_leaf_s_spheres_hit_together_as_alone),
        cmocka_unit_test(random_split_axis_matches_naive),
        cmocka_unit_test(culling_matches_naive_with_culling),
        cmocka_unit_test(ties_on_shared_edges_resolve_like_naive),
        cmocka_unit_test(builder_handles_all_centroids_equal),
        cmocka_unit_test(builder_handles_zero_extent_boxes),
        cmocka_unit_test(builder_handles_degenerate_triangles),
        cmocka_unit_test(builder_handles_one_triangle),
        cmocka_unit_test(builder_handles_one_triangle_meshes),
        cmocka_unit_test(empty_scene_is_never_hit),
        cmocka_unit_test(every_accelerator_matches_naive_through_transformed_instances),
        cmocka_unit_test(culling_through_instances_matches_naive),
        cmocka_unit_test(flattened_instances_agree_with_shared_ones),
        cmocka_unit_test(every_accelerator_matches_naive_with_moving_objects),
        cmocka_unit_test(every_accelerator_matches_naive_with_moving_objects_lerped),
        cmocka_unit_test(a_moving_sphere_stands_where_its_time_puts_it),
        cmocka_unit_test(embree_agrees_with_naive),
        cmocka_unit_test(bvh_leaves_cover_every_item_once),
        cmocka_unit_test(sah_splits_a_pair_when_its_cost_says_so),
        cmocka_unit_test(sah_root_split_is_the_plain_binned_one),
        cmocka_unit_test(a_small_node_is_a_leaf_exactly_when_binned_sah_says_so),
        cmocka_unit_test(bvh_is_the_same_on_any_thread_count),
        cmocka_unit_test(a_tree_in_the_threads_order_is_the_sequential_tree),
        cmocka_unit_test(sah_bins_the_same_tree_with_avx2_and_sse),
        cmocka_unit_test(auto_weighs_the_build_against_the_rays),
        cmocka_unit_test(morton_code_interleaves_x_y_z_from_the_top),
        cmocka_unit_test(radix_sort_orders_by_key_and_keeps_ties_in_order),
        cmocka_unit_test(morton_split_falls_where_the_top_differing_bit_sets),
        cmocka_unit_test(sah_tree_costs_less_than_median_tree),
        cmocka_unit_test(grid_cells_follow_lambda),
        cmocka_unit_test(grid_of_flat_geometry_has_one_cell_across),
        cmocka_unit_test(kdtree_splits_space_within_its_depth_limit),
        cmocka_unit_test(sbvh_cuts_long_thin_triangles),
        cmocka_unit_test(sbvh_stays_within_its_budget),
        cmocka_unit_test(kdtree_costs_shape_the_tree),
        cmocka_unit_test(bvh_node_is_32_bytes),
        cmocka_unit_test(slab_hits_along_an_axis_with_zero_components),
        cmocka_unit_test(slab_misses_a_parallel_ray_outside_the_slab),
        cmocka_unit_test(slab_ray_on_a_face_gives_no_nan),
        cmocka_unit_test(slab_origin_inside_enters_at_tmin),
        cmocka_unit_test(slab_box_behind_the_ray_is_missed),
        cmocka_unit_test(refitted_trees_find_what_naive_finds),
        cmocka_unit_test(a_kept_tree_is_the_tree_a_fresh_build_makes),
        cmocka_unit_test(a_refit_past_the_limit_is_rebuilt),
        cmocka_unit_test(an_instance_that_only_moved_keeps_its_mesh_tree),
        cmocka_unit_test(a_structure_without_mesh_trees_is_built_whole),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
