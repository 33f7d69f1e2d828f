/* cmocka_shim.h -- the subset of cmocka's API the unit tests use, for the
 * cross builds only (make cross, mk/cross.mk).  Debian has no libcmocka for
 * musl, and its multiarch libcmocka0:armhf etc. is a shared library only,
 * while the cross runs link statically so qemu-user needs no target
 * libraries; so every cross target uses this header instead
 * (tests/cross/include/cmocka.h includes it).  The native builds keep the
 * real cmocka.
 *
 * It prints the summary lines tools/run-tests counts, "[  PASSED  ] N
 * test(s)." and "[  FAILED  ] N test(s)", and a failed assertion's file and
 * line.  A failure or skip jumps back to the runner with longjmp, as
 * cmocka's does.  Not covered: mocks, expect_*, test_malloc leak checks. */
#ifndef DURER_CMOCKA_SHIM_H
#define DURER_CMOCKA_SHIM_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef uintmax_t LargestIntegralType;
typedef void (*CMUnitTestFunction)(void **state);
typedef int (*CMFixtureFunction)(void **state);

struct CMUnitTest {
    const char *name;
    CMUnitTestFunction test_func;
    CMFixtureFunction setup_func;
    CMFixtureFunction teardown_func;
    void *initial_state;
};

/* Where a failing assertion jumps: the running test's frame (one per
 * thread of the runner; the tests assert on the main thread only). */
typedef struct cm_shim_run {
    jmp_buf env;
    int active;
} cm_shim_run;

static inline cm_shim_run *cm_shim_current(void)
{
    static cm_shim_run run; /* the runner's state: a test program is one thread of tests */
    return &run;
}

static inline void print_error(const char *format, ...)
{
    va_list ap;
    va_start(ap, format);
    vfprintf(stderr, format, ap);
    va_end(ap);
}

static inline void print_message(const char *format, ...)
{
    va_list ap;
    va_start(ap, format);
    vprintf(format, ap);
    va_end(ap);
}

static inline void _fail(const char *file, int line)
{
    cm_shim_run *run = cm_shim_current();
    fprintf(stderr, "[   LINE   ] --- %s:%d: error: Failure!\n", file, line);
    if (run->active) longjmp(run->env, 1);
    fprintf(stderr, "assertion outside a test\n");
    exit(1);
}

static inline void _skip(const char *file, int line)
{
    cm_shim_run *run = cm_shim_current();
    (void)file;
    (void)line;
    if (run->active) longjmp(run->env, 2);
}

static inline void cm_shim_check(int ok, const char *what, const char *file, int line)
{
    if (!ok) {
        fprintf(stderr, "%s\n", what);
        _fail(file, line);
    }
}

static inline void cm_shim_int_equal(LargestIntegralType a, LargestIntegralType b, int equal, const char *file,
                                     int line)
{
    if ((a == b) != equal) {
        fprintf(stderr, "%llu (%#llx) %s %llu (%#llx)\n", (unsigned long long)a, (unsigned long long)a,
                equal ? "!=" : "==", (unsigned long long)b, (unsigned long long)b);
        _fail(file, line);
    }
}

static inline void cm_shim_string_equal(const char *a, const char *b, const char *file, int line)
{
    if (!a || !b || strcmp(a, b) != 0) {
        fprintf(stderr, "\"%s\" != \"%s\"\n", a ? a : "(null)", b ? b : "(null)");
        _fail(file, line);
    }
}

static inline void cm_shim_memory_equal(const void *a, const void *b, size_t n, const char *file, int line)
{
    if (memcmp(a, b, n) != 0) {
        fprintf(stderr, "%lu bytes differ\n", (unsigned long)n);
        _fail(file, line);
    }
}

#define assert_true(c) cm_shim_check(!!(c), #c " is not true", __FILE__, __LINE__)
#define assert_false(c) cm_shim_check(!(c), #c " is not false", __FILE__, __LINE__)
#define assert_non_null(c) cm_shim_check((c) != NULL, #c " is NULL", __FILE__, __LINE__)
#define assert_null(c) cm_shim_check((c) == NULL, #c " is not NULL", __FILE__, __LINE__)
#define assert_int_equal(a, b) \
    cm_shim_int_equal((LargestIntegralType)(a), (LargestIntegralType)(b), 1, __FILE__, __LINE__)
#define assert_int_not_equal(a, b) \
    cm_shim_int_equal((LargestIntegralType)(a), (LargestIntegralType)(b), 0, __FILE__, __LINE__)
#define assert_ptr_equal(a, b) cm_shim_check((const void *)(a) == (const void *)(b), #a " != " #b, __FILE__, __LINE__)
#define assert_ptr_not_equal(a, b) \
    cm_shim_check((const void *)(a) != (const void *)(b), #a " == " #b, __FILE__, __LINE__)
#define assert_string_equal(a, b) cm_shim_string_equal((a), (b), __FILE__, __LINE__)
#define assert_memory_equal(a, b, n) cm_shim_memory_equal((a), (b), (size_t)(n), __FILE__, __LINE__)
#define fail() _fail(__FILE__, __LINE__)
#define fail_msg(...)              \
    do {                           \
        print_error(__VA_ARGS__);  \
        print_error("\n");         \
        _fail(__FILE__, __LINE__); \
    } while (0)
#define skip() _skip(__FILE__, __LINE__)

#define cmocka_unit_test(f)     \
    {                           \
#f, f, NULL, NULL, NULL \
    }
#define cmocka_unit_test_setup_teardown(f, setup, teardown) \
    {                                                       \
#f, f, setup, teardown, NULL                        \
    }

/* One test with its setup and teardown: 0 passed, 1 failed, 2 skipped.
 * Only the volatile locals are live across the setjmp. */
static inline int cm_shim_run_one(const struct CMUnitTest *test, void *group_state)
{
    cm_shim_run *run = cm_shim_current();
    void *volatile state = test->initial_state ? test->initial_state : group_state;
    volatile int set_up = 0;
    int outcome;
    run->active = 1;
    outcome = setjmp(run->env);
    if (outcome == 0) {
        void *s = state;
        if (test->setup_func && test->setup_func(&s) != 0) outcome = 1;
        else {
            state = s;
            set_up = 1;
            test->test_func(&s);
            state = s;
        }
    }
    run->active = 0;
    if (set_up && test->teardown_func) {
        void *s = state;
        if (test->teardown_func(&s) != 0 && outcome == 0) outcome = 1;
    }
    return outcome;
}

static inline int cm_shim_run_group(const char *group, const struct CMUnitTest *tests, size_t count,
                                    CMFixtureFunction group_setup, CMFixtureFunction group_teardown)
{
    void *group_state = NULL;
    size_t k, passed = 0, failed = 0, skipped = 0;
    printf("[==========] %s: Running %lu test(s).\n", group, (unsigned long)count);
    if (group_setup && group_setup(&group_state) != 0) {
        printf("[  ERROR   ] %s: group setup failed\n[  FAILED  ] %lu test(s)\n", group, (unsigned long)count);
        return (int)count;
    }
    for (k = 0; k < count; k++) {
        int outcome;
        printf("[ RUN      ] %s\n", tests[k].name);
        fflush(stdout);
        outcome = cm_shim_run_one(&tests[k], group_state);
        if (outcome == 0) passed++, printf("[       OK ] %s\n", tests[k].name);
        else if (outcome == 2) skipped++, printf("[  SKIPPED ] %s\n", tests[k].name);
        else failed++, printf("[  FAILED  ] %s\n", tests[k].name);
        fflush(stdout);
    }
    if (group_teardown) group_teardown(&group_state);
    printf("[==========] %s: %lu test(s) run.\n", group, (unsigned long)count);
    printf("[  PASSED  ] %lu test(s).\n", (unsigned long)passed);
    if (skipped) printf("[  SKIPPED ] %lu test(s).\n", (unsigned long)skipped);
    if (failed) printf("[  FAILED  ] %lu test(s)\n", (unsigned long)failed);
    fflush(stdout);
    return (int)failed;
}

#define cmocka_run_group_tests(tests, setup, teardown) \
    cm_shim_run_group(#tests, (tests), sizeof(tests) / sizeof((tests)[0]), (setup), (teardown))
#define cmocka_run_group_tests_name(name, tests, setup, teardown) \
    cm_shim_run_group((name), (tests), sizeof(tests) / sizeof((tests)[0]), (setup), (teardown))

#endif
