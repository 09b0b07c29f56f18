/* The image file formats, one file each (png.c: libpng; exr.c: OpenEXR's
 * C API): each writes an image to the named file, which it creates;
 * image.c chooses by the name's extension. */
#ifndef RTL_FORMATS_H
#define RTL_FORMATS_H

#include "image/pixels.h"

rtl_error rtl_png_write(const struct rtl_image *img, const char *path);
rtl_error rtl_exr_write(const struct rtl_image *img, const char *path);

#endif
