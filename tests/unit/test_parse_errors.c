/* test_parse_errors.c -- every error class of the scene-file parser gives
 * its exact message, "file:line:col: ...", with what was expected and what
 * was found; one message reaches the callback; nothing leaks.  Lines and
 * columns below are counted by hand from the texts. */
#include "parse_helpers.h"

#include <errno.h>

/* The object keywords as messages list them (objects.c's table). */
#define OBJECTS "Group, Transform, Sphere, Plane, Triangle, TriangleMesh, Box, Polygon, CSG"

static const char *const sphere_group_open = "Group {\n"
                                             " numObjects 1\n";

static void test_unknown_keywords(void **state)
{
    (void)state;
    expect_scene_error("Grop {\n", DURER_ERROR_PARSE,
                       "t.txt:1:1: unknown keyword 'Grop' at top level: expected OrthographicCamera, "
                       "PerspectiveCamera, Background, Lights, Materials or Group");
    expect_scene_error("Group {\n"
                       " numObjects 1\n"
                       " Sphre { }\n"
                       "}\n",
                       DURER_ERROR_PARSE,
                       "t.txt:3:2: unknown keyword 'Sphre' in Group: expected an object (" OBJECTS
                       "), 'MaterialIndex' or '}'");
    expect_scene_error("Group {\n"
                       " numObjects 1\n"
                       " Sphere {\n"
                       "  centre 0 0 0\n",
                       DURER_ERROR_PARSE,
                       "t.txt:4:3: unknown keyword 'centre' in Sphere: expected 'center', 'radius' or '}'");
    expect_scene_error(
        "Lights {\n"
        " numLights 1\n"
        " SpotLight { }\n",
        DURER_ERROR_PARSE,
        "t.txt:3:2: unknown keyword 'SpotLight' in Lights: expected DirectionalLight, PointLight or '}'");
    expect_scene_error("Materials { numMaterials 1 Glass { } }", DURER_ERROR_PARSE,
                       "t.txt:1:28: unknown keyword 'Glass' in Materials: expected Material, PhongMaterial, "
                       "Checkerboard, Noise, Marble, Wood or '}'");
    expect_scene_error("Group { numObjects 1 Transform { Shear 1 Sphere { center 0 0 0 radius 1 } } }",
                       DURER_ERROR_PARSE,
                       "t.txt:1:34: unknown keyword 'Shear' in Transform: expected a transform (Scale, UniformScale, "
                       "Translate, XRotate, YRotate, ZRotate, Rotate, Matrix) or an object (" OBJECTS ")");
    expect_scene_error(
        "Materials { numMaterials 3 Material { } Material { }\n"
        "  Checkerboard { materialIndex 0 materialIndex 1 octaves 2 } }",
        DURER_ERROR_PARSE,
        "t.txt:2:50: unknown keyword 'octaves' in Checkerboard: expected 'Transform', 'materialIndex' or '}'");
}

/* A scene of one Sphere statement, which starts at line 3, column 2. */
static void expect_sphere_error(const char *sphere, durer_status status, const char *message)
{
    char text[256];
    snprintf(text, sizeof text, "%s %s", sphere_group_open, sphere);
    expect_scene_error(text, status, message);
}

static void test_missing_and_bad_numbers(void **state)
{
    (void)state;
    expect_sphere_error("Sphere {\n  center 0 0 0\n  radius }\n}\n", DURER_ERROR_PARSE,
                        "t.txt:5:10: expected a number after 'radius', found '}'");
    expect_sphere_error("Sphere {\n  center 0 0 }\n", DURER_ERROR_PARSE,
                        "t.txt:4:14: expected 3 numbers after 'center', found '}'");
    expect_sphere_error("Sphere {\n  center 0 0 0\n  radius", DURER_ERROR_PARSE,
                        "t.txt:5:9: expected a number after 'radius', found end of file");
    expect_sphere_error("Sphere {\n  center 0 0 0 radius 1.5x }", DURER_ERROR_PARSE,
                        "t.txt:4:23: expected a number after 'radius', found '1.5x'");
}

static void test_non_finite_and_out_of_range_numbers(void **state)
{
    (void)state;
    expect_sphere_error("Sphere {\n  center 0 0 0 radius nan }", DURER_ERROR_PARSE,
                        "t.txt:4:23: expected a finite number after 'radius', found 'nan'");
    expect_sphere_error("Sphere {\n  center 0 -inf 0 radius 1 }", DURER_ERROR_PARSE,
                        "t.txt:4:12: expected finite numbers after 'center', found '-inf'");
    expect_sphere_error("Sphere {\n  center 0 0 0 radius 1e400 }", DURER_ERROR_PARSE,
                        "t.txt:4:23: number '1e400' after 'radius' is out of range");
    expect_sphere_error("Sphere {\n  center -1e309 0 0 radius 1 }", DURER_ERROR_PARSE,
                        "t.txt:4:10: number '-1e309' after 'center' is out of range");
    expect_scene_error("Group { numObjects 4294967296 }", DURER_ERROR_PARSE,
                       "t.txt:1:20: number '4294967296' after 'numObjects' is out of range (at most 2147483647)");
    expect_scene_error("Group { numObjects -1 }", DURER_ERROR_PARSE,
                       "t.txt:1:20: expected a whole number from 0 to 2147483647 after 'numObjects', found '-1'");
    expect_scene_error("Group { numObjects 2.5 }", DURER_ERROR_PARSE,
                       "t.txt:1:20: expected a whole number from 0 to 2147483647 after 'numObjects', found '2.5'");
    expect_scene_error("Group { numObjects 1 Polygon { numVertices 1000001 } }", DURER_ERROR_PARSE,
                       "t.txt:1:44: number '1000001' after 'numVertices' is out of range (at most 1000000)");
}

static void test_count_mismatches(void **state)
{
    (void)state;
    expect_scene_error("Group {\n"
                       " numObjects 2\n"
                       " Sphere { center 0 0 0 radius 1 }\n"
                       "}\n",
                       DURER_ERROR_PARSE, "t.txt:4:1: expected 2 objects (numObjects 2 at 2:2), found '}' after 1");
    expect_scene_error("Group {\n"
                       " numObjects 1\n"
                       " MaterialIndex 0\n"
                       " Sphere { center 0 0 0 radius 1 }\n"
                       " Sphere { center 0 0 0 radius 1 }\n"
                       "}\n",
                       DURER_ERROR_PARSE,
                       "t.txt:3:16: material index 0 is out of range: no materials are declared before it");
    expect_scene_error("Group {\n"
                       " numObjects 1\n"
                       " Sphere { center 0 0 0 radius 1 }\n"
                       " Sphere { center 0 0 0 radius 1 }\n"
                       "}\n",
                       DURER_ERROR_PARSE,
                       "t.txt:4:2: expected '}' after 1 object (numObjects 1 at 2:2), found 'Sphere'");
    expect_scene_error("Lights {\n"
                       " numLights 2\n"
                       " DirectionalLight { direction 0 0 -1 color 1 1 1 }\n"
                       "}\n",
                       DURER_ERROR_PARSE, "t.txt:4:1: expected 2 lights (numLights 2 at 2:2), found '}' after 1");
    expect_scene_error("Materials {\n"
                       " numMaterials 1\n"
                       " Material { }\n"
                       " PhongMaterial { }\n"
                       "}\n",
                       DURER_ERROR_PARSE,
                       "t.txt:4:2: expected '}' after 1 material (numMaterials 1 at 2:2), found 'PhongMaterial'");
    expect_scene_error("Group { numObjects 1 Polygon {\n"
                       " numVertices 4\n"
                       " vertex 0 0 0 vertex 1 0 0 vertex 0 1 0\n"
                       "} }\n",
                       DURER_ERROR_PARSE, "t.txt:4:1: expected 4 vertices (numVertices 4 at 2:2), found '}' after 3");
}

static void test_counts_do_not_preallocate(void **state)
{
    fixture f;
    const char *text = "Group { numObjects 2147483647 Sphere { center 0 0 0 radius 1 } }";
    (void)state;
    fixture_open(&f);
    assert_int_equal(durer_scene_load_memory(f.s, text, strlen(text), "t.txt", NULL), DURER_ERROR_PARSE);
    assert_string_equal(durer_scene_error(f.s),
                        "t.txt:1:64: expected 2147483647 objects (numObjects 2147483647 at 1:9), found '}' after 1");
    assert_true(f.count.peak < 1u << 20); /* nothing sized by the count */
    fixture_close(&f);
}

static void test_obj_files_missing_or_unreadable(void **state)
{
    char text[256], message[1024];
    (void)state;
    snprintf(text, sizeof text, "%s TriangleMesh { obj_file nothere.obj }\n}\n", sphere_group_open);
    snprintf(message, sizeof message, "t.txt:3:26: TriangleMesh: cannot open OBJ file '%s/nothere.obj': %s", SCENES_DIR,
             strerror(ENOENT));
    expect_scene_error_in(SCENES_DIR, text, DURER_ERROR_IO, message);
    /* A folder opens but cannot be read. */
    snprintf(text, sizeof text, "%s TriangleMesh { obj_file scenes }\n}\n", sphere_group_open);
    snprintf(message, sizeof message, "t.txt:3:26: TriangleMesh: cannot read OBJ file '%s/scenes': %s",
             DURER_SOURCE_DIR, strerror(EISDIR));
    expect_scene_error_in(DURER_SOURCE_DIR, text, DURER_ERROR_IO, message);
}

static void test_obj_errors_carry_both_locations(void **state)
{
    char text[256], path[512], message[1024];
    FILE *f;
    (void)state;
    snprintf(path, sizeof path, "%s/bad_index.obj", DURER_BUILD_DIR);
    f = fopen(path, "w");
    assert_non_null(f);
    fputs("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", f);
    fclose(f);
    snprintf(text, sizeof text, "%s TriangleMesh {\n  obj_file bad_index.obj\n }\n}\n", sphere_group_open);
    /* The scene's location leads; the OBJ's own follows its path. */
    snprintf(message, sizeof message,
             "t.txt:4:12: TriangleMesh: %s:4:7: face index 4 is out of range: 3 vertices are defined before it", path);
    expect_scene_error_in(DURER_BUILD_DIR, text, DURER_ERROR_PARSE, message);
    remove(path);
}

static void test_bad_material_indices(void **state)
{
    (void)state;
    expect_scene_error(
        "Materials {\n"
        " numMaterials 1\n"
        " Material { }\n"
        "}\n"
        "Group {\n"
        " numObjects 0\n"
        " MaterialIndex 1\n"
        "}\n",
        DURER_ERROR_PARSE,
        "t.txt:7:16: material index 1 is out of range: 1 material is declared before it (indices 0 to 0)");
    expect_scene_error(
        "Materials { numMaterials 3 Material { } Material { }\n"
        "  Checkerboard { materialIndex 0 materialIndex 2 } }",
        DURER_ERROR_PARSE,
        "t.txt:2:48: material index 2 is out of range: 2 materials are declared before it (indices 0 to 1)");
    expect_scene_error("Materials { numMaterials 2 Material { }\n"
                       "  Noise { materialIndex 0 } }",
                       DURER_ERROR_PARSE,
                       "t.txt:2:27: expected 2 'materialIndex' in Noise (opened at 2:9), found '}' after 1");
}

static void test_unterminated_blocks(void **state)
{
    (void)state;
    expect_scene_error("Group {\n"
                       " numObjects 1\n"
                       " Sphere { center 0 0 0 radius 1 }\n",
                       DURER_ERROR_PARSE, "t.txt:4:1: expected '}' to close Group (opened at 1:7), found end of file");
    expect_scene_error("Background { color 1 1 1", DURER_ERROR_PARSE,
                       "t.txt:1:25: expected '}' to close Background (opened at 1:12), found end of file");
    expect_scene_error("Group { numObjects 1 Transform { Rotate { 0 0 1 90 5 } Sphere { center 0 0 0 radius 1 } } }",
                       DURER_ERROR_PARSE, "t.txt:1:52: expected '}' to close Rotate (opened at 1:41), found '5'");
    expect_scene_error("Group { numObjects 1 Transform { Scale 1 1 1 Sphere { center 0 0 0 radius 1 } Sphere",
                       DURER_ERROR_PARSE,
                       "t.txt:1:79: expected '}' to close Transform (opened at 1:32), found 'Sphere'");
}

static void test_structure_errors(void **state)
{
    (void)state;
    expect_scene_error("Group { numObjects 1 Sphere center 0 0 0 }", DURER_ERROR_PARSE,
                       "t.txt:1:29: expected '{' after 'Sphere', found 'center'");
    expect_scene_error("Group { numObjects 1 Sphere { center 0 0 0 } }", DURER_ERROR_PARSE,
                       "t.txt:1:44: expected 'radius' in Sphere (opened at 1:29), found '}'");
    expect_scene_error("Group { numObjects 1 Sphere { radius 1 center 0 0 0 radius 2 } }", DURER_ERROR_PARSE,
                       "t.txt:1:53: 'radius' given twice in Sphere (first at 1:31)");
    expect_scene_error("Group { numObjects 1 Transform { Scale 1 1 1 } }", DURER_ERROR_PARSE,
                       "t.txt:1:46: expected an object in Transform (opened at 1:32), found '}'");
    expect_scene_error("Group { numObjects 0 }\nGroup { numObjects 0 }", DURER_ERROR_PARSE,
                       "t.txt:2:1: a second Group: a scene has one (the first is at 1:1)");
    expect_scene_error("OrthographicCamera { center 0 0 1 direction 0 0 -1 up 0 1 0 size 2 }\n"
                       "PerspectiveCamera { center 0 0 1 direction 0 0 -1 up 0 1 0 angle 30 }",
                       DURER_ERROR_PARSE, "t.txt:2:1: a second camera: a scene has one (the first is at 1:1)");
    expect_scene_error("Group { numObjects }", DURER_ERROR_PARSE,
                       "t.txt:1:20: expected a whole number from 0 to 2147483647 after 'numObjects', found '}'");
    expect_scene_error("Group { MaterialIndex 0 }", DURER_ERROR_PARSE,
                       "t.txt:1:9: expected 'numObjects' after '{', found 'MaterialIndex'");
    expect_scene_error("Group { numObjects 1 TriangleMesh { obj_file } }", DURER_ERROR_PARSE,
                       "t.txt:1:46: expected a name after 'obj_file', found '}'");
}

static void test_transform_errors(void **state)
{
    (void)state;
    expect_scene_error("Group { numObjects 1 Transform { Matrix { 1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1 }\n"
                       " Sphere { center 0 0 0 radius 1 } } }",
                       DURER_ERROR_UNSUPPORTED,
                       "t.txt:1:34: expected an affine Matrix with last row 0 0 0 1, found 0 0 1 1");
    expect_scene_error("Group { numObjects 1 Transform { Rotate { 0 0 0 45 } Sphere { center 0 0 0 radius 1 } } }",
                       DURER_ERROR_PARSE, "t.txt:1:34: expected a non-zero axis in Rotate, found 0 0 0");
    expect_scene_error("Group { numObjects 1 Transform { Matrix { 1 0 0 0 } } }", DURER_ERROR_PARSE,
                       "t.txt:1:51: expected 16 numbers after '{', found '}'");
    /* singular: located at the op that makes it so */
    expect_scene_error("Group { numObjects 1 Transform { Translate 1 2 3\n"
                       "  Matrix { 1 0 0 0  0 1 0 0  2 2 0 0  0 0 0 1 } Sphere { center 0 0 0 radius 1 } } }",
                       DURER_ERROR_PARSE, "t.txt:2:3: 'Matrix' is singular or nearly so (condition number above 2^40)");
    expect_scene_error("Group { numObjects 1 Transform { Scale 1 1e-13 1 Sphere { center 0 0 0 radius 1 } } }",
                       DURER_ERROR_PARSE, "t.txt:1:34: 'Scale' is singular or nearly so (condition number above 2^40)");
    expect_scene_error("Group { numObjects 1 Transform { YRotate 30 Scale 1 0 1 Sphere { center 0 0 0 radius 1 } } }",
                       DURER_ERROR_PARSE, "t.txt:1:45: 'Scale' is singular or nearly so (condition number above 2^40)");
    expect_scene_error("Group { numObjects 1 Transform { UniformScale 1e-60 UniformScale 1e-60\n"
                       "  Sphere { center 0 0 0 radius 1 } } }",
                       DURER_ERROR_PARSE,
                       "t.txt:1:53: the transform is singular or nearly so (condition number above 2^40) once "
                       "'UniformScale' is applied");
}

/* Errors of the building calls come back located at their statement. */
static void test_building_errors_are_located(void **state)
{
    fixture f;
    const char *text = "Group {\n"
                       " numObjects 1\n"
                       " Sphere { center 0 0 0 radius -1 }\n"
                       "}\n";
    const char *m;
    (void)state;
    fixture_open(&f);
    assert_int_equal(durer_scene_load_memory(f.s, text, strlen(text), "t.txt", NULL), DURER_ERROR_INVALID_ARGUMENT);
    m = durer_scene_error(f.s);
    assert_true(strncmp(m, "t.txt:3:2: Sphere: ", 19) == 0);
    assert_non_null(strstr(m + 19, "radius"));
    assert_null(strstr(m, "durer_")); /* the call's own name is dropped */
    assert_int_equal(f.msgs.errors, 1);
    fixture_close(&f);

    text = "Group { numObjects 1\n Triangle { vertex0 0 0 0 vertex1 1 1 1 vertex2 3 3 3 } }";
    fixture_open(&f);
    assert_int_equal(durer_scene_load_memory(f.s, text, strlen(text), "t.txt", NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_true(strncmp(durer_scene_error(f.s), "t.txt:2:2: Triangle: ", 21) == 0);
    fixture_close(&f);

    text = "PerspectiveCamera { center 0 0 1 direction 0 1 0 up 0 1 0 angle 30 }";
    fixture_open(&f);
    assert_int_equal(durer_scene_load_memory(f.s, text, strlen(text), "t.txt", NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_true(strncmp(durer_scene_error(f.s), "t.txt:1:1: PerspectiveCamera: ", 30) == 0);
    fixture_close(&f);
}

static char *repeat(const char *head, const char *unit, size_t times)
{
    size_t hn = strlen(head), un = strlen(unit), i;
    char *s = (char *)malloc(hn + un * times + 1);
    assert_non_null(s);
    memcpy(s, head, hn);
    for (i = 0; i < times; i++) memcpy(s + hn + i * un, unit, un);
    s[hn + un * times] = '\0';
    return s;
}

/* 100000 levels must stop at DURER_MAX_NESTING, not overflow the stack. */
static void test_nesting_is_limited(void **state)
{
    char *text;
    (void)state;
    text = repeat("", "Group {\nnumObjects 1\n", 100000);
    /* the 129th Group opens line 2 * 128 + 1 */
    expect_scene_error(
        text, DURER_ERROR_LIMIT,
        "t.txt:257:1: 'Group' nested too deeply: at most 128 Group/Transform levels (DURER_MAX_NESTING)");
    free(text);
    text = repeat("Group { numObjects 1\n", "Transform {\n", 100000);
    expect_scene_error(text, DURER_ERROR_LIMIT,
                       "t.txt:129:1: 'Transform' nested too deeply: at most 128 Group/Transform levels "
                       "(DURER_MAX_NESTING)");
    free(text);
}

static void test_crlf_positions(void **state)
{
    (void)state;
    expect_scene_error("Group {\r\n numObjects 1\r\n Sphere { center 0 0 0 radius x }\r\n}\r\n", DURER_ERROR_PARSE,
                       "t.txt:3:31: expected a number after 'radius', found 'x'");
    expect_scene_error("# a comment { with braces }\nGroup { numObjects 1 # Sphere {\n Spher { } }", DURER_ERROR_PARSE,
                       "t.txt:3:2: unknown keyword 'Spher' in Group: expected an object (" OBJECTS
                       "), 'MaterialIndex' or '}'");
    /* Bytes that do not print are shown escaped. */
    expect_scene_error("Gr\x01p", DURER_ERROR_PARSE,
                       "t.txt:1:1: unknown keyword 'Gr\\x01p' at top level: expected OrthographicCamera, "
                       "PerspectiveCamera, Background, Lights, Materials or Group");
}

static void test_files_and_arguments(void **state)
{
    fixture f;
    char message[1024];
    const char *path = DURER_SOURCE_DIR "/scenes/no_such_scene.txt";
    (void)state;
    fixture_open(&f);
    assert_int_equal(durer_scene_load(f.s, path), DURER_ERROR_IO);
    snprintf(message, sizeof message, "%s: cannot read the scene file: %s", path, strerror(ENOENT));
    assert_string_equal(durer_scene_error(f.s), message);
    assert_int_equal(f.msgs.errors, 1);
    fixture_close(&f);

    /* A load goes into an empty scene only. */
    fixture_open(&f);
    assert_int_equal(durer_scene_add_sphere(f.s, DURER_ROOT_GROUP, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_OK);
    assert_int_equal(durer_scene_load_memory(f.s, "", 0, "t.txt", NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_string_equal(durer_scene_error(f.s),
                        "durer_scene_load_memory: the scene must be empty (this one already has content)");
    assert_int_equal(durer_scene_commit(f.s), DURER_OK);
    assert_int_equal(durer_scene_load(f.s, path), DURER_ERROR_COMMITTED);
    fixture_close(&f);

    fixture_open(&f);
    assert_int_equal(durer_scene_load(f.s, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_load_memory(f.s, NULL, 3, "t.txt", NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_load_memory(f.s, NULL, 0, NULL, NULL), DURER_OK); /* an empty file is a scene */
    fixture_close(&f);
}

/* Out of memory at every allocation of a load: an error, never a crash
 * or a leak; with enough memory the load succeeds. */
static void test_out_of_memory_anywhere(void **state)
{
    static const char *const files[] = {COURSE_DIR "/scene2_15_crazy_transforms.txt", SCENES_DIR "/polygon_concave.txt",
                                        COURSE_DIR "/scene6_13_checkerboard.txt"};
    size_t k;
    (void)state;
    for (k = 0; k < sizeof files / sizeof files[0]; k++) {
        long n;
        for (n = 1;; n++) {
            failing f;
            durer_allocator a = failing_allocator(&f, n);
            durer_scene *s;
            durer_status st;
            if (durer_scene_create_with(&a, &s) != DURER_OK) continue;
            st = durer_scene_load(s, test_data(files[k]));
            durer_scene_free(s);
            assert_int_equal(f.count.live, 0);
            if (st == DURER_OK) break;
            assert_int_equal(st, DURER_ERROR_OUT_OF_MEMORY);
            assert_true(n < 100000);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unknown_keywords),
        cmocka_unit_test(test_missing_and_bad_numbers),
        cmocka_unit_test(test_non_finite_and_out_of_range_numbers),
        cmocka_unit_test(test_count_mismatches),
        cmocka_unit_test(test_counts_do_not_preallocate),
        cmocka_unit_test(test_obj_files_missing_or_unreadable),
        cmocka_unit_test(test_obj_errors_carry_both_locations),
        cmocka_unit_test(test_bad_material_indices),
        cmocka_unit_test(test_unterminated_blocks),
        cmocka_unit_test(test_structure_errors),
        cmocka_unit_test(test_transform_errors),
        cmocka_unit_test(test_building_errors_are_located),
        cmocka_unit_test(test_nesting_is_limited),
        cmocka_unit_test(test_crlf_positions),
        cmocka_unit_test(test_files_and_arguments),
        cmocka_unit_test(test_out_of_memory_anywhere),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
