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

#endif
