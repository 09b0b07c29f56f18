/* What adding an integrator, a BRDF or a light costs: each is a table
 * entry behind one interface (integrators/integrator.h, materials/bsdf.h,
 * lights/light.h), and nothing else in the renderer knows its kind. The
 * normals integrator is registered as any other; the BRDF and the lights
 * here are defined in this file alone and put into a loaded scene, and
 * they render through the same code as the built-in ones. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "fixtures.h"
#include "integrators/integrator.h"
#include "lights/light.h"
#include "materials/bsdf.h"
#include "rtlab.h"
#include "scene/scene.h"

/* A matte white triangle at z = -2 facing the camera; the centre pixel's
 * ray (0.125, -0.125, -1) meets it at (0.25, -0.25, -2). */
#define MATTE "\"Material\": {\"_id\": \"1\", \"DiffuseReflectance\": \"1 1 1\"}"

static rtl_scene *load(const char *lights)
{
    rtl_scene *s = rtl_scene_load(fixture_scene_lit(CAMERA_OK, lights, MATTE, VERTICES_OK, OBJECTS_OK));
    assert_non_null(s);
    return s;
}

/* Pixel (x, y)'s colour, rendered with setting key = value (NULL: none). */
static void pixel(rtl_scene *s, const char *key, const char *value, int x, int y, float rgb[3])
{
    rtl_settings *st = rtl_settings_new();
    if (key)
        assert_int_equal(rtl_settings_set(st, key, value), RTL_ERROR_NONE);
    rtl_image *img = rtl_render(s, 0, st);
    assert_non_null(img);
    memcpy(rgb, rtl_image_data(img) + (y * 8 + x) * 3, 3 * sizeof(float));
    rtl_image_release(img);
    rtl_settings_release(st);
}

static void the_integrators_are_listed_with_whitted_the_default_first(void **state)
{
    (void)state;
    assert_true(rtl_integrator_count() >= 3);
    assert_string_equal(rtl_integrator_name(0), "whitted");
    assert_string_equal(rtl_integrator_name(1), "path");
    assert_string_equal(rtl_integrator_name(2), "normals");
    assert_null(rtl_integrator_name(rtl_integrator_count()));
    rtl_settings *st = rtl_settings_new();
    assert_string_equal(rtl_settings_get(st, "integrator"), "scene"); /* each camera's Renderer */
    assert_int_equal(rtl_settings_set(st, "integrator", "bidirectional"), RTL_ERROR_INVALID_ARGUMENT);
    rtl_settings_release(st);
}

/* The triangle's normal is +z: (0 + 1, 0 + 1, 1 + 1) / 2 x 255. */
static void the_normals_integrator_shows_the_shading_normal_as_colour(void **state)
{
    (void)state;
    rtl_scene *s = load(LIGHTS_OK);
    float c[3];
    pixel(s, "integrator", "normals", 4, 4, c);
    assert_float_equal(c[0], 127.5f, 1e-4f);
    assert_float_equal(c[1], 127.5f, 1e-4f);
    assert_float_equal(c[2], 255.0f, 1e-4f);
    pixel(s, "integrator", "normals", 0, 0, c); /* a miss: the background */
    assert_float_equal(c[0], 10.0f, 0);
    rtl_scene_release(s);
}

/* f cos = 0.5 cos in red only: a BRDF the tables do not list. */
static rtl_vec3 half_red(const rtl_bsdf *b, const rtl_surface *sf, rtl_vec3 wi, rtl_real cos_i)
{
    (void)b, (void)sf, (void)wi;
    return v3(0.5f * cos_i, 0, 0);
}

static const rtl_bsdf_type half_red_brdf = {
    .name = "half-red", .stage = RTL_STAGE_AMBIENT, .eval = half_red, .pdf = rtl_bsdf_no_pdf};

/* Ambient 25 x 0 plus 0.5 cos x 1000 / d^2 from the point light at the
 * camera, d^2 = 4.125, cos = 2 / sqrt(4.125). */
static void a_brdf_of_its_own_file_shades_through_the_bsdf_interface(void **state)
{
    (void)state;
    rtl_scene *s = load(LIGHTS_OK);
    s->materials[0].brdf = &half_red_brdf;
    float c[3];
    pixel(s, NULL, NULL, 4, 4, c);
    assert_float_equal(c[0], 0.5 * (2 / sqrt(4.125)) * 1000 / 4.125, 1e-3);
    assert_float_equal(c[1], 0, 0);
    rtl_scene_release(s);
}

/* A light one unit in front of whatever point asks, of intensity 100. */
static rtl_light_sample in_front(const rtl_light *l, rtl_vec3 p, rtl_vec3 n, rtl_real u1, rtl_real u2,
                                 const rtl_light_options *o)
{
    (void)l, (void)n, (void)u1, (void)u2, (void)o;
    return (rtl_light_sample){rtl_lanes4_of(v3_add(p, v3(0, 0, 1))), rtl_lanes4_of(v3(100, 100, 100))};
}

static const rtl_light_type in_front_light = {.key = "InFront", .flags = RTL_LIGHT_DELTA, .sample = in_front};

/* Diffuse 1 x cos 1 x 100 / 1^2, whatever the point. */
static void a_light_of_its_own_file_lights_through_the_light_interface(void **state)
{
    (void)state;
    rtl_scene *s = load(LIGHTS_OK);
    s->lights[0].type = &in_front_light;
    float c[3];
    pixel(s, NULL, NULL, 4, 4, c);
    assert_float_equal(c[0], 100.0f, 1e-3f);
    pixel(s, NULL, NULL, 4, 3, c);
    assert_float_equal(c[0], 100.0f, 1e-3f);
    rtl_scene_release(s);
}

static rtl_light_sample dark(const rtl_light *l, rtl_vec3 p, rtl_vec3 n, rtl_real u1, rtl_real u2,
                             const rtl_light_options *o)
{
    (void)l, (void)n, (void)u1, (void)u2, (void)o;
    return (rtl_light_sample){rtl_lanes4_of(v3_add(p, v3(0, 0, 1))), rtl_lanes4_of(v3(0, 0, 0))};
}

static rtl_vec3 sky(const rtl_light *l, const rtl_ray *r, const rtl_light_options *o)
{
    (void)l, (void)r, (void)o;
    return v3(7, 8, 9);
}

static const rtl_light_type sky_light = {
    .key = "Sky", .flags = RTL_LIGHT_DELTA | RTL_LIGHT_INFINITE, .sample = dark, .escaped = sky};

/* Without one the background (10 20 30), with one what it sends. */
static void an_escaped_ray_sees_what_the_infinite_lights_send(void **state)
{
    (void)state;
    rtl_scene *s = load(LIGHTS_OK);
    float c[3];
    pixel(s, NULL, NULL, 0, 0, c);
    assert_float_equal(c[2], 30.0f, 0);
    s->lights[0].type = &sky_light;
    s->ninfinite = 1;
    pixel(s, NULL, NULL, 0, 0, c);
    assert_float_equal(c[0], 7.0f, 0);
    assert_float_equal(c[1], 8.0f, 0);
    assert_float_equal(c[2], 9.0f, 0);
    rtl_scene_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(the_integrators_are_listed_with_whitted_the_default_first),
        cmocka_unit_test(the_normals_integrator_shows_the_shading_normal_as_colour),
        cmocka_unit_test(a_brdf_of_its_own_file_shades_through_the_bsdf_interface),
        cmocka_unit_test(a_light_of_its_own_file_lights_through_the_light_interface),
        cmocka_unit_test(an_escaped_ray_sees_what_the_infinite_lights_send),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
