/* read_image.c -- image readers for the CLI tests. */
#include "read_image.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef DURER_HAVE_PNG
#include <png.h>
#endif
#ifdef DURER_HAVE_EXR
#include <openexr.h>
#endif

/* The header fields of a netpbm-style file: MAGIC W H MAX, then one byte. */
static FILE *open_header(const char *path, const char *magic, int *width, int *height, double *scale)
{
    FILE *f = fopen(path, "rb");
    char m[3] = {0, 0, 0};
    if (!f) return NULL;
    if (fread(m, 1, 2, f) != 2 || strcmp(m, magic) != 0 || fscanf(f, "%d %d %lf", width, height, scale) != 3 ||
        fgetc(f) != '\n' || *width <= 0 || *height <= 0) {
        fclose(f);
        return NULL;
    }
    return f;
}

int read_ppm(const char *path, int *width, int *height, unsigned char **rgb)
{
    double maxval;
    FILE *f = open_header(path, "P6", width, height, &maxval);
    size_t n;
    int extra;
    if (!f) return -1;
    n = (size_t)*width * (size_t)*height * 3;
    *rgb = malloc(n);
    extra = *rgb && fread(*rgb, 1, n, f) == n ? fgetc(f) : 0;
    fclose(f);
    if (!*rgb || maxval != 255 || extra != EOF) {
        free(*rgb);
        *rgb = NULL;
        return -1;
    }
    return 0;
}

int read_pfm(const char *path, int *width, int *height, float **rgb)
{
    double scale;
    FILE *f = open_header(path, "PF", width, height, &scale);
    size_t row = 0, samples, k;
    unsigned char *bytes = NULL;
    int y, ok = 0;
    if (!f) return -1;
    samples = (size_t)*width * (size_t)*height * 3;
    bytes = malloc(samples * 4);
    *rgb = malloc(samples * sizeof(float));
    if (bytes && *rgb && scale < 0 && fread(bytes, 4, samples, f) == samples && fgetc(f) == EOF) ok = 1;
    fclose(f);
    if (ok) {
        /* little-endian (negative scale), file rows bottom-up */
        row = (size_t)*width * 3;
        for (y = 0; y < *height; y++) {
            for (k = 0; k < row; k++) {
                const unsigned char *b = bytes + 4 * ((size_t)(*height - 1 - y) * row + k);
                uint32_t bits = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
                memcpy(&(*rgb)[(size_t)y * row + k], &bits, 4);
            }
        }
    }
    free(bytes);
    if (!ok) {
        free(*rgb);
        *rgb = NULL;
        return -1;
    }
    return 0;
}

/* PNG chunks by hand, not through libpng, so that a test sees exactly
 * which chunks the file holds (libpng derives a gamma from sRGB). */
static uint32_t be32(const unsigned char *b)
{
    return (uint32_t)b[0] << 24 | (uint32_t)b[1] << 16 | (uint32_t)b[2] << 8 | (uint32_t)b[3];
}

long read_png_chunk(const char *path, const char *type, unsigned char *data, size_t size)
{
    static const unsigned char signature[8] = {137, 'P', 'N', 'G', '\r', '\n', 26, '\n'};
    unsigned char head[8];
    long found = -1;
    FILE *f = fopen(path, "rb");
    if (!f) return -2;
    if (fread(head, 1, 8, f) != 8 || memcmp(head, signature, 8) != 0) {
        fclose(f);
        return -2;
    }
    for (;;) {
        uint32_t length;
        if (fread(head, 1, 8, f) != 8) { /* no IEND: not a whole PNG */
            found = -2;
            break;
        }
        length = be32(head);
        if (length > 0x7FFFFFFF) {
            found = -2;
            break;
        }
        if (memcmp(head + 4, type, 4) == 0 && found == -1) {
            size_t n = length < size ? length : size;
            if (fread(data, 1, n, f) != n || fseek(f, (long)(length - n) + 4, SEEK_CUR) != 0) {
                found = -2;
                break;
            }
            found = (long)length;
        } else if (fseek(f, (long)length + 4, SEEK_CUR) != 0) { /* data and CRC */
            found = -2;
            break;
        }
        if (memcmp(head + 4, "IEND", 4) == 0) break;
    }
    fclose(f);
    return found;
}

#ifdef DURER_HAVE_PNG
static void on_read_error(png_structp png, png_const_charp message)
{
    (void)message;
    png_longjmp(png, 1);
}

static void on_read_warning(png_structp png, png_const_charp message) { (void)png, (void)message; }

/* Outside the setjmp frame, so no local can be clobbered. */
static void read_rows(png_structp png, unsigned char *rgb, int width, int height)
{
    int y;
    for (y = 0; y < height; y++) png_read_row(png, rgb + (size_t)y * (size_t)width * 3, NULL);
}

/* The stored samples, untouched: the simplified API would convert a file
 * with gAMA 1.0 to sRGB, which is exactly what the tests must not do.
 * Only 8-bit RGB without interlacing is accepted (what durer writes). */
int read_png(const char *path, int *width, int *height, unsigned char **rgb)
{
    FILE *f = fopen(path, "rb");
    png_structp png = NULL;
    png_infop info = NULL;
    unsigned char *pixels = NULL;
    volatile int ok = 0; /* set after setjmp */
    *rgb = NULL;
    if (!f) return -1;
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, on_read_error, on_read_warning);
    if (png) info = png_create_info_struct(png);
    if (png && info && setjmp(png_jmpbuf(png)) == 0) {
        png_init_io(png, f);
        png_read_info(png, info);
        if (png_get_bit_depth(png, info) == 8 && png_get_color_type(png, info) == PNG_COLOR_TYPE_RGB &&
            png_get_interlace_type(png, info) == PNG_INTERLACE_NONE) {
            *width = (int)png_get_image_width(png, info);
            *height = (int)png_get_image_height(png, info);
            *rgb = malloc((size_t)*width * (size_t)*height * 3);
            if (*rgb) {
                read_rows(png, *rgb, *width, *height);
                png_read_end(png, NULL);
                ok = 1;
            }
        }
    }
    /* after a longjmp *rgb holds what was stored before it */
    pixels = *rgb;
    png_destroy_read_struct(&png, &info, NULL);
    fclose(f);
    if (!ok) {
        free(pixels);
        *rgb = NULL;
        return -1;
    }
    return 0;
}
#else
int read_png(const char *path, int *width, int *height, unsigned char **rgb)
{
    (void)path, (void)width, (void)height, (void)rgb;
    return -1;
}
#endif

#ifdef DURER_HAVE_EXR
static void quiet(exr_const_context_t ctxt, exr_result_t code, const char *msg) { (void)ctxt, (void)code, (void)msg; }

static int open_exr(const char *path, exr_context_t *ctxt)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = quiet;
    return exr_start_read(ctxt, path, &init) == EXR_ERR_SUCCESS ? 0 : -1;
}

static void exr_string(exr_context_t ctxt, const char *name, char *out, size_t size)
{
    const char *value = NULL;
    int32_t length = 0;
    out[0] = '\0';
    if (exr_attr_get_string(ctxt, 0, name, &length, &value) == EXR_ERR_SUCCESS && value)
        snprintf(out, size, "%.*s", (int)length, value);
}

int read_exr_windows(const char *path, int data[4], int display[4], char *scene, char *options, size_t size)
{
    exr_context_t ctxt;
    exr_attr_box2i_t dw, disp;
    if (open_exr(path, &ctxt) != 0) return -1;
    if (exr_get_data_window(ctxt, 0, &dw) != EXR_ERR_SUCCESS ||
        exr_get_display_window(ctxt, 0, &disp) != EXR_ERR_SUCCESS) {
        exr_finish(&ctxt);
        return -1;
    }
    data[0] = dw.min.x, data[1] = dw.min.y, data[2] = dw.max.x, data[3] = dw.max.y;
    display[0] = disp.min.x, display[1] = disp.min.y, display[2] = disp.max.x, display[3] = disp.max.y;
    exr_string(ctxt, "durerScene", scene, size);
    exr_string(ctxt, "durerOptions", options, size);
    exr_finish(&ctxt);
    return 0;
}

int read_exr_channel_names(const char *path, char *buf, int size)
{
    exr_context_t ctxt;
    const exr_attr_chlist_t *list;
    int k, used = 0;
    buf[0] = '\0';
    if (open_exr(path, &ctxt) != 0) return -1;
    if (exr_get_channels(ctxt, 0, &list) != EXR_ERR_SUCCESS) {
        exr_finish(&ctxt);
        return -1;
    }
    for (k = 0; k < list->num_channels && used < size; k++)
        used += snprintf(buf + used, (size_t)(size - used), "%s%s", k ? "," : "", list->entries[k].name.str);
    exr_finish(&ctxt);
    return 0;
}

int read_exr_channel(const char *path, const char *name, exr_channel_data *out)
{
    exr_context_t ctxt;
    exr_attr_box2i_t dw;
    int32_t lines;
    int y, ok = 1, found = 0;
    memset(out, 0, sizeof *out);
    if (open_exr(path, &ctxt) != 0) return -1;
    if (exr_get_data_window(ctxt, 0, &dw) != EXR_ERR_SUCCESS ||
        exr_get_scanlines_per_chunk(ctxt, 0, &lines) != EXR_ERR_SUCCESS) {
        exr_finish(&ctxt);
        return -1;
    }
    out->width = dw.max.x - dw.min.x + 1;
    out->height = dw.max.y - dw.min.y + 1;
    out->f = malloc((size_t)out->width * (size_t)out->height * 4);
    out->u = (uint32_t *)(void *)out->f;
    for (y = dw.min.y; y <= dw.max.y && ok; y += lines) {
        exr_chunk_info_t chunk;
        exr_decode_pipeline_t decoder;
        int c;
        memset(&decoder, 0, sizeof decoder);
        if (exr_read_scanline_chunk_info(ctxt, 0, y, &chunk) != EXR_ERR_SUCCESS ||
            exr_decoding_initialize(ctxt, 0, &chunk, &decoder) != EXR_ERR_SUCCESS) {
            ok = 0;
            break;
        }
        for (c = 0; c < decoder.channel_count; c++) {
            exr_coding_channel_info_t *info = &decoder.channels[c];
            if (strcmp(info->channel_name, name) != 0) {
                info->decode_to_ptr = NULL; /* skipped */
                continue;
            }
            found = 1;
            out->is_uint = info->data_type == EXR_PIXEL_UINT;
            info->user_bytes_per_element = 4;
            info->user_data_type = out->is_uint ? EXR_PIXEL_UINT : EXR_PIXEL_FLOAT;
            info->user_pixel_stride = 4;
            info->user_line_stride = 4 * out->width;
            info->decode_to_ptr = (uint8_t *)(out->f + (size_t)(chunk.start_y - dw.min.y) * (size_t)out->width);
        }
        if (exr_decoding_choose_default_routines(ctxt, 0, &decoder) != EXR_ERR_SUCCESS ||
            exr_decoding_run(ctxt, 0, &decoder) != EXR_ERR_SUCCESS)
            ok = 0;
        exr_decoding_destroy(ctxt, &decoder);
    }
    exr_finish(&ctxt);
    if (!ok || !found) {
        free(out->f);
        memset(out, 0, sizeof *out);
        return -1;
    }
    if (out->is_uint) out->f = NULL;
    else out->u = NULL;
    return 0;
}
#else
int read_exr_channel_names(const char *path, char *buf, int size)
{
    (void)path, (void)size;
    buf[0] = '\0';
    return -1;
}
int read_exr_windows(const char *path, int data[4], int display[4], char *scene, char *options, size_t size)
{
    (void)path, (void)data, (void)display, (void)scene, (void)options, (void)size;
    return -1;
}

int read_exr_channel(const char *path, const char *name, exr_channel_data *out)
{
    (void)path, (void)name;
    memset(out, 0, sizeof *out);
    return -1;
}
#endif
