/* Axis-aligned boxes by slabs: the normal of the slab entered, or of the one
 * left when the origin is inside; the box is closed. */
#include "shape_cases.h"

#include "internals.h"

static const int methods[] = {DURER_BOX_ROBUST, DURER_BOX_LECTURE};
static const char *const method_names[] = {"robust", "lecture"};
#define METHODS (sizeof methods / sizeof methods[0])

/* Box (-1, -2, -3)..(1, 2, 3).  Rays every method must get right. */
static const ray_case cases[] = {
    {"+x face", {-5, 0.5, 0.5}, {1, 0, 0}, 0, INFINITY, HIT, 4, {-1, 0, 0}, {-1, 0.5, 0.5}, FRONT},
    {"-x travel", {5, 0.5, 0.5}, {-1, 0, 0}, 0, INFINITY, HIT, 4, {1, 0, 0}, {1, 0.5, 0.5}, FRONT},
    {"+y travel", {0.5, -6, 0.5}, {0, 1, 0}, 0, INFINITY, HIT, 4, {0, -1, 0}, {0.5, -2, 0.5}, FRONT},
    {"-y travel", {0.5, 6, 0.5}, {0, -1, 0}, 0, INFINITY, HIT, 4, {0, 1, 0}, {0.5, 2, 0.5}, FRONT},
    {"+z travel", {0.5, 0.5, -7}, {0, 0, 1}, 0, INFINITY, HIT, 4, {0, 0, -1}, {0.5, 0.5, -3}, FRONT},
    {"-z travel", {0.5, 0.5, 7}, {0, 0, -1}, 0, INFINITY, HIT, 4, {0, 0, 1}, {0.5, 0.5, 3}, FRONT},
    /* x enters at t = 2 while y is inside for t in [-6, 10] */
    {"oblique, x slab entered", {-3, -0.5, 0}, {1, 0.25, 0}, 0, INFINITY, HIT, 2, {-1, 0, 0}, {-1, 0, 0}, FRONT},
    /* x is inside for t in [-4, 4], y enters at 2 */
    {"oblique, y slab entered", {0, -4, 0}, {0.25, 1, 0}, 0, INFINITY, HIT, 2, {0, -1, 0}, {0.5, -2, 0}, FRONT},
    {"inside", {0, 0, 0}, {0, 1, 0}, 0, INFINITY, HIT, 2, {0, 1, 0}, {0, 2, 0}, BACK},
    {"inside, diagonal leaves by x first", {0, 0, 0}, {1, 1, 1}, 0, INFINITY, HIT, 1, {1, 0, 0}, {1, 1, 1}, BACK},
    {"inside, |d| = 2", {0, 0, 0}, {0, 0, -2}, 0, INFINITY, HIT, 1.5, {0, 0, -1}, {0, 0, -3}, BACK},
    /* enters y at t = 1 exactly where it leaves x: the closed box's edge */
    {"touching the edge x = 1, y = 2", {0, 3, 0}, {1, -1, 0}, 0, INFINITY, HIT, 1, {0, 1, 0}, {1, 2, 0}, FRONT},
    {"passing the edge", {0, 3.01, 0}, {1, -1, 0}, 0, INFINITY, MISS},
    {"miss", {-5, 5, 0}, {1, 0, 0}, 0, INFINITY, MISS},
    {"behind the origin", {5, 0, 0}, {1, 0, 0}, 0, INFINITY, MISS},
    {"behind, tmin = -inf", {5, 0, 0}, {1, 0, 0}, -INFINITY, INFINITY, HIT, -6, {-1, 0, 0}, {-1, 0, 0}, FRONT},
    {"tmax before", {-5, 0, 0}, {1, 0, 0}, 0, 3.99, MISS},
    {"tmax at the entry (inclusive)", {-5, 0, 0}, {1, 0, 0}, 0, 4, HIT, 4, {-1, 0, 0}, {-1, 0, 0}, FRONT},
    {"tmin at the entry (exclusive)", {-5, 0, 0}, {1, 0, 0}, 4, INFINITY, HIT, 6, {1, 0, 0}, {1, 0, 0}, BACK},
    {"tmin at the exit", {-5, 0, 0}, {1, 0, 0}, 6, INFINITY, MISS},
    {"origin on a face, going in", {-1, 0, 0}, {1, 0, 0}, 0, INFINITY, HIT, 2, {1, 0, 0}, {1, 0, 0}, BACK},
    {"|d| = 2", {-5, 0, 0}, {2, 0, 0}, 0, INFINITY, HIT, 2, {-1, 0, 0}, {-1, 0, 0}, FRONT},
    {"|d| = 1/2", {-5, 0, 0}, {0.5, 0, 0}, 0, INFINITY, HIT, 8, {-1, 0, 0}, {-1, 0, 0}, FRONT},
    {"outside a slab, zero component", {-5, 2.0000001, 0}, {1, 0, 0}, 0, INFINITY, MISS},
};

/* IEEE corner cases the robust method gets right under the closed-box rule. */
static const ray_case robust_cases[] = {
    {"on the plane y = max, dy = +0", {-5, 2, 0}, {1, 0, 0}, 0, INFINITY, HIT, 4, {-1, 0, 0}, {-1, 2, 0}, FRONT},
    {"on the plane y = max, dy = -0", {-5, 2, 0}, {1, -0.0, 0}, 0, INFINITY, HIT, 4, {-1, 0, 0}, {-1, 2, 0}, FRONT},
    {"on the plane y = min, dy = -0", {-5, -2, 0}, {1, -0.0, 0}, 0, INFINITY, HIT, 4, {-1, 0, 0}, {-1, -2, 0}, FRONT},
    {"along the edge y = 2, z = 3", {-5, 2, 3}, {1, -0.0, -0.0}, 0, INFINITY, HIT, 4, {-1, 0, 0}, {-1, 2, 3}, FRONT},
    {"running inside the face z = -3", {0, -5, -3}, {0, 1, 0}, 0, INFINITY, HIT, 3, {0, -1, 0}, {0, -2, -3}, FRONT},
    {"subnormal component", {-5, 0, 0}, {1, 1e-310, 0}, 0, INFINITY, HIT, 4, {-1, 0, 0}, {-1, 0, 0}, FRONT},
    /* y = 2 + t 1e-310 > 2 for every t > 0 */
    {"subnormal component leaving y = max", {-5, 2, 0}, {1, 1e-310, 0}, 0, INFINITY, MISS},
    {"subnormal component into y = max",
     {-5, 2, 0},
     {1, -1e-310, 0},
     0,
     INFINITY,
     HIT,
     4,
     {-1, 0, 0},
     {-1, 2, 0},
     FRONT},
    {"huge direction", {-5, 0, 0}, {1e308, 0, 0}, 0, INFINITY, HIT, 4e-308, {-1, 0, 0}, {-1, 0, 0}, FRONT},
    /* at x = -1, y = 3.5 */
    {"huge direction, miss", {-5, -0.5, 0}, {1e308, 1e308, 0}, 0, INFINITY, MISS},
};

static uint32_t add_box(durer_scene *s)
{
    uint32_t id;
    assert_int_equal(
        durer_scene_add_box(s, DURER_ROOT_GROUP, tv3(-1, -2, -3), tv3(1, 2, 3), DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    return id;
}

static void test_cases_every_method(void **state)
{
    (void)state;
    check_cases_each(DURER_OPTION_BOX_METHOD, methods, method_names, METHODS, add_box, cases,
                     sizeof cases / sizeof cases[0]);
}

static void test_robust_ieee_cases(void **state)
{
    uint32_t id;
    durer_scene *s = object_scene(DURER_OPTION_BOX_METHOD, DURER_BOX_ROBUST, add_box, &id);
    (void)state;
    check_cases(s, robust_cases, sizeof robust_cases / sizeof robust_cases[0], id, "robust");
    durer_scene_free(s);
}

/* The lecture's code as written divides 0/0 on a slab plane: with dy = -0 the
 * NaN and -inf it makes reject a ray the closed box contains.  This is the
 * baseline the robust method exists for, so it must stay visible. */
static void test_lecture_flaw_on_slab_plane(void **state)
{
    static const ray_case flaw = {"lecture, y = max, dy = -0", {-5, 2, 0}, {1, -0.0, 0}, 0, INFINITY, MISS};
    uint32_t id;
    durer_scene *s = object_scene(DURER_OPTION_BOX_METHOD, DURER_BOX_LECTURE, add_box, &id);
    (void)state;
    check_case(s, &flaw, id, "lecture");
    durer_scene_free(s);
}

/* The culling range (accel/slab.h): the box met as if larger by
 * DR_SLAB_SLACK (|origin| + |coordinates|) = 2^-30 (5 + 3) here. */
static void test_box_range(void **state)
{
    const double slack = 0x1p-30 * 8;
    durer_box b, empty = dr_box_empty(), all = dr_box_infinite();
    dr_ray r;
    double t0, t1;
    (void)state;
    b.min = tv3(-1, -2, -3);
    b.max = tv3(1, 2, 3);
    dr_ray_setup(&r, tv3(-5, 0, 0), tv3(1, 0, 0));
    assert_true(dr_box_range(&r, &b, 3, 0, INFINITY, &t0, &t1));
    assert_true(t0 < 4 && t0 >= 4 - 1.01 * slack); /* both ends conservative */
    assert_true(t1 > 6 && t1 <= 6 + 1.01 * slack);
    assert_true(dr_box_range(&r, &b, 3, 0, 5, &t0, &t1));
    assert_true(t0 < 4 && t1 == 5);
    assert_true(dr_box_range(&r, &b, 3, 4.5, 5, &t0, &t1));
    assert_true(t0 == 4.5 && t1 == 5);
    assert_false(dr_box_range(&r, &b, 3, 7, INFINITY, &t0, &t1));
    assert_true(dr_box_range(&r, &b, 3, 6, INFINITY, &t0, &t1)); /* closed: the exit itself */
    assert_false(dr_box_range(&r, &b, 3, 6 + 2 * slack, INFINITY, &t0, &t1));
    assert_false(dr_box_range(&r, &b, 3, 0, 4 - 2 * slack, &t0, &t1));
    assert_false(dr_box_range(&r, &empty, 0, -INFINITY, INFINITY, &t0, &t1));
    assert_true(dr_box_range(&r, &all, 0, -3, 8, &t0, &t1));
    assert_true(t0 == -3 && t1 == 8);
    dr_ray_setup(&r, tv3(5, 0, 0), tv3(1, 0, 0));
    assert_false(dr_box_range(&r, &b, 3, 0, INFINITY, &t0, &t1));
    /* on the plane y = 2 of a zero component: inside the closed slab */
    dr_ray_setup(&r, tv3(-5, 2, 0), tv3(1, -0.0, 0));
    assert_true(dr_box_range(&r, &b, 3, 0, INFINITY, &t0, &t1));
    assert_true(t0 < 4 && t0 >= 4 - 1.01 * slack);
    dr_ray_setup(&r, tv3(-5, 2.5, 0), tv3(1, 0, 0));
    assert_false(dr_box_range(&r, &b, 3, -INFINITY, INFINITY, &t0, &t1));
}

/* The one-box test (dr_box_range, set up axis by axis as it goes) against
 * the loops' set-up once and range (dr_slab_ray_setup, dr_slab_range): the
 * same answer and the same range bits, on rays at the set-up's edges:
 * zero components of either sign, origins on the box's planes, 1/d
 * subnormal (|d| past 2^1022) or infinite (|d| below 2^-1024), every sign,
 * tmin below 0, and boxes at 0 and far from it (and a few empty); and the
 * mesh BVH's form in AVX2 lanes (slab_avx2.h), where the machine has it. */
static void test_one_box_range_is_the_loops(void **state)
{
    static const double comps[] = {0.0, -0.0, 1, -1, 0.375, -3, 0x1p-1070, -0x1p-1070, 0x1.8p1022, -0x1.8p1022,
                                   0x1p60, -0x1p60};
    static const double spots[] = {-5, -1, 0, 1, 2, 7.5, -0x1p-1060};
    static const double scales[] = {1, 0x1p-40, 0x1p60, 0x1p-1060}; /* the last: subnormal slab products */
    const int nc = sizeof comps / sizeof comps[0], ns = sizeof spots / sizeof spots[0];
    uint64_t state_rng = 99;
    int k, met = 0, missed = 0, avx2 = dr_bvh_avx2();
    (void)state;
    (void)avx2;
    for (k = 0; k < 200000; k++) {
        durer_box b;
        dr_ray r;
        dr_slab_ray sr;
        durer_vec3 o, d;
        double t0 = 0, t1 = 0, u0 = 0, u1 = 0, tmin, tmax, sc = scales[k % 4], mag;
        int one, loop;
        state_rng = state_rng * 6364136223846793005ull + 1442695040888963407ull;
#define PICK(n, shift) ((int)((state_rng >> (shift)) % (uint64_t)(n)))
        d = tv3(comps[PICK(nc, 10)], comps[PICK(nc, 15)], comps[PICK(nc, 20)]);
        if (d.x == 0 && d.y == 0 && d.z == 0) d.z = 1;
        o = tv3(sc * spots[PICK(ns, 25)], sc * spots[PICK(ns, 30)], sc * spots[PICK(ns, 35)]);
        b.min = tv3(-sc, 0, -2 * sc);
        b.max = tv3(sc, 2 * sc, 0);
        if (k % 997 == 0) b.max.y = -1; /* empty: the one-box forms refuse it, the loops' range does not */
        tmin = PICK(3, 40) == 0 ? -INFINITY : PICK(3, 42) == 0 ? -1 : PICK(2, 46) ? 0 : 0x1p-1071;
        tmax = PICK(2, 44) ? INFINITY : 3;
        mag = dr_box_magnitude(&b);
        dr_ray_setup(&r, o, d);
        dr_slab_ray_setup(&sr, &r, mag);
        one = dr_box_range(&r, &b, mag, tmin, tmax, &t0, &t1);
        loop = dr_slab_range(&sr, &b, tmin, tmax, &u0, &u1);
#ifdef DR_BVH_AVX2
        if (avx2 && dr_box_meets_avx2(&r, &b, mag, tmin, tmax) != one) { /* the mesh BVH's lanes: the same answer */
            print_error("o (%a, %a, %a) d (%a, %a, %a) tmin %g tmax %g: one box %d, its lanes not\n", o.x, o.y, o.z,
                        d.x, d.y, d.z, tmin, tmax, one);
            fail();
        }
#endif
        if (b.max.y < b.min.y) {
            assert_false(one);
            continue;
        }
        if (one != loop || (one && (memcmp(&t0, &u0, sizeof t0) || memcmp(&t1, &u1, sizeof t1)))) {
            print_error("o (%a, %a, %a) d (%a, %a, %a) tmin %g tmax %g: one box %d [%a, %a], loop %d [%a, %a]\n", o.x,
                        o.y, o.z, d.x, d.y, d.z, tmin, tmax, one, t0, t1, loop, u0, u1);
            fail();
        }
        met += one;
        missed += !one;
#undef PICK
    }
    assert_true(met > 10000 && missed > 10000);
}

static void test_refuses_bad_boxes(void **state)
{
    durer_scene *s = durer_scene_create();
    (void)state;
    check_refused(s, durer_scene_add_box(s, 0, tv3(0, 0, 0), tv3(1, 0, 1), DURER_DEFAULT_MATERIAL, NULL), "min");
    check_refused(s, durer_scene_add_box(s, 0, tv3(0, 0, 2), tv3(1, 1, 1), DURER_DEFAULT_MATERIAL, NULL),
                  "must be < max");
    check_refused(s, durer_scene_add_box(s, 0, tv3(NAN, 0, 0), tv3(1, 1, 1), DURER_DEFAULT_MATERIAL, NULL), "finite");
    check_refused(s, durer_scene_add_box(s, 0, tv3(0, 0, 0), tv3(1, INFINITY, 1), DURER_DEFAULT_MATERIAL, NULL),
                  "finite");
    assert_true(strstr(durer_scene_error(s), "box") != NULL);
    durer_scene_free(s);
}

static void test_spans(void **state)
{
    size_t m;
    (void)state;
    for (m = 0; m < METHODS; m++) {
        uint32_t id;
        durer_scene *s = object_scene(DURER_OPTION_BOX_METHOD, methods[m], add_box, &id);
        check_one_span(s, id, tv3(-5, 0, 0), tv3(1, 0, 0), 4, tv3(-1, 0, 0), 6, tv3(1, 0, 0));
        check_one_span(s, id, tv3(0, 0, 0), tv3(0, 0, -1), -3, tv3(0, 0, 1), 3, tv3(0, 0, -1));
        check_no_span(s, id, tv3(-5, 5, 0), tv3(1, 0, 0));
        durer_scene_free(s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cases_every_method),         cmocka_unit_test(test_robust_ieee_cases),
        cmocka_unit_test(test_lecture_flaw_on_slab_plane), cmocka_unit_test(test_box_range),
        cmocka_unit_test(test_refuses_bad_boxes), cmocka_unit_test(test_one_box_range_is_the_loops),          cmocka_unit_test(test_spans),
    };
    return cmocka_run_group_tests_name("box", tests, NULL, NULL);
}
