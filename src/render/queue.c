#include "render/queue.h"

#include <stdlib.h>

/* Room for one more of `size` bytes at *at, doubling. */
static int room(void **at, size_t n, size_t *cap, size_t size)
{
    if (n < *cap)
        return 1;
    size_t c = *cap ? 2 * *cap : 256;
    void *p = realloc(*at, c * size);
    if (!p)
        return 0;
    *at = p, *cap = c;
    return 1;
}

int rtl_queue_path(rtl_queues *q, const rtl_ray *ray, rtl_ray_kind kind, int depth, rtl_medium medium, rtl_vec3 tint)
{
    rtl_path_list *l = &q->next[kind == RTL_RAY_REFRACTION];
    if (!room((void **)&l->at, l->n, &l->cap, sizeof *l->at))
        return 0;
    l->at[l->n++] = (rtl_path){*ray, v3_mul(q->weight, tint), medium, q->slot, depth, kind};
    return 1;
}

int rtl_queue_shadow(rtl_queues *q, const rtl_ray *seg, rtl_ray_kind kind, uint32_t key, rtl_vec3 light)
{
    rtl_shadow_list *l = &q->shadows;
    if (!room((void **)&l->at, l->n, &l->cap, sizeof *l->at))
        return 0;
    l->at[l->n++] = (rtl_shadow){*seg, v3_mul(q->weight, light), q->slot, key, kind};
    return 1;
}

void rtl_queues_free(rtl_queues *q)
{
    free(q->next[0].at);
    free(q->next[1].at);
    free(q->shadows.at);
    *q = (rtl_queues){0};
}
