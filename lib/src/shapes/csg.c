/* csg.c -- CSG objects by ray casting (the lecture's way): every child
 * reports the spans where the line is inside it, the spans are combined with
 * the set operation (csg_sets.c), and the first boundary of the result in
 * (tmin, tmax) is the hit.  A CSG object's children are the members of its
 * children group: objects, nested CSG objects, and instances of groups of
 * solids (such a group is the union of its members).
 *
 * Rules (docs/scene-format.md, section CSG): spans are closed and the set
 * operations regularised, so a tangent ray or a zero-length span adds
 * nothing and coincident surfaces leave no boundary inside the result; where
 * two children change at one t, the earlier child's surface is reported.
 * Transformed children are intersected with the unnormalised object-space
 * ray, whatever DURER_OPTION_TRANSFORM_METHOD says, so t is shared by all. */
#include "matrix.h"
#include "cast.h"
#include "vec.h"
#include "error_bound.h"
#include "bounds.h"
#include "memory.h"
#include "shapes/csg_sets.h"
#include "accel/slab.h"
#include "world.h"

/* ------------------------------------------------------------ validation */

/* Whether an object is a solid; at commit (csg = the CSG object) meshes
 * know whether they are closed, before it (csg = DURER_INVALID_ID) not. */
static durer_status check_solid(durer_scene *s, uint32_t id, uint32_t csg)
{
    const dr_object *o = &s->objects[id];
    const dr_shape_ops *ops = dr_shape_ops_of(o->type);
    if (csg != DURER_INVALID_ID && o->type == DURER_OBJECT_MESH && !o->u.mesh.closed)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT,
                        "commit: CSG object %u: object %u is a mesh that is not closed, which is not a solid",
                        (unsigned)csg, (unsigned)id);
    if (ops->spans) return DURER_OK;
    if (csg != DURER_INVALID_ID)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT,
                        "commit: CSG object %u: object %u is a %s, which is not a solid", (unsigned)csg, (unsigned)id,
                        ops->name);
    return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "durer_scene_add_csg: object %u is a %s, which is not a solid",
                    (unsigned)id, ops->name);
}

/* Every object reachable from members first.. of group gi through
 * instances is a solid (nested CSG objects are checked on their own).
 * `seen` (one flag per group, allocated on first need) visits each group
 * once, so shared subgraphs cost nothing twice and cycles end.  Before
 * commit the graph may be deeper than commit allows (it will refuse it):
 * the walk stops at DURER_MAX_NESTING to keep the C stack bounded. */
static durer_status check_members(durer_scene *s, uint32_t gi, size_t first, uint32_t csg, unsigned char **seen,
                                  int depth)
{
    const dr_group *g = &s->groups[gi];
    size_t k;
    for (k = first; k < g->count; k++) {
        const durer_member *m = &g->members[k];
        durer_status st;
        if (m->kind == DURER_MEMBER_OBJECT) {
            st = check_solid(s, m->id, csg);
        } else {
            uint32_t child = s->instances[m->id].child;
            if (!*seen && !(*seen = (unsigned char *)dr_calloc(s, s->group_count, 1))) return DURER_ERROR_OUT_OF_MEMORY;
            if ((*seen)[child] || depth >= DURER_MAX_NESTING) continue;
            (*seen)[child] = 1;
            st = check_members(s, child, 0, csg, seen, depth + 1);
        }
        if (st != DURER_OK) return st;
    }
    return DURER_OK;
}

static durer_status check_group(durer_scene *s, uint32_t gi, size_t first, uint32_t csg)
{
    unsigned char *seen = NULL;
    durer_status st = check_members(s, gi, first, csg, &seen, 0);
    if (seen) dr_free(s, seen, s->group_count);
    return st;
}

durer_status dr_csg_check_children(durer_scene *s, uint32_t children, size_t first)
{
    return check_group(s, children, first, DURER_INVALID_ID);
}

durer_status dr_csg_make(durer_scene *s, dr_object *o, int op, uint32_t children)
{
    dr_group *g = &s->groups[children];
    durer_status st;
    size_t k;
    if (op != DURER_CSG_UNION && op != DURER_CSG_INTERSECTION && op != DURER_CSG_DIFFERENCE)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT,
                        "durer_scene_add_csg: operation %d is not union (0), intersection (1) or difference (2)", op);
    if (g->csg_owner)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT,
                        "durer_scene_add_csg: group %u already holds the children of another CSG object",
                        (unsigned)children);
    for (k = 0; k < s->instance_count; k++)
        if (s->instances[k].child == children)
            return dr_error(s, DURER_ERROR_INVALID_ARGUMENT,
                            "durer_scene_add_csg: group %u is drawn by instance %lu, so it cannot hold a CSG "
                            "object's children",
                            (unsigned)children, (unsigned long)k);
    /* What is already there; members added later are checked at commit. */
    if ((st = dr_csg_check_children(s, children, 0)) != DURER_OK) return st;
    o->u.csg.op = op;
    o->u.csg.children = children;
    o->bounds = dr_box_empty();
    g->csg_owner = 1;
    return DURER_OK;
}

/* The overlap of the children's bounds, or the empty box. */
static durer_box overlap_bounds(const dr_group *g)
{
    durer_box b = dr_box_infinite();
    size_t k;
    for (k = 0; k < g->count; k++) {
        b.min = dr_vmax(b.min, g->member_bounds[k].min);
        b.max = dr_vmin(b.max, g->member_bounds[k].max);
    }
    if (b.min.x > b.max.x || b.min.y > b.max.y || b.min.z > b.max.z) return dr_box_empty();
    return b;
}

durer_status dr_csg_finish(durer_scene *s, dr_object *o)
{
    uint32_t id = (uint32_t)(o - s->objects);
    const dr_group *g = &s->groups[o->u.csg.children];
    durer_status st;
    if (g->count < 2)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT,
                        "commit: CSG object %u: its children group %u has %lu member%s; CSG needs two or more",
                        (unsigned)id, (unsigned)o->u.csg.children, (unsigned long)g->count, g->count == 1 ? "" : "s");
    if ((st = check_group(s, o->u.csg.children, 0, id)) != DURER_OK) return st;
    o->bounds = dr_csg_bounds(o->u.csg.op, g);
    return DURER_OK;
}

durer_box dr_csg_bounds(int op, const dr_group *g)
{
    switch (op) {
    case DURER_CSG_UNION: return g->bounds;
    case DURER_CSG_INTERSECTION: return overlap_bounds(g);
    default: return g->member_bounds[0];
    }
}

/* ------------------------------------------------------------------ spans */

static int group_spans(const durer_scene *s, int op, const dr_group *g, const dr_ray *r, double t0, double t1,
                       dr_span_list *out);

/* One member's canonical spans, in the space of r, for a window [t0, t1]
 * used only to skip what the ray cannot meet inside it. */
static int member_spans(const durer_scene *s, const durer_member *m, const dr_ray *r, double t0, double t1,
                        dr_span_list *out)
{
    const dr_object *o;
    int st;
    out->n = 0;
    if ((int)m->kind == DR_MEMBER_WORLD) return dr_world_spans(s, m->id, r, t0, t1, out); /* a copy's, world.c */
    if (m->kind == DURER_MEMBER_INSTANCE) {
        const dr_instance *in = &s->instances[m->id];
        dr_ray local;
        double scale;
        size_t k;
        if (!dr_instance_ray(in, r, &local, &scale)) return 0;
        /* The window only skips work: widened, it may hold a little more. */
        if ((st = group_spans(s, DURER_CSG_UNION, &s->groups[in->child], &local, scale == 1 ? t0 : -INFINITY,
                              scale == 1 ? t1 : INFINITY, out)) != 0)
            return st;
        for (k = 0; k < out->n; k++) {
            out->v[k].in.terr /= scale;
            out->v[k].out.terr /= scale;
            out->v[k].in.n = dr_mat_normal(in->inv, out->v[k].in.n);
            out->v[k].out.n = dr_mat_normal(in->inv, out->v[k].out.n);
            dr_mat_point_error(in->m, out->v[k].in.p, out->v[k].in.perr, &out->v[k].in.p, &out->v[k].in.perr);
            dr_mat_point_error(in->m, out->v[k].out.p, out->v[k].out.perr, &out->v[k].out.p, &out->v[k].out.perr);
            out->v[k].in.t /= scale; /* exact: a power of two, and the spans' t are finite or infinite */
            out->v[k].out.t /= scale;
        }
        return 0;
    }
    o = &s->objects[m->id];
    if (o->type == DURER_OBJECT_CSG) return group_spans(s, o->u.csg.op, &s->groups[o->u.csg.children], r, t0, t1, out);
    if ((st = dr_shape_ops_of(o->type)->spans(s, o, r, out)) != 0) return st;
    dr_spans_canonical(out);
    return 0;
}

/* acc = acc op (member m).  Its own frame holds the two lists, so that only
 * the second and later children of a node cost stack. */
static int fold_member(const durer_scene *s, int op, const durer_member *m, const dr_ray *r, double t0, double t1,
                       dr_span_list *acc)
{
    dr_span_list child, result;
    int st;
    dr_spans_init(&child, s);
    dr_spans_init(&result, s);
    st = member_spans(s, m, r, t0, t1, &child);
    if (st == 0) st = dr_spans_combine(op, acc, &child, &result);
    if (st == 0) st = dr_spans_assign(acc, &result);
    dr_spans_free(&child);
    dr_spans_free(&result);
    return st;
}

/* The members of group gi combined by op, left to right.  A member whose
 * bounds the ray misses in [t0, t1] is never intersected: it changes nothing
 * there.  Intersection and difference stop once the result is empty and
 * narrow the window to what is left of it. */
static int group_spans(const durer_scene *s, int op, const dr_group *g, const dr_ray *r, double t0, double t1,
                       dr_span_list *out)
{
    size_t k;
    out->n = 0;
    for (k = 0; k < g->count; k++) {
        double a, b;
        int st;
        if (!dr_box_range(r, &g->member_bounds[k], g->magnitude, t0, t1, &a, &b)) {
            if (op == DURER_CSG_INTERSECTION || (op == DURER_CSG_DIFFERENCE && k == 0)) break;
            continue;
        }
        if (out->n == 0 && (k == 0 || op == DURER_CSG_UNION)) st = member_spans(s, &g->members[k], r, t0, t1, out);
        else st = fold_member(s, op, &g->members[k], r, t0, t1, out);
        if (st != 0) {
            out->n = 0;
            return st;
        }
        if (op != DURER_CSG_UNION) {
            if (out->n == 0) break;
            if (out->v[0].in.t > t0) t0 = out->v[0].in.t;
            if (out->v[out->n - 1].out.t < t1) t1 = out->v[out->n - 1].out.t;
        }
    }
    if (op == DURER_CSG_INTERSECTION && k < g->count) out->n = 0; /* a child was missed or empty */
    return 0;
}

/* The whole line's spans, so that CSG objects nest like any solid. */
static int csg_spans(const durer_scene *s, const dr_object *o, const dr_ray *r, dr_span_list *out)
{
    return group_spans(s, o->u.csg.op, &s->groups[o->u.csg.children], r, -INFINITY, INFINITY, out);
}

int dr_csg_group_spans(const durer_scene *s, int op, const dr_group *g, const dr_ray *r, double t0, double t1,
                       dr_span_list *out)
{
    return group_spans(s, op, g, r, t0, t1, out);
}

/* A boundary surely beyond tmin: by more than its own t's error bound
 * (the child kernel's, which counts the rounding of instances' maps). */
static int beyond(const dr_boundary *b, double tmin)
{
    return b->t > tmin && (!(tmin > -INFINITY) || b->t > tmin + b->terr);
}

/* The first boundary of the result in (tmin, tmax): an entry, or the exit
 * of a span the ray starts inside.  Running out of memory for the spans
 * can only be reported as a miss. */
int dr_csg_group_hit(const durer_scene *s, int op, const dr_group *g, const dr_ray *r, double tmin, double tmax,
                     dr_hit *h)
{
    dr_span_list l;
    const dr_boundary *b = NULL;
    size_t k;
    dr_spans_init(&l, s);
    if (group_spans(s, op, g, r, tmin, tmax, &l) == 0) {
        for (k = 0; k < l.n && !b && l.v[k].in.t < tmax; k++) {
            if (beyond(&l.v[k].in, tmin)) b = &l.v[k].in;
            else if (beyond(&l.v[k].out, tmin) && l.v[k].out.t < tmax) b = &l.v[k].out;
        }
    }
    if (b) {
        h->t = b->t;
        h->n = b->n;
        h->u = h->v = 0;
        h->prim = b->leaf;
        h->p = b->p; /* the child's bound */
        h->perr = b->perr;
        h->material = s->objects[b->leaf].material;
    }
    dr_spans_free(&l);
    return b != NULL;
}

static int csg_intersect(const durer_scene *s, const dr_object *o, const dr_ray *r, double tmin, double tmax, dr_hit *h)
{
    return dr_csg_group_hit(s, o->u.csg.op, &s->groups[o->u.csg.children], r, tmin, tmax, h);
}

static void csg_describe(const dr_object *o, durer_object_info *info)
{
    info->u.csg.op = (durer_csg_op)o->u.csg.op;
    info->u.csg.children = o->u.csg.children;
}

/* Its hit's p and perr come with the boundary (csg_intersect). */
static void csg_hit_surface(const durer_scene *s, const dr_object *o, const dr_ray *r, dr_hit *h)
{
    (void)s, (void)o, (void)r, (void)h;
}

const dr_shape_ops dr_csg_ops = {"CSG object", csg_intersect, csg_spans, NULL, NULL, csg_describe, csg_hit_surface};
