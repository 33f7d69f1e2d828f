/* test_misuse.c -- the API used wrongly: each misuse has the status code
 * durer.h documents, leaves the scene as it was, and crashes nothing.
 *
 *  - NULL scene: every call returns DURER_ERROR_INVALID_ARGUMENT (or does
 *    nothing / returns 0 where it returns no status).
 *  - Building (add_*, set_*, load*, commit) after commit: DURER_ERROR_COMMITTED,
 *    with a message, and nothing added.  A second commit is one of them.
 *  - Queries (cast, occluded, render, bounds) before commit:
 *    DURER_ERROR_NOT_COMMITTED.
 *  - Rays with a zero or non-finite direction, a non-finite origin, NaN
 *    bounds or tmin > tmax: DURER_ERROR_INVALID_ARGUMENT.  tmin == tmax is
 *    a valid, empty range (a miss). */
#include "testutil.h"

static const durer_vec3 *tri_vertices(void)
{
    static durer_vec3 v[4];
    v[0] = tv3(0, 0, 0);
    v[1] = tv3(1, 0, 0);
    v[2] = tv3(1, 1, 0);
    v[3] = tv3(0, 1, 0);
    return v;
}

/* ------------------------------------------------- every building call */

/* One building call with valid arguments; group 1 and material 0 exist in
 * the scenes it is given (see fixture()). */
typedef int (*build_fn)(durer_scene *s);

static int b_material(durer_scene *s)
{
    durer_material m;
    memset(&m, 0, sizeof m);
    m.diffuse = tcol(1, 1, 1);
    return durer_scene_add_material(s, &m, NULL);
}
static int b_checker(durer_scene *s) { return durer_scene_add_checker(s, NULL, 0, 0, NULL); }
static int b_directional(durer_scene *s)
{
    return durer_scene_add_directional_light(s, tv3(0, 0, -1), tcol(1, 1, 1), NULL);
}
static int b_point(durer_scene *s)
{
    return durer_scene_add_point_light(s, tv3(0, 0, 5), tcol(1, 1, 1), 1, 0, 0, NULL);
}
static int b_background(durer_scene *s) { return durer_scene_set_background(s, tcol(0, 0, 0)); }
static int b_ambient(durer_scene *s) { return durer_scene_set_ambient(s, tcol(0.1, 0.1, 0.1)); }
static int b_camera(durer_scene *s)
{
    durer_camera c;
    memset(&c, 0, sizeof c);
    c.kind = DURER_CAMERA_PERSPECTIVE;
    c.position = tv3(0, 0, 5);
    c.direction = tv3(0, 0, -1);
    c.up = tv3(0, 1, 0);
    c.fov_degrees = 40;
    return durer_scene_set_camera(s, &c);
}
static int b_option(durer_scene *s) { return durer_scene_set_option(s, DURER_OPTION_ACCEL, DURER_ACCEL_NONE); }
static int b_group(durer_scene *s) { return durer_scene_add_group(s, NULL); }
static int b_sphere(durer_scene *s) { return durer_scene_add_sphere(s, 0, tv3(0, 0, 0), 1, 0, NULL); }
static int b_plane(durer_scene *s) { return durer_scene_add_plane(s, 0, tv3(0, 1, 0), -1, 0, NULL); }
static int b_box(durer_scene *s) { return durer_scene_add_box(s, 0, tv3(0, 0, 0), tv3(1, 1, 1), 0, NULL); }
static int b_triangle(durer_scene *s)
{
    const durer_vec3 *v = tri_vertices();
    return durer_scene_add_triangle(s, 0, v[0], v[1], v[2], 0, NULL);
}
static int b_polygon(durer_scene *s) { return durer_scene_add_polygon(s, 0, tri_vertices(), 4, 0, NULL); }
static int b_mesh(durer_scene *s)
{
    static const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    return durer_scene_add_mesh(s, 0, tri_vertices(), 4, idx, 2, 0, NULL);
}
static int b_instance(durer_scene *s)
{
    double m[16];
    tidentity(m);
    return durer_scene_add_instance(s, 0, 1, m, NULL);
}
static int b_csg(durer_scene *s) { return durer_scene_add_csg(s, 0, DURER_CSG_UNION, 1, NULL); }
static int b_load_memory(durer_scene *s)
{
    static const char text[] = "Group { numObjects 1 Sphere { center 0 0 0 radius 1 } }";
    return durer_scene_load_memory(s, text, sizeof text - 1, "misuse.txt", NULL);
}
static int b_load_obj_memory(durer_scene *s)
{
    static const char text[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    return durer_scene_load_obj_memory(s, 0, text, sizeof text - 1, "misuse.obj", DURER_DEFAULT_MATERIAL, NULL);
}
static int b_load(durer_scene *s) { return durer_scene_load(s, DURER_SOURCE_DIR "/tests/bad/valid.txt"); }
static int b_load_obj(durer_scene *s)
{
    return durer_scene_load_obj(s, 0, DURER_SOURCE_DIR "/tests/bad/valid.obj", DURER_DEFAULT_MATERIAL, NULL);
}
static int b_commit(durer_scene *s) { return durer_scene_commit(s); }

static const struct {
    const char *name;
    build_fn fn;
} building[] = {
    {"add_material", b_material},
    {"add_checker", b_checker},
    {"add_directional_light", b_directional},
    {"add_point_light", b_point},
    {"set_background", b_background},
    {"set_ambient", b_ambient},
    {"set_camera", b_camera},
    {"set_option", b_option},
    {"add_group", b_group},
    {"add_sphere", b_sphere},
    {"add_plane", b_plane},
    {"add_box", b_box},
    {"add_triangle", b_triangle},
    {"add_polygon", b_polygon},
    {"add_mesh", b_mesh},
    {"add_instance", b_instance},
    {"add_csg", b_csg},
    {"load_memory", b_load_memory},
    {"load_obj_memory", b_load_obj_memory},
    {"load", b_load},
    {"load_obj", b_load_obj},
    {"commit", b_commit},
};
#define BUILDING (sizeof building / sizeof building[0])

/* A scene with material 0, a sphere in the root and group 1 holding two
 * spheres (so that it can be instanced or be a CSG's children). */
static durer_scene *fixture(int commit)
{
    durer_scene *s = durer_scene_create();
    uint32_t g;
    assert_non_null(s);
    assert_int_equal(b_material(s), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(0, 0, 0), 1, 0, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(g, 1);
    assert_int_equal(durer_scene_add_sphere(s, 1, tv3(5, 0, 0), 1, 0, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, 1, tv3(5, 1, 0), 1, 0, NULL), DURER_OK);
    if (commit) assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

/* Everything a building call could have changed. */
typedef struct counts {
    size_t objects, groups, instances, materials, lights, root_members;
    durer_color background;
} counts;
static counts counts_of(const durer_scene *s)
{
    counts c;
    c.objects = durer_scene_object_count(s);
    c.groups = durer_scene_group_count(s);
    c.instances = durer_scene_instance_count(s);
    c.materials = durer_scene_material_count(s);
    c.lights = durer_scene_light_count(s);
    c.root_members = durer_scene_group_size(s, DURER_ROOT_GROUP);
    c.background = durer_scene_get_background(s);
    return c;
}

static void test_null_scene_is_invalid_for_every_building_call(void **state)
{
    size_t k;
    (void)state;
    for (k = 0; k < BUILDING; k++) {
        int st = building[k].fn(NULL);
        if (st != DURER_ERROR_INVALID_ARGUMENT) print_error("%s(NULL) gave %d\n", building[k].name, st);
        assert_int_equal(st, DURER_ERROR_INVALID_ARGUMENT);
    }
}

static void test_every_building_call_works_on_the_fixture(void **state)
{
    /* The calls above are valid: each succeeds on an uncommitted scene (the
     * loads need an empty one).  Otherwise the COMMITTED test proves nothing. */
    size_t k;
    (void)state;
    for (k = 0; k < BUILDING; k++) {
        durer_scene *s = strncmp(building[k].name, "load", 4) == 0 ? durer_scene_create() : fixture(0);
        int st = building[k].fn(s);
        if (st != DURER_OK) print_error("%s: %d %s\n", building[k].name, st, durer_scene_error(s));
        assert_int_equal(st, DURER_OK);
        durer_scene_free(s);
    }
}

static void test_building_after_commit_is_refused_and_changes_nothing(void **state)
{
    durer_scene *s = fixture(1);
    counts before = counts_of(s), after;
    size_t k;
    (void)state;
    for (k = 0; k < BUILDING; k++) {
        int st = building[k].fn(s);
        if (st != DURER_ERROR_COMMITTED) print_error("%s after commit gave %d\n", building[k].name, st);
        assert_int_equal(st, DURER_ERROR_COMMITTED);
        assert_non_null(strstr(durer_scene_error(s), "committed"));
    }
    after = counts_of(s);
    assert_int_equal(after.objects, before.objects);
    assert_int_equal(after.groups, before.groups);
    assert_int_equal(after.instances, before.instances);
    assert_int_equal(after.materials, before.materials);
    assert_int_equal(after.lights, before.lights);
    assert_int_equal(after.root_members, before.root_members);
    assert_true(after.background.r == before.background.r);
    assert_int_equal(durer_scene_is_committed(s), 1);
    durer_scene_free(s);
}

static void test_double_commit_is_committed_and_the_scene_still_answers(void **state)
{
    durer_scene *s = fixture(1);
    durer_ray r = tray(tv3(0, 0, 5), tv3(0, 0, -1));
    durer_hit h;
    (void)state;
    assert_int_equal(durer_scene_commit(s), DURER_ERROR_COMMITTED);
    assert_int_equal(durer_scene_commit(s), DURER_ERROR_COMMITTED);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 4, 1e-15, 0);
    durer_scene_free(s);
}

/* --------------------------------------------------------------- queries */

static durer_camera camera(void)
{
    durer_camera c;
    memset(&c, 0, sizeof c);
    c.kind = DURER_CAMERA_ORTHOGRAPHIC;
    c.position = tv3(0, 0, 5);
    c.direction = tv3(0, 0, -1);
    c.up = tv3(0, 1, 0);
    c.size = 4;
    return c;
}

static void test_queries_before_commit_are_not_committed(void **state)
{
    durer_scene *s = fixture(0);
    durer_ray r = tray(tv3(0, 0, 5), tv3(0, 0, -1));
    durer_camera c = camera();
    durer_hit h;
    durer_box b;
    float color[3];
    durer_framebuffer fb;
    (void)state;
    memset(&fb, 0, sizeof fb);
    fb.width = fb.height = 1;
    fb.color = color;
    assert_int_equal(durer_cast(s, &r, &h), DURER_ERROR_NOT_COMMITTED);
    assert_int_equal(durer_occluded(s, &r), DURER_ERROR_NOT_COMMITTED);
    assert_int_equal(durer_render(s, &c, NULL, &fb), DURER_ERROR_NOT_COMMITTED);
    assert_int_equal(durer_scene_bounds(s, &b), DURER_ERROR_NOT_COMMITTED);
    assert_int_equal(durer_scene_is_committed(s), 0);
    /* and committing afterwards still works */
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    durer_scene_free(s);
}

static void test_null_arguments_of_queries_and_introspection(void **state)
{
    durer_scene *s = fixture(1);
    durer_ray r = tray(tv3(0, 0, 5), tv3(0, 0, -1)), out;
    durer_camera c = camera();
    durer_hit h;
    durer_box b;
    durer_color col;
    durer_framebuffer fb;
    durer_object_info oi;
    durer_instance_info ii;
    durer_material_info mi;
    durer_light_info li;
    durer_member m;
    (void)state;
    memset(&fb, 0, sizeof fb);
    fb.width = fb.height = 1;
    assert_int_equal(durer_cast(NULL, &r, &h), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_cast(s, NULL, &h), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_cast(s, &r, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_occluded(NULL, &r), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_occluded(s, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_render(NULL, &c, NULL, &fb), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_render(s, NULL, NULL, &fb), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_render(s, &c, NULL, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_bounds(NULL, &b), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_bounds(s, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_int_equal(durer_shade(NULL, &r, &h, 0, &col), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_shade(s, NULL, &h, 0, &col), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_shade(s, &r, NULL, 0, &col), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_shade(s, &r, &h, 0, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_camera_ray(NULL, 4, 4, 0.5, 0.5, &out), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_camera_ray(&c, 4, 4, 0.5, 0.5, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_camera_ray(&c, 0, 4, 0.5, 0.5, &out), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_get_camera(NULL, &c), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_get_camera(s, &c), DURER_ERROR_INVALID_ARGUMENT); /* it has none */
    assert_int_equal(durer_scene_get_object(NULL, 0, &oi), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_get_object(s, 0, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_get_object(s, DURER_INVALID_ID, &oi), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_get_instance(s, 0, &ii), DURER_ERROR_INVALID_ARGUMENT); /* none yet */
    assert_int_equal(durer_scene_get_material(NULL, 0, &mi), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_get_light(s, 0, &li), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_get_member(s, 0, 0, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_get_member(s, 9, 0, &m), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_object_count(NULL), 0);
    assert_int_equal(durer_scene_group_count(NULL), 0);
    assert_int_equal(durer_scene_group_size(NULL, 0), 0);
    assert_int_equal(durer_scene_is_committed(NULL), 0);
    assert_int_equal(durer_scene_memory(NULL), 0);
    assert_int_equal(durer_scene_get_option(NULL, DURER_OPTION_ACCEL), -1);
    assert_non_null(durer_scene_error(NULL));
    durer_scene_set_message_callback(NULL, NULL, NULL); /* no-op */
    durer_render_options_default(NULL);                 /* no-op */
    durer_scene_free(NULL);                             /* no-op */
    durer_scene_free(s);
}

static void test_null_pointers_inside_building_calls(void **state)
{
    durer_scene *s = fixture(0);
    durer_scene *out = (durer_scene *)&out;
    durer_allocator half;
    counts before = counts_of(s);
    (void)state;
    assert_int_equal(durer_scene_create_with(NULL, NULL), DURER_ERROR_INVALID_ARGUMENT);
    memset(&half, 0, sizeof half);
    assert_int_equal(durer_scene_create_with(&half, &out), DURER_ERROR_INVALID_ARGUMENT);
    assert_null(out);
    assert_int_equal(durer_scene_add_material(s, NULL, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_set_camera(s, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_polygon(s, 0, NULL, 4, 0, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_mesh(s, 0, NULL, 4, NULL, 2, 0, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_instance(s, 0, 1, NULL, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_load_obj(s, 0, NULL, 0, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_load_obj_memory(s, 0, NULL, 5, "x.obj", 0, NULL), DURER_ERROR_INVALID_ARGUMENT);
    before.objects = durer_scene_object_count(s);
    assert_int_equal(counts_of(s).objects, before.objects);
    durer_scene_free(s);

    s = durer_scene_create();
    assert_int_equal(durer_scene_load(s, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_load_memory(s, NULL, 5, "x.txt", NULL), DURER_ERROR_INVALID_ARGUMENT);
    /* NULL text of length 0 is the empty file: valid, and empty */
    assert_int_equal(durer_scene_load_memory(s, NULL, 0, "x.txt", NULL), DURER_OK);
    assert_int_equal(durer_scene_object_count(s), 0);
    durer_scene_free(s);
}

static void test_loading_into_a_scene_with_content_is_invalid(void **state)
{
    durer_scene *s = fixture(0);
    (void)state;
    assert_int_equal(b_load_memory(s), DURER_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(durer_scene_error(s), "empty"));
    assert_int_equal(b_load(s), DURER_ERROR_INVALID_ARGUMENT);
    durer_scene_free(s);
}

/* ------------------------------------------------------------------ rays */

static durer_scene *sphere_scene(void)
{
    durer_scene *s = durer_scene_create();
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

static void expect_ray(const durer_scene *s, durer_ray r, int want)
{
    durer_hit h;
    int got = durer_cast(s, &r, &h);
    if (got != want)
        print_error("ray (%g %g %g) + t (%g %g %g), t in (%g, %g]: cast %d, expected %d\n", r.origin.x, r.origin.y,
                    r.origin.z, r.direction.x, r.direction.y, r.direction.z, r.tmin, r.tmax, got, want);
    assert_int_equal(got, want);
    assert_int_equal(durer_occluded(s, &r), want);
}

static void test_bad_rays_are_invalid(void **state)
{
    static const double bad[] = {NAN, INFINITY, -INFINITY};
    durer_scene *s = sphere_scene();
    durer_ray r;
    size_t k;
    int axis;
    (void)state;
    expect_ray(s, tray(tv3(0, 0, 5), tv3(0, 0, 0)), DURER_ERROR_INVALID_ARGUMENT);
    expect_ray(s, tray(tv3(0, 0, 5), tv3(-0.0, 0, -0.0)), DURER_ERROR_INVALID_ARGUMENT);
    for (k = 0; k < 3; k++)
        for (axis = 0; axis < 3; axis++) {
            r = tray(tv3(0, 0, 5), tv3(0, 0, -1));
            if (axis == 0) r.origin.x = bad[k];
            if (axis == 1) r.origin.y = bad[k];
            if (axis == 2) r.origin.z = bad[k];
            expect_ray(s, r, DURER_ERROR_INVALID_ARGUMENT);
            r = tray(tv3(0, 0, 5), tv3(0, 0, -1));
            if (axis == 0) r.direction.x = bad[k];
            if (axis == 1) r.direction.y = bad[k];
            if (axis == 2) r.direction.z = bad[k];
            expect_ray(s, r, DURER_ERROR_INVALID_ARGUMENT);
        }
    r = tray(tv3(0, 0, 5), tv3(0, 0, -1));
    r.tmin = NAN;
    expect_ray(s, r, DURER_ERROR_INVALID_ARGUMENT);
    r.tmin = 0;
    r.tmax = NAN;
    expect_ray(s, r, DURER_ERROR_INVALID_ARGUMENT);
    r.tmin = 2;
    r.tmax = 1;
    expect_ray(s, r, DURER_ERROR_INVALID_ARGUMENT);
    r.tmin = INFINITY;
    r.tmax = -INFINITY;
    expect_ray(s, r, DURER_ERROR_INVALID_ARGUMENT);
    r.tmin = nextafter(4, 5); /* just above tmax = 4 */
    r.tmax = 4;
    expect_ray(s, r, DURER_ERROR_INVALID_ARGUMENT);
    durer_scene_free(s);
}

static void test_empty_and_extreme_ranges_are_valid(void **state)
{
    durer_scene *s = sphere_scene();
    durer_ray r = tray(tv3(0, 0, 5), tv3(0, 0, -1));
    durer_hit h;
    (void)state;
    /* tmin == tmax: the range (t, t] is empty, even where the sphere is */
    r.tmin = r.tmax = 4;
    expect_ray(s, r, DURER_MISS);
    r.tmin = r.tmax = INFINITY;
    expect_ray(s, r, DURER_MISS);
    r.tmin = r.tmax = -INFINITY;
    expect_ray(s, r, DURER_MISS);
    /* the whole line: the near side, at t = 4 */
    r.tmin = -INFINITY;
    r.tmax = INFINITY;
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 4, 1e-15, 0);
    /* (-inf, 0]: only what is behind the origin, and nothing is */
    r.tmax = 0;
    expect_ray(s, r, DURER_MISS);
    durer_scene_free(s);
}

/* Directions of any finite non-zero length are valid.  Within 1e-100 ..
 * 1e100 the hit is exact (t scales inversely with the length); beyond, where
 * the squared length over- or underflows, t may not even fit in a double
 * (4 / 1e-310), so the contract is only: a finite t, or a miss. */
static void test_extreme_direction_lengths(void **state)
{
    static const double lengths[] = {1e-100, 1e-30, 1e30, 1e100};
    static const double beyond[] = {1e-310, 1e-300, 1e-200, 1e200, 1e300, 1.7e308};
    durer_scene *s = sphere_scene();
    durer_ray r = tray(tv3(0, 0, 5), tv3(0, 0, -1));
    durer_hit h;
    size_t k;
    (void)state;
    for (k = 0; k < sizeof lengths / sizeof lengths[0]; k++) {
        r.direction = tv3(0, 0, -lengths[k]);
        assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
        assert_close(h.t, 4 / lengths[k], 1e-12, 0);
        assert_close(h.normal.z, 1, 1e-12, 0);
    }
    for (k = 0; k < sizeof beyond / sizeof beyond[0]; k++) {
        int got;
        r.direction = tv3(0, 0, -beyond[k]);
        got = durer_cast(s, &r, &h);
        assert_true(got == DURER_MISS || (got == DURER_HIT && isfinite(h.t) && h.t > 0));
        assert_int_equal(durer_occluded(s, &r), got);
    }
    durer_scene_free(s);
}

static void test_bad_render_arguments(void **state)
{
    durer_scene *s = sphere_scene();
    durer_camera c = camera(), bad_cam = camera();
    durer_render_options o;
    durer_framebuffer fb;
    float color[4 * 3];
    (void)state;
    memset(&fb, 0, sizeof fb);
    fb.width = fb.height = 2;
    fb.color = color;
    durer_render_options_default(&o);
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_OK);
    o.samples = 0;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    o.samples = -3;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    o.samples = 65;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    o.samples = 1;
    o.threads = -1;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    o.threads = 1;
    o.tmax = NAN;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    o.tmax = 1;
    o.tmin = 2;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    durer_render_options_default(&o);
    fb.width = 0;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    fb.width = -2;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    fb.width = (1 << 20) + 1; /* past the documented side limit, refused before touching fb */
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    fb.width = 2;
    bad_cam.direction = tv3(0, 0, 0);
    assert_int_equal(durer_render(s, &bad_cam, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    bad_cam = camera();
    bad_cam.up = tv3(0, 0, 1); /* parallel to the direction */
    assert_int_equal(durer_render(s, &bad_cam, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    /* no buffer at all is valid: nothing to write */
    fb.color = NULL;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_OK);
    durer_scene_free(s);
}

static void test_status_strings_name_every_code(void **state)
{
    (void)state;
    assert_string_equal(durer_status_string(DURER_OK), "ok");
    assert_string_equal(durer_status_string(DURER_HIT), "hit");
    assert_string_equal(durer_status_string(DURER_ERROR_INVALID_ARGUMENT), "invalid argument");
    assert_string_equal(durer_status_string(DURER_ERROR_OUT_OF_MEMORY), "out of memory");
    assert_string_equal(durer_status_string(DURER_ERROR_NOT_COMMITTED), "scene not committed");
    assert_string_equal(durer_status_string(DURER_ERROR_COMMITTED), "scene already committed");
    assert_string_equal(durer_status_string(DURER_ERROR_PARSE), "parse error");
    assert_string_equal(durer_status_string(DURER_ERROR_IO), "I/O error");
    assert_string_equal(durer_status_string(DURER_ERROR_LIMIT), "limit exceeded");
    assert_string_equal(durer_status_string(DURER_ERROR_UNSUPPORTED), "unsupported");
    assert_string_equal(durer_status_string(-99), "unknown status");
    assert_string_equal(durer_status_string(7), "unknown status");
    assert_string_equal(durer_status_string(-2147483647 - 1), "unknown status");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_null_scene_is_invalid_for_every_building_call),
        cmocka_unit_test(test_every_building_call_works_on_the_fixture),
        cmocka_unit_test(test_building_after_commit_is_refused_and_changes_nothing),
        cmocka_unit_test(test_double_commit_is_committed_and_the_scene_still_answers),
        cmocka_unit_test(test_queries_before_commit_are_not_committed),
        cmocka_unit_test(test_null_arguments_of_queries_and_introspection),
        cmocka_unit_test(test_null_pointers_inside_building_calls),
        cmocka_unit_test(test_loading_into_a_scene_with_content_is_invalid),
        cmocka_unit_test(test_bad_rays_are_invalid),
        cmocka_unit_test(test_empty_and_extreme_ranges_are_valid),
        cmocka_unit_test(test_extreme_direction_lengths),
        cmocka_unit_test(test_bad_render_arguments),
        cmocka_unit_test(test_status_strings_name_every_code),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
