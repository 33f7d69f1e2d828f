/* reader.c -- durer-verify's own reader of the scene format, so that the
 * judge does not trust durer's parser (issue 20).  Written from
 * docs/scene-format.md and the scenes, apart from lib/src/parse: it shares
 * no code with it and reads only what the structure compares (objects,
 * their transforms and materials, the materials, the lights); cameras and
 * the background are skipped.  It trusts its input as far as the format says
 * and no further: any surprise is an error naming the file and line. */
#include "verify.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

typedef struct reader {
    const char *path;
    char *text;  /* the whole file */
    char *at;    /* the next character */
    int line;
    char tok[512];
    int tok_line;
    vf_structure *st;
    uint32_t next_object;
    uint32_t material; /* the MaterialIndex in force */
    char dir[4096];    /* the scene's folder, for OBJ files */
    char *err;
    size_t err_size;
    int failed;
} reader;

static int fail(reader *r, const char *fmt, ...)
{
    va_list ap;
    size_t n;
    if (r->failed) return -1;
    r->failed = 1;
    n = (size_t)snprintf(r->err, r->err_size, "verify's reader: %s:%d: ", r->path, r->tok_line);
    va_start(ap, fmt);
    if (n < r->err_size) vsnprintf(r->err + n, r->err_size - n, fmt, ap);
    va_end(ap);
    return -1;
}

static char *read_file(const char *path, char *err, size_t err_size)
{
    FILE *f = fopen(path, "rb");
    long n;
    char *text;
    if (!f) {
        snprintf(err, err_size, "verify's reader: %s: %s", path, strerror(errno));
        return NULL;
    }
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    text = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (!text || fread(text, 1, (size_t)n, f) != (size_t)n) {
        snprintf(err, err_size, "verify's reader: %s: cannot read", path);
        free(text);
        fclose(f);
        return NULL;
    }
    text[n] = '\0';
    fclose(f);
    return text;
}

/* ------------------------------------------------------------- tokens */

/* The next token into r->tok ("" at the end): '{' and '}' alone, '#' to
 * the end of the line skipped. */
static const char *next(reader *r)
{
    size_t n = 0;
    for (;;) {
        while (*r->at && isspace((unsigned char)*r->at)) r->line += *r->at++ == '\n';
        if (*r->at != '#') break;
        while (*r->at && *r->at != '\n') r->at++;
    }
    r->tok_line = r->line;
    if (*r->at == '{' || *r->at == '}') {
        r->tok[n++] = *r->at++;
    } else {
        while (*r->at && !isspace((unsigned char)*r->at) && *r->at != '{' && *r->at != '}' && *r->at != '#' &&
               n + 1 < sizeof r->tok)
            r->tok[n++] = *r->at++;
    }
    r->tok[n] = '\0';
    return r->tok;
}

static int is(const reader *r, const char *word) { return strcmp(r->tok, word) == 0; }

static int expect(reader *r, const char *word)
{
    next(r);
    return is(r, word) ? 0 : fail(r, "expected '%s', found '%s'", word, r->tok);
}

static int number(reader *r, double *out)
{
    char *end;
    next(r);
    *out = strtod(r->tok, &end);
    if (!r->tok[0] || *end || !isfinite(*out)) return fail(r, "expected a number, found '%s'", r->tok);
    return 0;
}

static int numbers(reader *r, double *out, int n)
{
    int k;
    for (k = 0; k < n; k++)
        if (number(r, &out[k]) != 0) return -1;
    return 0;
}

static int whole(reader *r, long *out)
{
    double v;
    if (number(r, &v) != 0) return -1;
    if (v != floor(v) || v < 0 || v > 4294967295.0) return fail(r, "expected a whole number, found '%s'", r->tok);
    *out = (long)v;
    return 0;
}

/* Skip a block whose '{' is next, with everything inside. */
static int skip_block(reader *r)
{
    int depth = 0;
    if (expect(r, "{") != 0) return -1;
    for (depth = 1; depth > 0;) {
        next(r);
        if (!r->tok[0]) return fail(r, "the file ends inside a block");
        depth += is(r, "{") - is(r, "}");
    }
    return 0;
}

/* ----------------------------------------------------------- matrices */

static void mat_identity(double m[16])
{
    int k;
    for (k = 0; k < 16; k++) m[k] = k % 5 == 0;
}

/* A right-handed rotation by `degrees` about the unit axis (x, y, z):
 * Rodrigues' formula, R = c I + s [a]x + (1 - c) a a^T. */
static void rotation(double m[16], double x, double y, double z, double degrees)
{
    double a = degrees * PI / 180, c = cos(a), s = sin(a), t = 1 - c;
    mat_identity(m);
    m[0] = c + t * x * x, m[1] = t * x * y - s * z, m[2] = t * x * z + s * y;
    m[4] = t * x * y + s * z, m[5] = c + t * y * y, m[6] = t * y * z - s * x;
    m[8] = t * x * z - s * y, m[9] = t * y * z + s * x, m[10] = c + t * z * z;
}

/* The ops of a Transform block up to its object (or '}' for a texture's):
 * each multiplies on the right, so the first listed acts last.  The token
 * after the ops is left in r->tok. */
static int transform_ops(reader *r, double m[16])
{
    mat_identity(m);
    for (;;) {
        double op[16], v[4];
        next(r);
        mat_identity(op);
        if (is(r, "Scale")) {
            if (numbers(r, v, 3) != 0) return -1;
            op[0] = v[0], op[5] = v[1], op[10] = v[2];
        } else if (is(r, "UniformScale")) {
            if (number(r, v) != 0) return -1;
            op[0] = op[5] = op[10] = v[0];
        } else if (is(r, "Translate")) {
            if (numbers(r, v, 3) != 0) return -1;
            op[3] = v[0], op[7] = v[1], op[11] = v[2];
        } else if (is(r, "XRotate") || is(r, "YRotate") || is(r, "ZRotate")) {
            char axis = r->tok[0];
            if (number(r, v) != 0) return -1;
            rotation(op, axis == 'X', axis == 'Y', axis == 'Z', v[0]);
        } else if (is(r, "Rotate")) {
            double len;
            if (expect(r, "{") != 0 || numbers(r, v, 4) != 0 || expect(r, "}") != 0) return -1;
            len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            if (len == 0) return fail(r, "Rotate about a zero axis");
            rotation(op, v[0] / len, v[1] / len, v[2] / len, v[3]);
        } else if (is(r, "Matrix")) {
            if (expect(r, "{") != 0 || numbers(r, op, 16) != 0 || expect(r, "}") != 0) return -1;
        } else {
            return 0;
        }
        vf_mat_mul(m, op, m);
    }
}

/* ---------------------------------------------------------- materials */

static int material_index(reader *r, uint32_t *out)
{
    long i;
    if (whole(r, &i) != 0) return -1;
    if ((size_t)i >= r->st->material_count) return fail(r, "material index %ld is not declared before", i);
    *out = (uint32_t)i;
    return 0;
}

static int phong_material(reader *r, vf_material_desc *m)
{
    double ignored[3];
    m->kind = DURER_MATERIAL_PHONG;
    m->phong[0] = m->phong[1] = m->phong[2] = 1; /* the course's defaults */
    m->phong[6] = 1;
    if (expect(r, "{") != 0) return -1;
    for (next(r); !is(r, "}"); next(r)) {
        if (is(r, "diffuseColor")) {
            if (numbers(r, m->phong, 3) != 0) return -1;
        } else if (is(r, "specularColor")) {
            if (numbers(r, m->phong + 3, 3) != 0) return -1;
        } else if (is(r, "exponent")) {
            if (number(r, m->phong + 6) != 0) return -1;
        } else if (is(r, "reflectiveColor") || is(r, "transparentColor")) {
            if (numbers(r, ignored, 3) != 0) return -1;
        } else if (is(r, "indexOfRefraction")) {
            if (number(r, ignored) != 0) return -1;
        } else {
            return fail(r, "unexpected '%s' in a material", r->tok);
        }
    }
    return 0;
}

/* Checkerboard, Noise, Marble, Wood: [Transform { ops }] two material
 * indices (and the noises' numbers).  A noise stands in as its first. */
static int pattern_material(reader *r, vf_material_desc *m, int checker)
{
    uint32_t ab[2];
    int got = 0;
    double ignored;
    mat_identity(m->matrix);
    if (expect(r, "{") != 0) return -1;
    for (next(r); !is(r, "}"); next(r)) {
        if (is(r, "Transform")) {
            if (expect(r, "{") != 0 || transform_ops(r, m->matrix) != 0) return -1;
            if (!is(r, "}")) return fail(r, "expected an op or '}' in a texture's Transform, found '%s'", r->tok);
        } else if (is(r, "materialIndex") && got < 2) {
            if (material_index(r, &ab[got++]) != 0) return -1;
        } else if (!checker && (is(r, "octaves") || is(r, "frequency") || is(r, "amplitude"))) {
            if (number(r, &ignored) != 0) return -1;
        } else {
            return fail(r, "unexpected '%s' in a texture", r->tok);
        }
    }
    if (got != 2) return fail(r, "a texture needs two materialIndex");
    if (checker) {
        m->kind = DURER_MATERIAL_CHECKER;
        m->a = ab[0];
        m->b = ab[1];
    } else {
        *m = r->st->materials[ab[0]];
    }
    return 0;
}

static int materials(reader *r)
{
    long n, k;
    if (expect(r, "{") != 0 || expect(r, "numMaterials") != 0 || whole(r, &n) != 0) return -1;
    for (k = 0; k < n; k++) {
        vf_material_desc *m, made;
        int rc;
        next(r);
        memset(&made, 0, sizeof made);
        if (is(r, "Material") || is(r, "PhongMaterial")) rc = phong_material(r, &made);
        else if (is(r, "Checkerboard")) rc = pattern_material(r, &made, 1);
        else if (is(r, "Noise") || is(r, "Marble") || is(r, "Wood")) rc = pattern_material(r, &made, 0);
        else rc = fail(r, "expected a material, found '%s'", r->tok);
        if (rc != 0) return -1;
        if (!(m = vf_structure_add_material(r->st))) return fail(r, "out of memory");
        *m = made;
    }
    return expect(r, "}");
}

/* DirectionalLight { direction color } and PointLight { position color
 * [attenuation c l q] } (default 1 0 0), fields in any order. */
static int light(reader *r, vf_light_desc *l)
{
    int point = is(r, "PointLight"), seen_at = 0, seen_color = 0;
    double at[3], color[3], att[3] = {1, 0, 0};
    const char *at_name = point ? "position" : "direction";
    if (!point && !is(r, "DirectionalLight")) return fail(r, "expected a light, found '%s'", r->tok);
    if (expect(r, "{") != 0) return -1;
    for (next(r); !is(r, "}"); next(r)) {
        if (is(r, at_name) && !seen_at++) {
            if (numbers(r, at, 3) != 0) return -1;
        } else if (is(r, "color") && !seen_color++) {
            if (numbers(r, color, 3) != 0) return -1;
        } else if (point && is(r, "attenuation")) {
            if (numbers(r, att, 3) != 0) return -1;
        } else {
            return fail(r, "unexpected '%s' in a light", r->tok);
        }
    }
    if (!seen_at || !seen_color) return fail(r, "a light needs %s and color", at_name);
    vf_light_numbers(l->v, point ? DURER_LIGHT_POINT : DURER_LIGHT_DIRECTIONAL, at, color, att);
    return 0;
}

static int lights(reader *r)
{
    long n, k;
    if (expect(r, "{") != 0 || expect(r, "numLights") != 0 || whole(r, &n) != 0) return -1;
    for (k = 0; k < n; k++) {
        vf_light_desc *l, made;
        next(r);
        if (light(r, &made) != 0) return -1;
        if (!(l = vf_structure_add_light(r->st))) return fail(r, "out of memory");
        *l = made;
    }
    return expect(r, "}");
}

/* ------------------------------------------------------------ objects */

/* The named fields of a primitive's block, in any order: each name with
 * how many numbers follow it. */
typedef struct field {
    const char *name;
    int count;
    double v[3];
    int seen;
} field;

static int fields(reader *r, field *f, int n)
{
    int k;
    if (expect(r, "{") != 0) return -1;
    for (next(r); !is(r, "}"); next(r)) {
        for (k = 0; k < n && !is(r, f[k].name); k++) continue;
        if (k == n || f[k].seen) return fail(r, "unexpected '%s'", r->tok);
        if (numbers(r, f[k].v, f[k].count) != 0) return -1;
        f[k].seen = 1;
    }
    for (k = 0; k < n; k++)
        if (!f[k].seen) return fail(r, "'%s' is missing", f[k].name);
    return 0;
}

static vf_shape *new_shape(reader *r, int type, const double w[16], uint32_t csg, size_t numbers_count)
{
    vf_shape *sh = vf_structure_add_shape(r->st);
    if (!sh || !(sh->v = malloc((numbers_count ? numbers_count : 1) * sizeof *sh->v))) {
        fail(r, "out of memory");
        return NULL;
    }
    sh->object = r->next_object++;
    sh->type = type;
    sh->material = r->material;
    sh->csg_parent = csg;
    sh->count = numbers_count;
    memcpy(sh->world, w, sizeof sh->world);
    return sh;
}

/* An OBJ file's v and f lines (the format's subset, docs/scene-format.md). */
static int obj_file(reader *r, const char *name, vf_shape *sh)
{
    char path[8192], *text, *line;
    size_t vcap = 0, icap = 0, vcount = 0;
    int lineno = 0;
    if (name[0] == '/') snprintf(path, sizeof path, "%s", name);
    else snprintf(path, sizeof path, "%s%s", r->dir, name);
    if (!(text = read_file(path, r->err, r->err_size))) {
        r->failed = 1;
        return -1;
    }
    sh->count = 0;
    for (line = text; line && *line;) {
        char *end = strchr(line, '\n'), *p, *word;
        lineno++;
        if (end) *end = '\0';
        word = strtok(line, " \t\r");
        if (word && strcmp(word, "v") == 0) {
            int k;
            if (sh->count + 3 > vcap) {
                double *grown;
                vcap = vcap ? 2 * vcap : 300;
                if (!(grown = realloc(sh->v, vcap * sizeof *grown))) return fail(r, "out of memory");
                sh->v = grown;
            }
            for (k = 0; k < 3; k++) {
                p = strtok(NULL, " \t\r");
                if (!p) {
                    free(text);
                    return fail(r, "%s:%d: a vertex needs three numbers", path, lineno);
                }
                sh->v[sh->count++] = strtod(p, NULL);
            }
            vcount++;
        } else if (word && strcmp(word, "f") == 0) {
            long corner[3], first = -1, prev = -1;
            int k = 0;
            while ((p = strtok(NULL, " \t\r")) != NULL) {
                long i = strtol(p, NULL, 10);
                i = i < 0 ? (long)vcount + i : i - 1;
                if (i < 0 || i >= (long)vcount) {
                    free(text);
                    return fail(r, "%s:%d: face index out of range", path, lineno);
                }
                /* A fan from the first corner. */
                if (k == 0) first = i;
                else if (k >= 2) {
                    if (sh->index_count + 3 > icap) {
                        uint32_t *grown;
                        icap = icap ? 2 * icap : 300;
                        if (!(grown = realloc(sh->index, icap * sizeof *grown))) return fail(r, "out of memory");
                        sh->index = grown;
                    }
                    corner[0] = first, corner[1] = prev, corner[2] = i;
                    sh->index[sh->index_count++] = (uint32_t)corner[0];
                    sh->index[sh->index_count++] = (uint32_t)corner[1];
                    sh->index[sh->index_count++] = (uint32_t)corner[2];
                }
                prev = i;
                k++;
            }
        }
        line = end ? end + 1 : NULL;
    }
    free(text);
    return 0;
}

static int object(reader *r, const double w[16], uint32_t csg, int depth);

/* Objects and MaterialIndex up to '}', counting the objects. */
static int members(reader *r, const double w[16], uint32_t csg, int depth, long *count)
{
    *count = 0;
    for (next(r); !is(r, "}"); next(r)) {
        if (!r->tok[0]) return fail(r, "the file ends inside a block");
        if (is(r, "MaterialIndex")) {
            if (material_index(r, &r->material) != 0) return -1;
            continue;
        }
        if (object(r, w, csg, depth) != 0) return -1;
        ++*count;
    }
    return 0;
}

/* The object whose keyword is in r->tok. */
static int object(reader *r, const double w[16], uint32_t csg, int depth)
{
    vf_shape *sh;
    if (depth > DURER_MAX_NESTING + 1) return fail(r, "nested too deeply");
    if (is(r, "Group")) {
        long n, got;
        if (expect(r, "{") != 0 || expect(r, "numObjects") != 0 || whole(r, &n) != 0) return -1;
        if (members(r, w, csg, depth + 1, &got) != 0) return -1;
        return got == n ? 0 : fail(r, "numObjects %ld, found %ld", n, got);
    }
    if (is(r, "Transform")) {
        double m[16], wm[16];
        if (expect(r, "{") != 0 || transform_ops(r, m) != 0) return -1;
        vf_mat_mul(w, m, wm);
        if (object(r, wm, csg, depth + 1) != 0) return -1;
        return expect(r, "}");
    }
    if (is(r, "CSG")) {
        static const char *const ops[3] = {"union", "intersection", "difference"};
        long got;
        int op;
        if (!(sh = new_shape(r, DURER_OBJECT_CSG, w, csg, 0))) return -1;
        if (expect(r, "{") != 0 || expect(r, "operation") != 0) return -1;
        next(r);
        for (op = 0; op < 3 && !is(r, ops[op]); op++) continue;
        if (op == 3) return fail(r, "unknown CSG operation '%s'", r->tok);
        sh->csg_op = op;
        return members(r, w, sh->object, depth + 1, &got);
    }
    if (is(r, "Sphere")) {
        field f[2] = {{"center", 3, {0}, 0}, {"radius", 1, {0}, 0}};
        if (fields(r, f, 2) != 0 || !(sh = new_shape(r, DURER_OBJECT_SPHERE, w, csg, 4))) return -1;
        memcpy(sh->v, f[0].v, 3 * sizeof(double));
        sh->v[3] = f[1].v[0];
        return 0;
    }
    if (is(r, "Plane")) {
        field f[2] = {{"normal", 3, {0}, 0}, {"offset", 1, {0}, 0}};
        double len;
        int k;
        if (fields(r, f, 2) != 0 || !(sh = new_shape(r, DURER_OBJECT_PLANE, w, csg, 4))) return -1;
        len = sqrt(f[0].v[0] * f[0].v[0] + f[0].v[1] * f[0].v[1] + f[0].v[2] * f[0].v[2]);
        if (len == 0) return fail(r, "a plane's normal is zero");
        /* normal . P = offset, with the normal made unit length */
        for (k = 0; k < 3; k++) sh->v[k] = f[0].v[k] / len;
        sh->v[3] = f[1].v[0] / len;
        return 0;
    }
    if (is(r, "Box")) {
        field f[2] = {{"min", 3, {0}, 0}, {"max", 3, {0}, 0}};
        if (fields(r, f, 2) != 0 || !(sh = new_shape(r, DURER_OBJECT_BOX, w, csg, 6))) return -1;
        memcpy(sh->v, f[0].v, 3 * sizeof(double));
        memcpy(sh->v + 3, f[1].v, 3 * sizeof(double));
        return 0;
    }
    if (is(r, "Triangle")) {
        field f[3] = {{"vertex0", 3, {0}, 0}, {"vertex1", 3, {0}, 0}, {"vertex2", 3, {0}, 0}};
        int k;
        if (fields(r, f, 3) != 0 || !(sh = new_shape(r, DURER_OBJECT_TRIANGLE, w, csg, 9))) return -1;
        for (k = 0; k < 3; k++) memcpy(sh->v + 3 * k, f[k].v, 3 * sizeof(double));
        return 0;
    }
    if (is(r, "Polygon")) {
        long n, k;
        if (expect(r, "{") != 0 || expect(r, "numVertices") != 0 || whole(r, &n) != 0) return -1;
        if (n > 1000000) return fail(r, "too many vertices");
        if (!(sh = new_shape(r, DURER_OBJECT_POLYGON, w, csg, 3 * (size_t)n))) return -1;
        for (k = 0; k < n; k++)
            if (expect(r, "vertex") != 0 || numbers(r, sh->v + 3 * k, 3) != 0) return -1;
        return expect(r, "}");
    }
    if (is(r, "TriangleMesh")) {
        char name[512];
        if (expect(r, "{") != 0 || expect(r, "obj_file") != 0) return -1;
        next(r);
        snprintf(name, sizeof name, "%s", r->tok);
        if (!(sh = new_shape(r, DURER_OBJECT_MESH, w, csg, 0)) || obj_file(r, name, sh) != 0) return -1;
        return expect(r, "}");
    }
    return fail(r, "expected an object, found '%s'", r->tok);
}

static int by_object(const void *a, const void *b)
{
    const vf_shape *x = a, *y = b;
    return x->object < y->object ? -1 : x->object > y->object;
}

int vf_structure_of_file(const char *path, vf_structure *out, char *err, size_t err_size)
{
    reader r;
    const char *slash = strrchr(path, '/');
    double w[16];
    memset(out, 0, sizeof *out);
    memset(&r, 0, sizeof r);
    r.path = path;
    r.line = 1;
    r.st = out;
    r.material = DURER_DEFAULT_MATERIAL;
    r.err = err;
    r.err_size = err_size;
    if (slash) snprintf(r.dir, sizeof r.dir, "%.*s/", (int)(slash - path), path);
    if (!(r.text = read_file(path, err, err_size))) return -1;
    r.at = r.text;
    mat_identity(w);
    for (next(&r); r.tok[0] && !r.failed; next(&r)) {
        if (is(&r, "Materials")) materials(&r);
        else if (is(&r, "Group")) object(&r, w, DURER_INVALID_ID, 0);
        else if (is(&r, "Lights")) lights(&r);
        else if (is(&r, "OrthographicCamera") || is(&r, "PerspectiveCamera") || is(&r, "Background"))
            skip_block(&r);
        else fail(&r, "unknown keyword '%s' at the top level", r.tok);
    }
    free(r.text);
    if (r.failed) {
        vf_structure_free(out);
        return -1;
    }
    qsort(out->shapes, out->count, sizeof *out->shapes, by_object);
    return 0;
}
