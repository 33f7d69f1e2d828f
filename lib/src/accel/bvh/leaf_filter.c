/* leaf_filter.c -- the float vertices of the leaf filter (leaf_filter.h):
 * the mesh's vertices minus its centre, rounded to float, and the extent
 * the error bound starts from. */
#include "accel/bvh/leaf_filter.h"
#include "memory.h"

#include <math.h>
#include <string.h>

#ifdef DR_LEAF_FILTER_STATS
unsigned long long dr_leaf_filter_stats[2];
#endif

/* The centre of the box of the triangles' vertices, and the largest
 * |v - c| component (rounded up); +inf if a vertex is not finite or the
 * extent is past the proven range, which turns the filter off. */
static void centre(const double *v, size_t stride, const uint32_t *tris, size_t n, dr_leaf_floats *l)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY}, ext = 0;
    size_t k;
    int j, a, finite = 1;
    for (k = 0; k < 4 * n; k += 4)
        for (j = 0; j < 3; j++)
            for (a = 0; a < 3; a++) {
                double x = v[stride * tris[k + j] + a];
                finite &= x - x == 0;
                lo[a] = x < lo[a] ? x : lo[a];
                hi[a] = x > hi[a] ? x : hi[a];
            }
    for (a = 0; a < 3; a++) {
        l->c[a] = lo[a] / 2 + hi[a] / 2; /* no overflow */
        ext = fmax(ext, fmax(hi[a] - l->c[a], l->c[a] - lo[a]));
    }
    ext *= 1 + 0x1p-40; /* >= the exact |v - c|, whose differences above rounded */
    l->extent = finite && ext <= DR_LEAF_FILTER_RANGE ? ext : INFINITY; /* NaN too */
}

durer_status dr_leaf_floats_build(durer_scene *s, const double *v, size_t stride, size_t nv, const uint32_t *tris,
                                  size_t n, dr_leaf_floats *l)
{
    size_t k;
    int a;
    memset(l, 0, sizeof *l);
    centre(v, stride, tris, n, l);
    if (l->extent == INFINITY) return DURER_OK; /* off: nothing to store */
    l->count = 3 * nv + DR_LEAF_PAD;
    l->v = (float *)dr_alloc_array(s, l->count, sizeof *l->v);
    if (!l->v) return DURER_ERROR_OUT_OF_MEMORY;
    for (k = 0; k < nv; k++)
        for (a = 0; a < 3; a++) l->v[3 * k + a] = (float)(v[stride * k + a] - l->c[a]);
    memset(l->v + 3 * nv, 0, DR_LEAF_PAD * sizeof *l->v);
    return DURER_OK;
}

void dr_leaf_floats_release(durer_scene *s, dr_leaf_floats *l)
{
    if (l->v) dr_free(s, l->v, l->count * sizeof *l->v);
    l->v = NULL;
    l->count = 0;
}
