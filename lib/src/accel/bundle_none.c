/* bundle_none.c -- bundles of rays through a group with no structure
 * (none.c) and on through instances: each ray's answer is none_intersect's
 * to the bit, with its steps (a member's box test, then the member, later
 * members strictly closer), but a member whose box no ray of the bundle
 * meets is culled once for the bundle, and one that every ray surely meets
 * skips the rays' own box tests.  Part of the render feature, with the
 * bundles (lib/features.mk). */
#include "accel/accel.h"
#include "accel/bvh/bvh.h"
#include "cast.h"
#include "lanes.h"
#include "scene.h"
#include "accel/slab.h"
#include "shapes/shape.h"

#include <stddef.h>

/* Bounds, per axis, of a bundle's slab values (dr_slab_ray_setup) over
 * its rays: the near- and far-plane origins o +- slack and 1/d.  They are
 * made from the rays' own o, slack and 1/d with the set-up's operations,
 * and rounding is monotone, so every ray's values lie within them; and a
 * box's near value (b - on) 1/d - tiny of every ray is at least the least
 * of the four products of the bounds of b - on and of 1/d (less tiny), its
 * far value at most the greatest.  When even those leave [least tmin,
 * greatest tmax] empty, every ray's own test (dr_slab_meets) culls the
 * box, so the rays' own set-ups wait until some box is not culled. */
typedef struct slab_bundle {
    size_t near[3], far[3]; /* shared by every ray, or `usable` is 0 */
    double on_lo[3], on_hi[3], of_lo[3], of_hi[3], inv_lo[3], inv_hi[3];
    int usable;
} slab_bundle;

static double min2(double a, double b) { return a < b ? a : b; }
static double max2(double a, double b) { return a > b ? a : b; }

/* The slack dr_slab_ray_setup gives ray r, by the same operations. */
static double slab_slack(const dr_ray *r, double magnitude)
{
    const double o[3] = {r->o.x, r->o.y, r->o.z};
    return dr_slab_slack(o, magnitude); /* the rays' own set-up's, slab.h */
}

/* 1/d of a finite d is never 0 nor NaN; it is infinite for d = 0, and for
 * a subnormal d, whose slab the set-up makes NaN.  nan_axes: bit k set
 * where some ray's slab on axis k is NaN, when known (else -1). */
static int slab_bundle_axis_usable(const slab_bundle *b, const dr_ray *r, int n, int k, int nan_axes)
{
    int i;
    if ((b->inv_lo[k] < 0) != (b->inv_hi[k] < 0)) return 0;               /* signs unlike */
    if (min2(fabs(b->inv_lo[k]), fabs(b->inv_hi[k])) < DBL_MIN) return 0; /* a NaN slab */
    if (!isinf(b->inv_lo[k]) && !isinf(b->inv_hi[k])) return 1;
    if (nan_axes >= 0) return !(nan_axes >> k & 1);
    for (i = 0; i < n; i++) {
        /* axis k by index, as slab_bundle_meets reads a box */
        const double *inv = (const double *)(const void *)&r[i].inv_d, *d = (const double *)(const void *)&r[i].d;
        if (isinf(inv[k]) && d[k] != 0) return 0; /* a NaN slab */
    }
    return 1;
}

/* What slab_bundle_setup takes from the rays: the least and greatest
 * origin, slack and 1/d per axis. */
typedef struct slab_extent {
    double o_lo[3], o_hi[3], s_lo, s_hi, inv_lo[3], inv_hi[3];
} slab_extent;
typedef char dr_slab_extent_is_14_doubles[sizeof(slab_extent) == 14 * sizeof(double) ? 1 : -1];

/* [lo, hi] grown, axis by axis, to hold v (min2 and max2). */
static void extend3(double lo[3], double hi[3], durer_vec3 v)
{
    lo[0] = min2(lo[0], v.x);
    lo[1] = min2(lo[1], v.y);
    lo[2] = min2(lo[2], v.z);
    hi[0] = max2(hi[0], v.x);
    hi[1] = max2(hi[1], v.y);
    hi[2] = max2(hi[2], v.z);
}

#ifdef DR_LANES
/* The extent over rays r[0..n), each ray's origin, direction and 1/d read
 * as they lie (o x y z, d x y z, 1/d x y z: lanes 0-2 of loads at o, d and
 * 1/d), so that lane k of the least and greatest is axis k's; returns the
 * axes of a NaN slab (an infinite 1/d of a d that is not 0).  The least
 * and greatest of values taken in another order than the rays' are the
 * same values (none is NaN: origins and 1/d of rays checked or mapped
 * finite), but for the sign of a zero origin, which only ever meets o + s
 * or o - s with s >= DBL_MIN, the same either way (minpd and maxpd are
 * min2 and max2).  The slack is monotone in the largest |o| (each of its
 * roundings is), so its least and greatest are those of the least and
 * greatest largest |o|. */
typedef char dr_ray_starts_with_o_d_inv[offsetof(dr_ray, d) == 3 * sizeof(double) &&
                                                offsetof(dr_ray, inv_d) == 6 * sizeof(double) &&
                                                offsetof(dr_ray, kx) == 9 * sizeof(double)
                                            ? 1
                                            : -1];
DR_LANES_TARGET static int slab_extent_lanes(const dr_ray *r, int n, double magnitude, slab_extent *e)
{
    const __m256d inf = _mm256_set1_pd(INFINITY), zero = _mm256_setzero_pd();
    __m256d olo = inf, ohi = _mm256_set1_pd(-INFINITY), ilo = inf, ihi = _mm256_set1_pd(-INFINITY), nan_slab = zero;
    double om_lo = INFINITY, om_hi = -INFINITY, lo[4], hi[4];
    int i, k;
    for (i = 0; i < n; i++) {
        const double *v = (const double *)(const void *)&r[i]; /* o, d, inv_d: nine doubles */
        __m256d o = _mm256_loadu_pd(v), d = _mm256_loadu_pd(v + 3), inv = _mm256_loadu_pd(v + 6);
        double ax = fabs(v[0]), ay = fabs(v[1]), az = fabs(v[2]), om = ax > ay ? ax : ay;
        om = om > az ? om : az; /* dr_slab_slack's */
        om_lo = min2(om_lo, om);
        om_hi = max2(om_hi, om);
        olo = _mm256_min_pd(olo, o);
        ohi = _mm256_max_pd(ohi, o);
        ilo = _mm256_min_pd(ilo, inv);
        ihi = _mm256_max_pd(ihi, inv);
        nan_slab = _mm256_or_pd(nan_slab, _mm256_and_pd(_mm256_cmp_pd(dr_lanes_abs(inv), inf, _CMP_EQ_OQ),
                                                        _mm256_cmp_pd(d, zero, _CMP_NEQ_OQ)));
    }
    _mm256_storeu_pd(lo, olo);
    _mm256_storeu_pd(hi, ohi);
    for (k = 0; k < 3; k++) e->o_lo[k] = lo[k], e->o_hi[k] = hi[k];
    _mm256_storeu_pd(lo, ilo);
    _mm256_storeu_pd(hi, ihi);
    for (k = 0; k < 3; k++) e->inv_lo[k] = lo[k], e->inv_hi[k] = hi[k];
    e->s_lo = DR_SLAB_SLACK * (om_lo + magnitude) + DBL_MIN;
    e->s_hi = DR_SLAB_SLACK * (om_hi + magnitude) + DBL_MIN;
    return _mm256_movemask_pd(nan_slab) & 7;
}
#endif

/* A camera's rays share their origin (a perspective one's) or their
 * direction (an orthographic one's): a ray's origin, compared by bits with
 * the previous ray's, joins the bounds only when it differs (the same
 * bounds: each min and max of a value already taken is that value). */
int dr_slab_extent(const dr_ray *r, int n, double magnitude, int lanes, double *out)
{
    slab_extent *e = (slab_extent *)(void *)out;
    int i = 0, k, nan_axes = -1;
    e->s_lo = INFINITY;
    e->s_hi = -INFINITY;
    for (k = 0; k < 3; k++) {
        e->o_lo[k] = e->inv_lo[k] = INFINITY;
        e->o_hi[k] = e->inv_hi[k] = -INFINITY;
    }
#ifdef DR_LANES
    if (lanes && dr_lanes_here()) {
        nan_axes = slab_extent_lanes(r, n, magnitude, e);
        i = n;
    }
#else
    (void)lanes;
#endif
    for (; i < n; i++) {
        const dr_ray *ri = &r[i];
        if (i == 0 || !dr_same_bits3(ri->o, r[i - 1].o)) {
            double sl = slab_slack(ri, magnitude);
            e->s_lo = min2(e->s_lo, sl);
            e->s_hi = max2(e->s_hi, sl);
            extend3(e->o_lo, e->o_hi, ri->o);
        }
        extend3(e->inv_lo, e->inv_hi, ri->inv_d);
    }
    return nan_axes;
}

static void slab_bundle_setup(slab_bundle *b, const dr_ray *r, int n, double magnitude)
{
    slab_extent e;
    /* rays of one origin (a perspective camera's) skip it ray by ray instead */
    int k, nan_axes = dr_slab_extent(r, n, magnitude, n >= 4 && !dr_same_bits3(r[0].o, r[1].o), (double *)(void *)&e);
    for (k = 0; k < 3; k++) {
        b->inv_lo[k] = e.inv_lo[k];
        b->inv_hi[k] = e.inv_hi[k];
    }
    b->usable = 1;
    for (k = 0; k < 3; k++) {
        int neg = b->inv_hi[k] < 0;
        if (!slab_bundle_axis_usable(b, r, n, k, nan_axes)) b->usable = 0;
        b->near[k] = (size_t)k + 3 * (size_t)neg;
        b->far[k] = (size_t)k + 3 - 3 * (size_t)neg;
        /* on = o + slack toward the far side, of = o - it (o + -slack is o - slack exactly) */
        if (neg) {
            b->on_lo[k] = e.o_lo[k] - e.s_hi;
            b->on_hi[k] = e.o_hi[k] - e.s_lo;
            b->of_lo[k] = e.o_lo[k] + e.s_lo;
            b->of_hi[k] = e.o_hi[k] + e.s_hi;
        } else {
            b->on_lo[k] = e.o_lo[k] + e.s_lo;
            b->on_hi[k] = e.o_hi[k] + e.s_hi;
            b->of_lo[k] = e.o_lo[k] - e.s_hi;
            b->of_hi[k] = e.o_hi[k] - e.s_lo;
        }
    }
}

/* The least and the greatest of x y over x in [x0, x1], y in [y0, y1],
 * each product rounded (the four products once); both NaN when a product
 * is. */
static void product_range(double x0, double x1, double y0, double y1, double *least, double *greatest)
{
    double a = x0 * y0, b = x0 * y1, c = x1 * y0, d = x1 * y1;
    if (isnan(a + b + c + d)) {
        *least = *greatest = NAN;
        return;
    }
    *least = min2(min2(a, b), min2(c, d));
    *greatest = max2(max2(a, b), max2(c, d));
}

/* The bundle's two windows on the box, from the same products: the outer
 * one within [lo, hi] (their least tmin and greatest tmax), bounds that
 * hold every ray's own window (the least near value, the greatest far
 * value; a NaN product is no constraint); the inner one within [in_lo,
 * in_hi] (their greatest tmin and least tmax), a window within every
 * ray's (the greatest near value, the least far value; NaN: unknown).
 * 0 when the outer one is empty: every ray's own test (dr_slab_meets)
 * would cull the box.  2 when the inner one is not: no ray's own test
 * would cull it (a wrong 2 would cost kernel calls, not answers: the box
 * test only ever culls what the kernels would not hit).  Else 1. */
static int slab_bundle_meets(const slab_bundle *b, const durer_box *box, double lo, double hi, double in_lo,
                             double in_hi)
{
    const double *v = (const double *)(const void *)box;
    double near_hi[3], far_lo[3];
    int k;
    for (k = 0; k < 3; k++) {
        double x0 = v[b->near[k]] - b->on_hi[k], x1 = v[b->near[k]] - b->on_lo[k];
        double y0 = v[b->far[k]] - b->of_hi[k], y1 = v[b->far[k]] - b->of_lo[k];
        double near_lo, far_hi;
        product_range(x0, x1, b->inv_lo[k], b->inv_hi[k], &near_lo, &near_hi[k]);
        product_range(y0, y1, b->inv_lo[k], b->inv_hi[k], &far_lo[k], &far_hi);
        if (!isnan(near_lo)) lo = max2(lo, near_lo - DR_SLAB_TINY);
        if (!isnan(far_hi)) hi = min2(hi, far_hi + DR_SLAB_TINY);
        if (!(lo <= hi)) return 0; /* lo only grows, hi only shrinks */
    }
    for (k = 0; k < 3; k++) {
        if (isnan(near_hi[k]) || isnan(far_lo[k])) return 1;
        in_lo = max2(in_lo, near_hi[k] - DR_SLAB_TINY);
        in_hi = min2(in_hi, far_lo[k] + DR_SLAB_TINY);
    }
    return in_lo <= in_hi ? 2 : 1;
}

#ifdef DR_LANES
/* dr_slab_ray_setup on rays r[i..i+4), each lane by its operations: the
 * slack of the largest |o| (dr_slab_slack), then per axis dr_slab_axis's
 * o +- copysign(slack, 1/d) and its 1/d or NaN; the near plane's side by
 * 1/d's sign bit. */
DR_LANES_TARGET static void slab_setup4(dr_slab_lanes *l, const dr_ray *r, int i, double magnitude)
{
    const __m256d sign = _mm256_set1_pd(-0.0), zero = _mm256_setzero_pd();
    const dr_ray *q0 = &r[i], *q1 = &r[i + 1], *q2 = &r[i + 2], *q3 = &r[i + 3];
    __m256d o[3], inv[3], d[3], om, slack;
    int k;
    o[0] = _mm256_set_pd(q3->o.x, q2->o.x, q1->o.x, q0->o.x);
    o[1] = _mm256_set_pd(q3->o.y, q2->o.y, q1->o.y, q0->o.y);
    o[2] = _mm256_set_pd(q3->o.z, q2->o.z, q1->o.z, q0->o.z);
    inv[0] = _mm256_set_pd(q3->inv_d.x, q2->inv_d.x, q1->inv_d.x, q0->inv_d.x);
    inv[1] = _mm256_set_pd(q3->inv_d.y, q2->inv_d.y, q1->inv_d.y, q0->inv_d.y);
    inv[2] = _mm256_set_pd(q3->inv_d.z, q2->inv_d.z, q1->inv_d.z, q0->inv_d.z);
    d[0] = _mm256_set_pd(q3->d.x, q2->d.x, q1->d.x, q0->d.x);
    d[1] = _mm256_set_pd(q3->d.y, q2->d.y, q1->d.y, q0->d.y);
    d[2] = _mm256_set_pd(q3->d.z, q2->d.z, q1->d.z, q0->d.z);
    {
        __m256d ax = dr_lanes_abs(o[0]), ay = dr_lanes_abs(o[1]), az = dr_lanes_abs(o[2]);
        om = _mm256_blendv_pd(ay, ax, _mm256_cmp_pd(ax, ay, _CMP_GT_OQ)); /* ax > ay ? ax : ay */
        om = _mm256_blendv_pd(az, om, _mm256_cmp_pd(om, az, _CMP_GT_OQ));
    }
    slack = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(DR_SLAB_SLACK), _mm256_add_pd(om, _mm256_set1_pd(magnitude))),
                          _mm256_set1_pd(DBL_MIN));
    for (k = 0; k < 3; k++) {
        __m256d far = _mm256_or_pd(_mm256_andnot_pd(sign, slack), _mm256_and_pd(sign, inv[k])); /* copysign */
        __m256d a = dr_lanes_abs(inv[k]);
        __m256d keep = _mm256_or_pd(_mm256_and_pd(_mm256_cmp_pd(a, _mm256_set1_pd(DBL_MIN), _CMP_GE_OQ),
                                                  _mm256_cmp_pd(a, _mm256_set1_pd(DBL_MAX), _CMP_LE_OQ)),
                                    _mm256_cmp_pd(d[k], zero, _CMP_EQ_OQ));
        _mm256_storeu_pd(l->on[k] + i, _mm256_add_pd(o[k], far));
        _mm256_storeu_pd(l->of[k] + i, _mm256_sub_pd(o[k], far));
        _mm256_storeu_pd(l->inv[k] + i, _mm256_blendv_pd(_mm256_set1_pd(NAN), inv[k], keep));
        _mm256_storeu_pd(l->neg[k] + i, _mm256_and_pd(sign, inv[k]));
    }
}
#endif

void dr_slab_lanes_setup(dr_slab_lanes *l, const dr_ray *r, int n, double magnitude, dr_slab_ray *sr)
{
    int i = 0;
    l->lanes = 0;
#ifdef DR_LANES
    if (n >= DR_LANES && dr_lanes_here())
        for (; i + DR_LANES <= n; i += DR_LANES) slab_setup4(l, r, i, magnitude);
    l->lanes = i;
#endif
    for (; i < n; i++) dr_slab_ray_setup(&sr[i], &r[i], magnitude);
}

#ifdef DR_LANES
/* dr_slab_clip on each lane, every axis: past a miss tmin only grows and
 * tmax only shrinks (a NaN value never wins), so the last test is the
 * scalar loop's answer, which returns at its first missing axis. */
DR_LANES_TARGET static int slab_meets4(const dr_slab_lanes *l, int i, const double *b, const double *tmin,
                                       const double *tmax)
{
    const __m256d tiny = _mm256_set1_pd(DR_SLAB_TINY);
    __m256d t0 = _mm256_loadu_pd(tmin + i), t1 = _mm256_loadu_pd(tmax + i);
    int k;
    for (k = 0; k < 3; k++) {
        __m256d neg = _mm256_loadu_pd(l->neg[k] + i); /* blendv reads the sign bit */
        __m256d lo = _mm256_set1_pd(b[k]), hi = _mm256_set1_pd(b[k + 3]), q = _mm256_loadu_pd(l->inv[k] + i);
        __m256d bn = _mm256_blendv_pd(lo, hi, neg), bf = _mm256_blendv_pd(hi, lo, neg);
        __m256d a = _mm256_sub_pd(_mm256_mul_pd(_mm256_sub_pd(bn, _mm256_loadu_pd(l->on[k] + i)), q), tiny);
        __m256d c = _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(bf, _mm256_loadu_pd(l->of[k] + i)), q), tiny);
        t0 = _mm256_blendv_pd(t0, a, _mm256_cmp_pd(a, t0, _CMP_GT_OQ));
        t1 = _mm256_blendv_pd(t1, c, _mm256_cmp_pd(c, t1, _CMP_LT_OQ));
    }
    return _mm256_movemask_pd(_mm256_cmp_pd(t0, t1, _CMP_LE_OQ));
}
#endif

uint64_t dr_slab_lanes_meet(const dr_slab_lanes *l, const dr_slab_ray *sr, int n, const durer_box *box,
                            const double *tmin, const double *tmax)
{
    uint64_t rays = 0;
    int i = 0;
#ifdef DR_LANES
    for (; i < l->lanes && i < n; i += DR_LANES)
        rays |= (uint64_t)slab_meets4(l, i, (const double *)(const void *)box, tmin, tmax) << i;
#else
    (void)l;
#endif
    for (; i < n; i++) /* none_intersect's steps, ray by ray */
        if (dr_slab_meets(&sr[i], box, tmin[i], tmax[i])) rays |= (uint64_t)1 << i;
    return rays;
}

/* The shapes with a kernel over a bundle's rays (shape.h), each under its
 * feature. */
static dr_bundle_kernel bundle_kernel(durer_object_type type)
{
#if DURER_FEATURE_SPHERE
    if (type == DURER_OBJECT_SPHERE) return dr_sphere_bundle;
#endif
#if DURER_FEATURE_PLANE
    if (type == DURER_OBJECT_PLANE) return dr_plane_bundle;
#endif
    (void)type;
    return NULL;
}

/* An object member's rays in one call of its shape's bundle kernel, each
 * hit taken as none_intersect takes it (dr_object_intersect's ids; later
 * members strictly closer); 0 for a member without one, or when the kernel
 * declines. */
static int kernel_bundle(const durer_scene *s, const durer_member *m, uint64_t rays, const dr_ray *r,
                         const double *tmin, double *tmax, dr_hit *h, int *found)
{
    dr_bundle_kernel kernel = m->kind == DURER_MEMBER_OBJECT ? bundle_kernel(s->objects[m->id].type) : NULL;
    uint64_t hits;
    if (!kernel || !kernel(s, &s->objects[m->id], rays, r, tmin, tmax, h, &hits)) return 0;
    while (hits) {
        int i = dr_lowest_bit64(hits);
        hits &= hits - 1;
        dr_object_hit_ids(s, m->id, &h[i]);
        tmax[i] = h[i].t;
        found[i] = 1;
    }
    return 1;
}

/* Instances within instances whose child groups a bundle walks as bundles
 * again; deeper ones are mapped in for the rays of the bundle still (which
 * takes no frame of its own), their children then walked ray by ray (each
 * level holds a bundle's rays and hits on the stack). */
#define BUNDLE_DEPTH 3

static void none_bundle(const durer_scene *s, const dr_group *g, int n, const dr_ray *r, const double *tmin,
                        double *tmax, dr_hit *h, int *found, int depth, int want_surface);

/* Ray i took member m's hit tmp (none_intersect: later members must be
 * strictly closer). */
static void take(double *tmax, dr_hit *h, int *found, int i, const dr_hit *tmp)
{
    h[i] = *tmp;
    tmax[i] = tmp->t;
    found[i] = 1;
}

/* Instance member m for the rays of mask `rays`: instance_intersect's
 * steps (cast.c) ray by ray, but the rays whose mapped direction needs no
 * scaling (all, but for extreme matrices) go on through the child as one
 * bundle, and rays that share an origin (a camera's) map it once.  The
 * hits' surface points and their bounds are mapped out only when wanted
 * (dr_hit_publish's with_error: a render without shadows reads neither). */
static void instance_bundle(const durer_scene *s, const durer_member *m, const dr_ray *r, const double *tmin,
                            double *tmax, dr_hit *h, int *found, uint64_t rays, int depth, int want_surface)
{
    const dr_instance *in = &s->instances[m->id];
    dr_ray local[DR_BUNDLE_MAX];
    dr_hit tmp[DR_BUNDLE_MAX];
    double lmin[DR_BUNDLE_MAX], lmax[DR_BUNDLE_MAX];
    int lfound[DR_BUNDLE_MAX], ray[DR_BUNDLE_MAX], k = 0, j;
    uint64_t scaled;
    while (rays) {
        ray[k++] = dr_lowest_bit64(rays);
        rays &= rays - 1;
    }
    k = dr_instance_rays(in, r, ray, k, local, ray, &scaled); /* ray[j] becomes local[j]'s */
    while (scaled) {                                          /* ray by ray (extreme matrices) */
        int i = dr_lowest_bit64(scaled);
        dr_hit one = h[i];
        scaled &= scaled - 1;
        if (dr_member_intersect(s, m, &r[i], tmin[i], tmax[i], &one, 0)) take(tmax, h, found, i, &one);
    }
    for (j = 0; j < k; j++) {
        tmp[j] = h[ray[j]];
        lmin[j] = tmin[ray[j]];
        lmax[j] = tmax[ray[j]];
    }
    if (k > 1 && depth < BUNDLE_DEPTH && in->child != DURER_ROOT_GROUP && dr_none_bundle_takes(&s->groups[in->child]))
        none_bundle(s, &s->groups[in->child], k, local, lmin, lmax, tmp, lfound, depth + 1, want_surface);
    else
        for (j = 0; j < k; j++) lfound[j] = dr_group_intersect(s, in->child, &local[j], lmin[j], lmax[j], &tmp[j], 0);
    if (want_surface) dr_instance_hits_out(s, m->id, local, tmp, lfound, k);
    else
        for (j = 0; j < k; j++)
            if (lfound[j]) dr_instance_hit_out(s, m->id, &local[j], &tmp[j], 0); /* the normal and the ids */
    for (j = 0; j < k; j++)
        if (lfound[j]) take(tmax, h, found, ray[j], &tmp[j]);
}

static void none_bundle(const durer_scene *s, const dr_group *g, int n, const dr_ray *r, const double *tmin,
                        double *tmax, dr_hit *h, int *found, int depth, int want_surface)
{
    dr_slab_ray sr[DR_BUNDLE_MAX];
    dr_slab_lanes lanes;
    slab_bundle b;
    size_t k;
    double lo = INFINITY, hi = -INFINITY, tmin_hi = -INFINITY, tmax_lo = INFINITY;
    int i, ready = 0, bounded = 0, stale = 1; /* stale: hi and tmax_lo may be out of date */
    /* bundles through instances: not under option 2, whose child t is scaled */
    int into_instances = DR_METHOD(s->methods.transform, DURER_TRANSFORM_UNNORMALIZED) != DURER_TRANSFORM_NORMALIZED;
    for (i = 0; i < n; i++) {
        found[i] = 0;
        lo = min2(lo, tmin[i]);
        tmin_hi = max2(tmin_hi, tmin[i]);
    }
    for (k = 0; k < g->count; k++) {
        const durer_member *m = &g->members[k];
        int boxed = !dr_none_culls_itself(s, m), all = !boxed;
        uint64_t rays = 0;
        if (boxed) {
            if (!bounded) slab_bundle_setup(&b, r, n, g->magnitude);
            bounded = 1;
            if (stale) /* only a member some ray tested can have moved a tmax */
                for (hi = -INFINITY, tmax_lo = INFINITY, i = 0; i < n; i++) {
                    hi = max2(hi, tmax[i]);
                    tmax_lo = min2(tmax_lo, tmax[i]);
                }
            stale = 0;
            if (b.usable) {
                int meets = slab_bundle_meets(&b, &g->member_bounds[k], lo, hi, tmin_hi, tmax_lo);
                if (!meets) continue;
                all = meets == 2;
            }
            if (!all && !ready) dr_slab_lanes_setup(&lanes, r, n, g->magnitude, sr);
            ready |= !all;
        }
        if (all)
            rays = n == 64 ? ~(uint64_t)0 : ((uint64_t)1 << n) - 1;
        else
            rays = dr_slab_lanes_meet(&lanes, sr, n, &g->member_bounds[k], tmin, tmax);
        stale |= rays != 0;
        if (m->kind == DURER_MEMBER_INSTANCE && into_instances) {
            instance_bundle(s, m, r, tmin, tmax, h, found, rays, depth, want_surface);
            continue;
        }
        if (m->kind == DURER_MEMBER_OBJECT && !boxed && dr_mesh_bundle(s, m->id, rays, r, tmin, tmax, h, found))
            continue; /* a mesh with a BVH: one walk for the bundle */
        if (rays && kernel_bundle(s, m, rays, r, tmin, tmax, h, found)) continue;
        while (rays) {
            dr_hit tmp;
            i = dr_lowest_bit64(rays);
            rays &= rays - 1;
            tmp = h[i];
            if (dr_member_intersect(s, m, &r[i], tmin[i], tmax[i], &tmp, 0)) take(tmax, h, found, i, &tmp);
        }
    }
}

/* A group of at most this many members is looped over by a bundle whatever
 * its structure: every structure answers as the loop does, to the bit
 * (docs/performance.md, "Agreement with brute force, and ties"), and the
 * loop, culling a member once per bundle, costs less than a walk per ray
 * over so few (the course's nine spheres of scene3_09 under a BVH). */
#define BUNDLE_LOOP_MAX 16

int dr_none_bundle_takes(const dr_group *g) { return g->accel_kind == DURER_ACCEL_NONE || g->count <= BUNDLE_LOOP_MAX; }

void dr_none_bundle(const durer_scene *s, const dr_group *g, int n, const dr_ray *r, const double *tmin, double *tmax,
                    dr_hit *h, int *found, int want_surface)
{
    none_bundle(s, g, n, r, tmin, tmax, h, found, 0, want_surface);
}
