/* accel_scenes.h -- randomized scenes and rays for the acceleration tests:
 * the same scene is built once per structure (none = brute force) and
 * every ray must give the same first hit from each. */
#ifndef DURER_ACCEL_SCENES_H
#define DURER_ACCEL_SCENES_H

#include "testutil.h"

#include <stdlib.h>

/* A small deterministic generator (xorshift64*), so failures repeat. */
typedef struct rng {
    uint64_t s;
} rng;
static inline double rnd(rng *r)
{
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    return (double)((r->s * 2685821657736338717ull) >> 11) * 0x1p-53;
}
static inline double rnd_in(rng *r, double lo, double hi) { return lo + (hi - lo) * rnd(r); }
/* Multiples of 1/2 in [lo, hi]: boxes share faces, rays run along them. */
static inline double rnd_half(rng *r, int lo, int hi) { return 0.5 * (2 * lo + (int)(rnd(r) * (2 * (hi - lo) + 1))); }

/* Every structure, in durer_accel order from NONE (brute force: the
 * reference the others must equal), then the BVH built at
 * DURER_BVH_QUALITY_HIGH. */
#define ACCEL_KINDS (DURER_ACCEL_COUNT - DURER_ACCEL_NONE)
#define ACCEL_STRUCTURES (ACCEL_KINDS + 1)
#define accel_kind(k) ((durer_accel)((k) < ACCEL_KINDS ? DURER_ACCEL_NONE + (k) : DURER_ACCEL_BVH))
#define accel_quality(k) ((k) < ACCEL_KINDS ? DURER_BVH_QUALITY_DEFAULT : DURER_BVH_QUALITY_HIGH)
#define accel_name(k) ((k) < ACCEL_KINDS ? durer_accel_name(accel_kind(k)) : "bvh (bvh-quality=high)")

/* Structure k's options on scene s. */
static inline void set_structure(durer_scene *s, int k)
{
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_ACCEL, accel_kind(k)), DURER_OK);
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_BVH_QUALITY, accel_quality(k)), DURER_OK);
}

/* An n x n noisy height field over [0, size]^2 in z, 2 n^2 triangles. */
static inline uint32_t add_height_field(durer_scene *s, uint32_t group, int n, double size, double noise, uint64_t seed)
{
    rng r;
    durer_vec3 *v = (durer_vec3 *)malloc((size_t)(n + 1) * (n + 1) * sizeof *v);
    uint32_t *idx = (uint32_t *)malloc((size_t)6 * n * n * sizeof *idx), id = DURER_INVALID_ID;
    int i, j, k = 0;
    r.s = seed * 0x9E3779B97F4A7C15ull + 1;
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++) v[j * (n + 1) + i] = tv3(size * i / n, size * j / n, noise * (rnd(&r) - 0.5));
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            uint32_t a = (uint32_t)(j * (n + 1) + i), b = a + 1, c = a + (uint32_t)(n + 1), d = c + 1;
            idx[k++] = a;
            idx[k++] = b;
            idx[k++] = d;
            idx[k++] = a;
            idx[k++] = d;
            idx[k++] = c;
        }
    assert_int_equal(durer_scene_add_mesh(s, group, v, (size_t)(n + 1) * (n + 1), idx, (size_t)2 * n * n,
                                          DURER_DEFAULT_MATERIAL, &id),
                     DURER_OK);
    free(v);
    free(idx);
    return id;
}

/* An affine matrix: rotation about a random axis, anisotropic scale, shift. */
static inline void random_matrix(rng *r, double m[16])
{
    double ax = rnd_in(r, -1, 1), ay = rnd_in(r, -1, 1), az = rnd_in(r, -1, 1), l = sqrt(ax * ax + ay * ay + az * az);
    double a = rnd_in(r, 0, 6.283), c = cos(a), s = sin(a), C = 1 - c, sc[3];
    double R[9];
    int i, j;
    if (l < 1e-3) {
        ax = 1;
        ay = az = 0;
        l = 1;
    }
    ax /= l;
    ay /= l;
    az /= l;
    R[0] = c + ax * ax * C;
    R[1] = ax * ay * C - az * s;
    R[2] = ax * az * C + ay * s;
    R[3] = ay * ax * C + az * s;
    R[4] = c + ay * ay * C;
    R[5] = ay * az * C - ax * s;
    R[6] = az * ax * C - ay * s;
    R[7] = az * ay * C + ax * s;
    R[8] = c + az * az * C;
    for (i = 0; i < 3; i++) sc[i] = rnd_in(r, 0.3, 2);
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) m[4 * i + j] = R[3 * i + j] * sc[j];
        m[4 * i + 3] = rnd_in(r, -8, 8);
    }
    m[12] = m[13] = m[14] = 0;
    m[15] = 1;
}

/* A mixed scene in [-10, 10]^3: spheres, boxes on the half lattice,
 * triangles, polygons, two planes, meshes, CSG objects, and instances of a
 * group that holds a height field and spheres (itself holding a nested
 * instance). */
static inline void build_mixed(durer_scene *s, uint64_t seed, int objects, int with_planes)
{
    rng r;
    uint32_t id, sub, inner;
    double m[16];
    int k;
    r.s = seed * 0x9E3779B97F4A7C15ull + 7;
    for (k = 0; k < objects; k++) {
        int kind = (int)(rnd(&r) * 4);
        durer_vec3 c = tv3(rnd_half(&r, -9, 9), rnd_half(&r, -9, 9), rnd_half(&r, -9, 9));
        if (kind == 0) {
            assert_int_equal(durer_scene_add_sphere(s, 0, c, rnd_half(&r, 0, 2) + 0.25, DURER_DEFAULT_MATERIAL, &id),
                             0);
        } else if (kind == 1) {
            durer_vec3 e = tv3(rnd_half(&r, 0, 2) + 0.5, rnd_half(&r, 0, 2) + 0.5, rnd_half(&r, 0, 2) + 0.5);
            assert_int_equal(
                durer_scene_add_box(s, 0, c, tv3(c.x + e.x, c.y + e.y, c.z + e.z), DURER_DEFAULT_MATERIAL, &id), 0);
        } else if (kind == 2) {
            durer_vec3 b = tv3(c.x + rnd_half(&r, -2, 2), c.y + rnd_half(&r, -2, 2), c.z + 1);
            durer_vec3 d = tv3(c.x + 1, c.y + rnd_half(&r, -2, 2), c.z + rnd_half(&r, -2, 2));
            if (durer_scene_add_triangle(s, 0, c, b, d, DURER_DEFAULT_MATERIAL, &id) != DURER_OK) k--;
        } else {
            durer_vec3 p[5];
            double rad = rnd_in(&r, 0.5, 2);
            int i;
            for (i = 0; i < 5; i++) {
                double a = 6.2831853 * i / 5 + (i % 2) * 0.4;
                double rr = (i % 2) ? rad * 0.5 : rad; /* a star: not convex */
                p[i] = tv3(c.x + rr * cos(a), c.y + rr * sin(a), c.z);
            }
            assert_int_equal(durer_scene_add_polygon(s, 0, p, 5, DURER_DEFAULT_MATERIAL, &id), 0);
        }
    }
    if (with_planes) {
        assert_int_equal(durer_scene_add_plane(s, 0, tv3(0, 0, 1), -11, DURER_DEFAULT_MATERIAL, &id), 0);
        assert_int_equal(durer_scene_add_plane(s, 0, tv3(1, 1, 0), 14, DURER_DEFAULT_MATERIAL, &id), 0);
    }
    add_height_field(s, 0, 12, 6, 1.0, seed);
    for (k = 0; k < 6; k++) { /* CSG: a box with a sphere, by union, intersection, difference */
        uint32_t kids;
        durer_vec3 c = tv3(rnd_half(&r, -8, 8), rnd_half(&r, -8, 8), rnd_half(&r, -8, 8));
        assert_int_equal(durer_scene_add_group(s, &kids), 0);
        assert_int_equal(durer_scene_add_box(s, kids, c, tv3(c.x + 2, c.y + 2, c.z + 2), DURER_DEFAULT_MATERIAL, &id),
                         0);
        assert_int_equal(
            durer_scene_add_sphere(s, kids, tv3(c.x + 2, c.y + 1, c.z + 1), 1.2, DURER_DEFAULT_MATERIAL, &id), 0);
        assert_int_equal(durer_scene_add_csg(s, 0, (durer_csg_op)(k % 3), kids, &id), 0);
    }
    assert_int_equal(durer_scene_add_group(s, &inner), 0);
    add_height_field(s, inner, 6, 2, 0.5, seed + 1);
    assert_int_equal(durer_scene_add_sphere(s, inner, tv3(1, 1, 1), 0.5, DURER_DEFAULT_MATERIAL, &id), 0);
    assert_int_equal(durer_scene_add_group(s, &sub), 0);
    add_height_field(s, sub, 10, 3, 0.8, seed + 2);
    for (k = 0; k < 12; k++)
        assert_int_equal(durer_scene_add_sphere(s, sub, tv3(rnd_in(&r, 0, 3), rnd_in(&r, 0, 3), rnd_in(&r, 0, 1)),
                                                rnd_in(&r, 0.1, 0.4), DURER_DEFAULT_MATERIAL, &id),
                         0);
    random_matrix(&r, m);
    assert_int_equal(durer_scene_add_instance(s, sub, inner, m, &id), 0);
    for (k = 0; k < 10; k++) {
        random_matrix(&r, m);
        assert_int_equal(durer_scene_add_instance(s, 0, sub, m, &id), 0);
    }
}

typedef void (*scene_fn)(durer_scene *s, uint64_t seed);

/* The scene once per structure (committed), brute force first. */
static inline void build_all(durer_scene *sc[ACCEL_STRUCTURES], scene_fn fn, uint64_t seed)
{
    int k;
    for (k = 0; k < ACCEL_STRUCTURES; k++) {
        sc[k] = durer_scene_create();
        assert_non_null(sc[k]);
        set_structure(sc[k], k);
        fn(sc[k], seed);
        assert_int_equal(durer_scene_commit(sc[k]), DURER_OK);
    }
}

static inline void free_all(durer_scene *sc[ACCEL_STRUCTURES])
{
    int k;
    for (k = 0; k < ACCEL_STRUCTURES; k++) durer_scene_free(sc[k]);
}

/* Every structure gives brute force's first hit: same t to the bit, same
 * object, triangle and instance; and the occlusion query agrees. Returns
 * 1 for a hit. */
static inline int expect_agree(durer_scene *sc[ACCEL_STRUCTURES], const durer_ray *ray)
{
    durer_hit h[ACCEL_STRUCTURES];
    int res[ACCEL_STRUCTURES], k;
    for (k = 0; k < ACCEL_STRUCTURES; k++) {
        res[k] = durer_cast(sc[k], ray, &h[k]);
        assert_true(res[k] == DURER_HIT || res[k] == DURER_MISS);
        assert_int_equal(durer_occluded(sc[k], ray), res[k]);
    }
    for (k = 1; k < ACCEL_STRUCTURES; k++) {
        int same = res[k] == res[0];
        if (same && res[0] == DURER_HIT)
            same = h[k].t == h[0].t && h[k].object_id == h[0].object_id &&
                   h[k].primitive_index == h[0].primitive_index && h[k].instance_id == h[0].instance_id;
        if (!same) {
            print_error("%s disagrees with brute force on ray o=(%.17g, %.17g, %.17g) d=(%.17g, %.17g, %.17g) "
                        "tmin=%g: %s t=%.17g obj=%u prim=%u inst=%u vs %s t=%.17g obj=%u prim=%u inst=%u\n",
                        accel_name(k), ray->origin.x, ray->origin.y, ray->origin.z, ray->direction.x, ray->direction.y,
                        ray->direction.z, ray->tmin, accel_name(k), res[k] ? h[k].t : 0, h[k].object_id,
                        h[k].primitive_index, h[k].instance_id, accel_name(0), res[0] ? h[0].t : 0, h[0].object_id,
                        h[0].primitive_index, h[0].instance_id);
            fail();
        }
    }
    return res[0] == DURER_HIT;
}

#endif
