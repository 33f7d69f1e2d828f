/*
 * durer.h -- the one public header of durer, a C99 ray-casting library.
 *
 * Model: create a scene, add materials, lights and objects, commit, then
 * query it with durer_cast / durer_occluded or draw it with durer_render.
 * Threads: there is no global state, so different scenes may be used from
 * different threads at once.  A committed scene is immutable: durer_cast,
 * durer_occluded, durer_render, durer_shade, durer_scene_bounds, the count
 * calls and every durer_scene_get_* call on it are thread-safe (a custom
 * allocator must then be thread-safe too: CSG casts may allocate).  All
 * building calls (add_*, set_*, commit, load) and durer_scene_free are not:
 * one thread at a time per scene.  Limits: docs/robustness.md.
 *
 * Conventions
 *  - Coordinates, rays and hits are double.  Right-handed world space.
 *  - Matrices are double[16], row-major, acting on column vectors: p' = M p,
 *    with the translation in m[3], m[7], m[11]; the last row must be 0 0 0 1.
 *  - Colours are linear RGB doubles; render output is linear float.
 *  - Ids are dense uint32_t counters from 0, in order of addition, one
 *    counter each for objects, groups, instances, materials and lights.
 *  - Errors are values: building calls return a durer_status (DURER_OK or a
 *    negative code) and leave a message in durer_scene_error(); queries return
 *    DURER_HIT / DURER_MISS or a negative code.  The library never prints,
 *    aborts or exits.
 */
#ifndef DURER_H
#define DURER_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Symbols the shared library exports (everything else is hidden). */
#if defined(DURER_BUILD) && defined(__GNUC__)
#define DURER_API __attribute__((visibility("default")))
#else
#define DURER_API
#endif

#define DURER_VERSION_MAJOR 0
#define DURER_VERSION_MINOR 1
#define DURER_VERSION_PATCH 0
#define DURER_VERSION_STRING "0.1.0"

/* ------------------------------------------------------------------ status */

typedef enum durer_status {
    DURER_OK = 0,
    DURER_ERROR_INVALID_ARGUMENT = -1, /* NULL, NaN/inf, degenerate, out of range */
    DURER_ERROR_OUT_OF_MEMORY = -2,
    DURER_ERROR_NOT_COMMITTED = -3, /* a query on a scene not yet committed */
    DURER_ERROR_COMMITTED = -4,     /* a change to a scene already committed */
    DURER_ERROR_PARSE = -5,         /* scene or OBJ text that does not parse */
    DURER_ERROR_IO = -6,            /* a file that cannot be opened or read */
    DURER_ERROR_LIMIT = -7,         /* a documented limit exceeded */
    DURER_ERROR_UNSUPPORTED = -8    /* valid, but not something durer does, or a feature this
                                     * build leaves out (DURER_FEATURES, docs/embedding.md) */
} durer_status;

/* Results of durer_cast and durer_occluded (errors are negative). */
#define DURER_MISS 0
#define DURER_HIT 1

/* "no object", "no instance", "default material", "root group"... */
#define DURER_INVALID_ID 0xFFFFFFFFu
#define DURER_ROOT_GROUP 0u
#define DURER_DEFAULT_MATERIAL DURER_INVALID_ID

/* Documented limits (see docs/robustness.md). */
#define DURER_MAX_NESTING 128         /* instance/CSG levels below the root */
#define DURER_MAX_OBJECTS 0x7FFFFFFFu /* ids of any kind */
#define DURER_MAX_POLYGON_VERTICES 1000000u

/* A short English name for a status code ("invalid argument", ...). */
DURER_API const char *durer_status_string(int status);
/* The library's version, "MAJOR.MINOR.PATCH". */
DURER_API const char *durer_version(void);

/* ----------------------------------------------------------------- basics */

typedef struct durer_vec3 {
    double x, y, z;
} durer_vec3;

typedef struct durer_color {
    double r, g, b;
} durer_color;

typedef struct durer_box {
    durer_vec3 min, max; /* empty when min > max on any axis */
} durer_box;

/* A ray: points origin + t*direction with tmin < t <= tmax.  The direction
 * may have any non-zero finite length; t is measured along it as given. */
typedef struct durer_ray {
    durer_vec3 origin;
    durer_vec3 direction;
    double tmin, tmax; /* tmin may be -INFINITY, tmax +INFINITY */
} durer_ray;

/* The closest hit of a ray. */
typedef struct durer_hit {
    double t;                 /* parametric, along the given direction */
    uint32_t object_id;       /* the object added (a CSG node for CSG) */
    uint32_t primitive_index; /* triangle of a mesh, leaf object id of a CSG; else 0 */
    uint32_t instance_id;     /* innermost instance the hit was found through, or DURER_INVALID_ID */
    uint32_t material_id;     /* material that shades it (DURER_DEFAULT_MATERIAL if none) */
    durer_vec3 point;         /* origin + t*direction, world space */
    durer_vec3 normal;        /* unit world-space geometric normal (see below) */
    double u, v;              /* barycentrics of v1 and v2 for triangles; else 0 */
    int front_face;           /* 1 if the ray meets the side the normal points to */
    durer_vec3 point_error;   /* per-axis bound on |point - a point exactly on the surface| (below) */
} durer_hit;
/* point_error: a conservative absolute bound, per axis, on the distance
 * from `point` to a point exactly on the primitive's surface (pbrt's
 * pError): the hit refined onto the sphere, the point of the barycentrics
 * (u, v), the foot on the plane or face, mapped out through every
 * instance's matrix with its rounding (docs/accuracy.md, "Error bounds").
 * It bounds where the surface is, not how far along it the exact ray
 * would have met it.  A miss leaves t = +INFINITY in the hit. */
/* Normals: outward for closed solids (sphere, box, closed CSG); the plane's
 * own normal for planes; (v1-v0)x(v2-v0) normalised for triangles and mesh
 * triangles; Newell's normal for polygons (follows the vertex order).  They
 * are not flipped toward the ray: front_face says which side was hit. */

/* ------------------------------------------------------------- allocation */

/* A replaceable allocator: every allocation of a scene goes through it.
 * realloc/free receive sizes so that fixed-pool allocators can work. */
typedef struct durer_allocator {
    void *(*alloc)(void *user, size_t size);
    void *(*realloc)(void *user, void *ptr, size_t old_size, size_t new_size);
    void (*free)(void *user, void *ptr, size_t size);
    void *user;
} durer_allocator;

/* ------------------------------------------------------------------ scene */

typedef struct durer_scene durer_scene;

typedef enum durer_severity { DURER_SEVERITY_WARNING = 1, DURER_SEVERITY_ERROR = 2 } durer_severity;
/* Called for every error and warning a building call produces. */
typedef void (*durer_message_fn)(void *user, durer_severity severity, int status, const char *message);

/* Create an empty scene with malloc/free; NULL only when out of memory. */
DURER_API durer_scene *durer_scene_create(void);
/* Create a scene whose every allocation goes through `allocator` (copied). */
DURER_API durer_status durer_scene_create_with(const durer_allocator *allocator, durer_scene **out);
/* Free a scene and everything it owns; NULL is a no-op. */
DURER_API void durer_scene_free(durer_scene *scene);
/* The message of the last failed building call ("" if none). */
DURER_API const char *durer_scene_error(const durer_scene *scene);
/* Route errors and warnings to a callback as they happen (NULL to stop). */
DURER_API void durer_scene_set_message_callback(durer_scene *scene, durer_message_fn fn, void *user);
/* Build bounds and acceleration; afterwards the scene is immutable. A second
 * commit returns DURER_ERROR_COMMITTED. */
DURER_API durer_status durer_scene_commit(durer_scene *scene);
/* 1 once committed, else 0. */
DURER_API int durer_scene_is_committed(const durer_scene *scene);
/* Bytes currently allocated by the scene (through its allocator): not the
 * caller's buffers that durer_scene_add_mesh_shared meshes draw. */
DURER_API size_t durer_scene_memory(const durer_scene *scene);

/* Options, set before commit.  Defaults are listed first in each enum. */
typedef enum durer_option {
    DURER_OPTION_ACCEL = 1,            /* durer_accel */
    DURER_OPTION_SPHERE_METHOD = 2,    /* durer_sphere_method */
    DURER_OPTION_TRIANGLE_METHOD = 3,  /* durer_triangle_method */
    DURER_OPTION_BOX_METHOD = 4,       /* durer_box_method */
    DURER_OPTION_TRANSFORM_METHOD = 5, /* durer_transform_method */
    DURER_OPTION_PRECISION = 6,        /* durer_precision */
    DURER_OPTION_BVH_QUALITY = 7       /* durer_bvh_quality */
} durer_option;
/* How many values each enum has: they are 0 .. COUNT - 1 (options 1 ..
 * COUNT - 1), and durer_scene_set_option refuses any other.  Macros, not
 * enumerators, so that a switch over an enum need not name them. */
#define DURER_OPTION_COUNT 8
typedef enum durer_accel {
    DURER_ACCEL_AUTO = 0,
    DURER_ACCEL_NONE = 1,
    DURER_ACCEL_BVH = 2,
    DURER_ACCEL_GRID = 3
} durer_accel;
#define DURER_ACCEL_COUNT 4
/* The name of an accelerator ("auto", "none", "bvh", "grid"), as the CLI
 * and the docs call it; NULL for a value that is none. */
DURER_API const char *durer_accel_name(durer_accel kind);
typedef enum durer_sphere_method { DURER_SPHERE_STABLE = 0, DURER_SPHERE_TEXTBOOK = 1 } durer_sphere_method;
#define DURER_SPHERE_METHOD_COUNT 2
typedef enum durer_triangle_method {
    DURER_TRIANGLE_WATERTIGHT = 0, /* Woop, Benthin & Wald 2013 */
    DURER_TRIANGLE_MOLLER_TRUMBORE = 1,
    DURER_TRIANGLE_PLANE_EDGES = 2, /* support plane + 3D edge tests */
    DURER_TRIANGLE_PROJECT_2D = 3   /* support plane + 2D inclusion */
} durer_triangle_method;
#define DURER_TRIANGLE_METHOD_COUNT 4
typedef enum durer_box_method { DURER_BOX_ROBUST = 0, DURER_BOX_LECTURE = 1 } durer_box_method;
#define DURER_BOX_METHOD_COUNT 2
/* How instances are cast.  UNNORMALIZED and NORMALIZED map each ray into
 * the instance (the lecture's Option 2; t kept, or the direction
 * renormalised).  WORLD_SPACE (Option 1) copies, at commit, every primitive
 * seen through instances into world space, once per path from the root:
 * vertices through M, planes through M^-T, spheres as the quadric
 * M^-T Q M^-1, boxes as parallelepipeds, CSG objects with their children
 * by the same rules; hits report the same ids, and
 * durer_scene_world_stats what the copies cost.  Which is better
 * where: docs/accuracy.md (F16) and docs/performance.md. */
typedef enum durer_transform_method {
    DURER_TRANSFORM_UNNORMALIZED = 0,
    DURER_TRANSFORM_NORMALIZED = 1,
    DURER_TRANSFORM_WORLD_SPACE = 2
} durer_transform_method;
#define DURER_TRANSFORM_METHOD_COUNT 3
typedef enum durer_precision { DURER_PRECISION_DOUBLE = 0, DURER_PRECISION_FLOAT = 1 } durer_precision;
#define DURER_PRECISION_COUNT 2
/* How the commit builds BVHs (every BVH of the scene: meshes' and groups').
 * DEFAULT: binned SAH, 8 bins per axis.  HIGH: 32 bins, a slightly better
 * tree for a dearer build (measured: 1-2% fewer nodes a ray for 11-15% more
 * commit instructions, docs/performance.md "Build quality on the uneven
 * mesh").  Answers are the same bits either way: only the tree differs.  A
 * build without the methods feature (lib/features.mk) has DEFAULT only. */
typedef enum durer_bvh_quality { DURER_BVH_QUALITY_DEFAULT = 0, DURER_BVH_QUALITY_HIGH = 1 } durer_bvh_quality;
#define DURER_BVH_QUALITY_COUNT 2
/* Set an option (before commit). Unknown options or values: INVALID_ARGUMENT. */
DURER_API durer_status durer_scene_set_option(durer_scene *scene, durer_option option, int value);
/* Read an option's current value (its default if never set); -1 if unknown. */
DURER_API int durer_scene_get_option(const durer_scene *scene, durer_option option);
/* An option's key as the CLI (--method KEY=VALUE) and the docs spell it:
 * "accel", "sphere", "triangle", "box", "transform", "precision",
 * "bvh-quality"; NULL for an unknown option.  Loop option = 1 ..
 * DURER_OPTION_COUNT - 1. */
DURER_API const char *durer_option_name(durer_option option);
/* The name of one of an option's values ("watertight", "moller-trumbore",
 * "normalized", "float", "bvh", ...); NULL when `value` is out of range, so
 * a loop over value = 0, 1, ... until NULL lists them, the default first. */
DURER_API const char *durer_option_value_name(durer_option option, int value);
/* Threads the commit builds BVHs with (before commit): 0 = online cores
 * (the default), 1 = the calling thread only, at most
 * DURER_MAX_BUILD_THREADS; others: INVALID_ARGUMENT.  The structures built
 * are the same, to the byte, for any count.  With 2 or more, a mesh of
 * 65536 triangles or more has its closedness check (for CSG) run on one
 * thread more beside its build. */
#define DURER_MAX_BUILD_THREADS 256
DURER_API durer_status durer_scene_set_build_threads(durer_scene *scene, int threads);

/* ------------------------------------------------------- appearance, lights */

typedef struct durer_material {
    durer_color diffuse;
    durer_color specular;
    double exponent; /* Phong exponent, >= 0 */
    double ambient;  /* ambient factor: ambient term = ambient * ambient_light * diffuse */
} durer_material;

/* Add a Phong material. */
DURER_API durer_status durer_scene_add_material(durer_scene *scene, const durer_material *material, uint32_t *id);
/* Add a 3D checkerboard of two existing materials: the world hit point p is
 * mapped by `matrix` (NULL = identity) to q; q's cell floor(qx)+floor(qy)+
 * floor(qz) even shades with material_a, odd with material_b. */
DURER_API durer_status durer_scene_add_checker(durer_scene *scene, const double matrix[16], uint32_t material_a,
                                               uint32_t material_b, uint32_t *id);

/* A directional light shining along `direction` (toward the scene). */
DURER_API durer_status durer_scene_add_directional_light(durer_scene *scene, durer_vec3 direction, durer_color color,
                                                         uint32_t *id);
/* A point light; intensity at distance d is color / (constant + linear d + quadratic d^2). */
DURER_API durer_status durer_scene_add_point_light(durer_scene *scene, durer_vec3 position, durer_color color,
                                                   double constant, double linear, double quadratic, uint32_t *id);
/* Colour of rays that hit nothing (default 0.5 grey). */
DURER_API durer_status durer_scene_set_background(durer_scene *scene, durer_color color);
/* Ambient light (default black). */
DURER_API durer_status durer_scene_set_ambient(durer_scene *scene, durer_color color);

/* ------------------------------------------------------------------ camera */

typedef enum durer_camera_kind { DURER_CAMERA_PERSPECTIVE = 0, DURER_CAMERA_ORTHOGRAPHIC = 1 } durer_camera_kind;

/* Basis: w = normalise(direction), right = normalise(w x up),
 * up' = right x w.  The image spans right horizontally and up' vertically.
 * Perspective: rays from `position`; fov_degrees is the full vertical field
 * of view; the horizontal extent is aspect times the vertical one.
 * Orthographic: parallel rays along w from a window centred at `position`,
 * `size` high and aspect*size wide (the course's square window when 1:1). */
typedef struct durer_camera {
    durer_camera_kind kind;
    durer_vec3 position;
    durer_vec3 direction;
    durer_vec3 up;
    double fov_degrees; /* perspective, in (0, 180) */
    double size;        /* orthographic window height, > 0 */
    double aspect;      /* width / height; 0 = take it from the image */
} durer_camera;

/* Store a camera in the scene (scene files do this); checked for sanity. */
DURER_API durer_status durer_scene_set_camera(durer_scene *scene, const durer_camera *camera);
/* The scene's camera; DURER_ERROR_INVALID_ARGUMENT if it has none. */
DURER_API durer_status durer_scene_get_camera(const durer_scene *scene, durer_camera *camera);

/* The ray through image point (px, py) of a width x height image: (0,0) is
 * the top-left corner of the top-left pixel, x grows right and y down, so
 * pixel (i, j) (column i, row j from the top) has its centre at
 * (i + 0.5, j + 0.5).  tmin/tmax: perspective 0..inf, orthographic -inf..inf
 * (the course's convention).  The direction is unit length. */
DURER_API durer_status durer_camera_ray(const durer_camera *camera, int width, int height, double px, double py,
                                        durer_ray *ray);

/* ---------------------------------------------------------------- objects */

/* Every object and instance is added to a group.  DURER_ROOT_GROUP is what is
 * rendered; other groups are drawn only through instances (each instance a
 * transform), and one group can be instanced many times without copying.
 * `material` may be DURER_DEFAULT_MATERIAL (white diffuse, no specular). */
DURER_API durer_status durer_scene_add_group(durer_scene *scene, uint32_t *group);

DURER_API durer_status durer_scene_add_sphere(durer_scene *scene, uint32_t group, durer_vec3 center, double radius,
                                              uint32_t material, uint32_t *id);
/* The plane n.P = offset (n need not be unit; it is normalised, offset scaled). */
DURER_API durer_status durer_scene_add_plane(durer_scene *scene, uint32_t group, durer_vec3 normal, double offset,
                                             uint32_t material, uint32_t *id);
/* An axis-aligned box; min < max on every axis. */
DURER_API durer_status durer_scene_add_box(durer_scene *scene, uint32_t group, durer_vec3 min, durer_vec3 max,
                                           uint32_t material, uint32_t *id);
DURER_API durer_status durer_scene_add_triangle(durer_scene *scene, uint32_t group, durer_vec3 v0, durer_vec3 v1,
                                                durer_vec3 v2, uint32_t material, uint32_t *id);
/* A planar polygon of n >= 3 vertices, convex or not (even-odd inside rule).
 * Vertices must be coplanar within a relative 1e-9 of the polygon's size. */
DURER_API durer_status durer_scene_add_polygon(durer_scene *scene, uint32_t group, const durer_vec3 *vertices, size_t n,
                                               uint32_t material, uint32_t *id);
/* A triangle mesh: vertices and 3 indices per triangle, copied.  Degenerate
 * triangles (zero area) are allowed in meshes and never hit. */
DURER_API durer_status durer_scene_add_mesh(durer_scene *scene, uint32_t group, const durer_vec3 *vertices,
                                            size_t vertex_count, const uint32_t *indices, size_t triangle_count,
                                            uint32_t material, uint32_t *id);
/* A triangle mesh over the caller's own buffers, not copied (as Embree's
 * rtcSetSharedGeometryBuffer): vertex k is vertices[vertex_stride * k],
 * [.. + 1] and [.. + 2] (x y z; vertex_stride >= 3 doubles, 3 when packed),
 * and triangle i is indices[3 * i .. 3 * i + 2].  They are checked as
 * durer_scene_add_mesh checks its arrays, and the indices again at commit.
 * The caller keeps both buffers alive and unchanged until durer_scene_free.
 * If they change anyway, the answers (hits, bounds, closedness) are
 * undefined, but the library never reads or writes past the arrays it owns:
 * an index changed out of range before commit makes the commit fail, and
 * after it the caller's indices only ever address the caller's vertices
 * (so an index the caller then changes out of range reads outside the
 * caller's own buffer, as any wrong index into it would).  Only what the
 * library allocates counts in durer_scene_memory, not these buffers. */
DURER_API durer_status durer_scene_add_mesh_shared(durer_scene *scene, uint32_t group, const double *vertices,
                                                   size_t vertex_count, size_t vertex_stride, const uint32_t *indices,
                                                   size_t triangle_count, uint32_t material, uint32_t *id);
/* Add an object into `group` that draws the mesh of object `mesh` again (a
 * mesh object, added before): the same vertices, indices and structure,
 * built once at commit and freed once, with an id, a group and a material
 * of its own.  Hits on it report its own id; primitive_index is the
 * triangle, as for the mesh itself.  It costs a few hundred bytes at most
 * whatever the mesh's size.  A scene file's TriangleMesh statements of one
 * OBJ file are such objects. */
DURER_API durer_status durer_scene_share_mesh(durer_scene *scene, uint32_t group, uint32_t mesh, uint32_t material,
                                              uint32_t *id);
/* Place `child` group inside `group` with transform `matrix` (object -> parent
 * space).  The matrix must be finite and invertible; cycles are refused at
 * commit, as is nesting deeper than DURER_MAX_NESTING. */
DURER_API durer_status durer_scene_add_instance(durer_scene *scene, uint32_t group, uint32_t child,
                                                const double matrix[16], uint32_t *instance_id);

typedef enum durer_csg_op { DURER_CSG_UNION = 0, DURER_CSG_INTERSECTION = 1, DURER_CSG_DIFFERENCE = 2 } durer_csg_op;
/* A CSG object over the members of `children` (a group of two or more solids:
 * spheres, boxes, planes as half-spaces n.P < offset, closed meshes, CSG
 * objects and instances of such groups).  Difference is A - B - C ...  The
 * children group is consumed: it cannot also be instanced. */
DURER_API durer_status durer_scene_add_csg(durer_scene *scene, uint32_t group, durer_csg_op op, uint32_t children,
                                           uint32_t *id);

/* ----------------------------------------------------------------- queries */

/* The closest hit of `ray` with tmin < t <= tmax; with a finite tmin, t must
 * be beyond it by more than the kernel's own error bound on t (so a ray
 * spawned off a surface does not find it again; docs/accuracy.md).  Returns
 * DURER_HIT (and fills *hit), DURER_MISS (t = +INFINITY in *hit), or a
 * negative status: NOT_COMMITTED, or
 * INVALID_ARGUMENT for NULL pointers, a zero or non-finite direction, a
 * non-finite origin, NaN bounds or tmin > tmax. Thread-safe. */
DURER_API int durer_cast(const durer_scene *scene, const durer_ray *ray, durer_hit *hit);
/* Any hit with tmin < t <= tmax (for shadow rays): DURER_HIT or DURER_MISS,
 * or a negative status as durer_cast. Thread-safe. */
DURER_API int durer_occluded(const durer_scene *scene, const durer_ray *ray);
/* Rays that leave a surface (pbrt-v4's SpawnRay protocol): the origin is
 * the hit's point moved along its normal by dot(|normal|, point_error) to
 * the side the new ray goes to, each coordinate rounded one ulp further
 * away, so that it lies surely off the surface; every kernel refuses a t
 * within its own error bound of tmin, so a spawned ray does not find the
 * surface it leaves again (docs/accuracy.md, "Spawned rays").  A hit is a
 * miss (INVALID_ARGUMENT) when its t, point, normal or point_error is not
 * finite, or its normal is zero: durer_cast leaves t = +INFINITY on a miss.
 * All three return DURER_OK or INVALID_ARGUMENT (NULL pointers, a miss, a
 * zero or non-finite direction, a target on the origin).
 *  - durer_spawn_ray: along `direction` (any non-zero finite length);
 *    tmin 0, tmax +INFINITY.
 *  - durer_spawn_ray_to: toward the point `target` (taken as exact):
 *    direction = target - origin, tmin 0 and tmax 1 - 2^-50, so the ray ends
 *    strictly before the target whatever the rounding of that difference
 *    (at most 2^-53 of it per axis).
 *  - durer_spawn_ray_between: from one surface point to another: the target
 *    is `to`'s point offset by its own error toward `from`, as the origin,
 *    then as spawn_ray_to; so neither surface is found again. */
DURER_API durer_status durer_spawn_ray(const durer_hit *hit, durer_vec3 direction, durer_ray *out);
DURER_API durer_status durer_spawn_ray_to(const durer_hit *hit, durer_vec3 target, durer_ray *out);
DURER_API durer_status durer_spawn_ray_between(const durer_hit *from, const durer_hit *to, durer_ray *out);
/* World-space bounds of every finite object (planes are left out). */
DURER_API durer_status durer_scene_bounds(const durer_scene *scene, durer_box *bounds);

/* Streams: many rays at once, in any order.  The library sorts them into
 * coherent bundles itself (by direction octant, then origin and direction
 * along a Morton curve) and casts the bundles on `threads` threads; each
 * ray's answer is durer_cast's (or durer_occluded's) for it, to the bit:
 * results[i] is DURER_HIT, DURER_MISS or that ray's negative status, and
 * hits[i] is written as durer_cast writes it (a miss sets only its t, to
 * +INFINITY).  Return DURER_OK,
 * or INVALID_ARGUMENT (NULL arrays with n > 0, NULL scene, threads < 0),
 * NOT_COMMITTED, OUT_OF_MEMORY; n = 0 does nothing.  Memory: about 24
 * bytes per ray up to 65536 rays, through the scene's allocator, once per
 * call.  Thread-safe. */
typedef struct durer_stream_options {
    int threads; /* 0 = online cores (default); 1 = the calling thread only */
} durer_stream_options;
/* Fill *options with the defaults. */
DURER_API void durer_stream_options_default(durer_stream_options *options);
DURER_API durer_status durer_cast_stream(const durer_scene *scene, const durer_ray *rays, size_t n, durer_hit *hits,
                                         int *results, const durer_stream_options *options);
DURER_API durer_status durer_occluded_stream(const durer_scene *scene, const durer_ray *rays, size_t n, int *results,
                                             const durer_stream_options *options);

/* ----------------------------------------------------------------- render */

/* Buffers the caller owns, row-major from the top-left pixel (of the
 * render options' region, when one is given); any may be NULL.  Misses:
 * colour = background, depth = +INFINITY, normal and position = 0,
 * object_id = DURER_INVALID_ID.  Hit buffers (depth, normal,
 * object_id, position) come from the ray through the pixel centre, whatever
 * the sampling; colour is the mean of the samples. */
typedef struct durer_framebuffer {
    int width, height;
    float *color;        /* 3 floats per pixel, linear RGB, not clamped */
    double *depth;       /* t of the centre ray */
    double *normal;      /* 3 per pixel, the hit's geometric normal */
    uint32_t *object_id; /* 1 per pixel */
    double *position;    /* 3 per pixel, world hit point */
} durer_framebuffer;

typedef struct durer_render_options {
    int samples;       /* n: an n x n grid of samples per pixel (default 1) */
    int jitter;        /* 0 regular grid at sub-cell centres, 1 stratified jitter */
    uint32_t seed;     /* jitter seed; each pixel draws from its own stream */
    int threads;       /* 0 = online cores (default); 1 = the calling thread only */
    int shadows;       /* 1 to cast shadow rays (default 0) */
    double tmin, tmax; /* ray range; NaN tmin (default) = the camera's own */
    /* A sub-rectangle of the fb->width x fb->height image, pbrt's
     * --pixelbounds: only the pixels x0 <= x < x1, y0 <= y < y1 are
     * rendered, and the buffers hold only them, row-major, x1 - x0 pixels a
     * row.  Each pixel is bit-identical to the same pixel of the whole
     * image (the jitter stream is the absolute pixel's).  All zero (the
     * default) is the whole image; otherwise 0 <= x0 < x1 <= width and
     * 0 <= y0 < y1 <= height, or INVALID_ARGUMENT. */
    struct {
        int x0, x1, y0, y1;
    } region;
    /* Called after each finished tile with the fraction of the pixels done
     * (1 after the last tile), serialised. */
    void (*progress)(void *user, double fraction);
    void *progress_user;
} durer_render_options;

/* Fill *options with the defaults. */
DURER_API void durer_render_options_default(durer_render_options *options);
/* Render the camera's view of a committed scene into fb (or only the
 * options' region of it).  The result is bit-identical for any thread
 * count and any region.  Thread-safe on a committed scene. */
DURER_API durer_status durer_render(const durer_scene *scene, const durer_camera *camera,
                                    const durer_render_options *options, durer_framebuffer *fb);
/* Shade one hit as render does (for tools): the colour seen along `ray`. */
DURER_API durer_status durer_shade(const durer_scene *scene, const durer_ray *ray, const durer_hit *hit, int shadows,
                                   durer_color *color);

/* ------------------------------------------------------------ scene files */

/* Load a scene file (the MIT 6.837 course format and durer's extensions,
 * docs/scene-format.md) into an empty, uncommitted scene; OBJ paths resolve
 * against the file's folder.  Errors read "file:line:col: message". The scene
 * is not committed, so options can still be set. */
DURER_API durer_status durer_scene_load(durer_scene *scene, const char *path);
/* The same from memory; `name` is used in messages and `base_dir` resolves
 * OBJ paths (NULL = current directory). */
DURER_API durer_status durer_scene_load_memory(durer_scene *scene, const char *text, size_t length, const char *name,
                                               const char *base_dir);
/* Load an OBJ file's v and f lines as a mesh into `group`. */
DURER_API durer_status durer_scene_load_obj(durer_scene *scene, uint32_t group, const char *path, uint32_t material,
                                            uint32_t *id);
/* The same from memory; `name` is used in messages. */
DURER_API durer_status durer_scene_load_obj_memory(durer_scene *scene, uint32_t group, const char *text, size_t length,
                                                   const char *name, uint32_t material, uint32_t *id);

/* ---------------------------------------------------------- introspection */

typedef enum durer_object_type {
    DURER_OBJECT_SPHERE = 0,
    DURER_OBJECT_PLANE = 1,
    DURER_OBJECT_BOX = 2,
    DURER_OBJECT_TRIANGLE = 3,
    DURER_OBJECT_POLYGON = 4,
    DURER_OBJECT_MESH = 5,
    DURER_OBJECT_CSG = 6
} durer_object_type;
#define DURER_OBJECT_TYPE_COUNT 7 /* types are 0 .. COUNT - 1 */
/* The lower-case name of an object type ("sphere", "plane", "box",
 * "triangle", "polygon", "mesh", "csg"); NULL for a value that is none. */
DURER_API const char *durer_object_type_name(durer_object_type type);

/* A read-only view of an object; pointers stay valid while the scene lives. */
typedef struct durer_object_info {
    durer_object_type type;
    uint32_t group; /* the group it was added to */
    uint32_t material;
    durer_box bounds; /* in its group's space; infinite for planes */
    union {
        struct {
            durer_vec3 center;
            double radius;
        } sphere;
        struct {
            durer_vec3 normal;
            double offset;
        } plane; /* unit normal */
        struct {
            durer_vec3 min, max;
        } box;
        struct {
            durer_vec3 v[3];
        } triangle;
        struct {
            const durer_vec3 *vertices;
            size_t count;
        } polygon;
        struct {
            const durer_vec3 *vertices; /* NULL when vertex_stride is not 3 */
            size_t vertex_count;
            const uint32_t *indices;
            size_t triangle_count;
            const double *vertex_data; /* vertex k at vertex_data[vertex_stride * k .. + 2] */
            size_t vertex_stride;      /* 3, or what durer_scene_add_mesh_shared was given */
            uint32_t mesh;             /* the object whose mesh it draws: its own id, or the first of a shared mesh */
            uint32_t users;            /* objects drawing that mesh, this one included (1 unless shared) */
            int caller_buffers;        /* 1: the caller's buffers (durer_scene_add_mesh_shared), not copies */
        } mesh;
        struct {
            durer_csg_op op;
            uint32_t children;
        } csg;
    } u;
} durer_object_info;

/* What a group holds, in order of addition. */
typedef enum durer_member_kind { DURER_MEMBER_OBJECT = 0, DURER_MEMBER_INSTANCE = 1 } durer_member_kind;
typedef struct durer_member {
    durer_member_kind kind;
    uint32_t id; /* object id or instance id */
} durer_member;

typedef struct durer_instance_info {
    uint32_t group; /* where it is placed */
    uint32_t child; /* the group it draws */
    double matrix[16];
} durer_instance_info;

typedef enum durer_material_kind { DURER_MATERIAL_PHONG = 0, DURER_MATERIAL_CHECKER = 1 } durer_material_kind;
typedef struct durer_material_info {
    durer_material_kind kind;
    durer_material phong; /* PHONG */
    double matrix[16];    /* CHECKER */
    uint32_t material_a, material_b;
} durer_material_info;

typedef enum durer_light_kind { DURER_LIGHT_DIRECTIONAL = 0, DURER_LIGHT_POINT = 1 } durer_light_kind;
typedef struct durer_light_info {
    durer_light_kind kind;
    durer_vec3 direction; /* directional */
    durer_vec3 position;  /* point */
    durer_color color;
    double constant, linear, quadratic;
} durer_light_info;

/* Counts of each id space. */
DURER_API size_t durer_scene_object_count(const durer_scene *scene);
DURER_API size_t durer_scene_group_count(const durer_scene *scene);
DURER_API size_t durer_scene_instance_count(const durer_scene *scene);
DURER_API size_t durer_scene_material_count(const durer_scene *scene);
DURER_API size_t durer_scene_light_count(const durer_scene *scene);
/* Read one entry; INVALID_ARGUMENT for an unknown id. */
DURER_API durer_status durer_scene_get_object(const durer_scene *scene, uint32_t id, durer_object_info *info);
DURER_API durer_status durer_scene_get_instance(const durer_scene *scene, uint32_t id, durer_instance_info *info);
DURER_API durer_status durer_scene_get_material(const durer_scene *scene, uint32_t id, durer_material_info *info);
DURER_API durer_status durer_scene_get_light(const durer_scene *scene, uint32_t id, durer_light_info *info);
/* Number of members of a group, and member k of it. */
DURER_API size_t durer_scene_group_size(const durer_scene *scene, uint32_t group);
DURER_API durer_status durer_scene_get_member(const durer_scene *scene, uint32_t group, size_t k, durer_member *member);
DURER_API durer_color durer_scene_get_background(const durer_scene *scene);
DURER_API durer_color durer_scene_get_ambient(const durer_scene *scene);
/* The structure built at commit (durer_accel, never AUTO) for a group's
 * members, and for a mesh's triangles (NONE for other objects); negative
 * status for an unknown id or a scene not committed. */
DURER_API int durer_scene_group_accel(const durer_scene *scene, uint32_t group);
DURER_API int durer_scene_object_accel(const durer_scene *scene, uint32_t object);
/* What DURER_TRANSFORM_WORLD_SPACE made at commit (zeros under the other
 * methods, or when the root draws no instance): the primitives copied into
 * world space, one per path from the root through instances (a mesh
 * instanced k times is k copies, each with its own vertices and
 * structure; a CSG object and an instance among a CSG object's children
 * one each besides their members), the triangles among them, the
 * instances of the root kept in object space (their subtree holds a shape
 * whose world form would over- or underflow, or a mesh under a mirror
 * inside a CSG object), and the bytes of it all, part of
 * durer_scene_memory.  INVALID_ARGUMENT for NULL, NOT_COMMITTED before commit. */
typedef struct durer_world_stats {
    size_t copies, triangles, kept_instances, bytes;
} durer_world_stats;
DURER_API durer_status durer_scene_world_stats(const durer_scene *scene, durer_world_stats *out);
/* What a structure holds: its kind, its own memory, and its shape. */
typedef struct durer_accel_stats {
    int kind;          /* the durer_accel built (NONE: no structure) */
    size_t bytes;      /* the structure's own memory, part of durer_scene_memory */
    size_t nodes;      /* BVH: nodes; else 0 */
    int cells[3];      /* grid: cells per axis (coarsened where items overlap many cells); else 0 */
    size_t references; /* grid: item references in all cells, at most 8 per item plus one per cell; else 0 */
} durer_accel_stats;
/* The stats of the structure over a group's members, or over a mesh's
 * triangles (kind NONE and zeros for other objects); INVALID_ARGUMENT for
 * an unknown id or NULL, NOT_COMMITTED before commit. */
DURER_API durer_status durer_scene_group_accel_stats(const durer_scene *scene, uint32_t group, durer_accel_stats *out);
DURER_API durer_status durer_scene_object_accel_stats(const durer_scene *scene, uint32_t object,
                                                      durer_accel_stats *out);

#ifdef __cplusplus
}
#endif
#endif /* DURER_H */
