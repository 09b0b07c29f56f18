#include "render/trace.h"

#include "materials/shading.h"

/* Geometric and shading normals of the hit, both unit and outward as the
 * geometry defines them (triangle winding, sphere outside, plane Normal). */
static void hit_normals(const rtl_tracer *tr, const rtl_hit *h, rtl_vec3 p, rtl_vec3 *ng, rtl_vec3 *ns)
{
    const struct rtl_scene *sc = tr->scene;
    uint32_t prim = h->prim;
    if (prim < sc->ntris) {
        *ng = v3_normalize(rtl_tri_normal(&sc->tris[prim]));
        *ns = *ng;
        const rtl_tri_info *ti = &sc->tri_info[prim];
        if (sc->objects[ti->object].smooth && tr->stage >= RTL_STAGE_SMOOTH) {
            /* The cross-mesh bug reads one normal per vertex instead. */
            const rtl_vec3 *nv = tr->bugs & RTL_BUG_CROSS_MESH_NORMALS ? sc->cross_normals : sc->normals;
            const uint32_t *ix = tr->bugs & RTL_BUG_CROSS_MESH_NORMALS ? ti->vi : ti->ni;
            rtl_vec3 n = v3_scale(nv[ix[0]], 1.0f - h->u - h->v);
            n = v3_madd(n, nv[ix[1]], h->u);
            n = v3_madd(n, nv[ix[2]], h->v);
            if (v3_len(n) > 0.0f)
                *ns = v3_normalize(n);
        }
    } else if (prim < sc->ntris + sc->nspheres) {
        const rtl_sphere_geom *s = &sc->spheres[prim - sc->ntris];
        *ng = *ns = v3_scale(v3_sub(p, s->c), 1.0f / s->r);
    } else {
        *ng = *ns = sc->planes[prim - sc->ntris - sc->nspheres].n;
    }
}

static float max_abs(rtl_vec3 a) { return rtl_maxf(fabsf(a.x), rtl_maxf(fabsf(a.y), fabsf(a.z))); }

/* The hit point. o + t d carries the rounding of t times |d| and of |o|,
 * which a far camera makes larger than a small object; the scaled offset
 * needs a point whose error is a few ulps of the primitive's coordinates,
 * so it gets one rebuilt from the primitive, as pbrt does, and *size, the
 * magnitude of those coordinates. */
static rtl_vec3 hit_point(const rtl_tracer *tr, const rtl_ray *ray, const rtl_hit *h, float *size)
{
    const struct rtl_scene *sc = tr->scene;
    rtl_vec3 p = rtl_ray_at(ray, h->t);
    *size = 0.0f;
    if (tr->offset != RTL_OFFSET_SCALED)
        return p;
    uint32_t prim = h->prim;
    if (prim < sc->ntris) {
        const uint32_t *vi = sc->tri_info[prim].vi;
        rtl_vec3 a = sc->vertices[vi[0]], b = sc->vertices[vi[1]], c = sc->vertices[vi[2]];
        *size = rtl_maxf(max_abs(a), rtl_maxf(max_abs(b), max_abs(c)));
        return v3_madd(v3_madd(v3_scale(a, 1.0f - h->u - h->v), b, h->u), c, h->v);
    }
    if (prim < sc->ntris + sc->nspheres) {
        const rtl_sphere_geom *s = &sc->spheres[prim - sc->ntris];
        rtl_vec3 r = v3_sub(p, s->c);
        float l = v3_len(r);
        *size = max_abs(s->c) + s->r;
        return l > 0.0f ? v3_madd(s->c, r, s->r / l) : p;
    }
    const rtl_plane_geom *pl = &sc->planes[prim - sc->ntris - sc->nspheres];
    p = v3_madd(p, pl->n, -v3_dot(v3_sub(p, pl->p), pl->n));
    *size = rtl_maxf(max_abs(pl->p), max_abs(p));
    return p;
}

rtl_surface rtl_surface_at(const rtl_tracer *tr, const rtl_ray *ray, const rtl_hit *h)
{
    const struct rtl_scene *sc = tr->scene;
    rtl_surface s;
    s.p = hit_point(tr, ray, h, &s.size);
    s.wo = v3_normalize(v3_neg(ray->d));
    rtl_vec3 ng, ns;
    hit_normals(tr, h, s.p, &ng, &ns);
    s.material = &sc->materials[sc->objects[rtl_prim_object(sc, h->prim)].material];
    /* Shade the side the ray came from: both normals turn towards it. */
    s.front = v3_dot(ng, s.wo) >= 0.0f;
    if (!s.front && (tr->bugs & RTL_BUG_NO_NORMAL_FLIP) && s.material->kind == RTL_MAT_DIELECTRIC)
        s.front = 1; /* the bug: a ray inside glass is treated as entering it */
    s.ng = s.front ? ng : v3_neg(ng);
    s.n = s.front ? ns : v3_neg(ns);
    return s;
}

static rtl_query query_for(const rtl_tracer *tr, const rtl_ray *ray, rtl_ray_kind kind, float tmax)
{
    int cull = tr->cull == RTL_CULL_ALL || (tr->cull == RTL_CULL_PRIMARY && kind == RTL_RAY_PRIMARY);
    RTL_COUNT(tr->counters, rays[kind], 1);
    rtl_query q;
    q.tmin = 0.0f, q.tmax = tmax, q.cull = cull, q.counters = tr->counters;
    /* The shear is left unset unless it is used: this runs for every ray. */
    if ((q.watertight = tr->tri_test == RTL_TRI_WATERTIGHT))
        q.shear = rtl_tri_shear_make(ray);
    return q;
}

int rtl_closest_hit(const rtl_tracer *tr, const rtl_ray *ray, rtl_ray_kind kind, rtl_hit *hit)
{
    rtl_query q = query_for(tr, ray, kind, INFINITY);
    return rtl_accel_closest(tr->accel, tr->scene, ray, &q, hit);
}

rtl_vec3 rtl_trace(const rtl_tracer *tr, const rtl_ray *ray, rtl_ray_kind kind, int depth, rtl_vec3 absorption)
{
    const struct rtl_scene *sc = tr->scene;
    rtl_hit h;
    if (!rtl_closest_hit(tr, ray, kind, &h))
        return sc->background;
    if (tr->stage == RTL_STAGE_HIT)
        return v3(255.0f, 255.0f, 255.0f);
    rtl_surface s = rtl_surface_at(tr, ray, &h);
    rtl_vec3 c = rtl_shade(tr, &s, depth, absorption);
    if (absorption.x != 0.0f || absorption.y != 0.0f || absorption.z != 0.0f) {
        /* Beer's law over the distance travelled inside the medium. */
        float dist = h.t * v3_len(ray->d);
        c = v3_mul(c, v3(expf(-absorption.x * dist), expf(-absorption.y * dist), expf(-absorption.z * dist)));
    }
    return c;
}

int rtl_occluded(const rtl_tracer *tr, rtl_vec3 from, rtl_vec3 to)
{
    rtl_ray r = {from, v3_sub(to, from)};
    rtl_query q = query_for(tr, &r, RTL_RAY_SHADOW, 1.0f);
    return rtl_accel_any(tr->accel, tr->scene, &r, &q);
}

rtl_ray rtl_spawn_ray(const rtl_tracer *tr, const rtl_surface *s, rtl_vec3 dir)
{
    float side = v3_dot(dir, s->ng) >= 0.0f ? 1.0f : -1.0f;
    if (tr->offset == RTL_OFFSET_SCALED)
        return (rtl_ray){rtl_offset_scaled(s->p, v3_scale(s->ng, side), s->size), dir};
    return (rtl_ray){v3_madd(s->p, s->ng, side * tr->scene->shadow_eps), dir};
}
