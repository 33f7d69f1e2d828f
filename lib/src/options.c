/* options.c -- the one table of scene options: each option's key and the
 * names of its values, as the CLI, durer info and the docs spell them.
 * durer_scene_set_option validates against it; the CLI's --method loops
 * over it.  An option value gets its name here and nowhere else. */
#include "options.h"

#include <stddef.h>

static const char *const sphere_names[] = {"stable", "textbook"};
static const char *const triangle_names[] = {"watertight", "moller-trumbore", "plane-edges", "project-2d"};
static const char *const box_names[] = {"robust", "lecture"};
static const char *const transform_names[] = {"unnormalized", "normalized", "world"};
static const char *const precision_names[] = {"double", "float"};
static const char *const bvh_quality_names[] = {"default", "high"};

#define NAMES(list) list, sizeof list / sizeof *list
static const struct {
    const char *key;   /* durer_option_name */
    const char *label; /* in messages */
    const char *const *names; /* NULL: the accel table names them */
    int count;
} options[DURER_OPTION_COUNT] = {
    [DURER_OPTION_ACCEL] = {"accel", "accel", NULL, DURER_ACCEL_COUNT},
    [DURER_OPTION_SPHERE_METHOD] = {"sphere", "sphere method", NAMES(sphere_names)},
    [DURER_OPTION_TRIANGLE_METHOD] = {"triangle", "triangle method", NAMES(triangle_names)},
    [DURER_OPTION_BOX_METHOD] = {"box", "box method", NAMES(box_names)},
    [DURER_OPTION_TRANSFORM_METHOD] = {"transform", "transform method", NAMES(transform_names)},
    [DURER_OPTION_PRECISION] = {"precision", "precision", NAMES(precision_names)},
    [DURER_OPTION_BVH_QUALITY] = {"bvh-quality", "bvh-quality", NAMES(bvh_quality_names)}, /* one string */
};
#undef NAMES

/* Each name list has exactly the values durer.h counts. */
#define SAME(list, count) (sizeof list / sizeof *list == (count))
typedef char dr_option_names_match_durer_h[SAME(sphere_names, DURER_SPHERE_METHOD_COUNT) &&
                                                   SAME(triangle_names, DURER_TRIANGLE_METHOD_COUNT) &&
                                                   SAME(box_names, DURER_BOX_METHOD_COUNT) &&
                                                   SAME(transform_names, DURER_TRANSFORM_METHOD_COUNT) &&
                                                   SAME(precision_names, DURER_PRECISION_COUNT) &&
                                                   SAME(bvh_quality_names, DURER_BVH_QUALITY_COUNT)
                                               ? 1
                                               : -1];
#undef SAME

static int is_option(int option) { return option > 0 && option < DURER_OPTION_COUNT; }

int dr_option_value_count(durer_option option) { return is_option((int)option) ? options[option].count : 0; }

const char *dr_option_label(durer_option option) { return is_option((int)option) ? options[option].label : NULL; }

const char *durer_option_name(durer_option option) { return is_option((int)option) ? options[option].key : NULL; }

const char *durer_option_value_name(durer_option option, int value)
{
    if (value < 0 || value >= dr_option_value_count(option)) return NULL;
    if (!options[option].names) return durer_accel_name((durer_accel)value);
    return options[option].names[value];
}
