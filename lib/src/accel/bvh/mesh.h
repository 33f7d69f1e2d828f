/* mesh.h -- the BVH's own mesh level (bvh/mesh.c), shared with bundles
 * (bundle.c): each triangle's three vertex indices and its number kept in
 * leaf order (16 bytes), so a leaf reads one run of memory; and, in builds
 * with the leaf filter, the mesh's vertices in float (leaf_filter.h, 12
 * bytes each). */
#ifndef DURER_ACCEL_BVH_MESH_H
#define DURER_ACCEL_BVH_MESH_H

#include "accel/bvh/bvh.h"
#include "accel/mesh.h"

typedef struct dr_mesh_bvh {
    int avx2; /* walk with AVX2 */
    dr_bvh bvh;
    uint32_t *tris; /* 4 per triangle in leaf order: v0, v1, v2 indices, triangle number */
    dr_leaf_floats floats;
    size_t bytes;
} dr_mesh_bvh;

/* Leaves of at most 4 triangles: the SSE filter's lanes. */
typedef char dr_mesh_bvh_leaf_of_four[MESH_LEAF <= 4 ? 1 : -1];

/* The query's leaf filter for this mesh (a ray with the default method). */
static inline void dr_mesh_bvh_filter(mesh_query *q, const dr_mesh_bvh *a)
{
    if (DR_LEAF_FILTER && q->watertight) dr_leaf_filter_setup(&q->filter, &a->floats, q->r);
}

/* A leaf's `count` triangles, records tri[0..], one after the other; 1 if
 * the best hit changed.  The filter drops only triangles the kernel misses,
 * so the kernel sees the others in the same order and the answer is the
 * same bits. */
DR_FORCE_INLINE int dr_mesh_bvh_leaf(const mesh_query *q, const uint32_t *tri, uint32_t count, dr_best *best)
{
    const uint32_t *end = tri + 4 * (size_t)count;
    int better = 0;
    if (DR_LEAF_FILTER && q->filter.on) {
        unsigned keep = dr_leaf_keep(&q->filter, tri, count);
        DR_LEAF_FILTER_COUNT(count, keep);
        for (; keep; keep &= keep - 1) {
            const uint32_t *t = tri + 4 * dr_lowest_bit(keep);
            better |= test_triangle(q, t, t[3], best);
        }
        return better;
    }
    DR_LEAF_FILTER_COUNT(count, (1u << count) - 1);
    for (; tri < end; tri += 4) better |= test_triangle(q, tri, tri[3], best);
    return better;
}

#endif
