/* tally.c -- casting a family's rays through durer and scoring the answers
 * against the oracle's: misclassification, cracks, t error in ulps, normal
 * angle error, NaNs, and ns per ray measured on the same rays. */
#include "lab.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ---------------------------------------------------------------- stats */

void *lab_grow(void *v, size_t *cap, size_t n, size_t elem)
{
    size_t want;
    if (n < *cap) return v;
    want = *cap ? 2 * *cap : 64;
    v = realloc(v, want * elem);
    if (!v) lab_fatal("out of memory");
    *cap = want;
    return v;
}

void lab_stat_add(lab_stat *s, double x)
{
    s->v = (double *)lab_grow(s->v, &s->cap, s->n, sizeof *s->v);
    s->v[s->n++] = x;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double lab_stat_pct(lab_stat *s, double p)
{
    size_t k;
    if (!s->n) return 0;
    qsort(s->v, s->n, sizeof *s->v, cmp_double);
    k = (size_t)ceil(p / 100 * (double)s->n);
    return s->v[k ? k - 1 : 0];
}

double lab_stat_max(const lab_stat *s)
{
    double m = 0;
    size_t k;
    for (k = 0; k < s->n; k++)
        if (s->v[k] > m) m = s->v[k];
    return m;
}

void lab_stat_free(lab_stat *s)
{
    free(s->v);
    s->v = NULL;
    s->n = s->cap = 0;
}

/* ---------------------------------------------------------------- cases */

void lab_cases_add(lab_cases *c, const durer_ray *ray, const or_answer *want)
{
    lab_case *e;
    c->v = (lab_case *)lab_grow(c->v, &c->cap, c->n, sizeof *c->v);
    e = &c->v[c->n++];
    memset(e, 0, sizeof *e);
    e->ray = *ray;
    e->want = *want;
    e->want_prim = DURER_INVALID_ID;
}

void lab_cases_clear(lab_cases *c) { c->n = 0; }

void lab_cases_append(lab_cases *to, const lab_cases *from)
{
    size_t k;
    for (k = 0; k < from->n; k++) {
        lab_cases_add(to, &from->v[k].ray, &from->v[k].want);
        to->v[to->n - 1] = from->v[k];
    }
}

void lab_cases_free(lab_cases *c)
{
    free(c->v);
    c->v = NULL;
    c->n = c->cap = 0;
}

/* -------------------------------------------------------------- measures */

/* Doubles in order as integers: adjacent doubles differ by 1. */
static int64_t ordinal(double x)
{
    int64_t i;
    memcpy(&i, &x, sizeof i);
    return i < 0 ? INT64_MIN - i : i;
}

double lab_ulps(double a, double b)
{
    int64_t x, y;
    if (!isfinite(a) || !isfinite(b)) return a == b ? 0 : 18446744073709551616.0;
    x = ordinal(a);
    y = ordinal(b);
    return x > y ? (double)((uint64_t)x - (uint64_t)y) : (double)((uint64_t)y - (uint64_t)x);
}

double lab_angle(durer_vec3 a, durer_vec3 b) { return atan2(dr_length(dr_cross(a, b)), dr_dot(a, b)); }

/* Through a volatile float: GCC 12's SLP vectorizer drops the rounding of
 * (double)(float)x when it pairs two of them (seen with -O2, x86-64). */
static double to_float(double x)
{
    volatile float f = (float)x;
    return f;
}

durer_vec3 lab_to_float(durer_vec3 v) { return dr_v3(to_float(v.x), to_float(v.y), to_float(v.z)); }

durer_ray lab_ray_to_float(const durer_ray *r)
{
    durer_ray f = *r;
    f.origin = lab_to_float(r->origin);
    f.direction = lab_to_float(r->direction);
    return f;
}

durer_ray lab_ray(durer_vec3 origin, durer_vec3 direction)
{
    durer_ray r;
    r.origin = origin;
    r.direction = direction;
    r.tmin = 0;
    r.tmax = INFINITY;
    return r;
}

or_answer lab_union(const or_answer *a, size_t n)
{
    or_answer u = a[0];
    size_t k, hits = 0;
    int interior = 0;
    for (k = 0; k < n; k++) {
        if (a[k].hit != 1) continue;
        hits++;
        interior |= !a[k].boundary;
        if (u.hit != 1 || a[k].t < u.t) u = a[k];
    }
    u.hit = hits > 0;
    u.boundary = hits > 0 && !interior && hits < 2;
    return u;
}

/* ---------------------------------------------------------------- tally */

void lab_tally_init(lab_tally *t) { memset(t, 0, sizeof *t); }

void lab_tally_free(lab_tally *t)
{
    lab_stat_free(&t->ulps);
    lab_stat_free(&t->rel);
    lab_stat_free(&t->angle);
}

static int finite_hit(const durer_hit *h) { return isfinite(h->t) && dr_finite3(h->normal); }

void lab_tally_cast(lab_tally *t, const lab_method *m, const lab_case *c, int got, const durer_hit *h)
{
    const or_answer *seen = (c->has_seen && m && m->prec == DURER_PRECISION_FLOAT) ? &c->want_seen : &c->want;
    int hit = got == DURER_HIT;
    t->rays++;
    if (got < 0) {
        t->errors++;
        return;
    }
    if (hit && !finite_hit(h)) t->nan++;
    if (seen->hit == 1 && !hit) t->cracks++;
    if (c->want.boundary) {
        t->boundary++;
        return;
    }
    if (hit != (c->want.hit == 1)) {
        t->wrong++;
        if (hit) t->false_hits++;
        else t->false_misses++;
        return;
    }
    if (!hit) return;
    if (c->want_prim != DURER_INVALID_ID && h->primitive_index != c->want_prim) {
        t->wrong++;
        t->wrong_prim++;
        return;
    }
    if (lab_ulps(h->t, c->want.t) > t->worst_ulps || !t->ulps.n) {
        t->worst_ulps = lab_ulps(h->t, c->want.t);
        t->worst_ray = c->ray;
        t->worst_t = h->t;
        t->worst_want = c->want.t;
    }
    lab_stat_add(&t->ulps, lab_ulps(h->t, c->want.t));
    lab_stat_add(&t->rel, c->want.t != 0 ? fabs(h->t - c->want.t) / fabs(c->want.t) : fabs(h->t));
    lab_stat_add(&t->angle, lab_angle(h->normal, c->want.normal));
}

void lab_print_worst(lab *L, const char *what, const lab_tally *t)
{
    if (!t->ulps.n) return;
    lab_note(L, "%s: t %a, exact %a (%g ulps); %s", what, t->worst_t, t->worst_want,
             lab_ulps(t->worst_t, t->worst_want), lab_hex_ray(&t->worst_ray));
}

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

/* Timing in LAB_TIME_ROUNDS rounds of several passes each.  The figure is
 * the fastest pass, so that other work on a shared machine shows up as
 * little as possible; the chart's error bar spans the rounds' own fastest
 * passes, from the quickest round to the slowest, which is how far apart
 * two runs of the lab may land on this machine. */
#define LAB_TIME_ROUNDS 5
typedef struct ray_time {
    double best, slowest_round; /* ns per ray */
} ray_time;

static ray_time time_per_ray(const durer_scene *s, const lab_cases *cases, double budget)
{
    ray_time rt = {INFINITY, 0};
    int round;
    for (round = 0; round < LAB_TIME_ROUNDS; round++) {
        double best = INFINITY, total = 0;
        int pass;
        durer_hit h;
        for (pass = 0; pass < 3 || (total < budget / LAB_TIME_ROUNDS && pass < 1000); pass++) {
            double t0 = now_ns(), dt;
            size_t k;
            for (k = 0; k < cases->n; k++) (void)durer_cast(s, &cases->v[k].ray, &h);
            dt = now_ns() - t0;
            total += dt;
            if (dt < best) best = dt;
        }
        best /= (double)cases->n;
        if (best < rt.best) rt.best = best;
        if (best > rt.slowest_round) rt.slowest_round = best;
    }
    return rt;
}

/* Up to two misclassified rays per method and sweep point go to cases.txt. */
static void record_example(lab *L, const char *where, const lab_method *m, const lab_case *c, int got,
                           const durer_hit *h, int *shown)
{
    if (!L->cases || *shown >= 2 || c->want.boundary) return;
    if ((got == DURER_HIT) == (c->want.hit == 1)) return;
    (*shown)++;
    fprintf(L->cases, "%s %s: durer %s, exact %s (t %a); %s", where, m ? lab_label(m) : "default",
            got == DURER_HIT ? "hit" : "miss", c->want.hit == 1 ? "hit" : "miss", c->want.t, lab_hex_ray(&c->ray));
    if (got == DURER_HIT) fprintf(L->cases, "; durer t %a", h->t);
    fprintf(L->cases, "\n");
}

void lab_cast_all(lab *L, const durer_scene *s, const lab_method *m, const lab_cases *cases, const char *where,
                  lab_tally *t)
{
    size_t k;
    int shown = 0;
    for (k = 0; k < cases->n; k++) {
        durer_hit h;
        int got = durer_cast(s, &cases->v[k].ray, &h);
        lab_tally_cast(t, m, &cases->v[k], got, &h);
        record_example(L, where, m, &cases->v[k], got, &h, &shown);
        if (L->print_wrong && !cases->v[k].want.boundary && (got == DURER_HIT) != (cases->v[k].want.hit == 1))
            lab_note(L, "%s %s misclassified: durer %s, exact %s; %s", where, m ? lab_label(m) : "default",
                     got == DURER_HIT ? "hit" : "miss", cases->v[k].want.hit == 1 ? "hit" : "miss",
                     lab_hex_ray(&cases->v[k].ray));
        if (got == DURER_HIT && !finite_hit(&h)) {
            L->nan_hits++;
            printf("     %s %s: non-finite hit t %a normal %s; %s\n", where, m ? lab_label(m) : "default", h.t,
                   lab_hex(h.normal), lab_hex_ray(&cases->v[k].ray));
        }
    }
    if (!L->quick && cases->n) {
        ray_time rt = time_per_ray(s, cases, L->time_budget);
        t->ns_sum += rt.best * (double)cases->n;
        t->ns_slow_sum += rt.slowest_round * (double)cases->n;
        t->ns_rays += (long)cases->n;
    }
}

void lab_run(lab *L, const lab_method *m, lab_build_fn build, const void *ctx, const lab_cases *cases,
             const char *where, lab_tally *t)
{
    durer_scene *s = lab_scene(m);
    build(s, ctx);
    lab_commit(s);
    lab_cast_all(L, s, m, cases, where, t);
    durer_scene_free(s);
}

void lab_sweep_point(lab *L, lab_prim prim, lab_build_fn build, const void *geoms, size_t geom_size,
                     const lab_cases *cases, int n, const char *file, const char *variant, const char *param, double x,
                     lab_tally out[LAB_MAX_METHODS])
{
    const lab_method *methods;
    size_t nm = lab_methods(prim, &methods), k;
    char where[128];
    snprintf(where, sizeof where, "%s %s %s=%g", file, variant, param, x);
    for (k = 0; k < LAB_MAX_METHODS; k++) lab_tally_init(&out[k]);
    for (k = 0; k < nm; k++) {
        int i;
        for (i = 0; i < n; i++)
            lab_run(L, &methods[k], build, (const char *)geoms + (size_t)i * geom_size, &cases[i], where, &out[k]);
        lab_row(L, file, variant, &methods[k], param, x, &out[k]);
    }
}

void lab_tallies_free(lab_tally t[LAB_MAX_METHODS])
{
    int k;
    for (k = 0; k < LAB_MAX_METHODS; k++) lab_tally_free(&t[k]);
}
