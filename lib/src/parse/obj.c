/* obj.c -- durer_scene_load_obj and durer_scene_load_obj_memory.
 *
 * Reads 'v x y z' and 'f a b c ...' lines into one mesh object; faces of
 * more than three vertices are fanned from their first vertex.  Indices
 * count from 1, negative ones back from the last vertex read; the forms
 * a/t, a//n and a/t/n are accepted and only a is used.  '#' comments,
 * blank lines, CRLF ends and every other statement (vt, vn, g, o, s,
 * usemtl, mtllib, ...) are skipped.  Files are read line by line and the
 * arrays grow geometrically, so memory is the mesh plus one buffer. */
#include "scene.h"
#include "vec.h"
#include "memory.h"
#include "parse/input.h"
#include "parse/lexer.h"
#include "parse/messages.h"
#include "parse/number.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

typedef struct obj_reader {
    durer_scene *s;
    const char *name;
    dr_lines lines;
    durer_vec3 *v;
    size_t nv, vcap;
    uint32_t *idx; /* 3 per triangle */
    size_t ni, icap;
} obj_reader;

/* One word of a line: [*start, *start + *len), after blanks from *i. */
static int next_word(const char *line, size_t n, size_t *i, size_t *start, size_t *len)
{
    while (*i < n && (line[*i] == ' ' || line[*i] == '\t' || line[*i] == '\r')) (*i)++;
    *start = *i;
    while (*i < n && line[*i] != ' ' && line[*i] != '\t' && line[*i] != '\r') (*i)++;
    *len = *i - *start;
    return *len > 0 && line[*start] != '#'; /* a '#' word starts a comment */
}

static durer_status obj_error(obj_reader *r, size_t col0, const char *fmt, const char *word, size_t len)
{
    char q[DR_QUOTE_SIZE], msg[256];
    dr_token t;
    t.text = word;
    t.len = len;
    t.line = t.col = 0;
    if (word) dr_token_quote(t, q, sizeof q);
    else strcpy(q, "end of line");
    snprintf(msg, sizeof msg, fmt, q);
    return dr_error(r->s, DURER_ERROR_PARSE, "%s:%ld:%lu: %s", r->name, r->lines.line, (unsigned long)col0 + 1, msg);
}

static durer_status vertex_line(obj_reader *r, const char *line, size_t n, size_t i)
{
    double c[3];
    size_t start, len;
    int k;
    durer_status st;
    for (k = 0; k < 3; k++) {
        if (!next_word(line, n, &i, &start, &len))
            return obj_error(r, start, "expected 3 numbers after 'v', found %s", NULL, 0);
        switch (dr_number_double(line + start, len, &c[k])) {
        case DR_NUMBER_OK: break;
        case DR_NUMBER_NONFINITE:
            return obj_error(r, start, "expected finite numbers after 'v', found %s", line + start, len);
        case DR_NUMBER_RANGE: return obj_error(r, start, "number %s after 'v' is out of range", line + start, len);
        default: return obj_error(r, start, "expected 3 numbers after 'v', found %s", line + start, len);
        }
    }
    if (r->nv >= 0xFFFFFFFFu)
        return dr_error(r->s, DURER_ERROR_LIMIT, "%s:%ld:1: more than %lu vertices", r->name, r->lines.line,
                        (unsigned long)0xFFFFFFFFu);
    if ((st = dr_reserve(r->s, (void **)&r->v, &r->vcap, r->nv + 1, sizeof *r->v))) return st;
    r->v[r->nv++] = dr_v3(c[0], c[1], c[2]);
    return DURER_OK;
}

/* An optionally signed decimal from w[*i]; saturates far beyond any index. */
static int signed_int(const char *w, size_t n, size_t *i, long long *out)
{
    long long v = 0;
    int neg = 0;
    size_t digits = 0;
    if (*i < n && (w[*i] == '-' || w[*i] == '+')) neg = w[(*i)++] == '-';
    for (; *i < n && w[*i] >= '0' && w[*i] <= '9'; (*i)++, digits++)
        if (v < 1000000000000LL) v = v * 10 + (w[*i] - '0');
    *out = neg ? -v : v;
    return digits > 0;
}

/* "a", "a/t", "a//n" or "a/t/n": 1 and the vertex index a, or 0. */
static int face_index(const char *w, size_t n, long long *a)
{
    long long unused;
    size_t i = 0;
    if (!signed_int(w, n, &i, a)) return 0;
    if (i == n) return 1;
    if (w[i++] != '/') return 0;
    if (i < n && w[i] != '/' && !signed_int(w, n, &i, &unused)) return 0;
    if (i == n) return w[n - 1] != '/'; /* "a/t", not "a/" */
    if (w[i++] != '/') return 0;
    return signed_int(w, n, &i, &unused) && i == n;
}

/* Resolve index a, written as the start of `word` up to any '/', at col0,
 * to a 0-based vertex. */
static durer_status resolve(obj_reader *r, long long a, const char *word, size_t len, size_t col0, uint32_t *out)
{
    size_t digits = 0;
    while (digits < len && word[digits] != '/') digits++;
    long long nv = (long long)r->nv;
    if (a > 0 && a <= nv) {
        *out = (uint32_t)(a - 1);
        return DURER_OK;
    }
    if (a < 0 && -a <= nv) {
        *out = (uint32_t)(nv + a);
        return DURER_OK;
    }
    if (a == 0)
        return dr_error(r->s, DURER_ERROR_PARSE, "%s:%ld:%lu: face index 0 is invalid: OBJ indices start at 1", r->name,
                        r->lines.line, (unsigned long)col0 + 1);
    return dr_error(r->s, DURER_ERROR_PARSE,
                    "%s:%ld:%lu: face index %.*s is out of range: %lu vertices are defined before it", r->name,
                    r->lines.line, (unsigned long)col0 + 1, (int)digits, word, (unsigned long)r->nv);
}

static durer_status face_line(obj_reader *r, const char *line, size_t n, size_t i, size_t f_col)
{
    uint32_t first = 0, prev = 0, cur = 0;
    unsigned long count = 0;
    size_t start, len;
    long long a;
    durer_status st;
    while (next_word(line, n, &i, &start, &len)) {
        if (!face_index(line + start, len, &a))
            return obj_error(r, start, "expected a vertex index (like 3, 3/1, 3//2 or 3/1/2) after 'f', found %s",
                             line + start, len);
        if ((st = resolve(r, a, line + start, len, start, &cur))) return st;
        if (count >= 2) {
            if ((st = dr_reserve(r->s, (void **)&r->idx, &r->icap, r->ni + 3, sizeof *r->idx))) return st;
            r->idx[r->ni++] = first;
            r->idx[r->ni++] = prev;
            r->idx[r->ni++] = cur;
        } else if (count == 0) {
            first = cur;
        }
        prev = cur;
        count++;
    }
    if (count < 3)
        return dr_error(r->s, DURER_ERROR_PARSE, "%s:%ld:%lu: expected at least 3 vertex indices after 'f', found %lu",
                        r->name, r->lines.line, (unsigned long)f_col + 1, count);
    return DURER_OK;
}

static durer_status read_all(obj_reader *r)
{
    const char *line;
    size_t n, i, start, len;
    int got;
    durer_status st;
    while ((got = dr_lines_next(&r->lines, &line, &n)) == 1) {
        i = 0;
        if (!next_word(line, n, &i, &start, &len)) continue;
        if (len == 1 && line[start] == 'v') st = vertex_line(r, line, n, i);
        else if (len == 1 && line[start] == 'f') st = face_line(r, line, n, i, start);
        else continue;
        if (st) return st;
    }
    if (got < 0) {
        if (got == DURER_ERROR_IO)
            return dr_error(r->s, DURER_ERROR_IO, "cannot read OBJ file '%s': %s", r->name, strerror(errno));
        return (durer_status)got;
    }
    if (r->ni == 0)
        return dr_error(r->s, DURER_ERROR_PARSE, "%s:%ld:1: expected at least one face ('f' line), found end of file",
                        r->name, r->lines.line + 1);
    return DURER_OK;
}

static durer_status load(obj_reader *r, uint32_t group, uint32_t material, uint32_t *id)
{
    durer_status st = read_all(r);
    if (st == DURER_OK) {
        st = durer_scene_add_mesh(r->s, group, r->v, r->nv, r->idx, r->ni / 3, material, id);
        if (st) st = dr_error_relay(r->s, st, NULL, "%s: ", r->name);
    }
    dr_free(r->s, r->v, r->vcap * sizeof *r->v);
    dr_free(r->s, r->idx, r->icap * sizeof *r->idx);
    dr_lines_free(&r->lines);
    return st;
}

static void reader_init(obj_reader *r, durer_scene *s, const char *name)
{
    memset(r, 0, sizeof *r);
    r->s = s;
    r->name = name ? name : "<memory>";
}

durer_status durer_scene_load_obj(durer_scene *s, uint32_t group, const char *path, uint32_t material, uint32_t *id)
{
    static const char call[] = "durer_scene_load_obj";
    dr_message_scope scope;
    obj_reader r;
    FILE *f;
    durer_status st = dr_check_mutable(s, call);
    if (st) return st;
    if (!path) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: path is NULL", call);
    dr_scope_begin(&scope, s);
    errno = 0;
    f = fopen(path, "rb");
    if (!f) {
        st = dr_error(s, DURER_ERROR_IO, "cannot open OBJ file '%s': %s", path, strerror(errno ? errno : ENOENT));
    } else {
        reader_init(&r, s, path);
        dr_lines_from_file(&r.lines, s, f);
        st = load(&r, group, material, id);
        fclose(f);
    }
    return dr_scope_end(&scope, st);
}

durer_status durer_scene_load_obj_memory(durer_scene *s, uint32_t group, const char *text, size_t length,
                                         const char *name, uint32_t material, uint32_t *id)
{
    static const char call[] = "durer_scene_load_obj_memory";
    dr_message_scope scope;
    obj_reader r;
    durer_status st = dr_check_mutable(s, call);
    if (st) return st;
    if (!text && length) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: text is NULL", call);
    dr_scope_begin(&scope, s);
    reader_init(&r, s, name);
    dr_lines_from_memory(&r.lines, s, text ? text : "", length);
    return dr_scope_end(&scope, load(&r, group, material, id));
}
