/* shapes.c -- the table from durer_object_type to the primitive that serves it. */
#include "shapes/shape.h"

const dr_shape_ops *dr_shape_ops_of(int type)
{
    switch (type) {
    case DURER_OBJECT_SPHERE: return &dr_sphere_ops;
    case DURER_OBJECT_PLANE: return &dr_plane_ops;
    case DURER_OBJECT_BOX: return &dr_box_ops;
    case DURER_OBJECT_TRIANGLE: return &dr_triangle_ops;
    case DURER_OBJECT_POLYGON: return &dr_polygon_ops;
    case DURER_OBJECT_MESH: return &dr_mesh_ops;
    case DURER_OBJECT_CSG: return &dr_csg_ops;
    default: return NULL;
    }
}
