/*
 * cast.h -- traversal: groups, members, instances, objects, and bundles.
 */
#ifndef DURER_CAST_H
#define DURER_CAST_H

#include "ray.h"
#include "scene.h"

#include <string.h>

/* Closest (any = 0) or any (any = 1) hit of a member of group g. */
int dr_group_intersect(const durer_scene *s, uint32_t g, const dr_ray *r, double tmin, double tmax, dr_hit *h, int any);
/* One member of a group: an object, or an instance (the ray is mapped in). */
int dr_member_intersect(const durer_scene *s, const durer_member *m, const dr_ray *r, double tmin, double tmax,
                        dr_hit *h, int any);
/* One object in its group's space; sets object, material. */
int dr_object_intersect(const durer_scene *s, uint32_t id, const dr_ray *r, double tmin, double tmax, dr_hit *h);
/* The ids of a hit object id's kernel found: every path that calls a
 * kernel directly (dr_object_intersect, the bundles' meshes) sets them
 * here, so none leaves a field stale (a stale world_copy sent a bundle's
 * instanced mesh hit to world.c, which a plain scene has not). */
static inline void dr_object_hit_ids(const durer_scene *s, uint32_t id, dr_hit *h)
{
    h->object = id;
    h->instance = DURER_INVALID_ID;
    h->world_copy = DURER_INVALID_ID;
    if (s->objects[id].type != DURER_OBJECT_CSG) h->material = s->objects[id].material; /* CSG reports its leaf's */
}
/* Map a ray into an instance's child space: origin by M^-1, direction by
 * its linear part.  *scale is the child's t per parent t: 1, or a power of
 * two when the direction over- or underflowed through M^-1 and was mapped
 * from d 2^-e instead.  0 when no finite ray represents it there (an
 * origin mapped past DBL_MAX): nothing is hit in that child.  out->oerr
 * bounds how far the mapped origin is from the exact one. */
int dr_instance_ray(const dr_instance *in, const dr_ray *r, dr_ray *out, double *scale);
/* The same, reusing what r shares with `before`, mapped into before_out
 * already with *scale 1: the mapped origin (and its bound) when r's
 * origin and bound have the same bits (a perspective camera's rays), the
 * mapped direction and its set-up when r's direction has (an orthographic
 * camera's).  The very same bits, computed once. */
/* The same bits (a zero's sign matters: 1/d is then +-inf). */
static inline int dr_same_bits3(durer_vec3 a, durer_vec3 b) { return memcmp(&a, &b, sizeof a) == 0; }
/* dr_ray_setup, copying what depends on the direction alone from `before`
 * (NULL: none) when d has the same bits as its direction (accel/bundle.c). */
void dr_ray_setup_after(dr_ray *r, durer_vec3 o, durer_vec3 d, const dr_ray *before);
int dr_instance_ray_after(const dr_instance *in, const dr_ray *r, const dr_ray *before, const dr_ray *before_out,
                          dr_ray *out, double *scale);
/* dr_instance_ray_after over a bundle's rays r[idx[0..n)], n <=
 * DR_BUNDLE_MAX, each after the last one kept (render only): the rays
 * mapped with scale 1 in out[0..k), of r[kept[0..k)], k returned; those
 * that need a scale in the mask *scaled; the rest hit nothing there.  The
 * very same bits as the ray-by-ray map.  kept may be idx itself. */
int dr_instance_rays(const dr_instance *in, const dr_ray *r, const int *idx, int n, dr_ray *out, int *kept,
                     uint64_t *scaled);
/* A hit of instance id's child along local (with the child's t, which is
 * the parent's) mapped out of the instance: the surface point (when
 * want_surface), the normal, the instance id. */
void dr_instance_hit_out(const durer_scene *s, uint32_t id, const dr_ray *local, dr_hit *h, int want_surface);

/* dr_instance_hit_out (want_surface 1) on each hit h[j] with found[j] of
 * n, local[j] its ray (render only): the very same bits, the points'
 * maps four at a time where the machine has AVX2. */
void dr_instance_hits_out(const durer_scene *s, uint32_t id, const dr_ray *local, dr_hit *h, const int *found, int n);
/* durer_cast's checks of a ray (DURER_OK or the error) and its output of a
 * hit, shared with bundles. */
int dr_ray_problem(const durer_scene *s, const durer_ray *ray);
void dr_hit_publish(const durer_scene *s, const dr_ray *r, const durer_ray *ray, dr_hit *h, int with_error,
                    durer_hit *hit);
/* h->p and h->perr of the hit h along r in r's space, from its object's
 * surface op, unless an instance has set them already. */
void dr_hit_surface(const durer_scene *s, const dr_ray *r, dr_hit *h);
/* durer_cast on n <= DR_BUNDLE_MAX rays at once (accel/bundle.c), with the
 * very same results ray by ray; coherent rays (a camera's neighbouring
 * pixels) are traced as one bundle where the scene allows.  with_error 0:
 * the bundle's hits may leave point_error NaN (durer_render without
 * shadows, which spawns nothing). */
#define DR_BUNDLE_MAX 64
void dr_cast_bundle(const durer_scene *s, const durer_ray *rays, int n, durer_hit *hits, int *results, int with_error);
/* n <= DR_BUNDLE_MAX rays r in one space through group g with no
 * structure (accel/bundle_none.c), closest hits: found[i] and h[i] are those of
 * dr_group_intersect on ray i alone (tmax[i] becomes its hit's t), but a
 * member whose box no ray meets is culled once for the whole bundle. */
/* A mesh member of a loop over members (an object whose mesh has a BVH),
 * for the rays of mask `rays` among r: each ray's dr_object_intersect
 * within (tmin[i], tmax[i]), by one walk of the BVH for them all
 * (accel/bundle.c); a ray that hits takes the hit in h[i] (tmax[i] its t,
 * found[i] 1).  0, with nothing done, when they cannot form one bundle
 * (fewer than 2, mixed signs, tmin < 0, ...). */
int dr_mesh_bundle(const durer_scene *s, uint32_t id, uint64_t rays, const dr_ray *r, const double *tmin,
                   double *tmax, dr_hit *h, int *found);
/* For the tests of the margins (tests/unit/test_margins.c): rays r[0..n)
 * within [tmin[i], tmax[i]] joined as the bundle walk joins them, for boxes
 * of `magnitude` (slab.h), against one node's children: the bundle's mask
 * and entry t of each (*mask, tnear), and per child the rays that meet it by
 * their own test (rays[c]); 0 when they cannot form one bundle. */
struct dr_bvh_node;
int dr_bundle_node_probe(const dr_ray *const *r, int n, const double *tmin, const double *tmax, double magnitude,
                         const struct dr_bvh_node *node, unsigned *mask, float *tnear, uint64_t *rays);
/* Rays r[0..n) through group g (dr_none_bundle_takes) as one bundle, each
 * within (tmin[i], tmax[i]): found[i] and h[i] as dr_group_intersect's
 * (accel/bundle_none.c).  want_surface 0 (dr_hit_publish's with_error 0,
 * which reads neither) leaves out the surface points and their bounds of
 * hits through instances. */
void dr_none_bundle(const durer_scene *s, const dr_group *g, int n, const dr_ray *r, const double *tmin, double *tmax,
                    dr_hit *h, int *found, int want_surface);
/* A bundle's slab set-ups (dr_slab_ray_setup, accel/slab.h) side by side,
 * axis by axis, four rays at a time where the machine has AVX2 (lanes.h),
 * and dr_slab_meets over them four at a time (accel/bundle_none.c). */
struct dr_slab_ray;
typedef struct dr_slab_lanes {
    double on[3][DR_BUNDLE_MAX], of[3][DR_BUNDLE_MAX], inv[3][DR_BUNDLE_MAX];
    double neg[3][DR_BUNDLE_MAX]; /* the sign bit set where the near plane is the box's max */
    int lanes;                    /* rays [0, lanes) set up here, the rest in sr */
} dr_slab_lanes;
/* dr_slab_ray_setup of rays r[0..n) with `magnitude`: into l four at a
 * time, the rest (all, without AVX2) into sr[i]. */
void dr_slab_lanes_setup(dr_slab_lanes *l, const dr_ray *r, int n, double magnitude, struct dr_slab_ray *sr);
/* The mask of the rays i < n for which dr_slab_meets(ray i's set-up, box,
 * tmin[i], tmax[i]) holds, to the bit. */
uint64_t dr_slab_lanes_meet(const dr_slab_lanes *l, const struct dr_slab_ray *sr, int n, const durer_box *box,
                            const double *tmin, const double *tmax);
/* The extent of rays r[0..n) for a bundle's box bounds (bundle_none.c):
 * least and greatest origin (3 + 3), slack (1 + 1) and 1/d (3 + 3) in
 * out[14]; in lanes (lanes != 0, n >= 4, AVX2), which then return the axes
 * of a NaN slab, else ray by ray (-1). */
int dr_slab_extent(const dr_ray *r, int n, double magnitude, int lanes, double *out);
/* 1 when dr_none_bundle takes group g: one with no structure, or with any
 * over few members (accel/bundle_none.c). */
int dr_none_bundle_takes(const dr_group *g);
#endif
