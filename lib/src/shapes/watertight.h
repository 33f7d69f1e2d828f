/* watertight.h -- the watertight ray/triangle test (Woop, Benthin & Wald,
 * JCGT 2013), shared by the triangle kernel (triangle.c) and the mesh BVH's
 * leaf loop (accel/bvh/mesh.c), which inlines it.  Both run these very
 * operations in this order, so they give the same bits.
 *
 * The per-ray part (the permuted origin and the shear constants) is set up
 * once in a dr_shear; vertices are read as three consecutive doubles. */
#ifndef DURER_SHAPES_WATERTIGHT_H
#define DURER_SHAPES_WATERTIGHT_H

#include "ray.h"
#include "scene.h"
#include "shapes/shape.h"
#include "vec.h"
#include "error_bound.h"
#include "outline.h"
#include "shapes/triangle_surface.h"

/* Inlined even where compilers would not (the mesh BVH's leaf loops). */
#if defined(__GNUC__)
#define DR_FORCE_INLINE static inline __attribute__((always_inline))
#else
#define DR_FORCE_INLINE static inline
#endif

typedef struct dr_shear {
    int kx, ky, kz;
    double ox, oy, oz; /* the origin's components kx, ky, kz */
    double sx, sy, sz;
    double ex, ey, ez; /* the origin's own error (dr_ray's oerr) on kx, ky, kz */
} dr_shear;

void dr_shear_setup_once(dr_shear *s, const dr_ray *r); /* -Os: the one copy (outline.h) */
#if DR_OUTLINED
#define dr_shear_setup dr_shear_setup_once
#else
static inline void dr_shear_setup(dr_shear *s, const dr_ray *r)
{
    const double o[3] = {r->o.x, r->o.y, r->o.z}; /* indexed: no branches on k */
    const double e[3] = {r->oerr.x, r->oerr.y, r->oerr.z};
    s->kx = r->kx;
    s->ky = r->ky;
    s->kz = r->kz;
    s->ox = o[r->kx];
    s->oy = o[r->ky];
    s->oz = o[r->kz];
    s->sx = r->sx;
    s->sy = r->sy;
    s->sz = r->sz;
    s->ex = e[r->kx];
    s->ey = e[r->ky];
    s->ez = e[r->kz];
}
#endif

/* Whether dr_triangle_hit runs this test for the scene's methods (its
 * default case in double precision). */
static inline int dr_watertight_is_method(const dr_methods *m)
{
    int method = DR_METHOD(m->triangle, DURER_TRIANGLE_WATERTIGHT);
    return DR_PRECISION(m->precision) != DURER_PRECISION_FLOAT && method != DURER_TRIANGLE_MOLLER_TRUMBORE &&
           method != DURER_TRIANGLE_PLANE_EDGES && method != DURER_TRIANGLE_PROJECT_2D;
}

/* a*b - c*d with one rounding (Kahan, via fma): its sign is exact. */
static inline double dr_exact_sign_det2(double a, double b, double c, double d)
{
    double w = c * d;
    double e = fma(-c, d, w);
    double f = fma(a, b, -w);
    return f + e;
}

/* The test in double (watertight_body.h, where it is described): a zero
 * edge function is recomputed with its exact sign by
 * dr_exact_sign_det2, one by one; t must lie in (tmin, tmax), and a
 * degenerate triangle is never hit. */
int dr_watertight_once(const dr_shear *s, const double *p0, const double *p1, const double *p2, double tmin,
                       double tmax, double *t, double *u, double *v); /* -Os: the one copy (outline.h) */
/* The last argument at -O2: where a hit leaves the triangle's normal,
 * dr_triangle_normal(p0, p1, p2); none at -Os:
 * dr_watertight(..., t, u, v DR_WT_NORMAL(&n)). */
#ifdef __OPTIMIZE_SIZE__
#define DR_WT_NORMAL(n)
#else
#define DR_WT_NORMAL(n) , n
#endif
#if DR_OUTLINED
#define dr_watertight dr_watertight_once
#else
#define WT_REAL double
#define WT_SHEAR dr_shear
#define WT_NAME dr_watertight
#define WT_T(s, t) (t)
#define WT_EXACT(eu, ev, ew, ax, ay, bx, by, cx, cy)          \
    do {                                                      \
        if (eu == 0) eu = dr_exact_sign_det2(cx, by, cy, bx); \
        if (ev == 0) ev = dr_exact_sign_det2(ax, cy, ay, cx); \
        if (ew == 0) ew = dr_exact_sign_det2(bx, ay, by, ax); \
    } while (0)
#ifdef __OPTIMIZE_SIZE__
#define WT_EXACT_ZEROS_ONLY 0 /* -Os: one sign test, less code (the same answers) */
#else
#define WT_EXACT_ZEROS_ONLY 1
#endif
/* a degenerate triangle's det can round to non-zero; it has no normal.
 * At -O2 the check hands out the normal it found, dr_triangle_normal's
 * value, in *n (a mesh's hit needs it: not computed twice); -Os keeps the
 * one small form. */
#ifdef __OPTIMIZE_SIZE__
#define WT_FLAT(p0, p1, p2) \
    dr_triangle_flat(dr_v3(p0[0], p0[1], p0[2]), dr_v3(p1[0], p1[1], p1[2]), dr_v3(p2[0], p2[1], p2[2]))
#else
#define WT_NORMAL_PARAM , durer_vec3 *n
#define WT_FLAT(p0, p1, p2) dr_watertight_flat(p0, p1, p2, n)
DR_FORCE_INLINE int dr_watertight_flat(const double *p0, const double *p1, const double *p2, durer_vec3 *n)
{
    durer_vec3 v0 = dr_v3(p0[0], p0[1], p0[2]), v1 = dr_v3(p1[0], p1[1], p1[2]), v2 = dr_v3(p2[0], p2[1], p2[2]);
    if (dr_triangle_normal_plain(v0, v1, v2, n)) return 0; /* its length is > 0 */
    *n = dr_triangle_normal(v0, v1, v2);
    return n->x == 0 && n->y == 0 && n->z == 0;
}
#endif
#define WT_GAMMA(n) dr_gamma(n)
#define WT_ABS fabs
#define WT_MAX3(a, b, c) dr_max3(a, b, c)
#define WT_MIN3(a, b, c) dr_min3(a, b, c)
#include "shapes/watertight_body.h"
#endif

#endif
