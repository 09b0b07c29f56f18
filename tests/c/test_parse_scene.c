/* The JSON scene reader: what it accepts, and the one-line error it gives
 * for each kind of malformed input. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>

#include "fixtures.h"
#include "rtlab.h"
#include "scene/scene.h"

/* Loads a scene that must fail with code; checks the message is one line
 * that names the file and contains `where` and `what`. */
static void assert_load_fails_with(rtl_error code, const char *path, const char *where, const char *what)
{
    rtl_scene *s = rtl_scene_load(path);
    const char *msg = rtl_get_error_message();
    if (s || !strstr(msg, path) || !strstr(msg, where) || !strstr(msg, what) || strchr(msg, '\n'))
        fail_msg("for %s expected an error naming '%s' and '%s', got: %s", path, where, what, s ? "(loaded)" : msg);
    assert_int_equal(rtl_get_error(), code);
}

static void assert_load_fails(const char *path, const char *where, const char *what)
{
    assert_load_fails_with(RTL_ERROR_INVALID_SCENE, path, where, what);
}

static void valid_scene_loads_every_primitive_kind(void **state)
{
    (void)state;
    const char *objects = OBJECTS_OK ", \"Triangle\": {\"Material\": \"1\", \"Indices\": \"1 2 3\"},"
                                     " \"Sphere\": {\"Material\": \"1\", \"Center\": \"3\", \"Radius\": \"0.5\"},"
                                     " \"Plane\": {\"Material\": \"1\", \"Point\": \"4\", \"Normal\": \"0 1 0\"}";
    rtl_scene *s = rtl_scene_load(fixture_scene(CAMERA_OK, MATERIALS_OK, VERTICES_OK, objects));
    assert_non_null(s);
    assert_int_equal(rtl_scene_primitive_count(s), 4);
    assert_int_equal(rtl_scene_camera_count(s), 1);
    assert_string_equal(rtl_scene_camera_image_name(s, 0), "t.png");
    assert_int_equal(rtl_scene_camera_width(s, 0), 8);
    assert_int_equal(rtl_scene_unsupported_count(s), 0);
    rtl_scene_release(s);
}

static void arrays_and_single_objects_are_both_accepted(void **state)
{
    (void)state;
    const char *objects = "\"Mesh\": [{\"Material\": \"1\", \"Faces\": {\"_data\": \"1 2 3\"}},"
                          " {\"Material\": \"1\", \"Faces\": {\"_data\": \"3 2 1 1 2 4\"}}]";
    rtl_scene *s = rtl_scene_load(fixture_scene("\"Camera\": [" CAMERA_BODY "]", MATERIALS_OK, VERTICES_OK, objects));
    assert_non_null(s);
    assert_int_equal(rtl_scene_primitive_count(s), 3);
    rtl_scene_release(s);
}

static void look_at_camera_is_accepted(void **state)
{
    (void)state;
    const char *cam = "\"Camera\": {\"_id\": \"7\", \"_type\": \"lookAt\", \"Position\": \"0 0 5\","
                      " \"GazePoint\": \"0 0 0\", \"Up\": \"0 1 0\", \"FovY\": \"45\", \"NearDistance\": \"1\","
                      " \"ImageResolution\": \"16 8\", \"ImageName\": \"l.png\"}";
    rtl_scene *s = rtl_scene_load(fixture_scene(cam, MATERIALS_OK, VERTICES_OK, OBJECTS_OK));
    assert_non_null(s);
    assert_int_equal(rtl_scene_camera_find(s, "7"), 0);
    rtl_scene_release(s);
}

/* Two cameras with Handedness n. */
static const char *two_cameras(const char *n)
{
    static char c2[1024];
    snprintf(c2, sizeof c2,
             "\"Camera\": [{\"Handedness\": \"%s\", \"_id\": \"1\", \"Position\": \"0 0 0\", \"Gaze\": \"0 0 -1\","
             " \"Up\": \"0 1 0\", \"NearPlane\": \"-1 1 -1 1\", \"NearDistance\": \"1\","
             " \"ImageResolution\": \"8 8\", \"ImageName\": \"a.png\"},"
             " {\"Handedness\": \"%s\", \"_id\": \"2\", \"Position\": \"0 0 0\", \"Gaze\": \"0 0 -1\","
             " \"Up\": \"0 1 0\", \"NearPlane\": \"-1 1 -1 1\", \"NearDistance\": \"1\","
             " \"ImageResolution\": \"8 8\", \"ImageName\": \"b.png\"}]",
             n, n);
    return c2;
}

static void unsupported_key_is_listed_once_per_key_not_a_load_error(void **state)
{
    (void)state;
    rtl_scene *s = rtl_scene_load(fixture_scene(two_cameras("left"), MATERIALS_OK, VERTICES_OK, OBJECTS_OK));
    assert_non_null(s);
    assert_int_equal(rtl_scene_unsupported_count(s), 1);
    const char *line = rtl_scene_unsupported(s, 0);
    assert_non_null(strstr(line, "Scene.Cameras.Camera[0].Handedness: not supported: a left-handed camera"));
    assert_non_null(strstr(line, "(2 times)"));
    rtl_scene_release(s);
}

static void key_whose_value_cannot_change_the_image_is_accepted(void **state)
{
    (void)state;
    rtl_scene *s = rtl_scene_load(fixture_scene(two_cameras("right"), MATERIALS_OK, VERTICES_OK, OBJECTS_OK));
    assert_non_null(s);
    assert_int_equal(rtl_scene_unsupported_count(s), 0);
    rtl_scene_release(s);
}

static void misspelt_key_is_unsupported_by_name(void **state)
{
    (void)state;
    const char *objects = "\"Mesh\": {\"Materail\": \"1\", \"Material\": \"1\", \"Faces\": {\"_data\": \"1 2 3\"}}";
    rtl_scene *s = rtl_scene_load(fixture_scene(CAMERA_OK, MATERIALS_OK, VERTICES_OK, objects));
    assert_non_null(s);
    assert_int_equal(rtl_scene_unsupported_count(s), 1);
    assert_non_null(strstr(rtl_scene_unsupported(s, 0), "Scene.Objects.Mesh.Materail: unknown key, not supported"));
    rtl_scene_release(s);
}

static const char PT_CAMERA[] = "\"Camera\": {\"Position\": \"0 0 0\", \"Gaze\": \"0 0 -1\", \"Up\": \"0 1 0\","
                                " \"NearPlane\": \"-1 1 -1 1\", \"NearDistance\": \"1\", \"ImageResolution\": \"4 4\","
                                " \"ImageName\": \"a.png\", \"Renderer\": \"PathTracing\"%s}";

static rtl_scene *path_traced(const char *keys)
{
    char camera[1024];
    snprintf(camera, sizeof camera, PT_CAMERA, keys);
    return rtl_scene_load(fixture_scene(camera, MATERIALS_OK, VERTICES_OK, OBJECTS_OK));
}

static void renderer_params_switch_on_the_estimators_they_name(void **state)
{
    (void)state;
    rtl_scene *s = path_traced(", \"RendererParams\": \"NextEventEstimation MIS_BALANCE RussianRoulette\","
                               " \"MinRecursionDepth\": \"3\", \"SplittingFactor\": \"4\", \"SampleMaxVal\": \"90\"");
    assert_non_null(s);
    assert_int_equal(rtl_scene_unsupported_count(s), 0);
    const rtl_camera *c = &s->cameras[0];
    assert_true(c->path_tracing);
    assert_true(c->path.nee && c->path.roulette && !c->path.importance);
    assert_int_equal(c->path.mis, RTL_MIS_BALANCE);
    assert_int_equal(c->path.min_depth, 3);
    assert_int_equal(c->path.splitting, 4);
    assert_float_equal(c->path.max_val, 90, 0);
    rtl_scene_release(s);
}

static void an_unknown_renderer_param_is_refused_by_name(void **state)
{
    (void)state;
    assert_null(path_traced(", \"RendererParams\": \"NextEventEstimation Photons\""));
    assert_non_null(strstr(rtl_get_error_message(), "Scene.Cameras.Camera.RendererParams: unknown 'Photons'"));
}

static void null_key_counts_as_absent(void **state)
{
    (void)state;
    const char *objects = OBJECTS_OK ", \"LightMesh\": null";
    rtl_scene *s = rtl_scene_load(fixture_scene(CAMERA_OK, MATERIALS_OK, VERTICES_OK, objects));
    assert_non_null(s);
    assert_int_equal(rtl_scene_unsupported_count(s), 0);
    rtl_scene_release(s);
}

static void invalid_json_names_line_and_column(void **state)
{
    (void)state;
    const char *dir = fixture_dir();
    const char *text = "{\"Scene\": {\n  \"Cameras\": {,\n}}";
    assert_load_fails(fixture_write(dir, "bad.json", text, strlen(text)), "line 2, column", "invalid JSON");
}

static void missing_required_key_is_named_by_its_path(void **state)
{
    (void)state;
    const char *cam = "\"Camera\": {\"_id\": \"1\", \"Gaze\": \"0 0 -1\", \"Up\": \"0 1 0\","
                      " \"NearPlane\": \"-1 1 -1 1\", \"NearDistance\": \"1\", \"ImageResolution\": \"8 8\","
                      " \"ImageName\": \"t.png\"}";
    assert_load_fails(fixture_scene(cam, MATERIALS_OK, VERTICES_OK, OBJECTS_OK), "Scene.Cameras.Camera.Position",
                      "missing required key");
}

static void scene_without_camera_is_rejected(void **state)
{
    (void)state;
    assert_load_fails(fixture_scene("", MATERIALS_OK, VERTICES_OK, OBJECTS_OK), "Scene.Cameras.Camera",
                      "missing required key");
}

static void non_numeric_value_is_rejected(void **state)
{
    (void)state;
    const char *objects = "\"Sphere\": {\"Material\": \"1\", \"Center\": \"1\", \"Radius\": \"big\"}";
    assert_load_fails(fixture_scene(CAMERA_OK, MATERIALS_OK, VERTICES_OK, objects), "Scene.Objects.Sphere.Radius",
                      "non-numeric");
}

static void wrong_count_of_numbers_is_rejected(void **state)
{
    (void)state;
    const char *objects = "\"Plane\": {\"Material\": \"1\", \"Point\": \"1\", \"Normal\": \"0 1\"}";
    assert_load_fails(fixture_scene(CAMERA_OK, MATERIALS_OK, VERTICES_OK, objects), "Scene.Objects.Plane.Normal",
                      "expected 3 numbers, found 2");
}

static void face_vertex_index_out_of_range_is_rejected(void **state)
{
    (void)state;
    const char *objects = "\"Mesh\": [" MESH_BODY ", {\"Material\": \"1\", \"Faces\": {\"_data\": \"1 2 9\"}}]";
    assert_load_fails(fixture_scene(CAMERA_OK, MATERIALS_OK, VERTICES_OK, objects), "Scene.Objects.Mesh[1].Faces._data",
                      "vertex index 9 out of range (1..4)");
}

static void vertex_index_zero_is_out_of_range(void **state)
{
    (void)state;
    const char *objects = "\"Sphere\": {\"Material\": \"1\", \"Center\": \"0\", \"Radius\": \"1\"}";
    assert_load_fails(fixture_scene(CAMERA_OK, MATERIALS_OK, VERTICES_OK, objects), "Scene.Objects.Sphere.Center",
                      "out of range");
}

static void undefined_material_is_rejected(void **state)
{
    (void)state;
    const char *objects = "\"Triangle\": {\"Material\": \"2\", \"Indices\": \"1 2 3\"}";
    assert_load_fails(fixture_scene(CAMERA_OK, MATERIALS_OK, VERTICES_OK, objects),
                      "Scene.Objects.Triangle.Material", "material '2' is not defined");
}

static void unknown_material_type_is_rejected(void **state)
{
    (void)state;
    const char *mat = "\"Material\": {\"_id\": \"1\", \"_type\": \"glass\"}";
    assert_load_fails(fixture_scene(CAMERA_OK, mat, VERTICES_OK, OBJECTS_OK), "Scene.Materials.Material._type",
                      "unknown material type 'glass'");
}

static void zero_resolution_is_rejected(void **state)
{
    (void)state;
    char cam[1024];
    snprintf(cam, sizeof cam, "%s", CAMERA_OK);
    memcpy(strstr(cam, "\"8 8\""), "\"0 8\"", 5);
    assert_load_fails(fixture_scene(cam, MATERIALS_OK, VERTICES_OK, OBJECTS_OK),
                      "Scene.Cameras.Camera.ImageResolution", "out of range");
}

static void negative_resolution_is_rejected(void **state)
{
    (void)state;
    char cam[1024];
    snprintf(cam, sizeof cam, "%s", CAMERA_OK);
    char *p = strstr(cam, "\"8 8\"");
    memmove(p + 6, p + 5, strlen(p + 5) + 1);
    memcpy(p, "\"8 -8\"", 6);
    assert_load_fails(fixture_scene(cam, MATERIALS_OK, VERTICES_OK, OBJECTS_OK),
                      "Scene.Cameras.Camera.ImageResolution", "out of range");
}

static void nan_coordinate_is_rejected(void **state)
{
    (void)state;
    assert_load_fails(fixture_scene(CAMERA_OK, MATERIALS_OK, "\"_data\": \"0 0 nan 1 1 1 2 2 2\"", OBJECTS_OK),
                      "Scene.VertexData._data", "non-finite");
}

static void infinite_coordinate_is_rejected(void **state)
{
    (void)state;
    assert_load_fails(fixture_scene(CAMERA_OK, MATERIALS_OK, "\"_data\": \"0 0 1e999 1 1 1 2 2 2\"", OBJECTS_OK),
                      "Scene.VertexData._data", "non-finite");
}

static void incomplete_vertex_is_rejected(void **state)
{
    (void)state;
    assert_load_fails(fixture_scene(CAMERA_OK, MATERIALS_OK, "\"_data\": \"0 0 1 1\"", OBJECTS_OK),
                      "Scene.VertexData._data", "not a whole number of xyz vertices");
}

static const char ply_ascii[] = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                "end_header\n0 0 -2\n1 0 -2\n0 1 -2\n3 0 1 2\n";

static const char *ply_scene(const char *dir, const char *ply, size_t size)
{
    fixture_write(dir, "m.ply", ply, size);
    char text[4096];
    snprintf(text, sizeof text,
             "{\"Scene\": {\"Cameras\": {" CAMERA_OK "}, \"Materials\": {" MATERIALS_OK "},"
             " \"VertexData\": {\"_data\": \"0 0 0\"},"
             " \"Objects\": {\"Mesh\": {\"Material\": \"1\", \"_shadingMode\": \"smooth\","
             " \"Faces\": {\"_plyFile\": \"m.ply\"}}}}}");
    return fixture_write(dir, "scene.json", text, strlen(text));
}

static void ply_mesh_is_read_relative_to_the_scene(void **state)
{
    (void)state;
    rtl_scene *s = rtl_scene_load(ply_scene(fixture_dir(), ply_ascii, strlen(ply_ascii)));
    assert_non_null(s);
    assert_int_equal(rtl_scene_primitive_count(s), 1);
    rtl_scene_release(s);
}

static void missing_ply_file_is_reported(void **state)
{
    (void)state;
    const char *dir = fixture_dir();
    const char *path = ply_scene(dir, ply_ascii, strlen(ply_ascii));
    char ply[600];
    snprintf(ply, sizeof ply, "%s/m.ply", dir);
    unlink(ply);
    assert_load_fails_with(RTL_ERROR_IO, path, "Scene.Objects.Mesh.Faces._plyFile", "cannot open");
}

static void truncated_ply_file_is_reported(void **state)
{
    (void)state;
    const char *path = ply_scene(fixture_dir(), ply_ascii, strlen(ply_ascii) - 8);
    assert_load_fails(path, "Scene.Objects.Mesh.Faces._plyFile", "m.ply");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(valid_scene_loads_every_primitive_kind),
        cmocka_unit_test(arrays_and_single_objects_are_both_accepted),
        cmocka_unit_test(look_at_camera_is_accepted),
        cmocka_unit_test(unsupported_key_is_listed_once_per_key_not_a_load_error),
        cmocka_unit_test(key_whose_value_cannot_change_the_image_is_accepted),
        cmocka_unit_test(misspelt_key_is_unsupported_by_name),
        cmocka_unit_test(renderer_params_switch_on_the_estimators_they_name),
        cmocka_unit_test(an_unknown_renderer_param_is_refused_by_name),
        cmocka_unit_test(null_key_counts_as_absent),
        cmocka_unit_test(invalid_json_names_line_and_column),
        cmocka_unit_test(missing_required_key_is_named_by_its_path),
        cmocka_unit_test(scene_without_camera_is_rejected),
        cmocka_unit_test(non_numeric_value_is_rejected),
        cmocka_unit_test(wrong_count_of_numbers_is_rejected),
        cmocka_unit_test(face_vertex_index_out_of_range_is_rejected),
        cmocka_unit_test(vertex_index_zero_is_out_of_range),
        cmocka_unit_test(undefined_material_is_rejected),
        cmocka_unit_test(unknown_material_type_is_rejected),
        cmocka_unit_test(zero_resolution_is_rejected),
        cmocka_unit_test(negative_resolution_is_rejected),
        cmocka_unit_test(nan_coordinate_is_rejected),
        cmocka_unit_test(infinite_coordinate_is_rejected),
        cmocka_unit_test(incomplete_vertex_is_rejected),
        cmocka_unit_test(ply_mesh_is_read_relative_to_the_scene),
        cmocka_unit_test(missing_ply_file_is_reported),
        cmocka_unit_test(truncated_ply_file_is_reported),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
