/* sphere.c -- spheres: the smallest root above tmin, so an origin inside
 * hits the far side.  Two ways to find the roots (durer_sphere_method). */
#include "shapes/shape.h"
#include "memory.h"
#include "error_bound.h"
#include "shapes/float_kernels.h"
#include "accel/bvh/bvh.h" /* dr_lowest_bit64 */
#include "cast.h"            /* DR_BUNDLE_MAX, dr_same_bits3 */

#if defined(__SSE2__) && DURER_FEATURE_RENDER
#include <emmintrin.h>
#endif

durer_status dr_sphere_make(durer_scene *s, dr_object *o, durer_vec3 c, double r)
{
    if (!dr_finite3(c))
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "sphere: centre (%g, %g, %g) is not finite", c.x, c.y, c.z);
    if (!isfinite(r)) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "sphere: radius %g is not finite", r);
    if (!(r > 0)) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "sphere: radius must be > 0, got %g", r);
    o->u.sphere.c = c;
    o->u.sphere.r = r;
    /* c +- r is rounded; one ulp outward keeps the bounds conservative. */
    o->bounds.min = dr_v3(nextafter(c.x - r, -INFINITY), nextafter(c.y - r, -INFINITY), nextafter(c.z - r, -INFINITY));
    o->bounds.max = dr_v3(nextafter(c.x + r, INFINITY), nextafter(c.y + r, INFINITY), nextafter(c.z + r, INFINITY));
    return DURER_OK;
}

/* The root finders in double (sphere_roots.h; sphere_float.c has them in
 * float from the same body). */
#define SR_REAL double
#define SR_VEC durer_vec3
#define SR_NAME
#define SR_DOT dr_dot
#define SR_SUB dr_sub
#define SR_SCALE dr_scale
#define SR_SQRT sqrt
#define SR_COPYSIGN copysign
#include "shapes/sphere_roots.h"

/* Both roots t0 <= t1 of |o + t d - c| = r along the whole line. */
static int sphere_roots(const durer_scene *s, const dr_sphere *sp, const dr_ray *r, double *t0, double *t1)
{
    if (DR_PRECISION(s->methods.precision) == DURER_PRECISION_FLOAT) /* sphere_float.c (accuracy lab) */
        return dr_sphere_roots_float(s->methods.sphere, sp, r, t0, t1);
    durer_vec3 f = dr_sub(r->o, sp->c), d = r->d;
    double m = dr_max_abs3(d);
    int e = 0, found;
    if (m < 0x1p-500 || m > 0x1p500) { /* d.d would over- or underflow: solve for d 2^-e (exact) */
        frexp(m, &e);
        d = dr_v3(ldexp(d.x, -e), ldexp(d.y, -e), ldexp(d.z, -e));
    }
    found = DR_METHOD(s->methods.sphere, DURER_SPHERE_STABLE) == DURER_SPHERE_TEXTBOOK
                ? roots_textbook(f, d, sp->r, t0, t1)
                : roots_stable(f, d, sp->r, t0, t1);
    if (found && e) { /* o + t' d 2^-e: t = t' 2^-e */
        *t0 = ldexp(*t0, -e);
        *t1 = ldexp(*t1, -e);
    }
    return found;
}

/* Outward normal at o + t d, of length about r.  When o + t d - c cancels
 * (an origin past about r / ulp away, or r so small that r^2 underflows),
 * the normal is rebuilt without the cancellation, in units of r: the
 * centre's offset from the line, plus sqrt(1 - offset^2) along the line,
 * backward at the entry (t before the middle of the chord), forward at the
 * exit. */
static durer_vec3 sphere_normal(const dr_sphere *sp, const dr_ray *r, double t)
{
    durer_vec3 f = dr_sub(r->o, sp->c), n = dr_add(f, dr_scale(r->d, t)), dn, perp;
    double along, fd;
    /* resolved: |n|max >= r / 4 (written 4 |n| >= r: r / 4 underflows to 0
     * for r = 5e-324, and a zero n passed) */
    if (4 * dr_max_abs3(n) >= sp->r) return n;
    dn = dr_normalize(r->d);
    fd = dr_dot(f, dn);
    perp = dr_sub(f, dr_scale(dn, fd));
    perp = dr_v3(perp.x / sp->r, perp.y / sp->r, perp.z / sp->r);
    /* an offset past r is the rounding of f - dn fd, not the geometry (the
     * roots say the line meets the sphere): the line is then through the
     * centre as far as can be told */
    if (!(dr_dot(perp, perp) <= 1)) perp = dr_v3(0, 0, 0);
    along = sqrt(fmax(1 - dr_dot(perp, perp), 0));
    return dr_add(perp, dr_scale(dn, t * dr_length(r->d) <= -fd ? -along : along));
}

/* The hit refined onto the sphere (pbrt's reprojection): q = (o + t d) - c,
 * then P* = c + r q / |q| exactly is on the sphere, and q r / |q| is
 * computed within gamma(5) of itself (q.q, a square root, a division and
 * a product; q scaled by a power of two first where q.q would over- or
 * underflow), c + that within one more rounding.  A q of 0 (a sphere
 * below the rounding of its own centre) falls back on the centre, within r. */
static void sphere_surface(const dr_sphere *sp, const dr_ray *r, double t, durer_vec3 *p, durer_vec3 *perr)
{
    durer_vec3 q = dr_sub(dr_add(r->o, dr_scale(r->d, t)), sp->c), w;
    double m = dr_max_abs3(q), k;
    int e = 0;
    if (!(m > 0) || !isfinite(m)) {
        *p = sp->c;
        *perr = dr_bound_up3(dr_v3(sp->r, sp->r, sp->r));
        return;
    }
    if (m < 0x1p-500 || m > 0x1p500) {
        frexp(m, &e);
        q = dr_v3(ldexp(q.x, -e), ldexp(q.y, -e), ldexp(q.z, -e));
    }
    k = sp->r / sqrt(dr_dot(q, q));
    w = dr_scale(q, k);
    *p = dr_add(sp->c, w);
    *perr = dr_bound_up3(dr_add(dr_scale(dr_abs3(w), dr_gamma(5) * (1 + dr_gamma(1))), dr_scale(dr_abs3(*p), dr_gamma(1))));
}

/* Which roots can lie beyond tmin, decided at the ray's point f = o + tmin d
 * - c (o itself for tmin 0) by the signs of g = f.f - r^2 (outside: both
 * roots ahead or both behind; inside: only the exit ahead) and of b = f.d
 * (approaching or leaving the centre), each compared with its error bound
 * (f within gamma(3) (|o - c| + |tmin d|) per axis, gamma(1) |o - c| for
 * tmin 0 (one subtraction: relative to the difference, not to |o| + |c|,
 * which far from the world origin dwarfs a small sphere), plus the origin's
 * own error r->oerr (an instance's map), g within gamma(4)
 * (f.f + r^2) plus f's error through 2 |f|, b within gamma(3) |f|.|d| plus
 * f's error through |d|): a root nearer tmin than those errors can tell is
 * refused, so a ray spawned off the sphere does not find it again.
 * Returns 2 (either root), 1 (only the second), 0 (none). */
typedef struct ahead_point {
    durer_vec3 f, ef, af; /* f, its error bound, |f| */
    double g, eg;         /* g and its bound, before dr_bound_up */
} ahead_point;

/* roots_ahead's values at the ray's point (tmin > -inf), apart from d's:
 * rays of one origin, oerr and tmin 0 share them (dr_sphere_bundle). */
static void ahead_at(const dr_sphere *sp, const dr_ray *r, double tmin, ahead_point *a)
{
    durer_vec3 f = dr_sub(r->o, sp->c), ef = dr_scale(dr_abs3(f), dr_gamma(1));
    if (tmin != 0) {
        ef = dr_scale(dr_add(dr_abs3(f), dr_abs3(dr_scale(r->d, tmin))), dr_gamma(3));
        f = dr_add(f, dr_scale(r->d, tmin));
    }
    ef = dr_add(ef, dr_scale(r->oerr, 1 + dr_gamma(3)));
    a->f = f;
    a->ef = ef;
    a->af = dr_abs3(f);
    a->g = dr_dot(f, f) - sp->r * sp->r;
    a->eg = dr_gamma(4) * (dr_dot(f, f) + sp->r * sp->r) + 2 * dr_dot(a->af, ef) * (1 + dr_gamma(2)) +
            dr_dot(ef, ef) * 2;
}

/* roots_ahead's answer from its values at the point and d 2^-e. */
static int ahead_of(const ahead_point *a, durer_vec3 d)
{
    durer_vec3 ad = dr_abs3(d);
    double eg = a->eg, b = dr_dot(a->f, d), eb = dr_gamma(3) * dr_dot(a->af, ad) + dr_dot(a->ef, ad) * (1 + dr_gamma(2));
    if (!isfinite(eg) || !isfinite(eb)) return 2; /* beyond what the bounds can say: as computed */
    eg = dr_bound_up(eg), eb = dr_bound_up(eb);
    if (a->g < -eg) return 1;         /* surely inside: only the exit is ahead */
    if (a->g > eg) return b > eb ? 0 : 2; /* surely outside: leaving, nothing ahead */
    return b < -eb ? 1 : 0;        /* on the surface, as far as can be told: only a surely inward ray's exit */
}

static int roots_ahead(const dr_sphere *sp, const dr_ray *r, double tmin)
{
    ahead_point a;
    int e;
    if (!(tmin > -INFINITY)) return 2;
    ahead_at(sp, r, tmin, &a);
    return ahead_of(&a, dr_unit_pow2(r->d, &e)); /* b's sign only: d 2^-e cannot overflow */
}

static double root_error(const dr_sphere *sp, const dr_ray *r, double t);

/* A root roots_ahead could not vouch for is still taken when its own bound
 * puts it beyond tmin: what is uncertain at tmin is a root near tmin, not
 * an exit a chord away (a ray spawned along the inside of the surface). */
static int root_beyond(const dr_sphere *sp, const dr_ray *r, double t, double tmin)
{
    return t - root_error(sp, r, t) > tmin;
}

/* The hit of roots t0 <= t1 within (tmin, tmax), of which roots_ahead
 * said `ahead`. */
static int sphere_hit(const dr_sphere *sp, const dr_ray *r, double tmin, double tmax, double t0, double t1, int ahead,
                      dr_hit *h)
{
    double t;
    if (t0 > tmin && t0 < tmax && (ahead == 2 || root_beyond(sp, r, t0, tmin))) t = t0;
    else if (t1 > tmin && t1 < tmax && (ahead >= 1 || root_beyond(sp, r, t1, tmin))) t = t1;
    else return 0;
    h->t = t;
    h->n = sphere_normal(sp, r, t);
    h->u = h->v = 0;
    h->prim = 0;
    return 1;
}

static int sphere_intersect(const durer_scene *s, const dr_object *o, const dr_ray *r, double tmin, double tmax,
                            dr_hit *h)
{
    const dr_sphere *sp = &o->u.sphere;
    double t0, t1;
    if (!sphere_roots(s, sp, r, &t0, &t1)) return 0;
    return sphere_hit(sp, r, tmin, tmax, t0, t1, roots_ahead(sp, r, tmin), h);
}

#if DURER_FEATURE_RENDER
/* dr_unit_pow2's d 2^-e for a bundle's rays: e (frexp's of the largest
 * |component|, less one) is found again only when that component leaves
 * the last one's binade [lo, hi), and d is multiplied by 2^-e, a normal
 * power of two there, which rounds the exact d 2^-e once to nearest, as
 * ldexp does: the same bits.  Beyond |e| <= 1000, dr_unit_pow2 itself. */
typedef struct pow2_scale {
    double lo, hi, scale;
} pow2_scale;

static durer_vec3 unit_pow2_shared(durer_vec3 d, pow2_scale *p)
{
    double m = dr_max_abs3(d);
    int e;
    if (!(m >= p->lo && m < p->hi)) {
        frexp(m, &e);
        e -= 1;
        if (e < -1000 || e > 1000) {
            p->lo = p->hi = 0;
            return dr_unit_pow2(d, &e);
        }
        p->lo = ldexp(1, e);
        p->hi = ldexp(1, e + 1);
        p->scale = ldexp(1, -e);
    }
    return dr_v3(d.x * p->scale, d.y * p->scale, d.z * p->scale);
}

/* roots_stable on two rays (o - c in f[0], f[1]; directions d0, d1) at
 * once: in each lane its operations in its order, SSE2's double add,
 * subtract, multiply, divide and square root rounding as the scalar ones
 * do, copysign and negation by the sign bit, and its comparisons (ordered,
 * false for NaN), so each lane's roots are roots_stable's bits.  found[k]
 * 0 for a miss.  Without SSE2, roots_stable itself on each. */
static void roots_stable2(const durer_vec3 f[2], const durer_vec3 *d0, const durer_vec3 *d1, double radius,
                          double t0[2], double t1[2], int found[2])
{
#if defined(__SSE2__)
    const __m128d sign = _mm_set1_pd(-0.0), zero = _mm_setzero_pd(), rr = _mm_set1_pd(radius * radius);
    __m128d fx = _mm_set_pd(f[1].x, f[0].x), fy = _mm_set_pd(f[1].y, f[0].y), fz = _mm_set_pd(f[1].z, f[0].z);
    __m128d dx = _mm_set_pd(d1->x, d0->x), dy = _mm_set_pd(d1->y, d0->y), dz = _mm_set_pd(d1->z, d0->z);
    __m128d a = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
    __m128d len = _mm_sqrt_pd(a);
    __m128d b = _mm_add_pd(_mm_add_pd(_mm_mul_pd(fx, dx), _mm_mul_pd(fy, dy)), _mm_mul_pd(fz, dz));
    __m128d inv = _mm_div_pd(_mm_set1_pd(1.0), len);
    __m128d nx = _mm_mul_pd(dx, inv), ny = _mm_mul_pd(dy, inv), nz = _mm_mul_pd(dz, inv);
    __m128d fdn = _mm_add_pd(_mm_add_pd(_mm_mul_pd(fx, nx), _mm_mul_pd(fy, ny)), _mm_mul_pd(fz, nz));
    __m128d px = _mm_sub_pd(fx, _mm_mul_pd(nx, fdn)), py = _mm_sub_pd(fy, _mm_mul_pd(ny, fdn)),
            pz = _mm_sub_pd(fz, _mm_mul_pd(nz, fdn));
    __m128d delta = _mm_sub_pd(rr, _mm_add_pd(_mm_add_pd(_mm_mul_pd(px, px), _mm_mul_pd(py, py)), _mm_mul_pd(pz, pz)));
    __m128d root = _mm_mul_pd(len, _mm_sqrt_pd(delta)); /* NaN in a lane that misses: not kept */
    __m128d q = _mm_xor_pd(_mm_add_pd(b, _mm_or_pd(_mm_andnot_pd(sign, root), _mm_and_pd(sign, b))), sign);
    __m128d c = _mm_sub_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(fx, fx), _mm_mul_pd(fy, fy)), _mm_mul_pd(fz, fz)), rr);
    __m128d x = _mm_div_pd(c, q), y = _mm_div_pd(q, a), lt = _mm_cmplt_pd(x, y), touch = _mm_cmpeq_pd(q, zero);
    /* x < y ? x : y and x < y ? y : x; q = 0 (the origin touches the sphere): both 0 */
    __m128d lo = _mm_andnot_pd(touch, _mm_or_pd(_mm_and_pd(lt, x), _mm_andnot_pd(lt, y)));
    __m128d hi = _mm_andnot_pd(touch, _mm_or_pd(_mm_and_pd(lt, y), _mm_andnot_pd(lt, x)));
    int mask = _mm_movemask_pd(_mm_cmpge_pd(delta, zero)); /* !(delta >= 0), a NaN too, is a miss */
    _mm_storeu_pd(t0, lo);
    _mm_storeu_pd(t1, hi);
    found[0] = mask & 1;
    found[1] = mask >> 1 & 1;
#else
    found[0] = roots_stable(f[0], *d0, radius, &t0[0], &t1[0]);
    found[1] = roots_stable(f[1], *d1, radius, &t0[1], &t1[1]);
#endif
}

/* sphere_intersect on each ray of mask `rays` (ray i's hit in h[i], the
 * rays that hit in *hits), by its operations, so with its answers to the
 * bit; the roots of two rays at once (roots_stable2), and what rays share
 * computed once: o - c for rays of one origin, and roots_ahead's values at
 * the origin (tmin 0) for rays of one origin and origin error (a
 * perspective camera's).  Rays whose d sphere_roots would
 * scale go through sphere_intersect; 0 (nothing done) under float
 * precision, whose roots are sphere_float.c's. */
int dr_sphere_bundle(const durer_scene *s, const dr_object *o, uint64_t rays, const dr_ray *r, const double *tmin,
                     const double *tmax, dr_hit *h, uint64_t *hits)
{
    const dr_sphere *sp = &o->u.sphere;
    int textbook = DR_METHOD(s->methods.sphere, DURER_SPHERE_STABLE) == DURER_SPHERE_TEXTBOOK;
    pow2_scale p2 = {0, 0, 1};
    ahead_point at;
    durer_vec3 f[DR_BUNDLE_MAX], at_of, at_oerr; /* at is of origin at_of, error at_oerr, tmin 0 */
    int ray[DR_BUNDLE_MAX], n = 0, j, at_ready = 0;
    if (DR_PRECISION(s->methods.precision) == DURER_PRECISION_FLOAT) return 0;
    *hits = 0;
    while (rays) { /* o - c of each ray whose d sphere_roots would not scale */
        int i = dr_lowest_bit64(rays);
        double m = dr_max_abs3(r[i].d);
        rays &= rays - 1;
        if (m < 0x1p-500 || m > 0x1p500) {
            if (sphere_intersect(s, o, &r[i], tmin[i], tmax[i], &h[i])) *hits |= (uint64_t)1 << i;
            continue;
        }
        f[n] = n > 0 && dr_same_bits3(r[i].o, r[ray[n - 1]].o) ? f[n - 1] : dr_sub(r[i].o, sp->c);
        ray[n++] = i;
    }
    for (j = 0; j < n; j += 2) {
        double t0[2], t1[2];
        int found[2], k, pair = j + 1 < n && !textbook;
        if (pair)
            roots_stable2(&f[j], &r[ray[j]].d, &r[ray[j + 1]].d, sp->r, t0, t1, found);
        else
            for (k = 0; k < 2 && j + k < n; k++)
                found[k] = textbook ? roots_textbook(f[j + k], r[ray[j + k]].d, sp->r, &t0[k], &t1[k])
                                    : roots_stable(f[j + k], r[ray[j + k]].d, sp->r, &t0[k], &t1[k]);
        for (k = 0; k < 2 && j + k < n; k++) {
            int i = ray[j + k], ahead;
            const dr_ray *ri = &r[i];
            if (!found[k]) continue;
            if (!(tmin[i] > -INFINITY)) {
                ahead = 2;
            } else if (tmin[i] != 0) {
                ahead = roots_ahead(sp, ri, tmin[i]);
            } else {
                if (!at_ready || !dr_same_bits3(ri->o, at_of) || !dr_same_bits3(ri->oerr, at_oerr)) {
                    ahead_at(sp, ri, 0, &at);
                    at_of = ri->o;
                    at_oerr = ri->oerr;
                    at_ready = 1;
                }
                ahead = ahead_of(&at, unit_pow2_shared(ri->d, &p2));
            }
            if (sphere_hit(sp, ri, tmin[i], tmax[i], t0[k], t1[k], ahead, &h[i])) *hits |= (uint64_t)1 << i;
        }
    }
    return 1;
}
#endif

/* A bound on |t - t*| for a root t of g(t) = |f + t d|^2 - r^2 (f = o - c):
 * with E >= |g(t)| (the computed value plus its rounding) and g' = 2 d.q
 * (q = f + t d) known to within eg', g' stays above half its lower bound
 * L = |g'| - eg' over [t - delta, t + delta] for delta <= L / (4 a), so a
 * root lies within delta = 2 E / L.  Beyond that (a ray near tangent) the
 * triangle inequality still bounds it: the exact root's point is on the
 * sphere and the computed one within |q| of the centre, so |t - t*| |d| <=
 * |q| + r.  CSG spans carry it; sphere_intersect asks it only for a root
 * that roots_ahead, deciding at tmin, could not vouch for. */
static double root_error(const dr_sphere *sp, const dr_ray *r, double t)
{
    durer_vec3 f = dr_sub(r->o, sp->c), q = dr_add(f, dr_scale(r->d, t)), aq = dr_abs3(q), ad = dr_abs3(r->d);
    durer_vec3 eq = dr_add(dr_scale(dr_add(dr_abs3(f), dr_abs3(dr_scale(r->d, t))), dr_gamma(3)),
                           dr_scale(r->oerr, 1 + dr_gamma(3)));
    double g = dr_dot(q, q) - sp->r * sp->r, a = dr_dot(r->d, r->d) * (1 + dr_gamma(3));
    double e = fabs(g) + dr_gamma(4) * (dr_dot(q, q) + sp->r * sp->r) + 2 * dr_dot(aq, eq) + dr_dot(eq, eq);
    double low = 2 * fabs(dr_dot(r->d, q)) - 2 * (dr_gamma(3) * dr_dot(ad, aq) + dr_dot(ad, eq)), delta;
    double chord = dr_bound_up((dr_length(dr_add(aq, eq)) + sp->r) * (1 + dr_gamma(4)) / sqrt(dr_dot(r->d, r->d) * (1 - dr_gamma(3))));
    if (!(low > 0) || !isfinite(e) || !isfinite(a)) return chord;
    delta = dr_bound_up(2 * e / low);
    return delta <= low / (4 * a) && delta < chord ? delta : chord;
}

/* One span between the roots; a tangent line gives an empty span [t, t]. */
static int sphere_spans(const durer_scene *s, const dr_object *o, const dr_ray *r, dr_span_list *out)
{
    const dr_sphere *sp = &o->u.sphere;
    dr_span span;
    double t0, t1;
    if (!sphere_roots(s, sp, r, &t0, &t1)) return 0;
    span.in.t = t0;
    span.in.n = sphere_normal(sp, r, t0);
    span.in.leaf = dr_object_id(s, o);
    span.out.t = t1;
    span.out.n = sphere_normal(sp, r, t1);
    span.out.leaf = span.in.leaf;
    sphere_surface(sp, r, t0, &span.in.p, &span.in.perr);
    sphere_surface(sp, r, t1, &span.out.p, &span.out.perr);
    span.in.terr = root_error(sp, r, t0);
    span.out.terr = root_error(sp, r, t1);
    return dr_spans_push(out, &span);
}

static void sphere_describe(const dr_object *o, durer_object_info *info)
{
    info->u.sphere.center = o->u.sphere.c;
    info->u.sphere.radius = o->u.sphere.r;
}

static void sphere_hit_surface(const durer_scene *s, const dr_object *o, const dr_ray *r, dr_hit *h)
{
    (void)s;
    sphere_surface(&o->u.sphere, r, h->t, &h->p, &h->perr);
}

const dr_shape_ops dr_sphere_ops = {"sphere",        sphere_intersect, DR_SPANS(sphere_spans), NULL, NULL,
                                    sphere_describe, sphere_hit_surface};
