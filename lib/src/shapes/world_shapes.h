/*
 * world_shapes.h -- the two shapes that only the lecture's Option 1
 * (DURER_TRANSFORM_WORLD_SPACE, world.c) makes: a sphere under an affine
 * map, as the world quadric M^-T Q M^-1 (quadric.c), and a box under one,
 * as the parallelepiped of its six planes (parallelepiped.c).  Neither is a
 * public object type: they stand in for a sphere or a box seen through
 * instances, and report that object's ids.
 */
#ifndef DURER_WORLD_SHAPES_H
#define DURER_WORLD_SHAPES_H

#include "ray.h"
#include "scene.h"
#include "shapes/shape.h"

/* The quadric (p - c)^T E (p - c) = level: the sphere |q - c0| = r under
 * p = M q, whose 4x4 form M^-T Q M^-1 is kept centred (c = M c0, where its
 * gradient vanishes) so that a ray far from the origin does not cancel the
 * constant term against the linear ones.  E and level are scaled by the same
 * power of two (exact) so that a radius far from 1 neither overflows nor
 * underflows E. */
typedef struct dr_quadric {
    durer_vec3 c;
    double e[6]; /* symmetric E: xx, xy, xz, yy, yz, zz */
    double level;
} dr_quadric;

/* The 3x3 part of the congruence M^-T Q M^-1 for a quadric of 3x3 part q
 * (symmetric, six entries as above): L^T q L with L the linear part of
 * inv = M^-1.  One place, so that a wrong congruence is one wrong line. */
void dr_quadric_congruence(const double m[16], const double inv[16], const double q[6], double out[6]);
/* The world quadric of sphere sp under M (inv = M^-1) and its bounds; 0
 * when it is not representable in double (E over- or underflows). */
int dr_quadric_make(dr_quadric *q, durer_box *bounds, const dr_sphere *sp, const double m[16], const double inv[16]);
/* The smallest root in tmin < t < tmax (an origin inside hits the far
 * side), with the gradient E (p - c) as the outward normal. */
int dr_quadric_intersect(const dr_quadric *q, const dr_ray *r, double tmin, double tmax, dr_hit *h);
/* A point near o + t d exactly on the stored quadric and its bound
 * (dr_hit.p, perr); perr +inf where E's rounding hides the surface. */
void dr_quadric_surface(const dr_quadric *q, const dr_ray *r, double t, durer_vec3 *p, durer_vec3 *perr);
/* CSG: the span between the roots along the whole line (leaf unset), each
 * boundary with its normal, surface point and t bound; 0 on a miss. */
int dr_quadric_span(const dr_quadric *q, const dr_ray *r, dr_span *span);

/* The box lo..hi under M: world point p has box coordinate k
 * row[k].(p - corner) in 0..extent[k], where corner = M lo and row[k] is
 * row k of the linear part of M^-1 (the face normals, A^-T e_k). */
typedef struct dr_parallelepiped {
    durer_vec3 corner;
    durer_vec3 row[3];
    double extent[3];
} dr_parallelepiped;
int dr_parallelepiped_make(dr_parallelepiped *p, durer_box *bounds, const dr_aabb *b, const double m[16],
                           const double inv[16]);
/* The slab test in the box's own frame, measured from the world corner:
 * the entry, or the exit when the origin is inside; normals +-row[k]. */
int dr_parallelepiped_intersect(const dr_parallelepiped *p, const dr_ray *r, double tmin, double tmax, dr_hit *h);
/* o + t d and its bound against the plane of the face whose normal n
 * (+-row[k], as intersect gave it) names. */
void dr_parallelepiped_surface(const dr_parallelepiped *p, const dr_ray *r, double t, durer_vec3 n, durer_vec3 *pt,
                               durer_vec3 *perr);
/* CSG: the span inside the slabs along the whole line, as dr_quadric_span. */
int dr_parallelepiped_span(const dr_parallelepiped *p, const dr_ray *r, dr_span *span);
#endif
