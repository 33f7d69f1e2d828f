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

/* A member mesh with a structure, into h itself: its mesh level writes h
 * only on a hit (accel.h).  At -O2 that level straight, not through
 * dr_member_intersect, dr_object_intersect and the shape's op, which reach
 * it; compiled for size, through dr_object_intersect (the same hit). */
static inline int mesh_member_intersect(const durer_scene *s, uint32_t id, const dr_ray *r, double tmin, double tmax,
                                        dr_hit *h)
{
#ifdef __OPTIMIZE_SIZE__
    return dr_object_intersect(s, id, r, tmin, tmax, h);
#else
    if (!dr_mesh_accel_intersect(s, &s->objects[id], r, tmin, tmax, h)) return 0;
    dr_object_hit_ids(s, id, h);
    return 1;
#endif
}

static int none_intersect(const durer_scene *s, const dr_group *g, const dr_ray *r, double tmin, double tmax, dr_hit *h,
                          int any)
{
    dr_slab_ray sr;
    size_t k;
    int found = 0, ready = 0;
    for (k = 0; k < g->count; k++) {
        const durer_member *m = &g->members[k];
        dr_hit tmp;
        if (dr_none_culls_itself(s, m)) {
            if (!mesh_member_intersect(s, m->id, r, tmin, tmax, h)) continue;
        } else {
            if (!ready) dr_slab_ray_setup(&sr, r, g->magnitude); /* not for a lone mesh */
            ready = 1;
            if (!dr_slab_meets(&sr, &g->member_bounds[k], tmin, tmax)) continue;
            tmp = *h;
            if (!dr_member_intersect(s, m, r, tmin, tmax, &tmp, any)) continue;
            *h = tmp;
        }
        tmax = h->t; /* later members must be strictly closer: ties keep the first */
        found = 1;
        if (any) break;
    }
    return found;
}

static void none_release(durer_scene *s, dr_group *g)
{
    (void)s;
    g->accel = NULL;
}

const dr_accel_ops dr_accel_none_ops = {none_build, none_intersect, none_release};
