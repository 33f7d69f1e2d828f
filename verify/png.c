/* png.c -- 8-bit RGB PNG files for the report, through libpng. */
#include "verify.h"

#include <errno.h>
#include <png.h>
#include <setjmp.h>
#include <string.h>

typedef struct png_failure {
    const char *path;
    FILE *f;
    char *err;
    size_t err_size;
} png_failure;

static void on_png_error(png_structp png, png_const_charp message)
{
    png_failure *failure = png_get_error_ptr(png);
    /* libpng writes through stdio: a failed write leaves errno set. */
    if (ferror(failure->f) && errno)
        snprintf(failure->err, failure->err_size, "%s: %s: %s", failure->path, message, strerror(errno));
    else snprintf(failure->err, failure->err_size, "%s: %s", failure->path, message);
    png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp message)
{
    (void)png;
    (void)message;
}

/* Outside the setjmp frame, so that no local of it changes after setjmp. */
static void write_rows(png_structp png, int width, int height, const unsigned char *rgb)
{
    int y;
    for (y = 0; y < height; y++) png_write_row(png, rgb + (size_t)y * (size_t)width * 3);
}

int vf_png_write(const char *path, int width, int height, const unsigned char *rgb, char *err, size_t err_size)
{
    png_failure failure;
    png_structp png;
    png_infop info = NULL;
    FILE *f = fopen(path, "wb");
    if (!f) {
        snprintf(err, err_size, "%s: %s", path, strerror(errno));
        return -1;
    }
    failure.path = path;
    failure.f = f;
    failure.err = err;
    failure.err_size = err_size;
    /* Everything the error path frees exists before setjmp: no local
     * needs to be volatile. */
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &failure, on_png_error, on_png_warning);
    if (png) info = png_create_info_struct(png);
    if (!png || !info) {
        png_destroy_write_struct(&png, NULL);
        fclose(f);
        snprintf(err, err_size, "%s: out of memory", path);
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        fclose(f);
        return -1;
    }
    errno = 0;
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    write_rows(png, width, height, rgb);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    if (fclose(f) != 0) {
        snprintf(err, err_size, "%s: %s", path, strerror(errno));
        return -1;
    }
    return 0;
}
