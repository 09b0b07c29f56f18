/* The name/value statistics behind rtl_scene_stat_*(). */
#ifndef RTL_STATS_H
#define RTL_STATS_H

#include "rtlab.h"
#include "scene/scene.h"

/* Recomputes scene->stats from the committed accelerator and the last
 * render's counters. */
void rtl_stats_update(struct rtl_scene *scene);

#endif
