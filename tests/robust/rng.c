/* rng.c -- seeded random numbers and frames for the lab (splitmix64: every
 * family seeds its own stream, so a family's rays do not depend on which
 * other families ran). */
#include "lab.h"

#include <math.h>

lab_rng lab_seed(uint64_t seed)
{
    lab_rng g;
    g.s = seed;
    return g;
}

static uint64_t next_u64(lab_rng *g)
{
    uint64_t z = (g->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double lab_uniform(lab_rng *g, double lo, double hi)
{
    double u = (double)(next_u64(g) >> 11) * (1.0 / 9007199254740992.0); /* [0, 1) with 53 bits */
    return lo + (hi - lo) * u;
}

double lab_log_uniform(lab_rng *g, double lo_exp10, double hi_exp10)
{
    return pow(10.0, lab_uniform(g, lo_exp10, hi_exp10));
}

/* Each draw in its own statement: the order of a call's arguments is
 * unspecified, and gcc and clang differ, which would change the rays. */
durer_vec3 lab_box_point(lab_rng *g, durer_vec3 lo, durer_vec3 hi)
{
    durer_vec3 p;
    p.x = lab_uniform(g, lo.x, hi.x);
    p.y = lab_uniform(g, lo.y, hi.y);
    p.z = lab_uniform(g, lo.z, hi.z);
    return p;
}

durer_vec3 lab_unit_vector(lab_rng *g)
{
    for (;;) {
        durer_vec3 v = lab_box_point(g, dr_v3(-1, -1, -1), dr_v3(1, 1, 1));
        double l2 = dr_dot(v, v);
        if (l2 > 1e-4 && l2 <= 1) return dr_scale(v, 1 / sqrt(l2));
    }
}

durer_vec3 lab_vector(lab_rng *g, double lo, double hi)
{
    durer_vec3 u = lab_unit_vector(g);
    return dr_scale(u, lab_uniform(g, lo, hi));
}

durer_vec3 lab_parallelogram(lab_rng *g, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double lo, double hi)
{
    double s = lab_uniform(g, lo, hi), w = lab_uniform(g, lo, hi);
    return dr_add(v0, dr_add(dr_scale(dr_sub(v1, v0), s), dr_scale(dr_sub(v2, v0), w)));
}

/* From a random unit quaternion (axis and cosine uniform: not uniform over
 * rotations, which the sweeps do not need). */
void lab_rotation(lab_rng *g, double r[9])
{
    durer_vec3 a = lab_unit_vector(g);
    double w = lab_uniform(g, -1, 1), s = sqrt(1 - w * w), x = a.x * s, y = a.y * s, z = a.z * s;
    r[0] = 1 - 2 * (y * y + z * z), r[1] = 2 * (x * y - z * w), r[2] = 2 * (x * z + y * w);
    r[3] = 2 * (x * y + z * w), r[4] = 1 - 2 * (x * x + z * z), r[5] = 2 * (y * z - x * w);
    r[6] = 2 * (x * z - y * w), r[7] = 2 * (y * z + x * w), r[8] = 1 - 2 * (x * x + y * y);
}

durer_vec3 lab_rotate(const double r[9], durer_vec3 v)
{
    return dr_v3(r[0] * v.x + r[1] * v.y + r[2] * v.z, r[3] * v.x + r[4] * v.y + r[5] * v.z,
                 r[6] * v.x + r[7] * v.y + r[8] * v.z);
}

void lab_mul3(const double a[9], const double b[9], double out[9])
{
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            out[3 * i + j] = 0;
            for (k = 0; k < 3; k++) out[3 * i + j] += a[3 * i + k] * b[3 * k + j];
        }
}

void lab_affine(const double l[9], durer_vec3 shift, double m[16])
{
    int i;
    for (i = 0; i < 3; i++) {
        m[4 * i] = l[3 * i];
        m[4 * i + 1] = l[3 * i + 1];
        m[4 * i + 2] = l[3 * i + 2];
        m[4 * i + 3] = dr_axis(shift, i);
    }
    m[12] = m[13] = m[14] = 0;
    m[15] = 1;
}

durer_vec3 lab_map_point(const double m[16], durer_vec3 p)
{
    return dr_v3(m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3], m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
                 m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]);
}

durer_vec3 lab_perpendicular(durer_vec3 n)
{
    durer_vec3 a = fabs(n.x) < 0.6 ? dr_v3(1, 0, 0) : dr_v3(0, 1, 0);
    return dr_normalize(dr_cross(n, a));
}

void lab_frame(durer_vec3 n, durer_vec3 *u, durer_vec3 *w)
{
    *u = lab_perpendicular(n);
    *w = dr_cross(n, *u);
}
