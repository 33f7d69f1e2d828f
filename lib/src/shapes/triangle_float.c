/* triangle_float.c -- the four ray/triangle methods in single precision
 * (DURER_PRECISION_FLOAT), for the accuracy lab's speed/accuracy trade-off
 * (docs/accuracy.md).  Reached from triangle.c's one precision branch; the
 * formulas are triangle.c's, the arithmetic float. */
#include "shapes/float_kernels.h"

/* Watertight (Woop, Benthin & Wald, JCGT 2013) as the paper writes it for
 * float: shear to ray space, three edge functions, and when any of them is
 * exactly 0 all three are recomputed in double (products of floats are exact
 * in double, so the signs then are too). */
static int tri_watertight_f(const dr_ray *r, const dr_rayf *fr, dr_vec3f v0, dr_vec3f v1, dr_vec3f v2, float *t,
                            float *u, float *v)
{
    int kx = r->kx, ky = r->ky, kz = r->kz;
    float dz = dr_f3_axis(fr->d, kz), sx = dr_f3_axis(fr->d, kx) / dz, sy = dr_f3_axis(fr->d, ky) / dz;
    float sz = 1.0f / dz;
    dr_vec3f a = dr_f3_sub(v0, fr->o), b = dr_f3_sub(v1, fr->o), c = dr_f3_sub(v2, fr->o);
    float az = dr_f3_axis(a, kz), bz = dr_f3_axis(b, kz), cz = dr_f3_axis(c, kz);
    float ax = dr_f3_axis(a, kx) - sx * az, ay = dr_f3_axis(a, ky) - sy * az;
    float bx = dr_f3_axis(b, kx) - sx * bz, by = dr_f3_axis(b, ky) - sy * bz;
    float cx = dr_f3_axis(c, kx) - sx * cz, cy = dr_f3_axis(c, ky) - sy * cz;
    float eu = cx * by - cy * bx, ev = ax * cy - ay * cx, ew = bx * ay - by * ax, det;
    if (eu == 0 || ev == 0 || ew == 0) {
        eu = (float)((double)cx * by - (double)cy * bx);
        ev = (float)((double)ax * cy - (double)ay * cx);
        ew = (float)((double)bx * ay - (double)by * ax);
    }
    if ((eu < 0 || ev < 0 || ew < 0) && (eu > 0 || ev > 0 || ew > 0)) return 0;
    det = eu + ev + ew;
    if (det == 0) return 0;
    *t = (eu * (sz * az) + ev * (sz * bz) + ew * (sz * cz)) / det;
    *u = ev / det;
    *v = ew / det;
    return 1;
}

/* Moller & Trumbore 1997, without culling and without an epsilon. */
static int tri_moller_trumbore_f(const dr_rayf *fr, dr_vec3f v0, dr_vec3f v1, dr_vec3f v2, float *t, float *u,
                                 float *v)
{
    dr_vec3f e1 = dr_f3_sub(v1, v0), e2 = dr_f3_sub(v2, v0), p = dr_f3_cross(fr->d, e2), sv, q;
    float det = dr_f3_dot(e1, p), inv, uu, vv;
    if (det == 0) return 0;
    inv = 1.0f / det;
    sv = dr_f3_sub(fr->o, v0);
    uu = dr_f3_dot(sv, p) * inv;
    if (!(uu >= 0 && uu <= 1)) return 0; /* a NaN is a miss */
    q = dr_f3_cross(sv, e1);
    vv = dr_f3_dot(fr->d, q) * inv;
    if (!(vv >= 0 && uu + vv <= 1)) return 0;
    *t = dr_f3_dot(e2, q) * inv;
    *u = uu;
    *v = vv;
    return 1;
}

/* The support plane n.P = n.v0, n = (v1-v0)x(v2-v0): t and the point. */
static int support_plane_f(const dr_rayf *fr, dr_vec3f v0, dr_vec3f v1, dr_vec3f v2, dr_vec3f *n, float *t,
                           dr_vec3f *p)
{
    float denom;
    *n = dr_f3_cross(dr_f3_sub(v1, v0), dr_f3_sub(v2, v0));
    denom = dr_f3_dot(*n, fr->d);
    if (denom == 0) return 0;
    *t = dr_f3_dot(*n, dr_f3_sub(v0, fr->o)) / denom;
    *p = dr_f3_add(fr->o, dr_f3_scale(fr->d, *t));
    return 1;
}

/* Support plane, then P must lie left of every edge seen along n. */
static int tri_plane_edges_f(const dr_rayf *fr, dr_vec3f v0, dr_vec3f v1, dr_vec3f v2, float *t, float *u, float *v)
{
    dr_vec3f n, p;
    float w0, w1, w2, nn;
    if (!support_plane_f(fr, v0, v1, v2, &n, t, &p)) return 0;
    w0 = dr_f3_dot(n, dr_f3_cross(dr_f3_sub(v2, v1), dr_f3_sub(p, v1)));
    w1 = dr_f3_dot(n, dr_f3_cross(dr_f3_sub(v0, v2), dr_f3_sub(p, v2)));
    w2 = dr_f3_dot(n, dr_f3_cross(dr_f3_sub(v1, v0), dr_f3_sub(p, v0)));
    if (!(w0 >= 0 && w1 >= 0 && w2 >= 0)) return 0; /* a NaN is a miss */
    nn = dr_f3_dot(n, n);
    *u = w1 / nn;
    *v = w2 / nn;
    return 1;
}

/* Support plane, then drop n's dominant axis and test inclusion in 2D. */
static int tri_project_2d_f(const dr_rayf *fr, dr_vec3f v0, dr_vec3f v1, dr_vec3f v2, float *t, float *u, float *v)
{
    dr_vec3f n, p;
    float ax, ay, bx, by, cx, cy, px, py, area, w0, w1, w2;
    int k, i, j;
    if (!support_plane_f(fr, v0, v1, v2, &n, t, &p)) return 0;
    k = fabsf(n.x) > fabsf(n.y) ? (fabsf(n.x) > fabsf(n.z) ? 0 : 2) : (fabsf(n.y) > fabsf(n.z) ? 1 : 2);
    i = (k + 1) % 3;
    j = (k + 2) % 3;
    ax = dr_f3_axis(v0, i), ay = dr_f3_axis(v0, j), bx = dr_f3_axis(v1, i), by = dr_f3_axis(v1, j);
    cx = dr_f3_axis(v2, i), cy = dr_f3_axis(v2, j), px = dr_f3_axis(p, i), py = dr_f3_axis(p, j);
    area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    w0 = (cx - bx) * (py - by) - (cy - by) * (px - bx);
    w1 = (ax - cx) * (py - cy) - (ay - cy) * (px - cx);
    w2 = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
    /* A NaN area or edge value is a miss. */
    if (!(area > 0 ? (w0 >= 0 && w1 >= 0 && w2 >= 0) : area < 0 && (w0 <= 0 && w1 <= 0 && w2 <= 0))) return 0;
    *u = w1 / area;
    *v = w2 / area;
    return 1;
}

int dr_triangle_hit_float(int method, const dr_ray *r, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double tmin,
                          double tmax, double *t, double *u, double *v)
{
    dr_rayf fr = dr_rayf_of(r);
    dr_vec3f a = dr_f3_of(v0), b = dr_f3_of(v1), c = dr_f3_of(v2);
    float tf, uf, vf;
    double tt;
    int ok;
    switch (method) {
    case DURER_TRIANGLE_MOLLER_TRUMBORE: ok = tri_moller_trumbore_f(&fr, a, b, c, &tf, &uf, &vf); break;
    case DURER_TRIANGLE_PLANE_EDGES: ok = tri_plane_edges_f(&fr, a, b, c, &tf, &uf, &vf); break;
    case DURER_TRIANGLE_PROJECT_2D: ok = tri_project_2d_f(&fr, a, b, c, &tf, &uf, &vf); break;
    default: ok = tri_watertight_f(r, &fr, a, b, c, &tf, &uf, &vf); break;
    }
    if (!ok) return 0;
    tt = dr_rayf_t(&fr, tf);
    if (!(tt > tmin && tt < tmax)) return 0;
    *t = tt;
    *u = uf;
    *v = vf;
    return 1;
}
