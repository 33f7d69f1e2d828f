/* feature_set.h -- what this build of the library holds.  lib/features.mk
 * passes DURER_FEATURE_NAME=0 for each feature left out; a compiler that is
 * told nothing builds everything.  The registries test these (shapes'
 * shape_list.h, accel.c's table, the method dispatch), and feature_set.c
 * answers a left-out feature's public calls with DURER_ERROR_UNSUPPORTED. */
#ifndef DURER_FEATURE_SET_H
#define DURER_FEATURE_SET_H

#ifndef DURER_FEATURE_CSG
#define DURER_FEATURE_CSG 1
#endif
#ifndef DURER_FEATURE_GRID
#define DURER_FEATURE_GRID 1
#endif
#ifndef DURER_FEATURE_FLOAT /* DURER_PRECISION_FLOAT's kernels */
#define DURER_FEATURE_FLOAT 1
#endif
#ifndef DURER_FEATURE_METHODS /* every method but each option's default */
#define DURER_FEATURE_METHODS 1
#endif
#ifndef DURER_FEATURE_PARSER
#define DURER_FEATURE_PARSER 1
#endif
#ifndef DURER_FEATURE_RENDER /* render, shade, cameras, threads */
#define DURER_FEATURE_RENDER 1
#endif
#ifndef DURER_FEATURE_SPHERE
#define DURER_FEATURE_SPHERE 1
#endif
#ifndef DURER_FEATURE_PLANE
#define DURER_FEATURE_PLANE 1
#endif
#ifndef DURER_FEATURE_BOX
#define DURER_FEATURE_BOX 1
#endif
#ifndef DURER_FEATURE_POLYGON
#define DURER_FEATURE_POLYGON 1
#endif
#ifndef DURER_FEATURE_SPAWN /* durer_spawn_ray, _to, _between */
#define DURER_FEATURE_SPAWN 1
#endif
#ifndef DURER_FEATURE_THREADS /* the thread pool; make THREADS=0 (-DDURER_THREADS=0) leaves it out too */
#if defined(DURER_THREADS) && !DURER_THREADS
#define DURER_FEATURE_THREADS 0
#else
#define DURER_FEATURE_THREADS 1
#endif
#endif
/* Triangles and meshes are the core. */
#define DURER_FEATURE_TRIANGLE 1
#define DURER_FEATURE_MESH 1

/* The scene's method and precision as this build has them: each option's
 * default when the variants are left out, so that the compiler drops the
 * others at the dispatch (durer_scene_set_option refuses them). */
#define DR_METHOD(value, default_value) (DURER_FEATURE_METHODS ? (value) : (default_value))
#define DR_PRECISION(value) (DURER_FEATURE_FLOAT ? (value) : DURER_PRECISION_DOUBLE)

/* Code only some features reach: a triangle's t bounded apart from the
 * watertight test (the other methods, float, CSG's spans; triangle.c), and
 * matrix products (the parser's transforms, the world-space method's
 * paths; matrix.c).  feature_set.c stands in where the compiler does not
 * drop the calls it cannot reach. */
#define DR_TRIANGLE_T_ERROR_BUILT (DURER_FEATURE_METHODS || DURER_FEATURE_FLOAT || DURER_FEATURE_CSG)
#define DR_MAT_MUL_BUILT (DURER_FEATURE_PARSER || DURER_FEATURE_METHODS)

/* 1 if this build can set `option` to `value` (a value in range). */
int dr_feature_option_built(int option, int value);

#endif
