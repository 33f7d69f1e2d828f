/* spawn.h -- run the built `durer` binary from the CLI tests. */
#ifndef DURER_TEST_SPAWN_H
#define DURER_TEST_SPAWN_H

#include <stddef.h>
#include <sys/types.h>

/* Path of the binary under test: DURER_BUILD_DIR/bin/durer. */
const char *durer_binary(void);

typedef struct run_result {
    int exit_code; /* -1 if it did not exit normally */
    char *out;     /* NUL-terminated stdout */
    size_t out_len;
    char *err; /* NUL-terminated stderr */
    size_t err_len;
} run_result;

typedef struct run_spec {
    const char *const *args; /* after the binary name, NULL-terminated */
    const char *input;       /* stdin text; NULL = empty */
    const char *const *env;  /* extra "NAME=VALUE" entries, NULL-terminated, or NULL */
    int stderr_tty;          /* 1: stderr is a pseudo-terminal */
    const char *cwd;         /* NULL = the test's own */
} run_spec;

/* Run to completion (the test fails on a spawn error). */
void run_durer(const run_spec *spec, run_result *result);
/* Shorthand: args only. Returns the exit code. */
int run_args(run_result *result, const char *const *args);
void run_result_free(run_result *result);

/* A process to talk to one line at a time through two pipes. */
typedef struct coprocess {
    pid_t pid;
    int to_child, from_child;
} coprocess;
void coprocess_start(coprocess *c, const char *const *args);
/* Write text to the child's stdin. */
void coprocess_write(coprocess *c, const char *text);
/* Read one line (without '\n') within timeout_ms; 0 ok, -1 timeout or EOF. */
int coprocess_read_line(coprocess *c, char *line, size_t size, int timeout_ms);
/* Close stdin, wait; returns the exit code. */
int coprocess_finish(coprocess *c);

/* A fresh empty folder under /tmp (caller frees the string), and removal of
 * it with everything inside (one level of files and folders). */
char *make_temp_folder(void);
void remove_temp_folder(char *path);
/* cmocka setup/teardown: *state is a fresh temporary folder (char *),
 * removed after the test whether it passed or not. */
int temp_folder_setup(void **state);
int temp_folder_teardown(void **state);
#define WITH_FOLDER(test) cmocka_unit_test_setup_teardown(test, temp_folder_setup, temp_folder_teardown)
/* Number of entries in a folder, "." and ".." left out. */
int count_entries(const char *folder);
/* path = folder + "/" + name, in a static buffer per call slot (0..3). */
const char *path_in(int slot, const char *folder, const char *name);
/* A source file's path: DURER_SOURCE_DIR/tests/cli/NAME (slot 0..3 as above). */
const char *fixture(int slot, const char *name);

/* Run `durer ARGS...` and check its exit code, and that stderr holds
 * stderr_has (unless NULL); a failure prints what the command said. */
void expect_exit(int code, const char *const *args, const char *stderr_has);

#endif
