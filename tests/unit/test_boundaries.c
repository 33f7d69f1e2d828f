/* test_boundaries.c -- the public API's range checks at their exact edge:
 * the last id is accepted and the first one past the end refused.  Tests
 * that use ids far out of range pass an off-by-one check (`>` for `>=`);
 * `make mutants` found that (tests/mutants/api-material-one-past.patch). */
#include "testutil.h"

#include <string.h>

static durer_material grey(void)
{
    durer_material m;
    memset(&m, 0, sizeof m);
    m.diffuse = tcol(0.5, 0.5, 0.5);
    m.ambient = 1;
    m.exponent = 1;
    return m;
}

/* Two materials: 1 is the last, 2 the first past the end, for every call
 * that takes a material. */
static void test_material_one_past_the_end(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_material m = grey();
    const durer_vec3 tri[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const uint32_t idx[3] = {0, 1, 2};
    uint32_t k;
    (void)state;
    assert_int_equal(durer_scene_add_material(s, &m, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_material(s, &m, NULL), DURER_OK);
    for (k = 1; k <= 2; k++) {
        durer_status want = k == 1 ? DURER_OK : DURER_ERROR_INVALID_ARGUMENT;
        assert_int_equal(durer_scene_add_sphere(s, 0, tv3(0, 0, 0), 1, k, NULL), want);
        assert_int_equal(durer_scene_add_plane(s, 0, tv3(0, 0, 1), 0, k, NULL), want);
        assert_int_equal(durer_scene_add_triangle(s, 0, tri[0], tri[1], tri[2], k, NULL), want);
        assert_int_equal(durer_scene_add_box(s, 0, tv3(0, 0, 0), tv3(1, 1, 1), k, NULL), want);
        assert_int_equal(durer_scene_add_polygon(s, 0, tri, 3, k, NULL), want);
        assert_int_equal(durer_scene_add_mesh(s, 0, tri, 3, idx, 1, k, NULL), want);
    }
    assert_non_null(strstr(durer_scene_error(s), "no material 2 (the scene has 2)"));
    assert_int_equal(durer_scene_object_count(s), 6);
    durer_scene_free(s);
}

/* Groups 0 and 1 exist: 1 takes members, 2 does not. */
static void test_group_one_past_the_end(void **state)
{
    durer_scene *s = durer_scene_create();
    uint32_t g;
    (void)state;
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(g, 1);
    assert_int_equal(durer_scene_add_sphere(s, 1, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, 2, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(durer_scene_error(s), "no group 2 (the scene has 2)"));
    durer_scene_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_material_one_past_the_end),
        cmocka_unit_test(test_group_one_past_the_end),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
