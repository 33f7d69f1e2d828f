/* plane.c -- infinite planes n.P = d with a unit normal; for CSG the
 * half-space n.P < d is the solid. */
#include "bounds.h"
#include "error_bound.h"
#include "memory.h"
#include "ray.h"
#include "scene.h"
#include "shapes/shape.h"
#include "vec.h"
#include "accel/bvh/bvh.h" /* dr_lowest_bit64 */
#include "cast.h"            /* dr_same_bits3 */

durer_status dr_plane_make(durer_scene *s, dr_object *o, durer_vec3 n, double offset)
{
    double m, len;
    if (!dr_finite3(n))
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "plane: normal (%g, %g, %g) is not finite", n.x, n.y, n.z);
    if (!isfinite(offset)) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "plane: offset %g is not finite", offset);
    /* Divide by the largest component first so |n| cannot overflow or underflow. */
    m = dr_max_abs3(n);
    if (m == 0) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "plane: normal must be non-zero, got (0, 0, 0)");
    n = dr_scale(n, 1.0 / m);
    len = dr_length(n);
    o->u.plane.n = dr_scale(n, 1.0 / len);
    o->u.plane.d = offset / m / len;
    if (!isfinite(o->u.plane.d))
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "plane: offset %g over |normal| overflows", offset);
    o->bounds = dr_box_infinite();
    return DURER_OK;
}

/* The foot P* of q = o + t d on the plane n.P = d is q - s n / |n|^2 with
 * s = n.q - d, so |q - P*| per axis is |s| |n_k| / |n|^2.  s is computed
 * within gamma(4) (|n| . |q| + |d|) (three products, three sums); n is
 * unit within a few ulps, so |n|^2 >= (n.n)(1 - gamma(3)).  p is q itself. */
void dr_plane_surface(durer_vec3 n, double d, const dr_ray *r, double t, durer_vec3 *p, durer_vec3 *perr)
{
    durer_vec3 q = dr_add(r->o, dr_scale(r->d, t)), an = dr_abs3(n);
    double s = dr_dot(n, q) - d, es = dr_gamma(4) * (dr_dot(an, dr_abs3(q)) + fabs(d));
    double k = (fabs(s) + es) / (dr_dot(n, n) * (1 - dr_gamma(3)));
    *p = q;
    *perr = dr_bound_up3(dr_scale(an, k));
}

/* dr_plane_t_error's bound on the error of d - n.o, which rays of one
 * origin and origin error share (dr_plane_bundle). */
static double numerator_error(durer_vec3 an, double d, const dr_ray *r)
{
    return dr_gamma(4) * (fabs(d) + dr_dot(an, dr_abs3(r->o))) + (1 + dr_gamma(2)) * dr_dot(an, r->oerr);
}

static double t_error(durer_vec3 n, durer_vec3 an, double enum_, const dr_ray *r, double t)
{
    double den = dr_dot(n, r->d), eden = dr_gamma(3) * dr_dot(an, dr_abs3(r->d));
    if (!(fabs(den) > eden)) return INFINITY;
    return dr_bound_up((enum_ + fabs(t) * eden) / (fabs(den) - eden) + dr_gamma(1) * fabs(t));
}

double dr_plane_t_error(durer_vec3 n, double d, const dr_ray *r, double t)
{
    durer_vec3 an = dr_abs3(n);
    return t_error(n, an, numerator_error(an, d, r), r, t);
}

int dr_plane_surely_beyond(durer_vec3 n, double d, const dr_ray *r, double t, double tmin)
{
    return !(tmin > -INFINITY) || t > tmin + dr_plane_t_error(n, d, r, t);
}

static int plane_intersect(const durer_scene *s, const dr_object *o, const dr_ray *r, double tmin, double tmax,
                           dr_hit *h)
{
    const dr_plane *p = &o->u.plane;
    double denom = dr_dot(p->n, r->d), t;
    (void)s;
    if (denom == 0) return 0; /* parallel, even when lying in the plane */
    t = (p->d - dr_dot(p->n, r->o)) / denom;
    if (!(t > tmin && t < tmax) || !dr_plane_surely_beyond(p->n, p->d, r, t, tmin)) return 0;
    h->t = t;
    h->n = p->n;
    h->u = h->v = 0;
    h->prim = 0;
    return 1;
}

#if DURER_FEATURE_RENDER
/* plane_intersect on each ray of mask `rays` (ray i's hit in h[i], the
 * rays that hit in *hits), by its operations, so with its answers to the
 * bit; d - n.o and its error bound are computed once for rays of one
 * origin and origin error (a perspective camera's). */
int dr_plane_bundle(const durer_scene *s, const dr_object *o, uint64_t rays, const dr_ray *r, const double *tmin,
                    const double *tmax, dr_hit *h, uint64_t *hits)
{
    const dr_plane *p = &o->u.plane;
    durer_vec3 an = dr_abs3(p->n), of, oerr; /* num and enum_ are of origin of, error oerr */
    double num = 0, enum_ = 0;
    int ready = 0;
    (void)s;
    *hits = 0;
    while (rays) {
        int i = dr_lowest_bit64(rays);
        const dr_ray *ri = &r[i];
        double denom = dr_dot(p->n, ri->d), t;
        rays &= rays - 1;
        if (denom == 0) continue; /* parallel, even when lying in the plane */
        if (!ready || !dr_same_bits3(ri->o, of) || !dr_same_bits3(ri->oerr, oerr)) {
            num = p->d - dr_dot(p->n, ri->o);
            enum_ = numerator_error(an, p->d, ri);
            of = ri->o;
            oerr = ri->oerr;
            ready = 1;
        }
        t = num / denom;
        if (!(t > tmin[i] && t < tmax[i])) continue;
        if (tmin[i] > -INFINITY && !(t > tmin[i] + t_error(p->n, an, enum_, ri, t))) continue; /* dr_plane_surely_beyond */
        h[i].t = t;
        h[i].n = p->n;
        h[i].u = h[i].v = 0;
        h[i].prim = 0;
        *hits |= (uint64_t)1 << i;
    }
    return 1;
}
#endif

/* The half-space n.P < d along the line: a half-line, all of it, or nothing. */
static int plane_spans(const durer_scene *s, const dr_object *o, const dr_ray *r, dr_span_list *out)
{
    const dr_plane *p = &o->u.plane;
    double denom = dr_dot(p->n, r->d), side = dr_dot(p->n, r->o) - p->d;
    dr_span span;
    span.in.n = span.out.n = p->n;
    span.in.leaf = span.out.leaf = dr_object_id(s, o);
    span.in.t = -INFINITY;
    span.out.t = INFINITY;
    span.in.p = span.out.p = span.in.perr = span.out.perr = dr_v3(INFINITY, INFINITY, INFINITY); /* unbounded ends */
    span.in.terr = span.out.terr = 0;
    if (denom == 0) {
        if (!(side < 0)) return 0;
    } else if (denom < 0) {
        span.in.t = -side / denom; /* entering */
        span.in.terr = dr_plane_t_error(p->n, p->d, r, span.in.t);
        dr_plane_surface(p->n, p->d, r, span.in.t, &span.in.p, &span.in.perr);
    } else {
        span.out.t = -side / denom; /* leaving */
        span.out.terr = dr_plane_t_error(p->n, p->d, r, span.out.t);
        dr_plane_surface(p->n, p->d, r, span.out.t, &span.out.p, &span.out.perr);
    }
    return dr_spans_push(out, &span);
}

static void plane_describe(const dr_object *o, durer_object_info *info)
{
    info->u.plane.normal = o->u.plane.n;
    info->u.plane.offset = o->u.plane.d;
}

static void plane_hit_surface(const durer_scene *s, const dr_object *o, const dr_ray *r, dr_hit *h)
{
    (void)s;
    dr_plane_surface(o->u.plane.n, o->u.plane.d, r, h->t, &h->p, &h->perr);
}

const dr_shape_ops dr_plane_ops = {"plane", plane_intersect, DR_SPANS(plane_spans), NULL, NULL, plane_describe, plane_hit_surface};
