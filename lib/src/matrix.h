/*
 * matrix.h -- affine matrices: row-major double[16] acting on column vectors.
 */
#ifndef DURER_MATRIX_H
#define DURER_MATRIX_H

#include "durer.h"

void dr_mat_identity(double m[16]);
void dr_mat_mul(const double a[16], const double b[16], double out[16]); /* out = a b */
/* Inverse of an affine matrix; 0 when singular, not finite, not affine, or
 * nearly singular: condition number ||A|| ||A^-1|| (infinity norm) above
 * DR_MAX_CONDITION, or A A^-1 not I to 2^-10. */
#define DR_MAX_CONDITION 0x1p40
int dr_mat_inverse(const double m[16], double inv[16]);
durer_vec3 dr_mat_point(const double m[16], durer_vec3 p);
durer_vec3 dr_mat_vector(const double m[16], durer_vec3 v);
/* n' = (M^-1)^T n, given inv = M^-1. */
durer_vec3 dr_mat_normal(const double inv[16], durer_vec3 n);
/* Bounds of a box mapped by m (infinite stays infinite). */
durer_box dr_mat_box(const double m[16], durer_box b);
#endif
