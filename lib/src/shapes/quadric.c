/* quadric.c -- a sphere under an affine map as the world quadric
 * M^-T Q M^-1 (the lecture's Option 1; the slide's M Q M^-1 is not a
 * congruence and gives another surface), with stable roots.
 *
 * Roots.  Along o + t d, with f = o - c, the quadric is
 *   a t^2 + 2 b t + k = 0,  a = d.E d,  b = f.E d,  k = f.E f - level.
 * The textbook discriminant b^2 - a k cancels when the ray passes far from
 * the centre compared with the quadric's size.  As for the sphere (Ray
 * Tracing Gems ch. 7) it is taken instead at g = f - (b/a) d, the point of
 * the line where the form is least: b^2 - a k = a (level - g.E g), and
 * level - g.E g does not cancel (g is about the quadric's size).  Then the
 * larger-magnitude root first, q = -(b + sign(b) sqrt(a (level - g.E g))),
 * t = q / a and t = k / q, so that neither root subtracts nearly equal
 * numbers.  Error: g carries the rounding of f - (b/a) d, about eps |f| in
 * absolute terms (as the sphere's perpendicular), so a hit's t is good to
 * about eps |f| / |d| plus a few ulps of t; E itself is the congruence
 * rounded, a relative eps times the condition number squared of M in the
 * worst direction, which moves the surface by about that relative amount. */
#include "bounds.h"
#include "matrix.h"
#include "shapes/world_shapes.h"
#include "vec.h"

#include <math.h>

static durer_vec3 form_apply(const double e[6], durer_vec3 v)
{
    return dr_v3(e[0] * v.x + e[1] * v.y + e[2] * v.z, e[1] * v.x + e[3] * v.y + e[4] * v.z,
                 e[2] * v.x + e[4] * v.y + e[5] * v.z);
}

void dr_quadric_congruence(const double m[16], const double inv[16], const double q[6], double out[6])
{
    const double full[9] = {q[0], q[1], q[2], q[1], q[3], q[4], q[2], q[4], q[5]};
    double ql[9], r[9];
    int i, j, k;
    (void)m;
    for (i = 0; i < 3; i++) /* ql = q L */
        for (j = 0; j < 3; j++) {
            ql[3 * i + j] = 0;
            for (k = 0; k < 3; k++) ql[3 * i + j] += full[3 * i + k] * inv[4 * k + j];
        }
    for (i = 0; i < 3; i++) /* r = L^T ql */
        for (j = 0; j < 3; j++) {
            r[3 * i + j] = 0;
            for (k = 0; k < 3; k++) r[3 * i + j] += inv[4 * k + i] * ql[3 * k + j];
        }
    out[0] = r[0];
    out[1] = r[1];
    out[2] = r[2];
    out[3] = r[4];
    out[4] = r[5];
    out[5] = r[8];
}

int dr_quadric_make(dr_quadric *q, durer_box *bounds, const dr_sphere *sp, const double m[16], const double inv[16])
{
    double s, unit[6];
    int e, i;
    /* |L (p - c)| = r as |L (p - c)|^2 2^-2e = (r 2^-e)^2: the level near 1 */
    frexp(sp->r, &e);
    s = ldexp(1.0, -2 * e);
    unit[0] = unit[3] = unit[5] = s;
    unit[1] = unit[2] = unit[4] = 0;
    dr_quadric_congruence(m, inv, unit, q->e);
    q->level = ldexp(sp->r, -e) * ldexp(sp->r, -e);
    q->c = dr_mat_point(m, sp->c);
    for (i = 0; i < 6; i++)
        if (!isfinite(q->e[i])) return 0;
    if (!(q->e[0] > 0 && q->e[3] > 0 && q->e[5] > 0 && dr_finite3(q->c))) return 0;
    /* The ellipsoid's extent along world axis i is r |row i of A|; widened
     * by a relative 1e-12 and an ulp so that the bounds stay conservative. */
    {
        double lo[3], hi[3];
        for (i = 0; i < 3; i++) {
            const double *row = m + 4 * i;
            double half = sp->r * sqrt(row[0] * row[0] + row[1] * row[1] + row[2] * row[2]);
            double c = dr_axis(q->c, i), pad = 1e-12 * (fabs(c) + half);
            lo[i] = nextafter(c - half - pad, -INFINITY);
            hi[i] = nextafter(c + half + pad, INFINITY);
            if (!isfinite(lo[i]) || !isfinite(hi[i])) return 0;
        }
        bounds->min = dr_v3(lo[0], lo[1], lo[2]);
        bounds->max = dr_v3(hi[0], hi[1], hi[2]);
    }
    return 1;
}

int dr_quadric_intersect(const dr_quadric *q, const dr_ray *r, double tmin, double tmax, dr_hit *h)
{
    int e;
    durer_vec3 d = dr_unit_pow2(r->d, &e); /* t along r->d is t' 2^-e: a and b cannot overflow */
    durer_vec3 f = dr_sub(r->o, q->c), ed = form_apply(q->e, d), g;
    double a = dr_dot(d, ed), b = dr_dot(f, ed), delta, root, k, x, y, t, half;
    int far_root;
    if (!(a > 0)) return 0;
    g = dr_sub(f, dr_scale(d, b / a));
    delta = q->level - dr_dot(g, form_apply(q->e, g));
    if (!(delta >= 0)) return 0; /* a NaN is a miss */
    root = -(b + copysign(sqrt(a * delta), b));
    k = dr_dot(f, form_apply(q->e, f)) - q->level;
    if (root == 0) x = y = 0; /* b = 0 and delta = 0: the origin touches it */
    else {
        x = k / root;
        y = root / a;
        if (x > y) {
            double tmp = x;
            x = y;
            y = tmp;
        }
    }
    x = ldexp(x, -e);
    y = ldexp(y, -e);
    far_root = !(x > tmin && x < tmax);
    t = far_root ? y : x;
    if (!(t > tmin && t < tmax)) return 0;
    /* p - c = g + (t' - t_mid) d with t' - t_mid = -+sqrt(delta / a): the
     * half chord, which does not cancel as f + t' d would far away */
    half = sqrt(delta / a);
    h->t = t;
    h->n = form_apply(q->e, dr_add(g, dr_scale(d, far_root ? half : -half)));
    h->u = h->v = 0;
    h->prim = 0;
    return 1;
}
