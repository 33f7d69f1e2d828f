/* parser.h -- what the scene-file parser's files share.
 *
 * The parser reads tokens and calls the public building API as it goes, in
 * file order, so object ids are the order of the object statements.  Each
 * object keyword is one function in the table of objects.c: adding a
 * keyword (CSG, say) is writing its dr_object_fn and adding one row. */
#ifndef DR_PARSE_PARSER_H
#define DR_PARSE_PARSER_H

#include "vec.h"
#include "parse/lexer.h"

/* An OBJ file this parse has loaded, known by its device, inode, size and
 * modification time; `object` is the mesh object made of it. */
typedef struct dr_obj_seen {
    unsigned long long dev, ino, size;
    long long mtime, mtime_ns;
    uint32_t object;
} dr_obj_seen;

typedef struct dr_parser {
    durer_scene *scene;
    dr_lexer lex;
    const char *name;     /* the file as messages name it */
    const char *base_dir; /* OBJ names resolve against it (NULL: as given) */
    uint32_t material;    /* MaterialIndex in force: sticky, in file order */
    uint32_t materials;   /* materials declared so far (file index = scene id) */
    int depth;            /* Group/Transform blocks open */
    durer_vec3 *scratch;  /* Polygon vertices, reused */
    size_t scratch_cap;
    dr_obj_seen *objs; /* OBJ files loaded so far: each is read and built once */
    size_t obj_count, obj_cap;
} dr_parser;

/* A dr_field initialiser, and a field's numbers as a colour. */
/* (clang-format would break a braced initialiser in a macro over lines) */
/* clang-format off */
#define DR_NO_TOKEN {NULL, 0, 0, 0}
/* clang-format on */
#define DR_FIELD(name, count, required, values)          \
    {                                                    \
        name, count, required, values, NULL, DR_NO_TOKEN \
    }
static inline durer_color dr_color3(const double v[3])
{
    durer_color c;
    c.r = v[0];
    c.g = v[1];
    c.b = v[2];
    return c;
}
static inline durer_vec3 dr_vec3_of(const double v[3]) { return dr_v3(v[0], v[1], v[2]); }

/* ------------------------------------------------------------- messages */

/* "name:line:col: " + message, recorded with dr_error. */
durer_status dr_parse_error(dr_parser *p, dr_token at, durer_status st, const char *fmt, ...);
/* "name:line:col: " + message, as a warning. */
void dr_parse_warning(dr_parser *p, dr_token at, const char *fmt, ...);
/* "expected WHAT after 'AFTER', found X" at `found`. */
durer_status dr_parse_expected(dr_parser *p, dr_token found, const char *what, dr_token after);
/* Re-raise a building call's error: "name:line:col: STATEMENT: message",
 * located at `at`, naming the statement by its keyword. */
durer_status dr_parse_relay(dr_parser *p, dr_token at, dr_token statement, durer_status st);

/* -------------------------------------------------------------- reading */

/* Read '{' after `keyword` into *open. */
durer_status dr_parse_open(dr_parser *p, dr_token keyword, dr_token *open);
/* Error for end of input inside `keyword`'s block opened at `open`. */
durer_status dr_parse_unterminated(dr_parser *p, dr_token keyword, dr_token open, dr_token at);
/* Read '}' closing `keyword` (what it holds is complete). */
durer_status dr_parse_close(dr_parser *p, dr_token keyword, dr_token open);
/* n finite numbers following `after`. */
durer_status dr_parse_numbers(dr_parser *p, dr_token after, double *out, int n);
durer_status dr_parse_vec3(dr_parser *p, dr_token after, durer_vec3 *out);
/* A count 0..max following `after`. */
durer_status dr_parse_count(dr_parser *p, dr_token after, uint32_t max, uint32_t *out);
/* A material index following `after`, of a material declared before. */
durer_status dr_parse_material_index(dr_parser *p, dr_token after, uint32_t *id);

/* A block of named fields in any order, each at most once:
 *   KEYWORD { name v... name v... }
 * `values` (count numbers) or `word` (count 0: one token) are preset to the
 * defaults by the caller; `at` tells whether and where a field was given. */
typedef struct dr_field {
    const char *name;
    int count;
    int required;
    double *values;
    dr_token *word;
    dr_token at;
} dr_field;
durer_status dr_parse_fields(dr_parser *p, dr_token keyword, dr_field *fields, size_t n);

/* A counted block:  KEYWORD { COUNT_NAME N item... }  with exactly N items.
 * `item` parses the item starting at `t` (its keyword); a token equal to
 * `uncounted` (NULL: none) is an item that does not count. `nouns` name one
 * item and several in messages ({"object", "objects"}).  `max` bounds N. */
typedef durer_status (*dr_item_fn)(dr_parser *p, void *ctx, dr_token t);
durer_status dr_parse_counted(dr_parser *p, dr_token keyword, const char *count_name, uint32_t max,
                              const char *const nouns[2], const char *uncounted, dr_item_fn item, void *ctx);
/* Unknown keyword `t` inside `where`; `expected` lists what may come. */
durer_status dr_parse_unknown(dr_parser *p, dr_token t, const char *where, const char *expected);

/* Enter or leave a Group/Transform block, refusing nesting deeper than
 * DURER_MAX_NESTING. */
durer_status dr_parse_enter(dr_parser *p, dr_token keyword);
void dr_parse_leave(dr_parser *p);

/* -------------------------------------------------------------- objects */

/* Parse the object statement whose keyword is `keyword` into `group`. */
typedef durer_status (*dr_object_fn)(dr_parser *p, uint32_t group, dr_token keyword);
/* 1 when `t` is an object keyword. */
int dr_is_object_keyword(dr_token t);
/* Parse the statement of object keyword `keyword` (dr_is_object_keyword). */
durer_status dr_parse_object(dr_parser *p, uint32_t group, dr_token keyword);
/* "Group, Transform, Sphere, ..." for messages, into buf; returns buf. */
const char *dr_object_keywords(char *buf, size_t size);

/* Transform ops (Scale, Translate, XRotate, Matrix, ...) from the next token
 * on, composed into m (first listed = outermost); stops before the first
 * token that is not an op. */
durer_status dr_parse_transform_ops(dr_parser *p, double m[16]);
/* "Scale, UniformScale, ..." for messages. */
extern const char dr_transform_op_names[];

/* Top-level blocks with a scene-wide effect. */
durer_status dr_parse_materials(dr_parser *p, dr_token keyword);
durer_status dr_parse_lights(dr_parser *p, dr_token keyword);

#endif
