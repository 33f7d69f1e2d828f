/*
 * accel.h -- the acceleration structures behind groups and meshes, and the
 * one table that names them (accel.c).  Each structure is a folder under
 * accel/ offering a box index (index.h); the group level (group.c) and the
 * mesh level (mesh.c) work over any index, and a structure may bring a
 * faster mesh level of its own (bvh/mesh.c).
 */
#ifndef DURER_ACCEL_H
#define DURER_ACCEL_H

#include "accel/index.h"
#include "ray.h"
#include "scene.h"

/* What serves a group: build at commit, the closest (any = 0) or any hit,
 * release. */
typedef struct dr_accel_ops {
    durer_status (*build)(durer_scene *s, dr_group *g);
    int (*intersect)(const durer_scene *s, const dr_group *g, const dr_ray *r, double tmin, double tmax, dr_hit *h,
                     int any);
    void (*release)(durer_scene *s, dr_group *g);
} dr_accel_ops;

/* What serves a mesh: built once per mesh from its commit hook, over the
 * structure's index; intersect is the mesh's closest hit (fills t, n, u,
 * v, prim; writes *h only when it returns 1, which none.c counts on). */
typedef struct dr_mesh_accel_ops {
    durer_status (*build)(durer_scene *s, dr_object *o, const dr_index_ops *index);
    int (*intersect)(const durer_scene *s, const dr_object *o, const dr_ray *r, double tmin, double tmax, dr_hit *h);
    void (*stats)(const dr_mesh *m, durer_accel_stats *out); /* bytes and shape */
    void (*release)(durer_scene *s, dr_object *o);
} dr_mesh_accel_ops;

/* The group levels: a loop over the members (none.c), any index over them
 * (group.c). */
extern const dr_accel_ops dr_accel_none_ops, dr_accel_index_ops;
/* 1 when member m tests its own bounds (a mesh with a structure), so that
 * the loop over members (none.c, bundle_none.c) tests no box for it. */
static inline int dr_none_culls_itself(const durer_scene *s, const durer_member *m)
{
    return m->kind == DURER_MEMBER_OBJECT && s->objects[m->id].type == DURER_OBJECT_MESH &&
           s->objects[m->id].u.mesh.accel != NULL;
}
/* The mesh, with a structure, that is all group g holds when g has no
 * structure of its own (the automatic choice for a lone mesh), else NULL:
 * the loop over g's members (none.c) would send every ray straight to that
 * mesh's level, so a cast may go there itself (cast.c). */
static inline const dr_object *dr_lone_mesh(const durer_scene *s, const dr_group *g)
{
    return g->accel_kind == DURER_ACCEL_NONE && g->count == 1 && dr_none_culls_itself(s, g->members)
               ? &s->objects[g->members[0].id]
               : NULL;
}
/* The mesh levels: any index over the triangles (mesh.c), and the BVH's
 * own, with the watertight test inlined in its leaves (bvh/mesh.c). */
extern const dr_mesh_accel_ops dr_mesh_index_ops, dr_mesh_bvh_ops;

/* The table's rows for kind (durer_accel, never AUTO). */
const dr_accel_ops *dr_accel_ops_of(int kind);
/* Group g's closest (any = 0) or any hit through its structure's row. */
int dr_accel_group_intersect(const durer_scene *s, const dr_group *g, const dr_ray *r, double tmin, double tmax,
                             dr_hit *h, int any);
const dr_index_ops *dr_accel_index_of(int kind);
const dr_mesh_accel_ops *dr_accel_mesh_of(int kind);
/* 1 if this build holds structure `kind` (lib/features.mk can leave the grid out). */
int dr_accel_built(int kind);
/* The automatic choice for a group (documented in docs/performance.md). */
int dr_accel_choose(const durer_scene *s, const dr_group *g);
/* A group's structure's bytes and shape (group.c; out zeroed by the caller). */
void dr_group_accel_stats(const dr_group *g, durer_accel_stats *out);

/* Per-mesh structure over its triangles, built from the mesh's commit hook
 * once per mesh: sets m->accel and m->accel_kind (accel NULL = the mesh's
 * own loop) through the table's mesh level.  release is NULL-safe. */
int dr_mesh_accel_choose(const durer_scene *s, const dr_mesh *m);
durer_status dr_mesh_accel_build(durer_scene *s, dr_object *o);
/* The closest hit of a mesh with a structure (m->accel set), through its
 * row (accel.c, beside the table). */
int dr_mesh_accel_intersect(const durer_scene *s, const dr_object *o, const dr_ray *r, double tmin, double tmax,
                            dr_hit *h);
void dr_mesh_accel_release(durer_scene *s, dr_object *o);
void dr_mesh_accel_stats(const dr_mesh *m, durer_accel_stats *out);
#endif
