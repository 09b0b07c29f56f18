/* The wavefront render's queues (render setting wavefront): the rays a
 * bounce's shading spawns, kept to be traced together, a kind at a time,
 * instead of at once and alone. The shading fills them through the
 * tracer's `defer` (render/trace.h); render/wavefront.c empties them. */
#ifndef RTL_QUEUE_H
#define RTL_QUEUE_H

#include <stddef.h>
#include <stdint.h>

#include "render/trace.h"

/* A path's next ray: its radiance counts weight times into the colour of
 * the sample in `slot`. */
typedef struct rtl_path {
    rtl_ray ray;
    rtl_vec3 weight;
    rtl_medium medium; /* the one it crosses */
    uint32_t slot;
    int depth;  /* bounces before its hit */
    rtl_ray_kind kind; /* reflection or refraction */
} rtl_path;

/* A shadow segment seg.o to seg.o + seg.d: `light` goes to the sample in
 * `slot` unless something blocks it. key groups the segments towards one
 * light (point lights first, then area lights), which trace together. */
typedef struct rtl_shadow {
    rtl_ray seg;
    rtl_vec3 light;
    uint32_t slot, key;
    rtl_ray_kind kind; /* shadow or area shadow */
} rtl_shadow;

typedef struct rtl_path_list {
    rtl_path *at;
    size_t n, cap;
} rtl_path_list;

typedef struct rtl_shadow_list {
    rtl_shadow *at;
    size_t n, cap;
} rtl_shadow_list;

typedef struct rtl_queues {
    rtl_path_list next[2];   /* the next bounce's rays: reflected, refracted */
    rtl_shadow_list shadows; /* this bounce's shadow segments */
    /* The path being shaded: what its spawned rays and lights inherit. */
    rtl_vec3 weight;
    uint32_t slot;
    /* The shading tests each shadow segment as it makes it and queues
     * only the unblocked ones, already tested (a wave of one sample, its
     * rays one at a time): a blocked light is then not shaded, as it is
     * not depth first, and the rest still add in the wave's order. */
    int shadows_tested;
} rtl_queues;

/* Queue a ray of the path being shaded, tinted by tint; 0 when out of
 * memory (the caller traces it at once instead). */
int rtl_queue_path(rtl_queues *q, const rtl_ray *ray, rtl_ray_kind kind, int depth, rtl_medium medium, rtl_vec3 tint);

/* Queue a shadow segment of the path being shaded, `light` its unblocked
 * light before the path's weight; 0 when out of memory. */
int rtl_queue_shadow(rtl_queues *q, const rtl_ray *seg, rtl_ray_kind kind, uint32_t key, rtl_vec3 light);

void rtl_queues_free(rtl_queues *q);

#endif
