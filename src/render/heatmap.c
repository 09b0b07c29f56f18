#include "render/heatmap.h"

#include <omp.h>
#include <stdio.h>
#include <stdlib.h>

#include "util/error.h"

/* Inferno-like: black, purple, red, orange, pale yellow. */
static rtl_vec3 colour(rtl_real x)
{
    static const rtl_real stops[6][3] = {{0, 0, 4},      {66, 10, 104},  {147, 38, 103},
                                      {221, 81, 58},  {252, 165, 10}, {252, 255, 164}};
    x = x < 0 ? 0 : x > 1 ? 1 : x;
    rtl_real f = x * 5;
    int i = f >= 5 ? 4 : (int)f;
    f -= (rtl_real)i;
    return v3(stops[i][0] + (stops[i + 1][0] - stops[i][0]) * f, stops[i][1] + (stops[i + 1][1] - stops[i][1]) * f,
              stops[i][2] + (stops[i + 1][2] - stops[i][2]) * f);
}

/* Digits of a 3x5 pixel font, one row of 3 bits per entry, top first. */
static const unsigned char font[10][5] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7},
};

static void put(struct rtl_image *img, int x, int y, rtl_vec3 c)
{
    if (x < 0 || y < 0 || x >= img->width || y >= img->height)
        return;
    float *p = img->data + ((size_t)y * img->width + x) * 3;
    p[0] = (float)c.x, p[1] = (float)c.y, p[2] = (float)c.z;
}

static void label(struct rtl_image *img, int x, int y, long value, int scale)
{
    char text[24];
    snprintf(text, sizeof text, "%ld", value);
    for (int k = 0; text[k]; k++)
        for (int row = 0; row < 5; row++)
            for (int col = 0; col < 3; col++)
                if (font[text[k] - '0'][row] & (4 >> col))
                    for (int dy = 0; dy < scale; dy++)
                        for (int dx = 0; dx < scale; dx++)
                            put(img, x + (k * 4 + col) * scale + dx, y + row * scale + dy, v3(255, 255, 255));
}

/* The bar: a gradient from 0 at the bottom to top at the top, with the
 * counts 0, top/2 and top written beside it. */
static void colour_bar(struct rtl_image *img, int x0, int bar_w, double top)
{
    int h = img->height, margin = h / 20 > 4 ? h / 20 : 4, scale = h >= 300 ? 2 : 1;
    for (int y = margin; y < h - margin; y++) {
        rtl_vec3 c = colour((rtl_real)(h - margin - 1 - y) / (rtl_real)(h - 2 * margin - 1));
        for (int x = x0 + 4; x < x0 + 4 + bar_w / 3; x++)
            put(img, x, y, c);
    }
    int lx = x0 + 8 + bar_w / 3;
    label(img, lx, margin, lround(top), scale);
    label(img, lx, h / 2 - 2 * scale, lround(top / 2), scale);
    label(img, lx, h - margin - 5 * scale, 0, scale);
}

/* The picture of w x h counts: false colour from 0 to the largest, with
 * the bar on the right; *top gets the largest (1 if all are 0). */
static struct rtl_image *picture(const float *count, int w, int h, double *top)
{
    int bar = w / 6 > 48 ? w / 6 : 48;
    struct rtl_image *img = rtl_image_alloc(w + bar, h);
    if (!img)
        return NULL;
    float most = 0;
    for (size_t i = 0; i < (size_t)w * h; i++)
        most = count[i] > most ? count[i] : most;
    *top = most > 0 ? most : 1;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            put(img, x, y, colour((rtl_real)(count[(size_t)y * w + x] / *top)));
    colour_bar(img, w, bar, *top);
    return img;
}

struct rtl_image *rtl_heatmap_render(const struct rtl_scene *s, const rtl_context *ctx, int camera,
                                     const rtl_render_params *p, rtl_heat_kind kind, double *top)
{
    if (!RTL_STATS) {
        rtl_fail(RTL_ERROR_INVALID_ARGUMENT, "heatmap: this library was built with -Dstats=false");
        return NULL;
    }
    const rtl_camera *cam = &s->cameras[camera];
    int w = cam->width, h = cam->height;
    float *cost = malloc((size_t)w * h * sizeof *cost);
    if (!cost) {
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "heatmap: out of memory");
        return NULL;
    }
#pragma omp parallel for schedule(dynamic, 16) num_threads(rtl_thread_count(p->threads))
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            rtl_counters c = {0};
            const rtl_tracer tr = rtl_tracer_make(s, ctx, p, &c);
            rtl_ray r = rtl_camera_ray(cam, x, y);
            rtl_hit hit;
            rtl_closest_hit(&tr, &r, RTL_RAY_PRIMARY, &hit);
            cost[(size_t)y * w + x] = (float)(kind == RTL_HEAT_NODES ? c.box_tests : c.prim_tests);
        }
    struct rtl_image *img = picture(cost, w, h, top);
    free(cost);
    return img;
}

struct rtl_image *rtl_heatmap_of_samples(const struct rtl_image *render, double *top)
{
    if (!render->samples) {
        rtl_fail(RTL_ERROR_INVALID_ARGUMENT,
                 "heatmap spp: the render took one sample a pixel (NumSamples or spp 1): no counts to map");
        return NULL;
    }
    return picture(render->samples, render->width, render->height, top);
}
