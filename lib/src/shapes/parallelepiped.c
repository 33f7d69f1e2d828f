/* parallelepiped.c -- a box under an affine map as six world planes, two
 * per box axis (the lecture's Option 1).  The slab test is made in the
 * box's own frame, where the slabs are 0..extent: the world origin's box
 * coordinates row[k].(o - corner) are measured from a world corner of the
 * box, not from the world origin, so that a box far from the origin does
 * not lose its size to the rounding of its position.  Conventions as box.c
 * (the robust method): the closed box is the solid, a direction component
 * of zero is decided by the origin alone, an origin inside hits the exit. */
#include "bounds.h"
#include "error_bound.h"
#include "matrix.h"
#include "shapes/world_shapes.h"
#include "vec.h"

#include <math.h>

int dr_parallelepiped_make(dr_parallelepiped *p, durer_box *bounds, const dr_aabb *b, const double m[16],
                           const double inv[16])
{
    durer_box local;
    int k;
    p->corner = dr_mat_point(m, b->lo);
    for (k = 0; k < 3; k++) p->row[k] = dr_v3(inv[4 * k], inv[4 * k + 1], inv[4 * k + 2]);
    p->extent[0] = b->hi.x - b->lo.x;
    p->extent[1] = b->hi.y - b->lo.y;
    p->extent[2] = b->hi.z - b->lo.z;
    local.min = b->lo;
    local.max = b->hi;
    *bounds = dr_mat_box(m, local); /* the eight corners, widened */
    for (k = 0; k < 3; k++)
        if (!dr_finite3(p->row[k]) || !isfinite(p->extent[k]) || !(p->extent[k] > 0)) return 0;
    return dr_finite3(p->corner) && dr_box_is_finite(bounds);
}

/* A slab's t, (X - s) / v with s = row.f, v = row.d and X = 0 or the
 * extent (f = o - corner, in the kernel's units: t' = t 2^e), against the
 * exact t* = (X - s*) / v* of the stored planes and the exact origin: f is
 * within gamma(1) |f| plus the origin's own error, s then within
 * gamma(4) |row|.|f| + (1 + gamma(1)) |row|.oerr, X - s one more rounding
 * (gamma(1) of it), v within gamma(3) |row|.|d|; |N/v - N* / v*| <= (eN +
 * |N/v| ev) / (|v| - ev), and the division gamma(1) |t|.  +inf when v
 * cannot be told from 0 (a face seen edge-on). */
static double slab_t_error(const dr_parallelepiped *p, const dr_ray *r, durer_vec3 f, durer_vec3 d, int k, double num,
                           double v, double t)
{
    durer_vec3 ar = dr_abs3(p->row[k]);
    double es = dr_gamma(4) * dr_dot(ar, dr_abs3(f)) + (1 + dr_gamma(1)) * dr_dot(ar, r->oerr);
    double en = dr_gamma(1) * fabs(num) + es, ev = dr_gamma(3) * dr_dot(ar, dr_abs3(d));
    if (!(fabs(v) > ev)) return INFINITY;
    return dr_bound_up((en + fabs(t) * (1 + dr_gamma(1)) * ev) / (fabs(v) - ev) + dr_gamma(1) * fabs(t));
}

/* t, found on slab k, surely beyond tmin (world units; t' = t 2^e is the
 * kernel's): by more than its error bound. */
static int slab_t_beyond(const dr_parallelepiped *p, const dr_ray *r, durer_vec3 f, durer_vec3 d, int e, int k,
                         double num, double v, double t, double tmin)
{
    if (!(tmin > -INFINITY)) return 1;
    return t - ldexp(slab_t_error(p, r, f, d, k, num, v, ldexp(t, e)), -e) > tmin;
}

/* Where the line is inside the slabs, t0 <= t1 (world t), on the axes a0
 * and a1 (-1 while unbounded), with what their bounds need. */
typedef struct slab_line {
    int e, a0, a1;   /* t = t' 2^-e */
    durer_vec3 d, f; /* d 2^-e, o - corner */
    double t0, t1, n0, n1, v[3]; /* n0, n1: the numerators of t0, t1 (kernel's units); v: row.d */
} slab_line;

static int slab_range(const dr_parallelepiped *p, const dr_ray *r, slab_line *l)
{
    int k;
    l->d = dr_unit_pow2(r->d, &l->e);
    l->f = dr_sub(r->o, p->corner);
    l->t0 = -INFINITY, l->t1 = INFINITY, l->a0 = l->a1 = -1, l->n0 = l->n1 = 0;
    for (k = 0; k < 3; k++) {
        double s = dr_dot(p->row[k], l->f), tn, tf, nn = -s, nf = p->extent[k] - s, v;
        v = l->v[k] = dr_dot(p->row[k], l->d);
        if (v == 0) {
            if (!(s >= 0 && s <= p->extent[k])) return 0;
            continue;
        }
        tn = nn / v;
        tf = nf / v;
        if (v < 0) {
            double x = tn;
            tn = tf;
            tf = x;
            x = nn, nn = nf, nf = x;
        }
        if (tn > l->t0) l->t0 = tn, l->a0 = k, l->n0 = nn;
        if (tf < l->t1) l->t1 = tf, l->a1 = k, l->n1 = nf;
    }
    if (!(l->t0 <= l->t1)) return 0;
    l->t0 = ldexp(l->t0, -l->e);
    l->t1 = ldexp(l->t1, -l->e);
    return 1;
}

/* The outward normal of the slab on axis k: entering (sign -1) through
 * the face d points into, leaving (+1) the other one. */
static durer_vec3 slab_normal(const dr_parallelepiped *p, const slab_line *l, int k, double sign)
{
    return dr_scale(p->row[k], l->v[k] > 0 ? sign : -sign);
}

int dr_parallelepiped_intersect(const dr_parallelepiped *p, const dr_ray *r, double tmin, double tmax, dr_hit *h)
{
    slab_line l;
    if (!slab_range(p, r, &l)) return 0;
    if (l.a0 >= 0 && l.t0 > tmin && l.t0 < tmax && slab_t_beyond(p, r, l.f, l.d, l.e, l.a0, l.n0, l.v[l.a0], l.t0, tmin)) {
        h->t = l.t0;
        h->n = slab_normal(p, &l, l.a0, -1);
    } else if (l.a1 >= 0 && l.t1 > tmin && l.t1 < tmax &&
               slab_t_beyond(p, r, l.f, l.d, l.e, l.a1, l.n1, l.v[l.a1], l.t1, tmin)) {
        h->t = l.t1;
        h->n = slab_normal(p, &l, l.a1, 1);
    } else {
        return 0;
    }
    h->u = h->v = 0;
    h->prim = 0;
    return 1;
}

int dr_parallelepiped_span(const dr_parallelepiped *p, const dr_ray *r, dr_span *span)
{
    slab_line l;
    if (!slab_range(p, r, &l) || l.a0 < 0 || l.a1 < 0) return 0;
    span->in.t = l.t0;
    span->out.t = l.t1;
    span->in.n = slab_normal(p, &l, l.a0, -1);
    span->out.n = slab_normal(p, &l, l.a1, 1);
    span->in.terr = ldexp(slab_t_error(p, r, l.f, l.d, l.a0, l.n0, l.v[l.a0], ldexp(l.t0, l.e)), -l.e);
    span->out.terr = ldexp(slab_t_error(p, r, l.f, l.d, l.a1, l.n1, l.v[l.a1], ldexp(l.t1, l.e)), -l.e);
    span->in.terr = dr_bound_up(span->in.terr), span->out.terr = dr_bound_up(span->out.terr);
    dr_parallelepiped_surface(p, r, l.t0, span->in.n, &span->in.p, &span->in.perr);
    dr_parallelepiped_surface(p, r, l.t1, span->out.n, &span->out.p, &span->out.perr);
    return 1;
}

/* The point p = o + t d itself, and the distance to the face's plane
 * row.(x - corner) = X (X = extent where the outward normal is +row, else
 * 0) as the bound (plane.c's foot, measured from the corner so that a box
 * far from the origin keeps its size): with g = p - corner (within
 * gamma(1) |g|) and s = row.g - X computed, |s*| <= (1 + gamma(1)) |s| +
 * gamma(4) |row|.|g|, and the foot p - s* row / row.row is exactly on the
 * plane, |row_k| |s*| / row.row away on axis k.  Like box.c's, a point on
 * the face's plane, at most the bound past the face's edge. */
void dr_parallelepiped_surface(const dr_parallelepiped *p, const dr_ray *r, double t, durer_vec3 n, durer_vec3 *pt,
                               durer_vec3 *perr)
{
    durer_vec3 q = dr_add(r->o, dr_scale(r->d, t)), g = dr_sub(q, p->corner), row, ar;
    double x, s, es;
    int k;
    for (k = 0; k < 2; k++)
        if (n.x == p->row[k].x && n.y == p->row[k].y && n.z == p->row[k].z) break;
        else if (n.x == -p->row[k].x && n.y == -p->row[k].y && n.z == -p->row[k].z) break;
    row = p->row[k];
    x = dr_dot(n, row) > 0 ? p->extent[k] : 0;
    ar = dr_abs3(row);
    s = dr_dot(row, g) - x;
    es = (1 + dr_gamma(1)) * fabs(s) + dr_gamma(4) * dr_dot(ar, dr_abs3(g));
    *pt = q;
    *perr = dr_bound_up3(dr_scale(ar, es / (dr_dot(row, row) * (1 - dr_gamma(3)))));
}
