/* build.c -- binned SAH construction (Wald 2007), O(N log N), behind the
 * task interface of build.h.  At each task the item centroids are dropped
 * into bins along all three axes in one pass, the surface area heuristic
 * is swept over the bin boundaries, and the items are partitioned; the
 * partition also gathers both children's bounds and centroid bounds, so no
 * task needs a pass of its own.  Large tasks do both passes in fixed
 * chunks over threads (build.h); bins merge exactly (counts and min/max),
 * so they equal one pass's. */
#include "vec.h"
#include "memory.h"
#include "accel/bvh/build.h"
#include "scene.h"
#include "threads.h"
#include "feature_set.h"

#include <float.h>
#include <string.h>

#ifndef DR_BVH_BINS
#define DR_BVH_BINS 8 /* Embree takes 32: see docs/performance.md for what 32 did here */
#endif
/* DURER_BVH_QUALITY_HIGH's bins per axis (docs/performance.md, "Build
 * quality on the uneven mesh": 1-2% fewer nodes a ray for 11-15% more
 * commit).  A build without the methods feature refuses HIGH, so its bins
 * stay a constant and its arrays as small as they were. */
#define HIGH_BINS (DURER_FEATURE_METHODS ? 32 : DR_BVH_BINS)
#define BINS (HIGH_BINS > DR_BVH_BINS ? HIGH_BINS : DR_BVH_BINS) /* the arrays' room */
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

/* The buffer that holds t's boxes (chunked partitions alternate them). */
static build_item *items_of(const builder *bd, const build_task *t) { return bd->boxes[t->buffer]; }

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
/* Grow b by the point lo + hi of box p (a doubled centroid). */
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

struct dr_bvh_chunk {
    bin bins[3][BINS];
    build_task left, right; /* a chunk's share of both sides' bounds */
    uint32_t left_count;      /* of its items, how many go left */
    uint32_t left_to, right_to; /* where its two runs go in items */
};

/* Bins per axis: the builder's count (bd->bins), fewer for small nodes,
 * where the sweep would dominate. */
static int bins_for(const builder *bd, uint32_t count)
{
    int most = DR_METHOD(bd->bins, DR_BVH_BINS);
    return count >= (uint32_t)most ? most : (count < 4 ? 4 : (int)count);
}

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

static void bins_empty(bin bins[3][BINS], int nb)
{
    int k, b;
    for (k = 0; k < 3; k++)
        for (b = 0; b < nb; b++) {
            fbox_empty(&bins[k][b].b);
            bins[k][b].count = 0;
        }
}

#ifdef DR_BVH_SSE
static void bin_grow(bin *b, __m128 lo, __m128 hi)
{
    b->count++;
    _mm_storeu_ps(b->b.lo, _mm_min_ps(lo, _mm_loadu_ps(b->b.lo)));
    _mm_storeu_ps(b->b.hi, _mm_max_ps(hi, _mm_loadu_ps(b->b.hi)));
}

/* bins_of and fbox_grow, item by item, with the binner and the item's box
 * held in registers: through pointers the compiler reloaded both after
 * every bin's store (they might alias), about 66 instructions an item; 52
 * now (callgrind, a 1M-triangle commit). */
static void bin_items(const build_item *items, const binner *bn, uint32_t begin, uint32_t end, bin bins[3][BINS])
{
    const __m128 cmin = _mm_loadu_ps(bn->cmin), scale = _mm_loadu_ps(bn->scale), top = _mm_set1_ps(bn->top),
                 zero = _mm_setzero_ps();
    uint32_t i;
    for (i = begin; i < end; i++) {
        __m128 lo = _mm_loadu_ps(items[i].b.lo), hi = _mm_loadu_ps(items[i].b.hi);
        __m128 f = _mm_mul_ps(_mm_sub_ps(_mm_add_ps(lo, hi), cmin), scale);
        __m128i at = _mm_cvttps_epi32(_mm_max_ps(_mm_min_ps(f, top), zero));
        bin_grow(&bins[0][_mm_cvtsi128_si32(at)], lo, hi);
        bin_grow(&bins[1][_mm_extract_epi16(at, 2)], lo, hi);
        bin_grow(&bins[2][_mm_extract_epi16(at, 4)], lo, hi);
    }
}
#else
static void bin_items(const build_item *items, const binner *bn, uint32_t begin, uint32_t end, bin bins[3][BINS])
{
    uint32_t i;
    int k;
    for (i = begin; i < end; i++) {
        const fbox *ib = &items[i].b;
        int at[4];
        bins_of(bn, ib, at);
        for (k = 0; k < 3; k++) {
            bins[k][at[k]].count++;
            fbox_grow(&bins[k][at[k]].b, ib);
        }
    }
}
#endif

/* A chunked pass over task t: chunk c is items [t->begin + c * DR_BVH_CHUNK, ...). */
typedef struct chunk_pass {
    builder *bd;
    const build_task *t;
    binner bn;
    int nb, place; /* bins per axis; sort_chunk's pass */
} chunk_pass;

static uint32_t chunk_begin(const build_task *t, int c) { return t->begin + (uint32_t)c * DR_BVH_CHUNK; }
static uint32_t chunk_end(const build_task *t, int c)
{
    uint32_t e = chunk_begin(t, c) + DR_BVH_CHUNK;
    return e < t->end ? e : t->end;
}
static int chunks_of(const build_task *t) { return (int)((t->end - t->begin + DR_BVH_CHUNK - 1) / DR_BVH_CHUNK); }

static void bin_chunk(void *ctx, int c)
{
    const chunk_pass *p = (const chunk_pass *)ctx;
    bins_empty(p->bd->chunks[c].bins, p->nb);
    bin_items(items_of(p->bd, p->t), &p->bn, chunk_begin(p->t, c), chunk_end(p->t, c), p->bd->chunks[c].bins);
}

/* The bins of t: one pass, or chunks over threads merged in order. */
static void bin_task(builder *bd, const build_task *t, const binner *bn, int nb, bin bins[3][BINS])
{
    bins_empty(bins, nb);
    if (t->end - t->begin < DR_BVH_CHUNKED) {
        bin_items(items_of(bd, t), bn, t->begin, t->end, bins);
    } else {
        chunk_pass p;
        int c, k, b, n = chunks_of(t);
        p.bd = bd;
        p.t = t;
        p.bn = *bn;
        p.nb = nb;
        p.place = 0;
        dr_parallel_for(bd->threads, n, bin_chunk, NULL, &p);
        for (c = 0; c < n; c++)
            for (k = 0; k < 3; k++)
                for (b = 0; b < nb; b++) {
                    bins[k][b].count += bd->chunks[c].bins[k][b].count;
                    fbox_grow(&bins[k][b].b, &bd->chunks[c].bins[k][b].b);
                }
    }
}

/* The split the sweep below finds for two items, without bins: the first
 * axis whose bins part them, at the bin after the lower one, costed from
 * the two boxes (a bin's box is its item's exactly), so the very split
 * binning finds.  Two-item tasks are about a quarter of all; this made
 * commits 2-6% cheaper (instructions). */
static split pair_split(const builder *bd, const build_task *t, const binner *bn, float node_area)
{
    const fbox *a = &items_of(bd, t)[t->begin].b, *b = &items_of(bd, t)[t->begin + 1].b;
    split best;
    int at_a[4], at_b[4], k;
    best.axis = -1;
    best.bin = 0;
    best.cost = FLT_MAX;
    bins_of(bn, a, at_a);
    bins_of(bn, b, at_b);
    for (k = 0; k < 3; k++) {
        const fbox *left = at_a[k] < at_b[k] ? a : b, *right = at_a[k] < at_b[k] ? b : a;
        float raw;
        if (bn->scale[k] == 0 || at_a[k] == at_b[k]) continue;
        raw = dr_fbox_half_area(left) * 1.0f + dr_fbox_half_area(right) * 1.0f;
        if (!(raw < FLT_MAX)) continue;
        best.axis = k;
        best.bin = (at_a[k] < at_b[k] ? at_a[k] : at_b[k]) + 1;
        best.cost = COST_NODE + COST_ITEM * raw / (node_area > 0 ? node_area : 1);
        break;
    }
    return best;
}

/* The SAH sweep's running box, in registers under SSE (through memory,
 * each grow stored the box and each area loaded it back); the same
 * operations as fbox_grow and dr_fbox_half_area. */
#ifdef DR_BVH_SSE
typedef struct sweep_box {
    __m128 lo, hi;
} sweep_box;
static void sweep_empty(sweep_box *a)
{
    a->lo = _mm_set1_ps(FLT_MAX);
    a->hi = _mm_set1_ps(-FLT_MAX);
}
static void sweep_grow(sweep_box *a, const fbox *p)
{
    a->lo = _mm_min_ps(_mm_loadu_ps(p->lo), a->lo);
    a->hi = _mm_max_ps(_mm_loadu_ps(p->hi), a->hi);
}
static float sweep_area(const sweep_box *a)
{
    __m128 d = _mm_sub_ps(a->hi, a->lo);
    float dx = _mm_cvtss_f32(d), dy = _mm_cvtss_f32(_mm_shuffle_ps(d, d, 1)), dz = _mm_cvtss_f32(_mm_shuffle_ps(d, d, 2));
    return dx * dy + dy * dz + dz * dx;
}
#else
typedef fbox sweep_box;
#define sweep_empty fbox_empty
#define sweep_grow fbox_grow
#define sweep_area dr_fbox_half_area
#endif

static split best_split(builder *bd, const build_task *t)
{
    bin bins[3][BINS];
    binner bn;
    split best;
    uint32_t count = t->end - t->begin;
    int k, b, nb = bins_for(bd, count);
    float node_area = dr_fbox_half_area(&t->bounds), raw_best = FLT_MAX;
    best.axis = -1;
    best.bin = 0;
    best.cost = FLT_MAX;
    binner_init(&bn, &t->centroids, nb);
    if (count == 2) return pair_split(bd, t, &bn, node_area);
    bin_task(bd, t, &bn, nb, bins);
    for (k = 0; k < 3; k++) {
        float right_area[BINS];
        uint32_t right_count[BINS], n = 0;
        sweep_box acc;
        if (bn.scale[k] == 0) continue;
        sweep_empty(&acc);
        for (b = nb - 1; b > 0; b--) {
            sweep_grow(&acc, &bins[k][b].b);
            n += bins[k][b].count;
            right_area[b] = sweep_area(&acc);
            right_count[b] = n;
        }
        sweep_empty(&acc);
        n = 0;
        for (b = 1; b < nb; b++) {
            float raw;
            sweep_grow(&acc, &bins[k][b - 1].b);
            n += bins[k][b - 1].count;
            if (n == 0 || right_count[b] == 0) continue;
            raw = sweep_area(&acc) * (float)n + right_area[b] * (float)right_count[b];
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

static void task_empty(build_task *t)
{
    fbox_empty(&t->bounds);
    fbox_empty(&t->centroids);
}

/* Grow t's bounds and centroid bounds by items [begin, end): under SSE the
 * four boxes stay in registers (grown through the task's memory, each
 * item's grow waited for the last one's stores). */
static void task_grow_run(build_task *t, const build_item *items, uint32_t begin, uint32_t end)
{
#ifdef DR_BVH_SSE
    __m128 blo = _mm_loadu_ps(t->bounds.lo), bhi = _mm_loadu_ps(t->bounds.hi), clo = _mm_loadu_ps(t->centroids.lo),
           chi = _mm_loadu_ps(t->centroids.hi);
    uint32_t i;
    for (i = begin; i < end; i++) {
        __m128 lo = _mm_loadu_ps(items[i].b.lo), hi = _mm_loadu_ps(items[i].b.hi), c = _mm_add_ps(lo, hi);
        blo = _mm_min_ps(lo, blo);
        bhi = _mm_max_ps(hi, bhi);
        clo = _mm_min_ps(c, clo);
        chi = _mm_max_ps(c, chi);
    }
    _mm_storeu_ps(t->bounds.lo, blo);
    _mm_storeu_ps(t->bounds.hi, bhi);
    _mm_storeu_ps(t->centroids.lo, clo);
    _mm_storeu_ps(t->centroids.hi, chi);
#else
    uint32_t i;
    for (i = begin; i < end; i++) {
        fbox_grow(&t->bounds, &items[i].b);
        fbox_grow_centroid(&t->centroids, &items[i].b);
    }
#endif
}

static void task_merge(build_task *t, const build_task *part)
{
    fbox_grow(&t->bounds, &part->bounds);
    fbox_grow(&t->centroids, &part->centroids);
}

/* Whether box b goes left of t's split: its bin on the split's axis, as
 * bins_of gives it, is below s.bin exactly when the unclamped position is
 * (clamping to [0, nb - 1] and truncating keep that order, and a NaN,
 * which bins_of puts in the last bin, compares false), so one axis in
 * scalar float, the same operations as bins_of's lane, decides it.
 * Compiled for size, bins_of itself decides (the same answer, less code). */
typedef struct side_test {
    const binner *bn;
    int axis;
    float cmin, scale, bin;
} side_test;

static side_test side_test_of(const binner *bn, const split *s)
{
    side_test st;
    st.bn = bn;
    st.axis = s->axis;
    st.cmin = bn->cmin[s->axis];
    st.scale = bn->scale[s->axis];
    st.bin = (float)s->bin;
    return st;
}

#ifdef __OPTIMIZE_SIZE__
static int goes_left(const side_test *st, const fbox *b)
{
    int at[4];
    bins_of(st->bn, b, at);
    return at[st->axis] < (int)st->bin;
}
#else
static int goes_left(const side_test *st, const fbox *b)
{
    return (b->lo[st->axis] + b->hi[st->axis] - st->cmin) * st->scale < st->bin;
}
#endif

/* Lomuto's scheme with the swap always done and the boundary moved by the
 * outcome: [j, i) holds right items, so swapping a right item with
 * items[j] keeps that true, and nothing depends on a branch the geometry
 * would make random.  Both sides' bounds come after, a loop each: grown in
 * the same loop, through a pointer chosen per item, they made a chain of
 * stores and loads that cost more than the second pass over cached items.
 * Returns the boundary. */
static uint32_t partition_in_place(builder *bd, const build_task *t, const binner *bn, build_task *left,
                                   build_task *right)
{
    build_item *items = items_of(bd, t);
    uint32_t *ids = bd->ids, i, j = t->begin;
    const side_test st = side_test_of(bn, &t->s);
    for (i = t->begin; i < t->end; i++) {
        uint32_t id = ids[i];
        int left_side = goes_left(&st, &items[i].b);
#ifdef DR_BVH_SSE /* the boxes moved in registers: a struct copy went through the stack */
        __m128 lo = _mm_loadu_ps(items[i].b.lo), hi = _mm_loadu_ps(items[i].b.hi);
        _mm_storeu_ps(items[i].b.lo, _mm_loadu_ps(items[j].b.lo));
        _mm_storeu_ps(items[i].b.hi, _mm_loadu_ps(items[j].b.hi));
        _mm_storeu_ps(items[j].b.lo, lo);
        _mm_storeu_ps(items[j].b.hi, hi);
#else
        build_item x = items[i];
        items[i] = items[j];
        items[j] = x;
#endif
        ids[i] = ids[j];
        ids[j] = id;
        j += (uint32_t)left_side;
    }
    task_grow_run(left, items, t->begin, j);
    task_grow_run(right, items, j, t->end);
    return j;
}

/* A chunked partition moves the boxes from the task's buffer to the other
 * one, each straight to its place (so the children live there; the two
 * buffers take turns down the top), and the ids to the same places of
 * scratch_ids, then back into ids (ids stay in the caller's array).  Each
 * chunk's left items keep their order, its right ones are reversed.  Two
 * passes of one function (one copy of the side test in the minimal core):
 * how many of each chunk's items go left, then each item to its place in
 * the other buffer and its id to the same place of scratch_ids, and the
 * chunk's share of both sides' bounds. */
static void sort_chunk(void *ctx, int c)
{
    const chunk_pass *p = (const chunk_pass *)ctx;
    builder *bd = p->bd;
    dr_bvh_chunk *ch = &bd->chunks[c];
    const build_item *from = items_of(bd, p->t);
    build_item *to = bd->boxes[!p->t->buffer];
    const side_test st = side_test_of(&p->bn, &p->t->s);
    uint32_t i, begin = chunk_begin(p->t, c), end = chunk_end(p->t, c), lo = 0, right_end = 0, hi, n = 0;
    if (p->place) {
        lo = ch->left_to;
        right_end = ch->right_to + (end - begin - ch->left_count);
    }
    hi = right_end;
    for (i = begin; i < end; i++) {
        int left_side = goes_left(&st, &from[i].b);
        uint32_t at;
        if (!p->place) {
            n += (uint32_t)left_side;
            continue;
        }
        at = left_side ? lo++ : --hi;
        to[at] = from[i];
        bd->scratch_ids[at] = bd->ids[i];
    }
    if (!p->place) {
        ch->left_count = n;
        return;
    }
    task_empty(&ch->left);
    task_empty(&ch->right);
    task_grow_run(&ch->left, to, ch->left_to, lo);
    task_grow_run(&ch->right, to, ch->right_to, right_end);
}

/* Third pass: the ids back into ids, chunk by chunk. */
static void ids_back(void *ctx, int c)
{
    const chunk_pass *p = (const chunk_pass *)ctx;
    uint32_t begin = chunk_begin(p->t, c);
    memcpy(p->bd->ids + begin, p->bd->scratch_ids + begin, (chunk_end(p->t, c) - begin) * sizeof *p->bd->ids);
}

static uint32_t partition_chunked(builder *bd, const build_task *t, const binner *bn, build_task *left,
                                  build_task *right)
{
    chunk_pass p;
    uint32_t to_left = t->begin, to_right = t->begin;
    int c, n = chunks_of(t);
    p.bd = bd;
    p.t = t;
    p.bn = *bn;
    p.nb = p.place = 0;
    dr_parallel_for(bd->threads, n, sort_chunk, NULL, &p);
    for (c = 0; c < n; c++) to_right += bd->chunks[c].left_count;
    for (c = 0; c < n; c++) {
        dr_bvh_chunk *ch = &bd->chunks[c];
        uint32_t nl = ch->left_count, size = chunk_end(t, c) - chunk_begin(t, c);
        ch->left_to = to_left;
        ch->right_to = to_right;
        to_left += nl;
        to_right += size - nl;
    }
    p.place = 1;
    dr_parallel_for(bd->threads, n, sort_chunk, NULL, &p);
    dr_parallel_for(bd->threads, n, ids_back, NULL, &p);
    for (c = 0; c < n; c++) {
        task_merge(left, &bd->chunks[c].left);
        task_merge(right, &bd->chunks[c].right);
    }
    left->buffer = right->buffer = !t->buffer;
    return to_left;
}

/* Split a task's items by its split: bin < s.bin to the front (the first half when
 * s.axis is -1), gathering both sides' bounds on the way. */
static void partition(builder *bd, const build_task *task, build_task *left, build_task *right)
{
    const build_task copy = *task, *t = &copy; /* left may be task itself */
    uint32_t j;
    task_empty(left);
    task_empty(right);
    left->buffer = right->buffer = t->buffer; /* a chunked partition moves them */
    if (t->s.axis >= 0) {
        binner bn;
        binner_init(&bn, &t->centroids, bins_for(bd, t->end - t->begin));
        j = t->end - t->begin < DR_BVH_CHUNKED ? partition_in_place(bd, t, &bn, left, right)
                                                 : partition_chunked(bd, t, &bn, left, right);
    } else {
        const build_item *items = items_of(bd, t);
        j = t->begin + (t->end - t->begin) / 2;
        task_grow_run(left, items, t->begin, j);
        task_grow_run(right, items, j, t->end);
    }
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
static void decide(builder *bd, build_task *t)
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

/* The items of one chunk of all n, and their share of the root's bounds. */
typedef struct item_source {
    builder *bd;
    const durer_box *boxes;
    const double *v;
    size_t stride;
    const uint32_t *idx;
    build_task *parts;
} item_source;

static void make_items(void *ctx, int c)
{
    const item_source *src = (const item_source *)ctx;
    builder *bd = src->bd;
    size_t i, begin = (size_t)c * DR_BVH_CHUNK, end = begin + DR_BVH_CHUNK < bd->n ? begin + DR_BVH_CHUNK : bd->n;
    build_task *part = &src->parts[c];
    task_empty(part);
    for (i = begin; i < end; i++) {
        if (src->boxes) {
            fbox_outward(&bd->boxes[0][i].b, src->boxes[i].min, src->boxes[i].max);
        } else {
            const uint32_t *t = src->idx + 3 * i;
            durer_vec3 a = dr_vertex_at(src->v, src->stride, t[0]), b = dr_vertex_at(src->v, src->stride, t[1]),
                       c3 = dr_vertex_at(src->v, src->stride, t[2]);
            fbox_outward(&bd->boxes[0][i].b, dr_vmin(a, dr_vmin(b, c3)), dr_vmax(a, dr_vmax(b, c3)));
        }
        bd->ids[i] = (uint32_t)i;
    }
    task_grow_run(part, bd->boxes[0], (uint32_t)begin, (uint32_t)end); /* the chunk is still in cache */
}

durer_status dr_bvh_builder_init(durer_scene *s, builder *bd, const durer_box *boxes, const double *v, size_t stride,
                                 const uint32_t *idx, size_t n, int max_leaf, int threads, uint32_t *ids)
{
    item_source src;
    size_t c, chunks = (n + DR_BVH_CHUNK - 1) / DR_BVH_CHUNK, parts_size = chunks * sizeof *src.parts;
    memset(bd, 0, sizeof *bd);
    if (n > 0x7FFFFFFFu) return dr_error(s, DURER_ERROR_LIMIT, "bvh: more than 2^31 items");
    bd->ids = ids;
    bd->n = n;
    bd->max_leaf = max_leaf;
    bd->threads = threads > 0 ? threads : 1;
    if (DURER_FEATURE_METHODS) /* else bins_for's count is DR_BVH_BINS, a constant */
        bd->bins = s->options[DURER_OPTION_BVH_QUALITY] == DURER_BVH_QUALITY_HIGH ? HIGH_BINS : DR_BVH_BINS;
    bd->boxes[0] = (build_item *)dr_alloc_array(s, n, sizeof *bd->boxes[0]);
    src.parts = (build_task *)dr_alloc(s, parts_size);
    if (n >= DR_BVH_CHUNKED) {
        bd->chunk_count = chunks;
        bd->chunks = (dr_bvh_chunk *)dr_alloc_array(s, chunks, sizeof *bd->chunks);
        bd->boxes[1] = (build_item *)dr_alloc_array(s, n, sizeof *bd->boxes[1]);
        bd->scratch_ids = (uint32_t *)dr_alloc_array(s, n, sizeof *bd->scratch_ids);
    }
    if (!bd->boxes[0] || !src.parts || (n >= DR_BVH_CHUNKED && (!bd->chunks || !bd->boxes[1] || !bd->scratch_ids))) {
        if (src.parts) dr_free(s, src.parts, parts_size);
        dr_bvh_builder_free(s, bd);
        return DURER_ERROR_OUT_OF_MEMORY;
    }
    src.bd = bd;
    src.boxes = boxes;
    src.v = v;
    src.stride = stride;
    src.idx = idx;
    dr_parallel_for(n >= DR_BVH_CHUNKED ? bd->threads : 1, (int)chunks, make_items, NULL, &src);
    task_empty(&bd->root);
    for (c = 0; c < chunks; c++) task_merge(&bd->root, &src.parts[c]);
    dr_free(s, src.parts, parts_size);
    bd->root.begin = 0;
    bd->root.end = (uint32_t)n;
    bd->root.buffer = 0;
    bd->root.depth = 0;
    decide(bd, &bd->root);
    return DURER_OK;
}

void dr_bvh_builder_free(durer_scene *s, builder *bd)
{
    if (bd->boxes[0]) dr_free(s, bd->boxes[0], bd->n * sizeof *bd->boxes[0]);
    if (bd->chunks) dr_free(s, bd->chunks, bd->chunk_count * sizeof *bd->chunks);
    if (bd->boxes[1]) dr_free(s, bd->boxes[1], bd->n * sizeof *bd->boxes[1]);
    if (bd->scratch_ids) dr_free(s, bd->scratch_ids, bd->n * sizeof *bd->scratch_ids);
    bd->boxes[0] = NULL;
    bd->chunks = NULL;
    bd->boxes[1] = NULL;
    bd->scratch_ids = NULL;
}
