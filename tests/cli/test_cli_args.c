/* test_cli_args.c -- the conventions users bring: --spp counts samples,
 * one exit-code rule, getopt_long's --name=VALUE and --, a scene from
 * standard input and an image to standard output. */
#include "read_image.h"
#include "spawn.h"
#include "testutil.h"

#include <stdlib.h>
#include <sys/stat.h>

#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* --spp N: halfbox.txt's one pixel is the fraction of sample columns left
 * of x = -0.3, worked out by hand there for each n x n grid. */
static void spp_counts_samples(void **state)
{
    static const struct {
        const char *spp;
        float expected;
    } cases[] = {{"1", 0.0f}, {"4", 0.5f}, {"9", 1.0f / 3.0f}, {"16", 0.25f}};
    char *dir = *state;
    size_t k;
    for (k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        run_result r;
        const char *out = path_in(1, dir, "spp.pfm");
        float *rgb;
        int w, h, c;
        assert_int_equal(run_args(&r, ARGS("render", fixture(0, "halfbox.txt"), "--size", "1", "--spp", cases[k].spp,
                                           "--quiet", "-o", out)),
                         0);
        run_result_free(&r);
        assert_int_equal(read_pfm(out, &w, &h, &rgb), 0);
        assert_int_equal(w, 1);
        assert_int_equal(h, 1);
        for (c = 0; c < 3; c++) {
            if (fabs(rgb[c] - cases[k].expected) > 1e-6)
                print_error("--spp %s: pixel %g, expected %g\n", cases[k].spp, rgb[c], cases[k].expected);
            assert_close(rgb[c], cases[k].expected, 0, 1e-6);
        }
        free(rgb);
    }
}

/* A whole image: `durer render --spp 16` is the library's render with a
 * 4 x 4 grid (and not its 16 x 16 one), value for value. */
static void spp_matches_the_library_grid(void **state)
{
    char *dir = *state;
    const char *out = path_in(1, dir, "spp16.pfm");
    durer_scene *scene = durer_scene_create();
    durer_camera camera;
    durer_render_options options;
    durer_framebuffer fb;
    run_result r;
    float *rgb;
    int w, h, differs_from_16x16 = 0;
    size_t p;
    assert_int_equal(
        run_args(&r, ARGS("render", fixture(0, "bright.txt"), "--size", "24", "--spp", "16", "--quiet", "-o", out)), 0);
    run_result_free(&r);
    assert_int_equal(read_pfm(out, &w, &h, &rgb), 0);
    assert_int_equal(w, 24);
    assert_int_equal(h, 24);

    assert_int_equal(durer_scene_load(scene, fixture(0, "bright.txt")), DURER_OK);
    assert_int_equal(durer_scene_commit(scene), DURER_OK);
    assert_int_equal(durer_scene_get_camera(scene, &camera), DURER_OK);
    memset(&fb, 0, sizeof fb);
    fb.width = fb.height = 24;
    fb.color = malloc(sizeof(float) * 3 * 24 * 24);
    assert_non_null(fb.color);
    durer_render_options_default(&options);
    options.samples = 4;
    assert_int_equal(durer_render(scene, &camera, &options, &fb), DURER_OK);
    for (p = 0; p < 3 * 24 * 24; p++) assert_true(rgb[p] == fb.color[p]);
    /* the control: a 16 x 16 grid gives another image on this sphere's edge */
    options.samples = 16;
    assert_int_equal(durer_render(scene, &camera, &options, &fb), DURER_OK);
    for (p = 0; p < 3 * 24 * 24; p++) differs_from_16x16 |= rgb[p] != fb.color[p];
    assert_true(differs_from_16x16);
    free(fb.color);
    free(rgb);
    durer_scene_free(scene);
}

static void test_spp_refuses_what_is_not_a_square(void **state)
{
    const char *scene = fixture(0, "flat.txt");
    (void)state;
    expect_exit(2, ARGS("render", scene, "--spp", "8", "-o", "/tmp/never.ppm"),
                "durer: --spp: 8 is not a square number of samples; the nearest are 4 and 9\n");
    expect_exit(2, ARGS("render", scene, "--spp", "2", "-o", "/tmp/never.ppm"), "the nearest are 1 and 4");
    expect_exit(2, ARGS("render", scene, "--spp", "3", "-o", "/tmp/never.ppm"), "the nearest are 1 and 4");
    expect_exit(2, ARGS("render", scene, "--spp", "4095", "-o", "/tmp/never.ppm"), "the nearest are 3969 and 4096");
    expect_exit(2, ARGS("render", scene, "--spp", "0", "-o", "/tmp/never.ppm"), "--spp: 0 is out of range (1..4096)");
    expect_exit(2, ARGS("render", scene, "--spp", "-4", "-o", "/tmp/never.ppm"), "out of range (1..4096)");
    expect_exit(2, ARGS("render", scene, "--spp", "4097", "-o", "/tmp/never.ppm"), "out of range (1..4096)");
    expect_exit(2, ARGS("render", scene, "--spp", "4225", "-o", "/tmp/never.ppm"), "out of range (1..4096)");
    expect_exit(1, ARGS("render", scene, "--spp", "four", "-o", "/tmp/never.ppm"), "not a whole number");
    expect_exit(1, ARGS("render", scene, "--spp", "4.0", "-o", "/tmp/never.ppm"), "not a whole number");
}

/* The limit itself is accepted: 4096 samples (64 x 64) of one pixel. */
static void spp_limit_is_accepted(void **state)
{
    char *dir = *state;
    expect_exit(0,
                ARGS("render", fixture(0, "flat.txt"), "--size", "1", "--spp", "4096", "--quiet", "-o",
                     path_in(1, dir, "max.ppm")),
                NULL);
    assert_true(file_exists(path_in(1, dir, "max.ppm")));
}

/* 0 ok, 1 usage, 2 input (scene, or a value beyond a limit), 3 output. */
static void one_exit_code_rule(void **state)
{
    char *dir = *state;
    const char *scene = fixture(0, "flat.txt");
    /* flat.txt leaves the aspect to the image: 65536 x 65536 > 2^28 */
    expect_exit(2, ARGS("render", scene, "--size", "65536", "-o", path_in(1, dir, "big.ppm")),
                "--size: 65536x65536 is more than 2^28 pixels");
    expect_exit(2, ARGS("render", scene, "--size", "65536", "-o", "-", "--format", "ppm"), "2^28");
    expect_exit(2, ARGS("render", scene, "--threads", "-1"), "out of range");
    expect_exit(2, ARGS("render", fixture(0, "broken.txt"), "-o", path_in(1, dir, "x.ppm")), "broken.txt:9:");
    expect_exit(1, ARGS("render", scene, "--foo"), "durer: render: unknown option '--foo' (see durer render --help)");
    expect_exit(1, ARGS("info", scene, "--foo=3"), "durer: info: unknown option '--foo' (see durer info --help)");
    expect_exit(1, ARGS("cast", scene, "-q"), "durer: cast: unknown option '-q' (see durer cast --help)");
    expect_exit(1, ARGS("render", scene, "--jitter=yes"), "--jitter takes no value");
    expect_exit(1, ARGS("render", scene, "--s", "4"), "ambiguous option '--s'");
    expect_exit(1, ARGS("render", scene, "--size"), "--size needs a value");
    expect_exit(1, ARGS("render", scene, "-o"), "--output needs a value");
    expect_exit(1, ARGS("render", scene, "--depth", "1", "2"), "--depth needs 3 values, T0 T1 FILE");
    expect_exit(3, ARGS("render", scene, "--size", "4", "-o", path_in(1, dir, "missing/out.ppm")), "missing");
    assert_int_equal(count_entries(dir), 0);
    /* every help says the one rule */
    {
        static const char *const commands[] = {"render", "cast", "info"};
        size_t k;
        for (k = 0; k < 4; k++) {
            run_result r;
            if (k < 3) assert_int_equal(run_args(&r, ARGS(commands[k], "--help")), 0);
            else assert_int_equal(run_args(&r, ARGS("--help")), 0);
            assert_non_null(strstr(r.out, "exit status: 0 ok; 1 usage error"));
            assert_non_null(strstr(r.out, "2 input error"));
            assert_non_null(strstr(r.out, "3 output error"));
            run_result_free(&r);
        }
    }
}

/* --size=64 is --size 64; -- ends the options, so a scene may be named
 * -x.txt; a value may look like an option (a negative T0). */
static void getopt_conventions(void **state)
{
    char *dir = *state;
    const char *scene = fixture(0, "flat.txt");
    char *text;
    FILE *f;
    run_spec spec;
    run_result r;
    unsigned char *rgb;
    int w, h;
    char output[4200];
    snprintf(output, sizeof output, "--output=%s", path_in(1, dir, "a"));
    expect_exit(0, ARGS("render", scene, "--size=7x5", "--quiet", output, "--format=ppm"), NULL);
    expect_exit(0, ARGS("render", "--size", "7x5", "--quiet", "-o", path_in(1, dir, "b.ppm"), scene), NULL);
    assert_int_equal(read_ppm(path_in(1, dir, "a"), &w, &h, &rgb), 0);
    assert_int_equal(w, 7);
    assert_int_equal(h, 5);
    free(rgb);
    assert_int_equal(read_ppm(path_in(1, dir, "b.ppm"), &w, &h, &rgb), 0);
    assert_int_equal(w, 7);
    assert_int_equal(h, 5);
    free(rgb);

    /* a scene named -x.txt */
    text = slurp_file(scene, NULL);
    f = fopen(path_in(1, dir, "-x.txt"), "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    free(text);
    memset(&spec, 0, sizeof spec);
    spec.cwd = dir;
    spec.args = ARGS("render", "-x.txt", "--size", "3");
    run_durer(&spec, &r);
    assert_int_equal(r.exit_code, 1);
    assert_non_null(strstr(r.err, "goes after --"));
    run_result_free(&r);
    spec.args = ARGS("render", "--size", "3", "--quiet", "--", "-x.txt");
    run_durer(&spec, &r);
    if (r.exit_code != 0) print_error("stderr: %s\n", r.err);
    assert_int_equal(r.exit_code, 0);
    run_result_free(&r);
    assert_true(file_exists(path_in(1, dir, "-x.png")) || file_exists(path_in(1, dir, "-x.ppm")));
    /* after --, an option-looking argument is a second scene */
    spec.args = ARGS("render", "--size", "3", "--", "-x.txt", "--quiet");
    run_durer(&spec, &r);
    assert_int_equal(r.exit_code, 1);
    assert_non_null(strstr(r.err, "unexpected argument '--quiet'"));
    run_result_free(&r);

    /* negative values stay values */
    expect_exit(0,
                ARGS("render", scene, "--size", "3", "--quiet", "--depth", "-1", "-20", path_in(1, dir, "d.pfm"), "-o",
                     path_in(2, dir, "c.ppm")),
                NULL);
    assert_true(file_exists(path_in(1, dir, "d.pfm")));
    expect_exit(1, ARGS("render", scene, "--depth", "-1", "--quiet", "d.pfm"),
                "--depth T1: '--quiet' is not a finite number");
}

/* Writes NAME in DIR from the fixture's text. */
static void copy_fixture(const char *dir, const char *fixture_name, const char *name)
{
    char *text = slurp_file(fixture(0, fixture_name), NULL);
    FILE *f = fopen(path_in(3, dir, name), "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    free(text);
}

static void scene_from_stdin(void **state)
{
    char *dir = *state;
    char *scene = slurp_file(fixture(0, "flat.txt"), NULL);
    char *from_stdin, *from_file;
    size_t n_stdin, n_file;
    run_spec spec;
    run_result r;
    memset(&spec, 0, sizeof spec);
    spec.input = scene;
    spec.args = ARGS("render", "-", "--size", "6", "--quiet", "-o", path_in(1, dir, "s.ppm"));
    run_durer(&spec, &r);
    if (r.exit_code != 0) print_error("stderr: %s\n", r.err);
    assert_int_equal(r.exit_code, 0);
    run_result_free(&r);
    expect_exit(0, ARGS("render", fixture(0, "flat.txt"), "--size", "6", "--quiet", "-o", path_in(2, dir, "f.ppm")),
                NULL);
    from_stdin = slurp_file(path_in(1, dir, "s.ppm"), &n_stdin);
    from_file = slurp_file(path_in(2, dir, "f.ppm"), &n_file);
    assert_true(n_stdin > 15);
    assert_int_equal(n_stdin, n_file);
    assert_memory_equal(from_stdin, from_file, n_file);
    free(from_stdin);
    free(from_file);

    /* the default output's name: stdin.png (stdin.ppm without libpng) here */
    spec.cwd = dir;
    spec.args = ARGS("render", "-", "--size", "6", "--quiet");
    run_durer(&spec, &r);
    assert_int_equal(r.exit_code, 0);
    run_result_free(&r);
#ifdef DURER_HAVE_PNG
    assert_true(file_exists(path_in(1, dir, "stdin.png")));
#else
    assert_true(file_exists(path_in(1, dir, "stdin.ppm")));
#endif
    spec.args = ARGS("render", "-", "--size", "6", "--quiet", "--format", "pfm");
    run_durer(&spec, &r);
    assert_int_equal(r.exit_code, 0);
    run_result_free(&r);
    assert_true(file_exists(path_in(1, dir, "stdin.pfm")));

    /* info - names it <stdin> */
    spec.cwd = NULL;
    spec.args = ARGS("info", "-");
    run_durer(&spec, &r);
    assert_int_equal(r.exit_code, 0);
    assert_non_null(strstr(r.out, "scene: <stdin>\n"));
    assert_non_null(strstr(r.out, "objects: 1 (1 sphere)"));
    run_result_free(&r);
    free(scene);

    /* errors name <stdin>:line:col */
    spec.input = "OrthographicCamera {\n  center 0 0 10\n  dir 0 0 -1\n}\n";
    spec.args = ARGS("render", "-", "-o", path_in(1, dir, "never.ppm"));
    run_durer(&spec, &r);
    assert_int_equal(r.exit_code, 2);
    if (!strstr(r.err, "durer: <stdin>:3:3: unknown keyword 'dir'")) print_error("stderr: %s\n", r.err);
    assert_non_null(strstr(r.err, "durer: <stdin>:3:3: unknown keyword 'dir'"));
    run_result_free(&r);
    spec.args = ARGS("info", "-");
    run_durer(&spec, &r);
    assert_int_equal(r.exit_code, 2);
    assert_non_null(strstr(r.err, "<stdin>:3:3:"));
    run_result_free(&r);
    assert_false(file_exists(path_in(1, dir, "never.ppm")));
}

/* OBJ files named by a scene on stdin are found from the working folder. */
static void stdin_scene_objs_are_relative_to_the_working_folder(void **state)
{
    char *dir = *state;
    char *scene = slurp_file(fixture(0, "info.txt"), NULL);
    run_spec spec;
    run_result r;
    memset(&spec, 0, sizeof spec);
    spec.input = scene;
    spec.args = ARGS("info", "-");
    spec.cwd = dir; /* no square.obj here */
    run_durer(&spec, &r);
    assert_int_equal(r.exit_code, 2);
    assert_non_null(strstr(r.err, "<stdin>:"));
    assert_non_null(strstr(r.err, "square.obj"));
    run_result_free(&r);
    copy_fixture(dir, "square.obj", "square.obj");
    run_durer(&spec, &r);
    if (r.exit_code != 0) print_error("stderr: %s\n", r.err);
    assert_int_equal(r.exit_code, 0);
    assert_non_null(strstr(r.out, "mesh 2 triangles 4 vertices"));
    run_result_free(&r);
    free(scene);
}

static void test_cast_refuses_a_scene_from_stdin(void **state)
{
    (void)state;
    expect_exit(1, ARGS("cast", "-"), "cast reads its rays from there");
}

/* -o - --format F: standard output gets the bytes -o x.F writes. */
static void expect_stdout_equals_file(const char *dir, const char *format, const char *name)
{
    run_result r;
    char *file;
    size_t n;
    assert_int_equal(run_args(&r, ARGS("render", fixture(0, "bright.txt"), "--size", "10x7", "--quiet", "-o",
                                       path_in(1, dir, name))),
                     0);
    run_result_free(&r);
    assert_int_equal(
        run_args(&r, ARGS("render", fixture(0, "bright.txt"), "--size", "10x7", "-o", "-", "--format", format)), 0);
    file = slurp_file(path_in(1, dir, name), &n);
    if (r.out_len != n)
        print_error("--format %s: %lu bytes on stdout, %lu in the file\n", format, (unsigned long)r.out_len,
                    (unsigned long)n);
    assert_true(n > 20);
    assert_int_equal(r.out_len, n);
    assert_memory_equal(r.out, file, n);
    assert_non_null(strstr(r.err, "wrote standard output"));
    free(file);
    run_result_free(&r);
}

static void image_to_stdout(void **state)
{
    char *dir = *state;
    const char *scene = fixture(0, "flat.txt");
    expect_stdout_equals_file(dir, "ppm", "x.ppm");
    expect_stdout_equals_file(dir, "pfm", "x.pfm");
#ifdef DURER_HAVE_PNG
    expect_stdout_equals_file(dir, "png", "x.png");
#endif
#ifdef DURER_HAVE_EXR
    expect_stdout_equals_file(dir, "exr", "x.exr"); /* a pipe: the writer seeks */
#endif
    expect_exit(1, ARGS("render", scene, "-o", "-"), "--format");
    expect_exit(1, ARGS("render", scene, "-o", "-", "--format", "jpg"), "'jpg' is not one of png, ppm, pfm, exr");
    expect_exit(1, ARGS("render", scene, "--normals", "-", "-o", "x.ppm"), "only the colour image");
    expect_exit(1, ARGS("render", scene, "-o", "-", "-o", "-", "--format", "ppm"), "twice");
    expect_exit(1, ARGS("render", scene, "-o", path_in(1, dir, "y.png"), "--format", "ppm"), "does not match");
    expect_exit(1, ARGS("render", scene, "--depth", "0", "1", path_in(1, dir, "d.ppm"), "--format", "ppm"), "no -o");
    /* --format names the format of a file without a known extension */
    expect_exit(0,
                ARGS("render", scene, "--size", "3", "--quiet", "-o", path_in(1, dir, "image.data"), "--format", "pfm"),
                NULL);
    {
        char *text = slurp_file(path_in(1, dir, "image.data"), NULL);
        assert_memory_equal(text, "PF\n3 3\n", 7);
        free(text);
    }
}

/* --srgb reaches the 8-bit writer: flat.txt's background blue 0.6 is
 * 153 linear, sRGB-encoded 1.055 * 0.6^(1/2.4) - 0.055 = 0.7971 -> 203. */
static void srgb_option_reaches_the_writer(void **state)
{
    char *dir = *state;
    unsigned char *linear, *srgb;
    int w, h;
    expect_exit(0, ARGS("render", fixture(0, "flat.txt"), "--size", "4", "--quiet", "-o", path_in(1, dir, "l.ppm")),
                NULL);
    expect_exit(
        0, ARGS("render", fixture(0, "flat.txt"), "--size", "4", "--quiet", "--srgb", "-o", path_in(1, dir, "s.ppm")),
        NULL);
    assert_int_equal(read_ppm(path_in(1, dir, "l.ppm"), &w, &h, &linear), 0);
    assert_int_equal(read_ppm(path_in(1, dir, "s.ppm"), &w, &h, &srgb), 0);
    /* pixel (0, 0), a corner: background */
    assert_int_equal(linear[2], 153);
    assert_int_equal(srgb[2], 203);
    free(linear);
    free(srgb);
}

/* Help lines fit 80 columns, and the new options are documented. */
static void test_help_documents_the_conventions(void **state)
{
    static const char *const mentions[] = {
        "--spp N",  "square number",   "4096",      "--srgb", "sRGB chunk", "gAMA 1.0",
        "--format", "standard output", "stdin.png", "--",     "- reads"};
    run_result r;
    const char *line;
    size_t k;
    (void)state;
    assert_int_equal(run_args(&r, ARGS("render", "--help")), 0);
    for (k = 0; k < sizeof mentions / sizeof mentions[0]; k++) {
        if (!strstr(r.out, mentions[k])) print_error("render --help does not mention %s\n", mentions[k]);
        assert_non_null(strstr(r.out, mentions[k]));
    }
    for (line = r.out; *line;) {
        size_t n = strcspn(line, "\n");
        if (n > 79) print_error("too long: %.*s\n", (int)n, line);
        assert_true(n <= 79);
        line += n + (line[n] != '\0');
    }
    run_result_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        WITH_FOLDER(spp_counts_samples),
        WITH_FOLDER(spp_matches_the_library_grid),
        cmocka_unit_test(test_spp_refuses_what_is_not_a_square),
        WITH_FOLDER(spp_limit_is_accepted),
        WITH_FOLDER(one_exit_code_rule),
        WITH_FOLDER(getopt_conventions),
        WITH_FOLDER(scene_from_stdin),
        WITH_FOLDER(stdin_scene_objs_are_relative_to_the_working_folder),
        cmocka_unit_test(test_cast_refuses_a_scene_from_stdin),
        WITH_FOLDER(image_to_stdout),
        WITH_FOLDER(srgb_option_reaches_the_writer),
        cmocka_unit_test(test_help_documents_the_conventions),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
