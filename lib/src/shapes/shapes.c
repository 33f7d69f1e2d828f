/* shapes.c -- the table from durer_object_type to the primitive that serves
 * it, built from the one list in shape_list.h. */
#include "shapes/shape.h"

#define DR_SHAPE_COUNT_ONE(TYPE, name, public_name, built) +1
typedef char dr_shape_list_matches_durer_h[(0 DR_SHAPES(DR_SHAPE_COUNT_ONE)) == DURER_OBJECT_TYPE_COUNT ? 1 : -1];
#undef DR_SHAPE_COUNT_ONE

const dr_shape_row dr_shapes[DURER_OBJECT_TYPE_COUNT] = {
#define DR_SHAPE_ROW(TYPE, name, public_name, built) \
    [DURER_OBJECT_##TYPE] = {(built) ? &dr_##name##_ops : NULL, public_name},
    DR_SHAPES(DR_SHAPE_ROW)
#undef DR_SHAPE_ROW
};

const char *durer_object_type_name(durer_object_type type)
{
    return (int)type >= 0 && type < DURER_OBJECT_TYPE_COUNT ? dr_shapes[type].name : NULL;
}
