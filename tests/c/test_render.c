/* Rendering and image output through the public API. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <sys/stat.h>

#include "fixtures.h"
#include "image/formats.h"
#include "image/image.h"
#include "render/render.h"
#include "rtlab.h"

#define OBJECTS_ALL                                                                                      \
    OBJECTS_OK ", \"Sphere\": {\"Material\": \"2\", \"Center\": \"3\", \"Radius\": \"0.5\"},"          \
               " \"Plane\": {\"Material\": \"1\", \"Point\": \"4\", \"Normal\": \"0 1 0\"}"
#define MATERIALS_TWO                                                                                    \
    "\"Material\": [{\"_id\": \"1\", \"AmbientReflectance\": \"1 1 1\", \"DiffuseReflectance\": \"1 1 1\"," \
    " \"SpecularReflectance\": \"1 1 1\", \"PhongExponent\": \"10\"}, {\"_id\": \"2\", \"_type\": \"dielectric\"," \
    " \"MirrorReflectance\": \"1 1 1\", \"RefractionIndex\": \"1.5\", \"AbsorptionCoefficient\": \"0.1 0.2 0.3\"}]"

static rtl_scene *load_fixture(void)
{
    rtl_scene *s = rtl_scene_load(fixture_scene(CAMERA_OK, MATERIALS_TWO, VERTICES_OK, OBJECTS_ALL));
    assert_non_null(s);
    return s;
}

static rtl_image *render_threads(rtl_scene *s, const char *threads)
{
    rtl_settings *st = rtl_settings_new();
    assert_int_equal(rtl_settings_set(st, "threads", threads), RTL_ERROR_NONE);
    rtl_image *img = rtl_render(s, 0, st);
    rtl_settings_release(st);
    assert_non_null(img);
    return img;
}

static void image_is_identical_for_every_thread_count(void **state)
{
    (void)state;
    rtl_scene *s = load_fixture();
    rtl_image *one = render_threads(s, "1");
    for (const char *const *t = (const char *const[]){"2", "3", "0", NULL}; *t; t++) {
        rtl_image *many = render_threads(s, *t);
        assert_memory_equal(rtl_image_data(one), rtl_image_data(many), 8 * 8 * 3 * sizeof(float));
        rtl_image_release(many);
    }
    rtl_image_release(one);
    rtl_scene_release(s);
}

static void unlit_surface_shows_ambient_reflectance_times_ambient_light(void **state)
{
    (void)state;
    const char *mat = "\"Material\": {\"_id\": \"1\", \"AmbientReflectance\": \"0.5 0.2 1\","
                      " \"DiffuseReflectance\": \"1 1 1\", \"SpecularReflectance\": \"1 1 1\"}";
    const char *objects = "\"Triangle\": {\"Material\": \"1\", \"Indices\": \"1 2 3\"}";
    const char *verts = "\"_data\": \"-9 -9 -2 9 -9 -2 0 9 -2\"";
    rtl_scene *s = rtl_scene_load(fixture_scene_lit(CAMERA_OK, "\"AmbientLight\": \"25 25 25\"", mat, verts, objects));
    assert_non_null(s);
    rtl_image *img = rtl_render(s, 0, NULL);
    const float *px = rtl_image_data(img) + (4 * 8 + 4) * 3;
    assert_float_equal(px[0], 12.5f, 1e-5f);
    assert_float_equal(px[1], 5.0f, 1e-5f);
    assert_float_equal(px[2], 25.0f, 1e-5f);
    rtl_image_release(img);
    rtl_scene_release(s);
}

static void ray_that_hits_nothing_gets_the_background_color(void **state)
{
    (void)state;
    rtl_scene *s = load_fixture();
    rtl_image *img = rtl_render(s, 0, NULL);
    const float *px = rtl_image_data(img); /* top-left: above the mesh and the floor's horizon */
    assert_float_equal(px[0], 10.0f, 0);
    assert_float_equal(px[1], 20.0f, 0);
    assert_float_equal(px[2], 30.0f, 0);
    rtl_image_release(img);
    rtl_scene_release(s);
}

static void unknown_accelerator_lists_the_valid_ones(void **state)
{
    (void)state;
    rtl_settings *st = rtl_settings_new();
    assert_int_equal(rtl_settings_set(st, "accel", "kd-tree"), RTL_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(rtl_get_error_message(), "unknown accelerator 'kd-tree' (valid: naive"));
    assert_string_equal(rtl_settings_get(st, "accel"), "auto");
    rtl_settings_release(st);
}

static void unknown_setting_is_rejected(void **state)
{
    (void)state;
    rtl_settings *st = rtl_settings_new();
    assert_int_equal(rtl_settings_set(st, "speed", "max"), RTL_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(rtl_get_error_message(), "unknown setting 'speed'"));
    rtl_settings_release(st);
}

static void invalid_thread_count_is_rejected(void **state)
{
    (void)state;
    rtl_settings *st = rtl_settings_new();
    assert_int_equal(rtl_settings_set(st, "threads", "-2"), RTL_ERROR_INVALID_ARGUMENT);
    assert_int_equal(rtl_settings_set(st, "threads", "two"), RTL_ERROR_INVALID_ARGUMENT);
    assert_string_equal(rtl_settings_get(st, "threads"), "0");
    rtl_settings_release(st);
}

static void camera_index_out_of_range_is_an_error(void **state)
{
    (void)state;
    rtl_scene *s = load_fixture();
    assert_null(rtl_render(s, 1, NULL));
    assert_int_equal(rtl_get_error(), RTL_ERROR_INVALID_ARGUMENT);
    rtl_scene_release(s);
}

static int file_starts_with(const char *path, const unsigned char *magic, size_t n)
{
    unsigned char buf[8] = {0};
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    size_t got = fread(buf, 1, n, f);
    fclose(f);
    return got == n && !memcmp(buf, magic, n);
}

static void png_and_exr_are_chosen_by_extension(void **state)
{
    (void)state;
    rtl_scene *s = load_fixture();
    rtl_image *img = rtl_render(s, 0, NULL);
    const char *dir = fixture_dir();
    char png[256], exr[256];
    snprintf(png, sizeof png, "%s/a.png", dir);
    snprintf(exr, sizeof exr, "%s/a.exr", dir);
    assert_int_equal(rtl_image_write(img, png), RTL_ERROR_NONE);
    assert_int_equal(rtl_image_write(img, exr), RTL_ERROR_NONE);
    assert_true(file_starts_with(png, (const unsigned char *)"\x89PNG", 4));
    assert_true(file_starts_with(exr, (const unsigned char[]){0x76, 0x2f, 0x31, 0x01}, 4));
    rtl_image_release(img);
    rtl_scene_release(s);
}

static unsigned char *file_bytes(const char *path, long *n)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    *n = ftell(f);
    rewind(f);
    unsigned char *b = malloc((size_t)*n);
    assert_non_null(b);
    assert_int_equal(fread(b, 1, (size_t)*n, f), (size_t)*n);
    fclose(f);
    return b;
}

/* The EXR writer deflates its chunks of 16 rows on every core and writes
 * them in the order of their rows: the file is the one a single thread
 * writes, and it reads back as the image (over 255). 101 rows: seven
 * chunks, the last of five rows; three threads, more than the chunks a
 * thread would take in turn on two. */
static void exr_written_on_several_threads_is_the_file_one_thread_writes(void **state)
{
    (void)state;
    rtl_image *img = rtl_image_new(37, 101, 1);
    assert_non_null(img);
    float *rgb = rtl_image_data(img), *var = rtl_image_variance(img), *spp = rtl_image_samples(img);
    for (int i = 0; i < 37 * 101; i++) {
        for (int k = 0; k < 3; k++)
            rgb[i * 3 + k] = (float)((i * 7 + k * 131) % 997) * 0.31f, var[i * 3 + k] = (float)(i % 53 + k);
        spp[i] = (float)(i % 9 + 1);
    }
    char one[256], many[256];
    snprintf(one, sizeof one, "%s/one.exr", fixture_dir());
    snprintf(many, sizeof many, "%s/many.exr", fixture_dir());
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    assert_int_equal(rtl_image_write(img, one), RTL_ERROR_NONE);
    omp_set_num_threads(3);
    assert_int_equal(rtl_image_write(img, many), RTL_ERROR_NONE);
    omp_set_num_threads(threads);
    long n1, n2;
    unsigned char *b1 = file_bytes(one, &n1), *b2 = file_bytes(many, &n2);
    assert_int_equal(n1, n2);
    assert_memory_equal(b1, b2, (size_t)n1);
    int w, h;
    float *back = rtl_exr_read(many, &w, &h);
    assert_non_null(back);
    assert_int_equal(w, 37);
    assert_int_equal(h, 101);
    for (int i = 0; i < 37 * 101 * 3; i++)
        assert_true(back[i] == rgb[i] / 255.0f);
    free(back);
    free(b1);
    free(b2);
    rtl_image_release(img);
}

static int count_temporaries(const char *dir)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd, "ls -a %s | grep -c tmp-", dir);
    FILE *p = popen(cmd, "r");
    int n = -1;
    if (p && fscanf(p, "%d", &n) != 1)
        n = -1;
    if (p)
        pclose(p);
    return n;
}

static void failed_write_leaves_the_target_and_no_temporary(void **state)
{
    (void)state;
    rtl_scene *s = load_fixture();
    rtl_image *img = rtl_render(s, 0, NULL);
    const char *dir = fixture_dir();
    char path[256], inner[300];
    /* A non-empty folder where the image should go: the encoder succeeds,
     * the final rename fails. */
    snprintf(path, sizeof path, "%s/keep.png", dir);
    assert_int_equal(mkdir(path, 0700), 0);
    snprintf(inner, sizeof inner, "%s/keep.png/x", dir);
    fclose(fopen(inner, "w"));
    assert_int_equal(rtl_image_write(img, path), RTL_ERROR_IO);
    assert_non_null(strstr(rtl_get_error_message(), "keep.png"));
    struct stat st;
    assert_int_equal(stat(inner, &st), 0);
    assert_int_equal(count_temporaries(dir), 0);
    rtl_image_release(img);
    rtl_scene_release(s);
}

static void write_into_a_missing_folder_is_an_io_error(void **state)
{
    (void)state;
    rtl_scene *s = load_fixture();
    rtl_image *img = rtl_render(s, 0, NULL);
    assert_int_equal(rtl_image_write(img, "/nonexistent-rtlab-dir/a.png"), RTL_ERROR_IO);
    assert_non_null(strstr(rtl_get_error_message(), "/nonexistent-rtlab-dir/a.png"));
    rtl_image_release(img);
    rtl_scene_release(s);
}

static void written_image_gets_the_usual_file_permissions(void **state)
{
    (void)state;
    rtl_scene *s = load_fixture();
    rtl_image *img = rtl_render(s, 0, NULL);
    char path[256];
    snprintf(path, sizeof path, "%s/perm.png", fixture_dir());
    mode_t old = umask(022);
    assert_int_equal(rtl_image_write(img, path), RTL_ERROR_NONE);
    umask(old);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0644);
    rtl_image_release(img);
    rtl_scene_release(s);
}

static void write_replaces_an_existing_image_whole(void **state)
{
    (void)state;
    rtl_scene *s = load_fixture();
    rtl_image *img = rtl_render(s, 0, NULL);
    const char *dir = fixture_dir();
    char path[256];
    snprintf(path, sizeof path, "%s/old.png", dir);
    fixture_write(dir, "old.png", "not a png at all", 16);
    assert_int_equal(rtl_image_write(img, path), RTL_ERROR_NONE);
    assert_true(file_starts_with(path, (const unsigned char *)"\x89PNG", 4));
    rtl_image_release(img);
    rtl_scene_release(s);
}

static rtl_image *render_with(rtl_scene *s, const char *accel, const char *stats)
{
    rtl_settings *st = rtl_settings_new();
    assert_int_equal(rtl_settings_set(st, "accel", accel), RTL_ERROR_NONE);
    assert_int_equal(rtl_settings_set(st, "stats", stats), RTL_ERROR_NONE);
    rtl_image *img = rtl_render(s, 0, st);
    rtl_settings_release(st);
    assert_non_null(img);
    return img;
}

static double stat_of(const rtl_scene *s, const char *name)
{
    for (int i = 0; i < rtl_scene_stat_count(s); i++)
        if (!strcmp(rtl_scene_stat_name(s, i), name))
            return rtl_scene_stat_value(s, i);
    return -1;
}

static void resampling_interpolates_between_pixel_centres_and_clamps_at_the_edges(void **state)
{
    (void)state;
    struct rtl_image *src = rtl_image_alloc(2, 1);
    assert_non_null(src);
    for (int k = 0; k < 3; k++)
        src->data[k] = 0.0f, src->data[3 + k] = 255.0f;
    struct rtl_image *img = rtl_image_resized(src, 4, 1);
    assert_non_null(img);
    const float want[4] = {0.0f, 63.75f, 191.25f, 255.0f};
    for (int x = 0; x < 4; x++)
        assert_float_equal(img->data[3 * x + 1], want[x], 1e-4);
    rtl_image_release(img);
    rtl_image_release(src);
}

static void stats_count_one_primary_ray_per_pixel(void **state)
{
    (void)state;
    rtl_scene *s = load_fixture();
    rtl_image_release(render_with(s, "bvh-sah", "on"));
    assert_true(stat_of(s, "render.rays.primary") == 64);
    assert_true(stat_of(s, "render.rays.shadow") > 0);
    assert_true(stat_of(s, "render.rays.refraction") > 0); /* the glass sphere */
    assert_true(stat_of(s, "render.box_tests") > 0);
    assert_true(stat_of(s, "accel.nodes") > 0);
    rtl_scene_release(s);
}

static void render_stats_appear_only_after_a_render_with_stats_on(void **state)
{
    (void)state;
    rtl_scene *s = load_fixture();
    rtl_image_release(render_with(s, "bvh-sah", "off"));
    assert_true(stat_of(s, "accel.sah_cost") > 0);
    assert_true(stat_of(s, "render.rays.primary") == -1);
    rtl_scene_release(s);
}

/* The note auto leaves after a commit of scene s under render path
 * `render` (released with s). */
static const char *auto_note(rtl_scene *s, const char *render)
{
    rtl_settings *st = rtl_settings_new();
    rtl_settings_set(st, "accel", "auto");
    rtl_settings_set(st, "render", render);
    assert_int_equal(rtl_scene_commit(s, st), RTL_ERROR_NONE);
    rtl_settings_release(st);
    return rtl_scene_accel_note(s);
}

static void auto_names_its_choice_and_reason(void **state)
{
    (void)state;
    rtl_scene *s = rtl_scene_load(fixture_scene(CAMERA_OK, MATERIALS_TWO, VERTICES_OK,
                                                OBJECTS_OK ", \"Sphere\": {\"Material\": \"2\", \"Center\": \"3\", \"Radius\": \"0.5\"}"));
    assert_non_null(s);
    assert_non_null(strstr(auto_note(s, "wavefront"), "auto chose naive: 2 "));
    rtl_scene_release(s);
}

/* A plane is a test every packet makes, so the triangle, sphere and plane
 * of the fixture are three primitives to the wavefront (a tree's packets
 * pay from three on) and two bounded ones to the recursive path. */
static void auto_counts_planes_under_render_packets(void **state)
{
    (void)state;
    rtl_scene *s = load_fixture();
    const char *note = auto_note(s, "wavefront");
#if defined(__x86_64__)
    assert_non_null(strstr(note, "auto chose bvh-wide"));
#else
    assert_non_null(strstr(note, "auto chose naive"));
#endif
    assert_non_null(strstr(auto_note(s, "recursive"), "auto chose naive: 2 bounded primitives"));
    rtl_scene_release(s);
}

/* Planes stay outside the tree, and its note names them: a scene of
 * planes alone would otherwise read "0 bounded primitives". */
static void auto_names_the_planes_outside_its_tree(void **state)
{
    (void)state;
#if defined(__x86_64__)
    rtl_scene *s = load_fixture();
    const char *note = auto_note(s, "wavefront");
    assert_non_null(strstr(note, "2 bounded primitives"));
    assert_non_null(strstr(note, "(and 1 plane, tested by every ray)"));
    rtl_scene_release(s);
#else
    skip();
#endif
}

/* Planes tie as other primitives do: the one first in the file wins.
 * Planes 1, 2 and 5 are one plane in three colours (5 in the second block
 * of four the tests take together), 3 and 4 lie behind the camera. */
static void coincident_planes_show_the_first_of_them(void **state)
{
    (void)state;
#define MAT(id, rgb) "{\"_id\": \"" id "\", \"AmbientReflectance\": \"" rgb "\", \"DiffuseReflectance\": \"0 0 0\"}"
#define PLANE(mat, pt) "{\"Material\": \"" mat "\", \"Point\": \"" pt "\", \"Normal\": \"0 0 1\"}"
    const char *path = fixture_scene_lit(CAMERA_OK, "\"AmbientLight\": \"25 25 25\"",
                                         "\"Material\": [" MAT("1", "1 0 0") ", " MAT("2", "0 1 0") ", " MAT("3", "0 0 1") "]",
                                         "\"_data\": \"0 0 -2 0 0 5\"",
                                         "\"Plane\": [" PLANE("1", "1") ", " PLANE("2", "1") ", " PLANE("3", "2") ", "
                                         PLANE("3", "2") ", " PLANE("3", "1") "]");
#undef PLANE
#undef MAT
    rtl_scene *s = rtl_scene_load(path);
    assert_non_null(s);
    const char *accels[] = {"naive", "bvh-sah"};
    for (int a = 0; a < 2; a++) {
        rtl_image *img = render_with(s, accels[a], "off");
        const float *px = rtl_image_data(img) + (4 * 8 + 4) * 3;
        assert_float_equal(px[0], 25.0f, 1e-4f);
        assert_float_equal(px[1], 0.0f, 1e-4f);
        assert_float_equal(px[2], 0.0f, 1e-4f);
        rtl_image_release(img);
    }
    rtl_scene_release(s);
}

static void bench_hits_and_checksum_agree_across_accelerators(void **state)
{
    (void)state;
    rtl_scene *s = load_fixture();
    rtl_bench_result want, got;
    for (int a = 0; a < rtl_accel_count(); a++) {
        rtl_settings *st = rtl_settings_new();
        rtl_settings_set(st, "accel", rtl_accel_name(a));
        rtl_settings_set(st, "threads", "2");
        assert_int_equal(rtl_bench(s, -1, st, 0.01, a ? &got : &want), RTL_ERROR_NONE);
        if (a && strcmp(rtl_accel_name(a), "embree")) {
            assert_int_equal(got.hits, want.hits);
            assert_true(got.checksum == want.checksum);
        }
        assert_int_equal((a ? got : want).primary_rays, 64);
        assert_true((a ? got : want).frames >= 1);
        assert_int_equal((a ? got : want).threads, 2);
        rtl_settings_release(st);
    }
    assert_true(want.hits > 0 && want.shadow_rays == want.hits);
    rtl_scene_release(s);
}

static void culling_and_build_settings_are_validated(void **state)
{
    (void)state;
    rtl_settings *st = rtl_settings_new();
    assert_int_equal(rtl_settings_set(st, "cull", "back"), RTL_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(rtl_get_error_message(), "none, primary, all"));
    assert_int_equal(rtl_settings_set(st, "cull", "primary"), RTL_ERROR_NONE);
    assert_int_equal(rtl_settings_set(st, "split-axis", "diagonal"), RTL_ERROR_INVALID_ARGUMENT);
    assert_int_equal(rtl_settings_set(st, "sah-bins", "1"), RTL_ERROR_INVALID_ARGUMENT);
    assert_int_equal(rtl_settings_set(st, "sah-bins", "32"), RTL_ERROR_NONE);
    assert_int_equal(rtl_settings_set(st, "stats", "yes"), RTL_ERROR_INVALID_ARGUMENT);
    assert_string_equal(rtl_settings_get(st, "cull"), "primary");
    assert_string_equal(rtl_settings_get(st, "sah-bins"), "32");
    rtl_settings_release(st);
}

static void culling_primary_drops_a_triangle_seen_from_behind(void **state)
{
    (void)state;
    /* The only triangle faces away from the camera (clockwise as seen). */
    const char *objects = "\"Triangle\": {\"Material\": \"1\", \"Indices\": \"1 3 2\"}";
    const char *verts = "\"_data\": \"-9 -9 -2 9 -9 -2 0 9 -2\"";
    rtl_scene *s = rtl_scene_load(fixture_scene(CAMERA_OK, MATERIALS_OK, verts, objects));
    rtl_settings *st = rtl_settings_new();
    rtl_settings_set(st, "cull", "none");
    rtl_image *seen = rtl_render(s, 0, st);
    rtl_settings_set(st, "cull", "primary");
    rtl_image *culled = rtl_render(s, 0, st);
    const float *a = rtl_image_data(seen) + (4 * 8 + 4) * 3, *b = rtl_image_data(culled) + (4 * 8 + 4) * 3;
    assert_true(a[0] > 10.0f);  /* lit or ambient: the triangle is there */
    assert_float_equal(b[0], 10.0f, 0); /* background: it is culled */
    rtl_image_release(seen);
    rtl_image_release(culled);
    rtl_settings_release(st);
    rtl_scene_release(s);
}

static void robustness_settings_default_to_the_course_rules(void **state)
{
    (void)state;
    rtl_settings *st = rtl_settings_new();
    assert_string_equal(rtl_settings_get(st, "tri-test"), "mt");
    assert_string_equal(rtl_settings_get(st, "offset"), "fixed");
    assert_int_equal(rtl_settings_set(st, "tri-test", "woop"), RTL_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(rtl_get_error_message(), "mt, watertight"));
    assert_int_equal(rtl_settings_set(st, "offset", "none"), RTL_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(rtl_get_error_message(), "fixed, scaled"));
    assert_int_equal(rtl_settings_set(st, "tri-test", "watertight"), RTL_ERROR_NONE);
    assert_int_equal(rtl_settings_set(st, "offset", "scaled"), RTL_ERROR_NONE);
    assert_string_equal(rtl_settings_get(st, "tri-test"), "watertight");
    assert_string_equal(rtl_settings_get(st, "offset"), "scaled");
    rtl_settings_release(st);
}

static rtl_image *render_setting(rtl_scene *s, const char *key, const char *value)
{
    rtl_settings *st = rtl_settings_new();
    assert_int_equal(rtl_settings_set(st, key, value), RTL_ERROR_NONE);
    rtl_image *img = rtl_render(s, 0, st);
    rtl_settings_release(st);
    assert_non_null(img);
    return img;
}

static void watertight_renders_what_moller_trumbore_renders_away_from_edges(void **state)
{
    (void)state;
    rtl_scene *s = load_fixture();
    rtl_image *mt = render_setting(s, "tri-test", "mt"), *wt = render_setting(s, "tri-test", "watertight");
    const float *a = rtl_image_data(mt), *b = rtl_image_data(wt);
    int same = 0;
    for (int i = 0; i < 8 * 8 * 3; i++)
        same += fabsf(a[i] - b[i]) <= 1e-3f * (1.0f + fabsf(a[i]));
    assert_true(same >= 8 * 8 * 3 - 3);
    rtl_image_release(mt);
    rtl_image_release(wt);
    rtl_scene_release(s);
}

/* A lit, tilted floor 1e5 units from the origin, where a float's ulp is 0.008 and
 * the default ShadowRayEpsilon of 1e-3 is smaller than the hit point's
 * error: the fixed offset puts shadow rays under the floor. */
static void scaled_offset_keeps_a_far_floor_free_of_shadow_acne(void **state)
{
    (void)state;
    const char *cam = "\"Camera\": {\"_id\": \"1\", \"Position\": \"100000 100000 100010\", \"Gaze\": \"0 0 -1\","
                      " \"Up\": \"0 1 0\", \"NearPlane\": \"-1 1 -1 1\", \"NearDistance\": \"1\","
                      " \"ImageResolution\": \"8 8\", \"ImageName\": \"t.png\"}";
    const char *lights = "\"AmbientLight\": \"0 0 0\", \"PointLight\": {\"Position\": \"100000 100000 100005\","
                         " \"Intensity\": \"1000 1000 1000\"}";
    const char *verts = "\"_data\": \"99950 99950 99997.3 100050 99950 100001.9 100000 100050 100003.1\"";
    const char *objects = "\"Triangle\": {\"Material\": \"1\", \"Indices\": \"1 2 3\"}";
    rtl_scene *s = rtl_scene_load(fixture_scene_lit(cam, lights, MATERIALS_OK, verts, objects));
    assert_non_null(s);
    rtl_image *fixed = render_setting(s, "offset", "fixed"), *scaled = render_setting(s, "offset", "scaled");
    int dark_fixed = 0, dark_scaled = 0;
    for (int i = 0; i < 8 * 8; i++) {
        dark_fixed += rtl_image_data(fixed)[3 * i] == 0.0f;
        dark_scaled += rtl_image_data(scaled)[3 * i] == 0.0f;
    }
    assert_true(dark_fixed > 8); /* the acne the stability table counts */
    assert_int_equal(dark_scaled, 0);
    rtl_image_release(fixed);
    rtl_image_release(scaled);
    rtl_scene_release(s);
}

/* The red of pixel (4, 4) of the 8 x 8 scene `text`, rendered with the
 * default settings. */
static float centre_red(const char *text)
{
    rtl_scene *s = rtl_scene_load(fixture_write(fixture_dir(), "scene.json", text, strlen(text)));
    assert_non_null(s);
    rtl_image *img = rtl_render(s, 0, NULL);
    assert_non_null(img);
    float red = rtl_image_data(img)[(4 * 8 + 4) * 3];
    rtl_image_release(img);
    rtl_scene_release(s);
    return red;
}

/* A glass box seen face on, lit by ambient light alone over a black
 * background: every path through it ends in the background or at a hit
 * from inside, so the pixel is the front face's ambient term exactly,
 * unless inside hits add local light (they must not: the course's renders
 * add none there). */
static void glass_mesh_adds_no_local_light_at_hits_met_from_inside(void **state)
{
    (void)state;
    const char *mat = "\"Material\": {\"_id\": \"1\", \"_type\": \"dielectric\", \"AmbientReflectance\": \"1 1 1\","
                      " \"DiffuseReflectance\": \"1 1 1\", \"RefractionIndex\": \"1.5\"}";
    const char *verts = "\"_data\": \"-1 -1 -2  1 -1 -2  1 1 -2  -1 1 -2  -1 -1 -3  1 -1 -3  1 1 -3  -1 1 -3\"";
    const char *box = "\"Mesh\": {\"Material\": \"1\", \"Faces\": {\"_data\": \"1 2 3 1 3 4  6 5 8 6 8 7"
                      "  5 1 4 5 4 8  2 6 7 2 7 3  4 3 7 4 7 8  5 6 2 5 2 1\"}}";
    char text[4096];
    snprintf(text, sizeof text,
             "{\"Scene\": {\"BackgroundColor\": \"0 0 0\", \"Cameras\": {" CAMERA_OK "},"
             " \"Lights\": {\"AmbientLight\": \"10 10 10\"}, \"Materials\": {%s}, \"VertexData\": {%s},"
             " \"Objects\": {%s}}}",
             mat, verts, box);
    assert_float_equal(centre_red(text), 10.0f, 1e-4f);
}

/* A glass slab seen face on whose far face is wound the wrong way (its
 * normal points into the slab), before a white backdrop lit by ambient
 * light: the ray refracts from its own medium into the face's, so at the
 * far face it goes from glass into glass, with no reflection, and the
 * pixel is the backdrop's 200 times the near face's transmittance, 1 -
 * ((1.5 - 1) / (1.5 + 1))^2 = 0.96, exactly; taking the far face as met
 * from air would reflect 4 % there too (184.3 and some). */
static void a_face_wound_the_wrong_way_inside_glass_leads_from_glass_into_glass(void **state)
{
    (void)state;
    const char *mats = "\"Material\": [{\"_id\": \"1\", \"_type\": \"dielectric\", \"AmbientReflectance\": \"0 0 0\","
                       " \"DiffuseReflectance\": \"0 0 0\", \"SpecularReflectance\": \"0 0 0\", \"RefractionIndex\": \"1.5\"},"
                       " {\"_id\": \"2\", \"AmbientReflectance\": \"1 1 1\", \"DiffuseReflectance\": \"0 0 0\","
                       " \"SpecularReflectance\": \"0 0 0\"}]";
    const char *verts = "\"_data\": \"-1 -1 -2  1 -1 -2  1 1 -2  -1 1 -2  -1 -1 -3  1 -1 -3  1 1 -3  -1 1 -3"
                        "  -2 -2 -5  2 -2 -5  2 2 -5  -2 2 -5\"";
    const char *objs = "\"Mesh\": [{\"Material\": \"1\", \"Faces\": {\"_data\": \"1 2 3 1 3 4  5 6 7 5 7 8\"}},"
                       " {\"Material\": \"2\", \"Faces\": {\"_data\": \"9 10 11 9 11 12\"}}]";
    char text[4096];
    snprintf(text, sizeof text,
             "{\"Scene\": {\"BackgroundColor\": \"0 0 0\", \"MaxRecursionDepth\": \"5\", \"Cameras\": {\"Camera\":"
             " {\"Position\": \"0 0 0\", \"Gaze\": \"0 0 -1\", \"Up\": \"0 1 0\", \"NearPlane\": \"-0.01 0.01 -0.01 0.01\","
             " \"NearDistance\": \"1\", \"ImageResolution\": \"8 8\", \"ImageName\": \"t.png\"}},"
             " \"Lights\": {\"AmbientLight\": \"200 200 200\"}, \"Materials\": {%s}, \"VertexData\": {%s},"
             " \"Objects\": {%s}}}",
             mats, verts, objs);
    assert_float_equal(centre_red(text), 200.0f * 0.96f, 1e-3f);
}

static void unsupported_element_stops_the_render_unless_allowed(void **state)
{
    (void)state;
    const char *camera = "\"Camera\": {\"Position\": \"0 0 0\", \"Gaze\": \"0 0 -1\", \"Up\": \"0 1 0\","
                         " \"NearPlane\": \"-1 1 -1 1\", \"NearDistance\": \"1\", \"ImageResolution\": \"4 4\","
                         " \"ImageName\": \"a.png\", \"Handedness\": \"left\"}";
    rtl_scene *s = rtl_scene_load(fixture_scene_lit(camera, LIGHTS_OK, MATERIALS_OK, VERTICES_OK, OBJECTS_OK));
    assert_non_null(s);
    assert_null(rtl_render(s, 0, NULL));
    assert_int_equal(rtl_get_error(), RTL_ERROR_UNSUPPORTED);
    assert_non_null(strstr(rtl_get_error_message(), "Scene.Cameras.Camera.Handedness: not supported: a left-handed"));
    assert_int_equal(rtl_scene_commit(s, NULL), RTL_ERROR_UNSUPPORTED);
    rtl_settings *st = rtl_settings_new();
    assert_int_equal(rtl_settings_set(st, "allow-unsupported", "on"), RTL_ERROR_NONE);
    rtl_image *img = rtl_render(s, 0, st);
    assert_non_null(img);
    rtl_image_release(img);
    rtl_settings_release(st);
    rtl_scene_release(s);
}

/* A mesh drawn three times: itself, rotated, and mirrored and scaled. */
static rtl_scene *instanced_fixture(void)
{
    static const char text[] =
        "{\"Scene\": {\"Cameras\": {\"Camera\": {\"Position\": \"0 0 4\", \"Gaze\": \"0 0 -1\", \"Up\": \"0 1 0\","
        " \"NearPlane\": \"-0.5 0.7 -0.6 0.6\", \"NearDistance\": \"1\", \"ImageResolution\": \"48 48\", \"ImageName\": \"i.png\"}},"
        " \"Lights\": {\"AmbientLight\": \"25 25 25\", \"PointLight\": {\"Position\": \"2 3 5\","
        " \"Intensity\": \"4000 4000 4000\"}}, \"Materials\": {" MATERIALS_OK "},"
        " \"Transformations\": {\"Rotation\": {\"_id\": \"1\", \"_data\": \"40 1 1 0\"},"
        " \"Scaling\": {\"_id\": \"1\", \"_data\": \"-0.5 1.5 1\"}, \"Translation\": {\"_id\": \"1\", \"_data\": \"1.5 0 0\"}},"
        " \"VertexData\": {\"_data\": \"-1 -1 0  1 -1 0  0 1 0.5  0 0 -1\"},"
        " \"Objects\": {\"Mesh\": {\"_id\": \"1\", \"Material\": \"1\", \"_shadingMode\": \"smooth\","
        " \"Faces\": {\"_data\": \"1 2 3 1 4 2 2 4 3 3 4 1\"}},"
        " \"MeshInstance\": [{\"_baseMeshId\": \"1\", \"Transformations\": \"r1 t1\"},"
        " {\"_baseMeshId\": \"1\", \"Transformations\": \"s1\", \"_resetTransform\": \"true\"}]}}}";
    rtl_scene *s = rtl_scene_load(fixture_write(fixture_dir(), "inst.json", text, strlen(text)));
    assert_non_null(s);
    return s;
}

static void shared_and_flattened_instances_render_the_same_image(void **state)
{
    (void)state;
    rtl_scene *s = instanced_fixture();
    rtl_image *shared = render_setting(s, "instances", "shared"), *flat = render_setting(s, "instances", "flatten");
    size_t n = 48 * 48 * 3, differ = 0, lit = 0;
    for (size_t i = 0; i < n; i++) {
        differ += rtl_to_byte(rtl_image_data(shared)[i]) != rtl_to_byte(rtl_image_data(flat)[i]);
        lit += rtl_image_data(shared)[i] > 30.0f;
    }
    assert_true(lit > n / 8);
    assert_true(differ <= n / 200); /* rounding of the two ways of intersecting, at edges */
    rtl_image_release(shared);
    rtl_image_release(flat);
    rtl_scene_release(s);
}

static void stats_show_what_sharing_a_mesh_saves(void **state)
{
    (void)state;
    rtl_scene *s = instanced_fixture();
    rtl_settings *st = rtl_settings_new();
    rtl_settings_set(st, "accel", "bvh-sah");
    assert_int_equal(rtl_scene_commit(s, st), RTL_ERROR_NONE);
    double stored = stat_of(s, "geometry.stored_triangles"), bytes = stat_of(s, "accel.bytes");
    assert_true(stat_of(s, "geometry.triangles") == 12 && stored == 4);
    rtl_settings_set(st, "instances", "flatten");
    assert_int_equal(rtl_scene_commit(s, st), RTL_ERROR_NONE);
    assert_true(stat_of(s, "geometry.stored_triangles") == 12);
    assert_true(stat_of(s, "accel.bytes") > bytes);
    rtl_settings_release(st);
    rtl_scene_release(s);
}

/* A NaN or infinite sample neither poisons its pixel's mean nor passes
 * unseen: it is counted, in the pixel and then in the image, and taken
 * as black. */
static void a_nonfinite_sample_is_counted_and_taken_as_black(void **state)
{
    (void)state;
    rtl_pixel_sums ps = {0};
    rtl_pixel_add(&ps, v3(NAN, 1, 1), RTL_MOMENTS_VARIANCE);
    rtl_pixel_add(&ps, v3(4, 2, INFINITY), RTL_MOMENTS_VARIANCE);
    rtl_pixel_add(&ps, v3(3, 3, 3), RTL_MOMENTS_VARIANCE);
    assert_int_equal(ps.nonfinite, 2);
    assert_int_equal(ps.n, 3);
    struct rtl_image *img = rtl_image_alloc(1, 1);
    rtl_pixel_store(img, 0, 0, &ps);
    assert_true(img->data[0] == 1.0f && img->data[1] == 1.0f && img->data[2] == 1.0f);
    assert_int_equal(rtl_image_nonfinite_samples(img), 2);
    rtl_image_release(img);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(image_is_identical_for_every_thread_count),
        cmocka_unit_test(unlit_surface_shows_ambient_reflectance_times_ambient_light),
        cmocka_unit_test(ray_that_hits_nothing_gets_the_background_color),
        cmocka_unit_test(unknown_accelerator_lists_the_valid_ones),
        cmocka_unit_test(unknown_setting_is_rejected),
        cmocka_unit_test(invalid_thread_count_is_rejected),
        cmocka_unit_test(camera_index_out_of_range_is_an_error),
        cmocka_unit_test(png_and_exr_are_chosen_by_extension),
        cmocka_unit_test(exr_written_on_several_threads_is_the_file_one_thread_writes),
        cmocka_unit_test(failed_write_leaves_the_target_and_no_temporary),
        cmocka_unit_test(write_into_a_missing_folder_is_an_io_error),
        cmocka_unit_test(write_replaces_an_existing_image_whole),
        cmocka_unit_test(written_image_gets_the_usual_file_permissions),
        cmocka_unit_test(resampling_interpolates_between_pixel_centres_and_clamps_at_the_edges),
        cmocka_unit_test(stats_count_one_primary_ray_per_pixel),
        cmocka_unit_test(render_stats_appear_only_after_a_render_with_stats_on),
        cmocka_unit_test(auto_names_its_choice_and_reason),
        cmocka_unit_test(auto_counts_planes_under_render_packets),
        cmocka_unit_test(auto_names_the_planes_outside_its_tree),
        cmocka_unit_test(coincident_planes_show_the_first_of_them),
        cmocka_unit_test(bench_hits_and_checksum_agree_across_accelerators),
        cmocka_unit_test(culling_and_build_settings_are_validated),
        cmocka_unit_test(culling_primary_drops_a_triangle_seen_from_behind),
        cmocka_unit_test(robustness_settings_default_to_the_course_rules),
        cmocka_unit_test(watertight_renders_what_moller_trumbore_renders_away_from_edges),
        cmocka_unit_test(scaled_offset_keeps_a_far_floor_free_of_shadow_acne),
        cmocka_unit_test(glass_mesh_adds_no_local_light_at_hits_met_from_inside),
        cmocka_unit_test(a_face_wound_the_wrong_way_inside_glass_leads_from_glass_into_glass),
        cmocka_unit_test(unsupported_element_stops_the_render_unless_allowed),
        cmocka_unit_test(shared_and_flattened_instances_render_the_same_image),
        cmocka_unit_test(stats_show_what_sharing_a_mesh_saves),
        cmocka_unit_test(a_nonfinite_sample_is_counted_and_taken_as_black),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
