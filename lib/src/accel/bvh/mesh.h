/* mesh.h -- the BVH's own mesh level (bvh/mesh.c), shared with bundles
 * (bundle.c): each triangle's three vertex indices and its number kept in
 * leaf order (16 bytes), so a leaf reads one run of memory. */
#ifndef DURER_ACCEL_BVH_MESH_H
#define DURER_ACCEL_BVH_MESH_H

#include "accel/bvh/bvh.h"
#include "accel/mesh.h"

typedef struct dr_mesh_bvh {
    int avx2; /* walk with AVX2 */
    dr_bvh bvh;
    uint32_t *tris; /* 4 per triangle in leaf order: v0, v1, v2 indices, triangle number */
    size_t bytes;
} dr_mesh_bvh;

/* A leaf's `count` triangles, records tri[0..], one after the other; 1 if
 * the best hit changed. */
DR_FORCE_INLINE int dr_mesh_bvh_leaf(const mesh_query *q, const uint32_t *tri, uint32_t count, dr_best *best)
{
    const uint32_t *end = tri + 4 * (size_t)count;
    int better = 0;
    for (; tri < end; tri += 4) better |= test_triangle(q, tri, tri[3], best);
    return better;
}

#endif
