/* f_spheres.c -- F5: a small sphere far away (distance/radius 10..1e8), a
 * huge sphere close by (an eye one unit above a sphere of radius up to 1e8),
 * and a sphere with its eye translated far from the origin (up to 1e12).
 *
 * Each ray's line passes at distance h from the centre: the silhouette band
 * is h = r (1 +- 0.1) (or +- a tenth of the eye's height above the sphere,
 * if that is less), where hit or miss is the question; the core is
 * h < 0.9 r, where t is.  The stable form's t error in
 * the core of the far sweep is bounded (SPHERE_ULP_BOUND, derived in
 * docs/accuracy.md) and asserted for the default; the textbook form in float
 * must still fail the band at distance/radius 1e3 (published: ~41%). */
#include "lab.h"

#include <math.h>

/* First-order rounding-error bound of the stable near root c/q in the far
 * core (eye >= 2r from the centre, line within 0.9 r of it), in units u of
 * 2^-53 (docs/accuracy.md): c = f.f - r^2 <= 5.3u (it cancels by at most
 * 4/3); q = -(b + sign(b) |d| sqrt(delta)): b <= 3.4u, and the perpendicular
 * f - (f.d^)d^, off by <= 7u|f|, puts <= 7u h / sqrt(r^2 - h^2) <= 14.4u into
 * q; the division 1u: <= 25u, and an error of e*u is below e ulps.  Asserted
 * with margin. */
#define SPHERE_ULP_BOUND 32

#define GEOMS 8

typedef enum band { CORE, SILHOUETTE } band;

/* A ray from the eye whose line passes at distance h from the centre: h
 * < 0.9 r in the core, r (1 +- band) in the silhouette band, where band is
 * a tenth of the radius or of the eye's height above the sphere if smaller. */
static durer_ray aimed(lab_rng *rng, durer_vec3 eye, durer_vec3 centre, double r, band b)
{
    durer_vec3 to = dr_sub(centre, eye), view = dr_normalize(to), u, w, across;
    double dist = dr_length(to), width = 0.1 * fmin(r, dist - r), a = lab_uniform(rng, 0, 2 * LAB_PI), h;
    h = b == CORE ? 0.9 * r * sqrt(lab_uniform(rng, 0, 1)) : r + width * lab_uniform(rng, -1, 1);
    lab_frame(view, &u, &w);
    across = dr_add(dr_scale(u, cos(a)), dr_scale(w, sin(a)));
    return lab_ray(eye, dr_add(dr_scale(view, sqrt(dist * dist - h * h)), dr_scale(across, h)));
}

typedef enum sweep { FAR, HUGE_CLOSE, TRANSLATED } sweep;

/* The eye and sphere of one geometry at sweep value x. */
static void place(lab_rng *rng, sweep kind, double x, durer_vec3 *eye, lab_shape *g)
{
    durer_vec3 dir = lab_unit_vector(rng);
    g->type = DURER_OBJECT_SPHERE;
    switch (kind) {
    case FAR: /* eye at the origin, radius 1, distance x */
        *eye = dr_v3(0, 0, 0);
        g->r = 1;
        g->v[0] = dr_scale(dir, x);
        break;
    case HUGE_CLOSE: /* radius x, the eye one unit above its surface */
        g->r = x;
        g->v[0] = lab_vector(rng, 0, x);
        *eye = dr_add(g->v[0], dr_scale(dir, x + 1));
        break;
    default: /* radius 1 at distance 10, both moved by x */
        *eye = dr_scale(lab_unit_vector(rng), x);
        g->r = 1;
        g->v[0] = dr_add(*eye, dr_scale(dir, 10));
        break;
    }
}

/* The geometries and cases (core and silhouette) of one sweep point. */
static void make_point(lab_rng *rng, sweep kind, double x, size_t rays, int ngeoms, lab_shape *geoms,
                       lab_cases cases[2][GEOMS])
{
    int i, b;
    for (i = 0; i < ngeoms; i++) {
        durer_vec3 eye;
        size_t k;
        place(rng, kind, x, &eye, &geoms[i]);
        for (b = 0; b < 2; b++)
            for (k = 0; k < rays; k++) {
                durer_ray ray = aimed(rng, eye, geoms[i].v[0], geoms[i].r, (band)b);
                or_answer want = or_sphere(&ray, geoms[i].v[0], geoms[i].r);
                lab_cases_add(&cases[b][i], &ray, &want);
            }
    }
}

static void free_point(int ngeoms, lab_cases cases[2][GEOMS])
{
    int i, b;
    for (b = 0; b < 2; b++)
        for (i = 0; i < ngeoms; i++) lab_cases_free(&cases[b][i]);
}

static void run_point(lab *L, lab_rng *rng, sweep kind, double x, size_t rays, lab_tally core[LAB_MAX_METHODS],
                      lab_tally sil[LAB_MAX_METHODS])
{
    static const char *const names[][2] = {{"far core", "far silhouette"},
                                           {"huge close core", "huge close silhouette"},
                                           {"translated core", "translated silhouette"}};
    static const char *const params[] = {"distance/radius", "radius (eye 1 above)", "translation"};
    lab_shape geoms[GEOMS];
    lab_cases cases[2][GEOMS] = {{{0}}};
    int ngeoms = L->quick ? 3 : GEOMS;
    make_point(rng, kind, x, rays, ngeoms, geoms, cases);
    lab_sweep_point(L, LAB_SPHERE, lab_build_shape, geoms, sizeof *geoms, cases[CORE], ngeoms, "f5_spheres",
                    names[kind][0], params[kind], x, core);
    lab_sweep_point(L, LAB_SPHERE, lab_build_shape, geoms, sizeof *geoms, cases[SILHOUETTE], ngeoms, "f5_spheres",
                    names[kind][1], params[kind], x, sil);
    free_point(ngeoms, cases);
}

/* Speed chart: the far sweep at distance/radius 1e3, core and band together. */
void lab_speed_spheres(lab *L)
{
    lab_shape geoms[GEOMS];
    lab_cases cases[2][GEOMS] = {{{0}}};
    lab_tally t[LAB_MAX_METHODS];
    lab_rng rng = lab_seed(0x5F5);
    int i;
    make_point(&rng, FAR, 1e3, 1000, GEOMS, geoms, cases);
    for (i = 0; i < GEOMS; i++) lab_cases_append(&cases[CORE][i], &cases[SILHOUETTE][i]);
    lab_sweep_point(L, LAB_SPHERE, lab_build_shape, geoms, sizeof *geoms, cases[CORE], GEOMS, "speed_accuracy",
                    "sphere", "distance/radius", 1e3, t);
    lab_tallies_free(t);
    free_point(GEOMS, cases);
}

/* Index of the method with this name and precision. */
static size_t method_index(const char *name, int prec)
{
    const lab_method *m;
    size_t n = lab_methods(LAB_SPHERE, &m), k;
    for (k = 0; k < n; k++)
        if (m[k].prec == prec && m[k].name[0] == name[0]) return k;
    return 0;
}

void lab_f5_spheres(lab *L)
{
    const size_t rays = LAB_RAYS(L, 300, 1500);
    const size_t def = method_index("stable", DURER_PRECISION_DOUBLE);
    const size_t textbook_f = method_index("textbook", DURER_PRECISION_FLOAT);
    lab_rng rng = lab_seed(0xF5);
    lab_tally core[LAB_MAX_METHODS], sil[LAB_MAX_METHODS];
    double worst = 0, baseline = -1;
    long judged = 0;
    int e;
    for (e = 1; e <= 8; e++) {
        double u;
        run_point(L, &rng, FAR, pow(10, e), rays, core, sil);
        u = core[def].worst_ulps;
        if (u > worst) worst = u;
        if (u > SPHERE_ULP_BOUND) lab_print_worst(L, "F5 stable/double over the bound", &core[def]);
        judged += (long)core[def].ulps.n;
        if (e == 3)
            baseline = (double)sil[textbook_f].wrong / (double)(sil[textbook_f].rays - sil[textbook_f].boundary);
        lab_tallies_free(core);
        lab_tallies_free(sil);
    }
    for (e = 0; e <= 8; e += L->quick ? 4 : 1) {
        run_point(L, &rng, HUGE_CLOSE, pow(10, e), rays, core, sil);
        lab_tallies_free(core);
        lab_tallies_free(sil);
    }
    for (e = 0; e <= 12; e += L->quick ? 4 : 1) {
        run_point(L, &rng, TRANSLATED, pow(10, e), rays, core, sil);
        lab_tallies_free(core);
        lab_tallies_free(sil);
    }
    lab_check(
        L, worst <= SPHERE_ULP_BOUND && judged > 0,
        "F5 stable/double (default): t within %d ulps in the core, distance/radius 10..1e8 (max %g over %ld hits)",
        SPHERE_ULP_BOUND, worst, judged);
    lab_check(L, baseline >= 0.10,
              "F5 baseline still caught: textbook/float misclassifies the silhouette band at distance/radius 1e3 "
              "(%.1f%%, >= 10%%)",
              100 * baseline);
}
