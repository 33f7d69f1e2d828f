/* triangle_surface.h -- the surface point of a triangle hit and its bound
 * (dr_hit's p and perr, docs/accuracy.md "Error bounds"), inline: a mesh
 * computes it once for every hit a cast keeps, and the call cost as much
 * as the arithmetic. */
#ifndef DURER_TRIANGLE_SURFACE_H
#define DURER_TRIANGLE_SURFACE_H

#include "error_bound.h"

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
