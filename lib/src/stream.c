/* stream.c -- durer_cast_stream and durer_occluded_stream: rays in any
 * order, sorted into coherent runs, cast in bundles over threads.
 *
 * Rays are taken in blocks of DR_STREAM_BLOCK.  Each ray gets a key: its
 * direction's octant, then a Morton code.  A camera's block (one origin)
 * takes the Morton code of where each direction meets a plane across the
 * block's mean direction, in the frame of the grid the rays make there
 * and in cells of about one ray (grid_plan), so that each block of 4 x 4
 * cells is about 4 x 4 pixels.  Any other block takes the Morton code of
 * its origin and of its direction (over its largest component), each over
 * the axes that vary in the block and quantised in its bounds.  An LSD
 * radix sort, stable, orders the block by key, one pass per byte the keys
 * use.  Runs of up to DR_STREAM_BUNDLE rays in that order, each within one
 * block of cells under a grid plan, then go to dr_cast_bundle
 * (accel/bundle.c), which gives every ray durer_cast's answer whether or
 * not the run can be one bundle, so the order only changes speed, never an
 * answer. */
#include "cast.h"
#include "stream.h"
#include "threads.h"

#include <math.h>
#include <string.h>

enum { TASK = 64 * DR_STREAM_BUNDLE }; /* rays per thread task */
enum { RADIX_BITS = 11 };              /* the radix sort's digit, for large blocks */

void durer_stream_options_default(durer_stream_options *o)
{
    if (o) memset(o, 0, sizeof *o);
}

/* The 10 low bits of v spread to every third bit (Morton's interleave). */
static uint64_t spread3(uint32_t v)
{
    uint64_t x = v & 0x3FFu;
    x = (x | x << 16) & 0x30000FFull;
    x = (x | x << 8) & 0x300F00Full;
    x = (x | x << 4) & 0x30C30C3ull;
    x = (x | x << 2) & 0x9249249ull;
    return x;
}

/* The 16 low bits of v spread to every other bit. */
static uint64_t spread2(uint32_t v)
{
    uint64_t x = v & 0xFFFFu;
    x = (x | x << 8) & 0x00FF00FFull;
    x = (x | x << 4) & 0x0F0F0F0Full;
    x = (x | x << 2) & 0x33333333ull;
    x = (x | x << 1) & 0x55555555ull;
    return x;
}

/* x to 0 .. 2^bits - 1 (clamped; NaN to 0). */
static uint32_t cell(double x, int bits)
{
    uint32_t top = (1u << bits) - 1;
    if (!(x > 0)) return 0;
    return x >= top ? top : (uint32_t)x;
}

/* x - x is 0 exactly when x is finite (NaN for inf and NaN): no branches. */
static int finite3(durer_vec3 v) { return (v.x - v.x == 0) & (v.y - v.y == 0) & (v.z - v.z == 0); }

static uint64_t octant(durer_vec3 d)
{
    return (uint64_t)(signbit(d.x) != 0) << 2 | (uint64_t)(signbit(d.y) != 0) << 1 | (signbit(d.z) != 0);
}

/* The six coordinates a ray is sorted by: its origin, and its direction
 * over its largest |component|; 0 for a bad ray (durer_cast says so,
 * wherever it goes). */
static int ray_point(const durer_ray *r, double c[6])
{
    durer_vec3 d = r->direction;
    double ax = fabs(d.x), ay = fabs(d.y), az = fabs(d.z), m = ax > ay ? ax : ay, inv;
    m = m > az ? m : az;
    if (!finite3(r->origin) || !finite3(d) || !(m > 0)) return 0;
    inv = 1 / m;
    c[0] = r->origin.x;
    c[1] = r->origin.y;
    c[2] = r->origin.z;
    c[3] = d.x * inv;
    c[4] = d.y * inv;
    c[5] = d.z * inv;
    return 1;
}

/* How a block's rays become keys.  Either a camera's grid (grid_plan), or
 * per group (origin, direction) the axes that vary over the block, one
 * scale for them all (so that cells are cubes), and the bits per axis;
 * axes that do not vary take no bits. */
typedef struct key_plan {
    double lo[6], scale[2];
    int axis[2][3], axes[2], bits[2], octant_shift;
    int grid;
    double frame[3][3]; /* the grid's plane: the mean direction, then two axes across it */
    double to[3][3];    /* the projective map of a point there to its cells */
} key_plan;

/* Where direction d meets the plane of plan p (1 unit along the block's
 * mean direction), in the plane's axes; 0 if it points away. */
static int plane_point(durer_vec3 d, const key_plan *p, float out[2])
{
    const double(*f)[3] = p->frame;
    double along = d.x * f[0][0] + d.y * f[0][1] + d.z * f[0][2], inv;
    if (!(along > 0) || !(along < INFINITY)) return 0;
    inv = 1 / along;
    out[0] = (float)((d.x * f[1][0] + d.y * f[1][1] + d.z * f[1][2]) * inv);
    out[1] = (float)((d.x * f[2][0] + d.y * f[2][1] + d.z * f[2][2]) * inv);
    return isfinite(out[0]) && isfinite(out[1]);
}

/* Of the plane points pts[0 .. n) (NaN: none), the one farthest from x,
 * or (when y) farthest on side `side` (+-1) of the line from x to y; its
 * distance (squared, or times |y - x|), -1 if none. */
static float farthest(float (*pts)[2], uint32_t n, const float x[2], const float *y, float side, float out[2])
{
    float best = -1, nx = y ? side * (y[1] - x[1]) : 0, ny = y ? side * (y[0] - x[0]) : 0;
    uint32_t i, at = n;
    if (y)
        for (i = 0; i < n; i++) {
            float far = (pts[i][0] - x[0]) * nx - (pts[i][1] - x[1]) * ny;
            if (far > best) best = far, at = i; /* never a NaN */
        }
    else
        for (i = 0; i < n; i++) {
            float dx = pts[i][0] - x[0], dy = pts[i][1] - x[1], far = dx * dx + dy * dy;
            if (far > best) best = far, at = i;
        }
    if (at < n) out[0] = pts[at][0], out[1] = pts[at][1];
    return best;
}

/* farthest on both sides of the line from x to y in one pass (side -1's
 * value of a point is exactly the negated side +1 one: IEEE products and
 * differences are symmetric under negation), the same points and values. */
static void farthest_sides(float (*pts)[2], uint32_t n, const float x[2], const float y[2], float minus[2],
                           float plus[2], float *far_minus, float *far_plus)
{
    float best_minus = -1, best_plus = -1, nx = y[1] - x[1], ny = y[0] - x[0];
    uint32_t i, at_minus = n, at_plus = n;
    for (i = 0; i < n; i++) {
        float far = (pts[i][0] - x[0]) * nx - (pts[i][1] - x[1]) * ny;
        if (far > best_plus) best_plus = far, at_plus = i; /* never a NaN */
        if (-far > best_minus) best_minus = -far, at_minus = i;
    }
    if (at_minus < n) minus[0] = pts[at_minus][0], minus[1] = pts[at_minus][1];
    if (at_plus < n) plus[0] = pts[at_plus][0], plus[1] = pts[at_plus][1];
    *far_minus = best_minus;
    *far_plus = best_plus;
}

/* Which side of the line from x to y z is on (the sign), as farthest. */
static float across(const float x[2], const float y[2], const float z[2])
{
    return (z[0] - x[0]) * (y[1] - x[1]) - (z[1] - x[1]) * (y[0] - x[0]);
}

/* The distance of x from y. */
static double apart(const float x[2], const float y[2])
{
    double dx = (double)x[0] - y[0], dy = (double)x[1] - y[1];
    return sqrt(dx * dx + dy * dy);
}

/* The projective map of quadrilateral q (corners in order around) onto
 * the unit square: the square onto q (Heckbert's), inverted (its
 * adjugate), to[row][column]. */
static void square_map(float q[4][2], double to[3][3])
{
    double m[9], x[4], y[4], dx1, dx2, dx3, dy1, dy2, dy3, det;
    int k;
    for (k = 0; k < 4; k++) x[k] = q[k][0], y[k] = q[k][1];
    dx1 = x[1] - x[2], dx2 = x[3] - x[2], dx3 = x[0] - x[1] + x[2] - x[3];
    dy1 = y[1] - y[2], dy2 = y[3] - y[2], dy3 = y[0] - y[1] + y[2] - y[3];
    det = dx1 * dy2 - dx2 * dy1;
    m[6] = (dx3 * dy2 - dx2 * dy3) / det;
    m[7] = (dx1 * dy3 - dx3 * dy1) / det;
    m[0] = x[1] - x[0] + m[6] * x[1], m[1] = x[3] - x[0] + m[7] * x[3], m[2] = x[0];
    m[3] = y[1] - y[0] + m[6] * y[1], m[4] = y[3] - y[0] + m[7] * y[3], m[5] = y[0];
    m[8] = 1;
    to[0][0] = m[4] * m[8] - m[5] * m[7], to[0][1] = m[2] * m[7] - m[1] * m[8], to[0][2] = m[1] * m[5] - m[2] * m[4];
    to[1][0] = m[5] * m[6] - m[3] * m[8], to[1][1] = m[0] * m[8] - m[2] * m[6], to[1][2] = m[2] * m[3] - m[0] * m[5];
    to[2][0] = m[3] * m[7] - m[4] * m[6], to[2][1] = m[1] * m[6] - m[0] * m[7], to[2][2] = m[0] * m[4] - m[1] * m[3];
}

/* Whether map `to` takes every plane point into the unit square (within
 * 1/1000); then the smallest u and v above 0 (a lattice's steps). */
static int inside(float (*pts)[2], uint32_t n, double to[3][3], double *du, double *dv)
{
    uint32_t i;
    int k;
    for (k = 0; k < 9; k++)
        if (!isfinite(to[k / 3][k % 3])) return 0;
    *du = *dv = INFINITY;
    for (i = 0; i < n; i++) {
        double w = 1 / (to[2][0] * pts[i][0] + to[2][1] * pts[i][1] + to[2][2]), u, v;
        if (pts[i][0] != pts[i][0]) continue;
        u = (to[0][0] * pts[i][0] + to[0][1] * pts[i][1] + to[0][2]) * w;
        v = (to[1][0] * pts[i][0] + to[1][1] * pts[i][1] + to[1][2]) * w;
        if (!(u > -1e-3 && u < 1 + 1e-3 && v > -1e-3 && v < 1 + 1e-3)) return 0;
        *du = u > 0x1p-20 && u < *du ? u : *du;
        *dv = v > 0x1p-20 && v < *dv ? v : *dv;
    }
    return 1;
}

/* The corners of the points' quadrilateral in their order around, taking
 * a-c (a farthest from the centre, c farthest from a) as its diagonal,
 * with b (on side *side of it) and d the farthest from it on either side;
 * 0 if there are no points. */
static int diagonal_corners(float (*pts)[2], uint32_t n, float q[4][2], float *side)
{
    float centre[2] = {0, 0}, minus[2] = {0, 0}, plus[2] = {0, 0}, far_minus, far_plus;
    int has_minus, has_plus;
    if (farthest(pts, n, centre, NULL, 0, q[0]) < 0) return 0;
    farthest(pts, n, q[0], NULL, 0, q[2]);
    farthest_sides(pts, n, q[0], q[2], minus, plus, &far_minus, &far_plus);
    has_minus = far_minus > -1; /* (farthest leaves its output alone when no point is farther than -1) */
    has_plus = far_plus > -1;
    *side = 1;
    if (has_minus) q[3][0] = minus[0], q[3][1] = minus[1];
    if (has_plus) q[1][0] = plus[0], q[1][1] = plus[1];
    if (far_minus > far_plus) { /* b on the farther side */
        *side = -1;
        if (has_minus) q[1][0] = minus[0], q[1][1] = minus[1];
        if (has_plus) q[3][0] = plus[0], q[3][1] = plus[1];
    }
    return 1;
}

/* Those corners read again with a-c as an edge: b is on the far edge,
 * which may run along a-c (a strip of rows), so b becomes its end farthest
 * along a-c of the points as far from a-c (to 1/10000); the far edge's
 * other corner e lies beyond the diagonal from b: beyond c-b (from a) when
 * b is next to a, else beyond a-b (from c), where then nothing is. */
static void edge_corners(float (*pts)[2], uint32_t n, float q[4][2], float side)
{
    float b[2], e1[2] = {0, 0}, e2[2] = {0, 0}, far = side * across(q[0], q[2], q[1]), best = -INFINITY;
    uint32_t i;
    b[0] = q[1][0], b[1] = q[1][1];
    for (i = 0; i < n; i++) {
        float along = (pts[i][0] - q[0][0]) * (q[2][0] - q[0][0]) + (pts[i][1] - q[0][1]) * (q[2][1] - q[0][1]);
        if (side * across(q[0], q[2], pts[i]) >= far * (1 - 1e-4f) && along > best) { /* (never a NaN) */
            best = along;
            b[0] = pts[i][0], b[1] = pts[i][1];
        }
    }
    q[1][0] = q[2][0], q[1][1] = q[2][1]; /* a, c, then e and b, or b and e */
    if (farthest(pts, n, q[1], b, across(q[1], b, q[0]) > 0 ? -1 : 1, e1) >
        farthest(pts, n, q[0], b, across(q[0], b, q[1]) > 0 ? -1 : 1, e2)) {
        q[2][0] = e1[0], q[2][1] = e1[1];
        q[3][0] = b[0], q[3][1] = b[1];
    } else {
        q[2][0] = b[0], q[2][1] = b[1];
        q[3][0] = e2[0], q[3][1] = e2[1];
    }
}

/* A camera's rays (one origin) meet a plane across their mean direction
 * in a grid, most often turned against any fixed axes and in perspective
 * (a block of rows is a trapezoid), where a Morton code over fixed axes
 * makes runs of 16 that sprawl.  So the grid's own coordinates: its four
 * corners (as a diagonal, else as an edge: a long strip's long edge is
 * longer than its diagonals; the one that holds every point), and the
 * projective map of the quadrilateral they make onto a rectangle of cells,
 * the lattice's own steps when they make about n cells, else of one ray's
 * share of the area each, so that 16 rays in Morton order are about 4 x 4
 * pixels.  Returns 0 (the axes' plan stays) when that fails: the points on
 * a line, say. */
static int grid_plan(const durer_ray *rays, uint32_t n, const double mean[3], float (*pts)[2], key_plan *p)
{
    double (*f)[3] = p->frame, len = sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]);
    double wu = 0, wv = 0, du, dv;
    float q[4][2] = {{0, 0}, {0, 0}, {0, 0}, {0, 0}}, diagonal[4][2], side;
    uint32_t i, away;
    int k, least = 0;
    if (!(len > 0) || !(len < INFINITY)) return 0;
    for (k = 0; k < 3; k++) {
        f[0][k] = mean[k] / len;
        least = fabs(f[0][k]) < fabs(f[0][least]) ? k : least;
    }
    for (k = 0; k < 3; k++) f[1][k] = (k == least) - f[0][least] * f[0][k]; /* the axis least along it, across */
    len = sqrt(f[1][0] * f[1][0] + f[1][1] * f[1][1] + f[1][2] * f[1][2]);
    for (k = 0; k < 3; k++) f[1][k] /= len;
    for (k = 0; k < 3; k++) f[2][k] = f[0][(k + 1) % 3] * f[1][(k + 2) % 3] - f[0][(k + 2) % 3] * f[1][(k + 1) % 3];
    for (i = 0, away = 0; i < n; i++)
        if (!plane_point(rays[i].direction, p, pts[i])) pts[i][0] = pts[i][1] = NAN, away++; /* (or not finite) */
    if (away > n / 64) return 0; /* not a camera's: rays all round, say; the axes sort those better */
    /* a-c as a diagonal, unless d is near it: then as an edge first */
    if (!diagonal_corners(pts, n, q, &side)) return 0;
    memcpy(diagonal, q, sizeof q);
    if (!(4 * fabsf(across(q[0], q[2], q[3])) > fabsf(across(q[0], q[2], q[1])))) edge_corners(pts, n, q, side);
    square_map(q, p->to);
    if (!inside(pts, n, p->to, &du, &dv)) {
        if (memcmp(diagonal, q, sizeof q)) memcpy(q, diagonal, sizeof q);
        else edge_corners(pts, n, q, side);
        square_map(q, p->to);
        if (!inside(pts, n, p->to, &du, &dv)) return 0;
    }
    wu = 1 / du;
    wv = 1 / dv;
    if (!((wu + 1) * (wv + 1) < 2.0 * n && (wu + 1) * (wv + 1) > 0.5 * n)) {
        double x[4], y[4], pitch;
        for (k = 0; k < 4; k++) x[k] = q[k][0], y[k] = q[k][1];
        pitch = sqrt(fabs((x[0] - x[2]) * (y[1] - y[3]) - (x[1] - x[3]) * (y[0] - y[2])) / 2 / n);
        wu = (apart(q[0], q[1]) + apart(q[3], q[2])) / 2 / pitch;
        wv = (apart(q[0], q[3]) + apart(q[1], q[2])) / 2 / pitch;
    }
    if (!(wu < 65535 && wv < 65535)) return 0; /* (and NaN) a grid too thin */
    for (k = 0; k < 3; k++) { /* and half a cell on: a lattice point in the middle of its cell */
        p->to[0][k] = p->to[0][k] * wu + p->to[2][k] / 2;
        p->to[1][k] = p->to[1][k] * wv + p->to[2][k] / 2;
    }
    for (k = 0; k < 2; k++) {
        double cells = (k ? wv : wu) + 2;
        p->bits[k] = 1;
        while ((double)(1u << p->bits[k]) < cells) p->bits[k]++;
    }
    p->grid = 1;
    p->octant_shift = p->bits[0] + p->bits[1];
    return 1;
}

static void plan_keys(const durer_ray *rays, uint32_t n, float (*pts)[2], key_plan *p)
{
    /* bits per axis, by how many vary (within spread2's and spread3's 16 and 10) */
    static const int budget[2][4] = {{0, 10, 10, 8}, {0, 10, 10, 9}};
    double hi[6], c[6], mean[3] = {0, 0, 0};
    const durer_ray *first = NULL;
    uint32_t i;
    int k, g, shift = 0, one_origin = 1;
    /* one origin (bits alike): a camera's, the grid plan */
    for (i = 0; i < n; i++) {
        durer_vec3 o = rays[i].origin, d = rays[i].direction;
        if (!finite3(o) || !finite3(d)) continue;
        first = first ? first : &rays[i];
        one_origin &= !memcmp(&o, &first->origin, sizeof o);
        mean[0] += d.x;
        mean[1] += d.y;
        mean[2] += d.z;
    }
    p->grid = 0;
    if (first && one_origin && grid_plan(rays, n, mean, pts, p)) return;
    for (k = 0; k < 6; k++) {
        p->lo[k] = INFINITY;
        hi[k] = -INFINITY;
    }
    for (i = 0; i < n; i++) {
        if (!ray_point(&rays[i], c)) continue;
        for (k = 0; k < 6; k++) {
            p->lo[k] = c[k] < p->lo[k] ? c[k] : p->lo[k];
            hi[k] = c[k] > hi[k] ? c[k] : hi[k];
        }
    }
    for (g = 1; g >= 0; g--) { /* the direction in the low bits, the origin above */
        double extent = 0;
        p->axes[g] = 0;
        for (k = 3 * g; k < 3 * g + 3; k++) {
            double e = hi[k] - p->lo[k];
            if (!(e > 0) || !isfinite(e)) continue;
            p->axis[g][p->axes[g]++] = k;
            extent = e > extent ? e : extent;
        }
        p->scale[g] = p->axes[g] ? 1 / extent : 0;
        p->bits[g] = budget[g][p->axes[g]];
        if (!(p->scale[g] < INFINITY)) p->axes[g] = 0; /* an extent so small that 1 / it overflows: one cell */
        shift += p->axes[g] * p->bits[g];
    }
    p->octant_shift = shift; /* at most 3 x 8 + 3 x 9 = 51 bits below the octant */
}

/* The Morton code of group g's varying axes of point c. */
static uint64_t morton(const key_plan *p, int g, const double c[6])
{
    uint32_t q[3] = {0, 0, 0};
    int k;
    for (k = 0; k < p->axes[g]; k++) {
        int a = p->axis[g][k];
        q[k] = cell((c[a] - p->lo[a]) * p->scale[g] * (double)(1u << p->bits[g]), p->bits[g]);
    }
    switch (p->axes[g]) {
    case 3: return spread3(q[0]) << 2 | spread3(q[1]) << 1 | spread3(q[2]);
    case 2: return spread2(q[0]) << 1 | spread2(q[1]);
    case 1: return q[0];
    default: return 0;
    }
}

/* Ray i's key; under a grid plan, pt is its plane point (NaN: none). */
static uint64_t ray_key(const durer_ray *r, const key_plan *p, const float pt[2])
{
    double c[6];
    if (p->grid) { /* cells u, v: a Morton code of their low bits, the longer one's others above */
        const double(*m)[3] = p->to;
        double w;
        uint32_t u, v, low;
        int both;
        if (pt[0] != pt[0]) return (uint64_t)8 << p->octant_shift; /* bad, or away from the plane: last */
        w = 1 / (m[2][0] * pt[0] + m[2][1] * pt[1] + m[2][2]);
        u = cell((m[0][0] * pt[0] + m[0][1] * pt[1] + m[0][2]) * w, p->bits[0]);
        v = cell((m[1][0] * pt[0] + m[1][1] * pt[1] + m[1][2]) * w, p->bits[1]);
        both = p->bits[0] < p->bits[1] ? p->bits[0] : p->bits[1];
        low = (1u << both) - 1;
        return octant(r->direction) << p->octant_shift | (uint64_t)(u >> both | v >> both) << (2 * both) |
               spread2(u & low) << 1 | spread2(v & low);
    }
    if (!ray_point(r, c)) return 0;
    return octant(r->direction) << p->octant_shift | morton(p, 0, c) << (p->axes[1] * p->bits[1]) | morton(p, 1, c);
}

size_t dr_stream_bytes(uint32_t n) { return n * (2 * sizeof(uint64_t) + 2 * sizeof(uint32_t) + 2 * sizeof(float)); }

/* An LSD radix sort, stable, of the keys (the two buffers of each of keys
 * and order: the one where they end), one pass per byte in use. */
dr_stream_order dr_stream_sort(const durer_ray *rays, uint32_t n, void *memory)
{
    uint64_t *keys[2];
    uint32_t *order[2], i;
    float(*pts)[2];
    key_plan plan;
    dr_stream_order o;
    int shift, digit, from = 0;
    keys[0] = (uint64_t *)memory;
    keys[1] = keys[0] + n;
    order[0] = (uint32_t *)(keys[1] + n);
    order[1] = order[0] + n;
    pts = (float(*)[2])(void *)(order[1] + n);
    plan_keys(rays, n, pts, &plan);
    for (i = 0; i < n; i++) {
        keys[0][i] = ray_key(&rays[i], &plan, pts[i]);
        order[0][i] = i;
    }
    /* digits of 11 bits for large blocks (a camera's 2^22 keys in two
     * passes, not three), of 8 for small ones (whose passes the 2048 counts
     * would outweigh); a stable LSD sort orders alike for any digit */
    digit = n >= 4096 ? RADIX_BITS : 8;
    for (shift = 0; shift < plan.octant_shift + 4; shift += digit) { /* the bits in use: octant, and a grid's last bit */
        uint32_t count[1u << RADIX_BITS], at = 0, mask = (1u << digit) - 1, b;
        int to = 1 - from;
        memset(count, 0, (mask + 1) * sizeof *count);
        for (i = 0; i < n; i++) count[keys[from][i] >> shift & mask]++;
        if (count[keys[from][0] >> shift & mask] == n) continue;
        for (b = 0; b <= mask; b++) {
            uint32_t c = count[b];
            count[b] = at;
            at += c;
        }
        for (i = 0; i < n; i++) {
            uint32_t j = count[keys[from][i] >> shift & mask]++;
            keys[to][j] = keys[from][i];
            order[to][j] = order[from][i];
        }
        from = to;
    }
    o.ray = order[from];
    o.key = keys[from];
    o.cells = plan.grid ? ~(uint64_t)15 : 0;
    return o;
}

/* A bundle ends with its block of cells (under a grid plan: about 4 x 4
 * pixels), or at DR_STREAM_BUNDLE rays. */
int dr_stream_bundle(const dr_stream_order *o, uint32_t at, uint32_t end)
{
    int m = (int)(end - at < DR_STREAM_BUNDLE ? end - at : DR_STREAM_BUNDLE), k;
    for (k = 1; k < m; k++)
        if ((o->key[at + k] ^ o->key[at]) & o->cells) return k;
    return m;
}

typedef struct stream_job {
    const durer_scene *s;
    const durer_ray *rays; /* the block's */
    dr_stream_order order;
    uint32_t n;
    durer_hit *hits; /* NULL: occlusion */
    int *results;
} stream_job;

/* As dr_hit_publish, member by member, so that the caller's padding stays as it was. */
static void copy_hit(durer_hit *to, const durer_hit *from)
{
    to->t = from->t;
    to->object_id = from->object_id;
    to->primitive_index = from->primitive_index;
    to->instance_id = from->instance_id;
    to->material_id = from->material_id;
    to->point = from->point;
    to->normal = from->normal;
    to->u = from->u;
    to->v = from->v;
    to->front_face = from->front_face;
    to->point_error = from->point_error;
}

static void stream_task(void *ctx, int task)
{
    const stream_job *j = (const stream_job *)ctx;
    uint32_t begin = (uint32_t)task * TASK, end = begin + TASK < j->n ? begin + TASK : j->n, b, i;
    int m;
    const uint32_t *order = j->order.ray;
    for (b = begin; b < end; b += (uint32_t)m) {
        durer_ray rays[DR_STREAM_BUNDLE];
        durer_hit hits[DR_STREAM_BUNDLE];
        int results[DR_STREAM_BUNDLE], k;
        m = dr_stream_bundle(&j->order, b, end);
        if (!j->hits) {
            for (i = b; i < b + (uint32_t)m; i++) j->results[order[i]] = durer_occluded(j->s, &j->rays[order[i]]);
            continue;
        }
        for (k = 0; k < m; k++) rays[k] = j->rays[order[b + k]];
        dr_cast_bundle(j->s, rays, m, hits, results, 1); /* with point_error, as durer_cast */
        for (k = 0; k < m; k++) {
            uint32_t at = order[b + k];
            j->results[at] = results[k];
            if (results[k] == DURER_HIT) copy_hit(&j->hits[at], &hits[k]);
            else if (results[k] == DURER_MISS) j->hits[at].t = INFINITY; /* as durer_cast tells a miss */
        }
    }
}

static durer_status stream(const durer_scene *s, const durer_ray *rays, size_t n, durer_hit *hits, int *results,
                           const durer_stream_options *options)
{
    const durer_allocator *a;
    durer_stream_options defaults;
    size_t block = n < DR_STREAM_BLOCK ? n : DR_STREAM_BLOCK, size, done;
    void *memory;
    int threads;
    if (!s) return DURER_ERROR_INVALID_ARGUMENT;
    if (!s->committed) return DURER_ERROR_NOT_COMMITTED;
    if (!options) {
        durer_stream_options_default(&defaults);
        options = &defaults;
    }
    if (options->threads < 0) return DURER_ERROR_INVALID_ARGUMENT;
    if (n == 0) return DURER_OK;
    if (!rays || !results) return DURER_ERROR_INVALID_ARGUMENT;
    threads = options->threads ? options->threads : dr_online_cores();
    /* The scene is const here: its allocator is called directly, as CSG
     * spans do (shapes/spans.c), and the scene's count is left alone. */
    a = &s->alloc;
    size = dr_stream_bytes((uint32_t)block);
    memory = a->alloc(a->user, size);
    if (!memory) return DURER_ERROR_OUT_OF_MEMORY;
    for (done = 0; done < n; done += block) {
        stream_job j;
        uint32_t m = (uint32_t)(n - done < block ? n - done : block);
        j.s = s;
        j.rays = rays + done;
        j.order = dr_stream_sort(j.rays, m, memory);
        j.n = m;
        j.hits = hits ? hits + done : NULL;
        j.results = results + done;
        dr_parallel_for(threads, (int)((m + TASK - 1) / TASK), stream_task, NULL, &j);
    }
    a->free(a->user, memory, size);
    return DURER_OK;
}

durer_status durer_cast_stream(const durer_scene *s, const durer_ray *rays, size_t n, durer_hit *hits, int *results,
                               const durer_stream_options *options)
{
    if (n > 0 && !hits) return DURER_ERROR_INVALID_ARGUMENT;
    return stream(s, rays, n, hits, results, options);
}

durer_status durer_occluded_stream(const durer_scene *s, const durer_ray *rays, size_t n, int *results,
                                   const durer_stream_options *options)
{
    return stream(s, rays, n, NULL, results, options);
}
