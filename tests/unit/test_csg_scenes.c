/* test_csg_scenes.c -- the CSG keyword of scene files: what it builds, its
 * exact error messages, and the CSG scenes of scenes/ checked by casting
 * rays with hand-computed answers and by rendering them. */
#include "parse_helpers.h"
#include "csg_helpers.h"

/* expect_hit, and the leaf's material. */
static void expect_leaf(durer_scene *s, durer_vec3 o, durer_vec3 d, double t, durer_vec3 n, uint32_t object,
                        uint32_t leaf, uint32_t material)
{
    assert_int_equal(expect_hit(s, o, d, t, n, object, leaf).material_id, material);
}

static durer_scene *load_scene(fixture *f, const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", SCENES_DIR, name);
    fixture_open(f);
    if (durer_scene_load(f->s, path) != DURER_OK || durer_scene_commit(f->s) != DURER_OK) {
        print_error("%s: %s\n", name, durer_scene_error(f->s));
        fail();
    }
    return f->s;
}

/* ------------------------------------------------------------- the keyword */

static const char MATERIALS[] = "Materials { numMaterials 2 Material { diffuseColor 1 0 0 } "
                                "Material { diffuseColor 0 1 0 } }\n";

static void test_structure(void **state)
{
    char text[1024];
    fixture f;
    durer_object_info info;
    durer_member m;
    uint32_t kids;
    (void)state;
    snprintf(text, sizeof text,
             "%sGroup { numObjects 1\n"
             "MaterialIndex 1\n"
             "CSG { operation intersection\n"
             "  Sphere { center 0 0 0 radius 1 }\n"
             "  MaterialIndex 0\n"
             "  Group { numObjects 2 Sphere { center 1 0 0 radius 1 } Box { min 0 0 0 max 1 1 1 } }\n"
             "} }\n",
             MATERIALS);
    load_ok(&f, text, NULL);
    /* The CSG statement first, then its objects in order. */
    assert_int_equal(durer_scene_object_count(f.s), 4);
    assert_int_equal(durer_scene_get_object(f.s, 0, &info), DURER_OK);
    assert_int_equal(info.type, DURER_OBJECT_CSG);
    assert_int_equal(info.u.csg.op, DURER_CSG_INTERSECTION);
    assert_int_equal(info.group, DURER_ROOT_GROUP);
    kids = info.u.csg.children;
    /* Two children: the sphere, and the Group as one child (an instance). */
    assert_int_equal(durer_scene_group_size(f.s, kids), 2);
    assert_int_equal(durer_scene_get_member(f.s, kids, 0, &m), DURER_OK);
    assert_int_equal(m.kind, DURER_MEMBER_OBJECT);
    assert_int_equal(m.id, 1);
    assert_int_equal(durer_scene_get_member(f.s, kids, 1, &m), DURER_OK);
    assert_int_equal(m.kind, DURER_MEMBER_INSTANCE);
    assert_int_equal(durer_scene_get_object(f.s, 1, &info), DURER_OK);
    assert_int_equal(info.material, 1);
    assert_int_equal(durer_scene_get_object(f.s, 3, &info), DURER_OK);
    assert_int_equal(info.material, 0);
    assert_int_equal(durer_scene_commit(f.s), DURER_OK);
    /* Unit sphere n (sphere at x = 1 u box [0,1]^3), along the box's edge
     * y = z = 0 (the box is closed): from -x the result starts at x = 0,
     * where the sphere and the box both begin (the earlier, the sphere);
     * from +x at x = 1, the unit sphere's face. */
    expect_leaf(f.s, tv3(-5, 0, 0), tv3(1, 0, 0), 5, tv3(-1, 0, 0), 0, 2, 0);
    expect_leaf(f.s, tv3(5, 0, 0), tv3(-1, 0, 0), 4, tv3(1, 0, 0), 0, 1, 1);
    fixture_close(&f);
}

static void test_errors(void **state)
{
    (void)state;
    expect_scene_error("Group { numObjects 1 CSG { operation xor } }", DURER_ERROR_PARSE,
                       "t.txt:1:38: expected 'union', 'intersection' or 'difference' after 'operation', found 'xor'");
    expect_scene_error("Group { numObjects 1 CSG { Sphere { center 0 0 0 radius 1 } } }", DURER_ERROR_PARSE,
                       "t.txt:1:28: expected 'operation' after '{', found 'Sphere'");
    expect_scene_error("Group { numObjects 1\n"
                       "CSG { operation union\n"
                       "Sphere { center 0 0 0 radius 1 }\n"
                       "Triangle { vertex0 0 0 0 vertex1 1 0 0 vertex2 0 1 0 }\n"
                       "} }",
                       DURER_ERROR_INVALID_ARGUMENT, "t.txt:4:1: CSG: object 2 is a triangle, which is not a solid");
    /* Inside a Transform: located at the Transform, the child of the CSG. */
    expect_scene_error(
        "Group { numObjects 1\n"
        "CSG { operation difference\n"
        "Sphere { center 0 0 0 radius 1 }\n"
        "  Transform { Translate 1 0 0 Polygon { numVertices 3 vertex 0 0 0 vertex 1 0 0 vertex 0 1 0 } }\n"
        "} }",
        DURER_ERROR_INVALID_ARGUMENT, "t.txt:4:3: CSG: object 2 is a polygon, which is not a solid");
    expect_scene_error("Group { numObjects 1\nCSG { operation union Sphere { center 0 0 0 radius 1 } } }",
                       DURER_ERROR_PARSE, "t.txt:2:56: expected two or more objects in CSG (opened at 2:5), found 1");
    expect_scene_error("Group { numObjects 1\nCSG { operation union Sphere { center 0 0 0 radius 1 }",
                       DURER_ERROR_PARSE, "t.txt:2:55: expected '}' to close CSG (opened at 2:5), found end of file");
    expect_scene_error("Group { numObjects 1 CSG { operation union Cone { } } }", DURER_ERROR_PARSE,
                       "t.txt:1:44: unknown keyword 'Cone' in CSG: expected an object (Group, Transform, Sphere, "
                       "Plane, Triangle, TriangleMesh, Box, Polygon, CSG), 'MaterialIndex' or '}'");
}

/* An octahedron |x| + |y| + |z| <= 1 read from OBJ, its tip bitten off by
 * a sphere of radius 0.5 at (0, 0, 1). */
static void test_closed_obj(void **state)
{
    fixture f;
    const char *text = "Group { numObjects 1 CSG { operation difference\n"
                       "TriangleMesh { obj_file octahedron.obj }\n"
                       "Sphere { center 0 0 1 radius 0.5 } } }";
    double z = 1 - sqrt(0.25 - 0.0125);
    (void)state;
    load_ok(&f, text, SCENES_DIR);
    assert_int_equal(durer_scene_commit(f.s), DURER_OK);
    /* At (0.1, 0.05) the test_bite's floor z = 1 - sqrt(0.25 - 0.0125) lies
     * below the face z = 0.85: the sphere, facing its centre. */
    expect_leaf(f.s, tv3(0.1, 0.05, 5), tv3(0, 0, -1), 5 - z, tv3(-0.2, -0.1, 2 * (1 - z)), 0, 2,
                DURER_DEFAULT_MATERIAL);
    /* At (0.6, 0.1) the sphere is not reached: the face z = 0.3. */
    expect_leaf(f.s, tv3(0.6, 0.1, 5), tv3(0, 0, -1), 4.7, tv3(1 / sqrt(3), 1 / sqrt(3), 1 / sqrt(3)), 0, 1,
                DURER_DEFAULT_MATERIAL);
    fixture_close(&f);
}

/* --------------------------------------------------------------- scenes */

static void test_lens(void **state)
{
    fixture f;
    durer_scene *s = load_scene(&f, "csg_lens.txt");
    (void)state;
    /* Along the axis the test_lens is [-0.5, 0.5]; its +x face is the left sphere's. */
    expect_leaf(s, tv3(5, 0, 0), tv3(-1, 0, 0), 4.5, tv3(1, 0, 0), 0, 1, 0);
    expect_leaf(s, tv3(-5, 0, 0), tv3(1, 0, 0), 4.5, tv3(-1, 0, 0), 0, 2, 1);
    expect_miss(s, tv3(0, 0.9, 5), tv3(0, 0, -1)); /* outside the edge circle, radius sqrt(0.75) */
    fixture_close(&f);
}

static void test_bite(void **state)
{
    fixture f;
    durer_scene *s = load_scene(&f, "csg_bite.txt");
    double r3 = sqrt(3);
    (void)state;
    /* Down the diagonal toward the bitten corner: the test_bite's surface 1.2
     * before the centre (1,1,1), facing out of the box along the diagonal. */
    expect_leaf(s, tv3(5, 5, 5), tv3(-1, -1, -1), 4 + 1.2 / r3, tv3(1 / r3, 1 / r3, 1 / r3), 0, 2, 1);
    /* Far from the test_bite: the box top. */
    expect_leaf(s, tv3(-0.5, 5, -0.5), tv3(0, -1, 0), 4, tv3(0, 1, 0), 0, 1, 0);
    fixture_close(&f);
}

static void test_three_spheres(void **state)
{
    fixture f;
    durer_scene *s = load_scene(&f, "csg_union.txt");
    (void)state;
    /* From the middle sphere's centre, through the inner surfaces. */
    expect_leaf(s, tv3(0, 0, 0), tv3(1, 0, 0), 1.9, tv3(1, 0, 0), 0, 3, 2);
    expect_leaf(s, tv3(0, 0, 0), tv3(-1, 0, 0), 1.9, tv3(-1, 0, 0), 0, 1, 0);
    fixture_close(&f);
}

/* The outer Transform is YRotate 20 after Scale 1 0.8 1: vertical lines
 * stay vertical, object y = world y / 0.8. */
static void test_nested(void **state)
{
    fixture f;
    durer_scene *s = load_scene(&f, "csg_nested.txt");
    double a = 20 * acos(-1) / 180, x = 0.7;
    durer_vec3 at = tv3(x * cos(a), 5, -x * sin(a)), axis_z = tv3(sin(a), 0, cos(a));
    (void)state;
    /* Object (0.7, y, 0): outside the y and z tunnels, and the x tunnel only
     * reaches y = 0.5 sqrt(1 - 0.35^2) < 1: the box top, object y = 1. */
    expect_leaf(s, at, tv3(0, -1, 0), 5 - 0.8, tv3(0, 1, 0), 0, 2, 0);
    /* Straight down the y tunnel, and along the z tunnel's axis. */
    expect_miss(s, tv3(0, 5, 0), tv3(0, -1, 0));
    expect_miss(s, tv3(-5 * axis_z.x, 0, -5 * axis_z.z), axis_z);
    fixture_close(&f);
}

static void test_plane_cut(void **state)
{
    fixture f;
    durer_scene *s = load_scene(&f, "csg_plane_cut.txt");
    double r2 = sqrt(2), r3 = sqrt(3), y = 1.5 - r3 / 2;
    (void)state;
    /* Sphere (-1.5, 0, 0) n {(x + y + z)/sqrt 3 < -0.5}: from the centre
     * along the plane's normal, the flat face at distance 1.5/sqrt3 - 0.5. */
    expect_leaf(s, tv3(-1.5, 0, 0), tv3(1 / r3, 1 / r3, 1 / r3), r3 / 2 - 0.5, tv3(1 / r3, 1 / r3, 1 / r3), 0, 2, 1);
    /* Down x = -1.5, z = 0: the cap is gone above y = 1.5 - sqrt3/2. */
    expect_leaf(s, tv3(-1.5, 5, 0), tv3(0, -1, 0), 5 - y, tv3(1 / r3, 1 / r3, 1 / r3), 0, 2, 1);
    /* Box minus {x + y > 2.5}: down x = 2, the cut at y = 0.5, facing
     * (1, 1, 0)/sqrt2 (the half-space's normal, flipped); down x = 1, the top. */
    expect_leaf(s, tv3(2, 5, 0), tv3(0, -1, 0), 4.5, tv3(1 / r2, 1 / r2, 0), 3, 5, 1);
    expect_leaf(s, tv3(1, 5, 0), tv3(0, -1, 0), 4, tv3(0, 1, 0), 3, 4, 2);
    fixture_close(&f);
}

/* Every CSG scene renders through its own camera; every object in them
 * is a CSG node, so every pixel that hits reports one, and many hit. */
static void test_render_all(void **state)
{
    static const char *const names[] = {"csg_lens.txt", "csg_bite.txt", "csg_union.txt", "csg_nested.txt",
                                        "csg_plane_cut.txt"};
    size_t k;
    (void)state;
    for (k = 0; k < sizeof names / sizeof names[0]; k++) {
        fixture f;
        durer_scene *s = load_scene(&f, names[k]);
        durer_camera cam;
        float color[3 * 16 * 16];
        uint32_t ids[16 * 16];
        int i, hits = 0;
        assert_int_equal(durer_scene_get_camera(s, &cam), DURER_OK);
        render_buffers(s, &cam, 16, color, ids, NULL);
        for (i = 0; i < 16 * 16; i++) {
            durer_object_info info;
            if (ids[i] == DURER_INVALID_ID) continue;
            hits++;
            assert_int_equal(durer_scene_get_object(s, ids[i], &info), DURER_OK);
            assert_int_equal(info.type, DURER_OBJECT_CSG);
        }
        assert_true(hits > 16 * 16 / 8);
        fixture_close(&f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_structure), cmocka_unit_test(test_errors),    cmocka_unit_test(test_closed_obj),
        cmocka_unit_test(test_lens),      cmocka_unit_test(test_bite),      cmocka_unit_test(test_three_spheres),
        cmocka_unit_test(test_nested),    cmocka_unit_test(test_plane_cut), cmocka_unit_test(test_render_all),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
