/* f_spawn_spheres.c -- F14, rays spawned from spheres (issue 14): radius
 * 10^U(-4, 4), untransformed (the centre 10^U(0, 8) from the origin) and
 * under random maps (rotation, scale 10^U(-12, 12) per axis, translation of
 * length up to 1e24).  From each, rays spawned outward and inward in
 * uniform directions and toward points, and shadow segments (f_spawn.c). */
#include "lab.h"

#include <string.h>

void lab_f14_spawn_spheres(lab *L)
{
    static const char *const variants[2] = {"untransformed", "transformed"};
    const size_t shapes = LAB_RAYS(L, 8, 500); /* per variant */
    spawn_sizes n;
    spawn_tally t[SPAWN_STRUCTURES][SPAWN_QUERIES], total;
    lab_rng rng = lab_seed(0xF14);
    int v;
    n.dirs = n.points = LAB_RAYS(L, 30, 1000);
    n.shadows = LAB_RAYS(L, 2, 10);
    memset(&total, 0, sizeof total);
    for (v = 0; v < 2; v++) {
        size_t i;
        spawn_tallies_init(t);
        for (i = 0; i < shapes; i++) {
            spawn_shape sh;
            double r = lab_log_uniform(&rng, -4, 4), core = 0.5 * r;
            memset(&sh, 0, sizeof sh);
            sh.g.kind = OR_SPHERE;
            sh.g.r = r;
            sh.solid = 1;
            if (v == 0) sh.g.v[0] = dr_scale(lab_unit_vector(&rng), lab_log_uniform(&rng, 0, 8));
            else {
                sh.g.placed = 1;
                spawn_transform(&rng, 12, 24, sh.g.m);
            }
            sh.aim_lo = dr_sub(sh.g.v[0], dr_v3(core, core, core));
            sh.aim_hi = dr_add(sh.g.v[0], dr_v3(core, core, core));
            sh.size = r;
            spawn_shape_run(L, &sh, &rng, &n, t);
        }
        spawn_report(L, "F14", variants[v], t, &total);
        spawn_tallies_free(t);
    }
    spawn_check(L, "F14 spheres", &total);
    lab_stat_free(&total.ratio);
}
