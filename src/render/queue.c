#include "render/queue.h"

#include <stdlib.h>

int rtl_queue_grow(void **at, size_t n, size_t *cap, size_t size)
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

void rtl_queues_free(rtl_queues *q)
{
    for (int k = 0; k < RTL_QUEUES_MAX; k++)
        free(q->next[k].at);
    free(q->shadows.at);
    *q = (rtl_queues){0};
}
