/* test_course_scenes.c -- every scene of the MIT 6.837 course loads,
 * commits and renders; counts, cameras, materials and lights read by hand
 * from the files; depth and normals through the whole pipeline against
 * analytic values. */
#include "parse_helpers.h"

#include <dirent.h>

static durer_scene *load_course(fixture *f, const char *name)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", COURSE_DIR, name);
    test_data(path);
    fixture_open(f);
    if (durer_scene_load(f->s, path) != DURER_OK) {
        print_error("%s: %s\n", name, durer_scene_error(f->s));
        fail();
    }
    return f->s;
}

static int is_scene_name(const char *n)
{
    size_t len = strlen(n);
    return strncmp(n, "scene", 5) == 0 && len > 4 && strcmp(n + len - 4, ".txt") == 0;
}

/* All 67 scenes: load, commit, render 8x8 with every buffer. */
static void test_every_course_scene_loads_and_renders(void **state)
{
    DIR *d = opendir(test_data(COURSE_DIR));
    struct dirent *e;
    int scenes = 0;
    (void)state;
    assert_non_null(d);
    while ((e = readdir(d)) != NULL) {
        fixture f;
        float color[8 * 8 * 3];
        double depth[64];
        uint32_t ids[64];
        if (!is_scene_name(e->d_name)) continue;
        load_course(&f, e->d_name);
        assert_int_equal(durer_scene_commit(f.s), DURER_OK);
        if (render_square(f.s, 8, color, depth, ids) != DURER_OK) {
            print_error("%s: %s\n", e->d_name, durer_scene_error(f.s));
            fail();
        }
        fixture_close(&f);
        scenes++;
    }
    closedir(d);
    assert_int_equal(scenes, 67);
}

/* Object, group and instance counts worked out from the files. */
static void test_counts_match_the_files(void **state)
{
    static const struct {
        const char *name;
        size_t objects, groups, instances, materials, lights;
    } want[] = {
        {"scene1_01.txt", 1, 1, 0, 1, 0},                  /* one sphere */
        {"scene1_07.txt", 3, 1, 0, 3, 0},                  /* three spheres */
        {"scene2_07_sphere_triangles.txt", 3, 1, 0, 3, 1}, /* sphere, two triangles */
        {"scene2_13_rotated_squashed_sphere.txt", 1, 2, 1, 1, 1},
        /* Transform { Group { Transform { Transform { mesh } } x 2 } } */
        {"scene2_15_crazy_transforms.txt", 2, 6, 5, 2, 1},
        {"scene3_09_exponent_variations.txt", 9, 1, 0, 9, 1},
        /* outer Transform; then 1, 2 and 3 nested Transforms around 3 meshes */
        {"scene6_10_nested_transformations.txt", 3, 8, 7, 3, 1},
        {"scene6_13_checkerboard.txt", 2, 1, 0, 6, 2},  /* sphere, plane; 4 Phong + 2 checkers */
        {"scene6_15_marble_cubes.txt", 4, 5, 4, 12, 1}, /* 4 transformed meshes; 8 Phong + 4 test_textures */
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof want / sizeof want[0]; i++) {
        fixture f;
        load_course(&f, want[i].name);
        assert_int_equal(durer_scene_object_count(f.s), want[i].objects);
        assert_int_equal(durer_scene_group_count(f.s), want[i].groups);
        assert_int_equal(durer_scene_instance_count(f.s), want[i].instances);
        assert_int_equal(durer_scene_material_count(f.s), want[i].materials);
        assert_int_equal(durer_scene_light_count(f.s), want[i].lights);
        fixture_close(&f);
    }
}

static void test_object_types_and_values(void **state)
{
    fixture f;
    durer_object_info o;
    durer_instance_info in;
    (void)state;
    load_course(&f, "scene2_07_sphere_triangles.txt");
    assert_int_equal(durer_scene_get_object(f.s, 0, &o), DURER_OK);
    assert_int_equal(o.type, DURER_OBJECT_SPHERE);
    assert_close(o.u.sphere.radius, 1, 0, 0);
    assert_int_equal(o.material, 0);
    assert_int_equal(durer_scene_get_object(f.s, 1, &o), DURER_OK);
    assert_int_equal(o.type, DURER_OBJECT_TRIANGLE);
    assert_vec_close(o.u.triangle.v[0], -2, 0.2, 0, 0, 0); /* vertex0 -2 0.2 0 */
    assert_vec_close(o.u.triangle.v[2], 0, 2, 0, 0, 0);    /* vertex2 0 2 0 */
    assert_int_equal(o.material, 1);
    assert_int_equal(durer_scene_get_object(f.s, 2, &o), DURER_OK);
    assert_int_equal(o.material, 2);
    fixture_close(&f);

    load_course(&f, "scene2_15_crazy_transforms.txt");
    assert_int_equal(durer_scene_get_object(f.s, 0, &o), DURER_OK);
    assert_int_equal(o.type, DURER_OBJECT_MESH);
    assert_int_equal(o.u.mesh.triangle_count, 12); /* cube.obj */
    assert_int_equal(o.material, 0);
    assert_int_equal(durer_scene_get_object(f.s, 1, &o), DURER_OK);
    assert_int_equal(o.material, 1);
    /* Instances count the Transform statements in file order; the fifth is
     * the innermost of the second cube: Scale 1 2 1, then ZRotate 45 applied
     * first: M = S R, so M[0][1] = -sin 45 and M[1][0] = 2 sin 45. */
    assert_int_equal(durer_scene_get_instance(f.s, 4, &in), DURER_OK);
    assert_close(in.matrix[0], sqrt(0.5), 1e-15, 0);
    assert_close(in.matrix[1], -sqrt(0.5), 1e-15, 0);
    assert_close(in.matrix[4], 2 * sqrt(0.5), 1e-15, 0);
    assert_close(in.matrix[5], 2 * sqrt(0.5), 1e-15, 0);
    fixture_close(&f);
}

static void test_cameras_match_the_files(void **state)
{
    fixture f;
    durer_camera c;
    (void)state;
    load_course(&f, "scene1_01.txt");
    assert_int_equal(durer_scene_get_camera(f.s, &c), DURER_OK);
    assert_int_equal(c.kind, DURER_CAMERA_ORTHOGRAPHIC);
    assert_vec_close(c.position, 0, 0, 10, 0, 0);
    assert_vec_close(c.direction, 0, 0, -1, 0, 0);
    assert_vec_close(c.up, 0, 1, 0, 0, 0);
    assert_close(c.size, 5, 0, 0);
    assert_close(c.aspect, 0, 0, 0);
    fixture_close(&f);

    load_course(&f, "scene2_04_perspective.txt");
    assert_int_equal(durer_scene_get_camera(f.s, &c), DURER_OK);
    assert_int_equal(c.kind, DURER_CAMERA_PERSPECTIVE);
    assert_vec_close(c.position, 0, 0, 10, 0, 0);
    assert_close(c.fov_degrees, 30, 0, 0); /* angle 30, the full field of view */
    assert_close(c.aspect, 0, 0, 0);
    fixture_close(&f);

    load_course(&f, "scene4_12_point_light_circle_d_attenuation.txt");
    assert_int_equal(durer_scene_get_camera(f.s, &c), DURER_OK);
    assert_vec_close(c.direction, 0, -1.2, -1, 0, 0);
    assert_close(c.fov_degrees, 50, 0, 0);
    fixture_close(&f);
}

static void test_materials_lights_and_background(void **state)
{
    static const double exponents[9] = {1, 1, 2, 4, 8, 16, 32, 64, 128};
    fixture f;
    durer_material_info m;
    durer_light_info l;
    durer_color c;
    int i;
    (void)state;
    load_course(&f, "scene3_09_exponent_variations.txt");
    for (i = 0; i < 9; i++) {
        assert_int_equal(durer_scene_get_material(f.s, (uint32_t)i, &m), DURER_OK);
        assert_int_equal(m.kind, DURER_MATERIAL_PHONG);
        assert_close(m.phong.exponent, exponents[i], 0, 0);
        assert_close(m.phong.diffuse.g, 0.4, 0, 0);
        assert_close(m.phong.specular.r, i == 0 ? 0 : 0.6, 0, 0);
        assert_close(m.phong.ambient, 1, 0, 0);
    }
    fixture_close(&f);

    load_course(&f, "scene4_12_point_light_circle_d_attenuation.txt");
    assert_int_equal(durer_scene_get_light(f.s, 0, &l), DURER_OK);
    assert_int_equal(l.kind, DURER_LIGHT_POINT);
    assert_vec_close(l.position, 0, 2.5, 0, 0, 0);
    assert_close(l.color.r, 0.8, 0, 0);
    assert_close(l.constant, 0, 0, 0); /* attenuation 0 0.2 0 */
    assert_close(l.linear, 0.2, 0, 0);
    assert_close(l.quadratic, 0, 0, 0);
    c = durer_scene_get_ambient(f.s);
    assert_close(c.r, 0.2, 0, 0); /* ambientLight 0.2 0.2 0.2 */
    c = durer_scene_get_background(f.s);
    assert_close(c.r, 0, 0, 0);
    fixture_close(&f);

    /* No Lights block: flat colour, ambient forced to white. */
    load_course(&f, "scene1_01.txt");
    c = durer_scene_get_ambient(f.s);
    assert_close(c.r, 1, 0, 0);
    assert_close(c.g, 1, 0, 0);
    assert_close(c.b, 1, 0, 0);
    fixture_close(&f);

    load_course(&f, "scene2_01_diffuse.txt");
    assert_int_equal(durer_scene_get_light(f.s, 0, &l), DURER_OK);
    assert_int_equal(l.kind, DURER_LIGHT_DIRECTIONAL);
    fixture_close(&f);
}

static void test_textures(void **state)
{
    fixture f;
    durer_material_info m, first;
    int i;
    (void)state;
    load_course(&f, "scene6_13_checkerboard.txt");
    assert_int_equal(durer_scene_get_material(f.s, 2, &m), DURER_OK);
    assert_int_equal(m.kind, DURER_MATERIAL_CHECKER);
    assert_int_equal(m.material_a, 0);
    assert_int_equal(m.material_b, 1);
    assert_close(m.matrix[0], 2, 0, 0); /* Transform { UniformScale 2 } */
    assert_close(m.matrix[5], 2, 0, 0);
    assert_close(m.matrix[10], 2, 0, 0);
    assert_close(m.matrix[3], 0, 0, 0);
    assert_int_equal(durer_scene_get_material(f.s, 5, &m), DURER_OK);
    assert_int_equal(m.material_a, 3);
    assert_int_equal(m.material_b, 4);
    assert_close(m.matrix[0], 0.75, 0, 0);
    fixture_close(&f);

    /* Noise and Marble stand in as their first material, one warning each. */
    load_course(&f, "scene6_15_marble_cubes.txt");
    assert_int_equal(f.msgs.warnings, 4);
    for (i = 2; i < 12; i += 3) {
        assert_int_equal(durer_scene_get_material(f.s, (uint32_t)i, &m), DURER_OK);
        assert_int_equal(durer_scene_get_material(f.s, (uint32_t)i - 2, &first), DURER_OK);
        assert_int_equal(m.kind, DURER_MATERIAL_PHONG);
        assert_close(m.phong.diffuse.r, first.phong.diffuse.r, 0, 0);
    }
    assert_close(first.phong.diffuse.r, 0.2, 0, 0); /* material 9: diffuseColor 0.2 0.1 0.5 */
    assert_non_null(strstr(f.msgs.warning[0], "/scene6_15_marble_cubes.txt:31:5: Noise is read but not rendered: "
                                              "it shades with its first material (materialIndex 0)"));
    fixture_close(&f);
}

/* scene1_01: orthographic, size 5, from z = 10 toward -z, a unit sphere at
 * the origin.  Pixel (i, j) of a W x W image looks along -z from
 * x = (i + 0.5) 5 / W - 2.5, y = 2.5 - (j + 0.5) 5 / W, and meets the
 * sphere at t = 10 - sqrt(1 - x^2 - y^2). */
static void test_scene1_01_depth(void **state)
{
    enum { W = 40 };
    static const int pixels[][2] = {{20, 20}, {19, 19}, {14, 22}, {25, 15}, {12, 20}, {0, 0}, {39, 20}, {25, 9}};
    fixture f;
    durer_camera cam;
    durer_ray ray;
    durer_hit hit;
    double depth[W * W];
    float color[W * W * 3];
    int k, i, j, hits = 0;
    (void)state;
    load_course(&f, "scene1_01.txt");
    assert_int_equal(durer_scene_commit(f.s), DURER_OK);
    assert_int_equal(durer_scene_get_camera(f.s, &cam), DURER_OK);
    for (k = 0; k < (int)(sizeof pixels / sizeof pixels[0]); k++) {
        double x = (pixels[k][0] + 0.5) * 5.0 / W - 2.5, y = 2.5 - (pixels[k][1] + 0.5) * 5.0 / W;
        double r2 = x * x + y * y;
        assert_int_equal(durer_camera_ray(&cam, W, W, pixels[k][0] + 0.5, pixels[k][1] + 0.5, &ray), DURER_OK);
        if (r2 < 1) {
            assert_int_equal(durer_cast(f.s, &ray, &hit), DURER_HIT);
            assert_close(hit.t, 10 - sqrt(1 - r2), 1e-12, 1e-12);
            assert_vec_close(hit.normal, x, y, sqrt(1 - r2), 1e-9, 1e-9);
            assert_int_equal(hit.object_id, 0);
            hits++;
        } else {
            assert_int_equal(durer_cast(f.s, &ray, &hit), DURER_MISS);
        }
    }
    assert_int_equal(hits, 5);
    /* The render's depth buffer, every pixel; flat red where it hits. */
    assert_int_equal(render_square(f.s, W, color, depth, NULL), DURER_OK);
    for (j = 0; j < W; j++)
        for (i = 0; i < W; i++) {
            double x = (i + 0.5) * 5.0 / W - 2.5, y = 2.5 - (j + 0.5) * 5.0 / W, r2 = x * x + y * y;
            if (r2 < 1) {
                assert_close(depth[j * W + i], 10 - sqrt(1 - r2), 1e-12, 1e-12);
                assert_close(color[(j * W + i) * 3], 1, 1e-6, 0);
                assert_close(color[(j * W + i) * 3 + 1], 0, 0, 1e-6);
            } else {
                assert_true(isinf(depth[j * W + i]));
                assert_close(color[(j * W + i) * 3], 0, 0, 0); /* Background { color 0 0 0 } */
            }
        }
    fixture_close(&f);
}

/* scene1_07 puts the camera between the spheres: the orthographic camera
 * casts from t = -inf, so the ray at x = 1 first meets the sphere centred
 * at (1, 0, 1) behind the camera, at z = 2, t = -2. */
static void test_scene1_07_orthographic_sees_behind(void **state)
{
    fixture f;
    durer_camera cam;
    durer_ray ray;
    durer_hit hit;
    (void)state;
    load_course(&f, "scene1_07.txt");
    assert_int_equal(durer_scene_commit(f.s), DURER_OK);
    assert_int_equal(durer_scene_get_camera(f.s, &cam), DURER_OK);
    /* image point (35, 25) of 50 x 50: x = 35/50 * 5 - 2.5 = 1, y = 0 */
    assert_int_equal(durer_camera_ray(&cam, 50, 50, 35, 25, &ray), DURER_OK);
    assert_int_equal(durer_cast(f.s, &ray, &hit), DURER_HIT);
    assert_int_equal(hit.object_id, 2);
    assert_close(hit.t, -2, 1e-12, 1e-12);
    fixture_close(&f);
}

/* scene2_13: Transform { ZRotate 45  Scale 1 0.2 1  Sphere r = 1 }, M = R S.
 * A ray down -z at world (x, y) = R (0.3, 0.1) = (0.2, 0.4)/sqrt 2 is, in
 * object space, S^-1 (0.3, 0.1) = (0.3, 0.5): it meets the unit sphere at
 * z = sqrt(0.66), so t = 10 - sqrt(0.66).  The normal is
 * M^-T n = R S^-1 (0.3, 0.5, sqrt .66) = R (0.3, 2.5, sqrt .66)
 *        = ((0.3 - 2.5)/sqrt 2, (0.3 + 2.5)/sqrt 2, sqrt .66), normalised. */
static void test_scene2_13_transformed_sphere(void **state)
{
    fixture f;
    durer_ray ray;
    durer_hit hit;
    double s2 = sqrt(2.0), nx = -2.2 / s2, ny = 2.8 / s2, nz = sqrt(0.66), len = sqrt(nx * nx + ny * ny + nz * nz);
    (void)state;
    load_course(&f, "scene2_13_rotated_squashed_sphere.txt");
    assert_int_equal(durer_scene_commit(f.s), DURER_OK);
    ray = tray(tv3(0.2 / s2, 0.4 / s2, 10), tv3(0, 0, -1));
    assert_int_equal(durer_cast(f.s, &ray, &hit), DURER_HIT);
    assert_close(hit.t, 10 - sqrt(0.66), 1e-12, 0);
    assert_vec_close(hit.normal, nx / len, ny / len, nz / len, 1e-12, 1e-12);
    assert_vec_close(hit.point, 0.2 / s2, 0.4 / s2, sqrt(0.66), 1e-12, 1e-12);
    assert_int_equal(hit.instance_id, 0);
    fixture_close(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_course_scene_loads_and_renders),
        cmocka_unit_test(test_counts_match_the_files),
        cmocka_unit_test(test_object_types_and_values),
        cmocka_unit_test(test_cameras_match_the_files),
        cmocka_unit_test(test_materials_lights_and_background),
        cmocka_unit_test(test_textures),
        cmocka_unit_test(test_scene1_01_depth),
        cmocka_unit_test(test_scene1_07_orthographic_sees_behind),
        cmocka_unit_test(test_scene2_13_transformed_sphere),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
