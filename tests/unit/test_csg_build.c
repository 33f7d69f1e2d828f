/* test_csg_build.c -- building CSG objects: what is refused and with which
 * message, the test_bounds each operation implies, and deep nesting. */
#include "csg_helpers.h"

static void triangle(durer_scene *s, uint32_t g)
{
    assert_int_equal(
        durer_scene_add_triangle(s, g, tv3(0, 0, 0), tv3(1, 0, 0), tv3(0, 1, 0), DURER_DEFAULT_MATERIAL, NULL),
        DURER_OK);
}

static void expect_error(durer_scene *s, int got, int status, const char *message)
{
    assert_int_equal(got, status);
    assert_string_equal(durer_scene_error(s), message);
}

static void test_triangle_refused(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t kids = group(s), id = 77;
    sphere(s, kids, 0, 0, 0, 1);
    triangle(s, kids);
    expect_error(s, durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, kids, &id), DURER_ERROR_INVALID_ARGUMENT,
                 "durer_scene_add_csg: object 1 is a triangle, which is not a solid");
    assert_int_equal(id, 77);
    assert_int_equal(durer_scene_object_count(s), 2); /* no id was used */
}

/* Members added after the CSG object are checked at commit. */
static void test_polygon_at_commit(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t kids = group(s), id;
    const durer_vec3 square[4] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_DIFFERENCE, kids, &id), DURER_OK);
    assert_int_equal(id, 0);
    sphere(s, kids, 0, 0, 0, 1);
    assert_int_equal(durer_scene_add_polygon(s, kids, square, 4, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    expect_error(s, durer_scene_commit(s), DURER_ERROR_INVALID_ARGUMENT,
                 "commit: CSG object 0: object 2 is a polygon, which is not a solid");
    assert_int_equal(durer_scene_is_committed(s), 0);
}

/* A tetrahedron without its base is open. */
static void test_open_mesh(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    const durer_vec3 v[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const uint32_t sides[9] = {0, 1, 3, 1, 2, 3, 2, 0, 3};
    const uint32_t closed[12] = {0, 1, 3, 1, 2, 3, 2, 0, 3, 0, 2, 1};
    uint32_t kids = group(s), ok = group(s);
    sphere(s, kids, 0, 0, 0, 1);
    assert_int_equal(durer_scene_add_mesh(s, kids, v, 4, sides, 3, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, kids, NULL), DURER_OK);
    /* The closed one alongside is fine. */
    sphere(s, ok, 0, 0, 0, 1);
    assert_int_equal(durer_scene_add_mesh(s, ok, v, 4, closed, 4, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, ok, NULL), DURER_OK);
    expect_error(s, durer_scene_commit(s), DURER_ERROR_INVALID_ARGUMENT,
                 "commit: CSG object 2: object 1 is a mesh that is not closed, which is not a solid");
}

static void test_closed_mesh_accepted(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    const durer_vec3 v[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const uint32_t closed[12] = {0, 1, 3, 1, 2, 3, 2, 0, 3, 0, 2, 1};
    uint32_t kids = group(s);
    assert_int_equal(durer_scene_add_mesh(s, kids, v, 4, closed, 4, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    sphere(s, kids, 0, 0, 0, 0.1);
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_DIFFERENCE, kids, NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
}

/* A triangle reached through an instance inside the CSG: found when the
 * CSG object is made, or at commit when it comes later. */
static void test_triangle_through_instance(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t inner = group(s), kids = group(s), late = group(s), later_kids = group(s);
    double m[16];
    tidentity(m);
    triangle(s, inner);
    sphere(s, kids, 0, 0, 0, 1);
    assert_int_equal(durer_scene_add_instance(s, kids, inner, m, NULL), DURER_OK);
    expect_error(s, durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_INTERSECTION, kids, NULL),
                 DURER_ERROR_INVALID_ARGUMENT, "durer_scene_add_csg: object 0 is a triangle, which is not a solid");
    sphere(s, later_kids, 0, 0, 0, 1);
    assert_int_equal(durer_scene_add_instance(s, later_kids, late, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_INTERSECTION, later_kids, NULL), DURER_OK);
    triangle(s, late); /* object 4, after the CSG object 3 */
    expect_error(s, durer_scene_commit(s), DURER_ERROR_INVALID_ARGUMENT,
                 "commit: CSG object 3: object 4 is a triangle, which is not a solid");
}

/* Instances of groups of solids are solids, however deep and shared. */
static void test_instanced_solids(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t leaf = group(s), mid = group(s), kids = group(s);
    double m[16];
    tidentity(m);
    sphere(s, leaf, 0, 0, 0, 1);
    assert_int_equal(durer_scene_add_instance(s, mid, leaf, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, mid, leaf, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, kids, mid, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, kids, leaf, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, kids, NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
}

/* Fewer than two children, in a scene each (commit stops at the first). */
static void test_child_count(void **state)
{
    static const char *const expected[2] = {
        "commit: CSG object 0: its children group 1 has 0 members; CSG needs two or more",
        "commit: CSG object 1: its children group 1 has 1 member; CSG needs two or more"};
    int n;
    (void)state;
    for (n = 0; n < 2; n++) {
        durer_scene *s = durer_scene_create();
        uint32_t kids;
        assert_non_null(s);
        kids = group(s);
        if (n) sphere(s, kids, 0, 0, 0, 1);
        csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, kids);
        expect_error(s, durer_scene_commit(s), DURER_ERROR_INVALID_ARGUMENT, expected[n]);
        durer_scene_free(s);
    }
}

static void test_bad_operation(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t kids = group(s);
    expect_error(s, durer_scene_add_csg(s, DURER_ROOT_GROUP, (durer_csg_op)7, kids, NULL), DURER_ERROR_INVALID_ARGUMENT,
                 "durer_scene_add_csg: operation 7 is not union (0), intersection (1) or difference (2)");
}

static void test_children_used_twice(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t kids = group(s), other = group(s);
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, kids, NULL), DURER_OK);
    expect_error(s, durer_scene_add_csg(s, other, DURER_CSG_UNION, kids, NULL), DURER_ERROR_INVALID_ARGUMENT,
                 "durer_scene_add_csg: group 1 already holds the children of another CSG object");
}

static void test_children_instanced(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t kids = group(s), other = group(s);
    double m[16];
    tidentity(m);
    /* Instanced first, then offered as children. */
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, kids, m, NULL), DURER_OK);
    expect_error(s, durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, kids, NULL), DURER_ERROR_INVALID_ARGUMENT,
                 "durer_scene_add_csg: group 1 is drawn by instance 0, so it cannot hold a CSG object's children");
    /* Children first, then instanced: refused by add_instance. */
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, other, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, other, m, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(durer_scene_error(s), "CSG"));
}

static void test_unusable_groups(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t g = group(s);
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, DURER_ROOT_GROUP, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_csg(s, g, DURER_CSG_UNION, g, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, 99, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_object_count(s), 0);
}

/* A CSG whose children contain the group it sits in. */
static void test_cycle(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t holder = group(s), kids = group(s);
    double m[16];
    tidentity(m);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, holder, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, holder, DURER_CSG_UNION, kids, NULL), DURER_OK);
    sphere(s, kids, 0, 0, 0, 1);
    assert_int_equal(durer_scene_add_instance(s, kids, holder, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(durer_scene_error(s), "contains itself"));
}

static void test_after_commit(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t kids = group(s);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, kids, NULL), DURER_ERROR_COMMITTED);
}

static void expect_box(durer_box b, double x0, double y0, double z0, double x1, double y1, double z1)
{
    /* Sphere test_bounds are widened by one ulp. */
    assert_vec_close(b.min, x0, y0, z0, 1e-15, 1e-300);
    assert_vec_close(b.max, x1, y1, z1, 1e-15, 1e-300);
}

static void test_bounds(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t u = group(s), in = group(s), d = group(s), far = group(s), cu, ci, cd, cf;
    durer_object_info info;
    durer_box all;
    /* Unit sphere at x = 0 and box [0,3]x[0,1]x[0,1]. */
    sphere(s, u, 0, 0, 0, 1);
    assert_int_equal(durer_scene_add_box(s, u, tv3(0, 0, 0), tv3(3, 1, 1), DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, u, &cu), DURER_OK);
    /* The lens of unit spheres at x = +-0.5, and a half-space that does not shrink it. */
    sphere(s, in, -0.5, 0, 0, 1);
    sphere(s, in, 0.5, 0, 0, 1);
    assert_int_equal(durer_scene_add_plane(s, in, tv3(0, 0, 1), 5, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_INTERSECTION, in, &ci), DURER_OK);
    /* A sphere of radius 2 at x = 10 minus a large one: A's test_bounds. */
    sphere(s, d, 10, 0, 0, 2);
    sphere(s, d, 10, 0, 0, 5);
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_DIFFERENCE, d, &cd), DURER_OK);
    /* Disjoint spheres at y = 50 intersected: empty, whatever the overlap
     * of their boxes on y and z. */
    assert_int_equal(durer_scene_add_sphere(s, far, tv3(0, 50, 0), 1, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, far, tv3(5, 50, 0), 1, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_INTERSECTION, far, &cf), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_scene_get_object(s, cu, &info), DURER_OK);
    assert_int_equal(info.type, DURER_OBJECT_CSG);
    assert_int_equal(info.u.csg.op, DURER_CSG_UNION);
    assert_int_equal(info.u.csg.children, u);
    expect_box(info.bounds, -1, -1, -1, 3, 1, 1);
    assert_int_equal(durer_scene_get_object(s, ci, &info), DURER_OK);
    expect_box(info.bounds, -0.5, -1, -1, 0.5, 1, 1);
    assert_int_equal(durer_scene_get_object(s, cd, &info), DURER_OK);
    expect_box(info.bounds, 8, -2, -2, 12, 2, 2);
    assert_int_equal(durer_scene_get_object(s, cf, &info), DURER_OK);
    assert_true(info.bounds.min.x > info.bounds.max.x);
    /* The scene's test_bounds take the CSG objects' (the empty one adds nothing). */
    assert_int_equal(durer_scene_bounds(s, &all), DURER_OK);
    expect_box(all, -1, -2, -2, 12, 2, 2);
}

/* Unions nested `levels` deep, each of a unit sphere at x = 3k and the
 * previous level (second, so every level holds span lists while the next
 * one is computed). */
static int nest(durer_scene *s, int levels, uint32_t *top)
{
    uint32_t kids = group(s);
    int k, st = DURER_OK;
    sphere(s, kids, 0, 0, 0, 1);
    sphere(s, kids, -3, 0, 0, 1);
    for (k = 1; k <= levels && st == DURER_OK; k++) {
        uint32_t up = group(s);
        sphere(s, up, 3.0 * k, 0, 0, 1);
        st = durer_scene_add_csg(s, up, DURER_CSG_UNION, kids, top);
        kids = up;
    }
    if (st == DURER_OK) st = durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, kids, top);
    return st;
}

static void test_deep_nesting(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t top;
    durer_ray r;
    durer_hit h;
    assert_int_equal(nest(s, 120, &top), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    r = tray(tv3(-10, 0, 0), tv3(1, 0, 0));
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 6, 1e-12, 0); /* the sphere at x = -3 */
    assert_int_equal(h.object_id, top);
    assert_int_equal(h.primitive_index, 1);
    r = tray(tv3(1000, 0, 0), tv3(-1, 0, 0));
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 1000 - 361, 1e-12, 0); /* the sphere at x = 360 */
    r = tray(tv3(1.5, 0, 0), tv3(1, 0, 0));  /* between the spheres at 0 and 3 */
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 0.5, 1e-12, 0);
}

static void test_too_deep(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t top;
    assert_int_equal(nest(s, DURER_MAX_NESTING + 1, &top), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_ERROR_LIMIT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_triangle_refused, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_polygon_at_commit, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_open_mesh, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_closed_mesh_accepted, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_triangle_through_instance, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_instanced_solids, scene_setup, scene_teardown),
        cmocka_unit_test(test_child_count),
        cmocka_unit_test_setup_teardown(test_bad_operation, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_children_used_twice, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_children_instanced, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_unusable_groups, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_cycle, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_after_commit, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_bounds, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_deep_nesting, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_too_deep, scene_setup, scene_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
