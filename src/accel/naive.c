/* naive: every ray against every primitive. The reference the others are
 * checked against, and the baseline of every ablation table. */
#include "accel/prim.h"
#include "accel/registry.h"

static void *naive_build(const struct rtl_scene *scene)
{
    (void)scene;
    static const char nothing_to_build;
    return (void *)&nothing_to_build;
}

static int naive_closest(const void *impl, const struct rtl_scene *s, const rtl_ray *r, float tmin, float tmax,
                         rtl_hit *hit)
{
    (void)impl;
    int found = 0;
    uint32_t n = s->ntris + s->nspheres;
    for (uint32_t p = 0; p < n; p++)
        if (rtl_prim_intersect(s, p, r, tmin, tmax, hit)) {
            tmax = hit->t;
            found = 1;
        }
    return found;
}

static int naive_any(const void *impl, const struct rtl_scene *s, const rtl_ray *r, float tmin, float tmax)
{
    (void)impl;
    rtl_hit hit;
    uint32_t n = s->ntris + s->nspheres;
    for (uint32_t p = 0; p < n; p++)
        if (rtl_prim_intersect(s, p, r, tmin, tmax, &hit))
            return 1;
    return 0;
}

static void naive_release(void *impl) { (void)impl; }

const rtl_accel_type rtl_accel_naive = {
    .name = "naive",
    .description = "every ray against every primitive (the reference)",
    .build = naive_build,
    .closest = naive_closest,
    .any = naive_any,
    .release = naive_release,
};
