/* Whole-file reading for the parsers. */
#ifndef RTL_FILE_H
#define RTL_FILE_H

#include <stddef.h>

#include "rtlab.h"

/* Reads path into a malloc'ed buffer with a NUL after the last byte (so
 * text parsers may treat it as a string). Files over max_bytes fail. */
rtl_error rtl_read_file(const char *path, size_t max_bytes, char **data, size_t *size);

#endif
