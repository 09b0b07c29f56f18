#include "textures/mipmap.h"

#include <math.h>
#include <stdlib.h>

/* The level below halved: texel (i, j) the mean of (2i, 2j) .. (2i+1,
 * 2j+1), an odd last row or column added to the texel before it. */
static float *halve(const rtl_mip_level *b, int w, int h)
{
    float *out = malloc((size_t)w * (size_t)h * 3 * sizeof *out);
    if (!out)
        return NULL;
    for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++) {
            int x1 = i == w - 1 ? b->w : 2 * i + 2, y1 = j == h - 1 ? b->h : 2 * j + 2;
            double sum[3] = {0, 0, 0};
            int n = 0;
            for (int y = 2 * j; y < y1; y++)
                for (int x = 2 * i; x < x1; x++, n++)
                    for (int c = 0; c < 3; c++)
                        sum[c] += b->rgb[3 * ((size_t)y * (size_t)b->w + (size_t)x) + (size_t)c];
            for (int c = 0; c < 3; c++)
                out[3 * ((size_t)j * (size_t)w + (size_t)i) + (size_t)c] = (float)(sum[c] / n);
        }
    return out;
}

rtl_mipmap *rtl_mipmap_make(float *rgb, int w, int h)
{
    rtl_mipmap *m = calloc(1, sizeof *m);
    if (!m) {
        free(rgb);
        return NULL;
    }
    m->level[0] = (rtl_mip_level){w, h, rgb};
    m->nlevels = 1;
    m->refs = 1;
    while (m->nlevels < RTL_MIP_LEVELS && (m->level[m->nlevels - 1].w > 1 || m->level[m->nlevels - 1].h > 1)) {
        const rtl_mip_level *b = &m->level[m->nlevels - 1];
        int lw = b->w > 1 ? b->w / 2 : 1, lh = b->h > 1 ? b->h / 2 : 1;
        float *t = halve(b, lw, lh);
        if (!t) {
            rtl_mipmap_free(m);
            return NULL;
        }
        m->level[m->nlevels++] = (rtl_mip_level){lw, lh, t};
    }
    return m;
}

rtl_mipmap *rtl_mipmap_hold(rtl_mipmap *m)
{
    m->refs++;
    return m;
}

void rtl_mipmap_free(rtl_mipmap *m)
{
    if (!m || --m->refs > 0)
        return;
    for (int l = 0; l < m->nlevels; l++)
        free(m->level[l].rgb);
    free(m);
}

/* i mod n in [0, n): most lookups fall inside the image, which needs no
 * division (a bilinear lookup made eight). */
static int wrap(long i, int n)
{
    if ((unsigned long)i < (unsigned long)n)
        return (int)i;
    long r = i % n;
    return (int)(r < 0 ? r + n : r);
}

static rtl_vec3 texel(const rtl_mip_level *l, long i, long j)
{
    const float *t = &l->rgb[3 * ((size_t)wrap(j, l->h) * (size_t)l->w + (size_t)wrap(i, l->w))];
    return v3(t[0], t[1], t[2]);
}

static const rtl_mip_level *level_of(const rtl_mipmap *m, int l)
{
    return &m->level[l < 0 ? 0 : l >= m->nlevels ? m->nlevels - 1 : l];
}

rtl_vec3 rtl_mipmap_nearest(const rtl_mipmap *m, int l, rtl_real u, rtl_real v)
{
    const rtl_mip_level *lv = level_of(m, l);
    return texel(lv, rtl_floor_long((double)u * lv->w), rtl_floor_long((double)v * lv->h));
}

rtl_vec3 rtl_mipmap_bilinear(const rtl_mipmap *m, int l, rtl_real u, rtl_real v)
{
    const rtl_mip_level *lv = level_of(m, l);
    double x = (double)u * lv->w - 0.5, y = (double)v * lv->h - 0.5;
    long i = rtl_floor_long(x), j = rtl_floor_long(y);
    rtl_real fx = (rtl_real)(x - (double)i), fy = (rtl_real)(y - (double)j);
    rtl_vec3 top = v3_add(v3_scale(texel(lv, i, j), 1 - fx), v3_scale(texel(lv, i + 1, j), fx));
    rtl_vec3 bottom = v3_add(v3_scale(texel(lv, i, j + 1), 1 - fx), v3_scale(texel(lv, i + 1, j + 1), fx));
    return v3_add(v3_scale(top, 1 - fy), v3_scale(bottom, fy));
}

rtl_vec3 rtl_mipmap_trilinear(const rtl_mipmap *m, rtl_real lod, rtl_real u, rtl_real v)
{
    rtl_real top = (rtl_real)(m->nlevels - 1);
    lod = lod < 0 ? 0 : lod > top ? top : lod;
    int l = (int)lod;
    rtl_real f = lod - (rtl_real)l;
    rtl_vec3 fine = rtl_mipmap_bilinear(m, l, u, v);
    if (f == 0)
        return fine;
    return v3_add(v3_scale(fine, 1 - f), v3_scale(rtl_mipmap_bilinear(m, l + 1, u, v), f));
}

rtl_real rtl_mipmap_lod(const rtl_mipmap *m, rtl_real width_u, rtl_real width_v)
{
    double texels = fmax((double)width_u * m->level[0].w, (double)width_v * m->level[0].h);
    return texels > 1.0 ? (rtl_real)log2(texels) : 0;
}
