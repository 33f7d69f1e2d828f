/* objects.c -- object statements: one function per keyword, in one table.
 *
 * Each primitive statement adds one object, in file order, so object ids
 * count the statements (a TriangleMesh is one object).  A Group only scopes
 * its statements: they go into the group being filled.  A Transform becomes
 * a new group holding its object, placed by an instance with the composed
 * matrix; nested Transforms nest instances.  Each OBJ file is read and
 * built once: later TriangleMesh statements of the same file (the same
 * device, inode, size and modification time, however the path is spelt)
 * add objects that share the first one's mesh (durer_scene_share_mesh). */
#include "shapes/shape.h"
#include "matrix.h"
#include "memory.h"
#include "parse/input.h"
#include "parse/parser.h"

#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#define FIELD(name, count, values) DR_FIELD(name, count, 1, values)

static durer_status parse_sphere(dr_parser *p, uint32_t group, dr_token kw)
{
    double c[3], r;
    dr_field f[2] = {FIELD("center", 3, c), FIELD("radius", 1, &r)};
    durer_status st = dr_parse_fields(p, kw, f, 2);
    if (st) return st;
    return dr_parse_relay(p, kw, kw, durer_scene_add_sphere(p->scene, group, dr_vec3_of(c), r, p->material, NULL));
}

static durer_status parse_plane(dr_parser *p, uint32_t group, dr_token kw)
{
    double n[3], d;
    dr_field f[2] = {FIELD("normal", 3, n), FIELD("offset", 1, &d)};
    durer_status st = dr_parse_fields(p, kw, f, 2);
    if (st) return st;
    return dr_parse_relay(p, kw, kw, durer_scene_add_plane(p->scene, group, dr_vec3_of(n), d, p->material, NULL));
}

static durer_status parse_triangle(dr_parser *p, uint32_t group, dr_token kw)
{
    double a[3], b[3], c[3];
    dr_field f[3] = {FIELD("vertex0", 3, a), FIELD("vertex1", 3, b), FIELD("vertex2", 3, c)};
    durer_status st = dr_parse_fields(p, kw, f, 3);
    if (st) return st;
    return dr_parse_relay(
        p, kw, kw,
        durer_scene_add_triangle(p->scene, group, dr_vec3_of(a), dr_vec3_of(b), dr_vec3_of(c), p->material, NULL));
}

static durer_status parse_box(dr_parser *p, uint32_t group, dr_token kw)
{
    double lo[3], hi[3];
    dr_field f[2] = {FIELD("min", 3, lo), FIELD("max", 3, hi)};
    durer_status st = dr_parse_fields(p, kw, f, 2);
    if (st) return st;
    return dr_parse_relay(p, kw, kw,
                          durer_scene_add_box(p->scene, group, dr_vec3_of(lo), dr_vec3_of(hi), p->material, NULL));
}

/* The file at path as the OBJ cache knows it; 0 when it cannot be stat'ed
 * (the load then reports why). */
static int obj_identity(const char *path, dr_obj_seen *id)
{
    struct stat sb;
    if (stat(path, &sb) != 0) return 0;
    memset(id, 0, sizeof *id);
    id->dev = (unsigned long long)sb.st_dev;
    id->ino = (unsigned long long)sb.st_ino;
    id->size = (unsigned long long)sb.st_size;
    id->mtime = (long long)sb.st_mtim.tv_sec;
    id->mtime_ns = (long long)sb.st_mtim.tv_nsec;
    return 1;
}

static const dr_obj_seen *obj_seen(const dr_parser *p, const dr_obj_seen *id)
{
    size_t k;
    for (k = 0; k < p->obj_count; k++) {
        const dr_obj_seen *e = &p->objs[k];
        if (e->dev == id->dev && e->ino == id->ino && e->size == id->size && e->mtime == id->mtime &&
            e->mtime_ns == id->mtime_ns)
            return e;
    }
    return NULL;
}

static durer_status parse_triangle_mesh(dr_parser *p, uint32_t group, dr_token kw)
{
    dr_token file;
    dr_field f[1] = {{"obj_file", 0, 1, NULL, NULL, DR_NO_TOKEN}};
    dr_obj_seen id;
    const dr_obj_seen *seen = NULL;
    int known;
    char *path;
    durer_status st;
    f[0].word = &file;
    if ((st = dr_parse_fields(p, kw, f, 1))) return st;
    path = dr_path_join(p->scene, p->base_dir, file.text, file.len);
    if (!path) return DURER_ERROR_OUT_OF_MEMORY;
    known = obj_identity(path, &id);
    if (known) seen = obj_seen(p, &id);
    if (seen) {
        st = durer_scene_share_mesh(p->scene, group, seen->object, p->material, NULL);
    } else {
        st = durer_scene_load_obj(p->scene, group, path, p->material, &id.object);
        if (st == DURER_OK && known &&
            (st = dr_reserve(p->scene, (void **)&p->objs, &p->obj_cap, p->obj_count + 1, sizeof *p->objs)) == DURER_OK)
            p->objs[p->obj_count++] = id;
    }
    dr_free(p->scene, path, strlen(path) + 1);
    return dr_parse_relay(p, file, kw, st);
}

/* Polygon { numVertices N vertex V ... } */
typedef struct polygon_ctx {
    dr_token keyword;
    size_t n;
} polygon_ctx;

static durer_status polygon_vertex(dr_parser *p, void *ctx, dr_token t)
{
    polygon_ctx *c = (polygon_ctx *)ctx;
    durer_status st;
    if (!dr_token_is(t, "vertex")) return dr_parse_unknown(p, t, "in Polygon", "'vertex' or '}'");
    if ((st = dr_reserve(p->scene, (void **)&p->scratch, &p->scratch_cap, c->n + 1, sizeof *p->scratch))) return st;
    if ((st = dr_parse_vec3(p, t, &p->scratch[c->n]))) return st;
    c->n++;
    return DURER_OK;
}

static const char *const vertex_nouns[2] = {"vertex", "vertices"};

static durer_status parse_polygon(dr_parser *p, uint32_t group, dr_token kw)
{
    polygon_ctx c;
    durer_status st;
    c.keyword = kw;
    c.n = 0;
    st = dr_parse_counted(p, kw, "numVertices", DURER_MAX_POLYGON_VERTICES, vertex_nouns, NULL, polygon_vertex, &c);
    if (st) return st;
    return dr_parse_relay(p, kw, kw, durer_scene_add_polygon(p->scene, group, p->scratch, c.n, p->material, NULL));
}

/* Group { numObjects N  MaterialIndex I  object ... } */
static durer_status group_member(dr_parser *p, void *ctx, dr_token t)
{
    char expected[512], objects[256];
    uint32_t group = *(const uint32_t *)ctx;
    if (dr_token_is(t, "MaterialIndex")) return dr_parse_material_index(p, t, &p->material);
    if (dr_is_object_keyword(t)) return dr_parse_object(p, group, t);
    snprintf(expected, sizeof expected, "an object (%s), 'MaterialIndex' or '}'",
             dr_object_keywords(objects, sizeof objects));
    return dr_parse_unknown(p, t, "in Group", expected);
}

static const char *const object_nouns[2] = {"object", "objects"};

static durer_status parse_group(dr_parser *p, uint32_t group, dr_token kw)
{
    durer_status st = dr_parse_enter(p, kw);
    if (st) return st;
    st = dr_parse_counted(p, kw, "numObjects", DURER_MAX_OBJECTS, object_nouns, "MaterialIndex", group_member, &group);
    dr_parse_leave(p);
    return st;
}

/* Transform { op ... object } */
static durer_status transform_body(dr_parser *p, uint32_t group, dr_token kw)
{
    char expected[512], objects[256];
    double m[16];
    dr_token open, t;
    uint32_t child;
    durer_status st;
    if ((st = dr_parse_open(p, kw, &open)) || (st = dr_parse_transform_ops(p, m))) return st;
    t = dr_lex_next(&p->lex);
    if (dr_token_eof(t)) return dr_parse_unterminated(p, kw, open, t);
    if (dr_token_is(t, "}"))
        return dr_parse_error(p, t, DURER_ERROR_PARSE, "expected an object in Transform (opened at %ld:%ld), found '}'",
                              open.line, open.col);
    if (!dr_is_object_keyword(t)) {
        snprintf(expected, sizeof expected, "a transform (%s) or an object (%s)", dr_transform_op_names,
                 dr_object_keywords(objects, sizeof objects));
        return dr_parse_unknown(p, t, "in Transform", expected);
    }
    /* The instance goes in before its contents: instance ids follow the
     * order of the Transform statements, as object ids follow theirs. */
    if ((st = dr_parse_relay(p, kw, kw, durer_scene_add_group(p->scene, &child))) ||
        (st = dr_parse_relay(p, kw, kw, durer_scene_add_instance(p->scene, group, child, m, NULL))))
        return st;
    if ((st = dr_parse_object(p, child, t))) return st;
    return dr_parse_close(p, kw, open);
}

/* Parse a block's body one nesting level deeper (Transform, CSG). */
static durer_status nested(dr_parser *p, uint32_t group, dr_token kw, dr_object_fn body)
{
    durer_status st = dr_parse_enter(p, kw);
    if (st) return st;
    st = body(p, group, kw);
    dr_parse_leave(p);
    return st;
}

static durer_status parse_transform(dr_parser *p, uint32_t group, dr_token kw)
{
    return nested(p, group, kw, transform_body);
}

/* CSG { operation union|intersection|difference  object ... } (issue 4).
 * The CSG object goes in before its children, as object ids follow the
 * statements; they fill a new children group and are checked as each is
 * read, so that an error has its line.  A Group among them is one child,
 * the union of its members, drawn by an identity instance.  MaterialIndex
 * may come between children, as in a Group. */
static durer_status csg_body(dr_parser *p, uint32_t group, dr_token kw)
{
    static const char *const ops[3] = {"union", "intersection", "difference"};
    char expected[512], objects[256];
    double identity[16];
    dr_token open, word, t;
    uint32_t children, holder;
    size_t first;
    int op;
    durer_status st;
    if ((st = dr_parse_open(p, kw, &open))) return st;
    word = dr_lex_next(&p->lex);
    if (!dr_token_is(word, "operation")) return dr_parse_expected(p, word, "'operation'", open);
    t = dr_lex_next(&p->lex);
    for (op = 0; op < 3 && !dr_token_is(t, ops[op]); op++) continue;
    if (op == 3) return dr_parse_expected(p, t, "'union', 'intersection' or 'difference'", word);
    if ((st = dr_parse_relay(p, kw, kw, durer_scene_add_group(p->scene, &children))) ||
        (st = dr_parse_relay(p, kw, kw, durer_scene_add_csg(p->scene, group, (durer_csg_op)op, children, NULL))))
        return st;
    dr_mat_identity(identity);
    for (;;) {
        t = dr_lex_next(&p->lex);
        if (dr_token_eof(t)) return dr_parse_unterminated(p, kw, open, t);
        if (dr_token_is(t, "}")) break;
        if (dr_token_is(t, "MaterialIndex")) {
            if ((st = dr_parse_material_index(p, t, &p->material))) return st;
            continue;
        }
        if (!dr_is_object_keyword(t)) {
            snprintf(expected, sizeof expected, "an object (%s), 'MaterialIndex' or '}'",
                     dr_object_keywords(objects, sizeof objects));
            return dr_parse_unknown(p, t, "in CSG", expected);
        }
        first = durer_scene_group_size(p->scene, children);
        holder = children;
        if (dr_token_is(t, "Group") &&
            ((st = dr_parse_relay(p, t, t, durer_scene_add_group(p->scene, &holder))) ||
             (st = dr_parse_relay(p, t, t, durer_scene_add_instance(p->scene, children, holder, identity, NULL)))))
            return st;
        if ((st = dr_parse_object(p, holder, t)) ||
            (st = dr_parse_relay(p, t, kw, dr_csg_check_children(p->scene, children, first))))
            return st;
    }
    if (durer_scene_group_size(p->scene, children) < 2)
        return dr_parse_error(p, t, DURER_ERROR_PARSE,
                              "expected two or more objects in CSG (opened at %ld:%ld), found %lu", open.line, open.col,
                              (unsigned long)durer_scene_group_size(p->scene, children));
    return DURER_OK;
}

static durer_status parse_csg(dr_parser *p, uint32_t group, dr_token kw) { return nested(p, group, kw, csg_body); }

/* ---------------------------------------------------------------- table */

static const struct object_keyword {
    const char *name;
    dr_object_fn parse;
} object_keywords[] = {
    {"Group", parse_group}, {"Transform", parse_transform}, {"Sphere", parse_sphere},
    {"Plane", parse_plane}, {"Triangle", parse_triangle},   {"TriangleMesh", parse_triangle_mesh},
    {"Box", parse_box},     {"Polygon", parse_polygon},     {"CSG", parse_csg},
};
#define OBJECT_KEYWORDS (sizeof object_keywords / sizeof object_keywords[0])

static const struct object_keyword *find_object(dr_token t)
{
    size_t i;
    for (i = 0; i < OBJECT_KEYWORDS; i++)
        if (dr_token_is(t, object_keywords[i].name)) return &object_keywords[i];
    return NULL;
}

int dr_is_object_keyword(dr_token t) { return find_object(t) != NULL; }

durer_status dr_parse_object(dr_parser *p, uint32_t group, dr_token keyword)
{
    const struct object_keyword *k = find_object(keyword);
    return k ? k->parse(p, group, keyword) : DURER_ERROR_PARSE;
}

const char *dr_object_keywords(char *buf, size_t size)
{
    size_t i, o = 0;
    buf[0] = '\0';
    for (i = 0; i < OBJECT_KEYWORDS && o < size; i++)
        o += (size_t)snprintf(buf + o, size - o, "%s%s", i ? ", " : "", object_keywords[i].name);
    return buf;
}
