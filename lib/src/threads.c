/* threads.c -- a minimal fork-join pool (render tiles, BVH build chunks and
 * subtrees, stream tasks); threads are started per call.  Built without
 * threads (DURER_FEATURES without threads, or make THREADS=0) it runs every
 * task on the calling thread. */
#include "feature_set.h"
#include "threads.h"

#if DURER_FEATURE_THREADS
#include <pthread.h>
#include <unistd.h>
#endif

int dr_online_cores(void)
{
#if DURER_FEATURE_THREADS
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (n > 256 ? 256 : (int)n) : 1;
#else
    return 1;
#endif
}

static void run_serial(int tasks, void (*fn)(void *, int), void (*done)(void *, int, int, int), void *ctx)
{
    int i;
    for (i = 0; i < tasks; i++) {
        fn(ctx, i);
        if (done) done(ctx, i, i + 1, tasks);
    }
}

#if DURER_FEATURE_THREADS
typedef struct pool {
    pthread_mutex_t lock;
    int next, finished, tasks;
    void (*fn)(void *, int);
    void (*done)(void *, int, int, int);
    void *ctx;
} pool;

static void *worker(void *arg)
{
    pool *p = (pool *)arg;
    for (;;) {
        int task;
        pthread_mutex_lock(&p->lock);
        task = p->next < p->tasks ? p->next++ : -1;
        pthread_mutex_unlock(&p->lock);
        if (task < 0) break;
        p->fn(p->ctx, task);
        pthread_mutex_lock(&p->lock);
        p->finished++;
        if (p->done) p->done(p->ctx, task, p->finished, p->tasks);
        pthread_mutex_unlock(&p->lock);
    }
    return NULL;
}

durer_status dr_parallel_for(int threads, int tasks, void (*fn)(void *, int), void (*done)(void *, int, int, int),
                             void *ctx)
{
    enum { MAX_THREADS = 256 };
    pthread_t ids[MAX_THREADS];
    pool p;
    int started = 0, i;
    if (threads > tasks) threads = tasks;
    if (threads > MAX_THREADS) threads = MAX_THREADS;
    if (threads <= 1) {
        run_serial(tasks, fn, done, ctx);
        return DURER_OK;
    }
    if (pthread_mutex_init(&p.lock, NULL) != 0) {
        run_serial(tasks, fn, done, ctx);
        return DURER_OK;
    }
    p.next = p.finished = 0;
    p.tasks = tasks;
    p.fn = fn;
    p.done = done;
    p.ctx = ctx;
    /* The calling thread is one of the workers; if a thread fails to start,
     * the others simply take more tasks. */
    for (i = 0; i < threads - 1; i++)
        if (pthread_create(&ids[started], NULL, worker, &p) == 0) started++;
    worker(&p);
    for (i = 0; i < started; i++) pthread_join(ids[i], NULL);
    pthread_mutex_destroy(&p.lock);
    return DURER_OK;
}
#else
durer_status dr_parallel_for(int threads, int tasks, void (*fn)(void *, int), void (*done)(void *, int, int, int),
                             void *ctx)
{
    (void)threads;
    run_serial(tasks, fn, done, ctx);
    return DURER_OK;
}
#endif
