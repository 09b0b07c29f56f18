/* The course's Blinn-Phong BRDF: kd cos(theta_i) + ks max(0, n.h)^p, the
 * light a unit of irradiance from wi sends back along wo (so ks's lobe is
 * not divided by the cosine: the course's formula, not a normalised
 * BRDF). Sampled by the cosine, as a diffuse surface would be (for
 * integrators that sample it; the Whitted one only evaluates it). */
#include "materials/bsdf.h"

#include "math/fast.h"

static rtl_vec3 eval(const rtl_bsdf *b, const rtl_surface *s, rtl_vec3 wi, rtl_real cos_i)
{
    rtl_real spec = RTL_R(0.0);
    /* A material without specular reflectance skips the half vector and
     * the power: ks x (n.h)^p is exactly 0 for it (the power is at most 1). */
    if (b->lobe_ks) {
        rtl_vec3 h = b->fast ? v3_normalize_fast(v3_add(wi, s->wo)) : v3_normalize(v3_add(wi, s->wo));
        rtl_real cos_h = rtl_maxf(RTL_R(0.0), v3_dot(s->n, h));
        spec = b->fast ? rtl_fast_pow(cos_h, b->exponent) : rtl_pow(cos_h, b->exponent);
    }
    return v3_add(v3_scale(b->kd, cos_i), v3_scale(b->ks, spec));
}

static rtl_real pdf(const rtl_bsdf *b, const rtl_surface *s, rtl_vec3 wi)
{
    (void)b;
    rtl_real c = v3_dot(s->n, wi);
    return c > RTL_R(0.0) ? c * RTL_R(0.31830988618379067) : RTL_R(0.0); /* cos / pi */
}

/* Malley's method: a uniform point of the unit disc (concentric map)
 * lifted to the hemisphere about n. */
static int sample(const rtl_bsdf *b, const rtl_surface *s, rtl_medium medium, rtl_real u1, rtl_real u2,
                  rtl_bsdf_sample *out)
{
    rtl_real a = RTL_R(2.0) * u1 - RTL_R(1.0), c = RTL_R(2.0) * u2 - RTL_R(1.0), r, phi;
    const rtl_real quarter_pi = RTL_R(0.78539816339744831);
    if (a == RTL_R(0.0) && c == RTL_R(0.0))
        r = RTL_R(0.0), phi = RTL_R(0.0);
    else if (rtl_fabs(a) > rtl_fabs(c))
        r = a, phi = quarter_pi * (c / a);
    else
        r = c, phi = RTL_R(2.0) * quarter_pi - quarter_pi * (a / c);
    rtl_real x = r * rtl_cos(phi), y = r * rtl_sin(phi), z = rtl_sqrt(rtl_maxf(RTL_R(0.0), RTL_R(1.0) - x * x - y * y));
    rtl_vec3 t, bt;
    v3_basis(s->n, &t, &bt);
    rtl_vec3 wi = v3_madd(v3_madd(v3_scale(s->n, z), t, x), bt, y);
    rtl_real p = pdf(b, s, wi);
    if (!(p > RTL_R(0.0)))
        return 0;
    rtl_vec3 f = eval(b, s, wi, z);
    *out = (rtl_bsdf_sample){wi, v3_scale(f, RTL_R(1.0) / p), RTL_R(1.0), p, RTL_R(0.0), RTL_RAY_REFLECTION, medium};
    return 1;
}

const rtl_bsdf_type rtl_bsdf_blinn_phong = {
    .name = "blinn-phong",
    .description = "the course's Blinn-Phong: kd cos + ks max(0, n.h)^PhongExponent",
    .flags = 0,
    .stage = RTL_STAGE_AMBIENT,
    .eval = eval,
    .sample = sample,
    .pdf = pdf,
};
