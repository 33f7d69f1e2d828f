/* test_world.c -- the lecture's Option 1 (DURER_TRANSFORM_WORLD_SPACE):
 * transformed primitives copied into world space at commit.  Analytic
 * answers for a sheared sphere (an ellipsoid), a rotated box, a sheared
 * plane, a mirrored triangle and a cut sphere (CSG); the quadric's and the
 * parallelepiped's point_error and refusal checked in exact arithmetic
 * against the copies as stored; the same ids, normals and small bounds as
 * Option 2 on random scenes of nested instances and nested CSG; every
 * structure equal to brute force; no crack on the shared edges of a
 * transformed mesh; the copies' memory, and no leak when an allocation
 * fails; and the refusal of a graph that would copy too much. */
#include "accel_scenes.h"
#include "exact_sign.h"
#include "internals.h"
#include "parse_helpers.h"
#include "shapes/world_shapes.h"

#include <dirent.h>
#include <limits.h>

static void matrix(double m[16], double a, double b, double c, double tx, double d, double e, double f, double ty,
                   double g, double h, double k, double tz)
{
    const double v[16] = {a, b, c, tx, d, e, f, ty, g, h, k, tz, 0, 0, 0, 1};
    memcpy(m, v, sizeof v);
}

/* A scene of group 1 (filled by the caller) instanced once from the root
 * by m, under transform method `method`. */
static durer_scene *one_instance(int method, uint32_t *group)
{
    durer_scene *s = durer_scene_create();
    assert_non_null(s);
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRANSFORM_METHOD, method), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, group), DURER_OK);
    return s;
}

static void place(durer_scene *s, uint32_t group, const double m[16])
{
    uint32_t inst;
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, group, m, &inst), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
}

static durer_hit cast(const durer_scene *s, durer_vec3 o, durer_vec3 d)
{
    durer_ray r = tray(o, d);
    durer_hit h;
    r.tmin = 0;
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    return h;
}

/* The unit sphere under p = A q + (100, 0, 0), A = [2 1 0; 0 1 0; 0 0 1]
 * (a shear: an ellipsoid).  The ray y = 0.6, z = 0 along +x meets it where
 * q = A^-1 (p - t0) = (0.5 (x - 100) - 0.3, 0.6, 0) has |q| = 1: x - 100 =
 * 2 (0.3 - 0.8) = -1, so t = 109 from x = -10 (q = (-0.8, 0.6, 0)), and the normal is
 * A^-T q = (-0.4, 1, 0) normalised.  The slide's M Q M^-1 gives another
 * surface (and t). */
static void test_sheared_sphere_is_the_ellipsoid(void **state)
{
    double m[16];
    uint32_t g, id;
    durer_scene *s = one_instance(DURER_TRANSFORM_WORLD_SPACE, &g);
    durer_hit h;
    durer_world_stats ws;
    (void)state;
    assert_int_equal(durer_scene_add_sphere(s, g, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    matrix(m, 2, 1, 0, 100, 0, 1, 0, 0, 0, 0, 1, 0);
    place(s, g, m);
    h = cast(s, tv3(-10, 0.6, 0), tv3(1, 0, 0));
    assert_close(h.t, 109, 1e-14, 0);
    assert_vec_close(h.normal, -0.4 / sqrt(1.16), 1 / sqrt(1.16), 0, 1e-14, 1e-15);
    assert_int_equal(h.object_id, id);
    assert_int_equal(h.instance_id, 0);
    /* from inside (the centre, (100, 0, 0) = q 0): the far side, q = (1, 0, 0) at x = 102 */
    h = cast(s, tv3(100, 0, 0), tv3(1, 0, 0));
    assert_close(h.t, 2, 1e-15, 0);
    assert_vec_close(h.normal, 1 / sqrt(2), -1 / sqrt(2), 0, 1e-15, 1e-15);
    assert_int_equal(durer_scene_world_stats(s, &ws), DURER_OK);
    assert_int_equal(ws.copies, 1);
    assert_int_equal(ws.kept_instances, 0);
    durer_scene_free(s);
}

/* Hits of world-space copies carry a bound too: the ellipsoid's hit at
 * q = (-0.8, 0.6, 0) above (x = 99, y = 0.6, z = 0) and the prism's entry
 * lie within point_error of the reported point along the normal, the bound is finite
 * and small, and rays spawned off them do not find their surface again:
 * outward (convex solids: never again), inward (the far side, at the t the
 * analytic solid gives). */
static void test_copies_carry_error_bounds_and_spawn(void **state)
{
    double m[16];
    uint32_t g, id;
    int k;
    (void)state;
    for (k = 0; k < 2; k++) {
        durer_scene *s = one_instance(DURER_TRANSFORM_WORLD_SPACE, &g);
        durer_hit h, far;
        durer_ray out;
        durer_vec3 exact;
        if (k == 0) {
            assert_int_equal(durer_scene_add_sphere(s, g, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
            matrix(m, 2, 1, 0, 100, 0, 1, 0, 0, 0, 0, 1, 0);
            exact = tv3(99, 0.6, 0);
        } else {
            const double c = sqrt(0.5);
            assert_int_equal(durer_scene_add_box(s, g, tv3(-1, -1, -1), tv3(1, 1, 1), DURER_DEFAULT_MATERIAL, &id),
                             DURER_OK);
            matrix(m, c, -c, 0, 0, c, c, 0, 0, 0, 0, 3, 0);
            exact = tv3(0.6 - sqrt(2), 0.6, 0); /* entry at y = 0.6: -x + y = sqrt 2 */
        }
        place(s, g, m);
        h = cast(s, tv3(-10, 0.6, 0), tv3(1, 0, 0));
        assert_true(isfinite(h.point_error.x) && isfinite(h.point_error.y) && isfinite(h.point_error.z));
        assert_true(h.point_error.x < 1e-12 && h.point_error.y < 1e-12 && h.point_error.z < 1e-12);
        /* the exact surface point within the bound along the normal (point_error's meaning: docs/accuracy.md) */
        assert_true(fabs((exact.x - h.point.x) * h.normal.x + (exact.y - h.point.y) * h.normal.y +
                         (exact.z - h.point.z) * h.normal.z) <=
                    fabs(h.normal.x) * h.point_error.x + fabs(h.normal.y) * h.point_error.y +
                        fabs(h.normal.z) * h.point_error.z);
        /* outward: back along -x, away from a convex solid */
        assert_int_equal(durer_spawn_ray(&h, tv3(-1, 0.3, 0.1), &out), DURER_OK);
        assert_int_equal(durer_occluded(s, &out), DURER_MISS);
        /* inward: along +x to the far side (the ellipsoid's q = (0.8, 0.6, 0) at x = 102.2, the prism's exit x = sqrt 2 - 0.6) */
        assert_int_equal(durer_spawn_ray(&h, tv3(1, 0, 0), &out), DURER_OK);
        assert_int_equal(durer_cast(s, &out, &far), DURER_HIT);
        assert_close(out.origin.x + far.t, k == 0 ? 102.2 : sqrt(2) - 0.6, 1e-12, 1e-12);
        durer_scene_free(s);
    }
}

/* The cube [-1, 1]^3 turned 45 degrees about z and stretched 3x along z is
 * the prism |x| + |y| <= sqrt 2, |z| <= 3.  The ray y = 0.5 along +x from
 * x = -10 enters at x = 0.5 - sqrt 2, through the face -x + y = sqrt 2. */
static void test_rotated_box_is_the_prism(void **state)
{
    double m[16], c = sqrt(0.5);
    uint32_t g, id;
    durer_scene *s = one_instance(DURER_TRANSFORM_WORLD_SPACE, &g);
    durer_hit h;
    (void)state;
    assert_int_equal(durer_scene_add_box(s, g, tv3(-1, -1, -1), tv3(1, 1, 1), DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    matrix(m, c, -c, 0, 0, c, c, 0, 0, 0, 0, 3, 0);
    place(s, g, m);
    h = cast(s, tv3(-10, 0.5, 0), tv3(1, 0, 0));
    assert_close(h.t, 10.5 - sqrt(2), 1e-15, 0);
    assert_vec_close(h.normal, -c, c, 0, 1e-15, 1e-15);
    assert_true(h.front_face);
    /* down from above: the top face z = 3, normal +z */
    h = cast(s, tv3(0.1, 0.2, 10), tv3(0, 0, -1));
    assert_close(h.t, 7, 1e-15, 0);
    assert_vec_close(h.normal, 0, 0, 1, 0, 1e-15);
    /* from inside: the exit, through the face x + y = sqrt 2 at x = y = sqrt 0.5 */
    h = cast(s, tv3(0, 0, 0), tv3(1, 1, 0));
    assert_close(h.t, c, 1e-15, 0);
    assert_vec_close(h.normal, c, c, 0, 1e-15, 1e-15);
    /* beside it: a miss */
    {
        durer_ray r = tray(tv3(-10, 1.5, 0), tv3(1, 0, 0));
        assert_int_equal(durer_cast(s, &r, &h), DURER_MISS);
    }
    durer_scene_free(s);
}

/* The plane y = 0 under the shear y' = x + y is y' - x' = 0: normal
 * M^-T (0, 1, 0) = (-1, 1, 0) normalised, not M (0, 1, 0) = (0, 1, 0); and
 * the polygon in it likewise. */
static void test_sheared_plane_goes_through_the_inverse_transpose(void **state)
{
    double m[16];
    const durer_vec3 square[4] = {{-5, 0, -5}, {5, 0, -5}, {5, 0, 5}, {-5, 0, 5}};
    int shape;
    (void)state;
    for (shape = 0; shape < 2; shape++) {
        uint32_t g, id;
        durer_scene *s = one_instance(DURER_TRANSFORM_WORLD_SPACE, &g);
        durer_hit h;
        if (shape == 0)
            assert_int_equal(durer_scene_add_plane(s, g, tv3(0, 1, 0), 0, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
        else assert_int_equal(durer_scene_add_polygon(s, g, square, 4, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
        matrix(m, 1, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0);
        place(s, g, m);
        h = cast(s, tv3(2, -5, 1), tv3(0, 1, 0)); /* meets y' = x' = 2 */
        assert_close(h.t, 7, 1e-15, 0);
        /* Newell's normal of the square (its vertex order) is -y */
        assert_vec_close(h.normal, shape ? sqrt(0.5) : -sqrt(0.5), shape ? -sqrt(0.5) : sqrt(0.5), 0, 1e-15, 1e-15);
        assert_int_equal(h.object_id, id);
        durer_scene_free(s);
    }
}

/* A mirror (x -> -x), scaled by 2 and lifted to z = 5: the triangle's
 * world vertices wind the other way, but the normal is still M^-T n =
 * +z, as Option 2 says; u and v are the barycentrics of the same
 * vertices. */
static void test_mirrored_triangle_keeps_its_normal(void **state)
{
    double m[16];
    int method;
    (void)state;
    for (method = 0; method < DURER_TRANSFORM_METHOD_COUNT; method++) {
        uint32_t g, id;
        durer_scene *s = one_instance(method, &g);
        durer_hit h;
        assert_int_equal(
            durer_scene_add_triangle(s, g, tv3(0, 0, 0), tv3(1, 0, 0), tv3(0, 1, 0), DURER_DEFAULT_MATERIAL, &id),
            DURER_OK);
        matrix(m, -2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 5);
        place(s, g, m);
        h = cast(s, tv3(-0.5, 0.5, 10), tv3(0, 0, -1));
        assert_close(h.t, 5, 1e-15, 0);
        assert_vec_close(h.normal, 0, 0, 1, 0, 1e-15);
        assert_close(h.u, 0.25, 1e-15, 0);
        assert_close(h.v, 0.25, 1e-15, 0);
        assert_true(h.front_face);
        durer_scene_free(s);
    }
}

/* -------------------------------------------------- a random scene */

/* Random invertible affine maps of moderate condition, far from the origin
 * at times. */
static void sheared_matrix(rng *r, double m[16], double far)
{
    int i;
    for (i = 0; i < 12; i++) m[i] = rnd_in(r, -1, 1) + (i % 5 == 0 ? 2 : 0);
    m[3] = rnd_in(r, -far, far);
    m[7] = rnd_in(r, -far, far);
    m[11] = rnd_in(r, -far, far);
    m[12] = m[13] = m[14] = 0;
    m[15] = 1;
}

/* A scene under transform method `method` and structure `accel`, with n
 * materials told apart by their colour. */
static void set_methods(durer_scene *s, int method, int accel, uint32_t *mat, int n)
{
    int k;
    assert_non_null(s);
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRANSFORM_METHOD, method), DURER_OK);
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_ACCEL, accel), DURER_OK);
    for (k = 0; k < n; k++) {
        durer_material mt;
        memset(&mt, 0, sizeof mt);
        mt.diffuse = tcol(0.1 * k, 0.5, 0.5);
        assert_int_equal(durer_scene_add_material(s, &mt, &mat[k]), DURER_OK);
    }
}
static durer_scene *method_scene(int method, int accel, uint32_t *mat, int n)
{
    durer_scene *s = durer_scene_create();
    set_methods(s, method, accel, mat, n);
    return s;
}

/* Group 1: a sphere, a box, a triangle, a polygon and a small mesh; group
 * 2: an instance of group 1 and a sphere; group 3: a CSG object (a box
 * less a sphere); the root:
 * instances of all three, a sphere of its own and a plane far below.
 * Materials tell the copies' objects apart. */
static durer_scene *random_scene(int method, int accel, uint64_t seed)
{
    uint32_t g1, g2, g3, kids, id, mat[4];
    durer_scene *s = method_scene(method, accel, mat, 4);
    const durer_vec3 quad[4] = {{-1, -1, 0.5}, {1, -1, 0.5}, {1, 1, 0.7}, {-1, 1, 0.7}};
    double m[16];
    rng r;
    int k;
    r.s = seed;
    assert_int_equal(durer_scene_add_group(s, &g1), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &g2), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, g1, tv3(0.3, 0, 0), 0.8, mat[0], &id), DURER_OK);
    assert_int_equal(durer_scene_add_box(s, g1, tv3(1, 1, 1), tv3(2, 1.5, 3), mat[1], &id), DURER_OK);
    assert_int_equal(durer_scene_add_triangle(s, g1, tv3(-2, 0, 0), tv3(-1, 1, 0), tv3(-2, 1, 1), mat[2], &id),
                     DURER_OK);
    assert_int_equal(durer_scene_add_polygon(s, g1, quad, 4, mat[3], &id), DURER_OK);
    add_height_field(s, g1, 6, 2, 0.3, seed + 1);
    sheared_matrix(&r, m, 3);
    assert_int_equal(durer_scene_add_instance(s, g2, g1, m, &id), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, g2, tv3(0, 2, 0), 0.5, mat[1], &id), DURER_OK);
    for (k = 0; k < 6; k++) {
        sheared_matrix(&r, m, 20);
        assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, k % 2 ? g1 : g2, m, &id), DURER_OK);
    }
    assert_int_equal(durer_scene_add_group(s, &g3), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &kids), DURER_OK);
    assert_int_equal(durer_scene_add_box(s, kids, tv3(-2, -2, -2), tv3(2, 2, 2), mat[0], &id), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, kids, tv3(1, 1, 1), 1.8, mat[1], &id), DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, g3, DURER_CSG_DIFFERENCE, kids, &id), DURER_OK);
    sheared_matrix(&r, m, 20);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g3, m, &id), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(0, 0, 0), 2, mat[2], &id), DURER_OK);
    assert_int_equal(durer_scene_add_plane(s, DURER_ROOT_GROUP, tv3(0.1, 1, 0), -60, mat[3], &id), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

static durer_ray random_ray(rng *r)
{
    durer_vec3 o = tv3(rnd_in(r, -40, 40), rnd_in(r, -40, 40), rnd_in(r, -40, 40));
    durer_vec3 at = tv3(rnd_in(r, -25, 25), rnd_in(r, -25, 25), rnd_in(r, -25, 25));
    return tray(o, tv3(at.x - o.x, at.y - o.y, at.z - o.z));
}

/* |a.b| for the distance along a normal */
static double abs_dot(durer_vec3 n, durer_vec3 e) { return fabs(n.x) * e.x + fabs(n.y) * e.y + fabs(n.z) * e.z; }

/* Hit a under Option 1 is hit b under Option 2 (same object and
 * primitive, checked by the caller): the same instance and material, t,
 * normal and barycentrics to rounding, and a's point_error small and
 * agreeing with b's point along the normal within the two bounds (the two
 * surfaces differ by the rounding of the copies, far below 1e-9). */
static void assert_same_hit(const durer_hit *a, const durer_hit *b)
{
    durer_vec3 gap = tv3(a->point.x - b->point.x, a->point.y - b->point.y, a->point.z - b->point.z);
    double size = 1 + fabs(a->point.x) + fabs(a->point.y) + fabs(a->point.z);
    assert_int_equal(a->instance_id, b->instance_id);
    assert_int_equal(a->material_id, b->material_id);
    assert_close(a->t, b->t, 1e-9, 1e-12);
    assert_true(a->normal.x * b->normal.x + a->normal.y * b->normal.y + a->normal.z * b->normal.z > 1 - 1e-9);
    assert_int_equal(a->front_face, b->front_face);
    assert_close(a->u, b->u, 1e-6, 1e-9);
    assert_close(a->v, b->v, 1e-6, 1e-9);
    assert_true(a->point_error.x < 1e-9 * size && a->point_error.y < 1e-9 * size && a->point_error.z < 1e-9 * size);
    assert_true(fabs(gap.x * a->normal.x + gap.y * a->normal.y + gap.z * a->normal.z) <=
                abs_dot(a->normal, a->point_error) + abs_dot(a->normal, b->point_error) + 1e-9 * size);
}

/* n random rays (generator seed) on a scene under Option 1 (world; brute:
 * the same without a structure, NULL to skip it, which must agree to the
 * bit) and under Option 2 (object): the rays whose hit or miss, object or
 * primitive differ are counted in *differ, the hits of both in *hits and
 * held to assert_same_hit. */
static void compare_options(const durer_scene *world, const durer_scene *object, const durer_scene *brute,
                            uint64_t seed, int n, int *hits, int *differ)
{
    rng r;
    int k;
    r.s = seed;
    for (k = 0; k < n; k++) {
        durer_ray ray = random_ray(&r);
        durer_hit a, b, c;
        int ha = durer_cast(world, &ray, &a), hb = durer_cast(object, &ray, &b);
        if (brute) {
            assert_int_equal(durer_cast(brute, &ray, &c), ha);
            if (ha == DURER_HIT) {
                assert_true(a.t == c.t);
                assert_int_equal(a.object_id, c.object_id);
                assert_int_equal(a.primitive_index, c.primitive_index);
            }
        }
        if (ha != hb || (ha == DURER_HIT && (a.object_id != b.object_id || a.primitive_index != b.primitive_index))) {
            ++*differ;
            continue;
        }
        if (ha != DURER_HIT) continue;
        ++*hits;
        assert_same_hit(&a, &b);
    }
}

/* Option 1 and Option 2 on the same rays: the same hit or miss, the same
 * ids, t and normal to rounding.  A ray that grazes an edge or a silhouette
 * may be decided either way by the two roundings: at most 1 in 500 differ.
 * Each hit's point_error is that of the hit kept (world.c finds a copy's
 * surface only for it, at publish; assert_same_hit). */
static void test_same_ids_and_normals_as_option_2(void **state)
{
    durer_scene *world = random_scene(DURER_TRANSFORM_WORLD_SPACE, DURER_ACCEL_AUTO, 7);
    durer_scene *object = random_scene(DURER_TRANSFORM_UNNORMALIZED, DURER_ACCEL_AUTO, 7);
    int n = 20000, differ = 0, hits = 0;
    durer_world_stats ws;
    (void)state;
    compare_options(world, object, NULL, 99, n, &hits, &differ);
    assert_true(hits > n / 4);
    assert_true(differ * 500 <= n);
    /* 3 instances of g1 (5 objects) and 3 of g2 (g1's 5 again, and a sphere) */
    assert_int_equal(durer_scene_world_stats(world, &ws), DURER_OK);
    assert_int_equal(ws.copies, 3 * 5 + 3 * 6 + 3); /* and the CSG object with its two children */
    assert_int_equal(ws.kept_instances, 0);
    assert_int_equal(ws.triangles, 6 * (1 + 2 * 36));
    assert_true(ws.bytes > 6 * 49 * 3 * sizeof(double));
    assert_int_equal(durer_scene_world_stats(object, &ws), DURER_OK);
    assert_int_equal(ws.copies, 0);
    assert_int_equal(ws.bytes, 0);
    durer_scene_free(world);
    durer_scene_free(object);
}

/* Under Option 1 every structure gives brute force's answer to the bit. */
static void test_every_structure_equals_brute_force(void **state)
{
    durer_scene *s[ACCEL_KINDS]; /* random_scene sets the kind only */
    rng r;
    int k, a;
    (void)state;
    for (a = 0; a < ACCEL_KINDS; a++) s[a] = random_scene(DURER_TRANSFORM_WORLD_SPACE, accel_kind(a), 11);
    r.s = 5;
    for (k = 0; k < 5000; k++) {
        durer_ray ray = random_ray(&r);
        durer_hit ref, h;
        int href = durer_cast(s[0], &ray, &ref);
        for (a = 1; a < ACCEL_KINDS; a++) {
            int got = durer_cast(s[a], &ray, &h);
            if (got != href) print_error("%s: ray %d: %d, brute force %d\n", accel_name(a), k, got, href);
            assert_int_equal(got, href);
            if (got != DURER_HIT) continue;
            assert_int_equal(h.object_id, ref.object_id);
            assert_int_equal(h.primitive_index, ref.primitive_index);
            assert_int_equal(h.instance_id, ref.instance_id);
            assert_true(h.t == ref.t);
            assert_int_equal(durer_occluded(s[a], &ray), DURER_HIT);
        }
    }
    for (a = 0; a < ACCEL_KINDS; a++) durer_scene_free(s[a]);
}

/* The shared edges of a transformed mesh stay crack-free: each world vertex
 * is computed once and shared by the triangles around it, so the watertight
 * test decides an edge the same way for both of its triangles.  Rays are
 * aimed at points on interior edges of a height field under a shear of
 * condition about 1e3, far from the origin; every one must hit. */
static void test_shared_edges_stay_crack_free(void **state)
{
    const int n = 24;
    double m[16];
    uint32_t g, id;
    durer_scene *s = one_instance(DURER_TRANSFORM_WORLD_SPACE, &g);
    durer_object_info info;
    rng r;
    int k, cracks = 0, rays = 0;
    (void)state;
    id = add_height_field(s, g, n, 10, 0.5, 3);
    matrix(m, 1000, 999, 0, 1e6, 0, 1, 0, -2e6, 0.5, 0, 1, 3e5);
    place(s, g, m);
    assert_int_equal(durer_scene_get_object(s, id, &info), DURER_OK);
    r.s = 17;
    for (k = 0; k < (int)info.u.mesh.triangle_count; k++) {
        const uint32_t *t = info.u.mesh.indices + 3 * k;
        int e;
        for (e = 0; e < 3; e++) {
            durer_vec3 a = info.u.mesh.vertices[t[e]], b = info.u.mesh.vertices[t[(e + 1) % 3]], p, q, o, d;
            double f = rnd(&r);
            durer_hit h;
            durer_ray ray;
            p = tv3(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.z + f * (b.z - a.z));
            if (p.x <= 0 || p.x >= 10 || p.y <= 0 || p.y >= 10) continue; /* the border is no shared edge */
            q = tv3(m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3], m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
                    m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]);
            d = tv3(rnd_in(&r, -0.3, 0.3), rnd_in(&r, -0.3, 0.3), -1);
            o = tv3(q.x - 50 * d.x, q.y - 50 * d.y, q.z - 50 * d.z);
            ray = tray(o, d);
            rays++;
            if (durer_cast(s, &ray, &h) != DURER_HIT) cracks++;
        }
    }
    assert_true(rays > 2000);
    if (cracks) print_error("%d of %d rays at shared edges fell through\n", cracks, rays);
    assert_int_equal(cracks, 0);
    durer_scene_free(s);
}

/* A mesh instanced k times costs k copies of its vertices and structure. */
static void test_copies_cost_memory_per_instance(void **state)
{
    size_t bytes[2];
    int i;
    (void)state;
    for (i = 0; i < 2; i++) {
        uint32_t g;
        durer_scene *s = one_instance(DURER_TRANSFORM_WORLD_SPACE, &g);
        double m[16];
        int k;
        durer_world_stats ws;
        add_height_field(s, g, 16, 10, 0.5, 3);
        for (k = 0; k < 8 << (2 * i); k++) {
            uint32_t inst;
            matrix(m, 1, 0, 0, 20.0 * k, 0, 1, 0, 0, 0, 0, 1, 0);
            assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, &inst), DURER_OK);
        }
        assert_int_equal(durer_scene_commit(s), DURER_OK);
        assert_int_equal(durer_scene_world_stats(s, &ws), DURER_OK);
        assert_int_equal(ws.copies, (size_t)(8 << (2 * i)));
        assert_int_equal(ws.triangles, (size_t)(8 << (2 * i)) * 2 * 16 * 16);
        assert_true(ws.bytes >= ws.copies * 17 * 17 * 3 * sizeof(double));
        assert_true(ws.bytes < durer_scene_memory(s));
        bytes[i] = ws.bytes;
        durer_scene_free(s);
    }
    assert_true(bytes[1] > 3 * bytes[0]); /* four times the instances */
}

/* durer_scene_world_stats refuses what it cannot answer. */
static void test_world_stats_misuse(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_world_stats ws;
    (void)state;
    assert_int_equal(durer_scene_world_stats(NULL, &ws), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_world_stats(s, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_world_stats(s, &ws), DURER_ERROR_NOT_COMMITTED);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    memset(&ws, 0xFF, sizeof ws);
    assert_int_equal(durer_scene_world_stats(s, &ws), DURER_OK); /* an empty scene: nothing copied */
    assert_int_equal(ws.copies + ws.triangles + ws.kept_instances + ws.bytes, 0);
    durer_scene_free(s);
}

/* A CSG object under an instance is copied into world space, its
 * children by the same rules: the left half of a sphere (radius 1 less
 * the box x >= 0) scaled by 2 and moved to x = 10 is hit on its cut at x
 * = 10, on the box (the leaf), with the box's face flipped outward, and
 * the CSG object's id and instance. */
static void test_csg_is_copied_into_world_space(void **state)
{
    durer_scene *s = durer_scene_create();
    uint32_t g, kids, csg, sph, box, inst;
    double m[16];
    durer_world_stats ws;
    durer_hit h;
    (void)state;
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRANSFORM_METHOD, DURER_TRANSFORM_WORLD_SPACE), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &kids), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, kids, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, &sph), DURER_OK);
    assert_int_equal(durer_scene_add_box(s, kids, tv3(0, -2, -2), tv3(2, 2, 2), DURER_DEFAULT_MATERIAL, &box),
                     DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, g, DURER_CSG_DIFFERENCE, kids, &csg), DURER_OK);
    matrix(m, 2, 0, 0, 10, 0, 2, 0, 0, 0, 0, 2, 0);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, &inst), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_scene_world_stats(s, &ws), DURER_OK);
    assert_int_equal(ws.kept_instances, 0);
    assert_int_equal(ws.copies, 3);
    h = cast(s, tv3(20, 0, 0), tv3(-1, 0, 0));
    assert_int_equal(h.object_id, csg);
    assert_int_equal(h.instance_id, inst);
    assert_int_equal(h.primitive_index, box);
    assert_close(h.t, 10, 1e-15, 0);
    assert_vec_close(h.normal, 1, 0, 0, 0, 1e-15);
    /* from the left: the sphere's side at x = 8, normal -x */
    h = cast(s, tv3(0, 0, 0), tv3(1, 0, 0));
    assert_int_equal(h.primitive_index, sph);
    assert_close(h.t, 8, 1e-15, 0);
    assert_vec_close(h.normal, -1, 0, 0, 0, 1e-15);
    durer_scene_free(s);
}

/* The cube [-1, 1]^3 as a closed mesh, wound outward. */
static uint32_t add_cube_mesh(durer_scene *s, uint32_t group, uint32_t material)
{
    static const durer_vec3 v[8] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                    {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    static const uint32_t t[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                   2, 3, 7, 2, 7, 6, 1, 2, 6, 1, 6, 5, 0, 4, 7, 0, 7, 3};
    uint32_t id;
    assert_int_equal(durer_scene_add_mesh(s, group, v, 8, t, 12, material, &id), DURER_OK);
    return id;
}

/* Nested CSG under instances: group G holds A = box - sphere - (an
 * instance of H = {sphere, box}) and B = sphere & (C = mesh cube | box),
 * instanced three times from the root (one a mirror: its mesh has no
 * world copy inside a CSG, so that instance stays in object space).
 * Option 1 and Option 2 on the same rays: the same hit or miss (1 in 500
 * may differ on a silhouette), the same object, leaf, instance and
 * material, t and normal to rounding, point_error small and the two
 * points within the two bounds along the normal. */
static void fill_csg_scene(durer_scene *s, int method, int accel)
{
    uint32_t g, h, ka, kb, kc, id, mat[3];
    double m[16];
    rng r;
    int k;
    r.s = 31;
    set_methods(s, method, accel, mat, 3);
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &h), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &ka), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &kb), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &kc), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, h, tv3(-0.6, -0.6, 0), 0.5, mat[1], &id), DURER_OK);
    assert_int_equal(durer_scene_add_box(s, h, tv3(-0.3, -2, -0.3), tv3(0.3, 2, 0.3), mat[2], &id), DURER_OK);
    assert_int_equal(durer_scene_add_box(s, ka, tv3(-1, -1, -1), tv3(1, 1, 1), mat[0], &id), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, ka, tv3(0.5, 0.5, 0.5), 0.9, mat[1], &id), DURER_OK);
    sheared_matrix(&r, m, 0.2);
    assert_int_equal(durer_scene_add_instance(s, ka, h, m, &id), DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, g, DURER_CSG_DIFFERENCE, ka, &id), DURER_OK);
    add_cube_mesh(s, kc, mat[2]);
    assert_int_equal(durer_scene_add_box(s, kc, tv3(0.5, -0.5, -0.5), tv3(1.8, 0.5, 0.5), mat[0], &id), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, kb, tv3(3, 0, 0), 1.3, mat[1], &id), DURER_OK);
    tidentity(m);
    m[3] = 3;
    assert_int_equal(durer_scene_add_instance(s, kb, kc, m, &id), DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, g, DURER_CSG_INTERSECTION, kb, &id), DURER_OK);
    for (k = 0; k < 3; k++) {
        sheared_matrix(&r, m, 15);
        if (k == 2) m[0] = -m[0], m[4] = -m[4], m[8] = -m[8]; /* a mirror */
        assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, &id), DURER_OK);
    }
}
static durer_scene *csg_scene(int method, int accel)
{
    durer_scene *s = durer_scene_create();
    fill_csg_scene(s, method, accel);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

/* The world copies of the CSG scene under allocations that fail from each
 * point of the commit on in turn: DURER_ERROR_OUT_OF_MEMORY or success,
 * every block back at the scene's end, and no crash. */
static void test_csg_copies_survive_failed_allocations(void **state)
{
    long k;
    int succeeded = 0;
    (void)state;
    for (k = 0; k < 20000 && !succeeded; k++) {
        failing f;
        durer_allocator a = failing_allocator(&f, LONG_MAX); /* the scene is built in full */
        durer_scene *s;
        durer_status st;
        assert_int_equal(durer_scene_create_with(&a, &s), DURER_OK);
        fill_csg_scene(s, DURER_TRANSFORM_WORLD_SPACE, DURER_ACCEL_AUTO);
        f.left = k; /* and the commit fails from its k-th allocation on */
        st = durer_scene_commit(s);
        assert_true(st == DURER_OK || st == DURER_ERROR_OUT_OF_MEMORY);
        succeeded = st == DURER_OK;
        if (st == DURER_OK) {
            durer_hit h;
            durer_ray r = tray(tv3(0, 0, 0), tv3(1, 0.1, 0.2));
            (void)durer_cast(s, &r, &h);
        }
        durer_scene_free(s);
        assert_int_equal(f.count.live, 0);
    }
    assert_true(succeeded);
    assert_true(k > 20);
}

static void test_csg_copies_match_option_2(void **state)
{
    durer_scene *world = csg_scene(DURER_TRANSFORM_WORLD_SPACE, DURER_ACCEL_AUTO);
    durer_scene *object = csg_scene(DURER_TRANSFORM_UNNORMALIZED, DURER_ACCEL_AUTO);
    durer_scene *brute = csg_scene(DURER_TRANSFORM_WORLD_SPACE, DURER_ACCEL_NONE);
    durer_world_stats ws;
    int n = 20000, differ = 0, hits = 0;
    (void)state;
    assert_int_equal(durer_scene_world_stats(world, &ws), DURER_OK);
    assert_int_equal(ws.kept_instances, 1); /* the mirror */
    /* per copied instance: A, its box, sphere and instance (a union of two), B, its sphere and instance (a union
     * of the mesh and the box) */
    assert_int_equal(ws.copies, 2 * (1 + 2 + 1 + 2 + 1 + 1 + 1 + 2));
    compare_options(world, object, brute, 3, n, &hits, &differ);
    print_message("%d hits, %d of %d rays differ\n", hits, differ, n);
    assert_true(hits > n / 40); /* the rays (tv3 of rnd_in: argument order) differ by compiler */
    assert_true(differ * 500 <= n);
    durer_scene_free(world);
    durer_scene_free(object);
    durer_scene_free(brute);
}

/* A sphere whose world form E would overflow (radius 1e-200: E ~ 1e400)
 * has no world copy: its instance is kept in object space, and still hit. */
static void test_unrepresentable_quadric_stays_in_object_space(void **state)
{
    double m[16];
    uint32_t g, id;
    durer_scene *s = one_instance(DURER_TRANSFORM_WORLD_SPACE, &g);
    durer_world_stats ws;
    durer_hit h;
    (void)state;
    assert_int_equal(durer_scene_add_sphere(s, g, tv3(0, 0, 0), 1e-200, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    matrix(m, 2, 0, 0, 1, 0, 2, 0, 0, 0, 0, 2, 0);
    place(s, g, m);
    assert_int_equal(durer_scene_world_stats(s, &ws), DURER_OK);
    assert_int_equal(ws.kept_instances, 1);
    assert_int_equal(ws.copies, 0);
    h = cast(s, tv3(1, 0, -1), tv3(0, 0, 1));
    assert_int_equal(h.object_id, id);
    assert_close(h.t, 1 - 2e-200, 1e-15, 0);
    durer_scene_free(s);
}

/* Two instances a level, 21 levels: 2^21 paths, more than the copies
 * allowed; refused with a message, and nothing leaks. */
static void test_too_many_copies_are_refused(void **state)
{
    durer_scene *s = durer_scene_create();
    uint32_t g[22], id;
    double m[16];
    int k;
    (void)state;
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRANSFORM_METHOD, DURER_TRANSFORM_WORLD_SPACE), DURER_OK);
    g[0] = DURER_ROOT_GROUP;
    for (k = 1; k < 22; k++) assert_int_equal(durer_scene_add_group(s, &g[k]), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, g[21], tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    tidentity(m);
    for (k = 0; k < 21; k++) {
        m[3] = 0.5;
        assert_int_equal(durer_scene_add_instance(s, g[k], g[k + 1], m, &id), DURER_OK);
        m[3] = -0.5;
        assert_int_equal(durer_scene_add_instance(s, g[k], g[k + 1], m, &id), DURER_OK);
    }
    assert_int_equal(durer_scene_commit(s), DURER_ERROR_LIMIT);
    assert_non_null(strstr(durer_scene_error(s), "world-space"));
    durer_scene_free(s);
}

/* ------------------------------------ the copies' bounds, exactly */

/* Exact signs on the copies as stored (the surfaces their kernels meet),
 * by exact_sign.h's integers: 2 when an input is not representable there. */
static int ex3(durer_vec3 v, ex_int out[3])
{
    return ex_from_double(v.x, &out[0]) && ex_from_double(v.y, &out[1]) && ex_from_double(v.z, &out[2]);
}
/* sign of (x - c).E (x - c) - level, or with `along`, of along.E (x - c),
 * at an exact point x */
static int ex_quadric_at(const dr_quadric *q, const ex_int xi[3], const durer_vec3 *along)
{
    ex_int c[3], w[3], a[3], e[6], lv, one, sum;
    int i, j;
    const int at[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    if (!ex3(q->c, c) || !ex_from_double(q->level, &lv) || !ex_from_double(1, &one)) return 2;
    if (along && !ex3(*along, a)) return 2;
    for (i = 0; i < 6; i++)
        if (!ex_from_double(q->e[i], &e[i])) return 2;
    for (i = 0; i < 3; i++) w[i] = ex_sub(xi[i], c[i]);
    sum = along ? ex_sub(one, one) : ex_neg(ex_mul(ex_mul(lv, one), one));
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) sum = ex_add(sum, ex_mul(ex_mul(e[at[i][j]], along ? a[i] : w[i]), w[j]));
    return ex_sign(sum);
}
/* sign of row.(x - corner) - level at an exact point x, or with `along`,
 * of row.x (x a direction) */
static int ex_slab_at(durer_vec3 row, durer_vec3 corner, double level, const ex_int xi[3], int along)
{
    ex_int r[3], c[3], lv, one, sum;
    int i;
    if (!ex3(row, r) || !ex3(corner, c) || !ex_from_double(level, &lv) || !ex_from_double(1, &one)) return 2;
    sum = along ? ex_sub(one, one) : ex_neg(ex_mul(lv, one));
    for (i = 0; i < 3; i++) sum = ex_add(sum, ex_mul(r[i], along ? xi[i] : ex_sub(xi[i], c[i])));
    return ex_sign(sum);
}
static int ex_quadric(const dr_quadric *q, durer_vec3 x, const durer_vec3 *along)
{
    ex_int xi[3];
    return ex3(x, xi) ? ex_quadric_at(q, xi, along) : 2;
}
static int ex_slab(durer_vec3 row, durer_vec3 corner, double level, durer_vec3 x, int along)
{
    ex_int xi[3];
    return ex3(x, xi) ? ex_slab_at(row, corner, level, xi, along) : 2;
}

/* The stored copy of the lone instance's primitive; which face of it a
 * parallelepiped hit's normal is (face k, level 0 or extent, outward sign). */
typedef struct stored {
    int box;
    dr_quadric q;
    dr_parallelepiped p;
} stored;
static int face_of(const stored *c, durer_vec3 n, double *level, double *out)
{
    int k, best = 0;
    double score = -1;
    for (k = 0; k < 3; k++) {
        durer_vec3 r = c->p.row[k];
        double v = fabs(n.x * r.x + n.y * r.y + n.z * r.z) / sqrt(r.x * r.x + r.y * r.y + r.z * r.z);
        if (v > score) score = v, best = k;
    }
    k = best;
    *out = n.x * c->p.row[k].x + n.y * c->p.row[k].y + n.z * c->p.row[k].z > 0 ? 1 : -1;
    *level = *out > 0 ? c->p.extent[k] : 0;
    return k;
}
/* Signed side of exact x against the hit's surface: > 0 outside (quadric)
 * or beyond the face's plane (parallelepiped); 2 when not representable. */
static int side_at(const stored *c, durer_vec3 n, const ex_int x[3])
{
    double level, out;
    int k, sg;
    if (!c->box) return ex_quadric_at(&c->q, x, NULL);
    k = face_of(c, n, &level, &out);
    sg = ex_slab_at(c->p.row[k], c->p.corner, level, x, 0);
    return sg == 2 ? 2 : (int)out * sg;
}
static int side_of(const stored *c, durer_vec3 n, durer_vec3 x)
{
    ex_int xi[3];
    return ex3(x, xi) ? side_at(c, n, xi) : 2;
}
/* Whether the line x + t w surely leaves: moving outward in the
 * quadric's form, or away from the face's plane. */
static int leaves(const stored *c, durer_vec3 n, durer_vec3 x, durer_vec3 w)
{
    double level, out;
    int k, sg;
    if (!c->box) return ex_quadric(&c->q, x, &w) > 0 && ex_quadric(&c->q, x, &w) != 2;
    k = face_of(c, n, &level, &out);
    sg = ex_slab(c->p.row[k], c->p.corner, level, w, 1);
    return sg != 2 && out * sg > 0;
}
/* Strictly inside the solid (every slab, for the parallelepiped). */
static int inside(const stored *c, durer_vec3 x)
{
    int k;
    if (!c->box) return ex_quadric(&c->q, x, NULL) < 0;
    for (k = 0; k < 3; k++)
        if (ex_slab(c->p.row[k], c->p.corner, 0, x, 0) != 1 || ex_slab(c->p.row[k], c->p.corner, c->p.extent[k], x, 0) != -1)
            return 0;
    return 1;
}

/* point +- point_error holds a point of the stored surface: at the eight
 * corners of the box (exact sums, not rounded: the box may be narrower
 * than the spacing of doubles) the surface's function takes both signs,
 * or is 0. */
static int box_holds_surface(const stored *c, const durer_hit *h)
{
    ex_int p[3], e[3];
    int k, lo = 0, hi = 0;
    /* the publish's 2^-1074 and other bounds below 2^-180 taken as 2^-180 (a wider box) */
    durer_vec3 pe = tv3(fmax(h->point_error.x, 0x1p-180), fmax(h->point_error.y, 0x1p-180), fmax(h->point_error.z, 0x1p-180));
    if (!ex3(h->point, p) || !ex3(pe, e)) return 2;
    for (k = 0; k < 8; k++) {
        ex_int x[3];
        int i, sg;
        for (i = 0; i < 3; i++) x[i] = k >> i & 1 ? ex_add(p[i], e[i]) : ex_sub(p[i], e[i]);
        sg = side_at(c, h->normal, x);
        if (sg == 2) return 2;
        lo |= sg <= 0;
        hi |= sg >= 0;
    }
    return lo && hi;
}

/* The double nearest the surface on its outside, on the grid line through
 * the hit point along its normal's largest axis (within 64 steps): an
 * origin closer to the surface than the kernels' rounding can tell. */
static int hug_outside(const stored *c, const durer_hit *h, durer_vec3 *x)
{
    durer_vec3 y = h->point, n = h->normal;
    int a = fabs(n.x) >= fabs(n.y) && fabs(n.x) >= fabs(n.z) ? 0 : fabs(n.y) >= fabs(n.z) ? 1 : 2, k;
    double *ya = a == 0 ? &y.x : a == 1 ? &y.y : &y.z, na = a == 0 ? n.x : a == 1 ? n.y : n.z;
    int sg = side_of(c, n, y);
    if (sg == 2) return 0;
    for (k = 0; k < 64; k++) {
        durer_vec3 prev = y;
        int s2;
        *ya = nextafter(*ya, (sg > 0) == (na > 0) ? -INFINITY : INFINITY); /* toward the surface */
        s2 = side_of(c, n, y);
        if (s2 == 2) return 0;
        if (sg > 0 && s2 <= 0) return *x = prev, 1;
        if (sg <= 0 && s2 > 0) return *x = y, 1;
    }
    return 0;
}

/* L1 S L2 + shift: L1, L2 random_matrix's rotations and scales, S =
 * diag(1, k^-1/2, k^-1), the whole scaled by 10^U(-1, 1). */
static void conditioned_matrix(rng *r, double m[16], double k, double shift)
{
    double a[16], b[16], t[9], sc = pow(10, rnd_in(r, -1, 1)), sd[3] = {1, 1 / sqrt(k), 1 / k};
    durer_vec3 u = tv3(rnd_in(r, -1, 1), rnd_in(r, -1, 1), rnd_in(r, -1, 1));
    double ul = sqrt(u.x * u.x + u.y * u.y + u.z * u.z);
    int i, j, l;
    random_matrix(r, a);
    random_matrix(r, b);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) t[3 * i + j] = a[4 * i + j] * sd[j];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            m[4 * i + j] = 0;
            for (l = 0; l < 3; l++) m[4 * i + j] += t[3 * i + l] * b[4 * l + j];
            m[4 * i + j] *= sc;
        }
    m[3] = shift * u.x / ul, m[7] = shift * u.y / ul, m[11] = shift * u.z / ul;
    m[12] = m[13] = m[14] = 0;
    m[15] = 1;
}

typedef struct bound_counts {
    int hits, judged, outside_bound, spawned, wrong_side, rehits, leaks, refusals_judged, refusal_rehits;
} bound_counts;

/* One placed sphere or box under WORLD_SPACE: rays at it, each hit judged
 * exactly against the stored copy. */
static void judge_placement(rng *r, int box, bound_counts *n)
{
    double m[16], k = pow(2, rnd_in(r, 0, 10)), size = pow(10, rnd_in(r, -2, 2));
    uint32_t g, id;
    durer_scene *s = one_instance(DURER_TRANSFORM_WORLD_SPACE, &g);
    const dr_instance *in;
    stored c;
    durer_box wb;
    int ray;
    c.box = box;
    conditioned_matrix(r, m, k, rnd(r) < 0.5 ? 0 : pow(10, rnd_in(r, 0, 9)));
    if (box) {
        durer_vec3 hi = tv3(size * rnd_in(r, 0.3, 1), size * rnd_in(r, 0.3, 1), size * rnd_in(r, 0.3, 1));
        assert_int_equal(durer_scene_add_box(s, g, tv3(-hi.x, -hi.y, -hi.z), hi, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    } else {
        assert_int_equal(durer_scene_add_sphere(s, g, tv3(0, 0, 0), size, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    }
    if (durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL) != DURER_OK || durer_scene_commit(s) != DURER_OK) {
        durer_scene_free(s); /* a map durer refuses */
        return;
    }
    in = &s->instances[0];
    if (box) assert_true(dr_parallelepiped_make(&c.p, &wb, &s->objects[id].u.box, in->m, in->inv));
    else assert_true(dr_quadric_make(&c.q, &wb, &s->objects[id].u.sphere, in->m, in->inv));
    for (ray = 0; ray < 12; ray++) {
        /* at the image of a point of the core, from 4 world sizes away */
        durer_vec3 q = tv3(rnd_in(r, -0.5, 0.5) * size, rnd_in(r, -0.5, 0.5) * size, rnd_in(r, -0.5, 0.5) * size), aim, d;
        double len = 4 * (wb.max.x - wb.min.x + wb.max.y - wb.min.y + wb.max.z - wb.min.z);
        durer_ray pr;
        durer_hit h;
        int j;
        aim = tv3(m[0] * q.x + m[1] * q.y + m[2] * q.z + m[3], m[4] * q.x + m[5] * q.y + m[6] * q.z + m[7],
                  m[8] * q.x + m[9] * q.y + m[10] * q.z + m[11]);
        d = tv3(rnd_in(r, -1, 1), rnd_in(r, -1, 1), rnd_in(r, -1, 1));
        pr = tray(tv3(aim.x - len * d.x, aim.y - len * d.y, aim.z - len * d.z), d);
        if (durer_cast(s, &pr, &h) != DURER_HIT || h.object_id != id) continue;
        n->hits++;
        j = box_holds_surface(&c, &h);
        if (j == 2) continue; /* not representable in exact_sign.h's integers */
        n->judged++;
        if (!j) {
            print_error("%s: point (%a %a %a) +- (%a %a %a) holds no point of the copy's surface\n",
                        box ? "box" : "sphere", h.point.x, h.point.y, h.point.z, h.point_error.x, h.point_error.y,
                        h.point_error.z);
            n->outside_bound++;
        }
        for (j = 0; j < 16; j++) {
            durer_vec3 w = tv3(rnd_in(r, -1, 1), rnd_in(r, -1, 1), rnd_in(r, -1, 1));
            double wn = w.x * h.normal.x + w.y * h.normal.y + w.z * h.normal.z;
            durer_ray sr, raw;
            durer_hit sh;
            int side, got;
            if (wn == 0 || durer_spawn_ray(&h, w, &sr) != DURER_OK) continue;
            side = side_of(&c, h.normal, sr.origin);
            if (side == 2) continue;
            n->spawned++;
            got = durer_cast(s, &sr, &sh) == DURER_HIT && sh.object_id == id;
            if (wn > 0) {
                if (side <= 0) n->wrong_side++;
                else if (got && leaves(&c, h.normal, sr.origin, w)) n->rehits++;
            } else if (!inside(&c, sr.origin)) {
                if (side >= 0) n->wrong_side++;
            } else if (!got) {
                n->leaks++;
            }
            /* the kernel's own refusal: from the hit point itself (not offset) and
             * from the double nearest the surface outside it, leaving */
            for (got = 0; got < 2; got++) {
                durer_vec3 x = h.point;
                if (got && !hug_outside(&c, &h, &x)) continue;
                if (!(wn > 0 && side_of(&c, h.normal, x) == 1 && leaves(&c, h.normal, x, w))) continue;
                raw = tray(x, w);
                raw.tmin = 0;
                n->refusals_judged++;
                if (durer_cast(s, &raw, &sh) == DURER_HIT && sh.object_id == id) n->refusal_rehits++;
            }
        }
    }
    durer_scene_free(s);
}

/* The quadric's and the parallelepiped's point_error and refusal, proven
 * in docs/accuracy.md, checked in exact arithmetic against the copies as
 * stored: every point +- point_error holds a point of the copy's surface;
 * rays spawned off a hit start on the side they leave to, never find the
 * surface again when they leave it for good, and find the far side when
 * spawned inside; a ray from the hit point itself (no offset, tmin 0) that
 * surely leaves is refused by the kernel.  Maps of condition up to about
 * 2^15, shifts up to 10^9 (exact_sign.h holds coordinates below 2^33). */
static void test_copies_bounds_hold_exactly(void **state)
{
    int box;
    (void)state;
    (void)ex_orient; /* exact_sign.h's triangle test: not needed here */
    for (box = 0; box < 2; box++) {
        bound_counts n;
        rng r;
        int k;
        memset(&n, 0, sizeof n);
        r.s = 1234 + box;
        for (k = 0; k < 100; k++) judge_placement(&r, box, &n);
        print_message("%s: %d hits, %d judged, %d outside their bound; %d spawned: %d wrong side, %d re-hits, %d "
                      "leaks; %d unoffset rays that leave, %d re-hits\n",
                      box ? "parallelepiped" : "quadric", n.hits, n.judged, n.outside_bound, n.spawned, n.wrong_side,
                      n.rehits, n.leaks, n.refusals_judged, n.refusal_rehits);
        assert_true(n.judged > 1000 && n.spawned > 10000 && n.refusals_judged > 1000);
        assert_int_equal(n.outside_bound, 0);
        assert_int_equal(n.wrong_side, 0);
        assert_int_equal(n.rehits, 0);
        assert_int_equal(n.leaks, 0);
        assert_int_equal(n.refusal_rehits, 0);
    }
}

/* Hit buffers of a scene file under one transform method. */
#define VIEW 40
typedef struct view {
    double depth[VIEW * VIEW], normal[3 * VIEW * VIEW];
    uint32_t ids[VIEW * VIEW];
} view;
static void render_view(const char *path, int method, view *v)
{
    fixture f;
    durer_camera cam;
    durer_render_options opt;
    durer_framebuffer fb;
    fixture_open(&f);
    assert_int_equal(durer_scene_load(f.s, path), DURER_OK);
    assert_int_equal(durer_scene_set_option(f.s, DURER_OPTION_TRANSFORM_METHOD, method), DURER_OK);
    assert_int_equal(durer_scene_commit(f.s), DURER_OK);
    assert_int_equal(durer_scene_get_camera(f.s, &cam), DURER_OK);
    durer_render_options_default(&opt);
    opt.threads = 1;
    memset(&fb, 0, sizeof fb);
    fb.width = fb.height = VIEW;
    fb.depth = v->depth;
    fb.normal = v->normal;
    fb.object_id = v->ids;
    assert_int_equal(durer_render(f.s, &cam, &opt, &fb), DURER_OK);
    fixture_close(&f); /* nothing leaks */
}

/* Every scene of the suite and of the course, under Option 1 and Option 2:
 * the same object in every pixel (a pixel centre within rounding of a
 * silhouette could go either way: none did), depth to a relative 1e-9 (the
 * two roundings differ by a few ulps times the condition number of the
 * scenes' transforms, at most about 100) and the same normal to 1e-9. */
static void compare_folder(const char *dir, int *scenes, int *pixels)
{
    DIR *d = opendir(test_data(dir));
    struct dirent *e;
    static view object, world;
    assert_non_null(d);
    while ((e = readdir(d)) != NULL) {
        char path[512];
        size_t len = strlen(e->d_name);
        int k;
        if (len < 5 || strcmp(e->d_name + len - 4, ".txt") != 0) continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        render_view(path, DURER_TRANSFORM_UNNORMALIZED, &object);
        render_view(path, DURER_TRANSFORM_WORLD_SPACE, &world);
        for (k = 0; k < VIEW * VIEW; k++) {
            const double *a = world.normal + 3 * k, *b = object.normal + 3 * k;
            if (world.ids[k] != object.ids[k])
                print_error("%s: pixel %d: object %u under Option 1, %u under Option 2\n", e->d_name, k,
                            (unsigned)world.ids[k], (unsigned)object.ids[k]);
            assert_int_equal(world.ids[k], object.ids[k]);
            if (object.ids[k] == DURER_INVALID_ID) continue;
            assert_close(world.depth[k], object.depth[k], 1e-9, 0);
            assert_true(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] > 1 - 1e-9);
            ++*pixels;
        }
        ++*scenes;
    }
    closedir(d);
}

static void test_every_scene_looks_the_same_under_both_options(void **state)
{
    int scenes = 0, pixels = 0;
    (void)state;
    compare_folder(SCENES_DIR, &scenes, &pixels);
    compare_folder(COURSE_DIR, &scenes, &pixels);
    assert_true(scenes >= 67 + 20);
    assert_true(pixels > scenes * VIEW * VIEW / 4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sheared_sphere_is_the_ellipsoid),
        cmocka_unit_test(test_rotated_box_is_the_prism),
        cmocka_unit_test(test_copies_carry_error_bounds_and_spawn),
        cmocka_unit_test(test_copies_bounds_hold_exactly),
        cmocka_unit_test(test_sheared_plane_goes_through_the_inverse_transpose),
        cmocka_unit_test(test_mirrored_triangle_keeps_its_normal),
        cmocka_unit_test(test_same_ids_and_normals_as_option_2),
        cmocka_unit_test(test_every_structure_equals_brute_force),
        cmocka_unit_test(test_shared_edges_stay_crack_free),
        cmocka_unit_test(test_copies_cost_memory_per_instance),
        cmocka_unit_test(test_world_stats_misuse),
        cmocka_unit_test(test_csg_is_copied_into_world_space),
        cmocka_unit_test(test_csg_copies_match_option_2),
        cmocka_unit_test(test_csg_copies_survive_failed_allocations),
        cmocka_unit_test(test_unrepresentable_quadric_stays_in_object_space),
        cmocka_unit_test(test_too_many_copies_are_refused),
        cmocka_unit_test(test_every_scene_looks_the_same_under_both_options),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
