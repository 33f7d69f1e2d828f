/* Shading over a render bundle (shade.c, dr_shade_bundle): every pixel's
 * colour from durer_render must be the float of durer_shade on the hit
 * durer_cast gives for the pixel's own ray, the independent one-pixel path.
 * The scene puts several materials side by side within 4x4 bundles (two
 * Phong ones, one with specular; a checker whose cells change within a
 * bundle; the default material), with point and directional lights, seen
 * by perspective cameras (rays of one origin) and orthographic ones (rays
 * of one direction), with and without shadows and surface buffers. */
#include "testutil.h"

#include <stdlib.h>

static durer_material phong(durer_color d, durer_color s, double e, double ambient)
{
    durer_material m;
    m.diffuse = d;
    m.specular = s;
    m.exponent = e;
    m.ambient = ambient;
    return m;
}

static durer_scene *mixed_scene(void)
{
    durer_material shiny = phong(tcol(0.7, 0.5, 0.3), tcol(0.5, 0.4, 0.3), 20, 1);
    durer_material matte = phong(tcol(0.2, 0.6, 0.9), tcol(0, 0, 0), 1, 0.5);
    durer_material red = phong(tcol(1, 0, 0), tcol(0.2, 0.2, 0.2), 5, 1), blue = phong(tcol(0, 0, 1), tcol(0, 0, 0), 1, 1);
    durer_scene *s = durer_scene_create();
    double m[16];
    uint32_t a, b, c, d, chk, k;
    tidentity(m);
    m[0] = m[5] = m[10] = 7; /* small cells: a bundle sees both */
    assert_int_equal(durer_scene_add_material(s, &shiny, &a), DURER_OK);
    assert_int_equal(durer_scene_add_material(s, &matte, &b), DURER_OK);
    assert_int_equal(durer_scene_add_material(s, &red, &c), DURER_OK);
    assert_int_equal(durer_scene_add_material(s, &blue, &d), DURER_OK);
    assert_int_equal(durer_scene_add_checker(s, m, c, d, &chk), DURER_OK);
    /* small spheres of alternating materials, so bundles straddle them */
    for (k = 0; k < 12; k++) {
        uint32_t mat = k % 3 == 0 ? a : k % 3 == 1 ? b : DURER_DEFAULT_MATERIAL;
        assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(-1.65 + 0.3 * k, 0.1 * (k % 4), 0), 0.17, mat,
                                                NULL),
                         DURER_OK);
    }
    assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(0.3, 0.9, -0.5), 0.6, chk, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_plane(s, DURER_ROOT_GROUP, tv3(0, 1, 0), -0.5, chk, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_point_light(s, tv3(2, 3, 4), tcol(1, 0.9, 0.8), 1, 0.1, 0.01, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_directional_light(s, tv3(-1, -1, -0.5), tcol(0.3, 0.3, 0.4), NULL), DURER_OK);
    assert_int_equal(durer_scene_set_ambient(s, tcol(0.1, 0.15, 0.2)), DURER_OK);
    assert_int_equal(durer_scene_set_background(s, tcol(0.25, 0.5, 0.75)), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

static durer_camera camera(durer_camera_kind kind)
{
    durer_camera c;
    memset(&c, 0, sizeof c);
    c.kind = kind;
    c.position = tv3(0.1, 1.2, 5);
    c.direction = tv3(-0.02, -0.25, -1);
    c.up = tv3(0, 1, 0);
    c.fov_degrees = 45;
    c.size = 4;
    return c;
}

/* Renders w x h and compares every pixel with durer_shade on durer_cast's
 * hit (the background on a miss); returns how many pixels differ from
 * their left neighbour's material (a check that bundles mix them). */
static int colors_match_shade(durer_scene *s, const durer_camera *c, int w, int h, int shadows, int surfaces)
{
    size_t n = (size_t)w * h, i;
    durer_framebuffer fb;
    durer_render_options o;
    durer_color background = durer_scene_get_background(s);
    uint32_t last = DURER_INVALID_ID;
    int x, y, changes = 0;
    memset(&fb, 0, sizeof fb);
    fb.width = w;
    fb.height = h;
    fb.color = (float *)malloc(3 * n * sizeof *fb.color);
    if (surfaces) fb.depth = (double *)malloc(n * sizeof *fb.depth);
    durer_render_options_default(&o);
    o.threads = 1;
    o.shadows = shadows;
    assert_int_equal(durer_render(s, c, &o, &fb), DURER_OK);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            durer_ray r;
            durer_hit hit;
            durer_color want = background;
            i = (size_t)y * w + x;
            assert_int_equal(durer_camera_ray(c, w, h, x + 0.5, y + 0.5, &r), DURER_OK);
            if (durer_cast(s, &r, &hit) == DURER_HIT) {
                assert_int_equal(durer_shade(s, &r, &hit, shadows, &want), DURER_OK);
                changes += x > 0 && hit.material_id != last;
                last = hit.material_id;
                if (surfaces) assert_true(fb.depth[i] == hit.t);
            } else if (surfaces) {
                assert_true(isinf(fb.depth[i]));
            }
            assert_true(fb.color[3 * i] == (float)want.r);
            assert_true(fb.color[3 * i + 1] == (float)want.g);
            assert_true(fb.color[3 * i + 2] == (float)want.b);
        }
    free(fb.color);
    free(fb.depth);
    return changes;
}

static void test_colors_match_shade(void **state)
{
    static const durer_camera_kind kinds[2] = {DURER_CAMERA_PERSPECTIVE, DURER_CAMERA_ORTHOGRAPHIC};
    durer_scene *s = mixed_scene();
    int k, shadows;
    (void)state;
    for (k = 0; k < 2; k++) {
        durer_camera c = camera(kinds[k]);
        for (shadows = 0; shadows < 2; shadows++) {
            assert_true(colors_match_shade(s, &c, 61, 47, shadows, shadows) > 50);
            colors_match_shade(s, &c, 6, 5, shadows, !shadows); /* partial bundles */
        }
    }
    durer_scene_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_colors_match_shade),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
