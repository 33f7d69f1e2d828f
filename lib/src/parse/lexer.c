/* lexer.c -- splitting a scene file into tokens. */
#include "parse/lexer.h"

#include <string.h>

void dr_lexer_init(dr_lexer *lx, const char *text, size_t length)
{
    lx->p = text;
    lx->end = text + length;
    lx->line = 1;
    lx->col = 1;
}

static int is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
static int ends_word(char c) { return is_space(c) || c == '#' || c == '{' || c == '}'; }

/* Step over whitespace and comments, keeping line and column. */
static void skip_blank(dr_lexer *lx)
{
    while (lx->p < lx->end) {
        char c = *lx->p;
        if (c == '\n') {
            lx->line++;
            lx->col = 1;
            lx->p++;
        } else if (is_space(c)) {
            lx->col++;
            lx->p++;
        } else if (c == '#') {
            while (lx->p < lx->end && *lx->p != '\n') lx->p++; /* columns reset at the newline */
        } else {
            return;
        }
    }
}

dr_token dr_lex_next(dr_lexer *lx)
{
    dr_token t;
    skip_blank(lx);
    t.line = lx->line;
    t.col = lx->col;
    t.text = lx->p < lx->end ? lx->p : NULL;
    t.len = 0;
    if (!t.text) return t;
    if (*lx->p == '{' || *lx->p == '}') {
        lx->p++;
    } else {
        while (lx->p < lx->end && !ends_word(*lx->p)) lx->p++;
    }
    t.len = (size_t)(lx->p - t.text);
    lx->col += (long)t.len;
    return t;
}

dr_token dr_lex_peek(const dr_lexer *lx)
{
    dr_lexer copy = *lx;
    return dr_lex_next(&copy);
}

int dr_token_eof(dr_token t) { return t.text == NULL; }

int dr_token_is(dr_token t, const char *word)
{
    size_t n = strlen(word);
    return t.text && t.len == n && memcmp(t.text, word, n) == 0;
}

const char *dr_token_quote(dr_token t, char *buf, size_t size)
{
    static const char hex[] = "0123456789abcdef";
    size_t i, o = 0;
    if (size < 16) {
        if (size) buf[0] = '\0';
        return buf;
    }
    if (!t.text) {
        strcpy(buf, "end of file");
        return buf;
    }
    buf[o++] = '\'';
    for (i = 0; i < t.len; i++) {
        unsigned char c = (unsigned char)t.text[i];
        if (o + 4 + 5 >= size) { /* room for one \xNN, "...'" and NUL */
            memcpy(buf + o, "...", 3);
            o += 3;
            break;
        }
        if (c >= 0x20 && c < 0x7f) {
            buf[o++] = (char)c;
        } else {
            buf[o++] = '\\';
            buf[o++] = 'x';
            buf[o++] = hex[c >> 4];
            buf[o++] = hex[c & 15];
        }
    }
    buf[o++] = '\'';
    buf[o] = '\0';
    return buf;
}
