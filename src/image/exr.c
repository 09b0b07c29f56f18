/* Linear float RGB OpenEXR through OpenEXR's C API (OpenEXRCore). Values
 * are divided by 255 so that 1.0 is the PNG's white. */
#include <openexr.h>
#include <stdlib.h>
#include <string.h>

#include "image/formats.h"
#include "util/error.h"

static rtl_error exr_fail(const char *path, exr_result_t rv)
{
    return rtl_fail(RTL_ERROR_IO, "%s: EXR write failed: %s", path, exr_get_default_error_message(rv));
}

/* The channels a chunk is written from: a chunk's rows are copied into
 * one small buffer (colour over 255, variance over 255^2, samples), so no
 * plane of the whole image is made (a fresh 8-16 MiB array costs this
 * VM's page faults as much as the deflate: docs/performance.md, "Time to
 * the image"). Each name's values start at plane (0-6) of a pixel's 7. */
typedef struct channel {
    const char *name;
    int plane;
} channel;

static const channel CHANNELS[] = {{"R", 0},       {"G", 1},          {"B", 2},         {"variance.R", 3},
                                   {"variance.G", 4}, {"variance.B", 5}, {"samples", 6}};
enum { PLANES = 7 };

static int find_plane(int nch, const char *name)
{
    for (int i = 0; i < nch; i++)
        if (!strcmp(CHANNELS[i].name, name))
            return CHANNELS[i].plane;
    return 0;
}

/* Rows y0 .. y0 + rows - 1 of img into out, PLANES floats a pixel. */
static void scale_rows(const struct rtl_image *img, int y0, int rows, float *out)
{
    size_t first = (size_t)y0 * img->width, n = (size_t)rows * img->width;
    for (size_t i = 0; i < n; i++) {
        const float *c = img->data + (first + i) * 3;
        float *o = out + i * PLANES;
        for (int k = 0; k < 3; k++)
            o[k] = c[k] / 255.0f;
        if (img->variance)
            for (int k = 0; k < 3; k++)
                o[3 + k] = img->variance[(first + i) * 3 + k] / (255.0f * 255.0f);
        if (img->samples)
            o[6] = img->samples[first + i];
    }
}

/* exr_encoding_run's last two steps, waiting for the chunk's turn and
 * writing it, left to write_chunks, which writes the chunks in the file's
 * order: the chunk stays compressed in its pipeline. */
static exr_result_t leave_to_caller(exr_encode_pipeline_t *enc)
{
    (void)enc;
    return EXR_ERR_SUCCESS;
}

/* One chunk scaled into buf and compressed, left in enc to be written. */
static exr_result_t encode_chunk(exr_context_t ctx, const struct rtl_image *img, int nch,
                                 const exr_chunk_info_t *chunk, exr_encode_pipeline_t *enc, int *have_enc,
                                 float *buf)
{
    exr_result_t rv = *have_enc ? exr_encoding_update(ctx, 0, chunk, enc) : exr_encoding_initialize(ctx, 0, chunk, enc);
    if (rv)
        return rv;
    *have_enc = 1;
    scale_rows(img, chunk->start_y, chunk->height, buf);
    for (int c = 0; c < enc->channel_count; c++) {
        /* The header keeps channels sorted by name, not in our order. */
        const int plane = find_plane(nch, enc->channels[c].channel_name);
        enc->channels[c].user_pixel_stride = PLANES * (int32_t)sizeof(float);
        enc->channels[c].user_line_stride = img->width * PLANES * (int32_t)sizeof(float);
        enc->channels[c].user_bytes_per_element = sizeof(float);
        enc->channels[c].user_data_type = EXR_PIXEL_FLOAT;
        enc->channels[c].encode_from_ptr = (const uint8_t *)(buf + plane);
    }
    if (!(rv = exr_encoding_choose_default_routines(ctx, 0, enc))) {
        enc->yield_until_ready_fn = leave_to_caller;
        enc->write_fn = leave_to_caller;
        rv = exr_encoding_run(ctx, 0, enc);
    }
    return rv;
}

/* The chunks deflated on every core (zlib was most of a write: 80 ms of
 * an 800x800 sampled image's), each thread a chunk at a time with its own
 * pipeline, and written one after another in the order of their rows, as
 * the file's line order asks: the same file as one thread writes. */
static exr_result_t write_chunks(exr_context_t ctx, const struct rtl_image *img, int nch)
{
    int32_t lines;
    exr_result_t rv = exr_get_scanlines_per_chunk(ctx, 0, &lines);
    if (rv)
        return rv;
    const int nchunks = (img->height + lines - 1) / lines;
    exr_chunk_info_t *chunks = malloc((size_t)nchunks * sizeof *chunks);
    if (!chunks)
        return EXR_ERR_OUT_OF_MEMORY;
    for (int i = 0; i < nchunks && !rv; i++)
        rv = exr_write_scanline_chunk_info(ctx, 0, i * lines, &chunks[i]);
    if (rv) {
        free(chunks);
        return rv;
    }
    const size_t buf_floats = (size_t)lines * img->width * PLANES;
#pragma omp parallel if (nchunks > 1)
    {
        float *buf = malloc(buf_floats * sizeof *buf);
        exr_encode_pipeline_t enc;
        int have_enc = 0;
#pragma omp for ordered schedule(static, 1)
        for (int i = 0; i < nchunks; i++) {
            exr_result_t mine;
#pragma omp atomic read
            mine = rv;
            if (!mine)
                mine = buf ? encode_chunk(ctx, img, nch, &chunks[i], &enc, &have_enc, buf) : EXR_ERR_OUT_OF_MEMORY;
#pragma omp ordered
            {
                if (!rv && !mine)
                    mine = exr_write_scanline_chunk(ctx, 0, chunks[i].start_y, enc.compressed_buffer,
                                                    enc.compressed_bytes);
                if (!rv && mine) {
#pragma omp atomic write
                    rv = mine;
                }
            }
        }
        if (have_enc)
            exr_encoding_destroy(ctx, &enc);
        free(buf);
    }
    free(chunks);
    return rv;
}

rtl_error rtl_exr_write(const struct rtl_image *img, const char *path)
{
    /* R, G, B; then the variance and sample count of a sampled render. */
    const int nch = img->samples && img->variance ? 7 : 3;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t ctx;
    int part;
    exr_result_t rv = exr_start_write(&ctx, path, EXR_WRITE_FILE_DIRECTLY, &init);
    if (rv)
        return exr_fail(path, rv);
    if (!(rv = exr_add_part(ctx, "rtlab", EXR_STORAGE_SCANLINE, &part)) &&
        !(rv = exr_initialize_required_attr_simple(ctx, part, img->width, img->height, EXR_COMPRESSION_ZIP)))
        for (int c = 0; c < nch && !rv; c++)
            rv = exr_add_channel(ctx, part, CHANNELS[c].name, EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LINEAR, 1, 1);
    /* zlib's fastest level: files 1 % larger, the write a third faster
     * (docs/performance.md, "Time to the image"). */
    if (!rv)
        rv = exr_set_zip_compression_level(ctx, part, 1);
    if (!rv)
        rv = exr_write_header(ctx);
    if (!rv)
        rv = write_chunks(ctx, img, nch);
    exr_result_t fin = exr_finish(&ctx);
    if (!rv)
        rv = fin;
    return rv ? exr_fail(path, rv) : RTL_ERROR_NONE;
}

/* ---- reading ------------------------------------------------------------ */

/* The channel a file's R, G, B (or Y, a grey image) fills: 0-2, or -1. */
static int rgb_index(const char *name, int grey)
{
    if (grey)
        return !strcmp(name, "Y") ? 0 : -1;
    return !strcmp(name, "R") ? 0 : !strcmp(name, "G") ? 1 : !strcmp(name, "B") ? 2 : -1;
}

/* One chunk (scanlines or a tile) at column x0, row y0 of the data window
 * into rgb (w floats x 3 a row), each channel converted to float by the
 * library; a grey file's Y fills channel 0 and is copied after. */
static exr_result_t read_chunk(exr_context_t ctx, const exr_chunk_info_t *chunk, exr_decode_pipeline_t *dec,
                               int *have_dec, float *rgb, int w, int x0, int y0, int grey)
{
    exr_result_t rv = *have_dec ? exr_decoding_update(ctx, 0, chunk, dec) : exr_decoding_initialize(ctx, 0, chunk, dec);
    if (rv)
        return rv;
    *have_dec = 1;
    for (int c = 0; c < dec->channel_count; c++) {
        int k = rgb_index(dec->channels[c].channel_name, grey);
        dec->channels[c].decode_to_ptr = k < 0 ? NULL : (uint8_t *)(rgb + ((size_t)y0 * w + x0) * 3 + k);
        dec->channels[c].user_pixel_stride = 3 * (int32_t)sizeof(float);
        dec->channels[c].user_line_stride = w * 3 * (int32_t)sizeof(float);
        dec->channels[c].user_bytes_per_element = sizeof(float);
        dec->channels[c].user_data_type = EXR_PIXEL_FLOAT;
    }
    if (!(rv = exr_decoding_choose_default_routines(ctx, 0, dec)))
        rv = exr_decoding_run(ctx, 0, dec);
    return rv;
}

/* Every chunk of level 0, scanline or tiled. */
static exr_result_t read_chunks(exr_context_t ctx, exr_storage_t storage, float *rgb, int w, int h, exr_attr_box2i_t dw,
                                int grey)
{
    exr_decode_pipeline_t dec;
    int have_dec = 0;
    exr_result_t rv = EXR_ERR_SUCCESS;
    exr_chunk_info_t chunk;
    if (storage == EXR_STORAGE_SCANLINE) {
        int32_t lines;
        rv = exr_get_scanlines_per_chunk(ctx, 0, &lines);
        for (int y = 0; !rv && y < h; y += lines)
            if (!(rv = exr_read_scanline_chunk_info(ctx, 0, dw.min.y + y, &chunk)))
                rv = read_chunk(ctx, &chunk, &dec, &have_dec, rgb, w, 0, chunk.start_y - dw.min.y, grey);
    } else {
        int32_t tw, th;
        rv = exr_get_tile_sizes(ctx, 0, 0, 0, &tw, &th);
        for (int ty = 0; !rv && ty * th < h; ty++)
            for (int tx = 0; !rv && tx * tw < w; tx++)
                if (!(rv = exr_read_tile_chunk_info(ctx, 0, tx, ty, 0, 0, &chunk)))
                    rv = read_chunk(ctx, &chunk, &dec, &have_dec, rgb, w, tx * tw, ty * th, grey);
    }
    if (have_dec)
        exr_decoding_destroy(ctx, &dec);
    return rv;
}

/* Whether the part has R, G and B, or else Y (grey); 0 if neither. */
static int colour_channels(exr_context_t ctx, int *grey)
{
    const exr_attr_chlist_t *chl;
    if (exr_get_channels(ctx, 0, &chl))
        return 0;
    int found[4] = {0};
    for (int i = 0; i < chl->num_channels; i++) {
        const char *n = chl->entries[i].name.str;
        int k = rgb_index(n, 0);
        if (k >= 0 && chl->entries[i].x_sampling == 1 && chl->entries[i].y_sampling == 1)
            found[k] = 1;
        if (!strcmp(n, "Y"))
            found[3] = 1;
    }
    *grey = !(found[0] && found[1] && found[2]);
    return !*grey || found[3];
}

float *rtl_exr_read(const char *path, int *w, int *h)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t ctx;
    exr_result_t rv = exr_start_read(&ctx, path, &init);
    if (rv) {
        rtl_fail(RTL_ERROR_INVALID_SCENE, "%s: not an EXR image rtlab reads (%s)", path, exr_get_default_error_message(rv));
        return NULL;
    }
    exr_storage_t storage;
    exr_attr_box2i_t dw;
    int grey = 0;
    float *rgb = NULL;
    const char *why = NULL;
    if ((rv = exr_get_storage(ctx, 0, &storage)) || (rv = exr_get_data_window(ctx, 0, &dw)))
        why = exr_get_default_error_message(rv);
    else if (storage != EXR_STORAGE_SCANLINE && storage != EXR_STORAGE_TILED)
        why = "deep data, not an image";
    else if (!colour_channels(ctx, &grey))
        why = "no R, G, B (or Y) channels at full resolution";
    else {
        *w = dw.max.x - dw.min.x + 1, *h = dw.max.y - dw.min.y + 1;
        size_t n = (size_t)*w * (size_t)*h;
        if (!(rgb = calloc(n * 3, sizeof *rgb)))
            why = "out of memory";
        else if ((rv = read_chunks(ctx, storage, rgb, *w, *h, dw, grey)))
            why = exr_get_default_error_message(rv);
        else if (grey)
            for (size_t i = 0; i < n; i++)
                rgb[3 * i + 1] = rgb[3 * i + 2] = rgb[3 * i];
    }
    exr_finish(&ctx);
    if (why) {
        free(rgb);
        rtl_fail(RTL_ERROR_INVALID_SCENE, "%s: cannot read this EXR: %s", path, why);
        return NULL;
    }
    return rgb;
}
