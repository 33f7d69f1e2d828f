/* test_bvh_build.c -- the BVH build is the same for any thread count: the
 * node arrays and leaf order of builds on 1, 2, 3 and 8 threads are equal
 * byte for byte (meshes and box sets both below and above the size where
 * tasks are split in chunks over threads), every tree holds each item once
 * in a leaf whose box holds the item's box, and committed scenes built on
 * different thread counts cast brute force's answers; and each split of a
 * large task, in place or chunked over threads, parts its items exactly by
 * the split's bin.  Plus the option's bad values. */
#include "accel_scenes.h"
#include "internals.h"

static const int thread_counts[] = {1, 2, 3, 8};
#define THREAD_COUNTS ((int)(sizeof thread_counts / sizeof thread_counts[0]))

/* A noisy n x n height field's vertices and indices (2 n^2 triangles). */
typedef struct field {
    double *v; /* xyz */
    uint32_t *idx;
    size_t nv, nt;
} field;

static field make_field(int n, uint64_t seed)
{
    field f;
    rng r;
    int i, j;
    size_t k = 0;
    r.s = seed * 0x9E3779B97F4A7C15ull + 1;
    f.nv = (size_t)(n + 1) * (n + 1);
    f.nt = (size_t)2 * n * n;
    f.v = (double *)malloc(3 * f.nv * sizeof *f.v);
    f.idx = (uint32_t *)malloc(3 * f.nt * sizeof *f.idx);
    assert_non_null(f.v);
    assert_non_null(f.idx);
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++) {
            double *p = f.v + 3 * ((size_t)j * (n + 1) + i);
            p[0] = (double)i / n;
            p[1] = (double)j / n;
            p[2] = 0.05 * sin(9.0 * i / n) + 0.01 * rnd(&r);
        }
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            uint32_t a = (uint32_t)(j * (n + 1) + i), b = a + 1, c = a + (uint32_t)(n + 1), d = c + 1;
            uint32_t t[6] = {a, b, d, a, d, c};
            memcpy(f.idx + k, t, sizeof t);
            k += 6;
        }
    return f;
}

static void free_field(field *f)
{
    free(f->v);
    free(f->idx);
}

/* The double box of item i: a given box, or triangle i's vertices. */
static durer_box item_box(const durer_box *boxes, const field *f, uint32_t i)
{
    durer_box b;
    int k;
    if (boxes) return boxes[i];
    b.min = b.max = tv3(f->v[3 * f->idx[3 * i]], f->v[3 * f->idx[3 * i] + 1], f->v[3 * f->idx[3 * i] + 2]);
    for (k = 1; k < 3; k++) {
        const double *p = f->v + 3 * f->idx[3 * i + k];
        b.min = tv3(fmin(b.min.x, p[0]), fmin(b.min.y, p[1]), fmin(b.min.z, p[2]));
        b.max = tv3(fmax(b.max.x, p[0]), fmax(b.max.y, p[1]), fmax(b.max.z, p[2]));
    }
    return b;
}

/* Child c of node q holds box b (float bounds are rounded outward). */
static void expect_holds(const dr_bvh_node *q, int c, durer_box b)
{
    assert_true(q->b[0][c] <= b.min.x && q->b[1][c] <= b.min.y && q->b[2][c] <= b.min.z);
    assert_true(q->b[3][c] >= b.max.x && q->b[4][c] >= b.max.y && q->b[5][c] >= b.max.z);
}

/* Every item in exactly one leaf, inside its leaf's box; every inner
 * child's box holds its node's boxes; every node reached once. */
static void expect_sound(const dr_bvh *t, const durer_box *boxes, const field *f, size_t n)
{
    unsigned char *seen = (unsigned char *)calloc(n, 1), *reached = (unsigned char *)calloc(t->node_count, 1);
    size_t k, items = 0;
    assert_non_null(seen);
    assert_non_null(reached);
    assert_int_equal(t->item_count, n);
    reached[0] = 1;
    for (k = 0; k < t->node_count; k++) {
        const dr_bvh_node *q = &t->nodes[k];
        int c;
        for (c = 0; c < DR_BVH_WIDTH; c++) {
            uint32_t i;
            if (q->ref[c] == DR_BVH_EMPTY) continue;
            if (q->count[c] == 0) { /* inner: children come after their parent */
                const dr_bvh_node *kid = &t->nodes[q->ref[c]];
                int g;
                assert_true(q->ref[c] > k && q->ref[c] < t->node_count && !reached[q->ref[c]]);
                reached[q->ref[c]] = 1;
                for (g = 0; g < DR_BVH_WIDTH; g++) {
                    durer_box b;
                    if (kid->ref[g] == DR_BVH_EMPTY) continue;
                    b.min = tv3(kid->b[0][g], kid->b[1][g], kid->b[2][g]);
                    b.max = tv3(kid->b[3][g], kid->b[4][g], kid->b[5][g]);
                    expect_holds(q, c, b);
                }
                continue;
            }
            assert_true((size_t)q->ref[c] + q->count[c] <= n);
            for (i = q->ref[c]; i < q->ref[c] + q->count[c]; i++) {
                uint32_t item = t->items[i];
                assert_true(item < n && !seen[item]);
                seen[item] = 1;
                items++;
                expect_holds(q, c, item_box(boxes, f, item));
            }
        }
    }
    for (k = 0; k < t->node_count; k++) assert_true(reached[k]);
    assert_int_equal(items, n);
    free(seen);
    free(reached);
}

/* Builds on every thread count equal the one-thread build, byte for byte,
 * at the given DURER_OPTION_BVH_QUALITY. */
static void expect_same_trees(const durer_box *boxes, const field *f, size_t n, int max_leaf, int quality)
{
    dr_bvh trees[THREAD_COUNTS];
    durer_scene *s[THREAD_COUNTS];
    int k;
    for (k = 0; k < THREAD_COUNTS; k++) {
        s[k] = durer_scene_create();
        assert_non_null(s[k]);
        assert_int_equal(durer_scene_set_build_threads(s[k], thread_counts[k]), DURER_OK);
        assert_int_equal(durer_scene_set_option(s[k], DURER_OPTION_BVH_QUALITY, quality), DURER_OK);
        if (boxes) assert_int_equal(dr_bvh_build(s[k], boxes, n, max_leaf, &trees[k]), DURER_OK);
        else assert_int_equal(dr_bvh_build_triangles(s[k], f->v, 3, f->idx, n, max_leaf, &trees[k]), DURER_OK);
    }
    expect_sound(&trees[0], boxes, f, n);
    for (k = 1; k < THREAD_COUNTS; k++) {
        assert_int_equal(trees[k].node_count, trees[0].node_count);
        assert_int_equal(trees[k].item_count, trees[0].item_count);
        assert_memory_equal(trees[k].nodes, trees[0].nodes, trees[0].node_count * sizeof *trees[0].nodes);
        assert_memory_equal(trees[k].items, trees[0].items, trees[0].item_count * sizeof *trees[0].items);
    }
    for (k = 0; k < THREAD_COUNTS; k++) {
        dr_bvh_release(s[k], &trees[k]);
        durer_scene_free(s[k]);
    }
}

static void test_mesh_trees_equal_for_any_thread_count(void **state)
{
    static const int sides[] = {3, 40, 120, 330}; /* 18 .. 217800 triangles: the last is chunked */
    size_t k;
    int quality;
    (void)state;
    for (quality = 0; quality < DURER_BVH_QUALITY_COUNT; quality++)
        for (k = 0; k < sizeof sides / sizeof sides[0]; k++) {
            field f = make_field(sides[k], k + 1);
            expect_same_trees(NULL, &f, f.nt, 4, quality);
            free_field(&f);
        }
}

/* n boxes, as the group level builds over members: random sizes, many
 * crowded together and many equal (so some tasks halve by count). */
static durer_box *random_boxes(size_t n, uint64_t seed)
{
    durer_box *boxes = (durer_box *)malloc(n * sizeof *boxes);
    rng r;
    size_t i;
    assert_non_null(boxes);
    r.s = seed;
    for (i = 0; i < n; i++) {
        double size = rnd(&r) < 0.1 ? rnd_in(&r, 1, 50) : rnd_in(&r, 0, 0.1);
        durer_vec3 c = i % 5 == 0 ? tv3(1, 2, 3) : tv3(rnd_in(&r, -100, 100), rnd_in(&r, -10, 10), rnd(&r));
        boxes[i].min = tv3(c.x - size, c.y - size, c.z - size);
        boxes[i].max = tv3(c.x + size, c.y + 2 * size, c.z + size);
    }
    return boxes;
}


/* Boxes, as the group level builds over members. */
static void test_box_trees_equal_for_any_thread_count(void **state)
{
    static const size_t counts[] = {1, 9, 5000, 3 * DR_BVH_CHUNKED / 2};
    size_t k;
    (void)state;
    for (k = 0; k < sizeof counts / sizeof counts[0]; k++) {
        durer_box *boxes = random_boxes(counts[k], 77 + k);
        expect_same_trees(boxes, NULL, counts[k], 1, DURER_BVH_QUALITY_DEFAULT);
        free(boxes);
    }
}

#ifndef DR_BVH_BINS
#define DR_BVH_BINS 8 /* build.c's */
#endif
#define HIGH_BINS 32 /* DURER_BVH_QUALITY_HIGH's, as durer.h states it */

static int bins_of_quality(int quality) { return quality == DURER_BVH_QUALITY_HIGH ? HIGH_BINS : DR_BVH_BINS; }

/* The bin of box b on axis a in task t's binning (Wald 2007, as
 * docs/performance.md states it): the doubled centroid's offset from the
 * task's least one, scaled so that the extent spans just under nb bins,
 * clamped to [0, nb - 1] and truncated. */
static int bin_of(const dr_bvh_task *t, const dr_fbox *b, int a, int nb)
{
    float scale = (float)nb * (1.0f - FLT_EPSILON) / (t->centroids.hi[a] - t->centroids.lo[a]);
    float f = (b->lo[a] + b->hi[a] - t->centroids.lo[a]) * scale;
    return f >= (float)(nb - 1) ? nb - 1 : f > 0 ? (int)f : 0;
}

/* Child c of split task t (items [begin, end) of bd's buffer c->buffer):
 * each item's box is its own (ids[i]'s, rounded outward), on the split's
 * side of the bin, and the child's bounds and centroid bounds are its
 * items' exactly. */
static void expect_child(const dr_bvh_builder *bd, const durer_box *boxes, const dr_bvh_task *t,
                         const dr_bvh_task *c, int left, int nb)
{
    dr_fbox bounds, centroids;
    uint32_t i;
    int k;
    for (k = 0; k < 3; k++) {
        bounds.lo[k] = centroids.lo[k] = FLT_MAX;
        bounds.hi[k] = centroids.hi[k] = -FLT_MAX;
    }
    for (i = c->begin; i < c->end; i++) {
        const dr_fbox *b = &bd->boxes[c->buffer][i].b;
        const durer_box *d = &boxes[bd->ids[i]];
        const double lo[3] = {d->min.x, d->min.y, d->min.z}, hi[3] = {d->max.x, d->max.y, d->max.z};
        for (k = 0; k < 3; k++) {
            assert_true(b->lo[k] == dr_float_below(lo[k]) && b->hi[k] == dr_float_above(hi[k]));
            bounds.lo[k] = fminf(bounds.lo[k], b->lo[k]);
            bounds.hi[k] = fmaxf(bounds.hi[k], b->hi[k]);
            centroids.lo[k] = fminf(centroids.lo[k], b->lo[k] + b->hi[k]);
            centroids.hi[k] = fmaxf(centroids.hi[k], b->lo[k] + b->hi[k]);
        }
        assert_int_equal(bin_of(t, b, t->s.axis, nb) < t->s.bin, left);
    }
    for (k = 0; k < 3; k++) {
        assert_true(c->bounds.lo[k] == bounds.lo[k] && c->bounds.hi[k] == bounds.hi[k]);
        assert_true(c->centroids.lo[k] == centroids.lo[k] && c->centroids.hi[k] == centroids.hi[k]);
    }
}

static float half_area(const dr_fbox *b)
{
    float dx = b->hi[0] - b->lo[0], dy = b->hi[1] - b->lo[1], dz = b->hi[2] - b->lo[2];
    return dx * dy + dy * dz + dz * dx;
}

/* Task t's split is the SAH's best over every boundary of nb bins of every
 * axis (the first of equal costs), each side's box the union of its items'
 * boxes: brute force, no bins. */
static void expect_best_split(const dr_bvh_builder *bd, const dr_bvh_task *t, int nb)
{
    const dr_bvh_item *items = bd->boxes[t->buffer];
    float best = FLT_MAX;
    int axis = -1, bin = 0, k, b, j;
    for (k = 0; k < 3; k++) {
        if (!(t->centroids.hi[k] > t->centroids.lo[k])) continue;
        for (b = 1; b < nb; b++) {
            dr_fbox side[2];
            uint32_t n[2] = {0, 0}, i;
            float raw;
            for (j = 0; j < 2; j++) {
                int c;
                for (c = 0; c < 3; c++) {
                    side[j].lo[c] = FLT_MAX;
                    side[j].hi[c] = -FLT_MAX;
                }
            }
            for (i = t->begin; i < t->end; i++) {
                const dr_fbox *x = &items[i].b;
                int right = bin_of(t, x, k, nb) >= b, c;
                n[right]++;
                for (c = 0; c < 3; c++) {
                    side[right].lo[c] = fminf(side[right].lo[c], x->lo[c]);
                    side[right].hi[c] = fmaxf(side[right].hi[c], x->hi[c]);
                }
            }
            if (n[0] == 0 || n[1] == 0) continue;
            raw = half_area(&side[0]) * (float)n[0] + half_area(&side[1]) * (float)n[1];
            if (raw < best) {
                best = raw;
                axis = k;
                bin = b;
            }
        }
    }
    assert_int_equal(t->s.axis, axis);
    assert_int_equal(t->s.bin, bin);
}

/* Splits of large tasks, in place and chunked (whose children move to the
 * builder's other buffer, and back at the next chunked level), down the
 * larger child: each is the SAH's best over its quality's bins (brute
 * force), keeps the task's items, a permutation of its ids, and parts them
 * exactly by its bin; both qualities. */
static void test_splits_follow_the_bins(void **state)
{
    static const size_t counts[] = {5000, 5 * DR_BVH_CHUNKED / 2};
    size_t q;
    (void)state;
    for (q = 0; q < 2 * sizeof counts / sizeof counts[0]; q++) {
        size_t k = q % (sizeof counts / sizeof counts[0]);
        int quality = (int)(q / (sizeof counts / sizeof counts[0])), nb = bins_of_quality(quality);
        durer_box *boxes = random_boxes(counts[k], 5 + k);
        uint32_t *ids = (uint32_t *)malloc(counts[k] * sizeof *ids);
        unsigned char *seen = (unsigned char *)calloc(counts[k], 1);
        durer_scene *s = durer_scene_create();
        dr_bvh_builder bd;
        dr_bvh_task t, left, right;
        int level, chunked = 0;
        assert_non_null(ids);
        assert_non_null(seen);
        assert_int_equal(durer_scene_set_option(s, DURER_OPTION_BVH_QUALITY, quality), DURER_OK);
        assert_int_equal(dr_bvh_builder_init(s, &bd, boxes, NULL, 0, NULL, counts[k], 1, 2, ids), DURER_OK);
        t = bd.root;
        for (level = 0; level < 6 && t.s.axis >= 0 && t.end - t.begin >= (uint32_t)nb; level++) {
            uint32_t i;
            chunked += t.end - t.begin >= DR_BVH_CHUNKED;
            expect_best_split(&bd, &t, nb);
            dr_bvh_split_task(&bd, &t, &left, &right);
            assert_true(left.begin == t.begin && left.end == right.begin && right.end == t.end);
            assert_true(left.begin < left.end && right.begin < right.end);
            assert_int_equal(left.buffer, right.buffer);
            for (i = t.begin; i < t.end; i++) {
                assert_true(ids[i] < counts[k] && seen[ids[i]] == level);
                seen[ids[i]]++;
            }
            expect_child(&bd, boxes, &t, &left, 1, nb);
            expect_child(&bd, boxes, &t, &right, 0, nb);
            t = left.end - left.begin >= right.end - right.begin ? left : right;
        }
        assert_true(level >= 3);
        if (counts[k] >= DR_BVH_CHUNKED) assert_true(chunked >= 2); /* there and back */
        dr_bvh_builder_free(s, &bd);
        durer_scene_free(s);
        free(seen);
        free(ids);
        free(boxes);
    }
}

/* What 32 bins part and 8 cannot: 20 small cubes at x = 0, 2 slabs thin in x
 * but 200 wide in y and z at x = 0.05 L, one small cube at x = L, every
 * centroid at y = z = 0 (so x alone is binned).  8 bins put the cubes and
 * the slabs in bin 0, and the best split leaves the far cube alone: left
 * 22 items.  32 bins put the slabs in bin 1 (0.05 x 32 = 1.6), and parting
 * the 20 cubes from the slabs costs far less (SAH: 20 small boxes plus 3 in
 * the slabs' box, 3 x (200 x 200 + 2 x 200 L), against 22 in the slabs'
 * box, 22 x 200 x 200): left 20. */
static void test_high_quality_parts_what_8_bins_cannot(void **state)
{
    enum { CUBES = 20, SLABS = 2, N = CUBES + SLABS + 1 };
    const double far = 10;
    durer_box boxes[N];
    uint32_t ids[N];
    int quality, i;
    (void)state;
    for (i = 0; i < N; i++) {
        int slab = i >= CUBES && i < CUBES + SLABS;
        double x = i < CUBES ? 0 : slab ? 0.05 * far : far, half_x = slab ? 0.001 : 0.01, half_yz = slab ? 100 : 0.01;
        boxes[i].min = tv3(x - half_x, -half_yz, -half_yz);
        boxes[i].max = tv3(x + half_x, half_yz, half_yz);
    }
    for (quality = 0; quality < DURER_BVH_QUALITY_COUNT; quality++) {
        durer_scene *s = durer_scene_create();
        dr_bvh_builder bd;
        dr_bvh_task left, right;
        assert_non_null(s);
        assert_int_equal(durer_scene_set_option(s, DURER_OPTION_BVH_QUALITY, quality), DURER_OK);
        assert_int_equal(dr_bvh_builder_init(s, &bd, boxes, NULL, 0, NULL, N, 1, 1, ids), DURER_OK);
        assert_int_equal(bd.root.s.axis, 0);
        dr_bvh_split_task(&bd, &bd.root, &left, &right);
        assert_int_equal(left.end - left.begin, quality == DURER_BVH_QUALITY_HIGH ? CUBES : CUBES + SLABS);
        for (i = (int)left.begin; i < (int)left.end; i++)
            assert_true(quality == DURER_BVH_QUALITY_HIGH ? ids[i] < CUBES : ids[i] < CUBES + SLABS);
        dr_bvh_builder_free(s, &bd);
        durer_scene_free(s);
    }
}

/* A committed mesh of 2 x 200^2 triangles, built on 1 and on 3 threads,
 * casts brute force's answers. */
static void big_field(durer_scene *s, uint64_t seed) { add_height_field(s, DURER_ROOT_GROUP, 200, 10, 0.5, seed); }

static void test_casts_agree_for_any_thread_count(void **state)
{
    durer_scene *sc[3];
    rng r;
    int k, hits = 0;
    (void)state;
    sc[0] = durer_scene_create();
    assert_int_equal(durer_scene_set_option(sc[0], DURER_OPTION_ACCEL, DURER_ACCEL_NONE), DURER_OK);
    for (k = 1; k < 3; k++) {
        sc[k] = durer_scene_create();
        assert_int_equal(durer_scene_set_option(sc[k], DURER_OPTION_ACCEL, DURER_ACCEL_BVH), DURER_OK);
        assert_int_equal(durer_scene_set_build_threads(sc[k], k == 1 ? 1 : 3), DURER_OK);
    }
    for (k = 0; k < 3; k++) {
        big_field(sc[k], 5);
        assert_int_equal(durer_scene_commit(sc[k]), DURER_OK);
    }
    r.s = 99;
    for (k = 0; k < 300; k++) {
        /* one draw per statement: argument order is the compiler's */
        double ox = rnd_in(&r, -2, 12), oy = rnd_in(&r, -2, 12), oz = rnd_in(&r, 1, 5);
        double tx = rnd_in(&r, 0, 10), ty = rnd_in(&r, 0, 10);
        durer_ray ray = tray(tv3(ox, oy, oz), tv3(tx - ox, ty - oy, -oz));
        durer_hit h[3];
        int res[3], j;
        memset(h, 0, sizeof h); /* the padding after front_face too */
        for (j = 0; j < 3; j++) res[j] = durer_cast(sc[j], &ray, &h[j]);
        for (j = 1; j < 3; j++) {
            assert_int_equal(res[j], res[0]);
            if (res[0] == DURER_HIT) assert_memory_equal(&h[j], &h[0], sizeof h[0]);
        }
        hits += res[0] == DURER_HIT;
    }
    assert_true(hits > 100);
    for (k = 0; k < 3; k++) durer_scene_free(sc[k]);
}

static void test_bad_thread_counts(void **state)
{
    durer_scene *s = durer_scene_create();
    (void)state;
    assert_int_equal(durer_scene_set_build_threads(NULL, 1), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_set_build_threads(s, -1), DURER_ERROR_INVALID_ARGUMENT);
    assert_non_null(strstr(durer_scene_error(s), "durer_scene_set_build_threads"));
    assert_int_equal(durer_scene_set_build_threads(s, DURER_MAX_BUILD_THREADS + 1), DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_set_build_threads(s, 0), DURER_OK);
    assert_int_equal(durer_scene_set_build_threads(s, DURER_MAX_BUILD_THREADS), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(durer_scene_set_build_threads(s, 2), DURER_ERROR_COMMITTED);
    durer_scene_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mesh_trees_equal_for_any_thread_count),
        cmocka_unit_test(test_box_trees_equal_for_any_thread_count),
        cmocka_unit_test(test_splits_follow_the_bins),
        cmocka_unit_test(test_high_quality_parts_what_8_bins_cannot),
        cmocka_unit_test(test_casts_agree_for_any_thread_count),
        cmocka_unit_test(test_bad_thread_counts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
