/* args.c -- the option parser every durer command shares: getopt_long
 * driven by the command's own table, which also makes its help text. */
#define _GNU_SOURCE /* getopt_long's declaration in <getopt.h> */
#include "cli.h"
#include "image.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Enough for every command's table; a longer one is refused, not overrun. */
#define CLI_MAX_OPTIONS 32
/* getopt_long's val for table entry k (above every short option's char). */
#define LONG_VAL_BASE 256
/* The help's option column: "  -o, --output OUT" padded to this width. */
#define HELP_COLUMN 24

void cli_error(const char *fmt, ...)
{
    va_list ap;
    fputs("durer: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

/* The help's widest line of text, after the option column. */
#define HELP_WIDTH 54

/* One line per option of the library's registry, "KEY=V1|V2|..." with the
 * default first, under the help column; long lists wrap at a '|'. */
static void put_method_list(FILE *f)
{
    int k, v;
    for (k = 1; k < DURER_OPTION_COUNT; k++) {
        const char *name;
        int used = fprintf(f, "\n%*s%s=", HELP_COLUMN, "", durer_option_name((durer_option)k)) - 1 - HELP_COLUMN;
        for (v = 0; (name = durer_option_value_name((durer_option)k, v)) != NULL; v++) {
            int len = (int)strlen(name) + (v > 0);
            if (v > 0 && used + len > HELP_WIDTH) used = fprintf(f, "|\n%*s  ", HELP_COLUMN, "") - 3 - HELP_COLUMN;
            else if (v > 0) fputc('|', f);
            used += fprintf(f, "%s", name) + (v > 0);
        }
    }
}

/* Help text with the lists that come from tables: {accels} ("none, bvh,
 * grid or auto"), {formats} ("png, ppm, pfm or exr"), {extensions}
 * (".png, .ppm, .pfm or .exr") and {methods} (put_method_list). */
static void put_help(FILE *f, const char *text, size_t n)
{
    static const char *const keys[] = {"{accels}", "{formats}", "{extensions}", "{methods}"};
    const char *end = text + n;
    while (text < end) {
        const char *brace = memchr(text, '{', (size_t)(end - text));
        char list[256];
        size_t k, len;
        if (!brace) brace = end;
        fwrite(text, 1, (size_t)(brace - text), f);
        text = brace;
        if (text == end) break;
        for (k = 0; k < sizeof keys / sizeof keys[0]; k++) {
            len = strlen(keys[k]);
            if ((size_t)(end - text) >= len && strncmp(text, keys[k], len) == 0) break;
        }
        if (k == 0) fputs(cli_accel_list(list, sizeof list, ", ", " or "), f);
        else if (k == 1) fputs(image_format_list(list, sizeof list, "", ", ", " or ", 0), f);
        else if (k == 2) fputs(image_format_list(list, sizeof list, ".", ", ", " or ", 0), f);
        else if (k == 3) put_method_list(f);
        else {
            fputc('{', f);
            text++;
            continue;
        }
        text += len;
    }
}

void cli_print_help(const cli_command *command, FILE *f)
{
    size_t k;
    fprintf(f, "usage: durer %s %s\n\n%s", command->name, command->synopsis, command->about);
    for (k = 0; k < command->option_count; k++) {
        const cli_option *o = &command->options[k];
        const char *line = o->help;
        int used;
        if (!o->name) {
            fputc('\n', f);
            put_help(f, o->help, strlen(o->help));
            fputc('\n', f);
            continue;
        }
        if (o->short_name) used = fprintf(f, "  -%c, --%s", o->short_name, o->name);
        else used = fprintf(f, "  --%s", o->name);
        if (o->metavar) used += fprintf(f, " %s", o->metavar);
        if (used > HELP_COLUMN - 2) {
            fputc('\n', f);
            used = 0;
        }
        for (;;) {
            size_t n = strcspn(line, "\n");
            fprintf(f, "%*s", HELP_COLUMN - used, "");
            put_help(f, line, n);
            fputc('\n', f);
            used = 0;
            if (line[n] == '\0') break;
            line += n + 1;
        }
    }
    fprintf(f, "%s", command->notes);
}

/* The table entry that the long option in ARG ("--name" or "--name=v")
 * names, exactly or as the only option it abbreviates; NULL if none.
 * *ambiguous is set when it abbreviates several. */
static const cli_option *find_long(const cli_command *command, const char *arg, int *ambiguous)
{
    const char *name = arg + 2;
    size_t n = strcspn(name, "="), k;
    const cli_option *found = NULL;
    int matches = 0;
    *ambiguous = 0;
    for (k = 0; k < command->option_count; k++) {
        const cli_option *o = &command->options[k];
        if (!o->name || strncmp(o->name, name, n) != 0) continue;
        if (o->name[n] == '\0') return o;
        found = o;
        matches++;
    }
    if (matches > 1) *ambiguous = 1;
    return matches == 1 ? found : NULL;
}

static const cli_option *find_short(const cli_command *command, int c)
{
    size_t k;
    for (k = 0; k < command->option_count; k++)
        if (command->options[k].name && command->options[k].short_name == c) return &command->options[k];
    return NULL;
}

/* getopt_long refused ARG ('?'); say why in durer's own words. */
static int refused_option(const cli_command *command, const char *arg, int short_char)
{
    const char *name = command->name;
    if (arg[0] == '-' && arg[1] == '-') {
        int ambiguous;
        const cli_option *o = find_long(command, arg, &ambiguous);
        size_t n = strcspn(arg, "=");
        if (ambiguous) {
            size_t k;
            const char *sep = "";
            fprintf(stderr, "durer: %s: ambiguous option '%.*s': it could be ", name, (int)n, arg);
            for (k = 0; k < command->option_count; k++) {
                if (command->options[k].name && strncmp(command->options[k].name, arg + 2, n - 2) == 0) {
                    fprintf(stderr, "%s--%s", sep, command->options[k].name);
                    sep = ", ";
                }
            }
            fprintf(stderr, " (see durer %s --help)\n", name);
            return CLI_EXIT_USAGE;
        }
        if (o && o->values == 0 && arg[n] == '=') {
            cli_error("%s: --%s takes no value, got '%s' (see durer %s --help)", name, o->name, arg, name);
            return CLI_EXIT_USAGE;
        }
        cli_error("%s: unknown option '%.*s' (see durer %s --help)", name, (int)n, arg, name);
        return CLI_EXIT_USAGE;
    }
    if (short_char && arg[2] != '\0')
        cli_error("%s: unknown option '-%c' in '%s' (see durer %s --help; a file whose name starts with '-' "
                  "goes after --)",
                  name, short_char, arg, name);
    else cli_error("%s: unknown option '%s' (see durer %s --help)", name, arg, name);
    return CLI_EXIT_USAGE;
}

/* getopt_long found no value for ARG (':'). */
static int missing_value(const cli_command *command, const char *arg, int short_char)
{
    int ambiguous;
    const cli_option *o = arg[1] == '-' ? find_long(command, arg, &ambiguous) : find_short(command, short_char);
    const char *name = command->name;
    if (!o) return refused_option(command, arg, short_char);
    if (o->values > 1)
        cli_error("%s: --%s needs %d values, %s (see durer %s --help)", name, o->name, o->values, o->metavar, name);
    else cli_error("%s: --%s needs a value, %s (see durer %s --help)", name, o->name, o->metavar, name);
    return CLI_EXIT_USAGE;
}

int cli_parse(const cli_command *command, int argc, char **argv, cli_take_fn take, void *user, int *done)
{
    struct option longopts[CLI_MAX_OPTIONS + 1];
    /* '-': operands come back in order as option 1, so nothing is permuted
     * (values like -1 stay where they are, and --depth can take the
     * arguments after its first); ':': a missing value returns ':'. */
    char shortopts[2 * CLI_MAX_OPTIONS + 3] = "-:";
    size_t k, nlong = 0, nshort = 2;
    int c, status = CLI_EXIT_OK;
    *done = 0;
    if (command->option_count > CLI_MAX_OPTIONS) {
        cli_error("%s: internal error: more than %d options", command->name, CLI_MAX_OPTIONS);
        return CLI_EXIT_USAGE;
    }
    for (k = 0; k < command->option_count; k++) {
        const cli_option *o = &command->options[k];
        if (!o->name) continue;
        longopts[nlong].name = o->name;
        longopts[nlong].has_arg = o->values > 0 ? required_argument : no_argument;
        longopts[nlong].flag = NULL;
        longopts[nlong].val = LONG_VAL_BASE + (int)k;
        nlong++;
        if (o->short_name) {
            shortopts[nshort++] = o->short_name;
            if (o->values > 0) shortopts[nshort++] = ':';
        }
    }
    memset(&longopts[nlong], 0, sizeof longopts[nlong]);
    shortopts[nshort] = '\0';

    /* getopt keeps its state in libc's globals: 0 is the full reset
     * (glibc, musl), before this command's one parse. */
    optind = 0;
    opterr = 0; /* durer prints its own messages */
    for (;;) {
        const cli_option *o;
        const char *values[4];
        int at, v;
        at = optind < 1 ? 1 : optind; /* the argument getopt is about to read */
        c = getopt_long(argc, argv, shortopts, longopts, NULL);
        if (c == -1) break;
        if (c == '?') return refused_option(command, argv[at], optopt);
        if (c == ':') return missing_value(command, argv[at], optopt);
        if (c == 1) {
            values[0] = optarg;
            status = take(user, CLI_OPERAND, values);
            if (status != CLI_EXIT_OK) return status;
            continue;
        }
        o = c >= LONG_VAL_BASE ? &command->options[c - LONG_VAL_BASE] : find_short(command, c);
        if (!o) return refused_option(command, argv[at], c);
        if (o->key == CLI_HELP) {
            cli_print_help(command, stdout);
            *done = 1;
            return CLI_EXIT_OK;
        }
        values[0] = optarg;
        /* The values after the first are the next arguments, whatever they
         * look like (a negative T0 or T1); getopt goes on after them. */
        if (o->values > (int)(sizeof values / sizeof values[0])) return CLI_EXIT_USAGE;
        for (v = 1; v < o->values; v++) {
            if (optind >= argc) {
                cli_error("%s: --%s needs %d values, %s (see durer %s --help)", command->name, o->name, o->values,
                          o->metavar, command->name);
                return CLI_EXIT_USAGE;
            }
            values[v] = argv[optind++];
        }
        status = take(user, o->key, values);
        if (status != CLI_EXIT_OK) return status;
    }
    /* After "--": everything left is an operand. */
    for (; optind < argc; optind++) {
        const char *values[1];
        values[0] = argv[optind];
        status = take(user, CLI_OPERAND, values);
        if (status != CLI_EXIT_OK) return status;
    }
    return CLI_EXIT_OK;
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

/* The accelerators in the order the help lists them: the structures from
 * NONE on, then AUTO (the default, a choice among them). */
static durer_accel accel_at(int k)
{
    return DURER_ACCEL_NONE + k < DURER_ACCEL_COUNT ? (durer_accel)(DURER_ACCEL_NONE + k) : DURER_ACCEL_AUTO;
}

const char *cli_accel_list(char *buf, size_t size, const char *sep, const char *last_sep)
{
    size_t used = 0;
    int k;
    if (size) buf[0] = '\0';
    for (k = 0; k < DURER_ACCEL_COUNT && used < size; k++) {
        int n = snprintf(buf + used, size - used, "%s%s", k == 0 ? "" : (k + 1 == DURER_ACCEL_COUNT ? last_sep : sep),
                         durer_accel_name(accel_at(k)));
        if (n > 0) used += (size_t)n;
    }
    return buf;
}

int cli_parse_accel(const char *text, int *accel)
{
    char list[128];
    int k;
    for (k = 0; k < DURER_ACCEL_COUNT; k++) {
        if (strcmp(text, durer_accel_name((durer_accel)k)) == 0) {
            *accel = k;
            return 0;
        }
    }
    cli_error("--accel: '%s' is not one of %s", text, cli_accel_list(list, sizeof list, ", ", ", "));
    return -1;
}

const char *cli_accel_name(int accel)
{
    const char *name = durer_accel_name((durer_accel)accel);
    return name ? name : "unknown";
}

int cli_unexpected(const char *command, const char *arg)
{
    cli_error("%s: unexpected argument '%s' (see durer %s --help)", command, arg, command);
    return CLI_EXIT_USAGE;
}

const char *cli_scene_name(const char *path) { return strcmp(path, CLI_STDIN_SCENE) == 0 ? CLI_STDIN_NAME : path; }

int cli_take_method(int key, const char *value, cli_methods *m)
{
    char err[1024];
    if (key == CLI_ACCEL)
        return cli_parse_accel(value, &m->value[DURER_OPTION_ACCEL]) == 0 ? CLI_EXIT_OK : CLI_EXIT_USAGE;
    if (cli_method_parse(value, m, err, sizeof err) == 0) return CLI_EXIT_OK;
    cli_error("%s", err);
    return CLI_EXIT_USAGE;
}

typedef struct scene_args {
    const char *command;
    const char *scene;
    cli_methods methods;
} scene_args;

static int take_scene_arg(void *user, int key, const char *const *values)
{
    scene_args *a = user;
    if (key == CLI_ACCEL || key == CLI_METHOD) return cli_take_method(key, values[0], &a->methods);
    if (a->scene) return cli_unexpected(a->command, values[0]);
    a->scene = values[0];
    return CLI_EXIT_OK;
}

int cli_scene_args(const cli_command *command, int argc, char **argv, const char **scene, cli_methods *methods,
                   int *done)
{
    scene_args a;
    int status;
    a.command = command->name;
    a.scene = NULL;
    cli_methods_init(&a.methods);
    status = cli_parse(command, argc, argv, take_scene_arg, &a, done);
    if (status != CLI_EXIT_OK || *done) return status;
    if (!a.scene) {
        cli_error("%s: no scene file given (usage: durer %s %s)", command->name, command->name, command->synopsis);
        return CLI_EXIT_USAGE;
    }
    *scene = a.scene;
    *methods = a.methods;
    return CLI_EXIT_OK;
}
