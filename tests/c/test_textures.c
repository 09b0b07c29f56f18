/* Textures (homework 4) at the level of their formulas: the course's
 * Perlin noise against values derived by hand from its definition
 * (textures/perlin.c says where it comes from), its continuity, range
 * and analytic gradient; the mip-map pyramid and its nearest, bilinear
 * and trilinear lookups on images small enough to work out; the
 * checkerboard's cells. Lookups against OpenImageIO's texture system,
 * the mappings and the normal and bump maps on rendered images are in
 * tests/python/test_textures.py. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "parse/file_cache.h"
#include "parse/scene_json.h"
#include "scene/scene.h"
#include "textures/mipmap.h"
#include "textures/texture.h"

static double perlin(double x, double y, double z) { return rtl_perlin_noise((const double[3]){x, y, z}, NULL); }

/* The lattice and texel indices' floor, without libm's: floor's value
 * for either sign, at and between integers, tiny and past 2^52. */
static void floor_long_is_floor_for_every_sign_and_size(void **state)
{
    (void)state;
    const double xs[] = {0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 1e-300, -1e-300, 2.999999, -2.999999, 7.0, -7.0,
                         0x1p52 + 0.5, -0x1p52 - 0.5, 0x1p60, -0x1p60, 123456.75, -123456.75};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++)
        assert_int_equal(rtl_floor_long(xs[i]), (long)floor(xs[i]));
    for (double x = -40.0; x <= 40.0; x += 0.0625)
        assert_int_equal(rtl_floor_long(x), (long)floor(x));
}

static void perlin_is_zero_at_every_lattice_point(void **state)
{
    (void)state;
    for (int i = -3; i <= 3; i++)
        for (int j = -3; j <= 3; j++)
            assert_float_equal(perlin(i, j + 17, -j), 0.0, 1e-12);
}

/* With P[0] = 14, P[5] = 6, P[6] = 15, P[11] = 3, P[13] = 8, P[14] = 12,
 * P[15] = 5: the lattice points (0,0,0), (1,0,0), (0,1,0), (1,1,0),
 * (-1,0,0) get gradients 10, 8, 6, 15 and 3: (0,1,-1), (0,1,1), (1,0,-1),
 * (0,-1,-1), (-1,-1,0). f(0) = 1, f(1/2) = 1/2, f(1) = 0, so that at
 *  (0, 1/2, 0): 1/2 g000.(0,1/2,0) + 1/2 g010.(0,-1/2,0) = 1/4;
 *  (1/2, 1/2, 0): 1/4 (g000.(1/2,1/2,0) + g100.(-1/2,1/2,0) + g010.(1/2,-1/2,0)
 *                 + g110.(-1/2,-1/2,0)) = 1/4 (1/2 + 1/2 + 1/2 + 1/2) = 1/2;
 *  (-1/2, 0, 0): 1/2 g(-1,0,0).(1/2,0,0) + 1/2 g000.(-1/2,0,0) = -1/4. */
static void perlin_matches_values_derived_by_hand_from_the_course_definition(void **state)
{
    (void)state;
    assert_float_equal(perlin(0, 0.5, 0), 0.25, 1e-12);
    assert_float_equal(perlin(0.5, 0.5, 0), 0.5, 1e-12);
    assert_float_equal(perlin(-0.5, 0, 0), -0.25, 1e-12);
}

static void perlin_is_continuous_across_lattice_cells(void **state)
{
    (void)state;
    srand(7);
    for (int k = 0; k < 1000; k++) {
        double y = rand() / (double)RAND_MAX * 10 - 5, z = rand() / (double)RAND_MAX * 10 - 5;
        double x = (double)(rand() % 20 - 10);
        assert_float_equal(perlin(x - 1e-7, y, z), perlin(x + 1e-7, y, z), 1e-5);
    }
}

static void perlin_stays_within_minus_one_and_one(void **state)
{
    (void)state;
    srand(11);
    double most = 0;
    for (int k = 0; k < 200000; k++) {
        double v = perlin(rand() / (double)RAND_MAX * 32 - 16, rand() / (double)RAND_MAX * 32 - 16,
                          rand() / (double)RAND_MAX * 32 - 16);
        most = fmax(most, fabs(v));
    }
    assert_true(most <= 1.0);
    assert_true(most > 0.5); /* and is not flat */
}

static void perlin_gradient_is_the_derivative_of_the_noise(void **state)
{
    (void)state;
    srand(13);
    for (int k = 0; k < 500; k++) {
        double p[3], g[3], h = 1e-6;
        for (int a = 0; a < 3; a++)
            p[a] = rand() / (double)RAND_MAX * 8 - 4;
        rtl_perlin_noise(p, g);
        for (int a = 0; a < 3; a++) {
            double lo[3] = {p[0], p[1], p[2]}, hi[3] = {p[0], p[1], p[2]};
            lo[a] -= h, hi[a] += h;
            double d = (rtl_perlin_noise(hi, NULL) - rtl_perlin_noise(lo, NULL)) / (2 * h);
            assert_float_equal(g[a], d, 1e-4);
        }
    }
}

/* A w x h image whose texel (i, j) is (v(i, j), 0, 0). */
static rtl_mipmap *image(int w, int h, const float *v)
{
    float *rgb = calloc((size_t)w * h * 3, sizeof *rgb);
    for (int i = 0; i < w * h; i++)
        rgb[3 * i] = v[i];
    rtl_mipmap *m = rtl_mipmap_make(rgb, w, h);
    assert_non_null(m);
    return m;
}

static void the_pyramid_halves_to_one_texel_each_the_mean_of_four(void **state)
{
    (void)state;
    rtl_mipmap *m = image(4, 2, (const float[]){0, 4, 8, 12, 16, 20, 24, 28});
    assert_int_equal(m->nlevels, 3);
    assert_int_equal(m->level[1].w, 2);
    assert_int_equal(m->level[1].h, 1);
    assert_float_equal(m->level[1].rgb[0], (0 + 4 + 16 + 20) / 4.0, 1e-6);
    assert_float_equal(m->level[1].rgb[3], (8 + 12 + 24 + 28) / 4.0, 1e-6);
    assert_float_equal(m->level[2].rgb[0], 14.0, 1e-6);
    rtl_mipmap_free(m);
}

static void nearest_takes_the_texel_under_the_point_and_repeats(void **state)
{
    (void)state;
    rtl_mipmap *m = image(4, 2, (const float[]){0, 4, 8, 12, 16, 20, 24, 28});
    assert_float_equal(rtl_mipmap_nearest(m, 0, 0.30f, 0.2f).x, 4.0, 0);
    assert_float_equal(rtl_mipmap_nearest(m, 0, 0.99f, 0.99f).x, 28.0, 0);
    assert_float_equal(rtl_mipmap_nearest(m, 0, 1.30f, -0.8f).x, 4.0, 0); /* (0.3, 0.2) again */
    rtl_mipmap_free(m);
}

static void bilinear_is_exact_at_texel_centres_and_linear_between(void **state)
{
    (void)state;
    rtl_mipmap *m = image(4, 2, (const float[]){0, 4, 8, 12, 16, 20, 24, 28});
    assert_float_equal(rtl_mipmap_bilinear(m, 0, 0.375f, 0.25f).x, 4.0, 1e-5);  /* texel (1, 0)'s centre */
    assert_float_equal(rtl_mipmap_bilinear(m, 0, 0.5f, 0.5f).x, (4 + 8 + 20 + 24) / 4.0, 1e-5);
    /* At u = 0 the left edge is halfway between the last and first columns. */
    assert_float_equal(rtl_mipmap_bilinear(m, 0, 0.0f, 0.25f).x, (12 + 0) / 2.0, 1e-5);
    rtl_mipmap_free(m);
}

static void trilinear_mixes_the_two_levels_around_the_level_of_detail(void **state)
{
    (void)state;
    rtl_mipmap *m = image(4, 2, (const float[]){0, 4, 8, 12, 16, 20, 24, 28});
    float u = 0.3f, v = 0.6f;
    assert_float_equal(rtl_mipmap_trilinear(m, 1.0f, u, v).x, rtl_mipmap_bilinear(m, 1, u, v).x, 1e-6);
    double mid = 0.5 * (rtl_mipmap_bilinear(m, 1, u, v).x + rtl_mipmap_bilinear(m, 2, u, v).x);
    assert_float_equal(rtl_mipmap_trilinear(m, 1.5f, u, v).x, mid, 1e-5);
    assert_float_equal(rtl_mipmap_trilinear(m, 9.0f, u, v).x, 14.0, 1e-5); /* clamped to the top */
    /* A footprint of 2 texels is level 1; one of a texel or less, level 0. */
    assert_float_equal(rtl_mipmap_lod(m, 0.5f, 0.1f), 1.0, 1e-6);
    assert_float_equal(rtl_mipmap_lod(m, 0.1f, 0.1f), 0.0, 0);
    rtl_mipmap_free(m);
}

static void the_checkerboard_alternates_cells_of_one_over_scale(void **state)
{
    (void)state;
    rtl_texture t = {.type = &rtl_texture_checkerboard, .scale = 2, .offset = 0.1f};
    t.black = v3(0, 0, 0), t.white = v3(1, 1, 1);
    rtl_texture_at at = {v3(0.1f, 0.1f, 0.1f), 0, 0, 0, 0, RTL_FILTER_NEAREST, -1, 0};
    assert_float_equal(t.type->color(&t, &at).x, 1.0, 0); /* cell (0, 0, 0) */
    at.p.x = 0.45f;                                       /* (0.45 + 0.1) 2 = 1.1: the next cell */
    assert_float_equal(t.type->color(&t, &at).x, 0.0, 0);
    at.p = v3(-0.2f, 0.1f, 0.1f); /* (-0.2 + 0.1) 2 = -0.2: cell -1, not 0 (floor, not truncation) */
    assert_float_equal(t.type->color(&t, &at).x, 0.0, 0);
}

/* Two frames of a sequence that name the same image: the second holds
 * the first's pyramid (read once), and it outlives the first frame. */
static void a_sequence_reads_an_image_once_for_every_frame(void **state)
{
    (void)state;
    const char *path = "/tmp/rtlab_test_textures_seq.json";
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "{\"Scene\": {\"Cameras\": {\"Camera\": {\"Position\": \"0 0 0\", \"Gaze\": \"0 0 -1\", "
               "\"Up\": \"0 1 0\", \"NearPlane\": \"-1 1 -1 1\", \"NearDistance\": \"1\", "
               "\"ImageResolution\": \"4 4\", \"ImageName\": \"a.png\"}}, "
               "\"Textures\": {\"Images\": {\"Image\": {\"_id\": \"1\", \"_data\": \"%s\"}}}}}",
            RTLAB_SOURCE_ROOT "/experiments/scenes/textured/checker.png");
    fclose(f);
    rtl_file_cache *c = rtl_file_cache_new();
    struct rtl_scene *a = rtl_scene_read_json_cached(path, c), *b = rtl_scene_read_json_cached(path, c);
    assert_non_null(a);
    assert_non_null(b);
    assert_int_equal(a->nimages, 1);
    assert_ptr_equal(a->images[0], b->images[0]);
    assert_int_equal(a->images[0]->refs, 3); /* two scenes and the cache */
    rtl_scene_destroy(a);
    assert_int_equal(b->images[0]->level[0].w, 256);
    rtl_scene_destroy(b);
    rtl_file_cache_free(c);
    remove(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(floor_long_is_floor_for_every_sign_and_size),
        cmocka_unit_test(perlin_is_zero_at_every_lattice_point),
        cmocka_unit_test(perlin_matches_values_derived_by_hand_from_the_course_definition),
        cmocka_unit_test(perlin_is_continuous_across_lattice_cells),
        cmocka_unit_test(perlin_stays_within_minus_one_and_one),
        cmocka_unit_test(perlin_gradient_is_the_derivative_of_the_noise),
        cmocka_unit_test(the_pyramid_halves_to_one_texel_each_the_mean_of_four),
        cmocka_unit_test(nearest_takes_the_texel_under_the_point_and_repeats),
        cmocka_unit_test(bilinear_is_exact_at_texel_centres_and_linear_between),
        cmocka_unit_test(trilinear_mixes_the_two_levels_around_the_level_of_detail),
        cmocka_unit_test(the_checkerboard_alternates_cells_of_one_over_scale),
        cmocka_unit_test(a_sequence_reads_an_image_once_for_every_frame),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
