/* test_accel_edges.c -- the places structures get wrong: rays along the
 * grid's own cell faces, edges and through its cell corners (the grid is
 * rebuilt here from the same boxes to learn where they are), and rays
 * through the shared edges and vertices of mesh triangles, which the
 * watertight test must still hit when the two triangles sit in different
 * BVH leaves or grid cells.  And a hit at t must be found again when
 * tmax is t: no structure's box test may cull what a kernel reports. */
#include "accel_scenes.h"

#include "internals.h"

/* Only objects in the root, so member bounds are object bounds. */
static void boxes_scene(durer_scene *s, uint64_t seed)
{
    rng r;
    uint32_t id;
    int k;
    r.s = seed + 3;
    for (k = 0; k < 300; k++) {
        durer_vec3 c = tv3(rnd_in(&r, -10, 10), rnd_in(&r, -10, 10), rnd_in(&r, -10, 10));
        double e = rnd_in(&r, 0.2, 2.5);
        if (k % 3 == 0) assert_int_equal(durer_scene_add_sphere(s, 0, c, e / 2, DURER_DEFAULT_MATERIAL, &id), 0);
        else
            assert_int_equal(
                durer_scene_add_box(s, 0, c, tv3(c.x + e, c.y + e * 0.7, c.z + e * 1.3), DURER_DEFAULT_MATERIAL, &id),
                0);
    }
}

static void test_rays_on_cell_faces_and_corners(void **state)
{
    durer_scene *sc[ACCEL_STRUCTURES];
    durer_box *boxes;
    dr_grid g;
    size_t n, k;
    rng r;
    int i, hits = 0;
    (void)state;
    build_all(sc, boxes_scene, 1);
    n = durer_scene_object_count(sc[0]);
    boxes = (durer_box *)malloc(n * sizeof *boxes);
    for (k = 0; k < n; k++) {
        durer_object_info info;
        assert_int_equal(durer_scene_get_object(sc[0], (uint32_t)k, &info), DURER_OK);
        boxes[k] = info.bounds;
    }
    assert_int_equal(dr_grid_build(sc[2], boxes, n, &g), DURER_OK);
    assert_true(g.res[0] > 2 && g.res[1] > 2 && g.res[2] > 2);
    r.s = 17;
    for (i = 0; i < 6000; i++) {
        int c[3], a = i % 3, b = (a + 1) % 3, kind = (i / 3) % 5, j;
        double o[3], d[3];
        durer_ray ray;
        for (j = 0; j < 3; j++) {
            c[j] = (int)(rnd(&r) * (g.res[j] + 1));
            o[j] = g.lo[j] + c[j] * g.cell[j]; /* a cell corner */
            d[j] = rnd_in(&r, -1, 1);
        }
        if (kind == 0) { /* in the face plane of axis a */
            d[a] = 0;
        } else if (kind == 1) { /* along a cell edge: two components zero */
            d[a] = d[b] = 0;
            if (d[3 - a - b] == 0) d[3 - a - b] = 1;
        } else if (kind == 2) { /* from corner to corner, diagonally */
            for (j = 0; j < 3; j++) d[j] = (rnd(&r) < 0.5 ? -1 : 1) * g.cell[j] * (1 + (int)(rnd(&r) * 3));
        } else if (kind == 3) { /* leaving a face plane by a subnormal drift, from an ulp off it */
            o[a] = nextafter(o[a], rnd(&r) < 0.5 ? -INFINITY : INFINITY);
            d[a] = (rnd(&r) < 0.5 ? -1 : 1) * 5e-324 * (1 + (int)(rnd(&r) * 3));
        } else { /* from outside the grid through a corner */
            double p[3];
            for (j = 0; j < 3; j++) p[j] = o[j], o[j] = o[j] + 40 * d[j];
            for (j = 0; j < 3; j++) d[j] = p[j] - o[j];
        }
        if (d[0] == 0 && d[1] == 0 && d[2] == 0) d[a] = 1;
        ray = tray(tv3(o[0], o[1], o[2]), tv3(d[0], d[1], d[2]));
        if (i % 5 == 0) ray.tmin = -INFINITY;
        hits += expect_agree(sc, &ray);
    }
    assert_true(hits > 1500);
    dr_grid_release(sc[2], &g);
    free(boxes);
    free_all(sc);
}

/* A 48 x 48 flat or noisy field of 4608 triangles with integer xy. */
static uint64_t field_noise;
static void field_scene(durer_scene *s, uint64_t seed) { add_height_field(s, 0, 48, 48, (double)field_noise, seed); }

/* Each ray aims at a vertex, an edge midpoint or a diagonal midpoint
 * strictly inside the field: the surface is closed there, so it is hit,
 * and on the flat field at t = 5: the origin is P - 5 d with d.z = -1. */
static void test_shared_edges_are_hit(void **state)
{
    int flat;
    (void)state;
    for (flat = 1; flat >= 0; flat--) {
        durer_scene *sc[ACCEL_STRUCTURES];
        rng r;
        int i, j, q, k;
        field_noise = flat ? 0 : 2;
        build_all(sc, field_scene, 9);
        r.s = 5;
        for (j = 1; j < 48; j++)
            for (i = 1; i < 48; i++)
                for (q = 0; q < 4; q++) {
                    double px = i + (q == 1 || q == 3 ? 0.5 : 0), py = j + (q >= 2 ? 0.5 : 0);
                    double dx = rnd_in(&r, -0.6, 0.6), dy = rnd_in(&r, -0.6, 0.6); /* in this order */
                    durer_vec3 d = tv3(dx, dy, -1);
                    durer_ray ray;
                    /* within 0.6 of the open border, a tilted ray can pass under the noisy surface */
                    if (px > 47 || py > 47) continue;
                    if (q == 0 && (i + j) % 3 == 0) d.x = d.y = 0; /* straight down onto a vertex */
                    if (q == 1 && (i + j) % 3 == 1) d.y = 0;       /* in the plane of an edge */
                    ray = tray(tv3(px - 5 * d.x, py - 5 * d.y, 5), d);
                    assert_true(expect_agree(sc, &ray));
                    if (flat)
                        for (k = 0; k < ACCEL_STRUCTURES; k++) {
                            durer_hit h;
                            assert_int_equal(durer_cast(sc[k], &ray, &h), DURER_HIT);
                            assert_close(h.t, 5, 1e-14, 0);
                        }
                }
        free_all(sc);
    }
}

/* One triangle in the plane y = h (its bounds are flat there), 40 times. */
static double flat_y;
static void flat_triangle_scene(durer_scene *s, uint64_t seed)
{
    uint32_t id;
    (void)seed;
    assert_int_equal(durer_scene_add_triangle(s, 0, tv3(-3, flat_y, -3), tv3(3, flat_y, -3), tv3(0, flat_y, 4),
                                              DURER_DEFAULT_MATERIAL, &id),
                     DURER_OK);
}
static void mixed_scene(durer_scene *s, uint64_t seed) { build_mixed(s, seed, 120, 1); }
/* The lecture's option 2: object-space directions normalised, t rescaled. */
static void mixed_scene_normalized(durer_scene *s, uint64_t seed)
{
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRANSFORM_METHOD, DURER_TRANSFORM_NORMALIZED), DURER_OK);
    build_mixed(s, seed, 120, 1);
}

/* Cast, then cast again with tmax = t: each structure must hit the same
 * object at the same t, and agree with brute force both times. */
static int expect_found_again(durer_scene *sc[ACCEL_STRUCTURES], durer_ray ray)
{
    durer_hit first, again;
    int k;
    if (!expect_agree(sc, &ray)) return 0;
    assert_int_equal(durer_cast(sc[0], &ray, &first), DURER_HIT);
    ray.tmax = first.t;
    assert_true(expect_agree(sc, &ray));
    for (k = 0; k < ACCEL_STRUCTURES; k++) {
        if (durer_cast(sc[k], &ray, &again) != DURER_HIT) {
            print_error("%s loses the hit at t=%.17g when tmax is that t: o=(%.17g, %.17g, %.17g) "
                        "d=(%.17g, %.17g, %.17g)\n",
                        accel_name(k), first.t, ray.origin.x, ray.origin.y, ray.origin.z, ray.direction.x,
                        ray.direction.y, ray.direction.z);
            fail();
        }
        assert_true(again.t == first.t && again.object_id == first.object_id);
    }
    return 1;
}

static void test_hit_found_again_at_tmax(void **state)
{
    rng r;
    int i, j, hits = 0;
    (void)state;
    /* A flat triangle's box has no thickness: the watertight t, good to a
     * few ulps of |vertex - origin| rather than of t, falls outside it. */
    r.s = 41;
    for (i = 0; i < 40; i++) {
        durer_scene *sc[ACCEL_STRUCTURES];
        flat_y = rnd_in(&r, -5, 5);
        build_all(sc, flat_triangle_scene, 0);
        for (j = 0; j < 250; j++) {
            /* at a point inside, from 1e-6 to 10 above the plane */
            durer_vec3 at = tv3(rnd_in(&r, -1, 1), flat_y, rnd_in(&r, -2, 1));
            double h = pow(10, rnd_in(&r, -6, 1));
            durer_vec3 o = tv3(at.x + h * rnd_in(&r, -4, 4), flat_y + h, at.z + h * rnd_in(&r, -4, 4));
            hits += expect_found_again(sc, tray(o, tv3(at.x - o.x, at.y - o.y, at.z - o.z)));
        }
        free_all(sc);
    }
    assert_true(hits == 40 * 250);
    /* Every kind of object, instances and CSG, with both transform methods. */
    for (j = 0; j < 2; j++) {
        durer_scene *sc[ACCEL_STRUCTURES];
        build_all(sc, j ? mixed_scene_normalized : mixed_scene, 23);
        for (i = 0; i < 20000; i++) {
            durer_vec3 o = tv3(rnd_in(&r, -14, 14), rnd_in(&r, -14, 14), rnd_in(&r, -14, 14));
            durer_vec3 at = tv3(rnd_in(&r, -9, 9), rnd_in(&r, -9, 9), rnd_in(&r, -9, 9));
            hits += expect_found_again(sc, tray(o, tv3(at.x - o.x, at.y - o.y, at.z - o.z)));
        }
        free_all(sc);
    }
    assert_true(hits > 20000);
}

static void point_csg_scene(durer_scene *s, uint64_t seed)
{
    uint32_t kids, id;
    (void)seed;
    assert_int_equal(durer_scene_add_group(s, &kids), DURER_OK);
    assert_int_equal(durer_scene_add_box(s, kids, tv3(-6, -6, -6), tv3(0, 0, 0), DURER_DEFAULT_MATERIAL, &id),
                     DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, kids, tv3(5, 5, 5), 5, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, 0, DURER_CSG_INTERSECTION, kids, &id), DURER_OK);
}
static void tiny_spheres_scene(durer_scene *s, uint64_t seed)
{
    uint32_t id;
    int k;
    (void)seed;
    for (k = 0; k < 100; k++)
        assert_int_equal(durer_scene_add_sphere(s, 0, tv3(k * 1e-300, 0, 0), 1e-300, DURER_DEFAULT_MATERIAL, &id),
                         DURER_OK);
}

/* Four identical spheres of radius 11.625 and a ray from 2.7e-11 below
 * their bottom pole: the stable roots' t is good to a few ulps of the
 * radius, 2e-5 of t here, so a box test tight to the pole plane z = 0 culled
 * the BVH leaf holding the first spheres once tmax was t.  The BVH returned
 * the third sphere (ties must keep the first) and lost the hit at tmax = t. */
static void identical_spheres_scene(durer_scene *s, uint64_t seed)
{
    uint32_t id;
    int k;
    (void)seed;
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(-5.5, -4.375, 0), 4.125, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    for (k = 0; k < 4; k++)
        assert_int_equal(durer_scene_add_sphere(s, 0, tv3(11.625, 11.625, 11.625), 11.625, DURER_DEFAULT_MATERIAL, &id),
                         DURER_OK);
}

static void test_ties_near_a_pole(void **state)
{
    durer_scene *sc[ACCEL_STRUCTURES];
    durer_hit h;
    rng r;
    int i;
    (void)state;
    build_all(sc, identical_spheres_scene, 0);
    r.s = 3;
    for (i = 0; i < 2000; i++) {
        double below = i == 0 ? 2.7049442424493675e-11 : pow(10, rnd_in(&r, -14, -6));
        durer_ray ray = tray(tv3(11.625 + rnd_in(&r, -1e-6, 1e-6), 11.625 + rnd_in(&r, -1e-6, 1e-6), -below),
                             tv3(rnd_in(&r, -12, 12), rnd_in(&r, -12, 12), rnd_in(&r, 0.1, 12)));
        ray.tmin = i % 2 ? 0 : -INFINITY;
        if (!expect_found_again(sc, ray)) continue;
        assert_int_equal(durer_cast(sc[0], &ray, &h), DURER_HIT);
        assert_true(h.object_id <= 1); /* the first of the four (or the other sphere, behind) */
    }
    free_all(sc);
}

/* Rays from 1e6 .. 1e17 away: a cell face's t is then rounded by far more
 * than the items' margin, and the grid once ended its walk before a cell
 * holding a hit that ties with the best one (and comes first), or beats it. */
static void test_far_origins_agree(void **state)
{
    durer_scene *sc[ACCEL_STRUCTURES];
    rng r;
    int i, hits = 0;
    (void)state;
    build_all(sc, mixed_scene, 31);
    r.s = 77;
    for (i = 0; i < 6000; i++) {
        durer_vec3 at = tv3(rnd_half(&r, -9, 9), rnd_half(&r, -9, 9), rnd_half(&r, -9, 9));
        durer_vec3 d = tv3(rnd_in(&r, -1, 1), rnd_in(&r, -1, 1), rnd_in(&r, -1, 1));
        double far = pow(10, rnd_in(&r, 6, 17));
        if (i % 3 == 0) d.x = d.y = 0; /* along an axis, through shared faces */
        if (d.x == 0 && d.y == 0 && d.z == 0) continue;
        hits +=
            expect_agree(sc, &(durer_ray){tv3(at.x - far * d.x, at.y - far * d.y, at.z - far * d.z), d, 0, INFINITY});
    }
    assert_true(hits > 1000);
    free_all(sc);
}

/* Directions so small along their one axis that every cell face is at
 * t = inf: the grid's walk must end in the cell it starts in (it looped
 * forever once, when its end test became inf - inf). */
static void box_and_far_polygon_scene(durer_scene *s, uint64_t seed)
{
    const durer_vec3 p[3] = {
        {170.25, 276.75, 265.125}, {9.0625, 11.125, 2.34375}, {-103.625, -177.078125, -183.140625}};
    uint32_t id;
    (void)seed;
    assert_int_equal(durer_scene_add_polygon(s, 0, p, 3, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    assert_int_equal(durer_scene_add_box(s, 0, tv3(-12, -12, -12), tv3(0, 0, 0), DURER_DEFAULT_MATERIAL, &id),
                     DURER_OK);
}

/* A mesh reaching x = -1.3e306 makes the box slack huge, so the grid's
 * entry t0 is -inf; times the ray's d.x = 0 that was NaN and the walk
 * started in the wrong column of cells (a fuzz input). */
static void huge_mesh_and_triangle_scene(durer_scene *s, uint64_t seed)
{
    const durer_vec3 v[3] = {{6, -11, 7.875}, {-11.875, -12, -10.625}, {-1.325447749784629e+306, -9, -12}};
    const uint32_t idx[3] = {1, 0, 2};
    uint32_t id;
    (void)seed;
    assert_int_equal(durer_scene_add_mesh(s, 0, v, 3, idx, 1, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    assert_int_equal(durer_scene_add_triangle(s, 0, tv3(-12, 127.15234375, -11.75), tv3(-12, -12, 6.125),
                                              tv3(6.125, -12, -12), DURER_DEFAULT_MATERIAL, &id),
                     DURER_OK);
}

/* The same with the far vertex along z, the axis the ray moves on: the
 * grid's cells are 1e304 long, so along d.z = 9e-130 every cell face is
 * at t = -inf and each step inf; -inf + inf was NaN and ended the walk
 * before the triangle behind (a fuzz input from CI). */
static void deep_mesh_and_triangle_scene(durer_scene *s, uint64_t seed)
{
    const durer_vec3 v[3] = {{6, -11, 7.875}, {-11.875, -12, -10.625}, {-4.75, -4.75, -1.0221284926337498e+305}};
    const uint32_t idx[3] = {1, 0, 2};
    uint32_t id;
    (void)seed;
    assert_int_equal(durer_scene_add_mesh(s, 0, v, 3, idx, 1, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    assert_int_equal(durer_scene_add_triangle(s, 0, tv3(0, -10, -12), tv3(10, -10, -12), tv3(5, 5, -11),
                                              DURER_DEFAULT_MATERIAL, &id),
                     DURER_OK);
}

/* A box turned by an instance, met by a ray whose every object-space
 * component is below 2^-1024, so 1/d is infinite there: the box test read
 * that as a ray that never moves sideways, yet by t = 1.6e308 it has moved
 * 0.2 units.  With tmax = inf the test let the hit through (inf <= inf),
 * with tmax = t it culled it: brute force lost its own hit (a fuzz input). */
static const double turn[16] = {0.31532236239526867,
                                -0.3475869965951307,
                                0.88303742138792929,
                                0,
                                0,
                                0.93050762191231429,
                                0.36627252908604757,
                                0,
                                -0.9489846193555862,
                                -0.11549391915190228,
                                0.29340986156819443,
                                0,
                                0,
                                0,
                                0,
                                1};
static void turned_box_scene(durer_scene *s, uint64_t seed)
{
    uint32_t g;
    (void)seed;
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(
        durer_scene_add_box(s, g, tv3(-12, -12, 3.25), tv3(0, -0.875, 15.25), DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, turn, NULL), DURER_OK);
}

/* Where the line x = 4.625, y = -4 enters that box, in z: its object-space
 * coordinate k is turn^T row k . (x, y, z) = a + b z, inside [lo, hi]. */
static double turned_box_entry_z(void)
{
    const double lo[3] = {-12, -12, 3.25}, hi[3] = {0, -0.875, 15.25}, p[2] = {4.625, -4};
    double z0 = -INFINITY;
    int k;
    for (k = 0; k < 3; k++) {
        double a = turn[k] * p[0] + turn[4 + k] * p[1], b = turn[8 + k];
        double e0 = (lo[k] - a) / b, e1 = (hi[k] - a) / b;
        z0 = fmax(z0, fmin(e0, e1));
    }
    return z0;
}

static void test_tiny_directions_end(void **state)
{
    static const double tiny[] = {1e-300, 1e-308, 4e-320, 5e-324};
    durer_scene *sc[ACCEL_STRUCTURES];
    int i, k;
    (void)state;
    build_all(sc, mixed_scene, 5);
    for (i = 0; i < 4; i++)
        for (k = 0; k < 3; k++) {
            durer_vec3 o = tv3(0.25, -0.25, 0.75), d = tv3(0, 0, 0);
            durer_ray ray;
            if (k == 0) d.x = tiny[i];
            if (k == 1) d.y = -tiny[i];
            if (k == 2) d.z = tiny[i];
            ray = tray(o, d);
            expect_agree(sc, &ray);
            ray.tmin = -INFINITY;
            expect_agree(sc, &ray);
        }
    free_all(sc);
    /* and where the cell faces lie beyond DBL_MAX in t: the box behind,
     * at t = -4.7e307, was missed by the grid (a fuzz input) */
    build_all(sc, box_and_far_polygon_scene, 0);
    {
        durer_ray ray = tray(tv3(-5.875, -5.25, -5.75), tv3(1.2925543555036139e-307, 0, 0));
        ray.tmin = -INFINITY;
        assert_true(expect_agree(sc, &ray));
    }
    free_all(sc);
    build_all(sc, huge_mesh_and_triangle_scene, 0);
    {
        durer_ray ray = tray(tv3(4.625, -4, 0), tv3(0, 0, 9.0819881034350724e-130));
        ray.tmin = -INFINITY;
        assert_true(expect_agree(sc, &ray));
    }
    free_all(sc);
    build_all(sc, turned_box_scene, 0);
    {
        const double dz = 1.3048409837109585e-308;
        durer_ray ray = tray(tv3(4.625, -4, 0), tv3(0, 0, dz));
        durer_hit hit;
        ray.tmin = -INFINITY;
        assert_true(expect_agree(sc, &ray));
        assert_int_equal(durer_cast(sc[0], &ray, &hit), DURER_HIT);
        assert_close(hit.t * dz, turned_box_entry_z(), 1e-12, 0);
        ray.tmax = hit.t; /* found again: every structure, brute force too */
        assert_true(expect_agree(sc, &ray));
    }
    free_all(sc);
    build_all(sc, deep_mesh_and_triangle_scene, 0);
    {
        durer_ray ray = tray(tv3(4.625, -4, 0), tv3(0, 0, 9.0819881034350724e-130));
        durer_hit hit;
        ray.tmin = -INFINITY;
        assert_true(expect_agree(sc, &ray));
        /* the triangle's plane is z = -12 + (y + 10) / 15 there: an
         * independent t, to the rounding of a t of 1e130 */
        assert_int_equal(durer_cast(sc[2], &ray, &hit), DURER_HIT);
        assert_close(hit.t, (-12 + 6.0 / 15) / 9.0819881034350724e-130, 1e-12, 0);
    }
    free_all(sc);
}

/* A sphere squashed to a disc (condition number 5e11, near the 2^40 that
 * instances may have) and turned, so that its object-space rays carry
 * 5e11 times their rounding, seen through its thin world box: every
 * structure still agrees, and finds each hit again at tmax = t. */
static void mat3_mul(const double a[9], const double b[9], double out[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) out[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
}

static void disc_scene(durer_scene *s, uint64_t seed)
{
    /* M = S(1, 1, 2e-12) Rx(0.7) Rz(0.5): a world box 1e-11 thin in z,
     * and an inverse that mixes the huge 5e11 into every object-space
     * component */
    const double rz[9] = {cos(0.5), -sin(0.5), 0, sin(0.5), cos(0.5), 0, 0, 0, 1};
    const double rx[9] = {1, 0, 0, 0, cos(0.7), -sin(0.7), 0, sin(0.7), cos(0.7)};
    const double sq[9] = {1, 0, 0, 0, 1, 0, 0, 0, 2e-12};
    double a[9], c[9], m[16];
    uint32_t g, id;
    int k, i;
    (void)seed;
    mat3_mul(sq, rx, a);
    mat3_mul(a, rz, c);
    tidentity(m);
    for (i = 0; i < 3; i++)
        for (k = 0; k < 3; k++) m[4 * i + k] = c[3 * i + k];
    m[3] = 1;
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, g, tv3(0, 0, 0), 3, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, 0, g, m, &id), DURER_OK);
    for (k = 0; k < 12; k++)
        assert_int_equal(durer_scene_add_sphere(s, 0, tv3(k - 6, 8, 0), 0.4, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
}

static void test_squashed_instance_found_again(void **state)
{
    durer_scene *sc[ACCEL_STRUCTURES];
    rng r;
    int i, hits = 0;
    (void)state;
    build_all(sc, disc_scene, 0);
    r.s = 9;
    for (i = 0; i < 30000; i++) {
        durer_ray probe;
        durer_hit h;
        durer_vec3 at = tv3(1 + rnd_in(&r, -3, 3), rnd_in(&r, -3, 3), rnd_in(&r, -3, 3));
        durer_vec3 o = tv3(rnd_in(&r, -60, 60), rnd_in(&r, -60, 60), rnd_in(&r, 1, 60) * (i % 2 ? 1 : -1));
        probe = tray(o, tv3(at.x - o.x, at.y - o.y, at.z - o.z));
        if (durer_cast(sc[0], &probe, &h) != DURER_HIT) continue;
        hits += expect_found_again(sc, probe);
    }
    assert_true(hits > 300);
    free_all(sc);
}

/* Bounds so small that their volume underflows: a CSG object whose bounds
 * are a point, 100 spheres of radius 1e-300.  The grid's cells once had side
 * 0, making it 512^3 cells (1 GiB); it must stay small, and still agree. */
static void test_grid_of_tiny_bounds_is_small(void **state)
{
    int k, which;
    (void)state;
    for (which = 0; which < 2; which++) {
        durer_scene *sc[ACCEL_STRUCTURES];
        build_all(sc, which ? tiny_spheres_scene : point_csg_scene, 0);
        assert_true(durer_scene_memory(sc[2]) < 100000);
        for (k = 0; k < 50; k++) {
            durer_ray ray = tray(tv3(-1, 0.01 * k, 0.5), tv3(1, -0.01 * k, -0.5));
            expect_agree(sc, &ray);
        }
        free_all(sc);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rays_on_cell_faces_and_corners),
        cmocka_unit_test(test_shared_edges_are_hit),
        cmocka_unit_test(test_hit_found_again_at_tmax),
        cmocka_unit_test(test_grid_of_tiny_bounds_is_small),
        cmocka_unit_test(test_ties_near_a_pole),
        cmocka_unit_test(test_far_origins_agree),
        cmocka_unit_test(test_tiny_directions_end),
        cmocka_unit_test(test_squashed_instance_found_again),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
