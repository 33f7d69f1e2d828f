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

int dr_parallelepiped_intersect(const dr_parallelepiped *p, const dr_ray *r, double tmin, double tmax, dr_hit *h)
{
    int e, k, a0 = -1, a1 = -1;
    durer_vec3 d = dr_unit_pow2(r->d, &e), f = dr_sub(r->o, p->corner); /* t = t' 2^-e */
    double t0 = -INFINITY, t1 = INFINITY, v[3], sign, n0 = 0, n1 = 0; /* n0, n1: the numerators of t0, t1 */
    for (k = 0; k < 3; k++) {
        double s = dr_dot(p->row[k], f), tn, tf, nn = -s, nf = p->extent[k] - s;
        v[k] = dr_dot(p->row[k], d);
        if (v[k] == 0) {
            if (!(s >= 0 && s <= p->extent[k])) return 0;
            continue;
        }
        tn = nn / v[k];
        tf = nf / v[k];
        if (v[k] < 0) {
            double x = tn;
            tn = tf;
            tf = x;
            x = nn, nn = nf, nf = x;
        }
        if (tn > t0) {
            t0 = tn;
            a0 = k;
            n0 = nn;
        }
        if (tf < t1) {
            t1 = tf;
            a1 = k;
            n1 = nf;
        }
    }
    if (!(t0 <= t1)) return 0;
    t0 = ldexp(t0, -e);
    t1 = ldexp(t1, -e);
    if (a0 >= 0 && t0 > tmin && t0 < tmax && slab_t_beyond(p, r, f, d, e, a0, n0, v[a0], t0, tmin)) {
        h->t = t0;
        k = a0;
        sign = v[k] > 0 ? -1 : 1; /* entering through the face d points into */
    } else if (a1 >= 0 && t1 > tmin && t1 < tmax && slab_t_beyond(p, r, f, d, e, a1, n1, v[a1], t1, tmin)) {
        h->t = t1;
        k = a1;
        sign = v[k] > 0 ? 1 : -1;
    } else {
        return 0;
    }
    h->n = dr_scale(p->row[k], sign);
    h->u = h->v = 0;
    h->prim = 0;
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
