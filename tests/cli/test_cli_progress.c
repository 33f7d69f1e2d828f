/* test_cli_progress.c -- the progress bar's line, from progress_format
 * directly (no terminal needed), and the bar as `durer render` draws it on
 * a pseudo-terminal. */
#include "spawn.h"
#include "testutil.h"

#include <stdlib.h>

/* The code under test, from the CLI's own objects (mk/cli.mk links them
 * into the tests). */
#include "progress.h"

#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})

static const char *line_of(double fraction, double elapsed, double pixels, int width)
{
    static char buf[256]; /* one test at a time, one line at a time */
    size_t n = progress_format(buf, sizeof buf, fraction, elapsed, pixels, width);
    assert_int_equal(n, strlen(buf));
    return buf;
}

/* `cells` cells of which `filled` are '#', then "] ". */
static const char *bar_of(int cells, int filled)
{
    static char bar[64];
    int k;
    bar[0] = '[';
    for (k = 0; k < cells; k++) bar[1 + k] = k < filled ? '#' : '.';
    memcpy(bar + 1 + cells, "] ", 3);
    return bar;
}

static void expect_line(const char *got, const char *bar, const char *text)
{
    char want[256];
    snprintf(want, sizeof want, "%s%s", bar, text);
    if (strcmp(got, want) != 0) print_error("got  \"%s\"\nwant \"%s\"\n", got, want);
    assert_string_equal(got, want);
}

/* The brief's example: a wide terminal gives the bar its 40 cells. */
static void test_the_whole_line(void **state)
{
    (void)state;
    /* 47% of 640x400 pixels in 0.1 s: 1.2032 Mpixel/s; 3.5 s elapsed shows
     * 0:03, 3.5 * 0.53 / 0.47 = 3.95 s left shows 0:04 */
    expect_line(line_of(0.47, 0.1, 640 * 400, 200), bar_of(40, 18), " 47%  0:00 elapsed, 0:01 left, 1.2 Mpixel/s");
    expect_line(line_of(0.47, 3.5, 0, 200), bar_of(40, 18), " 47%  0:03 elapsed, 0:04 left");
    expect_line(line_of(1, 7.2, 0, 200), bar_of(40, 40), "100%  0:07 elapsed, 0:00 left");
    expect_line(line_of(0.29, 1, 0, 200), bar_of(40, 11), " 29%  0:01 elapsed, 0:03 left"); /* 0.29*100 < 29 */
}

static void test_nothing_done_has_no_time_left(void **state)
{
    (void)state;
    expect_line(line_of(0, 2, 1000, 200), bar_of(40, 0), "  0%  0:02 elapsed, --:-- left, 0 pixel/s");
    expect_line(line_of(0, 0, 1000, 200), bar_of(40, 0), "  0%  0:00 elapsed, --:-- left");
    /* out-of-range input is clamped, NaN counts as nothing done */
    expect_line(line_of(-0.5, 2, 0, 200), bar_of(40, 0), "  0%  0:02 elapsed, --:-- left");
    expect_line(line_of(NAN, NAN, 0, 200), bar_of(40, 0), "  0%  0:00 elapsed, --:-- left");
    expect_line(line_of(1.5, 2, 0, 200), bar_of(40, 40), "100%  0:02 elapsed, 0:00 left");
    expect_line(line_of(1.5, 2, 1000, 200), bar_of(40, 40), "100%  0:02 elapsed, 0:00 left, 500 pixel/s");
    expect_line(line_of(-0.5, 2, 1000, 200), bar_of(40, 0), "  0%  0:02 elapsed, --:-- left, 0 pixel/s");
    /* a time left past 100 hours means nothing */
    expect_line(line_of(1e-9, 1, 0, 200), bar_of(40, 0), "  0%  0:01 elapsed, --:-- left");
}

/* m:ss under an hour, h:mm:ss from it; elapsed rounds down, left up. */
static void test_times_are_clock_readings(void **state)
{
    (void)state;
    expect_line(line_of(0.5, 59.99, 0, 200), bar_of(40, 20), " 50%  0:59 elapsed, 1:00 left");
    expect_line(line_of(0.5, 3599.5, 0, 200), bar_of(40, 20), " 50%  59:59 elapsed, 1:00:00 left");
    expect_line(line_of(0.75, 3725, 0, 200), bar_of(40, 30), " 75%  1:02:05 elapsed, 20:42 left");
    expect_line(line_of(0.1, 36000, 0, 200), bar_of(40, 4), " 10%  10:00:00 elapsed, 90:00:00 left");
    expect_line(line_of(0.999, 10, 0, 200), bar_of(40, 39), " 99%  0:10 elapsed, 0:01 left"); /* not 0:00 */
}

static const char *rate_of(double pixels_per_second)
{
    const char *line = line_of(0.5, 2, 4 * pixels_per_second, 200), *rate = strstr(line, "left, ");
    assert_non_null(rate);
    return rate + 6;
}

static void test_rates_have_a_unit(void **state)
{
    (void)state;
    assert_string_equal(rate_of(1), "1 pixel/s");
    assert_string_equal(rate_of(999.4), "999 pixel/s");
    assert_string_equal(rate_of(999.6), "1.0 kpixel/s"); /* not "1000 pixel/s" */
    assert_string_equal(rate_of(12345), "12.3 kpixel/s");
    assert_string_equal(rate_of(999949), "999.9 kpixel/s");
    assert_string_equal(rate_of(999960), "1.0 Mpixel/s");
    assert_string_equal(rate_of(1.2e6), "1.2 Mpixel/s");
    assert_string_equal(rate_of(3.46e9), "3.5 Gpixel/s");
    /* rate = done pixels / elapsed: half of 4000 pixels in 2 s */
    assert_string_equal(strstr(line_of(0.5, 2, 4000, 200), "left, ") + 6, "1.0 kpixel/s");
}

/* The line fits the terminal (one column spare) at every width, the bar
 * shrinking first; an 80-column terminal keeps a bar even for the
 * longest text. */
static void test_the_line_fits_the_terminal(void **state)
{
    const char *longest = " 50%  99:59:59 elapsed, 99:59:59 left, 999.9 Gpixel/s";
    const double pixels = 999.9e9 * 359999 / 0.5;
    char buf[256];
    int width;
    (void)state;
    for (width = 0; width <= 120; width++) {
        size_t n = progress_format(buf, sizeof buf, 0.5, 359999, pixels, width);
        assert_true(n + 1 <= (size_t)(width > 1 ? width : 1));
    }
    expect_line(line_of(0.5, 359999, pixels, 80), bar_of(80 - 1 - 3 - (int)strlen(longest), 11), longest);
    assert_true(80 - 1 - 3 - (int)strlen(longest) >= 10);
    /* narrow: a shorter bar; narrower still: no bar, and the text cut */
    expect_line(line_of(0.5, 3, 0, 45), bar_of(45 - 1 - 3 - 29, 6), " 50%  0:03 elapsed, 0:03 left");
    assert_string_equal(line_of(0.5, 3, 0, 40), " 50%  0:03 elapsed, 0:03 left");
    assert_string_equal(line_of(0.5, 3, 0, 20), " 50%  0:03 elapsed,"); /* 19 characters */
}

static void test_small_buffers_are_cut_safely(void **state)
{
    char buf[8];
    (void)state;
    memset(buf, 'x', sizeof buf);
    assert_int_equal(progress_format(buf, sizeof buf, 0.5, 3, 0, 200), 7);
    assert_string_equal(buf, "[######");
    assert_int_equal(progress_format(buf, 1, 0.5, 3, 0, 200), 0);
    assert_string_equal(buf, "");
    assert_int_equal(progress_format(NULL, 0, 0.5, 3, 0, 200), 0);
}

/* The bar as drawn: only the pieces progress_format is tested for above,
 * in order, and erased before the command's last message. */
static void render_draws_the_bar_on_a_terminal(void **state)
{
    static const char *const env[] = {"DURER_PROGRESS_DELAY=0", NULL};
    char *dir = *state;
    const char *bar, *erased, *wrote;
    run_spec spec;
    run_result r;
    memset(&spec, 0, sizeof spec);
    spec.args =
        ARGS("render", fixture(0, "flat.txt"), "--size", "300", "--threads", "1", "-o", path_in(1, dir, "p.ppm"));
    spec.env = env;
    spec.stderr_tty = 1;
    run_durer(&spec, &r);
    assert_int_equal(r.exit_code, 0);
    bar = strstr(r.err, "\r[");
    if (!bar) print_error("no bar in:\n%s\n", r.err);
    assert_non_null(bar);
    assert_non_null(strstr(bar, "% "));
    assert_non_null(strstr(bar, " elapsed, "));
    assert_non_null(strstr(bar, " left"));
    erased = strstr(bar, "\r\033[K");
    wrote = strstr(r.err, "durer: wrote");
    assert_non_null(erased);
    assert_non_null(wrote);
    assert_true(erased < wrote);
    run_result_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_whole_line),
        cmocka_unit_test(test_nothing_done_has_no_time_left),
        cmocka_unit_test(test_times_are_clock_readings),
        cmocka_unit_test(test_rates_have_a_unit),
        cmocka_unit_test(test_the_line_fits_the_terminal),
        cmocka_unit_test(test_small_buffers_are_cut_safely),
        WITH_FOLDER(render_draws_the_bar_on_a_terminal),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
