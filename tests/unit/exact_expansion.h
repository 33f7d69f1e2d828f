/* exact_expansion.h -- exact sums and products of doubles as floating-point
 * expansions (Shewchuk, "Adaptive Precision Floating-Point Arithmetic and
 * Fast Robust Geometric Predicates", 1997): a value is a sum of doubles
 * that do not overlap, smallest first, so its sign is its last
 * component's.  For tests that must not trust floating point
 * (test_margins.c) over a far wider range than exact_sign.h's integers:
 * exact while no product's error term underflows, which ee_prod_exact
 * tells (|a b| at least 2^-960, or 0), and nothing overflows.  The products
 * use fma, which C99 rounds once on every machine. */
#ifndef DURER_EXACT_EXPANSION_H
#define DURER_EXACT_EXPANSION_H

#include <math.h>

#define EE_MAX 1024 /* components: enough for sums of products of four doubles */

typedef struct ee {
    int n; /* 0: the value 0 */
    double c[EE_MAX];
} ee;

static void ee_two_sum(double a, double b, double *x, double *y)
{
    double s = a + b, bv = s - a, av = s - bv;
    *x = s;
    *y = (a - av) + (b - bv);
}

/* Whether a * b is exactly p + fma(a, b, -p): no underflow of the error. */
static int ee_prod_exact(double a, double b)
{
    double p = fabs(a * b);
    return p == 0 ? (a == 0 || b == 0) : p >= 0x1p-960 && p <= 0x1p+1000;
}

static void ee_copy(const ee *e, ee *r)
{
    int i;
    for (i = 0; i < e->n; i++) r->c[i] = e->c[i];
    r->n = e->n;
}

static void ee_set(ee *r, double a)
{
    r->n = a != 0;
    r->c[0] = a;
}

/* r = e + f (r may not be e or f): both merged by magnitude, then summed
 * two by two (Fast-Expansion-Sum with zero elimination). */
static void ee_add(const ee *e, const ee *f, ee *r)
{
    double q = 0, h;
    int i = 0, j = 0, k = 0, first = 1;
    while (i < e->n || j < f->n) {
        double x;
        if (j >= f->n || (i < e->n && fabs(e->c[i]) < fabs(f->c[j]))) x = e->c[i++];
        else x = f->c[j++];
        if (first) {
            q = x;
            first = 0;
            continue;
        }
        ee_two_sum(q, x, &q, &h);
        if (h != 0) r->c[k++] = h;
    }
    if (!first && q != 0) r->c[k++] = q;
    r->n = k;
}

/* r = e b (r may not be e): Scale-Expansion with zero elimination. */
static void ee_scale(const ee *e, double b, ee *r)
{
    double q, h, p1, p0, s;
    int i, k = 0;
    if (e->n == 0 || b == 0) {
        r->n = 0;
        return;
    }
    q = e->c[0] * b;
    h = fma(e->c[0], b, -q);
    if (h != 0) r->c[k++] = h;
    for (i = 1; i < e->n; i++) {
        p1 = e->c[i] * b;
        p0 = fma(e->c[i], b, -p1);
        ee_two_sum(q, p0, &s, &h);
        if (h != 0) r->c[k++] = h;
        ee_two_sum(p1, s, &q, &h);
        if (h != 0) r->c[k++] = h;
    }
    if (q != 0) r->c[k++] = q;
    r->n = k;
}

static void ee_neg(ee *e)
{
    int i;
    for (i = 0; i < e->n; i++) e->c[i] = -e->c[i];
}

static int ee_sign(const ee *e) { return e->n == 0 ? 0 : e->c[e->n - 1] > 0 ? 1 : -1; }

static void ee_abs(ee *e)
{
    if (ee_sign(e) < 0) ee_neg(e);
}

/* r = e f, each component of f scaling e (r may be neither). */
static void ee_mul(const ee *e, const ee *f, ee *r)
{
    ee part, sum;
    int j;
    r->n = 0;
    for (j = 0; j < f->n; j++) {
        ee_scale(e, f->c[j], &part);
        ee_add(r, &part, &sum);
        ee_copy(&sum, r);
    }
}

/* r = a + b, r = a - b of doubles; r = a b (exact when ee_prod_exact). */
static void ee_sum2(double a, double b, ee *r)
{
    ee x, y;
    ee_set(&x, a);
    ee_set(&y, b);
    ee_add(&x, &y, r);
}
static void ee_diff2(double a, double b, ee *r) { ee_sum2(a, -b, r); }
static void ee_prod2(double a, double b, ee *r)
{
    ee x;
    ee_set(&x, a);
    ee_scale(&x, b, r);
}

/* The sign of e - f. */
static int ee_cmp(const ee *e, const ee *f)
{
    ee g, d;
    ee_copy(f, &g);
    ee_neg(&g);
    ee_add(e, &g, &d);
    return ee_sign(&d);
}

#endif
