/* The sampler: values in [0, 1), one sample in every stratum of every
 * dimension, dimensions decorrelated, and a pure function of its inputs. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <string.h>

#include "sample/sampler.h"
#include "sample/strata.h"
#include "util/cpu.h"

static void permutation_is_a_bijection_of_every_size(void **state)
{
    (void)state;
    for (uint32_t n = 1; n <= 300; n++) {
        unsigned char seen[300] = {0};
        for (uint32_t i = 0; i < n; i++) {
            uint32_t p = rtl_permute(i, n, 0x9e3779b9u * n);
            assert_true(p < n);
            assert_false(seen[p]);
            seen[p] = 1;
        }
    }
}

/* Every SIMD set the CPU has fills the table rtl_permute walks, at sizes
 * below, at and past a vector's 16 lanes and a power of two. */
static void a_filled_table_is_the_walked_permutation(void **state)
{
    (void)state;
    static const uint32_t sizes[] = {1, 2, 7, 8, 16, 17, 100, 129, 400, 900, 1000};
    uint32_t out[1008];
    for (int isa = 0; isa < RTL_ISA_COUNT; isa++) {
        if (!rtl_cpu_has((rtl_isa)isa))
            continue;
        for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++)
            for (uint32_t j = 0, key = 1; j < 20; j++, key = key * 2654435761u + 12345u) {
                uint32_t n = sizes[k];
                rtl_permute_fill(isa, n, key, out);
                for (uint32_t i = 0; i < n; i++)
                    if (out[i] != rtl_permute(i, n, key))
                        fail_msg("%s: n %u key %08x: out[%u] = %u, walked %u", rtl_isa_name((rtl_isa)isa), n, key, i,
                                 out[i], rtl_permute(i, n, key));
            }
    }
}

/* The tables answer as the walk does while more (key, n) are asked for
 * than a set holds, so that tables are evicted and filled again. */
static void strata_answer_as_the_walk_does_when_evicted(void **state)
{
    (void)state;
    rtl_strata *st = rtl_strata_new(rtl_cpu_best());
    assert_non_null(st);
    for (int round = 0; round < 3; round++)
        for (uint32_t key = 0; key < 1000; key++) {
            uint32_t n = RTL_STRATA_MIN_N + key % 300, i = (key * 7 + (uint32_t)round) % n, k = key * 0x9e3779b9u;
            assert_int_equal(rtl_strata_permute(st, i, n, k), rtl_permute(i, n, k));
        }
    rtl_strata_free(st);
}

/* The tables a sampler's draws have filled. */
static int strata_filled(const rtl_strata *st)
{
    int n = 0;
    for (int set = 0; set < RTL_STRATA_SETS; set++)
        for (int w = 0; w < RTL_STRATA_WAYS; w++)
            n += st->e[set][w].perm != NULL;
    return n;
}

/* A sampler with tables fills one for each of its first RTL_STRATA_DIMS
 * dimensions it draws and walks the permutations of the later ones
 * (the stratified and the halton sampler), with the same values. */
static void strata_hold_only_the_first_dimensions(void **state)
{
    (void)state;
    const rtl_sampler_type *types[] = {&rtl_sampler_stratified, &rtl_sampler_halton};
    for (size_t t = 0; t < sizeof types / sizeof types[0]; t++) {
        rtl_strata *st = rtl_strata_new(rtl_cpu_best());
        assert_non_null(st);
        rtl_pixel_sampler s = {.type = types[t]}, walked = {.type = types[t]};
        rtl_sampler_start(&s, 5, 77, 64, 9);
        rtl_sampler_start(&walked, 5, 77, 64, 9);
        s.strata = st;
        for (uint32_t dim = RTL_STRATA_DIMS; dim < RTL_STRATA_DIMS + 20; dim++) {
            float a, b, wa, wb;
            rtl_sample_2d(&s, dim, &a, &b);
            rtl_sample_2d(&walked, dim, &wa, &wb);
            assert_true(a == wa && b == wb && rtl_sample_1d(&s, dim) == rtl_sample_1d(&walked, dim));
        }
        if (strata_filled(st) != 0)
            fail_msg("%s: %d tables filled past dimension %d", types[t]->name, strata_filled(st), RTL_STRATA_DIMS);
        float a, b;
        rtl_sample_2d(&s, RTL_STRATA_DIMS - 1, &a, &b);
        if (strata_filled(st) == 0)
            fail_msg("%s: no table filled for dimension %d", types[t]->name, RTL_STRATA_DIMS - 1);
        rtl_strata_free(st);
    }
}

/* Each lane's values drawn 16 pixels at a time in SIMD set isa, tables
 * st (or none), the lanes of `correlated` under the correlated bug,
 * against the ones its sampler draws alone. */
static void assert_lanes_draw_alone(int isa, rtl_strata *st, uint32_t count, unsigned mask, unsigned correlated,
                                    uint32_t index)
{
    rtl_pixel_sampler s[16] = {{0}};
    for (int k = 0; k < 16; k++) {
        rtl_sampler_start(&s[k], 3, 1000u + 17u * (uint32_t)k, count, index);
        s[k].strata = st, s[k].isa = isa, s[k].correlated = correlated >> k & 1;
    }
    float a[16], b[16], v[16];
    for (uint32_t dim = 0; dim < 4; dim++) {
        rtl_sample_2d_n(s, mask, dim, a, b);
        rtl_sample_1d_n(s, mask, dim, v);
        for (int k = 0; k < 16; k++) {
            if (!(mask >> k & 1))
                continue;
            float wa, wb, wv = rtl_sample_1d(&s[k], dim);
            rtl_sample_2d(&s[k], dim, &wa, &wb);
            if (a[k] != wa || b[k] != wb || v[k] != wv)
                fail_msg("%s, tables %d, correlated %#x: n %u dim %u lane %d: (%.9g %.9g) %.9g, alone (%.9g %.9g) %.9g",
                         rtl_isa_name((rtl_isa)isa), st != NULL, correlated, count, dim, k, a[k], b[k], v[k], wa, wb,
                         wv);
        }
    }
}

/* Drawn 16 pixels at a time, in the lanes of every SIMD set the CPU has
 * (the set their samplers carry), with permutation tables and without,
 * each lane's values are the ones its sampler draws alone: square and
 * other counts, every lane or some, no lane, every lane or two under the
 * correlated bug. */
static void lanes_draw_what_each_sampler_draws_alone(void **state)
{
    (void)state;
    static const uint32_t counts[] = {1, 7, 16, 100, 1000};
    static const unsigned masks[] = {0xffff, 0x8421, 0x0001, 0x7ffe};
    static const unsigned correlated[] = {0, 0xffff, 1u << 5 | 1u << 12};
    for (int isa = 0; isa < RTL_ISA_COUNT; isa++) {
        if (!rtl_cpu_has((rtl_isa)isa))
            continue;
        rtl_strata *st = rtl_strata_new(isa);
        assert_non_null(st);
        for (size_t c = 0; c < sizeof counts / sizeof counts[0]; c++)
            for (size_t m = 0; m < sizeof masks / sizeof masks[0]; m++)
                for (size_t r = 0; r < sizeof correlated / sizeof correlated[0]; r++) {
                    uint32_t index = (uint32_t)(c * 7 + m) % counts[c];
                    assert_lanes_draw_alone(isa, st, counts[c], masks[m], correlated[r], index);
                    assert_lanes_draw_alone(isa, NULL, counts[c], masks[m], correlated[r], index);
                }
        rtl_strata_free(st);
    }
}

static void every_1d_stratum_gets_one_sample(void **state)
{
    (void)state;
    enum { N = 100 };
    unsigned char seen[N] = {0};
    rtl_pixel_sampler s = {0};
    for (uint32_t i = 0; i < N; i++) {
        rtl_sampler_start(&s, 1, 77, N, i);
        float v = rtl_sample_1d(&s, RTL_DIM_TIME);
        assert_true(v >= 0.0f && v < 1.0f);
        assert_false(seen[(int)(v * N)]);
        seen[(int)(v * N)] = 1;
    }
}

/* A square count: one sample in each cell of the sqrt(N) x sqrt(N) grid,
 * in every 2D dimension. */
static void every_cell_of_a_square_count_gets_one_sample(void **state)
{
    (void)state;
    enum { ROOT = 6, N = ROOT * ROOT };
    for (uint32_t dim = 0; dim < 8; dim += 1 + (dim == RTL_DIM_LENS)) {
        unsigned char seen[N] = {0};
        rtl_pixel_sampler s = {0};
        for (uint32_t i = 0; i < N; i++) {
            rtl_sampler_start(&s, 3, 5, N, i);
            float a, b;
            rtl_sample_2d(&s, dim, &a, &b);
            assert_true(a >= 0.0f && a < 1.0f && b >= 0.0f && b < 1.0f);
            int cell = (int)(b * ROOT) * ROOT + (int)(a * ROOT);
            assert_false(seen[cell]);
            seen[cell] = 1;
        }
    }
}

/* Any other count: N strata along each axis (a Latin hypercube). */
static void a_non_square_count_is_stratified_along_each_axis(void **state)
{
    (void)state;
    enum { N = 12 };
    unsigned char xs[N] = {0}, ys[N] = {0};
    rtl_pixel_sampler s = {0};
    for (uint32_t i = 0; i < N; i++) {
        rtl_sampler_start(&s, 3, 5, N, i);
        float a, b;
        rtl_sample_2d(&s, RTL_DIM_PIXEL, &a, &b);
        assert_false(xs[(int)(a * N)]++);
        assert_false(ys[(int)(b * N)]++);
    }
}

/* The pixel's and the lens's strata are shuffled apart: sample i is not
 * in the same cell of both (which would line the strata up). */
static void dimensions_are_decorrelated(void **state)
{
    (void)state;
    enum { N = 64 };
    int same = 0;
    rtl_pixel_sampler s = {0};
    for (uint32_t i = 0; i < N; i++) {
        rtl_sampler_start(&s, 1, 9, N, i);
        float a, b, c, d;
        rtl_sample_2d(&s, RTL_DIM_PIXEL, &a, &b);
        rtl_sample_2d(&s, RTL_DIM_LENS, &c, &d);
        same += (int)(a * 8) == (int)(c * 8) && (int)(b * 8) == (int)(d * 8);
    }
    assert_true(same < 8);
}

static void correlated_samples_bug_gives_every_dimension_the_same_point(void **state)
{
    (void)state;
    rtl_pixel_sampler s = {0};
    rtl_sampler_start(&s, 1, 9, 16, 3);
    s.correlated = 1;
    float a, b, c, d;
    rtl_sample_2d(&s, RTL_DIM_PIXEL, &a, &b);
    rtl_sample_2d(&s, rtl_dim_bounce(2, 1, 2), &c, &d);
    assert_float_equal(a, c, 0);
    assert_float_equal(b, d, 0);
}

/* The same (seed, pixel, sample, dimension) gives the same value, whatever
 * was drawn before; another seed or pixel another value. */
static void a_sample_depends_on_its_inputs_alone(void **state)
{
    (void)state;
    rtl_pixel_sampler s = {0}, t = {0};
    rtl_sampler_start(&s, 1, 1000, 25, 7);
    float a = rtl_sample_1d(&s, 11);
    rtl_sampler_start(&t, 1, 5, 36, 2);
    (void)rtl_sample_1d(&t, 11);
    rtl_sampler_start(&t, 1, 1000, 25, 7);
    assert_float_equal(rtl_sample_1d(&t, 11), a, 0);
    rtl_sampler_start(&t, 2, 1000, 25, 7);
    assert_true(rtl_sample_1d(&t, 11) != a);
    rtl_sampler_start(&t, 1, 1001, 25, 7);
    assert_true(rtl_sample_1d(&t, 11) != a);
}

/* A sampler keeps its pixel's key from one sample to the next (the
 * wavefront starts one per slot, reused by the next block's pixels): a
 * start for another pixel, or another seed, alone of its inputs, draws
 * what a fresh sampler draws there. */
static void a_sampler_started_again_draws_as_a_fresh_one(void **state)
{
    (void)state;
    const uint64_t starts[][2] = {{1, 1000}, {1, 1001}, {2, 1001}, {2, 1001}};
    rtl_pixel_sampler reused = {0};
    for (size_t k = 0; k < sizeof starts / sizeof starts[0]; k++) {
        rtl_pixel_sampler fresh = {0};
        rtl_sampler_start(&reused, starts[k][0], starts[k][1], 25, 7);
        rtl_sampler_start(&fresh, starts[k][0], starts[k][1], 25, 7);
        assert_float_equal(rtl_sample_1d(&reused, 11), rtl_sample_1d(&fresh, 11), 0);
    }
}

/* Every sampler: values in [0, 1) and one per 1/N stratum of a 1D
 * dimension at a power-of-two count (stratified by its strata, halton and
 * sobol by their base-2 digits), the same values for the same inputs. */
static void every_sampler_stratifies_1d_and_repeats_itself(void **state)
{
    (void)state;
    enum { N = 16 };
    for (int t = 0; t < rtl_sampler_type_count(); t++) {
        const rtl_sampler_type *type = rtl_sampler_type_at(t);
        unsigned char seen[N] = {0};
        int clash = 0;
        for (uint32_t i = 0; i < N; i++) {
            rtl_pixel_sampler s = {.type = type}, again = {.type = type};
            rtl_sampler_start(&s, 4, 321, N, i);
            rtl_sampler_start(&again, 4, 321, N, i);
            float v = rtl_sample_1d(&s, RTL_DIM_TIME), a, b;
            rtl_sample_2d(&s, RTL_DIM_LENS, &a, &b);
            if (!(v >= 0 && v < 1 && a >= 0 && a < 1 && b >= 0 && b < 1))
                fail_msg("%s: a value outside [0, 1)", type->name);
            assert_float_equal(rtl_sample_1d(&again, RTL_DIM_TIME), v, 0);
            clash += seen[(int)(v * N)]++ > 0;
        }
        if (strcmp(type->name, "independent") && clash)
            fail_msg("%s: %d samples share a stratum", type->name, clash);
    }
}

/* Owen-scrambled Sobol points form a (0, 4, 2)-net at 16 samples: one in
 * every 4 x 4 cell, every 16 x 1 and every 1 x 16 strip. */
static void sobol_points_are_a_net_in_every_2d_dimension(void **state)
{
    (void)state;
    enum { N = 16 };
    for (uint32_t dim = 0; dim < 6; dim++) {
        unsigned char sq[N] = {0}, col[N] = {0}, row[N] = {0};
        for (uint32_t i = 0; i < N; i++) {
            rtl_pixel_sampler s = {.type = &rtl_sampler_sobol};
            rtl_sampler_start(&s, 8, 99, N, i);
            float a, b;
            rtl_sample_2d(&s, dim, &a, &b);
            assert_false(sq[(int)(b * 4) * 4 + (int)(a * 4)]++);
            assert_false(col[(int)(a * N)]++);
            assert_false(row[(int)(b * N)]++);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(permutation_is_a_bijection_of_every_size),
        cmocka_unit_test(a_filled_table_is_the_walked_permutation),
        cmocka_unit_test(strata_answer_as_the_walk_does_when_evicted),
        cmocka_unit_test(strata_hold_only_the_first_dimensions),
        cmocka_unit_test(lanes_draw_what_each_sampler_draws_alone),
        cmocka_unit_test(every_1d_stratum_gets_one_sample),
        cmocka_unit_test(every_cell_of_a_square_count_gets_one_sample),
        cmocka_unit_test(a_non_square_count_is_stratified_along_each_axis),
        cmocka_unit_test(dimensions_are_decorrelated),
        cmocka_unit_test(correlated_samples_bug_gives_every_dimension_the_same_point),
        cmocka_unit_test(a_sample_depends_on_its_inputs_alone),
        cmocka_unit_test(a_sampler_started_again_draws_as_a_fresh_one),
        cmocka_unit_test(every_sampler_stratifies_1d_and_repeats_itself),
        cmocka_unit_test(sobol_points_are_a_net_in_every_2d_dimension),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
