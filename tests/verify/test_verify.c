/* The harness's own tests: the decoding arithmetic, the files it reads and
 * writes, the silhouette classifier on geometry built for it, and its teeth:
 * POV-Ray given a perturbed scene (a radius off by 1e-3, a transform applied
 * the wrong way round) must make the comparison FAIL, while the same scene
 * passes.  Then the command line (parsed in-process) and the built
 * durer-verify itself: exit codes, --keep and --work, and the report. */
#include "testutil.h"
#include "verify.h"

#include <glob.h>
#include <png.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static vf_thresholds thresholds(void)
{
    vf_thresholds t;
    char err[512];
    int rc = vf_thresholds_load(DURER_SOURCE_DIR "/verify/thresholds.conf", &t, err, sizeof err);
    if (rc != 0) print_error("%s\n", err);
    assert_int_equal(rc, 0);
    return t;
}

static vf_run_options run_options(void)
{
    vf_run_options o;
    memset(&o, 0, sizeof o);
    o.thresholds = thresholds();
    return o;
}

/* -------------------------------------------------------------- scenes */

static void translation_then(double m[16], double tx, double ty, double tz, double angle_deg, int swapped)
{
    /* R = rotation about z; T = translation.  Right order: M = T R (rotate,
     * then move); swapped: M = R T. */
    double c = cos(angle_deg * 3.14159265358979323846 / 180), s = sin(angle_deg * 3.14159265358979323846 / 180);
    tidentity(m);
    m[0] = c, m[1] = -s, m[4] = s, m[5] = c;
    if (!swapped) {
        m[3] = tx, m[7] = ty, m[11] = tz;
    } else {
        m[3] = c * tx - s * ty, m[7] = s * tx + c * ty, m[11] = tz;
    }
}

/* Every primitive, an instanced mesh, CSG, both light kinds (the point light
 * with linear attenuation, which maps to a fade); `radius` is the
 * big sphere's, `swapped` applies one instance's transform the wrong way. */
static durer_scene *mixed_scene(double radius, int swapped)
{
    static const durer_vec3 tet[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    static const uint32_t tet_idx[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    durer_scene *s = durer_scene_create();
    durer_material red = {{0.9, 0.2, 0.2}, {0.5, 0.5, 0.5}, 20, 0.3}, grey = {{0.6, 0.6, 0.6}, {0, 0, 0}, 1, 0.3};
    durer_vec3 poly[5] = {{-3, -0.8, -2}, {-1.5, -0.8, -2}, {-1.5, 0.8, -2}, {-2.25, 0, -2}, {-3, 0.8, -2}};
    uint32_t mr, mg, id, mesh_group, csg_group, li;
    double m[16];
    assert_non_null(s);
    assert_int_equal(durer_scene_add_material(s, &red, &mr), DURER_OK);
    assert_int_equal(durer_scene_add_material(s, &grey, &mg), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(0, 0, 0), radius, mr, &id), DURER_OK);
    assert_int_equal(durer_scene_add_plane(s, DURER_ROOT_GROUP, tv3(0, 1, 0), -1.5, mg, &id), DURER_OK);
    assert_int_equal(durer_scene_add_box(s, DURER_ROOT_GROUP, tv3(1.2, -1, -1), tv3(2, 0, 0), mg, &id), DURER_OK);
    assert_int_equal(
        durer_scene_add_triangle(s, DURER_ROOT_GROUP, tv3(-2.2, 1, 0), tv3(-0.9, 1, 0), tv3(-1.5, 2.2, 0.5), mr, &id),
        DURER_OK);
    assert_int_equal(durer_scene_add_polygon(s, DURER_ROOT_GROUP, poly, 5, mg, &id), DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &mesh_group), DURER_OK);
    assert_int_equal(durer_scene_add_mesh(s, mesh_group, tet, 4, tet_idx, 4, mr, &id), DURER_OK);
    translation_then(m, 1.0, 0.9, 0.2, 30, 0);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, mesh_group, m, &id), DURER_OK);
    translation_then(m, -0.9, -1.2, 0.6, 75, swapped);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, mesh_group, m, &id), DURER_OK);
    /* A box with a spherical bite, up and to the left. */
    assert_int_equal(durer_scene_add_group(s, &csg_group), DURER_OK);
    assert_int_equal(durer_scene_add_box(s, csg_group, tv3(0.6, 1.0, -0.5), tv3(1.6, 1.8, 0.5), mg, &id), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, csg_group, tv3(0.6, 1.8, 0.5), 0.5, mr, &id), DURER_OK);
    assert_int_equal(durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_DIFFERENCE, csg_group, &id), DURER_OK);
    assert_int_equal(durer_scene_add_directional_light(s, tv3(-0.3, -1, -0.6), tcol(0.7, 0.7, 0.7), &li), DURER_OK);
    assert_int_equal(durer_scene_add_point_light(s, tv3(2, 3, 4), tcol(0.9, 0.7, 0.5), 0.5, 0.2, 0, &li), DURER_OK);
    assert_int_equal(durer_scene_set_ambient(s, tcol(0.2, 0.2, 0.2)), DURER_OK);
    assert_int_equal(durer_scene_set_background(s, tcol(0.1, 0.1, 0.3)), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

/* Off-axis and not square, so a mirrored or transposed camera shows. */
static vf_view perspective_view(const durer_scene *s)
{
    vf_view v;
    memset(&v, 0, sizeof v);
    v.scene = s;
    v.width = 64;
    v.height = 44;
    v.camera.kind = DURER_CAMERA_PERSPECTIVE;
    v.camera.position = tv3(1.5, 1.2, 6);
    v.camera.direction = tv3(-0.25, -0.2, -1);
    v.camera.up = tv3(0.1, 1, 0);
    v.camera.fov_degrees = 50;
    return v;
}

static void run_pair(const vf_view *durer_view, const vf_view *pov_view, vf_outcome *out)
{
    vf_run_options opt = run_options();
    char err[2048];
    char line[512];
    int rc = vf_run(durer_view, pov_view, &opt, out, err, sizeof err);
    if (rc != 0) print_error("%s\n", err);
    assert_int_equal(rc, 0);
    vf_result_line(&out->result, "   ", line, sizeof line);
    print_message("%s\n", line);
}

/* How many pixels of an image show object `id` through instance `inst`. */
static size_t pixels_of(const vf_image *im, uint32_t id, uint32_t inst)
{
    size_t n = (size_t)im->width * (size_t)im->height, k, count = 0;
    for (k = 0; k < n; k++) count += im->ids[k].object == id && im->ids[k].instance == inst;
    return count;
}

/* ---------------------------------------------------------------- teeth */

static void test_same_scene_passes(void **state)
{
    durer_scene *s = mixed_scene(1.0, 0);
    vf_view v = perspective_view(s);
    vf_run_options opt = run_options();
    vf_outcome out;
    uint32_t k;
    (void)state;
    run_pair(&v, &v, &out);
    if (!out.result.status_ok) print_error("%s\n", out.result.why);
    assert_true(out.result.status_ok);
    assert_true(out.mapping.lighting_exact);
    /* Everything is in view: sphere 0, plane 1, box 2, triangle 3, polygon
     * 4, the mesh (5) through instances 0 and 1, and the CSG object (8). */
    for (k = 0; k < 5; k++) assert_true(pixels_of(&out.pov, (uint32_t)k, DURER_INVALID_ID) > 20);
    assert_true(pixels_of(&out.pov, 5, 0) > 20);
    assert_true(pixels_of(&out.pov, 5, 1) > 20);
    assert_true(pixels_of(&out.pov, 8, DURER_INVALID_ID) > 20);
    assert_int_equal(out.result.disagree_px, 0);
    assert_true(out.result.id_agreement >= 99.9);
    assert_true(out.result.depth_rel_max <= 1e-6);
    assert_true(out.result.image_psnr >= 50);
    vf_outcome_free(&out, &opt);
    durer_scene_free(s);
}

/* durer draws the mixed scene, POV-Ray is given a perturbed one. */
static void run_perturbed(double radius, int swapped, vf_outcome *out)
{
    durer_scene *a = mixed_scene(1.0, 0), *b = mixed_scene(radius, swapped);
    vf_view va = perspective_view(a), vb = perspective_view(b);
    run_pair(&va, &vb, out);
    durer_scene_free(a);
    durer_scene_free(b);
}

static void test_radius_off_by_1e3_fails(void **state)
{
    vf_run_options opt = run_options();
    vf_outcome out;
    (void)state;
    run_perturbed(1.001, 0, &out);
    assert_false(out.result.status_ok);
    /* The sphere's front moves by about 1e-3 of ~6 units of depth. */
    assert_true(out.result.depth_rel_max > 1e-5);
    vf_outcome_free(&out, &opt);
}

static void test_transform_wrong_way_round_fails(void **state)
{
    vf_run_options opt = run_options();
    vf_outcome out;
    (void)state;
    run_perturbed(1.0, 1, &out);
    assert_false(out.result.status_ok);
    /* The tetrahedron lands elsewhere: ids differ away from any outline. */
    assert_true(out.result.disagree_px > 0);
    vf_outcome_free(&out, &opt);
}

/* A triangle and a tetrahedron mesh seen from the front, wound one way for
 * durer and the other for POV-Ray: the same pixels, the same depths, but
 * the opposite normals and sides.  A harness that turns normals toward the
 * ray passes this; comparing them with their orientation must not. */
static durer_scene *wound_scene(int reversed)
{
    static const durer_vec3 tet[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    static const uint32_t outward[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    uint32_t idx[12], id, g;
    durer_scene *s = durer_scene_create();
    durer_vec3 a = tv3(-2, -1, 0), b = tv3(-0.5, -1, 0), c = tv3(-1.2, 1, 0);
    double m[16];
    int k;
    for (k = 0; k < 12; k++) idx[k] = outward[reversed ? k - k % 3 + (3 - k % 3) % 3 : k];
    assert_non_null(s);
    assert_int_equal(durer_scene_add_triangle(s, DURER_ROOT_GROUP, a, reversed ? c : b, reversed ? b : c,
                                              DURER_DEFAULT_MATERIAL, &id),
                     DURER_OK);
    assert_int_equal(durer_scene_add_group(s, &g), DURER_OK);
    assert_int_equal(durer_scene_add_mesh(s, g, tet, 4, idx, 4, DURER_DEFAULT_MATERIAL, &id), DURER_OK);
    translation_then(m, 0.3, -0.4, 0.5, 20, 0);
    assert_int_equal(durer_scene_add_instance(s, DURER_ROOT_GROUP, g, m, &id), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    return s;
}

static void test_flipped_winding_fails(void **state)
{
    durer_scene *a = wound_scene(0), *b = wound_scene(1);
    vf_view va = perspective_view(a), vb = perspective_view(b);
    vf_run_options opt = run_options();
    vf_outcome out;
    (void)state;
    run_pair(&va, &va, &out); /* the control: the same winding passes */
    if (!out.result.status_ok) print_error("%s\n", out.result.why);
    assert_true(out.result.status_ok);
    assert_int_equal(out.result.front_px, 0);
    vf_outcome_free(&out, &opt);
    run_pair(&va, &vb, &out);
    assert_false(out.result.status_ok);
    assert_true(out.result.id_agreement >= 99.9); /* the same pixels ... */
    assert_true(out.result.depth_rel_max <= 1e-6);
    assert_true(out.result.normal_deg_max > 179); /* ... facing the other way */
    assert_true(out.result.front_px > 100);
    assert_non_null(strstr(out.result.why, "front side"));
    vf_outcome_free(&out, &opt);
    durer_scene_free(a);
    durer_scene_free(b);
}

/* durer's orthographic rays start at t = -inf: a camera inside the scene
 * still sees what is behind its window, and POV-Ray must too. */
static void test_orthographic_from_inside_passes(void **state)
{
    durer_scene *s = mixed_scene(1.0, 0);
    vf_view v = perspective_view(s);
    vf_run_options opt = run_options();
    vf_outcome out;
    (void)state;
    v.camera.kind = DURER_CAMERA_ORTHOGRAPHIC;
    v.camera.position = tv3(0.2, 0.1, 0);
    v.camera.size = 5;
    v.width = 40;
    v.height = 36;
    run_pair(&v, &v, &out);
    if (!out.result.status_ok) print_error("%s\n", out.result.why);
    assert_true(out.result.status_ok);
    assert_true(out.result.depth_rel_max <= 1e-6);
    vf_outcome_free(&out, &opt);
    durer_scene_free(s);
}

/* ----------------------------------------------------- the classifier */

static void copy_image(const vf_image *from, vf_image *to)
{
    size_t n = (size_t)from->width * (size_t)from->height;
    assert_int_equal(vf_image_alloc(to, from->width, from->height), 0);
    memcpy(to->ids, from->ids, n * sizeof *to->ids);
    memcpy(to->position, from->position, 3 * n * sizeof(double));
    memcpy(to->normal, from->normal, 3 * n * sizeof(double));
    memcpy(to->front, from->front, n);
    memcpy(to->depth, from->depth, n * sizeof(double));
    memcpy(to->color, from->color, 3 * n * sizeof(float));
}

/* An 8x8 orthographic view 8 units wide from z = 5, looking down -z:
 * pixel centres at x = -3.5 ... 3.5, y = 3.5 ... -3.5. */
static vf_view ortho_view_8(const durer_scene *s)
{
    vf_view v;
    memset(&v, 0, sizeof v);
    v.scene = s;
    v.width = v.height = 8;
    v.camera.kind = DURER_CAMERA_ORTHOGRAPHIC;
    v.camera.position = tv3(0, 0, 5);
    v.camera.direction = tv3(0, 0, -1);
    v.camera.up = tv3(0, 1, 0);
    v.camera.size = 8;
    return v;
}

/* An 8x8 orthographic view 8 units wide: pixel centres at x = -3.5 ... 3.5.
 * The box's left face is x = 0.5, exactly under the centres of column 4,
 * so those pixels are on an outline; column 6 (x = 2.5) is well inside. */
static void test_silhouette_is_computed(void **state)
{
    durer_scene *s = durer_scene_create();
    vf_thresholds t = thresholds();
    vf_image d, p;
    vf_mapping map;
    vf_result r;
    vf_view v;
    char err[256];
    uint32_t id;
    size_t edge = 3 * 8 + 4, inside = 3 * 8 + 6, k;
    (void)state;
    assert_int_equal(
        durer_scene_add_box(s, DURER_ROOT_GROUP, tv3(0.5, -10, -1), tv3(10, 10, 1), DURER_DEFAULT_MATERIAL, &id),
        DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    v = ortho_view_8(s);
    assert_int_equal(vf_durer_render(&v, &d, err, sizeof err), 0);
    assert_int_equal(d.ids[inside].object, id);
    copy_image(&d, &p);
    memset(&map, 0, sizeof map);
    map.lighting_exact = 1;
    /* Identical buffers: everything agrees. */
    assert_int_equal(vf_compare(&v, &d, &p, &map, &t, &r), 0);
    assert_true(r.status_ok);
    assert_int_equal(r.silhouette_px, 0);
    vf_result_free(&r);
    /* The "other renderer" decides the outline pixel the other way, and
     * misses a pixel in the middle of the face. */
    p.ids[edge].object = d.ids[edge].object == id ? DURER_INVALID_ID : id;
    p.ids[edge].instance = p.ids[edge].leaf = DURER_INVALID_ID;
    p.ids[inside].object = DURER_INVALID_ID;
    assert_int_equal(vf_compare(&v, &d, &p, &map, &t, &r), 0);
    assert_int_equal(r.cls[edge], VF_PX_SILHOUETTE);
    assert_int_equal(r.cls[inside], VF_PX_DISAGREE);
    assert_int_equal(r.silhouette_px, 1);
    assert_int_equal(r.disagree_px, 1);
    assert_false(r.status_ok);
    for (k = 0; k < 64; k++)
        if (k != edge && k != inside) assert_true(r.cls[k] == VF_PX_AGREE || r.cls[k] == VF_PX_MISS);
    vf_result_free(&r);
    vf_image_free(&d);
    vf_image_free(&p);
    durer_scene_free(s);
}

/* Two triangles sharing the diagonal x = y of an 8x8 orthographic view:
 * the pixel centres (i + 0.5 - 4, 3.5 - j) lie on it where i + j = 7.
 * The other renderer giving such a pixel to the other triangle (same
 * point, same normal) is a tie, and agrees; a pixel the other renderer
 * sees but durer does not (a crack) is not. */
static void test_shared_edge_ties_agree(void **state)
{
    durer_scene *s = durer_scene_create();
    vf_thresholds t = thresholds();
    vf_image d, p;
    vf_mapping map;
    vf_result r;
    vf_view v;
    char err[256];
    uint32_t a, b;
    size_t on_edge = 3 * 8 + 4, k; /* i = 4, j = 3 */
    (void)state;
    assert_int_equal(durer_scene_add_triangle(s, DURER_ROOT_GROUP, tv3(-4, -4, 0), tv3(4, -4, 0), tv3(4, 4, 0),
                                              DURER_DEFAULT_MATERIAL, &a),
                     DURER_OK);
    assert_int_equal(durer_scene_add_triangle(s, DURER_ROOT_GROUP, tv3(-4, -4, 0), tv3(4, 4, 0), tv3(-4, 4, 0),
                                              DURER_DEFAULT_MATERIAL, &b),
                     DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    v = ortho_view_8(s);
    assert_int_equal(vf_durer_render(&v, &d, err, sizeof err), 0);
    assert_true(d.ids[on_edge].object == a || d.ids[on_edge].object == b);
    copy_image(&d, &p);
    memset(&map, 0, sizeof map);
    map.lighting_exact = 1;
    for (k = 0; k < 8; k++) { /* every diagonal pixel to the other triangle */
        size_t px = (7 - k) * 8 + k;
        p.ids[px].object = d.ids[px].object == a ? b : a;
    }
    assert_int_equal(vf_compare(&v, &d, &p, &map, &t, &r), 0);
    assert_true(r.status_ok);
    assert_int_equal(r.tie_px, 8);
    assert_close(r.id_agreement, 100, 0, 0);
    vf_result_free(&r);
    /* durer missing there while the other renderer hits is no tie */
    d.ids[on_edge].object = DURER_INVALID_ID;
    d.depth[on_edge] = INFINITY;
    assert_int_equal(vf_compare(&v, &d, &p, &map, &t, &r), 0);
    assert_int_equal(r.tie_px, 7);
    assert_true(r.cls[on_edge] == VF_PX_SILHOUETTE || r.cls[on_edge] == VF_PX_DISAGREE);
    assert_true(r.id_agreement < 100);
    vf_result_free(&r);
    vf_image_free(&d);
    vf_image_free(&p);
    durer_scene_free(s);
}

/* --------------------------------------------------------- arithmetic */

/* POV-Ray writes round(65535 value); the fine passes hold frac(K^l v). */
static void test_fine_passes_decode(void **state)
{
    uint64_t x = 12345;
    int n;
    (void)state;
    for (n = 0; n < 20000; n++) {
        uint16_t s[VF_FINE_LEVELS];
        double v, k = 1, got;
        int level;
        x = x * 6364136223846793005ull + 1442695040888963407ull;
        v = (double)(x >> 11) / 9007199254740992.0;                               /* [0, 1) */
        if (n < 4) v = n == 0 ? 0 : n == 1 ? 1 : n == 2 ? 1 - 1e-12 : 0.5 / 4096; /* ends and wraps */
        for (level = 0; level < VF_FINE_LEVELS; level++) {
            double value = level == 0 ? v : k * v - floor(k * v);
            s[level] = (uint16_t)floor(65535 * value + 0.5);
            k *= VF_FINE_K;
        }
        got = vf_decode_levels(s);
        /* Half a step of the finest pass: 0.5 / (65535 K^2). */
        assert_close(got, v, 0, 0.5 / (65535.0 * VF_FINE_K * VF_FINE_K) + 1e-15);
    }
}

/* POV-Ray's slope pattern is linear in the angle: v = 1/2 + asin(c)/pi. */
static void test_slope_inverse(void **state)
{
    static const double c[] = {-1, -0.75, -0.1, 0, 1e-9, 0.3, 0.999, 1};
    size_t k;
    (void)state;
    for (k = 0; k < sizeof c / sizeof c[0]; k++)
        assert_close(vf_slope_to_component(0.5 + asin(c[k]) / 3.14159265358979323846), c[k], 1e-15, 1e-15);
}

/* ----------------------------------------------------------------- files */

static void temp_path(char *path, size_t size, const char *name)
{
    snprintf(path, size, "%s/verify-test-%ld-%s", DURER_BUILD_DIR, (long)getpid(), name);
}

static void test_ppm_read(void **state)
{
    char path[1024], err[256];
    static const unsigned char p16[] = {'P',  '6',  '\n', '#', ' ', 'c',  '\n', '2',  ' ',  '1',
                                        '\n', '6',  '5',  '5', '3', '5',  '\n', 0x12, 0x34, 0,
                                        1,    0xFF, 0xFF, 0,   0,   0x80, 0,    0xAB, 0xCD};
    static const unsigned char p8[] = {'P', '6', ' ', '1', ' ', '1', ' ', '2', '5', '5', '\n', 0, 128, 255};
    int w, h;
    uint16_t *rgb;
    FILE *f;
    (void)state;
    temp_path(path, sizeof path, "a.ppm");
    f = fopen(path, "wb");
    assert_non_null(f);
    fwrite(p16, 1, sizeof p16, f);
    fclose(f);
    assert_int_equal(vf_ppm_read(path, &w, &h, &rgb, err, sizeof err), 0);
    assert_int_equal(w, 2);
    assert_int_equal(h, 1);
    assert_int_equal(rgb[0], 0x1234);
    assert_int_equal(rgb[1], 1);
    assert_int_equal(rgb[2], 0xFFFF);
    assert_int_equal(rgb[4], 0x8000);
    assert_int_equal(rgb[5], 0xABCD);
    free(rgb);
    f = fopen(path, "wb");
    fwrite(p8, 1, sizeof p8, f);
    fclose(f);
    assert_int_equal(vf_ppm_read(path, &w, &h, &rgb, err, sizeof err), 0);
    assert_int_equal(rgb[1], 128 * 257);
    assert_int_equal(rgb[2], 65535);
    free(rgb);
    f = fopen(path, "wb");
    fwrite(p8, 1, sizeof p8 - 1, f); /* one sample short */
    fclose(f);
    assert_int_equal(vf_ppm_read(path, &w, &h, &rgb, err, sizeof err), -1);
    assert_non_null(strstr(err, "truncated"));
    unlink(path);
}

/* Read a PNG back with libpng: what the report writes is what a reader sees. */
static unsigned char *read_png(const char *path, int *width, int *height)
{
    png_image im;
    unsigned char *rgb;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&im, path)) {
        print_error("%s: %s\n", path, im.message);
        return NULL;
    }
    im.format = PNG_FORMAT_RGB;
    rgb = malloc(PNG_IMAGE_SIZE(im));
    assert_non_null(rgb);
    if (!png_image_finish_read(&im, NULL, rgb, 0, NULL)) {
        print_error("%s: %s\n", path, im.message);
        free(rgb);
        return NULL;
    }
    *width = (int)im.width;
    *height = (int)im.height;
    return rgb;
}

static void test_png_reads_back(void **state)
{
    unsigned char rgb[3 * 5 * 3], *back;
    char path[1024], err[512];
    int w = 0, h = 0, k;
    (void)state;
    for (k = 0; k < (int)sizeof rgb; k++) rgb[k] = (unsigned char)(k * 37 + 11);
    temp_path(path, sizeof path, "a.png");
    assert_int_equal(vf_png_write(path, 5, 3, rgb, err, sizeof err), 0);
    back = read_png(path, &w, &h);
    assert_non_null(back);
    assert_int_equal(w, 5);
    assert_int_equal(h, 3);
    assert_memory_equal(back, rgb, sizeof rgb);
    free(back);
    unlink(path);
    /* A folder that does not exist: the message names the file and why. */
    temp_path(path, sizeof path, "no-such-folder/a.png");
    assert_int_equal(vf_png_write(path, 5, 3, rgb, err, sizeof err), -1);
    assert_non_null(strstr(err, "no-such-folder/a.png: No such file or directory"));
}

static void test_thresholds_file(void **state)
{
    vf_thresholds t = thresholds();
    char path[1024], err[512];
    FILE *f;
    (void)state;
    /* The limits issue 5 sets. */
    assert_close(t.id_agreement_min, 99.9, 0, 0);
    assert_close(t.depth_rel_max, 1e-6, 0, 0);
    assert_close(t.depth_rel_max_single, 1e-5, 0, 0);
    assert_close(t.normal_deg_max, 0.01, 0, 0);
    assert_close(t.image_psnr_min, 50, 0, 0);
    temp_path(path, sizeof path, "t.conf");
    f = fopen(path, "w");
    fputs("# a comment\nid_agreement_min 99\nnormal_deg_mx 1\n", f);
    fclose(f);
    assert_int_equal(vf_thresholds_load(path, &t, err, sizeof err), -1);
    assert_non_null(strstr(err, ":3: unknown threshold 'normal_deg_mx'"));
    f = fopen(path, "w");
    fputs("id_agreement_min 99 # no others\n", f);
    fclose(f);
    assert_int_equal(vf_thresholds_load(path, &t, err, sizeof err), -1);
    assert_non_null(strstr(err, "is not given"));
    unlink(path);
}

/* Translate a one-sphere scene with the given material and point light
 * attenuation; what the translation says about it lands in *map. */
static void translate_lit_sphere(const durer_material *mat, double c, double l, double q, vf_mapping *map)
{
    durer_scene *s = durer_scene_create();
    vf_encoding enc = {{-1, -1, -1}, {1, 1, 1}};
    vf_view v;
    char err[256];
    uint32_t m, id;
    FILE *f = tmpfile();
    assert_non_null(f);
    assert_int_equal(durer_scene_add_material(s, mat, &m), DURER_OK);
    assert_int_equal(durer_scene_add_sphere(s, DURER_ROOT_GROUP, tv3(0, 0, 0), 1, m, &id), DURER_OK);
    assert_int_equal(durer_scene_add_point_light(s, tv3(0, 3, 3), tcol(1, 1, 1), c, l, q, &id), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    v = perspective_view(s);
    assert_int_equal(vf_translate(f, &v, &enc, map, err, sizeof err), 0);
    fclose(f);
    durer_scene_free(s);
}

/* What cannot be reproduced is said, not hidden: POV-Ray's phong is grey,
 * and its fade 2/(1+(d/fd)^fp) equals 1/(c + k d^p) only up to a factor
 * 2c, so c = 0 or both l and q do not map. */
static void test_lighting_that_does_not_map(void **state)
{
    durer_material tinted = {{0.5, 0.5, 0.5}, {1, 0.5, 0.5}, 10, 0}, grey = {{0.5, 0.5, 0.5}, {1, 1, 1}, 10, 0};
    vf_mapping map;
    (void)state;
    translate_lit_sphere(&tinted, 0, 0, 0.5, &map);
    assert_false(map.lighting_exact);
    assert_non_null(strstr(map.why, "material 0: coloured specular"));
    assert_non_null(strstr(map.why, "light 0: attenuation 0 0 0.5"));
    translate_lit_sphere(&grey, 1, 0.25, 0.5, &map);
    assert_false(map.lighting_exact);
    assert_non_null(strstr(map.why, "light 0: attenuation 1 0.25 0.5"));
    translate_lit_sphere(&grey, 2, 0, 0.5, &map);
    assert_true(map.lighting_exact);
    translate_lit_sphere(&grey, 0.5, 3, 0, &map);
    assert_true(map.lighting_exact);
}

/* ------------------------------------------------------- translation */

/* durer's committed scene against verify's own reading of the same file. */
static int translations_agree(const char *durer_file, const char *reader_file, char *why, size_t why_size)
{
    durer_scene *s = durer_scene_create();
    vf_structure a, b;
    int rc;
    assert_int_equal(durer_scene_load(s, durer_file), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(vf_structure_of_scene(s, &a, why, why_size), 0);
    if (vf_structure_of_file(reader_file, &b, why, why_size) != 0) {
        vf_structure_free(&a);
        durer_scene_free(s);
        return -1;
    }
    rc = vf_structure_compare(&a, &b, why, why_size);
    vf_structure_free(&a);
    vf_structure_free(&b);
    durer_scene_free(s);
    return rc;
}

/* Case k: the files a (durer's reading) and b (verify's) agree when says
 * is NULL, else differ with says in the reason. */
static void expect_told(size_t k, const char *a, const char *b, const char *says)
{
    char why[1024];
    int rc = translations_agree(a, b, why, sizeof why);
    if (!says) {
        if (rc != 0) print_error("case %lu: %s\n", (unsigned long)k, why);
        assert_int_equal(rc, 0);
        return;
    }
    assert_int_equal(rc, -1);
    if (!strstr(why, says)) print_error("case %lu: no '%s' in: %s\n", (unsigned long)k, says, why);
    assert_non_null(strstr(why, says));
}

/* Every scene of the project and the course reads the same both ways. */
static void test_every_scene_translates_the_same_both_ways(void **state)
{
    glob_t g;
    size_t k;
    char why[1024];
    (void)state;
    assert_int_equal(glob(DURER_SOURCE_DIR "/scenes/*.txt", 0, NULL, &g), 0);
    assert_int_equal(glob(DURER_SOURCE_DIR "/scenes/mit6837/scene*.txt", GLOB_APPEND, NULL, &g), 0);
    assert_true(g.gl_pathc > 90);
    for (k = 0; k < g.gl_pathc; k++) {
        int rc = translations_agree(g.gl_pathv[k], g.gl_pathv[k], why, sizeof why);
        if (rc != 0) print_error("%s: %s\n", g.gl_pathv[k], why);
        assert_int_equal(rc, 0);
    }
    globfree(&g);
}

/* What a parser bug looks like: durer reads one text, the reader another
 * that differs in one sign; each must be told, and named. */
static void test_translations_that_differ_are_told(void **state)
{
    static const struct {
        const char *durer, *file, *says;
    } cases[] = {
        {"Transform { XRotate 30 Sphere { center 0 1 0 radius 1 } }",
         "Transform { XRotate -30 Sphere { center 0 1 0 radius 1 } }", "differ in the transform"},
        {"Plane { normal 0 2 0 offset -1 }", "Plane { normal 0 2 0 offset 1 }", "(plane): durer's scene and the file differ in the shape"},
        {"Plane { normal 0 2 0 offset -1 }", "Plane { normal 0 1 0 offset -0.5 }", NULL}, /* the same plane */
        {"Transform { Rotate { 1 1 0 40 } Translate 1 2 3 Box { min 0 0 0 max 1 1 1 } }",
         "Transform { Translate 1 2 3 Rotate { 1 1 0 40 } Box { min 0 0 0 max 1 1 1 } }", "differ in the transform"},
        {"MaterialIndex 1 Triangle { vertex0 0 0 0 vertex1 1 0 0 vertex2 0 1 0 }",
         "MaterialIndex 0 Triangle { vertex0 0 0 0 vertex1 1 0 0 vertex2 0 1 0 }", "differ in the material"},
        {"Triangle { vertex0 0 0 0 vertex1 1 0 0 vertex2 0 1 0 }",
         "Triangle { vertex0 0 0 0 vertex1 0 1 0 vertex2 1 0 0 }", "differ in the shape"},
        {"CSG { operation difference Sphere { center 0 0 0 radius 1 } Box { min 0 0 0 max 1 1 1 } }",
         "CSG { operation intersection Sphere { center 0 0 0 radius 1 } Box { min 0 0 0 max 1 1 1 } }",
         "differ in the CSG operation"},
        {"Sphere { center 0 0 0 radius 1 }", "Sphere { center 0 0 0 radius 1 } Sphere { center 0 0 0 radius 2 }",
         "1 objects in durer's scene, 2 in the file"},
        {"Sphere { center 0 0 0 radius 1 }", "Sphere { centre 0 0 0 radius 1 }", "unexpected 'centre'"},
    };
    char a[1024], b[1024];
    size_t k;
    (void)state;
    temp_path(a, sizeof a, "durer_reads.txt");
    temp_path(b, sizeof b, "reader_reads.txt");
    for (k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const char *texts[2], *paths[2];
        int i, n[2];
        texts[0] = cases[k].durer, texts[1] = cases[k].file;
        paths[0] = a, paths[1] = b;
        for (i = 0; i < 2; i++) {
            FILE *f = fopen(paths[i], "w");
            assert_non_null(f);
            /* numObjects counts the statements at the top of the group */
            n[i] = strstr(texts[i], "} Sphere") ? 2 : 1;
            fprintf(f, "Materials { numMaterials 2 Material { diffuseColor 1 0 0 } Material { } }\n"
                       "Group { numObjects %d\n%s\n}\n",
                    n[i], texts[i]);
            assert_int_equal(fclose(f), 0);
        }
        expect_told(k, a, b, cases[k].says);
    }
    unlink(a);
    unlink(b);
}

/* A light the parser misreads must be told too: the translation takes the
 * lights from durer's scene, so only the structure sees the file's. */
static void test_lights_that_differ_are_told(void **state)
{
    static const struct {
        const char *durer, *file, *says;
    } cases[] = {
        {"PointLight { position 1 2 3 color 1 1 1 attenuation 1 0.5 0.25 }",
         "PointLight { position 1 2 3 color 1 1 1 attenuation 0.25 0.5 1 }", "light 0 differs (number 7"},
        {"PointLight { position 1 2 3 color 1 1 1 }", "PointLight { color 1 1 1 position 1 2 3 attenuation 1 0 0 }",
         NULL},
        {"PointLight { position 1 2 3 color 1 1 1 }", "PointLight { position 1 2 -3 color 1 1 1 }",
         "light 0 differs (number 3"},
        {"DirectionalLight { direction 0 -2 0 color 1 0.5 0 }", "DirectionalLight { direction 0 -1 0 color 1 0.5 0 }",
         NULL},
        {"DirectionalLight { direction 0 -1 0 color 1 0.5 0 }", "PointLight { position 0 -1 0 color 1 0.5 0 }",
         "light 0 differs (number 0"},
    };
    char a[1024], b[1024];
    size_t k;
    (void)state;
    temp_path(a, sizeof a, "durer_reads.txt");
    temp_path(b, sizeof b, "reader_reads.txt");
    for (k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const char *texts[2], *paths[2];
        int i;
        texts[0] = cases[k].durer, texts[1] = cases[k].file;
        paths[0] = a, paths[1] = b;
        for (i = 0; i < 2; i++) {
            FILE *f = fopen(paths[i], "w");
            assert_non_null(f);
            fprintf(f, "Lights { numLights 1 %s }\nGroup { numObjects 1 Sphere { center 0 0 0 radius 1 } }\n", texts[i]);
            assert_int_equal(fclose(f), 0);
        }
        expect_told(k, a, b, cases[k].says);
    }
    unlink(a);
    unlink(b);
}

/* ------------------------------------------------------ command line */

/* vf_parse_args on a command line given as one string of words. */
static int parse_words(const char *line, vf_args *a, char *err, size_t err_size)
{
    static char buf[512];
    char *argv[32], *p;
    int argc = 0, rc;
    snprintf(buf, sizeof buf, "durer-verify %s", line);
    for (p = strtok(buf, " "); p && argc < 31; p = strtok(NULL, " ")) argv[argc++] = p;
    argv[argc] = NULL;
    rc = vf_parse_args(argc, argv, "default.conf", a, err, err_size);
    return rc;
}

/* A command line refused with `code`, its message holding `says` (NULL:
 * any message). */
static void expect_args_refused(const char *line, int code, const char *says)
{
    vf_args a;
    char err[1024];
    assert_int_equal(parse_words(line, &a, err, sizeof err), code);
    if (says && !strstr(err, says)) print_error("\"%s\": no \"%s\" in: %s\n", line, says, err);
    if (says) assert_non_null(strstr(err, says));
    free(a.scenes);
}

static void test_size_is_as_durer_render(void **state)
{
    vf_args a;
    char err[512];
    long h;
    (void)state;
    /* `durer render --size 64`: the height comes from the camera later. */
    assert_int_equal(parse_words("--size 64 s.txt", &a, err, sizeof err), VF_EXIT_OK);
    assert_int_equal(a.width, 64);
    assert_int_equal(a.height, 0);
    assert_int_equal(a.scene_count, 1);
    free(a.scenes);
    assert_int_equal(parse_words("a.txt --size=64x32 b.txt --shadows --accel=grid -- --c.txt", &a, err, sizeof err),
                     VF_EXIT_OK);
    assert_int_equal(a.width, 64);
    assert_int_equal(a.height, 32);
    assert_true(a.shadows);
    assert_int_equal(a.methods.value[DURER_OPTION_ACCEL], DURER_ACCEL_GRID);
    assert_string_equal(a.thresholds, "default.conf");
    /* Scenes in the order given, between options and after "--". */
    assert_int_equal(a.scene_count, 3);
    assert_string_equal(a.scenes[0], "a.txt");
    assert_string_equal(a.scenes[1], "b.txt");
    assert_string_equal(a.scenes[2], "--c.txt");
    free(a.scenes);
    /* Not a number: usage.  A number beyond a limit: input. */
    expect_args_refused("--size 6x4y s.txt", VF_EXIT_USAGE, NULL);
    expect_args_refused("--size abc s.txt", VF_EXIT_USAGE, "'abc' is not a whole number");
    expect_args_refused("--size 0 s.txt", VF_EXIT_INPUT, NULL);
    expect_args_refused("--size 64x5000 s.txt", VF_EXIT_INPUT, NULL);
    expect_args_refused("--jobs 65 s.txt", VF_EXIT_INPUT, NULL);
    expect_args_refused("--bogus s.txt", VF_EXIT_USAGE, "unknown option '--bogus'");
    expect_args_refused("s.txt --size", VF_EXIT_USAGE, "'--size' needs a value");
    expect_args_refused("--keep", VF_EXIT_USAGE, NULL); /* no scene */
    /* H = W / aspect, rounded, or W. */
    assert_int_equal(vf_height_for(64, 0, &h, err, sizeof err), VF_EXIT_OK);
    assert_int_equal(h, 64);
    assert_int_equal(vf_height_for(64, 1.5, &h, err, sizeof err), VF_EXIT_OK);
    assert_int_equal(h, 43);
    assert_int_equal(vf_height_for(4096, 0.5, &h, err, sizeof err), VF_EXIT_INPUT);
}

/* --method, --accel, --all-methods and --shard on the command line; wrong
 * ones are refused with what is valid. */
static void test_method_and_shard_options(void **state)
{
    vf_args a;
    char err[1024];
    int option;
    (void)state;
    assert_int_equal(parse_words("--method triangle=moller-trumbore s.txt --method precision=float --accel none "
                                 "--all-methods --shard 2/3",
                                 &a, err, sizeof err),
                     VF_EXIT_OK);
    assert_int_equal(a.methods.value[DURER_OPTION_TRIANGLE_METHOD], DURER_TRIANGLE_MOLLER_TRUMBORE);
    assert_int_equal(a.methods.value[DURER_OPTION_PRECISION], DURER_PRECISION_FLOAT);
    assert_int_equal(a.methods.value[DURER_OPTION_ACCEL], DURER_ACCEL_NONE);
    assert_int_equal(a.methods.value[DURER_OPTION_SPHERE_METHOD], CLI_METHOD_DEFAULT);
    assert_true(a.all_methods);
    assert_int_equal(a.shard_index, 2);
    assert_int_equal(a.shard_count, 3);
    free(a.scenes);
    /* Unknown keys and values: usage errors that list the valid ones. */
    assert_int_equal(parse_words("--method colour=red s.txt", &a, err, sizeof err), VF_EXIT_USAGE);
    for (option = 1; option < DURER_OPTION_COUNT; option++)
        assert_non_null(strstr(err, durer_option_name((durer_option)option)));
    free(a.scenes);
    expect_args_refused("--method triangle=fast s.txt", VF_EXIT_USAGE, "watertight, moller-trumbore");
    expect_args_refused("--accel octree s.txt", VF_EXIT_USAGE, "none, bvh, grid");
    expect_args_refused("--shard 3/3 s.txt", VF_EXIT_INPUT, NULL);
    expect_args_refused("--shard 0/0 s.txt", VF_EXIT_INPUT, NULL);
    expect_args_refused("--shard 1 s.txt", VF_EXIT_USAGE, "K/N");
    expect_args_refused("--shard x/2 s.txt", VF_EXIT_USAGE, NULL);
    expect_args_refused("--merge-reports out", VF_EXIT_USAGE, "no report folder");
}

/* The rows of --all-methods: per scene, its own row first, then one per
 * non-default value of each option that can change its pixels, and none
 * for options that cannot (which options apply is written out by hand
 * from what each scene holds).  Sharding keeps each row's order. */
static void test_all_methods_rows(void **state)
{
    static const struct {
        const char *scene;
        const char *applies[6]; /* the option keys with rows */
    } scenes[] = {
        {"scenes/sphere.txt", {"accel", "sphere", "precision", NULL}},
        {"scenes/box.txt", {"accel", "box", NULL}},
        {"scenes/mesh_instanced.txt", {"accel", "triangle", "transform", "precision", "bvh-quality", NULL}},
    };
    char paths[3][1024], err[256];
    char *argv[4];
    vf_args a;
    vf_row_plan *rows, *shard;
    int count, shard_count, i, r = 0, k;
    (void)state;
    memset(&a, 0, sizeof a);
    for (i = 0; i < 3; i++) {
        snprintf(paths[i], sizeof paths[i], "%s/%s", DURER_SOURCE_DIR, scenes[i].scene);
        argv[i] = paths[i];
    }
    a.scenes = argv;
    a.scene_count = 3;
    a.shard_count = 1;
    a.all_methods = 1;
    cli_methods_init(&a.methods);
    a.methods.value[DURER_OPTION_BOX_METHOD] = DURER_BOX_LECTURE; /* the command line's: every row has it */
    assert_int_equal(vf_plan_rows(&a, &rows, &count, err, sizeof err), 0);
    for (i = 0; i < 3; i++) {
        int option;
        assert_true(r < count);
        assert_int_equal(rows[r].scene, i);
        assert_string_equal(rows[r].suffix, "");
        r++;
        for (option = 1; option < DURER_OPTION_COUNT; option++) {
            const char *key = durer_option_name((durer_option)option);
            int applies = 0, value, in_force = option == DURER_OPTION_BOX_METHOD ? DURER_BOX_LECTURE : 0;
            for (k = 0; scenes[i].applies[k]; k++) applies |= strcmp(scenes[i].applies[k], key) == 0;
            if (!applies) continue;
            for (value = 0; durer_option_value_name((durer_option)option, value); value++) {
                char suffix[96];
                if (value == in_force) continue;
                snprintf(suffix, sizeof suffix, "+%s=%s", key, durer_option_value_name((durer_option)option, value));
                assert_true(r < count);
                assert_int_equal(rows[r].scene, i);
                assert_string_equal(rows[r].suffix, suffix);
                assert_int_equal(rows[r].methods.value[option], value);
                assert_int_equal(rows[r].methods.value[DURER_OPTION_BOX_METHOD],
                                 option == DURER_OPTION_BOX_METHOD ? value : DURER_BOX_LECTURE);
                assert_true(rows[r].order > rows[r - 1].order);
                r++;
            }
        }
    }
    assert_int_equal(r, count);
    /* Shard 1 of 2: the second scene's rows, with their unsharded order. */
    a.shard_index = 1;
    a.shard_count = 2;
    assert_int_equal(vf_plan_rows(&a, &shard, &shard_count, err, sizeof err), 0);
    for (k = 0, r = 0; r < count; r++)
        if (rows[r].scene == 1) {
            assert_true(k < shard_count);
            assert_int_equal(shard[k].order, rows[r].order);
            assert_string_equal(shard[k].suffix, rows[r].suffix);
            k++;
        }
    assert_int_equal(k, shard_count);
    free(rows);
    free(shard);
}

/* The smallest non-zero code wins: an error before a FAIL. */
static void test_exit_precedence(void **state)
{
    (void)state;
    assert_int_equal(vf_exit_combine(VF_EXIT_OK, VF_EXIT_OK), VF_EXIT_OK);
    assert_int_equal(vf_exit_combine(VF_EXIT_OK, VF_EXIT_FAIL), VF_EXIT_FAIL);
    assert_int_equal(vf_exit_combine(VF_EXIT_FAIL, VF_EXIT_OK), VF_EXIT_FAIL);
    assert_int_equal(vf_exit_combine(VF_EXIT_FAIL, VF_EXIT_INPUT), VF_EXIT_INPUT);
    assert_int_equal(vf_exit_combine(VF_EXIT_OUTPUT, VF_EXIT_INPUT), VF_EXIT_INPUT);
    assert_int_equal(vf_exit_combine(VF_EXIT_OUTPUT, VF_EXIT_FAIL), VF_EXIT_OUTPUT);
}

/* ------------------------------------------------ the built binary */


/* A fresh folder for one test, under the build folder. */
static void temp_dir(char *path, size_t size, const char *name)
{
    char cmd[2200];
    temp_path(path, size, name);
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", path, path);
    assert_int_equal(system(cmd), 0);
}

static void remove_tree(const char *path)
{
    char cmd[2200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", path);
    assert_int_equal(system(cmd), 0);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *text;
    long n;
    if (!f) {
        print_error("%s: %s\n", path, strerror(errno));
        return NULL;
    }
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    text = malloc((size_t)n + 1);
    assert_non_null(text);
    assert_int_equal(fread(text, 1, (size_t)n, f), (size_t)n);
    text[n] = 0;
    fclose(f);
    return text;
}

/* "KEY=VALUE name value" lines hold for the rows of that method only. */
static void test_thresholds_per_method(void **state)
{
    static const struct {
        const char *line, *says;
    } bad[] = {
        {"precision=half depth_rel_max 1\n", "double, float"},
        {"colour=red depth_rel_max 1\n", "the keys are accel"},
        {"precision=float bogus 1\n", "unknown threshold 'bogus'"},
        {"precision=float\n", "expected a threshold's name"},
        {"precision=float depth_rel_max x\n", "expected a number"},
    };
    char path[1024], err[512];
    char *base = slurp(DURER_SOURCE_DIR "/verify/thresholds.conf");
    vf_thresholds t, row;
    cli_methods m;
    FILE *f;
    size_t k;
    (void)state;
    assert_non_null(base);
    temp_path(path, sizeof path, "methods.conf");
    f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "%s\nprecision=float depth_rel_max 0.25\nsphere=stable normal_deg_max 0.5\n", base);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(vf_thresholds_load(path, &t, err, sizeof err), 0);
    cli_methods_init(&m);
    vf_thresholds_for(&t, &m, &row); /* sphere=stable is the default: in force */
    assert_true(row.depth_rel_max == t.depth_rel_max);
    assert_true(row.normal_deg_max == 0.5);
    m.value[DURER_OPTION_PRECISION] = DURER_PRECISION_FLOAT;
    m.value[DURER_OPTION_SPHERE_METHOD] = DURER_SPHERE_TEXTBOOK;
    vf_thresholds_for(&t, &m, &row);
    assert_true(row.depth_rel_max == 0.25);
    assert_true(row.normal_deg_max == t.normal_deg_max);
    assert_true(row.image_psnr_min == t.image_psnr_min);
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        f = fopen(path, "w");
        assert_non_null(f);
        fprintf(f, "%s%s", base, bad[k].line);
        assert_int_equal(fclose(f), 0);
        assert_int_equal(vf_thresholds_load(path, &t, err, sizeof err), -1);
        if (!strstr(err, bad[k].says)) print_error("'%s': %s\n", bad[k].line, err);
        assert_non_null(strstr(err, bad[k].says));
    }
    free(base);
    unlink(path);
}

/* Run durer-verify with `args` in folder dir and check its exit status;
 * what it said (stdout and stderr) is in *said (free it), and is shown
 * only when the status is not the one expected: its summary lines would
 * count in tools/run-tests' totals. */
static void run_verify(const char *dir, const char *args, int expected, char **said)
{
    char cmd[4096], out[2100];
    int rc;
    snprintf(out, sizeof out, "%s/said.txt", dir);
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s/bin/durer-verify' %s >said.txt 2>&1", dir, DURER_BUILD_DIR, args);
    rc = system(cmd);
    assert_true(WIFEXITED(rc));
    *said = slurp(out);
    assert_non_null(*said);
    if (WEXITSTATUS(rc) != expected) print_error("durer-verify %s: exit %d, said:\n%s", args, WEXITSTATUS(rc), *said);
    assert_int_equal(WEXITSTATUS(rc), expected);
}

/* One red-ish or blue-ish sphere filling the middle of the view. */
static void write_sphere(const char *path, const char *diffuse)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f,
            "PerspectiveCamera { center 0 0 5 direction 0 0 -1 up 0 1 0 angle 30 }\n"
            "Lights { numLights 1 DirectionalLight { direction 0 0 -1 color 0.9 0.9 0.9 } }\n"
            "Background { color 0 0 0 ambientLight 0.1 0.1 0.1 }\n"
            "Materials { numMaterials 1 PhongMaterial { diffuseColor %s } }\n"
            "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n",
            diffuse);
    assert_int_equal(fclose(f), 0);
}

/* Thresholds no scene can meet: every run that completes FAILs. */
static void write_impossible_thresholds(const char *path)
{
    char *base = slurp(DURER_SOURCE_DIR "/verify/thresholds.conf");
    FILE *f = fopen(path, "w");
    assert_non_null(base);
    assert_non_null(f);
    fprintf(f, "%s\ndepth_rel_max -1\n", base); /* the last value counts */
    assert_int_equal(fclose(f), 0);
    free(base);
}

/* Run durer-verify ARGS in dir, expect exit `code` and every text in says
 * (NULL-terminated) in what it printed. */
static void expect_verify(const char *dir, const char *args, int code, const char *const *says)
{
    char *said;
    run_verify(dir, args, code, &said);
    for (; *says; says++) {
        if (!strstr(said, *says)) print_error("durer-verify %s: no '%s' in:\n%s\n", args, *says, said);
        assert_non_null(strstr(said, *says));
    }
    free(said);
}

static void test_exit_codes(void **state)
{
    char dir[1024];
    (void)state;
    temp_dir(dir, sizeof dir, "exit");
    {
        char p[1100];
        FILE *f;
        snprintf(p, sizeof p, "%s/s.txt", dir);
        write_sphere(p, "0.8 0.2 0.2");
        snprintf(p, sizeof p, "%s/impossible.conf", dir);
        write_impossible_thresholds(p);
        snprintf(p, sizeof p, "%s/file", dir);
        f = fopen(p, "w");
        assert_non_null(f);
        fclose(f);
    }
    expect_verify(dir, "--size 16 s.txt", 0, (const char *const[]){"1 passed, 0 failed", NULL});
    expect_verify(dir, "--size=16 s.txt --bogus", 1, (const char *const[]){"unknown option '--bogus'", NULL});
    expect_verify(dir, "--size sixteen s.txt", 1, (const char *const[]){NULL});
    expect_verify(dir, "--size 16 missing.txt", 2, (const char *const[]){"missing.txt", "0 passed, 1 failed", NULL});
    expect_verify(dir, "--size 16 --thresholds s.txt s.txt", 2, (const char *const[]){NULL});
    expect_verify(dir, "--size 9999 s.txt", 2, (const char *const[]){NULL});
    /* The report folder cannot be made under a file: output, with why. */
    expect_verify(dir, "--size 16 --report file/r s.txt", 3, (const char *const[]){"Not a directory", NULL});
    expect_verify(dir, "--size 16 --work file/w s.txt", 3, (const char *const[]){"Not a directory", NULL});
    expect_verify(dir, "--size 16 --povray ./no-povray s.txt", 3,
                  (const char *const[]){"No such file or directory", NULL});
    /* POV-Ray that times out starting its worker thread (as on a loaded
     * machine) is run again: once timing out passes, always fails, saying why. */
    {
        char p[1100], args[2400];
        FILE *f;
        int always;
        for (always = 0; always < 2; always++) {
            snprintf(p, sizeof p, "%s/slow-povray%d", dir, always);
            f = fopen(p, "w");
            assert_non_null(f);
            fprintf(f, "#!/bin/sh\nif %s[ ! -e '%s/started%d' ]; then touch '%s/started%d'\n"
                       "echo 'Timed out waiting for worker thread startup' >&2; exit 1; fi\nexec povray \"$@\"\n",
                    always ? "true || " : "", dir, always, dir, always);
            fclose(f);
            assert_int_equal(chmod(p, 0755), 0);
            snprintf(args, sizeof args, "--size 16 --povray %s s.txt", p);
            if (always)
                expect_verify(dir, args, 3, (const char *const[]){"Timed out waiting for worker thread startup", NULL});
            else
                expect_verify(dir, args, 0, (const char *const[]){"1 passed, 0 failed", NULL});
        }
    }
    /* Every scene ran, and one FAILed: 4, still as a suite's summary. */
    expect_verify(dir, "--size 16 --thresholds impossible.conf s.txt", 4,
                  (const char *const[]){"status=FAIL", "0 passed, 1 failed", NULL});
    /* A scene that cannot be loaded beside one that FAILs: input wins. */
    expect_verify(dir, "--size 16 --thresholds impossible.conf s.txt missing.txt", 2, (const char *const[]){NULL});
    remove_tree(dir);
}

/* rows.tsv without its last field (the link to the row's page). */
static char *rows_without_links(const char *path)
{
    char *text = slurp(path), *in, *out;
    assert_non_null(text);
    for (in = out = text; *in;) {
        char *nl = strchr(in, '\n'), *tab;
        if (!nl) nl = in + strlen(in);
        for (tab = nl; tab > in && tab[-1] != '\t'; tab--) continue;
        memmove(out, in, (size_t)(tab - in));
        out += tab - in;
        *out++ = '\n';
        in = *nl ? nl + 1 : nl;
    }
    *out = 0;
    return text;
}

/* The method given reaches durer's scene (float depths miss a double
 * limit), and the row's own limit from thresholds.conf then holds. */
static void test_method_reaches_the_run(void **state)
{
    char dir[1024], p[1100];
    FILE *f;
    (void)state;
    temp_dir(dir, sizeof dir, "method");
    snprintf(p, sizeof p, "%s/s.txt", dir);
    write_sphere(p, "0.8 0.2 0.2");
    snprintf(p, sizeof p, "%s/tight.conf", dir);
    f = fopen(p, "w");
    assert_non_null(f);
    fprintf(f, "id_agreement_min 99.9\ndepth_rel_max 1e-10\ndepth_rel_max_single 1e-10\ndepth_scale_floor 0.01\n"
               "normal_deg_max 0.01\nimage_psnr_min 40\nimage_pixel_tol 1e-4\nprobe_px 1e-4\n");
    assert_int_equal(fclose(f), 0);
    expect_verify(dir, "--size 16 --thresholds tight.conf s.txt", 0, (const char *const[]){"1 passed", NULL});
    expect_verify(dir, "--size 16 --thresholds tight.conf --method precision=float --verbose s.txt", 4,
                  (const char *const[]){"depth error above the limit", NULL});
    f = fopen(p, "a");
    assert_non_null(f);
    fprintf(f, "precision=float depth_rel_max 1e-5\nprecision=float normal_deg_max 0.05\n");
    assert_int_equal(fclose(f), 0);
    expect_verify(dir, "--size 16 --thresholds tight.conf --method precision=float s.txt", 0,
                  (const char *const[]){"1 passed", NULL});
    /* --all-methods: the float row has its own limit, the others the base's */
    expect_verify(dir, "--size 16 --thresholds tight.conf --all-methods s.txt", 0,
                  (const char *const[]){"s.txt+precision=float ", "s.txt+sphere=textbook ", "s.txt+accel=grid ", NULL});
    remove_tree(dir);
}

/* Two shards of an --all-methods run, merged, give the unsharded run's
 * totals, FAIL list and rows; overlapping or missing shards are refused. */
static void test_shards_merge_to_the_whole(void **state)
{
    char dir[1024], p[1100], *full, *merged, *said, *at;
    FILE *f;
    (void)state;
    temp_dir(dir, sizeof dir, "shards");
    snprintf(p, sizeof p, "%s/a.txt", dir);
    write_sphere(p, "0.8 0.2 0.2");
    snprintf(p, sizeof p, "%s/b.txt", dir);
    write_sphere(p, "0.2 0.2 0.8");
    snprintf(p, sizeof p, "%s/c.txt", dir);
    write_sphere(p, "0.2 0.8 0.2");
    /* Rows under the textbook sphere method FAIL: a FAIL list to compare. */
    snprintf(p, sizeof p, "%s/t.conf", dir);
    full = slurp(DURER_SOURCE_DIR "/verify/thresholds.conf");
    f = fopen(p, "w");
    assert_non_null(f);
    fprintf(f, "%s\nsphere=textbook depth_rel_max -1\n", full);
    assert_int_equal(fclose(f), 0);
    free(full);
    run_verify(dir, "--size 16 --all-methods --thresholds t.conf a.txt b.txt c.txt --report whole", 4, &said);
    at = strstr(said, " passed, ");
    assert_non_null(at);
    while (at > said && at[-1] != '\n') at--;
    expect_verify(dir, "--size 16 --all-methods --thresholds t.conf a.txt b.txt c.txt --shard 0/2 --report s0", 4,
                  (const char *const[]){"a.txt+sphere=textbook", NULL});
    expect_verify(dir, "--size 16 --all-methods --thresholds t.conf a.txt b.txt c.txt --shard 1/2 --report s1", 4,
                  (const char *const[]){"b.txt+sphere=textbook", NULL});
    expect_verify(dir, "--merge-reports merged s1 s0", 4, (const char *const[]){at, "merged/index.html", NULL});
    free(said);
    snprintf(p, sizeof p, "%s/whole/rows.tsv", dir);
    full = rows_without_links(p);
    snprintf(p, sizeof p, "%s/merged/rows.tsv", dir);
    merged = rows_without_links(p);
    assert_string_equal(merged, full);
    assert_non_null(strstr(full, "\tc.txt+sphere=textbook\tFAIL\tdepth error above the limit"));
    free(full);
    free(merged);
    /* The merged page lists the FAILs and links each row into its shard. */
    snprintf(p, sizeof p, "%s/merged/index.html", dir);
    merged = slurp(p);
    assert_non_null(merged);
    assert_non_null(strstr(merged, "3 FAIL"));
    assert_non_null(strstr(merged, "<a href=\"../s1/index.html#row-"));
    assert_non_null(strstr(merged, "b.txt+sphere=textbook</a>: depth error above the limit"));
    free(merged);
    expect_verify(dir, "--merge-reports m2 s0 s0", 2, (const char *const[]){"must not overlap", NULL});
    expect_verify(dir, "--merge-reports m3 s0 nowhere", 2, (const char *const[]){"nowhere/rows.tsv", NULL});
    remove_tree(dir);
}

/* POV-Ray is given the file as verify read it, not durer's reading: a
 * reading with another radius makes the depths differ. */
static void test_povray_draws_the_files_own_reading(void **state)
{
    char a[1024], b[1024], why[256];
    durer_scene *s = durer_scene_create();
    vf_structure same, other;
    vf_run_options opt = run_options();
    vf_outcome out;
    vf_view durer_view, pov_view;
    (void)state;
    temp_path(a, sizeof a, "radius_1.txt");
    temp_path(b, sizeof b, "radius_1001.txt");
    write_sphere(a, "0.8 0.2 0.2");
    write_sphere(b, "0.8 0.2 0.2");
    {
        char *text = slurp(b), *at = strstr(text, "radius 1 ");
        FILE *f = fopen(b, "w");
        assert_non_null(at);
        assert_non_null(f);
        fprintf(f, "%.*sradius 1.001 %s", (int)(at - text), text, at + 9);
        assert_int_equal(fclose(f), 0);
        free(text);
    }
    assert_int_equal(durer_scene_load(s, a), DURER_OK);
    assert_int_equal(durer_scene_commit(s), DURER_OK);
    assert_int_equal(vf_structure_of_file(a, &same, why, sizeof why), 0);
    assert_int_equal(vf_structure_of_file(b, &other, why, sizeof why), 0);
    memset(&durer_view, 0, sizeof durer_view);
    durer_view.scene = s;
    durer_view.width = durer_view.height = 24;
    assert_int_equal(durer_scene_get_camera(s, &durer_view.camera), DURER_OK);
    pov_view = durer_view;
    pov_view.file = &same;
    run_pair(&durer_view, &pov_view, &out);
    assert_true(out.result.status_ok);
    vf_outcome_free(&out, &opt);
    pov_view.file = &other;
    run_pair(&durer_view, &pov_view, &out);
    assert_false(out.result.status_ok);
    assert_true(out.result.depth_rel_max > 1e-5);
    vf_outcome_free(&out, &opt);
    vf_structure_free(&same);
    vf_structure_free(&other);
    durer_scene_free(s);
    unlink(a);
    unlink(b);
}

/* --work makes its folder with parents; --keep keeps the run and says where. */
static void test_keep_and_work(void **state)
{
    char dir[1024], p[2600], *said, *at, kept[1200];
    struct stat st;
    (void)state;
    temp_dir(dir, sizeof dir, "keep");
    snprintf(p, sizeof p, "%s/s.txt", dir);
    write_sphere(p, "0.8 0.2 0.2");
    run_verify(dir, "--size 16 --keep --work w/x/y s.txt", 0, &said);
    at = strstr(said, "s.txt: kept ");
    assert_non_null(at);
    assert_int_equal(sscanf(at, "s.txt: kept %1199s", kept), 1);
    assert_non_null(strstr(kept, "w/x/y/durer-verify-"));
    snprintf(p, sizeof p, "%s/%s/scene.pov", dir, kept);
    assert_int_equal(stat(p, &st), 0);
    free(said);
    remove_tree(dir);
}

/* The src of the first image after `label` in the report. */
static void image_after(const char *html, const char *label, char *src, size_t size)
{
    const char *at = strstr(html, label), *end;
    assert_non_null(at);
    at = strstr(at, "src=\"");
    assert_non_null(at);
    at += 5;
    end = strchr(at, '"');
    assert_non_null(end);
    assert_true((size_t)(end - at) < size);
    memcpy(src, at, (size_t)(end - at));
    src[end - at] = 0;
}

/* The middle pixel of a report image. */
static void middle_pixel(const char *dir, const char *src, unsigned char out[3])
{
    char path[2200];
    unsigned char *rgb;
    int w, h;
    snprintf(path, sizeof path, "%s/r/%s", dir, src);
    rgb = read_png(path, &w, &h);
    assert_non_null(rgb);
    memcpy(out, rgb + 3 * ((size_t)(h / 2) * (size_t)w + (size_t)(w / 2)), 3);
    free(rgb);
}

/* Two scenes called sphere.txt in different folders keep their own images
 * and rows that tell them apart. */
static void test_report_same_names(void **state)
{
    char dir[1024], p[1200], a_src[256], b_src[256], *html;
    unsigned char a[3], b[3];
    (void)state;
    temp_dir(dir, sizeof dir, "same");
    snprintf(p, sizeof p, "%s/a", dir);
    assert_int_equal(mkdir(p, 0755), 0);
    snprintf(p, sizeof p, "%s/b", dir);
    assert_int_equal(mkdir(p, 0755), 0);
    snprintf(p, sizeof p, "%s/a/sphere.txt", dir);
    write_sphere(p, "0.9 0.1 0.1");
    snprintf(p, sizeof p, "%s/b/sphere.txt", dir);
    write_sphere(p, "0.1 0.1 0.9");
    expect_verify(dir, "--size 16 a/sphere.txt b/sphere.txt --report r", 0,
                  (const char *const[]){"a/sphere.txt id=", "b/sphere.txt id=", NULL});
    snprintf(p, sizeof p, "%s/r/index.html", dir);
    html = slurp(p);
    assert_non_null(html);
    image_after(html, "<b>a/sphere.txt</b>", a_src, sizeof a_src);
    image_after(html, "<b>b/sphere.txt</b>", b_src, sizeof b_src);
    assert_string_not_equal(a_src, b_src);
    middle_pixel(dir, a_src, a);
    middle_pixel(dir, b_src, b);
    print_message("a %s: %d %d %d; b %s: %d %d %d\n", a_src, a[0], a[1], a[2], b_src, b[0], b[1], b[2]);
    assert_true(a[0] > 4 * a[2]); /* red */
    assert_true(b[2] > 4 * b[0]); /* blue */
    free(html);
    remove_tree(dir);
}

/* Totals and every FAIL at the top, linked to its row; the linked report;
 * a colour scale under every heat-map. */
static void test_report_top(void **state)
{
    char dir[1024], p[1200], *html, *list, *table, *link, *anchor;
    int scales = 0;
    (void)state;
    temp_dir(dir, sizeof dir, "top");
    snprintf(p, sizeof p, "%s/s.txt", dir);
    write_sphere(p, "0.8 0.2 0.2");
    expect_verify(dir, "--size 16 s.txt missing.txt --report r --link-report shadows/index.html", 2,
                  (const char *const[]){NULL});
    snprintf(p, sizeof p, "%s/r/index.html", dir);
    html = slurp(p);
    assert_non_null(html);
    assert_non_null(strstr(html, "2 scenes: <span class=\"ok\">1 ok</span>, <span class=\"FAIL\">1 FAIL</span>"));
    assert_non_null(strstr(html, "<a href=\"shadows/index.html\">"));
    list = strstr(html, "<a href=\"#row-2\">missing.txt</a>");
    table = strstr(html, "<table");
    anchor = strstr(html, "<tr id=\"row-2\">");
    assert_non_null(list);
    assert_non_null(table);
    assert_non_null(anchor);
    assert_true(list < table);
    for (link = html; (link = strstr(link, "class=\"scale\"")) != NULL; link++) scales++;
    assert_int_equal(scales, 3); /* image, depth, normal of the one scene that ran */
    assert_non_null(strstr(html, "degrees; limit 0.01"));
    free(html);
    /* Every scene FAILs its thresholds: listed with the reason. */
    snprintf(p, sizeof p, "%s/impossible.conf", dir);
    write_impossible_thresholds(p);
    expect_verify(dir, "--size 16 s.txt --thresholds impossible.conf --report r", 4, (const char *const[]){NULL});
    snprintf(p, sizeof p, "%s/r/index.html", dir);
    html = slurp(p);
    assert_non_null(html);
    assert_non_null(strstr(html, "0 ok</span>, <span class=\"FAIL\">1 FAIL</span>"));
    list = strstr(html, "<a href=\"#row-1\">s.txt</a>: depth error above the limit");
    assert_non_null(list);
    assert_true(list < strstr(html, "<table"));
    free(html);
    remove_tree(dir);
}

/* Lighting that does not map is not thresholded: its image map is grey and
 * says why, never red beside a green "ok". */
static void test_report_untested_figure_is_grey(void **state)
{
    char dir[1024], p[1400], src[256], *said, *html, *cell;
    unsigned char *rgb;
    size_t k;
    int w, h, coloured = 0;
    (void)state;
    temp_dir(dir, sizeof dir, "grey");
    run_verify(dir, "--size 24 " DURER_SOURCE_DIR "/scenes/lights_point.txt --report r", 0, &said);
    free(said);
    snprintf(p, sizeof p, "%s/r/index.html", dir);
    html = slurp(p);
    assert_non_null(html);
    cell = strstr(html, "<td class=\"nt\">");
    assert_non_null(cell);
    assert_non_null(strstr(cell, "not thresholded: the lighting does not map to POV-Ray exactly (light 1"));
    image_after(cell, "<td", src, sizeof src);
    assert_non_null(strstr(src, ".image.png"));
    snprintf(p, sizeof p, "%s/r/%s", dir, src);
    rgb = read_png(p, &w, &h);
    assert_non_null(rgb);
    for (k = 0; k < (size_t)w * (size_t)h; k++)
        coloured += rgb[3 * k] != rgb[3 * k + 1] || rgb[3 * k] != rgb[3 * k + 2];
    assert_int_equal(coloured, 0);
    free(rgb);
    free(html);
    remove_tree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fine_passes_decode),
        cmocka_unit_test(test_slope_inverse),
        cmocka_unit_test(test_ppm_read),
        cmocka_unit_test(test_png_reads_back),
        cmocka_unit_test(test_thresholds_file),
        cmocka_unit_test(test_lighting_that_does_not_map),
        cmocka_unit_test(test_silhouette_is_computed),
        cmocka_unit_test(test_shared_edge_ties_agree),
        cmocka_unit_test(test_same_scene_passes),
        cmocka_unit_test(test_orthographic_from_inside_passes),
        cmocka_unit_test(test_radius_off_by_1e3_fails),
        cmocka_unit_test(test_transform_wrong_way_round_fails),
        cmocka_unit_test(test_flipped_winding_fails),
        cmocka_unit_test(test_every_scene_translates_the_same_both_ways),
        cmocka_unit_test(test_translations_that_differ_are_told),
        cmocka_unit_test(test_lights_that_differ_are_told),
        cmocka_unit_test(test_povray_draws_the_files_own_reading),
        cmocka_unit_test(test_size_is_as_durer_render),
        cmocka_unit_test(test_exit_precedence),
        cmocka_unit_test(test_exit_codes),
        cmocka_unit_test(test_method_and_shard_options),
        cmocka_unit_test(test_all_methods_rows),
        cmocka_unit_test(test_thresholds_per_method),
        cmocka_unit_test(test_method_reaches_the_run),
        cmocka_unit_test(test_shards_merge_to_the_whole),
        cmocka_unit_test(test_keep_and_work),
        cmocka_unit_test(test_report_same_names),
        cmocka_unit_test(test_report_top),
        cmocka_unit_test(test_report_untested_figure_is_grey),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
