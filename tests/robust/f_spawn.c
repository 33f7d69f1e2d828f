/* f_spawn.c -- what the spawn families (F13-F15) share: a shape's scene in
 * each structure, its primary hit, the rays spawned from it, and their
 * judgement by the oracle (issue 14's guarantee; docs/accuracy.md F13-F15).
 *
 * From a primary hit h on the shape P, through durer_cast and durer_occluded:
 *   - durer_spawn_ray(h, d) for uniform directions d, and
 *     durer_spawn_ray_to(h, target) for targets around the hit; the side a
 *     ray leaves to is sign(d . normal), d the direction or target - point.
 *     Not judged: a side the exact normal at the exact point disagrees with
 *     (ambiguous), and inward rays into a solid thinner than 4 offsets (too
 *     thin).  The others count:
 *       wrong side  the spawned origin is not exactly on that side of P
 *       re-hit      a hit on P while the exact ray misses P, or closer than
 *                   half the exact t (the far side of a solid)
 *       leak        spawned into a closed solid, the ray escapes it
 *   - shadow pairs: a triangle Q beyond h, its hit hq, and the segments
 *     durer_spawn_ray_to(h, hq.point) and durer_spawn_ray_between(h, hq).
 *     With a blocker B across the segment, near h or near hq, that the exact
 *     segment meets between 1e-12 and 1 - 1e-12 of the way: occluded by B,
 *     else a lost shadow hit.  Without B: P found where the exact segment
 *     misses it, or Q found by the segment between two hits, is a false
 *     shadow.
 * Every hit durer reports that the oracle also finds (primary, far side,
 * blocker, target) is checked: the exact point within dot(|n|, point_error)
 * of point along the normal (asserted: what an offset must clear).  Whether
 * it is also inside the box point +- point_error is measured, not asserted:
 * point_error bounds the distance to a point exactly on the surface (pbrt's
 * pError), not to the exact ray's hit, which a grazing ray's t error moves
 * along the surface (docs/accuracy.md). */
#include "lab.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Spawned rays per shape: uniform directions, toward points, shadow pairs. */
typedef struct spawn_sizes {
    size_t dirs, points, shadows;
} spawn_sizes;

typedef struct spawn_tally {
    long shapes, refused, primary_misses;  /* shapes; the library refused the scene; no primary hit */
    long unresolved;                        /* boxes and spheres thinner than 2 spacings of doubles where they are: not judged */
    long spawned, ambiguous, errors;        /* judged rays; durer's and the exact normal disagree on the side; statuses < 0 */
    long thin;                              /* spawned into a solid thinner than the offset: not judged */
    long wrong_side;                        /* spawned origin not exactly on the side its direction leaves to */
    long rehits, leaks, false_misses;       /* own primitive at the spawn point; escaped a solid; other misses */
    long shadow_tests, lost_shadows;        /* blocker exactly on the segment: must be occluded */
    long clear_tests, false_shadows;        /* nothing exactly on the segment: must be clear */
    long short_segments;                    /* shadow segments too short for their coordinates: not judged */
    long hits_checked, normal_violations, exact_points; /* exact hit point within dot(|n|, point_error) along n */
    long outside_box;                       /* measured: the exact hit outside point +- point_error (tangentially) */
    lab_stat ratio;                         /* |point_error| / |real error| (max norms), per hit inside the box */
    lab_stat excess;                        /* per hit outside: its tangential distance, in ulps of the point */
} spawn_tally;

enum { SPAWN_CAST, SPAWN_OCCLUDED, SPAWN_QUERIES };
#define SPAWN_STRUCTURES (DURER_ACCEL_COUNT - 1) /* none, bvh, grid: every value but auto */

static const durer_vec3 origin0 = {0, 0, 0};

static int sign_of(double x) { return (x > 0) - (x < 0); }

/* ----------------------------------------------------------------- scene */

/* Add the shape to the scene; its object id (what a hit on it reports) in *id. */
static durer_status add_shape(durer_scene *s, const spawn_shape *sh, uint32_t *id)
{
    const or_shape *g = &sh->g;
    uint32_t group = DURER_ROOT_GROUP, children;
    durer_status st = DURER_OK;
    if (g->placed && (st = durer_scene_add_group(s, &group)) != DURER_OK) return st;
    switch (g->kind) {
    case OR_SPHERE: st = durer_scene_add_sphere(s, group, g->v[0], g->r, DURER_DEFAULT_MATERIAL, id); break;
    case OR_TRIANGLE:
        if (sh->mesh) {
            static const uint32_t one[3] = {0, 1, 2};
            st = durer_scene_add_mesh(s, group, g->v, 3, one, 1, DURER_DEFAULT_MATERIAL, id);
        } else st = durer_scene_add_triangle(s, group, g->v[0], g->v[1], g->v[2], DURER_DEFAULT_MATERIAL, id);
        break;
    case OR_BOX: st = durer_scene_add_box(s, group, g->v[0], g->v[1], DURER_DEFAULT_MATERIAL, id); break;
    case OR_PLANE: st = durer_scene_add_plane(s, group, g->v[0], g->r, DURER_DEFAULT_MATERIAL, id); break;
    case OR_POLYGON: st = durer_scene_add_polygon(s, group, g->v, g->n, DURER_DEFAULT_MATERIAL, id); break;
    case OR_CSG_BOXES:
        if ((st = durer_scene_add_group(s, &children)) != DURER_OK ||
            (st = durer_scene_add_box(s, children, g->v[0], g->v[1], DURER_DEFAULT_MATERIAL, NULL)) != DURER_OK ||
            (st = durer_scene_add_box(s, children, g->v[2], g->v[3], DURER_DEFAULT_MATERIAL, NULL)) != DURER_OK)
            return st;
        st = durer_scene_add_csg(s, group, (durer_csg_op)g->op, children, id);
        break;
    }
    if (st == DURER_OK && g->placed) st = durer_scene_add_instance(s, DURER_ROOT_GROUP, group, g->m, NULL);
    return st;
}

/* The shape, and the triangles extra[0..n-1] (ids in ids[1..n]), in structure
 * accel; NULL if the library refuses (a map it finds singular, say). */
static durer_scene *shape_scene(const spawn_shape *sh, int accel, const or_shape *extra, int n, uint32_t ids[3])
{
    durer_scene *s = lab_scene(NULL);
    int k;
    lab_must(s, durer_scene_set_option(s, DURER_OPTION_ACCEL, accel), "set accel");
    if (add_shape(s, sh, &ids[0]) != DURER_OK) {
        durer_scene_free(s);
        return NULL;
    }
    for (k = 0; k < n; k++)
        if (durer_scene_add_triangle(s, DURER_ROOT_GROUP, extra[k].v[0], extra[k].v[1], extra[k].v[2],
                                     DURER_DEFAULT_MATERIAL, &ids[k + 1]) != DURER_OK) {
            durer_scene_free(s);
            return NULL;
        }
    if (durer_scene_commit(s) != DURER_OK) {
        durer_scene_free(s);
        return NULL;
    }
    return s;
}

/* ------------------------------------------------------------- judging */

/* Up to this many examples of each kind of failure are printed in hex. */
#define SHOWN 3
static long shown_wrong_side, shown_rehit, shown_leak, shown_lost, shown_false, shown_bound;

/* The shape in hex, for a reproducer. */
static const char *shape_text(const spawn_shape *sh)
{
    static char buf[1400];
    const or_shape *g = &sh->g;
    size_t k, used;
    used = (size_t)snprintf(buf, sizeof buf, "shape %d%s r %a op %d v", (int)g->kind, sh->mesh ? " (mesh)" : "",
                            g->r, g->op);
    for (k = 0; k < (g->kind == OR_POLYGON ? g->n : 4) && used < sizeof buf; k++)
        used += (size_t)snprintf(buf + used, sizeof buf - used, " %s", lab_hex(g->v[k]));
    if (g->placed)
        for (k = 0; k < 12 && used < sizeof buf; k++)
            used += (size_t)snprintf(buf + used, sizeof buf - used, "%s%a", k ? " " : " m ", g->m[k]);
    return buf;
}

static void show(lab *L, long *count, const char *what, const spawn_shape *sh, const durer_hit *h,
                 const durer_ray *r, const char *extra)
{
    char text[1024];
    if ((*count)++ >= SHOWN) return;
    snprintf(text, sizeof text, "%s: hit point %s error %s normal %s; spawned %s%s", what, lab_hex(h->point),
             lab_hex(h->point_error), lab_hex(h->normal), lab_hex_ray(r), extra ? extra : "");
    lab_note(L, "%s", text);
    lab_note(L, "  %s", shape_text(sh));
    if (L->cases) fprintf(L->cases, "spawn %s; %s\n", text, shape_text(sh));
}

/* A hit of ray on g against the exact one: along the normal (asserted), and
 * in the box point +- point_error (measured: how often, and by how much). */
static void check_bound(lab *L, spawn_tally *t, const spawn_shape *sh, const or_shape *g, const durer_ray *ray,
                        const durer_hit *h)
{
    durer_vec3 delta, real, e = h->point_error, n = h->normal;
    double bound, err;
    if (!or_shape_point_error(ray, g, h->point, &delta)) return;
    real = dr_v3(fabs(delta.x), fabs(delta.y), fabs(delta.z));
    t->hits_checked++;
    /* What a spawn's offset dot(|n|, e) must clear: the exact point's
     * distance from the point along the normal (to rounding, in double). */
    if (!(fabs(dr_dot(n, delta)) <= fabs(n.x) * e.x + fabs(n.y) * e.y + fabs(n.z) * e.z)) {
        char extra[160];
        t->normal_violations++;
        snprintf(extra, sizeof extra, "; exact point off by %s", lab_hex(real));
        show(L, &shown_bound, "exact point beyond point_error along the normal", sh, h, ray, extra);
    }
    if (real.x > e.x || real.y > e.y || real.z > e.z) {
        t->outside_box++;
        /* how far along the surface: delta without its normal part, in
         * units of the spacing of doubles at the point (a box face's bound
         * is 0 along the face, so a ratio to the bound says nothing) */
        lab_stat_add(&t->excess, dr_length(dr_sub(delta, dr_scale(n, dr_dot(delta, n)))) /
                                     (0x1p-52 * fmax(dr_max_abs3(h->point), 0x1p-1022)));
        return;
    }
    bound = dr_max_abs3(h->point_error);
    err = dr_max_abs3(real);
    if (err > 0) lab_stat_add(&t->ratio, bound / err);
    else t->exact_points++;
}

/* The oracle's view of a spawned ray, kept for the next structure: every
 * structure gives the same primary hit, hence the same spawned rays. */
typedef struct judged {
    durer_ray ray;
    or_answer want;
    int origin_side;
} judged;

/* Whether the solid is too thin along r to judge an inward spawn: the far
 * side (from an origin inside), or the whole span the ray crosses first
 * (from one outside), lies within 4 times the offset of the origin.  The
 * origin may then have no room inside (a solid smaller than the spacing of
 * doubles around it has no double point inside), or the far side lies
 * within the error bound that the kernels refuse.  want: r's exact answer. */
static int too_thin(const spawn_shape *sh, const durer_hit *h, const durer_ray *r, const or_answer *want,
                    int origin_side)
{
    double reach = 4 * dr_max_abs3(dr_sub(r->origin, h->point)), speed = dr_max_abs3(r->direction);
    durer_ray beyond = *r;
    or_answer out;
    if (want->hit != 1) return 0;
    if (origin_side < 0) return want->t * speed <= reach;
    beyond.tmin = nextafter(want->t, INFINITY); /* past the entry, which want->t may round below */
    out = or_shape_cast(&beyond, &sh->g);
    return out.hit == 1 && out.t * speed <= reach;
}

/* The same along the offset itself (from r's origin back through h's
 * point): an origin put outside a solid thinner than its offset. */
static int too_thin_along_normal(const spawn_shape *sh, const durer_hit *h, const durer_ray *r)
{
    durer_ray back = lab_ray(r->origin, dr_sub(h->point, r->origin));
    or_answer want;
    if (dr_max_abs3(back.direction) == 0) return 0; /* not offset at all */
    want = or_shape_cast(&back, &sh->g);
    return too_thin(sh, h, &back, &want, 1);
}

/* A ray spawned from h to the side `side` (+1 the normal's, -1 the other),
 * which the exact normal at the exact point gives as exact_side. */
static void judge(lab *L, spawn_tally t[SPAWN_QUERIES], const spawn_shape *sh, const durer_scene *s, uint32_t id,
                  const durer_hit *h, const durer_ray *r, int side, int exact_side, judged *cache)
{
    or_answer want;
    durer_hit got_hit;
    int got, occ, q, inward_solid = sh->solid && side < 0;
    if (side == 0 || side != exact_side) {
        for (q = 0; q < SPAWN_QUERIES; q++) t[q].ambiguous++;
        return;
    }
    if (memcmp(&cache->ray, r, sizeof *r)) {
        cache->ray = *r;
        cache->want = or_shape_cast(r, &sh->g);
        cache->origin_side = or_shape_side(&sh->g, r->origin);
    }
    want = cache->want;
    if (inward_solid && (too_thin(sh, h, r, &want, cache->origin_side) ||
                         (cache->origin_side != side && too_thin_along_normal(sh, h, r)))) {
        for (q = 0; q < SPAWN_QUERIES; q++) t[q].thin++;
        return;
    }
    if (cache->origin_side != side) {
        for (q = 0; q < SPAWN_QUERIES; q++) t[q].wrong_side++;
        show(L, &shown_wrong_side, "spawned origin on the wrong side", sh, h, r, NULL);
    }
    got = durer_cast(s, r, &got_hit);
    occ = durer_occluded(s, r);
    t[SPAWN_CAST].spawned++;
    t[SPAWN_OCCLUDED].spawned++;
    if (got < 0) t[SPAWN_CAST].errors++;
    else if (got == DURER_HIT && got_hit.object_id == id && (want.hit != 1 || got_hit.t < 0.5 * want.t)) {
        char extra[96];
        t[SPAWN_CAST].rehits++;
        snprintf(extra, sizeof extra, "; durer t %a, exact %s %a", got_hit.t, want.hit == 1 ? "t" : "miss", want.t);
        show(L, &shown_rehit, "re-hit (cast)", sh, h, r, extra);
    } else if (got == DURER_HIT) check_bound(L, &t[SPAWN_CAST], sh, &sh->g, r, &got_hit);
    else if (want.hit == 1 && !want.boundary) {
        if (inward_solid) {
            char extra[96];
            t[SPAWN_CAST].leaks++;
            snprintf(extra, sizeof extra, "; far side at exact t %a", want.t);
            show(L, &shown_leak, "leak (cast)", sh, h, r, extra);
        } else t[SPAWN_CAST].false_misses++;
    }
    if (occ < 0) t[SPAWN_OCCLUDED].errors++;
    else if (occ == DURER_HIT && want.hit != 1) {
        t[SPAWN_OCCLUDED].rehits++;
        show(L, &shown_rehit, "re-hit (occluded)", sh, h, r, NULL);
    } else if (occ != DURER_HIT && want.hit == 1 && !want.boundary) {
        if (inward_solid) {
            t[SPAWN_OCCLUDED].leaks++;
            show(L, &shown_leak, "leak (occluded)", sh, h, r, NULL);
        } else t[SPAWN_OCCLUDED].false_misses++;
    }
}

/* ------------------------------------------------------------- shadows */

/* A big triangle across the line at p, perpendicular to unit w. */
static or_shape across(durer_vec3 p, durer_vec3 w, double size)
{
    or_shape g;
    durer_vec3 u, v;
    memset(&g, 0, sizeof g);
    g.kind = OR_TRIANGLE;
    lab_frame(w, &u, &v);
    g.v[0] = dr_add(p, dr_scale(u, 10 * size));
    g.v[1] = dr_add(p, dr_add(dr_scale(u, -5 * size), dr_scale(v, 9 * size)));
    g.v[2] = dr_add(p, dr_add(dr_scale(u, -5 * size), dr_scale(v, -9 * size)));
    return g;
}

typedef struct shadow_draw {
    durer_vec3 w;     /* direction from the hit toward Q */
    double length;    /* |Q - hit| over the primary ray's length */
    double gap;       /* the blocker's distance from an end, over |Q - hit| */
    int near_target;  /* the blocker near Q, else near the hit */
} shadow_draw;

/* Where a shadow segment must find a blocker: from 1e-12 to 1 - 1e-12 of
 * the way to its target, whatever tmax the spawn chose (so that a tmax cut
 * short is seen).  Blockers closer to an end are within the kernels'
 * rounding of t, which is relative to coordinates up to 10 lengths away. */
#define SEGMENT_START 1e-12
#define SEGMENT_END (1 - 1e-12)
/* ... and at least this many spacings of doubles (at the segment's origin)
 * from either end.  Far from the world origin a segment drawn from the
 * primary ray's length can span only a few spacings (the full F15's planes
 * and polygons at 1e18..1e23: 1.3 to 2.9): its hit, blocker and target are
 * then within rounding of each other, which of B and Q comes first is below
 * the kernels' t error (relative to the coordinates), and the spawn between
 * two offset points may have no direction left.  Such a segment is counted
 * (short_segments), not judged. */
#define SEGMENT_SPACINGS 64

/* One segment r from h toward hq: occluded by B in scene `full` (ids: P, B,
 * Q) when the exact segment meets B before SEGMENT_END; clear in scene
 * `clear` when the exact segment (r's own tmax) does not meet P.  For a
 * segment between two hits (`between`) `clear` holds P and Q (ids: P, Q),
 * and Q found is wrong whatever the exact answer: neither surface may be
 * found again.  A segment to hq's point (taken as exact, on Q within its
 * error) may find Q, so its `clear` holds P alone. */
static void judge_segment(lab *L, spawn_tally t[SPAWN_QUERIES], const spawn_shape *sh, const durer_hit *h,
                          const durer_ray *r, int between, const or_shape *b, const or_shape *q,
                          const durer_scene *full, const uint32_t full_ids[3], const durer_scene *clear,
                          const uint32_t clear_ids[3])
{
    durer_ray whole = *r;
    or_answer want_b, want_p;
    durer_hit got_hit;
    int got, occ, k;
    double margin = SEGMENT_SPACINGS * 0x1p-52 * dr_max_abs3(r->origin) / dr_length(r->direction);
    if (!(margin < 0.5)) {
        for (k = 0; k < SPAWN_QUERIES; k++) t[k].short_segments++;
        return;
    }
    want_p = or_shape_cast(r, &sh->g);
    whole.tmin = fmax(SEGMENT_START, margin);
    whole.tmax = fmin(SEGMENT_END, 1 - margin);
    want_b = or_shape_cast(&whole, b);
    if (want_b.hit == 1 && !want_b.boundary) {
        for (k = 0; k < SPAWN_QUERIES; k++) t[k].shadow_tests++;
        got = durer_cast(full, r, &got_hit);
        occ = durer_occluded(full, r);
        if (got < 0) t[SPAWN_CAST].errors++;
        else if (got != DURER_HIT || got_hit.object_id != full_ids[1]) {
            if (got == DURER_HIT && got_hit.object_id == full_ids[0] && want_p.hit != 1) {
                t[SPAWN_CAST].rehits++;
                show(L, &shown_rehit, "re-hit (shadow segment, cast)", sh, h, r, NULL);
            } else if (want_p.hit != 1 || !(want_p.t < want_b.t)) {
                char extra[96];
                t[SPAWN_CAST].lost_shadows++;
                snprintf(extra, sizeof extra, "; blocker at exact t %a, durer %s", want_b.t,
                         got == DURER_HIT ? "hit something else" : "missed");
                show(L, &shown_lost, "lost shadow hit (cast)", sh, h, r, extra);
            }
        } else check_bound(L, &t[SPAWN_CAST], sh, b, r, &got_hit);
        if (occ < 0) t[SPAWN_OCCLUDED].errors++;
        else if (occ != DURER_HIT) {
            t[SPAWN_OCCLUDED].lost_shadows++;
            show(L, &shown_lost, "lost shadow hit (occluded)", sh, h, r, NULL);
        }
    }
    if (want_p.hit != 1 && !want_p.boundary) {
        for (k = 0; k < SPAWN_QUERIES; k++) t[k].clear_tests++;
        got = durer_cast(clear, r, &got_hit);
        occ = durer_occluded(clear, r);
        if (got < 0) t[SPAWN_CAST].errors++;
        else if (got == DURER_HIT) {
            char extra[320];
            t[SPAWN_CAST].false_shadows++;
            snprintf(extra, sizeof extra, "; found %s at t %a (%s); Q %s %s %s",
                     got_hit.object_id == clear_ids[0] ? "P" : "Q", got_hit.t, between ? "between" : "to",
                     lab_hex(q->v[0]), lab_hex(q->v[1]), lab_hex(q->v[2]));
            show(L, &shown_false, "false shadow (cast)", sh, h, r, extra);
        }
        if (occ < 0) t[SPAWN_OCCLUDED].errors++;
        else if (occ == DURER_HIT) {
            t[SPAWN_OCCLUDED].false_shadows++;
            show(L, &shown_false, "false shadow (occluded)", sh, h, r, NULL);
        }
    }
}

static void shadow_pair(lab *L, spawn_tally t[SPAWN_QUERIES], const spawn_shape *sh, int accel, const durer_hit *h,
                        double scale, const shadow_draw *d, const durer_scene *alone, const uint32_t alone_ids[3])
{
    durer_vec3 w = dr_dot(d->w, h->normal) < 0 ? dr_neg(d->w) : d->w;
    double len = d->length * scale, at = d->near_target ? len * (1 - d->gap) : len * d->gap, width;
    or_shape shapes[2];
    durer_scene *full, *clear;
    uint32_t full_ids[3], clear_ids[3];
    durer_ray to_q, rays[2];
    durer_hit hq;
    int k;
    /* B and Q span many ulps of their coordinates, or they would collapse */
    width = fmax(len, 0x1p-40 * dr_max_abs3(h->point));
    shapes[0] = across(dr_add(h->point, dr_scale(w, at)), w, width);  /* B */
    shapes[1] = across(dr_add(h->point, dr_scale(w, len)), w, width); /* Q */
    full = shape_scene(sh, accel, shapes, 2, full_ids);
    clear = shape_scene(sh, accel, &shapes[1], 1, clear_ids);
    if (!full || !clear) { /* B or Q degenerate after all: no pair to judge */
        durer_scene_free(full);
        durer_scene_free(clear);
        return;
    }
    /* The target: Q's hit from beyond it, looking back at the hit. */
    to_q = lab_ray(dr_add(h->point, dr_scale(w, 2 * len)), dr_neg(w));
    if (durer_cast(clear, &to_q, &hq) == DURER_HIT && hq.object_id == clear_ids[1]) {
        check_bound(L, &t[SPAWN_CAST], sh, &shapes[1], &to_q, &hq);
        double spacing = 0x1p-52 * dr_max_abs3(h->point);
        if (dr_max_abs3(dr_sub(hq.point, h->point)) < 2 * SEGMENT_SPACINGS * spacing) {
            for (k = 0; k < SPAWN_QUERIES; k++) t[k].short_segments += 2; /* both segments */
        } else if (durer_spawn_ray_to(h, hq.point, &rays[0]) != DURER_OK ||
                   durer_spawn_ray_between(h, &hq, &rays[1]) != DURER_OK)
            t[SPAWN_CAST].errors++;
        else
            for (k = 0; k < 2; k++)
                judge_segment(L, t, sh, h, &rays[k], k, &shapes[0], &shapes[1], full, full_ids, k ? clear : alone,
                              k ? clear_ids : alone_ids);
    }
    durer_scene_free(full);
    durer_scene_free(clear);
}

/* ---------------------------------------------------------------- shape */

/* The primary ray: from an eye 4 sizes out in object space toward a point of
 * the aim box, both mapped exactly (the direction rounded once). */
static durer_ray primary_ray(lab_rng *rng, const spawn_shape *sh)
{
    static const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    const double *m = sh->g.placed ? sh->g.m : identity;
    durer_vec3 target = lab_box_point(rng, sh->aim_lo, sh->aim_hi);
    durer_vec3 eye = dr_add(target, dr_scale(lab_unit_vector(rng), 4 * sh->size));
    durer_vec3 o = or_affine_point(m, eye, origin0);
    durer_ray r = lab_ray(o, or_affine_point(m, target, o));
    return r;
}

static void spawn_tallies_init(spawn_tally t[SPAWN_STRUCTURES][SPAWN_QUERIES])
{
    memset(t, 0, sizeof(spawn_tally) * SPAWN_STRUCTURES * SPAWN_QUERIES);
}

static void spawn_tallies_free(spawn_tally t[SPAWN_STRUCTURES][SPAWN_QUERIES])
{
    int a, q;
    for (a = 0; a < SPAWN_STRUCTURES; a++)
        for (q = 0; q < SPAWN_QUERIES; q++) {
            lab_stat_free(&t[a][q].ratio);
            lab_stat_free(&t[a][q].excess);
        }
}

/* Whether a placed box (or either box of a CSG, or a sphere: an ellipsoid
 * whose axes are its diameter times the map's scales) is thinner, along one
 * of its edges or axes, than UNRESOLVED_SPACINGS spacings of doubles at its
 * translation (the full F14's only wrong-side origins were on a sphere
 * 6e-10 thick at 1e17, where doubles are 16 apart).  Below one spacing no double point may lie inside it and no
 * ray of doubles resolves its faces (the full F15 found its re-hits, leaks,
 * wrong sides and bounds beyond the normal on such boxes, 3e-19 to 0.5 of
 * an ulp thick).  Below two, an inward spawn has nowhere to start: the hit
 * point is rounded by up to half a spacing on each axis, the offset clears
 * at least that along the normal, and the nudge adds a spacing, so the
 * origin lands a spacing or more past a face that is less than two from
 * the other (the full F15's last wrong sides were on a box 1.38 spacings
 * thick at 6e20; its re-hits and leaks went with o''s refinement, cast.c).
 * The maps are a rotation times a scale (spawn_transform): a column's
 * length is the scale of its edge. */
#define UNRESOLVED_SPACINGS 2
static int unresolved(const spawn_shape *sh)
{
    const or_shape *g = &sh->g;
    double spacing, thinnest = INFINITY;
    int sphere = g->kind == OR_SPHERE, boxes = g->kind == OR_BOX ? 1 : g->kind == OR_CSG_BOXES ? 2 : sphere, b, j;
    if (!g->placed || !boxes) return 0;
    spacing = 0x1p-52 * fmax(fabs(g->m[3]), fmax(fabs(g->m[7]), fabs(g->m[11])));
    for (b = 0; b < boxes; b++)
        for (j = 0; j < 3; j++) {
            double edge = sphere ? 2 * g->r : fabs(dr_axis(g->v[2 * b + 1], j) - dr_axis(g->v[2 * b], j));
            double scale = sqrt(g->m[j] * g->m[j] + g->m[4 + j] * g->m[4 + j] + g->m[8 + j] * g->m[8 + j]);
            thinnest = fmin(thinnest, edge * scale);
        }
    return thinnest < UNRESOLVED_SPACINGS * spacing;
}

/* Whether a target `away` from h's point lies where the spawned origin
 * does: within the offset dot(|n|, point_error) along the normal and the
 * one-ulp nudge on each axis (spawn.c).  The full F15's planes and polygons
 * drew 3 such targets each, at 1e13..1e18 from the world origin. */
static int at_origin(const durer_hit *h, durer_vec3 away)
{
    durer_vec3 n = h->normal, e = h->point_error;
    double offset = fabs(n.x) * e.x + fabs(n.y) * e.y + fabs(n.z) * e.z;
    return fabs(away.x) <= offset * fabs(n.x) + 0x1p-51 * fabs(h->point.x) &&
           fabs(away.y) <= offset * fabs(n.y) + 0x1p-51 * fabs(h->point.y) &&
           fabs(away.z) <= offset * fabs(n.z) + 0x1p-51 * fabs(h->point.z);
}

/* Every structure and query for one shape: t[structure][query]. */
static void spawn_shape_run(lab *L, const spawn_shape *sh, lab_rng *rng, const spawn_sizes *n,
                            spawn_tally t[SPAWN_STRUCTURES][SPAWN_QUERIES], int counted)
{
    durer_vec3 *dirs = (durer_vec3 *)malloc((n->dirs + n->points + 1) * sizeof *dirs);
    double *dist = (double *)malloc((n->points + 1) * sizeof *dist);
    shadow_draw *shadows = (shadow_draw *)malloc((n->shadows + 1) * sizeof *shadows);
    judged *cache = (judged *)calloc(n->dirs + n->points + 1, sizeof *cache);
    durer_ray primary;
    or_answer want;
    size_t k;
    int a, q, tries;
    if (!dirs || !dist || !shadows || !cache) lab_fatal("out of memory");
    for (a = 0; a < SPAWN_STRUCTURES; a++)
        for (q = 0; q < SPAWN_QUERIES; q++) t[a][q].shapes++;
    /* A primary ray the oracle says hits, not on an edge or silhouette. */
    for (tries = 0; tries < 8; tries++) {
        primary = primary_ray(rng, sh);
        want = or_shape_cast(&primary, &sh->g);
        if (want.hit == 1 && !want.boundary) break;
    }
    /* The draws, the same for every structure. */
    for (k = 0; k < n->dirs + n->points; k++) dirs[k] = lab_unit_vector(rng);
    for (k = 0; k < n->points; k++) dist[k] = lab_log_uniform(rng, -4, 0);
    for (k = 0; k < n->shadows; k++) {
        shadows[k].w = lab_unit_vector(rng);
        shadows[k].length = lab_log_uniform(rng, -2, 0);
        shadows[k].gap = lab_log_uniform(rng, -15, -1);
        shadows[k].near_target = (int)(k & 1);
    }
    if (!counted) {
        /* drawn as in a whole run, not judged (--variants) */
    } else if (unresolved(sh))
        for (a = 0; a < SPAWN_STRUCTURES; a++)
            for (q = 0; q < SPAWN_QUERIES; q++) t[a][q].unresolved++;
    else if (want.hit == 1 && !want.boundary)
        for (a = 0; a < SPAWN_STRUCTURES; a++) {
            uint32_t ids[3];
            durer_scene *s = shape_scene(sh, a + 1, NULL, 0, ids);
            spawn_tally *ta = t[a];
            durer_hit h;
            double scale;
            if (!s) {
                for (q = 0; q < SPAWN_QUERIES; q++) ta[q].refused++;
                continue;
            }
            if (durer_cast(s, &primary, &h) != DURER_HIT || h.object_id != ids[0]) {
                for (q = 0; q < SPAWN_QUERIES; q++) ta[q].primary_misses++;
                durer_scene_free(s);
                continue;
            }
            check_bound(L, &ta[SPAWN_CAST], sh, &sh->g, &primary, &h);
            scale = dr_length(dr_sub(h.point, primary.origin));
            for (k = 0; k < n->dirs + n->points; k++) {
                /* the side: of the direction, or of the (rounded) target seen from the hit */
                durer_vec3 target = dr_add(h.point, dr_scale(dirs[k], scale * (k < n->dirs ? 1 : dist[k - n->dirs])));
                durer_vec3 away = k < n->dirs ? dirs[k] : dr_sub(target, h.point);
                durer_ray r;
                durer_status st;
                if (k < n->dirs) st = durer_spawn_ray(&h, away, &r);
                else st = durer_spawn_ray_to(&h, target, &r);
                if (st != DURER_OK && k >= n->dirs && at_origin(&h, away)) {
                    /* the drawn target is where the spawned origin lands:
                     * no segment, refused as durer.h says; its side is
                     * within the hit's error, so it is not judged */
                    for (q = 0; q < SPAWN_QUERIES; q++) ta[q].ambiguous++;
                    continue;
                }
                if (st != DURER_OK) {
                    ta[SPAWN_CAST].errors++;
                    continue;
                }
                judge(L, ta, sh, s, ids[0], &h, &r, sign_of(dr_dot(away, h.normal)),
                      sign_of(dr_dot(away, want.normal)), &cache[k]);
            }
            for (k = 0; k < n->shadows; k++) shadow_pair(L, ta, sh, a + 1, &h, scale, &shadows[k], s, ids);
            durer_scene_free(s);
        }
    else
        for (a = 0; a < SPAWN_STRUCTURES; a++)
            for (q = 0; q < SPAWN_QUERIES; q++) t[a][q].primary_misses++;
    free(dirs);
    free(dist);
    free(shadows);
    free(cache);
}

/* -------------------------------------------------------------- reports */

static const char spawn_header[] =
    "family,variant,structure,query,shapes,refused,primary_misses,unresolved,spawned,ambiguous,thin,errors,wrong_side,rehits,leaks,"
    "false_misses,shadow_tests,lost_shadows,clear_tests,false_shadows,hits_checked,normal_violations,"
    "exact_points,ratio_p50,ratio_max,outside_box,outside_ulps_p50,outside_ulps_max,short_segments\n";

static void add_tally(spawn_tally *to, spawn_tally *from)
{
    size_t k;
    to->shapes += from->shapes, to->refused += from->refused, to->primary_misses += from->primary_misses;
    to->unresolved += from->unresolved;
    to->spawned += from->spawned, to->ambiguous += from->ambiguous, to->errors += from->errors;
    to->thin += from->thin;
    to->wrong_side += from->wrong_side, to->rehits += from->rehits, to->leaks += from->leaks;
    to->false_misses += from->false_misses, to->shadow_tests += from->shadow_tests;
    to->lost_shadows += from->lost_shadows, to->clear_tests += from->clear_tests;
    to->false_shadows += from->false_shadows, to->hits_checked += from->hits_checked;
    to->short_segments += from->short_segments;
    to->outside_box += from->outside_box, to->exact_points += from->exact_points;
    to->normal_violations += from->normal_violations;
    for (k = 0; k < from->ratio.n; k++) lab_stat_add(&to->ratio, from->ratio.v[k]);
    for (k = 0; k < from->excess.n; k++) lab_stat_add(&to->excess, from->excess.v[k]);
}

/* CSV rows (spawn.csv) and a note per variant; adds to total. */
static void spawn_report(lab *L, const char *family, const char *variant,
                         spawn_tally t[SPAWN_STRUCTURES][SPAWN_QUERIES], spawn_tally *total)
{
    static const char *const queries[SPAWN_QUERIES] = {"cast", "occluded"};
    spawn_tally variant_total;
    int a, q;
    memset(&variant_total, 0, sizeof variant_total);
    for (a = 0; a < SPAWN_STRUCTURES; a++)
        for (q = 0; q < SPAWN_QUERIES; q++) {
            spawn_tally *x = &t[a][q];
            const char *structure = durer_accel_name((durer_accel)(a + 1));
            char row[1024], key[160];
            snprintf(row, sizeof row,
                     "%s,%s,%s,%s,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%.6g,%.6g,%ld,%.6g,%.6g,%ld\n",
                     family, variant, structure, queries[q], x->shapes, x->refused, x->primary_misses, x->unresolved, x->spawned,
                     x->ambiguous, x->thin, x->errors, x->wrong_side, x->rehits, x->leaks, x->false_misses, x->shadow_tests,
                     x->lost_shadows, x->clear_tests, x->false_shadows, x->hits_checked, x->normal_violations,
                     x->exact_points, lab_stat_pct(&x->ratio, 50), lab_stat_max(&x->ratio), x->outside_box,
                     lab_stat_pct(&x->excess, 50), lab_stat_max(&x->excess), x->short_segments);
            snprintf(key, sizeof key, "%s|%s|%s|%s", family, variant, structure, queries[q]);
            lab_csv_row(L, "spawn", spawn_header, key, row);
            add_tally(&variant_total, x);
        }
    /* shapes, refusals and primary misses once (the first structure's), the rest summed */
    lab_note(L,
             "%s %s (all structures, cast and occluded): %ld spawned, %ld ambiguous, %ld too thin, %ld wrong side, %ld re-hits, "
             "%ld leaks, %ld/%ld lost shadow hits, %ld/%ld false shadows, %ld errors; point_error: %ld hits, %ld "
             "beyond it along the normal, bound/real error p50 %.3g max %.3g (%ld exact points); measured: %ld "
             "outside the box, tangentially by p50 %.3g max %.3g ulps of the point; %ld of %ld shapes without a primary hit, %ld refused, %ld thinner than 2 ulps; %ld shadow segments too short to judge",
             family, variant, variant_total.spawned, variant_total.ambiguous, variant_total.thin, variant_total.wrong_side,
             variant_total.rehits, variant_total.leaks, variant_total.lost_shadows, variant_total.shadow_tests,
             variant_total.false_shadows, variant_total.clear_tests, variant_total.errors, variant_total.hits_checked,
             variant_total.normal_violations, lab_stat_pct(&variant_total.ratio, 50), lab_stat_max(&variant_total.ratio),
             variant_total.exact_points, variant_total.outside_box, lab_stat_pct(&variant_total.excess, 50),
             lab_stat_max(&variant_total.excess), t[0][0].primary_misses, t[0][0].shapes, t[0][0].refused,
             t[0][0].unresolved, variant_total.short_segments);
    add_tally(total, &variant_total);
    lab_stat_free(&variant_total.ratio);
    lab_stat_free(&variant_total.excess);
    shown_wrong_side = shown_rehit = shown_leak = shown_lost = shown_false = shown_bound = 0; /* again per variant */
}

/* The family's assertions on its total (the guarantee of issue 14). */
static void spawn_check(lab *L, const char *family, const spawn_tally *x)
{
    lab_check(L, x->spawned > 0 && x->hits_checked > 0 && x->shadow_tests > 0 && x->clear_tests > 0,
              "%s ran: %ld spawned rays, %ld checked hits, %ld shadow and %ld clear segments", family, x->spawned,
              x->hits_checked, x->shadow_tests, x->clear_tests);
    lab_check(L, x->errors == 0, "%s: every spawn and query answered (%ld errors)", family, x->errors);
    lab_check(L, x->wrong_side == 0, "%s: every spawned origin exactly on the side its ray leaves to (%ld not)",
              family, x->wrong_side);
    lab_check(L, x->rehits == 0, "%s: 0 re-hits of the spawning primitive (%ld)", family, x->rehits);
    lab_check(L, x->leaks == 0, "%s: 0 leaks out of closed solids (%ld)", family, x->leaks);
    lab_check(L, x->lost_shadows == 0, "%s: 0 lost shadow hits (%ld of %ld)", family, x->lost_shadows,
              x->shadow_tests);
    lab_check(L, x->false_shadows == 0, "%s: 0 false shadows at a segment's ends (%ld of %ld)", family,
              x->false_shadows, x->clear_tests);
    lab_check(L, x->normal_violations == 0,
              "%s: every exact hit point within dot(|normal|, point_error) of the point along the normal (%ld of "
              "%ld not)",
              family, x->normal_violations, x->hits_checked);
}

void spawn_family(lab *L, const char *family, const char *const *variants, int nvariants, size_t quick_shapes,
                  size_t full_shapes, uint64_t seed, spawn_make_fn make)
{
    const size_t shapes = LAB_RAYS(L, quick_shapes, full_shapes);
    spawn_sizes n;
    spawn_tally t[SPAWN_STRUCTURES][SPAWN_QUERIES], total;
    lab_rng rng = lab_seed(seed);
    char name[16];
    int v, any = 0;
    n.dirs = n.points = LAB_RAYS(L, 30, 1000);
    n.shadows = LAB_RAYS(L, 2, 10);
    memset(&total, 0, sizeof total);
    snprintf(name, sizeof name, "%.*s", (int)strcspn(family, " "), family);
    for (v = 0; v < nvariants; v++) {
        size_t i;
        int counted = lab_selected(L->variants, variants[v]);
        spawn_tallies_init(t);
        for (i = 0; i < shapes; i++) {
            spawn_shape sh;
            memset(&sh, 0, sizeof sh);
            make(&rng, v, i, &sh);
            spawn_shape_run(L, &sh, &rng, &n, t, counted);
        }
        if (counted) spawn_report(L, name, variants[v], t, &total);
        spawn_tallies_free(t);
        any += counted;
    }
    if (any) spawn_check(L, family, &total);
    lab_stat_free(&total.ratio);
    lab_stat_free(&total.excess);
}

/* ------------------------------------------------------------ transforms */

void spawn_transform(lab_rng *rng, double scale_exp10, double translate_exp10, double m[16])
{
    double rot[9], scale[3];
    durer_vec3 shift;
    int i, j;
    lab_rotation(rng, rot);
    do /* durer refuses a condition number above 2^40 (durer_scene_add_instance) */
        for (j = 0; j < 3; j++) scale[j] = lab_log_uniform(rng, -scale_exp10, scale_exp10);
    while (fmax(scale[0], fmax(scale[1], scale[2])) > 0x1p39 * fmin(scale[0], fmin(scale[1], scale[2])));
    shift = lab_unit_vector(rng);
    shift = dr_scale(shift, lab_log_uniform(rng, 0, translate_exp10));
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) m[4 * i + j] = rot[3 * i + j] * scale[j];
        m[4 * i + 3] = dr_axis(shift, i);
    }
    m[12] = m[13] = m[14] = 0;
    m[15] = 1;
}
