/* Linear float RGB OpenEXR through OpenEXR's C API (OpenEXRCore). Values
 * are divided by 255 so that 1.0 is the PNG's white. */
#include <openexr.h>
#include <stdlib.h>
#include <string.h>

#include "image/formats.h"
#include "util/alloc.h"
#include "util/error.h"

static rtl_error exr_fail(const char *path, exr_result_t rv)
{
    return rtl_fail(RTL_ERROR_IO, "%s: EXR write failed: %s", path, exr_get_default_error_message(rv));
}

/* A channel to write: its name and where its first pixel's value lies,
 * stride floats apart. */
typedef struct channel {
    const char *name;
    const float *base;
    int stride;
} channel;

static const channel *find_channel(const channel *ch, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (!strcmp(ch[i].name, name))
            return &ch[i];
    return NULL;
}

static exr_result_t write_chunks(exr_context_t ctx, const struct rtl_image *img, const channel *ch, int nch)
{
    int32_t lines;
    exr_result_t rv = exr_get_scanlines_per_chunk(ctx, 0, &lines);
    exr_encode_pipeline_t enc;
    int have_enc = 0;
    for (int y = 0; rv == EXR_ERR_SUCCESS && y < img->height; y += lines) {
        exr_chunk_info_t chunk;
        if ((rv = exr_write_scanline_chunk_info(ctx, 0, y, &chunk)))
            break;
        rv = have_enc ? exr_encoding_update(ctx, 0, &chunk, &enc) : exr_encoding_initialize(ctx, 0, &chunk, &enc);
        if (rv)
            break;
        have_enc = 1;
        for (int c = 0; c < enc.channel_count; c++) {
            /* The header keeps channels sorted by name, not in our order. */
            const channel *k = find_channel(ch, nch, enc.channels[c].channel_name);
            enc.channels[c].user_pixel_stride = k->stride * (int32_t)sizeof(float);
            enc.channels[c].user_line_stride = img->width * k->stride * (int32_t)sizeof(float);
            enc.channels[c].user_bytes_per_element = sizeof(float);
            enc.channels[c].user_data_type = EXR_PIXEL_FLOAT;
            enc.channels[c].encode_from_ptr = (const uint8_t *)(k->base + (size_t)y * img->width * k->stride);
        }
        if (!(rv = exr_encoding_choose_default_routines(ctx, 0, &enc)))
            rv = exr_encoding_run(ctx, 0, &enc);
    }
    if (have_enc)
        exr_encoding_destroy(ctx, &enc);
    return rv;
}

/* Colour over 255 (1.0 is the PNG's white), and for a sampled render its
 * variance over 255^2, into one buffer: 3 or 6 floats a pixel. */
static float *scaled_planes(const struct rtl_image *img)
{
    size_t n = (size_t)img->width * img->height, per = img->variance ? 6 : 3;
    float *out = rtl_alloc_large(n * per * sizeof *out);
    if (!out)
        return NULL;
    for (size_t i = 0; i < n * 3; i++)
        out[i] = img->data[i] / 255.0f;
    if (img->variance)
        for (size_t i = 0; i < n * 3; i++)
            out[n * 3 + i] = img->variance[i] / (255.0f * 255.0f);
    return out;
}

rtl_error rtl_exr_write(const struct rtl_image *img, const char *path)
{
    float *buf = scaled_planes(img);
    if (!buf)
        return rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "%s: out of memory for the EXR encoder", path);
    const float *var = buf + (size_t)img->width * img->height * 3;
    const channel ch[] = {{"R", buf, 3},          {"G", buf + 1, 3},        {"B", buf + 2, 3},
                          {"samples", img->samples, 1}, {"variance.R", var, 3}, {"variance.G", var + 1, 3},
                          {"variance.B", var + 2, 3}};
    int nch = img->samples && img->variance ? 7 : 3;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t ctx;
    int part;
    exr_result_t rv = exr_start_write(&ctx, path, EXR_WRITE_FILE_DIRECTLY, &init);
    if (rv) {
        free(buf);
        return exr_fail(path, rv);
    }
    if (!(rv = exr_add_part(ctx, "rtlab", EXR_STORAGE_SCANLINE, &part)) &&
        !(rv = exr_initialize_required_attr_simple(ctx, part, img->width, img->height, EXR_COMPRESSION_ZIP)))
        for (int c = 0; c < nch && !rv; c++)
            rv = exr_add_channel(ctx, part, ch[c].name, EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LINEAR, 1, 1);
    if (!rv)
        rv = exr_write_header(ctx);
    if (!rv)
        rv = write_chunks(ctx, img, ch, nch);
    exr_result_t fin = exr_finish(&ctx);
    free(buf);
    if (!rv)
        rv = fin;
    return rv ? exr_fail(path, rv) : RTL_ERROR_NONE;
}
