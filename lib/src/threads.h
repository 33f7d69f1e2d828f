/*
 * threads.h -- a minimal fork-join pool: render tiles, BVH build chunks and
 * subtrees, stream tasks.
 */
#ifndef DURER_THREADS_H
#define DURER_THREADS_H

#include "durer.h"

/* Run fn(ctx, task) for task = 0..tasks-1 on up to `threads` threads
 * (1 = the calling thread).  After each task, done(ctx, task, finished,
 * tasks) is called with the other threads held off (done may be NULL).  Returns
 * DURER_OK, or OUT_OF_MEMORY when no thread could be started at all. */
durer_status dr_parallel_for(int threads, int tasks, void (*fn)(void *ctx, int task),
                             void (*done)(void *ctx, int task, int finished, int tasks), void *ctx);
int dr_online_cores(void);
#endif
