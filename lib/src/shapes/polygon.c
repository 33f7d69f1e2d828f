/* polygon.c -- planar polygons, convex or not: the support plane, then the
 * even-odd rule in 2D with the normal's dominant axis dropped. */
#include "bounds.h"
#include "memory.h"
#include "ray.h"
#include "scene.h"
#include "shapes/shape.h"
#include "vec.h"

#include <float.h>
#include <string.h>

/* Newell's normal about the centroid c: the sum of (v_i - c) x (v_i+1 - c),
 * twice the area vector, following the vertex order. */
static durer_vec3 newell_normal(const durer_vec3 *v, size_t n, durer_vec3 c)
{
    durer_vec3 sum = dr_v3(0, 0, 0);
    size_t i;
    for (i = 0; i < n; i++) sum = dr_add(sum, dr_cross(dr_sub(v[i], c), dr_sub(v[(i + 1) % n], c)));
    return sum;
}

/* Check the vertices and fill p (all but the vertex copy); `size` is the
 * diagonal of their bounds. */
static durer_status polygon_plane(durer_scene *s, const durer_vec3 *v, size_t n, dr_polygon *p, durer_box *box)
{
    durer_vec3 c = dr_v3(0, 0, 0), nn;
    double size, len, ax, ay, az, worst_off;
    size_t i, worst;
    *box = dr_box_empty();
    for (i = 0; i < n; i++) {
        if (!dr_finite3(v[i]))
            return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "polygon: vertex %lu (%g, %g, %g) is not finite",
                            (unsigned long)i, v[i].x, v[i].y, v[i].z);
        dr_box_grow(box, v[i]);
        c = dr_add(c, v[i]);
    }
    c = dr_scale(c, 1.0 / (double)n);
    size = dr_length(dr_sub(box->max, box->min));
    nn = newell_normal(v, n, c);
    len = dr_length(nn);
    /* Twice the area within rounding of zero against the size squared. */
    if (!(len > 8 * DBL_EPSILON * size * size) || !isfinite(len))
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT,
                        "polygon: degenerate (collinear vertices or zero enclosed area) over %lu vertices",
                        (unsigned long)n);
    p->normal = dr_scale(nn, 1.0 / len);
    p->d = dr_dot(p->normal, c);
    for (i = 0, worst = 0, worst_off = 0; i < n; i++) {
        double off = fabs(dr_dot(p->normal, dr_sub(v[i], c)));
        if (off > worst_off) {
            worst = i;
            worst_off = off;
        }
    }
    if (worst_off > 1e-9 * size)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT,
                        "polygon: not coplanar: vertex %lu is %g off the mean plane, more than 1e-9 of the size %g",
                        (unsigned long)worst, worst_off, size);
    ax = fabs(p->normal.x), ay = fabs(p->normal.y), az = fabs(p->normal.z);
    p->drop = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
    return DURER_OK;
}

durer_status dr_polygon_make(durer_scene *s, dr_object *o, const durer_vec3 *v, size_t n)
{
    dr_polygon p;
    durer_box box;
    durer_status st;
    if (!v) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "polygon: vertex array is NULL");
    if (n < 3)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "polygon: needs at least 3 vertices, got %lu",
                        (unsigned long)n);
    if (n > DURER_MAX_POLYGON_VERTICES)
        return dr_error(s, DURER_ERROR_LIMIT, "polygon: %lu vertices, more than the limit of %lu", (unsigned long)n,
                        (unsigned long)DURER_MAX_POLYGON_VERTICES);
    st = polygon_plane(s, v, n, &p, &box);
    if (st != DURER_OK) return st;
    p.v = (durer_vec3 *)dr_alloc_array(s, n, sizeof *p.v);
    if (!p.v) return DURER_ERROR_OUT_OF_MEMORY;
    memcpy(p.v, v, n * sizeof *p.v);
    p.n = n;
    o->u.poly = p;
    o->bounds = box;
    return DURER_OK;
}

/* Even-odd rule (Franklin's crossing test): count the edges crossed by the
 * half-line from (px, py) toward +x; half-open in y, so a vertex on the line
 * is counted once. */
static int inside_even_odd(const dr_polygon *p, double px, double py, int i, int j)
{
    int in = 0;
    size_t a, b;
    for (a = 0, b = p->n - 1; a < p->n; b = a++) {
        double xa = dr_axis(p->v[a], i), ya = dr_axis(p->v[a], j);
        double xb = dr_axis(p->v[b], i), yb = dr_axis(p->v[b], j);
        if ((ya > py) != (yb > py) && px < (xb - xa) * (py - ya) / (yb - ya) + xa) in = !in;
    }
    return in;
}

static int polygon_intersect(const durer_scene *s, const dr_object *o, const dr_ray *r, double tmin, double tmax,
                             dr_hit *h)
{
    const dr_polygon *p = &o->u.poly;
    double denom = dr_dot(p->normal, r->d), t;
    int i = (p->drop + 1) % 3, j = (p->drop + 2) % 3;
    durer_vec3 q;
    (void)s;
    if (denom == 0) return 0;
    t = (p->d - dr_dot(p->normal, r->o)) / denom;
    if (!(t > tmin && t < tmax) || !dr_plane_surely_beyond(p->normal, p->d, r, t, tmin)) return 0;
    q = dr_add(r->o, dr_scale(r->d, t));
    if (!inside_even_odd(p, dr_axis(q, i), dr_axis(q, j), i, j)) return 0;
    h->t = t;
    h->n = p->normal;
    h->u = h->v = 0;
    h->prim = 0;
    return 1;
}

static void polygon_release(durer_scene *s, dr_object *o)
{
    dr_free(s, o->u.poly.v, o->u.poly.n * sizeof *o->u.poly.v);
    o->u.poly.v = NULL;
    o->u.poly.n = 0;
}

static void polygon_describe(const dr_object *o, durer_object_info *info)
{
    info->u.polygon.vertices = o->u.poly.v;
    info->u.polygon.count = o->u.poly.n;
}

static void polygon_hit_surface(const durer_scene *s, const dr_object *o, const dr_ray *r, dr_hit *h)
{
    (void)s;
    dr_plane_surface(o->u.poly.normal, o->u.poly.d, r, h->t, &h->p, &h->perr);
}

const dr_shape_ops dr_polygon_ops = {"polygon",        polygon_intersect, NULL, NULL, polygon_release,
                                     polygon_describe, polygon_hit_surface};
