/* index.c -- the BVH as a box index (index.h): what the group level walks
 * over its members, and the mesh level over triangles for methods without
 * the BVH's own fast path (bvh/mesh.c). */
#include "memory.h"
#include "accel/index.h"
#include "accel/bvh/bvh.h"

static durer_status bvh_build(durer_scene *s, const durer_box *boxes, size_t n, int max_leaf, void **index)
{
    dr_bvh *b = (dr_bvh *)dr_calloc(s, 1, sizeof *b);
    durer_status st;
    *index = b;
    if (!b) return DURER_ERROR_OUT_OF_MEMORY;
    st = dr_bvh_build(s, boxes, n, max_leaf, b);
    if (st != DURER_OK) {
        dr_free(s, b, sizeof *b);
        *index = NULL;
    }
    return st;
}

/* The walk in a function of its own (noinline: the compiler would inline it),
 * so that a one-item index does not set up its frame: the stack, 32-byte
 * aligned for the ray's lanes. */
#if defined(__GNUC__) && !defined(__OPTIMIZE_SIZE__)
#define BVH_WALK_APART __attribute__((noinline))
#else
#define BVH_WALK_APART
#endif

BVH_WALK_APART static void walk_items(const dr_bvh *bvh, const dr_ray *r, double tmin, double magnitude, dr_best *best,
                                      dr_item_fn fn, void *ctx)
{
    dr_box_ray br;
    dr_bvh_walk w;
    uint32_t first, count, i;
    dr_box_ray_setup_lanes(&br, r, tmin, magnitude);
    dr_bvh_walk_init(&w, bvh);
    while (dr_bvh_next_leaf(&w, &br, dr_box_tmax(&br, best->t), &first, &count))
        for (i = first; i < first + count; i++)
            if (fn(ctx, bvh->items[i], best)) return;
}

static void bvh_walk(const void *index, const dr_ray *r, double tmin, double magnitude, dr_best *best, dr_item_fn fn,
                     void *ctx)
{
    const dr_bvh *bvh = (const dr_bvh *)index;
    if (!bvh->node_count) return;
#ifndef __OPTIMIZE_SIZE__ /* -Os: the minimal core's few bytes (docs/embedding.md); the walk gives the same answer */
    /* one item (a group of one mesh): the walk could only cull it, at the cost of a set-up */
    if (bvh->item_count == 1) {
        fn(ctx, bvh->items[0], best);
        return;
    }
#endif
    walk_items(bvh, r, tmin, magnitude, best, fn, ctx);
}

static void bvh_stats(const void *index, durer_accel_stats *out)
{
    const dr_bvh *b = (const dr_bvh *)index;
    out->bytes = sizeof *b + dr_bvh_bytes(b);
    out->nodes = b->node_count;
}

static void bvh_release(durer_scene *s, void *index)
{
    dr_bvh *b = (dr_bvh *)index;
    if (!b) return;
    dr_bvh_release(s, b);
    dr_free(s, b, sizeof *b);
}

const dr_index_ops dr_bvh_index_ops = {bvh_build, bvh_walk, bvh_stats, bvh_release};
