/* mesh.c -- triangle meshes: copied vertex and index arrays or the
 * caller's (any vertex stride), objects sharing another's mesh, the shared
 * triangle kernel over every triangle (until a per-mesh accelerator is
 * attached at commit), and spans for closed meshes. */
#include "accel/accel.h"
#include "bounds.h"
#include "memory.h"
#include "ray.h"
#include "scene.h"
#include "shapes/shape.h"
#include "shapes/triangle_surface.h"
#include "threads.h"
#include "accel/bvh/build.h" /* DR_BVH_CHUNKED: where the build goes on threads */
#include "vec.h"

#include <stdlib.h>
#include <string.h>

/* The vertices must be finite and every index name one of them. */
static durer_status mesh_check(durer_scene *s, const double *v, size_t stride, size_t nv, const uint32_t *idx,
                               size_t nt)
{
    size_t k;
    if (nt == 0) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "mesh: no triangles");
    if (!v || !idx) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "mesh: %s array is NULL", v ? "index" : "vertex");
    if (stride < 3)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "mesh: vertex stride %lu is less than 3 doubles",
                        (unsigned long)stride);
    if (nv > (size_t)-1 / (stride * sizeof *v) || nt > (size_t)-1 / (3 * sizeof *idx))
        return dr_error(s, DURER_ERROR_LIMIT, "mesh: %lu vertices and %lu triangles do not fit in memory",
                        (unsigned long)nv, (unsigned long)nt);
    for (k = 0; k < nv; k++) {
        durer_vec3 p = dr_vertex_at(v, stride, k);
        if (!dr_finite3(p))
            return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "mesh: vertex %lu (%g, %g, %g) is not finite",
                            (unsigned long)k, p.x, p.y, p.z);
    }
    return dr_mesh_check_indices(s, idx, nt, nv);
}

durer_status dr_mesh_check_indices(durer_scene *s, const uint32_t *idx, size_t nt, size_t nv)
{
    size_t k;
    for (k = 0; k < 3 * nt; k++)
        if (idx[k] >= nv)
            return dr_error(s, DURER_ERROR_INVALID_ARGUMENT,
                            "mesh: index %u of triangle %lu is out of range (%lu vertices)", idx[k],
                            (unsigned long)(k / 3), (unsigned long)nv);
    return DURER_OK;
}

durer_status dr_mesh_make(durer_scene *s, dr_object *o, const double *v, size_t stride, size_t nv, const uint32_t *idx,
                          size_t nt, int borrow)
{
    dr_mesh *m = &o->u.mesh;
    durer_status st = mesh_check(s, v, stride, nv, idx, nt);
    size_t k;
    if (st != DURER_OK) return st;
    memset(m, 0, sizeof *m);
    if (borrow) {
        m->v = v;
        m->idx = idx;
        m->stride = stride;
        m->borrowed = 1;
    } else { /* a copy, three doubles a vertex */
        double *vc = (double *)dr_alloc_array(s, nv, 3 * sizeof *vc);
        uint32_t *ic;
        if (!vc) return DURER_ERROR_OUT_OF_MEMORY;
        ic = (uint32_t *)dr_alloc_array(s, nt, 3 * sizeof *idx);
        if (!ic) {
            dr_free(s, vc, 3 * nv * sizeof *vc);
            return DURER_ERROR_OUT_OF_MEMORY;
        }
        for (k = 0; k < nv; k++) memcpy(vc + 3 * k, v + stride * k, 3 * sizeof *vc);
        memcpy(ic, idx, 3 * nt * sizeof *idx);
        m->v = vc;
        m->idx = ic;
        m->stride = 3;
    }
    m->nv = nv;
    m->nt = nt;
    m->owner = (uint32_t)(o - s->objects);
    m->users = 1;
    /* Bounds of the vertices the triangles use, not of stray ones. */
    o->bounds = dr_box_empty();
    for (k = 0; k < 3 * nt; k++) dr_box_grow(&o->bounds, dr_mesh_vertex(m, idx[k]));
    o->u.mesh.magnitude = dr_box_magnitude(&o->bounds);
    return DURER_OK;
}

durer_status dr_mesh_share(durer_scene *s, dr_object *o, uint32_t mesh)
{
    dr_object *owner;
    if (mesh >= s->object_count || s->objects[mesh].type != DURER_OBJECT_MESH)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "mesh: object %u is not a mesh", (unsigned)mesh);
    owner = &s->objects[s->objects[mesh].u.mesh.owner];
    if (owner->u.mesh.users == 0xFFFFFFFFu)
        return dr_error(s, DURER_ERROR_LIMIT, "mesh: object %u is drawn by too many objects", (unsigned)mesh);
    o->u.mesh = owner->u.mesh;
    o->bounds = owner->bounds;
    owner->u.mesh.users++;
    return DURER_OK;
}

/* The closest hit over every triangle; h->prim is the triangle. */
static int mesh_intersect(const durer_scene *s, const dr_object *o, const dr_ray *r, double tmin, double tmax,
                          dr_hit *h)
{
    const dr_mesh *m = &o->u.mesh;
    size_t k, best = 0;
    double t, u, v;
    int found = 0;
    if (m->accel) return dr_mesh_accel_intersect(s, o, r, tmin, tmax, h);
    for (k = 0; k < m->nt; k++) {
        const uint32_t *tri = m->idx + 3 * k;
        if (dr_triangle_hit(&s->methods, r, dr_mesh_vertex(m, tri[0]), dr_mesh_vertex(m, tri[1]),
                            dr_mesh_vertex(m, tri[2]), tmin, tmax, &t, &u, &v)) {
            tmax = t;
            h->t = t;
            h->u = u;
            h->v = v;
            best = k;
            found = 1;
        }
    }
    if (found) {
        const uint32_t *tri = m->idx + 3 * best;
        h->n = dr_triangle_normal(dr_mesh_vertex(m, tri[0]), dr_mesh_vertex(m, tri[1]), dr_mesh_vertex(m, tri[2]));
        h->prim = (uint32_t)best;
    }
    return found;
}

/* ------------------------------------------------------------ closedness */

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return x < y ? -1 : x > y;
}

/* Sort a vertex's few neighbours: insertion sort, qsort for big fans. */
static void sort_u32(uint32_t *a, size_t n)
{
    size_t i, j;
    if (n > 32) {
        qsort(a, n, sizeof *a, cmp_u32);
        return;
    }
    for (i = 1; i < n; i++) {
        uint32_t x = a[i];
        for (j = i; j > 0 && a[j - 1] > x; j--) a[j] = a[j - 1];
        a[j] = x;
    }
}

/* Edge a-b into its lower vertex's bucket, filled from the bucket's end. */
static void put_edge(size_t *start, uint32_t *other, uint32_t a, uint32_t b)
{
    uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
    other[--start[lo]] = hi;
}

/* Every undirected edge on exactly two triangles, in O(n), each triangle's
 * three edges written out (a loop over them with (e + 1) % 3 cost twice as
 * many instructions): edges are bucketed by their lower vertex (a counting
 * sort into start, nv + 1 zeros, and other, 3 nt), and each bucket, the
 * higher ends, is sorted and must consist of pairs.  Triangles that repeat
 * a vertex have no surface and are left out. */
static int edges_closed(const dr_mesh *m, size_t *start, uint32_t *other)
{
    size_t k, total = 0;
    int closed = 1;
    for (k = 0; k < m->nt; k++) {
        const uint32_t *t = m->idx + 3 * k;
        const uint32_t a = t[0], b = t[1], c = t[2];
        if (a == b || b == c || c == a) continue;
        start[a < b ? a : b]++;
        start[b < c ? b : c]++;
        start[c < a ? c : a]++;
        total += 3;
    }
    /* start[v] = end of v's bucket; filling backwards leaves it at the start. */
    for (k = 1; k <= m->nv; k++) start[k] += start[k - 1];
    start[m->nv] = total;
    for (k = 0; k < m->nt; k++) {
        const uint32_t *t = m->idx + 3 * k;
        const uint32_t a = t[0], b = t[1], c = t[2];
        if (a == b || b == c || c == a) continue;
        put_edge(start, other, a, b);
        put_edge(start, other, b, c);
        put_edge(start, other, c, a);
    }
    for (k = 0; k < m->nv && closed; k++) {
        uint32_t *bucket = other + start[k];
        size_t n = start[k + 1] - start[k], i;
        sort_u32(bucket, n);
        for (i = 0; i < n && closed; i += 2)
            closed = i + 1 < n && bucket[i] == bucket[i + 1] && (i + 2 >= n || bucket[i + 2] != bucket[i]);
    }
    return closed && total > 0;
}

/* The commit's two independent parts: the closedness check (no allocation,
 * its arrays made before) and the structure's build, which alone uses the
 * scene's allocator and error. */
typedef struct commit_parts {
    durer_scene *s;
    dr_object *o;
    size_t *start;
    uint32_t *other;
    int closed;
    durer_status st;
} commit_parts;

static void commit_part(void *ctx, int part)
{
    commit_parts *c = (commit_parts *)ctx;
    if (part == 0) c->closed = edges_closed(&c->o->u.mesh, c->start, c->other);
    else c->st = dr_mesh_accel_build(c->s, c->o);
}

/* Closedness (for CSG) and the structure, side by side on two of the
 * build's threads: the check was the serial part of a threaded commit. */
static durer_status mesh_commit(durer_scene *s, dr_object *o)
{
    dr_mesh *m = &o->u.mesh;
    commit_parts c;
    durer_status st;
    if (m->owner != (uint32_t)(o - s->objects)) { /* the owner, an earlier object, has built it */
        const dr_mesh *p = &s->objects[m->owner].u.mesh;
        m->accel = p->accel;
        m->accel_kind = p->accel_kind;
        m->closed = p->closed;
        return DURER_OK;
    }
    m->closed = 0;
    /* The caller's indices may have changed since they were added; the
     * arrays below are indexed by them. */
    if (m->borrowed && (st = dr_mesh_check_indices(s, m->idx, m->nt, m->nv)) != DURER_OK) return st;
    if (!DURER_FEATURE_CSG) return dr_mesh_accel_build(s, o); /* closedness serves CSG alone */
    c.s = s;
    c.o = o;
    c.start = (size_t *)dr_calloc(s, m->nv + 1, sizeof *c.start);
    if (!c.start) return DURER_ERROR_OUT_OF_MEMORY;
    c.other = (uint32_t *)dr_alloc_array(s, m->nt, 3 * sizeof *c.other);
    if (!c.other) {
        dr_free(s, c.start, (m->nv + 1) * sizeof *c.start);
        return DURER_ERROR_OUT_OF_MEMORY;
    }
    /* Beside the build only where the build itself goes on threads: below
     * that, starting a thread costs more than the check (1k triangles: 0.36
     * ms of CPU on two threads against 0.16 on one). */
    dr_parallel_for(m->nt >= DR_BVH_CHUNKED && (s->build_threads ? s->build_threads : dr_online_cores()) > 1 ? 2 : 1,
                    2, commit_part, NULL, &c);
    m->closed = c.closed;
    dr_free(s, c.other, 3 * m->nt * sizeof *c.other);
    dr_free(s, c.start, (m->nv + 1) * sizeof *c.start);
    return c.st;
}

/* ----------------------------------------------------------------- spans */

/* Crossings by t; at equal t, entering (out.t = -1) before leaving (+1), so
 * a line grazing the mesh makes an empty span rather than a stray entry. */
static int cmp_crossing(const void *a, const void *b)
{
    const dr_span *x = (const dr_span *)a, *y = (const dr_span *)b;
    if (x->in.t != y->in.t) return x->in.t < y->in.t ? -1 : 1;
    return x->out.t < y->out.t ? -1 : x->out.t > y->out.t;
}

/* A closed mesh along the whole line: every crossing, sorted, entering where
 * d.n < 0.  A line through a shared edge or vertex meets several triangles
 * there, and overlapping parts of one mesh nest, so a run of entries counts
 * as its first and a run of exits as its last; an exit with nothing open is
 * dropped, as is an entry never closed.  The crossings are gathered at the
 * end of `out`, one per slot (in = the crossing, out.t = -1 entering or +1
 * leaving), and folded into spans in place, never writing ahead of what is
 * still to be read. */
static int mesh_spans(const durer_scene *s, const dr_object *o, const dr_ray *r, dr_span_list *out)
{
    const dr_mesh *m = &o->u.mesh;
    uint32_t leaf = dr_object_id(s, o);
    size_t base = out->n, n, k, w;
    int inside = 0, last = 0, st;
    dr_span cross;
    if (!m->closed) return DURER_ERROR_UNSUPPORTED;
    for (k = 0; k < m->nt; k++) {
        const uint32_t *tri = m->idx + 3 * k;
        durer_vec3 v0 = dr_mesh_vertex(m, tri[0]), v1 = dr_mesh_vertex(m, tri[1]), v2 = dr_mesh_vertex(m, tri[2]);
        double t, u, v, dn;
        if (!dr_triangle_hit(&s->methods, r, v0, v1, v2, -INFINITY, INFINITY, &t, &u, &v)) continue;
        cross.in.t = t;
        cross.in.n = dr_triangle_normal(v0, v1, v2);
        cross.in.leaf = leaf;
        dr_triangle_surface(v0, v1, v2, u, v, &cross.in.p, &cross.in.perr);
        cross.in.terr = dr_triangle_t_error(r, v0, v1, v2, t);
        cross.out = cross.in;
        dn = dr_dot(r->d, cross.in.n);
        if (dn == 0) continue; /* in the triangle's plane: no crossing */
        cross.out.t = dn < 0 ? -1 : 1;
        st = dr_spans_push(out, &cross);
        if (st != DURER_OK) return st;
    }
    n = out->n - base;
    qsort(out->v + base, n, sizeof *out->v, cmp_crossing);
    for (k = 0, w = base; k < n; k++) {
        cross = out->v[base + k];
        if (cross.out.t < 0) {
            if (!inside) out->v[w].in = cross.in;
            inside = 1;
            last = -1;
        } else if (inside) {
            out->v[w++].out = cross.in;
            inside = 0;
            last = 1;
        } else if (last > 0) {
            out->v[w - 1].out = cross.in; /* a later exit of the same run */
        }
    }
    out->n = w;
    return 0;
}

static void mesh_release(durer_scene *s, dr_object *o)
{
    dr_mesh *m = &o->u.mesh;
    if (m->owner == (uint32_t)(o - s->objects)) {
        dr_mesh_accel_release(s, o);
        if (!m->borrowed) {
            dr_free(s, (void *)m->v, 3 * m->nv * sizeof *m->v);
            dr_free(s, (void *)m->idx, 3 * m->nt * sizeof *m->idx);
        }
    }
    memset(m, 0, sizeof *m);
}

static void mesh_describe(const dr_object *o, durer_object_info *info)
{
    const dr_mesh *m = &o->u.mesh;
    info->u.mesh.vertices = m->stride == 3 ? (const durer_vec3 *)(const void *)m->v : NULL;
    info->u.mesh.vertex_count = m->nv;
    info->u.mesh.indices = m->idx;
    info->u.mesh.triangle_count = m->nt;
    info->u.mesh.vertex_data = m->v;
    info->u.mesh.vertex_stride = m->stride;
    info->u.mesh.mesh = m->owner;
    info->u.mesh.caller_buffers = m->borrowed;
}

static void mesh_hit_surface(const durer_scene *s, const dr_object *o, const dr_ray *r, dr_hit *h)
{
    const dr_mesh *m = &o->u.mesh;
    const uint32_t *tri = m->idx + 3 * (size_t)h->prim;
    (void)s, (void)r;
#ifdef __OPTIMIZE_SIZE__ /* -Os: triangle.c's one copy, the same operations */
    dr_triangle_surface(dr_mesh_vertex(m, tri[0]), dr_mesh_vertex(m, tri[1]), dr_mesh_vertex(m, tri[2]), h->u, h->v,
                        &h->p, &h->perr);
#else
    dr_triangle_surface_at(m->v + m->stride * tri[0], m->v + m->stride * tri[1], m->v + m->stride * tri[2], h->u, h->v,
                           &h->p, &h->perr);
#endif
}

const dr_shape_ops dr_mesh_ops = {"mesh",        mesh_intersect, DR_SPANS(mesh_spans), mesh_commit, mesh_release,
                                  mesh_describe, mesh_hit_surface};
