/* The course milestones (--stage) and the classic mistakes (--bug): each
 * changes exactly what it should, and the defaults are the full renderer. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>

#include "fixtures.h"
#include "rtlab.h"

#define DEMO_SMALL RTLAB_SOURCE_ROOT "/experiments/scenes/demo_small.json"

static rtl_image *render(rtl_scene *s, const char *stage, const char *bug)
{
    rtl_settings *st = rtl_settings_new();
    assert_int_equal(rtl_settings_set(st, "stage", stage), RTL_ERROR_NONE);
    assert_int_equal(rtl_settings_set(st, "bug", bug), RTL_ERROR_NONE);
    rtl_image *img = rtl_render(s, 0, st);
    rtl_settings_release(st);
    assert_non_null(img);
    return img;
}

static size_t values(const rtl_image *img) { return (size_t)rtl_image_width(img) * rtl_image_height(img) * 3; }

/* How many channel values differ between two renders. */
static size_t differing(rtl_image *a, rtl_image *b)
{
    size_t n = 0;
    for (size_t i = 0; i < values(a); i++)
        n += rtl_image_data(a)[i] != rtl_image_data(b)[i];
    return n;
}

static rtl_scene *demo(void)
{
    rtl_scene *s = rtl_scene_load(DEMO_SMALL);
    assert_non_null(s);
    return s;
}

/* One material everywhere (ambient 0.5 0.2 1 under ambient light 25), a
 * sphere in front of a mesh above a floor, a light above. */
static rtl_scene *one_material(void)
{
    const char *mat = "\"Material\": {\"_id\": \"1\", \"AmbientReflectance\": \"0.5 0.2 1\","
                      " \"DiffuseReflectance\": \"1 1 1\", \"SpecularReflectance\": \"1 1 1\", \"PhongExponent\": \"20\"}";
    const char *lights = "\"AmbientLight\": \"25 25 25\", \"PointLight\": {\"Position\": \"0 3 0\", \"Intensity\": \"500 500 500\"}";
    const char *objects = OBJECTS_OK ", \"Sphere\": {\"Material\": \"1\", \"Center\": \"3\", \"Radius\": \"0.5\"},"
                                     " \"Plane\": {\"Material\": \"1\", \"Point\": \"4\", \"Normal\": \"0 1 0\"}";
    rtl_scene *s = rtl_scene_load(fixture_scene_lit(CAMERA_OK, lights, mat, VERTICES_OK, objects));
    assert_non_null(s);
    return s;
}

static void every_stage_and_bug_renders(void **state)
{
    (void)state;
    rtl_scene *s = demo();
    assert_int_equal(rtl_stage_count(), 30);
    for (int i = 0; i < rtl_stage_count(); i++)
        rtl_image_release(render(s, rtl_stage_name(i), "none"));
    for (int i = 0; i < rtl_bug_count(); i++)
        rtl_image_release(render(s, "smooth", rtl_bug_name(i)));
    rtl_scene_release(s);
}

static void default_stage_is_the_full_renderer(void **state)
{
    (void)state;
    rtl_scene *s = demo();
    rtl_image *full = rtl_render(s, 0, NULL), *smooth = render(s, "smooth", "none");
    assert_int_equal(differing(full, smooth), 0);
    rtl_image_release(full);
    rtl_image_release(smooth);
    rtl_scene_release(s);
}

static void hit_stage_is_white_on_hits_and_background_elsewhere(void **state)
{
    (void)state;
    rtl_scene *s = one_material();
    rtl_image *img = render(s, "hit", "none");
    const float *px = rtl_image_data(img);
    for (size_t i = 0; i < values(img); i += 3) {
        int white = px[i] == 255 && px[i + 1] == 255 && px[i + 2] == 255;
        int background = px[i] == 10 && px[i + 1] == 20 && px[i + 2] == 30;
        assert_true(white || background);
    }
    rtl_image_release(img);
    rtl_scene_release(s);
}

static void ambient_stage_is_reflectance_times_light_wherever_it_hits(void **state)
{
    (void)state;
    rtl_scene *s = one_material();
    rtl_image *img = render(s, "ambient", "none"), *hit = render(s, "hit", "none");
    size_t hits = 0;
    for (size_t i = 0; i < values(img); i += 3) {
        if (rtl_image_data(hit)[i] != 255)
            continue;
        hits++;
        assert_float_equal(rtl_image_data(img)[i], 12.5f, 1e-5f);
        assert_float_equal(rtl_image_data(img)[i + 1], 5.0f, 1e-5f);
        assert_float_equal(rtl_image_data(img)[i + 2], 25.0f, 1e-5f);
    }
    assert_true(hits > 20);
    rtl_image_release(img);
    rtl_image_release(hit);
    rtl_scene_release(s);
}

/* Each stage from ambient to shadows changes the image; diffuse and
 * specular only add light, shadows only take it away. */
static void lighting_stages_add_then_shadows_take_away(void **state)
{
    (void)state;
    rtl_scene *s = one_material();
    rtl_image *amb = render(s, "ambient", "none"), *dif = render(s, "diffuse", "none");
    rtl_image *spe = render(s, "specular", "none"), *sha = render(s, "shadows", "none");
    assert_true(differing(amb, dif) > 0 && differing(dif, spe) > 0 && differing(spe, sha) > 0);
    for (size_t i = 0; i < values(amb); i++) {
        assert_true(rtl_image_data(dif)[i] >= rtl_image_data(amb)[i]);
        assert_true(rtl_image_data(spe)[i] >= rtl_image_data(dif)[i]);
        assert_true(rtl_image_data(sha)[i] <= rtl_image_data(spe)[i]);
    }
    rtl_image_release(amb);
    rtl_image_release(dif);
    rtl_image_release(spe);
    rtl_image_release(sha);
    rtl_scene_release(s);
}

/* The demo has a mirror, a conductor, a glass sphere and a smooth torus:
 * each later stage changes it. */
static void each_material_and_smooth_stage_changes_the_demo(void **state)
{
    (void)state;
    rtl_scene *s = demo();
    const char *stages[] = {"shadows", "mirror", "conductor", "dielectric", "smooth"};
    rtl_image *prev = render(s, stages[0], "none");
    for (int i = 1; i < 5; i++) {
        rtl_image *next = render(s, stages[i], "none");
        if (differing(prev, next) == 0)
            fail_msg("stage %s renders the same as %s", stages[i], stages[i - 1]);
        rtl_image_release(prev);
        prev = next;
    }
    rtl_image_release(prev);
    rtl_scene_release(s);
}

static void no_shadow_epsilon_darkens_lit_surfaces_with_acne(void **state)
{
    (void)state;
    rtl_scene *s = demo();
    rtl_image *good = render(s, "smooth", "none"), *acne = render(s, "smooth", "no-shadow-epsilon");
    double sum_good = 0, sum_acne = 0;
    for (size_t i = 0; i < values(good); i++) {
        sum_good += rtl_image_data(good)[i];
        sum_acne += rtl_image_data(acne)[i];
    }
    assert_true(sum_acne < sum_good * 0.98);
    rtl_image_release(good);
    rtl_image_release(acne);
    rtl_scene_release(s);
}

static void no_normal_flip_changes_only_what_glass_shows(void **state)
{
    (void)state;
    rtl_scene *s = demo();
    rtl_image *good = render(s, "smooth", "none"), *bad = render(s, "smooth", "no-normal-flip");
    size_t n = differing(good, bad);
    assert_true(n > 0 && n < values(good) / 4);
    rtl_image_release(good);
    rtl_image_release(bad);
    rtl_scene_release(s);
}

static void unnormalized_u_stretches_when_up_is_tilted(void **state)
{
    (void)state;
    /* Up not perpendicular to the gaze: |up x w| = 0.6. */
    char cam[1024];
    snprintf(cam, sizeof cam, "%s", CAMERA_OK);
    memcpy(strstr(cam, "\"0 1 0\""), "\"0 3 4\"", 7);
    rtl_scene *s = rtl_scene_load(fixture_scene(cam, MATERIALS_OK, VERTICES_OK, OBJECTS_OK));
    assert_non_null(s);
    rtl_image *good = render(s, "smooth", "none"), *bad = render(s, "smooth", "unnormalized-u");
    assert_true(differing(good, bad) > 0);
    rtl_image_release(good);
    rtl_image_release(bad);
    /* With up perpendicular and unit, the bug has nothing to break. */
    rtl_scene *t = one_material();
    good = render(t, "smooth", "none"), bad = render(t, "smooth", "unnormalized-u");
    assert_int_equal(differing(good, bad), 0);
    rtl_image_release(good);
    rtl_image_release(bad);
    rtl_scene_release(s);
    rtl_scene_release(t);
}

static void cross_mesh_normals_change_meshes_that_share_vertices(void **state)
{
    (void)state;
    /* Two smooth meshes folded along a shared edge (vertices 1 and 2). */
    const char *verts = "\"_data\": \"-1 0 -3 1 0 -3 0 1 -2 0 -1 -2\"";
    const char *objects = "\"Mesh\": [{\"Material\": \"1\", \"_shadingMode\": \"smooth\", \"Faces\": {\"_data\": \"1 2 3\"}},"
                          " {\"Material\": \"1\", \"_shadingMode\": \"smooth\", \"Faces\": {\"_data\": \"2 1 4\"}}]";
    rtl_scene *s = rtl_scene_load(fixture_scene(CAMERA_OK, MATERIALS_OK, verts, objects));
    assert_non_null(s);
    rtl_image *good = render(s, "smooth", "none"), *bad = render(s, "smooth", "cross-mesh-normals");
    assert_true(differing(good, bad) > 0);
    rtl_image_release(good);
    rtl_image_release(bad);
    rtl_scene_release(s);
}

/* The HW2 kind of scene: a sphere scaled into an ellipsoid, a triangle
 * moved by two transformations, and an instance of it that resets them,
 * seen from the light. */
static rtl_scene *transformed(void)
{
    static const char text[] =
        "{\"Scene\": {\"Cameras\": {\"Camera\": {\"Position\": \"0 0 0\", \"Gaze\": \"0 0 -1\", \"Up\": \"0 1 0\","
        " \"NearPlane\": \"-1 1 -1 1\", \"NearDistance\": \"1\", \"ImageResolution\": \"32 32\", \"ImageName\": \"m.png\"}},"
        " \"Lights\": {" LIGHTS_OK "}, \"Materials\": {" MATERIALS_OK "},"
        " \"Transformations\": {\"Translation\": {\"_id\": \"1\", \"_data\": \"1 0 0\"},"
        " \"Rotation\": {\"_id\": \"1\", \"_data\": \"90 0 0 1\"}, \"Scaling\": {\"_id\": \"1\", \"_data\": \"1.5 0.6 1\"}},"
        " \"VertexData\": {\"_data\": \"-1 -1 -4  1 -1 -4  0 1 -4  -1.2 -1.2 -3\"},"
        " \"Objects\": {\"Mesh\": {\"_id\": \"1\", \"Material\": \"1\", \"Transformations\": \"t1 r1\","
        " \"Faces\": {\"_data\": \"1 2 3\"}}, \"MeshInstance\": {\"_baseMeshId\": \"1\", \"_resetTransform\": \"true\","
        " \"Transformations\": \"s1\"}, \"Sphere\": {\"Material\": \"1\", \"Center\": \"4\", \"Radius\": \"0.8\","
        " \"Transformations\": \"s1\"}}}}";
    rtl_scene *s = rtl_scene_load(fixture_write(fixture_dir(), "hw2.json", text, strlen(text)));
    assert_non_null(s);
    return s;
}

static void transformation_bug_changes_the_image(const char *bug)
{
    rtl_scene *s = transformed();
    rtl_image *good = render(s, "smooth", "none"), *bad = render(s, "smooth", bug);
    if (!(differing(good, bad) > 0))
        fail_msg("--bug %s changed nothing", bug);
    rtl_image_release(good);
    rtl_image_release(bad);
    rtl_scene_release(s);
}

static void normals_by_m_shades_an_ellipsoid_wrongly(void **state)
{
    (void)state;
    transformation_bug_changes_the_image("normals-by-m");
}

static void reversed_transforms_moves_an_object_with_two_of_them(void **state)
{
    (void)state;
    transformation_bug_changes_the_image("reversed-transforms");
}

static void ignore_reset_moves_an_instance_that_resets(void **state)
{
    (void)state;
    transformation_bug_changes_the_image("ignore-reset");
}

static void every_bug_can_be_on_at_once(void **state)
{
    (void)state;
    char all[400] = "";
    for (int i = 0; i < rtl_bug_count(); i++)
        snprintf(all + strlen(all), sizeof all - strlen(all), "%s%s", i ? "," : "", rtl_bug_name(i));
    rtl_settings *st = rtl_settings_new();
    assert_int_equal(rtl_settings_set(st, "bug", all), RTL_ERROR_NONE);
    assert_string_equal(rtl_settings_get(st, "bug"), all);
    rtl_settings_release(st);
}

static void unknown_stage_and_bug_list_the_valid_ones(void **state)
{
    (void)state;
    rtl_settings *st = rtl_settings_new();
    assert_int_equal(rtl_settings_set(st, "stage", "texture"), RTL_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(rtl_get_error_message(), "hit, ambient, diffuse"));
    assert_int_equal(rtl_settings_set(st, "bug", "no-shadow-epsilon,typo"), RTL_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(rtl_get_error_message(), "'typo' is not one of: none, unnormalized-u"));
    assert_int_equal(rtl_settings_set(st, "bug", "no-shadow-epsilon,unnormalized-u"), RTL_ERROR_NONE);
    assert_string_equal(rtl_settings_get(st, "bug"), "no-shadow-epsilon,unnormalized-u");
    rtl_settings_release(st);
}

static void heatmap_counts_more_where_the_geometry_is(void **state)
{
    (void)state;
    rtl_scene *s = demo();
    rtl_settings *st = rtl_settings_new();
    rtl_settings_set(st, "accel", "bvh-sah");
    double top = 0;
    rtl_image *img = rtl_render_heatmap(s, 0, st, "nodes", &top);
    assert_non_null(img);
    assert_true(rtl_image_width(img) > 96 && rtl_image_height(img) == 72); /* the bar is beside */
    assert_true(top >= 2);
    assert_null(rtl_render_heatmap(s, 0, st, "colours", &top));
    assert_int_equal(rtl_get_error(), RTL_ERROR_INVALID_ARGUMENT);
    rtl_image_release(img);
    rtl_settings_release(st);
    rtl_scene_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_stage_and_bug_renders),
        cmocka_unit_test(default_stage_is_the_full_renderer),
        cmocka_unit_test(hit_stage_is_white_on_hits_and_background_elsewhere),
        cmocka_unit_test(ambient_stage_is_reflectance_times_light_wherever_it_hits),
        cmocka_unit_test(lighting_stages_add_then_shadows_take_away),
        cmocka_unit_test(each_material_and_smooth_stage_changes_the_demo),
        cmocka_unit_test(no_shadow_epsilon_darkens_lit_surfaces_with_acne),
        cmocka_unit_test(no_normal_flip_changes_only_what_glass_shows),
        cmocka_unit_test(unnormalized_u_stretches_when_up_is_tilted),
        cmocka_unit_test(cross_mesh_normals_change_meshes_that_share_vertices),
        cmocka_unit_test(normals_by_m_shades_an_ellipsoid_wrongly),
        cmocka_unit_test(reversed_transforms_moves_an_object_with_two_of_them),
        cmocka_unit_test(ignore_reset_moves_an_instance_that_resets),
        cmocka_unit_test(every_bug_can_be_on_at_once),
        cmocka_unit_test(unknown_stage_and_bug_list_the_valid_ones),
        cmocka_unit_test(heatmap_counts_more_where_the_geometry_is),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
