/* test_obj.c -- the OBJ loader: v and f lines, fans, negative indices, the
 * v/vt/vn forms, comments, CRLF, skipped statements, and its errors with
 * file:line:col.  Expected indices are worked out by hand from the texts. */
#include "parse_helpers.h"

#include <errno.h>

/* Load OBJ text into a fresh fixture; returns the mesh's info. */
static durer_object_info load_mesh(fixture *f, const char *text)
{
    durer_object_info info;
    uint32_t id = 99;
    fixture_open(f);
    if (durer_scene_load_obj_memory(f->s, DURER_ROOT_GROUP, text, strlen(text), "m.obj", DURER_DEFAULT_MATERIAL, &id) !=
        DURER_OK) {
        print_error("load failed: %s\n", durer_scene_error(f->s));
        fail();
    }
    assert_int_equal(id, 0);
    assert_int_equal(durer_scene_object_count(f->s), 1);
    assert_int_equal(durer_scene_get_object(f->s, id, &info), DURER_OK);
    assert_int_equal(info.type, DURER_OBJECT_MESH);
    return info;
}

static void expect_triangles(const durer_object_info *info, const uint32_t *want, size_t triangles)
{
    size_t i;
    assert_int_equal(info->u.mesh.triangle_count, triangles);
    for (i = 0; i < 3 * triangles; i++) assert_int_equal(info->u.mesh.indices[i], want[i]);
}

static void test_one_triangle(void **state)
{
    fixture f;
    durer_object_info info = load_mesh(&f, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    static const uint32_t want[] = {0, 1, 2};
    (void)state;
    assert_int_equal(info.u.mesh.vertex_count, 3);
    assert_vec_close(info.u.mesh.vertices[1], 1, 0, 0, 0, 0);
    assert_vec_close(info.u.mesh.vertices[2], 0, 1, 0, 0, 0);
    expect_triangles(&info, want, 1);
    fixture_close(&f);
}

static void test_polygons_are_fanned(void **state)
{
    fixture f;
    durer_object_info info;
    /* a quad and a pentagon fan from their first vertex */
    static const uint32_t want[] = {0, 1, 2, 0, 2, 3, 4, 0, 1, 4, 1, 2, 4, 2, 3};
    (void)state;
    info = load_mesh(&f, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 2 0\n"
                         "f 1 2 3 4\n"
                         "f 5 1 2 3 4\n");
    expect_triangles(&info, want, 5);
    fixture_close(&f);
}

static void test_negative_indices_count_back_from_the_line(void **state)
{
    fixture f;
    durer_object_info info;
    /* -1 is the last vertex read so far: 2 on the first face, 3 on the second */
    static const uint32_t want[] = {0, 1, 2, 3, 2, 1};
    (void)state;
    info = load_mesh(&f, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nf -1 -2 -3\n");
    expect_triangles(&info, want, 2);
    fixture_close(&f);
}

static void test_texture_and_normal_forms(void **state)
{
    fixture f;
    durer_object_info info;
    static const uint32_t want[] = {0, 1, 2, 1, 2, 0, 2, 0, 1, 0, 2, 1};
    (void)state;
    info = load_mesh(&f, "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                         "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
                         "f 1/1 2/2 3/3\n"
                         "f 2//1 3//1 1//1\n"
                         "f 3/3/1 1/1/1 2/2/1\n"
                         "f 1/-1/-1 -1//1 2\n");
    expect_triangles(&info, want, 4);
    fixture_close(&f);
}

static void test_comments_blanks_crlf_and_other_statements(void **state)
{
    fixture f;
    durer_object_info info;
    static const uint32_t want[] = {0, 1, 2};
    (void)state;
    info = load_mesh(&f, "# a comment\r\n"
                         "\r\n"
                         "mtllib scene.mtl\r\n"
                         "o thing\r\n"
                         "g part\r\n"
                         "  v  0 0 0  \r\n"
                         "\tv 2 0 0 1.0\r\n"
                         "v 0 3 0 # trailing comment\r\n"
                         "vp 0.5\r\n"
                         "usemtl red\r\n"
                         "s off\r\n"
                         "l 1 2\r\n"
                         "f 1 2 3 # trailing comment\r\n"
                         "   \r\n"
                         "vertex 9 9 9\r\n"
                         "fo 1 2 3");
    assert_int_equal(info.u.mesh.vertex_count, 3);
    assert_vec_close(info.u.mesh.vertices[1], 2, 0, 0, 0, 0);
    assert_vec_close(info.u.mesh.vertices[2], 0, 3, 0, 0, 0);
    expect_triangles(&info, want, 1);
    fixture_close(&f);
}

static void test_index_errors(void **state)
{
    (void)state;
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 0 2\n", DURER_ERROR_PARSE,
                     "m.obj:4:5: face index 0 is invalid: OBJ indices start at 1");
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", DURER_ERROR_PARSE,
                     "m.obj:4:7: face index 4 is out of range: 3 vertices are defined before it");
    /* vertices after the face do not count */
    expect_obj_error("v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n", DURER_ERROR_PARSE,
                     "m.obj:3:7: face index 3 is out of range: 2 vertices are defined before it");
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n", DURER_ERROR_PARSE,
                     "m.obj:4:3: face index -4 is out of range: 3 vertices are defined before it");
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n", DURER_ERROR_PARSE,
                     "m.obj:4:7: face index 99999999999999999999 is out of range: 3 vertices are defined before it");
    expect_obj_error("v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3/\r\n", DURER_ERROR_PARSE,
                     "m.obj:4:7: expected a vertex index (like 3, 3/1, 3//2 or 3/1/2) after 'f', found '3/'");
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", DURER_ERROR_PARSE,
                     "m.obj:4:7: expected a vertex index (like 3, 3/1, 3//2 or 3/1/2) after 'f', found 'x'");
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/1/2/4\n", DURER_ERROR_PARSE,
                     "m.obj:4:7: expected a vertex index (like 3, 3/1, 3//2 or 3/1/2) after 'f', found '3/1/2/4'");
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\n  f 1 2\n", DURER_ERROR_PARSE,
                     "m.obj:4:3: expected at least 3 vertex indices after 'f', found 2");
}

static void test_vertex_errors(void **state)
{
    (void)state;
    expect_obj_error("v 0 0\n", DURER_ERROR_PARSE, "m.obj:1:6: expected 3 numbers after 'v', found end of line");
    expect_obj_error("v 0 zero 0\n", DURER_ERROR_PARSE, "m.obj:1:5: expected 3 numbers after 'v', found 'zero'");
    expect_obj_error("v 0 0 nan\n", DURER_ERROR_PARSE, "m.obj:1:7: expected finite numbers after 'v', found 'nan'");
    expect_obj_error("v 0 1e400 0\n", DURER_ERROR_PARSE, "m.obj:1:5: number '1e400' after 'v' is out of range");
    expect_obj_error("v 0 0 0\nv 1 0 0\n", DURER_ERROR_PARSE,
                     "m.obj:3:1: expected at least one face ('f' line), found end of file");
    expect_obj_error("", DURER_ERROR_PARSE, "m.obj:1:1: expected at least one face ('f' line), found end of file");
}

/* A mesh from the course, read from its file: 8 corners of [-1,1]^3. */
static void test_course_cube_from_file(void **state)
{
    fixture f;
    durer_object_info info;
    durer_box b;
    durer_hit hit;
    durer_ray ray;
    uint32_t id;
    size_t i;
    (void)state;
    fixture_open(&f);
    assert_int_equal(
        durer_scene_load_obj(f.s, DURER_ROOT_GROUP, test_data(COURSE_DIR "/cube.obj"), DURER_DEFAULT_MATERIAL, &id),
        DURER_OK);
    assert_int_equal(durer_scene_get_object(f.s, id, &info), DURER_OK);
    assert_int_equal(info.u.mesh.vertex_count, 8);
    assert_int_equal(info.u.mesh.triangle_count, 12);
    assert_vec_close(info.u.mesh.vertices[0], -1, -1, -1, 0, 0); /* "v -1 -1 -1" */
    assert_vec_close(info.u.mesh.vertices[1], 1, -1, -1, 0, 0);  /* "v 1 -1 -1" */
    for (i = 0; i < 8; i++) {
        assert_close(fabs(info.u.mesh.vertices[i].x), 1, 0, 0);
        assert_close(fabs(info.u.mesh.vertices[i].y), 1, 0, 0);
        assert_close(fabs(info.u.mesh.vertices[i].z), 1, 0, 0);
    }
    assert_int_equal(durer_scene_commit(f.s), DURER_OK);
    assert_int_equal(durer_scene_bounds(f.s, &b), DURER_OK);
    assert_vec_close(b.min, -1, -1, -1, 0, 0);
    assert_vec_close(b.max, 1, 1, 1, 0, 0);
    /* the face z = 1 seen from z = 5 */
    ray = tray(tv3(0.25, 0.5, 5), tv3(0, 0, -2));
    assert_int_equal(durer_cast(f.s, &ray, &hit), DURER_HIT);
    assert_close(hit.t, 2, 1e-12, 0);
    assert_close(fabs(hit.normal.z), 1, 1e-12, 0);
    fixture_close(&f);
}

static void test_file_errors(void **state)
{
    fixture f;
    char message[1024];
    (void)state;
    fixture_open(&f);
    assert_int_equal(
        durer_scene_load_obj(f.s, DURER_ROOT_GROUP, SCENES_DIR "/no_such.obj", DURER_DEFAULT_MATERIAL, NULL),
        DURER_ERROR_IO);
    snprintf(message, sizeof message, "cannot open OBJ file '%s': %s", SCENES_DIR "/no_such.obj", strerror(ENOENT));
    assert_string_equal(durer_scene_error(f.s), message);
    assert_int_equal(f.msgs.errors, 1);
    assert_int_equal(durer_scene_load_obj(f.s, DURER_ROOT_GROUP, NULL, DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_load_obj_memory(f.s, DURER_ROOT_GROUP, NULL, 5, "m.obj", DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    /* a group that does not exist: the mesh call's own error, named by file */
    assert_int_equal(durer_scene_load_obj_memory(f.s, 7, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", 32, "m.obj",
                                                 DURER_DEFAULT_MATERIAL, NULL),
                     DURER_ERROR_INVALID_ARGUMENT);
    assert_true(strncmp(durer_scene_error(f.s), "m.obj: ", 7) == 0);
    fixture_close(&f);
}

/* Streaming: a generated file larger than the reader's buffer, with long
 * lines, loads whole; counts and a few values are known by construction. */
static void test_large_file_streams(void **state)
{
    fixture f;
    durer_object_info info;
    char path[512];
    FILE *out;
    uint32_t id;
    int i, j, n = 150; /* (n+1)^2 vertices, 2 n^2 triangles as n^2 quads */
    (void)state;
    snprintf(path, sizeof path, "%s/large_test.obj", DURER_BUILD_DIR);
    out = fopen(path, "w");
    assert_non_null(out);
    fprintf(out, "# %0*d\n", 200000, 0); /* one line longer than a read chunk */
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++) fprintf(out, "v %d %d 0\r\n", i, j);
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            int a = j * (n + 1) + i + 1;
            fprintf(out, "f %d %d %d %d\n", a, a + 1, a + n + 2, a + n + 1);
        }
    fclose(out);
    fixture_open(&f);
    assert_int_equal(durer_scene_load_obj(f.s, DURER_ROOT_GROUP, path, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    assert_int_equal(durer_scene_get_object(f.s, id, &info), DURER_OK);
    assert_int_equal(info.u.mesh.vertex_count, (size_t)(n + 1) * (n + 1));
    assert_int_equal(info.u.mesh.triangle_count, (size_t)2 * n * n);
    assert_vec_close(info.u.mesh.vertices[n + 2], 1, 1, 0, 0, 0);
    /* last quad: a = (n-1)(n+1) + n, fanned as (a, a+1, a+n+2), (a, a+n+2, a+n+1), 0-based */
    assert_int_equal(info.u.mesh.indices[6 * n * n - 1], (uint32_t)((n - 1) * (n + 1) + n - 1 + n + 1));
    fixture_close(&f);
    remove(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_triangle),
        cmocka_unit_test(test_polygons_are_fanned),
        cmocka_unit_test(test_negative_indices_count_back_from_the_line),
        cmocka_unit_test(test_texture_and_normal_forms),
        cmocka_unit_test(test_comments_blanks_crlf_and_other_statements),
        cmocka_unit_test(test_index_errors),
        cmocka_unit_test(test_vertex_errors),
        cmocka_unit_test(test_course_cube_from_file),
        cmocka_unit_test(test_file_errors),
        cmocka_unit_test(test_large_file_streams),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
