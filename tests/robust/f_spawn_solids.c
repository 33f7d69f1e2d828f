/* f_spawn_solids.c -- F15, rays spawned from boxes, planes, polygons and CSG
 * solids (issue 14), a quarter untransformed and the rest under random maps
 * (rotation, scale 10^U(-12, 12) per axis, translation up to 1e24), sizes
 * 10^U(-4, 4).  Polygons are regular n-gons and stars in z = 0, exactly
 * coplanar; planes have axis normals (which durer's normalisation keeps
 * exact); CSG solids are two overlapping boxes under a random operation. */
#include "lab.h"

#include <math.h>

enum { BOX, PLANE, POLYGON, CSG, KINDS };

static void make_box(lab_rng *rng, double s, spawn_shape *sh)
{
    durer_vec3 half = lab_box_point(rng, dr_v3(0.5 * s, 0.5 * s, 0.5 * s), dr_v3(2 * s, 2 * s, 2 * s));
    sh->g.kind = OR_BOX;
    sh->g.v[0] = dr_neg(half);
    sh->g.v[1] = half;
    sh->aim_lo = dr_scale(half, -0.9);
    sh->aim_hi = dr_scale(half, 0.9);
    sh->solid = 1;
}

static void make_plane(lab_rng *rng, double s, spawn_shape *sh)
{
    int axis = (int)lab_uniform(rng, 0, 3);
    double sign = lab_uniform(rng, 0, 1) < 0.5 ? -1 : 1, offset = s * lab_uniform(rng, -1, 1);
    durer_vec3 n = dr_v3(axis == 0, axis == 1, axis == 2), on = dr_scale(n, offset);
    sh->g.kind = OR_PLANE;
    sh->g.v[0] = dr_scale(n, sign);
    sh->g.r = sign * offset; /* (sign n).p = sign offset */
    sh->aim_lo = dr_add(on, dr_scale(dr_sub(dr_v3(1, 1, 1), n), -s));
    sh->aim_hi = dr_add(on, dr_scale(dr_sub(dr_v3(1, 1, 1), n), s));
}

static void make_polygon(lab_rng *rng, double s, spawn_shape *sh)
{
    int corners = 3 + (int)lab_uniform(rng, 0, 10), star = lab_uniform(rng, 0, 1) < 0.5, k;
    size_t n = (size_t)(star ? 2 * corners : corners);
    double turn = lab_uniform(rng, 0, 2 * LAB_PI);
    if (n > OR_MAX_VERTICES) n = OR_MAX_VERTICES & ~(size_t)1;
    sh->g.kind = OR_POLYGON;
    sh->g.n = n;
    for (k = 0; k < (int)n; k++) {
        double a = turn + 2 * LAB_PI * k / (double)n, radius = (star && (k & 1)) ? 0.5 * s : s;
        sh->g.v[k] = dr_v3(radius * cos(a), radius * sin(a), 0);
    }
    sh->aim_lo = dr_v3(-0.2 * s, -0.2 * s, 0);
    sh->aim_hi = dr_v3(0.2 * s, 0.2 * s, 0);
}

static void make_csg(lab_rng *rng, double s, spawn_shape *sh)
{
    durer_vec3 half = lab_box_point(rng, dr_v3(0.5 * s, 0.5 * s, 0.5 * s), dr_v3(2 * s, 2 * s, 2 * s));
    durer_vec3 shift = dr_mul(half, lab_box_point(rng, dr_v3(-1, -1, -1), dr_v3(1, 1, 1)));
    durer_vec3 half_b = dr_mul(half, lab_box_point(rng, dr_v3(0.5, 0.5, 0.5), dr_v3(1.5, 1.5, 1.5)));
    sh->g.kind = OR_CSG_BOXES;
    sh->g.op = (int)lab_uniform(rng, 0, 3);
    sh->g.v[0] = dr_neg(half);
    sh->g.v[1] = half;
    sh->g.v[2] = dr_sub(shift, half_b);
    sh->g.v[3] = dr_add(shift, half_b);
    sh->aim_lo = dr_scale(half, -0.9);
    sh->aim_hi = dr_scale(half, 0.9);
    sh->solid = 1;
}

/* Variant = kind; a quarter untransformed, the rest under random maps. */
static void make_solid(lab_rng *rng, int kind, size_t i, spawn_shape *sh)
{
    static void (*const make[KINDS])(lab_rng *, double, spawn_shape *) = {make_box, make_plane, make_polygon,
                                                                          make_csg};
    double s = lab_log_uniform(rng, -4, 4);
    make[kind](rng, s, sh);
    sh->size = s;
    if (i % 4) {
        sh->g.placed = 1;
        spawn_transform(rng, 12, 24, sh->g.m);
    }
}

void lab_f15_spawn_solids(lab *L)
{
    static const char *const variants[KINDS] = {"box", "plane", "polygon", "csg"};
    spawn_family(L, "F15 solids", variants, KINDS, 8, 250, 0xF15, make_solid);
}
