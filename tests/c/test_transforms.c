/* Transformations and instances: the matrices, the order a list applies
 * in, what MeshInstance and _resetTransform mean, the one-line error for
 * each malformed case, and how rtl_geometry_build lays the result out. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>

#include "fixtures.h"
#include "math/mat4.h"
#include "rtlab.h"
#include "scene/scene.h"

static void assert_vec_near(rtl_vec3 a, rtl_vec3 b, float tol)
{
    if (!(fabsf(a.x - b.x) <= tol && fabsf(a.y - b.y) <= tol && fabsf(a.z - b.z) <= tol))
        fail_msg("(%g %g %g) is not (%g %g %g)", a.x, a.y, a.z, b.x, b.y, b.z);
}

/* ---- matrices ---------------------------------------------------------- */

static void rotation_turns_counter_clockwise_about_its_axis(void **state)
{
    (void)state;
    rtl_mat4 r = rtl_mat4_rotate(90, 0, 0, 1);
    assert_vec_near(rtl_mat4_dir(&r, v3(1, 0, 0)), v3(0, 1, 0), 0);
    r = rtl_mat4_rotate(30, 0, 0, 2); /* the axis need not be unit */
    assert_vec_near(rtl_mat4_dir(&r, v3(1, 0, 0)), v3(cosf(0.5235988f), sinf(0.5235988f), 0), 1e-6f);
}

static void quarter_turns_are_exact(void **state)
{
    (void)state;
    rtl_mat4 r = rtl_mat4_rotate(-90, 1, 0, 0);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            assert_true(r.m[i][j] == 0.0 || fabs(r.m[i][j]) == 1.0);
}

static void inverse_undoes_an_affine_matrix(void **state)
{
    (void)state;
    rtl_mat4 t = rtl_mat4_translate(1, -2, 3), s = rtl_mat4_scale(2, 0.5, -4), r = rtl_mat4_rotate(33, 1, 2, 3);
    rtl_mat4 m = rtl_mat4_mul(&t, &r), inv;
    m = rtl_mat4_mul(&m, &s);
    assert_true(rtl_mat4_invert(&m, &inv));
    rtl_mat4 id = rtl_mat4_mul(&m, &inv);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            assert_true(fabs(id.m[i][j] - (i == j)) < 1e-12);
}

static void singular_matrix_has_no_inverse(void **state)
{
    (void)state;
    rtl_mat4 s = rtl_mat4_scale(1, 0, 1), inv;
    assert_false(rtl_mat4_invert(&s, &inv));
}

static void similarity_is_recognised_and_shear_is_not(void **state)
{
    (void)state;
    rtl_mat4 r = rtl_mat4_rotate(37, 1, 1, 0), s = rtl_mat4_scale(3, 3, 3), n = rtl_mat4_scale(3, 1, 3);
    rtl_mat4 rs = rtl_mat4_mul(&r, &s), rn = rtl_mat4_mul(&r, &n);
    assert_true(fabs(rtl_mat4_similarity_scale(&rs) - 3.0) < 1e-12);
    assert_true(rtl_mat4_similarity_scale(&rn) == 0.0);
}

/* ---- the format ------------------------------------------------------- */

#define XF_ALL                                                                                                         \
    "\"Translation\": [{\"_id\": \"1\", \"_data\": \"1 0 0\"}, {\"_id\": \"2\", \"_data\": \"0 0 -3\"}],"              \
    " \"Scaling\": {\"_id\": \"1\", \"_data\": \"2 2 2\"}, \"Rotation\": {\"_id\": \"1\", \"_data\": \"90 0 0 1\"},"     \
    " \"Composite\": {\"_id\": \"1\", \"_data\": \"1 0 0 0  0 1 0 5  0 0 1 0  0 0 0 1\"}"

/* A scene with the transformations xf, the objects `objects`, and the
 * fixture's camera, light, material and vertices. */
static const char *scene_with(const char *xf, const char *objects)
{
    static char text[16384];
    snprintf(text, sizeof text,
             "{\"Scene\": {\"Cameras\": {" CAMERA_OK "}, \"Lights\": {" LIGHTS_OK "}, \"Materials\": {" MATERIALS_OK
             ", {\"_id\": \"2\"}]}, \"Transformations\": {%s}, \"VertexData\": {" VERTICES_OK "},"
             " \"Objects\": {%s}}}",
             xf, objects);
    /* MATERIALS_OK is one object; make the collection an array of two. */
    char *m = strstr(text, "\"Material\": {");
    memmove(m + 13, m + 12, strlen(m + 12) + 1);
    m[12] = '[';
    return fixture_write(fixture_dir(), "scene.json", text, strlen(text));
}

static struct rtl_scene *load(const char *xf, const char *objects)
{
    struct rtl_scene *s = rtl_scene_load(scene_with(xf, objects));
    if (!s)
        fail_msg("load failed: %s", rtl_get_error_message());
    return s;
}

static void assert_fails(const char *xf, const char *objects, const char *where, const char *what)
{
    const char *path = scene_with(xf, objects);
    rtl_scene *s = rtl_scene_load(path);
    const char *msg = rtl_get_error_message();
    if (s || !strstr(msg, path) || !strstr(msg, where) || !strstr(msg, what) || strchr(msg, '\n'))
        fail_msg("expected an error naming '%s' and '%s', got: %s", where, what, s ? "(loaded)" : msg);
    assert_int_equal(rtl_get_error(), RTL_ERROR_INVALID_SCENE);
}

static rtl_vec3 moved(const struct rtl_scene *s, uint32_t o, rtl_vec3 p)
{
    rtl_mat4 m = rtl_scene_object_matrix(s, o, 0);
    return rtl_mat4_point(&m, p);
}

static void list_applies_the_first_named_first(void **state)
{
    (void)state;
    /* "t1 r1": translate to (1,0,0), then rotate a quarter turn: (0,1,0). */
    struct rtl_scene *s = load(XF_ALL, "\"Sphere\": [{\"Material\": \"1\", \"Center\": \"4\", \"Radius\": \"1\","
                                       " \"Transformations\": \"t1 r1\"}, {\"Material\": \"1\", \"Center\": \"4\","
                                       " \"Radius\": \"1\", \"Transformations\": \"r1 t1\"}]");
    assert_vec_near(moved(s, 0, v3(0, 0, 0)), v3(0, 1, 0), 0);
    assert_vec_near(moved(s, 1, v3(0, 0, 0)), v3(1, 0, 0), 0);
    rtl_scene_release(s);
}

static void composite_is_a_row_major_matrix(void **state)
{
    (void)state;
    struct rtl_scene *s = load(XF_ALL, "\"Mesh\": {\"Material\": \"1\", \"Transformations\": \"c1 s1\","
                                       " \"Faces\": {\"_data\": \"1 2 3\"}}");
    assert_vec_near(moved(s, 0, v3(1, 1, 1)), v3(2, 12, 2), 0);
    rtl_scene_release(s);
}

static void camera_and_light_are_moved_by_their_transformations(void **state)
{
    (void)state;
    const char *cam = "\"Camera\": {\"_id\": \"1\", \"Position\": \"0 0 0\", \"Gaze\": \"0 0 -1\", \"Up\": \"0 1 0\","
                      " \"NearPlane\": \"-1 1 -1 1\", \"NearDistance\": \"1\", \"ImageResolution\": \"8 8\","
                      " \"ImageName\": \"t.png\", \"Transformations\": \"r1 t1\"}";
    const char *lights = "\"PointLight\": {\"Position\": \"0 0 0\", \"Intensity\": \"1 1 1\", \"Transformations\": \"t2\"}";
    char text[4096];
    snprintf(text, sizeof text,
             "{\"Scene\": {\"Cameras\": {%s}, \"Lights\": {%s}, \"Materials\": {" MATERIALS_OK "},"
             " \"Transformations\": {" XF_ALL "}, \"VertexData\": {" VERTICES_OK "}, \"Objects\": {" OBJECTS_OK "}}}",
             cam, lights);
    struct rtl_scene *s = rtl_scene_load(fixture_write(fixture_dir(), "scene.json", text, strlen(text)));
    assert_non_null(s);
    assert_vec_near(s->cameras[0].e, v3(1, 0, 0), 0);
    assert_vec_near(s->cameras[0].w, v3(0, 0, 1), 0);  /* the gaze (0 0 -1) turned about z: unchanged */
    assert_vec_near(s->cameras[0].u, v3(0, 1, 0), 0);  /* right, turned a quarter: up */
    assert_vec_near(s->lights[0].position, v3(0, 0, -3), 0);
    rtl_scene_release(s);
}

#define BASE_MESH "{\"_id\": \"7\", \"Material\": \"2\", \"Transformations\": \"t1\", \"Faces\": {\"_data\": \"1 2 3\"}}"

static void instance_applies_its_transform_after_its_base(void **state)
{
    (void)state;
    struct rtl_scene *s = load(XF_ALL, "\"Mesh\": " BASE_MESH ", \"MeshInstance\": [{\"_baseMeshId\": \"7\","
                                       " \"Transformations\": \"s1\"}, {\"_id\": \"9\", \"_baseMeshId\": \"7\","
                                       " \"_resetTransform\": \"true\", \"Transformations\": \"s1\"}]");
    assert_vec_near(moved(s, 1, v3(0, 0, 0)), v3(2, 0, 0), 0); /* t1, then s1 */
    assert_vec_near(moved(s, 2, v3(1, 0, 0)), v3(2, 0, 0), 0); /* s1 alone */
    assert_int_equal(s->objects[1].material, 1);                /* the base's */
    assert_int_equal(rtl_scene_primitive_count(s), 3);
    rtl_scene_release(s);
}

static void instance_of_an_instance_follows_the_chain(void **state)
{
    (void)state;
    struct rtl_scene *s = load(XF_ALL, "\"Mesh\": " BASE_MESH ", \"MeshInstance\": [{\"_baseMeshId\": \"8\","
                                       " \"Material\": \"1\", \"Transformations\": \"t2\"}, {\"_id\": \"8\","
                                       " \"_baseMeshId\": \"7\", \"Transformations\": \"s1\"}]");
    assert_vec_near(moved(s, 1, v3(0, 0, 0)), v3(2, 0, -3), 0); /* t1, s1, then t2 */
    assert_int_equal(s->objects[1].material, 0);
    assert_int_equal(s->objects[1].shape, s->objects[0].shape);
    rtl_scene_release(s);
}

static void undefined_transformation_is_named(void **state)
{
    (void)state;
    assert_fails(XF_ALL, "\"Mesh\": {\"Material\": \"1\", \"Transformations\": \"t1 t9\", \"Faces\": {\"_data\": \"1 2 3\"}}",
                 "Scene.Objects.Mesh.Transformations", "'t9' is not defined");
}

static void malformed_transformation_name_is_rejected(void **state)
{
    (void)state;
    assert_fails(XF_ALL, "\"Sphere\": {\"Material\": \"1\", \"Center\": \"1\", \"Radius\": \"1\", \"Transformations\": \"x1\"}",
                 "Scene.Objects.Sphere.Transformations", "'x1' is not a transformation");
}

static void malformed_numbers_are_rejected(void **state)
{
    (void)state;
    assert_fails("\"Rotation\": {\"_id\": \"1\", \"_data\": \"90 0 1\"}", OBJECTS_OK,
                 "Scene.Transformations.Rotation._data", "expected 4 numbers, found 3");
    assert_fails("\"Translation\": {\"_id\": \"1\", \"_data\": \"1 x 0\"}", OBJECTS_OK,
                 "Scene.Transformations.Translation._data", "non-numeric");
}

static void zero_scale_is_a_singular_matrix(void **state)
{
    (void)state;
    assert_fails("\"Scaling\": [{\"_id\": \"1\", \"_data\": \"1 1 1\"}, {\"_id\": \"2\", \"_data\": \"1 0 1\"}]",
                 OBJECTS_OK, "Scene.Transformations.Scaling[1]._data", "singular");
}

static void projective_composite_is_rejected(void **state)
{
    (void)state;
    assert_fails("\"Composite\": {\"_id\": \"1\", \"_data\": \"1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1\"}", OBJECTS_OK,
                 "Scene.Transformations.Composite._data", "last row must be 0 0 0 1");
}

static void zero_rotation_axis_is_rejected(void **state)
{
    (void)state;
    assert_fails("\"Rotation\": {\"_id\": \"1\", \"_data\": \"45 0 0 0\"}", OBJECTS_OK,
                 "Scene.Transformations.Rotation._data", "axis is zero");
}

static void instance_of_a_missing_mesh_is_rejected(void **state)
{
    (void)state;
    assert_fails(XF_ALL, "\"Mesh\": " BASE_MESH ", \"MeshInstance\": {\"_baseMeshId\": \"6\"}",
                 "Scene.Objects.MeshInstance._baseMeshId", "no Mesh or MeshInstance has _id '6'");
}

static void cycle_of_instances_is_rejected(void **state)
{
    (void)state;
    assert_fails(XF_ALL, "\"Mesh\": " BASE_MESH ", \"MeshInstance\": [{\"_id\": \"1\", \"_baseMeshId\": \"2\"},"
                         " {\"_id\": \"2\", \"_baseMeshId\": \"1\"}]",
                 "Scene.Objects.MeshInstance[0]._baseMeshId", "cycle");
}

static void reset_must_be_true_or_false(void **state)
{
    (void)state;
    assert_fails(XF_ALL, "\"Mesh\": " BASE_MESH ", \"MeshInstance\": {\"_baseMeshId\": \"7\", \"_resetTransform\": \"yes\"}",
                 "Scene.Objects.MeshInstance._resetTransform", "expected \"true\" or \"false\"");
}

/* ---- the layout -------------------------------------------------------- */

static rtl_geometry *lay_out(const struct rtl_scene *s, int flatten, unsigned bugs)
{
    const rtl_geometry_options opt = {flatten, bugs};
    rtl_geometry *g = rtl_geometry_build(s, &opt);
    assert_non_null(g);
    return g;
}

static void object_without_transformations_pays_nothing(void **state)
{
    (void)state;
    struct rtl_scene *s = load(XF_ALL, OBJECTS_OK ", \"Sphere\": {\"Material\": \"1\", \"Center\": \"4\", \"Radius\": \"1\"}");
    rtl_geometry *g = lay_out(s, 0, 0);
    assert_int_equal(g->nxforms, 0);
    assert_int_equal(g->nvertices, s->nvertices); /* the file's vertices, no copies */
    assert_int_equal(g->instances[0].xform, -1);
    assert_int_equal(g->sphere_xform[0], -1);
    rtl_geometry_free(g);
    rtl_scene_release(s);
}

static void transformed_mesh_that_nothing_instances_is_baked(void **state)
{
    (void)state;
    struct rtl_scene *s = load(XF_ALL, "\"Mesh\": " BASE_MESH);
    rtl_geometry *g = lay_out(s, 0, 0);
    assert_int_equal(g->nxforms, 0);
    assert_vec_near(g->vertices[g->tri_info[0].vi[0]], v3(0, -1, -2), 0); /* (-1 -1 -2) by t1 */
    rtl_geometry_free(g);
    rtl_scene_release(s);
}

static void instanced_mesh_is_stored_once_and_flatten_bakes_every_instance(void **state)
{
    (void)state;
    struct rtl_scene *s = load(XF_ALL, "\"Mesh\": " BASE_MESH ", \"MeshInstance\": [{\"_baseMeshId\": \"7\","
                                       " \"Transformations\": \"s1\"}, {\"_baseMeshId\": \"7\", \"Transformations\": \"r1\"}]");
    rtl_geometry *shared = lay_out(s, 0, 0), *flat = lay_out(s, 1, 0);
    assert_int_equal(shared->ntris, 3);
    assert_int_equal(shared->nstored, 1);
    assert_int_equal(shared->nxforms, 3);
    assert_int_equal(flat->nstored, 3);
    assert_int_equal(flat->nxforms, 0);
    assert_int_equal(flat->ntris, shared->ntris);
    rtl_geometry_free(shared);
    rtl_geometry_free(flat);
    rtl_scene_release(s);
}

static void sphere_under_a_similarity_stays_a_sphere(void **state)
{
    (void)state;
    struct rtl_scene *s = load("\"Scaling\": [{\"_id\": \"1\", \"_data\": \"2 2 2\"}, {\"_id\": \"2\", \"_data\": \"2 1 1\"}],"
                               " \"Rotation\": {\"_id\": \"1\", \"_data\": \"30 1 1 1\"}",
                               "\"Sphere\": [{\"Material\": \"1\", \"Center\": \"4\", \"Radius\": \"1\","
                               " \"Transformations\": \"s1 r1\"}, {\"Material\": \"1\", \"Center\": \"4\","
                               " \"Radius\": \"1\", \"Transformations\": \"s2\"}]");
    rtl_geometry *g = lay_out(s, 0, 0);
    assert_int_equal(g->sphere_xform[0], -1);
    assert_float_equal(g->spheres[0].r, 2.0f, 1e-6f);
    assert_true(g->sphere_xform[1] >= 0); /* an ellipsoid */
    rtl_geometry_free(g);
    rtl_scene_release(s);
}

static void mirroring_transform_keeps_the_front_where_m_inverse_transpose_puts_it(void **state)
{
    (void)state;
    /* The triangle 1 2 3 faces +z (counter-clockwise seen from +z); mirrored
     * in z by a baked transform, its front must face -z. */
    struct rtl_scene *s = load("\"Scaling\": {\"_id\": \"1\", \"_data\": \"1 1 -1\"}",
                               "\"Mesh\": {\"Material\": \"1\", \"Transformations\": \"s1\", \"Faces\": {\"_data\": \"1 2 3\"}}");
    rtl_geometry *g = lay_out(s, 0, 0);
    assert_true(rtl_tri_normal(&g->tris[0]).z < 0);
    rtl_geometry_free(g);
    rtl_scene_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rotation_turns_counter_clockwise_about_its_axis),
        cmocka_unit_test(quarter_turns_are_exact),
        cmocka_unit_test(inverse_undoes_an_affine_matrix),
        cmocka_unit_test(singular_matrix_has_no_inverse),
        cmocka_unit_test(similarity_is_recognised_and_shear_is_not),
        cmocka_unit_test(list_applies_the_first_named_first),
        cmocka_unit_test(composite_is_a_row_major_matrix),
        cmocka_unit_test(camera_and_light_are_moved_by_their_transformations),
        cmocka_unit_test(instance_applies_its_transform_after_its_base),
        cmocka_unit_test(instance_of_an_instance_follows_the_chain),
        cmocka_unit_test(undefined_transformation_is_named),
        cmocka_unit_test(malformed_transformation_name_is_rejected),
        cmocka_unit_test(malformed_numbers_are_rejected),
        cmocka_unit_test(zero_scale_is_a_singular_matrix),
        cmocka_unit_test(projective_composite_is_rejected),
        cmocka_unit_test(zero_rotation_axis_is_rejected),
        cmocka_unit_test(instance_of_a_missing_mesh_is_rejected),
        cmocka_unit_test(cycle_of_instances_is_rejected),
        cmocka_unit_test(reset_must_be_true_or_false),
        cmocka_unit_test(object_without_transformations_pays_nothing),
        cmocka_unit_test(transformed_mesh_that_nothing_instances_is_baked),
        cmocka_unit_test(instanced_mesh_is_stored_once_and_flatten_bakes_every_instance),
        cmocka_unit_test(sphere_under_a_similarity_stays_a_sphere),
        cmocka_unit_test(mirroring_transform_keeps_the_front_where_m_inverse_transpose_puts_it),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
