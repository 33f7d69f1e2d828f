/* image_png.c -- 8-bit RGB PNG through libpng (built with DURER_HAVE_PNG).
 * The file says how its bytes encode light: gAMA 1.0 for linear bytes,
 * sRGB (with its gAMA and cHRM) for sRGB-encoded ones. */
#include "image.h"

#include <png.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>

typedef struct png_failure {
    char *err;
    size_t err_size;
} png_failure;

static void on_png_error(png_structp png, png_const_charp message)
{
    png_failure *failure = png_get_error_ptr(png);
    snprintf(failure->err, failure->err_size, "PNG: %s", message);
    png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp message)
{
    (void)png;
    (void)message;
}

/* Separate from the setjmp frame so that no loop counter can be clobbered. */
static void write_rows(png_structp png, const image_rgb *image, unsigned char *row)
{
    size_t row_bytes = (size_t)image->width * 3, k;
    int y;
    for (y = 0; y < image->height; y++) {
        const float *src = image->rgb + (size_t)y * row_bytes;
        for (k = 0; k < row_bytes; k++) row[k] = image_encode_byte(src[k], image->srgb);
        png_write_row(png, row);
    }
}

int image_write_png(FILE *f, const image_rgb *image, char *err, size_t err_size)
{
    png_failure failure;
    png_structp png;
    png_infop info = NULL;
    unsigned char *row = NULL;
    size_t row_bytes = (size_t)image->width * 3;

    failure.err = err;
    failure.err_size = err_size;
    /* Everything that the error path frees exists before setjmp, so no
     * local needs to be volatile. */
    row = malloc(row_bytes);
    png = row ? png_create_write_struct(PNG_LIBPNG_VER_STRING, &failure, on_png_error, on_png_warning) : NULL;
    if (png) info = png_create_info_struct(png);
    if (!png || !info) {
        png_destroy_write_struct(&png, NULL);
        free(row);
        snprintf(err, err_size, "out of memory");
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(row);
        return -1;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)image->width, (png_uint_32)image->height, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    /* Without a chunk, viewers take the bytes as sRGB and show linear
     * images too dark.  The PNG specification asks sRGB writers to add the
     * matching gAMA and cHRM for decoders that do not know sRGB. */
    if (image->srgb) png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    else png_set_gAMA_fixed(png, info, PNG_GAMMA_LINEAR); /* 100000: file gamma 1.0 */
    png_write_info(png, info);
    write_rows(png, image, row);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    free(row);
    return 0;
}
