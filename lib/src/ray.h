/*
 * ray.h -- a ray prepared for the kernels of one space, and what a kernel reports.
 */
#ifndef DURER_RAY_H
#define DURER_RAY_H

#include "durer.h"

#include <float.h>

/* Arithmetic must be the type's own: every kernel, and the BVH's and the
 * grid's conservative box tests, are written for IEEE double and single
 * operations each rounded to their type, so that every machine gives the
 * same bits and every structure the same hits as brute force.  Where C
 * evaluates float (and double) expressions wider, FLT_EVAL_METHOD is not 0:
 * x87 (i686 without -mfpmath=sse: 2) and s390x with GCC's default
 * -fexcess-precision=standard (float in double: 1; the BVH then disagreed
 * with brute force on the ray corpus, tests/cross/README.md).  The Makefile
 * adds -fexcess-precision=fast for s390x; on i686 build with -msse2
 * -mfpmath=sse.  DURER_ALLOW_EXCESS_PRECISION builds anyway (make cross's
 * i686-x87 evidence build does, to count the answers that change). */
#if defined(FLT_EVAL_METHOD) && FLT_EVAL_METHOD != 0 && !defined(DURER_ALLOW_EXCESS_PRECISION)
#error \
    "durer needs FLT_EVAL_METHOD 0 (no excess precision): on i686 add -msse2 -mfpmath=sse, with GCC on s390x -fexcess-precision=fast"
#endif

/* A ray prepared for the kernels of one space. */
typedef struct dr_ray {
    durer_vec3 o, d;
    durer_vec3 inv_d;  /* 1/d per axis, +-inf for a zero component */
    int kx, ky, kz;    /* watertight triangles: kz is the axis of largest |d| */
    double sx, sy, sz; /* shear constants: sx = d[kx]/d[kz], sy = d[ky]/d[kz], sz = 1/d[kz] */
    durer_vec3 oerr;   /* per-axis bound on |o - the exact origin|: 0, or the rounding of instances' maps */
} dr_ray;

void dr_ray_setup(dr_ray *ray, durer_vec3 origin, durer_vec3 direction);

/* What a kernel reports; the cast wrapper turns it into a durer_hit. */
typedef struct dr_hit {
    double t;
    durer_vec3 n;      /* geometric normal in the space of the ray, any length */
    double u, v;       /* triangle barycentrics of v1, v2 */
    uint32_t prim;     /* mesh triangle, CSG leaf object id */
    uint32_t object;   /* object id */
    uint32_t instance; /* innermost instance, DURER_INVALID_ID if none */
    uint32_t material;
    uint32_t world_copy; /* with instance set: the world-space copy that reported it (world.c), its surface not yet found; else DURER_INVALID_ID */
    /* A point of the surface in the space of the ray: within perr (per
     * axis) of a point exactly on it; the published point_error adds
     * |o + t d - p| (cast.c, dr_hit_publish).  Set by the object's surface
     * op (shape.h) once the hit is kept, or by CSG; valid once an instance
     * has mapped the hit out. */
    durer_vec3 p, perr;
} dr_hit;
#endif
