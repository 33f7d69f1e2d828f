/* mesh.h -- what the mesh level's files share (mesh.c over any index,
 * bvh/mesh.c for the BVH's own walk, bundle.c for bundles): one ray's
 * query of a mesh, the triangle test, and the mesh's hit.  Private to
 * accel/. */
#ifndef DURER_ACCEL_MESH_H
#define DURER_ACCEL_MESH_H

#include "accel/best.h"
#include "accel/bvh/leaf_filter.h"
#include "scene.h"
#include "shapes/shape.h"
#include "shapes/triangle_surface.h"
#include "shapes/watertight.h"

/* Triangles per leaf, for structures with leaves. */
#define MESH_LEAF 4

typedef struct mesh_query {
    const dr_methods *methods;
    const dr_mesh *m;
    const double *v; /* the mesh's vertices, x y z each, stride doubles apart */
    size_t stride;
    const dr_ray *r;
    double tmin;
    int watertight; /* the default method: inlined below */
    dr_shear sh;
    dr_leaf_filter filter; /* the mesh BVH's leaves (bvh/mesh.h); off unless set up there */
} mesh_query;

/* durer_vec3 arrays are read as doubles, three per vertex (stride 3). */
typedef char dr_vec3_is_three_doubles[sizeof(durer_vec3) == 3 * sizeof(double) ? 1 : -1];

/* The query in two steps: what a walk's box tests read (the mesh, the ray,
 * tmin), then the rest for the triangles (the method, the shear): the mesh
 * BVH does the second only at the first leaf a ray reaches (bvh/mesh.c), so
 * a ray that misses the mesh pays for its box tests alone. */
static inline void query_ray(mesh_query *q, const dr_mesh *m, const dr_ray *r, double tmin)
{
    q->m = m;
    q->r = r;
    q->tmin = tmin;
}
static inline void query_triangles(mesh_query *q, const durer_scene *s)
{
    q->methods = &s->methods;
    q->v = q->m->v;
    q->stride = q->m->stride;
    q->watertight = dr_watertight_is_method(&s->methods);
    dr_shear_setup(&q->sh, q->r);
    q->filter.on = 0;
}
static inline void query_setup(mesh_query *q, const durer_scene *s, const dr_mesh *m, const dr_ray *r, double tmin)
{
    query_ray(q, m, r, tmin);
    query_triangles(q, s);
}

/* Triangle `number` with vertex indices tri[0..2]; 1 if it became the best. */
DR_FORCE_INLINE int test_triangle(const mesh_query *q, const uint32_t *tri, uint32_t number, dr_best *best)
{
    double t, u, w;
#ifndef __OPTIMIZE_SIZE__
    durer_vec3 n;
#endif
    int hit;
    if (q->watertight)
        hit = dr_watertight(&q->sh, q->v + q->stride * tri[0], q->v + q->stride * tri[1], q->v + q->stride * tri[2],
                            q->tmin, best->pass, &t, &u, &w DR_WT_NORMAL(&n));
    else
        hit = dr_triangle_hit(q->methods, q->r, dr_mesh_vertex(q->m, tri[0]), dr_mesh_vertex(q->m, tri[1]),
                              dr_mesh_vertex(q->m, tri[2]), q->tmin, best->pass, &t, &u, &w);
    if (!hit || !dr_best_take(best, t, number)) return 0;
    best->hit.t = t;
    best->hit.u = u;
    best->hit.v = w;
#ifndef __OPTIMIZE_SIZE__
    if (q->watertight) best->hit.n = n; /* the flat check's: mesh_hit_normal need not compute it again */
#endif
    return 1;
}

/* The mesh's hit from the best one found (t, u, v, normal, triangle); the
 * rest of *h is the caller's to fill.  The normal is best->hit.n where
 * `known` (test_triangle's watertight test left it there, at -O2), else
 * computed here. */
static inline int mesh_hit_normal(const dr_mesh *m, const dr_best *best, int known, dr_hit *h)
{
    const uint32_t *tri;
    if (!best->found) return 0;
    h->t = best->hit.t;
    h->u = best->hit.u;
    h->v = best->hit.v;
    tri = m->idx + 3 * (size_t)best->rank;
#ifdef __OPTIMIZE_SIZE__
    (void)known;
    h->n = dr_triangle_normal(dr_mesh_vertex(m, tri[0]), dr_mesh_vertex(m, tri[1]), dr_mesh_vertex(m, tri[2]));
#else
    if (known) h->n = best->hit.n;
    else if (!dr_triangle_normal_plain(dr_mesh_vertex(m, tri[0]), dr_mesh_vertex(m, tri[1]), dr_mesh_vertex(m, tri[2]),
                                       &h->n))
        h->n = dr_triangle_normal(dr_mesh_vertex(m, tri[0]), dr_mesh_vertex(m, tri[1]), dr_mesh_vertex(m, tri[2]));
#endif
    h->prim = best->rank;
    return 1;
}

#endif
