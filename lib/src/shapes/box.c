/* box.c -- axis-aligned boxes by slabs: the entry and exit of the line
 * through the three pairs of planes.  The closed box is the solid; the hit
 * is the slab entered, or the slab left when the origin is inside. */
#include "memory.h"
#include "error_bound.h"
#include "ray.h"
#include "scene.h"
#include "shapes/shape.h"
#include "vec.h"

durer_status dr_box_make(durer_scene *s, dr_object *o, durer_vec3 lo, durer_vec3 hi)
{
    if (!dr_finite3(lo) || !dr_finite3(hi))
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "box: corners (%g, %g, %g) and (%g, %g, %g) must be finite",
                        lo.x, lo.y, lo.z, hi.x, hi.y, hi.z);
    if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z))
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT,
                        "box: min (%g, %g, %g) must be < max (%g, %g, %g) on every axis", lo.x, lo.y, lo.z, hi.x, hi.y,
                        hi.z);
    o->u.box.lo = lo;
    o->u.box.hi = hi;
    o->bounds.min = lo;
    o->bounds.max = hi;
    return DURER_OK;
}

/* Where the line o + t d is inside the closed box (empty when t0 > t1),
 * and the axes of the entry and exit slabs (-1 while unbounded). */
typedef struct slab_range {
    double t0, t1;
    int a0, a1;
} slab_range;

/* One axis k: the t range [*tn, *tf] inside the slab lo..hi, or 0 when the
 * line is never inside it. */
typedef int (*slab_fn)(const dr_ray *r, int k, double lo, double hi, double *tn, double *tf);

/* Robust: a zero direction component is decided by the origin alone (inside
 * the closed slab or never), so 0 * inf never makes a NaN; where 1/d
 * overflowed or is subnormal (tiny or huge d) it divides instead. */
static int slab_robust(const dr_ray *r, int k, double lo, double hi, double *tn, double *tf)
{
    double o = dr_axis(r->o, k), d = dr_axis(r->d, k), inv = dr_axis(r->inv_d, k);
    if (d == 0) {
        *tn = -INFINITY;
        *tf = INFINITY;
        return o >= lo && o <= hi;
    }
    if (isnormal(inv)) {
        *tn = (lo - o) * inv;
        *tf = (hi - o) * inv;
    } else {
        *tn = (lo - o) / d;
        *tf = (hi - o) / d;
    }
    if (d < 0) {
        double x = *tn;
        *tn = *tf;
        *tf = x;
    }
    return 1;
}

/* The lecture's code as written: divide and swap.  An origin on a slab
 * plane with a zero direction component makes 0/0 = NaN, which the
 * comparisons then drop or keep depending on the sign of the zero. */
static int slab_lecture(const dr_ray *r, int k, double lo, double hi, double *tn, double *tf)
{
    double o = dr_axis(r->o, k), d = dr_axis(r->d, k);
    *tn = (lo - o) / d;
    *tf = (hi - o) / d;
    if (*tn > *tf) {
        double x = *tn;
        *tn = *tf;
        *tf = x;
    }
    return 1;
}

/* Keep the largest near and the smallest far t over the three slabs (a NaN
 * never wins a comparison, so it is dropped).  0 when a slab is missed. */
static int slabs(slab_fn slab, const dr_ray *r, durer_vec3 lo, durer_vec3 hi, slab_range *g)
{
    int k;
    g->t0 = -INFINITY;
    g->t1 = INFINITY;
    g->a0 = g->a1 = -1;
    for (k = 0; k < 3; k++) {
        double tn, tf;
        if (!slab(r, k, dr_axis(lo, k), dr_axis(hi, k), &tn, &tf)) return 0;
        if (tn > g->t0) {
            g->t0 = tn;
            g->a0 = k;
        }
        if (tf < g->t1) {
            g->t1 = tf;
            g->a1 = k;
        }
    }
    return 1;
}

/* Outward normal of the slab on `axis` crossed by direction d: entering
 * (sign -1) through the face d points into, leaving (+1) the other one. */
static durer_vec3 slab_normal(const dr_ray *r, int axis, double sign)
{
    double s = dr_axis(r->d, axis) > 0 ? sign : -sign;
    return dr_v3(axis == 0 ? s : 0, axis == 1 ? s : 0, axis == 2 ? s : 0);
}

/* The point o + t d with its coordinate on the face's axis set to the
 * face's plane, lo or hi as the outward normal says: exactly on that face's
 * plane, and it is p itself (perr 0); the published bound then adds
 * |o + t d - p|, the distance off the face. */
static void box_surface(const dr_aabb *b, const dr_ray *r, double t, durer_vec3 n, durer_vec3 *p, durer_vec3 *perr)
{
    durer_vec3 q = dr_add(r->o, dr_scale(r->d, t));
    if (n.x != 0) q.x = n.x < 0 ? b->lo.x : b->hi.x;
    else if (n.y != 0) q.y = n.y < 0 ? b->lo.y : b->hi.y;
    else q.z = n.z < 0 ? b->lo.z : b->hi.z;
    *p = q;
    *perr = dr_v3(0, 0, 0);
}

static int box_slabs(const durer_scene *s, const dr_aabb *b, const dr_ray *r, slab_range *g)
{
    slab_fn slab = DR_METHOD(s->methods.box, DURER_BOX_ROBUST) == DURER_BOX_LECTURE ? slab_lecture : slab_robust;
    return slabs(slab, r, b->lo, b->hi, g) && g->t0 <= g->t1;
}

/* A slab's t on axis k, (lo - o) times 1/d (or over d), is within gamma(3)
 * |t| of the one of the exact o (its sign is exact), and the origin's own
 * error moves that by oerr[k] / |d[k]|: t is surely beyond tmin when beyond
 * it by the sum. */
static double slab_t_error(const dr_ray *r, int k, double t)
{
    double e = dr_axis(r->oerr, k);
    return dr_gamma(3) * fabs(t) + (e != 0 ? dr_bound_up(e / fabs(dr_axis(r->d, k))) : 0);
}
static int slab_t_beyond(const dr_ray *r, int k, double t, double tmin)
{
    return k >= 0 && t > tmin + slab_t_error(r, k, t);
}

static int box_intersect(const durer_scene *s, const dr_object *o, const dr_ray *r, double tmin, double tmax, dr_hit *h)
{
    slab_range g;
    if (!box_slabs(s, &o->u.box, r, &g)) return 0;
    if (slab_t_beyond(r, g.a0, g.t0, tmin) && g.t0 < tmax) {
        h->t = g.t0;
        h->n = slab_normal(r, g.a0, -1);
    } else if (slab_t_beyond(r, g.a1, g.t1, tmin) && g.t1 < tmax) {
        h->t = g.t1;
        h->n = slab_normal(r, g.a1, 1);
    } else {
        return 0;
    }
    h->u = h->v = 0;
    h->prim = 0;
    return 1;
}

static int box_spans(const durer_scene *s, const dr_object *o, const dr_ray *r, dr_span_list *out)
{
    slab_range g;
    dr_span span;
    if (!box_slabs(s, &o->u.box, r, &g) || g.a0 < 0 || g.a1 < 0) return 0;
    span.in.t = g.t0;
    span.in.n = slab_normal(r, g.a0, -1);
    span.out.t = g.t1;
    span.out.n = slab_normal(r, g.a1, 1);
    span.in.leaf = span.out.leaf = dr_object_id(s, o);
    box_surface(&o->u.box, r, g.t0, span.in.n, &span.in.p, &span.in.perr);
    box_surface(&o->u.box, r, g.t1, span.out.n, &span.out.p, &span.out.perr);
    span.in.terr = slab_t_error(r, g.a0, g.t0);
    span.out.terr = slab_t_error(r, g.a1, g.t1);
    return dr_spans_push(out, &span);
}

static void box_describe(const dr_object *o, durer_object_info *info)
{
    info->u.box.min = o->u.box.lo;
    info->u.box.max = o->u.box.hi;
}

static void box_hit_surface(const durer_scene *s, const dr_object *o, const dr_ray *r, dr_hit *h)
{
    (void)s;
    box_surface(&o->u.box, r, h->t, h->n, &h->p, &h->perr);
}

const dr_shape_ops dr_box_ops = {"box", box_intersect, DR_SPANS(box_spans), NULL, NULL, box_describe, box_hit_surface};
