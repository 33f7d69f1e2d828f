/* Bundles: durer_render traces blocks of neighbouring pixels as one bundle
 * when the scene is a single mesh (accel/bundle.c).  Every hit buffer must
 * equal, to the bit, what durer_cast gives for the pixel's own ray: the
 * independent single-ray walk is the expectation.  Cameras cover bundles
 * whose directions share their signs, bundles straddling a sign change
 * (which fall back), axis-aligned views (zero direction components), an
 * orthographic camera (origins differ), clipped t ranges and tmin < 0
 * (bundles of their own), and image sizes that leave partial blocks. */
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

/* n spheres side by side (touching and overlapping: ties and near misses
 * between members), a plane, a box, a triangle and an instance of a group
 * of a sphere and a mesh: n + 5 members at the root. */
static void few_members(durer_scene *s, int n)
{
    static const uint32_t tri[] = {0, 1, 2, 0, 2, 3};
    durer_vec3 quad[4];
    double m[16];
    uint32_t g;
    int k;
    for (k = 0; k < n; k++)
        assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(-8 + 1.6 * k, 0.4 * (k % 3), 2), 0.8 + 0.1 * (k % 2),
                                                DURER_DEFAULT_MATERIAL, NULL),
                         DURER_OK);
    assert_int_equal(durer_scene_add_plane(s, DURER_ROOT_GROUP, tv3(0, 1, 0.2), -3, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_box(s, DURER_ROOT_GROUP, tv3(-2, 2, -1), tv3(1, 4, 1), DURER_DEFAULT_MATERIAL, NULL),
                     DURER_OK);
    assert_int_equal(durer_scene_add_triangle(s, DURER_ROOT_GROUP, tv3(3, -2, 0), tv3(7, -2, 0), tv3(5, 3, 1),
                                              DURER_DEFAULT_MATERIAL, NULL),
                     DURER_OK);
    quad[0] = tv3(-1, -1, 0);
    quad[1] = tv3(1, -1, 0);
    quad[2] = tv3(1, 1, 0.3);
    quad[3] = tv3(-1, 1, 0.3);
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_mesh(s, g, quad, 4, tri, 2, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, g, tv3(0, 0, 0.5), 0.4, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    tidentity(m);
    m[0] = 2.5;
    m[1] = 0.4;
    m[3] = -5;
    m[7] = 5;
    m[5] = 1.5;
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_OK);
}

/* A root of few members under a structure (a BVH, a grid, the automatic
 * rule's choice over nine; and the world-space copies' root) is looped
 * over by bundles as if it had none (dr_none_bundle_takes): every
 * structure answers as the loop does. */
static void test_structured_root_of_few_matches(void **state)
{
    static const int accels[] = {DURER_ACCEL_BVH, DURER_ACCEL_GRID, DURER_ACCEL_AUTO};
    int a, n;
    (void)state;
    for (a = 0; a < 6; a++)
        for (n = 4; n <= 11; n += 7) {
            durer_scene *s = durer_scene_create();
            durer_camera c;
            assert_int_equal(durer_scene_set_option(s, DURER_OPTION_ACCEL, accels[a % 3]), DURER_OK);
            if (a >= 3) /* the world-space copies' root */
                assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRANSFORM_METHOD, DURER_TRANSFORM_WORLD_SPACE),
                                 DURER_OK);
            few_members(s, n);
            assert_int_equal(durer_scene_commit(s), DURER_OK);
            assert_true(dr_none_bundle_takes(dr_world_root(s)));
            assert_true(accels[a % 3] == DURER_ACCEL_AUTO ||
                        durer_scene_group_accel(s, DURER_ROOT_GROUP) == accels[a % 3]);
            c = look(DURER_CAMERA_PERSPECTIVE, tv3(0.3, 0.2, 30), tv3(0, 0, -1), tv3(0, 1, 0));
            c.fov_degrees = 45;
            assert_true(render_matches_cast(s, &c, 61, 53, NAN, INFINITY) > 300);
            c = look(DURER_CAMERA_ORTHOGRAPHIC, tv3(0, 0, 20), tv3(0.1, -0.2, -1), tv3(0, 1, 0));
            c.size = 24;
            assert_true(render_matches_cast(s, &c, 50, 50, NAN, INFINITY) > 300);
            durer_scene_free(s);
        }
}

/* Instances nested six deep, past the depth to which bundles walk the
 * children as bundles (bundle_none.c): each level a group of a box, a
 * sphere and the next level's instance (rotated, scaled, moved), the last
 * a mesh.  The deepest levels are still mapped in for a bundle's rays
 * together (their origins or directions shared), their children walked ray
 * by ray; every pixel is durer_cast's, perspective and orthographic. */
static void test_deep_instances_match(void **state)
{
    static const uint32_t tri[] = {0, 1, 2, 0, 2, 3};
    durer_vec3 quad[4];
    uint32_t g[7];
    uint32_t mesh;
    int k, x, y, deepest = 0;
    durer_scene *s = durer_scene_create();
    durer_camera c;
    (void)state;
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_ACCEL, DURER_ACCEL_NONE), DURER_OK);
    g[0] = DURER_ROOT_GROUP;
    for (k = 1; k < 7; k++) assert_int_equal(durer_scene_add_group(s, &g[k]), DURER_OK);
    quad[0] = tv3(-3, -3, 0);
    quad[1] = tv3(3, -3, 0);
    quad[2] = tv3(3, 3, 0.9);
    quad[3] = tv3(-3, 3, 0.9);
    assert_int_equal(durer_scene_add_mesh(s, g[6], quad, 4, tri, 2, DURER_DEFAULT_MATERIAL, &mesh), DURER_OK);
    for (k = 0; k < 6; k++) {
        double m[16], a = 0.3 + 0.2 * k;
        tidentity(m);
        m[0] = 0.9 * cos(a);
        m[1] = -0.9 * sin(a);
        m[4] = 0.9 * sin(a);
        m[5] = 0.9 * cos(a);
        m[10] = 1.1;
        m[3] = 0.4;
        m[7] = -0.3;
        m[11] = 0.2;
        assert_int_equal(durer_scene_add_box(s, g[k], tv3(2, -3, -1), tv3(3, -2, 0), DURER_DEFAULT_MATERIAL, NULL),
                         DURER_OK);
        assert_int_equal(durer_scene_add_sphere(s, g[k], tv3(-2.5, 2, 0), 0.6, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
        assert_int_equal(durer_scene_add_instance(s, g[k], g[k + 1], m, NULL), DURER_OK);
    }
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    c = look(DURER_CAMERA_PERSPECTIVE, tv3(0.3, 0.2, 9), tv3(0, 0, -1), tv3(0, 1, 0));
    c.fov_degrees = 60;
    for (y = 0; y < 53; y++) /* the deepest level is seen */
        for (x = 0; x < 61; x++) {
            durer_ray r;
            durer_hit h;
            assert_int_equal(durer_camera_ray(&c, 61, 53, x + 0.5, y + 0.5, &r), DURER_OK);
            deepest += durer_cast(s, &r, &h) == DURER_HIT && h.object_id == mesh;
        }
    print_message("deep: %d\n", deepest);
    assert_true(deepest > 100);
    assert_true(render_matches_cast(s, &c, 61, 53, NAN, INFINITY) > 500);
    c = look(DURER_CAMERA_ORTHOGRAPHIC, tv3(0, 0, 20), tv3(0.1, -0.2, -1), tv3(0, 1, 0));
    c.size = 12;
    assert_true(render_matches_cast(s, &c, 50, 50, NAN, INFINITY) > 300);
    durer_scene_free(s);
}

/* The sphere's bundle kernel (dr_sphere_bundle) against its one-ray
 * kernel, ray by ray, on rays it shares work between: runs of rays from one
 * origin on the sphere (inward, outward, near tangent; tmin 0, where
 * roots_ahead decides which roots lie ahead), the same origin with another
 * origin error, tmin just short of the exit and -inf, directions of any binade and ones
 * sphere_roots scales (2^+-600); the stable roots two rays at a time
 * (roots_stable2) and alone, and the textbook's. */
static void test_sphere_bundle_matches_kernel(void **state)
{
    static const double radius[3] = {1, 1e-2, 30};
    static const durer_vec3 centre[3] = {{0, 0, 0}, {1e3, 2, 3}, {-5, 40, 1}};
    int k, taken = 0, near = 0;
    (void)state;
    for (k = 0; k < 6; k++) { /* three spheres, by the stable roots and the textbook's */
        durer_scene *s = durer_scene_create();
        uint32_t id;
        dr_ray r[DR_BUNDLE_MAX];
        dr_hit h[DR_BUNDLE_MAX];
        double tmin[DR_BUNDLE_MAX], tmax[DR_BUNDLE_MAX];
        uint64_t hits, all = ~(uint64_t)0 >> (k % 2); /* 63 rays: one goes without a pair */
        int i;
        if (k >= 3)
            assert_int_equal(durer_scene_set_option(s, DURER_OPTION_SPHERE_METHOD, DURER_SPHERE_TEXTBOOK), DURER_OK);
        assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, centre[k % 3], radius[k % 3], DURER_DEFAULT_MATERIAL, &id),
                         DURER_OK);
        assert_int_equal(durer_scene_commit(s), DURER_OK);
        for (i = 0; i < DR_BUNDLE_MAX; i++) {
            int o = i / 8, j = i % 8; /* eight origins, eight rays from each */
            double a = 0.7 * o + 0.3, b = 1.1 * o - 2;
            durer_vec3 u = tv3(cos(a) * cos(b), sin(a) * cos(b), sin(b)), v = tv3(-sin(a), cos(a), 0), d;
            durer_vec3 p = tv3(centre[k % 3].x + radius[k % 3] * u.x, centre[k % 3].y + radius[k % 3] * u.y, centre[k % 3].z + radius[k % 3] * u.z);
            double lean = j < 3 || j == 5 ? -1 : j < 6 ? 1 : 1e-9 * (j == 6 ? 1 : -1); /* in, out, near tangent */
            d = tv3(v.x + lean * u.x + 0.1 * j, v.y + lean * u.y, v.z + lean * u.z - 0.05 * j);
            d = tv3(d.x * ldexp(1, (i * 7) % 9 - 4), d.y * ldexp(1, (i * 7) % 9 - 4), d.z * ldexp(1, (i * 7) % 9 - 4));
            if (i == 13 || i == 42) d = tv3(ldexp(d.x, 600), ldexp(d.y, 600), ldexp(d.z, 600));
            if (i == 14 || i == 43) d = tv3(ldexp(d.x, -600), ldexp(d.y, -600), ldexp(d.z, -600));
            dr_ray_setup(&r[i], p, d);
            if (j % 2) r[i].oerr = tv3(radius[k % 3] * 1e-9, radius[k % 3] * 3e-9, 0); /* one origin, another error */
            tmin[i] = j == 7 ? -INFINITY : 0;
            tmax[i] = INFINITY;
            memset(&h[i], 0, sizeof h[i]);
            if (j == 5) { /* tmin just short of the exit: roots_ahead decides there */
                dr_hit exit;
                assert_true(dr_shape_ops_of(DURER_OBJECT_SPHERE)->intersect(s, &s->objects[id], &r[i], 0, INFINITY, &exit));
                tmin[i] = exit.t * (1 - 0x1p-50);
            }
        }
        assert_int_equal(dr_sphere_bundle(s, &s->objects[id], all, r, tmin, tmax, h, &hits), 1);
        for (i = 0; i < DR_BUNDLE_MAX - (k % 2); i++) {
            dr_hit want;
            int got = (int)(hits >> i & 1);
            memset(&want, 0, sizeof want);
            assert_int_equal(got, s->objects[id].type == DURER_OBJECT_SPHERE &&
                                      dr_shape_ops_of(DURER_OBJECT_SPHERE)->intersect(s, &s->objects[id], &r[i], tmin[i],
                                                                                      tmax[i], &want));
            if (!got) continue;
            taken++;
            near += want.t < 1e-6 * radius[k % 3] * radius[k % 3];
            assert_memory_equal(&h[i].t, &want.t, sizeof want.t);
            assert_memory_equal(&h[i].n, &want.n, sizeof want.n);
            assert_true(h[i].u == 0 && h[i].v == 0 && h[i].prim == 0);
        }
        durer_scene_free(s);
    }
    assert_true(taken > 60 && near > 0); /* hits at the origin's own sphere too */
}

/* The plane's bundle kernel (dr_plane_bundle) against its one-ray kernel:
 * runs of rays from one origin (on the plane, above it, below it), the same
 * origin with another origin error, tmin 0, just short of the hit and
 * -inf, rays along the plane (n.d = 0) and nearly so. */
static void test_plane_bundle_matches_kernel(void **state)
{
    static const durer_vec3 normal[2] = {{0, 1, 0}, {0.3, -0.8, 0.5}};
    static const double offset[2] = {-0.5, 40};
    int k, taken = 0, near = 0;
    (void)state;
    for (k = 0; k < 2; k++) {
        durer_scene *s = durer_scene_create();
        uint32_t id;
        dr_ray r[DR_BUNDLE_MAX];
        dr_hit h[DR_BUNDLE_MAX];
        double tmin[DR_BUNDLE_MAX], tmax[DR_BUNDLE_MAX];
        uint64_t hits;
        const dr_plane *pl;
        int i;
        assert_int_equal(durer_scene_add_plane(s, DURER_ROOT_GROUP, normal[k], offset[k], DURER_DEFAULT_MATERIAL, &id),
                         DURER_OK);
        assert_int_equal(durer_scene_commit(s), DURER_OK);
        pl = &s->objects[id].u.plane;
        for (i = 0; i < DR_BUNDLE_MAX; i++) {
            int o = i / 8, j = i % 8; /* eight origins, eight rays from each */
            double side = o % 3 == 0 ? 0 : o % 3 == 1 ? 2.5 : -1.5; /* on, above, below */
            durer_vec3 q = tv3(0.7 * o - 2, 0.3 * o, 1.1 * o - 4), p, d;
            double dist = dr_dot(pl->n, q) - pl->d;
            p = tv3(q.x + (side - dist) * pl->n.x, q.y + (side - dist) * pl->n.y, q.z + (side - dist) * pl->n.z);
            d = tv3(0.4 * j - 1.3, 0.2, 0.9 - 0.1 * o);
            d = dr_sub(d, dr_scale(pl->n, dr_dot(d, pl->n))); /* along the plane, */
            if (j != 6) d = dr_add(d, dr_scale(pl->n, j == 7 ? 1e-12 : j % 2 ? -0.7 : 0.6)); /* or across it */
            if (j == 6 && k == 0) d.y = 0; /* exactly along it */
            dr_ray_setup(&r[i], p, d);
            if (j % 2) r[i].oerr = tv3(1e-9, 3e-9, 2e-9); /* one origin, another error */
            tmin[i] = j == 4 ? -INFINITY : 0;
            tmax[i] = INFINITY;
            memset(&h[i], 0, sizeof h[i]);
            if (j == 5 && side != 0) { /* tmin just short of the hit: the error bound decides */
                dr_hit first;
                if (dr_shape_ops_of(DURER_OBJECT_PLANE)->intersect(s, &s->objects[id], &r[i], 0, INFINITY, &first))
                    tmin[i] = first.t * (1 - 0x1p-48);
            }
        }
        assert_int_equal(dr_plane_bundle(s, &s->objects[id], ~(uint64_t)0, r, tmin, tmax, h, &hits), 1);
        for (i = 0; i < DR_BUNDLE_MAX; i++) {
            dr_hit want;
            int got = (int)(hits >> i & 1);
            memset(&want, 0, sizeof want);
            assert_int_equal(got, dr_shape_ops_of(DURER_OBJECT_PLANE)->intersect(s, &s->objects[id], &r[i], tmin[i],
                                                                                  tmax[i], &want));
            near += !got && tmin[i] > 0;
            if (!got) continue;
            taken++;
            assert_memory_equal(&h[i].t, &want.t, sizeof want.t);
            assert_memory_equal(&h[i].n, &want.n, sizeof want.n);
            assert_true(h[i].u == 0 && h[i].v == 0 && h[i].prim == 0);
        }
        durer_scene_free(s);
    }
    assert_true(taken > 30 && near > 0); /* and hits refused just beyond tmin */
}

/* A closed cube [-1, 1]^3 of 12 triangles (two a face, split along a
 * diagonal), as the course's instanced cubes. */
static uint32_t add_cube(durer_scene *s, uint32_t group)
{
    static const uint32_t tri[36] = {0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1,
                                     2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3};
    durer_vec3 v[8];
    uint32_t id, k;
    for (k = 0; k < 8; k++) v[k] = tv3(k & 4 ? 1 : -1, k & 2 ? 1 : -1, k & 1 ? 1 : -1);
    assert_int_equal(durer_scene_add_mesh(s, group, v, 8, tri, 12, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    return id;
}

/* Rays r[0..n) (each its own tmin, tmax inf) through dr_mesh_bundle on the
 * scene's mesh `mesh`: it must take them as one bundle (`bundled`) or leave
 * them, and every ray's hit must be durer_cast's on the same ray. */
static void mesh_bundle_matches_cast(durer_scene *s, uint32_t mesh, const durer_ray *rays, int n, int bundled)
{
    dr_ray r[DR_BUNDLE_MAX];
    dr_hit h[DR_BUNDLE_MAX];
    double tmin[DR_BUNDLE_MAX], tmax[DR_BUNDLE_MAX];
    int found[DR_BUNDLE_MAX], i, took;
    memset(h, 0, sizeof h);
    for (i = 0; i < n; i++) {
        dr_ray_setup(&r[i], rays[i].origin, rays[i].direction);
        tmin[i] = rays[i].tmin;
        tmax[i] = INFINITY;
        found[i] = 0;
    }
    took = dr_mesh_bundle(s, mesh, n < 64 ? ((uint64_t)1 << n) - 1 : ~(uint64_t)0, r, tmin, tmax, h, found);
    if (bundled) assert_int_equal(took, 1);
    if (!took) return;
    for (i = 0; i < n; i++) {
        durer_ray q = rays[i];
        durer_hit hit;
        int got;
        q.tmax = INFINITY;
        got = durer_cast(s, &q, &hit) == DURER_HIT;
        if (got != found[i] || (got && (h[i].t != hit.t || h[i].prim != hit.primitive_index)))
            fail_msg("ray %d (tmin %g): bundle %d t %.17g, cast %d t %.17g", i, q.tmin, found[i], h[i].t, got, hit.t);
    }
}

/* Rays with tmin < 0 (an orthographic camera's -inf) walk a mesh's BVH as
 * one bundle, each with dr_box_hit's widened test: a flat field (flat leaf
 * boxes, every hit on their planes) seen from above, from below (the field
 * behind the origins: every hit at t < 0) and through its own plane; a cube
 * seen from inside and from behind, along an axis with pixels on its edges
 * and face diagonals, and tilted; per-ray tmin < 0 cutting the cube, rays
 * of one origin (joined four at a time under AVX2), and a bundle that mixes
 * tmin 0 and -inf. */
static void test_orthographic_mesh_bundles_match(void **state)
{
    durer_scene *s = field_scene(24, 0), *cube = durer_scene_create();
    durer_camera c = look(DURER_CAMERA_ORTHOGRAPHIC, tv3(0.5, 0.5, 2), tv3(0.2, 0.1, -1), tv3(0, 1, 0));
    durer_ray rays[DR_BUNDLE_MAX];
    uint32_t mesh;
    int i;
    (void)state;
    c.size = 1.1;
    assert_true(render_matches_cast(s, &c, 48, 48, NAN, INFINITY) > 1000);
    c.position = tv3(0.5, 0.5, -2); /* the field behind every origin */
    assert_true(render_matches_cast(s, &c, 48, 48, -INFINITY, INFINITY) > 1000);
    c.position = tv3(0.5, 0.5, 0);
    assert_true(render_matches_cast(s, &c, 48, 48, -INFINITY, INFINITY) > 1800);
    for (i = 0; i < 16; i++) { /* ray by ray, tmin < 0 unlike ray by ray */
        assert_int_equal(durer_camera_ray(&c, 48, 48, 20 + i % 4 + 0.5, 20 + i / 4 + 0.5, &rays[i]), DURER_OK);
        rays[i].origin.z = -1 - 0.1 * i;
        rays[i].tmin = -INFINITY;
    }
    mesh_bundle_matches_cast(s, 0, rays, 16, 1);
    rays[15].tmin = 0; /* mixed: joined or left, never wrong */
    mesh_bundle_matches_cast(s, 0, rays, 16, 0);
    for (i = 0; i < 16; i++) { /* the same from one origin (the AVX2 join) */
        rays[i].origin = tv3(0.4, 0.45, -1);
        rays[i].direction = tv3(0.02 * i, 0.01 * (i % 4), -1);
        rays[i].tmin = i ? -INFINITY : 0;
    }
    mesh_bundle_matches_cast(s, 0, rays, 13, 0); /* rays 1 .. 12 four at a time */
    mesh_bundle_matches_cast(s, 0, rays, 16, 0);
    for (i = 0; i < 16; i++) rays[i].tmin = -INFINITY;
    rays[13].direction = rays[0].direction; /* past the four-at-a-time join: ray 0's set-up, not ray 12's */
    mesh_bundle_matches_cast(s, 0, rays, 16, 1);
    for (i = 0; i < 16; i++) { /* by turns a ray of the last direction, then one of the last origin */
        rays[i].origin = tv3(0.1 + 0.05 * ((i + 1) / 2), 0.3 + 0.02 * ((i + 1) / 2), -1);
        rays[i].direction = tv3(0.02 * (i / 2), 0.03 * (i / 2), -1);
    }
    mesh_bundle_matches_cast(s, 0, rays, 16, 1);
    durer_scene_free(s);
    s = field_scene(24, 0.3);
    c.position = tv3(0.5, 0.5, 0.02); /* origins in the noisy field */
    assert_true(render_matches_cast(s, &c, 48, 48, NAN, INFINITY) > 1800);
    assert_true(render_matches_cast(s, &c, 48, 48, -0.05, INFINITY) > 1400);
    durer_scene_free(s);

    mesh = add_cube(cube, DURER_ROOT_GROUP);
    assert_int_equal(durer_scene_commit(cube), DURER_OK);
    assert_int_equal(durer_scene_object_accel(cube, mesh), DURER_ACCEL_BVH);
    /* 33 pixels over 4.125: centres at x, y = 0, +-1 (edges), and x = y (diagonals) */
    c = look(DURER_CAMERA_ORTHOGRAPHIC, tv3(0, 0, 0), tv3(0, 0, -1), tv3(0, 1, 0));
    c.size = 4.125;
    assert_true(render_matches_cast(cube, &c, 33, 33, NAN, INFINITY) > 280);
    c.position = tv3(0, 0, -3); /* the cube behind the origins */
    assert_true(render_matches_cast(cube, &c, 33, 33, NAN, INFINITY) > 280);
    c = look(DURER_CAMERA_ORTHOGRAPHIC, tv3(0.1, 0.2, 0.3), tv3(0.3, -0.4, -1), tv3(0, 1, 0));
    c.size = 4;
    assert_true(render_matches_cast(cube, &c, 40, 40, NAN, INFINITY) > 600);
    assert_true(render_matches_cast(cube, &c, 40, 40, -0.5, INFINITY) > 600);
    for (i = 0; i < 16; i++) { /* tmin < 0 of every ray its own: some cut off the near face */
        rays[i].origin = tv3(-0.6 + 0.08 * i, 0.3, 0.2);
        rays[i].direction = tv3(0.1, 0.05, -1);
        rays[i].tmin = -0.4 - 0.1 * i;
    }
    mesh_bundle_matches_cast(cube, mesh, rays, 16, 1);
    for (i = 0; i < 16; i++) { /* one origin, on an edge: the AVX2 join */
        rays[i].origin = tv3(1, 1, 0.25);
        rays[i].direction = tv3(0.1 + 0.05 * i, 0.2, -1);
        rays[i].tmin = i == 7 ? -1.5 : -INFINITY;
    }
    mesh_bundle_matches_cast(cube, mesh, rays, 16, 1);
    for (i = 0; i < 16; i++) rays[i].tmin = i % 5 ? -INFINITY : 0; /* mixed: joined or left, never wrong */
    mesh_bundle_matches_cast(cube, mesh, rays, 16, 0);
    rays[0].tmin = -INFINITY;
    mesh_bundle_matches_cast(cube, mesh, rays, 16, 0);
    durer_scene_free(cube);
}

/* The course's marble and wood cubes (scene6_15, 6_16): instances of a
 * 12-triangle cube under a root with no structure, seen by an orthographic
 * camera, whose bundles reach each cube's BVH through dr_mesh_bundle. */
static void test_orthographic_instanced_cubes_match(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_camera c;
    uint32_t g, mesh;
    int k;
    (void)state;
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    mesh = add_cube(s, g);
    for (k = 0; k < 4; k++) {
        double m[16], a = 0.4 + 0.7 * k;
        tidentity(m);
        m[0] = 0.6 * cos(a);
        m[2] = 0.6 * sin(a);
        m[5] = 0.6;
        m[8] = -0.6 * sin(a);
        m[10] = 0.6 * cos(a);
        m[3] = k & 1 ? 0.8 : -0.8;
        m[7] = k & 2 ? 0.8 : -0.8;
        assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_OK);
    }
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_scene_object_accel(s, mesh), DURER_ACCEL_BVH);
    c = look(DURER_CAMERA_ORTHOGRAPHIC, tv3(0, 0, 10), tv3(0, 0, -1), tv3(0, 1, 0));
    c.size = 3.3;
    assert_true(render_matches_cast(s, &c, 56, 56, NAN, INFINITY) > 1000);
    c = look(DURER_CAMERA_ORTHOGRAPHIC, tv3(0, 0, 0), tv3(0.3, 0.2, -1), tv3(0, 1, 0));
    c.size = 3.3; /* origins inside the cubes */
    assert_true(render_matches_cast(s, &c, 56, 56, NAN, INFINITY) > 1000);
    durer_scene_free(s);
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
        cmocka_unit_test(test_structured_root_of_few_matches),
        cmocka_unit_test(test_deep_instances_match),
        cmocka_unit_test(test_sphere_bundle_matches_kernel),
        cmocka_unit_test(test_plane_bundle_matches_kernel),
        cmocka_unit_test(test_orthographic_mesh_bundles_match),
        cmocka_unit_test(test_orthographic_instanced_cubes_match),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
