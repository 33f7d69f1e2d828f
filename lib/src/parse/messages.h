/* messages.h -- errors of a load: reported once, with a location.
 *
 * A load calls many building functions, each of which reports its own
 * errors; the user should hear one message per failed load, with the file
 * location in front.  A scope holds errors back while a load runs (warnings
 * pass straight on) and reports the final message when it ends. */
#ifndef DR_PARSE_MESSAGES_H
#define DR_PARSE_MESSAGES_H

#include "durer.h"

typedef struct dr_message_scope {
    durer_scene *s;
    durer_message_fn fn; /* the user's callback, restored at the end */
    void *user;
} dr_message_scope;

void dr_scope_begin(dr_message_scope *sc, durer_scene *s);
/* Restore the callback; on failure, report the scene's final message to it. */
durer_status dr_scope_end(dr_message_scope *sc, durer_status st);

/* Re-raise the error a building call just set, with `prefix` (printf-style)
 * in front, and the call's own "durer_...: " name and a leading "label: "
 * (any case; label may be NULL) dropped. */
durer_status dr_error_relay(durer_scene *s, durer_status st, const char *label, const char *prefix_fmt, ...);

#endif
