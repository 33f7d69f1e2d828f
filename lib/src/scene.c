/* scene.c -- scene lifecycle: create, options, errors, commit, free. */
#include "accel/accel.h"
#include "bounds.h"
#include "matrix.h"
#include "options.h"
#include "memory.h"
#include "scene.h"
#include "shapes/shape.h"
#include "world.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static const char *const status_names[] = {
    "ok",          "invalid argument", "out of memory",  "scene not committed", "scene already committed",
    "parse error", "I/O error",        "limit exceeded", "unsupported"};

const char *durer_status_string(int status)
{
    if (status == DURER_HIT) return "hit";
    if (status <= 0 && status > -(int)(sizeof status_names / sizeof status_names[0])) return status_names[-status];
    return "unknown status";
}

const char *durer_version(void) { return DURER_VERSION_STRING; }

static void report(durer_scene *s, durer_severity sev, int status, const char *fmt, va_list ap)
{
    char buf[DR_ERROR_SIZE];
    vsnprintf(buf, sizeof buf, fmt, ap);
    if (sev == DURER_SEVERITY_ERROR) memcpy(s->error, buf, sizeof buf);
    if (s->message_fn) s->message_fn(s->message_user, sev, status, buf);
}

durer_status dr_error(durer_scene *s, durer_status status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    report(s, DURER_SEVERITY_ERROR, status, fmt, ap);
    va_end(ap);
    return status;
}

#if DURER_FEATURE_PARSER /* only the parser warns */
void dr_warning(durer_scene *s, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    report(s, DURER_SEVERITY_WARNING, DURER_OK, fmt, ap);
    va_end(ap);
}
#endif

durer_status durer_scene_create_with(const durer_allocator *allocator, durer_scene **out)
{
    durer_allocator a;
    durer_scene *s;
    uint32_t root;
    if (!out) return DURER_ERROR_INVALID_ARGUMENT;
    *out = NULL;
    if (allocator && (!allocator->alloc || !allocator->realloc || !allocator->free))
        return DURER_ERROR_INVALID_ARGUMENT;
    a = allocator ? *allocator : dr_default_allocator();
    s = (durer_scene *)a.alloc(a.user, sizeof *s);
    if (!s) return DURER_ERROR_OUT_OF_MEMORY;
    memset(s, 0, sizeof *s);
    s->alloc = a;
    s->memory = sizeof *s;
    s->background.r = s->background.g = s->background.b = 0.5;
    if (durer_scene_add_group(s, &root) != DURER_OK) {
        durer_scene_free(s);
        return DURER_ERROR_OUT_OF_MEMORY;
    }
    *out = s;
    return DURER_OK;
}

durer_scene *durer_scene_create(void)
{
    durer_scene *s = NULL;
    durer_scene_create_with(NULL, &s);
    return s;
}

void durer_scene_free(durer_scene *s)
{
    size_t i;
    durer_allocator a;
    if (!s) return;
    dr_world_release(s);
    for (i = 0; i < s->group_count; i++) {
        dr_group *g = &s->groups[i];
        if (g->accel) dr_accel_ops_of(g->accel_kind)->release(s, g);
        dr_free(s, g->members, g->cap * sizeof *g->members);
        dr_free(s, g->member_bounds, g->count * sizeof *g->member_bounds);
    }
    for (i = 0; i < s->object_count; i++) {
        const dr_shape_ops *ops = dr_shape_ops_of(s->objects[i].type);
        if (ops->release) ops->release(s, &s->objects[i]);
    }
    dr_free(s, s->objects, s->object_cap * sizeof *s->objects);
    dr_free(s, s->groups, s->group_cap * sizeof *s->groups);
    dr_free(s, s->instances, s->instance_cap * sizeof *s->instances);
    dr_free(s, s->materials, s->material_cap * sizeof *s->materials);
    dr_free(s, s->lights, s->light_cap * sizeof *s->lights);
    a = s->alloc;
    a.free(a.user, s, sizeof *s);
}

const char *durer_scene_error(const durer_scene *s) { return s ? s->error : "scene is NULL"; }

void durer_scene_set_message_callback(durer_scene *s, durer_message_fn fn, void *user)
{
    if (!s) return;
    s->message_fn = fn;
    s->message_user = user;
}

int durer_scene_is_committed(const durer_scene *s) { return s && s->committed; }
size_t durer_scene_memory(const durer_scene *s) { return s ? s->memory : 0; }

/* Shared guard of every building call. */
durer_status dr_check_mutable(durer_scene *s, const char *call)
{
    if (!s) return DURER_ERROR_INVALID_ARGUMENT;
    if (s->committed)
        return dr_error(s, DURER_ERROR_COMMITTED, "%s: the scene is committed and can no longer change", call);
    return DURER_OK;
}

durer_status durer_scene_set_option(durer_scene *s, durer_option option, int value)
{
    durer_status st = dr_check_mutable(s, "durer_scene_set_option");
    if (st) return st;
    if ((int)option <= 0 || (int)option >= DR_OPTION_COUNT)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "durer_scene_set_option: unknown option %d", (int)option);
    if (value < 0 || value >= dr_option_value_count(option))
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "durer_scene_set_option: %s must be 0..%d, got %d",
                        dr_option_label(option), dr_option_value_count(option) - 1, value);
    if (!dr_feature_option_built(option, value))
        return dr_error(s, DURER_ERROR_UNSUPPORTED, "durer_scene_set_option: %s %d is left out of this build",
                        dr_option_label(option), value);
    s->options[option] = value;
    s->methods.sphere = s->options[DURER_OPTION_SPHERE_METHOD];
    s->methods.triangle = s->options[DURER_OPTION_TRIANGLE_METHOD];
    s->methods.box = s->options[DURER_OPTION_BOX_METHOD];
    s->methods.transform = s->options[DURER_OPTION_TRANSFORM_METHOD];
    s->methods.precision = s->options[DURER_OPTION_PRECISION];
    return DURER_OK;
}

durer_status durer_scene_set_build_threads(durer_scene *s, int threads)
{
    durer_status st = dr_check_mutable(s, "durer_scene_set_build_threads");
    if (st) return st;
    if (threads < 0 || threads > DURER_MAX_BUILD_THREADS)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "durer_scene_set_build_threads: threads must be 0..%d, got %d",
                        DURER_MAX_BUILD_THREADS, threads);
    s->build_threads = threads;
    return DURER_OK;
}

int durer_scene_get_option(const durer_scene *s, durer_option option)
{
    if (!s || (int)option <= 0 || (int)option >= DR_OPTION_COUNT) return -1;
    return s->options[option];
}

/* ----------------------------------------------------------------- commit */

/* Depth-first walk of the instance graph: refuses cycles and nesting deeper
 * than DURER_MAX_NESTING, and computes every group's bounds bottom-up.  An
 * explicit stack keeps deep (hostile) graphs off the C stack. */
enum { MARK_NONE = 0, MARK_ACTIVE = 1, MARK_DONE = 2 };

static durer_box member_bounds(const durer_scene *s, const durer_member *m)
{
    if (m->kind == DURER_MEMBER_OBJECT) return s->objects[m->id].bounds;
    return s->instances[m->id].bounds;
}

static durer_status finish_group(durer_scene *s, uint32_t gi)
{
    dr_group *g = &s->groups[gi];
    size_t k;
    g->bounds = dr_box_empty();
    g->magnitude = 0;
    if (g->count) {
        g->member_bounds = (durer_box *)dr_alloc_array(s, g->count, sizeof *g->member_bounds);
        if (!g->member_bounds) return DURER_ERROR_OUT_OF_MEMORY;
    }
    for (k = 0; k < g->count; k++) {
        const durer_member *m = &g->members[k];
        if (m->kind == DURER_MEMBER_INSTANCE) {
            dr_instance *in = &s->instances[m->id];
            in->bounds = dr_mat_box(in->m, s->groups[in->child].bounds);
        } else if (s->objects[m->id].type == DURER_OBJECT_CSG) {
            durer_status st = dr_csg_finish(s, &s->objects[m->id]);
            if (st != DURER_OK) return st;
        }
        g->member_bounds[k] = member_bounds(s, m);
        dr_box_union(&g->bounds, &g->member_bounds[k]);
        g->magnitude = fmax(g->magnitude, dr_box_magnitude(&g->member_bounds[k]));
    }
    return DURER_OK;
}

typedef struct walk_frame {
    uint32_t group;
    size_t next;
} walk_frame;

static durer_status walk_groups(durer_scene *s, uint32_t root, unsigned char *mark)
{
    walk_frame stack[DURER_MAX_NESTING + 2];
    int top = 0;
    durer_status st;
    if (mark[root] == MARK_DONE) return DURER_OK;
    stack[0].group = root;
    stack[0].next = 0;
    mark[root] = MARK_ACTIVE;
    while (top >= 0) {
        walk_frame *f = &stack[top];
        dr_group *g = &s->groups[f->group];
        uint32_t child = DURER_INVALID_ID;
        while (f->next < g->count && child == DURER_INVALID_ID) {
            const durer_member *m = &g->members[f->next++];
            if (m->kind == DURER_MEMBER_INSTANCE) child = s->instances[m->id].child;
            else if (s->objects[m->id].type == DURER_OBJECT_CSG) child = s->objects[m->id].u.csg.children;
        }
        if (child == DURER_INVALID_ID) {
            if ((st = finish_group(s, f->group)) != DURER_OK) return st;
            mark[f->group] = MARK_DONE;
            top--;
            continue;
        }
        if (mark[child] == MARK_ACTIVE)
            return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "commit: group %u contains itself through instances",
                            (unsigned)child);
        if (mark[child] == MARK_DONE) continue;
        if (top + 1 > DURER_MAX_NESTING)
            return dr_error(s, DURER_ERROR_LIMIT, "commit: instances nest deeper than %d levels", DURER_MAX_NESTING);
        top++;
        stack[top].group = child;
        stack[top].next = 0;
        mark[child] = MARK_ACTIVE;
    }
    return DURER_OK;
}

durer_status durer_scene_commit(durer_scene *s)
{
    unsigned char *mark;
    size_t i;
    durer_status st = dr_check_mutable(s, "durer_scene_commit");
    if (st) return st;
    /* Objects first (mesh structures), then groups bottom-up. */
    for (i = 0; i < s->object_count; i++) {
        const dr_shape_ops *ops = dr_shape_ops_of(s->objects[i].type);
        if (ops->commit && (st = ops->commit(s, &s->objects[i])) != DURER_OK) return st;
    }
    mark = (unsigned char *)dr_calloc(s, s->group_count, 1);
    if (!mark) return DURER_ERROR_OUT_OF_MEMORY;
    st = DURER_OK;
    for (i = 0; i < s->group_count && st == DURER_OK; i++) st = walk_groups(s, (uint32_t)i, mark);
    dr_free(s, mark, s->group_count);
    if (st) return st;
    for (i = 0; i < s->group_count; i++) {
        dr_group *g = &s->groups[i];
        int kind = s->options[DURER_OPTION_ACCEL];
        if (kind == DURER_ACCEL_AUTO) kind = dr_accel_choose(s, g);
        if (g->csg_owner) kind = DURER_ACCEL_NONE; /* CSG walks its children's spans itself */
        g->accel_kind = kind;
        if ((st = dr_accel_ops_of(kind)->build(s, g)) != DURER_OK) return st;
    }
    if ((st = dr_world_build(s)) != DURER_OK) return st;
    s->committed = 1;
    return DURER_OK;
}
