/* Render: hand-computed Phong values, hit buffers against durer_cast,
 * supersampling, shadows, checkers, and determinism across threads. */
#include "testutil.h"

#define SCENES DURER_SOURCE_DIR "/scenes"

#include <stdlib.h>

static durer_camera ortho(durer_vec3 at, double size)
{
    durer_camera c;
    memset(&c, 0, sizeof c);
    c.kind = DURER_CAMERA_ORTHOGRAPHIC;
    c.position = at;
    c.direction = tv3(0, 0, -1);
    c.up = tv3(0, 1, 0);
    c.size = size;
    return c;
}

static durer_material phong(durer_color d, durer_color s, double e)
{
    durer_material m;
    m.diffuse = d;
    m.specular = s;
    m.exponent = e;
    m.ambient = 1;
    return m;
}

/* Render one pixel of a w x h image; returns its colour. */
static durer_color render1(durer_scene *s, const durer_camera *c, int spp, int jitter, int shadows)
{
    float rgb[3];
    durer_framebuffer fb;
    durer_render_options o;
    durer_color out;
    memset(&fb, 0, sizeof fb);
    fb.width = fb.height = 1;
    fb.color = rgb;
    durer_render_options_default(&o);
    o.samples = spp;
    o.jitter = jitter;
    o.shadows = shadows;
    o.threads = 1;
    assert_int_equal(durer_render(s, c, &o, &fb), DURER_OK);
    out.r = rgb[0];
    out.g = rgb[1];
    out.b = rgb[2];
    return out;
}

/* Unit sphere seen head-on: N = L = V = R = +z, so
 * colour = ambient*diffuse + diffuse + specular. */
static void test_phong_directional(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_material m = phong(tcol(0.5, 0.4, 0.3), tcol(0.2, 0.2, 0.2), 10);
    durer_camera c = ortho(tv3(0, 0, 5), 1e-6);
    durer_color col;
    uint32_t mat;
    (void)state;
    assert_int_equal(durer_scene_add_material(s, &m, &mat), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(0, 0, 0), 1, mat, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_directional_light(s, tv3(0, 0, -1), tcol(1, 1, 1), NULL), DURER_OK);
    assert_int_equal(durer_scene_set_ambient(s, tcol(0.1, 0.1, 0.1)), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    col = render1(s, &c, 1, 0, 0);
    assert_close(col.r, 0.05 + 0.5 + 0.2, 1e-6, 0);
    assert_close(col.g, 0.04 + 0.4 + 0.2, 1e-6, 0);
    assert_close(col.b, 0.03 + 0.3 + 0.2, 1e-6, 0);
    durer_scene_free(s);
}

/* Point light at (0,1,2) over the hit point (0,0,1): L = (0,1,1)/sqrt2,
 * N.L = 1/sqrt2, R = (0,-1,1)/sqrt2, R.V = 1/sqrt2, spec = 2^-5 at e = 10.
 * Attenuation 1/(1 + 0.5 d + 0.25 d^2) with d = sqrt2. */
static void test_phong_point_light(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_material m = phong(tcol(0.5, 0.4, 0.3), tcol(0.2, 0.3, 0.4), 10);
    durer_camera c = ortho(tv3(0, 0, 5), 1e-6);
    durer_color col;
    double d = sqrt(2.0), att = 1 / (1 + 0.5 * d + 0.25 * d * d), nl = 1 / d, spec = 1.0 / 32;
    uint32_t mat;
    (void)state;
    assert_int_equal(durer_scene_add_material(s, &m, &mat), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(0, 0, 0), 1, mat, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_point_light(s, tv3(0, 1, 2), tcol(1, 0.5, 2), 1, 0.5, 0.25, NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    col = render1(s, &c, 1, 0, 0);
    assert_close(col.r, (0.5 * nl + 0.2 * spec) * 1 * att, 1e-6, 0);
    assert_close(col.g, (0.4 * nl + 0.3 * spec) * 0.5 * att, 1e-6, 0);
    assert_close(col.b, (0.3 * nl + 0.4 * spec) * 2 * att, 1e-6, 0);
    durer_scene_free(s);
}

/* A viewer off the normal, so that R.V and N.L differ: N = (0,0,1) on the
 * plane z = 0, V = L = (0, 0.6, 0.8).  N.L = 0.8, R = 2(N.L)N - L =
 * (0, -0.6, 0.8), R.V = 0.28: diffuse 0.5 * 0.8, specular 1 * 0.28^2. */
static void test_phong_off_the_normal(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_material m = phong(tcol(0.5, 0.5, 0.5), tcol(1, 1, 1), 2);
    durer_ray ray = tray(tv3(0, 3, 4), tv3(0, -0.6, -0.8));
    durer_hit hit;
    durer_color col;
    uint32_t mat;
    (void)state;
    assert_int_equal(durer_scene_add_material(s, &m, &mat), DURER_OK);
    assert_int_equal(durer_scene_add_plane(s, DURER_ROOT_GROUP, tv3(0, 0, 1), 0, mat, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_directional_light(s, tv3(0, -0.6, -0.8), tcol(1, 1, 1), NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_cast(s, &ray, &hit), DURER_HIT);
    assert_close(hit.t, 5, 1e-15, 0);
    assert_int_equal(durer_shade(s, &ray, &hit, 0, &col), DURER_OK);
    assert_close(col.r, 0.5 * 0.8 + 0.28 * 0.28, 1e-12, 0);
    assert_close(col.g, 0.5 * 0.8 + 0.28 * 0.28, 1e-12, 0);
    durer_scene_free(s);
}

/* Uniform in [0, 1): a 64-bit LCG's top 53 bits. */
static double rnd01(uint64_t *z)
{
    *z = *z * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*z >> 11) * 0x1p-53;
}
static durer_vec3 rnd_vec(uint64_t *z, double lo, double hi)
{
    double x = lo + (hi - lo) * rnd01(z), y = lo + (hi - lo) * rnd01(z);
    return tv3(x, y, lo + (hi - lo) * rnd01(z));
}

/* A lone convex object or plane casts no shadow on its own lit side: on
 * random tilted planes and spheres (hit points that are not exactly
 * representable), every hit shades the same with shadow rays as without. */
static void test_no_shadow_without_an_occluder(void **state)
{
    uint64_t z = 0x9E3779B97F4A7C15ull;
    int scene, shadowed = 0, lit = 0;
    (void)state;
    for (scene = 0; scene < 40; scene++) {
        durer_scene *s = durer_scene_create();
        durer_vec3 n = rnd_vec(&z, -0.5, 0.5), l = rnd_vec(&z, -0.5, 0.5), c = rnd_vec(&z, -2, 2),
                   p = rnd_vec(&z, -3, 3);
        double offset = 3 * rnd01(&z) - 1.5, radius = 0.3 + 2 * rnd01(&z);
        int k;
        n.z += 0.7; /* facing up, roughly */
        l.z -= 0.7; /* the light from above */
        p.z = 9;
        if (scene % 2)
            assert_int_equal(durer_scene_add_plane(s, DURER_ROOT_GROUP, n, offset, DURER_DEFAULT_MATERIAL, NULL),
                             DURER_OK);
        else
            assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, c, radius, DURER_DEFAULT_MATERIAL, NULL),
                             DURER_OK);
        assert_int_equal(durer_scene_add_directional_light(s, l, tcol(1, 1, 1), NULL), DURER_OK);
        assert_int_equal(durer_scene_add_point_light(s, p, tcol(1, 1, 1), 1, 0, 0, NULL), DURER_OK);
        assert_int_equal(durer_scene_commit(s), DURER_OK);
        for (k = 0; k < 500; k++) {
            durer_vec3 o = rnd_vec(&z, -4, 4), d = rnd_vec(&z, -0.5, 0.5);
            durer_ray ray;
            durer_hit hit;
            durer_color with, without;
            o.z = 8;
            d.z = -1;
            ray = tray(o, d);
            if (durer_cast(s, &ray, &hit) != DURER_HIT) continue;
            assert_int_equal(durer_shade(s, &ray, &hit, 1, &with), DURER_OK);
            assert_int_equal(durer_shade(s, &ray, &hit, 0, &without), DURER_OK);
            lit += without.r > 0;
            if (with.r != without.r || with.g != without.g || with.b != without.b) shadowed++;
        }
        durer_scene_free(s);
    }
    if (shadowed) print_error("%d of the hits were shadowed by nothing\n", shadowed);
    assert_int_equal(shadowed, 0);
    assert_true(lit > 5000); /* the test looked at lit points */
}

/* A light behind the surface adds nothing; a surface seen from behind is
 * shaded with its flipped normal. */
static void test_back_faces(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_material m = phong(tcol(0.5, 0.5, 0.5), tcol(0, 0, 0), 1);
    durer_camera c = ortho(tv3(0, 0, 5), 1e-6);
    durer_color col;
    uint32_t mat;
    (void)state;
    assert_int_equal(durer_scene_add_material(s, &m, &mat), DURER_OK);
    /* normal (v1-v0)x(v2-v0) = -z: facing away from the camera */
    assert_int_equal(
        durer_scene_add_triangle(s, DURER_ROOT_GROUP, tv3(-1, -1, 0), tv3(0, 1, 0), tv3(1, -1, 0), mat, NULL),
        DURER_OK);
    assert_int_equal(durer_scene_add_directional_light(s, tv3(0, 0, -1), tcol(1, 1, 1), NULL), DURER_OK);
    assert_int_equal(durer_scene_add_directional_light(s, tv3(0, 0, 1), tcol(5, 5, 5), NULL), DURER_OK); /* behind */
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    col = render1(s, &c, 1, 0, 0);
    assert_close(col.r, 0.5, 1e-7, 0);
    durer_scene_free(s);
}

/* Half a pixel covered: a regular 2x2 grid puts two samples on the box and
 * two on the background. */
static void test_supersampling(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_material m = phong(tcol(1, 1, 1), tcol(0, 0, 0), 1);
    durer_camera c = ortho(tv3(0, 0, 5), 2);
    durer_color col, a, b;
    uint32_t mat;
    (void)state;
    assert_int_equal(durer_scene_add_material(s, &m, &mat), DURER_OK);
    assert_int_equal(durer_scene_add_box(s, DURER_ROOT_GROUP, tv3(0, -5, -1), tv3(5, 5, 0), mat, NULL), DURER_OK);
    assert_int_equal(durer_scene_set_ambient(s, tcol(1, 1, 1)), DURER_OK); /* flat: hit = 1 */
    assert_int_equal(durer_scene_set_background(s, tcol(0, 0.25, 0)), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    col = render1(s, &c, 2, 0, 0);
    assert_close(col.r, 0.5, 1e-7, 0);
    assert_close(col.g, (1 + 1 + 0.25 + 0.25) / 4, 1e-7, 0);
    col = render1(s, &c, 4, 0, 0);
    assert_close(col.r, 0.5, 1e-7, 0);
    /* jitter: 8 of 16 strata lie on each side whatever the offsets */
    col = render1(s, &c, 4, 1, 0);
    assert_close(col.r, 0.5, 1e-7, 0);
    a = render1(s, &c, 3, 1, 0);
    b = render1(s, &c, 3, 1, 0);
    assert_true(a.r == b.r && a.g == b.g); /* seeded: deterministic */
    durer_scene_free(s);
}

/* A sphere between a plane and the light: its shadow only when asked. */
static void test_shadows(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_material m = phong(tcol(0.8, 0.8, 0.8), tcol(0, 0, 0), 1);
    durer_camera c;
    durer_color lit, dark;
    uint32_t mat;
    (void)state;
    memset(&c, 0, sizeof c);
    c.kind = DURER_CAMERA_ORTHOGRAPHIC;
    c.position = tv3(0, 10, 0);
    c.direction = tv3(0, -1, 0);
    c.up = tv3(0, 0, -1);
    c.size = 1e-6;
    assert_int_equal(durer_scene_add_material(s, &m, &mat), DURER_OK);
    assert_int_equal(durer_scene_add_plane(s, DURER_ROOT_GROUP, tv3(0, 1, 0), 0, mat, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(3, 3, 0), 1, mat, NULL), DURER_OK);
    /* light from (1,1,0)/sqrt2 direction: the ray from the origin toward it
     * passes through the sphere centre (3,3,0) */
    assert_int_equal(durer_scene_add_directional_light(s, tv3(-1, -1, 0), tcol(1, 1, 1), NULL), DURER_OK);
    assert_int_equal(durer_scene_set_ambient(s, tcol(0.1, 0.1, 0.1)), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    lit = render1(s, &c, 1, 0, 0);
    dark = render1(s, &c, 1, 0, 1);
    assert_close(lit.r, 0.08 + 0.8 / sqrt(2.0), 1e-6, 0);
    assert_close(dark.r, 0.08, 1e-6, 0);
    durer_scene_free(s);
}

/* A point light between the lit point and an occluder beyond it: the
 * shadow ray stops at the light, so the sphere behind casts no shadow and
 * the origin shades as analytic Phong, 0.08 + 0.8 N.L with N.L = 1/sqrt2;
 * with the light moved past the sphere the same point is in its shadow. */
static void test_occluder_behind_point_light(void **state)
{
    static const double light_at[2] = {1, 4}, expected_red[2] = {0.08 + 0.8 / 1.4142135623730951, 0.08};
    int k;
    (void)state;
    for (k = 0; k < 2; k++) {
        durer_scene *s = durer_scene_create();
        durer_material m = phong(tcol(0.8, 0.8, 0.8), tcol(0, 0, 0), 1);
        durer_camera c = ortho(tv3(0, 10, 0), 1e-6);
        uint32_t mat;
        c.direction = tv3(0, -1, 0);
        c.up = tv3(0, 0, -1);
        assert_int_equal(durer_scene_add_material(s, &m, &mat), DURER_OK);
        assert_int_equal(durer_scene_add_plane(s, DURER_ROOT_GROUP, tv3(0, 1, 0), 0, mat, NULL), DURER_OK);
        assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(3, 3, 0), 1, mat, NULL), DURER_OK);
        assert_int_equal(durer_scene_add_point_light(s, tv3(light_at[k], light_at[k], 0), tcol(1, 1, 1), 1, 0, 0, NULL),
                         DURER_OK);
        assert_int_equal(durer_scene_set_ambient(s, tcol(0.1, 0.1, 0.1)), DURER_OK);
        assert_int_equal(durer_scene_commit(s), DURER_OK);
        assert_close(render1(s, &c, 1, 0, 1).r, expected_red[k], 1e-6, 0);
        durer_scene_free(s);
    }
}

/* The plane z = offset under a checker of red and blue cells 0.5 wide. */
static durer_scene *checker_plane(double offset)
{
    durer_scene *s = durer_scene_create();
    durer_material red = phong(tcol(1, 0, 0), tcol(0, 0, 0), 1), blue = phong(tcol(0, 0, 1), tcol(0, 0, 0), 1);
    double m[16];
    uint32_t a, b, chk;
    tidentity(m);
    m[0] = m[5] = m[10] = 2; /* cells of 0.5 */
    assert_int_equal(durer_scene_add_material(s, &red, &a), DURER_OK);
    assert_int_equal(durer_scene_add_material(s, &blue, &b), DURER_OK);
    assert_int_equal(durer_scene_add_checker(s, m, a, b, &chk), DURER_OK);
    assert_int_equal(durer_scene_add_plane(s, DURER_ROOT_GROUP, tv3(0, 0, 1), offset, chk, NULL), DURER_OK);
    assert_int_equal(durer_scene_set_ambient(s, tcol(1, 1, 1)), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

/* Checker cells alternate with floor(x)+floor(y)+floor(z). */
static void test_checker(void **state)
{
    durer_scene *s = checker_plane(0.25);
    durer_camera c = ortho(tv3(0.5, 0.5, 5), 1e-6);
    durer_color col;
    (void)state;
    /* (0.5,0.5,0.25) -> (1,1,0.5): cell 1+1+0 = 2, even: red */
    col = render1(s, &c, 1, 0, 0);
    assert_close(col.r, 1, 0, 0);
    assert_close(col.b, 0, 0, 0);
    /* (0.25,0.5,0.25) -> (0.5,1,0.5): cell 0+1+0 odd: blue */
    c.position = tv3(0.25, 0.5, 5);
    col = render1(s, &c, 1, 0, 0);
    assert_close(col.b, 1, 0, 0);
    /* negative coordinates: (-0.25,0.5,0.25) -> (-0.5,1,0.5): -1+1+0 even: red */
    c.position = tv3(-0.25, 0.5, 5);
    col = render1(s, &c, 1, 0, 0);
    assert_close(col.r, 1, 0, 0);
    durer_scene_free(s);
    /* z counts too: the plane z = 0.75, (0.5,0.5,0.75) -> (1,1,1.5): 1+1+1 odd: blue
     * (tests/mutants/checker-cell-parity: only the plane z = 0.25 above, whose z cell is 0) */
    s = checker_plane(0.75);
    c.position = tv3(0.5, 0.5, 5);
    col = render1(s, &c, 1, 0, 0);
    assert_close(col.b, 1, 0, 0);
    assert_close(col.r, 0, 0, 0);
    durer_scene_free(s);
}

/* A scene with every primitive kind, for the buffer and thread tests. */
static durer_scene *busy_scene(void)
{
    static const uint32_t idx[] = {0, 1, 2, 0, 2, 3};
    durer_vec3 quad[4], poly[5];
    double m[16];
    uint32_t g, mat;
    durer_material mt = phong(tcol(0.7, 0.5, 0.3), tcol(0.5, 0.5, 0.5), 20);
    durer_scene *s = durer_scene_create();
    quad[0] = tv3(-2, -2, -3);
    quad[1] = tv3(2, -2, -3);
    quad[2] = tv3(2, 2, -3.5);
    quad[3] = tv3(-2, 2, -3.5);
    poly[0] = tv3(1, 1, -1);
    poly[1] = tv3(2, 1, -1);
    poly[2] = tv3(2, 2, -1);
    poly[3] = tv3(1.5, 1.4, -1);
    poly[4] = tv3(1, 2, -1);
    assert_int_equal(durer_scene_add_material(s, &mt, &mat), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(0, 0, 0), 1, mat, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_plane(s, DURER_ROOT_GROUP, tv3(0, 1, 0), -1.5, mat, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_box(s, DURER_ROOT_GROUP, tv3(-2, -1, -1), tv3(-1.2, 0.5, 0), mat, NULL), DURER_OK);
    assert_int_equal(
        durer_scene_add_triangle(s, DURER_ROOT_GROUP, tv3(1, -1, 0), tv3(2, -1, 0), tv3(1.5, 0, 0.5), mat, NULL),
        DURER_OK);
    assert_int_equal(durer_scene_add_polygon(s, DURER_ROOT_GROUP, poly, 5, mat, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_mesh(s, g, quad, 4, idx, 2, mat, NULL), DURER_OK);
    tidentity(m);
    m[0] = 1.5;
    m[1] = 0.3;
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_point_light(s, tv3(3, 4, 5), tcol(1, 1, 1), 1, 0, 0.01, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_directional_light(s, tv3(1, -1, -1), tcol(0.3, 0.3, 0.3), NULL), DURER_OK);
    assert_int_equal(durer_scene_set_ambient(s, tcol(0.1, 0.1, 0.1)), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

static durer_camera busy_camera(void)
{
    durer_camera c;
    memset(&c, 0, sizeof c);
    c.kind = DURER_CAMERA_PERSPECTIVE;
    c.position = tv3(0.5, 1, 6);
    c.direction = tv3(-0.05, -0.15, -1);
    c.up = tv3(0, 1, 0);
    c.fov_degrees = 50;
    return c;
}

typedef struct buffers {
    float *color;
    double *depth, *normal, *position;
    uint32_t *id;
} buffers;

static void fb_alloc(durer_framebuffer *fb, buffers *b, int w, int h)
{
    size_t n = (size_t)w * h;
    b->color = calloc(3 * n, sizeof(float));
    b->depth = calloc(n, sizeof(double));
    b->normal = calloc(3 * n, sizeof(double));
    b->position = calloc(3 * n, sizeof(double));
    b->id = calloc(n, sizeof(uint32_t));
    fb->width = w;
    fb->height = h;
    fb->color = b->color;
    fb->depth = b->depth;
    fb->normal = b->normal;
    fb->position = b->position;
    fb->object_id = b->id;
}

static void fb_free(buffers *b)
{
    free(b->color);
    free(b->depth);
    free(b->normal);
    free(b->position);
    free(b->id);
}

/* Every hit buffer equals what durer_cast says for the pixel-centre ray. */
static void test_buffers_match_cast(void **state)
{
    enum { W = 41, H = 29 };
    durer_scene *s = busy_scene();
    durer_camera c = busy_camera();
    durer_framebuffer fb;
    buffers b;
    durer_render_options o;
    int x, y, hits = 0, kinds[8] = {0};
    (void)state;
    fb_alloc(&fb, &b, W, H);
    durer_render_options_default(&o);
    o.samples = 2;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_OK);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            durer_ray r;
            durer_hit h;
            size_t i = (size_t)y * W + x;
            assert_int_equal(durer_camera_ray(&c, W, H, x + 0.5, y + 0.5, &r), DURER_OK);
            if (durer_cast(s, &r, &h) == DURER_HIT) {
                hits++;
                assert_true(b.depth[i] == h.t);
                assert_int_equal(b.id[i], h.object_id);
                assert_true(b.normal[3 * i] == h.normal.x && b.normal[3 * i + 1] == h.normal.y &&
                            b.normal[3 * i + 2] == h.normal.z);
                assert_true(b.position[3 * i] == h.point.x && b.position[3 * i + 2] == h.point.z);
                if (h.object_id < 8) kinds[h.object_id]++;
            } else {
                assert_true(isinf(b.depth[i]));
                assert_int_equal(b.id[i], DURER_INVALID_ID);
                assert_true(b.normal[3 * i] == 0 && b.position[3 * i + 1] == 0);
            }
        }
    assert_true(hits > W * H / 4);
    for (x = 0; x < 6; x++) assert_true(kinds[x] > 0); /* every object is in view */
    fb_free(&b);
    durer_scene_free(s);
}

/* The same bytes for 1, 2 and 7 threads, with jittered supersampling. */
static void test_deterministic_threads(void **state)
{
    enum { W = 37, H = 23 };
    durer_scene *s = busy_scene();
    durer_camera c = busy_camera();
    durer_framebuffer fb[3];
    buffers b[3];
    int threads[3] = {1, 2, 7}, k;
    (void)state;
    for (k = 0; k < 3; k++) {
        durer_render_options o;
        fb_alloc(&fb[k], &b[k], W, H);
        durer_render_options_default(&o);
        o.samples = 3;
        o.jitter = 1;
        o.seed = 1234;
        o.shadows = 1;
        o.threads = threads[k];
        assert_int_equal(durer_render(s, &c, &o, &fb[k]), DURER_OK);
    }
    for (k = 1; k < 3; k++) {
        assert_memory_equal(b[0].color, b[k].color, 3 * W * H * sizeof(float));
        assert_memory_equal(b[0].depth, b[k].depth, W * H * sizeof(double));
        assert_memory_equal(b[0].normal, b[k].normal, 3 * W * H * sizeof(double));
        assert_memory_equal(b[0].id, b[k].id, W * H * sizeof(uint32_t));
    }
    for (k = 0; k < 3; k++) fb_free(&b[k]);
    durer_scene_free(s);
}

static void count_progress(void *user, double f)
{
    double *last = (double *)user;
    assert_true(f > *last);
    *last = f;
}

typedef struct progress_log {
    double f[64];
    int n;
} progress_log;
static void log_progress(void *user, double f)
{
    progress_log *log = (progress_log *)user;
    if (log->n < 64) log->f[log->n] = f;
    log->n++;
}

/* On one thread the tiles finish in order, and each report is the share of
 * pixels done: a 40 x 20 image in 16-pixel tiles has tiles of 256, 256, 128
 * pixels in the first row and 64, 64, 32 in the second, so the fractions
 * are their running sums over 800, not the tile counts 1/6, 2/6, ... */
static void test_progress_counts_pixels(void **state)
{
    static const double tile_pixels[6] = {256, 256, 128, 64, 64, 32};
    durer_scene *s = busy_scene();
    durer_camera c = busy_camera();
    durer_framebuffer fb;
    durer_render_options o;
    float rgb[3 * 40 * 20];
    progress_log log;
    double sum = 0;
    int k;
    (void)state;
    memset(&fb, 0, sizeof fb);
    memset(&log, 0, sizeof log);
    fb.width = 40;
    fb.height = 20;
    fb.color = rgb;
    durer_render_options_default(&o);
    o.threads = 1;
    o.progress = log_progress;
    o.progress_user = &log;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_OK);
    assert_int_equal(log.n, 6);
    for (k = 0; k < 6; k++) {
        sum += tile_pixels[k];
        assert_close(log.f[k], sum / 800, 1e-15, 0);
    }
    durer_scene_free(s);
}

static void test_options_and_errors(void **state)
{
    durer_scene *s = busy_scene();
    durer_scene *open = durer_scene_create();
    durer_camera c = busy_camera();
    durer_framebuffer fb;
    durer_render_options o;
    float rgb[3 * 40 * 40];
    double last = 0;
    (void)state;
    memset(&fb, 0, sizeof fb);
    fb.width = fb.height = 40;
    fb.color = rgb;
    durer_render_options_default(&o);
    assert_int_equal(o.samples, 1);
    assert_true(isnan(o.tmin) && isinf(o.tmax));
    assert_int_equal(durer_render(open, &c, &o, &fb), DURER_ERROR_NOT_COMMITTED);
    assert_int_equal(durer_render(NULL, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    o.samples = 0;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    o.samples = 1000;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    o.samples = 1;
    o.threads = -1;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    o.threads = 2;
    o.tmin = 5;
    o.tmax = 1;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    fb.width = 0;
    durer_render_options_default(&o);
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    fb.width = 40;
    o.progress = count_progress;
    o.progress_user = &last;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_OK);
    assert_close(last, 1, 0, 0);
    /* a tmax short of everything: all background */
    o.progress = NULL;
    o.tmax = 1e-3;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_OK);
    assert_true(rgb[0] == 0.5f && rgb[3 * 40 * 40 - 1] == 0.5f);
    durer_scene_free(s);
    durer_scene_free(open);
}

/* A region's buffers hold exactly the same pixels of the whole image, bit
 * for bit, for every option that changes pixels: the jitter stream is the
 * absolute pixel's, and tiles and bundles sit on the whole image's grid. */
static void expect_region_is_crop(durer_scene *s, const durer_camera *c, const durer_render_options *base,
                                  const buffers *whole, int w, int h, int x0, int x1, int y0, int y1)
{
    durer_framebuffer fb;
    buffers b;
    durer_render_options o = *base;
    int rw = x1 - x0, y;
    size_t n = (size_t)rw * (y1 - y0);
    fb_alloc(&fb, &b, rw, y1 - y0);
    /* NaN and 0xFFFFFFFF in every pixel the render would forget */
    memset(b.color, 0xFF, 3 * n * sizeof(float));
    memset(b.depth, 0xFF, n * sizeof(double));
    memset(b.normal, 0xFF, 3 * n * sizeof(double));
    memset(b.position, 0xFF, 3 * n * sizeof(double));
    memset(b.id, 0xFF, n * sizeof(uint32_t));
    fb.width = w;
    fb.height = h;
    o.region.x0 = x0;
    o.region.x1 = x1;
    o.region.y0 = y0;
    o.region.y1 = y1;
    assert_int_equal(durer_render(s, c, &o, &fb), DURER_OK);
    for (y = y0; y < y1; y++) {
        size_t from = (size_t)y * w + x0, to = (size_t)(y - y0) * rw;
        assert_memory_equal(whole->color + 3 * from, b.color + 3 * to, 3 * rw * sizeof(float));
        assert_memory_equal(whole->depth + from, b.depth + to, rw * sizeof(double));
        assert_memory_equal(whole->normal + 3 * from, b.normal + 3 * to, 3 * rw * sizeof(double));
        assert_memory_equal(whole->position + 3 * from, b.position + 3 * to, 3 * rw * sizeof(double));
        assert_memory_equal(whole->id + from, b.id + to, rw * sizeof(uint32_t));
    }
    fb_free(&b);
}

static void test_region_is_crop(void **state)
{
    enum { W = 45, H = 37 };
    /* odd corners, one pixel, a band, a column, the last corner, the whole */
    static const int regions[][4] = {{5, 23, 3, 30}, {17, 18, 9, 10}, {0, W, 16, 32}, {44, 45, 0, H},
                                     {31, 45, 29, 37}, {0, W, 0, H}};
    static const int options[][4] = {/* samples, jitter, seed, shadows */
                                     {1, 0, 0, 0}, {3, 0, 0, 0}, {1, 1, 7, 0}, {4, 1, 99, 1}, {1, 0, 0, 1}};
    durer_scene *s = busy_scene();
    durer_camera c = busy_camera();
    size_t k, r;
    (void)state;
    for (k = 0; k < sizeof options / sizeof options[0]; k++) {
        durer_framebuffer fb;
        buffers whole;
        durer_render_options o;
        durer_render_options_default(&o);
        o.samples = options[k][0];
        o.jitter = options[k][1];
        o.seed = (uint32_t)options[k][2];
        o.shadows = options[k][3];
        o.threads = 2;
        fb_alloc(&fb, &whole, W, H);
        assert_int_equal(durer_render(s, &c, &o, &fb), DURER_OK);
        for (r = 0; r < sizeof regions / sizeof regions[0]; r++)
            expect_region_is_crop(s, &c, &o, &whole, W, H, regions[r][0], regions[r][1], regions[r][2],
                                  regions[r][3]);
        fb_free(&whole);
    }
    durer_scene_free(s);
}

/* Bounds that are empty, reversed or outside the image are refused. */
static void test_region_bounds(void **state)
{
    static const int bad[][4] = {{-1, 4, 0, 4}, {0, 41, 0, 4}, {4, 4, 0, 4}, {5, 4, 0, 4},
                                 {0, 4, -1, 4}, {0, 4, 0, 41}, {0, 4, 3, 3}, {0, 0, 0, 4}};
    durer_scene *s = busy_scene();
    durer_camera c = busy_camera();
    durer_framebuffer fb;
    durer_render_options o;
    float rgb[3 * 40 * 40];
    size_t k;
    (void)state;
    memset(&fb, 0, sizeof fb);
    fb.width = fb.height = 40;
    fb.color = rgb;
    durer_render_options_default(&o);
    assert_true(o.region.x0 == 0 && o.region.x1 == 0 && o.region.y0 == 0 && o.region.y1 == 0);
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        o.region.x0 = bad[k][0];
        o.region.x1 = bad[k][1];
        o.region.y0 = bad[k][2];
        o.region.y1 = bad[k][3];
        assert_int_equal(durer_render(s, &c, &o, &fb), DURER_ERROR_INVALID_ARGUMENT);
    }
    o.region.x0 = 0;
    o.region.x1 = 40;
    o.region.y0 = 39;
    o.region.y1 = 40;
    assert_int_equal(durer_render(s, &c, &o, &fb), DURER_OK);
    durer_scene_free(s);
}

/* An allocator that counts the calls that take memory. */
typedef struct counted {
    int takes;
} counted;
static void *counted_alloc(void *user, size_t size)
{
    ((counted *)user)->takes++;
    return malloc(size);
}
static void *counted_realloc(void *user, void *p, size_t old_size, size_t new_size)
{
    (void)old_size;
    ((counted *)user)->takes++;
    return realloc(p, new_size);
}
static void counted_free(void *user, void *p, size_t size)
{
    (void)user;
    (void)size;
    free(p);
}

/* Casts allocate nothing: no call of the scene's allocator from the first
 * pixel to the last, with shadows and supersamples, on scenes of CSG
 * (nested, several spans per ray), instances of instances and meshes. */
static void test_render_allocates_nothing(void **state)
{
    static const char *const files[] = {"csg_nested.txt", "csg_union.txt", "csg_mesh_bite.txt",
                                        "transform_nested.txt", "mesh_instanced.txt", "demo.txt"};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof files / sizeof files[0]; i++) {
        char path[1024];
        counted c = {0};
        durer_allocator a = {counted_alloc, counted_realloc, counted_free, NULL};
        durer_scene *s = NULL;
        durer_camera cam;
        durer_framebuffer fb;
        durer_render_options o;
        float color[3 * 24 * 20];
        a.user = &c;
        snprintf(path, sizeof path, "%s/%s", SCENES, files[i]);
        assert_int_equal(durer_scene_create_with(&a, &s), DURER_OK);
        assert_int_equal(durer_scene_load(s, test_data(path)), DURER_OK);
        assert_int_equal(durer_scene_commit(s), DURER_OK);
        assert_int_equal(durer_scene_get_camera(s, &cam), DURER_OK);
        memset(&fb, 0, sizeof fb);
        fb.width = 24;
        fb.height = 20;
        fb.color = color;
        durer_render_options_default(&o);
        o.threads = 1;
        o.shadows = 1;
        o.samples = 2;
        c.takes = 0;
        assert_int_equal(durer_render(s, &cam, &o, &fb), DURER_OK);
        if (c.takes) fail_msg("%s: %d allocations during the render", files[i], c.takes);
        durer_scene_free(s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_phong_directional),
        cmocka_unit_test(test_render_allocates_nothing),
        cmocka_unit_test(test_phong_point_light),
        cmocka_unit_test(test_back_faces),
        cmocka_unit_test(test_supersampling),
        cmocka_unit_test(test_shadows),
        cmocka_unit_test(test_occluder_behind_point_light),
        cmocka_unit_test(test_checker),
        cmocka_unit_test(test_buffers_match_cast),
        cmocka_unit_test(test_deterministic_threads),
        cmocka_unit_test(test_options_and_errors),
        cmocka_unit_test(test_region_is_crop),
        cmocka_unit_test(test_region_bounds),
        cmocka_unit_test(test_progress_counts_pixels),
        cmocka_unit_test(test_phong_off_the_normal),
        cmocka_unit_test(test_no_shadow_without_an_occluder),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
