/* image_exr_read.c -- scanline OpenEXR files read back through OpenEXRCore
 * (built with DURER_HAVE_EXR), for durer merge: the windows, channels and
 * string attributes of a tile, a check that every chunk lies within the
 * file, and rows decoded on demand, one chunk kept decoded. */
#include "image.h"

#include <openexr.h>
#include <stdlib.h>
#include <string.h>

struct image_reader {
    exr_context_t ctxt;
    image_tile_info info;
    char *err;
    size_t err_size;
    int failed;
    int chunk_y, chunk_lines; /* the chunk decoded now (chunk_lines 0: none) */
    unsigned char *chunk;     /* its planes, a channel each, 4 bytes a sample */
};

static void on_read_error(exr_const_context_t ctxt, exr_result_t code, const char *message)
{
    void *user = NULL;
    image_reader *r;
    exr_get_user_data(ctxt, &user);
    r = user;
    if (r && !r->failed) {
        snprintf(r->err, r->err_size, "%s (%s)", message, exr_get_error_code_as_string(code));
        r->failed = 1;
    }
}

static int read_failed(image_reader *r, const char *path, exr_result_t rv)
{
    char why[256];
    snprintf(why, sizeof why, "%s", r->failed ? r->err : exr_get_default_error_message(rv));
    snprintf(r->err, r->err_size, "%s: %s", path, why);
    r->failed = 1;
    return -1;
}

static void copy_attribute(exr_const_context_t ctxt, const char *name, char *out, size_t size)
{
    const char *value = NULL;
    int32_t length = 0;
    out[0] = '\0';
    if (exr_attr_get_string(ctxt, 0, name, &length, &value) == EXR_ERR_SUCCESS && value)
        snprintf(out, size, "%.*s", (int)length, value);
}

/* Every chunk's place in the file: OpenEXRCore refuses the chunk info of
 * one whose offset or size goes past the end, as a truncated file's do. */
static int check_chunks(image_reader *r, const char *path)
{
    int32_t lines = 0, y;
    exr_result_t rv = exr_get_scanlines_per_chunk(r->ctxt, 0, &lines);
    if (rv != EXR_ERR_SUCCESS || lines <= 0) return read_failed(r, path, rv);
    for (y = r->info.y0; y < r->info.y0 + r->info.height; y += lines) {
        exr_chunk_info_t chunk;
        rv = exr_read_scanline_chunk_info(r->ctxt, 0, y, &chunk);
        if (rv != EXR_ERR_SUCCESS) {
            snprintf(r->err, r->err_size, "%s: truncated or damaged: the chunk of row %d cannot be read", path, y);
            return -1;
        }
    }
    r->chunk = malloc((size_t)r->info.channel_count * (size_t)r->info.width * (size_t)lines * 4);
    if (!r->chunk) return read_failed(r, path, EXR_ERR_OUT_OF_MEMORY);
    return 0;
}

static int read_header(image_reader *r, const char *path)
{
    exr_attr_box2i_t data, display;
    const exr_attr_chlist_t *channels = NULL;
    exr_storage_t storage;
    exr_result_t rv = exr_get_data_window(r->ctxt, 0, &data);
    int c;
    if (rv == EXR_ERR_SUCCESS) rv = exr_get_display_window(r->ctxt, 0, &display);
    if (rv == EXR_ERR_SUCCESS) rv = exr_get_channels(r->ctxt, 0, &channels);
    if (rv == EXR_ERR_SUCCESS) rv = exr_get_storage(r->ctxt, 0, &storage);
    if (rv != EXR_ERR_SUCCESS) return read_failed(r, path, rv);
    if (storage != EXR_STORAGE_SCANLINE || display.min.x != 0 || display.min.y != 0 ||
        channels->num_channels > IMAGE_MAX_CHANNELS) {
        snprintf(r->err, r->err_size, "%s: not a scanline image with its display window at (0, 0) and at most %d "
                 "channels, as durer writes",
                 path, IMAGE_MAX_CHANNELS);
        return -1;
    }
    r->info.x0 = data.min.x;
    r->info.y0 = data.min.y;
    r->info.width = data.max.x - data.min.x + 1;
    r->info.height = data.max.y - data.min.y + 1;
    r->info.full_width = display.max.x + 1;
    r->info.full_height = display.max.y + 1;
    r->info.channel_count = channels->num_channels;
    for (c = 0; c < channels->num_channels; c++) {
        const exr_attr_chlist_entry_t *e = &channels->entries[c];
        if ((e->pixel_type != EXR_PIXEL_FLOAT && e->pixel_type != EXR_PIXEL_UINT) || e->x_sampling != 1 ||
            e->y_sampling != 1) {
            snprintf(r->err, r->err_size, "%s: channel %.*s is not a 32-bit float or uint one sampled at every pixel",
                     path, (int)e->name.length, e->name.str);
            return -1;
        }
        snprintf(r->info.channel_names[c], sizeof r->info.channel_names[c], "%.*s", (int)e->name.length,
                 e->name.str);
        r->info.sources[c] = e->pixel_type == EXR_PIXEL_UINT ? IMAGE_SOURCE_UINT32 : IMAGE_SOURCE_FLOAT;
    }
    copy_attribute(r->ctxt, IMAGE_ATTRIBUTE_SCENE, r->info.scene, sizeof r->info.scene);
    copy_attribute(r->ctxt, IMAGE_ATTRIBUTE_OPTIONS, r->info.options, sizeof r->info.options);
    return 0;
}

image_reader *image_reader_open(const char *path, image_tile_info *info, char *err, size_t err_size)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    image_reader *r = calloc(1, sizeof *r);
    exr_result_t rv;
    if (!r) {
        snprintf(err, err_size, "out of memory");
        return NULL;
    }
    r->err = err;
    r->err_size = err_size;
    init.user_data = r;
    init.error_handler_fn = on_read_error;
    rv = exr_start_read(&r->ctxt, path, &init);
    if (rv != EXR_ERR_SUCCESS) {
        read_failed(r, path, rv);
        image_reader_close(r);
        return NULL;
    }
    if (read_header(r, path) != 0 || check_chunks(r, path) != 0) {
        image_reader_close(r);
        return NULL;
    }
    *info = r->info;
    return r;
}

static unsigned char *chunk_plane(const image_reader *r, int c)
{
    return r->chunk + (size_t)c * (size_t)r->info.width * (size_t)r->chunk_lines * 4;
}

/* Decode the chunk holding row y. */
static int decode_chunk(image_reader *r, int y)
{
    exr_chunk_info_t chunk;
    exr_decode_pipeline_t decoder;
    exr_result_t rv;
    int c;
    memset(&decoder, 0, sizeof decoder);
    rv = exr_read_scanline_chunk_info(r->ctxt, 0, y, &chunk);
    if (rv == EXR_ERR_SUCCESS) rv = exr_decoding_initialize(r->ctxt, 0, &chunk, &decoder);
    if (rv != EXR_ERR_SUCCESS) return read_failed(r, "decoding", rv);
    r->chunk_y = chunk.start_y;
    r->chunk_lines = chunk.height;
    for (c = 0; c < decoder.channel_count; c++) {
        exr_coding_channel_info_t *ch = &decoder.channels[c];
        ch->user_bytes_per_element = 4;
        ch->user_data_type = ch->data_type;
        ch->user_pixel_stride = 4;
        ch->user_line_stride = r->info.width * 4;
        ch->decode_to_ptr = chunk_plane(r, c); /* the decoder's channels are the file's, in its order */
    }
    rv = exr_decoding_choose_default_routines(r->ctxt, 0, &decoder);
    if (rv == EXR_ERR_SUCCESS) rv = exr_decoding_run(r->ctxt, 0, &decoder);
    exr_decoding_destroy(r->ctxt, &decoder);
    if (rv != EXR_ERR_SUCCESS) {
        r->chunk_lines = 0;
        return read_failed(r, "decoding", rv);
    }
    return 0;
}

int image_reader_rows(image_reader *r, int y0, int y1, unsigned char *const *planes, size_t line_bytes)
{
    int y = y0, c;
    while (y < y1) {
        int row, last;
        if (!(r->chunk_lines > 0 && y >= r->chunk_y && y < r->chunk_y + r->chunk_lines) && decode_chunk(r, y) != 0)
            return -1;
        last = r->chunk_y + r->chunk_lines < y1 ? r->chunk_y + r->chunk_lines : y1;
        for (row = y; row < last; row++)
            for (c = 0; c < r->info.channel_count; c++)
                memcpy(planes[c] + (size_t)(row - y0) * line_bytes,
                       chunk_plane(r, c) + (size_t)(row - r->chunk_y) * (size_t)r->info.width * 4,
                       (size_t)r->info.width * 4);
        y = last;
    }
    return 0;
}

void image_reader_close(image_reader *r)
{
    if (!r) return;
    if (r->ctxt) exr_finish(&r->ctxt);
    free(r->chunk);
    free(r);
}
