/* grid: a uniform grid over the scene's primitives, walked cell by cell
 * along the ray with the 3D-DDA of Amanatides and Woo (1987). Each
 * primitive is listed in every cell its (padded) box overlaps; a cell's
 * hit ends the walk only when it lies before the cell's exit, so the
 * closest hit is found. Instances under a transform are items of the
 * world's grid whose mesh has a grid of its own, shared by its instances,
 * as the BVHs' trees are. Resolution: (lambda N / V)^(1/3) cells per unit
 * of length, so about lambda N cells (the `grid-lambda` setting). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "accel/items.h"
#include "accel/prim.h"
#include "accel/registry.h"
#include "util/alloc.h"
#include "util/error.h"

/* Beyond these the grid refuses to build rather than exhaust memory:
 * 2^24 cells is 64 MiB of cell offsets; 2^28 references 1 GiB. */
enum { MAX_RES = 1024, MAX_CELLS = 1 << 24, MAX_REFS = 1 << 28 };

typedef struct grid {
    rtl_aabb box;
    int n[3];
    rtl_real cell[3], inv[3];
    uint32_t *start; /* per cell, into refs; ncells + 1 */
    uint32_t *refs;  /* item indices, cell by cell */
    rtl_item *items;
    uint32_t nitems, ncells, nrefs;
} grid;

typedef struct grid_accel {
    grid world;
    grid *meshes; /* a grid per mesh that an instance under a transform draws */
    uint32_t nmeshes;
    rtl_real lambda;
} grid_accel;

static void grid_free(grid *gr)
{
    free(gr->start);
    free(gr->refs);
    free(gr->items);
    memset(gr, 0, sizeof *gr);
}

/* Cells per axis: about lambda * n cells in all, as cubic as the box
 * allows. An axis too thin for one cell gets one, and the others share
 * the cells (k cells per unit of length over the axes that remain). */
static void resolution(grid *gr, uint32_t n, rtl_real lambda)
{
    rtl_vec3 d = v3_sub(gr->box.hi, gr->box.lo);
    const rtl_real ext[3] = {d.x, d.y, d.z};
    int thin[3] = {0, 0, 0};
    double k = 0;
    for (int pass = 0; pass < 3; pass++) {
        double extent = 1.0;
        int dims = 0;
        for (int a = 0; a < 3; a++)
            if (!thin[a] && ext[a] > 0)
                extent *= ext[a], dims++;
        k = dims ? pow((double)lambda * n / extent, 1.0 / dims) : 0;
        int changed = 0;
        for (int a = 0; a < 3; a++)
            if (!thin[a] && ext[a] * k < 1)
                thin[a] = changed = 1;
        if (!changed)
            break;
    }
    for (int a = 0; a < 3; a++) {
        double cells = thin[a] ? 1 : ext[a] * k;
        gr->n[a] = cells < 1 ? 1 : cells > MAX_RES ? MAX_RES : (int)lround(cells);
    }
    while ((double)gr->n[0] * gr->n[1] * gr->n[2] > MAX_CELLS)
        for (int a = 0; a < 3; a++)
            gr->n[a] = gr->n[a] > 1 ? gr->n[a] - gr->n[a] / 8 - 1 : 1;
    for (int a = 0; a < 3; a++) {
        gr->cell[a] = ext[a] > 0 ? ext[a] / gr->n[a] : RTL_R(1.0);
        gr->inv[a] = RTL_R(1.0) / gr->cell[a];
    }
    gr->ncells = (uint32_t)gr->n[0] * gr->n[1] * gr->n[2];
}

static int cell_of(const grid *gr, int a, rtl_real x)
{
    rtl_real c = rtl_floor((x - v3_comp(gr->box.lo, a)) * gr->inv[a]);
    return c < 0 ? 0 : c >= gr->n[a] ? gr->n[a] - 1 : (int)c;
}

/* The cells a box overlaps, as index ranges per axis. */
static void cell_range(const grid *gr, rtl_aabb b, int lo[3], int hi[3])
{
    for (int a = 0; a < 3; a++)
        lo[a] = cell_of(gr, a, v3_comp(b.lo, a)), hi[a] = cell_of(gr, a, v3_comp(b.hi, a));
}

/* Counts (fill 0) or writes (fill 1) each item's references. */
static void scatter(grid *gr, const rtl_aabb *boxes, uint32_t *cursor, int fill)
{
    for (uint32_t i = 0; i < gr->nitems; i++) {
        int lo[3], hi[3];
        cell_range(gr, boxes[i], lo, hi);
        for (int z = lo[2]; z <= hi[2]; z++)
            for (int y = lo[1]; y <= hi[1]; y++)
                for (int x = lo[0]; x <= hi[0]; x++) {
                    uint32_t c = ((uint32_t)z * gr->n[1] + (uint32_t)y) * gr->n[0] + (uint32_t)x;
                    if (fill)
                        gr->refs[cursor[c]++] = i;
                    else
                        cursor[c]++;
                }
    }
}

/* Takes over items; boxes are theirs. */
static int grid_build(grid *gr, rtl_item *items, const rtl_aabb *boxes, uint32_t n, rtl_real lambda)
{
    memset(gr, 0, sizeof *gr);
    gr->items = items, gr->nitems = n;
    gr->box = rtl_aabb_empty();
    for (uint32_t i = 0; i < n; i++)
        gr->box = rtl_aabb_union(gr->box, boxes[i]);
    if (n == 0)
        return 1;
    resolution(gr, n, lambda);
    uint32_t *count = rtl_calloc_large((size_t)gr->ncells + 1, sizeof *count);
    if (!(gr->start = count))
        return rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory building grid (%u cells)", gr->ncells), 0;
    scatter(gr, boxes, count, 0);
    uint64_t total = 0;
    for (uint32_t c = 0; c < gr->ncells; c++) {
        uint64_t k = count[c];
        count[c] = (uint32_t)total;
        total += k;
        if (total > MAX_REFS)
            return rtl_fail(RTL_ERROR_OUT_OF_MEMORY,
                            "grid: more than %d references in %u cells (lower grid-lambda, or use a BVH)", MAX_REFS,
                            gr->ncells),
                   0;
    }
    count[gr->ncells] = (uint32_t)total;
    gr->nrefs = (uint32_t)total;
    uint32_t *cursor = malloc((size_t)gr->ncells * sizeof *cursor);
    if (!cursor || !(gr->refs = rtl_alloc_large((total ? total : 1) * sizeof *gr->refs))) {
        free(cursor);
        return rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory building grid (%llu references)",
                        (unsigned long long)total),
               0;
    }
    memcpy(cursor, count, (size_t)gr->ncells * sizeof *cursor);
    scatter(gr, boxes, cursor, 1);
    free(cursor);
    return 1;
}

/* The 3D-DDA's state: the cell, and per axis the step, the distance at
 * which the ray leaves the cell, and the distance across one cell. */
typedef struct walk {
    int c[3], step[3];
    rtl_real next[3], delta[3];
    rtl_real t1; /* where the ray leaves the grid, or tmax */
} walk;

/* Sets w up for r within [tmin, tmax]; 0 when the ray misses the grid. */
static int walk_start(const grid *gr, const rtl_ray *r, rtl_real tmin, rtl_real tmax, walk *w)
{
    if (gr->nitems == 0)
        return 0;
    rtl_real t0, t1;
    if (!rtl_aabb_clip(gr->box, r, tmin, tmax, &t0, &t1))
        return 0;
    const rtl_real o[3] = {r->o.x, r->o.y, r->o.z}, d[3] = {r->d.x, r->d.y, r->d.z};
    const rtl_real lo[3] = {gr->box.lo.x, gr->box.lo.y, gr->box.lo.z};
    w->t1 = t1;
    for (int a = 0; a < 3; a++) {
        w->c[a] = cell_of(gr, a, o[a] + d[a] * t0);
        if (d[a] == RTL_R(0.0)) {
            w->step[a] = 0, w->next[a] = INFINITY, w->delta[a] = INFINITY;
            continue;
        }
        w->step[a] = d[a] > 0 ? 1 : -1;
        rtl_real plane = lo[a] + (rtl_real)(w->c[a] + (d[a] > 0)) * gr->cell[a];
        w->next[a] = (plane - o[a]) / d[a];
        w->delta[a] = gr->cell[a] / rtl_fabs(d[a]);
    }
    return 1;
}

/* The axis of the nearest cell wall: where the ray leaves the cell. */
static inline int exit_axis(const walk *w)
{
    return w->next[0] < w->next[1] ? (w->next[0] < w->next[2] ? 0 : 2) : (w->next[1] < w->next[2] ? 1 : 2);
}

/* Into the next cell along the ray; 0 past the grid or beyond t1. */
static inline int walk_step(const grid *gr, walk *w)
{
    int a = exit_axis(w);
    if (w->next[a] > w->t1)
        return 0;
    w->c[a] += w->step[a];
    if (w->c[a] < 0 || w->c[a] >= gr->n[a])
        return 0;
    w->next[a] += w->delta[a];
    return 1;
}

static inline const uint32_t *cell_refs(const grid *gr, const walk *w, uint32_t *count)
{
    uint32_t c = ((uint32_t)w->c[2] * gr->n[1] + (uint32_t)w->c[1]) * gr->n[0] + (uint32_t)w->c[0];
    *count = gr->start[c + 1] - gr->start[c];
    return gr->refs + gr->start[c];
}

/* A walk through one grid: the world's (base 0, inst taken from each
 * item), or an instance's mesh grid (base: the instance's first
 * primitive id; inst: the instance), r in the grid's space. */
typedef struct walk_ctx {
    const grid_accel *ga;
    const rtl_geometry *g;
    uint32_t base, inst;
} walk_ctx;

static int walk_closest(const walk_ctx *x, const grid *gr, const rtl_ray *r, const rtl_query *q, int found,
                        rtl_hit *best);

static int item_closest(const walk_ctx *x, const rtl_item *it, const rtl_ray *r, const rtl_query *q, int found,
                        rtl_hit *best)
{
    if (it->kind != RTL_ITEM_INSTANCE)
        return rtl_item_closest(x->g, it, x->base, x->inst, r, q, found, best);
    rtl_local l;
    const rtl_instance *in = rtl_item_enter(x->g, it, &r, &q, &l);
    const walk_ctx inner = {x->ga, x->g, in->first, it->index};
    return walk_closest(&inner, &x->ga->meshes[in->mesh], r, q, found, best);
}

/* A hit in a cell ends the walk only when it lies before the cell's exit:
 * one further along may belong to a nearer cell's primitive not yet seen
 * (a primitive is listed in every cell its padded box overlaps, so one
 * whose hit lies in this cell is tested here). */
static int walk_closest(const walk_ctx *x, const grid *gr, const rtl_ray *r, const rtl_query *q, int found,
                        rtl_hit *best)
{
    walk w;
    if (!walk_start(gr, r, q->tmin, found ? best->t : q->tmax, &w))
        return 0;
    int any = 0;
    do {
        uint32_t n;
        const uint32_t *refs = cell_refs(gr, &w, &n);
        RTL_COUNT(q->counters, box_tests, 1);
        for (uint32_t k = 0; k < n; k++)
            if (item_closest(x, &gr->items[refs[k]], r, q, found, best))
                found = any = 1;
        if (found && best->t <= w.next[exit_axis(&w)])
            break;
    } while (walk_step(gr, &w));
    return any;
}

static int walk_any(const walk_ctx *x, const grid *gr, const rtl_ray *r, const rtl_query *q);

static int item_any(const walk_ctx *x, const rtl_item *it, const rtl_ray *r, const rtl_query *q)
{
    if (it->kind != RTL_ITEM_INSTANCE)
        return rtl_item_any(x->g, it, r, q);
    rtl_local l;
    const rtl_instance *in = rtl_item_enter(x->g, it, &r, &q, &l);
    return walk_any(x, &x->ga->meshes[in->mesh], r, q);
}

static int walk_any(const walk_ctx *x, const grid *gr, const rtl_ray *r, const rtl_query *q)
{
    walk w;
    if (!walk_start(gr, r, q->tmin, q->tmax, &w))
        return 0;
    do {
        uint32_t n;
        const uint32_t *refs = cell_refs(gr, &w, &n);
        RTL_COUNT(q->counters, box_tests, 1);
        for (uint32_t k = 0; k < n; k++)
            if (item_any(x, &gr->items[refs[k]], r, q))
                return 1;
    } while (walk_step(gr, &w));
    return 0;
}

static int grid_closest(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q, rtl_hit *hit)
{
    const grid_accel *ga = impl;
    const walk_ctx x = {ga, g, 0, RTL_NO_INST};
    return walk_closest(&x, &ga->world, r, q, 0, hit);
}

static int grid_any(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q)
{
    const grid_accel *ga = impl;
    const walk_ctx x = {ga, g, 0, RTL_NO_INST};
    return walk_any(&x, &ga->world, r, q);
}

static void grid_release(void *impl)
{
    grid_accel *ga = impl;
    if (!ga)
        return;
    grid_free(&ga->world);
    for (uint32_t m = 0; m < ga->nmeshes; m++)
        grid_free(&ga->meshes[m]);
    free(ga->meshes);
    free(ga);
}

static int build_space(void *ctx, int32_t mesh, rtl_item *items, const rtl_aabb *boxes, uint32_t n)
{
    grid_accel *ga = ctx;
    return grid_build(mesh < 0 ? &ga->world : &ga->meshes[mesh], items, boxes, n, ga->lambda);
}

static void *grid_accel_build(const rtl_geometry *g, const rtl_build_options *opt)
{
    grid_accel *ga = calloc(1, sizeof *ga);
    if (!ga || !(ga->meshes = calloc(g->nmeshes ? g->nmeshes : 1, sizeof *ga->meshes))) {
        free(ga);
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory building grid");
        return NULL;
    }
    ga->nmeshes = g->nmeshes;
    ga->lambda = opt->grid_lambda > 0 ? opt->grid_lambda : RTL_GRID_LAMBDA;
    if (!rtl_build_spaces(g, build_space, ga)) {
        grid_release(ga);
        return NULL;
    }
    return ga;
}

static void add_grid_stats(const grid *gr, rtl_accel_stats *out, double *refs)
{
    out->nodes += gr->ncells;
    for (uint32_t c = 0; c < gr->ncells; c++) {
        uint32_t k = gr->start[c + 1] - gr->start[c];
        out->leaves += k > 0;
        out->empty_leaves += k == 0;
        out->max_leaf_prims = k > out->max_leaf_prims ? k : out->max_leaf_prims;
    }
    *refs += gr->nrefs;
    out->bytes += (double)(gr->ncells + 1) * sizeof *gr->start + (double)gr->nrefs * sizeof *gr->refs +
                  (double)gr->nitems * sizeof *gr->items;
}

/* Cells as nodes, non-empty cells as leaves, references per non-empty
 * cell as items per leaf, and references per primitive of the world. */
static void grid_stats(const void *impl, const rtl_geometry *g, rtl_accel_stats *out)
{
    const grid_accel *ga = impl;
    double refs = 0;
    *out = (rtl_accel_stats){.max_depth = 1};
    add_grid_stats(&ga->world, out, &refs);
    for (uint32_t m = 0; m < ga->nmeshes; m++)
        if (ga->meshes[m].ncells)
            add_grid_stats(&ga->meshes[m], out, &refs);
    out->mean_leaf_prims = out->leaves ? refs / out->leaves : 0;
    out->refs_per_prim = ga->world.nitems ? (double)ga->world.nrefs / ga->world.nitems : 0;
    (void)g;
}

const rtl_accel_type rtl_accel_grid = {
    .name = "grid",
    .description = "uniform grid (about grid-lambda x N cells), walked by 3D-DDA; a grid per instanced mesh",
    .build = grid_accel_build,
    .closest = grid_closest,
    .any = grid_any,
    .stats = grid_stats,
    .release = grid_release,
};
