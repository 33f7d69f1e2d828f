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

/* A PNG's state: libpng's structures, one row of floats and one of bytes. */
typedef struct png_state {
    png_failure failure;
    png_structp png;
    png_infop info;
    float *samples;
    unsigned char *row;
} png_state;

/* Separate from the setjmp frame so that no loop counter can be clobbered. */
static void write_rows(png_state *p, const image_writer *w, const image_channel *channels, int lines)
{
    size_t row_bytes = (size_t)w->layout.width * 3, k;
    int y;
    for (y = 0; y < lines; y++) {
        image_band_rgb_row(channels, w->layout.width, y, p->samples);
        for (k = 0; k < row_bytes; k++) p->row[k] = image_encode_byte(p->samples[k], w->layout.srgb);
        png_write_row(p->png, p->row);
    }
}

int image_png_begin(image_writer *w)
{
    size_t row_bytes = (size_t)w->layout.width * 3;
    png_state *p = calloc(1, sizeof *p);
    w->state = p;
    if (!p) {
        snprintf(w->err, w->err_size, "out of memory");
        return -1;
    }
    p->failure.err = w->err;
    p->failure.err_size = w->err_size;
    /* Everything that the error path frees exists before setjmp, so no
     * local needs to be volatile. */
    p->row = malloc(row_bytes);
    p->samples = malloc(row_bytes * sizeof(float));
    p->png = p->row && p->samples
                 ? png_create_write_struct(PNG_LIBPNG_VER_STRING, &p->failure, on_png_error, on_png_warning)
                 : NULL;
    if (p->png) p->info = png_create_info_struct(p->png);
    if (!p->png || !p->info) {
        snprintf(w->err, w->err_size, "out of memory");
        return -1;
    }
    if (setjmp(png_jmpbuf(p->png))) return -1;
    png_init_io(p->png, w->f);
    png_set_IHDR(p->png, p->info, (png_uint_32)w->layout.width, (png_uint_32)w->layout.height, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    /* Without a chunk, viewers take the bytes as sRGB and show linear
     * images too dark.  The PNG specification asks sRGB writers to add the
     * matching gAMA and cHRM for decoders that do not know sRGB. */
    if (w->layout.srgb) png_set_sRGB_gAMA_and_cHRM(p->png, p->info, PNG_sRGB_INTENT_PERCEPTUAL);
    else png_set_gAMA_fixed(p->png, p->info, PNG_GAMMA_LINEAR); /* 100000: file gamma 1.0 */
    png_write_info(p->png, p->info);
    return 0;
}

int image_png_rows(image_writer *w, const image_channel *channels, int lines)
{
    png_state *p = w->state;
    if (setjmp(png_jmpbuf(p->png))) return -1;
    write_rows(p, w, channels, lines);
    return 0;
}

static int write_end(png_state *p)
{
    if (setjmp(png_jmpbuf(p->png))) return -1;
    png_write_end(p->png, p->info);
    return 0;
}

int image_png_end(image_writer *w, int complete)
{
    png_state *p = w->state;
    int status;
    if (!p) return 0;
    status = complete ? write_end(p) : 0;
    png_destroy_write_struct(&p->png, &p->info);
    free(p->row);
    free(p->samples);
    free(p);
    w->state = NULL;
    return status;
}
