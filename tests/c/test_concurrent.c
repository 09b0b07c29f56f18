/* Several renders in one process at once, as the Python harness's threads
 * and a Dask worker with more than one thread make them: four different
 * scenes, each under a structure of its own, rendered by four threads
 * together give the bytes each gives alone. Handles are per thread; the
 * library keeps no state between them but what rtlab.h says is shared.
 * `make test-tsan` runs this under ThreadSanitizer (docs/architecture.md,
 * "What is thread-safe"). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtlab.h"

enum { JOBS = 4 };

typedef struct job {
    const char *scene, *accel, *spp;
    float *alone; /* its image rendered with nothing else running */
    size_t n;
    int same;     /* the concurrent render's bytes are alone's */
    char error[256];
} job;

static float *render_copy(const job *j, size_t *n, char *error, size_t cap)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/experiments/scenes/%s", RTLAB_SOURCE_ROOT, j->scene);
    rtl_scene *s = rtl_scene_load(path);
    rtl_settings *st = rtl_settings_new();
    float *out = NULL;
    if (s && st && !rtl_settings_set(st, "accel", j->accel) && !rtl_settings_set(st, "threads", "2") &&
        (!j->spp || !rtl_settings_set(st, "spp", j->spp))) {
        rtl_image *img = rtl_render(s, 0, st);
        if (img) {
            *n = (size_t)rtl_image_width(img) * rtl_image_height(img) * 3;
            if ((out = malloc(*n * sizeof *out)))
                memcpy(out, rtl_image_data(img), *n * sizeof *out);
            rtl_image_release(img);
        }
    }
    if (!out)
        snprintf(error, cap, "%s with %s: %s", j->scene, j->accel, rtl_get_error_message());
    rtl_settings_release(st);
    rtl_scene_release(s);
    return out;
}

static void *run(void *arg)
{
    job *j = arg;
    size_t n = 0;
    float *img = render_copy(j, &n, j->error, sizeof j->error);
    j->same = img && n == j->n && !memcmp(img, j->alone, n * sizeof *img);
    free(img);
    return NULL;
}

static const char *wide_or_median(void)
{
    for (int i = 0; i < rtl_accel_count(); i++)
        if (!strcmp(rtl_accel_name(i), "bvh-wide"))
            return "bvh-wide";
    return "bvh-median";
}

static void four_scenes_rendered_at_once_give_the_images_each_gives_alone(void **state)
{
    (void)state;
    job jobs[JOBS] = {{.scene = "demo_small.json", .accel = "bvh-sah"},
                      {.scene = "demo_sampled.json", .accel = wide_or_median(), .spp = "4"},
                      {.scene = "adaptive_slit.json", .accel = "grid", .spp = "2"},
                      {.scene = "degenerate_smooth.json", .accel = "kdtree"}};
    for (int i = 0; i < JOBS; i++) {
        jobs[i].alone = render_copy(&jobs[i], &jobs[i].n, jobs[i].error, sizeof jobs[i].error);
        if (!jobs[i].alone)
            fail_msg("alone: %s", jobs[i].error);
    }
    /* A few rounds, so that loads, builds and renders overlap every way. */
    for (int round = 0; round < 3; round++) {
        pthread_t t[JOBS];
        for (int i = 0; i < JOBS; i++)
            assert_int_equal(pthread_create(&t[i], NULL, run, &jobs[i]), 0);
        for (int i = 0; i < JOBS; i++)
            assert_int_equal(pthread_join(t[i], NULL), 0);
        for (int i = 0; i < JOBS; i++)
            if (!jobs[i].same)
                fail_msg("round %d: %s with %s: %s", round, jobs[i].scene, jobs[i].accel,
                         jobs[i].error[0] ? jobs[i].error : "other bytes than alone");
    }
    for (int i = 0; i < JOBS; i++)
        free(jobs[i].alone);
}

typedef struct write_job {
    rtl_image *img;
    char path[512];
    unsigned char *alone; /* the file written with nothing else running */
    long n;
    int same;
} write_job;

static unsigned char *written(const write_job *w, long *n)
{
    unsigned char *b = NULL;
    FILE *f = rtl_image_write(w->img, w->path) ? NULL : fopen(w->path, "rb");
    if (f && !fseek(f, 0, SEEK_END) && (*n = ftell(f)) > 0 && (b = malloc((size_t)*n))) {
        rewind(f);
        if (fread(b, 1, (size_t)*n, f) != (size_t)*n)
            free(b), b = NULL;
    }
    if (f)
        fclose(f);
    return b;
}

static void *write_one(void *arg)
{
    write_job *w = arg;
    long n = 0;
    unsigned char *b = written(w, &n);
    w->same = b && n == w->n && !memcmp(b, w->alone, (size_t)n);
    free(b);
    return NULL;
}

/* Four images written at once, two as EXR (each file's chunks deflated on
 * threads of its own) and two as PNG: each file is the one written alone. */
static void four_images_written_at_once_are_the_files_each_writes_alone(void **state)
{
    (void)state;
    char dir[] = "/tmp/rtlab-concurrent-XXXXXX";
    assert_non_null(mkdtemp(dir));
    write_job jobs[JOBS];
    for (int i = 0; i < JOBS; i++) {
        const int w = 40 + 9 * i, h = 70 + 13 * i;
        jobs[i].img = rtl_image_new(w, h, i % 2);
        assert_non_null(jobs[i].img);
        float *rgb = rtl_image_data(jobs[i].img);
        for (int k = 0; k < w * h * 3; k++)
            rgb[k] = (float)((k * (i + 3)) % 256);
        snprintf(jobs[i].path, sizeof jobs[i].path, "%s/%d.%s", dir, i, i < 2 ? "exr" : "png");
        assert_non_null(jobs[i].alone = written(&jobs[i], &jobs[i].n));
    }
    pthread_t t[JOBS];
    for (int i = 0; i < JOBS; i++)
        assert_int_equal(pthread_create(&t[i], NULL, write_one, &jobs[i]), 0);
    for (int i = 0; i < JOBS; i++)
        assert_int_equal(pthread_join(t[i], NULL), 0);
    for (int i = 0; i < JOBS; i++) {
        if (!jobs[i].same)
            fail_msg("%s: other bytes than alone", jobs[i].path);
        remove(jobs[i].path);
        free(jobs[i].alone);
        rtl_image_release(jobs[i].img);
    }
    remove(dir);
}

/* Errors are per thread (rtlab.h): what one thread's failed call says is
 * not what another reads. */
static void *fail_to_load(void *arg)
{
    rtl_scene *s = rtl_scene_load("/nonexistent/scene.json");
    snprintf(arg, 256, "%s", s ? "" : rtl_get_error_message());
    rtl_scene_release(s);
    return NULL;
}

static void an_error_in_one_thread_is_not_another_threads(void **state)
{
    (void)state;
    char theirs[256] = "";
    rtl_settings *st = rtl_settings_new();
    assert_int_equal(rtl_settings_set(st, "accel", "no-such-structure"), RTL_ERROR_INVALID_ARGUMENT);
    pthread_t t;
    assert_int_equal(pthread_create(&t, NULL, fail_to_load, theirs), 0);
    assert_int_equal(pthread_join(t, NULL), 0);
    assert_non_null(strstr(rtl_get_error_message(), "unknown accelerator 'no-such-structure'"));
    assert_non_null(strstr(theirs, "/nonexistent/scene.json"));
    rtl_settings_release(st);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(four_scenes_rendered_at_once_give_the_images_each_gives_alone),
        cmocka_unit_test(four_images_written_at_once_are_the_files_each_writes_alone),
        cmocka_unit_test(an_error_in_one_thread_is_not_another_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
