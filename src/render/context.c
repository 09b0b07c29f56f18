#include "render/context.h"

#include <stdlib.h>
#include <string.h>

#include "util/error.h"

rtl_context *rtl_context_new(void)
{
    /* aligned_alloc: the counters' lines must be the struct's own. */
    size_t size = (sizeof(rtl_context) + 63) / 64 * 64;
    rtl_context *ctx = aligned_alloc(64, size);
    if (!ctx) {
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory for a render context");
        return NULL;
    }
    *ctx = (rtl_context){0};
    return ctx;
}

void rtl_context_drop(rtl_context *ctx, int layout)
{
    rtl_accel_release(ctx->accel);
    ctx->accel = NULL;
    ctx->accel_key[0] = '\0';
    ctx->have_render_counters = 0;
    if (layout) {
        rtl_geometry_free(ctx->geom);
        ctx->geom = NULL;
        ctx->geom_key[0] = '\0';
    }
}

void rtl_context_drop_prev(rtl_context *ctx)
{
    rtl_accel_release(ctx->prev_accel);
    rtl_geometry_free(ctx->prev_geom);
    ctx->prev_accel = NULL, ctx->prev_geom = NULL;
    ctx->prev_key[0] = '\0';
}

void rtl_context_pass_on(rtl_context *ctx, rtl_context *next)
{
    rtl_context_drop_prev(next);
    if (ctx->accel) {
        next->prev_accel = ctx->accel, next->prev_geom = ctx->geom;
        memcpy(next->prev_key, ctx->accel_key, sizeof next->prev_key);
        ctx->accel = NULL, ctx->geom = NULL;
        rtl_context_drop(ctx, 1);
    } else {
        next->prev_accel = ctx->prev_accel, next->prev_geom = ctx->prev_geom;
        memcpy(next->prev_key, ctx->prev_key, sizeof next->prev_key);
        ctx->prev_accel = NULL, ctx->prev_geom = NULL;
    }
}

void rtl_context_free(rtl_context *ctx)
{
    if (!ctx)
        return;
    rtl_context_drop(ctx, 1);
    rtl_context_drop_prev(ctx);
    free(ctx->stats);
    free(ctx);
}
