/* outline.h -- one copy of each hot helper in a build compiled for size.
 * The cast inlines a few helpers at several sites: the watertight test and
 * its shear (the triangle kernel, the mesh BVH's leaves), the BVH walk and
 * its box ray's set-up (the group level, the mesh level), the double slab
 * set-up (small groups, a mesh's bounds).  At -O2 each site keeps its own
 * copy, the fastest.  Compiled for size (-Os, as embedded builds are:
 * docs/embedding.md) each is compiled once, in outline.c, as NAME_once, and
 * the header that defines NAME makes NAME mean NAME_once: the very
 * operations in the same order either way (and no contraction), so the
 * same bits. */
#ifndef DURER_OUTLINE_H
#define DURER_OUTLINE_H

#if defined(__OPTIMIZE_SIZE__) && !defined(DR_OUTLINE_HERE)
#define DR_OUTLINED 1
#else
#define DR_OUTLINED 0
#endif

#endif
