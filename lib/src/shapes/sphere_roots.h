/* sphere_roots.h -- the sphere's two root finders, one body for both
 * precisions: included by sphere.c for double and by sphere_float.c for
 * float, so that an accuracy fix is made once.  Define before including:
 *   SR_REAL   the number type (double, float)
 *   SR_VEC    its vector type (durer_vec3, dr_vec3f)
 *   SR_NAME   a suffix for the function names
 *   SR_DOT, SR_SUB, SR_SCALE   the vector operations
 *   SR_SQRT, SR_COPYSIGN       sqrt and copysign of SR_REAL
 * No include guard; the macros are undefined at the end. */

#define SR_CAT2(a, b) a##b
#define SR_CAT(a, b) SR_CAT2(a, b)

/* Textbook: a t^2 + b t + c = 0 with the discriminant b^2 - 4ac. */
static int SR_CAT(roots_textbook, SR_NAME)(SR_VEC f, SR_VEC d, SR_REAL r, SR_REAL *t0, SR_REAL *t1)
{
    SR_REAL a = SR_DOT(d, d), b = 2 * SR_DOT(f, d), c = SR_DOT(f, f) - r * r;
    SR_REAL disc = b * b - 4 * a * c, sq;
    if (!(disc >= 0)) return 0; /* a NaN is a miss */
    sq = SR_SQRT(disc);
    *t0 = (-b - sq) / (2 * a);
    *t1 = (-b + sq) / (2 * a);
    return 1;
}

/* Stable (Ray Tracing Gems ch. 7): the discriminant as r^2 minus the squared
 * distance from the centre to the line, which does not cancel far away, and
 * the larger-magnitude root first, q = -(b' + sign(b') |d| sqrt(delta)), so
 * neither root subtracts nearly equal numbers.  b' = f.d is half of b. */
static int SR_CAT(roots_stable, SR_NAME)(SR_VEC f, SR_VEC d, SR_REAL r, SR_REAL *t0, SR_REAL *t1)
{
    SR_REAL a = SR_DOT(d, d), len = SR_SQRT(a), b = SR_DOT(f, d);
    SR_VEC dn = SR_SCALE(d, (SR_REAL)1 / len);
    SR_VEC perp = SR_SUB(f, SR_SCALE(dn, SR_DOT(f, dn)));
    SR_REAL delta = r * r - SR_DOT(perp, perp), q, c, x, y;
    if (!(delta >= 0)) return 0; /* a NaN is a miss */
    q = -(b + SR_COPYSIGN(len * SR_SQRT(delta), b));
    if (q == 0) { /* b' = 0 and delta = 0: the origin touches the sphere */
        *t0 = *t1 = 0;
        return 1;
    }
    c = SR_DOT(f, f) - r * r;
    x = c / q;
    y = q / a;
    *t0 = x < y ? x : y;
    *t1 = x < y ? y : x;
    return 1;
}

#undef SR_CAT
#undef SR_CAT2
#undef SR_REAL
#undef SR_VEC
#undef SR_NAME
#undef SR_DOT
#undef SR_SUB
#undef SR_SCALE
#undef SR_SQRT
#undef SR_COPYSIGN
