/* group.c -- the upper of the two levels: any box index (index.h; the BVH,
 * the grid) over a group's members, objects and instances, each member a
 * box.  Members with unbounded boxes (planes, and instances of groups
 * holding them) stay out of the index in a list tested on every ray. */
#include "accel/accel.h"
#include "accel/index.h"
#include "bounds.h"
#include "cast.h"
#include "memory.h"
#include "scene.h"

#define GROUP_LEAF 2

typedef struct group_accel {
    uint32_t *unbounded; /* member indices */
    size_t unbounded_count;
    uint32_t *bounded; /* the member index of each box of the index */
    size_t bounded_count;
    const dr_index_ops *ops;
    void *index;
} group_accel;

static void group_release(durer_scene *s, dr_group *g)
{
    group_accel *a = (group_accel *)g->accel;
    if (!a) return;
    if (a->unbounded) dr_free(s, a->unbounded, a->unbounded_count * sizeof *a->unbounded);
    if (a->bounded) dr_free(s, a->bounded, a->bounded_count * sizeof *a->bounded);
    if (a->ops) a->ops->release(s, a->index);
    dr_free(s, a, sizeof *a);
    g->accel = NULL;
}

/* Split the members into bounded and unbounded ones. */
static durer_status split_members(durer_scene *s, const dr_group *g, group_accel *a)
{
    size_t k, nu = 0;
    for (k = 0; k < g->count; k++)
        if (!dr_box_is_finite(&g->member_bounds[k])) nu++;
    if (nu && !(a->unbounded = (uint32_t *)dr_alloc_array(s, nu, sizeof *a->unbounded)))
        return DURER_ERROR_OUT_OF_MEMORY;
    if (nu < g->count && !(a->bounded = (uint32_t *)dr_alloc_array(s, g->count - nu, sizeof *a->bounded)))
        return DURER_ERROR_OUT_OF_MEMORY;
    for (k = 0; k < g->count; k++) {
        if (dr_box_is_finite(&g->member_bounds[k])) a->bounded[a->bounded_count++] = (uint32_t)k;
        else a->unbounded[a->unbounded_count++] = (uint32_t)k;
    }
    return DURER_OK;
}

/* Split the members, then build the group's kind of index over the boxes
 * of the bounded ones. */
static durer_status group_build(durer_scene *s, dr_group *g)
{
    group_accel *a;
    durer_box *boxes = NULL;
    size_t i;
    durer_status st;
    g->accel = NULL;
    if (g->count == 0) return DURER_OK;
    a = (group_accel *)dr_calloc(s, 1, sizeof *a);
    if (!a) return DURER_ERROR_OUT_OF_MEMORY;
    g->accel = a;
    st = split_members(s, g, a);
    if (st == DURER_OK && a->bounded_count > 0) {
        boxes = (durer_box *)dr_alloc_array(s, a->bounded_count, sizeof *boxes);
        if (!boxes) st = DURER_ERROR_OUT_OF_MEMORY;
        for (i = 0; st == DURER_OK && i < a->bounded_count; i++) boxes[i] = g->member_bounds[a->bounded[i]];
        if (st == DURER_OK) {
            a->ops = dr_accel_index_of(g->accel_kind);
            st = a->ops->build(s, boxes, a->bounded_count, GROUP_LEAF, &a->index);
            if (st != DURER_OK) a->ops = NULL;
        }
        if (boxes) dr_free(s, boxes, a->bounded_count * sizeof *boxes);
    }
    if (st != DURER_OK) group_release(s, g);
    return st;
}

/* ------------------------------------------------------------- queries */

typedef struct group_query {
    const durer_scene *s;
    const dr_group *g;
    const uint32_t *bounded;
    const dr_ray *r;
    double tmin;
    int any;
} group_query;

/* Member k; nonzero once an any-hit query has its answer.  The member
 * index is the rank of a tie, as in the loop over members (none.c). */
static int test_member(const group_query *q, uint32_t k, dr_best *best)
{
    dr_hit tmp = best->hit;
    if (!dr_member_intersect(q->s, &q->g->members[k], q->r, q->tmin, best->pass, &tmp, q->any)) return 0;
    if (dr_best_take(best, tmp.t, k)) best->hit = tmp;
    return q->any;
}

static int index_item(void *ctx, uint32_t item, dr_best *best)
{
    const group_query *q = (const group_query *)ctx;
    return test_member(q, q->bounded[item], best);
}

static int group_intersect(const durer_scene *s, const dr_group *g, const dr_ray *r, double tmin, double tmax,
                           dr_hit *h, int any)
{
    const group_accel *a = (const group_accel *)g->accel;
    group_query q;
    dr_best best;
    size_t k;
    if (!a) return 0;
    q.s = s;
    q.g = g;
    q.bounded = a->bounded;
    q.r = r;
    q.tmin = tmin;
    q.any = any;
    dr_best_init(&best, h, tmax);
    for (k = 0; k < a->unbounded_count; k++)
        if (test_member(&q, a->unbounded[k], &best)) break;
    if (!(any && best.found) && a->ops) a->ops->walk(a->index, r, tmin, g->magnitude, &best, index_item, &q);
    if (best.found) *h = best.hit;
    return best.found;
}

void dr_group_accel_stats(const dr_group *g, durer_accel_stats *out)
{
    const group_accel *a = (const group_accel *)g->accel;
    if (!a) return;
    if (a->ops) a->ops->stats(a->index, out);
    out->bytes += sizeof *a + (a->unbounded_count + a->bounded_count) * sizeof(uint32_t);
}

const dr_accel_ops dr_accel_index_ops = {group_build, group_intersect, group_release};
