/* test_stream.c -- durer_cast_stream and durer_occluded_stream give
 * durer_cast's and durer_occluded's answers ray by ray, to the bit (every
 * byte of every hit, misses left untouched): randomized mixed scenes under
 * every structure, a lone mesh (the bundle path), rays coherent and not,
 * shuffled, with bad rays among them, on one and on three threads, and a
 * stream longer than one sorted block.  Plus the calls' bad arguments. */
#include "accel_scenes.h"
#include "internals.h"

#define UNTOUCHED 0xA5 /* the byte every hit starts as */

static durer_vec3 random_dir(rng *r)
{
    durer_vec3 d;
    do {
        d.x = rnd_in(r, -1, 1);
        d.y = rnd_in(r, -1, 1);
        d.z = rnd_in(r, -1, 1);
    } while (d.x * d.x + d.y * d.y + d.z * d.z < 1e-4);
    return d;
}

/* n rays: a quarter from one eye through a grid (coherent), the rest
 * random, every 97th bad; then shuffled. */
static durer_ray *make_rays(size_t n, uint64_t seed, double extent)
{
    durer_ray *rays = (durer_ray *)malloc(n * sizeof *rays);
    rng r;
    size_t k;
    assert_non_null(rays);
    r.s = seed;
    for (k = 0; k < n; k++) {
        durer_ray *ray = &rays[k];
        if (k < n / 4) {
            size_t side = 64, i = k % side, j = k / side % side;
            *ray = tray(tv3(0.3 * extent, 0.4 * extent, 2.5 * extent),
                        tv3(((double)i + 0.5) / side - 0.5, ((double)j + 0.5) / side - 0.5, -1));
        } else {
            double x = rnd_in(&r, -extent, extent), y = rnd_in(&r, -extent, extent), z = rnd_in(&r, -extent, extent);
            *ray = tray(tv3(x, y, z), random_dir(&r)); /* one draw per statement: argument order is the compiler's */
            if (k % 5 == 1) ray->tmin = -INFINITY;
            if (k % 7 == 3) ray->tmax = rnd_in(&r, 0.5, 2 * extent);
        }
        if (k % 97 == 5) ray->direction = tv3(0, 0, 0);
        if (k % 97 == 11) ray->origin.y = NAN;
        if (k % 97 == 13) ray->tmin = ray->tmax + 1;
    }
    for (k = n; k > 1; k--) {
        size_t j = (size_t)(rnd(&r) * (double)k);
        durer_ray t = rays[k - 1];
        rays[k - 1] = rays[j < k ? j : k - 1];
        rays[j < k ? j : k - 1] = t;
    }
    return rays;
}

/* The streams against ray-by-ray calls on scene s; returns the hits. */
static size_t expect_stream_agrees(const durer_scene *s, const durer_ray *rays, size_t n, int threads)
{
    durer_hit *hits = (durer_hit *)malloc(n * sizeof *hits), one;
    int *results = (int *)malloc(n * sizeof *results), *occluded = (int *)malloc(n * sizeof *occluded);
    durer_stream_options o;
    size_t k, hit_count = 0;
    assert_non_null(hits);
    assert_non_null(results);
    assert_non_null(occluded);
    durer_stream_options_default(&o);
    o.threads = threads;
    memset(hits, UNTOUCHED, n * sizeof *hits);
    assert_int_equal(durer_cast_stream(s, rays, n, hits, results, &o), DURER_OK);
    assert_int_equal(durer_occluded_stream(s, rays, n, occluded, &o), DURER_OK);
    for (k = 0; k < n; k++) {
        int res;
        memset(&one, UNTOUCHED, sizeof one);
        res = durer_cast(s, &rays[k], &one);
        if (results[k] != res || memcmp(&hits[k], &one, sizeof one) != 0) {
            print_error("ray %lu o=(%.17g, %.17g, %.17g) d=(%.17g, %.17g, %.17g): stream %d t=%.17g, cast %d t=%.17g\n",
                        (unsigned long)k, rays[k].origin.x, rays[k].origin.y, rays[k].origin.z, rays[k].direction.x,
                        rays[k].direction.y, rays[k].direction.z, results[k], hits[k].t, res, one.t);
            fail();
        }
        assert_int_equal(occluded[k], durer_occluded(s, &rays[k]));
        hit_count += res == DURER_HIT;
    }
    free(hits);
    free(results);
    free(occluded);
    return hit_count;
}

static void mixed_scene(durer_scene *s, uint64_t seed) { build_mixed(s, seed, 80, 1); }

static void test_streams_equal_casts_on_every_structure(void **state)
{
    uint64_t seed;
    (void)state;
    for (seed = 1; seed <= 3; seed++) {
        durer_scene *sc[ACCEL_STRUCTURES];
        durer_ray *rays = make_rays(3000, seed, 14);
        int k;
        build_all(sc, mixed_scene, seed);
        for (k = 0; k < ACCEL_STRUCTURES; k++) {
            assert_true(expect_stream_agrees(sc[k], rays, 3000, 1) > 100);
            expect_stream_agrees(sc[k], rays, 1000, 3);
        }
        free_all(sc);
        free(rays);
    }
}

/* One mesh alone in the root: the stream's bundles take the bundle walk;
 * 70000 rays span two sorted blocks. */
static void test_streams_equal_casts_on_a_lone_mesh(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_ray *rays = make_rays(70000, 9, 1);
    size_t k;
    (void)state;
    add_height_field(s, DURER_ROOT_GROUP, 60, 1, 0.2, 4);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    for (k = 0; k < 70000; k++) /* most rays toward the field */
        if (k % 3) rays[k].direction.z = -fabs(rays[k].direction.z) - 0.1;
    assert_true(expect_stream_agrees(s, rays, 70000, 2) > 5000);
    assert_true(expect_stream_agrees(s, rays, 100, 1) > 10);
    durer_scene_free(s);
    free(rays);
}

/* 0 .. n - 1 in a random order. */
static uint32_t *shuffled(uint32_t n, uint64_t seed)
{
    uint32_t *p = (uint32_t *)malloc(n * sizeof *p), k;
    rng r;
    assert_non_null(p);
    r.s = seed;
    for (k = 0; k < n; k++) p[k] = k;
    for (k = n; k > 1; k--) {
        uint32_t j = (uint32_t)(rnd(&r) * k), t = p[k - 1];
        j = j < k ? j : k - 1;
        p[k - 1] = p[j];
        p[j] = t;
    }
    return p;
}

/* A camera above the height field's unit square, turned against the axes
 * (its direction's largest component changes over a wide view). */
static durer_camera turned_camera(double fov_degrees, double aspect)
{
    durer_camera cam;
    memset(&cam, 0, sizeof cam);
    cam.kind = DURER_CAMERA_PERSPECTIVE;
    cam.position = tv3(0.5, -0.4, 0.8);
    cam.direction = tv3(0, 0.9, -0.8);
    cam.up = tv3(0.4, 0.1, 1);
    cam.fov_degrees = fov_degrees;
    cam.aspect = aspect;
    return cam;
}

/* A camera's rays, one eye, turned against the axes and wide (the
 * direction's largest component changes over the image), shuffled, with
 * rays pointing away from the rest, bad ones, and clipped ones among them:
 * the stream's grid plan (stream.c) sorts them; 300 x 240 rays span two
 * blocks. */
static void test_streams_equal_casts_from_one_eye(void **state)
{
    durer_scene *s = durer_scene_create();
    const uint32_t w = 300, h = 240, n = w * h;
    durer_ray *rays = (durer_ray *)malloc(n * sizeof *rays);
    uint32_t *pixel = shuffled(n, 11), k;
    durer_camera cam = turned_camera(70, (double)w / (double)h);
    (void)state;
    assert_non_null(rays);
    add_height_field(s, DURER_ROOT_GROUP, 60, 1, 0.2, 4);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    for (k = 0; k < n; k++) {
        assert_int_equal(durer_camera_ray(&cam, (int)w, (int)h, pixel[k] % w + 0.5, pixel[k] / w + 0.5, &rays[k]),
                         DURER_OK);
        if (k % 307 == 7) rays[k].direction = tv3(-rays[k].direction.x, -rays[k].direction.y, -rays[k].direction.z);
        if (k % 211 == 3) rays[k].direction = tv3(0, 0, 0);
        if (k % 223 == 5) rays[k].direction.x = NAN;
        if (k % 7 == 2) rays[k].tmax = 0.5;
    }
    assert_true(expect_stream_agrees(s, rays, n, 2) > n / 8);
    assert_true(expect_stream_agrees(s, rays, 5000, 1) > 5000 / 8);
    durer_scene_free(s);
    free(pixel);
    free(rays);
}

/* A camera's rays in row order, so that the bad ones sit among good
 * neighbours of one origin in every bundle (the rays set up four at a
 * time): a tmin past tmax, a NaN tmin or tmax, a NaN direction, each that
 * ray's status, as durer_cast says, and its bundle's other rays their own
 * answers. */
static void test_bad_rays_among_a_cameras_keep_their_status(void **state)
{
    durer_scene *s = durer_scene_create();
    const uint32_t w = 64, h = 48, n = w * h;
    durer_ray *rays = (durer_ray *)malloc(n * sizeof *rays);
    durer_camera cam = turned_camera(60, (double)w / (double)h);
    uint32_t k, bad = 0;
    (void)state;
    assert_non_null(rays);
    add_height_field(s, DURER_ROOT_GROUP, 40, 1, 0.2, 4);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    for (k = 0; k < n; k++) {
        assert_int_equal(durer_camera_ray(&cam, (int)w, (int)h, k % w + 0.5, k / w + 0.5, &rays[k]), DURER_OK);
        if (k % 29 == 6) rays[k].tmin = 1, rays[k].tmax = 0.5;
        if (k % 31 == 1) rays[k].tmin = NAN;
        if (k % 37 == 2) rays[k].tmax = NAN;
        if (k % 41 == 3) rays[k].direction.y = NAN;
    }
    for (k = 0; k < n; k++) {
        durer_hit one;
        bad += durer_cast(s, &rays[k], &one) == DURER_ERROR_INVALID_ARGUMENT;
    }
    assert_true(bad > n / 12);
    assert_true(expect_stream_agrees(s, rays, n, 1) > n / 4);
    durer_scene_free(s);
    free(rays);
}

/* Rows [0, rows) of a w x h camera's rays, turned against the axes and
 * wide, shuffled, in the stream's bundles (one sorted block): the rays per
 * bundle, and the pixels of each bundle's bounding rectangle per ray. */
static void bundle_shape(uint32_t w, uint32_t h, uint32_t rows, double *rays_per_bundle, double *pixels_per_ray)
{
    const uint32_t n = w * rows;
    durer_ray *rays = (durer_ray *)malloc(n * sizeof *rays);
    uint32_t *pixel = shuffled(n, 5), at, bundles = 0, k;
    void *memory = malloc(dr_stream_bytes(n));
    durer_camera cam = turned_camera(100, (double)w / (double)h);
    dr_stream_order o;
    double area = 0;
    assert_true(n <= DR_STREAM_BLOCK);
    assert_non_null(rays);
    assert_non_null(memory);
    for (k = 0; k < n; k++)
        assert_int_equal(durer_camera_ray(&cam, (int)w, (int)h, pixel[k] % w + 0.5, pixel[k] / w + 0.5, &rays[k]),
                         DURER_OK);
    o = dr_stream_sort(rays, n, memory);
    for (at = 0; at < n; bundles++) {
        int m = dr_stream_bundle(&o, at, n), i;
        uint32_t x0 = w, x1 = 0, y0 = rows, y1 = 0;
        assert_true(m >= 1 && m <= DR_STREAM_BUNDLE);
        for (i = 0; i < m; i++) {
            uint32_t p = pixel[o.ray[at + (uint32_t)i]], x = p % w, y = p / w;
            x0 = x < x0 ? x : x0;
            x1 = x > x1 ? x : x1;
            y0 = y < y0 ? y : y0;
            y1 = y > y1 ? y : y1;
        }
        area += (double)(x1 - x0 + 1) * (y1 - y0 + 1);
        at += (uint32_t)m;
    }
    *rays_per_bundle = (double)n / bundles;
    *pixels_per_ray = area / n;
    print_message("%u x %u, rows 0-%u: %.2f rays per bundle, %.2f pixels per ray\n", w, h, rows - 1, *rays_per_bundle,
                  *pixels_per_ray);
    free(memory);
    free(pixel);
    free(rays);
}

/* The stream's bundles of a camera's rays are each about 4 x 4 pixels:
 * a whole square image, and a strip of a wide one's rows (in perspective
 * its long edges are longer than its diagonals).  The grid plan makes 15.4
 * rays per bundle and 1.01 pixels per ray, and 15.8 and 1.00; fixed runs
 * of 16 make 3.0 pixels per ray on its keys, 5.1 on a Morton code over the
 * axes (the order before it); a strip's edge taken for a diagonal, 27. */
static void test_stream_bundles_are_squares_of_pixels(void **state)
{
    static const uint32_t shapes[][3] = {{256, 256, 256}, {1024, 1024, 64}};
    size_t k;
    (void)state;
    for (k = 0; k < sizeof shapes / sizeof shapes[0]; k++) {
        double per_bundle, per_ray;
        bundle_shape(shapes[k][0], shapes[k][1], shapes[k][2], &per_bundle, &per_ray);
        assert_true(per_bundle >= 12);
        assert_true(per_ray <= 1.3);
    }
}

static void test_stream_bad_arguments(void **state)
{
    durer_scene *s = durer_scene_create(), *open = durer_scene_create();
    durer_ray ray = tray(tv3(0, 0, 5), tv3(0, 0, -1));
    durer_hit hit;
    durer_stream_options o;
    int result = 12345;
    (void)state;
    durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    durer_stream_options_default(&o);
    assert_int_equal(o.threads, 0);
    assert_int_equal(durer_cast_stream(NULL, &ray, 1, &hit, &result, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_occluded_stream(NULL, &ray, 1, &result, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_cast_stream(open, &ray, 1, &hit, &result, NULL), DURER_ERROR_NOT_COMMITTED);
    assert_int_equal(durer_occluded_stream(open, &ray, 1, &result, NULL), DURER_ERROR_NOT_COMMITTED);
    assert_int_equal(durer_cast_stream(s, NULL, 1, &hit, &result, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_cast_stream(s, &ray, 1, NULL, &result, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_cast_stream(s, &ray, 1, &hit, NULL, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_occluded_stream(s, NULL, 1, &result, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_occluded_stream(s, &ray, 1, NULL, NULL), DURER_ERROR_INVALID_ARGUMENT);
    o.threads = -1;
    assert_int_equal(durer_cast_stream(s, &ray, 1, &hit, &result, &o), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_occluded_stream(s, &ray, 1, &result, &o), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(result, 12345);
    /* nothing to do: no array is read or written */
    assert_int_equal(durer_cast_stream(s, NULL, 0, NULL, NULL, NULL), DURER_OK);
    assert_int_equal(durer_occluded_stream(s, NULL, 0, NULL, NULL), DURER_OK);
    /* a bad ray is that ray's status, as durer_cast's */
    ray.direction = tv3(0, 0, 0);
    assert_int_equal(durer_cast_stream(s, &ray, 1, &hit, &result, NULL), DURER_OK);
    assert_int_equal(result, DURER_ERROR_INVALID_ARGUMENT);
    ray.direction = tv3(0, 0, -1);
    assert_int_equal(durer_cast_stream(s, &ray, 1, &hit, &result, NULL), DURER_OK);
    assert_int_equal(result, DURER_HIT);
    assert_true(hit.t == 4);
    durer_scene_free(s);
    durer_scene_free(open);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_streams_equal_casts_on_every_structure),
        cmocka_unit_test(test_streams_equal_casts_on_a_lone_mesh),
        cmocka_unit_test(test_streams_equal_casts_from_one_eye),
        cmocka_unit_test(test_bad_rays_among_a_cameras_keep_their_status),
        cmocka_unit_test(test_stream_bundles_are_squares_of_pixels),
        cmocka_unit_test(test_stream_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
