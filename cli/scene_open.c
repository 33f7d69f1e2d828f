/* scene_open.c -- load, configure and commit a scene for a command. */
#include "cli.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Errors are printed by the caller from durer_scene_error(), once. */
static void print_warning(void *user, durer_severity severity, int status, const char *message)
{
    (void)user;
    (void)status;
    if (severity == DURER_SEVERITY_WARNING) fprintf(stderr, "warning: %s\n", message);
}

/* All of stdin in a new buffer (*length bytes, NUL-terminated); NULL with a
 * message.  Unbounded, as reading a scene file is (docs/robustness.md). */
static char *read_stdin(size_t *length)
{
    size_t used = 0, cap = 65536;
    char *text = malloc(cap);
    for (;;) {
        size_t got;
        if (text && used + 1 == cap) {
            char *bigger = cap > ((size_t)-1) / 2 ? NULL : realloc(text, cap * 2);
            if (!bigger) free(text);
            text = bigger;
            cap *= 2;
        }
        if (!text) {
            cli_error("%s: out of memory reading the scene", CLI_STDIN_NAME);
            return NULL;
        }
        got = fread(text + used, 1, cap - used - 1, stdin);
        used += got;
        if (got == 0) break; /* end of input, or an error */
    }
    if (ferror(stdin)) {
        cli_error("%s: cannot read the scene: %s", CLI_STDIN_NAME, strerror(errno));
        free(text);
        return NULL;
    }
    text[used] = '\0';
    *length = used;
    return text;
}

/* FNV-1a, 64 bits, over `length` bytes, continuing from `hash`. */
static uint64_t fnv1a64(uint64_t hash, const unsigned char *bytes, size_t length)
{
    size_t k;
    for (k = 0; k < length; k++) hash = (hash ^ bytes[k]) * 0x100000001B3ull;
    return hash;
}
#define FNV1A64_START 0xCBF29CE484222325ull

/* The hash of a file's bytes; 0 (and the load then fails with its own
 * message) if it cannot be read. */
static uint64_t hash_file(const char *path)
{
    unsigned char buf[65536];
    uint64_t hash = FNV1A64_START;
    size_t got;
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    while ((got = fread(buf, 1, sizeof buf, f)) > 0) hash = fnv1a64(hash, buf, got);
    fclose(f);
    return hash;
}

int cli_open_scene(const char *path, const cli_methods *methods, durer_scene **out)
{
    return cli_open_scene_hashed(path, methods, out, NULL);
}

int cli_open_scene_hashed(const char *path, const cli_methods *methods, durer_scene **out, uint64_t *hash)
{
    durer_scene *scene = durer_scene_create();
    durer_status st;
    *out = NULL;
    if (!scene) {
        cli_error("out of memory");
        return CLI_EXIT_INPUT;
    }
    durer_scene_set_message_callback(scene, print_warning, NULL);
    if (strcmp(path, CLI_STDIN_SCENE) == 0) {
        size_t length;
        char *text = read_stdin(&length);
        if (!text) {
            durer_scene_free(scene);
            return CLI_EXIT_INPUT;
        }
        if (hash) *hash = fnv1a64(FNV1A64_START, (const unsigned char *)text, length);
        /* base_dir NULL: OBJ paths are relative to the current folder. */
        st = durer_scene_load_memory(scene, text, length, CLI_STDIN_NAME, NULL);
        free(text);
    } else {
        if (hash) *hash = hash_file(path);
        st = durer_scene_load(scene, path);
    }
    if (st == DURER_OK) st = cli_methods_apply(scene, methods);
    if (st == DURER_OK) st = durer_scene_commit(scene);
    if (st != DURER_OK) {
        const char *msg = durer_scene_error(scene);
        cli_error("%s", msg[0] ? msg : durer_status_string(st));
        durer_scene_free(scene);
        return CLI_EXIT_INPUT;
    }
    *out = scene;
    return CLI_EXIT_OK;
}
