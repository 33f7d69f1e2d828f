/* test_accel.c -- BVH and grid against brute force on randomized scenes
 * (spheres, boxes, triangles, polygons, planes, meshes, CSG, instances):
 * every ray gets the same first hit from each structure, including
 * axis-aligned rays along box faces, rays through lattice corners, rays
 * from inside objects and unbounded rays; plus the automatic choice. */
#include "accel_scenes.h"

#include <stdlib.h>

static void mixed_scene(durer_scene *s, uint64_t seed) { build_mixed(s, seed, 150, 1); }
static void mixed_no_planes(durer_scene *s, uint64_t seed) { build_mixed(s, seed, 60, 0); }
/* The same under Option 1: the instances' primitives copied into world space. */
static void mixed_world_space(durer_scene *s, uint64_t seed)
{
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_TRANSFORM_METHOD, DURER_TRANSFORM_WORLD_SPACE), DURER_OK);
    build_mixed(s, seed, 150, 1);
}

static durer_vec3 random_dir(rng *r)
{
    durer_vec3 d;
    do d = tv3(rnd_in(r, -1, 1), rnd_in(r, -1, 1), rnd_in(r, -1, 1));
    while (d.x * d.x + d.y * d.y + d.z * d.z < 1e-4);
    return d;
}

/* Directions with zero components and exact diagonals. */
static durer_vec3 lattice_dir(rng *r)
{
    static const double comps[3] = {-1, 0, 1};
    durer_vec3 d;
    do d = tv3(comps[(int)(rnd(r) * 3)], comps[(int)(rnd(r) * 3)], comps[(int)(rnd(r) * 3)]);
    while (d.x == 0 && d.y == 0 && d.z == 0);
    return d;
}

static void random_rays(durer_scene *sc[ACCEL_STRUCTURES], uint64_t seed, int count, int *hits)
{
    rng r;
    int k;
    r.s = seed;
    for (k = 0; k < count; k++) {
        durer_ray ray;
        int kind = k % 4;
        if (kind == 0) { /* anywhere to anywhere */
            ray = tray(tv3(rnd_in(&r, -14, 14), rnd_in(&r, -14, 14), rnd_in(&r, -14, 14)), random_dir(&r));
        } else if (kind == 1) { /* along the half lattice: box faces, edges and corners */
            ray = tray(tv3(rnd_half(&r, -12, 12), rnd_half(&r, -12, 12), rnd_half(&r, -12, 12)), lattice_dir(&r));
        } else if (kind == 2) { /* from outside toward the middle, unnormalised */
            durer_vec3 o = tv3(rnd_in(&r, -30, 30), rnd_in(&r, -30, 30), rnd_in(&r, -30, 30));
            durer_vec3 p = tv3(rnd_in(&r, -8, 8), rnd_in(&r, -8, 8), rnd_in(&r, -8, 8));
            ray = tray(o, tv3(3 * (p.x - o.x), 3 * (p.y - o.y), 3 * (p.z - o.z)));
        } else { /* the whole line, as orthographic cameras cast */
            ray = tray(tv3(rnd_in(&r, -6, 6), rnd_in(&r, -6, 6), rnd_in(&r, -6, 6)), random_dir(&r));
            ray.tmin = -INFINITY;
        }
        if (k % 7 == 3) ray.tmax = rnd_in(&r, 0.5, 20);
        *hits += expect_agree(sc, &ray);
    }
}

/* Scenes of seeds first..last, 3000 rays each; returns the hits seen. */
static int agree_on_seeds(scene_fn fn, uint64_t first, uint64_t last)
{
    uint64_t seed;
    int hits = 0;
    for (seed = first; seed <= last; seed++) {
        durer_scene *sc[ACCEL_STRUCTURES];
        build_all(sc, fn, seed);
        random_rays(sc, seed * 77, 3000, &hits);
        free_all(sc);
    }
    return hits;
}

static void test_mixed_scenes_agree(void **state)
{
    (void)state;
    assert_true(agree_on_seeds(mixed_scene, 1, 4) > 4000); /* the test looks at hits, not only misses */
}

static void test_world_space_scenes_agree(void **state)
{
    (void)state;
    assert_true(agree_on_seeds(mixed_world_space, 1, 2) > 2000);
}

static void test_scenes_without_planes_agree(void **state)
{
    (void)state;
    assert_true(agree_on_seeds(mixed_no_planes, 11, 13) > 1000);
}

/* Origins inside spheres, boxes and closed meshes: the far side is hit. */
static void inside_scene(durer_scene *s, uint64_t seed)
{
    rng r;
    uint32_t id;
    int k;
    r.s = seed;
    for (k = 0; k < 40; k++) {
        durer_vec3 c = tv3(rnd_half(&r, -8, 8), rnd_half(&r, -8, 8), rnd_half(&r, -8, 8));
        assert_int_equal(durer_scene_add_sphere(s, 0, c, 1.5, DURER_DEFAULT_MATERIAL, &id), 0);
        assert_int_equal(durer_scene_add_box(s, 0, tv3(c.x + 2, c.y, c.z), tv3(c.x + 3, c.y + 1, c.z + 1),
                                             DURER_DEFAULT_MATERIAL, &id),
                         0);
    }
    assert_int_equal(durer_scene_load_obj(s, 0, test_data(COURSE_DIR "/bunny_1k.obj"), DURER_DEFAULT_MATERIAL, &id), 0);
}

static void test_rays_from_inside_agree(void **state)
{
    durer_scene *sc[ACCEL_STRUCTURES];
    durer_box bunny;
    durer_object_info info;
    rng r;
    int k, hits = 0;
    (void)state;
    build_all(sc, inside_scene, 5);
    assert_int_equal(durer_scene_get_object(sc[0], 80, &info), DURER_OK);
    bunny = info.bounds;
    r.s = 99;
    for (k = 0; k < 4000; k++) {
        durer_object_info o;
        durer_vec3 p;
        durer_ray ray;
        assert_int_equal(durer_scene_get_object(sc[0], (uint32_t)(k % 81), &o), DURER_OK);
        if (o.type == DURER_OBJECT_SPHERE)
            p = tv3(o.u.sphere.center.x + rnd_in(&r, -1, 1), o.u.sphere.center.y + rnd_in(&r, -1, 1),
                    o.u.sphere.center.z + rnd_in(&r, -1, 1) * 0.5);
        else if (o.type == DURER_OBJECT_BOX)
            p = tv3(rnd_in(&r, o.u.box.min.x, o.u.box.max.x), rnd_in(&r, o.u.box.min.y, o.u.box.max.y),
                    rnd_in(&r, o.u.box.min.z, o.u.box.max.z));
        else
            p = tv3(rnd_in(&r, bunny.min.x, bunny.max.x), rnd_in(&r, bunny.min.y, bunny.max.y),
                    rnd_in(&r, bunny.min.z, bunny.max.z));
        ray = tray(p, k % 3 ? random_dir(&r) : lattice_dir(&r));
        hits += expect_agree(sc, &ray);
    }
    assert_true(hits > 3000);
    free_all(sc);
}

/* Two or more objects at the same t: every structure reports the one
 * added first, as the loop does (docs/performance.md, ties). */
static void tie_scene(durer_scene *s, uint64_t seed)
{
    uint32_t id;
    int k;
    (void)seed;
    for (k = 0; k < 30; k++) {
        durer_vec3 c = tv3(3.0 * (k % 6), 3.0 * (k / 6), 0);
        assert_int_equal(durer_scene_add_box(s, 0, c, tv3(c.x + 1, c.y + 1, c.z + 1), DURER_DEFAULT_MATERIAL, &id), 0);
        assert_int_equal(durer_scene_add_sphere(s, 0, tv3(c.x, c.y, 5), 1, DURER_DEFAULT_MATERIAL, &id), 0);
        assert_int_equal(durer_scene_add_sphere(s, 0, tv3(c.x, c.y, 5), 1, DURER_DEFAULT_MATERIAL, &id), 0);
        assert_int_equal(durer_scene_add_box(s, 0, c, tv3(c.x + 1, c.y + 1, c.z + 1), DURER_DEFAULT_MATERIAL, &id), 0);
    }
}

static void test_exact_ties_keep_the_first(void **state)
{
    durer_scene *sc[ACCEL_STRUCTURES];
    int k, j;
    (void)state;
    build_all(sc, tie_scene, 0);
    for (k = 0; k < 30; k++)
        for (j = 0; j < 2; j++) {
            durer_vec3 c = tv3(3.0 * (k % 6) + 0.25, 3.0 * (k / 6) + 0.5, j ? 20 : -20);
            durer_ray ray = tray(c, tv3(0, 0, j ? -1 : 1));
            durer_hit h;
            assert_true(expect_agree(sc, &ray));
            assert_int_equal(durer_cast(sc[1], &ray, &h), DURER_HIT);
            /* Independent expectation: from below the box (id 4k) is met at
             * z = 0; from above the sphere (id 4k+1) at z = 5 + sqrt(1 - 0.25^2 - 0.5^2). */
            assert_int_equal(h.object_id, (uint32_t)(4 * k + (j ? 1 : 0)));
            assert_close(h.t, j ? 20 - 5 - sqrt(1 - 0.0625 - 0.25) : 20, 1e-12, 0);
        }
    free_all(sc);
}

/* The course's 40k-triangle bunny, by rays from all around. */
static void bunny_scene(durer_scene *s, uint64_t seed)
{
    uint32_t id;
    (void)seed;
    assert_int_equal(durer_scene_load_obj(s, 0, test_data(COURSE_DIR "/bunny_40k.obj"), DURER_DEFAULT_MATERIAL, &id),
                     0);
}

static void test_big_mesh_agrees(void **state)
{
    durer_scene *sc[ACCEL_STRUCTURES];
    durer_box b;
    rng r;
    int k, hits = 0;
    (void)state;
    build_all(sc, bunny_scene, 0);
    assert_int_equal(durer_scene_bounds(sc[0], &b), DURER_OK);
    r.s = 1234;
    for (k = 0; k < 600; k++) {
        durer_vec3 p = tv3(rnd_in(&r, b.min.x, b.max.x), rnd_in(&r, b.min.y, b.max.y), rnd_in(&r, b.min.z, b.max.z));
        durer_vec3 d = random_dir(&r);
        durer_ray ray = tray(tv3(p.x - 3 * d.x, p.y - 3 * d.y, p.z - 3 * d.z), d);
        hits += expect_agree(sc, &ray);
    }
    assert_true(hits > 100);
    free_all(sc);
}

/* The automatic rule: a few members or triangles get no structure. */
static void test_automatic_choice(void **state)
{
    durer_scene *s = durer_scene_create();
    uint32_t id, small, big, few_tris;
    const durer_vec3 quad[4] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const uint32_t two[6] = {0, 1, 2, 0, 2, 3};
    int k;
    (void)state;
    assert_int_equal(durer_scene_add_group(s, &small), 0);
    assert_int_equal(durer_scene_add_group(s, &big), 0);
    for (k = 0; k < 3; k++)
        assert_int_equal(durer_scene_add_sphere(s, small, tv3(k, 0, 0), 0.5, DURER_DEFAULT_MATERIAL, &id), 0);
    for (k = 0; k < 50; k++)
        assert_int_equal(durer_scene_add_sphere(s, big, tv3(k, 0, 0), 0.5, DURER_DEFAULT_MATERIAL, &id), 0);
    assert_int_equal(durer_scene_add_mesh(s, 0, quad, 4, two, 2, DURER_DEFAULT_MATERIAL, &few_tris), 0);
    id = add_height_field(s, 0, 8, 1, 0.1, 3);
    assert_int_equal(durer_scene_group_accel(s, 0), DURER_ERROR_NOT_COMMITTED);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_scene_group_accel(s, 0), DURER_ACCEL_NONE);
    assert_int_equal(durer_scene_group_accel(s, small), DURER_ACCEL_NONE);
    assert_int_equal(durer_scene_group_accel(s, big), DURER_ACCEL_BVH);
    assert_int_equal(durer_scene_object_accel(s, few_tris), DURER_ACCEL_NONE);
    assert_int_equal(durer_scene_object_accel(s, id), DURER_ACCEL_BVH);
    assert_int_equal(durer_scene_object_accel(s, 0), DURER_ACCEL_NONE); /* a sphere */
    assert_int_equal(durer_scene_group_accel(s, 99), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_object_accel(s, 9999), DURER_ERROR_INVALID_ARGUMENT);
    durer_scene_free(s);
}

/* A forced structure is what gets built, for groups and meshes alike. */
static void test_forced_choice(void **state)
{
    int k;
    (void)state;
    for (k = 1; k < ACCEL_STRUCTURES; k++) {
        durer_scene *s = durer_scene_create();
        uint32_t id;
        set_structure(s, k);
        id = add_height_field(s, 0, 4, 1, 0.1, 3);
        assert_int_equal(durer_scene_commit(s), DURER_OK);
        assert_int_equal(durer_scene_group_accel(s, 0), accel_kind(k));
        assert_int_equal(durer_scene_object_accel(s, id), accel_kind(k));
        durer_scene_free(s);
    }
}

/* Empty groups, groups of planes only, one member. */
static void sparse_scene(durer_scene *s, uint64_t seed)
{
    uint32_t id, empty, planes;
    double m[16];
    tidentity(m);
    assert_int_equal(durer_scene_add_group(s, &empty), 0);
    assert_int_equal(durer_scene_add_group(s, &planes), 0);
    assert_int_equal(durer_scene_add_plane(s, planes, tv3(0, 1, 0), -2, DURER_DEFAULT_MATERIAL, &id), 0);
    assert_int_equal(durer_scene_add_plane(s, planes, tv3(0, 0, 1), -3, DURER_DEFAULT_MATERIAL, &id), 0);
    assert_int_equal(durer_scene_add_instance(s, 0, empty, m, &id), 0);
    assert_int_equal(durer_scene_add_instance(s, 0, planes, m, &id), 0);
    if (seed) assert_int_equal(durer_scene_add_sphere(s, 0, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, &id), 0);
}

/* Ten slivers, a vertex 1e9 away from the two others (1 apart), whose
 * normal from that vertex, (v1-v0)x(v2-v0), lost its bits to the rounding
 * of both long edges (some 1e-7 of its direction): dr_triangle_normal
 * takes it from another vertex, and a mesh hit's inline common case must
 * leave it to that. */
static durer_vec3 sliver_vertex(int i, int k)
{
    return k == 0 ? tv3(-1e9, -1e9 + 2 * i, 3) : k == 1 ? tv3(0.3 + i, 2 * i, 3.1) : tv3(0.823 + i, 2 * i + 1, 2.9);
}
static void add_slivers(durer_scene *s)
{
    durer_vec3 v[30];
    uint32_t idx[30], id;
    int i;
    for (i = 0; i < 30; i++) {
        v[i] = sliver_vertex(i / 3, i % 3);
        idx[i] = (uint32_t)i;
    }
    assert_int_equal(durer_scene_add_mesh(s, 0, v, 30, idx, 10, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
}
/* A sliver hit's unit normal against (v1-v0)x(v2-v1): a long edge good to
 * its last bit times the short one, exact (Sterbenz): good to 1e-15. */
static void expect_sliver_normal(const durer_hit *h)
{
    durer_vec3 v0 = sliver_vertex((int)h->primitive_index, 0), v1 = sliver_vertex((int)h->primitive_index, 1),
               v2 = sliver_vertex((int)h->primitive_index, 2);
    durer_vec3 a = tv3(v1.x - v0.x, v1.y - v0.y, v1.z - v0.z), b = tv3(v2.x - v1.x, v2.y - v1.y, v2.z - v1.z);
    durer_vec3 n = tv3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
    double l = sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    if (!(fabs(h->normal.x - n.x / l) < 1e-12 && fabs(h->normal.y - n.y / l) < 1e-12 &&
          fabs(h->normal.z - n.z / l) < 1e-12)) {
        print_error("sliver %u: normal (%.17g, %.17g, %.17g), expected (%.17g, %.17g, %.17g)\n", h->primitive_index,
                    h->normal.x, h->normal.y, h->normal.z, n.x / l, n.y / l, n.z / l);
        fail();
    }
}

/* A root of a few members, so that the automatic rule loops over them
 * (none.c), most of them meshes with a BVH, which that loop sends to their
 * mesh level straight: overlapping height fields (one shared, so that its
 * triangles tie exactly with the first's and the first must win), a mesh
 * behind a sphere, a mesh of a few triangles (no structure: the loop's own
 * box test), and an instanced field (the general member path). */
static void mesh_members_scene(durer_scene *s, uint64_t seed)
{
    static const durer_vec3 tri[4] = {{-3, -3, 1.5}, {3, -3, 1.5}, {-3, 3, 1.5}, {3, 3, 1.5}};
    static const uint32_t two[6] = {0, 1, 2, 1, 3, 2};
    double m[16] = {0, -1, 0, 12, 1, 0, 0, 0, 0, 0, 1, 0.25, 0, 0, 0, 1};
    uint32_t first, id, group;
    first = add_height_field(s, 0, 12, 12, 1, seed);
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(4, 4, 2), 1.5, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    assert_int_equal(durer_scene_share_mesh(s, 0, first, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    add_height_field(s, 0, 9, 10, 2, seed + 1);
    assert_int_equal(durer_scene_add_mesh(s, 0, tri, 4, two, 2, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    add_slivers(s);
    assert_int_equal(durer_scene_add_group(s, &group), DURER_OK);
    add_height_field(s, group, 6, 12, 1, seed + 2);
    assert_int_equal(durer_scene_add_instance(s, 0, group, m, &id), DURER_OK);
}

/* Every field of a published hit, to the bit (the sign of a zero too). */
static void expect_same_hit(const durer_hit *a, const durer_hit *b)
{
    assert_memory_equal(&a->t, &b->t, sizeof a->t);
    assert_memory_equal(&a->point, &b->point, sizeof a->point);
    assert_memory_equal(&a->normal, &b->normal, sizeof a->normal);
    assert_memory_equal(&a->point_error, &b->point_error, sizeof a->point_error);
    assert_memory_equal(&a->u, &b->u, sizeof a->u);
    assert_memory_equal(&a->v, &b->v, sizeof a->v);
    assert_int_equal(a->object_id, b->object_id);
    assert_int_equal(a->primitive_index, b->primitive_index);
    assert_int_equal(a->instance_id, b->instance_id);
    assert_int_equal(a->material_id, b->material_id);
    assert_int_equal(a->front_face, b->front_face);
}

/* The group loop with its meshes' BVHs (auto) against brute force (none:
 * every mesh its own loop, every member through dr_member_intersect and a
 * box test): the very same hits, field by field, and occlusion. */
static void test_group_loop_meshes_agree(void **state)
{
    uint64_t seed;
    (void)state;
    for (seed = 0; seed < 3; seed++) {
        durer_scene *brute = durer_scene_create(), *loop = durer_scene_create();
        int k, hits = 0, shared = 0, slivers = 0;
        rng r;
        r.s = seed + 11;
        assert_int_equal(durer_scene_set_option(brute, DURER_OPTION_ACCEL, DURER_ACCEL_NONE), DURER_OK);
        mesh_members_scene(brute, seed);
        mesh_members_scene(loop, seed);
        assert_int_equal(durer_scene_commit(brute), DURER_OK);
        assert_int_equal(durer_scene_commit(loop), DURER_OK);
        assert_int_equal(durer_scene_group_accel(loop, DURER_ROOT_GROUP), DURER_ACCEL_NONE);
        assert_int_equal(durer_scene_object_accel(loop, 0), DURER_ACCEL_BVH);
        for (k = 0; k < 4000; k++) {
            durer_hit hb, hl;
            durer_ray ray;
            int rb, rl;
            if (k % 4 == 0) /* down onto the fields, along the lattice of their vertices (edges, corners) */
                ray = tray(tv3(rnd_half(&r, -2, 14), rnd_half(&r, -2, 14), 6), lattice_dir(&r));
            else if (k % 4 == 1) { /* from outside toward the middle */
                durer_vec3 o = tv3(rnd_in(&r, -30, 30), rnd_in(&r, -30, 30), rnd_in(&r, -30, 30));
                durer_vec3 p = tv3(rnd_in(&r, -2, 14), rnd_in(&r, -2, 14), rnd_in(&r, -1, 2));
                ray = tray(o, tv3(p.x - o.x, p.y - o.y, p.z - o.z));
            } else
                ray = tray(tv3(rnd_in(&r, -4, 16), rnd_in(&r, -4, 16), rnd_in(&r, -3, 6)), random_dir(&r));
            if (k % 5 == 3) ray.tmax = rnd_in(&r, 0.5, 12); /* cut short: a mesh beyond tmax is culled */
            if (k % 7 == 2) ray.tmin = -INFINITY;
            rb = durer_cast(brute, &ray, &hb);
            rl = durer_cast(loop, &ray, &hl);
            assert_int_equal(rl, rb);
            assert_int_equal(durer_occluded(loop, &ray), rb);
            if (rb != DURER_HIT) continue;
            expect_same_hit(&hl, &hb);
            hits++;
            shared += hb.object_id == 0; /* the first field: its share (object 2) ties and must lose */
            if (hb.object_id == 5) {
                slivers++;
                expect_sliver_normal(&hl);
            }
            if (hb.t < INFINITY) { /* and again with tmax at the hit: found again (tmax is inclusive) */
                ray.tmax = hb.t;
                assert_int_equal(durer_cast(loop, &ray, &hl), DURER_HIT);
                expect_same_hit(&hl, &hb);
            }
        }
        assert_true(hits > 1000);
        assert_true(shared > 100);
        assert_true(slivers > 20);
        durer_scene_free(brute);
        durer_scene_free(loop);
    }
}

/* A lone mesh's BVH level (its bounds test in lanes, then the walk, the
 * query's triangle part at the first leaf: bvh/mesh.c) against brute force
 * (none: the root's box test, the mesh's own loop) on rays at that level's
 * edges: grazing the mesh's box (through a point a few ulps in or out of a
 * face, parallel to it or across an edge), tmax around the box's entry,
 * tmin below 0 or past the first hit, and long rays low over the field that
 * pass many boxes before their first leaf; for each triangle method and
 * precision, and in world space, the very same hits field by field.  The
 * root is one mesh there, so casts take cast.c's lone-mesh path. */
static durer_vec3 box_edge_point(rng *r, const durer_box *b, int face, int ulps)
{
    double p[3], lo[3] = {b->min.x, b->min.y, b->min.z}, hi[3] = {b->max.x, b->max.y, b->max.z};
    int a = face % 3, k;
    for (k = 0; k < 3; k++) p[k] = rnd_in(r, lo[k], hi[k]);
    p[a] = face < 3 ? lo[a] : hi[a];
    for (k = 0; k < (ulps < 0 ? -ulps : ulps); k++) /* out of the box for ulps > 0 */
        p[a] = nextafter(p[a], (ulps > 0) == (face < 3) ? -INFINITY : INFINITY);
    return tv3(p[0], p[1], p[2]);
}
static void test_mesh_box_edges_agree(void **state)
{
    static const struct { int option, value; } methods[] = {
        {DURER_OPTION_TRIANGLE_METHOD, DURER_TRIANGLE_WATERTIGHT},
        {DURER_OPTION_TRIANGLE_METHOD, DURER_TRIANGLE_MOLLER_TRUMBORE},
        {DURER_OPTION_PRECISION, DURER_PRECISION_FLOAT},
        {DURER_OPTION_TRANSFORM_METHOD, DURER_TRANSFORM_WORLD_SPACE}, /* the root a cast walks is the world's */
    };
    size_t m;
    (void)state;
    for (m = 0; m < sizeof methods / sizeof methods[0]; m++) {
        durer_scene *brute = durer_scene_create(), *bvh = durer_scene_create();
        durer_box b;
        int k, hits = 0, misses = 0;
        rng r;
        r.s = 31 + m;
        assert_int_equal(durer_scene_set_option(brute, DURER_OPTION_ACCEL, DURER_ACCEL_NONE), DURER_OK);
        assert_int_equal(durer_scene_set_option(brute, methods[m].option, methods[m].value), DURER_OK);
        assert_int_equal(durer_scene_set_option(bvh, methods[m].option, methods[m].value), DURER_OK);
        add_height_field(brute, 0, 12, 12, 1, 5);
        add_height_field(bvh, 0, 12, 12, 1, 5);
        assert_int_equal(durer_scene_commit(brute), DURER_OK);
        assert_int_equal(durer_scene_commit(bvh), DURER_OK);
        assert_int_equal(durer_scene_object_accel(bvh, 0), DURER_ACCEL_BVH);
        assert_int_equal(durer_scene_bounds(bvh, &b), DURER_OK);
        for (k = 0; k < 6000; k++) {
            durer_hit hb, hv;
            durer_ray ray;
            int rb, rv, face = k % 6;
            if (k % 5 < 2) { /* through a point a few ulps in or out of a face: along it, or from afar */
                durer_vec3 p = box_edge_point(&r, &b, face, (int)(rnd(&r) * 7) - 3), d = random_dir(&r);
                if (k % 5 == 0) ((double *)&d)[face % 3] = 0; /* parallel to the face */
                ray = tray(tv3(p.x - 30 * d.x, p.y - 30 * d.y, p.z - 30 * d.z), d);
            } else if (k % 5 == 2) { /* down onto the field, tmax about the box's entry */
                durer_vec3 o = tv3(rnd_in(&r, -1, 13), rnd_in(&r, -1, 13), 6);
                durer_vec3 d = tv3(rnd_in(&r, -0.3, 0.3), rnd_in(&r, -0.3, 0.3), -1);
                double entry = (o.z - b.max.z) / -d.z;
                ray = tray(o, d);
                ray.tmax = entry * (1 + (rnd(&r) - 0.5) * 4e-9);
                if (k % 3 == 0) ray.tmax = entry + (rnd(&r) - 0.5) * 0.5; /* or past the first leaves */
            } else if (k % 5 == 3) { /* low over the field from far: many boxes before the first leaf */
                ray = tray(tv3(-40, rnd_in(&r, 0, 12), rnd_in(&r, 0.3, 0.6)),
                           tv3(1, rnd_in(&r, -0.05, 0.05), rnd_in(&r, -0.01, 0.002)));
            } else { /* from inside the box or behind it, tmin below 0 or past a hit */
                durer_vec3 o = tv3(rnd_in(&r, -2, 14), rnd_in(&r, -2, 14), rnd_in(&r, -0.6, 0.6));
                ray = tray(o, random_dir(&r));
                ray.tmin = k % 3 == 0 ? -INFINITY : k % 3 == 1 ? -rnd_in(&r, 0, 20) : rnd_in(&r, 0, 3);
            }
            rb = durer_cast(brute, &ray, &hb);
            rv = durer_cast(bvh, &ray, &hv);
            assert_int_equal(rv, rb);
            assert_int_equal(durer_occluded(bvh, &ray), rb);
            if (rb != DURER_HIT) {
                misses++;
                continue;
            }
            expect_same_hit(&hv, &hb);
            hits++;
            ray.tmax = hb.t; /* found again with tmax at the hit, and not below it */
            assert_int_equal(durer_cast(bvh, &ray, &hv), DURER_HIT);
            expect_same_hit(&hv, &hb);
            ray.tmax = nextafter(hb.t, -INFINITY);
            if (ray.tmax >= ray.tmin) {
                rb = durer_cast(brute, &ray, &hb);
                assert_int_equal(durer_cast(bvh, &ray, &hv), rb);
                if (rb == DURER_HIT) expect_same_hit(&hv, &hb);
            }
        }
        assert_true(hits > 1500 && misses > 1500);
        durer_scene_free(brute);
        durer_scene_free(bvh);
    }
}

static void test_sparse_groups_agree(void **state)
{
    uint64_t seed;
    (void)state;
    for (seed = 0; seed < 2; seed++) {
        durer_scene *sc[ACCEL_STRUCTURES];
        int hits = 0;
        build_all(sc, sparse_scene, seed);
        random_rays(sc, 5 + seed, 400, &hits);
        assert_true(hits > 100);
        free_all(sc);
    }
}

/* 10 000 copies of one triangle (a mesh), all meeting every cell of a
 * grid: every structure reports the first copy, and the grid stays O(N). */
#define COPIES 10000
static void copies_scene(durer_scene *s, uint64_t seed)
{
    const durer_vec3 v[3] = {{-8, -8, 0.25}, {8, -8, 0.25}, {-8, 8, 0.25}};
    uint32_t *idx = (uint32_t *)malloc(3 * COPIES * sizeof *idx), id;
    int k;
    (void)seed;
    assert_non_null(idx);
    for (k = 0; k < 3 * COPIES; k++) idx[k] = (uint32_t)(k % 3);
    assert_int_equal(durer_scene_add_mesh(s, 0, v, 3, idx, COPIES, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    free(idx);
}

/* 600 small spheres in one tiny corner of a large box (a far sphere sets
 * the box): all of them in one cell. */
static void one_cell_scene(durer_scene *s, uint64_t seed)
{
    rng r;
    uint32_t id;
    int k;
    r.s = seed + 1;
    for (k = 0; k < 600; k++)
        assert_int_equal(durer_scene_add_sphere(s, 0,
                                                tv3(rnd_in(&r, 0, 1e-3), rnd_in(&r, 0, 1e-3), rnd_in(&r, 0, 1e-3)),
                                                2e-5, DURER_DEFAULT_MATERIAL, &id),
                         DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, 0, tv3(10, 10, 10), 1, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
}

/* One box spanning every cell among 500 small spheres. */
static void huge_among_small_scene(durer_scene *s, uint64_t seed)
{
    rng r;
    uint32_t id;
    int k;
    r.s = seed + 2;
    assert_int_equal(durer_scene_add_box(s, 0, tv3(-9, -9, -9), tv3(9, 9, 9), DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    for (k = 0; k < 500; k++)
        assert_int_equal(durer_scene_add_sphere(s, 0,
                                                tv3(rnd_in(&r, -12, 12), rnd_in(&r, -12, 12), rnd_in(&r, -12, 12)), 0.2,
                                                DURER_DEFAULT_MATERIAL, &id),
                         DURER_OK);
}

/* The grid's references are at most 8 per item plus one per cell (the
 * bound durer.h documents), and its bytes follow. */
static void expect_grid_bounded(const durer_accel_stats *st, size_t items)
{
    size_t cells = (size_t)st->cells[0] * (size_t)st->cells[1] * (size_t)st->cells[2];
    assert_int_equal(st->kind, DURER_ACCEL_GRID);
    assert_true(cells >= 1);
    if (st->references > 8 * items + cells)
        print_error("%lu references for %lu items in %lu cells\n", (unsigned long)st->references, (unsigned long)items,
                    (unsigned long)cells);
    assert_true(st->references <= 8 * items + cells);
    assert_true(st->bytes <= 4 * (st->references + cells + 1) + 4 * items + 1024); /* + a group's member lists */
}

static void test_overlapping_items_keep_the_grid_small(void **state)
{
    durer_scene *sc[ACCEL_STRUCTURES];
    durer_accel_stats st;
    rng r;
    int k, hits = 0, grid = DURER_ACCEL_GRID - DURER_ACCEL_NONE;
    size_t cells;
    (void)state;
    build_all(sc, copies_scene, 0);
    assert_int_equal(durer_scene_object_accel_stats(sc[grid], 0, &st), DURER_OK);
    expect_grid_bounded(&st, COPIES);
    cells = (size_t)st.cells[0] * (size_t)st.cells[1] * (size_t)st.cells[2];
    /* the whole scene: the mesh's own arrays and the grid, under 64 bytes a
     * triangle plus 4 a cell */
    assert_true(durer_scene_memory(sc[grid]) <= 64 * COPIES + 4 * cells + 4096);
    r.s = 3;
    for (k = 0; k < 300; k++) {
        durer_ray ray =
            tray(tv3(rnd_in(&r, -6, 6), rnd_in(&r, -6, 6), 5), tv3(rnd_in(&r, -1, 1), rnd_in(&r, -1, 1), -1));
        if (expect_agree(sc, &ray)) {
            durer_hit h;
            hits++;
            assert_int_equal(durer_cast(sc[grid], &ray, &h), DURER_HIT);
            assert_int_equal(h.primitive_index, 0); /* the first of equal hits */
        }
    }
    assert_true(hits > 100);
    random_rays(sc, 17, 1000, &hits);
    free_all(sc);
}

static void test_crowded_and_huge_items_agree(void **state)
{
    durer_scene *sc[ACCEL_STRUCTURES];
    durer_accel_stats st;
    rng r;
    int k, hits = 0, grid = DURER_ACCEL_GRID - DURER_ACCEL_NONE;
    (void)state;
    build_all(sc, one_cell_scene, 0);
    assert_int_equal(durer_scene_group_accel_stats(sc[grid], DURER_ROOT_GROUP, &st), DURER_OK);
    expect_grid_bounded(&st, 601);
    r.s = 9;
    for (k = 0; k < 2000; k++) { /* toward the crowded corner */
        durer_vec3 o = tv3(rnd_in(&r, -3, 3), rnd_in(&r, -3, 3), rnd_in(&r, -3, 3));
        durer_vec3 p = tv3(rnd_in(&r, 0, 1e-3), rnd_in(&r, 0, 1e-3), rnd_in(&r, 0, 1e-3));
        durer_ray ray = tray(o, tv3(p.x - o.x, p.y - o.y, p.z - o.z));
        hits += expect_agree(sc, &ray);
    }
    assert_true(hits > 20);
    free_all(sc);
    hits = 0;
    build_all(sc, huge_among_small_scene, 0);
    assert_int_equal(durer_scene_group_accel_stats(sc[grid], DURER_ROOT_GROUP, &st), DURER_OK);
    expect_grid_bounded(&st, 501);
    random_rays(sc, 23, 2000, &hits);
    assert_true(hits > 500);
    free_all(sc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mixed_scenes_agree),
        cmocka_unit_test(test_world_space_scenes_agree),
        cmocka_unit_test(test_scenes_without_planes_agree),
        cmocka_unit_test(test_rays_from_inside_agree),
        cmocka_unit_test(test_exact_ties_keep_the_first),
        cmocka_unit_test(test_big_mesh_agrees),
        cmocka_unit_test(test_automatic_choice),
        cmocka_unit_test(test_forced_choice),
        cmocka_unit_test(test_sparse_groups_agree),
        cmocka_unit_test(test_group_loop_meshes_agree),
        cmocka_unit_test(test_mesh_box_edges_agree),
        cmocka_unit_test(test_overlapping_items_keep_the_grid_small),
        cmocka_unit_test(test_crowded_and_huge_items_agree),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
