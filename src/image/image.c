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

#include "image/formats.h"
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

/* Where destination index i of n falls among m source pixel centres:
 * the source index at or below it and the weight of the one after. */
static void sample_at(int i, int n, int m, int *lo, float *w)
{
    float x = ((float)i + 0.5f) * (float)m / (float)n - 0.5f;
    x = x < 0.0f ? 0.0f : x > (float)(m - 1) ? (float)(m - 1) : x;
    *lo = (int)x;
    *lo = *lo > m - 2 ? (m > 1 ? m - 2 : 0) : *lo;
    *w = m > 1 ? x - (float)*lo : 0.0f;
}

/* One plane of ch floats a pixel, resampled from sw x sh to w x h. */
static void resize_plane(const float *src, int sw, int sh, int ch, float *dst, int w, int h)
{
    for (int y = 0; y < h; y++) {
        int y0;
        float wy;
        sample_at(y, h, sh, &y0, &wy);
        int y1 = y0 + (sh > 1);
        for (int x = 0; x < w; x++) {
            int x0;
            float wx;
            sample_at(x, w, sw, &x0, &wx);
            int x1 = x0 + (sw > 1);
            const float *a = src + ((size_t)y0 * sw + x0) * ch, *b = src + ((size_t)y0 * sw + x1) * ch;
            const float *c = src + ((size_t)y1 * sw + x0) * ch, *d = src + ((size_t)y1 * sw + x1) * ch;
            float *o = dst + ((size_t)y * w + x) * ch;
            for (int k = 0; k < ch; k++) {
                float top = a[k] + (b[k] - a[k]) * wx, bottom = c[k] + (d[k] - c[k]) * wx;
                o[k] = top + (bottom - top) * wy;
            }
        }
    }
}

int rtl_image_alloc_samples(struct rtl_image *img)
{
    size_t n = (size_t)img->width * (size_t)img->height;
    if (!img->samples)
        img->samples = rtl_calloc_large(n, sizeof *img->samples);
    if (!img->variance)
        img->variance = rtl_calloc_large(n * 3, sizeof *img->variance);
    if (img->samples && img->variance)
        return 1;
    rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory for a %dx%d image's sample counts", img->width, img->height);
    return 0;
}

struct rtl_image *rtl_image_resized(const struct rtl_image *src, int width, int height)
{
    struct rtl_image *img = rtl_image_alloc(width, height);
    if (!img)
        return NULL;
    resize_plane(src->data, src->width, src->height, 3, img->data, width, height);
    img->nonfinite = src->nonfinite;
    if (src->samples) {
        if (!rtl_image_alloc_samples(img)) {
            rtl_image_release(img);
            return NULL;
        }
        resize_plane(src->samples, src->width, src->height, 1, img->samples, width, height);
        resize_plane(src->variance, src->width, src->height, 3, img->variance, width, height);
    }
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

long long rtl_image_nonfinite_samples(const rtl_image *img) { return img ? (long long)img->nonfinite : 0; }
float *rtl_image_samples(const rtl_image *img) { return img ? img->samples : NULL; }
float *rtl_image_variance(const rtl_image *img) { return img ? img->variance : NULL; }

rtl_image *rtl_image_new(int width, int height, int sampled)
{
    rtl_error_clear();
    if (width < 1 || height < 1 || width > 65535 || height > 65535) {
        rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "rtl_image_new: %dx%d is not a size from 1x1 to 65535x65535", width,
                 height);
        return NULL;
    }
    rtl_image *img = rtl_image_alloc(width, height);
    if (img && sampled && !rtl_image_alloc_samples(img)) {
        rtl_image_release(img);
        return NULL;
    }
    return img;
}

void rtl_image_release(rtl_image *img)
{
    if (!img)
        return;
    free(img->data);
    free(img->samples);
    free(img->variance);
    free(img);
}
