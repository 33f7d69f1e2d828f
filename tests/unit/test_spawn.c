/* test_spawn.c -- issue 14: point_error on every hit, the spawn API, and
 * kernels that refuse an uncertain t.  Exact answers come from integer
 * arithmetic (exact_sign.h) or from analytic geometry, never from durer. */
#include "testutil.h"

#include "exact_sign.h"

#include <float.h>

/* ------------------------------------------------------------ the statuses */

static durer_scene *unit_sphere_scene(void)
{
    durer_scene *s = durer_scene_create();
    assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

static void test_statuses(void **state)
{
    durer_scene *s = unit_sphere_scene();
    durer_ray r = tray(tv3(0, 0, 5), tv3(0, 0, -1)), out;
    durer_hit h, miss, bad;
    (void)state;
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    r.direction = tv3(1, 0, 0); /* along the side: a miss */
    assert_int_equal(durer_cast(s, &r, &miss), DURER_MISS);
    assert_true(isinf(miss.t) && miss.t > 0); /* a miss says so in t */

    assert_int_equal(durer_spawn_ray(NULL, tv3(0, 0, 1), &out), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_spawn_ray(&h, tv3(0, 0, 1), NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_spawn_ray(&h, tv3(0, 0, 0), &out), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_spawn_ray(&h, tv3(NAN, 0, 1), &out), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_spawn_ray(&h, tv3(INFINITY, 0, 1), &out), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_spawn_ray(&miss, tv3(0, 0, 1), &out), DURER_ERROR_INVALID_ARGUMENT);
    bad = h;
    bad.point_error.y = NAN;
    assert_int_equal(durer_spawn_ray(&bad, tv3(0, 0, 1), &out), DURER_ERROR_INVALID_ARGUMENT);
    bad = h;
    bad.normal = tv3(0, 0, 0);
    assert_int_equal(durer_spawn_ray(&bad, tv3(0, 0, 1), &out), DURER_ERROR_INVALID_ARGUMENT);

    assert_int_equal(durer_spawn_ray_to(NULL, tv3(0, 0, 9), &out), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_spawn_ray_to(&h, tv3(0, 0, 9), NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_spawn_ray_to(&h, tv3(0, NAN, 9), &out), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_spawn_ray_to(&miss, tv3(0, 0, 9), &out), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_spawn_ray_between(&h, NULL, &out), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_spawn_ray_between(NULL, &h, &out), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_spawn_ray_between(&h, &miss, &out), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_spawn_ray_between(&h, &h, NULL), DURER_ERROR_INVALID_ARGUMENT);

    /* the ranges the API promises, and the side each origin is moved to */
    assert_int_equal(durer_spawn_ray(&h, tv3(0, 0, 1), &out), DURER_OK);
    assert_true(out.tmin == 0 && isinf(out.tmax) && out.origin.z > 1);
    assert_int_equal(durer_cast(s, &out, &bad), DURER_MISS);
    assert_int_equal(durer_spawn_ray(&h, tv3(0, 0, -1), &out), DURER_OK);
    assert_true(out.origin.z < 1);
    assert_int_equal(durer_cast(s, &out, &bad), DURER_HIT); /* the far side, never the near one */
    assert_true(bad.point.z < -0.99);
    assert_int_equal(durer_spawn_ray_to(&h, tv3(0, 0, 9), &out), DURER_OK);
    assert_true(out.tmin == 0 && out.tmax == 1 - 0x1p-50);
    assert_true(out.origin.z + out.direction.z == 9);
    durer_scene_free(s);
}

/* ------------------------------------------ the sliver triangle */

/* A triangle with coordinates 10^U(-8, 8) (pbrt's Reintersect draws them so),
 * found by a small search: from the hit of `eye`, the ray spawned along w
 * was reported to hit the triangle again by the watertight kernel before it
 * refused a t within its error bound (its t, with tmin -inf, is > 0). */
static const durer_vec3 sliver[3] = {{0x1.2e2fae6e9939dp-24, -0x1.dcbe95e741a2fp-16, -0x1.767c85aad6d3cp+26},
                                     {0x1.a3ce503cf8ea9p-22, 0x1.13f3695f1978bp+13, 0x1.f101e3c82bd21p-26},
                                     {0x1.bbeb2505a61fap-1, -0x1.080372eb2d9ccp+18, -0x1.480c6150a4fc7p+4}};
static const durer_vec3 sliver_eye = {0x1.edd3e3093b503p-20, -0x1.01a111ab5a0dp-12, 0x1.04c6c91ac4b5ap+24};
static const durer_vec3 sliver_look = {0x1.767823350486cp-3, -0x1.b2d1ae901dceap+15, -0x1.2f240bb93bddep+26};
static const durer_vec3 sliver_w = {-0x1.57f142f4a03acp-2, 0x1.d90136e6bcc5cp-1, 0x1.780240e9a75ddp-3};

static durer_scene *sliver_scene(int as_mesh, int method)
{
    const uint32_t idx[3] = {0, 1, 2};
    durer_scene *s = durer_scene_create();
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRIANGLE_METHOD, method), DURER_OK);
    if (as_mesh)
        assert_int_equal(durer_scene_add_mesh(s, DURER_ROOT_GROUP, sliver, 3, idx, 1, DURER_DEFAULT_MATERIAL, NULL),
                         DURER_OK);
    else
        assert_int_equal(durer_scene_add_triangle(s, DURER_ROOT_GROUP, sliver[0], sliver[1], sliver[2],
                                                  DURER_DEFAULT_MATERIAL, NULL),
                         DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

/* The ray o + t w (t > 0) meets the plane of v exactly when o and w lie on
 * opposite sides of it: same non-zero signs are an exact miss. */
static int exact_miss(const durer_vec3 v[3], const durer_ray *r)
{
    int so = ex_orient(v[0], v[1], v[2], r->origin, 1), sd = ex_orient(v[0], v[1], v[2], r->direction, 0);
    assert_true(so != 2 && sd != 2); /* representable in exact_sign.h's integers */
    return so != 0 && so == sd;
}

static void test_sliver_not_hit_again(void **state)
{
    int mesh;
    (void)state;
    for (mesh = 0; mesh < 2; mesh++) {
        durer_scene *s = sliver_scene(mesh, DURER_TRIANGLE_WATERTIGHT);
        durer_ray eye = tray(sliver_eye, sliver_look), out, raw;
        durer_hit h, again;
        assert_int_equal(durer_cast(s, &eye, &h), DURER_HIT);
        assert_int_equal(durer_spawn_ray(&h, sliver_w, &out), DURER_OK);
        assert_true(exact_miss(sliver, &out));
        raw = out;
        raw.tmin = -INFINITY; /* no refusal: the kernel's own rounding puts a root ahead */
        assert_int_equal(durer_cast(s, &raw, &again), DURER_HIT);
        assert_true(again.t > 0);
        assert_int_equal(durer_cast(s, &out, &again), DURER_MISS);
        assert_int_equal(durer_occluded(s, &out), DURER_MISS);
        durer_scene_free(s);
    }
}

/* Random slivers and spawned rays, every method and precision: no spawned
 * ray whose exact answer is a miss hits its triangle. */
static uint64_t lcg_state = 14;
static double urand(void)
{
    lcg_state = lcg_state * 6364136223846793005u + 1442695040888963407u;
    return ((double)(lcg_state >> 11) + 0.5) * 0x1p-53;
}
static double sliver_coord(void)
{
    double v = pow(10, -8 + 16 * urand());
    return urand() < 0.5 ? -v : v;
}
static durer_vec3 unit_dir(void)
{
    for (;;) {
        double x = 2 * urand() - 1, y = 2 * urand() - 1, z = 2 * urand() - 1, l = x * x + y * y + z * z;
        if (l > 1e-4 && l <= 1) return tv3(x / sqrt(l), y / sqrt(l), z / sqrt(l));
    }
}

static void test_random_slivers(void **state)
{
    int method, precision, k, j, casts = 0;
    (void)state;
    for (precision = 0; precision < DURER_PRECISION_COUNT; precision++)
        for (method = 0; method < DURER_TRIANGLE_METHOD_COUNT; method++)
            for (k = 0; k < 25; k++) {
                durer_vec3 v[3];
                const uint32_t idx[3] = {0, 1, 2};
                durer_scene *s = durer_scene_create();
                durer_ray eye;
                durer_hit h, again;
                double b1 = urand(), b2 = urand();
                int i;
                for (i = 0; i < 3; i++) v[i] = tv3(sliver_coord(), sliver_coord(), sliver_coord());
                if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
                assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRIANGLE_METHOD, method), DURER_OK);
                assert_int_equal(durer_scene_set_option(s, DURER_OPTION_PRECISION, precision), DURER_OK);
                assert_int_equal(durer_scene_add_mesh(s, DURER_ROOT_GROUP, v, 3, idx, 1, DURER_DEFAULT_MATERIAL, NULL),
                                 DURER_OK);
                assert_int_equal(durer_scene_commit(s), DURER_OK);
                eye.origin = tv3(sliver_coord(), sliver_coord(), sliver_coord());
                eye.direction = tv3((1 - b1 - b2) * v[0].x + b1 * v[1].x + b2 * v[2].x - eye.origin.x,
                                    (1 - b1 - b2) * v[0].y + b1 * v[1].y + b2 * v[2].y - eye.origin.y,
                                    (1 - b1 - b2) * v[0].z + b1 * v[1].z + b2 * v[2].z - eye.origin.z);
                eye.tmin = 0;
                eye.tmax = INFINITY;
                if (durer_cast(s, &eye, &h) == DURER_HIT)
                    for (j = 0; j < 40; j++) {
                        durer_ray out;
                        if (j % 2)
                            assert_int_equal(durer_spawn_ray(&h, unit_dir(), &out), DURER_OK);
                        else
                            assert_int_equal(durer_spawn_ray_to(&h, tv3(sliver_coord(), sliver_coord(), sliver_coord()),
                                                                &out),
                                             DURER_OK);
                        if (ex_orient(v[0], v[1], v[2], out.direction, 0) == 2) continue;
                        if (!exact_miss(v, &out)) continue; /* toward a point past the plane: may cross it */
                        casts++;
                        if (durer_cast(s, &out, &again) == DURER_HIT)
                            fail_msg("method %d precision %d triangle %d ray %d: re-hit at t %g", method, precision, k,
                                     j, again.t);
                    }
                durer_scene_free(s);
            }
    assert_true(casts > 2000);
}

/* -------------------------------------- the transformed sphere */

/* A sphere of radius 7e-4 scaled by 3 and moved by about 7e7 (found by a
 * small search): the origin 3e-9 outside it (where a spawn at the issue's
 * gap puts it) moving outward, which the kernel reported hitting at t =
 * 4.6e-11 before the mapped origin's error (about 1.5e-8) counted. */
static const double sphere_t[3] = {0x1.d2f4e23c61e3p+24, 0x1.36b6113b8b7d8p+25, -0x1.0987a9df5d99cp+26};
static const double sphere_r = 0x1.7006263333333p-11;
static const durer_vec3 sphere_o = {0x1.d2f4e23cc6f08p+24, 0x1.36b6113b824bbp+25, -0x1.0987a9df74a52p+26};
static const durer_vec3 sphere_w = {-0x1.3842044484434p-5, 0x1.4a9965ac4b992p-1, -0x1.867878df3a29cp-1};

static durer_scene *moved_sphere_scene(double scale, const double t[3], double r)
{
    double m[16] = {0};
    uint32_t g;
    durer_scene *s = durer_scene_create();
    m[0] = m[5] = m[10] = scale;
    m[3] = t[0], m[7] = t[1], m[11] = t[2], m[15] = 1;
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, g, tv3(0, 0, 0), r, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

/* Exactly: f = o - T, g = f.f - (3r)^2 > 0 (outside) and f.w >= 0 (leaving):
 * |f + t w|^2 - (3r)^2 = g + 2t f.w + t^2 w.w > 0 for every t > 0. */
static int exact_outward_miss(const double t[3], int scale, double r, durer_vec3 o, durer_vec3 w)
{
    const double oo[3] = {o.x, o.y, o.z}, ww[3] = {w.x, w.y, w.z};
    ex_int f[3], wx[3], ex_r, k, g, b;
    int i;
    memset(&k, 0, sizeof k);
    k.w[0] = (uint32_t)scale;
    assert_true(ex_from_double(r, &ex_r));
    ex_r = ex_mul(k, ex_r);
    for (i = 0; i < 3; i++) {
        ex_int a, c;
        assert_true(ex_from_double(oo[i], &a));
        assert_true(ex_from_double(t[i], &c));
        assert_true(ex_from_double(ww[i], &wx[i]));
        f[i] = ex_sub(a, c);
    }
    g = ex_sub(ex_add(ex_add(ex_mul(f[0], f[0]), ex_mul(f[1], f[1])), ex_mul(f[2], f[2])), ex_mul(ex_r, ex_r));
    b = ex_add(ex_add(ex_mul(f[0], wx[0]), ex_mul(f[1], wx[1])), ex_mul(f[2], wx[2]));
    return ex_sign(g) > 0 && ex_sign(b) >= 0;
}

static void test_moved_sphere_not_hit_again(void **state)
{
    durer_scene *s = moved_sphere_scene(3, sphere_t, sphere_r);
    durer_ray r = tray(sphere_o, sphere_w);
    durer_hit h;
    (void)state;
    assert_true(exact_outward_miss(sphere_t, 3, sphere_r, sphere_o, sphere_w));
    assert_int_equal(durer_cast(s, &r, &h), DURER_MISS);
    assert_int_equal(durer_occluded(s, &r), DURER_MISS);
    durer_scene_free(s);
}

/* Random moved spheres: rays spawned outward from a hit never hit again
 * (exactly a miss), and inward ones reach the far side. */
static void test_random_moved_spheres(void **state)
{
    int k, j, outward = 0;
    (void)state;
    for (k = 0; k < 60; k++) {
        double t[3] = {9e7 * (2 * urand() - 1), 9e7 * (2 * urand() - 1), 9e7 * (2 * urand() - 1)};
        double r = 1e-3 * (0.5 + urand());
        durer_scene *s = moved_sphere_scene(3, t, r);
        durer_vec3 a = unit_dir();
        durer_ray eye = tray(tv3(t[0] - a.x, t[1] - a.y, t[2] - a.z), a);
        durer_hit h, again;
        if (durer_cast(s, &eye, &h) != DURER_HIT) {
            durer_scene_free(s);
            continue;
        }
        for (j = 0; j < 40; j++) {
            durer_vec3 w = unit_dir();
            durer_ray out;
            int in = w.x * h.normal.x + w.y * h.normal.y + w.z * h.normal.z < 0;
            assert_int_equal(durer_spawn_ray(&h, w, &out), DURER_OK);
            if (in) {
                assert_int_equal(durer_cast(s, &out, &again), DURER_HIT); /* no leak */
                assert_true(again.t * sqrt(w.x * w.x + w.y * w.y + w.z * w.z) > 1e-6 * r);
            } else if (exact_outward_miss(t, 3, r, out.origin, w)) {
                outward++;
                assert_int_equal(durer_cast(s, &out, &again), DURER_MISS);
            }
        }
        durer_scene_free(s);
    }
    assert_true(outward > 500);
}

/* -------------------------------- point_error holds the exact surface */

/* Whether a box lo..hi (the hit's point +- point_error, corners rounded
 * outward) meets the sphere |x - c| = r: its nearest point to c is within
 * r and its farthest beyond, in long double. */
static int box_meets_sphere(durer_vec3 p, durer_vec3 e, const double c[3], long double r)
{
    const double pp[3] = {p.x, p.y, p.z}, ee[3] = {e.x, e.y, e.z};
    long double near2 = 0, far2 = 0;
    int k;
    for (k = 0; k < 3; k++) {
        long double lo = (long double)pp[k] - ee[k] - c[k], hi = (long double)pp[k] + ee[k] - c[k];
        long double nearest = lo > 0 ? lo : (hi < 0 ? -hi : 0), farthest = fabsl(lo) > fabsl(hi) ? fabsl(lo) : fabsl(hi);
        near2 += nearest * nearest;
        far2 += farthest * farthest;
    }
    return near2 <= r * r * (1 + 8 * LDBL_EPSILON) && far2 >= r * r * (1 - 8 * LDBL_EPSILON);
}

static void test_point_error_sphere(void **state)
{
    const double c[3] = {0.25, -3.5, 1e6};
    const double zero[3] = {0, 0, 0};
    int k, precision;
    (void)state;
    if (LDBL_MANT_DIG < 64) skip(); /* the check needs more than double */
    for (precision = 0; precision < DURER_PRECISION_COUNT; precision++) {
        durer_scene *s = durer_scene_create();
        assert_int_equal(durer_scene_set_option(s, DURER_OPTION_PRECISION, precision), DURER_OK);
        assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(c[0], c[1], c[2]), 0.75,
                                                DURER_DEFAULT_MATERIAL, NULL),
                         DURER_OK);
        assert_int_equal(durer_scene_commit(s), DURER_OK);
        for (k = 0; k < 2000; k++) {
            durer_vec3 a = unit_dir(), aim = unit_dir();
            durer_ray r = tray(tv3(c[0] + 5 * a.x, c[1] + 5 * a.y, c[2] + 5 * a.z),
                               tv3(-5 * a.x + 0.7 * aim.x, -5 * a.y + 0.7 * aim.y, -5 * a.z + 0.7 * aim.z));
            durer_hit h;
            if (durer_cast(s, &r, &h) != DURER_HIT) continue;
            if (!box_meets_sphere(h.point, h.point_error, c, 0.75))
                fail_msg("precision %d ray %d: the sphere is not within point_error of (%a, %a, %a)", precision, k,
                         h.point.x, h.point.y, h.point.z);
        }
        durer_scene_free(s);
    }
    /* and through an instance: a sphere of radius 1e-3 scaled by 3 and moved 9e7 */
    {
        const double t[3] = {9e7, -4e7, 3e7};
        durer_scene *s = moved_sphere_scene(3, t, 1e-3);
        for (k = 0; k < 2000; k++) {
            durer_vec3 a = unit_dir(), aim = unit_dir();
            durer_ray r = tray(tv3(t[0] + a.x, t[1] + a.y, t[2] + a.z),
                               tv3(-a.x + 2e-3 * aim.x, -a.y + 2e-3 * aim.y, -a.z + 2e-3 * aim.z));
            durer_hit h;
            if (durer_cast(s, &r, &h) != DURER_HIT) continue;
            assert_true(box_meets_sphere(h.point, h.point_error, t, 3e-3L));
        }
        durer_scene_free(s);
        (void)zero;
    }
}

/* Planes, boxes and triangles: the exact surface crosses the error box.
 * A plane z = c or a box face is crossed when c lies in [z - e, z + e]; a
 * triangle's plane when the box's corners (rounded outward) are not all
 * strictly on one side, exactly. */
static void test_point_error_flat(void **state)
{
    const durer_vec3 tri[3] = {{1e6 + 0.5, -3, 2}, {1e6 - 7.25, 11, -0.125}, {1e6 + 3, 4.5, 9}};
    durer_scene *s = durer_scene_create();
    uint32_t plane, box, triangle;
    int k;
    (void)state;
    assert_int_equal(durer_scene_add_plane(s, DURER_ROOT_GROUP, tv3(0, 0, 1), -0.3, DURER_DEFAULT_MATERIAL, &plane),
                     DURER_OK);
    assert_int_equal(durer_scene_add_box(s, DURER_ROOT_GROUP, tv3(-2e5, 5, 1), tv3(-1e5, 6.5, 3),
                                         DURER_DEFAULT_MATERIAL, &box),
                     DURER_OK);
    assert_int_equal(
        durer_scene_add_triangle(s, DURER_ROOT_GROUP, tri[0], tri[1], tri[2], DURER_DEFAULT_MATERIAL, &triangle),
        DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    for (k = 0; k < 3000; k++) {
        durer_vec3 a = unit_dir(), target;
        int which = k % 3;
        durer_ray r;
        durer_hit h;
        if (which == 0) target = tv3(50 * a.x, 50 * a.y, -0.3);
        else if (which == 1) target = tv3(-1.5e5 + 5e4 * a.x, 5.75 + 0.75 * a.y, 2 + a.z);
        else target = tv3(1e6 + a.x, 4 + 3 * a.y, 3 + a.z);
        r = tray(tv3(target.x + 40 * a.z, target.y - 70 * a.x, target.z + 90), tv3(0, 0, 0));
        r.direction = tv3(target.x - r.origin.x, target.y - r.origin.y, target.z - r.origin.z);
        if (durer_cast(s, &r, &h) != DURER_HIT) continue;
        if (h.object_id == plane) {
            assert_true(h.point.z - h.point_error.z <= -0.3 && -0.3 <= h.point.z + h.point_error.z);
        } else if (h.object_id == box) {
            double face = h.normal.z > 0.5 ? 3 : (h.normal.z < -0.5 ? 1 : (h.normal.y > 0.5 ? 6.5 : 5));
            double lo = fabs(h.normal.z) > 0.5 ? h.point.z - h.point_error.z : h.point.y - h.point_error.y;
            double hi = fabs(h.normal.z) > 0.5 ? h.point.z + h.point_error.z : h.point.y + h.point_error.y;
            if (fabs(h.normal.x) > 0.5) {
                face = h.normal.x > 0 ? -1e5 : -2e5;
                lo = h.point.x - h.point_error.x, hi = h.point.x + h.point_error.x;
            }
            assert_true(lo <= face && face <= hi);
        } else {
            int pos = 0, neg = 0, c;
            for (c = 0; c < 8; c++) {
                durer_vec3 q = tv3(nextafter(h.point.x + (c & 1 ? 1 : -1) * h.point_error.x, (c & 1 ? 1 : -1) * INFINITY),
                                   nextafter(h.point.y + (c & 2 ? 1 : -1) * h.point_error.y, (c & 2 ? 1 : -1) * INFINITY),
                                   nextafter(h.point.z + (c & 4 ? 1 : -1) * h.point_error.z, (c & 4 ? 1 : -1) * INFINITY));
                int side = ex_orient(tri[0], tri[1], tri[2], q, 1);
                assert_true(side != 2);
                pos |= side >= 0;
                neg |= side <= 0;
            }
            assert_true(pos && neg);
        }
    }
    durer_scene_free(s);
}

/* ----------------------------------------- closed solids do not leak */

/* Rays spawned inward from a closed mesh (a box of 12 triangles far from
 * the origin) and from boxes hit the far side; outward ones miss. */
static void test_closed_mesh_no_leak(void **state)
{
    const durer_vec3 v[8] = {{1e5, 2, 3},        {1e5 + 1, 2, 3},        {1e5, 2.5, 3},        {1e5 + 1, 2.5, 3},
                             {1e5, 2, 3.25}, {1e5 + 1, 2, 3.25}, {1e5, 2.5, 3.25}, {1e5 + 1, 2.5, 3.25}};
    const uint32_t idx[36] = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                              2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
    int k, j, solid;
    (void)state;
    for (solid = 0; solid < 2; solid++) {
        durer_scene *s = durer_scene_create();
        if (solid == 0)
            assert_int_equal(durer_scene_add_mesh(s, DURER_ROOT_GROUP, v, 8, idx, 12, DURER_DEFAULT_MATERIAL, NULL),
                             DURER_OK);
        else
            assert_int_equal(durer_scene_add_box(s, DURER_ROOT_GROUP, v[0], v[7], DURER_DEFAULT_MATERIAL, NULL),
                             DURER_OK);
        assert_int_equal(durer_scene_commit(s), DURER_OK);
        for (k = 0; k < 300; k++) {
            durer_vec3 a = unit_dir(), c = tv3(1e5 + 0.5 + 0.4 * urand() - 0.2, 2.25, 3.125);
            durer_ray eye = tray(tv3(c.x + 3 * a.x, c.y + 3 * a.y, c.z + 3 * a.z), tv3(-3 * a.x, -3 * a.y, -3 * a.z));
            durer_hit h, again;
            if (durer_cast(s, &eye, &h) != DURER_HIT) continue;
            for (j = 0; j < 20; j++) {
                durer_vec3 w = unit_dir();
                durer_ray out;
                int in = w.x * h.normal.x + w.y * h.normal.y + w.z * h.normal.z < 0;
                assert_int_equal(durer_spawn_ray(&h, w, &out), DURER_OK);
                if (in) assert_int_equal(durer_cast(s, &out, &again), DURER_HIT);
                else assert_int_equal(durer_cast(s, &out, &again), DURER_MISS); /* convex: never again */
            }
        }
        durer_scene_free(s);
    }
}

/* Two rays the accuracy lab (F14, F15) found escaping, with the far side's
 * exact t from its oracle (CGAL, and exact rationals by hand): each origin
 * is exactly inside, and each structure must find the far side.  A sphere
 * 4e7 from the world origin, the ray along the inside of its surface: f =
 * o - c was bounded by |o| + |c| instead of |o - c|.  A box under a map of
 * scale 1e11 / 3e3 / 1e5 moved 4e19: the mapped origin's residual was
 * bounded by the rounding of M o' (1.6e4), which mapped back exceeds the
 * box. */
static void test_lab_leaks(void **state)
{
    const double m[16] = {-0x1.c9857e02dd4b7p+33, -0x1.80d87283d6696p+9,  -0x1.9793dce54a69p+16, -0x1.a3a9d092f2f24p+62,
                          0x1.58a6fa988203p+36,  0x1.64365b3fbb14ep+11,  -0x1.82fec52609e6bp+14, 0x1.e4ca543145db9p+65,
                          0x1.044622d944d61p+37, -0x1.ecd56030e94a8p+10, 0x1.3473bb8d86b4p+12,  -0x1.c02c1c3547a94p+65,
                          0,                     0,                      0,                      1};
    const durer_vec3 lo = {-0x1.b068b9144fe1ep+3, -0x1.9bdcfcf64429p+3, -0x1.7fb3f18f5ea9ep+4};
    const durer_ray into_sphere = {{-0x1.e190539d15e71p+23, -0x1.f798cbca3fdb9p+20, 0x1.27066d1c9e0ddp+25},
                                   {-0x1.47ep-18, 0x1.6ab9p-16, 0x1.01p-18}, 0, INFINITY};
    const durer_ray into_box = {{-0x1.a3a9d13a2fdb7p+62, 0x1.e4ca54af40d4fp+65, -0x1.c02c1b77012b6p+65},
                                {0x1.86b9b8ed5af4ap-2, -0x1.06bfe60001843p-1, -0x1.899fce83d7c16p-1}, 0, INFINITY};
    int a, box;
    (void)state;
    for (box = 0; box < 2; box++)
        for (a = 0; a < DURER_ACCEL_COUNT; a++) {
            durer_scene *s = durer_scene_create();
            durer_hit h;
            uint32_t g = DURER_ROOT_GROUP;
            assert_int_equal(durer_scene_set_option(s, DURER_OPTION_ACCEL, a), DURER_OK);
            if (box) {
                assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
                assert_int_equal(durer_scene_add_box(s, g, lo, tv3(-lo.x, -lo.y, -lo.z), DURER_DEFAULT_MATERIAL, NULL),
                                 DURER_OK);
                assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_OK);
            } else {
                assert_int_equal(durer_scene_add_sphere(s, g, tv3(-0x1.e19053a14f266p+23, -0x1.f798cbc823ec9p+20, 0x1.27066d1ae47e5p+25),
                                                        0x1.0300af35396bcp-6, DURER_DEFAULT_MATERIAL, NULL),
                                 DURER_OK);
            }
            assert_int_equal(durer_scene_commit(s), DURER_OK);
            assert_int_equal(durer_cast(s, box ? &into_box : &into_sphere, &h), DURER_HIT);
            assert_int_equal(durer_occluded(s, box ? &into_box : &into_sphere), DURER_HIT);
            /* the sphere's t to the digits of its chord; the box's mapped
             * origin is 2.1 units off in y (the rounding of M^-1 o), so its
             * t only to within the error that moves */
            if (box) assert_true(h.t > 0.5 * 0x1.66687cdbd7683p+18 && h.t < 2 * 0x1.66687cdbd7683p+18);
            else assert_true(fabs(h.t - 0x1.9b712b311fbe5p-1) < 1e-9);
            durer_scene_free(s);
        }
}

/* The full F15's re-hits: durer_spawn_ray_to toward a target within an ulp
 * outside the shape, under a map that moves it far from the world origin.
 * The exact segments miss; M^-1 o cancels (1e13-fold for the box) and the
 * mapped origin, off by 0.5% of the box, found the box at t = 0.996 and the
 * plane at t = 0.96, until o' was refined by the lossless residual (cast.c,
 * refined_origin).  A box 300 ulps thick at 1.4e8 under a scale of about
 * 1e-2, and a plane z = -2e-5 at 1e13 under scales of 1e-2 to 1e4. */
static void test_lab_rehit(void **state)
{
    const double box_m[16] = {
        0x1.ba6fc4b9133edp-6,  0x1.de217fef8f094p-11, -0x1.767a0c948b761p-2, 0x1.0d0fce04cde4p+27,
        -0x1.27cae4cb15422p-9, 0x1.7d31f57c8bcb9p-7,  -0x1.c187174b2929fp-2, 0x1.14ca2023ebc58p+26,
        0x1.ab2bca2bfb5d8p-10, 0x1.0591699ca6a99p-10, 0x1.5cf3352e47c63p+2,  -0x1.154fb19844f1bp+27,
        0,                     0,                     0,                     1};
    const double plane_m[16] = {
        -0x1.a15fa579ffc56p-6, -0x1.d8b335f127eafp+10, -0x1.065384ea55dfcp+13, 0x1.149bbe4797112p+41,
        -0x1.49042f0a0f389p-8, 0x1.30b3f244f3d4dp+13,  0x1.42ce45283a1cap+15,  -0x1.700b5936e82p+43,
        0x1.cb5fb15e89411p-14, 0x1.bf7d40da3da6cp+12,  -0x1.c8ed3d5c42b2bp+15, -0x1.136ff8aeb8be3p+42,
        0,                     0,                      0,                      1};
    const durer_vec3 hi = {0x1.a3645bd1d5013p-13, 0x1.8e3dff97715a7p-12, 0x1.d4cc57a37692p-13};
    const durer_ray to_box = {{0x1.0d0fce04cdfadp+27, 0x1.14ca2023ec178p+26, -0x1.154fb19846ed1p+27},
                              {-0x1.8p-23, -0x1.06p-19, -0x1.68p-20}, 0, 0x1.ffffffffffff8p-1};
    const durer_ray to_plane = {{0x1.149bbe47974b6p+41, -0x1.700b5936e869ep+43, -0x1.136ff8aeb8be1p+42},
                                {-0x1.3p-5, 0x1.4p-6, 0x1.08p-5}, 0, 0x1.ffffffffffff8p-1};
    int a, plane;
    (void)state;
    for (plane = 0; plane < 2; plane++)
        for (a = 0; a < DURER_ACCEL_COUNT; a++) {
            durer_scene *s = durer_scene_create();
            durer_hit h;
            uint32_t g;
            assert_int_equal(durer_scene_set_option(s, DURER_OPTION_ACCEL, a), DURER_OK);
            assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
            if (plane)
                assert_int_equal(durer_scene_add_plane(s, g, tv3(0, 0, 1), -0x1.433cfac6e2025p-16, DURER_DEFAULT_MATERIAL,
                                                       NULL),
                                 DURER_OK);
            else
                assert_int_equal(
                    durer_scene_add_box(s, g, tv3(-hi.x, -hi.y, -hi.z), hi, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
            assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, plane ? plane_m : box_m, NULL), DURER_OK);
            assert_int_equal(durer_scene_commit(s), DURER_OK);
            assert_int_equal(durer_cast(s, plane ? &to_plane : &to_box, &h), DURER_MISS);
            assert_int_equal(durer_occluded(s, plane ? &to_plane : &to_box), DURER_MISS);
            durer_scene_free(s);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_statuses),
        cmocka_unit_test(test_sliver_not_hit_again),
        cmocka_unit_test(test_random_slivers),
        cmocka_unit_test(test_moved_sphere_not_hit_again),
        cmocka_unit_test(test_random_moved_spheres),
        cmocka_unit_test(test_point_error_sphere),
        cmocka_unit_test(test_point_error_flat),
        cmocka_unit_test(test_closed_mesh_no_leak),
        cmocka_unit_test(test_lab_leaks),
        cmocka_unit_test(test_lab_rehit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
