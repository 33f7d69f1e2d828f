/* The replaceable allocator: every byte a scene takes comes back, the
 * scene's own count matches the allocator's, and an allocator that fails
 * at any point gives a clean error, never a crash or a leak. */
#include "accel_scenes.h"
#include "internals.h"
#include "testutil.h"

#include <pthread.h>
#include <stdlib.h>

typedef struct pool {
    long live_blocks;
    size_t live_bytes;
    long calls;
    long fail_at; /* the call that fails (-1: never) */
    int size_mismatch;
    pthread_mutex_t *lock; /* set when builds on threads call at once */
} pool;

static void pool_lock(pool *p, int on)
{
    if (p->lock) (void)(on ? pthread_mutex_lock(p->lock) : pthread_mutex_unlock(p->lock));
}

/* A header before each block records its size so that the sizes the
 * library passes back to realloc and free can be checked. */
typedef union header {
    size_t size;
    long double ld;
    void *p;
    long long ll;
} header;

static void *p_alloc(void *user, size_t size)
{
    pool *p = (pool *)user;
    header *h = NULL;
    pool_lock(p, 1);
    if (!(p->fail_at >= 0 && p->calls++ == p->fail_at)) h = (header *)malloc(sizeof *h + size);
    if (h) {
        h->size = size;
        p->live_blocks++;
        p->live_bytes += size;
    }
    pool_lock(p, 0);
    return h ? h + 1 : NULL;
}

static void *p_realloc(void *user, void *ptr, size_t old_size, size_t new_size)
{
    pool *p = (pool *)user;
    header *h = (header *)ptr - 1, *n = NULL;
    pool_lock(p, 1);
    if (h->size != old_size) p->size_mismatch = 1;
    if (!(p->fail_at >= 0 && p->calls++ == p->fail_at)) n = (header *)realloc(h, sizeof *n + new_size);
    if (n) {
        n->size = new_size;
        p->live_bytes += new_size - old_size;
    }
    pool_lock(p, 0);
    return n ? n + 1 : NULL;
}

static void p_free(void *user, void *ptr, size_t size)
{
    pool *p = (pool *)user;
    header *h = (header *)ptr - 1;
    pool_lock(p, 1);
    if (h->size != size) p->size_mismatch = 1;
    p->live_blocks--;
    p->live_bytes -= size;
    pool_lock(p, 0);
    free(h);
}

static durer_allocator make_allocator(pool *p)
{
    durer_allocator a;
    a.alloc = p_alloc;
    a.realloc = p_realloc;
    a.free = p_free;
    a.user = p;
    return a;
}

/* Build, commit, cast and render a scene of every kind through `a`, under
 * a transform method (WORLD_SPACE copies the instance's polygon and mesh).
 * Returns the first failing status, or DURER_OK. */
static durer_status exercise(const durer_allocator *a, pool *p, int check_memory, int method)
{
    static const uint32_t idx[] = {0, 1, 2, 0, 2, 3};
    durer_vec3 v[4];
    double m[16];
    durer_scene *s;
    durer_material mat;
    uint32_t g, mid;
    durer_status st;
    durer_ray r = tray(tv3(0, 0, 5), tv3(0, 0, -1));
    durer_hit h;
    int k;
    v[0] = tv3(-1, -1, 0);
    v[1] = tv3(1, -1, 0);
    v[2] = tv3(1, 1, 0);
    v[3] = tv3(-1, 1, 0);
    tidentity(m);
    m[3] = 4;
    memset(&mat, 0, sizeof mat);
    mat.diffuse = tcol(1, 1, 1);
    if ((st = durer_scene_create_with(a, &s)) != DURER_OK) return st;
    st = durer_scene_set_option(s, DURER_OPTION_TRANSFORM_METHOD, method);
    for (k = 0; k < 40 && st == DURER_OK; k++) /* enough to grow every array */
        st = durer_scene_add_material(s, &mat, &mid);
    if (!st) st = durer_scene_add_group(s, &g);
    for (k = 0; k < 20 && st == DURER_OK; k++)
        st = durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(k, 0, 0), 0.5, mid, NULL);
    if (!st) st = durer_scene_add_polygon(s, g, v, 4, mid, NULL);
    if (!st) st = durer_scene_add_mesh(s, g, v, 4, idx, 2, mid, NULL);
    if (!st) st = durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, NULL);
    if (!st) st = durer_scene_add_point_light(s, tv3(0, 5, 5), tcol(1, 1, 1), 1, 0, 0, NULL);
    if (!st) st = durer_scene_commit(s);
    if (!st) {
        float rgb[3 * 8 * 8];
        durer_framebuffer fb;
        memset(&fb, 0, sizeof fb);
        fb.width = fb.height = 8;
        fb.color = rgb;
        assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
        {
            durer_camera c;
            memset(&c, 0, sizeof c);
            c.kind = DURER_CAMERA_PERSPECTIVE;
            c.position = tv3(0, 0, 10);
            c.direction = tv3(0, 0, -1);
            c.up = tv3(0, 1, 0);
            c.fov_degrees = 60;
            st = durer_render(s, &c, NULL, &fb);
        }
    }
    if (check_memory) assert_int_equal(durer_scene_memory(s), p->live_bytes);
    if (st) assert_true(strlen(durer_scene_error(s)) > 0 || st == DURER_ERROR_OUT_OF_MEMORY);
    /* What can do without an allocation (the BVH's tight copy) says nothing. */
    if (st == DURER_OK) assert_string_equal(durer_scene_error(s), "");
    durer_scene_free(s);
    return st;
}

static void test_everything_returned(void **state)
{
    int method;
    (void)state;
    for (method = 0; method < DURER_TRANSFORM_METHOD_COUNT; method++) {
        pool p;
        durer_allocator a;
        memset(&p, 0, sizeof p);
        p.fail_at = -1;
        a = make_allocator(&p);
        assert_int_equal(exercise(&a, &p, 1, method), DURER_OK);
        assert_int_equal(p.live_blocks, 0);
        assert_int_equal(p.live_bytes, 0);
        assert_false(p.size_mismatch);
    }
}

/* Fail the 1st, 2nd, ... allocation in turn until the whole run succeeds,
 * under Option 2 (unnormalized) and Option 1 (world space). */
static void fail_everywhere(int method)
{
    long k;
    int succeeded = 0;
    for (k = 0; k < 10000 && !succeeded; k++) {
        pool p;
        durer_allocator a;
        durer_status st;
        memset(&p, 0, sizeof p);
        p.fail_at = k;
        a = make_allocator(&p);
        st = exercise(&a, &p, 0, method);
        assert_true(st == DURER_OK || st == DURER_ERROR_OUT_OF_MEMORY);
        assert_int_equal(p.live_blocks, 0);
        assert_false(p.size_mismatch);
        succeeded = st == DURER_OK && p.calls <= k;
    }
    assert_true(succeeded);
    assert_true(k > 5);
}

static void test_failure_at_every_allocation(void **state)
{
    (void)state;
    fail_everywhere(DURER_TRANSFORM_UNNORMALIZED);
    fail_everywhere(DURER_TRANSFORM_WORLD_SPACE);
}

/* A BVH build on 2 threads over enough boxes for subtrees built at once
 * (some outgrowing their rooms in the node block: leaves of one box, many
 * boxes equal), failed at every allocation in turn, the subtrees' own
 * included: a clean error and nothing kept.  Which call a thread makes
 * first varies, so each run is checked, not the order. */
static void test_failure_at_every_allocation_on_threads(void **state)
{
    size_t n = 3 * DR_BVH_CHUNKED / 2, i;
    durer_box *boxes = (durer_box *)malloc(n * sizeof *boxes);
    pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
    rng r;
    long k;
    int succeeded = 0;
    (void)state;
    assert_non_null(boxes);
    r.s = 99;
    for (i = 0; i < n; i++) {
        double size = rnd_in(&r, 0, 0.1);
        durer_vec3 c = i % 5 == 0 ? tv3(1, 2, 3) : tv3(rnd_in(&r, -100, 100), rnd_in(&r, -10, 10), rnd(&r));
        boxes[i].min = tv3(c.x - size, c.y - size, c.z - size);
        boxes[i].max = tv3(c.x + size, c.y + size, c.z + size);
    }
    for (k = 0; k < 10000 && !succeeded; k++) {
        pool p;
        durer_allocator a;
        durer_scene *s;
        dr_bvh tree;
        durer_status st;
        memset(&p, 0, sizeof p);
        p.fail_at = -1;
        p.lock = &lock;
        a = make_allocator(&p);
        assert_int_equal(durer_scene_create_with(&a, &s), DURER_OK);
        assert_int_equal(durer_scene_set_build_threads(s, 2), DURER_OK);
        p.calls = 0;
        p.fail_at = k;
        st = dr_bvh_build(s, boxes, n, 1, &tree);
        assert_true(st == DURER_OK || st == DURER_ERROR_OUT_OF_MEMORY);
        if (st == DURER_OK) dr_bvh_release(s, &tree);
        else assert_non_null(strstr(durer_scene_error(s), "memory"));
        succeeded = st == DURER_OK && p.calls <= k;
        durer_scene_free(s);
        assert_int_equal(p.live_blocks, 0);
        assert_int_equal(p.live_bytes, 0);
        assert_false(p.size_mismatch);
    }
    assert_true(succeeded);
    assert_true(k > 5);
    free(boxes);
}

static void test_bad_allocator(void **state)
{
    durer_allocator a;
    durer_scene *s = (durer_scene *)&a;
    (void)state;
    memset(&a, 0, sizeof a);
    assert_int_equal(durer_scene_create_with(&a, &s), DURER_ERROR_INVALID_ARGUMENT);
    assert_null(s);
    assert_int_equal(durer_scene_create_with(NULL, NULL), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_create_with(NULL, &s), DURER_OK);
    durer_scene_free(s);
}

/* count * size that wraps: SIZE_MAX / 24 + 1 elements of 24 bytes (a mesh's
 * vertex copy) is 2^N + 8 bytes for a 32- or a 64-bit size_t, so an
 * unchecked product asks for 8 bytes and the copy overruns them.  The
 * allocator must not be asked at all. */
static void test_wrapping_array_size_is_refused(void **state)
{
    pool p = {0, 0, 0, -1, 0, NULL};
    durer_allocator a = {p_alloc, p_realloc, p_free, &p};
    durer_scene *s;
    long before;
    (void)state;
    assert_int_equal(durer_scene_create_with(&a, &s), DURER_OK);
    before = p.live_blocks;
    assert_true((size_t)((size_t)-1 / 24 + 1) * 24 == 8);
    assert_null(dr_alloc_array(s, (size_t)-1 / 24 + 1, 24));
    assert_non_null(strstr(durer_scene_error(s), "overflows"));
    assert_int_equal(p.live_blocks, before);
    durer_scene_free(s);
    assert_int_equal(p.live_blocks, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_everything_returned),
        cmocka_unit_test(test_failure_at_every_allocation),
        cmocka_unit_test(test_failure_at_every_allocation_on_threads),
        cmocka_unit_test(test_bad_allocator),
        cmocka_unit_test(test_wrapping_array_size_is_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
