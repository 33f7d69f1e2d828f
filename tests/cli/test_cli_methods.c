/* test_cli_methods.c -- `--method KEY=VALUE` on render, cast and info: every
 * key and value of the library's option registry is accepted, reaches the
 * scene before commit (cast's answers equal durer_cast on a scene built with
 * the same option, and some values change them), is listed by --help and
 * printed by info; wrong keys, values and forms are usage errors that list
 * what is valid.  Every loop runs over the registry, so a value added there
 * is tested here with no change. */
#include "spawn.h"
#include "testutil.h"

#include <stdlib.h>

#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})

static const char *const commands[] = {"render", "cast", "info"};
#define COMMAND_COUNT (sizeof commands / sizeof commands[0])

/* "KEY=VALUE" in a static buffer. */
static const char *method_arg(int option, int value)
{
    static char arg[128];
    snprintf(arg, sizeof arg, "%s=%s", durer_option_name((durer_option)option),
             durer_option_value_name((durer_option)option, value));
    return arg;
}

/* Rays onto cast.txt's ellipsoid (even k) and triangle (odd k), some past
 * their edges, as text and as rays. */
enum { RAYS = 64 };
static void make_rays(durer_ray *rays, char *input)
{
    size_t used = 0;
    int k;
    for (k = 0; k < RAYS; k++) {
        double a = k * 2.39996322972865, r = 1.1 * sqrt((k + 0.5) / RAYS);
        double x = k % 2 ? 10 + 2 * r * fabs(cos(a)) : 1 + 2 * r * cos(a);
        double y = k % 2 ? 2 * r * fabs(sin(a)) : 2 + r * sin(a);
        rays[k].origin = tv3(x, y, 15 + 0.1 * k);
        rays[k].direction = tv3(0.013 * (k % 5) - 0.02, 0.011 * (k % 7) - 0.03, -1);
        rays[k].tmin = 0;
        rays[k].tmax = INFINITY;
        used += (size_t)sprintf(input + used, "%.17g %.17g %.17g %.17g %.17g %.17g\n", rays[k].origin.x,
                                rays[k].origin.y, rays[k].origin.z, rays[k].direction.x, rays[k].direction.y,
                                rays[k].direction.z);
    }
}

/* The answers durer_cast gives on cast.txt committed with option = value,
 * printed as `durer cast` documents them. */
static char *in_process_answers(int option, int value, const durer_ray *rays)
{
    durer_scene *scene = durer_scene_create();
    char *text = malloc(RAYS * 128), *p = text;
    int k;
    assert_int_equal(durer_scene_load(scene, fixture(0, "cast.txt")), DURER_OK);
    assert_int_equal(durer_scene_set_option(scene, (durer_option)option, value), DURER_OK);
    assert_int_equal(durer_scene_commit(scene), DURER_OK);
    for (k = 0; k < RAYS; k++) {
        durer_hit hit;
        if (durer_cast(scene, &rays[k], &hit) == DURER_HIT)
            p += sprintf(p, "%.17g %lu %.17g %.17g %.17g\n", hit.t, (unsigned long)hit.object_id, hit.normal.x,
                         hit.normal.y, hit.normal.z);
        else p += sprintf(p, "miss\n");
    }
    durer_scene_free(scene);
    return text;
}

/* cast --method K=V answers as durer_cast does under K=V, for every K and
 * V; and at least one value changes some answer, so the check can see an
 * option that never reaches the scene. */
static void test_cast_method_reaches_the_scene(void **state)
{
    durer_ray rays[RAYS];
    char input[RAYS * 128];
    char *defaults;
    int option, value, differs = 0;
    (void)state;
    make_rays(rays, input);
    defaults = in_process_answers(DURER_OPTION_ACCEL, 0, rays);
    for (option = 1; option < DURER_OPTION_COUNT; option++)
        for (value = 0; durer_option_value_name((durer_option)option, value); value++) {
            run_spec spec;
            run_result r;
            char *expected = in_process_answers(option, value, rays);
            memset(&spec, 0, sizeof spec);
            spec.args = ARGS("cast", fixture(0, "cast.txt"), "--method", method_arg(option, value));
            spec.input = input;
            run_durer(&spec, &r);
            if (r.exit_code != 0 || strcmp(r.out, expected) != 0)
                print_error("cast --method %s:\n%s\nexpected:\n%s\n", method_arg(option, value), r.out, expected);
            assert_int_equal(r.exit_code, 0);
            assert_string_equal(r.out, expected);
            differs += strcmp(expected, defaults) != 0;
            free(expected);
            run_result_free(&r);
        }
    assert_true(differs > 0);
    free(defaults);
}

/* info prints the methods in force: the default of each, and what --method
 * (or --accel, the same option) set; the last one given wins. */
static void test_info_prints_the_methods_in_force(void **state)
{
    char expected[512];
    run_result r;
    int option, value;
    size_t used = 0;
    (void)state;
    used += (size_t)snprintf(expected, sizeof expected, "methods:");
    for (option = 1; option < DURER_OPTION_COUNT; option++)
        used += (size_t)snprintf(expected + used, sizeof expected - used, " %s", method_arg(option, 0));
    assert_int_equal(run_args(&r, ARGS("info", fixture(0, "info.txt"))), 0);
    if (!strstr(r.out, expected)) print_error("no \"%s\" in:\n%s\n", expected, r.out);
    assert_non_null(strstr(r.out, expected));
    run_result_free(&r);
    for (option = 1; option < DURER_OPTION_COUNT; option++)
        for (value = 0; durer_option_value_name((durer_option)option, value); value++) {
            char arg[160], other[128];
            snprintf(arg, sizeof arg, " %s", method_arg(option, value));
            /* a different value first: the later one must win */
            snprintf(other, sizeof other, "%s", method_arg(option, value == 0));
            assert_int_equal(run_args(&r, ARGS("info", fixture(0, "info.txt"), "--method", other, "--method", arg + 1)),
                             0);
            if (!strstr(r.out, arg)) print_error("no \"%s\" in:\n%s\n", arg, r.out);
            assert_non_null(strstr(r.out, arg));
            run_result_free(&r);
        }
    assert_int_equal(run_args(&r, ARGS("info", fixture(0, "info.txt"), "--method", "accel=bvh", "--accel", "grid")), 0);
    assert_non_null(strstr(r.out, " accel=grid "));
    assert_non_null(strstr(r.out, "accel: grid (the root group's)"));
    run_result_free(&r);
}

/* Under transform=world, info counts the world-space copies: the scene
 * places octahedron.obj (8 faces) under three Transforms, so 3 copies of
 * 8 triangles; the default keeps them in object space and prints no copy. */
static void test_info_counts_world_copies(void **state)
{
    run_result r;
    (void)state;
    assert_int_equal(run_args(&r, ARGS("info", DURER_SOURCE_DIR "/scenes/mesh_instanced.txt", "--method",
                                       "transform=world")),
                     0);
    if (!strstr(r.out, "world-space copies: 3 primitives (24 triangles)")) print_error("%s\n", r.out);
    assert_non_null(strstr(r.out, "world-space copies: 3 primitives (24 triangles)"));
    assert_non_null(strstr(r.out, "instances kept in object space: 0"));
    run_result_free(&r);
    assert_int_equal(run_args(&r, ARGS("info", DURER_SOURCE_DIR "/scenes/mesh_instanced.txt")), 0);
    assert_null(strstr(r.out, "world-space copies"));
    run_result_free(&r);
}

/* render takes the option too: the image under a method that changes no
 * pixel of this scene is the default's, byte for byte; a wrong one stops
 * before anything is written. */
static void test_render_takes_methods(void **state)
{
    char *dir = *state;
    run_result a, b;
    FILE *fa, *fb;
    int ca, cb, same = 1;
    assert_int_equal(
        run_args(&a, ARGS("render", fixture(0, "flat.txt"), "--size", "16", "--quiet", "-o", path_in(0, dir, "a.ppm"))),
        0);
    assert_int_equal(run_args(&b, ARGS("render", fixture(0, "flat.txt"), "--size", "16", "--quiet", "--method",
                                       "accel=grid", "--method", "precision=double", "-o", path_in(1, dir, "b.ppm"))),
                     0);
    fa = fopen(path_in(0, dir, "a.ppm"), "rb");
    fb = fopen(path_in(1, dir, "b.ppm"), "rb");
    assert_non_null(fa);
    assert_non_null(fb);
    do {
        ca = fgetc(fa);
        cb = fgetc(fb);
        same &= ca == cb;
    } while (ca != EOF && cb != EOF);
    assert_true(same);
    fclose(fa);
    fclose(fb);
    run_result_free(&a);
    run_result_free(&b);
    expect_exit(1, ARGS("render", fixture(0, "flat.txt"), "--method", "precision=half", "-o", path_in(2, dir, "c.ppm")),
                "precision");
    assert_int_equal(count_entries(dir), 2);
}

/* Wrong forms, keys and values: exit 1, and the message lists what is valid. */
static void test_bad_methods_are_usage_errors(void **state)
{
    size_t c;
    int option, value;
    (void)state;
    for (c = 0; c < COMMAND_COUNT; c++) {
        const char *scene = fixture(0, "cast.txt");
        for (option = 1; option < DURER_OPTION_COUNT; option++) {
            const char *key = durer_option_name((durer_option)option);
            char arg[128];
            expect_exit(1, ARGS(commands[c], scene, "--method", "colour=red"), key);
            expect_exit(1, ARGS(commands[c], scene, "--method", "colour"), key);
            snprintf(arg, sizeof arg, "%s=no-such-value", key);
            for (value = 0; durer_option_value_name((durer_option)option, value); value++)
                expect_exit(1, ARGS(commands[c], scene, "--method", arg),
                            durer_option_value_name((durer_option)option, value));
            snprintf(arg, sizeof arg, "%s=", key);
            expect_exit(1, ARGS(commands[c], scene, "--method", arg), "is not a value of");
        }
        expect_exit(1, ARGS(commands[c], scene, "--method", "=float"), "is not KEY=VALUE");
        expect_exit(1, ARGS(commands[c], scene, "--method"), "needs a value");
        expect_exit(1, ARGS(commands[c], scene, "--method", "colour=red"), "unknown key 'colour'");
    }
}

/* --help lists every key with every value, as KEY=V1|V2|... lines. */
static void test_help_lists_every_method(void **state)
{
    size_t c;
    int option, value;
    (void)state;
    for (c = 0; c < COMMAND_COUNT; c++) {
        run_result r;
        assert_int_equal(run_args(&r, ARGS(commands[c], "--help")), 0);
        assert_non_null(strstr(r.out, "--method KEY=VALUE"));
        for (option = 1; option < DURER_OPTION_COUNT; option++) {
            char key[64];
            const char *at;
            snprintf(key, sizeof key, " %s=%s", durer_option_name((durer_option)option),
                     durer_option_value_name((durer_option)option, 0));
            at = strstr(r.out, key);
            if (!at) print_error("durer %s --help has no \"%s\":\n%s\n", commands[c], key, r.out);
            assert_non_null(at);
            for (value = 1; durer_option_value_name((durer_option)option, value); value++) {
                const char *name = durer_option_value_name((durer_option)option, value);
                const char *next = strstr(at, name);
                /* in order, and before the next key's line */
                assert_non_null(next);
                if (option + 1 < DURER_OPTION_COUNT) {
                    char next_key[64];
                    snprintf(next_key, sizeof next_key, " %s=", durer_option_name((durer_option)(option + 1)));
                    assert_true(next < strstr(at, next_key));
                }
                at = next;
            }
        }
        run_result_free(&r);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cast_method_reaches_the_scene),
        cmocka_unit_test(test_info_prints_the_methods_in_force), cmocka_unit_test(test_info_counts_world_copies),
        WITH_FOLDER(test_render_takes_methods),
        cmocka_unit_test(test_bad_methods_are_usage_errors),
        cmocka_unit_test(test_help_lists_every_method),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
