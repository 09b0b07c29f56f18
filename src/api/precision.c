#include "api/precision.h"

#include <stdio.h>
#include <string.h>

#include "util/error.h"

/* librtlab_double's functions, as api/double_names.h renamed them. */
void *rtld_scene_load(const char *path);
void *rtld_scene_load_next(void *prev, const char *path);
void rtld_scene_release(void *scene);
rtl_error rtld_scene_commit(void *scene, const void *settings);
rtl_image *rtld_render(void *scene, int camera, const void *settings);
rtl_image *rtld_render_region(void *scene, int camera, const void *settings, int x0, int y0, int x1, int y1);
rtl_image *rtld_render_heatmap(void *scene, int camera, const void *settings, const char *what, double *top);
rtl_error rtld_bench(void *scene, int camera, const void *settings, double min_seconds, rtl_bench_result *r);
double rtld_scene_build_ms(const void *scene);
double rtld_scene_layout_ms(const void *scene);
const char *rtld_scene_accel_note(const void *scene);
int rtld_scene_stat_count(const void *scene);
const char *rtld_scene_stat_name(const void *scene, int i);
double rtld_scene_stat_value(const void *scene, int i);
double rtld_scene_progress(const void *scene);
void rtld_scene_cancel(void *scene);
int rtld_scene_reused(const void *scene);
double rtld_scene_reused_ms(const void *scene);
void *rtld_settings_new(void);
rtl_error rtld_settings_set(void *settings, const char *key, const char *value);
void rtld_settings_release(void *settings);
rtl_error rtld_get_error(void);
const char *rtld_get_error_message(void);
int rtld_accel_count(void);
const char *rtld_accel_name(int i);

const rtl_double_core rtl_double = {
    rtld_scene_load,      rtld_scene_load_next,  rtld_scene_release,    rtld_scene_commit,
    rtld_render,          rtld_render_region,    rtld_render_heatmap,   rtld_bench,            rtld_scene_build_ms,
    rtld_scene_layout_ms, rtld_scene_accel_note, rtld_scene_stat_count, rtld_scene_stat_name,
    rtld_scene_stat_value, rtld_scene_progress,  rtld_scene_cancel,     rtld_scene_reused,
    rtld_scene_reused_ms,
};

rtl_error rtl_twin_fail(void)
{
    rtl_error code = rtld_get_error();
    return rtl_fail(code ? code : RTL_ERROR_INVALID_ARGUMENT, "%s", rtld_get_error_message());
}

void *rtl_twin(struct rtl_scene *s)
{
    if (!s->twin && !(s->twin = rtld_scene_load(s->path)))
        rtl_twin_fail();
    return s->twin;
}

int rtl_twin_next(struct rtl_scene *prev, struct rtl_scene *s)
{
    if (!prev || !prev->twin)
        return 1;
    if (!(s->twin = rtld_scene_load_next(prev->twin, s->path)))
        rtl_twin_fail();
    return s->twin != NULL;
}

/* What the double core builds, comma-separated, for the refusal below. */
static void double_accels(char *out, size_t n)
{
    out[0] = '\0';
    for (int i = 0; i < rtld_accel_count(); i++) {
        strncat(out, i ? ", " : "", n - strlen(out) - 1);
        strncat(out, rtld_accel_name(i), n - strlen(out) - 1);
    }
}

void *rtl_twin_settings(const struct rtl_settings *st)
{
    void *d = rtld_settings_new();
    if (!d) {
        rtl_twin_fail();
        return NULL;
    }
    for (int i = 0; rtl_settings_key(i); i++) {
        const char *key = rtl_settings_key(i);
        if (!rtld_settings_set(d, key, rtl_settings_get(st, key)))
            continue;
        rtld_settings_release(d);
        if (strcmp(key, "accel"))
            rtl_twin_fail();
        else {
            char valid[512];
            double_accels(valid, sizeof valid);
            rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "precision double: accel '%s' runs in float only (SIMD kernels or "
                     "Embree); double has: %s", rtl_settings_get(st, key), valid);
        }
        return NULL;
    }
    return d;
}

void rtl_twin_settings_release(void *settings) { rtld_settings_release(settings); }
