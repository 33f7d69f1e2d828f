/* fuzz_geometry.c -- libFuzzer target: random scenes and random rays.
 *
 * The bytes decode into a small scene (spheres, planes, boxes, triangles,
 * polygons, meshes, groups, instances with transforms, CSG) and then into
 * rays.  The same scene is built once per accelerator.  For every ray,
 * durer_cast must keep its contract (fuzz.h: a finite t in (tmin, tmax], a
 * unit normal, occluded agreeing) and every accelerator must give what
 * brute force (DURER_ACCEL_NONE) gives: the same hit or miss and the same
 * t, bit for bit, since the same kernels run on the same rays (in double
 * precision; see below for the float kernels). */
#include <stdarg.h>
#include <stdint.h>

#include "fuzz.h"

/* FUZZ_TRACE=1 in the environment prints what an input builds and casts,
 * to read a saved crash: fuzz_geometry crash-FILE. */
static int tracing = -1; /* FUZZ_TRACE, read once */
static int tracing_on(void)
{
    if (tracing < 0) tracing = getenv("FUZZ_TRACE") != NULL;
    return tracing;
}
static void trace(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
static void trace(const char *fmt, ...)
{
    va_list ap;
    if (!tracing_on()) return;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
}
static const char *vs(durer_vec3 v, char *buf)
{
    sprintf(buf, "(%.17g %.17g %.17g)", v.x, v.y, v.z);
    return buf;
}

/* ------------------------------------------------------------- decoding */

typedef struct reader {
    const uint8_t *p;
    size_t n, i;
} reader;

static unsigned byte(reader *r) { return r->i < r->n ? r->p[r->i++] : 0; }

/* A number: mostly on a coarse grid (so that tangents, shared edges and
 * coplanar faces are common), sometimes fine-grained, rarely any double
 * at all, including huge, tiny, infinite and NaN ones. */
static double number(reader *r)
{
    unsigned b = byte(r);
    if (b < 192) return ((double)b - 96.0) / 8.0;
    if (b < 248) {
        unsigned hi = byte(r), lo = byte(r);
        return ((double)(hi << 8 | lo) - 32768.0) / 256.0;
    } else {
        uint64_t bits = 0;
        double d;
        int k;
        for (k = 0; k < 8; k++) bits = bits << 8 | byte(r);
        memcpy(&d, &bits, sizeof d);
        return d;
    }
}

static durer_vec3 vec(reader *r)
{
    durer_vec3 v;
    v.x = number(r);
    v.y = number(r);
    v.z = number(r);
    return v;
}

static durer_vec3 v3(double x, double y, double z)
{
    durer_vec3 v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}

/* ------------------------------------------------------------- matrices */

static void identity(double m[16])
{
    int k;
    for (k = 0; k < 16; k++) m[k] = (k % 5 == 0) ? 1 : 0;
}

static void multiply(const double a[16], const double b[16], double out[16])
{
    double t[16];
    int i, j, k;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            t[4 * i + j] = 0;
            for (k = 0; k < 4; k++) t[4 * i + j] += a[4 * i + k] * b[4 * k + j];
        }
    memcpy(out, t, sizeof t);
}

/* One to three of translate, scale, rotate or a raw affine matrix (shear,
 * singular, non-finite: what add_instance must refuse is refused). */
static void matrix(reader *r, double m[16])
{
    int ops = 1 + (int)(byte(r) % 3), k, j;
    identity(m);
    for (k = 0; k < ops; k++) {
        double op[16];
        identity(op);
        switch (byte(r) % 4) {
        case 0:
            op[3] = number(r);
            op[7] = number(r);
            op[11] = number(r);
            break;
        case 1:
            op[0] = number(r);
            op[5] = number(r);
            op[10] = number(r);
            break;
        case 2: {
            double a = number(r), c = cos(a), s = sin(a);
            int axis = (int)(byte(r) % 3), u = (axis + 1) % 3, w = (axis + 2) % 3;
            op[5 * u] = c;
            op[4 * u + w] = -s;
            op[4 * w + u] = s;
            op[5 * w] = c;
            break;
        }
        default:
            for (j = 0; j < 12; j++) op[j] = number(r);
            break;
        }
        multiply(m, op, m);
    }
}

/* ---------------------------------------------------------------- scene */

#define MAX_GROUPS 8
#define MAX_VERTICES 8

typedef struct builder {
    durer_scene *s;
    uint32_t groups[MAX_GROUPS];
    int group_count;
} builder;

static uint32_t any_group(builder *b, reader *r) { return b->groups[byte(r) % (unsigned)b->group_count]; }
static uint32_t child_group(builder *b, reader *r)
{
    if (b->group_count < 2) return DURER_INVALID_ID;
    return b->groups[1 + byte(r) % (unsigned)(b->group_count - 1)];
}

/* A polygon: on a plane through p spanned by u and w (so that it is planar
 * up to rounding), or n free points (usually not planar: refused). */
static size_t polygon(reader *r, durer_vec3 *v)
{
    size_t n = 3 + byte(r) % 5, k;
    if (byte(r) % 4 == 0) {
        for (k = 0; k < n; k++) v[k] = vec(r);
    } else {
        durer_vec3 p = vec(r), u = vec(r), w = vec(r);
        for (k = 0; k < n; k++) {
            double a = number(r), c = number(r);
            v[k] = v3(p.x + a * u.x + c * w.x, p.y + a * u.y + c * w.y, p.z + a * u.z + c * w.z);
        }
    }
    return n;
}

static void add_mesh(builder *b, reader *r, uint32_t group)
{
    durer_vec3 v[MAX_VERTICES];
    uint32_t idx[3 * 8];
    size_t nv = 3 + byte(r) % (MAX_VERTICES - 2), nt = 1 + byte(r) % 8, k;
    for (k = 0; k < nv; k++) v[k] = vec(r);
    for (k = 0; k < 3 * nt; k++) idx[k] = byte(r) % (unsigned)nv;
    durer_scene_add_mesh(b->s, group, v, nv, idx, nt, DURER_DEFAULT_MATERIAL, NULL);
}

/* Decode and add the scene; the same bytes always add the same things, so
 * every accelerator sees the same scene.  Failed adds are part of it. */
static void build(builder *b, reader *r)
{
    int ops = 1 + (int)(byte(r) % 16), k;
    b->groups[0] = DURER_ROOT_GROUP;
    b->group_count = 1;
    for (k = 0; k < ops; k++) {
        unsigned kind = byte(r) % 9;
        uint32_t g = any_group(b, r);
        durer_vec3 p, q, v[MAX_VERTICES];
        double m[16];
        switch (kind) {
        case 0:
            p = vec(r);
            durer_scene_add_sphere(b->s, g, p, number(r), DURER_DEFAULT_MATERIAL, NULL);
            break;
        case 1:
            p = vec(r);
            durer_scene_add_plane(b->s, g, p, number(r), DURER_DEFAULT_MATERIAL, NULL);
            break;
        case 2:
            p = vec(r);
            q = vec(r);
            if (byte(r) & 1) q = v3(p.x + fabs(q.x), p.y + fabs(q.y), p.z + fabs(q.z));
            durer_scene_add_box(b->s, g, p, q, DURER_DEFAULT_MATERIAL, NULL);
            break;
        case 3:
            p = vec(r);
            q = vec(r);
            durer_scene_add_triangle(b->s, g, p, q, vec(r), DURER_DEFAULT_MATERIAL, NULL);
            break;
        case 4: {
            size_t n = polygon(r, v);
            durer_scene_add_polygon(b->s, g, v, n, DURER_DEFAULT_MATERIAL, NULL);
            break;
        }
        case 5: add_mesh(b, r, g); break;
        case 6:
            if (b->group_count < MAX_GROUPS && durer_scene_add_group(b->s, &b->groups[b->group_count]) == DURER_OK)
                b->group_count++;
            break;
        case 7:
            matrix(r, m);
            durer_scene_add_instance(b->s, g, child_group(b, r), m, NULL);
            break;
        default: durer_scene_add_csg(b->s, g, (durer_csg_op)(byte(r) % 3), child_group(b, r), NULL); break;
        }
    }
}

/* What was built, through the introspection API (FUZZ_TRACE only). */
static void trace_scene(const durer_scene *s)
{
    char a[80], b[80], c[80];
    size_t k, j;
    if (!tracing_on()) return;
    for (k = 0; k < durer_scene_object_count(s); k++) {
        durer_object_info o;
        durer_scene_get_object(s, (uint32_t)k, &o);
        trace("object %lu: %s in group %u", (unsigned long)k, durer_object_type_name(o.type), (unsigned)o.group);
        if (o.type == DURER_OBJECT_SPHERE) trace(" c %s r %.17g", vs(o.u.sphere.center, a), o.u.sphere.radius);
        if (o.type == DURER_OBJECT_PLANE) trace(" n %s d %.17g", vs(o.u.plane.normal, a), o.u.plane.offset);
        if (o.type == DURER_OBJECT_BOX) trace(" %s %s", vs(o.u.box.min, a), vs(o.u.box.max, b));
        if (o.type == DURER_OBJECT_TRIANGLE)
            trace(" %s %s %s", vs(o.u.triangle.v[0], a), vs(o.u.triangle.v[1], b), vs(o.u.triangle.v[2], c));
        if (o.type == DURER_OBJECT_POLYGON)
            for (j = 0; j < o.u.polygon.count; j++) trace(" %s", vs(o.u.polygon.vertices[j], a));
        if (o.type == DURER_OBJECT_MESH) {
            for (j = 0; j < o.u.mesh.vertex_count; j++)
                trace(" v%lu %s", (unsigned long)j, vs(o.u.mesh.vertices[j], a));
            for (j = 0; j < 3 * o.u.mesh.triangle_count; j++) trace(" %u", (unsigned)o.u.mesh.indices[j]);
        }
        if (o.type == DURER_OBJECT_CSG) trace(" op %d of group %u", (int)o.u.csg.op, (unsigned)o.u.csg.children);
        trace("\n");
    }
    for (k = 0; k < durer_scene_instance_count(s); k++) {
        durer_instance_info in;
        durer_scene_get_instance(s, (uint32_t)k, &in);
        trace("instance %lu: group %u in group %u, matrix", (unsigned long)k, (unsigned)in.child, (unsigned)in.group);
        for (j = 0; j < 12; j++) trace(" %.17g", in.matrix[j]);
        trace("\n");
    }
}

/* ----------------------------------------------------------------- rays */

static void ray_of(reader *r, durer_ray *ray)
{
    ray->origin = vec(r);
    ray->direction = vec(r);
    switch (byte(r) % 4) {
    case 0:
        ray->tmin = 0;
        ray->tmax = INFINITY;
        break;
    case 1:
        ray->tmin = -INFINITY;
        ray->tmax = INFINITY;
        break;
    case 2:
        ray->tmin = number(r);
        ray->tmax = number(r);
        break;
    default:
        ray->tmin = number(r);
        ray->tmax = INFINITY;
        break;
    }
}

static int ray_is_valid(const durer_ray *r)
{
    const durer_vec3 *o = &r->origin, *d = &r->direction;
    if (!isfinite(o->x) || !isfinite(o->y) || !isfinite(o->z)) return 0;
    if (!isfinite(d->x) || !isfinite(d->y) || !isfinite(d->z)) return 0;
    if (d->x == 0 && d->y == 0 && d->z == 0) return 0;
    return !isnan(r->tmin) && !isnan(r->tmax) && r->tmin <= r->tmax;
}

/* ----------------------------------------------------------------- main */

/* Whether the hit of either answer is on an object of one of the types in
 * `types` (a bit mask of 1 << durer_object_type). */
static int is_hit_on(const durer_scene *s, int r, const durer_hit *h, unsigned types)
{
    durer_object_info o;
    if (r != DURER_HIT || durer_scene_get_object(s, h->object_id, &o) != DURER_OK) return 0;
    return (types >> o.type & 1) != 0;
}
static int either_hit_on(const durer_scene *a, int ra, const durer_hit *ha, const durer_scene *b, int rb,
                         const durer_hit *hb, unsigned types)
{
    return is_hit_on(a, ra, ha, types) || is_hit_on(b, rb, hb, types);
}
#define ON_TRIANGLES (1u << DURER_OBJECT_TRIANGLE | 1u << DURER_OBJECT_MESH)
#define ON_SPHERES (1u << DURER_OBJECT_SPHERE | 1u << DURER_OBJECT_CSG)

/* Every durer_accel: the structures from NONE (brute force, the reference)
 * on, then AUTO last. */
#define ACCELS DURER_ACCEL_COUNT
static int accel_of(int a)
{
    return DURER_ACCEL_NONE + a < DURER_ACCEL_COUNT ? DURER_ACCEL_NONE + a : DURER_ACCEL_AUTO;
}
#define MAX_RAYS 32

/* The world box of what a hit is on: its object's bounds through the
 * matrices of the instances above it.  0 when that path is not unique (a
 * group placed by two instances) or an object is unknown. */
static int hit_world_bounds(const durer_scene *s, const durer_hit *h, double lo[3], double hi[3])
{
    durer_object_info o;
    uint32_t inst = h->instance_id;
    int depth;
    if (durer_scene_get_object(s, h->object_id, &o) != DURER_OK) return 0;
    lo[0] = o.bounds.min.x, lo[1] = o.bounds.min.y, lo[2] = o.bounds.min.z;
    hi[0] = o.bounds.max.x, hi[1] = o.bounds.max.y, hi[2] = o.bounds.max.z;
    for (depth = 0; inst != DURER_INVALID_ID; depth++) {
        durer_instance_info in;
        double nlo[3] = {INFINITY, INFINITY, INFINITY}, nhi[3] = {-INFINITY, -INFINITY, -INFINITY};
        size_t k, found = 0;
        int c, i;
        if (depth > 64 || durer_scene_get_instance(s, inst, &in) != DURER_OK) return 0;
        for (c = 0; c < 8; c++) {
            double p[3] = {c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]};
            for (i = 0; i < 3; i++) {
                double w = in.matrix[4 * i] * p[0] + in.matrix[4 * i + 1] * p[1] + in.matrix[4 * i + 2] * p[2] +
                           in.matrix[4 * i + 3];
                if (isnan(w)) { /* inf - inf or 0 inf: nothing known on this axis */
                    nlo[i] = -INFINITY;
                    nhi[i] = INFINITY;
                } else {
                    nlo[i] = fmin(nlo[i], w);
                    nhi[i] = fmax(nhi[i], w);
                }
            }
        }
        for (i = 0; i < 3; i++) lo[i] = nlo[i], hi[i] = nhi[i];
        if (in.group == DURER_ROOT_GROUP) return 1;
        inst = DURER_INVALID_ID;
        for (k = 0; k < durer_scene_instance_count(s); k++) {
            durer_instance_info up;
            if (durer_scene_get_instance(s, (uint32_t)k, &up) == DURER_OK && up.child == in.group) {
                inst = (uint32_t)k;
                found++;
            }
        }
        if (found != 1) return 0;
    }
    return 1;
}

/* Whether a hit's point lies well outside what it is on (hit_world_bounds):
 * its kernel could not place t (a sliver triangle 1e13 long seen from its
 * own long edge: the watertight t is off by 1e4 units there, as t
 * interpolates z values of 1e13; or an instance translated by 1e308, whose
 * object-space ray is then all rounding).  Which structure culls such a hit
 * is then a matter of its boxes' slack, so they may differ on it. */
static int hit_outside_bounds(const durer_scene *s, const durer_ray *ray, int r, const durer_hit *h)
{
    double p[3], lo[3], hi[3], om, slack;
    int k;
    if (r != DURER_HIT || !hit_world_bounds(s, h, lo, hi)) return 0;
    p[0] = ray->origin.x + h->t * ray->direction.x;
    p[1] = ray->origin.y + h->t * ray->direction.y;
    p[2] = ray->origin.z + h->t * ray->direction.z;
    om = fmax(fabs(ray->origin.x), fmax(fabs(ray->origin.y), fabs(ray->origin.z)));
    for (k = 0; k < 3; k++) {
        slack =
            0x1p-30 * (om + fmax(fabs(lo[k]) < INFINITY ? fabs(lo[k]) : 0, fabs(hi[k]) < INFINITY ? fabs(hi[k]) : 0) +
                       fabs(p[k]));
        if (p[k] < lo[k] - slack || p[k] > hi[k] + slack) return 1;
    }
    return 0;
}

/* A hit at t is found again when tmax is t (the range is closed): no box
 * test may cull what its kernel reports (accel/slab.h).  The box tests
 * allow for the double kernels' error, not for the float ones'. */
static void check_found_again(const durer_scene *s, const durer_ray *ray, int r, const durer_hit *h, unsigned methods)
{
    durer_ray again = *ray;
    durer_hit h2;
    if (r != DURER_HIT || (methods >> 5 & 1) || hit_outside_bounds(s, ray, r, h)) return;
    /* nor for the methods whose hits can lie well outside the object (see
     * below): the textbook sphere roots, and the triangle methods other than
     * watertight (Moller-Trumbore "hits" a triangle with a vertex at 1e305
     * 0.7 units outside its bounds: tests/regress/geometry/moller-trumbore-found-again) */
    if ((methods & 1) == DURER_SPHERE_TEXTBOOK && is_hit_on(s, r, h, ON_SPHERES)) return;
    if ((methods >> 1 & 3) != DURER_TRIANGLE_WATERTIGHT && is_hit_on(s, r, h, ON_TRIANGLES)) return;
    again.tmax = h->t;
    if (durer_cast(s, &again, &h2) == DURER_HIT && h2.t == h->t && h2.object_id == h->object_id) return;
    fprintf(stderr, "accel %d: hit t=%.17g on object %u is not found again with tmax = t\n",
            durer_scene_get_option(s, DURER_OPTION_ACCEL), h->t, (unsigned)h->object_id);
    FUZZ_CHECK(!"a hit is lost when tmax is its t");
}

/* A small render from a camera the bytes give: each pixel's depth and
 * object id must be durer_cast's on the pixel's centre ray (renders take
 * other paths: 4x4 bundles of rays for a lone mesh, tiles). */
#define VIEW 6
static void check_render(const durer_scene *s, reader *r)
{
    durer_camera cam;
    durer_render_options opt;
    durer_framebuffer fb;
    double depth[VIEW * VIEW];
    uint32_t ids[VIEW * VIEW];
    int i, j;
    memset(&cam, 0, sizeof cam);
    cam.kind = byte(r) & 1 ? DURER_CAMERA_ORTHOGRAPHIC : DURER_CAMERA_PERSPECTIVE;
    cam.position = vec(r);
    cam.direction = vec(r);
    cam.up = vec(r);
    cam.fov_degrees = 1 + byte(r) % 170;
    cam.size = fabs(number(r));
    memset(&fb, 0, sizeof fb);
    fb.width = fb.height = VIEW;
    fb.depth = depth;
    fb.object_id = ids;
    durer_render_options_default(&opt);
    opt.threads = 1;
    if (durer_render(s, &cam, &opt, &fb) != DURER_OK) { /* a camera it refuses */
        trace("render: camera refused\n");
        return;
    }
    for (j = 0; j < VIEW; j++)
        for (i = 0; i < VIEW; i++) {
            durer_ray ray;
            durer_hit h;
            int got;
            FUZZ_CHECK(durer_camera_ray(&cam, VIEW, VIEW, i + 0.5, j + 0.5, &ray) == DURER_OK);
            got = durer_cast(s, &ray, &h);
            if (got == DURER_HIT ? (depth[j * VIEW + i] == h.t && ids[j * VIEW + i] == h.object_id)
                                 : (depth[j * VIEW + i] == INFINITY && ids[j * VIEW + i] == DURER_INVALID_ID))
                continue;
            fprintf(stderr, "pixel (%d, %d): render depth %.17g id %u, cast %d t %.17g id %u\n", i, j,
                    depth[j * VIEW + i], (unsigned)ids[j * VIEW + i], got, got == DURER_HIT ? h.t : 0.0,
                    got == DURER_HIT ? (unsigned)h.object_id : 0u);
            FUZZ_CHECK(!"render disagrees with cast");
        }
    trace("render: %d pixels agree with cast\n", VIEW * VIEW);
}

/* The first byte picks the methods (bits: sphere, triangle x2, box,
 * transform, precision, and bit 6 the world-space transform instead), the
 * rest is the scene and the rays. */
static void run(const uint8_t *data, size_t size, unsigned methods)
{
    durer_scene *scenes[ACCELS];
    int committed[ACCELS], a, k;
    reader r;
    size_t rays_at = 0;
    r.p = data;
    r.n = size;
    for (a = 0; a < ACCELS; a++) {
        builder b;
        scenes[a] = durer_scene_create();
        FUZZ_CHECK(scenes[a] != NULL);
        FUZZ_CHECK(durer_scene_set_option(scenes[a], DURER_OPTION_ACCEL, accel_of(a)) == DURER_OK);
        durer_scene_set_option(scenes[a], DURER_OPTION_SPHERE_METHOD, (int)(methods & 1));
        durer_scene_set_option(scenes[a], DURER_OPTION_TRIANGLE_METHOD, (int)(methods >> 1 & 3));
        durer_scene_set_option(scenes[a], DURER_OPTION_BOX_METHOD, (int)(methods >> 3 & 1));
        durer_scene_set_option(scenes[a], DURER_OPTION_TRANSFORM_METHOD,
                               methods >> 6 & 1 ? DURER_TRANSFORM_WORLD_SPACE : (int)(methods >> 4 & 1));
        durer_scene_set_option(scenes[a], DURER_OPTION_PRECISION, (int)(methods >> 5 & 1));
        r.i = 1;
        b.s = scenes[a];
        build(&b, &r);
        rays_at = r.i;
        FUZZ_CHECK(durer_scene_object_count(scenes[a]) == durer_scene_object_count(scenes[0]));
        committed[a] = durer_scene_commit(scenes[a]) == DURER_OK;
        FUZZ_CHECK(committed[a] == committed[0]);
        if (!committed[a]) fuzz_check_failure(scenes[a], -1);
    }
    trace_scene(scenes[0]);
    r.i = rays_at;
    for (k = 0; committed[0] && k < MAX_RAYS && r.i < r.n; k++) {
        durer_ray ray;
        durer_hit ref, hit;
        int want;
        ray_of(&r, &ray);
        want = durer_cast(scenes[0], &ray, &ref);
        {
            char a[80], b[80], c[80];
            trace("ray %d: %s + t %s, t in (%.17g, %.17g]: %d t %.17g n %s object %u\n", k, vs(ray.origin, a),
                  vs(ray.direction, b), ray.tmin, ray.tmax, want, want == DURER_HIT ? ref.t : 0.0,
                  want == DURER_HIT ? vs(ref.normal, c) : "-", want == DURER_HIT ? (unsigned)ref.object_id : 0u);
        }
        if (!ray_is_valid(&ray)) {
            FUZZ_CHECK(want == DURER_ERROR_INVALID_ARGUMENT);
            FUZZ_CHECK(durer_occluded(scenes[0], &ray) == DURER_ERROR_INVALID_ARGUMENT);
            continue;
        }
        fuzz_check_cast(scenes[0], &ray, want, &ref);
        for (a = 0; a < ACCELS; a++)
            check_found_again(scenes[a], &ray, a == 0 ? want : durer_cast(scenes[a], &ray, &hit), a == 0 ? &ref : &hit,
                              methods);
        for (a = 1; a < ACCELS; a++) {
            int got = durer_cast(scenes[a], &ray, &hit);
            fuzz_check_cast(scenes[a], &ray, got, &hit);
            /* Float kernels (an accuracy-lab option) return t with float's
             * error, which can fall just outside an object's double bounds:
             * brute force culls such a hit where the BVH's wider float boxes
             * keep it.  Accelerators are compared in double precision. */
            if (methods >> 5 & 1) continue;
            /* The same holds for the triangle methods other than watertight,
             * whose inside tests can round a hit on a vertex or an edge to
             * just outside the triangle's bounds, and which "hit" triangles
             * with huge vertices well outside them (then one structure
             * culls a hit that another returns: tests/regress/geometry/
             * moller-trumbore-culled-differently). */
            if ((methods >> 1 & 3) != DURER_TRIANGLE_WATERTIGHT &&
                either_hit_on(scenes[a], got, &hit, scenes[0], want, &ref, ON_TRIANGLES))
                continue;
            /* The textbook sphere roots cancel catastrophically: far from
             * the sphere they can give a hit that is not on it at all, and
             * then outside its bounds (tests/regress/geometry/
             * textbook-sphere-far-origin: a ray from x = -1.8e106 that
             * misses by 7 units is "hit").  Brute force culls it by the
             * sphere's box; the BVH keeps it when its float boxes cannot
             * hold the origin.  So a difference on a sphere, or a CSG that
             * may contain one, is not a failure there. */
            if ((methods & 1) == DURER_SPHERE_TEXTBOOK &&
                either_hit_on(scenes[a], got, &hit, scenes[0], want, &ref, ON_SPHERES))
                continue;
            if (hit_outside_bounds(scenes[a], &ray, got, &hit) || hit_outside_bounds(scenes[0], &ray, want, &ref))
                continue;
            /* the same t, and on a tie the same (first) object */
            if (got != want || (want == DURER_HIT && (hit.t != ref.t || hit.object_id != ref.object_id ||
                                                      hit.instance_id != ref.instance_id))) {
                fprintf(stderr,
                        "ray %d: accel %s gives %d t=%.17g (object %u instance %u), brute force %d t=%.17g "
                        "(object %u instance %u)\n",
                        k, durer_accel_name((durer_accel)accel_of(a)), got, got == DURER_HIT ? hit.t : 0.0,
                        (unsigned)hit.object_id, (unsigned)hit.instance_id, want, want == DURER_HIT ? ref.t : 0.0,
                        (unsigned)ref.object_id, (unsigned)ref.instance_id);
                FUZZ_CHECK(!"accelerator disagrees with brute force");
            }
        }
    }
    /* the camera from the last bytes (they also made rays: no matter) */
    if (committed[0] && size > 48) {
        for (a = 0; a < ACCELS; a++) {
            reader cr;
            cr.p = data + size - 48;
            cr.n = 48;
            cr.i = 0;
            check_render(scenes[a], &cr);
        }
    }
    for (a = 0; a < ACCELS; a++) durer_scene_free(scenes[a]);
}

/* FUZZ_ALL_METHODS=1 (fuzz/run, replaying tests/regress/geometry) runs each
 * input under all 96 method combinations, whatever its first byte says
 * (with bit 6, the world-space transform, bit 4 is moot). */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    unsigned m;
    if (size == 0) return 0;
    if (!getenv("FUZZ_ALL_METHODS")) {
        run(data, size, data[0]);
        return 0;
    }
    for (m = 0; m < 128; m++)
        if (!(m >> 6 & 1) || !(m >> 4 & 1)) run(data, size, m);
    return 0;
}
