/* outline.c -- in a build compiled for size, the one copy of each hot
 * helper the cast would otherwise inline at several sites (outline.h). */
#define DR_OUTLINE_HERE
#include "accel/bvh/bvh.h"
#include "accel/slab.h"
#include "shapes/watertight.h"

#if defined(__OPTIMIZE_SIZE__)
void dr_shear_setup_once(dr_shear *s, const dr_ray *r) { dr_shear_setup(s, r); }

int dr_watertight_once(const dr_shear *s, const double *p0, const double *p1, const double *p2, double tmin,
                       double tmax, double *t, double *u, double *v)
{
    return dr_watertight(s, p0, p1, p2, tmin, tmax, t, u, v);
}

void dr_slab_ray_setup_once(dr_slab_ray *sr, const dr_ray *r, double magnitude) { dr_slab_ray_setup(sr, r, magnitude); }

void dr_box_ray_setup_once(dr_box_ray *br, const dr_ray *r, double tmin, double magnitude)
{
    dr_box_ray_setup(br, r, tmin, magnitude);
}

void dr_bvh_walk_init_once(dr_bvh_walk *w, const dr_bvh *bvh) { dr_bvh_walk_init(w, bvh); }

int dr_bvh_next_leaf_once(dr_bvh_walk *w, const dr_box_ray *br, float tmax, uint32_t *first, uint32_t *count)
{
    return dr_bvh_next_leaf(w, br, tmax, first, count);
}
#else
typedef int dr_outline_none; /* every helper inlined where it is used; ISO C wants a declaration */
#endif
