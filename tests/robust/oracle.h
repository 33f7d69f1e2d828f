/* oracle.h -- exact answers for the accuracy lab.
 *
 * The oracle (oracle.cpp, the lab's only C++ and its only use of CGAL) takes
 * the doubles a test hands to durer as exact rationals and answers from
 * them: hit or miss by CGAL's exact predicates, t as an exact rational (a
 * 400-bit square root for spheres) rounded once to the nearest double with
 * MPFR.  Rays are the exact line origin + t*direction with tmin < t <= tmax;
 * the direction is never rounded into a second point.
 *
 * The interface is C so that the sweeps are C99 like the library. */
#ifndef ROBUST_ORACLE_H
#define ROBUST_ORACLE_H

#include "durer.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct or_answer {
    int hit;           /* the exact ray meets the closed primitive with tmin < t <= tmax */
    int boundary;      /* the exact hit is on an edge, vertex, silhouette or tmin, or the
                          ray lies in the primitive's plane: either answer is acceptable */
    double t;          /* exact t, correctly rounded (hit only) */
    durer_vec3 normal; /* exact unit normal with durer's orientation, rounded (hit only) */
    int axes;          /* boxes: bit k set if the slab on axis k gives t (ties set several) */
    int leaf;          /* CSG of two boxes: which box's face is hit, 0 or 1 */
} or_answer;

/* Set MPFR's exponent range to IEEE double's; call once before anything else. */
void or_init(void);

or_answer or_sphere(const durer_ray *ray, durer_vec3 center, double radius);
/* The triangle v[0] v[1] v[2]; normal (v1-v0)x(v2-v0).  Collinear vertices
 * give hit 0 with boundary 1 (nothing to judge). */
or_answer or_triangle(const durer_ray *ray, const durer_vec3 v[3]);
/* The closed box [lo, hi]: the entry t, or the exit t when the origin is
 * inside or on it (durer's closed-box rule, docs/accuracy.md). */
or_answer or_box(const durer_ray *ray, durer_vec3 lo, durer_vec3 hi);
/* A planar simple polygon (the oracle refuses, returning hit = -1, if its
 * vertices are not exactly coplanar); Newell's normal. */
or_answer or_polygon(const durer_ray *ray, const durer_vec3 *v, size_t n);

/* Primitives placed by an affine matrix m (durer's row-major double[16],
 * object -> world): the exact image of the primitive under m. */
or_answer or_sphere_affine(const durer_ray *ray, const double m[16], durer_vec3 center, double radius);
or_answer or_triangle_affine(const durer_ray *ray, const double m[16], const durer_vec3 v[3]);
/* The box [lo, hi] under m: a parallelepiped, durer's closed-box rule. */
or_answer or_box_affine(const durer_ray *ray, const double m[16], durer_vec3 lo, durer_vec3 hi);

/* CSG of two boxes a (leaf 0) and b (leaf 1), op a durer_csg_op, as
 * regularised sets of the open boxes: the first boundary after tmin. */
or_answer or_box_pair_csg(const durer_ray *ray, int op, const durer_box *a, const durer_box *b);

/* The spawn families' shapes (F13-F15): one primitive in object space,
 * placed in the world by the affine map m when `placed` (the exact image, as
 * or_sphere_affine).  Normals are durer's: outward for solids, the plane's
 * own, (v1-v0)x(v2-v0) for triangles, Newell's for polygons, mapped by the
 * exact inverse transpose. */
typedef enum or_kind { OR_SPHERE, OR_TRIANGLE, OR_BOX, OR_PLANE, OR_POLYGON, OR_CSG_BOXES } or_kind;
#define OR_MAX_VERTICES 16
typedef struct or_shape {
    or_kind kind;
    int placed;
    double m[16];
    /* sphere: v[0] centre; triangle: v[0..2]; box: v[0] min, v[1] max; plane:
     * v[0] its unit normal; polygon: v[0..n-1]; CSG of boxes a = v[0], v[1]
     * and b = v[2], v[3] (min, max) */
    durer_vec3 v[OR_MAX_VERTICES];
    size_t n;  /* polygon vertices */
    double r;  /* sphere radius; plane offset (n.p = offset) */
    int op;    /* CSG: a durer_csg_op */
} or_shape;

or_answer or_shape_cast(const durer_ray *ray, const or_shape *s);
/* Where the exact point p is: -1 inside the solid (planar shapes: behind
 * the normal), 0 on its surface (plane), +1 outside (in front). */
int or_shape_side(const or_shape *s, durer_vec3 p);
/* 1 if the exact ray hits s: then *error is exact hit point - point per
 * axis, rounded away from zero (spheres: from the 400-bit root), so that
 * |error| <= b proves the exact |difference| <= b.  0 if it misses. */
int or_shape_point_error(const durer_ray *ray, const or_shape *s, durer_vec3 point, durer_vec3 *error);
/* m x - minus, computed exactly and rounded once (to aim at the image of an
 * object point from a world origin). */
durer_vec3 or_affine_point(const double m[16], durer_vec3 x, durer_vec3 minus);

#ifdef __cplusplus
}
#endif
#endif
