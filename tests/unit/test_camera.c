/* Cameras: which ray each pixel gets (centre and corner pixels). */
#include "testutil.h"
#include "camera.h"

static durer_camera perspective(double fov)
{
    durer_camera c;
    memset(&c, 0, sizeof c);
    c.kind = DURER_CAMERA_PERSPECTIVE;
    c.position = tv3(0, 0, 0);
    c.direction = tv3(0, 0, -1);
    c.up = tv3(0, 1, 0);
    c.fov_degrees = fov;
    return c;
}

static void assert_dir(const durer_ray *r, double x, double y, double z)
{
    double l = sqrt(x * x + y * y + z * z);
    assert_vec_close(r->direction, x / l, y / l, z / l, 1e-15, 1e-16);
}

/* fov 90: the image spans y in [-1, 1] at distance 1; a 4x2 image has
 * aspect 2, so x spans [-2, 2]. Pixel (i, j) centre: x = (i+.5)/4*4-2,
 * y = 1-(j+.5)/2*2. */
static void test_perspective_pixels(void **state)
{
    durer_camera c = perspective(90);
    durer_ray r;
    (void)state;
    assert_int_equal(durer_camera_ray(&c, 4, 2, 2, 1, &r), DURER_OK); /* image centre */
    assert_dir(&r, 0, 0, -1);
    assert_vec_close(r.origin, 0, 0, 0, 0, 0);
    assert_true(r.tmin == 0 && isinf(r.tmax));
    assert_int_equal(durer_camera_ray(&c, 4, 2, 0.5, 0.5, &r), DURER_OK); /* pixel (0,0), top left */
    assert_dir(&r, -1.5, 0.5, -1);
    assert_int_equal(durer_camera_ray(&c, 4, 2, 3.5, 1.5, &r), DURER_OK); /* pixel (3,1), bottom right */
    assert_dir(&r, 1.5, -0.5, -1);
    assert_int_equal(durer_camera_ray(&c, 4, 2, 0, 0, &r), DURER_OK); /* the image corner itself */
    assert_dir(&r, -2, 1, -1);
    /* an explicit aspect overrides the image's */
    c.aspect = 1;
    assert_int_equal(durer_camera_ray(&c, 4, 2, 0, 0, &r), DURER_OK);
    assert_dir(&r, -1, 1, -1);
    /* fov 60: half height tan(30 deg) */
    c = perspective(60);
    assert_int_equal(durer_camera_ray(&c, 3, 3, 1.5, 0, &r), DURER_OK);
    assert_dir(&r, 0, tan(3.14159265358979323846 / 6), -1);
}

/* Basis: right = direction x up, up' = right x direction. */
static void test_perspective_basis(void **state)
{
    durer_camera c = perspective(90);
    durer_ray r;
    (void)state;
    c.position = tv3(1, 2, 3);
    c.direction = tv3(2, 0, 0);                                       /* any length */
    c.up = tv3(0, 0, 5);                                              /* right = (1,0,0)x(0,0,1) = (0,-1,0) */
    assert_int_equal(durer_camera_ray(&c, 2, 2, 2, 0, &r), DURER_OK); /* top-right corner */
    assert_vec_close(r.origin, 1, 2, 3, 0, 0);
    assert_dir(&r, 1, -1, 1);
    /* up not perpendicular to direction is re-orthogonalised */
    c.up = tv3(1, 0, 1);
    assert_int_equal(durer_camera_ray(&c, 2, 2, 1, 0, &r), DURER_OK); /* top centre */
    assert_dir(&r, 1, 0, 1);
}

static void test_orthographic_pixels(void **state)
{
    durer_camera c = perspective(90);
    durer_ray r;
    (void)state;
    c.kind = DURER_CAMERA_ORTHOGRAPHIC;
    c.position = tv3(0, 0, 5);
    c.size = 2; /* 2 high; 4x2 image: 4 wide */
    assert_int_equal(durer_camera_ray(&c, 4, 2, 0.5, 0.5, &r), DURER_OK);
    assert_vec_close(r.origin, -1.5, 0.5, 5, 1e-15, 1e-15);
    assert_dir(&r, 0, 0, -1);
    assert_true(isinf(r.tmin) && r.tmin < 0 && isinf(r.tmax)); /* the course casts from -inf */
    assert_int_equal(durer_camera_ray(&c, 4, 2, 3.5, 1.5, &r), DURER_OK);
    assert_vec_close(r.origin, 1.5, -0.5, 5, 1e-15, 1e-15);
    assert_int_equal(durer_camera_ray(&c, 4, 2, 2, 1, &r), DURER_OK);
    assert_vec_close(r.origin, 0, 0, 5, 0, 1e-15);
}

static void test_bad_cameras(void **state)
{
    durer_camera c = perspective(90);
    durer_ray r;
    durer_scene *s = durer_scene_create();
    (void)state;
    c.up = tv3(0, 0, 1); /* parallel to direction */
    assert_int_equal(durer_camera_ray(&c, 2, 2, 1, 1, &r), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_set_camera(s, &c), DURER_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(durer_scene_error(s), "parallel"));
    c = perspective(180);
    assert_int_equal(durer_camera_ray(&c, 2, 2, 1, 1, &r), DURER_ERROR_INVALID_ARGUMENT);
    c = perspective(90);
    c.direction = tv3(0, 0, 0);
    assert_int_equal(durer_camera_ray(&c, 2, 2, 1, 1, &r), DURER_ERROR_INVALID_ARGUMENT);
    c = perspective(90);
    assert_int_equal(durer_camera_ray(&c, 0, 2, 1, 1, &r), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_camera_ray(&c, 2, 2, NAN, 1, &r), DURER_ERROR_INVALID_ARGUMENT);
    c.kind = DURER_CAMERA_ORTHOGRAPHIC;
    c.size = 0;
    assert_int_equal(durer_camera_ray(&c, 2, 2, 1, 1, &r), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_get_camera(s, &c), DURER_ERROR_INVALID_ARGUMENT); /* none stored */
    c = perspective(45);
    assert_int_equal(durer_scene_set_camera(s, &c), DURER_OK);
    memset(&c, 0, sizeof c);
    assert_int_equal(durer_scene_get_camera(s, &c), DURER_OK);
    assert_close(c.fov_degrees, 45, 0, 0);
    durer_scene_free(s);
}

/* Rows of rays (dr_camera_frame_row: four at a time in AVX2 lanes where the
 * machine has them) against dr_camera_frame_ray's ray for each pixel centre,
 * bit by bit, over random cameras: positions and vectors of any magnitude,
 * fov near 0 and near 180, aspects up to 1e300 (directions whose length
 * passes 2^500 before the normalization, dr_normalize's other path, beside
 * common ones in one group of four), widths and x0 off the lanes' step. */
static uint64_t rng_state = 0x9e3779b97f4a7c15u;
static double uniform(void) /* [0, 1) */
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * 0x1p-53;
}
static double any_magnitude(void) /* sign and exponent in about 1e-300 .. 1e300 */
{
    double v = ldexp(1 + uniform(), (int)(uniform() * 1990) - 995);
    return uniform() < 0.5 ? -v : v;
}
static durer_vec3 random_vec(int wide)
{
    if (!wide) return tv3(uniform() * 2 - 1, uniform() * 2 - 1, uniform() * 2 - 1);
    return tv3(any_magnitude(), uniform() < 0.2 ? 0 : any_magnitude(), any_magnitude());
}
static int same_ray_bits(const durer_ray *a, const durer_ray *b) { return memcmp(a, b, sizeof *a) == 0; }

static void test_rows_are_the_rays(void **state)
{
    static const double fovs[] = {1e-300, 1e-9, 0.5, 45, 90, 179.9, 180 - 1e-12};
    durer_ray row[300], one;
    int trial, rows = 0, long_lengths = 0, common_lengths = 0, mixed_fours = 0;
    (void)state;
    for (trial = 0; trial < 3000; trial++) {
        durer_camera c = perspective(fovs[trial % 7]);
        dr_camera_frame f;
        int width = 1 + (int)(uniform() * 299), height = 1 + (int)(uniform() * 300);
        int x0 = (int)(uniform() * width), n = (int)(uniform() * (width - x0 + 1)), y = (int)(uniform() * height), k;
        int longs = 0; /* long lengths in this four of the row */
        if (trial % 2) c.kind = DURER_CAMERA_ORTHOGRAPHIC;
        c.position = random_vec(trial % 3 == 0);
        c.direction = random_vec(trial % 5 < 2);
        c.up = random_vec(trial % 7 < 3);
        c.size = trial % 4 ? ldexp(1 + uniform(), (int)(uniform() * 200) - 100) : 1e300;
        c.aspect = trial % 3 ? 0 : ldexp(1 + uniform(), (int)(uniform() * 1000) - 2);
        if (trial % 11 == 0) x0 = -x0 - 3; /* a tile off the image's left edge */
        if (dr_camera_frame_init(&f, &c, width, height) != DURER_OK) continue;
        dr_camera_frame_row(&f, x0, n, y, row);
        for (k = 0; k < n; k++) {
            dr_camera_frame_ray(&f, (x0 + k) + 0.5, y + 0.5, &one);
            if (!same_ray_bits(&row[k], &one))
                print_error("trial %d pixel %d of %d (x0 %d): direction (%.17g %.17g %.17g) vs (%.17g %.17g %.17g), "
                            "origin (%.17g %.17g %.17g) vs (%.17g %.17g %.17g)\n",
                            trial, k, n, x0, row[k].direction.x, row[k].direction.y, row[k].direction.z,
                            one.direction.x, one.direction.y, one.direction.z, row[k].origin.x, row[k].origin.y,
                            row[k].origin.z, one.origin.x, one.origin.y, one.origin.z);
            assert_true(same_ray_bits(&row[k], &one));
            if (f.kind == DURER_CAMERA_PERSPECTIVE) {
                double u = (2 * ((x0 + k) + 0.5) * f.inv_w - 1) * f.half_w;
                durer_vec3 d = dr_add(f.w, dr_add(dr_scale(f.right, u), dr_scale(f.up, (1 - 2 * (y + 0.5) * f.inv_h) * f.half_h)));
                if (dr_length(d) < 0x1p500) common_lengths++;
                else long_lengths++, longs++;
                if (k % 4 == 3) mixed_fours += longs % 4 != 0, longs = 0;
            }
        }
        rows++;
    }
    /* the draw reached both of dr_normalize's paths, in one four too */
    assert_true(rows > 2000 && long_lengths > 1000 && common_lengths > 20000 && mixed_fours > 10);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_perspective_pixels),
        cmocka_unit_test(test_perspective_basis),
        cmocka_unit_test(test_orthographic_pixels),
        cmocka_unit_test(test_bad_cameras),
        cmocka_unit_test(test_rows_are_the_rays),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
