/* shape_cases.h -- table-driven checks for the primitive tests: each row is
 * a ray and its hand-computed answer, cast through the public API.  Spans
 * (for CSG) are internal, so this reaches into lib/src as well. */
#ifndef DURER_SHAPE_CASES_H
#define DURER_SHAPE_CASES_H

#include "testutil.h"

#include "internals.h"

/* A ray with tmin < t <= tmax and what it must meet: a miss, or the hit t,
 * unit normal, point and front/back flag. */
typedef struct ray_case {
    const char *what;
    durer_vec3 o, d;
    double tmin, tmax;
    int hit;
    double t;
    durer_vec3 n, p;
    int front;
} ray_case;

#define MISS 0, 0, {0, 0, 0}, {0, 0, 0}, 0
#define HIT 1
#define FRONT 1
#define BACK 0

static inline int near_value(double a, double b) { return a == b || fabs(a - b) <= 1e-13 * fmax(1, fabs(b)); }
static inline int near_vec(durer_vec3 a, durer_vec3 b)
{
    return near_value(a.x, b.x) && near_value(a.y, b.y) && near_value(a.z, b.z);
}

/* Cast case c at scene s, whose only candidate is object `id`; `label`
 * names the method in messages. */
static inline void check_case(const durer_scene *s, const ray_case *c, uint32_t id, const char *label)
{
    durer_ray r;
    durer_hit h;
    int got;
    r.origin = c->o;
    r.direction = c->d;
    r.tmin = c->tmin;
    r.tmax = c->tmax;
    got = durer_cast(s, &r, &h);
    if (got != (c->hit ? DURER_HIT : DURER_MISS)) {
        print_error("%s [%s]: durer_cast = %d, expected %s\n", c->what, label, got, c->hit ? "a hit" : "a miss");
        if (got == DURER_HIT) print_error("  got t = %.17g\n", h.t);
        fail();
    }
    if (!c->hit) return;
    if (!near_value(h.t, c->t) || !near_vec(h.normal, c->n) || !near_vec(h.point, c->p) || h.front_face != c->front ||
        h.object_id != id) {
        print_error("%s [%s]: t %.17g normal (%.17g, %.17g, %.17g) point (%.17g, %.17g, %.17g) front %d object %u\n",
                    c->what, label, h.t, h.normal.x, h.normal.y, h.normal.z, h.point.x, h.point.y, h.point.z,
                    h.front_face, (unsigned)h.object_id);
        print_error("  expected t %.17g normal (%g, %g, %g) point (%g, %g, %g) front %d object %u\n", c->t, c->n.x,
                    c->n.y, c->n.z, c->p.x, c->p.y, c->p.z, c->front, (unsigned)id);
        fail();
    }
}

static inline void check_cases(const durer_scene *s, const ray_case *c, size_t n, uint32_t id, const char *label)
{
    size_t k;
    for (k = 0; k < n; k++) check_case(s, &c[k], id, label);
}

/* A new scene with one option set (option 0: none). */
static inline durer_scene *scene_with(int option, int value)
{
    durer_scene *s = durer_scene_create();
    assert_non_null(s);
    if (option) assert_int_equal(durer_scene_set_option(s, (durer_option)option, value), DURER_OK);
    return s;
}

/* Adds the object under test to the root group and returns its id. */
typedef uint32_t (*add_object_fn)(durer_scene *s);

/* A committed scene of the one object `add` makes, with an option set. */
static inline durer_scene *object_scene(int option, int value, add_object_fn add, uint32_t *id)
{
    durer_scene *s = scene_with(option, value);
    *id = add(s);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

/* Every value of a method option must give the same answers to cases. */
static inline void check_cases_each(int option, const int *values, const char *const *names, size_t nvalues,
                                    add_object_fn add, const ray_case *c, size_t nc)
{
    size_t m;
    for (m = 0; m < nvalues; m++) {
        uint32_t id;
        durer_scene *s = object_scene(option, values[m], add, &id);
        check_cases(s, c, nc, id, names[m]);
        durer_scene_free(s);
    }
}

/* A constructor's error: the status, nothing added, and a message that
 * contains `needle`. */
static inline void check_refused(durer_scene *s, durer_status got, const char *needle)
{
    const char *msg = durer_scene_error(s);
    assert_int_equal(got, DURER_ERROR_INVALID_ARGUMENT);
    assert_int_equal(durer_scene_object_count(s), 0);
    if (!strstr(msg, needle)) {
        print_error("message \"%s\" does not mention \"%s\"\n", msg, needle);
        fail();
    }
}

/* The spans of object id of a committed scene along o + t d. */
static inline int spans_of(const durer_scene *s, uint32_t id, durer_vec3 o, durer_vec3 d, dr_span_list *out)
{
    const dr_object *obj = &s->objects[id];
    dr_ray r;
    dr_ray_setup(&r, o, d);
    dr_spans_init(out, s);
    return dr_shape_ops_of(obj->type)->spans(s, obj, &r, out);
}

/* One boundary: its t, the direction of its outward normal, its leaf. */
static inline void check_boundary(const dr_boundary *b, double t, durer_vec3 n, uint32_t leaf)
{
    assert_true(b->t == t || near_value(b->t, t));
    if (!near_vec(dr_normalize(b->n), n)) {
        print_error("boundary at t = %g: normal (%g, %g, %g), expected (%g, %g, %g)\n", t, b->n.x, b->n.y, b->n.z, n.x,
                    n.y, n.z);
        fail();
    }
    assert_int_equal(b->leaf, leaf);
}

/* Along o + t d object id is inside exactly once, from t0 (outward normal
 * n0) to t1 (n1). */
static inline void check_one_span(const durer_scene *s, uint32_t id, durer_vec3 o, durer_vec3 d, double t0,
                                  durer_vec3 n0, double t1, durer_vec3 n1)
{
    dr_span_list l;
    assert_int_equal(spans_of(s, id, o, d, &l), 0);
    assert_int_equal(l.n, 1);
    check_boundary(&l.v[0].in, t0, n0, id);
    check_boundary(&l.v[0].out, t1, n1, id);
    dr_spans_free(&l);
}

static inline void check_no_span(const durer_scene *s, uint32_t id, durer_vec3 o, durer_vec3 d)
{
    dr_span_list l;
    assert_int_equal(spans_of(s, id, o, d, &l), 0);
    assert_int_equal(l.n, 0);
    dr_spans_free(&l);
}

#endif
