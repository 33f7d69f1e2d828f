/* image_format.c -- choosing a format by extension, and what is built in. */
#include "image.h"

#include <math.h>
#include <string.h>
#include <strings.h>

int image_format_from_path(const char *path, image_format *format)
{
    static const struct {
        const char *ext;
        image_format format;
    } known[] = {{".ppm", IMAGE_PPM}, {".pfm", IMAGE_PFM}, {".png", IMAGE_PNG}, {".exr", IMAGE_EXR}};
    const char *dot = strrchr(path, '.');
    size_t k;
    if (!dot || strchr(dot, '/')) return -1;
    for (k = 0; k < sizeof known / sizeof known[0]; k++) {
        if (strcasecmp(dot, known[k].ext) == 0) {
            *format = known[k].format;
            return 0;
        }
    }
    return -1;
}

const char *image_format_missing_package(image_format format)
{
#ifndef DURER_HAVE_PNG
    if (format == IMAGE_PNG) return "libpng-dev";
#endif
#ifndef DURER_HAVE_EXR
    if (format == IMAGE_EXR) return "libopenexr-dev";
#endif
    (void)format;
    return NULL;
}

const char *image_formats_built_in(void)
{
    return "ppm pfm"
#ifdef DURER_HAVE_PNG
           " png"
#endif
#ifdef DURER_HAVE_EXR
           " exr"
#endif
        ;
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
    switch (format) {
    case IMAGE_PPM: return image_write_ppm(f, image, err, err_size);
    case IMAGE_PFM: return image_write_pfm(f, image, err, err_size);
    case IMAGE_PNG: return image_write_png(f, image, err, err_size);
    case IMAGE_EXR: { /* linear floats: srgb does not apply */
        const image_channel rgb[3] = {{"R", IMAGE_SOURCE_FLOAT, image->rgb, 3},
                                      {"G", IMAGE_SOURCE_FLOAT, image->rgb + 1, 3},
                                      {"B", IMAGE_SOURCE_FLOAT, image->rgb + 2, 3}};
        return image_write_exr(f, image->width, image->height, rgb, 3, err, err_size);
    }
    }
    return -1;
}
