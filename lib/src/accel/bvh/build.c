/* build.c -- binned SAH construction (Wald 2007), O(N log N), behind the
 * task interface of build.h.  At each task the item centroids are dropped
 * into bins along all three axes in one pass, the surface area heuristic
 * is swept over the bin boundaries, and the items are partitioned in
 * place; the partition also gathers both children's bounds and centroid
 * bounds, so no task needs a pass of its own. */
#include "vec.h"
#include "memory.h"
#include "accel/bvh/build.h"
#include "scene.h"

#include <float.h>
#include <string.h>

#define BINS 8
/* SAH costs relative to one item test. */
#define COST_NODE 3.0f
#define COST_ITEM 1.2f
/* Past this depth tasks are halved by count, so no walk exceeds
 * DR_BVH_MAX_DEPTH (pathological inputs only). */
#define SAH_DEPTH 48

typedef dr_fbox fbox;
typedef dr_bvh_split split;
typedef dr_bvh_task build_task;
typedef dr_bvh_item build_item;
typedef dr_bvh_builder builder;

/* --------------------------------------------------------------- boxes */

#ifdef DR_BVH_SSE
static void fbox_empty(fbox *b)
{
    _mm_storeu_ps(b->lo, _mm_set1_ps(FLT_MAX));
    _mm_storeu_ps(b->hi, _mm_set1_ps(-FLT_MAX));
}
static void fbox_grow(fbox *b, const fbox *p)
{
    _mm_storeu_ps(b->lo, _mm_min_ps(_mm_loadu_ps(p->lo), _mm_loadu_ps(b->lo)));
    _mm_storeu_ps(b->hi, _mm_max_ps(_mm_loadu_ps(p->hi), _mm_loadu_ps(b->hi)));
}
/* Grow b by the point lo + hi of box p (a doubled centroid). */
static void fbox_grow_centroid(fbox *b, const fbox *p)
{
    __m128 c = _mm_add_ps(_mm_loadu_ps(p->lo), _mm_loadu_ps(p->hi));
    _mm_storeu_ps(b->lo, _mm_min_ps(c, _mm_loadu_ps(b->lo)));
    _mm_storeu_ps(b->hi, _mm_max_ps(c, _mm_loadu_ps(b->hi)));
}
#else
static void fbox_empty(fbox *b)
{
    int k;
    for (k = 0; k < 4; k++) {
        b->lo[k] = FLT_MAX;
        b->hi[k] = -FLT_MAX;
    }
}
static void fbox_grow(fbox *b, const fbox *p)
{
    int k;
    for (k = 0; k < 4; k++) {
        b->lo[k] = p->lo[k] < b->lo[k] ? p->lo[k] : b->lo[k];
        b->hi[k] = p->hi[k] > b->hi[k] ? p->hi[k] : b->hi[k];
    }
}
static void fbox_grow_centroid(fbox *b, const fbox *p)
{
    int k;
    for (k = 0; k < 4; k++) {
        float c = p->lo[k] + p->hi[k];
        b->lo[k] = c < b->lo[k] ? c : b->lo[k];
        b->hi[k] = c > b->hi[k] ? c : b->hi[k];
    }
}
#endif

float dr_fbox_half_area(const fbox *b)
{
    float dx = b->hi[0] - b->lo[0], dy = b->hi[1] - b->lo[1], dz = b->hi[2] - b->lo[2];
    return dx * dy + dy * dz + dz * dx;
}

/* The float box that holds a double box (dr_float_below/above). */
static void fbox_outward(fbox *f, durer_vec3 lo, durer_vec3 hi)
{
    f->lo[0] = dr_float_below(lo.x);
    f->lo[1] = dr_float_below(lo.y);
    f->lo[2] = dr_float_below(lo.z);
    f->hi[0] = dr_float_above(hi.x);
    f->hi[1] = dr_float_above(hi.y);
    f->hi[2] = dr_float_above(hi.z);
    f->lo[3] = f->hi[3] = 0;
}

/* ------------------------------------------------------------- binning */

typedef struct bin {
    fbox b;
    uint32_t count;
} bin;

/* Bins per axis: fewer for small nodes, where the sweep would dominate. */
static int bins_for(uint32_t count) { return count >= BINS ? BINS : (count < 4 ? 4 : (int)count); }

/* The bin of each axis for a (doubled) centroid: (c - cmin) * scale,
 * clamped in float to [0, nb - 1] (a NaN, from boxes reaching FLT_MAX,
 * lands in the last bin), then truncated. */
typedef struct binner {
    float cmin[4], scale[4], top;
} binner;

static void binner_init(binner *bn, const fbox *centroids, int nb)
{
    int k;
    for (k = 0; k < 4; k++) {
        float extent = centroids->hi[k] - centroids->lo[k];
        bn->cmin[k] = centroids->lo[k];
        bn->scale[k] = k < 3 && extent > 0 ? (float)nb * (1.0f - FLT_EPSILON) / extent : 0;
    }
    bn->top = (float)(nb - 1);
}

#ifdef DR_BVH_SSE
static void bins_of(const binner *bn, const fbox *b, int out[4])
{
    __m128 f = _mm_mul_ps(_mm_sub_ps(_mm_add_ps(_mm_loadu_ps(b->lo), _mm_loadu_ps(b->hi)), _mm_loadu_ps(bn->cmin)),
                          _mm_loadu_ps(bn->scale));
    f = _mm_max_ps(_mm_min_ps(f, _mm_set1_ps(bn->top)), _mm_setzero_ps());
    _mm_storeu_si128((__m128i *)(void *)out, _mm_cvttps_epi32(f));
}
#else
static void bins_of(const binner *bn, const fbox *b, int out[4])
{
    int k;
    for (k = 0; k < 4; k++) {
        float f = (b->lo[k] + b->hi[k] - bn->cmin[k]) * bn->scale[k];
        f = f < bn->top ? f : bn->top;
        f = f > 0 ? f : 0;
        out[k] = (int)f;
    }
}
#endif

static split best_split(const builder *bd, const build_task *t)
{
    bin bins[3][BINS];
    binner bn;
    split best;
    uint32_t i, count = t->end - t->begin;
    int k, b, nb = bins_for(count);
    float node_area = dr_fbox_half_area(&t->bounds), raw_best = FLT_MAX;
    best.axis = -1;
    best.bin = 0;
    best.cost = FLT_MAX;
    binner_init(&bn, &t->centroids, nb);
    for (k = 0; k < 3; k++)
        for (b = 0; b < nb; b++) {
            fbox_empty(&bins[k][b].b);
            bins[k][b].count = 0;
        }
    for (i = t->begin; i < t->end; i++) {
        const fbox *ib = &bd->items[i].b;
        int at[4];
        bins_of(&bn, ib, at);
        for (k = 0; k < 3; k++) {
            bins[k][at[k]].count++;
            fbox_grow(&bins[k][at[k]].b, ib);
        }
    }
    for (k = 0; k < 3; k++) {
        float right_area[BINS];
        uint32_t right_count[BINS], n = 0;
        fbox acc;
        if (bn.scale[k] == 0) continue;
        fbox_empty(&acc);
        for (b = nb - 1; b > 0; b--) {
            fbox_grow(&acc, &bins[k][b].b);
            n += bins[k][b].count;
            right_area[b] = dr_fbox_half_area(&acc);
            right_count[b] = n;
        }
        fbox_empty(&acc);
        n = 0;
        for (b = 1; b < nb; b++) {
            float raw;
            fbox_grow(&acc, &bins[k][b - 1].b);
            n += bins[k][b - 1].count;
            if (n == 0 || right_count[b] == 0) continue;
            raw = dr_fbox_half_area(&acc) * (float)n + right_area[b] * (float)right_count[b];
            if (raw < raw_best) {
                raw_best = raw;
                best.axis = k;
                best.bin = b;
            }
        }
    }
    if (best.axis >= 0) best.cost = COST_NODE + COST_ITEM * raw_best / (node_area > 0 ? node_area : 1);
    return best;
}

/* ----------------------------------------------------------- partition */

static void swap_items(builder *bd, uint32_t i, uint32_t j)
{
    build_item t = bd->items[i];
    uint32_t id = bd->ids[i];
    bd->items[i] = bd->items[j];
    bd->items[j] = t;
    bd->ids[i] = bd->ids[j];
    bd->ids[j] = id;
}

static void task_empty(build_task *t)
{
    fbox_empty(&t->bounds);
    fbox_empty(&t->centroids);
}

static void task_grow(build_task *t, const fbox *b)
{
    fbox_grow(&t->bounds, b);
    fbox_grow_centroid(&t->centroids, b);
}

/* Split a task's items by its split: bin < s.bin to the front (the first half when
 * s.axis is -1), gathering both sides' bounds on the way. */
static void partition(builder *bd, const build_task *task, build_task *left, build_task *right)
{
    const build_task copy = *task, *t = &copy; /* left may be task itself */
    uint32_t i = t->begin, j = t->end;
    task_empty(left);
    task_empty(right);
    if (t->s.axis >= 0) {
        /* Lomuto's scheme with the swap always done and the boundary moved
         * by the outcome: [j, i) holds right items, so swapping a right
         * item with items[j] keeps that true, and nothing depends on a
         * branch the geometry would make random. */
        binner bn;
        binner_init(&bn, &t->centroids, bins_for(t->end - t->begin));
        for (j = i; i < t->end; i++) {
            int at[4];
            bins_of(&bn, &bd->items[i].b, at);
            swap_items(bd, i, j);
            j += at[t->s.axis] < t->s.bin;
        }
    } else {
        j = t->begin + (t->end - t->begin) / 2;
    }
    for (i = t->begin; i < j; i++) task_grow(left, &bd->items[i].b);
    for (; i < t->end; i++) task_grow(right, &bd->items[i].b);
    left->begin = t->begin;
    left->end = right->begin = j;
    right->end = t->end;
    left->depth = right->depth = t->depth + 1;
}

/* ---------------------------------------------------------------- build */

/* Choose t's split once its range and bounds are known, and whether it is
 * a leaf: few enough items, and no split the SAH finds cheaper.  A node
 * that must split without an SAH split (all centroids equal, or too deep)
 * is halved by count. */
static void decide(const builder *bd, build_task *t)
{
    uint32_t count = t->end - t->begin;
    t->s.axis = -1;
    t->s.cost = FLT_MAX;
    if (count > 1 && t->depth < SAH_DEPTH) t->s = best_split(bd, t);
    t->leaf = count <= (uint32_t)bd->max_leaf && (t->s.axis < 0 || t->s.cost >= COST_ITEM * (float)count);
}

/* ----------------------------------------------------------- the calls */

void dr_bvh_split_task(builder *bd, const build_task *t, build_task *left, build_task *right)
{
    partition(bd, t, left, right);
    decide(bd, left);
    decide(bd, right);
}

void dr_bvh_root(const builder *bd, build_task *root)
{
    size_t i;
    task_empty(root);
    for (i = 0; i < bd->n; i++) task_grow(root, &bd->items[i].b);
    root->begin = 0;
    root->end = (uint32_t)bd->n;
    root->depth = 0;
    decide(bd, root);
}

durer_status dr_bvh_builder_init(durer_scene *s, builder *bd, const durer_box *boxes, const double *v, size_t stride,
                                 const uint32_t *idx, size_t n, int max_leaf, uint32_t *ids)
{
    size_t i;
    memset(bd, 0, sizeof *bd);
    if (n > 0x7FFFFFFFu) return dr_error(s, DURER_ERROR_LIMIT, "bvh: more than 2^31 items");
    bd->items = (build_item *)dr_alloc_array(s, n, sizeof *bd->items);
    if (!bd->items) return DURER_ERROR_OUT_OF_MEMORY;
    bd->ids = ids;
    bd->n = n;
    bd->max_leaf = max_leaf;
    for (i = 0; i < n; i++) {
        if (boxes) {
            fbox_outward(&bd->items[i].b, boxes[i].min, boxes[i].max);
        } else {
            const uint32_t *t = idx + 3 * i;
            durer_vec3 a = dr_vertex_at(v, stride, t[0]), b = dr_vertex_at(v, stride, t[1]),
                       c = dr_vertex_at(v, stride, t[2]);
            fbox_outward(&bd->items[i].b, dr_vmin(a, dr_vmin(b, c)), dr_vmax(a, dr_vmax(b, c)));
        }
        ids[i] = (uint32_t)i;
    }
    return DURER_OK;
}

void dr_bvh_builder_free(durer_scene *s, builder *bd)
{
    if (bd->items) dr_free(s, bd->items, bd->n * sizeof *bd->items);
    bd->items = NULL;
}
