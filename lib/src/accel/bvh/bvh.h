/*
 * bvh.h -- the bounding volume hierarchy: its wide nodes and their walk.
 * Built by layout.c from the builder's tasks (build.h); a box index for
 * both levels (index.c), and the mesh level's own fast path (mesh.c).
 *
 * Boxes are floats rounded outward from the double bounds, so they are
 * conservative.  Leaves name a run of items in leaf order; items[] maps it
 * back to the caller's indices.
 */
#ifndef DURER_ACCEL_BVH_H
#define DURER_ACCEL_BVH_H

#include "accel/best.h"
#include "accel/bvh/box_ray.h"

#include <math.h>
#include <string.h>

/* Deepest path a build makes (it falls back to halving past 48 levels), and
 * so the traversal stack size. */
#define DR_BVH_MAX_DEPTH 96

/* ------------------------------------------------------------ nodes */

/* What traversal walks: DR_BVH_WIDTH children per node (Wald et al. 2008's
 * QBVH, widened), the children's boxes stored axis by axis so the slab
 * tests of all children run side by side (box_ray.h).  64-byte aligned. */
typedef struct dr_bvh_node {
    float b[6][DR_BVH_WIDTH];     /* [lo x, lo y, lo z, hi x, hi y, hi z][child] */
    uint32_t ref[DR_BVH_WIDTH];   /* inner: node index; leaf: first item */
    uint32_t count[DR_BVH_WIDTH]; /* 0 for an inner child, else its item count */
} dr_bvh_node;
#define DR_BVH_EMPTY 0xFFFFFFFFu /* ref of an unused slot (its box is empty) */
/* The walk orders up to 8 children hit by one sorting network (walk.h). */
typedef char dr_bvh_width_fits_the_sort[DR_BVH_WIDTH <= 8 ? 1 : -1];

typedef struct dr_bvh {
    dr_bvh_node *nodes; /* node 0 is the root */
    size_t node_count;
    uint32_t *items; /* leaf order -> caller's item index */
    size_t item_count;
    void *block;
    size_t block_size;
} dr_bvh;

/* Binned SAH build over n finite boxes, then collapse; leaves hold at most
 * max_leaf items.  Fails only for lack of memory or past 2^31 items. */
durer_status dr_bvh_build(durer_scene *s, const durer_box *boxes, size_t n, int max_leaf, dr_bvh *out);
/* The same over the n triangles idx[3i..3i+2] of vertices v, `stride`
 * doubles apart. */
durer_status dr_bvh_build_triangles(durer_scene *s, const double *v, size_t stride, const uint32_t *idx, size_t n,
                                    int max_leaf, dr_bvh *out);
void dr_bvh_release(durer_scene *s, dr_bvh *b);
/* Bytes held by the hierarchy (nodes and item map). */
size_t dr_bvh_bytes(const dr_bvh *b);

/* ------------------------------------------------------------ the walk */

/* An iterator over the leaves a ray meets, nearest child first: callers
 * test each leaf's items and lower tmax (box units, dr_box_tmax) as hits
 * are found, so that subtrees entered beyond it are skipped.  Its stack
 * holds each entry's ref and count (a node's, above) and entry t field by
 * field, so that the AVX2 walk pushes a node's children with one store per
 * field (dr_bvh_push_sorted_avx2), of all eight lanes: hence the room past
 * the deepest top. */
#define DR_BVH_STACK ((DR_BVH_WIDTH - 1) * DR_BVH_MAX_DEPTH + DR_BVH_WIDTH)
typedef struct dr_bvh_walk {
    const dr_bvh_node *nodes;
    const char *leaf_data; /* item i's data at leaf_data + i * leaf_bytes, fetched early; or NULL */
    size_t leaf_bytes;
    size_t top; /* entries on the stack */
    uint32_t ref[DR_BVH_STACK + DR_BVH_WIDTH], count[DR_BVH_STACK + DR_BVH_WIDTH];
    float t[DR_BVH_STACK + DR_BVH_WIDTH];
} dr_bvh_walk;

void dr_bvh_walk_init_once(dr_bvh_walk *w, const dr_bvh *bvh); /* -Os: the one copy (outline.h) */
#if DR_OUTLINED
#define dr_bvh_walk_init dr_bvh_walk_init_once
#else
static inline void dr_bvh_walk_init(dr_bvh_walk *w, const dr_bvh *bvh)
{
    w->nodes = bvh->nodes;
    w->leaf_data = NULL;
    w->leaf_bytes = 0;
    w->ref[0] = 0; /* the root, if there is one */
    w->count[0] = 0;
    w->t[0] = -INFINITY;
    w->top = bvh->node_count != 0;
}
#endif

static inline int dr_lowest_bit64(uint64_t m)
{
#if defined(__GNUC__)
    return __builtin_ctzll(m);
#else
    int i = 0;
    while (!(m >> i & 1)) i++;
    return i;
#endif
}

static inline int dr_lowest_bit(unsigned m) { return dr_lowest_bit64(m); }

/* The number of bits set in m. */
static inline int dr_bit_count(unsigned m)
{
#if defined(__GNUC__)
    return __builtin_popcount(m);
#else
    int n = 0;
    for (; m; m &= m - 1) n++;
    return n;
#endif
}

/* Start fetching the cache lines at p: a node the walk will reach soon. */
static inline void dr_prefetch(const void *p)
{
#if defined(__GNUC__)
    __builtin_prefetch(p);
#else
    (void)p;
#endif
}

/* Fetch what an entry just pushed names: an inner child's node (its box
 * rows and references, four lines), popped soon or skipped untouched when
 * its t lies beyond the best hit by then; or a leaf's items' data.  Always
 * inlined: GCC takes a function of prefetches alone for one without side
 * effects, and drops its calls. */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void dr_bvh_fetch(const dr_bvh_walk *w, uint32_t ref, uint32_t count)
{
    if (!count) {
        const char *child = (const char *)(w->nodes + ref);
        dr_prefetch(child);
        dr_prefetch(child + 64);
        dr_prefetch(child + 128);
        dr_prefetch(child + 192);
    } else if (w->leaf_data) {
        dr_prefetch(w->leaf_data + ref * w->leaf_bytes);
    }
}

/* Child i of node n onto the stack with its entry t, fetched meanwhile. */
static inline void dr_bvh_push(dr_bvh_walk *w, const dr_bvh_node *n, int i, float t)
{
    size_t k = w->top++;
    w->ref[k] = n->ref[i];
    w->count[k] = n->count[i];
    w->t[k] = t;
    dr_bvh_fetch(w, w->ref[k], w->count[k]);
}

/* Where the walker's leaves keep their items' data (in leaf order,
 * `bytes` per item), so that a leaf waiting on the stack is fetched early. */
static inline void dr_bvh_walk_leaves(dr_bvh_walk *w, const void *data, size_t bytes)
{
    w->leaf_data = (const char *)data;
    w->leaf_bytes = bytes;
}

/* A sort key of child `slot` entered at t: t's bits made to order as t
 * does (any sign; t is never NaN), the lowest three replaced by the slot.
 * So keys order as their t to 8 ulps, closer ties by slot: the order is
 * only the walk's guess of which subtree ends it first. */
static inline uint32_t dr_bvh_key(float t, int slot)
{
    uint32_t u;
    memcpy(&u, &t, sizeof u);
    u = u >> 31 ? ~u : u | 0x80000000u;
    return (u & ~7u) | (unsigned)slot;
}

/* Compare and exchange, without branches (cmov): a <= b after. */
#define DR_BVH_CX(a, b)                  \
    do {                                 \
        uint32_t lo_ = a < b ? a : b;    \
        b = a < b ? b : a;               \
        a = lo_;                         \
    } while (0)

/* Keys k[0..7] into increasing order: Batcher's network for 4 (5
 * exchanges) when only k[0..3] hold keys (the rest are UINT32_MAX, so they
 * stay last), else the 19 of Batcher's odd-even merge sort for 8. */
#ifdef __OPTIMIZE_SIZE__
/* -Os: the same order in less code, by insertion (the keys are distinct:
 * each holds its slot). */
static inline void dr_bvh_sort_keys(uint32_t k[8], int n)
{
    int i, j;
    for (i = 1; i < n; i++) {
        uint32_t x = k[i];
        for (j = i; j > 0 && k[j - 1] > x; j--) k[j] = k[j - 1];
        k[j] = x;
    }
}
#else
static inline void dr_bvh_sort_keys(uint32_t k[8], int n)
{
    DR_BVH_CX(k[0], k[1]);
    DR_BVH_CX(k[2], k[3]);
    DR_BVH_CX(k[0], k[2]);
    DR_BVH_CX(k[1], k[3]);
    DR_BVH_CX(k[1], k[2]);
    if (n <= 4) return;
    DR_BVH_CX(k[4], k[5]);
    DR_BVH_CX(k[6], k[7]);
    DR_BVH_CX(k[4], k[6]);
    DR_BVH_CX(k[5], k[7]);
    DR_BVH_CX(k[5], k[6]);
    /* the two sorted halves merged (Batcher's odd-even merge) */
    DR_BVH_CX(k[0], k[4]);
    DR_BVH_CX(k[1], k[5]);
    DR_BVH_CX(k[2], k[6]);
    DR_BVH_CX(k[3], k[7]);
    DR_BVH_CX(k[2], k[4]);
    DR_BVH_CX(k[3], k[5]);
    DR_BVH_CX(k[1], k[2]);
    DR_BVH_CX(k[3], k[4]);
    DR_BVH_CX(k[5], k[6]);
}
#endif
#undef DR_BVH_CX

#ifdef DR_BVH_AVX2
/* The children in mask (three or more) of node n, entered at t: all but
 * the nearest pushed, the farthest deepest, each field in one store of the
 * eight lanes in the order of their keys (dr_box_keys_avx2, decreasing; the
 * lanes past the last child pushed land in the stack's room past its top),
 * and fetched; the nearest is left just past the new top for the walk. */
DR_AVX2 __attribute__((always_inline)) static inline void dr_bvh_push_sorted_avx2(dr_bvh_walk *w, const dr_bvh_node *n, const float *t,
                                                   unsigned mask)
{
    __m256i slot = dr_box_keys_avx2(t, mask); /* the permutes read a key's low three bits only: its slot */
    size_t top = w->top, end = top + (size_t)dr_bit_count(mask) - 1, k;
    const __m256i *refs = (const __m256i *)(const void *)n->ref, *counts = (const __m256i *)(const void *)n->count;
    _mm256_storeu_si256((__m256i *)(void *)(w->ref + top), _mm256_permutevar8x32_epi32(_mm256_loadu_si256(refs), slot));
    _mm256_storeu_si256((__m256i *)(void *)(w->count + top),
                        _mm256_permutevar8x32_epi32(_mm256_loadu_si256(counts), slot));
    _mm256_storeu_ps(w->t + top, _mm256_permutevar8x32_ps(_mm256_loadu_ps(t), slot));
    for (k = top; k < end; k++) dr_bvh_fetch(w, w->ref[k], w->count[k]);
    w->top = end;
}
#endif

/* dr_bvh_next_leaf with the default box test (SSE or portable); mesh
 * BVHs instantiate an AVX2 one too (walk.h). */
int dr_bvh_next_leaf_once(dr_bvh_walk *w, const dr_box_ray *br, float tmax, uint32_t *first,
                          uint32_t *count); /* -Os: the one copy (outline.h) */
#if DR_OUTLINED
#define dr_bvh_next_leaf dr_bvh_next_leaf_once
#else
#define DR_WALK_NAME dr_bvh_next_leaf
#define DR_WALK_BOX dr_box_hit
#define DR_WALK_ATTR
#include "accel/bvh/walk.h"
#endif

#endif /* DURER_ACCEL_BVH_H */
