/* input.h -- reading text for the parsers: whole scene files, OBJ files
 * line by line (streamed, so a large mesh is never held twice as text), and
 * file names resolved against a folder.  All memory goes through the scene. */
#ifndef DR_PARSE_INPUT_H
#define DR_PARSE_INPUT_H

#include "durer.h"

#include <stdio.h>

/* Read all of `path`: *length bytes of text in a buffer of *cap bytes (freed
 * with dr_free(s, *text, *cap)).  On failure returns DURER_ERROR_IO (errno
 * kept for the caller's message, no message set) or OUT_OF_MEMORY. */
durer_status dr_read_file(durer_scene *s, const char *path, char **text, size_t *length, size_t *cap);

/* Lines of a FILE or of a memory block.  A line comes without its '\n' and
 * without a '\r' before it. */
typedef struct dr_lines {
    durer_scene *s;
    FILE *f; /* NULL: reading memory */
    const char *mem, *mem_end;
    char *buf; /* FILE: bytes read but not yet returned are buf[pos, len) */
    size_t cap, len, pos;
    int eof;
    long line; /* number of the line last returned */
} dr_lines;

void dr_lines_from_memory(dr_lines *r, durer_scene *s, const char *text, size_t length);
void dr_lines_from_file(dr_lines *r, durer_scene *s, FILE *f);
/* 1 and the next line, 0 at the end, or DURER_ERROR_IO (errno kept, no
 * message) / DURER_ERROR_OUT_OF_MEMORY. */
int dr_lines_next(dr_lines *r, const char **line, size_t *n);
void dr_lines_free(dr_lines *r);

/* name itself when it is absolute or dir is NULL or empty, else dir/name.
 * Freed with dr_free(s, path, strlen(path) + 1); NULL when out of memory. */
char *dr_path_join(durer_scene *s, const char *dir, const char *name, size_t name_len);

#endif
