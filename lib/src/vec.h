/* vec.h -- small inline vector helpers on durer_vec3. */
#ifndef DURER_VEC_H
#define DURER_VEC_H

#include "durer.h"
#include <math.h>

static inline durer_vec3 dr_v3(double x, double y, double z)
{
    durer_vec3 v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}
static inline durer_vec3 dr_add(durer_vec3 a, durer_vec3 b) { return dr_v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline durer_vec3 dr_sub(durer_vec3 a, durer_vec3 b) { return dr_v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline durer_vec3 dr_scale(durer_vec3 a, double s) { return dr_v3(a.x * s, a.y * s, a.z * s); }
static inline durer_vec3 dr_mul(durer_vec3 a, durer_vec3 b) { return dr_v3(a.x * b.x, a.y * b.y, a.z * b.z); }
static inline durer_vec3 dr_neg(durer_vec3 a) { return dr_v3(-a.x, -a.y, -a.z); }
static inline double dr_dot(durer_vec3 a, durer_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline durer_vec3 dr_cross(durer_vec3 a, durer_vec3 b)
{
    return dr_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline double dr_length(durer_vec3 a) { return sqrt(dr_dot(a, a)); }
/* fmax of two magnitudes (non-negative or NaN: no -0 to order), the NaN
 * passed over; inline compares where speed counts (the libm call cost more
 * than the normal's arithmetic), the call where size does (-Os). */
static inline double dr_max_mag(double a, double b)
{
#ifdef __OPTIMIZE_SIZE__
    return fmax(a, b);
#else
    return a >= b || b != b ? a : b;
#endif
}
/* The largest |component| (fmax: a NaN component is passed over). */
static inline double dr_max_abs3(durer_vec3 a) { return dr_max_mag(fabs(a.x), dr_max_mag(fabs(a.y), fabs(a.z))); }
/* d 2^-e with its largest |component| in [1, 2), and e: exact, and 2^e is
 * finite for any finite non-zero d (t along d is t' 2^e along d 2^-e). */
static inline durer_vec3 dr_unit_pow2(durer_vec3 d, int *e)
{
    frexp(dr_max_abs3(d), e);
    *e -= 1;
    return dr_v3(ldexp(d.x, -*e), ldexp(d.y, -*e), ldexp(d.z, -*e));
}

/* Unit vector; the zero vector stays zero.  When |a|^2 would over- or
 * underflow (components past about 1e+-150), a is first divided by its
 * largest component (infinite ones count as +-1, the others as 0). */
static inline durer_vec3 dr_normalize(durer_vec3 a)
{
    double l = dr_length(a), m;
    if (l > 0x1p-500 && l < 0x1p500) return dr_scale(a, 1.0 / l);
    m = dr_max_abs3(a);
    if (!(m > 0)) return a; /* zero, or NaN */
    if (isinf(m))
        a = dr_v3(isinf(a.x) ? copysign(1, a.x) : 0, isinf(a.y) ? copysign(1, a.y) : 0,
                  isinf(a.z) ? copysign(1, a.z) : 0);
    else a = dr_v3(a.x / m, a.y / m, a.z / m);
    return dr_scale(a, 1.0 / dr_length(a));
}
static inline double dr_axis(durer_vec3 a, int k) { return k == 0 ? a.x : (k == 1 ? a.y : a.z); }
static inline int dr_finite3(durer_vec3 a) { return isfinite(a.x) && isfinite(a.y) && isfinite(a.z); }
static inline durer_vec3 dr_vmin(durer_vec3 a, durer_vec3 b)
{
    return dr_v3(a.x < b.x ? a.x : b.x, a.y < b.y ? a.y : b.y, a.z < b.z ? a.z : b.z);
}
static inline durer_vec3 dr_vmax(durer_vec3 a, durer_vec3 b)
{
    return dr_v3(a.x > b.x ? a.x : b.x, a.y > b.y ? a.y : b.y, a.z > b.z ? a.z : b.z);
}

#endif
