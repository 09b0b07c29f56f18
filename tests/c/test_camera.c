/* Camera rays for both of the format's camera forms. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>

#include "camera/camera.h"
#include "util/cpu.h"

static void assert_dir(rtl_vec3 d, rtl_vec3 want)
{
    d = v3_normalize(d);
    want = v3_normalize(want);
    assert_float_equal(d.x, want.x, 1e-5f);
    assert_float_equal(d.y, want.y, 1e-5f);
    assert_float_equal(d.z, want.z, 1e-5f);
}

static rtl_camera gaze_camera(void)
{
    rtl_camera c;
    const float lrbt[4] = {-1, 1, -1, 1};
    assert_true(rtl_camera_init_gaze(&c, v3(0, 0, 0), v3(0, 0, -1), v3(0, 1, 0), lrbt, 1, 2, 2));
    return c;
}

static void gaze_camera_rays_pass_through_pixel_centres(void **state)
{
    (void)state;
    rtl_camera c = gaze_camera();
    /* Pixel (0,0) is the top-left quarter; its centre is (-0.5, 0.5). */
    assert_dir(rtl_camera_ray(&c, 0, 0).d, v3(-0.5f, 0.5f, -1));
    assert_dir(rtl_camera_ray(&c, 1, 1).d, v3(0.5f, -0.5f, -1));
}

/* Every ray through one image point, from anywhere on the lens, meets
 * the others FocusDistance along the gaze. */
static void thin_lens_rays_through_a_pixel_meet_at_the_focus_distance(void **state)
{
    (void)state;
    rtl_camera c = gaze_camera();
    c.aperture = 0.5f, c.focus = 4;
    rtl_ray a = rtl_camera_ray_at(&c, 0.3f, 1.7f, 0.0f, 0.0f, 0), b = rtl_camera_ray_at(&c, 0.3f, 1.7f, 0.9f, 0.6f, 0);
    rtl_vec3 pa = v3_madd(a.o, a.d, 4.0f / -a.d.z), pb = v3_madd(b.o, b.d, (4.0f - b.o.z) / -b.d.z);
    assert_float_equal(pa.x, pb.x, 1e-5f);
    assert_float_equal(pa.y, pb.y, 1e-5f);
    assert_float_equal(pa.z, -4.0f, 1e-5f);
    /* The origins lie on the aperture square, in the u-v plane. */
    assert_float_equal(a.o.x, -0.25f, 1e-6f);
    assert_float_equal(b.o.y, 0.05f, 1e-6f);
    assert_float_equal(b.o.z, 0.0f, 0);
}

static void pinhole_ray_at_the_centre_is_the_centre_ray_and_keeps_its_time(void **state)
{
    (void)state;
    rtl_camera c = gaze_camera();
    rtl_ray a = rtl_camera_ray(&c, 1, 0), b = rtl_camera_ray_at(&c, 1.5f, 0.5f, 0.1f, 0.9f, 0.25f);
    assert_memory_equal(&a.o, &b.o, sizeof a.o);
    assert_memory_equal(&a.d, &b.d, sizeof a.d);
    assert_float_equal(b.time, 0.25f, 0);
}

static void gaze_camera_rays_start_at_the_eye(void **state)
{
    (void)state;
    rtl_camera c;
    const float lrbt[4] = {-1, 1, -1, 1};
    assert_true(rtl_camera_init_gaze(&c, v3(1, 2, 3), v3(0, 0, -1), v3(0, 1, 0), lrbt, 1, 4, 4));
    rtl_ray r = rtl_camera_ray(&c, 2, 2);
    assert_float_equal(r.o.x, 1, 0);
    assert_float_equal(r.o.y, 2, 0);
    assert_float_equal(r.o.z, 3, 0);
}

static void gaze_camera_orthogonalises_a_tilted_up(void **state)
{
    (void)state;
    rtl_camera c;
    const float lrbt[4] = {-1, 1, -1, 1};
    assert_true(rtl_camera_init_gaze(&c, v3(0, 0, 0), v3(0, -0.2f, -1), v3(0, 1, 0), lrbt, 1, 2, 2));
    assert_float_equal(v3_dot(c.u, c.v), 0, 1e-6f);
    assert_float_equal(v3_dot(c.v, c.w), 0, 1e-6f);
    assert_float_equal(v3_len(c.u), 1, 1e-6f);
}

static void gaze_parallel_to_up_is_rejected(void **state)
{
    (void)state;
    rtl_camera c;
    const float lrbt[4] = {-1, 1, -1, 1};
    assert_false(rtl_camera_init_gaze(&c, v3(0, 0, 0), v3(0, 1, 0), v3(0, 1, 0), lrbt, 1, 2, 2));
}

static void look_at_camera_window_follows_fov_and_aspect(void **state)
{
    (void)state;
    rtl_camera c;
    assert_true(rtl_camera_init_look_at(&c, v3(0, 0, 5), v3(0, 0, 0), v3(0, 1, 0), 90, 2, 200, 100));
    assert_float_equal(c.t, 2.0f, 1e-5f); /* d * tan(45 deg) */
    assert_float_equal(c.b, -2.0f, 1e-5f);
    assert_float_equal(c.r, 4.0f, 1e-5f); /* aspect 2 */
    assert_float_equal(c.l, -4.0f, 1e-5f);
}

static void look_at_camera_centre_ray_hits_the_gaze_point(void **state)
{
    (void)state;
    rtl_camera c;
    assert_true(rtl_camera_init_look_at(&c, v3(3, 0, 0), v3(0, 0, 0), v3(0, 1, 0), 45, 1, 3, 3));
    assert_dir(rtl_camera_ray(&c, 1, 1).d, v3(-1, 0, 0));
}

/* The batch gives each lane the ray rtl_camera_ray_at gives it, bit for
 * bit, with a lens and without, at points of a tilted, off-centre frame,
 * on every instruction set the CPU has. */
static void batched_rays_are_the_single_rays_bit_for_bit(void **state)
{
    (void)state;
    rtl_camera c;
    const float lrbt[4] = {-1.3f, 0.7f, -0.45f, 0.9f};
    assert_true(rtl_camera_init_gaze(&c, v3(0.3f, -2, 5), v3(0.2f, -0.1f, -1), v3(0.1f, 1, 0.2f), lrbt, 1.7f, 640, 480));
    enum { N = RTL_CAMERA_LANES };
    float x[N], y[N], lu[N], lv[N], t[N];
    for (int k = 0; k < N; k++)
        x[k] = 37.1f * (float)k + 0.3f, y[k] = 479.9f - 29.3f * (float)k, lu[k] = 0.061f * (float)k,
        lv[k] = 0.97f - 0.059f * (float)k, t[k] = 0.01f * (float)k;
    for (int isa = 0; isa < RTL_ISA_COUNT; isa++) {
        if (!rtl_cpu_has((rtl_isa)isa))
            continue;
        for (int lens = 0; lens < 2; lens++) {
            c.aperture = lens ? 0.37f : 0.0f, c.focus = lens ? 6.1f : 0.0f;
            for (int n = 1; n <= N; n += N - 1) {
                rtl_ray out[N];
                rtl_camera_rays_at(&c, isa, n, x, y, lu, lv, t, out);
                for (int k = 0; k < n; k++) {
                    rtl_ray r = rtl_camera_ray_at(&c, x[k], y[k], lu[k], lv[k], t[k]);
                    const float a[7] = {out[k].o.x, out[k].o.y, out[k].o.z, out[k].d.x,
                                        out[k].d.y, out[k].d.z, out[k].time};
                    const float b[7] = {r.o.x, r.o.y, r.o.z, r.d.x, r.d.y, r.d.z, r.time};
                    for (int j = 0; j < 7; j++)
                        if (a[j] != b[j])
                            fail_msg("%s lens %d lane %d of %d: component %d is %.9g, alone %.9g",
                                     rtl_isa_name((rtl_isa)isa), lens, k, n, j, a[j], b[j]);
                }
            }
        }
    }
}

static void image_name_is_reduced_to_its_base_name(void **state)
{
    (void)state;
    rtl_camera c;
    assert_true(rtl_camera_set_image_name(&c, "../../etc/evil.png"));
    assert_string_equal(c.image_name, "evil.png");
    assert_true(rtl_camera_set_image_name(&c, "C:\\out\\a.png"));
    assert_string_equal(c.image_name, "a.png");
    assert_false(rtl_camera_set_image_name(&c, "dir/.."));
    assert_false(rtl_camera_set_image_name(&c, "dir/"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(gaze_camera_rays_pass_through_pixel_centres),
        cmocka_unit_test(batched_rays_are_the_single_rays_bit_for_bit),
        cmocka_unit_test(gaze_camera_rays_start_at_the_eye),
        cmocka_unit_test(gaze_camera_orthogonalises_a_tilted_up),
        cmocka_unit_test(gaze_parallel_to_up_is_rejected),
        cmocka_unit_test(look_at_camera_window_follows_fov_and_aspect),
        cmocka_unit_test(look_at_camera_centre_ray_hits_the_gaze_point),
        cmocka_unit_test(image_name_is_reduced_to_its_base_name),
        cmocka_unit_test(thin_lens_rays_through_a_pixel_meet_at_the_focus_distance),
        cmocka_unit_test(pinhole_ray_at_the_centre_is_the_centre_ray_and_keeps_its_time),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
