/* Ray-primitive intersection: the routines every accelerator calls. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>

#include "geometry/plane.h"
#include "geometry/sphere.h"
#include "geometry/clip.h"
#include "geometry/triangle.h"

#include <stdint.h>

static const rtl_sphere_geom unit_sphere = {{0, 0, -5}, 1};

static void sphere_hit_from_outside_returns_near_root(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, 0}, {0, 0, -1}, 0};
    float t;
    assert_true(rtl_sphere_intersect(&unit_sphere, &r, 0, INFINITY, &t));
    assert_float_equal(t, 4.0f, 1e-5f);
}

static void sphere_hit_from_inside_returns_far_root(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, -5}, {0, 0, -1}, 0};
    float t;
    assert_true(rtl_sphere_intersect(&unit_sphere, &r, 0, INFINITY, &t));
    assert_float_equal(t, 1.0f, 1e-5f);
}

static void sphere_missed_by_ray_passing_beside(void **state)
{
    (void)state;
    rtl_ray r = {{0, 1.5f, 0}, {0, 0, -1}, 0};
    float t;
    assert_false(rtl_sphere_intersect(&unit_sphere, &r, 0, INFINITY, &t));
}

static void sphere_behind_origin_is_not_hit(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, 0}, {0, 0, 1}, 0};
    float t;
    assert_false(rtl_sphere_intersect(&unit_sphere, &r, 0, INFINITY, &t));
}

static void sphere_beyond_tmax_is_not_hit(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, 0}, {0, 0, -1}, 0};
    float t;
    assert_false(rtl_sphere_intersect(&unit_sphere, &r, 0, 3.9f, &t));
}

static void sphere_hit_with_unnormalised_direction_scales_t(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, 0}, {0, 0, -2}, 0};
    float t;
    assert_true(rtl_sphere_intersect(&unit_sphere, &r, 0, INFINITY, &t));
    assert_float_equal(t, 2.0f, 1e-5f);
}

static rtl_tri_geom unit_tri(void) { return rtl_tri_geom_make(v3(0, 0, -1), v3(1, 0, -1), v3(0, 1, -1)); }

static void triangle_hit_reports_t_and_barycentrics(void **state)
{
    (void)state;
    rtl_tri_geom g = unit_tri();
    rtl_ray r = {{0.25f, 0.5f, 0}, {0, 0, -1}, 0};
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
    rtl_ray r = {{0.75f, 0.75f, 0}, {0, 0, -1}, 0};
    float t, u, v;
    assert_false(rtl_tri_intersect(&g, &r, 0, INFINITY, 0, 0, &t, &u, &v));
}

static void triangle_epsilon_widens_edges(void **state)
{
    (void)state;
    rtl_tri_geom g = unit_tri();
    rtl_ray r = {{-1e-4f, 0.5f, 0}, {0, 0, -1}, 0};
    float t, u, v;
    assert_false(rtl_tri_intersect(&g, &r, 0, INFINITY, 0, 0, &t, &u, &v));
    assert_true(rtl_tri_intersect(&g, &r, 0, INFINITY, 1e-3f, 0, &t, &u, &v));
}

static void triangle_is_hit_from_its_back(void **state)
{
    (void)state;
    rtl_tri_geom g = unit_tri();
    rtl_ray r = {{0.25f, 0.25f, -2}, {0, 0, 1}, 0};
    float t, u, v;
    assert_true(rtl_tri_intersect(&g, &r, 0, INFINITY, 0, 0, &t, &u, &v));
    assert_float_equal(t, 1.0f, 1e-6f);
}

static void culling_drops_a_triangle_seen_from_its_back(void **state)
{
    (void)state;
    rtl_tri_geom g = unit_tri();
    rtl_ray back = {{0.25f, 0.25f, -2}, {0, 0, 1}, 0}, front = {{0.25f, 0.25f, 0}, {0, 0, -1}, 0};
    float t, u, v;
    assert_false(rtl_tri_intersect(&g, &back, 0, INFINITY, 0, 1, &t, &u, &v));
    assert_true(rtl_tri_intersect(&g, &front, 0, INFINITY, 0, 1, &t, &u, &v));
}

static void triangle_parallel_ray_misses(void **state)
{
    (void)state;
    rtl_tri_geom g = unit_tri();
    rtl_ray r = {{0.25f, 0.25f, -1}, {1, 0, 0}, 0};
    float t, u, v;
    assert_false(rtl_tri_intersect(&g, &r, 0, INFINITY, 0, 0, &t, &u, &v));
}

static void degenerate_triangle_never_hits(void **state)
{
    (void)state;
    rtl_tri_geom g = rtl_tri_geom_make(v3(0, 0, -1), v3(1, 0, -1), v3(2, 0, -1));
    rtl_ray r = {{0.5f, 0, 0}, {0, 0, -1}, 0};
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

/* ---- the watertight test ---- */

static int watertight(rtl_vec3 a, rtl_vec3 b, rtl_vec3 c, const rtl_ray *r, int cull, float *t, float *u, float *v)
{
    rtl_tri_shear sh = rtl_tri_shear_make(r);
    return rtl_tri_intersect_watertight(a, b, c, r, &sh, 0, INFINITY, cull, t, u, v);
}

static const rtl_vec3 ua = {0, 0, -1}, ub = {1, 0, -1}, uc = {0, 1, -1};

static void watertight_hit_reports_t_and_barycentrics(void **state)
{
    (void)state;
    rtl_ray r = {{0.25f, 0.5f, 0}, {0, 0, -1}, 0};
    float t, u, v;
    assert_true(watertight(ua, ub, uc, &r, 0, &t, &u, &v));
    assert_float_equal(t, 1.0f, 1e-6f);
    assert_float_equal(u, 0.25f, 1e-6f);
    assert_float_equal(v, 0.5f, 1e-6f);
}

static void watertight_missed_outside_its_edges_whatever_the_epsilon(void **state)
{
    (void)state;
    rtl_ray outside = {{0.75f, 0.75f, 0}, {0, 0, -1}, 0}, just_outside = {{-1e-4f, 0.5f, 0}, {0, 0, -1}, 0};
    float t, u, v;
    assert_false(watertight(ua, ub, uc, &outside, 0, &t, &u, &v));
    assert_false(watertight(ua, ub, uc, &just_outside, 0, &t, &u, &v));
}

static void watertight_hits_any_ray_direction_axis(void **state)
{
    (void)state;
    /* The largest direction component on each axis and of each sign picks
     * a different shear; each must find the same triangle. */
    rtl_vec3 a = v3(1, 0, 0), b = v3(0, 1, 0), c = v3(0, 0, 1), centre = v3(1 / 3.0f, 1 / 3.0f, 1 / 3.0f);
    rtl_vec3 dirs[] = {{1, 0.2f, 0.1f}, {0.2f, 1, 0.1f}, {0.1f, 0.2f, 1}};
    for (int i = 0; i < 3; i++)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            rtl_vec3 d = v3_scale(dirs[i], (float)sgn);
            rtl_ray r = {v3_madd(centre, d, -2.0f), d, 0};
            float t, u, v;
            assert_true(watertight(a, b, c, &r, 0, &t, &u, &v));
            assert_float_equal(t, 2.0f, 1e-5f);
            assert_float_equal(u, 1 / 3.0f, 1e-5f);
            assert_float_equal(v, 1 / 3.0f, 1e-5f);
        }
}

static void watertight_culling_drops_only_the_back(void **state)
{
    (void)state;
    rtl_ray back = {{0.25f, 0.25f, -2}, {0, 0, 1}, 0}, front = {{0.25f, 0.25f, 0}, {0, 0, -1}, 0};
    float t, u, v;
    assert_true(watertight(ua, ub, uc, &back, 0, &t, &u, &v));
    assert_false(watertight(ua, ub, uc, &back, 1, &t, &u, &v));
    assert_true(watertight(ua, ub, uc, &front, 1, &t, &u, &v));
}

static void watertight_degenerate_triangle_never_hits(void **state)
{
    (void)state;
    rtl_ray r = {{0.5f, 0, 0}, {0, 0, -1}, 0};
    float t, u, v;
    assert_false(watertight(v3(0, 0, -1), v3(1, 0, -1), v3(2, 0, -1), &r, 0, &t, &u, &v));
    assert_false(watertight(ua, ua, ua, &r, 0, &t, &u, &v));
}

static uint64_t rng = 7;
static float frand(float lo, float hi)
{
    rng = rng * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * (float)((rng >> 40) / 16777216.0);
}
static rtl_vec3 vrand(void) { return v3(frand(-1, 1), frand(-1, 1), frand(-5, -3)); }

/* Rays aimed at random points of the edge a-c that two random triangles
 * (a, b, c) and (a, c, d) share, seen from the side both face: how many
 * slip between them. A ray through an edge of a closed surface must not. */
static int shared_edge_leaks(int use_watertight, float eps, int n)
{
    int leaks = 0;
    rng = 7;
    for (int i = 0; i < n;) {
        rtl_vec3 a = vrand(), b = vrand(), c = vrand(), d = vrand();
        rtl_vec3 p = v3_madd(a, v3_sub(c, a), frand(0, 1));
        rtl_ray r = {v3(frand(-2, 2), frand(-2, 2), frand(0, 3)), {0, 0, 0}, 0};
        r.d = v3_sub(p, r.o);
        rtl_vec3 n1 = v3_cross(v3_sub(b, a), v3_sub(c, a)), n2 = v3_cross(v3_sub(c, a), v3_sub(d, a));
        if (v3_dot(n1, r.d) * v3_dot(n2, r.d) <= 0.0f)
            continue; /* the edge is a silhouette from here: a miss is right */
        float t, u, v;
        rtl_tri_geom g1 = rtl_tri_geom_make(a, b, c), g2 = rtl_tri_geom_make(a, c, d);
        int hit = use_watertight ? watertight(a, b, c, &r, 0, &t, &u, &v) || watertight(a, c, d, &r, 0, &t, &u, &v)
                                 : rtl_tri_intersect(&g1, &r, 0, INFINITY, eps, 0, &t, &u, &v) ||
                                       rtl_tri_intersect(&g2, &r, 0, INFINITY, eps, 0, &t, &u, &v);
        leaks += !hit;
        i++;
    }
    return leaks;
}

static void watertight_no_ray_slips_through_a_shared_edge(void **state)
{
    (void)state;
    assert_int_equal(shared_edge_leaks(1, 0, 50000), 0);
}

static void moller_trumbore_without_epsilon_leaks_through_shared_edges(void **state)
{
    (void)state;
    /* What the watertight test is for (measured: ~7 % of these rays at eps 0). */
    assert_true(shared_edge_leaks(0, 0, 50000) > 1000);
}

static void watertight_no_ray_slips_through_a_shared_vertex(void **state)
{
    (void)state;
    /* A fan of triangles around one vertex, rays aimed at the vertex. */
    rng = 11;
    enum { SPOKES = 9 };
    rtl_vec3 centre = v3(0.1f, -0.2f, -4), rim[SPOKES];
    for (int k = 0; k < SPOKES; k++) {
        float phi = 6.2831853f * (k + frand(0, 0.5f)) / SPOKES;
        rim[k] = v3(0.1f + cosf(phi), -0.2f + sinf(phi), -4 + frand(-0.3f, 0.3f));
    }
    for (int i = 0; i < 20000; i++) {
        rtl_ray r = {v3(frand(-1, 1), frand(-1, 1), frand(0, 2)), {0, 0, 0}, 0};
        r.d = v3_sub(centre, r.o);
        int hit = 0;
        for (int k = 0; k < SPOKES && !hit; k++) {
            float t, u, v;
            hit = watertight(centre, rim[k], rim[(k + 1) % SPOKES], &r, 0, &t, &u, &v);
        }
        assert_true(hit);
    }
}

/* ---- scaled offsets ---- */

static void scaled_offset_moves_a_point_by_ulps_of_its_size(void **state)
{
    (void)state;
    float scales[] = {1.0f, 1e5f, -1e5f, 5e-2f};
    for (int i = 0; i < 4; i++) {
        rtl_vec3 p = v3(scales[i], 0.5f * scales[i], 0), n = v3(1, 0, 0);
        rtl_vec3 q = rtl_offset_scaled(p, n, 1.0f);
        float step = q.x - p.x, ulp = nextafterf(fabsf(p.x), INFINITY) - fabsf(p.x);
        assert_true(step > 0.0f); /* along n, whatever the sign of p */
        assert_float_equal(step / ulp, 256.0f, 1.0f);
        assert_true(q.y == p.y); /* nothing moves where n is zero */
    }
}

static void scaled_offset_near_zero_is_a_step_in_proportion_to_the_primitive(void **state)
{
    (void)state;
    /* Ulps of a coordinate near 0 are far smaller than the error of the
     * point, which follows the primitive's coordinates: there the step is
     * size / 65536, whatever the scene's scale. */
    for (float size = 1e-4f; size <= 1e5f; size *= 10.0f) {
        rtl_vec3 q = rtl_offset_scaled(v3(0, 1e-3f * size, 0), v3(0, -1, 0), size);
        assert_float_equal(q.y, 1e-3f * size - size / 65536.0f, 1e-6f * size);
    }
}

static const rtl_plane_geom floor_plane = {{0, -1, 0}, {0, 1, 0}};

static void plane_hit_from_above(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, 0}, {0, -1, -1}, 0};
    float t;
    assert_true(rtl_plane_intersect(&floor_plane, &r, 0, INFINITY, &t));
    assert_float_equal(t, 1.0f, 1e-6f);
}

static void plane_parallel_ray_misses(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, 0}, {0, 0, -1}, 0};
    float t;
    assert_false(rtl_plane_intersect(&floor_plane, &r, 0, INFINITY, &t));
}

static void plane_behind_origin_is_not_hit(void **state)
{
    (void)state;
    rtl_ray r = {{0, 0, 0}, {0, 1, 0}, 0};
    float t;
    assert_false(rtl_plane_intersect(&floor_plane, &r, 0, INFINITY, &t));
}

/* ---- a triangle cut into slabs --------------------------------------- */

static int box_eq(rtl_aabb a, rtl_aabb b, float tol)
{
    return fabsf(a.lo.x - b.lo.x) <= tol && fabsf(a.lo.y - b.lo.y) <= tol && fabsf(a.lo.z - b.lo.z) <= tol &&
           fabsf(a.hi.x - b.hi.x) <= tol && fabsf(a.hi.y - b.hi.y) <= tol && fabsf(a.hi.z - b.hi.z) <= tol;
}

/* The right triangle (0,0,0) (4,0,0) (0,4,0) cut at x = 1 and 2: each
 * slab's piece is bounded by the crossings of the hypotenuse. */
static void tri_chop_bounds_each_slab_by_its_piece(void **state)
{
    (void)state;
    const float planes[2] = {1, 2};
    rtl_aabb out[3];
    rtl_tri_chop(v3(0, 0, 0), v3(4, 0, 0), v3(0, 4, 0), 0, planes, 2, out);
    assert_true(box_eq(out[0], (rtl_aabb){v3(0, 0, 0), v3(1, 4, 0)}, 1e-6f));
    assert_true(box_eq(out[1], (rtl_aabb){v3(1, 0, 0), v3(2, 3, 0)}, 1e-6f));
    assert_true(box_eq(out[2], (rtl_aabb){v3(2, 0, 0), v3(4, 2, 0)}, 1e-6f));
}

/* A slab the triangle does not reach gets an empty box; a corner on a
 * plane belongs to both slabs. */
static void tri_chop_leaves_missed_slabs_empty(void **state)
{
    (void)state;
    const float planes[3] = {-2, -1, 0};
    rtl_aabb out[4];
    rtl_tri_chop(v3(0, 0, 0), v3(4, 0, 0), v3(0, 4, 0), 0, planes, 3, out);
    assert_true(rtl_aabb_is_empty(out[0]) && rtl_aabb_is_empty(out[1]));
    assert_true(box_eq(out[2], (rtl_aabb){v3(0, 0, 0), v3(0, 4, 0)}, 0));
    assert_true(box_eq(out[3], (rtl_aabb){v3(0, 0, 0), v3(4, 4, 0)}, 0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(tri_chop_bounds_each_slab_by_its_piece),
        cmocka_unit_test(tri_chop_leaves_missed_slabs_empty),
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
        cmocka_unit_test(watertight_hit_reports_t_and_barycentrics),
        cmocka_unit_test(watertight_missed_outside_its_edges_whatever_the_epsilon),
        cmocka_unit_test(watertight_hits_any_ray_direction_axis),
        cmocka_unit_test(watertight_culling_drops_only_the_back),
        cmocka_unit_test(watertight_degenerate_triangle_never_hits),
        cmocka_unit_test(watertight_no_ray_slips_through_a_shared_edge),
        cmocka_unit_test(moller_trumbore_without_epsilon_leaks_through_shared_edges),
        cmocka_unit_test(watertight_no_ray_slips_through_a_shared_vertex),
        cmocka_unit_test(scaled_offset_moves_a_point_by_ulps_of_its_size),
        cmocka_unit_test(scaled_offset_near_zero_is_a_step_in_proportion_to_the_primitive),
        cmocka_unit_test(plane_hit_from_above),
        cmocka_unit_test(plane_parallel_ray_misses),
        cmocka_unit_test(plane_behind_origin_is_not_hit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
