/* test_csg.c -- CSG hits against hand-computed values: the three operations,
 * rays starting inside, holes, test_tangents, test_coincident faces, test_planes, nesting
 * and transforms (docs/scene-format.md, section CSG, states the rules). */
#include "csg_helpers.h"

static const double REL = 1e-12, ABS = 1e-12;

/* Box [-1,1]^3 minus a sphere of radius 0.5 centred on its top face. */
static void test_bite(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t kids = group(s), b, sp, c;
    b = box(s, kids, tv3(-1, -1, -1), tv3(1, 1, 1));
    sp = sphere(s, kids, 0, 0, 1, 0.5);
    c = csg(s, DURER_ROOT_GROUP, DURER_CSG_DIFFERENCE, kids);
    commit(s);
    /* Down the axis: the test_bite's bottom at z = 0.5, facing up (flipped). */
    expect_hit(s, tv3(0, 0, 5), tv3(0, 0, -1), 4.5, tv3(0, 0, 1), c, sp);
    /* At x = 0.3 the test_bite is at z = 1 - sqrt(0.25 - 0.09) = 0.6; the sphere's
     * outward normal (0.3, 0, -0.4)/0.5 flipped. */
    expect_hit(s, tv3(0.3, 0, 5), tv3(0, 0, -1), 4.4, tv3(-0.6, 0, 0.8), c, sp);
    /* Outside the test_bite the box top is untouched. */
    expect_hit(s, tv3(0.7, 0, 5), tv3(0, 0, -1), 4, tv3(0, 0, 1), c, b);
    /* From below: the box bottom. */
    expect_hit(s, tv3(0, 0, -5), tv3(0, 0, 1), 4, tv3(0, 0, -1), c, b);
    /* Starting in the test_bite (outside the result), going down: the test_bite floor. */
    expect_hit(s, tv3(0, 0, 0.9), tv3(0, 0, -1), 0.4, tv3(0, 0, 1), c, sp);
}

/* Box [-1,1]^3 minus an ellipsoid (unit sphere test_scaled 0.5, 0.5, 2) that
 * pierces it along z: a test_hole through the box. */
static void test_hole(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t kids = group(s), cutter = group(s), b, sp, c;
    double m[16];
    durer_ray r;
    scaling(m, 0.5, 0.5, 2);
    b = box(s, kids, tv3(-1, -1, -1), tv3(1, 1, 1));
    sp = sphere(s, cutter, 0, 0, 0, 1);
    assert_int_equal(durer_scene_add_instance(s, kids, cutter, m, NULL), DURER_OK);
    c = csg(s, DURER_ROOT_GROUP, DURER_CSG_DIFFERENCE, kids);
    commit(s);
    /* Through the test_hole along its axis, and off axis where the ellipsoid at
     * x = 0.25 still reaches z = 2 sqrt(0.75) > 1. */
    expect_miss(s, tv3(0, 0, 5), tv3(0, 0, -1));
    expect_miss(s, tv3(0.25, 0, 5), tv3(0, 0, -1));
    r = tray(tv3(0, 0, 5), tv3(0, 0, -1));
    assert_int_equal(durer_occluded(s, &r), DURER_MISS);
    /* At x = 0.45 the ellipsoid stops at z = 2 sqrt(0.19) < 1: the box top. */
    expect_hit(s, tv3(0.45, 0, 5), tv3(0, 0, -1), 4, tv3(0, 0, 1), c, b);
    /* From inside the test_hole at z = 0.5 toward +x: the test_hole's wall at
     * x = 0.5 sqrt(1 - 1/16) = sqrt(15)/8, where the ellipsoid's gradient
     * (8x, 0, z/2) = (sqrt 15, 0, 1/4) is flipped to face into the test_hole. */
    expect_hit(s, tv3(0, 0, 0.5), tv3(1, 0, 0), sqrt(15) / 8, unit(-sqrt(15), 0, -0.25), c, sp);
    /* From the box's material toward the test_hole: the same wall, entered. */
    expect_hit(s, tv3(0.8, 0, 0.5), tv3(-1, 0, 0), 0.8 - sqrt(15) / 8, unit(-sqrt(15), 0, -0.25), c, sp);
    /* From outside along x: the box's face first. */
    expect_hit(s, tv3(-5, 0, 0), tv3(1, 0, 0), 4, tv3(-1, 0, 0), c, b);
}

/* Two unit spheres at x = +-0.5: the test_lens x^2 <= ..., edge circle at x = 0
 * of radius sqrt(0.75). */
static void test_lens(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t kids = group(s), left, right, c;
    double edge = sqrt(0.75), y, z;
    durer_ray r;
    durer_hit h;
    left = sphere(s, kids, -0.5, 0, 0, 1);
    right = sphere(s, kids, 0.5, 0, 0, 1);
    c = csg(s, DURER_ROOT_GROUP, DURER_CSG_INTERSECTION, kids);
    commit(s);
    /* Along x through the centre: the right sphere's far side x = -0.5. */
    expect_hit(s, tv3(-5, 0, 0), tv3(1, 0, 0), 4.5, tv3(-1, 0, 0), c, right);
    expect_hit(s, tv3(5, 0, 0), tv3(-1, 0, 0), 4.5, tv3(1, 0, 0), c, left);
    /* From the centre: the exit. */
    expect_hit(s, tv3(0, 0, 0), tv3(1, 0, 0), 0.5, tv3(1, 0, 0), c, left);
    /* At x = 0.2 along z: inside the right sphere wherever inside the left
     * (0.3^2 < 0.7^2), so the left sphere's surface, z = sqrt(1 - 0.49). */
    z = sqrt(1 - 0.49);
    expect_hit(s, tv3(0.2, 0, 5), tv3(0, 0, -1), 5 - z, tv3(0.7, 0, z), c, left);
    /* Grazing the edge circle: just inside it the ray meets the test_lens at
     * z = sqrt(0.75 - y^2) on both spheres at once; just outside it misses
     * although it passes through both spheres. */
    y = edge * (1 - 1e-6);
    r = tray(tv3(0, y, 5), tv3(0, 0, -1));
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 5 - sqrt(0.75 - y * y), 1e-9, 0);
    assert_int_equal(h.object_id, c);
    y = edge * (1 + 1e-6);
    expect_miss(s, tv3(0, y, 5), tv3(0, 0, -1));
    expect_miss(s, tv3(0, 0.9, 5), tv3(0, 0, -1));
    /* x = -1.2: through the left sphere, off the right one's bounds. */
    expect_miss(s, tv3(-1.2, 0, 5), tv3(0, 0, -1));
    /* x = 0.2, y = 0.9: outside the left sphere (0.49 + 0.81 > 1), inside the right. */
    expect_miss(s, tv3(0.2, 0.9, 5), tv3(0, 0, -1));
}

/* A unit sphere and the box [0.5,2]x[0.5,2]x[-1,1]: their bounds overlap
 * in [0.5,1]^2 x [-1,1], the solids only near the test_corner x, y >= 0.5. */
static void test_corner(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t kids = group(s), sp, b, c;
    sp = sphere(s, kids, 0, 0, 0, 1);
    b = box(s, kids, tv3(0.5, 0.5, -1), tv3(2, 2, 1));
    c = csg(s, DURER_ROOT_GROUP, DURER_CSG_INTERSECTION, kids);
    commit(s);
    /* At y = 0.9 the sphere spans |x| <= sqrt(0.19) < 0.5: nothing in
     * common, though the ray crosses both boxes and their overlap. */
    expect_miss(s, tv3(-5, 0.9, 0), tv3(1, 0, 0));
    expect_miss(s, tv3(5, 0.9, 0), tv3(-1, 0, 0));
    /* At y = 0.6 the sphere spans |x| <= 0.8: the result is [0.5, 0.8]. */
    expect_hit(s, tv3(-5, 0.6, 0), tv3(1, 0, 0), 5.5, tv3(-1, 0, 0), c, b);
    expect_hit(s, tv3(5, 0.6, 0), tv3(-1, 0, 0), 4.2, tv3(0.8, 0.6, 0), c, sp);
}

/* Three spheres of radius 0.75 at x = 0, 1, 2 overlap into one solid. */
static void test_union_inside(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t kids = group(s), a, b, c3, c;
    a = sphere(s, kids, 0, 0, 0, 0.75);
    b = sphere(s, kids, 1, 0, 0, 0.75);
    c3 = sphere(s, kids, 2, 0, 0, 0.75);
    c = csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, kids);
    commit(s);
    /* Starting inside: straight through the inner surfaces to the far end. */
    expect_hit(s, tv3(0, 0, 0), tv3(1, 0, 0), 2.75, tv3(1, 0, 0), c, c3);
    expect_hit(s, tv3(1, 0, 0), tv3(-1, 0, 0), 1.75, tv3(-1, 0, 0), c, a);
    expect_hit(s, tv3(1, 0, 0), tv3(0, 2, 0), 0.375, tv3(0, 1, 0), c, b); /* unnormalised direction */
    /* From outside. */
    expect_hit(s, tv3(-5, 0, 0), tv3(1, 0, 0), 4.25, tv3(-1, 0, 0), c, a);
    /* tmin past the entry: the exit. */
    {
        durer_ray r = tray(tv3(-5, 0, 0), tv3(1, 0, 0));
        durer_hit h;
        r.tmin = 5;
        assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
        assert_close(h.t, 7.75, REL, ABS);
        assert_int_equal(h.primitive_index, c3);
        /* tmax before the exit: nothing. */
        r.tmax = 7.5;
        assert_int_equal(durer_cast(s, &r, &h), DURER_MISS);
    }
}

/* Tangent rays add nothing: a zero-length span is no solid. */
static void test_tangents(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t uni = group(s), dif = group(s), touch = group(s), join = group(s), cd, cj, b, second, lone;
    /* Union of a unit sphere and a far box. */
    sphere(s, uni, 0, 0, 0, 1);
    box(s, uni, tv3(10, 10, 10), tv3(11, 11, 11));
    csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, uni);
    /* Box [-1,1]^2 x [19,21] minus a sphere of radius 0.5 at its centre. */
    b = box(s, dif, tv3(-1, -1, 19), tv3(1, 1, 21));
    sphere(s, dif, 0, 0, 20, 0.5);
    cd = csg(s, DURER_ROOT_GROUP, DURER_CSG_DIFFERENCE, dif);
    /* Unit spheres at x = 39 and 41 touch at x = 40: they share one point. */
    sphere(s, touch, 39, 0, 0, 1);
    sphere(s, touch, 41, 0, 0, 1);
    csg(s, DURER_ROOT_GROUP, DURER_CSG_INTERSECTION, touch);
    sphere(s, join, 39, 0, -40, 1);
    second = sphere(s, join, 41, 0, -40, 1);
    cj = csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, join);
    /* The same sphere outside any CSG, for comparison. */
    lone = sphere(s, DURER_ROOT_GROUP, 0, -60, 0, 1);
    commit(s);
    /* Tangent to the sphere at (0, 1, 0): the distance from the centre to
     * the line is r exactly, so the span is [4, 4], and the union is missed
     * (the far box is not on the line). */
    expect_miss(s, tv3(-4, 1, 0), tv3(1, 0, 0));
    /* The lone sphere is hit at its tangent point: the rule is CSG's. */
    expect_hit(s, tv3(-4, -59, 0), tv3(1, 0, 0), 4, tv3(0, 1, 0), lone, 0);
    /* Tangent to the subtracted sphere, inside the box: nothing is cut, the
     * box's own faces are hit, and from inside the far face. */
    expect_hit(s, tv3(-5, 0.5, 20), tv3(1, 0, 0), 4, tv3(-1, 0, 0), cd, b);
    expect_hit(s, tv3(-0.5, 0.5, 20), tv3(1, 0, 0), 1.5, tv3(1, 0, 0), cd, b);
    /* The touching spheres' intersection is the point x = 40: no solid. */
    expect_miss(s, tv3(35, 0, 0), tv3(1, 0, 0));
    /* Their union has no boundary there: from inside the first, the far
     * side of the second. */
    expect_hit(s, tv3(39, 0, -40), tv3(1, 0, 0), 3, tv3(1, 0, 0), cj, second);
}

/* Coincident faces: spans are closed, the operations regularised, and where
 * two children change at one t the earlier child's surface is reported. */
static void test_coincident(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t uni = group(s), cut = group(s), touch = group(s), meet = group(s);
    uint32_t a, b, cu, ca, cb, cc, ct, td, tc, cm;
    /* Union of two unit boxes sharing the face x = 1. */
    a = box(s, uni, tv3(0, 0, 0), tv3(1, 1, 1));
    b = box(s, uni, tv3(1, 0, 0), tv3(2, 1, 1));
    cu = csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, uni);
    /* [0,2]x[0,1]^2 (at y = 10) minus [1,2]x[0,1]^2: the cut shares four faces. */
    ca = box(s, cut, tv3(0, 10, 0), tv3(2, 11, 1));
    cb = box(s, cut, tv3(1, 10, 0), tv3(2, 11, 1));
    cc = csg(s, DURER_ROOT_GROUP, DURER_CSG_DIFFERENCE, cut);
    /* [0,2] minus [2,3] in x (at y = 20): they only touch. */
    ct = box(s, touch, tv3(0, 20, 0), tv3(2, 21, 1));
    td = box(s, touch, tv3(2, 20, 0), tv3(3, 21, 1));
    tc = csg(s, DURER_ROOT_GROUP, DURER_CSG_DIFFERENCE, touch);
    /* Intersection of boxes sharing a face (at y = 30): the face only. */
    box(s, meet, tv3(0, 30, 0), tv3(1, 31, 1));
    box(s, meet, tv3(1, 30, 0), tv3(2, 31, 1));
    cm = csg(s, DURER_ROOT_GROUP, DURER_CSG_INTERSECTION, meet);
    commit(s);
    (void)td;
    (void)cm;
    /* No hit on the shared face, from inside either box or from outside. */
    expect_hit(s, tv3(0.5, 0.5, 0.5), tv3(1, 0, 0), 1.5, tv3(1, 0, 0), cu, b);
    expect_hit(s, tv3(1.5, 0.5, 0.5), tv3(-1, 0, 0), 1.5, tv3(-1, 0, 0), cu, a);
    expect_hit(s, tv3(-1, 0.5, 0.5), tv3(1, 0, 0), 1, tv3(-1, 0, 0), cu, a);
    /* A ray starting on the shared face is inside: the far face. */
    expect_hit(s, tv3(1, 0.5, 0.5), tv3(1, 0, 0), 1, tv3(1, 0, 0), cu, b);
    /* Coplanar cut: entering at x = 2 where both boxes start is no boundary;
     * the result starts at the cut x = 1, B's exit turned outward (+x). */
    expect_hit(s, tv3(5, 10.5, 0.5), tv3(-1, 0, 0), 4, tv3(1, 0, 0), cc, cb);
    expect_hit(s, tv3(-5, 10.5, 0.5), tv3(1, 0, 0), 5, tv3(-1, 0, 0), cc, ca);
    /* Across the removed part, whose top and bottom faces both boxes share. */
    expect_miss(s, tv3(1.5, 10.5, 5), tv3(0, 0, -1));
    expect_hit(s, tv3(0.5, 10.5, 5), tv3(0, 0, -1), 4, tv3(0, 0, 1), cc, ca);
    /* Touching difference: at x = 2 A ends and B begins; A's face is kept. */
    expect_hit(s, tv3(1, 20.5, 0.5), tv3(1, 0, 0), 1, tv3(1, 0, 0), tc, ct);
    expect_hit(s, tv3(5, 20.5, 0.5), tv3(-1, 0, 0), 3, tv3(1, 0, 0), tc, ct);
    /* Intersection of face-sharing boxes: nothing. */
    expect_miss(s, tv3(-5, 30.5, 0.5), tv3(1, 0, 0));
}

/* Each operation with the half-space n.P < offset. */
static void test_planes(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t uni = group(s), inter = group(s), diff = group(s);
    uint32_t us, up, cu, is, ip, ci, db, dp, cd;
    double y;
    /* Unit sphere union the half-space y < -2. */
    us = sphere(s, uni, 0, 0, 0, 1);
    up = plane(s, uni, tv3(0, 1, 0), -2);
    cu = csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, uni);
    /* Unit sphere at z = 20 cut by y < 0.5. */
    is = sphere(s, inter, 0, 0, 20, 1);
    ip = plane(s, inter, tv3(0, 2, 0), 1); /* unnormalised: y < 0.5 */
    ci = csg(s, DURER_ROOT_GROUP, DURER_CSG_INTERSECTION, inter);
    /* Box [-1,1]^2 x [39,41] minus z < 40: its upper half. */
    db = box(s, diff, tv3(-1, -1, 39), tv3(1, 1, 41));
    dp = plane(s, diff, tv3(0, 0, 1), 40);
    cd = csg(s, DURER_ROOT_GROUP, DURER_CSG_DIFFERENCE, diff);
    commit(s);
    expect_hit(s, tv3(0, 5, 0), tv3(0, -1, 0), 4, tv3(0, 1, 0), cu, us);
    expect_hit(s, tv3(3, 5, 0), tv3(0, -1, 0), 7, tv3(0, 1, 0), cu, up);
    expect_hit(s, tv3(3, -5, 0), tv3(0, 1, 0), 3, tv3(0, 1, 0), cu, up); /* from inside the half-space */
    expect_miss(s, tv3(3, 5, 0), tv3(0, 1, 0));
    /* The cap above y = 0.5 is gone: the flat face, facing +y. */
    expect_hit(s, tv3(0, 5, 20), tv3(0, -1, 0), 4.5, tv3(0, 1, 0), ci, ip);
    expect_hit(s, tv3(0, -1.5, 20), tv3(0, 1, 0), 0.5, tv3(0, -1, 0), ci, is); /* above the union's y < -2 */
    /* At x = 0.9 the sphere stays below y = sqrt(0.19) < 0.5. */
    y = sqrt(0.19);
    expect_hit(s, tv3(0.9, 5, 20), tv3(0, -1, 0), 5 - y, tv3(0.9, y, 0), ci, is);
    /* A ray parallel to the plane inside the half-space, through the sphere. */
    expect_hit(s, tv3(-5, 0, 20), tv3(1, 0, 0), 4, tv3(-1, 0, 0), ci, is);
    /* Parallel and above it: nothing. */
    expect_miss(s, tv3(-5, 0.75, 20), tv3(1, 0, 0));
    /* The box's bottom is now the plane, its normal flipped to -z. */
    expect_hit(s, tv3(0, 0, 35), tv3(0, 0, 1), 5, tv3(0, 0, -1), cd, dp);
    expect_hit(s, tv3(0, 0, 45), tv3(0, 0, -1), 4, tv3(0, 0, 1), cd, db);
    expect_hit(s, tv3(-5, 0, 40.5), tv3(1, 0, 0), 4, tv3(-1, 0, 0), cd, db);
    expect_miss(s, tv3(-5, 0, 39.5), tv3(1, 0, 0));
}

/* ((A u B) - C) n E along the x axis:
 *   A = box [-2,2]^3, B = sphere (3,0,0) r 1.5   -> A u B = [-2, 4.5]
 *   C = unit sphere                               -> minus C = [-2,-1] u [1,4.5]
 *   E = box [-1.5,10]x[-1,1]^2                    -> n E = [-1.5,-1] u [1,4.5] */
static void test_nested(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t g1 = group(s), g2 = group(s), g3 = group(s), a, b, c, e, top, mid, low;
    low = csg(s, g2, DURER_CSG_UNION, g3); /* made first, filled after */
    a = box(s, g3, tv3(-2, -2, -2), tv3(2, 2, 2));
    b = sphere(s, g3, 3, 0, 0, 1.5);
    c = sphere(s, g2, 0, 0, 0, 1);
    mid = csg(s, g1, DURER_CSG_DIFFERENCE, g2);
    e = box(s, g1, tv3(-1.5, -1, -1), tv3(10, 1, 1));
    top = csg(s, DURER_ROOT_GROUP, DURER_CSG_INTERSECTION, g1);
    commit(s);
    (void)low;
    (void)mid;
    (void)a;
    expect_hit(s, tv3(-10, 0, 0), tv3(1, 0, 0), 8.5, tv3(-1, 0, 0), top, e);
    expect_hit(s, tv3(-1.2, 0, 0), tv3(1, 0, 0), 0.2, tv3(1, 0, 0), top, c);
    expect_hit(s, tv3(0, 0, 0), tv3(1, 0, 0), 1, tv3(-1, 0, 0), top, c);
    expect_hit(s, tv3(10, 0, 0), tv3(-1, 0, 0), 5.5, tv3(1, 0, 0), top, b);
    expect_hit(s, tv3(2.5, 0, 0), tv3(1, 0, 0), 2, tv3(1, 0, 0), top, b);
    /* Above E (y = 1.5): E removes everything. */
    expect_miss(s, tv3(-10, 1.5, 0), tv3(1, 0, 0));
}

/* The test_bite test_scaled by diag(2, 1, 0.5) and moved by (0, 0, 3).  In world space
 * the test_bite is the ellipsoid (x/2)^2 + y^2 + ((z - 3.5)/0.5)^2 = 1, whose
 * gradient (x/2, 2y, 8(z - 3.5)) flipped is the normal there. */
static void test_scaled(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t kids = group(s), holder = group(s), b, sp, c, inst;
    double m[16], x = 0.6, zb;
    durer_ray r;
    durer_hit h;
    scaling(m, 2, 1, 0.5);
    m[11] = 3;
    b = box(s, kids, tv3(-1, -1, -1), tv3(1, 1, 1));
    sp = sphere(s, kids, 0, 0, 1, 1);
    c = csg(s, holder, DURER_CSG_DIFFERENCE, kids);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, holder, m, &inst), DURER_OK);
    commit(s);
    /* Down at world x = 0.6: the ellipsoid at z = 3.5 - 0.5 sqrt(1 - 0.09). */
    zb = 3.5 - 0.5 * sqrt(1 - (x / 2) * (x / 2));
    r = tray(tv3(x, 0, 10), tv3(0, 0, -1));
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_close(h.t, 10 - zb, REL, ABS);
    {
        durer_vec3 n = unit(-x / 2, 0, -8 * (zb - 3.5));
        assert_vec_close(h.normal, n.x, n.y, n.z, 1e-12, 1e-12);
    }
    assert_int_equal(h.object_id, c);
    assert_int_equal(h.primitive_index, sp);
    assert_int_equal(h.instance_id, inst);
    /* The top face is left where (x/2)^2 + y^2 >= 1, e.g. at (1.8, 0.9);
     * an unnormalised direction keeps t along it. */
    expect_hit(s, tv3(1.8, 0.9, 10), tv3(0, 0, -2), 3.25, tv3(0, 0, 1), c, b);
    /* Along x at z = 3.25 (object z = 0.5) from outside: the box side x = -2. */
    expect_hit(s, tv3(-5, 0, 3.25), tv3(1, 0, 0), 3, tv3(-1, 0, 0), c, b);
}

/* A CSG's hit carries its leaf's material. */
static void test_leaf_material(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    durer_material mat = {{1, 0, 0}, {0, 0, 0}, 1, 0};
    uint32_t kids = group(s), m0, m1, a, b, c;
    durer_ray r;
    durer_hit h;
    assert_int_equal(durer_scene_add_material(s, &mat, &m0), DURER_OK);
    assert_int_equal(durer_scene_add_material(s, &mat, &m1), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, kids, tv3(0, 0, 0), 1, m0, &a), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, kids, tv3(0, 0, 1), 0.5, m1, &b), DURER_OK);
    c = csg(s, DURER_ROOT_GROUP, DURER_CSG_DIFFERENCE, kids);
    commit(s);
    r = tray(tv3(0, 0, 5), tv3(0, 0, -1));
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_int_equal(h.material_id, m1);
    assert_int_equal(h.primitive_index, b);
    assert_int_equal(h.front_face, 1);
    r = tray(tv3(0, 5, 0), tv3(0, -1, 0));
    assert_int_equal(durer_cast(s, &r, &h), DURER_HIT);
    assert_int_equal(h.material_id, m0);
    assert_int_equal(h.primitive_index, a);
    assert_int_equal(h.object_id, c);
    assert_int_equal(h.instance_id, DURER_INVALID_ID);
}

/* A closed mesh (the cube [-1,1]^3, outward triangles) minus a sphere. */
static void test_closed_mesh(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    static const uint32_t idx[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                     2, 3, 7, 2, 7, 6, 1, 2, 6, 1, 6, 5, 0, 4, 7, 0, 7, 3};
    /* Bottom loop 0..3 and top loop 4..7, both counter-clockwise seen from +z. */
    const durer_vec3 v[8] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                             {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    uint32_t kids = group(s), mesh, sp, c;
    assert_int_equal(durer_scene_add_mesh(s, kids, v, 8, idx, 12, DURER_DEFAULT_MATERIAL, &mesh), DURER_OK);
    sp = sphere(s, kids, 0, 0, 1, 0.5);
    c = csg(s, DURER_ROOT_GROUP, DURER_CSG_DIFFERENCE, kids);
    commit(s);
    expect_hit(s, tv3(0, 0, 5), tv3(0, 0, -1), 4.5, tv3(0, 0, 1), c, sp);
    expect_hit(s, tv3(0.7, 0.2, 5), tv3(0, 0, -1), 4, tv3(0, 0, 1), c, mesh);
    expect_hit(s, tv3(0.2, 0.3, -5), tv3(0, 0, 1), 4, tv3(0, 0, -1), c, mesh);
    expect_hit(s, tv3(0.2, 0.3, 0), tv3(1, 0, 0), 0.8, tv3(1, 0, 0), c, mesh);
}

/* Render's hit buffers report the CSG node. */
static void test_render_ids(void **state)
{
    durer_scene *s = (durer_scene *)*state;
    uint32_t kids = group(s), c, ids[9];
    double depth[9];
    durer_camera cam;
    sphere(s, kids, -0.5, 0, 0, 1);
    sphere(s, kids, 0.5, 0, 0, 1);
    c = csg(s, DURER_ROOT_GROUP, DURER_CSG_INTERSECTION, kids);
    commit(s);
    memset(&cam, 0, sizeof cam);
    cam.kind = DURER_CAMERA_ORTHOGRAPHIC;
    cam.position = tv3(0, 0, 5);
    cam.direction = tv3(0, 0, -1);
    cam.up = tv3(0, 1, 0);
    cam.size = 3; /* pixels 1 apart: centre (0,0), left (-1,0), top (0,1) */
    render_buffers(s, &cam, 3, NULL, ids, depth);
    assert_int_equal(ids[4], c);
    assert_close(depth[4], 5 - sqrt(0.75), REL, ABS); /* the test_lens surface at x = 0: z = sqrt(1 - 0.25) */
    assert_int_equal(ids[3], DURER_INVALID_ID);       /* x = -1: outside the right sphere */
    assert_int_equal(ids[1], DURER_INVALID_ID);       /* y = 1 at x = 0: outside the test_lens edge sqrt(0.75) */
}

/* Deterministic pseudo-random numbers in [0, 1). */
static double next_random(uint32_t *state)
{
    *state = *state * 1664525u + 1013904223u;
    return (double)(*state >> 8) / 16777216.0;
}

/* 48 CSG objects of every kind (a sphere with a box, a transformed pair,
 * a plane cut) scattered in a 20-unit cube, built with the given
 * acceleration: each is one object to the structure. */
static durer_scene *scattered(int accel)
{
    durer_scene *s = durer_scene_create();
    uint32_t seed = 12345u;
    double m[16];
    int k;
    assert_non_null(s);
    assert_int_equal(durer_scene_set_option(s, DURER_OPTION_ACCEL, accel), DURER_OK);
    tidentity(m);
    for (k = 0; k < 48; k++) {
        uint32_t kids = group(s), inner = group(s);
        double x = 20 * next_random(&seed) - 10, y = 20 * next_random(&seed) - 10, z = 20 * next_random(&seed) - 10;
        double r = 0.5 + next_random(&seed);
        sphere(s, kids, x, y, z, r);
        if (k % 3 == 2) {
            plane(s, kids, tv3(next_random(&seed) - 0.5, 1, next_random(&seed) - 0.5), y);
        } else {
            box(s, inner, tv3(-0.7 * r, -0.7 * r, -0.7 * r), tv3(0.7 * r, 0.7 * r, 0.7 * r));
            m[0] = 1 + next_random(&seed);
            m[3] = x + 0.5 * r;
            m[7] = y;
            m[11] = z;
            assert_int_equal(durer_scene_add_instance(s, kids, inner, m, NULL), DURER_OK);
        }
        csg(s, DURER_ROOT_GROUP, (durer_csg_op)(k % 3), kids);
    }
    commit(s);
    return s;
}

static void test_accelerated(void **state)
{
    durer_scene *loop = scattered(DURER_ACCEL_NONE), *bvh = scattered(DURER_ACCEL_BVH),
                *grid = scattered(DURER_ACCEL_GRID);
    uint32_t seed = 777u;
    int k, hits = 0;
    (void)state;
    for (k = 0; k < 2000; k++) {
        durer_vec3 o = tv3(30 * next_random(&seed) - 15, 30 * next_random(&seed) - 15, 30 * next_random(&seed) - 15);
        durer_vec3 d = tv3(next_random(&seed) - 0.5, next_random(&seed) - 0.5, next_random(&seed) - 0.5);
        durer_ray r = tray(o, d);
        durer_hit h0, h1, h2;
        int a = durer_cast(loop, &r, &h0), b = durer_cast(bvh, &r, &h1), c = durer_cast(grid, &r, &h2);
        assert_int_equal(a, b);
        assert_int_equal(a, c);
        if (a != DURER_HIT) continue;
        hits++;
        assert_true(h0.t == h1.t && h0.t == h2.t);
        assert_int_equal(h0.object_id, h1.object_id);
        assert_int_equal(h0.object_id, h2.object_id);
        assert_int_equal(h0.primitive_index, h1.primitive_index);
        assert_int_equal(h0.primitive_index, h2.primitive_index);
    }
    assert_true(hits > 100);
    assert_int_equal(durer_scene_group_accel(bvh, DURER_ROOT_GROUP), DURER_ACCEL_BVH);
    durer_scene_free(loop);
    durer_scene_free(bvh);
    durer_scene_free(grid);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_bite, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_hole, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_lens, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_corner, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_union_inside, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_tangents, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_coincident, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_planes, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_nested, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_scaled, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_leaf_material, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_closed_mesh, scene_setup, scene_teardown),
        cmocka_unit_test_setup_teardown(test_render_ids, scene_setup, scene_teardown),
        cmocka_unit_test(test_accelerated),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
