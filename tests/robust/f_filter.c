/* f_filter.c -- F17, filtered leaves (issue 15; docs/accuracy.md,
 * "Filtered leaves"): the mesh BVH's float leaf filter must never drop a
 * triangle the exact double kernel hits.  Each shape is a fan of FAN
 * triangles around a vertex (three BVH leaves), its centre lifted off the
 * plane or not; rays aim at the centre vertex, rim vertices, points along
 * spokes and rim edges (rounded, so within ulps of an edge) and interiors.
 * Variants: edges and vertices at unit size, slivers 10^-8 and 10^8, far
 * origins (10^6, 10^12), far meshes (10^9), subnormal side components of the
 * direction, tiny and huge directions.  Every ray is cast through the BVH
 * (filtered) and through brute force (none: every triangle through the
 * kernel, unfiltered); the answers must be the same bits: hit or miss, t,
 * triangle, u, v, normal.  make check's quick lab casts 2 x 10^5 rays, make
 * robust 10^7. */
#include "lab.h"

#include <math.h>
#include <string.h>

#define FAN 12
#define RAYS_PER_FAN 50

typedef struct variant {
    const char *name;
    double size, aspect, offset, dist, len, side;
} variant;

static const variant variants[] = {
    {"edges", 1, 1, 0, 4, 1, 1},
    {"slivers 1e-8", 1, 1e-8, 0, 4, 1, 1},
    {"slivers 1e8", 1e-4, 1e8, 0, 4, 1, 1},
    {"far origins 1e6", 1, 1, 0, 1e6, 1, 1},
    {"far origins 1e12", 1, 1, 0, 1e12, 1, 1},
    {"far meshes 1e9", 1, 1, 1e9, 4, 1, 1},
    {"subnormal side components", 1, 1, 0, 4, 1, 1e-315},
    {"tiny directions", 1, 1, 0, 4, 1e-300, 1},
    {"huge directions", 1, 1, 0, 4, 1e300, 1},
};
#define VARIANTS (sizeof variants / sizeof variants[0])

typedef struct fan {
    durer_vec3 v[FAN + 1]; /* centre, then the rim */
    uint32_t idx[3 * FAN];
} fan;

static void make_fan(lab_rng *g, const variant *w, fan *f)
{
    durer_vec3 n = lab_unit_vector(g), a, b, c = dr_scale(lab_unit_vector(g), w->offset);
    int k;
    lab_frame(n, &a, &b);
    a = dr_scale(a, w->size);
    b = dr_scale(b, w->size * w->aspect);
    f->v[0] = lab_uniform(g, 0, 1) < 0.5 ? c : dr_add(c, dr_scale(n, lab_uniform(g, -0.3, 0.3) * w->size));
    for (k = 0; k < FAN; k++) {
        double t = 2 * LAB_PI * (k + lab_uniform(g, -0.3, 0.3)) / FAN;
        f->v[k + 1] = dr_add(c, dr_add(dr_scale(a, cos(t)), dr_scale(b, sin(t))));
        f->idx[3 * k] = 0;
        f->idx[3 * k + 1] = (uint32_t)(k + 1);
        f->idx[3 * k + 2] = (uint32_t)((k + 1) % FAN + 1);
    }
}

/* A point to aim at: a vertex, a point along an edge, or inside. */
static durer_vec3 aim(lab_rng *g, const fan *f)
{
    int k = (int)lab_uniform(g, 0, FAN) % FAN, kind = (int)lab_uniform(g, 0, 5);
    durer_vec3 p0 = f->v[f->idx[3 * k]], p1 = f->v[f->idx[3 * k + 1]], p2 = f->v[f->idx[3 * k + 2]];
    double s = lab_uniform(g, 0, 1), w = lab_uniform(g, 0, 1 - s);
    switch (kind) {
    case 0: return p0;
    case 1: return p1;
    case 2: return dr_add(p0, dr_scale(dr_sub(p1, p0), s));
    case 3: return dr_add(p1, dr_scale(dr_sub(p2, p1), s));
    default: return dr_add(p0, dr_add(dr_scale(dr_sub(p1, p0), s), dr_scale(dr_sub(p2, p0), w)));
    }
}

static durer_scene *fan_scene(const fan *f, durer_accel accel)
{
    durer_scene *s = lab_scene(NULL);
    lab_must(s, durer_scene_set_option(s, DURER_OPTION_ACCEL, accel), "set accel");
    lab_must(s, durer_scene_add_mesh(s, DURER_ROOT_GROUP, f->v, FAN + 1, f->idx, FAN, DURER_DEFAULT_MATERIAL, NULL),
             "add mesh");
    lab_commit(s);
    return s;
}

static int same_bits(const void *a, const void *b, size_t n) { return !memcmp(a, b, n); }

/* The two answers agree to the bit. */
static int agree(int ga, const durer_hit *a, int gb, const durer_hit *b)
{
    if (ga != gb) return 0;
    if (ga != DURER_HIT) return 1;
    return same_bits(&a->t, &b->t, sizeof a->t) && a->primitive_index == b->primitive_index &&
           same_bits(&a->u, &b->u, sizeof a->u) && same_bits(&a->v, &b->v, sizeof a->v) &&
           same_bits(&a->normal, &b->normal, sizeof a->normal) && a->front_face == b->front_face;
}

void lab_f17_filtered_leaves(lab *L)
{
    size_t total = LAB_RAYS(L, 200000, 10000000), per_variant = total / VARIANTS, k;
    long all = 0, all_hits = 0, all_wrong = 0;
    for (k = 0; k < VARIANTS; k++) {
        const variant *w = &variants[k];
        lab_rng g = lab_seed(0xF17 + k);
        long rays = 0, hits = 0, wrong = 0;
        while ((size_t)rays < per_variant) {
            fan f;
            durer_scene *bvh, *brute;
            int i;
            make_fan(&g, w, &f);
            bvh = fan_scene(&f, DURER_ACCEL_BVH);
            brute = fan_scene(&f, DURER_ACCEL_NONE);
            for (i = 0; i < RAYS_PER_FAN; i++, rays++) {
                durer_vec3 u = lab_unit_vector(&g), p = aim(&g, &f), d;
                durer_ray r;
                durer_hit ha, hb;
                int ga, gb;
                d = dr_v3(u.x * (fabs(u.x) >= fabs(u.y) && fabs(u.x) >= fabs(u.z) ? 1 : w->side),
                          u.y * (fabs(u.y) > fabs(u.x) && fabs(u.y) >= fabs(u.z) ? 1 : w->side),
                          u.z * (fabs(u.z) > fabs(u.x) && fabs(u.z) > fabs(u.y) ? 1 : w->side));
                d = dr_scale(d, 1 / sqrt(dr_dot(d, d)));
                r = lab_ray(dr_sub(p, dr_scale(d, w->dist * w->size)), dr_scale(d, w->len));
                ga = durer_cast(bvh, &r, &ha);
                gb = durer_cast(brute, &r, &hb);
                hits += gb == DURER_HIT;
                if (!agree(ga, &ha, gb, &hb)) {
                    if (wrong < 3) lab_note(L, "F17 %s: filtered and brute force differ on %s", w->name, lab_hex_ray(&r));
                    wrong++;
                }
            }
            durer_scene_free(bvh);
            durer_scene_free(brute);
        }
        lab_note(L, "F17 %s: %ld rays, %ld hit, %ld differ", w->name, rays, hits, wrong);
        all += rays;
        all_hits += hits;
        all_wrong += wrong;
    }
    lab_check(L, all_wrong == 0 && all_hits > all / 4,
              "F17 filtered leaves: BVH (filtered) and brute force agree to the bit on %ld rays (%ld hit, %ld differ)",
              all, all_hits, all_wrong);
}
