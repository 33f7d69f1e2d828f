/* exact_sign.h -- exact signs of 3x3 determinants of doubles, by integer
 * arithmetic, for tests that must not trust floating point (test_spawn.c):
 * each double is an integer multiple of 2^-EX_SCALE (refused otherwise),
 * and a determinant of differences is a sum of products of three such
 * integers, which EX_LIMBS 32-bit limbs hold exactly. */
#ifndef DURER_EXACT_SIGN_H
#define DURER_EXACT_SIGN_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "durer.h"

#define EX_SCALE 180 /* coordinates down to 2^-127 with all 53 bits */
#define EX_LIMBS 32  /* 1024 bits: three factors of up to 2^(EX_SCALE + 128), and sums */

typedef struct ex_int {
    int neg;
    uint32_t w[EX_LIMBS]; /* magnitude, least significant limb first */
} ex_int;

static int ex_mag_cmp(const uint32_t *a, const uint32_t *b)
{
    int k;
    for (k = EX_LIMBS - 1; k >= 0; k--)
        if (a[k] != b[k]) return a[k] < b[k] ? -1 : 1;
    return 0;
}

/* r = a + b, or a - b with a >= b (magnitudes) */
static void ex_mag_add(const uint32_t *a, const uint32_t *b, uint32_t *r)
{
    uint64_t c = 0;
    int k;
    for (k = 0; k < EX_LIMBS; k++) {
        c += (uint64_t)a[k] + b[k];
        r[k] = (uint32_t)c;
        c >>= 32;
    }
}
static void ex_mag_sub(const uint32_t *a, const uint32_t *b, uint32_t *r)
{
    int64_t c = 0;
    int k;
    for (k = 0; k < EX_LIMBS; k++) {
        c += (int64_t)a[k] - b[k];
        r[k] = (uint32_t)c;
        c = c < 0 ? -1 : 0;
    }
}

static ex_int ex_add(ex_int a, ex_int b)
{
    ex_int r;
    if (a.neg == b.neg) {
        r.neg = a.neg;
        ex_mag_add(a.w, b.w, r.w);
    } else if (ex_mag_cmp(a.w, b.w) >= 0) {
        r.neg = a.neg;
        ex_mag_sub(a.w, b.w, r.w);
    } else {
        r.neg = b.neg;
        ex_mag_sub(b.w, a.w, r.w);
    }
    return r;
}
static ex_int ex_neg(ex_int a)
{
    a.neg = !a.neg;
    return a;
}
static ex_int ex_sub(ex_int a, ex_int b) { return ex_add(a, ex_neg(b)); }
static ex_int ex_mul(ex_int a, ex_int b)
{
    ex_int r;
    int i, j;
    memset(&r, 0, sizeof r);
    for (i = 0; i < EX_LIMBS; i++) {
        uint64_t c = 0;
        if (!a.w[i]) continue;
        for (j = 0; i + j < EX_LIMBS; j++) {
            c += (uint64_t)a.w[i] * b.w[j] + r.w[i + j];
            r.w[i + j] = (uint32_t)c;
            c >>= 32;
        }
    }
    r.neg = a.neg != b.neg;
    return r;
}
static int ex_sign(ex_int a)
{
    int k;
    for (k = 0; k < EX_LIMBS; k++)
        if (a.w[k]) return a.neg ? -1 : 1;
    return 0;
}

/* x 2^EX_SCALE as an integer; 0 when it is not one or too large (|x| past
 * 2^(8 32 - EX_SCALE - 53)). */
static int ex_from_double(double x, ex_int *r)
{
    int e, shift;
    uint64_t m;
    memset(r, 0, sizeof *r);
    if (!isfinite(x)) return 0;
    if (x == 0) return 1;
    r->neg = x < 0;
    m = (uint64_t)ldexp(frexp(fabs(x), &e), 53); /* |x| = m 2^(e - 53), exactly */
    shift = e - 53 + EX_SCALE;
    while (shift < 0 && !(m & 1)) m >>= 1, shift++;
    if (shift < 0 || shift > 32 * (EX_LIMBS / 4) - 3 * 32) return 0;
    {
        int limb = shift / 32, bit = shift % 32; /* m 2^bit spans three limbs at most */
        r->w[limb] |= (uint32_t)(m << bit);
        r->w[limb + 1] |= (uint32_t)(bit ? m >> (32 - bit) : m >> 32);
        if (bit) r->w[limb + 2] |= (uint32_t)(m >> (64 - bit));
    }
    return 1;
}

/* Sign of det[a; b; c] (rows), each of differences of doubles given as
 * exact integers. */
static int ex_det3_sign(const ex_int a[3], const ex_int b[3], const ex_int c[3])
{
    ex_int m0 = ex_sub(ex_mul(b[1], c[2]), ex_mul(b[2], c[1]));
    ex_int m1 = ex_sub(ex_mul(b[2], c[0]), ex_mul(b[0], c[2]));
    ex_int m2 = ex_sub(ex_mul(b[0], c[1]), ex_mul(b[1], c[0]));
    return ex_sign(ex_add(ex_add(ex_mul(a[0], m0), ex_mul(a[1], m1)), ex_mul(a[2], m2)));
}

/* The exact sign of ((v1 - v0) x (v2 - v0)) . (p - v0) when `point`, else
 * of ((v1 - v0) x (v2 - v0)) . p (a direction); 2 when some input is not
 * representable here. */
static int ex_orient(durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, durer_vec3 p, int point)
{
    const double a0[3] = {v0.x, v0.y, v0.z}, a1[3] = {v1.x, v1.y, v1.z}, a2[3] = {v2.x, v2.y, v2.z};
    const double q[3] = {p.x, p.y, p.z};
    ex_int e1[3], e2[3], w[3], x0, x1, x2, xq;
    int k;
    for (k = 0; k < 3; k++) {
        if (!ex_from_double(a0[k], &x0) || !ex_from_double(a1[k], &x1) || !ex_from_double(a2[k], &x2) ||
            !ex_from_double(q[k], &xq))
            return 2;
        e1[k] = ex_sub(x1, x0);
        e2[k] = ex_sub(x2, x0);
        w[k] = point ? ex_sub(xq, x0) : xq;
    }
    /* (e1 x e2) . w = det[e1; e2; w] */
    return ex_det3_sign(e1, e2, w);
}
#endif
