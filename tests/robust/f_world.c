/* f_world.c -- F16, the lecture's two options for a transformed primitive
 * on the same rays: Option 2 (the ray into object space, unnormalized and
 * normalized) and Option 1 (the primitive into world space, "world").  A
 * unit sphere, a triangle, a closed 80-triangle mesh, a box and a CSG
 * difference of two boxes (the cube less a bar) are placed
 * by M = R1 S R2 + shift, S = diag(1, k^-1/2, k^-1) with k from 1 to 2^38
 * (cond(M) = k: the rotations are orthogonal), near the origin or 2^20 from
 * it.  Rays aim at the image of object-space points, inside the primitive
 * (its core, or anywhere on the mesh's triangles, edges included) or near
 * it; CGAL gives the exact hit or miss, t and normal.  Rows: misclassified
 * rays, t error in ulps, normal error and ns per ray, per method, in
 * f16_world.csv.  The assertions: Option 1 misclassifies no ray at
 * cond(M) <= 2^10 near the origin (what both options manage), and the
 * sphere's t error still grows tenfold from cond 1 to 2^38 under both (the
 * family sees the conditioning). */
#include "lab.h"

#include <math.h>
#include <string.h>

#define GEOMS 4
#define FAR 0x1p20

enum { W_SPHERE, W_TRIANGLE, W_MESH, W_BOX, W_CSG, W_SHAPES };
static const char *const shape_names[W_SHAPES] = {"sphere", "triangle", "mesh", "box", "csg"};

/* The CSG: the box [-1, 1]^3 less a bar through its +x side. */
static const durer_vec3 csg_boxes[4] = {{-1, -1, -1}, {1, 1, 1}, {0, -0.5, -0.5}, {2, 0.5, 0.5}};

/* The mesh: a UV sphere of radius 1, 8 segments and 6 rings, closed. */
#define SEGS 8
#define RINGS 6
#define MESH_V (2 + SEGS * (RINGS - 1))
#define MESH_T (2 * SEGS * (RINGS - 1))
static durer_vec3 mesh_v[MESH_V];
static uint32_t mesh_i[3 * MESH_T];

static void make_mesh(void)
{
    int r, s, t = 0;
    mesh_v[0] = dr_v3(0, 0, 1);
    mesh_v[1] = dr_v3(0, 0, -1);
    for (r = 1; r < RINGS; r++)
        for (s = 0; s < SEGS; s++) {
            double th = LAB_PI * r / RINGS, ph = 2 * LAB_PI * s / SEGS;
            mesh_v[2 + (r - 1) * SEGS + s] = dr_v3(sin(th) * cos(ph), sin(th) * sin(ph), cos(th));
        }
#define RV(r, s) ((uint32_t)(2 + ((r)-1) * SEGS + ((s) % SEGS)))
#define TRI(a, b, c) (mesh_i[3 * t] = (a), mesh_i[3 * t + 1] = (b), mesh_i[3 * t + 2] = (c), t++)
    for (s = 0; s < SEGS; s++) {
        TRI(0, RV(1, s), RV(1, s + 1));
        TRI(1, RV(RINGS - 1, s + 1), RV(RINGS - 1, s));
        for (r = 1; r < RINGS - 1; r++) {
            TRI(RV(r, s), RV(r + 1, s), RV(r + 1, s + 1));
            TRI(RV(r, s), RV(r + 1, s + 1), RV(r, s + 1));
        }
    }
#undef TRI
#undef RV
}

static const durer_vec3 tri[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

typedef struct placed {
    double m[16];
    int shape;
} placed;

static void build_placed(durer_scene *s, const void *ctx)
{
    const placed *p = (const placed *)ctx;
    uint32_t child;
    durer_status st = DURER_OK;
    lab_must(s, durer_scene_add_group(s, &child), "add group");
    switch (p->shape) {
    case W_SPHERE: st = durer_scene_add_sphere(s, child, dr_v3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL); break;
    case W_TRIANGLE:
        st = durer_scene_add_triangle(s, child, tri[0], tri[1], tri[2], DURER_DEFAULT_MATERIAL, NULL);
        break;
    case W_MESH:
        st = durer_scene_add_mesh(s, child, mesh_v, MESH_V, mesh_i, MESH_T, DURER_DEFAULT_MATERIAL, NULL);
        break;
    case W_CSG: {
        uint32_t kids;
        lab_must(s, durer_scene_add_group(s, &kids), "add group");
        lab_must(s, durer_scene_add_box(s, kids, csg_boxes[0], csg_boxes[1], DURER_DEFAULT_MATERIAL, NULL), "add box");
        lab_must(s, durer_scene_add_box(s, kids, csg_boxes[2], csg_boxes[3], DURER_DEFAULT_MATERIAL, NULL), "add box");
        st = durer_scene_add_csg(s, child, DURER_CSG_DIFFERENCE, kids, NULL);
        break;
    }
    default: st = durer_scene_add_box(s, child, dr_v3(-1, -1, -1), dr_v3(1, 1, 1), DURER_DEFAULT_MATERIAL, NULL);
    }
    lab_must(s, st, "add shape");
    lab_must(s, durer_scene_add_instance(s, DURER_ROOT_GROUP, child, p->m, NULL), "add instance");
}

/* M = R1 S R2 + shift; resampled until durer takes it as an instance
 * (its own condition bound is in the infinity norm). */
static void make_matrix(lab_rng *rng, double k, double shift, double m[16])
{
    for (;;) {
        double r1[9], r2[9], rs[9], l[9];
        const double scale[9] = {1, 0, 0, 0, 1 / sqrt(k), 0, 0, 0, 1 / k};
        durer_scene *probe = durer_scene_create();
        uint32_t g;
        int ok;
        lab_rotation(rng, r1);
        lab_rotation(rng, r2);
        lab_mul3(r1, scale, rs);
        lab_mul3(rs, r2, l);
        lab_affine(l, dr_scale(lab_unit_vector(rng), shift), m);
        lab_must(probe, durer_scene_add_group(probe, &g), "add group");
        ok = durer_scene_add_instance(probe, DURER_ROOT_GROUP, g, m, NULL) == DURER_OK;
        durer_scene_free(probe);
        if (ok) return;
    }
}

/* An object-space aim point: mostly inside (the core of the sphere, box or
 * triangle; anywhere on a mesh triangle), one ray in four near it. */
static durer_vec3 aim_point(lab_rng *rng, int shape)
{
    if (lab_uniform(rng, 0, 1) < 0.25) return lab_box_point(rng, dr_v3(-1.3, -1.3, -1.3), dr_v3(1.3, 1.3, 1.3));
    switch (shape) {
    case W_SPHERE: return dr_scale(lab_unit_vector(rng), 0.9 * cbrt(lab_uniform(rng, 0, 1)));
    case W_TRIANGLE: {
        double a = lab_uniform(rng, 0.05, 0.9), b = lab_uniform(rng, 0.05, 0.95 - a);
        return dr_add(tri[0], dr_add(dr_scale(dr_sub(tri[1], tri[0]), a), dr_scale(dr_sub(tri[2], tri[0]), b)));
    }
    case W_MESH: {
        const uint32_t *t = mesh_i + 3 * (int)lab_uniform(rng, 0, MESH_T - 1e-9);
        double a = lab_uniform(rng, 0, 1), b = lab_uniform(rng, 0, 1);
        if (a + b > 1) a = 1 - a, b = 1 - b;
        return dr_add(mesh_v[t[0]], dr_add(dr_scale(dr_sub(mesh_v[t[1]], mesh_v[t[0]]), a),
                                           dr_scale(dr_sub(mesh_v[t[2]], mesh_v[t[0]]), b)));
    }
    default: return lab_box_point(rng, dr_v3(-0.9, -0.9, -0.9), dr_v3(0.9, 0.9, 0.9));
    }
}

static or_answer exact(const durer_ray *ray, const placed *p)
{
    switch (p->shape) {
    case W_SPHERE: return or_sphere_affine(ray, p->m, dr_v3(0, 0, 0), 1);
    case W_TRIANGLE: return or_triangle_affine(ray, p->m, tri);
    case W_MESH: {
        or_answer each[MESH_T];
        int k;
        for (k = 0; k < MESH_T; k++) {
            const durer_vec3 v[3] = {mesh_v[mesh_i[3 * k]], mesh_v[mesh_i[3 * k + 1]], mesh_v[mesh_i[3 * k + 2]]};
            each[k] = or_triangle_affine(ray, p->m, v);
        }
        return lab_union(each, MESH_T);
    }
    case W_CSG: {
        or_shape c;
        memset(&c, 0, sizeof c);
        c.kind = OR_CSG_BOXES;
        c.placed = 1;
        memcpy(c.m, p->m, sizeof c.m);
        memcpy(c.v, csg_boxes, sizeof csg_boxes);
        c.op = DURER_CSG_DIFFERENCE;
        return or_shape_cast(ray, &c);
    }
    default: return or_box_affine(ray, p->m, dr_v3(-1, -1, -1), dr_v3(1, 1, 1));
    }
}

static void run_point(lab *L, lab_rng *rng, int shape, int e, int far, size_t rays, lab_tally t[LAB_MAX_METHODS])
{
    placed geoms[GEOMS];
    lab_cases cases[GEOMS] = {{0}};
    int ngeoms = L->quick ? 2 : GEOMS, i;
    char variant[32];
    for (i = 0; i < ngeoms; i++) {
        placed *p = &geoms[i];
        size_t r;
        p->shape = shape;
        make_matrix(rng, ldexp(1, e), far ? FAR : 1, p->m);
        for (r = 0; r < rays; r++) {
            durer_vec3 target = lab_map_point(p->m, aim_point(rng, shape));
            durer_vec3 eye = dr_add(target, dr_scale(lab_unit_vector(rng), 4));
            durer_ray ray = lab_ray(eye, dr_sub(target, eye));
            or_answer want = exact(&ray, p);
            lab_cases_add(&cases[i], &ray, &want);
        }
    }
    snprintf(variant, sizeof variant, "%s%s", shape_names[shape], far ? "-far" : "");
    lab_sweep_point(L, LAB_TRANSFORM, build_placed, geoms, sizeof *geoms, cases, ngeoms, "f16_world", variant,
                    "cond(M)", ldexp(1, e), t);
    for (i = 0; i < ngeoms; i++) lab_cases_free(&cases[i]);
}

/* The method index of Option 1 in the transform list. */
static int world_index(void)
{
    const lab_method *list;
    size_t n = lab_methods(LAB_TRANSFORM, &list), k;
    for (k = 0; k < n; k++)
        if (list[k].value == DURER_TRANSFORM_WORLD_SPACE) return (int)k;
    lab_fatal("F16: no world-space transform method in the lab's list");
    return 0;
}

void lab_f16_world_space(lab *L)
{
    static const int quick_e[] = {0, 10, 20, 38}, full_e[] = {0, 5, 10, 15, 20, 25, 30, 35, 38};
    const int *es = L->quick ? quick_e : full_e;
    int ne = L->quick ? 4 : 9, shape, far, i, w = world_index();
    const size_t rays = LAB_RAYS(L, 150, 800);
    lab_rng rng = lab_seed(0xF13);
    long wrong_low = 0;
    double p99_low[2] = {0, 0}, p99_high[2] = {0, 0};
    make_mesh();
    for (shape = 0; shape < W_SHAPES; shape++)
        for (far = 0; far < 2; far++)
            for (i = 0; i < ne; i++) {
                lab_tally t[LAB_MAX_METHODS];
                run_point(L, &rng, shape, es[i], far, shape == W_MESH ? rays / 2 : rays, t);
                if (!far && es[i] <= 10) wrong_low += t[w].wrong;
                if (shape == W_SPHERE && !far && es[i] == 0)
                    p99_low[0] = lab_stat_pct(&t[0].ulps, 99), p99_low[1] = lab_stat_pct(&t[w].ulps, 99);
                if (shape == W_SPHERE && !far && i == ne - 1)
                    p99_high[0] = lab_stat_pct(&t[0].ulps, 99), p99_high[1] = lab_stat_pct(&t[w].ulps, 99);
                lab_tallies_free(t);
            }
    lab_check(L, wrong_low == 0,
              "F16 Option 1 (world) misclassifies no ray at cond(M) <= 2^10 near the origin (%ld did)", wrong_low);
    lab_check(
        L, p99_high[0] >= 10 * p99_low[0] && p99_high[1] >= 10 * p99_low[1] && p99_high[1] > 0,
        "F16 baseline still caught: the sphere's t error grows with cond(M) under both options (p99 %g -> %g ulps "
        "object space, %g -> %g world space, cond 1 -> 2^38)",
        p99_low[0], p99_high[0], p99_low[1], p99_high[1]);
}
