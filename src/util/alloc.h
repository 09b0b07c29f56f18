/* Allocation of the large arrays a build makes (nodes, triangle copies). */
#ifndef RTL_ALLOC_H
#define RTL_ALLOC_H

#include <stddef.h>

/* Like malloc, but aligned to a cache line (64 bytes), so that nodes can be
 * loaded as aligned vectors and start where a line does; for sizes of
 * megabytes, 2 MiB-aligned and marked for transparent huge pages: a first touch then faults once per 2 MiB rather
 * than per 4 KiB, which on a virtual machine is a visible share of a build.
 * Free with free(). */
void *rtl_alloc_large(size_t size);

/* rtl_alloc_large of n * size zeroed bytes; NULL when that overflows. */
void *rtl_calloc_large(size_t n, size_t size);

/* Grows p (any of these functions' or malloc's blocks, or NULL) to size
 * bytes as rtl_alloc_large does, keeping its first used bytes; frees p.
 * NULL, with p untouched, on no memory. realloc would grow a large block
 * in pages that are not huge. */
void *rtl_grow_large(void *p, size_t used, size_t size);

#endif
