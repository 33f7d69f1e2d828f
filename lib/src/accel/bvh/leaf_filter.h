/* leaf_filter.h -- filtered exact leaves (issue 15): a float edge test over
 * a mesh BVH leaf's triangles at once, with a proven error bound, that
 * drops only triangles the exact double watertight kernel surely misses
 * (docs/accuracy.md, "Filtered leaves: why the float filter never drops a
 * hit").  The rest go to that kernel as before, in the same order, so the
 * answers are the same bits.
 *
 * At build the mesh's vertices, minus its centre, are stored in float (12
 * bytes a vertex); a leaf reads them through its triangle records'
 * indices.  Per ray the origin
 * minus the centre and the shear go to float, with the bound's constants.
 * The test is the watertight one's first half in float: translate, shear,
 * three 2D edge functions; a triangle is dropped when one of them is surely
 * positive and another surely negative beyond the bound. */
#ifndef DURER_ACCEL_BVH_LEAF_FILTER_H
#define DURER_ACCEL_BVH_LEAF_FILTER_H

#include "accel/bvh/box_ray.h"
#include "memory.h"
#include "ray.h"

#include <math.h>
#include <string.h>

/* Inlined into each walk, the AVX2 one too (VEX-encoded there). */
#if defined(__GNUC__)
#define DR_LEAF_INLINE static inline __attribute__((always_inline))
#else
#define DR_LEAF_INLINE static inline
#endif

/* A mesh's float vertices for the filter (dr_leaf_floats_build). */
typedef struct dr_leaf_floats {
    float *v;      /* x y z of each vertex minus c, then DR_LEAF_PAD zeros */
    size_t count;  /* floats in v */
    double c[3];   /* the centre subtracted */
    double extent; /* >= every |v - c| component of the triangles' vertices; +inf: the filter is off */
} dr_leaf_floats;

/* Zeros after the last vertex: the SSE filter loads 4 floats a vertex. */
#define DR_LEAF_PAD 1

/* The largest extent and ray distance the bound is proven for (float never
 * overflows below it: docs/accuracy.md). */
#define DR_LEAF_FILTER_RANGE 0x1p50

/* The mesh BVH filters its leaves only in builds with -DDR_LEAF_FILTER=1:
 * measured on bench's workloads it sends 3.5 to 6.6 times fewer triangles
 * to the double kernel, but costs more instructions than those tests did,
 * since a ray meets only 1.7 to 6.6 leaf triangles (docs/performance.md,
 * "Filtered leaves").  The filter itself is built and tested either way. */
#ifndef DR_LEAF_FILTER
#define DR_LEAF_FILTER 0
#endif

/* Measurement builds only (EXTRA_CFLAGS=-DDR_LEAF_FILTER_STATS, one
 * thread): triangles the leaves met [0] and sent to the kernel [1]. */
#ifdef DR_LEAF_FILTER_STATS
extern unsigned long long dr_leaf_filter_stats[2];
#define DR_LEAF_FILTER_COUNT(count, keep) \
    (dr_leaf_filter_stats[0] += (count), dr_leaf_filter_stats[1] += (unsigned)dr_popcount4(keep))
static inline int dr_popcount4(unsigned k) { return (k & 1) + (k >> 1 & 1) + (k >> 2 & 1) + (k >> 3 & 1); }
#else
#define DR_LEAF_FILTER_COUNT(count, keep) ((void)0)
#endif

/* One ray's filter: the origin minus c in float, the shear, the bound's
 * constants (bound = m (k1 + g m) + k0, m the largest |sheared coordinate|
 * of the triangle), and the mesh's float vertices. */
typedef struct dr_leaf_filter {
    int on; /* 0: every triangle goes to the kernel */
    int kx, ky, kz;
    float o[3]; /* indexed by axis, unpermuted */
    float sx, sy, k1, g, k0;
    const float *v; /* the mesh's float vertices */
} dr_leaf_filter;

/* The build, inline so that builds without the filter hold none of it (the
 * minimal core's size, docs/embedding.md).  The centre of the box of the triangles' vertices, and the largest
 * |v - c| component (rounded up); +inf if a vertex is not finite or the
 * extent is past the proven range, which turns the filter off. */
static inline void dr_leaf_centre(const double *v, size_t stride, const uint32_t *tris, size_t n, dr_leaf_floats *l)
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

/* l over the nv vertices v, `stride` doubles apart, of the n triangles
 * `tris` (4 uint32 each, vertex indices first); fails only for lack of
 * memory. */
static inline durer_status dr_leaf_floats_build(durer_scene *s, const double *v, size_t stride, size_t nv,
                                                const uint32_t *tris, size_t n, dr_leaf_floats *l)
{
    size_t k;
    int a;
    memset(l, 0, sizeof *l);
    dr_leaf_centre(v, stride, tris, n, l);
    if (l->extent == INFINITY) return DURER_OK; /* off: nothing to store */
    l->count = 3 * nv + DR_LEAF_PAD;
    l->v = (float *)dr_alloc_array(s, l->count, sizeof *l->v);
    if (!l->v) return DURER_ERROR_OUT_OF_MEMORY;
    for (k = 0; k < nv; k++)
        for (a = 0; a < 3; a++) l->v[3 * k + a] = (float)(v[stride * k + a] - l->c[a]);
    memset(l->v + 3 * nv, 0, DR_LEAF_PAD * sizeof *l->v);
    return DURER_OK;
}

static inline void dr_leaf_floats_release(durer_scene *s, dr_leaf_floats *l)
{
    if (l->v) dr_free(s, l->v, l->count * sizeof *l->v);
    l->v = NULL;
    l->count = 0;
}


/* The ray's filter over l; off (f->on = 0) where the bound is not proven:
 * an extent or ray distance past DR_LEAF_FILTER_RANGE, or not finite.
 * The origin is first moved along the ray to the point nearest the centre
 * (o + t0 d): exactly, that leaves every sheared coordinate as it was, so
 * a far origin costs the float test nothing; the move's own rounding
 * (sigma) joins the bound. */
static inline void dr_leaf_filter_setup(dr_leaf_filter *f, const dr_leaf_floats *l, const dr_ray *r)
{
    const double d[3] = {r->d.x, r->d.y, r->d.z}, c[3] = {r->o.x - l->c[0], r->o.y - l->c[1], r->o.z - l->c[2]};
    double t0 = -(c[0] * d[0] + c[1] * d[1] + c[2] * d[2]) / (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double o[3], omax = 0, dmax = 0, ro = 0, range, sigma, delta;
    int a;
    if (!(t0 - t0 == 0)) t0 = 0; /* overflow or underflow of |d|^2: no move */
    for (a = 0; a < 3; a++) {
        const double p = a == 0 ? r->o.x : a == 1 ? r->o.y : r->o.z;
        o[a] = (p + t0 * d[a]) - l->c[a];
        omax = fabs(p) > omax ? fabs(p) : omax;
        dmax = fabs(t0 * d[a]) > dmax ? fabs(t0 * d[a]) : dmax;
        ro = fabs(o[a]) > ro ? fabs(o[a]) : ro;
    }
    sigma = 0x1p-49 * (omax + dmax);
    range = (l->extent + ro) * (1 + 0x1p-40); /* >= the exact |P| + |O| (rounded sums) */
    f->on = range <= DR_LEAF_FILTER_RANGE && sigma <= DR_LEAF_FILTER_RANGE;
    if (!f->on) return;
    f->kx = r->kx;
    f->ky = r->ky;
    f->kz = r->kz;
    f->o[0] = (float)o[0];
    f->o[1] = (float)o[1];
    f->o[2] = (float)o[2];
    f->sx = (float)r->sx;
    f->sy = (float)r->sy;
    /* A sheared coordinate's float error is at most delta: 9 u R (u =
     * 2^-24), sigma, and 2^-70 for underflow, even flushed to zero
     * (FTZ/DAZ); an edge function's then at most 4 m delta + 2 delta^2 +
     * 4 u m^2.  The constants carry slack for their own rounding
     * (docs/accuracy.md). */
    delta = 9 * 0x1p-24 * range + sigma * (1 + 0x1p-40) + 0x1p-70;
    f->k1 = (float)(4.02 * delta);
    f->g = (float)(4.02 * 0x1p-24);
    f->k0 = (float)(3 * delta * delta + 0x1p-100);
    f->v = l->v;
}

/* The float edge functions e[0..2] of the triangle of float vertices p[0..2]
 * and their bound, one float operation at a time as the SSE filter below. */
DR_LEAF_INLINE float dr_leaf_edges(const dr_leaf_filter *f, const float *const p[3], float e[3])
{
    float x[3], y[3], m = 0;
    int j;
    for (j = 0; j < 3; j++) {
        float dz = p[j][f->kz] - f->o[f->kz];
        float dx = p[j][f->kx] - f->o[f->kx], dy = p[j][f->ky] - f->o[f->ky];
        float px = f->sx * dz, py = f->sy * dz;
        x[j] = dx - px;
        y[j] = dy - py;
    }
    for (j = 0; j < 3; j++) {
        float a = x[(j + 2) % 3] * y[(j + 1) % 3], b = y[(j + 2) % 3] * x[(j + 1) % 3];
        float ax = fabsf(x[j]), ay = fabsf(y[j]);
        e[j] = a - b;
        m = ax > m ? ax : m;
        m = ay > m ? ay : m;
    }
    {
        float gm = f->g * m, s = f->k1 + gm, ms = m * s;
        return ms + f->k0;
    }
}

/* The portable filter over a leaf's `count` triangle records tri[0..]
 * (vertex indices first, 4 uint32 each): bit i set when triangle i may be
 * hit; the same decisions as the SSE one. */
DR_LEAF_INLINE unsigned dr_leaf_keep_portable(const dr_leaf_filter *f, const uint32_t *tri, uint32_t count)
{
    unsigned keep = 0, i;
    for (i = 0; i < count; i++, tri += 4) {
        const float *const p[3] = {f->v + 3 * (size_t)tri[0], f->v + 3 * (size_t)tri[1], f->v + 3 * (size_t)tri[2]};
        float e[3], bound = dr_leaf_edges(f, p, e), hi, lo;
        hi = e[0] > e[1] ? e[0] : e[1];
        hi = e[2] > hi ? e[2] : hi;
        lo = e[0] < e[1] ? e[0] : e[1];
        lo = e[2] < lo ? e[2] : lo;
        keep |= (unsigned)!((hi > bound) & (lo < -bound)) << i;
    }
    return keep;
}

#ifdef DR_BVH_SSE
/* The same with SSE, the leaf's four triangles side by side (lanes past
 * count repeat the first triangle and are masked off). */
DR_LEAF_INLINE unsigned dr_leaf_keep_sse(const dr_leaf_filter *f, const uint32_t *tri, uint32_t count)
{
    const uint32_t *t1 = tri + (count > 1 ? 4 : 0), *t2 = tri + (count > 2 ? 8 : 0), *t3 = tri + (count > 3 ? 12 : 0);
    __m128 c[3][4], x[3], y[3], e[3], m, bound, hi, lo, sx = _mm_set1_ps(f->sx), sy = _mm_set1_ps(f->sy);
    const __m128 sign = _mm_set1_ps(-0.0f);
    int j;
    for (j = 0; j < 3; j++) { /* vertex j of the four: x, y, z, and a lane of the next vertex */
        c[j][0] = _mm_loadu_ps(f->v + 3 * (size_t)tri[j]);
        c[j][1] = _mm_loadu_ps(f->v + 3 * (size_t)t1[j]);
        c[j][2] = _mm_loadu_ps(f->v + 3 * (size_t)t2[j]);
        c[j][3] = _mm_loadu_ps(f->v + 3 * (size_t)t3[j]);
        _MM_TRANSPOSE4_PS(c[j][0], c[j][1], c[j][2], c[j][3]);
    }
    for (j = 0; j < 3; j++) {
        __m128 dz = _mm_sub_ps(c[j][f->kz], _mm_set1_ps(f->o[f->kz]));
        __m128 dx = _mm_sub_ps(c[j][f->kx], _mm_set1_ps(f->o[f->kx]));
        __m128 dy = _mm_sub_ps(c[j][f->ky], _mm_set1_ps(f->o[f->ky]));
        x[j] = _mm_sub_ps(dx, _mm_mul_ps(sx, dz));
        y[j] = _mm_sub_ps(dy, _mm_mul_ps(sy, dz));
    }
    m = _mm_setzero_ps();
    for (j = 0; j < 3; j++) {
        e[j] = _mm_sub_ps(_mm_mul_ps(x[(j + 2) % 3], y[(j + 1) % 3]), _mm_mul_ps(y[(j + 2) % 3], x[(j + 1) % 3]));
        m = _mm_max_ps(_mm_andnot_ps(sign, x[j]), m);
        m = _mm_max_ps(_mm_andnot_ps(sign, y[j]), m);
    }
    bound = _mm_add_ps(_mm_mul_ps(m, _mm_add_ps(_mm_set1_ps(f->k1), _mm_mul_ps(_mm_set1_ps(f->g), m))),
                       _mm_set1_ps(f->k0));
    hi = _mm_max_ps(_mm_max_ps(e[0], e[1]), e[2]);
    lo = _mm_min_ps(_mm_min_ps(e[0], e[1]), e[2]);
    return ~(unsigned)_mm_movemask_ps(_mm_and_ps(_mm_cmpgt_ps(hi, bound), _mm_cmplt_ps(lo, _mm_xor_ps(bound, sign)))) &
           ((1u << count) - 1);
}
#define dr_leaf_keep dr_leaf_keep_sse
#else
#define dr_leaf_keep dr_leaf_keep_portable
#endif

#endif
