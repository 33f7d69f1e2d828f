/* group_accel.c -- the upper of the two levels: a BVH or a uniform grid over
 * a group's members (objects and instances), each member a box.  Members
 * with unbounded boxes (planes, and instances of groups holding them) stay
 * out of the structure in a list tested on every ray. */
#include "accel/accel.h"
#include "cast.h"
#include "memory.h"
#include "bounds.h"
#include "scene.h"
#include "accel/bvh/bvh.h"
#include "accel/grid/grid.h"

#include <string.h>

#define GROUP_LEAF 2

typedef struct group_accel {
    uint32_t *unbounded; /* member indices */
    size_t unbounded_count;
    dr_bvh bvh;   /* items are member indices */
    dr_grid grid; /* refs are member indices */
} group_accel;

static void group_release(durer_scene *s, dr_group *g)
{
    group_accel *a = (group_accel *)g->accel;
    if (!a) return;
    if (a->unbounded) dr_free(s, a->unbounded, a->unbounded_count * sizeof *a->unbounded);
    dr_bvh_release(s, &a->bvh);
    dr_grid_release(s, &a->grid);
    dr_free(s, a, sizeof *a);
    g->accel = NULL;
}

/* Split the members into bounded (listed in `bounded`, returned count) and
 * unbounded ones (kept in the accel). */
static durer_status split_members(durer_scene *s, const dr_group *g, group_accel *a, uint32_t *bounded, size_t *nb)
{
    size_t k, nu = 0;
    *nb = 0;
    for (k = 0; k < g->count; k++)
        if (!dr_box_is_finite(&g->member_bounds[k])) nu++;
    if (nu) {
        a->unbounded = (uint32_t *)dr_alloc(s, nu * sizeof *a->unbounded);
        if (!a->unbounded) return DURER_ERROR_OUT_OF_MEMORY;
    }
    for (k = 0; k < g->count; k++) {
        if (dr_box_is_finite(&g->member_bounds[k])) bounded[(*nb)++] = (uint32_t)k;
        else a->unbounded[a->unbounded_count++] = (uint32_t)k;
    }
    return DURER_OK;
}

static void remap(uint32_t *v, size_t n, const uint32_t *bounded)
{
    size_t i;
    for (i = 0; i < n; i++) v[i] = bounded[v[i]];
}

/* Split the members, then build the BVH or the grid over the boxes of the
 * bounded ones and map its item numbers back to member indices. */
static durer_status group_build(durer_scene *s, dr_group *g, int grid)
{
    group_accel *a;
    uint32_t *bounded;
    durer_box *boxes;
    size_t nb = 0, i;
    durer_status st;
    g->accel = NULL;
    if (g->count == 0) return DURER_OK;
    a = (group_accel *)dr_calloc(s, 1, sizeof *a);
    bounded = (uint32_t *)dr_alloc(s, g->count * sizeof *bounded);
    boxes = (durer_box *)dr_alloc(s, g->count * sizeof *boxes);
    g->accel = a;
    st = a && bounded && boxes ? split_members(s, g, a, bounded, &nb) : DURER_ERROR_OUT_OF_MEMORY;
    for (i = 0; st == DURER_OK && i < nb; i++) boxes[i] = g->member_bounds[bounded[i]];
    if (st == DURER_OK && nb > 0 && grid) {
        st = dr_grid_build(s, boxes, nb, &a->grid);
        if (st == DURER_OK) remap(a->grid.refs, a->grid.ref_count, bounded);
        if (st == DURER_OK && (a->grid.ids = (uint32_t *)dr_alloc(s, nb * sizeof *a->grid.ids)) == NULL)
            st = DURER_ERROR_OUT_OF_MEMORY;
        if (st == DURER_OK) memcpy(a->grid.ids, bounded, nb * sizeof *a->grid.ids);
    } else if (st == DURER_OK && nb > 0) {
        st = dr_bvh_build(s, boxes, nb, GROUP_LEAF, &a->bvh);
        if (st == DURER_OK) remap(a->bvh.items, a->bvh.item_count, bounded);
    }
    if (bounded) dr_free(s, bounded, g->count * sizeof *bounded);
    if (boxes) dr_free(s, boxes, g->count * sizeof *boxes);
    if (st != DURER_OK) group_release(s, g);
    return st;
}

static durer_status bvh_build(durer_scene *s, dr_group *g) { return group_build(s, g, 0); }
static durer_status grid_build(durer_scene *s, dr_group *g) { return group_build(s, g, 1); }

/* ------------------------------------------------------------- queries */

typedef struct group_query {
    const durer_scene *s;
    const dr_group *g;
    const uint32_t *items;
    const dr_ray *r;
    double tmin;
    int any;
} group_query;

/* Member k; nonzero once an any-hit query has its answer. */
static int test_member(const group_query *q, uint32_t k, dr_best *best)
{
    dr_hit tmp = best->hit;
    if (!dr_member_intersect(q->s, &q->g->members[k], q->r, q->tmin, best->pass, &tmp, q->any)) return 0;
    if (dr_best_take(best, tmp.t, k)) best->hit = tmp;
    return q->any;
}

static int bvh_leaf(const group_query *q, uint32_t first, uint32_t count, dr_best *best)
{
    uint32_t i;
    for (i = first; i < first + count; i++)
        if (test_member(q, q->items[i], best)) return 1;
    return 0;
}

static void bvh_walk(const dr_bvh *bvh, const group_query *q, dr_best *best)
{
    dr_box_ray br;
    dr_bvh_walk w;
    uint32_t first, count;
    dr_box_ray_setup(&br, q->r, q->tmin, q->g->magnitude);
    dr_box_ray_lanes(&br);
    dr_bvh_walk_init(&w, bvh);
    while (dr_bvh_next_leaf(&w, &br, dr_box_tmax(&br, best->t), &first, &count))
        if (bvh_leaf(q, first, count, best)) return;
}

static int grid_item(void *ctx, uint32_t item, dr_best *best) { return test_member((const group_query *)ctx, item, best); }

static int group_intersect(const durer_scene *s, const dr_group *g, const dr_ray *r, double tmin, double tmax,
                           dr_hit *h, int any, int grid)
{
    const group_accel *a = (const group_accel *)g->accel;
    group_query q;
    dr_best best;
    size_t k;
    if (!a) return 0;
    q.s = s;
    q.g = g;
    q.items = a->bvh.items;
    q.r = r;
    q.tmin = tmin;
    q.any = any;
    dr_best_init(&best, h, tmax);
    for (k = 0; k < a->unbounded_count; k++)
        if (test_member(&q, a->unbounded[k], &best)) break;
    if (!(any && best.found)) {
        if (grid) dr_grid_walk(&a->grid, r, tmin, &best, grid_item, &q);
        else if (a->bvh.node_count) bvh_walk(&a->bvh, &q, &best);
    }
    if (best.found) *h = best.hit;
    return best.found;
}

static int bvh_intersect(const durer_scene *s, const dr_group *g, const dr_ray *r, double tmin, double tmax,
                         dr_hit *h, int any)
{
    return group_intersect(s, g, r, tmin, tmax, h, any, 0);
}

static int grid_intersect(const durer_scene *s, const dr_group *g, const dr_ray *r, double tmin, double tmax,
                          dr_hit *h, int any)
{
    return group_intersect(s, g, r, tmin, tmax, h, any, 1);
}

size_t dr_group_accel_bytes(const dr_group *g)
{
    const group_accel *a = (const group_accel *)g->accel;
    if (!a) return 0;
    return sizeof *a + a->unbounded_count * sizeof(uint32_t) + dr_bvh_bytes(&a->bvh) + dr_grid_bytes(&a->grid);
}

const dr_accel_ops dr_accel_bvh_ops = {"bvh", bvh_build, bvh_intersect, group_release};
const dr_accel_ops dr_accel_grid_ops = {"grid", grid_build, grid_intersect, group_release};
