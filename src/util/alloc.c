#include "util/alloc.h"

#include <stdlib.h>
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
