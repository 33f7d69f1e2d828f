/* test_features.c -- the features a build may leave out (lib/features.mk).
 * Built with every feature, each probe below must succeed; built without
 * one (make check builds DURER_FEATURES="cast mesh bvh": tools/check-features),
 * its probe must answer DURER_ERROR_UNSUPPORTED, and what remains must
 * answer as the whole library does: the mesh and BVH scenes of the cross
 * corpus give tests/cross/reference.txt's answers to the bit.  It also
 * measures the stack a cast needs (docs/embedding.md). */
#define _GNU_SOURCE /* pthread_attr_setstack */
#include "internals.h"
#include "testutil.h"

#include "threads.h"

#include <pthread.h>

static const durer_vec3 tetra[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
static const uint32_t tetra_faces[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};

static durer_scene *committed_tetra(void)
{
    durer_scene *s = durer_scene_create();
    assert_non_null(s);
    assert_int_equal(durer_scene_add_mesh(s, DURER_ROOT_GROUP, tetra, 4, tetra_faces, 4, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

/* Each probe calls one feature's entry point on a fresh scene. */
static int probe_sphere(durer_scene *s)
{
    return durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL);
}
static int probe_plane(durer_scene *s)
{
    return durer_scene_add_plane(s, DURER_ROOT_GROUP, tv3(0, 1, 0), 0, DURER_DEFAULT_MATERIAL, NULL);
}
static int probe_box(durer_scene *s)
{
    return durer_scene_add_box(s, DURER_ROOT_GROUP, tv3(0, 0, 0), tv3(1, 1, 1), DURER_DEFAULT_MATERIAL, NULL);
}
static int probe_polygon(durer_scene *s)
{
    return durer_scene_add_polygon(s, DURER_ROOT_GROUP, tetra, 3, DURER_DEFAULT_MATERIAL, NULL);
}
static int probe_csg(durer_scene *s)
{
    uint32_t children;
    assert_int_equal(durer_scene_add_group(s, &children), DURER_OK);
    if (DURER_FEATURE_SPHERE) { /* two solids, so that the whole build accepts it */
        assert_int_equal(durer_scene_add_sphere(s, children, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
        assert_int_equal(durer_scene_add_sphere(s, children, tv3(1, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    }
    return durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, children, NULL);
}
static int probe_grid(durer_scene *s) { return durer_scene_set_option(s, DURER_OPTION_ACCEL, DURER_ACCEL_GRID); }
static int probe_float(durer_scene *s)
{
    return durer_scene_set_option(s, DURER_OPTION_PRECISION, DURER_PRECISION_FLOAT);
}
static int probe_triangle_method(durer_scene *s)
{
    return durer_scene_set_option(s, DURER_OPTION_TRIANGLE_METHOD, DURER_TRIANGLE_MOLLER_TRUMBORE);
}
static int probe_sphere_method(durer_scene *s)
{
    return durer_scene_set_option(s, DURER_OPTION_SPHERE_METHOD, DURER_SPHERE_TEXTBOOK);
}
static int probe_box_method(durer_scene *s)
{
    return durer_scene_set_option(s, DURER_OPTION_BOX_METHOD, DURER_BOX_LECTURE);
}
static int probe_transform_method(durer_scene *s)
{
    return durer_scene_set_option(s, DURER_OPTION_TRANSFORM_METHOD, DURER_TRANSFORM_NORMALIZED);
}
/* A scene of a mesh only, so that a build without some primitive loads it. */
static int probe_scene_file(durer_scene *s) { return durer_scene_load(s, COURSE_DIR "/scene3_03_bunny_mesh_200.txt"); }
static int probe_scene_text(durer_scene *s)
{
    static const char text[] = "Group { numObjects 0 }\n";
    return durer_scene_load_memory(s, text, sizeof text - 1, "probe", NULL);
}
static int probe_obj_file(durer_scene *s)
{
    return durer_scene_load_obj(s, DURER_ROOT_GROUP, COURSE_DIR "/bunny_200.obj", DURER_DEFAULT_MATERIAL, NULL);
}
static int probe_obj_text(durer_scene *s)
{
    static const char text[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    return durer_scene_load_obj_memory(s, DURER_ROOT_GROUP, text, sizeof text - 1, "probe", DURER_DEFAULT_MATERIAL,
                                       NULL);
}
static const durer_camera probe_camera = {DURER_CAMERA_PERSPECTIVE, {0.2, 0.2, 5}, {0, 0, -1}, {0, 1, 0}, 30, 0, 0};
static int probe_set_camera(durer_scene *s) { return durer_scene_set_camera(s, &probe_camera); }
static int probe_directional_light(durer_scene *s)
{
    return durer_scene_add_directional_light(s, tv3(0, -1, 0), tcol(1, 1, 1), NULL);
}
static int probe_point_light(durer_scene *s)
{
    return durer_scene_add_point_light(s, tv3(0, 5, 0), tcol(1, 1, 1), 1, 0, 0, NULL);
}
static int probe_checker(durer_scene *s)
{
    static const durer_material red = {{1, 0, 0}, {0, 0, 0}, 0, 0}, white = {{1, 1, 1}, {0, 0, 0}, 0, 0};
    uint32_t a, b;
    assert_int_equal(durer_scene_add_material(s, &red, &a), DURER_OK);
    assert_int_equal(durer_scene_add_material(s, &white, &b), DURER_OK);
    return durer_scene_add_checker(s, NULL, a, b, NULL);
}
static int probe_background(durer_scene *s) { return durer_scene_set_background(s, tcol(0, 0, 1)); }
static int probe_ambient(durer_scene *s) { return durer_scene_set_ambient(s, tcol(0.1, 0.1, 0.1)); }
static int probe_camera_ray(durer_scene *s)
{
    durer_ray r;
    (void)s;
    return durer_camera_ray(&probe_camera, 4, 4, 2, 2, &r);
}
/* The calls on a committed scene get their own (a tetrahedron), not s. */
static int probe_render(durer_scene *s)
{
    float color[3 * 4 * 4];
    durer_framebuffer fb = {4, 4, NULL, NULL, NULL, NULL, NULL};
    durer_scene *t = committed_tetra();
    int rc;
    (void)s;
    fb.color = color;
    rc = durer_render(t, &probe_camera, NULL, &fb);
    durer_scene_free(t);
    return rc;
}
static int probe_shade(durer_scene *s)
{
    durer_scene *t = committed_tetra();
    durer_ray r = tray(tv3(0.2, 0.2, 5), tv3(0, 0, -1));
    durer_hit h;
    durer_color c;
    int rc;
    (void)s;
    assert_int_equal(durer_cast(t, &r, &h), DURER_HIT);
    rc = durer_shade(t, &r, &h, 0, &c);
    durer_scene_free(t);
    return rc;
}
static int probe_stream(durer_scene *s)
{
    durer_scene *t = committed_tetra();
    durer_ray r = tray(tv3(0.2, 0.2, 5), tv3(0, 0, -1));
    durer_hit h;
    int result, rc;
    (void)s;
    rc = durer_cast_stream(t, &r, 1, &h, &result, NULL);
    durer_scene_free(t);
    return rc;
}
static int probe_world_stats(durer_scene *s)
{
    durer_scene *t = committed_tetra();
    durer_world_stats w;
    int rc;
    (void)s;
    rc = durer_scene_world_stats(t, &w);
    durer_scene_free(t);
    return rc;
}

/* The hit of a ray on the tetrahedron: the spawn calls take hits only. */
static durer_hit tetra_hit(durer_vec3 origin, durer_vec3 direction)
{
    durer_scene *t = committed_tetra();
    durer_ray r = tray(origin, direction);
    durer_hit h;
    assert_int_equal(durer_cast(t, &r, &h), DURER_HIT);
    durer_scene_free(t);
    return h;
}
/* Off the slanted face, straight back up; back to where the ray began; and
 * from the slanted face to the bottom one (z = 0), met from below. */
static int probe_spawn(durer_scene *s)
{
    durer_hit top = tetra_hit(tv3(0.25, 0.25, 4.5), tv3(0, 0, -1));
    durer_ray off;
    (void)s;
    return durer_spawn_ray(&top, tv3(0, 0, 1), &off);
}
static int probe_spawn_to(durer_scene *s)
{
    durer_hit top = tetra_hit(tv3(0.25, 0.25, 4.5), tv3(0, 0, -1));
    durer_ray off;
    (void)s;
    return durer_spawn_ray_to(&top, tv3(0.25, 0.25, 4.5), &off);
}
static int probe_spawn_between(durer_scene *s)
{
    durer_hit top = tetra_hit(tv3(0.25, 0.25, 4.5), tv3(0, 0, -1)),
              bottom = tetra_hit(tv3(0.25, 0.25, -3), tv3(0, 0, 1));
    durer_ray off;
    (void)s;
    return durer_spawn_ray_between(&top, &bottom, &off);
}

static const struct {
    const char *name;
    int built;
    int (*probe)(durer_scene *s);
    int with_message; /* a building call: it leaves a message in the scene */
} probes[] = {
    {"sphere", DURER_FEATURE_SPHERE, probe_sphere, 1},
    {"plane", DURER_FEATURE_PLANE, probe_plane, 1},
    {"box", DURER_FEATURE_BOX, probe_box, 1},
    {"polygon", DURER_FEATURE_POLYGON, probe_polygon, 1},
    {"csg", DURER_FEATURE_CSG, probe_csg, 1},
    {"grid", DURER_FEATURE_GRID, probe_grid, 1},
    {"float", DURER_FEATURE_FLOAT, probe_float, 1},
    {"triangle method", DURER_FEATURE_METHODS, probe_triangle_method, 1},
    {"sphere method", DURER_FEATURE_METHODS, probe_sphere_method, 1},
    {"box method", DURER_FEATURE_METHODS, probe_box_method, 1},
    {"transform method", DURER_FEATURE_METHODS, probe_transform_method, 1},
    {"scene file", DURER_FEATURE_PARSER, probe_scene_file, 1},
    {"scene text", DURER_FEATURE_PARSER, probe_scene_text, 1},
    {"OBJ file", DURER_FEATURE_PARSER, probe_obj_file, 1},
    {"OBJ text", DURER_FEATURE_PARSER, probe_obj_text, 1},
    {"set camera", DURER_FEATURE_RENDER, probe_set_camera, 1},
    {"directional light", DURER_FEATURE_RENDER, probe_directional_light, 1},
    {"point light", DURER_FEATURE_RENDER, probe_point_light, 1},
    {"checker material", DURER_FEATURE_RENDER, probe_checker, 1},
    {"background", DURER_FEATURE_RENDER, probe_background, 1},
    {"ambient light", DURER_FEATURE_RENDER, probe_ambient, 1},
    {"camera ray", DURER_FEATURE_RENDER, probe_camera_ray, 0},
    {"render", DURER_FEATURE_RENDER, probe_render, 0},
    {"shade", DURER_FEATURE_RENDER, probe_shade, 0},
    {"stream", DURER_FEATURE_RENDER, probe_stream, 0},
    {"world-space stats", DURER_FEATURE_METHODS, probe_world_stats, 0},
    {"spawn a ray", DURER_FEATURE_SPAWN, probe_spawn, 0},
    {"spawn a ray to a point", DURER_FEATURE_SPAWN, probe_spawn_to, 0},
    {"spawn a ray between hits", DURER_FEATURE_SPAWN, probe_spawn_between, 0},
};

static void test_each_feature_answers_or_says_unsupported(void **state)
{
    size_t i;
    int left_out = 0;
    (void)state;
    for (i = 0; i < sizeof probes / sizeof probes[0]; i++) {
        durer_scene *s = durer_scene_create();
        int rc;
        assert_non_null(s);
        rc = probes[i].probe(s);
        if (rc != (probes[i].built ? DURER_OK : DURER_ERROR_UNSUPPORTED))
            fail_msg("%s: %s, expected %s (%s)", probes[i].name, durer_status_string(rc),
                     probes[i].built ? "ok" : "unsupported", durer_scene_error(s));
        if (!probes[i].built && probes[i].with_message && !strstr(durer_scene_error(s), "left out of this build"))
            fail_msg("%s: the message \"%s\" does not say it is left out", probes[i].name, durer_scene_error(s));
        left_out += !probes[i].built;
        durer_scene_free(s);
    }
    print_message("%d of %lu probes left out of this build\n", left_out,
                  (unsigned long)(sizeof probes / sizeof probes[0]));
    assert_string_equal(durer_status_string(DURER_ERROR_UNSUPPORTED), "unsupported");
}

/* Threads are how, not what: left out, no call is refused; every thread
 * count means the calling thread (one online core), and the build and the
 * cast answer as with threads: the tetrahedron's face x + y + z = 1 at
 * t = 4 from (0.25, 0.25, 4.5) along -z. */
static void test_threads_left_out_refuse_nothing(void **state)
{
    durer_scene *s = durer_scene_create();
    durer_ray r = tray(tv3(0.25, 0.25, 4.5), tv3(0, 0, -1));
    durer_hit h;
    (void)state;
    assert_non_null(s);
    assert_int_equal(durer_scene_set_build_threads(s, 4), DURER_OK);
    assert_int_equal(durer_scene_add_mesh(s, DURER_ROOT_GROUP, tetra, 4, tetra_faces, 4, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_true(h.t == 4 && h.primitive_index == 3);
    if (!DURER_FEATURE_THREADS) assert_int_equal(dr_online_cores(), 1);
    durer_scene_free(s);
}

/* -------------------------------------------- the corpus's mesh scenes */

/* What two mesh scenes of the corpus hold, built through the API
 * (the parser may be left out): each OBJ read here, v and f lines of
 * triangles only, as these files are. */
static size_t read_obj(const char *path, durer_vec3 **v, uint32_t **idx, size_t *nt)
{
    FILE *f = fopen(path, "r");
    char line[256];
    size_t nv = 0, capv = 0, capt = 0;
    assert_non_null(f);
    *v = NULL, *idx = NULL, *nt = 0;
    while (fgets(line, sizeof line, f)) {
        double x, y, z;
        unsigned a, b, c;
        if (sscanf(line, "v %lf %lf %lf", &x, &y, &z) == 3) {
            if (nv == capv) *v = realloc(*v, (capv = capv * 2 + 64) * sizeof **v);
            (*v)[nv++] = tv3(x, y, z);
        } else if (sscanf(line, "f %u %u %u", &a, &b, &c) == 3) {
            if (*nt == capt) *idx = realloc(*idx, (capt = capt * 2 + 64) * 3 * sizeof **idx);
            (*idx)[3 * *nt] = a - 1, (*idx)[3 * *nt + 1] = b - 1, (*idx)[3 * *nt + 2] = c - 1;
            ++*nt;
        }
    }
    fclose(f);
    return nv;
}

/* The scene file's objects in its order: its one mesh (object 0) and, for
 * the octahedron, the same mesh again through a sheared instance (object 1,
 * instance 0), as tests/cross/scenes/octahedron.txt has them. */
static durer_scene *mesh_scene(const char *obj, int sheared_copy)
{
    static const double shear[16] = {1, 0.75, 0, 4, 0, 1, 0.3, 1, 0.2, 0, 1, -2, 0, 0, 0, 1};
    durer_scene *s = durer_scene_create();
    durer_vec3 *v;
    uint32_t *idx, mesh, group;
    size_t nt, nv = read_obj(obj, &v, &idx, &nt);
    assert_non_null(s);
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_ACCEL, DURER_ACCEL_BVH), DURER_OK);
    assert_int_equal(durer_scene_add_mesh(s, DURER_ROOT_GROUP, v, nv, idx, nt, DURER_DEFAULT_MATERIAL, &mesh),
                     DURER_OK);
    if (sheared_copy) {
        assert_int_equal(durer_scene_add_group(s, &group), DURER_OK);
        assert_int_equal(durer_scene_share_mesh(s, group, mesh, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
        assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, group, shear, NULL), DURER_OK);
    }
    free(v);
    free(idx);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

/* Read the rays of `scene` from rays.txt and the double-precision answers
 * from reference.txt, cast each, and compare the printed answers. */
static void cast_corpus_scene(const char *scene, const char *obj, int sheared_copy)
{
    char line[1024], want[1024], header[1100], got[1024];
    FILE *rays = fopen(DURER_SOURCE_DIR "/tests/cross/rays.txt", "r");
    FILE *ref = fopen(DURER_SOURCE_DIR "/tests/cross/reference.txt", "r");
    durer_scene *s = mesh_scene(obj, sheared_copy);
    int in_scene = 0, compared = 0;
    assert_non_null(rays);
    assert_non_null(ref);
    snprintf(header, sizeof header, "scene %s precision double\n", scene);
    while (fgets(line, sizeof line, ref) && strcmp(line, header) != 0) continue;
    snprintf(header, sizeof header, "scene %s\n", scene);
    while (fgets(line, sizeof line, rays)) {
        durer_ray r;
        durer_hit h;
        int rc;
        if (strncmp(line, "scene ", 6) == 0) {
            if (in_scene) break;
            in_scene = strcmp(line, header) == 0;
            continue;
        }
        if (!in_scene || line[0] == '#') continue;
        r = tray(tv3(0, 0, 0), tv3(0, 0, 0));
        assert_int_equal(sscanf(line, "%lf %lf %lf %lf %lf %lf", &r.origin.x, &r.origin.y, &r.origin.z, &r.direction.x,
                                &r.direction.y, &r.direction.z),
                         6);
        rc = durer_cast(s, &r, &h);
        if (rc == DURER_HIT)
            snprintf(got, sizeof got, "%.17g %lu %lu %lu %.17g %.17g %.17g\n", h.t, (unsigned long)h.object_id,
                     (unsigned long)h.primitive_index, (unsigned long)h.instance_id, h.normal.x, h.normal.y,
                     h.normal.z);
        else snprintf(got, sizeof got, rc == DURER_MISS ? "miss\n" : "error %d\n", rc);
        assert_non_null(fgets(want, sizeof want, ref));
        if (strcmp(got, want) != 0)
            fail_msg("%s ray %d: %s   but the reference says %s", scene, compared + 1, got, want);
        compared++;
    }
    assert_true(compared >= 20);
    fclose(rays);
    fclose(ref);
    durer_scene_free(s);
}

static void test_mesh_scenes_match_the_reference(void **state)
{
    (void)state;
    cast_corpus_scene("scenes/mit6837/scene3_03_bunny_mesh_200.txt", COURSE_DIR "/bunny_200.obj", 0);
    cast_corpus_scene("tests/cross/scenes/octahedron.txt", DURER_SOURCE_DIR "/scenes/octahedron.obj", 1);
}

/* ------------------------------------------------- the stack of a cast */

/* The casts run in a thread on a stack painted with a pattern beforehand;
 * the deepest byte no longer holding it, from where the thread's function
 * began, is what the casts took (plus the few bytes of the function). */
#define STACK_BYTES (4u << 20)
#define PAINT 0xA5

typedef struct stack_probe {
    durer_scene *scene;
    durer_ray ray;
    unsigned char *stack;
    uintptr_t entry;
    int rc;
} stack_probe;

static void *cast_on_painted_stack(void *arg)
{
    stack_probe *p = (stack_probe *)arg;
    volatile char here = 0;
    durer_hit h;
    p->entry = (uintptr_t)&here;
    p->rc = durer_cast(p->scene, &p->ray, &h);
    return NULL;
}

static size_t cast_stack_bytes(durer_scene *s, durer_ray ray)
{
    stack_probe p;
    pthread_attr_t attr;
    pthread_t t;
    size_t low = 0;
    p.scene = s;
    p.ray = ray;
    p.stack = (unsigned char *)malloc(STACK_BYTES);
    assert_non_null(p.stack);
    memset(p.stack, PAINT, STACK_BYTES);
    assert_int_equal(pthread_attr_init(&attr), 0);
    assert_int_equal(pthread_attr_setstack(&attr, p.stack, STACK_BYTES), 0);
    assert_int_equal(pthread_create(&t, &attr, cast_on_painted_stack, &p), 0);
    assert_int_equal(pthread_join(t, NULL), 0);
    pthread_attr_destroy(&attr);
    assert_int_equal(p.rc, DURER_HIT);
    while (low < STACK_BYTES && p.stack[low] == PAINT) low++;
    assert_true(low > 0); /* the casts did not reach the end of the stack */
    free(p.stack);
    return (size_t)(p.entry - (uintptr_t)(p.stack + low));
}

/* A chain of `levels` instances below the root, each group holding the
 * next instance and 8 far triangles (so that each level walks a BVH of its
 * own: auto builds one above 8 members; or none with DURER_ACCEL_NONE), and
 * the tetrahedron at the end. */
static durer_scene *instance_chain(int levels, int accel)
{
    durer_scene *s = durer_scene_create();
    uint32_t parent = DURER_ROOT_GROUP, child;
    double identity[16];
    int k, j;
    tidentity(identity);
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_ACCEL, accel), DURER_OK);
    for (k = 0; k < levels; k++) {
        assert_int_equal(durer_scene_add_group(s, &child), DURER_OK);
        assert_int_equal(durer_scene_add_instance(s, parent, child, identity, NULL), DURER_OK);
        for (j = 0; j < 8; j++)
            assert_int_equal(durer_scene_add_triangle(s, parent, tv3(10 + j, 0, 0), tv3(11 + j, 0, 0),
                                                      tv3(10 + j, 1, 0), DURER_DEFAULT_MATERIAL, NULL),
                             DURER_OK);
        parent = child;
    }
    assert_int_equal(durer_scene_add_mesh(s, parent, tetra, 4, tetra_faces, 4, DURER_DEFAULT_MATERIAL, NULL), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

/* CSG unions nested `levels` deep, each of a sphere and the next union. */
static durer_scene *csg_chain(int levels)
{
    durer_scene *s = durer_scene_create();
    uint32_t groups[DURER_MAX_NESTING + 1];
    int k;
    assert_true(levels <= DURER_MAX_NESTING);
    for (k = 0; k < levels; k++) assert_int_equal(durer_scene_add_group(s, &groups[k]), DURER_OK);
    for (k = levels - 1; k >= 0; k--) {
        assert_int_equal(durer_scene_add_sphere(s, groups[k], tv3(0.001 * k, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL),
                         DURER_OK);
        if (k == levels - 1)
            assert_int_equal(durer_scene_add_sphere(s, groups[k], tv3(0, 0.5, 0), 1, DURER_DEFAULT_MATERIAL, NULL),
                             DURER_OK);
        else assert_int_equal(durer_scene_add_csg(s, groups[k], DURER_CSG_UNION, groups[k + 1], NULL), DURER_OK);
    }
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, groups[0], NULL), DURER_OK);
    if (durer_scene_commit(s) != DURER_OK) fail_msg("%s", durer_scene_error(s));
    return s;
}

static void test_cast_stack_depth(void **state)
{
    durer_ray down = tray(tv3(0.25, 0.25, 4.5), tv3(0, 0, -1));
    durer_scene *s = mesh_scene(COURSE_DIR "/bunny_200.obj", 0);
    size_t mesh, one, deepest, looped;
    (void)state;
    mesh = cast_stack_bytes(s, tray(tv3(-0.05, 0.1, 2), tv3(0, 0, -1)));
    durer_scene_free(s);
    s = instance_chain(1, DURER_ACCEL_AUTO);
    one = cast_stack_bytes(s, down);
    durer_scene_free(s);
    s = instance_chain(DURER_MAX_NESTING, DURER_ACCEL_AUTO);
    deepest = cast_stack_bytes(s, down);
    durer_scene_free(s);
    s = instance_chain(DURER_MAX_NESTING, DURER_ACCEL_NONE);
    looped = cast_stack_bytes(s, down);
    durer_scene_free(s);
    print_message("stack of a cast: %lu bytes into a BVH mesh; %lu through 1 instance, %lu through %d "
                  "(%lu with no structures)\n",
                  (unsigned long)mesh, (unsigned long)one, (unsigned long)deepest, DURER_MAX_NESTING,
                  (unsigned long)looped);
    assert_true(deepest > one && one > 0 && mesh > 0 && looped < deepest);
    if (DURER_FEATURE_CSG && DURER_FEATURE_SPHERE) {
        size_t csg1, csg;
        s = csg_chain(1);
        csg1 = cast_stack_bytes(s, down);
        durer_scene_free(s);
        s = csg_chain(DURER_MAX_NESTING);
        csg = cast_stack_bytes(s, down);
        durer_scene_free(s);
        print_message("stack of a cast: %lu bytes into 1 CSG union, %lu into %d nested\n", (unsigned long)csg1,
                      (unsigned long)csg, DURER_MAX_NESTING);
        assert_true(csg > csg1);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_feature_answers_or_says_unsupported),
        cmocka_unit_test(test_threads_left_out_refuse_nothing),
        cmocka_unit_test(test_mesh_scenes_match_the_reference),
        cmocka_unit_test(test_cast_stack_depth),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
