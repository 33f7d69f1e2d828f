// oracle.cpp -- the accuracy lab's exact ground truth (see oracle.h).
//
// The one translation unit that includes CGAL (compiling it costs ~12 s and
// ~0.9 GB, so it stays one file).  Kernel: Epeck, whose predicates are exact
// and whose constructions are exact rationals, so the ray origin + direction
// is exact rather than a rounded second point.  Exact rationals are rounded
// to double by MPFR (mpfr_set_q at 53 bits, to nearest, with IEEE double's
// exponent range and subnormals); CGAL::to_double and mpq_get_d do not round
// correctly.  Square roots (spheres) are taken at 400 bits and rounded once,
// after the stable root formula, so no cancellation eats those bits.
//
// Every answer is cross-checked against a second CGAL predicate where the two
// must agree (do_intersect against the edge orientations, against the slab
// interval, against the discriminant); a disagreement aborts the lab, since
// an oracle that contradicts itself cannot judge anything.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Projection_traits_xy_3.h>
#include <CGAL/Projection_traits_xz_3.h>
#include <CGAL/Projection_traits_yz_3.h>
#include <CGAL/intersections.h>

#include <gmp.h>
#include <mpfr.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "oracle.h"

namespace
{

typedef CGAL::Exact_predicates_exact_constructions_kernel K;
typedef K::FT FT;
typedef K::Point_3 Point;
typedef K::Vector_3 Vector;

const mpfr_prec_t kRootBits = 400;

// The GMP rational under Epeck's exact number type, whichever CGAL chose.
#ifdef CGAL_USE_GMPXX
[[maybe_unused]] mpq_srcptr mpq_of(const mpq_class &q) { return q.get_mpq_t(); }
#endif
[[maybe_unused]] mpq_srcptr mpq_of(const CGAL::Gmpq &q) { return q.mpq(); }
#ifdef CGAL_USE_BOOST_MP
[[maybe_unused]] mpq_srcptr mpq_of(const boost::multiprecision::mpq_rational &q) { return q.backend().data(); }
#endif

[[noreturn]] void oracle_broken(const char *what)
{
    std::fprintf(stderr, "oracle: internal contradiction: %s\n", what);
    std::abort();
}

// An MPFR number that frees itself.
struct Big {
    mpfr_t v;
    explicit Big(mpfr_prec_t bits = kRootBits) { mpfr_init2(v, bits); }
    Big(const FT &x) : Big() { mpfr_set_q(v, mpq_of(CGAL::exact(x)), MPFR_RNDN); }
    ~Big() { mpfr_clear(v); }
    Big(const Big &) = delete;
    Big &operator=(const Big &) = delete;
};

// Round to the nearest double, honouring double's subnormals and overflow.
double round_big(const Big &x)
{
    Big d(53);
    int inexact = mpfr_set(d.v, x.v, MPFR_RNDN);
    mpfr_subnormalize(d.v, inexact, MPFR_RNDN);
    return mpfr_get_d(d.v, MPFR_RNDN);
}

double round_exact(const FT &x)
{
    Big d(53);
    int inexact = mpfr_set_q(d.v, mpq_of(CGAL::exact(x)), MPFR_RNDN);
    mpfr_subnormalize(d.v, inexact, MPFR_RNDN);
    return mpfr_get_d(d.v, MPFR_RNDN);
}

// The unit vector of an exact or 400-bit vector, each component rounded.
durer_vec3 unit_big(const Big &x, const Big &y, const Big &z)
{
    Big len, sq;
    mpfr_sqr(len.v, x.v, MPFR_RNDN);
    mpfr_sqr(sq.v, y.v, MPFR_RNDN);
    mpfr_add(len.v, len.v, sq.v, MPFR_RNDN);
    mpfr_sqr(sq.v, z.v, MPFR_RNDN);
    mpfr_add(len.v, len.v, sq.v, MPFR_RNDN);
    mpfr_sqrt(len.v, len.v, MPFR_RNDN);
    durer_vec3 u;
    Big c;
    mpfr_div(c.v, x.v, len.v, MPFR_RNDN);
    u.x = round_big(c);
    mpfr_div(c.v, y.v, len.v, MPFR_RNDN);
    u.y = round_big(c);
    mpfr_div(c.v, z.v, len.v, MPFR_RNDN);
    u.z = round_big(c);
    return u;
}

durer_vec3 unit_exact(const Vector &n)
{
    Big x(n.x()), y(n.y()), z(n.z());
    return unit_big(x, y, z);
}

Point point_of(durer_vec3 p) { return Point(p.x, p.y, p.z); }
Vector vector_of(durer_vec3 v) { return Vector(v.x, v.y, v.z); }

// The exact ray: the line o + t d with tmin < t <= tmax (either may be infinite).
struct ExactRay {
    Point o;
    Vector d;
    FT tmin, tmax;
    bool tmin_inf, tmax_inf;
};

ExactRay exact_ray(const durer_ray *r)
{
    ExactRay e{point_of(r->origin),      vector_of(r->direction), FT(0), FT(0),
               std::isinf(r->tmin) != 0, std::isinf(r->tmax) != 0};
    if (!e.tmin_inf) e.tmin = FT(r->tmin);
    if (!e.tmax_inf) e.tmax = FT(r->tmax);
    return e;
}

bool in_range(const ExactRay &r, const FT &t) { return (r.tmin_inf || t > r.tmin) && (r.tmax_inf || t <= r.tmax); }

bool at_range_end(const ExactRay &r, const FT &t)
{
    return (!r.tmin_inf && t == r.tmin) || (!r.tmax_inf && t == r.tmax);
}

or_answer no_hit()
{
    or_answer a;
    a.hit = 0;
    a.boundary = 0;
    a.t = NAN;
    a.normal.x = a.normal.y = a.normal.z = NAN;
    a.axes = 0;
    a.leaf = -1;
    return a;
}

// What the spawn lab needs beyond the rounded answer: the exact t (a
// rational, or the 400-bit root for spheres) for the exact hit point, and the
// exact object-space normal (durer's orientation) to map through an affine map.
struct ExactT {
    bool big = false; // t is b, not q
    FT q;
    Big b;
    Vector n = CGAL::NULL_VECTOR;
};

durer_vec3 vec3(double x, double y, double z)
{
    durer_vec3 v;
    v.x = x, v.y = y, v.z = z;
    return v;
}

// ------------------------------------------------------------- triangles

or_answer triangle_exact(const ExactRay &ray, const Point &a, const Point &b, const Point &c, ExactT *et = nullptr)
{
    or_answer ans = no_hit();
    Vector n = CGAL::cross_product(b - a, c - a);
    if (n == CGAL::NULL_VECTOR) { // collinear (float rounding can do this): no answer to give
        ans.boundary = 1;
        return ans;
    }
    Point q = ray.o + ray.d; // exact: a construction in Epeck
    bool meets = CGAL::do_intersect(K::Ray_3(ray.o, q), K::Triangle_3(a, b, c));
    FT dn = ray.d * n;
    if (dn == 0) { // the line is parallel to the plane: in it, or never meeting it
        ans.boundary = meets;
        return ans;
    }
    // Edge signs: the line against each directed edge.  It crosses the
    // closed triangle exactly when no two signs are opposite.
    CGAL::Orientation s0 = CGAL::orientation(ray.o, q, a, b);
    CGAL::Orientation s1 = CGAL::orientation(ray.o, q, b, c);
    CGAL::Orientation s2 = CGAL::orientation(ray.o, q, c, a);
    bool pos = s0 == CGAL::POSITIVE || s1 == CGAL::POSITIVE || s2 == CGAL::POSITIVE;
    bool neg = s0 == CGAL::NEGATIVE || s1 == CGAL::NEGATIVE || s2 == CGAL::NEGATIVE;
    bool crosses = !(pos && neg);
    FT t = ((a - ray.o) * n) / dn;
    if (meets != (crosses && t >= 0)) oracle_broken("triangle: do_intersect against edge orientations");
    if (!crosses || !in_range(ray, t)) return ans;
    ans.hit = 1;
    ans.boundary = s0 == CGAL::COPLANAR || s1 == CGAL::COPLANAR || s2 == CGAL::COPLANAR || at_range_end(ray, t);
    ans.t = round_exact(t);
    ans.normal = unit_exact(n);
    if (et) et->q = t, et->n = n;
    return ans;
}

// --------------------------------------------------------------- spheres

// A 3x3 rational matrix mapping object-space normals to world space.
struct NormalMap {
    bool identity;
    FT m[3][3];
};

// The sphere |p - c|^2 = r2 along the exact ray: the smallest root in
// (tmin, tmax].  With f = o - c, a = d.d, b = f.d and k = f.f - r2 the roots
// of g(t) = a t^2 + 2 b t + k are (-b -+ sqrt(b^2 - a k)) / a; which root is
// in range is decided exactly from the signs of g and of the vertex -b/a.
or_answer sphere_exact(const ExactRay &ray, const Point &c, const FT &r2, const NormalMap &nm, ExactT *et = nullptr)
{
    or_answer ans = no_hit();
    Vector f = ray.o - c;
    FT a = ray.d * ray.d, b = f * ray.d, k = f * f - r2;
    FT disc = b * b - a * k, vertex = -b / a;
    if (k > 0) { // outside: the ball and its surface are met alike
        bool meets = CGAL::do_intersect(K::Ray_3(ray.o, ray.o + ray.d), K::Sphere_3(c, r2));
        if (meets != (disc >= 0 && b <= 0)) oracle_broken("sphere: do_intersect against the discriminant");
    }
    if (disc < 0) return ans;
    auto g = [&](const FT &t) { return (a * t + 2 * b) * t + k; };
    CGAL::Sign g_min = ray.tmin_inf ? CGAL::POSITIVE : CGAL::sign(g(ray.tmin));
    CGAL::Sign g_max = ray.tmax_inf ? CGAL::POSITIVE : CGAL::sign(g(ray.tmax));
    bool vertex_above_min = ray.tmin_inf || vertex > ray.tmin;
    bool vertex_below_max = ray.tmax_inf || vertex <= ray.tmax;
    bool near_above = g_min == CGAL::POSITIVE && vertex_above_min;
    bool near_below = ray.tmax_inf || g_max != CGAL::POSITIVE || vertex_below_max;
    bool far_above = g_min == CGAL::NEGATIVE || vertex_above_min;
    bool far_below = ray.tmax_inf || (g_max != CGAL::NEGATIVE && vertex_below_max);
    int root;
    if (near_above && near_below) root = 0;
    else if (far_above && far_below) root = 1;
    else return ans;
    ans.hit = 1;
    ans.boundary = disc == 0 || g_min == CGAL::ZERO || g_max == CGAL::ZERO;

    Big t;
    if (disc == 0) {
        Big v(vertex);
        mpfr_set(t.v, v.v, MPFR_RNDN);
    } else {
        // q = -(b + sign(b) sqrt(disc)) never cancels; the roots are q/a and k/q.
        Big sq(disc), bb(b), aa(a), kk(k), q;
        mpfr_sqrt(sq.v, sq.v, MPFR_RNDN);
        if (b > 0) mpfr_add(q.v, bb.v, sq.v, MPFR_RNDN);
        else mpfr_sub(q.v, bb.v, sq.v, MPFR_RNDN);
        mpfr_neg(q.v, q.v, MPFR_RNDN);
        bool q_gives_near = b > 0; // q < 0: q/a is the smaller root
        if ((root == 0) == q_gives_near) mpfr_div(t.v, q.v, aa.v, MPFR_RNDN);
        else mpfr_div(t.v, kk.v, q.v, MPFR_RNDN);
    }
    ans.t = round_big(t);
    if (et) {
        et->big = true;
        mpfr_set(et->b.v, t.v, MPFR_RNDN);
    }

    // Normal f + t d in object space, then mapped to world space.
    Big p[3], dt;
    const FT fc[3] = {f.x(), f.y(), f.z()}, dc[3] = {ray.d.x(), ray.d.y(), ray.d.z()};
    for (int i = 0; i < 3; i++) {
        Big fi(fc[i]), di(dc[i]);
        mpfr_mul(dt.v, di.v, t.v, MPFR_RNDN);
        mpfr_add(p[i].v, fi.v, dt.v, MPFR_RNDN);
    }
    if (nm.identity) {
        ans.normal = unit_big(p[0], p[1], p[2]);
        return ans;
    }
    Big w[3], term;
    for (int i = 0; i < 3; i++) {
        mpfr_set_zero(w[i].v, 1);
        for (int j = 0; j < 3; j++) {
            Big mij(nm.m[i][j]);
            mpfr_mul(term.v, mij.v, p[j].v, MPFR_RNDN);
            mpfr_add(w[i].v, w[i].v, term.v, MPFR_RNDN);
        }
    }
    ans.normal = unit_big(w[0], w[1], w[2]);
    return ans;
}

// ----------------------------------------------------------------- boxes

// Where the whole line is inside the closed box [lo, hi]: [enter, leave], with
// the axes whose slabs give each end.  Empty when `empty`.
struct SlabRange {
    bool empty;
    FT enter, leave;
    int enter_axes, leave_axes;
    bool unbounded; // no axis bounds the line (cannot happen: d != 0)
};

SlabRange slab_range(const ExactRay &ray, const Point &lo, const Point &hi)
{
    SlabRange g{false, FT(0), FT(0), 0, 0, true};
    for (int k = 0; k < 3; k++) {
        FT o = ray.o[k], d = ray.d[k];
        if (d == 0) {
            if (o < lo[k] || o > hi[k]) g.empty = true;
            continue;
        }
        FT tn = (lo[k] - o) / d, tf = (hi[k] - o) / d;
        if (d < 0) std::swap(tn, tf);
        if (g.unbounded) {
            g.enter = tn;
            g.leave = tf;
            g.enter_axes = g.leave_axes = 1 << k;
            g.unbounded = false;
            continue;
        }
        if (tn > g.enter) g.enter = tn, g.enter_axes = 1 << k;
        else if (tn == g.enter) g.enter_axes |= 1 << k;
        if (tf < g.leave) g.leave = tf, g.leave_axes = 1 << k;
        else if (tf == g.leave) g.leave_axes |= 1 << k;
    }
    if (g.unbounded || g.enter > g.leave) g.empty = true;
    return g;
}

int lowest_axis(int axes) { return (axes & 1) ? 0 : ((axes & 2) ? 1 : 2); }

// The outward normal of the box face on `axis` that a line along d enters
// (entering) or leaves.
durer_vec3 face_normal(const ExactRay &ray, int axis, bool entering)
{
    durer_vec3 n = {0, 0, 0};
    double s = ray.d[axis] > 0 ? 1 : -1;
    if (entering) s = -s;
    if (axis == 0) n.x = s;
    else if (axis == 1) n.y = s;
    else n.z = s;
    return n;
}

or_answer box_exact(const ExactRay &ray, const Point &lo, const Point &hi, ExactT *et = nullptr)
{
    or_answer ans = no_hit();
    SlabRange g = slab_range(ray, lo, hi);
    bool meets = CGAL::do_intersect(K::Ray_3(ray.o, ray.o + ray.d), K::Iso_cuboid_3(lo, hi));
    if (meets != (!g.empty && g.leave >= 0)) oracle_broken("box: do_intersect against the slab interval");
    if (g.empty) return ans;
    bool entering;
    FT t;
    if (in_range(ray, g.enter)) t = g.enter, entering = true;
    else if ((ray.tmin_inf || g.enter <= ray.tmin) && in_range(ray, g.leave)) t = g.leave, entering = false;
    else return ans;
    ans.hit = 1;
    ans.boundary = at_range_end(ray, t) || g.enter == g.leave;
    ans.t = round_exact(t);
    ans.axes = entering ? g.enter_axes : g.leave_axes;
    ans.normal = face_normal(ray, lowest_axis(ans.axes), entering);
    if (et) et->q = t, et->n = vector_of(ans.normal);
    return ans;
}

// Membership of the open slab range just before and just after t.
bool inside_before(const SlabRange &g, const FT &t) { return !g.empty && g.enter < t && t <= g.leave; }
bool inside_after(const SlabRange &g, const FT &t) { return !g.empty && g.enter <= t && t < g.leave; }

bool combine(int op, bool a, bool b)
{
    if (op == DURER_CSG_UNION) return a || b;
    if (op == DURER_CSG_INTERSECTION) return a && b;
    return a && !b;
}

or_answer box_pair_csg_exact(const ExactRay &ray, int op, const Point lo[2], const Point hi[2], ExactT *et = nullptr)
{
    or_answer ans = no_hit();
    SlabRange g[2] = {slab_range(ray, lo[0], hi[0]), slab_range(ray, lo[1], hi[1])};
    // Candidates: the ends of both ranges, each with its box and face.
    struct Candidate {
        FT t;
        int leaf, axes;
        bool enter;
    };
    std::vector<Candidate> cands;
    for (int i = 0; i < 2; i++) {
        if (g[i].empty || g[i].enter == g[i].leave) continue; // regularised: a touch is nothing
        cands.push_back({g[i].enter, i, g[i].enter_axes, true});
        cands.push_back({g[i].leave, i, g[i].leave_axes, false});
    }
    const Candidate *best = nullptr;
    bool tie = false;
    for (const Candidate &c : cands) {
        if (!in_range(ray, c.t)) continue;
        bool before = combine(op, inside_before(g[0], c.t), inside_before(g[1], c.t));
        bool after = combine(op, inside_after(g[0], c.t), inside_after(g[1], c.t));
        if (before == after) continue;
        if (!best || c.t < best->t) best = &c, tie = false;
        else if (c.t == best->t) tie = true;
    }
    if (!best) return ans;
    bool entering = !combine(op, inside_before(g[0], best->t), inside_before(g[1], best->t));
    ans.hit = 1;
    ans.boundary = tie || at_range_end(ray, best->t);
    ans.t = round_exact(best->t);
    ans.leaf = best->leaf;
    ans.axes = best->axes;
    ans.normal = face_normal(ray, lowest_axis(best->axes), entering);
    if (et) et->q = best->t, et->n = vector_of(ans.normal);
    return ans;
}

// -------------------------------------------------------------- polygons

template <class Traits> CGAL::Bounded_side side_2(const std::vector<Point> &v, const Point &p)
{
    return CGAL::bounded_side_2(v.begin(), v.end(), p, Traits());
}

or_answer polygon_exact(const ExactRay &ray, const std::vector<Point> &v, ExactT *et = nullptr)
{
    or_answer ans = no_hit();
    Vector n = CGAL::NULL_VECTOR; // Newell: the sum of p_i x p_i+1, twice the area vector
    for (size_t i = 0; i < v.size(); i++)
        n = n + CGAL::cross_product(v[i] - CGAL::ORIGIN, v[(i + 1) % v.size()] - CGAL::ORIGIN);
    for (const Point &p : v)
        if ((p - v[0]) * n != 0) {
            ans.hit = -1; // not exactly planar: there is no exact answer to give
            return ans;
        }
    FT dn = ray.d * n;
    if (dn == 0) {
        ans.boundary = (ray.o - v[0]) * n == 0;
        return ans;
    }
    FT t = ((v[0] - ray.o) * n) / dn;
    if (!in_range(ray, t)) return ans;
    Point p = ray.o + t * ray.d;
    FT ax = CGAL::abs(n.x()), ay = CGAL::abs(n.y()), az = CGAL::abs(n.z());
    CGAL::Bounded_side side;
    if (ax >= ay && ax >= az) side = side_2<CGAL::Projection_traits_yz_3<K>>(v, p);
    else if (ay >= az) side = side_2<CGAL::Projection_traits_xz_3<K>>(v, p);
    else side = side_2<CGAL::Projection_traits_xy_3<K>>(v, p);
    if (side == CGAL::ON_UNBOUNDED_SIDE) return ans;
    ans.hit = 1;
    ans.boundary = side == CGAL::ON_BOUNDARY || at_range_end(ray, t);
    ans.t = round_exact(t);
    ans.normal = unit_exact(n);
    if (et) et->q = t, et->n = n;
    return ans;
}

// ----------------------------------------------------------------- planes

// The plane n.p = offset (n as durer stores it: the lab gives unit normals,
// which durer's normalisation leaves exact).
or_answer plane_exact(const ExactRay &ray, const Vector &n, const FT &offset, ExactT *et = nullptr)
{
    or_answer ans = no_hit();
    FT dn = ray.d * n, above = (ray.o - CGAL::ORIGIN) * n - offset;
    if (dn == 0) {
        ans.boundary = above == 0;
        return ans;
    }
    FT t = -above / dn;
    if (!in_range(ray, t)) return ans;
    ans.hit = 1;
    ans.boundary = at_range_end(ray, t);
    ans.t = round_exact(t);
    ans.normal = unit_exact(n);
    if (et) et->q = t, et->n = n;
    return ans;
}

// ---------------------------------------------------------- affine maps

// durer's row-major affine matrix as exact rationals, and its exact inverse.
struct Affine {
    FT m[3][4];
};

Affine affine_of(const double m[16])
{
    Affine a;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++) a.m[i][j] = FT(m[4 * i + j]);
    return a;
}

Affine affine_inverse(const Affine &a)
{
    const FT(&m)[3][4] = a.m;
    Affine r;
    // Adjugate over the determinant for the linear part.
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
            r.m[i][j] = m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1];
        }
    FT det = m[0][0] * r.m[0][0] + m[0][1] * r.m[1][0] + m[0][2] * r.m[2][0];
    if (det == 0) oracle_broken("affine: a singular matrix reached the oracle");
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) r.m[i][j] = r.m[i][j] / det;
    for (int i = 0; i < 3; i++) r.m[i][3] = -(r.m[i][0] * m[0][3] + r.m[i][1] * m[1][3] + r.m[i][2] * m[2][3]);
    return r;
}

Point apply_point(const Affine &a, const Point &p)
{
    FT c[3];
    for (int i = 0; i < 3; i++) c[i] = a.m[i][0] * p.x() + a.m[i][1] * p.y() + a.m[i][2] * p.z() + a.m[i][3];
    return Point(c[0], c[1], c[2]);
}

Vector apply_vector(const Affine &a, const Vector &v)
{
    FT c[3];
    for (int i = 0; i < 3; i++) c[i] = a.m[i][0] * v.x() + a.m[i][1] * v.y() + a.m[i][2] * v.z();
    return Vector(c[0], c[1], c[2]);
}

// The ray in the object space of a primitive placed by M, given M^-1: the
// same exact line, the same t.
ExactRay local_ray(const Affine &inv, const durer_ray *ray)
{
    ExactRay local = exact_ray(ray);
    local.o = apply_point(inv, local.o);
    local.d = apply_vector(inv, local.d);
    return local;
}

// Normals map by the inverse transpose.
Vector apply_transpose(const Affine &a, const Vector &n)
{
    FT c[3];
    for (int i = 0; i < 3; i++) c[i] = a.m[0][i] * n.x() + a.m[1][i] * n.y() + a.m[2][i] * n.z();
    return Vector(c[0], c[1], c[2]);
}

// ------------------------------------------------- the spawn lab's shapes

// The exact inverses of the last few maps the spawn families asked about.
// Each shape is queried thousands of times in a row (every spawned ray, its
// side, its point error), and the exact inverse of a map with a translation
// of 1e24 and scales of 1e+-12 is the oracle's slowest step: computed once
// per map here, and its entries' exact values (Epeck's lazy numbers cache
// them) with it.  Keyed by the matrix's bits; the lab is single-threaded.
const Affine &cached_inverse(const double m[16])
{
    struct Entry {
        double m[16];
        Affine inv;
        bool used;
    };
    static Entry cache[8];
    static unsigned next;
    for (Entry &e : cache)
        if (e.used && std::memcmp(e.m, m, sizeof e.m) == 0) return e.inv;
    Entry &e = cache[next++ % 8];
    std::memcpy(e.m, m, sizeof e.m);
    e.inv = affine_inverse(affine_of(m));
    e.used = true;
    return e.inv;
}

// A shape of the spawn families in its object space, and the affine map.
struct Shape {
    const or_shape &s;
    Affine inv; // world -> object (placed only)
    explicit Shape(const or_shape &shape) : s(shape)
    {
        if (s.placed) inv = cached_inverse(s.m);
    }
    Point v(size_t k) const { return point_of(s.v[k]); }
    Point local(const Point &p) const { return s.placed ? apply_point(inv, p) : p; }
    std::vector<Point> polygon() const
    {
        std::vector<Point> pts;
        for (size_t i = 0; i < s.n; i++) pts.push_back(v(i));
        return pts;
    }
};

or_answer shape_cast(const Shape &sh, const ExactRay &world, ExactT &et)
{
    ExactRay local = world;
    NormalMap nm;
    nm.identity = !sh.s.placed;
    if (sh.s.placed) {
        local.o = apply_point(sh.inv, world.o);
        local.d = apply_vector(sh.inv, world.d);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) nm.m[i][j] = sh.inv.m[j][i];
    }
    or_answer a = no_hit();
    switch (sh.s.kind) {
    case OR_SPHERE: {
        FT r(sh.s.r);
        return sphere_exact(local, sh.v(0), r * r, nm, &et); // maps its own normal
    }
    case OR_TRIANGLE: a = triangle_exact(local, sh.v(0), sh.v(1), sh.v(2), &et); break;
    case OR_BOX: a = box_exact(local, sh.v(0), sh.v(1), &et); break;
    case OR_PLANE: a = plane_exact(local, vector_of(sh.s.v[0]), FT(sh.s.r), &et); break;
    case OR_POLYGON: a = polygon_exact(local, sh.polygon(), &et); break;
    case OR_CSG_BOXES: {
        const Point lo[2] = {sh.v(0), sh.v(2)}, hi[2] = {sh.v(1), sh.v(3)};
        a = box_pair_csg_exact(local, sh.s.op, lo, hi, &et);
        break;
    }
    }
    if (a.hit == 1 && sh.s.placed) a.normal = unit_exact(apply_transpose(sh.inv, et.n));
    return a;
}

// -1 strictly inside the closed box, +1 outside it, 0 on its boundary.
int box_side(const Point &p, const Point &lo, const Point &hi)
{
    bool inside = true;
    for (int k = 0; k < 3; k++) {
        if (p[k] < lo[k] || p[k] > hi[k]) return 1;
        inside = inside && p[k] > lo[k] && p[k] < hi[k];
    }
    return inside ? -1 : 0;
}

int sign_of(const FT &x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

Vector newell(const std::vector<Point> &v)
{
    Vector n = CGAL::NULL_VECTOR;
    for (size_t i = 0; i < v.size(); i++)
        n = n + CGAL::cross_product(v[i] - CGAL::ORIGIN, v[(i + 1) % v.size()] - CGAL::ORIGIN);
    return n;
}

int shape_side(const Shape &sh, const Point &world)
{
    Point p = sh.local(world);
    switch (sh.s.kind) {
    case OR_SPHERE: return sign_of(CGAL::squared_distance(p, sh.v(0)) - FT(sh.s.r) * FT(sh.s.r));
    case OR_TRIANGLE: return sign_of((p - sh.v(0)) * CGAL::cross_product(sh.v(1) - sh.v(0), sh.v(2) - sh.v(0)));
    case OR_POLYGON: {
        std::vector<Point> pts = sh.polygon();
        return sign_of((p - pts[0]) * newell(pts));
    }
    case OR_PLANE: return sign_of((p - CGAL::ORIGIN) * vector_of(sh.s.v[0]) - FT(sh.s.r));
    case OR_BOX: return box_side(p, sh.v(0), sh.v(1));
    case OR_CSG_BOXES: {
        int a = box_side(p, sh.v(0), sh.v(1)), b = box_side(p, sh.v(2), sh.v(3));
        bool in = combine(sh.s.op, a < 0, b < 0), out = !combine(sh.s.op, a <= 0, b <= 0);
        if (sh.s.op == DURER_CSG_DIFFERENCE) in = a < 0 && b > 0, out = !(a <= 0 && b >= 0);
        return in ? -1 : (out ? 1 : 0);
    }
    }
    return 0;
}

// x rounded away from zero to a double, so that |x| <= |rounded| <= b
// proves |x| <= b exactly.
double round_away(const Big &x)
{
    Big d(53);
    int inexact = mpfr_set(d.v, x.v, MPFR_RNDA);
    mpfr_subnormalize(d.v, inexact, MPFR_RNDA);
    return mpfr_get_d(d.v, MPFR_RNDA);
}

// Report the failure of an exception from CGAL as what it is.
template <class F> or_answer guarded(const char *what, F f)
{
    try {
        return f();
    } catch (const std::exception &e) {
        std::fprintf(stderr, "oracle: %s: %s\n", what, e.what());
        std::abort();
    }
}

} // namespace

extern "C" {

void or_init(void)
{
    mpfr_set_emin(-1073); // IEEE double: 53-bit significands, subnormals to 2^-1074
    mpfr_set_emax(1024);
}

or_answer or_sphere(const durer_ray *ray, durer_vec3 center, double radius)
{
    return guarded("sphere", [&] {
        FT r(radius);
        NormalMap id;
        id.identity = true;
        return sphere_exact(exact_ray(ray), point_of(center), r * r, id);
    });
}

or_answer or_triangle(const durer_ray *ray, const durer_vec3 v[3])
{
    return guarded("triangle",
                   [&] { return triangle_exact(exact_ray(ray), point_of(v[0]), point_of(v[1]), point_of(v[2])); });
}

or_answer or_box(const durer_ray *ray, durer_vec3 lo, durer_vec3 hi)
{
    return guarded("box", [&] { return box_exact(exact_ray(ray), point_of(lo), point_of(hi)); });
}

or_answer or_polygon(const durer_ray *ray, const durer_vec3 *v, size_t n)
{
    return guarded("polygon", [&] {
        std::vector<Point> pts;
        for (size_t i = 0; i < n; i++) pts.push_back(point_of(v[i]));
        return polygon_exact(exact_ray(ray), pts);
    });
}

or_answer or_sphere_affine(const durer_ray *ray, const double m[16], durer_vec3 center, double radius)
{
    return guarded("affine sphere", [&] {
        Affine inv = affine_inverse(affine_of(m));
        ExactRay local = local_ray(inv, ray);
        NormalMap nm; // normals map by the inverse transpose
        nm.identity = false;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) nm.m[i][j] = inv.m[j][i];
        FT r(radius);
        return sphere_exact(local, point_of(center), r * r, nm);
    });
}

or_answer or_triangle_affine(const durer_ray *ray, const double m[16], const durer_vec3 v[3])
{
    return guarded("affine triangle", [&] {
        Affine a = affine_of(m);
        return triangle_exact(exact_ray(ray), apply_point(a, point_of(v[0])), apply_point(a, point_of(v[1])),
                              apply_point(a, point_of(v[2])));
    });
}

or_answer or_box_affine(const durer_ray *ray, const double m[16], durer_vec3 lo, durer_vec3 hi)
{
    return guarded("affine box", [&] {
        Affine inv = affine_inverse(affine_of(m));
        ExactRay local = local_ray(inv, ray);
        or_answer ans = box_exact(local, point_of(lo), point_of(hi));
        if (ans.hit) { // the face normal +-e_k by the inverse transpose: +-row k of M^-1
            int k = lowest_axis(ans.axes);
            double s = (k == 0 ? ans.normal.x : k == 1 ? ans.normal.y : ans.normal.z) > 0 ? 1 : -1;
            ans.normal = unit_exact(Vector(s * inv.m[k][0], s * inv.m[k][1], s * inv.m[k][2]));
        }
        return ans;
    });
}

or_answer or_box_pair_csg(const durer_ray *ray, int op, const durer_box *a, const durer_box *b)
{
    return guarded("csg", [&] {
        const Point lo[2] = {point_of(a->min), point_of(b->min)}, hi[2] = {point_of(a->max), point_of(b->max)};
        return box_pair_csg_exact(exact_ray(ray), op, lo, hi);
    });
}

or_answer or_shape_cast(const durer_ray *ray, const or_shape *s)
{
    return guarded("shape", [&] {
        Shape sh(*s);
        ExactT et;
        return shape_cast(sh, exact_ray(ray), et);
    });
}

int or_shape_side(const or_shape *s, durer_vec3 p)
{
    try {
        return shape_side(Shape(*s), point_of(p));
    } catch (const std::exception &e) {
        std::fprintf(stderr, "oracle: side: %s\n", e.what());
        std::abort();
    }
}

int or_shape_point_error(const durer_ray *ray, const or_shape *s, durer_vec3 point, durer_vec3 *error)
{
    or_answer a = guarded("point error", [&] {
        Shape sh(*s);
        ExactT et;
        ExactRay w = exact_ray(ray);
        or_answer hit = shape_cast(sh, w, et);
        if (hit.hit != 1) return hit;
        const double p[3] = {point.x, point.y, point.z};
        double e[3];
        for (int i = 0; i < 3; i++) {
            Big x(1600); // holds o + t d - p with no rounding that matters beside t's 2^-400
            if (!et.big) { // exact: the rational o + t d - p rounded away once
                FT diff = w.o[i] + et.q * w.d[i] - FT(p[i]);
                Big r(53);
                int inexact = mpfr_set_q(r.v, mpq_of(CGAL::exact(diff)), MPFR_RNDA);
                mpfr_subnormalize(r.v, inexact, MPFR_RNDA);
                e[i] = mpfr_get_d(r.v, MPFR_RNDA);
            } else { // t is a 400-bit root: o + t d at 1600 bits, then - p
                Big di(1600), oi(1600);
                mpfr_set_d(di.v, ray->direction.x, MPFR_RNDN);
                if (i == 1) mpfr_set_d(di.v, ray->direction.y, MPFR_RNDN);
                if (i == 2) mpfr_set_d(di.v, ray->direction.z, MPFR_RNDN);
                mpfr_set_d(oi.v, i == 0 ? ray->origin.x : (i == 1 ? ray->origin.y : ray->origin.z), MPFR_RNDN);
                mpfr_mul(x.v, et.b.v, di.v, MPFR_RNDN);
                mpfr_add(x.v, x.v, oi.v, MPFR_RNDN);
                mpfr_sub_d(x.v, x.v, p[i], MPFR_RNDN);
                e[i] = round_away(x);
            }
        }
        error->x = e[0], error->y = e[1], error->z = e[2];
        return hit;
    });
    return a.hit == 1;
}

durer_vec3 or_affine_point(const double m[16], durer_vec3 x, durer_vec3 minus)
{
    Affine a = affine_of(m);
    Point p = apply_point(a, point_of(x));
    return vec3(round_exact(p.x() - FT(minus.x)), round_exact(p.y() - FT(minus.y)), round_exact(p.z() - FT(minus.z)));
}

} // extern "C"
