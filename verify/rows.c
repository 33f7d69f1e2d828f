/* rows.c -- what a run renders: one row per scene of the shard, and with
 * --all-methods one per accelerator and per method value that applies.
 * Keys and values come from the library's option registry, so a value added
 * there (a transform method, a structure) gets its rows with no change. */
#include "verify.h"

#include <stdlib.h>
#include <string.h>

#define USES(type) (1u << (type))
#define USES_INSTANCES (1u << 31)

/* Which objects each method option acts on (lib/src/shapes: the kernels
 * that read it).  Options not listed (the accelerator) apply to every scene. */
static const struct {
    int option;
    unsigned uses;
} method_uses[] = {
    {DURER_OPTION_SPHERE_METHOD, USES(DURER_OBJECT_SPHERE)},
    {DURER_OPTION_TRIANGLE_METHOD, USES(DURER_OBJECT_TRIANGLE) | USES(DURER_OBJECT_MESH)},
    {DURER_OPTION_BOX_METHOD, USES(DURER_OBJECT_BOX)},
    {DURER_OPTION_TRANSFORM_METHOD, USES_INSTANCES},
    {DURER_OPTION_PRECISION, USES(DURER_OBJECT_SPHERE) | USES(DURER_OBJECT_TRIANGLE) | USES(DURER_OBJECT_MESH)},
    {DURER_OPTION_BVH_QUALITY, USES(DURER_OBJECT_MESH)},
};

static unsigned scene_holds(const durer_scene *s)
{
    size_t n = durer_scene_object_count(s), k;
    unsigned holds = durer_scene_instance_count(s) ? USES_INSTANCES : 0;
    for (k = 0; k < n; k++) {
        durer_object_info info;
        if (durer_scene_get_object(s, (uint32_t)k, &info) == DURER_OK && (int)info.type < 31)
            holds |= USES(info.type);
    }
    return holds;
}

int vf_method_applies(const durer_scene *s, int option)
{
    size_t k;
    for (k = 0; k < sizeof method_uses / sizeof method_uses[0]; k++)
        if (method_uses[k].option == option) return (scene_holds(s) & method_uses[k].uses) != 0;
    return 1;
}

static int push(vf_row_plan **rows, int *count, int *cap, const vf_row_plan *row)
{
    if (*count == *cap) {
        int bigger = *cap ? 2 * *cap : 64;
        vf_row_plan *grown = realloc(*rows, (size_t)bigger * sizeof *grown);
        if (!grown) return -1;
        *rows = grown;
        *cap = bigger;
    }
    (*rows)[(*count)++] = *row;
    return 0;
}

/* The variants of one scene after its base row; a scene that does not load
 * gets none (its base row reports why). */
static int push_variants(const vf_args *a, const vf_row_plan *base, vf_row_plan **rows, int *count, int *cap)
{
    durer_scene *s = durer_scene_create();
    int option, value, variant = 1, rc = 0;
    if (!s) return -1;
    if (durer_scene_load(s, a->scenes[base->scene]) != DURER_OK) {
        durer_scene_free(s);
        return 0;
    }
    for (option = 1; option < DURER_OPTION_COUNT && rc == 0; option++) {
        int in_force = base->methods.value[option] == CLI_METHOD_DEFAULT ? 0 : base->methods.value[option];
        if (!vf_method_applies(s, option)) continue;
        for (value = 0; durer_option_value_name((durer_option)option, value) && rc == 0; value++) {
            vf_row_plan row = *base;
            if (value == in_force) continue;
            row.methods.value[option] = value;
            row.order = base->order + variant++;
            snprintf(row.suffix, sizeof row.suffix, "+%s=%s", durer_option_name((durer_option)option),
                     durer_option_value_name((durer_option)option, value));
            rc = push(rows, count, cap, &row);
        }
    }
    durer_scene_free(s);
    return rc;
}

int vf_plan_rows(const vf_args *a, vf_row_plan **rows, int *count, char *err, size_t err_size)
{
    int i, cap = 0;
    *rows = NULL;
    *count = 0;
    for (i = 0; i < a->scene_count; i++) {
        vf_row_plan base;
        if (i % a->shard_count != a->shard_index) continue;
        memset(&base, 0, sizeof base);
        base.scene = i;
        base.order = (long)i * VF_MAX_VARIANTS;
        base.methods = a->methods;
        if (push(rows, count, &cap, &base) != 0 ||
            (a->all_methods && push_variants(a, &base, rows, count, &cap) != 0)) {
            free(*rows);
            *rows = NULL;
            snprintf(err, err_size, "out of memory");
            return -1;
        }
    }
    return 0;
}
