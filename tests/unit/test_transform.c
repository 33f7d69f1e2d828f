/* Transformed primitives: intersected in object space, t unchanged, normals
 * by the inverse transpose.  Every expected value is worked out by hand. */
#include "testutil.h"

static void translate(double m[16], double x, double y, double z)
{
    tidentity(m);
    m[3] = x;
    m[7] = y;
    m[11] = z;
}

static void scale(double m[16], double x, double y, double z)
{
    tidentity(m);
    m[0] = x;
    m[5] = y;
    m[10] = z;
}

/* A sphere (centre c, radius r) alone in a new group, instanced into the root. */
static durer_scene *instanced_sphere(const double m[16], uint32_t *sphere, uint32_t *inst)
{
    durer_scene *s = durer_scene_create();
    uint32_t g;
    assert_non_null(s);
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, g, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, sphere), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, inst), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

static void test_translate(void **state)
{
    double m[16];
    uint32_t sid, iid;
    durer_hit h;
    durer_scene *s;
    durer_ray r = tray(tv3(5, 0, 10), tv3(0, 0, -1));
    (void)state;
    translate(m, 5, 0, 0);
    s = instanced_sphere(m, &sid, &iid);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 9, 1e-15, 0);
    assert_vec_close(h.point, 5, 0, 1, 1e-15, 1e-15);
    assert_vec_close(h.normal, 0, 0, 1, 1e-15, 1e-15);
    assert_int_equal(h.object_id, sid);
    assert_int_equal(h.instance_id, iid);
    assert_true(h.front_face);
    durer_scene_free(s);
}

static void test_uniform_scale_keeps_world_t(void **state)
{
    double m[16];
    uint32_t sid, iid;
    durer_hit h;
    durer_scene *s;
    durer_ray r = tray(tv3(0, 0, 10), tv3(0, 0, -1));
    (void)state;
    scale(m, 2, 2, 2);
    s = instanced_sphere(m, &sid, &iid);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 8, 1e-15, 0); /* world radius 2 */
    /* unnormalised direction: t scales by 1/|d| */
    r.direction = tv3(0, 0, -4);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 2, 1e-15, 0);
    assert_vec_close(h.point, 0, 0, 2, 1e-15, 1e-15);
    durer_scene_free(s);
}

/* The squashed sphere: x^2/9 + y^2 + z^2 = 1.  The ray (1.5, 0.5, 10) - t z
 * meets it at z = sqrt(1 - 0.25 - 0.25); the normal is the gradient of the
 * implicit function, (x/9, y, z), normalised. */
static void test_anisotropic_normal(void **state)
{
    double m[16], z = sqrt(0.5);
    uint32_t sid, iid;
    durer_hit h;
    durer_scene *s;
    durer_vec3 g = tv3(1.5 / 9, 0.5, z);
    double gl = sqrt(g.x * g.x + g.y * g.y + g.z * g.z);
    durer_ray r = tray(tv3(1.5, 0.5, 10), tv3(0, 0, -1));
    (void)state;
    scale(m, 3, 1, 1);
    s = instanced_sphere(m, &sid, &iid);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 10 - z, 1e-14, 0);
    assert_vec_close(h.normal, g.x / gl, g.y / gl, g.z / gl, 1e-14, 1e-15);
    /* along the long axis */
    r = tray(tv3(10, 0, 0), tv3(-1, 0, 0));
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 7, 1e-15, 0);
    assert_vec_close(h.normal, 1, 0, 0, 1e-15, 1e-15);
    durer_scene_free(s);
}

/* A box rotated 90 degrees about z: [-1,1]x[-.5,.5]x[-.5,.5] becomes
 * [-.5,.5]x[-1,1]x[-.5,.5]. */
static void test_rotate(void **state)
{
    double m[16];
    uint32_t g, bid;
    durer_hit h;
    durer_scene *s = durer_scene_create();
    durer_ray r = tray(tv3(0, 10, 0), tv3(0, -1, 0));
    (void)state;
    tidentity(m);
    m[0] = 0;
    m[1] = -1; /* x' = -y */
    m[4] = 1;
    m[5] = 0; /* y' =  x */
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_box(s, g, tv3(-1, -.5, -.5), tv3(1, .5, .5), DURER_DEFAULT_MATERIAL, &bid),
                     DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 9, 1e-15, 0);
    assert_vec_close(h.normal, 0, 1, 0, 1e-15, 1e-15);
    r = tray(tv3(10, 0, 0), tv3(-1, 0, 0));
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 9.5, 1e-15, 0);
    assert_vec_close(h.normal, 1, 0, 0, 1e-15, 1e-15);
    durer_scene_free(s);
}

/* Shear x' = x + y/2 of the cube [-1,1]^3: the face x = 1 becomes the plane
 * x - y/2 = 1, normal (1, -1/2, 0) normalised. */
static void test_shear(void **state)
{
    double m[16];
    uint32_t g;
    durer_hit h;
    durer_scene *s = durer_scene_create();
    durer_ray r = tray(tv3(10, 0.5, 0), tv3(-1, 0, 0));
    (void)state;
    tidentity(m);
    m[1] = 0.5;
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_box(s, g, tv3(-1, -1, -1), tv3(1, 1, 1), DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 10 - 1.25, 1e-15, 0);
    assert_vec_close(h.normal, 2 / sqrt(5), -1 / sqrt(5), 0, 1e-15, 1e-15);
    durer_scene_free(s);
}

/* Nested: sphere in A; A translated by (1,0,0) into B; B scaled by 2 into
 * the root.  World sphere: centre (2,0,0), radius 2. */
static void test_nested(void **state)
{
    double t[16], sc[16];
    uint32_t a, b, sid, inner, outer;
    durer_hit h;
    durer_scene *s = durer_scene_create();
    durer_ray r = tray(tv3(2, 0, 10), tv3(0, 0, -1));
    (void)state;
    translate(t, 1, 0, 0);
    scale(sc, 2, 2, 2);
    assert_int_equal(durer_scene_add_group(s, &a), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &b), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, a, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, &sid), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, b, a, t, &inner), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, b, sc, &outer), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 8, 1e-15, 0);
    assert_vec_close(h.point, 2, 0, 2, 1e-15, 1e-15);
    assert_int_equal(h.instance_id, inner);
    assert_int_equal(h.object_id, sid);
    /* the world bounds follow both transforms */
    {
        durer_box bb;
        assert_int_equal(durer_scene_bounds(s, &bb), DURER_OK);
        assert_close(bb.min.x, 0, 0, 1e-9);
        assert_close(bb.max.x, 4, 1e-9, 0);
        assert_close(bb.max.z, 2, 1e-9, 0);
    }
    durer_scene_free(s);
}

/* One mesh, two instances: the same object id, different instance ids. */
static void test_instanced_mesh(void **state)
{
    static const uint32_t idx[] = {0, 1, 2};
    durer_vec3 v[3];
    double left[16], right[16];
    uint32_t g, mesh, il, ir;
    durer_hit h;
    durer_scene *s = durer_scene_create();
    durer_ray r;
    (void)state;
    v[0] = tv3(-1, -1, 0);
    v[1] = tv3(1, -1, 0);
    v[2] = tv3(0, 1, 0);
    translate(left, -3, 0, 0);
    translate(right, 3, 0, -2);
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_mesh(s, g, v, 3, idx, 1, DURER_DEFAULT_MATERIAL, &mesh), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, left, &il), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, right, &ir), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    r = tray(tv3(-3, 0, 5), tv3(0, 0, -1));
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 5, 1e-15, 0);
    assert_int_equal(h.object_id, mesh);
    assert_int_equal(h.instance_id, il);
    assert_vec_close(h.normal, 0, 0, 1, 0, 1e-15);
    r = tray(tv3(3, 0, 5), tv3(0, 0, -1));
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 7, 1e-15, 0);
    assert_int_equal(h.object_id, mesh);
    assert_int_equal(h.instance_id, ir);
    r = tray(tv3(0, 0, 5), tv3(0, 0, -1));
    assert_int_equal(durer_cast(s, &r, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_cast(s, &r, &h), DURER_MISS);
    durer_scene_free(s);
}

/* The lecture's option 2 (normalise, rescale t) gives the same answers. */
static void test_normalized_method(void **state)
{
    double m[16];
    uint32_t g;
    durer_hit h;
    durer_scene *s = durer_scene_create();
    durer_ray r = tray(tv3(1.5, 0.5, 10), tv3(0, 0, -1));
    (void)state;
    scale(m, 3, 1, 1);
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRANSFORM_METHOD, DURER_TRANSFORM_NORMALIZED), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, g, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 10 - sqrt(0.5), 1e-14, 0);
    r = tray(tv3(10, 0, 0), tv3(-1, 0, 0));
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 7, 1e-14, 0);
    durer_scene_free(s);
}

/* A direction near DBL_MAX through M^-1 = 2 overflows to infinity in object
 * space (a crash in the BVH walk before): the instance maps d 2^-e instead.
 * World sphere radius 0.5 at the origin, ray from x = -1e10 along 2^1023 x:
 * t = (1e10 - 0.5) / 2^1023, for every structure, both transform methods,
 * and through a CSG child. */
static void test_direction_overflowing_in_object_space(void **state)
{
    static const int accels[] = {DURER_ACCEL_NONE, DURER_ACCEL_BVH, DURER_ACCEL_GRID};
    const double want = (1e10 - 0.5) / 0x1p1023;
    double m[16];
    int a, method, csg;
    (void)state;
    scale(m, 0.5, 0.5, 0.5);
    for (csg = 0; csg < 2; csg++)
        for (method = 0; method < 2; method++)
            for (a = 0; a < 3; a++) {
                durer_scene *s = durer_scene_create();
                uint32_t g, kids, inst;
                durer_ray r = tray(tv3(-1e10, 0, 0), tv3(0x1p1023, 0, 0));
                durer_hit h;
                assert_int_equal(durer_scene_set_option(s, DURER_OPTION_ACCEL, accels[a]), DURER_OK);
                assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRANSFORM_METHOD, method), DURER_OK);
                assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
                assert_int_equal(durer_scene_add_sphere(s, g, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
                assert_int_equal(durer_scene_add_sphere(s, g, tv3(5, 5, 5), 1, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
                if (csg) { /* union of the instance and a sphere the ray misses */
                    assert_int_equal(durer_scene_add_group(s, &kids), DURER_OK);
                    assert_int_equal(durer_scene_add_instance(s, kids, g, m, &inst), DURER_OK);
                    assert_int_equal(durer_scene_add_sphere(s, kids, tv3(0, 9, 0), 1, DURER_DEFAULT_MATERIAL, NULL),
                                     DURER_OK);
                    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, kids, NULL), DURER_OK);
                } else {
                    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, &inst), DURER_OK);
                }
                assert_int_equal(durer_scene_commit(s), DURER_OK);
                assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
                assert_close(h.t, want, 1e-15, 0);
                assert_vec_close(h.normal, -1, 0, 0, 1e-15, 1e-15);
                r.tmax = h.t; /* and found again there */
                assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
                durer_scene_free(s);
            }
}

/* Nearly singular is refused too: condition number above 2^40. */
static void test_nearly_singular_refused(void **state)
{
    durer_scene *s = durer_scene_create();
    uint32_t g;
    double m[16];
    (void)state;
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, g, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    scale(m, 1, 1e-11, 1); /* condition 1e11: thin, but fine */
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_OK);
    scale(m, 1, 1e-13, 1); /* 1e13 */
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(durer_scene_error(s), "nearly so"));
    scale(m, 1e-13, 1e-13, 1e-13); /* uniform: condition 1, fine */
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_OK);
    { /* rank 1 (rows 0 and 1 equal, row 2 = -0.104 row 0): its cofactors and
         * det are rounding noise alike, giving an "inverse" of size 3 */
        const double r1[16] = {-12,
                               13.857349499525824,
                               9.7966251764570131,
                               -12,
                               -12,
                               13.857349499525824,
                               9.7966251764570131,
                               1.25,
                               1.25,
                               -1.4434739062006066,
                               -1.0204817892142724,
                               1,
                               0,
                               0,
                               0,
                               1};
        assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, r1, NULL), DURER_ERROR_INVALID_ARGUMENT);
    }
    durer_scene_free(s);
}

/* Normalised transforms and a direction of 1.3e-308: local t are scaled by
 * 1e308 on the way back, and the closest local hit (t in (-inf, inf], two
 * planes) had no finite world t, so durer_cast missed what durer_occluded
 * hit.  Both must agree, and the hit be there. */
static void test_normalized_tiny_direction(void **state)
{
    const double m[16] = {
        1, 0, 0, 0, 0, 0.10379435721925297, 0.99459877911117611, 0, 0, -0.99459877911117611, 0.10379435721925297,
        0, 0, 0, 0, 1};
    durer_scene *s = durer_scene_create();
    durer_ray r = tray(tv3(4.625, -4, 0), tv3(0, 0, 1.3048409837109585e-308));
    durer_hit h;
    uint32_t g;
    (void)state;
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRANSFORM_METHOD, DURER_TRANSFORM_NORMALIZED), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_plane(s, g, tv3(-1, -1, -1), -0.37096774193548387, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_OK);
    assert_int_equal(durer_scene_add_plane(s, g, tv3(-0.60246725352930086, 0.64793648021075756, 0.46605957348493088),
                                           0.46605957348493088, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    r.tmin = -INFINITY;
    assert_int_equal(durer_occluded(s, &r), durer_cast(s, &r, &h));
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_true(isfinite(h.t));
    durer_scene_free(s);
}

/* A ray that enters a scaled box exactly at tmin (through its corner edge)
 * and leaves it at t = 8.875 + 8.375 * 8.125 = 76.921875.  Under the
 * normalised method the local window starts at tmin rounded down, so the
 * box reported its entry, whose world t rounds to tmin and was refused:
 * the exit behind it was lost (a fuzz input; durer_occluded saw it). */
static void test_entry_at_tmin_keeps_the_exit(void **state)
{
    const durer_box_method boxes[] = {DURER_BOX_ROBUST, DURER_BOX_LECTURE};
    double m[16];
    int k;
    (void)state;
    scale(m, 8.125, 8.125, 8.125);
    for (k = 0; k < 2; k++) {
        durer_scene *s = durer_scene_create();
        durer_ray r = tray(tv3(8.875, 8.875, -0.875), tv3(-1, -1, -0.75));
        durer_hit h;
        uint32_t g;
        assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRANSFORM_METHOD, DURER_TRANSFORM_NORMALIZED),
                         DURER_OK);
        assert_int_equal(durer_scene_set_option(s, DURER_OPTION_BOX_METHOD, boxes[k]), DURER_OK);
        assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
        assert_int_equal(
            durer_scene_add_box(s, g, tv3(-8.375, -8.375, -8.375), tv3(0, 0, 0), DURER_DEFAULT_MATERIAL, NULL),
            DURER_OK);
        assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_OK);
        assert_int_equal(durer_scene_commit(s), DURER_OK);
        r.tmin = 8.875;
        assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
        assert_close(h.t, 76.921875, 1e-14, 0);
        assert_int_equal(durer_occluded(s, &r), DURER_HIT);
        durer_scene_free(s);
    }
}

static void test_bad_matrices(void **state)
{
    double m[16];
    uint32_t g;
    durer_scene *s = durer_scene_create();
    (void)state;
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    scale(m, 1, 0, 1);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(durer_scene_error(s), "singular"));
    tidentity(m);
    m[3] = NAN;
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_ERROR_INVALID_ARGUMENT);
    tidentity(m);
    m[7] = INFINITY;
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_ERROR_INVALID_ARGUMENT);
    tidentity(m);
    m[12] = 1; /* projective: not affine */
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, NULL, NULL), DURER_ERROR_INVALID_ARGUMENT);
    tidentity(m);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, 99, m, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_instance(s, g, g, m, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_instance(s, g, DURER_ROOT_GROUP, m, NULL), DURER_ERROR_INVALID_ARGUMENT);
    durer_scene_free(s);
}

static void test_cycles_and_depth(void **state)
{
    double m[16];
    uint32_t a, b, prev, next;
    int i;
    durer_scene *s = durer_scene_create();
    (void)state;
    tidentity(m);
    assert_int_equal(durer_scene_add_group(s, &a), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &b), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, a, b, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, b, a, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, a, m, NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(durer_scene_error(s), "contains itself"));
    durer_scene_free(s);

    /* DURER_MAX_NESTING levels are fine, one more is refused */
    for (i = 0; i < 2; i++) {
        int levels = DURER_MAX_NESTING + i, k;
        s = durer_scene_create();
        assert_int_equal(durer_scene_add_group(s, &prev), DURER_OK);
        assert_int_equal(durer_scene_add_sphere(s, prev, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
        for (k = 1; k < levels; k++) {
            assert_int_equal(durer_scene_add_group(s, &next), DURER_OK);
            assert_int_equal(durer_scene_add_instance(s, next, prev, m, NULL), DURER_OK);
            prev = next;
        }
        assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, prev, m, NULL), DURER_OK);
        if (i == 0) {
            durer_ray r = tray(tv3(0, 0, 5), tv3(0, 0, -1));
            durer_hit h;
            assert_int_equal(durer_scene_commit(s), DURER_OK);
            assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
            assert_close(h.t, 4, 1e-15, 0);
        } else {
            assert_int_equal(durer_scene_commit(s), DURER_ERROR_LIMIT);
        }
        durer_scene_free(s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_translate),
        cmocka_unit_test(test_uniform_scale_keeps_world_t),
        cmocka_unit_test(test_anisotropic_normal),
        cmocka_unit_test(test_rotate),
        cmocka_unit_test(test_shear),
        cmocka_unit_test(test_nested),
        cmocka_unit_test(test_instanced_mesh),
        cmocka_unit_test(test_normalized_method),
        cmocka_unit_test(test_bad_matrices),
        cmocka_unit_test(test_cycles_and_depth),
        cmocka_unit_test(test_direction_overflowing_in_object_space),
        cmocka_unit_test(test_nearly_singular_refused),
        cmocka_unit_test(test_normalized_tiny_direction),
        cmocka_unit_test(test_entry_at_tmin_keeps_the_exit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
