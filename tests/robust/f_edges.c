/* f_edges.c -- F1 (shared edge) and F2 (vertex fans): rays aimed at the
 * edge two triangles share, or at the vertex a fan shares.  A crack is a ray
 * that hits the union of the triangles exactly but hits neither in durer.
 *
 * Rays come from the side where every triangle faces the same way, so the
 * union has no fold and the aimed-at edge or vertex is inside it.  Watertight
 * (Woop, Benthin & Wald 2013) guarantees no cracks for the geometry its
 * kernel sees: the doubles given, or for float kernels those doubles rounded
 * to float (the oracle judges float kernels on that rounded geometry).
 * Moller-Trumbore makes no such promise and is the baseline that must crack. */
#include "lab.h"

#include <math.h>

#define MAX_TRIS 16

typedef struct soup {
    durer_vec3 v[MAX_TRIS][3];
    int n;
} soup;

static void build_soup(durer_scene *s, const void *ctx)
{
    const soup *g = (const soup *)ctx;
    int k;
    for (k = 0; k < g->n; k++)
        lab_must(s,
                 durer_scene_add_triangle(s, DURER_ROOT_GROUP, g->v[k][0], g->v[k][1], g->v[k][2],
                                          DURER_DEFAULT_MATERIAL, NULL),
                 "add triangle");
}

/* Every triangle seen from the same side, none within ~6 degrees of edge-on. */
static int unfolded(const soup *g, durer_vec3 d)
{
    int k, sign = 0;
    for (k = 0; k < g->n; k++) {
        durer_vec3 n = dr_normalize(dr_cross(dr_sub(g->v[k][1], g->v[k][0]), dr_sub(g->v[k][2], g->v[k][0])));
        double c = dr_dot(n, dr_normalize(d));
        int s = c > 0 ? 1 : -1;
        if (fabs(c) < 0.1) return 0;
        if (sign && s != sign) return 0;
        sign = s;
    }
    return 1;
}

/* The exact answer for the soup, and the one for its float rounding. */
static void add_case(lab_cases *cases, const soup *g, const durer_ray *ray)
{
    or_answer a[MAX_TRIS], f[MAX_TRIS], u;
    durer_ray fr = lab_ray_to_float(ray);
    soup fs;
    int k;
    for (k = 0; k < g->n; k++) {
        durer_vec3 fv[3];
        int j;
        a[k] = or_triangle(ray, g->v[k]);
        for (j = 0; j < 3; j++) fv[j] = lab_to_float(g->v[k][j]);
        f[k] = or_triangle(&fr, fv);
    }
    u = lab_union(a, (size_t)g->n);
    lab_cases_add(cases, ray, &u);
    cases->v[cases->n - 1].want_seen = lab_union(f, (size_t)g->n);
    cases->v[cases->n - 1].has_seen = 1;
    /* Rounding to float can fold the soup as seen from the ray, and then the
     * aimed-at edge may be the union's silhouette: no reference there. */
    for (k = 0; k < g->n; k++) {
        int j;
        for (j = 0; j < 3; j++) fs.v[k][j] = lab_to_float(g->v[k][j]);
    }
    fs.n = g->n;
    if (!unfolded(&fs, fr.direction)) cases->v[cases->n - 1].want_seen.hit = 0;
}

/* A ray from a random side at 1..4 sizes away toward target, unfolded. */
static int aimed_ray(lab_rng *rng, const soup *g, durer_vec3 target, double size, durer_ray *ray)
{
    int tries;
    for (tries = 0; tries < 100; tries++) {
        durer_vec3 o = dr_add(target, lab_vector(rng, size, 4 * size));
        durer_vec3 d = dr_sub(target, o);
        if (!unfolded(g, d)) continue;
        *ray = lab_ray(o, d);
        return 1;
    }
    return 0;
}

/* Totals over a family's sweep, for the assertions. */
typedef struct crack_totals {
    long rays[LAB_MAX_METHODS], cracks[LAB_MAX_METHODS];
} crack_totals;

/* Every triangle method on the soups and their cases: a row each. */
static void crack_point(lab *L, const char *file, const char *variant, const char *param, double x, soup *geoms,
                        lab_cases *cases, int ngeoms, crack_totals *tot)
{
    lab_tally t[LAB_MAX_METHODS];
    int k;
    lab_sweep_point(L, LAB_TRIANGLE, build_soup, geoms, sizeof *geoms, cases, ngeoms, file, variant, param, x, t);
    for (k = 0; k < LAB_MAX_METHODS; k++) {
        tot->rays[k] += t[k].rays;
        tot->cracks[k] += t[k].cracks;
    }
    lab_tallies_free(t);
}

/* First crack of a method over a point's cases, printed in hex. */
static void print_cracks(lab *L, const lab_method *m, const soup *g, const lab_cases *cases, int limit)
{
    durer_scene *s = lab_scene(m);
    size_t k;
    build_soup(s, g);
    lab_commit(s);
    for (k = 0; k < cases->n && limit > 0; k++) {
        const lab_case *c = &cases->v[k];
        const or_answer *ref = m->prec == DURER_PRECISION_FLOAT ? &c->want_seen : &c->want;
        durer_hit h;
        int t;
        if (ref->hit != 1 || durer_cast(s, &c->ray, &h) == DURER_HIT) continue;
        limit--;
        lab_note(L, "crack %s: %s", lab_label(m), lab_hex_ray(&c->ray));
        for (t = 0; t < g->n; t++)
            lab_note(L, "  triangle %d: %s %s %s", t, lab_hex(g->v[t][0]), lab_hex(g->v[t][1]), lab_hex(g->v[t][2]));
    }
    durer_scene_free(s);
}

static void crack_assertions(lab *L, const char *family, const crack_totals *tot, const char *baseline_what)
{
    const lab_method *methods;
    size_t nm = lab_methods(LAB_TRIANGLE, &methods), k;
    for (k = 0; k < nm; k++) {
        const lab_method *m = &methods[k];
        if (m->value == DURER_TRIANGLE_WATERTIGHT)
            lab_check(L, tot->cracks[k] == 0, "%s %s: 0 cracks (%ld of %ld rays cracked)", family, lab_label(m),
                      tot->cracks[k], tot->rays[k]);
        else if (m->value == DURER_TRIANGLE_MOLLER_TRUMBORE && m->prec == DURER_PRECISION_DOUBLE)
            lab_check(L, tot->cracks[k] * 1000 >= tot->rays[k],
                      "%s baseline still caught: moller-trumbore/double cracks on %s (%ld of %ld rays, >= 0.1%%)",
                      family, baseline_what, tot->cracks[k], tot->rays[k]);
        else lab_note(L, "%s %s: %ld of %ld rays cracked", family, lab_label(m), tot->cracks[k], tot->rays[k]);
    }
}

/* Print each watertight crack of a sweep point (a failing case). */
static void report_watertight(lab *L, const soup *geoms, const lab_cases *cases, int ngeoms)
{
    const lab_method *methods;
    size_t nm = lab_methods(LAB_TRIANGLE, &methods), k;
    int i;
    for (k = 0; k < nm; k++) {
        if (methods[k].value != DURER_TRIANGLE_WATERTIGHT) continue;
        for (i = 0; i < ngeoms; i++) print_cracks(L, &methods[k], &geoms[i], &cases[i], 20);
    }
}

/* Place local point p (scaled, rotated, translated) in the world. */
static durer_vec3 place(const double rot[9], durer_vec3 shift, double scale, durer_vec3 p)
{
    return dr_add(shift, lab_rotate(rot, dr_scale(p, scale)));
}

#define MAX_GEOMS 24

/* ------------------------------------------------------------------- F1 */

/* Two triangles on the edge a-b with third vertices on either side, folded
 * by up to ~35 degrees, so the pair is a random hinge. */
static void hinge(lab_rng *rng, double scale, double translation, soup *g, durer_vec3 *a, durer_vec3 *b)
{
    double rot[9];
    durer_vec3 shift = dr_scale(lab_unit_vector(rng), translation);
    lab_rotation(rng, rot);
    *a = place(rot, shift, scale, dr_v3(0, 0, 0));
    *b = place(rot, shift, scale, dr_v3(1, lab_uniform(rng, -0.2, 0.2), 0));
    g->n = 2;
    g->v[0][0] = *a;
    g->v[0][1] = *b;
    g->v[0][2] = place(rot, shift, scale, lab_box_point(rng, dr_v3(0.2, 0.4, -0.35), dr_v3(0.8, 1, 0.35)));
    g->v[1][0] = *b;
    g->v[1][1] = *a;
    g->v[1][2] = place(rot, shift, scale, lab_box_point(rng, dr_v3(0.2, -1, -0.35), dr_v3(0.8, -0.4, 0.35)));
}

void lab_f1_shared_edge(lab *L)
{
    static const double scales[] = {1e-2, 1e-1, 1, 1e1, 1e2};
    static const double translations[] = {0, 1, 1e2, 1e4, 1e6};
    const int ngeoms = L->quick ? 4 : 16;
    const size_t rays = LAB_RAYS(L, 60, 250);
    lab_rng rng = lab_seed(0xF1);
    crack_totals tot = {{0}, {0}};
    soup geoms[MAX_GEOMS];
    lab_cases cases[MAX_GEOMS] = {{0}};
    size_t si, ti;
    int i;
    for (si = 0; si < sizeof scales / sizeof *scales; si++)
        for (ti = 0; ti < sizeof translations / sizeof *translations; ti++) {
            char variant[32];
            for (i = 0; i < ngeoms; i++) {
                durer_vec3 a, b;
                size_t k;
                hinge(&rng, scales[si], translations[ti], &geoms[i], &a, &b);
                lab_cases_clear(&cases[i]);
                for (k = 0; k < rays; k++) {
                    durer_vec3 p = dr_add(a, dr_scale(dr_sub(b, a), lab_uniform(&rng, 0.05, 0.95)));
                    durer_ray ray;
                    if (aimed_ray(&rng, &geoms[i], p, scales[si], &ray)) add_case(&cases[i], &geoms[i], &ray);
                }
            }
            snprintf(variant, sizeof variant, "scale=%g", scales[si]);
            crack_point(L, "f1_shared_edge", variant, "translation", translations[ti], geoms, cases, ngeoms, &tot);
            report_watertight(L, geoms, cases, ngeoms);
        }
    for (i = 0; i < ngeoms; i++) lab_cases_free(&cases[i]);
    crack_assertions(L, "F1", &tot, "shared edges");
}

/* Speed chart: F1's hinges at scale 1, 1e2 from the origin, half the rays at
 * the shared edge and half at points of a triangle's widened parallelogram. */
void lab_speed_triangles(lab *L)
{
    lab_rng rng = lab_seed(0x5F1);
    soup geoms[MAX_GEOMS];
    lab_cases cases[MAX_GEOMS] = {{0}};
    lab_tally t[LAB_MAX_METHODS];
    const int ngeoms = 16;
    int i;
    for (i = 0; i < ngeoms; i++) {
        durer_vec3 a, b;
        size_t k;
        hinge(&rng, 1, 1e2, &geoms[i], &a, &b);
        for (k = 0; k < 500; k++) {
            durer_vec3 p;
            durer_ray ray;
            if (k & 1) {
                const durer_vec3 *v = geoms[i].v[k & 2 ? 1 : 0];
                p = lab_parallelogram(&rng, v[0], v[1], v[2], -0.1, 1.1);
            } else {
                p = dr_add(a, dr_scale(dr_sub(b, a), lab_uniform(&rng, 0.05, 0.95)));
            }
            if (aimed_ray(&rng, &geoms[i], p, 1, &ray)) add_case(&cases[i], &geoms[i], &ray);
        }
    }
    lab_sweep_point(L, LAB_TRIANGLE, build_soup, geoms, sizeof *geoms, cases, ngeoms, "speed_accuracy", "triangle",
                    "translation", 1e2, t);
    lab_tallies_free(t);
    for (i = 0; i < ngeoms; i++) lab_cases_free(&cases[i]);
}

/* ------------------------------------------------------------------- F2 */

/* k triangles around an apex, the ring at jittered angles and heights. */
static void fan(lab_rng *rng, int k, double translation, soup *g, durer_vec3 *apex)
{
    double rot[9], h[MAX_TRIS];
    durer_vec3 shift = dr_scale(lab_unit_vector(rng), translation), ring[MAX_TRIS];
    int i;
    lab_rotation(rng, rot);
    *apex = place(rot, shift, 1, dr_v3(0, 0, 0));
    for (i = 0; i < k; i++) {
        double a = 2 * LAB_PI * (i + lab_uniform(rng, -0.25, 0.25)) / k;
        h[i] = lab_uniform(rng, -0.2, 0.2);
        ring[i] = place(rot, shift, 1, dr_v3(cos(a), sin(a), h[i]));
    }
    g->n = k;
    for (i = 0; i < k; i++) {
        g->v[i][0] = *apex;
        g->v[i][1] = ring[i];
        g->v[i][2] = ring[(i + 1) % k];
    }
}

void lab_f2_vertex_fans(lab *L)
{
    static const double translations[] = {0, 1e3, 1e6};
    const int ngeoms = L->quick ? 3 : 12;
    const size_t rays = LAB_RAYS(L, 40, 200);
    lab_rng rng = lab_seed(0xF2);
    crack_totals tot = {{0}, {0}};
    soup geoms[MAX_GEOMS];
    lab_cases cases[MAX_GEOMS] = {{0}};
    size_t ti;
    int k, i;
    for (ti = 0; ti < sizeof translations / sizeof *translations; ti++)
        for (k = 3; k <= 12; k++) {
            char variant[32];
            for (i = 0; i < ngeoms; i++) {
                durer_vec3 apex;
                size_t r;
                fan(&rng, k, translations[ti], &geoms[i], &apex);
                lab_cases_clear(&cases[i]);
                for (r = 0; r < rays; r++) {
                    durer_ray ray;
                    if (aimed_ray(&rng, &geoms[i], apex, 1, &ray)) add_case(&cases[i], &geoms[i], &ray);
                }
            }
            snprintf(variant, sizeof variant, "translation=%g", translations[ti]);
            crack_point(L, "f2_vertex_fans", variant, "triangles", k, geoms, cases, ngeoms, &tot);
            report_watertight(L, geoms, cases, ngeoms);
        }
    for (i = 0; i < ngeoms; i++) lab_cases_free(&cases[i]);
    crack_assertions(L, "F2", &tot, "vertex fans");
}
