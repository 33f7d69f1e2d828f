/*
 * ray.h -- a ray prepared for the kernels of one space, and what a kernel reports.
 */
#ifndef DURER_RAY_H
#define DURER_RAY_H

#include "durer.h"

/* A ray prepared for the kernels of one space. */
typedef struct dr_ray {
    durer_vec3 o, d;
    durer_vec3 inv_d;  /* 1/d per axis, +-inf for a zero component */
    int kx, ky, kz;    /* watertight triangles: kz is the axis of largest |d| */
    double sx, sy, sz; /* shear constants: sx = d[kx]/d[kz], sy = d[ky]/d[kz], sz = 1/d[kz] */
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
} dr_hit;
#endif
