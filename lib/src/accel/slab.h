/*
 * slab.h -- the conservative ray/box test in double precision, used where
 * a box is tested once rather than by a BVH: members of a small group
 * (none.c), a mesh's or a grid's bounds, CSG children.
 *
 * A box is culled only when the ray surely misses it, allowing for the
 * kernels' error as well as its own.  A kernel's t is not exact: its hit
 * point can lie off the object by a few ulps of the coordinates involved
 * (the watertight triangle's t is good to a few ulps of |vertex - origin|,
 * not of t).  A box test tight to the box would then cull a hit the kernel
 * reports, so that casting again with tmax = t misses what tmax = inf hit,
 * and brute force loses a hit the BVH (whose float boxes are looser) finds.
 * So each box is met as if larger by s = DR_SLAB_SLACK (|origin| +
 * |coordinates|) + DBL_MIN: the ray keeps its origin moved by s toward the
 * far side for near planes and toward the near side for far planes.
 *
 * The same s covers the slab arithmetic.  The near value on an axis is
 * (b - o - s)(1 + e) / d with |e| <= gamma(3) (a subtraction, 1/d and a
 * product), which is at most (b - o) / d whenever s >= gamma(3) (|b - o| +
 * s), as s is by a factor of 2^22; likewise the far value is at least its
 * exact value.  Only an underflowing product has a larger (absolute) error:
 * each value moves out by DR_SLAB_TINY, a few subnormal ulps.  A subnormal
 * 1/d (|d| past 2^1022) has too few bits for any of this: its slab is no
 * constraint.  Nor is an infinite 1/d of a d that is not 0 (|d| below
 * 2^-1024): it would read as a ray that never moves along that axis, but up
 * to t = DBL_MAX it moves by up to one unit, far more than s.
 */
#ifndef DURER_ACCEL_SLAB_H
#define DURER_ACCEL_SLAB_H

#include "outline.h"
#include "ray.h"

#include <math.h>
#include <float.h>

/* The kernels' error, relative to the largest coordinate involved: 2^23
 * double ulps, far more than any kernel's bound, and a box grown by 1e-9
 * of the scene's size culls as well as the box itself. */
#define DR_SLAB_SLACK 0x1p-30
#define DR_SLAB_TINY 0x1p-1070

/* The ray part, set up once for loops over many boxes.  Near and far
 * planes are chosen by the sign of 1/d; NaN slabs (an origin on a plane of
 * a zero component) are no constraint. */
typedef struct dr_slab_ray {
    double on[3], of[3], inv[3]; /* the origin for near planes, for far planes; 1/d */
    size_t near[3], far[3];      /* index of each axis's near and far plane in a durer_box's six doubles */
} dr_slab_ray;

/* durer_box is read as six doubles: min x y z, max x y z. */
typedef char dr_box_is_six_doubles[sizeof(durer_box) == 6 * sizeof(double) ? 1 : -1];

/* `magnitude`: the largest |coordinate| of the boxes this ray will meet. */
void dr_slab_ray_setup_once(dr_slab_ray *sr, const dr_ray *r, double magnitude); /* -Os: the one copy (outline.h) */
#if DR_OUTLINED
#define dr_slab_ray_setup dr_slab_ray_setup_once
#else
static inline void dr_slab_ray_setup(dr_slab_ray *sr, const dr_ray *r, double magnitude)
{
    const double o[3] = {r->o.x, r->o.y, r->o.z}, inv[3] = {r->inv_d.x, r->inv_d.y, r->inv_d.z},
                 d[3] = {r->d.x, r->d.y, r->d.z};
    double ax = fabs(o[0]), ay = fabs(o[1]), az = fabs(o[2]), om = ax > ay ? ax : ay, slack;
    size_t k;
    om = om > az ? om : az;
    slack = DR_SLAB_SLACK * (om + magnitude) + DBL_MIN;
    for (k = 0; k < 3; k++) {
        size_t neg = signbit(inv[k]) != 0;
        double toward_far = copysign(slack, inv[k]);
        sr->near[k] = k + 3 * neg;
        sr->far[k] = k + 3 - 3 * neg;
        /* An origin moved past DBL_MAX is infinite: that slab end is then
         * infinite (or NaN), no constraint, which is conservative. */
        sr->on[k] = o[k] + toward_far;
        sr->of[k] = o[k] - toward_far;
        double a = fabs(inv[k]); /* normal and finite, or the inf of a d that is 0 */
        sr->inv[k] = (a >= DBL_MIN && a <= DBL_MAX) || d[k] == 0 ? inv[k] : NAN;
    }
}
#endif

/* The range [*t0, *t1] (widened) of the box within [tmin, tmax], closed;
 * 0 when the ray surely misses it there.  A NaN slab value never wins a
 * comparison (no constraint); a miss returns at its first axis. */
static inline int dr_slab_range(const dr_slab_ray *sr, const durer_box *box, double tmin, double tmax, double *t0,
                                double *t1)
{
    const double *b = (const double *)(const void *)box;
    size_t k;
    for (k = 0; k < 3; k++) {
        double a = (b[sr->near[k]] - sr->on[k]) * sr->inv[k] - DR_SLAB_TINY;
        double c = (b[sr->far[k]] - sr->of[k]) * sr->inv[k] + DR_SLAB_TINY;
        tmin = a > tmin ? a : tmin;
        tmax = c < tmax ? c : tmax;
        if (!(tmin <= tmax)) return 0;
    }
    *t0 = tmin;
    *t1 = tmax;
    return 1;
}

static inline int dr_slab_meets(const dr_slab_ray *sr, const durer_box *box, double tmin, double tmax)
{
    double t0, t1;
    return dr_slab_range(sr, box, tmin, tmax, &t0, &t1);
}

/* One box, once; `magnitude` as for dr_slab_ray_setup (at least the box's
 * own largest |coordinate|, dr_box_magnitude). */
static inline int dr_box_range(const dr_ray *r, const durer_box *b, double magnitude, double tmin, double tmax,
                               double *t0, double *t1)
{
    dr_slab_ray sr;
    if (b->min.x > b->max.x || b->min.y > b->max.y || b->min.z > b->max.z) return 0;
    dr_slab_ray_setup(&sr, r, magnitude);
    return dr_slab_range(&sr, b, tmin, tmax, t0, t1);
}

static inline int dr_box_meets(const dr_ray *r, const durer_box *b, double magnitude, double tmin, double tmax)
{
    double t0, t1;
    return dr_box_range(r, b, magnitude, tmin, tmax, &t0, &t1);
}

#endif
