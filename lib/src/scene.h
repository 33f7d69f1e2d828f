/*
 * scene.h -- the scene model behind the opaque durer_scene: objects,
 * instances, groups, materials, lights and options.
 *
 * Data flow: the durer_scene_add_* calls fill the arrays below; commit
 * computes bounds and builds one accelerator per group; durer_cast walks
 * the root group, descending into instances with the ray mapped to the
 * child's space (origin by M^-1, direction by the linear part of M^-1,
 * never renormalised, so t is the same in every space).
 */
#ifndef DURER_SCENE_H
#define DURER_SCENE_H

#include "durer.h"
#include "feature_set.h"

typedef struct dr_sphere {
    durer_vec3 c;
    double r;
} dr_sphere;
typedef struct dr_plane {
    durer_vec3 n;
    double d;
} dr_plane; /* unit n, n.P = d */
typedef struct dr_aabb {
    durer_vec3 lo, hi;
} dr_aabb;
typedef struct dr_triangle {
    durer_vec3 v0, v1, v2;
} dr_triangle;
typedef struct dr_polygon {
    durer_vec3 *v; /* n vertices */
    size_t n;
    durer_vec3 normal; /* unit Newell normal */
    double d;          /* normal . P = d */
    int drop;          /* axis dropped for the 2D inside test */
} dr_polygon;
/* A mesh's payload (vertices, indices, structure) belongs to one object,
 * its owner; objects that share it (durer_scene_share_mesh, a scene file's
 * TriangleMesh statements of one OBJ) copy these fields and name the owner,
 * so each costs one dr_object.  Commit builds the structure for the owner
 * only and copies it to the others; release frees it with the owner. */
typedef struct dr_mesh {
    const double *v; /* vertex k is v[stride * k .. + 2] */
    size_t stride;   /* doubles from one vertex to the next, >= 3 */
    size_t nv;
    const uint32_t *idx; /* 3 per triangle */
    size_t nt;
    void *accel; /* per-mesh acceleration, built at commit (NULL = loop) */
    int accel_kind;
    int closed;       /* every edge shared by exactly two triangles, set at commit */
    double magnitude; /* dr_box_magnitude of its bounds (accel/slab.h) */
    uint32_t owner;   /* the object that owns the payload: itself, or the first object of a shared mesh */
    uint32_t users;   /* owner: objects drawing the payload, itself included */
    int borrowed;     /* v and idx are the caller's (durer_scene_add_mesh_shared): never freed */
} dr_mesh;

/* Vertex k of vertices v laid out `stride` doubles apart. */
static inline durer_vec3 dr_vertex_at(const double *v, size_t stride, size_t k)
{
    durer_vec3 p;
    v += stride * k;
    p.x = v[0];
    p.y = v[1];
    p.z = v[2];
    return p;
}
static inline durer_vec3 dr_mesh_vertex(const dr_mesh *m, size_t k) { return dr_vertex_at(m->v, m->stride, k); }
typedef struct dr_csg {
    int op;
    uint32_t children;
} dr_csg;

typedef struct dr_object {
    int type; /* durer_object_type */
    uint32_t group;
    uint32_t material;
    durer_box bounds; /* in its group's space, computed when added */
    union {
        dr_sphere sphere;
        dr_plane plane;
        dr_aabb box;
        dr_triangle tri;
        dr_polygon poly;
        dr_mesh mesh;
        dr_csg csg;
    } u;
} dr_object;

typedef struct dr_instance {
    uint32_t group, child;
    double m[16];     /* child -> parent */
    double inv[16];   /* parent -> child */
    durer_box bounds; /* in the parent's space, computed at commit */
} dr_instance;

typedef struct dr_group {
    durer_member *members;
    size_t count, cap;
    durer_box *member_bounds; /* one per member, computed at commit */
    durer_box bounds;         /* union of member bounds (may be infinite) */
    double magnitude;         /* largest finite |coordinate| of the member bounds (slab.h) */
    int csg_owner;            /* 1 when the children group of a CSG object */
    int accel_kind;           /* durer_accel actually built */
    void *accel;
} dr_group;

/* ----------------------------------------------------------------- scene */

typedef struct dr_methods {
    int sphere, triangle, box, transform, precision; /* durer_*_method values */
} dr_methods;

#define DR_OPTION_COUNT DURER_OPTION_COUNT
#define DR_ERROR_SIZE 1024

struct durer_scene {
    durer_allocator alloc;
    size_t memory;
    char error[DR_ERROR_SIZE];
    durer_message_fn message_fn;
    void *message_user;
    int committed;
    int options[DR_OPTION_COUNT];
    dr_methods methods;
    int build_threads; /* durer_scene_set_build_threads: 0 = online cores */

    dr_object *objects;
    size_t object_count, object_cap;
    dr_group *groups;
    size_t group_count, group_cap;
    dr_instance *instances;
    size_t instance_count, instance_cap;
    durer_material_info *materials;
    size_t material_count, material_cap;
    durer_light_info *lights;
    size_t light_count, light_cap;

    durer_color background, ambient;
    int has_camera;
    durer_camera camera;
    struct dr_world *world; /* DURER_TRANSFORM_WORLD_SPACE's copies (world.h), or NULL */
};

/* An object's id, for an object of s->objects; world.c's copies live in
 * arrays of their own, where subtracting s->objects would be undefined:
 * they get DR_NO_ID, and world.c writes the copied object's id itself.  The
 * comparison is of addresses as integers, defined for any two pointers. */
#define DR_NO_ID 0xFFFFFFFFu
static inline uint32_t dr_object_id(const durer_scene *s, const dr_object *o)
{
    uintptr_t a = (uintptr_t)(const void *)o, b = (uintptr_t)(const void *)s->objects;
    return a >= b && a - b < s->object_count * sizeof *o ? (uint32_t)((a - b) / sizeof *o) : DR_NO_ID;
}

/* Guard of every building call: NULL scene or committed scene. */
durer_status dr_check_mutable(durer_scene *s, const char *call);
#endif
