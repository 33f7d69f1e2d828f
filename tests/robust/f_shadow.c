/* f_shadow.c -- F6, self-intersection: a primary ray hits surface A (a large
 * triangle, moved 10^3 from the origin so hit points carry real rounding
 * error), and a shadow ray leaves the hit point for a light above.  Surface
 * B, parallel to A, lies between A and the light at a gap of 1e-3..1e-9, so
 * the shadow ray must be stopped by B: stopped by A is a self-hit (acne),
 * stopped by nothing is a light leak.
 *
 * Strategies: a fixed tmin epsilon (0, 1e-9, 1e-6, 1e-4) from the hit point,
 * and pbrt-style offsetting (Pharr, Jakob & Humphreys, 3rd ed., 3.9): the
 * hit point rebuilt from its barycentrics with its error bound
 * gamma(7) sum |b_i v_i|, pushed along the normal past that bound and rounded
 * away.  Data only (the rates against the gap); the assertion is that the
 * family still catches acne with no epsilon at all. */
#include "lab.h"

#include <float.h>
#include <math.h>

#define STRATEGIES 5
static const char *const strategy_names[STRATEGIES] = {"tmin=0", "tmin=1e-9", "tmin=1e-6", "tmin=1e-4", "pbrt-offset"};
static const double strategy_tmin[STRATEGIES] = {0, 1e-9, 1e-6, 1e-4, 0};

typedef struct two_planes {
    durer_vec3 a[3], b[3]; /* A, then B offset by the gap along A's normal */
    durer_vec3 n;          /* A's unit normal, toward B and the light */
} two_planes;

static void build_two(durer_scene *s, const void *ctx)
{
    const two_planes *g = (const two_planes *)ctx;
    lab_must(s, durer_scene_add_triangle(s, DURER_ROOT_GROUP, g->a[0], g->a[1], g->a[2], DURER_DEFAULT_MATERIAL, NULL),
             "add A");
    lab_must(s, durer_scene_add_triangle(s, DURER_ROOT_GROUP, g->b[0], g->b[1], g->b[2], DURER_DEFAULT_MATERIAL, NULL),
             "add B");
}

static double gamma_n(int n) { return n * (DBL_EPSILON / 2) / (1 - n * (DBL_EPSILON / 2)); }

/* pbrt's OffsetRayOrigin on the hit point rebuilt from barycentrics. */
static durer_vec3 pbrt_origin(const two_planes *g, const durer_hit *h, durer_vec3 toward)
{
    double b0 = 1 - h->u - h->v, b1 = h->u, b2 = h->v;
    durer_vec3 p = dr_add(dr_add(dr_scale(g->a[0], b0), dr_scale(g->a[1], b1)), dr_scale(g->a[2], b2));
    durer_vec3 err, n = h->normal, o;
    double d;
    int k;
    err = dr_scale(dr_add(dr_add(dr_v3(fabs(b0 * g->a[0].x), fabs(b0 * g->a[0].y), fabs(b0 * g->a[0].z)),
                                 dr_v3(fabs(b1 * g->a[1].x), fabs(b1 * g->a[1].y), fabs(b1 * g->a[1].z))),
                          dr_v3(fabs(b2 * g->a[2].x), fabs(b2 * g->a[2].y), fabs(b2 * g->a[2].z))),
                   gamma_n(7));
    d = fabs(n.x) * err.x + fabs(n.y) * err.y + fabs(n.z) * err.z;
    if (dr_dot(toward, n) < 0) d = -d;
    o = dr_add(p, dr_scale(n, d));
    for (k = 0; k < 3; k++) { /* round away from p */
        double c = dr_axis(o, k), off = dr_axis(n, k) * d;
        c = off > 0 ? nextafter(c, INFINITY) : (off < 0 ? nextafter(c, -INFINITY) : c);
        if (k == 0) o.x = c;
        else if (k == 1) o.y = c;
        else o.z = c;
    }
    return o;
}

static two_planes make_planes(lab_rng *rng, double gap)
{
    two_planes g;
    double rot[9];
    durer_vec3 shift = dr_scale(lab_unit_vector(rng), 1000);
    static const durer_vec3 local[3] = {{-10, -10, 0}, {10, -10, 0}, {0, 12, 0}};
    int k;
    lab_rotation(rng, rot);
    g.n = lab_rotate(rot, dr_v3(0, 0, 1));
    for (k = 0; k < 3; k++) {
        g.a[k] = dr_add(shift, lab_rotate(rot, local[k]));
        g.b[k] = dr_add(g.a[k], dr_scale(g.n, gap));
    }
    return g;
}

void lab_f6_self_intersection(lab *L)
{
    const size_t rays = LAB_RAYS(L, 2000, 20000);
    lab_rng rng = lab_seed(0xF6);
    long acne_tmin0 = 0, shadow_rays = 0;
    int e;
    for (e = 3; e <= 9; e += L->quick ? 3 : 1) {
        double gap = pow(10, -e);
        two_planes g = make_planes(&rng, gap);
        durer_scene *s = lab_scene(NULL);
        long self[STRATEGIES] = {0}, leak[STRATEGIES] = {0}, cast = 0;
        size_t k;
        int st;
        build_two(s, &g);
        lab_commit(s);
        for (k = 0; k < rays; k++) {
            /* A primary ray from below A (the side away from B) to a point of A. */
            durer_vec3 u, w, target, eye, light, across;
            durer_ray primary;
            durer_hit h;
            lab_frame(g.n, &u, &w);
            target = lab_parallelogram(&rng, g.a[0], g.a[1], g.a[2], 0.2, 0.4);
            across = lab_box_point(&rng, dr_v3(-2, -2, -5), dr_v3(2, 2, -1)); /* (u, w, n) coordinates */
            eye = dr_add(target, dr_add(dr_scale(g.n, across.z), dr_add(dr_scale(u, across.x), dr_scale(w, across.y))));
            primary = lab_ray(eye, dr_sub(target, eye));
            if (durer_cast(s, &primary, &h) != DURER_HIT || h.object_id != 0) continue;
            /* The light shines from B's side, so the shadow ray must cross B. */
            light = dr_add(h.point, dr_add(dr_scale(g.n, 5), dr_scale(u, lab_uniform(&rng, -1, 1))));
            cast++;
            for (st = 0; st < STRATEGIES; st++) {
                durer_vec3 o = st == STRATEGIES - 1 ? pbrt_origin(&g, &h, dr_sub(light, h.point)) : h.point;
                durer_ray shadow = lab_ray(o, dr_sub(light, o));
                durer_hit sh;
                int got;
                shadow.tmin = strategy_tmin[st];
                shadow.tmax = 1;
                got = durer_cast(s, &shadow, &sh);
                if (got == DURER_HIT && sh.object_id == 0) self[st]++;
                else if (got != DURER_HIT) leak[st]++;
            }
        }
        for (st = 0; st < STRATEGIES; st++) {
            lab_method m = {LAB_TRIANGLE, strategy_names[st], "double", 0, 0, DURER_PRECISION_DOUBLE, 0};
            lab_tally t;
            int leaks;
            for (leaks = 0; leaks < 2; leaks++) { /* wrong = self-hits, then light leaks */
                lab_tally_init(&t);
                t.rays = cast;
                t.wrong = leaks ? leak[st] : self[st];
                lab_row(L, "f6_self_intersection", leaks ? "light leaks" : "self-hits", &m, "gap", gap, &t);
            }
            if (!L->quick)
                lab_note(L, "F6 gap %g %s: self-hit %.3f%%, leak %.3f%%", gap, strategy_names[st],
                         100.0 * (double)self[st] / (double)(cast ? cast : 1),
                         100.0 * (double)leak[st] / (double)(cast ? cast : 1));
        }
        acne_tmin0 += self[0];
        shadow_rays += cast;
        durer_scene_free(s);
    }
    /* Since the kernels refuse a t within their own error bound of tmin
     * (issue 14), a ray from the hit point itself with tmin 0 finds its
     * surface only where the rounded point lies beyond the plane by more
     * than that bound (0.7% of the full sweep, 1.6% of the reduced one,
     * against about 50% before): still caught, at 0.1%. */
    lab_check(L, acne_tmin0 * 1000 >= shadow_rays,
              "F6 baseline still caught: shadow rays with tmin 0 hit their own surface (%ld of %ld, >= 0.1%%)",
              acne_tmin0, shadow_rays);
}
