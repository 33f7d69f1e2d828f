/* merge_cmd.c -- `durer merge`: tiles of one render (EXR files from
 * `durer render --pixelbounds`) put back into the whole image, in any output
 * format.  Everything that can be checked from the headers is checked
 * before a byte is written: one scene, one set of options, one display
 * window and channel list, tiles within it that overlap nowhere and cover
 * it exactly, every chunk within its file.  The image is then written band
 * by band, each band decoded from the tiles it crosses, to a staged file. */
#include "cli.h"
#include "image.h"
#include "output.h"

#include <stdlib.h>
#include <string.h>

/* Rows written at a time: about this many pixels, in 16-row steps. */
#define MERGE_BAND_PIXELS (1L << 20)
#define MERGE_BAND_STEP 16

enum merge_key { KEY_OUTPUT = CLI_ACCEL + 1, KEY_SRGB, KEY_QUIET };

static const cli_option merge_options[] = {
    {"output", 'o', 1, "OUT",
     "the whole image; the format follows the\n"
     "extension: {extensions}.\n"
     "An .exr keeps every channel of the tiles; the\n"
     "others take R, G, B",
     KEY_OUTPUT},
    {"srgb", 0, 0, NULL, "8-bit outputs store sRGB-encoded values (as render)", KEY_SRGB},
    {"quiet", 0, 0, NULL, "no report", KEY_QUIET},
    CLI_OPTION_HELP,
};

static const cli_command merge_command = {
    "merge",
    "-o OUT TILE.exr...",
    "Put the tiles of one render (durer render --pixelbounds or --cropwindow\n"
    "with an .exr output) back into the whole image.\n",
    merge_options,
    sizeof merge_options / sizeof merge_options[0],
    "\n"
    "Refused, with exit status 2 and nothing written: tiles of another scene\n"
    "(the scene file's hash differs) or other options, of another image size\n"
    "or other channels, tiles that overlap, tiles that do not cover the image\n"
    "exactly, and a truncated or damaged tile.  The output is written to a\n"
    "temporary file beside it and renamed when complete.\n"
    "\n" CLI_EXIT_HELP};

typedef struct merge_args {
    const char *out;
    const char **tiles;
    int tile_count;
    int srgb, quiet;
    image_format format;
} merge_args;

static int take_merge_arg(void *user, int key, const char *const *v)
{
    merge_args *a = user;
    switch (key) {
    case CLI_OPERAND: a->tiles[a->tile_count++] = v[0]; return CLI_EXIT_OK;
    case KEY_OUTPUT:
        if (a->out) {
            cli_error("merge: -o is given twice ('%s' and '%s')", a->out, v[0]);
            return CLI_EXIT_USAGE;
        }
        a->out = v[0];
        return CLI_EXIT_OK;
    case KEY_SRGB: a->srgb = 1; return CLI_EXIT_OK;
    case KEY_QUIET: a->quiet = 1; return CLI_EXIT_OK;
    }
    return CLI_EXIT_USAGE; /* a key without a case: a bug in this file */
}

static int check_output(merge_args *a)
{
    const char *package;
    char list[128];
    if (!a->out || a->tile_count == 0) {
        cli_error("merge: give -o OUT and at least one tile (usage: durer merge %s)", merge_command.synopsis);
        return CLI_EXIT_USAGE;
    }
    if (image_format_from_path(a->out, &a->format) != 0) {
        cli_error("%s: unknown image format; use %s", a->out, image_format_list(list, sizeof list, ".", ", ", " or ", 0));
        return CLI_EXIT_USAGE;
    }
    package = image_format_missing_package(a->format);
    if (!package) package = image_format_missing_package(IMAGE_EXR);
    if (package) {
        cli_error("%s: this durer was built without %s; install the Debian package %s and rebuild", a->out,
                  image_format_missing_package(a->format) ? image_format_get(a->format)->title : "OpenEXR", package);
        return CLI_EXIT_OUTPUT;
    }
    return staged_check_folder(a->out) == 0 ? CLI_EXIT_OK : CLI_EXIT_OUTPUT;
}

/* The tiles, open. */
typedef struct tile_set {
    int count;
    image_reader **readers;
    image_tile_info *info;
    char err[512];
} tile_set;

static void close_tiles(tile_set *t)
{
    int k;
    for (k = 0; k < t->count; k++) image_reader_close(t->readers[k]);
    free(t->readers);
    free(t->info);
}

static int same_channels(const image_tile_info *a, const image_tile_info *b)
{
    int c;
    if (a->channel_count != b->channel_count) return 0;
    for (c = 0; c < a->channel_count; c++)
        if (strcmp(a->channel_names[c], b->channel_names[c]) != 0 || a->sources[c] != b->sources[c]) return 0;
    return 1;
}

/* The first problem of tile k against tile 0, said; CLI_EXIT_INPUT. */
static int check_alike(const merge_args *a, const tile_set *t, int k)
{
    const image_tile_info *first = &t->info[0], *i = &t->info[k];
    const char *p0 = a->tiles[0], *p = a->tiles[k];
    if (i->scene[0] == '\0' || i->options[0] == '\0') {
        cli_error("%s: not a durer tile (no %s and %s attributes: render it with --pixelbounds)", p,
                  IMAGE_ATTRIBUTE_SCENE, IMAGE_ATTRIBUTE_OPTIONS);
    } else if (strcmp(i->scene, first->scene) != 0) {
        cli_error("%s is of another scene than %s (scene file hash %s, not %s)", p, p0, i->scene, first->scene);
    } else if (strcmp(i->options, first->options) != 0) {
        cli_error("%s was rendered with other options than %s ('%s', not '%s')", p, p0, i->options, first->options);
    } else if (i->full_width != first->full_width || i->full_height != first->full_height) {
        cli_error("%s is a tile of a %dx%d image, %s of a %dx%d one", p, i->full_width, i->full_height, p0,
                  first->full_width, first->full_height);
    } else if (!same_channels(i, first)) {
        cli_error("%s has other channels than %s", p, p0);
    } else if (i->x0 < 0 || i->y0 < 0 || i->x0 + i->width > i->full_width || i->y0 + i->height > i->full_height) {
        cli_error("%s: its pixels (%d,%d)-(%d,%d) leave the %dx%d image", p, i->x0, i->y0, i->x0 + i->width - 1,
                  i->y0 + i->height - 1, i->full_width, i->full_height);
    } else {
        return CLI_EXIT_OK;
    }
    return CLI_EXIT_INPUT;
}

static int max_int(int a, int b) { return a > b ? a : b; }
static int min_int(int a, int b) { return a < b ? a : b; }

/* No two tiles share a pixel, and together they hold every pixel. */
static int check_cover(const merge_args *a, const tile_set *t)
{
    const image_tile_info *info = t->info;
    long long covered = 0, whole = (long long)info[0].full_width * info[0].full_height;
    int j, k;
    for (k = 0; k < t->count; k++) {
        covered += (long long)info[k].width * info[k].height;
        for (j = 0; j < k; j++) {
            int x0 = max_int(info[j].x0, info[k].x0), x1 = min_int(info[j].x0 + info[j].width, info[k].x0 + info[k].width);
            int y0 = max_int(info[j].y0, info[k].y0), y1 = min_int(info[j].y0 + info[j].height, info[k].y0 + info[k].height);
            if (x0 < x1 && y0 < y1) {
                cli_error("%s and %s overlap: both hold the pixels x %d..%d, y %d..%d", a->tiles[j], a->tiles[k], x0,
                          x1 - 1, y0, y1 - 1);
                return CLI_EXIT_INPUT;
            }
        }
    }
    if (covered != whole) {
        cli_error("the tiles do not cover the %dx%d image: they hold %lld of its %lld pixels", info[0].full_width,
                  info[0].full_height, covered, whole);
        return CLI_EXIT_INPUT;
    }
    return CLI_EXIT_OK;
}

static int open_tiles(const merge_args *a, tile_set *t)
{
    int k, status = CLI_EXIT_OK;
    t->readers = calloc((size_t)a->tile_count, sizeof *t->readers);
    t->info = calloc((size_t)a->tile_count, sizeof *t->info);
    t->count = 0;
    if (!t->readers || !t->info) {
        cli_error("out of memory");
        return CLI_EXIT_INPUT;
    }
    for (k = 0; k < a->tile_count && status == CLI_EXIT_OK; k++) {
        t->readers[k] = image_reader_open(a->tiles[k], &t->info[k], t->err, sizeof t->err);
        if (!t->readers[k]) {
            cli_error("%s", t->err);
            return CLI_EXIT_INPUT;
        }
        t->count++;
        status = check_alike(a, t, k);
        /* open again when its rows are written: one file at a time per
         * band, so the open-file limit does not bound the tile count */
        image_reader_close(t->readers[k]);
        t->readers[k] = NULL;
    }
    return status == CLI_EXIT_OK ? check_cover(a, t) : status;
}

/* The output's channels over the band's planes: every channel for EXR,
 * else R, G, B (which the tiles must have). */
static int output_channels(const merge_args *a, const image_tile_info *info, unsigned char *const *planes,
                           image_channel *out)
{
    static const char *const rgb[3] = {"R", "G", "B"};
    int c, k, n = 0;
    if (a->format == IMAGE_EXR) {
        for (c = 0; c < info->channel_count; c++, n++) {
            out[n].name = info->channel_names[c];
            out[n].source = info->sources[c];
            out[n].data = planes[c];
            out[n].stride = 1;
        }
        return n;
    }
    for (k = 0; k < 3; k++) {
        for (c = 0; c < info->channel_count && strcmp(info->channel_names[c], rgb[k]) != 0; c++) continue;
        if (c == info->channel_count || info->sources[c] != IMAGE_SOURCE_FLOAT) {
            cli_error("%s: the tiles have no float channel %s for a colour image", a->out, rgb[k]);
            return -1;
        }
        out[n].name = rgb[k];
        out[n].source = IMAGE_SOURCE_FLOAT;
        out[n].data = planes[c];
        out[n].stride = 1;
        n++;
    }
    return n;
}

/* Tile k open again, and still what it was when checked; 0 after a
 * message if not. */
static int reopen(const merge_args *a, tile_set *t, int k)
{
    image_tile_info now;
    t->readers[k] = image_reader_open(a->tiles[k], &now, t->err, sizeof t->err);
    if (!t->readers[k]) {
        cli_error("%s", t->err);
        return 0;
    }
    if (!same_channels(&now, &t->info[k]) || now.x0 != t->info[k].x0 || now.y0 != t->info[k].y0 ||
        now.width != t->info[k].width || now.height != t->info[k].height || strcmp(now.scene, t->info[k].scene) != 0 ||
        strcmp(now.options, t->info[k].options) != 0) {
        cli_error("%s: changed while being merged", a->tiles[k]);
        return 0;
    }
    return 1;
}

/* Rows [y0, y1) of every tile that crosses them into the band's planes;
 * a tile is open from its first band to its last. */
static int fill_band(const merge_args *a, tile_set *t, int y0, int y1, unsigned char *const *planes)
{
    const image_tile_info *info = t->info;
    size_t line_bytes = (size_t)info[0].full_width * 4;
    int k, c;
    for (k = 0; k < t->count; k++) {
        unsigned char *at[IMAGE_MAX_CHANNELS];
        int from = max_int(y0, info[k].y0), to = min_int(y1, info[k].y0 + info[k].height);
        if (from >= to) continue;
        for (c = 0; c < info[k].channel_count; c++)
            at[c] = planes[c] + (size_t)(from - y0) * line_bytes + (size_t)info[k].x0 * 4;
        if (!t->readers[k] && !reopen(a, t, k)) return CLI_EXIT_INPUT;
        if (image_reader_rows(t->readers[k], from, to, at, line_bytes) != 0) {
            cli_error("%s: %s", a->tiles[k], t->err);
            return CLI_EXIT_INPUT;
        }
        if (to == info[k].y0 + info[k].height) { /* its last rows */
            image_reader_close(t->readers[k]);
            t->readers[k] = NULL;
        }
    }
    return CLI_EXIT_OK;
}

static int write_merged(const merge_args *a, tile_set *t)
{
    const image_tile_info *info = &t->info[0];
    int width = info->full_width, height = info->full_height, c, y, status = CLI_EXIT_OK;
    int band = (int)(MERGE_BAND_PIXELS / width) / MERGE_BAND_STEP * MERGE_BAND_STEP;
    unsigned char *planes[IMAGE_MAX_CHANNELS];
    image_channel channels[IMAGE_MAX_CHANNELS];
    image_layout layout;
    image_writer *w = NULL;
    staged_file staged;
    char err[512] = "";
    band = band < MERGE_BAND_STEP ? MERGE_BAND_STEP : band > height ? height : band;
    memset(planes, 0, sizeof planes);
    for (c = 0; c < info->channel_count; c++)
        if ((planes[c] = malloc((size_t)width * (size_t)band * 4)) == NULL) status = CLI_EXIT_OUTPUT;
    memset(&layout, 0, sizeof layout);
    layout.width = width;
    layout.height = height;
    layout.srgb = a->srgb;
    layout.channels = channels;
    if (status != CLI_EXIT_OK) cli_error("out of memory for a band of %dx%d pixels", width, band);
    else if ((layout.channel_count = output_channels(a, info, planes, channels)) < 0) status = CLI_EXIT_INPUT;
    else if (staged_open(&staged, a->out) != 0) status = CLI_EXIT_OUTPUT;
    else if ((w = image_writer_begin(staged.f, a->format, &layout, err, sizeof err)) == NULL) {
        cli_error("cannot write %s: %s", a->out, err);
        staged_discard(&staged);
        status = CLI_EXIT_OUTPUT;
    }
    for (y = 0; w && y < height && status == CLI_EXIT_OK; y += band) {
        int lines = min_int(band, height - y);
        status = fill_band(a, t, y, y + lines, planes);
        if (status == CLI_EXIT_OK && image_writer_rows(w, channels, lines) != 0) {
            cli_error("cannot write %s: %s", a->out, err);
            status = CLI_EXIT_OUTPUT;
        }
    }
    if (w) {
        if (image_writer_end(w) != 0 && status == CLI_EXIT_OK) {
            cli_error("cannot write %s: %s", a->out, err);
            status = CLI_EXIT_OUTPUT;
        }
        if (status == CLI_EXIT_OK && staged_close(&staged) != 0) status = CLI_EXIT_OUTPUT;
        if (status == CLI_EXIT_OK && staged_publish(&staged) != 0) status = CLI_EXIT_OUTPUT;
        staged_discard(&staged);
    }
    for (c = 0; c < info->channel_count; c++) free(planes[c]);
    return status;
}

int cli_merge(int argc, char **argv)
{
    merge_args a;
    tile_set tiles;
    int done = 0, status;
    memset(&a, 0, sizeof a);
    memset(&tiles, 0, sizeof tiles);
    a.tiles = calloc((size_t)argc, sizeof *a.tiles);
    if (!a.tiles) {
        cli_error("out of memory");
        return CLI_EXIT_INPUT;
    }
    status = cli_parse(&merge_command, argc, argv, take_merge_arg, &a, &done);
    if (status == CLI_EXIT_OK && !done) status = check_output(&a);
    if (status == CLI_EXIT_OK && !done) status = open_tiles(&a, &tiles);
    if (status == CLI_EXIT_OK && !done) status = write_merged(&a, &tiles);
    if (status == CLI_EXIT_OK && !done && !a.quiet)
        fprintf(stderr, "durer: merged %d tiles into %s (%dx%d)\n", a.tile_count, a.out, tiles.info[0].full_width,
                tiles.info[0].full_height);
    close_tiles(&tiles);
    free(a.tiles);
    return status;
}
