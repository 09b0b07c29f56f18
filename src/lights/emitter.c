/* Emitting objects as lights (homework 6): a LightMesh (or an instance
 * of one) and a LightSphere light the scene from their surfaces, of their
 * Radiance, and rays that meet them see it (the integrators add a hit's
 * material emission). Their light entries are made from the objects
 * (parse/objects.c), in world space at time 0 (a moving emitter is
 * refused). A mesh is sampled uniformly by area (a triangle by its area,
 * then a point uniform on it) and emits from both sides, as the course's
 * AreaLight does; a sphere by the solid angle it subtends from the
 * shading point (a point uniform on its area from inside it). A shadow
 * ray ends ShadowRayEpsilon off the emitter, so that its own surface does
 * not block it. */
#include <math.h>
#include <stdlib.h>

#include "lights/light.h"
#include "math/mat4.h"
#include "render/milestones.h"
#include "sample/distribution.h"
#include "sample/warp.h"
#include "scene/scene.h"

#define FOUR_PI RTL_R(12.566370614359172)

int rtl_light_of_mesh(rtl_light *l, const struct rtl_scene *s, uint32_t object, const rtl_mat4 *m, const char **why)
{
    const rtl_object *o = &s->objects[object];
    const rtl_mesh *mesh = &s->meshes[o->shape];
    l->type = &rtl_light_mesh;
    l->radiance = s->materials[o->material].emission;
    l->eps = s->shadow_eps;
    l->ntris = mesh->count;
    l->tris = malloc(((size_t)mesh->count * RTL_LIGHT_TRI_REALS + 1) * sizeof *l->tris);
    float *areas = malloc(((size_t)mesh->count + 1) * sizeof *areas);
    if (!l->tris || !areas) {
        free(areas);
        return *why = "out of memory for its triangles", 0;
    }
    l->area = 0;
    rtl_vec3 centroid = v3(0, 0, 0);
    for (uint32_t t = 0; t < mesh->count; t++) {
        const rtl_tri_info *ti = &s->tri_info[mesh->first + t];
        rtl_vec3 v[3];
        for (int k = 0; k < 3; k++) {
            v[k] = rtl_mat4_point(m, s->vertices[ti->vi[k]]);
            rtl_real *c = l->tris + (size_t)t * RTL_LIGHT_TRI_REALS + k * 3;
            c[0] = v[k].x, c[1] = v[k].y, c[2] = v[k].z;
        }
        rtl_vec3 cross = v3_cross(v3_sub(v[1], v[0]), v3_sub(v[2], v[0])), nt = v3_normalize(cross);
        rtl_real *c = l->tris + (size_t)t * RTL_LIGHT_TRI_REALS + 9;
        c[0] = nt.x, c[1] = nt.y, c[2] = nt.z;
        rtl_real a = RTL_R(0.5) * v3_len(cross);
        areas[t] = (float)a;
        l->area += a;
        centroid = v3_madd(centroid, v3_add(v3_add(v[0], v[1]), v[2]), a / RTL_R(3.0));
    }
    l->position = l->area > RTL_R(0.0) ? v3_scale(centroid, RTL_R(1.0) / l->area) : centroid;
    l->size = RTL_R(0.0);
    l->dist = rtl_distribution2d_make(areas, (int)mesh->count, 1);
    free(areas);
    if (!l->dist)
        return *why = "it has no area to emit from", 0;
    return 1;
}

int rtl_light_of_sphere(rtl_light *l, const struct rtl_scene *s, uint32_t object, const rtl_mat4 *m, const char **why)
{
    const rtl_object *o = &s->objects[object];
    const rtl_sphere_geom *sp = &s->spheres[o->shape];
    l->type = &rtl_light_sphere;
    l->radiance = s->materials[o->material].emission;
    l->eps = s->shadow_eps;
    /* A sphere under a similarity stays a sphere; under any other
     * transform an ellipsoid, which this light does not sample. */
    rtl_real len[3];
    for (int k = 0; k < 3; k++)
        len[k] = v3_len(rtl_mat4_dir(m, v3(k == 0, k == 1, k == 2)));
    rtl_real lo = rtl_fmin(len[0], rtl_fmin(len[1], len[2])), hi = rtl_fmax(len[0], rtl_fmax(len[1], len[2]));
    if (!(hi <= lo * RTL_R(1.0001)))
        return *why = "not supported: a LightSphere scaled unevenly (an ellipsoid)", 0;
    l->position = rtl_mat4_point(m, sp->c);
    l->size = sp->r * lo;
    return 1;
}

/* A pdf by area at `at` (normal n) as one by solid angle seen from p:
 * times d^2 / |cos|; 0 where the light is seen edge on. */
static rtl_real area_to_solid_angle(rtl_real pdf_area, rtl_vec3 n, rtl_vec3 at, rtl_vec3 p)
{
    rtl_vec3 to_p = v3_sub(p, at);
    rtl_real d2 = v3_dot(to_p, to_p), c = rtl_fabs(v3_dot(n, to_p));
    return c > RTL_R(0.0) ? pdf_area * d2 * rtl_sqrt(d2) / c : RTL_R(0.0);
}

/* An area sample's two terms, the way to p worked out once (one square
 * root, where the two apart took two): into *cos_l the |cos| between the
 * emitter's normal n at `at` and the way to p (0 at p), by which its
 * light falls off from either side, and into *pdf area_to_solid_angle's
 * pdf. Returns n . (p - at), the side of the emitter p is on. */
static rtl_real area_terms(rtl_real pdf_area, rtl_vec3 n, rtl_vec3 at, rtl_vec3 p, rtl_real *cos_l, rtl_real *pdf)
{
    rtl_vec3 to_p = v3_sub(p, at);
    rtl_real d2 = v3_dot(to_p, to_p), d = rtl_sqrt(d2), side = v3_dot(n, to_p), c = rtl_fabs(side);
    *cos_l = d > RTL_R(0.0) ? c / d : RTL_R(0.0);
    *pdf = c > RTL_R(0.0) ? pdf_area * d2 * d / c : RTL_R(0.0);
    return side;
}

/* ---- a mesh --------------------------------------------------------------- */

static rtl_light_sample mesh_sample(const rtl_light *l, rtl_vec3 p, rtl_vec3 n, rtl_real u1, rtl_real u2,
                                    const rtl_light_options *o)
{
    (void)n, (void)o;
    rtl_real u, v, density;
    rtl_distribution2d_sample(l->dist, u1, u2, &u, &v, &density);
    uint32_t t = (uint32_t)(u * (rtl_real)l->ntris);
    t = t < l->ntris ? t : l->ntris - 1;
    rtl_real f = u * (rtl_real)l->ntris - (rtl_real)t, r = rtl_sqrt(rtl_fmax(RTL_R(0.0), f));
    const rtl_real *c = l->tris + (size_t)t * RTL_LIGHT_TRI_REALS;
    rtl_vec3 a = v3(c[0], c[1], c[2]), b = v3(c[3], c[4], c[5]), d = v3(c[6], c[7], c[8]), nt = v3(c[9], c[10], c[11]);
    /* A point uniform on the triangle: barycentrics (1 - r, v r, ...). */
    rtl_vec3 at = v3_add(v3_add(v3_scale(a, RTL_R(1.0) - r), v3_scale(b, v * r)), v3_scale(d, r - v * r));
    rtl_real cos_l, pdf, side = area_terms(RTL_R(1.0) / l->area, nt, at, p, &cos_l, &pdf);
    at = v3_madd(at, nt, side >= RTL_R(0.0) ? l->eps : -l->eps);
    return (rtl_light_sample){rtl_lanes4_of(at), rtl_lanes4_with(v3_scale(l->radiance, l->area * cos_l), pdf)};
}

static rtl_real mesh_pdf(const rtl_light *l, rtl_vec3 p, rtl_vec3 n, rtl_vec3 at, rtl_vec3 nl, const rtl_light_options *o)
{
    (void)n, (void)o;
    return area_to_solid_angle(RTL_R(1.0) / l->area, nl, at, p);
}

static void mesh_release(rtl_light *l)
{
    free(l->tris);
    rtl_distribution2d_free(l->dist);
    l->tris = NULL, l->dist = NULL;
}

const rtl_light_type rtl_light_mesh = {
    .key = "LightMesh",
    .description = "an emitting mesh (Objects.LightMesh, or an instance of one): both sides, sampled by area",
    .flags = RTL_LIGHT_OBJECT,
    .stage = 0,
    .dims = 1,
    .sample = mesh_sample,
    .pdf = mesh_pdf,
    .release = mesh_release,
};

/* ---- a sphere ------------------------------------------------------------- */

/* Whether p gets points uniform on the whole sphere rather than in the
 * cone it subtends: inside it, and on it (a shading point of the sphere
 * itself, which rounding puts either side: the cone from just outside is
 * the tangent hemisphere, and its first hits a sliver about p). Sampling
 * by area is right from anywhere; the cone is the better choice only
 * from well outside. */
static int sphere_by_area(rtl_real d2, rtl_real r2) { return d2 <= r2 * RTL_R(1.001); }

static rtl_light_sample sphere_sample(const rtl_light *l, rtl_vec3 p, rtl_vec3 n, rtl_real u1, rtl_real u2,
                                      const rtl_light_options *o)
{
    (void)n, (void)o;
    rtl_vec3 w = v3_sub(l->position, p);
    rtl_real d2 = v3_dot(w, w), r2 = l->size * l->size;
    if (sphere_by_area(d2, r2)) { /* a point uniform on its whole area */
        rtl_real z = RTL_R(1.0) - RTL_R(2.0) * u1, s = rtl_sqrt(rtl_fmax(RTL_R(0.0), RTL_R(1.0) - z * z));
        rtl_real phi = RTL_R(6.283185307179586) * u2;
        rtl_vec3 nrm = v3(s * rtl_cos(phi), s * rtl_sin(phi), z), at = v3_madd(l->position, nrm, l->size);
        rtl_real cos_l, pdf, side = area_terms(RTL_R(1.0) / (FOUR_PI * r2), nrm, at, p, &cos_l, &pdf);
        at = v3_madd(at, nrm, side >= RTL_R(0.0) ? l->eps : -l->eps); /* towards p */
        return (rtl_light_sample){rtl_lanes4_of(at), rtl_lanes4_with(v3_scale(l->radiance, FOUR_PI * r2 * cos_l), pdf)};
    }
    /* The cone it subtends: cos theta uniform in [cos theta_max, 1]. */
    rtl_real d = rtl_sqrt(d2), cos_max = rtl_sqrt(rtl_fmax(RTL_R(0.0), RTL_R(1.0) - r2 / d2));
    rtl_real c = RTL_R(1.0) - u1 * (RTL_R(1.0) - cos_max), s = rtl_sqrt(rtl_fmax(RTL_R(0.0), RTL_R(1.0) - c * c));
    rtl_real phi = RTL_R(6.283185307179586) * u2;
    rtl_vec3 dir = rtl_warp_to_normal(v3_scale(w, RTL_R(1.0) / d), v3(s * rtl_cos(phi), s * rtl_sin(phi), c));
    rtl_real b = v3_dot(dir, w), disc = rtl_fmax(RTL_R(0.0), b * b - (d2 - r2)), t = b - rtl_sqrt(disc);
    rtl_vec3 at = v3_madd(p, dir, t);
    rtl_real pdf = RTL_R(1.0) / (RTL_R(6.283185307179586) * (RTL_R(1.0) - cos_max));
    at = v3_madd(at, v3_normalize(v3_sub(at, l->position)), l->eps);
    rtl_real t2 = v3_dot(v3_sub(at, p), v3_sub(at, p));
    /* L / pdf as the irradiance of a point light at `at`: L t^2 / pdf. */
    return (rtl_light_sample){rtl_lanes4_of(at), rtl_lanes4_with(v3_scale(l->radiance, t2 / pdf), pdf)};
}

static rtl_real sphere_pdf(const rtl_light *l, rtl_vec3 p, rtl_vec3 n, rtl_vec3 at, rtl_vec3 nl, const rtl_light_options *o)
{
    (void)n, (void)nl, (void)o;
    rtl_vec3 w = v3_sub(l->position, p);
    rtl_real d2 = v3_dot(w, w), r2 = l->size * l->size;
    if (sphere_by_area(d2, r2)) /* uniform by area, its normal the way from the centre */
        return area_to_solid_angle(RTL_R(1.0) / (FOUR_PI * r2), v3_normalize(v3_sub(at, l->position)), at, p);
    rtl_real cos_max = rtl_sqrt(rtl_fmax(RTL_R(0.0), RTL_R(1.0) - r2 / d2));
    return RTL_R(1.0) / (RTL_R(6.283185307179586) * (RTL_R(1.0) - cos_max)); /* the cone's */
}

const rtl_light_type rtl_light_sphere = {
    .key = "LightSphere",
    .description = "an emitting sphere (Objects.LightSphere), sampled by the solid angle it subtends",
    .flags = RTL_LIGHT_OBJECT,
    .stage = 0,
    .dims = 1,
    .sample = sphere_sample,
    .pdf = sphere_pdf,
};
