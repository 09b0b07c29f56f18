/* An image's pixels: what the renderer fills and each file format
 * reads, apart from the functions of image.c (image.h) that write them. */
#ifndef RTL_PIXELS_H
#define RTL_PIXELS_H

#include "rtlab.h"

struct rtl_image {
    int width, height;
    float *data; /* width*height*3, RGB, top row first, course 0..255 units */
    /* A sampled render's (NULL otherwise): each pixel's sample count, and
     * the variance of its mean per channel (the sample variance over the
     * count, 0..255 units squared). */
    float *samples, *variance;
    double render_ms;
    /* Samples whose radiance came out NaN or infinite, each counted here
     * and taken as black (rtl_pixel_add); added to by every render thread. */
    unsigned long long nonfinite;
    int x0, y0; /* where its first pixel is in the camera's image (a region's; 0 0 otherwise) */
};

/* 8-bit value of one channel: clamped to [0,255] and truncated, as the
 * course's references are: rendered to float and compared in the mid
 * range (30..200), every hw1, hw2 and hw3 reference tried sits 0.00-0.02
 * below rtlab's radiance on average when truncated and 0.5 when rounded
 * (docs/scene-format.md, "Output"). */
static inline unsigned char rtl_to_byte(float v)
{
    if (!(v > 0.0f)) /* also maps NaN to 0 */
        return 0;
    if (v >= 255.0f)
        return 255;
    return (unsigned char)v;
}

#endif
