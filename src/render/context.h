/* A render context: what committing and rendering a scene made of it,
 * apart from what the scene file says (scene/scene.h). The committed
 * layout and accelerator, the build timings, the statistics, and the
 * progress and cancel flag of the render in progress.
 *
 * The split is what lets a sequence of scenes share one built structure:
 * rtl_scene_load_next hands the whole context to the next scene when its
 * geometry is the same, and a render reads the scene (lights, cameras,
 * materials) as const. */
#ifndef RTL_CONTEXT_H
#define RTL_CONTEXT_H

#include <stdatomic.h>

#include "accel/accel.h"

typedef struct rtl_stat {
    char name[40];
    double value;
} rtl_stat;

typedef struct rtl_context {
    /* The committed layout and accelerator, and the settings they were
     * built with ("" when none). */
    rtl_geometry *geom;
    char geom_key[64];
    rtl_accel *accel;
    char accel_key[320];
    double layout_ms, build_ms; /* of the last real layout and build */

    /* A sequence's frame before: its layout and structure, held until this
     * frame's build has taken what it may of them (rtl_reuse), with the
     * key they were built with; and what the last build took. */
    rtl_geometry *prev_geom;
    rtl_accel *prev_accel;
    char prev_key[320];
    rtl_reuse reuse;
    int have_reuse; /* the last build was rebuilt per mesh */

    /* Statistics of the accelerator and of the last render with stats on. */
    rtl_counters render_counters;
    int have_render_counters;
    double render_spp[3]; /* the last such render's samples per pixel: mean, min, max */
    unsigned long long render_nonfinite; /* and its NaN or infinite samples */
    rtl_stat *stats; /* as many as the statistics name (rtl_stats_update) */
    int nstats, stats_cap;

    /* Lines of their own: every tile reads cancel and writes progress, and
     * a line the other core wrote costs ~250 ns to read on this VM. */
    _Alignas(64) atomic_long progress_done, progress_total;
    _Alignas(64) atomic_int cancel;
} rtl_context;

/* An empty context (nothing committed); NULL on no memory. */
rtl_context *rtl_context_new(void);

/* Releases the accelerator (and, with layout, the layout under it) and
 * forgets the keys and counters that described them. */
void rtl_context_drop(rtl_context *ctx, int layout);

/* Hands ctx's structure and layout (or the frame before's it still
 * holds) to next as its frame before; ctx keeps none. */
void rtl_context_pass_on(rtl_context *ctx, rtl_context *next);

/* Releases the frame before's structure and layout. */
void rtl_context_drop_prev(rtl_context *ctx);

void rtl_context_free(rtl_context *ctx);

#endif
