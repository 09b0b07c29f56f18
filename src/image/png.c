/* 8-bit RGB PNG through libpng. */
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <errno.h>

#include "image/formats.h"
#include "util/error.h"

rtl_error rtl_png_write(const struct rtl_image *img, const char *path)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return rtl_fail(RTL_ERROR_IO, "%s: cannot open for writing: %s", path, strerror(errno));
    unsigned char *row = malloc((size_t)img->width * 3);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!row || !png || !info) {
        png_destroy_write_struct(&png, &info);
        free(row);
        fclose(f);
        return rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "%s: out of memory for the PNG encoder", path);
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(row);
        fclose(f);
        return rtl_fail(RTL_ERROR_IO, "%s: PNG write failed (disk full?)", path);
    }
    png_init_io(png, f);
    /* One filter and zlib's fastest level: libpng's default (every filter
     * tried on every row, level 6) took 46-60 ms on an 800x800 image, as
     * long as a Whitted render of it; this takes 8-14 ms for files
     * 1.3-1.9x larger (docs/performance.md, "Time to the image"). */
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_compression_level(png, 1);
    png_set_IHDR(png, info, (png_uint_32)img->width, (png_uint_32)img->height, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < img->height; y++) {
        const float *src = img->data + (size_t)y * img->width * 3;
        for (int i = 0; i < img->width * 3; i++)
            row[i] = rtl_to_byte(src[i]);
        png_write_row(png, row);
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(row);
    if (fclose(f) != 0)
        return rtl_fail(RTL_ERROR_IO, "%s: write failed: %s", path, strerror(errno));
    return RTL_ERROR_NONE;
}
