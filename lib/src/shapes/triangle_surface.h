/* triangle_surface.h -- the surface point of a triangle hit and its bound
 * (dr_hit's p and perr, docs/accuracy.md "Error bounds"), inline: a mesh
 * computes it once for every hit a cast keeps, and the call cost as much
 * as the arithmetic. */
#ifndef DURER_TRIANGLE_SURFACE_H
#define DURER_TRIANGLE_SURFACE_H

#include "error_bound.h"
#include "vec.h"

/* The common case of dr_triangle_normal (triangle.c), inline for a mesh's
 * hit: edges below 2^500 (their magnitudes' sum is, and a rounded sum of
 * magnitudes never falls below its terms) and the angle at v0 not so
 * small that (v1-v0)x(v2-v0) lost its bits.  1 with that normal in *n,
 * the very value dr_triangle_normal returns; 0 where it needs more. */
static inline int dr_triangle_normal_plain(durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, durer_vec3 *n)
{
    durer_vec3 e1 = dr_sub(v1, v0), e2 = dr_sub(v2, v0);
    double m = fabs(e1.x) + fabs(e1.y) + fabs(e1.z) + fabs(e2.x) + fabs(e2.y) + fabs(e2.z);
    if (!(m < 0x1p500)) return 0;
    *n = dr_cross(e1, e2);
    return dr_dot(*n, *n) > 0x1p-40 * dr_dot(e1, e1) * dr_dot(e2, e2); /* sin of the angle at v0 > 2^-20 */
}

/* P* = (1-u-v) v0 + u v1 + v v2 in exact arithmetic lies on the plane of
 * the triangle (the weights sum to 1 exactly).  b0 = (1-u)-v is within
 * gamma(2) (1 + |u| + |v|) of 1-u-v, and the sum of three products within
 * gamma(3) of the sum of their magnitudes.  v0, v1, v2 point at x, y, z. */
static inline void dr_triangle_surface_at(const double *v0, const double *v1, const double *v2, double u, double v,
                                          durer_vec3 *p, durer_vec3 *perr)
{
    /* per axis c0 |v0| + c1 |v1| + c2 |v2|, widened as dr_bound_up does */
    const double g = dr_gamma(3) * (1 + 0x1p-50), tiny = 0x1p-1074;
    double b0 = (1 - u) - v, eb = dr_gamma(2) * (1 + fabs(u) + fabs(v)) * (1 + dr_gamma(1)) * (1 + 0x1p-50);
    double c0 = g * fabs(b0) + eb, c1 = g * fabs(u), c2 = g * fabs(v);
    p->x = b0 * v0[0] + u * v1[0] + v * v2[0];
    p->y = b0 * v0[1] + u * v1[1] + v * v2[1];
    p->z = b0 * v0[2] + u * v1[2] + v * v2[2];
    perr->x = c0 * fabs(v0[0]) + c1 * fabs(v1[0]) + c2 * fabs(v2[0]) + tiny;
    perr->y = c0 * fabs(v0[1]) + c1 * fabs(v1[1]) + c2 * fabs(v2[1]) + tiny;
    perr->z = c0 * fabs(v0[2]) + c1 * fabs(v1[2]) + c2 * fabs(v2[2]) + tiny;
}
#endif
