/* Homework 5's lights and tone maps at the level of their formulas: the
 * environment's two mappings both ways, the solid angle they cover, the
 * piecewise-constant distribution and every environment sampler by a
 * chi-square test of its directions against its own pdf (Mitsuba 3's
 * chi2 tests), the area lights' and emitters' samples likewise (by area,
 * by the solid angle a sphere subtends), the spot light's cone, and the
 * tone-mapping curves against their published forms. What they give on rendered images is
 * in tests/python/test_hdr.py. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image/pixels.h"
#include "image/tonemap.h"
#include "lights/environment.h"
#include "lights/light.h"
#include "render/milestones.h"
#include "sample/distribution.h"
#include "textures/mipmap.h"

#include "chi2.h"

static const double PI = 3.14159265358979323846;

static void assert_dir_near(rtl_vec3 a, rtl_vec3 b, double tol)
{
    assert_float_equal(a.x, b.x, tol);
    assert_float_equal(a.y, b.y, tol);
    assert_float_equal(a.z, b.z, tol);
}

/* ---- mappings ----------------------------------------------------------- */

static void latlong_puts_minus_z_at_the_centre_and_plus_y_along_the_top(void **state)
{
    (void)state;
    rtl_real u, v;
    rtl_env_uv(RTL_ENV_LATLONG, v3(0, 0, -1), &u, &v);
    assert_float_equal(u, 0.5, 1e-6), assert_float_equal(v, 0.5, 1e-6);
    rtl_env_uv(RTL_ENV_LATLONG, v3(1, 0, 0), &u, &v);
    assert_float_equal(u, 0.75, 1e-6), assert_float_equal(v, 0.5, 1e-6);
    rtl_env_uv(RTL_ENV_LATLONG, v3(-1, 0, 0), &u, &v);
    assert_float_equal(u, 0.25, 1e-6);
    rtl_env_uv(RTL_ENV_LATLONG, v3(0, 1, 0), &u, &v);
    assert_float_equal(v, 0.0, 1e-6);
    rtl_env_uv(RTL_ENV_LATLONG, v3(0, -1, 0), &u, &v);
    assert_float_equal(v, 1.0, 1e-6);
}

static void probe_puts_minus_z_at_the_centre_and_plus_z_on_the_rim(void **state)
{
    (void)state;
    rtl_real u, v;
    rtl_env_uv(RTL_ENV_PROBE, v3(0, 0, -1), &u, &v);
    assert_float_equal(u, 0.5, 1e-6), assert_float_equal(v, 0.5, 1e-6);
    rtl_env_uv(RTL_ENV_PROBE, v3(1, 0, 0), &u, &v); /* 90 degrees from -z: halfway out */
    assert_float_equal(u, 0.75, 1e-6), assert_float_equal(v, 0.5, 1e-6);
    rtl_env_uv(RTL_ENV_PROBE, v3(0, 1, 0), &u, &v); /* up is up */
    assert_float_equal(u, 0.5, 1e-6), assert_float_equal(v, 0.25, 1e-6);
    rtl_vec3 d;
    assert_true(rtl_env_dir(RTL_ENV_PROBE, 1.0, 0.5, &d));
    assert_dir_near(d, v3(0, 0, 1), 1e-6);
    assert_false(rtl_env_dir(RTL_ENV_PROBE, 0.02, 0.02, &d)); /* a corner: outside the disc */
}

/* Direction -> image point -> direction, over a grid of the sphere, and
 * image point -> direction -> image point over a grid of the image. */
static void each_mapping_maps_back_the_way_it_maps(void **state)
{
    (void)state;
    for (int m = RTL_ENV_LATLONG; m <= RTL_ENV_PROBE; m++) {
        for (int i = 1; i < 40; i++)
            for (int j = 0; j < 80; j++) {
                double th = PI * i / 40, ph = 2 * PI * j / 80;
                rtl_vec3 d = v3((rtl_real)(sin(th) * cos(ph)), (rtl_real)cos(th), (rtl_real)(sin(th) * sin(ph))), back;
                rtl_real u, v;
                rtl_env_uv((rtl_env_mapping)m, d, &u, &v);
                if (m == RTL_ENV_PROBE && d.z > 0.999f)
                    continue; /* the rim: every point of it is +z */
                assert_true(rtl_env_dir((rtl_env_mapping)m, u, v, &back));
                assert_dir_near(back, d, 2e-4);
            }
        for (int i = 0; i < 32; i++)
            for (int j = 0; j < 32; j++) {
                rtl_real u = (i + 0.5f) / 32, v = (j + 0.5f) / 32, u2, v2;
                rtl_vec3 d;
                if (!rtl_env_dir((rtl_env_mapping)m, u, v, &d))
                    continue;
                rtl_env_uv((rtl_env_mapping)m, d, &u2, &v2);
                assert_float_equal(u2, u, 2e-5), assert_float_equal(v2, v, 2e-5);
            }
    }
}

/* The Jacobian over the whole image is the sphere's 4 pi. */
static void each_mapping_covers_the_sphere_once(void **state)
{
    (void)state;
    for (int m = RTL_ENV_LATLONG; m <= RTL_ENV_PROBE; m++) {
        double sum = 0;
        const int n = 1000;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                sum += rtl_env_jacobian((rtl_env_mapping)m, (i + 0.5f) / n, (j + 0.5f) / n) / ((double)n * n);
        assert_float_equal(sum, 4 * PI, 4 * PI * 2e-3);
    }
}

/* ---- chi-square --------------------------------------------------------- */

/* Weights 1..32 over 8 x 4 cells and one empty cell. */
static void distribution_draws_each_cell_by_its_weight(void **state)
{
    (void)state;
    float w[32];
    double total = 0;
    for (int i = 0; i < 32; i++)
        total += w[i] = i == 13 ? 0.0f : (float)(1 + (i * 7) % 32);
    snprintf(chi2_case, sizeof chi2_case, "8 x 4 cells");
    rtl_distribution2d *d = rtl_distribution2d_make(w, 8, 4);
    assert_non_null(d);
    double count[32] = {0}, expected[32];
    const int n = 200000;
    uint64_t x = 0x9E3779B97F4A7C15ull;
    for (int k = 0; k < n; k++) {
        rtl_real u, v, density;
        rtl_distribution2d_sample(d, (rtl_real)chi2_uniform(&x), (rtl_real)chi2_uniform(&x), &u, &v, &density);
        int cell = (int)(v * 4) * 8 + (int)(u * 8);
        count[cell]++;
        assert_float_equal(density, rtl_distribution2d_density(d, u, v), 1e-4 * density);
        assert_float_equal(density, w[cell] / total * 32, 1e-4 * density);
    }
    for (int i = 0; i < 32; i++)
        expected[i] = n * w[i] / total;
    assert_int_equal(count[13], 0);
    assert_chi2_fits(count, expected, 32);
    rtl_distribution2d_free(d);
}

static void a_black_image_has_no_distribution(void **state)
{
    (void)state;
    float w[4] = {0, 0, 0, 0};
    assert_null(rtl_distribution2d_make(w, 2, 2));
}

/* An environment of 24 x 12 texels (a bright patch, a gradient, a black
 * band), sampled `sampler` way from the origin about normal n. */
static rtl_light environment(rtl_env_mapping m, rtl_env_sampler sampler)
{
    const int w = 24, h = 12;
    float *rgb = malloc((size_t)w * h * 3 * sizeof *rgb);
    for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++)
            for (int c = 0; c < 3; c++)
                rgb[(j * w + i) * 3 + c] = j == 9 ? 0.0f : (i == 5 && j == 3) ? 4000.0f : (float)(10 + i + 3 * j + c);
    rtl_light l = {.type = &rtl_light_environment, .mapping = m, .sampler = sampler, .far = 1};
    l.image = rtl_mipmap_make(rgb, w, h);
    assert_true(rtl_env_prepare(&l));
    return l;
}

static void environment_free(rtl_light *l)
{
    l->type->release(l);
    rtl_mipmap_free((rtl_mipmap *)l->image);
}

enum { DRAWS = 300000 };

/* A light's samples as chi2.h draws them: the direction of a sample
 * from the origin (far 1), or none where nothing was drawn (the
 * sampler's answer then: no light, from straight behind the surface). */
typedef struct env_ctx {
    const rtl_light *l;
    rtl_vec3 n;
    const rtl_light_options *o;
} env_ctx;

static int env_draw(const void *ctx, double u1, double u2, rtl_vec3 *d)
{
    const env_ctx *c = ctx;
    rtl_light_sample s = c->l->type->sample(c->l, v3(0, 0, 0), c->n, (rtl_real)u1, (rtl_real)u2, c->o);
    rtl_vec3 i = rtl_vec3_of(s.intensity);
    *d = v3_normalize(rtl_vec3_of(s.at));
    return i.x != 0 || i.y != 0 || i.z != 0 || v3_dot(*d, c->n) > -0.99999f;
}

static double env_pdf(const void *ctx, rtl_vec3 d)
{
    const env_ctx *c = ctx;
    return c->l->type->pdf(c->l, v3(0, 0, 0), c->n, d, v3(0, 0, 0), c->o);
}

/* Importance sampling: directions binned by image cell (12 x 6, two
 * texels a side, so that the pdf times the Jacobian is constant in each
 * texel and a 16 x 16 midpoint rule integrates it exactly), against the
 * integral of the light's own pdf() over each cell. */
static void assert_image_samples_follow_pdf(const rtl_light *l, rtl_vec3 n, const rtl_light_options *o)
{
    enum { BU = 12, BV = 6, SUB = 16 };
    const rtl_env_mapping m = (rtl_env_mapping)l->mapping;
    double count[BU * BV] = {0}, expected[BU * BV] = {0};
    uint64_t x = 0xD1B54A32D192ED03ull;
    const env_ctx c = {l, n, o};
    for (int k = 0; k < DRAWS; k++) {
        rtl_vec3 d;
        rtl_real u, v;
        if (!env_draw(&c, chi2_uniform(&x), chi2_uniform(&x), &d))
            continue;
        rtl_env_uv(m, d, &u, &v);
        count[(int)fmin(v * BV, BV - 1) * BU + (int)fmin(u * BU, BU - 1)]++;
    }
    for (int b = 0; b < BU * BV; b++)
        for (int a = 0; a < SUB * SUB; a++) {
            rtl_real u = ((b % BU) + (a % SUB + 0.5f) / SUB) / BU, v = ((b / BU) + (a / SUB + 0.5f) / SUB) / BV;
            rtl_vec3 d;
            if (rtl_env_dir(m, u, v, &d))
                expected[b] += DRAWS * l->type->pdf(l, v3(0, 0, 0), n, d, v3(0, 0, 0), o) * rtl_env_jacobian(m, u, v) /
                               (SUB * SUB * BU * BV);
        }
    assert_chi2_fits(count, expected, BU * BV);
}

/* Hemisphere samplers (cosine, uniform): through chi2.h's test. */
static void assert_hemisphere_samples_follow_pdf(const rtl_light *l, rtl_vec3 n, const rtl_light_options *o)
{
    env_ctx c = {l, n, o};
    const chi2_sampler s = {env_draw, env_pdf, &c};
    assert_hemisphere_follows_pdf(&s, n, DRAWS, 0x2545F4914F6CDD1Dull);
}

static void every_environment_sampler_draws_directions_by_its_pdf(void **state)
{
    (void)state;
    const rtl_vec3 normals[] = {v3(0, 1, 0), v3_normalize(v3(0.3f, -0.5f, 0.8f))};
    const rtl_light_options o = {RTL_STAGE_FULL, 0, 0};
    for (int m = RTL_ENV_LATLONG; m <= RTL_ENV_PROBE; m++)
        for (int s = 0; s < RTL_ENV_SAMPLERS; s++)
            for (int k = 0; k < 2; k++) {
                rtl_light l = environment((rtl_env_mapping)m, (rtl_env_sampler)s);
                snprintf(chi2_case, sizeof chi2_case, "mapping %d, sampler %d, normal %d", m, s, k);
                if (s == RTL_ENV_IMPORTANCE)
                    assert_image_samples_follow_pdf(&l, normals[k], &o);
                else
                    assert_hemisphere_samples_follow_pdf(&l, normals[k], &o);
                environment_free(&l);
            }
}

/* Each draw's light is the texel's radiance over the pdf, far^2 x L / p. */
static void an_environment_sample_sends_radiance_over_its_pdf(void **state)
{
    (void)state;
    rtl_light l = environment(RTL_ENV_LATLONG, RTL_ENV_IMPORTANCE);
    l.far = 3;
    const rtl_light_options o = {RTL_STAGE_FULL, 0, 0};
    uint64_t x = 7;
    for (int k = 0; k < 1000; k++) {
        rtl_vec3 p = v3(1, 2, 3), n = v3(0, 1, 0);
        rtl_light_sample s = l.type->sample(&l, p, n, (rtl_real)chi2_uniform(&x), (rtl_real)chi2_uniform(&x), &o);
        rtl_vec3 at = rtl_vec3_of(s.at), wi = v3_scale(v3_sub(at, p), 1.0f / 3);
        assert_float_equal(v3_len(wi), 1.0, 1e-5);
        rtl_real u, v, pdf = l.type->pdf(&l, p, n, at, v3(0, 0, 0), &o);
        rtl_env_uv(RTL_ENV_LATLONG, wi, &u, &v);
        rtl_vec3 texel = rtl_mipmap_nearest(l.image, 0, u, v);
        assert_float_equal(rtl_vec3_of(s.intensity).x, texel.x * 9 / pdf, 2e-3 * texel.x * 9 / pdf + 1e-3);
    }
    environment_free(&l);
}

/* ---- spot light --------------------------------------------------------- */

/* Coverage 60, falloff 40 (full angles): full to 20 degrees off the axis,
 * nothing past 30, the course's step between; the bug doubles both. */
/* ---- area lights and emitters: their samples against their pdfs ------- */

/* A light sampled from the origin (normal +z), as chi2.h draws it. */
typedef struct area_ctx {
    const rtl_light *l;
    const rtl_light_options *o;
} area_ctx;

static const rtl_vec3 UP = {0, 0, 1};

/* Where the ray from the origin along d meets the light (its point and
 * normal there); 0 where it misses. A quad light lies in z = l->position.z. */
static int meets_light(const rtl_light *l, rtl_vec3 d, rtl_vec3 *at, rtl_vec3 *nl)
{
    if (l->type == &rtl_light_sphere) {
        rtl_vec3 c = l->position;
        double b = v3_dot(d, c), disc = b * b - (v3_dot(c, c) - l->size * l->size);
        if (disc < 0)
            return 0;
        double t = v3_dot(c, c) > l->size * l->size ? b - sqrt(disc) : b + sqrt(disc);
        if (t <= 0)
            return 0;
        *at = v3_scale(d, (rtl_real)t), *nl = v3_normalize(v3_sub(*at, c));
        return 1;
    }
    if (d.z <= 0)
        return 0;
    *at = v3_scale(d, l->position.z / d.z), *nl = v3(0, 0, -1);
    return fabs(at->x - l->position.x) <= 1 && fabs(at->y - l->position.y) <= 1;
}

static int area_draw(const void *ctx, double u1, double u2, rtl_vec3 *d)
{
    const area_ctx *c = ctx;
    rtl_light_sample s = c->l->type->sample(c->l, v3(0, 0, 0), UP, (rtl_real)u1, (rtl_real)u2, c->o);
    *d = v3_normalize(rtl_vec3_of(s.at));
    rtl_vec3 at, nl;
    if (v3_dot(*d, UP) < 0) /* behind the surface: no light there */
        return 0;
    /* The pdf the sample carries is the one pdf() gives for its point. */
    assert_true(meets_light(c->l, *d, &at, &nl));
    double p = c->l->type->pdf(c->l, v3(0, 0, 0), UP, at, nl, c->o);
    assert_float_equal(rtl_lanes4_w(s.intensity), p, 2e-3 * p);
    return 1;
}

static double area_pdf(const void *ctx, rtl_vec3 d)
{
    const area_ctx *c = ctx;
    rtl_vec3 at, nl;
    return meets_light(c->l, d, &at, &nl) ? c->l->type->pdf(c->l, v3(0, 0, 0), UP, at, nl, c->o) : 0;
}

static void assert_light_follows_its_pdf(const rtl_light *l, const char *what)
{
    const rtl_light_options o = {RTL_STAGE_FULL, 0, 0};
    area_ctx c = {l, &o};
    const chi2_sampler s = {area_draw, area_pdf, &c};
    snprintf(chi2_case, sizeof chi2_case, "%s", what);
    assert_hemisphere_follows_pdf(&s, UP, DRAWS, 0x9E3779B97F4A7C15ull);
}

static void every_area_light_and_emitter_draws_directions_by_its_pdf(void **state)
{
    (void)state;
    const rtl_vec3 one = {1, 1, 1};
    rtl_light area = {.type = &rtl_light_area, .position = v3(0.3f, 0, 0.6f), .normal = v3(0, 0, -1), .size = 2,
                      .radiance = one};
    v3_basis(area.normal, &area.u, &area.v);
    assert_light_follows_its_pdf(&area, "AreaLight, 2 x 2 at 0.6");
    rtl_light outside = {.type = &rtl_light_sphere, .position = v3(0.4f, 0, 1.5f), .size = 1, .radiance = one};
    assert_light_follows_its_pdf(&outside, "LightSphere seen from outside (its cone)");
    rtl_light inside = {.type = &rtl_light_sphere, .position = v3(0, 0.2f, 0.3f), .size = 1, .radiance = one};
    assert_light_follows_its_pdf(&inside, "LightSphere seen from inside (by area)");
    /* A 2 x 2 quad at 0.6 of two triangles of unequal area: by area. */
    rtl_real tris[2 * RTL_LIGHT_TRI_REALS] = {-0.7f, -1, 0.6f, 1.3f, -1, 0.6f, 1.3f, 1, 0.6f, 0, 0, 1,
                                              -0.7f, -1, 0.6f, 1.3f, 1,  0.6f, -0.7f, 1, 0.6f, 0, 0, 1};
    float areas[2] = {2, 2};
    rtl_light mesh = {.type = &rtl_light_mesh, .position = v3(0.3f, 0, 0.6f), .tris = tris, .ntris = 2, .area = 4,
                      .radiance = one};
    mesh.dist = rtl_distribution2d_make(areas, 2, 1);
    assert_light_follows_its_pdf(&mesh, "LightMesh, a quad of two triangles");
    rtl_distribution2d_free(mesh.dist);
}

static void a_spot_shines_full_to_half_its_falloff_and_none_past_half_its_coverage(void **state)
{
    (void)state;
    rtl_light l = {.type = &rtl_light_spot, .position = v3(0, 0, 0), .direction = v3(0, -1, 0),
                   .intensity = v3(100, 100, 100)};
    l.cos_coverage[0] = (rtl_real)cos(30 * PI / 180), l.cos_falloff[0] = (rtl_real)cos(20 * PI / 180);
    l.cos_coverage[1] = (rtl_real)cos(60 * PI / 180), l.cos_falloff[1] = (rtl_real)cos(40 * PI / 180);
    for (int bug = 0; bug < 2; bug++) {
        const rtl_light_options o = {RTL_STAGE_FULL, bug ? RTL_BUG_SPOT_FULL_ANGLE : 0u, 0};
        double half_fall = bug ? 40 : 20, half_cov = bug ? 60 : 30;
        for (double a = 0; a < 80; a += 0.5) {
            rtl_vec3 p = v3((rtl_real)(5 * sin(a * PI / 180)), (rtl_real)(-5 * cos(a * PI / 180)), 0);
            double got = rtl_vec3_of(l.type->sample(&l, p, v3(0, 1, 0), 0.5f, 0.5f, &o).intensity).x / 100;
            double c = cos(a * PI / 180), cf = cos(half_fall * PI / 180), cc = cos(half_cov * PI / 180);
            double want = a <= half_fall ? 1 : a >= half_cov ? 0 : pow((c - cc) / (cf - cc), 4);
            assert_float_equal(got, want, 1e-4);
        }
    }
}

/* ---- tone maps ---------------------------------------------------------- */

/* Hable's curve with his constants (A 0.15, B 0.50, C 0.10, D 0.20, E 0.02,
 * F 0.30) and Narkowicz's ACES fit (2.51, 0.03, 2.43, 0.59, 0.14), worked
 * out by hand at three points each; Reinhard's eq. 4 at its white point
 * and without one. */
static void each_tone_curve_is_its_published_form(void **state)
{
    (void)state;
    assert_float_equal(rtl_tmo_curve(RTL_TMO_FILMIC, 0.5f, 0), 0.124700, 1e-5);
    assert_float_equal(rtl_tmo_curve(RTL_TMO_FILMIC, 1.0f, 0), 0.220657, 1e-5);
    assert_float_equal(rtl_tmo_curve(RTL_TMO_FILMIC, 11.2f, 0), 0.725129, 1e-5);
    assert_float_equal(rtl_tmo_curve(RTL_TMO_ACES, 0.5f, 0), 0.616307, 1e-5);
    assert_float_equal(rtl_tmo_curve(RTL_TMO_ACES, 1.0f, 0), 0.803797, 1e-5);
    assert_float_equal(rtl_tmo_curve(RTL_TMO_ACES, 10.0f, 0), 1.009075, 1e-5);
    assert_float_equal(rtl_tmo_curve(RTL_TMO_PHOTOGRAPHIC, 3.0f, 3.0f), 1.0, 1e-6);
    assert_float_equal(rtl_tmo_curve(RTL_TMO_PHOTOGRAPHIC, 1.0f, 1e9f), 0.5, 1e-6);
    for (int t = 0; t < RTL_TMOS; t++)
        assert_float_equal(rtl_tmo_curve((rtl_tmo)t, 0.0f, 1.0f), 0.0, 1e-7);
}

static struct rtl_image *image_of(int w, int h, const float *rgb)
{
    struct rtl_image *img = calloc(1, sizeof *img);
    img->width = w, img->height = h;
    img->data = malloc((size_t)w * h * 3 * sizeof *img->data);
    memcpy(img->data, rgb, (size_t)w * h * 3 * sizeof *img->data);
    return img;
}

static void image_free(struct rtl_image *img)
{
    free(img->data);
    free(img);
}

/* A uniform image: its log-average is its luminance, scaled to the key;
 * with burn 0 that is the white point, so every operator maps it to 1. */
static void a_uniform_image_is_its_own_white_at_burn_zero(void **state)
{
    (void)state;
    float rgb[4 * 3];
    for (int i = 0; i < 12; i++)
        rgb[i] = 40.0f;
    struct rtl_image *in = image_of(2, 2, rgb), *out = image_of(2, 2, rgb);
    for (int t = 0; t < RTL_TMOS; t++) {
        rtl_tonemap tm = {(rtl_tmo)t, 0.18f, 0, 1, 2.2f, ""};
        assert_true(rtl_tonemap_apply(&tm, in, out, 0));
        for (int i = 0; i < 12; i++)
            assert_float_equal(out->data[i], 255.0, 1e-2);
    }
    image_free(in), image_free(out);
}

/* Two pixels, one 9 times the other's luminance, burn 50: the white point
 * is the brighter's scaled luminance; the darker's is (key / L_avg) L =
 * 0.18 / 3 (L_avg = sqrt(1 x 9) in its units); its photographic value
 * L (1 + L / white^2) / (1 + L), then ^ (1 / 2.2), or not with the bug. */
static void photographic_exposes_by_the_key_and_whitens_at_the_burn(void **state)
{
    (void)state;
    const float rgb[6] = {255, 255, 255, 9 * 255, 9 * 255, 9 * 255};
    struct rtl_image *in = image_of(2, 1, rgb), *out = image_of(2, 1, rgb);
    rtl_tonemap tm = {RTL_TMO_PHOTOGRAPHIC, 0.18f, 50, 1, 2.2f, ""};
    double lavg = exp((log(1 + 1e-5) + log(9 + 1e-5)) / 2), l = 0.18 / lavg, white = 9 * l;
    double ld = l * (1 + l / (white * white)) / (1 + l);
    assert_true(rtl_tonemap_apply(&tm, in, out, 0));
    assert_float_equal(out->data[0], 255 * pow(ld, 1 / 2.2), 0.01);
    assert_float_equal(out->data[3], 255.0, 0.01);
    assert_true(rtl_tonemap_apply(&tm, in, out, RTL_BUG_NO_TONEMAP_GAMMA));
    assert_float_equal(out->data[0], 255 * ld, 0.01);
    image_free(in), image_free(out);
}

/* Saturation s: C_d = L_d (C / L)^s, so s = 0 makes a coloured pixel grey. */
static void saturation_zero_leaves_grey(void **state)
{
    (void)state;
    const float rgb[6] = {200, 50, 20, 10, 30, 90};
    struct rtl_image *in = image_of(2, 1, rgb), *out = image_of(2, 1, rgb);
    rtl_tonemap tm = {RTL_TMO_ACES, 0.18f, 0, 0, 2.2f, ""};
    assert_true(rtl_tonemap_apply(&tm, in, out, 0));
    for (int p = 0; p < 2; p++) {
        assert_float_equal(out->data[3 * p], out->data[3 * p + 1], 1e-3);
        assert_float_equal(out->data[3 * p], out->data[3 * p + 2], 1e-3);
    }
    image_free(in), image_free(out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(latlong_puts_minus_z_at_the_centre_and_plus_y_along_the_top),
        cmocka_unit_test(probe_puts_minus_z_at_the_centre_and_plus_z_on_the_rim),
        cmocka_unit_test(each_mapping_maps_back_the_way_it_maps),
        cmocka_unit_test(each_mapping_covers_the_sphere_once),
        cmocka_unit_test(distribution_draws_each_cell_by_its_weight),
        cmocka_unit_test(a_black_image_has_no_distribution),
        cmocka_unit_test(every_environment_sampler_draws_directions_by_its_pdf),
        cmocka_unit_test(an_environment_sample_sends_radiance_over_its_pdf),
        cmocka_unit_test(every_area_light_and_emitter_draws_directions_by_its_pdf),
        cmocka_unit_test(a_spot_shines_full_to_half_its_falloff_and_none_past_half_its_coverage),
        cmocka_unit_test(each_tone_curve_is_its_published_form),
        cmocka_unit_test(a_uniform_image_is_its_own_white_at_burn_zero),
        cmocka_unit_test(photographic_exposes_by_the_key_and_whitens_at_the_burn),
        cmocka_unit_test(saturation_zero_leaves_grey),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
