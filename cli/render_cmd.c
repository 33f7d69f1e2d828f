/* render_cmd.c -- `durer render`: draw a scene's camera view to image files. */
#include "cli.h"
#include "image.h"
#include "output.h"
#include "progress.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Refused before anything is allocated (documented in the help). */
#define MAX_SIDE 65536L
#define MAX_PIXELS (1L << 26)
#define MAX_SAMPLES 64L
#define MAX_THREADS 1024L
#define DEFAULT_SIDE 512

static const char render_help[] =
    "usage: durer render SCENE [-o OUT] [options]\n"
    "\n"
    "Render the camera of SCENE (a scene file, docs/scene-format.md).\n"
    "\n"
    "outputs (the format follows the extension: .png, .ppm, .pfm, .exr):\n"
    "  -o, --output OUT      the colour image; default SCENE's name with .png\n"
    "                        (.ppm without libpng) in the current folder, when\n"
    "                        no other output is asked for\n"
    "  --depth T0 T1 FILE    the course's depth image: t of the centre ray,\n"
    "                        mapped linearly so t = T0 is white and t = T1 is\n"
    "                        black, clamped; misses are black\n"
    "  --normals FILE        the course's normal image: |n.x|, |n.y|, |n.z| of\n"
    "                        the unit geometric normal as R, G, B; misses black\n"
    "  --aov FILE.exr        one float OpenEXR with channels R, G, B (colour),\n"
    "                        Z (t; +inf on a miss), N.x N.y N.z (normal),\n"
    "                        P.x P.y P.z (hit point; 0 on a miss) and id (UINT\n"
    "                        object id as `durer info` numbers objects;\n"
    "                        4294967295 on a miss)\n"
    "\n"
    "options:\n"
    "  --size W[xH]          image size in pixels (default 512); H defaults to\n"
    "                        W divided by the camera's aspect, or W.  Each side\n"
    "                        at most 65536, at most 2^26 pixels in all\n"
    "  --spp N               N x N samples per pixel, 1..64 (default 1)\n"
    "  --jitter              jitter samples within their cells (stratified)\n"
    "  --seed S              jitter seed (default 0); renders are deterministic\n"
    "  --threads N           worker threads; 0 = every online core (default)\n"
    "  --shadows             cast shadow rays\n"
    "  --accel KIND          none, bvh, grid or auto (default auto)\n"
    "  --quiet               no progress bar and no report\n"
    "  -h, --help            this help\n"
    "\n"
    "Pixel values: colour is linear.  8-bit files (.png, .ppm) store it clamped\n"
    "to [0,1], times 255, rounded, with no gamma, as the MIT 6.837 course did;\n"
    ".pfm and .exr keep linear floats, unclamped.  .pfm rows run bottom-up as\n"
    "the format says; every other format runs top-down.\n"
    "\n"
    "A progress bar is drawn on stderr when stderr is a terminal and the\n"
    "render has taken over a second (DURER_PROGRESS_DELAY=SECONDS changes the\n"
    "delay).  Each file is written to a temporary file beside it and renamed\n"
    "when complete, so a failure never leaves a half-written file.\n"
    "\n"
    "exit status: 0 ok, 1 usage error, 2 scene error or a value beyond its limit,\n"
    "3 output error\n";

typedef enum output_kind { OUTPUT_COLOR, OUTPUT_DEPTH, OUTPUT_NORMALS, OUTPUT_AOV } output_kind;

typedef struct output_job {
    const char *path;
    output_kind kind;
    image_format format;
} output_job;

typedef struct render_args {
    const char *scene;
    output_job jobs[4];
    int job_count;
    char *default_out; /* owned, when -o was not given */
    long width, height; /* height 0: from the camera's aspect */
    long spp, threads, seed;
    int jitter, shadows, quiet, accel;
    double t0, t1;
} render_args;

static int add_job(render_args *a, output_kind kind, const char *path)
{
    int k;
    for (k = 0; k < a->job_count; k++) {
        if (a->jobs[k].kind == kind) {
            cli_error("render: that output is given twice ('%s' and '%s')", a->jobs[k].path, path);
            return -1;
        }
    }
    a->jobs[a->job_count].path = path;
    a->jobs[a->job_count].kind = kind;
    a->job_count++;
    return 0;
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

/* 0 to go on, or an exit code (CLI_EXIT_OK after --help). */
static int parse_args(int argc, char **argv, render_args *a, int *done)
{
    int i, r, status;
    const char *v;
    *done = 0;
    for (i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0) {
            fputs(render_help, stdout);
            *done = 1;
            return CLI_EXIT_OK;
        } else if (strcmp(arg, "--jitter") == 0) {
            a->jitter = 1;
        } else if (strcmp(arg, "--shadows") == 0) {
            a->shadows = 1;
        } else if (strcmp(arg, "--quiet") == 0) {
            a->quiet = 1;
        } else if (strcmp(arg, "--depth") == 0) {
            if (i + 3 >= argc) {
                cli_error("--depth needs T0 T1 FILE (see durer render --help)");
                return CLI_EXIT_USAGE;
            }
            if (cli_parse_double("--depth T0", argv[i + 1], &a->t0) != 0 ||
                cli_parse_double("--depth T1", argv[i + 2], &a->t1) != 0)
                return CLI_EXIT_USAGE;
            if (a->t0 == a->t1) {
                cli_error("--depth: T0 and T1 must differ");
                return CLI_EXIT_USAGE;
            }
            if (add_job(a, OUTPUT_DEPTH, argv[i + 3]) != 0) return CLI_EXIT_USAGE;
            i += 3;
        } else if ((r = cli_take(argc, argv, &i, "-o", &v)) != 0 ||
                   (r = cli_take(argc, argv, &i, "--output", &v)) != 0) {
            if (r < 0 || add_job(a, OUTPUT_COLOR, v) != 0) return CLI_EXIT_USAGE;
        } else if ((r = cli_take(argc, argv, &i, "--normals", &v)) != 0) {
            if (r < 0 || add_job(a, OUTPUT_NORMALS, v) != 0) return CLI_EXIT_USAGE;
        } else if ((r = cli_take(argc, argv, &i, "--aov", &v)) != 0) {
            if (r < 0 || add_job(a, OUTPUT_AOV, v) != 0) return CLI_EXIT_USAGE;
        } else if ((r = cli_take(argc, argv, &i, "--size", &v)) != 0) {
            if (r < 0) return CLI_EXIT_USAGE;
            if ((status = parse_size(v, &a->width, &a->height)) != CLI_EXIT_OK) return status;
        } else if ((r = cli_take(argc, argv, &i, "--spp", &v)) != 0) {
            if (r < 0) return CLI_EXIT_USAGE;
            if ((status = cli_parse_long("--spp", v, 1, MAX_SAMPLES, &a->spp)) != CLI_EXIT_OK) return status;
        } else if ((r = cli_take(argc, argv, &i, "--seed", &v)) != 0) {
            if (r < 0) return CLI_EXIT_USAGE;
            if ((status = cli_parse_long("--seed", v, 0, 0xFFFFFFFFL, &a->seed)) != CLI_EXIT_OK) return status;
        } else if ((r = cli_take(argc, argv, &i, "--threads", &v)) != 0) {
            if (r < 0) return CLI_EXIT_USAGE;
            if ((status = cli_parse_long("--threads", v, 0, MAX_THREADS, &a->threads)) != CLI_EXIT_OK) return status;
        } else if ((r = cli_take(argc, argv, &i, "--accel", &v)) != 0) {
            if (r < 0 || cli_parse_accel(v, &a->accel) != 0) return CLI_EXIT_USAGE;
        } else if (arg[0] == '-' && arg[1] != '\0') {
            return cli_bad_argument("render", arg);
        } else if (!a->scene) {
            a->scene = arg;
        } else {
            return cli_bad_argument("render", arg);
        }
    }
    if (!a->scene) {
        cli_error("render: no scene file given (usage: durer render SCENE [-o OUT] [options])");
        return CLI_EXIT_USAGE;
    }
    return CLI_EXIT_OK;
}

/* SCENE's file name, extension replaced by .png (or .ppm), in the current folder. */
static char *default_output_name(const char *scene)
{
    const char *base = strrchr(scene, '/');
    const char *dot;
    const char *ext = image_format_missing_package(IMAGE_PNG) ? ".ppm" : ".png";
    size_t n;
    char *name;
    base = base ? base + 1 : scene;
    dot = strrchr(base, '.');
    n = dot && dot != base ? (size_t)(dot - base) : strlen(base);
    name = malloc(n + 5);
    if (!name) return NULL;
    memcpy(name, base, n);
    memcpy(name + n, ext, 5);
    return name;
}

/* Usage and output checks that need no scene: formats, folders. */
static int check_outputs(render_args *a)
{
    int k;
    if (a->job_count == 0) {
        a->default_out = default_output_name(a->scene);
        if (!a->default_out) {
            cli_error("out of memory");
            return CLI_EXIT_OUTPUT;
        }
        add_job(a, OUTPUT_COLOR, a->default_out);
    }
    for (k = 0; k < a->job_count; k++) {
        output_job *job = &a->jobs[k];
        const char *package;
        if (image_format_from_path(job->path, &job->format) != 0) {
            cli_error("%s: unknown image format; use .png, .ppm, .pfm or .exr", job->path);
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
                      job->path, job->format == IMAGE_PNG ? "PNG" : "OpenEXR", package, image_formats_built_in());
            return CLI_EXIT_OUTPUT;
        }
        if (staged_check_folder(job->path) != 0) return CLI_EXIT_OUTPUT;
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

static float clamp01(double v)
{
    return (float)(v > 0 ? (v < 1 ? v : 1) : 0);
}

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
    image.width = (int)a->width;
    image.height = (int)a->height;
    switch (job->kind) {
    case OUTPUT_COLOR:
        image.rgb = b->fb.color;
        break;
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
            {"R", IMAGE_SOURCE_FLOAT, fb->color, 3},        {"G", IMAGE_SOURCE_FLOAT, fb->color + 1, 3},
            {"B", IMAGE_SOURCE_FLOAT, fb->color + 2, 3},    {"Z", IMAGE_SOURCE_DOUBLE, fb->depth, 1},
            {"N.x", IMAGE_SOURCE_DOUBLE, fb->normal, 3},    {"N.y", IMAGE_SOURCE_DOUBLE, fb->normal + 1, 3},
            {"N.z", IMAGE_SOURCE_DOUBLE, fb->normal + 2, 3}, {"P.x", IMAGE_SOURCE_DOUBLE, fb->position, 3},
            {"P.y", IMAGE_SOURCE_DOUBLE, fb->position + 1, 3}, {"P.z", IMAGE_SOURCE_DOUBLE, fb->position + 2, 3},
            {"id", IMAGE_SOURCE_UINT32, fb->object_id, 1}};
        return image_write_exr(f, image.width, image.height, channels, 11, err, err_size);
    }
    }
    return image_write_rgb(f, job->format, &image, err, err_size);
}

/* Write every output to its temporary, then publish them all. */
static int write_outputs(const render_args *a, const render_buffers *b)
{
    staged_file staged[4];
    char err[512];
    int k, opened = 0, status = CLI_EXIT_OK;
    for (k = 0; k < a->job_count && status == CLI_EXIT_OK; k++) {
        if (staged_open(&staged[k], a->jobs[k].path) != 0) {
            status = CLI_EXIT_OUTPUT;
            break;
        }
        opened++;
        err[0] = '\0';
        if (write_job(a, b, &a->jobs[k], staged[k].f, err, sizeof err) != 0) {
            cli_error("cannot write %s: %s", a->jobs[k].path, err);
            status = CLI_EXIT_OUTPUT;
        } else if (staged_close(&staged[k]) != 0) {
            status = CLI_EXIT_OUTPUT;
        }
    }
    for (k = 0; k < opened; k++) {
        if (status == CLI_EXIT_OK && staged_publish(&staged[k]) != 0) {
            int j;
            status = CLI_EXIT_OUTPUT;
            for (j = 0; j < k; j++) remove(a->jobs[j].path); /* all outputs or none */
        }
        staged_discard(&staged[k]);
    }
    return status;
}

/* The image height: given, or from the camera's aspect, or square. */
static int settle_size(render_args *a, const durer_camera *camera)
{
    if (a->height == 0) {
        double h = camera->aspect > 0 ? floor((double)a->width / camera->aspect + 0.5) : (double)a->width;
        if (h < 1) h = 1;
        if (h > (double)MAX_SIDE) {
            cli_error("--size: a width of %ld at the camera's aspect %g makes the height over %ld", a->width,
                      camera->aspect, MAX_SIDE);
            return -1;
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
    int status = cli_open_scene(a->scene, a->accel, &scene);
    if (status != CLI_EXIT_OK) return status;
    if (durer_scene_get_camera(scene, &camera) != DURER_OK) {
        cli_error("%s: the scene has no camera", a->scene);
        durer_scene_free(scene);
        return CLI_EXIT_INPUT;
    }
    if (settle_size(a, &camera) != 0) {
        durer_scene_free(scene);
        return CLI_EXIT_USAGE;
    }
    if (alloc_buffers(a, &buffers) != 0) {
        durer_scene_free(scene);
        return CLI_EXIT_OUTPUT;
    }
    durer_render_options_default(&options);
    options.samples = (int)a->spp;
    options.jitter = a->jitter;
    options.seed = (uint32_t)a->seed;
    options.threads = (int)a->threads;
    options.shadows = a->shadows;
    options.progress = progress_update;
    options.progress_user = &bar;
    progress_start(&bar, a->quiet);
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
            fprintf(stderr, "durer: wrote %s (%ldx%ld, %.2f s)\n", a->jobs[k].path, a->width, a->height,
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
    a.spp = 1;
    a.accel = DURER_ACCEL_AUTO;
    status = parse_args(argc, argv, &a, &done);
    if (status == CLI_EXIT_OK && !done) status = check_outputs(&a);
    if (status == CLI_EXIT_OK && !done) status = render_scene(&a);
    free(a.default_out);
    return status;
}
