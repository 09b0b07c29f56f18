/* Fresnel terms and refraction against hand-computed values. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>

#include "materials/bsdf.h"
#include "math/fast.h"

static void dielectric_fresnel_at_normal_incidence(void **state)
{
    (void)state;
    /* ((1.5 - 1) / (1.5 + 1))^2 = 0.04 */
    assert_float_equal(rtl_fresnel_dielectric(1.0f, 1.0f, 1.5f), 0.04f, 1e-6f);
    /* The same from inside. */
    assert_float_equal(rtl_fresnel_dielectric(1.0f, 1.5f, 1.0f), 0.04f, 1e-6f);
}

static void dielectric_fresnel_at_45_degrees(void **state)
{
    (void)state;
    /* eta 1.5, 45 deg: cos_t = sqrt(1 - 0.5/2.25) = 0.881917;
     * r_par = (1.5*0.707107 - 0.881917)/(1.5*0.707107 + 0.881917) = 0.092013
     * r_perp = (0.707107 - 1.5*0.881917)/(0.707107 + 1.5*0.881917) = -0.303337
     * F = (0.008466 + 0.092013)/2 = 0.050240 */
    assert_float_equal(rtl_fresnel_dielectric(0.70710678f, 1.0f, 1.5f), 0.050240f, 1e-5f);
}

static void dielectric_fresnel_is_one_beyond_the_critical_angle(void **state)
{
    (void)state;
    /* Critical angle for 1.5 -> 1 is 41.8 deg; 60 deg is beyond it. */
    assert_float_equal(rtl_fresnel_dielectric(0.5f, 1.5f, 1.0f), 1.0f, 0);
}

static void conductor_fresnel_at_normal_incidence(void **state)
{
    (void)state;
    /* ((n-1)^2 + k^2) / ((n+1)^2 + k^2) for gold-like n=0.37, k=2.82:
     * (0.3969 + 7.9524) / (1.8769 + 7.9524) = 0.849430 */
    assert_float_equal(rtl_fresnel_conductor(1.0f, 0.37f, 2.82f), 0.849430f, 1e-5f);
}

static void conductor_fresnel_is_one_at_grazing_incidence(void **state)
{
    (void)state;
    assert_float_equal(rtl_fresnel_conductor(0.0f, 0.37f, 2.82f), 1.0f, 1e-6f);
}

static void refraction_obeys_snells_law(void **state)
{
    (void)state;
    /* 45 deg incidence into eta 1.5: sin_t = 0.707107 / 1.5 = 0.471405. */
    rtl_vec3 n = v3(0, 1, 0), wo = v3_normalize(v3(-1, 1, 0)), d;
    assert_true(rtl_refract(wo, n, 1.0f / 1.5f, &d));
    assert_float_equal(v3_len(d), 1.0f, 1e-6f);
    assert_float_equal(d.x, 0.471405f, 1e-5f);
    assert_true(d.y < 0);
}

static void refraction_at_normal_incidence_goes_straight(void **state)
{
    (void)state;
    rtl_vec3 d;
    assert_true(rtl_refract(v3(0, 1, 0), v3(0, 1, 0), 1.0f / 1.5f, &d));
    assert_float_equal(d.x, 0, 1e-6f);
    assert_float_equal(d.y, -1, 1e-6f);
}

static void refraction_reports_total_internal_reflection(void **state)
{
    (void)state;
    rtl_vec3 d, wo = v3_normalize(v3(-1, 0.5f, 0)); /* ~63 deg from the normal */
    assert_false(rtl_refract(wo, v3(0, 1, 0), 1.5f, &d));
}

/* The error bounds src/math/fast.h states, over the ranges shading uses. */
static void fast_math_stays_within_its_stated_errors(void **state)
{
    (void)state;
    double rsqrt = 0, lg = 0, ex = 0, pw = 0;
    for (float x = 1e-3f; x < 1e3f; x *= 1.0001f) {
        rsqrt = fmax(rsqrt, fabs(rtl_fast_rsqrt(x) * sqrt(x) - 1));
        lg = fmax(lg, fabs(rtl_fast_log2(x) - log2(x)));
    }
    for (float x = -20; x < 20; x += 0.0007f)
        ex = fmax(ex, fabs(rtl_fast_exp2(x) / exp2(x) - 1));
    for (float x = 0.5f; x <= 1.0f; x += 1e-4f) /* cos_h where a highlight of exponent 100 shows */
        if (pow(x, 100) > 1e-6)
            pw = fmax(pw, fabs(rtl_fast_pow(x, 100) / pow(x, 100) - 1));
    assert_true(rsqrt < 2e-3);
    assert_true(lg < 2e-4);
    assert_true(ex < 1.3e-4);
    assert_true(pw < 1.5e-2);
    assert_true(rtl_fast_pow(0, 10) == 0 && rtl_fast_pow(0, 0) == 1); /* as powf */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(dielectric_fresnel_at_normal_incidence),
        cmocka_unit_test(dielectric_fresnel_at_45_degrees),
        cmocka_unit_test(dielectric_fresnel_is_one_beyond_the_critical_angle),
        cmocka_unit_test(conductor_fresnel_at_normal_incidence),
        cmocka_unit_test(conductor_fresnel_is_one_at_grazing_incidence),
        cmocka_unit_test(refraction_obeys_snells_law),
        cmocka_unit_test(refraction_at_normal_incidence_goes_straight),
        cmocka_unit_test(refraction_reports_total_internal_reflection),
        cmocka_unit_test(fast_math_stays_within_its_stated_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
