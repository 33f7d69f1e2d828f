/*
 * lanes.h -- four doubles at a time in AVX2 lanes, for the render's
 * bundles: each lane takes the scalar code's IEEE operations in their
 * order (no FMA: the target adds AVX2 alone, and the build turns
 * contraction off), absolute values by the sign bit, comparisons ordered
 * (false for NaN) as the scalar ones, so each lane's result is the scalar
 * bits.  Compiled by function (DR_LANES_FN, target attribute) and chosen at
 * run time (dr_lanes_here), so the library still runs on any x86-64;
 * elsewhere, and under -Os, DR_LANES is not defined and the scalar code
 * alone is built.
 */
#ifndef DURER_LANES_H
#define DURER_LANES_H

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__OPTIMIZE_SIZE__) && !defined(DR_ACCEL_PORTABLE)
#include <immintrin.h>
#define DR_LANES 4
#define DR_LANES_TARGET __attribute__((target("avx2")))
#define DR_LANES_FN __attribute__((target("avx2"), always_inline)) static inline

/* Whether this machine runs the lanes. */
static inline int dr_lanes_here(void) { return __builtin_cpu_supports("avx2"); }

DR_LANES_FN __m256d dr_lanes_abs(__m256d x) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x); }
/* m0 x + m1 y + m2 z, left to right */
DR_LANES_FN __m256d dr_lanes_row(const double *m, __m256d x, __m256d y, __m256d z)
{
    return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(m[0]), x), _mm256_mul_pd(_mm256_set1_pd(m[1]), y)),
                         _mm256_mul_pd(_mm256_set1_pd(m[2]), z));
}
/* dr_bound_up (error_bound.h) */
DR_LANES_FN __m256d dr_lanes_bound_up(__m256d b)
{
    return _mm256_add_pd(_mm256_mul_pd(b, _mm256_set1_pd(1 + 0x1p-50)), _mm256_set1_pd(0x1p-1074));
}
#endif

#endif
