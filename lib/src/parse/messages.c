/* messages.c -- one located message per failed load. */
#include "memory.h"
#include "scene.h"
#include "parse/messages.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

static void hold_errors(void *user, durer_severity sev, int status, const char *message)
{
    dr_message_scope *sc = (dr_message_scope *)user;
    if (sev == DURER_SEVERITY_WARNING && sc->fn) sc->fn(sc->user, sev, status, message);
}

void dr_scope_begin(dr_message_scope *sc, durer_scene *s)
{
    sc->s = s;
    sc->fn = s->message_fn;
    sc->user = s->message_user;
    s->message_fn = hold_errors;
    s->message_user = sc;
}

durer_status dr_scope_end(dr_message_scope *sc, durer_status st)
{
    sc->s->message_fn = sc->fn;
    sc->s->message_user = sc->user;
    if (st != DURER_OK && sc->fn) sc->fn(sc->user, DURER_SEVERITY_ERROR, st, sc->s->error);
    return st;
}

/* The message without a leading "durer_identifier: " and then without a
 * leading "label: " (any case), which the new prefix already says. */
static const char *without_call_name(const char *m, const char *label)
{
    const char *p = m;
    size_t n = label ? strlen(label) : 0;
    if (strncmp(p, "durer_", 6) == 0) {
        p += 6;
        while ((*p >= 'a' && *p <= 'z') || *p == '_' || (*p >= '0' && *p <= '9')) p++;
        p = (p[0] == ':' && p[1] == ' ') ? p + 2 : m;
    }
    if (n && strncasecmp(p, label, n) == 0 && p[n] == ':' && p[n + 1] == ' ') p += n + 2;
    return p;
}

durer_status dr_error_relay(durer_scene *s, durer_status st, const char *label, const char *prefix_fmt, ...)
{
    char prefix[DR_ERROR_SIZE], message[DR_ERROR_SIZE];
    va_list ap;
    strncpy(message, without_call_name(s->error, label), sizeof message - 1);
    message[sizeof message - 1] = '\0';
    va_start(ap, prefix_fmt);
    vsnprintf(prefix, sizeof prefix, prefix_fmt, ap);
    va_end(ap);
    return dr_error(s, st, "%s%s", prefix, message);
}
