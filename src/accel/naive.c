/* naive: every ray against every primitive, carried into each instance's
 * space in turn. The reference the others are checked against, and the
 * baseline of every ablation table. */
#include "accel/prim.h"
#include "accel/registry.h"

static void *naive_build(const rtl_geometry *g, const rtl_build_options *opt)
{
    (void)g;
    (void)opt;
    static const char nothing_to_build;
    return (void *)&nothing_to_build;
}

static int naive_closest(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q, rtl_hit *hit)
{
    (void)impl;
    int found = 0;
    for (uint32_t i = 0; i < g->ninstances; i++)
        found = rtl_instance_closest(g, i, r, q, found, hit);
    for (uint32_t i = 0; i < g->nspheres; i++)
        found |= rtl_sphere_closest(g, i, r, q, found, hit);
    RTL_COUNT(q->counters, prim_tests, g->ntris + g->nspheres);
    return found;
}

static int naive_any(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q)
{
    (void)impl;
    uint64_t tests = 0;
    int hit = 0;
    for (uint32_t i = 0; i < g->ninstances && !hit; i++)
        hit = rtl_instance_any(g, i, r, q, &tests);
    for (uint32_t i = 0; i < g->nspheres && !hit; i++, tests++)
        hit = rtl_sphere_any(g, i, r, q);
    RTL_COUNT(q->counters, prim_tests, tests);
    return hit;
}

static void naive_stats(const void *impl, const rtl_geometry *g, rtl_accel_stats *out)
{
    (void)impl;
    /* One "leaf" holding everything: every ray tests every primitive. */
    double n = g->ntris + g->nspheres;
    *out = (rtl_accel_stats){.leaves = 1, .mean_leaf_prims = n, .max_leaf_prims = n, .sah_cost = n};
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
