/* grid.c -- uniform grid: build by counting sort of item references into
 * cells, walk by the 3D-DDA of Amanatides & Woo. */
#include "ray.h"
#include "memory.h"
#include "bounds.h"
#include "vec.h"
#include "accel/grid/grid.h"
#include "accel/slab.h"

#include <string.h>

/* Item boxes are widened by this fraction of the grid's largest extent when
 * they are put into cells, so that a hit near a cell face, whose t the walk
 * rounds, is in both cells (far above the walk's own rounding, ~1e-13). */
#define MARGIN 1e-7
#define MAILBOX 64 /* a power of two */

static int clamp_cell(double x, int res)
{
    if (!(x >= 0)) return 0; /* also NaN */
    if (x >= res - 1) return res - 1;
    return (int)x;
}

static void cell_range(const dr_grid *g, const durer_box *b, double margin, int lo[3], int hi[3])
{
    int k;
    for (k = 0; k < 3; k++) {
        lo[k] = clamp_cell(floor((dr_axis(b->min, k) - margin - g->lo[k]) * g->inv_cell[k]), g->res[k]);
        hi[k] = clamp_cell(floor((dr_axis(b->max, k) + margin - g->lo[k]) * g->inv_cell[k]), g->res[k]);
    }
}

/* The grid's own box, [lo, hi]. */
static durer_box grid_box(const dr_grid *g)
{
    durer_box b;
    b.min = dr_v3(g->lo[0], g->lo[1], g->lo[2]);
    b.max = dr_v3(g->hi[0], g->hi[1], g->hi[2]);
    return b;
}

/* Resolution: cubic cells of side h with lambda^3 N of them filling the box
 * (axes of zero extent are padded so the box has a volume). */
static void choose_resolution(dr_grid *g, const durer_box *bounds, size_t n)
{
    double ext[3], largest = 0, volume, h;
    int k;
    for (k = 0; k < 3; k++) {
        ext[k] = dr_axis(bounds->max, k) - dr_axis(bounds->min, k);
        if (ext[k] > largest) largest = ext[k];
    }
    if (largest <= 0) largest = 1;
    /* A flat axis (a planar scene) is padded to 1e-3 of the largest extent,
     * so that its cells have a width the walk can step through. */
    for (k = 0; k < 3; k++) {
        double pad = ext[k] < largest * 1e-3 ? (largest * 1e-3 - ext[k]) / 2 : 0;
        g->lo[k] = dr_axis(bounds->min, k) - pad - largest * MARGIN;
        g->hi[k] = dr_axis(bounds->max, k) + pad + largest * MARGIN;
        ext[k] = g->hi[k] - g->lo[k];
    }
    /* In units of the largest extent: the volume of a box of tiny (even
     * subnormal) extents would underflow to 0, and cells of side 0 would
     * make every axis DR_GRID_MAX_RES long (512^3 cells, 1 GiB, for one
     * CSG object whose bounds are a point). */
    largest = fmax(ext[0], fmax(ext[1], ext[2]));
    volume = largest > 0 ? (ext[0] / largest) * (ext[1] / largest) * (ext[2] / largest) : 1;
    h = cbrt(volume / (DR_GRID_LAMBDA * DR_GRID_LAMBDA * DR_GRID_LAMBDA * (double)n));
    for (k = 0; k < 3; k++) {
        double r = ceil(largest > 0 ? ext[k] / largest / h : 1);
        g->res[k] = !(r >= 1) ? 1 : (r > DR_GRID_MAX_RES ? DR_GRID_MAX_RES : (int)r); /* NaN: inf/inf */
        g->cell[k] = ext[k] / g->res[k];
        g->inv_cell[k] = g->res[k] / ext[k];
    }
    g->cells = (size_t)g->res[0] * (size_t)g->res[1] * (size_t)g->res[2];
}

/* References the items' boxes make at the grid's resolution (each box in
 * every cell it reaches), counted without walking the cells. */
static double count_refs(const dr_grid *g, const durer_box *boxes, size_t n, double margin)
{
    double total = 0;
    size_t i;
    int lo[3], hi[3];
    for (i = 0; i < n; i++) {
        cell_range(g, &boxes[i], margin, lo, hi);
        total += (double)(hi[0] - lo[0] + 1) * (double)(hi[1] - lo[1] + 1) * (double)(hi[2] - lo[2] + 1);
    }
    return total;
}

/* Halve every axis of more than one cell (the box stays the same). */
static void coarsen(dr_grid *g)
{
    int k;
    for (k = 0; k < 3; k++) {
        g->res[k] = (g->res[k] + 1) / 2;
        g->cell[k] = (g->hi[k] - g->lo[k]) / g->res[k];
        g->inv_cell[k] = g->res[k] / (g->hi[k] - g->lo[k]);
    }
    g->cells = (size_t)g->res[0] * (size_t)g->res[1] * (size_t)g->res[2];
}

durer_status dr_grid_build(durer_scene *s, const durer_box *boxes, size_t n, dr_grid *g)
{
    durer_box bounds = dr_box_empty();
    double margin;
    size_t i, total = 0;
    int lo[3], hi[3], x, y, z;
    memset(g, 0, sizeof *g);
    if (n == 0) return DURER_OK;
    for (i = 0; i < n; i++) dr_box_union(&bounds, &boxes[i]);
    choose_resolution(g, &bounds, n);
    margin = MARGIN * fmax(g->hi[0] - g->lo[0], fmax(g->hi[1] - g->lo[1], g->hi[2] - g->lo[2]));
    /* Items that overlap many cells (many copies of one large triangle, a
     * huge item among small ones) would put each in thousands of cells:
     * coarsen until the references fit DR_GRID_REFS_PER_ITEM per item plus
     * one per cell (one cell holds any n items in n references). */
    while (g->cells > 1 && count_refs(g, boxes, n, margin) > DR_GRID_REFS_PER_ITEM * (double)n + (double)g->cells)
        coarsen(g);
    g->items = n;
    g->margin = margin;
    {
        durer_box box = grid_box(g);
        g->magnitude = dr_box_magnitude(&box);
    }
    g->start = (uint32_t *)dr_calloc(s, g->cells + 1, sizeof *g->start);
    if (!g->start) return DURER_ERROR_OUT_OF_MEMORY;
    /* Count, prefix-sum so start[c] is the end of cell c, then fill backwards. */
    for (i = 0; i < n; i++) {
        cell_range(g, &boxes[i], margin, lo, hi);
        total += (size_t)(hi[0] - lo[0] + 1) * (size_t)(hi[1] - lo[1] + 1) * (size_t)(hi[2] - lo[2] + 1);
        if (total > 0xFFFFFFFFu) {
            dr_grid_release(s, g);
            return dr_error(s, DURER_ERROR_LIMIT, "grid: more than 2^32 cell references");
        }
        for (z = lo[2]; z <= hi[2]; z++)
            for (y = lo[1]; y <= hi[1]; y++)
                for (x = lo[0]; x <= hi[0]; x++) g->start[x + (size_t)g->res[0] * (y + (size_t)g->res[1] * z)]++;
    }
    for (i = 1; i <= g->cells; i++) g->start[i] += g->start[i - 1];
    g->ref_count = total;
    g->refs = (uint32_t *)dr_alloc_array(s, total ? total : 1, sizeof *g->refs);
    if (!g->refs) {
        dr_grid_release(s, g);
        return DURER_ERROR_OUT_OF_MEMORY;
    }
    for (i = n; i-- > 0;) {
        cell_range(g, &boxes[i], margin, lo, hi);
        for (z = lo[2]; z <= hi[2]; z++)
            for (y = lo[1]; y <= hi[1]; y++)
                for (x = lo[0]; x <= hi[0]; x++)
                    g->refs[--g->start[x + (size_t)g->res[0] * (y + (size_t)g->res[1] * z)]] = (uint32_t)i;
    }
    return DURER_OK;
}

void dr_grid_release(durer_scene *s, dr_grid *g)
{
    if (g->start) dr_free(s, g->start, (g->cells + 1) * sizeof *g->start);
    if (g->refs) dr_free(s, g->refs, (g->ref_count ? g->ref_count : 1) * sizeof *g->refs);
    memset(g, 0, sizeof *g);
}

size_t dr_grid_bytes(const dr_grid *g) { return (g->cells + 1 + g->ref_count) * sizeof(uint32_t); }

void dr_grid_walk(const dr_grid *g, const dr_ray *ray, double tmin, dr_best *best, dr_item_fn fn, void *ctx)
{
    uint32_t mailbox[MAILBOX];
    double next[3], delta[3], err[3], t0, t1, slack, to_walk = 1, m, reach;
    int cell[3], step[3], stop[3], k;
    durer_box box;
    dr_ray scaled;
    const dr_ray *r = ray;
    if (g->cells == 0) return;
    /* The walk's t for a direction past 2^+-500, or small beside the
     * grid's coordinates, would over- or underflow (cell faces beyond
     * DBL_MAX for |d| = 1e-307, or for d = 9e-130 along cells 1e304 long,
     * where -inf + inf made the next face NaN): it walks along d 2^-e, in
     * t 2^e (exact), and compares the items' hits in those units. */
    m = dr_max_abs3(ray->d);
    reach = dr_max_abs3(ray->o) + g->magnitude; /* the scaled ray keeps its origin */
    if (!(m >= 0x1p-500 && m <= 0x1p500 && reach <= m * 0x1p500)) {
        int e;
        dr_ray_setup(&scaled, ray->o, dr_unit_pow2(ray->d, &e));
        scaled.oerr = ray->oerr;
        r = &scaled;
        to_walk = ldexp(1.0, e);
        tmin *= to_walk;
    }
    box = grid_box(g);
    if (!dr_box_range(r, &box, g->magnitude, tmin, best->t * to_walk, &t0, &t1)) return;
    /* The cell faces' t are rounded (and summed cell after cell), by far
     * less than DR_SLAB_SLACK of the coordinates involved; but that is more
     * than the items' margin when the origin is far from the grid, so the
     * walk ends only once the best hit is that much before a face. */
    slack = DR_SLAB_SLACK * reach;
    /* Cells hold an item's box grown by the margin, enough for a kernel's
     * error about the coordinates of the grid itself.  From an origin some
     * 10^5 grid sizes away a kernel's hit point can be farther off than
     * that (after an instance's M^-1, even sideways), so the cells cannot
     * say which items the ray may hit: test them all, as brute force does. */
    if (slack * 0x1p-10 > g->margin) {
        size_t item;
        for (item = 0; item < g->items; item++)
            if (fn(ctx, (uint32_t)item, best)) return;
        return;
    }
    memset(mailbox, 0xFF, sizeof mailbox);
    for (k = 0; k < 3; k++) {
        double o = dr_axis(r->o, k), d = dr_axis(r->d, k);
        err[k] = slack / fabs(d); /* infinite for d = 0, whose faces never come */
        /* where the walk starts; on an axis the ray does not move along,
         * its origin's (an infinite t0 times 0 would be NaN) */
        cell[k] = clamp_cell(floor(((d != 0 ? o + t0 * d : o) - g->lo[k]) * g->inv_cell[k]), g->res[k]);
        if (d > 0) {
            step[k] = 1;
            stop[k] = g->res[k];
            next[k] = (g->lo[k] + (cell[k] + 1) * g->cell[k] - o) / d;
            delta[k] = g->cell[k] / d;
        } else if (d < 0) {
            step[k] = -1;
            stop[k] = -1;
            next[k] = (g->lo[k] + cell[k] * g->cell[k] - o) / d;
            delta[k] = -g->cell[k] / d;
        } else {
            step[k] = 0;
            stop[k] = -1;
            next[k] = delta[k] = INFINITY;
        }
        /* The start cell is rounded: its face ahead can be a little behind
         * the start, and along a subnormal d at t = -inf (then -inf + inf
         * is NaN).  Crossing it at t0 instead only walks that cell. */
        if (next[k] < t0) next[k] = t0;
    }
    for (;;) {
        size_t c = (size_t)cell[0] + (size_t)g->res[0] * ((size_t)cell[1] + (size_t)g->res[1] * (size_t)cell[2]);
        uint32_t i, end = g->start[c + 1];
        double exit;
        for (i = g->start[c]; i < end; i++) {
            uint32_t item = g->refs[i];
            if (mailbox[item & (MAILBOX - 1)] == item) continue;
            mailbox[item & (MAILBOX - 1)] = item;
            if (fn(ctx, item, best)) return;
        }
        k = next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
        exit = next[k];
        /* Hits up to the exit are in cells already walked: nothing later
         * can be closer (nor tie and come first).  This also ends the walk
         * at tmax. */
        if (!(exit < INFINITY) || best->t * to_walk <= exit - err[k] || exit > t1)
            return; /* no face ahead: the last cell */
        cell[k] += step[k];
        if (cell[k] == stop[k]) return;
        next[k] += delta[k];
    }
}

/* ------------------------------------------------------ the box index */

static durer_status grid_index_build(durer_scene *s, const durer_box *boxes, size_t n, int max_leaf, void **index)
{
    dr_grid *g = (dr_grid *)dr_calloc(s, 1, sizeof *g);
    durer_status st;
    (void)max_leaf; /* cells, not leaves */
    *index = g;
    if (!g) return DURER_ERROR_OUT_OF_MEMORY;
    st = dr_grid_build(s, boxes, n, g);
    if (st != DURER_OK) {
        dr_free(s, g, sizeof *g);
        *index = NULL;
    }
    return st;
}

/* The grid keeps its own magnitude (of its [lo, hi] box). */
static void grid_index_walk(const void *index, const dr_ray *r, double tmin, double magnitude, dr_best *best,
                            dr_item_fn fn, void *ctx)
{
    (void)magnitude;
    dr_grid_walk((const dr_grid *)index, r, tmin, best, fn, ctx);
}

static void grid_index_stats(const void *index, durer_accel_stats *out)
{
    const dr_grid *g = (const dr_grid *)index;
    int k;
    out->bytes = sizeof *g + dr_grid_bytes(g);
    for (k = 0; k < 3; k++) out->cells[k] = g->res[k];
    out->references = g->ref_count;
}

static void grid_index_release(durer_scene *s, void *index)
{
    dr_grid *g = (dr_grid *)index;
    if (!g) return;
    dr_grid_release(s, g);
    dr_free(s, g, sizeof *g);
}

const dr_index_ops dr_grid_index_ops = {grid_index_build, grid_index_walk, grid_index_stats, grid_index_release};
