/* error_bound.h -- forward error bounds of floating-point expressions
 * (Higham's gamma(n), as pbrt-v4's float.h uses them), for the hits'
 * point_error and the kernels' refusal of an uncertain t
 * (docs/accuracy.md, "Error bounds"). */
#ifndef DURER_ERROR_BOUND_H
#define DURER_ERROR_BOUND_H

#include "vec.h"

#include <float.h>

/* The unit roundoff u = 2^-53 of double (2^-24 of float below). */
#define DR_ROUNDOFF (DBL_EPSILON * 0.5)
#define DR_ROUNDOFF_F (FLT_EPSILON * 0.5f)

/* gamma(n) = n u / (1 - n u): n roundings of one value, each by a factor
 * (1 + d) with |d| <= u, stay within a factor 1 +- gamma(n) of it. */
static inline double dr_gamma(int n) { return (n * DR_ROUNDOFF) / (1 - n * DR_ROUNDOFF); }
static inline float dr_gamma_f(int n) { return ((float)n * DR_ROUNDOFF_F) / (1 - (float)n * DR_ROUNDOFF_F); }

/* The largest of three values that are not NaN (no libm call: the hot
 * loops' bounds). */
static inline double dr_max3(double a, double b, double c)
{
    double m = a > b ? a : b;
    return m > c ? m : c;
}
static inline float dr_max3f(float a, float b, float c)
{
    float m = a > b ? a : b;
    return m > c ? m : c;
}

static inline double dr_min3(double a, double b, double c)
{
    double m = a < b ? a : b;
    return m < c ? m : c;
}
static inline float dr_min3f(float a, float b, float c)
{
    float m = a < b ? a : b;
    return m < c ? m : c;
}

static inline durer_vec3 dr_abs3(durer_vec3 a) { return dr_v3(fabs(a.x), fabs(a.y), fabs(a.z)); }

/* A bound computed in floating point is itself rounded (down, possibly):
 * widening it by a relative 2^-50 and one smallest subnormal covers the
 * few roundings of a bound's own expression (each at most u relative). */
static inline double dr_bound_up(double b) { return b * (1 + 0x1p-50) + 0x1p-1074; }
static inline durer_vec3 dr_bound_up3(durer_vec3 b) { return dr_v3(dr_bound_up(b.x), dr_bound_up(b.y), dr_bound_up(b.z)); }

/* p' = M p for an affine row-major M, with p' carrying the bound of p's
 * error e mapped through |M| and the rounding of M p itself: each
 * component is three products and three sums, within gamma(4) of the sum
 * of the terms' magnitudes (pbrt's Transform of a Point3fi). */
static inline void dr_mat_point_error(const double m[16], durer_vec3 p, durer_vec3 e, durer_vec3 *out,
                                      durer_vec3 *out_error)
{
    const double g = dr_gamma(4), k = 1 + dr_gamma(4);
    durer_vec3 a = dr_abs3(p);
    int i;
    double o[3], oe[3];
    for (i = 0; i < 3; i++) {
        const double *r = m + 4 * i;
        o[i] = r[0] * p.x + r[1] * p.y + r[2] * p.z + r[3];
        oe[i] = g * (fabs(r[0]) * a.x + fabs(r[1]) * a.y + fabs(r[2]) * a.z + fabs(r[3])) +
                k * (fabs(r[0]) * e.x + fabs(r[1]) * e.y + fabs(r[2]) * e.z);
    }
    *out = dr_v3(o[0], o[1], o[2]);
    *out_error = dr_bound_up3(dr_v3(oe[0], oe[1], oe[2]));
}
/* The residual m_row . (p, 1) - o summed without loss (Ogita, Rump and
 * Oishi's Dot2: products split by fma, sums by TwoSum): the sum and its
 * correction, s + c, within u of the exact residual plus gamma(6)^2 of
 * *magnitude, the terms' magnitudes. */
static inline double dr_exact_residual(const double row[4], durer_vec3 p, double o, double *magnitude)
{
    const double x[5] = {row[0], row[1], row[2], row[3], -o}, y[5] = {p.x, p.y, p.z, 1, 1};
    double s = 0, c = 0, mag = 0;
    int k;
    for (k = 0; k < 5; k++) {
        double prod = x[k] * y[k], perr = fma(x[k], y[k], -prod);
        double sum = s + prod, back = sum - s, serr = (s - (sum - back)) + (prod - back);
        s = sum;
        c += serr + perr;
        mag += fabs(prod);
    }
    *magnitude = mag;
    return s + c;
}
/* A bound on |M p - o| per axis, exact M, p and o, for the instance's
 * mapped origin: M p computed plainly rounds by gamma(4) of |m_t|, which
 * far from the world origin is far more than the residual itself (a
 * translation of 1e19 rounds by 1e4, across a box a few units wide in
 * the child's space).  Each row is summed without loss (dr_exact_residual),
 * within u of the residual plus gamma(6)^2 of the terms' magnitudes; the split is exact
 * but for products below the subnormal range, which 2^-1071 covers.  A
 * sum that overflows gives an infinite bound. */
static inline double dr_exact_residual_bound(const double row[4], durer_vec3 p, double o)
{
    double mag, res = dr_exact_residual(row, p, o, &mag);
    return dr_bound_up((fabs(res) + dr_gamma(6) * dr_gamma(6) * mag) * (1 + dr_gamma(2))) + 0x1p-1071;
}
#endif
