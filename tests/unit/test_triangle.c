/* Triangles in all four methods: the normal (v1-v0)x(v2-v0), barycentrics
 * of v1 and v2, and no cracks along a shared edge for the watertight one. */
#include "shape_cases.h"

#include <float.h>
#include <stdint.h>

static const int methods[] = {DURER_TRIANGLE_WATERTIGHT, DURER_TRIANGLE_MOLLER_TRUMBORE, DURER_TRIANGLE_PLANE_EDGES,
                              DURER_TRIANGLE_PROJECT_2D};
static const char *const method_names[] = {"watertight", "moller-trumbore", "plane-edges", "project-2d"};
#define METHODS (sizeof methods / sizeof methods[0])

/* (0,0,0), (2,0,0), (0,2,0): the normal is (0,0,4). */
static const ray_case cases[] = {
    {"front", {0.5, 0.5, 3}, {0, 0, -1}, 0, INFINITY, HIT, 3, {0, 0, 1}, {0.5, 0.5, 0}, FRONT},
    {"back: the normal is not flipped", {0.5, 0.5, -3}, {0, 0, 1}, 0, INFINITY, HIT, 3, {0, 0, 1}, {0.5, 0.5, 0}, BACK},
    {"oblique, dominant -z", {0, 0, 2}, {0.25, 0.5, -1}, 0, INFINITY, HIT, 2, {0, 0, 1}, {0.5, 1, 0}, FRONT},
    {"oblique, dominant +x", {-2, 0.5, -0.5}, {1, 0, 0.2}, 0, INFINITY, HIT, 2.5, {0, 0, 1}, {0.5, 0.5, 0}, BACK},
    {"oblique, dominant -y", {0.5, 3, 1}, {0, -1, -0.5}, 0, INFINITY, HIT, 2, {0, 0, 1}, {0.5, 1, 0}, FRONT},
    {"beyond the hypotenuse", {1.5, 1.5, 3}, {0, 0, -1}, 0, INFINITY, MISS},
    {"beside the edge v0 v2", {-0.1, 0.5, 3}, {0, 0, -1}, 0, INFINITY, MISS},
    {"in the triangle's plane", {-1, 0.5, 0}, {1, 0, 0}, -INFINITY, INFINITY, MISS},
    {"behind the origin", {0.5, 0.5, 3}, {0, 0, 1}, 0, INFINITY, MISS},
    {"behind, tmin = -inf", {0.5, 0.5, 3}, {0, 0, 1}, -INFINITY, INFINITY, HIT, -3, {0, 0, 1}, {0.5, 0.5, 0}, BACK},
    {"tmax before", {0.5, 0.5, 3}, {0, 0, -1}, 0, 2.99, MISS},
    {"tmax at the hit (inclusive)", {0.5, 0.5, 3}, {0, 0, -1}, 0, 3, HIT, 3, {0, 0, 1}, {0.5, 0.5, 0}, FRONT},
    {"tmin at the hit (exclusive)", {0.5, 0.5, 3}, {0, 0, -1}, 3, INFINITY, MISS},
    {"|d| = 6", {0.5, 0.5, 3}, {0, 0, -6}, 0, INFINITY, HIT, 0.5, {0, 0, 1}, {0.5, 0.5, 0}, FRONT},
    {"|d| = 1/4", {0.5, 0.5, 3}, {0, 0, -0.25}, 0, INFINITY, HIT, 12, {0, 0, 1}, {0.5, 0.5, 0}, FRONT},
};

/* Barycentrics (u of v1, v) of v2 of the hits above: P = u v1 + v v2 with
 * v1 = (2,0,0), v2 = (0,2,0), so u = x/2, v = y/2. */
static const struct {
    durer_vec3 o, d;
    double u, v;
} uv_cases[] = {
    {{0.5, 0.5, 3}, {0, 0, -1}, 0.25, 0.25},    {{0, 0, 2}, {0.25, 0.5, -1}, 0.25, 0.5},
    {{-2, 0.5, -0.5}, {1, 0, 0.2}, 0.25, 0.25}, {{0.5, 3, 1}, {0, -1, -0.5}, 0.25, 0.5},
    {{1.5, 0.25, -1}, {0, 0, 1}, 0.75, 0.125},
};

static durer_scene *triangle_scene(int method, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, uint32_t *id)
{
    durer_scene *s = scene_with(DURER_OPTION_TRIANGLE_METHOD, method);
    assert_int_equal(durer_scene_add_triangle(s, DURER_ROOT_GROUP, v0, v1, v2, DURER_DEFAULT_MATERIAL, id), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

static void test_cases_every_method(void **state)
{
    size_t m, k;
    (void)state;
    for (m = 0; m < METHODS; m++) {
        uint32_t id;
        durer_scene *s = triangle_scene(methods[m], tv3(0, 0, 0), tv3(2, 0, 0), tv3(0, 2, 0), &id);
        check_cases(s, cases, sizeof cases / sizeof cases[0], id, method_names[m]);
        for (k = 0; k < sizeof uv_cases / sizeof uv_cases[0]; k++) {
            durer_ray r = tray(uv_cases[k].o, uv_cases[k].d);
            durer_hit h;
            assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
            assert_close(h.u, uv_cases[k].u, 1e-14, 1e-15);
            assert_close(h.v, uv_cases[k].v, 1e-14, 1e-15);
            assert_int_equal(h.primitive_index, 0);
        }
        durer_scene_free(s);
    }
}

/* In the plane x = 0: (0,2,0) x (0,0,2) = (4,0,0). */
static void test_other_orientation(void **state)
{
    static const ray_case c = {"x = 0 plane", {3, 0.5, 0.5}, {-1, 0.1, 0.1}, 0, INFINITY, HIT, 3,
                               {1, 0, 0},     {0, 0.8, 0.8}, FRONT};
    size_t m;
    (void)state;
    for (m = 0; m < METHODS; m++) {
        uint32_t id;
        durer_ray r = tray(c.o, c.d);
        durer_hit h;
        durer_scene *s = triangle_scene(methods[m], tv3(0, 0, 0), tv3(0, 2, 0), tv3(0, 0, 2), &id);
        check_case(s, &c, id, method_names[m]);
        assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
        assert_close(h.u, 0.4, 1e-14, 0);
        assert_close(h.v, 0.4, 1e-14, 0);
        durer_scene_free(s);
    }
}

/* A deterministic stream in [0, 1). */
static double next_unit(uint64_t *state)
{
    *state = *state * 6364136223846793005u + 1442695040888963407u;
    return (double)(*state >> 11) * (1.0 / 9007199254740992.0);
}

/* Two triangles sharing the edge (1,0,0)-(0,1,0), scaled and moved far from
 * the origin; rays from random origins aimed at points of the shared edge.
 * Watertight must hit one of them every time.  Returns the misses. */
static int shared_edge_misses(int method, double scale, double offset, int rays)
{
    durer_scene *s = scene_with(DURER_OPTION_TRIANGLE_METHOD, method);
    durer_vec3 p[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    uint64_t seed = 12345;
    int k, misses = 0;
    for (k = 0; k < 4; k++) p[k] = tv3(p[k].x * scale + offset, p[k].y * scale + offset, p[k].z * scale + offset);
    assert_int_equal(durer_scene_add_triangle(s, 0, p[0], p[1], p[2], DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_triangle(s, 0, p[1], p[3], p[2], DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    for (k = 0; k < rays; k++) {
        double a = next_unit(&seed);
        durer_vec3 target = tv3(p[1].x + a * (p[2].x - p[1].x), p[1].y + a * (p[2].y - p[1].y), p[1].z);
        durer_vec3 o = tv3(offset + scale * (4 * next_unit(&seed) - 1.5), offset + scale * (4 * next_unit(&seed) - 1.5),
                           offset + scale * (next_unit(&seed) < 0.5 ? -2 : 2) * (0.1 + next_unit(&seed)));
        durer_ray r = tray(o, tv3(target.x - o.x, target.y - o.y, target.z - o.z));
        durer_hit h;
        r.tmax = 2;
        if (durer_cast(s, &r, &h) != DURER_HIT) misses++;
    }
    durer_scene_free(s);
    return misses;
}

static void test_watertight_shared_edge(void **state)
{
    static const double scales[] = {1e-2, 1, 1e2};
    static const double offsets[] = {0, 1, 1e3, 1e6};
    size_t i, j;
    int mt = 0;
    (void)state;
    for (i = 0; i < sizeof scales / sizeof scales[0]; i++)
        for (j = 0; j < sizeof offsets / sizeof offsets[0]; j++) {
            assert_int_equal(shared_edge_misses(DURER_TRIANGLE_WATERTIGHT, scales[i], offsets[j], 2000), 0);
            mt += shared_edge_misses(DURER_TRIANGLE_MOLLER_TRUMBORE, scales[i], offsets[j], 2000);
        }
    print_message("moller-trumbore let %d of %d shared-edge rays through\n", mt, 2000 * 12);
}

/* A ray through the exact middle of the shared edge meets both triangles'
 * edge functions at exactly 0: it hits (the first one). */
static void test_exact_shared_edge(void **state)
{
    durer_scene *s = scene_with(DURER_OPTION_TRIANGLE_METHOD, DURER_TRIANGLE_WATERTIGHT);
    durer_ray r = tray(tv3(0.5, 0.5, 1), tv3(0, 0, -1));
    durer_hit h;
    (void)state;
    assert_int_equal(
        durer_scene_add_triangle(s, 0, tv3(0, 0, 0), tv3(1, 0, 0), tv3(0, 1, 0), DURER_DEFAULT_MATERIAL, NULL),
        DURER_OK);
    assert_int_equal(
        durer_scene_add_triangle(s, 0, tv3(1, 0, 0), tv3(1, 1, 0), tv3(0, 1, 0), DURER_DEFAULT_MATERIAL, NULL),
        DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_true(h.t == 1 && h.object_id == 0);
    assert_close(h.u + h.v, 1, 1e-15, 0); /* on the edge v1 v2 */
    durer_scene_free(s);
}

/* Edge functions that round to exactly 0 get their exact sign (the paper's
 * fallback to higher precision).  Seen along +z from the origin, the edge
 * B C passes 3e-17 from the ray: both products of its edge function round
 * to the same double, but in rationals the ray is outside (A, B, C) and
 * inside (-A, C, B), its neighbour across that edge. */
static void test_watertight_exact_edge_sign(void **state)
{
    const durer_vec3 b = {-0x1.68ca5e0d58b24p-2, -0x1.6587cb4d766c8p-1, 0};
    const durer_vec3 c = {0x1.0a55fa82c0ed4p-1, 0x1.07ede55845ea3p+0, 0};
    const durer_vec3 a = {0x1.6587cb4d766c8p-1, -0x1.68ca5e0d58b24p-2, 0};
    const durer_vec3 a2 = {-a.x, -a.y, 0};
    durer_ray r = tray(tv3(0, 0, -1), tv3(0, 0, 1));
    durer_hit h;
    uint32_t id;
    durer_scene *s;
    (void)state;
    s = triangle_scene(DURER_TRIANGLE_WATERTIGHT, a, b, c, &id);
    assert_int_equal(durer_cast(s, &r, &h), DURER_MISS);
    durer_scene_free(s);
    s = triangle_scene(DURER_TRIANGLE_WATERTIGHT, a2, c, b, &id);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 1, 1e-15, 0);
    durer_scene_free(s);
}

static void test_sliver_is_accepted(void **state)
{
    size_t m;
    (void)state;
    for (m = 0; m < METHODS; m++) {
        uint32_t id;
        durer_scene *s = triangle_scene(methods[m], tv3(0, 0, 0), tv3(1, 0, 0), tv3(0.5, 1e-8, 0), &id);
        durer_ray r = tray(tv3(0.5, 0.5e-8, 1), tv3(0, 0, -1));
        durer_hit h;
        assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
        assert_close(h.t, 1, 1e-15, 0);
        r.origin.y = 1.5e-8;
        assert_int_equal(durer_cast(s, &r, &h), DURER_MISS);
        durer_scene_free(s);
    }
}

/* A vertex at -3.4e305: products overflow to inf and inf - inf is NaN.
 * Every method must then miss or report finite barycentrics (Moller-
 * Trumbore reported v = NaN at t = 0: tests/regress/geometry/moller-trumbore-nan-v). */
static void test_huge_vertex_gives_no_nan(void **state)
{
    const durer_vec3 o = {-6.375, 9.875, -2}, d = {75.99609375, -6, -107.921875};
    size_t m;
    (void)state;
    for (m = 0; m < METHODS; m++) {
        /* in a mesh: a lone triangle this large is refused (its normal overflows) */
        const durer_vec3 v[3] = {{-12, -12, -12}, {-5.5, -3.421969909894065e+305, -6.875}, {-5.5, -9.5, -11.875}};
        const uint32_t idx[3] = {0, 1, 2};
        durer_scene *s = scene_with(DURER_OPTION_TRIANGLE_METHOD, methods[m]);
        durer_ray r = tray(o, d);
        durer_hit h;
        int k;
        assert_int_equal(durer_scene_add_mesh(s, DURER_ROOT_GROUP, v, 3, idx, 1, DURER_DEFAULT_MATERIAL, NULL),
                         DURER_OK);
        assert_int_equal(durer_scene_commit(s), DURER_OK);
        r.tmin = -12;
        k = durer_cast(s, &r, &h);
        assert_true(k == DURER_HIT || k == DURER_MISS);
        if (k == DURER_HIT) {
            assert_true(isfinite(h.u) && isfinite(h.v) && isfinite(h.t));
            assert_true(h.t > r.tmin);
        }
        durer_scene_free(s);
    }
}

/* Edges of 1e294 overflow their cross product (inf - inf is NaN, a NaN
 * normal came back: tests/regress/geometry/huge-triangle-normal).  The
 * normal is checked against the cross product in long double (x87: range
 * to 1e4932), for every method. */
static void test_huge_triangle_normal(void **state)
{
    /* the ray starts on v[0] */
    const durer_vec3 v[3] = {{8.875, 8.875, 8.875},
                             {-12, 2.5096985346378008e+284, -11.5},
                             {-1.1571177679089165e+294, -1.635571948756961e+212, -6.875}};
    const uint32_t idx[3] = {0, 1, 2};
    long double ax = (long double)v[1].x - v[0].x, ay = (long double)v[1].y - v[0].y, az = (long double)v[1].z - v[0].z;
    long double bx = (long double)v[2].x - v[0].x, by = (long double)v[2].y - v[0].y, bz = (long double)v[2].z - v[0].z;
    long double nx = ay * bz - az * by, ny = az * bx - ax * bz, nz = ax * by - ay * bx;
    long double len = sqrtl(nx * nx + ny * ny + nz * nz);
    size_t m;
    int hits = 0;
    (void)state;
    if (!(len > 0 && len <= LDBL_MAX)) skip(); /* long double has no more range here (armhf) */
    for (m = 0; m < METHODS; m++) {
        durer_scene *s = scene_with(DURER_OPTION_TRIANGLE_METHOD, methods[m]);
        durer_ray r = tray(tv3(8.875, 8.875, 8.875), tv3(-6.75, -12, 4.6388816430918692e-298));
        durer_hit h;
        assert_int_equal(durer_scene_add_mesh(s, DURER_ROOT_GROUP, v, 3, idx, 1, DURER_DEFAULT_MATERIAL, NULL),
                         DURER_OK);
        assert_int_equal(durer_scene_commit(s), DURER_OK);
        /* no tmin: its t (0) is within every kernel's error bound (the far
         * vertices make it ~1e283), which refuses it above any finite tmin */
        r.tmin = -INFINITY;
        if (durer_cast(s, &r, &h) == DURER_HIT) {
            hits++; /* the geometric normal, of the winding */
            assert_close(h.normal.x, (double)(nx / len), 1e-12, 1e-15);
            assert_close(h.normal.y, (double)(ny / len), 1e-12, 1e-15);
            assert_close(h.normal.z, (double)(nz / len), 1e-12, 1e-15);
        }
        durer_scene_free(s);
    }
    assert_true(hits > 0);
}

static void test_bounds(void **state)
{
    uint32_t id;
    durer_scene *s = triangle_scene(0, tv3(1, -2, 3), tv3(-4, 5, 0), tv3(2, 2, -6), &id);
    durer_object_info info;
    (void)state;
    assert_int_equal(durer_scene_get_object(s, id, &info), DURER_OK);
    assert_vec_close(info.bounds.min, -4, -2, -6, 0, 0);
    assert_vec_close(info.bounds.max, 2, 5, 3, 0, 0);
    durer_scene_free(s);
}

static void test_refuses_bad_triangles(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_vec3 o = tv3(0, 0, 0), x = tv3(1, 0, 0), y = tv3(0, 1, 0);
    (void)state;
    check_refused(s, durer_scene_add_triangle(s, 0, o, tv3(1, 1, 1), tv3(2, 2, 2), DURER_DEFAULT_MATERIAL, NULL),
                  "degenerate");
    /* collinear only up to rounding: (0.1,0.2,0.3) x (0.3,0.6,0.9) is not exactly 0 */
    check_refused(
        s, durer_scene_add_triangle(s, 0, o, tv3(0.1, 0.2, 0.3), tv3(0.3, 0.6, 0.9), DURER_DEFAULT_MATERIAL, NULL),
        "collinear");
    check_refused(s, durer_scene_add_triangle(s, 0, x, x, y, DURER_DEFAULT_MATERIAL, NULL), "zero area");
    check_refused(s, durer_scene_add_triangle(s, 0, o, tv3(NAN, 0, 0), y, DURER_DEFAULT_MATERIAL, NULL), "vertex 1");
    check_refused(s, durer_scene_add_triangle(s, 0, o, x, tv3(0, 0, INFINITY), DURER_DEFAULT_MATERIAL, NULL),
                  "not finite");
    assert_true(strstr(durer_scene_error(s), "triangle") != NULL);
    durer_scene_free(s);
}

/* Triangles are not solids: no spans. */
static void test_no_spans(void **state)
{
    (void)state;
    assert_null(dr_shape_ops_of(DURER_OBJECT_TRIANGLE)->spans);
}

/* dr_max_mag, the normal's and dr_max_abs3's maximum of two magnitudes by
 * compares: libm's fmax on every pair of magnitudes, NaN, infinity, zero
 * and subnormals included, to the bit. */
static void test_max_mag_is_fmax(void **state)
{
    static const double mags[] = {0.0, 0x1p-1074, 0x1p-1022, 0.5, 1, 3, 0x1p500, DBL_MAX, INFINITY, NAN};
    const int n = sizeof mags / sizeof mags[0];
    int i, j;
    (void)state;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double got = dr_max_mag(mags[i], mags[j]), want = fmax(mags[i], mags[j]);
            assert_memory_equal(&got, &want, sizeof got);
        }
    assert_true(dr_max_abs3(tv3(NAN, -2, 1)) == 2);
    assert_true(dr_max_abs3(tv3(-0.0, NAN, -INFINITY)) == INFINITY);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cases_every_method),
        cmocka_unit_test(test_other_orientation),
        cmocka_unit_test(test_watertight_shared_edge),
        cmocka_unit_test(test_exact_shared_edge),
        cmocka_unit_test(test_watertight_exact_edge_sign),
        cmocka_unit_test(test_sliver_is_accepted),
        cmocka_unit_test(test_bounds),
        cmocka_unit_test(test_huge_vertex_gives_no_nan),
        cmocka_unit_test(test_huge_triangle_normal),
        cmocka_unit_test(test_max_mag_is_fmax),
        cmocka_unit_test(test_refuses_bad_triangles),
        cmocka_unit_test(test_no_spans),
    };
    return cmocka_run_group_tests_name("triangle", tests, NULL, NULL);
}
