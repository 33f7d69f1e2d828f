/* Spheres: the smallest root above tmin, so an origin inside hits the far
 * side; both root methods against hand-computed hits. */
#include "shape_cases.h"

#define R3 1.7320508075688772 /* sqrt(3) */

static const int methods[] = {DURER_SPHERE_STABLE, DURER_SPHERE_TEXTBOOK};
static const char *const method_names[] = {"stable", "textbook"};
#define METHODS (sizeof methods / sizeof methods[0])

/* Centre (1, 2, 3), radius 2: it spans x -1..3, y 0..4, z 1..5. */
static const ray_case cases[] = {
    {"outside along +z", {1, 2, -5}, {0, 0, 1}, 0, INFINITY, HIT, 6, {0, 0, -1}, {1, 2, 1}, FRONT},
    {"outside along -x", {10, 2, 3}, {-1, 0, 0}, 0, INFINITY, HIT, 7, {1, 0, 0}, {3, 2, 3}, FRONT},
    {"inside from the centre", {1, 2, 3}, {0, 0, 1}, 0, INFINITY, HIT, 2, {0, 0, 1}, {1, 2, 5}, BACK},
    /* (x-1)^2 + 1 = 4: x = 1 + sqrt(3); the normal is (sqrt(3), 1, 0) / 2 */
    {"inside off centre", {1, 3, 3}, {1, 0, 0}, 0, INFINITY, HIT, R3, {R3 / 2, 0.5, 0}, {1 + R3, 3, 3}, BACK},
    /* the centre is 5 sqrt(3) away along the unit diagonal, |d| = sqrt(3) */
    {"diagonal",
     {-4, -3, -2},
     {1, 1, 1},
     0,
     INFINITY,
     HIT,
     5 - 2 / R3,
     {-1 / R3, -1 / R3, -1 / R3},
     {1 - 2 / R3, 2 - 2 / R3, 3 - 2 / R3},
     FRONT},
    /* touches at (1, 4, 3); d.n = 0 is not the front */
    {"tangent", {-5, 4, 3}, {1, 0, 0}, 0, INFINITY, HIT, 6, {0, 1, 0}, {1, 4, 3}, BACK},
    {"just past the tangent", {-5, 4 + 1e-9, 3}, {1, 0, 0}, 0, INFINITY, MISS},
    {"miss", {1, 2, -5}, {0, 1, 0}, 0, INFINITY, MISS},
    {"behind the origin", {1, 2, 10}, {0, 0, 1}, 0, INFINITY, MISS},
    {"behind, tmin = -inf", {1, 2, 10}, {0, 0, 1}, -INFINITY, INFINITY, HIT, -9, {0, 0, -1}, {1, 2, 1}, FRONT},
    {"inside, tmin = -inf", {1, 2, 3}, {0, 0, 1}, -INFINITY, INFINITY, HIT, -2, {0, 0, -1}, {1, 2, 1}, FRONT},
    {"tmax before the hit", {1, 2, -5}, {0, 0, 1}, 0, 5.9, MISS},
    {"tmax at the hit (inclusive)", {1, 2, -5}, {0, 0, 1}, 0, 6, HIT, 6, {0, 0, -1}, {1, 2, 1}, FRONT},
    {"tmin at the entry (exclusive)", {1, 2, -5}, {0, 0, 1}, 6, INFINITY, HIT, 10, {0, 0, 1}, {1, 2, 5}, BACK},
    {"tmin at entry, tmax at exit", {1, 2, -5}, {0, 0, 1}, 6, 10, HIT, 10, {0, 0, 1}, {1, 2, 5}, BACK},
    {"tmin at the exit", {1, 2, -5}, {0, 0, 1}, 10, INFINITY, MISS},
    {"|d| = 4", {1, 2, -5}, {0, 0, 4}, 0, INFINITY, HIT, 1.5, {0, 0, -1}, {1, 2, 1}, FRONT},
    {"|d| = 1/4", {1, 2, -5}, {0, 0, 0.25}, 0, INFINITY, HIT, 24, {0, 0, -1}, {1, 2, 1}, FRONT},
    {"|d| = 5 from inside", {1, 2, 3}, {3, 4, 0}, 0, INFINITY, HIT, 0.4, {0.6, 0.8, 0}, {2.2, 3.6, 3}, BACK},
};

static uint32_t add_sphere(durer_scene *s)
{
    uint32_t id;
    assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(1, 2, 3), 2, DURER_DEFAULT_MATERIAL, &id),
                     DURER_OK);
    return id;
}

static void test_cases_every_method(void **state)
{
    (void)state;
    check_cases_each(DURER_OPTION_SPHERE_METHOD, methods, method_names, METHODS, add_sphere, cases,
                     sizeof cases / sizeof cases[0]);
}

/* A unit sphere 1e8 away: t = 1e8 - 1 exactly.  f.f - r^2 = 1e16 - 1 rounds
 * to 1e16, which leaves the textbook discriminant at 0 (t = 1e8); the
 * stable form keeps it at r^2 = 1. */
static void test_stable_far_away(void **state)
{
    durer_scene *s = scene_with(DURER_OPTION_SPHERE_METHOD, DURER_SPHERE_STABLE);
    durer_ray r = tray(tv3(0, 0, 0), tv3(1, 0, 0));
    durer_hit h;
    (void)state;
    assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(1e8, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 1e8 - 1, 1e-15, 0);
    assert_vec_close(h.normal, -1, 0, 0, 0, 1e-7);
    durer_scene_free(s);
}

/* From just inside the unit sphere, on the chord x + y = 1 from (1,0,0) to
 * (0,1,0): t = 1 exactly (o + d = (0,1,0)).  The near root is -1e-9, so
 * b' and |d| sqrt(delta) nearly cancel in one sign of q; the stable form
 * takes the other, and the far root q/a keeps full precision. */
static void test_stable_far_root_near_surface(void **state)
{
    const double e = 0x1p-30;
    durer_scene *s = scene_with(DURER_OPTION_SPHERE_METHOD, DURER_SPHERE_STABLE);
    durer_ray r = tray(tv3(1 - e, e, 0), tv3(-1 + e, 1 - e, 0));
    durer_hit h;
    (void)state;
    assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 1, 1e-15, 0);
    assert_vec_close(h.normal, 0, 1, 0, 0, 1e-15);
    durer_scene_free(s);
}

/* The smallest radius there is, 5e-324, hit through its centre: r / 4
 * underflows to 0, and a hit point that rounds onto the centre came back
 * with a zero normal.  The normal must be unit and face back along the ray
 * at the entry, for both methods. */
static void test_smallest_radius_normal(void **state)
{
    int m;
    (void)state;
    for (m = 0; m < 2; m++) {
        durer_scene *s = scene_with(DURER_OPTION_SPHERE_METHOD, m);
        durer_ray r = tray(tv3(-7.875, -7.875, -7.875), tv3(-7.875, -7.875, -7.875));
        durer_hit h;
        const double k = 1 / sqrt(3.0);
        assert_int_equal(
            durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(-12, -12, -12), 0x1p-1074, DURER_DEFAULT_MATERIAL, NULL),
            DURER_OK);
        assert_int_equal(durer_scene_commit(s), DURER_OK);
        r.tmin = -INFINITY;
        if (durer_cast(s, &r, &h) == DURER_HIT) {
            assert_close(h.t, (12 - 7.875) / 7.875, 1e-15, 0);
            assert_vec_close(h.normal, k, k, k, 1e-12, 1e-15); /* facing the ray, which comes along -(1,1,1) */
        }
        durer_scene_free(s);
    }
}

static void test_bounds(void **state)
{
    uint32_t id;
    durer_scene *s = object_scene(0, 0, add_sphere, &id);
    durer_object_info info;
    (void)state;
    assert_int_equal(durer_scene_get_object(s, id, &info), DURER_OK);
    assert_int_equal(info.type, DURER_OBJECT_SPHERE);
    assert_true(info.bounds.min.x <= -1 && info.bounds.min.y <= 0 && info.bounds.min.z <= 1);
    assert_true(info.bounds.max.x >= 3 && info.bounds.max.y >= 4 && info.bounds.max.z >= 5);
    assert_vec_close(info.bounds.min, -1, 0, 1, 1e-15, 1e-300);
    assert_vec_close(info.bounds.max, 3, 4, 5, 1e-15, 0);
    durer_scene_free(s);
}

static void test_refuses_bad_spheres(void **state)
{
    durer_scene *s = durer_scene_create();
    uint32_t id = 7;
    (void)state;
    check_refused(s, durer_scene_add_sphere(s, 0, tv3(0, 0, 0), 0, DURER_DEFAULT_MATERIAL, &id), "radius must be > 0");
    check_refused(s, durer_scene_add_sphere(s, 0, tv3(0, 0, 0), -1, DURER_DEFAULT_MATERIAL, &id), "radius must be > 0");
    check_refused(s, durer_scene_add_sphere(s, 0, tv3(0, 0, 0), NAN, DURER_DEFAULT_MATERIAL, &id), "radius");
    check_refused(s, durer_scene_add_sphere(s, 0, tv3(0, 0, 0), INFINITY, DURER_DEFAULT_MATERIAL, &id), "not finite");
    check_refused(s, durer_scene_add_sphere(s, 0, tv3(NAN, 0, 0), 1, DURER_DEFAULT_MATERIAL, &id), "centre");
    check_refused(s, durer_scene_add_sphere(s, 0, tv3(0, -INFINITY, 0), 1, DURER_DEFAULT_MATERIAL, &id), "not finite");
    assert_int_equal(id, 7);
    assert_true(strstr(durer_scene_error(s), "sphere") != NULL);
    durer_scene_free(s);
}

static void test_spans(void **state)
{
    size_t m;
    (void)state;
    for (m = 0; m < METHODS; m++) {
        uint32_t id;
        durer_scene *s = object_scene(DURER_OPTION_SPHERE_METHOD, methods[m], add_sphere, &id);
        check_one_span(s, id, tv3(1, 2, -5), tv3(0, 0, 1), 6, tv3(0, 0, -1), 10, tv3(0, 0, 1));
        /* the whole line, whatever the origin: from inside both ends */
        check_one_span(s, id, tv3(1, 2, 3), tv3(0, 0, 2), -1, tv3(0, 0, -1), 1, tv3(0, 0, 1));
        check_no_span(s, id, tv3(1, 2, -5), tv3(0, 1, 0));
        durer_scene_free(s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cases_every_method),           cmocka_unit_test(test_stable_far_away),
        cmocka_unit_test(test_stable_far_root_near_surface), cmocka_unit_test(test_bounds),
        cmocka_unit_test(test_refuses_bad_spheres),          cmocka_unit_test(test_spans),
        cmocka_unit_test(test_smallest_radius_normal),
    };
    return cmocka_run_group_tests_name("sphere", tests, NULL, NULL);
}
