/* auto: the simplest structure that serves the scene. Below a handful of
 * bounded primitives a hierarchy costs more than it saves (docs/
 * accelerators.md has the measurement behind the threshold). */
#include <stdio.h>

#include "accel/registry.h"

enum { NAIVE_MAX_PRIMS = 16 };

static const rtl_accel_type *auto_choose(const rtl_geometry *g, char *note, size_t n)
{
    uint32_t bounded = g->ntris + g->nspheres;
    const rtl_accel_type *t = bounded <= NAIVE_MAX_PRIMS ? &rtl_accel_naive : &rtl_accel_bvh_sah;
    snprintf(note, n, "auto chose %s: %u bounded primitives (%s %d)", t->name, bounded,
             t == &rtl_accel_naive ? "at most" : "more than", NAIVE_MAX_PRIMS);
    return t;
}

const rtl_accel_type rtl_accel_auto = {
    .name = "auto",
    .description = "naive for a handful of primitives, bvh-sah otherwise; says which and why",
    .choose = auto_choose,
};
