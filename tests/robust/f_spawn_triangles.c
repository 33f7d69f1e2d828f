/* f_spawn_triangles.c -- F13, rays spawned from triangles (issue 14): slivers
 * with coordinates +-10^U(-8, 8) each, as pbrt-v4's Reintersect test draws
 * them, and well-shaped triangles (size 10^U(-3, 3), 10^U(0, 6) from the
 * origin); every other one as a one-triangle mesh.  The rays and judgement
 * are f_spawn.c's. */
#include "lab.h"

#include <math.h>

static double signed_log_uniform(lab_rng *rng, double lo, double hi)
{
    double sign = lab_uniform(rng, 0, 1) < 0.5 ? -1 : 1;
    return sign * lab_log_uniform(rng, lo, hi);
}

static void sliver(lab_rng *rng, spawn_shape *sh)
{
    int k;
    for (k = 0; k < 3; k++) {
        sh->g.v[k].x = signed_log_uniform(rng, -8, 8);
        sh->g.v[k].y = signed_log_uniform(rng, -8, 8);
        sh->g.v[k].z = signed_log_uniform(rng, -8, 8);
    }
}

static void well_shaped(lab_rng *rng, spawn_shape *sh)
{
    static const durer_vec3 local[3] = {{1, 0, 0}, {-0.5, 0.866, 0}, {-0.5, -0.866, 0}};
    double rot[9], size = lab_log_uniform(rng, -3, 3);
    durer_vec3 centre = dr_scale(lab_unit_vector(rng), lab_log_uniform(rng, 0, 6));
    int k;
    lab_rotation(rng, rot);
    for (k = 0; k < 3; k++) sh->g.v[k] = dr_add(centre, lab_rotate(rot, dr_scale(local[k], size)));
}

/* Variant 0 slivers, 1 well-shaped; aimed at a point well inside. */
static void make_triangle(lab_rng *rng, int v, size_t i, spawn_shape *sh)
{
    double b1 = lab_uniform(rng, 0.05, 0.9), b2 = lab_uniform(rng, 0.05, 0.95 - b1);
    durer_vec3 e1, e2;
    sh->g.kind = OR_TRIANGLE;
    sh->mesh = (int)(i & 1);
    if (v == 0) sliver(rng, sh);
    else well_shaped(rng, sh);
    e1 = dr_sub(sh->g.v[1], sh->g.v[0]);
    e2 = dr_sub(sh->g.v[2], sh->g.v[0]);
    sh->aim_lo = sh->aim_hi = dr_add(sh->g.v[0], dr_add(dr_scale(e1, b1), dr_scale(e2, b2)));
    sh->size = fmax(dr_length(e1), dr_length(e2));
}

void lab_f13_spawn_triangles(lab *L)
{
    static const char *const variants[] = {"sliver", "well-shaped"};
    spawn_family(L, "F13 triangles", variants, 2, 12, 500, 0xF13, make_triangle);
}
