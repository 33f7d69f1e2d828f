/* image.h -- image files the durer command writes.
 *
 * Every writer gets an open stream (output.c stages it in a temporary
 * file) and pixel rows from the top-left pixel down.
 *
 * 8-bit formats (PNG, PPM) write, by default, linear values clamped to
 * [0,1], times 255, rounded: no transfer function, as the MIT 6.837 course
 * did.  With image_rgb.srgb set they write the values encoded with the sRGB
 * transfer function (IEC 61966-2-1) first, then clamped, times 255, rounded.
 * A PNG says which it holds, so viewers show it right: linear PNGs carry a
 * gAMA chunk of 1.0, sRGB PNGs the sRGB chunk (perceptual intent, with the
 * gAMA and cHRM chunks the PNG specification asks to go with it).  PPM has
 * no metadata: its reader must know.  PFM and EXR keep linear floats,
 * unclamped, and ignore srgb: float formats are linear by convention. */
#ifndef DURER_CLI_IMAGE_H
#define DURER_CLI_IMAGE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

typedef enum image_format { IMAGE_PPM, IMAGE_PFM, IMAGE_PNG, IMAGE_EXR } image_format;

/* Linear float RGB, 3 floats per pixel, row-major from the top-left, and
 * how 8-bit formats encode it.  Zero-initialise it (memset or = {0}) so a
 * field added later defaults to 0. */
typedef struct image_rgb {
    int width, height;
    const float *rgb;
    int srgb; /* 0: linear bytes (the default); 1: sRGB-encoded bytes */
} image_rgb;

/* One channel of a multi-channel EXR: pixel p's value is data[p * stride],
 * counted in elements of type `source`. */
typedef enum image_source { IMAGE_SOURCE_FLOAT, IMAGE_SOURCE_DOUBLE, IMAGE_SOURCE_UINT32 } image_source;
typedef struct image_channel {
    const char *name;
    image_source source; /* DOUBLE is stored as float, UINT32 as EXR UINT */
    const void *data;    /* the value of pixel (0,0) */
    size_t stride;       /* elements from one pixel to the next */
} image_channel;

/* A string attribute of an EXR header (other formats have nowhere to
 * keep one). */
typedef struct image_attribute {
    const char *name, *value;
} image_attribute;

/* What a file holds: width x height pixels, which sit at (x0, y0) of a
 * full_width x full_height image.  EXR keeps both (its data window and
 * display window); the other formats hold the pixels alone.  full_width 0
 * means the file is the whole image.  EXR gets every channel; the other
 * formats take channels 0, 1, 2 as R, G, B.  The channels' data pointers
 * are not used here: each band of rows brings its own. */
typedef struct image_layout {
    int width, height;
    int x0, y0, full_width, full_height;
    int srgb;
    const image_channel *channels;
    int channel_count;
    const image_attribute *attributes; /* EXR only */
    int attribute_count;
} image_layout;

#define IMAGE_MAX_CHANNELS 16

/* A file being written band by band, top row first (image_writer_begin).
 * Its layout's channels are its own copy (their names must outlive it). */
typedef struct image_writer {
    FILE *f;
    image_layout layout;
    image_channel channels[IMAGE_MAX_CHANNELS];
    int rows_done;
    int failed;
    char *err;
    size_t err_size;
    const struct image_format_info *info;
    void *state; /* the format's own */
} image_writer;

/* One row of the format table (image_format.c): the name, which is also the
 * extension after the dot; the writer's three steps (begin after the
 * header's fields are set, rows for each band, end to finish the file when
 * `complete`, and always to free the state); whether the writer seeks in
 * its stream (standard output is then staged in a temporary file); the
 * Debian package that brings the format when it is not built in (NULL:
 * always built in). */
typedef struct image_format_info {
    image_format format;
    const char *name;  /* "png"; the extension is ".png", case-insensitive */
    const char *title; /* "PNG", for messages */
    int (*begin)(image_writer *w);
    int (*rows)(image_writer *w, const image_channel *channels, int lines);
    int (*end)(image_writer *w, int complete);
    int seeks;
    const char *package;
    int built_in;
} image_format_info;

/* The row of a format; NULL for a value that is none. */
const image_format_info *image_format_get(image_format format);
/* The format named NAME ("png"), or by the path's extension; -1 if none. */
int image_format_from_name(const char *name, image_format *format);
int image_format_from_path(const char *path, image_format *format);
/* The first built-in format of the table: PNG, or PPM without libpng. */
image_format image_format_default(void);
/* NULL if the format is built in, else the Debian package that provides it. */
const char *image_format_missing_package(image_format format);
/* The formats' names in table order, each after prefix ("." for
 * extensions), joined by sep and by last_sep before the last one: e.g.
 * "png, ppm, pfm or exr".  built_in_only leaves out what is not built in.
 * Returns buf (truncated to size). */
const char *image_format_list(char *buf, size_t size, const char *prefix, const char *sep, const char *last_sep,
                              int built_in_only);

/* A linear value as an 8-bit sample: clamp to [0,1], scale by 255, round;
 * NaN gives 0. */
unsigned char image_to_byte(float value);
/* The same after the sRGB transfer function: 12.92 v below 0.0031308, else
 * 1.055 v^(1/2.4) - 0.055; NaN gives 0. */
unsigned char image_to_srgb_byte(float value);
/* image_to_srgb_byte if srgb, else image_to_byte. */
unsigned char image_encode_byte(float value, int srgb);

/* Start a file: NULL with a message in err (which must outlive the
 * writer: later steps write their messages there too). */
image_writer *image_writer_begin(FILE *f, image_format format, const image_layout *layout, char *err,
                                 size_t err_size);
/* The next `lines` rows: channels as the layout's, in its order, each
 * data pointer at the band's first pixel, `width` pixels a row.  0, or -1
 * with the message in err. */
int image_writer_rows(image_writer *w, const image_channel *channels, int lines);
/* Finish the file (when every row was written and nothing failed) and
 * free the writer; 0, or -1 with the message.  A writer given up after a
 * failure elsewhere is ended the same way: its file is then discarded. */
int image_writer_end(image_writer *w);
/* The value of a FLOAT or DOUBLE channel at pixel p, as a float. */
float image_channel_float(const image_channel *ch, size_t p);
/* Row `row` of a band's channels 0, 1, 2 as 3 floats a pixel. */
void image_band_rgb_row(const image_channel *channels, int width, int row, float *out);

/* Whole images in one band (the writers above). */
int image_write_rgb(FILE *f, image_format format, const image_rgb *image, char *err, size_t err_size);
int image_write_ppm(FILE *f, const image_rgb *image, char *err, size_t err_size);
int image_write_pfm(FILE *f, const image_rgb *image, char *err, size_t err_size);

/* A tile's header attributes: the scene file's hash and the options that
 * change its pixels (durer render --pixelbounds writes them). */
#define IMAGE_ATTRIBUTE_SCENE "durerScene"
#define IMAGE_ATTRIBUTE_OPTIONS "durerOptions"

/* An EXR file read back (image_exr_read.c, for durer merge): its data
 * window (x0, y0, width, height), display window, channels in the file's
 * order and the tile attributes ("" when absent). */
typedef struct image_tile_info {
    int x0, y0, width, height;
    int full_width, full_height;
    int channel_count;
    char channel_names[IMAGE_MAX_CHANNELS][32];
    image_source sources[IMAGE_MAX_CHANNELS]; /* FLOAT or UINT32 */
    char scene[128], options[256];
} image_tile_info;
typedef struct image_reader image_reader;
/* Open and check a file: a scanline EXR of float or uint channels whose
 * every chunk lies within the file (a truncated one does not).  NULL with
 * the message (naming the path) in err, which must outlive the reader. */
image_reader *image_reader_open(const char *path, image_tile_info *info, char *err, size_t err_size);
/* Rows y0 <= y < y1 (absolute, within the data window) of every channel,
 * 4 bytes a sample: channel c's row y goes to planes[c] + (y - y0) *
 * line_bytes.  0, or -1 with the message. */
int image_reader_rows(image_reader *r, int y0, int y1, unsigned char *const *planes, size_t line_bytes);
void image_reader_close(image_reader *r);

/* The formats' steps, for the table. */
int image_ppm_begin(image_writer *w);
int image_ppm_rows(image_writer *w, const image_channel *channels, int lines);
int image_pfm_begin(image_writer *w);
int image_pfm_rows(image_writer *w, const image_channel *channels, int lines);
int image_netpbm_end(image_writer *w, int complete);
int image_png_begin(image_writer *w);
int image_png_rows(image_writer *w, const image_channel *channels, int lines);
int image_png_end(image_writer *w, int complete);
int image_exr_begin(image_writer *w);
int image_exr_rows(image_writer *w, const image_channel *channels, int lines);
int image_exr_end(image_writer *w, int complete);

#endif
