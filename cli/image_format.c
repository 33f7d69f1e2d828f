/* image_format.c -- the one table of image formats: names, extensions,
 * writers and what is built in; everything else loops over it. */
#include "image.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

/* EXR gets the channels R, G, B; linear floats, so srgb does not apply. */
static int write_exr_rgb(FILE *f, const image_rgb *image, char *err, size_t err_size)
{
    const image_channel rgb[3] = {{"R", IMAGE_SOURCE_FLOAT, image->rgb, 3},
                                  {"G", IMAGE_SOURCE_FLOAT, image->rgb + 1, 3},
                                  {"B", IMAGE_SOURCE_FLOAT, image->rgb + 2, 3}};
    return image_write_exr(f, image->width, image->height, rgb, 3, err, err_size);
}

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
    {IMAGE_PNG, "png", "PNG", image_write_png, "libpng-dev", PNG_BUILT_IN},
    {IMAGE_PPM, "ppm", "PPM", image_write_ppm, NULL, 1},
    {IMAGE_PFM, "pfm", "PFM", image_write_pfm, NULL, 1},
    {IMAGE_EXR, "exr", "OpenEXR", write_exr_rgb, "libopenexr-dev", EXR_BUILT_IN},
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
#ifndef DURER_HAVE_PNG
int image_write_png(FILE *f, const image_rgb *image, char *err, size_t err_size)
{
    (void)f;
    (void)image;
    snprintf(err, err_size, "PNG support is not built in (install libpng-dev and rebuild)");
    return -1;
}
#endif
#ifndef DURER_HAVE_EXR
int image_write_exr(FILE *f, int width, int height, const image_channel *channels, int channel_count, char *err,
                    size_t err_size)
{
    (void)f;
    (void)width;
    (void)height;
    (void)channels;
    (void)channel_count;
    snprintf(err, err_size, "OpenEXR support is not built in (install libopenexr-dev and rebuild)");
    return -1;
}
#endif

int image_write_rgb(FILE *f, image_format format, const image_rgb *image, char *err, size_t err_size)
{
    const image_format_info *info = image_format_get(format);
    if (!info) {
        snprintf(err, err_size, "unknown image format %d", (int)format);
        return -1;
    }
    return info->write_rgb(f, image, err, err_size);
}
