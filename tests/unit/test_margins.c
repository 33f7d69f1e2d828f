/* test_margins.c -- the conservative margins that keep issue 15's fast paths
 * exact, each against its exact value (exact_expansion.h), never against
 * durer's own output, on rays and boxes built to graze:
 *
 * - the BVH's box ray (box_ray.h), scalar and AVX2: origins rounded by the
 *   slack to the right side, 1/d toward zero for near planes and away from
 *   zero for far ones, tmin down and tmax up, rows by the direction's signs;
 * - its node tests (dr_box_hit, the AVX2 ones, dr_box_all): no box the exact
 *   ray meets within [tmin, tmax] is culled, and each entry t is at most the
 *   exact one;
 * - a bundle's bounds over its rays (bundle.c through dr_bundle_node_probe):
 *   the bundle keeps every box one of its rays meets exactly, each ray's
 *   own leaf test too, and the bundle's entry t is at most each ray's;
 * - a bundle on a float-precision mesh answers as durer_cast does where the
 *   float kernel hits just outside the mesh's double bounds (bundle.c's
 *   post-walk bounds test);
 * - the instance map's bound on its mapped origin (cast.c
 *   mapped_origin_error): |o' - M^-1 o*| <= oerr for the exact inverse of
 *   the stored M and every o* within the ray's own oerr, by Cramer's rule.
 *
 * Boxes graze: each holds a point o + t d of the ray (t in [tmin, tmax],
 * often at an end) and is rounded to floats tight around it, or reaches
 * out on the side the ray comes from or goes to, so that the ray leaves
 * the box on one axis where it enters on another; some points are floats,
 * so the box is that one point.  Origins at 0, tiny, huge, past FLT_MAX;
 * directions with zeros of either sign and scaled (past 2^+-64);
 * tmin < 0 and -inf. */
#include "testutil.h"
#include "internals.h"
#include "exact_expansion.h"
#include "exact_sign.h"

#include <float.h>

/* ------------------------------------------------------------ random */

static uint64_t next(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return *s >> 11;
}
static int below(uint64_t *s, int n) { return (int)(next(s) % (uint64_t)n); }
static int between(uint64_t *s, int lo, int hi) { return lo + below(s, hi - lo + 1); }
/* A mantissa in [1, 2): all 53 bits, a float's 24, or 1. */
static double mantissa(uint64_t *s)
{
    int kind = below(s, 4);
    double m = 1 + (double)next(s) / 0x1p53;
    if (kind == 0) return 1;
    return kind == 1 ? (double)(float)m < 2 ? (double)(float)m : 1 : m;
}
/* (Each draw in a statement of its own: the order of a call's arguments
 * is unspecified, and every compiler must see the same cases.) */
static double signed_pow(uint64_t *s, int lo, int hi)
{
    double m = mantissa(s), x = ldexp(m, between(s, lo, hi));
    return below(s, 2) ? -x : x;
}

static double origin_component(uint64_t *s)
{
    switch (below(s, 12)) {
    case 0: return 0.0;
    case 1: return -0.0;
    case 2: return signed_pow(s, -120, -20);
    case 3: return signed_pow(s, 10, 60);
    case 4: return signed_pow(s, 100, 125);
    default: return signed_pow(s, -3, 3);
    }
}

/* A direction: components near 2^e, e ordinary or past the set-up's
 * scaling; zeros of either sign. */
static void direction(uint64_t *s, double d[3], int scaled)
{
    int k, e = 0, kind = below(s, 10);
    if (scaled && kind == 0) e = between(s, -90, -64);
    else if (scaled && kind == 1) e = between(s, 64, 100);
    else if (kind <= 3) e = between(s, -30, 30);
    for (k = 0; k < 3; k++) {
        int z = below(s, 8);
        d[k] = z == 0 ? 0.0 : z == 1 ? -0.0 : signed_pow(s, e - 8, e);
    }
    if (d[0] == 0 && d[1] == 0 && d[2] == 0) {
        k = below(s, 3);
        d[k] = signed_pow(s, e - 8, e);
    }
}

static double max_abs3(const double v[3])
{
    double m = fabs(v[0]) > fabs(v[1]) ? fabs(v[0]) : fabs(v[1]);
    return m > fabs(v[2]) ? m : fabs(v[2]);
}

/* A ray parameter: a travel of 2^-40 .. 2^40 units past `from`. */
static double travel(uint64_t *s, const double d[3], double from)
{
    double m = mantissa(s);
    return from + ldexp(m, between(s, -40, 40)) / max_abs3(d);
}

/* tmin and tmax: tmin >= 0 (0, or a travel), or < 0 for `general` rays
 * (-inf or a travel back); tmax inf or a travel past tmin. */
static void t_range(uint64_t *s, const double d[3], int general, double *tmin, double *tmax)
{
    int kind = below(s, 4);
    if (general) *tmin = kind < 2 ? -INFINITY : -travel(s, d, 0);
    else *tmin = kind < 2 ? 0 : travel(s, d, 0);
    *tmax = below(s, 3) == 0 ? INFINITY : travel(s, d, *tmin > 0 ? *tmin : 0);
}

/* A t in [tmin, tmax]: often an end. */
static double t_within(uint64_t *s, const double d[3], double tmin, double tmax)
{
    int kind = below(s, 5);
    double t;
    if (kind == 0 && tmin > -INFINITY) return tmin;
    if (kind == 1 && tmax < INFINITY) return tmax;
    if (kind == 2 && tmin <= 0 && tmax >= 0) return 0;
    t = tmin > -INFINITY ? travel(s, d, tmin) : tmax < INFINITY && below(s, 2) ? -travel(s, d, -tmax) : -travel(s, d, 0);
    return t > tmax ? tmax : t < tmin ? tmin : t;
}

/* ----------------------------------------------- exact ray and box */

/* x = o + t d exactly; 0 when the product underflows. */
static int ray_point(double o, double d, double t, ee *x)
{
    ee p, a;
    if (!ee_prod_exact(t, d) || !(fabs(t * d) < INFINITY)) return 0;
    ee_prod2(t, d, &p);
    ee_set(&a, o);
    ee_add(&a, &p, x);
    return 1;
}

static int ee_vs_double(const ee *x, double f)
{
    ee g;
    ee_set(&g, f);
    return ee_cmp(x, &g);
}

/* The greatest float <= x and the least >= x; 0 past FLT_MAX. */
static int float_around(const ee *x, float *lo, float *hi)
{
    double approx = 0;
    float f;
    int i;
    for (i = 0; i < x->n; i++) approx += x->c[i];
    if (!(fabs(approx) <= FLT_MAX)) return 0;
    f = (float)approx;
    while (ee_vs_double(x, f) < 0) f = nextafterf(f, -INFINITY);
    while (f < FLT_MAX && ee_vs_double(x, nextafterf(f, INFINITY)) >= 0) f = nextafterf(f, INFINITY);
    if (!(fabs(f) <= FLT_MAX)) return 0;
    *lo = f;
    *hi = ee_vs_double(x, f) == 0 ? f : nextafterf(f, INFINITY);
    return fabs(*hi) <= FLT_MAX;
}

/* r = e b, 0 when some product underflows (then r is not exact). */
static int scale_exact(const ee *e, double b, ee *r)
{
    int i;
    for (i = 0; i < e->n; i++)
        if (!ee_prod_exact(e->c[i], b)) return 0;
    ee_scale(e, b, r);
    return 1;
}

/* Whether the exact ray o + t d meets the box [lo, hi] (floats) for some t
 * in [tmin, tmax], both ends closed: per axis of d != 0 the entry A_k / |d_k|
 * and the exit B_k / |d_k| (A, B exact), compared by cross products; an
 * axis of d = 0 holds the origin or is missed.  -1 when some product
 * underflows. */
static int exact_meets(const double o[3], const double d[3], const float lo[3], const float hi[3], double tmin,
                       double tmax)
{
    ee a[3], b[3], x, y, z;
    double ad[3];
    int j, k, live[3];
    for (k = 0; k < 3; k++) {
        live[k] = d[k] != 0;
        if (!live[k]) {
            if (!(lo[k] <= o[k] && o[k] <= hi[k])) return 0;
            continue;
        }
        ad[k] = fabs(d[k]);
        /* (plane - o) sgn(d): the near plane is lo for d > 0 */
        if (d[k] > 0) ee_diff2(lo[k], o[k], &a[k]), ee_diff2(hi[k], o[k], &b[k]);
        else ee_diff2(o[k], hi[k], &a[k]), ee_diff2(o[k], lo[k], &b[k]);
    }
    for (j = 0; j < 3; j++) {
        if (!live[j]) continue;
        for (k = 0; k < 3; k++) { /* entry_j <= exit_k */
            if (!live[k] || j == k) continue;
            if (!scale_exact(&a[j], ad[k], &x) || !scale_exact(&b[k], ad[j], &y)) return -1;
            if (ee_cmp(&x, &y) > 0) return 0;
        }
        if (tmin > -INFINITY) { /* tmin <= exit_j */
            if (!ee_prod_exact(tmin, ad[j])) return -1;
            ee_prod2(tmin, ad[j], &z);
            if (ee_cmp(&z, &b[j]) > 0) return 0;
        }
        if (tmax < INFINITY) { /* entry_j <= tmax */
            if (!ee_prod_exact(tmax, ad[j])) return -1;
            ee_prod2(tmax, ad[j], &z);
            if (ee_cmp(&a[j], &z) > 0) return 0;
        }
    }
    return tmin <= tmax;
}

/* Whether tau <= the exact entry of the ray into the box, max(tmin,
 * entries): tau <= tmin, or tau |d_j| <= A_j on some axis; -1 when a
 * product underflows. */
static int at_most_entry(const double o[3], const double d[3], const float lo[3], const float hi[3], double tmin,
                         double tau)
{
    int k;
    if (tau <= tmin) return 1;
    for (k = 0; k < 3; k++) {
        ee a, z;
        if (d[k] == 0) continue;
        if (d[k] > 0) ee_diff2(lo[k], o[k], &a);
        else ee_diff2(o[k], hi[k], &a);
        if (!ee_prod_exact(tau, fabs(d[k]))) return -1;
        ee_prod2(tau, fabs(d[k]), &z);
        if (ee_cmp(&z, &a) <= 0) return 1;
    }
    return 0;
}

/* A box around o + t d: tight floats around the point, each axis reaching
 * out on no side, the side the ray comes from, the side it goes to, or
 * both; 0 when the point is past FLT_MAX (or not exact). */
static int graze_box(uint64_t *s, const double o[3], const double d[3], double t, float lo[3], float hi[3])
{
    int k;
    for (k = 0; k < 3; k++) {
        ee x;
        int mode = below(s, 6);
        double ext;
        if (!ray_point(o[k], d[k], t, &x) || !float_around(&x, &lo[k], &hi[k])) return 0;
        ext = ldexp(fabs((double)hi[k]) + 0x1p-100, -between(s, 0, 30));
        if (mode == 1 || mode == 3) { /* back: where the ray comes from */
            if (d[k] >= 0) lo[k] = (float)fmax((double)lo[k] - ext, -FLT_MAX);
            else hi[k] = (float)fmin((double)hi[k] + ext, FLT_MAX);
        }
        if (mode == 2 || mode == 3) { /* ahead */
            if (d[k] >= 0) hi[k] = (float)fmin((double)hi[k] + ext, FLT_MAX);
            else lo[k] = (float)fmax((double)lo[k] - ext, -FLT_MAX);
        }
        /* a rounded reach that came back inside the point stays the point's */
        if (ee_vs_double(&x, lo[k]) < 0) lo[k] = nextafterf(lo[k], -INFINITY);
        if (ee_vs_double(&x, hi[k]) > 0) hi[k] = nextafterf(hi[k], INFINITY);
    }
    return 1;
}

/* A ray through a float point p at t = 2^j: o = p - t d, kept only when that
 * is exact (then the point box [p, p] is met at t alone). */
static int ray_through_float_point(double o[3], const double d[3], double t)
{
    int k;
    for (k = 0; k < 3; k++) {
        double near = o[k] + t * d[k];
        float p;
        ee x;
        if (!(fabs(near) <= FLT_MAX)) return 0; /* (a float conversion out of range is undefined) */
        p = (float)near;
        if (!(fabs(p) <= FLT_MAX)) return 0;
        o[k] = (double)p - t * d[k];
        if (!ray_point(o[k], d[k], t, &x) || ee_vs_double(&x, p) != 0) return 0;
    }
    return 1;
}

/* The oracle itself: signs of a b + c d - e f - g (near-cancelling half the
 * time) and of (a + b) c d - e by expansions, against exact_sign.h's
 * integers, on 5 10^4 cases within the integers' range. */
static void test_expansions_agree_with_integers(void **state)
{
    uint64_t seed = 4;
    int n, k;
    (void)state;
    for (n = 0; n < 50000; n++) {
        double v[7];
        ex_int x[7], sum;
        ee p, q, r, t;
        for (k = 0; k < 7; k++) v[k] = signed_pow(&seed, -30, 15); /* products and sums within 2^33 */
        if (below(&seed, 2)) v[4] = v[0], v[5] = v[1] * (1 + (double)below(&seed, 3) * 0x1p-52);
        if (below(&seed, 2)) v[6] = v[0] * v[1] + v[2] * v[3] - v[4] * v[5];
        for (k = 0; k < 7; k++) assert_true(ex_from_double(v[k], &x[k]));
        /* a b + c d - e f - g, both ways */
        sum = ex_sub(ex_add(ex_mul(x[0], x[1]), ex_mul(x[2], x[3])), ex_mul(x[4], x[5]));
        {
            ex_int one;
            assert_true(ex_from_double(1, &one));
            sum = ex_sub(sum, ex_mul(x[6], one)); /* g at the products' scale */
        }
        ee_prod2(v[0], v[1], &p);
        ee_prod2(v[2], v[3], &q);
        ee_add(&p, &q, &r);
        ee_prod2(v[4], -v[5], &p);
        ee_add(&r, &p, &t);
        ee_set(&p, -v[6]);
        ee_add(&t, &p, &r);
        assert_int_equal(ee_sign(&r), ex_sign(sum));
        /* (a + b) c d - e: a sum scaled twice */
        ee_sum2(v[0], v[1], &p);
        ee_scale(&p, v[2], &q);
        ee_scale(&q, v[3], &r);
        sum = ex_mul(ex_mul(ex_add(x[0], x[1]), x[2]), x[3]);
        {
            ex_int one, e1;
            assert_true(ex_from_double(1, &one));
            e1 = ex_mul(ex_mul(x[4], one), one);
            sum = ex_sub(sum, e1);
        }
        ee_set(&p, -v[4]);
        ee_add(&r, &p, &q);
        assert_int_equal(ee_sign(&q), ex_sign(sum));
        /* det[v1 - v0; v2 - v0; p - v0]: products of three differences */
        {
            durer_vec3 a0 = tv3(v[0], v[1], v[2]), a1 = tv3(v[3], v[4], v[5]), a2 = tv3(v[6], v[0], v[3]);
            durer_vec3 pt = below(&seed, 2) ? tv3(v[1], v[2], v[4]) : tv3(v[0], v[4], v[6]); /* the latter on the plane of a vertex */
            const double *w0 = &a0.x, *w1 = &a1.x, *w2 = &a2.x, *wp = &pt.x;
            ee e1[3], e2[3], w[3], c, m1, m2, det, term;
            for (k = 0; k < 3; k++) ee_diff2(w1[k], w0[k], &e1[k]), ee_diff2(w2[k], w0[k], &e2[k]),
                                    ee_diff2(wp[k], w0[k], &w[k]);
            det.n = 0;
            for (k = 0; k < 3; k++) { /* e1_k (e2 x w)_k */
                int j = (k + 1) % 3, l = (k + 2) % 3;
                ee_mul(&e2[j], &w[l], &m1);
                ee_mul(&e2[l], &w[j], &m2);
                ee_neg(&m2);
                ee_add(&m1, &m2, &c);
                ee_mul(&e1[k], &c, &term);
                ee_add(&det, &term, &m1);
                ee_copy(&m1, &det);
            }
            assert_int_equal(ee_sign(&det), ex_orient(a0, a1, a2, pt, 1));
        }
    }
}

/* --------------------------------------------------- the set-up */

typedef struct setup_values {
    float on[3], of[3], in[3], ifar[3], tmin;
    size_t rn[3], rf[3];
    double tscale;
    int general, unbounded;
} setup_values;

static setup_values scalar_values(const dr_box_ray *br)
{
    setup_values v;
    int k;
    for (k = 0; k < 3; k++) {
        v.on[k] = br->on[k], v.of[k] = br->of[k], v.in[k] = br->in[k], v.ifar[k] = br->ifar[k];
        v.rn[k] = br->rn[k], v.rf[k] = br->rf[k];
    }
    v.tmin = br->tmin, v.tscale = br->tscale, v.general = br->general, v.unbounded = br->unbounded;
    return v;
}

/* o - s or o + s (sign) against a rounded origin: the sign of r - (o +-
 * s) for s = 2^-30 (max |o| + magnitude), exact. */
static int rounded_vs_slack(float r, double o, const double ov[3], double magnitude, int sign)
{
    ee sum, slack, x, y, z;
    ee_sum2(max_abs3(ov), magnitude, &sum);
    ee_scale(&sum, sign > 0 ? 0x1p-30 : -0x1p-30, &slack);
    ee_set(&x, o);
    ee_add(&x, &slack, &y); /* o +- s */
    ee_set(&z, r);
    return ee_cmp(&z, &y);
}

/* Every value of the set-up on its right side of the exact one. */
static void check_setup(const setup_values *v, const double o[3], const double d[3], double tmin, double magnitude)
{
    const size_t row = DR_BVH_WIDTH * sizeof(float);
    double m = max_abs3(d), tscale = v->tscale, mant;
    int k, e;
    assert_int_equal(v->general, !(tmin >= 0));
    mant = frexp(tscale, &e);
    assert_true(mant == 0.5); /* a power of two */
    e -= 1;
    /* scaled only past 2^+-64, and then to within [1, 2) */
    if (m >= 0x1p-64 && m <= 0x1p64) assert_true(tscale == 1);
    else assert_true(m / tscale >= 1 && m / tscale < 2);
    /* tmin rounded down (box units): tmin_f / tscale <= tmin */
    assert_true(ldexp((double)v->tmin, -e) <= tmin);
    if (v->unbounded) {
        assert_true(max_abs3(o) >= 0x1p127);
        return;
    }
    for (k = 0; k < 3; k++) {
        int neg = signbit(d[k]) != 0;
        double dk = ldexp(d[k], -e); /* exact: |d| past 2^-200 */
        assert_int_equal(v->rn[k], ((size_t)k + 3 * (size_t)neg) * row);
        assert_int_equal(v->rf[k], ((size_t)k + 3 - 3 * (size_t)neg) * row);
        /* the near plane's origin past o + s toward the far side, the far plane's past o - s */
        assert_true(rounded_vs_slack(v->on[k], o[k], o, magnitude, neg ? -1 : 1) * (neg ? -1 : 1) >= 0);
        assert_true(rounded_vs_slack(v->of[k], o[k], o, magnitude, neg ? 1 : -1) * (neg ? 1 : -1) >= 0);
        if (dk == 0) { /* 1/d infinite, with d's sign */
            assert_true(isinf(v->in[k]) && isinf(v->ifar[k]));
            assert_int_equal(signbit(v->in[k]) != 0, neg);
            assert_int_equal(signbit(v->ifar[k]) != 0, neg);
            continue;
        }
        /* 0 < in d <= 1 <= ifar d, exactly (fma rounds once, keeping the sign) */
        assert_int_equal(signbit(v->in[k]) != 0, neg);
        assert_int_equal(signbit(v->ifar[k]) != 0, neg);
        assert_true(v->in[k] != 0 && fma(fabs((double)v->in[k]), fabs(dk), -1) <= 0);
        assert_true(isinf(v->ifar[k]) || fma(fabs((double)v->ifar[k]), fabs(dk), -1) >= 0);
    }
}

#ifdef DR_BVH_AVX2
DR_AVX2 static void setup_avx2(dr_box_ray *br, const dr_ray *r, double tmin, double magnitude)
{
    dr_box_ray_setup_avx2(br, r, tmin, magnitude);
}
/* What the AVX2 walk reads of its set-up: the lanes (1/d negated), rows, tmin. */
DR_AVX2 static setup_values avx2_values(const dr_box_ray *br)
{
    setup_values v = scalar_values(br);
    float lane[8];
    int k;
    for (k = 0; k < 3; k++) {
        _mm256_storeu_ps(lane, br->v8[0][k]), v.on[k] = lane[0];
        _mm256_storeu_ps(lane, br->v8[1][k]), v.of[k] = lane[0];
        _mm256_storeu_ps(lane, br->v8[2][k]), v.in[k] = -lane[0]; /* the lanes hold -in, -ifar (dr_box_hit8) */
        _mm256_storeu_ps(lane, br->v8[3][k]), v.ifar[k] = -lane[0];
    }
    return v;
}
DR_AVX2 static int hit_avx2(const dr_bvh_node *n, const dr_box_ray *br, float tmax, float *tnear, int plain)
{
    return plain ? dr_box_hit_avx2_plain(n->b, br, tmax, tnear) : dr_box_hit_avx2(n->b, br, tmax, tnear);
}
#endif

static void child_box(const dr_bvh_node *n, int c, float lo[3], float hi[3])
{
    int k;
    for (k = 0; k < 3; k++) lo[k] = n->b[k][c], hi[k] = n->b[k + 3][c];
}

/* Which used children the ray meets exactly (-1: undecided), counted. */
static void exact_children(const dr_bvh_node *n, const int *used, const double o[3], const double d[3], double tmin,
                           double tmax, int *meets, long *met, long *unknown)
{
    int c;
    for (c = 0; c < DR_BVH_WIDTH; c++) {
        float lo[3], hi[3];
        child_box(n, c, lo, hi);
        meets[c] = used[c] ? exact_meets(o, d, lo, hi, tmin, tmax) : 0;
        *unknown += meets[c] < 0;
        *met += meets[c] > 0;
    }
}

/* A node's test as the walk makes it (walk.h): every used child the ray
 * meets exactly is in the mask, with an entry t at most the exact one; an
 * unused slot never is. */
static void check_node(const dr_bvh_node *n, const int *used, const int *meets, unsigned mask, const float *tnear,
                       double tscale, const double o[3], const double d[3], double tmin, double tmax)
{
    int c, e;
    frexp(tscale, &e);
    for (c = 0; c < DR_BVH_WIDTH; c++) {
        float lo[3], hi[3];
        if (!used[c]) assert_false(mask >> c & 1);
        if (meets[c] <= 0) continue;
        if (!(mask >> c & 1)) fail_msg("child %d met exactly but culled (tmin %.17g, tmax %.17g)", c, tmin, tmax);
        child_box(n, c, lo, hi);
        if (at_most_entry(o, d, lo, hi, tmin, ldexp((double)tnear[c], 1 - e)) == 0)
            fail_msg("child %d: entry %.9g above the exact one", c, (double)tnear[c]);
    }
}

static float *node_store;
static dr_bvh_node *aligned_node(void)
{
    void *p = NULL;
    if (!node_store) assert_int_equal(posix_memalign(&p, 64, sizeof(dr_bvh_node)), 0), node_store = (float *)p;
    return (dr_bvh_node *)(void *)node_store;
}

/* Up to 8 boxes grazing ray (o, d) at t's within [tmin, tmax] of ray `who`
 * of a set, a slot left unused now and then; *magnitude the largest
 * |coordinate|, or more. */
typedef void (*pick_ray)(void *ctx, uint64_t *s, const double **o, const double **d, double *tmin, double *tmax,
                         double *point_t, int *point_always);
static void fill_node(uint64_t *s, dr_bvh_node *n, int *used, double *magnitude, pick_ray pick, void *ctx)
{
    int c, k;
    double mag = 0;
    for (c = 0; c < DR_BVH_WIDTH; c++) {
        const double *o, *d;
        double tmin, tmax, t, point_t;
        float lo[3], hi[3];
        int always;
        pick(ctx, s, &o, &d, &tmin, &tmax, &point_t, &always);
        t = point_t == point_t && (always || below(s, 2)) ? point_t : t_within(s, d, tmin, tmax);
        used[c] = below(s, 10) != 0 && graze_box(s, o, d, t, lo, hi);
        for (k = 0; k < 3; k++) {
            n->b[k][c] = used[c] ? lo[k] : INFINITY;
            n->b[k + 3][c] = used[c] ? hi[k] : -INFINITY;
            if (used[c]) mag = fmax(mag, fmax(fabs((double)lo[k]), fabs((double)hi[k])));
        }
        n->ref[c] = c;
        n->count[c] = 1;
    }
    *magnitude = below(s, 4) ? mag : ldexp(mag, between(s, 0, 10));
}

typedef struct one_ray {
    double o[3], d[3], tmin, tmax;
    double point_t;   /* where the ray crosses a float point, or NaN */
    int point_always; /* every box at that point */
} one_ray;
static void pick_one(void *ctx, uint64_t *s, const double **o, const double **d, double *tmin, double *tmax,
                     double *point_t, int *point_always)
{
    const one_ray *r = (const one_ray *)ctx;
    (void)s;
    *o = r->o, *d = r->d, *tmin = r->tmin, *tmax = r->tmax, *point_t = r->point_t, *point_always = r->point_always;
}

static durer_vec3 vec(const double v[3]) { return tv3(v[0], v[1], v[2]); }

/* The box ray's set-up and the node tests, scalar and AVX2, on 150 000 rays
 * with up to eight grazing boxes each. */
static void test_box_ray_never_culls_a_met_box(void **state)
{
    uint64_t seed = 1;
    long met = 0, unknown = 0, rays = 0;
    dr_bvh_node *n = aligned_node();
    int i;
    (void)state;
    for (i = 0; i < 150000; i++) {
        one_ray r1;
        dr_ray r;
        dr_box_ray br;
        int used[DR_BVH_WIDTH], meets[DR_BVH_WIDTH], k, general = below(&seed, 4) == 0;
        unsigned mask;
        float tnear[DR_BVH_WIDTH], tmaxf;
        double magnitude;
        for (k = 0; k < 3; k++) r1.o[k] = origin_component(&seed);
        if (below(&seed, 200) == 0) { /* past FLT_MAX */
            k = below(&seed, 3);
            r1.o[k] = signed_pow(&seed, 128, 130);
        }
        direction(&seed, r1.d, 1);
        t_range(&seed, r1.d, general, &r1.tmin, &r1.tmax);
        r1.point_t = NAN;
        r1.point_always = 0;
        if (below(&seed, 16) == 0) { /* from 0, every box the point 0 (magnitude 0: no slack) */
            for (k = 0; k < 3; k++) r1.o[k] = below(&seed, 2) ? 0.0 : -0.0;
            r1.tmin = general ? -INFINITY : 0;
            r1.point_t = 0;
            r1.point_always = 1;
        } else if (below(&seed, 4) == 0) { /* through a float point at a power of two: a point box */
            double t = ldexp(1.0, between(&seed, -10, 10)), o[3];
            int ends = below(&seed, 4);
            memcpy(o, r1.o, sizeof o);
            if (ray_through_float_point(o, r1.d, t)) {
                memcpy(r1.o, o, sizeof o);
                r1.point_t = t;
                if (general) r1.tmin = -INFINITY;
                else if (r1.tmin > t || ends & 1) r1.tmin = ends & 1 ? t : 0;
                if (r1.tmax < t || ends & 2) r1.tmax = t;
            }
        }
        fill_node(&seed, n, used, &magnitude, pick_one, &r1);
        dr_ray_setup(&r, vec(r1.o), vec(r1.d));
        dr_box_ray_setup_lanes(&br, &r, r1.tmin, magnitude);
        {
            setup_values v = scalar_values(&br);
            check_setup(&v, r1.o, r1.d, r1.tmin, magnitude);
        }
        tmaxf = dr_box_tmax(&br, r1.tmax);
        {
            int e;
            frexp(br.tscale, &e);
            assert_true(ldexp((double)tmaxf, 1 - e) >= r1.tmax); /* rounded up */
        }
        exact_children(n, used, r1.o, r1.d, r1.tmin, r1.tmax, meets, &met, &unknown);
        mask = (unsigned)(br.unbounded ? dr_box_all(n->b, &br, tnear) : dr_box_hit(n->b, &br, tmaxf, tnear));
        check_node(n, used, meets, mask, tnear, br.tscale, r1.o, r1.d, r1.tmin, r1.tmax);
#ifdef DR_BVH_AVX2
        if (dr_bvh_avx2()) {
            dr_box_ray b8;
            setup_values v;
            setup_avx2(&b8, &r, r1.tmin, magnitude);
            v = avx2_values(&b8);
            check_setup(&v, r1.o, r1.d, r1.tmin, magnitude);
            tmaxf = dr_box_tmax(&b8, r1.tmax);
            if (b8.unbounded) mask = (unsigned)dr_box_all(n->b, &b8, tnear);
            else mask = (unsigned)hit_avx2(n, &b8, tmaxf, tnear, 0);
            check_node(n, used, meets, mask, tnear, b8.tscale, r1.o, r1.d, r1.tmin, r1.tmax);
            if (dr_box_ray_plain(&b8)) {
                mask = (unsigned)hit_avx2(n, &b8, tmaxf, tnear, 1);
                check_node(n, used, meets, mask, tnear, b8.tscale, r1.o, r1.d, r1.tmin, r1.tmax);
            }
        }
#endif
        rays++;
    }
    print_message("box ray: %ld rays, %ld met boxes checked, %ld undecided\n", rays, met, unknown);
    /* the boxes were built to be met: nearly all are, and decided */
    assert_true(met > rays * 5);
    assert_true(unknown < rays / 100);
}

/* --------------------------------------------------------- bundles */

typedef struct bundle_rays {
    int n;
    double o[DR_BUNDLE_MAX][3], d[DR_BUNDLE_MAX][3], tmin[DR_BUNDLE_MAX], tmax[DR_BUNDLE_MAX];
} bundle_rays;

static void pick_bundle_ray(void *ctx, uint64_t *s, const double **o, const double **d, double *tmin, double *tmax,
                            double *point_t, int *point_always)
{
    const bundle_rays *b = (const bundle_rays *)ctx;
    int i = below(s, b->n);
    *o = b->o[i], *d = b->d[i], *tmin = b->tmin[i], *tmax = b->tmax[i], *point_t = NAN, *point_always = 0;
}

/* Rays of one bundle: one origin (a perspective camera: the AVX2 join four
 * at a time), one direction and tmin (an orthographic one), or neither; all
 * of one sign per axis and one kind of tmin. */
static void make_bundle(uint64_t *s, bundle_rays *b)
{
    double o0[3], d0[3];
    int i, k, kind = below(s, 3), general = below(s, 4) == 0, same_t = below(s, 2);
    b->n = below(s, 4) ? between(s, 2, 16) : between(s, 17, DR_BUNDLE_MAX);
    for (k = 0; k < 3; k++) o0[k] = origin_component(s);
    direction(s, d0, 0);
    for (i = 0; i < b->n; i++) {
        for (k = 0; k < 3; k++) {
            double step = ((double)below(s, 2001) - 1000) / 1000;
            b->o[i][k] = kind == 0 || i == 0 ? o0[k] : o0[k] + ldexp(step, between(s, -30, 0)) * (fabs(o0[k]) + 1);
            b->d[i][k] = kind == 1 || i == 0 || d0[k] == 0 ? d0[k] : d0[k] * (1 + ((double)below(s, 2001) - 1000) / 4000);
        }
        if (i == 0 || !same_t) t_range(s, b->d[i], general, &b->tmin[i], &b->tmax[i]);
        else b->tmin[i] = b->tmin[0], b->tmax[i] = below(s, 2) ? b->tmax[0] : INFINITY;
    }
}

/* A bundle's node test and its rays' leaf tests (bundle.c, through
 * dr_bundle_node_probe) on 30 000 bundles of 2 .. 64 rays: every box a ray
 * meets exactly is kept by the bundle and by that ray, and the bundle's
 * entry t is at most that ray's exact one. */
static void test_bundle_never_culls_a_met_box(void **state)
{
#if DURER_FEATURE_RENDER
    uint64_t seed = 2;
    long met = 0, unknown = 0, bundles = 0, refused = 0;
    dr_bvh_node *n = aligned_node();
    static bundle_rays b;
    int m;
    (void)state;
    for (m = 0; m < 30000; m++) {
        dr_ray r[DR_BUNDLE_MAX];
        const dr_ray *rp[DR_BUNDLE_MAX];
        int used[DR_BVH_WIDTH], i, c;
        unsigned mask;
        float tnear[DR_BVH_WIDTH];
        uint64_t rays[DR_BVH_WIDTH];
        double magnitude;
        make_bundle(&seed, &b);
        fill_node(&seed, n, used, &magnitude, pick_bundle_ray, &b);
        for (i = 0; i < b.n; i++) {
            dr_ray_setup(&r[i], vec(b.o[i]), vec(b.d[i]));
            rp[i] = &r[i];
        }
        if (!dr_bundle_node_probe(rp, b.n, b.tmin, b.tmax, magnitude, n, &mask, tnear, rays)) {
            refused++;
            continue;
        }
        bundles++;
        for (c = 0; c < DR_BVH_WIDTH; c++) {
            float lo[3], hi[3];
            if (!used[c]) {
                assert_false(mask >> c & 1);
                continue;
            }
            child_box(n, c, lo, hi);
            for (i = 0; i < b.n; i++) {
                int meets = exact_meets(b.o[i], b.d[i], lo, hi, b.tmin[i], b.tmax[i]);
                if (meets < 0) unknown++;
                if (meets <= 0) continue;
                met++;
                if (!(mask >> c & 1)) fail_msg("bundle %d: child %d met exactly by ray %d but culled", m, c, i);
                if (!(rays[c] >> i & 1)) fail_msg("bundle %d: ray %d culls child %d, which it meets", m, i, c);
                if (at_most_entry(b.o[i], b.d[i], lo, hi, b.tmin[i], (double)tnear[c]) == 0)
                    fail_msg("bundle %d: child %d's entry %.9g beyond ray %d's", m, c, (double)tnear[c], i);
            }
        }
    }
    print_message("bundles: %ld (%ld refused), %ld met ray-boxes checked, %ld undecided\n", bundles, refused, met, unknown);
    assert_true(refused < bundles / 100);
    assert_true(met > bundles * 5);
    assert_true(unknown < met / 100);
#else
    (void)state;
    skip();
#endif
}

/* bundle.c's walk leaves a ray's hit only if the ray meets the mesh's
 * double bounds, as mesh_bvh_intersect tests first.  With double kernels
 * that test cannot fail on a hit (slab.h: the slack covers their error);
 * a float kernel sees the vertices rounded to float, up to half a float
 * ulp outside those bounds (far more than the slack), and hits there.
 * Here x = 1 + 2^-22 + 2^-25 rounds down to 1 + 2^-22, and the rays cross
 * z = 0 at x = 1 + 2^-22 + 2^-26: inside the float triangle, outside the
 * double bounds by 2^-26 (the slack is 3 2^-30).  durer_cast misses them;
 * so must the bundle. */
static void test_bundle_keeps_the_mesh_bounds_test(void **state)
{
#if DURER_FEATURE_RENDER && DURER_FEATURE_FLOAT
    const double x = 1 + 0x1p-22 + 0x1p-25;
    const durer_vec3 v[4] = {{x, 0, 0}, {x, 1, 0}, {x + 1, 0.5, 0}, {x + 1, 1, 0}};
    const uint32_t idx[6] = {0, 1, 2, 1, 3, 2};
    durer_scene *s = durer_scene_create();
    durer_ray rays[4];
    durer_hit hits[4], one;
    int results[4], i;
    uint32_t id;
    (void)state;
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_PRECISION, DURER_PRECISION_FLOAT), DURER_OK);
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_ACCEL, DURER_ACCEL_BVH), DURER_OK);
    assert_int_equal(durer_scene_add_mesh(s, DURER_ROOT_GROUP, v, 4, idx, 2, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    for (i = 0; i < 4; i++) {
        rays[i] = tray(tv3(1 + 0x1p-22, 0.2 + 0.2 * i, 1), tv3(0x1p-26, 0, -1));
        rays[i].tmax = INFINITY;
    }
    dr_cast_bundle(s, rays, 4, hits, results, 1);
    for (i = 0; i < 4; i++) {
        assert_int_equal(durer_cast(s, &rays[i], &one), DURER_MISS);
        assert_int_equal(results[i], DURER_MISS);
    }
    durer_scene_free(s);
#else
    (void)state;
    skip();
#endif
}

/* ------------------------------------------------------- instances */

/* A rotation from a random unit quaternion (row-major 3x3). */
static void rotation(uint64_t *s, double r[9])
{
    double q[4], len = 0;
    int k;
    for (k = 0; k < 4; k++) q[k] = (double)next(s) / 0x1p52 - 1, len += q[k] * q[k];
    len = sqrt(len);
    for (k = 0; k < 4; k++) q[k] /= len;
    r[0] = 1 - 2 * (q[2] * q[2] + q[3] * q[3]), r[1] = 2 * (q[1] * q[2] - q[0] * q[3]), r[2] = 2 * (q[1] * q[3] + q[0] * q[2]);
    r[3] = 2 * (q[1] * q[2] + q[0] * q[3]), r[4] = 1 - 2 * (q[1] * q[1] + q[3] * q[3]), r[5] = 2 * (q[2] * q[3] - q[0] * q[1]);
    r[6] = 2 * (q[1] * q[3] - q[0] * q[2]), r[7] = 2 * (q[2] * q[3] + q[0] * q[1]), r[8] = 1 - 2 * (q[1] * q[1] + q[2] * q[2]);
}

/* M's linear part: R1 diag(s) R2, scales 2^+-60 uniform, anisotropic to
 * 2^+-40, or one axis 2^-10 .. 2^-40 of the others (near-singular); or
 * random entries.  Its translation 0, ordinary, or up to 2^72 (beyond 256
 * |M| |o'|, where cast.c sums the residual exactly, and below it). */
static void instance_matrix(uint64_t *s, double m[16])
{
    double r1[9], r2[9], sc[3], a[9];
    int i, j, k, kind = below(s, 5), big = between(s, -60, 60);
    rotation(s, r1);
    rotation(s, r2);
    for (k = 0; k < 3; k++) {
        double m = mantissa(s);
        sc[k] = ldexp(m, kind == 1 ? between(s, -40, 40) : big);
    }
    if (kind == 2) {
        k = below(s, 3);
        sc[k] *= ldexp(1.0, -between(s, 10, 40));
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            a[3 * i + j] = 0;
            for (k = 0; k < 3; k++) a[3 * i + j] += r1[3 * i + k] * sc[k] * r2[3 * k + j];
            if (kind == 3) a[3 * i + j] = signed_pow(s, big - 2, big);
        }
    memset(m, 0, 16 * sizeof *m);
    for (i = 0; i < 3; i++) {
        int tk = below(s, 4);
        for (j = 0; j < 3; j++) m[4 * i + j] = a[3 * i + j];
        m[4 * i + 3] = tk == 0 ? 0 : tk == 1 ? signed_pow(s, big - 4, big + 4) : signed_pow(s, 0, 72);
    }
    m[15] = 1;
}

/* The 2x2 minor of a (3x3) without row i and column k, signed: cofactor C_ik. */
static int cofactor(const double *m, int i, int k, ee *c)
{
    int r0 = i == 0 ? 1 : 0, r1 = i == 2 ? 1 : 2, c0 = k == 0 ? 1 : 0, c1 = k == 2 ? 1 : 2;
    double a = m[4 * r0 + c0], b = m[4 * r0 + c1], cc = m[4 * r1 + c0], d = m[4 * r1 + c1];
    ee x, y;
    if (!ee_prod_exact(a, d) || !ee_prod_exact(b, cc)) return 0;
    ee_prod2(a, d, &x);
    ee_prod2(b, -cc, &y);
    ee_add(&x, &y, c);
    if ((i + k) % 2) ee_neg(c);
    return 1;
}

/* r += e b, exactly; 0 when a product underflows. */
static int add_scaled(ee *r, const ee *e, double b)
{
    ee p, sum;
    if (!scale_exact(e, b, &p)) return 0;
    ee_add(r, &p, &sum);
    ee_copy(&sum, r);
    return 1;
}

/* |o'_k - x_k| + sum_i |(M^-1)_ki| e_i <= oerr_k for x = M^-1 (o - m_t)
 * exactly, M the stored matrix: with cofactors C_ik and D = det M, times
 * |D|: |o'_k D - sum_i C_ik (o_i - t_i)| + sum_i |C_ik| e_i <= oerr_k |D|.
 * -1 when not decidable here (an underflow, or D = 0). */
static int oerr_holds(const double *m, const double o[3], const double e[3], const double op[3], const double oerr[3],
                      int *axis)
{
    static ee c[3][3], det, lhs, rhs, abs_c;
    int i, k;
    for (i = 0; i < 3; i++)
        for (k = 0; k < 3; k++)
            if (!cofactor(m, i, k, &c[i][k])) return -1;
    det.n = 0;
    for (i = 0; i < 3; i++)
        if (!add_scaled(&det, &c[i][0], m[4 * i])) return -1;
    if (ee_sign(&det) == 0) return -1;
    for (k = 0; k < 3; k++) {
        lhs.n = 0;
        if (!add_scaled(&lhs, &det, op[k])) return -1;
        for (i = 0; i < 3; i++)
            if (!add_scaled(&lhs, &c[i][k], -o[i]) || !add_scaled(&lhs, &c[i][k], m[4 * i + 3])) return -1;
        ee_abs(&lhs);
        for (i = 0; i < 3; i++) {
            ee_copy(&c[i][k], &abs_c);
            ee_abs(&abs_c);
            if (!add_scaled(&lhs, &abs_c, e[i])) return -1;
        }
        ee_copy(&det, &abs_c);
        ee_abs(&abs_c);
        rhs.n = 0;
        if (!add_scaled(&rhs, &abs_c, oerr[k])) return -1;
        if (ee_cmp(&lhs, &rhs) > 0) {
            *axis = k;
            return 0;
        }
    }
    return 1;
}

/* dr_instance_ray's oerr on 100 000 instances and origins: large
 * translations (either side of cast.c's switch to the exact residual),
 * near-singular, anisotropic, huge and tiny scales; the ray's own oerr 0
 * or not (a ray mapped before). */
static void test_instance_origin_bound_holds(void **state)
{
    uint64_t seed = 3;
    long checked = 0, undecided = 0, refused = 0, far = 0;
    int n;
    (void)state;
    for (n = 0; n < 100000; n++) {
        dr_instance in;
        dr_ray r, out;
        double o[3], e[3], op[3], oerr[3], u[3], scale;
        int i, k, holds, axis = 0;
        double ext = 0;
        memset(&in, 0, sizeof in);
        instance_matrix(&seed, in.m);
        if (!dr_mat_inverse(in.m, in.inv)) {
            refused++;
            continue;
        }
        for (k = 0; k < 3; k++) u[k] = signed_pow(&seed, -20, 20);
        for (i = 0; i < 3; i++) {
            ext = fmax(ext, fabs(in.m[4 * i]) + fabs(in.m[4 * i + 1]) + fabs(in.m[4 * i + 2]));
            /* near the instance (its local origin within 2^+-20), or anywhere */
            o[i] = below(&seed, 3) ? in.m[4 * i] * u[0] + in.m[4 * i + 1] * u[1] + in.m[4 * i + 2] * u[2] + in.m[4 * i + 3]
                                   : signed_pow(&seed, -10, 80);
            if (o[i] != 0 && fabs(o[i]) < 0x1p-200) o[i] = 0;
            e[i] = below(&seed, 3) ? 0 : ldexp(fabs(o[i]) + 1, -between(&seed, 40, 60));
        }
        /* the child's unit box seen in the parent (needs_refining's scale) */
        in.bounds.min = tv3(in.m[3] - ext, in.m[7] - ext, in.m[11] - ext);
        in.bounds.max = tv3(in.m[3] + ext, in.m[7] + ext, in.m[11] + ext);
        dr_ray_setup(&r, vec(o), tv3(0.25, -0.5, 1));
        r.oerr = vec(e);
        if (!dr_instance_ray(&in, &r, &out, &scale)) {
            refused++;
            continue;
        }
        op[0] = out.o.x, op[1] = out.o.y, op[2] = out.o.z;
        oerr[0] = out.oerr.x, oerr[1] = out.oerr.y, oerr[2] = out.oerr.z;
        for (i = 0; i < 3; i++) /* rows past cast.c's switch to the lossless residual */
            far += fabs(in.m[4 * i + 3]) >
                   256 * (fabs(in.m[4 * i] * op[0]) + fabs(in.m[4 * i + 1] * op[1]) + fabs(in.m[4 * i + 2] * op[2]));
        holds = oerr_holds(in.m, o, e, op, oerr, &axis);
        if (holds < 0) {
            undecided++;
            continue;
        }
        checked++;
        if (!holds)
            fail_msg("case %d: axis %d: o' %.17g, oerr %.17g too small (o %.17g %.17g %.17g, t %.17g %.17g %.17g)", n,
                     axis, op[axis], oerr[axis], o[0], o[1], o[2], in.m[3], in.m[7], in.m[11]);
    }
    print_message("instances: %ld checked (%ld rows past the switch), %ld undecided, %ld refused\n", checked, far,
                  undecided, refused);
    assert_true(checked > 80000); /* the rest: inverses the commit refuses */
    assert_true(far > checked / 10 && far < 2 * checked); /* both sides of the switch */
    assert_true(undecided < 1000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_expansions_agree_with_integers),
        cmocka_unit_test(test_box_ray_never_culls_a_met_box),
        cmocka_unit_test(test_bundle_never_culls_a_met_box),
        cmocka_unit_test(test_bundle_keeps_the_mesh_bounds_test),
        cmocka_unit_test(test_instance_origin_bound_holds),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    free(node_store);
    return rc;
}
