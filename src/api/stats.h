/* The name/value statistics behind rtl_scene_stat_*(). */
#ifndef RTL_STATS_H
#define RTL_STATS_H

#include "rtlab.h"
#include "render/context.h"

/* Recomputes ctx->stats from the committed accelerator and the last
 * render's counters. */
void rtl_stats_update(rtl_context *ctx);

#endif
