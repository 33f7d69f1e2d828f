/* args.c -- the small option parser every durer command shares. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cli_error(const char *fmt, ...)
{
    va_list ap;
    fputs("durer: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

int cli_take(int argc, char **argv, int *i, const char *name, const char **value)
{
    const char *arg = argv[*i];
    size_t n = strlen(name);
    if (strncmp(arg, name, n) != 0) return 0;
    if (arg[n] == '=') {
        *value = arg + n + 1;
        return 1;
    }
    if (arg[n] != '\0') return 0;
    if (*i + 1 >= argc) {
        cli_error("%s needs a value (see --help)", name);
        return -1;
    }
    *i += 1;
    *value = argv[*i];
    return 1;
}

int cli_parse_long(const char *option, const char *text, long lo, long hi, long *out)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(text, &end, 10);
    if (end == text || *end != '\0') {
        cli_error("%s: '%s' is not a whole number", option, text);
        return CLI_EXIT_USAGE;
    }
    if (errno == ERANGE) {
        cli_error("%s: %s is out of range (%ld..%ld)", option, text, lo, hi);
        return CLI_EXIT_INPUT;
    }
    if (v < lo || v > hi) {
        cli_error("%s: %ld is out of range (%ld..%ld)", option, v, lo, hi);
        return CLI_EXIT_INPUT;
    }
    *out = v;
    return CLI_EXIT_OK;
}

int cli_parse_double(const char *option, const char *text, double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v)) {
        cli_error("%s: '%s' is not a finite number", option, text);
        return -1;
    }
    *out = v;
    return 0;
}

static const struct {
    const char *name;
    int value;
} accel_names[] = {{"auto", DURER_ACCEL_AUTO}, {"none", DURER_ACCEL_NONE}, {"bvh", DURER_ACCEL_BVH},
                   {"grid", DURER_ACCEL_GRID}};
#define ACCEL_NAME_COUNT (sizeof accel_names / sizeof accel_names[0])

int cli_parse_accel(const char *text, int *accel)
{
    size_t k;
    for (k = 0; k < ACCEL_NAME_COUNT; k++) {
        if (strcmp(text, accel_names[k].name) == 0) {
            *accel = accel_names[k].value;
            return 0;
        }
    }
    cli_error("--accel: '%s' is not one of none, bvh, grid, auto", text);
    return -1;
}

const char *cli_accel_name(int accel)
{
    size_t k;
    for (k = 0; k < ACCEL_NAME_COUNT; k++)
        if (accel_names[k].value == accel) return accel_names[k].name;
    return "unknown";
}

int cli_bad_argument(const char *command, const char *arg)
{
    if (arg[0] == '-' && arg[1] != '\0')
        cli_error("%s: unknown option '%s' (see durer %s --help)", command, arg, command);
    else
        cli_error("%s: unexpected argument '%s' (see durer %s --help)", command, arg, command);
    return CLI_EXIT_USAGE;
}

int cli_scene_args(int argc, char **argv, const char *help, const char **scene, int *accel, int *done)
{
    const char *v;
    int i, r;
    *scene = NULL;
    *accel = DURER_ACCEL_AUTO;
    *done = 0;
    for (i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0) {
            fputs(help, stdout);
            *done = 1;
            return CLI_EXIT_OK;
        } else if ((r = cli_take(argc, argv, &i, "--accel", &v)) != 0) {
            if (r < 0 || cli_parse_accel(v, accel) != 0) return CLI_EXIT_USAGE;
        } else if (arg[0] == '-' && arg[1] != '\0') {
            return cli_bad_argument(argv[0], arg);
        } else if (!*scene) {
            *scene = arg;
        } else {
            return cli_bad_argument(argv[0], arg);
        }
    }
    if (!*scene) {
        cli_error("%s: no scene file given (see durer %s --help)", argv[0], argv[0]);
        return CLI_EXIT_USAGE;
    }
    return CLI_EXIT_OK;
}
