/* Shared meshes (issue 16): a scene file's TriangleMesh statements of one
 * OBJ file share one load, objects share a mesh (durer_scene_share_mesh),
 * and meshes over the caller's buffers at any stride
 * (durer_scene_add_mesh_shared).  The expectations are independent of the
 * sharing: the same scenes built from separate copies, hand counts of the
 * bytes the library holds, and the counting allocator's live bytes. */
#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "parse_helpers.h"

#define MIT_DIR DURER_SOURCE_DIR "/scenes/mit6837"
#define STATEMENTS 64
#define RES 48

/* ------------------------------------------------------------- helpers */

static void write_all(const char *path, const char *text, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

/* 64 Transforms in an 8 x 8 grid, each turned and scaled its own way, with
 * two materials by turns; statement k names names[k]. */
static char *grid_scene(const char *const *names)
{
    size_t cap = 64 * 1024, o = 0;
    char *t = (char *)malloc(cap);
    int k;
    assert_non_null(t);
    o += (size_t)snprintf(t + o, cap - o,
                          "PerspectiveCamera { center 0 0.2 3.2 direction 0 0 -1 up 0 1 0 angle 45 }\n"
                          "Lights { numLights 1 DirectionalLight { direction -0.3 -1 -0.5 color 1 1 1 } }\n"
                          "Background { color 0.1 0.1 0.1 ambientLight 0.2 0.2 0.2 }\n"
                          "Materials { numMaterials 2 PhongMaterial { diffuseColor 0.8 0.7 0.6 }\n"
                          "  PhongMaterial { diffuseColor 0.2 0.5 0.9 specularColor 1 1 1 exponent 20 } }\n"
                          "Group { numObjects %d\n",
                          STATEMENTS + 1);
    o += (size_t)snprintf(t + o, cap - o, "  MaterialIndex 0 Plane { normal 0 1 0 offset -1.2 }\n");
    for (k = 0; k < STATEMENTS; k++)
        o += (size_t)snprintf(t + o, cap - o,
                              "  MaterialIndex %d Transform { Translate %g %g 0 YRotate %d UniformScale %g "
                              "TriangleMesh { obj_file %s } }\n",
                              k % 2, -1.4 + 0.4 * (k % 8), -1.2 + 0.35 * (k / 8), 11 * k, 0.9 + 0.01 * k, names[k]);
    o += (size_t)snprintf(t + o, cap - o, "}\n");
    assert_true(o < cap);
    return t;
}

typedef struct buffers {
    float color[3 * RES * RES];
    double depth[RES * RES], normal[3 * RES * RES], position[3 * RES * RES];
    uint32_t ids[RES * RES];
} buffers;

static void render_all(durer_scene *s, buffers *b)
{
    durer_camera cam;
    durer_render_options opt;
    durer_framebuffer fb;
    assert_int_equal(durer_scene_get_camera(s, &cam), DURER_OK);
    durer_render_options_default(&opt);
    opt.threads = 1;
    opt.shadows = 1;
    fb.width = fb.height = RES;
    fb.color = b->color;
    fb.depth = b->depth;
    fb.normal = b->normal;
    fb.object_id = b->ids;
    fb.position = b->position;
    assert_int_equal(durer_render(s, &cam, &opt, &fb), DURER_OK);
}

/* Two scenes, fs to share and fc to copy, with the same options. */
static void open_pair(fixture *fs, fixture *fc, int accel, int method)
{
    fixture *f[2];
    int k;
    f[0] = fs;
    f[1] = fc;
    for (k = 0; k < 2; k++) {
        fixture_open(f[k]);
        assert_int_equal(durer_scene_set_option(f[k]->s, DURER_OPTION_ACCEL, accel), DURER_OK);
        assert_int_equal(durer_scene_set_option(f[k]->s, DURER_OPTION_TRIANGLE_METHOD, method), DURER_OK);
    }
}

static void load_and_commit(fixture *f, const char *text, const char *dir, int accel)
{
    load_ok(f, text, dir);
    assert_int_equal(durer_scene_set_option(f->s, DURER_OPTION_ACCEL, accel), DURER_OK);
    assert_int_equal(durer_scene_commit(f->s), DURER_OK);
}

/* ------------------------------------------------- scene files: one load */

/* 64 statements of one file (spelt three ways) against 64 copies of it under
 * other names: the same buffers to the bit, under every structure; the
 * first shares one mesh, the second holds 64. */
static void test_one_load_per_obj_file(void **state)
{
    char dir[] = "/tmp/durer-share-XXXXXX", path[8192], sub[512];
    char same[STATEMENTS][64], copies[STATEMENTS][64];
    const char *same_names[STATEMENTS], *copy_names[STATEMENTS];
    size_t n, held_one, held_copies;
    char *obj, *text_same, *text_copies;
    static buffers a, b;
    int k, accel;
    (void)state;
    assert_non_null(mkdtemp(dir));
    obj = slurp_file(MIT_DIR "/bunny_1k.obj", &n);
    snprintf(path, sizeof path, "%s/one.obj", dir);
    write_all(path, obj, n);
    snprintf(sub, sizeof sub, "%s/sub", dir);
    assert_int_equal(mkdir(sub, 0700), 0);
    for (k = 0; k < STATEMENTS; k++) {
        snprintf(same[k], sizeof same[k], "%s", k % 3 == 0 ? "one.obj" : k % 3 == 1 ? "./one.obj" : "sub/../one.obj");
        snprintf(copies[k], sizeof copies[k], "copy%d.obj", k);
        snprintf(path, sizeof path, "%s/%s", dir, copies[k]);
        write_all(path, obj, n);
        same_names[k] = same[k];
        copy_names[k] = copies[k];
    }
    /* One modification time for every file, so that only the inode tells
     * the copies apart from one.obj. */
    for (k = -1; k < STATEMENTS; k++) {
        struct timespec times[2];
        times[0].tv_sec = times[1].tv_sec = 1700000000;
        times[0].tv_nsec = times[1].tv_nsec = 0;
        snprintf(path, sizeof path, "%s/%s", dir, k < 0 ? "one.obj" : copies[k]);
        assert_int_equal(utimensat(AT_FDCWD, path, times, 0), 0);
    }
    text_same = grid_scene(same_names);
    text_copies = grid_scene(copy_names);
    for (accel = 0; accel < DURER_ACCEL_COUNT; accel++) {
        fixture fs, fc;
        durer_object_info first;
        uint32_t id;
        load_and_commit(&fs, text_same, dir, accel);
        load_and_commit(&fc, text_copies, dir, accel);
        assert_int_equal(durer_scene_get_object(fs.s, 1, &first), DURER_OK);
        assert_int_equal(durer_scene_object_count(fs.s), STATEMENTS + 1);
        assert_int_equal(durer_scene_object_count(fc.s), STATEMENTS + 1);
        for (id = 1; id <= STATEMENTS; id++) {
            durer_object_info os, oc;
            assert_int_equal(durer_scene_get_object(fs.s, id, &os), DURER_OK);
            assert_int_equal(durer_scene_get_object(fc.s, id, &oc), DURER_OK);
            assert_int_equal(os.type, DURER_OBJECT_MESH);
            assert_int_equal(os.material, (id - 1) % 2);
            assert_int_equal(os.u.mesh.mesh, 1); /* the first statement's */
            assert_int_equal(os.u.mesh.users, STATEMENTS);
            assert_int_equal(oc.u.mesh.mesh, id); /* each its own */
            assert_int_equal(oc.u.mesh.users, 1);
            assert_int_equal(os.u.mesh.triangle_count, 1000);
            assert_ptr_equal(os.u.mesh.vertices, first.u.mesh.vertices); /* one array */
            assert_int_equal(durer_scene_object_accel(fs.s, id), durer_scene_object_accel(fc.s, id));
        }
        render_all(fs.s, &a);
        render_all(fc.s, &b);
        assert_memory_equal(a.color, b.color, sizeof a.color);
        assert_memory_equal(a.depth, b.depth, sizeof a.depth);
        assert_memory_equal(a.normal, b.normal, sizeof a.normal);
        assert_memory_equal(a.position, b.position, sizeof a.position);
        assert_memory_equal(a.ids, b.ids, sizeof a.ids);
        for (k = 0, n = 0; k < RES * RES; k++) n += a.ids[k] != DURER_INVALID_ID && a.ids[k] > 0;
        assert_true(n > RES * RES / 10); /* the bunnies are in view */
        /* The copies hold 63 more meshes: vertices, indices and structure. */
        held_one = durer_scene_memory(fs.s);
        held_copies = durer_scene_memory(fc.s);
        assert_true(held_copies - held_one >= (STATEMENTS - 1) * (1000 * 3 * sizeof(uint32_t)));
        fixture_close(&fs);
        fixture_close(&fc);
    }
    for (k = 0; k < STATEMENTS; k++) {
        snprintf(path, sizeof path, "%s/%s", dir, copies[k]);
        unlink(path);
    }
    snprintf(path, sizeof path, "%s/one.obj", dir);
    unlink(path);
    rmdir(sub);
    rmdir(dir);
    free(obj);
    free(text_same);
    free(text_copies);
}

/* A file that fails to load fails the scene file at its first statement,
 * located, once; nothing leaks. */
static void test_failed_obj_reported_at_first_statement(void **state)
{
    (void)state;
    expect_scene_error_in(DURER_SOURCE_DIR "/scenes",
                          "Group { numObjects 2\n"
                          "  TriangleMesh { obj_file octahedron.obj }\n"
                          "  TriangleMesh { obj_file missing.obj }\n"
                          "  TriangleMesh { obj_file missing.obj }\n}\n",
                          DURER_ERROR_IO,
                          "t.txt:3:27: TriangleMesh: cannot open OBJ file '" DURER_SOURCE_DIR
                          "/scenes/missing.obj': No such file or directory");
}

/* ------------------------------------------------- the C API: sharing */

static const durer_vec3 cube_v[8] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                     {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
static const uint32_t cube_i[36] = {0, 3, 2, 0, 2, 1, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                    3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5};

static uint64_t rng_next(uint64_t *x)
{
    *x ^= *x << 13;
    *x ^= *x >> 7;
    *x ^= *x << 17;
    return *x;
}
static double unit(uint64_t *x) { return (double)(rng_next(x) >> 11) / 9007199254740992.0 * 2 - 1; }

/* Random rays toward the region of the scenes below: the same hits, to the
 * bit, in both scenes. */
static void same_hits(const durer_scene *a, const durer_scene *b, int rays)
{
    uint64_t x = 0x9E3779B97F4A7C15ull;
    int k, hits = 0;
    for (k = 0; k < rays; k++) {
        durer_ray r;
        durer_hit ha, hb;
        int ra, rb;
        durer_vec3 to;
        r.origin = tv3(9 * unit(&x), 9 * unit(&x), 9 * unit(&x));
        to = tv3(1.5 + 5 * unit(&x), -1 + 2 * unit(&x), 1.5 * unit(&x)); /* where the cubes are */
        r.direction = tv3(to.x - r.origin.x, to.y - r.origin.y, to.z - r.origin.z);
        r.tmin = 0;
        r.tmax = INFINITY;
        memset(&ha, 0, sizeof ha);
        memset(&hb, 0, sizeof hb);
        ra = durer_cast(a, &r, &ha);
        rb = durer_cast(b, &r, &hb);
        assert_int_equal(ra, rb);
        assert_memory_equal(&ha, &hb, sizeof ha);
        assert_int_equal(durer_occluded(a, &r), durer_occluded(b, &r));
        hits += ra == DURER_HIT;
    }
    assert_true(hits > rays / 10);
}

/* Three placements of the closed cube (one plain, two in translated
 * groups), then a CSG difference of the cube and a shifted one: by sharing
 * the first mesh, or by copies of it. */
static void build_cubes(durer_scene *s, int share)
{
    uint32_t first, g, children, holder, id;
    double m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    int k;
    assert_int_equal(durer_scene_add_mesh(s, DURER_ROOT_GROUP, cube_v, 8, cube_i, 12, DURER_DEFAULT_MATERIAL, &first),
                     DURER_OK);
    for (k = 1; k <= 2; k++) {
        assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
        if (share) assert_int_equal(durer_scene_share_mesh(s, g, first, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
        else assert_int_equal(durer_scene_add_mesh(s, g, cube_v, 8, cube_i, 12, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
        assert_int_equal(id, (uint32_t)k);
        m[3] = 3.0 * k;
        m[7] = -1.0 * k;
        assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_OK);
    }
    assert_int_equal(durer_scene_add_group(s, &children), DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_DIFFERENCE, children, NULL), DURER_OK);
    if (share) assert_int_equal(durer_scene_share_mesh(s, children, 1, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    else
        assert_int_equal(durer_scene_add_mesh(s, children, cube_v, 8, cube_i, 12, DURER_DEFAULT_MATERIAL, NULL),
                         DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &holder), DURER_OK);
    if (share) assert_int_equal(durer_scene_share_mesh(s, holder, 0, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    else
        assert_int_equal(durer_scene_add_mesh(s, holder, cube_v, 8, cube_i, 12, DURER_DEFAULT_MATERIAL, NULL),
                         DURER_OK);
    m[3] = -3.5;
    m[7] = 0.5;
    m[11] = 0.5;
    assert_int_equal(durer_scene_add_instance(s, children, holder, m, NULL), DURER_OK);
    m[3] = m[7] = m[11] = 0;
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL), DURER_OK);
}

static void test_shared_objects_equal_copies(void **state)
{
    int accel;
    (void)state;
    for (accel = 0; accel < DURER_ACCEL_COUNT; accel++) {
        fixture fs, fc;
        durer_object_info o;
        uint32_t id;
        open_pair(&fs, &fc, accel, DURER_TRIANGLE_WATERTIGHT);
        build_cubes(fs.s, 1);
        build_cubes(fc.s, 0);
        assert_int_equal(durer_scene_commit(fs.s), DURER_OK); /* the CSG children are closed */
        assert_int_equal(durer_scene_commit(fc.s), DURER_OK);
        same_hits(fs.s, fc.s, 4000);
        for (id = 0; id < durer_scene_object_count(fs.s); id++) {
            assert_int_equal(durer_scene_get_object(fs.s, id, &o), DURER_OK);
            if (o.type != DURER_OBJECT_MESH) continue;
            assert_int_equal(o.u.mesh.mesh, 0);
            assert_int_equal(o.u.mesh.users, 5);
            assert_int_equal(o.u.mesh.caller_buffers, 0);
            assert_int_equal(durer_scene_object_accel(fs.s, id), durer_scene_object_accel(fc.s, id));
        }
        /* The copies hold four more cubes' arrays and structures. */
        assert_true(durer_scene_memory(fc.s) - durer_scene_memory(fs.s) >= 4 * (sizeof cube_v + sizeof cube_i));
        fixture_close(&fs);
        fixture_close(&fc);
    }
}

static void test_share_mesh_errors(void **state)
{
    fixture f;
    uint32_t sphere, mesh;
    (void)state;
    fixture_open(&f);
    assert_int_equal(durer_scene_add_sphere(f.s, DURER_ROOT_GROUP, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, &sphere),
                     DURER_OK);
    assert_int_equal(durer_scene_share_mesh(f.s, DURER_ROOT_GROUP, sphere, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_string_equal(durer_scene_error(f.s), "mesh: object 0 is not a mesh");
    assert_int_equal(durer_scene_share_mesh(f.s, DURER_ROOT_GROUP, 7, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_add_mesh(f.s, DURER_ROOT_GROUP, cube_v, 8, cube_i, 12, DURER_DEFAULT_MATERIAL, &mesh),
                     DURER_OK);
    assert_int_equal(durer_scene_share_mesh(f.s, 5, mesh, DURER_DEFAULT_MATERIAL, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_share_mesh(f.s, DURER_ROOT_GROUP, mesh, 3, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_object_count(f.s), 2); /* the refused calls added nothing */
    assert_int_equal(durer_scene_commit(f.s), DURER_OK);
    assert_int_equal(durer_scene_share_mesh(f.s, DURER_ROOT_GROUP, mesh, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_COMMITTED);
    fixture_close(&f);
}

/* What an extra object drawing a mesh costs, committed, at 1, 1024 and
 * 65536 objects: at most 256 bytes each. */
static void test_memory_per_shared_object(void **state)
{
    static const size_t counts[3] = {1, 1024, 65536};
    size_t held[3], k, i;
    (void)state;
    for (k = 0; k < 3; k++) {
        fixture f;
        uint32_t first;
        fixture_open(&f);
        assert_int_equal(
            durer_scene_add_mesh(f.s, DURER_ROOT_GROUP, cube_v, 8, cube_i, 12, DURER_DEFAULT_MATERIAL, &first),
            DURER_OK);
        for (i = 1; i < counts[k]; i++)
            assert_int_equal(durer_scene_share_mesh(f.s, DURER_ROOT_GROUP, first, DURER_DEFAULT_MATERIAL, NULL),
                             DURER_OK);
        assert_int_equal(durer_scene_commit(f.s), DURER_OK);
        held[k] = durer_scene_memory(f.s);
        fixture_close(&f);
    }
    print_message("memory: %lu bytes for 1 object, %lu for 1024 (%.1f per extra), %lu for 65536 (%.1f per extra)\n",
                  (unsigned long)held[0], (unsigned long)held[1], (double)(held[1] - held[0]) / 1023,
                  (unsigned long)held[2], (double)(held[2] - held[0]) / 65535);
    assert_true(held[1] - held[0] <= 256 * 1023);
    assert_true(held[2] - held[0] <= 256 * 65535);
}

/* ------------------------------------------- the C API: caller's buffers */

/* The cube's vertices 5 doubles apart (x y z and two unrelated values). */
static void interleave(double *buf)
{
    int k;
    for (k = 0; k < 8; k++) {
        buf[5 * k] = cube_v[k].x;
        buf[5 * k + 1] = cube_v[k].y;
        buf[5 * k + 2] = cube_v[k].z;
        buf[5 * k + 3] = NAN; /* never read as a coordinate */
        buf[5 * k + 4] = 1e300;
    }
}

static void test_caller_buffers_equal_copies(void **state)
{
    static const int methods[] = {DURER_TRIANGLE_WATERTIGHT, DURER_TRIANGLE_MOLLER_TRUMBORE, DURER_TRIANGLE_PLANE_EDGES,
                                  DURER_TRIANGLE_PROJECT_2D};
    double buf[40];
    uint32_t idx[36];
    int accel, m;
    (void)state;
    interleave(buf);
    memcpy(idx, cube_i, sizeof idx);
    for (accel = 0; accel < DURER_ACCEL_COUNT; accel++)
        for (m = 0; m < 4; m++) {
            fixture fs, fc;
            durer_object_info o;
            uint32_t id;
            open_pair(&fs, &fc, accel, methods[m]);
            assert_int_equal(
                durer_scene_add_mesh_shared(fs.s, DURER_ROOT_GROUP, buf, 8, 5, idx, 12, DURER_DEFAULT_MATERIAL, &id),
                DURER_OK);
            assert_int_equal(durer_scene_share_mesh(fs.s, DURER_ROOT_GROUP, id, DURER_DEFAULT_MATERIAL, NULL),
                             DURER_OK);
            assert_int_equal(
                durer_scene_add_mesh(fc.s, DURER_ROOT_GROUP, cube_v, 8, cube_i, 12, DURER_DEFAULT_MATERIAL, NULL),
                DURER_OK);
            assert_int_equal(
                durer_scene_add_mesh(fc.s, DURER_ROOT_GROUP, cube_v, 8, cube_i, 12, DURER_DEFAULT_MATERIAL, NULL),
                DURER_OK);
            /* Hand count: the copies hold two sets of arrays, the shared
             * scene none; everything else is the same. */
            assert_int_equal(durer_scene_memory(fc.s) - durer_scene_memory(fs.s), 2 * (sizeof cube_v + sizeof cube_i));
            assert_int_equal(durer_scene_commit(fs.s), DURER_OK);
            assert_int_equal(durer_scene_commit(fc.s), DURER_OK);
            /* The copies' two structures against the one shared: one
             * more (none at all for a loop, auto's choice for 12). */
            if (durer_scene_object_accel(fc.s, 0) == DURER_ACCEL_NONE)
                assert_int_equal(durer_scene_memory(fc.s) - durer_scene_memory(fs.s),
                                 2 * (sizeof cube_v + sizeof cube_i));
            else assert_true(durer_scene_memory(fc.s) - durer_scene_memory(fs.s) > 2 * (sizeof cube_v + sizeof cube_i));
            assert_int_equal(durer_scene_object_accel(fs.s, 1), durer_scene_object_accel(fc.s, 1));
            same_hits(fs.s, fc.s, 600);
            assert_int_equal(durer_scene_get_object(fs.s, 1, &o), DURER_OK);
            assert_ptr_equal(o.u.mesh.vertex_data, buf);
            assert_ptr_equal(o.u.mesh.indices, idx);
            assert_null(o.u.mesh.vertices); /* not durer_vec3s at stride 5 */
            assert_int_equal(o.u.mesh.vertex_stride, 5);
            assert_int_equal(o.u.mesh.caller_buffers, 1);
            assert_int_equal(o.u.mesh.mesh, 0);
            fixture_close(&fs);
            fixture_close(&fc);
        }
}

static void test_caller_buffers_checked(void **state)
{
    double buf[40];
    uint32_t idx[36];
    fixture f;
    durer_hit h;
    durer_ray r;
    int k;
    (void)state;
    interleave(buf);
    memcpy(idx, cube_i, sizeof idx);
    fixture_open(&f);
    assert_int_equal(
        durer_scene_add_mesh_shared(f.s, DURER_ROOT_GROUP, buf, 8, 2, idx, 12, DURER_DEFAULT_MATERIAL, NULL),
        DURER_ERROR_INVALID_ARGUMENT);
    assert_string_equal(durer_scene_error(f.s), "mesh: vertex stride 2 is less than 3 doubles");
    assert_int_equal(
        durer_scene_add_mesh_shared(f.s, DURER_ROOT_GROUP, buf, 8, 3, idx, 12, DURER_DEFAULT_MATERIAL, NULL),
        DURER_ERROR_INVALID_ARGUMENT); /* at stride 3, vertex 1 is (NaN, 1e300, 1) */
    idx[7] = 8;
    assert_int_equal(
        durer_scene_add_mesh_shared(f.s, DURER_ROOT_GROUP, buf, 8, 5, idx, 12, DURER_DEFAULT_MATERIAL, NULL),
        DURER_ERROR_INVALID_ARGUMENT);
    assert_string_equal(durer_scene_error(f.s), "mesh: index 8 of triangle 2 is out of range (8 vertices)");
    idx[7] = cube_i[7];
    assert_int_equal(
        durer_scene_add_mesh_shared(f.s, DURER_ROOT_GROUP, buf, 8, 5, idx, 12, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    /* Changed before commit, out of range: the commit refuses it. */
    idx[30] = 4000000000u;
    assert_int_equal(durer_scene_commit(f.s), DURER_ERROR_INVALID_ARGUMENT);
    assert_string_equal(durer_scene_error(f.s), "mesh: index 4000000000 of triangle 10 is out of range (8 vertices)");
    fixture_close(&f);

    /* Vertices changed after commit: answers undefined, but no crash. */
    memcpy(idx, cube_i, sizeof idx);
    fixture_open(&f);
    assert_int_equal(
        durer_scene_add_mesh_shared(f.s, DURER_ROOT_GROUP, buf, 8, 5, idx, 12, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(f.s), DURER_OK);
    for (k = 0; k < 40; k++) buf[k] = k % 3 ? NAN : 1e308;
    r.origin = tv3(-5, 0.2, 0.3);
    r.direction = tv3(1, 0, 0);
    r.tmin = 0;
    r.tmax = INFINITY;
    assert_true(durer_cast(f.s, &r, &h) >= 0);
    fixture_close(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_load_per_obj_file),
        cmocka_unit_test(test_failed_obj_reported_at_first_statement),
        cmocka_unit_test(test_shared_objects_equal_copies),
        cmocka_unit_test(test_share_mesh_errors),
        cmocka_unit_test(test_memory_per_shared_object),
        cmocka_unit_test(test_caller_buffers_equal_copies),
        cmocka_unit_test(test_caller_buffers_checked),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
