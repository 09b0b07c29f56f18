#include "render/context.h"

#include <stdlib.h>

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

void rtl_context_free(rtl_context *ctx)
{
    if (!ctx)
        return;
    rtl_context_drop(ctx, 1);
    free(ctx);
}
