/* test_bvh_walk.c -- the order of the BVH walk (bvh.h, walk.h), which the
 * hits never show (every structure equals brute force whatever order leaves
 * come in) but the work does: the sort keys order as the floats they hold,
 * the sorting network sorts every input (the 0-1 principle, and random keys
 * against qsort), a node's children come nearest first, and a pushed child
 * whose entry lies beyond a lowered tmax is never yielded (by the default
 * walk and the AVX2 ones); and the AVX2 set-up of a ray's box test gives the
 * scalar one's values to the bit (those the AVX2 walk reads), its node test
 * the SSE one's mask and entry t, its sort in registers qsort's order. */
#include "accel_scenes.h"
#include "internals.h"

static int by_value(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return x < y ? -1 : x > y;
}

static void test_keys_order_as_floats(void **state)
{
    /* each more than 8 ulps from the next, so keys must order as they do */
    static const float t[] = {-INFINITY, -3e38f, -1, -0x1p-126f, -0x1p-146f, 0.0f,       0x1p-146f,
                              0x1p-126f, 0.5f,   1,  1.000001f,  3e38f,      INFINITY};
    const int n = (int)(sizeof t / sizeof t[0]);
    int i, j, a, b;
    (void)state;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            for (a = 0; a < 8; a++)
                for (b = 0; b < 8; b++) {
                    uint32_t ki = dr_bvh_key(t[i], a), kj = dr_bvh_key(t[j], b);
                    if (i < j) assert_true(ki < kj);
                    if (i == j) assert_true((ki < kj) == (a < b));
                    assert_int_equal((int)(ki & 7), a);
                }
    /* within 8 ulps keys tie on t, so the slot decides; -0 and +0 as well */
    assert_true(dr_bvh_key(1.0000001f, 0) < dr_bvh_key(1, 1));
    assert_true(dr_bvh_key(0.0f, 0) < dr_bvh_key(-0.0f, 1) || dr_bvh_key(-0.0f, 0) < dr_bvh_key(0.0f, 1));
}

/* Keys k[0..n-1] padded as the walk pads them, sorted, must be in order
 * with the padding last. */
static void check_sorted(const uint32_t *in, int n)
{
    uint32_t k[8], want[8];
    int i;
    for (i = 0; i < 8; i++) k[i] = want[i] = i < n ? in[i] : UINT32_MAX;
    qsort(want, (size_t)n, sizeof *want, by_value);
    dr_bvh_sort_keys(k, n);
    for (i = 0; i < 8; i++) assert_true(k[i] == want[i]);
}

static void test_network_sorts(void **state)
{
    uint32_t k[8];
    rng r = {12345};
    int n, bits, i, round;
    (void)state;
    for (n = 2; n <= 8; n++) {
        for (bits = 0; bits < 1 << n; bits++) { /* every 0-1 input: enough for a network (Knuth 5.3.4) */
            for (i = 0; i < n; i++) k[i] = (uint32_t)(bits >> i & 1);
            check_sorted(k, n);
        }
        for (round = 0; round < 2000; round++) {
            for (i = 0; i < n; i++) k[i] = dr_bvh_key((float)rnd_in(&r, -4, 4), i);
            check_sorted(k, n);
        }
    }
}

/* n unit cubes along x, centres 2, 4, ..., 2n, given in a shuffled order;
 * one item per leaf, so that they all sit in the root's slots. */
static void along_x(int n, durer_box *boxes)
{
    static const int order[8] = {5, 2, 7, 0, 3, 6, 1, 4};
    int i, k = 0;
    for (i = 0; i < 8; i++) {
        double x;
        if (order[i] >= n) continue;
        x = 2.0 * (order[i] + 1);
        boxes[k].min.x = x - 0.5;
        boxes[k].max.x = x + 0.5;
        boxes[k].min.y = boxes[k].min.z = -0.5;
        boxes[k].max.y = boxes[k].max.z = 0.5;
        k++;
    }
}

/* The walks to test: the default one, and the AVX2 ones of mesh BVHs
 * (bvh/mesh.c: three or more children sorted in registers and pushed at
 * once; for plain rays, and any ray). */
typedef int (*next_leaf_fn)(dr_bvh_walk *, const dr_box_ray *, float, uint32_t *, uint32_t *);
typedef void (*box_setup_fn)(dr_box_ray *, const dr_ray *, double, double);
#ifdef DR_BVH_AVX2
#define DR_WALK_NAME next_leaf_avx2
#define DR_WALK_BOX dr_box_hit_avx2
#define DR_WALK_ATTR DR_AVX2
#define DR_WALK_PUSH_SORTED dr_bvh_push_sorted_avx2
#include "accel/bvh/walk.h"
#define DR_WALK_NAME next_leaf_avx2_plain
#define DR_WALK_BOX dr_box_hit_avx2_plain
#define DR_WALK_ATTR DR_AVX2
#define DR_WALK_PLAIN 1
#define DR_WALK_PUSH_SORTED dr_bvh_push_sorted_avx2
#include "accel/bvh/walk.h"
DR_AVX2 static void setup_avx2(dr_box_ray *br, const dr_ray *r, double tmin, double magnitude)
{
    dr_box_ray_setup_avx2(br, r, tmin, magnitude);
}
#endif
static const struct walker {
    box_setup_fn setup;
    next_leaf_fn next;
    int avx2;
} walkers[] = {
    {dr_box_ray_setup_lanes, dr_bvh_next_leaf, 0},
#ifdef DR_BVH_AVX2
    {setup_avx2, next_leaf_avx2, 1},
    {setup_avx2, next_leaf_avx2_plain, 1},
#endif
};
static const struct walker *walker = walkers;

/* The walk from origin x = ox along dx (+1 or -1): the centres' x of the
 * leaves in the order they come; tmax falls to `lowered` after the first. */
static int walk_order(const dr_bvh *bvh, const durer_box *boxes, double ox, double dx, float lowered, double *xs)
{
    durer_vec3 o = {ox, 0.25, 0.125}, d = {dx, 0, 0};
    dr_ray r;
    dr_box_ray br;
    dr_bvh_walk w;
    uint32_t first, count;
    float tmax = INFINITY;
    int k = 0;
    dr_ray_setup(&r, o, d);
    walker->setup(&br, &r, 0, 20);
    dr_bvh_walk_init(&w, bvh);
    while (walker->next(&w, &br, tmax, &first, &count)) {
        assert_int_equal(count, 1);
        xs[k++] = (boxes[bvh->items[first]].min.x + boxes[bvh->items[first]].max.x) / 2;
        tmax = lowered;
    }
    return k;
}

/* Along the n cubes (2 to 8) from both ends: every one in order. */
static void nearest_first(int n, const dr_bvh *bvh, const durer_box *boxes)
{
    double xs[8];
    int i;
    assert_int_equal(bvh->node_count, 1); /* all in the root's slots */
    assert_int_equal(walk_order(bvh, boxes, 0, 1, INFINITY, xs), n);
    for (i = 0; i < n; i++) assert_true(xs[i] == 2.0 * (i + 1));
    assert_int_equal(walk_order(bvh, boxes, 2.0 * n + 2, -1, INFINITY, xs), n);
    for (i = 0; i < n; i++) assert_true(xs[i] == 2.0 * (n - i));
}

/* After the first leaf (entered at t = 1.5) the best hit is at t = 3: the
 * children waiting on the stack (entered at 3.5 and on) are dropped. */
static void beyond_tmax_dropped(int n, const dr_bvh *bvh, const durer_box *boxes)
{
    double xs[8];
    (void)n;
    assert_int_equal(walk_order(bvh, boxes, 0, 1, 3, xs), 1);
    assert_true(xs[0] == 2);
}

/* check(n, tree, boxes) on the trees over 2 to 8 cubes along x, by each
 * walk this machine runs. */
static void over_cubes(void (*check)(int, const dr_bvh *, const durer_box *))
{
    int n;
    for (walker = walkers; walker < walkers + sizeof walkers / sizeof *walkers; walker++)
        for (n = 2; n <= 8 && (!walker->avx2 || dr_bvh_avx2()); n++) {
            durer_scene *s = durer_scene_create();
            durer_box boxes[8];
            dr_bvh bvh;
            along_x(n, boxes);
            assert_int_equal(dr_bvh_build(s, boxes, (size_t)n, 1, &bvh), DURER_OK);
            check(n, &bvh, boxes);
            dr_bvh_release(s, &bvh);
            durer_scene_free(s);
        }
}

static void test_children_nearest_first(void **state)
{
    (void)state;
    over_cubes(nearest_first);
}

static void test_entries_beyond_tmax_dropped(void **state)
{
    (void)state;
    over_cubes(beyond_tmax_dropped);
}

#ifdef DR_BVH_AVX2
/* A component of an awkward kind: zeros of both signs, tiny and huge (past
 * the set-up's 2^+-64 scaling and past FLT_MAX), or an ordinary one. */
static double awkward(uint64_t *seed)
{
    static const double kinds[] = {0.0, -0.0, 1e-300, 1e-70, 1e-30, 1e-8, 1, 1e8, 1e30, 1e39, 1e70, 1e300};
    double x;
    *seed = *seed * 6364136223846793005ull + 1442695040888963407ull;
    x = kinds[(*seed >> 33) % (sizeof kinds / sizeof *kinds)] * (double)((*seed >> 11 & 0xFFFFF) + 1) / 0x1p19;
    return *seed >> 60 & 1 ? -x : x;
}

/* A box bound of an awkward kind, or +-inf (an unused slot's). */
static float awkward_bound(uint64_t *seed)
{
    *seed = *seed * 6364136223846793005ull + 1442695040888963407ull;
    switch (*seed >> 58) {
    case 0: return INFINITY;
    case 1: return -INFINITY;
    case 2: return 0.5f; /* on an ordinary origin's planes */
    case 3: return 0.0f;
    default: {
        double x = awkward(seed);
        return fabs(x) < FLT_MAX ? (float)x : (float)(x > 0 ? 1e30 : -1e30);
    }
    }
}

static int by_signed_value_down(const void *a, const void *b)
{
    int32_t x = *(const int32_t *)a, y = *(const int32_t *)b;
    return x > y ? -1 : x < y;
}

static void keys_avx2(const float *t, unsigned mask, uint32_t *keys) __attribute__((target("avx2")));
static void keys_avx2(const float *t, unsigned mask, uint32_t *keys)
{
    _mm256_storeu_si256((__m256i *)(void *)keys, dr_box_keys_avx2(t, mask));
}
static void sort8_avx2(uint32_t *k) __attribute__((target("avx2")));
static void sort8_avx2(uint32_t *k)
{
    _mm256_storeu_si256((__m256i *)(void *)k, dr_sort8_avx2(_mm256_loadu_si256((const __m256i *)(const void *)k)));
}
static int box_hit8(const float (*b)[DR_BVH_WIDTH], const dr_box_ray *br, float tmax, float *tnear, int general)
    __attribute__((target("avx2")));
static int box_hit8(const float (*b)[DR_BVH_WIDTH], const dr_box_ray *br, float tmax, float *tnear, int general)
{
    return dr_box_hit8(b, br, tmax, tnear, general);
}
static void setup_scalar_avx2(dr_box_ray *br, const dr_ray *r, double tmin, double magnitude)
    __attribute__((target("avx2")));
static void setup_scalar_avx2(dr_box_ray *br, const dr_ray *r, double tmin, double magnitude)
{
    dr_box_ray_setup(br, r, tmin, magnitude);
    dr_box_ray_lanes_avx2(br);
}
#endif

static void test_avx2_setup_equals_scalar(void **state)
{
#ifdef DR_BVH_AVX2
    static const double tmins[] = {0, 1e-9, 5, -1, -INFINITY};
    static const double magnitudes[] = {0, 1, 1e12};
    uint64_t seed = 5;
    int n, k;
    (void)state;
    if (!dr_bvh_avx2()) skip();
    for (n = 0; n < 200000; n++) {
        durer_vec3 o, d;
        dr_ray r;
        dr_box_ray a, b;
        double tmin = tmins[n % 5], magnitude = magnitudes[n / 5 % 3];
        o.x = awkward(&seed), o.y = awkward(&seed), o.z = awkward(&seed);
        if (n % 2) o.x = o.y = o.z = 0.5; /* ordinary origins too */
        d.x = awkward(&seed), d.y = awkward(&seed), d.z = awkward(&seed);
        if (d.x == 0 && d.y == 0 && d.z == 0) d.z = 1;
        dr_ray_setup(&r, o, d);
        memset(&a, 0x55, sizeof a);
        memset(&b, 0x55, sizeof b);
        setup_scalar_avx2(&a, &r, tmin, magnitude);
        setup_avx2(&b, &r, tmin, magnitude);
        /* what the AVX2 walk reads */
        assert_memory_equal(a.rn, b.rn, sizeof a.rn);
        assert_memory_equal(a.rf, b.rf, sizeof a.rf);
        assert_memory_equal(&a.tmin, &b.tmin, sizeof a.tmin);
        assert_memory_equal(&a.tscale, &b.tscale, sizeof a.tscale);
        assert_int_equal(a.general, b.general);
        assert_int_equal(a.unbounded, b.unbounded);
        for (k = 0; k < 4; k++) assert_memory_equal(a.v8[k], b.v8[k], sizeof a.v8[k]);
    }
#else
    (void)state;
    skip();
#endif
}

/* The AVX2 walk's keys of the children hit, sorted in registers, are
 * dr_bvh_key's of those lanes (their top bit flipped) in qsort's order
 * reversed, farthest first, INT32_MIN after them. */
static void test_avx2_keys_equal_scalar(void **state)
{
#ifdef DR_BVH_AVX2
    static const float special[] = {0.0f, -0.0f, INFINITY, -INFINITY, 0x1p-149f, -0x1p-149f, FLT_MAX, -FLT_MAX};
    uint64_t seed = 9;
    int n, i, hit;
    (void)state;
    if (!dr_bvh_avx2()) skip();
    for (n = 0; n < 100000; n++) {
        float t[8];
        uint32_t keys[8], want[8];
        unsigned mask = (unsigned)n % 256;
        for (i = 0; i < 8; i++) {
            uint32_t u;
            seed = seed * 6364136223846793005ull + 1442695040888963407ull;
            u = (uint32_t)(seed >> 32);
            memcpy(&t[i], &u, sizeof u);
            if (t[i] != t[i]) t[i] = special[u % 8]; /* never NaN */
            if (n % 3 == 0) t[i] = special[u % 8];   /* ties of t, so the slot decides */
        }
        for (i = hit = 0; i < 8; i++)
            if (mask >> i & 1) want[hit++] = dr_bvh_key(t[i], i);
        qsort(want, (size_t)hit, sizeof *want, by_value);
        keys_avx2(t, mask, keys);
        for (i = 0; i < hit; i++) assert_int_equal(keys[i] ^ 0x80000000u, want[hit - 1 - i]);
        for (; i < 8; i++) assert_int_equal(keys[i], 0x80000000u);
    }
#else
    (void)state;
    skip();
#endif
}

/* The bitonic network in registers sorts every input of eight (as signed
 * integers, decreasing): each 0-1 input (enough for a network, Knuth 5.3.4)
 * and random ones, against qsort. */
static void test_avx2_network_sorts(void **state)
{
#ifdef DR_BVH_AVX2
    uint32_t k[8], want[8];
    uint64_t seed = 3;
    int bits, i;
    (void)state;
    if (!dr_bvh_avx2()) skip();
    for (bits = 0; bits < 256 + 20000; bits++) {
        for (i = 0; i < 8; i++) {
            seed = seed * 6364136223846793005ull + 1442695040888963407ull;
            k[i] = want[i] = bits < 256 ? (uint32_t)(bits >> i & 1) : (uint32_t)(seed >> (bits % 2 ? 32 : 61));
        }
        qsort(want, 8, sizeof *want, by_signed_value_down);
        sort8_avx2(k);
        for (i = 0; i < 8; i++) assert_int_equal(k[i], want[i]);
    }
#else
    (void)state;
    skip();
#endif
}

/* The AVX2 node test (origin - plane times the negated inverse) gives the
 * SSE one's mask and entry t (by value: a zero's sign may differ), on
 * random nodes and awkward rays, plain and general. */
static void test_avx2_box_hit_equals_scalar(void **state)
{
#ifdef DR_BVH_AVX2
    static const double tmins[] = {0, 1e-9, 5, -1, -INFINITY};
    static const float tmaxs[] = {INFINITY, 1e30f, 3, 0.25f, 0};
    uint64_t seed = 11;
    int n, i, k, hits = 0;
    (void)state;
    if (!dr_bvh_avx2()) skip();
    for (n = 0; n < 100000; n++) {
        union {
            __m256 align; /* the node test's aligned loads */
            float b[6][DR_BVH_WIDTH];
        } node;
        float(*b)[DR_BVH_WIDTH] = node.b;
        float ta[DR_BVH_WIDTH], tb[DR_BVH_WIDTH], tmax = tmaxs[n / 5 % 5];
        durer_vec3 o, d;
        dr_ray r;
        dr_box_ray a, v;
        double tmin = tmins[n % 5];
        int ma, mb;
        for (k = 0; k < 6; k++)
            for (i = 0; i < DR_BVH_WIDTH; i++) b[k][i] = awkward_bound(&seed);
        o.x = awkward(&seed), o.y = awkward(&seed), o.z = awkward(&seed);
        if (n % 2) o.x = o.y = o.z = 0.5;
        d.x = awkward(&seed), d.y = awkward(&seed), d.z = awkward(&seed);
        if (d.x == 0 && d.y == 0 && d.z == 0) d.z = 1;
        dr_ray_setup(&r, o, d);
        dr_box_ray_setup_lanes(&a, &r, tmin, 1);
        setup_avx2(&v, &r, tmin, 1);
        ma = dr_box_hit(b, &a, tmax, ta);
        mb = box_hit8(b, &v, tmax, tb, v.general);
        hits += ma != 0;
        assert_int_equal(ma, mb);
        for (i = 0; i < DR_BVH_WIDTH; i++) assert_true(ta[i] == tb[i]);
        if (!v.general) { /* the plain walk's form */
            mb = box_hit8(b, &v, tmax, tb, 0);
            assert_int_equal(ma, mb);
            for (i = 0; i < DR_BVH_WIDTH; i++) assert_true(ta[i] == tb[i]);
        }
    }
    assert_true(hits > n / 10); /* hits enough to tell */
#else
    (void)state;
    skip();
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_keys_order_as_floats),
        cmocka_unit_test(test_network_sorts),
        cmocka_unit_test(test_children_nearest_first),
        cmocka_unit_test(test_entries_beyond_tmax_dropped),
        cmocka_unit_test(test_avx2_setup_equals_scalar),
        cmocka_unit_test(test_avx2_keys_equal_scalar),
        cmocka_unit_test(test_avx2_network_sorts),
        cmocka_unit_test(test_avx2_box_hit_equals_scalar),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
