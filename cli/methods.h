/* methods.h -- `--method KEY=VALUE`: the library's scene options by the
 * names of its registry (durer_option_name, durer_option_value_name), for
 * every command that loads a scene and for durer-verify.  Nothing here
 * prints: messages come back in a buffer, so durer-verify links methods.o
 * alone. */
#ifndef DURER_CLI_METHODS_H
#define DURER_CLI_METHODS_H

#include "durer.h"

#include <stddef.h>

/* The methods a command line asked for: value[option] for option 1 ..
 * DURER_OPTION_COUNT - 1, or CLI_METHOD_DEFAULT where none was given. */
#define CLI_METHOD_DEFAULT (-1)
typedef struct cli_methods {
    int value[DURER_OPTION_COUNT];
} cli_methods;

void cli_methods_init(cli_methods *m);
/* Parse "KEY=VALUE" into m (a later one for the same key wins).  0, or -1
 * with a message that lists the valid keys, or the key's valid values. */
int cli_method_parse(const char *text, cli_methods *m, char *err, size_t err_size);
/* Set every method given on an uncommitted scene: DURER_OK or the first
 * failing status. */
durer_status cli_methods_apply(durer_scene *scene, const cli_methods *m);
/* An option's values, default first, joined by sep ("watertight|moller-trumbore|..."). */
const char *cli_method_values(durer_option option, const char *sep, char *buf, size_t size);
/* Every key, joined by sep ("accel, sphere, ..."). */
const char *cli_method_keys(const char *sep, char *buf, size_t size);
/* The methods in force on a scene: "accel=auto sphere=stable ...". */
const char *cli_methods_in_force(const durer_scene *scene, char *buf, size_t size);

#endif
