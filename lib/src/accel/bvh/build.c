/* bvh_build.c -- binned SAH construction (Wald 2007), O(N log N).  At each
 * node the item centroids are dropped into bins along all three axes in one
 * pass, the surface area heuristic is swept over the bin boundaries, and
 * the items are partitioned in place; the partition also gathers both
 * children's bounds and centroid bounds, so no node needs a pass of its
 * own.  Work goes through an explicit task stack, and the wide nodes that
 * traversal walks are made straight from the binary splits.
 *
 * Boxes are held as four floats (x, y, z and a zero) so that growing one is
 * a min and a max of four lanes, which compilers vectorise. */
#include "vec.h"
#include "memory.h"
#include "accel/bvh/bvh.h"

#include <float.h>
#include <string.h>

#define BINS 8
/* SAH costs relative to one item test. */
#define COST_NODE 3.0f
#define COST_ITEM 1.2f
/* Past this depth nodes are halved by count, so no walk exceeds
 * DR_BVH_MAX_DEPTH (pathological inputs only). */
#define SAH_DEPTH 48

typedef struct fbox { float lo[4], hi[4]; } fbox;

/* One item while building: its box; ids[] moves along with it. */
typedef struct build_item { fbox b; } build_item;

typedef struct split {
    int axis, bin; /* items with bin < `bin` go left; axis -1 = no split */
    float cost;
} split;

/* A node to build: items [begin, end), their bounds and centroid bounds
 * (centroids are doubled: lo + hi), and once decided, its split. */
typedef struct build_task {
    fbox bounds, centroids;
    uint32_t node, begin, end, depth;
    split s;
    int leaf;
} build_task;

typedef struct builder {
    build_item *items;
    uint32_t *ids;
    dr_bvh_node *out;
    int max_leaf;
} builder;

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

static float half_area(const fbox *b)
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
typedef struct binner { float cmin[4], scale[4], top; } binner;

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
    float node_area = half_area(&t->bounds), raw_best = FLT_MAX;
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
            right_area[b] = half_area(&acc);
            right_count[b] = n;
        }
        fbox_empty(&acc);
        n = 0;
        for (b = 1; b < nb; b++) {
            float raw;
            fbox_grow(&acc, &bins[k][b - 1].b);
            n += bins[k][b - 1].count;
            if (n == 0 || right_count[b] == 0) continue;
            raw = half_area(&acc) * (float)n + right_area[b] * (float)right_count[b];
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

static void set_child(dr_bvh_node *q, int k, const fbox *b, uint32_t ref, uint32_t count)
{
    int j;
    for (j = 0; j < 3; j++) {
        q->b[j][k] = b->lo[j];
        q->b[3 + j][k] = b->hi[j];
    }
    q->ref[k] = ref;
    q->count[k] = count;
}

static void set_empty(dr_bvh_node *q, int k)
{
    int j;
    for (j = 0; j < 3; j++) {
        q->b[j][k] = INFINITY;
        q->b[3 + j][k] = -INFINITY;
    }
    q->ref[k] = DR_BVH_EMPTY;
    q->count[k] = 0;
}

/* The child to split next: the inner one (leaves = 0), or the leaf of two
 * or more items (leaves = 1), of largest area; -1 if none. */
static int pick(const build_task *kids, int nk, int leaves)
{
    int k, best = -1;
    float area = -1;
    for (k = 0; k < nk; k++) {
        float a = half_area(&kids[k].bounds);
        if (kids[k].leaf == leaves && (!leaves || kids[k].end - kids[k].begin > 1) && a > area) {
            area = a;
            best = k;
        }
    }
    return best;
}

/* The wide tree over the root task, straight from the binary splits (Wald
 * et al. 2008's collapse done on the fly): a node starts with one inner
 * child and keeps splitting the inner child of largest area until it has
 * DR_BVH_WIDTH children; leaves are items, inner children become nodes of
 * their own.  Slots still free then go to halves of the largest leaves:
 * smaller boxes in a node that is visited anyway.  Returns the number of
 * nodes. */
static size_t build_nodes(builder *bd, build_task *stack, const build_task *root)
{
    size_t next = 1;
    int top = 1;
    stack[0] = *root;
    stack[0].node = 0;
    while (top > 0) {
        build_task kids[DR_BVH_WIDTH];
        dr_bvh_node *q;
        int nk = 1, k;
        kids[0] = stack[--top];
        q = &bd->out[kids[0].node];
        while (nk < DR_BVH_WIDTH) {
            int open = pick(kids, nk, 0), leaf = 0;
            if (open < 0) { /* no inner child left: split leaves into the free slots */
                open = pick(kids, nk, 1);
                leaf = 1;
            }
            if (open < 0) break;
            partition(bd, &kids[open], &kids[open], &kids[nk]);
            decide(bd, &kids[open]);
            decide(bd, &kids[nk]);
            kids[open].leaf |= leaf;
            kids[nk].leaf |= leaf;
            nk++;
        }
        for (k = 0; k < DR_BVH_WIDTH; k++) {
            if (k >= nk) {
                set_empty(q, k);
            } else if (kids[k].leaf) {
                set_child(q, k, &kids[k].bounds, kids[k].begin, kids[k].end - kids[k].begin);
            } else {
                set_child(q, k, &kids[k].bounds, (uint32_t)next, 0);
                stack[top] = kids[k];
                stack[top++].node = (uint32_t)next++;
            }
        }
    }
    return next;
}

/* Nodes live in a 64-byte aligned block: room for `count` of them. */
/* `optional`: a failure is no error (the caller does without). */
static int alloc_nodes(durer_scene *s, dr_bvh *b, size_t count, int optional)
{
    b->block_size = count * sizeof(dr_bvh_node) + 64;
    b->block = optional ? dr_try_alloc(s, b->block_size) : dr_alloc(s, b->block_size);
    if (!b->block) return 0;
    b->nodes = (dr_bvh_node *)((char *)b->block + (64 - (uintptr_t)b->block % 64) % 64);
    return 1;
}

/* ----------------------------------------------------------- the calls */

/* Items filled by the caller: build, and keep the leaf order.  A root that
 * is a leaf still gets a node (one child). */
static durer_status build_from_items(durer_scene *s, builder *bd, size_t n, dr_bvh *out)
{
    build_task root, *stack;
    size_t i, stack_size = ((DR_BVH_WIDTH - 1) * DR_BVH_MAX_DEPTH + DR_BVH_WIDTH) * sizeof *stack;
    task_empty(&root);
    for (i = 0; i < n; i++) task_grow(&root, &bd->items[i].b);
    root.begin = 0;
    root.end = (uint32_t)n;
    root.depth = 0;
    decide(bd, &root);
    /* Every node but the root holds an inner node's range: at most n. */
    stack = (build_task *)dr_alloc(s, stack_size);
    if (!stack || !alloc_nodes(s, out, n + 1, 0)) {
        if (stack) dr_free(s, stack, stack_size);
        return DURER_ERROR_OUT_OF_MEMORY;
    }
    bd->out = out->nodes;
    if (root.leaf) {
        set_child(out->nodes, 0, &root.bounds, 0, (uint32_t)n);
        for (i = 1; i < DR_BVH_WIDTH; i++) set_empty(out->nodes, (int)i);
        out->node_count = 1;
    } else {
        root.leaf = 0;
        out->node_count = build_nodes(bd, stack, &root);
    }
    dr_free(s, stack, stack_size);
    if (out->node_count < n + 1) { /* keep only what the tree uses */
        dr_bvh tight = *out;
        if (alloc_nodes(s, &tight, out->node_count, 1)) {
            memcpy(tight.nodes, out->nodes, out->node_count * sizeof *out->nodes);
            dr_free(s, out->block, out->block_size);
            *out = tight;
        }
    }
    return DURER_OK;
}

/* Allocate the items and the item map (out->items doubles as ids). */
static durer_status builder_init(durer_scene *s, builder *bd, size_t n, int max_leaf, dr_bvh *out)
{
    memset(out, 0, sizeof *out);
    memset(bd, 0, sizeof *bd);
    if (n > 0x7FFFFFFFu) return dr_error(s, DURER_ERROR_LIMIT, "bvh: more than 2^31 items");
    bd->items = (build_item *)dr_alloc(s, n * sizeof *bd->items);
    out->items = (uint32_t *)dr_alloc(s, n * sizeof *out->items);
    out->item_count = out->items ? n : 0;
    bd->ids = out->items;
    bd->max_leaf = max_leaf;
    if (!bd->items || !out->items) {
        if (bd->items) dr_free(s, bd->items, n * sizeof *bd->items);
        dr_bvh_release(s, out);
        return DURER_ERROR_OUT_OF_MEMORY;
    }
    return DURER_OK;
}

/* Items from double boxes (boxes) or from triangles (v, idx). */
static durer_status build(durer_scene *s, const durer_box *boxes, const durer_vec3 *v, const uint32_t *idx, size_t n,
                          int max_leaf, dr_bvh *out)
{
    builder bd;
    size_t i;
    durer_status st;
    if (n == 0) {
        memset(out, 0, sizeof *out);
        return DURER_OK;
    }
    st = builder_init(s, &bd, n, max_leaf, out);
    if (st != DURER_OK) return st;
    for (i = 0; i < n; i++) {
        if (boxes) {
            fbox_outward(&bd.items[i].b, boxes[i].min, boxes[i].max);
        } else {
            const uint32_t *t = idx + 3 * i;
            durer_vec3 a = v[t[0]], b = v[t[1]], c = v[t[2]];
            fbox_outward(&bd.items[i].b, dr_vmin(a, dr_vmin(b, c)), dr_vmax(a, dr_vmax(b, c)));
        }
        bd.ids[i] = (uint32_t)i;
    }
    st = build_from_items(s, &bd, n, out);
    dr_free(s, bd.items, n * sizeof *bd.items);
    if (st != DURER_OK) dr_bvh_release(s, out);
    return st;
}

durer_status dr_bvh_build(durer_scene *s, const durer_box *boxes, size_t n, int max_leaf, dr_bvh *out)
{
    return build(s, boxes, NULL, NULL, n, max_leaf, out);
}

durer_status dr_bvh_build_triangles(durer_scene *s, const durer_vec3 *v, const uint32_t *idx, size_t n,
                                     int max_leaf, dr_bvh *out)
{
    return build(s, NULL, v, idx, n, max_leaf, out);
}

void dr_bvh_release(durer_scene *s, dr_bvh *b)
{
    if (b->block) dr_free(s, b->block, b->block_size);
    if (b->items) dr_free(s, b->items, b->item_count * sizeof *b->items);
    memset(b, 0, sizeof *b);
}

size_t dr_bvh_bytes(const dr_bvh *b)
{
    return b->node_count * sizeof(dr_bvh_node) + b->item_count * sizeof(uint32_t);
}
