/* index.h -- the one interface a structure offers both levels (the group
 * level over members, group.c; the mesh level over triangles, mesh.c): an
 * index over n finite boxes, items 0 .. n-1, and a walk that offers a ray
 * the items whose boxes it may meet.  A structure is its folder under
 * accel/ plus a row of accel.c's table naming its dr_index_ops. */
#ifndef DURER_ACCEL_INDEX_H
#define DURER_ACCEL_INDEX_H

#include "accel/best.h"
#include "scene.h"

/* Test item `item` and offer its hit to best; nonzero stops the walk. */
typedef int (*dr_item_fn)(void *ctx, uint32_t item, dr_best *best);

typedef struct dr_index_ops {
    /* An index over n >= 1 finite boxes, leaves of at most max_leaf items
     * where the structure has leaves; *index is its own. */
    durer_status (*build)(durer_scene *s, const durer_box *boxes, size_t n, int max_leaf, void **index);
    /* Closest-hit walk from tmin: fn for each item the ray may meet before
     * best->t (lowered as fn finds hits), every item it meets at least
     * once.  magnitude is dr_box_magnitude of all the boxes (slab.h). */
    void (*walk)(const void *index, const dr_ray *r, double tmin, double magnitude, dr_best *best, dr_item_fn fn,
                 void *ctx);
    /* Its bytes and shape (the caller has set kind and zeroed the rest). */
    void (*stats)(const void *index, durer_accel_stats *out);
    void (*release)(durer_scene *s, void *index); /* NULL-safe */
} dr_index_ops;

extern const dr_index_ops dr_bvh_index_ops, dr_grid_index_ops;

#endif
