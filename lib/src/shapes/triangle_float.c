/* triangle_float.c -- the four ray/triangle methods in single precision
 * (DURER_PRECISION_FLOAT), for the accuracy lab's speed/accuracy trade-off
 * (docs/accuracy.md).  Reached from triangle.c's one precision branch; the
 * formulas are triangle.c's, the arithmetic float. */
#include "shapes/float_kernels.h"
#include "shapes/watertight.h"

/* Watertight in float (watertight_body.h, the double kernel's body), as the
 * paper writes it for float: the shear in float, and when any edge
 * function is exactly 0 all three are recomputed in double (products of
 * floats are exact in double, so the signs then are too).  t is checked
 * along the caller's ray; flatness is checked by dr_triangle_hit. */
typedef struct dr_shearf {
    int kx, ky, kz, shift;
    float ox, oy, oz, sx, sy, sz;
    float ex, ey, ez; /* the origin's own error, rounded up */
} dr_shearf;

static void shearf_setup(dr_shearf *s, const dr_ray *r, const dr_rayf *fr)
{
    const float o[3] = {fr->o.x, fr->o.y, fr->o.z};
    float dz = dr_f3_axis(fr->d, r->kz);
    s->kx = r->kx;
    s->ky = r->ky;
    s->kz = r->kz;
    s->shift = fr->shift;
    s->ox = o[r->kx];
    s->oy = o[r->ky];
    s->oz = o[r->kz];
    s->sx = dr_f3_axis(fr->d, r->kx) / dz;
    s->sy = dr_f3_axis(fr->d, r->ky) / dz;
    s->sz = 1.0f / dz;
    {
        const double e[3] = {r->oerr.x, r->oerr.y, r->oerr.z};
        s->ex = (float)(e[r->kx] * (1 + 0x1p-20));
        s->ey = (float)(e[r->ky] * (1 + 0x1p-20));
        s->ez = (float)(e[r->kz] * (1 + 0x1p-20));
    }
}

#define WT_REAL float
#define WT_SHEAR dr_shearf
#define WT_NAME tri_watertight_f
#define WT_T(s, t) ((s)->shift ? ldexp((double)(t), -(s)->shift) : (double)(t))
#define WT_EXACT(eu, ev, ew, ax, ay, bx, by, cx, cy)     \
    do {                                                 \
        eu = (float)((double)cx * by - (double)cy * bx); \
        ev = (float)((double)ax * cy - (double)ay * cx); \
        ew = (float)((double)bx * ay - (double)by * ax); \
    } while (0)
#define WT_EXACT_ZEROS_ONLY 0 /* all three recomputed: a strict sign is not final */
#define WT_FLAT(p0, p1, p2) 0
#define WT_GAMMA(n) dr_gamma_f(n)
#define WT_ABS fabsf
#define WT_MAX3(a, b, c) dr_max3f(a, b, c)
#define WT_MIN3(a, b, c) dr_min3f(a, b, c)
#include "shapes/watertight_body.h"

/* Moller-Trumbore and the two plane methods in float, from triangle.c's
 * body (triangle_methods.h); t is checked along the caller's ray. */
#define TM_REAL float
#define TM_VEC dr_vec3f
#define TM_RAY dr_rayf
#define TM_NAME _f
#define TM_SUB dr_f3_sub
#define TM_ADD dr_f3_add
#define TM_SCALE dr_f3_scale
#define TM_DOT dr_f3_dot
#define TM_CROSS dr_f3_cross
#define TM_AXIS dr_f3_axis
#define TM_MAX_ABS3 dr_f3_max_abs3
#define TM_FABS fabsf
#define TM_LDEXP ldexpf
#define TM_ILOGB ilogbf
#define TM_T(r, t) dr_rayf_t((r), (t))
#include "shapes/triangle_methods.h"

int dr_triangle_hit_float(int method, const dr_ray *r, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double tmin,
                          double tmax, double *t, double *u, double *v)
{
    dr_rayf fr = dr_rayf_of(r);
    dr_vec3f a = dr_f3_of(v0), b = dr_f3_of(v1), c = dr_f3_of(v2);
    float tf, uf, vf;
    double tt;
    int ok;
    switch (method) {
    case DURER_TRIANGLE_MOLLER_TRUMBORE: ok = tri_moller_trumbore_f(&fr, a, b, c, tmin, tmax, &tf, &uf, &vf); break;
    case DURER_TRIANGLE_PLANE_EDGES: ok = tri_plane_edges_f(&fr, a, b, c, tmin, tmax, &tf, &uf, &vf); break;
    case DURER_TRIANGLE_PROJECT_2D: ok = tri_project_2d_f(&fr, a, b, c, tmin, tmax, &tf, &uf, &vf); break;
    default: {
        const float p0[3] = {a.x, a.y, a.z}, p1[3] = {b.x, b.y, b.z}, p2[3] = {c.x, c.y, c.z};
        dr_shearf sh;
        shearf_setup(&sh, r, &fr);
        ok = tri_watertight_f(&sh, p0, p1, p2, tmin, tmax, &tf, &uf, &vf);
        break;
    }
    }
    if (!ok) return 0;
    tt = dr_rayf_t(&fr, tf);
    if (!(tt > tmin && tt < tmax)) return 0;
    *t = tt;
    *u = uf;
    *v = vf;
    return 1;
}
