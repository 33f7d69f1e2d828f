/*
 * shape.h -- the interface every primitive under shapes/ implements, CSG spans,
 * and the triangle kernel triangles and meshes share.
 */
#ifndef DURER_SHAPE_H
#define DURER_SHAPE_H

#include "ray.h"
#include "scene.h"
#include "shapes/shape_list.h"

/* CSG spans: where a line is inside a solid, from `in` to `out`.  Each
 * boundary keeps its t, the outward normal of the solid there (in the ray's
 * space, any length) and the leaf object it lies on. in.t may be -inf and
 * out.t +inf (planes, origins inside). */
typedef struct dr_boundary {
    double t;
    durer_vec3 n;
    uint32_t leaf;
    durer_vec3 p, perr; /* the surface point and its bound, as dr_hit's */
    double terr;        /* a bound on |t - the exact crossing's t| (+inf: unknown); CSG refuses t within it of tmin */
} dr_boundary;
typedef struct dr_span {
    dr_boundary in, out;
} dr_span;
#define DR_SPAN_LOCAL 16
typedef struct dr_span_list {
    dr_span *v; /* = local until it outgrows it, then heap */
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
    /* Fill info->u, the public view of the object's own data. */
    void (*describe)(const dr_object *o, durer_object_info *info);
    /* h->p and h->perr for a hit this object reported along r (t, n, u, v,
     * prim as intersect left them), computed once for the hit a cast keeps:
     * at publish, or before an instance maps the hit out (cast.c). */
    void (*surface)(const durer_scene *s, const dr_object *o, const dr_ray *r, dr_hit *h);
} dr_shape_ops;

#define DR_SHAPE_EXTERN(TYPE, name, public_name, built) extern const dr_shape_ops dr_##name##_ops;
DR_SHAPES(DR_SHAPE_EXTERN)
#undef DR_SHAPE_EXTERN
/* The ops of a type, NULL for one not built or out of range: inline, since
 * every cast asks (once per object met, and once for the hit it keeps). */
typedef struct dr_shape_row {
    const dr_shape_ops *ops;
    const char *name;
} dr_shape_row;
extern const dr_shape_row dr_shapes[DURER_OBJECT_TYPE_COUNT]; /* shapes.c */
static inline const dr_shape_ops *dr_shape_ops_of(int type)
{
    return type >= 0 && type < DURER_OBJECT_TYPE_COUNT ? dr_shapes[type].ops : NULL;
}
/* A solid's spans in its ops table: NULL in a build without CSG, their one
 * user, so that the compiler drops them (lib/features.mk). */
#define DR_SPANS(spans) (DURER_FEATURE_CSG ? (spans) : NULL)

/* Constructors: validate, fill o->u and o->bounds, or set an error. */
durer_status dr_sphere_make(durer_scene *s, dr_object *o, durer_vec3 center, double radius);
durer_status dr_plane_make(durer_scene *s, dr_object *o, durer_vec3 normal, double offset);
/* A kernel on a bundle's rays of mask `rays`, each ray's answer its
 * intersect op's to the bit (ray i's hit in h[i], the rays that hit in
 * *hits): sphere.c's and plane.c's, under the render feature; 0 when it
 * leaves them to the op ray by ray. */
typedef int (*dr_bundle_kernel)(const durer_scene *s, const dr_object *o, uint64_t rays, const dr_ray *r,
                                const double *tmin, const double *tmax, dr_hit *h, uint64_t *hits);
int dr_sphere_bundle(const durer_scene *s, const dr_object *o, uint64_t rays, const dr_ray *r, const double *tmin,
                     const double *tmax, dr_hit *h, uint64_t *hits);
int dr_plane_bundle(const durer_scene *s, const dr_object *o, uint64_t rays, const dr_ray *r, const double *tmin,
                    const double *tmax, dr_hit *h, uint64_t *hits);
durer_status dr_box_make(durer_scene *s, dr_object *o, durer_vec3 lo, durer_vec3 hi);
durer_status dr_triangle_make(durer_scene *s, dr_object *o, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2);
durer_status dr_polygon_make(durer_scene *s, dr_object *o, const durer_vec3 *v, size_t n);
/* A mesh of nv vertices `stride` doubles apart and nt triangles: copied
 * (to stride 3), or borrowed (the caller's arrays, never freed). */
durer_status dr_mesh_make(durer_scene *s, dr_object *o, const double *v, size_t stride, size_t nv, const uint32_t *idx,
                          size_t nt, int borrow);
/* o draws the mesh of object `mesh` (its owner's payload), counted there. */
durer_status dr_mesh_share(durer_scene *s, dr_object *o, uint32_t mesh);
/* Every index below nv, or an error naming the first that is not. */
durer_status dr_mesh_check_indices(durer_scene *s, const uint32_t *idx, size_t nt, size_t nv);

/* CSG objects (csg.c): validate and make; at commit, once the children
 * group is finished (and every mesh knows whether it is closed), check that
 * every child is a solid and set the bounds the operation implies. */
durer_status dr_csg_make(durer_scene *s, dr_object *o, int op, uint32_t children);
durer_status dr_csg_finish(durer_scene *s, dr_object *o);
/* Check that members first.. of a CSG children group are solids, through
 * instances (meshes are judged at commit); the parser calls it after each
 * child it reads, so that the error has a line. */
durer_status dr_csg_check_children(durer_scene *s, uint32_t children, size_t first);
/* The CSG of the members of g by op, for a CSG object's children group or
 * a world-space copy's (world.c): the canonical spans of the line within
 * the window [t0, t1], and the first boundary in (tmin, tmax) surely
 * beyond tmin as the hit (t, n, prim = the leaf, p, perr, its material). */
int dr_csg_group_spans(const durer_scene *s, int op, const dr_group *g, const dr_ray *r, double t0, double t1,
                       dr_span_list *out);
int dr_csg_group_hit(const durer_scene *s, int op, const dr_group *g, const dr_ray *r, double tmin, double tmax,
                     dr_hit *h);
/* The bounds op implies from g's members' (g->bounds set): the union's,
 * the overlap, or the first member's. */
durer_box dr_csg_bounds(int op, const dr_group *g);

/* Triangle kernel shared by triangles and meshes, per scene method. */
int dr_triangle_hit(const dr_methods *m, const dr_ray *r, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double tmin,
                    double tmax, double *t, double *u, double *v);
/* The surface points of hits and their bounds (dr_hit's p and perr,
 * docs/accuracy.md "Error bounds"): the point of the barycentrics of
 * v1, v2, and the foot on the plane n.P = d of the point o + t d. */
void dr_triangle_surface(durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double u, double v, durer_vec3 *p,
                         durer_vec3 *perr);
void dr_plane_surface(durer_vec3 n, double d, const dr_ray *r, double t, durer_vec3 *p, durer_vec3 *perr);
/* dr_triangle_surface on vertices read as x, y, z doubles (a mesh's):
 * shapes/triangle_surface.h, inline (it runs once per kept mesh hit). */
/* Whether t = (d - n.o) / n.d on the plane n.P = d is surely beyond tmin:
 * the numerator within gamma(4) (|d| + |n|.|o|) plus |n|.oerr (the origin's
 * own error, dr_ray), the denominator within
 * gamma(3) |n|.|d|; a plane too edge-on to tell n.d's sign is uncertain.
 * Planes and polygons refuse a t it does not pass. */
int dr_plane_surely_beyond(durer_vec3 n, double d, const dr_ray *r, double t, double tmin);
/* That bound on |t - t*| itself (+inf when edge-on), and the triangle's
 * (triangle.c: against its plane, for methods without a bound of their own). */
double dr_plane_t_error(durer_vec3 n, double d, const dr_ray *r, double t);
double dr_triangle_t_error(const dr_ray *r, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double t);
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
#endif
