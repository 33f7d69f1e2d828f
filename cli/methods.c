/* methods.c -- `--method KEY=VALUE` over the library's option registry.
 * Every loop runs over the registry (options 1 .. DURER_OPTION_COUNT - 1,
 * values 0 .. until durer_option_value_name says NULL), so a value added
 * to lib/src/options.c is accepted, listed and printed with no change here. */
#include "methods.h"

#include <stdio.h>
#include <string.h>

void cli_methods_init(cli_methods *m)
{
    int k;
    for (k = 0; k < DURER_OPTION_COUNT; k++) m->value[k] = CLI_METHOD_DEFAULT;
}

/* Append text to buf (size bytes, NUL-terminated), cut when full. */
static void append(char *buf, size_t size, size_t *used, const char *text)
{
    int n;
    if (*used >= size) return;
    n = snprintf(buf + *used, size - *used, "%s", text);
    if (n > 0) *used += (size_t)n < size - *used ? (size_t)n : size - *used - 1;
}

const char *cli_method_keys(const char *sep, char *buf, size_t size)
{
    size_t used = 0;
    int k;
    if (size) buf[0] = '\0';
    for (k = 1; k < DURER_OPTION_COUNT; k++) {
        if (k > 1) append(buf, size, &used, sep);
        append(buf, size, &used, durer_option_name((durer_option)k));
    }
    return buf;
}

const char *cli_method_values(durer_option option, const char *sep, char *buf, size_t size)
{
    size_t used = 0;
    const char *name;
    int v;
    if (size) buf[0] = '\0';
    for (v = 0; (name = durer_option_value_name(option, v)) != NULL; v++) {
        if (v > 0) append(buf, size, &used, sep);
        append(buf, size, &used, name);
    }
    return buf;
}

int cli_method_parse(const char *text, cli_methods *m, char *err, size_t err_size)
{
    const char *eq = strchr(text, '='), *name;
    char list[512];
    size_t key_len = eq ? (size_t)(eq - text) : 0;
    int k, v;
    if (!eq || key_len == 0) {
        snprintf(err, err_size, "--method: '%s' is not KEY=VALUE; the keys are %s", text,
                 cli_method_keys(", ", list, sizeof list));
        return -1;
    }
    for (k = 1; k < DURER_OPTION_COUNT; k++) {
        const char *key = durer_option_name((durer_option)k);
        if (strlen(key) == key_len && strncmp(key, text, key_len) == 0) break;
    }
    if (k == DURER_OPTION_COUNT) {
        snprintf(err, err_size, "--method: unknown key '%.*s' in '%s'; the keys are %s", (int)key_len, text, text,
                 cli_method_keys(", ", list, sizeof list));
        return -1;
    }
    for (v = 0; (name = durer_option_value_name((durer_option)k, v)) != NULL; v++)
        if (strcmp(name, eq + 1) == 0) {
            m->value[k] = v;
            return 0;
        }
    snprintf(err, err_size, "--method: '%s' is not a value of %s; its values are %s", eq + 1,
             durer_option_name((durer_option)k), cli_method_values((durer_option)k, ", ", list, sizeof list));
    return -1;
}

durer_status cli_methods_apply(durer_scene *scene, const cli_methods *m)
{
    int k;
    for (k = 1; k < DURER_OPTION_COUNT; k++) {
        durer_status st;
        if (m->value[k] == CLI_METHOD_DEFAULT) continue;
        st = durer_scene_set_option(scene, (durer_option)k, m->value[k]);
        if (st != DURER_OK) return st;
    }
    return DURER_OK;
}

const char *cli_methods_in_force(const durer_scene *scene, char *buf, size_t size)
{
    size_t used = 0;
    int k;
    if (size) buf[0] = '\0';
    for (k = 1; k < DURER_OPTION_COUNT; k++) {
        const char *value = durer_option_value_name((durer_option)k, durer_scene_get_option(scene, (durer_option)k));
        if (k > 1) append(buf, size, &used, " ");
        append(buf, size, &used, durer_option_name((durer_option)k));
        append(buf, size, &used, "=");
        append(buf, size, &used, value ? value : "unknown");
    }
    return buf;
}
