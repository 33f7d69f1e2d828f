/* image_ppm.c -- binary PPM (P6, 8-bit) and PFM (float) with no library.
 * PFM stores rows bottom-up, as little-endian floats (scale -1).  PPM
 * holds sRGB-encoded bytes when image->srgb is set (it has nowhere to say
 * so); PFM is always linear. */
#include "image.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

/* Encodes `count` linear samples into `out`; srgb as in image_rgb. */
typedef void (*encode_fn)(unsigned char *out, const float *samples, size_t count, int srgb);

static void encode_bytes(unsigned char *out, const float *samples, size_t count, int srgb)
{
    size_t k;
    for (k = 0; k < count; k++) out[k] = image_encode_byte(samples[k], srgb);
}

/* Little-endian bytes of each float, whatever the host's byte order. */
static void encode_floats_le(unsigned char *out, const float *samples, size_t count, int srgb)
{
    size_t k;
    (void)srgb; /* floats stay linear */
    for (k = 0; k < count; k++, out += 4) {
        uint32_t bits;
        memcpy(&bits, &samples[k], sizeof bits);
        out[0] = (unsigned char)(bits & 0xFF);
        out[1] = (unsigned char)((bits >> 8) & 0xFF);
        out[2] = (unsigned char)((bits >> 16) & 0xFF);
        out[3] = (unsigned char)((bits >> 24) & 0xFF);
    }
}

/* The header, then every row encoded, top-down or bottom-up. */
static int write_netpbm(FILE *f, const image_rgb *image, const char *header, size_t sample_bytes, encode_fn encode,
                        int bottom_up, char *err, size_t err_size)
{
    size_t samples = (size_t)image->width * 3;
    unsigned char *row = malloc(samples * sample_bytes);
    int k, status = 0;
    if (!row) {
        snprintf(err, err_size, "out of memory");
        return -1;
    }
    errno = 0;
    if (fprintf(f, header, image->width, image->height) < 0) status = -1;
    for (k = 0; k < image->height && status == 0; k++) {
        int y = bottom_up ? image->height - 1 - k : k;
        encode(row, image->rgb + (size_t)y * samples, samples, image->srgb);
        if (fwrite(row, sample_bytes, samples, f) != samples) status = -1;
    }
    free(row);
    if (status != 0) snprintf(err, err_size, "write failed: %s", strerror(errno ? errno : EIO));
    return status;
}

int image_write_ppm(FILE *f, const image_rgb *image, char *err, size_t err_size)
{
    return write_netpbm(f, image, "P6\n%d %d\n255\n", 1, encode_bytes, 0, err, err_size);
}

int image_write_pfm(FILE *f, const image_rgb *image, char *err, size_t err_size)
{
    return write_netpbm(f, image, "PF\n%d %d\n-1.0\n", 4, encode_floats_le, 1, err, err_size);
}
