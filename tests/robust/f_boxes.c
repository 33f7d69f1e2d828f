/* f_boxes.c -- F7, IEEE special rays on boxes: direction components +-0,
 * subnormal or huge; origins on slab planes, edges and corners (each
 * coordinate below, on, between or above the slabs, so rays also run inside
 * faces).  Every combination is cast.
 *
 * The closed-box rule (docs/accuracy.md): a ray hits where it first enters
 * the closed box after tmin, or, from inside or from the boundary going in,
 * where it leaves; touching an edge or corner is a hit.  The robust slabs
 * must give no NaN and no wrong answer: hit or miss as the oracle, t within
 * 2 ulps (1/d is rounded before the multiply), and the outward normal of a
 * slab that gives that t.  Rays whose exact t overflows double are only
 * checked for NaNs (no double t can be right).  The lecture's slabs are the baseline that must
 * fail. */
#include "lab.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

static const double components[] = {0.0, -0.0, 0x1p-1074, -0x1.8p-1030, 1, -1, 0.75, 1e300, -DBL_MAX};
#define NCOMP (sizeof components / sizeof *components)

enum { DIR_NORMAL, DIR_ZERO, DIR_HUGE, DIR_SUBNORMAL, DIR_KINDS };
static const char *const dir_names[DIR_KINDS] = {"normal", "zero", "huge", "subnormal"};

/* The most special kind of component in d. */
static int dir_kind(durer_vec3 d)
{
    int k, kind = DIR_NORMAL;
    for (k = 0; k < 3; k++) {
        double c = fabs(dr_axis(d, k)), kk;
        kk = c == 0 ? DIR_ZERO : (c < DBL_MIN ? DIR_SUBNORMAL : (c > 1e100 ? DIR_HUGE : DIR_NORMAL));
        if (kk > kind) kind = (int)kk;
    }
    return kind;
}

static int lowest_axis(int axes) { return (axes & 1) ? 0 : ((axes & 2) ? 1 : 2); }

/* The normal is the outward unit normal of a slab that gives the exact t. */
static int right_normal(const lab_case *c, durer_vec3 n)
{
    int a = n.x != 0 ? 0 : (n.y != 0 ? 1 : 2), lo = lowest_axis(c->want.axes);
    int entering = (dr_axis(c->want.normal, lo) > 0) != (dr_axis(c->ray.direction, lo) > 0);
    double d = dr_axis(c->ray.direction, a);
    int outward_positive = entering ? d < 0 : d > 0;
    if (!(c->want.axes & (1 << a)) || fabs(dr_axis(n, a)) != 1) return 0;
    if (dr_length(n) != 1) return 0;
    return (dr_axis(n, a) > 0) == outward_positive;
}

static int wrong_answer(const lab_case *c, int got, const durer_hit *h)
{
    int want_hit = c->want.hit == 1;
    if (want_hit && isinf(c->want.t)) return 0;
    if (got < 0 || (got == DURER_HIT) != want_hit) return 1;
    if (!want_hit) return 0;
    return !(lab_ulps(h->t, c->want.t) <= 2) || !right_normal(c, h->normal);
}

typedef struct box_rays {
    lab_cases cases;
    int *kind, *on_planes; /* per case */
} box_rays;

static void make_rays(lab_shape *box, box_rays *rays, long *unrepresentable)
{
    double coords[3][5];
    size_t n = 0, cap = 125 * NCOMP * NCOMP * NCOMP;
    int k, i;
    rays->kind = (int *)calloc(cap, sizeof(int));
    rays->on_planes = (int *)calloc(cap, sizeof(int));
    if (!rays->kind || !rays->on_planes) lab_fatal("out of memory");
    for (k = 0; k < 3; k++) {
        double lo = dr_axis(box->v[0], k), hi = dr_axis(box->v[1], k);
        coords[k][0] = lo - 1, coords[k][1] = lo, coords[k][2] = (lo + hi) / 2, coords[k][3] = hi,
        coords[k][4] = hi + 1;
    }
    for (i = 0; i < 125; i++) {
        durer_vec3 o = dr_v3(coords[0][i % 5], coords[1][i / 5 % 5], coords[2][i / 25]);
        int planes = (i % 5 == 1 || i % 5 == 3) + (i / 5 % 5 == 1 || i / 5 % 5 == 3) + (i / 25 == 1 || i / 25 == 3);
        size_t a, b, c;
        for (a = 0; a < NCOMP; a++)
            for (b = 0; b < NCOMP; b++)
                for (c = 0; c < NCOMP; c++) {
                    durer_vec3 d = dr_v3(components[a], components[b], components[c]);
                    durer_ray ray;
                    or_answer want;
                    if (d.x == 0 && d.y == 0 && d.z == 0) continue;
                    ray = lab_ray(o, d);
                    want = or_box(&ray, box->v[0], box->v[1]);
                    if (want.hit == 1 && isinf(want.t)) { /* cast for NaNs, not judged */
                        (*unrepresentable)++;
                        want.boundary = 1;
                    }
                    lab_cases_add(&rays->cases, &ray, &want);
                    rays->kind[n] = dir_kind(d);
                    rays->on_planes[n] = planes;
                    n++;
                }
    }
}

void lab_f7_box_specials(lab *L)
{
    lab_shape box;
    box_rays rays = {{0}, NULL, NULL};
    const lab_method *methods;
    size_t nm = lab_methods(LAB_BOX, &methods), m, k;
    long unrepresentable = 0;
    box.type = DURER_OBJECT_BOX;
    box.v[0] = dr_v3(-1, -2, 0.25);
    box.v[1] = dr_v3(1, 0.5, 3);
    box.r = 0;
    make_rays(&box, &rays, &unrepresentable);
    for (m = 0; m < nm; m++) {
        lab_tally t[DIR_KINDS][4];
        durer_scene *s = lab_scene(&methods[m]);
        long wrong = 0, nan0 = L->nan_hits;
        int a, b, shown = 0;
        for (a = 0; a < DIR_KINDS; a++)
            for (b = 0; b < 4; b++) lab_tally_init(&t[a][b]);
        lab_build_shape(s, &box);
        lab_commit(s);
        for (k = 0; k < rays.cases.n; k++) {
            const lab_case *c = &rays.cases.v[k];
            durer_hit h;
            int got = durer_cast(s, &c->ray, &h);
            lab_tally_cast(&t[rays.kind[k]][rays.on_planes[k]], &methods[m], c, got, &h);
            if (got == DURER_HIT && !(isfinite(h.t) && dr_finite3(h.normal))) L->nan_hits++;
            if (!wrong_answer(c, got, &h)) continue;
            wrong++;
            if (methods[m].is_default && shown++ < 50)
                lab_note(L, "F7 %s wrong: durer %s t %a normal %s, exact %s t %a axes %d; box %s %s; %s",
                         lab_label(&methods[m]), got == DURER_HIT ? "hit" : "miss", h.t, lab_hex(h.normal),
                         c->want.hit == 1 ? "hit" : "miss", c->want.t, c->want.axes, lab_hex(box.v[0]),
                         lab_hex(box.v[1]), lab_hex_ray(&c->ray));
        }
        for (a = 0; a < DIR_KINDS; a++)
            for (b = 0; b < 4; b++) {
                lab_row(L, "f7_box_specials", dir_names[a], &methods[m], "origin coordinates on slab planes", b,
                        &t[a][b]);
                lab_tally_free(&t[a][b]);
            }
        durer_scene_free(s);
        if (methods[m].is_default) {
            lab_check(L, wrong == 0, "F7 %s: 0 wrong answers under the closed-box rule (%ld of %lu rays wrong)",
                      lab_label(&methods[m]), wrong, (unsigned long)rays.cases.n);
            lab_check(L, L->nan_hits == nan0, "F7 %s: 0 NaN (%ld)", lab_label(&methods[m]), L->nan_hits - nan0);
        } else {
            lab_check(L, wrong > 0, "F7 baseline still caught: %s gives wrong answers (%ld of %lu rays)",
                      lab_label(&methods[m]), wrong, (unsigned long)rays.cases.n);
        }
    }
    lab_note(L, "F7: %ld rays only checked for NaN: their exact t overflows double", unrepresentable);
    lab_cases_free(&rays.cases);
    free(rays.kind);
    free(rays.on_planes);
}

/* Speed chart: F7's special rays and as many random rays through the box's
 * neighbourhood (the common case, about half of them hits). */
void lab_speed_boxes(lab *L)
{
    lab_shape box;
    box_rays rays = {{0}, NULL, NULL};
    lab_tally t[LAB_MAX_METHODS];
    lab_rng rng = lab_seed(0x5F7);
    long unrepresentable = 0;
    size_t k, n;
    box.type = DURER_OBJECT_BOX;
    box.v[0] = dr_v3(-1, -2, 0.25);
    box.v[1] = dr_v3(1, 0.5, 3);
    box.r = 0;
    make_rays(&box, &rays, &unrepresentable);
    for (k = 0, n = rays.cases.n; k < n; k++) {
        durer_vec3 o = dr_scale(lab_unit_vector(&rng), 8);
        durer_vec3 target = lab_box_point(&rng, dr_v3(-1.5, -2.5, 0), dr_v3(1.5, 1, 3.5));
        durer_ray ray = lab_ray(o, dr_sub(target, o));
        or_answer want = or_box(&ray, box.v[0], box.v[1]);
        lab_cases_add(&rays.cases, &ray, &want);
    }
    lab_sweep_point(L, LAB_BOX, lab_build_shape, &box, sizeof box, &rays.cases, 1, "speed_accuracy", "box",
                    "special and random rays", 0, t);
    lab_tallies_free(t);
    lab_cases_free(&rays.cases);
    free(rays.kind);
    free(rays.on_planes);
}
