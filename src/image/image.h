/* Rendered images: allocation, resampling, and writing by the file name
 * (image/formats.h does each format). */
#ifndef RTL_IMAGE_H
#define RTL_IMAGE_H

#include "image/pixels.h"


struct rtl_image *rtl_image_alloc(int width, int height);

/* Gives img its (zeroed) samples and variance planes; 0 on no memory. */
int rtl_image_alloc_samples(struct rtl_image *img);

/* src resampled to width x height by bilinear interpolation between pixel
 * centres (edges clamped); NULL on no memory. */
struct rtl_image *rtl_image_resized(const struct rtl_image *src, int width, int height);

#endif
