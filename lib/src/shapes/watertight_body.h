/* watertight_body.h -- the watertight ray/triangle test (Woop, Benthin &
 * Wald, JCGT 2013), one body for both precisions: watertight.h includes it
 * for double (the triangle kernel and the mesh BVH's inlined leaves),
 * triangle_float.c for float.  Define first:
 *   WT_REAL    the number type
 *   WT_SHEAR   the ray's shear: kx, ky, kz, and ox, oy, oz, sx, sy, sz of
 *              type WT_REAL, and ex, ey, ez: bounds on the origin's own
 *              error on those axes (an instance's map; usually 0)
 *   WT_NAME    the function's name
 *   WT_T(s, t) a kernel t as a double t along the caller's ray
 *   WT_EXACT(eu, ev, ew, ax, ay, bx, by, cx, cy)  the fallback when an edge
 *              function rounded to 0: the paper's higher precision
 *   WT_EXACT_ZEROS_ONLY  1 if WT_EXACT changes only the zero ones (so a
 *              strict sign is final), 0 if it recomputes all three
 *   WT_FLAT(p0, p1, p2)  1 for a degenerate triangle (never hit)
 *   WT_NORMAL_PARAM  optional: more parameters (with their leading comma)
 *              that WT_FLAT may use, e.g. to hand out the normal it found
 *   WT_GAMMA(n)  Higham's gamma(n) of WT_REAL (error_bound.h)
 *   WT_ABS, WT_MAX3, WT_MIN3   |x|, and the largest and smallest of three
 * No include guard; the macros are undefined at the end.
 *
 * Shear and scale so the ray runs along +z from the origin, then three 2D
 * edge functions.  Two triangles sharing an edge compute its function from
 * the same numbers with opposite sign, so no ray slips between them.
 * Rounding is monotonic, so a rounded edge function has the exact sign or
 * is 0; a 0 is recomputed by WT_EXACT, and a value that stays 0 counts as
 * inside.  p0, p1, p2 point at x, y, z of each vertex; a hit has WT_T(t)
 * in (tmin, tmax), and t further than its own error bound beyond tmin
 * (pbrt-v4's deltaT: the rounding of the translated and sheared vertices,
 * of the edge functions and of their weighted sum; docs/accuracy.md), so
 * that a ray spawned off the triangle does not find it again. */
#ifndef WT_NORMAL_PARAM
#define WT_NORMAL_PARAM
#endif
DR_FORCE_INLINE int WT_NAME(const WT_SHEAR *s, const WT_REAL *p0, const WT_REAL *p1, const WT_REAL *p2, double tmin,
                            double tmax, WT_REAL *t, WT_REAL *u, WT_REAL *v WT_NORMAL_PARAM)
{
    WT_REAL az = p0[s->kz] - s->oz, bz = p1[s->kz] - s->oz, cz = p2[s->kz] - s->oz;
    WT_REAL ax = (p0[s->kx] - s->ox) - s->sx * az, ay = (p0[s->ky] - s->oy) - s->sy * az;
    WT_REAL bx = (p1[s->kx] - s->ox) - s->sx * bz, by = (p1[s->ky] - s->oy) - s->sy * bz;
    WT_REAL cx = (p2[s->kx] - s->ox) - s->sx * cz, cy = (p2[s->ky] - s->oy) - s->sy * cz;
    WT_REAL eu = cx * by - cy * bx, ev = ax * cy - ay * cx, ew = bx * ay - by * ax, det, tt;
    /* The tests below combine comparisons with | and & rather than || and
     * &&: one branch each, which matters where outcomes are random.  Where
     * WT_EXACT changes only the zeros, strict signs of opposite sense are a
     * miss whatever the zeros become: most misses leave before the zero test. */
#define WT_MIXED(eu, ev, ew) (((eu < 0) | (ev < 0) | (ew < 0)) & ((eu > 0) | (ev > 0) | (ew > 0)))
    if (WT_EXACT_ZEROS_ONLY && WT_MIXED(eu, ev, ew)) return 0;
    if ((eu == 0) | (ev == 0) | (ew == 0)) {
        WT_EXACT(eu, ev, ew, ax, ay, bx, by, cx, cy);
        if (WT_EXACT_ZEROS_ONLY && WT_MIXED(eu, ev, ew)) return 0;
    }
    if (!WT_EXACT_ZEROS_ONLY && WT_MIXED(eu, ev, ew)) return 0;
#undef WT_MIXED
    det = eu + ev + ew;
    if (det == 0) return 0;
    tt = (eu * (s->sz * az) + ev * (s->sz * bz) + ew * (s->sz * cz)) / det;
    if (!((int)(WT_T(s, tt) > tmin) & (int)(WT_T(s, tt) < tmax))) return 0;
    if (WT_FLAT(p0, p1, p2)) return 0;
    if (!(WT_T(s, WT_MIN3(s->sz * az, s->sz * bz, s->sz * cz) -
                      (WT_GAMMA(3) * WT_ABS(s->sz) * WT_MAX3(WT_ABS(az), WT_ABS(bz), WT_ABS(cz)) +
                       (1 + WT_GAMMA(3)) * WT_ABS(s->sz) * s->ez)) > tmin)) {
        /* Not every vertex is surely beyond tmin along the ray (if they
         * are, so is every point of the triangle, the hit among them: the
         * common case, which needs no more).  pbrt's bound, with the z terms of the x and y shear unscaled (d
         * has any length here; |sx|, |sy| <= 1) and the scaled z for t; the
         * origin's own error adds to the translated coordinates' */
        WT_REAL mz = WT_MAX3(WT_ABS(az), WT_ABS(bz), WT_ABS(cz)), mzt = WT_ABS(s->sz) * mz;
        WT_REAL mx = WT_MAX3(WT_ABS(ax), WT_ABS(bx), WT_ABS(cx)), my = WT_MAX3(WT_ABS(ay), WT_ABS(by), WT_ABS(cy));
        WT_REAL dx = WT_GAMMA(5) * (mx + mz) + (1 + WT_GAMMA(5)) * (s->ex + s->ez);
        WT_REAL dy = WT_GAMMA(5) * (my + mz) + (1 + WT_GAMMA(5)) * (s->ey + s->ez);
        WT_REAL dz = WT_GAMMA(3) * mzt + (1 + WT_GAMMA(3)) * WT_ABS(s->sz) * s->ez;
        WT_REAL de = 2 * (WT_GAMMA(2) * mx * my + dy * mx + dx * my);
        WT_REAL me = WT_MAX3(WT_ABS(eu), WT_ABS(ev), WT_ABS(ew));
        /* t - tmin > bound / |det|, without the division (the 2^-20 covers
         * the rounding of both sides); tmin -inf passes */
        WT_REAL bound = 3 * (WT_GAMMA(3) * me * mzt + de * mzt + dz * me);
        if (!((WT_T(s, tt) - tmin) * WT_ABS(det) > WT_T(s, bound) * (1 + 0x1p-20))) return 0;
    }
    *t = tt;
    *u = ev / det;
    *v = ew / det;
    return 1;
}

#undef WT_REAL
#undef WT_SHEAR
#undef WT_NAME
#undef WT_T
#undef WT_EXACT
#undef WT_EXACT_ZEROS_ONLY
#undef WT_FLAT
#undef WT_NORMAL_PARAM
#undef WT_GAMMA
#undef WT_ABS
#undef WT_MAX3
#undef WT_MIN3
