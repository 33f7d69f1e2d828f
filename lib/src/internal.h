/*
 * internal.h -- what the library's files share and users never see.
 *
 * Data flow: the durer_scene_add_* calls fill the arrays below; commit
 * computes bounds and builds one accelerator per group; durer_cast walks
 * the root group, descending into instances with the ray mapped to the
 * child's space (origin by M^-1, direction by the linear part of M^-1,
 * never renormalised, so t is the same in every space).
 */
#ifndef DURER_INTERNAL_H
#define DURER_INTERNAL_H

#include "durer.h"
#include "vec.h"

#include <stdarg.h>

/* ---------------------------------------------------------------- rays */

/* A ray prepared for the kernels of one space. */
typedef struct dr_ray {
    durer_vec3 o, d;
    durer_vec3 inv_d; /* 1/d per axis, +-inf for a zero component */
    int kx, ky, kz;   /* watertight triangles: kz is the axis of largest |d| */
    double sx, sy, sz;/* shear constants: sx = d[kx]/d[kz], sy = d[ky]/d[kz], sz = 1/d[kz] */
} dr_ray;

void dr_ray_setup(dr_ray *ray, durer_vec3 origin, durer_vec3 direction);

/* What a kernel reports; the cast wrapper turns it into a durer_hit. */
typedef struct dr_hit {
    double t;
    durer_vec3 n;      /* geometric normal in the space of the ray, any length */
    double u, v;       /* triangle barycentrics of v1, v2 */
    uint32_t prim;     /* mesh triangle, CSG leaf object id */
    uint32_t object;   /* object id */
    uint32_t instance; /* innermost instance, DURER_INVALID_ID if none */
    uint32_t material;
} dr_hit;

/* --------------------------------------------------------------- objects */

typedef struct dr_sphere { durer_vec3 c; double r; } dr_sphere;
typedef struct dr_plane { durer_vec3 n; double d; } dr_plane; /* unit n, n.P = d */
typedef struct dr_aabb { durer_vec3 lo, hi; } dr_aabb;
typedef struct dr_triangle { durer_vec3 v0, v1, v2; } dr_triangle;
typedef struct dr_polygon {
    durer_vec3 *v;     /* n vertices */
    size_t n;
    durer_vec3 normal; /* unit Newell normal */
    double d;          /* normal . P = d */
    int drop;          /* axis dropped for the 2D inside test */
} dr_polygon;
typedef struct dr_mesh {
    durer_vec3 *v;
    size_t nv;
    uint32_t *idx; /* 3 per triangle */
    size_t nt;
    void *accel;   /* per-mesh acceleration, built at commit (NULL = loop) */
    int accel_kind;
    int closed;    /* every edge shared by exactly two triangles, set at commit */
    double magnitude; /* dr_box_magnitude of its bounds (accel/slab.h) */
} dr_mesh;
typedef struct dr_csg { int op; uint32_t children; } dr_csg;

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
    double m[16];    /* child -> parent */
    double inv[16];  /* parent -> child */
    durer_box bounds;/* in the parent's space, computed at commit */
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

#define DR_OPTION_COUNT 7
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
};

/* ------------------------------------------------------ memory and errors */

void *dr_alloc(durer_scene *s, size_t size);                 /* NULL on failure (message set) */
void *dr_try_alloc(durer_scene *s, size_t size);             /* NULL on failure, no message: for what can do without */
void *dr_calloc(durer_scene *s, size_t count, size_t size);  /* zeroed, overflow-checked */
void *dr_realloc(durer_scene *s, void *p, size_t old_size, size_t new_size);
void dr_free(durer_scene *s, void *p, size_t size);
durer_allocator dr_default_allocator(void);
/* Grow *array (element size elem) so that it holds at least need elements. */
durer_status dr_reserve(durer_scene *s, void **array, size_t *cap, size_t need, size_t elem);

/* Record an error message (printf-style), call the callback, return status. */
durer_status dr_error(durer_scene *s, durer_status status, const char *fmt, ...);
/* Report a warning through the callback (nothing is recorded). */
void dr_warning(durer_scene *s, const char *fmt, ...);

/* ------------------------------------------------------------------ shapes */

/* CSG spans: where a line is inside a solid, from `in` to `out`.  Each
 * boundary keeps its t, the outward normal of the solid there (in the ray's
 * space, any length) and the leaf object it lies on. in.t may be -inf and
 * out.t +inf (planes, origins inside). */
typedef struct dr_boundary { double t; durer_vec3 n; uint32_t leaf; } dr_boundary;
typedef struct dr_span { dr_boundary in, out; } dr_span;
#define DR_SPAN_LOCAL 16
typedef struct dr_span_list {
    dr_span *v;       /* = local until it outgrows it, then heap */
    size_t n, cap;
    const durer_scene *s;
    dr_span local[DR_SPAN_LOCAL];
} dr_span_list;
void dr_spans_init(dr_span_list *l, const durer_scene *s);
void dr_spans_free(dr_span_list *l);
/* Append a span; DURER_OK or DURER_ERROR_OUT_OF_MEMORY. */
int dr_spans_push(dr_span_list *l, const dr_span *sp);

/* One file per primitive under shapes/, each exporting one table. */
typedef struct dr_shape_ops {
    const char *name;
    /* Closest hit with tmin < t < tmax; fills t, n, u, v, prim; returns 1 or 0. */
    int (*intersect)(const durer_scene *s, const dr_object *o, const dr_ray *r, double tmin, double tmax, dr_hit *h);
    /* CSG: the sorted spans where the whole line o + t d is inside the solid.
     * NULL for shapes that are not solids. Returns 0, or a negative status. */
    int (*spans)(const durer_scene *s, const dr_object *o, const dr_ray *r, dr_span_list *out);
    /* Called at commit (may be NULL), e.g. to build a mesh's BVH. */
    durer_status (*commit)(durer_scene *s, dr_object *o);
    /* Free what the object owns (may be NULL). */
    void (*release)(durer_scene *s, dr_object *o);
} dr_shape_ops;

extern const dr_shape_ops dr_sphere_ops, dr_plane_ops, dr_box_ops, dr_triangle_ops, dr_polygon_ops, dr_mesh_ops,
    dr_csg_ops;
const dr_shape_ops *dr_shape_ops_of(int type);

/* Constructors: validate, fill o->u and o->bounds, or set an error. */
durer_status dr_sphere_make(durer_scene *s, dr_object *o, durer_vec3 center, double radius);
durer_status dr_plane_make(durer_scene *s, dr_object *o, durer_vec3 normal, double offset);
durer_status dr_box_make(durer_scene *s, dr_object *o, durer_vec3 lo, durer_vec3 hi);
durer_status dr_triangle_make(durer_scene *s, dr_object *o, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2);
durer_status dr_polygon_make(durer_scene *s, dr_object *o, const durer_vec3 *v, size_t n);
durer_status dr_mesh_make(durer_scene *s, dr_object *o, const durer_vec3 *v, size_t nv, const uint32_t *idx,
                          size_t nt);

/* CSG objects (csg.c): validate and make; at commit, once the children
 * group is finished (and every mesh knows whether it is closed), check that
 * every child is a solid and set the bounds the operation implies. */
durer_status dr_csg_make(durer_scene *s, dr_object *o, int op, uint32_t children);
durer_status dr_csg_finish(durer_scene *s, dr_object *o);
/* Check that members first.. of a CSG children group are solids, through
 * instances (meshes are judged at commit); the parser calls it after each
 * child it reads, so that the error has a line. */
durer_status dr_csg_check_children(durer_scene *s, uint32_t children, size_t first);
/* Guard of every building call: NULL scene or committed scene. */
durer_status dr_check_mutable(durer_scene *s, const char *call);

/* Triangle kernel shared by triangles and meshes, per scene method. */
int dr_triangle_hit(const dr_methods *m, const dr_ray *r, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double tmin,
                    double tmax, double *t, double *u, double *v);
/* The geometric normal (v1-v0)x(v2-v0), any length; when rounding has
 * cancelled most of it (one vertex far from the other two), the same vector
 * from the vertex opposite the longest edge. */
durer_vec3 dr_triangle_normal(durer_vec3 v0, durer_vec3 v1, durer_vec3 v2);
/* 1 when that normal is the zero vector: a degenerate triangle (allowed in
 * meshes), which the kernels never report as hit. */
static inline int dr_triangle_flat(durer_vec3 v0, durer_vec3 v1, durer_vec3 v2)
{
    durer_vec3 n = dr_triangle_normal(v0, v1, v2);
    return n.x == 0 && n.y == 0 && n.z == 0;
}

/* ------------------------------------------------------------- traversal */

/* Closest (any = 0) or any (any = 1) hit of a member of group g. */
int dr_group_intersect(const durer_scene *s, uint32_t g, const dr_ray *r, double tmin, double tmax, dr_hit *h,
                       int any);
/* One member of a group: an object, or an instance (the ray is mapped in). */
int dr_member_intersect(const durer_scene *s, const durer_member *m, const dr_ray *r, double tmin, double tmax,
                        dr_hit *h, int any);
/* One object in its group's space; sets object, material. */
int dr_object_intersect(const durer_scene *s, uint32_t id, const dr_ray *r, double tmin, double tmax, dr_hit *h);
/* Map a ray into an instance's child space: origin by M^-1, direction by
 * its linear part.  *scale is the child's t per parent t: 1, or a power of
 * two when the direction over- or underflowed through M^-1 and was mapped
 * from d 2^-e instead.  0 when no finite ray represents it there (an
 * origin mapped past DBL_MAX): nothing is hit in that child. */
int dr_instance_ray(const dr_instance *in, const dr_ray *r, dr_ray *out, double *scale);
/* durer_cast's checks of a ray (DURER_OK or the error) and its output of a
 * hit, shared with bundles. */
int dr_ray_problem(const durer_scene *s, const durer_ray *ray);
void dr_hit_publish(const durer_ray *ray, const dr_hit *h, durer_hit *hit);
/* durer_cast on n <= DR_BUNDLE_MAX rays at once (accel/bundle.c), with the
 * very same results ray by ray; coherent rays (a camera's neighbouring
 * pixels) are traced as one bundle where the scene allows. */
#define DR_BUNDLE_MAX 64
void dr_cast_bundle(const durer_scene *s, const durer_ray *rays, int n, durer_hit *hits, int *results);

/* ---------------------------------------------------------- acceleration */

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

/* Phong colour of a hit seen along ray (shade.c). */
durer_color dr_shade(const durer_scene *s, const durer_ray *ray, const durer_hit *hit, int shadows);

/* ------------------------------------------------------------------ camera */

/* A camera's basis and extents, computed once per image. */
typedef struct dr_camera_frame {
    int kind;
    durer_vec3 eye, w, right, up;
    double half_w, half_h; /* half extents: tan(fov/2) scaled, or window halves */
    double inv_w, inv_h;   /* 1 / image size in pixels */
} dr_camera_frame;
durer_status dr_camera_frame_init(dr_camera_frame *f, const durer_camera *c, int width, int height);
void dr_camera_frame_ray(const dr_camera_frame *f, double px, double py, durer_ray *ray);

/* -------------------------------------------------------------- threading */

/* Run fn(ctx, task) for task = 0..tasks-1 on up to `threads` threads
 * (1 = the calling thread).  After each task, done(ctx, task, finished,
 * tasks) is called with the other threads held off (done may be NULL).  Returns
 * DURER_OK, or OUT_OF_MEMORY when no thread could be started at all. */
durer_status dr_parallel_for(int threads, int tasks, void (*fn)(void *ctx, int task),
                             void (*done)(void *ctx, int task, int finished, int tasks), void *ctx);
int dr_online_cores(void);

/* --------------------------------------------------------------- matrices */

void dr_mat_identity(double m[16]);
void dr_mat_mul(const double a[16], const double b[16], double out[16]); /* out = a b */
/* Inverse of an affine matrix; 0 when singular, not finite, not affine, or
 * nearly singular: condition number ||A|| ||A^-1|| (infinity norm) above
 * DR_MAX_CONDITION, or A A^-1 not I to 2^-10. */
#define DR_MAX_CONDITION 0x1p40
int dr_mat_inverse(const double m[16], double inv[16]);
durer_vec3 dr_mat_point(const double m[16], durer_vec3 p);
durer_vec3 dr_mat_vector(const double m[16], durer_vec3 v);
/* n' = (M^-1)^T n, given inv = M^-1. */
durer_vec3 dr_mat_normal(const double inv[16], durer_vec3 n);
/* Bounds of a box mapped by m (infinite stays infinite). */
durer_box dr_mat_box(const double m[16], durer_box b);

durer_box dr_box_empty(void);
durer_box dr_box_infinite(void);
void dr_box_grow(durer_box *b, durer_vec3 p);
void dr_box_union(durer_box *b, const durer_box *other);
int dr_box_is_finite(const durer_box *b);
/* The largest finite |coordinate| of a box (0 for an empty or infinite one). */
double dr_box_magnitude(const durer_box *b);

#endif /* DURER_INTERNAL_H */
