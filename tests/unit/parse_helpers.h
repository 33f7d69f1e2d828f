/* parse_helpers.h -- shared by the scene-file and OBJ tests: scenes whose
 * allocator counts live bytes (so that every error path is checked for
 * leaks), a recorder of the messages a load reports, and loaders that
 * assert an exact error message. */
#ifndef DURER_PARSE_HELPERS_H
#define DURER_PARSE_HELPERS_H

#include "testutil.h"

#include <stdlib.h>
#include <string.h>

typedef struct counting {
    long live;   /* bytes allocated and not yet freed */
    size_t peak; /* most bytes live at once */
} counting;

static inline void *counting_alloc(void *user, size_t size)
{
    counting *c = (counting *)user;
    void *p = malloc(size);
    if (p) {
        c->live += (long)size;
        if ((size_t)c->live > c->peak) c->peak = (size_t)c->live;
    }
    return p;
}
static inline void *counting_realloc(void *user, void *ptr, size_t old_size, size_t new_size)
{
    counting *c = (counting *)user;
    void *p = realloc(ptr, new_size);
    if (p) {
        c->live += (long)new_size - (long)old_size;
        if ((size_t)c->live > c->peak) c->peak = (size_t)c->live;
    }
    return p;
}
static inline void counting_free(void *user, void *ptr, size_t size)
{
    counting *c = (counting *)user;
    free(ptr);
    c->live -= (long)size;
}

/* An allocator that fails from the n-th allocation on (n = f->left, set
 * by failing_allocator and changed at will), counting as above. */
typedef struct failing {
    counting count;
    long left;
} failing;
static inline void *failing_alloc(void *user, size_t size)
{
    failing *f = (failing *)user;
    return f->left-- > 0 ? counting_alloc(&f->count, size) : NULL;
}
static inline void *failing_realloc(void *user, void *ptr, size_t old_size, size_t new_size)
{
    failing *f = (failing *)user;
    return f->left-- > 0 ? counting_realloc(&f->count, ptr, old_size, new_size) : NULL;
}
static inline void failing_free(void *user, void *ptr, size_t size)
{
    counting_free(&((failing *)user)->count, ptr, size);
}
static inline durer_allocator failing_allocator(failing *f, long n)
{
    durer_allocator a;
    memset(f, 0, sizeof *f);
    f->left = n;
    a.alloc = failing_alloc;
    a.realloc = failing_realloc;
    a.free = failing_free;
    a.user = f;
    return a;
}

#define MAX_WARNINGS 8
typedef struct messages {
    int errors, warnings;
    char error[1024];
    char warning[MAX_WARNINGS][1024];
} messages;

static inline void record_message(void *user, durer_severity severity, int status, const char *message)
{
    messages *m = (messages *)user;
    (void)status;
    if (severity == DURER_SEVERITY_ERROR) {
        m->errors++;
        snprintf(m->error, sizeof m->error, "%s", message);
    } else {
        if (m->warnings < MAX_WARNINGS) snprintf(m->warning[m->warnings], sizeof m->warning[0], "%s", message);
        m->warnings++;
    }
}

/* A scene with a counting allocator and a message recorder. */
typedef struct fixture {
    counting count;
    messages msgs;
    durer_scene *s;
} fixture;

static inline durer_scene *fixture_open(fixture *f)
{
    durer_allocator a;
    memset(f, 0, sizeof *f);
    a.alloc = counting_alloc;
    a.realloc = counting_realloc;
    a.free = counting_free;
    a.user = &f->count;
    assert_int_equal(durer_scene_create_with(&a, &f->s), DURER_OK);
    durer_scene_set_message_callback(f->s, record_message, &f->msgs);
    return f->s;
}

/* Free the scene and check that nothing it allocated is left. */
static inline void fixture_close(fixture *f)
{
    durer_scene_free(f->s);
    f->s = NULL;
    assert_int_equal(f->count.live, 0);
}

/* Load `text` as the file "t.txt" (OBJ names resolve against base_dir) and
 * check the status, the exact message, that the callback heard it once,
 * and that nothing leaks. */
static inline void expect_scene_error_in(const char *base_dir, const char *text, durer_status status,
                                         const char *message)
{
    fixture f;
    fixture_open(&f);
    assert_int_equal(durer_scene_load_memory(f.s, text, strlen(text), "t.txt", base_dir), status);
    assert_string_equal(durer_scene_error(f.s), message);
    assert_int_equal(f.msgs.errors, 1);
    assert_string_equal(f.msgs.error, message);
    fixture_close(&f);
}
static inline void expect_scene_error(const char *text, durer_status status, const char *message)
{
    expect_scene_error_in(NULL, text, status, message);
}

/* Load OBJ `text` as "m.obj" and check the status and exact message. */
static inline void expect_obj_error(const char *text, durer_status status, const char *message)
{
    fixture f;
    fixture_open(&f);
    assert_int_equal(
        durer_scene_load_obj_memory(f.s, DURER_ROOT_GROUP, text, strlen(text), "m.obj", DURER_DEFAULT_MATERIAL, NULL),
        status);
    assert_string_equal(durer_scene_error(f.s), message);
    assert_int_equal(f.msgs.errors, 1);
    fixture_close(&f);
}

/* Load scene text that must parse; the fixture stays open for checks. */
static inline durer_scene *load_ok(fixture *f, const char *text, const char *base_dir)
{
    fixture_open(f);
    if (durer_scene_load_memory(f->s, text, strlen(text), "t.txt", base_dir) != DURER_OK) {
        print_error("load failed: %s\n", durer_scene_error(f->s));
        fail();
    }
    return f->s;
}

/* Render a committed scene's own camera at w x w on one thread into the
 * buffers given (any may be NULL). */
static inline durer_status render_square(durer_scene *s, int w, float *color, double *depth, uint32_t *ids)
{
    durer_camera cam;
    durer_render_options opt;
    durer_framebuffer fb;
    durer_status st = durer_scene_get_camera(s, &cam);
    if (st) return st;
    durer_render_options_default(&opt);
    opt.threads = 1;
    memset(&fb, 0, sizeof fb);
    fb.width = fb.height = w;
    fb.color = color;
    fb.depth = depth;
    fb.object_id = ids;
    return durer_render(s, &cam, &opt, &fb);
}

#define SCENES_DIR DURER_SOURCE_DIR "/scenes"

#endif
