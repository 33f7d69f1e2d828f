/* f_accel.c -- F11, accelerators against brute force: a scene of boxes,
 * spheres, triangles and a mesh laid on the integer lattice (so grid cells,
 * BVH bounds and object faces line up), cast with axis-aligned rays (with
 * +0 and -0 in the other components), rays from lattice point to lattice
 * point (through cell edges and corners), and random rays.  BVH and grid
 * must give what the plain loop gives: the same hit or miss, the same t to
 * the bit, and the same object unless two objects tie at that t.  A traversal
 * that never ends is caught by the lab's watchdog.  The comparison's teeth: a
 * brute-force scene with one object missing must disagree. */
#include "lab.h"

#include <math.h>
#include <string.h>

#define CELLS 12 /* the lattice spans [0, CELLS]^3 */

typedef struct lattice_scene {
    int objects;
    int skip; /* object index left out (the teeth), or -1 */
} lattice_scene;

static double cell(lab_rng *rng) { return floor(lab_uniform(rng, 0, CELLS)); }

/* A lattice point plus offset, coordinates drawn in order. */
static durer_vec3 lattice_point(lab_rng *rng, durer_vec3 offset)
{
    durer_vec3 p;
    p.x = cell(rng) + offset.x;
    p.y = cell(rng) + offset.y;
    p.z = cell(rng) + offset.z;
    return p;
}

static void build_lattice(durer_scene *s, const void *ctx)
{
    const lattice_scene *ls = (const lattice_scene *)ctx;
    lab_rng rng = lab_seed(0xF11); /* the same objects in every build */
    int k;
    for (k = 0; k < ls->objects; k++) {
        durer_vec3 p = lattice_point(&rng, dr_v3(0, 0, 0));
        durer_vec3 q = dr_add(p, dr_add(dr_v3(1, 1, 1), dr_scale(lattice_point(&rng, dr_v3(0, 0, 0)), 1.0 / 6)));
        durer_vec3 r = lattice_point(&rng, dr_v3(0, 0, 0));
        int kind = k % 4;
        durer_status st = DURER_OK;
        if (k == ls->skip) continue;
        if (kind == 0) st = durer_scene_add_box(s, DURER_ROOT_GROUP, p, q, DURER_DEFAULT_MATERIAL, NULL);
        else if (kind == 1) st = durer_scene_add_sphere(s, DURER_ROOT_GROUP, p, 0.5, DURER_DEFAULT_MATERIAL, NULL);
        else if (kind == 2 && dr_length(dr_cross(dr_sub(q, p), dr_sub(r, p))) > 0)
            st = durer_scene_add_triangle(s, DURER_ROOT_GROUP, p, q, r, DURER_DEFAULT_MATERIAL, NULL);
        else if (kind == 3) { /* an octahedron mesh on lattice points */
            static const uint32_t idx[] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
            durer_vec3 v[6];
            v[0] = dr_add(p, dr_v3(1, 0, 0)), v[1] = dr_add(p, dr_v3(-1, 0, 0)), v[2] = dr_add(p, dr_v3(0, 1, 0));
            v[3] = dr_add(p, dr_v3(0, -1, 0)), v[4] = dr_add(p, dr_v3(0, 0, 1)), v[5] = dr_add(p, dr_v3(0, 0, -1));
            st = durer_scene_add_mesh(s, DURER_ROOT_GROUP, v, 6, idx, 8, DURER_DEFAULT_MATERIAL, NULL);
        }
        lab_must(s, st, "add lattice object");
    }
}

enum { AXIS_RAYS, LATTICE_RAYS, RANDOM_RAYS, RAY_KINDS };
static const char *const ray_names[RAY_KINDS] = {"axis-aligned", "lattice to lattice", "random"};

static durer_ray make_ray(lab_rng *rng, int kind)
{
    durer_vec3 o, t;
    if (kind == AXIS_RAYS) {
        int axis = (int)lab_uniform(rng, 0, 3), k;
        double d[3];
        o = lattice_point(rng, dr_v3(0, 0, 0));
        if (lab_uniform(rng, 0, 1) < 0.5) o.x += 0.5;
        for (k = 0; k < 3; k++) d[k] = lab_uniform(rng, 0, 1) < 0.5 ? 0.0 : -0.0;
        d[axis] = lab_uniform(rng, 0, 1) < 0.5 ? 1 : -1;
        if (lab_uniform(rng, 0, 1) < 0.5) o = dr_sub(o, dr_scale(dr_v3(d[0], d[1], d[2]), CELLS));
        return lab_ray(o, dr_v3(d[0], d[1], d[2]));
    }
    if (kind == LATTICE_RAYS) {
        o = lattice_point(rng, dr_v3(-2, 0, 2));
        do t = lattice_point(rng, dr_v3(0, 1, 0));
        while (t.x == o.x && t.y == o.y && t.z == o.z);
        return lab_ray(o, dr_sub(t, o));
    }
    o = lab_box_point(rng, dr_v3(-2, -2, -2), dr_v3(CELLS + 2, CELLS + 2, CELLS + 2));
    return lab_ray(o, lab_unit_vector(rng));
}

/* 1 when two answers differ beyond an exact tie. */
static int mismatch(int ga, const durer_hit *a, int gb, const durer_hit *b)
{
    if (ga != gb) return 1;
    if (ga != DURER_HIT) return 0;
    if (memcmp(&a->t, &b->t, sizeof a->t) != 0) return 1;
    return 0; /* same t: the same object, or a tie */
}

/* Cast the rays through both scenes; count (and print) mismatches. */
static long compare(lab *L, const durer_scene *brute, const durer_scene *fast, const lab_cases *rays, const char *what,
                    int print)
{
    long bad = 0;
    size_t k;
    for (k = 0; k < rays->n; k++) {
        durer_hit a, b;
        int ga = durer_cast(brute, &rays->v[k].ray, &a), gb = durer_cast(fast, &rays->v[k].ray, &b);
        if (!mismatch(ga, &a, gb, &b)) continue;
        if (print && bad < 20)
            lab_note(L, "F11 %s differs: brute %s t %a object %u, accelerated %s t %a object %u; %s", what,
                     ga == DURER_HIT ? "hit" : "miss", a.t, a.object_id, gb == DURER_HIT ? "hit" : "miss", b.t,
                     b.object_id, lab_hex_ray(&rays->v[k].ray));
        bad++;
    }
    return bad;
}

static durer_scene *lattice(const lattice_scene *ls, int accel)
{
    durer_scene *s = lab_scene(NULL);
    lab_must(s, durer_scene_set_option(s, DURER_OPTION_ACCEL, accel), "set accel");
    build_lattice(s, ls);
    lab_commit(s);
    return s;
}

void lab_f11_accelerators(lab *L)
{
    lattice_scene ls;
    lab_rng rng = lab_seed(0xF11 + 1);
    lab_cases rays[RAY_KINDS] = {{0}};
    durer_scene *brute, *missing;
    size_t per_kind = LAB_RAYS(L, 3000, 30000), k;
    int a, kind;
    ls.objects = L->quick ? 120 : 400;
    ls.skip = -1;
    for (kind = 0; kind < RAY_KINDS; kind++)
        for (k = 0; k < per_kind; k++) {
            durer_ray ray = make_ray(&rng, kind);
            or_answer none = {0, 0, 0, {0, 0, 0}, 0, -1};
            lab_cases_add(&rays[kind], &ray, &none);
        }
    brute = lattice(&ls, DURER_ACCEL_NONE);
    /* every structure but brute force itself */
    for (a = DURER_ACCEL_NONE + 1; a < DURER_ACCEL_COUNT; a++) {
        const char *name = durer_accel_name((durer_accel)a);
        durer_scene *fast = lattice(&ls, a);
        long bad = 0, total = 0;
        int built = durer_scene_group_accel(fast, DURER_ROOT_GROUP);
        for (kind = 0; kind < RAY_KINDS; kind++) {
            lab_tally t;
            lab_method m = {LAB_TRIANGLE, name, "double", DURER_OPTION_ACCEL, a, DURER_PRECISION_DOUBLE, 0};
            char what[64];
            snprintf(what, sizeof what, "%s %s", name, ray_names[kind]);
            lab_tally_init(&t);
            t.rays = (long)rays[kind].n;
            t.wrong = compare(L, brute, fast, &rays[kind], what, 1);
            lab_row(L, "f11_accelerators", ray_names[kind], &m, "objects", ls.objects, &t);
            bad += t.wrong;
            total += t.rays;
        }
        if (built != a)
            lab_note(L, "F11 %s: this build of durer made %d instead (the comparison is then trivial)", name, built);
        lab_check(L, bad == 0, "F11 %s = brute force on %ld rays (axis-aligned, lattice, random): %ld mismatches", name,
                  total, bad);
        durer_scene_free(fast);
    }
    /* Teeth: one object fewer must show. */
    ls.skip = 5;
    missing = lattice(&ls, DURER_ACCEL_NONE);
    {
        long bad = 0;
        for (kind = 0; kind < RAY_KINDS; kind++) bad += compare(L, brute, missing, &rays[kind], "teeth", 0);
        lab_check(L, bad > 0, "F11 comparison has teeth: a scene missing one object differs on %ld rays", bad);
    }
    durer_scene_free(missing);
    durer_scene_free(brute);
    for (kind = 0; kind < RAY_KINDS; kind++) lab_cases_free(&rays[kind]);
}
