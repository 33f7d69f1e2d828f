/* cli.h -- what the files of the `durer` command share. */
#ifndef DURER_CLI_H
#define DURER_CLI_H

#include "durer.h"

/* Exit codes, documented in `durer --help`. */
enum {
    CLI_EXIT_OK = 0,
    CLI_EXIT_USAGE = 1,  /* bad command line */
    CLI_EXIT_INPUT = 2,  /* scene or input that cannot be used */
    CLI_EXIT_OUTPUT = 3  /* output file or I/O failure */
};

/* The commands: argv[0] is the command's own name. Each returns an exit code. */
int cli_render(int argc, char **argv);
int cli_cast(int argc, char **argv);
int cli_info(int argc, char **argv);

/* "durer: " + message + newline on stderr. */
void cli_error(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* Option parsing (args.c).  cli_take: if argv[*i] is `name` or `name=VALUE`,
 * sets *value (from after '=' or from the next argument, consumed) and
 * returns 1; returns 0 if it is another argument, -1 (message printed) if
 * the value is missing. */
int cli_take(int argc, char **argv, int *i, const char *name, const char **value);
/* A whole-string integer within [lo, hi].  Returns CLI_EXIT_OK, or with a
 * message CLI_EXIT_USAGE if TEXT is not a whole number, CLI_EXIT_INPUT if it
 * is one beyond the limits (a well-formed request durer refuses). */
int cli_parse_long(const char *option, const char *text, long lo, long hi, long *out);
int cli_parse_double(const char *option, const char *text, double *out);
/* none|bvh|grid|auto -> durer_accel; -1 with a message if unknown. */
int cli_parse_accel(const char *text, int *accel);
/* The name of a durer_accel value ("unknown" for anything else). */
const char *cli_accel_name(int accel);
/* The message for an unknown option or stray argument; returns CLI_EXIT_USAGE. */
int cli_bad_argument(const char *command, const char *arg);

/* The arguments of a command that takes SCENE [--accel KIND] [--help]:
 * returns an exit code; *done is set when --help was printed. */
int cli_scene_args(int argc, char **argv, const char *help, const char **scene, int *accel, int *done);

/* Load SCENE, set the accelerator, commit (scene_open.c).  Warnings go to
 * stderr as "warning: ...".  Returns CLI_EXIT_OK with *out set, or an exit
 * code after printing the error. */
int cli_open_scene(const char *path, int accel, durer_scene **out);

#endif
