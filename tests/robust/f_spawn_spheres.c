/* f_spawn_spheres.c -- F14, rays spawned from spheres (issue 14): radius
 * 10^U(-4, 4), untransformed (the centre 10^U(0, 8) from the origin) and
 * under random maps (rotation, scale 10^U(-12, 12) per axis, translation of
 * length up to 1e24).  The rays, outward and inward, and judgement are
 * f_spawn.c's. */
#include "lab.h"

/* Variant 0 untransformed, 1 transformed; aimed into the inner half. */
static void make_sphere(lab_rng *rng, int v, size_t i, spawn_shape *sh)
{
    double r = lab_log_uniform(rng, -4, 4), core = 0.5 * r;
    (void)i;
    sh->g.kind = OR_SPHERE;
    sh->g.r = r;
    sh->solid = 1;
    if (v == 0) sh->g.v[0] = dr_scale(lab_unit_vector(rng), lab_log_uniform(rng, 0, 8));
    else {
        sh->g.placed = 1;
        spawn_transform(rng, 12, 24, sh->g.m);
    }
    sh->aim_lo = dr_sub(sh->g.v[0], dr_v3(core, core, core));
    sh->aim_hi = dr_add(sh->g.v[0], dr_v3(core, core, core));
    sh->size = r;
}

void lab_f14_spawn_spheres(lab *L)
{
    static const char *const variants[] = {"untransformed", "transformed"};
    spawn_family(L, "F14 spheres", variants, 2, 8, 500, 0xF14, make_sphere);
}
