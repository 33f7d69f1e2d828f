/* thresholds.c -- the one file of limits (verify/thresholds.conf). */
#include "verify.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct threshold_name {
    const char *name;
    size_t offset;
} threshold_name;

static const threshold_name names[] = {
    {"id_agreement_min", offsetof(vf_thresholds, id_agreement_min)},
    {"depth_rel_max", offsetof(vf_thresholds, depth_rel_max)},
    {"depth_rel_max_single", offsetof(vf_thresholds, depth_rel_max_single)},
    {"depth_scale_floor", offsetof(vf_thresholds, depth_scale_floor)},
    {"normal_deg_max", offsetof(vf_thresholds, normal_deg_max)},
    {"image_psnr_min", offsetof(vf_thresholds, image_psnr_min)},
    {"image_pixel_tol", offsetof(vf_thresholds, image_pixel_tol)},
    {"probe_px", offsetof(vf_thresholds, probe_px)},
};

#define NAME_COUNT (sizeof names / sizeof names[0])

/* A "KEY=VALUE" method qualifier into o; 0, or -1 with a message. */
static int parse_method(const char *text, vf_threshold_override *o, char *err, size_t err_size)
{
    cli_methods m;
    int k;
    cli_methods_init(&m);
    if (cli_method_parse(text, &m, err, err_size) != 0) return -1;
    for (k = 1; k < DURER_OPTION_COUNT; k++)
        if (m.value[k] != CLI_METHOD_DEFAULT) {
            o->option = k;
            o->value = m.value[k];
        }
    return 0;
}

void vf_thresholds_for(const vf_thresholds *base, const cli_methods *methods, vf_thresholds *out)
{
    int k;
    *out = *base;
    for (k = 0; k < base->override_count; k++) {
        const vf_threshold_override *o = &base->overrides[k];
        int in_force = methods->value[o->option] == CLI_METHOD_DEFAULT ? 0 : methods->value[o->option];
        if (in_force == o->value) *(double *)((char *)out + o->offset) = o->limit;
    }
}

int vf_thresholds_load(const char *path, vf_thresholds *t, char *err, size_t err_size)
{
    FILE *f = fopen(path, "r");
    char line[512];
    int lineno = 0;
    size_t k;
    memset(t, 0, sizeof *t);
    for (k = 0; k < NAME_COUNT; k++) *(double *)((char *)t + names[k].offset) = NAN;
    if (!f) {
        snprintf(err, err_size, "%s: %s", path, strerror(errno));
        return -1;
    }
    while (fgets(line, sizeof line, f)) {
        char name[64], *hash = strchr(line, '#'), *end;
        double value;
        int consumed = 0, more = 0;
        vf_threshold_override method;
        lineno++;
        if (hash) *hash = 0;
        if (sscanf(line, " %63s%n", name, &consumed) != 1) continue;
        method.option = 0;
        if (strchr(name, '=')) {
            char why[600];
            if (parse_method(name, &method, why, sizeof why) != 0) {
                snprintf(err, err_size, "%s:%d: %s", path, lineno, why);
                fclose(f);
                return -1;
            }
            if (sscanf(line + consumed, " %63s%n", name, &more) != 1) {
                snprintf(err, err_size, "%s:%d: expected a threshold's name after the method", path, lineno);
                fclose(f);
                return -1;
            }
            consumed += more;
        }
        value = strtod(line + consumed, &end);
        while (*end == ' ' || *end == '\t' || *end == '\r' || *end == '\n') end++;
        if (end == line + consumed || *end || !isfinite(value)) {
            snprintf(err, err_size, "%s:%d: expected a number after '%s'", path, lineno, name);
            fclose(f);
            return -1;
        }
        for (k = 0; k < NAME_COUNT; k++)
            if (strcmp(names[k].name, name) == 0) break;
        if (k == NAME_COUNT) {
            snprintf(err, err_size, "%s:%d: unknown threshold '%s'", path, lineno, name);
            fclose(f);
            return -1;
        }
        if (!method.option) {
            *(double *)((char *)t + names[k].offset) = value;
            continue;
        }
        if (t->override_count == VF_MAX_OVERRIDES) {
            snprintf(err, err_size, "%s:%d: more than %d method lines", path, lineno, VF_MAX_OVERRIDES);
            fclose(f);
            return -1;
        }
        method.offset = names[k].offset;
        method.limit = value;
        t->overrides[t->override_count++] = method;
    }
    fclose(f);
    for (k = 0; k < NAME_COUNT; k++)
        if (isnan(*(double *)((char *)t + names[k].offset))) {
            snprintf(err, err_size, "%s: '%s' is not given", path, names[k].name);
            return -1;
        }
    return 0;
}
