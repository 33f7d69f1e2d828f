/* cast_cmd.c -- `durer cast`: answer rays read from stdin, one line each.
 *
 * It streams: the rays of the lines read so far are answered (through
 * durer_cast_stream, in input order) and stdout is flushed whenever no
 * further input is waiting, so a program can talk to it through two pipes
 * one ray at a time, while a batch is cast as a stream and gets large
 * writes. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const cli_option cast_options[] = {
    {NULL, 0, 0, NULL, "options:", 0},
    CLI_OPTION_ACCEL,
    CLI_OPTION_METHOD,
    CLI_OPTION_HELP,
};

static const cli_command cast_command = {"cast",
                                         "SCENE [--accel KIND] [--method KEY=VALUE]... < rays",
                                         "Read rays from stdin, one per line:  ox oy oz dx dy dz [tmin tmax]\n"
                                         "(tmin and tmax default to 0 and inf; 'inf' and '-inf' are accepted).\n"
                                         "Blank lines and lines starting with # are skipped.  For each ray print\n"
                                         "one line: the closest hit with tmin < t <= tmax as\n"
                                         "    t object nx ny nz\n"
                                         "with t and the unit geometric normal as %.17g (exact doubles; the normal\n"
                                         "is not flipped toward the ray) and the object id as `durer info` numbers\n"
                                         "objects, or the word  miss.  SCENE is a file: stdin holds the rays, so\n"
                                         "it cannot be - here.\n",
                                         cast_options,
                                         sizeof cast_options / sizeof cast_options[0],
                                         "\n" CLI_EXIT_HELP
                                         "A malformed ray line is an input error (exit 2), reported with its line\n"
                                         "number.\n"};

#define LINE_MAX_BYTES 65536
#define BATCH_RAYS 4096

/* Rays parsed and not yet answered, with their line numbers. */
typedef struct ray_batch {
    const durer_scene *scene;
    size_t n;
    int status; /* CLI_EXIT_INPUT once a bad ray was found: nothing after it is answered */
    durer_ray rays[BATCH_RAYS];
    unsigned long lines[BATCH_RAYS];
    durer_hit hits[BATCH_RAYS];
    int results[BATCH_RAYS];
} ray_batch;

/* Answer the batch in order, up to its first bad ray. */
static void answer_batch(ray_batch *b)
{
    size_t i;
    int st = b->n ? durer_cast_stream(b->scene, b->rays, b->n, b->hits, b->results, NULL) : DURER_OK;
    for (i = 0; i < b->n && b->status == CLI_EXIT_OK; i++) {
        int rc = st != DURER_OK ? st : b->results[i];
        if (rc < 0) {
            cli_error("<stdin>:%lu: bad ray (%s): the origin and direction must be finite, the direction "
                      "non-zero, and tmin <= tmax",
                      b->lines[i], durer_status_string(rc));
            b->status = CLI_EXIT_INPUT;
        } else if (rc == DURER_HIT) {
            const durer_hit *hit = &b->hits[i];
            printf("%.17g %lu %.17g %.17g %.17g\n", hit->t, (unsigned long)hit->object_id, hit->normal.x,
                   hit->normal.y, hit->normal.z);
        } else {
            fputs("miss\n", stdout);
        }
    }
    b->n = 0;
}

/* Lines from a file descriptor; before any read that may block, the batch
 * is answered and stdout flushed. */
typedef struct line_reader {
    int fd;
    char buf[LINE_MAX_BYTES + 1];
    size_t start, end;
    int eof;
    ray_batch *batch;
} line_reader;

/* The next line without its end (CR LF or LF), NUL-terminated; NULL at end
 * of input.  *too_long is set for a line over LINE_MAX_BYTES. */
static char *next_line(line_reader *r, int *too_long, int *read_error)
{
    *too_long = 0;
    *read_error = 0;
    for (;;) {
        char *nl = memchr(r->buf + r->start, '\n', r->end - r->start);
        if (nl || (r->eof && r->end > r->start)) {
            char *line = r->buf + r->start;
            char *stop = nl ? nl : r->buf + r->end;
            r->start = (size_t)(stop - r->buf) + (nl ? 1 : 0);
            *stop = '\0';
            if (stop > line && stop[-1] == '\r') stop[-1] = '\0';
            return line;
        }
        if (r->eof) return NULL;
        if (r->start > 0) {
            memmove(r->buf, r->buf + r->start, r->end - r->start);
            r->end -= r->start;
            r->start = 0;
        }
        if (r->end == LINE_MAX_BYTES) {
            *too_long = 1;
            return NULL;
        }
        answer_batch(r->batch);
        fflush(stdout);
        if (r->batch->status != CLI_EXIT_OK) return NULL;
        {
            ssize_t got = read(r->fd, r->buf + r->end, LINE_MAX_BYTES - r->end);
            if (got < 0 && errno == EINTR) continue;
            if (got < 0) {
                *read_error = errno;
                return NULL;
            }
            if (got == 0) r->eof = 1;
            r->end += (size_t)got;
        }
    }
}

/* Parse up to 8 numbers; returns how many, or -1 at a token that is not a
 * number (its column in *bad_column). */
static int parse_numbers(const char *line, double *v, int *bad_column)
{
    const char *p = line;
    int n = 0;
    for (;;) {
        char *end;
        while (*p == ' ' || *p == '\t') p++;
        if (*p == '\0') return n;
        if (n == 8) {
            *bad_column = (int)(p - line) + 1;
            return 9;
        }
        v[n] = strtod(p, &end);
        if (end == p || (*end != '\0' && *end != ' ' && *end != '\t') || isnan(v[n])) {
            *bad_column = (int)(p - line) + 1;
            return -1;
        }
        n++;
        p = end;
    }
}

static int skip_line(const char *line)
{
    while (*line == ' ' || *line == '\t') line++;
    return *line == '\0' || *line == '#';
}

static durer_vec3 vec_of(const double *v)
{
    durer_vec3 r;
    r.x = v[0];
    r.y = v[1];
    r.z = v[2];
    return r;
}

/* Answer every ray; returns an exit code. */
static int answer_rays(const durer_scene *scene)
{
    line_reader *reader = malloc(sizeof *reader);
    ray_batch *batch = malloc(sizeof *batch);
    unsigned long line_no = 0;
    int status = CLI_EXIT_OK;
    char *line;
    int too_long, read_error;
    if (!reader || !batch) {
        free(reader);
        free(batch);
        cli_error("out of memory");
        return CLI_EXIT_INPUT;
    }
    batch->scene = scene;
    batch->n = 0;
    batch->status = CLI_EXIT_OK;
    reader->fd = STDIN_FILENO;
    reader->start = reader->end = 0;
    reader->eof = 0;
    reader->batch = batch;
    while ((line = next_line(reader, &too_long, &read_error)) != NULL) {
        double v[8];
        int n, column = 0;
        durer_ray *ray;
        line_no++;
        if (skip_line(line)) continue;
        n = parse_numbers(line, v, &column);
        if (n < 0 || (n != 6 && n != 8)) {
            answer_batch(batch); /* the lines before it come first, and a bad ray among them is the error */
            if (batch->status != CLI_EXIT_OK) break;
        }
        if (n < 0) {
            cli_error("<stdin>:%lu:%d: not a number: '%.*s'", line_no, column, (int)strcspn(line + column - 1, " \t"),
                      line + column - 1);
            status = CLI_EXIT_INPUT;
            break;
        }
        if (n != 6 && n != 8) {
            if (n > 8)
                cli_error("<stdin>:%lu:%d: expected 6 or 8 numbers (ox oy oz dx dy dz [tmin tmax]), found more",
                          line_no, column);
            else
                cli_error("<stdin>:%lu: expected 6 or 8 numbers (ox oy oz dx dy dz [tmin tmax]), found %d", line_no, n);
            status = CLI_EXIT_INPUT;
            break;
        }
        ray = &batch->rays[batch->n];
        ray->origin = vec_of(v);
        ray->direction = vec_of(v + 3);
        ray->tmin = n == 8 ? v[6] : 0.0;
        ray->tmax = n == 8 ? v[7] : INFINITY;
        batch->lines[batch->n++] = line_no;
        if (batch->n == BATCH_RAYS) answer_batch(batch);
        if (batch->status != CLI_EXIT_OK) break;
    }
    if (status == CLI_EXIT_OK) answer_batch(batch);
    if (batch->status != CLI_EXIT_OK) status = batch->status;
    if (status == CLI_EXIT_OK && too_long) {
        cli_error("<stdin>:%lu: line longer than %d bytes", line_no + 1, LINE_MAX_BYTES);
        status = CLI_EXIT_INPUT;
    }
    if (status == CLI_EXIT_OK && read_error) {
        cli_error("reading stdin: %s", strerror(read_error));
        status = CLI_EXIT_INPUT;
    }
    free(reader);
    free(batch);
    if (fflush(stdout) != 0 || ferror(stdout)) {
        cli_error("writing stdout: %s", strerror(errno));
        if (status == CLI_EXIT_OK) status = CLI_EXIT_OUTPUT;
    }
    return status;
}

int cli_cast(int argc, char **argv)
{
    const char *scene_path;
    cli_methods methods;
    int done, status;
    durer_scene *scene;
    status = cli_scene_args(&cast_command, argc, argv, &scene_path, &methods, &done);
    if (status != CLI_EXIT_OK || done) return status;
    if (strcmp(scene_path, CLI_STDIN_SCENE) == 0) {
        cli_error("cast: the scene cannot come from standard input ('-'): cast reads its rays from there; "
                  "give the scene's file name");
        return CLI_EXIT_USAGE;
    }
    status = cli_open_scene(scene_path, &methods, &scene);
    if (status != CLI_EXIT_OK) return status;
    status = answer_rays(scene);
    durer_scene_free(scene);
    return status;
}
