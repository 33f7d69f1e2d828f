/* spawn.c -- fork/exec the durer binary with pipes or a pseudo-terminal. */
#define _XOPEN_SOURCE 700 /* posix_openpt, grantpt, mkdtemp */
#include "spawn.h"
#include "testutil.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef DURER_BUILD_DIR
#define DURER_BUILD_DIR "build"
#endif
#ifndef DURER_SOURCE_DIR
#define DURER_SOURCE_DIR "."
#endif

static void die(const char *what)
{
    fprintf(stderr, "spawn: %s: %s\n", what, strerror(errno));
    exit(99);
}

const char *durer_binary(void) { return DURER_BUILD_DIR "/bin/durer"; }

/* argv for execv: the binary, then args. */
static char **make_argv(const char *const *args)
{
    size_t n = 0, k;
    char **argv;
    while (args[n]) n++;
    argv = calloc(n + 2, sizeof *argv);
    if (!argv) die("calloc");
    argv[0] = (char *)durer_binary();
    for (k = 0; k < n; k++) argv[k + 1] = (char *)args[k];
    return argv;
}

static void exec_child(char **argv, const char *const *env, const char *cwd)
{
    if (env)
        for (; *env; env++) putenv((char *)*env);
    if (cwd && chdir(cwd) != 0) _exit(98);
    execv(argv[0], argv);
    _exit(97);
}

/* Append what fd has to *buf; returns 0 at EOF (or pty hang-up). */
static int drain(int fd, char **buf, size_t *len, size_t *cap)
{
    char chunk[4096];
    ssize_t got = read(fd, chunk, sizeof chunk);
    if (got < 0 && errno == EINTR) return 1;
    if (got <= 0) return 0; /* EOF, or EIO when a pty's other side closed */
    if (*len + (size_t)got + 1 > *cap) {
        *cap = (*len + (size_t)got + 1) * 2;
        *buf = realloc(*buf, *cap);
        if (!*buf) die("realloc");
    }
    memcpy(*buf + *len, chunk, (size_t)got);
    *len += (size_t)got;
    (*buf)[*len] = '\0';
    return 1;
}

static int open_pty(int *slave)
{
    int master = posix_openpt(O_RDWR | O_NOCTTY);
    const char *name;
    if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) die("pty");
    name = ptsname(master);
    if (!name) die("ptsname");
    *slave = open(name, O_RDWR | O_NOCTTY);
    if (*slave < 0) die("open pty");
    return master;
}

void run_durer(const run_spec *spec, run_result *r)
{
    int in[2], out[2], err[2];
    char **argv = make_argv(spec->args);
    const char *input = spec->input ? spec->input : "";
    size_t input_left = strlen(input), out_cap = 1, err_cap = 1;
    pid_t pid;
    int status, open_out = 1, open_err = 1;

    memset(r, 0, sizeof *r);
    r->out = calloc(1, 1);
    r->err = calloc(1, 1);
    if (pipe(in) != 0 || pipe(out) != 0) die("pipe");
    if (spec->stderr_tty) err[0] = open_pty(&err[1]);
    else if (pipe(err) != 0) die("pipe");
    fflush(NULL);
    pid = fork();
    if (pid < 0) die("fork");
    if (pid == 0) {
        dup2(in[0], 0);
        dup2(out[1], 1);
        dup2(err[1], 2);
        close(in[0]), close(in[1]), close(out[0]), close(out[1]), close(err[0]), close(err[1]);
        exec_child(argv, spec->env, spec->cwd);
    }
    close(in[0]), close(out[1]), close(err[1]);
    signal(SIGPIPE, SIG_IGN);
    if (input_left == 0) close(in[1]), in[1] = -1;
    while (open_out || open_err || in[1] >= 0) {
        struct pollfd p[3];
        int n = 0, k;
        if (open_out) p[n].fd = out[0], p[n].events = POLLIN, n++;
        if (open_err) p[n].fd = err[0], p[n].events = POLLIN, n++;
        if (in[1] >= 0) p[n].fd = in[1], p[n].events = POLLOUT, n++;
        if (poll(p, (nfds_t)n, -1) < 0) {
            if (errno == EINTR) continue;
            die("poll");
        }
        for (k = 0; k < n; k++) {
            if (!p[k].revents) continue;
            if (p[k].fd == out[0]) open_out = drain(out[0], &r->out, &r->out_len, &out_cap);
            else if (p[k].fd == err[0]) open_err = drain(err[0], &r->err, &r->err_len, &err_cap);
            else {
                ssize_t put = write(in[1], input, input_left);
                if (put < 0 && errno != EINTR) input_left = 0; /* the child stopped reading */
                if (put > 0) input += put, input_left -= (size_t)put;
                if (input_left == 0) close(in[1]), in[1] = -1;
            }
        }
    }
    close(out[0]), close(err[0]);
    if (waitpid(pid, &status, 0) < 0) die("waitpid");
    r->exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    free(argv);
}

int run_args(run_result *result, const char *const *args)
{
    run_spec spec;
    memset(&spec, 0, sizeof spec);
    spec.args = args;
    run_durer(&spec, result);
    return result->exit_code;
}

void run_result_free(run_result *r)
{
    free(r->out);
    free(r->err);
    r->out = r->err = NULL;
}

void coprocess_start(coprocess *c, const char *const *args)
{
    int in[2], out[2];
    char **argv = make_argv(args);
    if (pipe(in) != 0 || pipe(out) != 0) die("pipe");
    fflush(NULL);
    c->pid = fork();
    if (c->pid < 0) die("fork");
    if (c->pid == 0) {
        dup2(in[0], 0);
        dup2(out[1], 1);
        close(in[0]), close(in[1]), close(out[0]), close(out[1]);
        exec_child(argv, NULL, NULL);
    }
    close(in[0]), close(out[1]);
    c->to_child = in[1];
    c->from_child = out[0];
    signal(SIGPIPE, SIG_IGN);
    free(argv);
}

void coprocess_write(coprocess *c, const char *text)
{
    size_t left = strlen(text);
    while (left > 0) {
        ssize_t put = write(c->to_child, text, left);
        if (put < 0 && errno == EINTR) continue;
        if (put < 0) die("write to child");
        text += put;
        left -= (size_t)put;
    }
}

int coprocess_read_line(coprocess *c, char *line, size_t size, int timeout_ms)
{
    size_t n = 0;
    while (n + 1 < size) {
        struct pollfd p;
        char ch;
        ssize_t got;
        p.fd = c->from_child;
        p.events = POLLIN;
        if (poll(&p, 1, timeout_ms) <= 0) return -1;
        got = read(c->from_child, &ch, 1); /* one byte at a time: no read-ahead */
        if (got <= 0) return -1;
        if (ch == '\n') break;
        line[n++] = ch;
    }
    line[n] = '\0';
    return 0;
}

int coprocess_finish(coprocess *c)
{
    int status;
    close(c->to_child);
    close(c->from_child);
    if (waitpid(c->pid, &status, 0) < 0) die("waitpid");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

char *make_temp_folder(void)
{
    char *path = strdup("/tmp/durer-cli-test-XXXXXX");
    if (!path || !mkdtemp(path)) die("mkdtemp");
    return path;
}

void remove_temp_folder(char *path)
{
    DIR *d = opendir(path);
    struct dirent *e;
    char full[4096];
    if (d) {
        while ((e = readdir(d)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
            snprintf(full, sizeof full, "%s/%s", path, e->d_name);
            if (remove(full) != 0) rmdir(full);
        }
        closedir(d);
    }
    rmdir(path);
    free(path);
}

int temp_folder_setup(void **state)
{
    *state = make_temp_folder();
    return 0;
}

int temp_folder_teardown(void **state)
{
    remove_temp_folder(*state);
    return 0;
}

int count_entries(const char *folder)
{
    DIR *d = opendir(folder);
    struct dirent *e;
    int n = 0;
    if (!d) return -1;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) n++;
    closedir(d);
    return n;
}

const char *path_in(int slot, const char *folder, const char *name)
{
    static char paths[4][4096];
    snprintf(paths[slot & 3], sizeof paths[0], "%s/%s", folder, name);
    return paths[slot & 3];
}

const char *fixture(int slot, const char *name)
{
    static char paths[4][4096];
    snprintf(paths[slot & 3], sizeof paths[0], "%s/tests/cli/%s", DURER_SOURCE_DIR, name);
    return paths[slot & 3];
}

/* Run `durer ARGS...` and check its exit code, and that stderr holds
 * stderr_has (unless NULL); a failure prints what the command said. */
void expect_exit(int code, const char *const *args, const char *stderr_has)
{
    run_result r;
    int got = run_args(&r, args);
    if (got != code || (stderr_has && !strstr(r.err, stderr_has)))
        print_error("durer %s ...: exit %d (expected %d)\nstderr: %s\n", args[0], got, code, r.err);
    assert_int_equal(got, code);
    if (stderr_has) assert_non_null(strstr(r.err, stderr_has));
    if (code != 0) assert_true(r.err_len > 0); /* every failure says why */
    run_result_free(&r);
}
