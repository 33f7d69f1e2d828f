/* cli.h -- what the files of the `durer` command share. */
#ifndef DURER_CLI_H
#define DURER_CLI_H

#include "durer.h"
#include "methods.h"

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* Exit codes: one rule for every command, said by CLI_EXIT_HELP. */
enum {
    CLI_EXIT_OK = 0,
    CLI_EXIT_USAGE = 1, /* bad command line */
    CLI_EXIT_INPUT = 2, /* scene or input that cannot be used, a value beyond a limit */
    CLI_EXIT_OUTPUT = 3 /* output file or I/O failure */
};

/* The rule as `durer --help` and every command's help print it. */
#define CLI_EXIT_HELP                                                            \
    "exit status: 0 ok; 1 usage error (an unknown option, a missing value, a\n"  \
    "value that is not a number); 2 input error (a scene or input that cannot\n" \
    "be read or used, or a well-formed value beyond its limit: --size, --spp,\n" \
    "...); 3 output error (a file or standard output that cannot be written).\n" \
    "The message on stderr says what and where.\n"

/* The commands: argv[0] is the command's own name. Each returns an exit code. */
int cli_render(int argc, char **argv);
int cli_cast(int argc, char **argv);
int cli_info(int argc, char **argv);
int cli_merge(int argc, char **argv);

/* "durer: " + message + newline on stderr. */
void cli_error(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* One option of a command.  A command's table of these is the one place
 * its options are listed: getopt_long's table and the help text are both
 * made from it (args.c).  Help text may name the lists that come from the
 * library's and the CLI's tables: {accels}, {formats}, {extensions}. */
typedef struct cli_option {
    const char *name;    /* long name without "--"; NULL: a heading in the help */
    char short_name;     /* -x, or 0 */
    int values;          /* values that follow: 0 (a flag), 1, or more (--depth T0 T1 FILE) */
    const char *metavar; /* the values' names in the help ("N", "T0 T1 FILE") */
    const char *help;    /* help lines, '\n' between them (54 columns at most); a heading's text */
    int key;             /* what the command's take function gets */
} cli_option;

/* The key of an operand (an argument that is not an option). */
#define CLI_OPERAND 0
/* The key of --help: printed by cli_parse itself. */
#define CLI_HELP (-1)
/* The key of --accel in cli_scene_args's commands. */
#define CLI_ACCEL 1
/* The key of --method KEY=VALUE (methods.h), in the same commands and render
 * (above every command's own keys). */
#define CLI_METHOD 100

/* Table entries more than one command has. */
/* (clang-format would break a braced initialiser in a macro over lines) */
/* clang-format off */
#define CLI_OPTION_ACCEL {"accel", 0, 1, "KIND", "{accels} (default auto)", CLI_ACCEL}
#define CLI_OPTION_HELP {"help", 'h', 0, NULL, "this help", CLI_HELP}
#define CLI_OPTION_METHOD {"method", 0, 1, "KEY=VALUE", "a method of the library, repeatable (the first\nvalue of each is the default):{methods}", CLI_METHOD}
/* clang-format on */

typedef struct cli_command {
    const char *name;     /* "render" */
    const char *synopsis; /* after "usage: durer NAME " */
    const char *about;    /* text between the usage line and the options */
    const cli_option *options;
    size_t option_count;
    const char *notes; /* text after the options */
} cli_command;

/* Called for each option (values[0..values-1]) and each operand (values[0])
 * in command-line order; returns CLI_EXIT_OK to go on, or an exit code
 * after printing a message. */
typedef int (*cli_take_fn)(void *user, int key, const char *const *values);

/* Parse argv[1..] with getopt_long: --name=VALUE and --name VALUE, options
 * and operands in any order, "--" ends the options, "-" is an operand.
 * Returns an exit code; *done is set when --help was printed. */
int cli_parse(const cli_command *command, int argc, char **argv, cli_take_fn take, void *user, int *done);
/* The help text, made from the command's table. */
void cli_print_help(const cli_command *command, FILE *f);

/* A whole-string integer within [lo, hi].  Returns CLI_EXIT_OK, or with a
 * message CLI_EXIT_USAGE if TEXT is not a whole number, CLI_EXIT_INPUT if it
 * is one beyond the limits (a well-formed request durer refuses). */
int cli_parse_long(const char *option, const char *text, long lo, long hi, long *out);
/* A finite number: 0, or -1 with a message (a usage error). */
int cli_parse_double(const char *option, const char *text, double *out);
/* An accelerator's name (durer_accel_name) -> durer_accel; -1 with a
 * message if unknown. */
int cli_parse_accel(const char *text, int *accel);
/* The name of a durer_accel value ("unknown" for anything else). */
const char *cli_accel_name(int accel);
/* Every accelerator's name, structures first and auto last, joined by sep
 * and by last_sep before the last one ("none, bvh, grid or auto"). */
const char *cli_accel_list(char *buf, size_t size, const char *sep, const char *last_sep);
/* The message for a stray argument; returns CLI_EXIT_USAGE. */
int cli_unexpected(const char *command, const char *arg);

/* --accel KIND and --method KEY=VALUE into m: CLI_EXIT_OK, or
 * CLI_EXIT_USAGE after the message.  The take functions' one case each. */
int cli_take_method(int key, const char *value, cli_methods *m);

/* The arguments of a command that takes SCENE [--accel KIND] [--method
 * KEY=VALUE]... [--help] (cast and info): returns an exit code; *done is set
 * when --help was printed.  SCENE may be "-" (the caller refuses it if it
 * must). */
int cli_scene_args(const cli_command *command, int argc, char **argv, const char **scene, cli_methods *methods,
                   int *done);

/* The scene operand that means standard input, and its name in messages. */
#define CLI_STDIN_SCENE "-"
#define CLI_STDIN_NAME "<stdin>"
/* path, or CLI_STDIN_NAME for "-": the name messages use. */
const char *cli_scene_name(const char *path);

/* Load SCENE ("-": all of stdin, named <stdin>, OBJ paths relative to the
 * current folder), set the methods asked for, commit (scene_open.c).  Warnings go
 * to stderr as "warning: ...".  Returns CLI_EXIT_OK with *out set, or an
 * exit code after printing the error. */
int cli_open_scene(const char *path, const cli_methods *methods, durer_scene **out);
/* The same, and *hash the FNV-1a 64-bit hash of the scene file's bytes
 * (what a tile records of its scene). */
int cli_open_scene_hashed(const char *path, const cli_methods *methods, durer_scene **out, uint64_t *hash);

#endif
