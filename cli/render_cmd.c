/* render_cmd.c -- `durer render`: draw a scene's camera view to image files. */
#include "cli.h"
#include "image.h"
#include "output.h"
#include "progress.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Refused before anything is allocated (documented in the help). */
#define MAX_SIDE 65536L
#define MAX_PIXELS (1L << 26)
#define MAX_GRID 64L                  /* durer_render_options.samples: an n x n grid, n <= 64 */
#define MAX_SPP (MAX_GRID * MAX_GRID) /* --spp counts samples: n * n */
#define MAX_THREADS 1024L
#define DEFAULT_SIDE 512
/* The default output's name when the scene is read from stdin. */
#define STDIN_OUTPUT_STEM "stdin"
/* -o's value that means standard output. */
#define STDOUT_PATH "-"

enum render_key {
    KEY_OUTPUT = CLI_ACCEL + 1,
    KEY_FORMAT,
    KEY_DEPTH,
    KEY_NORMALS,
    KEY_AOV,
    KEY_SIZE,
    KEY_SPP,
    KEY_JITTER,
    KEY_SEED,
    KEY_THREADS,
    KEY_SHADOWS,
    KEY_SRGB,
    KEY_QUIET
};

static const cli_option render_options[] = {
    {NULL, 0, 0, NULL, "outputs (the format follows the extension: {extensions}):", 0},
    {"output", 'o', 1, "OUT",
     "the colour image; - writes it to standard output\n"
     "(with --format).  Default, when no other output is\n"
     "asked for: SCENE's name with .png (.ppm without\n"
     "libpng, or --format's extension) in the current\n"
     "folder; stdin.png for the scene -",
     KEY_OUTPUT},
    {"format", 0, 1, "FORMAT",
     "{formats}: the colour image's format;\n"
     "needed with -o -.  With a file name it must agree\n"
     "with the extension, or gives the format of a name\n"
     "without a known one",
     KEY_FORMAT},
    {"depth", 0, 3, "T0 T1 FILE",
     "the course's depth image: t of the centre ray,\n"
     "mapped linearly so t = T0 is white and t = T1 is\n"
     "black, clamped; misses are black",
     KEY_DEPTH},
    {"normals", 0, 1, "FILE",
     "the course's normal image: |n.x|, |n.y|, |n.z| of\n"
     "the unit geometric normal as R, G, B; misses black",
     KEY_NORMALS},
    {"aov", 0, 1, "FILE.exr",
     "one float OpenEXR with channels R, G, B (colour),\n"
     "Z (t; +inf on a miss), N.x N.y N.z (normal),\n"
     "P.x P.y P.z (hit point; 0 on a miss) and id (UINT\n"
     "object id as `durer info` numbers objects;\n"
     "4294967295 on a miss)",
     KEY_AOV},
    {NULL, 0, 0, NULL, "options:", 0},
    {"size", 0, 1, "W[xH]",
     "image size in pixels (default 512); H defaults to\n"
     "W divided by the camera's aspect, or W.  Each side\n"
     "at most 65536, at most 2^26 pixels in all",
     KEY_SIZE},
    {"spp", 0, 1, "N",
     "samples per pixel, a square number: 1, 4, 9, 16,\n"
     "... up to 4096 (an n x n grid, n = 1..64); default 1",
     KEY_SPP},
    {"jitter", 0, 0, NULL, "jitter samples within their cells (stratified)", KEY_JITTER},
    {"seed", 0, 1, "S", "jitter seed (default 0); renders are deterministic", KEY_SEED},
    {"threads", 0, 1, "N", "worker threads; 0 = every online core (default)", KEY_THREADS},
    {"shadows", 0, 0, NULL, "cast shadow rays", KEY_SHADOWS},
    {"srgb", 0, 0, NULL,
     "8-bit outputs store sRGB-encoded values and say so\n"
     "(PNG sRGB chunk); default is the course's linear,\n"
     "clamped x255 with a gAMA 1.0 chunk",
     KEY_SRGB},
    CLI_OPTION_ACCEL,
    CLI_OPTION_METHOD,
    {"quiet", 0, 0, NULL, "no progress bar and no report", KEY_QUIET},
    CLI_OPTION_HELP,
};

static const cli_command render_command = {
    "render",
    "SCENE [-o OUT] [options]",
    "Render the camera of SCENE (a scene file, docs/scene-format.md; - reads\n"
    "it from standard input, with OBJ paths relative to the current folder).\n",
    render_options,
    sizeof render_options / sizeof render_options[0],
    "\n"
    "Options and SCENE come in any order; -- ends the options (a scene named\n"
    "-x.txt: durer render -- -x.txt).\n"
    "\n"
    "Pixel values: colour is linear.  8-bit files (.png, .ppm) store it clamped\n"
    "to [0,1], times 255, rounded, with no gamma, as the MIT 6.837 course did\n"
    "(--srgb encodes them instead); .pfm and .exr keep linear floats,\n"
    "unclamped.  .pfm rows run bottom-up as the format says; every other\n"
    "format runs top-down.\n"
    "\n"
    "A progress bar is drawn on stderr when stderr is a terminal and the\n"
    "render has taken over a second (DURER_PROGRESS_DELAY=SECONDS changes the\n"
    "delay).  Each file is written to a temporary file beside it and renamed\n"
    "when complete, so a failure never leaves a half-written file.\n"
    "\n" CLI_EXIT_HELP};

typedef enum output_kind { OUTPUT_COLOR, OUTPUT_DEPTH, OUTPUT_NORMALS, OUTPUT_AOV } output_kind;

typedef struct output_job {
    const char *path; /* STDOUT_PATH: standard output (colour only) */
    output_kind kind;
    image_format format;
} output_job;

typedef struct render_args {
    const char *scene;
    output_job jobs[4];
    int job_count;
    char *default_out;  /* owned, when -o was not given */
    long width, height; /* height 0: from the camera's aspect */
    long grid;          /* durer_render_options.samples: sqrt of --spp */
    long threads, seed;
    int jitter, shadows, srgb, quiet;
    cli_methods methods;
    int have_format; /* --format given: format */
    image_format format;
    double t0, t1;
} render_args;

static const char *format_name(image_format format)
{
    const image_format_info *info = image_format_get(format);
    return info ? info->name : "?";
}

static int parse_format(const char *text, image_format *format)
{
    char list[128];
    if (image_format_from_name(text, format) == 0) return CLI_EXIT_OK;
    cli_error("--format: '%s' is not one of %s", text, image_format_list(list, sizeof list, "", ", ", ", ", 0));
    return CLI_EXIT_USAGE;
}

static int is_stdout(const output_job *job) { return strcmp(job->path, STDOUT_PATH) == 0; }

static int add_job(render_args *a, output_kind kind, const char *path)
{
    int k;
    for (k = 0; k < a->job_count; k++) {
        if (a->jobs[k].kind == kind) {
            cli_error("render: that output is given twice ('%s' and '%s')", a->jobs[k].path, path);
            return CLI_EXIT_USAGE;
        }
    }
    a->jobs[a->job_count].path = path;
    a->jobs[a->job_count].kind = kind;
    a->job_count++;
    return CLI_EXIT_OK;
}

static int check_pixels(long width, long height)
{
    if (width * height <= MAX_PIXELS) return CLI_EXIT_OK;
    cli_error("--size: %ldx%ld is more than 2^26 pixels", width, height);
    return CLI_EXIT_INPUT;
}

/* Returns an exit code like cli_parse_long: CLI_EXIT_OK, CLI_EXIT_USAGE if
 * TEXT is not W or WxH, CLI_EXIT_INPUT if it is a size beyond the limits. */
static int parse_size(const char *text, long *width, long *height)
{
    char *x = strpbrk(text, "xX");
    char w[32];
    size_t n = x ? (size_t)(x - text) : strlen(text);
    int status;
    if (n == 0 || n >= sizeof w) {
        cli_error("--size: '%s' is not W or WxH", text);
        return CLI_EXIT_USAGE;
    }
    memcpy(w, text, n);
    w[n] = '\0';
    status = cli_parse_long("--size width", w, 1, MAX_SIDE, width);
    if (status != CLI_EXIT_OK) return status;
    *height = 0;
    if (!x) return CLI_EXIT_OK;
    status = cli_parse_long("--size height", x + 1, 1, MAX_SIDE, height);
    return status != CLI_EXIT_OK ? status : check_pixels(*width, *height);
}

/* --spp counts samples; the library takes the side of their square grid.
 * A count that is not a square is refused rather than rounded, naming the
 * squares either side. */
static int parse_spp(const char *text, long *grid)
{
    long spp, n;
    int status = cli_parse_long("--spp", text, 1, MAX_SPP, &spp);
    if (status != CLI_EXIT_OK) return status;
    for (n = 1; (n + 1) * (n + 1) <= spp; n++) continue;
    if (n * n != spp) {
        cli_error("--spp: %ld is not a square number of samples; the nearest are %ld and %ld", spp, n * n,
                  (n + 1) * (n + 1));
        return CLI_EXIT_INPUT;
    }
    *grid = n;
    return CLI_EXIT_OK;
}

static int take_render_arg(void *user, int key, const char *const *v)
{
    render_args *a = user;
    switch (key) {
    case CLI_OPERAND:
        if (a->scene) return cli_unexpected("render", v[0]);
        a->scene = v[0];
        return CLI_EXIT_OK;
    case KEY_OUTPUT: return add_job(a, OUTPUT_COLOR, v[0]);
    case KEY_FORMAT: a->have_format = 1; return parse_format(v[0], &a->format);
    case KEY_DEPTH:
        if (cli_parse_double("--depth T0", v[0], &a->t0) != 0 || cli_parse_double("--depth T1", v[1], &a->t1) != 0)
            return CLI_EXIT_USAGE;
        if (a->t0 == a->t1) {
            cli_error("--depth: T0 and T1 must differ");
            return CLI_EXIT_USAGE;
        }
        return add_job(a, OUTPUT_DEPTH, v[2]);
    case KEY_NORMALS: return add_job(a, OUTPUT_NORMALS, v[0]);
    case KEY_AOV: return add_job(a, OUTPUT_AOV, v[0]);
    case KEY_SIZE: return parse_size(v[0], &a->width, &a->height);
    case KEY_SPP: return parse_spp(v[0], &a->grid);
    case KEY_SEED: return cli_parse_long("--seed", v[0], 0, 0xFFFFFFFFL, &a->seed);
    case KEY_THREADS: return cli_parse_long("--threads", v[0], 0, MAX_THREADS, &a->threads);
    case CLI_ACCEL:
    case CLI_METHOD: return cli_take_method(key, v[0], &a->methods);
    case KEY_JITTER: a->jitter = 1; return CLI_EXIT_OK;
    case KEY_SHADOWS: a->shadows = 1; return CLI_EXIT_OK;
    case KEY_SRGB: a->srgb = 1; return CLI_EXIT_OK;
    case KEY_QUIET: a->quiet = 1; return CLI_EXIT_OK;
    }
    return CLI_EXIT_USAGE; /* a key without a case: a bug in this file */
}

/* 0 to go on, or an exit code (CLI_EXIT_OK after --help). */
static int parse_args(int argc, char **argv, render_args *a, int *done)
{
    int status = cli_parse(&render_command, argc, argv, take_render_arg, a, done);
    if (status != CLI_EXIT_OK || *done) return status;
    if (!a->scene) {
        cli_error("render: no scene file given (usage: durer render %s)", render_command.synopsis);
        return CLI_EXIT_USAGE;
    }
    return CLI_EXIT_OK;
}

/* SCENE's file name ("stdin" for -), extension replaced by EXT, in the
 * current folder. */
static char *default_output_name(const char *scene, const char *ext)
{
    const char *base = strrchr(scene, '/');
    const char *dot;
    size_t n, e = strlen(ext);
    char *name;
    if (strcmp(scene, CLI_STDIN_SCENE) == 0) scene = STDIN_OUTPUT_STEM;
    base = base ? base + 1 : scene;
    dot = strrchr(base, '.');
    n = dot && dot != base ? (size_t)(dot - base) : strlen(base);
    name = malloc(n + e + 2);
    if (!name) return NULL;
    memcpy(name, base, n);
    name[n] = '.';
    memcpy(name + n + 1, ext, e + 1);
    return name;
}

/* The format of the colour image at job->path, with --format. */
static int color_format(const render_args *a, output_job *job)
{
    image_format by_name;
    int named = image_format_from_path(job->path, &by_name) == 0;
    char list[128];
    if (is_stdout(job)) {
        if (!a->have_format) {
            cli_error("-o -: give the format of standard output with --format %s",
                      image_format_list(list, sizeof list, "", ", ", " or ", 0));
            return CLI_EXIT_USAGE;
        }
        job->format = a->format;
    } else if (a->have_format && named && by_name != a->format) {
        cli_error("-o %s: --format %s does not match the extension", job->path, format_name(a->format));
        return CLI_EXIT_USAGE;
    } else if (a->have_format) {
        job->format = a->format;
    } else if (named) {
        job->format = by_name;
    } else {
        cli_error("%s: unknown image format; use %s (or --format)", job->path,
                  image_format_list(list, sizeof list, ".", ", ", " or ", 0));
        return CLI_EXIT_USAGE;
    }
    return CLI_EXIT_OK;
}

/* Usage and output checks that need no scene: formats, folders. */
static int check_outputs(render_args *a)
{
    int k, has_color = 0;
    if (a->job_count == 0) {
        const char *ext = format_name(a->have_format ? a->format : image_format_default());
        a->default_out = default_output_name(a->scene, ext);
        if (!a->default_out) {
            cli_error("out of memory");
            return CLI_EXIT_OUTPUT;
        }
        add_job(a, OUTPUT_COLOR, a->default_out);
    }
    for (k = 0; k < a->job_count; k++) {
        output_job *job = &a->jobs[k];
        const char *package;
        char list[128];
        if (job->kind == OUTPUT_COLOR) {
            int status = color_format(a, job);
            if (status != CLI_EXIT_OK) return status;
            has_color = 1;
        } else if (is_stdout(job)) {
            cli_error("render: only the colour image (-o -) can go to standard output");
            return CLI_EXIT_USAGE;
        } else if (image_format_from_path(job->path, &job->format) != 0) {
            cli_error("%s: unknown image format; use %s", job->path,
                      image_format_list(list, sizeof list, ".", ", ", " or ", 0));
            return CLI_EXIT_USAGE;
        }
        if (job->kind == OUTPUT_AOV && job->format != IMAGE_EXR) {
            cli_error("--aov %s: the AOV file must be .exr", job->path);
            return CLI_EXIT_USAGE;
        }
        package = image_format_missing_package(job->format);
        if (package) {
            cli_error("%s: this durer was built without %s output; install the Debian package %s and rebuild "
                      "(formats built in: %s)",
                      job->path, image_format_get(job->format)->title, package,
                      image_format_list(list, sizeof list, "", " ", " ", 1));
            return CLI_EXIT_OUTPUT;
        }
        if (!is_stdout(job) && staged_check_folder(job->path) != 0) return CLI_EXIT_OUTPUT;
    }
    if (a->have_format && !has_color) {
        cli_error("render: --format is the colour image's format, but no -o is given");
        return CLI_EXIT_USAGE;
    }
    return CLI_EXIT_OK;
}

typedef struct render_buffers {
    durer_framebuffer fb;
    float *rgb; /* scratch for depth and normal images */
} render_buffers;

static int wants(const render_args *a, output_kind kind)
{
    int k;
    for (k = 0; k < a->job_count; k++)
        if (a->jobs[k].kind == kind || a->jobs[k].kind == OUTPUT_AOV) return 1;
    return 0;
}

static void free_buffers(render_buffers *b)
{
    free(b->fb.color);
    free(b->fb.depth);
    free(b->fb.normal);
    free(b->fb.object_id);
    free(b->fb.position);
    free(b->rgb);
}

/* Only the buffers some output needs. */
static int alloc_buffers(const render_args *a, render_buffers *b)
{
    size_t n = (size_t)a->width * (size_t)a->height;
    int aov = 0, k, ok = 1;
    for (k = 0; k < a->job_count; k++) aov |= a->jobs[k].kind == OUTPUT_AOV;
    memset(b, 0, sizeof *b);
    b->fb.width = (int)a->width;
    b->fb.height = (int)a->height;
    if (wants(a, OUTPUT_COLOR)) ok &= (b->fb.color = malloc(n * 3 * sizeof(float))) != NULL;
    if (wants(a, OUTPUT_DEPTH)) ok &= (b->fb.depth = malloc(n * sizeof(double))) != NULL;
    if (wants(a, OUTPUT_NORMALS)) ok &= (b->fb.normal = malloc(n * 3 * sizeof(double))) != NULL;
    if (aov) {
        ok &= (b->fb.object_id = malloc(n * sizeof(uint32_t))) != NULL;
        ok &= (b->fb.position = malloc(n * 3 * sizeof(double))) != NULL;
    }
    for (k = 0; k < a->job_count; k++)
        if (a->jobs[k].kind == OUTPUT_DEPTH || a->jobs[k].kind == OUTPUT_NORMALS) {
            ok &= (b->rgb = malloc(n * 3 * sizeof(float))) != NULL;
            break;
        }
    if (!ok) {
        cli_error("out of memory for a %ldx%ld image", a->width, a->height);
        free_buffers(b);
        return -1;
    }
    return 0;
}

static float clamp01(double v) { return (float)(v > 0 ? (v < 1 ? v : 1) : 0); }

/* The course's depth image: t0 white, t1 black, clamped (misses: t = inf, black). */
static void make_depth_image(const render_args *a, const render_buffers *b)
{
    size_t n = (size_t)a->width * (size_t)a->height, p;
    for (p = 0; p < n; p++) {
        double t = b->fb.depth[p];
        float g = isinf(t) ? 0.0f : clamp01(1.0 - (t - a->t0) / (a->t1 - a->t0));
        b->rgb[3 * p] = b->rgb[3 * p + 1] = b->rgb[3 * p + 2] = g;
    }
}

/* The course's normal image: |n| per component (misses have n = 0). */
static void make_normal_image(const render_args *a, const render_buffers *b)
{
    size_t n = (size_t)a->width * (size_t)a->height * 3, k;
    for (k = 0; k < n; k++) b->rgb[k] = (float)fabs(b->fb.normal[k]);
}

static int write_job(const render_args *a, const render_buffers *b, const output_job *job, FILE *f, char *err,
                     size_t err_size)
{
    image_rgb image;
    memset(&image, 0, sizeof image); /* every field, whatever image.h adds */
    image.width = (int)a->width;
    image.height = (int)a->height;
    image.srgb = a->srgb;
    switch (job->kind) {
    case OUTPUT_COLOR: image.rgb = b->fb.color; break;
    case OUTPUT_DEPTH:
        make_depth_image(a, b);
        image.rgb = b->rgb;
        break;
    case OUTPUT_NORMALS:
        make_normal_image(a, b);
        image.rgb = b->rgb;
        break;
    case OUTPUT_AOV: {
        const durer_framebuffer *fb = &b->fb;
        const image_channel channels[11] = {
            {"R", IMAGE_SOURCE_FLOAT, fb->color, 3},           {"G", IMAGE_SOURCE_FLOAT, fb->color + 1, 3},
            {"B", IMAGE_SOURCE_FLOAT, fb->color + 2, 3},       {"Z", IMAGE_SOURCE_DOUBLE, fb->depth, 1},
            {"N.x", IMAGE_SOURCE_DOUBLE, fb->normal, 3},       {"N.y", IMAGE_SOURCE_DOUBLE, fb->normal + 1, 3},
            {"N.z", IMAGE_SOURCE_DOUBLE, fb->normal + 2, 3},   {"P.x", IMAGE_SOURCE_DOUBLE, fb->position, 3},
            {"P.y", IMAGE_SOURCE_DOUBLE, fb->position + 1, 3}, {"P.z", IMAGE_SOURCE_DOUBLE, fb->position + 2, 3},
            {"id", IMAGE_SOURCE_UINT32, fb->object_id, 1}};
        return image_write_exr(f, image.width, image.height, channels, 11, err, err_size);
    }
    }
    return image_write_rgb(f, job->format, &image, err, err_size);
}

/* The colour image on standard output, flushed.  Bytes go straight to
 * stdout, except OpenEXR's: its writer seeks back to fill in its offset
 * table, which a pipe cannot, so they are staged in an anonymous file. */
static int write_stdout(const render_args *a, const render_buffers *b, const output_job *job)
{
    char err[512];
    FILE *f = stdout;
    int failed;
    err[0] = '\0';
    if (job->format == IMAGE_EXR && (f = tmpfile()) == NULL) {
        cli_error("cannot write standard output: a temporary file for the EXR: %s", strerror(errno));
        return CLI_EXIT_OUTPUT;
    }
    failed = write_job(a, b, job, f, err, sizeof err) != 0;
    if (!failed && f != stdout) {
        char buf[65536];
        size_t got;
        rewind(f);
        while (!failed && (got = fread(buf, 1, sizeof buf, f)) > 0) failed = fwrite(buf, 1, got, stdout) != got;
        failed |= ferror(f) != 0;
    }
    if (f != stdout) fclose(f);
    if (fflush(stdout) != 0 || ferror(stdout)) failed = 1;
    if (failed) {
        cli_error("cannot write standard output: %s", err[0] ? err : strerror(errno ? errno : EIO));
        return CLI_EXIT_OUTPUT;
    }
    return CLI_EXIT_OK;
}

/* Write every file output to its temporary, then standard output's, then
 * publish the files: all of them or none. */
static int write_outputs(const render_args *a, const render_buffers *b)
{
    staged_file staged[4];
    int opened[4] = {0, 0, 0, 0};
    char err[512];
    int k, status = CLI_EXIT_OK;
    for (k = 0; k < a->job_count && status == CLI_EXIT_OK; k++) {
        if (is_stdout(&a->jobs[k])) continue;
        if (staged_open(&staged[k], a->jobs[k].path) != 0) {
            status = CLI_EXIT_OUTPUT;
            break;
        }
        opened[k] = 1;
        err[0] = '\0';
        if (write_job(a, b, &a->jobs[k], staged[k].f, err, sizeof err) != 0) {
            cli_error("cannot write %s: %s", a->jobs[k].path, err);
            status = CLI_EXIT_OUTPUT;
        } else if (staged_close(&staged[k]) != 0) {
            status = CLI_EXIT_OUTPUT;
        }
    }
    for (k = 0; k < a->job_count && status == CLI_EXIT_OK; k++)
        if (is_stdout(&a->jobs[k])) status = write_stdout(a, b, &a->jobs[k]);
    for (k = 0; k < a->job_count; k++) {
        if (!opened[k]) continue;
        if (status == CLI_EXIT_OK && staged_publish(&staged[k]) != 0) {
            int j;
            status = CLI_EXIT_OUTPUT;
            for (j = 0; j < k; j++)
                if (opened[j]) remove(a->jobs[j].path); /* all outputs or none */
        }
        staged_discard(&staged[k]);
    }
    return status;
}

/* The image height: given, or from the camera's aspect, or square.  An
 * exit code: a size beyond the limits is refused input, as with --size WxH. */
static int settle_size(render_args *a, const durer_camera *camera)
{
    if (a->height == 0) {
        double h = camera->aspect > 0 ? floor((double)a->width / camera->aspect + 0.5) : (double)a->width;
        if (h < 1) h = 1;
        if (h > (double)MAX_SIDE) {
            cli_error("--size: a width of %ld at the camera's aspect %g makes the height over %ld", a->width,
                      camera->aspect, MAX_SIDE);
            return CLI_EXIT_INPUT;
        }
        a->height = (long)h;
    }
    return check_pixels(a->width, a->height);
}

static int render_scene(render_args *a)
{
    durer_scene *scene = NULL;
    durer_camera camera;
    durer_render_options options;
    render_buffers buffers;
    progress_bar bar;
    durer_status st;
    int status = cli_open_scene(a->scene, &a->methods, &scene);
    if (status != CLI_EXIT_OK) return status;
    if (durer_scene_get_camera(scene, &camera) != DURER_OK) {
        cli_error("%s: the scene has no camera", cli_scene_name(a->scene));
        durer_scene_free(scene);
        return CLI_EXIT_INPUT;
    }
    status = settle_size(a, &camera);
    if (status != CLI_EXIT_OK) {
        durer_scene_free(scene);
        return status;
    }
    if (alloc_buffers(a, &buffers) != 0) {
        durer_scene_free(scene);
        return CLI_EXIT_OUTPUT;
    }
    durer_render_options_default(&options);
    options.samples = (int)a->grid;
    options.jitter = a->jitter;
    options.seed = (uint32_t)a->seed;
    options.threads = (int)a->threads;
    options.shadows = a->shadows;
    options.progress = progress_update;
    options.progress_user = &bar;
    progress_start(&bar, a->quiet);
    progress_set_total(&bar, (double)a->width * (double)a->height);
    st = durer_render(scene, &camera, &options, &buffers.fb);
    progress_finish(&bar);
    if (st != DURER_OK) {
        const char *msg = durer_scene_error(scene);
        cli_error("render failed: %s", msg[0] ? msg : durer_status_string(st));
        status = CLI_EXIT_INPUT;
    } else {
        status = write_outputs(a, &buffers);
    }
    if (status == CLI_EXIT_OK && !a->quiet) {
        int k;
        for (k = 0; k < a->job_count; k++)
            fprintf(stderr, "durer: wrote %s (%ldx%ld, %.2f s)\n",
                    is_stdout(&a->jobs[k]) ? "standard output" : a->jobs[k].path, a->width, a->height,
                    progress_now() - bar.start);
    }
    free_buffers(&buffers);
    durer_scene_free(scene);
    return status;
}

int cli_render(int argc, char **argv)
{
    render_args a;
    int done, status;
    memset(&a, 0, sizeof a);
    a.width = DEFAULT_SIDE;
    a.grid = 1;
    cli_methods_init(&a.methods);
    status = parse_args(argc, argv, &a, &done);
    if (status == CLI_EXIT_OK && !done) status = check_outputs(&a);
    if (status == CLI_EXIT_OK && !done) status = render_scene(&a);
    free(a.default_out);
    return status;
}
