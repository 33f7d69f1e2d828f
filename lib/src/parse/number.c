/* number.c -- numbers of scene and OBJ files. */
#include "parse/number.h"

#include <ctype.h>
#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Longest numeric token accepted; longer ones are not numbers anyone writes. */
#define DR_NUMBER_MAX 255

dr_number_result dr_number_double(const char *s, size_t n, double *out)
{
    char buf[DR_NUMBER_MAX + 1];
    char *end;
    const char *point;
    double v;
    size_t i;
    if (n == 0 || n > DR_NUMBER_MAX) return DR_NUMBER_SYNTAX;
    memcpy(buf, s, n);
    buf[n] = '\0';
    /* Files always use '.', whatever LC_NUMERIC the host program chose. */
    point = localeconv()->decimal_point;
    if (point && point[0] && point[0] != '.' && point[1] == '\0') {
        for (i = 0; i < n; i++)
            if (buf[i] == '.') buf[i] = point[0];
    }
    if (isspace((unsigned char)buf[0])) return DR_NUMBER_SYNTAX; /* strtod would skip it */
    errno = 0;
    v = strtod(buf, &end);
    if (end != buf + n) return DR_NUMBER_SYNTAX;
    if (errno == ERANGE && (v == HUGE_VAL || v == -HUGE_VAL)) return DR_NUMBER_RANGE;
    if (!isfinite(v)) return DR_NUMBER_NONFINITE;
    *out = v;
    return DR_NUMBER_OK;
}

dr_number_result dr_number_count(const char *s, size_t n, uint32_t max, uint32_t *out)
{
    uint64_t v = 0;
    size_t i = 0;
    int big = 0;
    if (n > 0 && s[0] == '+') i = 1;
    if (i == n) return DR_NUMBER_SYNTAX;
    for (; i < n; i++) {
        if (s[i] < '0' || s[i] > '9') return DR_NUMBER_SYNTAX;
        if (v > max) big = 1; /* keep scanning: "99999999999x" is still a syntax error */
        else v = v * 10 + (uint64_t)(s[i] - '0');
    }
    if (big || v > max) return DR_NUMBER_RANGE;
    *out = (uint32_t)v;
    return DR_NUMBER_OK;
}
