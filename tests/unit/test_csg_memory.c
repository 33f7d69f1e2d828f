/* test_csg_memory.c -- what a CSG cast costs, seen through a counting
 * allocator: span lists outgrow their stack buffer onto the scene's
 * allocator, children whose bounds the ray misses are never intersected (so
 * their spans are never allocated), the scene is not written, and running
 * out of memory mid-cast is a miss, not a crash. */
#include "testutil.h"

#include <stdlib.h>

typedef struct counter {
    long allocs, live;
    int fail; /* refuse every allocation */
} counter;

static void *count_alloc(void *user, size_t size)
{
    counter *c = (counter *)user;
    void *p;
    if (c->fail) return NULL;
    p = malloc(size);
    if (p) c->allocs++, c->live++;
    return p;
}

static void *count_realloc(void *user, void *ptr, size_t old_size, size_t new_size)
{
    counter *c = (counter *)user;
    (void)old_size;
    if (c->fail) return NULL;
    c->allocs++;
    return realloc(ptr, new_size);
}

static void count_free(void *user, void *ptr, size_t size)
{
    counter *c = (counter *)user;
    (void)size;
    if (ptr) c->live--;
    free(ptr);
}

#define ROW 20 /* more spheres than a span list holds on the stack */

typedef struct fixture {
    counter c;
    durer_scene *s;
    uint32_t csg, bite;
} fixture;

/* The union of a unit sphere at the origin, an instance of a row of ROW
 * unit spheres at x = 3k, y = 100 (translated there), and a unit sphere at
 * (200, 100, 0) beyond the row.  At z = 50, a unit sphere at x = -10 minus
 * the row (moved there by a second instance), which it does not reach. */
static int setup(void **state)
{
    fixture *f = (fixture *)calloc(1, sizeof *f);
    durer_allocator a;
    uint32_t kids, row, cut;
    double m[16];
    int k;
    if (!f) return -1;
    *state = f;
    a.alloc = count_alloc;
    a.realloc = count_realloc;
    a.free = count_free;
    a.user = &f->c;
    if (durer_scene_create_with(&a, &f->s) != DURER_OK) return -1;
    tidentity(m);
    m[7] = 100;
    if (durer_scene_add_group(f->s, &kids) || durer_scene_add_group(f->s, &row) || durer_scene_add_group(f->s, &cut))
        return -1;
    if (durer_scene_add_sphere(f->s, kids, tv3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL)) return -1;
    for (k = 0; k < ROW; k++)
        if (durer_scene_add_sphere(f->s, row, tv3(3.0 * k, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL)) return -1;
    if (durer_scene_add_instance(f->s, kids, row, m, NULL)) return -1;
    if (durer_scene_add_sphere(f->s, kids, tv3(200, 100, 0), 1, DURER_DEFAULT_MATERIAL, NULL)) return -1;
    if (durer_scene_add_csg(f->s, DURER_ROOT_GROUP, DURER_CSG_UNION, kids, &f->csg)) return -1;
    m[7] = 0;
    m[11] = 50;
    if (durer_scene_add_sphere(f->s, cut, tv3(-10, 0, 50), 1, DURER_DEFAULT_MATERIAL, NULL)) return -1;
    if (durer_scene_add_instance(f->s, cut, row, m, NULL)) return -1;
    if (durer_scene_add_csg(f->s, DURER_ROOT_GROUP, DURER_CSG_DIFFERENCE, cut, &f->bite)) return -1;
    return durer_scene_commit(f->s) == DURER_OK ? 0 : -1;
}

static int teardown(void **state)
{
    fixture *f = (fixture *)*state;
    durer_scene_free(f->s);
    assert_int_equal(f->c.live, 0);
    free(f);
    return 0;
}

static void cast_at(fixture *f, durer_vec3 o, durer_vec3 d, int expect, double t, uint32_t object)
{
    durer_ray r = tray(o, d);
    durer_hit h;
    assert_int_equal(durer_cast(f->s, &r, &h), expect);
    if (expect == DURER_HIT) {
        assert_close(h.t, t, 1e-12, 0);
        assert_int_equal(h.object_id, object);
    }
}

/* Along the row every sphere makes a span: lists move to the heap, and
 * give it all back. */
static void test_long_lists(void **state)
{
    fixture *f = (fixture *)*state;
    long before = f->c.allocs, live = f->c.live;
    size_t memory = durer_scene_memory(f->s);
    cast_at(f, tv3(100, 100, 0), tv3(-1, 0, 0), DURER_HIT, 100 - 3.0 * (ROW - 1) - 1, f->csg);
    cast_at(f, tv3(1.5, 100, 0), tv3(1, 0, 0), DURER_HIT, 0.5, f->csg);
    cast_at(f, tv3(-5, 100, 0), tv3(1, 0, 0), DURER_HIT, 4, f->csg);
    assert_true(f->c.allocs > before);
    assert_int_equal(f->c.live, live);
    assert_int_equal(durer_scene_memory(f->s), memory); /* the scene is not written */
}

/* A ray that misses the row's bounds never asks for its spans: not off
 * the row, and not along it when the row lies behind the origin (where the
 * whole line would meet every sphere). */
static void test_culled_child(void **state)
{
    fixture *f = (fixture *)*state;
    long before = f->c.allocs;
    cast_at(f, tv3(100, 100, 0), tv3(1, 0, 0), DURER_HIT, 99, f->csg);
    cast_at(f, tv3(-5, 0, 0), tv3(1, 0, 0), DURER_HIT, 4, f->csg);
    cast_at(f, tv3(0, 0, 0), tv3(1, 0, 0), DURER_HIT, 1, f->csg);
    cast_at(f, tv3(-5, 50, 0), tv3(1, 0, 0), DURER_MISS, 0, f->csg);
    /* Along the moved row at z = 50: once the first sphere's span [9, 11] is
     * known, the row (from t = 19 on) can change nothing and is skipped. */
    cast_at(f, tv3(-20, 0, 50), tv3(1, 0, 0), DURER_HIT, 9, f->bite);
    cast_at(f, tv3(-10, 0, 50), tv3(1, 0, 0), DURER_HIT, 1, f->bite);
    assert_int_equal(f->c.allocs, before);
}

/* Without memory, the long lists cannot be built: a miss, and no leak. */
static void test_out_of_memory(void **state)
{
    fixture *f = (fixture *)*state;
    durer_ray r = tray(tv3(100, 100, 0), tv3(-1, 0, 0));
    durer_hit h;
    f->c.fail = 1;
    assert_int_equal(durer_cast(f->s, &r, &h), DURER_MISS);
    assert_int_equal(durer_occluded(f->s, &r), DURER_MISS);
    /* Short lists need no memory. */
    cast_at(f, tv3(-5, 0, 0), tv3(1, 0, 0), DURER_HIT, 4, f->csg);
    f->c.fail = 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_long_lists, setup, teardown),
        cmocka_unit_test_setup_teardown(test_culled_child, setup, teardown),
        cmocka_unit_test_setup_teardown(test_out_of_memory, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
