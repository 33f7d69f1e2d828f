/* world.c -- the lecture's Option 1: transformed primitives re-expressed in
 * world space at commit (DURER_TRANSFORM_WORLD_SPACE).
 *
 * Every path from the root through instances to an object gives one copy,
 * with M the product of the path's matrices and M^-1 the product of their
 * inverses (each checked when added, never one inverse of a product that
 * may be worse conditioned): triangles, polygons and meshes with their
 * vertices through M (a mesh's vertex array once, so that triangles
 * sharing an edge share its transformed endpoints and stay crack-free),
 * polygons and planes with their plane through M^-T, spheres as the
 * quadric M^-T Q M^-1 and boxes as parallelepipeds (shapes/quadric.c,
 * shapes/parallelepiped.c), CSG objects as copies of their own whose
 * children are copies by the same rules (an instance among them as the
 * union of its group's copies), combined by csg.c's span logic.  A mesh
 * instanced k times costs k vertex arrays and k structures (its indices
 * are shared).  An instance of the root whose subtree cannot be copied (a
 * shape whose world form over- or underflows, or a mesh under a mirror in
 * a CSG object: its world winding would turn its spans inside out) stays
 * an instance, cast in object space.
 *
 * The root's casts then walk the world group: the root's own objects, the
 * copies and the kept instances, in the order of the root's members, under
 * a structure of the scene's kind. */
#include "accel/accel.h"
#include "bounds.h"
#include "cast.h"
#include "error_bound.h"
#include "matrix.h"
#include "memory.h"
#include "scene.h"
#include "shapes/csg_sets.h"
#include "shapes/shape.h"
#include "shapes/world_shapes.h"
#include "vec.h"
#include "world.h"

#include <string.h>

enum { COPY_OBJECT, COPY_QUADRIC, COPY_PARALLELEPIPED, COPY_CSG };

/* A group being filled: the world group, or a CSG copy's children. */
typedef struct member_list {
    dr_group group;
    size_t members_cap, bounds_cap;
} member_list;

typedef struct world_copy {
    int kind;
    int mirror;        /* det M < 0: a cross product of world vertices is the negated M^-T normal */
    uint32_t object;   /* the object copied */
    uint32_t instance; /* the innermost instance of its path */
    union {
        dr_object object; /* a triangle, polygon, mesh or plane in world space */
        dr_quadric quadric;
        dr_parallelepiped box;
        struct {
            int op;           /* a CSG object's, or union for an instance among a CSG's children */
            member_list kids; /* copies of its children (members DR_MEMBER_WORLD) */
        } csg;
    } u;
} world_copy;

typedef struct dr_world {
    world_copy *copies;
    size_t count, cap;
    member_list root; /* over the root's objects, the copies and kept instances */
    durer_world_stats stats;
} dr_world;

/* One path: its matrix and inverse, and its innermost instance. */
typedef struct path {
    double m[16], inv[16];
    uint32_t instance;
} path;

static double det3(const double m[16])
{
    return m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) +
           m[2] * (m[4] * m[9] - m[5] * m[8]);
}

/* ------------------------------------------------------------ copies */

static void release_list(durer_scene *s, member_list *l)
{
    dr_free(s, l->group.members, l->members_cap * sizeof *l->group.members);
    dr_free(s, l->group.member_bounds, l->bounds_cap * sizeof *l->group.member_bounds);
    memset(l, 0, sizeof *l);
}

static void release_copy(durer_scene *s, world_copy *c)
{
    dr_object *o = &c->u.object;
    if (c->kind == COPY_CSG) release_list(s, &c->u.csg.kids);
    if (c->kind != COPY_OBJECT) return;
    if (o->type == DURER_OBJECT_POLYGON) dr_free(s, o->u.poly.v, o->u.poly.n * sizeof *o->u.poly.v);
    if (o->type == DURER_OBJECT_MESH) {
        dr_mesh_accel_release(s, o);
        dr_free(s, (void *)o->u.mesh.v, 3 * o->u.mesh.nv * sizeof *o->u.mesh.v);
    }
}

/* The plane n.p = d under M: n' = M^-T n, through the image of a point of
 * it (the image of d n for a unit n), normalised. */
static int plane_copy(dr_plane *out, const dr_plane *p, const path *w)
{
    durer_vec3 n = dr_mat_normal(w->inv, p->n), on = dr_mat_point(w->m, dr_scale(p->n, p->d));
    double len = dr_length(n);
    if (!(len > 0 && len < INFINITY) || !dr_finite3(on)) return 0;
    out->n = dr_scale(n, 1.0 / len);
    out->d = dr_dot(out->n, on);
    return isfinite(out->d);
}

static durer_status polygon_copy(durer_scene *s, dr_object *o, const dr_polygon *p, const path *w, int *ok)
{
    dr_polygon q;
    durer_vec3 n = dr_mat_normal(w->inv, p->normal), c = dr_v3(0, 0, 0);
    double len = dr_length(n), ax, ay, az;
    size_t k;
    *ok = len > 0 && len < INFINITY;
    if (!*ok) return DURER_OK;
    q.v = (durer_vec3 *)dr_alloc_array(s, p->n, sizeof *q.v);
    if (!q.v) return DURER_ERROR_OUT_OF_MEMORY;
    q.n = p->n;
    o->bounds = dr_box_empty();
    for (k = 0; k < p->n; k++) {
        q.v[k] = dr_mat_point(w->m, p->v[k]);
        dr_box_grow(&o->bounds, q.v[k]);
        c = dr_add(c, q.v[k]);
    }
    q.normal = dr_scale(n, 1.0 / len);
    q.d = dr_dot(q.normal, dr_scale(c, 1.0 / (double)p->n)); /* through the centroid of the world vertices */
    ax = fabs(q.normal.x), ay = fabs(q.normal.y), az = fabs(q.normal.z);
    q.drop = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
    o->u.poly = q;
    *ok = dr_finite3(c) && isfinite(q.d);
    if (!*ok) dr_free(s, q.v, q.n * sizeof *q.v);
    return DURER_OK;
}

/* Each vertex once through M, the indices shared with the original, and a
 * structure of its own. */
static durer_status mesh_copy(durer_scene *s, dr_object *o, const dr_mesh *src, const path *w, int *ok)
{
    dr_mesh *m = &o->u.mesh;
    double *v;
    size_t k;
    durer_status st;
    *ok = 1;
    v = (double *)dr_alloc_array(s, 3 * (size_t)src->nv, sizeof *v);
    if (!v) return DURER_ERROR_OUT_OF_MEMORY;
    for (k = 0; k < src->nv; k++) {
        durer_vec3 p = dr_mat_point(w->m, dr_mesh_vertex(src, k));
        v[3 * k] = p.x;
        v[3 * k + 1] = p.y;
        v[3 * k + 2] = p.z;
        if (!dr_finite3(p)) *ok = 0;
    }
    if (!*ok) {
        dr_free(s, v, 3 * src->nv * sizeof *v);
        return DURER_OK;
    }
    memset(m, 0, sizeof *m);
    m->v = v;
    m->stride = 3;
    m->nv = src->nv;
    m->idx = src->idx;
    m->nt = src->nt;
    m->closed = src->closed;
    m->users = 1;
    m->borrowed = 1; /* the mesh's own release never frees it: release_copy does */
    o->bounds = dr_box_empty();
    for (k = 0; k < 3 * m->nt; k++) dr_box_grow(&o->bounds, dr_mesh_vertex(m, m->idx[k]));
    m->magnitude = dr_box_magnitude(&o->bounds);
    st = dr_mesh_accel_build(s, o);
    if (st != DURER_OK) dr_free(s, v, 3 * src->nv * sizeof *v);
    return st;
}

static durer_status add_member(durer_scene *s, member_list *l, int kind, uint32_t id, const durer_box *bounds)
{
    dr_group *g = &l->group;
    durer_status st = dr_reserve(s, (void **)&g->members, &l->members_cap, g->count + 1, sizeof *g->members);
    if (st == DURER_OK)
        st = dr_reserve(s, (void **)&g->member_bounds, &l->bounds_cap, g->count + 1, sizeof *g->member_bounds);
    if (st != DURER_OK) return st;
    g->members[g->count].kind = (durer_member_kind)kind;
    g->members[g->count].id = id;
    g->member_bounds[g->count] = *bounds;
    g->count++;
    return DURER_OK;
}

/* A group's bounds and magnitude from its members' (accel/slab.h). */
static void finish_bounds(dr_group *g)
{
    size_t k;
    g->bounds = dr_box_empty();
    g->magnitude = 0;
    for (k = 0; k < g->count; k++) {
        dr_box_union(&g->bounds, &g->member_bounds[k]);
        g->magnitude = fmax(g->magnitude, dr_box_magnitude(&g->member_bounds[k]));
    }
}

/* A new copy at the end of w->copies (zeroed), its index in *at. */
static durer_status append_copy(durer_scene *s, dr_world *w, size_t *at)
{
    durer_status st = dr_reserve(s, (void **)&w->copies, &w->cap, w->count + 1, sizeof *w->copies);
    if (st != DURER_OK) return st;
    memset(&w->copies[w->count], 0, sizeof *w->copies);
    *at = w->count++;
    return DURER_OK;
}

static durer_status flatten(durer_scene *s, dr_world *w, uint32_t gi, const path *p, member_list *into, int in_csg,
                            int *ok);

#if DURER_FEATURE_CSG
/* Copy `at` as the CSG op of group gi's members along path p: its kids
 * copied into a list of its own (w->copies may move meanwhile), stored
 * even when a kid has no copy, so that release_copy frees it. */
static durer_status csg_copy(durer_scene *s, dr_world *w, size_t at, int op, uint32_t gi, const path *p,
                             durer_box *bounds, int *ok)
{
    member_list kids;
    durer_status st;
    memset(&kids, 0, sizeof kids);
    st = flatten(s, w, gi, p, &kids, 1, ok);
    finish_bounds(&kids.group);
    w->copies[at].kind = COPY_CSG;
    w->copies[at].u.csg.op = op;
    w->copies[at].u.csg.kids = kids;
    if (st == DURER_OK && *ok && kids.group.count == 0) *ok = 0; /* an empty group among a CSG's children */
    if (st == DURER_OK && *ok) *bounds = dr_csg_bounds(op, &kids.group);
    return st;
}
#endif

/* Copy `at` of object id along path w (in_csg: among a CSG copy's
 * children); *ok = 0 when it has no world copy. */
static durer_status make_copy(durer_scene *s, dr_world *wd, size_t at, uint32_t id, const path *w, int in_csg,
                              durer_box *bounds, int *ok)
{
    const dr_object *src = &s->objects[id];
    world_copy *c = &wd->copies[at];
    dr_object *o = &c->u.object;
    durer_status st = DURER_OK;
    c->object = id;
    c->instance = w->instance;
    c->mirror = det3(w->m) < 0;
    c->kind = COPY_OBJECT;
    *o = *src;
    *ok = 1;
    switch (src->type) {
    case DURER_OBJECT_SPHERE:
        c->kind = COPY_QUADRIC;
        *ok = dr_quadric_make(&c->u.quadric, bounds, &src->u.sphere, w->m, w->inv);
        return DURER_OK;
    case DURER_OBJECT_BOX:
        c->kind = COPY_PARALLELEPIPED;
        *ok = dr_parallelepiped_make(&c->u.box, bounds, &src->u.box, w->m, w->inv);
        return DURER_OK;
    case DURER_OBJECT_TRIANGLE:
        o->u.tri.v0 = dr_mat_point(w->m, src->u.tri.v0);
        o->u.tri.v1 = dr_mat_point(w->m, src->u.tri.v1);
        o->u.tri.v2 = dr_mat_point(w->m, src->u.tri.v2);
        o->bounds = dr_box_empty();
        dr_box_grow(&o->bounds, o->u.tri.v0);
        dr_box_grow(&o->bounds, o->u.tri.v1);
        dr_box_grow(&o->bounds, o->u.tri.v2);
        *ok = dr_box_is_finite(&o->bounds);
        break;
    case DURER_OBJECT_PLANE: *ok = plane_copy(&o->u.plane, &src->u.plane, w); break;
    case DURER_OBJECT_POLYGON: st = polygon_copy(s, o, &src->u.poly, w, ok); break;
    case DURER_OBJECT_MESH:
        if (in_csg && c->mirror) { /* its world winding would turn its spans inside out */
            *ok = 0;
            return DURER_OK;
        }
        st = mesh_copy(s, o, &src->u.mesh, w, ok);
        break;
#if DURER_FEATURE_CSG
    case DURER_OBJECT_CSG:
        c->kind = COPY_CSG;
        memset(&c->u.csg, 0, sizeof c->u.csg);
        return csg_copy(s, wd, at, src->u.csg.op, src->u.csg.children, w, bounds, ok);
#endif
    default: *ok = 0; return DURER_OK;
    }
    *bounds = o->bounds;
    return st;
}

/* ------------------------------------------------------------ flattening */

/* Copies of group gi's members along path p, appended to w->copies and
 * listed in `into` (in_csg: a CSG copy's children, where an instance is
 * one member, the union of its group); *ok = 0 (and nothing kept) when one
 * of them has no world copy. */
static durer_status flatten(durer_scene *s, dr_world *w, uint32_t gi, const path *p, member_list *into, int in_csg,
                            int *ok)
{
    const dr_group *g = &s->groups[gi];
    size_t k;
    for (k = 0; k < g->count && *ok; k++) {
        const durer_member *m = &g->members[k];
        durer_status st = DURER_OK;
        durer_box bounds;
        size_t at = 0;
        if (m->kind == DURER_MEMBER_INSTANCE) {
            const dr_instance *in = &s->instances[m->id];
            path q;
            dr_mat_mul(p->m, in->m, q.m);
            dr_mat_mul(in->inv, p->inv, q.inv);
            q.instance = m->id;
            if (!in_csg) {
                st = flatten(s, w, in->child, &q, into, 0, ok);
                if (st != DURER_OK) return st;
                continue;
            }
#if DURER_FEATURE_CSG
            st = append_copy(s, w, &at);
            if (st == DURER_OK) st = csg_copy(s, w, at, DURER_CSG_UNION, in->child, &q, &bounds, ok);
#endif
        } else {
            if ((st = append_copy(s, w, &at)) != DURER_OK) return st;
            st = make_copy(s, w, at, m->id, p, in_csg, &bounds, ok);
            /* a primitive that failed holds nothing of its own (its helpers freed it) but the original's
             * pointers: dropped, never released (a CSG copy's children list is its own: released) */
            if ((st != DURER_OK || !*ok) && w->copies[at].kind != COPY_CSG) w->count--;
        }
        if (st == DURER_OK && *ok) st = add_member(s, into, DR_MEMBER_WORLD, (uint32_t)at, &bounds);
        if (st != DURER_OK) return st;
    }
    return DURER_OK;
}

/* An instance of the root: its copies, or the instance itself when one of
 * its primitives has no world copy (those it made are dropped). */
static durer_status flatten_instance(durer_scene *s, dr_world *w, uint32_t id, const durer_box *bounds)
{
    const dr_instance *in = &s->instances[id];
    size_t first = w->count, members = w->root.group.count;
    path p;
    int ok = 1;
    durer_status st;
    memcpy(p.m, in->m, sizeof p.m);
    memcpy(p.inv, in->inv, sizeof p.inv);
    p.instance = id;
    st = flatten(s, w, in->child, &p, &w->root, 0, &ok);
    if (st == DURER_OK && ok) return DURER_OK;
    while (w->count > first) release_copy(s, &w->copies[--w->count]);
    w->root.group.count = members;
    if (st != DURER_OK) return st;
    w->stats.kept_instances++;
    return add_member(s, &w->root, DURER_MEMBER_INSTANCE, id, bounds);
}

/* The copies group gi makes per path into it, added to *n (a CSG object
 * and an instance among its children one each, and their members'); stops
 * once past DR_WORLD_MAX_COPIES, so that a hostile graph (two instances a
 * level, 128 levels) is refused after at most that many steps. */
static void count_copies(const durer_scene *s, uint32_t gi, int in_csg, size_t *n)
{
    const dr_group *g = &s->groups[gi];
    size_t k;
    for (k = 0; k < g->count && *n <= DR_WORLD_MAX_COPIES; k++) {
        const durer_member *m = &g->members[k];
        if (m->kind == DURER_MEMBER_INSTANCE) {
            *n += (size_t)in_csg;
            count_copies(s, s->instances[m->id].child, in_csg, n);
        } else {
            ++*n;
            if (s->objects[m->id].type == DURER_OBJECT_CSG) count_copies(s, s->objects[m->id].u.csg.children, 1, n);
        }
    }
}

static durer_status build_world(durer_scene *s, dr_world *w)
{
    const dr_group *root = &s->groups[DURER_ROOT_GROUP];
    dr_group *g = &w->root.group;
    size_t k;
    int kind;
    size_t n = 0;
    durer_status st = DURER_OK;
    count_copies(s, DURER_ROOT_GROUP, 0, &n);
    if (n > DR_WORLD_MAX_COPIES)
        return dr_error(s, DURER_ERROR_LIMIT,
                        "commit: the world-space transform method would copy more than %u primitives (instances "
                        "of instances multiply them); use an object-space method",
                        DR_WORLD_MAX_COPIES);
    for (k = 0; k < root->count && st == DURER_OK; k++) {
        const durer_member *m = &root->members[k];
        if (m->kind == DURER_MEMBER_INSTANCE) st = flatten_instance(s, w, m->id, &root->member_bounds[k]);
        else st = add_member(s, &w->root, DURER_MEMBER_OBJECT, m->id, &root->member_bounds[k]);
    }
    if (st != DURER_OK) return st;
    finish_bounds(g);
    for (k = 0; k < w->count; k++)
        if (w->copies[k].kind == COPY_OBJECT && w->copies[k].u.object.type == DURER_OBJECT_MESH)
            w->stats.triangles += w->copies[k].u.object.u.mesh.nt;
        else if (w->copies[k].kind == COPY_OBJECT && w->copies[k].u.object.type == DURER_OBJECT_TRIANGLE)
            w->stats.triangles++;
    w->stats.copies = w->count;
    kind = s->options[DURER_OPTION_ACCEL];
    if (kind == DURER_ACCEL_AUTO) kind = dr_accel_choose(s, g);
    g->accel_kind = kind;
    return dr_accel_ops_of(kind)->build(s, g);
}

durer_status dr_world_build(durer_scene *s)
{
    const dr_group *root = &s->groups[DURER_ROOT_GROUP];
    size_t k, before = s->memory;
    int instanced = 0;
    durer_status st;
    if (s->methods.transform != DURER_TRANSFORM_WORLD_SPACE) return DURER_OK;
    for (k = 0; k < root->count; k++) instanced |= root->members[k].kind == DURER_MEMBER_INSTANCE;
    if (!instanced) return DURER_OK;
    s->world = (dr_world *)dr_calloc(s, 1, sizeof *s->world);
    if (!s->world) return DURER_ERROR_OUT_OF_MEMORY;
    st = build_world(s, s->world);
    if (st != DURER_OK) {
        dr_world_release(s);
        return st;
    }
    s->world->stats.bytes = s->memory - before;
    return DURER_OK;
}

void dr_world_release(durer_scene *s)
{
    dr_world *w = s->world;
    size_t k;
    if (!w) return;
    if (w->root.group.accel) dr_accel_ops_of(w->root.group.accel_kind)->release(s, &w->root.group);
    for (k = 0; k < w->count; k++) release_copy(s, &w->copies[k]);
    dr_free(s, w->copies, w->cap * sizeof *w->copies);
    release_list(s, &w->root);
    dr_free(s, w, sizeof *w);
    s->world = NULL;
}

const dr_group *dr_world_root(const durer_scene *s)
{
    return s->world ? &s->world->root.group : &s->groups[DURER_ROOT_GROUP];
}

/* A copy's hit point on its surface and the bound (dr_hit.p, perr; see
 * docs/accuracy.md, "Error bounds and spawned rays"), found once for the
 * hit a cast keeps.  Every copy is its own shape in world space, and the
 * bound is against the copy, the surface its kernel meets and refuses an
 * uncertain t on: a triangle's, mesh's, polygon's or plane's surface op,
 * the quadric's reprojection, the parallelepiped's face plane. */
void dr_world_surface(const durer_scene *s, const dr_ray *r, dr_hit *h)
{
    const world_copy *c = &s->world->copies[h->world_copy];
    switch (c->kind) {
    case COPY_QUADRIC: dr_quadric_surface(&c->u.quadric, r, h->t, &h->p, &h->perr); break;
    case COPY_PARALLELEPIPED: dr_parallelepiped_surface(&c->u.box, r, h->t, h->n, &h->p, &h->perr); break;
    case COPY_CSG: break; /* the boundary's, set by dr_csg_group_hit */
    default: dr_shape_ops_of(c->u.object.type)->surface(s, &c->u.object, r, h);
    }
}

int dr_world_intersect(const durer_scene *s, uint32_t id, const dr_ray *r, double tmin, double tmax, dr_hit *h)
{
    const world_copy *c = &s->world->copies[id];
    int found;
    switch (c->kind) {
    case COPY_QUADRIC: found = dr_quadric_intersect(&c->u.quadric, r, tmin, tmax, h); break;
    case COPY_PARALLELEPIPED: found = dr_parallelepiped_intersect(&c->u.box, r, tmin, tmax, h); break;
#if DURER_FEATURE_CSG
    case COPY_CSG: found = dr_csg_group_hit(s, c->u.csg.op, &c->u.csg.kids.group, r, tmin, tmax, h); break;
#endif
    default:
        found = dr_shape_ops_of(c->u.object.type)->intersect(s, &c->u.object, r, tmin, tmax, h);
        /* the world vertices' cross product is det(M) M^-T n: Option 2's normal, negated under a mirror */
        if (found && c->mirror && c->u.object.type != DURER_OBJECT_PLANE && c->u.object.type != DURER_OBJECT_POLYGON)
            h->n = dr_neg(h->n);
    }
    if (!found) return 0;
    h->object = c->object;
    h->instance = c->instance;
    h->world_copy = id; /* its surface is found once the cast keeps it (dr_hit_surface) */
    if (c->kind != COPY_CSG) h->material = s->objects[c->object].material; /* CSG reports its leaf's */
    return 1;
}

#if DURER_FEATURE_CSG
int dr_world_spans(const durer_scene *s, uint32_t id, const dr_ray *r, double t0, double t1, dr_span_list *out)
{
    const world_copy *c = &s->world->copies[id];
    dr_span span;
    size_t k;
    int st = 0;
    switch (c->kind) {
    case COPY_CSG: return dr_csg_group_spans(s, c->u.csg.op, &c->u.csg.kids.group, r, t0, t1, out);
    case COPY_QUADRIC:
        if (dr_quadric_span(&c->u.quadric, r, &span)) st = dr_spans_push(out, &span);
        break;
    case COPY_PARALLELEPIPED:
        if (dr_parallelepiped_span(&c->u.box, r, &span)) st = dr_spans_push(out, &span);
        break;
    default: st = dr_shape_ops_of(c->u.object.type)->spans(s, &c->u.object, r, out);
    }
    if (st != 0) return st;
    for (k = 0; k < out->n; k++) out->v[k].in.leaf = out->v[k].out.leaf = c->object; /* the copied object's id */
    dr_spans_canonical(out);
    return 0;
}
#endif

durer_status durer_scene_world_stats(const durer_scene *s, durer_world_stats *out)
{
    if (!s || !out) return DURER_ERROR_INVALID_ARGUMENT;
    if (!s->committed) return DURER_ERROR_NOT_COMMITTED;
    memset(out, 0, sizeof *out);
    if (s->world) *out = s->world->stats;
    return DURER_OK;
}
