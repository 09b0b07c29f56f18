/* embree: the same geometry in Intel Embree 3, the industrial reference, so
 * a student's structure can be compared with it in the same run. Built
 * only when meson finds libembree3 (option `embree`).
 *
 * Instances are Embree's: a mesh shared by several instances, or drawn
 * under a transform, is an Embree scene of its own, attached to the top
 * scene once per instance with RTC_GEOMETRY_TYPE_INSTANCE; an ellipsoid is
 * an instance of a one-sphere scene. Everything else sits in the top scene.
 *
 * Embree finds the primitive; its t, u and v are then recomputed with
 * rtlab's own test (the one the query asks for, in the instance's space as
 * the other structures do), so that shading sees the same numbers as with
 * them. Embree's own test differs from rtlab's Moller-Trumbore, which
 * widens edges by IntersectionTestEpsilon, so on shared edges the two can
 * pick different neighbours: embree is held to agreement with naive, not
 * to the last bit (docs/accelerators.md). Embree is watertight only in its
 * robust mode, which tri-test watertight turns on (docs/stability.md). */
#include <embree3/rtcore.h>
#include <stdlib.h>
#include <string.h>

#include "accel/prim.h"
#include "accel/registry.h"
#include "util/error.h"

/* What an Embree geometry id of the top scene stands for: primitive prim of
 * it is rtlab's id first + prim, or ids[prim] when ids is set. */
typedef struct geom_map {
    uint32_t first;
    const uint32_t *ids;
} geom_map;

typedef struct embree_accel {
    RTCDevice device;
    RTCScene scene;
    RTCScene *mesh_scenes; /* per geometry mesh, made when an instance needs one */
    uint32_t nmeshes;
    RTCScene *sphere_scenes; /* per ellipsoid */
    uint32_t nspheres;
    float *vertices;  /* the geometry's vertices, padded as Embree requires */
    float *spheres;   /* x y z r per sphere */
    uint32_t *plain;  /* ids of the spheres without a transform */
    geom_map *map;    /* per top-scene geometry id */
    int robust;
} embree_accel;

/* The context of one query: Embree's, then what the culling filter needs. */
typedef struct query_context {
    struct RTCIntersectContext base;
    const rtl_geometry *g;
    const embree_accel *accel;
    const rtl_ray *ray; /* world space */
} query_context;

/* rtlab's primitive id of a hit, from the top-scene geometry it reached
 * (through the instance, when there is one) and the primitive in it. */
static uint32_t hit_id(const embree_accel *e, unsigned inst, unsigned geom, unsigned prim)
{
    const geom_map *m = &e->map[inst != RTC_INVALID_GEOMETRY_ID ? inst : geom];
    return m->ids ? m->ids[prim] : m->first + prim;
}

/* Whether triangle id faces away from world ray r, by rtlab's rule: the
 * winding in the mesh's own space, with the ray carried there. */
static int faces_away(const rtl_geometry *g, uint32_t id, const rtl_ray *r)
{
    const rtl_instance *in = &g->instances[rtl_geometry_instance_of(g, id)];
    const rtl_ray *rr = r;
    const rtl_query q0 = {0}, *q = &q0;
    rtl_local l;
    rtl_instance_space(g, in->xform, &rr, &q, &l);
    return v3_dot(rr->d, rtl_tri_normal(&g->tris[rtl_instance_stored(g, in, id)])) >= 0.0f;
}

/* Back-face culling, run by Embree for each candidate hit. The RTCHitN
 * accessors of rtcore_ray.h are C++ only; this is their layout. */
static void cull_filter(const struct RTCFilterFunctionNArguments *args)
{
    const query_context *qc = (const query_context *)args->context;
    const unsigned *hit = (const unsigned *)args->hit, n = args->N;
    for (unsigned i = 0; i < n; i++) {
        if (!args->valid[i])
            continue;
        uint32_t id = hit_id(qc->accel, hit[7 * n + i], hit[6 * n + i], hit[5 * n + i]);
        if (id < qc->g->ntris && faces_away(qc->g, id, qc->ray))
            args->valid[i] = 0;
    }
}

static void embree_release(void *impl)
{
    embree_accel *e = impl;
    if (!e)
        return;
    if (e->scene)
        rtcReleaseScene(e->scene);
    for (uint32_t i = 0; e->mesh_scenes && i < e->nmeshes; i++)
        if (e->mesh_scenes[i])
            rtcReleaseScene(e->mesh_scenes[i]);
    for (uint32_t i = 0; e->sphere_scenes && i < e->nspheres; i++)
        if (e->sphere_scenes[i])
            rtcReleaseScene(e->sphere_scenes[i]);
    if (e->device)
        rtcReleaseDevice(e->device);
    free(e->mesh_scenes);
    free(e->sphere_scenes);
    free(e->vertices);
    free(e->spheres);
    free(e->plain);
    free(e->map);
    free(e);
}

static RTCScene new_scene(const embree_accel *e)
{
    RTCScene s = rtcNewScene(e->device);
    rtcSetSceneFlags(s, (enum RTCSceneFlags)(RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION |
                                             (e->robust ? RTC_SCENE_FLAG_ROBUST : 0)));
    return s;
}

/* Attaches stored triangles [first, first + count) to scene as one geometry. */
static unsigned attach_triangles(const embree_accel *e, RTCScene scene, const rtl_geometry *g, uint32_t first,
                                 uint32_t count)
{
    RTCGeometry geo = rtcNewGeometry(e->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(geo, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, e->vertices, 0, 3 * sizeof(float),
                               g->nvertices);
    rtcSetSharedGeometryBuffer(geo, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, g->tri_info[first].vi, 0,
                               sizeof(rtl_tri_info), count);
    rtcCommitGeometry(geo);
    unsigned id = rtcAttachGeometry(scene, geo);
    rtcReleaseGeometry(geo);
    return id;
}

static unsigned attach_spheres(const embree_accel *e, RTCScene scene, const float *xyzr, uint32_t count)
{
    RTCGeometry geo = rtcNewGeometry(e->device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    rtcSetSharedGeometryBuffer(geo, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, xyzr, 0, 4 * sizeof(float), count);
    rtcCommitGeometry(geo);
    unsigned id = rtcAttachGeometry(scene, geo);
    rtcReleaseGeometry(geo);
    return id;
}

/* Attaches an instance of `inner` under transform x (NULL: identity). A
 * moving one gets Embree's own motion blur: two time steps, M and M
 * followed by the motion, which Embree interpolates linearly (exactly the
 * translation by time x motion) and bounds by its motion-blur BVH. */
static unsigned attach_instance(const embree_accel *e, RTCScene inner, const rtl_xform *x)
{
    float m[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    if (x)
        memcpy(m, x->to_world.m, sizeof m);
    RTCGeometry geo = rtcNewGeometry(e->device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(geo, inner);
    if (x && x->moving) {
        float m1[12];
        memcpy(m1, m, sizeof m1);
        m1[3] += x->motion.x, m1[7] += x->motion.y, m1[11] += x->motion.z;
        rtcSetGeometryTimeStepCount(geo, 2);
        rtcSetGeometryTransform(geo, 1, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, m1);
    }
    rtcSetGeometryTransform(geo, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, m);
    rtcCommitGeometry(geo);
    unsigned id = rtcAttachGeometry(e->scene, geo);
    rtcReleaseGeometry(geo);
    return id;
}

/* Instances drawn as stored go straight into the top scene; shared or
 * transformed ones through a scene of their mesh. */
static void add_instances(embree_accel *e, const rtl_geometry *g)
{
    uint32_t *users = calloc(g->nmeshes ? g->nmeshes : 1, sizeof *users);
    for (uint32_t i = 0; users && i < g->ninstances; i++)
        users[g->instances[i].mesh]++;
    for (uint32_t i = 0; i < g->ninstances; i++) {
        const rtl_instance *in = &g->instances[i];
        const rtl_mesh *mesh = &g->meshes[in->mesh];
        unsigned id;
        if (in->xform < 0 && (!users || users[in->mesh] == 1)) {
            id = attach_triangles(e, e->scene, g, mesh->first, mesh->count);
        } else {
            RTCScene *ms = &e->mesh_scenes[in->mesh];
            if (!*ms) {
                *ms = new_scene(e);
                attach_triangles(e, *ms, g, mesh->first, mesh->count);
                rtcCommitScene(*ms);
            }
            id = attach_instance(e, *ms, in->xform < 0 ? NULL : &g->xforms[in->xform]);
        }
        e->map[id] = (geom_map){in->first, NULL};
    }
    free(users);
}

static void add_spheres(embree_accel *e, const rtl_geometry *g)
{
    uint32_t nplain = 0;
    for (uint32_t i = 0; i < g->nspheres; i++) {
        memcpy(&e->spheres[4 * i], &g->spheres[i].c, sizeof(rtl_vec3));
        e->spheres[4 * i + 3] = g->spheres[i].r;
        if (g->sphere_xform[i] < 0) {
            /* Plain spheres are gathered into one geometry below. */
            memmove(&e->spheres[4 * (g->nspheres + nplain)], &e->spheres[4 * i], 4 * sizeof(float));
            e->plain[nplain++] = g->ntris + i;
            continue;
        }
        e->sphere_scenes[i] = new_scene(e);
        attach_spheres(e, e->sphere_scenes[i], &e->spheres[4 * i], 1);
        rtcCommitScene(e->sphere_scenes[i]);
        e->map[attach_instance(e, e->sphere_scenes[i], &g->xforms[g->sphere_xform[i]])] = (geom_map){g->ntris + i, NULL};
    }
    if (nplain)
        e->map[attach_spheres(e, e->scene, &e->spheres[4 * g->nspheres], nplain)] = (geom_map){0, e->plain};
}

static void *embree_build(const rtl_geometry *g, const rtl_build_options *opt)
{
    embree_accel *e = calloc(1, sizeof *e);
    size_t ngeoms = (size_t)g->ninstances + g->nspheres + 2;
    int ok = e && (e->vertices = malloc(((size_t)g->nvertices * 3 + 4) * sizeof(float))) &&
             (e->spheres = malloc(((size_t)g->nspheres * 8 + 4) * sizeof(float))) &&
             (e->plain = malloc(((size_t)g->nspheres + 1) * sizeof *e->plain)) &&
             (e->map = calloc(ngeoms, sizeof *e->map)) &&
             (e->mesh_scenes = calloc(g->nmeshes + 1, sizeof *e->mesh_scenes)) &&
             (e->sphere_scenes = calloc(g->nspheres + 1, sizeof *e->sphere_scenes));
    if (e)
        e->nmeshes = g->nmeshes, e->nspheres = g->nspheres, e->robust = opt->robust;
    if (ok && !(e->device = rtcNewDevice(NULL)))
        ok = 0;
    if (!ok) {
        embree_release(e);
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "embree: cannot create a device or its buffers");
        return NULL;
    }
    if (g->nvertices) /* a scene of spheres alone has none, and no array */
        memcpy(e->vertices, g->vertices, (size_t)g->nvertices * sizeof(rtl_vec3));
    e->scene = new_scene(e);
    add_instances(e, g);
    add_spheres(e, g);
    rtcCommitScene(e->scene);
    enum RTCError err = rtcGetDeviceError(e->device);
    if (err != RTC_ERROR_NONE) {
        embree_release(e);
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "embree: scene build failed (error %d)", (int)err);
        return NULL;
    }
    return e;
}

static void init_context(query_context *qc, const rtl_geometry *g, const embree_accel *e, const rtl_ray *r, int cull)
{
    rtcInitIntersectContext(&qc->base);
    qc->base.filter = cull ? cull_filter : NULL;
    qc->g = g;
    qc->accel = e;
    qc->ray = r;
}

static void fill_ray(struct RTCRay *ray, const rtl_ray *r, float tmin, float tmax)
{
    ray->org_x = r->o.x, ray->org_y = r->o.y, ray->org_z = r->o.z;
    ray->dir_x = r->d.x, ray->dir_y = r->d.y, ray->dir_z = r->d.z;
    ray->tnear = tmin;
    ray->tfar = tmax;
    ray->time = (float)r->time;
    ray->mask = 0xffffffffu;
    ray->id = 0;
    ray->flags = 0;
}

static int embree_closest(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q, rtl_hit *hit)
{
    const embree_accel *e = impl;
    query_context qc;
    init_context(&qc, g, e, r, q->cull);
    struct RTCRayHit rh;
    fill_ray(&rh.ray, r, q->tmin, q->tmax);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(e->scene, &qc.base, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID)
        return 0;
    uint32_t id = hit_id(e, rh.hit.instID[0], rh.hit.geomID, rh.hit.primID);
    /* Recompute with rtlab's test so shading sees identical numbers. */
    rtl_query exact = *q;
    exact.tmax = INFINITY, exact.cull = 0, exact.counters = NULL;
    if (!rtl_prim_closest(g, id, r, &exact, 0, hit))
        *hit = (rtl_hit){rh.ray.tfar, rh.hit.u, rh.hit.v, id,
                         id < g->ntris ? rtl_geometry_instance_of(g, id) : RTL_NO_INST};
    RTL_COUNT(q->counters, prim_tests, 1);
    return 1;
}

static int embree_any(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q)
{
    const embree_accel *e = impl;
    query_context qc;
    init_context(&qc, g, e, r, q->cull);
    struct RTCRay ray;
    fill_ray(&ray, r, q->tmin, q->tmax);
    rtcOccluded1(e->scene, &qc.base, &ray);
    return ray.tfar == -INFINITY;
}

static void embree_stats(const void *impl, const rtl_geometry *g, rtl_accel_stats *out)
{
    (void)impl;
    (void)g;
    /* Embree keeps its structure to itself. */
    *out = (rtl_accel_stats){0};
}

const rtl_accel_type rtl_accel_embree = {
    .name = "embree",
    .description = "Intel Embree 3 (the industrial reference), same scene, same shading",
    .build = embree_build,
    .closest = embree_closest,
    .any = embree_any,
    .stats = embree_stats,
    .release = embree_release,
};
