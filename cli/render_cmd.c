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
#define MAX_PIXELS (1L << 28) /* 16384^2: memory is one band's; this bounds the time and the file */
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
    KEY_PIXELBOUNDS,
    KEY_CROPWINDOW,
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
     "at most 65536, at most 2^28 pixels in all",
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
    {"pixelbounds", 0, 1, "X0,X1,Y0,Y1",
     "render only the pixels X0 <= x < X1, Y0 <= y < Y1\n"
     "of the image (pbrt's order), each bit-identical to\n"
     "the whole render's; the outputs hold just them, and\n"
     "an EXR says where they sit (data and display\n"
     "windows) for durer merge",
     KEY_PIXELBOUNDS},
    {"cropwindow", 0, 1, "X0,X1,Y0,Y1",
     "the same in fractions of the image in [0,1],\n"
     "rounded up to pixels as pbrt does",
     KEY_CROPWINDOW},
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

typedef enum bounds_kind { BOUNDS_NONE, BOUNDS_PIXELS, BOUNDS_CROP } bounds_kind;

typedef struct render_args {
    const char *scene;
    bounds_kind bounds;
    long pixel_bounds[4];  /* x0, x1, y0, y1 */
    double crop_window[4]; /* the same in [0,1] */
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
    cli_error("--size: %ldx%ld is more than 2^28 pixels", width, height);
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

/* Four comma-separated values X0,X1,Y0,Y1 with X0 < X1 and Y0 < Y1:
 * integers >= 0 (pixels), or else fractions in [0,1]. */
static int parse_bounds(render_args *a, bounds_kind kind, const char *option, const char *text)
{
    char copy[128], *part, *rest;
    double v[4];
    int k;
    if (a->bounds != BOUNDS_NONE) {
        cli_error("%s: give --pixelbounds or --cropwindow, once", option);
        return CLI_EXIT_USAGE;
    }
    if (strlen(text) >= sizeof copy) {
        cli_error("%s: '%s' is not X0,X1,Y0,Y1", option, text);
        return CLI_EXIT_USAGE;
    }
    strcpy(copy, text);
    for (k = 0, rest = copy; k < 4; k++) {
        int status;
        part = rest;
        rest = strchr(part, ',');
        if ((rest == NULL) != (k == 3)) {
            cli_error("%s: '%s' is not X0,X1,Y0,Y1", option, text);
            return CLI_EXIT_USAGE;
        }
        if (rest) *rest++ = '\0';
        if (kind == BOUNDS_PIXELS) {
            status = cli_parse_long(option, part, 0, MAX_SIDE, &a->pixel_bounds[k]);
            v[k] = (double)a->pixel_bounds[k];
        } else {
            status = cli_parse_double(option, part, &v[k]) == 0 ? CLI_EXIT_OK : CLI_EXIT_USAGE;
            if (status == CLI_EXIT_OK && !(v[k] >= 0 && v[k] <= 1)) {
                cli_error("%s: %s is not in [0,1]", option, part);
                status = CLI_EXIT_INPUT;
            }
            a->crop_window[k] = v[k];
        }
        if (status != CLI_EXIT_OK) return status;
    }
    if (!(v[0] < v[1] && v[2] < v[3])) {
        cli_error("%s: '%s' needs X0 < X1 and Y0 < Y1", option, text);
        return CLI_EXIT_INPUT;
    }
    a->bounds = kind;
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
    case KEY_PIXELBOUNDS: return parse_bounds(a, BOUNDS_PIXELS, "--pixelbounds", v[0]);
    case KEY_CROPWINDOW: return parse_bounds(a, BOUNDS_CROP, "--cropwindow", v[0]);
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

/* Rows rendered and written at a time: about this many pixels, in whole
 * 16-row steps (OpenEXR's ZIP chunk), so that memory is bounded by the
 * band, not the image. */
#define BAND_PIXELS (1L << 20)
#define BAND_STEP 16

/* The pixels this run renders and writes: the region, and the rows of a
 * band. */
typedef struct render_plan {
    int x0, x1, y0, y1;
    int band_lines;
    int tile; /* --pixelbounds or --cropwindow given: the outputs are a tile */
    char scene_hash[64], options[512]; /* a tile's header attributes */
} render_plan;

static int plan_width(const render_plan *p) { return p->x1 - p->x0; }
static int plan_height(const render_plan *p) { return p->y1 - p->y0; }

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

/* Only the buffers some output needs, for one band. */
static int alloc_buffers(const render_args *a, const render_plan *plan, render_buffers *b)
{
    size_t n = (size_t)plan_width(plan) * (size_t)plan->band_lines;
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
        cli_error("out of memory for a band of %dx%d pixels", plan_width(plan), plan->band_lines);
        free_buffers(b);
        return -1;
    }
    return 0;
}

static float clamp01(double v) { return (float)(v > 0 ? (v < 1 ? v : 1) : 0); }

/* The course's depth image: t0 white, t1 black, clamped (misses: t = inf, black). */
static void make_depth_image(const render_args *a, const render_buffers *b, size_t n)
{
    size_t p;
    for (p = 0; p < n; p++) {
        double t = b->fb.depth[p];
        float g = isinf(t) ? 0.0f : clamp01(1.0 - (t - a->t0) / (a->t1 - a->t0));
        b->rgb[3 * p] = b->rgb[3 * p + 1] = b->rgb[3 * p + 2] = g;
    }
}

/* The course's normal image: |n| per component (misses have n = 0). */
static void make_normal_image(const render_buffers *b, size_t n)
{
    size_t k;
    for (k = 0; k < 3 * n; k++) b->rgb[k] = (float)fabs(b->fb.normal[k]);
}

#define AOV_CHANNELS 11
#define MAX_CHANNELS AOV_CHANNELS

/* A job's channels over the band buffers (their data at the band's first
 * pixel); returns how many. */
static int job_channels(const output_job *job, const render_buffers *b, image_channel *ch)
{
    const durer_framebuffer *fb = &b->fb;
    const float *rgb = job->kind == OUTPUT_COLOR ? fb->color : b->rgb;
    if (job->kind == OUTPUT_AOV) {
        const image_channel aov[AOV_CHANNELS] = {
            {"R", IMAGE_SOURCE_FLOAT, fb->color, 3},           {"G", IMAGE_SOURCE_FLOAT, fb->color + 1, 3},
            {"B", IMAGE_SOURCE_FLOAT, fb->color + 2, 3},       {"Z", IMAGE_SOURCE_DOUBLE, fb->depth, 1},
            {"N.x", IMAGE_SOURCE_DOUBLE, fb->normal, 3},       {"N.y", IMAGE_SOURCE_DOUBLE, fb->normal + 1, 3},
            {"N.z", IMAGE_SOURCE_DOUBLE, fb->normal + 2, 3},   {"P.x", IMAGE_SOURCE_DOUBLE, fb->position, 3},
            {"P.y", IMAGE_SOURCE_DOUBLE, fb->position + 1, 3}, {"P.z", IMAGE_SOURCE_DOUBLE, fb->position + 2, 3},
            {"id", IMAGE_SOURCE_UINT32, fb->object_id, 1}};
        memcpy(ch, aov, sizeof aov);
        return AOV_CHANNELS;
    } else {
        const image_channel three[3] = {{"R", IMAGE_SOURCE_FLOAT, rgb, 3},
                                        {"G", IMAGE_SOURCE_FLOAT, rgb + 1, 3},
                                        {"B", IMAGE_SOURCE_FLOAT, rgb + 2, 3}};
        memcpy(ch, three, sizeof three);
        return 3;
    }
}

/* One output being written: its staged file (or standard output, through
 * a temporary file when the format seeks), and its writer. */
typedef struct open_output {
    staged_file staged;
    int opened;
    FILE *f;
    image_writer *writer;
    char err[512];
} open_output;

static const char *job_name(const output_job *job) { return is_stdout(job) ? "standard output" : job->path; }

static int open_job(const render_args *a, const render_plan *plan, const render_buffers *b, const output_job *job,
                    open_output *out)
{
    image_channel channels[MAX_CHANNELS];
    const image_attribute attributes[2] = {{IMAGE_ATTRIBUTE_SCENE, plan->scene_hash},
                                               {IMAGE_ATTRIBUTE_OPTIONS, plan->options}};
    image_layout layout;
    memset(&layout, 0, sizeof layout);
    layout.width = plan_width(plan);
    layout.height = plan_height(plan);
    if (plan->tile) {
        layout.x0 = plan->x0;
        layout.y0 = plan->y0;
        layout.full_width = (int)a->width;
        layout.full_height = (int)a->height;
        layout.attributes = attributes;
        layout.attribute_count = 2;
    }
    layout.srgb = a->srgb;
    layout.channel_count = job_channels(job, b, channels);
    layout.channels = channels;
    out->err[0] = '\0';
    if (!is_stdout(job)) {
        if (staged_open(&out->staged, job->path) != 0) return CLI_EXIT_OUTPUT;
        out->opened = 1;
        out->f = out->staged.f;
    } else if (image_format_get(job->format)->seeks) {
        if ((out->f = tmpfile()) == NULL) {
            cli_error("cannot write standard output: a temporary file for the %s: %s",
                      image_format_get(job->format)->title, strerror(errno));
            return CLI_EXIT_OUTPUT;
        }
    } else {
        out->f = stdout;
    }
    out->writer = image_writer_begin(out->f, job->format, &layout, out->err, sizeof out->err);
    if (!out->writer) {
        cli_error("cannot write %s: %s", job_name(job), out->err);
        return CLI_EXIT_OUTPUT;
    }
    return CLI_EXIT_OK;
}

static int write_band(const render_args *a, const render_buffers *b, int lines, open_output *outs)
{
    int k;
    for (k = 0; k < a->job_count; k++) {
        const output_job *job = &a->jobs[k];
        image_channel channels[MAX_CHANNELS];
        size_t pixels = (size_t)lines * (size_t)(outs[k].writer->layout.width);
        if (job->kind == OUTPUT_DEPTH) make_depth_image(a, b, pixels);
        if (job->kind == OUTPUT_NORMALS) make_normal_image(b, pixels);
        job_channels(job, b, channels);
        if (image_writer_rows(outs[k].writer, channels, lines) != 0) {
            cli_error("cannot write %s: %s", job_name(job), outs[k].err);
            return CLI_EXIT_OUTPUT;
        }
    }
    return CLI_EXIT_OK;
}

/* Standard output's temporary file copied out. */
static int copy_to_stdout(FILE *f)
{
    char buf[65536];
    size_t got;
    int failed = 0;
    rewind(f);
    while (!failed && (got = fread(buf, 1, sizeof buf, f)) > 0) failed = fwrite(buf, 1, got, stdout) != got;
    return failed || ferror(f) ? -1 : 0;
}

/* Finish every writer, then standard output, then publish the files: all
 * of them or none (status is the run's so far: anything but OK discards
 * them). */
static int close_outputs(const render_args *a, open_output *outs, int status)
{
    int k;
    for (k = 0; k < a->job_count; k++) {
        const output_job *job = &a->jobs[k];
        if (outs[k].writer && image_writer_end(outs[k].writer) != 0 && status == CLI_EXIT_OK) {
            cli_error("cannot write %s: %s", job_name(job), outs[k].err);
            status = CLI_EXIT_OUTPUT;
        }
        outs[k].writer = NULL;
        if (outs[k].opened && status == CLI_EXIT_OK && staged_close(&outs[k].staged) != 0) status = CLI_EXIT_OUTPUT;
    }
    for (k = 0; k < a->job_count; k++) {
        if (!is_stdout(&a->jobs[k]) || !outs[k].f) continue;
        if (status == CLI_EXIT_OK && outs[k].f != stdout && copy_to_stdout(outs[k].f) != 0) status = CLI_EXIT_OUTPUT;
        if (outs[k].f != stdout) fclose(outs[k].f);
        if (fflush(stdout) != 0 || ferror(stdout)) status = CLI_EXIT_OUTPUT;
        if (status == CLI_EXIT_OUTPUT && outs[k].err[0] == '\0')
            cli_error("cannot write standard output: %s", strerror(errno ? errno : EIO));
    }
    for (k = 0; k < a->job_count; k++) {
        if (!outs[k].opened) continue;
        if (status == CLI_EXIT_OK && staged_publish(&outs[k].staged) != 0) {
            int j;
            status = CLI_EXIT_OUTPUT;
            for (j = 0; j < k; j++)
                if (outs[j].opened) remove(a->jobs[j].path); /* all outputs or none */
        }
        staged_discard(&outs[k].staged);
    }
    return status;
}

/* Progress over the whole run from each band's own fractions. */
typedef struct band_progress {
    progress_bar *bar;
    double done, band, total; /* pixels */
} band_progress;

static void band_progress_update(void *user, double fraction)
{
    band_progress *p = user;
    progress_update(p->bar, (p->done + fraction * p->band) / p->total);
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

/* The region (--pixelbounds, --cropwindow with pbrt's rounding up, or the
 * whole image), a band's rows, and a tile's header attributes.  An exit
 * code: bounds outside the image are refused input. */
static int settle_plan(const render_args *a, const durer_scene *scene, uint64_t scene_hash, render_plan *p)
{
    char methods[256];
    memset(p, 0, sizeof *p);
    p->x1 = (int)a->width;
    p->y1 = (int)a->height;
    if (a->bounds == BOUNDS_PIXELS) {
        p->x0 = (int)a->pixel_bounds[0];
        p->x1 = (int)a->pixel_bounds[1];
        p->y0 = (int)a->pixel_bounds[2];
        p->y1 = (int)a->pixel_bounds[3];
        if (a->pixel_bounds[1] > a->width || a->pixel_bounds[3] > a->height) {
            cli_error("--pixelbounds: %ld,%ld,%ld,%ld leaves the %ldx%ld image", a->pixel_bounds[0],
                      a->pixel_bounds[1], a->pixel_bounds[2], a->pixel_bounds[3], a->width, a->height);
            return CLI_EXIT_INPUT;
        }
    } else if (a->bounds == BOUNDS_CROP) {
        p->x0 = (int)ceil(a->crop_window[0] * (double)a->width);
        p->x1 = (int)ceil(a->crop_window[1] * (double)a->width);
        p->y0 = (int)ceil(a->crop_window[2] * (double)a->height);
        p->y1 = (int)ceil(a->crop_window[3] * (double)a->height);
        if (p->x0 >= p->x1 || p->y0 >= p->y1) {
            cli_error("--cropwindow: %g,%g,%g,%g holds no pixel of the %ldx%ld image", a->crop_window[0],
                      a->crop_window[1], a->crop_window[2], a->crop_window[3], a->width, a->height);
            return CLI_EXIT_INPUT;
        }
    }
    p->tile = a->bounds != BOUNDS_NONE;
    p->band_lines = (int)(BAND_PIXELS / plan_width(p)) / BAND_STEP * BAND_STEP;
    if (p->band_lines < BAND_STEP) p->band_lines = BAND_STEP;
    if (p->band_lines > plan_height(p)) p->band_lines = plan_height(p);
    snprintf(p->scene_hash, sizeof p->scene_hash, "fnv1a64:%016llx", (unsigned long long)scene_hash);
    /* The methods change answers, so tiles made with other ones must not merge. */
    snprintf(p->options, sizeof p->options, "durer %s; size %ldx%ld; spp %ld; jitter %d; seed %ld; shadows %d; %s",
             durer_version(), a->width, a->height, a->grid * a->grid, a->jitter, a->seed, a->shadows,
             cli_methods_in_force(scene, methods, sizeof methods));
    return CLI_EXIT_OK;
}

/* Render the plan band by band, each band written to every output as it
 * completes. */
static int render_bands(const render_args *a, const durer_scene *scene, const durer_camera *camera,
                        const render_plan *plan, progress_bar *bar)
{
    open_output outs[4];
    render_buffers buffers;
    durer_render_options options;
    band_progress progress;
    int status = CLI_EXIT_OK, k, y;
    memset(outs, 0, sizeof outs);
    if (alloc_buffers(a, plan, &buffers) != 0) return CLI_EXIT_OUTPUT;
    for (k = 0; k < a->job_count && status == CLI_EXIT_OK; k++) status = open_job(a, plan, &buffers, &a->jobs[k], &outs[k]);
    durer_render_options_default(&options);
    options.samples = (int)a->grid;
    options.jitter = a->jitter;
    options.seed = (uint32_t)a->seed;
    options.threads = (int)a->threads;
    options.shadows = a->shadows;
    options.progress = band_progress_update;
    options.progress_user = &progress;
    progress.bar = bar;
    progress.done = 0;
    progress.total = (double)plan_width(plan) * plan_height(plan);
    for (y = plan->y0; y < plan->y1 && status == CLI_EXIT_OK; y += plan->band_lines) {
        int lines = plan->y1 - y < plan->band_lines ? plan->y1 - y : plan->band_lines;
        durer_status st;
        options.region.x0 = plan->x0;
        options.region.x1 = plan->x1;
        options.region.y0 = y;
        options.region.y1 = y + lines;
        progress.band = (double)plan_width(plan) * lines;
        st = durer_render(scene, camera, &options, &buffers.fb);
        progress.done += progress.band;
        if (st != DURER_OK) {
            const char *msg = durer_scene_error(scene);
            cli_error("render failed: %s", msg[0] ? msg : durer_status_string(st));
            status = CLI_EXIT_INPUT;
        } else {
            status = write_band(a, &buffers, lines, outs);
        }
    }
    progress_finish(bar);
    status = close_outputs(a, outs, status);
    free_buffers(&buffers);
    return status;
}

static int render_scene(render_args *a)
{
    durer_scene *scene = NULL;
    durer_camera camera;
    render_plan plan;
    progress_bar bar;
    uint64_t scene_hash = 0;
    int status = cli_open_scene_hashed(a->scene, &a->methods, &scene, &scene_hash);
    if (status != CLI_EXIT_OK) return status;
    if (durer_scene_get_camera(scene, &camera) != DURER_OK) {
        cli_error("%s: the scene has no camera", cli_scene_name(a->scene));
        durer_scene_free(scene);
        return CLI_EXIT_INPUT;
    }
    status = settle_size(a, &camera);
    if (status == CLI_EXIT_OK) status = settle_plan(a, scene, scene_hash, &plan);
    if (status != CLI_EXIT_OK) {
        durer_scene_free(scene);
        return status;
    }
    progress_start(&bar, a->quiet);
    progress_set_total(&bar, (double)plan_width(&plan) * (double)plan_height(&plan));
    status = render_bands(a, scene, &camera, &plan, &bar);
    if (status == CLI_EXIT_OK && !a->quiet) {
        int k;
        for (k = 0; k < a->job_count; k++)
            fprintf(stderr, "durer: wrote %s (%dx%d, %.2f s)\n", job_name(&a->jobs[k]), plan_width(&plan),
                    plan_height(&plan), progress_now() - bar.start);
    }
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
