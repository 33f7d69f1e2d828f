/* options.c -- durer-verify's command line: one table for getopt_long and
 * the help, and the exit-code rule.  The options that `durer render` also
 * has (--size, --shadows, --accel) mean the same thing here. */
/* getopt_long is a GNU/BSD extension: <getopt.h> declares it only with a
 * feature macro, which -std=c99 does not give. */
#define _GNU_SOURCE
#include "verify.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum {
    OPT_SIZE = 256,
    OPT_SHADOWS,
    OPT_ACCEL,
    OPT_REPORT,
    OPT_LINK,
    OPT_THRESHOLDS,
    OPT_POVRAY,
    OPT_WORK,
    OPT_JOBS,
    OPT_KEEP,
    OPT_VERBOSE,
    OPT_METHOD,
    OPT_ALL_METHODS,
    OPT_SHARD,
    OPT_MERGE,
    OPT_HELP = 'h'
};

typedef struct option_spec {
    const char *name;
    int id;
    const char *arg; /* NULL: a flag */
    const char *help;
} option_spec;

/* The one list of options: getopt_long's table and the help come from it. */
static const option_spec specs[] = {
    {"size", OPT_SIZE, "W[xH]",
     "image size in pixels (default 96); H defaults to\n"
     "W divided by the camera's aspect, or W.  Each\n"
     "side at most 4096"},
    {"shadows", OPT_SHADOWS, NULL, "cast shadow rays in both (scenes are named\nNAME+shadows)"},
    {"accel", OPT_ACCEL, "KIND", NULL /* the registry's values are printed */},
    {"method", OPT_METHOD, "KEY=VALUE", NULL /* the registry's keys and values are printed */},
    {"all-methods", OPT_ALL_METHODS, NULL,
     "each scene also as one row per accelerator and\n"
     "per method value that applies to it (SCENE+KEY=VALUE)"},
    {"shard", OPT_SHARD, "K/N", "only scenes K, K+N, K+2N, ... (K from 0), for a\njob array; --merge-reports joins the reports"},
    {"merge-reports", OPT_MERGE, "OUT",
     "no rendering: join the reports of the folders\n"
     "given (the shards') into OUT/index.html"},
    {"report", OPT_REPORT, "DIR", "write DIR/index.html with images and heat-maps\n(DIR is made)"},
    {"link-report", OPT_LINK, "URL", "link another report from this one's top\n(e.g. shadows/index.html)"},
    {"thresholds", OPT_THRESHOLDS, "FILE", NULL /* the default is printed */},
    {"povray", OPT_POVRAY, "PROGRAM", "POV-Ray to run (default povray)"},
    {"work", OPT_WORK, "DIR", "where run folders are made (default /tmp; DIR\nis made)"},
    {"jobs", OPT_JOBS, "N", "POV-Ray runs at once, 1..64 (default 4; they\nmostly sleep)"},
    {"keep", OPT_KEEP, NULL, "keep each run's folder (SDL, POV-Ray log,\nframes) and say where, on stderr"},
    {"verbose", OPT_VERBOSE, NULL, "say what does not map and why, on stderr"},
    {"help", OPT_HELP, NULL, "this help"},
};
#define SPEC_COUNT (sizeof specs / sizeof specs[0])

void vf_print_help(FILE *f, const char *thresholds)
{
    char list[512];
    size_t k;
    fputs("usage: durer-verify SCENE... [options]\n"
          "\n"
          "       durer-verify --merge-reports OUT REPORT_DIR...\n"
          "\n"
          "Render each SCENE with durer and with POV-Ray and compare ids, depth,\n"
          "position, normals and images; one line per scene, then \"N passed, N failed\".\n"
          "Options and scenes may come in any order; \"--\" ends the options.\n"
          "\n"
          "options:\n",
          f);
    for (k = 0; k < SPEC_COUNT; k++) {
        char head[64];
        const char *h = specs[k].help, *nl;
        snprintf(head, sizeof head, "%s--%s%s%s", specs[k].id == OPT_HELP ? "-h, " : "", specs[k].name,
                 specs[k].arg ? " " : "", specs[k].arg ? specs[k].arg : "");
        if (specs[k].id == OPT_THRESHOLDS) {
            fprintf(f, "  %-22s limits (default %s)\n", head, thresholds);
            continue;
        }
        if (specs[k].id == OPT_ACCEL) {
            fprintf(f, "  %-22s %s (default %s)\n", head, cli_method_values(DURER_OPTION_ACCEL, ", ", list, sizeof list),
                    durer_option_value_name(DURER_OPTION_ACCEL, 0));
            continue;
        }
        if (specs[k].id == OPT_METHOD) {
            int option;
            fprintf(f, "  %-22s a method of the library, repeatable (the\n  %-22s first value of each is the default):\n",
                    head, "");
            for (option = 1; option < DURER_OPTION_COUNT; option++)
                fprintf(f, "  %-22s   %s=%s\n", "", durer_option_name((durer_option)option),
                        cli_method_values((durer_option)option, "|", list, sizeof list));
            continue;
        }
        /* Continuation lines line up under the first. */
        nl = strchr(h, '\n');
        fprintf(f, "  %-22s %.*s\n", head, nl ? (int)(nl - h) : (int)strlen(h), h);
        while (nl) {
            h = nl + 1;
            nl = strchr(h, '\n');
            fprintf(f, "  %-22s %.*s\n", "", nl ? (int)(nl - h) : (int)strlen(h), h);
        }
    }
    fputs("\n"
          "exit status: 0 every scene ok; 1 usage error (unknown option, a value that\n"
          "is not a number); 2 input error (a scene that cannot be loaded, a wrong\n"
          "thresholds file, a value beyond its limit); 3 output or system error (the\n"
          "report or the work folder cannot be written, POV-Ray cannot be run or\n"
          "fails); 4 every scene ran and one FAILed its thresholds.  When several\n"
          "apply, the smallest wins: an error means the verdict is incomplete.\n",
          f);
}

int vf_exit_combine(int a, int b)
{
    if (a == VF_EXIT_OK) return b;
    if (b == VF_EXIT_OK) return a;
    return a < b ? a : b;
}

/* A whole-string integer: VF_EXIT_USAGE if it is not one, VF_EXIT_INPUT if
 * it is beyond [lo, hi] (a well-formed request that is refused). */
static int parse_long(const char *option, const char *text, long lo, long hi, long *out, char *err, size_t err_size)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(text, &end, 10);
    if (end == text || *end != '\0') {
        snprintf(err, err_size, "%s: '%s' is not a whole number", option, text);
        return VF_EXIT_USAGE;
    }
    if (errno == ERANGE || v < lo || v > hi) {
        snprintf(err, err_size, "%s: %s is out of range (%ld..%ld)", option, text, lo, hi);
        return VF_EXIT_INPUT;
    }
    *out = v;
    return VF_EXIT_OK;
}

int vf_parse_size(const char *text, long *width, long *height, char *err, size_t err_size)
{
    const char *x = strpbrk(text, "xX");
    char w[32];
    size_t n = x ? (size_t)(x - text) : strlen(text);
    int status;
    if (n == 0 || n >= sizeof w) {
        snprintf(err, err_size, "--size: '%s' is not W or WxH", text);
        return VF_EXIT_USAGE;
    }
    memcpy(w, text, n);
    w[n] = '\0';
    status = parse_long("--size width", w, 1, VF_MAX_SIDE, width, err, err_size);
    if (status != VF_EXIT_OK) return status;
    *height = 0;
    return x ? parse_long("--size height", x + 1, 1, VF_MAX_SIDE, height, err, err_size) : VF_EXIT_OK;
}

int vf_height_for(long width, double aspect, long *height, char *err, size_t err_size)
{
    double h = aspect > 0 ? floor((double)width / aspect + 0.5) : (double)width;
    if (h < 1) h = 1;
    if (h > (double)VF_MAX_SIDE) {
        snprintf(err, err_size, "--size: a width of %ld at the camera's aspect %g makes the height over %ld", width,
                 aspect, VF_MAX_SIDE);
        return VF_EXIT_INPUT;
    }
    *height = (long)h;
    return VF_EXIT_OK;
}

/* --accel KIND is --method accel=KIND. */
static int parse_accel(const char *text, cli_methods *m, char *err, size_t err_size)
{
    char arg[256];
    snprintf(arg, sizeof arg, "%s=%s", durer_option_name(DURER_OPTION_ACCEL), text);
    return cli_method_parse(arg, m, err, err_size) == 0 ? VF_EXIT_OK : VF_EXIT_USAGE;
}

int vf_parse_shard(const char *text, long *index, long *count, char *err, size_t err_size)
{
    const char *slash = strchr(text, '/');
    char k[32];
    size_t n = slash ? (size_t)(slash - text) : 0;
    int status;
    if (!slash || n == 0 || n >= sizeof k) {
        snprintf(err, err_size, "--shard: '%s' is not K/N", text);
        return VF_EXIT_USAGE;
    }
    memcpy(k, text, n);
    k[n] = '\0';
    status = parse_long("--shard N", slash + 1, 1, VF_MAX_SHARDS, count, err, err_size);
    if (status == VF_EXIT_OK) status = parse_long("--shard K", k, 0, *count - 1, index, err, err_size);
    return status;
}

int vf_parse_args(int argc, char **argv, const char *thresholds, vf_args *a, char *err, size_t err_size)
{
    struct option longs[SPEC_COUNT + 1];
    size_t k;
    int c, status = VF_EXIT_OK;
    memset(a, 0, sizeof *a);
    a->width = 96;
    a->jobs = 4;
    cli_methods_init(&a->methods);
    a->shard_count = 1;
    a->thresholds = thresholds;
    err[0] = 0;
    a->scenes = calloc((size_t)argc + 1, sizeof *a->scenes);
    if (!a->scenes) {
        snprintf(err, err_size, "out of memory");
        return VF_EXIT_OUTPUT;
    }
    for (k = 0; k < SPEC_COUNT; k++) {
        longs[k].name = specs[k].name;
        longs[k].has_arg = specs[k].arg ? required_argument : no_argument;
        longs[k].flag = NULL;
        longs[k].val = specs[k].id;
    }
    memset(&longs[SPEC_COUNT], 0, sizeof longs[SPEC_COUNT]);
    /* getopt keeps its state in libc's globals: start afresh (glibc reads
     * optind 0 as "reinitialise"), and say what went wrong ourselves.
     * "-" returns scenes in place (code 1), whatever POSIXLY_CORRECT says;
     * ":" tells a missing value from an unknown option. */
    optind = 0;
    opterr = 0;
    while (status == VF_EXIT_OK && (c = getopt_long(argc, argv, "-:h", longs, NULL)) != -1) {
        switch (c) {
        case 1: a->scenes[a->scene_count++] = optarg; break;
        case OPT_SIZE: status = vf_parse_size(optarg, &a->width, &a->height, err, err_size); break;
        case OPT_JOBS: status = parse_long("--jobs", optarg, 1, VF_MAX_JOBS, &a->jobs, err, err_size); break;
        case OPT_ACCEL: status = parse_accel(optarg, &a->methods, err, err_size); break;
        case OPT_METHOD:
            status = cli_method_parse(optarg, &a->methods, err, err_size) == 0 ? VF_EXIT_OK : VF_EXIT_USAGE;
            break;
        case OPT_ALL_METHODS: a->all_methods = 1; break;
        case OPT_SHARD: status = vf_parse_shard(optarg, &a->shard_index, &a->shard_count, err, err_size); break;
        case OPT_MERGE: a->merge_out = optarg; break;
        case OPT_SHADOWS: a->shadows = 1; break;
        case OPT_KEEP: a->keep = 1; break;
        case OPT_VERBOSE: a->verbose = 1; break;
        case OPT_HELP: a->help = 1; break;
        case OPT_REPORT: a->report_dir = optarg; break;
        case OPT_LINK: a->link_report = optarg; break;
        case OPT_THRESHOLDS: a->thresholds = optarg; break;
        case OPT_POVRAY: a->povray = optarg; break;
        case OPT_WORK: a->work_dir = optarg; break;
        case ':':
            snprintf(err, err_size, "'%s' needs a value", argv[optind - 1]);
            status = VF_EXIT_USAGE;
            break;
        default:
            /* optopt: a short option's letter, a long flag's id when it
             * was given "=VALUE", 0 for an unknown long option. */
            if (optopt >= OPT_SIZE) snprintf(err, err_size, "'%s' takes no value", argv[optind - 1]);
            else if (optopt) snprintf(err, err_size, "unknown option '-%c'", optopt);
            else snprintf(err, err_size, "unknown option '%s'", argv[optind - 1]);
            status = VF_EXIT_USAGE;
            break;
        }
    }
    /* After "--": every remaining argument is a scene. */
    if (status == VF_EXIT_OK)
        while (optind < argc) a->scenes[a->scene_count++] = argv[optind++];
    if (status == VF_EXIT_OK && !a->help && a->scene_count == 0) {
        snprintf(err, err_size, a->merge_out ? "--merge-reports: no report folder given" : "no scene given");
        status = VF_EXIT_USAGE;
    }
    return status;
}
