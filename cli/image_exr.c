/* image_exr.c -- multi-channel scanline OpenEXR through the OpenEXRCore C
 * API (built with DURER_HAVE_EXR).  Channels are 32-bit float, or UINT for
 * 32-bit integer sources; ZIP compressed, written chunk by chunk as bands
 * of rows arrive.  A tile's data window is its pixels, its display window
 * the whole image (OpenEXR's own convention), and its header may carry
 * string attributes.  The bytes go to the caller's stream through a custom
 * write function, so the file can be staged. */
#include "image.h"

#include <openexr.h>
#include <stdlib.h>
#include <string.h>

typedef struct exr_stream {
    FILE *f;
    char *err;
    size_t err_size;
    int failed;
} exr_stream;

static exr_stream *stream_of(exr_const_context_t ctxt)
{
    void *user = NULL;
    exr_get_user_data(ctxt, &user);
    return user;
}

static void on_exr_error(exr_const_context_t ctxt, exr_result_t code, const char *message)
{
    exr_stream *s = stream_of(ctxt);
    if (s && !s->failed) {
        snprintf(s->err, s->err_size, "OpenEXR: %s (%s)", message, exr_get_error_code_as_string(code));
        s->failed = 1;
    }
}

static int64_t write_at(exr_const_context_t ctxt, void *user, const void *buffer, uint64_t size, uint64_t offset,
                        exr_stream_error_func_ptr_t error_cb)
{
    exr_stream *s = user;
    (void)ctxt;
    (void)error_cb;
    if (offset > (uint64_t)0x7FFFFFFFFFFFFFFF || fseeko(s->f, (off_t)offset, SEEK_SET) != 0) return -1;
    if (fwrite(buffer, 1, (size_t)size, s->f) != (size_t)size) return -1;
    return (int64_t)size;
}

/* An EXR being written: the context, and one chunk of planar 4-byte
 * samples (a plane per layout channel) filled as rows arrive and encoded
 * when full. */
typedef struct exr_state {
    exr_stream stream;
    exr_context_t ctxt;
    int lines;       /* scanlines per chunk */
    int filled;      /* rows of the current chunk */
    unsigned char *chunk;
} exr_state;

static int layout_channel(const image_layout *layout, const char *name)
{
    int k;
    for (k = 0; k < layout->channel_count; k++)
        if (strcmp(layout->channels[k].name, name) == 0) return k;
    return 0;
}

static unsigned char *plane_of(const exr_state *e, const image_layout *layout, int c)
{
    return e->chunk + (size_t)c * (size_t)layout->width * (size_t)e->lines * 4;
}

/* Row `row` of a band's channel into row `at` of its plane. */
static void gather(const image_channel *ch, int width, int row, unsigned char *out)
{
    size_t first = (size_t)row * (size_t)width, x;
    for (x = 0; x < (size_t)width; x++) {
        if (ch->source == IMAGE_SOURCE_UINT32) {
            memcpy(out + 4 * x, (const uint32_t *)ch->data + (first + x) * ch->stride, 4);
        } else {
            float v = image_channel_float(ch, first + x);
            memcpy(out + 4 * x, &v, 4);
        }
    }
}

/* Encode the current chunk, which starts `filled` rows before rows_done. */
static exr_result_t write_chunk(exr_state *e, const image_layout *layout, int first_row)
{
    exr_chunk_info_t chunk;
    exr_encode_pipeline_t encoder;
    exr_result_t rv;
    int c;
    memset(&encoder, 0, sizeof encoder);
    rv = exr_write_scanline_chunk_info(e->ctxt, 0, layout->y0 + first_row, &chunk);
    if (rv == EXR_ERR_SUCCESS) rv = exr_encoding_initialize(e->ctxt, 0, &chunk, &encoder);
    if (rv != EXR_ERR_SUCCESS) return rv;
    for (c = 0; c < encoder.channel_count; c++) {
        exr_coding_channel_info_t *info = &encoder.channels[c];
        info->user_bytes_per_element = 4;
        info->user_data_type = info->data_type;
        info->user_pixel_stride = 4;
        info->user_line_stride = layout->width * 4;
        info->encode_from_ptr = plane_of(e, layout, layout_channel(layout, info->channel_name));
    }
    rv = exr_encoding_choose_default_routines(e->ctxt, 0, &encoder);
    if (rv == EXR_ERR_SUCCESS) rv = exr_encoding_run(e->ctxt, 0, &encoder);
    exr_encoding_destroy(e->ctxt, &encoder);
    return rv;
}

static int exr_failed(image_writer *w, exr_result_t rv)
{
    exr_state *e = w->state;
    if (!e->stream.failed) snprintf(w->err, w->err_size, "OpenEXR: %s", exr_get_default_error_message(rv));
    e->stream.failed = 1;
    return -1;
}

int image_exr_begin(image_writer *w)
{
    const image_layout *l = &w->layout;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_attr_box2i_t data, display;
    exr_attr_v2f_t centre;
    exr_state *e = calloc(1, sizeof *e);
    exr_result_t rv;
    int part = 0, c;
    w->state = e;
    if (!e) {
        snprintf(w->err, w->err_size, "out of memory");
        return -1;
    }
    /* (the vectors are anonymous unions: set by member) */
    data.min.x = l->x0;
    data.min.y = l->y0;
    data.max.x = l->x0 + l->width - 1;
    data.max.y = l->y0 + l->height - 1;
    display.min.x = display.min.y = 0;
    display.max.x = l->full_width - 1;
    display.max.y = l->full_height - 1;
    centre.x = centre.y = 0;
    e->stream.f = w->f;
    e->stream.err = w->err;
    e->stream.err_size = w->err_size;
    init.user_data = &e->stream;
    init.write_fn = write_at;
    init.error_handler_fn = on_exr_error;
    init.max_image_width = l->full_width;
    init.max_image_height = l->full_height;
    rv = exr_start_write(&e->ctxt, "durer.exr", EXR_WRITE_FILE_DIRECTLY, &init);
    if (rv == EXR_ERR_SUCCESS) rv = exr_add_part(e->ctxt, "rgba", EXR_STORAGE_SCANLINE, &part);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_initialize_required_attr(e->ctxt, part, &display, &data, 1.0f, &centre, 1.0f,
                                          EXR_LINEORDER_INCREASING_Y, EXR_COMPRESSION_ZIP);
    for (c = 0; c < l->channel_count && rv == EXR_ERR_SUCCESS; c++) {
        exr_pixel_type_t type = l->channels[c].source == IMAGE_SOURCE_UINT32 ? EXR_PIXEL_UINT : EXR_PIXEL_FLOAT;
        rv = exr_add_channel(e->ctxt, part, l->channels[c].name, type, EXR_PERCEPTUALLY_LINEAR, 1, 1);
    }
    for (c = 0; c < l->attribute_count && rv == EXR_ERR_SUCCESS; c++)
        rv = exr_attr_set_string(e->ctxt, part, l->attributes[c].name, l->attributes[c].value);
    if (rv == EXR_ERR_SUCCESS) rv = exr_write_header(e->ctxt);
    if (rv == EXR_ERR_SUCCESS) rv = exr_get_scanlines_per_chunk(e->ctxt, part, &e->lines);
    if (rv == EXR_ERR_SUCCESS) {
        e->chunk = malloc((size_t)l->channel_count * (size_t)l->width * (size_t)e->lines * 4);
        if (!e->chunk) rv = EXR_ERR_OUT_OF_MEMORY;
    }
    return rv == EXR_ERR_SUCCESS ? 0 : exr_failed(w, rv);
}

int image_exr_rows(image_writer *w, const image_channel *channels, int lines)
{
    exr_state *e = w->state;
    const image_layout *l = &w->layout;
    int k, c;
    for (k = 0; k < lines; k++) {
        int row = w->rows_done + k;
        for (c = 0; c < l->channel_count; c++)
            gather(&channels[c], l->width, k, plane_of(e, l, c) + (size_t)e->filled * (size_t)l->width * 4);
        e->filled++;
        if (e->filled == e->lines || row + 1 == l->height) {
            exr_result_t rv = write_chunk(e, l, row + 1 - e->filled);
            if (rv != EXR_ERR_SUCCESS) return exr_failed(w, rv);
            e->filled = 0;
        }
    }
    return 0;
}

int image_exr_end(image_writer *w, int complete)
{
    exr_state *e = w->state;
    int status = 0;
    if (!e) return 0;
    if (e->ctxt) {
        exr_result_t rv = exr_finish(&e->ctxt);
        if (complete && rv != EXR_ERR_SUCCESS) status = exr_failed(w, rv);
    }
    status = complete && e->stream.failed ? -1 : status;
    free(e->chunk);
    free(e);
    w->state = NULL;
    return status;
}
