/* Whole-file reading for the parsers. */
#ifndef RTL_FILE_H
#define RTL_FILE_H

#include <stddef.h>

#include "rtlab.h"

/* Reads path into a buffer (rtl_alloc_large's: a large file lands in huge
 * pages, far fewer faults than malloc's) with a NUL after the last byte
 * (so text parsers may treat it as a string); free() it. Files over
 * max_bytes fail. (Mapping the file measured no faster, and a file cut
 * short while mapped would kill the process.) */
rtl_error rtl_read_file(const char *path, size_t max_bytes, char **data, size_t *size);

#endif
