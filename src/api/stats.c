#include "api/stats.h"

#include <stdio.h>
#include <stdlib.h>

#include "api/precision.h"
#include "scene/scene.h"

/* One more statistic; the list grows as the statistics name more (only
 * out of memory drops one). */
static void add(rtl_context *s, const char *name, double value)
{
    if (s->nstats == s->stats_cap) {
        int cap = s->stats_cap ? 2 * s->stats_cap : 64;
        rtl_stat *at = realloc(s->stats, (size_t)cap * sizeof *at);
        if (!at)
            return;
        s->stats = at, s->stats_cap = cap;
    }
    snprintf(s->stats[s->nstats].name, sizeof s->stats[0].name, "%s", name);
    s->stats[s->nstats++].value = value;
}

void rtl_stats_update(rtl_context *s)
{
    s->nstats = 0;
    if (s->accel) {
        rtl_accel_stats a = {0};
        s->accel->type->stats(s->accel->impl, s->geom, &a);
        add(s, "accel.build_ms", s->build_ms);
        add(s, "accel.nodes", a.nodes);
        add(s, "accel.leaves", a.leaves);
        add(s, "accel.max_depth", a.max_depth);
        add(s, "accel.mean_leaf_items", a.mean_leaf_prims);
        add(s, "accel.max_leaf_items", a.max_leaf_prims);
        add(s, "accel.bytes", a.bytes);
        if (s->geom && s->geom->ntris + s->geom->nspheres)
            add(s, "accel.bytes_per_prim", a.bytes / (s->geom->ntris + s->geom->nspheres));
        if (a.node_bytes > 0)
            add(s, "accel.node_bytes", a.node_bytes);
        add(s, "accel.sah_cost", a.sah_cost);
        if (a.simd_bits > 0)
            add(s, "accel.simd_bits", a.simd_bits);
        if (a.refs_per_prim > 0) {
            add(s, "accel.refs_per_prim", a.refs_per_prim);
            add(s, "accel.empty_leaves", a.empty_leaves);
        }
        if (s->have_reuse && !s->reuse.whole) {
            add(s, "accel.trees_kept", s->reuse.kept);
            add(s, "accel.trees_rebuilt", s->reuse.rebuilt);
            add(s, "accel.trees_refitted", s->reuse.refitted);
            add(s, "accel.trees_saved_ms", s->reuse.saved_ms);
            if (s->reuse.worst_refit > 0)
                add(s, "accel.trees_refit_cost_ratio", s->reuse.worst_refit);
        }
    }
    if (s->geom) {
        const rtl_geometry *g = s->geom;
        uint32_t transformed = 0;
        for (uint32_t i = 0; i < g->ninstances; i++)
            transformed += g->instances[i].xform >= 0;
        add(s, "geometry.triangles", g->ntris);
        add(s, "geometry.stored_triangles", g->nstored);
        add(s, "geometry.meshes", g->nmeshes);
        add(s, "geometry.transformed_instances", transformed);
        add(s, "geometry.bytes", rtl_geometry_bytes(g));
    }
    if (s->have_render_counters) {
        const rtl_counters *c = &s->render_counters;
        static const char *const kinds[RTL_RAY_KINDS] = {"primary", "shadow", "reflection", "refraction",
                                                                   "area_shadow"};
        double rays = 0;
        char name[40];
        for (int k = 0; k < RTL_RAY_KINDS; k++) {
            snprintf(name, sizeof name, "render.rays.%s", kinds[k]);
            add(s, name, (double)c->rays[k]);
            rays += (double)c->rays[k];
        }
        add(s, "render.box_tests", (double)c->box_tests);
        add(s, "render.prim_tests", (double)c->prim_tests);
        add(s, "render.box_tests_per_ray", rays > 0 ? c->box_tests / rays : 0);
        add(s, "render.prim_tests_per_ray", rays > 0 ? c->prim_tests / rays : 0);
        add(s, "render.samples_per_pixel.mean", s->render_spp[0]);
        add(s, "render.samples_per_pixel.min", s->render_spp[1]);
        add(s, "render.samples_per_pixel.max", s->render_spp[2]);
        add(s, "render.nonfinite_samples", (double)s->render_nonfinite);
    }
}

int rtl_scene_stat_count(const rtl_scene *s)
{
    IF_TWIN(s, rtl_double.scene_stat_count(s->twin));
    return s ? s->ctx->nstats : 0;
}

const char *rtl_scene_stat_name(const rtl_scene *s, int i)
{
    IF_TWIN(s, rtl_double.scene_stat_name(s->twin, i));
    return s && i >= 0 && i < s->ctx->nstats ? s->ctx->stats[i].name : NULL;
}

double rtl_scene_stat_value(const rtl_scene *s, int i)
{
    IF_TWIN(s, rtl_double.scene_stat_value(s->twin, i));
    return s && i >= 0 && i < s->ctx->nstats ? s->ctx->stats[i].value : 0.0;
}
