/* The course's decal modes, each one function below:
 *  replace_kd      kd = the texture's colour
 *  blend_kd        kd = (kd + colour) / 2
 *  replace_ks      ks = colour
 *  replace_all     the hit's colour is the texture's value as radiance,
 *                  unshaded (Normalizer 1 shows an 8-bit image as it is)
 *  replace_normal  a tangent-space normal map: 2 colour - 1 in the frame
 *                  (T, N x T, N), T along dp/du
 *  bump_normal     the normal of the surface displaced by BumpFactor x
 *                  height along it: an image's height by finite
 *                  differences in u and v (pbrt's BumpMap), Perlin noise's
 *                  by its gradient, carried from the object's space to
 *                  the world by M^-T so the bumps turn with the object
 *  replace_background  the image behind camera rays that meet nothing,
 *                  by where they cross the image window, at the same
 *                  scale as replace_all. */
#include "textures/decal.h"

#include "materials/bsdf.h"
#include "scene/scene.h"

/* The normal on the side the geometry's faces: maps are drawn on it. */
static rtl_vec3 outward(const rtl_surface *s) { return s->front ? s->n : v3_neg(s->n); }
static void set_outward(rtl_surface *s, rtl_vec3 n) { s->n = s->front ? n : v3_neg(n); }

static void replace_normal(rtl_surface *s, rtl_vec3 c)
{
    rtl_vec3 n = outward(s), d = v3_sub(s->dpdu, v3_scale(n, v3_dot(s->dpdu, n)));
    if (!(v3_len(d) > RTL_R(0.0)))
        return;
    rtl_vec3 t = v3_normalize(d), b = v3_cross(n, t);
    rtl_vec3 m = v3_add(v3_add(v3_scale(t, 2 * c.x - 1), v3_scale(b, 2 * c.y - 1)), v3_scale(n, 2 * c.z - 1));
    if (v3_len(m) > RTL_R(0.0))
        set_outward(s, v3_normalize(m));
}

static void bump(rtl_surface *s, const rtl_texture *t, const rtl_texture_at *at)
{
    rtl_height_gradient g = t->type->height(t, at);
    rtl_vec3 n = outward(s), m;
    if (g.in_space) {
        /* The gradient of a scalar goes out by M^-T, as normals do. */
        int turn = s->frame && !(at->bugs & RTL_BUG_BUMP_OBJECT_SPACE);
        rtl_vec3 w = v3_scale(turn ? rtl_affine_dir(&s->frame->normals, g.d_dp) : g.d_dp, t->bump_factor);
        m = v3_sub(n, v3_sub(w, v3_scale(n, v3_dot(w, n))));
    } else {
        rtl_vec3 du = v3_madd(s->dpdu, n, t->bump_factor * g.d_du), dv = v3_madd(s->dpdv, n, t->bump_factor * g.d_dv);
        m = v3_cross(du, dv);
        if (v3_dot(m, n) < RTL_R(0.0))
            m = v3_neg(m);
    }
    if (v3_len(m) > RTL_R(0.0))
        set_outward(s, v3_normalize(m));
}

/* du/dx and dv/dx from dp/dx: the least-squares solution of dp/dx =
 * du/dx dp/du + dv/dx dp/dv (pbrt's SurfaceInteraction). */
static void uv_steps(const rtl_surface *s, rtl_vec3 dp, rtl_real *du, rtl_real *dv)
{
    rtl_real a00 = v3_dot(s->dpdu, s->dpdu), a01 = v3_dot(s->dpdu, s->dpdv), a11 = v3_dot(s->dpdv, s->dpdv);
    rtl_real det = a00 * a11 - a01 * a01, b0 = v3_dot(s->dpdu, dp), b1 = v3_dot(s->dpdv, dp);
    *du = *dv = RTL_R(0.0);
    if (!(rtl_fabs(det) > RTL_R(1e-20)))
        return;
    *du = rtl_fabs((a11 * b0 - a01 * b1) / det), *dv = rtl_fabs((a00 * b1 - a01 * b0) / det);
}

int rtl_textures_read_footprint(const struct rtl_scene *sc, uint32_t object)
{
    const rtl_object *o = &sc->objects[object];
    for (int i = 0; i < o->ntextures; i++)
        if (sc->textures[o->texture[i]].image)
            return 1;
    return 0;
}

/* The lookup point: the object-space point and the coordinates; the
 * footprint (add_footprint) only for a texture that reads it. */
static rtl_texture_at lookup_at(const rtl_surface *s, const rtl_bsdf_options *o)
{
    rtl_filter finest = o->stage >= RTL_STAGE_TRILINEAR  ? RTL_FILTER_TRILINEAR
                        : o->stage >= RTL_STAGE_BILINEAR ? RTL_FILTER_BILINEAR
                                                         : RTL_FILTER_NEAREST;
    rtl_real v = o->bugs & RTL_BUG_TEXTURE_V_FLIP ? RTL_R(1.0) - s->v : s->v;
    rtl_vec3 p = s->frame ? rtl_xform_point_in(s->frame, s->p, s->time) : s->p;
    return (rtl_texture_at){p, s->u, v, 0, 0, finest, o->texture_filter - 1, o->bugs};
}

/* The footprint in (u, v): the larger of a pixel's steps along x and y.
 * Only an image reads it (rtl_textures_read_footprint). */
static void add_footprint(const rtl_surface *s, rtl_texture_at *at)
{
    rtl_real dux, dvx, duy, dvy;
    uv_steps(s, s->dpdx, &dux, &dvx);
    uv_steps(s, s->dpdy, &duy, &dvy);
    at->width_u = rtl_maxf(dux, duy), at->width_v = rtl_maxf(dvx, dvy);
}

/* The uv stage: the coordinates as colour, each repeat of the image
 * running from black to full red (u) and green (v). */
static rtl_vec3 uv_colour(const rtl_surface *s)
{
    rtl_real u = s->u - rtl_floor(s->u), v = s->v - rtl_floor(s->v);
    return v3(RTL_R(255.0) * u, RTL_R(255.0) * v, RTL_R(0.0));
}

void rtl_textures_apply(const rtl_bsdf_options *opt, rtl_surface *s, rtl_bsdf *b)
{
    rtl_stage stage = opt->stage;
    if (stage < RTL_STAGE_UV)
        return;
    if (stage == RTL_STAGE_UV) {
        b->replaced = 1, b->replacement = uv_colour(s);
        return;
    }
    const struct rtl_scene *sc = opt->scene;
    const rtl_object *o = &sc->objects[s->object];
    rtl_texture_at at = lookup_at(s, opt);
    int footprint = 0;
    for (int i = 0; i < o->ntextures; i++) {
        const rtl_texture *t = &sc->textures[o->texture[i]];
        if (t->image && !footprint)
            add_footprint(s, &at), footprint = 1;
        switch (t->decal) {
        case RTL_DECAL_REPLACE_KD:
            b->kd = t->type->color(t, &at);
            break;
        case RTL_DECAL_BLEND_KD:
            b->kd = v3_scale(v3_add(b->kd, t->type->color(t, &at)), RTL_R(0.5));
            break;
        case RTL_DECAL_REPLACE_KS:
            b->ks = t->type->color(t, &at);
            b->lobe_ks = stage >= RTL_STAGE_SPECULAR && (b->ks.x != 0 || b->ks.y != 0 || b->ks.z != 0);
            break;
        case RTL_DECAL_REPLACE_ALL:
            b->replaced = 1;
            b->replacement = t->type->color(t, &at);
            break;
        case RTL_DECAL_REPLACE_NORMAL:
            if (stage >= RTL_STAGE_NORMAL_MAP)
                replace_normal(s, t->type->color(t, &at));
            break;
        case RTL_DECAL_BUMP_NORMAL:
            if (stage >= RTL_STAGE_BUMP)
                bump(s, t, &at);
            break;
        default: /* replace_background: never an object's */
            break;
        }
    }
}

int rtl_texture_background(const struct rtl_scene *sc, const rtl_camera *cam, const rtl_ray *r, rtl_vec3 *out)
{
    if (sc->background_texture < 0 || !cam)
        return 0;
    rtl_real ahead = -v3_dot(r->d, cam->w);
    if (!(ahead > RTL_R(0.0)))
        return 0;
    rtl_real x = cam->dist * v3_dot(r->d, cam->u) / ahead, y = cam->dist * v3_dot(r->d, cam->v) / ahead;
    /* Zero widths: the pixel indexes the image directly, with no ray
     * footprint, so a trilinear background falls to bilinear on level 0
     * (an image larger than the film is sampled, not averaged). */
    rtl_texture_at at = {v3(0, 0, 0), (x - cam->l) / (cam->r - cam->l), (cam->t - y) / (cam->t - cam->b), 0, 0,
                         RTL_FILTER_BILINEAR, -1, 0};
    const rtl_texture *t = &sc->textures[sc->background_texture];
    *out = t->type->color(t, &at);
    return 1;
}
