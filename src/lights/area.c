/* AreaLight: a square of edge Size centred at Position, facing Normal,
 * of Radiance on both its sides (the course's rule), sampled uniformly by
 * area. */
#include "lights/light.h"

#include "parse/json_read.h"
#include "render/milestones.h"

static int parse(rtl_json *p, const cJSON *l, const char *path, rtl_light *a)
{
    static const char *const known[] = {"_id", "Position", "Normal", "Size", "Radiance", NULL};
    if (!rtl_json_expect_object(p, l, path) || !rtl_json_check_keys(p, l, path, "AreaLight", known) ||
        !rtl_json_get_vec3(p, l, path, "Position", &a->position, NULL) ||
        !rtl_json_get_vec3(p, l, path, "Normal", &a->normal, NULL) ||
        !rtl_json_get_float(p, l, path, "Size", &a->size, NULL) ||
        !rtl_json_get_vec3(p, l, path, "Radiance", &a->radiance, NULL))
        return 0;
    rtl_json_path sub;
    if (!(a->size > 0))
        return rtl_json_join(sub, path, "Size"), rtl_json_fail(p, sub, "must be positive");
    if (!(v3_len(a->normal) > 0))
        return rtl_json_join(sub, path, "Normal"), rtl_json_fail(p, sub, "must not be zero");
    a->normal = v3_normalize(a->normal);
    v3_basis(a->normal, &a->u, &a->v);
    return 1;
}

/* The point (u1, u2) of the square, and its light at p as a point light's
 * intensity over the pdf 1 / Size^2: Radiance * Size^2 * |cos theta_light|
 * (the square lights both of its sides). */
static rtl_light_sample sample(const rtl_light *a, rtl_vec3 p, rtl_vec3 n, rtl_real u1, rtl_real u2,
                               const rtl_light_options *o)
{
    (void)n;
    rtl_vec3 at = v3_madd(v3_madd(a->position, a->u, (u1 - RTL_R(0.5)) * a->size), a->v, (u2 - RTL_R(0.5)) * a->size);
    rtl_vec3 to_surface = v3_sub(p, at);
    rtl_real d = v3_len(to_surface), along = rtl_fabs(v3_dot(a->normal, to_surface));
    rtl_real cos_l = o->bugs & RTL_BUG_AREA_LIGHT_NO_COSINE ? RTL_R(1.0)
                     : d > RTL_R(0.0)                    ? along / d
                                                         : RTL_R(0.0);
    /* By area 1 / Size^2, by solid angle d^2 / (Size^2 cos) = d^3 / (Size^2
     * |n . (p - at)|): a division beside cos_l's, not after it. */
    rtl_real pdf = along > RTL_R(0.0) ? d * d * d / (a->size * a->size * along) : RTL_R(0.0);
    return (rtl_light_sample){rtl_lanes4_of(at), rtl_lanes4_with(v3_scale(a->radiance, a->size * a->size * cos_l), pdf)};
}

static rtl_real pdf(const rtl_light *a, rtl_vec3 p, rtl_vec3 n, rtl_vec3 at, rtl_vec3 nl, const rtl_light_options *o)
{
    (void)n, (void)nl, (void)o;
    rtl_vec3 to_p = v3_sub(p, at);
    rtl_real d2 = v3_dot(to_p, to_p), c = rtl_fabs(v3_dot(a->normal, to_p));
    return c > RTL_R(0.0) ? d2 * rtl_sqrt(d2) / (a->size * a->size * c) : RTL_R(0.0);
}

const rtl_light_type rtl_light_area = {
    .key = "AreaLight",
    .description = "a square of edge Size at Position facing Normal, of Radiance on both sides, sampled by area",
    .flags = 0,
    .dims = 1,
    .parse = parse,
    .sample = sample,
    .pdf = pdf,
};
