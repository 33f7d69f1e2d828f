/* image_ppm.c -- binary PPM (P6, 8-bit) and PFM (float) with no library.
 * PFM stores rows bottom-up, as little-endian floats (scale -1): bands come
 * top-down, so each row is written at its place from the end (the stream
 * must seek).  PPM holds sRGB-encoded bytes when the layout's srgb is set
 * (it has nowhere to say so); PFM is always linear. */
#include "image.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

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

/* A netpbm file's state: one row of floats and one encoded. */
typedef struct netpbm {
    float *samples;
    unsigned char *row;
    size_t sample_bytes;
    encode_fn encode;
    int bottom_up;
    long header_bytes; /* where the rows start */
} netpbm;

static int failed_write(image_writer *w)
{
    snprintf(w->err, w->err_size, "write failed: %s", strerror(errno ? errno : EIO));
    return -1;
}

static int netpbm_begin(image_writer *w, const char *header, size_t sample_bytes, encode_fn encode, int bottom_up)
{
    size_t samples = (size_t)w->layout.width * 3;
    netpbm *p = calloc(1, sizeof *p);
    w->state = p;
    if (p) p->samples = malloc(samples * sizeof(float));
    if (p) p->row = malloc(samples * sample_bytes);
    if (!p || !p->samples || !p->row) {
        snprintf(w->err, w->err_size, "out of memory");
        return -1;
    }
    p->sample_bytes = sample_bytes;
    p->encode = encode;
    p->bottom_up = bottom_up;
    errno = 0;
    if (fprintf(w->f, header, w->layout.width, w->layout.height) < 0) return failed_write(w);
    if (!bottom_up) return 0; /* the stream may be a pipe */
    p->header_bytes = ftell(w->f);
    return p->header_bytes < 0 ? failed_write(w) : 0;
}

static int netpbm_rows(image_writer *w, const image_channel *channels, int lines)
{
    netpbm *p = w->state;
    size_t samples = (size_t)w->layout.width * 3, row_bytes = samples * p->sample_bytes;
    int k;
    errno = 0;
    for (k = 0; k < lines; k++) {
        int y = w->rows_done + k;
        image_band_rgb_row(channels, w->layout.width, k, p->samples);
        p->encode(p->row, p->samples, samples, w->layout.srgb);
        if (p->bottom_up &&
            fseeko(w->f, (off_t)p->header_bytes + (off_t)(w->layout.height - 1 - y) * (off_t)row_bytes, SEEK_SET) != 0)
            return failed_write(w);
        if (fwrite(p->row, p->sample_bytes, samples, w->f) != samples) return failed_write(w);
    }
    return 0;
}

int image_netpbm_end(image_writer *w, int complete)
{
    netpbm *p = w->state;
    int status = 0;
    if (p && p->bottom_up && complete && fseeko(w->f, 0, SEEK_END) != 0) status = failed_write(w);
    if (p) {
        free(p->samples);
        free(p->row);
        free(p);
    }
    w->state = NULL;
    return status;
}

int image_ppm_begin(image_writer *w) { return netpbm_begin(w, "P6\n%d %d\n255\n", 1, encode_bytes, 0); }
int image_ppm_rows(image_writer *w, const image_channel *channels, int lines)
{
    return netpbm_rows(w, channels, lines);
}
int image_pfm_begin(image_writer *w) { return netpbm_begin(w, "PF\n%d %d\n-1.0\n", 4, encode_floats_le, 1); }
int image_pfm_rows(image_writer *w, const image_channel *channels, int lines)
{
    return netpbm_rows(w, channels, lines);
}
