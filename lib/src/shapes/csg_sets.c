/* csg_sets.c -- union, intersection and difference of span lists along one
 * line: a sweep over the boundaries of both lists in t order. */
#include "vec.h"
#include "shapes/csg_sets.h"

void dr_spans_canonical(dr_span_list *l)
{
    size_t i, n = 0;
    for (i = 0; i < l->n; i++)
        if (l->v[i].in.t < l->v[i].out.t) l->v[n++] = l->v[i]; /* false for empty and NaN spans */
    /* Insertion sort: solids report few spans, almost always in order. */
    for (i = 1; i < n; i++) {
        dr_span x = l->v[i];
        size_t j = i;
        for (; j > 0 && l->v[j - 1].in.t > x.in.t; j--) l->v[j] = l->v[j - 1];
        l->v[j] = x;
    }
    l->n = n;
    if (n < 2) return;
    for (i = 1, n = 0; i < l->n; i++) {
        if (l->v[i].in.t <= l->v[n].out.t) {
            if (l->v[i].out.t > l->v[n].out.t) l->v[n].out = l->v[i].out;
        } else {
            l->v[++n] = l->v[i];
        }
    }
    l->n = n + 1;
}

/* Boundary k of a canonical list: span k/2's entry when k is even, else
 * its exit.  After passing k boundaries the line is inside iff k is odd. */
static const dr_boundary *boundary(const dr_span_list *l, size_t k)
{
    return (k & 1) ? &l->v[k / 2].out : &l->v[k / 2].in;
}

static int inside(int op, size_t passed_a, size_t passed_b)
{
    int a = (int)(passed_a & 1), b = (int)(passed_b & 1);
    switch (op) {
    case DURER_CSG_UNION: return a || b;
    case DURER_CSG_INTERSECTION: return a && b;
    default: return a && !b;
    }
}

int dr_spans_combine(int op, const dr_span_list *a, const dr_span_list *b, dr_span_list *out)
{
    size_t i = 0, j = 0, na = 2 * a->n, nb = 2 * b->n;
    int was_in = 0;
    dr_span span;
    out->n = 0;
    /* Every list's boundaries strictly increase, so each step consumes all
     * boundaries at one t, and the state between steps is that of an open
     * interval: the regularised result. */
    while (i < na || j < nb) {
        const dr_boundary *ba = i < na ? boundary(a, i) : NULL, *bb = j < nb ? boundary(b, j) : NULL;
        int step_a = ba && (!bb || ba->t <= bb->t), step_b = bb && (!ba || bb->t <= ba->t), now;
        dr_boundary edge;
        i += (size_t)step_a;
        j += (size_t)step_b;
        now = inside(op, i, j);
        if (now == was_in) continue;
        was_in = now;
        /* All three operations rise with a, so a's change has the result's
         * direction; difference falls with b, whose surface faces the other way. */
        edge = step_a ? *ba : *bb;
        if (!step_a && op == DURER_CSG_DIFFERENCE) edge.n = dr_neg(edge.n);
        if (now) {
            span.in = edge;
        } else {
            int st;
            span.out = edge;
            if ((st = dr_spans_push(out, &span)) != DURER_OK) return st;
        }
    }
    return 0;
}

int dr_spans_assign(dr_span_list *dst, const dr_span_list *src)
{
    size_t k;
    dst->n = 0;
    for (k = 0; k < src->n; k++) {
        int st = dr_spans_push(dst, &src->v[k]);
        if (st != DURER_OK) return st;
    }
    return 0;
}
