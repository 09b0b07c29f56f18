#include "accel/accel.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "accel/registry.h"
#include "util/error.h"

static const rtl_accel_type *const registry[] = {
    &rtl_accel_naive, &rtl_accel_mesh_aabb, &rtl_accel_bvh_median, &rtl_accel_bvh_sah, &rtl_accel_bvh_lbvh,
    &rtl_accel_bvh_sbvh,
#ifdef RTL_HAVE_WIDE
    &rtl_accel_bvh_wide, &rtl_accel_bvh_wide_sbvh, &rtl_accel_bvh_wide_q,
#endif
    &rtl_accel_grid,
    &rtl_accel_kdtree,
#ifdef RTL_HAVE_EMBREE
    &rtl_accel_embree,
#endif
    &rtl_accel_auto,
};
enum { NTYPES = sizeof registry / sizeof registry[0] };

int rtl_accel_type_count(void) { return NTYPES; }

const rtl_accel_type *rtl_accel_type_at(int index) { return index >= 0 && index < NTYPES ? registry[index] : NULL; }

const rtl_accel_type *rtl_accel_find(const char *name)
{
    char valid[512] = "";
    for (int i = 0; i < NTYPES; i++) {
        if (name && !strcmp(name, registry[i]->name))
            return registry[i];
        strncat(valid, i ? ", " : "", sizeof valid - strlen(valid) - 1);
        strncat(valid, registry[i]->name, sizeof valid - strlen(valid) - 1);
    }
    rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "unknown accelerator '%s' (valid: %s)", name ? name : "(null)", valid);
    return NULL;
}

/* Meshes that a one-level tree would merge: those drawn without a
 * transform (a file's loose triangles are in the top tree either way). */
static uint32_t world_meshes(const rtl_geometry *g)
{
    uint32_t n = 0;
    for (uint32_t i = 0; i < g->ninstances; i++)
        n += g->instances[i].xform < 0 && !g->meshes[g->instances[i].mesh].loose;
    return n;
}

/* levels auto: one tree over the world's triangles, or a tree per mesh
 * under a tree of instances, whichever costs less by the SAH. One tree
 * usually does where meshes overlap (low_poly_smooth); where a mesh of a
 * few large triangles surrounds the others (scienceTree's ground), no
 * split of their centroids separates them and two levels do. Both are
 * built, only where there are meshes to merge. */
static void *build_levels(const rtl_accel_type *type, const rtl_geometry *g, const rtl_build_options *opt,
                          char *note, size_t note_size)
{
    rtl_build_options one = *opt, two = *opt;
    one.levels = RTL_LEVELS_1, two.levels = RTL_LEVELS_2;
    /* One tree over the world would be rebuilt whenever any mesh changed,
     * and a lone mesh's triangles would have no tree of their own to keep. */
    if (opt->levels == RTL_LEVELS_AUTO && type->uses & RTL_USES_LEVELS && opt->reuse && opt->reuse->sequence &&
        world_meshes(g) > 0) {
        size_t len = strlen(note);
        snprintf(note + len, note_size - len, "%s%s levels auto: 2 (a sequence rebuilt per mesh)", len ? "; " : "",
                 type->name);
        return type->build(g, &two);
    }
    if (opt->levels != RTL_LEVELS_AUTO || !(type->uses & RTL_USES_LEVELS) || world_meshes(g) < 2)
        return type->build(g, opt->levels == RTL_LEVELS_2 ? &two : &one);
    void *a = type->build(g, &one), *b = a ? type->build(g, &two) : NULL;
    if (!b) {
        type->release(a);
        return NULL;
    }
    rtl_accel_stats sa, sb;
    type->stats(a, g, &sa);
    type->stats(b, g, &sb);
    int keep_two = sb.sah_cost < sa.sah_cost;
    type->release(keep_two ? a : b);
    size_t len = strlen(note);
    snprintf(note + len, note_size - len, "%s%s levels auto: %s (SAH cost %.3g, against %.3g for %s)",
             len ? "; " : "", type->name, keep_two ? "2" : "1", keep_two ? sb.sah_cost : sa.sah_cost,
             keep_two ? sa.sah_cost : sb.sah_cost, keep_two ? "one tree" : "two levels");
    return keep_two ? b : a;
}

rtl_accel *rtl_accel_build(const rtl_accel_type *type, const rtl_geometry *g, const rtl_build_options *opt)
{
    rtl_accel *a = calloc(1, sizeof *a);
    if (!a) {
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory building accelerator %s", type->name);
        return NULL;
    }
    if (type->choose)
        type = type->choose(g, opt, a->note, sizeof a->note);
    a->type = type;
    a->geom = g;
    if (opt->reuse) {
        /* Trees are taken only from a structure of the same kind. */
        if (opt->reuse->prev && opt->reuse->prev->type != type)
            opt->reuse->prev = NULL;
        opt->reuse->whole = !(type->uses & RTL_REUSES_TREES);
        size_t len = strlen(a->note);
        if (opt->reuse->whole)
            snprintf(a->note + len, sizeof a->note - len, "%s%s keeps no mesh trees from frame to frame: built whole",
                     len ? "; " : "", type->name);
        else if (opt->reuse->policy == RTL_REBUILD_REFIT && type->no_refit)
            snprintf(a->note + len, sizeof a->note - len, "%s%s cannot refit (%s): changed meshes rebuilt",
                     len ? "; " : "", type->name, type->no_refit);
    }
    if (!(a->impl = build_levels(type, g, opt, a->note, sizeof a->note))) {
        free(a);
        return NULL;
    }
    a->q = (rtl_queries){type->closest, type->any, NULL, NULL};
    if (type->bind)
        type->bind(a->impl, &a->q);
    return a;
}

void rtl_accel_release(rtl_accel *accel)
{
    if (!accel)
        return;
    accel->type->release(accel->impl);
    free(accel);
}

/* The planes, after the structure's closest hit (found or not). */
static int planes_closest(const rtl_geometry *g, const rtl_ray *r, const rtl_query *q, int found, rtl_hit *hit)
{
    uint32_t base = g->ntris + g->nspheres;
    for (uint32_t i = 0; i < g->nplanes; i++) {
        rtl_real t;
        /* Strictly closer only: on a tie the bounded primitive (lower id) wins. */
        if (rtl_plane_intersect(&g->planes[i], r, q->tmin, found ? hit->t : q->tmax, &t)) {
            *hit = (rtl_hit){t, RTL_R(0.0), RTL_R(0.0), base + i, RTL_NO_INST};
            found = 1;
        }
    }
    RTL_COUNT(q->counters, prim_tests, g->nplanes);
    return found;
}

/* Out of line, so that without planes rtl_accel_closest keeps no frame
 * and its call of the structure is a jump: a single ray's way to the walk
 * is one frame shorter. */
static __attribute__((noinline)) int closest_and_planes(const rtl_accel *a, const rtl_ray *r, const rtl_query *q,
                                                        rtl_hit *hit)
{
    return planes_closest(a->geom, r, q, a->q.closest(a->impl, a->geom, r, q, hit), hit);
}

int rtl_accel_closest(const rtl_accel *a, const rtl_ray *r, const rtl_query *q, rtl_hit *hit)
{
    if (a->geom->nplanes)
        return closest_and_planes(a, r, q, hit);
    return a->q.closest(a->impl, a->geom, r, q, hit);
}

static int planes_any(const rtl_geometry *g, const rtl_ray *r, const rtl_query *q)
{
    rtl_real t;
    for (uint32_t i = 0; i < g->nplanes; i++)
        if (rtl_plane_intersect(&g->planes[i], r, q->tmin, q->tmax, &t)) {
            RTL_COUNT(q->counters, prim_tests, i + 1);
            return 1;
        }
    RTL_COUNT(q->counters, prim_tests, g->nplanes);
    return 0;
}

int rtl_accel_any(const rtl_accel *a, const rtl_ray *r, const rtl_query *q)
{
    if (a->geom->nplanes && planes_any(a->geom, r, q))
        return 1;
    return a->q.any(a->impl, a->geom, r, q) != 0;
}

unsigned rtl_accel_closest_n(const rtl_accel *a, const rtl_ray *rays, unsigned active, const rtl_query *q,
                             rtl_hit *hits)
{
    unsigned found = 0;
    if (a->q.closest_n) {
        found = a->q.closest_n(a->impl, a->geom, rays, active, q, hits);
    } else {
        for (unsigned m = active; m; m &= m - 1) {
            int i = __builtin_ctz(m);
            found |= (unsigned)a->q.closest(a->impl, a->geom, &rays[i], q, &hits[i]) << i;
        }
    }
    if (a->geom->nplanes)
        for (unsigned m = active; m; m &= m - 1) {
            int i = __builtin_ctz(m);
            found |= (unsigned)planes_closest(a->geom, &rays[i], q, found >> i & 1, &hits[i]) << i;
        }
    return found;
}

unsigned rtl_accel_any_n(const rtl_accel *a, const rtl_ray *rays, unsigned active, const rtl_query *q)
{
    unsigned hit = 0;
    if (a->geom->nplanes)
        for (unsigned m = active; m; m &= m - 1) {
            int i = __builtin_ctz(m);
            hit |= (unsigned)planes_any(a->geom, &rays[i], q) << i;
        }
    active &= ~hit;
    if (a->q.any_n && active)
        return hit | a->q.any_n(a->impl, a->geom, rays, active, q);
    for (unsigned m = active; m; m &= m - 1) {
        int i = __builtin_ctz(m);
        hit |= (unsigned)a->q.any(a->impl, a->geom, &rays[i], q) << i;
    }
    return hit;
}
