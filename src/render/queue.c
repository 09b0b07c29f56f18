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

int rtl_queue_path(rtl_queues *q, int queue, const rtl_path *p)
{
    rtl_path_list *l = &q->next[queue];
    if (!room((void **)&l->at, l->n, &l->cap, sizeof *l->at))
        return 0;
    l->at[l->n++] = *p;
    return 1;
}

int rtl_queue_shadow(rtl_queues *q, const rtl_shadow *s)
{
    rtl_shadow_list *l = &q->shadows;
    if (!room((void **)&l->at, l->n, &l->cap, sizeof *l->at))
        return 0;
    l->at[l->n++] = *s;
    return 1;
}

void rtl_queues_free(rtl_queues *q)
{
    for (int k = 0; k < RTL_QUEUES_MAX; k++)
        free(q->next[k].at);
    free(q->shadows.at);
    *q = (rtl_queues){0};
}
