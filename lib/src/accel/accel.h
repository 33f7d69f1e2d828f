/*
 * accel.h -- the acceleration structures behind groups and meshes.
 */
#ifndef DURER_ACCEL_H
#define DURER_ACCEL_H

#include "ray.h"
#include "scene.h"

/* One file per structure under accel/, each exporting one table. */
typedef struct dr_accel_ops {
    const char *name;
    durer_status (*build)(durer_scene *s, dr_group *g);
    int (*intersect)(const durer_scene *s, const dr_group *g, const dr_ray *r, double tmin, double tmax, dr_hit *h,
                     int any);
    void (*release)(durer_scene *s, dr_group *g);
} dr_accel_ops;

extern const dr_accel_ops dr_accel_none_ops;
/* The structure that serves kind (durer_accel, never AUTO). */
const dr_accel_ops *dr_accel_ops_of(int kind);
/* The automatic choice for a group (documented in docs/performance.md). */
int dr_accel_choose(const durer_scene *s, const dr_group *g);
extern const dr_accel_ops dr_accel_bvh_ops, dr_accel_grid_ops;
size_t dr_group_accel_bytes(const dr_group *g);
/* Per-mesh structure over its triangles (accel/mesh_accel.c), built from the
 * mesh's commit hook once per mesh: sets m->accel and m->accel_kind (accel
 * NULL = the mesh's own loop).  intersect is the mesh's closest hit through
 * it (fills t, n, u, v, prim); release frees it (NULL-safe). */
int dr_mesh_accel_choose(const durer_scene *s, const dr_mesh *m);
durer_status dr_mesh_accel_build(durer_scene *s, dr_object *o);
int dr_mesh_accel_intersect(const durer_scene *s, const dr_object *o, const dr_ray *r, double tmin, double tmax,
                            dr_hit *h);
void dr_mesh_accel_release(durer_scene *s, dr_object *o);
size_t dr_mesh_accel_bytes(const dr_mesh *m);
#endif
