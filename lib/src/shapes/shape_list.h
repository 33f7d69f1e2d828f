/* shape_list.h -- the one list of primitives.  Each row names the
 * durer_object_type (DURER_OBJECT_<TYPE>), the shape's file and ops table
 * (shapes/<name>.c exports dr_<name>_ops) and the public type name that
 * durer_object_type_name returns, and whether this build holds it
 * (feature_set.h; a primitive left out has no ops, and feature_set.c makes its
 * constructor answer DURER_ERROR_UNSUPPORTED).  Adding a primitive: its file
 * in shapes/, one row here, and its enumerator in durer.h before
 * DURER_OBJECT_TYPE_COUNT. */
#ifndef DURER_SHAPE_LIST_H
#define DURER_SHAPE_LIST_H

#include "feature_set.h"

#define DR_SHAPES(X)                                          \
    X(SPHERE, sphere, "sphere", DURER_FEATURE_SPHERE)         \
    X(PLANE, plane, "plane", DURER_FEATURE_PLANE)             \
    X(BOX, box, "box", DURER_FEATURE_BOX)                     \
    X(TRIANGLE, triangle, "triangle", DURER_FEATURE_TRIANGLE) \
    X(POLYGON, polygon, "polygon", DURER_FEATURE_POLYGON)     \
    X(MESH, mesh, "mesh", DURER_FEATURE_MESH)                 \
    X(CSG, csg, "csg", DURER_FEATURE_CSG)

#endif
