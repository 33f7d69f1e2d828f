/*
 * grid.h -- a uniform grid over items with finite boxes, walked cell by
 * cell with the 3D-DDA of Amanatides & Woo (1987); a box index (index.h)
 * for both levels, dr_grid_index_ops.
 */
#ifndef DURER_ACCEL_GRID_H
#define DURER_ACCEL_GRID_H

#include "accel/index.h"
#include "bounds.h"
#include "scene.h"

/* Cells per axis are about DR_GRID_LAMBDA * N^(1/3) for a cubic box (about
 * lambda^3 N cells in all, shaped to the box), each axis clamped to
 * 1..DR_GRID_MAX_RES. */
#define DR_GRID_LAMBDA 2.0
#define DR_GRID_MAX_RES 512
/* At most this many references per item, plus one per cell: past it the
 * build halves the resolution until the references fit, so memory stays
 * O(N) whatever the items' overlap (4 bytes a reference, 4 a cell). */
#define DR_GRID_REFS_PER_ITEM 8

typedef struct dr_grid {
    double lo[3], hi[3];
    double cell[3], inv_cell[3];
    int res[3];
    uint32_t *start; /* cells + 1 offsets into refs, cell (x, y, z) = x + res0 (y + res1 z) */
    uint32_t *refs;  /* item indices, cell after cell */
    size_t cells, ref_count;
    size_t items;     /* n */
    double margin;    /* how far each item's box reaches past its own bounds into cells */
    double magnitude; /* dr_box_magnitude of [lo, hi] (accel/slab.h) */
} dr_grid;

durer_status dr_grid_build(durer_scene *s, const durer_box *boxes, size_t n, dr_grid *g);
void dr_grid_release(durer_scene *s, dr_grid *g);
size_t dr_grid_bytes(const dr_grid *g);

/* Closest-hit walk from tmin: the cells along the ray in order, each
 * item tested once (a per-call mailbox), and the walk stops once the best
 * hit lies within the cells already visited. */
void dr_grid_walk(const dr_grid *g, const dr_ray *r, double tmin, dr_best *best, dr_item_fn fn, void *ctx);

#endif /* DURER_ACCEL_GRID_H */
