/* Bundles: durer_render traces blocks of neighbouring pixels as one bundle
 * when the scene is a single mesh (accel/bundle.c).  Every hit buffer must
 * equal, to the bit, what durer_cast gives for the pixel's own ray: the
 * independent single-ray walk is the expectation.  Cameras cover bundles
 * whose directions share their signs, bundles straddling a sign change
 * (which fall back), axis-aligned views (zero direction components), an
 * orthographic camera (origins differ), clipped t ranges and tmin < 0
 * (which falls back), and image sizes that leave partial blocks. */
#include "accel_scenes.h"
#include "internals.h"

#include <string.h>

typedef struct buffers {
    double *depth, *normal, *position;
    uint32_t *id;
} buffers;

static durer_camera look(durer_camera_kind kind, durer_vec3 at, durer_vec3 dir, durer_vec3 up)
{
    durer_camera c;
    memset(&c, 0, sizeof c);
    c.kind = kind;
    c.position = at;
    c.direction = dir;
    c.up = up;
    c.fov_degrees = 50;
    c.size = 0.9;
    return c;
}

/* Render w x h with the given t range and compare every pixel with
 * durer_cast; returns the number of pixels hit. */
static int render_matches_cast(durer_scene *s, const durer_camera *cam, int w, int h, double tmin, double tmax)
{
    durer_framebuffer fb;
    durer_render_options o;
    size_t n = (size_t)w * h, k;
    int x, y, hits = 0;
    memset(&fb, 0, sizeof fb);
    fb.width = w;
    fb.height = h;
    fb.depth = (double *)malloc(n * sizeof *fb.depth);
    fb.normal = (double *)malloc(3 * n * sizeof *fb.normal);
    fb.position = (double *)malloc(3 * n * sizeof *fb.position);
    fb.object_id = (uint32_t *)malloc(n * sizeof *fb.object_id);
    durer_render_options_default(&o);
    o.threads = 1;
    o.tmin = tmin;
    o.tmax = tmax;
    assert_int_equal(durer_render(s, cam, &o, &fb), DURER_OK);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            durer_ray r;
            durer_hit hit;
            int got;
            k = (size_t)y * w + x;
            assert_int_equal(durer_camera_ray(cam, w, h, x + 0.5, y + 0.5, &r), DURER_OK);
            if (!isnan(tmin)) r.tmin = tmin;
            r.tmax = tmax;
            got = durer_cast(s, &r, &hit) == DURER_HIT;
            hits += got;
            if (!got) {
                assert_true(isinf(fb.depth[k]));
                assert_int_equal(fb.object_id[k], DURER_INVALID_ID);
                continue;
            }
            if (fb.depth[k] != hit.t || fb.normal[3 * k] != hit.normal.x || fb.normal[3 * k + 1] != hit.normal.y ||
                fb.normal[3 * k + 2] != hit.normal.z || fb.position[3 * k] != hit.point.x ||
                fb.position[3 * k + 2] != hit.point.z || fb.object_id[k] != hit.object_id)
                fail_msg("pixel (%d, %d): render t %.17g, cast t %.17g", x, y, fb.depth[k], hit.t);
        }
    free(fb.depth);
    free(fb.normal);
    free(fb.position);
    free(fb.object_id);
    return hits;
}

static durer_scene *field_scene(int n, double noise)
{
    durer_scene *s = durer_scene_create();
    add_height_field(s, DURER_ROOT_GROUP, n, 1, noise, 5);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_scene_object_accel(s, 0), DURER_ACCEL_BVH);
    return s;
}

static void test_perspective_views_match(void **state)
{
    durer_scene *s = field_scene(24, 0.2);
    durer_camera c = look(DURER_CAMERA_PERSPECTIVE, tv3(1.2, -0.3, 0.8), tv3(-0.7, 0.8, -0.8), tv3(0, 0, 1));
    (void)state;
    /* 67 x 45: blocks cut at the right and bottom edges */
    assert_true(render_matches_cast(s, &c, 67, 45, NAN, INFINITY) > 500);
    /* looking straight down: directions change sign mid-image, the centre
     * column and row have zero components */
    c = look(DURER_CAMERA_PERSPECTIVE, tv3(0.5, 0.5, 1.2), tv3(0, 0, -1), tv3(0, 1, 0));
    assert_true(render_matches_cast(s, &c, 64, 64, NAN, INFINITY) > 2000);
    durer_scene_free(s);
}

/* A flat field: every leaf box is flat (z from 0 to 0) and every hit lies on
 * its planes, where the bundle's and each ray's box tests must keep it. */
static void test_flat_field_matches(void **state)
{
    durer_scene *s = field_scene(24, 0);
    durer_camera c = look(DURER_CAMERA_PERSPECTIVE, tv3(0.3, 0.2, 0.9), tv3(0.3, 0.4, -0.8), tv3(0, 0, 1));
    (void)state;
    assert_true(render_matches_cast(s, &c, 64, 48, NAN, INFINITY) > 1500);
    durer_scene_free(s);
}

static void test_orthographic_and_clipped_match(void **state)
{
    durer_scene *s = field_scene(30, 0.3);
    durer_camera c = look(DURER_CAMERA_ORTHOGRAPHIC, tv3(0.5, 0.5, 3), tv3(0.2, 0.1, -1), tv3(0, 1, 0));
    int all, clipped;
    (void)state;
    all = render_matches_cast(s, &c, 48, 40, NAN, INFINITY);
    assert_true(all > 400);
    /* a t range that cuts the field: some pixels lose their hit */
    clipped = render_matches_cast(s, &c, 48, 40, 2.95, 3.02);
    assert_true(clipped > 0 && clipped < all);
    assert_int_equal(render_matches_cast(s, &c, 48, 40, -INFINITY, INFINITY), all);
    durer_scene_free(s);
}

/* The course's bunny, seen from several sides. */
static void test_bunny_views_match(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_box b;
    uint32_t id;
    int side;
    (void)state;
    assert_int_equal(
        durer_scene_load_obj(s, DURER_ROOT_GROUP, test_data(COURSE_DIR "/bunny_1k.obj"), DURER_DEFAULT_MATERIAL, &id),
        DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_scene_bounds(s, &b), DURER_OK);
    for (side = 0; side < 4; side++) {
        durer_vec3 c = tv3((b.min.x + b.max.x) / 2, (b.min.y + b.max.y) / 2, (b.min.z + b.max.z) / 2), d;
        double r = b.max.x - b.min.x + b.max.y - b.min.y, a = 1.57079632679 * side + 0.3;
        durer_camera cam;
        d = tv3(-cos(a), -0.3, -sin(a));
        cam = look(DURER_CAMERA_PERSPECTIVE, tv3(c.x - r * d.x, c.y - r * d.y, c.z - r * d.z), d, tv3(0, 1, 0));
        assert_true(render_matches_cast(s, &cam, 40, 40, NAN, INFINITY) > 100);
    }
    durer_scene_free(s);
}

/* A root with no structure over every kind of member (spheres, boxes,
 * triangles, polygons, planes, a mesh, CSG, instances of instances):
 * bundles cull the members no ray of theirs meets (dr_none_bundle), and
 * the rest go ray by ray; seen from inside the scene and from outside,
 * perspective and orthographic, under each transform method. */
static void test_unstructured_root_matches(void **state)
{
    static const int transforms[] = {DURER_TRANSFORM_UNNORMALIZED, DURER_TRANSFORM_WORLD_SPACE};
    int t;
    (void)state;
    for (t = 0; t < 2; t++) {
        durer_scene *s = durer_scene_create();
        durer_camera c;
        assert_int_equal(durer_scene_set_option(s, DURER_OPTION_ACCEL, DURER_ACCEL_NONE), DURER_OK);
        assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRANSFORM_METHOD, transforms[t]), DURER_OK);
        build_mixed(s, 11, 12, 1);
        assert_int_equal(durer_scene_commit(s), DURER_OK);
        assert_int_equal(durer_scene_group_accel(s, DURER_ROOT_GROUP), DURER_ACCEL_NONE);
        c = look(DURER_CAMERA_PERSPECTIVE, tv3(0.3, 0.2, 30), tv3(0, 0, -1), tv3(0, 1, 0));
        c.fov_degrees = 45;
        assert_true(render_matches_cast(s, &c, 61, 53, NAN, INFINITY) > 300);
        c = look(DURER_CAMERA_PERSPECTIVE, tv3(0.5, -0.5, 0.25), tv3(0.6, 0.7, -0.3), tv3(0, 0, 1));
        c.fov_degrees = 120; /* from inside, directions of every sign */
        assert_true(render_matches_cast(s, &c, 48, 48, NAN, INFINITY) > 300);
        c = look(DURER_CAMERA_ORTHOGRAPHIC, tv3(0, 0, 20), tv3(0.1, -0.2, -1), tv3(0, 1, 0));
        c.size = 24;
        assert_true(render_matches_cast(s, &c, 50, 50, NAN, INFINITY) > 300);
        assert_true(render_matches_cast(s, &c, 50, 50, 15, 25) > 0); /* a t range that cuts the scene */
        durer_scene_free(s);
    }
}

/* A mesh hit that a bundle finds carries every id fresh: the hit it starts
 * from may hold an earlier hit's fields (the fuzzer found a stale
 * world_copy sent on to world.c, in a scene that has no world copies). */
static void test_mesh_bundle_sets_every_id(void **state)
{
    durer_scene *s = durer_scene_create();
    dr_ray r[2];
    dr_hit h[2];
    double tmin[2] = {0, 0}, tmax[2] = {INFINITY, INFINITY};
    int found[2] = {0, 0}, i;
    uint32_t mesh;
    (void)state;
    mesh = add_height_field(s, DURER_ROOT_GROUP, 16, 2, 0.3, 3);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_scene_object_accel(s, mesh), DURER_ACCEL_BVH);
    for (i = 0; i < 2; i++) {
        dr_ray_setup(&r[i], tv3(0.5 + 0.7 * i, 0.7, 5), tv3(0.01, 0.02, -1));
        memset(&h[i], 0, sizeof h[i]); /* an earlier hit's: copy 0, instance 0, object 0 */
        h[i].object = 12345;
    }
    assert_int_equal(dr_mesh_bundle(s, mesh, 3, r, tmin, tmax, h, found), 1);
    for (i = 0; i < 2; i++) {
        assert_int_equal(found[i], 1);
        assert_int_equal(h[i].object, mesh);
        assert_int_equal(h[i].instance, DURER_INVALID_ID);
        assert_int_equal(h[i].world_copy, DURER_INVALID_ID);
    }
    durer_scene_free(s);
}

/* A root of few members (so no structure) whose meshes have BVHs, at the
 * root and within instances: the bundles walk each mesh's BVH once for
 * their rays (dr_mesh_bundle). */
static void test_meshes_in_unstructured_root_match(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_camera c;
    double m[16] = {0.8, -0.3, 0.1, 1.5, 0.3, 0.9, 0.2, -0.5, -0.1, -0.2, 1.1, 0.4, 0, 0, 0, 1};
    uint32_t sub, id, mesh;
    (void)state;
    mesh = add_height_field(s, DURER_ROOT_GROUP, 16, 2, 0.3, 3);
    assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(1, 1, 0.8), 0.3, DURER_DEFAULT_MATERIAL, &id), 0);
    assert_int_equal(durer_scene_add_group(s, &sub), 0);
    add_height_field(s, sub, 10, 1, 0.5, 4);
    assert_int_equal(durer_scene_add_sphere(s, sub, tv3(0.5, 0.5, 0.5), 0.2, DURER_DEFAULT_MATERIAL, &id), 0);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, sub, m, &id), 0);
    m[3] = -0.5;
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, sub, m, &id), 0);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_scene_group_accel(s, DURER_ROOT_GROUP), DURER_ACCEL_NONE);
    assert_int_equal(durer_scene_object_accel(s, mesh), DURER_ACCEL_BVH);
    c = look(DURER_CAMERA_PERSPECTIVE, tv3(1, -2.5, 2.5), tv3(0, 1, -0.9), tv3(0, 0, 1));
    assert_true(render_matches_cast(s, &c, 57, 47, NAN, INFINITY) > 400);
    assert_true(render_matches_cast(s, &c, 57, 47, 3.3, 4.0) > 50); /* clipped: some rays lose their hit */
    c = look(DURER_CAMERA_PERSPECTIVE, tv3(1, 1, 3), tv3(0.05, 0.02, -1), tv3(0, 1, 0));
    assert_true(render_matches_cast(s, &c, 40, 40, NAN, INFINITY) > 500);
    c = look(DURER_CAMERA_ORTHOGRAPHIC, tv3(1, 1, 3), tv3(0.1, 0.2, -1), tv3(0, 1, 0));
    c.size = 3;
    assert_true(render_matches_cast(s, &c, 40, 40, NAN, INFINITY) > 500);
    durer_scene_free(s);
}

/* A bundle's rays reuse the set-up of the ray before when the direction
 * is the same, to the bit: a zero of the other sign is another direction
 * (1/d is -inf, not +inf). */
static void test_setup_reuse_keeps_zero_signs(void **state)
{
    dr_ray a, b;
    (void)state;
    dr_ray_setup(&a, tv3(1, 2, 3), tv3(0.0, 0.6, -0.8));
    dr_ray_setup_after(&b, tv3(4, 5, 6), tv3(0.0, 0.6, -0.8), &a);
    assert_true(b.o.x == 4 && b.o.y == 5 && b.o.z == 6 && b.oerr.x == 0 && b.oerr.y == 0 && b.oerr.z == 0);
    assert_true(b.inv_d.x == INFINITY && b.inv_d.y == 1 / 0.6 && b.inv_d.z == 1 / -0.8 && b.kz == 2);
    dr_ray_setup_after(&b, tv3(4, 5, 6), tv3(-0.0, 0.6, -0.8), &a);
    assert_true(b.inv_d.x == -INFINITY);
    dr_ray_setup_after(&b, tv3(4, 5, 6), tv3(0.6, 0.0, -0.8), &a);
    assert_true(b.inv_d.x == 1 / 0.6 && b.inv_d.y == INFINITY);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_perspective_views_match),
        cmocka_unit_test(test_flat_field_matches),
        cmocka_unit_test(test_orthographic_and_clipped_match),
        cmocka_unit_test(test_bunny_views_match),
        cmocka_unit_test(test_unstructured_root_matches),
        cmocka_unit_test(test_setup_reuse_keeps_zero_signs),
        cmocka_unit_test(test_mesh_bundle_sets_every_id),
        cmocka_unit_test(test_meshes_in_unstructured_root_match),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
