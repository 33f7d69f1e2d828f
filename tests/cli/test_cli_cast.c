/* test_cli_cast.c -- `durer cast`: hand-computed hits, exact round trips
 * against durer_cast in-process, streaming through pipes, input errors. */
#include "spawn.h"
#include "testutil.h"

#include <stdlib.h>

#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})

typedef struct answer {
    int hit;
    double t, nx, ny, nz;
    unsigned long object;
} answer;

/* Parse one output line strictly: "miss" or "t object nx ny nz". */
static answer parse_answer(const char *line)
{
    answer a;
    char *end;
    memset(&a, 0, sizeof a);
    if (strcmp(line, "miss") == 0) return a;
    a.hit = 1;
    a.t = strtod(line, &end);
    assert_true(end != line && *end == ' ');
    a.object = strtoul(end, &end, 10);
    a.nx = strtod(end, &end);
    a.ny = strtod(end, &end);
    a.nz = strtod(end, &end);
    assert_true(*end == '\0');
    return a;
}

/* The lines of text, as answers; returns how many. */
static int parse_answers(char *text, answer *out, int max)
{
    int n = 0;
    char *line = strtok(text, "\n");
    while (line && n < max) {
        out[n++] = parse_answer(line);
        line = strtok(NULL, "\n");
    }
    return n;
}

static int cast_text_with(const char *accel, const char *input, char **out, char **err)
{
    run_spec spec;
    run_result r;
    memset(&spec, 0, sizeof spec);
    spec.args = ARGS("cast", fixture(0, "cast.txt"), "--accel", accel);
    spec.input = input;
    run_durer(&spec, &r);
    *out = r.out;
    *err = r.err;
    return r.exit_code;
}

static int cast_text(const char *input, char **out, char **err) { return cast_text_with("auto", input, out, err); }

/* cast.txt: ellipsoid (semi-axes 2,1,1 at (1,2,3)) = 0, triangle = 1, plane y = -5 = 2. */
static void test_hand_computed_hits(void **state)
{
    static const char input[] = "# comments and blank lines are skipped\n"
                                "\n"
                                "2 2 13 0 0 -1\n" /* ellipsoid, off-axis: anisotropic normal */
                                "-10 2 3 2 0 0\n" /* ellipsoid along x with |d| = 2: t = 9 / 2 */
                                "   \t\n"
                                "10.5 0.5 5 0 0 -1\r\n" /* triangle, CRLF line */
                                "0 0 0 0 -1 0\n"        /* plane below */
                                "100 0 100 0 1 0\n"     /* nothing above */
                                "2 2 13 0 0 -1 0 5\n";  /* the first ray with tmax 5 < t: miss */
    char *out, *err;
    answer a[8];
    double z = sqrt(0.75), len = sqrt(0.25 * 0.25 + 0.75);
    (void)state;
    assert_int_equal(cast_text(input, &out, &err), 0);
    assert_int_equal(parse_answers(out, a, 8), 6);
    /* In object space the ray is x = 0.5, y = 0 down z: z = sqrt(0.75);
     * the normal is M^-T (0.5, 0, z) ~ (0.25, 0, z). */
    assert_true(a[0].hit);
    assert_int_equal(a[0].object, 0);
    assert_close(a[0].t, 10 - z, 1e-14, 1e-14);
    assert_close(a[0].nx, 0.25 / len, 1e-14, 1e-14);
    assert_close(a[0].ny, 0, 0, 1e-14);
    assert_close(a[0].nz, z / len, 1e-14, 1e-14);
    assert_true(a[1].hit);
    assert_int_equal(a[1].object, 0);
    assert_close(a[1].t, 4.5, 1e-14, 0);
    assert_close(a[1].nx, -1, 1e-14, 0);
    assert_close(a[1].ny, 0, 0, 1e-14);
    assert_close(a[1].nz, 0, 0, 1e-14);
    assert_true(a[2].hit);
    assert_int_equal(a[2].object, 1);
    assert_close(a[2].t, 5, 1e-14, 0);
    assert_close(a[2].nz, 1, 1e-14, 0);
    assert_true(a[3].hit);
    assert_int_equal(a[3].object, 2);
    assert_close(a[3].t, 5, 1e-14, 0);
    assert_close(a[3].ny, 1, 1e-14, 0);
    assert_false(a[4].hit);
    assert_false(a[5].hit);
    free(out);
    free(err);
}

enum { RAYS = 300 };

/* Run the rays through `durer cast --accel NAME` and through durer_cast on
 * the same scene built with the same option; returns the number of hits. */
static int compare_with_in_process(const char *name, int accel, const durer_ray *rays, const char *input)
{
    durer_scene *scene = durer_scene_create();
    answer *a = malloc(RAYS * sizeof *a);
    char *out, *err;
    int k, hits = 0;
    assert_int_equal(durer_scene_load(scene, fixture(0, "cast.txt")), DURER_OK);
    assert_int_equal(durer_scene_set_option(scene, DURER_OPTION_ACCEL, accel), DURER_OK);
    assert_int_equal(durer_scene_commit(scene), DURER_OK);
    assert_int_equal(cast_text_with(name, input, &out, &err), 0);
    assert_int_equal(parse_answers(out, a, RAYS), RAYS);
    for (k = 0; k < RAYS; k++) {
        durer_hit hit;
        int rc = durer_cast(scene, &rays[k], &hit);
        assert_int_equal(a[k].hit, rc == DURER_HIT);
        if (rc != DURER_HIT) continue;
        hits++;
        assert_true(a[k].t == hit.t);
        assert_true(a[k].nx == hit.normal.x && a[k].ny == hit.normal.y && a[k].nz == hit.normal.z);
        assert_int_equal(a[k].object, hit.object_id);
    }
    free(a);
    free(out);
    free(err);
    durer_scene_free(scene);
    return hits;
}

/* Pseudo-random rays aimed at the scene, printed with %.17g: parsing the
 * output gives back exactly the doubles durer_cast returns in-process,
 * whichever acceleration structure is asked for. */
static void test_output_round_trips_exactly(void **state)
{
    durer_ray rays[RAYS];
    char *input = malloc(RAYS * 256);
    size_t used = 0;
    uint32_t seed = 12345;
    int k, hits;
    (void)state;
    for (k = 0; k < RAYS; k++) {
        double v[6];
        int c;
        for (c = 0; c < 6; c++) {
            seed = seed * 1664525u + 1013904223u;
            v[c] = (double)(seed >> 8) / 16777216.0 * 2 - 1; /* [-1, 1) */
        }
        rays[k].origin = tv3(1 + 6 * v[0], 2 + 6 * v[1], 15);
        rays[k].direction = tv3(0.3 * v[3], 0.3 * v[4], -1 + 0.1 * v[5]);
        rays[k].tmin = 0;
        rays[k].tmax = INFINITY;
        used +=
            (size_t)sprintf(input + used, "%.17g %.17g %.17g %.17g %.17g %.17g\n", rays[k].origin.x, rays[k].origin.y,
                            rays[k].origin.z, rays[k].direction.x, rays[k].direction.y, rays[k].direction.z);
    }
    hits = compare_with_in_process("auto", DURER_ACCEL_AUTO, rays, input);
    assert_true(hits > RAYS / 10 && hits < RAYS); /* the sample has both */
    assert_int_equal(compare_with_in_process("none", DURER_ACCEL_NONE, rays, input), hits);
    assert_int_equal(compare_with_in_process("bvh", DURER_ACCEL_BVH, rays, input), hits);
    assert_int_equal(compare_with_in_process("grid", DURER_ACCEL_GRID, rays, input), hits);
    free(input);
}

/* One ray in, one answer out, before the next ray is written. */
static void test_streams_through_pipes(void **state)
{
    coprocess c;
    char line[256];
    answer a;
    (void)state;
    coprocess_start(&c, ARGS("cast", fixture(0, "cast.txt")));
    coprocess_write(&c, "0 0 0 0 -1 0\n");
    assert_int_equal(coprocess_read_line(&c, line, sizeof line, 10000), 0);
    a = parse_answer(line);
    assert_true(a.hit);
    assert_close(a.t, 5, 1e-14, 0);
    coprocess_write(&c, "# a comment\n100 0 100 0 1 0\n");
    assert_int_equal(coprocess_read_line(&c, line, sizeof line, 10000), 0);
    assert_string_equal(line, "miss");
    assert_int_equal(coprocess_finish(&c), 0);
}

static void expect_input_error(const char *input, const char *message, int answers_before)
{
    char *out, *err;
    answer a[8];
    int code = cast_text(input, &out, &err);
    if (code != 2 || !strstr(err, message)) print_error("exit %d, stderr: %s\n", code, err);
    assert_int_equal(code, 2);
    assert_non_null(strstr(err, message));
    assert_int_equal(parse_answers(out, a, 8), answers_before);
    free(out);
    free(err);
}

static void test_malformed_lines_exit_2_with_line_number(void **state)
{
    (void)state;
    expect_input_error("0 0 0 0 -1 0\n\n1 2 3\n", "<stdin>:3: expected 6 or 8 numbers", 1);
    expect_input_error("0 0 0 0 -1 0 0\n", "<stdin>:1: expected 6 or 8 numbers", 0);
    expect_input_error("0 0 0 0 -1 0 0 1 2\n", "<stdin>:1:", 0);
    expect_input_error("# x\n0 0 zero 0 -1 0\n", "<stdin>:2:5: not a number: 'zero'", 0);
    expect_input_error("0 0 0 0 -1 0,\n", "<stdin>:1:", 0);
    expect_input_error("0 0 0 0 -1 nan\n", "<stdin>:1:", 0);
    expect_input_error("0 0 0 0 -1 0\n0 0 0 0 0 0\n", "<stdin>:2: bad ray", 1);
    expect_input_error("0 0 0 0 -1 0 2 1\n", "<stdin>:1: bad ray", 0);
}

static void test_infinite_bounds_are_accepted(void **state)
{
    char *out, *err;
    answer a[2];
    (void)state;
    /* from inside the plane's lower side, tmin = -inf: the plane is hit
     * at t = 5 along -y, and along +y with tmin -inf at t = -5 */
    assert_int_equal(cast_text("0 0 0 0 -1 0 -inf inf\n0 0 0 0 1 0 -inf 0\n", &out, &err), 0);
    assert_int_equal(parse_answers(out, a, 2), 2);
    assert_true(a[0].hit && a[1].hit);
    assert_close(a[0].t, 5, 1e-14, 0);
    assert_close(a[1].t, -5, 1e-14, 0);
    free(out);
    free(err);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hand_computed_hits),
        cmocka_unit_test(test_output_round_trips_exactly),
        cmocka_unit_test(test_streams_through_pipes),
        cmocka_unit_test(test_malformed_lines_exit_2_with_line_number),
        cmocka_unit_test(test_infinite_bounds_are_accepted),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
