/* stream.h -- the order durer_cast_stream casts a block of rays in
 * (stream.c): sorted by key, then cut into bundles.  Open to the unit
 * tests (tests/unit/internals.h), which check the bundles' shape. */
#ifndef DURER_STREAM_H
#define DURER_STREAM_H

#include "durer.h"

#include <stddef.h>
#include <stdint.h>

#define DR_STREAM_BLOCK 65536 /* rays sorted together */
#define DR_STREAM_BUNDLE 16   /* rays per bundle at most (<= DR_BUNDLE_MAX) */

typedef struct dr_stream_order {
    const uint32_t *ray; /* the block's ray indices, in the order cast */
    const uint64_t *key; /* their keys, in that order */
    uint64_t cells;      /* the bits of a key that name its block of 4 x 4 cells (0: no blocks) */
} dr_stream_order;

/* Bytes of memory dr_stream_sort needs for n rays. */
size_t dr_stream_bytes(uint32_t n);

/* rays[0 .. n) (n <= DR_STREAM_BLOCK) sorted, in memory. */
dr_stream_order dr_stream_sort(const durer_ray *rays, uint32_t n, void *memory);

/* The number of rays of the bundle at place `at` (< end) of o. */
int dr_stream_bundle(const dr_stream_order *o, uint32_t at, uint32_t end);

#endif
