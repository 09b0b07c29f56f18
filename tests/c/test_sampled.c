/* Sampled rendering (homework 3) through the public API: samples that
 * depend on the seed alone, area lights, the thin lens, motion blur and
 * glossy reflection, each doing what the course says. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>

#include "fixtures.h"
#include "rtlab.h"
#include "sample/sampler.h"

#define W 16
#define CAMERA(extra)                                                                                    \
    "\"Camera\": {\"_id\": \"1\", \"Position\": \"0 1 3\", \"Gaze\": \"0 -0.3 -1\", \"Up\": \"0 1 0\","  \
    " \"NearPlane\": \"-1 1 -1 1\", \"NearDistance\": \"1\", \"ImageResolution\": \"16 16\","             \
    " \"ImageName\": \"t.png\"" extra "}"
#define MATERIALS                                                                                        \
    "\"Material\": [{\"_id\": \"1\", \"AmbientReflectance\": \"0.1 0.1 0.1\", \"DiffuseReflectance\": \"1 1 1\"," \
    " \"SpecularReflectance\": \"0.5 0.5 0.5\", \"PhongExponent\": \"10\"},"                                 \
    " {\"_id\": \"2\", \"_type\": \"mirror\", \"MirrorReflectance\": \"0.8 0.8 0.8\", \"Roughness\": \"%s\"}]"
#define VERTICES "\"_data\": \"-5 0 5 5 0 5 5 0 -5 -5 0 -5 0 0.6 0 1 0.5 -1\""
/* A floor, a sphere that moves by motion, and a mirror sphere behind. */
#define OBJECTS                                                                                          \
    "\"Mesh\": {\"Material\": \"1\", \"Faces\": {\"_data\": \"1 2 3 1 3 4\"}},"                          \
    " \"Sphere\": [{\"Material\": \"1\", \"Center\": \"5\", \"Radius\": \"0.5\", \"MotionBlur\": \"%s\"},"  \
    " {\"Material\": \"2\", \"Center\": \"6\", \"Radius\": \"0.4\"}]"
#define AREA(normal) "\"AreaLight\": {\"Position\": \"0 2 0\", \"Normal\": \"" normal "\", \"Size\": \"1\", \"Radiance\": \"%s\"}"

/* The scene with an area light of radiance r facing normal, sphere
 * motion m, mirror roughness g, and camera keys extra. */
static rtl_scene *scene(const char *extra, const char *normal, const char *r, const char *m, const char *g)
{
    char cam[1024], lights[512], mats[1024], objs[1024], area[256];
    snprintf(cam, sizeof cam, CAMERA("%s"), extra);
    snprintf(area, sizeof area, "\"AreaLight\": {\"Position\": \"0 2 0\", \"Normal\": \"%s\", \"Size\": \"1\", "
             "\"Radiance\": \"%s\"}", normal, r);
    snprintf(lights, sizeof lights, "\"AmbientLight\": \"20 20 20\", %s", area);
    snprintf(mats, sizeof mats, MATERIALS, g);
    snprintf(objs, sizeof objs, OBJECTS, m);
    rtl_scene *s = rtl_scene_load(fixture_scene_lit(cam, lights, mats, VERTICES, objs));
    if (!s)
        fail_msg("%s", rtl_get_error_message());
    return s;
}

/* The same scene lit by a point light at the area light's centre. */
static rtl_scene *point_scene(const char *intensity)
{
    char cam[1024], mats[1024], objs[1024], lights[256];
    snprintf(cam, sizeof cam, CAMERA("%s"), "");
    snprintf(mats, sizeof mats, MATERIALS, "0");
    snprintf(objs, sizeof objs, OBJECTS, "0 0 0");
    snprintf(lights, sizeof lights,
             "\"AmbientLight\": \"20 20 20\", \"PointLight\": {\"Position\": \"0 2 0\", \"Intensity\": \"%s\"}",
             intensity);
    rtl_scene *s = rtl_scene_load(fixture_scene_lit(cam, lights, mats, VERTICES, objs));
    assert_non_null(s);
    return s;
}

static rtl_scene *hw3_scene(void)
{
    return scene(", \"NumSamples\": \"16\", \"ApertureSize\": \"0.1\", \"FocusDistance\": \"3\"", "0 -1 0",
                 "2000 2000 2000", "0.5 0 0", "0.3");
}

/* A render with settings given as key, value, ..., NULL. */
static rtl_image *render(rtl_scene *s, ...)
{
    rtl_settings *st = rtl_settings_new();
    va_list ap;
    va_start(ap, s);
    for (const char *k; (k = va_arg(ap, const char *));)
        assert_int_equal(rtl_settings_set(st, k, va_arg(ap, const char *)), RTL_ERROR_NONE);
    va_end(ap);
    rtl_image *img = rtl_render(s, 0, st);
    rtl_settings_release(st);
    if (!img)
        fail_msg("%s", rtl_get_error_message());
    return img;
}

static int same(rtl_image *a, rtl_image *b)
{
    return !memcmp(rtl_image_data(a), rtl_image_data(b), W * W * 3 * sizeof(float));
}

static double stat_of(const rtl_scene *s, const char *name)
{
    for (int i = 0; i < rtl_scene_stat_count(s); i++)
        if (!strcmp(rtl_scene_stat_name(s, i), name))
            return rtl_scene_stat_value(s, i);
    fail_msg("no statistic %s", name);
    return 0;
}

static void a_seed_gives_the_same_image_on_any_thread_count_and_accelerator(void **state)
{
    (void)state;
    rtl_scene *s = hw3_scene();
    rtl_image *one = render(s, "threads", "1", "accel", "naive", NULL);
    const char *accels[] = {"bvh-sah", "bvh-wide", "kdtree", "grid", NULL};
    for (int i = 0; accels[i]; i++) {
        rtl_image *two = render(s, "threads", "2", "accel", accels[i], NULL), *again = render(s, "threads", "3", NULL);
        assert_true(same(one, two) && same(one, again));
        rtl_image_release(two);
        rtl_image_release(again);
    }
    rtl_image_release(one);
    rtl_scene_release(s);
}

/* Every sampler is reproducible from the seed alone, and each places the
 * samples its own way. */
static void every_sampler_gives_the_same_image_on_any_thread_count(void **state)
{
    (void)state;
    rtl_scene *s = hw3_scene();
    rtl_image *prev = NULL;
    for (int i = 0; i < rtl_sampler_count(); i++) {
        const char *name = rtl_sampler_name(i);
        rtl_image *one = render(s, "sampler", name, "threads", "1", NULL), *two = render(s, "sampler", name, "threads", "2", NULL);
        if (!same(one, two))
            fail_msg("sampler %s: 1 and 2 threads differ", name);
        if (prev && same(prev, one))
            fail_msg("sampler %s renders what the one before does", name);
        rtl_image_release(two);
        rtl_image_release(prev);
        prev = one;
    }
    rtl_image_release(prev);
    rtl_scene_release(s);
}

static void another_seed_or_sample_count_changes_the_image(void **state)
{
    (void)state;
    rtl_scene *s = hw3_scene();
    rtl_image *a = render(s, NULL), *b = render(s, "seed", "2", NULL), *c = render(s, "spp", "4", NULL);
    assert_false(same(a, b));
    assert_false(same(a, c));
    rtl_image_release(a);
    rtl_image_release(b);
    rtl_image_release(c);
    rtl_scene_release(s);
}

static void spp_overrides_num_samples_and_stats_count_each_light_kind(void **state)
{
    (void)state;
    rtl_scene *s = hw3_scene();
    rtl_image_release(render(s, "spp", "9", "stats", "on", NULL));
    assert_true(stat_of(s, "render.rays.primary") == W * W * 9);
    assert_true(stat_of(s, "render.rays.area_shadow") > 0);
    assert_true(stat_of(s, "render.rays.shadow") == 0);
    rtl_scene_release(s);
}

/* NumSamples 1 and no aperture: the ray through each pixel's centre, as
 * homeworks 1 and 2 trace (their images are unchanged). */
static void one_sample_is_the_ray_through_the_pixel_centre(void **state)
{
    (void)state;
    rtl_scene *s = point_scene("2000 2000 2000");
    rtl_image *a = render(s, NULL), *b = render(s, "stage", "smooth", NULL);
    assert_true(same(a, b));
    rtl_image_release(a);
    rtl_image_release(b);
    rtl_scene_release(s);
}

/* Until its stage, an area light is its centre, a point light of
 * intensity Radiance x Size^2 x |cos theta_light|: without the cosine (the
 * bug that leaves it out) it lights as that point light does, and with it
 * a little less wherever the floor is not straight below it. */
static void area_light_at_its_centre_lights_as_a_point_light_of_radiance_times_area(void **state)
{
    (void)state;
    rtl_scene *s = scene("", "0 -1 0", "500 500 500", "0 0 0", "0"), *p = point_scene("500 500 500");
    rtl_image *a = render(s, "stage", "centre", "bug", "area-light-no-cosine", NULL), *b = render(p, NULL);
    rtl_image *c = render(s, "stage", "centre", NULL);
    const float *x = rtl_image_data(a), *y = rtl_image_data(b), *z = rtl_image_data(c);
    for (int i = 0; i < W * W * 3; i++) {
        assert_float_equal(x[i], y[i], 1e-4f * y[i] + 1e-4f);
        assert_true(z[i] <= x[i] + 1e-4f);
    }
    rtl_image_release(a);
    rtl_image_release(b);
    rtl_image_release(c);
    rtl_scene_release(s);
    rtl_scene_release(p);
}

/* |cos theta_light|: the square lights both of its sides. */
static void area_light_lights_both_of_its_sides(void **state)
{
    (void)state;
    rtl_scene *down = scene("", "0 -1 0", "2000 2000 2000", "0 0 0", "0");
    rtl_scene *up = scene("", "0 1 0", "2000 2000 2000", "0 0 0", "0");
    rtl_image *a = render(down, "stage", "centre", NULL), *b = render(up, "stage", "centre", NULL);
    assert_true(same(a, b));
    rtl_image_release(a);
    rtl_image_release(b);
    rtl_scene_release(down);
    rtl_scene_release(up);
}

/* Each HW3 stage adds its dimension: every one changes this image. */
static void each_sampling_stage_changes_the_image(void **state)
{
    (void)state;
    rtl_scene *s = hw3_scene();
    const char *stages[] = {"centre", "jittered", "area-light", "dof", "motion", "glossy"};
    rtl_image *prev = render(s, "stage", stages[0], NULL);
    for (int i = 1; i < 6; i++) {
        rtl_image *img = render(s, "stage", stages[i], NULL);
        if (same(prev, img))
            fail_msg("stage %s renders what %s does", stages[i], stages[i - 1]);
        rtl_image_release(prev);
        prev = img;
    }
    rtl_image *full = render(s, NULL);
    assert_true(same(prev, full));
    rtl_image_release(prev);
    rtl_image_release(full);
    rtl_scene_release(s);
}

static void each_sampling_bug_changes_the_image(void **state)
{
    (void)state;
    rtl_scene *s = hw3_scene();
    rtl_image *good = render(s, NULL);
    const char *bugs[] = {"time-per-ray", "correlated-samples", "area-light-no-cosine"};
    for (int i = 0; i < 3; i++) {
        rtl_image *bad = render(s, "bug", bugs[i], NULL);
        if (same(good, bad))
            fail_msg("bug %s changes nothing", bugs[i]);
        rtl_image_release(bad);
    }
    rtl_image_release(good);
    rtl_scene_release(s);
}

/* Roughness 0 is the perfect mirror; a rough one blurs what it reflects. */
static void roughness_blurs_the_reflection_and_zero_is_the_mirror(void **state)
{
    (void)state;
    rtl_scene *rough = scene(", \"NumSamples\": \"4\"", "0 -1 0", "2000 2000 2000", "0 0 0", "0.5");
    rtl_scene *smooth = scene(", \"NumSamples\": \"4\"", "0 -1 0", "2000 2000 2000", "0 0 0", "0");
    rtl_image *a = render(rough, NULL), *b = render(smooth, NULL), *c = render(rough, "stage", "motion", NULL);
    assert_false(same(a, b));
    assert_true(same(b, c));
    rtl_image_release(a);
    rtl_image_release(b);
    rtl_image_release(c);
    rtl_scene_release(rough);
    rtl_scene_release(smooth);
}

/* A thin lens blurs what lies off its focus: with an aperture the image
 * changes, and ApertureSize without a FocusDistance is refused by name. */
static void an_aperture_needs_a_focus_distance(void **state)
{
    (void)state;
    char cam[1024], mats[1024], objs[1024];
    snprintf(cam, sizeof cam, CAMERA("%s"), ", \"ApertureSize\": \"0.5\"");
    snprintf(mats, sizeof mats, MATERIALS, "0");
    snprintf(objs, sizeof objs, OBJECTS, "0 0 0");
    assert_null(rtl_scene_load(fixture_scene_lit(cam, "\"AmbientLight\": \"20 20 20\"", mats, VERTICES, objs)));
    assert_non_null(strstr(rtl_get_error_message(), "Scene.Cameras.Camera.FocusDistance: missing required key"));
}

static void motion_blur_of_a_plane_is_refused_by_name(void **state)
{
    (void)state;
    char cam[1024], mats[1024];
    snprintf(cam, sizeof cam, CAMERA("%s"), "");
    snprintf(mats, sizeof mats, MATERIALS, "0");
    rtl_scene *s = rtl_scene_load(fixture_scene_lit(
        cam, "\"AmbientLight\": \"20 20 20\"", mats, VERTICES,
        "\"Plane\": {\"Material\": \"1\", \"Point\": \"1\", \"Normal\": \"0 1 0\", \"MotionBlur\": \"0 1 0\"}"));
    assert_non_null(s);
    assert_int_equal(rtl_scene_unsupported_count(s), 1);
    assert_non_null(strstr(rtl_scene_unsupported(s, 0), "not supported: motion blur of a plane"));
    rtl_scene_release(s);
}

/* ---- adaptive sampling and light samples ---------------------------- */

static int same_samples(rtl_image *a, rtl_image *b)
{
    return !memcmp(rtl_image_samples(a), rtl_image_samples(b), W * W * sizeof(float));
}

/* Flat, fully lit floor stops after the first round; the soft shadow's
 * edge and the moving sphere take more, up to the cap. */
static void adaptive_sampling_takes_fewer_samples_where_a_pixel_is_certain(void **state)
{
    (void)state;
    rtl_scene *s = hw3_scene();
    rtl_image *uniform = render(s, "spp", "64", NULL);
    rtl_image *adaptive = render(s, "spp", "64", "adaptive", "4", "stats", "on", NULL);
    assert_false(same(uniform, adaptive));
    assert_true(stat_of(s, "render.samples_per_pixel.min") == 16);
    assert_true(stat_of(s, "render.samples_per_pixel.max") == 64);
    assert_true(stat_of(s, "render.samples_per_pixel.mean") < 60);
    assert_true(stat_of(s, "render.rays.primary") == stat_of(s, "render.samples_per_pixel.mean") * W * W);
    rtl_image_release(uniform);
    rtl_image_release(adaptive);
    rtl_scene_release(s);
}

static void adaptive_sampling_gives_the_same_image_on_any_thread_count(void **state)
{
    (void)state;
    rtl_scene *s = hw3_scene();
    rtl_image *one = render(s, "spp", "64", "adaptive", "1", "threads", "1", NULL);
    rtl_image *two = render(s, "spp", "64", "adaptive", "1", "threads", "2", NULL);
    assert_true(same(one, two) && same_samples(one, two));
    rtl_image_release(one);
    rtl_image_release(two);
    rtl_scene_release(s);
}

/* A pixel's counts only double from the minimum, never past the cap. */
static void adaptive_counts_double_from_the_minimum_up_to_the_cap(void **state)
{
    (void)state;
    rtl_scene *s = hw3_scene();
    rtl_image *img = render(s, "spp", "40", "adaptive", "0.5", "adaptive-min", "5", NULL);
    const float *n = rtl_image_samples(img);
    for (int i = 0; i < W * W; i++)
        if (n[i] != 5 && n[i] != 10 && n[i] != 20 && n[i] != 40)
            fail_msg("pixel %d took %g samples", i, n[i]);
    rtl_image_release(img);
    rtl_scene_release(s);
}

/* Every sampled render records each pixel's count and the variance of
 * its mean; one sample a pixel records none. */
static void a_sampled_render_records_counts_and_variance(void **state)
{
    (void)state;
    rtl_scene *s = hw3_scene();
    rtl_image *img = render(s, NULL), *one = render(s, "spp", "1", NULL);
    const float *n = rtl_image_samples(img), *v = rtl_image_variance(img);
    assert_non_null(n);
    double most = 0;
    for (int i = 0; i < W * W; i++) {
        assert_true(n[i] == 16);
        for (int k = 0; k < 3; k++) {
            assert_true(v[i * 3 + k] >= 0);
            most = v[i * 3 + k] > most ? v[i * 3 + k] : most;
        }
    }
    assert_true(most > 0);
    assert_null(rtl_image_samples(one));
    assert_null(rtl_image_variance(one));
    rtl_image_release(img);
    rtl_image_release(one);
    rtl_scene_release(s);
}

static void the_samples_heatmap_maps_a_sampled_renders_counts(void **state)
{
    (void)state;
    rtl_scene *s = hw3_scene();
    rtl_settings *st = rtl_settings_new();
    assert_int_equal(rtl_settings_set(st, "adaptive", "1"), RTL_ERROR_NONE);
    assert_int_equal(rtl_settings_set(st, "spp", "64"), RTL_ERROR_NONE);
    double top = 0;
    rtl_image *heat = rtl_render_heatmap(s, 0, st, "spp", &top);
    assert_non_null(heat);
    assert_true(top == 64);
    assert_true(rtl_image_width(heat) > W);
    rtl_image_release(heat);
    assert_int_equal(rtl_settings_set(st, "spp", "1"), RTL_ERROR_NONE);
    assert_null(rtl_render_heatmap(s, 0, st, "spp", &top));
    assert_non_null(strstr(rtl_get_error_message(), "one sample a pixel"));
    rtl_settings_release(st);
    rtl_scene_release(s);
}

/* K shadow rays to the area light per hit: one is the default, and K
 * multiply the area-light shadow rays (a perfect mirror, so that the
 * same rays hit the same points; a little fewer than K times, since some
 * points of the light lie below a hit's horizon) and change the image;
 * K x the samples may not pass 2^21. */
static void light_samples_send_k_shadow_rays_to_each_area_light(void **state)
{
    (void)state;
    rtl_scene *s = scene(", \"NumSamples\": \"4\"", "0 -1 0", "2000 2000 2000", "0 0 0", "0");
    rtl_image *a = render(s, "stats", "on", NULL);
    double one = stat_of(s, "render.rays.area_shadow");
    rtl_image *b = render(s, "light-samples", "1", NULL), *c = render(s, "light-samples", "4", "stats", "on", NULL);
    assert_true(one > 0);
    double four = stat_of(s, "render.rays.area_shadow");
    assert_true(four > 3.6 * one && four <= 4 * one);
    assert_true(same(a, b));
    assert_false(same(a, c));
    rtl_settings *st = rtl_settings_new();
    assert_int_equal(rtl_settings_set(st, "light-samples", "1024"), RTL_ERROR_NONE);
    assert_int_equal(rtl_settings_set(st, "spp", "4096"), RTL_ERROR_NONE);
    assert_null(rtl_render(s, 0, st));
    assert_non_null(strstr(rtl_get_error_message(), "light-samples: 1024 x 4096 samples a pixel"));
    rtl_settings_release(st);
    rtl_image_release(a);
    rtl_image_release(b);
    rtl_image_release(c);
    rtl_scene_release(s);
}

/* A hit's K light samples are parts of its sample: over a pixel's N
 * samples, K x N points of the light stratified as one set. */
static void light_samples_of_all_a_pixels_samples_are_stratified_together(void **state)
{
    (void)state;
    rtl_pixel_sampler s = {0}, part;
    int hits[16] = {0};
    for (uint32_t i = 0; i < 4; i++) {
        rtl_sampler_start(&s, 1, 7, 4, i);
        for (uint32_t k = 0; k < 4; k++) {
            rtl_real a, b;
            rtl_sampler_split(&s, 4, k, &part);
            rtl_sample_2d(&part, RTL_DIM_BOUNCE + 1, &a, &b);
            hits[(int)(a * 4) + 4 * (int)(b * 4)]++;
        }
    }
    for (int c = 0; c < 16; c++)
        assert_int_equal(hits[c], 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_seed_gives_the_same_image_on_any_thread_count_and_accelerator),
        cmocka_unit_test(another_seed_or_sample_count_changes_the_image),
        cmocka_unit_test(every_sampler_gives_the_same_image_on_any_thread_count),
        cmocka_unit_test(spp_overrides_num_samples_and_stats_count_each_light_kind),
        cmocka_unit_test(one_sample_is_the_ray_through_the_pixel_centre),
        cmocka_unit_test(area_light_at_its_centre_lights_as_a_point_light_of_radiance_times_area),
        cmocka_unit_test(area_light_lights_both_of_its_sides),
        cmocka_unit_test(each_sampling_stage_changes_the_image),
        cmocka_unit_test(each_sampling_bug_changes_the_image),
        cmocka_unit_test(roughness_blurs_the_reflection_and_zero_is_the_mirror),
        cmocka_unit_test(an_aperture_needs_a_focus_distance),
        cmocka_unit_test(motion_blur_of_a_plane_is_refused_by_name),
        cmocka_unit_test(adaptive_sampling_takes_fewer_samples_where_a_pixel_is_certain),
        cmocka_unit_test(adaptive_sampling_gives_the_same_image_on_any_thread_count),
        cmocka_unit_test(adaptive_counts_double_from_the_minimum_up_to_the_cap),
        cmocka_unit_test(a_sampled_render_records_counts_and_variance),
        cmocka_unit_test(the_samples_heatmap_maps_a_sampled_renders_counts),
        cmocka_unit_test(light_samples_send_k_shadow_rays_to_each_area_light),
        cmocka_unit_test(light_samples_of_all_a_pixels_samples_are_stratified_together),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
