/* Ray-primitive intersection: the routines every accelerator calls. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>

#include "geometry/plane.h"
#include "geometry/sphere.h"
#include "geometry/triangle.h"

static const rtl_sphere_geom unit_sphere = {{0, 0, -5}, 1};

static void sphere_hit_from_outside_returns_near_root(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, 0}, {0, 0, -1}};
    float t;
    assert_true(rtl_sphere_intersect(&unit_sphere, &r, 0, INFINITY, &t));
    assert_float_equal(t, 4.0f, 1e-5f);
}

static void sphere_hit_from_inside_returns_far_root(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, -5}, {0, 0, -1}};
    float t;
    assert_true(rtl_sphere_intersect(&unit_sphere, &r, 0, INFINITY, &t));
    assert_float_equal(t, 1.0f, 1e-5f);
}

static void sphere_missed_by_ray_passing_beside(void **state)
{
    (void)state;
    rtl_ray r = {{0, 1.5f, 0}, {0, 0, -1}};
    float t;
    assert_false(rtl_sphere_intersect(&unit_sphere, &r, 0, INFINITY, &t));
}

static void sphere_behind_origin_is_not_hit(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, 0}, {0, 0, 1}};
    float t;
    assert_false(rtl_sphere_intersect(&unit_sphere, &r, 0, INFINITY, &t));
}

static void sphere_beyond_tmax_is_not_hit(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, 0}, {0, 0, -1}};
    float t;
    assert_false(rtl_sphere_intersect(&unit_sphere, &r, 0, 3.9f, &t));
}

static void sphere_hit_with_unnormalised_direction_scales_t(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, 0}, {0, 0, -2}};
    float t;
    assert_true(rtl_sphere_intersect(&unit_sphere, &r, 0, INFINITY, &t));
    assert_float_equal(t, 2.0f, 1e-5f);
}

static rtl_tri_geom unit_tri(void) { return rtl_tri_geom_make(v3(0, 0, -1), v3(1, 0, -1), v3(0, 1, -1)); }

static void triangle_hit_reports_t_and_barycentrics(void **state)
{
    (void)state;
    rtl_tri_geom g = unit_tri();
    rtl_ray r = {{0.25f, 0.5f, 0}, {0, 0, -1}};
    float t, u, v;
    assert_true(rtl_tri_intersect(&g, &r, 0, INFINITY, 0, 0, &t, &u, &v));
    assert_float_equal(t, 1.0f, 1e-6f);
    assert_float_equal(u, 0.25f, 1e-6f);
    assert_float_equal(v, 0.5f, 1e-6f);
}

static void triangle_missed_outside_its_edges(void **state)
{
    (void)state;
    rtl_tri_geom g = unit_tri();
    rtl_ray r = {{0.75f, 0.75f, 0}, {0, 0, -1}};
    float t, u, v;
    assert_false(rtl_tri_intersect(&g, &r, 0, INFINITY, 0, 0, &t, &u, &v));
}

static void triangle_epsilon_widens_edges(void **state)
{
    (void)state;
    rtl_tri_geom g = unit_tri();
    rtl_ray r = {{-1e-4f, 0.5f, 0}, {0, 0, -1}};
    float t, u, v;
    assert_false(rtl_tri_intersect(&g, &r, 0, INFINITY, 0, 0, &t, &u, &v));
    assert_true(rtl_tri_intersect(&g, &r, 0, INFINITY, 1e-3f, 0, &t, &u, &v));
}

static void triangle_is_hit_from_its_back(void **state)
{
    (void)state;
    rtl_tri_geom g = unit_tri();
    rtl_ray r = {{0.25f, 0.25f, -2}, {0, 0, 1}};
    float t, u, v;
    assert_true(rtl_tri_intersect(&g, &r, 0, INFINITY, 0, 0, &t, &u, &v));
    assert_float_equal(t, 1.0f, 1e-6f);
}

static void culling_drops_a_triangle_seen_from_its_back(void **state)
{
    (void)state;
    rtl_tri_geom g = unit_tri();
    rtl_ray back = {{0.25f, 0.25f, -2}, {0, 0, 1}}, front = {{0.25f, 0.25f, 0}, {0, 0, -1}};
    float t, u, v;
    assert_false(rtl_tri_intersect(&g, &back, 0, INFINITY, 0, 1, &t, &u, &v));
    assert_true(rtl_tri_intersect(&g, &front, 0, INFINITY, 0, 1, &t, &u, &v));
}

static void triangle_parallel_ray_misses(void **state)
{
    (void)state;
    rtl_tri_geom g = unit_tri();
    rtl_ray r = {{0.25f, 0.25f, -1}, {1, 0, 0}};
    float t, u, v;
    assert_false(rtl_tri_intersect(&g, &r, 0, INFINITY, 0, 0, &t, &u, &v));
}

static void degenerate_triangle_never_hits(void **state)
{
    (void)state;
    rtl_tri_geom g = rtl_tri_geom_make(v3(0, 0, -1), v3(1, 0, -1), v3(2, 0, -1));
    rtl_ray r = {{0.5f, 0, 0}, {0, 0, -1}};
    float t, u, v;
    assert_false(rtl_tri_intersect(&g, &r, 0, INFINITY, 1e-6f, 0, &t, &u, &v));
}

static void triangle_normal_follows_winding(void **state)
{
    (void)state;
    rtl_tri_geom g = unit_tri();
    rtl_vec3 n = rtl_tri_normal(&g);
    assert_float_equal(n.z, 1.0f, 1e-6f);
}

static const rtl_plane_geom floor_plane = {{0, -1, 0}, {0, 1, 0}};

static void plane_hit_from_above(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, 0}, {0, -1, -1}};
    float t;
    assert_true(rtl_plane_intersect(&floor_plane, &r, 0, INFINITY, &t));
    assert_float_equal(t, 1.0f, 1e-6f);
}

static void plane_parallel_ray_misses(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, 0}, {0, 0, -1}};
    float t;
    assert_false(rtl_plane_intersect(&floor_plane, &r, 0, INFINITY, &t));
}

static void plane_behind_origin_is_not_hit(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, 0}, {0, 1, 0}};
    float t;
    assert_false(rtl_plane_intersect(&floor_plane, &r, 0, INFINITY, &t));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sphere_hit_from_outside_returns_near_root),
        cmocka_unit_test(sphere_hit_from_inside_returns_far_root),
        cmocka_unit_test(sphere_missed_by_ray_passing_beside),
        cmocka_unit_test(sphere_behind_origin_is_not_hit),
        cmocka_unit_test(sphere_beyond_tmax_is_not_hit),
        cmocka_unit_test(sphere_hit_with_unnormalised_direction_scales_t),
        cmocka_unit_test(triangle_hit_reports_t_and_barycentrics),
        cmocka_unit_test(triangle_missed_outside_its_edges),
        cmocka_unit_test(triangle_epsilon_widens_edges),
        cmocka_unit_test(triangle_is_hit_from_its_back),
        cmocka_unit_test(culling_drops_a_triangle_seen_from_its_back),
        cmocka_unit_test(triangle_parallel_ray_misses),
        cmocka_unit_test(degenerate_triangle_never_hits),
        cmocka_unit_test(triangle_normal_follows_winding),
        cmocka_unit_test(plane_hit_from_above),
        cmocka_unit_test(plane_parallel_ray_misses),
        cmocka_unit_test(plane_behind_origin_is_not_hit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
