/* fuzz.h -- the properties every fuzz target checks, each a crash when it
 * fails, so that libFuzzer saves the input that broke it. */
#ifndef DURER_FUZZ_H
#define DURER_FUZZ_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "durer.h"

#define FUZZ_CHECK(cond)                                                             \
    do {                                                                             \
        if (!(cond)) {                                                               \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
            abort();                                                                 \
        }                                                                            \
    } while (0)

/* After a failed building call: a negative status and a message. */
static inline void fuzz_check_failure(const durer_scene *s, int st)
{
    const char *msg = durer_scene_error(s);
    FUZZ_CHECK(st < 0);
    FUZZ_CHECK(msg[0] != '\0');
    FUZZ_CHECK(strlen(msg) < 1024);
}

/* Print the ray and the hit, then fail (the fuzzer saves the input). */
static inline void fuzz_cast_failed(const durer_ray *ray, int r, const durer_hit *h, const char *what, int line)
{
    fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, line, what);
    fprintf(stderr, "ray (%.17g %.17g %.17g) + t (%.17g %.17g %.17g), t in (%.17g, %.17g]: %d\n", ray->origin.x,
            ray->origin.y, ray->origin.z, ray->direction.x, ray->direction.y, ray->direction.z, ray->tmin, ray->tmax,
            r);
    if (r == DURER_HIT)
        fprintf(stderr, "hit t %.17g normal (%.17g %.17g %.17g) object %u prim %u instance %u u %.17g v %.17g\n", h->t,
                h->normal.x, h->normal.y, h->normal.z, (unsigned)h->object_id, (unsigned)h->primitive_index,
                (unsigned)h->instance_id, h->u, h->v);
    abort();
}
#define FUZZ_CHECK_HIT(cond)                                       \
    do {                                                           \
        if (!(cond)) fuzz_cast_failed(ray, r, h, #cond, __LINE__); \
    } while (0)

/* What durer_cast returned for a valid ray on a committed scene: a hit or a
 * miss; a hit has a finite t in (tmin, tmax], a unit finite normal and ids
 * that exist.  durer_occluded must agree. */
static inline void fuzz_check_cast(const durer_scene *s, const durer_ray *ray, int r, const durer_hit *h)
{
    double len;
    FUZZ_CHECK_HIT(r == DURER_HIT || r == DURER_MISS);
    FUZZ_CHECK_HIT(durer_occluded(s, ray) == r);
    if (r != DURER_HIT) return;
    FUZZ_CHECK_HIT(isfinite(h->t));
    FUZZ_CHECK_HIT(h->t > ray->tmin && h->t <= ray->tmax);
    FUZZ_CHECK_HIT(isfinite(h->normal.x) && isfinite(h->normal.y) && isfinite(h->normal.z));
    len = sqrt(h->normal.x * h->normal.x + h->normal.y * h->normal.y + h->normal.z * h->normal.z);
    FUZZ_CHECK_HIT(fabs(len - 1) < 1e-6);
    FUZZ_CHECK_HIT(h->front_face == 0 || h->front_face == 1);
    FUZZ_CHECK_HIT(h->object_id < durer_scene_object_count(s));
    FUZZ_CHECK_HIT(h->instance_id == DURER_INVALID_ID || h->instance_id < durer_scene_instance_count(s));
    FUZZ_CHECK_HIT(h->material_id == DURER_DEFAULT_MATERIAL || h->material_id < durer_scene_material_count(s));
    FUZZ_CHECK_HIT(isfinite(h->u) && isfinite(h->v));
}

#endif
