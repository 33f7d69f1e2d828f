/* spans.c -- growable span lists for CSG: a local buffer first, then heap.
 *
 * Spans are built during casts, when the scene is const and other threads
 * query it too, so they call the scene's allocator directly and are not
 * counted in s->memory (a shared counter, and the memory is gone when the
 * cast returns). */
#include "scene.h"
#include "shapes/shape.h"

#include <string.h>

void dr_spans_init(dr_span_list *l, const durer_scene *s)
{
    l->v = l->local;
    l->n = 0;
    l->cap = DR_SPAN_LOCAL;
    l->s = s;
}

void dr_spans_free(dr_span_list *l)
{
    const durer_allocator *a = &l->s->alloc;
    if (l->v != l->local) a->free(a->user, l->v, l->cap * sizeof *l->v);
    l->v = l->local;
    l->n = 0;
    l->cap = DR_SPAN_LOCAL;
}

/* Double the capacity, moving off the local buffer on first growth. */
static int spans_grow(dr_span_list *l)
{
    const durer_allocator *a = &l->s->alloc;
    size_t cap = l->cap * 2;
    dr_span *v;
    if (cap > (size_t)-1 / sizeof *v) return DURER_ERROR_OUT_OF_MEMORY;
    if (l->v == l->local) {
        v = (dr_span *)a->alloc(a->user, cap * sizeof *v);
        if (v) memcpy(v, l->local, l->n * sizeof *v);
    } else {
        v = (dr_span *)a->realloc(a->user, l->v, l->cap * sizeof *v, cap * sizeof *v);
    }
    if (!v) return DURER_ERROR_OUT_OF_MEMORY;
    l->v = v;
    l->cap = cap;
    return DURER_OK;
}

int dr_spans_push(dr_span_list *l, const dr_span *sp)
{
    if (l->n == l->cap) {
        int st = spans_grow(l);
        if (st != DURER_OK) return st;
    }
    l->v[l->n++] = *sp;
    return DURER_OK;
}
