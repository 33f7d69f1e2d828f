/*
 * memory.h -- allocation through the scene's allocator, and error messages.
 */
#ifndef DURER_MEMORY_H
#define DURER_MEMORY_H

#include "durer.h"
#include <stddef.h>

void *dr_alloc(durer_scene *s, size_t size);                /* NULL on failure (message set) */
void *dr_try_alloc(durer_scene *s, size_t size);            /* NULL on failure, no message: for what can do without */
void *dr_calloc(durer_scene *s, size_t count, size_t size); /* zeroed, overflow-checked */
/* count elements of size bytes, not zeroed; NULL (message set) when count * size
 * does not fit in size_t, which on 32-bit machines a mesh's triangle count can. */
void *dr_alloc_array(durer_scene *s, size_t count, size_t size);
void *dr_realloc(durer_scene *s, void *p, size_t old_size, size_t new_size);
void *dr_try_realloc(durer_scene *s, void *p, size_t old_size, size_t new_size); /* NULL on failure, no message */
void dr_free(durer_scene *s, void *p, size_t size);
durer_allocator dr_default_allocator(void);
/* Grow *array (element size elem) so that it holds at least need elements. */
durer_status dr_reserve(durer_scene *s, void **array, size_t *cap, size_t need, size_t elem);

/* Record an error message (printf-style), call the callback, return status. */
durer_status dr_error(durer_scene *s, durer_status status, const char *fmt, ...);
/* Report a warning through the callback (nothing is recorded). */
void dr_warning(durer_scene *s, const char *fmt, ...);
#endif
