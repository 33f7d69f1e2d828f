/* test_leaf_filter.c -- the mesh BVH's float leaf filter (accel/bvh/
 * leaf_filter.h) against the exact double watertight kernel it guards: on
 * adversarial rays (through vertices and edge points, slivers 10^+-8, far
 * origins, far meshes, subnormal and huge directions, tiny meshes) every
 * triangle the kernel hits, at any t, is kept; each edge function's float
 * error stays within the bound; the SSE and portable filters decide alike;
 * and the filter still drops most triangles a ray plainly misses.  Past
 * the proven range the filter is off. */
#include "internals.h"
#include "testutil.h"

#include <float.h>

#define FAN 6 /* triangles around a vertex: a leaf and a half */

typedef struct tally {
    long tested, hits, dropped;
    double worst; /* largest |float edge - double edge| / bound seen */
} tally;

static uint64_t rng_state = 0x2545F4914F6CDD1Dull;
static double uniform(double lo, double hi)
{
    rng_state ^= rng_state << 13, rng_state ^= rng_state >> 7, rng_state ^= rng_state << 17;
    return lo + (hi - lo) * ((double)(rng_state >> 11) * 0x1p-53);
}
static durer_vec3 unit_vector(void)
{
    for (;;) {
        durer_vec3 v = dr_v3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
        double l = sqrt(dr_dot(v, v));
        if (l > 0.1 && l <= 1) return dr_scale(v, 1 / l);
    }
}

/* The double kernel's edge functions of the triangle (its sheared
 * coordinates, then the exact-sign products): within 2^-28 of the bound of
 * the exact ones, which is all this test needs. */
static void double_edges(const dr_shear *s, const double *p0, const double *p1, const double *p2, double e[3])
{
    const double *p[3] = {p0, p1, p2};
    double x[3], y[3];
    int j;
    for (j = 0; j < 3; j++) {
        double z = p[j][s->kz] - s->oz;
        x[j] = (p[j][s->kx] - s->ox) - s->sx * z;
        y[j] = (p[j][s->ky] - s->oy) - s->sy * z;
    }
    for (j = 0; j < 3; j++) e[j] = dr_exact_sign_det2(x[(j + 2) % 3], y[(j + 1) % 3], y[(j + 2) % 3], x[(j + 1) % 3]);
}

/* The n triangles (vertices v, 9 doubles each, one mesh) against one ray:
 * leaves of 4 in order, as the BVH's. */
static void check_ray(const double *v, size_t n, durer_vec3 o, durer_vec3 d, tally *t)
{
    durer_scene *s = durer_scene_create();
    uint32_t *tris = (uint32_t *)malloc(4 * n * sizeof *tris);
    dr_leaf_floats l;
    dr_leaf_filter f;
    dr_ray r;
    dr_shear sh;
    size_t k;
    for (k = 0; k < n; k++) {
        tris[4 * k] = (uint32_t)(3 * k), tris[4 * k + 1] = (uint32_t)(3 * k + 1), tris[4 * k + 2] = (uint32_t)(3 * k + 2);
        tris[4 * k + 3] = (uint32_t)k;
    }
    assert_int_equal(dr_leaf_floats_build(s, v, 3, 3 * n, tris, n, &l), DURER_OK);
    memset(&f, 0, sizeof f);
    dr_ray_setup(&r, o, d);
    dr_shear_setup(&sh, &r);
    dr_leaf_filter_setup(&f, &l, &r);
    assert_true(f.on);
    for (k = 0; k < n; k += 4) {
        uint32_t count = (uint32_t)(n - k < 4 ? n - k : 4), i;
        unsigned keep = dr_leaf_keep_portable(&f, tris + 4 * k, count);
        assert_int_equal(dr_leaf_keep(&f, tris + 4 * k, count), keep); /* SSE and portable alike */
        for (i = 0; i < count; i++) {
            const double *p0 = v + 9 * (k + i);
            double tt, u, w, de[3];
            durer_vec3 nrm; /* the hit's normal (-O2): not checked here */
            const float *const fp[3] = {l.v + 9 * (k + i), l.v + 9 * (k + i) + 3, l.v + 9 * (k + i) + 6};
            float fe[3], bound = dr_leaf_edges(&f, fp, fe);
            int hit = dr_watertight(&sh, p0, p0 + 3, p0 + 6, -INFINITY, INFINITY, &tt, &u, &w DR_WT_NORMAL(&nrm)), j;
            (void)nrm;
            double_edges(&sh, p0, p0 + 3, p0 + 6, de);
            for (j = 0; j < 3; j++) {
                double ratio = fabs((double)fe[j] - de[j]) / bound;
                if (ratio > t->worst) t->worst = ratio;
            }
            t->tested++;
            t->hits += hit;
            t->dropped += !(keep >> i & 1);
            if (hit && !(keep >> i & 1))
                fail_msg("dropped a hit: triangle %a %a %a / %a %a %a / %a %a %a, ray %a %a %a dir %a %a %a", p0[0],
                         p0[1], p0[2], p0[3], p0[4], p0[5], p0[6], p0[7], p0[8], o.x, o.y, o.z, d.x, d.y, d.z);
        }
    }
    dr_leaf_floats_release(s, &l);
    free(tris);
    durer_scene_free(s);
}

static void put(double *v, durer_vec3 p)
{
    v[0] = p.x, v[1] = p.y, v[2] = p.z;
}

/* A fan of FAN triangles around centre c in the plane of axes a, b (|a|,
 * |b| the sizes: slivers when they differ by 10^8), with the fan's
 * vertices on an ellipse. */
static void fan(durer_vec3 c, durer_vec3 a, durer_vec3 b, double *v)
{
    int k;
    for (k = 0; k < FAN; k++) {
        double t0 = 2 * 3.141592653589793 * k / FAN, t1 = 2 * 3.141592653589793 * (k + 1) / FAN;
        put(v + 9 * k, c);
        put(v + 9 * k + 3, dr_add(c, dr_add(dr_scale(a, cos(t0)), dr_scale(b, sin(t0)))));
        put(v + 9 * k + 6, dr_add(c, dr_add(dr_scale(a, cos(t1)), dr_scale(b, sin(t1)))));
    }
}

/* A point of the fan to aim at: its centre (a vertex of every triangle), a
 * rim vertex, a point along a spoke or a rim edge (rounded, so within ulps
 * of the edge), or any point of a triangle. */
static durer_vec3 target(const double *v)
{
    int k = (int)uniform(0, FAN), kind = (int)uniform(0, 5);
    const double *p = v + 9 * k;
    durer_vec3 p0 = dr_v3(p[0], p[1], p[2]), p1 = dr_v3(p[3], p[4], p[5]), p2 = dr_v3(p[6], p[7], p[8]);
    double s = uniform(0, 1), w = uniform(0, 1 - s);
    switch (kind) {
    case 0: return p0;
    case 1: return p1;
    case 2: return dr_add(p0, dr_scale(dr_sub(p1, p0), s));
    case 3: return dr_add(p1, dr_scale(dr_sub(p2, p1), s));
    default: return dr_add(p0, dr_add(dr_scale(dr_sub(p1, p0), s), dr_scale(dr_sub(p2, p0), w)));
    }
}

/* A direction of length `len` near u, with the two other components scaled
 * by `side` (subnormal when tiny). */
static durer_vec3 direction(durer_vec3 u, double len, double side)
{
    durer_vec3 a = dr_v3(fabs(u.x) >= fabs(u.y) && fabs(u.x) >= fabs(u.z) ? u.x : u.x * side,
                         fabs(u.y) > fabs(u.x) && fabs(u.y) >= fabs(u.z) ? u.y : u.y * side,
                         fabs(u.z) > fabs(u.x) && fabs(u.z) > fabs(u.y) ? u.z : u.z * side);
    return dr_scale(a, len);
}

/* Rays from `dist` away (times the fan's size) through targets of fans of
 * size `size`, aspect `aspect`, centred `offset` from the world origin. */
static void sweep(double size, double aspect, double offset, double dist, double len, double side, int rays,
                  tally *t)
{
    double v[9 * FAN];
    int k;
    for (k = 0; k < rays; k++) {
        durer_vec3 n = unit_vector(), a, b, c = dr_scale(unit_vector(), offset), p, u;
        a = dr_cross(n, unit_vector());
        a = dr_scale(a, size / sqrt(dr_dot(a, a)));
        b = dr_cross(n, a);
        b = dr_scale(b, size * aspect / sqrt(dr_dot(b, b)));
        fan(c, a, b, v);
        p = target(v);
        u = direction(unit_vector(), 1, side);
        u = dr_scale(u, 1 / sqrt(dr_dot(u, u)));
        check_ray(v, FAN, dr_sub(p, dr_scale(u, dist * size)), direction(u, len, 1), t);
    }
}

static void report(const char *what, const tally *t)
{
    print_message("%-28s %7ld triangles, %6ld hit, %6ld dropped, worst error/bound %.3g\n", what, t->tested, t->hits,
                  t->dropped, t->worst);
    assert_true(t->worst <= 1);
    assert_true(t->hits > 0);
}

static void test_keeps_every_hit(void **state)
{
    static const struct {
        const char *name;
        double size, aspect, offset, dist, len, side;
    } sweeps[] = {
        {"unit fans", 1, 1, 0, 3, 1, 1},
        {"slivers 1e-8", 1, 1e-8, 0, 3, 1, 1},
        {"slivers 1e8", 1e-4, 1e8, 0, 3, 1, 1},
        {"far origins 1e6", 1, 1, 0, 1e6, 1, 1},
        {"far origins 1e12", 1, 1, 0, 1e12, 1, 1},
        {"far origins 1e12, far mesh", 1, 1, 1e6, 1e12, 1, 1},
        {"far meshes 1e9", 1, 1, 1e9, 5, 1, 1},
        {"tiny meshes 1e-30", 1e-30, 1, 0, 3, 1, 1},
        {"tiny directions 1e-305", 1, 1, 0, 3, 1e-305, 1},
        {"subnormal side components", 1, 1, 0, 3, 1, 1e-315},
        {"huge directions", 1, 1, 0, 3, 1e300, 1},
        {"near origins 1e-6", 1, 1, 0, 1e-6, 1, 1},
    };
    size_t k;
    (void)state;
    for (k = 0; k < sizeof sweeps / sizeof sweeps[0]; k++) {
        tally t = {0, 0, 0, 0};
        sweep(sweeps[k].size, sweeps[k].aspect, sweeps[k].offset, sweeps[k].dist, sweeps[k].len, sweeps[k].side,
              3000, &t);
        report(sweeps[k].name, &t);
    }
}

/* The filter is useful: a ray that plainly misses a fan (aimed a fan's
 * size beside it) has every triangle dropped. */
static void test_drops_plain_misses(void **state)
{
    double v[9 * FAN];
    tally t = {0, 0, 0, 0};
    int k;
    (void)state;
    for (k = 0; k < 1000; k++) {
        fan(dr_v3(0, 0, 0), dr_v3(1, 0, 0), dr_v3(0, 1, 0), v);
        check_ray(v, FAN, dr_v3(uniform(2.5, 4), uniform(-4, 4), 5), dr_v3(uniform(-0.1, 0.1), uniform(-0.1, 0.1), -1),
                  &t);
    }
    assert_int_equal(t.hits, 0);
    assert_int_equal(t.dropped, t.tested);
}

/* Past the proven range (an extent or an origin beyond 2^50, or a vertex
 * not finite) the filter is off and every triangle goes to the kernel. */
static void test_off_past_range(void **state)
{
    durer_scene *s = durer_scene_create();
    double v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    uint32_t tris[4] = {0, 1, 2, 0};
    dr_leaf_floats l;
    dr_leaf_filter f;
    dr_ray r;
    (void)state;
    memset(&f, 0, sizeof f);
    assert_int_equal(dr_leaf_floats_build(s, v, 3, 3, tris, 1, &l), DURER_OK);
    dr_ray_setup(&r, dr_v3(0.2, 0x1p51, 3), dr_v3(0, 0, -1)); /* its nearest point to the mesh is as far */
    dr_leaf_filter_setup(&f, &l, &r);
    assert_false(f.on);
    dr_ray_setup(&r, dr_v3(0.2, 0.2, 0x1p51), dr_v3(0, 0, -1)); /* moved along the ray: near */
    dr_leaf_filter_setup(&f, &l, &r);
    assert_true(f.on);
    dr_ray_setup(&r, dr_v3(0.2, 0.2, 3), dr_v3(0, 0, -1));
    dr_leaf_filter_setup(&f, &l, &r);
    assert_true(f.on);
    dr_leaf_floats_release(s, &l);
    v[3] = 0x1p52;
    assert_int_equal(dr_leaf_floats_build(s, v, 3, 3, tris, 1, &l), DURER_OK);
    dr_leaf_filter_setup(&f, &l, &r);
    assert_false(f.on);
    dr_leaf_floats_release(s, &l);
    v[3] = NAN;
    assert_int_equal(dr_leaf_floats_build(s, v, 3, 3, tris, 1, &l), DURER_OK);
    dr_leaf_filter_setup(&f, &l, &r);
    assert_false(f.on);
    dr_leaf_floats_release(s, &l);
    durer_scene_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_keeps_every_hit),
        cmocka_unit_test(test_drops_plain_misses),
        cmocka_unit_test(test_off_past_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
