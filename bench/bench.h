/* bench.h -- durer-bench: durer against Embree 3 (and POV-Ray) on the same
 * meshes and the same rays, in the same run. */
#ifndef DURER_BENCH_H
#define DURER_BENCH_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "durer.h"

typedef struct bench_mesh {
    char name[96];
    durer_vec3 *v;
    size_t nv;
    uint32_t *idx; /* 3 per triangle */
    size_t nt;
    int up; /* axis that is up for the camera: 1 (y) or 2 (z) */
} bench_mesh;

typedef struct bench_rays {
    durer_ray *r;
    size_t n;
} bench_rays;

/* workloads.c */
int bench_height_field(bench_mesh *m, size_t triangles, uint64_t seed);
/* A thin bumpy tube above a large sparse ground, 386 048 triangles. */
int bench_uneven_mesh(bench_mesh *m, uint64_t seed);
int bench_load_obj(bench_mesh *m, const char *path, const char *name);
void bench_mesh_free(bench_mesh *m);
durer_box bench_mesh_bounds(const bench_mesh *m);
/* A perspective camera that frames the mesh's bounding sphere. */
durer_camera bench_camera(const bench_mesh *m);
/* res x res primary rays through pixel centres, in 8 x 8 tiles. */
int bench_coherent_rays(const bench_mesh *m, int res, bench_rays *out);
/* n rays from a sphere around the bounds toward random points inside. */
int bench_incoherent_rays(const bench_mesh *m, size_t n, uint64_t seed, bench_rays *out);
void bench_rays_free(bench_rays *r);

/* timing.c */
double bench_now(void);
/* Run fn over [0, n) in chunks on `threads` threads; returns seconds. */
typedef size_t (*bench_range_fn)(void *ctx, size_t begin, size_t end); /* returns hits */
double bench_parallel(int threads, size_t n, bench_range_fn fn, void *ctx, size_t *hits);
typedef struct bench_stat {
    double median, min, max;
} bench_stat;
bench_stat bench_stats(double *v, int n); /* sorts v */

/* durer_side.c */
typedef struct durer_side {
    durer_scene *scene;
    double build_s;
    size_t bytes; /* what commit allocated */
    /* durer_side_stream's buffers, made and touched once, kept for the next call */
    durer_ray *rays;
    durer_hit *hits;
    int *results;
    size_t cap;
} durer_side;
/* The commit builds on `threads` threads (durer_scene_set_build_threads),
 * BVHs of `quality` (DURER_OPTION_BVH_QUALITY). */
int durer_side_build(durer_side *d, const bench_mesh *m, int accel, int threads, int quality);
size_t durer_side_trace(const durer_side *d, const bench_rays *rays, size_t begin, size_t end);
/* Seconds to render the camera at res x res with a depth buffer only (d is
 * not changed; not const so that it fits beside durer_side_stream). */
double durer_side_render(durer_side *d, const durer_camera *cam, int res, int threads);
/* Seconds to make the res x res primary rays in row order and answer them
 * with one durer_cast_stream call on `threads` threads. */
double durer_side_stream(durer_side *d, const durer_camera *cam, int res, int threads);
void durer_side_free(durer_side *d);

/* A range of rays for bench_parallel: durer_cast on d's scene
 * (durer_side.c), or Embree's rtcIntersect1 on e (embree_peer.c). */
typedef struct bench_trace_job {
    const durer_side *d;
    const struct embree_peer *e;
    const bench_rays *rays;
} bench_trace_job;
size_t bench_trace_durer(void *job, size_t begin, size_t end);
size_t bench_trace_embree(void *job, size_t begin, size_t end);

/* embree_peer.c */
typedef struct embree_peer embree_peer;
embree_peer *embree_build(const bench_mesh *m, int robust, double *build_s, size_t *bytes);
/* n placements of m by the row-major affine matrices xf[16 k ..]: as
 * Embree instances of one scene (flatten 0), or as n geometries of
 * transformed copies (flatten 1); build time and bytes of it all (the
 * vertex buffers included, so that the two compare). */
embree_peer *embree_build_instances(const bench_mesh *m, const double *xf, size_t n, int flatten, double *build_s,
                                    size_t *bytes);
void embree_set_rays(embree_peer *e, const bench_rays *rays); /* converted to float once */
size_t embree_trace(const embree_peer *e, size_t begin, size_t end);
/* Seconds for res x res primary rays in 4 x 2 packets through rtcIntersect8. */
double embree_render8(const embree_peer *e, const durer_camera *cam, int res, int threads);
/* Rays on which both hit or both miss, and both hit within 1e-4 relative t. */
size_t embree_agree(const embree_peer *e, const durer_scene *s, const bench_rays *rays, size_t stride);
void embree_free(embree_peer *e);

/* povray.c: POV-Ray's "Trace Time" in seconds for the mesh at res x res,
 * or a negative value when povray is missing or fails. */
double povray_trace_time(const bench_mesh *m, const durer_camera *cam, int res, const char *work_dir);
/* Render the SDL file pov at res x res (one thread, no output file, more
 * options as given), log to log; the trace time, or < 0.  Removes pov. */
double povray_run(const char *pov, const char *log, const char *options, int res);

/* course.c: every scene*.txt of dir rendered whole by durer (median of
 * runs after a warm-up) against POV-Ray's trace time, res x res, one
 * thread each; prints a line per scene and adds CSV rows.  Returns the
 * number measured. */
int bench_course(const char *dir, const char *work_dir, int res, int runs, FILE *csv);
/* instances.c: 32 x 32 Transforms of dir/bunny_5k.obj, one TriangleMesh
 * statement each, loaded and committed in a child (time, peak RSS) and
 * rendered; and the memory of 1, 1024 and 65536 objects sharing a mesh.
 * Prints a course-style line (no CSV row: it has no peer); 0 when skipped. */
int bench_instances(const char *dir, const char *work_dir);
/* world.c: 4096 instances of dir/bunny_200.obj and 64 of bunny_40k.obj
 * under Option 2 (rays into object space) and Option 1 (copies in world
 * space): build time, memory and cast speed, and the same-run ratio to
 * Embree's instancing and to Embree over flattened copies.  Prints a line
 * per scene and method; 0 when skipped. */
int bench_world(const char *dir, int quick);

#endif
