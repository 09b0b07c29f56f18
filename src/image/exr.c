/* Linear float RGB OpenEXR through OpenEXR's C API (OpenEXRCore). Values
 * are divided by 255 so that 1.0 is the PNG's white. */
#include <openexr.h>
#include <stdlib.h>
#include <string.h>

#include "image/image.h"
#include "util/alloc.h"
#include "util/error.h"

static rtl_error exr_fail(const char *path, exr_result_t rv)
{
    return rtl_fail(RTL_ERROR_IO, "%s: EXR write failed: %s", path, exr_get_default_error_message(rv));
}

static exr_result_t write_chunks(exr_context_t ctx, const struct rtl_image *img, const float *rgb)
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
            /* The header keeps channels sorted by name: B, G, R. */
            int off = enc.channels[c].channel_name[0] == 'R' ? 0 : enc.channels[c].channel_name[0] == 'G' ? 1 : 2;
            enc.channels[c].user_pixel_stride = 3 * sizeof(float);
            enc.channels[c].user_line_stride = img->width * 3 * (int32_t)sizeof(float);
            enc.channels[c].user_bytes_per_element = sizeof(float);
            enc.channels[c].user_data_type = EXR_PIXEL_FLOAT;
            enc.channels[c].encode_from_ptr = (const uint8_t *)(rgb + (size_t)y * img->width * 3 + off);
        }
        if (!(rv = exr_encoding_choose_default_routines(ctx, 0, &enc)))
            rv = exr_encoding_run(ctx, 0, &enc);
    }
    if (have_enc)
        exr_encoding_destroy(ctx, &enc);
    return rv;
}

rtl_error rtl_exr_write(const struct rtl_image *img, const char *path)
{
    size_t n = (size_t)img->width * img->height * 3;
    float *rgb = rtl_alloc_large(n * sizeof *rgb);
    if (!rgb)
        return rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "%s: out of memory for the EXR encoder", path);
    for (size_t i = 0; i < n; i++)
        rgb[i] = img->data[i] / 255.0f;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t ctx;
    int part;
    exr_result_t rv = exr_start_write(&ctx, path, EXR_WRITE_FILE_DIRECTLY, &init);
    if (rv) {
        free(rgb);
        return exr_fail(path, rv);
    }
    if (!(rv = exr_add_part(ctx, "rtlab", EXR_STORAGE_SCANLINE, &part)) &&
        !(rv = exr_initialize_required_attr_simple(ctx, part, img->width, img->height, EXR_COMPRESSION_ZIP))) {
        static const char *const names[] = {"R", "G", "B"};
        for (int c = 0; c < 3 && !rv; c++)
            rv = exr_add_channel(ctx, part, names[c], EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LINEAR, 1, 1);
    }
    if (!rv)
        rv = exr_write_header(ctx);
    if (!rv)
        rv = write_chunks(ctx, img, rgb);
    exr_result_t fin = exr_finish(&ctx);
    free(rgb);
    if (!rv)
        rv = fin;
    return rv ? exr_fail(path, rv) : RTL_ERROR_NONE;
}
