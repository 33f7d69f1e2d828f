/* slab_avx2.h -- slab.h's one-box test (dr_box_meets) in AVX2 double
 * lanes, x y z side by side: the mesh BVH's bounds test before its AVX2
 * walk (bvh/mesh.c).  The same operations as dr_slab_axis and dr_slab_clip
 * on each axis, so the same answer: max_pd(a, t) is `a > t ? a : t` (a NaN
 * a gives t) and min_pd(c, t) is `c < t ? c : t`, and the axes' clips are
 * taken together, which ends empty exactly when one after the other does
 * (tmin only grows, tmax only shrinks).  The fourth lane's 1/d is NaN: no
 * constraint.  Masked loads, not _mm256_set_pd: valgrind 3.19 cannot run
 * the VEX movq that gcc 12 makes of the latter.  About a third of the scalar form's instructions, which
 * cannot leave early: a ray that misses a box usually passes two axes. */
#ifndef DURER_ACCEL_SLAB_AVX2_H
#define DURER_ACCEL_SLAB_AVX2_H

#include "accel/bvh/box_ray.h"
#include "accel/slab.h"

#ifdef DR_BVH_AVX2
DR_AVX2 static inline int dr_box_meets_avx2(const dr_ray *r, const durer_box *b, double magnitude, double tmin,
                                            double tmax)
{
    const double o3[3] = {r->o.x, r->o.y, r->o.z};
    const __m256d sign = _mm256_set1_pd(-0.0), nan = _mm256_set1_pd(NAN);
    const __m256i xyz = _mm256_set_epi64x(0, -1, -1, -1); /* three doubles read, the fourth lane 0 */
    const __m256d o = _mm256_maskload_pd(&r->o.x, xyz), d = _mm256_maskload_pd(&r->d.x, xyz);
    const __m256d inv = _mm256_blend_pd(_mm256_maskload_pd(&r->inv_d.x, xyz), nan, 8);
    const __m256d lo = _mm256_maskload_pd(&b->min.x, xyz), hi = _mm256_maskload_pd(&b->max.x, xyz);
    __m256d slack, toward_far, mag, q, a, c;
    __m128d t0, t1;
    if (_mm256_movemask_pd(_mm256_cmp_pd(lo, hi, _CMP_GT_OQ)) & 7) return 0; /* an empty box */
    slack = _mm256_set1_pd(dr_slab_slack(o3, magnitude));
    /* dr_slab_axis: copysign(slack, inv); 1/d where it has the bits, else NaN */
    toward_far = _mm256_or_pd(slack, _mm256_and_pd(inv, sign));
    mag = _mm256_andnot_pd(sign, inv);
    q = _mm256_or_pd(_mm256_and_pd(_mm256_cmp_pd(mag, _mm256_set1_pd(DBL_MIN), _CMP_GE_OQ),
                                   _mm256_cmp_pd(mag, _mm256_set1_pd(DBL_MAX), _CMP_LE_OQ)),
                     _mm256_cmp_pd(d, _mm256_setzero_pd(), _CMP_EQ_OQ));
    q = _mm256_blendv_pd(nan, inv, q);
    /* dr_slab_clip: the near plane is the max where 1/d is negative */
    a = _mm256_sub_pd(_mm256_mul_pd(_mm256_sub_pd(_mm256_blendv_pd(lo, hi, inv), _mm256_add_pd(o, toward_far)), q),
                      _mm256_set1_pd(DR_SLAB_TINY));
    c = _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(_mm256_blendv_pd(hi, lo, inv), _mm256_sub_pd(o, toward_far)), q),
                      _mm256_set1_pd(DR_SLAB_TINY));
    a = _mm256_max_pd(a, _mm256_set1_pd(tmin));
    c = _mm256_min_pd(c, _mm256_set1_pd(tmax));
    t0 = _mm_max_pd(_mm256_castpd256_pd128(a), _mm256_extractf128_pd(a, 1));
    t1 = _mm_min_pd(_mm256_castpd256_pd128(c), _mm256_extractf128_pd(c, 1));
    t0 = _mm_max_sd(t0, _mm_unpackhi_pd(t0, t0));
    t1 = _mm_min_sd(t1, _mm_unpackhi_pd(t1, t1));
    return _mm_comile_sd(t0, t1);
}
#endif

#endif
