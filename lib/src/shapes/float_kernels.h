/* float_kernels.h -- the single-precision kernels (DURER_PRECISION_FLOAT) for
 * spheres and triangles, and the float ray they share.
 *
 * A float kernel rounds its inputs (ray origin and direction, the
 * primitive's coordinates) to float and computes in float, as if the scene
 * were stored in float; only the result is widened to double.  Other
 * primitives keep their double kernels.  A direction outside 2^-40..2^40 is
 * first scaled by a power of two (exact) so that its largest component is in
 * [0.5, 1): rays of any length then fit float's range, and t is scaled back
 * exactly. */
#ifndef DURER_FLOAT_KERNELS_H
#define DURER_FLOAT_KERNELS_H

#include "ray.h"
#include "scene.h"
#include "vec.h"

typedef struct dr_vec3f {
    float x, y, z;
} dr_vec3f;

static inline dr_vec3f dr_f3(float x, float y, float z)
{
    dr_vec3f v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}
static inline dr_vec3f dr_f3_of(durer_vec3 v) { return dr_f3((float)v.x, (float)v.y, (float)v.z); }
static inline dr_vec3f dr_f3_sub(dr_vec3f a, dr_vec3f b) { return dr_f3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline dr_vec3f dr_f3_add(dr_vec3f a, dr_vec3f b) { return dr_f3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline dr_vec3f dr_f3_scale(dr_vec3f a, float s) { return dr_f3(a.x * s, a.y * s, a.z * s); }
static inline float dr_f3_dot(dr_vec3f a, dr_vec3f b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline dr_vec3f dr_f3_cross(dr_vec3f a, dr_vec3f b)
{
    return dr_f3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline float dr_f3_axis(dr_vec3f a, int k) { return k == 0 ? a.x : (k == 1 ? a.y : a.z); }
static inline float dr_f3_max_abs3(dr_vec3f a) { return fmaxf(fabsf(a.x), fmaxf(fabsf(a.y), fabsf(a.z))); }

/* A ray as the float kernels see it: o + t_f d with t = ldexp(t_f, -shift). */
typedef struct dr_rayf {
    dr_vec3f o, d;
    int shift;
} dr_rayf;

static inline dr_rayf dr_rayf_of(const dr_ray *r)
{
    dr_rayf f;
    double m = dr_max_abs3(r->d);
    f.o = dr_f3_of(r->o);
    f.shift = 0;
    if (m >= 0x1p-40 && m <= 0x1p40) { /* the usual case: float holds it as it is */
        f.d = dr_f3_of(r->d);
        return f;
    }
    frexp(m, &f.shift);
    f.d = dr_f3((float)ldexp(r->d.x, -f.shift), (float)ldexp(r->d.y, -f.shift), (float)ldexp(r->d.z, -f.shift));
    return f;
}

/* t along the original direction from a float kernel's t. */
static inline double dr_rayf_t(const dr_rayf *f, float t) { return f->shift ? ldexp((double)t, -f->shift) : t; }

/* Both roots t0 <= t1 along the whole line, as sphere.c's double kernels. */
int dr_sphere_roots_float(int method, const dr_sphere *sp, const dr_ray *r, double *t0, double *t1);
/* dr_triangle_hit in float, for every durer_triangle_method. */
int dr_triangle_hit_float(int method, const dr_ray *r, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double tmin,
                          double tmax, double *t, double *u, double *v);

#endif
