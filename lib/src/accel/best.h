/* best.h -- the closest hit so far, shared by every structure and both
 * levels, and the rule that makes every structure agree with brute force. */
#ifndef DURER_ACCEL_BEST_H
#define DURER_ACCEL_BEST_H

#include "ray.h"

#include <math.h>
#include <string.h>

/* nextafter(t, +inf) for t not NaN, without the libm call (compiled for
 * size, the call: the same values in less code). */
#ifdef __OPTIMIZE_SIZE__
static inline double dr_next_up(double t)
{
    return nextafter(t, INFINITY);
}
#else
static inline double dr_next_up(double t)
{
    uint64_t u;
    if (t == INFINITY) return t;
    if (t == 0) return 0x1p-1074;
    memcpy(&u, &t, sizeof u);
    u = t > 0 ? u + 1 : u - 1;
    memcpy(&t, &u, sizeof t);
    return t;
}
#endif

/* The closest hit so far, and the rule that makes every structure agree
 * with the brute-force loop: a hit replaces the best one when it is closer,
 * or exactly as close and of a lower item (the loop keeps the first). */
typedef struct dr_best {
    dr_hit hit;
    double t;      /* the given tmax until something is hit */
    double pass;   /* tmax for the kernels: nextafter(t, +inf) once hit, so an equal t is still reported */
    uint32_t rank; /* item index of the best hit */
    int found;
} dr_best;

static inline void dr_best_init(dr_best *b, const dr_hit *h, double tmax)
{
    b->hit = *h;
    b->t = tmax;
    b->pass = tmax;
    b->rank = 0xFFFFFFFFu;
    b->found = 0;
}

/* The same for a mesh's triangles, whose best keeps only t, u, v and the
 * watertight test's normal (mesh_hit_normal reads no more): no copy of the
 * caller's hit. */
static inline void dr_best_init_mesh(dr_best *b, double tmax)
{
    b->hit.u = b->hit.v = 0;
    b->t = tmax;
    b->pass = tmax;
    b->rank = 0xFFFFFFFFu;
    b->found = 0;
}

/* Record (t, rank) if it beats the best; the caller then fills b->hit. */
static inline int dr_best_take(dr_best *b, double t, uint32_t rank)
{
    if (!(t < b->t || (t == b->t && rank < b->rank))) return 0;
    if (t < b->t) {
        b->t = t;
        b->pass = dr_next_up(t);
    }
    b->rank = rank;
    b->found = 1;
    return 1;
}

#endif
