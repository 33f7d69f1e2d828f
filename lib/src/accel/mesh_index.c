/* mesh_index.c -- the mesh level over any box index (dr_index_ops), for
 * structures without one of their own: the grid's row of accel.c's table.
 * (The BVH has its own, bvh/mesh.c; a build without the grid leaves this
 * out, lib/features.mk.) */
#include "accel/accel.h"
#include "bounds.h"
#include "memory.h"
#include "accel/mesh.h"
#include "accel/slab.h"

/* The bounds of every triangle (NULL when out of memory). */
static durer_box *triangle_boxes(durer_scene *s, const dr_mesh *m)
{
    durer_box *boxes = (durer_box *)dr_alloc_array(s, m->nt, sizeof *boxes);
    size_t k;
    if (!boxes) return NULL;
    for (k = 0; k < m->nt; k++) {
        const uint32_t *t = m->idx + 3 * k;
        boxes[k].min = boxes[k].max = dr_mesh_vertex(m, t[0]);
        dr_box_grow(&boxes[k], dr_mesh_vertex(m, t[1]));
        dr_box_grow(&boxes[k], dr_mesh_vertex(m, t[2]));
    }
    return boxes;
}

typedef struct mesh_index {
    const dr_index_ops *ops;
    void *index;
} mesh_index;

static void index_release(durer_scene *s, dr_object *o)
{
    mesh_index *a = (mesh_index *)o->u.mesh.accel;
    if (!a) return;
    a->ops->release(s, a->index);
    dr_free(s, a, sizeof *a);
    o->u.mesh.accel = NULL;
}

static durer_status index_build(durer_scene *s, dr_object *o, const dr_index_ops *ops)
{
    dr_mesh *m = &o->u.mesh;
    mesh_index *a = (mesh_index *)dr_calloc(s, 1, sizeof *a);
    durer_box *boxes;
    durer_status st;
    if (!a) return DURER_ERROR_OUT_OF_MEMORY;
    a->ops = ops;
    m->accel = a;
    boxes = triangle_boxes(s, m);
    st = boxes ? ops->build(s, boxes, m->nt, MESH_LEAF, &a->index) : DURER_ERROR_OUT_OF_MEMORY;
    if (boxes) dr_free(s, boxes, m->nt * sizeof *boxes);
    if (st != DURER_OK) index_release(s, o);
    return st;
}

static void index_stats(const dr_mesh *m, durer_accel_stats *out)
{
    const mesh_index *a = (const mesh_index *)m->accel;
    a->ops->stats(a->index, out);
    out->bytes += sizeof *a;
}

static int triangle_item(void *ctx, uint32_t item, dr_best *best)
{
    const mesh_query *q = (const mesh_query *)ctx;
    test_triangle(q, q->m->idx + 3 * (size_t)item, item, best);
    return 0;
}

static int index_intersect(const durer_scene *s, const dr_object *o, const dr_ray *r, double tmin, double tmax,
                           dr_hit *h)
{
    const dr_mesh *m = &o->u.mesh;
    const mesh_index *a = (const mesh_index *)m->accel;
    mesh_query q;
    dr_best best;
    if (!dr_box_meets(r, &o->bounds, m->magnitude, tmin, tmax)) return 0; /* before any set-up */
    query_setup(&q, s, m, r, tmin);
    dr_best_init_mesh(&best, tmax);
    a->ops->walk(a->index, r, tmin, m->magnitude, &best, triangle_item, &q);
    return mesh_hit_normal(m, &best, q.watertight, h);
}

const dr_mesh_accel_ops dr_mesh_index_ops = {index_build, index_intersect, index_stats, index_release};
