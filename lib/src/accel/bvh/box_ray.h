/*
 * box_ray.h -- the conservative ray/box test of BVH traversal, in single
 * precision, four child boxes at a time: SSE on x86-64, a portable C loop
 * elsewhere (or with -DDR_ACCEL_PORTABLE).  Both compute the same IEEE
 * operations, so they give the same mask; the hits never depend on it
 * anyway, only the work does, as long as no box the ray touches is culled.
 *
 * Why culling is never wrong (Ize, "Robust BVH Ray Traversal", JCGT 2013):
 * boxes are floats rounded outward from the double bounds (bvh_build.c),
 * and for each axis the ray keeps its origin rounded toward the far side
 * (for the near plane) and toward the near side (for the far plane), and
 * 1/d rounded toward zero (near) and away from zero (far) by more than the
 * two roundings of (plane - origin) * inv.  For t >= 0 this makes each near
 * slab value a lower bound and each far one an upper bound of the exact
 * value.  Rays with tmin < 0 widen both ends by a relative 2^-20 instead
 * (signs there can go either way).  Directions past 2^+-64 are first scaled
 * by a power of two (exact), so 1/d never underflows; t in box units is
 * t * tscale.  A zero direction component gives +-inf, or NaN for an origin
 * on the plane; the min/max below drop NaN operands (the slab is then no
 * constraint).  An unused child slot (lo = +inf, hi = -inf) is culled on
 * every path.
 */
#ifndef DURER_ACCEL_BVH_RAY_H
#define DURER_ACCEL_BVH_RAY_H

#include "ray.h"
#include "accel/slab.h"

#include <math.h>
#include <float.h>
#include <string.h>

/* Children per BVH node (bvh.h), a multiple of 4. */
#ifndef DR_BVH_WIDTH
#define DR_BVH_WIDTH 8
#endif

#if defined(__SSE2__) && !defined(DR_ACCEL_PORTABLE)
#include <emmintrin.h>
#define DR_BVH_SSE 1
/* AVX2 code is compiled by function (target attribute) and chosen at run
 * time (dr_bvh_avx2), so the library still runs on any x86-64. */
#if defined(__GNUC__) && defined(__x86_64__) && DR_BVH_WIDTH % 8 == 0 && !defined(DR_ACCEL_NO_AVX2)
#include <immintrin.h>
#define DR_BVH_AVX2 1
#define DR_AVX2 __attribute__((target("avx2")))
#endif
#endif

/* ------------------------------------------------- directed rounding */

/* A float <= x (within two ulps; FLT_MAX for x past it), without branches:
 * x is first moved down by more than half a float ulp (2^-23 relative, and
 * 2^-130 absolute for float's subnormals), then rounded to nearest. */
static inline float dr_float_below(double x)
{
    double y = x - (fabs(x) * 0x1p-23 + 0x1p-130);
    return (float)(y < FLT_MAX ? y : FLT_MAX); /* NaN (inf - inf) gives FLT_MAX too */
}
static inline float dr_float_above(double x) { return -dr_float_below(-x); }

/* ------------------------------------------------------ the box ray */

/* Relative widening of the tmin < 0 path: the inverses' own rounding
 * (2^-21) plus three float roundings (3 * 2^-24), with room to spare. */
#define DR_BOX_WIDEN 0x1p-20f

typedef struct dr_box_ray {
    float olo[3], ohi[3]; /* origin rounded down and up */
    float on[3], of[3];   /* origin rounded for the near and the far plane */
    float in[3], ifar[3]; /* 1/d rounded toward zero and away from zero */
    size_t rn[3], rf[3];  /* byte offset of the near and the far plane's row in a node */
    float tmin;           /* rounded down, box units */
    int general;          /* tmin < 0: widen both ends */
    int unbounded;        /* origin past FLT_MAX on an axis: see dr_box_all */
    double tscale;        /* box units per ray unit: a power of two */
#ifdef DR_BVH_SSE
    __m128 v4[4][3]; /* on, of, in, ifar in four lanes (dr_box_ray_lanes) */
#endif
#ifdef DR_BVH_AVX2
    __m256 v8[4][3]; /* on, of, -in, -ifar in eight lanes (dr_box_ray_lanes_avx2, dr_box_hit8) */
#endif
} dr_box_ray;

/* The origin part of the set-up: its components rounded down and up,
 * after moving them by the kernels' error (slab.h: DR_SLAB_SLACK of the
 * largest |coordinate| of the origin and of the boxes, `magnitude`).  A
 * box's float rounding alone is tight where its planes are near 0, while
 * a kernel's hit point can be a few ulps of the radius or the vertices
 * off, and such a hit would then be culled once tmax is its t. */
static inline void dr_box_ray_origin(dr_box_ray *br, const dr_ray *r, double magnitude)
{
    const double ov[3] = {r->o.x, r->o.y, r->o.z};
    double ax = fabs(ov[0]), ay = fabs(ov[1]), az = fabs(ov[2]), om = ax > ay ? ax : ay, slack;
    int k, unbounded = 0;
    om = om > az ? om : az;
    slack = DR_SLAB_SLACK * (om + magnitude);
    for (k = 0; k < 3; k++) {
        br->olo[k] = dr_float_below(ov[k] - slack);
        br->ohi[k] = dr_float_above(ov[k] + slack);
        unbounded |= !(br->ohi[k] < INFINITY && br->olo[k] > -INFINITY);
    }
    br->unbounded = unbounded;
}

/* Axis k of the direction part, q being 1/d there (after any scaling):
 * written without branches on the ray's signs, which are random, and
 * called once per axis with a constant k, so that it unrolls. */
static inline void dr_box_ray_axis(dr_box_ray *br, int k, double q)
{
    double qn = q * (1 - 0x1p-21);
    size_t neg = signbit(q) != 0, row = DR_BVH_WIDTH * sizeof(float);
    float lo = br->olo[k], hi = br->ohi[k];
    br->rn[k] = ((size_t)k + 3 * neg) * row;
    br->rf[k] = ((size_t)k + 3 - 3 * neg) * row;
    br->on[k] = neg ? lo : hi;
    br->of[k] = neg ? hi : lo;
    /* |in| <= |1/d| (1 - 2^-22) and |ifar| >= |1/d| (1 + 2^-22) after
     * rounding to nearest (q is within 2^-53 of 1/d); in must stay
     * finite unless d is 0 (a huge finite 1/d rounding to inf would
     * overestimate a near t). */
    if (fabs(qn) > FLT_MAX && fabs(qn) < INFINITY) qn = copysign(FLT_MAX, qn);
    br->in[k] = (float)qn;
    br->ifar[k] = (float)(q * (1 + 0x1p-21));
}

/* The direction part (after the origin part): scale, rows, and which
 * rounded origin each plane takes. */
static inline void dr_box_ray_direction(dr_box_ray *br, const dr_ray *r, double tmin)
{
    double ax = fabs(r->d.x), ay = fabs(r->d.y), az = fabs(r->d.z), m = ax > ay ? ax : ay;
    m = m > az ? m : az;
    br->tscale = 1;
    if (m < 0x1p-64 || m > 0x1p64) {
        int e;
        frexp(m, &e);
        e -= 1; /* |d| 2^-e in [1, 2): 2^e stays finite even for m near DBL_MAX or subnormal */
        br->tscale = ldexp(1.0, e);
        dr_box_ray_axis(br, 0, 1.0 / ldexp(r->d.x, -e));
        dr_box_ray_axis(br, 1, 1.0 / ldexp(r->d.y, -e));
        dr_box_ray_axis(br, 2, 1.0 / ldexp(r->d.z, -e));
    } else {
        dr_box_ray_axis(br, 0, r->inv_d.x);
        dr_box_ray_axis(br, 1, r->inv_d.y);
        dr_box_ray_axis(br, 2, r->inv_d.z);
    }
    br->general = !(tmin >= 0);
    br->tmin = dr_float_below(tmin * br->tscale);
}

void dr_box_ray_setup_once(dr_box_ray *br, const dr_ray *r, double tmin, double magnitude); /* -Os (outline.h) */
#if DR_OUTLINED
#define dr_box_ray_setup dr_box_ray_setup_once
#else
static inline void dr_box_ray_setup(dr_box_ray *br, const dr_ray *r, double tmin, double magnitude)
{
    dr_box_ray_origin(br, r, magnitude);
    dr_box_ray_direction(br, r, tmin);
}
#endif

/* The best t so far (ray units) as an upper bound in box units. */
static inline float dr_box_tmax(const dr_box_ray *br, double t) { return dr_float_above(t * br->tscale); }

/* Widen a lower and an upper bound: multiply away from zero (infinities
 * stay infinite), then step one FLT_MIN past any subnormal rounding. */
static inline float dr_widen_down(float t) { return t * (t > 0 ? 1 - DR_BOX_WIDEN : 1 + DR_BOX_WIDEN) - 0x1p-126f; }
static inline float dr_widen_up(float t) { return t * (t > 0 ? 1 + DR_BOX_WIDEN : 1 - DR_BOX_WIDEN) + 0x1p-126f; }
/* Both ends widened, then the t range [tmin, tmax]: the portable form of
 * the node tests' tmin < 0 case (dr_widen_range4 in lanes), bundles' too. */
static inline void dr_widen_range(float *tn, float *tf, float tmin, float tmax)
{
    float n = dr_widen_down(*tn), f = dr_widen_up(*tf);
    *tn = n > tmin ? n : tmin;
    *tf = f < tmax ? f : tmax;
}

/* --------------------------------------------------- the node test */

/* Row `offset` (bytes, dr_box_ray rn/rf) of a node's boxes. */
#define DR_ROW(b, offset) ((const float *)(const void *)((const char *)(b) + (offset)))

/* For a ray whose origin is past FLT_MAX on some axis, the float slabs bound
 * nothing there (an unused slot's inf - inf is a NaN slab, no constraint):
 * every used child is taken (lo.x <= hi.x; unused slots have +inf > -inf). */
static inline int dr_box_all(const float (*b)[DR_BVH_WIDTH], const dr_box_ray *br, float *tnear)
{
    int i, mask = 0;
    for (i = 0; i < DR_BVH_WIDTH; i++) {
        tnear[i] = br->tmin;
        mask |= (b[0][i] <= b[3][i]) << i;
    }
    return mask;
}

/* The child boxes of a node, SoA: b[row][child], rows lo x, lo y, lo z,
 * hi x, hi y, hi z, DR_BVH_WIDTH children (a multiple of 4).  Returns the
 * mask of children whose box meets [tmin, tmax] (both ends closed) and
 * their entry t, a lower bound.  The SIMD versions first spread the ray
 * over their lanes, once per walk (dr_box_ray_lanes*). */
#ifdef DR_BVH_SSE
static inline void dr_box_ray_lanes(dr_box_ray *br)
{
    int k;
    for (k = 0; k < 3; k++) {
        br->v4[0][k] = _mm_set1_ps(br->on[k]);
        br->v4[1][k] = _mm_set1_ps(br->of[k]);
        br->v4[2][k] = _mm_set1_ps(br->in[k]);
        br->v4[3][k] = _mm_set1_ps(br->ifar[k]);
    }
}

/* The tmin < 0 widening (dr_widen_down, dr_widen_up) on four lanes, then
 * the t range [tmin, tmax]: factor 1 - w for t > 0, 1 + w otherwise (and
 * the mirror for tf).  Bundles (bundle.c) widen with it too. */
static inline void dr_widen_range4(__m128 *tn, __m128 *tf, __m128 tmin, __m128 tmax)
{
    const __m128 w = _mm_set1_ps(DR_BOX_WIDEN), one = _mm_set1_ps(1), tiny = _mm_set1_ps(0x1p-126f);
    const __m128 sign = _mm_set1_ps(-0.0f), zero = _mm_setzero_ps();
    __m128 fn = _mm_sub_ps(one, _mm_or_ps(w, _mm_andnot_ps(_mm_cmpgt_ps(*tn, zero), sign)));
    __m128 ff = _mm_add_ps(one, _mm_or_ps(w, _mm_andnot_ps(_mm_cmpgt_ps(*tf, zero), sign)));
    *tn = _mm_max_ps(_mm_sub_ps(_mm_mul_ps(*tn, fn), tiny), tmin);
    *tf = _mm_min_ps(_mm_add_ps(_mm_mul_ps(*tf, ff), tiny), tmax);
}

static inline int dr_box_hit(const float (*b)[DR_BVH_WIDTH], const dr_box_ray *br, float tmax, float *tnear)
{
    int c, mask = 0;
    for (c = 0; c < DR_BVH_WIDTH; c += 4) {
        __m128 tn = _mm_set1_ps(br->general ? -INFINITY : br->tmin), tf = _mm_set1_ps(br->general ? INFINITY : tmax);
#define DR_SLABS(k)                                                                                                 \
    tn = _mm_max_ps(_mm_mul_ps(_mm_sub_ps(_mm_load_ps(DR_ROW(b, br->rn[k]) + c), br->v4[0][k]), br->v4[2][k]), tn); \
    tf = _mm_min_ps(_mm_mul_ps(_mm_sub_ps(_mm_load_ps(DR_ROW(b, br->rf[k]) + c), br->v4[1][k]), br->v4[3][k]), tf)
        DR_SLABS(0); /* a NaN slab value leaves tn, tf */
        DR_SLABS(1);
        DR_SLABS(2);
#undef DR_SLABS
        if (br->general) dr_widen_range4(&tn, &tf, _mm_set1_ps(br->tmin), _mm_set1_ps(tmax));
        _mm_storeu_ps(tnear + c, tn);
        mask |= _mm_movemask_ps(_mm_cmple_ps(tn, tf)) << c;
    }
    return mask;
}
#else
static inline void dr_box_ray_lanes(dr_box_ray *br) { (void)br; }

static inline int dr_box_hit(const float (*b)[DR_BVH_WIDTH], const dr_box_ray *br, float tmax, float *tnear)
{
    int i, k, mask = 0;
    for (i = 0; i < DR_BVH_WIDTH; i++) {
        float tn = br->general ? -INFINITY : br->tmin, tf = br->general ? INFINITY : tmax;
        for (k = 0; k < 3; k++) {
            float a = (DR_ROW(b, br->rn[k])[i] - br->on[k]) * br->in[k];
            float c = (DR_ROW(b, br->rf[k])[i] - br->of[k]) * br->ifar[k];
            tn = a > tn ? a : tn; /* a NaN a leaves tn */
            tf = c < tf ? c : tf;
        }
        if (br->general) dr_widen_range(&tn, &tf, br->tmin, tmax);
        tnear[i] = tn;
        mask |= (tn <= tf) << i;
    }
    return mask;
}
#endif

/* The set-up and the lanes of the default box test at once. */
static inline void dr_box_ray_setup_lanes(dr_box_ray *br, const dr_ray *r, double tmin, double magnitude)
{
    dr_box_ray_setup(br, r, tmin, magnitude);
    dr_box_ray_lanes(br);
}

#ifdef DR_BVH_AVX2
DR_AVX2 static inline void dr_box_ray_lanes_avx2(dr_box_ray *br)
{
    int k;
    for (k = 0; k < 3; k++) {
        br->v8[0][k] = _mm256_set1_ps(br->on[k]);
        br->v8[1][k] = _mm256_set1_ps(br->of[k]);
        br->v8[2][k] = _mm256_set1_ps(-br->in[k]); /* negated: dr_box_hit8 */
        br->v8[3][k] = _mm256_set1_ps(-br->ifar[k]);
    }
}

/* dr_float_below on four doubles: the same operations (min_pd(y, FLT_MAX)
 * is y < FLT_MAX ? y : FLT_MAX, NaN giving FLT_MAX), rounded to nearest. */
DR_AVX2 static inline __m128 dr_float_below_avx2(__m256d x)
{
    const __m256d sign = _mm256_set1_pd(-0.0);
    __m256d y = _mm256_sub_pd(
        x, _mm256_add_pd(_mm256_mul_pd(_mm256_andnot_pd(sign, x), _mm256_set1_pd(0x1p-23)), _mm256_set1_pd(0x1p-130)));
    return _mm256_cvtpd_ps(_mm256_min_pd(y, _mm256_set1_pd(FLT_MAX)));
}

/* Four floats in the low half of eight, the rest zero (so no lane is left
 * undefined, even for valgrind). */
DR_AVX2 static inline __m256 dr_widen_avx2(__m128 x) { return _mm256_insertf128_ps(_mm256_setzero_ps(), x, 0); }

/* dr_box_ray_origin in lanes, x y z in the low three: the origin rounded
 * down (*lo) and up (*hi), the same operations; whether it is unbounded. */
DR_AVX2 static inline int dr_box_origin_avx2(const dr_ray *r, double magnitude, __m256 *lo, __m256 *hi)
{
    const __m256d sign = _mm256_set1_pd(-0.0);
    double ax = fabs(r->o.x), ay = fabs(r->o.y), az = fabs(r->o.z), om = ax > ay ? ax : ay, slack;
    __m256d o = _mm256_set_pd(0, r->o.z, r->o.y, r->o.x);
    om = om > az ? om : az;
    slack = DR_SLAB_SLACK * (om + magnitude);
    *lo = dr_widen_avx2(dr_float_below_avx2(_mm256_sub_pd(o, _mm256_set1_pd(slack))));
    *hi = dr_widen_avx2(dr_float_below_avx2(_mm256_xor_pd(_mm256_add_pd(o, _mm256_set1_pd(slack)), sign)));
    *hi = _mm256_xor_ps(*hi, _mm256_set1_ps(-0.0f)); /* dr_float_above */
    return (_mm256_movemask_ps(_mm256_and_ps(_mm256_cmp_ps(*hi, _mm256_set1_ps(INFINITY), _CMP_LT_OQ),
                                             _mm256_cmp_ps(*lo, _mm256_set1_ps(-INFINITY), _CMP_GT_OQ))) &
            7) != 7;
}

/* dr_box_ray_setup and dr_box_ray_lanes_avx2 at once, for what the AVX2
 * walk reads (v8, rn, rf, tmin, tscale, general, unbounded; not the scalar
 * olo .. ifar): the three axes side by side in double lanes, the same
 * operations, so the same values.  Directions past 2^+-64, which need
 * scaling, take the scalar set-up. */
DR_AVX2 static inline void dr_box_ray_setup_avx2(dr_box_ray *br, const dr_ray *r, double tmin, double magnitude)
{
    /* dr_box_ray_axis's rows by the signs (bit k: axis k's 1/d is negative),
     * read from a table rather than worked out axis by axis */
#define DR_ROW_OF(k, neg) (((size_t)(k) + ((neg) ? 3 : 0)) * DR_BVH_WIDTH * sizeof(float))
#define DR_ROWS(s)                                                          \
    {{DR_ROW_OF(0, (s) & 1), DR_ROW_OF(1, (s) & 2), DR_ROW_OF(2, (s) & 4)}, \
     {DR_ROW_OF(0, !((s) & 1)), DR_ROW_OF(1, !((s) & 2)), DR_ROW_OF(2, !((s) & 4))}}
    static const size_t rows[8][2][3] = {DR_ROWS(0), DR_ROWS(1), DR_ROWS(2), DR_ROWS(3),
                                         DR_ROWS(4), DR_ROWS(5), DR_ROWS(6), DR_ROWS(7)};
#undef DR_ROWS
#undef DR_ROW_OF
    const __m256d sign = _mm256_set1_pd(-0.0), fmax = _mm256_set1_pd(FLT_MAX);
    double ax = fabs(r->d.x), ay = fabs(r->d.y), az = fabs(r->d.z), m = ax > ay ? ax : ay;
    __m256d q, qn, qf, big;
    __m256 lo, hi, qs, v;
    int neg;
    m = m > az ? m : az;
    if (m < 0x1p-64 || m > 0x1p64) {
        dr_box_ray_setup(br, r, tmin, magnitude);
        dr_box_ray_lanes_avx2(br);
        return;
    }
    br->unbounded = dr_box_origin_avx2(r, magnitude, &lo, &hi);
    /* dr_box_ray_axis on each axis: the planes' rows and origins by the sign of 1/d */
    q = _mm256_set_pd(0, r->inv_d.z, r->inv_d.y, r->inv_d.x);
    neg = _mm256_movemask_pd(q) & 7;
    memcpy(br->rn, rows[neg][0], sizeof br->rn);
    memcpy(br->rf, rows[neg][1], sizeof br->rf);
    qn = _mm256_mul_pd(q, _mm256_set1_pd(1 - 0x1p-21));
    big = _mm256_andnot_pd(sign, qn);
    big = _mm256_and_pd(_mm256_cmp_pd(big, fmax, _CMP_GT_OQ), _mm256_cmp_pd(big, _mm256_set1_pd(INFINITY), _CMP_LT_OQ));
    qn = _mm256_blendv_pd(qn, _mm256_or_pd(_mm256_and_pd(qn, sign), fmax), big); /* copysign(FLT_MAX, qn) */
    qs = dr_widen_avx2(_mm256_cvtpd_ps(q)); /* 1/d in float keeps its sign, which blendv reads */
#define DR_LANES(i, x)                                                \
    v = (x);                                                          \
    br->v8[i][0] = _mm256_permutevar8x32_ps(v, _mm256_set1_epi32(0)); \
    br->v8[i][1] = _mm256_permutevar8x32_ps(v, _mm256_set1_epi32(1)); \
    br->v8[i][2] = _mm256_permutevar8x32_ps(v, _mm256_set1_epi32(2))
    qf = _mm256_mul_pd(q, _mm256_set1_pd(1 + 0x1p-21));
    DR_LANES(0, _mm256_blendv_ps(hi, lo, qs));                            /* on */
    DR_LANES(1, _mm256_blendv_ps(lo, hi, qs));                            /* of */
    DR_LANES(2, dr_widen_avx2(_mm256_cvtpd_ps(_mm256_xor_pd(qn, sign)))); /* -in */
    DR_LANES(3, dr_widen_avx2(_mm256_cvtpd_ps(_mm256_xor_pd(qf, sign)))); /* -ifar */
#undef DR_LANES
    br->tscale = 1;
    br->general = !(tmin >= 0);
    br->tmin = dr_float_below(tmin);
}

/* The compiler no longer knows where p points, so that what is read
 * through it stays a memory operand of each use rather than a register
 * held across the whole walk, which the inlined leaf loop saves and
 * restores around every leaf. */
#define DR_OPAQUE(p) __asm__("" : "+r"(p))

/* dr_widen_range4 on eight lanes (the same operations). */
DR_AVX2 static inline void dr_widen_range8(__m256 *tn, __m256 *tf, __m256 tmin, __m256 tmax)
{
    const __m256 w = _mm256_set1_ps(DR_BOX_WIDEN), one = _mm256_set1_ps(1), tiny = _mm256_set1_ps(0x1p-126f);
    const __m256 sign = _mm256_set1_ps(-0.0f), zero = _mm256_setzero_ps();
    __m256 fn = _mm256_sub_ps(one, _mm256_or_ps(w, _mm256_andnot_ps(_mm256_cmp_ps(*tn, zero, _CMP_GT_OQ), sign)));
    __m256 ff = _mm256_add_ps(one, _mm256_or_ps(w, _mm256_andnot_ps(_mm256_cmp_ps(*tf, zero, _CMP_GT_OQ), sign)));
    *tn = _mm256_max_ps(_mm256_sub_ps(_mm256_mul_ps(*tn, fn), tiny), tmin);
    *tf = _mm256_min_ps(_mm256_add_ps(_mm256_mul_ps(*tf, ff), tiny), tmax);
}

/* The same on eight lanes at a time, with `general` for br->general: 0 in
 * the walk of plain rays (dr_box_ray_plain), so that the branch goes.  Each
 * slab value is (origin - plane) * -inverse: rounding is symmetric, so it is
 * (plane - origin) * inverse to the bit but for a zero's sign, and so the
 * same mask and entry t (by value); the node's row is then the memory
 * operand of the subtraction, with no load of its own. */
DR_AVX2 static inline int dr_box_hit8(const float (*b)[DR_BVH_WIDTH], const dr_box_ray *br, float tmax, float *tnear,
                                      int general)
{
    const dr_box_ray *mem = br;
    int c, mask = 0;
    DR_OPAQUE(mem); /* the inverses and rows read from memory at each use, the origins kept in registers */
    for (c = 0; c < DR_BVH_WIDTH; c += 8) {
        __m256 tn = _mm256_set1_ps(general ? -INFINITY : br->tmin);
        __m256 tf = _mm256_set1_ps(general ? INFINITY : tmax);
#define DR_SLABS(k)                                                                                                 \
    tn = _mm256_max_ps(                                                                                             \
        _mm256_mul_ps(_mm256_sub_ps(br->v8[0][k], _mm256_load_ps(DR_ROW(b, mem->rn[k]) + c)), mem->v8[2][k]), tn); \
    tf = _mm256_min_ps(                                                                                             \
        _mm256_mul_ps(_mm256_sub_ps(br->v8[1][k], _mm256_load_ps(DR_ROW(b, mem->rf[k]) + c)), mem->v8[3][k]), tf)
        DR_SLABS(0); /* a NaN slab value leaves tn, tf */
        DR_SLABS(1);
        DR_SLABS(2);
#undef DR_SLABS
        if (general) dr_widen_range8(&tn, &tf, _mm256_set1_ps(br->tmin), _mm256_set1_ps(tmax));
        _mm256_storeu_ps(tnear + c, tn);
        mask |= _mm256_movemask_ps(_mm256_cmp_ps(tn, tf, _CMP_LE_OQ)) << c;
    }
    return mask;
}
DR_AVX2 static inline int dr_box_hit_avx2(const float (*b)[DR_BVH_WIDTH], const dr_box_ray *br, float tmax,
                                          float *tnear)
{
    return dr_box_hit8(b, br, tmax, tnear, br->general);
}
DR_AVX2 static inline int dr_box_hit_avx2_plain(const float (*b)[DR_BVH_WIDTH], const dr_box_ray *br, float tmax,
                                                float *tnear)
{
    return dr_box_hit8(b, br, tmax, tnear, 0);
}

/* One exchange stage of a sorting network on eight keys: each lane meets
 * the lane `partner` puts there and keeps the smaller where `take_min` has
 * its bit, else the larger. */
#define DR_SORT8_STAGE(v, partner, take_min) \
    _mm256_blend_epi32(_mm256_max_epi32(v, partner), _mm256_min_epi32(v, partner), take_min)

/* Eight signed keys into decreasing order in one register: Batcher's
 * bitonic network (24 instructions, no branch and no memory), stage (k, j)
 * pairing lane i with i ^ j, the smaller going up where i & j differs from
 * i & k. */
DR_AVX2 static inline __m256i dr_sort8_avx2(__m256i v)
{
    v = DR_SORT8_STAGE(v, _mm256_shuffle_epi32(v, 0xB1), 0x66);      /* k 2, j 1 */
    v = DR_SORT8_STAGE(v, _mm256_shuffle_epi32(v, 0x4E), 0x3C);      /* k 4, j 2 */
    v = DR_SORT8_STAGE(v, _mm256_shuffle_epi32(v, 0xB1), 0x5A);      /* k 4, j 1 */
    v = DR_SORT8_STAGE(v, _mm256_permute2x128_si256(v, v, 1), 0xF0); /* k 8, j 4 */
    v = DR_SORT8_STAGE(v, _mm256_shuffle_epi32(v, 0x4E), 0xCC);      /* k 8, j 2 */
    return DR_SORT8_STAGE(v, _mm256_shuffle_epi32(v, 0xB1), 0xAA);   /* k 8, j 1 */
}
#undef DR_SORT8_STAGE

/* The sort keys of the children in `mask`, from their entry t, in
 * decreasing order, INT32_MIN after them: dr_bvh_key's, farthest first,
 * made in registers, each with its top bit flipped (so that keys order as
 * signed integers: t's bits, not its sign, turned over for t < 0); the low
 * three bits of each its slot.  Shifts, not masks, so that no constant is
 * kept in a register. */
DR_AVX2 static inline __m256i dr_box_keys_avx2(const float *tnear, unsigned mask)
{
    const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    __m256i u = _mm256_castps_si256(_mm256_loadu_ps(tnear));
    __m256i missed = _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32((int)mask), bit), _mm256_setzero_si256());
    u = _mm256_xor_si256(u, _mm256_srli_epi32(_mm256_srai_epi32(u, 31), 1));
    u = _mm256_or_si256(_mm256_slli_epi32(_mm256_srli_epi32(u, 3), 3), lanes);
    u = _mm256_or_si256(_mm256_andnot_si256(missed, u), _mm256_slli_epi32(missed, 31)); /* INT32_MIN where missed */
    return dr_sort8_avx2(u);
}
#endif

/* A ray with tmin >= 0 and an origin within FLT_MAX, as nearly all are: its
 * walk may skip both special cases (walk.h's DR_WALK_PLAIN). */
static inline int dr_box_ray_plain(const dr_box_ray *br) { return !br->general & !br->unbounded; }

/* Whether to take the AVX2 walk on this machine (decided once per BVH). */
static inline int dr_bvh_avx2(void)
{
#ifdef DR_BVH_AVX2
    return __builtin_cpu_supports("avx2");
#else
    return 0;
#endif
}

#endif /* DURER_ACCEL_BVH_RAY_H */
