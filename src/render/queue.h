/* A wave's queues (render/wavefront.c): the rays a bounce's shading
 * spawns, kept to be traced together, a queue at a time, instead of at
 * once and alone. The integrator (integrators/integrator.h) fills them
 * and says how many it uses; the wave empties them. */
#ifndef RTL_QUEUE_H
#define RTL_QUEUE_H

#include <stddef.h>
#include <stdint.h>

#include "render/trace.h"

enum { RTL_QUEUES_MAX = 4 };

/* A path's next ray: its radiance counts weight times into the colour of
 * the sample in `slot`. */
typedef struct rtl_path {
    rtl_ray ray;
    rtl_vec3 weight;
    rtl_medium medium; /* the one it crosses */
    uint32_t slot;
    int depth;  /* bounces before its hit */
    rtl_ray_kind kind; /* for the statistics and culling */
    /* The path tracer's: the pdf (solid angle) with which the bounce that
     * spawned it drew its direction, 0 for a camera ray or a delta lobe,
     * and the shading point and normal there: what the light it meets
     * weighs its emission by (multiple importance sampling). */
    rtl_real pdf;
    rtl_vec3 from_p, from_n;
} rtl_path;

/* *p made path ray r of weight `weight` (field by field, so that a slot
 * of a queue is filled in place: rtl_queue_path). */
static inline void rtl_path_set(rtl_path *p, rtl_ray r, rtl_vec3 weight, rtl_medium medium, uint32_t slot, int depth,
                                rtl_ray_kind kind, rtl_real pdf, rtl_vec3 from_p, rtl_vec3 from_n)
{
    p->ray.o = r.o, p->ray.d = r.d, p->ray.time = r.time;
    p->weight = weight, p->medium = medium, p->slot = slot, p->depth = depth, p->kind = kind;
    p->pdf = pdf, p->from_p = from_p, p->from_n = from_n;
}

/* A shadow segment seg.o to seg.o + seg.d: `light` goes to the sample in
 * `slot` unless something blocks it. key is the light's index in the
 * scene's table: the segments to one light trace together. */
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
    rtl_path_list next[RTL_QUEUES_MAX]; /* the next bounce's rays, by the integrator's queue */
    rtl_shadow_list shadows;            /* this bounce's shadow segments */
    /* The shading tests each shadow segment as it makes it and queues
     * only the unblocked ones, already tested (a wave of one sample, its
     * rays one at a time): a blocked light is then not shaded, as it is
     * not depth first, and the rest still add in the wave's order. */
    int shadows_tested;
} rtl_queues;

/* Room for n more items of `size` bytes in the list at *at of *cap,
 * doubling; 0 when out of memory. */
int rtl_queue_grow(void **at, size_t n, size_t *cap, size_t size);

/* The next path of queue `queue` and the next shadow segment, for the
 * caller to fill in place; NULL when out of memory (the caller traces it
 * at once instead). Filled in place, not copied in: a struct written
 * field by field and copied 16 bytes at a time stalls on every copy
 * (store forwarding: 63 % of the old rtl_queue_shadow's time). */
static inline rtl_path *rtl_queue_path(rtl_queues *q, int queue)
{
    rtl_path_list *l = &q->next[queue];
    if (l->n == l->cap && !rtl_queue_grow((void **)&l->at, l->n, &l->cap, sizeof *l->at))
        return NULL;
    return &l->at[l->n++];
}
static inline rtl_shadow *rtl_queue_shadow(rtl_queues *q)
{
    rtl_shadow_list *l = &q->shadows;
    if (l->n == l->cap && !rtl_queue_grow((void **)&l->at, l->n, &l->cap, sizeof *l->at))
        return NULL;
    return &l->at[l->n++];
}

/* Room for n more shadow segments; 0 when out of memory. */
static inline int rtl_queue_shadows_room(rtl_queues *q, size_t n)
{
    rtl_shadow_list *l = &q->shadows;
    while (l->cap - l->n < n)
        if (!rtl_queue_grow((void **)&l->at, l->cap, &l->cap, sizeof *l->at))
            return 0;
    return 1;
}

void rtl_queues_free(rtl_queues *q);

#endif
