/* mesh.c -- the BVH's own mesh level: built over the triangles directly
 * (no boxes array), the item map folded into the triangle records, and the
 * default watertight test inlined in the leaf loop (shapes/watertight.h,
 * the very operations of the kernel; other methods go through the shared
 * kernel dr_triangle_hit), behind the float leaf filter in builds that
 * have it (leaf_filter.h).  The walk is compiled twice, with AVX2 where
 * the machine has it (and there once more for plain rays: box_ray.h's
 * dr_box_ray_plain). */
#include "accel/accel.h"
#include "memory.h"
#include "accel/bvh/mesh.h"
#include "accel/slab_avx2.h"

#include <string.h>

#ifdef DR_LEAF_FILTER_STATS
unsigned long long dr_leaf_filter_stats[2];
#endif

/* The BVH's item map is folded into tris (vertex indices in leaf order). */
static durer_status fold_items(durer_scene *s, const dr_mesh *m, dr_mesh_bvh *a)
{
    size_t k;
    a->tris = (uint32_t *)dr_alloc_array(s, m->nt, 4 * sizeof *a->tris);
    if (!a->tris) return DURER_ERROR_OUT_OF_MEMORY;
    for (k = 0; k < m->nt; k++) {
        uint32_t t = a->bvh.items[k];
        memcpy(a->tris + 4 * k, m->idx + 3 * (size_t)t, 3 * sizeof *a->tris);
        a->tris[4 * k + 3] = t;
    }
    dr_free(s, a->bvh.items, a->bvh.item_count * sizeof *a->bvh.items);
    a->bvh.items = NULL;
    a->bvh.item_count = 0;
    return DURER_OK;
}

static void mesh_bvh_release(durer_scene *s, dr_object *o)
{
    dr_mesh *m = &o->u.mesh;
    dr_mesh_bvh *a = (dr_mesh_bvh *)m->accel;
    if (!a) return;
    dr_bvh_release(s, &a->bvh);
    if (a->tris) dr_free(s, a->tris, 4 * m->nt * sizeof *a->tris);
    dr_leaf_floats_release(s, &a->floats);
    dr_free(s, a, sizeof *a);
    m->accel = NULL;
}

static durer_status mesh_bvh_build(durer_scene *s, dr_object *o, const dr_index_ops *index)
{
    dr_mesh *m = &o->u.mesh;
    dr_mesh_bvh *a = (dr_mesh_bvh *)dr_calloc(s, 1, sizeof *a);
    durer_status st;
    (void)index; /* its own build, over the triangles */
    if (!a) return DURER_ERROR_OUT_OF_MEMORY;
    m->accel = a;
    a->avx2 = dr_bvh_avx2();
    st = dr_bvh_build_triangles(s, m->v, m->stride, m->idx, m->nt, MESH_LEAF, &a->bvh);
    if (st == DURER_OK) st = fold_items(s, m, a);
    if (st == DURER_OK && DR_LEAF_FILTER)
        st = dr_leaf_floats_build(s, m->v, m->stride, m->nv, a->tris, m->nt, &a->floats);
    a->bytes = dr_bvh_bytes(&a->bvh) + 4 * m->nt * sizeof *a->tris + a->floats.count * sizeof *a->floats.v;
    if (st != DURER_OK) mesh_bvh_release(s, o);
    return st;
}

static void mesh_bvh_stats(const dr_mesh *m, durer_accel_stats *out)
{
    const dr_mesh_bvh *a = (const dr_mesh_bvh *)m->accel;
    out->bytes = sizeof *a + a->bytes;
    out->nodes = a->bvh.node_count;
}

/* The walk with the default box test, and with AVX2 where the machine has
 * it (the same walk, compiled twice). */
#define MESH_WALK_NAME walk
#define MESH_WALK_NEXT dr_bvh_next_leaf
#define MESH_WALK_ATTR
#define MESH_WALK_SETUP dr_box_ray_setup_lanes
#define MESH_WALK_MEETS dr_box_meets
#define MESH_WALK_LEAF dr_mesh_bvh_leaf
#include "accel/bvh/mesh_walk.h"
#ifdef DR_BVH_AVX2
#define DR_WALK_NAME dr_bvh_next_leaf_avx2
#define DR_WALK_BOX dr_box_hit_avx2
#define DR_WALK_ATTR DR_AVX2
#define DR_WALK_PUSH_SORTED dr_bvh_push_sorted_avx2
#include "accel/bvh/walk.h"
#define DR_WALK_NAME dr_bvh_next_leaf_avx2_plain
#define DR_WALK_BOX dr_box_hit_avx2_plain
#define DR_WALK_ATTR DR_AVX2
#define DR_WALK_PLAIN 1
#define DR_WALK_PUSH_SORTED dr_bvh_push_sorted_avx2
#include "accel/bvh/walk.h"
#define MESH_WALK_NAME walk_avx2
#define MESH_WALK_NEXT dr_bvh_next_leaf_avx2
#define MESH_WALK_NEXT_PLAIN dr_bvh_next_leaf_avx2_plain
#define MESH_WALK_ATTR DR_AVX2
#define MESH_WALK_SETUP dr_box_ray_setup_avx2
#define MESH_WALK_MEETS dr_box_meets_avx2
#define MESH_WALK_LEAF dr_mesh_bvh_leaf
#include "accel/bvh/mesh_walk.h"
#else
#define walk_avx2 walk
#endif

static int mesh_bvh_intersect(const durer_scene *s, const dr_object *o, const dr_ray *r, double tmin, double tmax,
                              dr_hit *h)
{
    const dr_mesh *m = &o->u.mesh;
    const dr_mesh_bvh *a = (const dr_mesh_bvh *)m->accel;
    mesh_query q;
    dr_best best;
    query_ray(&q, m, r, tmin);
    dr_best_init_mesh(&best, tmax);
    if (a->avx2) walk_avx2(s, o, a, &q, &best);
    else walk(s, o, a, &q, &best);
    if (!best.found) return 0; /* then the query's triangle part may not be set up */
    return mesh_hit_normal(m, &best, q.watertight, h);
}

const dr_mesh_accel_ops dr_mesh_bvh_ops = {mesh_bvh_build, mesh_bvh_intersect, mesh_bvh_stats, mesh_bvh_release};
