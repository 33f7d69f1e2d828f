/* sphere_float.c -- sphere roots in single precision (DURER_PRECISION_FLOAT),
 * both durer_sphere_methods, for the accuracy lab's speed/accuracy trade-off
 * (docs/accuracy.md).  Reached from sphere.c's one precision branch. */
#include "shapes/float_kernels.h"

/* The root finders in float, from sphere.c's body (sphere_roots.h). */
#define SR_REAL float
#define SR_VEC dr_vec3f
#define SR_NAME _f
#define SR_DOT dr_f3_dot
#define SR_SUB dr_f3_sub
#define SR_SCALE dr_f3_scale
#define SR_SQRT sqrtf
#define SR_COPYSIGN copysignf
#include "shapes/sphere_roots.h"

int dr_sphere_roots_float(int method, const dr_sphere *sp, const dr_ray *r, double *t0, double *t1)
{
    dr_rayf fr = dr_rayf_of(r);
    dr_vec3f f = dr_f3_sub(fr.o, dr_f3_of(sp->c));
    float r32 = (float)sp->r, a, b;
    int ok =
        method == DURER_SPHERE_TEXTBOOK ? roots_textbook_f(f, fr.d, r32, &a, &b) : roots_stable_f(f, fr.d, r32, &a, &b);
    if (!ok) return 0;
    *t0 = dr_rayf_t(&fr, a);
    *t1 = dr_rayf_t(&fr, b);
    return 1;
}
