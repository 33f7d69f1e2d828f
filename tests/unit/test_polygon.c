/* Planar polygons, convex or not: the support plane, then the even-odd
 * rule; the normal is Newell's and follows the vertex order. */
#include "shape_cases.h"

#define S5 2.2360679774997898 /* sqrt(5) */

static const durer_vec3 square[] = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
static const ray_case square_cases[] = {
    {"front", {1, 1, 5}, {0, 0, -1}, 0, INFINITY, HIT, 5, {0, 0, 1}, {1, 1, 0}, FRONT},
    {"back", {1, 1, -5}, {0, 0, 1}, 0, INFINITY, HIT, 5, {0, 0, 1}, {1, 1, 0}, BACK},
    {"oblique", {0, 0, 2}, {0.25, 0.5, -1}, 0, INFINITY, HIT, 2, {0, 0, 1}, {0.5, 1, 0}, FRONT},
    {"outside", {3, 1, 5}, {0, 0, -1}, 0, INFINITY, MISS},
    {"in the plane", {-1, 1, 0}, {1, 0, 0}, -INFINITY, INFINITY, MISS},
    {"behind the origin", {1, 1, 5}, {0, 0, 1}, 0, INFINITY, MISS},
    {"behind, tmin = -inf", {1, 1, 5}, {0, 0, 1}, -INFINITY, INFINITY, HIT, -5, {0, 0, 1}, {1, 1, 0}, BACK},
    {"tmax before", {1, 1, 5}, {0, 0, -1}, 0, 4.99, MISS},
    {"tmax at the hit (inclusive)", {1, 1, 5}, {0, 0, -1}, 0, 5, HIT, 5, {0, 0, 1}, {1, 1, 0}, FRONT},
    {"tmin at the hit (exclusive)", {1, 1, 5}, {0, 0, -1}, 5, INFINITY, MISS},
    {"|d| = 10", {1, 1, 5}, {0, 0, -10}, 0, INFINITY, HIT, 0.5, {0, 0, 1}, {1, 1, 0}, FRONT},
    {"|d| = 1/2", {1, 1, 5}, {0, 0, -0.5}, 0, INFINITY, HIT, 10, {0, 0, 1}, {1, 1, 0}, FRONT},
};

/* A U: the notch is 1 < x < 2, 1 < y <= 3. */
static const durer_vec3 u_shape[] = {{0, 0, 0}, {3, 0, 0}, {3, 3, 0}, {2, 3, 0},
                                     {2, 1, 0}, {1, 1, 0}, {1, 3, 0}, {0, 3, 0}};
static const ray_case u_cases[] = {
    {"notch", {1.5, 2, 1}, {0, 0, -1}, 0, INFINITY, MISS},
    {"notch, near its floor", {1.5, 1.01, 1}, {0, 0, -1}, 0, INFINITY, MISS},
    {"notch, oblique", {1.5, 2, 1}, {0.1, 0.1, -1}, 0, INFINITY, MISS},
    {"left arm", {0.5, 2, 1}, {0, 0, -1}, 0, INFINITY, HIT, 1, {0, 0, 1}, {0.5, 2, 0}, FRONT},
    {"base", {1.5, 0.5, 1}, {0, 0, -1}, 0, INFINITY, HIT, 1, {0, 0, 1}, {1.5, 0.5, 0}, FRONT},
    {"right arm", {2.5, 2.5, 1}, {0, 0, -1}, 0, INFINITY, HIT, 1, {0, 0, 1}, {2.5, 2.5, 0}, FRONT},
    {"outside the bounds", {3.5, 2, 1}, {0, 0, -1}, 0, INFINITY, MISS},
};

/* In the plane x = 1 + y/2: Newell's normal is (2, -1, 0)/sqrt 5, so x is
 * dropped for the inside test. */
static const durer_vec3 tilted[] = {{1, 0, 0}, {2, 2, 0}, {2, 2, 2}, {1, 0, 2}};
static const ray_case tilted_cases[] = {
    {"tilted", {5, 1, 1}, {-1, 0, 0}, 0, INFINITY, HIT, 3.5, {2 / S5, -1 / S5, 0}, {1.5, 1, 1}, FRONT},
    {"tilted, above it", {5, 1, 3}, {-1, 0, 0}, 0, INFINITY, MISS},
    {"tilted, along z", {1.5, 1, -4}, {0, 0, 2}, 0, INFINITY, MISS},
};

/* Clockwise seen from +z: the normal follows the order. */
static const durer_vec3 square_cw[] = {{0, 0, 0}, {0, 2, 0}, {2, 2, 0}, {2, 0, 0}};
static const ray_case cw_cases[] = {
    {"clockwise", {1, 1, 5}, {0, 0, -1}, 0, INFINITY, HIT, 5, {0, 0, -1}, {1, 1, 0}, BACK},
};

/* A diamond whose vertices (1, 0) and (-1, 0) lie on the crossing test's
 * half-lines y = 0: a vertex on the line must count once (half-open in y),
 * or points left of it come out (tests/mutants/polygon-crossing-inclusive). */
static const durer_vec3 diamond[] = {{0, -1, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}};
static const ray_case diamond_cases[] = {
    {"right of the centre, on a vertex's line", {0.5, 0, 1}, {0, 0, -1}, 0, INFINITY, HIT, 1, {0, 0, 1}, {0.5, 0, 0},
     FRONT},
    {"left of the centre, on a vertex's line", {-0.5, 0, 1}, {0, 0, -1}, 0, INFINITY, HIT, 1, {0, 0, 1},
     {-0.5, 0, 0}, FRONT},
    {"past the right vertex", {1.5, 0, 1}, {0, 0, -1}, 0, INFINITY, MISS},
};

/* In the plane y = 0: Newell's normal is +y, the largest component, so y
 * is dropped for the inside test (tests/mutants/polygon-drop-axis). */
static const durer_vec3 floor_square[] = {{0, 0, 0}, {0, 0, 2}, {2, 0, 2}, {2, 0, 0}};
static const ray_case floor_cases[] = {
    {"floor", {1, 5, 1}, {0, -1, 0}, 0, INFINITY, HIT, 5, {0, 1, 0}, {1, 0, 1}, FRONT},
    {"floor, outside", {3, 5, 1}, {0, -1, 0}, 0, INFINITY, MISS},
};

static durer_scene *polygon_scene(const durer_vec3 *v, size_t n, uint32_t *id)
{
    durer_scene *s = durer_scene_create();
    assert_non_null(s);
    assert_int_equal(durer_scene_add_polygon(s, DURER_ROOT_GROUP, v, n, DURER_DEFAULT_MATERIAL, id), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

static void run(const durer_vec3 *v, size_t nv, const ray_case *c, size_t nc, const char *label)
{
    uint32_t id;
    durer_scene *s = polygon_scene(v, nv, &id);
    check_cases(s, c, nc, id, label);
    durer_scene_free(s);
}
#define RUN(v, c, label) run(v, sizeof v / sizeof v[0], c, sizeof c / sizeof c[0], label)

static void test_square(void **state)
{
    (void)state;
    RUN(square, square_cases, "square");
    RUN(square_cw, cw_cases, "clockwise square");
}

static void test_concave(void **state)
{
    (void)state;
    RUN(u_shape, u_cases, "U");
}

static void test_tilted(void **state)
{
    (void)state;
    RUN(tilted, tilted_cases, "tilted");
    RUN(floor_square, floor_cases, "floor");
}

static void test_vertex_on_the_crossing_line(void **state)
{
    (void)state;
    RUN(diamond, diamond_cases, "diamond");
}

/* A pentagram: its centre is wound twice, so even-odd leaves it out, while
 * the tips are in. */
static void test_star_even_odd(void **state)
{
    durer_vec3 star[5];
    uint32_t id;
    durer_scene *s;
    durer_ray r;
    durer_hit h;
    int k;
    (void)state;
    for (k = 0; k < 5; k++) {
        double a = 3.14159265358979324 / 2 + k * 4 * 3.14159265358979324 / 5;
        star[k] = tv3(cos(a), sin(a), 0);
    }
    s = polygon_scene(star, 5, &id);
    r = tray(tv3(0, 0, 1), tv3(0, 0, -1));
    assert_int_equal(durer_cast(s, &r, &h), DURER_MISS);
    r.origin = tv3(0, 0.9, 1);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_vec_close(h.normal, 0, 0, 1, 0, 1e-15);
    durer_scene_free(s);
}

/* The polygon keeps its own copy of the vertices. */
static void test_vertices_copied(void **state)
{
    durer_vec3 v[4] = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
    uint32_t id;
    durer_scene *s = polygon_scene(v, 4, &id);
    durer_object_info info;
    durer_ray r = tray(tv3(1, 1, 5), tv3(0, 0, -1));
    durer_hit h;
    (void)state;
    v[0] = v[1] = v[2] = v[3] = tv3(9, 9, 9);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_int_equal(durer_scene_get_object(s, id, &info), DURER_OK);
    assert_int_equal(info.u.polygon.count, 4);
    assert_true(info.u.polygon.vertices != v);
    assert_vec_close(info.u.polygon.vertices[2], 2, 2, 0, 0, 0);
    assert_vec_close(info.bounds.min, 0, 0, 0, 0, 0);
    assert_vec_close(info.bounds.max, 2, 2, 0, 0, 0);
    durer_scene_free(s);
}

/* Coplanar within 1e-9 of the size: a 1e6 square with a corner 1e-6 off
 * (1e-12 relative) is accepted, 1e-2 off (7e-9) is not. */
static void test_coplanarity_is_relative(void **state)
{
    durer_vec3 v[4] = {{0, 0, 0}, {1e6, 0, 0}, {1e6, 1e6, 1e-6}, {0, 1e6, 0}};
    durer_scene *s = durer_scene_create();
    (void)state;
    assert_int_equal(durer_scene_add_polygon(s, 0, v, 4, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    durer_scene_free(s);
    s = durer_scene_create();
    v[2].z = 1e-2;
    check_refused(s, durer_scene_add_polygon(s, 0, v, 4, DURER_DEFAULT_MATERIAL, NULL), "not coplanar");
    durer_scene_free(s);
}

static void test_refuses_bad_polygons(void **state)
{
    durer_vec3 lifted[4] = {{0, 0, 0}, {2, 0, 0}, {2, 2, 1e-3}, {0, 2, 0}};
    durer_vec3 line[4] = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
    durer_vec3 bad[4] = {{0, 0, 0}, {2, 0, 0}, {2, NAN, 0}, {0, 2, 0}};
    durer_scene *s = durer_scene_create();
    (void)state;
    check_refused(s, durer_scene_add_polygon(s, 0, square, 2, DURER_DEFAULT_MATERIAL, NULL), "at least 3");
    check_refused(s, durer_scene_add_polygon(s, 0, lifted, 4, DURER_DEFAULT_MATERIAL, NULL), "not coplanar");
    check_refused(s, durer_scene_add_polygon(s, 0, line, 4, DURER_DEFAULT_MATERIAL, NULL), "degenerate");
    check_refused(s, durer_scene_add_polygon(s, 0, bad, 4, DURER_DEFAULT_MATERIAL, NULL), "not finite");
    check_refused(s, durer_scene_add_polygon(s, 0, NULL, 4, DURER_DEFAULT_MATERIAL, NULL), "NULL");
    assert_int_equal(
        durer_scene_add_polygon(s, 0, square, DURER_MAX_POLYGON_VERTICES + 1, DURER_DEFAULT_MATERIAL, NULL),
        DURER_ERROR_LIMIT);
    assert_int_equal(durer_scene_object_count(s), 0);
    durer_scene_free(s);
}

/* Polygons are not solids: no spans. */
static void test_no_spans(void **state)
{
    (void)state;
    assert_null(dr_shape_ops_of(DURER_OBJECT_POLYGON)->spans);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_square),
        cmocka_unit_test(test_concave),
        cmocka_unit_test(test_tilted),
        cmocka_unit_test(test_star_even_odd),
        cmocka_unit_test(test_vertex_on_the_crossing_line),
        cmocka_unit_test(test_vertices_copied),
        cmocka_unit_test(test_coplanarity_is_relative),
        cmocka_unit_test(test_refuses_bad_polygons),
        cmocka_unit_test(test_no_spans),
    };
    return cmocka_run_group_tests_name("polygon", tests, NULL, NULL);
}
