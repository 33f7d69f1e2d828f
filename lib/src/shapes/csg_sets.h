/* csg_sets.h -- set operations on span lists, for CSG (csg_sets.c).
 *
 * A canonical list is sorted, each span has positive length, and no two
 * spans overlap or touch.  Spans are closed sets and the operations are the
 * regularised ones (the closure of the interior of the result), so what a
 * single point decides -- a tangent ray, two solids touching -- never
 * produces or splits a span. */
#ifndef DR_CSG_SETS_H
#define DR_CSG_SETS_H

#include "shapes/shape.h"

/* Bring a solid's spans into canonical form, in place: drop empty and NaN
 * spans, sort, merge overlapping and touching spans. */
void dr_spans_canonical(dr_span_list *l);

/* out = a op b (durer_csg_op; difference is a - b) for canonical a and b; out
 * is canonical.  A boundary is made where the result's inside/outside state
 * differs on the two sides of t; when a and b both change there, a's
 * boundary is kept.  Boundaries taken from a subtracted b have their normal
 * flipped.  Returns 0 or a negative status. */
int dr_spans_combine(int op, const dr_span_list *a, const dr_span_list *b, dr_span_list *out);

/* Replace dst's spans by src's.  Returns 0 or a negative status. */
int dr_spans_assign(dr_span_list *dst, const dr_span_list *src);

#endif
