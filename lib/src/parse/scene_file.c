/* scene_file.c -- durer_scene_load and durer_scene_load_memory: the top
 * level of a scene file (cameras, Background, Lights, Materials, the Group)
 * and the scene-wide defaults the course applies. */
#include "memory.h"
#include "scene.h"
#include "parse/input.h"
#include "parse/messages.h"
#include "parse/parser.h"

#include <errno.h>
#include <string.h>

/* OrthographicCamera { center direction up size } and
 * PerspectiveCamera { center direction up angle }, angle the full field of
 * view in degrees (vertical; the course's images are square). */
static durer_status parse_camera(dr_parser *p, dr_token kw)
{
    int ortho = dr_token_is(kw, "OrthographicCamera");
    double center[3], direction[3], up[3], extent;
    dr_field f[4] = {DR_FIELD("center", 3, 1, center), DR_FIELD("direction", 3, 1, direction), DR_FIELD("up", 3, 1, up),
                     DR_FIELD(ortho ? "size" : "angle", 1, 1, &extent)};
    durer_camera c;
    durer_status st = dr_parse_fields(p, kw, f, 4);
    if (st) return st;
    memset(&c, 0, sizeof c);
    c.kind = ortho ? DURER_CAMERA_ORTHOGRAPHIC : DURER_CAMERA_PERSPECTIVE;
    c.position = dr_vec3_of(center);
    c.direction = dr_vec3_of(direction);
    c.up = dr_vec3_of(up);
    if (ortho) c.size = extent;
    else c.fov_degrees = extent;
    c.aspect = 0;
    return dr_parse_relay(p, kw, kw, durer_scene_set_camera(p->scene, &c));
}

/* Background { color C ambientLight C }, both optional. */
static durer_status parse_background(dr_parser *p, dr_token kw)
{
    double color[3] = {0.5, 0.5, 0.5}, ambient[3] = {0, 0, 0};
    dr_field f[2] = {DR_FIELD("color", 3, 0, color), DR_FIELD("ambientLight", 3, 0, ambient)};
    durer_status st = dr_parse_fields(p, kw, f, 2);
    if (st) return st;
    if ((st = dr_parse_relay(p, kw, kw, durer_scene_set_background(p->scene, dr_color3(color))))) return st;
    return dr_parse_relay(p, kw, kw, durer_scene_set_ambient(p->scene, dr_color3(ambient)));
}

static durer_status parse_top_group(dr_parser *p, dr_token kw) { return dr_parse_object(p, DURER_ROOT_GROUP, kw); }

/* Each top-level block at most once; the two cameras share one slot. */
static const struct top_block {
    const char *name;
    int slot;
    durer_status (*parse)(dr_parser *p, dr_token kw);
} top_blocks[] = {
    {"OrthographicCamera", 0, parse_camera}, {"PerspectiveCamera", 0, parse_camera},
    {"Background", 1, parse_background},     {"Lights", 2, dr_parse_lights},
    {"Materials", 3, dr_parse_materials},    {"Group", 4, parse_top_group},
};
#define TOP_BLOCKS (sizeof top_blocks / sizeof top_blocks[0])
#define TOP_SLOTS 5

static durer_status parse_file(dr_parser *p)
{
    dr_token seen[TOP_SLOTS], t;
    size_t i;
    durer_status st;
    memset(seen, 0, sizeof seen);
    for (;;) {
        t = dr_lex_next(&p->lex);
        if (dr_token_eof(t)) break;
        for (i = 0; i < TOP_BLOCKS && !dr_token_is(t, top_blocks[i].name); i++) {
        }
        if (i == TOP_BLOCKS)
            return dr_parse_unknown(p, t, "at top level",
                                    "OrthographicCamera, PerspectiveCamera, Background, Lights, Materials or Group");
        if (seen[top_blocks[i].slot].text)
            return dr_parse_error(p, t, DURER_ERROR_PARSE, "a second %s: a scene has one (the first is at %ld:%ld)",
                                  top_blocks[i].slot == 0 ? "camera" : top_blocks[i].name,
                                  seen[top_blocks[i].slot].line, seen[top_blocks[i].slot].col);
        seen[top_blocks[i].slot] = t;
        if ((st = top_blocks[i].parse(p, t))) return st;
    }
    /* The course renders a scene without lights in flat colour. */
    if (durer_scene_light_count(p->scene) == 0) {
        durer_color white = {1, 1, 1};
        return durer_scene_set_ambient(p->scene, white);
    }
    return DURER_OK;
}

static durer_status check_empty(durer_scene *s, const char *call)
{
    durer_status st = dr_check_mutable(s, call);
    if (st) return st;
    if (s->object_count || s->instance_count || s->material_count || s->light_count || s->group_count > 1 ||
        s->has_camera)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: the scene must be empty (this one already has content)",
                        call);
    return DURER_OK;
}

static durer_status parse_text(durer_scene *s, const char *text, size_t length, const char *name, const char *base_dir)
{
    dr_parser p;
    durer_status st;
    memset(&p, 0, sizeof p);
    p.scene = s;
    p.name = name ? name : "<memory>";
    p.base_dir = base_dir;
    p.material = DURER_DEFAULT_MATERIAL;
    dr_lexer_init(&p.lex, text, length);
    st = parse_file(&p);
    dr_free(s, p.scratch, p.scratch_cap * sizeof *p.scratch);
    dr_free(s, p.objs, p.obj_cap * sizeof *p.objs);
    return st;
}

durer_status durer_scene_load_memory(durer_scene *s, const char *text, size_t length, const char *name,
                                     const char *base_dir)
{
    static const char call[] = "durer_scene_load_memory";
    dr_message_scope scope;
    durer_status st = check_empty(s, call);
    if (st) return st;
    if (!text && length) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: text is NULL", call);
    dr_scope_begin(&scope, s);
    return dr_scope_end(&scope, parse_text(s, text ? text : "", length, name, base_dir));
}

/* The folder part of path, with its final '/' ("" when there is none). */
static char *folder_of(durer_scene *s, const char *path)
{
    const char *slash = strrchr(path, '/');
    return dr_path_join(s, NULL, path, slash ? (size_t)(slash - path) + 1 : 0);
}

durer_status durer_scene_load(durer_scene *s, const char *path)
{
    static const char call[] = "durer_scene_load";
    dr_message_scope scope;
    char *text = NULL, *dir;
    size_t length, cap;
    durer_status st = check_empty(s, call);
    if (st) return st;
    if (!path) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: path is NULL", call);
    dr_scope_begin(&scope, s);
    st = dr_read_file(s, path, &text, &length, &cap);
    if (st == DURER_ERROR_IO) {
        st = dr_error(s, st, "%s: cannot read the scene file: %s", path, strerror(errno));
    } else if (st == DURER_OK) {
        dir = folder_of(s, path);
        st = dir ? parse_text(s, text, length, path, dir) : DURER_ERROR_OUT_OF_MEMORY;
        if (dir) dr_free(s, dir, strlen(dir) + 1);
        dr_free(s, text, cap);
    }
    return dr_scope_end(&scope, st);
}
