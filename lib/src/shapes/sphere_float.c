/* sphere_float.c -- sphere roots in single precision (DURER_PRECISION_FLOAT),
 * both durer_sphere_methods, for the accuracy lab's speed/accuracy trade-off
 * (docs/accuracy.md).  Reached from sphere.c's one precision branch. */
#include "shapes/float_kernels.h"

/* Textbook: a t^2 + b t + c = 0 with the discriminant b^2 - 4ac. */
static int roots_textbook_f(dr_vec3f f, dr_vec3f d, float r, float *t0, float *t1)
{
    float a = dr_f3_dot(d, d), b = 2 * dr_f3_dot(f, d), c = dr_f3_dot(f, f) - r * r;
    float disc = b * b - 4 * a * c, sq;
    if (!(disc >= 0)) return 0;
    sq = sqrtf(disc);
    *t0 = (-b - sq) / (2 * a);
    *t1 = (-b + sq) / (2 * a);
    return 1;
}

/* Stable (Ray Tracing Gems ch. 7): the discriminant from the squared distance
 * of the centre to the line, then q = -(b' + sign(b') |d| sqrt(delta)) and
 * the roots c/q and q/a, none of which cancels. */
static int roots_stable_f(dr_vec3f f, dr_vec3f d, float r, float *t0, float *t1)
{
    float a = dr_f3_dot(d, d), len = sqrtf(a), b = dr_f3_dot(f, d);
    dr_vec3f dn = dr_f3_scale(d, 1.0f / len);
    dr_vec3f perp = dr_f3_sub(f, dr_f3_scale(dn, dr_f3_dot(f, dn)));
    float delta = r * r - dr_f3_dot(perp, perp), q, c, x, y;
    if (!(delta >= 0)) return 0;
    q = -(b + copysignf(len * sqrtf(delta), b));
    if (q == 0) { /* b' = 0 and delta = 0: the origin touches the sphere */
        *t0 = *t1 = 0;
        return 1;
    }
    c = dr_f3_dot(f, f) - r * r;
    x = c / q;
    y = q / a;
    *t0 = x < y ? x : y;
    *t1 = x < y ? y : x;
    return 1;
}

int dr_sphere_roots_float(int method, const dr_sphere *sp, const dr_ray *r, double *t0, double *t1)
{
    dr_rayf fr = dr_rayf_of(r);
    dr_vec3f f = dr_f3_sub(fr.o, dr_f3_of(sp->c));
    float r32 = (float)sp->r, a, b;
    int ok = method == DURER_SPHERE_TEXTBOOK ? roots_textbook_f(f, fr.d, r32, &a, &b)
                                              : roots_stable_f(f, fr.d, r32, &a, &b);
    if (!ok) return 0;
    *t0 = dr_rayf_t(&fr, a);
    *t1 = dr_rayf_t(&fr, b);
    return 1;
}
