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
 * are found, so that subtrees entered beyond it are skipped. */
typedef struct dr_bvh_entry {
    uint32_t ref, count;
    float t;
} dr_bvh_entry;
typedef struct dr_bvh_walk {
    const dr_bvh_node *nodes;
    int top;
    dr_bvh_entry stack[(DR_BVH_WIDTH - 1) * DR_BVH_MAX_DEPTH + DR_BVH_WIDTH];
} dr_bvh_walk;

static inline void dr_bvh_walk_init(dr_bvh_walk *w, const dr_bvh *bvh)
{
    w->nodes = bvh->nodes;
    w->top = 0;
    if (!bvh->node_count) return;
    w->stack[0].ref = 0;
    w->stack[0].count = 0;
    w->stack[0].t = -INFINITY;
    w->top = 1;
}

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

static inline void dr_bvh_push(dr_bvh_walk *w, const dr_bvh_node *n, int i, float t)
{
    dr_bvh_entry *e = &w->stack[w->top++];
    e->ref = n->ref[i];
    e->count = n->count[i];
    e->t = t;
}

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
