#include "util/alloc.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

enum { HUGE_PAGE = 2 << 20, CACHE_LINE = 64 };

void *rtl_alloc_large(size_t size)
{
    void *p = NULL;
    if (size < 2 * (size_t)HUGE_PAGE)
        return posix_memalign(&p, CACHE_LINE, size ? size : 1) == 0 ? p : NULL;
    size_t rounded = (size + HUGE_PAGE - 1) / HUGE_PAGE * HUGE_PAGE;
    if (posix_memalign(&p, HUGE_PAGE, rounded) != 0)
        return NULL;
#ifdef MADV_HUGEPAGE
    madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return p;
}

void *rtl_calloc_large(size_t n, size_t size)
{
    if (size && n > SIZE_MAX / size)
        return NULL;
    void *p = rtl_alloc_large(n * size);
    if (p)
        memset(p, 0, n * size);
    return p;
}

void *rtl_grow_large(void *p, size_t used, size_t size)
{
    void *q = rtl_alloc_large(size);
    if (!q)
        return NULL;
    if (p && used)
        memcpy(q, p, used < size ? used : size);
    free(p);
    return q;
}
