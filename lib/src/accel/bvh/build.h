/* build.h -- the BVH builder, apart from the node layout: binned SAH
 * splits over items (Wald 2007), handed out one task at a time.  A layout
 * (layout.c: the wide nodes traversal walks) asks for the root task, then
 * splits the tasks it chooses; the builder never sees a node.  Items move
 * as tasks split (in place, or a chunked task's to the other of two box
 * buffers), so a leaf is a run [begin, end) of the final item order, ids[]
 * holding each item's index in the caller's array.
 *
 * Boxes are held as four floats (x, y, z and a zero) so that growing one is
 * a min and a max of four lanes, which compilers vectorise.
 *
 * Threads: a task of DR_BVH_CHUNKED items or more is binned and partitioned
 * in fixed chunks of items, the chunks spread over bd->threads threads;
 * smaller tasks are done by the calling thread.  Which algorithm a task
 * gets depends on its size only, never on the thread count, so the tree is
 * the same, to the byte, for any number of threads.  Only the thread that
 * owns the builder may split such large tasks; smaller tasks over disjoint
 * item ranges may be split by several threads at once. */
#ifndef DURER_ACCEL_BVH_BUILD_H
#define DURER_ACCEL_BVH_BUILD_H

#include "accel/bvh/bvh.h"

/* Items per chunk of a chunked pass, and the smallest chunked task. */
#define DR_BVH_CHUNK 16384u
#define DR_BVH_CHUNKED (4u * DR_BVH_CHUNK)

typedef struct dr_fbox {
    float lo[4], hi[4];
} dr_fbox;

typedef struct dr_bvh_split {
    int axis, bin; /* items with bin < `bin` go left; axis -1 = no split */
    float cost;
} dr_bvh_split;

/* A node to build: items [begin, end), their bounds and centroid bounds
 * (centroids are doubled: lo + hi), its split once decided, and whether it
 * is a leaf.  node is the layout's, untouched by the builder. */
typedef struct dr_bvh_task {
    dr_fbox bounds, centroids;
    uint32_t node, begin, end, depth;
    dr_bvh_split s;
    int leaf;
    int buffer; /* which of the builder's two box buffers holds its items */
} dr_bvh_task;

typedef struct dr_bvh_item {
    dr_fbox b;
} dr_bvh_item;

typedef struct dr_bvh_chunk dr_bvh_chunk; /* one chunk's bins or partition (build.c) */

typedef struct dr_bvh_builder {
    dr_bvh_item *boxes[2]; /* [1] only when n >= DR_BVH_CHUNKED */
    uint32_t *ids; /* the caller's; moves along with items */
    size_t n;
    int max_leaf, threads;
    int bins; /* per axis at most: by the scene's DURER_OPTION_BVH_QUALITY */
    dr_bvh_task root; /* all items, decided */
    /* Only when n >= DR_BVH_CHUNKED (a chunked partition moves a task's
     * boxes from one buffer to the other): where its ids wait before they
     * go back, and each chunk's results. */
    uint32_t *scratch_ids;
    dr_bvh_chunk *chunks;
    size_t chunk_count;
} dr_bvh_builder;

/* Items from n double boxes (boxes) or n triangles (v, stride, idx), rounded
 * outward to floats; ids[i] = i; the root task decided; binned as the
 * scene's DURER_OPTION_BVH_QUALITY says (8 bins, or 32 for HIGH).  Uses up to
 * `threads` threads (>= 1) here and in every chunked task.  Fails only for
 * lack of memory or past 2^31 items. */
durer_status dr_bvh_builder_init(durer_scene *s, dr_bvh_builder *bd, const durer_box *boxes, const double *v,
                                 size_t stride, const uint32_t *idx, size_t n, int max_leaf, int threads,
                                 uint32_t *ids);
void dr_bvh_builder_free(durer_scene *s, dr_bvh_builder *bd);
/* Split t by its split (halved by count when it has none) into left and
 * right, each decided; left may be t itself. */
void dr_bvh_split_task(dr_bvh_builder *bd, const dr_bvh_task *t, dr_bvh_task *left, dr_bvh_task *right);
/* Half the surface area of a box: the SAH's measure, and the layout's. */
float dr_fbox_half_area(const dr_fbox *b);

#endif
