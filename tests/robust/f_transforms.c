/* f_transforms.c -- F9, transformed primitives: a unit sphere and a triangle
 * instanced with M = rotation * scale * shear (plus a translation), the
 * scale diag(1, k^-1/2, k^-1) sweeping cond(M) from ~1 to ~1e6.  Rays aim at
 * the image of interior points (the core), so every ray hits; the rows are
 * t error and normal angle error against cond(M) (the 2-norm condition
 * number, by power iteration), for the lecture's two ways of carrying t
 * through M.  Data only; the assertion is that the family still sees the
 * error grow with cond(M). */
#include "lab.h"

#include <math.h>
#include <string.h>

#define GEOMS 6

typedef struct placed {
    double m[16];
    int sphere; /* 1: unit sphere at the origin; 0: the triangle */
    durer_vec3 tri[3];
} placed;

static void build_placed(durer_scene *s, const void *ctx)
{
    const placed *p = (const placed *)ctx;
    uint32_t child;
    lab_must(s, durer_scene_add_group(s, &child), "add group");
    if (p->sphere)
        lab_must(s, durer_scene_add_sphere(s, child, dr_v3(0, 0, 0), 1, DURER_DEFAULT_MATERIAL, NULL), "add sphere");
    else
        lab_must(s, durer_scene_add_triangle(s, child, p->tri[0], p->tri[1], p->tri[2], DURER_DEFAULT_MATERIAL, NULL),
                 "add triangle");
    lab_must(s, durer_scene_add_instance(s, DURER_ROOT_GROUP, child, p->m, NULL), "add instance");
}

static durer_vec3 apply3(const double l[9], durer_vec3 v) { return lab_rotate(l, v); }

static void transpose3(const double a[9], double out[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) out[3 * j + i] = a[3 * i + j];
}

/* The largest singular value, by power iteration on A^T A. */
static double norm2(const double a[9])
{
    double at[9], ata[9];
    durer_vec3 v = dr_v3(0.6, 0.7, 0.4);
    int k;
    transpose3(a, at);
    lab_mul3(at, a, ata);
    for (k = 0; k < 200; k++) v = dr_normalize(apply3(ata, v));
    return sqrt(dr_length(apply3(ata, v)));
}

/* The inverse of a 3x3 matrix by cofactors. */
static void inverse3(const double a[9], double out[9])
{
    int i, j;
    double det;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
            out[3 * i + j] = a[3 * i1 + j1] * a[3 * i2 + j2] - a[3 * i1 + j2] * a[3 * i2 + j1];
        }
    det = a[0] * out[0] + a[1] * out[3] + a[2] * out[6];
    for (i = 0; i < 9; i++) out[i] /= det;
}

/* M = R S H with S = diag(1, k^-1/2, k^-1); returns cond(M). */
static double make_matrix(lab_rng *rng, double k, double m[16])
{
    static const double shear[9] = {1, 0.5, 0.25, 0, 1, 0.5, 0, 0, 1};
    double rot[9], rs[9], l[9], inv[9];
    const double scale[9] = {1, 0, 0, 0, 1 / sqrt(k), 0, 0, 0, 1 / k};
    durer_vec3 shift = lab_unit_vector(rng);
    lab_rotation(rng, rot);
    lab_mul3(rot, scale, rs);
    lab_mul3(rs, shear, l);
    lab_affine(l, shift, m);
    inverse3(l, inv);
    return norm2(l) * norm2(inv);
}

/* An object-space point in the core: inside the ball of radius 0.9, or in
 * the triangle at least 0.05 (barycentric) from its edges. */
static durer_vec3 core_point(lab_rng *rng, const placed *p)
{
    if (p->sphere) {
        durer_vec3 u = lab_unit_vector(rng);
        return dr_scale(u, 0.9 * cbrt(lab_uniform(rng, 0, 1)));
    }
    {
        double a = lab_uniform(rng, 0.05, 0.9), b = lab_uniform(rng, 0.05, 0.95 - a);
        return dr_add(p->tri[0],
                      dr_add(dr_scale(dr_sub(p->tri[1], p->tri[0]), a), dr_scale(dr_sub(p->tri[2], p->tri[0]), b)));
    }
}

static double run_point(lab *L, lab_rng *rng, int sphere, double k, size_t rays, const char *file,
                        lab_tally t[LAB_MAX_METHODS])
{
    placed geoms[GEOMS];
    lab_cases cases[GEOMS] = {{0}};
    int ngeoms = L->quick ? 2 : GEOMS, i;
    double log_cond = 0;
    for (i = 0; i < ngeoms; i++) {
        placed *p = &geoms[i];
        size_t r;
        p->sphere = sphere;
        p->tri[0] = dr_v3(1, 0, 0), p->tri[1] = dr_v3(0, 1, 0), p->tri[2] = dr_v3(0, 0, 1);
        log_cond += log10(make_matrix(rng, k, p->m));
        for (r = 0; r < rays; r++) {
            durer_vec3 target = lab_map_point(p->m, core_point(rng, p));
            durer_vec3 eye = dr_add(target, dr_scale(lab_unit_vector(rng), 4));
            durer_ray ray = lab_ray(eye, dr_sub(target, eye));
            or_answer want =
                sphere ? or_sphere_affine(&ray, p->m, dr_v3(0, 0, 0), 1) : or_triangle_affine(&ray, p->m, p->tri);
            lab_cases_add(&cases[i], &ray, &want);
        }
    }
    log_cond = pow(10, log_cond / ngeoms);
    lab_sweep_point(L, LAB_TRANSFORM, build_placed, geoms, sizeof *geoms, cases, ngeoms, file,
                    strcmp(file, "speed_accuracy") ? (sphere ? "sphere" : "triangle") : "transform", "cond(M)",
                    log_cond, t);
    for (i = 0; i < ngeoms; i++) lab_cases_free(&cases[i]);
    return log_cond;
}

void lab_f9_transforms(lab *L)
{
    const size_t rays = LAB_RAYS(L, 300, 1000);
    lab_rng rng = lab_seed(0xF9);
    lab_tally t[LAB_MAX_METHODS];
    double p99_low = 0, p99_high = 0;
    int sphere, e;
    for (sphere = 1; sphere >= 0; sphere--)
        for (e = 0; e <= 6; e += L->quick ? 3 : 1) {
            run_point(L, &rng, sphere, pow(10, e), rays, "f9_transforms", t);
            if (sphere && e == 0) p99_low = lab_stat_pct(&t[0].ulps, 99);
            if (sphere && e == 6) p99_high = lab_stat_pct(&t[0].ulps, 99);
            lab_tallies_free(t);
        }
    lab_check(L, p99_high >= 10 * p99_low && p99_high > 0,
              "F9 baseline still caught: the sphere's t error grows with cond(M) (p99 %g ulps at cond ~1, %g at ~1e6)",
              p99_low, p99_high);
}

/* Speed chart: the instanced sphere at cond(M) ~1e3. */
void lab_speed_transforms(lab *L)
{
    lab_rng rng = lab_seed(0x5F9);
    lab_tally t[LAB_MAX_METHODS];
    run_point(L, &rng, 1, 1e3, 1000, "speed_accuracy", t);
    lab_tallies_free(t);
}
