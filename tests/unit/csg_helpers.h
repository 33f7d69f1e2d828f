/* csg_helpers.h -- shared by the CSG tests: building calls that must
 * succeed, a bare scene per test, and cast expectations. */
#ifndef DURER_CSG_HELPERS_H
#define DURER_CSG_HELPERS_H

#include "testutil.h"

/* A fresh scene in *state for each test. */
static inline int scene_setup(void **state)
{
    *state = durer_scene_create();
    return *state ? 0 : -1;
}

static inline int scene_teardown(void **state)
{
    durer_scene_free((durer_scene *)*state);
    return 0;
}

static inline uint32_t group(durer_scene *s)
{
    uint32_t g;
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    return g;
}

static inline uint32_t sphere(durer_scene *s, uint32_t g, double x, double y, double z, double r)
{
    uint32_t id;
    assert_int_equal(durer_scene_add_sphere(s, g, tv3(x, y, z), r, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    return id;
}

static inline uint32_t box(durer_scene *s, uint32_t g, durer_vec3 lo, durer_vec3 hi)
{
    uint32_t id;
    assert_int_equal(durer_scene_add_box(s, g, lo, hi, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    return id;
}

static inline uint32_t plane(durer_scene *s, uint32_t g, durer_vec3 n, double offset)
{
    uint32_t id;
    assert_int_equal(durer_scene_add_plane(s, g, n, offset, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    return id;
}

static inline uint32_t csg(durer_scene *s, uint32_t g, durer_csg_op op, uint32_t children)
{
    uint32_t id;
    assert_int_equal(durer_scene_add_csg(s, g, op, children, &id), DURER_OK);
    return id;
}

static inline void commit(durer_scene *s) { assert_int_equal(durer_scene_commit(s), DURER_OK); }

/* diag(sx, sy, sz, 1): a scaling, to which callers add a translation. */
static inline void scaling(double m[16], double sx, double sy, double sz)
{
    tidentity(m);
    m[0] = sx;
    m[5] = sy;
    m[10] = sz;
}

/* Render a size x size image on two threads into the buffers given (any
 * may be NULL). */
static inline void render_buffers(const durer_scene *s, const durer_camera *cam, int size, float *color, uint32_t *ids,
                                  double *depth)
{
    durer_render_options opt;
    durer_framebuffer fb;
    memset(&fb, 0, sizeof fb);
    fb.width = fb.height = size;
    fb.color = color;
    fb.object_id = ids;
    fb.depth = depth;
    durer_render_options_default(&opt);
    opt.threads = 2;
    assert_int_equal(durer_render(s, cam, &opt, &fb), DURER_OK);
}

static inline durer_vec3 unit(double x, double y, double z)
{
    double l = sqrt(x * x + y * y + z * z);
    return tv3(x / l, y / l, z / l);
}

/* Cast and expect a hit at t (to 1e-12) with the unit normal n, on the CSG
 * node `object` at its leaf `leaf`; the hit is returned for more checks. */
static inline durer_hit expect_hit(durer_scene *s, durer_vec3 o, durer_vec3 d, double t, durer_vec3 n, uint32_t object,
                                   uint32_t leaf)
{
    durer_ray r = tray(o, d);
    durer_hit h;
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, t, 1e-12, 1e-12);
    assert_vec_close(h.normal, n.x, n.y, n.z, 1e-9, 1e-12);
    assert_int_equal(h.object_id, object);
    assert_int_equal(h.primitive_index, leaf);
    assert_vec_close(h.point, o.x + t * d.x, o.y + t * d.y, o.z + t * d.z, 1e-12, 1e-12);
    return h;
}

static inline void expect_miss(durer_scene *s, durer_vec3 o, durer_vec3 d)
{
    durer_ray r = tray(o, d);
    durer_hit h;
    assert_int_equal(durer_cast(s, &r, &h), DURER_MISS);
}

#endif
