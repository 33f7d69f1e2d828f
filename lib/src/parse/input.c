/* input.c -- files and lines for the scene and OBJ parsers. */
#include "memory.h"
#include "parse/input.h"

#include <errno.h>
#include <string.h>

#define DR_READ_CHUNK 65536

/* Append what fread gives to buf[*len, cap), growing it first; 1 at the end
 * of the file, 0 for more, or a negative status (errno kept for IO). */
static int read_chunk(durer_scene *s, FILE *f, char **buf, size_t *cap, size_t *len)
{
    size_t got;
    if (dr_reserve(s, (void **)buf, cap, *len + DR_READ_CHUNK, 1) != DURER_OK) return DURER_ERROR_OUT_OF_MEMORY;
    errno = 0;
    got = fread(*buf + *len, 1, *cap - *len, f);
    *len += got;
    if (ferror(f)) {
        if (errno == 0) errno = EIO;
        return DURER_ERROR_IO;
    }
    return feof(f) ? 1 : 0;
}

durer_status dr_read_file(durer_scene *s, const char *path, char **text, size_t *length, size_t *cap)
{
    FILE *f;
    int r, err;
    *text = NULL;
    *length = *cap = 0;
    errno = 0;
    f = fopen(path, "rb");
    if (!f) {
        if (errno == 0) errno = ENOENT;
        return DURER_ERROR_IO;
    }
    while ((r = read_chunk(s, f, text, cap, length)) == 0) {
    }
    err = errno;
    fclose(f);
    if (r < 0) {
        dr_free(s, *text, *cap);
        *text = NULL;
        *length = *cap = 0;
        errno = err;
        return (durer_status)r;
    }
    return DURER_OK;
}

void dr_lines_from_memory(dr_lines *r, durer_scene *s, const char *text, size_t length)
{
    memset(r, 0, sizeof *r);
    r->s = s;
    r->mem = text;
    r->mem_end = text + length;
}

void dr_lines_from_file(dr_lines *r, durer_scene *s, FILE *f)
{
    memset(r, 0, sizeof *r);
    r->s = s;
    r->f = f;
}

static void trim_cr(const char *line, size_t *n)
{
    if (*n > 0 && line[*n - 1] == '\r') (*n)--;
}

static int next_in_memory(dr_lines *r, const char **line, size_t *n)
{
    const char *nl;
    if (r->mem >= r->mem_end) return 0;
    nl = memchr(r->mem, '\n', (size_t)(r->mem_end - r->mem));
    *line = r->mem;
    *n = (size_t)((nl ? nl : r->mem_end) - r->mem);
    r->mem = nl ? nl + 1 : r->mem_end;
    return 1;
}

static int next_in_file(dr_lines *r, const char **line, size_t *n)
{
    const char *nl;
    int got;
    for (;;) {
        nl = r->pos < r->len ? memchr(r->buf + r->pos, '\n', r->len - r->pos) : NULL;
        if (nl || (r->eof && r->pos < r->len)) {
            *line = r->buf + r->pos;
            *n = (size_t)((nl ? nl : r->buf + r->len) - *line);
            r->pos += *n + (nl ? 1 : 0);
            return 1;
        }
        if (r->eof) return 0;
        /* Keep the unfinished line at the front, then read more behind it. */
        if (r->pos) memmove(r->buf, r->buf + r->pos, r->len - r->pos); /* buf is NULL at first */
        r->len -= r->pos;
        r->pos = 0;
        got = read_chunk(r->s, r->f, &r->buf, &r->cap, &r->len);
        if (got < 0) return got;
        r->eof = got;
    }
}

int dr_lines_next(dr_lines *r, const char **line, size_t *n)
{
    int got = r->f ? next_in_file(r, line, n) : next_in_memory(r, line, n);
    if (got == 1) {
        r->line++;
        trim_cr(*line, n);
    }
    return got;
}

void dr_lines_free(dr_lines *r)
{
    dr_free(r->s, r->buf, r->cap);
    r->buf = NULL;
    r->cap = r->len = r->pos = 0;
}

char *dr_path_join(durer_scene *s, const char *dir, const char *name, size_t name_len)
{
    size_t dl = (dir && name_len > 0 && name[0] != '/') ? strlen(dir) : 0;
    int slash = dl > 0 && dir[dl - 1] != '/';
    char *p = (char *)dr_alloc(s, dl + (size_t)slash + name_len + 1);
    if (!p) return NULL;
    if (dl) memcpy(p, dir, dl);
    if (slash) p[dl] = '/';
    memcpy(p + dl + (size_t)slash, name, name_len);
    p[dl + (size_t)slash + name_len] = '\0';
    return p;
}
