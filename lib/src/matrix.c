/* matrix.c -- affine 4x4 matrices, row-major, acting on column vectors. */
#include "bounds.h"
#include "feature_set.h"
#include "matrix.h"
#include "vec.h"

void dr_mat_identity(double m[16])
{
    int i;
    for (i = 0; i < 16; i++) m[i] = (i % 5 == 0) ? 1.0 : 0.0;
}

#if DR_MAT_MUL_BUILT /* feature_set.h */
void dr_mat_mul(const double a[16], const double b[16], double out[16])
{
    double r[16];
    int i, j, k;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            double sum = 0;
            for (k = 0; k < 4; k++) sum += a[i * 4 + k] * b[k * 4 + j];
            r[i * 4 + j] = sum;
        }
    for (i = 0; i < 16; i++) out[i] = r[i];
}
#endif

/* max over rows of |a| + |b| + |c|, of the linear part (the infinity norm) */
static double row_norm(const double m[16])
{
    double n = 0;
    int i;
    for (i = 0; i < 3; i++) n = fmax(n, fabs(m[4 * i]) + fabs(m[4 * i + 1]) + fabs(m[4 * i + 2]));
    return n;
}

/* Inverse of [A t; 0 1] is [A^-1, -A^-1 t; 0 1]; A^-1 by cofactors. */
int dr_mat_inverse(const double m[16], double inv[16])
{
    double a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9], k = m[10];
    double c00 = e * k - f * h, c01 = f * g - d * k, c02 = d * h - e * g;
    double det = a * c00 + b * c01 + c * c02;
    double r[16];
    int i;
    for (i = 0; i < 16; i++)
        if (!isfinite(m[i])) return 0;
    if (m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1) return 0;
    if (det == 0 || !isfinite(det) || !isfinite(1.0 / det)) return 0;
    r[0] = c00 / det;
    r[1] = (c * h - b * k) / det;
    r[2] = (b * f - c * e) / det;
    r[4] = c01 / det;
    r[5] = (a * k - c * g) / det;
    r[6] = (c * d - a * f) / det;
    r[8] = c02 / det;
    r[9] = (b * g - a * h) / det;
    r[10] = (a * e - b * d) / det;
    r[3] = -(r[0] * m[3] + r[1] * m[7] + r[2] * m[11]);
    r[7] = -(r[4] * m[3] + r[5] * m[7] + r[6] * m[11]);
    r[11] = -(r[8] * m[3] + r[9] * m[7] + r[10] * m[11]);
    r[12] = r[13] = r[14] = 0;
    r[15] = 1;
    for (i = 0; i < 16; i++)
        if (!isfinite(r[i])) return 0;
    /* Nearly singular is singular too: a ray mapped by an inverse of
     * condition number c carries c times its rounding, and past
     * DR_MAX_CONDITION object space holds nothing but that rounding (the
     * fuzzer's 1e-81 scales "hit" boxes the ray passes 60 units from). */
    if (!(row_norm(m) * row_norm(r) <= DR_MAX_CONDITION)) return 0;
    /* A rank-deficient A can give cofactors and det of rounding noise alike,
     * and an "inverse" of moderate size: A A^-1 must be I to 2^-10 (a true
     * inverse of condition c is good to about c 2^-53 <= 2^-13). */
    for (i = 0; i < 3; i++) {
        int j;
        for (j = 0; j < 3; j++) {
            double p = m[4 * i] * r[j] + m[4 * i + 1] * r[4 + j] + m[4 * i + 2] * r[8 + j];
            if (!(fabs(p - (i == j)) <= 0x1p-10)) return 0;
        }
    }
    for (i = 0; i < 16; i++) inv[i] = r[i];
    return 1;
}

durer_vec3 dr_mat_point(const double m[16], durer_vec3 p)
{
    return dr_v3(m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3], m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
                 m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]);
}

durer_vec3 dr_mat_vector(const double m[16], durer_vec3 v)
{
    return dr_v3(m[0] * v.x + m[1] * v.y + m[2] * v.z, m[4] * v.x + m[5] * v.y + m[6] * v.z,
                 m[8] * v.x + m[9] * v.y + m[10] * v.z);
}

durer_vec3 dr_mat_normal(const double inv[16], durer_vec3 n)
{
    /* (M^-1)^T n: columns of inv as rows. */
    return dr_v3(inv[0] * n.x + inv[4] * n.y + inv[8] * n.z, inv[1] * n.x + inv[5] * n.y + inv[9] * n.z,
                 inv[2] * n.x + inv[6] * n.y + inv[10] * n.z);
}

durer_box dr_mat_box(const double m[16], durer_box b)
{
    durer_box out = dr_box_empty();
    int i;
    if (b.min.x > b.max.x || b.min.y > b.max.y || b.min.z > b.max.z) return out;
    if (!dr_box_is_finite(&b)) return dr_box_infinite();
    for (i = 0; i < 8; i++) {
        durer_vec3 c = dr_v3(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z);
        dr_box_grow(&out, dr_mat_point(m, c));
    }
    /* Rounding in the corner transform may shave the true extent by a few
     * ulps; widen by a relative 1e-12 so bounds stay conservative. */
    {
        durer_vec3 pad = dr_scale(dr_add(dr_vmax(dr_neg(out.min), out.min), dr_vmax(dr_neg(out.max), out.max)), 1e-12);
        out.min = dr_sub(out.min, pad);
        out.max = dr_add(out.max, pad);
    }
    return out;
}
