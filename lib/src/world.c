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
 * shapes/parallelepiped.c).  A mesh instanced k times costs k vertex
 * arrays and k structures (its indices are shared).  An instance of the
 * root whose subtree cannot be copied (a CSG object, or a shape whose world
 * form over- or underflows) stays an instance, cast in object space.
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
#include "shapes/shape.h"
#include "shapes/world_shapes.h"
#include "vec.h"
#include "world.h"

#include <string.h>

enum { COPY_OBJECT, COPY_QUADRIC, COPY_PARALLELEPIPED };

typedef struct world_copy {
    int kind;
    int mirror;        /* det M < 0: a cross product of world vertices is the negated M^-T normal */
    uint32_t object;   /* the object copied */
    uint32_t instance; /* the innermost instance of its path */
    union {
        dr_object object; /* a triangle, polygon, mesh or plane in world space */
        dr_quadric quadric;
        dr_parallelepiped box;
    } u;
} world_copy;

typedef struct dr_world {
    world_copy *copies;
    size_t count, cap;
    dr_group group; /* over the root's objects, the copies and kept instances */
    size_t members_cap, bounds_cap;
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

static void release_copy(durer_scene *s, world_copy *c)
{
    dr_object *o = &c->u.object;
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

/* Copy object id along path w into c; *ok = 0 when it has no world copy. */
static durer_status make_copy(durer_scene *s, world_copy *c, uint32_t id, const path *w, durer_box *bounds, int *ok)
{
    const dr_object *src = &s->objects[id];
    dr_object *o = &c->u.object;
    durer_status st = DURER_OK;
    memset(c, 0, sizeof *c);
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
    case DURER_OBJECT_MESH: st = mesh_copy(s, o, &src->u.mesh, w, ok); break;
    default: /* CSG: its children's spans are walked in object space */ *ok = 0; return DURER_OK;
    }
    *bounds = o->bounds;
    return st;
}

/* ------------------------------------------------------------ flattening */

static durer_status add_member(durer_scene *s, dr_world *w, int kind, uint32_t id, const durer_box *bounds)
{
    dr_group *g = &w->group;
    durer_status st = dr_reserve(s, (void **)&g->members, &w->members_cap, g->count + 1, sizeof *g->members);
    if (st == DURER_OK)
        st = dr_reserve(s, (void **)&g->member_bounds, &w->bounds_cap, g->count + 1, sizeof *g->member_bounds);
    if (st != DURER_OK) return st;
    g->members[g->count].kind = (durer_member_kind)kind;
    g->members[g->count].id = id;
    g->member_bounds[g->count] = *bounds;
    g->count++;
    return DURER_OK;
}

/* Copies of group gi's members along path p, appended to w->copies;
 * *ok = 0 (and nothing kept) when one of them has no world copy. */
static durer_status flatten(durer_scene *s, dr_world *w, uint32_t gi, const path *p, int *ok)
{
    const dr_group *g = &s->groups[gi];
    size_t k;
    for (k = 0; k < g->count && *ok; k++) {
        const durer_member *m = &g->members[k];
        durer_status st;
        if (m->kind == DURER_MEMBER_INSTANCE) {
            const dr_instance *in = &s->instances[m->id];
            path q;
            dr_mat_mul(p->m, in->m, q.m);
            dr_mat_mul(in->inv, p->inv, q.inv);
            q.instance = m->id;
            st = flatten(s, w, in->child, &q, ok);
        } else {
            durer_box bounds;
            st = dr_reserve(s, (void **)&w->copies, &w->cap, w->count + 1, sizeof *w->copies);
            if (st == DURER_OK) st = make_copy(s, &w->copies[w->count], m->id, p, &bounds, ok);
            if (st == DURER_OK && *ok) {
                st = add_member(s, w, DR_MEMBER_WORLD, (uint32_t)w->count, &bounds);
                if (st != DURER_OK) release_copy(s, &w->copies[w->count]);
                else w->count++;
            }
        }
        if (st != DURER_OK) return st;
    }
    return DURER_OK;
}

/* An instance of the root: its copies, or the instance itself when one of
 * its primitives has no world copy (those it made are dropped). */
static durer_status flatten_instance(durer_scene *s, dr_world *w, uint32_t id, const durer_box *bounds)
{
    const dr_instance *in = &s->instances[id];
    size_t first = w->count, members = w->group.count;
    path p;
    int ok = 1;
    durer_status st;
    memcpy(p.m, in->m, sizeof p.m);
    memcpy(p.inv, in->inv, sizeof p.inv);
    p.instance = id;
    st = flatten(s, w, in->child, &p, &ok);
    if (st == DURER_OK && ok) return DURER_OK;
    while (w->count > first) release_copy(s, &w->copies[--w->count]);
    w->group.count = members;
    if (st != DURER_OK) return st;
    w->stats.kept_instances++;
    return add_member(s, w, DURER_MEMBER_INSTANCE, id, bounds);
}

/* The copies group gi makes per path into it, added to *n; stops once past
 * DR_WORLD_MAX_COPIES, so that a hostile graph (two instances a level,
 * 128 levels) is refused after at most that many steps. */
static void count_copies(const durer_scene *s, uint32_t gi, size_t *n)
{
    const dr_group *g = &s->groups[gi];
    size_t k;
    for (k = 0; k < g->count && *n <= DR_WORLD_MAX_COPIES; k++) {
        const durer_member *m = &g->members[k];
        if (m->kind == DURER_MEMBER_INSTANCE) count_copies(s, s->instances[m->id].child, n);
        else ++*n;
    }
}

static durer_status build_world(durer_scene *s, dr_world *w)
{
    const dr_group *root = &s->groups[DURER_ROOT_GROUP];
    dr_group *g = &w->group;
    size_t k;
    int kind;
    size_t n = 0;
    durer_status st = DURER_OK;
    count_copies(s, DURER_ROOT_GROUP, &n);
    if (n > DR_WORLD_MAX_COPIES)
        return dr_error(s, DURER_ERROR_LIMIT,
                        "commit: the world-space transform method would copy more than %u primitives (instances "
                        "of instances multiply them); use an object-space method",
                        DR_WORLD_MAX_COPIES);
    for (k = 0; k < root->count && st == DURER_OK; k++) {
        const durer_member *m = &root->members[k];
        if (m->kind == DURER_MEMBER_INSTANCE) st = flatten_instance(s, w, m->id, &root->member_bounds[k]);
        else st = add_member(s, w, DURER_MEMBER_OBJECT, m->id, &root->member_bounds[k]);
    }
    if (st != DURER_OK) return st;
    g->bounds = dr_box_empty();
    g->magnitude = 0;
    for (k = 0; k < g->count; k++) {
        dr_box_union(&g->bounds, &g->member_bounds[k]);
        g->magnitude = fmax(g->magnitude, dr_box_magnitude(&g->member_bounds[k]));
    }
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
    if (w->group.accel) dr_accel_ops_of(w->group.accel_kind)->release(s, &w->group);
    for (k = 0; k < w->count; k++) release_copy(s, &w->copies[k]);
    dr_free(s, w->copies, w->cap * sizeof *w->copies);
    dr_free(s, w->group.members, w->members_cap * sizeof *w->group.members);
    dr_free(s, w->group.member_bounds, w->bounds_cap * sizeof *w->group.member_bounds);
    dr_free(s, w, sizeof *w);
    s->world = NULL;
}

const dr_group *dr_world_root(const durer_scene *s)
{
    return s->world ? &s->world->group : &s->groups[DURER_ROOT_GROUP];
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
    h->material = s->objects[c->object].material;
    return 1;
}

durer_status durer_scene_world_stats(const durer_scene *s, durer_world_stats *out)
{
    if (!s || !out) return DURER_ERROR_INVALID_ARGUMENT;
    if (!s->committed) return DURER_ERROR_NOT_COMMITTED;
    memset(out, 0, sizeof *out);
    if (s->world) *out = s->world->stats;
    return DURER_OK;
}
