#include "render/trace.h"

#include <stdlib.h>
#include <string.h>

#include "materials/bsdf.h"
#include "textures/decal.h"
#include "util/bits.h"

/* What a hit is on: for a triangle, its instance and stored triangle. */
typedef struct hit_on {
    const rtl_instance *inst; /* NULL for spheres and planes */
    uint32_t stored;
    const rtl_xform *xform;   /* NULL: none */
    rtl_real time;            /* the ray's: where a moving object stood */
} hit_on;

static hit_on hit_target(const rtl_geometry *g, const rtl_hit *hit, rtl_real time)
{
    hit_on h = {NULL, 0, NULL, time};
    uint32_t prim = hit->prim;
    if (prim < g->ntris) {
        /* A structure that left inst unset or zero (a student's new one)
         * costs a lookup, not a wrong instance. */
        uint32_t i = hit->inst;
        if (!(i < g->ninstances && g->instances[i].first <= prim &&
              prim - g->instances[i].first < g->meshes[g->instances[i].mesh].count))
            i = rtl_geometry_instance_of(g, prim);
        h.inst = &g->instances[i];
        h.stored = rtl_instance_stored(g, h.inst, prim);
        h.xform = h.inst->xform >= 0 ? &g->xforms[h.inst->xform] : NULL;
    } else if (prim < g->ntris + g->nspheres && g->sphere_xform[prim - g->ntris] >= 0) {
        h.xform = &g->xforms[g->sphere_xform[prim - g->ntris]];
    }
    return h;
}

/* A normal from the primitive's own space to the world (unit). */
static rtl_vec3 world_normal(const rtl_tracer *tr, const hit_on *h, rtl_vec3 n)
{
    return rtl_shading_normalize(tr, h->xform ? rtl_affine_dir(&h->xform->normals, n) : n);
}

/* Geometric and shading normals of the hit, both unit and outward as the
 * geometry defines them (triangle winding in the mesh's space, sphere
 * outside, plane Normal), carried to the world by M^-T. */
static void hit_normals(const rtl_tracer *tr, const rtl_hit *h, const hit_on *on, rtl_vec3 p, rtl_vec3 *ng,
                        rtl_vec3 *ns)
{
    const rtl_geometry *g = tr->geom;
    uint32_t prim = h->prim;
    if (prim < g->ntris) {
        /* Without a transform or fast-math, the normal made at layout. */
        *ng = on->xform || tr->fast ? world_normal(tr, on, rtl_tri_normal(&g->tris[on->stored]))
                                    : g->tri_normals[on->stored];
        *ns = *ng;
        const rtl_tri_info *ti = &g->tri_info[on->stored];
        if (g->meshes[on->inst->mesh].smooth && tr->stage >= RTL_STAGE_SMOOTH) {
            const rtl_vec3 *nv = g->normals;
            rtl_vec3 n = v3_scale(nv[ti->ni[0]], RTL_R(1.0) - h->u - h->v);
            n = v3_madd(n, nv[ti->ni[1]], h->u);
            n = v3_madd(n, nv[ti->ni[2]], h->v);
            if (v3_len(n) > RTL_R(0.0))
                *ns = world_normal(tr, on, n);
        }
    } else if (prim < g->ntris + g->nspheres) {
        const rtl_sphere_geom *s = &g->spheres[prim - g->ntris];
        rtl_vec3 local = on->xform ? rtl_xform_point_in(on->xform, p, on->time) : p;
        *ng = *ns = on->xform ? world_normal(tr, on, v3_sub(local, s->c)) : v3_scale(v3_sub(p, s->c), RTL_R(1.0) / s->r);
    } else {
        *ng = *ns = g->planes[prim - g->ntris - g->nspheres].n;
    }
}

static rtl_real max_abs(rtl_vec3 a) { return rtl_maxf(rtl_fabs(a.x), rtl_maxf(rtl_fabs(a.y), rtl_fabs(a.z))); }

static rtl_vec3 to_world(const hit_on *on, rtl_vec3 p)
{
    return on->xform ? rtl_xform_point_out(on->xform, p, on->time) : p;
}

/* The hit point. o + t d carries the rounding of t times |d| and of |o|,
 * which a far camera makes larger than a small object; the scaled offset
 * needs a point whose error is a few ulps of the primitive's coordinates,
 * so it gets one rebuilt from the primitive, as pbrt does, and *size, the
 * magnitude of those coordinates (in the world). */
static rtl_vec3 hit_point(const rtl_tracer *tr, const rtl_ray *ray, const rtl_hit *h, const hit_on *on, rtl_real *size)
{
    const rtl_geometry *g = tr->geom;
    rtl_vec3 p = rtl_ray_at(ray, h->t);
    *size = RTL_R(0.0);
    if (tr->offset != RTL_OFFSET_SCALED)
        return p;
    uint32_t prim = h->prim;
    if (prim < g->ntris) {
        const uint32_t *vi = g->tri_info[on->stored].vi;
        rtl_vec3 a = g->vertices[vi[0]], b = g->vertices[vi[1]], c = g->vertices[vi[2]];
        rtl_vec3 q = v3_madd(v3_madd(v3_scale(a, RTL_R(1.0) - h->u - h->v), b, h->u), c, h->v);
        a = to_world(on, a), b = to_world(on, b), c = to_world(on, c);
        *size = rtl_maxf(max_abs(a), rtl_maxf(max_abs(b), max_abs(c)));
        return to_world(on, q);
    }
    if (prim < g->ntris + g->nspheres) {
        const rtl_sphere_geom *s = &g->spheres[prim - g->ntris];
        rtl_vec3 local = on->xform ? rtl_xform_point_in(on->xform, p, on->time) : p;
        rtl_vec3 r = v3_sub(local, s->c);
        rtl_real l = v3_len(r);
        rtl_vec3 c = to_world(on, s->c), top = to_world(on, v3_add(s->c, v3(s->r, s->r, s->r)));
        *size = rtl_maxf(max_abs(c), max_abs(top)) + (on->xform ? max_abs(v3_sub(top, c)) : s->r);
        return l > RTL_R(0.0) ? to_world(on, v3_madd(s->c, r, s->r / l)) : p;
    }
    const rtl_plane_geom *pl = &g->planes[prim - g->ntris - g->nspheres];
    p = v3_madd(p, pl->n, -v3_dot(v3_sub(p, pl->p), pl->n));
    *size = rtl_maxf(max_abs(pl->p), max_abs(p));
    return p;
}

/* The material of primitive prim. */
static const rtl_material *hit_material(const rtl_tracer *tr, const hit_on *on, uint32_t prim)
{
    const rtl_geometry *g = tr->geom;
    uint32_t m = prim < g->ntris                 ? on->inst->material
                 : prim < g->ntris + g->nspheres ? g->sphere_material[prim - g->ntris]
                                                 : g->plane_material[prim - g->ntris - g->nspheres];
    return &tr->scene->materials[m];
}

/* The object behind a hit (textured scenes only). */
static uint32_t hit_object(const rtl_geometry *g, const hit_on *on, uint32_t prim)
{
    return prim < g->ntris                 ? g->instance_object[on->inst - g->instances]
           : prim < g->ntris + g->nspheres ? g->sphere_object[prim - g->ntris]
                                           : g->plane_object[prim - g->ntris - g->nspheres];
}

/* pbrt's dp/du, dp/dv from the corners' positions and coordinates; a
 * triangle whose coordinates are degenerate gets its edges. */
static void tri_derivatives(rtl_vec3 p[3], const rtl_real uv[3][2], rtl_vec3 *dpdu, rtl_vec3 *dpdv)
{
    rtl_real du02 = uv[0][0] - uv[2][0], dv02 = uv[0][1] - uv[2][1];
    rtl_real du12 = uv[1][0] - uv[2][0], dv12 = uv[1][1] - uv[2][1];
    rtl_real det = du02 * dv12 - dv02 * du12;
    rtl_vec3 dp02 = v3_sub(p[0], p[2]), dp12 = v3_sub(p[1], p[2]);
    if (rtl_fabs(det) < RTL_R(1e-12)) {
        *dpdu = v3_sub(p[1], p[0]), *dpdv = v3_sub(p[2], p[0]);
        return;
    }
    rtl_real inv = RTL_R(1.0) / det;
    *dpdu = v3_scale(v3_sub(v3_scale(dp02, dv12), v3_scale(dp12, dv02)), inv);
    *dpdv = v3_scale(v3_sub(v3_scale(dp12, du02), v3_scale(dp02, du12)), inv);
}

/* A triangle's coordinates: its corners' interpolated (barycentric
 * (0, 0), (1, 0), (0, 1) for corners without), the derivatives in the
 * world. */
static void tri_uv(const rtl_tracer *tr, const rtl_hit *h, const hit_on *on, rtl_surface *s)
{
    const rtl_geometry *g = tr->geom;
    const uint32_t *vi = g->tri_info[on->stored].vi;
    const rtl_real *uvs = tr->scene->uv;
    rtl_real uv[3][2] = {{0, 0}, {1, 0}, {0, 1}};
    for (int k = 0; g->tri_uv && k < 3; k++) {
        uint32_t t = g->tri_uv[on->stored].ti[k];
        if (t != UINT32_MAX)
            uv[k][0] = uvs[2 * (size_t)t], uv[k][1] = uvs[2 * (size_t)t + 1];
    }
    rtl_real w0 = RTL_R(1.0) - h->u - h->v;
    s->u = w0 * uv[0][0] + h->u * uv[1][0] + h->v * uv[2][0];
    s->v = w0 * uv[0][1] + h->u * uv[1][1] + h->v * uv[2][1];
    rtl_vec3 p[3] = {g->vertices[vi[0]], g->vertices[vi[1]], g->vertices[vi[2]]};
    tri_derivatives(p, uv, &s->dpdu, &s->dpdv);
    if (on->xform)
        s->dpdu = rtl_affine_dir(&on->xform->to_world, s->dpdu), s->dpdv = rtl_affine_dir(&on->xform->to_world, s->dpdv);
}

/* The course's spherical mapping in the sphere's own space (the file's
 * centre and radius): theta from +y, phi = atan2(z, x), u = (pi - phi) /
 * 2 pi, v = theta / pi; derivatives carried to the world by M. */
static void sphere_uv(const struct rtl_scene *sc, const rtl_object *o, rtl_surface *s)
{
    const rtl_sphere_geom *sp = &sc->spheres[o->shape];
    rtl_vec3 d = v3_sub(rtl_xform_point_in(s->frame, s->p, s->time), sp->c);
    const rtl_real pi = RTL_R(3.14159265358979324);
    rtl_real y = d.y / sp->r, rho = rtl_sqrt(d.x * d.x + d.z * d.z);
    rtl_real theta = rtl_acos(y < -1 ? -1 : y > 1 ? 1 : y), phi = rtl_atan2(d.z, d.x);
    s->u = (pi - phi) / (2 * pi), s->v = theta / pi;
    rtl_vec3 dpdu = v3_scale(v3(d.z, 0, -d.x), 2 * pi), dpdv = v3(0, -rho * pi, 0);
    if (rho > RTL_R(0.0))
        dpdv = v3_scale(v3(d.y * d.x / rho, -rho, d.y * d.z / rho), pi);
    s->dpdu = rtl_affine_dir(&s->frame->to_world, dpdu), s->dpdv = rtl_affine_dir(&s->frame->to_world, dpdv);
}

/* How far the hit point moves on its tangent plane from one pixel to the
 * next, dp/dx and dp/dy: the rays from the eye through the pixel beside
 * and below the one that sees p, met with that plane (pbrt's ray
 * differentials), scaled by the share of the pixel a sample stands for.
 * Exact for a pinhole camera's rays; a point that a
 * bounce reached is taken as the camera would see it directly (pbrt-v4's
 * Camera::Approximate_dp_dxy does the same for every depth); a lens's
 * spread is not counted. */
static void footprint(const rtl_camera *cam, rtl_real scale, rtl_surface *s)
{
    s->dpdx = s->dpdy = v3(0, 0, 0);
    rtl_vec3 d = v3_sub(s->p, cam->e);
    rtl_real ahead = -v3_dot(d, cam->w), along = v3_dot(s->ng, d);
    if (!(ahead > RTL_R(0.0)) || along == RTL_R(0.0))
        return;
    rtl_vec3 q = v3_scale(d, cam->dist / ahead); /* where the ray crosses the image window */
    rtl_vec3 step[2] = {v3_scale(cam->u, scale * (cam->r - cam->l) / (rtl_real)cam->width),
                        v3_scale(cam->v, -scale * (cam->t - cam->b) / (rtl_real)cam->height)};
    rtl_vec3 *out[2] = {&s->dpdx, &s->dpdy};
    for (int k = 0; k < 2; k++) {
        rtl_vec3 dk = v3_add(q, step[k]);
        rtl_real den = v3_dot(s->ng, dk);
        if (rtl_fabs(den) > RTL_R(1e-12) * v3_len(dk))
            *out[k] = v3_sub(v3_madd(cam->e, dk, along / den), s->p);
    }
}

/* What textures read at a hit on a textured object. Not inlined: in
 * rtl_surface_at it made every untextured hit's set-up 14 % more
 * instructions (callgrind, cornellbox_recursive). */
static __attribute__((noinline)) void texture_point(const rtl_tracer *tr, const rtl_hit *h, const hit_on *on, rtl_surface *s)
{
    const rtl_geometry *g = tr->geom;
    const rtl_object *o = &tr->scene->objects[s->object];
    if (!o->ntextures)
        return;
    s->frame = &g->frames[s->object];
    if (tr->camera && rtl_textures_read_footprint(tr->scene, s->object))
        footprint(tr->camera, tr->footprint_scale, s);
    else
        s->dpdx = s->dpdy = v3(0, 0, 0);
    s->u = s->v = RTL_R(0.0);
    s->dpdu = s->dpdv = v3(0, 0, 0);
    if (h->prim < g->ntris)
        tri_uv(tr, h, on, s);
    else if (h->prim < g->ntris + g->nspheres)
        sphere_uv(tr->scene, o, s);
    else
        v3_basis(s->ng, &s->dpdu, &s->dpdv); /* a plane: no coordinates, a frame for Perlin bumps */
}

/* Filled in place: returned, the struct was built on the stack and
 * copied out (texture_point takes its address), 160 bytes a hit. */
void rtl_surface_at(const rtl_tracer *tr, const rtl_ray *ray, const rtl_hit *h, rtl_surface *s)
{
    hit_on on = hit_target(tr->geom, h, ray->time);
    s->time = ray->time;
    s->depth = 0;
    s->p = hit_point(tr, ray, h, &on, &s->size);
    s->wo = rtl_shading_normalize(tr, v3_neg(ray->d));
    rtl_vec3 ng, ns;
    hit_normals(tr, h, &on, s->p, &ng, &ns);
    s->material = hit_material(tr, &on, h->prim);
    s->frame = NULL;
    s->prim = h->prim;
    s->instance = on.inst ? (int32_t)(on.inst - tr->geom->instances) : -1;
    s->mesh = on.inst ? (int32_t)on.inst->mesh : -1;
    /* Shade the side the ray came from: both normals turn towards it. */
    int front = v3_dot(ng, s->wo) >= RTL_R(0.0);
    if (!front && (tr->bugs & RTL_BUG_NO_NORMAL_FLIP) && s->material->specular &&
        (s->material->specular->flags & RTL_BSDF_TRANSMITS))
        front = 1; /* the bug: a ray inside glass is treated as entering it */
    s->front = front;
    s->ng = front ? ng : v3_neg(ng);
    s->n = front ? ns : v3_neg(ns);
    if (tr->geom->instance_object)
        s->object = hit_object(tr->geom, &on, h->prim);
    if (tr->geom->frames)
        texture_point(tr, h, &on, s);
}

static rtl_query query_for(const rtl_tracer *tr, const rtl_ray *ray, rtl_ray_kind kind, rtl_real tmax)
{
    int cull = tr->cull == RTL_CULL_ALL || (tr->cull == RTL_CULL_PRIMARY && kind == RTL_RAY_PRIMARY);
    RTL_COUNT(tr->counters, rays[kind], 1);
    rtl_query q;
    q.tmin = RTL_R(0.0), q.tmax = tmax, q.cull = cull, q.counters = tr->counters;
    /* The shear is left unset unless it is used: this runs for every ray. */
    if ((q.watertight = tr->tri_test == RTL_TRI_WATERTIGHT))
        q.shear = rtl_tri_shear_make(ray);
    return q;
}

static void log_ray(rtl_ray_log *log, const rtl_ray *ray, rtl_ray_kind kind, int found, const rtl_hit *hit)
{
    if (log->n == log->cap) {
        size_t cap = log->cap ? 2 * log->cap : 1024;
        rtl_ray_record *at = realloc(log->at, cap * sizeof *at);
        if (!at) {
            log->failed = 1;
            return;
        }
        log->at = at, log->cap = cap;
    }
    rtl_ray_record *r = &log->at[log->n++];
    memset(r, 0, sizeof *r);
    r->ray = *ray, r->kind = kind, r->found = found;
    if (found && hit)
        r->hit = *hit;
}

static inline int closest_unlogged(const rtl_tracer *tr, const rtl_ray *ray, rtl_ray_kind kind, rtl_hit *hit)
{
    rtl_query q = query_for(tr, ray, kind, INFINITY);
    return rtl_accel_closest(tr->accel, ray, &q, hit);
}

/* A logged query is out of line (logged_closest, logged_blocked), so that
 * an unlogged one keeps nothing across its call of the structure: no
 * registers saved and restored around every single ray. */
static __attribute__((noinline)) int logged_closest(const rtl_tracer *tr, const rtl_ray *ray, rtl_ray_kind kind,
                                                    rtl_hit *hit)
{
    int found = closest_unlogged(tr, ray, kind, hit);
    log_ray(tr->log, ray, kind, found, hit);
    return found;
}

int rtl_closest_hit(const rtl_tracer *tr, const rtl_ray *ray, rtl_ray_kind kind, rtl_hit *hit)
{
    return tr->log ? logged_closest(tr, ray, kind, hit) : closest_unlogged(tr, ray, kind, hit);
}

/* The segment is closed at the light: a surface through the light blocks
 * it, as in the course's renders (hw2 mirror_room has a light on its
 * ceiling plane, and its reference shows no light from it). */
#define SEGMENT_END rtl_next_up(RTL_R(1.0))

static inline int blocked_unlogged(const rtl_tracer *tr, const rtl_ray *r, rtl_ray_kind kind)
{
    rtl_query q = query_for(tr, r, kind, SEGMENT_END);
    return rtl_accel_any(tr->accel, r, &q);
}

static __attribute__((noinline)) int logged_blocked(const rtl_tracer *tr, const rtl_ray *r, rtl_ray_kind kind)
{
    int blocked = blocked_unlogged(tr, r, kind);
    log_ray(tr->log, r, kind, blocked, NULL);
    return blocked;
}

/* Whether the segment r->o to r->o + r->d is blocked, counted and logged. */
static int segment_blocked(const rtl_tracer *tr, const rtl_ray *r, rtl_ray_kind kind)
{
    return tr->log ? logged_blocked(tr, r, kind) : blocked_unlogged(tr, r, kind);
}

int rtl_occluded(const rtl_tracer *tr, rtl_vec3 from, rtl_vec3 to, rtl_real time, rtl_ray_kind kind)
{
    rtl_ray r = {from, v3_sub(to, from), time};
    return segment_blocked(tr, &r, kind);
}

static void log_rays(const rtl_tracer *tr, const rtl_ray *rays, unsigned active, rtl_ray_kind kind, unsigned found,
                     const rtl_hit *hits)
{
    for (unsigned m = active; tr->log && m; m &= m - 1) {
        int j = __builtin_ctz(m);
        log_ray(tr->log, &rays[j], kind, (int)(found >> j & 1), hits ? &hits[j] : NULL);
    }
}

/* The watertight test's shear is a ray's own: its packets go a ray at a
 * time. */
unsigned rtl_closest_hits(const rtl_tracer *tr, const rtl_ray *rays, unsigned active, rtl_ray_kind kind,
                          rtl_hit *hits)
{
    unsigned found = 0;
    if (!active)
        return 0;
    if (tr->tri_test == RTL_TRI_WATERTIGHT) {
        for (unsigned m = active; m; m &= m - 1)
            found |= (unsigned)rtl_closest_hit(tr, &rays[__builtin_ctz(m)], kind, &hits[__builtin_ctz(m)])
                     << __builtin_ctz(m);
        return found;
    }
    rtl_query q = query_for(tr, &rays[__builtin_ctz(active)], kind, INFINITY);
    RTL_COUNT(tr->counters, rays[kind], (uint64_t)rtl_popcount(active) - 1);
    found = rtl_accel_closest_n(tr->accel, rays, active, &q, hits);
    log_rays(tr, rays, active, kind, found, hits);
    return found;
}

unsigned rtl_occluded_n(const rtl_tracer *tr, const rtl_ray *rays, unsigned active, rtl_ray_kind kind)
{
    unsigned hit = 0;
    if (!active)
        return 0;
    if (tr->tri_test == RTL_TRI_WATERTIGHT) {
        for (unsigned m = active; m; m &= m - 1)
            hit |= (unsigned)segment_blocked(tr, &rays[__builtin_ctz(m)], kind) << __builtin_ctz(m);
        return hit;
    }
    rtl_query q = query_for(tr, &rays[__builtin_ctz(active)], kind, SEGMENT_END);
    RTL_COUNT(tr->counters, rays[kind], (uint64_t)rtl_popcount(active) - 1);
    hit = rtl_accel_any_n(tr->accel, rays, active, &q);
    log_rays(tr, rays, active, kind, hit, NULL);
    return hit;
}

rtl_real rtl_spawn_time_drawn(const rtl_tracer *tr)
{
    rtl_pixel_sampler *ps = tr->sampler;
    return rtl_sample_hash(ps->key, (uint64_t)ps->index << 20 | ps->spawned++, RTL_DIM_TIME);
}


void rtl_surface_sample(const rtl_tracer *tr, const rtl_surface *s, uint32_t slot, rtl_real *a, rtl_real *b)
{
    rtl_surface_sample_part(tr, s, slot, 1, 0, a, b);
}

void rtl_surface_sample_part(const rtl_tracer *tr, const rtl_surface *s, uint32_t slot, uint32_t parts, uint32_t k,
                             rtl_real *a, rtl_real *b)
{
    if (!tr->sampler) {
        *a = *b = RTL_R(0.5);
        return;
    }
    uint32_t dim = rtl_dim_bounce(s->depth, slot, tr->bounce_dims);
    if (parts <= 1) {
        rtl_sample_2d(tr->sampler, dim, a, b);
        return;
    }
    rtl_pixel_sampler part;
    rtl_sampler_split(tr->sampler, parts, k, &part);
    rtl_sample_2d(&part, dim, a, b);
}
