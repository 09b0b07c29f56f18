#include "util/file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "util/alloc.h"
#include "util/error.h"

rtl_error rtl_read_file(const char *path, size_t max_bytes, char **data, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return rtl_fail(RTL_ERROR_IO, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(f);
        return rtl_fail(RTL_ERROR_IO, "%s: not a regular file", path);
    }
    if ((unsigned long long)st.st_size > max_bytes) {
        fclose(f);
        return rtl_fail(RTL_ERROR_IO, "%s: %lld bytes is larger than the %zu-byte limit", path,
                        (long long)st.st_size, max_bytes);
    }
    size_t n = (size_t)st.st_size;
    char *buf = rtl_alloc_large(n + 1);
    if (!buf) {
        fclose(f);
        return rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "%s: out of memory reading %zu bytes", path, n);
    }
    size_t got = fread(buf, 1, n, f);
    int err = ferror(f);
    fclose(f);
    if (got != n || err) {
        free(buf);
        return rtl_fail(RTL_ERROR_IO, "%s: read error", path);
    }
    buf[n] = '\0';
    *data = buf;
    *size = n;
    return RTL_ERROR_NONE;
}
