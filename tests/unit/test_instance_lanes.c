/* test_instance_lanes.c -- the render's AVX2 lanes (lanes.h) against the
 * scalar code they stand for, bit by bit.  A bundle's rays mapped into an instance at once
 * (dr_instance_rays: origins in AVX2 lanes where the machine has them) are
 * each ray's own scalar map, dr_instance_ray, to the bit: o', the origin's
 * bound, the direction's set-up; the rays it keeps, those it leaves to a
 * scale, those it drops.  The rays sit at the lanes' edges: far
 * translations (the scalar bound's other path) beside near ones in one
 * group of four, origins mapped past DBL_MAX, directions that need a
 * scale, origin bounds of nested instances, signed zeros, shared origins
 * and directions, counts that leave a tail. */
#include "testutil.h"
#include "internals.h"

#define N DR_BUNDLE_MAX

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }
static int same_vec(durer_vec3 a, durer_vec3 b)
{
    return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

/* every field of the set-up ray, by bits */
static void assert_same_ray(const dr_ray *a, const dr_ray *b, int i)
{
    int same = same_vec(a->o, b->o) && same_vec(a->d, b->d) && same_vec(a->inv_d, b->inv_d) && a->kx == b->kx &&
               a->ky == b->ky && a->kz == b->kz && same_bits(a->sx, b->sx) && same_bits(a->sy, b->sy) &&
               same_bits(a->sz, b->sz) && same_vec(a->oerr, b->oerr);
    if (!same)
        print_error("ray %d: o' (%.17g %.17g %.17g) vs (%.17g %.17g %.17g), oerr (%.17g %.17g %.17g) vs (%.17g %.17g "
                    "%.17g)\n",
                    i, a->o.x, a->o.y, a->o.z, b->o.x, b->o.y, b->o.z, a->oerr.x, a->oerr.y, a->oerr.z, b->oerr.x,
                    b->oerr.y, b->oerr.z);
    assert_true(same);
}

/* An instance of matrix m over the unit box (needs_refining's extent). */
static void make_instance(dr_instance *in, const double m[16])
{
    durer_box unit;
    memset(in, 0, sizeof *in);
    memcpy(in->m, m, sizeof in->m);
    assert_true(dr_mat_inverse(m, in->inv));
    unit.min = tv3(-1, -1, -1);
    unit.max = tv3(1, 1, 1);
    in->bounds = dr_mat_box(m, unit);
}

/* dr_instance_rays on r[0..n) against dr_instance_ray ray by ray. */
static int check_rays(const dr_instance *in, const dr_ray *r, int n)
{
    dr_ray out[N], one;
    int idx[N], kept[N], k, i, j = 0, mapped = 0;
    uint64_t scaled;
    for (i = 0; i < n; i++) idx[i] = i;
    k = dr_instance_rays(in, r, idx, n, out, kept, &scaled);
    for (i = 0; i < n; i++) {
        double pow2;
        int ok = dr_instance_ray(in, &r[i], &one, &pow2);
        int is_scaled = (int)(scaled >> i & 1), is_kept = j < k && kept[j] == i;
        assert_int_equal(is_scaled, ok && pow2 != 1);
        assert_int_equal(is_kept, ok && pow2 == 1);
        if (is_kept) assert_same_ray(&out[j++], &one, i);
        mapped += is_kept;
    }
    assert_int_equal(j, k);
    return mapped;
}

static void matrix(double m[16], double angle, double sx, double sy, double sz, double tx, double ty, double tz)
{
    double c = cos(angle), s = sin(angle);
    memset(m, 0, 16 * sizeof *m);
    m[0] = c * sx, m[1] = -s * sy, m[3] = tx;
    m[4] = s * sx, m[5] = c * sy, m[7] = ty;
    m[10] = sz, m[11] = tz;
    m[15] = 1;
}

/* A camera's 8 x 8 rays, orthographic (one direction, a grid of origins)
 * or perspective (one origin), with the origin bound oerr. */
static void grid(dr_ray *r, int ortho, durer_vec3 centre, double step, durer_vec3 oerr)
{
    int i;
    for (i = 0; i < N; i++) {
        double u = (i % 8 - 3.5) * step, v = (i / 8 - 3.5) * step;
        durer_vec3 o = ortho ? tv3(centre.x + u, centre.y + v, centre.z) : centre;
        durer_vec3 d = ortho ? tv3(0, 0, -1) : tv3(u, v, -1);
        dr_ray_setup(&r[i], o, d);
        r[i].oerr = oerr;
    }
}

static void test_camera_rays(void **state)
{
    static const double translate[] = {0, 3, -250, 1e6, 1e21};
    dr_ray r[N];
    double m[16];
    size_t t;
    int ortho, n;
    (void)state;
    for (t = 0; t < sizeof translate / sizeof *translate; t++)
        for (ortho = 0; ortho < 2; ortho++) {
            dr_instance in;
            matrix(m, 0.7, 0.5, 2, 1, translate[t], -translate[t] / 3, 1);
            make_instance(&in, m);
            grid(r, ortho, tv3(translate[t], 0, 10), 0.01, tv3(0, 0, 0));
            for (n = 1; n <= N; n++) assert_int_equal(check_rays(&in, r, n), n);
            grid(r, ortho, tv3(1, 2, 10), 0.37, tv3(1e-15, 3e-16, 0x1p-1074)); /* inside an instance */
            for (n = 1; n <= N; n++) assert_int_equal(check_rays(&in, r, n), n);
        }
}

/* Far and near rows side by side in each group of four: a translation of
 * 1000 with origins near it (M o' cancels: far) and far from it (near). */
static void test_far_lanes(void **state)
{
    dr_ray r[N];
    double m[16];
    dr_instance in;
    int i;
    (void)state;
    matrix(m, 0.3, 1, 1, 1, 1000, 1000, 0);
    make_instance(&in, m);
    for (i = 0; i < N; i++) {
        double x = i % 3 == 0 ? -1e6 - i : 1000 + 1e-3 * i;
        dr_ray_setup(&r[i], tv3(x, 1000 - 1e-3 * i, 5), tv3(0, 0, -1));
    }
    assert_int_equal(check_rays(&in, r, N), N);
    matrix(m, 0, 1, 1, 1, 0, 0, 0); /* exact rows: bounds of the smallest subnormal */
    make_instance(&in, m);
    for (i = 0; i < N; i++) dr_ray_setup(&r[i], tv3(0, i, i % 2 ? -0.0 : 0.0), tv3(0, 0, -1));
    assert_int_equal(check_rays(&in, r, N), N);
    matrix(m, 0, 1e-6, 1e-6, 1e-6, 1e21, 0, 0); /* refined origins (needs_refining) */
    make_instance(&in, m);
    for (i = 0; i < N; i++) dr_ray_setup(&r[i], tv3(1e21 + (i % 2 ? 0 : 1e8 * i), 1e-6 * i, 5), tv3(0, 0, -1));
    assert_int_equal(check_rays(&in, r, N), N);
}

/* Origins mapped past DBL_MAX (dropped) and directions that need a scale,
 * mixed in each group of four; signed zeros in the directions. */
static void test_dropped_and_scaled(void **state)
{
    dr_ray r[N];
    double m[16];
    dr_instance in;
    int i, mapped;
    (void)state;
    matrix(m, 0, 1e-100, 1e-100, 1e-100, 0, 0, 0);
    make_instance(&in, m);
    for (i = 0; i < N; i++) {
        durer_vec3 o = tv3(i % 4 == 1 ? 1e250 : 0.5 + i, i % 5 == 2 ? -1e251 : 0.25, 1);
        durer_vec3 d = i % 7 == 3 ? tv3(1e250, 0, -1) : tv3(i % 2 ? -0.0 : 0.0, 0, -1);
        dr_ray_setup(&r[i], o, d);
    }
    mapped = check_rays(&in, r, N);
    assert_true(mapped > 0 && mapped < N);
}

/* One origin, directions at dr_ray_setup's edges: ties between the
 * largest components (which axis is kz), each axis pointing down (kx and
 * ky swapped), zero components of either sign (1/d infinite), directions
 * that need a scale or vanish in the child, and rays of another origin
 * among them. */
static void test_direction_lanes(void **state)
{
    static const double c[] = {1, -1, 0.5, -0.5, 0, -0.0, 1e250, 3, -3, 1e-250};
    const int nc = (int)(sizeof c / sizeof *c);
    dr_ray r[N];
    double m[16];
    int rotation, i, mapped;
    (void)state;
    for (rotation = 0; rotation < 4; rotation++) {
        dr_instance in;
        if (rotation == 2) matrix(m, 0, 1e-100, 1e-100, 1e-100, 0, 0, 0);      /* 1e250 needs a scale */
        else if (rotation == 3) matrix(m, 0, 1e100, 1e100, 1e100, 0, 0, 0);    /* 1e-250 vanishes */
        else matrix(m, rotation * 0.25 * 3.141592653589793, 1, 1, 1, 2, 3, 4); /* 45 degrees: ties stay ties or not */
        make_instance(&in, m);
        for (i = 0; i < N; i++) {
            int a = i % nc, b = (i / nc + i) % nc, e = (i / 3) % nc;
            durer_vec3 d = tv3(c[a], c[b], c[e]);
            if (d.x == 0 && d.y == 0 && d.z == 0) d.z = -1;
            if (i % 16 == 5) d = tv3(1e-250, -1e-250, 1e-250);
            dr_ray_setup(&r[i], tv3(0.5, -0.25, i % 13 == 12 ? 9 : 8), d); /* another origin now and then */
            r[i].oerr = tv3(1e-17, 0, 2e-17);
        }
        mapped = check_rays(&in, r, N);
        assert_true(mapped > N / 2);
    }
}

/* Random instances and orthographic bundles, origins of every magnitude:
 * a lane's roundings differ from the scalar ones somewhere among them
 * when any operation or its order differs. */
static double uniform(uint64_t *state)
{
    *state = *state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*state >> 11) * 0x1p-53;
}
static void test_random_bundles(void **state)
{
    uint64_t seed = 15;
    int b, i;
    (void)state;
    for (b = 0; b < 400; b++) {
        dr_ray r[N];
        double m[16], mag = pow(10, 12 * uniform(&seed) - 4);
        dr_instance in;
        durer_vec3 d = tv3(uniform(&seed) - 0.5, uniform(&seed) - 0.5, -1);
        matrix(m, 6.3 * uniform(&seed), 0.1 + 3 * uniform(&seed), 0.1 + 3 * uniform(&seed), 0.1 + 3 * uniform(&seed),
               mag * (uniform(&seed) - 0.5), mag * (uniform(&seed) - 0.5), mag * (uniform(&seed) - 0.5));
        m[2] = uniform(&seed) - 0.5; /* a shear, so that every entry counts */
        m[8] = uniform(&seed) - 0.5;
        make_instance(&in, m);
        for (i = 0; i < N; i++) {
            durer_vec3 o = tv3(mag * (uniform(&seed) - 0.5), mag * (uniform(&seed) - 0.5), mag * uniform(&seed));
            if (b % 3 == 2) { /* a perspective camera's: one origin, a direction each */
                o = tv3(mag, -mag, 0.5 * mag);
                d = tv3(uniform(&seed) - 0.5, uniform(&seed) - 0.5, uniform(&seed) - 0.5);
            }
            dr_ray_setup(&r[i], o, d);
            if (b % 2) r[i].oerr = tv3(mag * 1e-16 * uniform(&seed), mag * 1e-16 * uniform(&seed), 0);
        }
        assert_int_equal(check_rays(&in, r, N), N);
    }
}

/* A bundle's hits mapped out of an instance at once (dr_instance_hits_out)
 * against dr_instance_hit_out hit by hit: a sphere's hits, whose surface
 * point the sphere finds, and hits mapped out of an inner instance already,
 * whose points and bounds are of every magnitude, signed zeros and
 * subnormals among them; some rays found nothing. */
static void test_hits_out(void **state)
{
    durer_scene *s = durer_scene_create();
    uint32_t g, sphere, inst;
    double m[16];
    uint64_t seed = 37;
    int b, j;
    (void)state;
    matrix(m, 0.4, 0.5, 2, 1.5, 3, -2, 1);
    m[2] = 0.3;
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, g, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, &sphere), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, &inst), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    for (b = 0; b < 200; b++) {
        dr_ray local[N];
        dr_hit h[N], want[N];
        int found[N], n = 1 + b % N;
        double mag = pow(2, 200 * uniform(&seed) - 100);
        for (j = 0; j < n; j++) {
            dr_ray world;
            double pow2;
            memset(&h[j], 0, sizeof h[j]);
            dr_ray_setup(&world, tv3(3 + 0.01 * j, -2, 10), tv3(0, 0, -1));
            assert_true(dr_instance_ray(&s->instances[inst], &world, &local[j], &pow2));
            h[j].t = 9 + 0.1 * uniform(&seed);
            h[j].n = tv3(uniform(&seed) - 0.5, uniform(&seed) - 0.5, uniform(&seed) - 0.5);
            h[j].object = sphere;
            h[j].world_copy = DURER_INVALID_ID;
            h[j].instance = b % 2 ? DURER_INVALID_ID : 7; /* else mapped out of an inner one, 7 */
            h[j].p = tv3(mag * (uniform(&seed) - 0.5), j % 5 == 1 ? -0.0 : mag * uniform(&seed),
                         j % 7 == 2 ? 0x1p-1070 : -mag);
            h[j].perr = tv3(mag * 1e-16 * uniform(&seed), j % 3 ? 0 : 0x1p-1074, mag * 1e-15);
            found[j] = j % 6 != 4;
            want[j] = h[j];
            if (found[j]) dr_instance_hit_out(s, inst, &local[j], &want[j], 1);
        }
        dr_instance_hits_out(s, inst, local, h, found, n);
        for (j = 0; j < n; j++) {
            assert_true(same_vec(h[j].p, want[j].p));
            assert_true(same_vec(h[j].perr, want[j].perr));
            assert_true(same_vec(h[j].n, want[j].n));
            assert_int_equal(h[j].instance, want[j].instance);
        }
    }
    durer_scene_free(s);
}

/* Ray i of bundle b for the box tests: origin within mag of the world's,
 * direction random but for zero components of either sign, subnormal and
 * huge ones on x (one bundle in three) and on y or z (one in four); zero
 * and signed-zero origins on y (one in five), runs of one origin (one in
 * seven). */
static void box_test_ray(dr_ray *r, int i, int b, double mag, uint64_t *seed)
{
    static const double special[] = {0, -0.0, 0x1p-1060, -0x1p-1030, 0x1p1023, 1e-300, -1, 0.5};
    durer_vec3 o = tv3(mag * (uniform(seed) - 0.5), mag * (uniform(seed) - 0.5), mag * (uniform(seed) - 0.5));
    durer_vec3 d = tv3(uniform(seed) - 0.5, uniform(seed) - 0.5, uniform(seed) - 0.5);
    if (b % 3 == 0) d.x = special[(b + i) % 8];
    if (b % 4 == 1) {
        if (b % 8 == 1) d.y = special[(b / 4 + i) % 8];
        else d.z = special[(b / 4 + i) % 8];
    }
    if (b % 5 == 2) o.y = i % 2 ? -0.0 : 0.0;
    if (b % 7 == 3 && i % 3) o = r[i - 1].o;
    if (d.x == 0 && d.y == 0 && d.z == 0) d.z = 1;
    dr_ray_setup(&r[i], o, d);
}

/* A bundle's box tests four rays at a time (dr_slab_lanes_meet) against
 * each ray's own dr_slab_ray_setup and dr_slab_meets: box_test_ray's rays
 * (a NaN slab among them), origins of every magnitude, tmin of -inf, and
 * boxes flat, empty, infinite. */
static void test_slab_lanes(void **state)
{
    uint64_t seed = 5;
    int b, i, k;
    (void)state;
    for (b = 0; b < 3000; b++) {
        dr_ray r[N];
        dr_slab_ray sr[N], one;
        dr_slab_lanes lanes;
        double tmin[N], tmax[N], mag = pow(10, 40 * uniform(&seed) - 20), magnitude = mag * 4 * uniform(&seed);
        durer_box box;
        int n = 1 + (int)(uniform(&seed) * N);
        uint64_t got, want = 0;
        double *lo = (double *)(void *)&box.min, *hi = (double *)(void *)&box.max;
        for (k = 0; k < 3; k++) {
            double c = mag * (uniform(&seed) - 0.5), w = b % 5 == 1 && k == 2 ? 0 : mag * uniform(&seed);
            lo[k] = c - w;
            hi[k] = c + w;
        }
        if (b % 11 == 3) box.min.y = INFINITY, box.max.y = -INFINITY; /* empty */
        if (b % 13 == 4) box.min.x = -INFINITY, box.max.x = INFINITY; /* a plane's */
        for (i = 0; i < n; i++) {
            box_test_ray(r, i, b, mag, &seed);
            tmin[i] = b % 7 == 2 ? -INFINITY : mag * (uniform(&seed) - 0.2);
            tmax[i] = b % 9 == 5 ? INFINITY : tmin[i] + mag * 3 * uniform(&seed);
        }
        dr_slab_lanes_setup(&lanes, r, n, magnitude, sr);
        got = dr_slab_lanes_meet(&lanes, sr, n, &box, tmin, tmax);
        for (i = 0; i < n; i++) {
            dr_slab_ray_setup(&one, &r[i], magnitude);
            if (dr_slab_meets(&one, &box, tmin[i], tmax[i])) want |= (uint64_t)1 << i;
        }
        if (got != want)
            print_error("bundle %d: %llx, not %llx\n", b, (unsigned long long)got, (unsigned long long)want);
        assert_true(got == want);
    }
    { /* rays from the world origin with no range (tmin = tmax = 0) and no magnitude, their slack DBL_MIN
       * alone, at boxes touching it within that slack and the tiny widening: met or not by a hair */
        static const double edge[] = {DBL_MIN, 2 * DBL_MIN, -DBL_MIN, 0x1p-1070, 0, -0x1p-1073, 1e-300, 3 * DBL_MIN};
        dr_ray r[N];
        dr_slab_ray sr[N], one;
        dr_slab_lanes lanes;
        double tmin[N], tmax[N];
        uint64_t want = 0, got;
        durer_box box;
        int e;
        for (e = 0; e < 8; e++) {
            box.min = tv3(edge[e], -1, -1);
            box.max = tv3(1, 1, 1);
            want = 0;
            for (i = 0; i < N; i++) {
                dr_ray_setup(&r[i], tv3(0, 0, i % 2 ? -0.0 : 0.0), tv3(1 + i % 3, 1, i % 4 ? 1 : -1));
                tmin[i] = tmax[i] = 0;
                dr_slab_ray_setup(&one, &r[i], 0);
                if (dr_slab_meets(&one, &box, tmin[i], tmax[i])) want |= (uint64_t)1 << i;
            }
            dr_slab_lanes_setup(&lanes, r, N, 0, sr);
            got = dr_slab_lanes_meet(&lanes, sr, N, &box, tmin, tmax);
            assert_true(got == want);
        }
        /* origins 1000 out along y or z, a box beyond x = 0 by half their slack (2^-30 of 1000): met
         * only through the slack of the largest |o| */
        box.min = tv3(0x1p-31 * 1000, -3000, -3000);
        box.max = tv3(1, 3000, 3000);
        want = 0;
        for (i = 0; i < N; i++) {
            dr_ray_setup(&r[i], i % 2 ? tv3(0, 1000, 1) : tv3(0, -1, -1000), tv3(1, 0.001, 0.001));
            tmin[i] = tmax[i] = 0;
            dr_slab_ray_setup(&one, &r[i], 0);
            if (dr_slab_meets(&one, &box, tmin[i], tmax[i])) want |= (uint64_t)1 << i;
        }
        assert_true(want == ~(uint64_t)0);
        dr_slab_lanes_setup(&lanes, r, N, 0, sr);
        got = dr_slab_lanes_meet(&lanes, sr, N, &box, tmin, tmax);
        assert_true(got == want);
    }
}

/* A bundle's extent for its box bounds in lanes against ray by ray: the
 * same values (a zero origin's sign aside, which the bounds never show:
 * compared by value there), and the axes of a NaN slab; box_test_ray's
 * rays, origins of every magnitude. */
static void test_slab_extent(void **state)
{
    uint64_t seed = 77;
    int b, i, k;
    (void)state;
    for (b = 0; b < 3000; b++) {
        dr_ray r[N];
        double lanes[14], rays[14], mag = pow(10, 40 * uniform(&seed) - 20), magnitude = mag * 4 * uniform(&seed);
        int n = 4 + (int)(uniform(&seed) * (N - 4)), nan_axes, want = 0;
        for (i = 0; i < n; i++) {
            box_test_ray(r, i, b, mag, &seed);
            for (k = 0; k < 3; k++) {
                const double *inv = (const double *)(const void *)&r[i].inv_d,
                             *dd = (const double *)(const void *)&r[i].d;
                if (isinf(inv[k]) && dd[k] != 0) want |= 1 << k;
            }
        }
        nan_axes = dr_slab_extent(r, n, magnitude, 1, lanes);
        assert_int_equal(dr_slab_extent(r, n, magnitude, 0, rays), -1);
        if (nan_axes >= 0) assert_int_equal(nan_axes, want); /* -1: no AVX2 here */
        for (k = 0; k < 14; k++) {
            int origin = k < 6;
            if (!(origin ? lanes[k] == rays[k] : same_bits(lanes[k], rays[k])))
                print_error("bundle %d value %d: %.17g, not %.17g\n", b, k, lanes[k], rays[k]);
            assert_true(origin ? lanes[k] == rays[k] : same_bits(lanes[k], rays[k]));
        }
    }
}

/* Bundles of scattered rays (origins and directions apart, neither
 * camera's) through a root with no structure, its members culled by the
 * bundle's bounds (bundle_none.c, the rays' extent taken in lanes) and
 * followed into instances: every ray's answer is durer_cast's, to the
 * bit. */
static void test_scattered_bundles(void **state)
{
    durer_scene *s = durer_scene_create();
    uint32_t g, k;
    double m[16];
    uint64_t seed = 99;
    int b, i;
    (void)state;
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_ACCEL, DURER_ACCEL_NONE), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, g, tv3(0, 0, 0), 0.5, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    for (k = 0; k < 6; k++) {
        assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(3.0 * k - 7, k % 2 ? 2 : -2, -1), 0.7,
                                                DURER_DEFAULT_MATERIAL, NULL),
                         DURER_OK);
        matrix(m, 0.5 * k, 1 + 0.2 * k, 0.6, 1, 3.0 * k - 7.5, k % 2 ? -2 : 2, 0.5);
        assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_OK);
    }
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    for (b = 0; b < 400; b++) {
        durer_ray rays[16];
        durer_hit hits[16], one;
        int results[16], n = 4 + b % 13;
        durer_vec3 o = tv3(20 * (uniform(&seed) - 0.5), 8 * (uniform(&seed) - 0.5), 10);
        for (i = 0; i < n; i++) {
            rays[i] = tray(tv3(o.x + 2 * uniform(&seed), o.y + 2 * uniform(&seed), o.z + uniform(&seed)),
                           tv3(uniform(&seed) - 0.5, uniform(&seed) - 0.5, -1 - uniform(&seed)));
            rays[i].tmax = b % 4 ? INFINITY : 9 + 3 * uniform(&seed);
        }
        dr_cast_bundle(s, rays, n, hits, results, 1);
        for (i = 0; i < n; i++) {
            int want = durer_cast(s, &rays[i], &one);
            assert_int_equal(results[i], want);
            if (want != DURER_HIT) continue;
            assert_true(same_bits(hits[i].t, one.t) && same_vec(hits[i].normal, one.normal) &&
                        same_vec(hits[i].point_error, one.point_error));
            assert_int_equal(hits[i].object_id, one.object_id);
            assert_int_equal(hits[i].instance_id, one.instance_id);
        }
    }
    durer_scene_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_camera_rays),        cmocka_unit_test(test_far_lanes),
        cmocka_unit_test(test_dropped_and_scaled), cmocka_unit_test(test_random_bundles),
        cmocka_unit_test(test_direction_lanes),    cmocka_unit_test(test_hits_out),
        cmocka_unit_test(test_slab_lanes),         cmocka_unit_test(test_scattered_bundles),
        cmocka_unit_test(test_slab_extent),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
