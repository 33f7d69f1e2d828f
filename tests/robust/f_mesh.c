/* f_mesh.c -- F3, a closed mesh seen from inside: an icosphere (level 2,
 * 320 triangles) with every vertex's radius jittered, moved 0..1e6 from the
 * origin, and rays from points near its centre in random directions and
 * toward its vertices.  Every ray must hit: the mesh is closed and the origin
 * strictly inside.  Through brute force, BVH and grid.
 *
 * Asserted: watertight gives 0 misses (double everywhere; float where the
 * mesh survives rounding to float, up to 1e3 from the origin), every
 * accelerator gives brute force's answer (the same t to the bit) for every
 * double method, and Moller-Trumbore still misses vertex-aimed rays (the
 * baseline).  Float kernels' disagreements are reported, not asserted: the
 * structures' conservative boxes are widened by double's rounding only.
 * t is judged against the oracle on the triangle durer reports. */
#include "lab.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAXV 200
#define MAXT 400

typedef struct ico {
    durer_vec3 v[MAXV];
    uint32_t idx[3 * MAXT];
    size_t nv, nt;
} ico;

static uint32_t vertex_of(ico *m, durer_vec3 p)
{
    size_t k;
    for (k = 0; k < m->nv; k++)
        if (m->v[k].x == p.x && m->v[k].y == p.y && m->v[k].z == p.z) return (uint32_t)k;
    if (m->nv == MAXV) lab_fatal("icosphere: too many vertices");
    m->v[m->nv] = p;
    return (uint32_t)m->nv++;
}

/* Subdivide each face into four, midpoints pushed to the unit sphere. */
static void subdivide(ico *m)
{
    uint32_t old[3 * MAXT];
    size_t nt = m->nt, f;
    memcpy(old, m->idx, 3 * nt * sizeof *old);
    m->nt = 0;
    for (f = 0; f < nt; f++) {
        uint32_t a = old[3 * f], b = old[3 * f + 1], c = old[3 * f + 2];
        uint32_t ab = vertex_of(m, dr_normalize(dr_add(m->v[a], m->v[b])));
        uint32_t bc = vertex_of(m, dr_normalize(dr_add(m->v[b], m->v[c])));
        uint32_t ca = vertex_of(m, dr_normalize(dr_add(m->v[c], m->v[a])));
        const uint32_t faces[4][3] = {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}};
        int i;
        if (m->nt + 4 > MAXT) lab_fatal("icosphere: too many triangles");
        for (i = 0; i < 4; i++) memcpy(&m->idx[3 * m->nt++], faces[i], sizeof faces[i]);
    }
}

static void icosphere(lab_rng *rng, durer_vec3 centre, ico *m)
{
    static const uint32_t faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                          {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                          {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                          {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    const double p = (1 + sqrt(5.0)) / 2;
    const durer_vec3 base[12] = {{-1, p, 0},  {1, p, 0},  {-1, -p, 0}, {1, -p, 0}, {0, -1, p},  {0, 1, p},
                                 {0, -1, -p}, {0, 1, -p}, {p, 0, -1},  {p, 0, 1},  {-p, 0, -1}, {-p, 0, 1}};
    size_t k;
    m->nv = m->nt = 0;
    for (k = 0; k < 12; k++) m->v[m->nv++] = dr_normalize(base[k]);
    for (k = 0; k < 20; k++) memcpy(&m->idx[3 * m->nt++], faces[k], sizeof faces[k]);
    subdivide(m);
    subdivide(m);
    for (k = 0; k < m->nv; k++) m->v[k] = dr_add(centre, dr_scale(m->v[k], lab_uniform(rng, 0.85, 1.15)));
}

static void build_ico(durer_scene *s, const void *ctx)
{
    const ico *m = (const ico *)ctx;
    lab_must(s, durer_scene_add_mesh(s, DURER_ROOT_GROUP, m->v, m->nv, m->idx, m->nt, DURER_DEFAULT_MATERIAL, NULL),
             "add mesh");
}

static durer_scene *mesh_scene(const lab_method *m, int accel, const ico *mesh)
{
    durer_scene *s = lab_scene(m);
    lab_must(s, durer_scene_set_option(s, DURER_OPTION_ACCEL, accel), "set accel");
    build_ico(s, mesh);
    lab_commit(s);
    return s;
}

enum { RANDOM_RAYS, VERTEX_RAYS, RAY_KINDS };
static const char *const ray_names[RAY_KINDS] = {"random", "vertex-aimed"};

typedef struct mesh_totals {
    long misses[LAB_MAX_METHODS][RAY_KINDS], mismatches[LAB_MAX_METHODS], rays[LAB_MAX_METHODS];
    long float_near_misses; /* watertight/float up to 1e3 from the origin */
    int unbuilt;            /* accelerators the build did not make */
} mesh_totals;

/* Every structure, in durer_accel order from NONE: brute force first, the
 * reference the others must equal. */
enum { STRUCTURES = DURER_ACCEL_COUNT - DURER_ACCEL_NONE };

/* Cast one method's rays through every structure. */
static void run_method(lab *L, const lab_method *m, int mi, const ico *mesh, const lab_cases rays[RAY_KINDS],
                       double translation, mesh_totals *tot)
{
    durer_scene *s[STRUCTURES];
    int a, kind;
    for (a = 0; a < STRUCTURES; a++) {
        s[a] = mesh_scene(m, DURER_ACCEL_NONE + a, mesh);
        if (a && durer_scene_object_accel(s[a], 0) != DURER_ACCEL_NONE + a) tot->unbuilt |= 1 << a;
    }
    for (kind = 0; kind < RAY_KINDS; kind++) {
        lab_tally t;
        size_t k;
        lab_tally_init(&t);
        for (k = 0; k < rays[kind].n; k++) {
            const lab_case *c = &rays[kind].v[k];
            durer_hit h[STRUCTURES];
            int got[STRUCTURES];
            for (a = 0; a < STRUCTURES; a++) got[a] = durer_cast(s[a], &c->ray, &h[a]);
            for (a = 1; a < STRUCTURES; a++)
                if (got[a] != got[0] || (got[0] == DURER_HIT && memcmp(&h[a].t, &h[0].t, sizeof h[0].t))) {
                    if (tot->mismatches[mi]++ < 10)
                        lab_note(L,
                                 "F3 %s accel %s differs from brute force: %s t %a triangle %u, brute %s t %a "
                                 "triangle %u; %s",
                                 lab_label(m), durer_accel_name((durer_accel)(DURER_ACCEL_NONE + a)),
                                 got[a] == DURER_HIT ? "hit" : "miss", h[a].t, h[a].primitive_index,
                                 got[0] == DURER_HIT ? "hit" : "miss", h[0].t, h[0].primitive_index,
                                 lab_hex_ray(&c->ray));
                }
            if (got[0] == DURER_HIT) { /* judge t on the triangle reported */
                lab_case judged = *c;
                durer_vec3 tri[3];
                const uint32_t *ix = &mesh->idx[3 * h[0].primitive_index];
                tri[0] = mesh->v[ix[0]], tri[1] = mesh->v[ix[1]], tri[2] = mesh->v[ix[2]];
                judged.want = or_triangle(&c->ray, tri);
                if (judged.want.hit != 1) judged.want.boundary = 1; /* another triangle's business */
                lab_tally_cast(&t, m, &judged, got[0], &h[0]);
            } else {
                lab_tally_cast(&t, m, c, got[0], &h[0]);
                tot->misses[mi][kind]++;
                if (m->value == DURER_TRIANGLE_WATERTIGHT &&
                    (m->prec == DURER_PRECISION_DOUBLE || translation <= 1e3)) {
                    if (m->prec == DURER_PRECISION_FLOAT) tot->float_near_misses++;
                    lab_note(L, "F3 %s miss from inside: %s", lab_label(m), lab_hex_ray(&c->ray));
                }
            }
        }
        tot->rays[mi] += t.rays;
        lab_row(L, "f3_closed_mesh", ray_names[kind], m, "translation", translation, &t);
        lab_tally_free(&t);
    }
    for (a = 0; a < STRUCTURES; a++) durer_scene_free(s[a]);
}

void lab_f3_closed_mesh(lab *L)
{
    static const double translations[] = {1, 1e3, 1e6};
    const lab_method *methods;
    size_t nm = lab_methods(LAB_TRIANGLE, &methods), mi;
    const size_t per_kind = LAB_RAYS(L, 400, 4000);
    lab_rng rng = lab_seed(0xF3);
    mesh_totals tot;
    ico *mesh = (ico *)malloc(sizeof *mesh);
    size_t ti;
    long wt_double = 0, mt_vertex = 0, mismatches = 0, float_mismatches = 0;
    if (!mesh) lab_fatal("out of memory");
    memset(&tot, 0, sizeof tot);
    for (ti = 0; ti < sizeof translations / sizeof *translations; ti++) {
        durer_vec3 centre = dr_scale(lab_unit_vector(&rng), translations[ti]);
        lab_cases rays[RAY_KINDS] = {{0}};
        size_t k;
        int kind;
        icosphere(&rng, centre, mesh);
        for (kind = 0; kind < RAY_KINDS; kind++)
            for (k = 0; k < per_kind; k++) {
                durer_vec3 o = dr_add(centre, lab_vector(&rng, 0, 0.3));
                durer_vec3 d = kind == RANDOM_RAYS ? lab_unit_vector(&rng)
                                                   : dr_sub(mesh->v[(size_t)lab_uniform(&rng, 0, (double)mesh->nv)], o);
                durer_ray ray = lab_ray(o, d);
                or_answer inside = {1, 0, NAN, {0, 0, 0}, 0, -1}; /* closed, origin inside: a hit */
                lab_cases_add(&rays[kind], &ray, &inside);
            }
        for (mi = 0; mi < nm; mi++) run_method(L, &methods[mi], (int)mi, mesh, rays, translations[ti], &tot);
        for (kind = 0; kind < RAY_KINDS; kind++) lab_cases_free(&rays[kind]);
    }
    for (mi = 0; mi < nm; mi++) {
        if (methods[mi].value == DURER_TRIANGLE_WATERTIGHT && methods[mi].prec == DURER_PRECISION_DOUBLE)
            wt_double += tot.misses[mi][RANDOM_RAYS] + tot.misses[mi][VERTEX_RAYS];
        if (methods[mi].value == DURER_TRIANGLE_MOLLER_TRUMBORE && methods[mi].prec == DURER_PRECISION_DOUBLE)
            mt_vertex = tot.misses[mi][VERTEX_RAYS];
        if (methods[mi].prec == DURER_PRECISION_DOUBLE) mismatches += tot.mismatches[mi];
        else float_mismatches += tot.mismatches[mi];
    }
    lab_check(L, wt_double == 0, "F3 watertight/double: 0 misses from inside a closed mesh (%ld)", wt_double);
    lab_check(L, tot.float_near_misses == 0, "F3 watertight/float: 0 misses up to 1e3 from the origin (%ld)",
              tot.float_near_misses);
    lab_check(L, mismatches == 0, "F3 BVH and grid = brute force for every double method (%ld mismatches)", mismatches);
    /* The structures widen their boxes by double's rounding (docs/performance.md), less than a float
     * kernel's t error, so a float hit just outside a node can be pruned: data, not a guarantee. */
    lab_note(L, "F3 float kernels: BVH/grid differ from brute force on %ld rays (boxes widened for double only)",
             float_mismatches);
    if (tot.unbuilt) lab_note(L, "F3: this build did not make some accelerators (mask %d)", tot.unbuilt);
    lab_check(L, mt_vertex > 0, "F3 baseline still caught: moller-trumbore/double misses vertex-aimed rays (%ld)",
              mt_vertex);
    free(mesh);
}
