/* quadric.c -- a sphere under an affine map as the world quadric
 * M^-T Q M^-1 (the lecture's Option 1; the slide's M Q M^-1 is not a
 * congruence and gives another surface), with stable roots.
 *
 * Roots.  Along o + t d, with f = o - c, the quadric is
 *   a t^2 + 2 b t + k = 0,  a = d.E d,  b = f.E d,  k = f.E f - level.
 * The textbook discriminant b^2 - a k cancels when the ray passes far from
 * the centre compared with the quadric's size.  As for the sphere (Ray
 * Tracing Gems ch. 7) it is taken instead at g = f - (b/a) d, the point of
 * the line where the form is least: b^2 - a k = a (level - g.E g), and
 * level - g.E g does not cancel (g is about the quadric's size).  Then the
 * larger-magnitude root first, q = -(b + sign(b) sqrt(a (level - g.E g))),
 * t = q / a and t = k / q, so that neither root subtracts nearly equal
 * numbers.  Error: g carries the rounding of f - (b/a) d, about eps |f| in
 * absolute terms (as the sphere's perpendicular), so a hit's t is good to
 * about eps |f| / |d| plus a few ulps of t; E itself is the congruence
 * rounded, a relative eps times the condition number squared of M in the
 * worst direction, which moves the surface by about that relative amount. */
#include "bounds.h"
#include "error_bound.h"
#include "matrix.h"
#include "shapes/world_shapes.h"
#include "vec.h"

#include <math.h>

static durer_vec3 form_apply(const double e[6], durer_vec3 v)
{
    return dr_v3(e[0] * v.x + e[1] * v.y + e[2] * v.z, e[1] * v.x + e[3] * v.y + e[4] * v.z,
                 e[2] * v.x + e[4] * v.y + e[5] * v.z);
}

/* |E| |v|, for the bounds: E v and then u.(E v) are each within gamma(3)
 * of the sum of their terms' magnitudes, so u.E v is within gamma(6)
 * |u|.|E| |v| of itself. */
static durer_vec3 form_magnitude(const double e[6], durer_vec3 v)
{
    const double a[6] = {fabs(e[0]), fabs(e[1]), fabs(e[2]), fabs(e[3]), fabs(e[4]), fabs(e[5])};
    return form_apply(a, dr_abs3(v));
}

/* Products below the normal range round by an absolute 2^-1075 each, which
 * no relative gamma covers: a form's few dozen operations add less than this. */
#define FORM_UNDERFLOW 0x1p-1066

void dr_quadric_congruence(const double m[16], const double inv[16], const double q[6], double out[6])
{
    const double full[9] = {q[0], q[1], q[2], q[1], q[3], q[4], q[2], q[4], q[5]};
    double ql[9], r[9];
    int i, j, k;
    (void)m;
    for (i = 0; i < 3; i++) /* ql = q L */
        for (j = 0; j < 3; j++) {
            ql[3 * i + j] = 0;
            for (k = 0; k < 3; k++) ql[3 * i + j] += full[3 * i + k] * inv[4 * k + j];
        }
    for (i = 0; i < 3; i++) /* r = L^T ql */
        for (j = 0; j < 3; j++) {
            r[3 * i + j] = 0;
            for (k = 0; k < 3; k++) r[3 * i + j] += inv[4 * k + i] * ql[3 * k + j];
        }
    out[0] = r[0];
    out[1] = r[1];
    out[2] = r[2];
    out[3] = r[4];
    out[4] = r[5];
    out[5] = r[8];
}

int dr_quadric_make(dr_quadric *q, durer_box *bounds, const dr_sphere *sp, const double m[16], const double inv[16])
{
    double s, unit[6];
    int e, i;
    /* |L (p - c)| = r as |L (p - c)|^2 2^-2e = (r 2^-e)^2: the level near 1 */
    frexp(sp->r, &e);
    s = ldexp(1.0, -2 * e);
    unit[0] = unit[3] = unit[5] = s;
    unit[1] = unit[2] = unit[4] = 0;
    dr_quadric_congruence(m, inv, unit, q->e);
    q->level = ldexp(sp->r, -e) * ldexp(sp->r, -e);
    q->c = dr_mat_point(m, sp->c);
    for (i = 0; i < 6; i++)
        if (!isfinite(q->e[i])) return 0;
    if (!(q->e[0] > 0 && q->e[3] > 0 && q->e[5] > 0 && dr_finite3(q->c))) return 0;
    /* The ellipsoid's extent along world axis i is r |row i of A|; widened
     * by a relative 1e-12 and an ulp so that the bounds stay conservative. */
    {
        double lo[3], hi[3];
        for (i = 0; i < 3; i++) {
            const double *row = m + 4 * i;
            double half = sp->r * sqrt(row[0] * row[0] + row[1] * row[1] + row[2] * row[2]);
            double c = dr_axis(q->c, i), pad = 1e-12 * (fabs(c) + half);
            lo[i] = nextafter(c - half - pad, -INFINITY);
            hi[i] = nextafter(c + half + pad, INFINITY);
            if (!isfinite(lo[i]) || !isfinite(hi[i])) return 0;
        }
        bounds->min = dr_v3(lo[0], lo[1], lo[2]);
        bounds->max = dr_v3(hi[0], hi[1], hi[2]);
    }
    return 1;
}

/* The refusal of an uncertain root, in the kernel's units (d with its
 * largest component in [1, 2), t' = t 2^e), as the sphere's (sphere.c):
 * f is o - c computed, ef its error (gamma(1) |f| and the origin's own).
 * g(t) = (f + t d).E (f + t d) - level; the bounds of a value u.E v are
 * gamma(6) |u|.|E| |v| (form_magnitude), and an error e of u adds
 * (|E| |v|).e. */

/* Both roots of the line, x <= y (world t), and what their bounds and
 * normals need, in the kernel's units. */
typedef struct quadric_line {
    int e;              /* t = t' 2^-e */
    durer_vec3 d, f, ef; /* d 2^-e, o - c and its error */
    durer_vec3 g;       /* the point of the line where the form is least */
    double x, y, half;  /* the roots, and the half chord in t' */
    double a, b, k;     /* d.E d, f.E d and f.E f - level: g(t') = a t'^2 + 2 b t' + k */
} quadric_line;

/* Which roots can lie beyond tmin (in t'), decided at f0 = f + tmin d by
 * the signs of g(tmin) and of g'(tmin)/2 = d.E f0 against their bounds: 2
 * (either), 1 (only the larger), 0 (none); 2 also when a = d.E d is not
 * surely positive (g is then not surely convex along the line, and nothing
 * is claimed).  For tmin 0 (a spawned ray) g and g' are the roots' own k
 * and b: only their bounds cost. */
static int roots_ahead(const dr_quadric *q, const quadric_line *l, double tmin)
{
    durer_vec3 f0 = l->f, ef0 = l->ef, md = form_magnitude(q->e, l->d), mf0;
    double g = l->k, b = l->b, eg, eb;
    if (!(tmin > -INFINITY)) return 2;
    if (!(l->a > dr_bound_up(dr_gamma(6) * dr_dot(dr_abs3(l->d), md)))) return 2;
    if (tmin != 0) {
        durer_vec3 td = dr_scale(l->d, tmin);
        f0 = dr_add(l->f, td);
        ef0 = dr_add(dr_scale(l->ef, 1 + dr_gamma(2)), dr_scale(dr_add(dr_abs3(l->f), dr_abs3(td)), dr_gamma(2)));
        g = dr_dot(f0, form_apply(q->e, f0)) - q->level;
        b = dr_dot(f0, form_apply(q->e, l->d));
    }
    mf0 = form_magnitude(q->e, f0);
    eg = dr_gamma(7) * (dr_dot(dr_abs3(f0), mf0) + q->level) + 2 * dr_dot(mf0, ef0) * (1 + dr_gamma(3)) +
         dr_dot(ef0, form_magnitude(q->e, ef0)) * (1 + dr_gamma(6)) + FORM_UNDERFLOW;
    eb = dr_gamma(6) * dr_dot(dr_abs3(f0), md) + dr_dot(md, ef0) * (1 + dr_gamma(3)) + FORM_UNDERFLOW;
    if (!isfinite(eg) || !isfinite(eb)) return 2; /* beyond what the bounds can say: as computed */
    eg = dr_bound_up(eg), eb = dr_bound_up(eb);
    if (g < -eg) return 1;             /* surely inside: only the exit is ahead */
    if (g > eg) return b > eb ? 0 : 2; /* surely outside: leaving (g convex), nothing ahead */
    return b < -eb ? 1 : 0;            /* on the surface within error: only a surely inward ray's exit */
}

/* A bound on |t - t*| for a root t of g, t* an exact root: with G >= |g(t)|
 * and L <= |g'(t)|, |g'| >= L / 2 over t +- delta while delta <= L / (4 A),
 * A >= |d.E d|, so a root lies within delta = 2 G / L; +inf beyond that (a
 * ray near tangent), where sphere.c has the triangle inequality, which
 * needs the ellipsoid's largest axis that a rounded E does not give. */
static double root_error(const dr_quadric *q, durer_vec3 f, durer_vec3 ef, durer_vec3 d, double t)
{
    durer_vec3 td = dr_scale(d, t), w = dr_add(f, td), mw = form_magnitude(q->e, w), md = form_magnitude(q->e, d);
    durer_vec3 ew = dr_add(dr_scale(ef, 1 + dr_gamma(2)), dr_scale(dr_add(dr_abs3(f), dr_abs3(td)), dr_gamma(2)));
    double g = dr_dot(w, form_apply(q->e, w)) - q->level;
    double eg = fabs(g) + dr_gamma(7) * (dr_dot(dr_abs3(w), mw) + q->level) + 2 * dr_dot(mw, ew) * (1 + dr_gamma(3)) +
                dr_dot(ew, form_magnitude(q->e, ew)) * (1 + dr_gamma(6)) + FORM_UNDERFLOW;
    double low = 2 * (fabs(dr_dot(d, form_apply(q->e, w))) - dr_gamma(6) * dr_dot(dr_abs3(d), mw) -
                      dr_dot(md, ew) * (1 + dr_gamma(3)) - FORM_UNDERFLOW);
    double a = dr_dot(dr_abs3(d), md) * (1 + dr_gamma(6)), delta;
    if (!(low > 0) || !isfinite(eg) || !isfinite(a)) return INFINITY;
    delta = dr_bound_up(dr_bound_up(2 * eg) / low);
    return delta <= low / (4 * a) ? delta : INFINITY;
}

/* A root that roots_ahead could not vouch for, taken when its own bound
 * puts it beyond tmin (an exit a chord away along the inside). */
static int root_beyond(const dr_quadric *q, durer_vec3 f, durer_vec3 ef, durer_vec3 d, double t, double tmin)
{
    return t - root_error(q, f, ef, d, t) > tmin;
}

static int quadric_roots(const dr_quadric *q, const dr_ray *r, quadric_line *l)
{
    durer_vec3 d = dr_unit_pow2(r->d, &l->e); /* t along r->d is t' 2^-e: a and b cannot overflow */
    durer_vec3 f = dr_sub(r->o, q->c), ed = form_apply(q->e, d);
    double a = dr_dot(d, ed), b = dr_dot(f, ed), delta, root, k, x, y;
    if (!(a > 0)) return 0;
    l->g = dr_sub(f, dr_scale(d, b / a));
    delta = q->level - dr_dot(l->g, form_apply(q->e, l->g));
    if (!(delta >= 0)) return 0; /* a NaN is a miss */
    root = -(b + copysign(sqrt(a * delta), b));
    k = dr_dot(f, form_apply(q->e, f)) - q->level;
    if (root == 0) x = y = 0; /* b = 0 and delta = 0: the origin touches it */
    else {
        x = k / root;
        y = root / a;
        if (x > y) {
            double tmp = x;
            x = y;
            y = tmp;
        }
    }
    l->x = ldexp(x, -l->e);
    l->y = ldexp(y, -l->e);
    l->d = d;
    l->f = f;
    l->a = a, l->b = b, l->k = k;
    l->ef = dr_add(dr_scale(dr_abs3(f), dr_gamma(1)), dr_scale(r->oerr, 1 + dr_gamma(1)));
    /* p - c = g + (t' - t_mid) d with t' - t_mid = -+sqrt(delta / a): the
     * half chord, which does not cancel as f + t' d would far away */
    l->half = sqrt(delta / a);
    return 1;
}

static durer_vec3 quadric_normal(const dr_quadric *q, const quadric_line *l, int far_root)
{
    return form_apply(q->e, dr_add(l->g, dr_scale(l->d, far_root ? l->half : -l->half)));
}

int dr_quadric_intersect(const dr_quadric *q, const dr_ray *r, double tmin, double tmax, dr_hit *h)
{
    quadric_line l;
    double t, lo;
    int far_root = 0, ahead = -1;
    if (!quadric_roots(q, r, &l)) return 0;
    /* refused within its bound of tmin (decided in the kernel's units, t' = t 2^e) */
    lo = tmin == 0 ? 0 : ldexp(tmin, l.e);
    if (l.x > tmin && l.x < tmax &&
        ((ahead = roots_ahead(q, &l, lo)) == 2 || root_beyond(q, l.f, l.ef, l.d, ldexp(l.x, l.e), lo)))
        t = l.x;
    else if (l.y > tmin && l.y < tmax &&
             ((ahead < 0 ? (ahead = roots_ahead(q, &l, lo)) : ahead) >= 1 ||
              root_beyond(q, l.f, l.ef, l.d, ldexp(l.y, l.e), lo)))
        t = l.y, far_root = 1;
    else return 0;
    h->t = t;
    h->n = quadric_normal(q, &l, far_root);
    h->u = h->v = 0;
    h->prim = 0;
    return 1;
}

/* The hit reprojected onto the quadric (as sphere.c onto the sphere): w =
 * (o + t d) - c, scaled by 2^-k (exact) to a largest component in
 * [1/2, 1); P* = c + s w with s = sqrt(level / F), F = w.E w, is exactly on
 * it.  F is computed within ef = gamma(6) |w|.|E| |w| (plus underflow), so
 * within a relative eta = ef / (F - ef); s = sqrt(level / F) with its two
 * roundings within kappa = (eta + 3u) / (1 - eta) of the exact s (sqrt(x)
 * <= x above 1 and >= x below); the product s w within kappa + u (1 +
 * kappa) of s* |w|, which is at most |s w| / ((1 - kappa) (1 - u)), and
 * c + s w one more rounding, gamma(1) |p|.  Where F cannot be told from 0
 * (kappa >= 1/2: E's rounding is F's size, cond(M) past about 2^25 on
 * the ellipsoid's thin side) no bound is claimed: perr is +inf, and the
 * spawn calls refuse the hit. */
void dr_quadric_surface(const dr_quadric *q, const dr_ray *r, double t, durer_vec3 *p, durer_vec3 *perr)
{
    durer_vec3 w = dr_sub(dr_add(r->o, dr_scale(r->d, t)), q->c);
    double m = dr_max_abs3(w), f, ef, eta, kappa, s;
    int e;
    *p = dr_add(r->o, dr_scale(r->d, t));
    *perr = dr_v3(INFINITY, INFINITY, INFINITY);
    if (!(m > 0) || !isfinite(m)) return;
    frexp(m, &e);
    w = dr_v3(ldexp(w.x, -e), ldexp(w.y, -e), ldexp(w.z, -e));
    f = dr_dot(w, form_apply(q->e, w));
    ef = dr_bound_up(dr_gamma(6) * dr_dot(dr_abs3(w), form_magnitude(q->e, w))) + FORM_UNDERFLOW;
    if (!(f - ef > 0) || !isfinite(ef)) return;
    eta = dr_bound_up(ef / ((f - ef) * (1 - DR_ROUNDOFF)));
    kappa = dr_bound_up((eta + 3 * DR_ROUNDOFF) / ((1 - eta) * (1 - DR_ROUNDOFF)));
    s = sqrt(q->level / f);
    if (!(kappa < 0.5) || !(s > 0x1p-1000 && s < INFINITY)) return;
    w = dr_scale(w, s);
    *p = dr_add(q->c, w);
    *perr = dr_bound_up3(dr_add(dr_scale(dr_abs3(w), (kappa + DR_ROUNDOFF * (1 + kappa)) /
                                                        ((1 - kappa) * (1 - DR_ROUNDOFF))),
                                dr_scale(dr_abs3(*p), dr_gamma(1))));
}

int dr_quadric_span(const dr_quadric *q, const dr_ray *r, dr_span *span)
{
    quadric_line l;
    if (!quadric_roots(q, r, &l)) return 0;
    span->in.t = l.x;
    span->out.t = l.y;
    span->in.n = quadric_normal(q, &l, 0);
    span->out.n = quadric_normal(q, &l, 1);
    span->in.terr = ldexp(root_error(q, l.f, l.ef, l.d, ldexp(l.x, l.e)), -l.e);
    span->out.terr = ldexp(root_error(q, l.f, l.ef, l.d, ldexp(l.y, l.e)), -l.e);
    span->in.terr = dr_bound_up(span->in.terr), span->out.terr = dr_bound_up(span->out.terr);
    dr_quadric_surface(q, r, l.x, &span->in.p, &span->in.perr);
    dr_quadric_surface(q, r, l.y, &span->out.p, &span->out.perr);
    return 1;
}
