/* f_polygons.c -- F12, polygons: convex n-gons (jittered angles) and concave
 * stars (alternating radii 1 and 0.45), n = 3..12, in planes z = a x + b y + c
 * with dyadic a, b and the vertices on a 2^-12 grid, so the vertices are
 * exactly coplanar and the oracle can judge (the axes are permuted so every
 * axis gets dropped).  Rays go through vertices, through points of edges,
 * and through random points of the polygon's square.
 *
 * Asserted: no ray through a point farther than 1e-6 of the size from every
 * edge is misclassified (the even-odd test is exact there up to rounding
 * far smaller), and the concave set has teeth: rays through the notches,
 * inside the convex hull but outside the polygon, where a convex-only test
 * would say hit. */
#include "lab.h"

#include <math.h>

#define MAXV 12
#define GEOMS 6
#define GRID 4096.0

typedef struct poly {
    durer_vec3 v[MAXV];
    double x[MAXV], y[MAXV]; /* in-plane coordinates */
    int n, concave, axes[3];
    double a, b, c;
} poly;

static void build_poly(durer_scene *s, const void *ctx)
{
    const poly *p = (const poly *)ctx;
    lab_must(s, durer_scene_add_polygon(s, DURER_ROOT_GROUP, p->v, (size_t)p->n, DURER_DEFAULT_MATERIAL, NULL),
             "add polygon");
}

static double snap(double x) { return floor(x * GRID + 0.5) / GRID; }

/* The plane point of in-plane (x, y), axes permuted. */
static durer_vec3 lift(const poly *p, double x, double y)
{
    double c[3];
    c[p->axes[0]] = x;
    c[p->axes[1]] = y;
    c[p->axes[2]] = p->a * x + p->b * y + p->c;
    return dr_v3(c[0], c[1], c[2]);
}

static void make_poly(lab_rng *rng, int n, int concave, poly *p)
{
    static const double slopes[] = {0, 0.25, -0.375};
    int i, first = (int)lab_uniform(rng, 0, 3);
    p->n = n;
    p->concave = concave;
    p->a = slopes[(int)lab_uniform(rng, 0, 3)];
    p->b = slopes[(int)lab_uniform(rng, 0, 3)];
    p->c = 0.5;
    p->axes[0] = first, p->axes[1] = (first + 1) % 3, p->axes[2] = (first + 2) % 3;
    for (i = 0; i < n; i++) {
        double ang = 2 * LAB_PI * (i + (concave ? 0 : lab_uniform(rng, -0.2, 0.2))) / n;
        double r = concave && (i & 1) ? 0.45 : 1;
        p->x[i] = snap(r * cos(ang));
        p->y[i] = snap(r * sin(ang));
        p->v[i] = lift(p, p->x[i], p->y[i]);
    }
}

/* Distance in the plane's (x, y) from a point to the polygon's edges. */
static double edge_distance(const poly *p, double x, double y)
{
    double best = INFINITY;
    int i;
    for (i = 0; i < p->n; i++) {
        int j = (i + 1) % p->n;
        double ex = p->x[j] - p->x[i], ey = p->y[j] - p->y[i], px = x - p->x[i], py = y - p->y[i];
        double u = fmax(0, fmin(1, (px * ex + py * ey) / (ex * ex + ey * ey)));
        double dx = px - u * ex, dy = py - u * ey, d = sqrt(dx * dx + dy * dy);
        if (d < best) best = d;
    }
    return best;
}

static void print_poly(lab *L, const poly *p)
{
    int i;
    lab_note(L, "  polygon of %d vertices:", p->n);
    for (i = 0; i < p->n; i++) lab_note(L, "    %s", lab_hex(p->v[i]));
}

enum { AT_VERTEX, ON_EDGE, DEEP, KINDS };
static const char *const kind_names[KINDS] = {"vertex", "edge", "deep"};

static durer_ray toward(lab_rng *rng, const poly *p, durer_vec3 target)
{
    durer_vec3 n = dr_normalize(dr_cross(dr_sub(p->v[1], p->v[0]), dr_sub(p->v[2], p->v[0]))), dir, o;
    do dir = lab_unit_vector(rng);
    while (fabs(dr_dot(dir, n)) < 0.3);
    o = dr_add(target, dr_scale(dir, lab_uniform(rng, 1, 3)));
    return lab_ray(o, dr_sub(target, o));
}

typedef struct poly_totals {
    long deep_wrong, deep_rays, notch_rays, skipped;
} poly_totals;

static void run_point(lab *L, lab_rng *rng, int n, int concave, size_t rays, poly_totals *tot)
{
    poly geoms[GEOMS];
    lab_cases cases[KINDS][GEOMS] = {{{0}}};
    int ngeoms = L->quick ? 2 : GEOMS, i, kind;
    char variant[32];
    for (i = 0; i < ngeoms; i++) {
        poly *p = &geoms[i];
        size_t k;
        make_poly(rng, n, concave, p);
        for (kind = 0; kind < KINDS; kind++)
            for (k = 0; k < rays; k++) {
                int e = (int)lab_uniform(rng, 0, n), f = (e + 1) % n;
                double x = p->x[e], y = p->y[e];
                durer_ray ray;
                or_answer want;
                if (kind == ON_EDGE) {
                    double u = lab_uniform(rng, 0, 1);
                    x += u * (p->x[f] - p->x[e]);
                    y += u * (p->y[f] - p->y[e]);
                } else if (kind == DEEP) {
                    do x = lab_uniform(rng, -1.05, 1.05), y = lab_uniform(rng, -1.05, 1.05);
                    while (edge_distance(p, x, y) < 1e-6 * 2);
                }
                ray = toward(rng, p, lift(p, x, y));
                want = or_polygon(&ray, p->v, (size_t)p->n);
                if (want.hit < 0) {
                    tot->skipped++;
                    continue;
                }
                lab_cases_add(&cases[kind][i], &ray, &want);
                if (kind == DEEP && concave && want.hit == 0 && hypot(x, y) < cos(2 * LAB_PI / n)) tot->notch_rays++;
            }
    }
    for (kind = 0; kind < KINDS; kind++) {
        lab_tally t[LAB_MAX_METHODS];
        snprintf(variant, sizeof variant, "%s %s", concave ? "concave" : "convex", kind_names[kind]);
        L->print_wrong = kind == DEEP; /* asserted: each failure in hex, with its polygon below */
        lab_sweep_point(L, LAB_POLYGON, build_poly, geoms, sizeof *geoms, cases[kind], ngeoms, "f12_polygons", variant,
                        "vertices", n, t);
        L->print_wrong = 0;
        if (kind == DEEP && t[0].wrong)
            for (i = 0; i < ngeoms; i++) print_poly(L, &geoms[i]);
        if (kind == DEEP) {
            tot->deep_wrong += t[0].wrong;
            tot->deep_rays += t[0].rays;
        }
        lab_tallies_free(t);
        for (i = 0; i < ngeoms; i++) lab_cases_free(&cases[kind][i]);
    }
}

void lab_f12_polygons(lab *L)
{
    const size_t rays = LAB_RAYS(L, 100, 500);
    lab_rng rng = lab_seed(0xF12);
    poly_totals tot = {0, 0, 0, 0};
    int n, concave;
    for (concave = 0; concave <= 1; concave++)
        for (n = concave ? 4 : 3; n <= MAXV; n += L->quick ? 3 : 1) run_point(L, &rng, n, concave, rays, &tot);
    lab_check(L, tot.deep_wrong == 0 && tot.deep_rays > 0,
              "F12 even-odd: 0 misclassified rays farther than 1e-6 from every edge (%ld of %ld)", tot.deep_wrong,
              tot.deep_rays);
    lab_check(L, tot.notch_rays * 100 >= tot.deep_rays / 2,
              "F12 concave set has teeth: %ld rays through notches inside the convex hull (a convex test says hit)",
              tot.notch_rays);
    if (tot.skipped) lab_note(L, "F12: %ld rays skipped, vertices not exactly coplanar", tot.skipped);
}
