/* precision double: librtlab's calls into librtlab_double, the same core
 * compiled with rtl_real = double (math/real.h) and its public functions
 * named rtld_* (api/double_names.h). A scene renders in double through
 * its twin: the same file loaded by the double core. Only librtlab (the
 * float core) has precision.c; the double core sees these declarations
 * and an IF_TWIN that does nothing. */
#ifndef RTL_PRECISION_H
#define RTL_PRECISION_H

#include "api/settings.h"
#include "rtlab.h"
#include "scene/scene.h"

/* The double core's entry points: its rtl_scene, rtl_settings and
 * rtl_image are its own, but rtl_image and rtl_bench_result have the same
 * layout in both cores (they hold no rtl_real), so images pass through. */
typedef struct rtl_double_core {
    void *(*scene_load)(const char *path);
    void *(*scene_load_next)(void *prev, const char *path);
    void (*scene_release)(void *scene);
    rtl_error (*scene_commit)(void *scene, const void *settings);
    rtl_image *(*render)(void *scene, int camera, const void *settings);
    rtl_image *(*render_region)(void *scene, int camera, const void *settings, int x0, int y0, int x1, int y1);
    rtl_image *(*render_heatmap)(void *scene, int camera, const void *settings, const char *what, double *top);
    rtl_error (*bench)(void *scene, int camera, const void *settings, double min_seconds, rtl_bench_result *r);
    double (*scene_build_ms)(const void *scene);
    double (*scene_layout_ms)(const void *scene);
    const char *(*scene_accel_note)(const void *scene);
    int (*scene_stat_count)(const void *scene);
    const char *(*scene_stat_name)(const void *scene, int i);
    double (*scene_stat_value)(const void *scene, int i);
    double (*scene_progress)(const void *scene);
    void (*scene_cancel)(void *scene);
    int (*scene_reused)(const void *scene);
    double (*scene_reused_ms)(const void *scene);
} rtl_double_core;

extern const rtl_double_core rtl_double;

/* In a getter: return expr, the twin's answer, while the scene's last
 * commit was the twin's. Nothing in the double core, which has no twins. */
#ifndef RTL_DOUBLE
#define IF_TWIN(s, expr)                                                                                               \
    do {                                                                                                               \
        if ((s) && (s)->twin_active)                                                                                   \
            return expr;                                                                                               \
    } while (0)
#else
#define IF_TWIN(s, expr) ((void)0)
#endif

/* s's twin, loaded on first use (NULL, with the error recorded, when the
 * double core cannot load it). */
void *rtl_twin(struct rtl_scene *s);

/* The next scene's twin when prev has one (so that a sequence in double
 * reuses its structure too); 0 with the error recorded on failure. */
int rtl_twin_next(struct rtl_scene *prev, struct rtl_scene *s);

/* The double core's settings for st (its rtl_settings; release with
 * rtl_twin_settings_release), NULL with the error recorded when st names
 * what the double core lacks (bvh-wide's SIMD kernels, Embree). */
void *rtl_twin_settings(const struct rtl_settings *st);
void rtl_twin_settings_release(void *settings);

/* Records the double core's last error as ours and returns its code. */
rtl_error rtl_twin_fail(void);

#endif
