/* naive: every ray against every primitive. The reference the others are
 * checked against, and the baseline of every ablation table. */
#include "accel/prim.h"
#include "accel/registry.h"

static void *naive_build(const struct rtl_scene *scene, const rtl_build_options *opt)
{
    (void)scene;
    (void)opt;
    static const char nothing_to_build;
    return (void *)&nothing_to_build;
}

static int naive_closest(const void *impl, const struct rtl_scene *s, const rtl_ray *r, const rtl_query *q,
                         rtl_hit *hit)
{
    (void)impl;
    int found = 0;
    uint32_t n = s->ntris + s->nspheres;
    for (uint32_t p = 0; p < n; p++)
        found |= rtl_prim_closest(s, p, r, q, found, hit);
    RTL_COUNT(q->counters, prim_tests, n);
    return found;
}

static int naive_any(const void *impl, const struct rtl_scene *s, const rtl_ray *r, const rtl_query *q)
{
    (void)impl;
    uint32_t n = s->ntris + s->nspheres, p = 0;
    while (p < n && !rtl_prim_any(s, p, r, q))
        p++;
    RTL_COUNT(q->counters, prim_tests, p < n ? p + 1 : n);
    return p < n;
}

static void naive_stats(const void *impl, const struct rtl_scene *s, rtl_accel_stats *out)
{
    (void)impl;
    /* One "leaf" holding everything: every ray tests every primitive. */
    double n = s->ntris + s->nspheres;
    *out = (rtl_accel_stats){0, 1, 0, n, n, 0, n};
}

static void naive_release(void *impl) { (void)impl; }

const rtl_accel_type rtl_accel_naive = {
    .name = "naive",
    .description = "every ray against every primitive (the reference)",
    .build = naive_build,
    .closest = naive_closest,
    .any = naive_any,
    .stats = naive_stats,
    .release = naive_release,
};
