/* API contract: status codes and messages for misuse, ids, options,
 * introspection.  No call may crash; every refusal names its reason. */
#include "testutil.h"

typedef struct seen {
    int errors, warnings;
    char last[1024];
} seen;

static void on_message(void *user, durer_severity sev, int status, const char *msg)
{
    seen *s = (seen *)user;
    (void)status;
    if (sev == DURER_SEVERITY_ERROR) s->errors++;
    else s->warnings++;
    snprintf(s->last, sizeof s->last, "%s", msg);
}

static void test_bad_primitives(void **state)
{
    durer_scene *s = durer_scene_create();
    seen log;
    durer_vec3 line[3];
    (void)state;
    memset(&log, 0, sizeof log);
    durer_scene_set_message_callback(s, on_message, &log);
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(0, 0, 0), 0, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(log.errors, 1);
    assert_string_equal(log.last, durer_scene_error(s));
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(0, 0, 0), -1, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(NAN, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(0, INFINITY, 0), 1, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(0, 0, 0), NAN, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(
        durer_scene_add_triangle(s, 0, tv3(0, 0, 0), tv3(1, 1, 1), tv3(2, 2, 2), DURER_DEFAULT_MATERIAL, NULL),
        DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(
        durer_scene_add_triangle(s, 0, tv3(0, 0, 0), tv3(0, 0, 0), tv3(1, 0, 0), DURER_DEFAULT_MATERIAL, NULL),
        DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_box(s, 0, tv3(1, 0, 0), tv3(0, 1, 1), DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_plane(s, 0, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    line[0] = tv3(0, 0, 0);
    line[1] = tv3(1, 0, 0);
    line[2] = tv3(2, 0, 0);
    assert_int_equal(durer_scene_add_polygon(s, 0, line, 3, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_polygon(s, 0, line, 2, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_polygon(s, 0, NULL, 3, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    /* unknown group or material */
    assert_int_equal(durer_scene_add_sphere(s, 7, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(durer_scene_error(s), "no group 7"));
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(0, 0, 0), 1, 3, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(durer_scene_error(s), "no material 3"));
    assert_int_equal(log.errors, 14);
    /* nothing was added by the failures */
    assert_int_equal(durer_scene_object_count(s), 0);
    assert_int_equal(durer_scene_group_size(s, 0), 0);
    durer_scene_free(s);
}

static void test_dense_ids(void **state)
{
    durer_scene *s = durer_scene_create();
    uint32_t id, g;
    (void)state;
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    assert_int_equal(id, 0);
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(0, 0, 0), -1, DURER_DEFAULT_MATERIAL, &id),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(g, 1);
    assert_int_equal(durer_scene_add_box(s, g, tv3(0, 0, 0), tv3(1, 1, 1), DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    assert_int_equal(id, 1); /* the failed add took no id */
    assert_int_equal(durer_scene_add_plane(s, 0, tv3(0, 2, 0), 4, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    assert_int_equal(id, 2);
    {
        durer_object_info info;
        durer_member m;
        assert_int_equal(durer_scene_get_object(s, 2, &info), DURER_OK);
        assert_int_equal(info.type, DURER_OBJECT_PLANE);
        assert_vec_close(info.u.plane.normal, 0, 1, 0, 0, 0); /* normalised, offset scaled */
        assert_close(info.u.plane.offset, 2, 0, 0);
        assert_int_equal(durer_scene_get_object(s, 3, &info), DURER_ERROR_INVALID_ARGUMENT);
        assert_int_equal(durer_scene_group_size(s, 0), 2);
        assert_int_equal(durer_scene_get_member(s, 0, 1, &m), DURER_OK);
        assert_int_equal(m.kind, DURER_MEMBER_OBJECT);
        assert_int_equal(m.id, 2);
        assert_int_equal(durer_scene_get_member(s, 0, 2, &m), DURER_ERROR_INVALID_ARGUMENT);
    }
    durer_scene_free(s);
}

static void test_lifecycle(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_ray r = tray(tv3(0, 0, 5), tv3(0, 0, -1));
    durer_hit h;
    (void)state;
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_cast(s, &r, &h), DURER_ERROR_NOT_COMMITTED);
    assert_int_equal(durer_occluded(s, &r), DURER_ERROR_NOT_COMMITTED);
    assert_false(durer_scene_is_committed(s));
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_true(durer_scene_is_committed(s));
    assert_int_equal(durer_scene_commit(s), DURER_ERROR_COMMITTED);
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_COMMITTED);
    assert_non_null(strstr(durer_scene_error(s), "committed"));
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_ACCEL, DURER_ACCEL_NONE), DURER_ERROR_COMMITTED);
    assert_int_equal(durer_scene_set_background(s, tcol(0, 0, 0)), DURER_ERROR_COMMITTED);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_int_equal(durer_occluded(s, &r), DURER_HIT);
    durer_scene_free(s);
    durer_scene_free(NULL);
}

static void test_bad_rays(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_ray r = tray(tv3(0, 0, 5), tv3(0, 0, -1));
    durer_hit h;
    (void)state;
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_cast(NULL, &r, &h), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_cast(s, NULL, &h), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_occluded(NULL, &r), DURER_ERROR_INVALID_ARGUMENT);
    r.direction = tv3(0, 0, 0);
    assert_int_equal(durer_cast(s, &r, &h), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_occluded(s, &r), DURER_ERROR_INVALID_ARGUMENT);
    r.direction = tv3(0, NAN, -1);
    assert_int_equal(durer_cast(s, &r, &h), DURER_ERROR_INVALID_ARGUMENT);
    r.direction = tv3(0, 0, -INFINITY);
    assert_int_equal(durer_cast(s, &r, &h), DURER_ERROR_INVALID_ARGUMENT);
    r = tray(tv3(INFINITY, 0, 5), tv3(0, 0, -1));
    assert_int_equal(durer_cast(s, &r, &h), DURER_ERROR_INVALID_ARGUMENT);
    r = tray(tv3(0, 0, 5), tv3(0, 0, -1));
    r.tmin = 5;
    r.tmax = 1;
    assert_int_equal(durer_cast(s, &r, &h), DURER_ERROR_INVALID_ARGUMENT);
    r.tmin = NAN;
    r.tmax = 10;
    assert_int_equal(durer_cast(s, &r, &h), DURER_ERROR_INVALID_ARGUMENT);
    /* tmax is inclusive: a hit exactly at tmax counts, just short does not */
    r.tmin = 0;
    r.tmax = 4;
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 4, 0, 0);
    r.tmax = nextafter(4, 0);
    assert_int_equal(durer_cast(s, &r, &h), DURER_MISS);
    /* tmin is exclusive */
    r.tmin = 4;
    r.tmax = INFINITY;
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 6, 0, 0);
    durer_scene_free(s);
}

static void test_options(void **state)
{
    durer_scene *s = durer_scene_create();
    (void)state;
    assert_int_equal(durer_scene_get_option(s, DURER_OPTION_ACCEL), DURER_ACCEL_AUTO);
    assert_int_equal(durer_scene_get_option(s, DURER_OPTION_TRIANGLE_METHOD), DURER_TRIANGLE_WATERTIGHT);
    assert_int_equal(durer_scene_get_option(s, DURER_OPTION_SPHERE_METHOD), DURER_SPHERE_STABLE);
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRIANGLE_METHOD, DURER_TRIANGLE_MOLLER_TRUMBORE), DURER_OK);
    assert_int_equal(durer_scene_get_option(s, DURER_OPTION_TRIANGLE_METHOD), DURER_TRIANGLE_MOLLER_TRUMBORE);
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRIANGLE_METHOD, 17), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_set_option(s, (durer_option)99, 0), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_get_option(s, (durer_option)99), -1);
    assert_int_equal(durer_scene_set_option(NULL, DURER_OPTION_ACCEL, 0), DURER_ERROR_INVALID_ARGUMENT);
    durer_scene_free(s);
}

/* Every option's range, written out by hand from durer.h's documentation:
 * the last value is taken, the one past it and -1 are refused with a
 * message naming the option and its range. */
static void test_option_ranges(void **state)
{
    static const struct {
        durer_option option;
        int last;
        const char *message;
    } want[] = {
        {DURER_OPTION_ACCEL, DURER_ACCEL_GRID, "durer_scene_set_option: accel must be 0..3, got 4"},
        {DURER_OPTION_SPHERE_METHOD, DURER_SPHERE_TEXTBOOK,
         "durer_scene_set_option: sphere method must be 0..1, got 2"},
        {DURER_OPTION_TRIANGLE_METHOD, DURER_TRIANGLE_PROJECT_2D,
         "durer_scene_set_option: triangle method must be 0..3, got 4"},
        {DURER_OPTION_BOX_METHOD, DURER_BOX_LECTURE, "durer_scene_set_option: box method must be 0..1, got 2"},
        {DURER_OPTION_TRANSFORM_METHOD, DURER_TRANSFORM_WORLD_SPACE,
         "durer_scene_set_option: transform method must be 0..2, got 3"},
        {DURER_OPTION_PRECISION, DURER_PRECISION_FLOAT, "durer_scene_set_option: precision must be 0..1, got 2"},
        {DURER_OPTION_BVH_QUALITY, DURER_BVH_QUALITY_HIGH, "durer_scene_set_option: bvh-quality must be 0..1, got 2"},
    };
    size_t k;
    (void)state;
    for (k = 0; k < sizeof want / sizeof want[0]; k++) {
        durer_scene *s = durer_scene_create();
        assert_int_equal(durer_scene_set_option(s, want[k].option, want[k].last), DURER_OK);
        assert_int_equal(durer_scene_get_option(s, want[k].option), want[k].last);
        assert_int_equal(durer_scene_set_option(s, want[k].option, want[k].last + 1), DURER_ERROR_INVALID_ARGUMENT);
        assert_string_equal(durer_scene_error(s), want[k].message);
        assert_int_equal(durer_scene_set_option(s, want[k].option, -1), DURER_ERROR_INVALID_ARGUMENT);
        assert_int_equal(durer_scene_get_option(s, want[k].option), want[k].last);
        durer_scene_free(s);
    }
}

/* The public names of object types and accelerators, as the CLI and the
 * docs spell them; NULL for values that are none. */
static void test_names(void **state)
{
    static const char *const types[] = {"sphere", "plane", "box", "triangle", "polygon", "mesh", "csg"};
    static const char *const accels[] = {"auto", "none", "bvh", "grid"};
    int k;
    (void)state;
    assert_int_equal(DURER_OBJECT_TYPE_COUNT, 7);
    assert_int_equal(DURER_ACCEL_COUNT, 4);
    for (k = 0; k < 7; k++) assert_string_equal(durer_object_type_name((durer_object_type)k), types[k]);
    assert_null(durer_object_type_name((durer_object_type)-1));
    assert_null(durer_object_type_name((durer_object_type)7));
    for (k = 0; k < 4; k++) assert_string_equal(durer_accel_name((durer_accel)k), accels[k]);
    assert_null(durer_accel_name((durer_accel)-1));
    assert_null(durer_accel_name((durer_accel)4));
    assert_string_equal(durer_object_type_name(DURER_OBJECT_CSG), "csg");
    assert_string_equal(durer_accel_name(DURER_ACCEL_GRID), "grid");
}

/* The option registry: every option's key and value names, written out here
 * from docs/accuracy.md's table, and each name's value accepted by
 * durer_scene_set_option while the one past the end is refused. */
static void test_option_names(void **state)
{
    static const char *const keys[] = {NULL,        "accel",     "sphere",    "triangle",
                                       "box",       "transform", "precision", "bvh-quality"};
    static const char *const values[][5] = {
        {NULL},
        {"auto", "none", "bvh", "grid", NULL},
        {"stable", "textbook", NULL},
        {"watertight", "moller-trumbore", "plane-edges", "project-2d", NULL},
        {"robust", "lecture", NULL},
        {"unnormalized", "normalized", "world", NULL},
        {"double", "float", NULL},
        {"default", "high", NULL},
    };
    int option, v;
    (void)state;
    assert_int_equal(DURER_OPTION_COUNT, 8);
    assert_null(durer_option_name((durer_option)0));
    assert_null(durer_option_name((durer_option)DURER_OPTION_COUNT));
    for (option = 1; option < DURER_OPTION_COUNT; option++) {
        durer_scene *s = durer_scene_create();
        assert_string_equal(durer_option_name((durer_option)option), keys[option]);
        for (v = 0; values[option][v]; v++) {
            assert_string_equal(durer_option_value_name((durer_option)option, v), values[option][v]);
            assert_int_equal(durer_scene_set_option(s, (durer_option)option, v), DURER_OK);
        }
        assert_null(durer_option_value_name((durer_option)option, v));
        assert_null(durer_option_value_name((durer_option)option, -1));
        assert_int_equal(durer_scene_set_option(s, (durer_option)option, v), DURER_ERROR_INVALID_ARGUMENT);
        durer_scene_free(s);
    }
}

/* durer_scene_*_accel_stats: what was built, and bad calls refused. */
static void test_accel_stats(void **state)
{
    durer_scene *s = durer_scene_create();
    const durer_vec3 v[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    const uint32_t idx[6] = {0, 1, 2, 1, 3, 2};
    durer_accel_stats st;
    uint32_t sphere, mesh;
    (void)state;
    assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, &sphere), 0);
    assert_int_equal(durer_scene_add_mesh(s, DURER_ROOT_GROUP, v, 4, idx, 2, DURER_DEFAULT_MATERIAL, &mesh), 0);
    assert_int_equal(durer_scene_group_accel_stats(s, DURER_ROOT_GROUP, &st), DURER_ERROR_NOT_COMMITTED);
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_ACCEL, DURER_ACCEL_BVH), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_scene_group_accel_stats(s, DURER_ROOT_GROUP, &st), DURER_OK);
    assert_int_equal(st.kind, DURER_ACCEL_BVH);
    assert_true(st.nodes >= 1 && st.bytes > 0 && st.cells[0] == 0 && st.references == 0);
    assert_int_equal(durer_scene_object_accel_stats(s, mesh, &st), DURER_OK);
    assert_int_equal(st.kind, DURER_ACCEL_BVH);
    assert_true(st.nodes >= 1 && st.bytes > 0);
    assert_int_equal(durer_scene_object_accel_stats(s, sphere, &st), DURER_OK);
    assert_true(st.kind == DURER_ACCEL_NONE && st.bytes == 0 && st.nodes == 0);
    assert_int_equal(durer_scene_object_accel_stats(s, 99, &st), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_group_accel_stats(s, 99, &st), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_group_accel_stats(s, DURER_ROOT_GROUP, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_object_accel_stats(NULL, mesh, &st), DURER_ERROR_INVALID_ARGUMENT);
    durer_scene_free(s);
}

static void test_materials_and_lights(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_material m;
    durer_material_info mi;
    durer_light_info li;
    uint32_t id;
    (void)state;
    memset(&m, 0, sizeof m);
    m.diffuse = tcol(1, 0.5, 0);
    m.exponent = 3;
    m.ambient = 1;
    assert_int_equal(durer_scene_add_material(s, &m, &id), DURER_OK);
    assert_int_equal(id, 0);
    m.exponent = -1;
    assert_int_equal(durer_scene_add_material(s, &m, &id), DURER_ERROR_INVALID_ARGUMENT);
    m.exponent = 1;
    m.diffuse.g = NAN;
    assert_int_equal(durer_scene_add_material(s, &m, &id), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_material(s, NULL, &id), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_checker(s, NULL, 0, 4, &id), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_checker(s, NULL, 0, 0, &id), DURER_OK);
    assert_int_equal(id, 1);
    assert_int_equal(durer_scene_add_checker(s, NULL, 1, 0, &id),
                     DURER_ERROR_INVALID_ARGUMENT); /* checker of checker */
    assert_int_equal(durer_scene_get_material(s, 0, &mi), DURER_OK);
    assert_int_equal(mi.kind, DURER_MATERIAL_PHONG);
    assert_close(mi.phong.diffuse.g, 0.5, 0, 0);
    assert_int_equal(durer_scene_add_directional_light(s, tv3(0, 0, 0), tcol(1, 1, 1), NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_directional_light(s, tv3(0, 0, -2), tcol(1, 1, 1), &id), DURER_OK);
    assert_int_equal(durer_scene_add_point_light(s, tv3(0, 0, 0), tcol(1, 1, 1), 0, 0, 0, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_point_light(s, tv3(0, 0, 0), tcol(1, 1, 1), -1, 1, 0, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_point_light(s, tv3(1, 2, 3), tcol(1, 1, 1), 1, 0, 0, &id), DURER_OK);
    assert_int_equal(durer_scene_light_count(s), 2);
    assert_int_equal(durer_scene_get_light(s, 0, &li), DURER_OK);
    assert_vec_close(li.direction, 0, 0, -1, 0, 0);
    assert_int_equal(durer_scene_get_light(s, 1, &li), DURER_OK);
    assert_int_equal(li.kind, DURER_LIGHT_POINT);
    assert_vec_close(li.position, 1, 2, 3, 0, 0);
    assert_close(durer_scene_get_background(s).r, 0.5, 0, 0); /* default grey */
    assert_close(durer_scene_get_ambient(s).r, 0, 0, 0);
    durer_scene_free(s);
}

static void test_status_strings(void **state)
{
    (void)state;
    assert_string_equal(durer_status_string(DURER_OK), "ok");
    assert_string_equal(durer_status_string(DURER_ERROR_NOT_COMMITTED), "scene not committed");
    assert_string_equal(durer_status_string(DURER_ERROR_UNSUPPORTED), "unsupported");
    assert_string_equal(durer_status_string(-100), "unknown status");
    assert_string_equal(durer_version(), DURER_VERSION_STRING);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_primitives), cmocka_unit_test(test_dense_ids),
        cmocka_unit_test(test_lifecycle),      cmocka_unit_test(test_bad_rays),
        cmocka_unit_test(test_options),        cmocka_unit_test(test_materials_and_lights),
        cmocka_unit_test(test_status_strings), cmocka_unit_test(test_option_ranges),
        cmocka_unit_test(test_names), cmocka_unit_test(test_option_names),          cmocka_unit_test(test_accel_stats),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
