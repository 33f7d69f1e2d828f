/* syntax.c -- the parser's reading and error helpers: every message says
 * where, what was expected and what was found. */
#include "memory.h"
#include "scene.h"
#include "parse/parser.h"
#include "parse/messages.h"
#include "parse/number.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define TOKEN_FMT "%.*s"
#define TOKEN_ARG(t) (int)(t).len, (t).text

static durer_status vlocated(dr_parser *p, dr_token at, durer_status st, int warn, const char *fmt, va_list ap)
{
    char msg[DR_ERROR_SIZE];
    vsnprintf(msg, sizeof msg, fmt, ap);
    if (warn) {
        dr_warning(p->scene, "%s:%ld:%ld: %s", p->name, at.line, at.col, msg);
        return DURER_OK;
    }
    return dr_error(p->scene, st, "%s:%ld:%ld: %s", p->name, at.line, at.col, msg);
}

durer_status dr_parse_error(dr_parser *p, dr_token at, durer_status st, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    st = vlocated(p, at, st, 0, fmt, ap);
    va_end(ap);
    return st;
}

void dr_parse_warning(dr_parser *p, dr_token at, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlocated(p, at, DURER_OK, 1, fmt, ap);
    va_end(ap);
}

durer_status dr_parse_expected(dr_parser *p, dr_token found, const char *what, dr_token after)
{
    char q[DR_QUOTE_SIZE];
    return dr_parse_error(p, found, DURER_ERROR_PARSE, "expected %s after '" TOKEN_FMT "', found %s", what,
                          TOKEN_ARG(after), dr_token_quote(found, q, sizeof q));
}

durer_status dr_parse_relay(dr_parser *p, dr_token at, dr_token statement, durer_status st)
{
    char label[64];
    if (st == DURER_OK) return st;
    snprintf(label, sizeof label, TOKEN_FMT, TOKEN_ARG(statement));
    return dr_error_relay(p->scene, st, label, "%s:%ld:%ld: %s: ", p->name, at.line, at.col, label);
}

durer_status dr_parse_open(dr_parser *p, dr_token keyword, dr_token *open)
{
    *open = dr_lex_next(&p->lex);
    if (!dr_token_is(*open, "{")) return dr_parse_expected(p, *open, "'{'", keyword);
    return DURER_OK;
}

durer_status dr_parse_unterminated(dr_parser *p, dr_token keyword, dr_token open, dr_token at)
{
    return dr_parse_error(p, at, DURER_ERROR_PARSE,
                          "expected '}' to close " TOKEN_FMT " (opened at %ld:%ld), found end of file",
                          TOKEN_ARG(keyword), open.line, open.col);
}

durer_status dr_parse_close(dr_parser *p, dr_token keyword, dr_token open)
{
    char q[DR_QUOTE_SIZE];
    dr_token t = dr_lex_next(&p->lex);
    if (dr_token_is(t, "}")) return DURER_OK;
    if (dr_token_eof(t)) return dr_parse_unterminated(p, keyword, open, t);
    return dr_parse_error(p, t, DURER_ERROR_PARSE, "expected '}' to close " TOKEN_FMT " (opened at %ld:%ld), found %s",
                          TOKEN_ARG(keyword), open.line, open.col, dr_token_quote(t, q, sizeof q));
}

durer_status dr_parse_numbers(dr_parser *p, dr_token after, double *out, int n)
{
    char q[DR_QUOTE_SIZE];
    int i;
    for (i = 0; i < n; i++) {
        dr_token t = dr_lex_next(&p->lex);
        switch (t.text ? dr_number_double(t.text, t.len, &out[i]) : DR_NUMBER_SYNTAX) {
        case DR_NUMBER_OK: break;
        case DR_NUMBER_NONFINITE: return dr_parse_expected(p, t, n == 1 ? "a finite number" : "finite numbers", after);
        case DR_NUMBER_RANGE:
            return dr_parse_error(p, t, DURER_ERROR_PARSE, "number %s after '" TOKEN_FMT "' is out of range",
                                  dr_token_quote(t, q, sizeof q), TOKEN_ARG(after));
        default:
            if (n == 1) return dr_parse_expected(p, t, "a number", after);
            return dr_parse_error(p, t, DURER_ERROR_PARSE, "expected %d numbers after '" TOKEN_FMT "', found %s", n,
                                  TOKEN_ARG(after), dr_token_quote(t, q, sizeof q));
        }
    }
    return DURER_OK;
}

durer_status dr_parse_vec3(dr_parser *p, dr_token after, durer_vec3 *out)
{
    double v[3];
    durer_status st = dr_parse_numbers(p, after, v, 3);
    if (st == DURER_OK) *out = dr_v3(v[0], v[1], v[2]);
    return st;
}

durer_status dr_parse_count(dr_parser *p, dr_token after, uint32_t max, uint32_t *out)
{
    char q[DR_QUOTE_SIZE], what[96];
    dr_token t = dr_lex_next(&p->lex);
    switch (t.text ? dr_number_count(t.text, t.len, max, out) : DR_NUMBER_SYNTAX) {
    case DR_NUMBER_OK: return DURER_OK;
    case DR_NUMBER_RANGE:
        return dr_parse_error(p, t, DURER_ERROR_PARSE, "number %s after '" TOKEN_FMT "' is out of range (at most %lu)",
                              dr_token_quote(t, q, sizeof q), TOKEN_ARG(after), (unsigned long)max);
    default:
        snprintf(what, sizeof what, "a whole number from 0 to %lu", (unsigned long)max);
        return dr_parse_expected(p, t, what, after);
    }
}

durer_status dr_parse_material_index(dr_parser *p, dr_token after, uint32_t *id)
{
    dr_token at = dr_lex_peek(&p->lex);
    durer_status st = dr_parse_count(p, after, DURER_MAX_OBJECTS, id);
    if (st) return st;
    if (*id < p->materials) return DURER_OK;
    if (p->materials == 0)
        return dr_parse_error(p, at, DURER_ERROR_PARSE,
                              "material index %lu is out of range: no materials are declared before it",
                              (unsigned long)*id);
    return dr_parse_error(p, at, DURER_ERROR_PARSE,
                          "material index %lu is out of range: %lu material%s declared before it (indices 0 to %lu)",
                          (unsigned long)*id, (unsigned long)p->materials, p->materials == 1 ? " is" : "s are",
                          (unsigned long)p->materials - 1);
}

durer_status dr_parse_unknown(dr_parser *p, dr_token t, const char *where, const char *expected)
{
    char q[DR_QUOTE_SIZE];
    return dr_parse_error(p, t, DURER_ERROR_PARSE, "unknown keyword %s %s: expected %s", dr_token_quote(t, q, sizeof q),
                          where, expected);
}

/* "'center', 'radius' or '}'" */
static void field_list(const dr_field *f, size_t n, char *buf, size_t size)
{
    size_t i, o = 0;
    buf[0] = '\0';
    for (i = 0; i < n && o < size; i++)
        o += (size_t)snprintf(buf + o, size - o, "'%s'%s", f[i].name, i + 1 < n ? ", " : " or '}'");
}

durer_status dr_parse_fields(dr_parser *p, dr_token keyword, dr_field *f, size_t n)
{
    char where[96], expected[512];
    dr_token open, t;
    size_t i;
    durer_status st = dr_parse_open(p, keyword, &open);
    if (st) return st;
    for (i = 0; i < n; i++) f[i].at.text = NULL;
    for (;;) {
        t = dr_lex_next(&p->lex);
        if (dr_token_eof(t)) return dr_parse_unterminated(p, keyword, open, t);
        if (dr_token_is(t, "}")) break;
        for (i = 0; i < n && !dr_token_is(t, f[i].name); i++) {
        }
        if (i == n) {
            snprintf(where, sizeof where, "in " TOKEN_FMT, TOKEN_ARG(keyword));
            field_list(f, n, expected, sizeof expected);
            return dr_parse_unknown(p, t, where, expected);
        }
        if (f[i].at.text)
            return dr_parse_error(p, t, DURER_ERROR_PARSE, "'%s' given twice in " TOKEN_FMT " (first at %ld:%ld)",
                                  f[i].name, TOKEN_ARG(keyword), f[i].at.line, f[i].at.col);
        f[i].at = t;
        if (f[i].count > 0) {
            st = dr_parse_numbers(p, t, f[i].values, f[i].count);
        } else {
            *f[i].word = dr_lex_next(&p->lex);
            if (dr_token_eof(*f[i].word) || dr_token_is(*f[i].word, "{") || dr_token_is(*f[i].word, "}"))
                st = dr_parse_expected(p, *f[i].word, "a name", t);
        }
        if (st) return st;
    }
    for (i = 0; i < n; i++)
        if (f[i].required && !f[i].at.text)
            return dr_parse_error(p, t, DURER_ERROR_PARSE,
                                  "expected '%s' in " TOKEN_FMT " (opened at %ld:%ld), found '}'", f[i].name,
                                  TOKEN_ARG(keyword), open.line, open.col);
    return DURER_OK;
}

/* "1 object", "2 objects" */
static const char *noun_for(uint32_t n, const char *const nouns[2]) { return nouns[n == 1 ? 0 : 1]; }

durer_status dr_parse_counted(dr_parser *p, dr_token keyword, const char *count_name, uint32_t max,
                              const char *const nouns[2], const char *uncounted, dr_item_fn item, void *ctx)
{
    char q[DR_QUOTE_SIZE], what[64];
    dr_token open, t, count_at;
    uint32_t want, have = 0;
    durer_status st = dr_parse_open(p, keyword, &open);
    if (st) return st;
    count_at = dr_lex_next(&p->lex);
    if (!dr_token_is(count_at, count_name)) {
        snprintf(what, sizeof what, "'%s'", count_name);
        return dr_parse_expected(p, count_at, what, open);
    }
    if ((st = dr_parse_count(p, count_at, max, &want))) return st;
    for (;;) {
        int counts;
        t = dr_lex_next(&p->lex);
        if (dr_token_eof(t)) return dr_parse_unterminated(p, keyword, open, t);
        if (dr_token_is(t, "}")) break;
        counts = !(uncounted && dr_token_is(t, uncounted));
        if (counts && have == want)
            return dr_parse_error(p, t, DURER_ERROR_PARSE, "expected '}' after %lu %s (%s %lu at %ld:%ld), found %s",
                                  (unsigned long)want, noun_for(want, nouns), count_name, (unsigned long)want,
                                  count_at.line, count_at.col, dr_token_quote(t, q, sizeof q));
        if ((st = item(p, ctx, t))) return st;
        if (counts) have++;
    }
    if (have != want)
        return dr_parse_error(p, t, DURER_ERROR_PARSE, "expected %lu %s (%s %lu at %ld:%ld), found '}' after %lu",
                              (unsigned long)want, noun_for(want, nouns), count_name, (unsigned long)want,
                              count_at.line, count_at.col, (unsigned long)have);
    return DURER_OK;
}

durer_status dr_parse_enter(dr_parser *p, dr_token keyword)
{
    if (p->depth >= DURER_MAX_NESTING)
        return dr_parse_error(p, keyword, DURER_ERROR_LIMIT,
                              "'" TOKEN_FMT
                              "' nested too deeply: at most %d Group/Transform levels (DURER_MAX_NESTING)",
                              TOKEN_ARG(keyword), DURER_MAX_NESTING);
    p->depth++;
    return DURER_OK;
}

void dr_parse_leave(dr_parser *p) { p->depth--; }
