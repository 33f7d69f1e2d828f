/* test_cli_images.c -- files written by `durer render`, read back with
 * independent readers and compared with hand-computed pixels and with
 * durer_cast / durer_shade run in-process on the same scene; and the image
 * writers called directly, for what the command line cannot ask yet. */
#include "read_image.h"
#include "spawn.h"
#include "testutil.h"

#include <stdlib.h>

/* The writers under test, from the CLI's own objects (mk/cli.mk links them
 * into the tests). */
#include "image.h"

#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})
#define SIDE 9

/* flat.txt: orthographic from z = 10, 4 units high; unit sphere at
 * (0, 0.5, 0) in flat colour (0.25, 0.75, 1) on background (0.2, 0.4, 0.6). */
typedef struct expected_pixel {
    int hit;
    double x, y, z; /* hit point */
} expected_pixel;

static expected_pixel expect_at(int i, int j)
{
    expected_pixel e;
    double r2;
    e.x = -2 + (i + 0.5) * 4.0 / SIDE;
    e.y = 2 - (j + 0.5) * 4.0 / SIDE;
    r2 = e.x * e.x + (e.y - 0.5) * (e.y - 0.5);
    assert_true(fabs(r2 - 1) > 1e-3); /* no pixel centre grazes the sphere */
    e.hit = r2 < 1;
    e.z = e.hit ? sqrt(1 - r2) : 0;
    return e;
}

static const double hit_rgb[3] = {0.25, 0.75, 1}, background_rgb[3] = {0.2, 0.4, 0.6};

static void render_to(char *dir, const char *const *outputs)
{
    const char *args[16] = {"render", NULL, "--size", "9", "--quiet"};
    run_result r;
    int n = 5, k;
    args[1] = fixture(0, "flat.txt");
    for (k = 0; outputs[k]; k++) args[n++] = outputs[k];
    args[n] = NULL;
    if (run_args(&r, args) != 0) print_error("render failed: %s\n", r.err);
    assert_int_equal(r.exit_code, 0);
    assert_int_equal(r.err_len, 0); /* --quiet */
    run_result_free(&r);
    (void)dir;
}

/* 8-bit: linear, clamped, times 255, rounded; no gamma. */
static void check_bytes(const unsigned char *rgb, int width, int height)
{
    static const unsigned char hit8[3] = {64, 191, 255}, bg8[3] = {51, 102, 153};
    int i, j, c, hits = 0;
    assert_int_equal(width, SIDE);
    assert_int_equal(height, SIDE);
    for (j = 0; j < SIDE; j++)
        for (i = 0; i < SIDE; i++) {
            expected_pixel e = expect_at(i, j);
            hits += e.hit;
            for (c = 0; c < 3; c++) assert_int_equal(rgb[3 * (j * SIDE + i) + c], e.hit ? hit8[c] : bg8[c]);
        }
    assert_true(hits > 10 && hits < SIDE * SIDE - 10);
}

static void ppm_and_png_hold_clamped_linear_bytes(void **state)
{
    char *dir = *state;
    unsigned char *rgb;
    int w, h;
    render_to(dir, ARGS("-o", path_in(1, dir, "c.ppm")));
    assert_int_equal(read_ppm(path_in(1, dir, "c.ppm"), &w, &h, &rgb), 0);
    check_bytes(rgb, w, h);
    free(rgb);
#ifdef DURER_HAVE_PNG
    render_to(dir, ARGS("-o", path_in(1, dir, "c.png")));
    assert_int_equal(read_png(path_in(1, dir, "c.png"), &w, &h, &rgb), 0);
    check_bytes(rgb, w, h);
    free(rgb);
#endif
}

static const float *pixel(const float *rgb, int i, int j) { return rgb + 3 * (j * SIDE + i); }

/* PFM keeps floats; the reader turns its bottom-up rows over, so a sphere
 * above the centre must come out at the top. */
static void pfm_holds_linear_floats_bottom_up(void **state)
{
    char *dir = *state;
    float *rgb;
    int w, h, i, j, c;
    render_to(dir, ARGS("-o", path_in(1, dir, "c.pfm")));
    assert_int_equal(read_pfm(path_in(1, dir, "c.pfm"), &w, &h, &rgb), 0);
    assert_int_equal(w, SIDE);
    assert_int_equal(h, SIDE);
    for (j = 0; j < SIDE; j++)
        for (i = 0; i < SIDE; i++) {
            expected_pixel e = expect_at(i, j);
            for (c = 0; c < 3; c++) assert_true(pixel(rgb, i, j)[c] == (float)(e.hit ? hit_rgb : background_rgb)[c]);
        }
    assert_true(expect_at(4, 1).hit && !expect_at(4, 7).hit); /* the check can see a flip */
    free(rgb);
}

/* The course's depth image (t0 white, t1 black) and normal image (|n|). */
static void depth_and_normal_images(void **state)
{
    char *dir = *state;
    float *depth, *normals;
    int w, h, i, j;
    render_to(dir, ARGS("--depth", "9", "10", path_in(1, dir, "d.pfm"), "--normals", path_in(2, dir, "n.pfm")));
    assert_int_equal(count_entries(dir), 2); /* no colour image unless asked */
    assert_int_equal(read_pfm(path_in(1, dir, "d.pfm"), &w, &h, &depth), 0);
    assert_int_equal(read_pfm(path_in(2, dir, "n.pfm"), &w, &h, &normals), 0);
    for (j = 0; j < SIDE; j++)
        for (i = 0; i < SIDE; i++) {
            expected_pixel e = expect_at(i, j);
            /* t = 10 - z, so 1 - (t - 9) / (10 - 9) = z */
            double g = e.hit ? e.z : 0;
            assert_close(pixel(depth, i, j)[0], g, 1e-6, 1e-6);
            assert_close(pixel(depth, i, j)[1], g, 1e-6, 1e-6);
            assert_close(pixel(normals, i, j)[0], e.hit ? fabs(e.x) : 0, 1e-6, 1e-6);
            assert_close(pixel(normals, i, j)[1], e.hit ? fabs(e.y - 0.5) : 0, 1e-6, 1e-6);
            assert_close(pixel(normals, i, j)[2], e.hit ? e.z : 0, 1e-6, 1e-6);
        }
    free(depth);
    free(normals);
    /* clamping: t0 = 9.5 white, t1 = 9.6 black: the centre (t = 9.134) is white */
    render_to(dir, ARGS("--depth", "9.5", "9.6", path_in(1, dir, "d2.pfm")));
    assert_int_equal(read_pfm(path_in(1, dir, "d2.pfm"), &w, &h, &depth), 0);
    assert_true(pixel(depth, 4, 4)[0] == 1.0f);
    assert_true(pixel(depth, 0, 0)[0] == 0.0f);
    free(depth);
}

/* bright.txt: the centre pixel is linear (1.6, 0.8, 0.2): 8-bit files clamp
 * red to 255, PFM keeps 1.6. */
static void only_8_bit_files_clamp(void **state)
{
    char *dir = *state;
    const char *args[] = {"render", NULL, "--size", "9", "--quiet", "-o", NULL, NULL};
    unsigned char *bytes;
    float *rgb;
    run_result r;
    int w, h;
    args[1] = fixture(0, "bright.txt");
    args[6] = path_in(1, dir, "b.ppm");
    assert_int_equal(run_args(&r, args), 0);
    run_result_free(&r);
    args[6] = path_in(1, dir, "b.pfm");
    assert_int_equal(run_args(&r, args), 0);
    run_result_free(&r);
    assert_int_equal(read_ppm(path_in(1, dir, "b.ppm"), &w, &h, &bytes), 0);
    assert_int_equal(bytes[3 * (4 * SIDE + 4)], 255);
    assert_int_equal(bytes[3 * (4 * SIDE + 4) + 1], 204); /* 0.8 * 255 */
    assert_int_equal(bytes[3 * (4 * SIDE + 4) + 2], 51);  /* 0.2 * 255 */
    assert_int_equal(read_pfm(path_in(1, dir, "b.pfm"), &w, &h, &rgb), 0);
    assert_close(pixel(rgb, 4, 4)[0], 1.6, 1e-6, 0);
    assert_close(pixel(rgb, 4, 4)[1], 0.8, 1e-6, 0);
    assert_close(pixel(rgb, 4, 4)[2], 0.2, 1e-6, 0);
    free(bytes);
    free(rgb);
}

#ifdef DURER_HAVE_EXR
static float channel_at(const char *path, const char *name, int i, int j)
{
    exr_channel_data ch;
    float v;
    int got = read_exr_channel(path, name, &ch);
    if (got != 0) print_error("no channel %s\n", name);
    assert_int_equal(got, 0);
    assert_false(ch.is_uint);
    assert_int_equal(ch.width, SIDE);
    assert_int_equal(ch.height, SIDE);
    v = ch.f[j * SIDE + i];
    free(ch.f);
    return v;
}

static uint32_t id_at(const char *path, int i, int j)
{
    exr_channel_data ch;
    uint32_t v;
    assert_int_equal(read_exr_channel(path, "id", &ch), 0);
    assert_true(ch.is_uint);
    v = ch.u[j * SIDE + i];
    free(ch.u);
    return v;
}

static void aov_exr_has_every_channel(void **state)
{
    static const char *const names[] = {"R", "G", "B", "Z", "N.x", "N.y", "N.z", "P.x", "P.y", "P.z", "id"};
    char *dir = *state, list[256], *copy, *tok;
    const char *path = path_in(1, dir, "a.exr");
    durer_scene *scene = durer_scene_create();
    durer_camera camera;
    durer_ray ray;
    durer_hit hit;
    durer_color color;
    size_t k;
    int count = 0;
    render_to(dir, ARGS("--aov", path));
    assert_int_equal(read_exr_channel_names(path, list, sizeof list), 0);
    for (k = 0; k < sizeof names / sizeof names[0]; k++) {
        int found = 0;
        copy = strdup(list);
        for (tok = strtok(copy, ","); tok; tok = strtok(NULL, ",")) found |= strcmp(tok, names[k]) == 0;
        free(copy);
        if (!found) print_error("channel %s missing from %s\n", names[k], list);
        assert_true(found);
    }
    for (tok = list; (tok = strchr(tok, ',')) != NULL; tok++) count++;
    assert_int_equal(count + 1, 11);

    /* the centre pixel's ray, in-process, against every channel */
    assert_int_equal(durer_scene_load(scene, fixture(0, "flat.txt")), DURER_OK);
    assert_int_equal(durer_scene_commit(scene), DURER_OK);
    assert_int_equal(durer_scene_get_camera(scene, &camera), DURER_OK);
    assert_int_equal(durer_camera_ray(&camera, SIDE, SIDE, 4.5, 4.5, &ray), DURER_OK);
    assert_int_equal(durer_cast(scene, &ray, &hit), DURER_HIT);
    assert_int_equal(durer_shade(scene, &ray, &hit, 0, &color), DURER_OK);
    /* and by hand: the centre ray meets the sphere at z = sqrt(0.75) */
    assert_close(hit.t, 10 - sqrt(0.75), 1e-12, 0);
    assert_true(channel_at(path, "R", 4, 4) == (float)color.r && color.r == 0.25);
    assert_true(channel_at(path, "G", 4, 4) == (float)color.g && color.g == 0.75);
    assert_true(channel_at(path, "B", 4, 4) == (float)color.b && color.b == 1);
    assert_true(channel_at(path, "Z", 4, 4) == (float)hit.t);
    assert_true(channel_at(path, "N.x", 4, 4) == (float)hit.normal.x);
    assert_true(channel_at(path, "N.y", 4, 4) == (float)hit.normal.y);
    assert_true(channel_at(path, "N.z", 4, 4) == (float)hit.normal.z);
    assert_close(channel_at(path, "N.y", 4, 4), -0.5, 1e-6, 0);
    assert_true(channel_at(path, "P.x", 4, 4) == (float)hit.point.x);
    assert_true(channel_at(path, "P.y", 4, 4) == (float)hit.point.y);
    assert_true(channel_at(path, "P.z", 4, 4) == (float)hit.point.z);
    assert_int_equal(id_at(path, 4, 4), 0);
    /* a corner misses: background, Z = +inf, no normal, no id */
    assert_true(channel_at(path, "R", 0, 0) == 0.2f);
    assert_true(channel_at(path, "B", 0, 0) == 0.6f);
    assert_true(isinf(channel_at(path, "Z", 0, 0)) && channel_at(path, "Z", 0, 0) > 0);
    assert_true(channel_at(path, "N.z", 0, 0) == 0.0f);
    assert_true(channel_at(path, "P.x", 0, 0) == 0.0f);
    assert_int_equal(id_at(path, 0, 0), DURER_INVALID_ID);
    durer_scene_free(scene);
}

static void exr_colour_output_is_rgb(void **state)
{
    char *dir = *state, list[64];
    const char *path = path_in(1, dir, "c.exr");
    render_to(dir, ARGS("-o", path));
    assert_int_equal(read_exr_channel_names(path, list, sizeof list), 0);
    assert_string_equal(list, "B,G,R"); /* EXR keeps channels sorted by name */
    assert_true(channel_at(path, "G", 4, 4) == 0.75f);
}
#endif

static void default_output_name_follows_the_scene(void **state)
{
    char *dir = *state;
    run_spec spec;
    run_result r;
    memset(&spec, 0, sizeof spec);
    spec.args = ARGS("render", fixture(0, "flat.txt"), "--size", "9");
    spec.cwd = dir;
    run_durer(&spec, &r);
    assert_int_equal(r.exit_code, 0);
#ifdef DURER_HAVE_PNG
    assert_non_null(strstr(r.err, "wrote flat.png"));
    assert_int_equal(count_entries(dir), 1);
#else
    assert_non_null(strstr(r.err, "wrote flat.ppm"));
#endif
    run_result_free(&r);
}

/* ---- the writers, called directly ---- */

/* Samples with known encodings: both sides of the sRGB curve's linear
 * toe (0.0031308), mid-grey, the ends, and values that must clamp. */
static const float known[] = {0.0f, 0.002f, 0.0031308f, 0.01f, 0.05f, 0.18f, 0.214f, 0.3f,
                              0.5f, 0.7f,   0.9f,       0.99f, 1.0f,  1.6f,  -0.25f, 1e-6f};
#define KNOWN_W 8
#define KNOWN_H 2 /* 3 * 8 * 2 = 48 samples: `known` three times over */

static image_rgb known_image(float *rgb, int srgb)
{
    image_rgb image;
    size_t k;
    memset(&image, 0, sizeof image);
    for (k = 0; k < 3 * KNOWN_W * KNOWN_H; k++) rgb[k] = known[(k * 7) % 16]; /* every value in every channel */
    image.width = KNOWN_W;
    image.height = KNOWN_H;
    image.rgb = rgb;
    image.srgb = srgb;
    return image;
}

/* The expected bytes, from the definitions: IEC 61966-2-1's curve, then
 * clamp, x255, round; linear: clamp, x255, round. */
static int expected_byte(double v, int srgb)
{
    double e;
    if (!(v > 0)) return 0;
    if (v > 1) v = 1;
    e = !srgb ? v : v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1 / 2.4) - 0.055;
    if (e > 1) e = 1;
    return (int)floor(e * 255 + 0.5);
}

static void check_known_bytes(const unsigned char *bytes, int width, int height, const float *rgb, int srgb)
{
    int k;
    assert_int_equal(width, KNOWN_W);
    assert_int_equal(height, KNOWN_H);
    for (k = 0; k < 3 * KNOWN_W * KNOWN_H; k++) {
        if (bytes[k] != expected_byte(rgb[k], srgb))
            print_error("sample %d: %g written as %d, expected %d\n", k, rgb[k], bytes[k], expected_byte(rgb[k], srgb));
        assert_int_equal(bytes[k], expected_byte(rgb[k], srgb));
    }
}

static void write_file(const char *path, image_format format, const image_rgb *image)
{
    char err[256] = "";
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    if (image_write_rgb(f, format, image, err, sizeof err) != 0) print_error("%s: %s\n", path, err);
    assert_int_equal(fclose(f), 0);
    assert_string_equal(err, "");
}

/* The byte encoders against the definitions, one by one, including NaN
 * and values written out by hand (0.18 -> 118, 0.5 -> 188: no gamma
 * would give 46 and 128). */
static void test_byte_encoders_follow_the_definitions(void **state)
{
    size_t k;
    (void)state;
    for (k = 0; k < sizeof known / sizeof known[0]; k++) {
        assert_int_equal(image_to_byte(known[k]), expected_byte(known[k], 0));
        assert_int_equal(image_to_srgb_byte(known[k]), expected_byte(known[k], 1));
        assert_int_equal(image_encode_byte(known[k], 0), expected_byte(known[k], 0));
        assert_int_equal(image_encode_byte(known[k], 1), expected_byte(known[k], 1));
    }
    assert_int_equal(image_to_srgb_byte(0.002f), 7);  /* 12.92 * 0.002 * 255 = 6.59 */
    assert_int_equal(image_to_srgb_byte(0.18f), 118); /* 117.65 */
    assert_int_equal(image_to_srgb_byte(0.5f), 188);  /* 187.52 */
    assert_int_equal(image_to_srgb_byte(1.6f), 255);
    assert_int_equal(image_to_srgb_byte(-0.25f), 0);
    assert_int_equal(image_to_srgb_byte(NAN), 0);
    assert_int_equal(image_to_byte(0.18f), 46);
}

#ifdef DURER_HAVE_PNG
/* Linear bytes, and a gAMA of exactly 1.0 (100000) and no sRGB chunk, so a
 * viewer does not take them for sRGB. */
static void linear_png_says_gamma_1(void **state)
{
    char *dir = *state;
    const char *path = path_in(1, dir, "linear.png");
    float rgb[3 * KNOWN_W * KNOWN_H];
    image_rgb image = known_image(rgb, 0);
    unsigned char chunk[8], *bytes;
    int w, h;
    write_file(path, IMAGE_PNG, &image);
    assert_int_equal(read_png_chunk(path, "gAMA", chunk, sizeof chunk), 4);
    assert_int_equal((long)chunk[0] << 24 | chunk[1] << 16 | chunk[2] << 8 | chunk[3], 100000);
    assert_int_equal(read_png_chunk(path, "sRGB", chunk, sizeof chunk), -1);
    assert_int_equal(read_png_chunk(path, "iCCP", chunk, sizeof chunk), -1);
    assert_int_equal(read_png_chunk(path, "IHDR", chunk, sizeof chunk), 13); /* the reader reads chunks */
    assert_int_equal(read_png(path, &w, &h, &bytes), 0);
    check_known_bytes(bytes, w, h, rgb, 0);
    free(bytes);
}

/* sRGB-encoded bytes, and the sRGB chunk (perceptual intent), with the
 * gAMA of 1/2.2 (45455) and the cHRM that the PNG specification asks to
 * go with it. */
static void srgb_png_has_the_srgb_chunk(void **state)
{
    char *dir = *state;
    const char *path = path_in(1, dir, "srgb.png");
    float rgb[3 * KNOWN_W * KNOWN_H];
    image_rgb image = known_image(rgb, 1);
    unsigned char chunk[8], *bytes;
    int w, h;
    write_file(path, IMAGE_PNG, &image);
    assert_int_equal(read_png_chunk(path, "sRGB", chunk, sizeof chunk), 1);
    assert_int_equal(chunk[0], 0); /* perceptual */
    assert_int_equal(read_png_chunk(path, "gAMA", chunk, sizeof chunk), 4);
    assert_int_equal((long)chunk[0] << 24 | chunk[1] << 16 | chunk[2] << 8 | chunk[3], 45455);
    assert_int_equal(read_png_chunk(path, "cHRM", chunk, sizeof chunk), 32);
    assert_int_equal(read_png(path, &w, &h, &bytes), 0);
    check_known_bytes(bytes, w, h, rgb, 1);
    free(bytes);
}
#endif

/* PPM has nowhere to say it: the bytes themselves are encoded. */
static void ppm_writes_the_encoded_bytes(void **state)
{
    char *dir = *state;
    float rgb[3 * KNOWN_W * KNOWN_H];
    image_rgb linear = known_image(rgb, 0), srgb = known_image(rgb, 1);
    unsigned char *bytes;
    int w, h;
    write_file(path_in(1, dir, "linear.ppm"), IMAGE_PPM, &linear);
    write_file(path_in(2, dir, "srgb.ppm"), IMAGE_PPM, &srgb);
    assert_int_equal(read_ppm(path_in(1, dir, "linear.ppm"), &w, &h, &bytes), 0);
    check_known_bytes(bytes, w, h, rgb, 0);
    free(bytes);
    assert_int_equal(read_ppm(path_in(2, dir, "srgb.ppm"), &w, &h, &bytes), 0);
    check_known_bytes(bytes, w, h, rgb, 1);
    free(bytes);
}

/* Float formats stay linear and unclamped whatever srgb says. */
static void float_formats_ignore_srgb(void **state)
{
    char *dir = *state;
    float rgb[3 * KNOWN_W * KNOWN_H], *back;
    image_rgb image = known_image(rgb, 1);
    int w, h, k;
    write_file(path_in(1, dir, "srgb.pfm"), IMAGE_PFM, &image);
    assert_int_equal(read_pfm(path_in(1, dir, "srgb.pfm"), &w, &h, &back), 0);
    assert_int_equal(w, KNOWN_W);
    assert_int_equal(h, KNOWN_H);
    for (k = 0; k < 3 * KNOWN_W * KNOWN_H; k++) assert_memory_equal(&back[k], &rgb[k], sizeof(float));
    free(back);
#ifdef DURER_HAVE_EXR
    {
        exr_channel_data ch;
        write_file(path_in(2, dir, "srgb.exr"), IMAGE_EXR, &image);
        assert_int_equal(read_exr_channel(path_in(2, dir, "srgb.exr"), "G", &ch), 0);
        assert_int_equal(ch.width, KNOWN_W);
        for (k = 0; k < KNOWN_W * KNOWN_H; k++) assert_memory_equal(&ch.f[k], &rgb[3 * k + 1], sizeof(float));
        free(ch.f);
    }
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        WITH_FOLDER(ppm_and_png_hold_clamped_linear_bytes),
        WITH_FOLDER(pfm_holds_linear_floats_bottom_up),
        WITH_FOLDER(depth_and_normal_images),
        WITH_FOLDER(only_8_bit_files_clamp),
#ifdef DURER_HAVE_EXR
        WITH_FOLDER(aov_exr_has_every_channel),
        WITH_FOLDER(exr_colour_output_is_rgb),
#endif
        WITH_FOLDER(default_output_name_follows_the_scene),
        cmocka_unit_test(test_byte_encoders_follow_the_definitions),
#ifdef DURER_HAVE_PNG
        WITH_FOLDER(linear_png_says_gamma_1),
        WITH_FOLDER(srgb_png_has_the_srgb_chunk),
#endif
        WITH_FOLDER(ppm_writes_the_encoded_bytes),
        WITH_FOLDER(float_formats_ignore_srgb),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
