/* memory.c -- every allocation of a scene goes through its allocator. */
#if defined(__linux__) && !defined(_DEFAULT_SOURCE)
#define _DEFAULT_SOURCE /* madvise's MADV_HUGEPAGE */
#endif
#include "memory.h"
#include "scene.h"

#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

void *dr_try_alloc(durer_scene *s, size_t size)
{
    void *p;
    if (size == 0) size = 1;
    p = s->alloc.alloc(s->alloc.user, size);
    if (p) s->memory += size;
    return p;
}

void *dr_alloc(durer_scene *s, size_t size)
{
    void *p = dr_try_alloc(s, size);
    if (!p)
        dr_error(s, DURER_ERROR_OUT_OF_MEMORY, "out of memory allocating %lu bytes", (unsigned long)(size ? size : 1));
    return p;
}

void *dr_alloc_array(durer_scene *s, size_t count, size_t size)
{
    if (size && count > (size_t)-1 / size) {
        dr_error(s, DURER_ERROR_OUT_OF_MEMORY, "allocation of %lu x %lu bytes overflows", (unsigned long)count,
                 (unsigned long)size);
        return NULL;
    }
    return dr_alloc(s, count * size);
}

void *dr_calloc(durer_scene *s, size_t count, size_t size)
{
    void *p = dr_alloc_array(s, count, size);
    if (p) memset(p, 0, count * size > 0 ? count * size : 1);
    return p;
}

void *dr_try_realloc(durer_scene *s, void *p, size_t old_size, size_t new_size)
{
    void *q;
    if (!p) return dr_try_alloc(s, new_size);
    if (new_size == 0) new_size = 1;
    q = s->alloc.realloc(s->alloc.user, p, old_size ? old_size : 1, new_size);
    if (q) s->memory = s->memory - (old_size ? old_size : 1) + new_size;
    return q;
}

void *dr_realloc(durer_scene *s, void *p, size_t old_size, size_t new_size)
{
    void *q = dr_try_realloc(s, p, old_size, new_size);
    if (!q)
        dr_error(s, DURER_ERROR_OUT_OF_MEMORY, "out of memory growing to %lu bytes",
                 (unsigned long)(new_size ? new_size : 1));
    return q;
}

void dr_free(durer_scene *s, void *p, size_t size)
{
    if (!p) return;
    if (size == 0) size = 1;
    s->alloc.free(s->alloc.user, p, size);
    s->memory -= size;
}

durer_status dr_reserve(durer_scene *s, void **array, size_t *cap, size_t need, size_t elem)
{
    size_t n = *cap ? *cap : 8;
    void *p;
    if (need <= *cap) return DURER_OK;
    while (n < need) {
        if (n > ((size_t)-1 / 2) / elem)
            return dr_error(s, DURER_ERROR_OUT_OF_MEMORY, "array of %lu elements is too large", (unsigned long)need);
        n *= 2;
    }
    p = dr_realloc(s, *array, *cap * elem, n * elem);
    if (!p) return DURER_ERROR_OUT_OF_MEMORY;
    *array = p;
    *cap = n;
    return DURER_OK;
}

/* Large blocks (a BVH build's items, nodes, a mesh's arrays) ask Linux for
 * transparent huge pages where it gives them on request: first touching a
 * commit's memory 4 KB at a time took half the CPU time of a 100k-triangle
 * commit on a virtual machine (1 MB, not 4 MB, and up: 50 ms down to 25).
 * A new large block starts on a huge page and is rounded up to whole ones:
 * malloc's blocks start 16 bytes into a page, so up to 2 MB at each end of
 * one (3000 4 KB faults in a 1M commit) could not be huge.  Compiled for
 * size, only the advice.  Nothing changes if it is refused. */
#ifndef HUGE_BLOCK /* -D for measuring the trade-off */
#define HUGE_BLOCK ((size_t)1 << 20)
#endif
#define HUGE_PAGE ((size_t)2 << 20)
static void *advise_huge(void *p, size_t size)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    long page = sysconf(_SC_PAGESIZE);
    if (p && size >= HUGE_BLOCK && page > 0) {
        uintptr_t start = ((uintptr_t)p + (uintptr_t)page - 1) / (uintptr_t)page * (uintptr_t)page;
        uintptr_t end = ((uintptr_t)p + size) / (uintptr_t)page * (uintptr_t)page;
        if (end > start) madvise((void *)start, end - start, MADV_HUGEPAGE);
    }
#else
    (void)size;
#endif
    return p;
}

/* The default allocator: malloc and free. */
static void *std_alloc(void *user, size_t size)
{
    (void)user;
#if defined(__linux__) && defined(MADV_HUGEPAGE) && !defined(__OPTIMIZE_SIZE__)
    if (size >= HUGE_BLOCK && size <= (size_t)-1 - HUGE_PAGE) {
        void *p;
        size = (size + HUGE_PAGE - 1) / HUGE_PAGE * HUGE_PAGE;
        return posix_memalign(&p, HUGE_PAGE, size) == 0 ? advise_huge(p, size) : NULL;
    }
#endif
    return advise_huge(malloc(size), size);
}
static void *std_realloc(void *user, void *p, size_t old_size, size_t new_size)
{
    (void)user;
    (void)old_size;
    return advise_huge(realloc(p, new_size), new_size);
}
static void std_free(void *user, void *p, size_t size)
{
    (void)user;
    (void)size;
    free(p);
}

durer_allocator dr_default_allocator(void)
{
    durer_allocator a;
    a.alloc = std_alloc;
    a.realloc = std_realloc;
    a.free = std_free;
    a.user = NULL;
    return a;
}
