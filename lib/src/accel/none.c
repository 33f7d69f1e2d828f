/* none.c -- no structure: a loop over a group's members, each culled by
 * its bounding box first (the lecture's bounding volumes), unless it culls
 * itself.  The box test is dr_slab_meets (slab.h): conservative
 * (it allows for the slab arithmetic and for the kernels' own error) and
 * cheap, so a member is culled only when the ray surely misses its box. */
#include "accel/accel.h"
#include "cast.h"
#include "scene.h"
#include "accel/bvh/box_ray.h"

static durer_status none_build(durer_scene *s, dr_group *g)
{
    (void)s;
    g->accel = NULL;
    return DURER_OK;
}

/* A mesh with a structure of its own tests its bounds first, more cheaply
 * and conservatively (dr_mesh_accel_intersect): no second box test. */
static int culls_itself(const durer_scene *s, const durer_member *m)
{
    return m->kind == DURER_MEMBER_OBJECT && s->objects[m->id].type == DURER_OBJECT_MESH &&
           s->objects[m->id].u.mesh.accel != NULL;
}

static int none_intersect(const durer_scene *s, const dr_group *g, const dr_ray *r, double tmin, double tmax, dr_hit *h,
                          int any)
{
    dr_slab_ray sr;
    size_t k;
    int found = 0, ready = 0;
    for (k = 0; k < g->count; k++) {
        dr_hit tmp;
        if (!culls_itself(s, &g->members[k])) {
            if (!ready) dr_slab_ray_setup(&sr, r, g->magnitude); /* not for a lone mesh */
            ready = 1;
            if (!dr_slab_meets(&sr, &g->member_bounds[k], tmin, tmax)) continue;
        }
        tmp = *h;
        if (dr_member_intersect(s, &g->members[k], r, tmin, tmax, &tmp, any)) {
            *h = tmp;
            tmax = tmp.t; /* later members must be strictly closer: ties keep the first */
            found = 1;
            if (any) break;
        }
    }
    return found;
}

/* ------------------------------------------------------------- bundles */

/* Bounds, per axis, of a bundle's slab values (dr_slab_ray_setup) over
 * its rays: the near- and far-plane origins o +- slack and 1/d.  They are
 * made from the rays' own o, slack and 1/d with the set-up's operations,
 * and rounding is monotone, so every ray's values lie within them; and a
 * box's near value (b - on) 1/d - tiny of every ray is at least the least
 * of the four products of the bounds of b - on and of 1/d (less tiny), its
 * far value at most the greatest.  When even those leave [least tmin,
 * greatest tmax] empty, every ray's own test (dr_slab_meets) culls the
 * box, so the rays' own set-ups wait until some box is not culled. */
typedef struct slab_bundle {
    size_t near[3], far[3]; /* shared by every ray, or `usable` is 0 */
    double on_lo[3], on_hi[3], of_lo[3], of_hi[3], inv_lo[3], inv_hi[3];
    int usable;
} slab_bundle;

static double min2(double a, double b) { return a < b ? a : b; }
static double max2(double a, double b) { return a > b ? a : b; }

/* The slack dr_slab_ray_setup gives ray r, by the same operations. */
static double slab_slack(const dr_ray *r, double magnitude)
{
    double ax = fabs(r->o.x), ay = fabs(r->o.y), az = fabs(r->o.z), om = ax > ay ? ax : ay;
    om = om > az ? om : az;
    return DR_SLAB_SLACK * (om + magnitude) + DBL_MIN;
}

/* 1/d of a finite d is never 0 nor NaN; it is infinite for d = 0, and for
 * a subnormal d, whose slab the set-up makes NaN. */
static int slab_bundle_axis_usable(const slab_bundle *b, const dr_ray *r, int n, int k)
{
    int i;
    if ((b->inv_lo[k] < 0) != (b->inv_hi[k] < 0)) return 0;            /* signs unlike */
    if (min2(fabs(b->inv_lo[k]), fabs(b->inv_hi[k])) < DBL_MIN) return 0; /* a NaN slab */
    if (!isinf(b->inv_lo[k]) && !isinf(b->inv_hi[k])) return 1;
    for (i = 0; i < n; i++) {
        double inv = k == 0 ? r[i].inv_d.x : k == 1 ? r[i].inv_d.y : r[i].inv_d.z;
        double d = k == 0 ? r[i].d.x : k == 1 ? r[i].d.y : r[i].d.z;
        if (isinf(inv) && d != 0) return 0; /* a NaN slab */
    }
    return 1;
}

static void slab_bundle_setup(slab_bundle *b, const dr_ray *r, int n, double magnitude)
{
    double s_lo = INFINITY, s_hi = -INFINITY, o_lo[3], o_hi[3];
    int i, k;
    for (k = 0; k < 3; k++) {
        o_lo[k] = b->inv_lo[k] = INFINITY;
        o_hi[k] = b->inv_hi[k] = -INFINITY;
    }
    for (i = 0; i < n; i++) {
        const double o[3] = {r[i].o.x, r[i].o.y, r[i].o.z}, inv[3] = {r[i].inv_d.x, r[i].inv_d.y, r[i].inv_d.z};
        double sl = slab_slack(&r[i], magnitude);
        s_lo = min2(s_lo, sl);
        s_hi = max2(s_hi, sl);
        for (k = 0; k < 3; k++) {
            o_lo[k] = min2(o_lo[k], o[k]);
            o_hi[k] = max2(o_hi[k], o[k]);
            b->inv_lo[k] = min2(b->inv_lo[k], inv[k]);
            b->inv_hi[k] = max2(b->inv_hi[k], inv[k]);
        }
    }
    b->usable = 1;
    for (k = 0; k < 3; k++) {
        int neg = b->inv_hi[k] < 0;
        if (!slab_bundle_axis_usable(b, r, n, k)) b->usable = 0;
        b->near[k] = (size_t)k + 3 * (size_t)neg;
        b->far[k] = (size_t)k + 3 - 3 * (size_t)neg;
        /* on = o + slack toward the far side, of = o - it (o + -slack is o - slack exactly) */
        if (neg) {
            b->on_lo[k] = o_lo[k] - s_hi;
            b->on_hi[k] = o_hi[k] - s_lo;
            b->of_lo[k] = o_lo[k] + s_lo;
            b->of_hi[k] = o_hi[k] + s_hi;
        } else {
            b->on_lo[k] = o_lo[k] + s_lo;
            b->on_hi[k] = o_hi[k] + s_hi;
            b->of_lo[k] = o_lo[k] - s_hi;
            b->of_hi[k] = o_hi[k] - s_lo;
        }
    }
}

/* The least and the greatest of x y over x in [x0, x1], y in [y0, y1],
 * each product rounded; NaN when a product is. */
static double least_product(double x0, double x1, double y0, double y1)
{
    double a = x0 * y0, b = x0 * y1, c = x1 * y0, d = x1 * y1;
    if (isnan(a + b + c + d)) return NAN;
    return min2(min2(a, b), min2(c, d));
}
static double greatest_product(double x0, double x1, double y0, double y1)
{
    double a = x0 * y0, b = x0 * y1, c = x1 * y0, d = x1 * y1;
    if (isnan(a + b + c + d)) return NAN;
    return max2(max2(a, b), max2(c, d));
}

/* 1 when every ray of the bundle surely misses the box within its own
 * [tmin, tmax] (within [lo, hi], their least and greatest). */
static int slab_bundle_misses(const slab_bundle *b, const durer_box *box, double lo, double hi)
{
    const double *v = (const double *)(const void *)box;
    int k;
    for (k = 0; k < 3; k++) {
        double a = least_product(v[b->near[k]] - b->on_hi[k], v[b->near[k]] - b->on_lo[k], b->inv_lo[k], b->inv_hi[k]);
        double c = greatest_product(v[b->far[k]] - b->of_hi[k], v[b->far[k]] - b->of_lo[k], b->inv_lo[k], b->inv_hi[k]);
        if (!isnan(a)) lo = max2(lo, a - DR_SLAB_TINY);
        if (!isnan(c)) hi = min2(hi, c + DR_SLAB_TINY);
    }
    return !(lo <= hi);
}

void dr_none_bundle(const durer_scene *s, const dr_group *g, int n, const dr_ray *r, const double *tmin, double *tmax,
                    dr_hit *h, int *found)
{
    dr_slab_ray sr[DR_BUNDLE_MAX];
    slab_bundle b;
    size_t k;
    double lo = INFINITY, hi = -INFINITY;
    int i, ready = 0, bounded = 0;
    for (i = 0; i < n; i++) {
        found[i] = 0;
        lo = min2(lo, tmin[i]);
    }
    for (k = 0; k < g->count; k++) {
        const durer_member *m = &g->members[k];
        int boxed = !culls_itself(s, m);
        if (boxed) {
            if (!bounded) slab_bundle_setup(&b, r, n, g->magnitude);
            bounded = 1;
            for (hi = -INFINITY, i = 0; i < n; i++) hi = max2(hi, tmax[i]);
            if (b.usable && slab_bundle_misses(&b, &g->member_bounds[k], lo, hi)) continue;
            if (!ready)
                for (i = 0; i < n; i++) dr_slab_ray_setup(&sr[i], &r[i], g->magnitude);
            ready = 1;
        }
        for (i = 0; i < n; i++) { /* none_intersect's steps, ray by ray */
            dr_hit tmp;
            if (boxed && !dr_slab_meets(&sr[i], &g->member_bounds[k], tmin[i], tmax[i])) continue;
            tmp = h[i];
            if (dr_member_intersect(s, m, &r[i], tmin[i], tmax[i], &tmp, 0)) {
                h[i] = tmp;
                tmax[i] = tmp.t;
                found[i] = 1;
            }
        }
    }
}

static void none_release(durer_scene *s, dr_group *g)
{
    (void)s;
    g->accel = NULL;
}

const dr_accel_ops dr_accel_none_ops = {none_build, none_intersect, none_release};
