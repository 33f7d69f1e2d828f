/* triangle.c -- single triangles, and the ray/triangle kernel that meshes
 * share, in four methods (durer_triangle_method). */
#include "bounds.h"
#include "error_bound.h"
#include "memory.h"
#include "shapes/float_kernels.h"
#include "shapes/triangle_surface.h"
#include "shapes/watertight.h"

#include <float.h>

/* Twice the area |e1 x e2| within rounding of zero, relative to the longest
 * edge squared: collinear vertices give a few ulps, slivers of aspect 1e8
 * give 1e-8, so the line is drawn at 8 ulps. */
static int triangle_degenerate(durer_vec3 v0, durer_vec3 v1, durer_vec3 v2)
{
    durer_vec3 e1 = dr_sub(v1, v0), e2 = dr_sub(v2, v0), e3 = dr_sub(v2, v1);
    double l2 = fmax(dr_dot(e1, e1), fmax(dr_dot(e2, e2), dr_dot(e3, e3)));
    return !(dr_length(dr_cross(e1, e2)) > 8 * DBL_EPSILON * l2);
}

durer_status dr_triangle_make(durer_scene *s, dr_object *o, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2)
{
    const durer_vec3 v[3] = {v0, v1, v2};
    int k;
    for (k = 0; k < 3; k++)
        if (!dr_finite3(v[k]))
            return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "triangle: vertex %d (%g, %g, %g) is not finite", k,
                            v[k].x, v[k].y, v[k].z);
    if (triangle_degenerate(v0, v1, v2))
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT,
                        "triangle: degenerate (zero area, collinear vertices) (%g, %g, %g), (%g, %g, %g), (%g, %g, %g)",
                        v0.x, v0.y, v0.z, v1.x, v1.y, v1.z, v2.x, v2.y, v2.z);
    o->u.tri.v0 = v0;
    o->u.tri.v1 = v1;
    o->u.tri.v2 = v2;
    o->bounds = dr_box_empty();
    for (k = 0; k < 3; k++) dr_box_grow(&o->bounds, v[k]);
    return DURER_OK;
}

/* Watertight (Woop, Benthin & Wald, JCGT 2013), in watertight.h so that the
 * mesh BVH's leaf loop inlines the very same operations. */
static int tri_watertight(const dr_ray *r, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double tmin, double tmax,
                          double *t, double *u, double *v)
{
    const double p0[3] = {v0.x, v0.y, v0.z}, p1[3] = {v1.x, v1.y, v1.z}, p2[3] = {v2.x, v2.y, v2.z};
    dr_shear sh;
#ifndef __OPTIMIZE_SIZE__
    durer_vec3 n; /* unused: triangle_intersect computes its own */
#endif
    dr_shear_setup(&sh, r);
    return dr_watertight(&sh, p0, p1, p2, tmin, tmax, t, u, v DR_WT_NORMAL(&n));
}

/* Moller-Trumbore and the two plane methods in double
 * (triangle_methods.h; triangle_float.c has them in float from the same
 * body). */
#define TM_REAL double
#define TM_VEC durer_vec3
#define TM_RAY dr_ray
#define TM_NAME
#define TM_SUB dr_sub
#define TM_ADD dr_add
#define TM_SCALE dr_scale
#define TM_DOT dr_dot
#define TM_CROSS dr_cross
#define TM_AXIS dr_axis
#define TM_MAX_ABS3 dr_max_abs3
#define TM_FABS fabs
#define TM_LDEXP ldexp
#define TM_ILOGB ilogb
#define TM_T(r, t) (t)
#include "shapes/triangle_methods.h"

/* A bound on |t - t*| for the methods without a bound of their
 * own (Moller-Trumbore, the plane methods, every float kernel): against
 * t_p = N.(v0 - o) / N.d of the exact triangle's plane, computed in double
 * with bounds on its numerator and denominator (N = e1 x e2 from edges each
 * rounded once: gamma(4) per product; dot products: gamma(4) with the
 * rounding of v0 - o, and the origin's own error r->oerr).  |t - t*| <= |t - t_p| + |t_p - t*|; a plane seen
 * too edge-on to tell N.d's sign is uncertain too. */
/* A vertex's t along the ray, (v - o).d / d.d, and a bound on its error
 * (gamma(5) of the terms, and the origin's own error). */
static double vertex_t(const dr_ray *r, durer_vec3 v, double *err)
{
    durer_vec3 w = dr_sub(v, r->o), ad = dr_abs3(r->d);
    double dd = dr_dot(r->d, r->d);
    *err = dr_bound_up((dr_gamma(5) * dr_dot(dr_abs3(w), ad) + (1 + dr_gamma(2)) * dr_dot(r->oerr, ad)) / dd);
    return dr_dot(w, r->d) / dd;
}

#if DR_TRIANGLE_T_ERROR_BUILT /* lib/src/feature_set.h */
/* When the plane cannot tell (seen edge-on): the exact hit is a point of
 * the triangle, so its t lies between the vertices' t; |t - t*| is at most
 * t's distance to that range's far end. */
static double vertex_range_error(const dr_ray *r, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double t)
{
    double e0, e1, e2, t0 = vertex_t(r, v0, &e0), t1 = vertex_t(r, v1, &e1), t2 = vertex_t(r, v2, &e2);
    double lo = dr_min3(t0 - e0, t1 - e1, t2 - e2), hi = dr_max3(t0 + e0, t1 + e1, t2 + e2);
    double far = fmax(fabs(t - lo), fabs(hi - t));
    return isfinite(far) ? dr_bound_up(far) : INFINITY;
}

double dr_triangle_t_error(const dr_ray *r, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double t)
{
    durer_vec3 e1, e2, n, en, w, an, aw, ad;
    double num, den, enum_, eden, tp, et;
    e1 = dr_sub(v1, v0), e2 = dr_sub(v2, v0), n = dr_cross(e1, e2), w = dr_sub(v0, r->o);
    en = dr_scale(dr_add(dr_abs3(dr_mul(dr_v3(e1.y, e1.z, e1.x), dr_v3(e2.z, e2.x, e2.y))),
                         dr_abs3(dr_mul(dr_v3(e1.z, e1.x, e1.y), dr_v3(e2.y, e2.z, e2.x)))),
                  dr_gamma(4));
    an = dr_abs3(n), aw = dr_abs3(w), ad = dr_abs3(r->d);
    num = dr_dot(n, w);
    den = dr_dot(n, r->d);
    enum_ = dr_gamma(4) * dr_dot(an, aw) + (1 + dr_gamma(2)) * (dr_dot(en, aw) + dr_dot(an, r->oerr) + dr_dot(en, r->oerr));
    eden = dr_gamma(3) * dr_dot(an, ad) + (1 + dr_gamma(2)) * dr_dot(en, ad);
    if (!(fabs(den) > eden) || !isfinite(enum_)) return vertex_range_error(r, v0, v1, v2, t);
    tp = num / den;
    et = fabs(t - tp) * (1 + dr_gamma(1)) + (enum_ + fabs(tp) * eden) / (fabs(den) - eden) + dr_gamma(1) * fabs(tp);
    et = dr_bound_up(et);
    return et < INFINITY ? et : vertex_range_error(r, v0, v1, v2, t);
}

#endif

/* Whether vertex v is surely beyond tmin along the ray. */
static int vertex_beyond(const dr_ray *r, durer_vec3 v, double tmin)
{
    double e, tv = vertex_t(r, v, &e);
    return isfinite(e) && tv - e > tmin;
}

/* Every point of the triangle, and so the hit, is beyond tmin when its
 * vertices are; else t must be beyond tmin by its bound. */
static int surely_beyond(const dr_ray *r, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double t, double tmin)
{
    if (!(tmin > -INFINITY)) return 1;
    if (vertex_beyond(r, v0, tmin) && vertex_beyond(r, v1, tmin) && vertex_beyond(r, v2, tmin)) return 1;
    return t > tmin + dr_triangle_t_error(r, v0, v1, v2, t);
}

int dr_triangle_hit(const dr_methods *m, const dr_ray *r, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double tmin,
                    double tmax, double *t, double *u, double *v)
{
    const dr_ray *rs = r;
    dr_ray scaled;
    double lo = tmin, hi = tmax, dm = dr_max_abs3(r->d);
    int hit, e = 0;
    if (DR_PRECISION(m->precision) != DURER_PRECISION_FLOAT &&
        DR_METHOD(m->triangle, DURER_TRIANGLE_WATERTIGHT) == DURER_TRIANGLE_WATERTIGHT)
        return tri_watertight(r, v0, v1, v2, tmin, tmax, t, u, v); /* checks flatness itself */
    if (m->precision != DURER_PRECISION_FLOAT && (dm < 0x1p-500 || dm > 0x1p500)) {
        /* products of d would over- or underflow: solve along d 2^-e (exact), t' = t 2^e */
        frexp(dm, &e);
        dr_ray_setup(&scaled, r->o, dr_v3(ldexp(r->d.x, -e), ldexp(r->d.y, -e), ldexp(r->d.z, -e)));
        scaled.oerr = r->oerr;
        rs = &scaled;
        lo = ldexp(tmin, e);
        hi = ldexp(tmax, e);
    }
    if (DR_PRECISION(m->precision) == DURER_PRECISION_FLOAT) /* triangle_float.c (accuracy lab) */
        hit = dr_triangle_hit_float(m->triangle, r, v0, v1, v2, tmin, tmax, t, u, v);
    else if (m->triangle == DURER_TRIANGLE_MOLLER_TRUMBORE) hit = tri_moller_trumbore(rs, v0, v1, v2, lo, hi, t, u, v);
    else if (m->triangle == DURER_TRIANGLE_PLANE_EDGES) hit = tri_plane_edges(rs, v0, v1, v2, lo, hi, t, u, v);
    else hit = tri_project_2d(rs, v0, v1, v2, lo, hi, t, u, v);
    if (hit && e) {
        *t = ldexp(*t, -e);
        hit = *t > tmin && *t < tmax;
    }
    if (hit && !surely_beyond(rs, v0, v1, v2, e ? ldexp(*t, e) : *t, lo)) return 0;
    /* Degenerate: never hit (its det may round to non-zero).  And whatever
     * overflowed on the way, a hit has finite barycentrics. */
    return hit && !dr_triangle_flat(v0, v1, v2) && isfinite(*u) && isfinite(*v);
}

durer_vec3 dr_triangle_normal(durer_vec3 v0, durer_vec3 v1, durer_vec3 v2)
{
    durer_vec3 e1, e2, n, e3;
    double l1, l2, l3, m;
#ifndef __OPTIMIZE_SIZE__
    if (dr_triangle_normal_plain(v0, v1, v2, &n)) return n;
#endif
    e1 = dr_sub(v1, v0);
    e2 = dr_sub(v2, v0);
    m = dr_max_mag(dr_max_abs3(e1), dr_max_abs3(e2));
    if (!(m < 0x1p500)) {
        /* Products of edges this long overflow (inf - inf is NaN): work on
         * the vertices and edges scaled by a power of two (exact), which
         * keeps the normal's direction and what is compared below. */
        int e;
        double k;
        if (!(m < INFINITY)) { /* an edge itself overflowed: halve the vertices first */
            v0 = dr_scale(v0, 0.5);
            v1 = dr_scale(v1, 0.5);
            v2 = dr_scale(v2, 0.5);
            e1 = dr_sub(v1, v0);
            e2 = dr_sub(v2, v0);
            m = dr_max_mag(dr_max_abs3(e1), dr_max_abs3(e2));
        }
        frexp(dr_max_mag(m, dr_max_abs3(dr_sub(v2, v1))), &e);
        k = ldexp(1.0, -e);
        v0 = dr_scale(v0, k);
        v1 = dr_scale(v1, k);
        v2 = dr_scale(v2, k);
        e1 = dr_sub(v1, v0);
        e2 = dr_sub(v2, v0);
    }
    n = dr_cross(e1, e2);
    l1 = dr_dot(e1, e1);
    l2 = dr_dot(e2, e2);
    if (dr_dot(n, n) > 0x1p-40 * l1 * l2) return n; /* sin of the angle at v0 > 2^-20: as accurate as it gets */
    e3 = dr_sub(v2, v1);
    l3 = dr_dot(e3, e3);
    if (l1 >= l2 && l1 >= l3) return dr_cross(dr_sub(v0, v2), dr_sub(v1, v2)); /* v0v1 longest: from v2 */
    if (l3 >= l2) return n;                                                    /* v1v2 longest: from v0 */
    return dr_cross(e3, dr_sub(v0, v1));                                       /* v2v0 longest: from v1 */
}

/* A triangle's surface point: shapes/triangle_surface.h on its vertices. */
void dr_triangle_surface(durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double u, double v, durer_vec3 *p,
                         durer_vec3 *perr)
{
    const double a[3] = {v0.x, v0.y, v0.z}, b[3] = {v1.x, v1.y, v1.z}, c[3] = {v2.x, v2.y, v2.z};
    dr_triangle_surface_at(a, b, c, u, v, p, perr);
}

static int triangle_intersect(const durer_scene *s, const dr_object *o, const dr_ray *r, double tmin, double tmax,
                              dr_hit *h)
{
    const dr_triangle *tr = &o->u.tri;
    if (!dr_triangle_hit(&s->methods, r, tr->v0, tr->v1, tr->v2, tmin, tmax, &h->t, &h->u, &h->v)) return 0;
    h->n = dr_triangle_normal(tr->v0, tr->v1, tr->v2);
    h->prim = 0;
    return 1;
}

static void triangle_describe(const dr_object *o, durer_object_info *info)
{
    info->u.triangle.v[0] = o->u.tri.v0;
    info->u.triangle.v[1] = o->u.tri.v1;
    info->u.triangle.v[2] = o->u.tri.v2;
}

static void triangle_hit_surface(const durer_scene *s, const dr_object *o, const dr_ray *r, dr_hit *h)
{
    const dr_triangle *tr = &o->u.tri;
    (void)s, (void)r;
    dr_triangle_surface(tr->v0, tr->v1, tr->v2, h->u, h->v, &h->p, &h->perr);
}

const dr_shape_ops dr_triangle_ops = {"triangle",        triangle_intersect, NULL, NULL, NULL,
                                      triangle_describe, triangle_hit_surface};
