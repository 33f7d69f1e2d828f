/* test_image_bytes.c -- the bytes of the image files the command writes
 * without a library (cli/image_ppm.c), checked against bytes written out by
 * hand, so a writer that leaks the host's byte order fails on a big-endian
 * target (make cross: s390x) and one that does not is shown to be right.
 * PFM: little-endian floats (scale -1.0), rows bottom-up; PPM: bytes, rows
 * top-down.  Linked with cli/image_ppm.c and cli/image_format.c only. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "image.h"

/* All of what `write` puts in a temporary file; returns the byte count. */
static size_t written(int (*write)(FILE *, const image_rgb *, char *, size_t), const image_rgb *image,
                      unsigned char *out, size_t cap)
{
    char err[128];
    FILE *f = tmpfile();
    size_t n;
    assert_non_null(f);
    assert_int_equal(write(f, image, err, sizeof err), 0);
    rewind(f);
    n = fread(out, 1, cap, f);
    fclose(f);
    return n;
}

/* 2 x 2 pixels, with floats whose four bytes are not all alike (3e38, a
 * subnormal), so a byte swap shows; row 0 (top) differs from row 1. */
static const float pixels[12] = {1.0f, -2.5f, 0.15625f, 0.0f, 0.5f, 1.0f, 3e38f, 0.25f, 0.75f, 1e-40f, 1.0f, 0.0f};

/* The 2x2 image of `pixels`, row 0 first. */
static image_rgb two_by_two(void)
{
    image_rgb image;
    memset(&image, 0, sizeof image);
    image.width = 2;
    image.height = 2;
    image.rgb = pixels;
    return image;
}

static void test_pfm_is_little_endian_bottom_up(void **state)
{
    static const unsigned char header[] = "PF\n2 2\n-1.0\n";
    /* Row 1 (bottom) first, then row 0; each float's IEEE bits low byte first. */
    static const unsigned char body[48] = {
        0xe6, 0xb1, 0x61, 0x7f, 0x00, 0x00, 0x80, 0x3e, 0x00, 0x00, 0x40, 0x3f, /* 3e38 0.25 0.75 */
        0xc2, 0x16, 0x01, 0x00, 0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0x00, /* 1e-40 1 0 */
        0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x20, 0xc0, 0x00, 0x00, 0x20, 0x3e, /* 1 -2.5 0.15625 */
        0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x3f, 0x00, 0x00, 0x80, 0x3f, /* 0 0.5 1 */
    };
    image_rgb image = two_by_two();
    unsigned char out[256];
    size_t n;
    (void)state;
    n = written(image_write_pfm, &image, out, sizeof out);
    assert_int_equal(n, sizeof header - 1 + sizeof body);
    assert_memory_equal(out, header, sizeof header - 1);
    assert_memory_equal(out + sizeof header - 1, body, sizeof body);
}

static void test_ppm_bytes_top_down(void **state)
{
    static const unsigned char want[] = "P6\n2 2\n255\n"
                                        "\xff\x00\x28\x00\x80\xff"  /* 1 -2.5 0.15625 | 0 0.5 1 */
                                        "\xff\x40\xbf\x00\xff\x00"; /* 3e38 0.25 0.75 | 1e-40 1 0 */
    image_rgb image = two_by_two();
    unsigned char out[256];
    size_t n;
    (void)state;
    n = written(image_write_ppm, &image, out, sizeof out);
    assert_int_equal(n, sizeof want - 1);
    assert_memory_equal(out, want, sizeof want - 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pfm_is_little_endian_bottom_up),
        cmocka_unit_test(test_ppm_bytes_top_down),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
