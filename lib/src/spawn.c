/* spawn.c -- rays that leave a surface: pbrt-v4's OffsetRayOrigin,
 * SpawnRay and SpawnRayTo on durer_hit's point_error (durer.h,
 * docs/accuracy.md "Spawned rays"). */
#include "accel/best.h"
#include "vec.h"

/* A hit that stands for a surface point: a miss (t = +INFINITY), or
 * anything not finite, is not one. */
static int is_surface_hit(const durer_hit *h)
{
    return h && isfinite(h->t) && dr_finite3(h->point) && dr_finite3(h->normal) && dr_finite3(h->point_error) &&
           (h->normal.x != 0 || h->normal.y != 0 || h->normal.z != 0);
}

static int usable_direction(durer_vec3 w) { return dr_finite3(w) && (w.x != 0 || w.y != 0 || w.z != 0); }

/* The point moved along the normal by dot(|n|, error) to the side w points
 * to; each moved coordinate one ulp further, so that the rounding of the
 * sum cannot bring it back into the error box's slab. */
static durer_vec3 offset_origin(const durer_hit *h, durer_vec3 w)
{
    durer_vec3 n = h->normal, e = h->point_error;
    double d = fabs(n.x) * e.x + fabs(n.y) * e.y + fabs(n.z) * e.z, p[3], off[3];
    int k;
    if (dr_dot(w, n) < 0) d = -d;
    off[0] = d * n.x, off[1] = d * n.y, off[2] = d * n.z;
    p[0] = h->point.x + off[0], p[1] = h->point.y + off[1], p[2] = h->point.z + off[2];
    for (k = 0; k < 3; k++) {
        if (off[k] > 0) p[k] = dr_next_up(p[k]);
        else if (off[k] < 0) p[k] = -dr_next_up(-p[k]); /* nextafter(p, -inf) */
    }
    return dr_v3(p[0], p[1], p[2]);
}

/* d = target - origin is rounded by at most 2^-53 |d| per axis, so
 * origin + t d for t <= 1 - 2^-50 stays strictly short of the target. */
#define SPAWN_TO_TMAX (1 - 0x1p-50)

durer_status durer_spawn_ray(const durer_hit *hit, durer_vec3 direction, durer_ray *out)
{
    if (!out || !is_surface_hit(hit) || !usable_direction(direction)) return DURER_ERROR_INVALID_ARGUMENT;
    out->origin = offset_origin(hit, direction);
    out->direction = direction;
    out->tmin = 0;
    out->tmax = INFINITY;
    return DURER_OK;
}

/* The ray from a spawned origin to an exact point. */
static durer_status ray_to(const durer_hit *from, durer_vec3 target, durer_ray *out)
{
    durer_vec3 o = offset_origin(from, dr_sub(target, from->point)), d = dr_sub(target, o);
    if (!usable_direction(d)) return DURER_ERROR_INVALID_ARGUMENT;
    out->origin = o;
    out->direction = d;
    out->tmin = 0;
    out->tmax = SPAWN_TO_TMAX;
    return DURER_OK;
}

durer_status durer_spawn_ray_to(const durer_hit *hit, durer_vec3 target, durer_ray *out)
{
    if (!out || !is_surface_hit(hit) || !dr_finite3(target)) return DURER_ERROR_INVALID_ARGUMENT;
    return ray_to(hit, target, out);
}

durer_status durer_spawn_ray_between(const durer_hit *from, const durer_hit *to, durer_ray *out)
{
    if (!out || !is_surface_hit(from) || !is_surface_hit(to)) return DURER_ERROR_INVALID_ARGUMENT;
    return ray_to(from, offset_origin(to, dr_sub(from->point, to->point)), out);
}
