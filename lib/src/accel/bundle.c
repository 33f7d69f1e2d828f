/* bundle.c -- durer_cast on a bundle of coherent rays (neighbouring pixels
 * of a camera), ray by ray the very same results, with one walk of the
 * mesh BVH for the whole bundle when the scene is a single mesh.
 *
 * The walk tests each node's children against bounds that hold every ray
 * of the bundle: per axis the extreme rounded origins and 1/d of its rays
 * (all of one sign), so that the bundle's entry t is at most, and its exit
 * t at least, every ray's own (conservative) values; see dr_box_hit for
 * why those are bounds of the exact ones.  A leaf is then tested by each
 * ray still in the bundle against the leaf's box with its own values, and
 * the rays that meet it test its triangles with their own exact test,
 * keeping their own best hit (dr_best_take: the result does not depend on
 * the order leaves come in); under AVX2 the test's first steps run four
 * rays at a time first, the same operations, and drop the triangles a ray
 * surely misses (leaf_avx2).  Subtrees are skipped once their entry lies
 * beyond every ray's best t, and a bundle that meets none of the root's
 * children sets up no ray's query.  Rays with tmin < 0 (an orthographic
 * camera's -inf) join a bundle of their own kind: their tests, the
 * bundle's too, widen both ends as dr_box_hit's general case does, and
 * widening is monotone, so the bundle's bounds still hold every ray's.
 * Anything else (several members, instances, directions of mixed signs,
 * tmin < 0 beside tmin >= 0) goes ray by ray through durer_cast. */
#include "cast.h"
#include "accel/bvh/mesh.h"
#include "world.h"

#define N DR_BUNDLE_MAX

typedef struct bundle {
    const dr_mesh_bvh *a;
    int n, avx2;
    int general; /* the rays' tmin < 0 (dr_box_ray's general): all alike */
    uint64_t all; /* the mask of rays 0 .. n: lanes past n never meet anything */
    size_t rn[3], rf[3];
    /* every ray's box test values (dr_box_ray), one array per value */
    float on[3][N], of[3][N], in[3][N], ifar[3][N], tmin[N], tmax[N];
    /* the bundle's bounds of them, and its t range */
    float bon[3], bof[3], in_lo[3], in_hi[3], if_lo[3], if_hi[3], btmin, btmax;
    mesh_query q[N];
    dr_best best[N];
    /* the watertight test's shear of every ray (q[i].sh), one array per
     * value, where all share kx, ky, kz (`lanes`): leaf_avx2 */
    int lanes;
    double sox[N], soy[N], soz[N], ssx[N], ssy[N];
    dr_box_ray ray;    /* the last ray's set-up */
    durer_vec3 origin; /* and the origin it was rounded from */
    durer_vec3 dir;    /* the direction and tmin of ray `dir_at`, the last one set up in full */
    double dir_tmin;
    int dir_at;
    double magnitude;  /* the mesh's (slab.h) */
} bundle;

typedef struct bundle_entry {
    uint32_t ref, count, node, slot; /* a leaf's box: child `slot` of `node` */
    float t;
} bundle_entry;

/* The scene's one mesh with a BVH when it is all the root holds, else NULL. */
static const dr_object *lone_mesh(const durer_scene *s)
{
    const dr_group *root = &s->groups[DURER_ROOT_GROUP];
    const dr_object *o;
    if (root->accel_kind != DURER_ACCEL_NONE || root->count != 1 || root->members[0].kind != DURER_MEMBER_OBJECT)
        return NULL;
    o = &s->objects[root->members[0].id];
    return o->type == DURER_OBJECT_MESH && o->u.mesh.accel_kind == DURER_ACCEL_BVH ? o : NULL;
}

#ifdef DR_BVH_AVX2
/* join's shared-direction case with the origin rounded in lanes
 * (dr_box_origin_avx2: dr_box_ray_origin's operations, so its values). */
DR_AVX2 static int join_origin_avx2(bundle *b, int i, const dr_ray *r)
{
    dr_box_ray *br = &b->ray;
    __m256 lo, hi;
    float l[8], h[8];
    int k;
    br->unbounded = dr_box_origin_avx2(r, b->magnitude, &lo, &hi);
    _mm256_storeu_ps(l, lo);
    _mm256_storeu_ps(h, hi);
    b->origin = r->o;
    for (k = 0; k < 3; k++) {
        int neg = b->rn[k] >= 3 * DR_BVH_WIDTH * sizeof(float);
        br->olo[k] = l[k];
        br->ohi[k] = h[k];
        b->on[k][i] = neg ? l[k] : h[k];
        b->of[k][i] = neg ? h[k] : l[k];
        b->in[k][i] = b->in[k][b->dir_at];
        b->ifar[k][i] = b->ifar[k][b->dir_at];
    }
    b->tmin[i] = b->tmin[b->dir_at];
    return !br->unbounded;
}
#endif

/* Ray i's values; 0 if it cannot join (scaled direction, an origin past
 * FLT_MAX, or signs or a tmin < 0 unlike ray 0's). */
static int join(bundle *b, int i, const dr_ray *r, double tmin)
{
    dr_box_ray *br = &b->ray;
    int k, shared = i > 0 && tmin == b->dir_tmin && dr_same_bits3(r->d, b->dir);
#ifdef DR_BVH_AVX2
    if (shared && b->avx2) return join_origin_avx2(b, i, r);
#endif
    /* a camera's rays share their origin: round it only when it changes */
    if (i == 0 || r->o.x != b->origin.x || r->o.y != b->origin.y || r->o.z != b->origin.z) {
        dr_box_ray_origin(br, r, b->magnitude);
        b->origin = r->o;
    }
    if (shared) {
        /* an orthographic camera's rays share their direction and tmin:
         * ray dir_at's 1/d and tmin, the origin taken as dr_box_ray_axis does */
        for (k = 0; k < 3; k++) {
            int neg = b->rn[k] >= 3 * DR_BVH_WIDTH * sizeof(float);
            b->on[k][i] = neg ? br->olo[k] : br->ohi[k];
            b->of[k][i] = neg ? br->ohi[k] : br->olo[k];
            b->in[k][i] = b->in[k][b->dir_at];
            b->ifar[k][i] = b->ifar[k][b->dir_at];
        }
        b->tmin[i] = b->tmin[b->dir_at];
        return !br->unbounded;
    }
    b->dir = r->d;
    b->dir_tmin = tmin;
    b->dir_at = i;
    dr_box_ray_direction(br, r, tmin);
    if (br->tscale != 1 || br->unbounded || (i > 0 && br->general != b->general)) return 0;
    b->general = br->general;
    for (k = 0; k < 3; k++) {
        if (i > 0 && (br->rn[k] != b->rn[k])) return 0;
        b->rn[k] = br->rn[k];
        b->rf[k] = br->rf[k];
        b->on[k][i] = br->on[k];
        b->of[k][i] = br->of[k];
        b->in[k][i] = br->in[k];
        b->ifar[k][i] = br->ifar[k];
    }
    b->tmin[i] = br->tmin;
    return 1;
}

#ifdef DR_BVH_AVX2
/* join for rays i .. i + 3 at once, when they share ray 0's origin (bits
 * alike; its rounding, signs and tmin < 0 taken, join_all): dr_box_ray_direction's and
 * dr_float_below's IEEE operations on 1/d and tmin, per lane, so the same
 * values; 0 if some ray cannot join (a scaled direction, signs or a
 * tmin < 0 unlike ray 0's), as join. */
DR_AVX2 static int join4_avx2(bundle *b, int i, const dr_ray *const *r, const double *tmin)
{
    const __m256d narrow = _mm256_set1_pd(1 - 0x1p-21), wide = _mm256_set1_pd(1 + 0x1p-21);
    const __m256d fmax = _mm256_set1_pd(FLT_MAX), inf = _mm256_set1_pd(INFINITY), sign = _mm256_set1_pd(-0.0);
    __m256d t = _mm256_loadu_pd(tmin + i), m = _mm256_setzero_pd(), y;
    int k;
    for (k = 0; k < 3; k++) {
        const double *q0 = &r[i]->inv_d.x + k, *q1 = &r[i + 1]->inv_d.x + k, *q2 = &r[i + 2]->inv_d.x + k,
                     *q3 = &r[i + 3]->inv_d.x + k;
        const double *d0 = &r[i]->d.x + k, *d1 = &r[i + 1]->d.x + k, *d2 = &r[i + 2]->d.x + k, *d3 = &r[i + 3]->d.x + k;
        __m256d q = _mm256_set_pd(*q3, *q2, *q1, *q0), qn = _mm256_mul_pd(q, narrow), aq = _mm256_andnot_pd(sign, qn);
        __m256d big = _mm256_and_pd(_mm256_cmp_pd(aq, fmax, _CMP_GT_OQ), _mm256_cmp_pd(aq, inf, _CMP_LT_OQ));
        int neg = _mm256_movemask_pd(q);
        if (neg != (b->rn[k] >= 3 * DR_BVH_WIDTH * sizeof(float) ? 15 : 0)) return 0; /* signs unlike ray 0's */
        m = _mm256_max_pd(m, _mm256_andnot_pd(sign, _mm256_set_pd(*d3, *d2, *d1, *d0)));
        qn = _mm256_blendv_pd(qn, _mm256_or_pd(fmax, _mm256_and_pd(sign, qn)), big);
        _mm_storeu_ps(b->in[k] + i, _mm256_cvtpd_ps(qn));
        _mm_storeu_ps(b->ifar[k] + i, _mm256_cvtpd_ps(_mm256_mul_pd(q, wide)));
        _mm_storeu_ps(b->on[k] + i, _mm_set1_ps(b->on[k][0]));
        _mm_storeu_ps(b->of[k] + i, _mm_set1_ps(b->of[k][0]));
    }
    /* no scaling (|d| within 2^+-64) and tmin < 0 (general) as ray 0's, else join refuses */
    if (_mm256_movemask_pd(_mm256_or_pd(_mm256_cmp_pd(m, _mm256_set1_pd(0x1p-64), _CMP_LT_OQ),
                                        _mm256_cmp_pd(m, _mm256_set1_pd(0x1p64), _CMP_GT_OQ))) ||
        _mm256_movemask_pd(_mm256_cmp_pd(t, _mm256_setzero_pd(), _CMP_NGE_UQ)) != (b->general ? 15 : 0))
        return 0;
    y = _mm256_sub_pd(t, _mm256_add_pd(_mm256_mul_pd(_mm256_andnot_pd(sign, t), _mm256_set1_pd(0x1p-23)),
                                       _mm256_set1_pd(0x1p-130)));
    _mm_storeu_ps(b->tmin + i, _mm256_cvtpd_ps(_mm256_blendv_pd(fmax, y, _mm256_cmp_pd(y, fmax, _CMP_LT_OQ))));
    return 1;
}
#endif

/* Every ray's values (join); 0 if some ray cannot join. */
static int join_all(bundle *b, int n, const dr_ray *const *r, const double *tmin)
{
    int i;
#ifdef DR_BVH_AVX2
    if (b->avx2 && n >= 4) {
        int same = 1, k;
        for (i = 1; i < n; i++) same &= dr_same_bits3(r[i]->o, r[0]->o);
        if (same) {
            /* one origin: rounded once; then every ray's direction part
             * four at a time, ray 0's too (join4_avx2 checks the signs and
             * the tmin < 0 against ray 0's, taken here as
             * dr_box_ray_direction takes them) */
            dr_box_ray *br = &b->ray;
            dr_box_ray_origin(br, r[0], b->magnitude);
            if (br->unbounded) return 0;
            b->origin = r[0]->o;
            b->general = !(tmin[0] >= 0);
            for (k = 0; k < 3; k++) {
                size_t neg = signbit((&r[0]->inv_d.x)[k]) != 0, row = DR_BVH_WIDTH * sizeof(float);
                b->rn[k] = ((size_t)k + 3 * neg) * row;
                b->rf[k] = ((size_t)k + 3 - 3 * neg) * row;
                b->on[k][0] = neg ? br->olo[k] : br->ohi[k];
                b->of[k][0] = neg ? br->ohi[k] : br->olo[k];
            }
            for (i = 0; i + 4 <= n; i += 4)
                if (!join4_avx2(b, i, r, tmin)) return 0;
            return i == n || join4_avx2(b, n - 4, r, tmin); /* the last four again, not the rest one by one */
        }
    }
#endif
    for (i = 0; i < n; i++)
        if (!join(b, i, r[i], tmin[i])) return 0;
    return 1;
}

/* The bundle's bounds over its rays.  Near planes: the origin
 * farthest along the direction (the smallest plane - origin), far planes
 * the nearest; which 1/d bounds a product depends on the sign of
 * plane - origin, so both extremes are kept.  The lanes past n hold ray
 * 0's values (walk_mesh), so whole groups of lanes are taken; min and max
 * in any order give the same values (none is a NaN). */
#ifdef DR_BVH_SSE
static float lanes_min(__m128 v)
{
    v = _mm_min_ps(v, _mm_movehl_ps(v, v));
    return _mm_cvtss_f32(_mm_min_ss(v, _mm_shuffle_ps(v, v, 1)));
}

static float lanes_max(__m128 v)
{
    v = _mm_max_ps(v, _mm_movehl_ps(v, v));
    return _mm_cvtss_f32(_mm_max_ss(v, _mm_shuffle_ps(v, v, 1)));
}

/* The smallest and the largest of x[0 .. n), n rounded up to 4. */
static void extremes(const float *x, int n, float *lo, float *hi)
{
    __m128 l = _mm_loadu_ps(x), h = l;
    int i;
    for (i = 4; i < n; i += 4) {
        __m128 v = _mm_loadu_ps(x + i);
        l = _mm_min_ps(l, v);
        h = _mm_max_ps(h, v);
    }
    *lo = lanes_min(l);
    *hi = lanes_max(h);
}
#else
static void extremes(const float *x, int n, float *lo, float *hi)
{
    int i;
    *lo = *hi = x[0];
    for (i = 1; i < n; i++) {
        *lo = x[i] < *lo ? x[i] : *lo;
        *hi = x[i] > *hi ? x[i] : *hi;
    }
}
#endif

static void bound(bundle *b)
{
    float unused;
    int k;
    for (k = 0; k < 3; k++) {
        int pos = b->rn[k] < 3 * DR_BVH_WIDTH * sizeof(float); /* the near plane is lo: d > 0 */
        float on_lo, on_hi, of_lo, of_hi;
        extremes(b->on[k], b->n, &on_lo, &on_hi);
        extremes(b->of[k], b->n, &of_lo, &of_hi);
        b->bon[k] = pos ? on_hi : on_lo;
        b->bof[k] = pos ? of_lo : of_hi;
        extremes(b->in[k], b->n, &b->in_lo[k], &b->in_hi[k]);
        extremes(b->ifar[k], b->n, &b->if_lo[k], &b->if_hi[k]);
    }
    extremes(b->tmin, b->n, &b->btmin, &unused);
}

static void bound_tmax(bundle *b)
{
    float unused;
    extremes(b->tmax, b->n, &unused, &b->btmax);
}

/* The bundle against a node's children: the mask of children some ray may
 * meet, and the bundle's entry t of each (a NaN product is no constraint,
 * as in dr_box_hit).  Rays with tmin < 0 (b->general) widen both ends of
 * their slabs before the t range, as dr_box_hit does; the bundle widens its
 * bounds of them alike, which keeps them bounds (the widening is monotone).
 * The SSE and the plain loops do the same operations. */
#ifdef DR_BVH_SSE
static unsigned bundle_hit(const bundle *b, const dr_bvh_node *n, float *tnear)
{
    const __m128 zero = _mm_setzero_ps();
    unsigned mask = 0;
    int c, k;
    for (c = 0; c < DR_BVH_WIDTH; c += 4) {
        __m128 tn = _mm_set1_ps(b->general ? -INFINITY : b->btmin), tf = _mm_set1_ps(b->general ? INFINITY : b->btmax);
        for (k = 0; k < 3; k++) {
            __m128 x = _mm_sub_ps(_mm_load_ps(DR_ROW(n->b, b->rn[k]) + c), _mm_set1_ps(b->bon[k]));
            __m128 y = _mm_sub_ps(_mm_load_ps(DR_ROW(n->b, b->rf[k]) + c), _mm_set1_ps(b->bof[k]));
            __m128 px = _mm_cmpge_ps(x, zero), py = _mm_cmpge_ps(y, zero);
            __m128 ix =
                _mm_or_ps(_mm_and_ps(px, _mm_set1_ps(b->in_lo[k])), _mm_andnot_ps(px, _mm_set1_ps(b->in_hi[k])));
            __m128 iy =
                _mm_or_ps(_mm_and_ps(py, _mm_set1_ps(b->if_hi[k])), _mm_andnot_ps(py, _mm_set1_ps(b->if_lo[k])));
            tn = _mm_max_ps(_mm_mul_ps(x, ix), tn);
            tf = _mm_min_ps(_mm_mul_ps(y, iy), tf);
        }
        if (b->general) dr_widen_range4(&tn, &tf, _mm_set1_ps(b->btmin), _mm_set1_ps(b->btmax));
        _mm_storeu_ps(tnear + c, tn);
        mask |= (unsigned)_mm_movemask_ps(_mm_cmple_ps(tn, tf)) << c;
    }
    return mask;
}

/* The live rays that meet child `slot` of node n, each with its own test
 * (four rays at a time; the lanes past n never meet anything). */
static uint64_t rays_meeting(const bundle *b, const dr_bvh_node *n, uint32_t slot)
{
    __m128 near[3], far[3];
    uint64_t mask = 0;
    int i, k;
    for (k = 0; k < 3; k++) {
        near[k] = _mm_set1_ps(DR_ROW(n->b, b->rn[k])[slot]);
        far[k] = _mm_set1_ps(DR_ROW(n->b, b->rf[k])[slot]);
    }
    for (i = 0; i < b->n; i += 4) {
        __m128 tmin = _mm_loadu_ps(b->tmin + i), tmax = _mm_loadu_ps(b->tmax + i);
        __m128 tn = b->general ? _mm_set1_ps(-INFINITY) : tmin, tf = b->general ? _mm_set1_ps(INFINITY) : tmax;
        for (k = 0; k < 3; k++) {
            tn =
                _mm_max_ps(_mm_mul_ps(_mm_sub_ps(near[k], _mm_loadu_ps(b->on[k] + i)), _mm_loadu_ps(b->in[k] + i)), tn);
            tf = _mm_min_ps(_mm_mul_ps(_mm_sub_ps(far[k], _mm_loadu_ps(b->of[k] + i)), _mm_loadu_ps(b->ifar[k] + i)),
                            tf);
        }
        if (b->general) dr_widen_range4(&tn, &tf, tmin, tmax);
        mask |= (uint64_t)_mm_movemask_ps(_mm_cmple_ps(tn, tf)) << i;
    }
    return mask & b->all;
}

#ifdef DR_BVH_AVX2
/* bundle_hit on all eight children at once (the same operations). */
DR_AVX2 static unsigned bundle_hit_avx2(const bundle *b, const dr_bvh_node *n, float *tnear)
{
    const __m256 zero = _mm256_setzero_ps();
    __m256 tn = _mm256_set1_ps(b->general ? -INFINITY : b->btmin), tf = _mm256_set1_ps(b->general ? INFINITY : b->btmax);
#define DR_BUNDLE_AXIS(k)                                                                                             \
    do {                                                                                                              \
        __m256 x = _mm256_sub_ps(_mm256_load_ps(DR_ROW(n->b, b->rn[k])), _mm256_set1_ps(b->bon[k]));                  \
        __m256 y = _mm256_sub_ps(_mm256_load_ps(DR_ROW(n->b, b->rf[k])), _mm256_set1_ps(b->bof[k]));                  \
        __m256 ix = _mm256_blendv_ps(_mm256_set1_ps(b->in_hi[k]), _mm256_set1_ps(b->in_lo[k]),                        \
                                     _mm256_cmp_ps(x, zero, _CMP_GE_OQ));                                             \
        __m256 iy = _mm256_blendv_ps(_mm256_set1_ps(b->if_lo[k]), _mm256_set1_ps(b->if_hi[k]),                        \
                                     _mm256_cmp_ps(y, zero, _CMP_GE_OQ));                                             \
        tn = _mm256_max_ps(_mm256_mul_ps(x, ix), tn);                                                                 \
        tf = _mm256_min_ps(_mm256_mul_ps(y, iy), tf);                                                                 \
    } while (0)
    DR_BUNDLE_AXIS(0);
    DR_BUNDLE_AXIS(1);
    DR_BUNDLE_AXIS(2);
#undef DR_BUNDLE_AXIS
    if (b->general) dr_widen_range8(&tn, &tf, _mm256_set1_ps(b->btmin), _mm256_set1_ps(b->btmax));
    _mm256_storeu_ps(tnear, tn);
    return (unsigned)_mm256_movemask_ps(_mm256_cmp_ps(tn, tf, _CMP_LE_OQ));
}

/* The same, eight rays at a time, the axes written out (kept in registers). */
DR_AVX2 static uint64_t rays_meeting_avx2(const bundle *b, const dr_bvh_node *n, uint32_t slot)
{
    const __m256 n0 = _mm256_set1_ps(DR_ROW(n->b, b->rn[0])[slot]), f0 = _mm256_set1_ps(DR_ROW(n->b, b->rf[0])[slot]);
    const __m256 n1 = _mm256_set1_ps(DR_ROW(n->b, b->rn[1])[slot]), f1 = _mm256_set1_ps(DR_ROW(n->b, b->rf[1])[slot]);
    const __m256 n2 = _mm256_set1_ps(DR_ROW(n->b, b->rn[2])[slot]), f2 = _mm256_set1_ps(DR_ROW(n->b, b->rf[2])[slot]);
    const int general = b->general;
    uint64_t mask = 0;
    int i;
    for (i = 0; i < b->n; i += 8) {
        __m256 tmin = _mm256_loadu_ps(b->tmin + i), tmax = _mm256_loadu_ps(b->tmax + i);
        __m256 tn = general ? _mm256_set1_ps(-INFINITY) : tmin, tf = general ? _mm256_set1_ps(INFINITY) : tmax;
#define DR_RAYS_AXIS(k, near, far)                                                                                   \
    tn = _mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(near, _mm256_loadu_ps(b->on[k] + i)), _mm256_loadu_ps(b->in[k] + i)), \
                       tn);                                                                                          \
    tf = _mm256_min_ps(                                                                                              \
        _mm256_mul_ps(_mm256_sub_ps(far, _mm256_loadu_ps(b->of[k] + i)), _mm256_loadu_ps(b->ifar[k] + i)), tf)
        DR_RAYS_AXIS(0, n0, f0);
        DR_RAYS_AXIS(1, n1, f1);
        DR_RAYS_AXIS(2, n2, f2);
#undef DR_RAYS_AXIS
        if (general) dr_widen_range8(&tn, &tf, tmin, tmax);
        mask |= (uint64_t)_mm256_movemask_ps(_mm256_cmp_ps(tn, tf, _CMP_LE_OQ)) << i;
    }
    return mask & b->all;
}
#endif
#else
static unsigned bundle_hit(const bundle *b, const dr_bvh_node *n, float *tnear)
{
    unsigned mask = 0;
    int c, k;
    for (c = 0; c < DR_BVH_WIDTH; c++) {
        float tn = b->general ? -INFINITY : b->btmin, tf = b->general ? INFINITY : b->btmax;
        for (k = 0; k < 3; k++) {
            float x = DR_ROW(n->b, b->rn[k])[c] - b->bon[k], y = DR_ROW(n->b, b->rf[k])[c] - b->bof[k];
            float a = x * (x >= 0 ? b->in_lo[k] : b->in_hi[k]), f = y * (y >= 0 ? b->if_hi[k] : b->if_lo[k]);
            tn = a > tn ? a : tn;
            tf = f < tf ? f : tf;
        }
        if (b->general) dr_widen_range(&tn, &tf, b->btmin, b->btmax);
        tnear[c] = tn;
        mask |= (unsigned)(tn <= tf) << c;
    }
    return mask;
}

static uint64_t rays_meeting(const bundle *b, const dr_bvh_node *n, uint32_t slot)
{
    uint64_t mask = 0;
    float near[3], far[3];
    int i, k;
    for (k = 0; k < 3; k++) {
        near[k] = DR_ROW(n->b, b->rn[k])[slot];
        far[k] = DR_ROW(n->b, b->rf[k])[slot];
    }
    for (i = 0; i < b->n; i++) {
        float tn = b->general ? -INFINITY : b->tmin[i], tf = b->general ? INFINITY : b->tmax[i];
        for (k = 0; k < 3; k++) {
            float a = (near[k] - b->on[k][i]) * b->in[k][i], f = (far[k] - b->of[k][i]) * b->ifar[k][i];
            tn = a > tn ? a : tn;
            tf = f < tf ? f : tf;
        }
        if (b->general) dr_widen_range(&tn, &tf, b->tmin[i], b->tmax[i]);
        mask |= (uint64_t)(tn <= tf) << i;
    }
    return mask & b->all;
}
#endif

#ifdef DR_BVH_AVX2
/* A leaf's triangles against the rays in mask `rays` that share kx, ky, kz,
 * each triangle against four rays at a time: the watertight test's first
 * steps (watertight_body.h: the sheared vertices, then the three edge
 * functions) in double lanes, the very operations, so the very values.
 * Strict signs of both senses are a miss whatever the test does next, so
 * only the other rays run the whole test (test_triangle), each on the
 * leaf's triangles in order, as dr_mesh_bvh_leaf would; the mask of the
 * rays whose best changed. */
DR_AVX2 static uint64_t leaf_avx2(bundle *b, uint64_t rays, const uint32_t *tri, uint32_t count)
{
    const mesh_query *q0 = &b->q[dr_lowest_bit64(rays)];
    const int kx = q0->sh.kx, ky = q0->sh.ky, kz = q0->sh.kz;
    const __m256d zero = _mm256_setzero_pd();
    uint64_t better = 0;
    uint32_t t;
    for (t = 0; t < count; t++, tri += 4) {
        const double *p0 = q0->v + q0->stride * tri[0], *p1 = q0->v + q0->stride * tri[1],
                     *p2 = q0->v + q0->stride * tri[2];
        const __m256d p0x = _mm256_set1_pd(p0[kx]), p0y = _mm256_set1_pd(p0[ky]), p0z = _mm256_set1_pd(p0[kz]);
        const __m256d p1x = _mm256_set1_pd(p1[kx]), p1y = _mm256_set1_pd(p1[ky]), p1z = _mm256_set1_pd(p1[kz]);
        const __m256d p2x = _mm256_set1_pd(p2[kx]), p2y = _mm256_set1_pd(p2[ky]), p2z = _mm256_set1_pd(p2[kz]);
        int i;
        for (i = 0; i < b->n; i += 4) {
            __m256d ox, oy, oz, sx, sy, az, bz, cz, ax, ay, bx, by, cx, cy, eu, ev, ew, neg, pos;
            uint64_t take = rays >> i & 15;
            if (!take) continue;
            ox = _mm256_loadu_pd(b->sox + i);
            oy = _mm256_loadu_pd(b->soy + i);
            oz = _mm256_loadu_pd(b->soz + i);
            sx = _mm256_loadu_pd(b->ssx + i);
            sy = _mm256_loadu_pd(b->ssy + i);
            az = _mm256_sub_pd(p0z, oz);
            bz = _mm256_sub_pd(p1z, oz);
            cz = _mm256_sub_pd(p2z, oz);
            ax = _mm256_sub_pd(_mm256_sub_pd(p0x, ox), _mm256_mul_pd(sx, az));
            ay = _mm256_sub_pd(_mm256_sub_pd(p0y, oy), _mm256_mul_pd(sy, az));
            bx = _mm256_sub_pd(_mm256_sub_pd(p1x, ox), _mm256_mul_pd(sx, bz));
            by = _mm256_sub_pd(_mm256_sub_pd(p1y, oy), _mm256_mul_pd(sy, bz));
            cx = _mm256_sub_pd(_mm256_sub_pd(p2x, ox), _mm256_mul_pd(sx, cz));
            cy = _mm256_sub_pd(_mm256_sub_pd(p2y, oy), _mm256_mul_pd(sy, cz));
            eu = _mm256_sub_pd(_mm256_mul_pd(cx, by), _mm256_mul_pd(cy, bx));
            ev = _mm256_sub_pd(_mm256_mul_pd(ax, cy), _mm256_mul_pd(ay, cx));
            ew = _mm256_sub_pd(_mm256_mul_pd(bx, ay), _mm256_mul_pd(by, ax));
            neg = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(eu, zero, _CMP_LT_OQ), _mm256_cmp_pd(ev, zero, _CMP_LT_OQ)),
                               _mm256_cmp_pd(ew, zero, _CMP_LT_OQ));
            pos = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(eu, zero, _CMP_GT_OQ), _mm256_cmp_pd(ev, zero, _CMP_GT_OQ)),
                               _mm256_cmp_pd(ew, zero, _CMP_GT_OQ));
            take &= ~(uint64_t)_mm256_movemask_pd(_mm256_and_pd(neg, pos));
            for (; take; take &= take - 1) {
                int r = i + dr_lowest_bit64(take);
                if (test_triangle(&b->q[r], tri, tri[3], &b->best[r])) better |= (uint64_t)1 << r;
            }
        }
    }
    return better;
}
#endif

/* The live rays that meet child `slot` of node n, by the machine's test. */
static uint64_t leaf_rays(const bundle *b, const dr_bvh_node *n, uint32_t slot)
{
#ifdef DR_BVH_AVX2
    if (b->avx2) return rays_meeting_avx2(b, n, slot);
#endif
    return rays_meeting(b, n, slot);
}

/* The bundle against node n's children, by the machine's test. */
static unsigned node_hit(const bundle *b, const dr_bvh_node *n, float *t)
{
#ifdef DR_BVH_AVX2
    if (b->avx2) return bundle_hit_avx2(b, n, t);
#endif
    return bundle_hit(b, n, t);
}

static void test_leaf(bundle *b, const dr_bvh_node *n, uint32_t slot, uint32_t first, uint32_t count)
{
    uint64_t rays = leaf_rays(b, n, slot), better = 0;
    const uint32_t *tri = b->a->tris + 4 * (size_t)first;
#ifdef DR_BVH_AVX2
    if (b->lanes && rays & (rays - 1)) { /* two rays or more */
        uint64_t changed = leaf_avx2(b, rays, tri, count);
        if (!changed) return;
        for (; changed; changed &= changed - 1) {
            int i = dr_lowest_bit64(changed);
            b->tmax[i] = dr_float_above(b->best[i].t);
        }
        bound_tmax(b);
        return;
    }
#endif
    while (rays) {
        int i = dr_lowest_bit64(rays);
        rays &= rays - 1;
        if (dr_mesh_bvh_leaf(&b->q[i], tri, count, &b->best[i])) {
            b->tmax[i] = dr_float_above(b->best[i].t);
            better = 1;
        }
    }
    if (better) bound_tmax(b);
}

static void walk(bundle *b)
{
    bundle_entry stack[(DR_BVH_WIDTH - 1) * DR_BVH_MAX_DEPTH + DR_BVH_WIDTH], cur;
    const dr_bvh_node *nodes = b->a->bvh.nodes;
    int top = 1;
    stack[0].ref = stack[0].count = stack[0].node = stack[0].slot = 0;
    stack[0].t = -INFINITY;
    while (top > 0) {
        const dr_bvh_node *n;
        float t[DR_BVH_WIDTH];
        unsigned mask;
        int base, j, k;
        cur = stack[--top];
        if (cur.t > b->btmax) continue;
        if (cur.count) {
            test_leaf(b, nodes + cur.node, cur.slot, cur.ref, cur.count);
            continue;
        }
        n = nodes + cur.ref;
        mask = node_hit(b, n, t);
        base = top;
        while (mask) {
            int c = dr_lowest_bit(mask);
            mask &= mask - 1;
            stack[top].ref = n->ref[c];
            stack[top].count = n->count[c];
#if defined(__GNUC__)
            /* the child's boxes (an inner node) or triangle records (a leaf)
             * while the nearer ones are walked: at 1M triangles they miss */
            if (n->count[c]) __builtin_prefetch(b->a->tris + 4 * (size_t)n->ref[c]);
            else {
                __builtin_prefetch(nodes + n->ref[c]);
                __builtin_prefetch((const char *)(nodes + n->ref[c]) + 64);
                __builtin_prefetch((const char *)(nodes + n->ref[c]) + 128);
            }
#endif
            stack[top].node = cur.ref;
            stack[top].slot = (uint32_t)c;
            stack[top++].t = t[c];
        }
        for (j = base + 1; j < top; j++) { /* farthest first, so the nearest is popped next */
            bundle_entry e = stack[j];
            for (k = j; k > base && stack[k - 1].t < e.t; k--) stack[k] = stack[k - 1];
            stack[k] = e;
        }
    }
}

#ifdef DR_BVH_AVX2
/* dr_box_meets (slab.h: dr_slab_slack, dr_slab_axis, dr_slab_clip) for
 * rays r[i .. i + 4) against box bx, in double lanes: the same operations
 * (max_pd(a, t) is a > t ? a : t, NaN a giving t; min_pd alike), so the
 * same answers; the mask of the rays that meet it.  A lane's range, once
 * empty, stays empty (tmin only grows, tmax only shrinks), so testing every
 * axis answers as the scalar test's early return does. */
DR_AVX2 static unsigned meets_bounds_avx2(const dr_ray *const *r, int i, const durer_box *bx, double magnitude,
                                          const double *tmin, const double *tmax)
{
    const __m256d sign = _mm256_set1_pd(-0.0), tiny = _mm256_set1_pd(DR_SLAB_TINY);
    const double *lo = &bx->min.x, *hi = &bx->max.x;
    __m256d t0 = _mm256_loadu_pd(tmin + i), t1 = _mm256_loadu_pd(tmax + i), om = _mm256_setzero_pd(), slack;
    int k;
    if (bx->min.x > bx->max.x || bx->min.y > bx->max.y || bx->min.z > bx->max.z) return 0;
    for (k = 0; k < 3; k++) /* (ax > ay ? ax : ay, then the same with az: max_pd, as |o| is never NaN) */
        om = _mm256_max_pd(om, _mm256_andnot_pd(sign, _mm256_set_pd((&r[i + 3]->o.x)[k], (&r[i + 2]->o.x)[k],
                                                                      (&r[i + 1]->o.x)[k], (&r[i]->o.x)[k])));
    slack = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(DR_SLAB_SLACK), _mm256_add_pd(om, _mm256_set1_pd(magnitude))),
                          _mm256_set1_pd(DBL_MIN));
    for (k = 0; k < 3; k++) {
        __m256d o = _mm256_set_pd((&r[i + 3]->o.x)[k], (&r[i + 2]->o.x)[k], (&r[i + 1]->o.x)[k], (&r[i]->o.x)[k]);
        __m256d q = _mm256_set_pd((&r[i + 3]->inv_d.x)[k], (&r[i + 2]->inv_d.x)[k], (&r[i + 1]->inv_d.x)[k],
                                  (&r[i]->inv_d.x)[k]);
        __m256d d = _mm256_set_pd((&r[i + 3]->d.x)[k], (&r[i + 2]->d.x)[k], (&r[i + 1]->d.x)[k], (&r[i]->d.x)[k]);
        __m256d far = _mm256_or_pd(slack, _mm256_and_pd(sign, q)), a = _mm256_andnot_pd(sign, q); /* copysign */
        __m256d on = _mm256_add_pd(o, far), of = _mm256_sub_pd(o, far);
        __m256d usable = _mm256_or_pd(_mm256_and_pd(_mm256_cmp_pd(a, _mm256_set1_pd(DBL_MIN), _CMP_GE_OQ),
                                                    _mm256_cmp_pd(a, _mm256_set1_pd(DBL_MAX), _CMP_LE_OQ)),
                                      _mm256_cmp_pd(d, _mm256_setzero_pd(), _CMP_EQ_OQ));
        __m256d bn = _mm256_blendv_pd(_mm256_set1_pd(lo[k]), _mm256_set1_pd(hi[k]), q); /* by the sign of 1/d */
        __m256d bf = _mm256_blendv_pd(_mm256_set1_pd(hi[k]), _mm256_set1_pd(lo[k]), q);
        q = _mm256_blendv_pd(_mm256_set1_pd(NAN), q, usable);
        t0 = _mm256_max_pd(_mm256_sub_pd(_mm256_mul_pd(_mm256_sub_pd(bn, on), q), tiny), t0);
        t1 = _mm256_min_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(bf, of), q), tiny), t1);
    }
    return (unsigned)_mm256_movemask_pd(_mm256_cmp_pd(t0, t1, _CMP_LE_OQ));
}
#endif

/* Rays r[0..n) joined (b->magnitude and b->avx2 set), their t ranges
 * and the bundle's bounds of them; 0 if some ray cannot join. */
static int bundle_setup(bundle *b, int n, const dr_ray *const *r, const double *tmin, const double *tmax)
{
    int i;
    b->n = n;
    b->all = n < 64 ? ((uint64_t)1 << n) - 1 : ~(uint64_t)0;
    if (!join_all(b, n, r, tmin)) return 0;
    for (i = 0; i < n; i++) b->tmax[i] = dr_float_above(tmax[i]);
    for (i = n; i % 8; i++) { /* lanes past n meet nothing (and leave the bounds as they are) */
        int k;
        for (k = 0; k < 3; k++) {
            b->on[k][i] = b->on[k][0];
            b->of[k][i] = b->of[k][0];
            b->in[k][i] = b->in[k][0];
            b->ifar[k][i] = b->ifar[k][0];
        }
        b->tmin[i] = INFINITY;
        b->tmax[i] = -INFINITY;
        b->sox[i] = b->soy[i] = b->soz[i] = b->ssx[i] = b->ssy[i] = 0;
    }
    bound(b);
    bound_tmax(b);
    return 1;
}

/* Rays r[0..n) against mesh o (with a BVH), each within its own (tmin[i],
 * tmax[i]), as one bundle: b->best[i] is then what mesh_bvh_intersect's own
 * walk leaves for ray i; 0 (nothing done) if some ray cannot join the
 * bundle.  A ray failing the mesh's bounds test hits nothing, as there:
 * that test is made only for rays that found a hit, since a walk's hits
 * are each ray's own and the bundle's bounds change only the work.  It
 * matters for float kernels, which see the vertices rounded to float, up
 * to half a float ulp outside the double bounds (test_margins.c). */
static int walk_mesh(const durer_scene *s, const dr_object *o, int n, const dr_ray *const *r, const double *tmin,
                     const double *tmax, bundle *b)
{
    float t[DR_BVH_WIDTH];
    int i;
    b->a = (const dr_mesh_bvh *)o->u.mesh.accel;
    b->magnitude = o->u.mesh.magnitude;
    b->avx2 = b->a->avx2;
    if (!bundle_setup(b, n, r, tmin, tmax)) return 0;
    /* a bundle that misses the root's children (the sky) hits nothing: no rays' queries */
    if (!node_hit(b, b->a->bvh.nodes, t)) {
        for (i = 0; i < n; i++) b->best[i].found = b->q[i].watertight = 0;
        return 1;
    }
    b->lanes = b->avx2 != 0;
    for (i = 0; i < n; i++) {
        const dr_shear *sh = &b->q[i].sh;
        query_setup(&b->q[i], s, &o->u.mesh, r[i], tmin[i]);
        dr_mesh_bvh_filter(&b->q[i], b->a);
        dr_best_init_mesh(&b->best[i], tmax[i]);
        b->lanes &= b->q[i].watertight & (sh->kx == b->q[0].sh.kx) & (sh->ky == b->q[0].sh.ky);
        b->sox[i] = sh->ox;
        b->soy[i] = sh->oy;
        b->soz[i] = sh->oz;
        b->ssx[i] = sh->sx;
        b->ssy[i] = sh->sy;
    }
    walk(b);
    i = 0;
#ifdef DR_BVH_AVX2
    for (; b->avx2 && i + 4 <= n; i += 4) {
        unsigned found = (unsigned)(b->best[i].found | b->best[i + 1].found << 1 | b->best[i + 2].found << 2 |
                                    b->best[i + 3].found << 3),
                 out;
        if (!found) continue;
        out = found & ~meets_bounds_avx2(r, i, &o->bounds, o->u.mesh.magnitude, tmin, tmax);
        for (; out; out &= out - 1) b->best[i + dr_lowest_bit(out)].found = 0;
    }
#endif
    for (; i < n; i++)
        if (b->best[i].found && !dr_box_meets(r[i], &o->bounds, o->u.mesh.magnitude, tmin[i], tmax[i]))
            b->best[i].found = 0;
    return 1;
}

int dr_bundle_node_probe(const dr_ray *const *r, int n, const double *tmin, const double *tmax, double magnitude,
                         const dr_bvh_node *node, unsigned *mask, float *tnear, uint64_t *rays)
{
    bundle b;
    uint32_t c;
    b.magnitude = magnitude;
    b.avx2 = dr_bvh_avx2();
    if (n < 1 || n > N || !bundle_setup(&b, n, r, tmin, tmax)) return 0;
    *mask = node_hit(&b, node, tnear);
    for (c = 0; c < DR_BVH_WIDTH; c++) rays[c] = leaf_rays(&b, node, c);
    return 1;
}

/* dr_object_intersect's steps after its kernel: the hit's ids.  The normal
 * is the leaves' own where the watertight test left it (`known`). */
static int mesh_object_hit(const durer_scene *s, const dr_object *o, const dr_best *best, int known, dr_hit *h)
{
    if (!mesh_hit_normal(&o->u.mesh, best, known, h)) return 0;
    dr_object_hit_ids(s, (uint32_t)(o - s->objects), h);
    return 1;
}

#ifdef DR_BVH_AVX2
/* dr_ray_problem's tests (cast.c) and dr_ray_setup for rays[0 .. 4), in
 * double lanes: the same tests and the same operations (1/d, the shear's
 * two quotients), so the same values; 0 (nothing written) if some ray has
 * a problem or the four do not share kx, ky, kz: the caller then takes
 * them one by one. */
DR_AVX2 static int setup4_avx2(const durer_ray *rays, dr_ray *r)
{
    const __m256d sign = _mm256_set1_pd(-0.0), zero = _mm256_setzero_pd();
    __m256d d[3], inv[3], a[3], finite = zero, bad, gxy, gxz, gyz;
    double q[3][4], sx[4], sy[4];
    int k, j, kx, ky, kz, at0, at1;
    for (k = 0; k < 3; k++) {
        __m256d o = _mm256_set_pd((&rays[3].origin.x)[k], (&rays[2].origin.x)[k], (&rays[1].origin.x)[k],
                                  (&rays[0].origin.x)[k]);
        d[k] = _mm256_set_pd((&rays[3].direction.x)[k], (&rays[2].direction.x)[k], (&rays[1].direction.x)[k],
                             (&rays[0].direction.x)[k]);
        a[k] = _mm256_andnot_pd(sign, d[k]);
        /* x - x is 0 for every finite x, NaN for the rest */
        finite = _mm256_add_pd(_mm256_add_pd(finite, _mm256_sub_pd(o, o)), _mm256_sub_pd(d[k], d[k]));
    }
    bad = _mm256_or_pd(_mm256_cmp_pd(finite, zero, _CMP_NEQ_UQ),
                       _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(d[0], zero, _CMP_EQ_OQ),
                                                   _mm256_cmp_pd(d[1], zero, _CMP_EQ_OQ)),
                                     _mm256_cmp_pd(d[2], zero, _CMP_EQ_OQ)));
    bad = _mm256_or_pd(bad, _mm256_cmp_pd(_mm256_set_pd(rays[3].tmin, rays[2].tmin, rays[1].tmin, rays[0].tmin),
                                          _mm256_set_pd(rays[3].tmax, rays[2].tmax, rays[1].tmax, rays[0].tmax),
                                          _CMP_NLE_UQ));
    if (_mm256_movemask_pd(bad)) return 0;
    /* kz = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2), alike in every lane */
    gxy = _mm256_cmp_pd(a[0], a[1], _CMP_GT_OQ);
    gxz = _mm256_cmp_pd(a[0], a[2], _CMP_GT_OQ);
    gyz = _mm256_cmp_pd(a[1], a[2], _CMP_GT_OQ);
    at0 = _mm256_movemask_pd(_mm256_and_pd(gxy, gxz));
    at1 = _mm256_movemask_pd(_mm256_andnot_pd(gxy, gyz));
    if (at0 == 15) kz = 0;
    else if (at1 == 15) kz = 1;
    else if (!(at0 | at1)) kz = 2;
    else return 0;
    kx = (kz + 1) % 3;
    ky = (kx + 1) % 3;
    j = _mm256_movemask_pd(d[kz]);
    if (j == 15) { /* d[kz] < 0 (not -0: |d[kz]| is the largest, so not 0) */
        int t = kx;
        kx = ky;
        ky = t;
    } else if (j) {
        return 0;
    }
    for (k = 0; k < 3; k++) {
        inv[k] = _mm256_div_pd(_mm256_set1_pd(1.0), d[k]);
        _mm256_storeu_pd(q[k], inv[k]);
    }
    _mm256_storeu_pd(sx, _mm256_div_pd(d[kx], d[kz]));
    _mm256_storeu_pd(sy, _mm256_div_pd(d[ky], d[kz]));
    for (j = 0; j < 4; j++) {
        r[j].o = rays[j].origin;
        r[j].d = rays[j].direction;
        r[j].oerr = dr_v3(0, 0, 0);
        r[j].inv_d = dr_v3(q[0][j], q[1][j], q[2][j]);
        r[j].kx = kx;
        r[j].ky = ky;
        r[j].kz = kz;
        r[j].sx = sx[j];
        r[j].sy = sy[j];
        r[j].sz = q[kz][j];
    }
    return 1;
}
#endif

/* Up to N rays against the lone mesh o; 0 (nothing done) if some ray
 * cannot join the bundle. */
static int cast_mesh(const durer_scene *s, const dr_object *o, const durer_ray *rays, int n, durer_hit *hits,
                     int *results, int with_error)
{
    bundle b;
    dr_ray r[N];
    const dr_ray *rp[N];
    double tmin[N], tmax[N];
    int i;
    if (n < 1 || n > N) return 0;
    for (i = 0; i < n; i++) {
#ifdef DR_BVH_AVX2
        if (i % 4 == 0 && i + 4 <= n && ((const dr_mesh_bvh *)o->u.mesh.accel)->avx2 &&
            setup4_avx2(rays + i, r + i)) {
            int j;
            for (j = i; j < i + 4; j++) {
                rp[j] = &r[j];
                tmin[j] = rays[j].tmin;
                tmax[j] = dr_next_up(rays[j].tmax);
            }
            i += 3;
            continue;
        }
#endif
        if (dr_ray_problem(s, &rays[i]) != DURER_OK) return 0;
        dr_ray_setup(&r[i], rays[i].origin, rays[i].direction);
        rp[i] = &r[i];
        tmin[i] = rays[i].tmin;
        tmax[i] = dr_next_up(rays[i].tmax); /* as durer_cast: the API's tmax is inclusive */
    }
    if (!walk_mesh(s, o, n, rp, tmin, tmax, &b)) return 0;
    for (i = 0; i < n; i++) {
        dr_hit hit;
        results[i] = DURER_MISS;
        if (!mesh_object_hit(s, o, &b.best[i], b.q[i].watertight, &hit)) continue;
        dr_hit_publish(s, &r[i], &rays[i], &hit, with_error, &hits[i]);
        results[i] = DURER_HIT;
    }
    return 1;
}

int dr_mesh_bundle(const durer_scene *s, uint32_t id, uint64_t rays, const dr_ray *r, const double *tmin,
                   double *tmax, dr_hit *h, int *found)
{
    const dr_object *o = &s->objects[id];
    bundle b;
    const dr_ray *rp[N];
    double lmin[N], lmax[N];
    int idx[N], n = 0, k;
    if (o->type != DURER_OBJECT_MESH || o->u.mesh.accel_kind != DURER_ACCEL_BVH || !o->u.mesh.accel) return 0;
    while (rays) {
        int i = dr_lowest_bit64(rays);
        rays &= rays - 1;
        rp[n] = &r[i];
        lmin[n] = tmin[i];
        lmax[n] = tmax[i];
        idx[n++] = i;
    }
    if (n < 2 || !walk_mesh(s, o, n, rp, lmin, lmax, &b)) return 0;
    for (k = 0; k < n; k++) {
        dr_hit tmp = h[idx[k]];
        if (!mesh_object_hit(s, o, &b.best[k], b.q[k].watertight, &tmp)) continue;
        h[idx[k]] = tmp;
        tmax[idx[k]] = tmp.t;
        found[idx[k]] = 1;
    }
    return 1;
}

void dr_ray_setup_after(dr_ray *r, durer_vec3 o, durer_vec3 d, const dr_ray *before)
{
    if (!before || !dr_same_bits3(before->d, d)) {
        dr_ray_setup(r, o, d);
        return;
    }
    *r = *before; /* all but o and oerr depend on d alone */
    r->o = o;
    r->oerr = dr_v3(0, 0, 0);
}

/* Up to N rays through the root when it has no structure: durer_cast's
 * steps, with the loop over the root's members shared (dr_none_bundle);
 * 0 (nothing done) if some ray is refused. */
static int cast_group(const durer_scene *s, const dr_group *g, const durer_ray *rays, int n, durer_hit *hits,
                      int *results, int with_error)
{
    dr_ray r[N];
    dr_hit h[N];
    double tmin[N], tmax[N];
    int found[N], i;
    if (n < 1 || n > N) return 0;
    for (i = 0; i < n; i++) {
        if (dr_ray_problem(s, &rays[i]) != DURER_OK) return 0;
        dr_ray_setup_after(&r[i], rays[i].origin, rays[i].direction, i ? &r[i - 1] : NULL);
        h[i].u = h[i].v = 0;
        h[i].prim = 0;
        tmin[i] = rays[i].tmin;
        tmax[i] = dr_next_up(rays[i].tmax); /* as durer_cast: the API's tmax is inclusive */
    }
    dr_none_bundle(s, g, n, r, tmin, tmax, h, found, with_error); /* surfaces only where published */
    for (i = 0; i < n; i++) {
        results[i] = found[i] ? DURER_HIT : DURER_MISS;
        if (found[i]) dr_hit_publish(s, &r[i], &rays[i], &h[i], with_error, &hits[i]);
        else hits[i].t = INFINITY;
    }
    return 1;
}

void dr_cast_bundle(const durer_scene *s, const durer_ray *rays, int n, durer_hit *hits, int *results, int with_error)
{
    int bundled = s && s->committed && n > 1 && n <= N, i;
    const dr_object *o = bundled ? lone_mesh(s) : NULL;
    if (o && cast_mesh(s, o, rays, n, hits, results, with_error)) return;
    if (bundled && dr_none_bundle_takes(dr_world_root(s)) &&
        cast_group(s, dr_world_root(s), rays, n, hits, results, with_error))
        return;
    for (i = 0; i < n; i++) results[i] = durer_cast(s, &rays[i], &hits[i]);
}
