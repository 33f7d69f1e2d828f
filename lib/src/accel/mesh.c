/* mesh_accel.c -- the structure over one mesh's triangles (the lower of the
 * two levels), built once per mesh at commit, however often the mesh is
 * instanced.  A BVH by default; a uniform grid with --accel grid; none (the
 * mesh's own loop) with --accel none or for a handful of triangles.
 *
 * The BVH keeps each triangle's three vertex indices and its number in leaf
 * order (16 bytes), so a leaf reads one run of memory; vertices stay in the
 * mesh's own array, in double.  The default watertight test is inlined in
 * the leaf loop (shapes/watertight.h, the very operations of the kernel);
 * other methods go through the shared kernel dr_triangle_hit. */
#include "accel/accel.h"
#include "bounds.h"
#include "memory.h"
#include "accel/mesh.h"

#include <string.h>

/* The bounds of every triangle (NULL when out of memory). */
static durer_box *triangle_boxes(durer_scene *s, const dr_mesh *m)
{
    durer_box *boxes = (durer_box *)dr_alloc(s, m->nt * sizeof *boxes);
    size_t k;
    if (!boxes) return NULL;
    for (k = 0; k < m->nt; k++) {
        const uint32_t *t = m->idx + 3 * k;
        boxes[k].min = boxes[k].max = m->v[t[0]];
        dr_box_grow(&boxes[k], m->v[t[1]]);
        dr_box_grow(&boxes[k], m->v[t[2]]);
    }
    return boxes;
}

/* The BVH's item map is folded into tris (vertex indices in leaf order). */
static durer_status fold_items(durer_scene *s, const dr_mesh *m, mesh_accel *a)
{
    size_t k;
    a->tris = (uint32_t *)dr_alloc(s, 4 * m->nt * sizeof *a->tris);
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

static durer_status build(durer_scene *s, const dr_mesh *m, mesh_accel *a)
{
    durer_box *boxes;
    durer_status st;
    if (a->kind != DURER_ACCEL_GRID) {
        a->avx2 = dr_bvh_avx2();
        st = dr_bvh_build_triangles(s, m->v, m->idx, m->nt, MESH_LEAF, &a->bvh);
        if (st == DURER_OK) st = fold_items(s, m, a);
        a->bytes = dr_bvh_bytes(&a->bvh) + 4 * m->nt * sizeof *a->tris;
        return st;
    }
    boxes = triangle_boxes(s, m);
    if (!boxes) return DURER_ERROR_OUT_OF_MEMORY;
    st = dr_grid_build(s, boxes, m->nt, &a->grid);
    a->bytes = dr_grid_bytes(&a->grid);
    dr_free(s, boxes, m->nt * sizeof *boxes);
    return st;
}

durer_status dr_mesh_accel_build(durer_scene *s, dr_object *o)
{
    dr_mesh *m = &o->u.mesh;
    int kind = dr_mesh_accel_choose(s, m);
    mesh_accel *a;
    durer_status st;
    m->accel = NULL;
    m->accel_kind = DURER_ACCEL_NONE;
    if (kind == DURER_ACCEL_NONE) return DURER_OK;
    a = (mesh_accel *)dr_calloc(s, 1, sizeof *a);
    if (!a) return DURER_ERROR_OUT_OF_MEMORY;
    a->kind = kind;
    m->accel = a;
    m->accel_kind = kind;
    st = build(s, m, a);
    if (st != DURER_OK) dr_mesh_accel_release(s, o);
    return st;
}

void dr_mesh_accel_release(durer_scene *s, dr_object *o)
{
    dr_mesh *m = &o->u.mesh;
    mesh_accel *a = (mesh_accel *)m->accel;
    if (!a) return;
    dr_bvh_release(s, &a->bvh);
    if (a->tris) dr_free(s, a->tris, 4 * m->nt * sizeof *a->tris);
    dr_grid_release(s, &a->grid);
    dr_free(s, a, sizeof *a);
    m->accel = NULL;
    m->accel_kind = DURER_ACCEL_NONE;
}

size_t dr_mesh_accel_bytes(const dr_mesh *m)
{
    const mesh_accel *a = (const mesh_accel *)m->accel;
    return a ? a->bytes : 0;
}

/* ------------------------------------------------------------- queries */

/* The BVH walk with the default box test, and with AVX2 where the machine
 * has it (the same walk, compiled twice). */
#define MESH_WALK_NAME bvh_walk
#define MESH_WALK_NEXT dr_bvh_next_leaf
#define MESH_WALK_ATTR
#define MESH_WALK_LANES dr_box_ray_lanes
#define MESH_WALK_LEAF leaf
#include "accel/bvh/mesh_walk.h"
#ifdef DR_BVH_AVX2
#define DR_WALK_NAME dr_bvh_next_leaf_avx2
#define DR_WALK_BOX dr_box_hit_avx2
#define DR_WALK_ATTR DR_AVX2
#include "accel/bvh/walk.h"
#define MESH_WALK_NAME bvh_walk_avx2
#define MESH_WALK_NEXT dr_bvh_next_leaf_avx2
#define MESH_WALK_ATTR DR_AVX2
#define MESH_WALK_LANES dr_box_ray_lanes_avx2
#define MESH_WALK_LEAF leaf
#include "accel/bvh/mesh_walk.h"
#else
#define bvh_walk_avx2 bvh_walk
#endif

static int grid_item(void *ctx, uint32_t item, dr_best *best)
{
    const mesh_query *q = (const mesh_query *)ctx;
    test_triangle(q, q->m->idx + 3 * (size_t)item, item, best);
    return 0;
}

int dr_mesh_accel_intersect(const durer_scene *s, const dr_object *o, const dr_ray *r, double tmin, double tmax,
                            dr_hit *h)
{
    const dr_mesh *m = &o->u.mesh;
    const mesh_accel *a = (const mesh_accel *)m->accel;
    mesh_query q;
    dr_best best;
    if (!dr_box_meets(r, &o->bounds, m->magnitude, tmin, tmax)) return 0; /* before any set-up */
    query_setup(&q, s, m, r, tmin);
    dr_best_init(&best, h, tmax);
    if (a->kind == DURER_ACCEL_GRID) dr_grid_walk(&a->grid, r, tmin, &best, grid_item, &q);
    else if (a->avx2) bvh_walk_avx2(a, &q, &best);
    else bvh_walk(a, &q, &best);
    return mesh_hit(m, &best, h);
}
