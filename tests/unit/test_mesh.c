/* Triangle meshes: the closest triangle, its index and barycentrics, every
 * triangle method, closedness at commit and spans for closed meshes. */
#include <stdlib.h>

#include "shape_cases.h"

static const int methods[] = {DURER_TRIANGLE_WATERTIGHT, DURER_TRIANGLE_MOLLER_TRUMBORE, DURER_TRIANGLE_PLANE_EDGES,
                              DURER_TRIANGLE_PROJECT_2D};
static const char *const method_names[] = {"watertight", "moller-trumbore", "plane-edges", "project-2d"};
#define METHODS (sizeof methods / sizeof methods[0])

/* The cube [-1, 1]^3, two triangles a face, wound outward: (v1-v0)x(v2-v0)
 * points out of the cube, checked by hand face by face. */
static const durer_vec3 cube_v[8] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                     {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
static const uint32_t cube_i[36] = {
    0, 3, 2, 0, 2, 1, /* -z */
    4, 5, 6, 4, 6, 7, /* +z */
    0, 1, 5, 0, 5, 4, /* -y */
    3, 7, 6, 3, 6, 2, /* +y */
    0, 4, 7, 0, 7, 3, /* -x: triangle 8 above the diagonal y = z, 9 below */
    1, 2, 6, 1, 6, 5, /* +x */
};

static const ray_case cube_cases[] = {
    {"outside", {-5, 0.2, 0.3}, {1, 0, 0}, 0, INFINITY, HIT, 4, {-1, 0, 0}, {-1, 0.2, 0.3}, FRONT},
    {"inside", {0.1, 0.2, 0.3}, {0, 0, 1}, 0, INFINITY, HIT, 0.7, {0, 0, 1}, {0.1, 0.2, 1}, BACK},
    {"on a face's diagonal", {-5, 0, 0}, {1, 0, 0}, 0, INFINITY, HIT, 4, {-1, 0, 0}, {-1, 0, 0}, FRONT},
    {"oblique", {-3, -0.5, 0.25}, {1, 0.25, 0}, 0, INFINITY, HIT, 2, {-1, 0, 0}, {-1, 0, 0.25}, FRONT},
    {"oblique from above", {0.5, 0.25, 3}, {-0.25, 0.25, -1}, 0, INFINITY, HIT, 2, {0, 0, 1}, {0, 0.75, 1}, FRONT},
    {"oblique, past the top edge", {0.5, 0.25, 3}, {-0.25, 0.5, -1}, 0, INFINITY, MISS},
    {"miss", {-5, 1.5, 0}, {1, 0, 0}, 0, INFINITY, MISS},
    {"behind the origin", {5, 0.2, 0.3}, {1, 0, 0}, 0, INFINITY, MISS},
    {"behind, tmin = -inf", {5, 0.2, 0.3}, {1, 0, 0}, -INFINITY, INFINITY, HIT, -6, {-1, 0, 0}, {-1, 0.2, 0.3}, FRONT},
    {"tmax before", {-5, 0.2, 0.3}, {1, 0, 0}, 0, 3.9, MISS},
    {"tmax at the hit (inclusive)", {-5, 0.2, 0.3}, {1, 0, 0}, 0, 4, HIT, 4, {-1, 0, 0}, {-1, 0.2, 0.3}, FRONT},
    {"tmin at the entry (exclusive)", {-5, 0.2, 0.3}, {1, 0, 0}, 4, INFINITY, HIT, 6, {1, 0, 0}, {1, 0.2, 0.3}, BACK},
    {"|d| = 8", {-5, 0.2, 0.3}, {8, 0, 0}, 0, INFINITY, HIT, 0.5, {-1, 0, 0}, {-1, 0.2, 0.3}, FRONT},
    {"|d| = 1/2", {-5, 0.2, 0.3}, {0.5, 0, 0}, 0, INFINITY, HIT, 8, {-1, 0, 0}, {-1, 0.2, 0.3}, FRONT},
};

static durer_scene *mesh_scene(int method, const durer_vec3 *v, size_t nv, const uint32_t *idx, size_t nt, uint32_t *id)
{
    durer_scene *s = scene_with(DURER_OPTION_TRIANGLE_METHOD, method);
    assert_int_equal(durer_scene_add_mesh(s, DURER_ROOT_GROUP, v, nv, idx, nt, DURER_DEFAULT_MATERIAL, id), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

static durer_scene *cube_scene(int method, uint32_t *id) { return mesh_scene(method, cube_v, 8, cube_i, 12, id); }

static void test_cube_every_method(void **state)
{
    size_t m;
    (void)state;
    for (m = 0; m < METHODS; m++) {
        uint32_t id;
        durer_scene *s = cube_scene(methods[m], &id);
        durer_ray r = tray(tv3(-5, 0.2, 0.3), tv3(1, 0, 0));
        durer_hit h;
        check_cases(s, cube_cases, sizeof cube_cases / sizeof cube_cases[0], id, method_names[m]);
        /* (-1, 0.2, 0.3) = v0 + u (v1 - v0) + v (v2 - v0) of triangle 8:
         * (y, z) + 1 = u (0, 2) + v (2, 2), so v = 0.6 and u = 0.05. */
        assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
        assert_int_equal(h.primitive_index, 8);
        assert_close(h.u, 0.05, 1e-13, 1e-15);
        assert_close(h.v, 0.6, 1e-13, 0);
        /* (-1, 0.3, 0.2) is below the diagonal: triangle 9 */
        r.origin = tv3(-5, 0.3, 0.2);
        assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
        assert_int_equal(h.primitive_index, 9);
        durer_scene_free(s);
    }
}

/* A collinear triangle and one that repeats a vertex are allowed, and a ray
 * through their line does not stop there. */
static void test_degenerate_triangles_never_hit(void **state)
{
    durer_vec3 v[11];
    uint32_t idx[42], id;
    size_t m, k;
    (void)state;
    for (k = 0; k < 8; k++) v[k] = cube_v[k];
    v[8] = tv3(0, 0, 0), v[9] = tv3(0.5, 0.5, 0), v[10] = tv3(0.25, 0.25, 0);
    for (k = 0; k < 36; k++) idx[k] = cube_i[k];
    idx[36] = 8, idx[37] = 9, idx[38] = 10; /* collinear along x = y */
    idx[39] = 8, idx[40] = 8, idx[41] = 9;  /* repeats a vertex */
    for (m = 0; m < METHODS; m++) {
        static const ray_case c = {"through the degenerate ones",
                                   {0.1, 0.1, -0.5},
                                   {0, 0, 1},
                                   0,
                                   INFINITY,
                                   HIT,
                                   1.5,
                                   {0, 0, 1},
                                   {0.1, 0.1, 1},
                                   BACK};
        durer_scene *s = mesh_scene(methods[m], v, 11, idx, 14, &id);
        check_case(s, &c, id, method_names[m]);
        durer_scene_free(s);
    }
}

/* The hit's normal is its own triangle's (v1-v0)x(v2-v0), whatever
 * triangles the cast tried before or after it (the watertight test hands
 * its flat check's normal on to the hit): a stack of tilted triangles,
 * wound either way, and exact ties of a triangle with its flipped copy,
 * where the lower index wins.  The expectation is worked out here: each
 * plane's height over the ray's (x, y), and the normal from the vertices. */
#define STACK 12
static void test_normal_is_the_hit_triangles(void **state)
{
    static const int accels[] = {DURER_ACCEL_AUTO, DURER_ACCEL_NONE, DURER_ACCEL_BVH, DURER_ACCEL_GRID};
    static const double corner[3][2] = {{-4, -4}, {4, -4}, {-4, 4}};
    durer_vec3 v[3 * (STACK + 4)];
    uint32_t idx[3 * (STACK + 4)];
    double z0[STACK + 4], a[STACK + 4], b[STACK + 4];
    const double x = 0.25, y = -0.5;
    size_t k, j, n = STACK + 4, ac;
    (void)state;
    for (k = 0; k < n; k++) {
        /* 0 and STACK + 3: flat at z = 9, wound apart; STACK, STACK + 1: flat at z = 1 */
        int top = k == 0 || k == STACK + 3, bottom = k == STACK || k == STACK + 1;
        int flip = top ? k != 0 : bottom ? k == STACK + 1 : (int)(k % 2);
        z0[k] = top ? 9 : bottom ? 1 : 2 + 0.5 * (double)((5 * k) % STACK);
        a[k] = top || bottom ? 0 : 0.125 * (double)((int)(k % 3) - 1);
        b[k] = top || bottom ? 0 : 0.0625 * (double)((int)(k % 5) - 2);
        for (j = 0; j < 3; j++) {
            const double *c = corner[flip && j ? 3 - j : j];
            v[3 * k + j] = tv3(c[0], c[1], z0[k] + a[k] * c[0] + b[k] * c[1]);
            idx[3 * k + j] = (uint32_t)(3 * k + j);
        }
    }
    for (ac = 0; ac < sizeof accels / sizeof accels[0]; ac++) {
        durer_scene *s = scene_with(DURER_OPTION_ACCEL, accels[ac]);
        int dir;
        assert_int_equal(durer_scene_add_mesh(s, DURER_ROOT_GROUP, v, 3 * n, idx, n, DURER_DEFAULT_MATERIAL, NULL),
                         DURER_OK);
        assert_int_equal(durer_scene_commit(s), DURER_OK);
        for (dir = -1; dir <= 1; dir += 2) {
            double tmin;
            for (tmin = 0; tmin < 12; tmin += 0.75) {
                durer_ray r = tray(tv3(x, y, dir > 0 ? -1 : 11), tv3(0, 0, dir));
                durer_hit h;
                r.tmin = tmin;
                size_t best = n;
                double tbest = INFINITY, len;
                durer_vec3 e1, e2, want;
                for (k = 0; k < n; k++) {
                    double t = dir * (z0[k] + a[k] * x + b[k] * y - r.origin.z);
                    if (t > tmin && t < tbest) tbest = t, best = k;
                }
                if (best == n) {
                    assert_int_equal(durer_cast(s, &r, &h), DURER_MISS);
                    continue;
                }
                assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
                assert_int_equal(h.primitive_index, best);
                assert_close(h.t, tbest, 1e-14, 0);
                e1 = tv3(v[3 * best + 1].x - v[3 * best].x, v[3 * best + 1].y - v[3 * best].y,
                         v[3 * best + 1].z - v[3 * best].z);
                e2 = tv3(v[3 * best + 2].x - v[3 * best].x, v[3 * best + 2].y - v[3 * best].y,
                         v[3 * best + 2].z - v[3 * best].z);
                want = tv3(e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x);
                len = sqrt(want.x * want.x + want.y * want.y + want.z * want.z);
                assert_close(h.normal.x, want.x / len, 1e-15, 1e-15);
                assert_close(h.normal.y, want.y / len, 1e-15, 1e-15);
                assert_close(h.normal.z, want.z / len, 1e-15, 1e-15);
            }
        }
        durer_scene_free(s);
    }
}

/* The mesh keeps copies; its bounds are those of the vertices it uses. */
static void test_copies_and_bounds(void **state)
{
    durer_vec3 v[9];
    uint32_t idx[36], id;
    size_t k;
    durer_scene *s;
    durer_object_info info;
    durer_ray r = tray(tv3(-5, 0.2, 0.3), tv3(1, 0, 0));
    durer_hit h;
    (void)state;
    for (k = 0; k < 8; k++) v[k] = cube_v[k];
    v[8] = tv3(100, 100, 100); /* used by no triangle */
    for (k = 0; k < 36; k++) idx[k] = cube_i[k];
    s = mesh_scene(0, v, 9, idx, 12, &id);
    for (k = 0; k < 36; k++) idx[k] = 0;
    v[0] = tv3(50, 50, 50);
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 4, 1e-15, 0);
    assert_int_equal(durer_scene_get_object(s, id, &info), DURER_OK);
    assert_int_equal(info.u.mesh.vertex_count, 9);
    assert_int_equal(info.u.mesh.triangle_count, 12);
    assert_int_equal(info.u.mesh.indices[35], 5);
    assert_vec_close(info.bounds.min, -1, -1, -1, 0, 0);
    assert_vec_close(info.bounds.max, 1, 1, 1, 0, 0);
    durer_scene_free(s);
}

static int is_closed(const durer_vec3 *v, size_t nv, const uint32_t *idx, size_t nt)
{
    uint32_t id;
    durer_scene *s = mesh_scene(0, v, nv, idx, nt, &id);
    int closed = s->objects[id].u.mesh.closed;
    durer_scene_free(s);
    return closed;
}

/* A torus of n x m quads, two triangles each: closed, any size. */
static void torus(size_t n, size_t m, durer_vec3 *v, uint32_t *idx)
{
    size_t i, j, t = 0;
    for (i = 0; i < n; i++)
        for (j = 0; j < m; j++) {
            double a = 6.283185307179586 * (double)i / (double)n, b = 6.283185307179586 * (double)j / (double)m;
            uint32_t p = (uint32_t)(i * m + j), q = (uint32_t)(((i + 1) % n) * m + j);
            uint32_t p1 = (uint32_t)(i * m + (j + 1) % m), q1 = (uint32_t)(((i + 1) % n) * m + (j + 1) % m);
            v[p] = tv3((3 + cos(b)) * cos(a), (3 + cos(b)) * sin(a), sin(b));
            idx[t++] = p, idx[t++] = q, idx[t++] = q1;
            idx[t++] = p, idx[t++] = q1, idx[t++] = p1;
        }
}

static void test_closedness(void **state)
{
    durer_vec3 v[16], *tv;
    uint32_t idx[78], *ti;
    size_t k;
    (void)state;
    for (k = 0; k < 36; k++) idx[k] = cube_i[k];
    assert_true(is_closed(cube_v, 8, idx, 12));
    assert_false(is_closed(cube_v, 8, idx, 11)); /* a face half open */
    idx[36] = 0, idx[37] = 3, idx[38] = 2;       /* a triangle twice: three on an edge */
    assert_false(is_closed(cube_v, 8, idx, 13));
    idx[36] = 0, idx[37] = 0, idx[38] = 2; /* a vertex repeated: no surface, left out */
    assert_true(is_closed(cube_v, 8, idx, 13));
    /* two cubes apart, in one mesh */
    for (k = 0; k < 8; k++) v[k] = cube_v[k], v[k + 8] = tv3(cube_v[k].x + 5, cube_v[k].y, cube_v[k].z);
    for (k = 0; k < 36; k++) idx[k] = cube_i[k], idx[k + 36] = cube_i[k] + 8;
    assert_true(is_closed(v, 16, idx, 24));
    /* two cubes sharing the edge of vertices 6 and 7: four triangles on it */
    for (k = 36; k < 72; k++)
        if (idx[k] == 8 + 1) idx[k] = 7;
        else if (idx[k] == 8 + 0) idx[k] = 6;
    assert_false(is_closed(v, 16, idx, 24));
    /* a torus of 200 x 100 quads */
    tv = (durer_vec3 *)malloc(20000 * sizeof *tv);
    ti = (uint32_t *)malloc(120000 * sizeof *ti);
    assert_non_null(tv);
    assert_non_null(ti);
    torus(200, 100, tv, ti);
    assert_true(is_closed(tv, 20000, ti, 40000));
    ti[3 * 777 + 1] = ti[3 * 777 + 2]; /* one triangle collapsed: its neighbours lose an edge */
    assert_false(is_closed(tv, 20000, ti, 40000));
    free(tv);
    free(ti);
}

static void test_spans(void **state)
{
    const durer_vec3 minus_x = tv3(-1, 0, 0), plus_x = tv3(1, 0, 0);
    size_t m;
    (void)state;
    for (m = 0; m < METHODS; m++) {
        uint32_t id;
        durer_scene *s = cube_scene(methods[m], &id);
        check_one_span(s, id, tv3(-5, 0.2, 0.3), tv3(1, 0, 0), 4, minus_x, 6, plus_x);
        /* through the diagonals of two faces: both triangles may report it */
        check_one_span(s, id, tv3(-5, 0, 0), tv3(2, 0, 0), 2, minus_x, 3, plus_x);
        /* corner to corner: six triangles meet at each end, and which of
         * them report it varies, so only t is sure */
        {
            dr_span_list l;
            assert_int_equal(spans_of(s, id, tv3(-3, -3, -3), tv3(1, 1, 1), &l), 0);
            assert_int_equal(l.n, 1);
            assert_close(l.v[0].in.t, 2, 1e-15, 0);
            assert_close(l.v[0].out.t, 4, 1e-15, 0);
            dr_spans_free(&l);
        }
        check_no_span(s, id, tv3(-5, 1.5, 0), tv3(1, 0, 0));
        durer_scene_free(s);
    }
}

/* A row of cubes in one mesh: a span each, more than the local buffer holds. */
static void test_spans_many(void **state)
{
    enum { CUBES = 12 };
    durer_vec3 v[8 * CUBES];
    uint32_t idx[36 * CUBES], id;
    size_t c, k;
    durer_scene *s;
    dr_span_list l;
    (void)state;
    for (c = 0; c < CUBES; c++) {
        for (k = 0; k < 8; k++) v[8 * c + k] = tv3(cube_v[k].x + 3.0 * (double)c, cube_v[k].y, cube_v[k].z);
        for (k = 0; k < 36; k++) idx[36 * c + k] = cube_i[k] + (uint32_t)(8 * c);
    }
    s = mesh_scene(0, v, 8 * CUBES, idx, 12 * CUBES, &id);
    assert_int_equal(spans_of(s, id, tv3(-5, 0.2, 0.3), tv3(1, 0, 0), &l), 0);
    assert_int_equal(l.n, CUBES);
    for (c = 0; c < CUBES; c++) {
        check_boundary(&l.v[c].in, 4 + 3.0 * (double)c, tv3(-1, 0, 0), id);
        check_boundary(&l.v[c].out, 6 + 3.0 * (double)c, tv3(1, 0, 0), id);
    }
    dr_spans_free(&l);
    durer_scene_free(s);
}

static void test_open_mesh_has_no_spans(void **state)
{
    uint32_t id;
    durer_scene *s = mesh_scene(0, cube_v, 8, cube_i, 11, &id);
    dr_span_list l;
    (void)state;
    assert_int_equal(spans_of(s, id, tv3(-5, 0.2, 0.3), tv3(1, 0, 0), &l), DURER_ERROR_UNSUPPORTED);
    dr_spans_free(&l);
    durer_scene_free(s);
}

static void test_refuses_bad_meshes(void **state)
{
    durer_vec3 v[8];
    uint32_t idx[36];
    size_t k;
    durer_scene *s = durer_scene_create();
    (void)state;
    for (k = 0; k < 8; k++) v[k] = cube_v[k];
    for (k = 0; k < 36; k++) idx[k] = cube_i[k];
    idx[20] = 8;
    check_refused(s, durer_scene_add_mesh(s, 0, v, 8, idx, 12, DURER_DEFAULT_MATERIAL, NULL), "out of range");
    assert_non_null(strstr(durer_scene_error(s), "triangle 6"));
    idx[20] = 5;
    v[3].y = NAN;
    check_refused(s, durer_scene_add_mesh(s, 0, v, 8, idx, 12, DURER_DEFAULT_MATERIAL, NULL), "vertex 3");
    v[3].y = INFINITY;
    check_refused(s, durer_scene_add_mesh(s, 0, v, 8, idx, 12, DURER_DEFAULT_MATERIAL, NULL), "not finite");
    v[3].y = 1;
    check_refused(s, durer_scene_add_mesh(s, 0, v, 8, idx, 0, DURER_DEFAULT_MATERIAL, NULL), "no triangles");
    check_refused(s, durer_scene_add_mesh(s, 0, NULL, 8, idx, 12, DURER_DEFAULT_MATERIAL, NULL), "NULL");
    assert_true(strstr(durer_scene_error(s), "mesh") != NULL);
    durer_scene_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cube_every_method),
        cmocka_unit_test(test_degenerate_triangles_never_hit),
        cmocka_unit_test(test_normal_is_the_hit_triangles),
        cmocka_unit_test(test_copies_and_bounds),
        cmocka_unit_test(test_closedness),
        cmocka_unit_test(test_spans),
        cmocka_unit_test(test_spans_many),
        cmocka_unit_test(test_open_mesh_has_no_spans),
        cmocka_unit_test(test_refuses_bad_meshes),
    };
    return cmocka_run_group_tests_name("mesh", tests, NULL, NULL);
}
