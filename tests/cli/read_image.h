/* read_image.h -- read back the files `durer render` writes, independently
 * of the writers (PPM and PFM by hand, PNG by libpng, EXR by OpenEXRCore). */
#ifndef DURER_TEST_READ_IMAGE_H
#define DURER_TEST_READ_IMAGE_H

#include <stddef.h>
#include <stdint.h>

/* Every reader returns 0 and a malloc'd buffer, row-major from the TOP-left
 * pixel (PFM's bottom-up rows are turned over), 3 samples per pixel; or -1. */
int read_ppm(const char *path, int *width, int *height, unsigned char **rgb);
int read_pfm(const char *path, int *width, int *height, float **rgb);
int read_png(const char *path, int *width, int *height, unsigned char **rgb);

/* The first chunk of a 4-letter type in a PNG, read by hand: its data
 * length, with up to size bytes copied to data; -1 if the file has no such
 * chunk, -2 if it is not a whole PNG. */
long read_png_chunk(const char *path, const char *type, unsigned char *data, size_t size);

/* One EXR channel: the values as float (FLOAT channels) or uint32 (UINT
 * channels); *is_uint says which was found.  Returns -1 if the channel is
 * missing or the file unreadable. */
typedef struct exr_channel_data {
    int width, height;
    int is_uint;
    float *f;    /* width*height, when !is_uint */
    uint32_t *u; /* width*height, when is_uint */
} exr_channel_data;
int read_exr_channel(const char *path, const char *name, exr_channel_data *out);
/* The data and display windows (min x, min y, max x, max y, inclusive) and
 * the durerScene and durerOptions attributes ("" when absent). */
int read_exr_windows(const char *path, int data[4], int display[4], char *scene, char *options, size_t size);
/* The channel names in the file, comma-separated, into buf. */
int read_exr_channel_names(const char *path, char *buf, int size);

#endif
