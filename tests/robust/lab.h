/* lab.h -- what the accuracy lab's families share.
 *
 * A family builds a scene per method (durer's public API only), makes rays
 * with fixed seeds, asks the oracle for the exact answer of each, casts them
 * through durer and tallies: misclassification, t error in ulps, normal
 * angle error, NaNs, ns per ray.  A tally becomes one CSV row; the
 * assertions are only what a method guarantees, plus one per family that its
 * known-bad baseline is still caught.  Failing cases print in hex floats. */
#ifndef ROBUST_LAB_H
#define ROBUST_LAB_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "durer.h"
#include "oracle.h"
#include "vec.h" /* header-only helpers on durer_vec3 */

#define LAB_PI 3.14159265358979323846

/* ------------------------------------------------------------------ run */

#define LAB_MAX_FILES 48

/* A CSV file kept in memory until the end, so that each method's rows can be
 * written together (one line per method in the charts). */
typedef struct lab_csv {
    char name[64];
    const char *header; /* NULL: the families' common header */
    char **rows, **keys; /* a row, and the variant/method it belongs to */
    size_t n, cap;
} lab_csv;

typedef struct lab {
    int quick;       /* make check: small sweeps, assertions only, no CSV */
    const char *out; /* folder for CSV (NULL: none) */
    long passed, failed;
    long nan_hits;      /* hits with a non-finite t or normal, every method */
    double time_budget; /* ns spent timing each cast_all (more for the speed chart) */
    int print_wrong;    /* misclassifications fail an assertion: print each in hex */
    FILE *cases;        /* examples of misclassified rays (cases.txt) */
    /* --variants a,b: the spawn families judge only these variants (the
     * others still make their shapes and draws, so that every shape judged
     * is the one of a whole run, and runs of different variants can go
     * side by side); NULL: all */
    const char *variants;
    lab_csv files[LAB_MAX_FILES];
    int nfiles;
} lab;

/* Rays per sweep point: quick for make check, full for make robust. */
#define LAB_RAYS(L, quick_n, full_n) ((L)->quick ? (size_t)(quick_n) : (size_t)(full_n))

/* One guaranteed assertion: prints "ok" or "FAIL" and counts it. */
void lab_check(lab *L, int ok, const char *fmt, ...);
/* A note in the log (not an assertion). */
void lab_note(lab *L, const char *fmt, ...);

/* Hex-float text of a vector or ray, for pasting into a regression test;
 * each call returns its own static buffer (up to 8 live at once). */
const char *lab_hex(durer_vec3 v);
const char *lab_hex_ray(const durer_ray *r);

/* --------------------------------------------------------------- random */

typedef struct lab_rng {
    uint64_t s;
} lab_rng;
lab_rng lab_seed(uint64_t seed);
double lab_uniform(lab_rng *g, double lo, double hi);
/* 10^uniform(lo, hi). */
double lab_log_uniform(lab_rng *g, double lo_exp10, double hi_exp10);
durer_vec3 lab_unit_vector(lab_rng *g);
/* Uniform in the box [lo, hi]. */
durer_vec3 lab_box_point(lab_rng *g, durer_vec3 lo, durer_vec3 hi);
/* A random direction times a length uniform in [lo, hi]. */
durer_vec3 lab_vector(lab_rng *g, double lo, double hi);
/* v0 + s (v1 - v0) + w (v2 - v0), s and w uniform in [lo, hi]. */
durer_vec3 lab_parallelogram(lab_rng *g, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double lo, double hi);
/* A random rotation, row-major 3x3. */
void lab_rotation(lab_rng *g, double r[9]);
durer_vec3 lab_rotate(const double r[9], durer_vec3 v);
/* out = a b, row-major 3x3. */
void lab_mul3(const double a[9], const double b[9], double out[9]);
/* The affine matrix [l shift; 0 0 0 1] (durer's row-major double[16]). */
void lab_affine(const double l[9], durer_vec3 shift, double m[16]);
durer_vec3 lab_map_point(const double m[16], durer_vec3 p);
/* Any unit vector perpendicular to unit n. */
durer_vec3 lab_perpendicular(durer_vec3 n);
/* Two more axes u, w making (u, w, n) orthonormal. */
void lab_frame(durer_vec3 n, durer_vec3 *u, durer_vec3 *w);

/* -------------------------------------------------------------- methods */

typedef enum lab_prim { LAB_SPHERE, LAB_TRIANGLE, LAB_BOX, LAB_TRANSFORM, LAB_POLYGON, LAB_PRIM_COUNT } lab_prim;

typedef struct lab_method {
    lab_prim prim;
    const char *name;      /* "stable" */
    const char *precision; /* "double" or "float" */
    int option, value;     /* the durer_option and value selecting it (option 0: none) */
    int prec;              /* durer_precision */
    int is_default;
} lab_method;

/* The methods of a primitive (each precision a method of its own). */
size_t lab_methods(lab_prim prim, const lab_method **list);
const lab_method *lab_default_method(lab_prim prim);
/* "stable/double" */
const char *lab_label(const lab_method *m);
/* A new scene with the method's options set (NULL method: defaults); the lab
 * stops if the library refuses, since nothing after could be trusted. */
durer_scene *lab_scene(const lab_method *m);
void lab_commit(durer_scene *s);
/* Stop the lab on a building error the library should not have given. */
void lab_must(durer_scene *s, durer_status st, const char *what);
/* Stop the lab: print a failure and the summary line, exit 1. */
void lab_fatal(const char *fmt, ...);
/* Whether name is an item of the comma-separated list (NULL: every name). */
int lab_selected(const char *list, const char *name);

/* One primitive to put in a scene (a lab_build_fn context). */
typedef struct lab_shape {
    durer_object_type type; /* SPHERE (v[0], r), TRIANGLE (v), BOX (v[0] min, v[1] max) */
    durer_vec3 v[3];
    double r;
} lab_shape;
void lab_build_shape(durer_scene *s, const void *shape);
/* The oracle's answer for a shape. */
or_answer lab_exact(const lab_shape *shape, const durer_ray *ray);

/* ----------------------------------------------------------------- data */

/* An array v of n elements with room for cap: at least n + 1 after this. */
void *lab_grow(void *v, size_t *cap, size_t n, size_t elem);

/* A sample of values with percentiles. */
typedef struct lab_stat {
    double *v;
    size_t n, cap;
} lab_stat;
void lab_stat_add(lab_stat *s, double x);
double lab_stat_pct(lab_stat *s, double p); /* 0 if empty; sorts */
double lab_stat_max(const lab_stat *s);
void lab_stat_free(lab_stat *s);

/* A ray and its exact answer.  want_seen is the answer for the inputs as a
 * float kernel sees them (each rounded to float), for guarantees that are
 * about that geometry (watertightness); families that do not need it leave
 * has_seen 0. */
typedef struct lab_case {
    durer_ray ray;
    or_answer want;
    or_answer want_seen;
    int has_seen;
    uint32_t want_prim; /* the hit's primitive_index must be this (DURER_INVALID_ID: any) */
} lab_case;

typedef struct lab_cases {
    lab_case *v;
    size_t n, cap;
} lab_cases;
void lab_cases_add(lab_cases *c, const durer_ray *ray, const or_answer *want);
void lab_cases_clear(lab_cases *c);
void lab_cases_append(lab_cases *to, const lab_cases *from);
void lab_cases_free(lab_cases *c);

typedef struct lab_tally {
    long rays, wrong, boundary, nan, cracks, errors;
    long false_hits, false_misses, wrong_prim; /* wrong_prim: hit, but another surface */
    lab_stat ulps, rel, angle;                 /* over rays both durer and the oracle hit */
    double ns_sum;                             /* timed rays' total ns, and their count */
    double ns_slow_sum;                        /* the same, from each timing's slowest round */
    long ns_rays;
    double worst_ulps; /* the largest t error: its ray, t and exact t */
    durer_ray worst_ray;
    double worst_t, worst_want;
} lab_tally;
/* The largest-t-error ray of a tally, in hex (for a failed bound). */
void lab_print_worst(lab *L, const char *what, const lab_tally *t);

void lab_tally_init(lab_tally *t);
void lab_tally_free(lab_tally *t);
/* Fold one cast (got = durer_cast's return) into the tally; cracks counts
 * rays that hit the (seen) geometry but got a miss. */
void lab_tally_cast(lab_tally *t, const lab_method *m, const lab_case *c, int got, const durer_hit *h);

/* Cast every case through the scene: results into got/hits (n each, may be
 * NULL), and the tally updated; in full mode also timed (ns per ray).  A few
 * misclassified rays go to cases.txt under the label `where`. */
void lab_cast_all(lab *L, const durer_scene *s, const lab_method *m, const lab_cases *cases, const char *where,
                  lab_tally *t);
/* Build a scene for m with build(scene, ctx), cast the cases, free it. */
typedef void (*lab_build_fn)(durer_scene *s, const void *ctx);
void lab_run(lab *L, const lab_method *m, lab_build_fn build, const void *ctx, const lab_cases *cases,
             const char *where, lab_tally *t);
/* Write the buffered CSV files (at the end of the run). */
void lab_close_files(lab *L);

#define LAB_MAX_METHODS 8

/* One sweep point: every method of prim over n geometries (geoms, each
 * geom_size bytes, built by build) and their cases; a CSV row per method,
 * and the tallies in out[method] for the caller's assertions (the caller
 * frees them). */
void lab_sweep_point(lab *L, lab_prim prim, lab_build_fn build, const void *geoms, size_t geom_size,
                     const lab_cases *cases, int n, const char *file, const char *variant, const char *param, double x,
                     lab_tally out[LAB_MAX_METHODS]);
void lab_tallies_free(lab_tally t[LAB_MAX_METHODS]);

/* Append a tally as a CSV row of <out>/<file>.csv (header on first use):
 * file, variant, method, precision, default, param, x, then the metrics. */
void lab_row(lab *L, const char *file, const char *variant, const lab_method *m, const char *param, double x,
             lab_tally *t);

/* The doubles between two values (0 if equal; 2^64 if either is not finite). */
double lab_ulps(double a, double b);
/* Angle in radians between two vectors (atan2 of |a x b| and a.b). */
double lab_angle(durer_vec3 a, durer_vec3 b);
/* The union of several primitives' answers: the closest hit; on the
 * union's boundary only if no hit is interior and fewer than two primitives
 * are hit (two hit primitives meet where the ray passes between them, so
 * viewed without folds the ray is inside the union). */
or_answer lab_union(const or_answer *a, size_t n);
/* Round every component to float, as a float kernel sees it. */
durer_vec3 lab_to_float(durer_vec3 v);
durer_ray lab_ray_to_float(const durer_ray *r);
durer_ray lab_ray(durer_vec3 origin, durer_vec3 direction);

/* --------------------------------------------------- spawn families */

/* F13-F15 (f_spawn.c, docs/accuracy.md): rays spawned from durer's hits by
 * durer_spawn_ray, durer_spawn_ray_to and durer_spawn_ray_between, judged
 * by the oracle, through every structure and both queries. */
typedef struct spawn_shape {
    or_shape g;         /* the geometry and its map, as the oracle reads it */
    int mesh;           /* a triangle added as a one-triangle mesh */
    int solid;          /* closed: a ray spawned inward must reach the far side */
    durer_vec3 aim_lo;  /* object-space box the primary rays aim into */
    durer_vec3 aim_hi;
    double size;        /* object-space extent: the primary eye is 4 sizes away */
} spawn_shape;


/* One shape of variant v (its index i): fills sh (zeroed before). */
typedef void (*spawn_make_fn)(lab_rng *rng, int v, size_t i, spawn_shape *sh);
/* A family: for each variant, quick_shapes (make check) or full_shapes
 * shapes from make, every structure and query; a CSV row (spawn.csv) per
 * variant, structure and query, a note per variant, and the assertions on
 * the family's total.  `family` is "F13 triangles": its first word names
 * the rows. */
void spawn_family(lab *L, const char *family, const char *const *variants, int nvariants, size_t quick_shapes,
                  size_t full_shapes, uint64_t seed, spawn_make_fn make);
/* A random affine map: rotation, scale 10^U(-s, s) per axis (drawn again
 * until cond <= 2^39: durer refuses more), translation of length 10^U(0, e). */
void spawn_transform(lab_rng *rng, double scale_exp10, double translate_exp10, double m[16]);

/* A CSV row of a file with its own header (the spawn families' columns). */
void lab_csv_row(lab *L, const char *file, const char *header, const char *key, const char *row);

/* ------------------------------------------------------------- families */

void lab_f1_shared_edge(lab *L);
void lab_f2_vertex_fans(lab *L);
void lab_f3_closed_mesh(lab *L);
void lab_f4_hard_triangles(lab *L);
void lab_f5_spheres(lab *L);
void lab_f6_self_intersection(lab *L);
void lab_f7_box_specials(lab *L);
void lab_f8_far_from_origin(lab *L);
void lab_f9_transforms(lab *L);
void lab_f10_csg(lab *L);
void lab_f11_accelerators(lab *L);
void lab_f12_polygons(lab *L);
void lab_f13_spawn_triangles(lab *L);
void lab_f14_spawn_spheres(lab *L);
void lab_f15_spawn_solids(lab *L);
void lab_f16_world_space(lab *L);
void lab_f17_filtered_leaves(lab *L);
void lab_speed_accuracy(lab *L);
/* The speed chart's workload of each primitive (in the family files):
 * one sweep point of the family, timed longer, written to speed_accuracy. */
void lab_speed_spheres(lab *L);
void lab_speed_triangles(lab *L);
void lab_speed_boxes(lab *L);
void lab_speed_transforms(lab *L);

#endif
