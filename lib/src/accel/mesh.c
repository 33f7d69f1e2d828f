/* mesh.c -- the lower of the two levels: the structure over one mesh's
 * triangles, built once per mesh at commit however often the mesh is
 * instanced, through the row of accel.c's table that the mesh's kind
 * names (dr_mesh_accel_choose: a BVH by default; none, the mesh's own
 * loop, with --accel none or for a handful of triangles).  The mesh level
 * over any box index is mesh_index.c. */
#include "accel/accel.h"
#include "scene.h"

durer_status dr_mesh_accel_build(durer_scene *s, dr_object *o)
{
    dr_mesh *m = &o->u.mesh;
    int kind = dr_mesh_accel_choose(s, m);
    const dr_mesh_accel_ops *ops = dr_accel_mesh_of(kind);
    durer_status st;
    m->accel = NULL;
    m->accel_kind = DURER_ACCEL_NONE;
    if (!ops) return DURER_OK;
    m->accel_kind = kind;
    st = ops->build(s, o, dr_accel_index_of(kind));
    if (st != DURER_OK) m->accel_kind = DURER_ACCEL_NONE; /* the build released what it made */
    return st;
}

void dr_mesh_accel_release(durer_scene *s, dr_object *o)
{
    dr_mesh *m = &o->u.mesh;
    if (m->accel) dr_accel_mesh_of(m->accel_kind)->release(s, o);
    m->accel = NULL;
    m->accel_kind = DURER_ACCEL_NONE;
}

void dr_mesh_accel_stats(const dr_mesh *m, durer_accel_stats *out)
{
    if (m->accel) dr_accel_mesh_of(m->accel_kind)->stats(m, out);
}
