/* Planes n.P = offset: the plane's own (normalised) normal, never flipped;
 * for CSG the half-space n.P < offset. */
#include "shape_cases.h"

#define S2 1.4142135623730951 /* sqrt(2) */

/* z = 2, given as normal (0, 0, 2) and offset 4. */
static const ray_case z2_cases[] = {
    {"from above", {1, 1, 5}, {0, 0, -1}, 0, INFINITY, HIT, 3, {0, 0, 1}, {1, 1, 2}, FRONT},
    {"from below: the normal is not flipped", {1, 1, 0}, {0, 0, 1}, 0, INFINITY, HIT, 2, {0, 0, 1}, {1, 1, 2}, BACK},
    {"oblique", {0, 0, 5}, {1, 2, -3}, 0, INFINITY, HIT, 1, {0, 0, 1}, {1, 2, 2}, FRONT},
    {"parallel", {0, 0, 5}, {1, 1, 0}, 0, INFINITY, MISS},
    {"parallel, in the plane", {0, 0, 2}, {1, 0, 0}, -INFINITY, INFINITY, MISS},
    {"behind the origin", {0, 0, 5}, {0, 0, 1}, 0, INFINITY, MISS},
    {"behind, tmin = -inf", {0, 0, 5}, {0, 0, 1}, -INFINITY, INFINITY, HIT, -3, {0, 0, 1}, {0, 0, 2}, BACK},
    {"tmax before", {1, 1, 5}, {0, 0, -1}, 0, 2.999999, MISS},
    {"tmax at the hit (inclusive)", {1, 1, 5}, {0, 0, -1}, 0, 3, HIT, 3, {0, 0, 1}, {1, 1, 2}, FRONT},
    {"tmin at the hit (exclusive)", {1, 1, 5}, {0, 0, -1}, 3, INFINITY, MISS},
    {"origin on the plane", {1, 1, 2}, {0, 0, -1}, 0, INFINITY, MISS},
    {"origin on the plane, tmin < 0", {1, 1, 2}, {0, 0, -1}, -1, INFINITY, HIT, 0, {0, 0, 1}, {1, 1, 2}, FRONT},
    {"|d| = 10", {1, 1, 5}, {0, 0, -10}, 0, INFINITY, HIT, 0.3, {0, 0, 1}, {1, 1, 2}, FRONT},
    {"|d| = 1/8", {1, 1, 5}, {0, 0, -0.125}, 0, INFINITY, HIT, 24, {0, 0, 1}, {1, 1, 2}, FRONT},
};

/* x + y = 2, given as normal (1, 1, 0) and offset 2 (so n.P = sqrt 2). */
static const ray_case diagonal_cases[] = {
    {"along x", {0, 0, 0}, {1, 0, 0}, 0, INFINITY, HIT, 2, {1 / S2, 1 / S2, 0}, {2, 0, 0}, BACK},
    {"along -y from the normal's side",
     {0, 5, 7},
     {0, -1, 0},
     0,
     INFINITY,
     HIT,
     3,
     {1 / S2, 1 / S2, 0},
     {0, 2, 7},
     FRONT},
    {"along z: parallel", {0, 0, 0}, {0, 0, 1}, -INFINITY, INFINITY, MISS},
};

static durer_scene *plane_scene(durer_vec3 n, double offset, uint32_t *id)
{
    durer_scene *s = durer_scene_create();
    assert_non_null(s);
    assert_int_equal(durer_scene_add_plane(s, DURER_ROOT_GROUP, n, offset, DURER_DEFAULT_MATERIAL, id), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

static void test_cases(void **state)
{
    uint32_t id;
    durer_scene *s = plane_scene(tv3(0, 0, 2), 4, &id);
    (void)state;
    check_cases(s, z2_cases, sizeof z2_cases / sizeof z2_cases[0], id, "z = 2");
    durer_scene_free(s);
    s = plane_scene(tv3(1, 1, 0), 2, &id);
    check_cases(s, diagonal_cases, sizeof diagonal_cases / sizeof diagonal_cases[0], id, "x + y = 2");
    durer_scene_free(s);
}

/* The stored plane is unit normal and scaled offset, also when |n| would
 * overflow or underflow if squared directly; the bounds are infinite and
 * the scene's bounds leave planes out. */
static void test_normalised_and_infinite(void **state)
{
    const durer_vec3 normals[] = {{0, 0, 2}, {0, 0, 1e-300}, {0, 0, -1e300}, {3, 0, 4}};
    const double offsets[] = {4, 2e-300, -2e300, 10};
    const durer_vec3 unit[] = {{0, 0, 1}, {0, 0, 1}, {0, 0, -1}, {0.6, 0, 0.8}};
    const double d[] = {2, 2, -2, 2};
    size_t k;
    (void)state;
    for (k = 0; k < sizeof d / sizeof d[0]; k++) {
        uint32_t id;
        durer_scene *s = plane_scene(normals[k], offsets[k], &id);
        durer_object_info info;
        durer_box b;
        assert_int_equal(durer_scene_get_object(s, id, &info), DURER_OK);
        assert_vec_close(info.u.plane.normal, unit[k].x, unit[k].y, unit[k].z, 1e-15, 0);
        assert_close(info.u.plane.offset, d[k], 1e-15, 0);
        assert_true(info.bounds.min.x == -INFINITY && info.bounds.max.z == INFINITY);
        assert_int_equal(durer_scene_bounds(s, &b), DURER_OK);
        assert_true(b.min.x > b.max.x); /* empty: nothing finite */
        durer_scene_free(s);
    }
}

static void test_refuses_bad_planes(void **state)
{
    durer_scene *s = durer_scene_create();
    (void)state;
    check_refused(s, durer_scene_add_plane(s, 0, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL), "non-zero");
    check_refused(s, durer_scene_add_plane(s, 0, tv3(0, NAN, 1), 1, DURER_DEFAULT_MATERIAL, NULL), "not finite");
    check_refused(s, durer_scene_add_plane(s, 0, tv3(INFINITY, 0, 1), 1, DURER_DEFAULT_MATERIAL, NULL), "normal");
    check_refused(s, durer_scene_add_plane(s, 0, tv3(0, 0, 1), NAN, DURER_DEFAULT_MATERIAL, NULL), "offset");
    check_refused(s, durer_scene_add_plane(s, 0, tv3(0, 0, 1), -INFINITY, DURER_DEFAULT_MATERIAL, NULL), "offset");
    check_refused(s, durer_scene_add_plane(s, 0, tv3(0, 0, 1e-300), 1e300, DURER_DEFAULT_MATERIAL, NULL), "overflow");
    assert_true(strstr(durer_scene_error(s), "plane") != NULL);
    durer_scene_free(s);
}

/* The half-space z < 2 along lines: a half-line each way, all, or nothing
 * (an unbounded end carries the plane's normal too). */
static void test_spans(void **state)
{
    uint32_t id;
    durer_scene *s = plane_scene(tv3(0, 0, 2), 4, &id);
    const durer_vec3 up = tv3(0, 0, 1);
    (void)state;
    check_one_span(s, id, tv3(0, 0, 0), tv3(0, 0, 1), -INFINITY, up, 2, up);
    check_one_span(s, id, tv3(0, 0, 0), tv3(0, 0, -4), -0.5, up, INFINITY, up);
    check_one_span(s, id, tv3(0, 0, 0), tv3(1, 0, 0), -INFINITY, up, INFINITY, up);
    check_no_span(s, id, tv3(0, 0, 5), tv3(1, 0, 0));
    durer_scene_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cases),
        cmocka_unit_test(test_normalised_and_infinite),
        cmocka_unit_test(test_refuses_bad_planes),
        cmocka_unit_test(test_spans),
    };
    return cmocka_run_group_tests_name("plane", tests, NULL, NULL);
}
