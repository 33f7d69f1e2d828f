/* parallelepiped.c -- a box under an affine map as six world planes, two
 * per box axis (the lecture's Option 1).  The slab test is made in the
 * box's own frame, where the slabs are 0..extent: the world origin's box
 * coordinates row[k].(o - corner) are measured from a world corner of the
 * box, not from the world origin, so that a box far from the origin does
 * not lose its size to the rounding of its position.  Conventions as box.c
 * (the robust method): the closed box is the solid, a direction component
 * of zero is decided by the origin alone, an origin inside hits the exit. */
#include "bounds.h"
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

int dr_parallelepiped_intersect(const dr_parallelepiped *p, const dr_ray *r, double tmin, double tmax, dr_hit *h)
{
    int e, k, a0 = -1, a1 = -1;
    durer_vec3 d = dr_unit_pow2(r->d, &e), f = dr_sub(r->o, p->corner); /* t = t' 2^-e */
    double t0 = -INFINITY, t1 = INFINITY, v[3], sign;
    for (k = 0; k < 3; k++) {
        double s = dr_dot(p->row[k], f), tn, tf;
        v[k] = dr_dot(p->row[k], d);
        if (v[k] == 0) {
            if (!(s >= 0 && s <= p->extent[k])) return 0;
            continue;
        }
        tn = -s / v[k];
        tf = (p->extent[k] - s) / v[k];
        if (v[k] < 0) {
            double x = tn;
            tn = tf;
            tf = x;
        }
        if (tn > t0) {
            t0 = tn;
            a0 = k;
        }
        if (tf < t1) {
            t1 = tf;
            a1 = k;
        }
    }
    if (!(t0 <= t1)) return 0;
    t0 = ldexp(t0, -e);
    t1 = ldexp(t1, -e);
    if (a0 >= 0 && t0 > tmin && t0 < tmax) {
        h->t = t0;
        k = a0;
        sign = v[k] > 0 ? -1 : 1; /* entering through the face d points into */
    } else if (a1 >= 0 && t1 > tmin && t1 < tmax) {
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
