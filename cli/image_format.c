/* image_format.c -- the one table of image formats: names, extensions,
 * writers and what is built in; everything else loops over it. */
#include "image.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#ifdef DURER_HAVE_PNG
#define PNG_BUILT_IN 1
#else
#define PNG_BUILT_IN 0
#endif
#ifdef DURER_HAVE_EXR
#define EXR_BUILT_IN 1
#else
#define EXR_BUILT_IN 0
#endif

/* The one table of formats; the first built-in one is the default. */
static const image_format_info formats[] = {
    {IMAGE_PNG, "png", "PNG", image_png_begin, image_png_rows, image_png_end, 0, "libpng-dev", PNG_BUILT_IN},
    {IMAGE_PPM, "ppm", "PPM", image_ppm_begin, image_ppm_rows, image_netpbm_end, 0, NULL, 1},
    {IMAGE_PFM, "pfm", "PFM", image_pfm_begin, image_pfm_rows, image_netpbm_end, 1, NULL, 1},
    {IMAGE_EXR, "exr", "OpenEXR", image_exr_begin, image_exr_rows, image_exr_end, 1, "libopenexr-dev", EXR_BUILT_IN},
};
#define FORMAT_COUNT (sizeof formats / sizeof formats[0])

const image_format_info *image_format_get(image_format format)
{
    size_t k;
    for (k = 0; k < FORMAT_COUNT; k++)
        if (formats[k].format == format) return &formats[k];
    return NULL;
}

int image_format_from_name(const char *name, image_format *format)
{
    size_t k;
    for (k = 0; k < FORMAT_COUNT; k++) {
        if (strcmp(name, formats[k].name) == 0) {
            *format = formats[k].format;
            return 0;
        }
    }
    return -1;
}

int image_format_from_path(const char *path, image_format *format)
{
    const char *dot = strrchr(path, '.');
    size_t k;
    if (!dot || strchr(dot, '/')) return -1;
    for (k = 0; k < FORMAT_COUNT; k++) {
        if (strcasecmp(dot + 1, formats[k].name) == 0) {
            *format = formats[k].format;
            return 0;
        }
    }
    return -1;
}

image_format image_format_default(void)
{
    size_t k;
    for (k = 0; k < FORMAT_COUNT; k++)
        if (formats[k].built_in) return formats[k].format;
    return IMAGE_PPM;
}

const char *image_format_missing_package(image_format format)
{
    const image_format_info *info = image_format_get(format);
    return info && !info->built_in ? info->package : NULL;
}

const char *image_format_list(char *buf, size_t size, const char *prefix, const char *sep, const char *last_sep,
                              int built_in_only)
{
    size_t k, used = 0, listed = 0, total = 0;
    for (k = 0; k < FORMAT_COUNT; k++) total += !built_in_only || formats[k].built_in;
    if (size) buf[0] = '\0';
    for (k = 0; k < FORMAT_COUNT; k++) {
        int n;
        if (built_in_only && !formats[k].built_in) continue;
        n = snprintf(buf + used, used < size ? size - used : 0, "%s%s%s",
                     listed == 0 ? "" : (listed + 1 == total ? last_sep : sep), prefix, formats[k].name);
        if (n > 0) used += (size_t)n;
        if (used >= size) break;
        listed++;
    }
    return buf;
}

unsigned char image_to_byte(float value)
{
    if (!(value > 0.0f)) return 0; /* also NaN */
    if (value >= 1.0f) return 255;
    return (unsigned char)floor((double)value * 255.0 + 0.5);
}

unsigned char image_to_srgb_byte(float value)
{
    double v = value, e;
    /* Clamping first is the same as after: the curve is increasing and
     * maps 0 to 0 and 1 to 1; it also keeps pow away from negatives. */
    if (!(v > 0.0)) return 0; /* also NaN */
    if (v >= 1.0) return 255;
    e = v < 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055; /* < 1 */
    return (unsigned char)floor(e * 255.0 + 0.5);
}

unsigned char image_encode_byte(float value, int srgb)
{
    return srgb ? image_to_srgb_byte(value) : image_to_byte(value);
}

/* Stand-ins for writers not built in; render refuses these formats first. */
#if !defined(DURER_HAVE_PNG) || !defined(DURER_HAVE_EXR)
static int not_built_in(image_writer *w)
{
    snprintf(w->err, w->err_size, "%s support is not built in (install %s and rebuild)", w->info->title,
             w->info->package);
    return -1;
}
static int no_rows(image_writer *w, const image_channel *channels, int lines)
{
    (void)channels;
    (void)lines;
    return not_built_in(w);
}
static int no_end(image_writer *w, int complete)
{
    (void)w;
    (void)complete;
    return 0;
}
#endif
#ifndef DURER_HAVE_PNG
int image_png_begin(image_writer *w) { return not_built_in(w); }
int image_png_rows(image_writer *w, const image_channel *channels, int lines) { return no_rows(w, channels, lines); }
int image_png_end(image_writer *w, int complete) { return no_end(w, complete); }
#endif
#ifndef DURER_HAVE_EXR
int image_exr_begin(image_writer *w) { return not_built_in(w); }
int image_exr_rows(image_writer *w, const image_channel *channels, int lines) { return no_rows(w, channels, lines); }
int image_exr_end(image_writer *w, int complete) { return no_end(w, complete); }
image_reader *image_reader_open(const char *path, image_tile_info *info, char *err, size_t err_size)
{
    (void)info;
    snprintf(err, err_size, "%s: OpenEXR support is not built in (install libopenexr-dev and rebuild)", path);
    return NULL;
}
int image_reader_rows(image_reader *r, int y0, int y1, unsigned char *const *planes, size_t line_bytes)
{
    (void)r;
    (void)y0;
    (void)y1;
    (void)planes;
    (void)line_bytes;
    return -1;
}
void image_reader_close(image_reader *r) { (void)r; }
#endif

image_writer *image_writer_begin(FILE *f, image_format format, const image_layout *layout, char *err,
                                 size_t err_size)
{
    const image_format_info *info = image_format_get(format);
    image_writer *w;
    if (!info) {
        snprintf(err, err_size, "unknown image format %d", (int)format);
        return NULL;
    }
    if ((format != IMAGE_EXR && layout->channel_count < 3) || layout->channel_count > IMAGE_MAX_CHANNELS) {
        snprintf(err, err_size, "%s takes R, G, B, or up to %d channels for EXR", info->title, IMAGE_MAX_CHANNELS);
        return NULL;
    }
    w = calloc(1, sizeof *w);
    if (!w) {
        snprintf(err, err_size, "out of memory");
        return NULL;
    }
    w->f = f;
    w->layout = *layout;
    memcpy(w->channels, layout->channels, (size_t)layout->channel_count * sizeof *w->channels);
    w->layout.channels = w->channels;
    if (w->layout.full_width == 0) {
        w->layout.x0 = w->layout.y0 = 0;
        w->layout.full_width = layout->width;
        w->layout.full_height = layout->height;
    }
    w->err = err;
    w->err_size = err_size;
    w->info = info;
    if (info->begin(w) != 0) {
        info->end(w, 0);
        free(w);
        return NULL;
    }
    w->layout.attributes = NULL; /* written by begin; the caller's may go */
    w->layout.attribute_count = 0;
    return w;
}

int image_writer_rows(image_writer *w, const image_channel *channels, int lines)
{
    if (w->failed) return -1;
    if (lines < 0 || lines > w->layout.height - w->rows_done) {
        snprintf(w->err, w->err_size, "%d rows given, %d left to write", lines, w->layout.height - w->rows_done);
        w->failed = 1;
        return -1;
    }
    if (lines > 0 && w->info->rows(w, channels, lines) != 0) {
        w->failed = 1;
        return -1;
    }
    w->rows_done += lines;
    return 0;
}

int image_writer_end(image_writer *w)
{
    int complete = !w->failed && w->rows_done == w->layout.height;
    int status = w->info->end(w, complete);
    if (!w->failed && !complete) {
        snprintf(w->err, w->err_size, "only %d of %d rows were written", w->rows_done, w->layout.height);
        status = -1;
    }
    status = w->failed ? -1 : status;
    free(w);
    return status;
}

float image_channel_float(const image_channel *ch, size_t p)
{
    size_t at = p * ch->stride;
    return ch->source == IMAGE_SOURCE_FLOAT ? ((const float *)ch->data)[at] : (float)((const double *)ch->data)[at];
}

void image_band_rgb_row(const image_channel *channels, int width, int row, float *out)
{
    size_t first = (size_t)row * (size_t)width, x;
    int c;
    for (x = 0; x < (size_t)width; x++)
        for (c = 0; c < 3; c++) out[3 * x + (size_t)c] = image_channel_float(&channels[c], first + x);
}

int image_write_rgb(FILE *f, image_format format, const image_rgb *image, char *err, size_t err_size)
{
    const image_channel rgb[3] = {{"R", IMAGE_SOURCE_FLOAT, image->rgb, 3},
                                  {"G", IMAGE_SOURCE_FLOAT, image->rgb + 1, 3},
                                  {"B", IMAGE_SOURCE_FLOAT, image->rgb + 2, 3}};
    image_layout layout;
    image_writer *w;
    int status;
    memset(&layout, 0, sizeof layout);
    layout.width = image->width;
    layout.height = image->height;
    layout.srgb = image->srgb;
    layout.channels = rgb;
    layout.channel_count = 3;
    w = image_writer_begin(f, format, &layout, err, err_size);
    if (!w) return -1;
    status = image_writer_rows(w, rgb, image->height);
    return image_writer_end(w) != 0 || status != 0 ? -1 : 0;
}

int image_write_ppm(FILE *f, const image_rgb *image, char *err, size_t err_size)
{
    return image_write_rgb(f, IMAGE_PPM, image, err, err_size);
}

int image_write_pfm(FILE *f, const image_rgb *image, char *err, size_t err_size)
{
    return image_write_rgb(f, IMAGE_PFM, image, err, err_size);
}
