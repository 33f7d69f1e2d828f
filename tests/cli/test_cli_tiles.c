/* test_cli_tiles.c -- `durer render --pixelbounds / --cropwindow` and
 * `durer merge`: a tile's pixels are the whole render's, read back by
 * independent readers, for every option that changes pixels; an EXR tile's
 * header says where it sits and what made it (the scene hash recomputed
 * here from the file's bytes); merged tiles are the whole render byte for
 * byte in every format; and each kind of bad set of tiles is refused with
 * exit 2, a message naming the problem, and nothing written. */
#include "read_image.h"
#include "spawn.h"
#include "testutil.h"

#include <stdlib.h>
#include <sys/resource.h>
#include <unistd.h>

#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})
#define W 37
#define H 29
#define SCENE (DURER_SOURCE_DIR "/scenes/demo.txt")

/* `durer render SCENE --size WxH --quiet` + the option set + extra. */
static void render(const char *scene, const char *const *options, const char *const *extra)
{
    const char *args[40] = {"render", scene, "--size", "37x29", "--quiet"};
    run_result r;
    int n = 5, k;
    for (k = 0; options[k]; k++) args[n++] = options[k];
    for (k = 0; extra[k]; k++) args[n++] = extra[k];
    args[n] = NULL;
    if (run_args(&r, args) != 0) print_error("render failed: %s\n", r.err);
    assert_int_equal(r.exit_code, 0);
    run_result_free(&r);
}

/* Every option that changes pixels: none, a regular grid with shadows,
 * jitter with a seed, and all of them (few: make check runs this file
 * under valgrind too). */
static const char *const *const option_sets[] = {ARGS("--spp", "1"), ARGS("--spp", "9", "--shadows"),
                                                 ARGS("--jitter", "--seed", "5", "--spp", "4"),
                                                 ARGS("--jitter", "--spp", "16", "--seed", "77", "--shadows")};
#define OPTION_SETS (sizeof option_sets / sizeof option_sets[0])

#ifdef DURER_HAVE_EXR
static const char *const aov_channels[] = {"R", "G", "B", "Z", "N.x", "N.y", "N.z", "P.x", "P.y", "P.z", "id"};
#endif

/* The tile's files hold the whole files' pixels [x0, x1) x [y0, y1). */
static void expect_crop(const char *dir, int x0, int x1, int y0, int y1)
{
    float *whole, *tile;
    int w, h, y;
    size_t c;
    assert_int_equal(read_pfm(path_in(0, dir, "whole.pfm"), &w, &h, &whole), 0);
    assert_int_equal(read_pfm(path_in(0, dir, "tile.pfm"), &w, &h, &tile), 0);
    assert_int_equal(w, x1 - x0);
    assert_int_equal(h, y1 - y0);
    for (y = y0; y < y1; y++)
        assert_memory_equal(whole + 3 * ((size_t)y * W + x0), tile + 3 * ((size_t)(y - y0) * w), 3 * w * sizeof(float));
    free(whole);
    free(tile);
#ifdef DURER_HAVE_EXR
    for (c = 0; c < sizeof aov_channels / sizeof aov_channels[0]; c++) {
        exr_channel_data a, b;
        const unsigned char *pa, *pb;
        assert_int_equal(read_exr_channel(path_in(0, dir, "whole.exr"), aov_channels[c], &a), 0);
        assert_int_equal(read_exr_channel(path_in(0, dir, "tile.exr"), aov_channels[c], &b), 0);
        pa = a.is_uint ? (const void *)a.u : (const void *)a.f;
        pb = b.is_uint ? (const void *)b.u : (const void *)b.f;
        assert_int_equal(a.width, W);
        assert_int_equal(b.width, x1 - x0);
        assert_int_equal(b.height, y1 - y0);
        for (y = y0; y < y1; y++)
            assert_memory_equal(pa + 4 * ((size_t)y * W + x0), pb + 4 * ((size_t)(y - y0) * b.width), 4 * b.width);
        free(a.is_uint ? (void *)a.u : (void *)a.f);
        free(b.is_uint ? (void *)b.u : (void *)b.f);
    }
#else
    (void)c;
#endif
}

static void tile_pixels_are_the_whole_renders(void **state)
{
    const char *dir = *state;
    size_t k;
    char whole_pfm[512], whole_exr[512], tile_pfm[512], tile_exr[512];
    snprintf(whole_pfm, sizeof whole_pfm, "%s/whole.pfm", dir);
    snprintf(whole_exr, sizeof whole_exr, "%s/whole.exr", dir);
    snprintf(tile_pfm, sizeof tile_pfm, "%s/tile.pfm", dir);
    snprintf(tile_exr, sizeof tile_exr, "%s/tile.exr", dir);
    for (k = 0; k < OPTION_SETS; k++) {
#ifdef DURER_HAVE_EXR
        render(SCENE, option_sets[k], ARGS("-o", whole_pfm, "--aov", whole_exr));
        render(SCENE, option_sets[k], ARGS("-o", tile_pfm, "--aov", tile_exr, "--pixelbounds", "5,23,3,27"));
        expect_crop(dir, 5, 23, 3, 27);
        /* pbrt rounds fractions up: ceil(0.3 * 37) = 12, ceil(0.9 * 37) = 34, ceil(0.5 * 29) = 15 */
        render(SCENE, option_sets[k], ARGS("-o", tile_pfm, "--aov", tile_exr, "--cropwindow", "0.3,0.9,0.5,1"));
        expect_crop(dir, 12, 34, 15, 29);
        render(SCENE, option_sets[k], ARGS("-o", tile_pfm, "--aov", tile_exr, "--pixelbounds", "36,37,0,1"));
        expect_crop(dir, 36, 37, 0, 1);
#else
        render(SCENE, option_sets[k], ARGS("-o", whole_pfm));
        render(SCENE, option_sets[k], ARGS("-o", tile_pfm, "--pixelbounds", "5,23,3,27"));
        expect_crop(dir, 5, 23, 3, 27);
#endif
    }
}

/* Bounds beyond the image, empty or malformed. */
static void bad_bounds_are_refused(void **state)
{
    const char *dir = *state;
    const char *out = path_in(1, dir, "x.pfm");
    expect_exit(2, ARGS("render", SCENE, "--size", "37x29", "-o", out, "--pixelbounds", "0,38,0,29"), "leaves the");
    expect_exit(2, ARGS("render", SCENE, "--size", "37x29", "-o", out, "--pixelbounds", "5,5,0,29"), "X0 < X1");
    expect_exit(1, ARGS("render", SCENE, "-o", out, "--pixelbounds", "1,2,3"), "X0,X1,Y0,Y1");
    expect_exit(1, ARGS("render", SCENE, "-o", out, "--pixelbounds", "1,2,3,x"), "--pixelbounds");
    expect_exit(2, ARGS("render", SCENE, "-o", out, "--cropwindow", "0,1.5,0,1"), "not in [0,1]");
    /* 0.01 and 0.02 of 37 pixels both round up to pixel 1: no pixel between */
    expect_exit(2, ARGS("render", SCENE, "--size", "37x29", "-o", out, "--cropwindow", "0.01,0.02,0,1"),
                "holds no pixel");
    expect_exit(1, ARGS("render", SCENE, "-o", out, "--cropwindow", "0,1,0,1", "--pixelbounds", "0,1,0,1"), "once");
    assert_int_equal(count_entries(dir), 0);
}

#ifdef DURER_HAVE_EXR
/* FNV-1a 64 over the file's bytes, computed here on its own. */
static unsigned long long file_hash(const char *path)
{
    size_t n, k;
    char *text = slurp_file(path, &n);
    unsigned long long h = 0xCBF29CE484222325ull;
    assert_non_null(text);
    for (k = 0; k < n; k++) h = (h ^ (unsigned char)text[k]) * 0x100000001B3ull;
    free(text);
    return h;
}

static void exr_tile_says_where_and_what(void **state)
{
    const char *dir = *state;
    int data[4], display[4];
    char scene[256], options[256], expected[64];
    render(SCENE, option_sets[3], ARGS("--aov", path_in(0, dir, "t.exr"), "--pixelbounds", "5,23,3,27"));
    assert_int_equal(read_exr_windows(path_in(0, dir, "t.exr"), data, display, scene, options, sizeof scene), 0);
    assert_true(data[0] == 5 && data[1] == 3 && data[2] == 22 && data[3] == 26);
    assert_true(display[0] == 0 && display[1] == 0 && display[2] == W - 1 && display[3] == H - 1);
    snprintf(expected, sizeof expected, "fnv1a64:%016llx", file_hash(SCENE));
    assert_string_equal(scene, expected);
    assert_non_null(strstr(options, "size 37x29"));
    assert_non_null(strstr(options, "spp 16"));
    assert_non_null(strstr(options, "jitter 1"));
    assert_non_null(strstr(options, "seed 77"));
    assert_non_null(strstr(options, "shadows 1"));
    /* a whole render is no tile: nothing is added to its header */
    render(SCENE, option_sets[3], ARGS("--aov", path_in(0, dir, "w.exr")));
    assert_int_equal(read_exr_windows(path_in(0, dir, "w.exr"), data, display, scene, options, sizeof scene), 0);
    assert_string_equal(scene, "");
    assert_true(data[2] == W - 1 && display[2] == W - 1);
}

/* Five tiles of uneven sizes, cut across the 16-pixel grid. */
static const char *const tile_bounds[] = {"0,13,0,7", "13,37,0,7", "0,20,7,29", "20,31,7,29", "31,37,7,29"};
#define TILES 5

static void render_tiles(const char *dir, const char *const *options)
{
    int k;
    for (k = 0; k < TILES; k++) {
        char name[32];
        snprintf(name, sizeof name, "tile%d.exr", k);
        render(SCENE, options, ARGS("--aov", path_in(0, dir, name), "--pixelbounds", tile_bounds[k]));
    }
}

static void expect_same_file(const char *a, const char *b)
{
    size_t na, nb;
    char *x = slurp_file(a, &na), *y = slurp_file(b, &nb);
    assert_non_null(x);
    assert_non_null(y);
    assert_int_equal(na, nb);
    assert_memory_equal(x, y, na);
    free(x);
    free(y);
}

static void merge_is_the_whole_render(void **state)
{
    static const char *const formats[] = {"exr", "pfm", "ppm", "png"};
    const char *dir = *state;
    size_t f;
    render_tiles(dir, option_sets[3]);
    for (f = 0; f < sizeof formats / sizeof formats[0]; f++) {
        char whole[32], merged[32];
        const char *args[12] = {"merge", "--quiet", "-o", NULL};
        int k;
#ifndef DURER_HAVE_PNG
        if (strcmp(formats[f], "png") == 0) continue;
#endif
        snprintf(whole, sizeof whole, "whole.%s", formats[f]);
        snprintf(merged, sizeof merged, "merged.%s", formats[f]);
        render(SCENE, option_sets[3],
               strcmp(formats[f], "exr") == 0 ? ARGS("--aov", path_in(1, dir, whole)) : ARGS("-o", path_in(1, dir, whole)));
        args[3] = path_in(2, dir, merged);
        for (k = 0; k < TILES; k++) {
            static char names[TILES][512];
            snprintf(names[k], sizeof names[k], "%s/tile%d.exr", dir, (k + 2) % TILES); /* any order */
            args[4 + k] = names[k];
        }
        args[4 + TILES] = NULL;
        expect_exit(0, args, NULL);
        expect_same_file(path_in(1, dir, whole), path_in(2, dir, merged));
    }
}

/* 16 tiles (15 of one row, and the rest) merged with at most 12 files
 * open: merge opens a tile for its rows only. */
#define ROW_TILES 16
static void merge_opens_a_tile_at_a_time(void **state)
{
    const char *dir = *state;
    const char *args[ROW_TILES + 8] = {"merge", "--quiet", "-o", NULL};
    static char names[ROW_TILES][512];
    struct rlimit saved, low;
    run_result r;
    int y;
    for (y = 0; y < ROW_TILES; y++) {
        char bounds[32];
        snprintf(bounds, sizeof bounds, "0,37,%d,%d", y, y + 1 < ROW_TILES ? y + 1 : H);
        snprintf(names[y], sizeof names[y], "%s/row%02d.exr", dir, y);
        render(SCENE, option_sets[2], ARGS("--aov", names[y], "--pixelbounds", bounds));
        args[4 + y] = names[y];
    }
    args[3] = path_in(1, dir, "merged.exr");
    args[4 + ROW_TILES] = NULL;
    render(SCENE, option_sets[2], ARGS("--aov", path_in(2, dir, "whole.exr")));
    assert_int_equal(getrlimit(RLIMIT_NOFILE, &saved), 0);
    low = saved;
    low.rlim_cur = 12; /* the spawned merge inherits it */
    assert_int_equal(setrlimit(RLIMIT_NOFILE, &low), 0);
    y = run_args(&r, args);
    assert_int_equal(setrlimit(RLIMIT_NOFILE, &saved), 0);
    if (y != 0) print_error("merge: %s\n", r.err);
    assert_int_equal(y, 0);
    run_result_free(&r);
    expect_same_file(path_in(2, dir, "whole.exr"), path_in(1, dir, "merged.exr"));
}

/* merge with tiles 0..4 but `replace`'s path for tile `at` (NULL: left
 * out); exit 2, `says` in the message, and no output nor temporary left. */
static void expect_refused(const char *dir, int at, const char *replace, const char *says)
{
    const char *args[12] = {"merge", "-o", NULL};
    static char names[TILES][512];
    int k, n = 3, before = count_entries(dir);
    args[2] = path_in(3, dir, "merged.png");
    for (k = 0; k < TILES; k++) {
        snprintf(names[k], sizeof names[k], "%s/tile%d.exr", dir, k);
        if (k != at) args[n++] = names[k];
        else if (replace) args[n++] = replace;
    }
    args[n] = NULL;
    expect_exit(2, args, says);
    assert_int_equal(count_entries(dir), before);
}

static void merge_refuses_bad_tiles(void **state)
{
    const char *dir = *state;
    char copy[512];
    size_t n, k;
    char *bytes;
    FILE *f;
    render_tiles(dir, option_sets[2]);
    expect_refused(dir, 3, NULL, "do not cover");
    render(SCENE, option_sets[2], ARGS("--aov", path_in(0, dir, "over.exr"), "--pixelbounds", "19,31,7,29"));
    expect_refused(dir, 3, path_in(0, dir, "over.exr"), "overlap");
    render(DURER_SOURCE_DIR "/tests/cli/flat.txt", option_sets[2],
           ARGS("--aov", path_in(0, dir, "scene.exr"), "--pixelbounds", tile_bounds[3]));
    expect_refused(dir, 3, path_in(0, dir, "scene.exr"), "another scene");
    render(SCENE, ARGS("--jitter", "--seed", "6", "--spp", "4"),
           ARGS("--aov", path_in(0, dir, "seed.exr"), "--pixelbounds", tile_bounds[3]));
    expect_refused(dir, 3, path_in(0, dir, "seed.exr"), "other options");
    /* a method changes answers: a tile cast with another triangle method is another render */
    render(SCENE, ARGS("--jitter", "--seed", "5", "--spp", "4", "--method", "triangle=moller-trumbore"),
           ARGS("--aov", path_in(0, dir, "method.exr"), "--pixelbounds", tile_bounds[3]));
    expect_refused(dir, 3, path_in(0, dir, "method.exr"), "other options");
    render(SCENE, option_sets[2], ARGS("--aov", path_in(0, dir, "whole.exr")));
    expect_refused(dir, 3, path_in(0, dir, "whole.exr"), "not a durer tile");
    /* a tile cut short: by a third, and by its last 10 bytes (the chunk
     * table is then whole, and only the last chunk's end is missing) */
    bytes = slurp_file(path_in(0, dir, "tile3.exr"), &n);
    assert_non_null(bytes);
    for (k = 0; k < 2; k++) {
        size_t keep = k == 0 ? n * 2 / 3 : n - 10;
        snprintf(copy, sizeof copy, "%s/cut%d.exr", dir, (int)k);
        f = fopen(copy, "wb");
        assert_non_null(f);
        assert_int_equal(fwrite(bytes, 1, keep, f), keep);
        assert_int_equal(fclose(f), 0);
        expect_refused(dir, 3, copy, "truncated");
    }
    free(bytes);
    expect_refused(dir, 3, path_in(0, dir, "missing.exr"), "missing.exr");
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        WITH_FOLDER(tile_pixels_are_the_whole_renders),
        WITH_FOLDER(bad_bounds_are_refused),
#ifdef DURER_HAVE_EXR
        WITH_FOLDER(exr_tile_says_where_and_what),
        WITH_FOLDER(merge_is_the_whole_render),
        WITH_FOLDER(merge_refuses_bad_tiles),
        WITH_FOLDER(merge_opens_a_tile_at_a_time),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
