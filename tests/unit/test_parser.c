/* test_parser.c -- the scene format's grammar and semantics on small texts:
 * comments, CRLF, test_defaults, object and instance numbering, sticky
 * MaterialIndex, transform order and ops, test_primitives, textures, warnings;
 * then durer's own scenes.  Expected values are worked out by hand. */
#include "parse_helpers.h"

static const double EPS = 1e-12;

static int cast(durer_scene *s, durer_vec3 o, durer_vec3 d, durer_hit *hit)
{
    durer_ray ray = tray(o, d);
    return durer_cast(s, &ray, hit);
}

static void commit(fixture *f) { assert_int_equal(durer_scene_commit(f->s), DURER_OK); }

static void test_comments_crlf_and_glued_braces(void **state)
{
    fixture f;
    durer_object_info o;
    (void)state;
    load_ok(&f,
            "# durer scene\r\n"
            "Group {  # the root\r\n"
            "\tnumObjects 1\r\n"
            "\tSphere{center 1 2 3 radius 4}# glued braces\r\n"
            "}\r\n"
            "# end, without a newline",
            NULL);
    assert_int_equal(durer_scene_object_count(f.s), 1);
    assert_int_equal(durer_scene_get_object(f.s, 0, &o), DURER_OK);
    assert_vec_close(o.u.sphere.center, 1, 2, 3, 0, 0);
    assert_close(o.u.sphere.radius, 4, 0, 0);
    assert_int_equal(o.material, DURER_DEFAULT_MATERIAL); /* no MaterialIndex yet */
    fixture_close(&f);
}

static void test_defaults(void **state)
{
    fixture f;
    durer_material_info m;
    durer_color c;
    durer_camera cam;
    (void)state;
    /* Fields in any order; Material and PhongMaterial are synonyms. */
    load_ok(&f,
            "Materials { numMaterials 2\n"
            "  PhongMaterial { exponent 5 diffuseColor 0.1 0.2 0.3 }\n"
            "  Material { }\n"
            "}\n",
            NULL);
    assert_int_equal(durer_scene_get_material(f.s, 0, &m), DURER_OK);
    assert_close(m.phong.diffuse.r, 0.1, 0, 0);
    assert_close(m.phong.diffuse.b, 0.3, 0, 0);
    assert_close(m.phong.specular.g, 0, 0, 0);
    assert_close(m.phong.exponent, 5, 0, 0);
    assert_close(m.phong.ambient, 1, 0, 0);
    assert_int_equal(durer_scene_get_material(f.s, 1, &m), DURER_OK);
    assert_close(m.phong.diffuse.r, 1, 0, 0); /* the course's test_defaults: white diffuse, */
    assert_close(m.phong.diffuse.g, 1, 0, 0);
    assert_close(m.phong.specular.r, 0, 0, 0); /* no specular, exponent 1 */
    assert_close(m.phong.exponent, 1, 0, 0);
    /* No Background: 0.5 grey; no Lights: flat colour (ambient white). */
    c = durer_scene_get_background(f.s);
    assert_close(c.r, 0.5, 0, 0);
    assert_close(c.b, 0.5, 0, 0);
    c = durer_scene_get_ambient(f.s);
    assert_close(c.g, 1, 0, 0);
    assert_int_equal(durer_scene_get_camera(f.s, &cam), DURER_ERROR_INVALID_ARGUMENT); /* none given */
    fixture_close(&f);

    /* With lights, Background's ambientLight holds; a colour alone keeps it 0. */
    load_ok(&f,
            "Background { ambientLight 0.1 0.2 0.3 }\n"
            "Lights { numLights 1 DirectionalLight { color 1 1 1 direction 0 -1 0 } }\n",
            NULL);
    c = durer_scene_get_ambient(f.s);
    assert_close(c.r, 0.1, 0, 0);
    assert_close(c.b, 0.3, 0, 0);
    c = durer_scene_get_background(f.s);
    assert_close(c.g, 0.5, 0, 0);
    fixture_close(&f);

    load_ok(&f,
            "Lights { numLights 1 DirectionalLight { direction 0 -1 0 color 1 1 1 } }\nBackground { color 0 0.25 1 }",
            NULL);
    c = durer_scene_get_ambient(f.s);
    assert_close(c.r, 0, 0, 0);
    c = durer_scene_get_background(f.s);
    assert_close(c.g, 0.25, 0, 0);
    fixture_close(&f);
}

static void test_lights_and_cameras(void **state)
{
    fixture f;
    durer_light_info l;
    durer_camera c;
    (void)state;
    load_ok(&f,
            "PerspectiveCamera { center 1 2 3 direction 0 0 -2 up 0 1 0 angle 30 }\n"
            "Lights { numLights 3\n"
            "  DirectionalLight { direction 0 -1 0 color 0.5 0.6 0.7 }\n"
            "  PointLight { position 1 2 3 color 1 1 1 }\n"
            "  PointLight { position 0 0 0 color 1 1 1 attenuation 0.5 0.25 0.125 }\n"
            "}\n",
            NULL);
    assert_int_equal(durer_scene_get_camera(f.s, &c), DURER_OK);
    assert_int_equal(c.kind, DURER_CAMERA_PERSPECTIVE);
    assert_vec_close(c.position, 1, 2, 3, 0, 0);
    assert_vec_close(c.direction, 0, 0, -2, 0, 0);
    assert_close(c.fov_degrees, 30, 0, 0);
    assert_close(c.aspect, 0, 0, 0);
    assert_int_equal(durer_scene_light_count(f.s), 3);
    assert_int_equal(durer_scene_get_light(f.s, 0, &l), DURER_OK);
    assert_int_equal(l.kind, DURER_LIGHT_DIRECTIONAL);
    assert_close(l.color.b, 0.7, 0, 0);
    assert_int_equal(durer_scene_get_light(f.s, 1, &l), DURER_OK);
    assert_int_equal(l.kind, DURER_LIGHT_POINT);
    assert_vec_close(l.position, 1, 2, 3, 0, 0);
    assert_close(l.constant, 1, 0, 0); /* no attenuation given: 1 0 0 */
    assert_close(l.linear, 0, 0, 0);
    assert_close(l.quadratic, 0, 0, 0);
    assert_int_equal(durer_scene_get_light(f.s, 2, &l), DURER_OK);
    assert_close(l.constant, 0.5, 0, 0);
    assert_close(l.linear, 0.25, 0, 0);
    assert_close(l.quadratic, 0.125, 0, 0);
    fixture_close(&f);

    load_ok(&f, "OrthographicCamera { size 7 up 0 0 1 direction 1 0 0 center 0 0 0 }", NULL);
    assert_int_equal(durer_scene_get_camera(f.s, &c), DURER_OK);
    assert_int_equal(c.kind, DURER_CAMERA_ORTHOGRAPHIC);
    assert_close(c.size, 7, 0, 0);
    assert_vec_close(c.up, 0, 0, 1, 0, 0);
    fixture_close(&f);
}

/* Ids count object statements in file order, whatever the nesting; each
 * Transform adds a group and an instance, in file order too. */
static void test_ids_follow_file_order(void **state)
{
    static const durer_object_type types[] = {DURER_OBJECT_SPHERE, DURER_OBJECT_PLANE,   DURER_OBJECT_TRIANGLE,
                                              DURER_OBJECT_BOX,    DURER_OBJECT_POLYGON, DURER_OBJECT_MESH};
    fixture f;
    durer_object_info o;
    durer_instance_info in;
    durer_member m;
    size_t i;
    (void)state;
    load_ok(&f,
            "Group { numObjects 5\n"
            "  Sphere { center 0 0 0 radius 1 }\n"
            "  Transform { Translate 1 0 0 Plane { normal 0 1 0 offset 0 } }\n"
            "  Group { numObjects 2\n"
            "    Triangle { vertex0 0 0 0 vertex1 1 0 0 vertex2 0 1 0 }\n"
            "    Transform { Translate 0 1 0 Transform { UniformScale 2 Box { min 0 0 0 max 1 1 1 } } }\n"
            "  }\n"
            "  Polygon { numVertices 3 vertex 0 0 0 vertex 1 0 0 vertex 0 1 0 }\n"
            "  TriangleMesh { obj_file cube.obj }\n"
            "}\n",
            COURSE_DIR);
    assert_int_equal(durer_scene_object_count(f.s), 6);
    for (i = 0; i < 6; i++) {
        assert_int_equal(durer_scene_get_object(f.s, (uint32_t)i, &o), DURER_OK);
        assert_int_equal(o.type, types[i]);
    }
    /* groups: root 0, Plane's 1, the Box's outer 2 and inner 3 */
    assert_int_equal(durer_scene_group_count(f.s), 4);
    assert_int_equal(durer_scene_instance_count(f.s), 3);
    assert_int_equal(durer_scene_get_object(f.s, 1, &o), DURER_OK);
    assert_int_equal(o.group, 1);
    assert_int_equal(durer_scene_get_object(f.s, 3, &o), DURER_OK);
    assert_int_equal(o.group, 3);
    assert_int_equal(durer_scene_get_instance(f.s, 1, &in), DURER_OK); /* Translate 0 1 0, in the root */
    assert_int_equal(in.group, 0);
    assert_int_equal(in.child, 2);
    assert_close(in.matrix[7], 1, 0, 0);
    assert_int_equal(durer_scene_get_instance(f.s, 2, &in), DURER_OK); /* UniformScale 2, nested */
    assert_int_equal(in.group, 2);
    assert_int_equal(in.child, 3);
    assert_close(in.matrix[0], 2, 0, 0);
    /* the root holds sphere, instance 0, triangle, instance 1, polygon, mesh */
    assert_int_equal(durer_scene_group_size(f.s, 0), 6);
    assert_int_equal(durer_scene_get_member(f.s, 0, 1, &m), DURER_OK);
    assert_int_equal(m.kind, DURER_MEMBER_INSTANCE);
    assert_int_equal(m.id, 0);
    fixture_close(&f);
}

/* MaterialIndex holds until the next one, through and out of nested groups,
 * and does not count toward numObjects. */
static void test_material_index_is_sticky(void **state)
{
    fixture f;
    durer_object_info o;
    uint32_t want[4] = {1, 0, 0, 2}, i;
    (void)state;
    load_ok(&f,
            "Materials { numMaterials 3 Material { } Material { } Material { } }\n"
            "Group { numObjects 3\n"
            "  MaterialIndex 1\n"
            "  Sphere { center 0 0 0 radius 1 }\n"
            "  Group { numObjects 1 MaterialIndex 0 Transform { Scale 1 2 3 Sphere { center 0 0 0 radius 1 } } }\n"
            "  Sphere { center 0 0 0 radius 1 }\n"
            "  MaterialIndex 2\n"
            "}\n"
            "\n",
            NULL);
    fixture_close(&f);
    load_ok(&f,
            "Materials { numMaterials 3 Material { } Material { } Material { } }\n"
            "Group { numObjects 4\n"
            "  MaterialIndex 1\n"
            "  Sphere { center 0 0 0 radius 1 }\n"
            "  Group { numObjects 1 MaterialIndex 0 Transform { Scale 1 2 3 Sphere { center 0 0 0 radius 1 } } }\n"
            "  Sphere { center 0 0 0 radius 1 }\n"
            "  MaterialIndex 2 MaterialIndex 2\n"
            "  Plane { normal 0 0 1 offset 0 }\n"
            "}\n",
            NULL);
    for (i = 0; i < 4; i++) {
        assert_int_equal(durer_scene_get_object(f.s, i, &o), DURER_OK);
        assert_int_equal(o.material, want[i]);
    }
    fixture_close(&f);
}

/* Transform { Translate 1 0 0  Scale 2 2 2  unit sphere }: M = T S, the
 * first op outermost: centre (1, 0, 0), radius 2.  Listed the other way,
 * M = S T: centre (2, 0, 0), radius 2. */
static void test_first_op_is_outermost(void **state)
{
    fixture f;
    durer_instance_info in;
    durer_hit hit;
    static const double ts[16] = {2, 0, 0, 1, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1};
    int i;
    (void)state;
    load_ok(
        &f,
        "Group { numObjects 2\n"
        "  Transform { Translate 1 0 0 Scale 2 2 2 Sphere { center 0 0 0 radius 1 } }\n"
        "  Transform { Scale 2 2 2 Translate 1 0 0 Transform { Translate 0 0 10 Sphere { center 0 0 0 radius 1 } } }\n"
        "}\n",
        NULL);
    assert_int_equal(durer_scene_get_instance(f.s, 0, &in), DURER_OK);
    for (i = 0; i < 16; i++) assert_close(in.matrix[i], ts[i], 0, 0);
    commit(&f);
    /* from x = 10 along -x: the first sphere's surface at x = 3 */
    assert_int_equal(cast(f.s, tv3(10, 0, 0), tv3(-1, 0, 0), &hit), DURER_HIT);
    assert_close(hit.t, 7, EPS, 0);
    assert_vec_close(hit.normal, 1, 0, 0, EPS, EPS);
    assert_int_equal(hit.object_id, 0);
    /* the second: S T (T' sphere): centre (2, 0, 20), radius 2, seen from x = 10 */
    assert_int_equal(cast(f.s, tv3(10, 0, 20), tv3(-1, 0, 0), &hit), DURER_HIT);
    assert_close(hit.t, 6, EPS, 0);
    assert_int_equal(hit.object_id, 1);
    fixture_close(&f);
}

static void expect_instance_matrix(durer_scene *s, uint32_t id, const double *want3x4)
{
    durer_instance_info in;
    int i;
    assert_int_equal(durer_scene_get_instance(s, id, &in), DURER_OK);
    for (i = 0; i < 12; i++) assert_close(in.matrix[i], want3x4[i], 1e-15, 1e-15);
    assert_close(in.matrix[15], 1, 0, 0);
}

/* Right-handed test_rotations, exact at multiples of 90 degrees. */
static void test_rotations(void **state)
{
    fixture f;
    double c30 = sqrt(3.0) / 2;
    const double rx90[12] = {1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0};
    const double ry90[12] = {0, 0, 1, 0, 0, 1, 0, 0, -1, 0, 0, 0};
    const double rz90[12] = {0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0};
    const double rz30[12] = {c30, -0.5, 0, 0, 0.5, c30, 0, 0, 0, 0, 1, 0};
    const double cyc[12] = {0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0};     /* 120 degrees about (1,1,1): x -> y -> z */
    const double rxm450[12] = {1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0}; /* -450 = -90 */
    const double *want[6];
    int i;
    want[0] = rx90;
    want[1] = ry90;
    want[2] = rz90;
    want[3] = rz30;
    want[4] = cyc;
    want[5] = rxm450;
    (void)state;
    load_ok(&f,
            "Group { numObjects 6\n"
            "  Transform { XRotate 90 Sphere { center 0 0 0 radius 1 } }\n"
            "  Transform { YRotate 90 Sphere { center 0 0 0 radius 1 } }\n"
            "  Transform { Rotate { 0 0 2 90 } Sphere { center 0 0 0 radius 1 } }\n"
            "  Transform { ZRotate 30 Sphere { center 0 0 0 radius 1 } }\n"
            "  Transform { Rotate { 1 1 1 120 } Sphere { center 0 0 0 radius 1 } }\n"
            "  Transform { XRotate -450 Sphere { center 0 0 0 radius 1 } }\n"
            "}\n",
            NULL);
    for (i = 0; i < 6; i++) expect_instance_matrix(f.s, (uint32_t)i, want[i]);
    for (i = 0; i < 3; i++) {
        durer_instance_info in;
        durer_scene_get_instance(f.s, (uint32_t)i, &in);
        assert_true(in.matrix[i == 0 ? 5 : 0] == 0.0); /* exactly zero, not 6e-17 */
    }
    fixture_close(&f);
}

/* Matrix is read row by row, acting on column vectors: translation is the
 * fourth number of the first three rows.  Shear x' = x + 0.5 y of the unit
 * sphere: a ray at y = 0.6 along -x from x = 10 is, in object space, at
 * x = 10 - 0.3 and meets the sphere at x = 0.8: t = 8.9.  Its normal is
 * M^-T (0.8, 0.6, 0) = (0.8, -0.4 + 0.6, 0) = (0.8, 0.2, 0), normalised. */
static void test_matrix_rows_and_shear(void **state)
{
    fixture f;
    durer_hit hit;
    const double shear[12] = {1, 0.5, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    const double moved[12] = {1, 0, 0, 5, 0, 1, 0, 6, 0, 0, 1, 7};
    double n = sqrt(0.68);
    (void)state;
    load_ok(&f,
            "Group { numObjects 2\n"
            "  Transform { Matrix { 1 0.5 0 0  0 1 0 0  0 0 1 0  0 0 0 1 } Sphere { center 0 0 0 radius 1 } }\n"
            "  Transform { Matrix { 1 0 0 5  0 1 0 6  0 0 1 7  0 0 0 1 } Box { min -1 -1 -1 max 1 1 1 } }\n"
            "}\n",
            NULL);
    expect_instance_matrix(f.s, 0, shear);
    expect_instance_matrix(f.s, 1, moved);
    commit(&f);
    assert_int_equal(cast(f.s, tv3(10, 0.6, 0), tv3(-1, 0, 0), &hit), DURER_HIT);
    assert_close(hit.t, 8.9, EPS, 0);
    assert_vec_close(hit.point, 1.1, 0.6, 0, EPS, EPS);
    assert_vec_close(hit.normal, 0.8 / n, 0.2 / n, 0, EPS, EPS);
    /* the box moved to (5, 6, 7): its face z = 8 seen from z = 20 */
    assert_int_equal(cast(f.s, tv3(5, 6, 20), tv3(0, 0, -1), &hit), DURER_HIT);
    assert_close(hit.t, 12, EPS, 0);
    assert_int_equal(hit.object_id, 1);
    fixture_close(&f);
}

/* Anisotropic and nested: Scale 1 0.2 1 puts the top of the unit sphere at
 * y = 0.2; Translate 0 0 5 around UniformScale 2 gives a sphere of radius
 * 2 at z = 5, met from the origin along +z at t = 3. */
static void test_anisotropic_and_nested(void **state)
{
    fixture f;
    durer_hit hit;
    (void)state;
    load_ok(&f,
            "Group { numObjects 2\n"
            "  Transform { Scale 1 0.2 1 Sphere { center 0 0 0 radius 1 } }\n"
            "  Transform { Translate 0 0 5 Transform { UniformScale 2 Sphere { center 0 0 0 radius 1 } } }\n"
            "}\n",
            NULL);
    commit(&f);
    assert_int_equal(cast(f.s, tv3(0, 10, 0), tv3(0, -2, 0), &hit), DURER_HIT);
    assert_close(hit.t, 4.9, EPS, 0); /* (10 - 0.2) / 2 along a direction of length 2 */
    assert_vec_close(hit.normal, 0, 1, 0, EPS, EPS);
    assert_int_equal(cast(f.s, tv3(0, 0, 1.5), tv3(0, 0, 1), &hit), DURER_HIT);
    assert_close(hit.t, 1.5, EPS, 0);
    assert_int_equal(hit.object_id, 1);
    assert_vec_close(hit.normal, 0, 0, -1, EPS, EPS);
    fixture_close(&f);
}

/* Plane n.P = offset with n not unit: normal 0 2 0, offset 2 is y = 1.
 * The U-shaped polygon (concave) has a notch over 1 < x < 2, y > 1. */
static void test_primitives(void **state)
{
    fixture f;
    durer_hit hit;
    durer_object_info o;
    (void)state;
    load_ok(&f,
            "Group { numObjects 4\n"
            "  Plane { normal 0 2 0 offset 2 }\n"
            "  Transform { Translate 0 0 -10 Box { min -1 -2 -3 max 1 2 3 } }\n"
            "  Transform { Translate 0 0 10 Polygon { numVertices 8\n"
            "    vertex 0 0 0 vertex 3 0 0 vertex 3 3 0 vertex 2 3 0\n"
            "    vertex 2 1 0 vertex 1 1 0 vertex 1 3 0 vertex 0 3 0 } }\n"
            "  Transform { Translate 0 0 20 Triangle { vertex0 0 0 0 vertex1 1 0 0 vertex2 0 1 0 } }\n"
            "}\n",
            NULL);
    assert_int_equal(durer_scene_get_object(f.s, 0, &o), DURER_OK);
    assert_vec_close(o.u.plane.normal, 0, 1, 0, 0, 0);
    assert_close(o.u.plane.offset, 1, 0, 0);
    assert_int_equal(durer_scene_get_object(f.s, 2, &o), DURER_OK);
    assert_int_equal(o.u.polygon.count, 8);
    commit(&f);
    assert_int_equal(cast(f.s, tv3(0, 5, 0), tv3(0, -1, 0), &hit), DURER_HIT);
    assert_close(hit.t, 4, EPS, 0);
    assert_int_equal(hit.object_id, 0);
    /* box face z = -10 + 3 from z = -2 along -z (plane y = 1 is not crossed at y = 0) */
    assert_int_equal(cast(f.s, tv3(0.5, 0, -2), tv3(0, 0, -1), &hit), DURER_HIT);
    assert_close(hit.t, 5, EPS, 0);
    assert_int_equal(hit.object_id, 1);
    assert_vec_close(hit.normal, 0, 0, 1, EPS, EPS);
    /* polygon: the body at (0.5, 0.5) and (2.5, 2.5); the notch at (1.5, 2) */
    assert_int_equal(cast(f.s, tv3(0.5, 0.5, 15), tv3(0, 0, -1), &hit), DURER_HIT);
    assert_close(hit.t, 5, EPS, 0);
    assert_int_equal(hit.object_id, 2);
    assert_int_equal(cast(f.s, tv3(2.5, 0.5, 15), tv3(0, 0, -1), &hit), DURER_HIT);
    assert_int_equal(hit.object_id, 2);
    assert_int_equal(cast(f.s, tv3(1.5, 0.5, 15), tv3(0, 0, -1), &hit), DURER_HIT);
    assert_int_equal(cast(f.s, tv3(1.5, 0.9, 15), tv3(0, 0, -1), &hit), DURER_HIT);
    assert_int_equal(cast(f.s, tv3(0.5, 0.9, 10.5), tv3(1, 0, 0), &hit), DURER_MISS); /* beside it */
    /* the triangle at z = 20, normal (v1 - v0) x (v2 - v0) = +z */
    assert_int_equal(cast(f.s, tv3(0.25, 0.25, 25), tv3(0, 0, -1), &hit), DURER_HIT);
    assert_close(hit.t, 5, EPS, 0);
    assert_int_equal(hit.object_id, 3);
    assert_vec_close(hit.normal, 0, 0, 1, EPS, EPS);
    assert_int_equal(cast(f.s, tv3(0, 0, 0), tv3(0, 0, 0), &hit), DURER_ERROR_INVALID_ARGUMENT);
    fixture_close(&f);

    /* a ray through the notch of the U meets nothing (the plane is behind) */
    load_ok(&f,
            "Group { numObjects 1 Polygon { numVertices 8\n"
            "    vertex 0 0 0 vertex 3 0 0 vertex 3 3 0 vertex 2 3 0\n"
            "    vertex 2 1 0 vertex 1 1 0 vertex 1 3 0 vertex 0 3 0 } }\n",
            NULL);
    commit(&f);
    assert_int_equal(cast(f.s, tv3(1.5, 2, 5), tv3(0, 0, -1), &hit), DURER_MISS);
    assert_int_equal(cast(f.s, tv3(1.5, 0.5, 5), tv3(0, 0, -1), &hit), DURER_HIT);
    assert_vec_close(hit.normal, 0, 0, 1, EPS, EPS); /* counter-clockwise from +z */
    fixture_close(&f);
}

static void test_checkerboard_and_texture_stand_ins(void **state)
{
    fixture f;
    durer_material_info m;
    const char *text =
        "Materials { numMaterials 5\n"
        "  Material { diffuseColor 1 0 0 }\n"
        "  Material { diffuseColor 0 0 1 }\n"
        "  Checkerboard { materialIndex 1 materialIndex 0 Transform { Translate 1 2 3 UniformScale 4 } }\n"
        "  Wood { Transform { XRotate 10 } materialIndex 2 materialIndex 0\n"
        "         octaves 3 frequency 2 amplitude 1 }\n"
        "  Marble { materialIndex 1 materialIndex 2 }\n"
        "}\n";
    (void)state;
    load_ok(&f, text, NULL);
    assert_int_equal(durer_scene_get_material(f.s, 2, &m), DURER_OK);
    assert_int_equal(m.kind, DURER_MATERIAL_CHECKER);
    assert_int_equal(m.material_a, 1);
    assert_int_equal(m.material_b, 0);
    assert_close(m.matrix[0], 4, 0, 0); /* T S: translation stays 1 2 3 */
    assert_close(m.matrix[3], 1, 0, 0);
    assert_close(m.matrix[7], 2, 0, 0);
    assert_close(m.matrix[11], 3, 0, 0);
    /* Wood stands in as material 2, the checker; Marble as material 1 */
    assert_int_equal(durer_scene_get_material(f.s, 3, &m), DURER_OK);
    assert_int_equal(m.kind, DURER_MATERIAL_CHECKER);
    assert_int_equal(m.material_a, 1);
    assert_close(m.matrix[0], 4, 0, 0);
    assert_int_equal(durer_scene_get_material(f.s, 4, &m), DURER_OK);
    assert_int_equal(m.kind, DURER_MATERIAL_PHONG);
    assert_close(m.phong.diffuse.b, 1, 0, 0);
    assert_int_equal(f.msgs.warnings, 2);
    assert_string_equal(
        f.msgs.warning[0],
        "t.txt:5:3: Wood is read but not rendered: it shades with its first material (materialIndex 2)");
    assert_string_equal(
        f.msgs.warning[1],
        "t.txt:7:3: Marble is read but not rendered: it shades with its first material (materialIndex 1)");
    fixture_close(&f);
}

/* One warning per material, at the first of its untraced fields. */
static void test_reflection_and_refraction_warn_once(void **state)
{
    fixture f;
    (void)state;
    load_ok(&f,
            "Materials { numMaterials 4\n"
            "  Material { diffuseColor 1 1 1\n"
            "    transparentColor 0.5 0.5 0.5\n"
            "    reflectiveColor 0.1 0 0 indexOfRefraction 1.5 }\n"
            "  Material { reflectiveColor 0 0 0 transparentColor 0 0 0 indexOfRefraction 1 }\n"
            "  Material { reflectiveColor 0 0.2 0 }\n"
            "  Material { indexOfRefraction 1.3 }\n"
            "}\n",
            NULL);
    assert_int_equal(f.msgs.warnings, 3);
    assert_string_equal(f.msgs.warning[0], "t.txt:3:5: reflectiveColor, transparentColor and indexOfRefraction are "
                                           "read but not rendered: durer casts rays, it does not trace reflection or "
                                           "refraction");
    assert_string_equal(f.msgs.warning[1], "t.txt:6:14: reflectiveColor is read but not rendered: durer casts rays, it "
                                           "does not trace reflection");
    assert_string_equal(f.msgs.warning[2], "t.txt:7:14: indexOfRefraction is read but not rendered: durer casts rays, "
                                           "it does not trace refraction");
    assert_int_equal(durer_scene_material_count(f.s), 4);
    fixture_close(&f);
}

/* OBJ names resolve against the scene file's folder, and the loads of a
 * file count objects as its statements. */
static void test_obj_paths_resolve_against_the_scene(void **state)
{
    fixture f;
    durer_object_info o;
    (void)state;
    fixture_open(&f);
    assert_int_equal(durer_scene_load(f.s, SCENES_DIR "/mesh_instanced.txt"), DURER_OK);
    assert_int_equal(durer_scene_object_count(f.s), 3); /* three TriangleMesh statements */
    assert_int_equal(durer_scene_get_object(f.s, 2, &o), DURER_OK);
    assert_int_equal(o.type, DURER_OBJECT_MESH);
    assert_int_equal(o.u.mesh.triangle_count, 8); /* octahedron.obj */
    assert_int_equal(o.material, 2);
    fixture_close(&f);

    fixture_open(&f);
    assert_int_equal(durer_scene_load(f.s, SCENES_DIR "/mesh.txt"), DURER_OK);
    assert_int_equal(durer_scene_get_object(f.s, 0, &o), DURER_OK);
    assert_int_equal(o.u.mesh.vertex_count, 8);
    assert_int_equal(o.u.mesh.triangle_count, 12); /* six quads of cube_quads.obj, fanned */
    fixture_close(&f);
}

/* cube_quads.obj winds every quad counter-clockwise from outside: each
 * face's normal points away from the centre. */
static void test_scene_suite_cube_faces_point_out(void **state)
{
    static const double dirs[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    fixture f;
    durer_hit hit;
    int k;
    (void)state;
    fixture_open(&f);
    assert_int_equal(
        durer_scene_load_obj(f.s, DURER_ROOT_GROUP, SCENES_DIR "/cube_quads.obj", DURER_DEFAULT_MATERIAL, NULL),
        DURER_OK);
    commit(&f);
    for (k = 0; k < 6; k++) {
        durer_vec3 d = tv3(dirs[k][0], dirs[k][1], dirs[k][2]);
        /* from 5 d, off the face's centre sideways (no part along d) */
        durer_vec3 o =
            tv3(5 * d.x + 0.1 * (1 - fabs(d.x)), 5 * d.y + 0.2 * (1 - fabs(d.y)), 5 * d.z + 0.3 * (1 - fabs(d.z)));
        assert_int_equal(cast(f.s, o, tv3(-d.x, -d.y, -d.z), &hit), DURER_HIT);
        assert_close(hit.t, 4, EPS, 0);
        assert_vec_close(hit.normal, d.x, d.y, d.z, EPS, EPS);
    }
    fixture_close(&f);
}

/* durer's own scenes (the suite this parser ships): each loads without
 * warnings, commits and renders.  Scenes of later features test themselves. */
static void test_scene_suite_loads_and_renders(void **state)
{
    static const char *const suite[] = {
        "sphere.txt",
        "plane.txt",
        "box.txt",
        "triangle.txt",
        "polygon_convex.txt",
        "polygon_concave.txt",
        "mesh.txt",
        "mesh_instanced.txt",
        "camera_orthographic.txt",
        "camera_perspective.txt",
        "transform_anisotropic.txt",
        "transform_nested.txt",
        "transform_shear.txt",
        "lights_point.txt",
        "lights_directional.txt",
        "checkerboard.txt",
    };
    size_t k;
    (void)state;
    for (k = 0; k < sizeof suite / sizeof suite[0]; k++) {
        fixture f;
        char path[512];
        float color[16 * 16 * 3];
        snprintf(path, sizeof path, "%s/%s", SCENES_DIR, suite[k]);
        fixture_open(&f);
        if (durer_scene_load(f.s, path) != DURER_OK) {
            print_error("%s: %s\n", suite[k], durer_scene_error(f.s));
            fail();
        }
        assert_int_equal(f.msgs.warnings, 0);
        commit(&f);
        assert_int_equal(render_square(f.s, 16, color, NULL, NULL), DURER_OK);
        fixture_close(&f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_comments_crlf_and_glued_braces),
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_lights_and_cameras),
        cmocka_unit_test(test_ids_follow_file_order),
        cmocka_unit_test(test_material_index_is_sticky),
        cmocka_unit_test(test_first_op_is_outermost),
        cmocka_unit_test(test_rotations),
        cmocka_unit_test(test_matrix_rows_and_shear),
        cmocka_unit_test(test_anisotropic_and_nested),
        cmocka_unit_test(test_primitives),
        cmocka_unit_test(test_checkerboard_and_texture_stand_ins),
        cmocka_unit_test(test_reflection_and_refraction_warn_once),
        cmocka_unit_test(test_obj_paths_resolve_against_the_scene),
        cmocka_unit_test(test_scene_suite_cube_faces_point_out),
        cmocka_unit_test(test_scene_suite_loads_and_renders),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
