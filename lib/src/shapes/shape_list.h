/* shape_list.h -- the one list of primitives.  Each row names the
 * durer_object_type (DURER_OBJECT_<TYPE>), the shape's file and ops table
 * (shapes/<name>.c exports dr_<name>_ops) and the public type name that
 * durer_object_type_name returns.  Adding a primitive: its file in shapes/,
 * one row here, and its enumerator in durer.h before DURER_OBJECT_TYPE_COUNT. */
#ifndef DURER_SHAPE_LIST_H
#define DURER_SHAPE_LIST_H

#define DR_SHAPES(X)                  \
    X(SPHERE, sphere, "sphere")       \
    X(PLANE, plane, "plane")          \
    X(BOX, box, "box")                \
    X(TRIANGLE, triangle, "triangle") \
    X(POLYGON, polygon, "polygon")    \
    X(MESH, mesh, "mesh")             \
    X(CSG, csg, "csg")

#endif
