/*
 * world.h -- the lecture's Option 1 (DURER_TRANSFORM_WORLD_SPACE): at
 * commit every primitive seen through instances from the root is copied
 * into world space once per path (world.c), and the root's casts walk a
 * world group over those copies and the root's own objects instead of
 * mapping rays through instances.
 */
#ifndef DURER_WORLD_H
#define DURER_WORLD_H

#include "feature_set.h"
#include "ray.h"
#include "scene.h"
#include "shapes/shape.h"

/* The member kind of the world group's copies (beside DURER_MEMBER_OBJECT
 * for the root's own objects and DURER_MEMBER_INSTANCE for instances kept
 * in object space); internal, never seen through the API. */
#define DR_MEMBER_WORLD 2
/* At most this many copies: a scene past it is refused at commit with
 * DURER_ERROR_LIMIT (instances of instances multiply the copies). */
#define DR_WORLD_MAX_COPIES (1u << 20)

#if DURER_FEATURE_METHODS
/* Build s->world when the scene's transform method is WORLD_SPACE and the
 * root draws instances (after every group's structure is built). */
durer_status dr_world_build(durer_scene *s);
void dr_world_release(durer_scene *s);
/* The group the root's casts walk: the world group, or the root itself. */
const dr_group *dr_world_root(const durer_scene *s);
/* Copy `copy` of the world group: fills h as dr_object_intersect does, with
 * the copied object's ids, its innermost instance and a world normal. */
int dr_world_intersect(const durer_scene *s, uint32_t copy, const dr_ray *r, double tmin, double tmax, dr_hit *h);
/* h->p and h->perr of a hit of copy h->world_copy along the world ray r,
 * once the cast keeps it (dr_hit_surface). */
void dr_world_surface(const durer_scene *s, const dr_ray *r, dr_hit *h);
/* CSG: copy `copy`'s canonical spans along r (a child of a CSG copy), in
 * the window [t0, t1] as csg.c's members; 0 or a negative status. */
int dr_world_spans(const durer_scene *s, uint32_t copy, const dr_ray *r, double t0, double t1, dr_span_list *out);
#else
/* Without the method variants (lib/features.mk) WORLD_SPACE cannot be set:
 * no copies, and the root is the root. */
#define dr_world_build(s) ((void)(s), DURER_OK)
#define dr_world_release(s) ((void)(s))
#define dr_world_root(s) (&(s)->groups[DURER_ROOT_GROUP])
#define dr_world_intersect(s, copy, r, tmin, tmax, h) ((void)(s), (void)(copy), (void)(r), (void)(tmin), (void)(tmax), (void)(h), 0)
#define dr_world_surface(s, r, h) ((void)(s), (void)(r), (void)(h))
#define dr_world_spans(s, copy, r, t0, t1, out) ((void)(s), (void)(copy), (void)(r), (void)(t0), (void)(t1), (void)(out), 0)
#endif
#endif
