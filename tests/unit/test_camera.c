/* Cameras: which ray each pixel gets (centre and corner pixels). */
#include "testutil.h"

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_perspective_pixels),
        cmocka_unit_test(test_perspective_basis),
        cmocka_unit_test(test_orthographic_pixels),
        cmocka_unit_test(test_bad_cameras),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
