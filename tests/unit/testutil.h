/* testutil.h -- shared helpers for the cmocka unit tests. */
#ifndef DURER_TESTUTIL_H
#define DURER_TESTUTIL_H

#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "durer.h"

/* |a - b| <= rel * max(|a|, |b|) + abs: cmocka's own float check casts to
 * float with an absolute epsilon, too coarse for double kernels. */
#define assert_close(a, b, rel, abs_tol) assert_close_at((a), (b), (rel), (abs_tol), #a, __FILE__, __LINE__)
static inline void assert_close_at(double a, double b, double rel, double abs_tol, const char *what, const char *file,
                                   int line)
{
    double m = fabs(a) > fabs(b) ? fabs(a) : fabs(b);
    if (!(fabs(a - b) <= rel * m + abs_tol) && !(a == b)) {
        print_error("%s = %.17g, expected %.17g (rel %g, abs %g)\n", what, a, b, rel, abs_tol);
        _fail(file, line);
    }
}
#define assert_vec_close(v, ex, ey, ez, rel, abs_tol) \
    do {                                              \
        durer_vec3 v_ = (v);                          \
        assert_close(v_.x, (ex), (rel), (abs_tol));   \
        assert_close(v_.y, (ey), (rel), (abs_tol));   \
        assert_close(v_.z, (ez), (rel), (abs_tol));   \
    } while (0)

static inline durer_vec3 tv3(double x, double y, double z)
{
    durer_vec3 v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}
static inline durer_color tcol(double r, double g, double b)
{
    durer_color c;
    c.r = r;
    c.g = g;
    c.b = b;
    return c;
}
static inline durer_ray tray(durer_vec3 o, durer_vec3 d)
{
    durer_ray r;
    r.origin = o;
    r.direction = d;
    r.tmin = 0;
    r.tmax = INFINITY;
    return r;
}
static inline void tidentity(double m[16])
{
    int i;
    for (i = 0; i < 16; i++) m[i] = (i % 5 == 0) ? 1.0 : 0.0;
}

/* Paths of the source tree and build tree, for tests that read files. */
#ifndef DURER_SOURCE_DIR
#define DURER_SOURCE_DIR "."
#endif
#ifndef DURER_BUILD_DIR
#define DURER_BUILD_DIR "build"
#endif

/* The course's scenes and meshes, kept in the repository (scenes/mit6837/). */
#define COURSE_DIR DURER_SOURCE_DIR "/scenes/mit6837"

/* A data file (or folder) a test reads: its path, or a failure that names
 * it, so a missing file never shows up as a bare status number. */
#define test_data(path) test_data_at((path), __FILE__, __LINE__)
static inline const char *test_data_at(const char *path, const char *file, int line)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        print_error("missing test data: %s (cannot open it: %s)\n", path, strerror(errno));
        _fail(file, line);
    }
    fclose(f);
    return path;
}

/* The whole of a file, NUL-terminated; *length without the NUL (freed
 * with free). */
static inline char *slurp_file(const char *path, size_t *length)
{
    FILE *f = fopen(path, "rb");
    char *text;
    long n;
    assert_non_null(f);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    n = ftell(f);
    assert_true(n >= 0);
    rewind(f);
    text = (char *)malloc((size_t)n + 1);
    assert_non_null(text);
    assert_int_equal(fread(text, 1, (size_t)n, f), (size_t)n);
    text[n] = '\0';
    fclose(f);
    if (length) *length = (size_t)n;
    return text;
}

#endif
