/* cast.c -- durer_cast and durer_occluded: the walk from the root group
 * down through instances to the primitive kernels. */
#include "accel/accel.h"
#include "accel/best.h"
#include "bounds.h"
#include "error_bound.h"
#include "cast.h"
#include "lanes.h"
#include "matrix.h"
#include "ray.h"
#include "scene.h"
#include "shapes/shape.h"
#include "vec.h"
#include "world.h"

#include <float.h>
#include <string.h>

/* durer_cast's and durer_occluded's set-up and checks of a ray, inline in
 * them (a call cost a fifth of each), with dr_ray_setup and dr_ray_problem
 * for the rest; compiled for size, those two are the one copy. */
#ifdef __OPTIMIZE_SIZE__
#define ray_setup dr_ray_setup
#define ray_problem dr_ray_problem
#define RAY_HELPER
#else
#define RAY_HELPER static inline
#endif

RAY_HELPER void ray_setup(dr_ray *r, durer_vec3 o, durer_vec3 d)
{
    double ax = fabs(d.x), ay = fabs(d.y), az = fabs(d.z), dz;
    r->o = o;
    r->d = d;
    r->oerr = dr_v3(0, 0, 0);
    r->inv_d = dr_v3(1.0 / d.x, 1.0 / d.y, 1.0 / d.z);
    /* Woop, Benthin & Wald 2013: kz is the dominant axis; swapping kx and ky
     * when d[kz] < 0 keeps the winding of the sheared triangle. */
    r->kz = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
    r->kx = (r->kz + 1) % 3;
    r->ky = (r->kx + 1) % 3;
    dz = dr_axis(d, r->kz);
    if (dz < 0) {
        int t = r->kx;
        r->kx = r->ky;
        r->ky = t;
    }
    r->sx = dr_axis(d, r->kx) / dz;
    r->sy = dr_axis(d, r->ky) / dz;
    r->sz = dr_axis(r->inv_d, r->kz); /* 1.0 / dz, divided once */
}

#ifndef __OPTIMIZE_SIZE__
void dr_ray_setup(dr_ray *r, durer_vec3 o, durer_vec3 d) { ray_setup(r, o, d); }
#endif

/* A bound on |M o' - o| for one row of M: the computed residual plus the
 * rounding of M o', gamma(4) (|M| |o'| + |m_t|); or, where the translation
 * dwarfs |M| |o'| (an instance moved far from the world origin, whose M o'
 * cancels: that rounding is then far more than the residual; `bit` is then
 * set in *far), the residual summed without loss (error_bound.h), which costs more.
 * The common path is inlined (an orthographic camera's rays each map their
 * own origin), the far one kept apart (noinline: the compiler would inline
 * it, and then not the common path); under -Os, one function as before. */
#if defined(__GNUC__) && !defined(__OPTIMIZE_SIZE__)
static __attribute__((noinline)) double far_row_bound(const double row[4], durer_vec3 p, double o)
{
    return dr_exact_residual_bound(row, p, o);
}
#define ROW_INLINE inline
#else
#define far_row_bound dr_exact_residual_bound
#define ROW_INLINE
#endif
static ROW_INLINE double row_residual_bound(const double row[4], durer_vec3 p, double o, int *far, int bit)
{
    double a = row[0] * p.x, b = row[1] * p.y, c = row[2] * p.z, lin = fabs(a) + fabs(b) + fabs(c),
           t = fabs(row[3]);
    if (t > 256 * lin) {
        *far |= bit;
        return far_row_bound(row, p, o);
    }
    return dr_bound_up(fabs(a + b + c + row[3] - o) * (1 + DR_ROUNDOFF) + dr_gamma(4) * (lin + t));
}

/* A bound on |o' - M^-1 o*| per axis, where o' = M^-1 o is computed with
 * the stored (rounded) inverse and o* is the exact origin, within r->oerr
 * of o: the residual M o' - o (row_residual_bound) and r->oerr, mapped
 * back by |M^-1| (the stored inverse's, 2^-9 wider: commit keeps only
 * inverses with M M^-1 = I to 2^-10).  The kernels count it in their
 * refusal of an uncertain t.  Bit i of *far is set where row i's
 * translation dwarfs |M| |o'|. */
static durer_vec3 mapped_origin_error(const dr_instance *in, const dr_ray *r, durer_vec3 o, int *far)
{
    durer_vec3 res;
    const double *v = in->inv;
    res = dr_v3(row_residual_bound(in->m, o, r->o.x, far, 1), row_residual_bound(in->m + 4, o, r->o.y, far, 2),
                row_residual_bound(in->m + 8, o, r->o.z, far, 4));
    res = dr_scale(dr_add(res, r->oerr), 1 + 0x1p-9);
    return dr_bound_up3(dr_v3(fabs(v[0]) * res.x + fabs(v[1]) * res.y + fabs(v[2]) * res.z,
                              fabs(v[4]) * res.x + fabs(v[5]) * res.y + fabs(v[6]) * res.z,
                              fabs(v[8]) * res.x + fabs(v[9]) * res.y + fabs(v[10]) * res.z));
}

/* o' = M^-1 o is refined once where it lost most of its bits: where a
 * row's translation dwarfs |M| |o'| (M^-1 o cancels, a translation of 1e21
 * down to a box of 1e8; mapped_origin_error tells) and the rounding of the
 * translation, gamma(3) |m_t|, is more than 2^-40 of the instance's extent (so that o' may be off
 * by a visible fraction of the child: 0.5% of a box in the lab's F15).  The
 * step o' - M^-1 (M o' - o), the residual summed without loss
 * (dr_exact_residual), leaves o' within the stored inverse's error of the
 * exact M^-1 o.  Elsewhere (every scene of the cross corpus) o' is kept as
 * computed, and its answers with it; the bound oerr holds either way. */
static int needs_refining(const dr_instance *in, int far)
{
    durer_vec3 ext = dr_sub(in->bounds.max, in->bounds.min);
    double extent = dr_max3(ext.x, ext.y, ext.z) * 0x1p-40;
    int i;
    if (!(extent < INFINITY)) extent = 0; /* a plane's: no scale to be small against */
    for (i = 0; i < 3; i++)
        if ((far >> i & 1) && dr_gamma(3) * fabs(in->m[4 * i + 3]) > extent) return 1;
    return 0;
}
static durer_vec3 refined_origin(const dr_instance *in, durer_vec3 world, durer_vec3 o)
{
    const double *v = in->inv, w[3] = {world.x, world.y, world.z};
    double res[3], mag;
    durer_vec3 step;
    int i;
    for (i = 0; i < 3; i++) res[i] = dr_exact_residual(in->m + 4 * i, o, w[i], &mag);
    step = dr_v3(v[0] * res[0] + v[1] * res[1] + v[2] * res[2], v[4] * res[0] + v[5] * res[1] + v[6] * res[2],
                 v[8] * res[0] + v[9] * res[1] + v[10] * res[2]);
    return dr_finite3(step) ? dr_sub(o, step) : o;
}

int dr_instance_ray(const dr_instance *in, const dr_ray *r, dr_ray *out, double *scale)
{
    return dr_instance_ray_after(in, r, NULL, NULL, out, scale);
}

/* The direction half of the map: out's fields that depend on d alone
 * (before_out's when same_d: mapped with scale 1), with origin o. */
#if defined(__GNUC__) && !defined(__OPTIMIZE_SIZE__)
#define DIRECTION_INLINE __attribute__((always_inline)) static inline /* a call cost a tenth of the map */
#else
#define DIRECTION_INLINE static inline
#endif
DIRECTION_INLINE int instance_direction(const dr_instance *in, const dr_ray *r, durer_vec3 o, int same_d,
                                        const dr_ray *before_out, dr_ray *out, double *scale)
{
    durer_vec3 d;
    double dsum;
    *scale = 1;
    if (same_d) {
        *out = *before_out; /* its direction was mapped with scale 1 */
        out->o = o;
        return 1;
    }
    d = dr_mat_vector(in->inv, r->d);
    dsum = 0.25 * fabs(d.x) + 0.25 * fabs(d.y) + 0.25 * fabs(d.z);
    if (!(dsum < INFINITY && dsum > 0)) {
        /* o + t d = o + (t 2^e) (d 2^-e), and scaling by 2^-e is exact */
        int e;
        d = dr_mat_vector(in->inv, dr_unit_pow2(r->d, &e));
        *scale = ldexp(1.0, e);
        if (!dr_finite3(d) || (d.x == 0 && d.y == 0 && d.z == 0)) return 0;
    }
    dr_ray_setup(out, o, d);
    return 1;
}

int dr_instance_ray_after(const dr_instance *in, const dr_ray *r, const dr_ray *before, const dr_ray *before_out,
                          dr_ray *out, double *scale)
{
    /* The reuse serves bundles alone (render): without them, no code for it. */
    int same_o = DURER_FEATURE_RENDER && before && dr_same_bits3(before->o, r->o) && dr_same_bits3(before->oerr, r->oerr);
    int same_d = DURER_FEATURE_RENDER && before && dr_same_bits3(before->d, r->d);
    durer_vec3 o = same_o ? before_out->o : dr_mat_point(in->inv, r->o);
    int far = 0;
    /* Sums of quarters: finite exactly when every component is (NaN and
     * infinity carry through), one test each on the common path. */
    double osum = 0.25 * fabs(o.x) + 0.25 * fabs(o.y) + 0.25 * fabs(o.z);
    *scale = 1;
    if (!(osum < INFINITY)) return 0;
    if (!instance_direction(in, r, o, same_d, before_out, out, scale)) return 0;
    if (same_o) {
        out->oerr = before_out->oerr; /* o is before_out's, refined if it was */
        return 1;
    }
    out->oerr = mapped_origin_error(in, r, o, &far);
    if (far && needs_refining(in, far)) { /* rare: once more for the refined o' */
        o = refined_origin(in, r->o, o);
        out->o = o; /* dr_ray_setup's other fields depend on d alone */
        out->oerr = mapped_origin_error(in, r, o, &far);
    }
    return 1;
}

#if DURER_FEATURE_RENDER
/* A bundle's origins mapped four at a time in AVX2 lanes (lanes.h): each
 * lane dr_mat_point's and mapped_origin_error's operations, so the scalar
 * bits.  A lane whose row is far (row_residual_bound's other path) is left
 * to the scalar map. */
#ifdef DR_LANES
/* row_residual_bound's common path; *far gets the lanes of its other one */
DR_LANES_FN __m256d lanes_residual_bound(const double row[4], __m256d px, __m256d py, __m256d pz, __m256d o, int *far)
{
    __m256d a = _mm256_mul_pd(_mm256_set1_pd(row[0]), px), b = _mm256_mul_pd(_mm256_set1_pd(row[1]), py),
            c = _mm256_mul_pd(_mm256_set1_pd(row[2]), pz);
    __m256d lin = _mm256_add_pd(_mm256_add_pd(dr_lanes_abs(a), dr_lanes_abs(b)), dr_lanes_abs(c));
    __m256d t = _mm256_set1_pd(fabs(row[3]));
    __m256d res = _mm256_sub_pd(_mm256_add_pd(_mm256_add_pd(_mm256_add_pd(a, b), c), _mm256_set1_pd(row[3])), o);
    *far |= _mm256_movemask_pd(_mm256_cmp_pd(t, _mm256_mul_pd(_mm256_set1_pd(256), lin), _CMP_GT_OQ));
    return dr_lanes_bound_up(_mm256_add_pd(_mm256_mul_pd(dr_lanes_abs(res), _mm256_set1_pd(1 + DR_ROUNDOFF)),
                                           _mm256_mul_pd(_mm256_set1_pd(dr_gamma(4)), _mm256_add_pd(lin, t))));
}
/* |v[a]| res_x + |v[a + 1]| res_y + |v[a + 2]| res_z, bounded up */
DR_LANES_FN __m256d lanes_error_row(const double *v, __m256d rx, __m256d ry, __m256d rz)
{
    return dr_lanes_bound_up(_mm256_add_pd(
        _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(fabs(v[0])), rx), _mm256_mul_pd(_mm256_set1_pd(fabs(v[1])), ry)),
        _mm256_mul_pd(_mm256_set1_pd(fabs(v[2])), rz)));
}
/* Four rays' o' (o[axis][lane]) and their bounds (err), with lane masks
 * *finite (osum finite) and *far (some row far). */
DR_LANES_TARGET static void map_origins4(const dr_instance *in, const dr_ray *const q[DR_LANES], double o[3][DR_LANES],
                                         double err[3][DR_LANES], int *finite, int *far)
{
    const double *v = in->inv, *m = in->m;
    const __m256d quarter = _mm256_set1_pd(0.25), grow = _mm256_set1_pd(1 + 0x1p-9);
    __m256d ox = _mm256_set_pd(q[3]->o.x, q[2]->o.x, q[1]->o.x, q[0]->o.x);
    __m256d oy = _mm256_set_pd(q[3]->o.y, q[2]->o.y, q[1]->o.y, q[0]->o.y);
    __m256d oz = _mm256_set_pd(q[3]->o.z, q[2]->o.z, q[1]->o.z, q[0]->o.z);
    __m256d px = _mm256_add_pd(dr_lanes_row(v, ox, oy, oz), _mm256_set1_pd(v[3]));
    __m256d py = _mm256_add_pd(dr_lanes_row(v + 4, ox, oy, oz), _mm256_set1_pd(v[7]));
    __m256d pz = _mm256_add_pd(dr_lanes_row(v + 8, ox, oy, oz), _mm256_set1_pd(v[11]));
    __m256d osum =
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(quarter, dr_lanes_abs(px)), _mm256_mul_pd(quarter, dr_lanes_abs(py))),
                      _mm256_mul_pd(quarter, dr_lanes_abs(pz)));
    __m256d rx, ry, rz;
    *far = 0;
    *finite = _mm256_movemask_pd(_mm256_cmp_pd(osum, _mm256_set1_pd(INFINITY), _CMP_LT_OQ));
    rx = lanes_residual_bound(m, px, py, pz, ox, far);
    ry = lanes_residual_bound(m + 4, px, py, pz, oy, far);
    rz = lanes_residual_bound(m + 8, px, py, pz, oz, far);
    rx = _mm256_mul_pd(_mm256_add_pd(rx, _mm256_set_pd(q[3]->oerr.x, q[2]->oerr.x, q[1]->oerr.x, q[0]->oerr.x)), grow);
    ry = _mm256_mul_pd(_mm256_add_pd(ry, _mm256_set_pd(q[3]->oerr.y, q[2]->oerr.y, q[1]->oerr.y, q[0]->oerr.y)), grow);
    rz = _mm256_mul_pd(_mm256_add_pd(rz, _mm256_set_pd(q[3]->oerr.z, q[2]->oerr.z, q[1]->oerr.z, q[0]->oerr.z)), grow);
    _mm256_storeu_pd(o[0], px);
    _mm256_storeu_pd(o[1], py);
    _mm256_storeu_pd(o[2], pz);
    _mm256_storeu_pd(err[0], lanes_error_row(v, rx, ry, rz));
    _mm256_storeu_pd(err[1], lanes_error_row(v + 4, rx, ry, rz));
    _mm256_storeu_pd(err[2], lanes_error_row(v + 8, rx, ry, rz));
}

/* Four rays' mapped directions and dr_ray_setup's fields of them, each
 * lane by dr_mat_vector's and dr_ray_setup's operations: the axis of
 * largest |d| by its comparisons, the others after it (swapped where d
 * points down that axis), picked by blends; the mask of the lanes whose
 * direction needs no scale (dsum finite and above 0) is returned. */
typedef struct direction_lanes {
    double d[3][DR_LANES], inv[3][DR_LANES], sx[DR_LANES], sy[DR_LANES], sz[DR_LANES];
    int kz0, kz1, swap; /* lane masks: kz 0, kz 1 (else 2), kx and ky swapped */
} direction_lanes;

DR_LANES_TARGET static int map_directions4(const dr_instance *in, const dr_ray *const q[DR_LANES], direction_lanes *out)
{
    const double *v = in->inv;
    const __m256d quarter = _mm256_set1_pd(0.25), one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
    __m256d dx = _mm256_set_pd(q[3]->d.x, q[2]->d.x, q[1]->d.x, q[0]->d.x);
    __m256d dy = _mm256_set_pd(q[3]->d.y, q[2]->d.y, q[1]->d.y, q[0]->d.y);
    __m256d dz = _mm256_set_pd(q[3]->d.z, q[2]->d.z, q[1]->d.z, q[0]->d.z);
    __m256d px = dr_lanes_row(v, dx, dy, dz), py = dr_lanes_row(v + 4, dx, dy, dz),
            pz = dr_lanes_row(v + 8, dx, dy, dz);
    __m256d ax = dr_lanes_abs(px), ay = dr_lanes_abs(py), az = dr_lanes_abs(pz);
    __m256d dsum = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(quarter, ax), _mm256_mul_pd(quarter, ay)),
                                 _mm256_mul_pd(quarter, az));
    __m256d ok =
        _mm256_and_pd(_mm256_cmp_pd(dsum, _mm256_set1_pd(INFINITY), _CMP_LT_OQ), _mm256_cmp_pd(dsum, zero, _CMP_GT_OQ));
    __m256d ix = _mm256_div_pd(one, px), iy = _mm256_div_pd(one, py), iz = _mm256_div_pd(one, pz);
    /* kz = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2) */
    __m256d gxy = _mm256_cmp_pd(ax, ay, _CMP_GT_OQ);
    __m256d kz0 = _mm256_and_pd(gxy, _mm256_cmp_pd(ax, az, _CMP_GT_OQ));
    __m256d kz1 = _mm256_andnot_pd(gxy, _mm256_cmp_pd(ay, az, _CMP_GT_OQ));
    /* d[kz], d[kx], d[ky] with kx = kz + 1, ky = kz + 2 (mod 3) */
    __m256d along = _mm256_blendv_pd(_mm256_blendv_pd(pz, py, kz1), px, kz0);
    __m256d nx = _mm256_blendv_pd(_mm256_blendv_pd(px, pz, kz1), py, kz0);
    __m256d ny = _mm256_blendv_pd(_mm256_blendv_pd(py, px, kz1), pz, kz0);
    __m256d swap = _mm256_cmp_pd(along, zero, _CMP_LT_OQ);
    _mm256_storeu_pd(out->d[0], px);
    _mm256_storeu_pd(out->d[1], py);
    _mm256_storeu_pd(out->d[2], pz);
    _mm256_storeu_pd(out->inv[0], ix);
    _mm256_storeu_pd(out->inv[1], iy);
    _mm256_storeu_pd(out->inv[2], iz);
    _mm256_storeu_pd(out->sx, _mm256_div_pd(_mm256_blendv_pd(nx, ny, swap), along));
    _mm256_storeu_pd(out->sy, _mm256_div_pd(_mm256_blendv_pd(ny, nx, swap), along));
    _mm256_storeu_pd(out->sz, _mm256_blendv_pd(_mm256_blendv_pd(iz, iy, kz1), ix, kz0));
    out->kz0 = _mm256_movemask_pd(kz0);
    out->kz1 = _mm256_movemask_pd(kz1);
    out->swap = _mm256_movemask_pd(swap);
    return _mm256_movemask_pd(ok);
}

/* Lane m of l as ray *out's set-up, about origin o with bound oerr. */
static void direction_from_lanes(const direction_lanes *l, int m, durer_vec3 o, durer_vec3 oerr, dr_ray *out)
{
    int kz = l->kz0 >> m & 1 ? 0 : l->kz1 >> m & 1 ? 1 : 2, kx = (kz + 1) % 3, ky = (kx + 1) % 3;
    out->o = o;
    out->d = dr_v3(l->d[0][m], l->d[1][m], l->d[2][m]);
    out->inv_d = dr_v3(l->inv[0][m], l->inv[1][m], l->inv[2][m]);
    out->kz = kz;
    out->kx = l->swap >> m & 1 ? ky : kx;
    out->ky = l->swap >> m & 1 ? kx : ky;
    out->sx = l->sx[m];
    out->sy = l->sy[m];
    out->sz = l->sz[m];
    out->oerr = oerr;
}
#endif

/* Ray i mapped after the last ray kept (dr_instance_rays' ray-by-ray step). */
static void instance_ray_step(const dr_instance *in, const dr_ray *r, int i, dr_ray *out, int *kept, uint64_t *scaled,
                              int *k)
{
    double pow2;
    if (!dr_instance_ray_after(in, &r[i], *k ? &r[kept[*k - 1]] : NULL, *k ? &out[*k - 1] : NULL, &out[*k], &pow2))
        return;
    if (pow2 != 1) *scaled |= (uint64_t)1 << i;
    else kept[(*k)++] = i;
}

#ifdef DR_LANES
/* dr_instance_rays over distinct origins, four at a time from *j while
 * four are left (an orthographic camera's). */
static void origin_lanes_map(const dr_instance *in, const dr_ray *r, const int *idx, int n, dr_ray *out, int *kept,
                             uint64_t *scaled, int *jp, int *kp)
{
    int j, k = *kp, m;
    for (j = *jp; j + DR_LANES <= n; j += DR_LANES) {
        const dr_ray *q[DR_LANES] = {&r[idx[j]], &r[idx[j + 1]], &r[idx[j + 2]], &r[idx[j + 3]]};
        double o[3][DR_LANES], err[3][DR_LANES], pow2;
        int finite, far;
        map_origins4(in, q, o, err, &finite, &far);
        for (m = 0; m < DR_LANES; m++) {
            const dr_ray *ri = q[m], *before = k ? &r[kept[k - 1]] : NULL;
            int i = idx[j + m];
            if (far >> m & 1) { /* row_residual_bound's other path: the scalar map */
                instance_ray_step(in, r, i, out, kept, scaled, &k);
                continue;
            }
            if (!(finite >> m & 1) ||
                !instance_direction(in, ri, dr_v3(o[0][m], o[1][m], o[2][m]), before && dr_same_bits3(before->d, ri->d),
                                    k ? &out[k - 1] : NULL, &out[k], &pow2))
                continue;
            out[k].oerr = dr_v3(err[0][m], err[1][m], err[2][m]);
            if (pow2 != 1) *scaled |= (uint64_t)1 << i;
            else kept[k++] = i;
        }
    }
    *jp = j;
    *kp = k;
}
#endif

/* Each ray idx[j] mapped as dr_instance_ray_after maps it after the last
 * ray kept (the same bits: both maps are functions of the ray alone):
 * out[0..k) are the rays mapped with scale 1, of r[kept[0..k)], in order;
 * the rays that need a scale are in *scaled, to be taken ray by ray; the
 * rest meet nothing in the child.  Returns k.  Rays of distinct origins
 * (an orthographic camera's) map them in lanes; rays of one (a
 * perspective camera's) map it once, and their directions in lanes. */
int dr_instance_rays(const dr_instance *in, const dr_ray *r, const int *idx, int n, dr_ray *out, int *kept,
                     uint64_t *scaled)
{
    int k = 0, j = 0;
    *scaled = 0;
#ifdef DR_LANES
    if (n >= DR_LANES && dr_lanes_here()) {
        int m;
        if (!dr_same_bits3(r[idx[0]].o, r[idx[1]].o)) {
            origin_lanes_map(in, r, idx, n, out, kept, scaled, &j, &k);
        } else { /* one origin: mapped once, by the first ray kept; the directions in lanes */
            for (; j < n && !k; j++) instance_ray_step(in, r, idx[j], out, kept, scaled, &k);
            for (; k && j + DR_LANES <= n; j += DR_LANES) {
                const dr_ray *q[DR_LANES] = {&r[idx[j]], &r[idx[j + 1]], &r[idx[j + 2]], &r[idx[j + 3]]};
                const dr_ray *first = &r[kept[0]];
                direction_lanes l;
                int ok = map_directions4(in, q, &l);
                for (m = 0; m < DR_LANES; m++)
                    if (ok >> m & 1 && dr_same_bits3(q[m]->o, first->o) && dr_same_bits3(q[m]->oerr, first->oerr)) {
                        direction_from_lanes(&l, m, out[0].o, out[0].oerr, &out[k]);
                        kept[k++] = idx[j + m];
                    } else {
                        instance_ray_step(in, r, idx[j + m], out, kept, scaled, &k);
                    }
            }
        }
    }
#endif
    for (; j < n; j++) instance_ray_step(in, r, idx[j], out, kept, scaled, &k);
    return k;
}
#endif

int dr_object_intersect(const durer_scene *s, uint32_t id, const dr_ray *r, double tmin, double tmax, dr_hit *h)
{
    const dr_object *o = &s->objects[id];
    if (!dr_shape_ops_of(o->type)->intersect(s, o, r, tmin, tmax, h)) return 0;
    dr_object_hit_ids(s, id, h);
    return 1;
}

/* Through an instance: map the ray in, intersect the child group, map the
 * normal back out by M^-T.  With DURER_TRANSFORM_NORMALIZED (the lecture's
 * option 2) the object-space direction is normalised and t rescaled.  The
 * child's t is the world t times pow2 (dr_instance_ray) times len (the
 * normalised length), kept apart so that neither overflows alone. */
static int instance_intersect(const durer_scene *s, uint32_t id, const dr_ray *r, double tmin, double tmax, dr_hit *h,
                              int any)
{
    const dr_instance *in = &s->instances[id];
    dr_ray local;
    double pow2, len = 1;
    int want_surface = !any; /* an any-hit query publishes nothing */
    if (!dr_instance_ray(in, r, &local, &pow2)) return 0;
    if (DR_METHOD(s->methods.transform, DURER_TRANSFORM_UNNORMALIZED) == DURER_TRANSFORM_NORMALIZED) {
        /* |d| by its largest component first, so that it cannot overflow */
        double m = dr_max_abs3(local.d);
        len = m * dr_length(dr_scale(local.d, 1.0 / m));
        if (!(len > 0 && len < INFINITY)) return 0;
        durer_vec3 oerr = local.oerr;
        dr_ray_setup(&local, local.o, dr_scale(local.d, 1.0 / len));
        local.oerr = oerr;
    }
    if (pow2 == 1 && len == 1) {
        if (!dr_group_intersect(s, in->child, &local, tmin, tmax, h, any)) return 0;
        dr_instance_hit_out(s, id, &local, h, want_surface);
        return 1;
    } else {
        /* Every local t whose world t (rounded) is below tmax is below
         * tmax pow2 len exactly, so below that product rounded up: a hit at
         * t is then found again with tmax = t.  What the wider window lets
         * in beyond tmax is refused in world units below; an any-hit query
         * that found only such a hit asks for the closest. */
        double lo = tmin * pow2 * len, hi = nextafter(tmax * pow2 * len, INFINITY);
        /* Only local t whose world t is finite: a closest local hit past
         * that (a direction of 1e-308 scaled up by 1e308) would be refused
         * below and hide the hits behind it, which any-hit queries see. */
        double edge = DBL_MAX * pow2 * len, t, local_t;
        dr_hit first = *h;
        if (lo < -edge) lo = -edge;
        if (hi > edge) hi = edge;
        for (;;) {
            if (!dr_group_intersect(s, in->child, &local, lo, hi, h, any)) return 0;
            t = h->t / len / pow2;
            if (t > tmin && t < tmax) break;
            local_t = h->t;
            *h = first;
            if (!(t > tmin)) {
                /* The rounded lo let in a hit whose world t is tmin or
                 * less (a ray entering a box at tmin exactly): so is every
                 * local t up to it (t/len/pow2 is monotone).  Look again
                 * beyond it, or the exit behind it is lost. */
                if (!(local_t > lo)) return 0; /* no progress: never loop */
                lo = local_t;
            } else if (any) {
                any = 0; /* an any-hit past tmax: ask for the closest */
            } else {
                return 0; /* the closest is past tmax, and so is all else */
            }
        }
        dr_instance_hit_out(s, id, &local, h, want_surface); /* with the child's t */
        h->t = t;
    }
    return 1;
}

void dr_instance_hit_out(const durer_scene *s, uint32_t id, const dr_ray *local, dr_hit *h, int want_surface)
{
    const dr_instance *in = &s->instances[id];
    if (want_surface) dr_hit_surface(s, local, h);
    h->n = dr_mat_normal(in->inv, h->n);
    if (want_surface) dr_mat_point_error(in->m, h->p, h->perr, &h->p, &h->perr);
    if (h->instance == DURER_INVALID_ID) h->instance = id;
}

#if DURER_FEATURE_RENDER
#ifdef DR_LANES
/* dr_mat_point_error on four hits' p and perr, each lane by its
 * operations in their order (the same bits). */
DR_LANES_TARGET static void point_error4(const double m[16], dr_hit *const q[DR_LANES])
{
    const __m256d g = _mm256_set1_pd(dr_gamma(4)), kk = _mm256_set1_pd(1 + dr_gamma(4));
    __m256d px = _mm256_set_pd(q[3]->p.x, q[2]->p.x, q[1]->p.x, q[0]->p.x);
    __m256d py = _mm256_set_pd(q[3]->p.y, q[2]->p.y, q[1]->p.y, q[0]->p.y);
    __m256d pz = _mm256_set_pd(q[3]->p.z, q[2]->p.z, q[1]->p.z, q[0]->p.z);
    __m256d ex = _mm256_set_pd(q[3]->perr.x, q[2]->perr.x, q[1]->perr.x, q[0]->perr.x);
    __m256d ey = _mm256_set_pd(q[3]->perr.y, q[2]->perr.y, q[1]->perr.y, q[0]->perr.y);
    __m256d ez = _mm256_set_pd(q[3]->perr.z, q[2]->perr.z, q[1]->perr.z, q[0]->perr.z);
    __m256d ax = dr_lanes_abs(px), ay = dr_lanes_abs(py), az = dr_lanes_abs(pz);
    double o[3][DR_LANES], oe[3][DR_LANES];
    int i, l;
    for (i = 0; i < 3; i++) {
        const double *r = m + 4 * i, am[4] = {fabs(r[0]), fabs(r[1]), fabs(r[2]), fabs(r[3])};
        __m256d mag = _mm256_add_pd(dr_lanes_row(am, ax, ay, az), _mm256_set1_pd(am[3]));
        _mm256_storeu_pd(o[i], _mm256_add_pd(dr_lanes_row(r, px, py, pz), _mm256_set1_pd(r[3])));
        _mm256_storeu_pd(oe[i], dr_lanes_bound_up(_mm256_add_pd(_mm256_mul_pd(g, mag),
                                                                _mm256_mul_pd(kk, dr_lanes_row(am, ex, ey, ez)))));
    }
    for (l = 0; l < DR_LANES; l++) {
        q[l]->p = dr_v3(o[0][l], o[1][l], o[2][l]);
        q[l]->perr = dr_v3(oe[0][l], oe[1][l], oe[2][l]);
    }
}
#endif

void dr_instance_hits_out(const durer_scene *s, uint32_t id, const dr_ray *local, dr_hit *h, const int *found, int n)
{
    int j;
#ifdef DR_LANES
    if (n >= DR_LANES && dr_lanes_here()) {
        const dr_instance *in = &s->instances[id];
        dr_hit *q[DR_BUNDLE_MAX];
        int k = 0, c;
        for (j = 0; j < n; j++) /* dr_instance_hit_out's steps but the point's map */
            if (found[j]) {
                dr_hit_surface(s, &local[j], &h[j]);
                h[j].n = dr_mat_normal(in->inv, h[j].n);
                if (h[j].instance == DURER_INVALID_ID) h[j].instance = id;
                q[k++] = &h[j];
            }
        for (c = 0; c + DR_LANES <= k; c += DR_LANES) point_error4(in->m, q + c);
        for (; c < k; c++) dr_mat_point_error(in->m, q[c]->p, q[c]->perr, &q[c]->p, &q[c]->perr);
        return;
    }
#endif
    for (j = 0; j < n; j++)
        if (found[j]) dr_instance_hit_out(s, id, &local[j], &h[j], 1);
}
#endif

void dr_hit_surface(const durer_scene *s, const dr_ray *r, dr_hit *h)
{
    /* an instance's hit has been mapped out with its own already; a world
     * copy's is the copy's own (world.c) */
    if (h->instance == DURER_INVALID_ID) {
        const dr_object *o = &s->objects[h->object];
        dr_shape_ops_of(o->type)->surface(s, o, r, h);
    } else if (h->world_copy != DURER_INVALID_ID) {
        dr_world_surface(s, r, h);
    }
}

int dr_member_intersect(const durer_scene *s, const durer_member *m, const dr_ray *r, double tmin, double tmax,
                        dr_hit *h, int any)
{
    if (m->kind == DURER_MEMBER_OBJECT) return dr_object_intersect(s, m->id, r, tmin, tmax, h);
    if ((int)m->kind == DR_MEMBER_WORLD) return dr_world_intersect(s, m->id, r, tmin, tmax, h);
    return instance_intersect(s, m->id, r, tmin, tmax, h, any);
}

int dr_group_intersect(const durer_scene *s, uint32_t gi, const dr_ray *r, double tmin, double tmax, dr_hit *h, int any)
{
    const dr_group *g = gi == DURER_ROOT_GROUP ? dr_world_root(s) : &s->groups[gi];
    return dr_accel_group_intersect(s, g, r, tmin, tmax, h, any);
}

/* The root's hit for durer_cast and durer_occluded.  A root that is one
 * mesh with a structure (dr_lone_mesh) goes to its mesh level straight,
 * which the loop over its members (none.c) would reach through three calls
 * more: the same call, the same ids.  Compiled for size, the loop. */
static inline int root_intersect(const durer_scene *s, const dr_ray *r, double tmin, double tmax, dr_hit *h, int any)
{
#ifndef __OPTIMIZE_SIZE__
    const dr_group *g = dr_world_root(s);
    const dr_object *o = dr_lone_mesh(s, g);
    if (o) {
        if (!dr_mesh_accel_intersect(s, o, r, tmin, tmax, h)) return 0;
        dr_object_hit_ids(s, g->members[0].id, h);
        return 1;
    }
    return dr_accel_group_intersect(s, g, r, tmin, tmax, h, any);
#else
    return dr_group_intersect(s, DURER_ROOT_GROUP, r, tmin, tmax, h, any);
#endif
}

RAY_HELPER int ray_problem(const durer_scene *s, const durer_ray *ray)
{
    if (!s || !ray) return DURER_ERROR_INVALID_ARGUMENT;
    if (!s->committed) return DURER_ERROR_NOT_COMMITTED;
    /* x - x is 0 for every finite x and NaN for the rest: one test for six */
    if ((ray->origin.x - ray->origin.x) + (ray->origin.y - ray->origin.y) + (ray->origin.z - ray->origin.z) +
            (ray->direction.x - ray->direction.x) + (ray->direction.y - ray->direction.y) +
            (ray->direction.z - ray->direction.z) !=
        0)
        return DURER_ERROR_INVALID_ARGUMENT;
    if (ray->direction.x == 0 && ray->direction.y == 0 && ray->direction.z == 0) return DURER_ERROR_INVALID_ARGUMENT;
    if (!(ray->tmin <= ray->tmax)) return DURER_ERROR_INVALID_ARGUMENT; /* a NaN end, or tmin > tmax: one test */
    return DURER_OK;
}

#ifndef __OPTIMIZE_SIZE__
int dr_ray_problem(const durer_scene *s, const durer_ray *ray) { return ray_problem(s, ray); }
#endif

int durer_cast(const durer_scene *s, const durer_ray *ray, durer_hit *hit)
{
    dr_ray r;
    dr_hit h;
    int bad = ray_problem(s, ray);
    if (bad) return bad;
    if (!hit) return DURER_ERROR_INVALID_ARGUMENT;
    ray_setup(&r, ray->origin, ray->direction);
    h.u = h.v = 0;
    h.prim = 0;
    /* Kernels take tmin < t < tmax; the API's tmax is inclusive (dr_next_up:
     * nextafter without the libm call, a tenth of the cast's own cost). */
    if (!root_intersect(s, &r, ray->tmin, dr_next_up(ray->tmax), &h, 0)) {
        hit->t = INFINITY; /* a miss, as durer_spawn_ray tells it */
        return DURER_MISS;
    }
    dr_hit_publish(s, &r, ray, &h, 1, hit);
    return DURER_HIT;
}

void dr_hit_publish(const durer_scene *s, const dr_ray *r, const durer_ray *ray, dr_hit *hp, int with_error,
                    durer_hit *hit)
{
    const dr_hit *h0 = hp;
    if (with_error) dr_hit_surface(s, r, hp);
    hit->t = h0->t;
    hit->object_id = h0->object;
    hit->primitive_index = h0->prim;
    hit->instance_id = h0->instance;
    hit->material_id = h0->material;
    hit->point = dr_add(ray->origin, dr_scale(ray->direction, h0->t));
    hit->normal = dr_normalize(h0->n);
    hit->u = h0->u;
    hit->v = h0->v;
    hit->front_face = dr_dot(ray->direction, hit->normal) < 0;
    /* |point - p| in floating point is within a factor 1 + u of itself;
     * durer_render without shadows has no use for the bound */
    if (with_error) {
        const double k = (1 + DR_ROUNDOFF) * (1 + 0x1p-50), tiny = 0x1p-1074; /* dr_bound_up, folded */
        hit->point_error.x = (fabs(hit->point.x - h0->p.x) + h0->perr.x) * k + tiny;
        hit->point_error.y = (fabs(hit->point.y - h0->p.y) + h0->perr.y) * k + tiny;
        hit->point_error.z = (fabs(hit->point.z - h0->p.z) + h0->perr.z) * k + tiny;
    } else {
        hit->point_error = dr_v3(NAN, NAN, NAN);
    }
}

int durer_occluded(const durer_scene *s, const durer_ray *ray)
{
    dr_ray r;
    dr_hit h;
    int bad = ray_problem(s, ray);
    if (bad) return bad;
    ray_setup(&r, ray->origin, ray->direction);
    return root_intersect(s, &r, ray->tmin, dr_next_up(ray->tmax), &h, 1) ? DURER_HIT : DURER_MISS;
}

durer_status durer_scene_bounds(const durer_scene *s, durer_box *out)
{
    const dr_group *root;
    size_t k;
    if (!s || !out) return DURER_ERROR_INVALID_ARGUMENT;
    if (!s->committed) return DURER_ERROR_NOT_COMMITTED;
    root = &s->groups[DURER_ROOT_GROUP];
    *out = dr_box_empty();
    for (k = 0; k < root->count; k++)
        if (dr_box_is_finite(&root->member_bounds[k])) dr_box_union(out, &root->member_bounds[k]);
    return DURER_OK;
}
