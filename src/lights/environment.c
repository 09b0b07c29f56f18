/* SphericalDirectionalLight: an image all round the scene (a latlong or a
 * light-probe HDR image, lights/environment.h), radiance from every
 * direction: what escaped rays see, and what lights every shading point
 * by one sampled direction per sample (stratified in the light's sampler
 * dimensions), behind a shadow ray that runs past all the geometry.
 * Directions are drawn by the Sampler: cosine (about the normal), uniform
 * (over the hemisphere), or, beyond the course, importance (by the
 * texels' luminance times their solid angle, as pbrt's and Mitsuba's
 * environment lights do). The image is looked up nearest, so that its
 * radiance is piecewise constant over texels, as importance sampling's
 * distribution is. Radiance is the image's value in the 8-bit scale
 * (image/read.h): an HDR image's 1.0 is an 8-bit image's white. */
#include "lights/environment.h"

#include <stdlib.h>
#include <string.h>

#include "lights/light.h"
#include "parse/json_read.h"
#include "render/milestones.h"
#include "sample/distribution.h"
#include "sample/warp.h"
#include "textures/mipmap.h"

#define PI RTL_R(3.14159265358979323846)

void rtl_env_uv(rtl_env_mapping m, rtl_vec3 d, rtl_real *u, rtl_real *v)
{
    if (m == RTL_ENV_LATLONG) {
        *u = (RTL_R(1.0) + rtl_atan2(d.x, -d.z) / PI) * RTL_R(0.5);
        *v = rtl_acos(rtl_fmax(RTL_R(-1.0), rtl_fmin(RTL_R(1.0), d.y))) / PI;
        return;
    }
    rtl_real s = rtl_sqrt(d.x * d.x + d.y * d.y);
    rtl_real r = s > RTL_R(0.0) ? rtl_acos(rtl_fmax(RTL_R(-1.0), rtl_fmin(RTL_R(1.0), -d.z))) / (PI * s) : RTL_R(0.0);
    *u = (RTL_R(1.0) + r * d.x) * RTL_R(0.5);
    *v = (RTL_R(1.0) - r * d.y) * RTL_R(0.5);
}

int rtl_env_dir(rtl_env_mapping m, rtl_real u, rtl_real v, rtl_vec3 *d)
{
    if (m == RTL_ENV_LATLONG) {
        rtl_real phi = PI * (RTL_R(2.0) * u - RTL_R(1.0)), theta = PI * v, st = rtl_sin(theta);
        *d = v3(st * rtl_sin(phi), rtl_cos(theta), -st * rtl_cos(phi));
        return 1;
    }
    rtl_real a = RTL_R(2.0) * u - RTL_R(1.0), b = RTL_R(1.0) - RTL_R(2.0) * v, r = rtl_sqrt(a * a + b * b);
    if (r > RTL_R(1.0))
        return 0;
    rtl_real theta = PI * r, st = rtl_sin(theta);
    *d = r > RTL_R(0.0) ? v3(st * a / r, st * b / r, -rtl_cos(theta)) : v3(0, 0, -1);
    return 1;
}

rtl_real rtl_env_jacobian(rtl_env_mapping m, rtl_real u, rtl_real v)
{
    if (m == RTL_ENV_LATLONG) /* d omega = sin theta d theta d phi; theta = pi v, phi = 2 pi u */
        return RTL_R(2.0) * PI * PI * rtl_sin(PI * v);
    /* d omega = sin(pi r) pi dr dphi over the disc's r dr dphi, which is
     * 4 du dv of the image. */
    rtl_real a = RTL_R(2.0) * u - RTL_R(1.0), b = RTL_R(1.0) - RTL_R(2.0) * v, r = rtl_sqrt(a * a + b * b);
    if (r > RTL_R(1.0))
        return RTL_R(0.0);
    return RTL_R(4.0) * PI * (r > RTL_R(1e-6) ? rtl_sin(PI * r) / r : PI);
}

static rtl_vec3 radiance(const rtl_light *l, rtl_vec3 d, const rtl_light_options *o)
{
    rtl_real u, v;
    rtl_env_uv((rtl_env_mapping)l->mapping, d, &u, &v);
    if (o->bugs & RTL_BUG_ENV_FLIP_U)
        u = RTL_R(1.0) - u;
    return rtl_mipmap_nearest(l->image, 0, u, v);
}

/* Each texel's luminance (Rec. 709) times its solid angle: the weights
 * importance sampling draws texels by. (A texel's solid angle is taken
 * at its centre; within it, directions are drawn uniformly in (u, v),
 * whose exact Jacobian the pdf divides by.) */
int rtl_env_prepare(rtl_light *l)
{
    const rtl_mip_level *im = &l->image->level[0];
    size_t n = (size_t)im->w * (size_t)im->h;
    float *w = malloc(n * sizeof *w);
    if (!w)
        return 0;
    for (int j = 0; j < im->h; j++)
        for (int i = 0; i < im->w; i++) {
            const float *c = im->rgb + ((size_t)j * im->w + i) * 3;
            rtl_real jac = rtl_env_jacobian((rtl_env_mapping)l->mapping, (i + RTL_R(0.5)) / im->w, (j + RTL_R(0.5)) / im->h);
            w[(size_t)j * im->w + i] = (0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]) * (float)jac;
        }
    l->dist = rtl_distribution2d_make(w, im->w, im->h);
    free(w);
    return 1; /* a black image gives no distribution: it sends nothing to sample */
}

static int parse(rtl_json *p, const cJSON *l, const char *path, rtl_light *light)
{
    static const char *const known[] = {"_id", "_type", "ImageId", "Sampler", NULL};
    static const char *const mappings[] = {"latlong", "probe", NULL};
    static const char *const samplers[] = {"cosine", "uniform", "importance", NULL};
    if (!rtl_json_expect_object(p, l, path) ||
        !rtl_json_check_keys(p, l, path, "SphericalDirectionalLight", known))
        return 0;
    const char *type = rtl_json_string(p, l, path, "_type", 1), *id = rtl_json_string(p, l, path, "ImageId", 1);
    const char *sampler = rtl_json_string(p, l, path, "Sampler", 0);
    if (!type || !id)
        return 0;
    rtl_json_path sub;
    int k = 0;
    while (mappings[k] && strcmp(mappings[k], type))
        k++;
    if (!mappings[k])
        return rtl_json_join(sub, path, "_type"), rtl_json_fail(p, sub, "unknown mapping '%s' (valid: latlong, probe)", type);
    light->mapping = k;
    light->direction = v3(0, -1, 0);
    rtl_json_join(sub, path, "ImageId");
    if (!(light->image = rtl_json_image(p, sub, id)))
        return 0;
    light->sampler = RTL_ENV_COSINE;
    if (sampler) {
        for (k = 0; samplers[k] && strcmp(samplers[k], sampler); k++)
            ;
        if (!samplers[k])
            return rtl_json_join(sub, path, "Sampler"),
                   rtl_json_fail(p, sub, "unknown sampler '%s' (valid: cosine, uniform, importance)", sampler);
        light->sampler = (rtl_env_sampler)k;
    }
    if (!rtl_env_prepare(light))
        return rtl_json_oom(p, path);
    return 1;
}

static rtl_env_sampler sampler_of(const rtl_light *l, const rtl_light_options *o)
{
    return o->env_sampler ? (rtl_env_sampler)(o->env_sampler - 1) : l->sampler;
}

/* A direction about n and its pdf by solid angle (0: none drawn). */
static rtl_vec3 draw(const rtl_light *l, rtl_vec3 n, rtl_real u1, rtl_real u2, const rtl_light_options *o,
                     rtl_real *pdf)
{
    switch (sampler_of(l, o)) {
    case RTL_ENV_UNIFORM:
        *pdf = RTL_INV_2PI;
        return rtl_warp_to_normal(n, rtl_warp_uniform_hemisphere(u1, u2));
    case RTL_ENV_IMPORTANCE: {
        rtl_real u, v, density;
        rtl_vec3 d;
        *pdf = RTL_R(0.0);
        if (!l->dist)
            return n;
        rtl_distribution2d_sample(l->dist, u1, u2, &u, &v, &density);
        rtl_real jac = rtl_env_jacobian((rtl_env_mapping)l->mapping, u, v);
        if (!rtl_env_dir((rtl_env_mapping)l->mapping, u, v, &d) || !(jac > RTL_R(0.0)))
            return n;
        *pdf = density / jac;
        return d;
    }
    default: {
        rtl_vec3 local = rtl_warp_cosine_hemisphere(u1, u2);
        *pdf = local.z * RTL_INV_PI;
        return rtl_warp_to_normal(n, local);
    }
    }
}

/* The point `far` along the drawn direction, sending the image's radiance
 * there over the pdf, times far^2, as a point light's intensity. */
static rtl_light_sample sample(const rtl_light *l, rtl_vec3 p, rtl_vec3 n, rtl_real u1, rtl_real u2,
                               const rtl_light_options *o)
{
    rtl_real pdf;
    rtl_vec3 wi = draw(l, n, u1, u2, o, &pdf);
    /* No direction drawn (a probe's point outside its disc; a black
     * image): a point straight behind the surface, which lights nothing
     * and costs no shadow ray. Its share of the samples counts as 0, so
     * the estimate stays unbiased. */
    if (!(pdf > RTL_R(0.0)))
        return (rtl_light_sample){rtl_lanes4_of(v3_madd(p, n, -l->far)), rtl_lanes4_of(v3(0, 0, 0))};
    rtl_vec3 at = v3_madd(p, wi, l->far);
    rtl_vec3 sent = v3_scale(radiance(l, wi, o), l->far * l->far / pdf);
    return (rtl_light_sample){rtl_lanes4_of(at), rtl_lanes4_with(sent, pdf)};
}

static rtl_real pdf(const rtl_light *l, rtl_vec3 p, rtl_vec3 n, rtl_vec3 at, rtl_vec3 nl, const rtl_light_options *o)
{
    (void)nl;
    rtl_vec3 wi = v3_normalize(v3_sub(at, p));
    rtl_real c = v3_dot(wi, n);
    switch (sampler_of(l, o)) {
    case RTL_ENV_UNIFORM:
        return c > RTL_R(0.0) ? RTL_INV_2PI : RTL_R(0.0);
    case RTL_ENV_IMPORTANCE: {
        rtl_real u, v;
        if (!l->dist)
            return RTL_R(0.0);
        rtl_env_uv((rtl_env_mapping)l->mapping, wi, &u, &v);
        rtl_real jac = rtl_env_jacobian((rtl_env_mapping)l->mapping, u, v);
        return jac > RTL_R(0.0) ? rtl_distribution2d_density(l->dist, u, v) / jac : RTL_R(0.0);
    }
    default:
        return c > RTL_R(0.0) ? c * RTL_INV_PI : RTL_R(0.0);
    }
}

static rtl_vec3 escaped(const rtl_light *l, const rtl_ray *r, const rtl_light_options *o)
{
    return radiance(l, v3_normalize(r->d), o);
}

static void release(rtl_light *l)
{
    rtl_distribution2d_free(l->dist);
    l->dist = NULL;
}

const rtl_light_type rtl_light_environment = {
    .key = "SphericalDirectionalLight",
    .description = "an HDR image all round (latlong or probe), seen by escaped rays and sampled by direction "
                   "(cosine, uniform or importance)",
    .flags = RTL_LIGHT_INFINITE,
    .stage = RTL_STAGE_ENVIRONMENT,
    .dims = 1,
    .parse = parse,
    .sample = sample,
    .pdf = pdf,
    .escaped = escaped,
    .release = release,
};
