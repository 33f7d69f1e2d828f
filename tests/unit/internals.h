/* internals.h -- the one door through which unit tests reach the library's
 * internals (lib/src, on the include path of the unit tests): CSG spans,
 * the slab test's error bound, the grid's cell layout, the BVH's nodes and
 * its leaf filter beside the watertight kernel, the checked allocation of
 * arrays and which features the build holds, the ray set-up's reuse across
 * a bundle (cast.h), the root a cast walks (world.h), the stream's bundles
 * (stream.h), which the public API does not show.  Everything else is
 * tested through durer.h alone. */
#ifndef DURER_TEST_INTERNALS_H
#define DURER_TEST_INTERNALS_H

#include "accel/bvh/build.h"
#include "accel/bvh/leaf_filter.h"
#include "accel/grid/grid.h"
#include "accel/slab.h"
#include "accel/slab_avx2.h"
#include "bounds.h"
#include "cast.h"
#include "feature_set.h"
#include "matrix.h"
#include "memory.h"
#include "shapes/shape.h"
#include "shapes/watertight.h"
#include "stream.h"
#include "vec.h"
#include "world.h"

#endif
