/* triangle_methods.h -- Moller-Trumbore and the lecture's two plane methods,
 * one body for both precisions: included by triangle.c for double and by
 * triangle_float.c for float, so that an accuracy fix is made once (the
 * watertight test has its own template, watertight.h).  Define first:
 *   TM_REAL, TM_VEC, TM_RAY   the number, vector and ray types (the ray has
 *                             o and d of type TM_VEC)
 *   TM_NAME                   a suffix for the function names
 *   TM_SUB, TM_ADD, TM_SCALE, TM_DOT, TM_CROSS, TM_AXIS, TM_MAX_ABS3
 *   TM_FABS, TM_LDEXP, TM_ILOGB
 *   TM_T(r, t)                a kernel t as a double t along the caller's ray
 * A hit must have TM_T(r, t) in (tmin, tmax).  No include guard. */

#define TM_CAT2(a, b) a##b
#define TM_CAT(a, b) TM_CAT2(a, b)
#define TM_IN(r, t) (TM_T(r, t) > tmin && TM_T(r, t) < tmax)

/* Moller & Trumbore 1997, without culling and without an epsilon. */
static int TM_CAT(tri_moller_trumbore, TM_NAME)(const TM_RAY *r, TM_VEC v0, TM_VEC v1, TM_VEC v2, double tmin,
                                                double tmax, TM_REAL *t, TM_REAL *u, TM_REAL *v)
{
    TM_VEC e1 = TM_SUB(v1, v0), e2 = TM_SUB(v2, v0), p = TM_CROSS(r->d, e2), sv, q;
    TM_REAL det = TM_DOT(e1, p), inv, uu, vv, tt;
    if (det == 0) return 0;
    inv = (TM_REAL)1 / det;
    sv = TM_SUB(r->o, v0);
    /* Written so that a NaN (inf - inf in a product, from vertices near the
     * type's largest value) is a miss. */
    uu = TM_DOT(sv, p) * inv;
    if (!(uu >= 0 && uu <= 1)) return 0;
    q = TM_CROSS(sv, e1);
    vv = TM_DOT(r->d, q) * inv;
    if (!(vv >= 0 && uu + vv <= 1)) return 0;
    tt = TM_DOT(e2, q) * inv;
    if (!TM_IN(r, tt)) return 0;
    *t = tt;
    *u = uu;
    *v = vv;
    return 1;
}

/* The lecture's first step of both plane methods: t on the support plane
 * n.P = n.v0 with n = (v1-v0)x(v2-v0), and the point there. */
static int TM_CAT(support_plane, TM_NAME)(const TM_RAY *r, TM_VEC v0, TM_VEC v1, TM_VEC v2, double tmin, double tmax,
                                          TM_VEC *n, TM_REAL *t, TM_VEC *p)
{
    TM_REAL denom;
    *n = TM_CROSS(TM_SUB(v1, v0), TM_SUB(v2, v0));
    denom = TM_DOT(*n, r->d);
    if (denom == 0) return 0;
    *t = TM_DOT(*n, TM_SUB(v0, r->o)) / denom;
    if (!TM_IN(r, *t)) return 0;
    *p = TM_ADD(r->o, TM_SCALE(r->d, *t));
    return 1;
}

/* Support plane, then P must lie left of every edge seen along n. */
static int TM_CAT(tri_plane_edges, TM_NAME)(const TM_RAY *r, TM_VEC v0, TM_VEC v1, TM_VEC v2, double tmin, double tmax,
                                            TM_REAL *t, TM_REAL *u, TM_REAL *v)
{
    TM_VEC n, ns, p;
    TM_REAL tt, w0, w1, w2, nn;
    if (!TM_CAT(support_plane, TM_NAME)(r, v0, v1, v2, tmin, tmax, &n, &tt, &p)) return 0;
    /* n scaled by a power of two near 1/|n| (exact), so that the w and nn,
     * of order |n|^2, cannot overflow; their signs and ratios are unchanged. */
    ns = TM_SCALE(n, TM_LDEXP((TM_REAL)1, -TM_ILOGB(TM_MAX_ABS3(n))));
    w0 = TM_DOT(ns, TM_CROSS(TM_SUB(v2, v1), TM_SUB(p, v1)));
    w1 = TM_DOT(ns, TM_CROSS(TM_SUB(v0, v2), TM_SUB(p, v2)));
    w2 = TM_DOT(ns, TM_CROSS(TM_SUB(v1, v0), TM_SUB(p, v0)));
    if (!(w0 >= 0 && w1 >= 0 && w2 >= 0)) return 0; /* a NaN is a miss */
    nn = TM_DOT(ns, n);
    *t = tt;
    *u = w1 / nn;
    *v = w2 / nn;
    return 1;
}

/* Support plane, then drop n's dominant axis and test inclusion in 2D. */
static int TM_CAT(tri_project_2d, TM_NAME)(const TM_RAY *r, TM_VEC v0, TM_VEC v1, TM_VEC v2, double tmin, double tmax,
                                           TM_REAL *t, TM_REAL *u, TM_REAL *v)
{
    TM_VEC n, p;
    TM_REAL tt, ax, ay, bx, by, cx, cy, px, py, area, w0, w1, w2;
    int k, i, j;
    if (!TM_CAT(support_plane, TM_NAME)(r, v0, v1, v2, tmin, tmax, &n, &tt, &p)) return 0;
    k = TM_FABS(n.x) > TM_FABS(n.y) ? (TM_FABS(n.x) > TM_FABS(n.z) ? 0 : 2) : (TM_FABS(n.y) > TM_FABS(n.z) ? 1 : 2);
    i = (k + 1) % 3; /* (i, j, k) cyclic, so the 2D area is n[k] */
    j = (k + 2) % 3;
    ax = TM_AXIS(v0, i), ay = TM_AXIS(v0, j), bx = TM_AXIS(v1, i), by = TM_AXIS(v1, j);
    cx = TM_AXIS(v2, i), cy = TM_AXIS(v2, j), px = TM_AXIS(p, i), py = TM_AXIS(p, j);
    area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    w0 = (cx - bx) * (py - by) - (cy - by) * (px - bx);
    w1 = (ax - cx) * (py - cy) - (ay - cy) * (px - cx);
    w2 = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
    /* A NaN area or edge value is a miss. */
    if (!(area > 0 ? (w0 >= 0 && w1 >= 0 && w2 >= 0) : area < 0 && (w0 <= 0 && w1 <= 0 && w2 <= 0))) return 0;
    *t = tt;
    *u = w1 / area;
    *v = w2 / area;
    return 1;
}

#undef TM_IN
#undef TM_CAT
#undef TM_CAT2
#undef TM_REAL
#undef TM_VEC
#undef TM_RAY
#undef TM_NAME
#undef TM_SUB
#undef TM_ADD
#undef TM_SCALE
#undef TM_DOT
#undef TM_CROSS
#undef TM_AXIS
#undef TM_MAX_ABS3
#undef TM_FABS
#undef TM_LDEXP
#undef TM_ILOGB
#undef TM_T
