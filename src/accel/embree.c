/* embree: the same scene in Intel Embree 3, the industrial reference, so a
 * student's structure can be compared with it in the same run. Built only
 * when meson finds libembree3 (option `embree`).
 *
 * Embree finds the primitive; its t, u and v are then recomputed with
 * rtlab's own triangle test (the one the query asks for), so that shading
 * sees the same numbers as with the other structures. Embree's own test
 * differs from rtlab's Moller-Trumbore, which widens edges by
 * IntersectionTestEpsilon, so on shared edges the two can pick different
 * neighbours: embree is held to agreement with naive, not to the last bit
 * (docs/accelerators.md). Embree is watertight only in its robust mode,
 * which tri-test watertight turns on (docs/stability.md). */
#include <embree3/rtcore.h>
#include <stdlib.h>
#include <string.h>

#include "accel/bounds.h"
#include "accel/prim.h"
#include "accel/registry.h"
#include "util/error.h"

typedef struct embree_accel {
    RTCDevice device;
    RTCScene scene;
    float *vertices;     /* the scene's vertices, padded as Embree requires */
    float *spheres;      /* x y z r per sphere */
    uint32_t *geom_first; /* geometry id -> scene-wide id of its primitive 0 */
} embree_accel;

/* The context of one query: Embree's, then what the filter needs. */
typedef struct query_context {
    struct RTCIntersectContext base;
    const struct rtl_scene *scene;
    const embree_accel *accel;
} query_context;

/* Back-face culling, run by Embree for each candidate triangle hit. */
static void cull_filter(const struct RTCFilterFunctionNArguments *args)
{
    const query_context *qc = (const query_context *)args->context;
    unsigned n = args->N;
    const float *ray = (const float *)args->ray;
    const unsigned *hit = (const unsigned *)args->hit;
    for (unsigned i = 0; i < n; i++) {
        unsigned geom = hit[6 * n + i];
        uint32_t prim = qc->accel->geom_first[geom] + hit[5 * n + i];
        if (args->valid[i] && prim < qc->scene->ntris) {
            rtl_vec3 d = v3(ray[4 * n + i], ray[5 * n + i], ray[6 * n + i]);
            if (v3_dot(d, rtl_tri_normal(&qc->scene->tris[prim])) >= 0.0f)
                args->valid[i] = 0;
        }
    }
}

static void embree_release(void *impl)
{
    embree_accel *e = impl;
    if (!e)
        return;
    if (e->scene)
        rtcReleaseScene(e->scene);
    if (e->device)
        rtcReleaseDevice(e->device);
    free(e->vertices);
    free(e->spheres);
    free(e->geom_first);
    free(e);
}

/* Attaches triangles [first, first + count) as one geometry. */
static void add_triangles(embree_accel *e, const struct rtl_scene *s, uint32_t first, uint32_t count)
{
    RTCGeometry g = rtcNewGeometry(e->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, e->vertices, 0, 3 * sizeof(float),
                               s->nvertices);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, s->tri_info[first].vi, 0,
                               sizeof(rtl_tri_info), count);
    rtcCommitGeometry(g);
    e->geom_first[rtcAttachGeometry(e->scene, g)] = first;
    rtcReleaseGeometry(g);
}

static void *embree_build(const struct rtl_scene *s, const rtl_build_options *opt)
{
    embree_accel *e = calloc(1, sizeof *e);
    int ok = e && (e->vertices = malloc(((size_t)s->nvertices * 3 + 4) * sizeof(float))) &&
             (e->spheres = malloc(((size_t)s->nspheres * 4 + 4) * sizeof(float))) &&
             (e->geom_first = malloc((s->nobjects + 2) * sizeof *e->geom_first));
    if (ok && !(e->device = rtcNewDevice(NULL)))
        ok = 0;
    if (!ok) {
        embree_release(e);
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "embree: cannot create a device or its buffers");
        return NULL;
    }
    memcpy(e->vertices, s->vertices, (size_t)s->nvertices * sizeof(rtl_vec3));
    e->scene = rtcNewScene(e->device);
    rtcSetSceneFlags(e->scene, (enum RTCSceneFlags)(RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION |
                                                    (opt->robust ? RTC_SCENE_FLAG_ROBUST : 0)));
    /* Meshes one geometry each; loose triangles (after the meshes) together. */
    uint32_t loose = s->ntris;
    for (uint32_t o = 0; o < s->nobjects; o++) {
        const rtl_object *obj = &s->objects[o];
        if (obj->kind == RTL_OBJ_MESH && obj->count)
            add_triangles(e, s, obj->first, obj->count);
        if (obj->kind == RTL_OBJ_TRIANGLE && obj->first < loose)
            loose = obj->first;
    }
    if (loose < s->ntris)
        add_triangles(e, s, loose, s->ntris - loose);
    if (s->nspheres) {
        for (uint32_t i = 0; i < s->nspheres; i++) {
            memcpy(&e->spheres[4 * i], &s->spheres[i].c, sizeof(rtl_vec3));
            e->spheres[4 * i + 3] = s->spheres[i].r;
        }
        RTCGeometry g = rtcNewGeometry(e->device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, e->spheres, 0, 4 * sizeof(float),
                                   s->nspheres);
        rtcCommitGeometry(g);
        e->geom_first[rtcAttachGeometry(e->scene, g)] = s->ntris;
        rtcReleaseGeometry(g);
    }
    rtcCommitScene(e->scene);
    enum RTCError err = rtcGetDeviceError(e->device);
    if (err != RTC_ERROR_NONE) {
        embree_release(e);
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "embree: scene build failed (error %d)", (int)err);
        return NULL;
    }
    return e;
}

static void init_context(query_context *qc, const struct rtl_scene *s, const embree_accel *e, int cull)
{
    rtcInitIntersectContext(&qc->base);
    qc->base.filter = cull ? cull_filter : NULL;
    qc->scene = s;
    qc->accel = e;
}

static void fill_ray(struct RTCRay *ray, const rtl_ray *r, float tmin, float tmax)
{
    ray->org_x = r->o.x, ray->org_y = r->o.y, ray->org_z = r->o.z;
    ray->dir_x = r->d.x, ray->dir_y = r->d.y, ray->dir_z = r->d.z;
    ray->tnear = tmin;
    ray->tfar = tmax;
    ray->time = 0.0f;
    ray->mask = 0xffffffffu;
    ray->id = 0;
    ray->flags = 0;
}

static int embree_closest(const void *impl, const struct rtl_scene *s, const rtl_ray *r, const rtl_query *q,
                          rtl_hit *hit)
{
    const embree_accel *e = impl;
    query_context qc;
    init_context(&qc, s, e, q->cull);
    struct RTCRayHit rh;
    fill_ray(&rh.ray, r, q->tmin, q->tmax);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(e->scene, &qc.base, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID)
        return 0;
    uint32_t prim = e->geom_first[rh.hit.geomID] + rh.hit.primID;
    /* Recompute with rtlab's test so shading sees identical numbers. */
    rtl_query exact = *q;
    exact.tmax = INFINITY, exact.cull = 0, exact.counters = NULL;
    if (!rtl_prim_closest(s, prim, r, &exact, 0, hit))
        *hit = (rtl_hit){rh.ray.tfar, rh.hit.u, rh.hit.v, prim};
    RTL_COUNT(q->counters, prim_tests, 1);
    return 1;
}

static int embree_any(const void *impl, const struct rtl_scene *s, const rtl_ray *r, const rtl_query *q)
{
    const embree_accel *e = impl;
    query_context qc;
    init_context(&qc, s, e, q->cull);
    struct RTCRay ray;
    fill_ray(&ray, r, q->tmin, q->tmax);
    rtcOccluded1(e->scene, &qc.base, &ray);
    return ray.tfar == -INFINITY;
}

static void embree_stats(const void *impl, const struct rtl_scene *s, rtl_accel_stats *out)
{
    (void)impl;
    (void)s;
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
