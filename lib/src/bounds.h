/*
 * bounds.h -- axis-aligned boxes (durer_box): empty, infinite, grown, joined.
 */
#ifndef DURER_BOUNDS_H
#define DURER_BOUNDS_H

#include "durer.h"

durer_box dr_box_empty(void);
durer_box dr_box_infinite(void);
void dr_box_grow(durer_box *b, durer_vec3 p);
void dr_box_union(durer_box *b, const durer_box *other);
int dr_box_is_finite(const durer_box *b);
/* The largest finite |coordinate| of a box (0 for an empty or infinite one). */
double dr_box_magnitude(const durer_box *b);
#endif
