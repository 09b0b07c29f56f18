/* The image handle and the write path shared by every format: encode into
 * a temporary file beside the target, then rename it over the target, so
 * that a reader or an interrupted run never sees a partial image. */
#include "image/image.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "util/alloc.h"
#include "util/error.h"

struct rtl_image *rtl_image_alloc(int width, int height)
{
    struct rtl_image *img = calloc(1, sizeof *img);
    if (img)
        img->data = rtl_calloc_large((size_t)width * (size_t)height * 3, sizeof *img->data);
    if (!img || !img->data) {
        free(img);
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory for a %dx%d image", width, height);
        return NULL;
    }
    img->width = width;
    img->height = height;
    return img;
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && !strcasecmp(s + n - m, suffix);
}

rtl_error rtl_image_write(const rtl_image *img, const char *path)
{
    rtl_error_clear();
    if (!img || !path)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "rtl_image_write: NULL image or path");
    char tmp[4096];
    if (snprintf(tmp, sizeof tmp, "%s.tmp-XXXXXX", path) >= (int)sizeof tmp)
        return rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "%s: path too long", path);
    /* The temporary name sits in the target's folder: rename() is atomic
     * only within one file system. */
    int fd = mkstemp(tmp);
    if (fd < 0)
        return rtl_fail(RTL_ERROR_IO, "%s: cannot create a file there: %s", path, strerror(errno));
    /* mkstemp makes the file private (0600); the image should get the
     * permissions any new file gets. */
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    close(fd);
    rtl_error err = ends_with(path, ".exr") ? rtl_exr_write(img, tmp) : rtl_png_write(img, tmp);
    if (!err && rename(tmp, path) != 0)
        err = rtl_fail(RTL_ERROR_IO, "%s: cannot rename the finished image into place: %s", path, strerror(errno));
    if (err)
        unlink(tmp);
    return err;
}

int rtl_image_width(const rtl_image *img) { return img ? img->width : 0; }
int rtl_image_height(const rtl_image *img) { return img ? img->height : 0; }
float *rtl_image_data(rtl_image *img) { return img ? img->data : NULL; }
double rtl_image_render_ms(const rtl_image *img) { return img ? img->render_ms : 0.0; }

void rtl_image_release(rtl_image *img)
{
    if (!img)
        return;
    free(img->data);
    free(img);
}
