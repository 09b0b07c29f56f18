/* auto: whichever structure gives the image soonest, by the measurements
 * in docs/accelerators.md (experiments/course_timings.sh, PHASE=total):
 *  - a handful of primitives, few of them triangles: naive (a hierarchy,
 *    or packets of triangles, cost more than they save); under render
 *    packets, only one or two primitives, planes counted, since bvh-wide's
 *    ray packets pay from three on;
 *  - more primitives than a quarter of the rays the structure will serve
 *    (a render's, times the frames of a sequence that reuses it): the
 *    linear BVH, whose build is quickest (1M triangles for one 1024x768
 *    image: layout, build and render in 426 ms, against 612 for bvh-wide);
 *  - otherwise bvh-wide, the fastest tracer, or bvh-sah off x86-64 (where
 *    the SAH build pays for itself up to a sixteenth of the rays). */
#include <stdio.h>

#include "accel/registry.h"

/* Under render wavefront a tree's packets pay from 3 primitives on: bvh-wide
 * rendered hw1 spheres 1.45x, hw2 spheres 1.18x and simple_transform 1.15x
 * faster than naive, hw1 two_spheres (2 primitives) 0.85x. Planes count:
 * every packet tests them, and naive renders the recursive way, so hw2
 * mirror_room (2 spheres, 5 planes) and hw4 tunnel_of_doom (4 planes)
 * rendered 1.3-1.5x faster with bvh-wide (docs/accelerators.md#auto). */
enum { NAIVE_MAX_PRIMS = 16, NAIVE_MAX_TRIS = 8, NAIVE_MAX_PRIMS_PACKETS = 2 };

static const rtl_accel_type *wide(void)
{
#ifdef RTL_HAVE_WIDE
    return &rtl_accel_bvh_wide;
#else
    return NULL;
#endif
}

static const rtl_accel_type *tracer(void)
{
#ifdef RTL_HAVE_WIDE
    return &rtl_accel_bvh_wide;
#else
    return &rtl_accel_bvh_sah;
#endif
}

static const rtl_accel_type *auto_choose(const rtl_geometry *g, const rtl_build_options *opt, char *note, size_t n)
{
    uint32_t bounded = g->ntris + g->nspheres;
    double per_ray = tracer() == &rtl_accel_bvh_sah ? 1.0 / 16 : 1.0 / 4;
    /* Only bvh-wide has packet queries (off x86-64, bvh-sah does not). */
    int packets = opt->packets && tracer() == wide();
    if (packets && bounded + g->nplanes <= NAIVE_MAX_PRIMS_PACKETS) {
        snprintf(note, n, "auto chose naive: %u primitives, planes counted (at most %d with packets)",
                 bounded + g->nplanes, NAIVE_MAX_PRIMS_PACKETS);
        return &rtl_accel_naive;
    }
    if (!packets && bounded <= NAIVE_MAX_PRIMS && g->ntris < NAIVE_MAX_TRIS) {
        snprintf(note, n, "auto chose naive: %u bounded primitives (at most %d), %u triangles (fewer than %d)",
                 bounded, NAIVE_MAX_PRIMS, g->ntris, NAIVE_MAX_TRIS);
        return &rtl_accel_naive;
    }
    if (opt->rays > 0 && bounded > opt->rays * per_ray) {
        snprintf(note, n, "auto chose bvh-lbvh: %u bounded primitives for about %.0f rays (more than 1/%.0f of them: "
                 "the build would cost more than the faster rays save)", bounded, opt->rays, 1 / per_ray);
        return &rtl_accel_bvh_lbvh;
    }
    const rtl_accel_type *t = tracer();
    /* Planes are outside the tree, each tested by every ray: named, so that
     * a scene of planes alone does not read as an empty one. */
    char planes[64] = "";
    if (g->nplanes)
        snprintf(planes, sizeof planes, " (and %u plane%s, tested by every ray)", g->nplanes, g->nplanes == 1 ? "" : "s");
    if (opt->rays > 0)
        snprintf(note, n, "auto chose %s: %u bounded primitives for about %.0f rays%s", t->name, bounded, opt->rays,
                 planes);
    else
        snprintf(note, n, "auto chose %s: %u bounded primitives%s", t->name, bounded, planes);
    return t;
}

const rtl_accel_type rtl_accel_auto = {
    .name = "auto",
    .description = "the structure that gives the image soonest (naive, bvh-wide or bvh-lbvh); says which and why",
    .choose = auto_choose,
};
