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

/* The slack of a ray's box tests: DR_SLAB_SLACK of the largest
 * |coordinate| of its origin and of the boxes (`magnitude`), and DBL_MIN. */
static inline double dr_slab_slack(const double o[3], double magnitude)
{
    double ax = fabs(o[0]), ay = fabs(o[1]), az = fabs(o[2]), om = ax > ay ? ax : ay;
    om = om > az ? om : az;
    return DR_SLAB_SLACK * (om + magnitude) + DBL_MIN;
}

/* One axis of the set-up: the origin for its near and far planes, and its
 * 1/d, or NaN where it has too few bits (a subnormal 1/d, or an infinite
 * one of a d that is not 0); returns 1 when the near plane is the max. */
static inline size_t dr_slab_axis(double o, double inv, double d, double slack, double *on, double *of, double *q)
{
    double toward_far = copysign(slack, inv), a = fabs(inv); /* normal and finite, or the inf of a d that is 0 */
    /* An origin moved past DBL_MAX is infinite: that slab end is then
     * infinite (or NaN), no constraint, which is conservative. */
    *on = o + toward_far;
    *of = o - toward_far;
    *q = (a >= DBL_MIN && a <= DBL_MAX) || d == 0 ? inv : NAN;
    return signbit(inv) != 0;
}

/* `magnitude`: the largest |coordinate| of the boxes this ray will meet. */
void dr_slab_ray_setup_once(dr_slab_ray *sr, const dr_ray *r, double magnitude); /* -Os: the one copy (outline.h) */
#if DR_OUTLINED
#define dr_slab_ray_setup dr_slab_ray_setup_once
#else
static inline void dr_slab_ray_setup(dr_slab_ray *sr, const dr_ray *r, double magnitude)
{
    const double o[3] = {r->o.x, r->o.y, r->o.z}, inv[3] = {r->inv_d.x, r->inv_d.y, r->inv_d.z},
                 d[3] = {r->d.x, r->d.y, r->d.z};
    double slack = dr_slab_slack(o, magnitude);
    size_t k;
    for (k = 0; k < 3; k++) {
        size_t neg = dr_slab_axis(o[k], inv[k], d[k], slack, &sr->on[k], &sr->of[k], &sr->inv[k]);
        sr->near[k] = k + 3 * neg;
        sr->far[k] = k + 3 - 3 * neg;
    }
}
#endif

/* One axis of the range: [*tmin, *tmax] narrowed to the slab between the
 * near plane bn and the far plane bf; 0 when that leaves it empty. */
static inline int dr_slab_clip(double bn, double bf, double on, double of, double q, double *tmin, double *tmax)
{
    double a = (bn - on) * q - DR_SLAB_TINY, c = (bf - of) * q + DR_SLAB_TINY;
    *tmin = a > *tmin ? a : *tmin;
    *tmax = c < *tmax ? c : *tmax;
    return *tmin <= *tmax;
}

/* The range [*t0, *t1] (widened) of the box within [tmin, tmax], closed;
 * 0 when the ray surely misses it there.  A NaN slab value never wins a
 * comparison (no constraint); a miss returns at its first axis. */
static inline int dr_slab_range(const dr_slab_ray *sr, const durer_box *box, double tmin, double tmax, double *t0,
                                double *t1)
{
    const double *b = (const double *)(const void *)box;
    size_t k;
    for (k = 0; k < 3; k++)
        if (!dr_slab_clip(b[sr->near[k]], b[sr->far[k]], sr->on[k], sr->of[k], sr->inv[k], &tmin, &tmax)) return 0;
    *t0 = tmin;
    *t1 = tmax;
    return 1;
}

static inline int dr_slab_meets(const dr_slab_ray *sr, const durer_box *box, double tmin, double tmax)
{
    double t0, t1;
    return dr_slab_range(sr, box, tmin, tmax, &t0, &t1);
}

/* One axis of one box: dr_slab_axis, then dr_slab_clip. */
static inline int dr_slab_box_axis(double o, double inv, double d, double lo, double hi, double slack, double *tmin,
                                   double *tmax)
{
    double on, of, q;
    size_t neg = dr_slab_axis(o, inv, d, slack, &on, &of, &q);
    return dr_slab_clip(neg ? hi : lo, neg ? lo : hi, on, of, q, tmin, tmax);
}

/* One box, once; `magnitude` as for dr_slab_ray_setup (at least the box's
 * own largest |coordinate|, dr_box_magnitude).  At -O2 each axis is set up
 * as it is met (the same operations as dr_slab_ray_setup and
 * dr_slab_range, so the same answer), and a miss returns before the other
 * axes are set up: a mesh's bounds test before its walk. */
static inline int dr_box_range(const dr_ray *r, const durer_box *b, double magnitude, double tmin, double tmax,
                               double *t0, double *t1)
{
#if DR_OUTLINED
    dr_slab_ray sr;
    if (b->min.x > b->max.x || b->min.y > b->max.y || b->min.z > b->max.z) return 0;
    dr_slab_ray_setup(&sr, r, magnitude);
    return dr_slab_range(&sr, b, tmin, tmax, t0, t1);
#else
    const double o[3] = {r->o.x, r->o.y, r->o.z};
    double slack;
    if (b->min.x > b->max.x || b->min.y > b->max.y || b->min.z > b->max.z) return 0;
    slack = dr_slab_slack(o, magnitude);
    /* written out per axis, so that nothing goes through arrays */
    if (!dr_slab_box_axis(o[0], r->inv_d.x, r->d.x, b->min.x, b->max.x, slack, &tmin, &tmax) ||
        !dr_slab_box_axis(o[1], r->inv_d.y, r->d.y, b->min.y, b->max.y, slack, &tmin, &tmax) ||
        !dr_slab_box_axis(o[2], r->inv_d.z, r->d.z, b->min.z, b->max.z, slack, &tmin, &tmax))
        return 0;
    *t0 = tmin;
    *t1 = tmax;
    return 1;
#endif
}

static inline int dr_box_meets(const dr_ray *r, const durer_box *b, double magnitude, double tmin, double tmax)
{
    double t0, t1;
    return dr_box_range(r, b, magnitude, tmin, tmax, &t0, &t1);
}

#endif
