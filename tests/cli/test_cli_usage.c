/* test_cli_usage.c -- the durer command's exit codes, help, info and
 * progress bar, by running the built binary. */
#include "spawn.h"
#include "testutil.h"

#include <stdlib.h>
#include <sys/stat.h>

#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})

static void test_usage_errors_exit_1(void **state)
{
    const char *scene = fixture(0, "flat.txt");
    (void)state;
    expect_exit(1, ARGS("bogus"), "unknown command");
    expect_exit(1, ARGS("render"), "no scene");
    expect_exit(1, ARGS("render", scene, "--bogus"), "unknown option");
    expect_exit(1, ARGS("render", scene, "extra.txt"), "unexpected argument");
    expect_exit(1, ARGS("render", scene, "--size"), "needs a value");
    expect_exit(2, ARGS("render", scene, "--size", "0"), "out of range");
    expect_exit(2, ARGS("render", scene, "--size", "65537"), "out of range");
    expect_exit(2, ARGS("render", scene, "--size", "10x-3"), "out of range");
    expect_exit(1, ARGS("render", scene, "--size", "12y"), "not a whole number");
    /* each side allowed, but 65536 x 4097 > 2^28 pixels */
    expect_exit(2, ARGS("render", scene, "--size", "65536x4097", "-o", "/tmp/never.ppm"), "2^28");
    /* each side allowed, but the height from the aspect (none: square) makes 2^32 */
    expect_exit(2, ARGS("render", scene, "--size", "65536", "-o", "/tmp/never.ppm"), "2^28");
    expect_exit(2, ARGS("render", scene, "--spp", "0"), "out of range");
    expect_exit(2, ARGS("render", scene, "--spp", "65"), "not a square number");
    expect_exit(2, ARGS("render", scene, "--spp", "4097"), "out of range");
    expect_exit(2, ARGS("render", scene, "--threads", "-1"), "out of range");
    expect_exit(1, ARGS("render", scene, "--accel", "octree"), "'octree' is not one of none, ");
    { /* and it names every accelerator the library has */
        int k;
        for (k = 0; k < DURER_ACCEL_COUNT; k++)
            expect_exit(1, ARGS("render", scene, "--accel", "octree"), durer_accel_name((durer_accel)k));
    }
    expect_exit(1, ARGS("render", scene, "-o", "out.jpg"), "unknown image format");
    expect_exit(1, ARGS("render", scene, "--aov", "aov.png"), ".exr");
    expect_exit(1, ARGS("render", scene, "--depth", "1", "2"), "T0 T1 FILE");
    expect_exit(1, ARGS("render", scene, "--depth", "1", "x", "d.pfm"), "finite number");
    expect_exit(1, ARGS("render", scene, "--depth", "3", "3", "d.pfm"), "must differ");
    expect_exit(1, ARGS("render", scene, "-o", "a.ppm", "-o", "b.ppm"), "twice");
    expect_exit(1, ARGS("cast"), "no scene");
    expect_exit(1, ARGS("cast", scene, "--size", "3"), "unknown option");
    expect_exit(1, ARGS("info"), "no scene");
    expect_exit(1, ARGS("info", scene, scene), "unexpected argument");
}

static void test_no_arguments_is_a_usage_error(void **state)
{
    run_result r;
    const char *const none[] = {NULL};
    (void)state;
    assert_int_equal(run_args(&r, none), 1);
    assert_non_null(strstr(r.err, "usage: durer"));
    run_result_free(&r);
}

static void test_bad_scenes_exit_2(void **state)
{
    (void)state;
    expect_exit(2, ARGS("render", fixture(0, "no-such-scene.txt"), "-o", "/tmp/never.ppm"), "no-such-scene.txt");
    expect_exit(2, ARGS("info", fixture(0, "no-such-scene.txt")), "no-such-scene.txt");
    expect_exit(2, ARGS("cast", fixture(0, "no-such-scene.txt")), "no-such-scene.txt");
    /* a parse error names file:line: of the misspelt keyword (line 9) */
    expect_exit(2, ARGS("info", fixture(0, "broken.txt")), "broken.txt:9:");
    expect_exit(2, ARGS("render", fixture(0, "broken.txt"), "-o", "/tmp/never.ppm"), "broken.txt:9:");
}

static void unwritable_output_exits_3_and_leaves_nothing(void **state)
{
    char *dir = *state;
    const char *scene = fixture(0, "flat.txt");
    /* a folder that does not exist */
    expect_exit(3, ARGS("render", scene, "--size", "9", "-o", path_in(1, dir, "missing/out.ppm")), "out.ppm");
    assert_int_equal(count_entries(dir), 0);
    /* the name is taken by a folder: the rename fails after the whole
     * image was written to a temporary, which must be gone again */
    assert_int_equal(mkdir(path_in(1, dir, "taken.ppm"), 0755), 0);
    expect_exit(3, ARGS("render", scene, "--size", "9", "-o", path_in(2, dir, "taken.ppm")), "taken.ppm");
    assert_int_equal(count_entries(dir), 1);
    /* one bad output among good ones: none is written */
    expect_exit(3,
                ARGS("render", scene, "--size", "9", "-o", path_in(1, dir, "good.ppm"), "--normals",
                     path_in(2, dir, "missing/n.ppm")),
                "n.ppm");
    assert_int_equal(count_entries(dir), 1);
}

/* A format whose library was not found at build time is refused before
 * rendering, naming the Debian package to install. */
static void test_missing_formats_name_their_package(void **state)
{
    const char *scene = fixture(0, "flat.txt");
    (void)state;
#ifndef DURER_HAVE_PNG
    expect_exit(3, ARGS("render", scene, "-o", "/tmp/never.png"), "libpng-dev");
#endif
#ifndef DURER_HAVE_EXR
    expect_exit(3, ARGS("render", scene, "--aov", "/tmp/never.exr"), "libopenexr-dev");
#endif
    (void)scene;
}

static void test_help_lists_every_option(void **state)
{
    static const char *const options[] = {"-o",        "--output",  "--size",  "--spp",   "--jitter", "--seed",
                                          "--threads", "--shadows", "--quiet", "--accel", "--aov",    "--depth",
                                          "--normals", "--help",    "none",    "bvh",     "grid",     "auto",
                                          "R, G, B",   "Z",         "N.x",     "P.x",     "id",       "2^28",
                                          "65536",     "1..64",     "white",   "black",   "|n.x|",    "no gamma"};
    run_result r;
    size_t k;
    (void)state;
    assert_int_equal(run_args(&r, ARGS("render", "--help")), 0);
    for (k = 0; k < sizeof options / sizeof options[0]; k++) {
        if (!strstr(r.out, options[k])) print_error("render --help does not mention %s\n", options[k]);
        assert_non_null(strstr(r.out, options[k]));
    }
    run_result_free(&r);

    assert_int_equal(run_args(&r, ARGS("--help")), 0);
    assert_non_null(strstr(r.out, "render"));
    assert_non_null(strstr(r.out, "cast"));
    assert_non_null(strstr(r.out, "info"));
    assert_non_null(strstr(r.out, "--version"));
    assert_non_null(strstr(r.out, "exit status"));
    run_result_free(&r);

    assert_int_equal(run_args(&r, ARGS("cast", "--help")), 0);
    assert_non_null(strstr(r.out, "ox oy oz dx dy dz [tmin tmax]"));
    assert_non_null(strstr(r.out, "miss"));
    run_result_free(&r);

    assert_int_equal(run_args(&r, ARGS("info", "--help")), 0);
    assert_non_null(strstr(r.out, "--accel"));
    run_result_free(&r);
}

static void test_version_names_the_library_version(void **state)
{
    run_result r;
    (void)state;
    assert_int_equal(run_args(&r, ARGS("--version")), 0);
    assert_non_null(strstr(r.out, "durer " DURER_VERSION_STRING));
#ifdef DURER_HAVE_PNG
    assert_non_null(strstr(r.out, "png"));
#endif
#ifdef DURER_HAVE_EXR
    assert_non_null(strstr(r.out, "exr"));
#endif
    run_result_free(&r);
}

/* `durer info SCENE` into *r, which must exit 0 and print every line of
 * expected (n of them). */
static void run_info(run_result *r, const char *scene, const char *const *expected, size_t n)
{
    size_t k;
    assert_int_equal(run_args(r, ARGS("info", scene)), 0);
    for (k = 0; k < n; k++) {
        if (!strstr(r->out, expected[k])) print_error("info lacks \"%s\"; it printed:\n%s\n", expected[k], r->out);
        assert_non_null(strstr(r->out, expected[k]));
    }
}

/* scenes/mesh_instanced.txt places octahedron.obj (8 triangles, 6
 * vertices) by three TriangleMesh statements: one mesh, three objects; and
 * info.txt, whose one mesh is not shared, has no "meshes:" line. */
static void test_info_shows_shared_meshes(void **state)
{
    static const char *const expected[] = {
        "objects: 3 (3 mesh of 24 triangles)\nmeshes: 1 distinct of 8 triangles, 1 of them drawn by 3 objects\n",
        "  0: mesh 8 triangles 6 vertices accel none mesh shared by 3 objects material 0",
        "  1: mesh 8 triangles 6 vertices accel none shares the mesh of object 0 material 1",
        "  2: mesh 8 triangles 6 vertices accel none shares the mesh of object 0 material 2"};
    run_result r;
    (void)state;
    run_info(&r, fixture(0, "../../scenes/mesh_instanced.txt"), expected, sizeof expected / sizeof expected[0]);
    run_result_free(&r);
    assert_int_equal(run_args(&r, ARGS("info", fixture(0, "info.txt"))), 0);
    assert_null(strstr(r.out, "meshes:"));
    assert_null(strstr(r.out, "share"));
    run_result_free(&r);
}

/* The fixture info.txt: counts, bounds and numbering worked out by hand. */
static void test_info_counts_and_numbers_objects(void **state)
{
    static const char *const expected[] = {
        "objects: 6 (3 sphere, 1 plane, 1 triangle, 1 mesh of 2 triangles)",
        /* planes left out: triangle x -2, spheres y -1 and 3.5, the
         * translated sphere x 11, the square z -4, spheres z 1 */
        "bounds: (-2, -1, -4) to (11, 3.5, 1)",
        "camera: perspective position (0, 0, 10) direction (0, 0, -1) up (0, 1, 0) fov 30", "materials: 2", "lights: 2",
        "  0: directional direction (0, 0, -1) color (0.5, 0.5, 0.5)",
        "  1: point position (0, 5, 5) color (1, 1, 1) attenuation 1 0 0.5",
        "  0: sphere center (0, 0, 0) radius 1 material 0", "  1: sphere center (0, 3, 0) radius 0.5 material 0",
        "  2: triangle v0 (-2, 0, 0) v1 (2, 0, 0) v2 (0, 2, 0) material 1",
        "  3: plane normal (0, 1, 0) offset -10 material 1", "  4: sphere center (0, 0, 0) radius 1 material 1",
        "  5: mesh 2 triangles 4 vertices accel ", "memory: "};
    run_result r;
    (void)state;
    run_info(&r, fixture(0, "info.txt"), expected, sizeof expected / sizeof expected[0]);
    assert_true(atol(strstr(r.out, "memory: ") + 8) > 0);
    run_result_free(&r);
}

/* --accel reaches the scene before commit: info reports what was built. */
static void test_accel_option_chooses_the_structure(void **state)
{
    static const char *const kinds[] = {"none", "bvh", "grid"};
    char expected[64];
    run_result r;
    size_t k;
    (void)state;
    for (k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
        assert_int_equal(run_args(&r, ARGS("info", fixture(0, "info.txt"), "--accel", kinds[k])), 0);
        snprintf(expected, sizeof expected, "accel: %s (the root group's)", kinds[k]);
        if (!strstr(r.out, expected)) print_error("no \"%s\" in:\n%s\n", expected, r.out);
        assert_non_null(strstr(r.out, expected));
        run_result_free(&r);
    }
}

/* With the delay set to 0, a bar would appear at once: it must not when
 * stderr is a pipe, nor with --quiet on a terminal; it must on a terminal. */
static int stderr_shows_bar(char *dir, int tty, int quiet)
{
    static const char *const env[] = {"DURER_PROGRESS_DELAY=0", NULL};
    const char *args[] = {"render", NULL, "--size", "64", "--threads", "1", "-o", NULL, NULL, NULL};
    run_spec spec;
    run_result r;
    int shown;
    args[1] = fixture(0, "flat.txt");
    args[7] = path_in(1, dir, "p.ppm");
    if (quiet) args[8] = "--quiet";
    memset(&spec, 0, sizeof spec);
    spec.args = args;
    spec.env = env;
    spec.stderr_tty = tty;
    run_durer(&spec, &r);
    assert_int_equal(r.exit_code, 0);
    shown = strstr(r.err, "%") != NULL; /* the bar's percentage */
    run_result_free(&r);
    return shown;
}

static void progress_bar_only_on_a_terminal(void **state)
{
    assert_false(stderr_shows_bar(*state, 0, 0));
    assert_false(stderr_shows_bar(*state, 1, 1));
    assert_true(stderr_shows_bar(*state, 1, 0)); /* the control: the check can see a bar */
}

static void warnings_are_prefixed(void **state)
{
    /* Reflection is parsed, then ignored with a warning that names the line. */
    static const char scene[] = "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 4 }\n"
                                "Materials { numMaterials 1\n"
                                "PhongMaterial { diffuseColor 1 1 1 reflectiveColor 0.5 0.5 0.5 } }\n"
                                "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n";
    char *dir = *state;
    const char *path = path_in(0, dir, "warn.txt");
    FILE *f = fopen(path, "w");
    run_result r;
    assert_non_null(f);
    fputs(scene, f);
    fclose(f);
    assert_int_equal(run_args(&r, ARGS("info", path)), 0);
    assert_non_null(strstr(r.err, "warning: "));
    assert_non_null(strstr(r.err, "warn.txt:3:"));
    run_result_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_usage_errors_exit_1),
        cmocka_unit_test(test_no_arguments_is_a_usage_error),
        cmocka_unit_test(test_bad_scenes_exit_2),
        WITH_FOLDER(unwritable_output_exits_3_and_leaves_nothing),
        cmocka_unit_test(test_missing_formats_name_their_package),
        cmocka_unit_test(test_help_lists_every_option),
        cmocka_unit_test(test_version_names_the_library_version),
        cmocka_unit_test(test_info_counts_and_numbers_objects),
        cmocka_unit_test(test_info_shows_shared_meshes),
        cmocka_unit_test(test_accel_option_chooses_the_structure),
        WITH_FOLDER(progress_bar_only_on_a_terminal),
        WITH_FOLDER(warnings_are_prefixed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
